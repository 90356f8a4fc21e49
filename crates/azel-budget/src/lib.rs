//! The pointing-error budget of a scenario: the run with each error source
//! alone, the run with all of them, their root-sum-square, and beside each linear
//! noise term (gyro, tachometer, quantization) the linear prediction from the design's sampled closed loop.
//!
//! # Example
//!
//! ```
//! let mut s = azel_scenario::builtin("fig10-inertial-lugre-consumer-mems")
//!     .expect("built-in")
//!     .load()?;
//! s.duration_s = 1.0;
//! let b = azel_budget::budget(&s)?;
//! assert_eq!(b.sources[0].source, "base motion");
//! // The gyro's white noise has its linear prediction beside it.
//! let arw = b.sources.iter().find(|r| r.source == "gyro angle random walk").unwrap();
//! assert!(arw.axes.azimuth.predicted_rms_mrad.is_some());
//! // The root-sum-square row is that of the sources, by definition.
//! let sum: f64 = b.sources.iter().map(|r| r.axes.azimuth.rms_mrad.powi(2)).sum();
//! assert_eq!(b.rss.azimuth.rms_mrad, sum.sqrt());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Method
//!
//! The scenario is resolved once ([`azel_scenario::resolve()`]): every run uses the
//! controller designed for the full scenario (as a campaign does,
//! [`azel_scenario::Resolved::spec_on`]), so a source's row measures what that
//! source does to *this* controller. The *ideal* scenario is the full one with every
//! source of [`SOURCES`] taken out (base at rest, no friction, ideal gyro,
//! tachometer, encoder and actuator, no sampling jitter); the run of source `i`
//! alone is the ideal scenario with source `i` copied back from the full one.
//! A source the scenario does not have is listed under [`Budget::absent`] and not
//! run. The table [`SOURCES`] is the one place that knows the sources: adding one
//! is one entry.
//!
//! Per axis and run: the peak inertial pointing error over the run
//! (`max_inertial_position_mrad`), its RMS after `specs.settling_s`
//! (`rms_inertial_position_mrad`) and, when `specs.jitter_cutoff_hz` is set, the
//! jitter (the RMS above the cut-off, `jitter_mrad`). The root-sum-square
//! `sqrt(sum_i x_i^2)` of the sources' values is what they add up to if they are
//! independent and act linearly; against the full run it shows the interactions
//! (friction acts only under motion: alone it has nothing to act on).
//!
//! # Linear prediction
//!
//! For the linear error terms of a cascade controller, the prediction is
//! [`azel_design::noise`]'s: the term as its model draws it, through the axis's
//! sampled cascade with the angle as a state ([`noise::cascade_noise_path`]:
//! inner gains, `outer_kp_small` and the `K_i` schedule's moving-axis value (its
//! design point; the standstill value is past the linear loop's stability limit),
//! the run's timing and rate source, friction off), entering where it enters:
//!
//! | source | error | enters |
//! |---|---|---|
//! | gyro angle random walk, bias, bias instability, rate random walk | as `gyro_error` draws them | the gyro reading |
//! | gyro quantization | white, `LSB^2/12` (at the control rate only) | the gyro reading |
//! | tachometer | its white noise, `D^2 f_s` per sample | the tachometer reading (none under `encoder-difference`) |
//! | encoder | its quantization, `LSB^2/12` | the encoder reading, through the difference and its low-pass (none under `tachometer`) |
//! | command quantization | `LSB^2/12`, `LSB = 2 U_max / 2^bits` | the held command |
//!
//! The RMS is the square root of the expected mean square over the settled
//! window from the covariance recursion, the jitter the band integral above the
//! cut-off. It is the expected value over seeds: one seed's random walk (the gyro
//! terms: the loop holds the gyro's integral, not the angle) scatters about it
//! by tens of percent; the tachometer, encoder and command errors are held by
//! the outer integral and one long run matches (`azel-sim/tests/gyro_noise_linear.rs`
//! and `sensor_noise_linear.rs` check each against the simulator within 5 %).
//!
//! A quantizer's white model holds while its signal crosses many steps between
//! samples, as under base motion in the full run. Alone on the platform at rest
//! the quantized signal sits on one code and its error is a constant: the row
//! reads (near) zero beside a prediction of what the quantizer adds to a busy
//! signal. Scale factor, ripple, cross-axis and interpolation errors act only
//! under motion and are not predicted.

