//! The exact update of a shaft's torsional mode inside the exponential integrator.
//!
//! A two-mass axis (`azel_plant::resonance`) has, besides its rigid-body motion, a
//! torsional oscillator in the relative coordinates `delta = q_m - q`,
//! `delta' = q_m' - q'`:
//!
//! ```text
//! delta'' = -w^2 delta - 2 zeta w delta' + (the rest: drive, friction, coupling)
//! w^2 = k (1/J_m + 1/J_l),   2 zeta w = c (1/J_m + 1/J_l)        motor free
//! w^2 = k / J_l,             2 zeta w = c / J_l                  motor stuck
//! ```
//!
//! A stiff shaft makes `w h` large (a 2 kHz mode is `w h = 6` at a 0.5 ms step,
//! beyond classical RK4's stability limit of 2.8). ETDRK4 takes this 2x2 linear
//! part `L` exactly, with its coefficients frozen at the start of each step (as it
//! takes LuGre's relaxation), and the rest explicitly: it is stable for any
//! stiffness and exact for the free linear shaft.
//!
//! In the coordinates `x = (J_m q_m + J_l q)/(J_m + J_l)` (the centre of inertia,
//! with a zero linear part) and `delta`, the linear part is block-diagonal; so an
//! operator `F(h L)` of the method acts on a state `u` as the scalar `F(0) = c_0`
//! on every component plus a correction of the relative pair:
//!
//! ```text
//! d = (F(hL) - c_0 I) [u_qm - u_q, u_vm - u_v]
//! u_qm += w_m d_0,  u_q -= w_l d_0,  u_vm += w_m d_1,  u_v -= w_l d_1
//! w_m = J_l/(J_m + J_l), w_l = J_m/(J_m + J_l)          (stuck motor: w_m = 0, w_l = 1)
//! ```
//!
//! The matrix functions of the 2x2 `M = h L` come from its eigenvalues
//! `mu = a ± i b` (`b > 0` for `zeta < 1`): `f(M) = a_0 I + a_1 M` with
//! `a_1 = Im f(mu) / b`, `a_0 = Re f(mu) - a a_1` (Sylvester's formula for a
//! complex pair). The `phi` functions of a complex argument are summed from their
//! series for `|z| < 0.5` and from their closed forms beyond, as [`crate::phi`]
//! does for a real one.

use crate::plant_model::{N, Q, QM, V, VM};

/// A complex number (the few operations the `phi` functions need).
#[derive(Debug, Clone, Copy, PartialEq)]
struct C {
    re: f64,
    im: f64,
}

