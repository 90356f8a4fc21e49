//! Position mode of one axis (Section 3.1, Fig. 3): a coarse PD for large moves,
//! eq. (5), and a fine PID inside the commutation ellipse, eq. (10), that bounds
//! the hunting limit cycle whose size eq. (11) estimates.
//!
//! # Law
//!
//! Error `e = r - q` (rad, from the encoder), axis rate `q_dot` (rad/s, from the
//! tachometer), command `u` (V) limited to `±limit_v`.
//!
//! * Coarse region: `u = clamp(kp e - kd q_dot + b)`, eq. (5), where `b` is the
//!   transfer bias described below (0 in steady use).
//! * Ellipse value `E = (e/e_lim)^2 + (q_dot/qdot_lim)^2`, eq. (10). Coarse → Fine
//!   when `E < 1`; Fine → Coarse only when `E > (1 + h)^2`. The band between the
//!   ellipse and the ellipse scaled by `1 + h` is the hysteresis: a state that
//!   sits on the boundary, or dithers around it by less than the band, does not
//!   switch back and forth.
//! * Fine region: `u = clamp(kp_f e + I - kd_f q_dot)`, a [`PidController`] with
//!   derivative on the measured rate and the selected anti-windup.
//!
//! # Bumpless switching
//!
//! **Entry.** At the sample where `E` drops below 1 the fine integrator is set
//! so that the fine law gives exactly the command the coarse law gives at that
//! input (the saturated value if the PD was saturated). The command is therefore
//! continuous; the integrator then continues from there.
//!
//! **Exit.** At the sample where `E` exceeds `(1+h)^2` the coarse law takes over
//! with a bias `b = u_fine - (kp e - kd q_dot)`, i.e. the fine integrator plus the
//! difference of the proportional and derivative terms of the two gain sets, so
//! the command is again continuous. The bias then decays as
//! `b[k+1] = b[k] exp(-ts / bias_decay_s)`, returning the pure PD (5) after a
//! few `bias_decay_s`. Carrying only the fine integrator would leave a jump of
//! `(kp_f - kp) e`, which is large at the edge of the ellipse.
//!
//! Assumptions: angles are relative (encoder) angles, no wrapping at ±π; the
//! setpoint is held between samples.

use crate::error::{ConfigError, non_negative, positive};
use crate::num::{saturate, tame};
use crate::pid::{AntiWindup, IntegratorForm, PidConfig, PidController};
use num_traits::Float;

/// Gains of the position mode of one axis (eqs. 5, 9, 10, 11). Plain data,
/// typically computed by `azel-design`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PositionGains<T> {
    /// Coarse PD proportional gain `K_p` (V/rad), eq. (5), from (8); `> 0`.
    pub kp_v_per_rad: T,
    /// Coarse PD velocity gain `K_d` (V·s/rad), eq. (5), from (9); `>= 0`.
    pub kd_v_s_per_rad: T,
    /// Fine PID proportional gain (V/rad); `>= 0`.
    pub kp_fine_v_per_rad: T,
    /// Fine PID integral gain (V/(rad·s)), the `K_i` of eq. (11); `>= 0`.
    pub ki_fine_v_per_rad_s: T,
    /// Fine PID velocity gain (V·s/rad); `>= 0`.
    pub kd_fine_v_s_per_rad: T,
    /// Ellipse semi-axis in error `e_lim` (rad), eq. (10); `> 0`.
    pub e_lim_rad: T,
    /// Ellipse semi-axis in velocity `qdot_lim` (rad/s), eq. (10); `> 0`.
    pub qdot_lim_rad_s: T,
    /// Relative hysteresis `h` of the ellipse (dimensionless): leave the fine
    /// region only when `E > (1+h)^2`; `> 0` (0.25 is a good default).
    pub hysteresis: T,
    /// Time constant of the decay of the exit bias (s); `> 0`.
    pub bias_decay_s: T,
    /// Anti-windup of the fine PID.
    pub anti_windup: AntiWindup<T>,
}

/// Which controller of Fig. 3 is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PositionRegion {
    /// Outside the ellipse: PD (5).
    Coarse,
    /// Inside the ellipse (10): fine PID.
    Fine,
}

/// Position-mode controller of one axis (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionAxis<T> {
    gains: PositionGains<T>,
    fine: PidController<T>,
    limit_v: T,
    inv_e_lim: T,
    inv_qdot_lim: T,
    exit_level: T,
    bias_v: T,
    bias_decay: T,
    region: PositionRegion,
    switches: u32,
    last_output: T,
}

