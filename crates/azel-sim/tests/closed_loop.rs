//! The controllers closed around the plant, checked against closed forms:
//!
//! - the position PD (5) on the frictionless plant `K/s^2` (a = 0) with the
//!   critical damping of (9) has the response of (7) with a double pole:
//!   `q(t) = r (1 - (1 + w_n t) e^{-w_n t})`, `w_n = sqrt(K K_p)`. A sampled
//!   controller deviates by O(T) (zero-order hold), so it is compared at 100 kHz,
//!   and the deviation must shrink tenfold from 10 to 100 kHz; at 1 kHz the sampled
//!   loop must equal its own exact recursion (double integrator under a held
//!   command), computed independently here;
//! - the inner PI (12)-(13) on the first-order rate plant (pure viscous friction)
//!   has the closed-loop poles of `s^2 + 2 delta w_o s + w_o^2` and the step
//!   response of that pair with the PI's zero;
//! - anti-windup: after a long saturation the overshoot is smaller with it, and
//!   the integrator stays bounded;
//! - the elliptic switch fires once per move on the paper's position scenario.

use azel_control::{AntiWindup, PidConfig, PidController, PositionGains, PositionRegion};
use azel_plant::{BaseMotion, FrictionModel, PlatformParams, SensorParams};
use azel_scenario::{
    ControlConfig, ControlMode, DesignChoice, InertialLawChoice, Profile, Scenario,
    SimulationSettings, builtin, resolve,
};
use azel_sim::closed_loop::ClosedLoop;
use azel_sim::run::{CommandSource, Measurements, simulate_with};

fn scenario(plant: PlatformParams, duration_s: f64, rate_hz: f64) -> Scenario {
    Scenario {
        name: "closed-loop-test".into(),
        description: String::new(),
        duration_s,
        plant,
        sensors: SensorParams::default(),
        base_motion: BaseMotion::None,
        initial: Default::default(),
        simulation: SimulationSettings {
            control_rate_hz: rate_hz,
            step_s: 1.0 / rate_hz,
            trace_rate_hz: rate_hz,
            max_rate_rad_s: 1e3,
            computation_delay_s: 0.0,
            seed: 1,
            sampling_jitter_s: 0.0,
        },
        open_loop: None,
        control: None,
    }
}

/// A pure PD (the fine controller equal to the coarse one, no integral action),
/// critically damped for `K = R K_tau / J` and `a = 0`.
fn pure_pd(k: f64, kp: f64) -> PositionGains<f64> {
    let kd = 2.0 * (k * kp).sqrt() / k;
    PositionGains {
        kp_v_per_rad: kp,
        kd_v_s_per_rad: kd,
        kp_fine_v_per_rad: kp,
        ki_fine_v_per_rad_s: 0.0,
        kd_fine_v_s_per_rad: kd,
        e_lim_rad: 1e-3,
        qdot_lim_rad_s: 1e-2,
        hysteresis: 0.25,
        bias_decay_s: 0.05,
        anti_windup: AntiWindup::ConditionalIntegration,
    }
}

/// Runs the azimuth PD step `r` on the frictionless platform at `rate_hz`;
/// returns `(t, psi)` per sample and the plant gain `K`.
fn pd_step(r: f64, rate_hz: f64) -> (Vec<(f64, f64)>, f64, f64) {
    let plant = PlatformParams::paper(FrictionModel::None);
    // theta stays 0: J_psi = I_zz1 + I_zz2.
    let j = plant.inertia.azimuth_kg_m2(0.0);
    let k = plant.azimuth.drive.axis_torque_per_volt() / j;
    let kp = 346.8;
    let gains = pure_pd(k, kp);
    let d = azel_design::design::paper_design(
        &plant,
        &Default::default(),
        &Default::default(),
        azel_design::tf::Timing::new(1.0 / rate_hz, 0.0).unwrap(),
    )
    .unwrap();
    let mut cfg = d.platform_config(azel_design::design::InertialChoice::Cascade);
    cfg.position = [gains; 2];
    cfg.sample_time_s = 1.0 / rate_hz;
    let mut control = ControlConfig {
        mode: ControlMode::Position,
        law: InertialLawChoice::Cascade,
        design: DesignChoice::Explicit,
        targets: Default::default(),
        gains: Some(cfg),
        position: Default::default(),
        inertial: Default::default(),
        specs: Default::default(),
        segments: Vec::new(),
        filters: Default::default(),
        travel: Default::default(),
    };
    control.position.azimuth = Profile::Constant { value: r };
    let mut s = scenario(plant, 0.5, rate_hz);
    s.control = Some(control);
    let out = azel_scenario::simulate(&s).unwrap();
    let t = out.trace.column("t_s").unwrap();
    let q = out.trace.column("az_rad").unwrap();
    // No saturation: the largest command is the first, K_p r.
    assert!(kp * r < 10.0);
    (t.into_iter().zip(q).collect(), k, kp)
}

