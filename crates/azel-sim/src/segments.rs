//! Metrics and spec verdicts per segment of a mission profile
//! (`ClosedLoopSpec::segments`), computed from the recorded trace.
//!
//! Segment `i` covers `[s_i, s_{i+1})` (the last one up to `duration_s`, its final
//! row included); its metrics count from `s_i + settling_s`
//! (`SegmentSpecs::settling_s`), the instant `t_0` below. Per axis:
//!
//! - **position segment**: the error `e = r - q` (setpoint minus axis angle);
//!   `peak_error_mrad = max |e|`, `rms_error_mrad = sqrt(mean e^2)` after settling;
//!   the `position_precision` spec on the peak.
//! - **inertial segment**: the pointing error is the line of sight's inertial
//!   angle against where the setpoint says it should be since settling,
//!   `e(t) = phi(t) - phi(t_0) - sum_{t_0 <= t_k < t} w_ref(t_k) T_row` (the rate
//!   setpoint held over each recorded row; zero for stabilization, where `e` is the
//!   drift of the line of sight from where the loop caught it); peak and RMS as
//!   above, the `inertial_pointing` spec on the peak, `inertial_pointing_rms` on the
//!   RMS when a limit is set.
//! - **command jump** at the segment's start: `|u(s_i) - u(s_i - T)|`, V, the
//!   bumplessness of the switch; measured when the trace holds every sample
//!   (`trace_rate_hz = control_rate_hz`, the default), NaN otherwise and for the
//!   first segment.
//!
//! Every statistic is over the trace rows, so with a decimated trace the peaks are
//! those of the recorded rows. Angles are reported in mrad at this edge.

use azel_plant::AXIS_NAMES;
use serde::{Deserialize, Serialize};

use crate::setup::{ClosedLoopSpec, ControlMode};
use crate::{SpecVerdict, Trace};

/// One segment of a run, measured (`summary.json` `segments: [...]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentSummary {
    /// The segment's name.
    pub name: String,
    /// `position` or `inertial`.
    pub mode: ControlMode,
    /// Start, s.
    pub start_s: f64,
    /// End (the next segment's start or the run's end), s.
    pub end_s: f64,
    /// Time after the start before the metrics count, s.
    pub settling_s: f64,
    /// Per axis (`azimuth`, `elevation`).
    pub axes: Vec<SegmentAxis>,
    /// The segment's spec verdicts.
    pub specs: Vec<SpecVerdict>,
    /// Whether every spec of the segment passed (true when it has none).
    pub pass: bool,
}

/// One axis over one segment (see the module doc for the definitions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentAxis {
    /// `azimuth` or `elevation`.
    pub axis: String,
    /// Largest |error| after settling, mrad (position error or pointing error by
    /// the segment's mode); NaN without a row after settling.
    pub peak_error_mrad: f64,
    /// RMS error after settling, mrad; NaN without a row after settling.
    pub rms_error_mrad: f64,
    /// `|u(start) - u(start - T)|`, V (NaN for the first segment or a decimated trace).
    pub command_jump_v: f64,
}

/// The segments' summaries and their verdicts (also returned flattened, each
/// named `SEGMENT/SPEC`, for the run's spec table).
pub fn evaluate(
    trace: &Trace,
    control: &ClosedLoopSpec,
    duration_s: f64,
    sample_period_s: f64,
) -> (Vec<SegmentSummary>, Vec<SpecVerdict>) {
    let col = |name: &str| trace.column(name).unwrap_or_default();
    let t = col("t_s");
    let mut out = Vec::with_capacity(control.segments.len());
    let mut all = Vec::new();
    for (i, seg) in control.segments.iter().enumerate() {
        let start = seg.start_s;
        let end = control.segment_end_s(i, duration_s);
        let last = i + 1 == control.segments.len();
        let t0 = start + seg.specs.settling_s;
        // Rows of the segment, and of its settled part.
        let rows: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= start && (t[k] < end || (last && t[k] <= end)))
            .collect();
        let settled: Vec<usize> = rows.iter().copied().filter(|&k| t[k] >= t0).collect();
        let mut axes = Vec::with_capacity(2);
        let mut specs = Vec::new();
        for (a, axis) in AXIS_NAMES.iter().enumerate() {
            let p = ["az", "el"][a];
            let r = col(&format!("{p}_ref"));
            let errors: Vec<f64> = match seg.mode {
                ControlMode::Position => {
                    let q = col(&format!("{p}_rad"));
                    settled.iter().map(|&k| r[k] - q[k]).collect()
                }
                ControlMode::Inertial => {
                    let phi = col(&format!("{p}_inertial_angle_rad"));
                    let mut integral = 0.0;
                    let mut prev: Option<usize> = None;
                    settled
                        .iter()
                        .map(|&k| {
                            if let Some(j) = prev {
                                integral += r[j] * (t[k] - t[j]);
                            }
                            prev = Some(k);
                            phi[k] - phi[settled[0]] - integral
                        })
                        .collect()
                }
            };
            let (peak, rms) = if errors.is_empty() {
                (f64::NAN, f64::NAN)
            } else {
                let n = errors.len() as f64;
                (
                    1e3 * errors.iter().fold(0.0f64, |m, e| m.max(e.abs())),
                    1e3 * (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
                )
            };
            let u = col(&format!("{p}_cmd_v"));
            let jump = match rows.first() {
                Some(&k) if k > 0 && i > 0 => {
                    let gap = t[k] - t[k - 1];
                    if (gap - sample_period_s).abs() <= 1e-9 * sample_period_s {
                        (u[k] - u[k - 1]).abs()
                    } else {
                        f64::NAN
                    }
                }
                _ => f64::NAN,
            };
            match seg.mode {
                ControlMode::Position => {
                    let limit = seg
                        .specs
                        .position_precision_mrad
                        .unwrap_or(control.specs.position_precision_mrad);
                    specs.push(verdict("position_precision", axis, peak, limit));
                }
                ControlMode::Inertial => {
                    let limit = seg
                        .specs
                        .inertial_pointing_mrad
                        .unwrap_or(control.specs.inertial_pointing_mrad);
                    specs.push(verdict("inertial_pointing", axis, peak, limit));
                    if let Some(limit) = seg
                        .specs
                        .inertial_pointing_rms_mrad
                        .or(control.specs.inertial_pointing_rms_mrad)
                    {
                        specs.push(verdict("inertial_pointing_rms", axis, rms, limit));
                    }
                }
            }
            axes.push(SegmentAxis {
                axis: axis.to_string(),
                peak_error_mrad: peak,
                rms_error_mrad: rms,
                command_jump_v: jump,
            });
        }
        all.extend(specs.iter().cloned().map(|mut v| {
            v.name = format!("{}/{}", seg.name, v.name);
            v
        }));
        out.push(SegmentSummary {
            name: seg.name.clone(),
            mode: seg.mode,
            start_s: start,
            end_s: end,
            settling_s: seg.specs.settling_s,
            pass: specs.iter().all(|s| s.pass),
            axes,
            specs,
        });
    }
    (out, all)
}

use crate::metrics::verdict;
