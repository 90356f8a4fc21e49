//! Shared test helpers: example gain sets and a test plant (float comparison:
//! `azel_testing`).
//!
//! Each test binary uses a different subset of these helpers.
#![allow(dead_code)] // not every test binary uses every helper

use azel_control::{
    AntiWindup, CascadeGains, FrictionCompGains, InertialLaw, IntegratorForm, KiSchedule,
    PlatformConfig, PositionGains, StribeckVolts,
};

/// Position gains for the test plant `J q'' = K u - b q'` (J = 30 kg m^2,
/// K = 144 N m/V, b = 40 N m s/rad): critically damped PD by eq. (9).
pub fn position_gains() -> PositionGains<f64> {
    PositionGains {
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
    }
}

pub fn ki_schedule() -> KiSchedule<f64> {
    KiSchedule::from_points(&[(0.0, 40.0), (0.01, 20.0), (0.05, 5.0)]).unwrap()
}

pub fn cascade_gains() -> CascadeGains<f64> {
    CascadeGains {
        inner_kp_v_s_per_rad: 60.0,
        inner_ki_v_per_rad: 600.0,
        inner_anti_windup: AntiWindup::BackCalculation {
            tracking_gain_per_s: 50.0,
        },
        outer_kp_large: 1.0,
        outer_ki_large_per_s: 5.0,
        outer_kp_small: 2.0,
        outer_ki_schedule: ki_schedule(),
        large_threshold_rad_s: 0.05,
        threshold_hysteresis_rad_s: 0.01,
        rate_limit_rad_s: 1.0,
        outer_anti_windup: AntiWindup::ConditionalIntegration,
        outer_integrator_form: IntegratorForm::GainInsideIntegral,
    }
}

pub fn stribeck(coulomb_v: f64, static_v: f64) -> StribeckVolts<f64> {
    StribeckVolts {
        coulomb_v,
        static_v,
        viscous_v_s_per_rad: 0.3,
        stribeck_s_per_rad: 1000.0,
    }
}

pub fn friction_gains() -> FrictionCompGains<f64> {
    FrictionCompGains {
        kp_v_s_per_rad: 50.0,
        ki_v_per_rad: 500.0,
        positive: stribeck(0.035, 0.042),
        negative: stribeck(0.35, 0.36),
        direction_rate_threshold_rad_s: 0.002,
        direction_blend_v: 0.05,
        anti_windup: AntiWindup::BackCalculation {
            tracking_gain_per_s: 100.0,
        },
    }
}

pub fn platform_config(cascade: bool) -> PlatformConfig<f64> {
    PlatformConfig {
        sample_time_s: 1e-3,
        limit_v: [10.0, 8.0],
        position: [position_gains(); 2],
        inertial: if cascade {
            InertialLaw::Cascade([cascade_gains(); 2])
        } else {
            InertialLaw::FrictionCompensation([friction_gains(); 2])
        },
        filters: Default::default(),
    }
}

/// The test plant of one axis, `J q'' = K u - b q'`, integrated with RK4 over
/// `substeps` per controller sample (zero-order hold on `u`).
#[derive(Clone, Copy, Debug)]
pub struct Axis {
    pub q: f64,
    pub qd: f64,
    pub j: f64,
    pub k: f64,
    pub b: f64,
}

impl Axis {
    pub fn new() -> Self {
        Self {
            q: 0.0,
            qd: 0.0,
            j: 30.0,
            k: 144.0,
            b: 40.0,
        }
    }

    pub fn advance(&mut self, u: f64, dt: f64, substeps: usize) {
        let h = dt / substeps as f64;
        let f = |qd: f64| (self.k * u - self.b * qd) / self.j;
        for _ in 0..substeps {
            let (q, qd) = (self.q, self.qd);
            let k1 = (qd, f(qd));
            let k2 = (qd + 0.5 * h * k1.1, f(qd + 0.5 * h * k1.1));
            let k3 = (qd + 0.5 * h * k2.1, f(qd + 0.5 * h * k2.1));
            let k4 = (qd + h * k3.1, f(qd + h * k3.1));
            self.q = q + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            self.qd = qd + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
    }
}
