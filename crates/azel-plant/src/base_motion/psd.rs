//! Random base motion with a given power spectral density: the vehicle vibration
//! that test standards specify as a table of PSD breakpoints (MIL-STD-810H,
//! Method 514.8: `[frequency, PSD]` pairs, log-log interpolated between them).
//!
//! # Input
//!
//! Per body axis (roll `p`, pitch `q`, yaw `r`) an optional table
//! `[[frequency_hz, psd_rad2_s2_per_hz], ...]` of the **one-sided** PSD `S(f)` of
//! the body rate, `(rad/s)^2/Hz`, so that the rate's variance is `∫ S(f) df`.
//! Between breakpoints `(f_i, S_i)` and `(f_{i+1}, S_{i+1})` the PSD is straight
//! on log-log axes:
//!
//! ```text
//! S(f) = S_i (f / f_i)^b_i,   b_i = ln(S_{i+1}/S_i) / ln(f_{i+1}/f_i)
//! ```
//!
//! and zero outside `[f_first, f_last]` (band-limited to the table).
//!
//! # Method: spectral synthesis of a periodic record, then interpolation
//!
//! Before the run, each axis's rate is synthesized on a uniform grid of `N`
//! samples (`N` a power of two) at `f_s = 16 f_max` (`f_max` the highest breakpoint
//! of any table) as one period `T_rec = N / f_s` of
//!
//! ```text
//! r(t) = Σ_k A_k cos(2π k t / T_rec) + B_k sin(2π k t / T_rec),
//! A_k, B_k ~ N(0, S(f_k) Δf) independent,  f_k = k / T_rec,  Δf = 1 / T_rec,
//! ```
//!
//! evaluated by one inverse FFT (`rustfft`). A sum of independent Gaussian
//! sinusoids is exactly a zero-mean Gaussian process; its expected periodogram is
//! `S(f_k)` at every line, so the PSD is right line by line and its variance is
//! `Σ S(f_k) Δf`, the Riemann sum of the table's integral. The attitude angle
//! is the exact integral of the same sum (coefficients divided by `i ω_k`). During
//! the run the record is read by Catmull-Rom cubic interpolation between samples,
//! periodically (`t mod T_rec`): allocation-free and a few multiplies per axis.
//!
//! Why this method: a sum of random-phase sinusoids evaluated at run time costs
//! one `sin` per line per evaluation (thousands per step); the FFT record costs
//! `O(N log N)` once and a table look-up per step. Amplitude-and-phase
//! (`A_k = sqrt(2 S Δf)`, random phase) would fix each realization's variance but
//! is not Gaussian; Gaussian coefficients are.
//!
//! # Accuracy (measured in `tests/psd_base_motion.rs`)
//!
//! - Spectrum: a realization's periodogram scatters as `χ²₂/2` about `S(f_k)` per
//!   line; averaged over the `M` lines of an octave its relative standard
//!   deviation is `1/sqrt(M)`. The Welch estimate of the interpolated rate
//!   (600 s at 1 kHz, off the record's grid) is within 5 % of the table in every
//!   octave of three tables (the test allows 15 %).
//! - Variance: the realized mean square of the rate is within about
//!   `1 / sqrt(N_eff)` of `∫ S df` (`N_eff` the number of lines in the band,
//!   weighted by `S`: tens of thousands for 600 s over 1-100 Hz); measured within
//!   0.5 % on the RMS (the test allows 5 %).
//! - Interpolation: Catmull-Rom's gain is `1 - O((f/f_s)^3)`; at the top octave
//!   (64-100 Hz, `f/f_s` up to 1/16) the Welch ratio is 1.00 within 1.5 %. Its
//!   derivative is less accurate (0.7 % at 1/16), which is why the angle has its
//!   own record rather than being differentiated or integrated at run time.
//! - Record length: `T_rec >= max(duration, 8 / f_min)` rounded up to a power of
//!   two of samples, at most [`MAX_RECORD_SAMPLES`] (2^20; 8 MB per signal,
//!   48 MB for three axes' rates and angles). A run longer than `T_rec` (only when
//!   the cap binds: `duration * 16 f_max > 2^20`, e.g. 65 s at 1 kHz) repeats the
//!   record: the motion is periodic with period `T_rec`, its PSD unchanged.
//!
//! # Reproducibility
//!
//! Axis `roll` draws from the stream `base_motion.psd.roll` of the run's seed
//! (`noise::NoiseSeed::stream`), `pitch` and `yaw` likewise: the same seed gives
//! the same motion, and the base motion's draws never shift a sensor's.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use crate::ParamError;
use crate::noise::NoiseSeed;

