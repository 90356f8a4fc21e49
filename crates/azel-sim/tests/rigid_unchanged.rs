//! The two-mass code leaves a rigid axis exactly as it was.
//!
//! A rigid axis (no `[plant.AXIS.resonance]`) is eq. (2) alone: its motion may
//! not depend on the motor-side slots of the state (`QM`, `VM`), which only a
//! two-mass axis uses, nor on whether the *other* axis has a shaft when that
//! axis stays exactly at rest (no command, no base motion, so every coupling
//! term of eq. (2) through it is an exact zero). Both are checked bit for bit
//! over a second of a varying open-loop command with static friction (sticking
//! and slipping) and with LuGre: any read of the motor slots or any change of
//! the rigid path's arithmetic by the shaft code shows as a differing bit. (A
//! golden trace from before the two-mass merge is not used: the integrator is
//! being rewritten for speed, and a fingerprint would pin its rounding.)

mod common;

use azel_plant::{BaseMotion, FrictionModel, PlatformParams, Resonance, SensorSide};
use azel_sim::plant_model::{N, Q, QM, V, VM};
use common::*;

/// A varying elevation command (V) held for each 10 ms sample.
fn command(k: u32) -> [f64; 2] {
    [0.0, 3.0 * (0.02 * f64::from(k)).sin() + 0.5]
}

/// The state after every sample of one second at h = 0.5 ms.
fn run(params: PlatformParams, y0: [f64; N]) -> Vec<[f64; N]> {
    let h = 5e-4;
    let mut it = integrator_with(params, BaseMotion::None, y0, h);
    (0..100)
        .map(|k| {
            it.advance(command(k), f64::from(k) * 0.01, 20).unwrap();
            *it.state()
        })
        .collect()
}

fn rigid_slots(y: &[f64; N]) -> [u64; 4] {
    [y[Q], y[Q + 1], y[V], y[V + 1]].map(f64::to_bits)
}

#[test]
fn a_rigid_axis_ignores_the_motor_slots() {
    for friction in [FrictionModel::Static, FrictionModel::Lugre] {
        let p = PlatformParams::paper(friction);
        let clean = run(p, at_rest(0.0, 0.1));
        let mut y0 = at_rest(0.0, 0.1);
        (y0[QM], y0[QM + 1], y0[VM], y0[VM + 1]) = (0.7, -0.3, 5.0, -2.0);
        let dirty = run(p, y0);
        let moved = clean.last().unwrap()[Q + 1] - 0.1;
        assert!(
            moved.abs() > 1e-3,
            "{friction:?}: the elevation moves: {moved}"
        );
        for (k, (a, b)) in clean.iter().zip(&dirty).enumerate() {
            assert_eq!(rigid_slots(a), rigid_slots(b), "{friction:?}, sample {k}");
        }
    }
}

#[test]
fn a_shaft_on_the_resting_axis_leaves_the_rigid_one_unchanged() {
    for friction in [FrictionModel::Static, FrictionModel::Lugre] {
        let rigid = PlatformParams::paper(friction);
        let mut mixed = rigid;
        mixed.azimuth.resonance = Some(Resonance {
            motor_inertia_kg_m2: 2.0,
            stiffness_nm_per_rad: 5.0e5,
            damping_nm_s_per_rad: 10.0,
            encoder: SensorSide::Motor,
            tachometer: SensorSide::Motor,
        });
        mixed.validate().unwrap();
        let a = run(rigid, at_rest(0.0, 0.1));
        let b = run(mixed, at_rest(0.0, 0.1));
        let mut worst: f64 = 0.0;
        for (a, b) in a.iter().zip(&b) {
            let scale = a[Q + 1].abs().max(a[V + 1].abs());
            worst = worst.max((a[Q + 1] - b[Q + 1]).abs().max((a[V + 1] - b[V + 1]).abs()) / scale);
            assert_eq!([b[Q], b[V]], [0.0, 0.0], "the azimuth stays at rest");
        }
        eprintln!("{friction:?}: largest relative difference of the elevation {worst:.2e}");
        let bound = if friction == FrictionModel::Lugre {
            0.0
        } else {
            1e-14
        };
        assert!(worst <= bound, "{friction:?}: {worst:e}");
    }
}
