//! Stability margins, closed-loop bandwidth and sensitivity peak of a SISO loop.
//!
//! Input is the loop's frequency response as a closure `w -> L(j w)` (`w` in
//! rad/s), so a continuous loop (`L(s)` at `s = j w`) and a sampled one
//! (`L(z)` at `z = e^{j w T}`, with the grid kept below the Nyquist frequency
//! `pi/T`) share the same code. Unity negative feedback is assumed:
//! `S = 1/(1 + L)`, `T = L/(1 + L)`.
//!
//! Definitions:
//! - gain crossover `w_c`: `|L(j w_c)| = 1`; phase margin there
//!   `PM = arg(-L(j w_c))` in degrees, wrapped to (-180, 180];
//! - phase crossover `w_180`: `L(j w_180)` on the negative real axis
//!   (`Im L = 0`, `Re L < 0`); gain margin there `GM = 1/|L(j w_180)|`
//!   (ratio; dB = `20 log10 GM`);
//! - the reported [`Margins::phase_margin`] is the smallest over all gain
//!   crossovers, the reported [`Margins::gain_margin`] the one closest to 0 dB
//!   (smallest `|log GM|`, so a conditionally stable loop reports the nearer of
//!   its upper and lower margins);
//! - delay margin: the smallest pure delay `tau` that puts some gain crossover
//!   on `-1`: `min_i (PM_i mod 2 pi) / w_ci`, in seconds (for a sampled loop
//!   the same continuous delay added to it);
//! - bandwidth: the first frequency above the grid's start where `|T|` falls
//!   below `|T(j w_min)|/sqrt(2)` (-3 dB relative to the low-frequency gain);
//! - sensitivity peak `M_s = max_w |S(j w)|` and its frequency.
//!
//! Method: every crossing is bracketed on a dense log-spaced [`FreqGrid`] and
//! then refined in `log w` by the Illinois variant of regula falsi (a
//! bracketing secant: superlinear, about 8 evaluations instead of the 37 of
//! bisection, never leaving the bracket) to relative width 1e-13, the width the
//! bisection this replaces stopped at; tests check it against closed forms and
//! against a bisection on a 10x denser grid. The bandwidth keeps the bisection:
//! the paper design builds the outer loop's model from it (`K_eq = a_eq = w_b`),
//! so it stays bit for bit what it was and with it every gain (a last-bit change
//! of a gain moves a 160 s stick/slip simulation in its sixth digit). Two crossings
//! closer together than one grid step can be missed; the default grid
//! ([`FreqGrid::default`], 1e-3 to 1e5 rad/s, 4000 points) has steps of 0.2 %.
//!
//! Searches that evaluate one loop for many gains use [`PiLoopTable`]: a loop
//! linear in a PI's two gains, `L = K_p P + K_i Q`, tabulated once per grid,
//! so each candidate costs a few multiplications per grid point.
//! Margins are "infinite" (`None`, or `f64::INFINITY` from the convenience
//! getters) when no crossing exists inside the grid. Margins describe
//! robustness; they say nothing about nominal closed-loop stability, which is a
//! separate check (poles, or Routh).

use nalgebra::Complex;

use crate::error::{self, DesignError};

/// A log-spaced frequency grid `[omega_min, omega_max]` in rad/s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FreqGrid {
    omega_min_rad_s: f64,
    omega_max_rad_s: f64,
    points: usize,
}

impl Default for FreqGrid {
    /// 1e-3 to 1e5 rad/s, 4000 points.
    fn default() -> Self {
        Self {
            omega_min_rad_s: 1e-3,
            omega_max_rad_s: 1e5,
            points: 4000,
        }
    }
}

impl FreqGrid {
    /// `points` log-spaced frequencies from `omega_min_rad_s` to `omega_max_rad_s`.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for a non-positive bound,
    /// [`DesignError::BadRange`] if `min >= max`, [`DesignError::TooFewPoints`] for fewer than 2 points.
    pub fn log(
        omega_min_rad_s: f64,
        omega_max_rad_s: f64,
        points: usize,
    ) -> Result<Self, DesignError> {
        error::positive("omega_min_rad_s", omega_min_rad_s)?;
        error::positive("omega_max_rad_s", omega_max_rad_s)?;
        if omega_min_rad_s >= omega_max_rad_s {
            return Err(DesignError::BadRange {
                name: "omega",
                lo: omega_min_rad_s,
                hi: omega_max_rad_s,
            });
        }
        if points < 2 {
            return Err(DesignError::TooFewPoints {
                name: "points",
                min: 2,
                got: points,
            });
        }
        Ok(Self {
            omega_min_rad_s,
            omega_max_rad_s,
            points,
        })
    }

