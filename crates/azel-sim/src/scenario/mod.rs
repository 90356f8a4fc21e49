//! Scenarios: the schema ([`schema`]), and the built-in scenario files.

pub mod schema;

pub use schema::{CommandProfile, InitialState, OpenLoop, Scenario, SimulationSettings};
