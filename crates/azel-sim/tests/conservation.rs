//! Without friction and torque, eq. (2) is a conservative Lagrangian system whose
//! Lagrangian does not depend on `psi`: the kinetic energy (eq. 1, corrected) and the
//! azimuth momentum `J_psi(theta) psi_dot` are invariants. Coupled motion (both
//! axes moving, `theta` away from 0 so the Coriolis and centrifugal terms act) must
//! conserve both; any error in the coupling terms or the integrator breaks this.

mod common;

use azel_plant::FrictionModel;
use azel_plant::dynamics::{azimuth_momentum_nms, kinetic_energy_j};
use azel_sim::plant_model::{Q, V};
use common::*;

#[test]
fn energy_and_azimuth_momentum_are_conserved_in_coupled_motion() {
    let h = 5e-4;
    let y0 = moving(0.0, 0.4, 0.5, 0.3);
    let mut it = integrator(FrictionModel::None, y0, h);
    let inertia = it.model().params.inertia;
    let e0 = kinetic_energy_j(&inertia, y0[Q + 1], [y0[V], y0[V + 1]]);
    let p0 = azimuth_momentum_nms(&inertia, y0[Q + 1], y0[V]);
    let (mut worst_e, mut worst_p): (f64, f64) = (0.0, 0.0);
    let mut theta_range = (f64::MAX, f64::MIN);
    for k in 0..2000 {
        it.advance([0.0, 0.0], k as f64 * 0.01, 20).unwrap();
        let y = it.state();
        let e = kinetic_energy_j(&inertia, y[Q + 1], [y[V], y[V + 1]]);
        let p = azimuth_momentum_nms(&inertia, y[Q + 1], y[V]);
        worst_e = worst_e.max(((e - e0) / e0).abs());
        worst_p = worst_p.max(((p - p0) / p0).abs());
        theta_range = (theta_range.0.min(y[Q + 1]), theta_range.1.max(y[Q + 1]));
    }
    // The motion really is coupled: theta sweeps a large range, so J_psi varies.
    assert!(
        theta_range.1 - theta_range.0 > 3.0,
        "theta range {theta_range:?}"
    );
    assert!((it.time_s() - 20.0).abs() < 1e-9);
    assert!(worst_e < 1e-9, "energy drift {worst_e:e}");
    assert!(worst_p < 1e-9, "momentum drift {worst_p:e}");
}
