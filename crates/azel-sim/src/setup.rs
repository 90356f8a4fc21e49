//! What the engine runs: a [`RunSpec`] is plain data (no TOML, no design): the
//! plant, its sensors, the base motion, the initial state, the numerics and timing,
//! and the command source — prescribed voltages ([`OpenLoop`]) or the controller
//! with its gains already resolved ([`ClosedLoopSpec`]). `azel-scenario` builds it
//! from a scenario file (designing the gains when asked to); a Rust user may build
//! one directly.

use azel_control::{PlatformConfig, TravelLimit};
use azel_plant::check::{MAX_FREQUENCY_HZ, MAX_TIME_S, finite, in_range, magnitude_at_most};
use azel_plant::{BaseMotion, FrictionModel, ParamError, PlatformParams, SensorParams};
use serde::{Deserialize, Serialize};

/// Everything one simulation needs, resolved (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Name, for the summary.
    pub name: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// The platform.
    pub plant: PlatformParams,
    /// Gyro, tachometer and encoder models.
    pub sensors: SensorParams,
    /// The vehicle's motion.
    pub base_motion: BaseMotion,
    /// The platform's state at `t = 0`.
    pub initial: InitialState,
    /// Numerics, timing and recording.
    pub simulation: SimulationSettings,
    /// What decides the amplifier commands.
    pub commands: Commands,
}

/// The command source of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Commands {
    /// Prescribed voltages.
    OpenLoop(OpenLoop),
    /// The platform controller with resolved gains.
    ClosedLoop(Box<ClosedLoopSpec>),
}

/// The controller in the loop: its configuration (gains, limits, sample time),
/// the operating mode, the setpoints and the spec limits its verdicts use.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoopSpec {
    /// Operating mode.
    pub mode: ControlMode,
    /// The controller configuration, as `azel_control::PlatformController::new` takes it.
    pub config: PlatformConfig<f64>,
    /// Position setpoints (mode = position).
    pub position: PositionSetpoints,
    /// Inertial-rate setpoints (mode = inertial).
    pub inertial: RateSetpoints,
    /// Spec limits.
    pub specs: SpecLimits,
    /// The mission profile (`[[control.segments]]`): empty for a run that holds
    /// `mode` with `position`/`inertial` from start to end; otherwise the segments,
    /// the first starting at 0, each holding until the next one's start, and `mode`,
    /// `position` and `inertial` unused.
    pub segments: Vec<Segment>,
    /// Soft travel limits per axis (`[azimuth, elevation]`, `None`: unlimited),
    /// as `azel_control::PlatformController::with_travel_limits` takes them:
    /// position setpoints clamped into the soft band, inertial-rate setpoints
    /// clamped so an axis past it is drawn back (`azel_control::travel`).
    pub travel: [Option<TravelLimit<f64>>; 2],
}

impl ClosedLoopSpec {
    /// The index of the segment active at `t_s` (the last one starting at or
    /// before it; 0 before the first), or `None` for a run without segments.
    #[inline]
    pub fn segment_at(&self, t_s: f64) -> Option<usize> {
        if self.segments.is_empty() {
            return None;
        }
        Some(
            self.segments
                .partition_point(|s| s.start_s <= t_s)
                .saturating_sub(1),
        )
    }

    /// The end of segment `i`: the next one's start, or `duration_s` for the last.
    pub fn segment_end_s(&self, i: usize, duration_s: f64) -> f64 {
        self.segments.get(i + 1).map_or(duration_s, |s| s.start_s)
    }
}

/// One segment of a mission profile (`[[control.segments]]`): from `start_s`
/// until the next segment starts, the controller runs `mode` with this segment's
/// setpoints, whose profile times count from `start_s` (a step at `time_s = 0.5`
/// steps half a second into the segment).
///
/// The mode switch at `start_s` is bumpless: the controller keeps its state and
/// `azel_control::PlatformController` re-initialises the axes of the new mode from
/// the previous command (the command does not jump; `SegmentSummary::command_jump_v`
/// measures it). The design of every mode is resolved once, before the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// A short name for the summary and the report (default `segment-N`, N from 1).
    #[serde(default)]
    pub name: String,
    /// Start time, s: 0 for the first segment, strictly increasing, inside the run.
    pub start_s: f64,
    /// Operating mode of the segment.
    pub mode: ControlMode,
    /// Position setpoints (mode = position), times relative to `start_s`.
    #[serde(default)]
    pub position: PositionSetpoints,
    /// Inertial-rate setpoints (mode = inertial), times relative to `start_s`.
    #[serde(default)]
    pub inertial: RateSetpoints,
    /// The segment's own spec limits and settling time.
    #[serde(default)]
    pub specs: SegmentSpecs,
}

