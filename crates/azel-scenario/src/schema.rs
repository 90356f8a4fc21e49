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
//! kind = "paper-eq15"               #   none | constant-rate | sinusoids | paper-eq15 | psd | csv
//!                                   # psd: roll_rate_psd = [[f_hz, (rad/s)^2/Hz], ...] (and pitch_, yaw_)
//!                                   # csv: file = "log.csv" (beside this file), columns = { ... }
//!
//! [initial]                         # InitialState (defaults: at rest at zero)
//! theta_rad = 0.4
//!
//! [simulation]                      # SimulationSettings
//! control_rate_hz = 1000.0
//! step_s = 5e-4
//!
//! [open_loop.azimuth]               # a command Profile (V) per axis, replaced as a whole
//! kind = "step"
//! initial_v = 0.0
//! final_v = 2.0
//! time_s = 0.1
//! ```

use azel_plant::{BaseMotion, PlatformParams, SensorParams};
use serde::{Deserialize, Serialize};

pub use azel_sim::setup::{
    InitialState, OpenLoop, Profile, ProfileNames, RAD_PER_S, RADIANS, SimulationSettings, VOLTS,
    table_at,
};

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
