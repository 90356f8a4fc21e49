//! The two-mass axis (`azel_plant::resonance`) against the mechanics of two
//! inertias joined by a torsional spring:
//!
//! - with the motor side free, the relative coordinate `delta = q_m - q` of the
//!   undamped shaft oscillates at `w_r = sqrt(k (1/J_m + 1/J_l))` (the free mode);
//! - with the motor side held (static friction far above the shaft torque), the
//!   load oscillates at `w_a = sqrt(k / J_l)`, the anti-resonance of the
//!   motor-side response (its zeros are the load's locked-motor mode);
//! - undamped, frictionless and unforced, the energy
//!   `1/2 J_m q_m'^2 + 1/2 J_l q'^2 + 1/2 k delta^2` is an invariant, for a soft
//!   and for a stiff shaft (`w h = 30`: the integrator takes the torsion exactly);
//! - a shaft far stiffer than the step can resolve moves the axis as one rigid
//!   inertia `J_m + J_l`: `q = T t^2 / (2 (J_m + J_l))` within the twist `T/k`;
//! - with LuGre friction on the motor side and a sinusoidal drive, halving the
//!   step shrinks the error by the method's order (4, observed above 3).

mod common;

use azel_plant::{FrictionModel, PlatformParams, Resonance, SensorSide};
use azel_sim::plant_model::{N, Q, QM, V, VM};
use azel_testing::assert_rel;
use common::*;

/// Elevation inertia of the paper platform (`I_yy2`), kg m^2.
const J_L: f64 = 20.0;

fn shaft(j_m: f64, k: f64, c: f64) -> Resonance {
    Resonance {
        motor_inertia_kg_m2: j_m,
        stiffness_nm_per_rad: k,
        damping_nm_s_per_rad: c,
        encoder: SensorSide::Motor,
        tachometer: SensorSide::Motor,
    }
}

fn two_mass_elevation(friction: FrictionModel, r: Resonance) -> PlatformParams {
    let mut p = PlatformParams::paper(friction);
    p.elevation.resonance = Some(r);
    p.validate().unwrap();
    p
}

/// Crossing times of `x` through zero (linear interpolation between samples).
fn zero_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for j in 1..x.len() {
        if (x[j - 1] < 0.0) != (x[j] < 0.0) {
            let f = x[j - 1] / (x[j - 1] - x[j]);
            out.push(t[j - 1] + f * (t[j] - t[j - 1]));
        }
    }
    out
}

/// The mean period of a signal from its first and last zero crossings.
fn period(t: &[f64], x: &[f64]) -> f64 {
    let z = zero_crossings(t, x);
    assert!(z.len() >= 10, "only {} crossings", z.len());
    2.0 * (z[z.len() - 1] - z[0]) / (z.len() - 1) as f64
}

/// Samples `what(y)` after each of `steps` plant steps.
fn sample(
    it: &mut azel_sim::integrator::Integrator,
    command_v: [f64; 2],
    steps: u32,
    what: impl Fn(&[f64; N]) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let (mut t, mut x) = (vec![0.0], vec![what(it.state())]);
    for _ in 0..steps {
        it.advance(command_v, it.time_s(), 1).unwrap();
        t.push(it.time_s());
        x.push(what(it.state()));
    }
    (t, x)
}

#[test]
fn free_mode_oscillates_at_the_resonance_frequency() {
    let (j_m, k) = (4.0, 2.0e5);
    let w_r = (k * (1.0 / j_m + 1.0 / J_L)).sqrt();
    let h = 5e-4;
    let mut y0 = at_rest(0.0, 0.0);
    y0[QM + 1] = 1e-3; // an initial twist
    let p = two_mass_elevation(FrictionModel::None, shaft(j_m, k, 0.0));
    let mut it = integrator_with(p, azel_plant::BaseMotion::None, y0, h);
    let (t, d) = sample(&mut it, [0.0; 2], 4000, |y| y[QM + 1] - y[Q + 1]);
    let w = 2.0 * std::f64::consts::PI / period(&t, &d);
    assert_rel("free mode (rad/s)", w, w_r, 0.01);
    // Far better than the 1 % asked: the torsion is integrated exactly.
    assert_rel("free mode (rad/s), tight", w, w_r, 1e-4);
}

