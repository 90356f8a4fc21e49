//! Convergence of the plant integrator as the step halves, on a 5 s open-loop
//! trajectory of the paper's platform with LuGre friction (both axes driven,
//! coupled through `theta`, with velocity reversals on the elevation axis), and on
//! the static law with stick/slip. The commands are held over 1 ms samples (as the
//! controller would), so every step size sees the same input.
//!
//! A method of order `p` has a global error `C h^p`: halving the step divides the
//! error by `2^p`. ETDRK4 is of order 4, and locating the friction events keeps it
//! so despite the kinks of the friction law at zero velocity.

mod common;

use azel_plant::FrictionModel;
use azel_sim::plant_model::Q;
use common::*;

const SAMPLE_S: f64 = 1e-3;

/// An identification run: sines on both axes that reverse them (azimuth once a
/// second, elevation twice), speeds up to ~1 rad/s, 0.6 V and 0.3 V amplitudes.
///
/// At several volts (speeds of several rad/s) the same study shows the sharp
/// Stribeck drop (1 mrad/s) being crossed within microseconds after each reversal:
/// the error then reaches its 4th-order regime only below ~0.1 ms (see the note in
/// the integrator's docs); the user sets `simulation.step_s` for such runs.
fn command(t: f64) -> [f64; 2] {
    let tau = std::f64::consts::TAU;
    [0.6 * (tau * 0.5 * t).sin(), 0.3 * (tau * 1.0 * t).sin()]
}

/// The angles at every sample over 5 s with `n` steps per sample.
fn trajectory(model: FrictionModel, n: u32) -> Vec<[f64; 2]> {
    let h = SAMPLE_S / f64::from(n);
    let mut it = integrator(model, at_rest(0.0, 0.4), h);
    let samples = (5.0 / SAMPLE_S).round() as usize;
    let mut out = Vec::with_capacity(samples);
    for k in 0..samples {
        let t = k as f64 * SAMPLE_S;
        it.advance(command(t), t, n).unwrap();
        out.push([it.state()[Q], it.state()[Q + 1]]);
    }
    out
}

fn max_diff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| [(x[0] - y[0]).abs(), (x[1] - y[1]).abs()])
        .fold(0.0, f64::max)
}

/// Errors against a 64-steps-per-sample reference for 1..16 steps per sample.
fn study(model: FrictionModel) -> Vec<(u32, f64)> {
    let reference = trajectory(model, 64);
    [1, 2, 4, 8, 16]
        .iter()
        .map(|&n| (n, max_diff(&trajectory(model, n), &reference)))
        .collect()
}

/// The observed order between successive halvings.
fn orders(errs: &[(u32, f64)]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0].1 / w[1].1).log2()).collect()
}

#[test]
fn lugre_trajectory_converges_at_fourth_order() {
    let errs = study(FrictionModel::Lugre);
    let p = orders(&errs);
    eprintln!("LuGre: steps per 1 ms sample -> max angle error vs 64: {errs:?}, orders {p:.2?}");
    // Halving the step from 1/8 ms to 1/16 ms changes the trajectory by < 1e-9 rad.
    let d = max_diff(
        &trajectory(FrictionModel::Lugre, 8),
        &trajectory(FrictionModel::Lugre, 16),
    );
    assert!(
        d < 1e-9,
        "halving 0.125 ms changed the trajectory by {d:e} rad"
    );
    // The error falls at the method's order (4) once the step resolves the dynamics.
    for (k, order) in p.iter().enumerate() {
        assert!(
            (3.5..5.0).contains(order),
            "order {order:.2} between {} and {} steps",
            errs[k].0,
            errs[k + 1].0
        );
    }
}

#[test]
fn static_stick_slip_trajectory_converges_at_fourth_order() {
    let errs = study(FrictionModel::Static);
    let p = orders(&errs);
    eprintln!("static: steps per 1 ms sample -> max angle error vs 64: {errs:?}, orders {p:.2?}");
    // Located stick/slip events keep the order despite the discontinuous law.
    for (k, order) in p.iter().enumerate().skip(1) {
        assert!(
            (3.5..5.0).contains(order),
            "order {order:.2} between {} and {} steps",
            errs[k].0,
            errs[k + 1].0
        );
    }
    assert!(errs[3].1 < 1e-8, "1/8 ms error {:e}", errs[3].1);
}
