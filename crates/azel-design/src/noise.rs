//! Sensor noise through the sampled closed loop: the linear prediction of the
//! pointing error (the inertial angle) a gyro's errors cause, for the error
//! budget and the simulator's tests.
//!
//! Model. The cascade of [`crate::loops::cascade_on`] with the inertial angle
//! `phi' = v` appended to the plant (no base motion: the inertial rate is the axis
//! rate), sampled with the run's [`Timing`]: `X[k+1] = A X[k] + B r[k]`,
//! `phi[k] = C X[k]` ([`cascade_pointing`]). An additive gyro error `n_k` on the
//! sampled reading enters exactly where the reference does, with the sign flipped
//! (`r - (g + n)`), so it drives the same `B`. The angle has a pole at `z = 1`
//! that the loop does not feed back: under white rate noise it is a random walk.
//!
//! The error inputs (`azel_plant::sensors::gyro_error`, per sample at the
//! control rate): white noise of variance `sigma^2 = N^2 f_s` (angle random
//! walk `N`); a constant bias; a first-order process `s[k+1] = alpha s[k] + w_k`,
//! `E w^2 = q` (Gauss-Markov bias instability: `alpha = exp(-T/tau)`; rate random
//! walk: `alpha = 1`, `s_0 = 0`).
//!
//! The other additive errors of the loop enter elsewhere
//! ([`cascade_noise_path`]): white tachometer noise on the inner loop's rate
//! reading, the command's quantization on the held command, the encoder's
//! quantization on the reading the encoder-difference rate estimator
//! differences (its low-pass in the loop). A quantizer's error is modelled as
//! white of variance `LSB^2 / 12` ([`quantization_variance`]), which holds while
//! the quantized signal crosses many steps between samples; a signal at rest
//! sits on one code and its error is a constant.
//!
//! Two predictions:
//! - **Mean square over a window** ([`windowed_mean_square`]): the covariance
//!   recursion `P[k+1] = A P A^T + B Q B^T` from `P[0]` (the process's initial
//!   variance, the loop at rest) with the first-order process as an extra state;
//!   `E phi_k^2 = C P_k C^T` averaged over the window's samples. The random-walk
//!   terms grow with time, so this is the expected mean square *over that window*,
//!   not a stationary value.
//! - **Band power above `f_c`** ([`band_mean_square`]): `integral_{f_c}^{f_N}
//!   |H(e^{j w T})|^2 S(f) df` with the one-sided input density `S = 2 sigma^2 T`
//!   (white) or `2 q T / |1 - alpha e^{-j w T}|^2` (first order), `f_N = f_s/2`:
//!   finite for `f_c > 0` even for the random walk. A constant bias has none.
//!
//! Checked against the simulator (friction off, linear loop):
//! `azel-sim/tests/gyro_noise_linear.rs` (gyro noise) and
//! `azel-sim/tests/sensor_noise_linear.rs` (tachometer noise, command, encoder
//! and gyro quantization).

use azel_plant::sensors::GyroParams;
use nalgebra::{DMatrix, DVector, RowDVector};

use crate::error::DesignError;
use crate::loops::{Law, SampledClosedLoop, cascade_law, close, rate_and_gyro};
use crate::tf::{Timing, resolvent};

/// An additive error on the sampled gyro reading, rad/s, per control sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GyroErrorInput {
    /// White noise of variance `variance` (rad/s)^2 per sample (`N^2 f_s`).
    White {
        /// Per-sample variance, (rad/s)^2.
        variance: f64,
    },
    /// A constant bias, rad/s.
    Constant {
        /// The bias, rad/s.
        value_rad_s: f64,
    },
    /// `s[k+1] = pole s[k] + w_k`, `E w_k^2 = drive_variance`, `E s_0^2 =
    /// initial_variance`.
    FirstOrder {
        /// `alpha` (`exp(-T/tau)` for a Gauss-Markov process, 1 for a random walk).
        pole: f64,
        /// `q`, (rad/s)^2.
        drive_variance: f64,
        /// `E s_0^2`, (rad/s)^2.
        initial_variance: f64,
    },
}

