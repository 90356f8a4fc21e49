//! What a run will cost, known before it starts: controller samples, integration
//! steps, trace rows, the trace's memory and the size of `trace.csv`.
//!
//! The counts follow the sample loop exactly ([`crate::run`]): `N = round(D f_c)`
//! samples for a duration `D` at the control rate `f_c`, `N s` integration steps
//! for `s` steps per sample, and `floor(N / m) + 2` trace rows for one row every
//! `m = f_c / f_trace` samples (plus the final state). The trace holds
//! `rows × 22` `f64` values (one per [`TRACE_COLUMNS`] entry, 8 bytes each), preallocated before the loop; the CSV
//! is estimated at [`CSV_BYTES_PER_VALUE`] bytes per value.
//!
//! [`Limits`] are the defaults past which the CLI refuses a run (exit 2) unless a
//! flag raises them: a run that would take hours, exhaust memory or fill a disk
//! is stopped before it starts, with the estimate in the message.

use crate::metrics::PointingSeries;
use crate::run::TRACE_COLUMNS;
use crate::setup::ControlMode;
use crate::{RunSpec, SimError};

/// Bytes per value of `trace.csv`, for the estimate (an upper figure): a
/// shortest round-trip decimal has up to 17 significant digits plus sign, point
/// and separator. Measured (file size / values): 17.2 on `fig10-inertial-lugre`,
/// 14.7 on `open-loop-lugre`, 11.7 on `fig8-position-steps`, 10.5 on
/// `coasting-frictionless` (zeros in the friction columns).
pub const CSV_BYTES_PER_VALUE: u64 = 20;

/// Bytes of one trace row in memory (one `f64` per trace column).
pub const TRACE_ROW_BYTES: u64 = (TRACE_COLUMNS.len() * std::mem::size_of::<f64>()) as u64;

/// The cost of one run, before it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Estimate {
    /// Controller samples, `round(duration_s * control_rate_hz)`.
    pub samples: u64,
    /// Integration steps (samples times steps per sample).
    pub integration_steps: u64,
    /// Rows of the trace (one per `control_rate_hz / trace_rate_hz` samples, plus
    /// the final state).
    pub trace_rows: u64,
    /// Memory of the preallocated trace and pointing-error series, bytes.
    pub trace_bytes: u64,
    /// Samples per axis of the full-rate pointing-error series recorded for the
    /// jitter metric (`specs.jitter_cutoff_hz` on an inertial run; else 0):
    /// `2 x 8` bytes each, counted in `trace_bytes`.
    pub jitter_samples: u64,
    /// Estimated size of `trace.csv`, bytes.
    pub csv_bytes: u64,
}

/// Caps on a run's cost (the CLI's defaults; `azel run --max-samples`,
/// `--max-trace-mb`, `--max-output-mb` raise them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Controller samples; default 10^8 (10^5 s at 1 kHz, one to two minutes of
    /// wall time at the measured 10^6 samples per second).
    pub max_samples: u64,
    /// Trace memory, bytes; default 1 GiB (about 6,400 s traced at 1 kHz).
    pub max_trace_bytes: u64,
    /// Estimated `trace.csv` size, bytes; default 2 GiB.
    pub max_csv_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_samples: 100_000_000,
            max_trace_bytes: 1 << 30,
            max_csv_bytes: 2 << 30,
        }
    }
}

/// Which cap an estimate exceeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exceeded {
    /// [`Limits::max_samples`].
    Samples {
        /// The estimate.
        estimate: u64,
        /// The cap.
        limit: u64,
    },
    /// [`Limits::max_trace_bytes`].
    TraceMemory {
        /// The estimate, bytes.
        estimate: u64,
        /// The cap, bytes.
        limit: u64,
    },
    /// [`Limits::max_csv_bytes`].
    Output {
        /// The estimate, bytes.
        estimate: u64,
        /// The cap, bytes.
        limit: u64,
    },
}

impl Estimate {
    /// The first cap this estimate exceeds, if any (samples, then memory, then output).
    pub fn exceeded(&self, limits: &Limits) -> Option<Exceeded> {
        if self.samples > limits.max_samples {
            Some(Exceeded::Samples {
                estimate: self.samples,
                limit: limits.max_samples,
            })
        } else if self.trace_bytes > limits.max_trace_bytes {
            Some(Exceeded::TraceMemory {
                estimate: self.trace_bytes,
                limit: limits.max_trace_bytes,
            })
        } else if self.csv_bytes > limits.max_csv_bytes {
            Some(Exceeded::Output {
                estimate: self.csv_bytes,
                limit: limits.max_csv_bytes,
            })
        } else {
            None
        }
    }
}

