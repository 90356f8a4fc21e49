//! What azel shows a reader: plots, the paper's figures, the HTML pages of a
//! scenario, of `azel paper`'s index and of a campaign, and the text of
//! `azel design`.
//!
//! Every function takes plain data (a scenario, a run's output and summary, a
//! controller configuration, the design's loop report, a campaign summary) and
//! writes files or returns text; the CLI decides where and when.
//!
//! | module | what |
//! |---|---|
//! | [`units`] | engineering notation with SI units (`41 kg m^2`, `1 mrad`) |
//! | [`plot`] | line charts, stacked panels, heat maps (SVG/PNG, embedded DejaVu Sans) |
//! | [`figures`] | the paper's figures of a run (Figs. 7-11, the comparison) |
//! | [`design`] | the `azel design` text, Bode plots with margins, the Fig. 6 maps |
//! | [`html`] | the pages, written with `maud` (escaping by construction) |
//! | [`summary`] | the short text summaries `azel run` and `azel paper` print |
//! | [`sweep`] | the figure and page of `azel sweep` (measured against modelled response) |
//!
//! Units at this edge: angles in mrad and rates in mrad/s in figures and pages
//! (the specs are in mrad), everything else in SI with prefixes; the data files
//! (`summary.json`, `trace.csv`) stay in SI, written by the CLI.
//!
//! # Example
//!
//! Numbers read as an engineer writes them, and a chart's text is escaped in
//! its SVG:
//!
//! ```
//! use azel_report::plot::{LineChart, Series};
//! use azel_report::units::{eng, named};
//!
//! assert_eq!(eng(41.0, "kg m^2"), "41 kg m^2");
//! assert_eq!(eng(0.001, "rad"), "1 mrad");
//! assert_eq!(eng(0.4769, "1"), "0.4769");
//! assert_eq!(named(("R_K_tau_nm_per_v", 144.18)), "R_K_tau = 144.2 N m/V");
//!
//! let mut c = LineChart::new("error r - q < 0.2 mrad", "time (s)", "error (mrad)");
//! c.series.push(Series::new("azimuth", vec![(0.0, -0.1), (1.0, 0.1)]));
//! let svg = c.to_svg_string()?;
//! assert!(svg.lines().any(|l| l == "error r - q &lt; 0.2 mrad"));
//! // The y ticks run -0.1, -0.08, ..., 0, ..., 0.1: zero without a sign.
//! assert!(svg.lines().any(|l| l == "-0.08") && svg.lines().any(|l| l == "0"));
//! assert!(!svg.lines().any(|l| l == "-0" || l == "-0.0"));
//! # Ok::<(), azel_report::plot::PlotError>(())
//! ```

pub mod design;
mod error;
pub mod figures;
pub mod html;
pub mod plot;
pub mod summary;
pub mod sweep;
pub mod units;

pub use error::ReportError;

/// The scenario and run types the report reads, in one place (they move
/// between crates; only this line needs to follow).
pub(crate) mod sc {
    pub use azel_scenario::{ControlMode, DesignChoice, InertialLawChoice, Scenario};
    #[cfg(test)]
    pub use azel_sim::SpecVerdict;
    pub use azel_sim::{RunOutput, Summary, Trace};
}
