//! The phase-margin map of the paper's Fig. 6: the phase margin of the outer
//! PI loop (14) over a grid of `(K_p, K_i)`, with the unstable region marked and
//! the stability boundary `K_i,max(K_p)` of eq. (14) sampled along `K_p`
//! ([`phase_margin_map`]); the same for any sampled PI loop ([`SampledPiLoop`]:
//! the (14) model with ZOH, forward-Euler PI and the computation delay of its
//! timing, [`SampledGyroLoop`], or the axis's outer loop as the controller runs
//! it, with the two-mass plant and the filters, [`crate::loops::SampledOuterLoop`])
//! ([`sampled_phase_margin_map`]).
//!
//! Definitions are those of [`crate::margins`]: at every gain crossover
//! `|L(j w_c)| = 1` of `L = (K_p + K_i/(j w)) P(j w)` the phase margin is
//! `arg(-L)` in degrees, and the map holds the smallest over crossovers.
//! Unstable gain pairs (by the exact Hurwitz test of [`GyroLoop::is_stable`], or
//! the closed-loop poles of the sampled loop) hold `NaN`; a stable pair without
//! any crossover on the grid holds `+inf`.
//!
//! Cost: for a PI around a fixed plant `|L|^2 = |P|^2 (K_p^2 + K_i^2 / w^2)`, so
//! `|P(j w_k)|^2` and `1/w_k^2` are computed once on the frequency grid and each
//! gain pair costs one pass of two multiply-adds per grid frequency to bracket
//! the crossovers, then a few Illinois (modified regula falsi) steps on
//! `ln |L|` in `ln w`, which is nearly linear between grid points, with the
//! plant evaluated exactly. The bench `benches/phase_map.rs` measures a
//! 200 x 200 map.
//!
//! # Sampled stability by D-decomposition
//!
//! The sampled loop's stability is decided from closed-loop eigenvalues
//! (about 10 us a pair), but not at every pixel. The characteristic polynomial of
//! `1 + (K_p + K_i T/(z - 1)) P(z)` is affine in `(K_p, K_i)` and its degree does
//! not depend on them (`P` strictly proper), so its roots move continuously with
//! the gains and a pole crosses the unit circle only where a root lies on it
//! (Neimark's D-decomposition). A root at `z = e^{j theta}`, `0 < theta < pi`,
//! means, with `g(theta) = (z - 1)/P(z)`,
//!
//! ```text
//! K_p sin(theta) + Im g(theta) = 0,   K_i = -(Re g(theta) + K_p (cos(theta) - 1)) / T;
//! ```
//!
//! a root at `z = 1` means `K_i = 0`, at `z = -1` `K_i = 2 (K_p + 1/P(-1)) / T`.
//! At each `K_p` these `K_i` (the *cuts*, found by the sign changes of the first
//! equation on a 2,000-point grid from 1e-4 rad/s (or 1e-6 of Nyquist) to Nyquist, refined by
//! Illinois steps with `P` evaluated exactly) split the column into intervals of
//! constant stability. Each run of pixels between two cuts is decided by the
//! eigenvalues at its first and last pixel; should they disagree (a pair of cuts
//! closer than a grid step was missed), every pixel of the run is tested, and so
//! is every pixel within 1e-5 (relative) of a cut, where the eigenvalues' own
//! error (about 1e-10 in `|z|`) can decide otherwise than the exact cut. The boundary `K_i,max(K_p)` is
//! the first cut above `1e-6` of [`SampledPiLoop::ki_scale`] past which the
//! eigenvalues say unstable. So the stable set need not be an interval: a notch
//! or a mode that makes it two is mapped as two. The test
//! `fast_sampled_map_equals_the_per_pixel_eigenvalue_map` holds the map to the
//! per-pixel eigenvalue test on every pixel.

use nalgebra::Complex;

use crate::error::{self, DesignError};
use crate::margins::FreqGrid;
use crate::paper::GyroLoop;
#[cfg(doc)]
use crate::paper::SampledGyroLoop;

/// A linearly spaced range of gains.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GainRange {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (>= 2).
    pub count: usize,
}

