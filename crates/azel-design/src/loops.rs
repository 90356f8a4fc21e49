//! The sampled loop models, in one place: what the design's checks and searches
//! ([`crate::design`]), the per-loop report ([`crate::report`]) and the sampled
//! Fig. 6 map ([`crate::map`]) analyse, and what the simulator runs.
//!
//! Every loop is the controller as `azel-control` runs it around the linear
//! plant of one axis (friction off, no saturation) with the controller's
//! [`Timing`]: sensors sampled at `t_k`, the command `u_k` applied from `t_k + d`
//! (exact zero-order hold with a fractional delay,
//! [`crate::tf::StateSpace::c2d_zoh_delayed`]); forward-Euler integrators
//! `I[k+1] = I[k] + T K_i e[k]` with `u_k` using `I[k]` (`azel_control::pid`).
//!
//! | loop | plant states | controller | output |
//! |---|---|---|---|
//! | [`position`] | `[q, qdot]` of `K/(s(s+a))` | `u = K_p (r - q) + K_i x - K_d qdot` (PD: `K_i = 0`) | `q` |
//! | [`inner_rate`] | `[v]` of `K/(tau s + 1)` | `u = K_p (r - v) + K_i x` | `v` |
//! | [`cascade`] | `[v, g, gdot]`, rate plant and gyro (4) | outer `w = K_po (r - g) + K_io x_o`, inner `u = K_pi (w - v) + K_ii x_i` | `v` |
//! | [`gyro_pi`] | `[v, g, gdot]` of `K/(s + a)` and gyro | `u = K_p (r - g) + K_i x` (friction compensation, eq. 14) | `v` |
//!
//! Each is returned as a [`SampledClosedLoop`]: the closed-loop state space from
//! the reference `r` (held at the sample) to the output, states
//! `[plant..., u[k-1] (when d > 0), controller integrals...]`. Its poles are the
//! closed loop's without the cancellation error of transfer-function products
//! (at 1 kHz every pole crowds near `z = 1`, where a polynomial product leaves a
//! cancelled integrator as a spurious root at `|z| = 1 + 1e-6`).
//!
//! The open loops broken at the command, for margins, are the frequency
//! responses of [`SampledPlant`]: the same delayed holds, in `z = e^{j w T}`.

use azel_plant::sensors::GyroParams;
use nalgebra::{Complex, DMatrix, DVector, RowDVector};

use crate::error::DesignError;
use crate::tf::{DiscreteSs, StateSpace, Timing};

/// A sampled closed loop `X[k+1] = A X[k] + B r[k]`, `y[k] = C X[k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledClosedLoop {
    /// Closed-loop state matrix.
    pub a: DMatrix<f64>,
    /// Reference input.
    pub b: DVector<f64>,
    /// Output row.
    pub c: RowDVector<f64>,
    /// The controller's timing.
    pub timing: Timing,
}

impl SampledClosedLoop {
    /// The largest closed-loop pole modulus (stable when `< 1`).
    pub fn pole_radius(&self) -> f64 {
        self.a
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    /// The output at the samples `0..n` for a unit reference step at sample 0
    /// (zero initial state): the recursion of the state space.
    pub fn step_response(&self, n: usize) -> Vec<f64> {
        let mut x = DVector::zeros(self.a.nrows());
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push((&self.c * &x)[0]);
            x = &self.a * &x + &self.b;
        }
        out
    }
}

/// A linear controller of `m` integral states reading the plant states:
/// `u = F [x_p; x_c] + f r`, `x_c[k+1] = x_c + G [x_p; x_c] + g r`.
pub(crate) struct Law {
    pub(crate) u_row: RowDVector<f64>,
    pub(crate) u_ref: f64,
    pub(crate) update: DMatrix<f64>,
    pub(crate) update_ref: DVector<f64>,
}

