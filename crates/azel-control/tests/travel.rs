//! Soft travel limits in the closed loop, against what they must do by definition.
//!
//! - Position mode: a setpoint beyond the soft band is clamped to the band's edge,
//!   so the loop must behave exactly as if it had been given the edge (identical
//!   commands, sample by sample) and, on the frictionless test plant with integral
//!   action, settle there.
//! - Inertial mode: a base turning the axis outward at `w_b` makes the
//!   stabilization drive the axis at `-w_b` relative to the base, towards its
//!   end. Past the edge `hi` the rate setpoint becomes `-k (q - hi)`; the inertial
//!   loop tracks it, `q_dot + w_b = -k (q - hi)`, whose equilibrium is
//!   `q = hi - w_b / k` (for `w_b < 0`, beyond `hi` by `|w_b| / k`).

mod common;

use azel_control::{Measurements, PlatformController, Setpoint, TravelLimit};
use common::*;

const T: f64 = 1e-3;

fn limit() -> TravelLimit<f64> {
    TravelLimit {
        min_rad: -0.2,
        max_rad: 0.3,
        margin_rad: 0.05,
        return_gain_per_s: 2.0,
    }
}

fn meas(p: &[Axis; 2], base_rate: f64) -> Measurements<f64> {
    Measurements {
        encoder_rad: [p[0].q, p[1].q],
        tach_rad_s: [p[0].qd, p[1].qd],
        gyro_rad_s: [p[0].qd + base_rate, p[1].qd + base_rate],
    }
}

#[test]
fn a_position_setpoint_past_the_travel_acts_as_the_band_edge() {
    let mut limited = PlatformController::new(platform_config(true))
        .unwrap()
        .with_travel_limits([Some(limit()), Some(limit())])
        .unwrap();
    let mut plain = PlatformController::new(platform_config(true)).unwrap();
    let (lo, hi) = limit().band();
    let (mut a, mut b) = ([Axis::new(); 2], [Axis::new(); 2]);
    for _ in 0..20_000 {
        let ua = limited.step(&meas(&a, 0.0), &Setpoint::Position([1.0, -1.0]));
        let ub = plain.step(&meas(&b, 0.0), &Setpoint::Position([hi, lo]));
        assert_eq!(ua, ub);
        for i in 0..2 {
            a[i].advance(ua[i], T, 4);
            b[i].advance(ub[i], T, 4);
        }
    }
    assert!((a[0].q - hi).abs() < 1e-4, "azimuth at {}", a[0].q);
    assert!((a[1].q - lo).abs() < 1e-4, "elevation at {}", a[1].q);
}

#[test]
fn inertial_mode_holds_the_axis_near_the_travel_edge() {
    let l = limit();
    let mut c = PlatformController::new(platform_config(true))
        .unwrap()
        .with_travel_limits([Some(l), Some(l)])
        .unwrap();
    // The base turns at -0.05 rad/s: stabilizing, the axes run up at +0.05 rad/s.
    let w_b = -0.05;
    let mut p = [Axis::new(); 2];
    for _ in 0..60_000 {
        let u = c.step(&meas(&p, w_b), &Setpoint::InertialRate([0.0, 0.0]));
        for i in 0..2 {
            p[i].advance(u[i], T, 4);
        }
    }
    let hi = l.max_rad - l.margin_rad;
    let want = hi - w_b / l.return_gain_per_s;
    for (i, axis) in p.iter().enumerate() {
        assert!(
            (axis.q - want).abs() < 1e-3 * (want - hi),
            "axis {i}: q = {}, want {want} (hi = {hi})",
            axis.q
        );
        assert!(axis.q < l.max_rad, "inside the mechanical travel");
    }
    // Without the limit the axes run away.
    let mut c = PlatformController::new(platform_config(true)).unwrap();
    let mut p = [Axis::new(); 2];
    for _ in 0..60_000 {
        let u = c.step(&meas(&p, w_b), &Setpoint::InertialRate([0.0, 0.0]));
        for i in 0..2 {
            p[i].advance(u[i], T, 4);
        }
    }
    assert!(p[0].q > 2.5, "unlimited: q = {}", p[0].q);
}

#[test]
fn bad_travel_limits_are_located() {
    let mut l = limit();
    l.margin_rad = -0.1;
    let e = PlatformController::new(platform_config(true))
        .unwrap()
        .with_travel_limits([None, Some(l)])
        .unwrap_err();
    assert_eq!(
        (e.group, e.axis, e.parameter),
        ("travel", Some(1), "margin_rad")
    );
}