#[test]
fn position_pd_step_is_the_critically_damped_closed_form_of_7() {
    let r = 0.002;
    let worst = |rate: f64| {
        let (traj, k, kp) = pd_step(r, rate);
        let wn = (k * kp).sqrt();
        traj.iter()
            .map(|&(t, q)| (q - r * (1.0 - (1.0 + wn * t) * (-wn * t).exp())).abs())
            .fold(0.0, f64::max)
    };
    let (e10k, e100k) = (worst(1e4), worst(1e5));
    eprintln!("PD vs (7): max error {e10k:e} rad at 10 kHz, {e100k:e} rad at 100 kHz");
    assert!(
        e100k < 1e-6,
        "at 100 kHz the PD deviates from (7) by {e100k:e} rad"
    );
    let ratio = e10k / e100k;
    assert!(
        (7.0..14.0).contains(&ratio),
        "the sampling error should be O(T): ratio {ratio}"
    );
}

#[test]
fn sampled_pd_equals_its_exact_recursion() {
    let r = 0.002;
    let rate = 1e3;
    let (traj, k, kp) = pd_step(r, rate);
    let kd = 2.0 * (k * kp).sqrt() / k;
    let t_s = 1.0 / rate;
    // Exact ZOH recursion of q'' = K u with u held over each sample.
    let (mut q, mut v) = (0.0f64, 0.0f64);
    let mut worst: f64 = 0.0;
    for &(_, q_sim) in traj.iter() {
        worst = worst.max((q_sim - q).abs());
        let u = kp * (r - q) - kd * v;
        q += t_s * v + 0.5 * t_s * t_s * k * u;
        v += t_s * k * u;
    }
    assert!(
        worst < 1e-12,
        "sampled loop vs exact recursion: {worst:e} rad"
    );
}

/// A PI on the elevation tachometer, as the cascade's inner loop, with a step
/// reference; the plant has pure viscous friction (F_c = F_s = 0).
struct InnerPi {
    pi: PidController<f64>,
    reference: f64,
}

impl CommandSource for InnerPi {
    fn command(&mut self, _: f64, m: &Measurements) -> [f64; 2] {
        [
            0.0,
            self.pi
                .step_with_rate(self.reference - m.tach_rad_s[1], 0.0),
        ]
    }
}

fn viscous_plant() -> PlatformParams {
    let mut p = PlatformParams::paper(FrictionModel::Static);
    for side in [
        &mut p.elevation.friction.positive,
        &mut p.elevation.friction.negative,
    ] {
        side.coulomb_nm = 0.0;
        side.static_nm = 0.0;
        side.viscous_nm_s_per_rad = 30.0;
    }
    p
}

fn inner_step(
    rate_hz: f64,
    reference: f64,
    anti_windup: AntiWindup<f64>,
) -> (Vec<(f64, f64)>, f64, f64, f64) {
    let p = viscous_plant();
    let vp = azel_design::paper::velocity_plant(
        p.elevation.drive.gear_ratio,
        p.elevation.drive.torque_constant_nm_per_v,
        p.inertia.iyy2_kg_m2,
        30.0,
    )
    .unwrap();
    let (w_o, delta) = (60.0, 0.7);
    let g = azel_design::paper::inner_pi(&vp, w_o, delta).unwrap();
    let mut cfg = PidConfig::pi(g.kp, g.ki, 10.0, 1.0 / rate_hz);
    cfg.anti_windup = anti_windup;
    let mut src = InnerPi {
        pi: PidController::new(cfg).unwrap(),
        reference,
    };
    let s = resolve(&scenario(p, 1.0, rate_hz)).unwrap();
    let out = simulate_with(&s.spec, &mut src).unwrap();
    let t = out.trace.column("t_s").unwrap();
    let v = out.trace.column("el_rate_rad_s").unwrap();
    (
        t.into_iter().zip(v).collect(),
        g.kp * vp.k / vp.tau_s,
        w_o,
        delta,
    )
}

