//! Measured frequency response, as a bench analyser measures it: a known
//! excitation is added at a loop's reference summing junction, the loop runs in
//! the simulation with the controller as built (`azel-control`), and the response
//! of the loop's measured output is estimated from the recorded signals alone.
//!
//! # Loops and signals
//!
//! | loop | controller run | injection `x` (added to) | output `y` |
//! |---|---|---|---|
//! | [`SweepLoop::Rate`] | the cascade's inner PI alone (the tachometer loop) | its rate reference, rad/s | tachometer, rad/s |
//! | [`SweepLoop::Stabilization`] | the inertial mode (cascade or friction compensation) | the inertial-rate setpoint, rad/s | tachometer, rad/s |
//! | [`SweepLoop::Position`] | the position mode (PD, ellipse, fine PID) | the angle setpoint, about the initial angle, rad | encoder minus the initial angle, rad |
//!
//! The other axis holds still under its own loop of the same kind (zero rate,
//! zero inertial rate, its initial angle). `x` and `y` are sampled at the
//! controller's instants `t_k`, so the estimate is the sampled closed loop
//! `Y(z)/X(z)` at `z = e^{j w T}`, the object `azel_design::loops` models.
//! The stabilization loop's output is the axis rate, which on a still base is the
//! inertial rate the loop holds (without the gyro's own lag).
//!
//! # Excitation: random-phase multisines
//!
//! A sum of `L` cosines on the harmonics `h_i f_0` of one period of `N` samples
//! (`f_0 = f_s / N = min_hz`), log-spaced up to `max_hz`, equal amplitudes (the
//! signal's RMS is `amplitude`), phases uniform in `[0, 2 pi)` and drawn anew for
//! each of `R` realizations (Pintelon and Schoukens, *System Identification: A
//! Frequency Domain Approach*, 2nd ed., ch. 3-4). Why a multisine and not a
//! sine sweep or noise: each excited line is exactly periodic in the record, so
//! its DFT over whole periods has no leakage and needs no window; on a linear
//! loop the estimate is exact to rounding, which is what lets a test hold it
//! against the model at every point. Why random phases, redrawn: a nonlinearity
//! (friction, stiction, saturation) adds to the excited lines a part that changes
//! with the phases, so the realizations disagree and the coherence falls where
//! the nonlinearity matters, as a bench analyser's coherence with noise
//! excitation does; a single periodic signal would hide it.
//!
//! Each realization runs `T_r` transient periods (at least one, and at least
//! `transient_s`; discarded: the switch between realizations and the start-up)
//! and then `P` measured periods. What is left of the transient after them
//! biases the estimate: a closed-loop pole of modulus `r` leaves `r^n` after `n`
//! samples, which is why `azel_scenario::sweep::run` sizes `transient_s` from the
//! model's slowest pole.
//!
//! # Estimator (H1 with coherence)
//!
//! Over the `M = R P` measured periods `m`, with `X_m(h)`, `Y_m(h)` the DFT lines:
//! `H(h) = sum_m conj(X_m) Y_m / sum_m |X_m|^2` (H1: unbiased by output noise) and
//! the coherence `gamma^2(h) = |sum_m conj(X_m) Y_m|^2 / (sum_m |X_m|^2 sum_m |Y_m|^2)`,
//! 1 for a linear noise-free loop and below 1 where noise, a limit cycle that is not
//! synchronous with the excitation, or the nonlinearity's phase-dependent part
//! enters `Y`.
//!
//! Cost: `R (T_r + P) N` controller samples (24,000 by default at 1 kHz, 24 s
//! simulated); the DFTs are `2 M L N` multiply-adds on a twiddle table.

use azel_control::{
    InertialLaw, PidConfig, PidController, PlatformController, PositionRegion, Setpoint,
};
use azel_plant::noise::NoiseSeed;
use serde::{Deserialize, Serialize};

use crate::command::{CommandSource, Measurements};
use crate::run::simulate_with;
use crate::setup::{ClosedLoopSpec, RunSpec};
use crate::{RunOutput, SimError};

/// The loop a sweep measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepLoop {
    /// The inner rate loop on the tachometer (the cascade's inner PI alone).
    Rate,
    /// The inertial-rate (gyro) loop around it: the inertial mode as built.
    Stabilization,
    /// The position loop on the encoder: the position mode as built.
    Position,
}