impl C {
    fn new(re: f64, im: f64) -> Self {
        C { re, im }
    }
    fn add(self, o: C) -> C {
        C::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C) -> C {
        C::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C) -> C {
        C::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: C) -> C {
        let d = o.re * o.re + o.im * o.im;
        C::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn real(x: f64) -> C {
        C::new(x, 0.0)
    }
    fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// `1/(j+3)!` for `j = 0..18`.
const INV_FACT_FROM_3: [f64; 18] = {
    let mut t = [0.0; 18];
    let mut f = 1.0 / 6.0;
    let mut j = 0;
    while j < 18 {
        t[j] = f;
        f /= (j + 4) as f64;
        j += 1;
    }
    t
};

/// `[e^z, phi_1(z), phi_2(z), phi_3(z)]`.
fn exp_phi123(z: C) -> [C; 4] {
    if z.norm() < 0.5 {
        let mut p3 = C::real(0.0);
        for &c in INV_FACT_FROM_3.iter().rev() {
            p3 = p3.mul(z).add(C::real(c));
        }
        let p2 = C::real(0.5).add(z.mul(p3));
        let p1 = C::real(1.0).add(z.mul(p2));
        let e = C::real(1.0).add(z.mul(p1));
        [e, p1, p2, p3]
    } else {
        // e^z - 1 without cancellation: (e^a - 1) cos b - 2 sin^2(b/2) + i e^a sin b.
        let (sb, cb) = z.im.sin_cos();
        let sh = (0.5 * z.im).sin();
        let em1 = C::new(z.re.exp_m1() * cb - 2.0 * sh * sh, z.re.exp() * sb);
        let p1 = em1.div(z);
        let p2 = em1.sub(z).div(z.mul(z));
        let p3 = em1
            .sub(z)
            .sub(z.mul(z).mul(C::real(0.5)))
            .div(z.mul(z).mul(z));
        [C::real(1.0).add(em1), p1, p2, p3]
    }
}

/// A 2x2 matrix, row-major.
type M2 = [[f64; 2]; 2];

/// `a0 I + a1 M - c0 I` for the matrix `M` with eigenvalue `mu = a + i b`, `b > 0`.
fn correction(m: &M2, mu: C, f: C, c0: f64) -> M2 {
    let a1 = f.im / mu.im;
    let a0 = f.re - mu.re * a1;
    [
        [a0 + a1 * m[0][0] - c0, a1 * m[0][1]],
        [a1 * m[1][0], a0 + a1 * m[1][1] - c0],
    ]
}

/// The torsional linear part of one axis over one step, and the corrections of
/// the six ETDRK4 operators (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionBlock {
    axis: usize,
    /// Share of the relative motion on the motor side.
    w_m: f64,
    /// Share on the load side.
    w_l: f64,
    /// `w^2`, 1/s^2.
    omega2: f64,
    /// `2 zeta w`, 1/s.
    two_zeta_omega: f64,
    /// `e^{hL/2}`, `(h/2) phi_1(hL/2)`, `e^{hL}` and the three weights, each minus
    /// its value at `L = 0`.
    ops: [M2; 6],
    /// The step length, s.
    h: f64,
    /// The continuous extension's operators at half the step
    /// ([`TorsionBlock::dense`]), from the half step's functions.
    mid: [M2; 4],
}

/// The continuous extension's operators at `theta` (`m = theta h L`, `mu` its
/// eigenvalue, `f` its `[e, phi_1, phi_2, phi_3]`): `e^{theta h L}` and `h b_1`,
/// `h b_2`, `h b_4`, each minus its value at `L = 0` ([`TorsionBlock::dense`]).
fn dense_ops(m: &M2, mu: C, theta: f64, h: f64, [e, p1, p2, p3]: [C; 4]) -> [M2; 4] {
    let (t2, t3) = (theta * theta, theta * theta * theta);
    let scale = |z: C| C::new(z.re * h, z.im * h);
    let w1 = p1
        .mul(C::real(theta))
        .sub(p2.mul(C::real(3.0 * t2)))
        .add(p3.mul(C::real(4.0 * t3)));
    let w2 = p2.mul(C::real(2.0 * t2)).sub(p3.mul(C::real(4.0 * t3)));
    let w4 = p3.mul(C::real(4.0 * t3)).sub(p2.mul(C::real(t2)));
    let (b1, b2, b4) = (
        theta - 1.5 * t2 + 2.0 / 3.0 * t3,
        t2 - 2.0 / 3.0 * t3,
        -0.5 * t2 + 2.0 / 3.0 * t3,
    );
    [
        correction(m, mu, e, 1.0),
        correction(m, mu, scale(w1), h * b1),
        correction(m, mu, scale(w2), h * b2),
        correction(m, mu, scale(w4), h * b4),
    ]
}

/// Which operator of the step ([`TorsionBlock::apply`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `e^{hL/2}`.
    HalfExp = 0,
    /// `(h/2) phi_1(hL/2)`.
    HalfPhi1 = 1,
    /// `e^{hL}`.
    Exp = 2,
    /// `h (phi_1 - 3 phi_2 + 4 phi_3)(hL)`.
    W0 = 3,
    /// `2 h (phi_2 - 2 phi_3)(hL)`.
    W1 = 4,
    /// `h (4 phi_3 - phi_2)(hL)`.
    W2 = 5,
}

