//! Random base motion from PSD tables has the spectrum and the variance the tables
//! give.
//!
//! Laws checked (independent of the generator's construction):
//! - Parseval / the Wiener-Khinchin theorem: the variance of a stationary signal is
//!   the integral of its one-sided PSD, `E[r^2] = ∫ S(f) df`. The integral of a
//!   log-log interpolated table is computed here in closed form per segment
//!   (`∫ S_i (f/f_i)^b df = S_i f_i ((f_{i+1}/f_i)^(b+1) - 1) / (b+1)`), not by the
//!   generator's line sum.
//! - Welch's method (Hann window, 50 % overlap, `S = 2 |X|^2 / (f_s Σ w^2)`) is an
//!   asymptotically unbiased estimate of the one-sided PSD: averaged over the
//!   lines of an octave it must match the table's mean over the same lines.
//!
//! The signal examined is what the integrator sees: [`BaseTrajectory::at`] sampled
//! at 1 kHz, off the generator's grid (so the interpolation is tested too).

use azel_plant::base_motion::psd::PsdMotion;
use azel_plant::{BaseMotion, NoiseSeed};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// A wheeled-vehicle-like table: rise, flat band, roll-off ((rad/s)^2/Hz).
const ROLL: [[f64; 2]; 4] = [
    [1.0, 1.0e-6],
    [4.0, 1.0e-5],
    [20.0, 1.0e-5],
    [100.0, 1.0e-7],
];
const PITCH: [[f64; 2]; 2] = [[2.0, 4.0e-6], [80.0, 4.0e-6]];
const YAW: [[f64; 2]; 3] = [[1.0, 1.0e-5], [10.0, 1.0e-6], [60.0, 1.0e-8]];

fn motion() -> BaseMotion {
    BaseMotion::Psd(PsdMotion {
        roll_rate_psd: ROLL.to_vec(),
        pitch_rate_psd: PITCH.to_vec(),
        yaw_rate_psd: YAW.to_vec(),
    })
}

/// Closed-form integral of a log-log table.
fn table_integral(t: &[[f64; 2]]) -> f64 {
    t.windows(2)
        .map(|w| {
            let ([f0, s0], [f1, s1]) = (w[0], w[1]);
            let b = (s1 / s0).ln() / (f1 / f0).ln();
            if (b + 1.0).abs() < 1e-12 {
                s0 * f0 * (f1 / f0).ln()
            } else {
                s0 * f0 * ((f1 / f0).powf(b + 1.0) - 1.0) / (b + 1.0)
            }
        })
        .sum()
}

/// The table at `f` by its definition (straight line in log-log between breakpoints).
fn table_at(t: &[[f64; 2]], f: f64) -> f64 {
    for w in t.windows(2) {
        let ([f0, s0], [f1, s1]) = (w[0], w[1]);
        if f >= f0 && f <= f1 {
            let x = (f / f0).ln() / (f1 / f0).ln();
            return (s0.ln() + x * (s1.ln() - s0.ln())).exp();
        }
    }
    0.0
}

/// Welch one-sided PSD of `x` sampled at `fs`: (frequencies, PSD).
fn welch(x: &[f64], fs: f64, seg: usize) -> (Vec<f64>, Vec<f64>) {
    let w: Vec<f64> = (0..seg)
        .map(|n| 0.5 - 0.5 * (std::f64::consts::TAU * n as f64 / seg as f64).cos())
        .collect();
    let u: f64 = w.iter().map(|v| v * v).sum();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(seg);
    let mut acc = vec![0.0; seg / 2 + 1];
    let mut count = 0;
    let mut start = 0;
    let mut buf = vec![Complex::new(0.0, 0.0); seg];
    while start + seg <= x.len() {
        for n in 0..seg {
            buf[n] = Complex::new(x[start + n] * w[n], 0.0);
        }
        fft.process(&mut buf);
        for (k, a) in acc.iter_mut().enumerate() {
            let scale = if k == 0 || k == seg / 2 { 1.0 } else { 2.0 };
            *a += scale * buf[k].norm_sqr() / (fs * u);
        }
        count += 1;
        start += seg / 2;
    }
    let f = (0..=seg / 2).map(|k| k as f64 * fs / seg as f64).collect();
    (f, acc.into_iter().map(|a| a / count as f64).collect())
}

