//! Links the f32 `PlatformController` into a `#![no_std]`, `#![no_main]`
//! Cortex-M4F (`thumbv7em-none-eabihf`) binary: construct once, step forever.
//!
//! There is no allocator and the panic handler is an empty loop, so the link
//! succeeds only if the controllers need no std and no heap; `check.sh` also
//! verifies that no `core::fmt` code is linked (no panic formatting). Inputs go
//! through `black_box` so the optimiser cannot fold the loop away. There is no
//! vector table or linker script: this proves fit, it is not flashable firmware.
#![no_std]
#![no_main]

use azel_control::{
    FilterChainConfig, FilterKind, PlatformFilters,
    AntiWindup, CascadeGains, InertialLaw, IntegratorForm, KiSchedule, Measurements,
    PlatformConfig, PlatformController, PositionGains, Setpoint,
};
use core::hint::black_box;

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

fn config() -> Option<PlatformConfig<f32>> {
    let position = PositionGains {
        kp_v_per_rad: 400.0,
        kd_v_s_per_rad: 18.0,
        kp_fine_v_per_rad: 800.0,
        ki_fine_v_per_rad_s: 4000.0,
        kd_fine_v_s_per_rad: 25.0,
        e_lim_rad: 0.005,
        qdot_lim_rad_s: 0.05,
        hysteresis: 0.25,
        bias_decay_s: 0.05,
        anti_windup: AntiWindup::ConditionalIntegration,
    };
    let cascade = CascadeGains {
        inner_kp_v_s_per_rad: 60.0,
        inner_ki_v_per_rad: 600.0,
        inner_anti_windup: AntiWindup::BackCalculation {
            tracking_gain_per_s: 50.0,
        },
        outer_kp_large: 1.0,
        outer_ki_large_per_s: 5.0,
        outer_kp_small: 2.0,
        outer_ki_schedule: KiSchedule::from_points(&[(0.0, 40.0), (0.01, 20.0), (0.05, 5.0)])
            .ok()?,
        large_threshold_rad_s: 0.05,
        threshold_hysteresis_rad_s: 0.01,
        rate_limit_rad_s: 1.0,
        outer_anti_windup: AntiWindup::ConditionalIntegration,
        outer_integrator_form: IntegratorForm::GainInsideIntegral,
    };
    Some(PlatformConfig {
        sample_time_s: 1e-3,
        limit_v: [10.0, 10.0],
        position: [position; 2],
        inertial: InertialLaw::Cascade([cascade; 2]),
        // A notch on the elevation command: the filters link without std too.
        filters: PlatformFilters {
            gyro: [FilterChainConfig::default(); 2],
            command: [
                FilterChainConfig::default(),
                FilterChainConfig {
                    stages: [
                        Some(FilterKind::Notch {
                            centre_hz: 40.0,
                            depth_db: 20.0,
                            width_hz: 20.0,
                        }),
                        None,
                        None,
                    ],
                },
            ],
        },
    })
}

/// Entry point (no runtime crate: the linker's default entry symbol).
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let Some(Ok(mut ctl)) = config().map(PlatformController::new) else {
        loop {}
    };
    let mut k: u32 = 0;
    loop {
        let meas: Measurements<f32> = black_box(Measurements::default());
        let setpoint = if black_box(k) & 1024 == 0 {
            Setpoint::InertialRate([0.0, 0.0])
        } else {
            Setpoint::Position([0.1, -0.1])
        };
        black_box(ctl.step(&meas, &black_box(setpoint)));
        k = k.wrapping_add(1);
    }
}
