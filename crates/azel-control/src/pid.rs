//! Discrete PI/PID block with output saturation, selectable anti-windup and
//! bumpless re-initialisation: the building block of every loop in this crate
//! (position mode eq. 5 and its fine controller, the inertial cascade of
//! Section 3.2 / Figs. 4-5, the friction-compensation loop).
//!
//! # Law
//!
//! With error `e = r - y`, measurement rate `y_dot`, feed-forward `f` and
//! sample time `ts`, one step computes
//!
//! ```text
//! v = kp e + I - kd y_dot + f          (unsaturated)
//! u = clamp(v, output_min, output_max)  (returned)
//! ```
//!
//! and then advances the integral term `I`. Units: the gains are in output units
//! per input unit (`kp`), per input unit and second (`ki_per_s`), and per input
//! unit per second (`kd_s`); the axis-level gain structs of this crate name the
//! physical units (V/rad, V/(rad s), ...).
//!
//! # Numerical choices
//!
//! **Discretisation.** The integrator is forward Euler: `I[k+1] = I[k] + ts ki e[k]`.
//! The command at sample `k` uses `I[k]`, so it depends on the current error only
//! through `kp`: no algebraic loop, and the exact recursion is simple to check by
//! hand (see the tests). At 1 kHz and the loop bandwidths of the paper the
//! difference from Tustin is far below the sensor noise.
//!
//! **Integrator form** ([`IntegratorForm`], NOTES.md "where a scheduled Ki enters").
//! `GainInsideIntegral` (default) stores `I = sum(ts ki e)`, in output units: a
//! change of `ki` changes only the slope of `I`, never the command, so a Ki
//! schedule (Fig. 7) is bumpless by construction. `GainOutsideIntegral` stores
//! `S = sum(ts e)` and uses `I = ki S`: the command jumps when `ki` moves, but the
//! integral does not "remember" past gains. Both are offered so the simulator can
//! compare them; re-initialisation ([`PidController::initialize_output`]) works
//! for both (for `GainOutsideIntegral` only while `ki > 0`).
//!
//! **Anti-windup** ([`AntiWindup`]). Back-calculation (Åström & Hägglund) adds
//! `ts kt (u - v)` to `I` each step, so while saturated `I` relaxes towards the
//! value that puts `v` on the limit, with time constant `1/kt`. `kt ts <= 1` is
//! required so the discrete relaxation does not overshoot. Conditional
//! integration (clamping) freezes `I` while the output is saturated *and* the
//! error drives further into saturation (`v > max` and `e > 0`, or `v < min` and
//! `e < 0`); it needs no tuning. `None` is for comparison tests only.
//!
//! **Derivative on the measurement.** The D term acts on `y_dot`, not on `e_dot`,
//! so a step of the setpoint does not kick the command. [`PidController::step`]
//! differentiates the measurement by a backward difference followed by an
//! optional first-order low-pass (time constant `derivative_filter_s`,
//! discretised by backward Euler, `a = ts / (tf + ts)`, stable for any `ts`);
//! [`PidController::step_with_rate`] takes a measured rate (a tachometer) as is.
//!
//! **Safety net.** The integral state is kept finite and within
//! `±1e4 max(|output_min|, |output_max|)`; an update that would be NaN is skipped.
//! This is not an anti-windup scheme (it only guarantees finiteness with
//! `AntiWindup::None` and absurd inputs).

use crate::error::{ConfigError, finite, non_negative, positive};
use crate::num::{big, lit, saturate, tame};
use num_traits::Float;

/// Anti-windup scheme of a [`PidController`] (Fig. 5).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum AntiWindup<T> {
    /// No anti-windup (for comparison only: the integrator winds up).
    None,
    /// Back-calculation: `I += ts (ki e + kt (u_sat - u_unsat))`.
    BackCalculation {
        /// Tracking gain `kt` in 1/s; requires `0 < kt <= 1 / sample_time_s`.
        tracking_gain_per_s: T,
    },
    /// Conditional integration (clamping): hold `I` while saturated and the error
    /// drives further into saturation.
    ConditionalIntegration,
}

/// Where the integral gain enters (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum IntegratorForm {
    /// `I = sum(ts ki e)`: a gain change never jumps the command (default).
    #[default]
    GainInsideIntegral,
    /// `I = ki sum(ts e)`: the command jumps when `ki` changes.
    GainOutsideIntegral,
}