//! # Determinism
//!
//! The runs are independent and run in parallel (rayon); each is a pure function
//! of its scenario and seed, and the results are collected in table order, so
//! the budget is identical for any thread count (`tests/budget.rs`).

use azel_control::InertialLaw;
use azel_design::loops::SampledClosedLoop;
use azel_design::noise::{self, GyroErrorInput, NoiseEntry, RateMeasurement};
use azel_plant::sensors::{GyroGrade, GyroParams, RateSource};
use azel_plant::{AXIS_NAMES, BaseMotion, FrictionModel};
use azel_scenario::{Resolved, Scenario};
use azel_sim::setup::Commands;
use azel_sim::{RunOutput, SimError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What a source's linear prediction is, when it has one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Linear {
    /// No linear prediction (deterministic or nonlinear sources).
    None,
    /// Gyro angle random walk: white rate noise.
    GyroWhite,
    /// Gyro constant bias.
    GyroBias,
    /// Gyro bias instability: a Gauss-Markov process.
    GyroBiasInstability,
    /// Gyro rate random walk.
    GyroRateRandomWalk,
    /// Gyro quantization: white `LSB^2/12` on the gyro reading.
    GyroQuantization,
    /// Tachometer white noise on the inner loop's rate reading (its scale and
    /// ripple act only under motion: not predicted).
    TachometerNoise,
    /// Encoder quantization, white `LSB^2/12` on the reading the encoder-difference
    /// rate estimator differences (its interpolation error, a function of the
    /// angle, is not predicted).
    EncoderQuantization,
    /// Command quantization, white `LSB^2/12` on the held command.
    CommandQuantization,
}

/// One error source: its name and how to copy it from one scenario to another.
#[derive(Debug, Clone, Copy)]
pub struct Source {
    /// The name printed and written (`source` in the JSON).
    pub name: &'static str,
    /// Copies this source's settings from `from` into `to` (and nothing else).
    pub copy: fn(to: &mut Scenario, from: &Scenario),
    /// Its linear prediction.
    pub linear: Linear,
}

/// Copies one optional gyro error field.
macro_rules! gyro_term {
    ($name:literal, $field:ident, $linear:expr) => {
        Source {
            name: $name,
            copy: |to, from| to.sensors.gyro.$field = from.sensors.gyro.error_spec_field().$field,
            linear: $linear,
        }
    };
}

/// Per-axis actuator fields copied together.
fn copy_actuator(to: &mut Scenario, from: &Scenario, f: fn(&mut ActuatorRef, &ActuatorRef)) {
    f(&mut to.plant.azimuth.actuator, &from.plant.azimuth.actuator);
    f(
        &mut to.plant.elevation.actuator,
        &from.plant.elevation.actuator,
    );
}

type ActuatorRef = azel_plant::ActuatorParams;

