//! A scenario's `report.html`: what ran, warnings, the spec verdicts, the
//! figures (each with what to look at), the metrics, the gains with the
//! equation each came from, and every parameter.
//!
//! Units: the page announces angles in mrad and rates in mrad/s, and keeps to
//! it: metrics named in rad or rad/s are shown in mrad or mrad/s (the unit
//! column says which; `summary.json` keeps SI), designed gains in engineering
//! notation with their SI unit (an angle limit of `0.00312 rad` reads
//! `3.12 mrad`). The controller configuration and the scenario file are shown
//! as they are, in SI units named in each field.

use std::path::Path;

use azel_control::PlatformConfig;
use azel_design::design::{GainProvenance, PaperDesign};
use azel_design::report::PlatformReport;
use maud::{Markup, html};

use super::{figure, num, spec_table, write};
use crate::ReportError;
use crate::design::{
    Fig6Map, Fig6Svg, MapOptions, fig6_heat_maps, in_use, render_fig6_svgs, write_fig6_svgs,
};
use crate::figures::{Figure, scenario_figures};
use crate::sc::{ControlMode, DesignChoice, InertialLawChoice, RunOutput, Scenario, Summary};
use crate::units::{eng, named, split_unit};

/// Points per axis of the Fig. 6 maps on the pages (`azel design --plot` has its own).
pub const MAP_POINTS: usize = 80;

/// What the page says about where the gains came from.
#[derive(Debug, Clone, Copy)]
pub enum Gains<'a> {
    /// Designed by the paper's formulas: one record per gain.
    Paper(&'a [GainProvenance]),
    /// Given in the scenario file.
    Explicit,
    /// Open loop: no controller.
    None,
}

/// A warning about the run, shown in the page's "Warnings" section:
/// `(code, message)`, e.g. `("sampled_margin_low", "azimuth: ...")`.
pub type Warning<'a> = (&'a str, &'a str);

/// Everything a scenario's `report.html` shows.
#[derive(Debug, Clone, Copy)]
pub struct ScenarioPage<'a> {
    /// The scenario as loaded (every default filled in).
    pub scenario: &'a Scenario,
    /// The run's summary.
    pub summary: &'a Summary,
    /// The figures, in reading order, as files in the page's folder.
    pub figures: &'a [Figure],
    /// Where the gains came from.
    pub gains: Gains<'a>,
    /// The controller configuration as JSON (what ran), if closed loop.
    pub config_json: Option<&'a str>,
    /// Warnings about the run (the section is left out when empty).
    pub warnings: &'a [Warning<'a>],
    /// Link back to the index page (`../index.html` under `azel paper`), if any.
    pub index_href: Option<&'a str>,
}

/// A run to report on, as plain data.
#[derive(Debug, Clone, Copy)]
pub struct ScenarioRun<'a> {
    /// The scenario as loaded.
    pub scenario: &'a Scenario,
    /// The simulation's output (trace and summary).
    pub output: &'a RunOutput,
    /// The paper design the gains came from (`design = "paper"`).
    pub design: Option<&'a PaperDesign>,
    /// The controller configuration that ran (closed loop).
    pub config: Option<&'a PlatformConfig<f64>>,
    /// The analysis of those gains made when the run was resolved (Fig. 6 is
    /// drawn from it, so the page shows the loops the run's warnings speak of).
    pub analysis: Option<&'a PlatformReport>,
    /// Figures already written into the folder (the comparison figure).
    pub extra: &'a [Figure],
    /// Warnings about the run.
    pub warnings: &'a [Warning<'a>],
    /// Link back to the index page, if any.
    pub index_href: Option<&'a str>,
}

fn mode_text(s: &Scenario) -> String {
    match &s.control {
        None => "open loop (prescribed amplifier commands)".into(),
        Some(c) => format!(
            "closed loop, {}, gains {}",
            match (c.mode, c.law) {
                (ControlMode::Position, _) =>
                    "position mode: PD (5) for the move, fine PID inside the ellipse (10)",
                (_, InertialLawChoice::Cascade) =>
                    "inertial mode: the cascade of Fig. 4 (inner PI on the tachometer rate, \
                     outer scheduled PI on the gyro rate)",
                (_, InertialLawChoice::FrictionCompensation) =>
                    "inertial mode: a single PI loop on the gyro rate with static-model \
                     friction compensation (after Altpeter 1999)",
            },
            match c.design {
                DesignChoice::Paper => "designed by the paper's formulas",
                DesignChoice::Explicit => "given in the scenario",
            }
        ),
    }
}

