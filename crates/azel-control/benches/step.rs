//! Cost of one `PlatformController::step` for both axes, in f64 and f32, in
//! position mode and inertial mode (cascade and friction compensation).
//! Target: at most 100 ns per step on a desktop core.
//!
//! Run: `cargo bench -p azel-control --bench step -- --quick`
//! (or with `--measurement-time 2` for steadier numbers).
// criterion_group! expands to an undocumented `pub fn`.
#![allow(missing_docs)]

use azel_control::{
    AntiWindup, CascadeGains, FrictionCompGains, InertialLaw, IntegratorForm, KiSchedule,
    Measurements, PlatformConfig, PlatformController, PositionGains, Setpoint, StribeckVolts,
};
use criterion::{Criterion, criterion_group, criterion_main};
use num_traits::Float;
use std::hint::black_box;

fn c<T: Float>(x: f64) -> T {
    T::from(x).unwrap()
}

fn config<T: Float>(cascade: bool) -> PlatformConfig<T> {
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
        anti_windup: AntiWindup::ConditionalIntegration,
    };
    let stribeck = |cv: f64, sv: f64| StribeckVolts {
        coulomb_v: c(cv),
        static_v: c(sv),
        viscous_v_s_per_rad: c(0.3),
        stribeck_s_per_rad: c(1000.0),
    };
    let inertial = if cascade {
        InertialLaw::Cascade(
            [CascadeGains {
                inner_kp_v_s_per_rad: c(60.0),
                inner_ki_v_per_rad: c(600.0),
                inner_anti_windup: AntiWindup::BackCalculation {
                    tracking_gain_per_s: c(50.0),
                },
                outer_kp_large: c(1.0),
                outer_ki_large_per_s: c(5.0),
                outer_kp_small: c(2.0),
                outer_ki_schedule: KiSchedule::from_points(&[
                    (c(0.0), c(40.0)),
                    (c(0.005), c(30.0)),
                    (c(0.01), c(20.0)),
                    (c(0.05), c(5.0)),
                ])
                .unwrap(),
                large_threshold_rad_s: c(0.05),
                threshold_hysteresis_rad_s: c(0.01),
                rate_limit_rad_s: c(1.0),
                outer_anti_windup: AntiWindup::ConditionalIntegration,
                outer_integrator_form: IntegratorForm::GainInsideIntegral,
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
                anti_windup: AntiWindup::ConditionalIntegration,
            }; 2],
        )
    };
    PlatformConfig {
        sample_time_s: c(1e-3),
        limit_v: [c(10.0), c(10.0)],
        position: [position; 2],
        inertial,
        filters: Default::default(),
    }
}

fn bench_one<T: Float>(cr: &mut Criterion, name: &str, cascade: bool, position: bool) {
    let mut ctl = PlatformController::new(config::<T>(cascade)).unwrap();
    // Measurements that vary a little so every branch stays realistic
    // (small errors: the fine region / the speed-scheduled Ki region).
    let mut k = 0u32;
    cr.bench_function(name, |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let x: T = c(f64::from(k % 64) * 1e-5);
            let meas = Measurements {
                encoder_rad: [x, -x],
                tach_rad_s: [x, x * c(2.0)],
                gyro_rad_s: [x * c(0.5), -x],
            };
            let sp = if position {
                Setpoint::Position([c(0.001), c(-0.001)])
            } else {
                Setpoint::InertialRate([T::zero(), T::zero()])
            };
            black_box(ctl.step(black_box(&meas), black_box(&sp)))
        })
    });
}

fn benches(cr: &mut Criterion) {
    bench_one::<f64>(cr, "step_f64_position", true, true);
    bench_one::<f64>(cr, "step_f64_inertial_cascade", true, false);
    bench_one::<f64>(cr, "step_f64_inertial_friction_comp", false, false);
    bench_one::<f32>(cr, "step_f32_position", true, true);
    bench_one::<f32>(cr, "step_f32_inertial_cascade", true, false);
    bench_one::<f32>(cr, "step_f32_inertial_friction_comp", false, false);
}

criterion_group!(step, benches);
criterion_main!(step);
