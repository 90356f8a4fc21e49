//! The `[control]` table of a scenario: which mode and law run, where the gains
//! come from, the setpoints, and the spec limits.
//!
//! ```toml
//! [control]
//! mode = "inertial"              # position | inertial
//! law = "cascade"                # inertial law: cascade | friction-compensation
//! design = "paper"               # paper: gains from the plant and the targets; explicit: [control.gains]
//!
//! [control.inertial.azimuth]     # inertial-rate setpoint per axis (mode = inertial)
//! kind = "constant"
//! rate_rad_s = 0.0
//!
//! [control.position.azimuth]     # position setpoint per axis (mode = position)
//! kind = "step"
//! initial_rad = 0.0
//! final_rad = 0.1
//! time_s = 0.1
//!
//! [[control.segments]]           # optional mission profile: mode and setpoints from start_s on
//! name = "slew"                  #   (profile times relative to start_s; the first starts at 0)
//! start_s = 0.0
//! mode = "position"
//! [control.segments.position.azimuth]
//! kind = "constant"
//! angle_rad = 0.2
//! [[control.segments]]
//! name = "stabilize"
//! start_s = 3.0
//! mode = "inertial"
//! [control.segments.specs]       # settling_s after start_s, then the segment's limits
//! settling_s = 1.0
//! inertial_pointing_mrad = 0.5
//! [[control.filters.elevation.command]]   # filters per axis: on the command (rate
//! kind = "notch"                          #   loop output) or the gyro; up to 3 each
//! centre_hz = 45.0                        # notch | low-pass | lead-lag
//! depth_db = 20.0                         #   (azel_control::filter)
//! width_hz = 30.0
//! ```

use azel_control::{FilterChainConfig, FilterKind, PlatformConfig, PlatformFilters};
use serde::{Deserialize, Serialize};

pub use azel_sim::setup::{
    ControlMode, PositionSetpoints, RateSetpoints, Segment, SegmentSpecs, SpecLimits,
};

/// The law used in inertial mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InertialLawChoice {
    /// The paper's cascade (Figs. 4-7).
    #[default]
    Cascade,
    /// The single-loop friction-compensation comparison (after Altpeter 1999).
    FrictionCompensation,
}

/// Where the gains come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DesignChoice {
    /// From the plant parameters and the design targets by the paper's formulas.
    #[default]
    Paper,
    /// As given in `[control.gains]`.
    Explicit,
}

/// The `[control]` table (its default: position mode, cascade, the paper's design).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// Operating mode.
    #[serde(default)]
    pub mode: ControlMode,
    /// Inertial-mode law.
    #[serde(default)]
    pub law: InertialLawChoice,
    /// Where the gains come from.
    #[serde(default)]
    pub design: DesignChoice,
    /// Design targets for `design = "paper"` (defaults documented in `azel-design`).
    #[serde(default)]
    pub targets: azel_design::design::DesignTargets,
    /// Explicit gains for `design = "explicit"` (the controller's own configuration).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains: Option<PlatformConfig<f64>>,
    /// Position setpoints (mode = position).
    #[serde(default)]
    pub position: PositionSetpoints,
    /// Inertial-rate setpoints (mode = inertial).
    #[serde(default)]
    pub inertial: RateSetpoints,
    /// Spec limits.
    #[serde(default)]
    pub specs: SpecLimits,
    /// A mission profile (`[[control.segments]]`): the mode and setpoints switch
    /// at each segment's start, bumplessly; metrics and specs per segment. When
    /// present, `mode`, `position` and `inertial` above are not used.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<Segment>,
    /// Notch, low-pass and lead-lag filters per axis (with either design choice).
    #[serde(default, skip_serializing_if = "FilterSettings::is_empty")]
    pub filters: FilterSettings,
}

/// `[control.filters]`: the filters of each axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FilterSettings {
    /// Azimuth.
    #[serde(default)]
    pub azimuth: AxisFilterSettings,
    /// Elevation.
    #[serde(default)]
    pub elevation: AxisFilterSettings,
}

/// The filters of one axis, each list applied in order (at most
/// [`azel_control::MAX_STAGES`] in each).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AxisFilterSettings {
    /// On the gyro signal, before the controller reads it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gyro: Vec<FilterKind<f64>>,
    /// On the controller's output (in the rate loop), before the amplifier limit.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub command: Vec<FilterKind<f64>>,
}

impl FilterSettings {
    /// Whether no axis has a filter.
    pub fn is_empty(&self) -> bool {
        [&self.azimuth, &self.elevation]
            .iter()
            .all(|a| a.gyro.is_empty() && a.command.is_empty())
    }

    /// The controller's configuration (lists longer than [`azel_control::MAX_STAGES`] are
    /// refused by validation; here the extra stages are dropped).
    pub fn to_platform(&self) -> PlatformFilters<f64> {
        let chain = |v: &[FilterKind<f64>]| {
            let mut c = FilterChainConfig::default();
            for (slot, k) in c.stages.iter_mut().zip(v) {
                *slot = Some(*k);
            }
            c
        };
        PlatformFilters {
            gyro: [chain(&self.azimuth.gyro), chain(&self.elevation.gyro)],
            command: [chain(&self.azimuth.command), chain(&self.elevation.command)],
        }
    }
}
