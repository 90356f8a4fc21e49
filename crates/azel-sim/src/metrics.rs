//! Metrics computed from a recorded trace. Names carry their units; angles and
//! pointing errors are reported in mrad at this edge, everything else SI.
//!
//! The pointing jitter (`jitter_mrad`, when `specs.jitter_cutoff_hz` sets `f_c`)
//! is the RMS of the inertial pointing error's content above `f_c`,
//! `sqrt(integral_{f_c}^{f_s/2} P(f) df)` with `P` the Welch PSD
//! ([`crate::psd`]) of the full-rate error after `specs.settling_s`: the part of
//! the error that smears an exposure of `1/f_c`, the slower part being a pointing
//! offset. The full-rate series is recorded into a [`PointingSeries`] allocated
//! before the loop (its memory counts in the run's estimate, [`crate::estimate()`]).

use std::collections::BTreeMap;

use azel_plant::{AXIS_NAMES, FrictionModel};

use crate::integrator::Integrator;
use crate::plant_model::{AxisMode, PHI, Q, V};
use crate::psd::{self, Psd};
use crate::setup::{ClosedLoopSpec, ControlMode};
use crate::{RunSpec, SpecVerdict, Trace};

/// Whether the metrics and verdicts of `spec` read trace rows other than the
/// last one: a position-mode run (settling time, overshoot and the limit cycle's
/// period come from the recorded rows) or a mission profile (every segment's
/// statistics, [`crate::segments`]). Every other run (open loop; inertial mode
/// without segments) takes its metrics from the per-sample [`SampleStats`], the
/// [`PointingSeries`] and the final state alone, so its summary does not depend
/// on `simulation.trace_rate_hz`: a caller that never writes the trace (a
/// campaign) may record only the first and last rows.
pub fn reads_trace_rows(spec: &RunSpec) -> bool {
    spec.closed_loop()
        .is_some_and(|c| c.mode == ControlMode::Position || !c.segments.is_empty())
}

/// LuGre has no stuck state (the bristles always let the axis creep): an axis
/// counts as stuck below 1 % of the default Stribeck speed, rad/s.
pub const LUGRE_STUCK_SPEED_RAD_S: f64 = 1e-5;

/// Statistics accumulated at every controller sample inside the loop (not from
/// the decimated trace, so no peak falls between recorded rows). Allocation-free.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SampleStats {
    samples: u64,
    max_abs_rate: [f64; 2],
    max_abs_inertial_rate: [f64; 2],
    sum_sq_inertial_rate: [f64; 2],
    max_abs_inertial_angle: [f64; 2],
    stuck_samples: [u64; 2],
    window_start_s: f64,
    window_samples: u64,
    window_min_error: [f64; 2],
    window_max_error: [f64; 2],
    settling_s: f64,
    settled_samples: u64,
    sum_sq_inertial_angle: [f64; 2],
}

impl SampleStats {
    /// Statistics whose precision window starts at `window_start_s`.
    pub fn new(window_start_s: f64) -> Self {
        SampleStats {
            window_start_s,
            window_min_error: [f64::INFINITY; 2],
            window_max_error: [f64::NEG_INFINITY; 2],
            ..Default::default()
        }
    }

    /// The same statistics, with the RMS inertial-pointing window starting at
    /// `settling_s` (`specs.settling_s`; 0: the whole run).
    pub fn with_settling(mut self, settling_s: f64) -> Self {
        self.settling_s = settling_s;
        self
    }