/// Parameters of a [`PidController`]. Plain data; validated by [`PidController::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PidConfig<T> {
    /// Proportional gain (output units per input unit), `>= 0`.
    pub kp: T,
    /// Integral gain (output units per input unit per second), `>= 0`.
    pub ki_per_s: T,
    /// Derivative gain on the measurement rate (output units per input unit per
    /// second of rate, i.e. output·s/input), `>= 0`.
    pub kd_s: T,
    /// Time constant of the first-order filter on the differenced measurement
    /// (s), `>= 0`; 0 disables the filter. Used by [`PidController::step`] only.
    pub derivative_filter_s: T,
    /// Lower output limit, finite, `< output_max`.
    pub output_min: T,
    /// Upper output limit, finite, `> output_min`.
    pub output_max: T,
    /// Sample time `ts` (s), `> 0`.
    pub sample_time_s: T,
    /// Anti-windup scheme.
    pub anti_windup: AntiWindup<T>,
    /// Where `ki` enters.
    pub integrator_form: IntegratorForm,
}

impl<T: Float> PidConfig<T> {
    /// A PI configuration with symmetric limits `±limit`, no derivative action,
    /// conditional-integration anti-windup and the gain inside the integral.
    pub fn pi(kp: T, ki_per_s: T, limit: T, sample_time_s: T) -> Self {
        Self {
            kp,
            ki_per_s,
            kd_s: T::zero(),
            derivative_filter_s: T::zero(),
            output_min: -limit,
            output_max: limit,
            sample_time_s,
            anti_windup: AntiWindup::ConditionalIntegration,
            integrator_form: IntegratorForm::GainInsideIntegral,
        }
    }
}

/// Validates the anti-windup parameters against the sample time.
pub(crate) fn validate_anti_windup<T: Float>(
    aw: &AntiWindup<T>,
    sample_time_s: T,
    parameter: &'static str,
) -> Result<(), ConfigError> {
    if let AntiWindup::BackCalculation {
        tracking_gain_per_s,
    } = *aw
    {
        positive(tracking_gain_per_s, parameter)?;
        if tracking_gain_per_s * sample_time_s > T::one() {
            return Err(ConfigError::new(parameter, "> 0 and <= 1 / sample_time_s"));
        }
    }
    Ok(())
}

/// Discrete PI/PID controller with saturation and anti-windup (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidController<T> {
    cfg: PidConfig<T>,
    /// `I` (output units) or `S` (input·s), depending on the integrator form.
    state: T,
    /// Previous measurement for [`Self::step`]; `None` before the first sample.
    prev_measurement: Option<T>,
    /// Filtered measurement rate for [`Self::step`].
    rate_filtered: T,
    /// Derivative filter coefficient `ts / (tf + ts)`.
    filter_a: T,
    /// Bound of the integral term (safety net).
    integral_bound: T,
    last_output: T,
}

impl<T: Float> PidController<T> {
    /// Validates `cfg` and builds a controller at rest (`I = 0`).
    ///
    /// Errors name the field: `kp`, `ki_per_s`, `kd_s` must be finite and `>= 0`;
    /// `derivative_filter_s >= 0`; `sample_time_s > 0`; `output_min < output_max`,
    /// both finite; back-calculation `0 < tracking_gain_per_s <= 1/sample_time_s`.
    pub fn new(cfg: PidConfig<T>) -> Result<Self, ConfigError> {
        non_negative(cfg.kp, "kp")?;
        non_negative(cfg.ki_per_s, "ki_per_s")?;
        non_negative(cfg.kd_s, "kd_s")?;
        non_negative(cfg.derivative_filter_s, "derivative_filter_s")?;
        positive(cfg.sample_time_s, "sample_time_s")?;
        finite(cfg.output_min, "output_min")?;
        finite(cfg.output_max, "output_max")?;
        if cfg.output_min >= cfg.output_max {
            return Err(ConfigError::new("output_max", "> output_min"));
        }
        validate_anti_windup(
            &cfg.anti_windup,
            cfg.sample_time_s,
            "anti_windup.tracking_gain_per_s",
        )?;
        let ts = cfg.sample_time_s;
        let scale = cfg.output_min.abs().max(cfg.output_max.abs());
        Ok(Self {
            cfg,
            state: T::zero(),
            prev_measurement: None,
            rate_filtered: T::zero(),
            filter_a: ts / (cfg.derivative_filter_s + ts),
            integral_bound: tame(scale * lit(1e4)),
            last_output: T::zero(),
        })
    }