impl GainRange {
    fn validated(&self, name: &'static str) -> Result<Vec<f64>, DesignError> {
        error::finite(name, self.min)?;
        error::finite(name, self.max)?;
        if self.min >= self.max {
            return Err(DesignError::BadRange {
                name,
                lo: self.min,
                hi: self.max,
            });
        }
        if self.count < 2 {
            return Err(DesignError::TooFewPoints {
                name,
                min: 2,
                got: self.count,
            });
        }
        let step = (self.max - self.min) / (self.count - 1) as f64;
        Ok((0..self.count)
            .map(|i| self.min + step * i as f64)
            .collect())
    }
}

/// What to map: the gain ranges and the frequency grid on which crossovers are bracketed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MapSpec {
    /// Proportional gains (columns).
    pub kp: GainRange,
    /// Integral gains (rows).
    pub ki: GainRange,
    /// Frequencies used to bracket crossovers; two crossovers closer than one
    /// step are missed. 400 points over 1e-3 to 1e5 rad/s (4.7 % steps) suits
    /// the gyro loop; a lightly damped gyro needs a finer grid.
    pub freq: FreqGrid,
}

impl MapSpec {
    /// The given gain ranges with the default 400-point grid from 1e-3 to 1e5 rad/s.
    ///
    /// # Errors
    /// Never for these constants; kept fallible for uniformity with [`FreqGrid::log`].
    pub fn new(kp: GainRange, ki: GainRange) -> Result<Self, DesignError> {
        Ok(Self {
            kp,
            ki,
            freq: FreqGrid::log(1e-3, 1e5, 400)?,
        })
    }
}

/// One sample of the stability boundary (14).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoundaryPoint {
    /// Proportional gain.
    pub kp: f64,
    /// `K_i,max(K_p)`; `None` where no `K_i > 0` is stable.
    pub ki_max: Option<f64>,
}

/// A PI `K_p + K_i T/(z - 1)` (forward Euler) around a fixed sampled plant: what
/// [`sampled_phase_margin_map`] maps.
pub trait SampledPiLoop {
    /// Sample time `T`, s.
    fn sample_time_s(&self) -> f64;
    /// Everything the PI drives, `P(z)` at `z = e^{j w T}` (delays, holds and
    /// filters included): the open loop is `(K_p + K_i T/(z - 1)) P(z)`. Strictly
    /// proper (the sampled plant is).
    fn plant_freq_response(&self, omega_rad_s: f64) -> Complex<f64>;
    /// True if every pole of the closed loop's state matrix lies strictly inside
    /// the unit circle; false for non-finite gains.
    fn is_stable(&self, kp: f64, ki: f64) -> bool;
    /// A scale of `K_i` at `kp` (a continuous bound such as (14), else 1): the
    /// boundary [`BoundaryPoint::ki_max`] is `None` where the loop is unstable at
    /// `1e-6` of it.
    fn ki_scale(&self, kp: f64) -> f64;
}

/// A phase-margin map.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PhaseMap {
    /// The `K_p` values (columns).
    pub kp: Vec<f64>,
    /// The `K_i` values (rows).
    pub ki: Vec<f64>,
    /// Phase margin in degrees, row-major: entry `i_ki * kp.len() + i_kp`.
    /// `NaN` where the closed loop is unstable, `+inf` where stable without crossover.
    pub phase_margin_deg: Vec<f64>,
    /// Closed-loop stability of each entry (same layout).
    pub stable: Vec<bool>,
    /// The boundary (14) sampled at every `kp` (empty for a generic plant).
    pub boundary: Vec<BoundaryPoint>,
}

impl PhaseMap {
    /// Phase margin (degrees) at column `i_kp`, row `i_ki`.
    ///
    /// # Panics
    /// If an index is out of range.
    pub fn at(&self, i_kp: usize, i_ki: usize) -> f64 {
        assert!(
            i_kp < self.kp.len() && i_ki < self.ki.len(),
            "index out of range"
        );
        self.phase_margin_deg[i_ki * self.kp.len() + i_kp]
    }
}

