//! The disturbance torques in the integrated plant against closed forms.
//!
//! - Imbalance against a spring: a head whose centre of mass sits `r` along the
//!   boresight feels `-m g r cos(theta)` (gravity's moment arm is the horizontal
//!   distance `r cos(theta)`); a cable spring `k` about 0 holds it where
//!   `k theta + m g r cos(theta) = 0` (solved here by Newton's method).
//! - Cable: a frictionless axis of inertia `J` on a spring `k` and damper `c` is a
//!   damped oscillator `J q'' + c q' + k q = 0`: it rings at
//!   `w_d = w_n sqrt(1 - zeta^2)`, `w_n = sqrt(k/J)`, `zeta = c / (2 sqrt(k J))`,
//!   and successive peaks shrink by `exp(-zeta w_n T_d)`.
//! - End stop: a stiff, damped contact `J q'' = -k (q - q_end) - c q'` entered at
//!   speed `v0` is half a damped oscillation: it leaves at `-e v0`,
//!   `e = exp(-zeta pi / sqrt(1 - zeta^2))`, after penetrating
//!   `(v0 / w_d) exp(-zeta w_n t*) sin(w_d t*)`, `t* = atan2(sqrt(1 - zeta^2), zeta) / w_d`
//!   (to the accuracy an unlocated contact onset allows: see the test).
//! - Torque table of time: a frictionless axis at rest driven by the ramp-then-hold
//!   `tau = 2 t` (t < 0.5 s), `1 N m` after, has `J q = t^3 / 3` up to 0.5 s, then
//!   `q = q_h + v_h (t - 0.5) + (t - 0.5)^2 / (2 J)` (`J q_h = 1/24`, `J v_h = 1/4`).
//! - Torque table of angle: the two points `[-1, k], [1, -k]` are the spring
//!   `tau = -k q`, so the axis rings at `w_n = sqrt(k/J)` without decay.
//! - Energy: without friction, damping or drive, eq. (2) with the imbalance and the
//!   cable springs is conservative (the torques are `-dV/dq` of
//!   `V = m f_body . r + k (q - q_0)^2 / 2`), so `T + V` is constant.

mod common;

use azel_plant::disturbance::{
    AxisDisturbance, Cable, EndStops, Imbalance, STANDARD_GRAVITY_M_S2, TableArgument, TorqueTable,
    potential_energy_j,
};
use azel_plant::dynamics::kinetic_energy_j;
use azel_plant::{BaseMotion, FrictionModel, PlatformParams};
use azel_sim::plant_model::{Q, V};
use azel_testing::{assert_abs, assert_rel};
use common::*;

const G: f64 = STANDARD_GRAVITY_M_S2;

fn params(az: AxisDisturbance, el: AxisDisturbance) -> PlatformParams {
    let mut p = PlatformParams::paper(FrictionModel::None);
    p.azimuth.disturbance = az;
    p.elevation.disturbance = el;
    p
}

fn cable(k: f64, c: f64, q0: f64) -> Option<Cable> {
    Some(Cable {
        stiffness_nm_per_rad: k,
        damping_nm_s_per_rad: c,
        neutral_rad: q0,
    })
}

#[test]
fn imbalance_settles_where_the_spring_holds_it() {
    let (m, r, k, c) = (5.0, 0.2, 30.0, 40.0);
    let el = AxisDisturbance {
        imbalance: Some(Imbalance {
            mass_kg: m,
            offset_m: [r, 0.0, 0.0],
        }),
        cable: cable(k, c, 0.0),
        ..Default::default()
    };
    let h = 5e-4;
    let mut it = integrator_with(
        params(AxisDisturbance::default(), el),
        BaseMotion::None,
        at_rest(0.0, 0.0),
        h,
    );
    // The static torque at the start: -m g r cos(0).
    let net = it
        .model()
        .net_torque_nm(it.state(), [0.0; 2], it.base_state());
    assert_rel(
        "holding torque at theta = 0, N m",
        net[1],
        -m * G * r,
        1e-12,
    );
    run_constant(&mut it, [0.0, 0.0], 60.0, h);
    // Newton on g(theta) = k theta + m g r cos(theta).
    let mut theta: f64 = 0.0;
    for _ in 0..50 {
        theta -= (k * theta + m * G * r * theta.cos()) / (k - m * G * r * theta.sin());
    }
    let y = it.state();
    assert_abs("equilibrium theta, rad", y[Q + 1], theta, 1e-9);
    assert_abs("at rest, rad/s", y[V + 1], 0.0, 1e-9);
    // And the holding torque there is m g r cos(theta), balanced by the spring.
    assert_rel(
        "spring torque, N m",
        -k * y[Q + 1],
        m * G * r * theta.cos(),
        1e-7,
    );
}

