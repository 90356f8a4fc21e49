//! Identification of an azimuth/elevation platform from its logs (issue 13).
//!
//! - [`experiment`]: the excitations a user runs on the rig (breakaway ramps,
//!   constant-voltage steps, a chirp, a presliding sweep), designed on a nominal
//!   plant within a declared travel and speed, as a CSV and a rehearsal scenario;
//! - [`log`]: reading logs (azel's `trace.csv` names, or a mapping with units);
//! - [`identify`](mod@identify): inertia and friction per axis and direction, from
//!   the physics (steady speeds, breakaways) refined by Levenberg-Marquardt on
//!   the integrated equation of motion, with confidence intervals (`s^2 (J^T J)^-1`, Student t);
//!   `F_s` (and LuGre's `sigma_0`, `sigma_1`, `B`) by the model's own dynamics re-simulated
//!   along the logged commands (internal modules `breakaway`, `lugre`, `model`), LuGre's
//!   intervals by Newey-West (correlated residuals) with the error of the `J`, `F_c`,
//!   `F_v` it holds propagated; the azimuth inertia split into
//!   eq. (2)'s parts where the logs' elevation varies;
//! - [`quality`]: the identified plant re-simulated against each log (NRMSE);
//! - [`output`]: the `[plant]` fragment, the JSON and the figure data;
//! - [`resim`]: the one module that uses the simulator and the scenario types.
//!
//! ```no_run
//! use azel_identify::{experiment, identify, log};
//! use azel_plant::{FrictionModel, PlatformParams};
//! let nominal = PlatformParams::paper(FrictionModel::Static);
//! let logs = vec![log::Log::read("trace.csv".as_ref(), &log::ColumnMap::default())?];
//! let opts = identify::Options {
//!     model: identify::Model::Static,
//!     axes: [true, false],
//!     nominal,
//!     confidence: 0.95,
//! };
//! let result = azel_identify::run(&logs, &opts)?;
//! println!("{}", azel_identify::output::plant_fragment(&result));
//! # Ok::<(), azel_identify::IdentifyError>(())
//! ```

pub(crate) mod breakaway;
pub mod error;
pub mod experiment;
pub(crate) mod fit;
pub mod identify;
pub mod log;
pub(crate) mod lugre;
pub(crate) mod model;
pub mod output;
pub mod quality;
pub mod resim;

pub use error::IdentifyError;

use azel_plant::PlatformParams;

/// Everything an identification produces.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The model identified.
    pub model: identify::Model,
    /// Confidence level of the intervals.
    pub confidence: f64,
    /// Per identified axis.
    pub axes: Vec<identify::AxisIdentification>,
    /// The identified plant (nominal values where nothing was identified).
    pub plant: PlatformParams,
    /// Re-simulation against each log.
    pub fit: Vec<quality::LogFit>,
}

/// Identifies, builds the plant, re-simulates it against the logs.
pub fn run(logs: &[log::Log], opts: &identify::Options) -> Result<Identification, IdentifyError> {
    let axes = identify::identify(logs, opts)?;
    let plant = identify::identified_plant(&opts.nominal, opts.model, &axes);
    let fit = quality::resimulate(&plant, logs, opts.axes)?;
    Ok(Identification {
        model: opts.model,
        confidence: opts.confidence,
        axes,
        plant,
        fit,
    })
}