/// Every error source the budget knows, in the order printed. A source the
/// engine refuses (the current loop's lag and the sampling jitter, until they
/// are simulated) is listed too: a scenario that sets it is refused with the
/// engine's message, never budgeted as ideal.
pub const SOURCES: &[Source] = &[
    Source {
        name: "base motion",
        copy: |to, from| to.base_motion = from.base_motion.clone(),
        linear: Linear::None,
    },
    Source {
        name: "friction",
        copy: |to, from| to.plant.friction_model = from.plant.friction_model,
        linear: Linear::None,
    },
    gyro_term!(
        "gyro angle random walk",
        angle_random_walk_deg_per_rt_hr,
        Linear::GyroWhite
    ),
    gyro_term!("gyro bias", bias_deg_per_hr, Linear::GyroBias),
    Source {
        name: "gyro bias instability",
        copy: |to, from| {
            let spec = from.sensors.gyro.error_spec_field();
            to.sensors.gyro.bias_instability_deg_per_hr = spec.bias_instability_deg_per_hr;
            to.sensors.gyro.bias_correlation_time_s = spec.bias_correlation_time_s;
        },
        linear: Linear::GyroBiasInstability,
    },
    gyro_term!(
        "gyro rate random walk",
        rate_random_walk_deg_per_hr_per_rt_hr,
        Linear::GyroRateRandomWalk
    ),
    gyro_term!("gyro scale factor", scale_factor_error_ppm, Linear::None),
    gyro_term!("gyro cross-axis", cross_axis_sensitivity_ppm, Linear::None),
    gyro_term!(
        "gyro quantization",
        resolution_rad_s,
        Linear::GyroQuantization
    ),
    gyro_term!("gyro range", range_rad_s, Linear::None),
    gyro_term!("gyro output rate", output_rate_hz, Linear::None),
    Source {
        name: "tachometer",
        copy: |to, from| to.sensors.tachometer = from.sensors.tachometer,
        linear: Linear::TachometerNoise,
    },
    Source {
        name: "encoder",
        copy: |to, from| to.sensors.encoder = from.sensors.encoder,
        linear: Linear::EncoderQuantization,
    },
    Source {
        name: "command quantization",
        copy: |to, from| copy_actuator(to, from, |t, f| t.command_bits = f.command_bits),
        linear: Linear::CommandQuantization,
    },
    Source {
        name: "torque ripple",
        copy: |to, from| {
            copy_actuator(to, from, |t, f| {
                t.torque_ripple_fraction = f.torque_ripple_fraction;
                t.torque_ripple_cycles_per_rev = f.torque_ripple_cycles_per_rev;
            })
        },
        linear: Linear::None,
    },
    Source {
        name: "cogging",
        copy: |to, from| {
            copy_actuator(to, from, |t, f| {
                t.cogging_amplitude_nm = f.cogging_amplitude_nm;
                t.cogging_cycles_per_rev = f.cogging_cycles_per_rev;
            })
        },
        linear: Linear::None,
    },
    Source {
        name: "current loop",
        copy: |to, from| {
            copy_actuator(to, from, |t, f| {
                t.current_loop_bandwidth_hz = f.current_loop_bandwidth_hz;
            })
        },
        linear: Linear::None,
    },
    Source {
        name: "sampling jitter",
        copy: |to, from| to.simulation.sampling_jitter_s = from.simulation.sampling_jitter_s,
        linear: Linear::None,
    },
];

/// The gyro's error fields resolved (grade preset under explicit fields), as
/// explicit fields of an ideal-grade gyro: what the budget copies term by term.
trait ResolvedGyro {
    fn error_spec_field(&self) -> GyroParams;
}

impl ResolvedGyro for GyroParams {
    fn error_spec_field(&self) -> GyroParams {
        let e = self.error_spec();
        let nonzero = |x: f64| (x != 0.0).then_some(x);
        GyroParams {
            natural_frequency_hz: self.natural_frequency_hz,
            damping: self.damping,
            grade: GyroGrade::Ideal,
            angle_random_walk_deg_per_rt_hr: nonzero(e.angle_random_walk_deg_per_rt_hr),
            bias_deg_per_hr: nonzero(e.bias_deg_per_hr),
            bias_instability_deg_per_hr: nonzero(e.bias_instability_deg_per_hr),
            // The correlation time goes with the instability (it has no effect alone).
            bias_correlation_time_s: nonzero(e.bias_instability_deg_per_hr)
                .map(|_| e.bias_correlation_time_s),
            rate_random_walk_deg_per_hr_per_rt_hr: nonzero(e.rate_random_walk_deg_per_hr_per_rt_hr),
            scale_factor_error_ppm: nonzero(e.scale_factor_error_ppm),
            cross_axis_sensitivity_ppm: nonzero(e.cross_axis_sensitivity_ppm),
            resolution_rad_s: nonzero(e.resolution_rad_s),
            range_rad_s: e.range_rad_s,
            output_rate_hz: e.output_rate_hz,
        }
    }
}