#[test]
fn cable_rings_at_the_damped_natural_frequency() {
    let (k, c) = (2000.0, 20.0);
    let j = PlatformParams::paper(FrictionModel::None)
        .inertia
        .iyy2_kg_m2;
    let wn = (k / j).sqrt();
    let zeta = c / (2.0 * (k * j).sqrt());
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let el = AxisDisturbance {
        cable: cable(k, c, 0.0),
        ..Default::default()
    };
    let h = 1e-4;
    let mut it = integrator_with(
        params(AxisDisturbance::default(), el),
        BaseMotion::None,
        at_rest(0.0, 0.01),
        h,
    );
    // Record peaks (velocity sign changes from + to -) over several periods.
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let mut prev = (0.0, it.state()[V + 1], it.state()[Q + 1]);
    for step in 1..=200_000 {
        it.advance([0.0, 0.0], (step - 1) as f64 * h, 1).unwrap();
        let (t, v, q) = (step as f64 * h, it.state()[V + 1], it.state()[Q + 1]);
        if prev.1 > 0.0 && v <= 0.0 {
            // Linear interpolation of the velocity zero; the angle at the closer end.
            let f = prev.1 / (prev.1 - v);
            peaks.push((prev.0 + f * h, q.max(prev.2)));
        }
        prev = (t, v, q);
        if peaks.len() == 6 {
            break;
        }
    }
    assert_eq!(peaks.len(), 6, "six peaks");
    let period = (peaks[5].0 - peaks[1].0) / 4.0;
    assert_rel("damped period, s", period, std::f64::consts::TAU / wd, 1e-4);
    let decay = (peaks[5].1 / peaks[1].1).powf(0.25);
    assert_rel("decay per period", decay, (-zeta * wn * period).exp(), 1e-3);
}

#[test]
fn energy_is_conserved_with_imbalance_and_cable() {
    let az = AxisDisturbance {
        imbalance: Some(Imbalance {
            mass_kg: 4.0,
            offset_m: [0.1, -0.05, 0.02],
        }),
        cable: cable(50.0, 0.0, 0.3),
        ..Default::default()
    };
    let el = AxisDisturbance {
        imbalance: Some(Imbalance {
            mass_kg: 6.0,
            offset_m: [0.15, 0.02, -0.04],
        }),
        cable: cable(80.0, 0.0, -0.2),
        ..Default::default()
    };
    let h = 2.5e-4;
    let y0 = moving(0.2, 0.4, 0.6, -0.5);
    // A base held tilted (roll 0.1, pitch -0.15 rad, at rest: a sinusoid of zero
    // frequency and phase pi/2): gravity has components in every base axis.
    let tilt = |a: f64| {
        vec![azel_plant::Sinusoid {
            amplitude_rad: a,
            frequency_rad_s: 0.0,
            phase_rad: std::f64::consts::FRAC_PI_2,
        }]
    };
    let base = BaseMotion::Sinusoids {
        roll: tilt(0.1),
        pitch: tilt(-0.15),
        yaw: vec![],
        kinematics: Default::default(),
    };
    let f = azel_plant::disturbance::base_specific_force_m_s2(&base.at(0.0));
    assert!(f[0].abs() > 1.0 && f[1].abs() > 0.5, "tilted: {f:?}");
    let p = params(az, el);
    let mut it = integrator_with(p, base, y0, h);
    let energy = |y: &[f64; azel_sim::plant_model::N]| {
        kinetic_energy_j(&p.inertia, y[Q + 1], [y[V], y[V + 1]])
            + potential_energy_j(
                [&p.azimuth.disturbance, &p.elevation.disturbance],
                [y[Q], y[Q + 1]],
                f,
            )
    };
    let e0 = energy(&y0);
    let mut worst: f64 = 0.0;
    let mut range = (f64::MAX, f64::MIN);
    for k in 0..1000 {
        it.advance([0.0, 0.0], k as f64 * 0.01, 40).unwrap();
        let y = it.state();
        worst = worst.max(((energy(y) - e0) / e0).abs());
        range = (range.0.min(y[Q + 1]), range.1.max(y[Q + 1]));
    }
    assert!(range.1 - range.0 > 0.3, "the head swings: {range:?}");
    assert!(worst < 1e-8, "relative energy drift {worst:e}");
}

/// Restitution and penetration of one contact at plant step `h`: (e, delta_max).
fn bounce(h: f64, k: f64, c: f64, v0: f64) -> (f64, f64) {
    let upper = 0.05;
    let el = AxisDisturbance {
        end_stops: Some(EndStops {
            lower_rad: -0.5,
            upper_rad: upper,
            stiffness_nm_per_rad: k,
            damping_nm_s_per_rad: c,
        }),
        ..Default::default()
    };
    let p = params(AxisDisturbance::default(), el);
    let mut it = integrator_with(p, BaseMotion::None, moving(0.0, 0.0, 0.0, v0), h);
    let steps = (0.5 / h).round() as u32;
    let mut deepest: f64 = 0.0;
    for n in 0..steps {
        it.advance([0.0, 0.0], f64::from(n) * h, 1).unwrap();
        deepest = deepest.max(it.state()[Q + 1] - upper);
    }
    (-it.state()[V + 1] / v0, deepest)
}