/// The cascade of [`crate::loops::cascade_on`] (rate plant `v' = -a v + b u`,
/// gyro (4), inner and outer PI `[K_p, K_i]`) with the inertial angle `phi' = v`
/// as a fourth plant state and as the output: the pointing error's response to
/// the reference (and to an additive gyro error, with the sign flipped).
///
/// # Errors
/// As [`crate::tf::StateSpace::c2d_zoh_delayed`].
pub fn cascade_pointing(
    a: f64,
    b: f64,
    gyro: &GyroParams,
    [inner_kp, inner_ki]: [f64; 2],
    [outer_kp, outer_ki]: [f64; 2],
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let (pa, pb) = rate_gyro_and_angle(a, b, gyro);
    // Over [v, g, gdot, phi, x_i, x_o].
    let law = cascade_law([inner_kp, inner_ki], [outer_kp, outer_ki], t, 4);
    close(
        pa,
        pb,
        RowDVector::from_vec(vec![0.0, 0.0, 0.0, 1.0]),
        timing,
        &law,
    )
}

/// The inner loop's rate measurement in [`cascade_noise_path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateMeasurement {
    /// A tachometer: the axis rate `v` at the sample.
    Tachometer,
    /// The encoder's backward difference through the first-order low-pass of
    /// `azel_control::rate` (`y_k = y_(k-1) + a ((m_k - m_(k-1)) / T - y_(k-1))`,
    /// `a = 1 - exp(-2 pi f_c T)`), the encoder reading the angle (no base motion:
    /// the relative angle is the inertial one).
    EncoderDifference {
        /// The low-pass cut-off `f_c`, Hz.
        cutoff_hz: f64,
    },
}

/// Where an additive error enters the loop of [`cascade_noise_path`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseEntry {
    /// On the sampled gyro reading: `e_o = r - (g + n)`.
    Gyro,
    /// On the tachometer reading: `e_i = w - (v + n)` (no path when the inner loop
    /// differences the encoder instead).
    Tachometer,
    /// On the encoder reading `m_k = q_k + n_k` (a path only when the inner loop
    /// differences the encoder: the inertial cascade reads no angle otherwise).
    Encoder,
    /// On the command: the plant receives `u_k + n_k`, held with the command
    /// (DAC quantization).
    Command,
}

/// The pointing loop of [`cascade_pointing`] with the inner loop reading `rate`,
/// driven by an additive error at `entry` instead of the reference: the returned
/// loop's `b` is that error's input column, its output the inertial angle `phi`.
/// Its states are `[v, g, gdot, phi, (u[k-1]), x_i, x_o]`, with the encoder
/// difference's `[m_(k-1), y_(k-1)]` after them. The laws, per sample:
///
/// ```text
/// e_o = r - (g + n_g)                 w = K_po e_o + K_io x_o
/// meas = v + n_t                      (tachometer)
///      = (1-a) y + a (phi + n_e - m) / T  (encoder difference)
/// e_i = w - meas                      u = K_pi e_i + K_ii x_i (+ n_u at the plant)
/// x_i += T e_i, x_o += T e_o, m <- phi + n_e, y <- meas
/// ```
///
/// An entry the loop does not read (the tachometer under the encoder
/// difference, the encoder under the tachometer) gives a zero column: the error
/// has no path to the angle.
///
/// # Errors
/// As [`crate::tf::StateSpace::c2d_zoh_delayed`].
#[allow(clippy::too_many_arguments)] // plant, gyro, two PIs, timing, rate sensor, entry: named
pub fn cascade_noise_path(
    a: f64,
    b: f64,
    gyro: &GyroParams,
    inner: [f64; 2],
    outer: [f64; 2],
    timing: Timing,
    rate: RateMeasurement,
    entry: NoiseEntry,
) -> Result<SampledClosedLoop, DesignError> {
    let (pa, pb) = rate_gyro_and_angle(a, b, gyro);
    let law = noise_law(inner, outer, timing.sample_time_s, rate, entry);
    close(
        pa,
        pb,
        RowDVector::from_vec(vec![0.0, 0.0, 0.0, 1.0]),
        timing,
        &law,
    )
}

