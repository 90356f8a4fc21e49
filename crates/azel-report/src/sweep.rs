//! The figure and the page of `azel sweep`: a loop's measured frequency response
//! (gain, phase, coherence) over the design model's, from an
//! `azel_scenario::sweep::SweepReport`.
//!
//! | file | shows |
//! |---|---|
//! | `sweep-LOOP-AXIS.svg/.png` | gain (dB) and phase (deg) measured and modelled against frequency (Hz, log), and the coherence with the 0.95 line |
//! | `report.html` | the settings, the verdict of the comparison, the notes, the figure, the points |

use std::path::Path;

use azel_scenario::sweep::{SweepReport, TRUSTED_COHERENCE};
use maud::html;

use crate::ReportError;
use crate::figures::{Figure, both_formats};
use crate::html::{figure, write};
use crate::plot::{LineChart, Series, render_panels};
use crate::units::sig;

/// The file stem of a sweep's figure: `sweep-LOOP-AXIS`.
pub fn figure_stem(r: &SweepReport) -> String {
    format!("sweep-{}-{}", r.settings.loop_kind.name(), r.axis)
}

/// Draws `sweep-LOOP-AXIS.svg` and `.png` into `dir`.
///
/// # Errors
/// [`ReportError`] when a file cannot be drawn.
pub fn sweep_figure(r: &SweepReport, dir: &Path) -> Result<Figure, ReportError> {
    let name = r.settings.loop_kind.name();
    let f = |g: fn(&azel_scenario::sweep::SweepPoint) -> f64| -> Vec<(f64, f64)> {
        r.points.iter().map(|p| (p.frequency_hz, g(p))).collect()
    };
    let chart = |title: String, y: &str| {
        let mut c = LineChart::new(title, "frequency (Hz)", y);
        c.log_x = true;
        c
    };
    let mut gain = chart(
        format!("{name} loop, {}: closed-loop gain", r.axis),
        "gain (dB)",
    );
    gain.series
        .push(Series::new("measured (simulation)", f(|p| p.gain_db)));
    gain.series
        .push(Series::new("model (design)", f(|p| p.model_gain_db)));
    let mut phase = chart(format!("{name} loop, {}: phase", r.axis), "phase (deg)");
    phase
        .series
        .push(Series::new("measured (simulation)", f(|p| p.phase_deg)));
    phase
        .series
        .push(Series::new("model (design)", f(|p| p.model_phase_deg)));
    let mut coh = chart(format!("{name} loop, {}: coherence", r.axis), "coherence");
    coh.series
        .push(Series::new("coherence gamma^2", f(|p| p.coherence)));
    coh.hline(
        format!("trusted from {TRUSTED_COHERENCE}"),
        TRUSTED_COHERENCE,
    );
    both_formats(
        dir,
        &figure_stem(r),
        format!("Measured frequency response: {name} loop, {}", r.axis),
        format!(
            "The closed loop from the injection at the {name} loop's reference to its output \
             ({}), measured in the simulation with a random-phase multisine and the H1 \
             estimator, over the design's sampled model. Where the coherence is below \
             {TRUSTED_COHERENCE} the measured point is not the linear response (friction, a \
             limit cycle, noise or saturation).",
            r.unit
        ),
        |path| Ok(render_panels(path, (900, 330), &[&gain, &phase, &coh])?),
    )
}

/// Writes `dir/report.html` for a sweep whose figure is `fig`.
///
/// # Errors
/// [`ReportError::Io`] when the figure cannot be read or the page written.
pub fn write_sweep_page(dir: &Path, r: &SweepReport, fig: &Figure) -> Result<(), ReportError> {
    let s = &r.settings;
    let fig = figure(dir, "", fig, &fig.title)?;
    let trusted = r.points.len() - r.low_coherence_points;
    let rows: [(&str, String); 9] = [
        ("loop", s.loop_kind.name().to_string()),
        ("axis", r.axis.clone()),
        (
            "injection RMS",
            format!("{} {}", sig(s.amplitude, 4), r.unit),
        ),
        (
            "band",
            format!(
                "{} to {} Hz, {} lines",
                sig(r.points.first().map_or(f64::NAN, |p| p.frequency_hz), 4),
                sig(r.points.last().map_or(f64::NAN, |p| p.frequency_hz), 4),
                r.points.len()
            ),
        ),
        (
            "averaging",
            format!(
                "{} realizations x {} periods of {} samples",
                s.realizations, s.periods, r.period_samples
            ),
        ),
        ("simulated time", format!("{} s", sig(r.simulated_s, 4))),
        ("model", r.model.clone()),
        ("phase seed", s.seed.to_string()),
        ("azel version", r.azel_version.clone()),
    ];
    let body = html! {
        h1 { "Sweep: " (r.scenario) }
        p { "The frequency response of one loop, measured as a bench analyser measures it: \
             a known signal is added at the loop's reference, the simulated platform runs \
             with the controller as built, and the response is estimated from the recorded \
             signals alone. Beside it, the design's sampled model of the same loop." }
        p class={ "banner " (if r.low_coherence_points == 0 { "pass" } else { "fail" }) } {
            (trusted) " of " (r.points.len()) " points have a coherence of at least "
            (TRUSTED_COHERENCE) "; over them the measurement differs from the model by at most "
            (sig(r.max_gain_error_db, 3)) " dB and " (sig(r.max_phase_error_deg, 3)) " degrees."
        }
        @if !r.notes.is_empty() {
            section.warnings { h2 { "Notes" } ul { @for n in &r.notes { li { (n) } } } }
        }
        h2 { "What ran" }
        table { @for (k, v) in &rows { tr { th { (k) } td { (v) } } } }
        h2 { "Figure" }
        (fig)
        h2 { "Points" }
        div.wide { table {
            tr { th { "frequency (Hz)" } th { "gain (dB)" } th { "model (dB)" }
                 th { "phase (deg)" } th { "model (deg)" } th { "coherence" } }
            @for p in &r.points {
                tr {
                    td.num { (sig(p.frequency_hz, 4)) }
                    td.num { (sig(p.gain_db, 4)) }
                    td.num { (sig(p.model_gain_db, 4)) }
                    td.num { (sig(p.phase_deg, 4)) }
                    td.num { (sig(p.model_phase_deg, 4)) }
                    td.num { (sig(p.coherence, 4)) }
                }
            }
        } }
        h2 { "Files" }
        ul { li { a href="sweep.json" { "sweep.json" } ": the points and the settings (" code { "azel sweep --json" } " prints the same)" } }
    };
    write(
        &dir.join("report.html"),
        &crate::html::page(&format!("azel sweep: {}", r.scenario), body),
    )
}