impl SweepLoop {
    /// Every loop, in the order the CLI lists them.
    pub const ALL: [SweepLoop; 3] = [
        SweepLoop::Rate,
        SweepLoop::Stabilization,
        SweepLoop::Position,
    ];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SweepLoop::Rate => "rate",
            SweepLoop::Stabilization => "stabilization",
            SweepLoop::Position => "position",
        }
    }

    /// The loop of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The unit of the injection and the output.
    pub fn unit(self) -> &'static str {
        match self {
            SweepLoop::Rate | SweepLoop::Stabilization => "rad/s",
            SweepLoop::Position => "rad",
        }
    }

    /// The default RMS of the injection: 0.02 rad/s for the rate loops (on the
    /// paper's static friction the elevation rate loop then keeps a mean coherence
    /// of 0.996, against 0.80 at 0.003 rad/s, where the axis sticks; and the
    /// amplifier stays far from its limit), 1 mrad for the position loop (five
    /// times the 0.2 mrad precision, inside the paper design's 3.1 mrad ellipse).
    pub fn default_amplitude(self) -> f64 {
        match self {
            SweepLoop::Rate | SweepLoop::Stabilization => 0.02,
            SweepLoop::Position => 1e-3,
        }
    }
}

/// What to inject and how to average (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweepSettings {
    /// The loop.
    #[serde(rename = "loop")]
    pub loop_kind: SweepLoop,
    /// Axis index: 0 azimuth, 1 elevation.
    pub axis: usize,
    /// RMS of the injected multisine, in the loop's unit ([`SweepLoop::unit`]).
    pub amplitude: f64,
    /// Lowest frequency, Hz: the period `N = round(control_rate / min_hz)` samples.
    pub min_hz: f64,
    /// Highest frequency, Hz (below the Nyquist frequency).
    pub max_hz: f64,
    /// Frequencies asked for, log-spaced (fewer when the low ones share a harmonic).
    pub lines: usize,
    /// Measured periods per realization.
    pub periods: u32,
    /// Phase realizations.
    pub realizations: u32,
    /// Seed of the random phases.
    pub seed: u64,
    /// Discarded time at the start of each realization, s (whole periods, at
    /// least one); `None`: 1 s. `azel_scenario::sweep::run` sets it from the
    /// model's slowest closed-loop pole when it is `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transient_s: Option<f64>,
}

impl SweepSettings {
    /// The defaults for `loop_kind` on `axis`: 0.5 Hz to 150 Hz (or 0.4 of the
    /// control rate), 30 lines, 2 periods, 4 realizations, seed 2026.
    pub fn new(loop_kind: SweepLoop, axis: usize, control_rate_hz: f64) -> Self {
        SweepSettings {
            loop_kind,
            axis,
            amplitude: loop_kind.default_amplitude(),
            min_hz: 0.5,
            max_hz: 150f64.min(0.4 * control_rate_hz),
            lines: 30,
            periods: 2,
            realizations: 4,
            seed: crate::setup::DEFAULT_SEED,
            transient_s: None,
        }
    }

    /// Checks the settings against the control rate.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the option (`--amplitude`, ...), its value
    /// and the allowed range.
    pub fn validate(&self, control_rate_hz: f64) -> Result<(), SimError> {
        let bad = |field: &str, value: String, allowed: String| SimError::Invalid {
            field: field.into(),
            value,
            allowed,
        };
        if self.axis > 1 {
            return Err(bad(
                "--axis",
                self.axis.to_string(),
                "azimuth or elevation".into(),
            ));
        }
        let max_amplitude = match self.loop_kind {
            SweepLoop::Position => 0.1,
            _ => 10.0,
        };
        if !(self.amplitude.is_finite() && self.amplitude > 0.0 && self.amplitude <= max_amplitude)
        {
            return Err(bad(
                "--amplitude",
                self.amplitude.to_string(),
                format!("an RMS in (0, {max_amplitude}] {}", self.loop_kind.unit()),
            ));
        }
        let nyquist = 0.5 * control_rate_hz;
        let min_low = control_rate_hz / 200_000.0;
        if !(self.min_hz.is_finite() && self.min_hz >= min_low && self.min_hz < nyquist) {
            return Err(bad(
                "--min-hz",
                self.min_hz.to_string(),
                format!(
                    "a frequency in [{min_low}, {nyquist}) Hz (a period of at most 200000 samples)"
                ),
            ));
        }
        if !(self.max_hz.is_finite() && self.max_hz > self.min_hz && self.max_hz < nyquist) {
            return Err(bad(
                "--max-hz",
                self.max_hz.to_string(),
                format!(
                    "a frequency in ({}, {nyquist}) Hz: above --min-hz, below the Nyquist frequency",
                    self.min_hz
                ),
            ));
        }
        if !(1..=200).contains(&self.lines) {
            return Err(bad("--lines", self.lines.to_string(), "1 to 200".into()));
        }
        if !(1..=100).contains(&self.periods) {
            return Err(bad(
                "--periods",
                self.periods.to_string(),
                "1 to 100".into(),
            ));
        }
        if !(1..=100).contains(&self.realizations) {
            return Err(bad(
                "--realizations",
                self.realizations.to_string(),
                "1 to 100".into(),
            ));
        }
        if let Some(t) = self.transient_s
            && !(t.is_finite() && (0.0..=600.0).contains(&t))
        {
            return Err(bad(
                "--transient-s",
                t.to_string(),
                "a time in [0, 600] s".into(),
            ));
        }
        Ok(())
    }
}

