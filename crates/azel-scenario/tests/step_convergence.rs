//! Accuracy guaranteed, not assumed (issue 14, goal 2): each paper scenario's spec
//! values (peak and RMS inertial pointing, position precision) at the default
//! settings lie within 0.1 % of their step-converged values.
//!
//! The step is halved from the default until one more halving changes every
//! spec value by less than 1e-4 relative (the converged value: the finest run);
//! the default run must then be within 1e-3 relative of it. Everything else
//! (controller, sample rate, delay, seed, base motion) stays as the scenario says,
//! so the only difference between the runs is the plant integrator's step.
//!
//! Every other built-in is held to the same bound. A run that quantizes a signal
//! of its loop (a gyro's resolution, encoder counts, DAC bits) is a
//! discontinuous function of the state: any change of the trajectory, however
//! small, flips some quantizer decisions, each an LSB's kick, so its spec values
//! converge with the step only statistically (`uav-camera-gimbal` moved by
//! 1.3-2.8 % per halving down to 7.8 us). For those the engine's accuracy is
//! shown on the same scenario with its quantizers off (within 0.1 %), and the
//! quantized run's step dependence is bounded: the spread of its values over
//! four step halvings is below 0.5 %, or for a chaotic run at most twice their
//! spread under initial angles moved by 1e-12 rad at the default step (the
//! run's own sensitivity, which no integrator can beat). Measured: the
//! consumer-MEMS paper run 2.4e-3 over the halvings (1.7e-7 over the starts),
//! tactical 2.5e-4; `uav-camera-gimbal` is chaotic, 4.6 % over the halvings and
//! 5.8 % over starts 1e-12 rad apart: its verdict is resolved to a few percent.
//!
//! A two-mass axis with friction on its motor side is chaotic in the same way
//! without any quantizer: the motor rings against the shaft and reverses at
//! every ring. Its default step resolves the ringing
//! (`SimulationSettings::default_step_s`); the test holds a stiff shaft's run
//! to the chaotic bound, and shows one step per half sample several times off.

use azel_scenario::{Scenario, builtin};

fn load(name: &str) -> Scenario {
    builtin(name)
        .unwrap_or_else(|| panic!("no built-in {name}"))
        .load()
        .expect("loads")
}

