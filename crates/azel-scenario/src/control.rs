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
//!
//! [control.travel.elevation]     # soft travel limit (azel_control::travel), per axis
//! min_rad = -0.3                 #   the travel's ends (encoder angle)
//! max_rad = 1.2
//! margin_rad = 0.05              #   kept from each end: soft band [min + margin, max - margin]
//! return_gain_per_s = 10.0       #   optional (default 10 /s): inertial-mode pull-back rate per rad
//! ```

use azel_control::{FilterChainConfig, FilterKind, PlatformConfig, PlatformFilters, TravelLimit};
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
    /// Soft travel limits per axis (`[control.travel.AXIS]`), with either design
    /// choice and in every segment of a mission.
    #[serde(default, skip_serializing_if = "TravelSettings::is_empty")]
    pub travel: TravelSettings,
}

/// `[control.travel]`: the soft travel limit of each axis (absent: unlimited).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct TravelSettings {
    /// Azimuth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub azimuth: Option<AxisTravel>,
    /// Elevation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elevation: Option<AxisTravel>,
}

/// The default inertial-mode return gain, 1/s: an axis 0.01 rad past its soft
/// band is drawn back at 0.1 rad/s, a rate-loop setpoint far below the
/// cascade's bandwidth (tens of Hz), so the pull-back is a slow, smooth return.
pub const DEFAULT_RETURN_GAIN_PER_S: f64 = 10.0;

fn default_return_gain() -> f64 {
    DEFAULT_RETURN_GAIN_PER_S
}

/// One axis's soft travel limit (`azel_control::TravelLimit`): the travel
/// `[min_rad, max_rad]` (encoder angle, rad), the margin kept from each end and
/// the inertial-mode return gain (default [`DEFAULT_RETURN_GAIN_PER_S`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisTravel {
    /// Lower end of the travel, rad.
    pub min_rad: f64,
    /// Upper end of the travel, rad (`> min_rad + 2 margin_rad`).
    pub max_rad: f64,
    /// Distance kept from each end, rad (`>= 0`).
    pub margin_rad: f64,
    /// Inertial mode: return rate per radian of overrun, 1/s (`> 0`).
    #[serde(default = "default_return_gain")]
    pub return_gain_per_s: f64,
}

impl AxisTravel {
    /// The controller's limit.
    pub fn to_limit(&self) -> TravelLimit<f64> {
        TravelLimit {
            min_rad: self.min_rad,
            max_rad: self.max_rad,
            margin_rad: self.margin_rad,
            return_gain_per_s: self.return_gain_per_s,
        }
    }
}

impl TravelSettings {
    /// Whether neither axis is limited.
    pub fn is_empty(&self) -> bool {
        self.azimuth.is_none() && self.elevation.is_none()
    }

    /// The controller's limits `[azimuth, elevation]`.
    pub fn to_limits(&self) -> [Option<TravelLimit<f64>>; 2] {
        [
            self.azimuth.map(|a| a.to_limit()),
            self.elevation.map(|a| a.to_limit()),
        ]
    }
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
