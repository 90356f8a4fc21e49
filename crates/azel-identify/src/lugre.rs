//! LuGre's `F_s`, `sigma_0` and `sigma_1` by output error: the model, its bristle
//! state `z` carried along the logged commands, against the logged rate.
//!
//! **Why not an equation error.** The bristle deflection is not measured. Reading
//! it as `z ~ x - x_r` holds only while `sigma_0 |z| << g(v)`; the presliding
//! experiment drives it to 0.4 `F_s`, where `dz/dx = 1 - sgn(v) sigma_0 z / g(v)`
//! differs from 1 by up to 40 % and the axis creeps (the hysteresis). And under
//! LuGre the breakaway torque is not `F_s`: presliding creep brings the bristles
//! to `g(v)` while the drive is still below it, and the axis slips below `F_s`
//! (the torque at detected breakaway read `F_s` 13-20 % low).
//!
//! **Fit.** Parameters `p = [ln(F_s+ - F_c+), ln(F_s- - F_c-), ln sigma_0, ln sigma_1,
//! ln B+, ln B-]` (so `F_s > F_c` and `sigma, B > 0` hold everywhere); the sliding
//! fit's `J`, `F_c`, `F_v` fixed. `B` is fitted here too: in presliding the
//! creep speeds (~1 mrad/s) already lower `g(v)` by the Stribeck drop, and the
//! slip after breakaway is set by it. The stretches: every breakaway ramp from its
//! start at rest to 0.25 s past the detected motion (the slip that follows
//! breakaway is what tells a model that breaks away from one that does not), and every presliding stretch
//! (drive below 0.7 `F_s`, after at least 0.5 s at rest with no command). Each is
//! simulated from rest with relaxed bristles ([`crate::model`]: azel's integrator,
//! the same law (16)); the residuals are `v_sim - v_log` at every sample.
//! Levenberg-Marquardt (the `levenberg-marquardt` crate) minimises their sum of
//! squares, with forward-difference Jacobians (a column of one direction's `F_s`
//! or `B` re-simulates only the stretches that move that way). The covariance is
//! Newey-West's (correlated residuals) with the error of the held `J`, `F_c+-`,
//! `F_v+-` (the sliding fit's covariance) carried in to first order
//! ([`fit::newey_west_propagated`]); `F_s = F_c + exp(q)` takes `F_c`'s variance
//! and its covariance with `q` too.
//!
//! **Start.** `F_s` from the detected breakaways (low, as said); `sigma_0` from a
//! logarithmic scan from 10^3 to 10^9 N m/rad (13 points) on the presliding
//! stretches with `sigma_1 = 0.7 sqrt(sigma_0 J)` (damping ratio 0.35); the best
//! point starts the fit. The nominal plant's guess is not used: bristle
//! stiffness is rarely known within a factor of ten.

use azel_plant::PlatformParams;

use crate::fit::{self, Fit, Residuals};
use crate::identify::AxisData;
use crate::model::{self, Start};

/// One simulated stretch: log, first sample, end (exclusive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stretch {
    /// Index into the axis data.
    pub log: usize,
    /// First sample (the axis at rest).
    pub from: usize,
    /// End, exclusive.
    pub to: usize,
    /// A presliding stretch (not a breakaway ramp).
    pub presliding: bool,
    /// A breakaway ramp's direction (`+1`, `-1`; 0 for presliding).
    pub sign: f64,
}

/// The output-error problem.
pub(crate) struct OutputError<'a, 'b> {
    pub data: &'a [AxisData<'b>],
    pub stretches: &'a [Stretch],
    pub axis: usize,
    /// The plant with the sliding fit's values on this axis.
    pub plant: PlatformParams,
    /// `J` of the axis (for the scan's damping).
    pub inertia_kg_m2: f64,
    /// The covariance of the held sliding-fit values [`HELD`] (row-major 5 x 5),
    /// when the sliding fit gives it: propagated into this fit's intervals.
    pub held_covariance: Option<[f64; 25]>,
}

