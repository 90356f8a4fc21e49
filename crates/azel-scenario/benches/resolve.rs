//! What setting a paper scenario up costs before anything is simulated: the
//! paper's design (`resolve::paper_design`, eqs. 6-14 with every search and
//! check on the sampled loops) and the whole resolution (`resolve`: design,
//! then the analysis of the gains as configured and its warnings), for each of
//! the paper's built-in scenarios.
//!
//! Run with `cargo bench -p azel-scenario --bench resolve`.

use std::hint::black_box;

use criterion::Criterion;

/// The paper's scenarios (`azel paper`).
const PAPER: [&str; 4] = [
    "fig8-position-steps",
    "fig10-inertial-static",
    "fig10-inertial-lugre",
    "comparison-friction-comp-lugre",
];

fn resolve(c: &mut Criterion) {
    let mut g = c.benchmark_group("resolve");
    g.sample_size(20);
    for name in PAPER {
        let s = azel_scenario::builtin(name)
            .expect("a built-in")
            .load()
            .expect("loads");
        g.bench_function(format!("paper_design {name}"), |b| {
            b.iter(|| azel_scenario::resolve::paper_design(black_box(&s)).expect("designs"))
        });
        g.bench_function(format!("resolve (design + analysis) {name}"), |b| {
            b.iter(|| azel_scenario::resolve(black_box(&s)).expect("resolves"))
        });
    }
    g.finish();
}

fn main() {
    // A hand-written main: `criterion_group!` generates undocumented items.
    let mut c = Criterion::default().configure_from_args();
    resolve(&mut c);
    c.final_summary();
}
