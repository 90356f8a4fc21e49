//! Shared helpers of the identification tests: random plants drawn away from the
//! paper's defaults, the experiment simulated on the true plant with sensor
//! errors added to the logged signals (the simulator's trace holds the true angle
//! and rate; the encoder is quantized and the tachometer and gyro get white noise
//! here, seeded), and the guessed plant an engineer would design the experiment on.
#![allow(dead_code)] // each test binary uses its own subset

use azel_identify::experiment::{self, ExperimentKind, Limits, Rig};
use azel_identify::log::{AxisSignals, Log, RateSource};
use azel_plant::{FrictionModel, PlatformParams, StribeckSide};
use azel_scenario::{OpenLoop, Profile};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Encoder counts per revolution of the simulated rig (2^20: 6.0 urad per count).
pub const ENCODER_COUNTS: f64 = 1_048_576.0;
/// Tachometer and gyro white noise, rad/s (1 sigma per sample).
pub const RATE_NOISE_RAD_S: f64 = 2e-4;

/// A plant with every identified parameter drawn away from the defaults.
pub fn random_plant(rng: &mut ChaCha8Rng, model: FrictionModel) -> PlatformParams {
    let mut p = PlatformParams::paper(model);
    p.inertia.izz1_kg_m2 = rng.random_range(8.0..24.0);
    p.inertia.izz2_kg_m2 = rng.random_range(8.0..18.0);
    p.inertia.ixx2_kg_m2 = rng.random_range(15.0..35.0);
    p.inertia.iyy2_kg_m2 = rng.random_range(10.0..30.0);
    let jm = [p.inertia.azimuth_kg_m2(0.0), p.inertia.iyy2_kg_m2];
    for (a, ax) in [&mut p.azimuth, &mut p.elevation].into_iter().enumerate() {
        let side = |rng: &mut ChaCha8Rng| {
            let fc = rng.random_range(5.0..60.0);
            StribeckSide {
                viscous_nm_s_per_rad: rng.random_range(20.0..90.0),
                coulomb_nm: fc,
                static_nm: fc * rng.random_range(1.2..1.9),
                stribeck_s_per_rad: rng.random_range(50.0..400.0),
            }
        };
        ax.friction.positive = side(rng);
        ax.friction.negative = side(rng);
        let s0: f64 = rng.random_range(3e5..3e6);
        ax.friction.lugre.sigma0_nm_per_rad = s0;
        ax.friction.lugre.sigma1_nm_s_per_rad = rng.random_range(0.5..1.2) * (s0 * jm[a]).sqrt();
    }
    p
}

/// The engineer's guess: every friction level and inertia off by up to 15 %.
pub fn guess(rng: &mut ChaCha8Rng, truth: &PlatformParams) -> PlatformParams {
    let mut g = *truth;
    let mut f = |x: &mut f64| *x *= rng.random_range(0.85..1.15);
    f(&mut g.inertia.izz1_kg_m2);
    f(&mut g.inertia.izz2_kg_m2);
    f(&mut g.inertia.ixx2_kg_m2);
    f(&mut g.inertia.iyy2_kg_m2);
    for ax in [&mut g.azimuth, &mut g.elevation] {
        for s in [&mut ax.friction.positive, &mut ax.friction.negative] {
            f(&mut s.viscous_nm_s_per_rad);
            f(&mut s.coulomb_nm);
            f(&mut s.static_nm);
            s.static_nm = s.static_nm.max(s.coulomb_nm);
            f(&mut s.stribeck_s_per_rad);
        }
        f(&mut ax.friction.lugre.sigma0_nm_per_rad);
        f(&mut ax.friction.lugre.sigma1_nm_s_per_rad);
    }
    g
}

/// Designs `kind` on `axis` from the guessed plant (elevation within +-1 rad, 2 rad/s,
/// from rest at 0).
pub fn design(
    kind: ExperimentKind,
    axis: usize,
    guessed: &PlatformParams,
) -> experiment::Experiment {
    let rig = Rig {
        plant: *guessed,
        start_rad: [0.0, 0.0],
        control_rate_hz: 1000.0,
    };
    let limits = Limits {
        travel_half_range_rad: if axis == 0 { f64::INFINITY } else { 1.0 },
        max_speed_rad_s: 2.0,
    };
    experiment::design(kind, axis, &rig, &limits).unwrap_or_else(|e| panic!("design: {e}"))
}

/// Runs the experiment on the true plant and returns the log a rig would record:
/// encoder quantized, tachometer and gyro with white noise (seed `seed`).
pub fn simulate_log(
    e: &experiment::Experiment,
    truth: &PlatformParams,
    seed: u64,
    name: &str,
) -> Log {
    simulate_log_at(e, truth, seed, name, 0.0)
}

/// As [`simulate_log`], the platform starting at elevation `elevation_rad`.
pub fn simulate_log_at(
    e: &experiment::Experiment,
    truth: &PlatformParams,
    seed: u64,
    name: &str,
    elevation_rad: f64,
) -> Log {
    let [az, el] = e.tables();
    let mut s = azel_identify::resim::open_loop_scenario(
        name,
        truth,
        [az, el],
        e.duration_s(),
        [0.0, elevation_rad],
        1000.0,
    );
    s.open_loop = Some(OpenLoop {
        azimuth: Profile::Table {
            points: e.tables()[0].clone(),
        },
        elevation: Profile::Table {
            points: e.tables()[1].clone(),
        },
    });
    s.validate().expect("a valid scenario");
    let out = azel_scenario::simulate(&s).expect("the simulation runs");
    let tr = &out.trace;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, RATE_NOISE_RAD_S).expect("a normal");
    let q = std::f64::consts::TAU / ENCODER_COUNTS;
    let t = tr.column("t_s").expect("t_s");
    let axes = [("az", 0usize), ("el", 1)].map(|(pre, _)| {
        let cmd = tr.column(&format!("{pre}_cmd_v")).expect("cmd");
        let x: Vec<f64> = tr
            .column(&format!("{pre}_rad"))
            .expect("angle")
            .iter()
            .map(|x| (x / q).floor() * q)
            .collect();
        let v: Vec<f64> = tr
            .column(&format!("{pre}_rate_rad_s"))
            .expect("rate")
            .iter()
            .map(|v| v + noise.sample(&mut rng))
            .collect();
        Some(AxisSignals {
            command_v: cmd,
            angle_rad: x,
            rate_rad_s: v,
            rate_source: RateSource::Tachometer,
            command_column: format!("{pre}_cmd_v"),
        })
    });
    Log {
        name: name.to_string(),
        t_s: t,
        axes,
    }
}

/// `|estimate / truth - 1|`.
pub fn rel(estimate: f64, truth: f64) -> f64 {
    (estimate / truth - 1.0).abs()
}