/// `x` rounded to an integer and saturated to `u64` (durations of 1e308 s give
/// `u64::MAX`, not a wrap).
fn saturating(x: f64) -> u64 {
    if x.is_nan() { 0 } else { x as u64 }
}

/// The cost of `spec`; refuses a duration shorter than one controller sample
/// (it would record only `t = 0`).
pub fn estimate(spec: &RunSpec) -> Result<Estimate, SimError> {
    let sim = &spec.simulation;
    let period = sim.sample_period_s();
    let samples = saturating((spec.duration_s / period).round());
    if samples == 0 {
        return Err(SimError::Invalid {
            field: "duration_s".into(),
            value: spec.duration_s.to_string(),
            allowed: format!(
                "at least one controller sample, 1 / control_rate_hz = {period} s \
                 (the run would record only t = 0)"
            ),
        });
    }
    let per_row = u64::from(sim.samples_per_trace_row().max(1));
    let trace_rows = (samples / per_row).saturating_add(2);
    let values = trace_rows.saturating_mul(TRACE_COLUMNS.len() as u64);
    let jitter_samples = match spec.closed_loop() {
        Some(c) if c.mode == ControlMode::Inertial && c.specs.jitter_cutoff_hz.is_some() => {
            PointingSeries::capacity_for(samples, sim.control_rate_hz, c.specs.settling_s)
        }
        _ => 0,
    };
    Ok(Estimate {
        samples,
        integration_steps: samples.saturating_mul(u64::from(sim.steps_per_sample())),
        trace_rows,
        trace_bytes: trace_rows
            .saturating_mul(TRACE_ROW_BYTES)
            .saturating_add(jitter_samples.saturating_mul(16)),
        jitter_samples,
        csv_bytes: values.saturating_mul(CSV_BYTES_PER_VALUE),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::{Commands, OpenLoop, Profile};

    fn spec(duration_s: f64) -> RunSpec {
        RunSpec {
            name: "t".into(),
            duration_s,
            plant: azel_plant::PlatformParams::paper(azel_plant::FrictionModel::Static),
            sensors: Default::default(),
            base_motion: Default::default(),
            initial: Default::default(),
            simulation: Default::default(),
            commands: Commands::OpenLoop(OpenLoop {
                azimuth: Profile::default(),
                elevation: Profile::default(),
            }),
        }
    }

    #[test]
    fn counts_follow_the_sample_loop() {
        // 10,000 s at 1 kHz, a row per sample: 10^7 samples, 10^7 + 2 rows of 22 f64
        // (time, 20 signals and the mission segment).
        let e = estimate(&spec(10_000.0)).expect("estimate");
        assert_eq!(e.samples, 10_000_000);
        assert_eq!(e.trace_rows, 10_000_002);
        assert_eq!(e.trace_bytes, 10_000_002 * 22 * 8);
        assert_eq!(
            e.integration_steps,
            10_000_000 * u64::from(spec(1.0).simulation.steps_per_sample())
        );
        // That trace (1.76 GB) is past the default 1 GiB cap.
        assert!(matches!(
            e.exceeded(&Limits::default()),
            Some(Exceeded::TraceMemory { .. })
        ));
        assert_eq!(
            estimate(&spec(160.0))
                .expect("160 s")
                .exceeded(&Limits::default()),
            None
        );
    }

    #[test]
    fn a_run_matches_its_estimate() {
        let s = spec(0.25);
        let e = estimate(&s).expect("estimate");
        let out = crate::simulate(&s).expect("runs");
        assert_eq!(
            out.trace.len() as u64,
            e.trace_rows - 1,
            "final row included"
        );
    }

    #[test]
    fn huge_durations_saturate_and_short_ones_are_refused() {
        let e = estimate(&spec(1e308)).expect("estimate");
        assert_eq!(e.samples, u64::MAX);
        assert!(matches!(
            e.exceeded(&Limits::default()),
            Some(Exceeded::Samples { .. })
        ));
        let err = estimate(&spec(4e-4)).expect_err("shorter than one 1 ms sample");
        assert!(err.to_string().contains("duration_s"), "{err}");
    }
}