/// The sliding fit's values the output error holds, in this order:
/// `J`, `F_v+`, `F_c+`, `F_v-`, `F_c-` (their indices in the sliding fit's
/// parameter vector: 0, 1, 2, 4, 5).
pub(crate) const HELD: [usize; 5] = [0, 1, 2, 4, 5];

/// The output-error fit: the estimate (its covariance with the held values'
/// error carried in) and `Cov(p, theta)` with the held values, row-major `6 x 5`
/// (zero for a parameter held at its start).
pub(crate) struct LugreFit {
    pub fit: Fit,
    pub cross: Vec<f64>,
}

impl OutputError<'_, '_> {
    fn plant_at(&self, p: &[f64]) -> PlatformParams {
        self.plant_from(self.plant, p)
    }

    /// The plant with held value `k` ([`HELD`]'s order) changed by `h`.
    fn held_plant(&self, k: usize, h: f64) -> PlatformParams {
        let mut q = self.plant;
        if k == 0 {
            // J_psi = I_zz1 + I_zz2 + (I_xx2 - I_zz2) sin^2 theta: one more I_zz1 is one
            // more J at every elevation.
            if self.axis == 0 {
                q.inertia.izz1_kg_m2 += h;
            } else {
                q.inertia.iyy2_kg_m2 += h;
            }
            return q;
        }
        let ax = if self.axis == 0 {
            &mut q.azimuth
        } else {
            &mut q.elevation
        };
        let side = if k <= 2 {
            &mut ax.friction.positive
        } else {
            &mut ax.friction.negative
        };
        if k % 2 == 1 {
            side.viscous_nm_s_per_rad += h;
        } else {
            side.coulomb_nm += h;
        }
        q
    }

    /// The held value `k` ([`HELD`]'s order) in the plant.
    fn held_value(&self, k: usize) -> f64 {
        let ax = self.plant.axes()[self.axis];
        match k {
            0 => self.inertia_kg_m2,
            1 => ax.friction.positive.viscous_nm_s_per_rad,
            2 => ax.friction.positive.coulomb_nm,
            3 => ax.friction.negative.viscous_nm_s_per_rad,
            _ => ax.friction.negative.coulomb_nm,
        }
    }

    /// `dr / d theta` at `p` by forward differences (relative step 1e-4),
    /// column-major `m x 5` ([`HELD`]'s order).
    fn held_jacobian(&self, p: &[f64]) -> Vec<f64> {
        let m = self.len();
        let mut r0 = vec![0.0; m];
        self.residuals_on(self.plant_at(p), &mut r0);
        let visits = self.visits(&r0);
        let mut j = vec![0.0; m * HELD.len()];
        for k in 0..HELD.len() {
            let h = 1e-4 * self.held_value(k).abs().max(1e-3);
            let col = &mut j[k * m..(k + 1) * m];
            let side = match k {
                0 => None,
                1 | 2 => Some(0),
                _ => Some(1),
            };
            let plant = self.plant_from(self.held_plant(k, h), p);
            self.residuals_where(plant, col, &r0, &visits, side);
            for (c, r) in col.iter_mut().zip(&r0) {
                *c = (*c - r) / h;
            }
        }
        j
    }

    /// Which directions (`[positive, negative]`) each stretch's simulated rate
    /// takes at the samples, from its residuals `r` (`v_sim = r + v_log`; a
    /// diverged stretch counts as both).
    fn visits(&self, r: &[f64]) -> Vec<[bool; 2]> {
        let mut out = Vec::with_capacity(self.stretches.len());
        let mut o = 0;
        for s in self.stretches {
            let d = &self.data[s.log];
            let n = s.to - s.from;
            let mut v = [false; 2];
            for (ri, vl) in r[o..o + n].iter().zip(&d.v[s.from..s.to]) {
                let vs = ri + vl;
                if ri.abs() >= 1e3 || !vs.is_finite() {
                    v = [true; 2];
                    break;
                }
                v[0] |= vs > 0.0;
                v[1] |= vs < 0.0;
            }
            out.push(v);
            o += n;
        }
        out
    }