/// The spec values of a run at step `step_s` (the scenario's own when `None`):
/// (axis, metric, value); empty for a run without them (open loop).
fn values_of(scenario: &Scenario, step_s: Option<f64>) -> Vec<(String, String, f64)> {
    let mut s = scenario.clone();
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

/// The largest relative difference between any two of `runs`.
fn spread(runs: &[Vec<(String, String, f64)>]) -> f64 {
    runs.iter()
        .flat_map(|a| runs.iter().map(move |b| max_rel(a, b)))
        .fold(0.0, f64::max)
}

/// A run's step dependence and its own sensitivity: the spread of its spec
/// values over the default step and `halvings` halvings of it, and over five
/// starts 1e-12 rad apart at the default step; and the finest run's values.
fn spreads(scenario: &Scenario, halvings: u32) -> (f64, f64, Vec<(String, String, f64)>) {
    let h0 = scenario.simulation.step_s;
    let steps: Vec<_> = (0..=halvings)
        .map(|k| values_of(scenario, Some(h0 / f64::from(1u32 << k))))
        .collect();
    let moved: Vec<_> = (0..5)
        .map(|k| {
            let mut s = scenario.clone();
            s.initial.psi_rad += 1e-12 * f64::from(k);
            s.initial.theta_rad -= 1e-12 * f64::from(k);
            values_of(&s, None)
        })
        .collect();
    let finest = steps.last().cloned().unwrap_or_default();
    (spread(&steps), spread(&moved), finest)
}

/// Halves the step until converged; returns the default run's largest relative
/// distance to the converged values.
fn study(name: &str) -> f64 {
    study_of(name, &load(name))
}

fn study_of(name: &str, scenario: &Scenario) -> f64 {
    let default = values_of(scenario, None);
    assert!(!default.is_empty(), "{name}: no spec value");
    let h0 = scenario.simulation.step_s;
    let mut prev = default.clone();
    let mut h = h0;
    for _ in 0..6 {
        h *= 0.5;
        let next = values_of(scenario, Some(h));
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

/// Turns off every quantizer of the loop's signals; whether any was on.
fn quantizers_off(s: &mut Scenario) -> bool {
    let mut any = false;
    let g = &mut s.sensors.gyro;
    if g.error_spec().resolution_rad_s > 0.0 {
        g.resolution_rad_s = Some(0.0);
        any = true;
    }
    if s.sensors.encoder.counts_per_rev != 0 {
        s.sensors.encoder.counts_per_rev = 0;
        any = true;
    }
    for axis in [&mut s.plant.azimuth, &mut s.plant.elevation] {
        if axis.actuator.command_bits != 0 {
            axis.actuator.command_bits = 0;
            any = true;
        }
    }
    any
}

/// Every built-in besides the paper's four (issue 14 asks it of every
/// built-in): within 0.1 % of its step-converged values, a quantized one with
/// its quantizers off, and its quantized values within 0.5 % over four
/// halvings or, if chaotic, no more step-dependent than start-dependent
/// (module docs).
#[test]
fn every_other_builtin_within_0_1_percent() {
    let paper = [
        "fig8-position-steps",
        "fig10-inertial-static",
        "fig10-inertial-lugre",
        "comparison-friction-comp-lugre",
    ];
    let mut failures = Vec::new();
    for b in azel_scenario::builtins() {
        let name = b.name;
        if paper.contains(&name) {
            continue;
        }
        let scenario = load(name);
        if values_of(&scenario, None).is_empty() {
            continue;
        }
        let mut smooth = scenario.clone();
        let quantized = quantizers_off(&mut smooth);
        let off = study_of(name, &smooth);
        eprintln!(
            "{name}{}: default within {off:.2e} of converged",
            if quantized { " (quantizers off)" } else { "" }
        );
        if off >= 1e-3 {
            failures.push(format!("{name}: {off:.2e}"));
        }
        if quantized {
            let (by_step, by_start, _) = spreads(&scenario, 4);
            eprintln!(
                "{name} (quantized): spread over four halvings {by_step:.2e}, over \
                 1e-12 rad starts {by_start:.2e}"
            );
            if by_step > (2.0 * by_start).max(5e-3) {
                failures.push(format!(
                    "{name} quantized: step spread {by_step:.2e} > max(2 x {by_start:.2e}, 0.5 %)"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// The paper's LuGre or static run, 5 s, with a stiff elevation shaft (835 Hz,
/// a 2 kg m^2 motor, the sensors on the motor) and the friction on the motor
/// side.
fn stiff_two_mass(friction: &str) -> Scenario {
    let text = builtin("fig10-inertial-lugre").unwrap().text;
    let text = text
        .replace("duration_s = 160.0", "duration_s = 5.0")
        .replace(
            "friction_model = \"lugre\"",
            &format!("friction_model = \"{friction}\""),
        )
        .replace(
            "[base_motion]",
            "[plant.elevation.resonance]\nmotor_inertia_kg_m2 = 2.0\n\
             stiffness_nm_per_rad = 5.0e7\ndamping_nm_s_per_rad = 200.0\n\
             encoder = \"motor\"\ntachometer = \"motor\"\n\n[base_motion]",
        );
    azel_scenario::load_str(&text, "stiff-two-mass.toml").expect("loads")
}

/// A two-mass axis with friction on its motor: the motor rings with the
/// friction events and the run is chaotic (its values move by about 1 % with
/// the step at any step, and with 1e-12 rad of its start), so it is held to
/// that: over the default step and two halvings its values spread by at most
/// twice their spread over five starts 1e-12 rad apart, or 2 %; one step per
/// half sample (the default before the motor's frequency set it) is off by
/// more (measured with the load's gyro on the shaft's continuous extension,
/// at the default of six steps per sample under LuGre: step spread 0.71 %
/// against 0.89 % over starts and 3.2 % at half the sample; at eight under
/// the static law: 4.3 % against 4.5 %, and 10 %; with the gyro on the
/// first-order hold, as before, half the sample was 90 % and 123 % off).
#[test]
fn a_two_mass_axis_with_friction_on_its_motor_is_resolved_at_the_default_step() {
    for friction in ["lugre", "static"] {
        let scenario = stiff_two_mass(friction);
        let h0 = scenario.simulation.step_s;
        let (spread, by_start, finest) = spreads(&scenario, 2);
        // Naming the old step says so before the run; the default does not.
        let mut coarse = scenario.clone();
        coarse.simulation.step_s = 0.5 / scenario.simulation.control_rate_hz;
        let code = |s: &Scenario| {
            azel_scenario::resolve(s)
                .expect("resolves")
                .warnings
                .iter()
                .any(|w| w.code == azel_scenario::resolve::COARSE_STEP)
        };
        assert!(
            code(&coarse) && !code(&scenario),
            "{friction}: the coarse-step warning"
        );
        let old = values_of(&scenario, Some(0.5 / scenario.simulation.control_rate_hz));
        let old_off = max_rel(&old, &finest);
        eprintln!(
            "{friction}: default {h0:.3e} s; spread over two halvings {spread:.2e}, over \
             1e-12 rad starts {by_start:.2e}; at half the sample {old_off:.2e} off"
        );
        assert!(
            spread <= (2.0 * by_start).max(0.02),
            "{friction}: {spread:.2e} against {by_start:.2e}"
        );
        // One step per half sample is not resolved: further off than the
        // default's spread, by half as much again.
        assert!(
            old_off > 1.5 * spread.max(by_start),
            "{friction}: half the sample is resolved too: {old_off:.2e}"
        );
    }
}