impl TorsionBlock {
    /// The block of `axis` over a step of length `h`: motor-side inertia `j_m`,
    /// load inertia `j_l` (frozen over the step), shaft `k`, `c`; `motor_stuck`
    /// when static friction holds the motor side. `None` when the pair is not
    /// oscillatory (`zeta >= 1`, refused by validation): the step then treats the
    /// shaft explicitly.
    pub fn new(
        axis: usize,
        h: f64,
        [j_m, j_l]: [f64; 2],
        [k, c]: [f64; 2],
        motor_stuck: bool,
    ) -> Option<Self> {
        let (w_m, w_l, inv_j) = if motor_stuck {
            (0.0, 1.0, 1.0 / j_l)
        } else {
            let jt = j_m + j_l;
            (j_l / jt, j_m / jt, 1.0 / j_m + 1.0 / j_l)
        };
        let omega2 = k * inv_j;
        let two_zeta_omega = c * inv_j;
        let disc = omega2 - 0.25 * two_zeta_omega * two_zeta_omega;
        if disc <= 0.0 || h <= 0.0 {
            return None;
        }
        let (re, im) = (-0.5 * two_zeta_omega, disc.sqrt());
        let m = |s: f64| -> M2 { [[0.0, s], [-s * omega2, -s * two_zeta_omega]] };
        let m_half = m(0.5 * h);
        let m_full = m(h);
        let mu_half = C::new(0.5 * h * re, 0.5 * h * im);
        let mu = C::new(h * re, h * im);
        let half = exp_phi123(mu_half);
        let [eh, p1h, _, _] = half;
        let [e, p1, p2, p3] = exp_phi123(mu);
        let w0 = p1.sub(p2.mul(C::real(3.0))).add(p3.mul(C::real(4.0)));
        let w1 = p2.sub(p3.mul(C::real(2.0)));
        let w2 = p3.mul(C::real(4.0)).sub(p2);
        let scale = |z: C, s: f64| C::new(z.re * s, z.im * s);
        let ops = [
            correction(&m_half, mu_half, eh, 1.0),
            correction(&m_half, mu_half, scale(p1h, 0.5 * h), 0.5 * h),
            correction(&m_full, mu, e, 1.0),
            correction(&m_full, mu, scale(w0, h), h / 6.0),
            correction(&m_full, mu, scale(w1, 2.0 * h), h / 3.0),
            correction(&m_full, mu, scale(w2, h), h / 6.0),
        ];
        Some(TorsionBlock {
            axis,
            w_m,
            w_l,
            omega2,
            two_zeta_omega,
            ops,
            h,
            mid: dense_ops(&m_half, mu_half, 0.5, h, half),
        })
    }

    /// Adds to `out` the correction of operator `op` applied to `u` (`out`
    /// already holds the scalar part).
    #[inline]
    pub fn apply(&self, op: Op, u: &[f64; N], out: &mut [f64; N]) {
        self.apply_matrix(&self.ops[op as usize], u, out);
    }

    /// Adds to `out` the correction `m` (a 2x2 operator on the twist) applied
    /// to `u`, shared out to the motor and load sides.
    #[inline]
    fn apply_matrix(&self, m: &M2, u: &[f64; N], out: &mut [f64; N]) {
        let i = self.axis;
        let d0 = u[QM + i] - u[Q + i];
        let d1 = u[VM + i] - u[V + i];
        let c0 = m[0][0] * d0 + m[0][1] * d1;
        let c1 = m[1][0] * d0 + m[1][1] * d1;
        out[QM + i] += self.w_m * c0;
        out[Q + i] -= self.w_l * c0;
        out[VM + i] += self.w_m * c1;
        out[V + i] -= self.w_l * c1;
    }

    /// The step's continuous extension at `theta h`, `0 < theta <= 1`: adds to
    /// `out` (which holds the scalar part, RK4's continuous extension) the
    /// twist's corrections of
    ///
    /// ```text
    /// y(theta h) = e^{theta h L} y_0 + h (b_1 N_0 + b_2 (N_a + N_b) + b_4 N_c)
    /// b_1 = theta phi_1 - 3 theta^2 phi_2 + 4 theta^3 phi_3
    /// b_2 = 2 theta^2 phi_2 - 4 theta^3 phi_3,  b_4 = -theta^2 phi_2 + 4 theta^3 phi_3
    /// ```
    ///
    /// (`phi_k` of `theta h L`): ETDRK4's weights at `theta = 1`, RK4's
    /// continuous extension at `L = 0`, and exact for a forcing quadratic in
    /// time, as the step is (third order, what the gyro's parabola needs).
    /// `nab = N_a + N_b`. At `theta = 1/2` the operators come with the block.
    pub fn dense(&self, theta: f64, [y0, n0, nab, nc]: [&[f64; N]; 4], out: &mut [f64; N]) {
        let t = theta * self.h;
        let disc = self.omega2 - 0.25 * self.two_zeta_omega * self.two_zeta_omega;
        if t <= 0.0 || disc <= 0.0 {
            return;
        }
        let ops = if theta == 0.5 {
            self.mid
        } else {
            let mu = C::new(-0.5 * self.two_zeta_omega * t, disc.sqrt() * t);
            let m = [[0.0, t], [-t * self.omega2, -t * self.two_zeta_omega]];
            dense_ops(&m, mu, theta, self.h, exp_phi123(mu))
        };
        for (op, u) in ops.iter().zip([y0, n0, nab, nc]) {
            self.apply_matrix(op, u, out);
        }
    }

