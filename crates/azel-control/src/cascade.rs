//! Inertial mode of one axis: the cascade of Section 3.2 (Figs. 4-7, eqs. 12-14).
//!
//! # Structure
//!
//! * **Outer loop** (master): PI on the gyro's inertial rate. Error
//!   `e_o = w_ref - w_gyro` (rad/s); output = the inner loop's rate reference
//!   `r` (rad/s), limited to `±rate_limit_rad_s` (the axis's reachable rate),
//!   with anti-windup on that limit. Its gains are scheduled (Figs. 6-7): in the
//!   *large-reference* region (`|w_ref| >= large_threshold_rad_s`) the pair
//!   `(outer_kp_large, outer_ki_large_per_s)`; in the *small/zero-reference*
//!   region `outer_kp_small` with `ki = schedule(|q_dot|)`, the Fig. 7 table of
//!   the axis speed from the tachometer. The stability boundary (14) and the
//!   phase-margin map of Fig. 6 are design-time matters (`azel-design`).
//! * **Inner loop** (slave): PI on the tachometer rate, designed by (12)-(13).
//!   Error `r - q_dot`; output = amplifier command (V) within `±limit_v`, with
//!   anti-windup against the amplifier saturation (Fig. 5).
//!
//! # Numerical choices
//!
//! **Where the scheduled Ki enters.** With the default
//! [`IntegratorForm::GainInsideIntegral`] the outer integrator accumulates
//! `ts ki(t) e_o`, so the speed schedule changes only the slope of the integral
//! and never jumps the rate reference, whatever the speed does. With
//! `GainOutsideIntegral` the reference is `ki(t) sum(ts e_o)` and moves with the
//! gain; this option exists so the simulator can compare the two (NOTES.md).
//!
//! **Region hysteresis.** Small → Large when `|w_ref| >= large_threshold_rad_s`;
//! Large → Small only when `|w_ref| < large_threshold_rad_s -
//! threshold_hysteresis_rad_s`. A switch changes `kp` (and `ki`) and is made
//! bumpless by re-initialising the outer integrator so the rate reference is
//! unchanged at that sample (for both integrator forms).
//!
//! **Rate limit.** The outer output limit is the inner reference limit; its
//! anti-windup keeps the outer integrator from winding up while the axis cannot
//! follow (e.g. while the amplifier saturates and the axis is at its top speed).

use crate::error::{ConfigError, non_negative, positive};
use crate::num::{saturate, tame};
use crate::pid::{AntiWindup, IntegratorForm, PidConfig, PidController};
use crate::schedule::KiSchedule;
use num_traits::Float;

/// Gains of the inertial cascade of one axis (eqs. 12-14, Figs. 5-7).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + num_traits::Float",
        deserialize = "T: serde::Deserialize<'de> + num_traits::Float"
    ))
)]
pub struct CascadeGains<T> {
    /// Inner PI proportional gain (V per rad/s = V·s/rad), eq. (12); `>= 0`.
    pub inner_kp_v_s_per_rad: T,
    /// Inner PI integral gain (V per rad), eq. (13); `>= 0`.
    pub inner_ki_v_per_rad: T,
    /// Anti-windup of the inner PI against the amplifier limit (Fig. 5).
    pub inner_anti_windup: AntiWindup<T>,
    /// Outer PI proportional gain in the large-reference region
    /// ((rad/s)/(rad/s), dimensionless); `>= 0`.
    pub outer_kp_large: T,
    /// Outer PI integral gain in the large-reference region (1/s); `>= 0`.
    pub outer_ki_large_per_s: T,
    /// Outer PI proportional gain in the small-reference region (dimensionless); `>= 0`.
    pub outer_kp_small: T,
    /// Outer integral gain in the small-reference region as a function of the
    /// axis speed (Fig. 7).
    pub outer_ki_schedule: KiSchedule<T>,
    /// `|w_ref|` at or above which the large-reference gains apply (rad/s); `> 0`.
    pub large_threshold_rad_s: T,
    /// Hysteresis below the threshold for the way back (rad/s);
    /// `0 <= h < large_threshold_rad_s`.
    pub threshold_hysteresis_rad_s: T,
    /// Limit of the outer output, the inner rate reference (rad/s); `> 0`.
    pub rate_limit_rad_s: T,
    /// Anti-windup of the outer PI against `rate_limit_rad_s`.
    pub outer_anti_windup: AntiWindup<T>,
    /// Where the outer (scheduled) `ki` enters; default inside the integral.
    pub outer_integrator_form: IntegratorForm,
}