    /// Records one sample: true rates, inertial rates and angles, stuck flags, and
    /// (in position mode) the error `setpoint - angle`.
    #[inline]
    pub fn record(&mut self, t_s: f64, it: &Integrator, position_setpoint: Option<[f64; 2]>) {
        let y = it.state();
        let w = it.inertial_rates_rad_s();
        let lugre = it.model().params.friction_model == FrictionModel::Lugre;
        self.samples += 1;
        let in_window = t_s >= self.window_start_s;
        if in_window {
            self.window_samples += 1;
        }
        let settled = t_s >= self.settling_s;
        if settled {
            self.settled_samples += 1;
        }
        for i in 0..2 {
            self.max_abs_rate[i] = self.max_abs_rate[i].max(y[V + i].abs());
            self.max_abs_inertial_rate[i] = self.max_abs_inertial_rate[i].max(w[i].abs());
            self.sum_sq_inertial_rate[i] += w[i] * w[i];
            self.max_abs_inertial_angle[i] = self.max_abs_inertial_angle[i].max(y[PHI + i].abs());
            if settled {
                self.sum_sq_inertial_angle[i] += y[PHI + i] * y[PHI + i];
            }
            if it.modes()[i] == AxisMode::Stuck
                || (lugre && y[V + i].abs() < LUGRE_STUCK_SPEED_RAD_S)
            {
                self.stuck_samples[i] += 1;
            }
            if let (true, Some(r)) = (in_window, position_setpoint) {
                let e = r[i] - y[Q + i];
                self.window_min_error[i] = self.window_min_error[i].min(e);
                self.window_max_error[i] = self.window_max_error[i].max(e);
            }
        }
    }

    /// The largest |error| and the limit cycle's half peak-to-peak in the
    /// precision window, rad (NaN without samples there).
    pub fn window_error_rad(&self, axis: usize) -> (f64, f64) {
        if self.window_samples == 0 {
            return (f64::NAN, f64::NAN);
        }
        let (lo, hi) = (self.window_min_error[axis], self.window_max_error[axis]);
        (lo.abs().max(hi.abs()), 0.5 * (hi - lo))
    }

    /// Per-axis metrics of any run: rate extremes, inertial pointing, time stuck;
    /// plus the final state from the last trace row.
    pub fn metrics(
        &self,
        trace: &Trace,
        sample_period_s: f64,
    ) -> BTreeMap<String, BTreeMap<String, f64>> {
        let mut out = BTreeMap::new();
        let last = trace.len().checked_sub(1).map(|k| trace.row(k));
        for (i, axis) in AXIS_NAMES.iter().enumerate() {
            let p = ["az", "el"][i];
            let final_of = |name: &str| {
                let j = trace.column_index(&format!("{p}_{name}"));
                match (last, j) {
                    (Some(row), Some(j)) => row[j],
                    _ => f64::NAN,
                }
            };
            let n = self.samples.max(1) as f64;
            let mut m = BTreeMap::new();
            m.insert("max_abs_rate_rad_s".into(), self.max_abs_rate[i]);
            m.insert("final_rate_rad_s".into(), final_of("rate_rad_s"));
            m.insert("final_angle_rad".into(), final_of("rad"));
            m.insert(
                "max_abs_inertial_rate_rad_s".into(),
                self.max_abs_inertial_rate[i],
            );
            m.insert(
                "rms_inertial_rate_rad_s".into(),
                (self.sum_sq_inertial_rate[i] / n).sqrt(),
            );
            m.insert(
                "max_inertial_position_mrad".into(),
                1e3 * self.max_abs_inertial_angle[i],
            );
            // RMS about zero (the pointing error of a zero inertial-rate setpoint),
            // over the samples at or after `settling_s`; NaN without any.
            m.insert(
                "rms_inertial_position_mrad".into(),
                if self.settled_samples == 0 {
                    f64::NAN
                } else {
                    1e3 * (self.sum_sq_inertial_angle[i] / self.settled_samples as f64).sqrt()
                },
            );
            m.insert(
                "time_stuck_s".into(),
                self.stuck_samples[i] as f64 * sample_period_s,
            );
            out.insert(axis.to_string(), m);
        }
        out
    }
}

/// The full-rate inertial pointing error of both axes at or after `settling_s`,
/// recorded at every controller sample into buffers allocated before the loop
/// (never grown: a sample past the capacity is dropped, which the capacity from
/// [`PointingSeries::capacity_for`] rules out).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointingSeries {
    settling_s: f64,
    rad: [Vec<f64>; 2],
    enabled: bool,
}

impl PointingSeries {
    /// A series that records nothing (no jitter asked for).
    pub fn disabled() -> Self {
        Self::default()
    }

