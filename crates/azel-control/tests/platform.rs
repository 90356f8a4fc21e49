//! The platform controller: mode follows the setpoint kind, mode switches are
//! bumpless (the command at the first sample of the new mode equals the last
//! command of the old one), non-finite inputs are held and counted, both float
//! types work, and configuration errors are located.

mod common;
use azel_control::{
    InertialLaw, Measurements, Mode, PlatformConfig, PlatformController, PositionGains, Setpoint,
};
use common::{Axis, platform_config};

const TS: f64 = 1e-3;

fn meas(p: &[Axis; 2], gyro_offset: f64) -> Measurements<f64> {
    Measurements {
        encoder_rad: [p[0].q, p[1].q],
        tach_rad_s: [p[0].qd, p[1].qd],
        gyro_rad_s: [p[0].qd + gyro_offset, p[1].qd - gyro_offset],
    }
}

fn mode_switch_is_bumpless(cascade: bool) {
    let mut c = PlatformController::new(platform_config(cascade)).unwrap();
    let mut p = [Axis::new(), Axis::new()];
    let mut last = [0.0; 2];
    let mut switches = 0;
    for k in 0..6000 {
        // Alternate: position move, inertial hold, position (inside the ellipse), inertial.
        let sp = match k / 1500 {
            0 => Setpoint::Position([0.02, -0.01]),
            1 => Setpoint::InertialRate([0.0, 0.0]),
            2 => Setpoint::Position([p[0].q + 1e-4, p[1].q - 1e-4]),
            _ => Setpoint::InertialRate([0.01, -0.02]),
        };
        let before = c.mode();
        let u = c.step(&meas(&p, 0.001 * (k as f64 * 0.01).sin()), &sp);
        if before.is_some() && before != c.mode() {
            switches += 1;
            for i in 0..2 {
                assert!(
                    (u[i] - last[i]).abs() < 1e-12,
                    "axis {i} jump at sample {k}: {} -> {}",
                    last[i],
                    u[i]
                );
            }
        }
        for i in 0..2 {
            assert!(u[i].is_finite() && u[i].abs() <= [10.0, 8.0][i]);
            p[i].advance(u[i], TS, 4);
        }
        last = u;
    }
    assert_eq!(switches, 3);
}

#[test]
fn mode_switch_is_bumpless_cascade() {
    mode_switch_is_bumpless(true);
}

#[test]
fn mode_switch_is_bumpless_friction_compensation() {
    mode_switch_is_bumpless(false);
}

#[test]
fn mode_follows_the_setpoint_kind() {
    let mut c = PlatformController::new(platform_config(true)).unwrap();
    assert_eq!(c.mode(), None);
    let m = Measurements::default();
    c.step(&m, &Setpoint::Position([0.0; 2]));
    assert_eq!(c.mode(), Some(Mode::Position));
    c.step(&m, &Setpoint::InertialRate([0.0; 2]));
    assert_eq!(c.mode(), Some(Mode::Inertial));
    assert!(c.cascade_axes().is_some() && c.friction_axes().is_none());
    c.reset();
    assert_eq!(c.mode(), None);
    assert_eq!(c.last_command_v(), [0.0; 2]);
}

#[test]
fn non_finite_inputs_are_held_and_counted() {
    for cascade in [true, false] {
        let mut a = PlatformController::new(platform_config(cascade)).unwrap();
        let mut b = a;
        let good = Measurements {
            encoder_rad: [0.01, -0.02],
            tach_rad_s: [0.001, 0.002],
            gyro_rad_s: [0.003, -0.001],
        };
        for sp in [
            Setpoint::Position([0.0, 0.0]),
            Setpoint::InertialRate([0.0, 0.0]),
        ] {
            a.step(&good, &sp);
            b.step(&good, &sp);
            // b sees NaN/inf where a sees the last finite value: identical commands.
            let bad = Measurements {
                encoder_rad: [f64::NAN, -0.02],
                tach_rad_s: [0.001, f64::INFINITY],
                gyro_rad_s: [f64::NEG_INFINITY, -0.001],
            };
            for _ in 0..10 {
                assert_eq!(a.step(&good, &sp), b.step(&bad, &sp));
                assert!(b.last_step_faulted() && !a.last_step_faulted());
            }
        }
        assert_eq!(b.fault_count(), 2 * 10 * 3);
        assert_eq!(a.fault_count(), 0);
        // Non-finite setpoints are held too.
        let u1 = a.step(&good, &Setpoint::InertialRate([0.0, 0.0]));
        let u2 = b.step(&good, &Setpoint::InertialRate([f64::NAN, 0.0]));
        assert_eq!(u1, u2);
    }
    // With no finite value yet, 0 is used.
    let mut c = PlatformController::new(platform_config(true)).unwrap();
    let mut d = c;
    let nan = Measurements {
        encoder_rad: [f64::NAN; 2],
        tach_rad_s: [f64::NAN; 2],
        gyro_rad_s: [f64::NAN; 2],
    };
    let zero = Measurements::default();
    assert_eq!(
        c.step(&nan, &Setpoint::Position([0.1, 0.1])),
        d.step(&zero, &Setpoint::Position([0.1, 0.1]))
    );
}