fn law_name(s: &Scenario) -> &'static str {
    match s.control.as_ref().map(|c| c.law) {
        Some(InertialLawChoice::FrictionCompensation) => "friction_compensation",
        _ => "cascade",
    }
}

/// A metric as the page shows it: `(quantity, unit, factor)` from its name:
/// rad and rad/s become mrad and mrad/s (factor 1000).
fn metric_unit(name: &str) -> (String, String, f64) {
    let (base, unit) = split_unit(name);
    let quantity = base.replace('_', " ");
    match unit {
        "rad" => (quantity, "mrad".into(), 1e3),
        "rad/s" => (quantity, "mrad/s".into(), 1e3),
        "" if base.ends_with("_percent") => (
            base.trim_end_matches("_percent").replace('_', " "),
            "%".into(),
            1.0,
        ),
        other => (quantity, other.into(), 1.0),
    }
}

fn metrics_table(sum: &Summary) -> Markup {
    let mut names: Vec<&String> = sum.metrics.values().flat_map(|m| m.keys()).collect();
    names.sort();
    names.dedup();
    html! {
        div.wide { table {
            tr {
                th { "metric" } th { "unit" }
                @for a in sum.metrics.keys() { th { (a) } }
                th { "in summary.json" }
            }
            @for n in names {
                @let (quantity, unit, factor) = metric_unit(n);
                tr {
                    td { (quantity) }
                    td { (unit) }
                    @for m in sum.metrics.values() {
                        td.num { (m.get(n).map_or("—".to_string(), |v| num(factor * v))) }
                    }
                    td { code { (n) } }
                }
            }
        } }
        p { "Angles and rates are shown in mrad and mrad/s; " code { "summary.json" }
            " keeps the SI values under the names in the last column (" code { "_rad" } ", "
            code { "_rad_s" } ", " code { "_mrad" } ", " code { "_s" } ", " code { "_percent" }
            " name the unit)." }
    }
}

/// The axes of some records, in order of first appearance.
fn axes<'a>(prov: &[&'a GainProvenance]) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for p in prov {
        if !out.contains(&p.axis) {
            out.push(p.axis);
        }
    }
    out
}

fn gains_section(page: &ScenarioPage) -> Markup {
    match page.gains {
        Gains::Paper(prov) => {
            let law = law_name(page.scenario);
            let (shown, hidden): (Vec<&GainProvenance>, Vec<&GainProvenance>) =
                prov.iter().partition(|g| in_use(g.gain, law));
            html! {
                p { "Designed from the plant parameters by the paper's formulas ("
                    code { "design = \"paper\"" } "); each row names the equation and its inputs. \
                    Values in SI units with prefixes (an angle of 0.001 rad reads 1 mrad)." }
                @if !hidden.is_empty() {
                    p { (hidden.len()) " gains of the other inertial law, not in use, are left out ("
                        code { "azel design " (page.scenario.name) " --all" } " lists them)." }
                }
                @for axis in axes(&shown) {
                    h3 { (axis) }
                    div.wide { table.full {
                        tr { th { "gain" } th { "value" } th { "formula" } th { "inputs" } th { "note" } }
                        @for g in shown.iter().filter(|g| g.axis == axis) {
                            tr {
                                td.gain { code { (g.gain) } }
                                td.num {
                                    @if g.unit.trim() == "-" { "(a choice)" } @else { (eng(g.value, g.unit)) }
                                }
                                td { (g.formula) }
                                td { (g.inputs.iter().map(|i| named((i.name, i.value))).collect::<Vec<_>>().join(", ")) }
                                td { (g.note.as_deref().unwrap_or("")) }
                            }
                        }
                    } }
                }
            }
        }
        Gains::Explicit => html! {
            p { "Given explicitly in the scenario file (" code { "[control.gains]" } ")." }
        },
        Gains::None => html! { p { "Open loop: no controller." } },
    }
}

