//! The simulator runs the controller the design analyses: with friction off and
//! no saturation every loop is linear, so its response to a step of its
//! reference, sampled at `t_k`, must equal the recursion of the design's
//! discrete-time closed loop (`azel_design::loops`, built from the plant
//! parameters by the delayed zero-order hold of `StateSpace::c2d_zoh_delayed`)
//! for every computation delay `d` in `[0, T]` and every rate.
//!
//! The two are independent computations: the simulator integrates the rigid
//! body (2) by ETDRK4 between the instants a command changes (`t_k + d`, split
//! inside a plant step when `d` is not on the step grid), advances the gyro by
//! its exact discretization and runs `azel-control`'s controllers; the design
//! side takes one matrix exponential per hold interval. Without friction the
//! held command gives a constant acceleration, so RK4 is exact over a step and
//! the gyro's first-order hold of the rate is exact too: nothing but rounding
//! separates them, and they agree to 1e-9 of the step with the scenarios'
//! default step (no smaller step is needed).
//!
//! One axis (azimuth) moves, the elevation stays at rest at 0, so the coupling
//! terms of (2) vanish and the azimuth inertia is `J_az(0)`.

use azel_control::{
    AntiWindup, CascadeGains, FrictionCompGains, InertialLaw, KiSchedule, PidConfig, PidController,
    PositionGains, StribeckVolts,
};
use azel_design::loops::{self, SampledClosedLoop};
use azel_design::tf::Timing;
use azel_plant::{FrictionModel, Resonance, SensorSide};
use azel_scenario::{ControlMode, Scenario, builtin, resolve};
use azel_sim::run::{CommandSource, Measurements, simulate_with};
use azel_sim::setup::Profile;
use azel_sim::setup::{ClosedLoopSpec, RunSpec};

const RATES_HZ: [f64; 3] = [250.0, 500.0, 1000.0];
/// `d/T`: both ends, on the step grid (`h = T/4`) and inside a step (0.3).
const FRACTIONS: [f64; 4] = [0.0, 0.3, 0.5, 1.0];
const SAMPLES: usize = 400;

/// The paper's scenario, frictionless, at `rate_hz` with `d = fraction T`,
/// resolved (paper design at that timing), in `mode`.
fn base(rate_hz: f64, fraction: f64, mode: ControlMode) -> (Scenario, RunSpec, Timing) {
    base_with(rate_hz, fraction, mode, None)
}

/// [`base`] with the current loop of bandwidth `current_loop_hz` on both axes; the
/// timing returned carries it (the design's per-axis sampled models).
fn base_with(
    rate_hz: f64,
    fraction: f64,
    mode: ControlMode,
    current_loop_hz: Option<f64>,
) -> (Scenario, RunSpec, Timing) {
    let mut s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    s.plant.azimuth.actuator.current_loop_bandwidth_hz = current_loop_hz;
    s.plant.elevation.actuator.current_loop_bandwidth_hz = current_loop_hz;
    s.plant.friction_model = FrictionModel::None;
    s.base_motion = azel_plant::BaseMotion::None;
    s.simulation.control_rate_hz = rate_hz;
    s.simulation.trace_rate_hz = rate_hz;
    s.simulation.step_s = 0.25e-3 * 1000.0 / rate_hz;
    s.simulation.computation_delay_s = fraction / rate_hz;
    s.duration_s = SAMPLES as f64 / rate_hz;
    let c = s.control.as_mut().unwrap();
    c.mode = mode;
    let r = resolve(&s).unwrap();
    let t = azel_scenario::resolve::timing(&s)
        .unwrap()
        .with_current_loop(current_loop_hz)
        .unwrap();
    (s, r.spec, t)
}

fn closed(spec: &mut RunSpec) -> &mut ClosedLoopSpec {
    match &mut spec.commands {
        azel_sim::setup::Commands::ClosedLoop(c) => c,
        _ => unreachable!(),
    }
}

/// `K = R K_tau / J_az(0)`, the azimuth's volts-to-acceleration gain.
fn gain(s: &Scenario) -> f64 {
    s.plant.azimuth.drive.axis_torque_per_volt() / s.plant.inertia.azimuth_kg_m2(0.0)
}

