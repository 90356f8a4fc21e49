//! `azel paper [--out DIR] [--force]`: the paper's results from one command, and
//! the scenario folder (summary, trace, figures, report) that `azel run` writes too.
//!
//! # The output folder
//!
//! Checked before any simulation runs, by the rule every command shares
//! ([`crate::out_dir`], marker `.azel-paper`).
//!
//! # Cost
//!
//! `paper_design` is the costly part of setting a scenario up (about 10 ms in
//! release, `cargo bench -p azel-scenario --bench resolve`), so each distinct
//! (plant, gyro, targets) is designed once and shared; the designs, then the
//! scenarios (simulation, figures, report), run in parallel threads.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use azel_design::design::PaperDesign;
use azel_scenario::{self as scenario, DesignChoice, Resolved, Scenario};
use azel_sim::output::{write_atomic, write_atomic_with};
use azel_sim::{RunOutput, SimError, Summary};

use azel_report::figures::{self, Figure};
use azel_report::html::index::{IndexEntry, findings, write_index};
use azel_report::html::scenario::{PageMaps, ScenarioRun, Warning, write_scenario_report_with};
use azel_report::summary::render_verdicts;

use crate::{Failure, Status};

/// The paper's scenarios, in reading order, with the figures each reproduces.
const PAPER: [(&str, &str); 4] = [
    ("fig8-position-steps", "Figs. 8-9"),
    ("fig10-inertial-static", "Figs. 6, 7, 10, 11"),
    ("fig10-inertial-lugre", "Figs. 10-11, LuGre plant"),
    ("comparison-friction-comp-lugre", "Section 4, comparison"),
];
/// The two runs of the comparison figure: (cascade, friction compensation).
const COMPARISON: (&str, &str) = ("fig10-inertial-lugre", "comparison-friction-comp-lugre");

/// A simulator error as the CLI reports it (divergence: exit 3).
pub(crate) fn sim_failure(s: &Scenario, e: SimError) -> Failure {
    match e {
        SimError::Diverged { .. } => Failure::Diverged(format!("{}: {e}", s.name)),
        other => Failure::BadInput(format!("{}: {other}", s.name)),
    }
}

/// Resolves a scenario (designing unless `design` is given) and prints what the
/// analysis of its gains warns about, on stderr, before anything is simulated.
pub(crate) fn resolve(s: &Scenario, design: Option<PaperDesign>) -> Result<Resolved, Failure> {
    resolve_in(s, design, None)
}

/// As [`resolve`]; a refusal (a target the design cannot meet) is located in the
/// scenario's text, `(text, origin)`, when given.
pub(crate) fn resolve_in(
    s: &Scenario,
    design: Option<PaperDesign>,
    source: Option<(&str, &str)>,
) -> Result<Resolved, Failure> {
    let r = azel_scenario::resolve_with_design(s, design).map_err(|e| {
        let located = source
            .and_then(|(text, origin)| scenario::load::Source::parse(text, origin).ok())
            .map(|src| src.field_error(&e).to_string());
        Failure::BadInput(located.unwrap_or_else(|| format!("{}: {e}", s.name)))
    })?;
    for w in &r.warnings {
        crate::errln!("warning: {}: [{}] {}", s.name, w.code, w.message);
    }
    Ok(r)
}

/// Runs a resolved scenario.
pub(crate) fn simulate(r: &Resolved) -> Result<RunOutput, Failure> {
    r.run().map_err(|e| sim_failure(&r.scenario, e))
}

fn io_fail(path: &Path) -> impl Fn(std::io::Error) -> Failure + '_ {
    move |e| Failure::BadInput(format!("{}: cannot write: {e}", path.display()))
}

/// Writes the figures and `report.html` of a run into `dir` (which holds or will
/// hold its summary.json and trace.csv); returns the figures. `index_href`
/// links the page back to an index (`azel paper`); `maps` are the page's Fig. 6
/// maps if computed ahead (`azel run`), else they are computed here.
pub(crate) fn write_figures_and_report(
    dir: &Path,
    s: &Scenario,
    out: &RunOutput,
    p: &Resolved,
    extra: &[Figure],
    index_href: Option<&str>,
    maps: Option<PageMaps>,
) -> Result<Vec<Figure>, Failure> {
    let warnings: Vec<Warning> = out
        .summary
        .warnings
        .iter()
        .map(|w| (w.code.as_str(), w.message.as_str()))
        .collect();
    let run = ScenarioRun {
        scenario: s,
        output: out,
        design: p.design.as_ref(),
        config: p.config(),
        analysis: p.analysis.as_ref(),
        extra,
        warnings: &warnings,
        index_href,
    };
    write_scenario_report_with(dir, &run, maps)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", s.name)))
}