/// Spec limits of one segment. A limit left out takes the run's
/// (`control.specs`) for the segment's mode; an RMS limit applies only when set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SegmentSpecs {
    /// Time after the segment's start before its metrics count, s (the transient
    /// of the mode switch and of the segment's first move); default 0.
    pub settling_s: f64,
    /// Largest |position error| after settling, mrad (position segments).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_precision_mrad: Option<f64>,
    /// Largest |pointing error| after settling, mrad (inertial segments).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertial_pointing_mrad: Option<f64>,
    /// RMS pointing error after settling, mrad (inertial segments); no verdict
    /// when neither this nor `control.specs.inertial_pointing_rms_mrad` is set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertial_pointing_rms_mrad: Option<f64>,
}

impl RunSpec {
    /// The closed-loop part, if the run has a controller.
    pub fn closed_loop(&self) -> Option<&ClosedLoopSpec> {
        match &self.commands {
            Commands::ClosedLoop(c) => Some(c),
            Commands::OpenLoop(_) => None,
        }
    }
}

/// The platform's state at `t = 0` (the LuGre bristles start relaxed, `z = 0`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// Azimuth angle `psi`, rad.
    pub psi_rad: f64,
    /// Elevation angle `theta`, rad.
    pub theta_rad: f64,
    /// Azimuth rate `psi_dot`, rad/s.
    pub psi_dot_rad_s: f64,
    /// Elevation rate `theta_dot`, rad/s.
    pub theta_dot_rad_s: f64,
}

/// Numerics and recording.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSettings {
    /// Controller (and command hold) rate, Hz: the one sample time `T = 1/rate`
    /// of both the simulator and the design's sampled models. Sensors are sampled
    /// at the sample instants `t_k = k T`; commands are held constant (zero-order
    /// hold) between the instants they take effect.
    pub control_rate_hz: f64,
    /// Computation delay `d`, s (`0 <= d <= T`): the command computed from the
    /// sensors sampled at `t_k` is applied from `t_k + d`; the previous command is
    /// held over `[t_k, t_k + d)`. The design's sampled models use the same `d`
    /// (zero-order hold with a fractional delay: `azel_design::tf::Timing`).
    ///
    /// Default `1e-4` s: a gimbal MCU samples its encoder, tachometer and gyro at
    /// the control timer's interrupt, runs the two-axis law (tens of µs on a
    /// Cortex-M4F with its FPU), then writes the PWM compare registers, which are
    /// preloaded and take effect at the start of the next PWM period (50 µs at a
    /// typical 20 kHz motor PWM): the command reaches the motor 50-100 µs after the
    /// sample; 100 µs is the upper end, a tenth of the paper's 1 ms period. Set
    /// `d = T` for a loop that applies each command at the next sample tick.
    #[serde(default = "default_computation_delay_s")]
    pub computation_delay_s: f64,
    /// Plant integration step, s. Must divide the sample period `1/control_rate_hz`
    /// into a whole number of steps. A scenario file that leaves it out gets
    /// [`SimulationSettings::default_step_s`] (one step per sample for rigid
    /// axes).
    pub step_s: f64,
    /// Rate at which the trace is recorded, Hz (a divisor of the control rate;
    /// the trace holds every `control_rate_hz / trace_rate_hz`-th sample).
    pub trace_rate_hz: f64,
    /// A rate beyond this stops the run as diverged, rad/s.
    pub max_rate_rad_s: f64,
    /// Seed of the run's noise (`azel run --seed N` overrides it): every noise
    /// source draws from its own ChaCha8 stream keyed by this seed and the
    /// source's name (`azel_plant::noise::NoiseSeed::stream`). Default
    /// [`DEFAULT_SEED`], so a scenario without a seed is reproducible. At most
    /// [`MAX_SEED`].
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Standard deviation of the random sampling jitter, s (0: none): sample `k`
    /// reads the sensors at `k T + delta_k`, `|delta_k| <= 3 s <= T/2`
    /// (`azel_plant::timing`; the engine's model in `crate::run`).
    #[serde(default)]
    pub sampling_jitter_s: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            control_rate_hz: 1000.0,
            step_s: 1e-3,
            trace_rate_hz: 1000.0,
            max_rate_rad_s: 1000.0,
            computation_delay_s: DEFAULT_COMPUTATION_DELAY_S,
            seed: DEFAULT_SEED,
            sampling_jitter_s: 0.0,
        }
    }
}

