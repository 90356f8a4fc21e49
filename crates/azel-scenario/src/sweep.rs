//! A measured frequency response held against the design's model: runs the
//! sweep of `azel_sim::sweep` on a resolved scenario and evaluates, at every
//! measured frequency, the sampled closed loop `azel_design::loops` builds for the
//! same loop, gains and timing: `H(z) = C (z I - A)^-1 B` at `z = e^{j 2 pi f T}`.
//!
//! The model's plant is the swept axis's linear part: `v' = -a v + b u` with
//! `b = R K_tau / J` and `a = F_v / J` (`F_v` the mean of the two directions'
//! viscous coefficients; `a = 0` with `friction_model = "none"`), `J` the azimuth
//! inertia at the initial elevation or `I_yy2`. Which controller the model holds:
//!
//! | loop | model (`azel_design::loops`) |
//! |---|---|
//! | rate | `rate_pi`: the inner PI (12)-(13) on the tachometer |
//! | stabilization, cascade | `cascade_on` with the outer `K_p` of the region the injection's size selects and the schedule's moving-axis `K_i` (the design point `cascade_as_built` analyses) |
//! | stabilization, friction compensation | `gyro_pi` (the feed-forward left out: it is the nonlinear part) |
//! | position | `position`: the fine PID when the sweep stayed inside the ellipse (10), the PD when it stayed outside |
//!
//! Two independent computations meet here: the model from the transfer
//! functions by the delayed zero-order hold, the measurement from the simulated
//! signals by the H1 estimator. Friction off they agree to rounding
//! (`tests/sweep.rs`); with friction the coherence tells where they cannot.

use azel_control::InertialLaw;
use azel_design::loops::{self, SampledClosedLoop};
use azel_plant::FrictionModel;
use azel_sim::SimError;
use azel_sim::sweep::{SweepLoop, SweepMeasurement, SweepSettings, sweep};
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use crate::resolve::Resolved;

/// A point is trusted when its coherence is at least this (the bound).
pub const TRUSTED_COHERENCE: f64 = 0.95;

/// One frequency: measured and modelled (`--json` `points: [...]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Measured gain `20 log10 |H|`, dB.
    pub gain_db: f64,
    /// Measured phase, degrees (unwrapped along frequency, on the model's branch).
    pub phase_deg: f64,
    /// Coherence `gamma^2`.
    pub coherence: f64,
    /// The model's gain, dB.
    pub model_gain_db: f64,
    /// The model's phase, degrees (unwrapped along frequency).
    pub model_phase_deg: f64,
}

/// A sweep's result (`azel sweep --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    /// Scenario name.
    pub scenario: String,
    /// Version of azel.
    pub azel_version: String,
    /// The settings (loop, axis, amplitude, band, averaging, seed).
    pub settings: SweepSettings,
    /// `azimuth` or `elevation`.
    pub axis: String,
    /// Unit of the injection and the output.
    pub unit: String,
    /// Samples per period, transient periods, measured periods, realizations.
    pub period_samples: usize,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// The model in words.
    pub model: String,
    /// Every measured frequency.
    pub points: Vec<SweepPoint>,
    /// Points with coherence below [`TRUSTED_COHERENCE`].
    pub low_coherence_points: usize,
    /// Largest `|gain_db - model_gain_db|` over the trusted points, dB (NaN: none).
    pub max_gain_error_db: f64,
    /// Largest `|phase_deg - model_phase_deg|` over the trusted points, deg.
    pub max_phase_error_deg: f64,
    /// Samples at which the swept axis's amplifier saturated.
    pub saturated_samples: u64,
    /// What a reader must know about this measurement (saturation, region
    /// switches, a scheduled gain, low coherence).
    pub notes: Vec<String>,
}

/// `C (zI - A)^-1 B` at `z = e^{j w T}`.
pub fn closed_loop_response(l: &SampledClosedLoop, omega_rad_s: f64) -> Complex<f64> {
    let n = l.a.nrows();
    let z = Complex::from_polar(1.0, omega_rad_s * l.timing.sample_time_s);
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        let d = if i == j { z } else { Complex::new(0.0, 0.0) };
        d - Complex::new(l.a[(i, j)], 0.0)
    });
    let b = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(l.b[i], 0.0));
    match m.lu().solve(&b) {
        Some(x) => (0..n).map(|i| x[i] * l.c[i]).sum(),
        None => Complex::new(f64::NAN, f64::NAN),
    }
}

