//! The `azel` command-line tool: reproduces the paper (`azel paper`), runs and
//! designs scenarios, lists the built-in ones.
//!
//! Thin by design: loading, validation and resolution are `azel_scenario`, the run is
//! `azel_sim::simulate`, figures, pages and the design text are `azel_report`;
//! this crate parses arguments, handles files and folders, prints and maps
//! outcomes to exit codes ([`exit_code`], the one place they are decided):
//!
//! | code | meaning |
//! |---|---|
//! | 0 | ran (and, for `paper` or with `--check`, every spec passed) |
//! | 1 | a spec failed (`paper`, or `run --check`) |
//! | 2 | bad usage or bad input (scenario file, output folder, a run past its resource caps) |
//! | 3 | the simulation diverged |
//! | 4 | internal error: a bug in azel (a panic, in any thread); the message says where |
//!
//! Output streams: a closed stdout or stderr (`azel scenarios | head -c1`) ends
//! the printing quietly; the exit code is the command's own (`out!`, `outln!`,
//! `errln!` replace `print!`, `println!`, `eprintln!`, which panic there).

/// `print!` to stdout that never panics: a closed pipe (the reader has what it
/// wanted) stops the output quietly.
macro_rules! out {
    ($($arg:tt)*) => { $crate::write_stream(&mut std::io::stdout().lock(), format_args!($($arg)*)) };
}
/// `println!` that never panics (see [`out!`]).
macro_rules! outln {
    ($($arg:tt)*) => { $crate::out!("{}\n", format_args!($($arg)*)) };
}
/// `eprintln!` that never panics (see [`out!`]).
macro_rules! errln {
    ($($arg:tt)*) => { $crate::write_stream(&mut std::io::stderr().lock(), format_args!("{}\n", format_args!($($arg)*))) };
}
pub(crate) use {errln, out, outln};

mod budget_cmd;
mod campaign_cmd;
mod commands;
mod design_cmd;
mod identify_cmd;
mod limits;
mod out_dir;
mod paper_cmd;
mod progress;
mod sweep_cmd;

use std::io::Write;
use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

/// Simulate and report on inertially stabilized azimuth/elevation platforms.
#[derive(Debug, Parser)]
#[command(name = "azel", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Reproduce the paper's results: run the built-in paper scenarios, write one
    /// folder per scenario (summary, trace, figures, report.html), DIR/summary.json
    /// and DIR/index.html; exit 1 if any spec fails.
    Paper {
        /// Output folder [default: results/paper]. Must be missing, empty, or an
        /// earlier `azel paper` output (see --force).
        #[arg(long, value_name = "DIR")]
        out: Option<std::path::PathBuf>,
        /// Write into an output folder that already holds other files (only azel
        /// paper's own files are written; the others are left alone).
        #[arg(long)]
        force: bool,
    },
    /// Run a scenario: write DIR/summary.json, DIR/trace.csv, the figures and
    /// DIR/report.html, print a summary.
    Run {
        /// A scenario file (TOML), or the name of a built-in scenario (`azel scenarios`).
        scenario: String,
        /// Output folder [default: results/NAME, NAME being the scenario's name].
        /// Must be missing, empty, or an earlier `azel run` output (see --force).
        #[arg(long, value_name = "DIR")]
        out: Option<std::path::PathBuf>,
        /// Write into an output folder that already holds other files (only azel
        /// run's own files are written; the others are left alone).
        #[arg(long)]
        force: bool,
        /// Exit with status 1 if any spec fails (a scenario without specs is
        /// noted on stderr and exits 0).
        #[arg(long)]
        check: bool,
        /// Refuse runs of more controller samples than N [default: 10^8].
        #[arg(long, value_name = "N")]
        max_samples: Option<u64>,
        /// Refuse runs whose trace needs more memory than N MiB [default: 1024].
        #[arg(long, value_name = "N")]
        max_trace_mb: Option<u64>,
        /// Refuse runs whose trace.csv would exceed about N MiB [default: 2048].
        #[arg(long, value_name = "N")]
        max_output_mb: Option<u64>,
        /// Seed of the run's noise, overriding the scenario's `simulation.seed`
        /// (recorded in summary.json).
        #[arg(long, value_name = "N")]
        seed: Option<u64>,
    },
    /// Design and analyse a scenario's loops: gains with their formulas, margins
    /// (continuous and sampled), poles, stability regions, predicted hunting.
    Design {
        /// A scenario file (TOML), or the name of a built-in scenario.
        scenario: String,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// List the gains of both inertial laws (cascade and friction
        /// compensation), not only the one the scenario uses.
        #[arg(long)]
        all: bool,
        /// Write Bode plots of each loop and the Fig. 6 phase-margin maps (SVG) to DIR.
        #[arg(long, value_name = "DIR")]
        plot: Option<std::path::PathBuf>,
        /// Plot file format.
        #[arg(long, value_name = "FORMAT", default_value = "svg", value_parser = ["svg", "png"])]
        plot_format: String,
        /// Fig. 6 map K_p range MIN,MAX [default: the stable range of (14)].
        #[arg(long, value_name = "MIN,MAX", value_parser = parse_range)]
        map_kp: Option<(f64, f64)>,
        /// Fig. 6 map K_i range MIN,MAX [default: up to 1.1 times the largest K_i,max].
        #[arg(long, value_name = "MIN,MAX", value_parser = parse_range)]
        map_ki: Option<(f64, f64)>,
        /// Fig. 6 map points per axis.
        #[arg(long, value_name = "N", default_value_t = 200)]
        map_points: usize,
    },
    /// The pointing-error budget: each error source alone, all together, their
    /// root-sum-square and the linear prediction of the gyro noise terms.
    Budget(budget_cmd::BudgetArgs),
    /// Run a Monte Carlo robustness campaign, or merge shard folders (`azel campaign merge`).
    Campaign(campaign_cmd::CampaignArgs),
    /// Measure a loop's frequency response in the simulation (a random-phase multisine
    /// at its reference, H1 with coherence) and hold it against the design's model.
    Sweep(sweep_cmd::SweepArgs),
    /// Write an identification experiment for the rig (CSV) and its rehearsal scenario.
    Experiment(identify_cmd::ExperimentArgs),
    /// Identify inertia and friction from logs: a `[plant]` fragment, JSON, fit quality.
    Identify(identify_cmd::IdentifyArgs),
    /// List the built-in scenarios, or print one to copy and edit.
    Scenarios {
        #[command(subcommand)]
        action: Option<ScenariosAction>,
    },
}

