//! A campaign run's memory is flat in simulated time, and cutting its trace
//! changes no record.
//!
//! A campaign never writes a run's trace, and the metrics of an inertial run
//! without mission segments read only its last row (every other statistic is
//! accumulated per sample: `azel_sim::metrics::reads_trace_rows`). So
//! [`azel_campaign::run::untraced`] keeps the first and last rows only, and then
//! (1) the record of a run is bit for bit the record of the same run with the
//! scenario's full 100 Hz trace, (2) the engine's memory estimate
//! ([`azel_sim::estimate`]) is the same for every duration, and (3) so is the
//! heap a simulation really allocates at its peak (a counting allocator: the
//! allocations of a run are deterministic, so the peak is an exact number, not a
//! timing). As the control, the full trace's peak grows with the duration by at
//! least the estimate's growth (its rows of 21 `f64`).
//!
//! One test function: the allocator counts every thread of this binary.

// A counting global allocator must implement the unsafe GlobalAlloc trait; it only
// forwards to the system allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use azel_campaign::run::{self, untraced};
use azel_sim::RunSpec;

struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
// Forwards to the system allocator and tracks the bytes live and their peak.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(live, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

/// The bytes a call allocates at its peak above what was live before it.
fn peak_bytes<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let out = f();
    (PEAK.load(Ordering::Relaxed) - before, out)
}

#[test]
fn a_campaign_run_keeps_its_record_and_its_memory_is_flat_in_duration() {
    let text = r#"
name = "memory"
base = "fig10-inertial-lugre"
duration_s = 1.0
controllers = ["cascade"]
runs = 1
seed = 5
[[dispersion]]
parameter = "plant.*.friction.*.coulomb_nm"
distribution = "uniform"
width = 0.3
"#;
    let c = azel_campaign::spec::load_str(text, "memory.toml", None, None).unwrap();
    let k = &c.controllers[0];
    let s = azel_campaign::sample::sample(&c, 0);
    let scenario = s.scenario.as_ref().unwrap();
    let mut cut_peaks = Vec::new();
    let mut full = Vec::new();
    for duration_s in [0.5, 1.0, 2.0, 4.0] {
        let mut spec: RunSpec = k.resolved.spec_on(scenario);
        spec.duration_s = duration_s;
        let mut cut = spec.clone();
        untraced(&mut cut);
        let cost = azel_sim::estimate(&cut).unwrap();
        assert_eq!(cost.trace_rows, 3, "{duration_s} s: first, last, spare");
        assert_eq!(cost.trace_bytes, 3 * azel_sim::estimate::TRACE_ROW_BYTES);
        let (cut_peak, cut_out) = peak_bytes(|| azel_sim::simulate(&cut));
        let (full_peak, full_out) = peak_bytes(|| azel_sim::simulate(&spec));
        let cut_rec = run::result(k, cut_out);
        assert_eq!(cut_rec, run::result(k, full_out), "{duration_s} s");
        assert_eq!(cut_rec.outcome, run::Outcome::Ran);
        cut_peaks.push((duration_s, cut_peak));
        full.push((
            duration_s,
            full_peak,
            azel_sim::estimate(&spec).unwrap().trace_bytes,
        ));
    }
    for w in cut_peaks.windows(2) {
        assert_eq!(
            w[0].1, w[1].1,
            "peak heap of the cut run at {} s and {} s",
            w[0].0, w[1].0
        );
    }
    for w in full.windows(2) {
        let (grown, estimated) = (w[1].1 - w[0].1, w[1].2 - w[0].2);
        assert!(
            estimated > 0 && grown >= estimated as usize,
            "full trace from {} s to {} s: peak grew {grown} B, the estimate {estimated} B",
            w[0].0,
            w[1].0
        );
    }
}
