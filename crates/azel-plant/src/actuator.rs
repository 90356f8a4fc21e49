//! Actuator non-idealities of one axis, beside the drive of eq. (2) (gear `R`,
//! torque constant `K_tau`, amplifier limit): the command's resolution, the
//! current loop's bandwidth, and torque ripple and cogging.
//!
//! The torque at the axis for a command `u` (V) held over a control period is
//!
//! ```text
//! u_q = Q_b(sat(u))                      DAC/PWM: 2^b levels over +-u_max
//! T_c = R K_tau u_q                      the torque the current loop is asked for
//! T' = w_c (T_c - T)                     current loop, first order, w_c = 2 pi f_c
//! T_axis = T (1 + r sin(n_r q)) + A sin(n_c q)     ripple and cogging at axis angle q
//! ```
//!
//! - `Q_b`: two's-complement codes `-2^(b-1) .. 2^(b-1) - 1` of size
//!   `LSB = 2 u_max / 2^b`, rounding to the nearest code (mid-tread: 0 V is a code);
//!   `b = 0` is an ideal command.
//! - Current loop: [`CurrentLoop`] is the exact solution of the first-order lag
//!   for a command held constant over the interval (zero-order hold):
//!   `T(t) = T_c + (T(t_k) - T_c) exp(-w_c (t - t_k))`. The engine evaluates it
//!   at any instant inside the interval (its integrator stages) instead of
//!   integrating the lag as a state: this is exact, and a fast current loop
//!   (1-5 kHz, `w_c h` of several units at a 0.5 ms step) never limits the plant
//!   step, as the gyro's exact update does for eq. (4). Unset bandwidth: ideal
//!   (`T = T_c` at once).
//! - Ripple scales with the torque (a modulation of the motor constant with
//!   rotor angle); cogging is a reluctance torque present at zero current. Both
//!   are sinusoidal in the axis angle with whole or fractional cycles per axis
//!   revolution (for a geared drive: cycles per motor revolution times `R`).

use serde::{Deserialize, Serialize};

use crate::ParamError;
use crate::check::{non_negative, positive};

/// Actuator parameters of one axis (`[plant.azimuth.actuator]`); every field
/// defaults to the ideal actuator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ActuatorParams {
    /// Current-loop bandwidth `f_c` (first order), Hz; `> 0`. Unset: ideal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current_loop_bandwidth_hz: Option<f64>,
    /// Command resolution: bits of the DAC/PWM over the amplifier range
    /// `+-amplifier_limit_v` (0: ideal); at most 32.
    #[serde(default)]
    pub command_bits: u32,
    /// Cogging torque peak amplitude `A` at the axis, N m; `>= 0`.
    #[serde(default)]
    pub cogging_amplitude_nm: f64,
    /// Cogging cycles per axis revolution `n_c`; `>= 0`.
    #[serde(default)]
    pub cogging_cycles_per_rev: f64,
    /// Torque ripple peak amplitude `r`, a fraction of the torque (0.02 = 2 %); in `[0, 1)`.
    #[serde(default)]
    pub torque_ripple_fraction: f64,
    /// Torque ripple cycles per axis revolution `n_r`; `>= 0`.
    #[serde(default)]
    pub torque_ripple_cycles_per_rev: f64,
}

impl ActuatorParams {
    /// Checks the parameters (field names relative to the actuator table).
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(f) = self.current_loop_bandwidth_hz {
            positive("current_loop_bandwidth_hz", f)?;
        }
        if self.command_bits > 32 {
            return Err(ParamError::new(
                "command_bits",
                f64::from(self.command_bits),
                "a whole number of bits in 0..=32 (0: ideal)",
            ));
        }
        non_negative("cogging_amplitude_nm", self.cogging_amplitude_nm)?;
        non_negative("cogging_cycles_per_rev", self.cogging_cycles_per_rev)?;
        let r = self.torque_ripple_fraction;
        if !(r.is_finite() && (0.0..1.0).contains(&r)) {
            return Err(ParamError::new(
                "torque_ripple_fraction",
                r,
                "a fraction in [0, 1) (0.02 = 2 %)",
            ));
        }
        non_negative(
            "torque_ripple_cycles_per_rev",
            self.torque_ripple_cycles_per_rev,
        )?;
        Ok(())
    }

    /// The size of one command step over `+-limit_v`, V (0 when ideal).
    pub fn command_lsb_v(&self, limit_v: f64) -> f64 {
        if self.command_bits == 0 {
            0.0
        } else {
            2.0 * limit_v / 2f64.powi(self.command_bits as i32)
        }
    }

    /// The command the amplifier receives: `u` saturated to `+-limit_v` and
    /// rounded to the nearest of the `2^b` codes. NaN stays NaN.
    #[inline]
    pub fn quantize_command(&self, command_v: f64, limit_v: f64) -> f64 {
        let u = command_v.clamp(-limit_v, limit_v);
        if self.command_bits == 0 {
            return u;
        }
        let lsb = self.command_lsb_v(limit_v);
        let half = 2f64.powi(self.command_bits as i32 - 1);
        (u / lsb).round().clamp(-half, half - 1.0) * lsb
    }

    /// Ripple and cogging at axis angle `angle_rad` for a current-loop torque
    /// `torque_nm`: the torque to add to it, N m.
    #[inline]
    pub fn ripple_torque_nm(&self, angle_rad: f64, torque_nm: f64) -> f64 {
        let mut t = 0.0;
        if self.torque_ripple_fraction > 0.0 {
            t += torque_nm
                * self.torque_ripple_fraction
                * (self.torque_ripple_cycles_per_rev * angle_rad).sin();
        }
        if self.cogging_amplitude_nm > 0.0 {
            t += self.cogging_amplitude_nm * (self.cogging_cycles_per_rev * angle_rad).sin();
        }
        t
    }
}