#[derive(Debug, Subcommand)]
enum ScenariosAction {
    /// Print a built-in scenario (or a scenario file) as TOML.
    Show {
        /// A built-in scenario's name, or a scenario file.
        name: String,
        /// Print the fully resolved scenario, every default filled in.
        #[arg(long)]
        resolved: bool,
        /// Instead of printing, write a built-in scenario and the data files it
        /// reads (a replayed log) into DIR, as `DIR/NAME.toml` beside its files;
        /// refuses to replace a file that exists.
        #[arg(long, value_name = "DIR", conflicts_with = "resolved")]
        copy: Option<std::path::PathBuf>,
    },
}

/// How a command that ran to its end finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Status {
    /// Everything asked for was done (and checked specs passed).
    Ok,
    /// A spec failed (`azel paper`, or `azel run --check`).
    SpecFailed,
}

/// Why a command stopped; the message is printed after `error: `.
#[derive(Debug)]
pub(crate) enum Failure {
    /// Bad input: a scenario that does not load, an unknown name, an output folder
    /// that cannot be written, a scenario the simulator refuses.
    BadInput(String),
    /// The simulation diverged (the message has the time and the state).
    Diverged(String),
    /// A bug in azel: a panic (caught at the top, or in a worker thread).
    Internal(String),
}

impl Failure {
    /// The failure of a thread (`what`) that panicked with `payload`.
    pub(crate) fn internal(what: &str, payload: &(dyn std::any::Any + Send)) -> Failure {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".into());
        Failure::Internal(format!(
            "internal error: {what} panicked: {msg}; this is a bug in azel {}, please report \
             it with the command that triggered it",
            env!("CARGO_PKG_VERSION")
        ))
    }
}

/// Writes to an output stream, ignoring a closed pipe (and any other error: there
/// is nowhere left to report it); the one place `out!`/`errln!` write.
pub(crate) fn write_stream(w: &mut dyn Write, args: std::fmt::Arguments) {
    let _ = w.write_fmt(args).and_then(|()| w.flush());
}

/// Runs a command, turning a panic anywhere in it (including a rayon worker's,
/// which rayon re-raises here) into [`Failure::Internal`].
fn guarded(f: impl FnOnce() -> Result<Status, Failure>) -> Result<Status, Failure> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
        .unwrap_or_else(|p| Err(Failure::internal("azel", p.as_ref())))
}

/// The one place outcomes become exit codes (DESIGN.md: 0 ok, 1 a spec failed,
/// 2 bad usage or input, 3 diverged; and 4, an internal error).
fn exit_code(outcome: &Result<Status, Failure>) -> u8 {
    match outcome {
        Ok(Status::Ok) => 0,
        Ok(Status::SpecFailed) => 1,
        Err(Failure::BadInput(_)) => 2,
        Err(Failure::Diverged(_)) => 3,
        Err(Failure::Internal(_)) => 4,
    }
}

