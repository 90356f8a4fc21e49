//! `azel budget SCENARIO [--json] [--out DIR] [--force] [--seed N]`: the
//! pointing-error budget (`azel_budget`): each error source alone, all together,
//! their root-sum-square, the linear prediction beside each gyro noise term;
//! printed as a table or as JSON, and with `--out` written as `budget.json`, bar
//! charts (SVG + PNG) and `report.html` (folder marker `.azel-budget`).

use std::path::PathBuf;

use azel_budget::{AxisBudget, Budget, BudgetError};
use azel_sim::output::write_atomic;

use crate::{Failure, Status};

/// The arguments of `azel budget`.
#[derive(Debug, clap::Args)]
pub(crate) struct BudgetArgs {
    /// A scenario file (TOML), or the name of a built-in scenario (an inertial closed loop).
    scenario: String,
    /// Print the budget as JSON on stdout instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write DIR/budget.json, the bar charts and DIR/report.html. The folder
    /// must be missing, empty, or an earlier `azel budget` output (see --force).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write into an output folder that already holds other files (only azel
    /// budget's own files are written; the others are left alone).
    #[arg(long)]
    force: bool,
    /// Seed of every run's noise, overriding the scenario's `simulation.seed`.
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
}

/// `azel budget`.
pub(crate) fn budget(args: &BudgetArgs) -> Result<Status, Failure> {
    let src = crate::commands::source(&args.scenario)?;
    let mut s = crate::commands::load(&src)?;
    if let Some(seed) = args.seed {
        if seed > azel_sim::setup::MAX_SEED {
            return Err(Failure::BadInput(format!(
                "--seed {seed}: expected a whole number in [0, {}]",
                azel_sim::setup::MAX_SEED
            )));
        }
        s.simulation.seed = seed;
    }
    // Each run costs what the full scenario costs: its caps are checked once.
    let resolved = crate::paper_cmd::resolve(&s, None)?;
    let cost = azel_sim::estimate(&resolved.spec)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", s.name)))?;
    crate::limits::check_run(&s.name, &cost, &azel_sim::Limits::default())?;
    if let Some(dir) = &args.out {
        crate::out_dir::check_out_dir(dir, args.force, crate::out_dir::Kind::Budget)?;
    }
    let b = azel_budget::budget(&s).map_err(|e| match e {
        BudgetError::NotInertial { .. } => Failure::BadInput(e.to_string()),
        BudgetError::Run { source_name, error } => {
            let f = crate::paper_cmd::sim_failure(&s, error);
            match f {
                Failure::Diverged(m) => Failure::Diverged(format!("{m} (source: {source_name})")),
                Failure::BadInput(m) => Failure::BadInput(format!("{m} (source: {source_name})")),
                other => other,
            }
        }
    })?;
    let json = serde_json::to_string_pretty(&b)
        .map_err(|e| Failure::Internal(format!("cannot write the budget as JSON: {e}")))?;
    if args.json {
        crate::outln!("{json}");
    } else {
        crate::out!("{}", render(&b));
    }
    if let Some(dir) = &args.out {
        let path = dir.join("budget.json");
        write_atomic(&path, format!("{json}\n").as_bytes())
            .map_err(|e| Failure::BadInput(format!("{}: cannot write: {e}", path.display())))?;
        let figs = azel_report::html::budget::write_budget_report(dir, &b)
            .map_err(|e| Failure::BadInput(e.to_string()))?;
        let msg = format!(
            "wrote {}, {} figures and {}",
            path.display(),
            figs.len(),
            dir.join("report.html").display()
        );
        if args.json {
            crate::errln!("{msg}");
        } else {
            crate::outln!("{msg}");
        }
    }
    Ok(Status::Ok)
}

/// The table: one row per source, then the root-sum-square and the full run;
/// per axis RMS, its prediction, peak (and jitter with its prediction).
pub(crate) fn render(b: &Budget) -> String {
    let jitter = b.jitter_cutoff_hz.is_some();
    let name_w = b
        .sources
        .iter()
        .map(|s| s.source.len())
        .chain([15])
        .max()
        .unwrap_or(15);
    let mut out = format!(
        "pointing-error budget of {} (seed {}; RMS after {} s{}; mrad; pred. = linear prediction)\n",
        b.scenario,
        b.seed,
        b.settling_s,
        b.jitter_cutoff_hz
            .map_or(String::new(), |f| format!("; jitter above {f} Hz"))
    );
    let mut head = format!("{:name_w$}", "source");
    for axis in ["az", "el"] {
        head.push_str(&format!(
            "  {:>9} {:>9} {:>9}",
            format!("{axis} rms"),
            "pred.",
            format!("{axis} peak")
        ));
        if jitter {
            head.push_str(&format!(" {:>9} {:>9}", format!("{axis} jit"), "pred."));
        }
    }
    out.push_str(head.trim_end());
    out.push('\n');
    let cell = |v: Option<f64>| v.map_or(format!("{:>9}", "-"), |v| format!("{v:>9.4}"));
    let mut row = |name: &str, a: &AxisBudget, e: &AxisBudget| {
        let mut line = format!("{name:name_w$}");
        for x in [a, e] {
            line.push_str(&format!(
                "  {} {} {}",
                cell(Some(x.rms_mrad)),
                cell(x.predicted_rms_mrad),
                cell(Some(x.peak_mrad))
            ));
            if jitter {
                line.push_str(&format!(
                    " {} {}",
                    cell(x.jitter_mrad),
                    cell(x.predicted_jitter_mrad)
                ));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    };
    for s in &b.sources {
        row(&s.source, &s.axes.azimuth, &s.axes.elevation);
    }
    row("root-sum-square", &b.rss.azimuth, &b.rss.elevation);
    row("all together", &b.total.azimuth, &b.total.elevation);
    if !b.absent.is_empty() {
        out.push_str(&format!("not in this scenario: {}\n", b.absent.join(", ")));
    }
    out
}
