//! The budget's runs and arithmetic.
//!
//! - Each source alone differs from the ideal scenario in that source only, and
//!   a source the scenario lacks is not run.
//! - The root-sum-square row is `sqrt(sum_i x_i^2)` of the rows, by definition.
//! - A constant gyro bias `b` through the linear loop (friction off, base at
//!   rest) is deterministic: the loop holds the *measured* rate at zero, so the
//!   axis turns at `-b` after the transient and the angle is the ramp the sampled
//!   closed-loop model predicts exactly; the simulated RMS must equal the
//!   recursion's prediction to within 1 % (the ramp does not depend on `K_i`;
//!   the transient, where the schedule's standstill `K_i` acts, is short).
//! - Determinism: the same budget on 1 and 2 threads, bit for bit.

use azel_budget::{SOURCES, alone, budget, ideal, present};
use azel_scenario::{Scenario, builtin};

fn scenario(name: &str, duration_s: f64) -> Scenario {
    let mut s = builtin(name).expect("built-in").load().expect("loads");
    s.duration_s = duration_s;
    s
}

#[test]
fn each_source_alone_and_the_absent_ones() {
    let s = scenario("fig10-inertial-lugre-consumer-mems", 2.0);
    let id = ideal(&s);
    assert_eq!(id.base_motion, azel_plant::BaseMotion::None);
    assert_eq!(id.plant.friction_model, azel_plant::FrictionModel::None);
    let names: Vec<&str> = SOURCES
        .iter()
        .filter(|src| present(&s, src))
        .map(|src| src.name)
        .collect();
    for want in [
        "base motion",
        "friction",
        "gyro angle random walk",
        "gyro bias instability",
    ] {
        assert!(names.contains(&want), "{want} in {names:?}");
    }
    assert!(!names.contains(&"current loop") && !names.contains(&"sampling jitter"));
    // Alone: the base motion run has the full scenario's base motion and nothing else.
    let base = SOURCES.iter().find(|x| x.name == "base motion").unwrap();
    let a = alone(&s, base);
    assert_eq!(a.base_motion, s.base_motion);
    assert_eq!(a.sensors, id.sensors);
    assert_eq!(a.plant, id.plant);
}

#[test]
fn rss_is_the_root_sum_square_and_threads_change_nothing() {
    let s = scenario("fig10-inertial-lugre-consumer-mems", 3.0);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = pool(1).install(|| budget(&s)).expect("budget");
    let two = pool(2).install(|| budget(&s)).expect("budget");
    assert_eq!(one, two);
    for i in 0..2 {
        let sum: f64 = one
            .sources
            .iter()
            .map(|r| r.axes.axis(i).rms_mrad.powi(2))
            .sum();
        assert_eq!(one.rss.axis(i).rms_mrad, sum.sqrt());
        let sum: f64 = one
            .sources
            .iter()
            .map(|r| r.axes.axis(i).peak_mrad.powi(2))
            .sum();
        assert_eq!(one.rss.axis(i).peak_mrad, sum.sqrt());
    }
    assert_eq!(one.absent.len() + one.sources.len(), SOURCES.len());
    // The JSON contract: sources[{source, azimuth: {rms_mrad, peak_mrad}, ...}], total.
    let json = serde_json::to_value(&one).unwrap();
    assert!(json["sources"][0]["source"].is_string());
    assert!(json["sources"][0]["azimuth"]["rms_mrad"].is_number());
    assert!(json["sources"][0]["elevation"]["peak_mrad"].is_number());
    assert!(json["total"]["azimuth"]["peak_mrad"].is_number());
}

#[test]
fn a_constant_gyro_bias_is_predicted_by_the_sampled_loop() {
    let mut s = scenario("fig10-inertial-lugre", 20.0);
    s.sensors.gyro.bias_deg_per_hr = Some(36.0);
    let b = budget(&s).expect("budget");
    let row = b
        .sources
        .iter()
        .find(|r| r.source == "gyro bias")
        .expect("bias row");
    for i in 0..2 {
        let a = row.axes.axis(i);
        let predicted = a.predicted_rms_mrad.expect("a prediction");
        eprintln!(
            "axis {i}: bias alone RMS {} mrad, predicted {predicted} mrad",
            a.rms_mrad
        );
        assert!(
            (a.rms_mrad / predicted - 1.0).abs() < 0.01,
            "{} vs {predicted}",
            a.rms_mrad
        );
        // 36 deg/h over 20 s is 3.49 mrad at the end; the RMS of a ramp is 1/sqrt(3) of it.
        let ramp = 36f64.to_radians() / 3600.0 * 20.0 * 1e3 / 3f64.sqrt();
        assert!(
            (a.rms_mrad / ramp - 1.0).abs() < 0.05,
            "{} vs ramp {ramp}",
            a.rms_mrad
        );
    }
}

/// White tachometer noise alone (friction off, base at rest) is held by the
/// outer integral: the angle is stationary and one long run's RMS is its
/// expected value, which the budget's linear prediction (the noise at the
/// tachometer's entry of the sampled cascade) must match within 5 %.
#[test]
fn tachometer_noise_is_predicted_by_the_sampled_loop() {
    let mut s = scenario("fig10-inertial-lugre", 60.0);
    s.sensors.tachometer.noise_density_rad_s_per_rt_hz = 2e-3;
    let b = budget(&s).expect("budget");
    let row = b
        .sources
        .iter()
        .find(|r| r.source == "tachometer")
        .expect("tachometer row");
    for i in 0..2 {
        let a = row.axes.axis(i);
        let predicted = a.predicted_rms_mrad.expect("a prediction");
        eprintln!(
            "axis {i}: tachometer noise alone RMS {} mrad, predicted {predicted} mrad",
            a.rms_mrad
        );
        assert!(
            (a.rms_mrad / predicted - 1.0).abs() < 0.05,
            "{} vs {predicted}",
            a.rms_mrad
        );
    }
    // Sources without a linear model carry no prediction.
    assert!(
        b.sources
            .iter()
            .all(|r| r.source != "friction" || r.axes.azimuth.predicted_rms_mrad.is_none())
    );
}
