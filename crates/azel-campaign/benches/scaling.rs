//! How a run's and a campaign's cost scale (issue 14, goal 5): linear in the
//! simulated time and in the number of runs, memory flat in simulated time when
//! the trace is cut to what the metrics read.
//!
//! 1. The paper's LuGre inertial scenario (`fig10-inertial-lugre`, the cascade,
//!    one sampled plant of `paper-robustness`) for 10, 20, 40 and 80 s: wall and
//!    CPU time per simulated second (best of 3) and the peak heap of one
//!    simulation, with the scenario's 100 Hz trace (what `azel run` records:
//!    linear in the duration, 16.8 kB/s) and with the trace a campaign keeps
//!    (first and last rows, [`azel_campaign::run::untraced`]: flat).
//! 2. `paper-robustness` cut to 10 s, campaigns of 10, 20 and 40 runs (2
//!    simulations each) on 1 and on 2 threads: time per run, the parallel
//!    efficiency `T_1 / (2 T_2)`, and the peak heap (the records kept for the
//!    summary, about 3 kB per run, are the only part that grows).
//!
//! It prints and asserts nothing about time (the machine is shared; tests never
//! time). Peak heap comes from a counting global allocator (bytes live). CPU time
//! is the time on a CPU of the calling thread and the pool's workers
//! (`/proc/thread-self/schedstat`, ns, read on each): on a
//! shared machine the wall-time efficiency is the other users' as much as ours,
//! while CPU ms per run on 2 threads against 1 shows what the threads cost each
//! other (contention, a shared cache).
//!
//! `cargo bench -p azel-campaign --bench scaling`

// A counting global allocator must implement the unsafe GlobalAlloc trait; it only
// forwards to the system allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use azel_campaign::run::{self, RunOptions};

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

/// This thread's time on a CPU, s (`/proc/thread-self/schedstat`, ns).
fn thread_cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .map_or(f64::NAN, |ns| ns as f64 * 1e-9)
}

/// The time on a CPU of this thread and of every thread of `pool`, s.
fn cpu_time_s(pool: &rayon::ThreadPool) -> f64 {
    thread_cpu_s() + pool.broadcast(|_| thread_cpu_s()).iter().sum::<f64>()
}

/// Wall time, CPU time (s) and peak heap above the live bytes before (B) of one call.
fn measure<T>(pool: &rayon::ThreadPool, f: impl FnOnce() -> T) -> (f64, f64, usize, T) {
    let (c0, t0) = (cpu_time_s(pool), Instant::now());
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let out = f();
    let peak = PEAK.load(Ordering::Relaxed) - before;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_time_s(pool) - c0;
    (wall, cpu, peak, out)
}

fn campaign(runs: u64, controllers: &str) -> azel_campaign::Campaign {
    let text = azel_campaign::builtin::builtin("paper-robustness")
        .expect("the built-in campaign")
        .text
        .replace("runs = 1000", &format!("runs = {runs}\nduration_s = 10.0"))
        .replace(
            "controllers = [\"cascade\", \"friction-compensation\"]",
            controllers,
        );
    azel_campaign::spec::load_str(&text, "scaling", None, None).expect("loads")
}

fn durations() {
    // No workers: the simulations run on this thread.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let c = campaign(1, "controllers = [\"cascade\"]");
    let k = &c.controllers[0];
    let s = azel_campaign::sample::sample(&c, 0);
    let scenario = s.scenario.as_ref().expect("a valid sample");
    println!("paper scenario (cascade, one sampled plant) against simulated time, best of 3:");
    println!(
        "  {:>6}  {:>22}  {:>22}  {:>12}  {:>12}",
        "sim s", "wall ms per sim s", "CPU ms per sim s", "peak heap kB", "(100 Hz trace)"
    );
    for duration_s in [10.0, 20.0, 40.0, 80.0] {
        let mut full = k.resolved.spec_on(scenario);
        full.duration_s = duration_s;
        let mut cut = full.clone();
        run::untraced(&mut cut);
        let (mut wall, mut cpu, mut peak_cut, mut peak_full) = (f64::INFINITY, f64::INFINITY, 0, 0);
        for _ in 0..3 {
            let (w, c, p, out) = measure(&pool, || azel_sim::simulate(&cut));
            out.expect("the run completes");
            (wall, cpu, peak_cut) = (wall.min(w), cpu.min(c), p);
        }
        let (_, _, p, out) = measure(&pool, || azel_sim::simulate(&full));
        out.expect("the run completes");
        peak_full = peak_full.max(p);
        println!(
            "  {duration_s:>6.0}  {:>22.3}  {:>22.3}  {:>12.1}  {:>12.1}",
            1e3 * wall / duration_s,
            1e3 * cpu / duration_s,
            peak_cut as f64 / 1e3,
            peak_full as f64 / 1e3
        );
    }
}

fn campaigns() {
    println!("paper-robustness cut to 10 s (2 simulations per run), against runs:");
    println!(
        "  {:>5}  {:>8}  {:>16}  {:>16}  {:>16}  {:>11}  {:>12}",
        "runs",
        "threads",
        "wall ms per run",
        "CPU ms per run",
        "T_1 / (2 T_2)",
        "peak heap kB",
        "per run kB"
    );
    for runs in [10, 20, 40] {
        let c = campaign(
            runs,
            "controllers = [\"cascade\", \"friction-compensation\"]",
        );
        let mut one = f64::NAN;
        for threads in [1, 2] {
            let dir = tempfile::tempdir().expect("a temporary folder");
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool");
            // `run` without `threads` works in the pool it is called from.
            let o = RunOptions::default();
            let (wall, cpu, peak, out) = measure(&pool, || {
                pool.install(|| run::run(&c, dir.path(), &o, &|_| {}))
            });
            let report = out.expect("the campaign runs");
            assert_eq!(report.ran, runs);
            if threads == 1 {
                one = wall;
            }
            let efficiency = if threads == 2 {
                format!("{:.2}", one / (2.0 * wall))
            } else {
                "-".into()
            };
            println!(
                "  {runs:>5}  {threads:>8}  {:>16.1}  {:>16.1}  {efficiency:>16}  {:>11.1}  {:>12.2}",
                1e3 * wall / runs as f64,
                1e3 * cpu / runs as f64,
                peak as f64 / 1e3,
                peak as f64 / 1e3 / runs as f64
            );
        }
    }
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument would mean nothing here.
    durations();
    campaigns();
}
