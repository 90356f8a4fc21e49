//! Benchmarks of the simulator, each reporting simulated seconds per wall second and
//! checking with a counting global allocator that the sample loop allocates nothing
//! after setup:
//! - the open-loop 2-axis plant of the paper (LuGre and static) over 160 s at the
//!   default step (0.5 ms, two steps per 1 kHz sample) under commands of a few volts
//!   (sines that reverse both axes), with derivative evaluations per second;
//! - the paper's 160 s inertial LuGre scenario (`fig10-inertial-lugre`) closed
//!   loop at its default step (one per sample, the command taking effect 0.1 ms
//!   into it): sensors, controller step and plant, as `simulate` runs it, and the
//!   whole `simulate` call (trace and metrics included);
//! - the same scenario with error sources on, each group's cost relative to the
//!   ideal run printed as a ratio of the best of several CPU times of interleaved
//!   runs (the thread's time on a CPU: the machine is shared) (issue 11's
//!   budget: every sensor error on costs at most 15 % more): the sensor errors
//!   (consumer-MEMS gyro, tachometer noise and ripple, encoder counts and
//!   interpolation error), the actuator errors (12-bit commands, torque ripple and
//!   cogging), both, and the timing models (a 2 kHz current loop and 5 us of
//!   sampling jitter, through `simulate`, against the ideal `simulate`);
//! - the sensor error models alone: the ideal loop with the sensor-errors
//!   group's sensing also computed at every sample and discarded, which
//!   separates what the models cost (noise draws, quantizers, ripple) from what
//!   the plant's response to them costs (the noise reverses the axes about ten
//!   times as often, each reversal a located event).
//!
//! Run: `cargo bench -p azel-sim --bench simulation`.

// A counting global allocator must implement the unsafe GlobalAlloc trait; it only
// forwards to the system allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use azel_plant::{BaseMotion, FrictionModel, PlatformParams, SensorParams};
use azel_scenario::builtin;
use azel_scenario::{InitialState, OpenLoop, Profile, Scenario, SimulationSettings};
use azel_sim::RunSpec;
use azel_sim::closed_loop::ClosedLoop;
use azel_sim::run::{CommandSource, integrator_for, realize_command};
use azel_sim::sensing::Sensing;
use criterion::Criterion;

struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);
// Forwards to the system allocator and counts allocations.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn scenario(friction: FrictionModel) -> Scenario {
    Scenario {
        name: "bench-open-loop".into(),
        description: String::new(),
        duration_s: 160.0,
        plant: PlatformParams::paper(friction),
        sensors: SensorParams::default(),
        base_motion: BaseMotion::PaperEq15,
        initial: InitialState {
            theta_rad: 0.4,
            ..Default::default()
        },
        simulation: SimulationSettings::default(),
        open_loop: Some(OpenLoop {
            azimuth: Profile::Sine {
                amplitude: 2.0,
                frequency_hz: 0.2,
                phase_rad: 0.0,
                offset: 0.0,
            },
            elevation: Profile::Sine {
                amplitude: 1.5,
                frequency_hz: 0.3,
                phase_rad: 0.0,
                offset: 0.0,
            },
        }),
        control: None,
    }
}

/// The bare sample loop (no trace), as the closed loop will run it.
fn run_loop(s: &Scenario) -> u64 {
    let ol = s.open_loop.clone().unwrap();
    let r = azel_scenario::resolve(s).unwrap();
    let mut it = integrator_for(&r.spec);
    let period = s.simulation.sample_period_s();
    let steps = s.simulation.steps_per_sample();
    let n = (s.duration_s / period).round() as u64;
    let before = ALLOCS.load(Ordering::Relaxed);
    for k in 0..n {
        let t = k as f64 * period;
        it.advance([ol.azimuth.at(t), ol.elevation.at(t)], t, steps)
            .unwrap();
    }
    let allocs = ALLOCS.load(Ordering::Relaxed) - before;
    black_box(it.state());
    assert_eq!(allocs, 0, "the sample loop allocated {allocs} times");
    it.stats().derivative_evaluations
}

/// Turns on the sensor errors besides the gyro's (the consumer-MEMS scenario
/// carries those).
fn sensor_errors_on(s: &mut Scenario) {
    s.sensors.tachometer.noise_density_rad_s_per_rt_hz = 1e-4;
    s.sensors.tachometer.ripple_fraction = 0.02;
    s.sensors.tachometer.ripple_cycles_per_rev = 36.0;
    s.sensors.encoder.counts_per_rev = 1 << 18;
    s.sensors.encoder.lines_per_rev = 4096;
    s.sensors.encoder.interpolation_error_rad = 5e-6;
    s.sensors.encoder.interpolation_harmonic = 2;
}