/// Root of `f` (sign change between `lo < hi`) by the Illinois method.
fn illinois(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let (mut fa, mut fb) = (f(a), f(b));
    let mut side = 0i8;
    for _ in 0..60 {
        let c = (a * fb - b * fa) / (fb - fa);
        if (b - a).abs() <= 1e-13 * (1.0 + c.abs()) {
            return c;
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    (a * fb - b * fa) / (fb - fa)
}

/// Phase-margin map of a PI `K_p + K_i q(w)` around any fixed plant `P(j w)`:
/// `q(w) = 1/(j w)` for a continuous PI, `T/(e^{j w T} - 1)` for a forward-Euler
/// one. Closed-loop stability is decided by `is_stable(kp, ki)` at every pair
/// (the margin alone cannot tell). `boundary` is left empty.
///
/// `|L|^2 = |P|^2 (K_p^2 + 2 K_p K_i Re q + K_i^2 |q|^2)`, with `|P|^2`, `Re q`
/// and `|q|^2` precomputed on the grid.
///
/// # Errors
/// [`DesignError::BadRange`] / [`DesignError::TooFewPoints`] / [`DesignError::Invalid`]
/// naming `kp` or `ki` for a bad range.
pub fn pi_phase_margin_map(
    plant: impl Fn(f64) -> Complex<f64>,
    integral: impl Fn(f64) -> Complex<f64>,
    is_stable: impl Fn(f64, f64) -> bool,
    spec: &MapSpec,
) -> Result<PhaseMap, DesignError> {
    let kp = spec.kp.validated("kp")?;
    let ki = spec.ki.validated("ki")?;
    let mut stable = vec![false; kp.len() * ki.len()];
    for (r, &ki_v) in ki.iter().enumerate() {
        for (c, &kp_v) in kp.iter().enumerate() {
            stable[r * kp.len() + c] = is_stable(kp_v, ki_v);
        }
    }
    Ok(margins_where_stable(plant, integral, kp, ki, stable, spec))
}

/// The map's margins at the pairs flagged `stable` (row-major), `NaN` elsewhere.
fn margins_where_stable(
    plant: impl Fn(f64) -> Complex<f64>,
    integral: impl Fn(f64) -> Complex<f64>,
    kp: Vec<f64>,
    ki: Vec<f64>,
    stable: Vec<bool>,
    spec: &MapSpec,
) -> PhaseMap {
    let w = spec.freq.omegas();
    let p2: Vec<f64> = w.iter().map(|&x| plant(x).norm_sqr()).collect();
    let q: Vec<Complex<f64>> = w.iter().map(|&x| integral(x)).collect();
    let re_q: Vec<f64> = q.iter().map(|v| v.re).collect();
    let q2: Vec<f64> = q.iter().map(|v| v.norm_sqr()).collect();
    let mut pm = vec![f64::NAN; kp.len() * ki.len()];
    for (r, &ki_v) in ki.iter().enumerate() {
        let ki2 = ki_v * ki_v;
        for (c, &kp_v) in kp.iter().enumerate() {
            let idx = r * kp.len() + c;
            if !stable[idx] {
                continue;
            }
            let kp2 = kp_v * kp_v;
            let cross = 2.0 * kp_v * ki_v;
            let above_at = |k: usize| p2[k] * (kp2 + cross * re_q[k] + ki2 * q2[k]) > 1.0;
            let mut worst = f64::INFINITY;
            let mut prev_above = above_at(0);
            for k in 1..w.len() {
                let above = above_at(k);
                if above != prev_above {
                    let controller = |om: f64| Complex::new(kp_v, 0.0) + integral(om) * ki_v;
                    let log_gain = |x: f64| {
                        let om = x.exp();
                        (plant(om) * controller(om)).norm_sqr().ln()
                    };
                    let wc = illinois(log_gain, w[k - 1].ln(), w[k].ln()).exp();
                    let l = controller(wc) * plant(wc);
                    worst = worst.min((-l).arg().to_degrees());
                }
                prev_above = above;
            }
            pm[idx] = worst;
        }
    }
    PhaseMap {
        kp,
        ki,
        phase_margin_deg: pm,
        stable,
        boundary: Vec::new(),
    }
}

/// The map of Fig. 6 for the loop (14), with its boundary sampled at every `kp`.
///
/// # Errors
/// As [`pi_phase_margin_map`].
pub fn phase_margin_map(gyro_loop: &GyroLoop, spec: &MapSpec) -> Result<PhaseMap, DesignError> {
    let mut map = pi_phase_margin_map(
        |w| gyro_loop.plant_freq_response(w),
        |w| Complex::new(0.0, -1.0 / w),
        |kp, ki| gyro_loop.is_stable(kp, ki),
        spec,
    )?;
    map.boundary = map
        .kp
        .iter()
        .map(|&kp| BoundaryPoint {
            kp,
            ki_max: gyro_loop.ki_max(kp),
        })
        .collect();
    Ok(map)
}

/// The D-decomposition of a sampled PI loop (module docs): `g = (z - 1)/P(z)` on
/// a grid of `theta = w T` in `(0, pi)`, and `P(-1)`.
struct Cuts<'a, L: SampledPiLoop + ?Sized> {
    sampled: &'a L,
    t: f64,
    /// `ln w` of the grid.
    log_omega: Vec<f64>,
    sin: Vec<f64>,
    cos_m1: Vec<f64>,
    g: Vec<Complex<f64>>,
    /// `2/(T P(-1))`: the `z = -1` cut is `2 K_p / T` plus this.
    nyquist_ki: f64,
}

/// Points of the D-decomposition grid (module docs).
const CUT_GRID_POINTS: usize = 2000;

/// `(sin theta, cos theta - 1)`, the second without cancellation (`-2 sin^2(theta/2)`).
fn sin_cos_m1(theta: f64) -> (f64, f64) {
    let h = (0.5 * theta).sin();
    (theta.sin(), -2.0 * h * h)
}

impl<'a, L: SampledPiLoop + ?Sized> Cuts<'a, L> {
    fn new(sampled: &'a L) -> Result<Self, DesignError> {
        let t = sampled.sample_time_s();
        let nyquist = core::f64::consts::PI / t;
        // Up to (1 - 1e-6) Nyquist: at z = -1 the equation holds for every K_p
        // (sin pi = 0, P(-1) real); that root is the line `nyquist_ki`.
        let grid = FreqGrid::log(
            (1e-4f64).min(1e-6 * nyquist),
            (1.0 - 1e-6) * nyquist,
            CUT_GRID_POINTS,
        )?;
        let omegas = grid.omegas();
        let mut out = Cuts {
            sampled,
            t,
            log_omega: omegas.iter().map(|w| w.ln()).collect(),
            sin: Vec::with_capacity(omegas.len()),
            cos_m1: Vec::with_capacity(omegas.len()),
            g: Vec::with_capacity(omegas.len()),
            nyquist_ki: 2.0 / (t * sampled.plant_freq_response(nyquist).re),
        };
        for &w in &omegas {
            let (sin, cos_m1) = sin_cos_m1(w * t);
            out.sin.push(sin);
            out.cos_m1.push(cos_m1);
            out.g
                .push(Complex::new(cos_m1, sin) / sampled.plant_freq_response(w));
        }
        Ok(out)
    }

    /// `(K_p sin theta + Im g, K_i)` at `ln w = x`, with `P` evaluated exactly.
    fn exact(&self, kp: f64, x: f64) -> (f64, f64) {
        let w = x.exp();
        let (sin, cos_m1) = sin_cos_m1(w * self.t);
        let g = Complex::new(cos_m1, sin) / self.sampled.plant_freq_response(w);
        (kp * sin + g.im, -(g.re + kp * cos_m1) / self.t)
    }

    /// Every `K_i` at which the loop has a pole on the unit circle at `kp`
    /// (0 included), ascending, into `out`.
    fn at(&self, kp: f64, out: &mut Vec<f64>) {
        out.clear();
        out.push(0.0);
        let nyq = 2.0 * kp / self.t + self.nyquist_ki;
        if nyq.is_finite() {
            out.push(nyq);
        }
        let f = |k: usize| kp * self.sin[k] + self.g[k].im;
        let mut prev = f(0);
        for k in 1..self.g.len() {
            let now = f(k);
            if prev.is_finite() && now.is_finite() && (prev > 0.0) != (now > 0.0) {
                let x = illinois(
                    |x| self.exact(kp, x).0,
                    self.log_omega[k - 1],
                    self.log_omega[k],
                );
                let ki = self.exact(kp, x).1;
                if ki.is_finite() {
                    out.push(ki);
                }
            }
            prev = now;
        }
        out.sort_by(f64::total_cmp);
    }
}

/// Pixels this close to a cut (relative) are tested one by one: the eigenvalues of
/// the closed-loop matrix place the loss of stability about 1e-10 off in `|z|`,
/// 1e-6 relative in `K_i` (1e-4 where `K_i,max` is small), from the cut
/// (`fast_sampled_map_equals_the_per_pixel_eigenvalue_map`), the cut itself is on
/// the circle to 1e-12.
const NEAR_CUT: f64 = 1e-5;

/// Stability of every `ki` (ascending) at `kp` (module docs): one eigenvalue test
/// at each end of every run between two cuts, every pixel of a run whose ends
/// disagree and every pixel within [`NEAR_CUT`] of a cut.
fn column_stability<L: SampledPiLoop + ?Sized>(
    sampled: &L,
    kp: f64,
    ki: &[f64],
    cuts: &[f64],
    out: &mut [bool],
) {
    let near = |k: f64| {
        cuts.iter()
            .any(|&c| (k - c).abs() <= NEAR_CUT * c.abs().max(f64::MIN_POSITIVE))
    };
    // The interval of each row: the number of cuts below it.
    let interval = |k: f64| cuts.partition_point(|&c| c < k);
    let mut r = 0;
    while r < ki.len() {
        if near(ki[r]) {
            out[r] = sampled.is_stable(kp, ki[r]);
            r += 1;
            continue;
        }
        let id = interval(ki[r]);
        let mut end = r + 1;
        while end < ki.len() && !near(ki[end]) && interval(ki[end]) == id {
            end += 1;
        }
        let first = sampled.is_stable(kp, ki[r]);
        let last = if end - 1 > r {
            sampled.is_stable(kp, ki[end - 1])
        } else {
            first
        };
        if first == last {
            out[r..end].fill(first);
        } else {
            out[r] = first;
            out[end - 1] = last;
            for i in r + 1..end - 1 {
                out[i] = sampled.is_stable(kp, ki[i]);
            }
        }
        r = end;
    }
}

/// The boundary at `kp` (module docs): the first cut above `1e-6` of the scale past
/// which the loop is unstable; `None` if unstable there or stable past every cut.
fn boundary_at<L: SampledPiLoop + ?Sized>(sampled: &L, kp: f64, cuts: &[f64]) -> Option<f64> {
    let lo = 1e-6 * sampled.ki_scale(kp);
    if !sampled.is_stable(kp, lo) {
        return None;
    }
    for (j, &c) in cuts.iter().enumerate() {
        if c <= lo {
            continue;
        }
        let above = cuts.get(j + 1).map_or(2.0 * c, |&n| 0.5 * (c + n));
        if !sampled.is_stable(kp, above) {
            return Some(c);
        }
    }
    None
}

/// The map for a sampled PI loop ([`SampledPiLoop`]: the (14) model
/// [`SampledGyroLoop`], or the axis's loop as the controller runs it,
/// [`crate::loops::SampledOuterLoop`]), forward-Euler PI, with its numeric
/// stability bound as the boundary.
///
/// The frequency grid is cut at 0.9999 of the Nyquist frequency `pi/T` (same
/// number of points). Stability comes from the closed-loop eigenvalues, tested
/// only where the D-decomposition (module docs) says it can change: a few tests
/// per `K_p` column instead of one per pair.
///
/// # Errors
/// As [`pi_phase_margin_map`], and [`DesignError::BadRange`] naming `omega` if the
/// grid starts above the Nyquist frequency.
pub fn sampled_phase_margin_map<L: SampledPiLoop + ?Sized>(
    sampled: &L,
    spec: &MapSpec,
) -> Result<PhaseMap, DesignError> {
    let t = sampled.sample_time_s();
    let nyquist = 0.9999 * core::f64::consts::PI / t;
    let freq = FreqGrid::log(
        spec.freq.omega_min_rad_s(),
        spec.freq.omega_max_rad_s().min(nyquist),
        spec.freq.points(),
    )?;
    let spec = MapSpec { freq, ..*spec };
    let kp = spec.kp.validated("kp")?;
    let ki = spec.ki.validated("ki")?;
    let cuts = Cuts::new(sampled)?;
    let (nc, nr) = (kp.len(), ki.len());
    let mut stable = vec![false; nc * nr];
    let mut boundary = Vec::with_capacity(nc);
    let mut at = Vec::new();
    let mut column = vec![false; nr];
    for (c, &kp_v) in kp.iter().enumerate() {
        cuts.at(kp_v, &mut at);
        column_stability(sampled, kp_v, &ki, &at, &mut column);
        for (r, &s) in column.iter().enumerate() {
            stable[r * nc + c] = s;
        }
        boundary.push(BoundaryPoint {
            kp: kp_v,
            ki_max: boundary_at(sampled, kp_v, &at),
        });
    }
    let mut map = margins_where_stable(
        |w| sampled.plant_freq_response(w),
        |w| {
            let z = Complex::from_polar(1.0, w * t);
            Complex::new(t, 0.0) / (z - 1.0)
        },
        kp,
        ki,
        stable,
        &spec,
    );
    map.boundary = boundary;
    Ok(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::margins::margins;
    use crate::paper::SampledGyroLoop;
    use crate::test_util::assert_close;

    fn realistic() -> GyroLoop {
        GyroLoop::new(3.5, 0.95, 2.0 * core::f64::consts::PI * 20.0, 0.7).unwrap()
    }

    #[test]
    fn points_agree_with_direct_margins() {
        let g = realistic();
        let spec = MapSpec::new(
            GainRange {
                min: 0.5,
                max: 55.0,
                count: 23,
            },
            GainRange {
                min: 1.0,
                max: 1500.0,
                count: 17,
            },
        )
        .unwrap();
        let map = phase_margin_map(&g, &spec).unwrap();
        let mut checked = 0;
        for (i_kp, &kp) in map.kp.iter().enumerate().step_by(3) {
            for (i_ki, &ki) in map.ki.iter().enumerate().step_by(2) {
                let v = map.at(i_kp, i_ki);
                if g.is_stable(kp, ki) {
                    let m = margins(|w| g.loop_freq_response(kp, ki, w), &FreqGrid::default());
                    assert_close("PM", v, m.phase_margin_deg(), 1e-6, 0.0);
                    checked += 1;
                } else {
                    assert!(v.is_nan(), "unstable ({kp}, {ki}) holds {v}");
                }
            }
        }
        assert!(checked > 10, "only {checked} stable points checked");
        // Both regions appear, and the flags match the NaNs.
        assert!(map.stable.iter().any(|&s| s) && map.stable.iter().any(|&s| !s));
        for (s, v) in map.stable.iter().zip(&map.phase_margin_deg) {
            assert_eq!(*s, !v.is_nan());
        }
        assert_eq!(map.boundary.len(), map.kp.len());
        assert!(map.boundary.last().unwrap().ki_max.is_none()); // 55 is beyond the K_p range (~50.8)
    }

    /// Approaching the boundary (14) from inside, the phase margin falls to 0.
    #[test]
    fn margin_vanishes_on_the_boundary() {
        let g = realistic();
        let kp = 10.0;
        let kmax = g.ki_max(kp).unwrap();
        let spec = MapSpec::new(
            GainRange {
                min: 9.0,
                max: 10.0,
                count: 2,
            },
            GainRange {
                min: 0.5 * kmax,
                max: 0.99999 * kmax,
                count: 2,
            },
        )
        .unwrap();
        let map = phase_margin_map(&g, &spec).unwrap();
        assert!(
            map.at(1, 1).abs() < 0.01,
            "PM at the boundary: {}",
            map.at(1, 1)
        );
        assert!(map.at(1, 0) > map.at(1, 1));
    }

    #[test]
    fn sampled_points_agree_with_direct_margins() {
        let g = realistic();
        let t = 1e-3;
        let s = SampledGyroLoop::new(&g, crate::tf::Timing::new(t, 0.5 * t).unwrap()).unwrap();
        let spec = MapSpec::new(
            GainRange {
                min: 0.5,
                max: 40.0,
                count: 6,
            },
            GainRange {
                min: 1.0,
                max: 1200.0,
                count: 6,
            },
        )
        .unwrap();
        let map = sampled_phase_margin_map(&s, &spec).unwrap();
        let cont = phase_margin_map(&g, &spec).unwrap();
        let grid = FreqGrid::up_to_nyquist(1e-3, t, 4000).unwrap();
        let mut checked = 0;
        for (i_kp, &kp) in map.kp.iter().enumerate() {
            for (i_ki, &ki) in map.ki.iter().enumerate() {
                let v = map.at(i_kp, i_ki);
                assert_eq!(s.is_stable(kp, ki), !v.is_nan());
                if v.is_nan() {
                    continue;
                }
                let m = margins(|w| s.loop_freq_response(kp, ki, w), &grid);
                assert_close("sampled PM", v, m.phase_margin_deg(), 1e-6, 0.0);
                // Sampling and the delay only cost phase.
                assert!(
                    v < cont.at(i_kp, i_ki),
                    "({kp}, {ki}): {v} vs {}",
                    cont.at(i_kp, i_ki)
                );
                checked += 1;
            }
        }
        assert!(checked > 5, "only {checked} stable points");
        for (b, c) in map.boundary.iter().zip(&cont.boundary) {
            if let (Some(bs), Some(bc)) = (b.ki_max, c.ki_max) {
                assert!(bs < bc);
            }
        }
    }

    /// The reference: today's per-pixel map (closed-loop eigenvalues at every
    /// pair, [`pi_phase_margin_map`]), against which the fast map must agree
    /// bit for bit, its boundary with the bisection [`SampledGyroLoop::ki_max`].
    #[test]
    fn fast_sampled_map_equals_the_per_pixel_eigenvalue_map() {
        let g = realistic();
        for (t, d) in [(1e-3, 1e-4), (2e-3, 2e-3), (5e-4, 0.0)] {
            let s = SampledGyroLoop::new(&g, crate::tf::Timing::new(t, d).unwrap()).unwrap();
            let spec = MapSpec::new(
                GainRange {
                    min: 0.25,
                    max: 55.0,
                    count: 41,
                },
                GainRange {
                    min: 1.0,
                    max: 1500.0,
                    count: 43,
                },
            )
            .unwrap();
            let fast = sampled_phase_margin_map(&s, &spec).unwrap();
            let nyquist = 0.9999 * core::f64::consts::PI / t;
            let freq = FreqGrid::log(1e-3, 1e5f64.min(nyquist), 400).unwrap();
            let slow = pi_phase_margin_map(
                |w| s.plant_freq_response(w),
                |w| s.integral_freq_response(w),
                |kp, ki| s.is_stable(kp, ki),
                &MapSpec { freq, ..spec },
            )
            .unwrap();
            assert_eq!(fast.stable, slow.stable, "T = {t}, d = {d}");
            assert!(fast.stable.iter().any(|&x| x) && fast.stable.iter().any(|&x| !x));
            for (a, b) in fast.phase_margin_deg.iter().zip(&slow.phase_margin_deg) {
                assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
            }
            // The boundary: a closed-loop pole on the unit circle there, by an
            // independent realization of the loop (`loops::gyro_pi`, built from
            // the state space, not from the product of transfer functions the
            // bisection's eigenvalues come from: those place it up to 2e-7 off).
            let gyro = azel_plant::sensors::GyroParams {
                natural_frequency_hz: 20.0,
                damping: 0.7,
                ..Default::default()
            };
            let timing = crate::tf::Timing::new(t, d).unwrap();
            let mut some = 0;
            for b in &fast.boundary {
                match (b.ki_max, s.ki_max(b.kp)) {
                    (Some(x), Some(y)) => {
                        let radius = |ki: f64| {
                            crate::loops::gyro_pi(g.k, g.a, &gyro, b.kp, ki, timing)
                                .unwrap()
                                .pole_radius()
                        };
                        assert_close("|z| at the cut", radius(x), 1.0, 1e-12, 0.0);
                        // The bisection's value: on the circle to its eigenvalues' error.
                        assert_close("|z| at the bisection's K_i,max", radius(y), 1.0, 1e-8, 0.0);
                        assert_close("sampled K_i,max", x, y, 0.0, 1e-3);
                        some += 1;
                    }
                    (x, y) => assert_eq!(x, y, "K_p = {}", b.kp),
                }
            }
            assert!(some > 20, "only {some} boundary points");
        }
    }

    /// The same on loops as run near the edge of stability: a two-mass axis
    /// (the `elevation-mode` numbers: 123 Hz mode, damping ratio 0.02) with a
    /// notch too shallow or too narrow for it, whose stable region is a few
    /// pixels or none; the cuts of a lightly damped mode lie close together.
    #[test]
    fn fast_map_equals_the_per_pixel_map_on_marginal_two_mass_loops() {
        use azel_control::{FilterChainConfig, FilterKind};
        let gyro = azel_plant::sensors::GyroParams::default();
        let timing = crate::tf::Timing::new(1e-3, 1e-4).unwrap();
        let none = FilterChainConfig::default();
        let scale =
            GyroLoop::new(200.0, 200.0, gyro.natural_frequency_rad_s(), gyro.damping).unwrap();
        let spec = MapSpec::new(
            GainRange {
                min: 0.1,
                max: 5.0,
                count: 40,
            },
            GainRange {
                min: 2.5,
                max: 300.0,
                count: 60,
            },
        )
        .unwrap();
        let mut stable_pixels = Vec::new();
        for (stiffness, depth_db, width_hz, inner) in [
            (2e6, 10.0, 20.0, [21.94, 1303.0]),
            (1e6, 10.0, 20.0, [10.0, 600.0]),
            (1e6, 37.6, 12.0, [10.0, 600.0]),
            (2e6, 0.0, 0.0, [21.94, 1303.0]),
        ] {
            let plant = crate::loops::RatePlant::two_mass(
                163.6,
                [4.0, 20.0],
                30.0,
                [stiffness, 103.0],
                false,
            );
            let mut chain = FilterChainConfig::default();
            if depth_db > 0.0 {
                chain.stages[0] = Some(FilterKind::Notch {
                    centre_hz: 123.3,
                    depth_db,
                    width_hz,
                });
            }
            let m = crate::loops::SampledOuterLoop::new(
                &plant,
                &gyro,
                Some(inner),
                [&chain, &none],
                timing,
                &scale,
            )
            .unwrap();
            let fast = sampled_phase_margin_map(&m, &spec).unwrap();
            let freq = FreqGrid::log(1e-3, 0.9999 * core::f64::consts::PI / 1e-3, 400).unwrap();
            let slow = pi_phase_margin_map(
                |w| m.plant_freq_response(w),
                |w| crate::loops::pi_freq_response(0.0, 1.0, 1e-3, w),
                |kp, ki| m.is_stable(kp, ki),
                &MapSpec { freq, ..spec },
            )
            .unwrap();
            assert_eq!(
                fast.stable, slow.stable,
                "k = {stiffness}, notch {depth_db} dB {width_hz} Hz"
            );
            for (a, b) in fast.phase_margin_deg.iter().zip(&slow.phase_margin_deg) {
                assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
            }
            stable_pixels.push(fast.stable.iter().filter(|&&x| x).count());
        }
        // Marginal indeed: a few stable pixels of 2,400, and none without a notch.
        assert!(
            stable_pixels[..3].iter().all(|&n| n > 0 && n < 200),
            "{stable_pixels:?}"
        );
        assert_eq!(stable_pixels[3], 0);
    }

    #[test]
    fn bad_ranges_are_named() {
        let g = realistic();
        let spec = MapSpec::new(
            GainRange {
                min: 1.0,
                max: 1.0,
                count: 5,
            },
            GainRange {
                min: 1.0,
                max: 2.0,
                count: 5,
            },
        )
        .unwrap();
        assert!(matches!(
            phase_margin_map(&g, &spec),
            Err(DesignError::BadRange { name: "kp", .. })
        ));
    }
}