/// The most breakpoints one table may have (MIL-STD-810 tables have 3-10).
pub const MAX_PSD_POINTS: usize = 256;
/// The highest breakpoint frequency, Hz (MIL-STD-810's tables end at 2 kHz; the
/// record is sampled at 16 times the highest breakpoint).
pub const MAX_PSD_FREQUENCY_HZ: f64 = 1.0e4;
/// The lowest breakpoint frequency, Hz (a record holds at least 8 periods of it).
pub const MIN_PSD_FREQUENCY_HZ: f64 = 1.0e-3;
/// The largest PSD value, `(rad/s)^2/Hz`.
pub const MAX_PSD_VALUE: f64 = 1.0e3;
/// The most samples of the synthesized record per signal (2^20).
pub const MAX_RECORD_SAMPLES: usize = 1 << 20;
/// Record sample rate over the highest breakpoint frequency.
pub const OVERSAMPLING: f64 = 16.0;
/// The noise stream of each axis, `[roll, pitch, yaw]`.
pub const STREAMS: [&str; 3] = [
    "base_motion.psd.roll",
    "base_motion.psd.pitch",
    "base_motion.psd.yaw",
];

/// The PSD tables of the body rates; any may be omitted (that axis does not move).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PsdMotion {
    /// Roll rate `p`: `[[frequency_hz, (rad/s)^2/Hz], ...]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roll_rate_psd: Vec<[f64; 2]>,
    /// Pitch rate `q`: `[[frequency_hz, (rad/s)^2/Hz], ...]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pitch_rate_psd: Vec<[f64; 2]>,
    /// Yaw rate `r`: `[[frequency_hz, (rad/s)^2/Hz], ...]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub yaw_rate_psd: Vec<[f64; 2]>,
}

/// Field names of the tables, `[roll, pitch, yaw]`.
pub const TABLE_NAMES: [&str; 3] = ["roll_rate_psd", "pitch_rate_psd", "yaw_rate_psd"];

impl PsdMotion {
    /// The tables, `[roll, pitch, yaw]`.
    pub fn tables(&self) -> [&[[f64; 2]]; 3] {
        [
            &self.roll_rate_psd,
            &self.pitch_rate_psd,
            &self.yaw_rate_psd,
        ]
    }