/// `MIN,MAX` as two finite numbers (their order is checked by the map, with a
/// message naming the range).
fn parse_range(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("`{s}`: expected MIN,MAX"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{t}` is not a finite number"))
    };
    Ok((num(a)?, num(b)?))
}

/// Exit code for clap's own exits: 0 for `--help` and `--version`, 2 for usage errors.
fn usage_exit_code(e: &clap::Error) -> u8 {
    if e.use_stderr() { 2 } else { 0 }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Printing can only fail on a closed stream; the exit code still tells.
            let _ = e.print();
            return ExitCode::from(usage_exit_code(&e));
        }
    };
    let outcome = guarded(|| dispatch(cli));
    if let Err(Failure::BadInput(msg) | Failure::Diverged(msg) | Failure::Internal(msg)) = &outcome
    {
        errln!("error: {msg}");
    }
    ExitCode::from(exit_code(&outcome))
}

/// Runs the command the arguments name.
fn dispatch(cli: Cli) -> Result<Status, Failure> {
    match cli.command {
        None => {
            // No subcommand: help on stdout, success (nothing was asked for).
            let _ = Cli::command().print_help();
            Ok(Status::Ok)
        }
        Some(Command::Paper { out, force }) => paper_cmd::paper(out.as_deref(), force),
        Some(Command::Run {
            scenario,
            out,
            force,
            check,
            max_samples,
            max_trace_mb,
            max_output_mb,
            seed,
        }) => {
            let d = azel_sim::Limits::default();
            let limits = azel_sim::Limits {
                max_samples: max_samples.unwrap_or(d.max_samples),
                max_trace_bytes: max_trace_mb
                    .map_or(d.max_trace_bytes, |m| m.saturating_mul(1 << 20)),
                max_csv_bytes: max_output_mb.map_or(d.max_csv_bytes, |m| m.saturating_mul(1 << 20)),
            };
            commands::run(
                &scenario,
                &commands::RunArgs {
                    out,
                    force,
                    check,
                    limits,
                    seed,
                },
            )
        }
        Some(Command::Design {
            scenario,
            json,
            all,
            plot,
            plot_format,
            map_kp,
            map_ki,
            map_points,
        }) => design_cmd::design(
            &scenario,
            &design_cmd::DesignOptions {
                json,
                all,
                plot,
                plot_format,
                map_kp,
                map_ki,
                map_points,
            },
        ),
        Some(Command::Campaign(args)) => campaign_cmd::campaign(args),
        Some(Command::Sweep(args)) => sweep_cmd::sweep(&args),
        Some(Command::Budget(args)) => budget_cmd::budget(&args),
        Some(Command::Experiment(args)) => identify_cmd::experiment(args),
        Some(Command::Identify(args)) => identify_cmd::identify(args),
        Some(Command::Scenarios { action: None }) => commands::list(),
        Some(Command::Scenarios {
            action:
                Some(ScenariosAction::Show {
                    name,
                    resolved,
                    copy,
                }),
        }) => match copy {
            Some(dir) => commands::copy_builtin(&name, &dir),
            None => commands::show(&name, resolved),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_follow_design_md() {
        assert_eq!(exit_code(&Ok(Status::Ok)), 0);
        assert_eq!(exit_code(&Ok(Status::SpecFailed)), 1);
        assert_eq!(exit_code(&Err(Failure::BadInput(String::new()))), 2);
        assert_eq!(exit_code(&Err(Failure::Diverged(String::new()))), 3);
        assert_eq!(exit_code(&Err(Failure::Internal(String::new()))), 4);
    }

    #[test]
    fn a_panic_in_a_worker_thread_is_an_internal_error() {
        use rayon::prelude::*;
        // As a campaign's workers run: rayon re-raises a worker's panic in the caller.
        let outcome = guarded(|| {
            (0..64u32).into_par_iter().for_each(|i| {
                assert!(i != 37, "worker {i} failed");
            });
            Ok(Status::Ok)
        });
        let Err(Failure::Internal(msg)) = &outcome else {
            panic!("not an internal error: {outcome:?}");
        };
        assert!(
            msg.contains("worker 37 failed") && msg.contains("bug"),
            "{msg}"
        );
        assert_eq!(exit_code(&outcome), 4);
        // A scoped thread's panic, as `azel paper` joins its scenario threads.
        let joined = std::thread::scope(|s| s.spawn(|| panic!("scenario x")).join());
        let f = joined.map_or_else(
            |p| Failure::internal("a scenario thread", p.as_ref()),
            |()| unreachable!(),
        );
        assert!(
            matches!(&f, Failure::Internal(m) if m.contains("scenario x")),
            "{f:?}"
        );
    }

    #[test]
    fn cli_is_well_formed() {
        Cli::command().debug_assert();
    }
}
