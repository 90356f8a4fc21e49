//! The timing fields of a scenario file: one sample time (the control rate) and
//! a computation delay `0 <= d <= T`. A file outside that range, or still giving
//! the design its own sample time, is refused with the field, its value and the
//! allowed range; a valid file resolves to a design sampled with that timing.

use azel_scenario::{InputErrorKind, builtin, load_str, resolve};

/// A closed-loop scenario (the paper's design) with `extra` appended.
fn text(extra: &str) -> String {
    format!(
        "name = \"t\"\nduration_s = 1.0\n[control]\nmode = \"inertial\"\ndesign = \"paper\"\n{extra}"
    )
}

fn refused(extra: &str, kind: InputErrorKind, fragments: &[&str]) {
    let e = load_str(&text(extra), "user.toml").expect_err("accepted");
    let msg = e.to_string();
    assert_eq!(e.input().expect("an input error").kind, kind, "{msg}");
    for f in fragments {
        assert!(msg.contains(f), "missing {f:?} in:\n{msg}");
    }
}

#[test]
fn delay_outside_the_sample_is_refused() {
    for (d, shown) in [
        ("2e-3", "2e-3"),
        ("-1e-5", "-1e-5"),
        ("1.0001e-3", "1.0001e-3"),
    ] {
        refused(
            &format!("[simulation]\ncomputation_delay_s = {d}\n"),
            InputErrorKind::OutOfRange,
            &[
                &format!("simulation.computation_delay_s = {shown}"),
                "[0, 0.001] s",
            ],
        );
    }
    // At 250 Hz the whole 4 ms sample is allowed.
    let s = load_str(
        &text("[simulation]\ncontrol_rate_hz = 250\ntrace_rate_hz = 250\ncomputation_delay_s = 4e-3\n"),
        "user.toml",
    )
    .unwrap();
    assert_eq!(s.simulation.computation_delay_s, 4e-3);
}

#[test]
fn a_rate_the_step_cannot_divide_is_refused() {
    refused(
        "[simulation]\ncontrol_rate_hz = 300\nstep_s = 5e-4\n",
        InputErrorKind::OutOfRange,
        &["simulation.step_s = 5e-4", "whole number"],
    );
}

#[test]
fn the_design_has_no_sample_time_of_its_own() {
    refused(
        "[control.targets]\nsample_time_s = 1e-3\n",
        InputErrorKind::UnknownField,
        &[
            "control.targets.sample_time_s",
            "removed field",
            "simulation.control_rate_hz",
        ],
    );
}

#[test]
fn the_design_and_the_analysis_use_the_runs_timing() {
    let s = load_str(
        &text("[simulation]\ncontrol_rate_hz = 500\ntrace_rate_hz = 500\ncomputation_delay_s = 3e-4\n"),
        "user.toml",
    )
    .unwrap();
    let r = resolve(&s).unwrap();
    let d = r.design.as_ref().unwrap();
    assert_eq!(d.timing.sample_time_s, 2e-3);
    assert_eq!(d.timing.computation_delay_s, 3e-4);
    let a = r.analysis.as_ref().unwrap();
    assert_eq!((a.sample_time_s, a.computation_delay_s), (2e-3, 3e-4));
    assert_eq!(r.spec.closed_loop().unwrap().config.sample_time_s, 2e-3);
}

/// The example: `fig10-inertial-lugre` at 250 Hz and 500 Hz. The
/// design now samples at the run's rate, so at each rate the outer loop is
/// designed for that rate (`outer.design_model = "sampled"`): either the
/// sampled cascade meets its phase-margin target, or the run is warned about
/// before it is simulated; and the gains differ from the 1 kHz ones.
#[test]
fn the_paper_inertial_scenario_at_lower_rates_is_designed_for_them() {
    let nominal = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    let at_1k = resolve(&nominal).unwrap();
    let target = nominal
        .control
        .as_ref()
        .unwrap()
        .targets
        .outer
        .phase_margin_deg;
    for rate in [250.0, 500.0] {
        let mut s = nominal.clone();
        s.simulation.control_rate_hz = rate;
        s.simulation.trace_rate_hz = rate;
        s.validate().unwrap();
        let r = resolve(&s).unwrap();
        let d = r.design.as_ref().unwrap();
        for (axis, (a, b)) in d
            .axes
            .iter()
            .zip(&at_1k.design.as_ref().unwrap().axes)
            .enumerate()
        {
            assert_ne!(
                a.cascade.outer_ki_large_per_s, b.cascade.outer_ki_large_per_s,
                "axis {axis} at {rate} Hz keeps the 1 kHz outer gains"
            );
        }
        let analysis = r.analysis.as_ref().unwrap();
        for axis in &analysis.axes {
            let l = axis
                .loops
                .iter()
                .find(|l| l.name == "cascade_as_built")
                .unwrap();
            let met = l.sampled.stable
                && l.sampled
                    .phase_margin_deg
                    .is_some_and(|pm| pm >= target - 0.5);
            eprintln!(
                "{rate} Hz {}: cascade sampled stable {} PM {:?} (target {target}); warnings {:?}",
                axis.axis, l.sampled.stable, l.sampled.phase_margin_deg, r.warnings
            );
            assert!(
                met || r.warnings.iter().any(
                    |w| w.message.contains(axis.axis) && w.message.contains("cascade_as_built")
                ),
                "{rate} Hz {}: margin not met and nothing warns",
                axis.axis
            );
        }
    }
}

