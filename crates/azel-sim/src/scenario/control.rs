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
//! ```

use azel_control::PlatformConfig;
use serde::{Deserialize, Serialize};

use super::schema::table_at;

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

/// A position setpoint profile, rad.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PositionProfile {
    /// A constant angle.
    Constant {
        /// Angle, rad.
        angle_rad: f64,
    },
    /// `initial_rad` before `time_s`, `final_rad` from then on.
    Step {
        /// Angle before the step, rad.
        initial_rad: f64,
        /// Angle after the step, rad.
        final_rad: f64,
        /// Time of the step, s.
        time_s: f64,
    },
    /// Piecewise linear through `points = [[t_s, angle_rad], ...]`.
    Table {
        /// `[t_s, angle_rad]` pairs, strictly increasing times.
        points: Vec<[f64; 2]>,
    },
}

impl Default for PositionProfile {
    fn default() -> Self {
        PositionProfile::Constant { angle_rad: 0.0 }
    }
}

impl PositionProfile {
    /// The setpoint at time `t`, rad.
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            PositionProfile::Constant { angle_rad } => *angle_rad,
            PositionProfile::Step {
                initial_rad,
                final_rad,
                time_s,
            } => {
                if t_s < *time_s {
                    *initial_rad
                } else {
                    *final_rad
                }
            }
            PositionProfile::Table { points } => table_at(points, t_s),
        }
    }

    /// The time of the last change of the setpoint, s.
    pub fn last_change_s(&self) -> f64 {
        match self {
            PositionProfile::Constant { .. } => 0.0,
            PositionProfile::Step { time_s, .. } => *time_s,
            PositionProfile::Table { points } => points.last().map_or(0.0, |p| p[0]),
        }
    }

    /// The size of the last move, rad.
    pub fn last_move_rad(&self) -> f64 {
        match self {
            PositionProfile::Constant { .. } => 0.0,
            PositionProfile::Step {
                initial_rad,
                final_rad,
                ..
            } => final_rad - initial_rad,
            PositionProfile::Table { points } => match points.len() {
                0 | 1 => 0.0,
                n => points[n - 1][1] - points[n - 2][1],
            },
        }
    }
}

/// An inertial-rate setpoint profile, rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum RateProfile {
    /// A constant inertial rate (0: stabilize).
    Constant {
        /// Rate, rad/s.
        rate_rad_s: f64,
    },
    /// Piecewise linear through `points = [[t_s, rate_rad_s], ...]`.
    Table {
        /// `[t_s, rate_rad_s]` pairs, strictly increasing times.
        points: Vec<[f64; 2]>,
    },
}

impl Default for RateProfile {
    fn default() -> Self {
        RateProfile::Constant { rate_rad_s: 0.0 }
    }
}

impl RateProfile {
    /// The setpoint at time `t`, rad/s.
    pub fn at(&self, t_s: f64) -> f64 {
        match self {
            RateProfile::Constant { rate_rad_s } => *rate_rad_s,
            RateProfile::Table { points } => table_at(points, t_s),
        }
    }
}

/// Position setpoints of both axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PositionSetpoints {
    /// Azimuth angle setpoint.
    #[serde(default)]
    pub azimuth: PositionProfile,
    /// Elevation angle setpoint.
    #[serde(default)]
    pub elevation: PositionProfile,
}

/// Inertial-rate setpoints of both axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RateSetpoints {
    /// Azimuth inertial-rate setpoint.
    #[serde(default)]
    pub azimuth: RateProfile,
    /// Elevation inertial-rate setpoint.
    #[serde(default)]
    pub elevation: RateProfile,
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
}

impl Default for SpecLimits {
    fn default() -> Self {
        SpecLimits {
            position_precision_mrad: 0.2,
            inertial_pointing_mrad: 0.5,
            precision_window_s: 2.0,
        }
    }
}

/// The `[control]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
}
