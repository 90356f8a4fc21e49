//! The built-in structural-mode scenarios against the design's sampled loop
//! models: without the notch the elevation cascade (the paper's rigid-axis
//! gains around the two-mass axis, tachometer on the load) has a closed-loop
//! pole outside the unit circle; with the notch the design proposes, every
//! pole is inside, and the proposal is the notch the scenario carries.

use azel_scenario::{builtin, resolve};

fn cascade_radius(name: &str) -> (f64, Vec<String>) {
    let s = builtin(name).unwrap().load().unwrap();
    let r = resolve(&s).unwrap();
    let a = r.analysis.expect("analysed");
    let l = a.axes[1]
        .loops
        .iter()
        .find(|l| l.name == "cascade_as_built")
        .expect("the cascade");
    (l.sampled_pole_radius, l.notes.clone())
}

#[test]
fn the_notch_restores_stability() {
    let (without, notes) = cascade_radius("elevation-mode");
    assert!(without > 1.0, "unstable without the notch: {without}");
    let proposal = notes
        .iter()
        .find(|n| n.starts_with("proposed notch"))
        .expect("a proposal");
    // The scenario's notch is the proposal (centre 123.3 Hz, 37.6 dB, 49.3 Hz).
    assert!(proposal.contains("centre_hz = 123.28"), "{proposal}");
    assert!(proposal.contains("depth_db = 37.6"), "{proposal}");
    assert!(proposal.contains("width_hz = 49.31"), "{proposal}");
    let (with, _) = cascade_radius("elevation-mode-notch");
    assert!(with < 1.0, "stable with the notch: {with}");
}

/// The position loops of a two-mass axis are modelled around it too (the
/// report's sampled PD and fine PID name the two-mass plant in their notes).
#[test]
fn the_position_loops_see_the_mode() {
    for name in ["elevation-mode", "elevation-mode-notch"] {
        let s = builtin(name).unwrap().load().unwrap();
        let a = resolve(&s).unwrap().analysis.expect("analysed");
        for l in a.axes[1]
            .loops
            .iter()
            .filter(|l| l.name.starts_with("position"))
        {
            eprintln!(
                "{name} {}: sampled max |z| = {:.6}",
                l.name, l.sampled_pole_radius
            );
            assert!(
                l.notes.iter().any(|n| n.contains("two-mass rate plant")),
                "{name} {}: {:?}",
                l.name,
                l.notes
            );
        }
    }
}