/// The largest difference between the simulated column and the model's step
/// response scaled by `step`, relative to `step`.
fn mismatch(
    spec: &RunSpec,
    source: &mut dyn CommandSource,
    column: &str,
    model: &SampledClosedLoop,
    step: f64,
) -> f64 {
    let out = simulate_with(spec, source).unwrap();
    let sim = out.trace.column(column).unwrap();
    // A reference stepped after the first sample: the model starts a sample late.
    let late = usize::from(
        spec.closed_loop()
            .is_some_and(|c| match c.position.azimuth {
                Profile::Step { time_s, .. } => time_s > 0.0,
                _ => false,
            }),
    );
    let sim = &sim[late..];
    let want = model.step_response(SAMPLES);
    assert!(
        want.iter().any(|y| y.abs() > 0.1),
        "the step response moves"
    );
    sim.iter()
        .zip(&want)
        .map(|(a, b)| (a - step * b).abs() / step)
        .fold(0.0, f64::max)
}

fn run_all(name: &str, mut f: impl FnMut(f64, f64) -> f64) {
    for rate in RATES_HZ {
        for fr in FRACTIONS {
            let e = f(rate, fr);
            eprintln!("{name}: {rate} Hz, d = {fr} T: max |sim - model| / step = {e:.2e}");
            assert!(e < 1e-9, "{name} at {rate} Hz, d = {fr} T: {e:.3e}");
        }
    }
}

fn position_step(spec: &mut RunSpec, step: f64, time_s: f64) {
    let c = closed(spec);
    c.position.azimuth = Profile::Step {
        before: 0.0,
        after: step,
        time_s,
    };
    c.position.elevation = Profile::Constant { value: 0.0 };
}

#[test]
fn position_pd_matches_the_design_model() {
    run_all("position PD", |rate, fr| {
        let (s, mut spec, timing) = base(rate, fr, ControlMode::Position);
        let g = &mut closed(&mut spec).config.position[0];
        // Fine gains equal to the coarse: the ellipse switch changes nothing (bumpless).
        (
            g.kp_fine_v_per_rad,
            g.ki_fine_v_per_rad_s,
            g.kd_fine_v_s_per_rad,
        ) = (g.kp_v_per_rad, 0.0, g.kd_v_s_per_rad);
        let (kp, kd) = (g.kp_v_per_rad, g.kd_v_s_per_rad);
        position_step(&mut spec, 1e-4, 0.0);
        let model = loops::position(gain(&s), 0.0, kp, 0.0, kd, timing).unwrap();
        let mut src = azel_sim::closed_loop::ClosedLoop::new(closed(&mut spec)).unwrap();
        mismatch(&spec, &mut src, "az_rad", &model, 1e-4)
    });
}

#[test]
fn fine_pid_matches_the_design_model() {
    run_all("fine PID", |rate, fr| {
        let (s, mut spec, timing) = base(rate, fr, ControlMode::Position);
        let g: &mut PositionGains<f64> = &mut closed(&mut spec).config.position[0];
        // An ellipse far larger than the move: the fine PID from the first sample on.
        g.e_lim_rad = 1e3;
        g.qdot_lim_rad_s = 1e3;
        let (kp, ki, kd) = (
            g.kp_fine_v_per_rad,
            g.ki_fine_v_per_rad_s,
            g.kd_fine_v_s_per_rad,
        );
        // The switch to the fine PID at the first sample (at rest, zero error)
        // initialises its integral to 0; the step comes one sample later.
        position_step(&mut spec, 1e-4, 0.5 / rate);
        let model = loops::position(gain(&s), 0.0, kp, ki, kd, timing).unwrap();
        let mut src = azel_sim::closed_loop::ClosedLoop::new(closed(&mut spec)).unwrap();
        mismatch(&spec, &mut src, "az_rad", &model, 1e-4)
    });
}

/// The inner rate PI alone, on the tachometer: `azel-control`'s PID block.
struct InnerPi {
    pid: PidController<f64>,
    r: f64,
}

impl CommandSource for InnerPi {
    fn command(&mut self, _: f64, m: &Measurements) -> [f64; 2] {
        [self.pid.step_with_rate(self.r - m.tach_rad_s[0], 0.0), 0.0]
    }
}

