//! Sampling jitter in the engine's sample loop.
//!
//! Sample `k >= 1` reads the sensors at `t_k = k T + delta_k`, `delta_k = s z_k`
//! with `z_k` independent standard normals truncated to `[-3, 3]`
//! (`azel_plant::timing`). The trace records the state at the true instant, so
//! its time column minus `k T` is the drawn offset. Its statistics follow from the
//! distribution: `|delta| <= 3 s`, mean 0 (symmetric), variance `0.97334 s^2`
//! (`JITTER_VARIANCE_FACTOR`, the truncated normal's). With `n` samples the
//! sample mean has standard error `sqrt(var/n)` and the sample variance
//! `var sqrt((kappa - 1)/n)` (`kappa = 2.76`, the truncated normal's kurtosis, `< 3`);
//! the tests allow five standard errors.
//!
//! Reproducible: the offsets come from their own ChaCha8 stream keyed by
//! `simulation.seed`, so the same seed gives the same run bit for bit and
//! another seed other instants. Zero jitter draws nothing and runs the
//! unjittered loop; a jitter whose offsets vanish in rounding (`s = 1e-300`)
//! takes the jittered engine path and must give the same run bit for bit: the
//! exact cuts at `t_k` and `t_k + d` then fall where the unjittered loop cuts.
//!
//! Convergence: with the current loop and the jitter on, halving the plant step
//! changes the trajectory at the method's order 4 (the cuts at the jittered
//! instants are exact and the lag is analytic, so the step is the only
//! discretization). The study is open loop: the closed loop's controller makes
//! discrete decisions (the ellipse switch, the `K_i` schedule) that a change of
//! 1e-9 rad can move by a sample, which hides the integrator's order.

use azel_plant::timing::{JITTER_TRUNCATION_SIGMAS, JITTER_VARIANCE_FACTOR};
use azel_scenario::{Scenario, builtin};
use azel_sim::RunOutput;

fn scenario(duration_s: f64) -> Scenario {
    let mut s = builtin("fig10-inertial-lugre")
        .expect("built-in")
        .load()
        .expect("loads");
    s.duration_s = duration_s;
    s.simulation.trace_rate_hz = s.simulation.control_rate_hz;
    s
}

fn run(s: &Scenario) -> RunOutput {
    azel_scenario::simulate(s).expect("runs")
}

fn offsets(out: &RunOutput, rate_hz: f64) -> Vec<f64> {
    let t = out.trace.column("t_s").unwrap();
    // Rows 1..n-1 are jittered samples (row 0 starts the loop, the last row is
    // the end of the run).
    t.iter()
        .enumerate()
        .skip(1)
        .take(t.len() - 2)
        .map(|(k, &tk)| tk - k as f64 / rate_hz)
        .collect()
}

#[test]
fn sampled_instants_have_the_distributions_statistics() {
    let sigma = 2e-5;
    let mut s = scenario(100.0);
    s.simulation.sampling_jitter_s = sigma;
    let out = run(&s);
    let d = offsets(&out, s.simulation.control_rate_hz);
    let n = d.len() as f64;
    let bound = JITTER_TRUNCATION_SIGMAS * sigma;
    // Rounding of k T + delta near t = 100 s: a few 1e-14 s.
    assert!(d.iter().all(|x| x.abs() <= bound + 1e-13));
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    let want = JITTER_VARIANCE_FACTOR * sigma * sigma;
    let se_mean = (want / n).sqrt();
    let se_var = want * (1.76 / n).sqrt();
    eprintln!(
        "n = {n}: mean {mean:.3e} s (se {se_mean:.1e}), variance {var:.4e} vs {want:.4e} s^2 (se {se_var:.1e}), max |delta| {:.3e} <= {bound:.1e}",
        d.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    );
    assert!(mean.abs() < 5.0 * se_mean, "mean {mean:e}");
    assert!(
        (var - want).abs() < 5.0 * se_var,
        "variance {var:e} vs {want:e}"
    );
    // The tails are reached: some offsets beyond 2.5 s (probability 1.2 % each).
    assert!(d.iter().any(|x| x.abs() > 2.5 * sigma));
    // The run stays in inertial mode and meets its spec.
    assert!(out.summary.pass, "{:?}", out.summary.specs);
}

#[test]
fn same_seed_same_instants_other_seed_other_instants() {
    let mut s = scenario(1.0);
    s.simulation.sampling_jitter_s = 3e-5;
    s.simulation.seed = 5;
    let a = run(&s);
    let b = run(&s);
    assert_eq!(a.trace.column("t_s"), b.trace.column("t_s"));
    assert_eq!(a.trace.column("az_rad"), b.trace.column("az_rad"));
    s.simulation.seed = 6;
    let c = run(&s);
    let (ta, tc) = (offsets(&a, 1000.0), offsets(&c, 1000.0));
    let same = ta.iter().zip(&tc).filter(|(x, y)| x == y).count();
    assert_eq!(same, 0, "{same} instants coincide across seeds");
    assert_ne!(a.trace.column("az_rad"), c.trace.column("az_rad"));
}