/// Turns on the actuator errors: command resolution, torque ripple, cogging.
fn actuator_errors_on(s: &mut Scenario) {
    for axis in [&mut s.plant.azimuth, &mut s.plant.elevation] {
        axis.actuator.command_bits = 12;
        axis.actuator.torque_ripple_fraction = 0.02;
        axis.actuator.torque_ripple_cycles_per_rev = 24.0;
        axis.actuator.cogging_amplitude_nm = 0.005;
        axis.actuator.cogging_cycles_per_rev = 48.0;
    }
}

/// The closed sample loop of a scenario (no trace): sensors, controller, plant,
/// each command taking effect after the computation delay as `simulate` applies
/// it.
fn run_closed_loop(s: &RunSpec) -> f64 {
    run_closed_loop_measuring(s, None)
}

/// The closed loop of `spec`; with `errors`, that scenario's sensing is
/// computed at every sample as well and discarded: the cost of the sensor error
/// models themselves (noise draws, quantizers, ripple), the plant and the loop
/// unchanged.
fn run_closed_loop_measuring(spec: &RunSpec, errors: Option<&RunSpec>) -> f64 {
    let mut cl = ClosedLoop::new(spec.closed_loop().unwrap()).unwrap();
    let mut it = integrator_for(spec);
    let mut sensing = Sensing::new(spec).unwrap();
    let mut erroneous = errors.map(|e| (Sensing::new(e).unwrap(), e));
    let period = spec.simulation.sample_period_s();
    let steps = spec.simulation.steps_per_sample();
    let delay = spec.simulation.computation_delay_s;
    let n = (spec.duration_s / period).round() as u64;
    let mut held = [0.0; 2];
    let before = ALLOCS.load(Ordering::Relaxed);
    for k in 0..n {
        let t = k as f64 / spec.simulation.control_rate_hz;
        let meas = sensing.measure(spec, &it);
        if let Some((e, e_spec)) = &mut erroneous {
            black_box(e.measure(e_spec, &it));
        }
        let u = realize_command(spec, cl.command(t, &meas));
        it.advance_steps_switching([held, u], t + delay, t, 1, steps)
            .unwrap();
        held = u;
    }
    let allocs = ALLOCS.load(Ordering::Relaxed) - before;
    assert_eq!(allocs, 0, "the closed sample loop allocated {allocs} times");
    black_box(it.state()[0])
}

