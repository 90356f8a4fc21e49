//! Cost of the Fig. 6 phase-margin map: 200 x 200 gain pairs of the outer PI
//! loop (14) with K = 3.5, a = 0.95, a 20 Hz gyro with damping 0.7, and the
//! default 400-point frequency grid; and the same for the loop sampled at
//! 1 kHz with a 0.1 ms computation delay. Run: `cargo bench -p azel-design --bench phase_map`.

use azel_design::map::sampled_phase_margin_map;
use azel_design::map::{GainRange, MapSpec, phase_margin_map};
use azel_design::paper::{GyroLoop, SampledGyroLoop};
use criterion::Criterion;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let g = GyroLoop::new(3.5, 0.95, 2.0 * std::f64::consts::PI * 20.0, 0.7).expect("valid loop");
    let spec = MapSpec::new(
        GainRange {
            min: 0.25,
            max: 55.0,
            count: 200,
        },
        GainRange {
            min: 1.0,
            max: 1500.0,
            count: 200,
        },
    )
    .expect("valid spec");
    c.bench_function("phase_map_200x200", |b| {
        b.iter(|| phase_margin_map(black_box(&g), black_box(&spec)).expect("map"))
    });
    // The sampled map decides stability by eigenvalues where the D-decomposition says
    // it can change (about 1,100 tests for the 40,000 pairs); its margins need the
    // sampled plant evaluated exactly at every refinement step: slower, so fewer samples.
    let s = SampledGyroLoop::new(
        &g,
        azel_design::tf::Timing::new(1e-3, 1e-4).expect("0 <= d <= T"),
    )
    .expect("valid sampled loop");
    let mut group = c.benchmark_group("sampled");
    group.sample_size(10);
    group.bench_function("sampled_phase_map_200x200_1khz", |b| {
        b.iter(|| sampled_phase_margin_map(black_box(&s), black_box(&spec)).expect("map"))
    });
    group.finish();
}

// A hand-written main instead of `criterion_group!`, whose generated public
// function would trip the workspace's `missing_docs` lint.
fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
