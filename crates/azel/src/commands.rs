//! The subcommands: each returns a [`Status`] or a [`Failure`]; `main` maps them to
//! exit codes.

use std::fs;
use std::path::{Path, PathBuf};

use azel_scenario::{self as scenario, Scenario};

use crate::{Failure, Status};

/// A scenario argument: a file, or the name of a built-in.
pub(crate) enum Source {
    File(PathBuf),
    Builtin(&'static scenario::BuiltinScenario),
}

/// Files first (a file named like a built-in is what the user means), then built-ins;
/// an argument that looks like a path is a file even when it does not exist, so the
/// error names it.
pub(crate) fn source(arg: &str) -> Result<Source, Failure> {
    let path = Path::new(arg);
    if path.is_file() {
        return Ok(Source::File(path.to_path_buf()));
    }
    if let Some(b) = scenario::builtin(arg) {
        return Ok(Source::Builtin(b));
    }
    if arg.contains(std::path::MAIN_SEPARATOR) || arg.contains('/') || arg.ends_with(".toml") {
        return Ok(Source::File(path.to_path_buf()));
    }
    let names: Vec<&str> = scenario::builtins().iter().map(|b| b.name).collect();
    let hint = scenario::suggest::nearest(arg, &names)
        .map_or(String::new(), |n| format!(" (did you mean `{n}`?)"));
    Err(Failure::BadInput(format!(
        "`{arg}` is neither a scenario file nor a built-in scenario{hint} (built-ins: {}; \
         `azel scenarios` lists them)",
        names.join(", ")
    )))
}

pub(crate) fn load(src: &Source) -> Result<Scenario, Failure> {
    match src {
        Source::File(p) => {
            crate::limits::check_input_file(p, "scenario")?;
            scenario::load_file(p)
        }
        Source::Builtin(b) => b.load(),
    }
    .map_err(|e| Failure::BadInput(e.to_string()))
}

/// `azel scenarios`: the built-ins, one per line.
pub(crate) fn list() -> Result<Status, Failure> {
    let all = scenario::builtins();
    let width = all.iter().map(|b| b.name.len()).max().unwrap_or(0);
    let mut out = String::new();
    for b in all {
        out.push_str(&format!("{:width$}  {}\n", b.name, b.description));
    }
    out.push_str(
        "\n`azel scenarios show NAME` prints one to copy and edit; `azel run NAME` runs it.\n",
    );
    let campaigns = azel_campaign::builtin::builtins();
    out.push_str("\nCampaigns (`azel campaign NAME` runs one):\n");
    for b in campaigns {
        out.push_str(&format!("{:width$}  {}\n", b.name, b.description));
    }
    crate::out!("{out}");
    Ok(Status::Ok)
}

/// `azel scenarios show NAME [--resolved]`.
pub(crate) fn show(name: &str, resolved: bool) -> Result<Status, Failure> {
    if scenario::builtin(name).is_none()
        && !Path::new(name).is_file()
        && let Some(c) = azel_campaign::builtin::builtin(name)
    {
        // A campaign has no defaults to resolve: its text is all there is.
        crate::out!("{}", c.text);
        return Ok(Status::Ok);
    }
    let src = source(name)?;
    if resolved {
        let s = load(&src)?;
        let text = s.to_toml().map_err(|e| {
            Failure::BadInput(format!("{name}: cannot write the scenario as TOML: {e}"))
        })?;
        crate::out!(
            "# {}: resolved by azel {} (every default filled in)\n\n{text}",
            s.name,
            env!("CARGO_PKG_VERSION")
        );
    } else {
        match src {
            Source::Builtin(b) => crate::out!("{}", b.text),
            Source::File(p) => {
                crate::limits::check_input_file(&p, "scenario")?;
                let text = fs::read_to_string(&p).map_err(|e| {
                    Failure::BadInput(format!(
                        "{}: cannot read the scenario file: {e}",
                        p.display()
                    ))
                })?;
                crate::out!("{text}");
            }
        }
    }
    Ok(Status::Ok)
}

/// `azel scenarios show NAME --copy DIR`: writes the built-in scenario `NAME` as
/// `DIR/NAME.toml` and the data files it reads at their paths relative to it
/// (`DIR/data/LOG.csv`), so the copy loads and runs from DIR. Creates DIR and
/// its subfolders; refuses, before writing anything, to replace an existing file.
pub(crate) fn copy_builtin(name: &str, dir: &Path) -> Result<Status, Failure> {
    let Some(b) = scenario::builtin(name) else {
        let names: Vec<&str> = scenario::builtins().iter().map(|b| b.name).collect();
        return Err(Failure::BadInput(format!(
            "{name}: --copy takes a built-in scenario's name: {}",
            names.join(", ")
        )));
    };
    let mut files = vec![(dir.join(format!("{}.toml", b.name)), b.text)];
    files.extend(b.data_files().map(|(rel, text)| (dir.join(rel), text)));
    if let Some((p, _)) = files.iter().find(|(p, _)| p.exists()) {
        return Err(Failure::BadInput(format!(
            "{}: exists; --copy writes only new files (choose another DIR or remove it)",
            p.display()
        )));
    }
    for (p, text) in &files {
        if let Some(parent) = p.parent() {
            fs::create_dir_all(parent).map_err(|e| {
                Failure::BadInput(format!(
                    "{}: cannot create the folder: {e}",
                    parent.display()
                ))
            })?;
        }
        azel_sim::output::write_atomic(p, text.as_bytes())
            .map_err(|e| Failure::BadInput(format!("{}: cannot write: {e}", p.display())))?;
        crate::outln!("wrote {}", p.display());
    }
    Ok(Status::Ok)
}

/// The flags of `azel run`.
pub(crate) struct RunArgs {
    /// `--out DIR`.
    pub out: Option<PathBuf>,
    /// `--force`: write into a folder holding other files.
    pub force: bool,
    /// `--check`: exit 1 when a spec fails.
    pub check: bool,
    /// `--max-samples`, `--max-trace-mb`, `--max-output-mb`.
    pub limits: azel_sim::Limits,
    /// `--seed N`: overrides `simulation.seed`.
    pub seed: Option<u64>,
}

/// Runs of at least this many controller samples (about 5 s of wall time) show
/// their progress on stderr.
const PROGRESS_MIN_SAMPLES: u64 = 5_000_000;

/// `azel run SCENARIO [--out DIR] [--force] [--check] [--seed N] [--max-...]`.
pub(crate) fn run(arg: &str, args: &RunArgs) -> Result<Status, Failure> {
    let src = source(arg)?;
    let mut s = load(&src)?;
    if let Some(seed) = args.seed {
        if seed > azel_sim::setup::MAX_SEED {
            return Err(Failure::BadInput(format!(
                "--seed {seed}: expected a whole number in [0, {}] (a scenario file's \
                 simulation.seed is a TOML integer)",
                azel_sim::setup::MAX_SEED
            )));
        }
        s.simulation.seed = seed;
    }
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&s.name));
    // Refusals found only by the design are located in the file as written.
    let (text, origin) = match &src {
        Source::Builtin(b) => (Some(b.text.to_string()), b.origin()),
        Source::File(p) => (fs::read_to_string(p).ok(), p.display().to_string()),
    };
    let prepared =
        crate::paper_cmd::resolve_in(&s, None, text.as_deref().map(|t| (t, origin.as_str())))?;
    // The cost, then the folder, before the run: a long simulation is neither
    // started past its caps nor lost to a folder it may not write.
    let cost = azel_sim::estimate(&prepared.spec)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", s.name)))?;
    crate::limits::check_run(&s.name, &cost, &args.limits)?;
    crate::out_dir::check_out_dir(&dir, args.force, crate::out_dir::Kind::Run)?;
    // The page's Fig. 6 maps depend on the analysis alone: computed on their
    // own threads while the simulation runs (drawn only once it succeeded).
    let (output, maps) = std::thread::scope(|sc| {
        let maps =
            sc.spawn(|| azel_report::html::scenario::page_maps(&s, prepared.analysis.as_ref()));
        let output = if cost.samples >= PROGRESS_MIN_SAMPLES {
            let mut progress = crate::progress::Progress::new(&s.name, prepared.spec.duration_s);
            let out = prepared.run_observed(&mut |done, total| progress.update(done, total));
            progress.finish();
            out.map_err(|e| crate::paper_cmd::sim_failure(&s, e))
        } else {
            crate::paper_cmd::simulate(&prepared)
        };
        let maps = maps.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
        (output, maps)
    });
    let output = output?;
    let summary_path = dir.join("summary.json");
    let trace_path = dir.join("trace.csv");
    // The trace file and the figures only read the run: written side by side.
    let (data, figures) = std::thread::scope(|sc| {
        let data = sc.spawn(|| crate::paper_cmd::write_data(&dir, &output));
        let figures = crate::paper_cmd::write_figures_and_report(
            &dir,
            &s,
            &output,
            &prepared,
            &[],
            None,
            Some(maps),
        );
        (
            data.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
            figures,
        )
    });
    data?;
    let figures = figures?;
    crate::out!("{}", azel_report::summary::render_summary(&output.summary));
    crate::outln!(
        "wrote {}, {}, {} figures and {}",
        summary_path.display(),
        trace_path.display(),
        figures.len(),
        dir.join("report.html").display()
    );
    if args.check && output.summary.specs.is_empty() {
        crate::errln!(
            "note: --check: {} has no specs (an open-loop run): nothing was checked",
            s.name
        );
    }
    Ok(
        if args.check && (!output.summary.pass || prepared.design_unstable()) {
            Status::SpecFailed
        } else {
            Status::Ok
        },
    )
}
