//! Property: for any sequence of inputs — finite of any magnitude, or arbitrary
//! including NaN and ±inf — and any interleaving of position and inertial
//! setpoints, every command is finite and within `±limit_v`, for `f32` and
//! `f64`, for both inertial laws and all anti-windup forms. The step must never
//! panic (no indexing or unwrap can fail on any input).

use azel_control::{
    AntiWindup, CascadeGains, FrictionCompGains, InertialLaw, IntegratorForm, KiSchedule,
    Measurements, PlatformConfig, PlatformController, PositionGains, Setpoint, StribeckVolts,
};
use num_traits::Float;
use proptest::prelude::*;

fn c<T: Float>(x: f64) -> T {
    T::from(x).unwrap()
}

fn config<T: Float>(law: u8, aw: u8) -> PlatformConfig<T> {
    let anti_windup = match aw % 3 {
        0 => AntiWindup::None,
        1 => AntiWindup::BackCalculation {
            tracking_gain_per_s: c(100.0),
        },
        _ => AntiWindup::ConditionalIntegration,
    };
    let position = PositionGains {
        kp_v_per_rad: c(400.0),
        kd_v_s_per_rad: c(18.0),
        kp_fine_v_per_rad: c(800.0),
        ki_fine_v_per_rad_s: c(4000.0),
        kd_fine_v_s_per_rad: c(25.0),
        e_lim_rad: c(0.005),
        qdot_lim_rad_s: c(0.05),
        hysteresis: c(0.25),
        bias_decay_s: c(0.05),
        anti_windup,
    };
    let stribeck = |cv: f64, sv: f64| StribeckVolts {
        coulomb_v: c(cv),
        static_v: c(sv),
        viscous_v_s_per_rad: c(0.3),
        stribeck_s_per_rad: c(1000.0),
    };
    let inertial = if law.is_multiple_of(2) {
        InertialLaw::Cascade(
            [CascadeGains {
                inner_kp_v_s_per_rad: c(60.0),
                inner_ki_v_per_rad: c(600.0),
                inner_anti_windup: anti_windup,
                outer_kp_large: c(1.0),
                outer_ki_large_per_s: c(5.0),
                outer_kp_small: c(2.0),
                outer_ki_schedule: KiSchedule::from_points(&[
                    (c(0.0), c(40.0)),
                    (c(0.01), c(20.0)),
                    (c(0.05), c(5.0)),
                ])
                .unwrap(),
                large_threshold_rad_s: c(0.05),
                threshold_hysteresis_rad_s: c(0.01),
                rate_limit_rad_s: c(1.0),
                outer_anti_windup: anti_windup,
                outer_integrator_form: if law % 4 < 2 {
                    IntegratorForm::GainInsideIntegral
                } else {
                    IntegratorForm::GainOutsideIntegral
                },
            }; 2],
        )
    } else {
        InertialLaw::FrictionCompensation(
            [FrictionCompGains {
                kp_v_s_per_rad: c(50.0),
                ki_v_per_rad: c(500.0),
                positive: stribeck(0.035, 0.042),
                negative: stribeck(0.35, 0.36),
                direction_rate_threshold_rad_s: c(0.002),
                direction_blend_v: c(0.05),
                anti_windup,
            }; 2],
        )
    };
    PlatformConfig {
        sample_time_s: c(1e-3),
        limit_v: [c(10.0), c(8.0)],
        position: [position; 2],
        inertial,
        filters: Default::default(),
    }
}

/// One sample: six measurements, two setpoint values, setpoint kind.
type Sample<T> = ([T; 6], [T; 2], bool);

fn run<T: Float + core::fmt::Debug>(
    law: u8,
    aw: u8,
    samples: &[Sample<T>],
) -> Result<(), TestCaseError> {
    let mut ctl = PlatformController::new(config::<T>(law, aw)).unwrap();
    let limit = ctl.config().limit_v;
    for (m, sp, position) in samples {
        let meas = Measurements {
            encoder_rad: [m[0], m[1]],
            tach_rad_s: [m[2], m[3]],
            gyro_rad_s: [m[4], m[5]],
        };
        let sp = if *position {
            Setpoint::Position(*sp)
        } else {
            Setpoint::InertialRate(*sp)
        };
        let u = ctl.step(&meas, &sp);
        for i in 0..2 {
            prop_assert!(u[i].is_finite(), "non-finite command {:?}", u);
            prop_assert!(u[i].abs() <= limit[i], "command {:?} beyond the limit", u);
        }
    }
    Ok(())
}

fn finite_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        -1.0..1.0f64,
        -0.01..0.01f64,
    ]
}
fn any_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![prop::num::f64::ANY, finite_f64()]
}
fn finite_f32() -> impl Strategy<Value = f32> + Clone {
    prop_oneof![
        prop::num::f32::NORMAL | prop::num::f32::SUBNORMAL | prop::num::f32::ZERO,
        -1.0..1.0f32,
        -0.01..0.01f32,
    ]
}
fn any_f32() -> impl Strategy<Value = f32> + Clone {
    prop_oneof![prop::num::f32::ANY, finite_f32()]
}

fn samples<T: core::fmt::Debug + Clone + 'static>(
    x: impl Strategy<Value = T> + Clone + 'static,
) -> impl Strategy<Value = Vec<([T; 6], [T; 2], bool)>> {
    let m = [
        x.clone(),
        x.clone(),
        x.clone(),
        x.clone(),
        x.clone(),
        x.clone(),
    ];
    let s = [x.clone(), x];
    prop::collection::vec((m, s, prop::bool::weighted(0.5)), 1..300)
}

proptest! {
    #[test]
    fn f64_finite_inputs_give_bounded_commands(law in 0u8..4, aw in 0u8..3, s in samples(finite_f64())) {
        run::<f64>(law, aw, &s)?;
    }

    #[test]
    fn f64_arbitrary_inputs_give_bounded_commands(law in 0u8..4, aw in 0u8..3, s in samples(any_f64())) {
        run::<f64>(law, aw, &s)?;
    }

    #[test]
    fn f32_finite_inputs_give_bounded_commands(law in 0u8..4, aw in 0u8..3, s in samples(finite_f32())) {
        run::<f32>(law, aw, &s)?;
    }

    #[test]
    fn f32_arbitrary_inputs_give_bounded_commands(law in 0u8..4, aw in 0u8..3, s in samples(any_f32())) {
        run::<f32>(law, aw, &s)?;
    }
}
