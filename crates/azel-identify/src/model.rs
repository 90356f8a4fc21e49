//! The identified model re-simulated over a stretch of a log: one axis driven by
//! the logged commands (held over each sample), the other held at its logged
//! angle and at rest, from a given state; the simulated rate at each log sample.
//!
//! This is the output-error half of the fit (the equation-error half is the
//! windowed integral in [`crate::identify`]): where friction has internal state
//! (LuGre's bristle deflection `z`, the static law's stuck/sliding mode) the
//! logged signals do not give it, so the model's own state is carried along the
//! logged commands instead. It runs azel's integrator ([`azel_sim::integrator`]:
//! ETDRK4, exact on LuGre's stiff bristle relaxation, with located stick/slip
//! events) at half the log's sample period, so a fitted parameter is one of the
//! same model the simulator runs. No allocation per sample.

use azel_plant::sensors::GyroParams;
use azel_plant::{BaseMotion, PlatformParams};
use azel_sim::integrator::Integrator;
use azel_sim::plant_model::{N, PlantModel, Q, V, Z};

use crate::identify::AxisData;

/// The simulator's divergence guard (its default), rad/s.
const MAX_RATE_RAD_S: f64 = 1000.0;

/// The state a stretch starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Start {
    /// Rate of the simulated axis, rad/s.
    pub rate_rad_s: f64,
    /// LuGre bristle deflection of the simulated axis, rad.
    pub z_rad: f64,
}

impl Start {
    /// At rest with relaxed bristles.
    pub const REST: Start = Start {
        rate_rad_s: 0.0,
        z_rad: 0.0,
    };
}

/// Simulates `plant`'s `axis` over the samples `from..to` of one log and writes the
/// simulated rate at each of them into `out` (length `to - from`; `out[0]` is the
/// start state's rate). A diverging run fills the rest with `NAN`.
pub(crate) fn simulate_rate(
    plant: &PlatformParams,
    axis: usize,
    d: &AxisData<'_>,
    from: usize,
    to: usize,
    start: Start,
    out: &mut [f64],
) {
    let mut y0 = [0.0; N];
    for a in 0..2 {
        y0[Q + a] = d.log.axes[a].as_ref().map_or(0.0, |s| s.angle_rad[from]);
    }
    y0[V + axis] = start.rate_rad_s;
    y0[Z + axis] = start.z_rad;
    let dt = (d.t[to - 1] - d.t[from]) / ((to - from).max(2) - 1) as f64;
    let step = 0.5 * dt;
    let model = PlantModel {
        params: *plant,
        base: BaseMotion::None.into(),
        stops: None,
    };
    let mut sim = Integrator::new(model, y0, GyroParams::default(), step, MAX_RATE_RAD_S);
    out[0] = start.rate_rad_s;
    let t0 = d.t[from];
    let mut cmd = [0.0; 2];
    for i in from + 1..to {
        cmd[axis] = d.command_v[i - 1];
        let (ta, tb) = (d.t[i - 1] - t0, d.t[i] - t0);
        let sub = ((tb - ta) / step).ceil().max(1.0);
        let h = (tb - ta) / sub;
        let mut ok = true;
        for s in 1..=sub as u32 {
            if sim.advance_until(cmd, ta + f64::from(s) * h).is_err() {
                ok = false;
                break;
            }
        }
        if !ok {
            out[i - from..].fill(f64::NAN);
            return;
        }
        out[i - from] = sim.state()[V + axis];
    }
}
