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
//! ```
//! use azel_report::plot::{LineChart, Series};
//! # fn main() -> Result<(), azel_report::plot::PlotError> {
//! let mut c = LineChart::new("Bode magnitude", "frequency (rad/s)", "|L| (dB)");
//! c.log_x = true;
//! c.series.push(Series::new("loop", vec![(1.0, 20.0), (10.0, 0.0), (100.0, -20.0)]));
//! c.hline("0 dB", 0.0);
//! let svg = c.to_svg_string()?;
//! assert!(svg.starts_with("<svg"));
//! // Legend entries, each a text line of its own.
//! assert!(svg.lines().any(|l| l == "loop") && svg.lines().any(|l| l == "0 dB"));
//! # Ok(()) }
//! ```
//!
//! # What a reader sees
//!
//! - Legends sit in a strip below the plot area ([`legend`]), never on a curve;
//!   a light curve (the white boundary of Fig. 6) is drawn cased in black, on
//!   the map and in its legend, so it shows on any background.
//! - Tick labels take the fewest decimals that show the tick ([`tick_label`]):
//!   no `-0.0`, no `0.30000000000000004`; the plot areas leave room for the
//!   outermost labels.

mod bar;
mod heatmap;
pub mod legend;
mod line;
mod svg;

pub use bar::BarChart;
pub use heatmap::{HeatMap, Mark};
pub use line::{LineChart, Series, render_panels};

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

/// A tick value as a label: the fewest decimals (up to 9) that give the value
/// back within `tol` (a small fraction of the axis span), `0` for anything
/// within `tol` of zero (so never `-0` or `-0.0`), and exponent form (`1e5`)
/// beyond 1e5 or below 1e-4.
///
/// ```
/// use azel_report::plot::tick_label;
/// assert_eq!(tick_label(-0.0, 1e-6), "0");
/// assert_eq!(tick_label(-1e-17, 1e-6), "0");
/// assert_eq!(tick_label(0.30000000000000004, 1e-6), "0.3");
/// assert_eq!(tick_label(-0.25, 1e-6), "-0.25");
/// assert_eq!(tick_label(100000.0, 1.0), "1e5");
/// assert_eq!(tick_label(20.0, 1e-3), "20");
/// ```
pub fn tick_label(v: f64, tol: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let tol = tol.abs().max(v.abs() * 1e-9);
    if v.abs() <= tol {
        return "0".into();
    }
    if v.abs() >= 1e5 || v.abs() < 1e-4 {
        let r: f64 = format!("{v:.5e}").parse().unwrap_or(v);
        return format!("{r:e}");
    }
    for d in 0..=9usize {
        let scale = 10f64.powi(d as i32);
        let r = (v * scale).round() / scale;
        if (r - v).abs() <= tol {
            return format!("{r:.d$}");
        }
    }
    format!("{v}")
}

#[cfg(test)]
mod tests {
    //! What a reader sees, checked on the SVG: legends below every curve, no
    //! negative-zero tick, tick labels inside the image, a light curve's legend
    //! swatch cased so it shows on the white legend.

    use super::*;