/// A random-phase multisine (module doc), its lines on the harmonics of one period.
#[derive(Debug, Clone, PartialEq)]
pub struct Multisine {
    /// Samples per period `N`.
    pub period_samples: usize,
    /// The excited harmonics `h` (frequency `h f_s / N`), increasing.
    pub harmonics: Vec<usize>,
    /// The amplitude of each line (all equal): `amplitude sqrt(2 / L)`.
    pub line_amplitude: f64,
    /// Phases, rad: `phases[r][i]` of line `i` in realization `r`.
    pub phases: Vec<Vec<f64>>,
}

impl Multisine {
    /// The multisine of validated `settings` at `control_rate_hz`.
    pub fn new(settings: &SweepSettings, control_rate_hz: f64) -> Self {
        let n = (control_rate_hz / settings.min_hz).round().max(2.0) as usize;
        let f0 = control_rate_hz / n as f64;
        let top = ((settings.max_hz / f0).floor() as usize).clamp(1, (n - 1) / 2);
        let mut harmonics: Vec<usize> = (0..settings.lines)
            .map(|i| {
                let x = if settings.lines == 1 {
                    0.0
                } else {
                    i as f64 / (settings.lines - 1) as f64
                };
                ((top as f64).powf(x).round() as usize).clamp(1, top)
            })
            .collect();
        harmonics.dedup();
        let lines = harmonics.len();
        let mut stream = NoiseSeed(settings.seed).stream("sweep-phases");
        let phases = (0..settings.realizations)
            .map(|_| {
                (0..lines)
                    .map(|_| core::f64::consts::TAU * stream.uniform())
                    .collect()
            })
            .collect();
        Multisine {
            period_samples: n,
            harmonics,
            line_amplitude: settings.amplitude * (2.0 / lines as f64).sqrt(),
            phases,
        }
    }

    /// The value at sample `n` of realization `r`.
    pub fn value(&self, r: usize, n: usize) -> f64 {
        let m = (n % self.period_samples) as f64 / self.period_samples as f64;
        self.harmonics
            .iter()
            .zip(&self.phases[r])
            .map(|(&h, &p)| (core::f64::consts::TAU * h as f64 * m + p).cos())
            .sum::<f64>()
            * self.line_amplitude
    }

    /// The frequency of line `i`, Hz.
    pub fn frequency_hz(&self, i: usize, control_rate_hz: f64) -> f64 {
        self.harmonics[i] as f64 * control_rate_hz / self.period_samples as f64
    }
}

/// The layout of a sweep's record: realizations of transient then measured periods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SweepSchedule {
    /// Samples per period `N`.
    pub period_samples: usize,
    /// Discarded periods at the start of each realization.
    pub transient_periods: usize,
    /// Measured periods per realization.
    pub periods: usize,
    /// Realizations.
    pub realizations: usize,
}

impl SweepSchedule {
    /// Samples per realization.
    pub fn block_samples(&self) -> usize {
        (self.transient_periods + self.periods) * self.period_samples
    }

    /// Samples of the whole record.
    pub fn samples(&self) -> usize {
        self.realizations * self.block_samples()
    }
}

/// One measured frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasuredPoint {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// The H1 estimate `[re, im]` of `Y/X`.
    pub response: [f64; 2],
    /// Coherence `gamma^2` in `[0, 1]`.
    pub coherence: f64,
}

