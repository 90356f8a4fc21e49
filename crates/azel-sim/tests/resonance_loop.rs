//! The closed loop with a structural mode and the loop filters, simulated,
//! against the design's sampled model of the same loop
//! (`azel_design::loops::rate_loops_filtered`): with friction off and no
//! saturation the cascade is linear, so the simulated elevation rate after a
//! step of the rate setpoint, sampled at `t_k`, must follow the recursion of the
//! design's discrete closed loop (two-mass plant held by the delayed ZOH, the
//! biquads in direct form II transposed, forward-Euler PIs).
//!
//! The two are independent: the simulator integrates the two-mass axis by
//! ETDRK4 (the torsion exactly, the rest explicitly) and the gyro by its
//! first-order hold, and runs `azel-control`'s filters and PIs; the design takes
//! matrix exponentials. The gyro's first-order hold is no longer exact when the
//! load rings, so the two agree to the integrator's accuracy, which shrinks
//! with the step (checked: a smaller step, a smaller mismatch; measured
//! 3.4e-4 of the step at h = T/4 and 9.8e-5 at h = T/8).
//!
//! The position loop likewise: the fine PID (its ellipse larger than the move,
//! so it runs from the first sample) on the encoder at the motor, the
//! tachometer's rate as its derivative, a notch on the command, around the
//! same two-mass elevation axis: the simulated load angle after a setpoint
//! step against `azel_design::loops::position_filtered`. No gyro is in this
//! loop and, with friction off, the plant between samples is linear with a
//! held command, which ETDRK4 integrates exactly (the shaft by its exact
//! update, the rest with a zero remainder), so the two agree to rounding at any
//! step (measured 6e-15 of the step at h = T/4 and T/8).

use azel_control::{FilterKind, InertialLaw, KiSchedule};
use azel_design::loops::{RatePlant, position_filtered, rate_loops_filtered};
use azel_plant::{FrictionModel, Resonance, SensorSide};
use azel_scenario::{ControlMode, builtin, resolve};
use azel_sim::run::simulate_with;
use azel_sim::setup::{Commands, Profile};

const SAMPLES: usize = 300;

/// The built-in `name`, frictionless and without base motion, with the
/// two-mass elevation (encoder on the motor, tachometer on `tach`), at step
/// `step_s`, every sample traced, [`SAMPLES`] long.
fn two_mass(name: &str, step_s: f64, tach: SensorSide) -> azel_scenario::Scenario {
    let mut s = builtin(name).unwrap().load().unwrap();
    s.plant.friction_model = FrictionModel::None;
    s.base_motion = azel_plant::BaseMotion::None;
    s.plant.elevation.resonance = Some(Resonance {
        motor_inertia_kg_m2: 4.0,
        stiffness_nm_per_rad: 2.0e6,
        damping_nm_s_per_rad: 20.0,
        encoder: SensorSide::Motor,
        tachometer: tach,
    });
    s.simulation.step_s = step_s;
    s.simulation.trace_rate_hz = 1000.0;
    s.duration_s = SAMPLES as f64 * 1e-3;
    s
}

fn mismatch(step_s: f64, tach: SensorSide) -> f64 {
    let mut s = two_mass("fig10-inertial-lugre", step_s, tach);
    let r = s.plant.elevation.resonance.unwrap();
    let c = s.control.as_mut().unwrap();
    c.mode = ControlMode::Inertial;
    c.filters.elevation.command.push(FilterKind::Notch {
        centre_hz: 50.0,
        depth_db: 20.0,
        width_hz: 20.0,
    });
    c.filters.elevation.gyro.push(FilterKind::LowPass {
        cutoff_hz: 120.0,
        damping: 0.7,
    });
    let timing = azel_scenario::resolve::timing(&s).unwrap();
    let mut spec = resolve(&s).unwrap().spec;
    let Commands::ClosedLoop(cl) = &mut spec.commands else {
        unreachable!()
    };
    let InertialLaw::Cascade(g) = &mut cl.config.inertial else {
        unreachable!()
    };
    let g = &mut g[1];
    let (okp, oki) = (g.outer_kp_small, g.outer_ki_large_per_s);
    g.outer_kp_large = okp;
    g.outer_ki_schedule = KiSchedule::from_points(&[(0.0, oki)]).unwrap();
    g.rate_limit_rad_s = 1e6;
    let (ikp, iki) = (g.inner_kp_v_s_per_rad, g.inner_ki_v_per_rad);
    let step = 1e-3;
    cl.inertial.azimuth = Profile::Constant { value: 0.0 };
    cl.inertial.elevation = Profile::Constant { value: step };
    let filters = cl.config.filters;
    let mut src = azel_sim::closed_loop::ClosedLoop::new(cl).unwrap();
    let out = simulate_with(&spec, &mut src).unwrap();

    let sim = out.trace.column("el_rate_rad_s").unwrap();
    let p = &s.plant.elevation;
    let plant = RatePlant::two_mass(
        p.drive.axis_torque_per_volt(),
        [r.motor_inertia_kg_m2, s.plant.inertia.iyy2_kg_m2],
        0.0,
        [r.stiffness_nm_per_rad, r.damping_nm_s_per_rad],
        tach == SensorSide::Motor,
    );
    let model = rate_loops_filtered(
        &plant,
        &s.sensors.gyro,
        [ikp, iki],
        Some([okp, oki]),
        [&filters.command[1], &filters.gyro[1]],
        timing,
    )
    .unwrap();
    assert!(
        model.pole_radius() < 1.0,
        "a stable loop: {}",
        model.pole_radius()
    );
    let want = model.step_response(SAMPLES);
    assert!(want.iter().any(|y| y.abs() > 0.5), "the response moves");
    sim.iter()
        .zip(&want)
        .map(|(a, b)| (a - step * b).abs() / step)
        .fold(0.0, f64::max)
}

