//! The static asymmetric Stribeck law (3) with exact stick/slip:
//! - under a constant command the axis reaches the speed where drive torque balances
//!   friction; far beyond the Stribeck speed `R K_tau u = F_c + F_v v`, so
//!   `v = (R K_tau u - F_c) / F_v`, on each side of each axis (asymmetric values);
//! - at rest, a net torque within the breakaway torque of the side it pushes
//!   (`F_s+` or `F_s-`) is held exactly by friction; beyond it the axis breaks away.

mod common;

use azel_plant::{AXIS_NAMES, FrictionModel, PlatformParams};
use azel_sim::plant_model::{AxisMode, Q, V};
use azel_testing::assert_rel;
use common::*;

const H: f64 = 5e-4;

#[test]
fn steady_speed_under_constant_voltage_is_drive_minus_coulomb_over_viscous() {
    let p = PlatformParams::paper(FrictionModel::Static);
    for axis in 0..2 {
        let ax = p.axes()[axis];
        for (u, side) in [(2.0, &ax.friction.positive), (-2.0, &ax.friction.negative)] {
            let mut cmd = [0.0; 2];
            cmd[axis] = u;
            let mut it = integrator(FrictionModel::Static, at_rest(0.0, 0.0), H);
            run_constant(&mut it, cmd, 20.0, H);
            let torque = ax.drive.axis_torque_per_volt() * u.abs();
            let expected = u.signum() * (torque - side.coulomb_nm) / side.viscous_nm_s_per_rad;
            assert_rel(
                &format!("{} steady speed at {u} V", AXIS_NAMES[axis]),
                it.state()[V + axis],
                expected,
                1e-6,
            );
            // The other axis was never pushed: it stays stuck where it was.
            assert_eq!(it.state()[Q + 1 - axis], 0.0);
        }
    }
}

/// Runs 5 s with a constant command giving net torque `fraction * F_s` of the side
/// `direction` on `axis`; returns the final angle.
fn hold_test(axis: usize, direction: f64, fraction: f64) -> (f64, AxisMode) {
    let p = PlatformParams::paper(FrictionModel::Static);
    let ax = p.axes()[axis];
    let fs = ax.friction.side(direction).static_nm;
    let mut cmd = [0.0; 2];
    cmd[axis] = direction * fraction * fs / ax.drive.axis_torque_per_volt();
    let mut it = integrator(FrictionModel::Static, at_rest(0.0, 0.3), H);
    run_constant(&mut it, cmd, 5.0, H);
    let q = if axis == 0 {
        it.state()[Q]
    } else {
        it.state()[Q + 1] - 0.3
    };
    (q, it.modes()[axis])
}

#[test]
fn stiction_holds_just_below_breakaway_and_releases_just_above_on_both_sides() {
    for (axis, name) in AXIS_NAMES.iter().enumerate() {
        for direction in [1.0, -1.0] {
            let (q, mode) = hold_test(axis, direction, 0.999);
            assert!(
                q.abs() < 1e-9,
                "{} pushed {direction}: moved {q:e} rad below breakaway",
                name
            );
            assert_eq!(mode, AxisMode::Stuck);
            let (q, mode) = hold_test(axis, direction, 1.001);
            assert!(
                direction * q > 1e-3,
                "{} pushed {direction}: did not break away above F_s (moved {q:e} rad)",
                name
            );
            assert_eq!(mode, AxisMode::Sliding { direction });
        }
    }
}

/// The asymmetry matters: a push of F_s+ < |tau| < F_s- breaks away positively but
/// is held negatively (azimuth: F_s+ = 6, F_s- = 52 N m).
#[test]
fn breakaway_torque_is_that_of_the_side_pushed() {
    let p = PlatformParams::paper(FrictionModel::Static);
    let kt = p.azimuth.drive.axis_torque_per_volt();
    let u = 20.0 / kt;
    for (sign, moves) in [(1.0, true), (-1.0, false)] {
        let mut it = integrator(FrictionModel::Static, at_rest(0.0, 0.0), H);
        run_constant(&mut it, [sign * u, 0.0], 2.0, H);
        assert_eq!(
            it.state()[Q].abs() > 1e-3,
            moves,
            "push {sign}: psi = {}",
            it.state()[Q]
        );
    }
}

/// An axis that decelerates to zero under a torque within the breakaway band sticks
/// exactly (velocity zero, position frozen) — the stick side of stick/slip.
#[test]
fn a_coasting_axis_sticks_when_it_stops() {
    let mut it = integrator(FrictionModel::Static, moving(0.0, 0.0, 0.2, -0.1), H);
    run_constant(&mut it, [0.0, 0.0], 1.0, H);
    assert_eq!(it.modes(), &[AxisMode::Stuck, AxisMode::Stuck]);
    let frozen = *it.state();
    run_constant(&mut it, [0.0, 0.0], 1.0, H);
    assert_eq!(it.state()[Q], frozen[Q]);
    assert_eq!(it.state()[Q + 1], frozen[Q + 1]);
    assert_eq!(it.state()[V], 0.0);
    assert!(it.stats().events >= 2);
}

/// A command that breaks a stuck axis loose takes effect `d` into a step: the
/// breakaway is at the change itself (the breakaway function jumps there with
/// an ideal current loop), found by one trial step to the change. The run
/// equals the one that cuts the step at the change by hand, bit for bit, at a
/// few evaluations; the regula falsi on the jump bisected it to 1e-12 s, about
/// 120 evaluations.
#[test]
fn a_breakaway_at_the_command_change_is_taken_at_the_change() {
    let p = PlatformParams::paper(FrictionModel::Static);
    let per_volt = p.azimuth.drive.axis_torque_per_volt();
    let fs = p.azimuth.friction.positive.static_nm;
    let hold = [0.5 * fs / per_volt, 0.0];
    let kick = [2.0 * fs / per_volt, 0.0];
    let (h, d) = (1e-3, 1e-4);
    let mut inside = integrator(FrictionModel::Static, at_rest(0.0, 0.0), h);
    inside
        .advance_steps_switching([hold, kick], d, 0.0, 1, 1)
        .expect("steps");
    let mut cut = integrator(FrictionModel::Static, at_rest(0.0, 0.0), h);
    cut.advance_until(hold, d).expect("to the change");
    cut.advance_until(kick, h).expect("past it");
    assert_eq!(inside.time_s(), cut.time_s());
    assert_eq!(inside.state(), cut.state());
    assert_eq!(inside.modes(), cut.modes());
    assert!(matches!(inside.modes()[0], AxisMode::Sliding { direction } if direction > 0.0));
    assert!(inside.state()[V] > 0.0, "broke loose");
    let (a, b) = (inside.stats(), cut.stats());
    assert_eq!((a.events, b.events), (1, 1));
    assert!(
        a.derivative_evaluations <= 16,
        "{} evaluations (the cut run: {})",
        a.derivative_evaluations,
        b.derivative_evaluations
    );
}
