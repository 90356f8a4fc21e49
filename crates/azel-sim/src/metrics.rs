//! Metrics computed from a recorded trace. Names carry their units; angles and
//! pointing errors are reported in mrad at this edge, everything else SI.

use std::collections::BTreeMap;

use azel_plant::AXIS_NAMES;

use crate::scenario::{ControlConfig, ControlMode};
use crate::{SpecVerdict, Trace};

/// Per-axis metrics of any run: rate extremes, final state, inertial pointing,
/// time spent stuck.
pub fn open_loop(trace: &Trace, row_period_s: f64) -> BTreeMap<String, BTreeMap<String, f64>> {
    let mut out = BTreeMap::new();
    for (i, axis) in AXIS_NAMES.iter().enumerate() {
        let p = ["az", "el"][i];
        let col = |name: &str| trace.column(&format!("{p}_{name}")).unwrap_or_default();
        let rate = col("rate_rad_s");
        let angle = col("rad");
        let inertial_rate = col("inertial_rate_rad_s");
        let inertial_angle = col("inertial_angle_rad");
        let stuck = col("stuck");
        let mut m = BTreeMap::new();
        let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        m.insert("max_abs_rate_rad_s".into(), max_abs(&rate));
        m.insert(
            "final_rate_rad_s".into(),
            rate.last().copied().unwrap_or(0.0),
        );
        m.insert(
            "final_angle_rad".into(),
            angle.last().copied().unwrap_or(0.0),
        );
        m.insert(
            "max_abs_inertial_rate_rad_s".into(),
            max_abs(&inertial_rate),
        );
        let rms = (inertial_rate.iter().map(|x| x * x).sum::<f64>()
            / inertial_rate.len().max(1) as f64)
            .sqrt();
        m.insert("rms_inertial_rate_rad_s".into(), rms);
        m.insert(
            "max_inertial_position_mrad".into(),
            1e3 * max_abs(&inertial_angle),
        );
        m.insert(
            "time_stuck_s".into(),
            stuck.iter().sum::<f64>() * row_period_s,
        );
        out.insert(axis.to_string(), m);
    }
    out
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
/// inertial rate, Fig. 11; the `inertial_pointing` spec under a zero setpoint).
pub fn closed_loop(
    trace: &Trace,
    control: &ControlConfig,
    metrics: &mut BTreeMap<String, BTreeMap<String, f64>>,
    specs: &mut Vec<SpecVerdict>,
) {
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
                let d = profile.last_move_rad();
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
                let max_err = window.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                let (lo, hi) = window
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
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
                m.insert(
                    "limit_cycle_amplitude_mrad".into(),
                    1e3 * 0.5 * (hi - lo).max(0.0),
                );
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
            }
        }
    }
}

fn verdict(name: &str, axis: &str, value: f64, limit: f64) -> SpecVerdict {
    SpecVerdict {
        name: name.into(),
        axis: axis.into(),
        value,
        limit,
        unit: "mrad".into(),
        pass: value.is_finite() && value <= limit,
    }
}
