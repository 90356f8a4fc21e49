//! Power spectral density by Welch's method, and the RMS of a signal above a
//! cut-off frequency (the pointing *jitter* a camera sees over an exposure).
//!
//! Welch (1967): the series `x_0 .. x_{L-1}` sampled at `f_s` is cut into
//! segments of `N` samples overlapping by `N/2`; each segment has its mean removed
//! and is multiplied by the periodic Hann window `w_n = (1 - cos(2 pi n / N)) / 2`
//! (which sums to a constant at 50 % overlap); its DFT `X_k` gives the one-sided
//! density
//!
//! ```text
//! P_k = c_k |X_k|^2 / (f_s U),   U = sum_n w_n^2,   c_k = 1 at k = 0 and k = N/2, else 2,
//! ```
//!
//! averaged over the segments, at `f_k = k f_s / N`, `k = 0 ..= N/2`, in
//! `unit^2 / Hz`. The normalisation by `U` makes the density of white noise of
//! variance `sigma^2` equal `2 sigma^2 / f_s` and, by Parseval,
//! `sum_k P_k df = sum_n (x_n w_n)^2 / U` for each segment (`df = f_s / N`): the
//! mean square of the windowed segment, `A^2 / 2` for a sine of amplitude `A`
//! (both tested below).
//!
//! The band RMS above `f_c` is `sqrt(integral_{f_c}^{f_s/2} P(f) df)`, each bin
//! `k` standing for `[f_k - df/2, f_k + df/2]` and counted with the fraction of it
//! above `f_c`. The segment length is chosen so that `df` is at most `f_c / 32`
//! (a power of two, at most the series length): the bin containing `f_c` then
//! carries a few percent of the band at most even for the `1/f^2` spectrum of a
//! random walk, and the Hann window's sidelobes (falling as `1/f^3`) keep the
//! strong low-frequency power of a random walk out of the band.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// A one-sided power spectral density.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Bin frequencies `f_k = k f_s / N`, Hz, `k = 0 ..= N/2`.
    pub frequency_hz: Vec<f64>,
    /// One-sided density at each bin, (unit of the signal)^2 / Hz.
    pub density: Vec<f64>,
    /// Bin width `f_s / N`, Hz.
    pub bin_hz: f64,
    /// Segments averaged.
    pub segments: usize,
}

impl Psd {
    /// `sqrt(integral_{f_c}^{f_s/2} P(f) df)`: the RMS of the signal's content
    /// above `cutoff_hz` (each bin counted with its fraction above the cut-off).
    pub fn band_rms(&self, cutoff_hz: f64) -> f64 {
        let df = self.bin_hz;
        let power: f64 = self
            .frequency_hz
            .iter()
            .zip(&self.density)
            .map(|(&f, &p)| {
                // Bin k spans [f - df/2, f + df/2] (the DC and Nyquist bins half of it,
                // which their c_k = 1 accounts for).
                let above = ((f + 0.5 * df - cutoff_hz) / df).clamp(0.0, 1.0);
                p * df * above
            })
            .sum();
        power.sqrt()
    }
}

/// The Welch segment length for a band RMS above `cutoff_hz` of `len` samples at
/// `sample_rate_hz`: the smallest power of two with `f_s / N <= f_c / 32`, at
/// most the largest power of two `<= len`, at least 2 (0 when `len < 2`).
pub fn segment_len(len: usize, sample_rate_hz: f64, cutoff_hz: f64) -> usize {
    if len < 2 {
        return 0;
    }
    let longest = 1usize << (usize::BITS - 1 - len.leading_zeros());
    let wanted = (32.0 * sample_rate_hz / cutoff_hz).ceil();
    if !wanted.is_finite() || wanted >= longest as f64 {
        return longest;
    }
    (wanted as usize).next_power_of_two().clamp(2, longest)
}