/// Closes `law` around the plant `x' = A x + B u` held with `timing`.
pub(crate) fn close(
    a: DMatrix<f64>,
    b: DVector<f64>,
    output: RowDVector<f64>,
    timing: Timing,
    law: &Law,
) -> Result<SampledClosedLoop, DesignError> {
    let n = a.nrows();
    let m = law.update.nrows();
    let plant = StateSpace {
        a,
        b,
        c: RowDVector::zeros(n),
        d: 0.0,
    }
    .c2d_zoh_delayed(timing)?;
    // nd = n (d = 0) or n + 1 (the held previous command).
    let nd = plant.ad.nrows();
    let size = nd + m;
    // Spread a row over [x_p; x_c] onto the closed-loop state [x_p; u_prev; x_c].
    let spread = |row: &RowDVector<f64>| {
        let mut r = RowDVector::zeros(size);
        r.columns_mut(0, n).copy_from(&row.columns(0, n));
        r.columns_mut(nd, m).copy_from(&row.columns(n, m));
        r
    };
    let u = spread(&law.u_row);
    let mut acl = DMatrix::zeros(size, size);
    acl.view_mut((0, 0), (nd, nd)).copy_from(&plant.ad);
    let mut bcl = DVector::zeros(size);
    // The open-loop input column (Gamma_0, and 1 into u_prev), times u.
    for i in 0..nd {
        let g = plant.bd[i];
        let row = acl.row(i) + &u * g;
        acl.row_mut(i).copy_from(&row);
        bcl[i] += g * law.u_ref;
    }
    for j in 0..m {
        let row = spread(&law.update.row(j).into_owned());
        let mut r = acl.row(nd + j) + row;
        r[nd + j] += 1.0;
        acl.row_mut(nd + j).copy_from(&r);
        bcl[nd + j] = law.update_ref[j];
    }
    let mut c = RowDVector::zeros(size);
    c.columns_mut(0, n).copy_from(&output);
    Ok(SampledClosedLoop {
        a: acl,
        b: bcl,
        c,
        timing,
    })
}

/// The position loop of `K/(s(s+a))` (PD (5) with `ki = 0`, the fine PID (11)
/// otherwise): output the angle `q`. A PD carries no integral state.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`].
pub fn position(
    k: f64,
    a: f64,
    kp: f64,
    ki: f64,
    kd: f64,
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let plant_a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, -a]);
    let plant_b = DVector::from_vec(vec![0.0, k]);
    let q = RowDVector::from_vec(vec![1.0, 0.0]);
    let law = if ki == 0.0 {
        Law {
            u_row: RowDVector::from_vec(vec![-kp, -kd]),
            u_ref: kp,
            update: DMatrix::zeros(0, 2),
            update_ref: DVector::zeros(0),
        }
    } else {
        Law {
            u_row: RowDVector::from_vec(vec![-kp, -kd, ki]),
            u_ref: kp,
            update: DMatrix::from_row_slice(1, 3, &[-t, 0.0, 0.0]),
            update_ref: DVector::from_element(1, t),
        }
    };
    close(plant_a, plant_b, q, timing, &law)
}

/// The inner rate PI (12)-(13) on the tachometer around `K/(tau s + 1)`: output `v`.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`].
pub fn inner_rate(
    k: f64,
    tau_s: f64,
    kp: f64,
    ki: f64,
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    rate_pi(1.0 / tau_s, k / tau_s, kp, ki, timing)
}

/// The rate PI on the tachometer around the rate plant `v' = -a v + b u`
/// (`a = 0`: no friction): [`inner_rate`] with `a = 1/tau`, `b = K/tau`.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`].
pub fn rate_pi(
    a: f64,
    b: f64,
    kp: f64,
    ki: f64,
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let law = Law {
        u_row: RowDVector::from_vec(vec![-kp, ki]),
        u_ref: kp,
        update: DMatrix::from_row_slice(1, 2, &[-t, 0.0]),
        update_ref: DVector::from_element(1, t),
    };
    close(
        DMatrix::from_element(1, 1, -a),
        DVector::from_element(1, b),
        RowDVector::from_element(1, 1.0),
        timing,
        &law,
    )
}

/// `[v, g, gdot]`: the rate plant `v' = -a v + b u` and the gyro (4) on `v`.
pub(crate) fn rate_and_gyro(a: f64, b: f64, gyro: &GyroParams) -> (DMatrix<f64>, DVector<f64>) {
    let (wg, dg) = (gyro.natural_frequency_rad_s(), gyro.damping);
    (
        DMatrix::from_row_slice(
            3,
            3,
            &[
                -a,
                0.0,
                0.0,
                0.0,
                0.0,
                1.0,
                wg * wg,
                -wg * wg,
                -2.0 * dg * wg,
            ],
        ),
        DVector::from_vec(vec![b, 0.0, 0.0]),
    )
}

/// The cascade of Fig. 4: outer PI on the gyro around the inner PI on the
/// tachometer around `K/(tau s + 1)`; output the axis rate `v`.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`].
#[allow(clippy::too_many_arguments)] // plant, gyro, two PIs and the timing, named
pub fn cascade(
    k: f64,
    tau_s: f64,
    gyro: &GyroParams,
    inner_kp: f64,
    inner_ki: f64,
    outer_kp: f64,
    outer_ki: f64,
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    cascade_on(
        1.0 / tau_s,
        k / tau_s,
        gyro,
        [inner_kp, inner_ki],
        [outer_kp, outer_ki],
        timing,
    )
}

