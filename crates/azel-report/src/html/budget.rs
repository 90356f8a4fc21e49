//! `report.html` of `azel budget --out DIR`: the pointing-error budget of one
//! scenario, a bar chart of each source's RMS and peak error per axis (with
//! their root-sum-square and the full run), and the table with the linear
//! prediction beside each gyro noise term. Same page rules as the other pages
//! ([`super`]).

use std::path::Path;

use azel_budget::{AxesBudget, Budget};
use maud::html;

use super::{figure, num, page, write};
use crate::ReportError;
use crate::figures::{Figure, both_formats};
use crate::plot::BarChart;

/// The rows of the chart and table: each source, the RSS, the full run.
fn rows(b: &Budget) -> Vec<(String, &AxesBudget)> {
    b.sources
        .iter()
        .map(|s| (s.source.clone(), &s.axes))
        .chain([
            ("root-sum-square".to_string(), &b.rss),
            ("all together".to_string(), &b.total),
        ])
        .collect()
}

/// One bar chart of a quantity (`pick`) per row and axis.
fn chart(
    b: &Budget,
    title: &str,
    x_label: &str,
    pick: fn(&azel_budget::AxisBudget) -> f64,
) -> BarChart {
    let rows = rows(b);
    BarChart {
        title: title.into(),
        x_label: x_label.into(),
        categories: rows.iter().map(|(n, _)| n.clone()).collect(),
        groups: vec!["azimuth".into(), "elevation".into()],
        values: rows
            .iter()
            .map(|(_, a)| vec![pick(&a.azimuth), pick(&a.elevation)])
            .collect(),
        width: 900,
    }
}

/// Writes `budget-rms.svg/.png`, `budget-peak.svg/.png` and `report.html` into
/// `dir`; returns the figures.
///
/// # Errors
/// [`ReportError`] if a figure or the page cannot be written.
pub fn write_budget_report(dir: &Path, b: &Budget) -> Result<Vec<Figure>, ReportError> {
    let rms = chart(
        b,
        "RMS pointing error by source",
        "RMS after settling (mrad)",
        |a| a.rms_mrad,
    );
    let peak = chart(
        b,
        "Peak pointing error by source",
        "peak over the run (mrad)",
        |a| a.peak_mrad,
    );
    let figs = vec![
        both_formats(
            dir,
            "budget-rms",
            "RMS pointing error by source".into(),
            format!(
                "Each source alone on the ideal platform (same controller), then the \
                 root-sum-square of the sources and the full scenario with everything \
                 together; RMS of the inertial pointing error after {} s. Where the full run \
                 exceeds the root-sum-square the sources interact (friction acts only under \
                 motion).",
                num(b.settling_s)
            ),
            |p| Ok(rms.render(p)?),
        )?,
        both_formats(
            dir,
            "budget-peak",
            "Peak pointing error by source".into(),
            "The largest |inertial pointing error| of each run (the inertial_pointing spec's \
             value), same rows."
                .into(),
            |p| Ok(peak.render(p)?),
        )?,
    ];
    let figures = figs
        .iter()
        .map(|f| figure(dir, "", f, &f.title))
        .collect::<Result<Vec<_>, ReportError>>()?;
    let opt = |v: Option<f64>| v.map_or("—".to_string(), num);
    let jitter = b.jitter_cutoff_hz.is_some();
    let body = html! {
        h1 { "Pointing-error budget of " code { (b.scenario) } }
        p { "Seed " (b.seed) "; RMS after " (num(b.settling_s)) " s"
            @if let Some(f) = b.jitter_cutoff_hz { "; jitter = RMS above " (num(f)) " Hz" }
            ". Each source runs alone on the ideal platform (base at rest, no friction, ideal \
             sensors and actuator) with the controller of the full scenario. The prediction \
             (pred.) is the linear one from the design's sampled cascade, the expected value \
             over seeds (see azel_budget)." }
        @for f in &figures { (f) }
        h2 { "Table (mrad)" }
        div.wide { table {
            tr {
                th { "source" }
                @for axis in ["azimuth", "elevation"] {
                    th { (axis) " RMS" } th { "pred." } th { "peak" }
                    @if jitter { th { "jitter" } th { "pred." } }
                }
            }
            @for (name, a) in rows(b) {
                tr {
                    td { (name) }
                    @for x in [&a.azimuth, &a.elevation] {
                        td.num { (num(x.rms_mrad)) }
                        td.num { (opt(x.predicted_rms_mrad)) }
                        td.num { (num(x.peak_mrad)) }
                        @if jitter {
                            td.num { (opt(x.jitter_mrad)) }
                            td.num { (opt(x.predicted_jitter_mrad)) }
                        }
                    }
                }
            }
        } }
        @if !b.absent.is_empty() {
            p { "Not in this scenario (not run): " (b.absent.join(", ")) "." }
        }
        p { code { "budget.json" } " holds these numbers." }
    };
    write(
        &dir.join("report.html"),
        &page(&format!("azel budget {}", b.scenario), body),
    )?;
    Ok(figs)
}