/// Writes summary.json and trace.csv of a run into `dir`, each atomically
/// ([`azel_sim::output`]); the trace is streamed row by row, never held as text.
pub(crate) fn write_data(dir: &Path, out: &RunOutput) -> Result<(), Failure> {
    let sp = dir.join("summary.json");
    let mut text = serde_json::to_string_pretty(&out.summary)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", sp.display())))?;
    text.push('\n');
    write_atomic(&sp, text.as_bytes()).map_err(io_fail(&sp))?;
    let tp = dir.join("trace.csv");
    write_atomic_with(&tp, |w| out.trace.write_csv(w)).map_err(io_fail(&tp))?;
    if let Some(psd) = &out.pointing_psd {
        let pp = dir.join("pointing-psd.csv");
        write_atomic_with(&pp, |w| {
            writeln!(w, "frequency_hz,az_psd_rad2_per_hz,el_psd_rad2_per_hz")?;
            for (k, f) in psd[0].frequency_hz.iter().enumerate() {
                writeln!(w, "{f},{},{}", psd[0].density[k], psd[1].density[k])?;
            }
            Ok(())
        })
        .map_err(io_fail(&pp))?;
    }
    Ok(())
}

struct Done {
    scenario: Scenario,
    paper: &'static str,
    out: RunOutput,
    prepared: Resolved,
    figures: Vec<Figure>,
}

