//! Scenarios: the schema ([`schema`]), loading files with defaults and messages that
//! point into the user's file ([`load`]), semantic checks ([`validate`]) and the
//! built-in scenario files ([`mod@builtin`]).
//!
//! ```
//! let s = azel_scenario::load_str(
//!     "name = \"quick\"\nduration_s = 1.0\n[plant]\nfriction_model = \"lugre\"\n",
//!     "quick.toml",
//! )
//! .unwrap();
//! // Everything not written keeps its default.
//! assert_eq!(s.plant.azimuth.drive.gear_ratio, 108.0);
//! ```

pub mod base_log;
pub mod builtin;
pub mod control;
pub mod error;
pub mod load;
pub mod resolve;
pub mod schema;
pub mod suggest;
pub mod sweep;
pub mod validate;

pub use builtin::{BuiltinScenario, builtin, builtins};
pub use control::{
    AxisTravel, ControlConfig, ControlMode, DesignChoice, InertialLawChoice, SpecLimits,
    TravelSettings,
};
pub use error::{InputError, InputErrorKind, Location, ScenarioError};
pub use load::{defaults_table, load_file, load_str, load_str_in};
pub use resolve::{Resolved, Warning, resolve, resolve_with_design, simulate};
pub use schema::{
    InitialState, OpenLoop, Profile, ProfileNames, RAD_PER_S, RADIANS, Scenario,
    SimulationSettings, VOLTS,
};
pub use validate::FieldError;