/// The page's markup (`dir` holds the figure files).
///
/// # Errors
/// [`ReportError::Io`] if a figure file cannot be read.
pub fn render(dir: &Path, page: &ScenarioPage) -> Result<String, ReportError> {
    let s = page.scenario;
    let sum = page.summary;
    let failed = sum.specs.iter().filter(|v| !v.pass).count();
    let banner = if sum.specs.is_empty() {
        "This scenario has no specs.".to_string()
    } else if failed == 0 {
        format!("Every spec passed ({} checked).", sum.specs.len())
    } else {
        format!("{failed} of {} specs FAILED.", sum.specs.len())
    };
    let figures = page
        .figures
        .iter()
        .map(|f| figure(dir, "", f, &f.title))
        .collect::<Result<Vec<Markup>, ReportError>>()?;
    let toml = s.to_toml();
    let rows: [(&str, String); 7] = [
        ("simulated time", eng(sum.duration_s, "s")),
        ("friction model", sum.friction_model.clone()),
        ("controller", mode_text(s)),
        ("control rate", eng(sum.control_rate_hz, "Hz")),
        ("integration step", eng(sum.step_s, "s")),
        ("wall time of the simulation", eng(sum.wall_time_s, "s")),
        ("azel version", sum.azel_version.clone()),
    ];
    let body = html! {
        @if let Some(href) = page.index_href {
            nav { a href=(href) { "← all scenarios (index)" } }
        }
        h1 { (s.name) }
        p { (s.description) }
        p class={ "banner " (if sum.pass { "pass" } else { "fail" }) } { (banner) }
        @if !page.warnings.is_empty() {
            section.warnings id="warnings" {
                h2 { "Warnings" }
                ul {
                    @for (code, message) in page.warnings {
                        li { code { (code) } ": " (message) }
                    }
                }
            }
        }
        p { "azel reproduces the IFAC 2001 paper “Inertial stabilization controller for a 2 DOF \
             platform”: an azimuth/elevation platform on a moving vehicle, with strong friction, \
             held in position (precision 0.2 mrad) or stabilized in inertial space (pointing \
             error at most 0.5 mrad). This page shows one simulated scenario: what ran, \
             whether each spec held, the figures (each with what to look at), the metrics, the \
             controller gains with the equation each came from, and every parameter. Angles \
             of the axes are in mrad (1 mrad = 0.057 degree) and their rates in mrad/s, in the \
             tables and the figures; gains are in SI units with prefixes, the controller \
             configuration and the scenario file in the SI units their field names give. \
             “Inertial” means measured in space rather than relative to the vehicle." }
        h2 { "What ran" }
        table {
            @for (k, v) in &rows { tr { th { (k) } td { (v) } } }
        }
        h2 { "Specs" }
        @if sum.specs.is_empty() {
            p { "No specs." }
        } @else {
            p { "A spec passes when its value is at most its limit." }
            (spec_table(&[sum], false))
        }
        @if !sum.segments.is_empty() {
            h2 { "Segments" }
            (segments_table(sum))
        }
        h2 { "Figures" }
        @for f in &figures { (f) }
        h2 { "Metrics" }
        (metrics_table(sum))
        h2 { "Gains and where they came from" }
        (gains_section(page))
        @if let Some(j) = page.config_json {
            details {
                summary { "The controller configuration that ran (JSON, SI units: rad, rad/s, V, s)" }
                pre { (j) }
            }
        }
        h2 { "Parameters" }
        @match &toml {
            Ok(t) => details {
                summary { "The scenario with every default filled in (TOML, SI units named in each field; "
                    code { "azel scenarios show " (s.name) " --resolved" } " prints it)" }
                pre { (t) }
            },
            Err(e) => p { "(cannot print the scenario: " (e.to_string()) ")" },
        }
        h2 { "Files" }
        ul {
            li { a href="summary.json" { "summary.json" } ": what ran, metrics, verdicts" }
            li { a href="trace.csv" { "trace.csv" } ": the time series (SI units in the column names)" }
        }
    };
    Ok(super::page(&format!("azel: {}", s.name), body))
}

