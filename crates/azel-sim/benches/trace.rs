//! What writing `trace.csv` costs: the trace of `azel run fig10-inertial-lugre`
//! (160 s recorded at 100 Hz, 16,001 rows of 22 columns) written by
//! `Trace::write_csv` into memory, against the same file written by `write!`
//! per number (the writer before zmij's digits; the same bytes, which the
//! bench checks before timing).
//!
//! Run with `cargo bench -p azel-sim --bench trace`.

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Duration;

use azel_sim::trace::Trace;
use criterion::Criterion;

const NAME: &str = "fig10-inertial-lugre";

/// The trace as `write!` per number writes it (`Display` in [1e-5, 1e16) and
/// for zero and non-finite values, `LowerExp` outside).
fn with_write(trace: &Trace) -> Vec<u8> {
    let mut out = trace.columns().join(",");
    out.push('\n');
    for i in 0..trace.len() {
        for (j, &v) in trace.row(i).iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            let a = v.abs();
            let _ = if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
                write!(out, "{v}")
            } else {
                write!(out, "{v:e}")
            };
        }
        out.push('\n');
    }
    out.into_bytes()
}

fn traces(c: &mut Criterion) {
    let scenario = azel_scenario::builtin(NAME)
        .expect("a built-in")
        .load()
        .expect("loads");
    let out = azel_scenario::resolve(&scenario)
        .expect("resolves")
        .run()
        .expect("runs");
    let trace = out.trace;
    let mut ours = Vec::new();
    trace.write_csv(&mut ours).expect("writes");
    assert!(ours == with_write(&trace), "the writers disagree");
    let bytes = ours.len();
    let mut g = c.benchmark_group(format!(
        "trace.csv of {NAME} ({} rows x {} columns, {bytes} bytes)",
        trace.len(),
        trace.columns().len()
    ));
    g.sample_size(20)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("Trace::write_csv", |b| {
        b.iter(|| {
            let mut buf = Vec::with_capacity(bytes);
            black_box(&trace).write_csv(&mut buf).expect("writes");
            buf
        })
    });
    g.bench_function("write! per number", |b| {
        b.iter(|| with_write(black_box(&trace)))
    });
    g.finish();
}

fn main() {
    // A hand-written main: `criterion_group!` generates undocumented items.
    let mut c = Criterion::default().configure_from_args();
    traces(&mut c);
    c.final_summary();
}
