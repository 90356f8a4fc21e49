//! What the real environment costs (issue 12's budget: the PSD and CSV sources and
//! the two-mass model keep the paper scenario within 25 % of its cost without
//! them): the paper's 160 s inertial LuGre scenario (`fig10-inertial-lugre`,
//! through `simulate`) against the same scenario with
//!
//! - PSD base motion (`vehicle-vibration-psd`'s tables, synthesized from the seed),
//! - a replayed CSV log of eq. (15) sampled at 100 Hz (the motion it replaces),
//! - a two-mass elevation, twice: a stiff shaft (mode near 835 Hz, `J_m = 2
//!   kg m^2`, sensors on the motor), a loop the analysis finds unstable whose
//!   motor chatters against the shaft in a friction-bounded limit cycle (the
//!   hardest case we know); and the built-in `elevation-mode`'s 123 Hz shaft
//!   (`J_m = 4 kg m^2`) with LuGre on its motor and the sensors there, a stable
//!   loop (37.9 deg sampled phase margin), the structural mode an engineer
//!   meets,
//!
//! each printed as the ratio of the best of several interleaved CPU times (the
//! thread's time on a CPU, `/proc/thread-self/schedstat`: the machine is shared).
//! The runs differ in their motion, so the ratio holds the source's own cost and
//! that of the friction events the motion causes.
//!
//! Measured 2026-12-15, session 8 (built for the machine's CPU,
//! `.cargo/config.toml`; the ideal run 0.092-0.096 s of CPU, two runs): PSD
//! 1.33-1.39 x (7,256 friction events against 1,328: the random motion's
//! reversals); CSV 1.08-1.13 x (1.26 x before the log's Hermite slopes were
//! computed once at load); the stiff shaft 12.2-12.6 x (224,250 events, 1.34 M
//! steps at six steps per sample; 20.0 x at twelve before the default step's
//! bounds were recalibrated for the load gyro's continuous extension, 31.7 x
//! at 21 before that); the 123 Hz shaft 2.50-2.61 x (1,662 events, 0.48 M
//! steps: two per sample, and the cut at the command change because friction
//! acts on the motor; 3.6-3.8 x before each axis's torsional blocks were
//! cached, which removed a fifth of its instructions). The CSV source is within
//! the 25 %; for the others the event count and the step, not the
//! sources themselves, dominate.
//!
//! Run: `cargo bench -p azel-sim --bench environment`.

use std::hint::black_box;
use std::time::Instant;

use azel_plant::{Resonance, SensorSide};
use azel_scenario::Scenario;

/// This thread's CPU time, s (the wall clock where schedstat is missing).
fn cpu_time_s(wall0: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(|| wall0.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

const NAME: &str = "fig10-inertial-lugre";
const ROUNDS: usize = 5;

/// The paper scenario's text with its `[base_motion]` table replaced.
fn with_base_motion(table: &str) -> String {
    let text = azel_scenario::builtin(NAME).expect("built in").text;
    let a = text.find("[base_motion]").expect("has a base motion");
    let b = a + text[a..].find("\n\n").expect("table ends");
    format!("{}{}{}", &text[..a], table, &text[b..])
}

/// `base` with a two-mass elevation (motor-side inertia `j_m`, shaft `k`, `c`;
/// encoder and tachometer on the motor) at the step a file with this shaft
/// gets (the loader's default).
fn with_motor_side_shaft(base: &Scenario, j_m: f64, k: f64, c: f64) -> Scenario {
    let mut s = base.clone();
    s.plant.elevation.resonance = Some(Resonance {
        motor_inertia_kg_m2: j_m,
        stiffness_nm_per_rad: k,
        damping_nm_s_per_rad: c,
        encoder: SensorSide::Motor,
        tachometer: SensorSide::Motor,
    });
    s.simulation.step_s = s.simulation.default_step_s(&s.plant);
    s
}

fn main() {
    // `cargo bench` passes `--bench`; nothing to configure.
    let ideal = azel_scenario::builtin(NAME).unwrap().load().unwrap();
    let psd = azel_scenario::load_str(
        &with_base_motion(
            "[base_motion]\nkind = \"psd\"\n\
             roll_rate_psd = [[0.5, 1.0e-7], [2.0, 1.0e-6], [10.0, 1.0e-6], [50.0, 1.0e-8]]\n\
             pitch_rate_psd = [[0.5, 1.0e-7], [2.0, 1.0e-6], [10.0, 1.0e-6], [50.0, 1.0e-8]]\n\
             yaw_rate_psd = [[0.5, 2.5e-8], [2.0, 2.5e-7], [10.0, 2.5e-7], [50.0, 2.5e-9]]",
        ),
        "psd.toml",
    )
    .expect("loads");
    let dir = std::env::temp_dir().join(format!("azel-bench-environment-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut log = String::from("t_s,roll_rad,pitch_rad,yaw_rad\n");
    for k in 0..=16_000 {
        let t = f64::from(k) / 100.0;
        let v = 0.083 * (0.08 * t - std::f64::consts::FRAC_PI_2).sin();
        log += &format!("{t},{v},{v},{v}\n");
    }
    std::fs::write(dir.join("eq15.csv"), log).unwrap();
    let path = dir.join("csv.toml");
    std::fs::write(
        &path,
        with_base_motion("[base_motion]\nkind = \"csv\"\nfile = \"eq15.csv\""),
    )
    .unwrap();
    let csv = azel_scenario::load_file(&path).expect("loads");
    let two_mass = with_motor_side_shaft(&ideal, 2.0, 5.0e7, 200.0);
    // The built-in `elevation-mode`'s shaft (123 Hz, J_m = 4 kg m^2) with the
    // paper's LuGre friction on its motor and the rate sensors there: a loop
    // the analysis finds stable (37.9 deg sampled phase margin), unlike the
    // stiff shaft's, whose motor chatters against the shaft in a limit cycle.
    let mode_123 = with_motor_side_shaft(&ideal, 4.0, 2.0e6, 103.0);
    let variants: [(&str, &Scenario); 5] = [
        ("ideal", &ideal),
        ("PSD base motion", &psd),
        ("CSV replay of (15) at 100 Hz", &csv),
        ("two-mass elevation, 835 Hz stiff shaft", &two_mass),
        ("two-mass elevation, 123 Hz built-in mode", &mode_123),
    ];
    let specs: Vec<_> = variants
        .iter()
        .map(|(what, s)| {
            let r = azel_scenario::resolve(s).unwrap();
            let out = r.run().unwrap_or_else(|e| panic!("{what}: {e}"));
            println!(
                "{what}: {} friction events, {} accepted steps",
                out.summary.numerics.events, out.summary.numerics.steps
            );
            r
        })
        .collect();
    let origin = Instant::now();
    let mut best = vec![f64::INFINITY; specs.len()];
    for _ in 0..ROUNDS {
        for (b, r) in best.iter_mut().zip(&specs) {
            let t0 = cpu_time_s(origin);
            black_box(r.run().unwrap());
            *b = b.min(cpu_time_s(origin) - t0);
        }
    }
    for ((what, _), b) in variants.iter().zip(&best) {
        println!(
            "{what}: 160 s in {b:.3} s of CPU, {:.3} x the ideal ({:+.1} %)",
            b / best[0],
            100.0 * (b / best[0] - 1.0)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
