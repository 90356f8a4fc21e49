//! Running a scenario end to end: build the plant, integrate, record, measure.

use crate::{Scenario, SimError, Summary, Trace};

/// What a run produces.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The recorded time series.
    pub trace: Trace,
    /// Metrics and verdicts.
    pub summary: Summary,
}

/// Runs a validated scenario.
pub fn simulate(scenario: &Scenario) -> Result<RunOutput, SimError> {
    Err(SimError::Invalid {
        field: "simulate".into(),
        value: scenario.name.clone(),
        allowed: "(placeholder until the integrator lands)".into(),
    })
}