#[test]
fn cascade_with_mode_and_filters_matches_the_design_model() {
    // The tachometer on the motor (collocated): with it on the load the same
    // gains are unstable (non-collocated rate loop), which the design reports.
    {
        let tach = SensorSide::Motor;
        let coarse = mismatch(2.5e-4, tach);
        let fine = mismatch(1.25e-4, tach);
        eprintln!(
            "tach on {tach:?}: max |sim - model| / step = {coarse:.2e} (h = T/4), {fine:.2e} (h = T/8)"
        );
        assert!(fine < 2e-4, "tach on {tach:?}: {fine:.3e}");
        assert!(
            fine < coarse,
            "converges to the model: {coarse:.3e} -> {fine:.3e}"
        );
    }
}

fn position_mismatch(step_s: f64) -> f64 {
    let mut s = two_mass("fig8-position-steps", step_s, SensorSide::Motor);
    let r = s.plant.elevation.resonance.unwrap();
    let c = s.control.as_mut().unwrap();
    c.mode = ControlMode::Position;
    c.filters.elevation.command.push(FilterKind::Notch {
        centre_hz: 80.0,
        depth_db: 20.0,
        width_hz: 30.0,
    });
    let timing = azel_scenario::resolve::timing(&s).unwrap();
    let mut spec = resolve(&s).unwrap().spec;
    let Commands::ClosedLoop(cl) = &mut spec.commands else {
        unreachable!()
    };
    let g = &mut cl.config.position[1];
    g.e_lim_rad = 1e3;
    g.qdot_lim_rad_s = 1e3;
    let (kp, ki, kd) = (
        g.kp_fine_v_per_rad,
        g.ki_fine_v_per_rad_s,
        g.kd_fine_v_s_per_rad,
    );
    let step = 1e-4;
    cl.position.azimuth = Profile::Constant { value: 0.0 };
    // One sample late: the fine PID starts at rest with a zero integral.
    cl.position.elevation = Profile::Step {
        before: 0.0,
        after: step,
        time_s: 0.5e-3,
    };
    let filters = cl.config.filters;
    let mut src = azel_sim::closed_loop::ClosedLoop::new(cl).unwrap();
    let out = simulate_with(&spec, &mut src).unwrap();
    let sim = out.trace.column("el_rad").unwrap();
    let p = &s.plant.elevation;
    let plant = RatePlant::two_mass(
        p.drive.axis_torque_per_volt(),
        [r.motor_inertia_kg_m2, s.plant.inertia.iyy2_kg_m2],
        0.0,
        [r.stiffness_nm_per_rad, r.damping_nm_s_per_rad],
        true,
    );
    let model = position_filtered(&plant, true, [kp, ki, kd], &filters.command[1], timing).unwrap();
    assert!(
        model.pole_radius() < 1.0,
        "a stable loop: {}",
        model.pole_radius()
    );
    // The model's step at sample 0; the run's at sample 1.
    let want = model.step_response(SAMPLES);
    assert!(want.iter().any(|y| *y > 0.5), "the response moves");
    assert_eq!(sim[0], 0.0);
    sim[1..]
        .iter()
        .zip(&want)
        .map(|(a, b)| (a - step * b).abs() / step)
        .fold(0.0, f64::max)
}

#[test]
fn position_loop_with_mode_and_notch_matches_the_design_model() {
    let coarse = position_mismatch(2.5e-4);
    let fine = position_mismatch(1.25e-4);
    eprintln!("position: max |sim - model| / step = {coarse:.2e} (h = T/4), {fine:.2e} (h = T/8)");
    // Friction off, the shaft taken exactly by its matrix exponential and the drive
    // held between samples: the simulation is the sampled model itself, at either
    // step, to rounding (about 6e-15 of the step). Halving the step then only
    // reshuffles the rounding, so there is no convergence to check.
    for (h, e) in [("T/4", coarse), ("T/8", fine)] {
        assert!(e < 1e-12, "h = {h}: {e:.3e}");
    }
}
