//! Least-squares fits with their covariance: linear (QR through nalgebra) and
//! nonlinear (Levenberg-Marquardt, the `levenberg-marquardt` crate, a port of
//! MINPACK's `lmder`).
//!
//! For residuals `r(p)` with `m` rows and `n` parameters, the estimate minimises
//! `S = |r|^2`; the noise variance is estimated as `s^2 = S / (m - n)` and the
//! covariance of the estimate as `s^2 (J^T J)^-1` with `J` the Jacobian at the
//! optimum (Gauss-Newton linearisation; exact for linear models with independent,
//! equal-variance errors). A confidence interval at level `c` is
//! `p_i +- t_{(1+c)/2, m-n} sqrt(C_ii)` (Student t quantile).
//!
//! `levenberg-marquardt` 0.15 is built on nalgebra 0.34 (the workspace uses 0.35):
//! this module alone uses 0.34 (as `nalgebra_lm`) and talks to the rest of the crate
//! in plain slices.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

/// A least-squares problem in slices: residuals and, column-major, their Jacobian.
pub(crate) trait Residuals {
    /// Number of residuals `m`.
    fn len(&self) -> usize;
    /// Residuals at `p` into `r` (length `m`) and, if asked, the Jacobian into
    /// `jac` (column-major, `m * n`).
    fn eval(&self, p: &[f64], r: &mut [f64], jac: Option<&mut [f64]>);
    /// The Jacobian at `p` into `jac` given the residuals `r` there (already
    /// computed: a problem whose residuals are expensive reuses them).
    fn jacobian_given(&self, p: &[f64], r: &[f64], jac: &mut [f64]) {
        let mut tmp = vec![0.0; r.len()];
        self.eval(p, &mut tmp, Some(jac));
    }
}

/// A fitted parameter vector with its covariance.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fit {
    /// The estimate.
    pub params: Vec<f64>,
    /// Standard error of each parameter (`INFINITY` where the data do not determine it).
    pub std_errors: Vec<f64>,
    /// The covariance `s^2 (J^T J)^-1`, row-major `n x n` (`NAN` in the rows and
    /// columns of parameters without a standard error).
    pub covariance: Vec<f64>,
    /// Residual degrees of freedom `m - n`.
    pub dof: usize,
    /// Root mean square residual.
    pub rms: f64,
}

/// The Student t quantile `t_{(1+level)/2, dof}`; beyond 10^4 degrees of freedom
/// the normal one (within 1.2e-4 relative there; statrs' t inversion loses
/// accuracy at very large `dof`).
pub(crate) fn t_quantile(level: f64, dof: usize) -> f64 {
    let p = 0.5 * (1.0 + level);
    if dof > 10_000 {
        return Normal::standard().inverse_cdf(p);
    }
    let dof = dof.max(1) as f64;
    StudentsT::new(0.0, 1.0, dof)
        .map(|d| d.inverse_cdf(p))
        .unwrap_or(f64::INFINITY)
}

/// `s^2 (J^T J)^-1`'s diagonal square roots, from the Jacobian and the residuals.
fn std_errors(jac: &DMatrix<f64>, ssr: f64) -> (Vec<f64>, usize, Vec<f64>) {
    let (m, n) = jac.shape();
    let dof = m.saturating_sub(n);
    let s2 = if dof > 0 {
        ssr / dof as f64
    } else {
        f64::INFINITY
    };
    // Parameters the data do not touch (a zero Jacobian column) get an infinite
    // error; the others' covariance is that of the reduced problem.
    let cmax = (0..n).map(|j| jac.column(j).norm()).fold(0.0, f64::max);
    let live: Vec<usize> = (0..n)
        .filter(|&j| jac.column(j).norm() > 1e-12 * cmax)
        .collect();
    let mut se = vec![f64::INFINITY; n];
    let mut cov = vec![f64::NAN; n * n];
    if live.is_empty() || !jac.iter().all(|v| v.is_finite()) || !ssr.is_finite() {
        return (se, dof, cov);
    }
    // Scale columns so the normal matrix is well conditioned before inverting.
    let mut js = DMatrix::zeros(m, live.len());
    for (c, &j) in live.iter().enumerate() {
        let norm = jac.column(j).norm();
        js.set_column(c, &(jac.column(j) / norm));
    }
    let Some(svd) = (js.transpose() * &js).try_svd(true, true, f64::EPSILON, 10_000) else {
        return (se, dof, cov);
    };
    let max_sv = svd.singular_values.max();
    if svd.singular_values.min() <= max_sv * 1e-12 {
        return (se, dof, cov);
    }
    if let Ok(inv) = svd.pseudo_inverse(0.0) {
        for (c, &j) in live.iter().enumerate() {
            se[j] = (s2 * inv[(c, c)]).sqrt() / jac.column(j).norm();
            for (e, &k) in live.iter().enumerate() {
                cov[j * n + k] = s2 * inv[(c, e)] / (jac.column(j).norm() * jac.column(k).norm());
            }
        }
    }
    (se, dof, cov)
}

