//! The sampled Fig. 6 maps of the built-in scenarios against independent truths.
//!
//! 1. The fast map (`azel_design::map::sampled_phase_margin_map`: closed-loop
//!    eigenvalues only where the D-decomposition says stability can change)
//!    equals, on every pixel, the map that tests the closed-loop eigenvalues of
//!    every pair (kept here), with the same margins bit for bit: the paper
//!    scenarios (rigid axes, the (14) model as today) and `elevation-mode(-notch)`
//!    (the loop as run, with the two-mass axis and the notch).
//! 2. On `elevation-mode` the paper's gain pair is unstable on the map, on
//!    `elevation-mode-notch` stable, as the sampled closed-loop poles of the
//!    cascade as built say (`loops::rate_loops_filtered`, computed by the design
//!    report); the map's margin there equals the report's margin of that loop,
//!    evaluated directly from its own frequency response.

use azel_design::loops::SampledOuterLoop;
use azel_design::map::{
    GainRange, MapSpec, PhaseMap, SampledPiLoop, pi_phase_margin_map, sampled_phase_margin_map,
};
use azel_design::margins::FreqGrid;
use azel_design::paper::{GyroLoop, SampledGyroLoop};
use azel_design::report::{AxisReport, PlatformReport};
use azel_design::tf::Timing;
use azel_scenario::builtin;
use azel_testing::assert_close;

fn report(name: &str) -> (PlatformReport, azel_plant::sensors::GyroParams) {
    let s = builtin(name)
        .unwrap_or_else(|| panic!("no built-in {name}"))
        .load()
        .expect("loads");
    let r = azel_scenario::resolve(&s).expect("resolves");
    (r.analysis.expect("analysed"), s.sensors.gyro)
}

/// The (14) model the report draws for axis `a` (`azel_report::design::fig6_maps`).
fn eq14_model(a: &AxisReport, gyro: &azel_plant::sensors::GyroParams) -> (GyroLoop, &'static str) {
    let (wg, dg) = (gyro.natural_frequency_rad_s(), gyro.damping);
    if a.loops.iter().any(|l| l.name == "friction_comp") {
        let g = GyroLoop::new(a.position_plant.k, a.position_plant.a, wg, dg).unwrap();
        return (g, "friction_comp");
    }
    let wb = a
        .loops
        .iter()
        .find(|l| l.name == "inner_rate_pi")
        .and_then(|l| l.continuous.bandwidth_rad_s)
        .unwrap();
    (GyroLoop::new(wb, wb, wg, dg).unwrap(), "cascade_as_built")
}

/// The report's automatic ranges (`azel_report::design::write_map`) with `n` points.
fn auto_spec(g: &GyroLoop, n: usize) -> MapSpec {
    let (_, kp_hi) = g.kp_range();
    let (kp0, kp1) = (kp_hi / n as f64, 0.999 * kp_hi);
    let ki_top = (0..=50)
        .filter_map(|k| g.ki_max(kp0 + (kp1 - kp0) * f64::from(k) / 50.0))
        .fold(0.0f64, f64::max);
    MapSpec::new(
        GainRange {
            min: kp0,
            max: kp1,
            count: n,
        },
        GainRange {
            min: 1.1 * ki_top / n as f64,
            max: 1.1 * ki_top,
            count: n,
        },
    )
    .unwrap()
}

/// The per-pixel map: the closed-loop eigenvalues at every pair.
fn per_pixel(l: &dyn SampledPiLoop, spec: &MapSpec) -> PhaseMap {
    let t = l.sample_time_s();
    let freq = FreqGrid::log(
        spec.freq.omega_min_rad_s(),
        spec.freq
            .omega_max_rad_s()
            .min(0.9999 * std::f64::consts::PI / t),
        spec.freq.points(),
    )
    .unwrap();
    pi_phase_margin_map(
        |w| l.plant_freq_response(w),
        |w| {
            let z = nalgebra::Complex::from_polar(1.0, w * t);
            nalgebra::Complex::new(t, 0.0) / (z - 1.0)
        },
        |kp, ki| l.is_stable(kp, ki),
        &MapSpec { freq, ..*spec },
    )
    .unwrap()
}

fn timing_of(rep: &PlatformReport, a: &AxisReport) -> Timing {
    Timing::new(rep.sample_time_s, rep.computation_delay_s)
        .and_then(|t| t.with_current_loop(a.current_loop_bandwidth_hz))
        .unwrap()
}

fn assert_same(fast: &PhaseMap, slow: &PhaseMap, what: &str) {
    assert_eq!(fast.stable, slow.stable, "{what}: stability");
    for (i, (a, b)) in fast
        .phase_margin_deg
        .iter()
        .zip(&slow.phase_margin_deg)
        .enumerate()
    {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{what}: pixel {i}: {a} vs {b}"
        );
    }
}

#[test]
fn fast_sampled_map_equals_the_per_pixel_eigenvalue_map() {
    for name in [
        "fig10-inertial-lugre",
        "fig10-inertial-static",
        "comparison-friction-comp-lugre",
        "elevation-mode",
        "elevation-mode-notch",
    ] {
        let (rep, gyro) = report(name);
        for a in &rep.axes {
            let (g, _) = eq14_model(a, &gyro);
            let spec = auto_spec(&g, 48);
            let what = format!("{name} {}", a.axis);
            let (fast, slow) = match &a.gyro_loop_as_run {
                Some(m) => (
                    sampled_phase_margin_map(m, &spec).unwrap(),
                    per_pixel(m, &spec),
                ),
                None => {
                    let sg = SampledGyroLoop::new(&g, timing_of(&rep, a)).unwrap();
                    (
                        sampled_phase_margin_map(&sg, &spec).unwrap(),
                        per_pixel(&sg, &spec),
                    )
                }
            };
            assert_same(&fast, &slow, &what);
            // The rigid axes of the paper scenarios keep the (14) model; the
            // elevation with its mode gets the loop as run.
            let modal = name.starts_with("elevation-mode") && a.axis == "elevation";
            assert_eq!(a.gyro_loop_as_run.is_some(), modal, "{what}");
            if !name.starts_with("elevation-mode") {
                assert!(fast.stable.iter().any(|&s| s), "{what}: nothing stable");
            }
        }
    }
}