/// [`cascade`] around the rate plant `v' = -a v + b u` (`a = 0`: no friction),
/// gains `[K_p, K_i]` of the inner and the outer PI.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`].
pub fn cascade_on(
    a: f64,
    b: f64,
    gyro: &GyroParams,
    [inner_kp, inner_ki]: [f64; 2],
    [outer_kp, outer_ki]: [f64; 2],
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let (a, b) = rate_and_gyro(a, b, gyro);
    // Over [v, g, gdot, x_i, x_o]: w = K_po (r - g) + K_io x_o; e_i = w - v.
    let e_i = RowDVector::from_vec(vec![-1.0, -outer_kp, 0.0, 0.0, outer_ki]);
    let mut u_row = &e_i * inner_kp;
    u_row[3] += inner_ki;
    let mut update = DMatrix::zeros(2, 5);
    update.row_mut(0).copy_from(&(&e_i * t));
    update[(1, 1)] = -t;
    let law = Law {
        u_row,
        u_ref: inner_kp * outer_kp,
        update,
        update_ref: DVector::from_vec(vec![t * outer_kp, t]),
    };
    close(
        a,
        b,
        RowDVector::from_vec(vec![1.0, 0.0, 0.0]),
        timing,
        &law,
    )
}

/// A PI on the gyro around `K/(s + a)` (the friction-compensation loop, and the
/// (14) model with `K = a = w_b`): output the axis rate `v`.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`].
pub fn gyro_pi(
    k: f64,
    a: f64,
    gyro: &GyroParams,
    kp: f64,
    ki: f64,
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let (pa, pb) = rate_and_gyro(a, k, gyro);
    let law = Law {
        u_row: RowDVector::from_vec(vec![0.0, -kp, 0.0, ki]),
        u_ref: kp,
        update: DMatrix::from_row_slice(1, 4, &[0.0, -t, 0.0, 0.0]),
        update_ref: DVector::from_element(1, t),
    };
    close(
        pa,
        pb,
        RowDVector::from_vec(vec![1.0, 0.0, 0.0]),
        timing,
        &law,
    )
}

/// A plant path sampled with the controller's timing: the delayed hold of a
/// continuous transfer function, for open-loop frequency responses.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledPlant {
    ss: DiscreteSs,
}

impl SampledPlant {
    /// The delayed zero-order hold of `g` with `timing`.
    ///
    /// # Errors
    /// [`DesignError::Improper`] for an improper `g`.
    pub fn new(g: &crate::tf::Tf, timing: Timing) -> Result<Self, DesignError> {
        Ok(Self {
            ss: g.c2d_zoh_delayed(timing)?,
        })
    }

    /// The response at `z = e^{j w T}` (delay included), `w` in rad/s.
    pub fn freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        self.ss.freq_response(omega_rad_s)
    }

    /// The state space (delay included).
    pub fn state_space(&self) -> &DiscreteSs {
        &self.ss
    }
}

/// The forward-Euler PI `K_p + K_i T/(z - 1)` at `z = e^{j w T}`.
pub fn pi_freq_response(kp: f64, ki: f64, sample_time_s: f64, omega_rad_s: f64) -> Complex<f64> {
    let z = Complex::from_polar(1.0, omega_rad_s * sample_time_s);
    Complex::new(kp, 0.0) + ki * sample_time_s / (z - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The PD around a double integrator (a = 0) at d = 0: the closed-loop
    /// characteristic polynomial is `det(zI - Phi + Gamma [K_p, K_d])` with the
    /// ZOH of `1/s^2`, `Phi = [[1, T], [0, 1]]`, `Gamma = K [T^2/2, T]`; check the
    /// poles by their sum and product (trace and determinant).
    #[test]
    fn pd_poles_from_the_closed_form() {
        let (k, t, kp, kd) = (2.0, 1e-2, 30.0, 4.0);
        let l = position(k, 0.0, kp, 0.0, kd, Timing::new(t, 0.0).unwrap()).unwrap();
        let g = [k * t * t / 2.0, k * t];
        let trace = 2.0 - g[0] * kp - g[1] * kd;
        assert!((l.a.trace() - trace).abs() < 1e-14);
        let want = (1.0 - g[0] * kp) * (1.0 - g[1] * kd) - (t - g[0] * kd) * (-g[1] * kp);
        assert!((l.a.determinant() - want).abs() < 1e-13);
        // Unit DC gain of a type-1 loop.
        let y = l.step_response(4000);
        assert!((y[3999] - 1.0).abs() < 1e-9, "{}", y[3999]);
    }
}