#[test]
fn f32_and_f64_agree() {
    let c64 = platform_config(true);
    let g32 = |g: PositionGains<f64>| PositionGains {
        kp_v_per_rad: g.kp_v_per_rad as f32,
        kd_v_s_per_rad: g.kd_v_s_per_rad as f32,
        kp_fine_v_per_rad: g.kp_fine_v_per_rad as f32,
        ki_fine_v_per_rad_s: g.ki_fine_v_per_rad_s as f32,
        kd_fine_v_s_per_rad: g.kd_fine_v_s_per_rad as f32,
        e_lim_rad: g.e_lim_rad as f32,
        qdot_lim_rad_s: g.qdot_lim_rad_s as f32,
        hysteresis: g.hysteresis as f32,
        bias_decay_s: g.bias_decay_s as f32,
        anti_windup: azel_control::AntiWindup::ConditionalIntegration,
    };
    let c32 = PlatformConfig::<f32> {
        sample_time_s: 1e-3,
        limit_v: [10.0, 8.0],
        position: [g32(c64.position[0]), g32(c64.position[1])],
        inertial: InertialLaw::FrictionCompensation(
            [azel_control::FrictionCompGains {
                kp_v_s_per_rad: 50.0,
                ki_v_per_rad: 500.0,
                positive: azel_control::StribeckVolts {
                    coulomb_v: 0.035,
                    static_v: 0.042,
                    viscous_v_s_per_rad: 0.3,
                    stribeck_s_per_rad: 1000.0,
                },
                negative: azel_control::StribeckVolts {
                    coulomb_v: 0.35,
                    static_v: 0.36,
                    viscous_v_s_per_rad: 0.3,
                    stribeck_s_per_rad: 1000.0,
                },
                direction_rate_threshold_rad_s: 0.002,
                direction_blend_v: 0.05,
                anti_windup: azel_control::AntiWindup::ConditionalIntegration,
            }; 2],
        ),
        filters: Default::default(),
    };
    let mut a = PlatformController::new(c64).unwrap();
    let mut b = PlatformController::new(c32).unwrap();
    let mut p = [Axis::new(), Axis::new()];
    for _ in 0..2000 {
        let m = meas(&p, 0.0);
        let ua = a.step(&m, &Setpoint::Position([0.02, -0.01]));
        let m32 = Measurements {
            encoder_rad: m.encoder_rad.map(|x| x as f32),
            tach_rad_s: m.tach_rad_s.map(|x| x as f32),
            gyro_rad_s: m.gyro_rad_s.map(|x| x as f32),
        };
        let ub = b.step(&m32, &Setpoint::Position([0.02, -0.01]));
        for i in 0..2 {
            assert!(
                (ua[i] - ub[i] as f64).abs() < 2e-3 * 10.0,
                "{} vs {}",
                ua[i],
                ub[i]
            );
            p[i].advance(ua[i], TS, 4);
        }
    }
    let _ = b.step(&Measurements::default(), &Setpoint::InertialRate([0.0; 2]));
}

#[test]
fn config_errors_are_located() {
    let mut cfg = platform_config(true);
    cfg.position[1].e_lim_rad = 0.0;
    let e = PlatformController::new(cfg).unwrap_err();
    assert_eq!(
        (e.group, e.axis, e.parameter),
        ("position", Some(1), "e_lim_rad")
    );
    assert_eq!(
        e.to_string(),
        "invalid controller parameter `position[1].e_lim_rad`: must be finite and > 0"
    );
    let mut cfg = platform_config(true);
    cfg.limit_v[0] = 0.0;
    let e = PlatformController::new(cfg).unwrap_err();
    assert_eq!((e.axis, e.parameter), (Some(0), "limit_v"));
    let mut cfg = platform_config(false);
    cfg.sample_time_s = -1.0;
    assert_eq!(
        PlatformController::new(cfg).unwrap_err().parameter,
        "sample_time_s"
    );
    let mut cfg = platform_config(false);
    if let InertialLaw::FrictionCompensation(g) = &mut cfg.inertial {
        g[0].kp_v_s_per_rad = -1.0;
    }
    let e = PlatformController::new(cfg).unwrap_err();
    assert_eq!(
        (e.group, e.axis, e.parameter),
        ("inertial", Some(0), "kp_v_s_per_rad")
    );
}
