//! Resource caps of the CLI, checked before any work starts, each refused with
//! exit 2 and a message that gives the estimate and the flag or field that
//! raises it (or says why there is none):
//!
//! | what | cap | raised by |
//! |---|---|---|
//! | controller samples of a run | 10^8 | `azel run --max-samples N`, or a shorter `duration_s` |
//! | trace memory of a run | 1 GiB | `--max-trace-mb N`, or a lower `simulation.trace_rate_hz` |
//! | `trace.csv` size estimate | 2 GiB | `--max-output-mb N`, or a lower `simulation.trace_rate_hz` |
//! | `--threads` | the available parallelism | `--force` (then at most [`MAX_FORCED_THREADS`]) |
//! | `--map-points` | [`MAX_MAP_POINTS`] per axis | none: 10^6 points per map is finer than any plot |
//! | campaign runs | `azel_campaign::run::MAX_RUNS` | none: split the study into campaigns |
//! | an input file (scenario, campaign) | [`MAX_INPUT_BYTES`] | none: no real file is that large |
//!
//! The estimates are arithmetic on the scenario (`azel_sim::estimate`): they
//! cost nothing next to the run.

use std::path::Path;

use azel_sim::estimate::{Estimate, Exceeded, Limits};

use crate::Failure;

/// The largest scenario or campaign file read, bytes (16 MiB; the built-ins are
/// a few KB, a 10^5-point position table about 3 MB).
pub(crate) const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The most Fig. 6 map points per axis (`azel design --map-points`): 10^6 gain
/// pairs per map, 8 MB per grid.
pub(crate) const MAX_MAP_POINTS: usize = 1000;

/// The most worker threads even with `--force`.
pub(crate) const MAX_FORCED_THREADS: usize = 1024;

/// Refuses an input file larger than [`MAX_INPUT_BYTES`] before reading it.
pub(crate) fn check_input_file(path: &Path, what: &str) -> Result<(), Failure> {
    match std::fs::metadata(path) {
        Ok(m) if m.len() > MAX_INPUT_BYTES => Err(Failure::BadInput(format!(
            "{}: {} bytes: a {what} file may hold at most {} MiB; is this the right file?",
            path.display(),
            m.len(),
            MAX_INPUT_BYTES >> 20
        ))),
        // A missing or unreadable file is the loader's to report (with its reason).
        _ => Ok(()),
    }
}

/// Refuses `--map-points` past [`MAX_MAP_POINTS`].
pub(crate) fn check_map_points(n: usize) -> Result<(), Failure> {
    if n > MAX_MAP_POINTS {
        return Err(Failure::BadInput(format!(
            "--map-points {n}: at most {MAX_MAP_POINTS} points per axis ({n} x {n} gain pairs \
             would need {:.1} GB per map and hours of loop analysis; {MAX_MAP_POINTS} gives \
             10^6 pairs, finer than any plot shows)",
            (n as f64).powi(2) * 8.0 / 1e9
        )));
    }
    Ok(())
}

/// Checks `--threads N`: at least 1, at most the available parallelism unless
/// `force`, and never more than [`MAX_FORCED_THREADS`].
pub(crate) fn check_threads(n: usize, force: bool) -> Result<(), Failure> {
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    if n == 0 {
        return Err(Failure::BadInput(
            "--threads 0: expected at least 1 thread".into(),
        ));
    }
    if n > MAX_FORCED_THREADS {
        return Err(Failure::BadInput(format!(
            "--threads {n}: at most {MAX_FORCED_THREADS} threads (this machine runs {cores} at once)"
        )));
    }
    if n > cores && !force {
        return Err(Failure::BadInput(format!(
            "--threads {n}: this machine runs {cores} threads at once, more only share the \
             cores; pass --force to start {n} anyway"
        )));
    }
    Ok(())
}

fn mb(bytes: u64) -> String {
    format!("{:.0} MB", bytes as f64 / 1e6)
}

/// Refuses a run whose estimate exceeds `limits`, naming the flag and the field.
pub(crate) fn check_run(name: &str, e: &Estimate, limits: &Limits) -> Result<(), Failure> {
    let Some(over) = e.exceeded(limits) else {
        return Ok(());
    };
    let why = match over {
        Exceeded::Samples { estimate, limit } => format!(
            "{estimate} controller samples ({} integration steps), past the cap of {limit} \
             (about {:.0} s of wall time at 10^6 samples/s); shorten `duration_s`, or pass \
             --max-samples {estimate} to run it",
            e.integration_steps,
            estimate as f64 / 1e6
        ),
        Exceeded::TraceMemory { estimate, limit } => format!(
            "the trace ({} rows of {} values) needs {} of memory, past the cap of {}; lower \
             `simulation.trace_rate_hz` (the trace keeps one row per control_rate_hz / \
             trace_rate_hz samples) or `duration_s`, or pass --max-trace-mb {} to run it",
            e.trace_rows,
            azel_sim::run::TRACE_COLUMNS.len(),
            mb(estimate),
            mb(limit),
            estimate.div_ceil(1 << 20)
        ),
        Exceeded::Output { estimate, limit } => format!(
            "trace.csv would take about {} on disk, past the cap of {}; lower \
             `simulation.trace_rate_hz` or `duration_s`, or pass --max-output-mb {} to write it",
            mb(estimate),
            mb(limit),
            estimate.div_ceil(1 << 20)
        ),
    };
    Err(Failure::BadInput(format!("{name}: {why}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_caps() {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        assert!(check_threads(cores, false).is_ok());
        let Err(Failure::BadInput(m)) = check_threads(cores + 1, false) else {
            panic!("more threads than cores accepted");
        };
        assert!(m.contains("--force"), "{m}");
        assert!(check_threads(cores + 1, true).is_ok());
        assert!(check_threads(100_000, true).is_err());
        assert!(check_threads(0, true).is_err());
    }

    #[test]
    fn map_points_cap() {
        assert!(check_map_points(MAX_MAP_POINTS).is_ok());
        let Err(Failure::BadInput(m)) = check_map_points(100_000) else {
            panic!("100000 map points accepted");
        };
        assert!(m.contains("80.0 GB"), "{m}");
    }
}
