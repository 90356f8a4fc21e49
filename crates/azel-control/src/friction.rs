//! Single-loop inertial-rate controller with static friction compensation, the
//! paper's comparison (end of Section 4, after Altpeter 1999). No cascade: a PI
//! on the gyro's inertial rate gives a command in volts, to which a
//! feed-forward of the static asymmetric Stribeck model, eq. (3), expressed in
//! volts, is added inside the saturation.
//!
//! # Law
//!
//! `e = w_ref - w_gyro` (rad/s), `v = kp e + I` (V), `f = w m_dir(|q_dot|)` (V),
//! `u = clamp(v + f, ±limit_v)`, with the per-direction Stribeck magnitude
//! (eq. 3 divided by the torque per volt at the axis, `R K_tau`; NOTES.md)
//!
//! ```text
//! m(s) = coulomb_v + (static_v - coulomb_v) exp(-stribeck_s_per_rad s) + viscous_v_s_per_rad s
//! ```
//!
//! taken from the positive-direction set when `w >= 0` and the negative one
//! (magnitudes, positive numbers) when `w < 0`.
//!
//! # Direction of the feed-forward (the non-obvious part)
//!
//! The direction weight `w` in `[-1, 1]` blends two sources:
//!
//! ```text
//! s   = clamp(v / direction_blend_v, -1, 1)          (the direction the PI pushes)
//! lam = min(|q_dot| / direction_rate_threshold_rad_s, 1)
//! w   = (1 - lam) s + lam sgn(q_dot)
//! ```
//!
//! Moving faster than the threshold (`lam = 1`) the tachometer sets the
//! direction, as friction opposes the motion. At rest (`lam = 0`) the PI's
//! output sets it, and once `|v| >= direction_blend_v` the full static
//! (breakaway) level of that direction is fed, which is what it takes to
//! unstick. The linear blends in `v` and in `|q_dot|` make `f` a continuous
//! function of both (it crosses zero where `w` changes sign), so noise on a
//! resting axis does not chatter the command between `±static_v`.
//!
//! Anti-windup (selectable) acts on the total `v + f` against `±limit_v`.

use crate::error::{ConfigError, non_negative, positive};
use crate::num::{lit, saturate, tame};
use crate::pid::{AntiWindup, IntegratorForm, PidConfig, PidController};
use num_traits::Float;

/// Static Stribeck friction of one direction, eq. (3), in volts of amplifier
/// command (friction torque divided by `R K_tau`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct StribeckVolts<T> {
    /// Coulomb level `F_c / (R K_tau)` (V), `>= 0`.
    pub coulomb_v: T,
    /// Static (breakaway) level `F_s / (R K_tau)` (V), `>= 0`.
    pub static_v: T,
    /// Viscous coefficient `F_v / (R K_tau)` (V·s/rad), `>= 0`.
    pub viscous_v_s_per_rad: T,
    /// Stribeck coefficient `B` (s/rad; the Stribeck speed is `1/B`), `>= 0`.
    pub stribeck_s_per_rad: T,
}

impl<T: Float> StribeckVolts<T> {
    /// Magnitude `m(s)` (V) at speed `s = |q_dot|` (rad/s), eq. (3).
    #[inline]
    pub fn magnitude_v(&self, speed_rad_s: T) -> T {
        let s = tame(speed_rad_s.abs());
        let stribeck = tame(self.static_v - self.coulomb_v) * (-self.stribeck_s_per_rad * s).exp();
        tame(self.coulomb_v + tame(stribeck) + tame(self.viscous_v_s_per_rad * s))
    }

    fn validate(&self, side: &'static [&'static str; 4]) -> Result<(), ConfigError> {
        non_negative(self.coulomb_v, side[0])?;
        non_negative(self.static_v, side[1])?;
        non_negative(self.viscous_v_s_per_rad, side[2])?;
        non_negative(self.stribeck_s_per_rad, side[3])?;
        Ok(())
    }
}

/// Gains of the friction-compensation controller of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FrictionCompGains<T> {
    /// PI proportional gain on the inertial-rate error (V·s/rad); `>= 0`.
    pub kp_v_s_per_rad: T,
    /// PI integral gain (V/rad); `>= 0`.
    pub ki_v_per_rad: T,
    /// Friction model for positive motion.
    pub positive: StribeckVolts<T>,
    /// Friction model for negative motion (magnitudes, positive numbers).
    pub negative: StribeckVolts<T>,
    /// Speed above which the tachometer alone sets the direction (rad/s); `> 0`.
    pub direction_rate_threshold_rad_s: T,
    /// PI output over which the at-rest direction blends from 0 to full (V); `> 0`.
    pub direction_blend_v: T,
    /// Anti-windup on the total command.
    pub anti_windup: AntiWindup<T>,
}

const POSITIVE_NAMES: [&str; 4] = [
    "positive.coulomb_v",
    "positive.static_v",
    "positive.viscous_v_s_per_rad",
    "positive.stribeck_s_per_rad",
];
const NEGATIVE_NAMES: [&str; 4] = [
    "negative.coulomb_v",
    "negative.static_v",
    "negative.viscous_v_s_per_rad",
    "negative.stribeck_s_per_rad",
];