fn sampled(duration_s: f64, fs: f64, seed: u64) -> [Vec<f64>; 3] {
    let traj = motion().trajectory(NoiseSeed(seed), duration_s);
    let n = (duration_s * fs) as usize;
    let mut out: [Vec<f64>; 3] = Default::default();
    for k in 0..n {
        // Off the generator's grid: a 1 kHz clock offset by a third of a sample.
        let s = traj.at((k as f64 + 1.0 / 3.0) / fs);
        for (o, r) in out.iter_mut().zip(s.body_rates_rad_s) {
            o.push(r);
        }
    }
    out
}

#[test]
fn welch_estimate_matches_the_table_per_octave() {
    let fs = 1000.0;
    let x = sampled(600.0, fs, 11);
    let (f, p) = welch(&x[0], fs, 8192);
    let tables: [&[[f64; 2]]; 3] = [&ROLL, &PITCH, &YAW];
    for (axis, table) in tables.iter().enumerate() {
        let (_, p) = if axis == 0 {
            (f.clone(), p.clone())
        } else {
            welch(&x[axis], fs, 8192)
        };
        let (lo, hi) = (table[0][0], table[table.len() - 1][0]);
        let mut a = lo;
        while a < hi {
            let b = (2.0 * a).min(hi);
            let lines: Vec<usize> = (0..f.len()).filter(|&k| f[k] >= a && f[k] <= b).collect();
            let est: f64 = lines.iter().map(|&k| p[k]).sum::<f64>() / lines.len() as f64;
            let want: f64 =
                lines.iter().map(|&k| table_at(table, f[k])).sum::<f64>() / lines.len() as f64;
            let ratio = est / want;
            eprintln!("axis {axis} octave [{a}, {b}] Hz: Welch / table = {ratio:.3}");
            assert!(
                (ratio - 1.0).abs() <= 0.15,
                "axis {axis}, octave [{a}, {b}] Hz: Welch {est:.3e} vs table {want:.3e} (ratio {ratio:.3})"
            );
            a = b;
        }
    }
}

#[test]
fn rms_equals_the_table_integral() {
    let x = sampled(600.0, 1000.0, 5);
    for (axis, table) in [&ROLL[..], &PITCH[..], &YAW[..]].iter().enumerate() {
        let ms = x[axis].iter().map(|v| v * v).sum::<f64>() / x[axis].len() as f64;
        let (rms, want) = (ms.sqrt(), table_integral(table).sqrt());
        eprintln!(
            "axis {axis}: RMS {rms:.4e} rad/s, table {want:.4e} ({:+.2} %)",
            100.0 * (rms / want - 1.0)
        );
        azel_testing::assert_rel(&format!("axis {axis} rate RMS, rad/s"), rms, want, 0.05);
    }
}

#[test]
fn a_motion_is_band_limited_to_its_table() {
    // No power below the table's first breakpoint or above its last.
    let fs = 1000.0;
    let x = sampled(300.0, fs, 2);
    let (f, p) = welch(&x[1], fs, 8192);
    let inband: f64 = (0..f.len())
        .filter(|&k| f[k] >= 2.0 && f[k] <= 80.0)
        .map(|k| p[k])
        .sum();
    let outside: f64 = (0..f.len())
        .filter(|&k| f[k] < 1.5 || f[k] > 100.0)
        .map(|k| p[k])
        .sum();
    assert!(
        outside < 1e-3 * inband,
        "outside {outside:e} vs in band {inband:e}"
    );
}

#[test]
fn the_angle_is_the_integral_of_the_rate() {
    // angle(t2) - angle(t1) = ∫ rate dt (Simpson's rule on the interpolated rate,
    // 20 µs steps: far below the record's 0.6 ms spacing).
    let traj = motion().trajectory(NoiseSeed(9), 30.0);
    let (t1, t2, n) = (12.345, 14.345, 100_000);
    let h = (t2 - t1) / n as f64;
    for i in 0..3 {
        let r = |t: f64| traj.at(t).body_rates_rad_s[i];
        let mut sum = r(t1) + r(t2);
        for k in 1..n {
            sum += if k % 2 == 1 { 4.0 } else { 2.0 } * r(t1 + k as f64 * h);
        }
        let integral = sum * h / 3.0;
        let diff = traj.at(t2).angles_rad[i] - traj.at(t1).angles_rad[i];
        azel_testing::assert_close(
            &format!("axis {i} angle change, rad"),
            diff,
            integral,
            1e-7,
            1e-3,
        );
    }
}
