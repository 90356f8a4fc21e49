//! The azimuth inertia's elevation dependence, eq. (2):
//! `J_psi(theta) = (I_zz1 + I_zz2) + (I_xx2 - I_zz2) sin^2 theta`. Logs of the
//! azimuth experiment at two elevations determine the sum and the difference (and
//! only those: eq. (2) holds `I_zz1` and `I_zz2` only as their sum), so the
//! identified plant must reproduce the true azimuth inertia at every elevation,
//! not only at the logged ones; one elevation determines only `J_psi` there, and
//! the identifier must say so. Plants drawn as in `random_plants.rs` (encoder
//! quantization, tachometer noise).

mod common;

use azel_identify::experiment::ExperimentKind;
use azel_identify::identify::{Model, Options};
use azel_plant::FrictionModel;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn logs_at_two_elevations_split_the_azimuth_inertia() {
    let mut covered = (0, 0);
    for seed in 0..5u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(2000 + seed);
        let truth = common::random_plant(&mut rng, FrictionModel::Static);
        let guessed = common::guess(&mut rng, &truth);
        let e = common::design(ExperimentKind::Full, 0, &guessed);
        let logs = [0.0, 0.9].map(|el| {
            common::simulate_log_at(&e, &truth, seed, &format!("plant-{seed}-el{el}"), el)
        });
        let opts = Options {
            model: Model::Static,
            axes: [true, false],
            nominal: guessed,
            confidence: 0.95,
        };
        let id = azel_identify::run(&logs, &opts).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let a = &id.axes[0];
        let split = a.inertia_split.as_ref().expect("azimuth has a split");
        assert!(split.identifiable, "seed {seed}: {}", split.reason);
        let ti = truth.inertia;
        let sum = split.izz1_plus_izz2_kg_m2.expect("sum");
        let diff = split.ixx2_minus_izz2_kg_m2.expect("difference");
        let (ts, td) = (ti.izz1_kg_m2 + ti.izz2_kg_m2, ti.ixx2_kg_m2 - ti.izz2_kg_m2);
        assert!(
            common::rel(sum.value, ts) < 0.02,
            "seed {seed}: sum {} vs {ts}",
            sum.value
        );
        assert!(
            (diff.value - td).abs() < 0.03 * ts,
            "seed {seed}: difference {} vs {td}",
            diff.value
        );
        for (e, t) in [(sum, ts), (diff, td)] {
            covered.0 += usize::from(e.covers(t).expect("an interval"));
            covered.1 += 1;
        }
        // The written plant moves as the true one at every elevation.
        for el in [0.0, 0.45, 0.9, 1.3] {
            let (j, tj) = (id.plant.inertia.azimuth_kg_m2(el), ti.azimuth_kg_m2(el));
            assert!(
                common::rel(j, tj) < 0.02,
                "seed {seed} at {el} rad: {j} vs {tj}"
            );
        }
    }
    println!(
        "95 % intervals of the sum and difference cover: {}/{}",
        covered.0, covered.1
    );
    assert!(covered.0 * 10 >= covered.1 * 7, "coverage {covered:?}");
}

#[test]
fn one_elevation_leaves_the_split_open_and_says_why() {
    let mut rng = ChaCha8Rng::seed_from_u64(2100);
    let truth = common::random_plant(&mut rng, FrictionModel::Static);
    let guessed = common::guess(&mut rng, &truth);
    let e = common::design(ExperimentKind::Full, 0, &guessed);
    let log = common::simulate_log_at(&e, &truth, 1, "one", 0.3);
    let opts = Options {
        model: Model::Static,
        axes: [true, false],
        nominal: guessed,
        confidence: 0.95,
    };
    let id = azel_identify::run(&[log], &opts).expect("identifies");
    let a = &id.axes[0];
    let split = a.inertia_split.as_ref().expect("azimuth has a split");
    assert!(!split.identifiable);
    assert!(split.reason.contains("two elevations"), "{}", split.reason);
    // The effective inertia at the logged elevation is still right.
    let tj = truth.inertia.azimuth_kg_m2(0.3);
    assert!(common::rel(a.inertia_kg_m2.value, tj) < 0.02);
    assert!(common::rel(id.plant.inertia.azimuth_kg_m2(0.3), tj) < 0.02);
}
