//! The simulation engine of an azimuth/elevation platform: the plant integrated
//! between controller samples with exact stick/slip events ([`integrator`]), the
//! sample loop with the command source ([`run`]), the recorded [`Trace`], metrics and
//! spec verdicts ([`Summary`]).
//!
//! The engine runs a [`RunSpec`]: plain, resolved data. It never designs: scenario
//! files, `design = "paper"` and the warnings about a design are `azel-scenario`'s.
//!
//! ```
//! use azel_sim::setup::{Commands, OpenLoop, Profile, RunSpec};
//! let spec = RunSpec {
//!     name: "nudge".into(),
//!     duration_s: 0.5,
//!     plant: azel_plant::PlatformParams::paper(azel_plant::FrictionModel::Static),
//!     sensors: Default::default(),
//!     base_motion: Default::default(),
//!     initial: Default::default(),
//!     simulation: Default::default(),
//!     commands: Commands::OpenLoop(OpenLoop {
//!         azimuth: Profile::Constant { value: 3.0 }, // V
//!         elevation: Profile::default(),
//!     }),
//! };
//! let out = azel_sim::simulate(&spec)?;
//! // 3 V is beyond the azimuth's breakaway: it moves; elevation stays at rest.
//! let az = out.trace.column("az_rad").unwrap();
//! assert!(az.last().unwrap() > &0.0);
//! assert_eq!(out.trace.column("el_rad").unwrap().last(), Some(&0.0));
//! # Ok::<(), azel_sim::SimError>(())
//! ```

pub mod closed_loop;
pub mod command;
pub mod error;
pub mod estimate;
pub mod integrator;
pub mod metrics;
pub mod output;
pub mod phi;
pub mod plant_model;
pub mod psd;
pub mod run;
pub mod segments;
pub mod sensing;
pub mod setup;
pub mod summary;
pub mod sweep;
pub mod torsion;
pub mod trace;

pub use error::SimError;
pub use estimate::{Estimate, Limits, estimate};
pub use run::{CommandSource, Measurements, RunOutput, simulate, simulate_observed, simulate_with};
pub use setup::{ClosedLoopSpec, Commands, RunSpec};
pub use summary::{Numerics, SpecVerdict, Summary, Warning};
pub use trace::Trace;