/// Sampling jitter is random: the design keeps the nominal timing, and the
/// analysis repeats every loop at the worst-case delay `d + 3 s`. That analysis
/// is the report of the same gains with the computation delay set to `d + 3 s`
/// (computed here directly), and the `jitter-margin-below-target` warning is
/// given exactly for the targeted loops whose margin there falls short (or that
/// are unstable there).
#[test]
fn jitter_is_checked_at_the_worst_case_delay() {
    use azel_design::report::platform_report;
    use azel_scenario::resolve::JITTER_MARGIN;
    for sigma in [1e-6, 1.5e-4] {
        let mut s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
        s.simulation.sampling_jitter_s = sigma;
        let r = resolve(&s).unwrap();
        let a = r.analysis.as_ref().unwrap();
        // The nominal timing is unchanged.
        assert_eq!(a.computation_delay_s, s.simulation.computation_delay_s);
        let worst = a.jitter_worst_case.as_ref().expect("analysed");
        let d_worst = s.simulation.computation_delay_s + 3.0 * sigma;
        assert_eq!(worst.delay_s, d_worst);
        let tm = azel_scenario::resolve::timing(&s).unwrap();
        let direct = platform_report(
            &s.plant,
            &s.sensors.gyro,
            &r.spec.closed_loop().unwrap().config,
            azel_design::tf::Timing::new(tm.sample_time_s, d_worst).unwrap(),
        )
        .unwrap();
        let target = s.control.as_ref().unwrap().targets.outer.phase_margin_deg;
        let mut expected = 0;
        for (l, (axis, dl)) in worst.loops.iter().zip(
            direct
                .axes
                .iter()
                .flat_map(|a| a.loops.iter().map(move |l| (a.axis, l))),
        ) {
            assert_eq!((l.axis, l.name), (axis, dl.name));
            assert_eq!(l.phase_margin_deg, dl.sampled.phase_margin_deg);
            assert_eq!(l.stable, dl.sampled.stable);
            let short = l.name == "cascade_as_built"
                && l.phase_margin_deg.is_some_and(|pm| pm < target - 0.5);
            if !l.stable || short {
                expected += 1;
            }
        }
        let got = r
            .warnings
            .iter()
            .filter(|w| w.code == JITTER_MARGIN)
            .count();
        eprintln!(
            "jitter {sigma:e} s: worst-case delay {d_worst:e} s, {got} warnings: {:?}",
            r.warnings
        );
        assert_eq!(got, expected);
        if sigma > 1e-5 {
            // Half a sample more delay costs the cascade its margin target.
            assert!(got > 0);
        } else {
            assert_eq!(got, 0);
        }
    }
}

/// The current loop is in the design's sampled models: a slow one (80 Hz)
/// lowers the sampled phase margin of the inner rate loop by about the lag's
/// phase at the crossover, `atan(w_gc / w_c)` (the lag's gain there is within
/// 1 % of one, so the crossover barely moves); the gains are the same.
#[test]
fn the_current_loop_lag_is_in_the_sampled_margins() {
    use azel_design::report::platform_report;
    let s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    let r = resolve(&s).unwrap();
    let cfg = r.spec.closed_loop().unwrap().config;
    let tm = azel_scenario::resolve::timing(&s).unwrap();
    let mut lagged = s.plant;
    let f_c = 80.0;
    lagged.azimuth.actuator.current_loop_bandwidth_hz = Some(f_c);
    let ideal = platform_report(&s.plant, &s.sensors.gyro, &cfg, tm).unwrap();
    let with = platform_report(&lagged, &s.sensors.gyro, &cfg, tm).unwrap();
    let inner = |rep: &azel_design::report::PlatformReport, i: usize| {
        rep.axes[i]
            .loops
            .iter()
            .find(|l| l.name == "inner_rate_pi")
            .unwrap()
            .sampled
    };
    let (l0, l1) = (inner(&ideal, 0), inner(&with, 0));
    let w_gc = l1.gain_crossover_rad_s.unwrap();
    let lag_deg = (w_gc / (std::f64::consts::TAU * f_c)).atan().to_degrees();
    let loss = l0.phase_margin_deg.unwrap() - l1.phase_margin_deg.unwrap();
    eprintln!(
        "inner PI: w_gc {w_gc:.1} rad/s, margin loss {loss:.3} deg, atan(w_gc/w_c) {lag_deg:.3} deg"
    );
    assert!((loss / lag_deg - 1.0).abs() < 0.05, "{loss} vs {lag_deg}");
    // The elevation has no current loop: unchanged.
    assert_eq!(inner(&ideal, 1), inner(&with, 1));
    assert_eq!(with.axes[0].current_loop_bandwidth_hz, Some(f_c));
}