/// The cascade's law of [`cascade_noise_path`] with the error at `entry` as its
/// exogenous input (the reference set to zero), over `[v, g, gdot, phi, x_i,
/// x_o, (m, y)]`.
fn noise_law(
    [inner_kp, inner_ki]: [f64; 2],
    [outer_kp, outer_ki]: [f64; 2],
    t: f64,
    rate: RateMeasurement,
    entry: NoiseEntry,
) -> Law {
    let on = |e: NoiseEntry| if entry == e { 1.0 } else { 0.0 };
    let encoder = matches!(rate, RateMeasurement::EncoderDifference { .. });
    let n = if encoder { 8 } else { 6 };
    // Each signal: its row over the state and its coefficient of the error.
    let mut e_o = RowDVector::zeros(n);
    e_o[1] = -1.0;
    let e_o_in = -on(NoiseEntry::Gyro);
    let mut meas = RowDVector::zeros(n);
    let meas_in = match rate {
        RateMeasurement::Tachometer => {
            meas[0] = 1.0;
            on(NoiseEntry::Tachometer)
        }
        RateMeasurement::EncoderDifference { cutoff_hz } => {
            let al = 1.0 - (-std::f64::consts::TAU * cutoff_hz * t).exp();
            meas[3] = al / t;
            meas[6] = -al / t;
            meas[7] = 1.0 - al;
            on(NoiseEntry::Encoder) * al / t
        }
    };
    let mut e_i = &e_o * outer_kp - &meas;
    e_i[5] += outer_ki;
    let e_i_in = outer_kp * e_o_in - meas_in;
    let mut u_row = &e_i * inner_kp;
    u_row[4] += inner_ki;
    let u_in = inner_kp * e_i_in + on(NoiseEntry::Command);
    let m = n - 4;
    let mut update = DMatrix::zeros(m, n);
    let mut update_in = DVector::zeros(m);
    update.row_mut(0).copy_from(&(&e_i * t));
    update_in[0] = t * e_i_in;
    update.row_mut(1).copy_from(&(&e_o * t));
    update_in[1] = t * e_o_in;
    if encoder {
        // Increments: m <- phi + n_e, y <- meas.
        update[(2, 3)] = 1.0;
        update[(2, 6)] = -1.0;
        update_in[2] = on(NoiseEntry::Encoder);
        let mut dy = meas.clone();
        dy[7] -= 1.0;
        update.row_mut(3).copy_from(&dy);
        update_in[3] = meas_in;
    }
    Law {
        u_row,
        u_ref: u_in,
        update,
        update_ref: update_in,
    }
}

/// The per-sample variance of a uniform quantization error of step `lsb`,
/// `lsb^2 / 12` (the error of rounding, or of truncation less its mean, of a
/// signal that crosses many steps between samples: uniform on one step and
/// uncorrelated from sample to sample).
pub fn quantization_variance(lsb: f64) -> f64 {
    lsb * lsb / 12.0
}

/// `E y_k^2` averaged over the samples `k` in `start..end` of `sys` driven from
/// rest by `input` on its reference (the covariance recursion of the module
/// doc); NaN for an empty window.
pub fn windowed_mean_square(
    sys: &SampledClosedLoop,
    input: GyroErrorInput,
    start: usize,
    end: usize,
) -> f64 {
    if end <= start {
        return f64::NAN;
    }
    let n = sys.a.nrows();
    // Augment with the input process as state n (the white input has none).
    let (size, a, q_b, p0) = match input {
        GyroErrorInput::White { variance } => (
            n,
            sys.a.clone(),
            &sys.b * sys.b.transpose() * variance,
            DMatrix::zeros(n, n),
        ),
        GyroErrorInput::Constant { value_rad_s } => {
            augmented(sys, 1.0, 0.0, value_rad_s * value_rad_s)
        }
        GyroErrorInput::FirstOrder {
            pole,
            drive_variance,
            initial_variance,
        } => augmented(sys, pole, drive_variance, initial_variance),
    };
    let mut c = RowDVector::zeros(size);
    c.columns_mut(0, n).copy_from(&sys.c);
    let at = a.transpose();
    let mut p = p0;
    let mut sum = 0.0;
    for k in 0..end {
        if k >= start {
            sum += (&c * &p * c.transpose())[0];
        }
        p = &a * &p * &at + &q_b;
    }
    sum / (end - start) as f64
}

