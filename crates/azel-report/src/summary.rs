//! The short text summaries the CLI prints: one run's metrics and verdicts
//! ([`render_summary`], `azel run`) and the verdict table of several runs
//! ([`render_verdicts`], `azel paper`).

use crate::sc::Summary;

/// What ran, the metrics per axis (names carry their units), the spec table.
pub fn render_summary(s: &Summary) -> String {
    let mut out = format!(
        "{}: {} s simulated ({} friction, {} Hz control, step {}) in {:.3} s wall time\n",
        s.scenario,
        s.duration_s,
        s.friction_model,
        s.control_rate_hz,
        crate::units::eng(s.step_s, "s"),
        s.wall_time_s
    );
    let axes: Vec<&String> = s.metrics.keys().collect();
    let mut names: Vec<&String> = s.metrics.values().flat_map(|m| m.keys()).collect();
    names.sort();
    names.dedup();
    if !names.is_empty() {
        let w = names.iter().map(|n| n.len()).max().unwrap_or(0).max(6);
        out.push_str(&format!("\n{:w$}", "metric"));
        for a in &axes {
            out.push_str(&format!("  {a:>12}"));
        }
        out.push('\n');
        for n in names {
            out.push_str(&format!("{n:w$}"));
            for a in &axes {
                match s.metrics[*a].get(n) {
                    Some(v) => out.push_str(&format!("  {:>12}", format!("{v:.6}"))),
                    None => out.push_str(&format!("  {:>12}", "-")),
                }
            }
            out.push('\n');
        }
    }
    if s.specs.is_empty() {
        out.push_str("\nno specs\n");
    } else {
        let w = s
            .specs
            .iter()
            .map(|v| v.name.len())
            .max()
            .unwrap_or(0)
            .max(4);
        out.push_str(&format!(
            "\n{:w$}  {:9}  {:>12}  {:>12}  {:6}  verdict\n",
            "spec", "axis", "value", "limit", "unit"
        ));
        for v in &s.specs {
            out.push_str(&format!(
                "{:w$}  {:9}  {:>12}  {:>12}  {:6}  {}\n",
                v.name,
                v.axis,
                format!("{:.6}", v.value),
                format!("{:.6}", v.limit),
                v.unit,
                if v.pass { "pass" } else { "FAIL" }
            ));
        }
        let failed = s.specs.iter().filter(|v| !v.pass).count();
        if failed == 0 {
            out.push_str("every spec passed\n");
        } else {
            out.push_str(&format!("{failed} of {} specs FAILED\n", s.specs.len()));
        }
    }
    if !s.warnings.is_empty() {
        out.push_str(&format!(
            "\n{} warning(s) from the design analysis, before simulating:\n",
            s.warnings.len()
        ));
        for w in &s.warnings {
            out.push_str(&format!("  [{}] {}\n", w.code, w.message));
        }
    }
    out
}

/// The verdict table of several runs: scenario, spec, axis, value, limit, verdict.
pub fn render_verdicts(summaries: &[&Summary]) -> String {
    let sw = summaries
        .iter()
        .map(|s| s.scenario.len())
        .max()
        .unwrap_or(8)
        .max(8);
    let nw = summaries
        .iter()
        .flat_map(|s| s.specs.iter().map(|v| v.name.len()))
        .max()
        .unwrap_or(4)
        .max(4);
    let mut out = format!(
        "{:sw$}  {:nw$}  {:9}  {:>10}  {:>8}  verdict\n",
        "scenario", "spec", "axis", "value", "limit"
    );
    let (mut n, mut failed) = (0, 0);
    for s in summaries {
        for v in &s.specs {
            n += 1;
            if !v.pass {
                failed += 1;
            }
            out.push_str(&format!(
                "{:sw$}  {:nw$}  {:9}  {:>10}  {:>8}  {}\n",
                s.scenario,
                v.name,
                v.axis,
                format!("{:.4}", v.value),
                format!("{} {}", v.limit, v.unit),
                if v.pass { "pass" } else { "FAIL" }
            ));
        }
    }
    if failed == 0 {
        out.push_str(&format!("every spec passed ({n})\n"));
    } else {
        out.push_str(&format!("{failed} of {n} specs FAILED\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn summary(pass: bool) -> Summary {
        let mut az = BTreeMap::new();
        az.insert("max_inertial_position_mrad".to_string(), 0.31);
        let mut metrics = BTreeMap::new();
        metrics.insert("azimuth".to_string(), az);
        metrics.insert("elevation".to_string(), BTreeMap::new());
        Summary {
            scenario: "x".into(),
            azel_version: "0.1.0".into(),
            duration_s: 1.0,
            control_rate_hz: 1000.0,
            computation_delay_s: 1e-4,
            seed: 0,
            step_s: 5e-4,
            friction_model: "static".into(),
            metrics,
            specs: vec![crate::sc::SpecVerdict {
                name: "inertial_pointing".into(),
                axis: "azimuth".into(),
                value: 0.31,
                limit: 0.5,
                unit: "mrad".into(),
                pass,
            }],
            pass,
            numerics: Default::default(),
            warnings: vec![azel_sim::Warning {
                code: "unstable-loop".into(),
                message: "azimuth cascade_as_built: unstable".into(),
            }],
            segments: Vec::new(),
            wall_time_s: 0.01,
        }
    }

    #[test]
    fn summary_table_shows_metrics_and_verdicts() {
        let t = render_summary(&summary(false));
        assert!(t.contains("max_inertial_position_mrad"), "{t}");
        assert!(t.contains("0.310000"), "{t}");
        assert!(t.contains("FAIL"), "{t}");
        assert!(t.contains("1 of 1 specs FAILED"), "{t}");
        assert!(
            t.contains("[unstable-loop] azimuth cascade_as_built: unstable"),
            "{t}"
        );
    }

    #[test]
    fn verdict_table_counts_the_passes() {
        let (a, b) = (summary(true), summary(false));
        let t = render_verdicts(&[&a, &b]);
        assert!(t.contains("0.3100  0.5 mrad  pass"), "{t}");
        assert!(t.ends_with("1 of 2 specs FAILED\n"), "{t}");
        assert!(render_verdicts(&[&a]).ends_with("every spec passed (1)\n"));
    }
}