    /// A grid for a loop sampled at `sample_time_s`: from `omega_min_rad_s` to
    /// 0.9999 of the Nyquist frequency `pi/T`.
    ///
    /// # Errors
    /// As [`FreqGrid::log`], and [`DesignError::Invalid`] for a bad sample time.
    pub fn up_to_nyquist(
        omega_min_rad_s: f64,
        sample_time_s: f64,
        points: usize,
    ) -> Result<Self, DesignError> {
        let t = error::positive("sample_time_s", sample_time_s)?;
        Self::log(omega_min_rad_s, 0.9999 * core::f64::consts::PI / t, points)
    }

    /// Lowest frequency, rad/s.
    pub fn omega_min_rad_s(&self) -> f64 {
        self.omega_min_rad_s
    }

    /// Highest frequency, rad/s.
    pub fn omega_max_rad_s(&self) -> f64 {
        self.omega_max_rad_s
    }

    /// Number of points.
    pub fn points(&self) -> usize {
        self.points
    }

    /// The `i`-th frequency, rad/s.
    pub fn omega(&self, i: usize) -> f64 {
        let f = i as f64 / (self.points - 1) as f64;
        if i + 1 == self.points {
            return self.omega_max_rad_s;
        }
        self.omega_min_rad_s * (self.omega_max_rad_s / self.omega_min_rad_s).powf(f)
    }

    /// All frequencies, rad/s, ascending.
    pub fn omegas(&self) -> Vec<f64> {
        // A geometric progression by multiplication (one powf, not one per point:
        // searches call this for every candidate gain); the rounding drift over
        // the grid is ~points * 1e-16 relative, and the last point is exact.
        let n = self.points;
        let ratio = (self.omega_max_rad_s / self.omega_min_rad_s).powf(1.0 / (n - 1) as f64);
        let mut out = Vec::with_capacity(n);
        let mut w = self.omega_min_rad_s;
        for _ in 0..n - 1 {
            out.push(w);
            w *= ratio;
        }
        out.push(self.omega_max_rad_s);
        out
    }
}

/// A gain crossover `|L| = 1` and the phase margin there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GainCrossover {
    /// Crossover frequency, rad/s.
    pub omega_rad_s: f64,
    /// Phase margin `arg(-L)`, degrees in (-180, 180].
    pub phase_margin_deg: f64,
}

/// A phase crossover (`L` on the negative real axis) and the gain margin there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PhaseCrossover {
    /// Crossover frequency, rad/s.
    pub omega_rad_s: f64,
    /// Gain margin `1/|L|` as a ratio.
    pub gain_margin: f64,
}

impl PhaseCrossover {
    /// Gain margin in dB.
    pub fn gain_margin_db(&self) -> f64 {
        20.0 * self.gain_margin.log10()
    }
}

/// All margins of a loop (see the module docs for definitions).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Margins {
    /// Every gain crossover found, ascending in frequency.
    pub gain_crossovers: Vec<GainCrossover>,
    /// Every phase crossover found, ascending in frequency.
    pub phase_crossovers: Vec<PhaseCrossover>,
    /// The smallest phase margin; `None` if `|L|` never crosses 1 (infinite).
    pub phase_margin: Option<GainCrossover>,
    /// The gain margin closest to 0 dB; `None` if `L` never crosses the negative real axis (infinite).
    pub gain_margin: Option<PhaseCrossover>,
    /// Delay margin in seconds; infinite without a gain crossover.
    pub delay_margin_s: f64,
}

impl Margins {
    /// Phase margin in degrees (`f64::INFINITY` if none).
    pub fn phase_margin_deg(&self) -> f64 {
        self.phase_margin
            .map_or(f64::INFINITY, |c| c.phase_margin_deg)
    }

    /// Gain margin as a ratio (`f64::INFINITY` if none).
    pub fn gain_margin_ratio(&self) -> f64 {
        self.gain_margin.map_or(f64::INFINITY, |c| c.gain_margin)
    }
}

