//! The scenario file format: one TOML file describes a whole run. This module is
//! the schema in one place; every table a user edits rejects unknown fields.
//!
//! ```toml
//! name = "open-loop-lugre"          # required
//! description = "..."               # optional
//! duration_s = 5.0                  # required, > 0
//!
//! [plant]                           # PlatformParams; any field may be omitted:
//! friction_model = "lugre"          #   omitted fields keep the paper's defaults
//! [plant.azimuth.friction.positive]
//! coulomb_nm = 5.0
//!
//! [sensors.gyro]                    # SensorParams (defaults: NOTES.md choices)
//! natural_frequency_hz = 30.0
//!
//! [base_motion]                     # BaseMotion, replaced as a whole
//! kind = "paper-eq15"               #   none | constant-rate | sinusoids | paper-eq15
//!
//! [initial]                         # InitialState (defaults: at rest at zero)
//! theta_rad = 0.4
//!
//! [simulation]                      # SimulationSettings
//! control_rate_hz = 1000.0
//! step_s = 5e-4
//!
//! [open_loop.azimuth]               # CommandProfile per axis, replaced as a whole
//! kind = "step"
//! initial_v = 0.0
//! final_v = 2.0
//! time_s = 0.1
//! ```

use azel_plant::{BaseMotion, PlatformParams, SensorParams};
use serde::{Deserialize, Serialize};

/// A complete, resolved scenario (every default filled in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for output folders and reports.
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub description: String,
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
    /// Numerics and recording.
    pub simulation: SimulationSettings,
    /// Prescribed commands (open loop); exactly one of `open_loop` and `control`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub open_loop: Option<OpenLoop>,
    /// The controller (closed loop); exactly one of `open_loop` and `control`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<super::control::ControlConfig>,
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
    /// Controller (and command hold) rate, Hz. Commands are held constant between
    /// samples (zero-order hold); sensors are sampled at the sample instants.
    pub control_rate_hz: f64,
    /// Plant integration step, s. Must divide the sample period `1/control_rate_hz`
    /// into a whole number of steps.
    pub step_s: f64,
    /// Rate at which the trace is recorded, Hz (a divisor of the control rate;
    /// the trace holds every `control_rate_hz / trace_rate_hz`-th sample).
    pub trace_rate_hz: f64,
    /// A rate beyond this stops the run as diverged, rad/s.
    pub max_rate_rad_s: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            control_rate_hz: 1000.0,
            step_s: 5e-4,
            trace_rate_hz: 1000.0,
            max_rate_rad_s: 1000.0,
        }
    }
}

impl SimulationSettings {
    /// The sample period, s.
    pub fn sample_period_s(&self) -> f64 {
        1.0 / self.control_rate_hz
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
    /// Azimuth command.
    #[serde(default)]
    pub azimuth: CommandProfile,
    /// Elevation command.
    #[serde(default)]
    pub elevation: CommandProfile,
}

/// A command voltage as a function of time (sampled at the control rate and held).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum CommandProfile {
    /// A constant voltage.
    Constant {
        /// Command, V.
        volts: f64,
    },
    /// `initial_v` before `time_s`, `final_v` from then on.
    Step {
        /// Command before the step, V.
        initial_v: f64,
        /// Command after the step, V.
        final_v: f64,
        /// Time of the step, s.
        time_s: f64,
    },
    /// `offset_v + amplitude_v sin(2 pi frequency_hz t + phase_rad)`.
    Sine {
        /// Amplitude, V.
        amplitude_v: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
        /// Phase, rad.
        #[serde(default)]
        phase_rad: f64,
        /// Offset, V.
        #[serde(default)]
        offset_v: f64,
    },
    /// Piecewise linear through `points = [[t_s, volts], ...]` (strictly increasing
    /// times); held at the first value before and the last value after.
    Table {
        /// `[t_s, volts]` pairs.
        points: Vec<[f64; 2]>,
    },
}

impl Default for CommandProfile {
    fn default() -> Self {
        CommandProfile::Constant { volts: 0.0 }
    }
}

impl CommandProfile {
    /// The command at time `t`, V (before the amplifier's saturation).
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            CommandProfile::Constant { volts } => *volts,
            CommandProfile::Step {
                initial_v,
                final_v,
                time_s,
            } => {
                if t_s < *time_s {
                    *initial_v
                } else {
                    *final_v
                }
            }
            CommandProfile::Sine {
                amplitude_v,
                frequency_hz,
                phase_rad,
                offset_v,
            } => {
                offset_v
                    + amplitude_v * (core::f64::consts::TAU * frequency_hz * t_s + phase_rad).sin()
            }
            CommandProfile::Table { points } => table_at(points, t_s),
        }
    }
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
