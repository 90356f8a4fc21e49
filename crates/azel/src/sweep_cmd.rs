//! `azel sweep SCENARIO --loop rate|stabilization|position --axis azimuth|elevation
//! [--json] [--out DIR]`: a loop's frequency response measured in the simulation
//! (`azel_sim::sweep`) and held against the design's model
//! (`azel_scenario::sweep`); the figure and page from `azel_report::sweep`.
//!
//! Prints the points (or, with `--json`, the whole report) and the notes; writes
//! files only with `--out` (`sweep.json`, `sweep-LOOP-AXIS.svg/.png`,
//! `report.html`, marker `.azel-sweep`). Exit 0 when it ran, 2 for bad input, 3
//! when the loop diverged.

use std::path::PathBuf;

use azel_scenario::sweep::{SweepReport, TRUSTED_COHERENCE};
use azel_sim::sweep::{SweepLoop, SweepSettings};

use crate::commands::{load, source};
use crate::{Failure, Status};

/// The flags of `azel sweep`.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct SweepArgs {
    /// A scenario file or a built-in scenario's name (closed loop).
    pub scenario: String,
    /// The loop to measure: rate (the tachometer loop), stabilization (the gyro loop
    /// around it), position (the encoder loop).
    #[arg(long = "loop", value_name = "LOOP", value_parser = ["rate", "stabilization", "position"])]
    pub loop_name: String,
    /// The axis.
    #[arg(long, value_name = "AXIS", value_parser = ["azimuth", "elevation"])]
    pub axis: String,
    /// Print the report as JSON (`points: [{frequency_hz, gain_db, phase_deg,
    /// coherence, model_gain_db, model_phase_deg}]`).
    #[arg(long)]
    pub json: bool,
    /// Write sweep.json, the figure (SVG and PNG) and report.html here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into a folder holding other files.
    #[arg(long)]
    pub force: bool,
    /// RMS of the injected multisine, in the loop's unit (rad/s; rad for position).
    /// Default 0.02 rad/s, 1e-3 rad.
    #[arg(long, value_name = "X")]
    pub amplitude: Option<f64>,
    /// Lowest frequency (Hz): the multisine's period is 1/min. Default 0.5.
    #[arg(long, value_name = "HZ")]
    pub min_hz: Option<f64>,
    /// Highest frequency (Hz), below Nyquist. Default 150 (or 0.4 of the control rate).
    #[arg(long, value_name = "HZ")]
    pub max_hz: Option<f64>,
    /// Log-spaced frequencies asked for. Default 30.
    #[arg(long, value_name = "N")]
    pub lines: Option<usize>,
    /// Measured periods per realization. Default 2.
    #[arg(long, value_name = "N")]
    pub periods: Option<u32>,
    /// Random-phase realizations (the coherence needs at least 2). Default 4.
    #[arg(long, value_name = "N")]
    pub realizations: Option<u32>,
    /// Seed of the random phases. Default 2026.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