/// The mission profile's segments: each axis's peak and RMS error after the
/// segment's settling, the command jump at its start, its verdicts.
fn segments_table(sum: &crate::sc::Summary) -> Markup {
    html! {
        p { "Each segment runs its mode from its start to the next one's. Its metrics count \
             after its own settling time: in position segments the error is the setpoint \
             minus the axis angle; in inertial segments it is the line of sight's drift in \
             space from where the loop held it at the end of the settling time (minus the \
             commanded rate's integral). The command jump is the change of the command at \
             the segment's first sample: a bumpless switch keeps it at the size of one \
             sample's ordinary change." }
        div.wide { table {
            tr {
                th { "segment" } th { "mode" } th { "from (s)" } th { "to (s)" }
                th { "settling (s)" } th { "axis" } th { "peak error (mrad)" }
                th { "RMS error (mrad)" } th { "command jump (V)" } th { "verdict" }
            }
            @for seg in &sum.segments {
                @for a in &seg.axes {
                    tr {
                        td { (seg.name) }
                        td { (format!("{:?}", seg.mode).to_lowercase()) }
                        td.num { (crate::units::sig(seg.start_s, 4)) }
                        td.num { (crate::units::sig(seg.end_s, 4)) }
                        td.num { (crate::units::sig(seg.settling_s, 4)) }
                        td { (a.axis) }
                        td.num { (crate::units::sig(a.peak_error_mrad, 4)) }
                        td.num { (crate::units::sig(a.rms_error_mrad, 4)) }
                        td.num { @if a.command_jump_v.is_finite() { (crate::units::sig(a.command_jump_v, 3)) } @else { "—" } }
                        td { (super::verdict(seg.specs.iter().filter(|v| v.axis == a.axis).all(|v| v.pass))) }
                    }
                }
            }
        } }
    }
}

/// Writes `dir/report.html`.
///
/// # Errors
/// [`ReportError::Io`] if a figure cannot be read or the page cannot be written.
pub fn write_page(dir: &Path, page: &ScenarioPage) -> Result<(), ReportError> {
    write(&dir.join("report.html"), &render(dir, page)?)
}

fn fig6_figure(map: Fig6Map) -> Figure {
    let (axis, path) = (map.axis, map.path);
    let file = Path::new(&path)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or(path);
    Figure {
        svg: file,
        png: None,
        title: if map.sampled {
            format!("Fig. 6, sampled: the {axis} outer loop at the controller rate")
        } else {
            format!("Fig. 6: phase margin of the {axis} outer loop over (K_p, K_i)")
        },
        caption: if map.sampled {
            "The same map for the loop as it runs: sampled at the controller rate \
             (zero-order hold with the computation delay, forward-Euler PIs). \
             Its stable region, found numerically (orange curve), lies inside the \
             continuous boundary (14) (white curve): sampling costs margin."
                .into()
        } else {
            "Colour: the phase margin of the loop that (14) models (the inner rate loop \
             closed, PI on the gyro rate) for each gain pair; grey: unstable. The white \
             curve (outlined in black) is the stability boundary (14), K_i,max(K_p); the \
             red cross is the designed gain pair."
                .into()
        },
    }
}

/// The Fig. 6 maps of a scenario's page, computed and drawn in memory ahead of
/// the page by [`page_maps`] (they depend on the analysis, not on the run).
#[derive(Debug)]
pub struct PageMaps(Option<Result<Vec<Fig6Svg>, ReportError>>);

/// The Fig. 6 maps [`write_scenario_report`] draws for scenario `s` with the
/// analysis its run was resolved with (inertial scenarios with an analysis;
/// none for others), computed and drawn in memory, not written. `azel run`
/// computes them while the simulation runs and hands them to
/// [`write_scenario_report_with`], which writes them. A failure
/// is kept and reported by the page, as if computed there.
pub fn page_maps(s: &Scenario, analysis: Option<&PlatformReport>) -> PageMaps {
    PageMaps(analysis.filter(|_| has_maps(s)).map(|rep| {
        let opts = MapOptions {
            points: MAP_POINTS,
            ..MapOptions::default()
        };
        fig6_heat_maps(rep, &s.sensors.gyro, &opts).and_then(render_fig6_svgs)
    }))
}

/// Whether the page of `s` shows Fig. 6 when its run has an analysis: an
/// inertial scenario.
fn has_maps(s: &Scenario) -> bool {
    s.control
        .as_ref()
        .is_some_and(|c| c.mode == ControlMode::Inertial)
}