    fn svg_doc(text: &str) -> roxmltree::Document<'_> {
        roxmltree::Document::parse(text).expect("the SVG is XML")
    }

    fn points(n: roxmltree::Node) -> Vec<(f64, f64)> {
        n.attribute("points")
            .unwrap_or("")
            .split_whitespace()
            .filter_map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
            .collect()
    }

    fn chart() -> LineChart {
        let mut c = LineChart::new("t", "time (s)", "error (mrad)");
        // Curves that fill the plot area to its bottom and across zero.
        let pts = |a: f64| -> Vec<(f64, f64)> {
            (0..=200)
                .map(|k| {
                    let t = f64::from(k) / 20.0;
                    (t, a * (t * 3.0).sin())
                })
                .collect()
        };
        c.series.push(Series::new("azimuth error", pts(0.3)));
        c.series.push(Series::new("elevation error", pts(-0.2)));
        c.hline("spec +0.2 mrad", 0.2);
        c.hline("spec -0.2 mrad", -0.2);
        c
    }

    #[test]
    fn legends_sit_below_every_curve() {
        let svg = chart().to_svg_string().expect("svg");
        let doc = svg_doc(&svg);
        let lowest_curve = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .map(points)
            .filter(|p| p.len() > 2)
            .flat_map(|p| p.into_iter().map(|q| q.1))
            .fold(f64::MIN, f64::max);
        assert!(lowest_curve > 100.0, "curves found: {lowest_curve}");
        for name in ["azimuth error", "elevation error", "spec +0.2 mrad"] {
            let y: f64 = doc
                .descendants()
                .find(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(name))
                .and_then(|n| n.attribute("y"))
                .and_then(|y| y.parse().ok())
                .unwrap_or_else(|| panic!("no legend text {name:?}"));
            assert!(
                y > lowest_curve,
                "{name} at y = {y}, a curve reaches {lowest_curve}"
            );
        }
    }

    #[test]
    fn no_tick_label_is_a_negative_zero() {
        for (lo, hi) in [(-0.3, 0.3), (-1.0, 0.0), (-0.0005, 0.0007), (-3.0, 2.0)] {
            let mut c = LineChart::new("t", "x", "y");
            c.series.push(Series::new("s", vec![(lo, lo), (hi, hi)]));
            let svg = c.to_svg_string().expect("svg");
            let doc = svg_doc(&svg);
            for t in doc.descendants().filter_map(|n| n.text()).map(str::trim) {
                let negative_zero = t.starts_with('-') && t.parse::<f64>().is_ok_and(|v| v == 0.0);
                assert!(!negative_zero, "tick {t:?} on {lo}..{hi}");
            }
        }
    }

    #[test]
    fn tick_labels_stay_inside_the_image() {
        let mut c = chart();
        c.log_x = true;
        c.series = vec![Series::new(
            "loop",
            (0..=60)
                .map(|k| (10f64.powf(-2.0 + f64::from(k) / 10.0), -f64::from(k)))
                .collect(),
        )];
        let svg = c.to_svg_string().expect("svg");
        let doc = svg_doc(&svg);
        let width = f64::from(c.size.0);
        let mut numbers = 0;
        for n in doc.descendants().filter(|n| n.has_tag_name("text")) {
            let Some(t) = n.text().map(str::trim) else {
                continue;
            };
            if t.parse::<f64>().is_err() {
                continue;
            }
            numbers += 1;
            let x: f64 = n.attribute("x").and_then(|x| x.parse().ok()).expect("x");
            // DejaVu Sans digits are about 0.64 em wide.
            let w = 0.64 * 13.0 * t.chars().count() as f64;
            let (left, right) = match n.attribute("text-anchor") {
                Some("middle") => (x - w / 2.0, x + w / 2.0),
                Some("end") => (x - w, x),
                _ => (x, x + w),
            };
            assert!(
                left >= 0.0 && right <= width,
                "{t:?} spans {left}..{right} of 0..{width}"
            );
        }
        assert!(numbers >= 8, "only {numbers} tick labels");
    }

    #[test]
    fn a_white_curve_has_a_visible_legend_swatch() {
        let n = 5;
        let axis: Vec<f64> = (0..n).map(f64::from).collect();
        let m = HeatMap {
            title: "map".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            value_label: "v".into(),
            nan_label: "none".into(),
            x: axis.clone(),
            y: axis,
            values: (0..n * n).map(f64::from).collect(),
            range: None,
            curves: vec![Series::new("boundary", vec![(0.0, 4.0), (4.0, 0.0)])],
            marks: vec![],
            size: (600, 500),
        };
        let tmp = tempfile::tempdir().expect("tmp");
        let path = tmp.path().join("m.svg");
        m.render(&path).expect("render");
        let text = std::fs::read_to_string(&path).expect("read");
        let doc = svg_doc(&text);
        let label_y: f64 = doc
            .descendants()
            .find(|n| n.text().map(str::trim) == Some("boundary"))
            .and_then(|n| n.attribute("y"))
            .and_then(|y| y.parse().ok())
            .expect("legend text");
        // The swatch: a black line under a white one, beside the label.
        let swatches: Vec<(String, Vec<(f64, f64)>)> = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .map(|n| (n.attribute("stroke").unwrap_or("").to_string(), points(n)))
            .filter(|(_, p)| p.len() == 2 && p[0].1 == p[1].1 && (p[0].1 - label_y).abs() < 20.0)
            .collect();
        let colours: Vec<&str> = swatches.iter().map(|(c, _)| c.as_str()).collect();
        assert!(
            colours
                .windows(2)
                .any(|w| w[0] == "#000000" && w[1] == "#FFFFFF"),
            "legend swatches near the label: {swatches:?}"
        );
    }
}