/// The map's pixel at exactly the design point of the cascade as built.
fn design_pixel(m: &SampledOuterLoop, kp: f64, ki: f64) -> (bool, f64) {
    let spec = MapSpec::new(
        GainRange {
            min: kp,
            max: 2.0 * kp,
            count: 2,
        },
        GainRange {
            min: ki,
            max: 2.0 * ki,
            count: 2,
        },
    )
    .unwrap();
    let map = sampled_phase_margin_map(m, &spec).unwrap();
    (map.stable[0], map.phase_margin_deg[0])
}

#[test]
fn the_mode_makes_the_paper_pair_unstable_and_the_notch_restores_it() {
    for (name, want_stable) in [("elevation-mode", false), ("elevation-mode-notch", true)] {
        let (rep, _) = report(name);
        let el = rep.axes.iter().find(|a| a.axis == "elevation").unwrap();
        let casc = el
            .loops
            .iter()
            .find(|l| l.name == "cascade_as_built")
            .unwrap();
        let r = casc.region_sampled.unwrap();
        let m = el.gyro_loop_as_run.as_ref().expect("the loop as run");
        let (stable, pm) = design_pixel(m, r.kp, r.ki);
        // The report's closed-loop poles of loops::rate_loops_filtered.
        assert_eq!(casc.sampled_pole_radius < 1.0, want_stable, "{name}");
        assert_eq!(stable, want_stable, "{name}: the map at the paper pair");
        if want_stable {
            let direct = casc.sampled.phase_margin_deg.unwrap();
            assert_close("phase margin at the paper pair", pm, direct, 1e-6, 0.0);
        } else {
            assert!(pm.is_nan(), "{name}: {pm}");
        }
        // The azimuth (rigid, no filter) keeps the (14) model.
        let az = rep.axes.iter().find(|a| a.axis == "azimuth").unwrap();
        assert!(az.gyro_loop_as_run.is_none());
        // Every stable pixel's margin is `margins` of the same loop evaluated
        // directly, on the report's denser grid.
        let (g, _) = eq14_model(el, &gyro_of(name));
        let map = sampled_phase_margin_map(m, &auto_spec(&g, 12)).unwrap();
        let grid = FreqGrid::up_to_nyquist(1e-3, rep.sample_time_s, 4000).unwrap();
        let mut checked = 0;
        for (i, &ki) in map.ki.iter().enumerate() {
            for (j, &kp) in map.kp.iter().enumerate() {
                let v = map.at(j, i);
                if v.is_nan() {
                    continue;
                }
                let direct =
                    azel_design::margins::margins(|w| m.loop_freq_response(kp, ki, w), &grid);
                let d = direct.phase_margin_deg();
                if v.is_infinite() || d.is_infinite() {
                    assert_eq!(v, d, "{name} ({kp}, {ki})");
                } else {
                    assert_close("map vs margins", v, d, 1e-6, 0.0);
                }
                checked += 1;
            }
        }
        assert_eq!(checked > 0, want_stable, "{name}: {checked} stable pixels");
    }
}

fn gyro_of(name: &str) -> azel_plant::sensors::GyroParams {
    builtin(name).unwrap().load().unwrap().sensors.gyro
}

/// The friction-compensation law on an elevation with the same mode: the map and
/// the region check are on the loop as run (`loops::gyro_pi_filtered`), the map
/// still equal to the per-pixel one, its design pixel as stable as the report's
/// closed-loop poles of that loop say.
#[test]
fn friction_compensation_with_a_mode_is_mapped_as_run() {
    let mode = builtin("elevation-mode").unwrap().load().unwrap();
    let mut s = builtin("comparison-friction-comp-lugre")
        .unwrap()
        .load()
        .unwrap();
    s.plant.elevation.resonance = mode.plant.elevation.resonance;
    let rep = azel_scenario::resolve(&s).unwrap().analysis.unwrap();
    let el = rep.axes.iter().find(|a| a.axis == "elevation").unwrap();
    let m = el.gyro_loop_as_run.as_ref().expect("the loop as run");
    let fc = el.loops.iter().find(|l| l.name == "friction_comp").unwrap();
    let (g, _) = eq14_model(el, &s.sensors.gyro);
    let spec = auto_spec(&g, 40);
    assert_same(
        &sampled_phase_margin_map(m, &spec).unwrap(),
        &per_pixel(m, &spec),
        "friction compensation with a mode",
    );
    let r = fc.region_sampled.unwrap();
    let (stable, pm) = design_pixel(m, r.kp, r.ki);
    assert_eq!(stable, fc.sampled_pole_radius < 1.0);
    assert_eq!(stable, fc.sampled.stable);
    if stable {
        assert_close(
            "friction-comp phase margin",
            pm,
            fc.sampled.phase_margin_deg.unwrap(),
            1e-6,
            0.0,
        );
    }
    // The rigid azimuth keeps the (14) model.
    assert!(rep.axes[0].gyro_loop_as_run.is_none());
}