    /// Subtracts the linear part `L y` from the derivative `f` (giving the
    /// method's explicit remainder `N = f - L y`).
    #[inline]
    pub fn subtract_linear(&self, y: &[f64; N], f: &mut [f64; N]) {
        let i = self.axis;
        let d0 = y[QM + i] - y[Q + i];
        let d1 = y[VM + i] - y[V + i];
        let l0 = d1;
        let l1 = -self.omega2 * d0 - self.two_zeta_omega * d1;
        f[QM + i] -= self.w_m * l0;
        f[Q + i] += self.w_l * l0;
        f[VM + i] -= self.w_m * l1;
        f[V + i] += self.w_l * l1;
    }
}

/// One piece of a motor-side drive torque, `T(t) = T_c + D e^{-w (t - t_0)}`
/// from `t_0` on (the current loop's lag; `D = 0` for an ideal loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorquePiece {
    /// `t_0`, s after the step's start.
    pub start_s: f64,
    /// `T_c`, N m.
    pub target_nm: f64,
    /// `D`, N m.
    pub excess_nm: f64,
    /// `w`, 1/s.
    pub rate_per_s: f64,
}

/// The twist's exact response from rest to a motor-side drive torque made of
/// two [`TorquePiece`]s (the held command, then the new one from `t_0` of the
/// second): the twist `x = (delta, delta')` obeys `x' = L x + b T(t) / J_m`,
/// `b = (0, 1)`, `L` the oscillator of [`TorsionBlock`] (motor free), so
///
/// ```text
/// x(t) = t phi_1(t L) b T_c / J_m + e^{-w t} t phi_1(t (L + w I)) b D / J_m   (one piece)
/// x(t) = e^{(t - t_0) L} x(t_0) + (the second piece's, from t_0)             (past t_0)
/// ```
///
/// each matrix function by Sylvester's formula on the complex pair (module
/// docs). With the common mode's rigid response it is the drive's exact
/// response on a two-mass axis, which the integrator takes out of the state
/// as it does a rigid axis's: a command change inside a step then costs no cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistDrive {
    omega2: f64,
    two_zeta_omega: f64,
    /// The damped frequency `sqrt(w^2 - (zeta w)^2)`, rad/s.
    damped: f64,
    inv_j_motor: f64,
    pieces: [TorquePiece; 2],
}

impl TwistDrive {
    /// The response of the motor-free oscillator `w^2 = k (1/J_m + 1/J_l)`,
    /// `2 zeta w = c (1/J_m + 1/J_l)`; `None` when it is not oscillatory (as
    /// [`TorsionBlock::new`]).
    pub fn new([j_m, j_l]: [f64; 2], [k, c]: [f64; 2], pieces: [TorquePiece; 2]) -> Option<Self> {
        let inv_j = 1.0 / j_m + 1.0 / j_l;
        let omega2 = k * inv_j;
        let two_zeta_omega = c * inv_j;
        let disc = omega2 - 0.25 * two_zeta_omega * two_zeta_omega;
        (disc > 0.0).then(|| TwistDrive {
            omega2,
            two_zeta_omega,
            damped: disc.sqrt(),
            inv_j_motor: 1.0 / j_m,
            pieces,
        })
    }

    /// `f(tau (L + sigma I)) v` for `f` = `e^z` (`which = 0`) or `phi_1`
    /// (`which = 1`).
    fn apply(&self, which: usize, sigma: f64, tau: f64, v: [f64; 2]) -> [f64; 2] {
        if tau <= 0.0 {
            return v;
        }
        let mu = C::new(tau * (sigma - 0.5 * self.two_zeta_omega), tau * self.damped);
        let fz = exp_phi123(mu)[which];
        let a1 = fz.im / mu.im;
        let a0 = fz.re - mu.re * a1;
        let mv = [
            tau * (v[1] + sigma * v[0]),
            tau * (-self.omega2 * v[0] + (sigma - self.two_zeta_omega) * v[1]),
        ];
        [a0 * v[0] + a1 * mv[0], a0 * v[1] + a1 * mv[1]]
    }