/// Region of the outer gain schedule (Fig. 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CascadeRegion {
    /// `|w_ref|` large: fixed gains `(outer_kp_large, outer_ki_large_per_s)`.
    LargeReference,
    /// `|w_ref|` small or zero: `outer_kp_small`, speed-scheduled `ki`.
    SmallReference,
}

/// The inertial cascade of one axis (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeAxis<T> {
    gains: CascadeGains<T>,
    outer: PidController<T>,
    inner: PidController<T>,
    limit_v: T,
    region: CascadeRegion,
    switches: u32,
    last_output: T,
}

fn rename(e: ConfigError, kp: &'static str, ki: &'static str, aw: &'static str) -> ConfigError {
    let parameter = match e.parameter {
        "kp" => kp,
        "ki_per_s" => ki,
        "anti_windup.tracking_gain_per_s" => aw,
        other => other,
    };
    ConfigError { parameter, ..e }
}

impl<T: Float> CascadeAxis<T> {
    /// Validates the gains and builds the cascade at rest in the small-reference
    /// region. Errors name the [`CascadeGains`] field (`sample_time_s`,
    /// `limit_v` also validated, `> 0`).
    pub fn new(gains: CascadeGains<T>, sample_time_s: T, limit_v: T) -> Result<Self, ConfigError> {
        positive(sample_time_s, "sample_time_s")?;
        positive(limit_v, "limit_v")?;
        positive(gains.rate_limit_rad_s, "rate_limit_rad_s")?;
        positive(gains.large_threshold_rad_s, "large_threshold_rad_s")?;
        non_negative(
            gains.threshold_hysteresis_rad_s,
            "threshold_hysteresis_rad_s",
        )?;
        if gains.threshold_hysteresis_rad_s >= gains.large_threshold_rad_s {
            return Err(ConfigError::new(
                "threshold_hysteresis_rad_s",
                ">= 0 and < large_threshold_rad_s",
            ));
        }
        non_negative(gains.outer_kp_large, "outer_kp_large")?;
        non_negative(gains.outer_ki_large_per_s, "outer_ki_large_per_s")?;
        // The schedule is valid by construction (KiSchedule::from_points).
        let inner = PidController::new(PidConfig {
            kp: gains.inner_kp_v_s_per_rad,
            ki_per_s: gains.inner_ki_v_per_rad,
            kd_s: T::zero(),
            derivative_filter_s: T::zero(),
            output_min: -limit_v,
            output_max: limit_v,
            sample_time_s,
            anti_windup: gains.inner_anti_windup,
            integrator_form: IntegratorForm::GainInsideIntegral,
        })
        .map_err(|e| {
            rename(
                e,
                "inner_kp_v_s_per_rad",
                "inner_ki_v_per_rad",
                "inner_anti_windup.tracking_gain_per_s",
            )
        })?;
        let outer = PidController::new(PidConfig {
            kp: gains.outer_kp_small,
            ki_per_s: gains.outer_ki_schedule.ki_at(T::zero()),
            kd_s: T::zero(),
            derivative_filter_s: T::zero(),
            output_min: -gains.rate_limit_rad_s,
            output_max: gains.rate_limit_rad_s,
            sample_time_s,
            anti_windup: gains.outer_anti_windup,
            integrator_form: gains.outer_integrator_form,
        })
        .map_err(|e| {
            rename(
                e,
                "outer_kp_small",
                "outer_ki_schedule.ki_per_s",
                "outer_anti_windup.tracking_gain_per_s",
            )
        })?;
        Ok(Self {
            gains,
            outer,
            inner,
            limit_v,
            region: CascadeRegion::SmallReference,
            switches: 0,
            last_output: T::zero(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &CascadeGains<T> {
        &self.gains
    }

    /// Active region of the outer schedule.
    pub fn region(&self) -> CascadeRegion {
        self.region
    }

    /// Number of region switches since construction or reset.
    pub fn switch_count(&self) -> u32 {
        self.switches
    }

    /// The last command (V).
    pub fn output(&self) -> T {
        self.last_output
    }

    /// The last inner rate reference `r` (rad/s), the outer loop's output.
    pub fn rate_reference_rad_s(&self) -> T {
        self.outer.output()
    }

    /// The outer integral gain in use (1/s).
    pub fn outer_ki_per_s(&self) -> T {
        self.outer.config().ki_per_s
    }

    /// The outer PI (read only).
    pub fn outer(&self) -> &PidController<T> {
        &self.outer
    }

    /// The inner PI (read only).
    pub fn inner(&self) -> &PidController<T> {
        &self.inner
    }

    /// Back to rest in the small-reference region.
    pub fn reset(&mut self) {
        self.outer.reset();
        self.inner.reset();
        let ki0 = self.gains.outer_ki_schedule.ki_at(T::zero());
        self.outer
            .set_gains_unchecked(self.gains.outer_kp_small, ki0, T::zero());
        self.region = CascadeRegion::SmallReference;
        self.switches = 0;
        self.last_output = T::zero();
    }

    #[inline]
    fn region_gains(&self, region: CascadeRegion, speed: T) -> (T, T) {
        match region {
            CascadeRegion::LargeReference => {
                (self.gains.outer_kp_large, self.gains.outer_ki_large_per_s)
            }
            CascadeRegion::SmallReference => (
                self.gains.outer_kp_small,
                self.gains.outer_ki_schedule.ki_at(speed),
            ),
        }
    }

    /// Bumpless transfer into this mode: sets the region from `|w_ref|` (no
    /// hysteresis), the outer integrator so the rate reference equals the present
    /// axis rate (clamped to the rate limit), and the inner integrator so that
    /// the next step with this input returns `output_v` (clamped).
    pub fn initialize_output(
        &mut self,
        output_v: T,
        rate_setpoint_rad_s: T,
        gyro_rad_s: T,
        tach_rad_s: T,
    ) {
        let sp = tame(rate_setpoint_rad_s);
        let tach = tame(tach_rad_s);
        let e_o = tame(sp - tame(gyro_rad_s));
        self.region = if sp.abs() >= self.gains.large_threshold_rad_s {
            CascadeRegion::LargeReference
        } else {
            CascadeRegion::SmallReference
        };
        let (kp, ki) = self.region_gains(self.region, tach);
        self.outer.set_gains_unchecked(kp, ki, T::zero());
        let lim = self.gains.rate_limit_rad_s;
        self.outer
            .initialize_output(saturate(tach, -lim, lim), e_o, T::zero(), T::zero());
        // The reference the outer loop will actually give (exact even where the
        // outer integral cannot reach the target, e.g. ki = 0 outside the integral).
        let r = saturate(
            self.outer.unsaturated_output(e_o, T::zero(), T::zero()),
            -lim,
            lim,
        );
        self.inner
            .initialize_output(output_v, tame(r - tach), T::zero(), T::zero());
        self.last_output = saturate(output_v, -self.limit_v, self.limit_v);
    }

    /// One sample: inertial-rate setpoint `w_ref`, gyro rate, tachometer rate
    /// (all rad/s). Returns the amplifier command (V) within `±limit_v`.
    #[inline]
    pub fn step(&mut self, rate_setpoint_rad_s: T, gyro_rad_s: T, tach_rad_s: T) -> T {
        let sp = tame(rate_setpoint_rad_s);
        let tach = tame(tach_rad_s);
        let e_o = tame(sp - tame(gyro_rad_s));
        let mag = sp.abs();
        let next = match self.region {
            CascadeRegion::SmallReference if mag >= self.gains.large_threshold_rad_s => {
                CascadeRegion::LargeReference
            }
            CascadeRegion::LargeReference
                if mag
                    < self.gains.large_threshold_rad_s - self.gains.threshold_hysteresis_rad_s =>
            {
                CascadeRegion::SmallReference
            }
            r => r,
        };
        if next != self.region {
            let (kp, ki) = self.region_gains(next, tach);
            self.outer
                .retune_bumpless(kp, ki, T::zero(), e_o, T::zero(), T::zero());
            self.region = next;
            self.switches = self.switches.saturating_add(1);
        } else if self.region == CascadeRegion::SmallReference {
            self.outer
                .set_ki_unchecked(self.gains.outer_ki_schedule.ki_at(tach));
        }
        let r = self.outer.step_with_rate(e_o, T::zero());
        let u = self.inner.step_with_rate(tame(r - tach), T::zero());
        self.last_output = u;
        u
    }
}