#[test]
fn inner_rate_pi_matches_the_design_model() {
    run_all("inner rate PI", |rate, fr| {
        let (s, mut spec, timing) = base(rate, fr, ControlMode::Inertial);
        let InertialLaw::Cascade(c) = closed(&mut spec).config.inertial else {
            unreachable!()
        };
        let (kp, ki) = (c[0].inner_kp_v_s_per_rad, c[0].inner_ki_v_per_rad);
        let mut cfg = PidConfig::pi(kp, ki, 1e6, 1.0 / rate);
        cfg.anti_windup = AntiWindup::None;
        let pid = PidController::new(cfg).unwrap();
        let step = 1e-3;
        let mut src = InnerPi { pid, r: step };
        let model = loops::rate_pi(0.0, gain(&s), kp, ki, timing).unwrap();
        mismatch(&spec, &mut src, "az_rate_rad_s", &model, step)
    });
}

/// A two-mass azimuth (the built-in `elevation-mode`'s shaft: 123 Hz free
/// mode, tachometer on the motor), frictionless: the command's change inside
/// a step is taken through the shaft (the common mode's rigid response plus
/// the twist's forced response, `azel_sim::torsion::TwistDrive`), not by
/// cutting the step. Linear, both sides exact: the simulated load rate equals
/// the design's sampled two-mass loop (`loops::rate_loops_filtered` on
/// `loops::RatePlant::two_mass`) to rounding: every delay at 1 kHz, and the
/// stable loops at 500 and 250 Hz.
#[test]
fn two_mass_inner_rate_pi_matches_the_design_model() {
    let mut compared = 0;
    for rate in RATES_HZ {
        for fr in FRACTIONS {
            let (mut s, _, timing) = base(rate, fr, ControlMode::Inertial);
            let (j_m, k, c) = (4.0, 2.0e6, 103.0);
            s.plant.azimuth.resonance = Some(Resonance {
                motor_inertia_kg_m2: j_m,
                stiffness_nm_per_rad: k,
                damping_nm_s_per_rad: c,
                encoder: SensorSide::Motor,
                tachometer: SensorSide::Motor,
            });
            let mut spec = resolve(&s).unwrap().spec;
            let InertialLaw::Cascade(g) = closed(&mut spec).config.inertial else {
                unreachable!()
            };
            // A quarter of the rigid design's gains: the full ones destabilize
            // the mode at most rates and delays.
            let (kp, ki) = (
                0.25 * g[0].inner_kp_v_s_per_rad,
                0.25 * g[0].inner_ki_v_per_rad,
            );
            let plant = loops::RatePlant::two_mass(
                s.plant.azimuth.drive.axis_torque_per_volt(),
                [j_m, s.plant.inertia.azimuth_kg_m2(0.0)],
                0.0,
                [k, c],
                true,
            );
            let none = azel_control::FilterChainConfig::default();
            let model = loops::rate_loops_filtered(
                &plant,
                &s.sensors.gyro,
                [kp, ki],
                None,
                [&none, &none],
                timing,
            )
            .unwrap();
            // A growing response would compare only its rounding (the mode at
            // 123 Hz is beyond these gains at the slower rates and delays).
            assert!(
                rate < 1000.0 || model.pole_radius() < 1.0,
                "stable at 1 kHz"
            );
            if model.pole_radius() >= 1.0 {
                eprintln!(
                    "{rate} Hz, d = {fr} T: unstable (|z| = {:.3})",
                    model.pole_radius()
                );
                continue;
            }
            let mut cfg = PidConfig::pi(kp, ki, 1e6, 1.0 / rate);
            cfg.anti_windup = AntiWindup::None;
            let step = 1e-3;
            let mut src = InnerPi {
                pid: PidController::new(cfg).unwrap(),
                r: step,
            };
            let e = mismatch(&spec, &mut src, "az_rate_rad_s", &model, step);
            eprintln!(
                "two-mass inner rate PI: {rate} Hz, d = {fr} T: max |sim - model| / step = {e:.2e}"
            );
            assert!(e < 1e-9, "two-mass at {rate} Hz, d = {fr} T: {e:.3e}");
            compared += 1;
        }
    }
    assert!(compared >= FRACTIONS.len() + 2, "compared {compared}");
}