/// Ordinary least squares `min |A x - b|`, `A` column-major `m x n`.
pub(crate) fn linear(a: &[f64], b: &[f64], n: usize) -> Fit {
    let m = b.len();
    let am = DMatrix::from_column_slice(m, n, a);
    let bv = DVector::from_column_slice(b);
    let x = am
        .clone()
        .try_svd(true, true, f64::EPSILON, 10_000)
        .and_then(|svd| svd.solve(&bv, 1e-14 * svd.singular_values.max()).ok())
        .unwrap_or_else(|| DVector::from_element(n, f64::NAN));
    let r = &am * &x - &bv;
    let ssr = r.norm_squared();
    let (se, dof, covariance) = std_errors(&am, ssr);
    Fit {
        params: x.iter().copied().collect(),
        std_errors: se,
        covariance,
        dof,
        rms: (ssr / m.max(1) as f64).sqrt(),
    }
}

/// Adapter from [`Residuals`] to the crate's problem trait. The crate asks for the
/// residuals and then, at an accepted step, for the Jacobian at the same point:
/// the last residuals are kept and handed to [`Residuals::jacobian_given`].
struct Problem<'a, R: Residuals> {
    inner: &'a R,
    p: DVector<f64>,
    last: std::cell::RefCell<Option<(Vec<f64>, Vec<f64>)>>,
}

impl<R: Residuals> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, R> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.p.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let mut r = vec![0.0; self.inner.len()];
        self.inner.eval(self.p.as_slice(), &mut r, None);
        let ok = r.iter().all(|v| v.is_finite());
        *self.last.borrow_mut() = Some((self.p.as_slice().to_vec(), r.clone()));
        ok.then(|| DVector::from_vec(r))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let (m, n) = (self.inner.len(), self.p.len());
        let mut j = vec![0.0; m * n];
        match &*self.last.borrow() {
            Some((p, r)) if p.as_slice() == self.p.as_slice() => {
                self.inner.jacobian_given(self.p.as_slice(), r, &mut j);
            }
            _ => {
                let mut r = vec![0.0; m];
                self.inner.eval(self.p.as_slice(), &mut r, Some(&mut j));
            }
        }
        j.iter()
            .all(|v| v.is_finite())
            .then(|| DMatrix::from_vec(m, n, j))
    }
}

/// Levenberg-Marquardt from `p0`; the covariance from the Jacobian at the optimum.
pub(crate) fn levenberg_marquardt(problem: &impl Residuals, p0: &[f64]) -> Fit {
    levenberg_marquardt_with(problem, p0, 100.0, None)
}

/// As [`levenberg_marquardt`] with MINPACK's initial step bound `factor` (its
/// default 100; smaller keeps the first steps near `p0`) and, if given, the
/// tolerances `(ftol, xtol)` on the relative reduction of the sum of squares and
/// the relative change of the parameters (defaults near `sqrt(eps)`; looser ones
/// end sooner a fit whose Jacobian is itself a finite difference).
pub(crate) fn levenberg_marquardt_with(
    problem: &impl Residuals,
    p0: &[f64],
    stepbound: f64,
    tolerances: Option<(f64, f64)>,
) -> Fit {
    let start = Problem {
        inner: problem,
        p: DVector::from_column_slice(p0),
        last: std::cell::RefCell::new(None),
    };
    let mut lm = LevenbergMarquardt::new()
        .with_patience(200)
        .with_stepbound(stepbound);
    if let Some((ftol, xtol)) = tolerances {
        lm = lm.with_ftol(ftol).with_xtol(xtol);
    }
    let (done, _report) = lm.minimize(start);
    let p = done.p.clone();
    let m = problem.len();
    let n = p.len();
    let mut r = vec![0.0; m];
    let mut j = vec![0.0; m * n];
    problem.eval(p.as_slice(), &mut r, Some(&mut j));
    let ssr: f64 = r.iter().map(|v| v * v).sum();
    let (se, dof, covariance) = std_errors(&DMatrix::from_vec(m, n, j), ssr);
    Fit {
        params: p.iter().copied().collect(),
        std_errors: se,
        covariance,
        dof,
        rms: (ssr / m.max(1) as f64).sqrt(),
    }
}

/// Parameters held fixed in a fit at estimates of their own: their residual
/// Jacobian `J_theta` (column-major, `m x k`) and covariance `C_theta` (row-major `k x k`).
pub(crate) struct Fixed<'a> {
    /// `dr / d theta`, column-major `m x k`.
    pub jacobian: &'a [f64],
    /// `Cov(theta)`, row-major `k x k`.
    pub covariance: &'a [f64],
}