/// The largest seed, `2^63 - 1`: a scenario file is TOML, whose integers are
/// signed 64-bit.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// The noise seed of a run that names none (`simulation.seed`): a fixed,
/// documented value, 2026.
pub const DEFAULT_SEED: u64 = 2026;

fn default_seed() -> u64 {
    DEFAULT_SEED
}

/// The default computation delay, s (see [`SimulationSettings::computation_delay_s`]).
pub const DEFAULT_COMPUTATION_DELAY_S: f64 = 1e-4;

fn default_computation_delay_s() -> f64 {
    DEFAULT_COMPUTATION_DELAY_S
}

/// The largest `w_m h` of the default step on a two-mass axis with LuGre
/// friction on its motor side ([`SimulationSettings::default_step_s`]),
/// `w_m = sqrt((k + sigma_0) / J_motor)`. Calibrated on the hardest case we
/// know: a stiff shaft (835 Hz, `J_motor = 2 kg m^2`, `w_m` = 5,050 rad/s)
/// under the paper's gains, a loop the analysis finds unstable, whose motor
/// chatters against the shaft in a friction-bounded limit cycle (228,000
/// reversals in 160 s). Such a run is chaotic: 1e-12 rad starts move its
/// pointing by 0.4-0.9 %, so it is resolved when the step moves it by no
/// more (`azel-scenario/tests/step_convergence.rs`). With the load's gyro on
/// the first-order hold this took `w_m h = 0.42` (at 0.63 two halvings moved
/// the pointing by 38 %). With the gyro on the shaft's continuous extension
/// (third order) the pointing is 0.3 % off the resolved value at 0.63, 1.2 %
/// at 1.26 and 5.7 % at 2.5; at this bound (six steps per 1 ms sample,
/// `w_m h = 0.84`) two halvings move it by 0.71 % against 0.89 % over five
/// 1e-12 rad starts. A stable loop is far less demanding: with the built-in
/// 123 Hz `elevation-mode` shaft (`J_motor = 4 kg m^2`, `w_m` = 866 rad/s)
/// and LuGre on the motor, the pointing at `w_m h = 0.43` (two steps per
/// sample, the two-mass minimum) is 2e-5 from its step-converged value.
pub const TWO_MASS_LUGRE_MAX_W_STEP: f64 = 1.0;

/// As [`TWO_MASS_LUGRE_MAX_W_STEP`] for the static law (3) on the motor side,
/// `w_m = sqrt(k / J_motor)`: its stick/slip chatter is the more sensitive
/// (1e-12 rad starts move the stiff shaft's pointing by 2-6 %). With the
/// load's gyro on the hold this took `w_m h = 0.3`. With the gyro on the
/// shaft's continuous extension the pointing is 0.8 % off the resolved value
/// at 0.63 and 7 % at 1.25; at this bound (eight steps per 1 ms sample,
/// `w_m h = 0.63`) two halvings move it by 4.3 % against 4.5 % over five
/// 1e-12 rad starts.
pub const TWO_MASS_STATIC_MAX_W_STEP: f64 = 0.65;

impl SimulationSettings {
    /// The sample period, s.
    pub fn sample_period_s(&self) -> f64 {
        1.0 / self.control_rate_hz
    }