    /// The residuals of `plant` into `r`, simulating only the stretches that
    /// take direction `side` (`0` positive, `1` negative; `None`: all) and copying
    /// the others from `base`. A parameter of one direction's friction (its
    /// `F_s`, `B`, `F_c`, `F_v`) does not act on a stretch that never moves that
    /// way: at `v = 0` LuGre's friction `sigma_0 z + sigma_1 dz/dt + F_v v` with
    /// `dz/dt = v - sigma_0 |v| z / g(v)` does not depend on `g` or `F_v`.
    fn residuals_where(
        &self,
        plant: PlatformParams,
        r: &mut [f64],
        base: &[f64],
        visits: &[[bool; 2]],
        side: Option<usize>,
    ) {
        let mut o = 0;
        for (s, v) in self.stretches.iter().zip(visits) {
            let n = s.to - s.from;
            let out = &mut r[o..o + n];
            if side.is_some_and(|k| !v[k]) {
                out.copy_from_slice(&base[o..o + n]);
            } else {
                self.stretch_residuals(&plant, s, out);
            }
            o += n;
        }
    }

    /// One stretch's residuals `v_sim - v_log` into `out` (a non-finite one: 1e3).
    fn stretch_residuals(&self, plant: &PlatformParams, s: &Stretch, out: &mut [f64]) {
        let d = &self.data[s.log];
        model::simulate_rate(plant, self.axis, d, s.from, s.to, Start::REST, out);
        for (v, log) in out.iter_mut().zip(&d.v[s.from..s.to]) {
            *v -= log;
            if !v.is_finite() {
                *v = 1e3;
            }
        }
    }

    /// `base` with the fitted parameters `p`.
    fn plant_from(&self, base: PlatformParams, p: &[f64]) -> PlatformParams {
        let mut q = base;
        let ax = if self.axis == 0 {
            &mut q.azimuth
        } else {
            &mut q.elevation
        };
        let f = &mut ax.friction;
        f.positive.static_nm = f.positive.coulomb_nm + p[0].clamp(-30.0, 10.0).exp();
        f.negative.static_nm = f.negative.coulomb_nm + p[1].clamp(-30.0, 10.0).exp();
        // Kept within the plant's valid range so exp cannot overflow.
        f.lugre.sigma0_nm_per_rad = p[2].clamp(0.0, 30.0).exp();
        f.lugre.sigma1_nm_s_per_rad = p[3].clamp(-10.0, 25.0).exp();
        if p.len() == 6 {
            f.positive.stribeck_s_per_rad = p[4].clamp(0.0, 14.0).exp();
            f.negative.stribeck_s_per_rad = p[5].clamp(0.0, 14.0).exp();
        }
        q
    }

    fn residuals(&self, p: &[f64], r: &mut [f64]) {
        self.residuals_on(self.plant_at(p), r);
    }

    /// The residuals of `plant` (all its parameters set).
    fn residuals_on(&self, plant: PlatformParams, r: &mut [f64]) {
        let mut o = 0;
        for s in self.stretches {
            let n = s.to - s.from;
            self.stretch_residuals(&plant, s, &mut r[o..o + n]);
            o += n;
        }
    }

    /// The sum of squares at `p` over the stretches flagged by `keep`.
    fn ssr_where(&self, p: &[f64], keep: impl Fn(&Stretch) -> bool) -> f64 {
        let plant = self.plant_at(p);
        let mut ssr = 0.0;
        let mut buf = Vec::new();
        for s in self.stretches.iter().filter(|s| keep(s)) {
            let d = &self.data[s.log];
            buf.resize(s.to - s.from, 0.0);
            model::simulate_rate(&plant, self.axis, d, s.from, s.to, Start::REST, &mut buf);
            ssr += buf
                .iter()
                .zip(&d.v[s.from..s.to])
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
        }
        if ssr.is_finite() { ssr } else { f64::INFINITY }
    }