    /// The configuration (with the current gains).
    pub fn config(&self) -> &PidConfig<T> {
        &self.cfg
    }

    /// The last command returned by a step (0 after construction or reset).
    pub fn output(&self) -> T {
        self.last_output
    }

    /// The integral term `I` in output units (for `GainOutsideIntegral`, `ki S`).
    pub fn integral_term(&self) -> T {
        match self.cfg.integrator_form {
            IntegratorForm::GainInsideIntegral => self.state,
            IntegratorForm::GainOutsideIntegral => tame(self.cfg.ki_per_s * self.state),
        }
    }

    /// Clears all state (integrator, derivative memory, last output).
    pub fn reset(&mut self) {
        self.state = T::zero();
        self.prev_measurement = None;
        self.rate_filtered = T::zero();
        self.last_output = T::zero();
    }

    /// Changes the gains without touching the state (not bumpless if `kp` or
    /// `kd` change, nor for `ki` with `GainOutsideIntegral`). Gains must be
    /// finite and `>= 0`.
    pub fn set_gains(&mut self, kp: T, ki_per_s: T, kd_s: T) -> Result<(), ConfigError> {
        non_negative(kp, "kp")?;
        non_negative(ki_per_s, "ki_per_s")?;
        non_negative(kd_s, "kd_s")?;
        self.set_gains_unchecked(kp, ki_per_s, kd_s);
        Ok(())
    }

    /// Sets gains already validated by the caller (crate-internal schedules).
    #[inline]
    pub(crate) fn set_gains_unchecked(&mut self, kp: T, ki_per_s: T, kd_s: T) {
        self.cfg.kp = kp;
        self.cfg.ki_per_s = ki_per_s;
        self.cfg.kd_s = kd_s;
    }

    /// Sets only `ki` (already validated); used by the Ki schedule every step.
    #[inline]
    pub(crate) fn set_ki_unchecked(&mut self, ki_per_s: T) {
        self.cfg.ki_per_s = ki_per_s;
    }

    /// Bumpless gain change: the command the *old* gains give at the present
    /// input (`error`, `measurement_rate`, `feedforward`) is computed, the gains are
    /// changed and the integrator is re-initialised so the *new* gains give the
    /// same command at that input. Call it before the step of the same sample.
    pub fn set_gains_bumpless(
        &mut self,
        kp: T,
        ki_per_s: T,
        kd_s: T,
        error: T,
        measurement_rate: T,
        feedforward: T,
    ) -> Result<(), ConfigError> {
        non_negative(kp, "kp")?;
        non_negative(ki_per_s, "ki_per_s")?;
        non_negative(kd_s, "kd_s")?;
        self.retune_bumpless(kp, ki_per_s, kd_s, error, measurement_rate, feedforward);
        Ok(())
    }

    /// [`Self::set_gains_bumpless`] for gains already validated by the caller.
    pub(crate) fn retune_bumpless(
        &mut self,
        kp: T,
        ki_per_s: T,
        kd_s: T,
        error: T,
        measurement_rate: T,
        feedforward: T,
    ) {
        let u = self.saturated(self.unsaturated_output(error, measurement_rate, feedforward));
        self.set_gains_unchecked(kp, ki_per_s, kd_s);
        self.initialize_output(u, error, measurement_rate, feedforward);
    }

    /// The unsaturated command `kp e + I - kd rate + f` with the present state,
    /// without advancing anything.
    #[inline]
    pub fn unsaturated_output(&self, error: T, measurement_rate: T, feedforward: T) -> T {
        tame(self.cfg.kp * error) + self.integral_term() - tame(self.cfg.kd_s * measurement_rate)
            + tame(feedforward)
    }

    #[inline]
    fn saturated(&self, v: T) -> T {
        saturate(v, self.cfg.output_min, self.cfg.output_max)
    }