/// `azel paper [--out DIR] [--force]`.
pub(crate) fn paper(out: Option<&Path>, force: bool) -> Result<Status, Failure> {
    let start = Instant::now();
    let dir: PathBuf = out.map_or_else(|| Path::new("results").join("paper"), Path::to_path_buf);
    crate::out_dir::check_out_dir(&dir, force, crate::out_dir::Kind::Paper)?;

    let mut scenarios = Vec::new();
    for (name, paper) in PAPER {
        let b = scenario::builtin(name).ok_or_else(|| {
            Failure::BadInput(format!("the built-in paper scenario `{name}` is missing"))
        })?;
        scenarios.push((
            b.load().map_err(|e| Failure::BadInput(e.to_string()))?,
            paper,
        ));
    }

    // Distinct designs, in parallel.
    let mut keys: Vec<usize> = Vec::new(); // index of the scenario whose design each uses
    let mut owner = Vec::with_capacity(scenarios.len());
    for (i, (s, _)) in scenarios.iter().enumerate() {
        let same = keys
            .iter()
            .position(|&k| same_design_inputs(&scenarios[k].0, s));
        owner.push(match same {
            Some(j) => j,
            None => {
                keys.push(i);
                keys.len() - 1
            }
        });
    }
    let designs: Vec<Option<PaperDesign>> = std::thread::scope(|sc| {
        let handles: Vec<_> = keys
            .iter()
            .map(|&k| {
                let s = &scenarios[k].0;
                sc.spawn(move || {
                    let c = s.control.as_ref()?;
                    (c.design == DesignChoice::Paper)
                        .then(|| azel_scenario::resolve::paper_design(s).ok())
                        .flatten()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or(None))
            .collect()
    });

    // The scenarios, in parallel.
    let results: Vec<Result<Done, Failure>> = std::thread::scope(|sc| {
        let handles: Vec<_> = scenarios
            .iter()
            .zip(&owner)
            .map(|((s, paper), &o)| {
                let design = designs[o].clone();
                let sub = dir.join(&s.name);
                sc.spawn(move || -> Result<Done, Failure> {
                    let prepared = resolve(s, design)?;
                    let out = simulate(&prepared)?;
                    fs::create_dir_all(&sub).map_err(io_fail(&sub))?;
                    write_data(&sub, &out)?;
                    Ok(Done {
                        scenario: s.clone(),
                        paper,
                        out,
                        prepared,
                        figures: Vec::new(),
                    })
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|p| Err(Failure::internal("a scenario thread", p.as_ref())))
            })
            .collect()
    });
    let mut done = results
        .into_iter()
        .collect::<Result<Vec<Done>, Failure>>()?;

    // The comparison figure needs two runs; it goes into the comparison's folder.
    let find = |name: &str| done.iter().position(|d| d.scenario.name == name);
    let mut extra: Vec<Vec<Figure>> = vec![Vec::new(); done.len()];
    if let (Some(a), Some(b)) = (find(COMPARISON.0), find(COMPARISON.1)) {
        let limit = done[b]
            .scenario
            .control
            .as_ref()
            .map(|c| c.specs)
            .unwrap_or_default()
            .inertial_pointing_mrad;
        let f = figures::comparison_figure(
            [
                ("cascade (fig10-inertial-lugre)", &done[a].out),
                ("friction compensation", &done[b].out),
            ],
            limit,
            &dir.join(&done[b].scenario.name),
        )
        .map_err(|e| Failure::BadInput(e.to_string()))?;
        extra[b].push(f);
    }

    // Figures and reports, in parallel.
    let figs: Vec<Result<Vec<Figure>, Failure>> = std::thread::scope(|sc| {
        let handles: Vec<_> = done
            .iter()
            .zip(&extra)
            .map(|(d, extra)| {
                let sub = dir.join(&d.scenario.name);
                sc.spawn(move || {
                    write_figures_and_report(
                        &sub,
                        &d.scenario,
                        &d.out,
                        &d.prepared,
                        extra,
                        Some("../index.html"),
                        None,
                    )
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|p| Err(Failure::internal("a report thread", p.as_ref())))
            })
            .collect()
    });
    for (d, f) in done.iter_mut().zip(figs) {
        d.figures = f?;
    }

    let summaries: Vec<&Summary> = done.iter().map(|d| &d.out.summary).collect();
    let sp = dir.join("summary.json");
    let mut text = serde_json::to_string_pretty(&summaries)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", sp.display())))?;
    text.push('\n');
    write_atomic(&sp, text.as_bytes()).map_err(io_fail(&sp))?;

    let pick = |scen: &str, svg: &str| -> Option<(String, Figure)> {
        let d = done.iter().find(|d| d.scenario.name == scen)?;
        let f = d.figures.iter().find(|f| f.svg == svg)?;
        Some((scen.to_string(), f.clone()))
    };
    let highlights: Vec<(String, Figure)> = [
        ("fig8-position-steps", "fig8-step-responses.svg"),
        ("fig8-position-steps", "fig9-phase-plane.svg"),
        ("fig10-inertial-static", "fig11-inertial-position.svg"),
        (COMPARISON.1, "comparison-inertial-position.svg"),
    ]
    .into_iter()
    .filter_map(|(s, f)| pick(s, f))
    .collect();
    let entries: Vec<IndexEntry> = done
        .iter()
        .map(|d| IndexEntry {
            summary: &d.out.summary,
            description: &d.scenario.description,
            paper: d.paper,
        })
        .collect();
    let findings = findings(&summaries, COMPARISON);
    let wall = start.elapsed().as_secs_f64();
    write_index(&dir, &entries, &highlights, &findings, wall)
        .map_err(|e| Failure::BadInput(e.to_string()))?;

    crate::out!("{}", render_verdicts(&summaries));
    crate::outln!(
        "wrote {} (open index.html) in {:.2} s",
        dir.display(),
        start.elapsed().as_secs_f64()
    );
    // Like `azel run --check`: a failed spec or an unstable design fails the job.
    let unstable = done.iter().any(|d| d.prepared.design_unstable());
    Ok(if summaries.iter().all(|s| s.pass) && !unstable {
        Status::Ok
    } else {
        Status::SpecFailed
    })
}

/// Whether two scenarios' paper designs are the same computation.
fn same_design_inputs(a: &Scenario, b: &Scenario) -> bool {
    match (&a.control, &b.control) {
        (Some(ca), Some(cb)) => {
            a.plant == b.plant
                && a.sensors.gyro == b.sensors.gyro
                && azel_scenario::resolve::design_targets(a, ca)
                    == azel_scenario::resolve::design_targets(b, cb)
        }
        _ => false,
    }
}