impl<T: Float> PositionAxis<T> {
    /// Validates the gains and builds the controller in the coarse region.
    ///
    /// Errors: `kp_v_per_rad`, `e_lim_rad`, `qdot_lim_rad_s`, `hysteresis`,
    /// `bias_decay_s`, `sample_time_s`, `limit_v` must be finite and `> 0`; the other
    /// gains finite and `>= 0`; back-calculation tracking gain in `(0, 1/ts]`.
    pub fn new(gains: PositionGains<T>, sample_time_s: T, limit_v: T) -> Result<Self, ConfigError> {
        positive(sample_time_s, "sample_time_s")?;
        positive(limit_v, "limit_v")?;
        positive(gains.kp_v_per_rad, "kp_v_per_rad")?;
        non_negative(gains.kd_v_s_per_rad, "kd_v_s_per_rad")?;
        positive(gains.e_lim_rad, "e_lim_rad")?;
        positive(gains.qdot_lim_rad_s, "qdot_lim_rad_s")?;
        positive(gains.hysteresis, "hysteresis")?;
        positive(gains.bias_decay_s, "bias_decay_s")?;
        let fine = PidController::new(PidConfig {
            kp: gains.kp_fine_v_per_rad,
            ki_per_s: gains.ki_fine_v_per_rad_s,
            kd_s: gains.kd_fine_v_s_per_rad,
            derivative_filter_s: T::zero(),
            output_min: -limit_v,
            output_max: limit_v,
            sample_time_s,
            anti_windup: gains.anti_windup,
            integrator_form: IntegratorForm::GainInsideIntegral,
        })
        .map_err(|e| {
            let parameter = match e.parameter {
                "kp" => "kp_fine_v_per_rad",
                "ki_per_s" => "ki_fine_v_per_rad_s",
                "kd_s" => "kd_fine_v_s_per_rad",
                other => other,
            };
            ConfigError { parameter, ..e }
        })?;
        let one_h = T::one() + gains.hysteresis;
        Ok(Self {
            gains,
            fine,
            limit_v,
            inv_e_lim: T::one() / gains.e_lim_rad,
            inv_qdot_lim: T::one() / gains.qdot_lim_rad_s,
            exit_level: one_h * one_h,
            bias_v: T::zero(),
            bias_decay: (-sample_time_s / gains.bias_decay_s).exp(),
            region: PositionRegion::Coarse,
            switches: 0,
            last_output: T::zero(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &PositionGains<T> {
        &self.gains
    }

    /// The active region.
    pub fn region(&self) -> PositionRegion {
        self.region
    }

    /// Number of region switches (both directions) since construction or reset.
    pub fn switch_count(&self) -> u32 {
        self.switches
    }

    /// The last command (V).
    pub fn output(&self) -> T {
        self.last_output
    }

    /// The exit bias `b` (V) currently added to the PD (0 in the fine region).
    pub fn bias_v(&self) -> T {
        self.bias_v
    }

    /// The fine PID's integral term (V).
    pub fn fine_integral_v(&self) -> T {
        self.fine.integral_term()
    }

    /// The ellipse value `E = (e/e_lim)^2 + (q_dot/qdot_lim)^2` of eq. (10).
    #[inline]
    pub fn ellipse_value(&self, error_rad: T, rate_rad_s: T) -> T {
        let a = tame(error_rad * self.inv_e_lim);
        let b = tame(rate_rad_s * self.inv_qdot_lim);
        tame(a * a) + tame(b * b)
    }

    /// Back to the coarse region at rest, counters cleared.
    pub fn reset(&mut self) {
        self.fine.reset();
        self.bias_v = T::zero();
        self.region = PositionRegion::Coarse;
        self.switches = 0;
        self.last_output = T::zero();
    }

    #[inline]
    fn pd_unsaturated(&self, e: T, qdot: T) -> T {
        tame(self.gains.kp_v_per_rad * e) - tame(self.gains.kd_v_s_per_rad * qdot)
    }

    /// Bumpless transfer into position mode: picks the region from the ellipse
    /// (without hysteresis) and sets the fine integrator or the coarse bias so
    /// that the next step with this input returns `output_v` (clamped).
    pub fn initialize_output(&mut self, output_v: T, error_rad: T, rate_rad_s: T) {
        let u = saturate(output_v, -self.limit_v, self.limit_v);
        if self.ellipse_value(error_rad, rate_rad_s) < T::one() {
            self.region = PositionRegion::Fine;
            self.bias_v = T::zero();
            self.fine
                .initialize_output(u, error_rad, rate_rad_s, T::zero());
        } else {
            self.region = PositionRegion::Coarse;
            self.bias_v = tame(u - self.pd_unsaturated(error_rad, rate_rad_s));
        }
        self.last_output = u;
    }

    /// One sample: `error_rad = r - q` (encoder), `rate_rad_s = q_dot`
    /// (tachometer). Returns the command in V within `±limit_v`.
    #[inline]
    pub fn step(&mut self, error_rad: T, rate_rad_s: T) -> T {
        let e = tame(error_rad);
        let qdot = tame(rate_rad_s);
        let ell = self.ellipse_value(e, qdot);
        match self.region {
            PositionRegion::Coarse if ell < T::one() => {
                let u_coarse = saturate(
                    self.pd_unsaturated(e, qdot) + self.bias_v,
                    -self.limit_v,
                    self.limit_v,
                );
                self.fine.initialize_output(u_coarse, e, qdot, T::zero());
                self.bias_v = T::zero();
                self.region = PositionRegion::Fine;
                self.switches = self.switches.saturating_add(1);
            }
            PositionRegion::Fine if ell > self.exit_level => {
                let u_fine = saturate(
                    self.fine.unsaturated_output(e, qdot, T::zero()),
                    -self.limit_v,
                    self.limit_v,
                );
                self.bias_v = tame(u_fine - self.pd_unsaturated(e, qdot));
                self.region = PositionRegion::Coarse;
                self.switches = self.switches.saturating_add(1);
            }
            _ => {}
        }
        let u = match self.region {
            PositionRegion::Coarse => {
                let u = saturate(
                    self.pd_unsaturated(e, qdot) + self.bias_v,
                    -self.limit_v,
                    self.limit_v,
                );
                self.bias_v = self.bias_v * self.bias_decay;
                u
            }
            PositionRegion::Fine => self.fine.step_with_rate(e, qdot),
        };
        self.last_output = u;
        u
    }
}
