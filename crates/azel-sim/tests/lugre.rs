//! The asymmetric LuGre law (16) with positive `g` (NOTES.md), through the whole
//! plant and integrator:
//! - at a constant sliding speed the bristle state settles at `z = g(v) sgn(v)/sigma_0`
//!   and friction equals the Stribeck curve `g(v) sgn(v) + F_v v`; so under a
//!   constant command the steady speed satisfies `R K_tau u = g(v) sgn(v) + F_v v`;
//! - under a constant torque below the Coulomb level the axis comes to rest in
//!   presliding, held by the bristle spring alone: `sigma_0 z = tau`.

mod common;

use azel_plant::friction::lugre;
use azel_plant::{AXIS_NAMES, FrictionModel, PlatformParams};
use azel_sim::plant_model::{Q, V, Z};
use azel_testing::assert_rel;
use common::*;

const H: f64 = 5e-4;

#[test]
fn steady_sliding_friction_is_the_stribeck_curve_over_a_speed_sweep() {
    let p = PlatformParams::paper(FrictionModel::Lugre);
    for axis in 0..2 {
        let ax = p.axes()[axis];
        for sign in [1.0, -1.0] {
            let side = ax.friction.side(sign);
            // Target speeds from 10 mrad/s (the Stribeck region's tail; below ~6 mrad/s the
            // curve's slope is negative and sliding there is unstable) to 5 rad/s.
            for v_target in [0.01, 0.02, 0.1, 0.5, 5.0] {
                let v = sign * v_target;
                let torque = lugre::steady_state_torque_nm(&ax.friction, v);
                let mut cmd = [0.0; 2];
                cmd[axis] = torque / ax.drive.axis_torque_per_volt();
                // Start 50 % too fast with relaxed bristles: below the breakaway level
                // (the slow speeds here) an axis at rest would stay in presliding.
                let mut y0 = at_rest(0.0, 0.0);
                y0[V + axis] = 1.5 * v;
                let mut it = integrator(FrictionModel::Lugre, y0, H);
                // Settle for 40 mechanical time constants J/F_v.
                let tau = p.inertia.max_kg_m2()[axis] / side.viscous_nm_s_per_rad;
                run_constant(&mut it, cmd, (40.0 * tau).ceil(), H);
                let y = it.state();
                let name = format!("{} at {v} rad/s", AXIS_NAMES[axis]);
                assert_rel(&format!("{name}: speed"), y[V + axis], v, 1e-6);
                let friction = it.model().friction_torque_nm(
                    y,
                    it.modes(),
                    it.model().drive_torque_nm(cmd),
                    it.base_state(),
                )[axis];
                let curve = sign * side.stribeck_nm(v_target) + side.viscous_nm_s_per_rad * v;
                assert_rel(
                    &format!("{name}: friction vs Stribeck curve"),
                    friction,
                    curve,
                    1e-6,
                );
                assert_rel(
                    &format!("{name}: bristle deflection"),
                    y[Z + axis],
                    lugre::steady_state_deflection_rad(&ax.friction, v),
                    1e-6,
                );
            }
        }
    }
}

#[test]
fn below_coulomb_the_axis_rests_in_presliding_with_z_equal_tau_over_sigma0() {
    let p = PlatformParams::paper(FrictionModel::Lugre);
    for axis in 0..2 {
        let ax = p.axes()[axis];
        for sign in [1.0, -1.0] {
            let tau = sign * 0.5 * ax.friction.side(sign).coulomb_nm;
            let mut cmd = [0.0; 2];
            cmd[axis] = tau / ax.drive.axis_torque_per_volt();
            let mut it = integrator(FrictionModel::Lugre, at_rest(0.0, 0.0), H);
            run_constant(&mut it, cmd, 5.0, H);
            let y = it.state();
            let name = format!("{} under {tau} N m", AXIS_NAMES[axis]);
            assert!(
                y[V + axis].abs() < 1e-12,
                "{name}: still moving at {}",
                y[V + axis]
            );
            assert_rel(
                &format!("{name}: z"),
                y[Z + axis],
                tau / ax.friction.lugre.sigma0_nm_per_rad,
                1e-6,
            );
            // The displacement is the presliding deflection, microradians, not sliding.
            assert!(y[Q + axis].abs() < 2.0 * (tau / ax.friction.lugre.sigma0_nm_per_rad).abs());
        }
    }
}

/// A torque step between the Coulomb and the breakaway level (here 0.9 F_s, above
/// F_c). The static law would hold the axis; LuGre does not have a hard breakaway:
/// while the bristles deflect, the axis creeps with a presliding velocity, and at
/// that velocity `g(v)` already falls below the applied torque with the sharp
/// Stribeck drop of the default parameters (Stribeck speed 1 mrad/s). The bristles
/// cannot hold it and the axis breaks loose into sliding, at a torque below `F_s`.
/// This is the known behaviour of LuGre with a sharp Stribeck drop (the breakaway
/// force depends on the rate of force application, Canudas de Wit et al. 1995).
/// With a slow Stribeck drop (B small) the same step stays in presliding.
#[test]
fn a_step_just_below_breakaway_breaks_loose_through_the_bristles_with_a_sharp_stribeck_drop() {
    let torque_fraction = 0.9;
    let run = |b: f64| {
        let mut p = PlatformParams::paper(FrictionModel::Lugre);
        p.elevation.friction.positive.stribeck_s_per_rad = b;
        let side = p.elevation.friction.positive;
        let cmd = [
            0.0,
            torque_fraction * side.static_nm / p.elevation.drive.axis_torque_per_volt(),
        ];
        let mut it = integrator_with(p, Default::default(), at_rest(0.0, 0.0), H);
        let mut peak_speed: f64 = 0.0;
        for k in 0..4000 {
            it.advance(cmd, k as f64 * H, 1).unwrap();
            peak_speed = peak_speed.max(it.state()[V + 1]);
        }
        (it.state()[Q + 1], peak_speed, side, it.state()[V + 1])
    };
    // Sharp drop: breaks loose and slides (moves far beyond any presliding deflection).
    let (q, _, _, v_end) = run(1000.0);
    eprintln!("B = 1000: moved {q:e} rad, final speed {v_end:e} rad/s");
    assert!(
        v_end > 0.1,
        "with B = 1000 s/rad the axis should still slide, v = {v_end}"
    );
    assert!(
        q > 1e-2,
        "with B = 1000 s/rad the axis should slide, moved {q:e} rad"
    );
    // Gentle drop (Stribeck speed 1 rad/s): g stays above the torque during the
    // presliding creep, so the bristles hold it.
    // Most of the presliding motion is plastic: with z near g/sigma_0 the bristle
    // rate is only (1 - sigma_0 z / g) of the velocity, so the axis creeps several
    // times the elastic deflection before it comes to rest (LuGre's presliding drift).
    let (q, peak, side, v_end) = run(1.0);
    eprintln!("B = 1: moved {q:e} rad, peak speed {peak:e}, final speed {v_end:e} rad/s");
    assert!(side.stribeck_nm(peak) > torque_fraction * side.static_nm);
    assert!(
        v_end.abs() < 1e-6,
        "with B = 1 s/rad the axis should come to rest, v = {v_end:e}"
    );
    assert!(
        q < 1e-3,
        "with B = 1 s/rad the axis should stay in presliding, moved {q:e} rad"
    );
}