/// The scenario with every source of [`SOURCES`] taken out: base at rest, no
/// friction, every sensor and actuator ideal, no sampling jitter.
pub fn ideal(full: &Scenario) -> Scenario {
    let mut s = full.clone();
    s.base_motion = BaseMotion::None;
    s.plant.friction_model = FrictionModel::None;
    s.sensors.gyro = GyroParams {
        natural_frequency_hz: full.sensors.gyro.natural_frequency_hz,
        damping: full.sensors.gyro.damping,
        ..GyroParams::default()
    };
    s.sensors.tachometer = Default::default();
    s.sensors.encoder = Default::default();
    for a in [&mut s.plant.azimuth, &mut s.plant.elevation] {
        a.actuator = Default::default();
    }
    s.simulation.sampling_jitter_s = 0.0;
    s
}

/// The ideal scenario with `source` copied back from `full`.
pub fn alone(full: &Scenario, source: &Source) -> Scenario {
    let mut s = ideal(full);
    (source.copy)(&mut s, full);
    s
}

/// Whether `full` has `source` (its run alone differs from the ideal scenario).
pub fn present(full: &Scenario, source: &Source) -> bool {
    alone(full, source) != ideal(full)
}

/// Peak, RMS and jitter of one axis's pointing error in one run, mrad; with the
/// linear prediction beside a noise term.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxisBudget {
    /// RMS inertial pointing error after `specs.settling_s`, mrad.
    pub rms_mrad: f64,
    /// Peak inertial pointing error over the run, mrad.
    pub peak_mrad: f64,
    /// RMS above `specs.jitter_cutoff_hz`, mrad (when the cut-off is set).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub jitter_mrad: Option<f64>,
    /// The linear prediction of the RMS (expected value over seeds), mrad.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub predicted_rms_mrad: Option<f64>,
    /// The linear prediction of the jitter, mrad.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub predicted_jitter_mrad: Option<f64>,
}

/// Both axes of one row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxesBudget {
    /// Azimuth.
    pub azimuth: AxisBudget,
    /// Elevation.
    pub elevation: AxisBudget,
}

impl AxesBudget {
    /// The axis by index (0 azimuth, 1 elevation).
    pub fn axis(&self, i: usize) -> &AxisBudget {
        if i == 0 {
            &self.azimuth
        } else {
            &self.elevation
        }
    }
}

/// One source's row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceBudget {
    /// The source's name ([`Source::name`]).
    pub source: String,
    /// Its pointing error alone.
    #[serde(flatten)]
    pub axes: AxesBudget,
}

/// The budget of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    /// Scenario name.
    pub scenario: String,
    /// The noise seed of every run.
    pub seed: u64,
    /// Start of the RMS window (`specs.settling_s`), s.
    pub settling_s: f64,
    /// The jitter cut-off (`specs.jitter_cutoff_hz`), Hz, when set.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub jitter_cutoff_hz: Option<f64>,
    /// Each source present, alone, in [`SOURCES`] order.
    pub sources: Vec<SourceBudget>,
    /// Root-sum-square of the sources' values (predictions not included).
    pub rss: AxesBudget,
    /// The full scenario, every source together.
    pub total: AxesBudget,
    /// The sources of [`SOURCES`] the scenario does not have (not run).
    pub absent: Vec<String>,
}

/// Why a budget could not be made.
#[derive(Debug, thiserror::Error)]
pub enum BudgetError {
    /// The scenario is not a closed inertial loop (nothing to budget).
    #[error("scenario {scenario}: {why}")]
    NotInertial {
        /// The scenario's name.
        scenario: String,
        /// What it is instead.
        why: String,
    },
    /// Resolving or running a source failed.
    #[error("{source_name}: {error}")]
    Run {
        /// The source (or `total`).
        source_name: String,
        /// The engine's error.
        error: SimError,
    },
}