/// The current loop of one axis: the torque's first-order response to the held
/// torque command, in closed form (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentLoop {
    /// `w_c`, rad/s (`inf`: ideal).
    rate_per_s: f64,
    /// Torque at the start of the current interval, N m.
    start_nm: f64,
    /// The held torque command, N m.
    target_nm: f64,
}

impl CurrentLoop {
    /// A current loop of `params` at rest with zero torque.
    pub fn new(params: &ActuatorParams) -> Self {
        CurrentLoop {
            rate_per_s: params
                .current_loop_bandwidth_hz
                .map_or(f64::INFINITY, |f| core::f64::consts::TAU * f),
            start_nm: 0.0,
            target_nm: 0.0,
        }
    }

    /// Holds a new torque command from now on (a control sample); the torque
    /// continues from where it is.
    #[inline]
    pub fn set_target(&mut self, target_nm: f64) {
        self.target_nm = target_nm;
    }

    /// The torque `elapsed_s` after the start of the current interval, N m.
    #[inline]
    pub fn torque_at(&self, elapsed_s: f64) -> f64 {
        if self.rate_per_s.is_infinite() {
            return self.target_nm;
        }
        self.target_nm + (self.start_nm - self.target_nm) * (-self.rate_per_s * elapsed_s).exp()
    }

    /// Moves the start of the interval `elapsed_s` later (to the next control
    /// sample, or to the end of a plant step).
    #[inline]
    pub fn advance(&mut self, elapsed_s: f64) {
        self.start_nm = self.torque_at(elapsed_s);
    }

    /// The torque at the start of the current interval, N m.
    pub fn torque_nm(&self) -> f64 {
        self.start_nm
    }

    /// The held torque command, N m.
    #[inline]
    pub fn target_nm(&self) -> f64 {
        self.target_nm
    }

    /// The loop's rate `w_c = 2 pi f_c`, rad/s (`inf` when ideal).
    #[inline]
    pub fn rate_per_s(&self) -> f64 {
        self.rate_per_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_codes_are_twos_complement() {
        let a = ActuatorParams {
            command_bits: 12,
            ..ActuatorParams::default()
        };
        let lsb = a.command_lsb_v(10.0);
        assert_eq!(lsb, 20.0 / 4096.0);
        assert_eq!(a.quantize_command(0.4 * lsb, 10.0), 0.0);
        assert_eq!(a.quantize_command(0.6 * lsb, 10.0), lsb);
        assert_eq!(a.quantize_command(-20.0, 10.0), -10.0);
        assert_eq!(a.quantize_command(20.0, 10.0), 10.0 - lsb);
        assert_eq!(ActuatorParams::default().quantize_command(20.0, 10.0), 10.0);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let bad = [
            ActuatorParams {
                current_loop_bandwidth_hz: Some(0.0),
                ..ActuatorParams::default()
            },
            ActuatorParams {
                command_bits: 33,
                ..ActuatorParams::default()
            },
            ActuatorParams {
                torque_ripple_fraction: 1.0,
                ..ActuatorParams::default()
            },
            ActuatorParams {
                cogging_amplitude_nm: -1.0,
                ..ActuatorParams::default()
            },
        ];
        let fields: Vec<String> = bad
            .iter()
            .map(|a| a.validate().unwrap_err().field)
            .collect();
        assert_eq!(
            fields,
            [
                "current_loop_bandwidth_hz",
                "command_bits",
                "torque_ripple_fraction",
                "cogging_amplitude_nm"
            ]
        );
    }
}
