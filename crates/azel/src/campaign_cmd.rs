//! `azel campaign`: Monte Carlo robustness campaigns (`azel-campaign`), with a
//! progress bar, shards and merge.
//!
//! ```text
//! azel campaign CAMPAIGN.toml --out DIR [--runs N] [--shard K/N] [--resume] [--quiet] [--threads N]
//! azel campaign merge DIR... --out DIR
//! ```
//!
//! On a Slurm cluster, one array task per shard, then one merge:
//!
//! ```text
//! sbatch --array=1-16 --wrap 'azel campaign paper-robustness --shard $SLURM_ARRAY_TASK_ID/16 --out shards/$SLURM_ARRAY_TASK_ID --resume --quiet'
//! azel campaign merge shards/* --out results/paper-robustness
//! ```
//!
//! (`--resume` makes a requeued task complete its shard instead of refusing the folder.)

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use azel_campaign::{Campaign, RunOptions, RunRecord, Shard, builtin, run, spec, summary};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::{Failure, Status};

/// Arguments of `azel campaign`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct CampaignArgs {
    #[command(subcommand)]
    action: Option<CampaignAction>,
    /// A campaign file (TOML), or the name of a built-in campaign (`azel scenarios`).
    #[arg(required = true)]
    campaign: Option<String>,
    /// Output folder [default: results/NAME]. Must be missing, empty, or an
    /// earlier `azel campaign` output (see --force).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write into an output folder that already holds other files (only azel's
    /// campaign files are written), and allow more --threads than cores.
    #[arg(long)]
    force: bool,
    /// Number of runs (parameter samples), overriding the file's `runs`.
    #[arg(long, value_name = "N")]
    runs: Option<u64>,
    /// Run only the K-th of N disjoint slices of the runs (1 <= K <= N).
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Complete the runs missing from an existing output folder of the same campaign.
    #[arg(long)]
    resume: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Worker threads [default: one per core; at most the cores unless --force].
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

#[derive(Debug, Subcommand)]
enum CampaignAction {
    /// Combine shard folders of one campaign into one (refuses missing or duplicated runs).
    Merge {
        /// The shard folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Output folder: missing, empty, or an earlier `azel campaign` output
        /// (see --force).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Write into an output folder that already holds other files (only
        /// azel's campaign files are written; the others are left alone).
        #[arg(long)]
        force: bool,
    },
}

fn bad(e: impl std::fmt::Display) -> Failure {
    Failure::BadInput(e.to_string())
}

fn load(arg: &str, runs: Option<u64>) -> Result<Campaign, Failure> {
    let path = Path::new(arg);
    if !path.is_file()
        && let Some(b) = builtin::builtin(arg)
    {
        return b.load(runs).map_err(bad);
    }
    let looks_like_path =
        arg.contains('/') || arg.contains(std::path::MAIN_SEPARATOR) || arg.ends_with(".toml");
    if !path.exists() && !looks_like_path {
        let names: Vec<&str> = builtin::builtins().iter().map(|b| b.name).collect();
        let hint = azel_scenario::suggest::nearest(arg, &names)
            .map_or(String::new(), |n| format!(" (did you mean `{n}`?)"));
        return Err(bad(format!(
            "`{arg}` is neither a campaign file nor a built-in campaign{hint}; built-ins: {} \
             (`azel scenarios` lists them)",
            names.join(", ")
        )));
    }
    crate::limits::check_input_file(path, "campaign")?;
    spec::load_file(path, runs).map_err(bad)
}