/// The system with the first-order input as its last state: `[A, B; 0, alpha]`,
/// the drive's covariance on that state and the initial covariance.
fn augmented(
    sys: &SampledClosedLoop,
    pole: f64,
    drive: f64,
    initial: f64,
) -> (usize, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = sys.a.nrows();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(&sys.a);
    a.view_mut((0, n), (n, 1)).copy_from(&sys.b);
    a[(n, n)] = pole;
    let mut q = DMatrix::zeros(n + 1, n + 1);
    q[(n, n)] = drive;
    let mut p0 = DMatrix::zeros(n + 1, n + 1);
    p0[(n, n)] = initial;
    (n + 1, a, q, p0)
}

/// `integral_{f_lo}^{f_hi} |H(e^{j 2 pi f T})|^2 S(f) df` with `S` the one-sided
/// density of `input` (module doc): the mean square of the output's content in
/// the band, e.g. the squared jitter above `f_lo = f_c` up to `f_hi = f_s / 2`.
/// Composite Simpson on a logarithmic grid of 4096 intervals; 0 for a constant
/// input or an empty band.
pub fn band_mean_square(
    sys: &SampledClosedLoop,
    input: GyroErrorInput,
    f_lo: f64,
    f_hi: f64,
) -> f64 {
    let t = sys.timing.sample_time_s;
    let tau = std::f64::consts::TAU;
    let density = |f: f64| -> f64 {
        let z = nalgebra::Complex::from_polar(1.0, tau * f * t);
        let h = resolvent(&sys.a, &sys.b, &sys.c, 0.0, z).norm_sqr();
        let s = match input {
            GyroErrorInput::White { variance } => 2.0 * variance * t,
            GyroErrorInput::Constant { .. } => 0.0,
            GyroErrorInput::FirstOrder {
                pole,
                drive_variance,
                ..
            } => {
                let den = nalgebra::Complex::new(1.0, 0.0) - pole / z;
                2.0 * drive_variance * t / den.norm_sqr()
            }
        };
        h * s
    };
    if f_lo.is_nan() || f_hi.is_nan() || f_lo <= 0.0 || f_hi <= f_lo {
        return 0.0;
    }
    // In u = ln f: integral of f S(f) du.
    let intervals = 4096;
    let (u0, u1) = (f_lo.ln(), f_hi.ln());
    let du = (u1 - u0) / intervals as f64;
    let g = |i: usize| {
        let f = (u0 + i as f64 * du).exp();
        f * density(f)
    };
    let mut sum = g(0) + g(intervals);
    for i in 1..intervals {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * g(i);
    }
    sum * du / 3.0
}