#[test]
fn held_motor_gives_the_anti_resonance_frequency() {
    let (j_m, k) = (4.0, 2.0e5);
    let w_a = (k / J_L).sqrt();
    let h = 5e-4;
    let mut p = two_mass_elevation(FrictionModel::Static, shaft(j_m, k, 0.0));
    // A breakaway far above the shaft torque (k * 1 mrad = 200 N m): the motor stays stuck.
    for s in [
        &mut p.elevation.friction.positive,
        &mut p.elevation.friction.negative,
    ] {
        s.static_nm = 1.0e6;
        s.coulomb_nm = 1.0e6;
    }
    let mut y0 = at_rest(0.0, 0.0);
    y0[V + 1] = 0.1; // the load swings; the motor side is at rest
    let mut it = integrator_with(p, azel_plant::BaseMotion::None, y0, h);
    let (t, q) = sample(&mut it, [0.0; 2], 4000, |y| y[Q + 1]);
    assert_eq!(it.modes()[1], azel_sim::plant_model::AxisMode::Stuck);
    assert_eq!(it.state()[VM + 1], 0.0);
    let w = 2.0 * std::f64::consts::PI / period(&t, &q);
    assert_rel("anti-resonance (rad/s)", w, w_a, 0.01);
    assert_rel("anti-resonance (rad/s), tight", w, w_a, 1e-4);
}

fn energy(y: &[f64; N], j_m: f64, k: f64) -> f64 {
    let d = y[QM + 1] - y[Q + 1];
    0.5 * j_m * y[VM + 1].powi(2) + 0.5 * J_L * y[V + 1].powi(2) + 0.5 * k * d * d
}

#[test]
fn undamped_shaft_conserves_energy_soft_and_stiff() {
    let h = 5e-4;
    // w h = 0.12 and w h = 30 (a 9.5 kHz mode at a 0.5 ms step).
    for (j_m, k) in [(4.0, 2.0e5), (0.5, 1.7e9)] {
        let p = two_mass_elevation(FrictionModel::None, shaft(j_m, k, 0.0));
        let mut y0 = at_rest(0.0, 0.3);
        y0[QM + 1] = 0.3 + 2e-4;
        y0[VM + 1] = 0.5;
        y0[V + 1] = -0.1;
        let e0 = energy(&y0, j_m, k);
        let mut it = integrator_with(p, azel_plant::BaseMotion::None, y0, h);
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            it.advance([0.0; 2], it.time_s(), 20).unwrap();
            worst = worst.max((energy(it.state(), j_m, k) - e0).abs() / e0);
        }
        assert!(worst < 1e-10, "k = {k}: energy drift {worst:e}");
    }
}

#[test]
fn stiff_shaft_moves_as_one_rigid_inertia() {
    let (j_m, k) = (2.0, 1.0e10); // w = 7.2e4 rad/s: w h = 36 at h = 0.5 ms
    let h = 5e-4;
    let p = two_mass_elevation(FrictionModel::None, shaft(j_m, k, 0.0));
    let torque = p.elevation.drive.torque_nm(1.0);
    let mut it = integrator_with(p, azel_plant::BaseMotion::None, at_rest(0.0, 0.0), h);
    let jt = j_m + J_L;
    // The twist under the acceleration: T J_l / (k J_t), oscillating about it.
    let twist = torque * J_L / (k * jt);
    for _ in 0..200 {
        it.advance([0.0, 1.0], it.time_s(), 10).unwrap();
        let t = it.time_s();
        let want = torque * t * t / (2.0 * jt);
        let q = it.state()[Q + 1];
        assert!(
            (q - want).abs() <= 2.0 * twist + 1e-12 * want,
            "t = {t}: q = {q}, rigid {want}, twist {twist:e}"
        );
    }
}

#[test]
fn lugre_two_mass_converges_with_the_method_order() {
    let p = two_mass_elevation(FrictionModel::Lugre, shaft(4.0, 2.0e5, 30.0));
    let run = |h: f64| {
        let mut it = integrator_with(p, azel_plant::BaseMotion::None, at_rest(0.0, 0.0), h);
        let per_sample = (1e-3 / h).round() as u32;
        for k in 0..400 {
            let t = k as f64 * 1e-3;
            let u = 2.0 * (2.0 * std::f64::consts::PI * 3.0 * t).sin();
            it.advance([0.0, u], t, per_sample).unwrap();
        }
        *it.state()
    };
    let hs = [2.5e-4, 1.25e-4, 6.25e-5, 1.5625e-5];
    let y: Vec<[f64; N]> = hs.iter().map(|&h| run(h)).collect();
    let err = |a: &[f64; N]| {
        (a[Q + 1] - y[3][Q + 1])
            .abs()
            .max((a[QM + 1] - y[3][QM + 1]).abs())
    };
    let (e0, e1, e2) = (err(&y[0]), err(&y[1]), err(&y[2]));
    assert!(y[3][Q + 1].abs() > 1e-3, "the axis moves: {}", y[3][Q + 1]);
    let order1 = (e0 / e1).log2();
    let order2 = (e1 / e2).log2();
    assert!(
        order1 > 3.0 && order2 > 3.0,
        "errors {e0:e} {e1:e} {e2:e}: orders {order1} {order2}"
    );
}