    /// Checks every table: 2 to [`MAX_PSD_POINTS`] points, frequencies in
    /// `[MIN_PSD_FREQUENCY_HZ, MAX_PSD_FREQUENCY_HZ]` and strictly increasing,
    /// values in `(0, MAX_PSD_VALUE]`; at least one table.
    ///
    /// # Errors
    /// [`ParamError`] naming the table and point, e.g. `pitch_rate_psd[2][0]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.tables().iter().all(|t| t.is_empty()) {
            return Err(ParamError::new(
                "roll_rate_psd",
                0.0,
                "at least one of roll_rate_psd, pitch_rate_psd, yaw_rate_psd \
                 ([[frequency_hz, (rad/s)^2/Hz], ...])",
            ));
        }
        for (name, table) in TABLE_NAMES.iter().zip(self.tables()) {
            validate_table(name, table)?;
        }
        Ok(())
    }

    /// The one-sided PSD of each axis at `f_hz`, `(rad/s)^2/Hz` (log-log
    /// interpolation; 0 outside the table).
    pub fn psd_at(&self, f_hz: f64) -> [f64; 3] {
        self.tables().map(|t| loglog(t, f_hz))
    }

    /// Generates the run's motion: one periodic record per axis from the streams
    /// [`STREAMS`] of `seed`, long enough for `duration_s` where the cap allows.
    /// Tables that fail [`PsdMotion::validate`] give no motion on their axis (the
    /// loader refuses them before a run).
    pub fn generate(&self, seed: NoiseSeed, duration_s: f64) -> PsdRecord {
        let tables = self.tables();
        let valid = [0, 1, 2]
            .map(|i| !tables[i].is_empty() && validate_table(TABLE_NAMES[i], tables[i]).is_ok());
        let (mut f_min, mut f_max) = (f64::INFINITY, 0.0_f64);
        for (t, ok) in tables.iter().zip(valid) {
            if ok {
                f_min = f_min.min(t[0][0]);
                f_max = f_max.max(t[t.len() - 1][0]);
            }
        }
        if f_max == 0.0 {
            return PsdRecord::still();
        }
        let fs = OVERSAMPLING * f_max;
        let want = duration_s.max(8.0 / f_min).max(0.0);
        let n = ((want * fs).ceil().min(MAX_RECORD_SAMPLES as f64) as usize)
            .next_power_of_two()
            .clamp(16, MAX_RECORD_SAMPLES);
        let period = n as f64 / fs;
        let mut planner = FftPlanner::<f64>::new();
        let ifft = planner.plan_fft_inverse(n);
        let mut samples = vec![[0.0; 6]; n];
        for axis in 0..3 {
            if !valid[axis] {
                continue;
            }
            let table = tables[axis];
            let mut rng = seed.stream(STREAMS[axis]);
            let df = 1.0 / period;
            let mut rate_c = vec![Complex::new(0.0, 0.0); n];
            let mut angle_c = vec![Complex::new(0.0, 0.0); n];
            for k in 1..n / 2 {
                let f = k as f64 * df;
                let s = loglog(table, f);
                if s <= 0.0 {
                    continue;
                }
                let sigma = (s * df).sqrt();
                let (a, b) = (sigma * rng.normal(), sigma * rng.normal());
                // A cos + B sin = c e^{iwt} + conj(c) e^{-iwt} with c = (A - iB)/2.
                let c = Complex::new(0.5 * a, -0.5 * b);
                let w = core::f64::consts::TAU * f;
                // The integral: c e^{iwt} / (i w).
                let ci = c / Complex::new(0.0, w);
                rate_c[k] = c;
                rate_c[n - k] = c.conj();
                angle_c[k] = ci;
                angle_c[n - k] = ci.conj();
            }
            ifft.process(&mut rate_c);
            ifft.process(&mut angle_c);
            for ((x, r), a) in samples.iter_mut().zip(&rate_c).zip(&angle_c) {
                x[axis] = r.re;
                x[3 + axis] = a.re;
            }
        }
        PsdRecord {
            dt_s: 1.0 / fs,
            period_s: period,
            moving: valid,
            samples,
        }
    }
}

