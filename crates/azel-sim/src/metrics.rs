//! Metrics computed from a recorded trace. Names carry their units; angles and
//! pointing errors are reported in mrad at this edge, everything else SI.

use std::collections::BTreeMap;

use azel_plant::AXIS_NAMES;

use crate::Trace;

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
