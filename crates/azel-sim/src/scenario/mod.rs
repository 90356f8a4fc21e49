//! Scenarios: the schema ([`schema`]), and the built-in scenario files.

pub mod control;
pub mod schema;

pub use control::{
    ControlConfig, ControlMode, DesignChoice, InertialLawChoice, PositionProfile, RateProfile,
    SpecLimits,
};
pub use schema::{CommandProfile, InitialState, OpenLoop, Scenario, SimulationSettings};