/// `azel sweep`.
pub(crate) fn sweep(args: &SweepArgs) -> Result<Status, Failure> {
    let s = load(&source(&args.scenario)?)?;
    let Some(kind) = SweepLoop::from_name(&args.loop_name) else {
        return Err(Failure::BadInput(format!(
            "--loop {}: expected rate, stabilization or position",
            args.loop_name
        )));
    };
    let axis = match args.axis.as_str() {
        "azimuth" => 0,
        "elevation" => 1,
        other => {
            return Err(Failure::BadInput(format!(
                "--axis {other}: expected azimuth or elevation"
            )));
        }
    };
    if s.control.is_none() {
        return Err(Failure::BadInput(format!(
            "{}: an open-loop scenario (no [control] table): a sweep measures a loop of the \
             controller; add a [control] table",
            s.name
        )));
    }
    let rate = s.simulation.control_rate_hz;
    let d = SweepSettings::new(kind, axis, rate);
    let settings = SweepSettings {
        amplitude: args.amplitude.unwrap_or(d.amplitude),
        min_hz: args.min_hz.unwrap_or(d.min_hz),
        max_hz: args.max_hz.unwrap_or(d.max_hz),
        lines: args.lines.unwrap_or(d.lines),
        periods: args.periods.unwrap_or(d.periods),
        realizations: args.realizations.unwrap_or(d.realizations),
        seed: args.seed.unwrap_or(d.seed),
        ..d
    };
    settings
        .validate(rate)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", s.name)))?;
    let resolved = crate::paper_cmd::resolve(&s, None)?;
    if let Some(dir) = &args.out {
        crate::out_dir::check_out_dir(dir, args.force, crate::out_dir::Kind::Sweep)?;
    }
    let (report, _) = azel_scenario::sweep::run(&resolved, &settings)
        .map_err(|e| crate::paper_cmd::sim_failure(&s, e))?;
    let json = serde_json::to_string_pretty(&report)
        .map_err(|e| Failure::Internal(format!("cannot write the sweep as JSON: {e}")))?;
    let mut written = Vec::new();
    if let Some(dir) = &args.out {
        let path = dir.join("sweep.json");
        azel_sim::output::write_atomic(&path, format!("{json}\n").as_bytes())
            .map_err(|e| Failure::BadInput(format!("{}: cannot write: {e}", path.display())))?;
        let fail = |e: azel_report::ReportError| Failure::BadInput(format!("{}: {e}", s.name));
        let fig = azel_report::sweep::sweep_figure(&report, dir).map_err(fail)?;
        azel_report::sweep::write_sweep_page(dir, &report, &fig).map_err(fail)?;
        written.push(path.display().to_string());
        written.push(dir.join(&fig.svg).display().to_string());
        if let Some(png) = &fig.png {
            written.push(dir.join(png).display().to_string());
        }
        written.push(dir.join("report.html").display().to_string());
    }
    if args.json {
        crate::outln!("{json}");
        for n in &report.notes {
            crate::errln!("note: {n}");
        }
    } else {
        crate::out!("{}", render_text(&report));
    }
    if !written.is_empty() {
        let line = format!("wrote {}", written.join(", "));
        if args.json {
            crate::errln!("{line}");
        } else {
            crate::outln!("{line}");
        }
    }
    Ok(Status::Ok)
}

/// The text `azel sweep` prints.
fn render_text(r: &SweepReport) -> String {
    use std::fmt::Write;
    let s = &r.settings;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}: {} loop, {}: multisine of RMS {} {}, {} lines, {} realizations x {} periods ({} s simulated)",
        r.scenario,
        s.loop_kind.name(),
        r.axis,
        s.amplitude,
        r.unit,
        r.points.len(),
        s.realizations,
        s.periods,
        r.simulated_s
    );
    let _ = writeln!(t, "model: {}\n", r.model);
    let _ = writeln!(
        t,
        "{:>12}  {:>10}  {:>10}  {:>10}  {:>10}  {:>9}",
        "frequency_hz", "gain_db", "model_db", "phase_deg", "model_deg", "coherence"
    );
    for p in &r.points {
        let _ = writeln!(
            t,
            "{:>12.4}  {:>10.4}  {:>10.4}  {:>10.3}  {:>10.3}  {:>9.4}{}",
            p.frequency_hz,
            p.gain_db,
            p.model_gain_db,
            p.phase_deg,
            p.model_phase_deg,
            p.coherence,
            if p.coherence < TRUSTED_COHERENCE {
                "  low"
            } else {
                ""
            }
        );
    }
    let trusted = r.points.len() - r.low_coherence_points;
    let _ = writeln!(
        t,
        "\n{trusted} of {} points with coherence >= {TRUSTED_COHERENCE}: measured against model \
         within {:.3e} dB and {:.3e} deg there",
        r.points.len(),
        r.max_gain_error_db,
        r.max_phase_error_deg
    );
    for n in &r.notes {
        let _ = writeln!(t, "note: {n}");
    }
    t
}