fn invalid(field: &str, value: &str, allowed: String) -> SimError {
    SimError::Invalid {
        field: field.into(),
        value: value.into(),
        allowed,
    }
}

/// The model of the swept loop and its description (module table), given what
/// the measurement saw: the position loop's samples `[fine, coarse]` (inside and
/// outside the ellipse) and the axis's RMS speed (for the note on a scheduled gain).
///
/// # Errors
/// [`SimError::Invalid`] when the loop cannot be modelled (the rate loop of the
/// friction-compensation law, a timing the design refuses).
pub fn model(
    resolved: &Resolved,
    settings: &SweepSettings,
    position_regions: [u64; 2],
    rms_rate_rad_s: f64,
) -> Result<(SampledClosedLoop, String, Vec<String>), SimError> {
    let s = &resolved.scenario;
    let axis = settings.axis;
    let Some(control) = resolved.spec.closed_loop() else {
        return Err(invalid(
            "[control]",
            "(open loop)",
            "a closed-loop scenario".into(),
        ));
    };
    let timing =
        crate::resolve::timing(s).map_err(|e| invalid("simulation", "(timing)", e.to_string()))?;
    let p = s.plant.axes()[axis];
    let j = if axis == 0 {
        s.plant.inertia.azimuth_kg_m2(s.initial.theta_rad)
    } else {
        s.plant.inertia.iyy2_kg_m2
    };
    let b = p.drive.axis_torque_per_volt() / j;
    let a = match s.plant.friction_model {
        FrictionModel::None => 0.0,
        _ => {
            0.5 * (p.friction.positive.viscous_nm_s_per_rad
                + p.friction.negative.viscous_nm_s_per_rad)
                / j
        }
    };
    let design_err = |e: azel_design::DesignError| invalid("model", "(the loop)", e.to_string());
    let mut notes = Vec::new();
    let (l, what) = match (settings.loop_kind, &control.config.inertial) {
        (SweepLoop::Rate, InertialLaw::Cascade(g)) => {
            let g = &g[axis];
            (
                loops::rate_pi(a, b, g.inner_kp_v_s_per_rad, g.inner_ki_v_per_rad, timing)
                    .map_err(design_err)?,
                format!(
                    "inner PI (12)-(13) on the tachometer around b/(s + a), b = {b:.4} rad/(V s^2), a = {a:.4} 1/s, sampled at {} s with a {} s delay",
                    timing.sample_time_s, timing.computation_delay_s
                ),
            )
        }
        (SweepLoop::Rate, InertialLaw::FrictionCompensation(_)) => {
            return Err(invalid(
                "--loop",
                "rate",
                "stabilization or position: the friction-compensation law has no tachometer loop"
                    .into(),
            ));
        }
        (SweepLoop::Stabilization, InertialLaw::Cascade(g)) => {
            let g = &g[axis];
            let large = settings.amplitude >= g.large_threshold_rad_s;
            let kp = if large {
                g.outer_kp_large
            } else {
                g.outer_kp_small
            };
            let pts = g.outer_ki_schedule.points();
            let ki = if large {
                g.outer_ki_large_per_s
            } else {
                pts.last().map_or(g.outer_ki_large_per_s, |p| p.ki_per_s)
            };
            let (lo, hi) = pts.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
                (lo.min(p.ki_per_s), hi.max(p.ki_per_s))
            });
            if !large && hi > lo {
                notes.push(format!(
                    "the outer K_i is scheduled on the axis speed ({lo:.4} to {hi:.4} 1/s, Fig. 7); \
                     the model holds the moving-axis K_i = {ki:.4} 1/s (the design point), the loop \
                     ran at K_i(|q_dot|) (RMS speed {:.4} rad/s) and differs where the integral acts",
                    rms_rate_rad_s
                ));
            }
            (
                loops::cascade_on(
                    a,
                    b,
                    &s.sensors.gyro,
                    [g.inner_kp_v_s_per_rad, g.inner_ki_v_per_rad],
                    [kp, ki],
                    timing,
                )
                .map_err(design_err)?,
                format!(
                    "cascade (Fig. 4): outer PI K_p = {kp:.4}, K_i = {ki:.4} 1/s on the gyro (4) around the inner PI on the tachometer around b/(s + a), b = {b:.4}, a = {a:.4}; output the axis rate"
                ),
            )
        }
        (SweepLoop::Stabilization, InertialLaw::FrictionCompensation(g)) => {
            let g = &g[axis];
            notes.push(
                "the model leaves out the friction feed-forward (its nonlinear part)".to_string(),
            );
            (
                loops::gyro_pi(
                    b,
                    a,
                    &s.sensors.gyro,
                    g.kp_v_s_per_rad,
                    g.ki_v_per_rad,
                    timing,
                )
                .map_err(design_err)?,
                format!(
                    "PI on the gyro (4) around b/(s + a), b = {b:.4}, a = {a:.4} (friction compensation's linear part); output the axis rate"
                ),
            )
        }
        (SweepLoop::Position, _) => {
            let g = &control.config.position[axis];
            let [fine, coarse] = position_regions;
            if fine > 0 && coarse > 0 {
                notes.push(format!(
                    "the position controller ran {fine} samples inside the ellipse (10) and {coarse} outside: \
                     the measurement mixes the fine PID and the PD (lower or raise --amplitude)"
                ));
            }
            if fine >= coarse {
                (
                    loops::position(
                        b,
                        a,
                        g.kp_fine_v_per_rad,
                        g.ki_fine_v_per_rad_s,
                        g.kd_fine_v_s_per_rad,
                        timing,
                    )
                    .map_err(design_err)?,
                    format!(
                        "fine PID inside the ellipse (10) around b/(s (s + a)), b = {b:.4}, a = {a:.4}; output the angle"
                    ),
                )
            } else {
                (
                    loops::position(b, a, g.kp_v_per_rad, 0.0, g.kd_v_s_per_rad, timing)
                        .map_err(design_err)?,
                    format!(
                        "PD (5) around b/(s (s + a)), b = {b:.4}, a = {a:.4}; output the angle"
                    ),
                )
            }
        }
    };
    Ok((l, what, notes))
}