/// A fit's covariance with the held parameters' error carried in.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Propagated {
    /// Standard errors of the fitted parameters (`INFINITY` where singular).
    pub std_errors: Vec<f64>,
    /// Their covariance, row-major `n x n`.
    pub covariance: Vec<f64>,
    /// `Cov(p, theta) = G C_theta`, row-major `n x k` (empty without held parameters).
    pub cross: Vec<f64>,
}

/// Standard errors robust to serially correlated residuals (Newey & West 1987):
/// `C_NW = (J^T J)^-1 S (J^T J)^-1` with
/// `S = sum_l w_l sum_i (g_i g_{i+l}^T + g_{i+l} g_i^T) / (1 + [l = 0])`, the scores
/// `g_i = r_i J_i` (row `i` of the Jacobian), Bartlett weights `w_l = 1 - l / (L + 1)`
/// for lags `l <= L` within each group of consecutive residuals (`groups`: `(start,
/// end)` rows; residuals of different groups are independent). With white
/// residuals it equals `s^2 (J^T J)^-1` on average; a residual that a slightly
/// wrong fixed parameter makes smooth (correlated over many samples) widens it.
///
/// With `fixed`, the error of the held parameters propagated to first order (Gauss-Newton
/// sensitivity of the optimum, Seber & Wild 1989, sec. 2.1): at the optimum
/// `J_p^T r = 0`, so a change `d theta` moves the estimate by
/// `G d theta`, `G = -(J_p^T J_p)^-1 J_p^T J_theta`, and
/// `C = C_NW + G C_theta G^T` (the held estimates come from other data: independent
/// of this fit's noise). Also `Cov(p, theta) = G C_theta`.
pub(crate) fn newey_west_propagated(
    problem: &impl Residuals,
    p: &[f64],
    groups: &[(usize, usize)],
    lag: usize,
    fixed: Option<&Fixed<'_>>,
) -> Propagated {
    let m = problem.len();
    let n = p.len();
    let mut r = vec![0.0; m];
    let mut j = vec![0.0; m * n];
    problem.eval(p, &mut r, Some(&mut j));
    let singular = Propagated {
        std_errors: vec![f64::INFINITY; n],
        covariance: vec![f64::NAN; n * n],
        cross: Vec::new(),
    };
    let jm = DMatrix::from_vec(m, n, j);
    let Some(inv) = (jm.transpose() * &jm).try_inverse() else {
        return singular;
    };
    let mut sm = DMatrix::<f64>::zeros(n, n);
    let g = |i: usize, c: usize| r[i] * jm[(i, c)];
    for &(a, b) in groups {
        for l in 0..=lag.min(b.saturating_sub(a + 1)) {
            let w = 1.0 - l as f64 / (lag + 1) as f64;
            let mut acc = DMatrix::<f64>::zeros(n, n);
            for i in a..b - l {
                for c in 0..n {
                    let gc = g(i, c);
                    for e in 0..n {
                        acc[(c, e)] += gc * g(i + l, e);
                    }
                }
            }
            if l == 0 {
                sm += acc * w;
            } else {
                sm += (&acc + acc.transpose()) * w;
            }
        }
    }
    let mut cov = &inv * sm * &inv;
    let mut cross = Vec::new();
    if let Some(f) = fixed {
        let k = f.covariance.len().isqrt();
        let jt = DMatrix::from_column_slice(m, k, f.jacobian);
        let ct = DMatrix::from_row_slice(k, k, f.covariance);
        let gm = -(&inv * (jm.transpose() * jt));
        let gc = &gm * &ct;
        cov += &gc * gm.transpose();
        cross = (0..n)
            .flat_map(|c| (0..k).map(move |e| (c, e)))
            .map(|(c, e)| gc[(c, e)])
            .collect();
    }
    let std_errors = (0..n)
        .map(|c| {
            let v = cov[(c, c)];
            if v.is_finite() && v >= 0.0 {
                v.sqrt()
            } else {
                f64::INFINITY
            }
        })
        .collect();
    Propagated {
        std_errors,
        covariance: (0..n)
            .flat_map(|c| (0..n).map(move |e| (c, e)))
            .map(|(c, e)| cov[(c, e)])
            .collect(),
        cross,
    }
}

#[cfg(test)]
mod tests {
    //! Closed forms: the straight-line fit's estimate and standard errors (Draper &
    //! Smith), an exponential decay recovered exactly, the t quantiles of tables.
    use super::*;