/// `azel campaign ...`.
pub(crate) fn campaign(args: CampaignArgs) -> Result<Status, Failure> {
    if let Some(CampaignAction::Merge { dirs, out, force }) = args.action {
        return merge(&dirs, &out, force);
    }
    let arg = args.campaign.unwrap_or_default();
    // Everything that can be refused is refused before the first run.
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(Failure::BadInput)?,
        None => Shard::default(),
    };
    if let Some(n) = args.threads {
        crate::limits::check_threads(n, args.force)?;
    }
    let c = load(&arg, args.runs)?;
    run::check_runs(&c).map_err(bad)?;
    check_simulation_cost(&c, args.threads)?;
    // The nominal design of each controller, analysed before any run.
    for ctl in &c.controllers {
        for w in &ctl.resolved.warnings {
            crate::errln!(
                "warning: {} ({}): [{}] {}",
                c.base.name,
                ctl.name,
                w.code,
                w.message
            );
        }
    }
    if shard.count > c.file.runs {
        return Err(bad(format!(
            "--shard {shard}: the campaign has only {} runs, so at most {} shards",
            c.file.runs, c.file.runs
        )));
    }
    let out = args
        .out
        .unwrap_or_else(|| Path::new("results").join(&c.file.name));
    let taken = crate::out_dir::check_out_dir(&out, args.force, crate::out_dir::Kind::Campaign)?;
    let opts = RunOptions {
        threads: args.threads,
        shard,
        resume: args.resume,
        replace: taken == crate::out_dir::Taken::Forced,
    };
    let (todo, done) = run::prepare(&c, &out, &opts).map_err(bad)?;
    let total = run::shard_runs(&c, shard).len() as u64;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} runs  {msg}  ETA {eta}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        b.set_position(done.len() as u64);
        b.enable_steady_tick(Duration::from_millis(500));
        b
    };
    let names: Vec<String> = c.controllers.iter().map(|k| k.name.clone()).collect();
    let tally = Mutex::new((0u64, vec![0u64; names.len()]));
    let count = |r: &RunRecord| {
        let mut t = tally.lock().unwrap_or_else(|p| p.into_inner());
        t.0 += 1;
        for (k, x) in r.results.iter().enumerate() {
            t.1[k] += u64::from(x.pass);
        }
        let msg: Vec<String> = names
            .iter()
            .zip(&t.1)
            .map(|(n, p)| format!("{n} {:.1}% pass", 100.0 * *p as f64 / t.0 as f64))
            .collect();
        bar.set_message(msg.join(", "));
    };
    done.iter().for_each(count);
    let start = Instant::now();
    let report = run::run_prepared(&c, &out, &opts, todo, done, &|r| {
        count(r);
        bar.inc(1);
    })
    .map_err(bad)?;
    bar.finish_and_clear();
    let elapsed = start.elapsed().as_secs_f64();
    let s = summary::write(&c, &report.records, &out).map_err(bad)?;
    azel_report::html::campaign::write_campaign_report(&out, &c, &s)
        .map_err(|e| bad(format!("{}: cannot write the report: {e}", out.display())))?;
    crate::out!("{}", summary::report_md(&s));
    crate::outln!(
        "\n{} runs now ({} already done) in {elapsed:.1} s: {:.2} runs/s ({} simulations per run)",
        report.ran,
        report.already_done,
        report.ran as f64 / elapsed.max(1e-9),
        c.controllers.len()
    );
    crate::outln!(
        "wrote {}/runs.jsonl, summary.json, report.md, report.html",
        out.display()
    );
    Ok(Status::Ok)
}

/// Refuses a campaign whose every simulation is past the run caps (samples; the
/// traces of the worker threads held at once, as the campaign records them:
/// [`run::untraced`] keeps two rows of an inertial run).
fn check_simulation_cost(c: &Campaign, threads: Option<usize>) -> Result<(), Failure> {
    let limits = azel_sim::Limits::default();
    let workers = threads.unwrap_or_else(rayon::current_num_threads) as u64;
    for ctl in &c.controllers {
        let mut spec = ctl.resolved.spec.clone();
        run::untraced(&mut spec);
        let e = azel_sim::estimate(&spec)
            .map_err(|e| bad(format!("{} ({}): {e}", c.file.name, ctl.name)))?;
        let memory = e.trace_bytes.saturating_mul(workers);
        if e.samples > limits.max_samples || memory > limits.max_trace_bytes {
            return Err(bad(format!(
                "{}: each run simulates {} controller samples (cap {}) and {workers} worker \
                 threads hold {:.0} MB of traces at once (cap {:.0} MB); shorten the \
                 campaign's `duration_s`, lower the base scenario's \
                 `simulation.trace_rate_hz`, or use fewer --threads",
                c.file.name,
                e.samples,
                limits.max_samples,
                memory as f64 / 1e6,
                limits.max_trace_bytes as f64 / 1e6
            )));
        }
    }
    Ok(())
}

fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<Status, Failure> {
    crate::out_dir::check_out_dir(out, force, crate::out_dir::Kind::Campaign)?;
    let (c, records) = run::merge(dirs, out).map_err(bad)?;
    let s = summary::write(&c, &records, out).map_err(bad)?;
    azel_report::html::campaign::write_campaign_report(out, &c, &s)
        .map_err(|e| bad(format!("{}: cannot write the report: {e}", out.display())))?;
    crate::out!("{}", summary::report_md(&s));
    crate::outln!(
        "merged {} folders ({} runs) into {}",
        dirs.len(),
        records.len(),
        out.display()
    );
    Ok(Status::Ok)
}
