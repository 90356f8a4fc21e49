//! Identification against independent truths: logs simulated on plants whose
//! parameters the identifier does not see, drawn away from the paper's defaults
//! (seeded ChaCha8), with encoder quantization (2^20 counts) and white tachometer
//! noise (2e-4 rad/s). The experiment is designed on a guessed plant (every
//! parameter off by up to 15 %), as an engineer would. The equation of motion is
//! `J a = R K_tau u - F(v)`; a consistent estimator of it must recover the
//! simulated plant's `J`, `F_c`, `F_v` to the noise level, `F_s` to the breakaway
//! detection's resolution, and its intervals must cover the truth at about their
//! stated rate. The coverage is counted and printed (`--nocapture`). The same for
//! 20 LuGre plants identified with the LuGre model, whose `sigma_0`, `sigma_1`
//! the presliding sweep and the breakaway ramps must give within 30 %.

mod common;

use azel_identify::experiment::ExperimentKind;
use azel_identify::identify::{Estimate, Model, Options};
use azel_plant::{FrictionModel, PlatformParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Coverage counts per parameter kind.
#[derive(Default)]
struct Coverage {
    rows: Vec<(&'static str, usize, usize)>,
}

impl Coverage {
    fn count(&mut self, name: &'static str, e: &Estimate, truth: f64) {
        let Some(c) = e.covers(truth) else { return };
        match self.rows.iter_mut().find(|r| r.0 == name) {
            Some(r) => {
                r.1 += usize::from(c);
                r.2 += 1;
            }
            None => self.rows.push((name, usize::from(c), 1)),
        }
    }
}

fn identify_one(
    truth: &PlatformParams,
    guessed: &PlatformParams,
    axis: usize,
    seed: u64,
    model: Model,
) -> azel_identify::Identification {
    let e = common::design(ExperimentKind::Full, axis, guessed);
    let log = common::simulate_log(&e, truth, seed, &format!("plant-{seed}"));
    let mut axes = [false; 2];
    axes[axis] = true;
    let opts = Options {
        model,
        axes,
        nominal: *guessed,
        confidence: 0.95,
    };
    azel_identify::run(&[log], &opts).unwrap_or_else(|e| panic!("seed {seed} axis {axis}: {e}"))
}

/// Identifies 20 random plants of `friction` (both axes) with `model` and checks
/// the tolerances; prints the worst errors and the coverage; returns the
/// coverage rows.
fn twenty_random_plants(friction: FrictionModel, model: Model) -> Coverage {
    let mut cov = Coverage::default();
    let mut worst = [0.0f64; 6];
    let mut failures: Vec<String> = Vec::new();
    let mut time = std::time::Duration::ZERO;
    // Sum of signed relative F_s errors, of relative interval half-widths, count.
    let mut fs_bias = (0.0, 0.0, 0.0);
    macro_rules! check {
        ($c:expr, $($f:tt)*) => {
            let ok: bool = $c;
            if !ok {
                failures.push(format!($($f)*));
            }
        };
    }
    for seed in 0..20u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
        let truth = common::random_plant(&mut rng, friction);
        let guessed = common::guess(&mut rng, &truth);
        for axis in 0..2 {
            let t0 = std::time::Instant::now();
            let id = identify_one(&truth, &guessed, axis, seed, model);
            time += t0.elapsed();
            let a = &id.axes[0];
            let t = truth.axes()[axis];
            let j = if axis == 0 {
                truth.inertia.azimuth_kg_m2(0.0)
            } else {
                truth.inertia.iyy2_kg_m2
            };
            let ctx = format!("seed {seed} axis {axis}");
            let ej = common::rel(a.inertia_kg_m2.value, j);
            check!(ej < 0.02, "{ctx}: J {} vs {j}", a.inertia_kg_m2.value);
            worst[0] = worst[0].max(ej);
            cov.count("inertia", &a.inertia_kg_m2, j);
            for (s, ts) in [
                (&a.positive, &t.friction.positive),
                (&a.negative, &t.friction.negative),
            ] {
                let ec = common::rel(s.coulomb_nm.value, ts.coulomb_nm);
                let ev = common::rel(s.viscous_nm_s_per_rad.value, ts.viscous_nm_s_per_rad);
                let es = common::rel(s.static_nm.value, ts.static_nm);
                check!(
                    ec < 0.05,
                    "{ctx}: F_c {} vs {}",
                    s.coulomb_nm.value,
                    ts.coulomb_nm
                );
                check!(
                    ev < 0.05,
                    "{ctx}: F_v {} vs {}",
                    s.viscous_nm_s_per_rad.value,
                    ts.viscous_nm_s_per_rad
                );
                check!(
                    es < 0.10,
                    "{ctx}: F_s {} vs {}",
                    s.static_nm.value,
                    ts.static_nm
                );
                worst[1] = worst[1].max(ec);
                worst[2] = worst[2].max(ev);
                worst[3] = worst[3].max(es);
                cov.count("coulomb", &s.coulomb_nm, ts.coulomb_nm);
                cov.count("viscous", &s.viscous_nm_s_per_rad, ts.viscous_nm_s_per_rad);
                cov.count("static", &s.static_nm, ts.static_nm);
                if s.static_nm.covers(ts.static_nm) == Some(false) {
                    println!(
                        "{ctx}: F_s {:.5} [{:.5}, {:.5}] misses {:.5}",
                        s.static_nm.value,
                        s.static_nm.low.unwrap_or(f64::NAN),
                        s.static_nm.high.unwrap_or(f64::NAN),
                        ts.static_nm
                    );
                }
                fs_bias.0 += s.static_nm.value / ts.static_nm - 1.0;
                fs_bias.1 += s
                    .static_nm
                    .high
                    .zip(s.static_nm.low)
                    .map_or(0.0, |(h, l)| 0.5 * (h - l) / ts.static_nm);
                fs_bias.2 += 1.0;
                if s.stribeck_s_per_rad.excited {
                    let eb = common::rel(s.stribeck_s_per_rad.value, ts.stribeck_s_per_rad);
                    check!(
                        eb < 0.30,
                        "{ctx}: B {} vs {}",
                        s.stribeck_s_per_rad.value,
                        ts.stribeck_s_per_rad
                    );
                    cov.count("stribeck", &s.stribeck_s_per_rad, ts.stribeck_s_per_rad);
                    if s.stribeck_s_per_rad.covers(ts.stribeck_s_per_rad) == Some(false) {
                        println!(
                            "{ctx}: B {:.1} [{:.1}, {:.1}] misses {:.1}",
                            s.stribeck_s_per_rad.value,
                            s.stribeck_s_per_rad.low.unwrap_or(f64::NAN),
                            s.stribeck_s_per_rad.high.unwrap_or(f64::NAN),
                            ts.stribeck_s_per_rad
                        );
                    }
                }
            }
            if model == Model::Lugre {
                let l = &t.friction.lugre;
                for (name, e, truth_value, w) in [
                    ("sigma0", a.sigma0_nm_per_rad, l.sigma0_nm_per_rad, 4),
                    ("sigma1", a.sigma1_nm_s_per_rad, l.sigma1_nm_s_per_rad, 5),
                ] {
                    let e = e.expect("LuGre estimates");
                    if e.excited {
                        let r = common::rel(e.value, truth_value);
                        check!(r < 0.30, "{ctx}: {name} {} vs {truth_value}", e.value);
                        worst[w] = worst[w].max(r);
                        cov.count(name, &e, truth_value);
                    } else {
                        println!("{ctx}: {name} not excited ({} vs {truth_value})", e.value);
                    }
                }
            }
            // Re-simulation of the identified plant reproduces the log.
            let fit = &id.fit[0];
            check!(
                fit.rate_nrmse < 0.02,
                "{ctx}: rate NRMSE {}",
                fit.rate_nrmse
            );
        }
    }
    println!(
        "{model:?}: worst relative errors: J {:.3} %, F_c {:.3} %, F_v {:.3} %, F_s {:.3} %, \
         sigma_0 {:.1} %, sigma_1 {:.1} %; identification {:.2} s per axis",
        100.0 * worst[0],
        100.0 * worst[1],
        100.0 * worst[2],
        100.0 * worst[3],
        100.0 * worst[4],
        100.0 * worst[5],
        time.as_secs_f64() / 40.0
    );
    println!(
        "{model:?}: F_s mean signed error {:+.3} %, mean interval half-width {:.3} %",
        100.0 * fs_bias.0 / fs_bias.2,
        100.0 * fs_bias.1 / fs_bias.2
    );
    for (name, hit, n) in &cov.rows {
        println!(
            "{model:?}: 95 % interval coverage, {name}: {hit}/{n} = {:.0} %",
            100.0 * *hit as f64 / *n as f64
        );
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    cov
}

#[test]
fn twenty_random_static_plants_are_identified_within_tolerance() {
    let cov = twenty_random_plants(FrictionModel::Static, Model::Static);
    // The intervals cover at about their rate: at least 80 % over these draws (95 %
    // nominal; the binomial spread of ~40-80 draws and the model error of the
    // trapezoid friction integral are allowed for). Measured: J 100 %, F_c 91 %,
    // F_v 95 %, F_s 94 % (mean error -0.02 %; located once only, with the B fitted
    // at the late detected F_s, it read +0.09 % and covered 76 %), B 89 %.
    for (name, hit, n) in &cov.rows {
        if ["inertia", "coulomb", "viscous", "static", "stribeck"].contains(name) {
            assert!(*hit as f64 >= 0.8 * *n as f64, "{name} coverage {hit}/{n}");
        }
    }
}

#[test]
fn twenty_random_lugre_plants_are_identified_within_tolerance() {
    let cov = twenty_random_plants(FrictionModel::Lugre, Model::Lugre);
    // Every interval covers at about its rate (at least 80 % of these draws, as
    // above). Measured: J 88 %, F_c 96 %, F_v 96 %, F_s 96 %, B 95 %, sigma_0 98 %,
    // sigma_1 95 %. F_s and B covered 53 % and 42 % while the output error's
    // intervals left out the error of the J, F_c, F_v it holds (now propagated:
    // `fit::newey_west_propagated`).
    for (name, hit, n) in &cov.rows {
        assert!(*hit as f64 >= 0.8 * *n as f64, "{name} coverage {hit}/{n}");
    }
}

#[test]
fn the_papers_azimuth_is_identified_as_asymmetric() {
    // F_c+ = 5, F_c- = 50 N m (the paper's azimuth), the rest of the paper's table,
    // a Stribeck speed of 5 mrad/s.
    let mut truth = PlatformParams::paper(FrictionModel::Static);
    for s in [
        &mut truth.azimuth.friction.positive,
        &mut truth.azimuth.friction.negative,
    ] {
        s.stribeck_s_per_rad = 200.0;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let guessed = common::guess(&mut rng, &truth);
    let id = identify_one(&truth, &guessed, 0, 7, Model::Static);
    let a = &id.axes[0];
    let (p, n) = (&a.positive, &a.negative);
    assert!(
        common::rel(p.coulomb_nm.value, 5.0) < 0.05,
        "F_c+ {}",
        p.coulomb_nm.value
    );
    assert!(
        common::rel(n.coulomb_nm.value, 50.0) < 0.05,
        "F_c- {}",
        n.coulomb_nm.value
    );
    assert!(
        common::rel(p.static_nm.value, 6.0) < 0.10,
        "F_s+ {}",
        p.static_nm.value
    );
    assert!(
        common::rel(n.static_nm.value, 52.0) < 0.10,
        "F_s- {}",
        n.static_nm.value
    );
    assert!(common::rel(p.viscous_nm_s_per_rad.value, 61.0) < 0.05);
    assert!(common::rel(n.viscous_nm_s_per_rad.value, 39.0) < 0.05);
    // Asymmetric: the two Coulomb intervals do not overlap.
    assert!(p.coulomb_nm.high.unwrap() < n.coulomb_nm.low.unwrap());
}