#[test]
fn zero_jitter_is_the_unjittered_loop_bit_for_bit() {
    for delay in [0.0, 1e-4, 5e-4, 1e-3] {
        let mut s = scenario(3.0);
        s.simulation.computation_delay_s = delay;
        let nominal = run(&s);
        // No draws: instants exactly k / f.
        let t = nominal.trace.column("t_s").unwrap();
        assert!(t.iter().enumerate().all(|(k, &x)| x == k as f64 / 1000.0));
        // The jittered path with offsets that vanish in rounding.
        s.simulation.sampling_jitter_s = 1e-300;
        let jittered = run(&s);
        for col in [
            "t_s",
            "az_rad",
            "el_rad",
            "az_rate_rad_s",
            "az_gyro_rad_s",
            "el_inertial_angle_rad",
            "el_cmd_v",
        ] {
            assert_eq!(
                nominal.trace.column(col),
                jittered.trace.column(col),
                "d = {delay}: column {col}"
            );
        }
        assert_eq!(nominal.summary.metrics, jittered.summary.metrics);
        assert_eq!(nominal.summary.numerics, jittered.summary.numerics);
    }
}

/// The open loop of the convergence study (`tests/convergence.rs`): sines of
/// 0.6 V and 0.3 V that reverse both axes, LuGre friction, the paper's base
/// motion, held per sample and applied at the jittered `t_k + d`, through a
/// 400 Hz current loop.
fn open_loop(
    steps: u32,
    jitter_s: f64,
    delay_s: f64,
    current_loop_hz: Option<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let mut s = scenario(3.0);
    s.control = None;
    s.open_loop = Some(azel_sim::setup::OpenLoop {
        azimuth: azel_sim::setup::Profile::Sine {
            amplitude: 0.6,
            frequency_hz: 0.5,
            phase_rad: 0.0,
            offset: 0.0,
        },
        elevation: azel_sim::setup::Profile::Sine {
            amplitude: 0.3,
            frequency_hz: 1.0,
            phase_rad: 0.0,
            offset: 0.0,
        },
    });
    s.simulation.sampling_jitter_s = jitter_s;
    s.simulation.computation_delay_s = delay_s;
    s.simulation.step_s = 1e-3 / f64::from(steps);
    for axis in [&mut s.plant.azimuth, &mut s.plant.elevation] {
        axis.actuator.current_loop_bandwidth_hz = current_loop_hz;
    }
    let out = run(&s);
    (
        out.trace.column("el_rad").unwrap(),
        out.trace.column("t_s").unwrap(),
    )
}

/// With `d = 0.3 T` every command takes effect before the next reading; with
/// `d = 0.95 T` and a jitter bound of `0.12 T` a command often takes effect after
/// the next reading (`t_k + d > t_{k+1}`), so the engine carries it over. The
/// command changes inside a step (the engine does not cut it there: the drive's
/// response is exact in its shifted variables, the friction sees a kink of the
/// velocity), so the order is that of a kink, 2, or better where the kinks'
/// errors are small beside the smooth part's (order 4).
#[test]
fn converges_as_the_step_halves_with_jitter_and_current_loop() {
    for delay_s in [3e-4, 9.5e-4] {
        study(delay_s);
    }
}

fn study(delay_s: f64) {
    let runs: Vec<_> = [2, 4, 8, 16, 32]
        .map(|n| open_loop(n, 4e-5, delay_s, Some(400.0)))
        .into_iter()
        .collect();
    // The instants do not depend on the step.
    for r in &runs[1..] {
        assert_eq!(r.1, runs[0].1);
    }
    // How often a command takes effect after the next reading.
    let late = runs[0]
        .1
        .windows(2)
        .filter(|w| w[0] + delay_s > w[1])
        .count();
    eprintln!("d = {delay_s} s: {late} commands take effect after the next reading");
    assert_eq!(late > 0, delay_s > 5e-4, "{late}");
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let d: Vec<f64> = runs.windows(2).map(|w| diff(&w[0].0, &w[1].0)).collect();
    let orders: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!(
        "d = {delay_s} s: max |q_h - q_h/2| (rad) for h = 1/2 .. 1/16 ms: {d:?}, orders {orders:?}"
    );
    // At least the kink's order 2 once the step resolves the dynamics (the
    // first halving is still pre-asymptotic), at most ETDRK4's 4.
    for p in &orders[1..] {
        assert!((1.7..5.0).contains(p), "orders {orders:?}");
    }
    assert!(d[3] < 3e-11, "{d:?}");
}