/// What a sweep measured, and how the loop behaved meanwhile.
#[derive(Debug, Clone)]
pub struct SweepMeasurement {
    /// The settings.
    pub settings: SweepSettings,
    /// The record's layout.
    pub schedule: SweepSchedule,
    /// One point per excited line.
    pub points: Vec<MeasuredPoint>,
    /// Samples at which the swept axis's command sat at its amplifier limit.
    pub saturated_samples: u64,
    /// Position loop: samples in the fine region (inside the ellipse) and in the
    /// coarse (PD) region; zeros for the rate loops.
    pub position_regions: [u64; 2],
    /// RMS of the swept axis's tachometer rate over the measured periods, rad/s.
    pub rms_rate_rad_s: f64,
    /// The simulated run (its trace: the whole record).
    pub run: RunOutput,
}

enum Law {
    /// The inner PIs of both axes.
    Rate(Box<[PidController<f64>; 2]>),
    /// The platform controller.
    Platform(Box<PlatformController<f64>>),
}

/// The injecting command source: the chosen loop with the multisine added at its
/// reference, recording `x` and `y` at each sample (into buffers allocated
/// before the loop).
struct Injector<'a> {
    law: Law,
    kind: SweepLoop,
    axis: usize,
    hold_rad: [f64; 2],
    limit_v: [f64; 2],
    signal: &'a [f64],
    rate_hz: f64,
    k: usize,
    y: Vec<f64>,
    saturated: u64,
    regions: [u64; 2],
}

impl CommandSource for Injector<'_> {
    fn command(&mut self, _t_s: f64, m: &Measurements) -> [f64; 2] {
        let x = self.signal.get(self.k).copied().unwrap_or(0.0);
        let mut r = [0.0; 2];
        r[self.axis] = x;
        let u = match &mut self.law {
            Law::Rate(pid) => [
                pid[0].step_with_rate(r[0] - m.tach_rad_s[0], 0.0),
                pid[1].step_with_rate(r[1] - m.tach_rad_s[1], 0.0),
            ],
            Law::Platform(c) => match self.kind {
                SweepLoop::Position => {
                    let sp = [self.hold_rad[0] + r[0], self.hold_rad[1] + r[1]];
                    let u = c.step(m, &Setpoint::Position(sp));
                    let fine = c.position_axes()[self.axis].region() == PositionRegion::Fine;
                    self.regions[usize::from(!fine)] += 1;
                    u
                }
                _ => c.step(m, &Setpoint::InertialRate(r)),
            },
        };
        let y = match self.kind {
            SweepLoop::Position => m.encoder_rad[self.axis] - self.hold_rad[self.axis],
            _ => m.tach_rad_s[self.axis],
        };
        if self.y.len() < self.y.capacity() {
            self.y.push(y);
        }
        if u[self.axis].abs() >= self.limit_v[self.axis] * (1.0 - 1e-12) {
            self.saturated += 1;
        }
        self.k += 1;
        u
    }

    fn setpoint(&self, t_s: f64) -> [f64; 2] {
        let k = (t_s * self.rate_hz).round() as usize;
        let x = self.signal.get(k).copied().unwrap_or(0.0);
        let mut r = [0.0; 2];
        r[self.axis] = x;
        if self.kind == SweepLoop::Position {
            [self.hold_rad[0] + r[0], self.hold_rad[1] + r[1]]
        } else {
            r
        }
    }
}

/// The inner PI of a cascade axis, as `azel_control::CascadeAxis` builds it.
fn inner_pi(c: &ClosedLoopSpec, axis: usize) -> Result<PidController<f64>, SimError> {
    let InertialLaw::Cascade(g) = &c.config.inertial else {
        return Err(SimError::Invalid {
            field: "--loop".into(),
            value: "rate".into(),
            allowed: "stabilization or position: the friction-compensation law (control.law) \
                      has no tachometer loop"
                .into(),
        });
    };
    let g = &g[axis];
    let lim = c.config.limit_v[axis];
    PidController::new(PidConfig {
        anti_windup: g.inner_anti_windup,
        ..PidConfig::pi(
            g.inner_kp_v_s_per_rad,
            g.inner_ki_v_per_rad,
            lim,
            c.config.sample_time_s,
        )
    })
    .map_err(|e| SimError::Invalid {
        field: format!("control.gains.inertial.inner[{axis}].{}", e.parameter),
        value: "(as given)".into(),
        allowed: e.allowed.into(),
    })
}

