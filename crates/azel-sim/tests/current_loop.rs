//! The current loop in the integrator: the drive torque follows a held torque
//! command `T_c` through the first-order lag `T' = w_c (T_c - T)`, so from rest
//! (`T(0) = 0`) a step gives `T(t) = T_c (1 - e^{-w_c t})`. On a rigid axis with
//! no friction and no coupling (the elevation at rest at `theta = 0`, so eq. (2)
//! reduces to `J psi'' = T`), integrating twice gives the closed forms
//!
//! ```text
//! v(t) = (T_c / J) (t - (1 - e^{-w_c t}) / w_c)
//! q(t) = (T_c / J) (t^2 / 2 - t / w_c + (1 - e^{-w_c t}) / w_c^2)
//! ```
//!
//! The integrator evaluates the lag analytically and takes exponentially fitted
//! stage torques, which make the RK4 weights integrate the transient exactly: the
//! simulated torque, rate and angle match these closed forms to rounding for any
//! `w_c h` (here from 0.3 to 16), and the step response of the stick/slip axis
//! still holds the breakaway exactly.
//!
//! With several command changes (a command held per 1 ms sample, each starting
//! from the torque reached), the same exactness holds piecewise; and an ideal
//! current loop is the commanded torque at once.

mod common;

use azel_plant::{BaseMotion, FrictionModel, PlatformParams};
use azel_sim::plant_model::{Q, V};
use common::*;

fn platform(bandwidth_hz: Option<f64>, friction: FrictionModel) -> PlatformParams {
    let mut p = PlatformParams::paper(friction);
    p.azimuth.actuator.current_loop_bandwidth_hz = bandwidth_hz;
    p.elevation.actuator.current_loop_bandwidth_hz = bandwidth_hz;
    p
}

#[test]
fn torque_step_response_is_the_first_order_lag_exactly() {
    let u = 0.5;
    for (f_c, h) in [(100.0, 5e-4), (1000.0, 5e-4), (5000.0, 5e-4), (300.0, 1e-4)] {
        let p = platform(Some(f_c), FrictionModel::None);
        let tc = p.azimuth.drive.torque_nm(u);
        let j = p.inertia.azimuth_kg_m2(0.0);
        let w = std::f64::consts::TAU * f_c;
        let mut it = integrator_with(p, BaseMotion::None, at_rest(0.0, 0.0), h);
        let mut worst = [0.0f64; 3];
        // One call per step on the grid t_k = k h.
        for k in 1..=200u32 {
            it.advance_steps([u, 0.0], 0.0, k, k).unwrap();
            let t = f64::from(k) * h;
            let e = (-w * t).exp_m1(); // e^{-w t} - 1
            let torque = -tc * e;
            let v = tc / j * (t + e / w);
            let q = tc / j * (0.5 * t * t - t / w - e / (w * w));
            let y = it.state();
            worst[0] = worst[0].max((it.drive_torque_nm()[0] - torque).abs() / tc);
            worst[1] = worst[1].max((y[V] - v).abs() / (tc / j * t));
            worst[2] = worst[2].max((y[Q] - q).abs() / (tc / j * 0.5 * t * t));
            assert_eq!(it.drive_torque_nm()[1], 0.0);
        }
        eprintln!(
            "f_c = {f_c} Hz, h = {h} s (w_c h = {:.2}): relative errors torque {:.1e}, rate {:.1e}, angle {:.1e}",
            w * h,
            worst[0],
            worst[1],
            worst[2]
        );
        assert!(worst[0] < 1e-12, "torque {:e}", worst[0]);
        assert!(worst[1] < 1e-12, "rate {:e}", worst[1]);
        assert!(worst[2] < 1e-12, "angle {:e}", worst[2]);
    }
}

/// Commands changing every sample: the torque is the lag's piecewise solution
/// `T_{k+1} = T_c,k + (T_k - T_c,k) e^{-w_c T}`, and the rate its exact integral
/// `v_{k+1} = v_k + (T_c,k T + (T_k - T_c,k)(1 - e^{-w_c T}) / w_c) / J`.
#[test]
fn piecewise_commands_follow_the_lag_recursion() {
    let (f_c, h, period) = (800.0, 2.5e-4, 1e-3);
    let p = platform(Some(f_c), FrictionModel::None);
    let drive = p.azimuth.drive;
    let j = p.inertia.azimuth_kg_m2(0.0);
    let w = std::f64::consts::TAU * f_c;
    let mut it = integrator_with(p, BaseMotion::None, at_rest(0.0, 0.0), h);
    let (mut torque, mut v) = (0.0, 0.0);
    let mut worst = 0.0f64;
    for k in 0..300 {
        let t = f64::from(k) * period;
        let u = 0.4 * (37.0 * t).sin() + 0.1 * (-1f64).powi(k);
        it.advance([u, 0.0], t, 4).unwrap();
        let tc = drive.torque_nm(u);
        let decay = (-w * period).exp_m1();
        v += (tc * period - (torque - tc) * decay / w) / j;
        torque = tc + (torque - tc) * (1.0 + decay);
        worst = worst.max((it.state()[V] - v).abs());
        assert!((it.drive_torque_nm()[0] - torque).abs() < 1e-12 * drive.torque_nm(1.0));
    }
    eprintln!("piecewise commands: max |v - exact| = {worst:.2e} rad/s");
    assert!(worst < 1e-13, "{worst:e}");
}

/// A stuck axis breaks away when the lagged torque reaches `F_s+`, at
/// `t* = -ln(1 - F_s+ / T_c) / w_c` (stuck exactly at rest before, moving
/// after); an ideal current loop applies the commanded torque at once.
#[test]
fn breakaway_waits_for_the_lagged_torque() {
    let f_c = 50.0;
    let p = platform(Some(f_c), FrictionModel::Static);
    let fs = p.azimuth.friction.positive.static_nm;
    // A command whose torque is twice the breakaway torque.
    let u = 2.0 * fs / p.azimuth.drive.torque_nm(1.0);
    let tc = p.azimuth.drive.torque_nm(u);
    let w = std::f64::consts::TAU * f_c;
    let t_star = -(1.0 - fs / tc).ln() / w;
    let h = 5e-4;
    let mut it = integrator_with(p, BaseMotion::None, at_rest(0.0, 0.0), h);
    let mut t_break = None;
    for k in 1..=100u32 {
        it.advance_steps([u, 0.0], 0.0, k, k).unwrap();
        let t = f64::from(k) * h;
        if t_break.is_none() {
            if it.state()[V] > 0.0 {
                t_break = Some(t);
            } else {
                assert_eq!(it.state()[V], 0.0, "moved backwards at {t}");
                assert!(t < t_star, "still stuck at {t} after t* = {t_star}");
            }
        }
    }
    let t_break = t_break.expect("the axis breaks away");
    assert!(
        t_break >= t_star && t_break - t_star < h,
        "released in the step ending at {t_break}, t* = {t_star}"
    );
    assert!(it.stats().events >= 1);
    let ideal = platform(None, FrictionModel::None);
    let mut it = integrator_with(ideal, BaseMotion::None, at_rest(0.0, 0.0), h);
    it.advance([u, 0.0], 0.0, 1).unwrap();
    assert_eq!(it.drive_torque_nm()[0], tc);
}