/// This thread's CPU time, s: from `/proc/thread-self/schedstat` (time on a CPU,
/// ns) on Linux, so a machine shared with other builds does not count their
/// time; the wall clock elsewhere.
fn cpu_time_s(wall0: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(|| wall0.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

/// The best of `n` CPU times of `f`, s (the least disturbed by other load).
fn best_of(n: usize, mut f: impl FnMut()) -> f64 {
    let origin = Instant::now();
    (0..n)
        .map(|_| {
            let t0 = cpu_time_s(origin);
            f();
            cpu_time_s(origin) - t0
        })
        .fold(f64::INFINITY, f64::min)
}

/// Interleaved rounds of the cost comparison.
const ROUNDS: usize = 5;

fn resolved(s: &Scenario) -> RunSpec {
    azel_scenario::resolve(s).unwrap().spec
}

fn bench(c: &mut Criterion) {
    let paper = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    // The gains are designed once, outside the timed loop (as a campaign does).
    let t0 = Instant::now();
    let resolved_paper = azel_scenario::resolve(&paper).unwrap();
    let spec = &resolved_paper.spec;
    println!(
        "paper design and its analysis (resolve): {:.3} s",
        t0.elapsed().as_secs_f64()
    );
    // The error groups, each on the paper scenario.
    let mems = builtin("fig10-inertial-lugre-consumer-mems")
        .unwrap()
        .load()
        .unwrap();
    let mut sensors = mems.clone();
    sensor_errors_on(&mut sensors);
    let mut actuator = paper.clone();
    actuator_errors_on(&mut actuator);
    let mut every = sensors.clone();
    actuator_errors_on(&mut every);
    let groups = [
        ("sensor errors", "sensors", resolved(&sensors)),
        ("actuator errors", "actuator", resolved(&actuator)),
        (
            "every sensor and actuator error",
            "every_error",
            resolved(&every),
        ),
    ];
    // The timing models run through the engine's sample loop (`simulate`).
    let mut timing = paper.clone();
    timing.simulation.sampling_jitter_s = 5e-6;
    for axis in [&mut timing.plant.azimuth, &mut timing.plant.elevation] {
        axis.actuator.current_loop_bandwidth_hz = Some(2000.0);
    }
    let timing_spec = resolved(&timing);
    // Interleaved rounds, the best CPU time of each configuration: the machine
    // is shared, and the least disturbed run is the cost.
    let mut best = [f64::INFINITY; 6];
    for _ in 0..ROUNDS {
        best[5] = best[5].min(best_of(1, || {
            run_closed_loop_measuring(spec, Some(&groups[0].2));
        }));
        best[0] = best[0].min(best_of(1, || {
            run_closed_loop(spec);
        }));
        for (g, (_, _, s)) in groups.iter().enumerate() {
            best[g + 1] = best[g + 1].min(best_of(1, || {
                run_closed_loop(s);
            }));
        }
        best[4] = best[4].min(best_of(1, || {
            azel_sim::simulate(&timing_spec).unwrap();
        }));
    }
    let wall = best[0];
    println!(
        "fig10-inertial-lugre closed loop: 160 s in {wall:.3} s of CPU: {:.0} simulated s per CPU s, 0 allocations in the loop",
        paper.duration_s / wall
    );
    let n = azel_sim::simulate(spec).unwrap().summary.numerics;
    println!(
        "ideal: {} friction events, {} derivative evaluations, {} accepted steps",
        n.events, n.derivative_evaluations, n.steps
    );
    for (g, (what, _, s)) in groups.iter().enumerate() {
        let w = best[g + 1];
        let n = azel_sim::simulate(s).unwrap().summary.numerics;
        let events = n.events;
        println!(
            "with the {what} on: 160 s in {w:.3} s, {:.3} x the ideal ({:+.1} %), {events} friction events, {} derivative evaluations, {} accepted steps, 0 allocations in the loop",
            w / wall,
            100.0 * (w / wall - 1.0),
            n.derivative_evaluations,
            n.steps,
        );
    }
    println!(
        "the sensor error models alone (computed every sample beside the ideal sensing, the ideal loop run): 160 s in {:.3} s, {:.3} x the ideal ({:+.1} %)",
        best[5],
        best[5] / wall,
        100.0 * (best[5] / wall - 1.0)
    );
    let w0 = best_of(ROUNDS, || {
        azel_sim::simulate(spec).unwrap();
    });
    let w1 = best[4];
    println!(
        "simulate with a 2 kHz current loop and 5 us jitter: {w1:.3} s against {w0:.3} s ideal, {:.3} x ({:+.1} %)",
        w1 / w0,
        100.0 * (w1 / w0 - 1.0)
    );
    c.bench_function("closed_loop_fig10_lugre_160s", |b| {
        b.iter(|| run_closed_loop(spec))
    });
    for (_, id, s) in &groups {
        c.bench_function(&format!("closed_loop_fig10_lugre_{id}_160s"), |b| {
            b.iter(|| run_closed_loop(s))
        });
    }
    c.bench_function("simulate_fig10_lugre_timing_160s", |b| {
        b.iter(|| azel_sim::simulate(&timing_spec).unwrap())
    });
    c.bench_function("simulate_fig10_lugre_160s", |b| {
        b.iter(|| azel_sim::simulate(spec).unwrap())
    });
    for friction in [FrictionModel::Lugre, FrictionModel::Static] {
        let s = scenario(friction);
        let t0 = Instant::now();
        let evals = run_loop(&s);
        let wall = t0.elapsed().as_secs_f64();
        println!(
            "{}: 160 s simulated in {wall:.3} s: {:.0} simulated s per wall s, {:.2e} derivative evaluations/s, 0 allocations in the loop",
            friction.name(),
            160.0 / wall,
            evals as f64 / wall
        );
        c.bench_function(&format!("open_loop_160s_{}", friction.name()), |b| {
            b.iter(|| run_loop(&s))
        });
    }
}

fn main() {
    // A hand-written main: `criterion_group!` generates undocumented items.
    let mut c = Criterion::default().sample_size(10).configure_from_args();
    bench(&mut c);
    c.final_summary();
}