    /// The plant step a scenario gets when it names none: the sample period
    /// `T` divided into `n` steps, `n` the least that satisfies each of
    /// - `n >= 1`: one step per sample. The command change at `t_k + d` lies
    ///   inside the step and is taken by the drive torque's exact moments
    ///   (`Integrator::advance_steps_switching`); at the paper's 1 ms every
    ///   paper scenario's spec values are within 0.1 % of their step-converged
    ///   values (`azel-scenario/tests/step_convergence.rs`);
    /// - `n >= 2` with a two-mass axis: the mode's oscillation resolved (at the
    ///   built-in 123 Hz mode, `w h = 0.39` at 0.5 ms; with LuGre on its motor
    ///   one step per sample put the pointing 6.8e-4 off converged, two 2e-5);
    /// - `sqrt(k / J_min) T / n <= END_STOP_MAX_W_STEP` for each end stop
    ///   (the bound the validation enforces, `J_min` the axis's least inertia);
    /// - `w_m T / n <= ` [`TWO_MASS_LUGRE_MAX_W_STEP`] (LuGre) or
    ///   [`TWO_MASS_STATIC_MAX_W_STEP`] (static law) for a two-mass axis whose
    ///   motor side carries friction, `w_m = sqrt((k + sigma_0) / J_motor)` the
    ///   motor's frequency against the shaft (`k`) and, under LuGre, the
    ///   bristles (`sigma_0`). The shaft is exact in the integrator, but the
    ///   friction events follow the motor, which rings at `w_m`: at one step
    ///   per half sample a stiff shaft's chattering motor came out several
    ///   times off.
    ///
    /// `T` itself (`n = 1`) when the control rate is not a positive number (the
    /// validation then reports the rate).
    pub fn default_step_s(&self, plant: &PlatformParams) -> f64 {
        use azel_plant::disturbance::END_STOP_MAX_W_STEP;
        let period = self.sample_period_s();
        if !(period.is_finite() && period > 0.0) {
            return period;
        }
        let axes = plant.axes();
        let mut n = if axes.iter().any(|a| a.resonance.is_some()) {
            2.0
        } else {
            1.0_f64
        };
        let i = &plant.inertia;
        let j_min = [i.izz1_kg_m2 + i.ixx2_kg_m2.min(i.izz2_kg_m2), i.iyy2_kg_m2];
        for (a, j) in axes.iter().zip(j_min) {
            if let Some(r) = &a.resonance
                && plant.friction_model != FrictionModel::None
            {
                let bristles = if plant.friction_model == FrictionModel::Lugre {
                    a.friction.lugre.sigma0_nm_per_rad
                } else {
                    0.0
                };
                let w = ((r.stiffness_nm_per_rad + bristles) / r.motor_inertia_kg_m2).sqrt();
                let max_w_step = if plant.friction_model == FrictionModel::Lugre {
                    TWO_MASS_LUGRE_MAX_W_STEP
                } else {
                    TWO_MASS_STATIC_MAX_W_STEP
                };
                if w.is_finite() {
                    n = n.max((w * period / max_w_step).ceil());
                }
            }
            if let Some(e) = &a.disturbance.end_stops {
                let w = (e.stiffness_nm_per_rad / j).sqrt();
                if w.is_finite() {
                    n = n.max((w * period / END_STOP_MAX_W_STEP).ceil());
                }
            }
        }
        period / n
    }

    /// Plant steps per controller sample (validated to be a whole number).
    pub fn steps_per_sample(&self) -> u32 {
        (self.sample_period_s() / self.step_s).round() as u32
    }

    /// Controller samples per recorded trace row (validated to be a whole number).
    pub fn samples_per_trace_row(&self) -> u32 {
        (self.control_rate_hz / self.trace_rate_hz).round() as u32
    }
}

/// Prescribed command voltages, one profile per axis (the identification runs an
/// engineer does first on a real platform).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OpenLoop {
    /// Azimuth command, V (file format: [`VOLTS`]).
    #[serde(default, with = "volts_format")]
    pub azimuth: Profile,
    /// Elevation command, V (file format: [`VOLTS`]).
    #[serde(default, with = "volts_format")]
    pub elevation: Profile,
}

/// A quantity as a function of time: a command (V), a position setpoint (rad) or
/// an inertial-rate setpoint (rad/s). The engine samples it at the control rate
/// and holds it. One type and one evaluation for the three; the scenario file
/// names the fields with their unit ([`VOLTS`], [`RADIANS`], [`RAD_PER_S`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// A constant value.
    Constant {
        /// The value.
        value: f64,
    },
    /// `before` until `time_s`, `after` from then on.
    Step {
        /// The value before the step.
        before: f64,
        /// The value from the step on.
        after: f64,
        /// Time of the step, s.
        time_s: f64,
    },
    /// `offset + amplitude sin(2 pi frequency_hz t + phase_rad)`.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Phase, rad.
        phase_rad: f64,
        /// Offset.
        offset: f64,
    },
    /// Piecewise linear through `points = [[t_s, value], ...]` (strictly increasing
    /// times); held at the first value before and the last value after.
    Table {
        /// `[t_s, value]` pairs.
        points: Vec<[f64; 2]>,
    },
}