#[test]
fn end_stop_contact_matches_the_damped_half_oscillation() {
    let j = PlatformParams::paper(FrictionModel::None)
        .inertia
        .iyy2_kg_m2;
    // w_n = 500 rad/s: sqrt(k/J) step_s = 0.25 at the default 0.5 ms step.
    let (k, zeta, v0) = (5.0e6, 0.2, 0.2);
    let c = 2.0 * zeta * (k * j).sqrt();
    let wn = (k / j).sqrt();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let e_want = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    let t_star = (1.0 - zeta * zeta).sqrt().atan2(zeta) / wd;
    let d_want = v0 / wd * (-zeta * wn * t_star).exp() * (wd * t_star).sin();
    let mut errors = Vec::new();
    for h in [5e-4, 2.5e-4, 1.25e-4, 6.25e-5] {
        let (e, d) = bounce(h, k, c, v0);
        eprintln!(
            "h = {h:e} s: restitution {e:.9} (closed form {e_want:.9}), penetration {d:.4e} rad ({d_want:.4e})"
        );
        errors.push(((e - e_want) / e_want, (d - d_want) / d_want));
    }
    // The contact's onset and end are located events (the contact torque jumps
    // there by `c q_dot`), so the restitution converges at the method's order:
    // measured 6.1e-5, 4.3e-6, 2.9e-7, 1.9e-8 relative (order 3.9). The
    // penetration is the deepest angle at the step ends, a sampling of the
    // smooth maximum (0.5 % short at 0.5 ms).
    assert!(
        errors[0].0.abs() < 1e-4,
        "restitution error at the default step {:?}",
        errors[0]
    );
    for w in errors.windows(2) {
        let order = (w[0].0 / w[1].0).abs().log2();
        assert!(order > 3.5, "restitution order {order:.2}: {errors:?}");
    }
    assert!(
        errors[0].1.abs() < 0.01 && errors[3].1.abs() < 1e-3,
        "penetration errors {errors:?}"
    );
}

#[test]
fn a_time_table_drives_the_axis_as_its_integral() {
    let el = AxisDisturbance {
        torque_table: TorqueTable::new(TableArgument::Time, &[[0.0, 0.0], [0.5, 1.0], [2.0, 1.0]]),
        ..Default::default()
    };
    let p = params(AxisDisturbance::default(), el);
    let j = p.inertia.iyy2_kg_m2;
    let h = 1e-4;
    let mut it = integrator_with(p, BaseMotion::None, at_rest(0.0, 0.0), h);
    let closed_form = |t: f64| {
        if t <= 0.5 {
            t.powi(3) / (3.0 * j)
        } else {
            let d = t - 0.5;
            1.0 / (24.0 * j) + d / (4.0 * j) + d * d / (2.0 * j)
        }
    };
    for k in 0..10 {
        it.advance([0.0, 0.0], k as f64 * 0.1, 1000).unwrap();
        let t = (k + 1) as f64 * 0.1;
        assert_rel(
            &format!("q at t = {t} s, rad"),
            it.state()[Q + 1],
            closed_form(t),
            1e-6,
        );
    }
}

#[test]
fn an_angle_table_is_a_spring() {
    let k = 30.0;
    let el = AxisDisturbance {
        torque_table: TorqueTable::new(TableArgument::Angle, &[[-1.0, k], [1.0, -k]]),
        ..Default::default()
    };
    let p = params(AxisDisturbance::default(), el);
    let wn = (k / p.inertia.iyy2_kg_m2).sqrt();
    let h = 1e-4;
    let q0 = 0.2;
    let mut it = integrator_with(p, BaseMotion::None, at_rest(0.0, q0), h);
    // Over whole periods the angle comes back to q0 (cos(w_n t)); a quarter in, 0.
    let period = std::f64::consts::TAU / wn;
    let steps = |t: f64| (t / h).round() as u32;
    let quarter = steps(0.25 * period);
    it.advance([0.0, 0.0], 0.0, quarter).unwrap();
    let t1 = f64::from(quarter) * h;
    assert_abs(
        "q a quarter period in, rad",
        it.state()[Q + 1],
        q0 * (wn * t1).cos(),
        1e-6,
    );
    let rest = steps(3.0 * period) - quarter;
    it.advance([0.0, 0.0], t1, rest).unwrap();
    let t2 = f64::from(quarter + rest) * h;
    assert_abs(
        "q after three periods, rad",
        it.state()[Q + 1],
        q0 * (wn * t2).cos(),
        1e-6,
    );
}