/// Runs the sweep of validated `settings` on a closed-loop run spec (its plant,
/// sensors, base motion, initial state and controller; its duration and
/// setpoints are replaced by the sweep's).
///
/// # Errors
/// [`SimError::Invalid`] for an open-loop spec, settings out of range, or the
/// rate loop of a friction-compensation controller; [`SimError::Diverged`] when
/// the loop runs away.
pub fn sweep(spec: &RunSpec, settings: &SweepSettings) -> Result<SweepMeasurement, SimError> {
    let Some(control) = spec.closed_loop() else {
        return Err(SimError::Invalid {
            field: "[control]".into(),
            value: "(an open-loop scenario)".into(),
            allowed: "a closed-loop scenario: a sweep measures a loop of the controller".into(),
        });
    };
    let rate = spec.simulation.control_rate_hz;
    settings.validate(rate)?;
    let ms = Multisine::new(settings, rate);
    let n = ms.period_samples;
    let schedule = SweepSchedule {
        period_samples: n,
        transient_periods: ((settings.transient_s.unwrap_or(1.0) * rate / n as f64).ceil()
            as usize)
            .max(1),
        periods: settings.periods as usize,
        realizations: settings.realizations as usize,
    };
    let block = schedule.block_samples();
    let total = schedule.samples();
    let signal: Vec<f64> = (0..total).map(|k| ms.value(k / block, k % block)).collect();
    let law = match settings.loop_kind {
        SweepLoop::Rate => Law::Rate(Box::new([inner_pi(control, 0)?, inner_pi(control, 1)?])),
        _ => Law::Platform(Box::new(
            *crate::closed_loop::ClosedLoop::new(control)?.controller(),
        )),
    };
    let mut run_spec = spec.clone();
    run_spec.duration_s = total as f64 / rate;
    let mut source = Injector {
        law,
        kind: settings.loop_kind,
        axis: settings.axis,
        hold_rad: [spec.initial.psi_rad, spec.initial.theta_rad],
        limit_v: control.config.limit_v,
        signal: &signal,
        rate_hz: rate,
        k: 0,
        y: Vec::with_capacity(total),
        saturated: 0,
        regions: [0; 2],
    };
    let run = simulate_with(&run_spec, &mut source)?;
    let y = &source.y;
    let points = estimate(&signal, y, &ms, &schedule, rate);
    let measured: Vec<f64> = (0..schedule.realizations)
        .flat_map(|r| {
            let start = r * block + schedule.transient_periods * n;
            start..(r + 1) * block
        })
        .filter_map(|k| y.get(k).copied())
        .collect();
    let rms_rate_rad_s = match settings.loop_kind {
        SweepLoop::Position => {
            // The axis rate from the trace (the output is the angle).
            let p = ["az", "el"][settings.axis];
            let v = run
                .trace
                .column(&format!("{p}_rate_rad_s"))
                .unwrap_or_default();
            (v.iter().map(|v| v * v).sum::<f64>() / v.len().max(1) as f64).sqrt()
        }
        _ => (measured.iter().map(|v| v * v).sum::<f64>() / measured.len().max(1) as f64).sqrt(),
    };
    Ok(SweepMeasurement {
        settings: *settings,
        schedule,
        points,
        saturated_samples: source.saturated,
        position_regions: source.regions,
        rms_rate_rad_s,
        run,
    })
}