impl Default for Profile {
    /// Constant zero (no command; or a setpoint of 0: hold still, or stabilize).
    fn default() -> Self {
        Profile::Constant { value: 0.0 }
    }
}

impl Profile {
    /// Checks the profile, with `names` the unit's file names, values `|v| <= limit`
    /// (in `unit`): times in `[0, MAX_TIME_S]`, frequencies in `[0,
    /// MAX_FREQUENCY_HZ]`, a finite phase, a table non-empty with strictly
    /// increasing times. Field paths are relative to the profile (`initial_v`,
    /// `time_s`, `points[2][0]`).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self, names: ProfileNames, limit: f64, unit: &str) -> Result<(), ParamError> {
        let value = |field: &str, v: f64| magnitude_at_most(field, v, limit, unit);
        match self {
            Profile::Constant { value: v } => {
                value(names.value, *v)?;
            }
            Profile::Step {
                before,
                after,
                time_s,
            } => {
                value(names.before, *before)?;
                value(names.after, *after)?;
                time("time_s", *time_s)?;
            }
            Profile::Sine {
                amplitude,
                frequency_hz,
                phase_rad,
                offset,
            } => {
                value(names.amplitude, *amplitude)?;
                in_range("frequency_hz", *frequency_hz, 0.0, MAX_FREQUENCY_HZ, "Hz")?;
                finite("phase_rad", *phase_rad)?;
                value(names.offset, *offset)?;
            }
            Profile::Table { points } => {
                validate_table(points, names.value, limit, unit)?;
            }
        }
        Ok(())
    }

    /// The value at time `t_s`.
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            Profile::Constant { value } => *value,
            Profile::Step {
                before,
                after,
                time_s,
            } => {
                if t_s < *time_s {
                    *before
                } else {
                    *after
                }
            }
            Profile::Sine {
                amplitude,
                frequency_hz,
                phase_rad,
                offset,
            } => {
                offset + amplitude * (core::f64::consts::TAU * frequency_hz * t_s + phase_rad).sin()
            }
            Profile::Table { points } => table_at(points, t_s),
        }
    }

    /// The time of the last change, s: 0 for a constant, the step's time, the last
    /// table point's; infinite for a sine that moves (it never stops changing).
    pub fn last_change_s(&self) -> f64 {
        match self {
            Profile::Constant { .. } => 0.0,
            Profile::Step { time_s, .. } => *time_s,
            Profile::Sine {
                amplitude,
                frequency_hz,
                ..
            } => {
                if *amplitude == 0.0 || *frequency_hz == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                }
            }
            Profile::Table { points } => points.last().map_or(0.0, |p| p[0]),
        }
    }

    /// The size of the last move (`after - before` of a step, the last table
    /// segment's change); 0 for a constant or a sine.
    pub fn last_move(&self) -> f64 {
        match self {
            Profile::Constant { .. } | Profile::Sine { .. } => 0.0,
            Profile::Step { before, after, .. } => after - before,
            Profile::Table { points } => match points.len() {
                0 | 1 => 0.0,
                n => points[n - 1][1] - points[n - 2][1],
            },
        }
    }
}

/// The file names of a profile's unit-carrying fields (the others, `time_s`,
/// `frequency_hz`, `phase_rad` and `points`, are the same for every unit), for
/// messages about a profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ProfileNames {
    /// `kind = "constant"`: the value.
    pub value: &'static str,
    /// `kind = "step"`: the value before the step.
    pub before: &'static str,
    /// `kind = "step"`: the value after the step.
    pub after: &'static str,
    /// `kind = "sine"`: the amplitude.
    pub amplitude: &'static str,
    /// `kind = "sine"`: the offset.
    pub offset: &'static str,
}