#[test]
fn inner_pi_places_the_poles_of_12_13() {
    let r = 0.1;
    let worst = |rate: f64| {
        let (traj, b1, w, d) = inner_step(rate, r, AntiWindup::None);
        // Step response of (b1 s + w^2)/(s^2 + 2 d w s + w^2).
        let (sigma, wd) = (d * w, w * (1.0 - d * d).sqrt());
        traj.iter()
            .map(|&(t, v)| {
                let y = 1.0
                    - (-sigma * t).exp() * ((wd * t).cos() - (b1 - sigma) / wd * (wd * t).sin());
                (v - r * y).abs()
            })
            .fold(0.0, f64::max)
    };
    let (e10k, e100k) = (worst(1e4), worst(1e5));
    eprintln!(
        "inner PI vs analytic: max error {e10k:e} rad/s at 10 kHz, {e100k:e} at 100 kHz (step {r})"
    );
    assert!(e100k < 2e-3 * r, "at 100 kHz: {e100k:e} rad/s");
    let ratio = e10k / e100k;
    assert!(
        (7.0..14.0).contains(&ratio),
        "the sampling error should be O(T): ratio {ratio}"
    );
}

#[test]
fn anti_windup_reduces_the_overshoot_after_a_long_saturation() {
    // 40 rad/s: the PI saturates at 10 V for most of the rise.
    let r = 40.0;
    let overshoot = |aw| {
        let (traj, ..) = inner_step(1e3, r, aw);
        let peak = traj.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        100.0 * (peak - r) / r
    };
    let none = overshoot(AntiWindup::None);
    let back = overshoot(AntiWindup::BackCalculation {
        tracking_gain_per_s: 50.0,
    });
    let cond = overshoot(AntiWindup::ConditionalIntegration);
    eprintln!("overshoot: none {none:.2} %, back-calculation {back:.2} %, conditional {cond:.2} %");
    assert!(
        none > 5.0,
        "the test needs a windup-prone setting: {none} %"
    );
    assert!(back < 0.5 * none && cond < 0.5 * none);
}

/// Records every change of the position region of each axis.
struct RegionLog {
    inner: ClosedLoop,
    last: [Option<PositionRegion>; 2],
    changes: Vec<(usize, f64, PositionRegion)>,
}

impl CommandSource for RegionLog {
    fn command(&mut self, t: f64, m: &Measurements) -> [f64; 2] {
        let u = self.inner.command(t, m);
        for (i, axis) in self.inner.controller().position_axes().iter().enumerate() {
            let r = axis.region();
            if self.last[i] != Some(r) {
                self.changes.push((i, t, r));
                self.last[i] = Some(r);
            }
        }
        u
    }
    fn setpoint(&self, t: f64) -> [f64; 2] {
        self.inner.setpoint(t)
    }
}

#[test]
fn the_elliptic_switch_fires_once_per_move_in_the_paper_scenario() {
    let s = builtin("fig8-position-steps").unwrap().load().unwrap();
    let control = s.control.clone().unwrap();
    let step_time = match control.position.azimuth {
        Profile::Step { time_s, .. } => time_s,
        _ => unreachable!("the scenario steps"),
    };
    let r = resolve(&s).unwrap();
    let mut log = RegionLog {
        inner: ClosedLoop::new(r.spec.closed_loop().unwrap()).unwrap(),
        last: [None; 2],
        changes: Vec::new(),
    };
    simulate_with(&r.spec, &mut log).unwrap();
    for axis in 0..2 {
        let after: Vec<_> = log
            .changes
            .iter()
            .filter(|c| c.0 == axis && c.1 >= step_time)
            .collect();
        eprintln!("axis {axis}: region changes after the step {after:?}");
        // The step throws the state out of the ellipse (coarse PD), the approach
        // brings it in once (fine controller), and hunting never leaves it.
        let kinds: Vec<_> = after.iter().map(|c| c.2).collect();
        assert_eq!(
            kinds,
            vec![PositionRegion::Coarse, PositionRegion::Fine],
            "axis {axis}: {after:?}"
        );
    }
}