    /// The samples `k` of `0..=samples` (the loop's and the final one) with
    /// `k / rate_hz >= settling_s`, plus one for rounding.
    pub fn capacity_for(samples: u64, rate_hz: f64, settling_s: f64) -> u64 {
        let before = (settling_s * rate_hz).floor().max(0.0) as u64;
        samples.saturating_sub(before).saturating_add(2)
    }

    /// A recording series for `capacity` samples per axis; `None` when the memory
    /// cannot be had.
    pub fn try_with_capacity(settling_s: f64, capacity: u64) -> Option<Self> {
        let cap = usize::try_from(capacity).ok()?;
        let mut rad = [Vec::new(), Vec::new()];
        for v in &mut rad {
            v.try_reserve_exact(cap).ok()?;
        }
        Some(PointingSeries {
            settling_s,
            rad,
            enabled: true,
        })
    }

    /// Records the inertial pointing error (the inertial angle) at `t_s` when it
    /// is at or after the settling time. Allocation-free.
    #[inline]
    pub fn record(&mut self, t_s: f64, it: &Integrator) {
        if !self.enabled || t_s < self.settling_s {
            return;
        }
        let y = it.state();
        for i in 0..2 {
            if self.rad[i].len() < self.rad[i].capacity() {
                self.rad[i].push(y[PHI + i]);
            }
        }
    }

    /// The recorded error of `axis` (0 azimuth, 1 elevation), rad.
    pub fn samples_rad(&self, axis: usize) -> &[f64] {
        &self.rad[axis]
    }

    /// Welch PSDs of both axes, rad^2/Hz, with the segment length for a band
    /// above `cutoff_hz` ([`psd::segment_len`]); `None` with fewer than two samples.
    pub fn psd(&self, rate_hz: f64, cutoff_hz: f64) -> Option<[Psd; 2]> {
        let n = psd::segment_len(self.rad[0].len(), rate_hz, cutoff_hz);
        Some([
            psd::welch(&self.rad[0], rate_hz, n)?,
            psd::welch(&self.rad[1], rate_hz, n)?,
        ])
    }
}

