//! Identification of a 60 s log at 1 kHz (60,000 samples): the `full` experiment
//! on the elevation axis of the paper's platform (58 s, padded to 60 s at rest),
//! simulated with encoder quantization and tachometer noise, then identified
//! (static model) and re-simulated against the log; and the same on the LuGre
//! plant with the LuGre model. Single-threaded throughout.
//! The target is under 2 s on one core. Before Criterion's wall-clock
//! groups, the best of three CPU times of this thread (`/proc/thread-self/schedstat`,
//! so other load on a shared machine does not count) is printed for each case.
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

/// This thread's CPU time, s: `/proc/thread-self/schedstat` (time on a CPU, ns) on
/// Linux; the wall clock elsewhere.
fn cpu_time_s(wall0: std::time::Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(|| wall0.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

/// The best of three CPU times of `f`, s (the least disturbed by other load).
fn best_of_three(mut f: impl FnMut()) -> f64 {
    let origin = std::time::Instant::now();
    (0..3)
        .map(|_| {
            let t0 = cpu_time_s(origin);
            f();
            cpu_time_s(origin) - t0
        })
        .fold(f64::INFINITY, f64::min)
}

/// Prints the CPU time of each case (see the module doc).
fn cpu_times() {
    for (friction, model, name) in [
        (FrictionModel::Static, Model::Static, "static"),
        (FrictionModel::Lugre, Model::Lugre, "LuGre"),
    ] {
        let truth = PlatformParams::paper(friction);
        let mut e = common::design(ExperimentKind::Full, 1, &truth);
        let pad = 60_000usize.saturating_sub(e.command_v[0].len());
        for u in &mut e.command_v {
            u.extend(std::iter::repeat_n(0.0, pad));
        }
        let logs = [common::simulate_log(&e, &truth, 1, "cpu")];
        let opts = Options {
            model,
            axes: [false, true],
            nominal: truth,
            confidence: 0.95,
        };
        let id = best_of_three(|| {
            azel_identify::identify::identify(&logs, &opts).expect("identifies");
        });
        let all = best_of_three(|| {
            azel_identify::run(&logs, &opts).expect("identifies");
        });
        println!(
            "CPU time, 60 s log at 1 kHz, {name}: identify {id:.3} s, identify + re-simulate {all:.3} s"
        );
    }
}

fn main() {
    // A hand-written main: `criterion_group!` generates undocumented items.
    cpu_times();
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