/// The current loop in series with the torque: the simulator evaluates the lag
/// `T(t) = T_c + (T_0 - T_c) e^{-w_c t}` analytically inside its steps (with
/// fitted stage torques that integrate it exactly on the rigid axis); the design
/// discretizes the plant augmented by `w_c/(s + w_c)`. Both exact: they agree to
/// rounding, for a current loop slower than, near and faster than the sample rate,
/// with the computation delay inside a step. (The gyro loops are left out here:
/// the simulator's first-order hold of the gyro input is exact only for a rate
/// linear over the step, which the lag's transient is not.)
#[test]
fn loops_with_the_current_loop_match_the_design_model() {
    for f_c in [150.0, 600.0, 3000.0] {
        for (rate, fr) in [(1000.0, 0.3), (1000.0, 1.0), (500.0, 0.0), (250.0, 0.5)] {
            let (s, mut spec, timing) = base_with(rate, fr, ControlMode::Position, Some(f_c));
            let g = &mut closed(&mut spec).config.position[0];
            (
                g.kp_fine_v_per_rad,
                g.ki_fine_v_per_rad_s,
                g.kd_fine_v_s_per_rad,
            ) = (g.kp_v_per_rad, 0.0, g.kd_v_s_per_rad);
            let (kp, kd) = (g.kp_v_per_rad, g.kd_v_s_per_rad);
            position_step(&mut spec, 1e-4, 0.0);
            let model = loops::position(gain(&s), 0.0, kp, 0.0, kd, timing).unwrap();
            let mut src = azel_sim::closed_loop::ClosedLoop::new(closed(&mut spec)).unwrap();
            let e = mismatch(&spec, &mut src, "az_rad", &model, 1e-4);
            eprintln!("position PD, f_c = {f_c} Hz, {rate} Hz, d = {fr} T: {e:.2e}");
            assert!(e < 1e-12, "position PD f_c {f_c} {rate} Hz d {fr} T: {e:e}");

            let (s, mut spec, timing) = base_with(rate, fr, ControlMode::Inertial, Some(f_c));
            let InertialLaw::Cascade(c) = closed(&mut spec).config.inertial else {
                unreachable!()
            };
            let (kp, ki) = (c[0].inner_kp_v_s_per_rad, c[0].inner_ki_v_per_rad);
            let mut cfg = PidConfig::pi(kp, ki, 1e6, 1.0 / rate);
            cfg.anti_windup = AntiWindup::None;
            let pid = PidController::new(cfg).unwrap();
            let mut src = InnerPi { pid, r: 1e-3 };
            let model = loops::rate_pi(0.0, gain(&s), kp, ki, timing).unwrap();
            let radius = model.pole_radius();
            assert!(radius < 1.0, "f_c {f_c} {rate} Hz d {fr} T: |z| = {radius}");
            let e = mismatch(&spec, &mut src, "az_rate_rad_s", &model, 1e-3);
            eprintln!("inner rate PI, f_c = {f_c} Hz, {rate} Hz, d = {fr} T: {e:.2e}");
            assert!(e < 1e-12, "inner PI f_c {f_c} {rate} Hz d {fr} T: {e:e}");
            // The lag is felt: the ideal model differs.
            let ideal = Timing::new(timing.sample_time_s, timing.computation_delay_s).unwrap();
            let m0 = loops::rate_pi(0.0, gain(&s), kp, ki, ideal).unwrap();
            let gap = model
                .step_response(SAMPLES)
                .iter()
                .zip(m0.step_response(SAMPLES))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                gap > 1e-4,
                "f_c {f_c}: the lag changes the response by {gap:e}"
            );
        }
    }
}

fn rate_step(spec: &mut RunSpec, step: f64) {
    let c = closed(spec);
    c.inertial.azimuth = Profile::Constant { value: step };
    c.inertial.elevation = Profile::Constant { value: 0.0 };
}

