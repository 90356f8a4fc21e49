//! Accuracy guaranteed, not assumed (issue 14, goal 2): each paper scenario's spec
//! values (peak and RMS inertial pointing, position precision) at the default
//! settings lie within 0.1 % of their step-converged values.
//!
//! The step is halved from the default until one more halving changes every
//! spec value by less than 1e-4 relative (the converged value: the finest run);
//! the default run must then be within 1e-3 relative of it. Everything else
//! (controller, sample rate, delay, seed, base motion) stays as the scenario says,
//! so the only difference between the runs is the plant integrator's step.

use azel_scenario::builtin;

/// The spec values of a run: (axis, metric, value); empty for a run without
/// them (open loop).
fn spec_values(name: &str, step_s: Option<f64>) -> Vec<(String, String, f64)> {
    let mut s = builtin(name)
        .unwrap_or_else(|| panic!("no built-in {name}"))
        .load()
        .expect("loads");
    if let Some(h) = step_s {
        s.simulation.step_s = h;
    }
    let out = azel_scenario::simulate(&s).expect("runs");
    let mut v = Vec::new();
    for (axis, m) in &out.summary.metrics {
        for key in [
            "max_inertial_position_mrad",
            "rms_inertial_position_mrad",
            "max_error_mrad",
        ] {
            if let Some(x) = m.get(key) {
                v.push((axis.clone(), key.to_string(), *x));
            }
        }
    }
    v
}

fn max_rel(a: &[(String, String, f64)], b: &[(String, String, f64)]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert_eq!((&x.0, &x.1), (&y.0, &y.1));
            ((x.2 - y.2) / y.2).abs()
        })
        .fold(0.0, f64::max)
}

/// Halves the step until converged; returns the default run's largest relative
/// distance to the converged values.
fn study(name: &str) -> f64 {
    let default = spec_values(name, None);
    assert!(!default.is_empty(), "{name}: no spec value");
    let h0 = builtin(name).unwrap().load().unwrap().simulation.step_s;
    let mut prev = default.clone();
    let mut h = h0;
    for _ in 0..6 {
        h *= 0.5;
        let next = spec_values(name, Some(h));
        let change = max_rel(&prev, &next);
        eprintln!(
            "{name}: step {h:.3e} s: halving changed the spec values by {change:.2e}; {next:?}"
        );
        prev = next;
        if change < 1e-4 {
            let off = max_rel(&default, &prev);
            eprintln!(
                "{name}: default {h0:e} s is {off:.2e} from the converged values {default:?}"
            );
            return off;
        }
    }
    panic!("{name}: the spec values did not converge down to a step of {h:e} s");
}

#[test]
fn fig10_inertial_static_default_step_within_0_1_percent() {
    assert!(study("fig10-inertial-static") < 1e-3);
}

#[test]
fn fig10_inertial_lugre_default_step_within_0_1_percent() {
    assert!(study("fig10-inertial-lugre") < 1e-3);
}

#[test]
fn fig8_position_steps_default_step_within_0_1_percent() {
    assert!(study("fig8-position-steps") < 1e-3);
}

#[test]
fn comparison_friction_comp_lugre_default_step_within_0_1_percent() {
    assert!(study("comparison-friction-comp-lugre") < 1e-3);
}

/// The other built-in scenarios, for the record (issue 14 asks it of every
/// built-in; this one prints, it does not assert): `cargo test -p azel-scenario
/// --test step_convergence -- --ignored --nocapture`.
#[test]
#[ignore = "a report of every other built-in scenario (minutes)"]
fn other_builtins_report() {
    let paper = [
        "fig8-position-steps",
        "fig10-inertial-static",
        "fig10-inertial-lugre",
        "comparison-friction-comp-lugre",
    ];
    for b in azel_scenario::builtins() {
        let name = b.name;
        if paper.contains(&name) || spec_values(name, None).is_empty() {
            continue;
        }
        match std::panic::catch_unwind(|| study(name)) {
            Ok(off) => eprintln!(
                "REPORT {name}: default within {off:.2e} of converged: {}",
                if off < 1e-3 {
                    "within 0.1 %"
                } else {
                    "OUTSIDE 0.1 %"
                }
            ),
            Err(_) => eprintln!("REPORT {name}: did not converge within 6 halvings"),
        }
    }
}