/// The friction-compensation controller of one axis (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCompAxis<T> {
    gains: FrictionCompGains<T>,
    pi: PidController<T>,
    limit_v: T,
    inv_rate_threshold: T,
    inv_blend: T,
    last_feedforward_v: T,
}

impl<T: Float> FrictionCompAxis<T> {
    /// Validates the gains and builds the controller at rest. Errors name the
    /// [`FrictionCompGains`] field (e.g. `negative.static_v`), `sample_time_s`
    /// and `limit_v` (`> 0`).
    pub fn new(
        gains: FrictionCompGains<T>,
        sample_time_s: T,
        limit_v: T,
    ) -> Result<Self, ConfigError> {
        positive(sample_time_s, "sample_time_s")?;
        positive(limit_v, "limit_v")?;
        gains.positive.validate(&POSITIVE_NAMES)?;
        gains.negative.validate(&NEGATIVE_NAMES)?;
        positive(
            gains.direction_rate_threshold_rad_s,
            "direction_rate_threshold_rad_s",
        )?;
        positive(gains.direction_blend_v, "direction_blend_v")?;
        let pi = PidController::new(PidConfig {
            kp: gains.kp_v_s_per_rad,
            ki_per_s: gains.ki_v_per_rad,
            kd_s: T::zero(),
            derivative_filter_s: T::zero(),
            output_min: -limit_v,
            output_max: limit_v,
            sample_time_s,
            anti_windup: gains.anti_windup,
            integrator_form: IntegratorForm::GainInsideIntegral,
        })
        .map_err(|e| {
            let parameter = match e.parameter {
                "kp" => "kp_v_s_per_rad",
                "ki_per_s" => "ki_v_per_rad",
                other => other,
            };
            ConfigError { parameter, ..e }
        })?;
        Ok(Self {
            gains,
            pi,
            limit_v,
            inv_rate_threshold: T::one() / gains.direction_rate_threshold_rad_s,
            inv_blend: T::one() / gains.direction_blend_v,
            last_feedforward_v: T::zero(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &FrictionCompGains<T> {
        &self.gains
    }

    /// The last command (V).
    pub fn output(&self) -> T {
        self.pi.output()
    }

    /// The feed-forward of the last step (V).
    pub fn feedforward_v(&self) -> T {
        self.last_feedforward_v
    }

    /// The PI (read only).
    pub fn pi(&self) -> &PidController<T> {
        &self.pi
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.pi.reset();
        self.last_feedforward_v = T::zero();
    }

    /// The feed-forward (V) for tachometer rate `tach_rad_s` and PI output
    /// `pi_v` (module docs: direction blend, eq. 3 magnitude).
    #[inline]
    pub fn feedforward(&self, tach_rad_s: T, pi_v: T) -> T {
        let tach = tame(tach_rad_s);
        let one = T::one();
        let s = saturate(tame(pi_v * self.inv_blend), -one, one);
        let lam = tame(tach.abs() * self.inv_rate_threshold).min(one);
        let sgn = if tach > T::zero() {
            one
        } else if tach < T::zero() {
            -one
        } else {
            T::zero()
        };
        let w = (one - lam) * s + lam * sgn;
        let m = if w >= T::zero() {
            self.gains.positive.magnitude_v(tach)
        } else {
            self.gains.negative.magnitude_v(tach)
        };
        tame(w * m)
    }

    /// Bumpless transfer: sets the PI integrator so that the next step with this
    /// input returns `output_v` (clamped). The PI output `v` solving
    /// `v + f(q_dot, v) = u` is found by bisection (`f` is non-decreasing in `v`,
    /// so the solution is bracketed by `u ± max m`); 64 halvings, deterministic.
    pub fn initialize_output(
        &mut self,
        output_v: T,
        rate_setpoint_rad_s: T,
        gyro_rad_s: T,
        tach_rad_s: T,
    ) {
        let u = saturate(output_v, -self.limit_v, self.limit_v);
        let tach = tame(tach_rad_s);
        let e = tame(tame(rate_setpoint_rad_s) - tame(gyro_rad_s));
        let m = self
            .gains
            .positive
            .magnitude_v(tach)
            .max(self.gains.negative.magnitude_v(tach));
        let (mut lo, mut hi) = (tame(u - m), tame(u + m));
        for _ in 0..64 {
            let mid = lo + (hi - lo) * lit(0.5);
            if mid + self.feedforward(tach, mid) < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let v = lo + (hi - lo) * lit(0.5);
        let f = self.feedforward(tach, v);
        self.pi.initialize_output(u, e, T::zero(), f);
        self.last_feedforward_v = f;
    }

    /// One sample: inertial-rate setpoint, gyro rate, tachometer rate (rad/s).
    /// Returns the command (V) within `±limit_v`.
    #[inline]
    pub fn step(&mut self, rate_setpoint_rad_s: T, gyro_rad_s: T, tach_rad_s: T) -> T {
        let e = tame(tame(rate_setpoint_rad_s) - tame(gyro_rad_s));
        let v = self.pi.unsaturated_output(e, T::zero(), T::zero());
        let f = self.feedforward(tach_rad_s, v);
        self.last_feedforward_v = f;
        self.pi.step_with_feedforward(e, T::zero(), f)
    }
}