/// Generates a profile's file format in one unit: a serde enum tagged by `kind`
/// (`constant`, `step`, `sine`, `table`) with the unit's field names, the
/// conversions to and from [`Profile`] as `serialize`/`deserialize` for
/// `#[serde(with)]`, and the [`ProfileNames`] constant. The names are written
/// once, in the invocation, so the format and the messages cannot drift apart.
macro_rules! profile_format {
    (
        $(#[$names_doc:meta])* $names:ident, $module:ident,
        value: $value:ident, before: $before:ident, after: $after:ident,
        amplitude: $amplitude:ident, offset: $offset:ident
    ) => {
        $(#[$names_doc])*
        pub const $names: ProfileNames = ProfileNames {
            value: stringify!($value),
            before: stringify!($before),
            after: stringify!($after),
            amplitude: stringify!($amplitude),
            offset: stringify!($offset),
        };

        mod $module {
            use super::Profile;
            use serde::{Deserialize, Deserializer, Serialize, Serializer};

            #[derive(Serialize, Deserialize)]
            #[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
            enum Format {
                Constant {
                    $value: f64,
                },
                Step {
                    $before: f64,
                    $after: f64,
                    time_s: f64,
                },
                Sine {
                    $amplitude: f64,
                    frequency_hz: f64,
                    #[serde(default)]
                    phase_rad: f64,
                    #[serde(default)]
                    $offset: f64,
                },
                Table {
                    points: Vec<[f64; 2]>,
                },
            }

            pub(super) fn serialize<S: Serializer>(p: &Profile, s: S) -> Result<S::Ok, S::Error> {
                match p.clone() {
                    Profile::Constant { value } => Format::Constant { $value: value },
                    Profile::Step { before, after, time_s } => Format::Step {
                        $before: before,
                        $after: after,
                        time_s,
                    },
                    Profile::Sine { amplitude, frequency_hz, phase_rad, offset } => Format::Sine {
                        $amplitude: amplitude,
                        frequency_hz,
                        phase_rad,
                        $offset: offset,
                    },
                    Profile::Table { points } => Format::Table { points },
                }
                .serialize(s)
            }

            pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Profile, D::Error> {
                Ok(match Format::deserialize(d)? {
                    Format::Constant { $value } => Profile::Constant { value: $value },
                    Format::Step { $before, $after, time_s } => Profile::Step {
                        before: $before,
                        after: $after,
                        time_s,
                    },
                    Format::Sine { $amplitude, frequency_hz, phase_rad, $offset } => Profile::Sine {
                        amplitude: $amplitude,
                        frequency_hz,
                        phase_rad,
                        offset: $offset,
                    },
                    Format::Table { points } => Profile::Table { points },
                })
            }
        }
    };
}

profile_format!(
    /// Command voltages (`[open_loop.azimuth]`): `volts`; `initial_v`, `final_v`;
    /// `amplitude_v`, `offset_v`.
    VOLTS, volts_format,
    value: volts, before: initial_v, after: final_v, amplitude: amplitude_v, offset: offset_v
);
profile_format!(
    /// Position setpoints (`[control.position.azimuth]`): `angle_rad`; `initial_rad`,
    /// `final_rad`; `amplitude_rad`, `offset_rad`.
    RADIANS, radians_format,
    value: angle_rad, before: initial_rad, after: final_rad, amplitude: amplitude_rad, offset: offset_rad
);
profile_format!(
    /// Inertial-rate setpoints (`[control.inertial.azimuth]`): `rate_rad_s`;
    /// `initial_rad_s`, `final_rad_s`; `amplitude_rad_s`, `offset_rad_s`.
    RAD_PER_S, rad_per_s_format,
    value: rate_rad_s, before: initial_rad_s, after: final_rad_s, amplitude: amplitude_rad_s, offset: offset_rad_s
);

/// A profile time: finite, in `[0, MAX_TIME_S]` (a run starts at `t = 0`).
fn time(field: &str, t_s: f64) -> Result<f64, ParamError> {
    in_range(field, t_s, 0.0, MAX_TIME_S, "s (a run starts at t = 0)")
}

/// Checks a `points = [[t_s, value], ...]` table: at least one point, times in
/// `[0, MAX_TIME_S]` and strictly increasing, values `|v| <= limit` (`unit` and
/// `what` name the value in messages). Field paths are `points` (its value: the
/// number of points), `points[i][0]`, `points[i][1]`.
///
/// # Errors
/// The first point out of range.
pub fn validate_table(
    points: &[[f64; 2]],
    what: &str,
    limit: f64,
    unit: &str,
) -> Result<(), ParamError> {
    if points.is_empty() {
        return Err(ParamError::new(
            "points",
            0.0,
            format!("at least one [t_s, {what}] point"),
        ));
    }
    for (i, [t, v]) in points.iter().enumerate() {
        time(&format!("points[{i}][0]"), *t)?;
        magnitude_at_most(&format!("points[{i}][1]"), *v, limit, unit)?;
        if i > 0 && *t <= points[i - 1][0] {
            return Err(ParamError::new(
                format!("points[{i}][0]"),
                *t,
                format!(
                    "times strictly increasing: a time > {} s (the previous point's)",
                    points[i - 1][0]
                ),
            ));
        }
    }
    Ok(())
}

/// Piecewise-linear interpolation in a table of `[t, value]` rows sorted by time.
pub fn table_at(points: &[[f64; 2]], t: f64) -> f64 {
    match points {
        [] => 0.0,
        [only] => only[1],
        _ => {
            if t <= points[0][0] {
                return points[0][1];
            }
            let i = points.partition_point(|p| p[0] <= t);
            if i >= points.len() {
                return points[points.len() - 1][1];
            }
            let ([t0, v0], [t1, v1]) = (points[i - 1], points[i]);
            v0 + (v1 - v0) * (t - t0) / (t1 - t0)
        }
    }
}

/// Operating mode (Section 3.1 position, Section 3.2 inertial).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ControlMode {
    /// Hold or move to commanded relative angles (encoders).
    #[default]
    Position,
    /// Hold commanded inertial rates (gyros).
    Inertial,
}

/// Position setpoints of both axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PositionSetpoints {
    /// Azimuth angle setpoint, rad (file format: [`RADIANS`]).
    #[serde(default, with = "radians_format")]
    pub azimuth: Profile,
    /// Elevation angle setpoint, rad (file format: [`RADIANS`]).
    #[serde(default, with = "radians_format")]
    pub elevation: Profile,
}