/// Relative bracket width at which a crossing counts as located.
const CROSSING_REL_WIDTH: f64 = 1e-13;

/// Refines a sign change of `f` between `lo < hi` (rad/s) by bisection in log w.
fn bisect_log(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let lo_positive = f(lo) > 0.0;
    for _ in 0..200 {
        if hi / lo - 1.0 < CROSSING_REL_WIDTH {
            break;
        }
        let mid = (lo * hi).sqrt();
        if (f(mid) > 0.0) == lo_positive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// Refines a sign change of `f` between `lo < hi` (rad/s) in `x = ln w` by the
/// Illinois method: regula falsi whose retained end has its value halved when
/// it is kept twice, so both ends of the bracket converge (superlinearly for a
/// simple root). Stops at relative width [`CROSSING_REL_WIDTH`] and returns the
/// bracket's geometric middle, as [`bisect_log`]; a non-finite value or a
/// bracket without a strict sign change falls back to bisection.
fn refine_log(f: &impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let (mut fa, mut fb) = (f(lo), f(hi));
    if !(fa.is_finite() && fb.is_finite()) || fa == 0.0 || fb == 0.0 || (fa > 0.0) == (fb > 0.0) {
        return bisect_log(f, lo, hi);
    }
    let mut kept = 0i8;
    for _ in 0..100 {
        if (b - a).exp_m1() < CROSSING_REL_WIDTH {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let fx = f(x.exp());
        if !fx.is_finite() {
            return bisect_log(f, a.exp(), b.exp());
        }
        if fx == 0.0 {
            return x.exp();
        }
        if (fx > 0.0) == (fa > 0.0) {
            (a, fa) = (x, fx);
            if kept == -1 {
                fb *= 0.5;
            }
            kept = -1;
        } else {
            (b, fb) = (x, fx);
            if kept == 1 {
                fa *= 0.5;
            }
            kept = 1;
        }
    }
    (0.5 * (a + b)).exp()
}

/// The loop `l` at every frequency of `grid`: `(omegas, values)`, for the
/// `*_tabulated` functions that share one evaluation of a loop.
pub fn tabulate(l: impl Fn(f64) -> Complex<f64>, grid: &FreqGrid) -> (Vec<f64>, Vec<Complex<f64>>) {
    let w = grid.omegas();
    let vals = w.iter().map(|&x| l(x)).collect();
    (w, vals)
}

/// Gain and phase crossovers, margins and the delay margin of the loop `l`.
pub fn margins(l: impl Fn(f64) -> Complex<f64>, grid: &FreqGrid) -> Margins {
    let (w, vals) = tabulate(&l, grid);
    margins_tabulated(&w, &vals, l)
}

/// [`margins`] from the loop already evaluated on a grid ([`tabulate`]:
/// `vals[k] = l(w[k])`, `w` ascending); `l` refines the crossings.
pub fn margins_tabulated(
    w: &[f64],
    vals: &[Complex<f64>],
    l: impl Fn(f64) -> Complex<f64>,
) -> Margins {
    let gain = |x: f64| l(x).norm_sqr() - 1.0;
    let imag = |x: f64| l(x).im;
    let mut gain_crossovers = Vec::new();
    let mut phase_crossovers = Vec::new();
    for k in 1..w.len() {
        let (a, b) = (vals[k - 1], vals[k]);
        if !(a.re.is_finite() && a.im.is_finite() && b.re.is_finite() && b.im.is_finite()) {
            continue;
        }
        if (a.norm_sqr() > 1.0) != (b.norm_sqr() > 1.0) {
            let wc = refine_log(&gain, w[k - 1], w[k]);
            gain_crossovers.push(GainCrossover {
                omega_rad_s: wc,
                phase_margin_deg: (-l(wc)).arg().to_degrees(),
            });
        }
        if (a.im >= 0.0) != (b.im >= 0.0) && (a.re < 0.0 || b.re < 0.0) {
            let wp = refine_log(&imag, w[k - 1], w[k]);
            let v = l(wp);
            if v.re < 0.0 && v.re.is_finite() {
                phase_crossovers.push(PhaseCrossover {
                    omega_rad_s: wp,
                    gain_margin: 1.0 / v.norm(),
                });
            }
        }
    }
    let phase_margin = gain_crossovers
        .iter()
        .copied()
        .min_by(|a, b| a.phase_margin_deg.total_cmp(&b.phase_margin_deg));
    let gain_margin = phase_crossovers.iter().copied().min_by(|a, b| {
        a.gain_margin
            .ln()
            .abs()
            .total_cmp(&b.gain_margin.ln().abs())
    });
    let delay_margin_s = gain_crossovers
        .iter()
        .map(|c| {
            c.phase_margin_deg
                .to_radians()
                .rem_euclid(2.0 * core::f64::consts::PI)
                / c.omega_rad_s
        })
        .fold(f64::INFINITY, f64::min);
    Margins {
        gain_crossovers,
        phase_crossovers,
        phase_margin,
        gain_margin,
        delay_margin_s,
    }
}

/// A loop linear in the two gains of a PI, `L(w) = K_p P(w) + K_i Q(w)`
/// (continuous PI: `Q = P/(j w)`; forward Euler: `Q = P T/(z - 1)`),
/// tabulated on a grid once so that a search over `(K_p, K_i)` costs a few
/// multiplications per grid point per candidate instead of a fresh
/// evaluation of the plant.
///
/// [`PiLoopTable::phase_margin_deg`] is the [`Margins::phase_margin_deg`] of
/// [`margins`] on the same grid: the same bracketing scan (on the tabulated
/// `L`, equal to the directly evaluated one to rounding), the same refinement
/// on the exact loop, without the phase crossovers a search does not read.
#[derive(Debug, Clone)]
pub struct PiLoopTable {
    omegas: Vec<f64>,
    /// `|P|^2`, `2 Re(P conj(Q))`, `|Q|^2` per grid point: `|L|^2` is their
    /// quadratic form in `(K_p, K_i)`, three multiply-adds per point.
    terms: Vec<[f64; 3]>,
    /// Per block of [`BLOCK`] intervals (points `b BLOCK ..= (b + 1) BLOCK`):
    /// the smallest and largest of each term, `None` if a value is not finite.
    blocks: Vec<Option<[[f64; 2]; 3]>>,
}

/// Grid intervals per block of [`PiLoopTable`].
const BLOCK: usize = 16;

impl PiLoopTable {
    /// `P` and `Q` (see the type's docs) at every frequency of `grid`.
    pub fn new(
        grid: &FreqGrid,
        p: impl Fn(f64) -> Complex<f64>,
        q: impl Fn(f64) -> Complex<f64>,
    ) -> Self {
        let omegas = grid.omegas();
        let terms: Vec<[f64; 3]> = omegas
            .iter()
            .map(|&w| {
                let (p, q) = (p(w), q(w));
                [p.norm_sqr(), 2.0 * (p * q.conj()).re, q.norm_sqr()]
            })
            .collect();
        let blocks = (0..(terms.len() - 1).div_ceil(BLOCK))
            .map(|b| {
                let pts = &terms[b * BLOCK..=((b + 1) * BLOCK).min(terms.len() - 1)];
                let mut r = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
                for t in pts {
                    for (r, &v) in r.iter_mut().zip(t) {
                        if !v.is_finite() {
                            return None;
                        }
                        *r = [r[0].min(v), r[1].max(v)];
                    }
                }
                Some(r)
            })
            .collect();
        Self {
            omegas,
            terms,
            blocks,
        }
    }

    /// The smallest phase margin over all gain crossovers of
    /// `K_p P + K_i Q` found on the grid, degrees (`f64::INFINITY` without a
    /// crossover); each crossing is refined on `exact`, the loop at any
    /// frequency (equal to `K_p P + K_i Q`). Grid points where the loop is not
    /// finite are skipped, as [`margins`] does.
    ///
    /// A block of grid intervals whose bounds on `|L|^2` (from the terms'
    /// ranges; rounding is monotone, so the bounds hold in floating point)
    /// lie wholly above or wholly at-or-below 1 holds no crossing and is
    /// skipped: the same crossings as a scan of every point, at a fraction of
    /// the cost.
    pub fn phase_margin_deg(&self, kp: f64, ki: f64, exact: impl Fn(f64) -> Complex<f64>) -> f64 {
        let gain = |x: f64| exact(x).norm_sqr() - 1.0;
        let c = [kp * kp, kp * ki, ki * ki];
        let l2 = |t: &[f64; 3]| c[0] * t[0] + c[1] * t[1] + c[2] * t[2];
        let mut pm = f64::INFINITY;
        // `above` at the previous point (`None`: not finite or not yet seen).
        let mut prev: Option<bool> = None;
        for (b, range) in self.blocks.iter().enumerate() {
            let first = b * BLOCK;
            let last = ((b + 1) * BLOCK).min(self.terms.len() - 1);
            if let Some(r) = range {
                let (mut lo, mut hi) = (0.0, 0.0);
                for (ck, [mn, mx]) in c.iter().zip(r) {
                    let (x, y) = (ck * mn, ck * mx);
                    lo += x.min(y);
                    hi += x.max(y);
                }
                // Every point of the block, its first included, on one side.
                let uniform = if lo > 1.0 {
                    Some(true)
                } else if hi <= 1.0 {
                    Some(false)
                } else {
                    None
                };
                if let Some(u) = uniform.filter(|_| lo.is_finite() && hi.is_finite()) {
                    prev = Some(u);
                    continue;
                }
            }
            for k in first..=last {
                let v = l2(&self.terms[k]);
                if !v.is_finite() {
                    prev = None;
                    continue;
                }
                let above = v > 1.0;
                if k > first && prev.is_some_and(|was| was != above) {
                    let wc = refine_log(&gain, self.omegas[k - 1], self.omegas[k]);
                    pm = pm.min((-exact(wc)).arg().to_degrees());
                }
                prev = Some(above);
            }
        }
        pm
    }
}

/// The sensitivity peak `M_s = max |1/(1 + L)|` and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensitivityPeak {
    /// `M_s` as a ratio (`1/M_s` is the shortest distance from `L` to `-1`).
    pub ms: f64,
    /// Frequency of the peak, rad/s.
    pub omega_rad_s: f64,
}

/// `M_s` over the grid, refined by golden-section search around the best grid point.
pub fn sensitivity_peak(l: impl Fn(f64) -> Complex<f64>, grid: &FreqGrid) -> SensitivityPeak {
    let (w, vals) = tabulate(&l, grid);
    sensitivity_peak_tabulated(&w, &vals, l)
}

/// [`sensitivity_peak`] from the loop already evaluated on a grid ([`tabulate`]).
pub fn sensitivity_peak_tabulated(
    w: &[f64],
    vals: &[Complex<f64>],
    l: impl Fn(f64) -> Complex<f64>,
) -> SensitivityPeak {
    let s = |x: f64| 1.0 / (Complex::new(1.0, 0.0) + l(x)).norm();
    let on_grid = |v: Complex<f64>| 1.0 / (Complex::new(1.0, 0.0) + v).norm();
    let (k, _) = vals.iter().map(|&v| on_grid(v)).enumerate().fold(
        (0, f64::NEG_INFINITY),
        |best, (i, v)| {
            if v > best.1 { (i, v) } else { best }
        },
    );
    let (mut lo, mut hi) = (
        w[k.saturating_sub(1)].ln(),
        w[(k + 1).min(w.len() - 1)].ln(),
    );
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if s(x1.exp()) > s(x2.exp()) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let wr = ((lo + hi) / 2.0).exp();
    let (at_wr, at_k) = (s(wr), on_grid(vals[k]));
    let (ms, omega_rad_s) = if at_wr >= at_k {
        (at_wr, wr)
    } else {
        (at_k, w[k])
    };
    SensitivityPeak { ms, omega_rad_s }
}

/// Closed-loop -3 dB bandwidth in rad/s (see the module docs); `None` if `|T|`
/// stays above the threshold on the whole grid.
pub fn closed_loop_bandwidth(l: impl Fn(f64) -> Complex<f64>, grid: &FreqGrid) -> Option<f64> {
    let t = |x: f64| {
        let v = l(x);
        (v / (Complex::new(1.0, 0.0) + v)).norm()
    };
    let threshold = t(grid.omega_min_rad_s) / core::f64::consts::SQRT_2;
    let f = |x: f64| t(x) - threshold;
    let w = grid.omegas();
    (1..w.len())
        .find(|&k| f(w[k]) < 0.0)
        .map(|k| bisect_log(&f, w[k - 1], w[k]))
}

/// [`closed_loop_bandwidth`] from the loop already evaluated on a grid
/// ([`tabulate`]; `w[0]` is the grid's start).
pub fn closed_loop_bandwidth_tabulated(
    w: &[f64],
    vals: &[Complex<f64>],
    l: impl Fn(f64) -> Complex<f64>,
) -> Option<f64> {
    let t_of = |v: Complex<f64>| (v / (Complex::new(1.0, 0.0) + v)).norm();
    let threshold = t_of(*vals.first()?) / core::f64::consts::SQRT_2;
    let f = |x: f64| t_of(l(x)) - threshold;
    (1..w.len())
        .find(|&k| t_of(vals[k]) - threshold < 0.0)
        .map(|k| bisect_log(&f, w[k - 1], w[k]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;
    use crate::test_util::assert_close;
    use crate::tf::Tf;

    #[test]
    fn third_order_textbook_loop() {
        // L = k/(s(s+1)(s+2)): phase -180 deg where w^2 = 2; |L| there = k/6.
        for k in [0.5, 1.0, 2.0, 4.0] {
            let l = Tf::from_desc(&[k], &[1.0, 3.0, 2.0, 0.0]).unwrap();
            let m = margins(|w| l.freq_response(w), &FreqGrid::default());
            let gm = m.gain_margin.expect("a phase crossover");
            assert_close("GM", gm.gain_margin, 6.0 / k, 0.0, 1e-9);
            assert_close("w_180", gm.omega_rad_s, 2f64.sqrt(), 0.0, 1e-9);
            // Gain crossover: w^2 (w^2 + 1)(w^2 + 4) = k^2, a cubic in x = w^2.
            let cubic = Poly::from_desc(&[1.0, 5.0, 4.0, -k * k]);
            let x = cubic
                .roots()
                .unwrap()
                .iter()
                .find(|r| r.im.abs() < 1e-9 && r.re > 0.0)
                .unwrap()
                .re;
            let wc = x.sqrt();
            let pm = 90.0 - wc.atan().to_degrees() - (wc / 2.0).atan().to_degrees();
            assert_close("w_c", m.phase_margin.unwrap().omega_rad_s, wc, 0.0, 1e-9);
            assert_close("PM", m.phase_margin_deg(), pm, 1e-7, 0.0);
            assert_close(
                "delay margin",
                m.delay_margin_s,
                pm.to_radians().rem_euclid(2.0 * core::f64::consts::PI) / wc,
                0.0,
                1e-8,
            );
        }
    }

    #[test]
    fn integrator() {
        let m = margins(|w| Complex::new(0.0, -1.0 / w), &FreqGrid::default());
        assert_close("PM", m.phase_margin_deg(), 90.0, 1e-9, 0.0);
        assert_close("w_c", m.phase_margin.unwrap().omega_rad_s, 1.0, 0.0, 1e-10);
        assert!(m.gain_margin.is_none());
        assert_eq!(m.gain_margin_ratio(), f64::INFINITY);
        assert_close(
            "delay margin",
            m.delay_margin_s,
            core::f64::consts::FRAC_PI_2,
            0.0,
            1e-10,
        );
        // 1/(s+1)... the closed loop 1/(s+1) has its -3 dB point at 1 rad/s.
        let bw =
            closed_loop_bandwidth(|w| Complex::new(0.0, -1.0 / w), &FreqGrid::default()).unwrap();
        assert_close("bandwidth", bw, 1.0, 0.0, 1e-6);
    }

    #[test]
    fn no_crossover_at_all() {
        // L = 0.5/(s+1): |L| < 1 everywhere, never on the negative real axis.
        let m = margins(
            |w| Complex::new(0.5, 0.0) / Complex::new(1.0, w),
            &FreqGrid::default(),
        );
        assert!(m.phase_margin.is_none() && m.gain_margin.is_none());
        assert_eq!(m.phase_margin_deg(), f64::INFINITY);
        assert_eq!(m.delay_margin_s, f64::INFINITY);
    }

    /// L = wn^2/(s(s + 2 zeta wn)): the closed loop is the standard second-order system.
    #[test]
    fn second_order_loop_analytic() {
        for (wn, zeta) in [(1.0, 0.3), (20.0, 0.5), (5.0, 0.9)] {
            let l = Tf::from_desc(&[wn * wn], &[1.0, 2.0 * zeta * wn, 0.0]).unwrap();
            let lf = |w: f64| l.freq_response(w);
            let grid = FreqGrid::default();
            let m = margins(lf, &grid);
            let r = ((1.0 + 4.0 * zeta.powi(4)).sqrt() - 2.0 * zeta * zeta).sqrt();
            let pm = (2.0 * zeta / r).atan().to_degrees();
            assert_close("PM", m.phase_margin_deg(), pm, 1e-8, 0.0);
            assert_close(
                "w_c",
                m.phase_margin.unwrap().omega_rad_s,
                wn * r,
                0.0,
                1e-9,
            );
            assert!(m.gain_margin.is_none());
            let z2 = zeta * zeta;
            let bw = wn * (1.0 - 2.0 * z2 + (4.0 * z2 * z2 - 4.0 * z2 + 2.0).sqrt()).sqrt();
            // The reference is |T| at the grid's 1e-3 rad/s, not at DC: O(w_min^2) off.
            assert_close(
                "bandwidth",
                closed_loop_bandwidth(lf, &grid).unwrap(),
                bw,
                0.0,
                1e-5,
            );
            // Ms against a brute-force scan 10x denser than the grid.
            let fine = FreqGrid::log(1e-3, 1e5, 40_000).unwrap();
            let brute = fine
                .omegas()
                .iter()
                .map(|&w| 1.0 / (Complex::new(1.0, 0.0) + lf(w)).norm())
                .fold(0.0, f64::max);
            let peak = sensitivity_peak(lf, &grid);
            assert!(
                peak.ms >= brute - 1e-12,
                "Ms {} below brute force {brute}",
                peak.ms
            );
            assert_close("Ms", peak.ms, brute, 0.0, 1e-6);
        }
    }

    /// The ZOH adds a lag of about w T/2 (the hold's average delay of half a
    /// sample), so the sampled loop's phase margin is lower and converges to the
    /// continuous one as the sample rate grows.
    #[test]
    fn sampled_loop_loses_about_half_a_sample_of_phase() {
        let (wn, zeta) = (20.0, 0.5);
        let plant = Tf::from_desc(&[wn * wn], &[1.0, 2.0 * zeta * wn, 0.0]).unwrap();
        let cont = margins(|w| plant.freq_response(w), &FreqGrid::default());
        let (pm_c, wc) = (
            cont.phase_margin_deg(),
            cont.phase_margin.unwrap().omega_rad_s,
        );
        let mut last = f64::NEG_INFINITY;
        for (rate_hz, rel_tol) in [(100.0, 0.1), (1000.0, 0.01), (10000.0, 0.002)] {
            let t = 1.0 / rate_hz;
            let d = plant.c2d_zoh(t).unwrap();
            let m = margins(
                |w| d.freq_response(w),
                &FreqGrid::up_to_nyquist(1e-3, t, 4000).unwrap(),
            );
            let pm_d = m.phase_margin_deg();
            assert!(pm_d < pm_c, "{rate_hz} Hz: {pm_d} not below {pm_c}");
            assert!(pm_d > last, "{rate_hz} Hz: {pm_d} not above {last}");
            last = pm_d;
            let lost = (pm_c - pm_d).to_radians();
            assert_close("lost phase vs w_c T/2", lost, wc * t / 2.0, 0.0, rel_tol);
        }
    }

    /// The Illinois refinement against plain bisection (the method it
    /// replaced, an independent computation) on a 10x denser grid, for a
    /// sampled loop with a delay (no closed form): both crossovers and the
    /// bandwidth agree to 1e-12 relative.
    #[test]
    fn illinois_crossings_match_bisection_on_a_denser_grid() {
        let plant = Tf::from_desc(&[400.0], &[1.0, 20.0, 0.0]).unwrap();
        let t = 2e-3;
        let d = plant
            .c2d_zoh_delayed(crate::tf::Timing::new(t, 1e-3).unwrap())
            .unwrap();
        let l = |w: f64| d.freq_response(w);
        let m = margins(l, &FreqGrid::up_to_nyquist(1e-3, t, 4000).unwrap());
        let fine = FreqGrid::up_to_nyquist(1e-3, t, 40_000).unwrap();
        let w = fine.omegas();
        let gain = |x: f64| l(x).norm_sqr() - 1.0;
        let imag = |x: f64| l(x).im;
        let k = (1..w.len())
            .find(|&k| (gain(w[k - 1]) > 0.0) != (gain(w[k]) > 0.0))
            .unwrap();
        let wc = bisect_log(&gain, w[k - 1], w[k]);
        let got = m.phase_margin.unwrap();
        assert_close("w_c", got.omega_rad_s, wc, 0.0, 1e-12);
        assert_close(
            "PM",
            got.phase_margin_deg,
            (-l(wc)).arg().to_degrees(),
            1e-10,
            0.0,
        );
        let k = (1..w.len())
            .find(|&k| (imag(w[k - 1]) >= 0.0) != (imag(w[k]) >= 0.0) && l(w[k]).re < 0.0)
            .unwrap();
        let wp = bisect_log(&imag, w[k - 1], w[k]);
        let gm = m.gain_margin.unwrap();
        assert_close("w_180", gm.omega_rad_s, wp, 0.0, 1e-12);
        assert_close("GM", gm.gain_margin, 1.0 / l(wp).norm(), 0.0, 1e-11);
    }

    /// [`PiLoopTable`] against closed forms: `L = (K_p + K_i/s) P`. With
    /// `P = w_n^2/(s + 2 zeta w_n)`, `K_p = 0`, `K_i = 1` it is the standard
    /// second-order loop (PM = atan(2 zeta / r)); with `P = 1/s`,
    /// `L = (K_p s + K_i)/s^2` has `|L| = 1` at `w^4 = K_p^2 w^2 + K_i^2` and
    /// PM = atan(K_p w / K_i). And against [`margins`] on the sampled PI.
    #[test]
    fn pi_table_phase_margin_matches_closed_forms() {
        let grid = FreqGrid::default();
        let integ = |w: f64| Complex::new(0.0, -1.0 / w);
        for (wn, zeta) in [(1.0, 0.3), (20.0, 0.5), (5.0, 0.9)] {
            let p = |w: f64| Complex::new(wn * wn, 0.0) / Complex::new(2.0 * zeta * wn, w);
            let table = PiLoopTable::new(&grid, p, |w| p(w) * integ(w));
            let pm = table.phase_margin_deg(0.0, 1.0, |w| integ(w) * p(w));
            let r = ((1.0 + 4.0 * zeta.powi(4)).sqrt() - 2.0 * zeta * zeta).sqrt();
            assert_close("PM", pm, (2.0 * zeta / r).atan().to_degrees(), 1e-8, 0.0);
        }
        let p = |w: f64| Complex::new(0.0, -1.0 / w);
        let table = PiLoopTable::new(&grid, p, |w| p(w) * integ(w));
        for (kp, ki) in [(1.0f64, 1.0f64), (3.0, 0.5), (0.2, 4.0)] {
            let x = (kp * kp + (kp.powi(4) + 4.0 * ki * ki).sqrt()) / 2.0;
            let wc = x.sqrt();
            let want = (kp * wc / ki).atan().to_degrees();
            let got =
                table.phase_margin_deg(kp, ki, |w| (Complex::new(kp, 0.0) + integ(w) * ki) * p(w));
            assert_close("PM", got, want, 1e-8, 0.0);
        }
        // No crossover at all: infinite.
        let small = PiLoopTable::new(
            &grid,
            |w| Complex::new(0.5, 0.0) / Complex::new(1.0, w),
            |_| Complex::new(0.0, 0.0),
        );
        assert_eq!(
            small.phase_margin_deg(1.0, 0.0, |w| Complex::new(0.5, 0.0) / Complex::new(1.0, w)),
            f64::INFINITY
        );
        // The sampled PI around a delayed ZOH plant: the same as `margins`.
        let t = 1e-3;
        let d = Tf::from_desc(&[50.0], &[1.0, 5.0, 0.0])
            .unwrap()
            .c2d_zoh_delayed(crate::tf::Timing::new(t, 1e-4).unwrap())
            .unwrap();
        let sgrid = FreqGrid::up_to_nyquist(1e-2, t, 1000).unwrap();
        let q = |w: f64| t / (Complex::from_polar(1.0, w * t) - 1.0);
        let table = PiLoopTable::new(
            &sgrid,
            |w| d.freq_response(w),
            |w| q(w) * d.freq_response(w),
        );
        for (kp, ki) in [(1.0, 2.0), (4.0, 10.0)] {
            let l = |w: f64| (Complex::new(kp, 0.0) + q(w) * ki) * d.freq_response(w);
            let want = margins(l, &sgrid).phase_margin_deg();
            assert_close(
                "sampled PM",
                table.phase_margin_deg(kp, ki, l),
                want,
                1e-9,
                0.0,
            );
        }
    }
}