/// The residual a transient may leave relative to the steady state.
const TRANSIENT_RESIDUAL: f64 = 1e-9;

/// The time the model's slowest closed-loop pole needs to decay to
/// [`TRANSIENT_RESIDUAL`] (both position models: which one runs is known only
/// after the sweep), in `[1, 60]` s; 1 s when the loop is unstable or unknown.
fn transient_s(resolved: &Resolved, settings: &SweepSettings) -> Result<f64, SimError> {
    let t = resolved.spec.simulation.sample_period_s();
    let probe = |regions: [u64; 2]| -> Option<f64> {
        model(resolved, settings, regions, 0.0)
            .ok()
            .map(|(l, _, _)| l.pole_radius())
    };
    let r = [probe([1, 0]), probe([0, 1])]
        .into_iter()
        .flatten()
        .fold(0.0f64, f64::max);
    if !(r > 0.0 && r < 1.0) {
        return Ok(1.0);
    }
    Ok((TRANSIENT_RESIDUAL.ln() / r.ln() * t).clamp(1.0, 60.0))
}

/// Unwraps a phase sequence (degrees) along its order.
fn unwrap_deg(phases: &mut [f64]) {
    for i in 1..phases.len() {
        while phases[i] - phases[i - 1] > 180.0 {
            phases[i] -= 360.0;
        }
        while phases[i] - phases[i - 1] < -180.0 {
            phases[i] += 360.0;
        }
    }
}

