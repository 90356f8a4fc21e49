//! Errors of the simulator.

/// Why a simulation could not run or did not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state became non-finite or ran away.
    #[error("simulation diverged at t = {t_s:.6} s: {what}")]
    Diverged {
        /// Simulated time of detection, s.
        t_s: f64,
        /// Which state and its value.
        what: String,
    },
    /// The scenario is not valid (see `scenario` validation).
    #[error("invalid scenario: {field} = {value}: expected {allowed}")]
    Invalid {
        /// Field path in the scenario file.
        field: String,
        /// The offending value, as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}
