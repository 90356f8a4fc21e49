//! Shared helpers for the physics tests: building an integrator and its
//! initial states (float comparison: `azel_testing`).
#![allow(dead_code)]

use azel_plant::sensors::GyroParams;
use azel_plant::{BaseMotion, FrictionModel, PlatformParams};
use azel_sim::integrator::Integrator;
use azel_sim::plant_model::{N, PlantModel, Q, V};

/// An integrator for the paper's platform with `model` friction at rest at zero,
/// or from `y0`, with a plant step `h`.
pub fn integrator(friction: FrictionModel, y0: [f64; N], h: f64) -> Integrator {
    integrator_with(PlatformParams::paper(friction), BaseMotion::None, y0, h)
}

/// An integrator for given parameters and base motion.
pub fn integrator_with(
    params: PlatformParams,
    base: BaseMotion,
    y0: [f64; N],
    h: f64,
) -> Integrator {
    Integrator::new(
        PlantModel {
            params,
            base: base.into(),
            stops: None,
        },
        y0,
        GyroParams::default(),
        h,
        1e4,
    )
}

/// Runs with constant commands for `duration` seconds at step `h`.
pub fn run_constant(it: &mut Integrator, command_v: [f64; 2], duration: f64, h: f64) {
    let steps = (duration / h).round() as u32;
    it.advance(command_v, 0.0, steps)
        .expect("simulation diverged");
}

/// A state at rest with given angles.
pub fn at_rest(psi: f64, theta: f64) -> [f64; N] {
    let mut y = [0.0; N];
    y[Q] = psi;
    y[Q + 1] = theta;
    y
}

/// State with given angles and rates.
pub fn moving(psi: f64, theta: f64, psi_dot: f64, theta_dot: f64) -> [f64; N] {
    let mut y = at_rest(psi, theta);
    y[V] = psi_dot;
    y[V + 1] = theta_dot;
    y
}