/// Closed-loop metrics and spec verdicts, added to `metrics` and `specs`.
///
/// Position mode, per axis, with `e = setpoint - angle` and the last setpoint
/// change at `t_c` of size `D`:
/// - `settling_time_s`: from `t_c` until `|e|` stays within 2 % of `|D|` (at least
///   the precision limit);
/// - `overshoot_percent`: the largest excursion past the setpoint, % of `|D|`;
/// - over the final `precision_window_s` (the hunting regime): `max_error_mrad`
///   (the `position_precision` spec), the limit cycle's amplitude
///   `(max e - min e)/2` and its period (from the crossings of the mean);
///
/// Inertial mode, per axis: `max_inertial_position_mrad` (the integral of the true
/// inertial rate, Fig. 11; the `inertial_pointing` spec under a zero setpoint) and
/// `rms_inertial_position_mrad` (RMS after `specs.settling_s`; the
/// `inertial_pointing_rms` spec when `specs.inertial_pointing_rms_mrad` is set);
/// with `specs.jitter_cutoff_hz`, `jitter_mrad` and `jitter_cutoff_hz` from the
/// Welch PSD of `series` (the `inertial_pointing_jitter` spec when
/// `specs.inertial_pointing_jitter_mrad` is set), the PSDs returned.
pub fn closed_loop(
    trace: &Trace,
    stats: &SampleStats,
    series: &PointingSeries,
    rate_hz: f64,
    control: &ClosedLoopSpec,
    metrics: &mut BTreeMap<String, BTreeMap<String, f64>>,
    specs: &mut Vec<SpecVerdict>,
) -> Option<[Psd; 2]> {
    let cutoff = control
        .specs
        .jitter_cutoff_hz
        .filter(|_| control.mode == ControlMode::Inertial);
    let psds = cutoff.and_then(|f_c| series.psd(rate_hz, f_c));
    let t = trace.column("t_s").unwrap_or_default();
    let t_end = t.last().copied().unwrap_or(0.0);
    for (i, axis) in AXIS_NAMES.iter().enumerate() {
        let p = ["az", "el"][i];
        let m = metrics.entry(axis.to_string()).or_default();
        match control.mode {
            ControlMode::Position => {
                let profile = if i == 0 {
                    &control.position.azimuth
                } else {
                    &control.position.elevation
                };
                let r = trace.column(&format!("{p}_ref")).unwrap_or_default();
                let q = trace.column(&format!("{p}_rad")).unwrap_or_default();
                let e: Vec<f64> = r.iter().zip(&q).map(|(r, q)| r - q).collect();
                let t_c = profile.last_change_s();
                let d = profile.last_move();
                let limit_rad = 1e-3 * control.specs.position_precision_mrad;
                let band = (0.02 * d.abs()).max(limit_rad);
                let after: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= t_c).collect();
                let settle = after
                    .iter()
                    .rev()
                    .find(|&&k| e[k].abs() > band)
                    .map_or(t_c, |&k| t[k.min(t.len() - 1)]);
                m.insert("settling_time_s".into(), settle - t_c);
                let overshoot = if d != 0.0 {
                    after
                        .iter()
                        .map(|&k| -e[k] * d.signum())
                        .fold(0.0f64, f64::max)
                        / d.abs()
                        * 100.0
                } else {
                    0.0
                };
                m.insert("overshoot_percent".into(), overshoot);
                let window: Vec<f64> = (0..t.len())
                    .filter(|&k| t[k] >= t_end - control.specs.precision_window_s)
                    .map(|k| e[k])
                    .collect();
                // Extremes from every sample (in the loop); the period from the
                // recorded rows (crossings of the mean need the sequence).
                let (max_err, amplitude) = stats.window_error_rad(i);
                let mean = window.iter().sum::<f64>() / window.len().max(1) as f64;
                let crossings = window
                    .windows(2)
                    .filter(|w| (w[0] - mean) * (w[1] - mean) < 0.0)
                    .count();
                let period = if crossings >= 2 {
                    2.0 * control.specs.precision_window_s / crossings as f64
                } else {
                    f64::NAN
                };
                m.insert("max_error_after_settling_mrad".into(), 1e3 * max_err);
                m.insert("limit_cycle_amplitude_mrad".into(), 1e3 * amplitude);
                m.insert("limit_cycle_period_s".into(), period);
                specs.push(verdict(
                    "position_precision",
                    axis,
                    1e3 * max_err,
                    control.specs.position_precision_mrad,
                ));
            }
            ControlMode::Inertial => {
                let v = m
                    .get("max_inertial_position_mrad")
                    .copied()
                    .unwrap_or(f64::NAN);
                specs.push(verdict(
                    "inertial_pointing",
                    axis,
                    v,
                    control.specs.inertial_pointing_mrad,
                ));
                if let Some(limit) = control.specs.inertial_pointing_rms_mrad {
                    let rms = m
                        .get("rms_inertial_position_mrad")
                        .copied()
                        .unwrap_or(f64::NAN);
                    specs.push(verdict("inertial_pointing_rms", axis, rms, limit));
                }
                if let Some(f_c) = cutoff {
                    let jitter = psds.as_ref().map_or(f64::NAN, |p| 1e3 * p[i].band_rms(f_c));
                    m.insert("jitter_mrad".into(), jitter);
                    m.insert("jitter_cutoff_hz".into(), f_c);
                    if let Some(limit) = control.specs.inertial_pointing_jitter_mrad {
                        specs.push(verdict("inertial_pointing_jitter", axis, jitter, limit));
                    }
                }
            }
        }
    }
    psds
}

/// A spec verdict in mrad: passes when `value` is finite and at most `limit`.
pub(crate) fn verdict(name: &str, axis: &str, value: f64, limit: f64) -> SpecVerdict {
    SpecVerdict {
        name: name.into(),
        axis: axis.into(),
        value,
        limit,
        unit: "mrad".into(),
        pass: value.is_finite() && value <= limit,
    }
}