/// Welch's PSD of `x` sampled at `sample_rate_hz` with segments of `segment`
/// samples (Hann, 50 % overlap, mean removed per segment). `None` when
/// `segment < 2`, `segment > x.len()` or the rate is not positive.
pub fn welch(x: &[f64], sample_rate_hz: f64, segment: usize) -> Option<Psd> {
    if segment < 2 || segment > x.len() || sample_rate_hz.is_nan() || sample_rate_hz <= 0.0 {
        return None;
    }
    let n = segment;
    let hop = n / 2;
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / n as f64).cos()))
        .collect();
    let u: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(n);
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    let bins = n / 2 + 1;
    let mut acc = vec![0.0; bins];
    let mut segments = 0;
    let mut start = 0;
    while start + n <= x.len() {
        let seg = &x[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for ((b, &v), &w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (k, a) in acc.iter_mut().enumerate() {
            *a += buf[k].norm_sqr();
        }
        segments += 1;
        start += hop;
    }
    let density = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let c = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
            c * a / (segments as f64 * sample_rate_hz * u)
        })
        .collect();
    let bin_hz = sample_rate_hz / n as f64;
    Some(Psd {
        frequency_hz: (0..bins).map(|k| k as f64 * bin_hz).collect(),
        density,
        bin_hz,
        segments,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parseval for one segment: the integrated density equals the mean square of
    /// the windowed, mean-removed segment divided by the window's mean square.
    #[test]
    fn integrated_density_is_the_windowed_mean_square() {
        let n = 1024;
        let fs = 500.0;
        // A deterministic, broadband sequence (a chaotic logistic map).
        let mut v = 0.3;
        let x: Vec<f64> = (0..n)
            .map(|_| {
                v = 3.99 * v * (1.0 - v);
                v
            })
            .collect();
        let psd = welch(&x, fs, n).unwrap();
        assert_eq!(psd.segments, 1);
        let mean = x.iter().sum::<f64>() / n as f64;
        let mut u = 0.0;
        let mut e = 0.0;
        for (i, v) in x.iter().enumerate() {
            let w = 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / n as f64).cos());
            u += w * w;
            e += ((v - mean) * w).powi(2);
        }
        let integrated: f64 = psd.density.iter().sum::<f64>() * psd.bin_hz;
        assert!(
            (integrated / (e / u) - 1.0).abs() < 1e-12,
            "{integrated} vs {}",
            e / u
        );
        // band_rms from 0 counts the whole spectrum but half the DC bin.
        let all = psd.band_rms(0.0).powi(2);
        let dc_half = 0.5 * psd.density[0] * psd.bin_hz;
        assert!((all + dc_half - integrated).abs() < 1e-12 * integrated);
    }

    /// A sine of amplitude A has mean square A^2/2, all of it at its frequency:
    /// the band above a cut-off below it holds A^2/2, the band above it nothing
    /// but the window's leakage.
    #[test]
    fn a_sine_of_known_amplitude() {
        let fs = 1000.0;
        let (a, f0) = (0.37, 47.3); // off-bin on purpose
        let x: Vec<f64> = (0..40_000)
            .map(|i| a * (std::f64::consts::TAU * f0 * i as f64 / fs).sin())
            .collect();
        let psd = welch(&x, fs, 4096).unwrap();
        assert_eq!(psd.segments, (40_000 - 4096) / 2048 + 1);
        let rms = psd.band_rms(20.0);
        assert!(
            (rms / (a / 2f64.sqrt()) - 1.0).abs() < 1e-3,
            "{rms} vs {}",
            a / 2f64.sqrt()
        );
        assert!(
            psd.band_rms(60.0) < 1e-3 * a,
            "leakage {}",
            psd.band_rms(60.0)
        );
    }

    /// White noise of variance sigma^2: a flat one-sided density 2 sigma^2 / f_s,
    /// so the band above f_c holds sigma^2 (1 - 2 f_c / f_s).
    #[test]
    fn white_noise_is_flat() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let sigma: f64 = 2.0;
        let fs = 200.0;
        // Uniform on [-sqrt(3) sigma, sqrt(3) sigma]: variance sigma^2.
        let x: Vec<f64> = (0..400_000)
            .map(|_| sigma * 3f64.sqrt() * (2.0 * rng.random::<f64>() - 1.0))
            .collect();
        let psd = welch(&x, fs, 1024).unwrap();
        let fc = 25.0;
        let want = sigma * (1.0 - 2.0 * fc / fs).sqrt();
        let got = psd.band_rms(fc);
        assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
        let mid = psd.density[256];
        // One bin averages 389 segments: about 5 % scatter.
        assert!(
            (mid / (2.0 * sigma * sigma / fs) - 1.0).abs() < 0.25,
            "{mid}"
        );
    }

    #[test]
    fn segment_lengths() {
        assert_eq!(segment_len(1, 1000.0, 1.0), 0);
        assert_eq!(segment_len(100_000, 1000.0, 10.0), 4096);
        assert_eq!(segment_len(3000, 1000.0, 10.0), 2048);
        assert_eq!(segment_len(100_000, 1000.0, 1e9), 2);
        assert!(welch(&[1.0; 8], 1.0, 16).is_none());
    }
}