#[test]
fn cascade_matches_the_design_model() {
    run_all("cascade", |rate, fr| {
        let (s, mut spec, timing) = base(rate, fr, ControlMode::Inertial);
        let InertialLaw::Cascade(c) = &mut closed(&mut spec).config.inertial else {
            unreachable!()
        };
        let g: &mut CascadeGains<f64> = &mut c[0];
        // One linear outer PI: the schedule and both regions at the same gains.
        let (okp, oki) = (g.outer_kp_small, g.outer_ki_large_per_s);
        g.outer_kp_large = okp;
        g.outer_ki_schedule = KiSchedule::from_points(&[(0.0, oki)]).unwrap();
        g.rate_limit_rad_s = 1e6;
        let (ikp, iki) = (g.inner_kp_v_s_per_rad, g.inner_ki_v_per_rad);
        let step = 1e-3;
        rate_step(&mut spec, step);
        let gyro = s.sensors.gyro;
        let model =
            loops::cascade_on(0.0, gain(&s), &gyro, [ikp, iki], [okp, oki], timing).unwrap();
        let mut src = azel_sim::closed_loop::ClosedLoop::new(closed(&mut spec)).unwrap();
        mismatch(&spec, &mut src, "az_rate_rad_s", &model, step)
    });
}

#[test]
fn friction_compensation_loop_matches_the_design_model() {
    run_all("friction compensation", |rate, fr| {
        let (mut s, _, timing) = base(rate, fr, ControlMode::Inertial);
        s.control.as_mut().unwrap().law = azel_scenario::InertialLawChoice::FrictionCompensation;
        let mut spec = resolve(&s).unwrap().spec;
        let InertialLaw::FrictionCompensation(f) = &mut closed(&mut spec).config.inertial else {
            unreachable!()
        };
        let g: &mut FrictionCompGains<f64> = &mut f[0];
        // No friction to compensate: no feed-forward.
        let zero = StribeckVolts {
            coulomb_v: 0.0,
            static_v: 0.0,
            viscous_v_s_per_rad: 0.0,
            stribeck_s_per_rad: 1.0,
        };
        (g.positive, g.negative) = (zero, zero);
        let (kp, ki) = (g.kp_v_s_per_rad, g.ki_v_per_rad);
        let step = 1e-3;
        rate_step(&mut spec, step);
        let model = loops::gyro_pi(gain(&s), 0.0, &s.sensors.gyro, kp, ki, timing).unwrap();
        let mut src = azel_sim::closed_loop::ClosedLoop::new(closed(&mut spec)).unwrap();
        mismatch(&spec, &mut src, "az_rate_rad_s", &model, step)
    });
}

/// The magnitude of the discrete Fourier sum of `x` at `w` (rad/s), sample time `t`.
fn dft(x: &[f64], w: f64, t: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let a = w * t * k as f64;
        re += v * a.cos();
        im -= v * a.sin();
    }
    (re * re + im * im).sqrt()
}