/// Checks one table (empty is allowed: the axis does not move).
fn validate_table(name: &str, table: &[[f64; 2]]) -> Result<(), ParamError> {
    if table.is_empty() {
        return Ok(());
    }
    if table.len() < 2 || table.len() > MAX_PSD_POINTS {
        return Err(ParamError::new(
            name,
            table.len() as f64,
            format!(
                "2 to {MAX_PSD_POINTS} [frequency_hz, (rad/s)^2/Hz] points (this table has {})",
                table.len()
            ),
        ));
    }
    for (i, [f, s]) in table.iter().enumerate() {
        if !(f.is_finite() && (MIN_PSD_FREQUENCY_HZ..=MAX_PSD_FREQUENCY_HZ).contains(f)) {
            return Err(ParamError::new(
                format!("{name}[{i}][0]"),
                *f,
                format!("a frequency in [{MIN_PSD_FREQUENCY_HZ}, {MAX_PSD_FREQUENCY_HZ}] Hz"),
            ));
        }
        if i > 0 && *f <= table[i - 1][0] {
            return Err(ParamError::new(
                format!("{name}[{i}][0]"),
                *f,
                format!(
                    "frequencies strictly increasing: greater than the previous point's {} Hz",
                    table[i - 1][0]
                ),
            ));
        }
        if !(s.is_finite() && *s > 0.0 && *s <= MAX_PSD_VALUE) {
            return Err(ParamError::new(
                format!("{name}[{i}][1]"),
                *s,
                format!(
                    "a PSD in (0, {MAX_PSD_VALUE}] (rad/s)^2/Hz (log-log interpolation needs > 0)"
                ),
            ));
        }
    }
    Ok(())
}

/// Log-log interpolation of `table` at `f` (0 outside it or for an empty table).
pub fn loglog(table: &[[f64; 2]], f: f64) -> f64 {
    let (Some(first), Some(last)) = (table.first(), table.last()) else {
        return 0.0;
    };
    if !(f >= first[0] && f <= last[0]) {
        return 0.0;
    }
    let i = table
        .partition_point(|p| p[0] <= f)
        .clamp(1, table.len() - 1);
    let ([f0, s0], [f1, s1]) = (table[i - 1], table[i]);
    if f1 <= f0 || s0 <= 0.0 || s1 <= 0.0 {
        return 0.0;
    }
    let b = (s1 / s0).ln() / (f1 / f0).ln();
    s0 * (f / f0).powf(b)
}

/// The generated motion: one period of each axis's rate and angle, sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct PsdRecord {
    dt_s: f64,
    period_s: f64,
    /// Which axes move (have a table).
    moving: [bool; 3],
    /// At `k dt`: the body rates `[p, q, r]` (rad/s) and their integrals (rad),
    /// side by side so that one look-up serves the six signals (zero for an
    /// axis that does not move; empty when none does).
    samples: Vec<[f64; 6]>,
}

impl PsdRecord {
    fn still() -> Self {
        PsdRecord {
            dt_s: 1.0,
            period_s: 1.0,
            moving: [false; 3],
            samples: Vec::new(),
        }
    }

    /// Sample spacing of the record, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The record's period, s (the motion repeats after it).
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The sampled rates of each axis, rad/s (empty for an axis without a table).
    pub fn rate_samples(&self) -> [Vec<f64>; 3] {
        [0, 1, 2].map(|i| {
            if self.moving[i] {
                self.samples.iter().map(|x| x[i]).collect()
            } else {
                Vec::new()
            }
        })
    }

    /// Angles `[roll, pitch, yaw]` and body rates `[p, q, r]` at `t_s` (cubic
    /// interpolation of the periodic record). Allocates nothing.
    #[inline]
    pub fn at(&self, t_s: f64) -> ([f64; 3], [f64; 3]) {
        let v = &self.samples;
        let n = v.len();
        if n == 0 {
            return ([0.0; 3], [0.0; 3]);
        }
        let x = (t_s / self.dt_s).rem_euclid(self.period_s / self.dt_s);
        let i = (x.floor() as usize).min(n - 1);
        let u = x - i as f64;
        // The neighbours on the periodic record, wrapped without a division.
        let prev = if i == 0 { n - 1 } else { i - 1 };
        let next = if i + 1 == n { 0 } else { i + 1 };
        let next2 = if next + 1 == n { 0 } else { next + 1 };
        let (p0, p1, p2, p3) = (&v[prev], &v[i], &v[next], &v[next2]);
        let y: [f64; 6] = std::array::from_fn(|c| cubic([p0[c], p1[c], p2[c], p3[c]], u));
        ([y[3], y[4], y[5]], [y[0], y[1], y[2]])
    }
}