    #[test]
    fn straight_line_matches_the_textbook_formulas() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [1.1, 2.9, 5.2, 7.1, 8.8, 11.2];
        let n = x.len() as f64;
        let mut a = vec![1.0; 6];
        a.extend_from_slice(&x);
        let fit = linear(&a, &y, 2);
        let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
        let slope = sxy / sxx;
        let icpt = my - slope * mx;
        let ssr: f64 = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (b - icpt - slope * a).powi(2))
            .sum();
        let s2 = ssr / (n - 2.0);
        assert!((fit.params[1] - slope).abs() < 1e-12);
        assert!((fit.params[0] - icpt).abs() < 1e-12);
        assert!((fit.std_errors[1] - (s2 / sxx).sqrt()).abs() < 1e-12);
        assert!((fit.std_errors[0] - (s2 * (1.0 / n + mx * mx / sxx)).sqrt()).abs() < 1e-12);
        assert_eq!(fit.dof, 4);
    }

    struct Decay {
        t: Vec<f64>,
        y: Vec<f64>,
    }

    impl Residuals for Decay {
        fn len(&self) -> usize {
            self.t.len()
        }
        fn eval(&self, p: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
            let m = self.t.len();
            for (i, &t) in self.t.iter().enumerate() {
                r[i] = p[0] * (-p[1] * t).exp() - self.y[i];
            }
            if let Some(j) = jac {
                for (i, &t) in self.t.iter().enumerate() {
                    let e = (-p[1] * t).exp();
                    j[i] = e;
                    j[m + i] = -p[0] * t * e;
                }
            }
        }
    }

    #[test]
    fn levenberg_marquardt_recovers_an_exact_decay() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y = t.iter().map(|t| 3.0 * (-0.7 * t).exp()).collect();
        let fit = levenberg_marquardt(&Decay { t, y }, &[1.0, 0.1]);
        assert!((fit.params[0] - 3.0).abs() < 1e-9, "{:?}", fit.params);
        assert!((fit.params[1] - 0.7).abs() < 1e-9, "{:?}", fit.params);
    }

    /// `r_i = a x_i + theta z_i - y_i` with `theta` held at an estimate of
    /// variance `v`: at lag 0 the Newey-West variance of `a` is White's,
    /// `sum r_i^2 x_i^2 / (sum x_i^2)^2`, and the held parameter adds
    /// `(sum x z / sum x^2)^2 v` (`a = (sum x y - theta sum x z) / sum x^2`).
    struct Line {
        x: Vec<f64>,
        z: Vec<f64>,
        y: Vec<f64>,
        theta: f64,
    }

    impl Residuals for Line {
        fn len(&self) -> usize {
            self.x.len()
        }
        fn eval(&self, p: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
            for (i, ri) in r.iter_mut().enumerate() {
                *ri = p[0] * self.x[i] + self.theta * self.z[i] - self.y[i];
            }
            if let Some(j) = jac {
                j.copy_from_slice(&self.x);
            }
        }
    }

    #[test]
    fn held_parameters_add_their_variance_through_the_sensitivity() {
        let x: Vec<f64> = (0..40).map(|i| 1.0 + 0.1 * f64::from(i)).collect();
        let z: Vec<f64> = x.iter().map(|x| (3.0 * x).sin() + 0.5).collect();
        let y: Vec<f64> = (0..40)
            .map(|i| 2.0 * x[i] + 0.7 * z[i] + 0.01 * (i as f64 * 1.7).cos())
            .collect();
        let line = Line {
            x: x.clone(),
            z: z.clone(),
            y: y.clone(),
            theta: 0.7,
        };
        let sxx: f64 = x.iter().map(|v| v * v).sum();
        let sxz: f64 = x.iter().zip(&z).map(|(a, b)| a * b).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        let a = (sxy - 0.7 * sxz) / sxx;
        let white: f64 = (0..40)
            .map(|i| (a * x[i] + 0.7 * z[i] - y[i]).powi(2) * x[i] * x[i])
            .sum::<f64>()
            / (sxx * sxx);
        let v = 4e-4;
        let held = Fixed {
            jacobian: &z,
            covariance: &[v],
        };
        let p = newey_west_propagated(&line, &[a], &[(0, 40)], 0, Some(&held));
        let expected = white + (sxz / sxx).powi(2) * v;
        assert!(
            (p.covariance[0] / expected - 1.0).abs() < 1e-10,
            "{p:?} vs {expected}"
        );
        assert!((p.cross[0] - (-sxz / sxx * v)).abs() < 1e-12, "{p:?}");
        let alone = newey_west_propagated(&line, &[a], &[(0, 40)], 0, None);
        assert!((alone.std_errors[0] / white.sqrt() - 1.0).abs() < 1e-10);
    }

    #[test]
    fn t_quantiles_match_the_tables() {
        assert!((t_quantile(0.95, 2) - 4.302_653).abs() < 1e-5);
        assert!((t_quantile(0.95, 10) - 2.228_139).abs() < 1e-5);
        assert!((t_quantile(0.95, 1000) - 1.962_339).abs() < 1e-5);
        assert!((t_quantile(0.95, 1_000_000) - 1.959_966).abs() < 1e-4);
    }
}