/// The frequency in `[lo, hi]` where `dft` peaks (golden-section search), rad/s.
fn peak(x: &[f64], lo: f64, hi: f64, t: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    for _ in 0..100 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if dft(x, c, t) > dft(x, d, t) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// At the gain margin the design reports, the loop sits on the stability
/// boundary: one closed-loop pole pair on the unit circle at the phase
/// crossover, so the simulated loop oscillates at that frequency with constant
/// amplitude once the other modes have decayed. The plant here is the design's
/// worst case (elevation: constant inertia `J_max`; viscous friction only, both
/// sides `F_v,min`, no Coulomb or static friction), so the reported figure is for
/// exactly the simulated loop; the position PD and the fine PID, the default
/// 0.1 ms computation delay, 250 Hz to 1 kHz: the fine PID (a lower gain
/// margin: the loop is conditionally stable) and the cascade as built (the outer
/// PI scaled, the loop broken at the rate reference; its schedule held at the
/// moving-axis gains).
#[test]
fn at_the_reported_gain_margin_the_loop_oscillates_steadily() {
    for (rate, cascade) in [
        (1000.0, false),
        (500.0, false),
        (250.0, false),
        (1000.0, true),
        (500.0, true),
    ] {
        let mut s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
        s.plant.friction_model = FrictionModel::Static;
        let el = &mut s.plant.elevation.friction;
        let fv = el
            .positive
            .viscous_nm_s_per_rad
            .min(el.negative.viscous_nm_s_per_rad);
        for side in [&mut el.positive, &mut el.negative] {
            side.viscous_nm_s_per_rad = fv;
            side.coulomb_nm = 0.0;
            side.static_nm = 0.0;
        }
        s.base_motion = azel_plant::BaseMotion::None;
        s.simulation.control_rate_hz = rate;
        s.simulation.trace_rate_hz = rate;
        s.simulation.step_s = 0.25 / rate;
        let c = s.control.as_mut().unwrap();
        c.mode = if cascade {
            ControlMode::Inertial
        } else {
            ControlMode::Position
        };
        let r = resolve(&s).unwrap();
        let name = if cascade {
            "cascade_as_built"
        } else {
            "position_fine_pid"
        };
        let l = r.analysis.as_ref().unwrap().axes[1]
            .loops
            .iter()
            .find(|l| l.name == name)
            .unwrap()
            .clone();
        let gm = l.sampled.gain_margin.expect("a finite gain margin");
        let w_pc = l.sampled.phase_crossover_rad_s.unwrap();
        let period_s = std::f64::consts::TAU / w_pc;
        let mut spec = r.spec.clone();
        spec.duration_s = 40.0 * period_s + 0.2;
        let cl = closed(&mut spec);
        // Without static friction the ellipse (10) is empty: give it a size.
        cl.config.position[1].e_lim_rad = 1e-3;
        cl.config.position[1].qdot_lim_rad_s = 1e-2;
        if cascade {
            let InertialLaw::Cascade(c) = &mut cl.config.inertial else {
                unreachable!()
            };
            let g = &mut c[1];
            let ki = g.outer_ki_schedule.points().last().unwrap().ki_per_s;
            let (kp, ki) = (g.outer_kp_small * gm, ki * gm);
            (g.outer_kp_small, g.outer_kp_large, g.outer_ki_large_per_s) = (kp, kp, ki);
            g.outer_ki_schedule = KiSchedule::from_points(&[(0.0, ki)]).unwrap();
            g.rate_limit_rad_s = 1e6;
            cl.inertial.azimuth = Profile::Constant { value: 0.0 };
            cl.inertial.elevation = Profile::Table {
                points: vec![[0.0, 0.0], [0.5 / rate, 0.0], [0.5 / rate + 1e-9, 1e-3]],
            };
        } else {
            let g = &mut cl.config.position[1];
            g.e_lim_rad = 1e3;
            g.qdot_lim_rad_s = 1e3;
            g.kp_fine_v_per_rad *= gm;
            g.ki_fine_v_per_rad_s *= gm;
            g.kd_fine_v_s_per_rad *= gm;
            cl.position.azimuth = Profile::Constant { value: 0.0 };
            cl.position.elevation = Profile::Step {
                before: 0.0,
                after: 1e-4,
                time_s: 0.5 / rate,
            };
        }
        let mut src = azel_sim::closed_loop::ClosedLoop::new(closed(&mut spec)).unwrap();
        let out = simulate_with(&spec, &mut src).unwrap();
        let q = out
            .trace
            .column(if cascade { "el_rate_rad_s" } else { "el_rad" })
            .unwrap();
        let t = 1.0 / rate;
        let per = (period_s / t).round() as usize;
        // Two windows of ten periods, ten periods apart, after twenty periods.
        let start = 20 * per;
        let window = |i: usize| {
            let w = &q[i..i + 10 * per];
            let mean = w.iter().sum::<f64>() / w.len() as f64;
            w.iter().map(|v| v - mean).collect::<Vec<_>>()
        };
        let (a, b) = (window(start), window(start + 10 * per));
        let nyquist = std::f64::consts::PI / t;
        let w_a = peak(&a, 0.5 * w_pc, (1.5 * w_pc).min(0.999 * nyquist), t);
        let w_b = peak(&b, 0.5 * w_pc, (1.5 * w_pc).min(0.999 * nyquist), t);
        let ratio = dft(&b, w_b, t) / dft(&a, w_a, t);
        eprintln!(
            "{name} at {rate} Hz: GM {gm:.4} at {w_pc:.2} rad/s; simulated {w_a:.2} / {w_b:.2} rad/s, amplitude ratio over ten periods {ratio:.4}"
        );
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "{name} {rate} Hz: ratio {ratio}"
        );
        assert!(
            (w_b / w_pc - 1.0).abs() < 0.02,
            "{name} {rate} Hz: {w_b} vs {w_pc}"
        );
    }
}