    /// The starting `ln sigma_0`, `ln sigma_1` (module doc): a scan on the
    /// stretches `presliding` flags.
    pub fn scan_sigma0(&self, p: &[f64], presliding: impl Fn(&Stretch) -> bool) -> [f64; 2] {
        let mut best = (f64::INFINITY, [p[2], p[3]]);
        for g in 0..=12 {
            let ln_s0 = (1e3f64).ln() + f64::from(g) * (1e6f64).ln() / 12.0;
            let ln_s1 = (0.7 * (ln_s0.exp() * self.inertia_kg_m2).sqrt()).ln();
            let q = [p[0], p[1], ln_s0, ln_s1];
            let s = self.ssr_where(&q, &presliding);
            if s < best.0 {
                best = (s, [ln_s0, ln_s1]);
            }
        }
        best.1
    }

    /// The starting `ln(F_s - F_c)` of direction `side` (0 positive, 1 negative):
    /// a scan of `F_s / F_c` from 1.02 to 4 (12 logarithmic points) on that
    /// direction's breakaway ramps.
    pub fn scan_fs(&self, p: &[f64], side: usize) -> f64 {
        let sign = if side == 0 { 1.0 } else { -1.0 };
        let ax = self.plant.axes()[self.axis];
        let fc = ax.friction.side(sign).coulomb_nm;
        let mut best = (f64::INFINITY, p[side]);
        for g in 0..12 {
            let ratio = 1.02 * (4.0f64 / 1.02).powf(f64::from(g) / 11.0);
            let mut q = p.to_vec();
            q[side] = (fc * (ratio - 1.0)).ln();
            let s = self.ssr_where(&q, |s| s.sign == sign);
            if s < best.0 {
                best = (s, q[side]);
            }
        }
        best.1
    }

    /// Levenberg-Marquardt from `p0`, its first step bounded (`stepbound` 1: the
    /// residuals are flat where the model never breaks away, and a long first step
    /// can land there); standard errors by Newey-West over lags up to
    /// [`NEWEY_WEST_LAG`] within each stretch (the residuals of a model with a
    /// slightly wrong fixed `J`, `F_c` or `F_v` are smooth, not white).
    ///
    /// A direction whose `F_s - F_c` runs off to zero (a Stribeck drop too small
    /// for its ramps to show, or too few of them) leaves its `B` undetermined and
    /// the fit singular: that direction's `F_s` and `B` are then held at their
    /// starting values (`p0`: the scan's) and reported without an interval.
    pub fn fit(&self, p0: &[f64]) -> LugreFit {
        let all: Vec<usize> = (0..p0.len()).collect();
        let f = self.fit_free(p0, &all);
        // Run off: F_s - F_c shrunk twentyfold, or B at the edge of its range (a
        // singular fit leaves every standard error infinite, so the values tell).
        let degenerate = |i: usize| {
            !f.fit.params[i].is_finite()
                || f.fit.params[i] < p0[i] - 3.0
                || !(0.1..13.9).contains(&f.fit.params[4 + i])
        };
        let free: Vec<usize> = all
            .iter()
            .copied()
            .filter(|&c| !(c < 2 && degenerate(c) || c >= 4 && degenerate(c - 4)))
            .collect();
        if free.len() == all.len() {
            f
        } else {
            self.fit_free(p0, &free)
        }
    }