/// The rate-and-gyro plant `[v, g, gdot]` of [`rate_and_gyro`] with the angle
/// `phi` (`phi' = v`) as a fourth state: the pointing error the noise drives.
fn rate_gyro_and_angle(a: f64, b: f64, gyro: &GyroParams) -> (DMatrix<f64>, DVector<f64>) {
    let (a3, b3) = rate_and_gyro(a, b, gyro);
    let mut pa = DMatrix::zeros(4, 4);
    pa.view_mut((0, 0), (3, 3)).copy_from(&a3);
    pa[(3, 0)] = 1.0;
    let mut pb = DVector::zeros(4);
    pb.rows_mut(0, 3).copy_from(&b3);
    (pa, pb)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pure integrator `x[k+1] = x[k] + T r[k]` (the angle of a held rate):
    /// under white `r` of variance `sigma^2`, `E x_k^2 = k sigma^2 T^2`, whose mean
    /// over `k = 0..K` is `sigma^2 T^2 (K-1)/2`; under a constant `c`, `x_k = k T c`,
    /// mean square `(T c)^2 (K-1)(2K-1)/6`, the same as a first-order input of
    /// pole 1, no drive and initial variance `c^2`.
    #[test]
    fn random_walk_mean_square() {
        let t = 1e-3;
        let sys = SampledClosedLoop {
            a: DMatrix::from_element(1, 1, 1.0),
            b: DVector::from_element(1, t),
            c: RowDVector::from_element(1, 1.0),
            timing: Timing::new(t, 0.0).unwrap(),
        };
        let sigma2 = 4.0;
        let k = 1000;
        let got = windowed_mean_square(&sys, GyroErrorInput::White { variance: sigma2 }, 0, k);
        let want = sigma2 * t * t * (k as f64 - 1.0) / 2.0;
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
        // A constant input c: y_k = k T c, mean of squares (T c)^2 (K-1)(2K-1)/6.
        let c = 0.5;
        let got = windowed_mean_square(&sys, GyroErrorInput::Constant { value_rad_s: c }, 0, k);
        let kf = k as f64;
        let want = (t * c).powi(2) * (kf - 1.0) * (2.0 * kf - 1.0) / 6.0;
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
        // The same through a first-order process with pole 1 and no drive.
        let got = windowed_mean_square(
            &sys,
            GyroErrorInput::FirstOrder {
                pole: 1.0,
                drive_variance: 0.0,
                initial_variance: c * c,
            },
            0,
            k,
        );
        assert!((got / want - 1.0).abs() < 1e-12, "{got} vs {want}");
    }

    /// The gyro error enters where the reference does with the sign flipped
    /// (`r - (g + n)`): the same loop, its input column negated; an error the
    /// loop does not read has no path.
    #[test]
    fn gyro_entry_is_the_negated_reference() {
        let gyro = GyroParams::default();
        let timing = Timing::new(1e-3, 1e-4).unwrap();
        let (inner, outer) = ([0.5, 20.0], [8.0, 30.0]);
        let r = cascade_pointing(0.0, 40.0, &gyro, inner, outer, timing).unwrap();
        let n = cascade_noise_path(
            0.0,
            40.0,
            &gyro,
            inner,
            outer,
            timing,
            RateMeasurement::Tachometer,
            NoiseEntry::Gyro,
        )
        .unwrap();
        assert_eq!(n.a, r.a);
        assert_eq!(n.b, -&r.b);
        let none = cascade_noise_path(
            0.0,
            40.0,
            &gyro,
            inner,
            outer,
            timing,
            RateMeasurement::EncoderDifference { cutoff_hz: 100.0 },
            NoiseEntry::Tachometer,
        )
        .unwrap();
        assert!(none.b.iter().all(|x| *x == 0.0));
    }

    /// The band power of a pure integrator `T/(z - 1)` under white noise:
    /// `|H|^2 = T^2 / (4 sin^2(w T / 2))`, whose integral against `2 sigma^2 T`
    /// from `f_1` to `f_2` is `sigma^2 T^2 / (2 pi) [cot(pi f_1 T) - cot(pi f_2 T)]`.
    #[test]
    fn band_power_of_an_integrator() {
        let t = 1e-3;
        let sys = SampledClosedLoop {
            a: DMatrix::from_element(1, 1, 1.0),
            b: DVector::from_element(1, t),
            c: RowDVector::from_element(1, 1.0),
            timing: Timing::new(t, 0.0).unwrap(),
        };
        let sigma2 = 2.0;
        let (f1, f2) = (3.0, 400.0);
        let pi = std::f64::consts::PI;
        let cot = |x: f64| 1.0 / x.tan();
        let want = sigma2 * t * t / (2.0 * pi) * (cot(pi * f1 * t) - cot(pi * f2 * t));
        let got = band_mean_square(&sys, GyroErrorInput::White { variance: sigma2 }, f1, f2);
        assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
    }
}