/// Draws a run's figures into `dir` (Fig. 6 first for inertial scenarios, then
/// [`scenario_figures`], then `run.extra`) and writes `dir/report.html`;
/// returns the figures. `azel run` and `azel paper` both call it.
///
/// # Errors
/// [`ReportError`] if the loops cannot be analysed, a figure cannot be drawn or
/// the page cannot be written.
pub fn write_scenario_report(dir: &Path, run: &ScenarioRun) -> Result<Vec<Figure>, ReportError> {
    write_scenario_report_with(dir, run, None)
}

/// As [`write_scenario_report`], with the Fig. 6 maps computed ahead
/// ([`page_maps`] of the same scenario and analysis), or computed here when
/// `maps` is `None`. The files are the same either way.
///
/// # Errors
/// As [`write_scenario_report`].
pub fn write_scenario_report_with(
    dir: &Path,
    run: &ScenarioRun,
    maps: Option<PageMaps>,
) -> Result<Vec<Figure>, ReportError> {
    let s = run.scenario;
    let analysis = run.analysis;
    let mut figs = Vec::new();
    let shown = match &maps {
        Some(PageMaps(m)) => m.is_some(),
        None => has_maps(s) && analysis.is_some(),
    };
    // The Fig. 6 maps (from the analysis) and the run's figures (from the
    // trace) are independent: drawn on two threads, listed in this order.
    let draw_maps = move || {
        let PageMaps(m) = maps.unwrap_or_else(|| page_maps(s, analysis));
        m.map(|m| m.and_then(|m| write_fig6_svgs(&m, dir)))
    };
    let (maps, run_figs) = if shown {
        std::thread::scope(|sc| {
            let m = sc.spawn(draw_maps);
            let f = scenario_figures(s, run.output, run.config, dir);
            // A panic drawing the maps is re-raised here, as if drawn on this thread.
            let m = m.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
            (m, f)
        })
    } else {
        (None, scenario_figures(s, run.output, run.config, dir))
    };
    if let Some(m) = maps {
        figs.extend(m?.into_iter().map(fig6_figure));
    }
    figs.extend(run_figs?);
    figs.extend(run.extra.iter().cloned());
    let gains = match (&s.control, run.design) {
        (None, _) => Gains::None,
        (Some(_), Some(d)) => Gains::Paper(&d.provenance),
        (Some(_), None) => Gains::Explicit,
    };
    let config_json = run
        .config
        .and_then(|c| serde_json::to_string_pretty(c).ok());
    let page = ScenarioPage {
        scenario: s,
        summary: &run.output.summary,
        figures: &figs,
        gains,
        config_json: config_json.as_deref(),
        warnings: run.warnings,
        index_href: run.index_href,
    };
    write_page(dir, &page)?;
    Ok(figs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn page_text(warnings: &[Warning], index_href: Option<&str>) -> String {
        let s = azel_scenario::builtin("fig8-position-steps")
            .expect("a built-in")
            .load()
            .expect("loads");
        let mut az = BTreeMap::new();
        az.insert("final_angle_rad".to_string(), 0.1);
        let summary = Summary {
            scenario: s.name.clone(),
            azel_version: "0.1.0".into(),
            duration_s: 8.0,
            control_rate_hz: 1000.0,
            computation_delay_s: 1e-4,
            seed: 0,
            step_s: 5e-4,
            friction_model: "static".into(),
            metrics: BTreeMap::from([("azimuth".to_string(), az)]),
            specs: Vec::new(),
            pass: true,
            numerics: Default::default(),
            warnings: Vec::new(),
            segments: Vec::new(),
            wall_time_s: 0.1,
        };
        let page = ScenarioPage {
            scenario: &s,
            summary: &summary,
            figures: &[],
            gains: Gains::Explicit,
            config_json: Some("{\"a\": \"<b>\"}"),
            warnings,
            index_href,
        };
        let tmp = tempfile::tempdir().expect("tmp");
        render(tmp.path(), &page).expect("renders")
    }

    fn parse(text: &str) -> roxmltree::Document<'_> {
        roxmltree::Document::parse_with_options(
            text,
            roxmltree::ParsingOptions {
                allow_dtd: true,
                ..roxmltree::ParsingOptions::default()
            },
        )
        .expect("well-formed XHTML")
    }

    #[test]
    fn maps_computed_ahead_give_the_same_files() {
        let mut s = azel_scenario::builtin("fig10-inertial-lugre")
            .expect("a built-in")
            .load()
            .expect("loads");
        s.duration_s = 0.5;
        let r = azel_scenario::resolve(&s).expect("resolves");
        let out = r.run().expect("runs");
        let run = ScenarioRun {
            scenario: &s,
            output: &out,
            design: r.design.as_ref(),
            config: r.config(),
            analysis: r.analysis.as_ref(),
            extra: &[],
            warnings: &[],
            index_href: None,
        };
        let (here, ahead) = (
            tempfile::tempdir().expect("tmp"),
            tempfile::tempdir().expect("tmp"),
        );
        let a = write_scenario_report(here.path(), &run).expect("writes");
        let maps = page_maps(&s, r.analysis.as_ref());
        let b = write_scenario_report_with(ahead.path(), &run, Some(maps)).expect("writes");
        let files = |d: &Path| {
            let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
                .expect("lists")
                .map(|e| {
                    let e = e.expect("entry");
                    let name = e.file_name().to_string_lossy().into_owned();
                    (name, std::fs::read(e.path()).expect("reads"))
                })
                .collect();
            v.sort();
            v
        };
        let (fa, fb) = (files(here.path()), files(ahead.path()));
        let names: Vec<&str> = fa.iter().map(|(n, _)| n.as_str()).collect();
        assert!(
            names.contains(&"fig6-map-sampled-azimuth.svg") && names.contains(&"report.html"),
            "{names:?}"
        );
        assert_eq!(a.len(), b.len());
        assert!(fa == fb, "the folders differ");
    }

    #[test]
    fn warnings_show_in_their_own_section_escaped() {
        let text = page_text(&[("unstable_sampled", "azimuth <outer> & \"inner\"")], None);
        let doc = parse(&text);
        let section = doc
            .descendants()
            .find(|n| n.attribute("id") == Some("warnings"))
            .expect("a warnings section");
        let words: String = section.descendants().filter_map(|n| n.text()).collect();
        assert!(words.contains("Warnings"), "{words}");
        assert!(
            words.contains("unstable_sampled: azimuth <outer> & \"inner\""),
            "{words}"
        );
        assert!(
            text.contains("azimuth &lt;outer&gt; &amp; &quot;inner&quot;"),
            "escaped"
        );
        // The JSON in the page is escaped too.
        assert!(text.contains("&lt;b&gt;"));
    }

    #[test]
    fn no_warnings_no_section_and_no_index_link_unless_given() {
        let text = page_text(&[], None);
        let doc = parse(&text);
        assert!(
            !doc.descendants()
                .any(|n| n.attribute("id") == Some("warnings"))
        );
        assert!(!text.contains("index.html"));
        let linked = page_text(&[], Some("../index.html"));
        assert!(linked.contains("<a href=\"../index.html\">"), "{linked}");
    }

    #[test]
    fn the_metric_in_rad_shows_in_mrad() {
        let text = page_text(&[], None);
        assert!(
            text.contains("<td>final angle</td><td>mrad</td><td class=\"num\">100</td>"),
            "{text}"
        );
    }

    #[test]
    fn metrics_in_rad_are_shown_in_mrad() {
        assert_eq!(
            metric_unit("final_angle_rad"),
            ("final angle".to_string(), "mrad".to_string(), 1e3)
        );
        assert_eq!(
            metric_unit("rms_inertial_rate_rad_s"),
            ("rms inertial rate".to_string(), "mrad/s".to_string(), 1e3)
        );
        assert_eq!(
            metric_unit("max_inertial_position_mrad"),
            ("max inertial position".to_string(), "mrad".to_string(), 1.0)
        );
        assert_eq!(
            metric_unit("overshoot_percent"),
            ("overshoot".to_string(), "%".to_string(), 1.0)
        );
        assert_eq!(
            metric_unit("settling_time_s"),
            ("settling time".to_string(), "s".to_string(), 1.0)
        );
    }
}