/// Inertial-rate setpoints of both axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RateSetpoints {
    /// Azimuth inertial-rate setpoint, rad/s (file format: [`RAD_PER_S`]).
    #[serde(default, with = "rad_per_s_format")]
    pub azimuth: Profile,
    /// Elevation inertial-rate setpoint, rad/s (file format: [`RAD_PER_S`]).
    #[serde(default, with = "rad_per_s_format")]
    pub elevation: Profile,
}

/// Spec limits (the paper's, Section 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpecLimits {
    /// Position precision: largest |error| in the precision window, mrad.
    pub position_precision_mrad: f64,
    /// Inertial pointing: largest |inertial position| under a zero rate setpoint, mrad.
    pub inertial_pointing_mrad: f64,
    /// Length of the final window over which position precision and the limit
    /// cycle are measured, s (the hunting regime after the move has settled).
    pub precision_window_s: f64,
    /// Start of the RMS inertial-pointing window, s: `rms_inertial_position_mrad`
    /// is the RMS over `[settling_s, duration_s]` (default 0: the whole run).
    pub settling_s: f64,
    /// Inertial pointing RMS limit, mrad (`rms_inertial_position_mrad` of each
    /// axis); no verdict when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertial_pointing_rms_mrad: Option<f64>,
    /// Jitter cut-off `f_c`, Hz (e.g. 1 / a camera's exposure time): when set, an
    /// inertial run records its full-rate pointing error after `settling_s` and
    /// reports `jitter_mrad`, the RMS of its content above `f_c` (Welch PSD,
    /// `crate::psd`); none when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jitter_cutoff_hz: Option<f64>,
    /// Inertial pointing jitter limit, mrad (`jitter_mrad` of each axis; needs
    /// `jitter_cutoff_hz`); no verdict when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertial_pointing_jitter_mrad: Option<f64>,
}

impl Default for SpecLimits {
    fn default() -> Self {
        SpecLimits {
            position_precision_mrad: 0.2,
            inertial_pointing_mrad: 0.5,
            precision_window_s: 2.0,
            settling_s: 0.0,
            inertial_pointing_rms_mrad: None,
            jitter_cutoff_hz: None,
            inertial_pointing_jitter_mrad: None,
        }
    }
}
