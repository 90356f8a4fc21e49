//! Plots for azel's outputs: line charts (time series, Bode plots) and heat maps
//! (the phase-margin map of Fig. 6), written as SVG or PNG with `plotters`.
//!
//! The pieces are plain data: fill a [`LineChart`] or a [`HeatMap`], then
//! [`LineChart::render`] / [`render_panels`] / [`HeatMap::render`] it to a path.
//! The file format follows the extension (`.svg` or `.png`; anything else is an
//! error). Text is drawn with DejaVu Sans embedded in the binary
//! (`assets/DejaVuSans.ttf`, registered once by [`ensure_font`]), so no system
//! font library is needed.
//!
//! ```no_run
//! use azel::plot::{LineChart, Series};
//! # fn main() -> Result<(), azel::plot::PlotError> {
//! let mut c = LineChart::new("Bode magnitude", "frequency (rad/s)", "|L| (dB)");
//! c.log_x = true;
//! c.series.push(Series::new("loop", vec![(1.0, 20.0), (10.0, 0.0), (100.0, -20.0)]));
//! c.hline("0 dB", 0.0);
//! c.render(std::path::Path::new("bode.svg"))?;
//! # Ok(()) }
//! ```
//!
//! (The example does not run as a doctest: `azel` is a binary crate.)

mod heatmap;
mod line;

pub use heatmap::{HeatMap, Mark};
pub use line::{Legend, LineChart, Series, render_panels};

use std::path::Path;
use std::sync::Once;

/// The family name the embedded font is registered under.
pub const FONT: &str = "sans-serif";

/// DejaVu Sans (Bitstream Vera license + public-domain changes: redistribution
/// permitted; see `assets/README.md`).
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the embedded font with plotters (idempotent, thread-safe).
pub fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TTF committed with the source; a failure is a build defect.
        plotters::style::register_font(FONT, plotters::style::FontStyle::Normal, DEJAVU_SANS)
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans font does not parse"));
    });
}

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The path's extension is neither `svg` nor `png`.
    #[error("{path}: unknown plot format (allowed: .svg, .png)")]
    Format {
        /// The path asked for.
        path: String,
    },
    /// Nothing to plot or non-finite ranges.
    #[error("{path}: {reason}")]
    Data {
        /// The path asked for.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// The backend failed (I/O, drawing).
    #[error("{path}: cannot draw: {reason}")]
    Draw {
        /// The path asked for.
        path: String,
        /// The backend's message.
        reason: String,
    },
}

/// Output format by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Svg,
    Png,
}

pub(crate) fn format_of(path: &Path) -> Result<Format, PlotError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(Format::Svg),
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(Format::Png),
        _ => Err(PlotError::Format {
            path: path.display().to_string(),
        }),
    }
}

pub(crate) fn draw_err(path: &Path, e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

/// The colour of series `i` (a fixed, colour-blind-friendly cycle).
pub fn palette(i: usize) -> plotters::style::RGBColor {
    use plotters::style::RGBColor;
    const C: [RGBColor; 6] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
    ];
    C[i % C.len()]
}