    /// Levenberg-Marquardt over the parameters `free`, the others held at `p0`;
    /// the Newey-West covariance with the held sliding-fit values' error propagated
    /// ([`fit::newey_west_propagated`]).
    fn fit_free(&self, p0: &[f64], free: &[usize]) -> LugreFit {
        let sub = Subset {
            inner: self,
            full: p0.to_vec(),
            free: free.to_vec(),
        };
        let q0: Vec<f64> = free.iter().map(|&c| p0[c]).collect();
        // ftol 1e-6, xtol 1e-5: the parameters are logarithms, so 1e-5 of ln sigma_0
        // (~14) is 0.014 % of sigma_0, far inside any interval.
        let g = fit::levenberg_marquardt_with(&sub, &q0, 1.0, Some((1e-6, 1e-5)));
        let mut groups = Vec::with_capacity(self.stretches.len());
        let mut o = 0;
        for s in self.stretches {
            groups.push((o, o + s.to - s.from));
            o += s.to - s.from;
        }
        let mut full = p0.to_vec();
        for (k, &c) in free.iter().enumerate() {
            full[c] = g.params[k];
        }
        let held_jac = self.held_covariance.map(|_| self.held_jacobian(&full));
        let fixed = self
            .held_covariance
            .as_ref()
            .zip(held_jac.as_deref())
            .map(|(c, j)| fit::Fixed {
                jacobian: j,
                covariance: c,
            });
        let prop =
            fit::newey_west_propagated(&sub, &g.params, &groups, NEWEY_WEST_LAG, fixed.as_ref());
        let n = p0.len();
        let k_held = HELD.len();
        let mut std_errors = vec![f64::INFINITY; n];
        let mut covariance = vec![f64::NAN; n * n];
        let mut cross = vec![0.0; n * k_held];
        let nf = free.len();
        for (a, &c) in free.iter().enumerate() {
            std_errors[c] = prop.std_errors[a];
            for (b, &e) in free.iter().enumerate() {
                covariance[c * n + e] = prop.covariance[a * nf + b];
            }
            if !prop.cross.is_empty() {
                cross[c * k_held..(c + 1) * k_held]
                    .copy_from_slice(&prop.cross[a * k_held..(a + 1) * k_held]);
            }
        }
        LugreFit {
            fit: Fit {
                params: full,
                std_errors,
                covariance,
                ..g
            },
            cross,
        }
    }
}

/// The output-error problem over some of its parameters, the rest held.
struct Subset<'a, 'b, 'c> {
    inner: &'c OutputError<'a, 'b>,
    full: Vec<f64>,
    free: Vec<usize>,
}

impl Residuals for Subset<'_, '_, '_> {
    fn len(&self) -> usize {
        self.inner.len()
    }

    fn eval(&self, p: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
        self.inner.residuals(&self.full_params(p), r);
        if let Some(j) = jac {
            self.jacobian_given(p, r, j);
        }
    }

    /// Forward differences (the parameters are logarithms, so one absolute step
    /// is a relative one); a column of one direction's `F_s` or `B` re-simulates
    /// only the stretches that move that way ([`OutputError::residuals_where`]).
    fn jacobian_given(&self, p: &[f64], r: &[f64], j: &mut [f64]) {
        let m = r.len();
        let visits = self.inner.visits(r);
        let mut q = self.full_params(p);
        for (k, &c) in self.free.iter().enumerate() {
            let h = 1e-4;
            q[c] += h;
            let side = match c {
                0 | 4 => Some(0),
                1 | 5 => Some(1),
                _ => None,
            };
            let col = &mut j[k * m..(k + 1) * m];
            self.inner
                .residuals_where(self.inner.plant_at(&q), col, r, &visits, side);
            q[c] -= h;
            for (x, r) in col.iter_mut().zip(r) {
                *x = (*x - r) / h;
            }
        }
    }
}

impl Subset<'_, '_, '_> {
    /// The full parameter vector with the free ones from `p`.
    fn full_params(&self, p: &[f64]) -> Vec<f64> {
        let mut q = self.full.clone();
        for (k, &c) in self.free.iter().enumerate() {
            q[c] = p[k];
        }
        q
    }
}

/// Newey-West lag, samples (0.1 s at 1 kHz: longer than a presliding
/// oscillation and the slip after a breakaway).
pub(crate) const NEWEY_WEST_LAG: usize = 100;

impl OutputError<'_, '_> {
    /// Number of residuals (samples over all stretches).
    fn len(&self) -> usize {
        self.stretches.iter().map(|s| s.to - s.from).sum()
    }
}
