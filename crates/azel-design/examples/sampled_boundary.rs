//! Shows how sampling shrinks the outer gyro loop's stable region below the
//! continuous boundary (14), and what it costs in phase margin.
//!
//! Loop: K = 3.5, a = 0.95 1/s, 20 Hz gyro with damping 0.7; forward-Euler PI,
//! one sample of computational delay, ZOH plant.
//! Run: `cargo run --release -p azel-design --example sampled_boundary`.

use azel_design::DesignError;
use azel_design::margins::{FreqGrid, margins};
use azel_design::paper::{GyroLoop, SampledGyroLoop};

fn main() -> Result<(), DesignError> {
    let g = GyroLoop::new(3.5, 0.95, 2.0 * std::f64::consts::PI * 20.0, 0.7)?;
    let (lo, hi) = g.kp_range();
    println!("continuous K_p range for some stable K_i > 0: ({lo:.4}, {hi:.4})");
    println!(
        "{:>8} {:>14} {:>14} {:>14} {:>14}",
        "K_p", "Ki_max cont", "1 kHz", "10 kHz", "100 kHz"
    );
    let rates = [1e3, 1e4, 1e5];
    let sampled: Vec<SampledGyroLoop> = rates
        .iter()
        .map(|r| SampledGyroLoop::new(&g, 1.0 / r, 1))
        .collect::<Result<_, _>>()?;
    for kp in [1.0, 5.0, 10.0, 20.0, 30.0, 40.0] {
        let cont = g.ki_max(kp).unwrap_or(f64::NAN);
        let s: Vec<String> = sampled
            .iter()
            .map(|s| {
                s.ki_max(kp)
                    .map_or("unstable".into(), |k| format!("{k:.2}"))
            })
            .collect();
        println!(
            "{kp:>8.1} {cont:>14.2} {:>14} {:>14} {:>14}",
            s[0], s[1], s[2]
        );
    }
    let (kp, ki) = (5.0, 100.0);
    let mc = margins(|w| g.loop_freq_response(kp, ki, w), &FreqGrid::default());
    println!(
        "\nK_p = {kp}, K_i = {ki}: continuous PM {:.2} deg at {:.2} rad/s, GM {:.2} dB",
        mc.phase_margin_deg(),
        mc.phase_margin.map_or(f64::NAN, |c| c.omega_rad_s),
        mc.gain_margin.map_or(f64::INFINITY, |c| c.gain_margin_db())
    );
    for (s, r) in sampled.iter().zip(rates) {
        let grid = FreqGrid::up_to_nyquist(1e-3, s.sample_time_s(), 4000)?;
        let m = margins(|w| s.loop_freq_response(kp, ki, w), &grid);
        println!(
            "  sampled at {r:>6} Hz: PM {:.2} deg, GM {:.2} dB, delay margin {:.4} s",
            m.phase_margin_deg(),
            m.gain_margin.map_or(f64::INFINITY, |c| c.gain_margin_db()),
            m.delay_margin_s
        );
    }
    Ok(())
}