/// The budget of `full` (a validated scenario): resolve once, run every source
/// present alone and the full scenario, in parallel on the current rayon pool.
///
/// # Errors
/// [`BudgetError::NotInertial`] for an open loop or a position-mode scenario;
/// [`BudgetError::Run`] naming the source whose run failed (a field the engine
/// refuses, a divergence).
pub fn budget(full: &Scenario) -> Result<Budget, BudgetError> {
    let run_err = |name: &str| {
        let name = name.to_string();
        move |error: SimError| BudgetError::Run {
            source_name: name.clone(),
            error,
        }
    };
    let resolved =
        azel_scenario::resolve(full).map_err(|e| run_err("scenario")(SimError::from(e)))?;
    let control = match &resolved.spec.commands {
        Commands::ClosedLoop(c) if c.mode == azel_sim::setup::ControlMode::Inertial => c,
        Commands::ClosedLoop(_) => {
            return Err(BudgetError::NotInertial {
                scenario: full.name.clone(),
                why: "position mode: the budget is of the inertial pointing error \
                      (control.mode = \"inertial\")"
                    .into(),
            });
        }
        Commands::OpenLoop(_) => {
            return Err(BudgetError::NotInertial {
                scenario: full.name.clone(),
                why: "an open loop: the budget is of a closed inertial loop ([control])".into(),
            });
        }
    };
    let specs = control.specs;
    let (present_sources, absent): (Vec<&Source>, Vec<&Source>) =
        SOURCES.iter().partition(|s| present(full, s));
    // The runs: every present source alone, then the full scenario.
    let mut runs: Vec<(String, Scenario)> = present_sources
        .iter()
        .map(|s| (s.name.to_string(), alone(full, s)))
        .collect();
    runs.push(("total".into(), full.clone()));
    let outputs: Vec<Result<RunOutput, BudgetError>> = runs
        .par_iter()
        .map(|(name, s)| run_on(&resolved, s).map_err(run_err(name)))
        .collect();
    let mut rows = Vec::with_capacity(outputs.len());
    for out in outputs {
        rows.push(axes_of(&out?));
    }
    let total = rows.pop().expect("the total run");
    let models = pointing_models(full, &resolved);
    let window = window_samples(full, specs.settling_s);
    let sources: Vec<SourceBudget> = present_sources
        .iter()
        .zip(rows)
        .map(|(source, mut axes)| {
            if let Some(models) = &models {
                predict(
                    full,
                    source.linear,
                    models,
                    window,
                    specs.jitter_cutoff_hz,
                    &mut axes,
                );
            }
            SourceBudget {
                source: source.name.to_string(),
                axes,
            }
        })
        .collect();
    let rss = root_sum_square(&sources);
    Ok(Budget {
        scenario: full.name.clone(),
        seed: full.simulation.seed,
        settling_s: specs.settling_s,
        jitter_cutoff_hz: specs.jitter_cutoff_hz,
        sources,
        rss,
        total,
        absent: absent.iter().map(|s| s.name.to_string()).collect(),
    })
}

/// Runs the resolved controller on `s`'s plant, sensors, base motion and
/// sampling jitter.
fn run_on(resolved: &Resolved, s: &Scenario) -> Result<RunOutput, SimError> {
    let mut spec = resolved.spec_on(s);
    spec.simulation.sampling_jitter_s = s.simulation.sampling_jitter_s;
    azel_sim::simulate(&spec)
}

fn axes_of(out: &RunOutput) -> AxesBudget {
    let axis = |name: &str| {
        let m = &out.summary.metrics[name];
        AxisBudget {
            rms_mrad: m["rms_inertial_position_mrad"],
            peak_mrad: m["max_inertial_position_mrad"],
            jitter_mrad: m.get("jitter_mrad").copied(),
            predicted_rms_mrad: None,
            predicted_jitter_mrad: None,
        }
    };
    AxesBudget {
        azimuth: axis(AXIS_NAMES[0]),
        elevation: axis(AXIS_NAMES[1]),
    }
}