/// The H1 estimate and coherence at every line of `ms` from the records `x`, `y`
/// laid out by `schedule` (module doc).
pub fn estimate(
    x: &[f64],
    y: &[f64],
    ms: &Multisine,
    schedule: &SweepSchedule,
    control_rate_hz: f64,
) -> Vec<MeasuredPoint> {
    let n = schedule.period_samples;
    let twiddle: Vec<(f64, f64)> = (0..n)
        .map(|m| {
            let a = core::f64::consts::TAU * m as f64 / n as f64;
            (a.cos(), -a.sin())
        })
        .collect();
    let dft = |s: &[f64], h: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in s.iter().enumerate() {
            let (c, d) = twiddle[(h * j) % n];
            re += v * c;
            im += v * d;
        }
        (re, im)
    };
    let block = schedule.block_samples();
    ms.harmonics
        .iter()
        .enumerate()
        .map(|(i, &h)| {
            let (mut sxy_re, mut sxy_im, mut sxx, mut syy) = (0.0, 0.0, 0.0, 0.0);
            for r in 0..schedule.realizations {
                for p in 0..schedule.periods {
                    let start = r * block + (schedule.transient_periods + p) * n;
                    let (Some(xs), Some(ys)) = (x.get(start..start + n), y.get(start..start + n))
                    else {
                        continue;
                    };
                    let (xr, xi) = dft(xs, h);
                    let (yr, yi) = dft(ys, h);
                    // conj(X) Y
                    sxy_re += xr * yr + xi * yi;
                    sxy_im += xr * yi - xi * yr;
                    sxx += xr * xr + xi * xi;
                    syy += yr * yr + yi * yi;
                }
            }
            let coherence = if sxx > 0.0 && syy > 0.0 {
                ((sxy_re * sxy_re + sxy_im * sxy_im) / (sxx * syy)).min(1.0)
            } else {
                0.0
            };
            MeasuredPoint {
                frequency_hz: ms.frequency_hz(i, control_rate_hz),
                response: if sxx > 0.0 {
                    [sxy_re / sxx, sxy_im / sxx]
                } else {
                    [f64::NAN; 2]
                },
                coherence,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A known linear filter, `y[k] = a y[k-1] + b x[k-1]`, driven by the
    /// multisine: the estimate equals `b z^-1 / (1 - a z^-1)` at every line and
    /// the coherence is 1 (the DFT over whole periods of a periodic steady state
    /// has no leakage).
    #[test]
    fn estimator_recovers_a_known_filter() {
        let rate = 100.0;
        let settings = SweepSettings {
            min_hz: 1.0,
            max_hz: 40.0,
            ..SweepSettings::new(SweepLoop::Rate, 0, rate)
        };
        let ms = Multisine::new(&settings, rate);
        let schedule = SweepSchedule {
            period_samples: ms.period_samples,
            transient_periods: 3,
            periods: 2,
            realizations: 3,
        };
        let block = schedule.block_samples();
        let x: Vec<f64> = (0..schedule.samples())
            .map(|k| ms.value(k / block, k % block))
            .collect();
        let (a, b) = (0.7, 0.4);
        let mut y = vec![0.0; x.len()];
        for k in 1..x.len() {
            y[k] = a * y[k - 1] + b * x[k - 1];
        }
        let points = estimate(&x, &y, &ms, &schedule, rate);
        assert!(points.len() > 10);
        for p in points {
            let w = core::f64::consts::TAU * p.frequency_hz / rate;
            // b e^{-jw} / (1 - a e^{-jw})
            let (c, s) = (w.cos(), -w.sin());
            let (nr, ni) = (b * c, b * s);
            let (dr, di) = (1.0 - a * c, -a * s);
            let d2 = dr * dr + di * di;
            let want = [(nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2];
            let err =
                ((p.response[0] - want[0]).powi(2) + (p.response[1] - want[1]).powi(2)).sqrt();
            assert!(
                err < 1e-9,
                "{} Hz: {:?} vs {want:?}",
                p.frequency_hz,
                p.response
            );
            assert!((p.coherence - 1.0).abs() < 1e-9, "{}", p.coherence);
        }
    }

    /// Noise uncorrelated with the excitation lowers the coherence towards
    /// `S/(S + N)`: with output noise of the same power per line as the signal the
    /// coherence is well below 1, and far below it where the noise dominates.
    #[test]
    fn noise_lowers_the_coherence() {
        let rate = 100.0;
        let settings = SweepSettings {
            min_hz: 1.0,
            max_hz: 40.0,
            realizations: 8,
            ..SweepSettings::new(SweepLoop::Rate, 0, rate)
        };
        let ms = Multisine::new(&settings, rate);
        let schedule = SweepSchedule {
            period_samples: ms.period_samples,
            transient_periods: 1,
            periods: 2,
            realizations: 8,
        };
        let block = schedule.block_samples();
        let x: Vec<f64> = (0..schedule.samples())
            .map(|k| ms.value(k / block, k % block))
            .collect();
        let mut noise = NoiseSeed(7).stream("test");
        let y: Vec<f64> = x.iter().map(|v| 1e-3 * v + 0.05 * noise.normal()).collect();
        let points = estimate(&x, &y, &ms, &schedule, rate);
        let worst = points.iter().map(|p| p.coherence).fold(1.0, f64::min);
        assert!(worst < 0.5, "coherence {worst}");
    }
}
