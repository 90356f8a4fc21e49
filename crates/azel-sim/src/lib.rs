//! Closed-loop simulation of an azimuth/elevation platform (work in progress).

pub mod error;
pub mod run;
pub mod scenario;
pub mod summary;
pub mod trace;

pub use error::SimError;
pub use run::{RunOutput, simulate};
pub use scenario::{Scenario, ScenarioError, load_file, load_str};
pub use summary::{Numerics, SpecVerdict, Summary};
pub use trace::Trace;