    /// The response from rest to piece `p` alone, `tau` after its start.
    fn piece(&self, p: &TorquePiece, tau: f64) -> [f64; 2] {
        if tau <= 0.0 {
            return [0.0; 2];
        }
        let b = [0.0, tau * self.inv_j_motor];
        let held = self.apply(1, 0.0, tau, b);
        let mut x = [held[0] * p.target_nm, held[1] * p.target_nm];
        if p.excess_nm != 0.0 && p.rate_per_s.is_finite() {
            let lag = self.apply(1, p.rate_per_s, tau, b);
            let e = (-p.rate_per_s * tau).exp() * p.excess_nm;
            x[0] += e * lag[0];
            x[1] += e * lag[1];
        }
        x
    }

    /// `(delta, delta')` at `t` after the step's start, rad and rad/s.
    pub fn at(&self, t: f64) -> [f64; 2] {
        let [first, second] = &self.pieces;
        let a = second.start_s;
        if t <= a {
            return self.piece(first, t);
        }
        let xa = self.apply(0, 0.0, t - a, self.piece(first, a));
        let x2 = self.piece(second, t - a);
        [xa[0] + x2[0], xa[1] + x2[1]]
    }

    /// `delta''` for the twist `x` and the drive torque `t_nm`, rad/s^2.
    pub fn acceleration(&self, [d0, d1]: [f64; 2], t_nm: f64) -> f64 {
        t_nm * self.inv_j_motor - self.omega2 * d0 - self.two_zeta_omega * d1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `e^M` of the oscillator matrix against its closed form: for
    /// `M = h [[0, 1], [-w^2, -2 zeta w]]` with `s = -zeta w`, `wd = w sqrt(1 - zeta^2)`,
    /// `e^M = e^{s h} [[cos + (zeta w/wd) sin, sin/wd], [-w^2 sin/wd, cos - (zeta w/wd) sin]]`
    /// (`cos`, `sin` of `wd h`).
    #[test]
    fn exponential_matches_the_damped_oscillator() {
        for (w, zeta, h) in [(300.0, 0.05, 5e-4), (3.0e4, 0.02, 5e-4), (10.0, 0.5, 1e-3)] {
            let b = TorsionBlock::new(0, h, [1.0, 1e300], [w * w, 2.0 * zeta * w], false)
                .expect("oscillatory");
            let wd = w * (1.0 - zeta * zeta).sqrt();
            let (sn, cs) = (wd * h).sin_cos();
            let ex = (-zeta * w * h).exp();
            let want = [
                [ex * (cs + zeta * w / wd * sn), ex * sn / wd],
                [-ex * w * w * sn / wd, ex * (cs - zeta * w / wd * sn)],
            ];
            let got = b.ops[Op::Exp as usize];
            for r in 0..2 {
                for c in 0..2 {
                    let g = got[r][c] + if r == c { 1.0 } else { 0.0 };
                    let scale = want[r][c].abs().max(if r == 0 && c == 1 { h } else { 1.0 });
                    assert!(
                        (g - want[r][c]).abs() <= 1e-12 * scale,
                        "w {w}: [{r}][{c}] {g} vs {}",
                        want[r][c]
                    );
                }
            }
        }
    }

    /// The continuous extension at `theta = 1` is the step itself (the ETDRK4
    /// weights), and at `theta = 1/2` with zero stages the half-step
    /// exponential: two identities of its definition.
    #[test]
    fn dense_output_ends_on_the_step() {
        let h = 5e-4;
        let b = TorsionBlock::new(1, h, [2.0, 20.0], [5.0e7, 200.0], false).unwrap();
        let mut u = [[0.0; N]; 4];
        for (k, v) in u.iter_mut().enumerate() {
            let f = k as f64 + 1.0;
            v[QM + 1] = 1e-5 * f;
            v[Q + 1] = -2e-6 * f;
            v[VM + 1] = 0.3 / f;
            v[V + 1] = -0.1 * f;
        }
        let [y0, n0, nab, nc] = &u;
        let mut got = [0.0; N];
        b.dense(1.0, [y0, n0, nab, nc], &mut got);
        let mut want = [0.0; N];
        b.apply(Op::Exp, y0, &mut want);
        b.apply(Op::W0, n0, &mut want);
        b.apply(Op::W1, nab, &mut want);
        b.apply(Op::W2, nc, &mut want);
        let zero = [0.0; N];
        let mut half = [0.0; N];
        b.dense(0.5, [y0, &zero, &zero, &zero], &mut half);
        let mut half_want = [0.0; N];
        b.apply(Op::HalfExp, y0, &mut half_want);
        // Relative to 1e-10, and absolute to 1e-22 for components near zero.
        for j in [QM + 1, Q + 1, VM + 1, V + 1] {
            azel_testing::assert_close(&format!("step, {j}"), got[j], want[j], 1e-22, 1e-10);
            let what = format!("half step, {j}");
            azel_testing::assert_close(&what, half[j], half_want[j], 1e-22, 1e-10);
        }
    }

    /// The twist's forced response against an independent integration: many
    /// small RK4 steps of `x' = L x + b T(t) / J_m` with the two-piece torque
    /// (a lagged held command, then a jump and a lag to the new one).
    #[test]
    fn twist_drive_matches_fine_integration() {
        let (jm, jl, k, c) = (2.0, 20.0, 5.0e7, 200.0);
        for (w, a) in [(f64::INFINITY, 1.0e-4), (12_566.0, 1.0e-4), (3.0e3, 0.0)] {
            let lagged = w.is_finite();
            let first_torque = move |t: f64| {
                if lagged {
                    2.0 - 0.7 * (-w * t).exp()
                } else {
                    2.0
                }
            };
            let at_a = first_torque(a);
            let torque = move |t: f64| {
                if t < a {
                    first_torque(t)
                } else if lagged {
                    -1.5 + (at_a + 1.5) * (-w * (t - a)).exp()
                } else {
                    -1.5
                }
            };
            let pieces = [
                TorquePiece {
                    start_s: 0.0,
                    target_nm: 2.0,
                    excess_nm: if lagged { -0.7 } else { 0.0 },
                    rate_per_s: w,
                },
                TorquePiece {
                    start_s: a,
                    target_nm: -1.5,
                    excess_nm: if lagged { at_a + 1.5 } else { 0.0 },
                    rate_per_s: w,
                },
            ];
            let d = TwistDrive::new([jm, jl], [k, c], pieces).unwrap();
            let inv = 1.0 / jm + 1.0 / jl;
            let f = |t: f64, x: [f64; 2]| [x[1], -k * inv * x[0] - c * inv * x[1] + torque(t) / jm];
            let (mut x, mut t) = ([0.0; 2], 0.0);
            for end in [a, 2.5e-4, 5e-4] {
                let n = ((end - t) / 1e-8).round().max(1.0) as usize;
                let h = (end - t) / n as f64;
                for _ in 0..n {
                    let k1 = f(t, x);
                    let k2 = f(
                        t + 0.5 * h,
                        [x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]],
                    );
                    let k3 = f(
                        t + 0.5 * h,
                        [x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]],
                    );
                    let k4 = f(t + h, [x[0] + h * k3[0], x[1] + h * k3[1]]);
                    for i in 0..2 {
                        x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                    }
                    t += h;
                }
                t = end;
                if end == 0.0 {
                    continue;
                }
                let got = d.at(end);
                for i in 0..2 {
                    assert!(
                        (got[i] - x[i]).abs() <= 1e-8 * x[i].abs().max(1e-15),
                        "w {w}, t {end}: component {i}: {} vs {}",
                        got[i],
                        x[i]
                    );
                }
            }
        }
    }

    /// `phi_1(M) = M^{-1} (e^M - I)` (definition), at a small and a large argument
    /// (the series and the closed-form branch).
    #[test]
    fn phi1_is_the_integral_of_the_exponential() {
        for (w, h) in [(100.0, 1e-3), (2.0e4, 1e-3)] {
            let zeta = 0.1;
            let b = TorsionBlock::new(0, h, [1.0, 1e300], [w * w, 2.0 * zeta * w], false).unwrap();
            // L (h/2) phi_1(hL/2) = e^{hL/2} - I.
            let q = b.ops[Op::HalfPhi1 as usize];
            let q = [[q[0][0] + 0.5 * h, q[0][1]], [q[1][0], q[1][1] + 0.5 * h]];
            let l = [[0.0, 1.0], [-w * w, -2.0 * zeta * w]];
            let e = b.ops[Op::HalfExp as usize];
            for r in 0..2 {
                for c in 0..2 {
                    let lq = l[r][0] * q[0][c] + l[r][1] * q[1][c];
                    let tol = 1e-12 * e[r][c].abs().max(1.0);
                    assert!(
                        (lq - e[r][c]).abs() < tol,
                        "{w} [{r}][{c}] {lq} vs {}",
                        e[r][c]
                    );
                }
            }
        }
    }
}