/// Catmull-Rom's cubic through `p[1]` (at `u = 0`) and `p[2]` (at `u = 1`)
/// with the neighbours `p[0]`, `p[3]`, at `u` in `[0, 1)`.
#[inline]
fn cubic([p0, p1, p2, p3]: [f64; 4], u: f64) -> f64 {
    let u2 = u * u;
    let u3 = u2 * u;
    0.5 * (2.0 * p1
        + (p2 - p0) * u
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u2
        + (3.0 * p1 - p0 - 3.0 * p2 + p3) * u3)
}

/// Catmull-Rom interpolation of the periodic samples `v` at fractional index `x`
/// (`0 <= x < len`); 0 for an empty slice.
#[cfg(test)]
fn catmull_rom(v: &[f64], x: f64) -> f64 {
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    let i = (x.floor() as usize).min(n - 1);
    let u = x - i as f64;
    cubic(
        [v[(i + n - 1) % n], v[i], v[(i + 1) % n], v[(i + 2) % n]],
        u,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loglog_is_straight_on_log_axes() {
        let t = [[1.0, 1e-4], [10.0, 1e-2], [100.0, 1e-2]];
        assert!((loglog(&t, 1.0) - 1e-4).abs() < 1e-18);
        // Slope 2 between 1 and 10 Hz: S(sqrt 10) = 1e-4 * 10.
        assert!((loglog(&t, 10f64.sqrt()) - 1e-3).abs() < 1e-15);
        assert!((loglog(&t, 50.0) - 1e-2).abs() < 1e-15);
        assert_eq!(loglog(&t, 0.5), 0.0);
        assert_eq!(loglog(&t, 100.1), 0.0);
    }

    #[test]
    fn catmull_rom_passes_through_samples_and_is_exact_on_cubics_inside() {
        let v: Vec<f64> = (0..16).map(|k| (k as f64 * 0.4).sin()).collect();
        for k in 0..16 {
            assert_eq!(catmull_rom(&v, k as f64), v[k]);
        }
        // Exact on a quadratic away from the wrap.
        let q: Vec<f64> = (0..16).map(|k| (k as f64).powi(2)).collect();
        assert!((catmull_rom(&q, 5.5) - 30.25).abs() < 1e-12);
    }

    #[test]
    fn the_same_seed_gives_the_same_motion_and_another_seed_another() {
        let m = PsdMotion {
            pitch_rate_psd: vec![[1.0, 1e-4], [20.0, 1e-4]],
            ..Default::default()
        };
        let a = m.generate(NoiseSeed(3), 10.0);
        assert_eq!(a, m.generate(NoiseSeed(3), 10.0));
        assert_ne!(a, m.generate(NoiseSeed(4), 10.0));
        let r = a.rate_samples();
        assert!(r[0].is_empty() && r[2].is_empty() && !r[1].is_empty());
        assert!(a.period_s() >= 10.0);
    }

    #[test]
    fn bad_tables_are_named() {
        let bad = |t: Vec<[f64; 2]>| {
            PsdMotion {
                yaw_rate_psd: t,
                ..Default::default()
            }
            .validate()
            .unwrap_err()
            .field
        };
        assert_eq!(bad(vec![[1.0, 1e-3]]), "yaw_rate_psd");
        assert_eq!(bad(vec![[1.0, 1e-3], [1.0, 1e-3]]), "yaw_rate_psd[1][0]");
        assert_eq!(bad(vec![[1.0, 1e-3], [2.0, -1.0]]), "yaw_rate_psd[1][1]");
        assert_eq!(bad(vec![[0.0, 1e-3], [2.0, 1.0]]), "yaw_rate_psd[0][0]");
        assert_eq!(
            PsdMotion::default().validate().unwrap_err().field,
            "roll_rate_psd"
        );
    }
}
