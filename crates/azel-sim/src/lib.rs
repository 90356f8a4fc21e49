//! Closed-loop simulation of an azimuth/elevation platform (work in progress).

pub mod closed_loop;
pub mod error;
pub mod integrator;
pub mod metrics;
pub mod phi;
pub mod plant_model;
pub mod run;
pub mod scenario;
pub mod summary;
pub mod trace;

pub use error::SimError;
pub use run::{CommandSource, Measurements, RunOutput, simulate, simulate_with};
pub use scenario::{Scenario, ScenarioError, load_file, load_str};
pub use summary::{Numerics, SpecVerdict, Summary};
pub use trace::Trace;
