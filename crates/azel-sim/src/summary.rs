//! `summary.json`: what ran, metrics per axis, spec verdicts (DESIGN.md contract).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The summary of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Version of azel that ran it.
    pub azel_version: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Controller (command hold) rate, Hz.
    pub control_rate_hz: f64,
    /// Plant integration step, s.
    pub step_s: f64,
    /// Computation delay `d` (command applied from `t_k + d`), s.
    #[serde(default)]
    pub computation_delay_s: f64,
    /// The noise seed of the run (`simulation.seed` or `azel run --seed`): with
    /// the scenario it reproduces every noise sequence.
    #[serde(default)]
    pub seed: u64,
    /// The friction law of the plant.
    pub friction_model: String,
    /// Metrics per axis (`"azimuth"`, `"elevation"`): name to value, units in the names.
    pub metrics: BTreeMap<String, BTreeMap<String, f64>>,
    /// Spec verdicts.
    pub specs: Vec<SpecVerdict>,
    /// Whether every spec passed (true when there is none).
    pub pass: bool,
    /// Integrator statistics.
    pub numerics: Numerics,
    /// What the analysis of the configured gains found before simulating
    /// (empty when the design is stable with its margins met).
    #[serde(default)]
    pub warnings: Vec<Warning>,
    /// Per-segment metrics and verdicts of a mission profile
    /// (`[[control.segments]]`; absent from the file for a run without segments).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<crate::segments::SegmentSummary>,
    /// Wall time of the simulation, s.
    pub wall_time_s: f64,
}

/// One spec verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecVerdict {
    /// Spec name (`position_precision`, `inertial_pointing`).
    pub name: String,
    /// Axis it applies to.
    pub axis: String,
    /// Measured value.
    pub value: f64,
    /// Limit (the spec passes when `value <= limit`).
    pub limit: f64,
    /// Unit of value and limit.
    pub unit: String,
    /// Whether it passed.
    pub pass: bool,
}

/// What the integrator did.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Numerics {
    /// Plant steps taken (including the partial steps at events).
    pub steps: u64,
    /// Derivative evaluations.
    pub derivative_evaluations: u64,
    /// Located events (velocity reversals, stick and breakaway instants).
    pub events: u64,
}

/// Something about a run that the user should know before trusting its verdicts
/// (an unstable design, a margin short of its target), found before simulating.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Warning {
    /// A stable identifier, e.g. `unstable-loop`, `margin-below-target`.
    pub code: String,
    /// What was found, with the loop, the axis and the numbers.
    pub message: String,
}