/// Sweeps the loop of `settings` on `resolved` and holds it against its model.
///
/// # Errors
/// As [`azel_sim::sweep::sweep`] and [`model`].
pub fn run(
    resolved: &Resolved,
    settings: &SweepSettings,
) -> Result<(SweepReport, SweepMeasurement), SimError> {
    let mut settings = *settings;
    if settings.transient_s.is_none() {
        settings.transient_s = Some(transient_s(resolved, &settings)?);
    }
    let settings = &settings;
    let m = sweep(&resolved.spec, settings)?;
    let (l, what, mut notes) = model(resolved, settings, m.position_regions, m.rms_rate_rad_s)?;
    let mut measured: Vec<f64> = m
        .points
        .iter()
        .map(|p| p.response[1].atan2(p.response[0]).to_degrees())
        .collect();
    let model_h: Vec<Complex<f64>> = m
        .points
        .iter()
        .map(|p| closed_loop_response(&l, core::f64::consts::TAU * p.frequency_hz))
        .collect();
    let mut model_phase: Vec<f64> = model_h.iter().map(|h| h.arg().to_degrees()).collect();
    unwrap_deg(&mut measured);
    unwrap_deg(&mut model_phase);
    // The measured curve on the model's branch (whole turns only).
    if let (Some(a), Some(b)) = (measured.first(), model_phase.first()) {
        let turns = ((b - a) / 360.0).round() * 360.0;
        measured.iter_mut().for_each(|p| *p += turns);
    }
    let points: Vec<SweepPoint> = m
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| SweepPoint {
            frequency_hz: p.frequency_hz,
            gain_db: 20.0 * p.response[0].hypot(p.response[1]).log10(),
            phase_deg: measured[i],
            coherence: p.coherence,
            model_gain_db: 20.0 * model_h[i].norm().log10(),
            model_phase_deg: model_phase[i],
        })
        .collect();
    let trusted: Vec<&SweepPoint> = points
        .iter()
        .filter(|p| p.coherence >= TRUSTED_COHERENCE)
        .collect();
    let worst = |f: &dyn Fn(&SweepPoint) -> f64| {
        if trusted.is_empty() {
            f64::NAN
        } else {
            trusted.iter().map(|p| f(p)).fold(0.0, f64::max)
        }
    };
    let max_gain_error_db = worst(&|p| (p.gain_db - p.model_gain_db).abs());
    let max_phase_error_deg = worst(&|p| {
        let d = (p.phase_deg - p.model_phase_deg).rem_euclid(360.0);
        d.min(360.0 - d)
    });
    let low: Vec<&SweepPoint> = points
        .iter()
        .filter(|p| p.coherence < TRUSTED_COHERENCE)
        .collect();
    if let (Some(first), Some(last)) = (low.first(), low.last()) {
        let min_c = low.iter().map(|p| p.coherence).fold(1.0, f64::min);
        notes.push(format!(
            "coherence below {TRUSTED_COHERENCE} at {} of {} points ({:.3} to {:.3} Hz, lowest {min_c:.3}): \
             the output there is not the linear response to the injection (friction, stiction, \
             a limit cycle, noise or saturation); those points are not to be trusted",
            low.len(),
            points.len(),
            first.frequency_hz,
            last.frequency_hz
        ));
    }
    if resolved.scenario.base_motion != azel_plant::BaseMotion::None {
        notes.push(
            "the base moves (base_motion): the loop's response to it is in the output too, \
             uncorrelated with the injection (it lowers the coherence); set base_motion kind = \"none\" \
             for a bench measurement"
                .to_string(),
        );
    }
    if m.saturated_samples > 0 {
        notes.push(format!(
            "the {} amplifier saturated at {} samples: lower --amplitude",
            azel_plant::AXIS_NAMES[settings.axis],
            m.saturated_samples
        ));
    }
    let report = SweepReport {
        scenario: resolved.scenario.name.clone(),
        azel_version: env!("CARGO_PKG_VERSION").to_string(),
        settings: *settings,
        axis: azel_plant::AXIS_NAMES[settings.axis].to_string(),
        unit: settings.loop_kind.unit().to_string(),
        period_samples: m.schedule.period_samples,
        simulated_s: m.schedule.samples() as f64 / resolved.spec.simulation.control_rate_hz,
        model: what,
        low_coherence_points: low.len(),
        points,
        max_gain_error_db,
        max_phase_error_deg,
        saturated_samples: m.saturated_samples,
        notes,
    };
    Ok((report, m))
}