    /// Bumpless transfer: sets the integrator so that the next step with this
    /// input (`error`, `measurement_rate`, `feedforward`) returns `output`
    /// (clamped to the limits). The integral term is kept within the safety
    /// bound, so an unreachable `output` is approached as closely as that allows.
    /// With `GainOutsideIntegral` and `ki = 0` the integral has no effect and
    /// the state is set to 0.
    pub fn initialize_output(&mut self, output: T, error: T, measurement_rate: T, feedforward: T) {
        let target = self.saturated(output);
        let rest =
            tame(self.cfg.kp * error) - tame(self.cfg.kd_s * measurement_rate) + tame(feedforward);
        let i = tame(target - rest)
            .max(-self.integral_bound)
            .min(self.integral_bound);
        self.state = match self.cfg.integrator_form {
            IntegratorForm::GainInsideIntegral => i,
            IntegratorForm::GainOutsideIntegral => {
                if self.cfg.ki_per_s > T::zero() {
                    tame(i / self.cfg.ki_per_s)
                } else {
                    T::zero()
                }
            }
        };
        self.last_output = target;
    }

    /// One sample with setpoint `setpoint` and measurement `measurement`; the
    /// derivative acts on the (filtered) backward difference of the measurement.
    /// Returns the saturated command.
    pub fn step(&mut self, setpoint: T, measurement: T) -> T {
        let raw_rate = match self.prev_measurement {
            Some(prev) => tame((measurement - prev) / self.cfg.sample_time_s),
            None => T::zero(),
        };
        self.prev_measurement = Some(measurement);
        self.rate_filtered =
            tame(self.rate_filtered + self.filter_a * (raw_rate - self.rate_filtered));
        let rate = self.rate_filtered;
        self.update(tame(setpoint - measurement), rate, T::zero())
    }

    /// One sample with a given error and a measured rate of the measurement (e.g.
    /// a tachometer for `u = kp e - kd q_dot`, eq. 5). Returns the saturated command.
    #[inline]
    pub fn step_with_rate(&mut self, error: T, measurement_rate: T) -> T {
        self.update(error, measurement_rate, T::zero())
    }

    /// As [`Self::step_with_rate`], with a feed-forward term added *inside* the
    /// saturation, so anti-windup acts on the total command.
    #[inline]
    pub fn step_with_feedforward(&mut self, error: T, measurement_rate: T, feedforward: T) -> T {
        self.update(error, measurement_rate, feedforward)
    }

    #[inline]
    fn update(&mut self, error: T, rate: T, feedforward: T) -> T {
        let e = tame(error);
        let v = self.unsaturated_output(e, rate, feedforward);
        let u = self.saturated(v);
        let ts = self.cfg.sample_time_s;
        let ki = self.cfg.ki_per_s;
        let old = self.state;
        let inside = self.cfg.integrator_form == IntegratorForm::GainInsideIntegral;
        // Increment of the state from the error alone.
        let inc_e = if inside {
            tame(ts * ki * e)
        } else {
            tame(ts * e)
        };
        let new = match self.cfg.anti_windup {
            AntiWindup::None => old + inc_e,
            AntiWindup::BackCalculation {
                tracking_gain_per_s: kt,
            } => {
                let back = tame(ts * kt * (u - v));
                if inside {
                    old + inc_e + back
                } else if ki > T::zero() {
                    old + inc_e + tame(back / ki)
                } else {
                    old + inc_e
                }
            }
            AntiWindup::ConditionalIntegration => {
                let driving_up = v > self.cfg.output_max && e > T::zero();
                let driving_down = v < self.cfg.output_min && e < T::zero();
                if driving_up || driving_down {
                    old
                } else {
                    old + inc_e
                }
            }
        };
        self.state = self.bound_state(new, old);
        self.last_output = u;
        u
    }

    /// Keeps the state finite and the integral term within the safety bound.
    #[inline]
    fn bound_state(&self, new: T, old: T) -> T {
        let x = if new.is_nan() { old } else { new };
        let b = match self.cfg.integrator_form {
            IntegratorForm::GainInsideIntegral => self.integral_bound,
            IntegratorForm::GainOutsideIntegral => {
                if self.cfg.ki_per_s > T::zero() {
                    tame(self.integral_bound / self.cfg.ki_per_s)
                } else {
                    big()
                }
            }
        };
        x.max(-b).min(b)
    }
}