/// `sqrt(sum x^2)` over the rows, per axis and quantity.
fn root_sum_square(rows: &[SourceBudget]) -> AxesBudget {
    let rss = |f: fn(&AxisBudget) -> f64, i: usize| {
        rows.iter()
            .map(|r| f(r.axes.axis(i)).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let jitter = |i: usize| {
        rows.iter()
            .map(|r| r.axes.axis(i).jitter_mrad.map(|j| j * j))
            .sum::<Option<f64>>()
            .map(f64::sqrt)
    };
    let axis = |i: usize| AxisBudget {
        rms_mrad: rss(|a| a.rms_mrad, i),
        peak_mrad: rss(|a| a.peak_mrad, i),
        jitter_mrad: if rows.is_empty() { None } else { jitter(i) },
        predicted_rms_mrad: None,
        predicted_jitter_mrad: None,
    };
    AxesBudget {
        azimuth: axis(0),
        elevation: axis(1),
    }
}

/// The samples `k` of the settled window, `[ceil(t_s f_s), round(D f_s))`.
fn window_samples(s: &Scenario, settling_s: f64) -> (usize, usize) {
    let f_s = s.simulation.control_rate_hz;
    (
        (settling_s * f_s).ceil() as usize,
        (s.duration_s * f_s).round() as usize,
    )
}

/// What the linear prediction needs of one axis for a cascade controller: the
/// rate-plant gain `b = R K_tau / J`, the inner and outer PI gains.
#[derive(Debug, Clone, Copy)]
struct AxisModel {
    b: f64,
    inner: [f64; 2],
    outer: [f64; 2],
}

/// The linear models of both axes for a cascade controller (none for another
/// law or when the timing cannot be built).
struct PointingModels {
    axes: [AxisModel; 2],
    timing: azel_design::tf::Timing,
    rate: RateMeasurement,
}

impl PointingModels {
    /// The loop of axis `i` driven by an error at `entry`.
    fn path(&self, s: &Scenario, i: usize, entry: NoiseEntry) -> Option<SampledClosedLoop> {
        let m = &self.axes[i];
        noise::cascade_noise_path(
            0.0,
            m.b,
            &s.sensors.gyro,
            m.inner,
            m.outer,
            self.timing,
            self.rate,
            entry,
        )
        .ok()
    }
}

fn pointing_models(s: &Scenario, resolved: &Resolved) -> Option<PointingModels> {
    let config = resolved.config()?;
    let InertialLaw::Cascade(gains) = &config.inertial else {
        return None;
    };
    let timing = azel_scenario::resolve::timing(s).ok()?;
    let f_s = s.simulation.control_rate_hz;
    let rate = match s.sensors.rate_source {
        RateSource::Tachometer => RateMeasurement::Tachometer,
        RateSource::EncoderDifference => RateMeasurement::EncoderDifference {
            cutoff_hz: s.sensors.encoder_rate_filter_hz_at(f_s),
        },
    };
    let b = [
        s.plant.azimuth.drive.axis_torque_per_volt()
            / s.plant.inertia.azimuth_kg_m2(s.initial.theta_rad),
        s.plant.elevation.drive.axis_torque_per_volt() / s.plant.inertia.iyy2_kg_m2,
    ];
    let axis = |i: usize| {
        let g = &gains[i];
        AxisModel {
            b: b[i],
            inner: [g.inner_kp_v_s_per_rad, g.inner_ki_v_per_rad],
            outer: [g.outer_kp_small, moving_axis_ki(g)],
        }
    };
    Some(PointingModels {
        axes: [axis(0), axis(1)],
        timing,
        rate,
    })
}

/// The design point of the scheduled outer `K_i`: the schedule's last
/// (moving-axis) value, as the design report analyses it; at standstill the
/// schedule raises it past the linear loop's stability limit, where the axis is
/// held by friction and the linear model does not hold.
fn moving_axis_ki(g: &azel_control::CascadeGains<f64>) -> f64 {
    g.outer_ki_schedule
        .points()
        .last()
        .map_or(g.outer_ki_large_per_s, |p| p.ki_per_s)
}

/// Where a linear source's error enters the loop and, per axis, the error
/// process as the models draw it (`azel_plant::sensors::gyro_error` at the gyro's
/// output rate, the tachometer's `D sqrt(f_s)` per sample, `LSB^2/12` for a
/// quantizer).
fn noise_input(s: &Scenario, linear: Linear) -> Option<(NoiseEntry, [GyroErrorInput; 2])> {
    let terms = s.sensors.gyro.error_spec().to_si();
    let f_s = s.simulation.control_rate_hz;
    let f_o = terms.output_rate_hz.unwrap_or(f_s);
    let h = 1.0 / f_o;
    let white = |variance: f64| GyroErrorInput::White { variance };
    let gyro = |input: GyroErrorInput| Some((NoiseEntry::Gyro, [input; 2]));
    match linear {
        Linear::None => None,
        Linear::GyroWhite => gyro(white(terms.white_noise_rad_s_per_rt_hz.powi(2) * f_o)),
        Linear::GyroBias => gyro(GyroErrorInput::Constant {
            value_rad_s: terms.bias_rad_s,
        }),
        Linear::GyroBiasInstability => {
            let sigma = terms.gauss_markov_sigma_rad_s();
            let pole = (-h / terms.bias_correlation_time_s).exp();
            gyro(GyroErrorInput::FirstOrder {
                pole,
                drive_variance: sigma * sigma * (1.0 - pole * pole),
                initial_variance: sigma * sigma,
            })
        }
        Linear::GyroRateRandomWalk => gyro(GyroErrorInput::FirstOrder {
            pole: 1.0,
            drive_variance: terms.rate_random_walk_rad_s_per_rt_s.powi(2) * h,
            initial_variance: 0.0,
        }),
        // A held output (output rate below the control rate) is not white at
        // the control rate: no prediction.
        Linear::GyroQuantization => (f_o == f_s)
            .then(|| gyro(white(noise::quantization_variance(terms.resolution_rad_s))))
            .flatten(),
        Linear::TachometerNoise => Some((
            NoiseEntry::Tachometer,
            [white(s.sensors.tachometer.noise_density_rad_s_per_rt_hz.powi(2) * f_s); 2],
        )),
        Linear::EncoderQuantization => Some((
            NoiseEntry::Encoder,
            [white(noise::quantization_variance(
                s.sensors.encoder.resolution_rad(),
            )); 2],
        )),
        Linear::CommandQuantization => {
            let lsb = |a: &azel_plant::AxisParams| {
                noise::quantization_variance(a.actuator.command_lsb_v(a.drive.amplifier_limit_v))
            };
            Some((
                NoiseEntry::Command,
                [white(lsb(&s.plant.azimuth)), white(lsb(&s.plant.elevation))],
            ))
        }
    }
}

fn predict(
    s: &Scenario,
    linear: Linear,
    models: &PointingModels,
    (start, end): (usize, usize),
    cutoff_hz: Option<f64>,
    axes: &mut AxesBudget,
) {
    let Some((entry, inputs)) = noise_input(s, linear) else {
        return;
    };
    // A source present by its nonlinear part only (a tachometer's ripple, an
    // encoder's interpolation error) has nothing to predict.
    let silent =
        |x: &GyroErrorInput| matches!(x, GyroErrorInput::White { variance } if *variance == 0.0);
    if inputs.iter().all(silent) {
        return;
    }
    let f_n = 0.5 * s.simulation.control_rate_hz;
    for (i, a) in [&mut axes.azimuth, &mut axes.elevation]
        .into_iter()
        .enumerate()
    {
        let Some(path) = models.path(s, i, entry) else {
            continue;
        };
        let input = inputs[i];
        a.predicted_rms_mrad =
            Some(1e3 * noise::windowed_mean_square(&path, input, start, end).sqrt());
        a.predicted_jitter_mrad =
            cutoff_hz.map(|f_c| 1e3 * noise::band_mean_square(&path, input, f_c, f_n).sqrt());
    }
}
