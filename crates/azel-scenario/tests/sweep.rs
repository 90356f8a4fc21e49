//! A measured frequency response equals the model's on a linear loop.
//!
//! With friction off, the base still and no saturation, each loop of the
//! controller is linear and time-invariant, so the ratio of the DFT lines of its
//! output and its injection over whole periods of a periodic steady state is
//! exactly its sampled transfer function at those frequencies. The measurement
//! (`azel_sim::sweep`: the simulated platform integrated by ETDRK4, the controller
//! as `azel-control` runs it, the H1 estimate from the recorded signals) and the
//! model (`azel_design::loops`: the delayed zero-order hold of the transfer
//! functions, `C (zI - A)^-1 B`) are independent computations; they must agree
//! at every point, to far better than the 0.2 dB and 2 degrees, with a
//! coherence of 1.
//!
//! With static friction the loop is not linear: at small amplitude the axis
//! sticks at each reversal, the part of the output that depends on the random
//! phases differs between realizations, and the coherence falls.

use azel_control::{InertialLaw, KiSchedule};
use azel_plant::FrictionModel;
use azel_scenario::sweep::{SweepReport, run};
use azel_scenario::{Resolved, builtin, resolve};
use azel_sim::setup::Commands;
use azel_sim::sweep::{SweepLoop, SweepSettings};

fn resolved(friction: FrictionModel) -> Resolved {
    let mut s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    s.plant.friction_model = friction;
    s.base_motion = azel_plant::BaseMotion::None;
    let mut r = resolve(&s).unwrap();
    let Commands::ClosedLoop(c) = &mut r.spec.commands else {
        unreachable!()
    };
    // One linear outer PI: the schedule flat at its moving-axis gain.
    if let InertialLaw::Cascade(g) = &mut c.config.inertial {
        for g in g.iter_mut() {
            let ki = g.outer_ki_schedule.points().last().unwrap().ki_per_s;
            g.outer_ki_schedule = KiSchedule::from_points(&[(0.0, ki)]).unwrap();
            g.outer_kp_large = g.outer_kp_small;
            g.outer_ki_large_per_s = ki;
        }
    }
    // The fine PID from the first sample on: an ellipse far larger than the sweep.
    for g in &mut c.config.position {
        g.e_lim_rad = 1e3;
        g.qdot_lim_rad_s = 1e3;
    }
    r
}

fn sweep(r: &Resolved, kind: SweepLoop, axis: usize) -> SweepReport {
    let settings = SweepSettings {
        realizations: 2,
        periods: 1,
        ..SweepSettings::new(kind, axis, 1000.0)
    };
    run(r, &settings).unwrap().0
}

#[test]
fn friction_off_the_measurement_is_the_model() {
    let r = resolved(FrictionModel::None);
    for kind in SweepLoop::ALL {
        for axis in 0..2 {
            let rep = sweep(&r, kind, axis);
            assert!(rep.points.len() >= 25, "{}", rep.points.len());
            assert_eq!(rep.saturated_samples, 0, "{kind:?} {axis}");
            let mut worst = (0.0f64, 0.0f64, 1.0f64);
            for p in &rep.points {
                let dg = (p.gain_db - p.model_gain_db).abs();
                let dp = (p.phase_deg - p.model_phase_deg).abs();
                worst = (worst.0.max(dg), worst.1.max(dp), worst.2.min(p.coherence));
            }
            eprintln!(
                "{kind:?} axis {axis}: {} points {:.2}-{:.1} Hz, max |dG| {:.2e} dB, max |dphi| {:.2e} deg, min coherence {:.12}",
                rep.points.len(),
                rep.points[0].frequency_hz,
                rep.points.last().unwrap().frequency_hz,
                worst.0,
                worst.1,
                worst.2
            );
            assert!(worst.0 < 1e-6, "{kind:?} {axis}: gain error {} dB", worst.0);
            assert!(
                worst.1 < 1e-5,
                "{kind:?} {axis}: phase error {} deg",
                worst.1
            );
            assert!(
                worst.2 > 1.0 - 1e-9,
                "{kind:?} {axis}: coherence {}",
                worst.2
            );
            assert_eq!(rep.low_coherence_points, 0);
        }
    }
}

/// Coulomb and static friction are a fixed torque against the motion: the
/// smaller the motion the injection asks for, the larger their share of the
/// output (a describing function of Coulomb friction falls as `4 F_c / (pi A)`),
/// and the more of the output changes with the realization's phases. So with the
/// paper's static friction the coherence is below 1, falls as the amplitude
/// falls, and at a small amplitude leaves the trusted range, which the report
/// says in a note.
#[test]
fn friction_on_the_coherence_falls_with_the_amplitude_and_the_report_says_so() {
    let r = resolved(FrictionModel::Static);
    let at = |amplitude: f64| {
        let settings = SweepSettings {
            amplitude,
            ..SweepSettings::new(SweepLoop::Rate, 1, 1000.0)
        };
        run(&r, &settings).unwrap().0
    };
    let mean = |rep: &SweepReport| {
        rep.points.iter().map(|p| p.coherence).sum::<f64>() / rep.points.len() as f64
    };
    let (small, large) = (at(0.003), at(0.02));
    let (m_small, m_large) = (mean(&small), mean(&large));
    eprintln!(
        "static friction, elevation rate loop: mean coherence {m_small:.3} at 0.003 rad/s ({} low points), {m_large:.3} at 0.02 rad/s ({} low points)",
        small.low_coherence_points, large.low_coherence_points
    );
    assert!(
        m_large < 1.0 - 1e-6,
        "friction leaves a mark at 0.02 rad/s: {m_large}"
    );
    assert!(m_small < m_large - 0.05, "{m_small} vs {m_large}");
    assert!(small.low_coherence_points > small.points.len() / 4);
    assert!(
        small
            .notes
            .iter()
            .any(|n| n.contains("coherence below 0.95")),
        "{:?}",
        small.notes
    );
    assert!(large.max_gain_error_db.is_finite());
}
