//! What a measured frequency response costs: `azel sweep fig10-inertial-static
//! --loop stabilization --axis elevation` (the README's command) with its default
//! settings (30 lines from 0.5 Hz to 150 Hz, 2 periods, 4 phase realizations):
//! the injected simulation with the H1 estimate (`azel_sim::sweep::sweep`), and
//! the whole command's work (`azel_scenario::sweep::run`: the transient from the
//! model's slowest pole, the simulation and estimate, the model's response at
//! every line). The rate loop on the same axis for comparison.
//!
//! Run with `cargo bench -p azel-sim --bench sweep`.

use std::hint::black_box;
use std::time::Duration;

use azel_sim::sweep::{SweepLoop, SweepSettings, sweep};
use criterion::Criterion;

const NAME: &str = "fig10-inertial-static";

fn sweeps(c: &mut Criterion) {
    let scenario = azel_scenario::builtin(NAME)
        .expect("a built-in")
        .load()
        .expect("loads");
    let resolved = azel_scenario::resolve(&scenario).expect("resolves");
    let rate_hz = scenario.simulation.control_rate_hz;
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    for kind in [SweepLoop::Stabilization, SweepLoop::Rate] {
        let settings = SweepSettings::new(kind, 1, rate_hz);
        // The transient the command would choose, so both measure the same run.
        let (_, m) = azel_scenario::sweep::run(&resolved, &settings).expect("sweeps");
        let fixed = m.settings;
        g.bench_function(format!("simulate + H1 {} elevation", kind.name()), |b| {
            b.iter(|| sweep(black_box(&resolved.spec), &fixed).expect("sweeps"))
        });
        g.bench_function(
            format!("azel sweep {} elevation (with model)", kind.name()),
            |b| {
                b.iter(|| {
                    azel_scenario::sweep::run(black_box(&resolved), &settings).expect("sweeps")
                })
            },
        );
    }
    g.finish();
}

fn main() {
    // A hand-written main: `criterion_group!` generates undocumented items.
    let mut c = Criterion::default().configure_from_args();
    sweeps(&mut c);
    c.final_summary();
}
