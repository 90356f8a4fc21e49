//! Identification of a 60 s log at 1 kHz (60,000 samples): the `full` experiment
//! on the elevation axis of the paper's platform (58 s, padded to 60 s at rest),
//! simulated with encoder quantization and tachometer noise, then identified
//! (static model) and re-simulated against the log; and the same on the LuGre
//! plant with the LuGre model. Single-threaded throughout.
//! The target is under 2 s on one core.
//!
//! `cargo bench -p azel-identify --bench identify`

#[path = "../tests/common/mod.rs"]
mod common;

use azel_identify::experiment::ExperimentKind;
use azel_identify::identify::{Model, Options};
use azel_plant::{FrictionModel, PlatformParams};
use criterion::Criterion;

fn bench(c: &mut Criterion) {
    let truth = PlatformParams::paper(FrictionModel::Static);
    let mut e = common::design(ExperimentKind::Full, 1, &truth);
    let pad = 60_000usize.saturating_sub(e.command_v[0].len());
    for u in &mut e.command_v {
        u.extend(std::iter::repeat_n(0.0, pad));
    }
    let log = common::simulate_log(&e, &truth, 1, "bench");
    assert!(log.t_s.len() >= 60_000, "{} samples", log.t_s.len());
    let opts = Options {
        model: Model::Static,
        axes: [false, true],
        nominal: truth,
        confidence: 0.95,
    };
    let logs = [log];
    let mut g = c.benchmark_group("identify 60 s at 1 kHz");
    g.sample_size(10);
    g.bench_function("identify + re-simulate", |b| {
        b.iter(|| azel_identify::run(&logs, &opts).expect("identifies"))
    });
    g.bench_function("identify only", |b| {
        b.iter(|| azel_identify::identify::identify(&logs, &opts).expect("identifies"))
    });
    // The same experiment on the LuGre plant, identified with the LuGre model
    // (the output-error fit re-simulates the breakaway ramps and the presliding
    // sweep for every Jacobian column of every iteration).
    let truth_l = PlatformParams::paper(FrictionModel::Lugre);
    let mut e = common::design(ExperimentKind::Full, 1, &truth_l);
    let pad = 60_000usize.saturating_sub(e.command_v[0].len());
    for u in &mut e.command_v {
        u.extend(std::iter::repeat_n(0.0, pad));
    }
    let logs_l = [common::simulate_log(&e, &truth_l, 1, "bench-lugre")];
    let opts_l = Options {
        model: Model::Lugre,
        axes: [false, true],
        nominal: truth_l,
        confidence: 0.95,
    };
    g.bench_function("identify only, LuGre", |b| {
        b.iter(|| azel_identify::identify::identify(&logs_l, &opts_l).expect("identifies"))
    });
    g.finish();
}

fn main() {
    // A hand-written main: `criterion_group!` generates undocumented items.
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
