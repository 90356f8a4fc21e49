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

use azel_control::{BiquadCoeffs, FilterChainConfig};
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

/// The cascade's sampled law (forward-Euler PIs, sample time `t`) over the state
/// `[v, g, gdot, (other plant states), x_i, x_o]` with `plant_states` plant
/// states first: `w = K_po (r - g) + K_io x_o`, `e_i = w - v`,
/// `u = K_pi e_i + K_ii x_i`, `x_i += t e_i`, `x_o += t (r - g)`.
pub(crate) fn cascade_law(
    [inner_kp, inner_ki]: [f64; 2],
    [outer_kp, outer_ki]: [f64; 2],
    t: f64,
    plant_states: usize,
) -> Law {
    let n = plant_states + 2;
    let mut e_i = RowDVector::zeros(n);
    e_i[0] = -1.0;
    e_i[1] = -outer_kp;
    e_i[n - 1] = outer_ki;
    let mut u_row = &e_i * inner_kp;
    u_row[n - 2] += inner_ki;
    let mut update = DMatrix::zeros(2, n);
    update.row_mut(0).copy_from(&(&e_i * t));
    update[(1, 1)] = -t;
    Law {
        u_row,
        u_ref: inner_kp * outer_kp,
        update,
        update_ref: DVector::from_vec(vec![t * outer_kp, t]),
    }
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
    let law = cascade_law([inner_kp, inner_ki], [outer_kp, outer_ki], t, 3);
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

/// The rate plant of one axis for the rate and gyro loops, rigid or two-mass
/// (`azel_plant::resonance`), with the rows the sensors read.
///
/// Rigid: states `[v]`, `v' = -a v + b u`. Two-mass: states `[v_m, v_l, delta]`
/// (motor rate, load rate, twist `q_m - q`):
///
/// ```text
/// J_m v_m' = R K_tau u - F_v v_m - k delta - c (v_m - v_l)
/// J_l v_l' = k delta + c (v_m - v_l)
/// delta'   = v_m - v_l
/// ```
///
/// with the viscous friction on the motor side, as the simulator has it.
#[derive(Debug, Clone, PartialEq)]
pub struct RatePlant {
    /// State matrix.
    pub a: DMatrix<f64>,
    /// Input column (per volt).
    pub b: DVector<f64>,
    /// The row the tachometer reads.
    pub tach: RowDVector<f64>,
    /// The load's rate (what the gyro measures and the loops output).
    pub load: RowDVector<f64>,
}

impl RatePlant {
    /// The rigid rate plant `v' = -a v + b u`.
    pub fn rigid(a: f64, b: f64) -> Self {
        RatePlant {
            a: DMatrix::from_element(1, 1, -a),
            b: DVector::from_element(1, b),
            tach: RowDVector::from_element(1, 1.0),
            load: RowDVector::from_element(1, 1.0),
        }
    }

    /// The two-mass rate plant (type docs): torque per volt `R K_tau`, inertias,
    /// viscous friction `F_v` on the motor, shaft `k`, `c`; the tachometer on the
    /// motor or on the load.
    pub fn two_mass(
        torque_per_volt: f64,
        [j_m, j_l]: [f64; 2],
        viscous_nm_s_per_rad: f64,
        [k, c]: [f64; 2],
        tach_on_motor: bool,
    ) -> Self {
        let fv = viscous_nm_s_per_rad;
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[
                -(fv + c) / j_m,
                c / j_m,
                -k / j_m,
                c / j_l,
                -c / j_l,
                k / j_l,
                1.0,
                -1.0,
                0.0,
            ],
        );
        let b = DVector::from_vec(vec![torque_per_volt / j_m, 0.0, 0.0]);
        let motor = RowDVector::from_vec(vec![1.0, 0.0, 0.0]);
        let load = RowDVector::from_vec(vec![0.0, 1.0, 0.0]);
        RatePlant {
            a,
            b,
            tach: if tach_on_motor { motor } else { load.clone() },
            load,
        }
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// The path from the command to `row` as a continuous state space.
    pub fn path(&self, row: &RowDVector<f64>) -> StateSpace {
        StateSpace {
            a: self.a.clone(),
            b: self.b.clone(),
            c: row.clone(),
            d: 0.0,
        }
    }

    /// The plant with the gyro (4) on the load appended: states `[plant..., g, g']`;
    /// returns the augmented matrices and the gyro output row.
    pub fn with_gyro(&self, gyro: &GyroParams) -> (DMatrix<f64>, DVector<f64>, RowDVector<f64>) {
        let n = self.order();
        let (wg, dg) = (gyro.natural_frequency_rad_s(), gyro.damping);
        let mut a = DMatrix::zeros(n + 2, n + 2);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        a[(n, n + 1)] = 1.0;
        for j in 0..n {
            a[(n + 1, j)] = wg * wg * self.load[j];
        }
        a[(n + 1, n)] = -wg * wg;
        a[(n + 1, n + 1)] = -2.0 * dg * wg;
        let mut b = DVector::zeros(n + 2);
        b.rows_mut(0, n).copy_from(&self.b);
        let mut g = RowDVector::zeros(n + 2);
        g[n] = 1.0;
        (a, b, g)
    }

    /// The drive-to-gyro-output path ([`RatePlant::with_gyro`]) as a state space.
    pub fn gyro_path(&self, gyro: &GyroParams) -> StateSpace {
        let (a, b, c) = self.with_gyro(gyro);
        StateSpace { a, b, c, d: 0.0 }
    }
}

impl RatePlant {
    /// The plant with the load's angle `q` appended (`q' = ` the load's rate):
    /// states `[plant..., q]`; returns the matrices and the row the encoder reads,
    /// `q`, or the motor's angle `q + delta` on a two-mass plant (order 3, twist
    /// `delta` its third state) with `encoder_on_motor` (ignored on a rigid plant).
    pub fn with_angle(
        &self,
        encoder_on_motor: bool,
    ) -> (DMatrix<f64>, DVector<f64>, RowDVector<f64>) {
        let n = self.order();
        let mut a = DMatrix::zeros(n + 1, n + 1);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        for j in 0..n {
            a[(n, j)] = self.load[j];
        }
        let mut b = DVector::zeros(n + 1);
        b.rows_mut(0, n).copy_from(&self.b);
        let mut encoder = RowDVector::zeros(n + 1);
        encoder[n] = 1.0;
        if encoder_on_motor && n == 3 {
            encoder[2] = 1.0;
        }
        (a, b, encoder)
    }
}

/// The position loop (PD (5) with `ki = 0`, the fine PID (11) otherwise) around a
/// [`RatePlant`] (rigid or two-mass) with the command filter, as `azel_control`
/// runs it: `u = N_c(K_p (r - q_enc) + K_i x - K_d v_tach)`, `x += T (r - q_enc)`,
/// the encoder on the side [`RatePlant::with_angle`] names, the filter on the
/// command before the amplifier. Output: the load's angle `q`. Closed-loop states
/// `[plant, q, u[k-1]?, x (PID), command filter]`. With a rigid plant and no
/// filter it is [`position`].
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`] and [`chain_coeffs`].
pub fn position_filtered(
    plant: &RatePlant,
    encoder_on_motor: bool,
    [kp, ki, kd]: [f64; 3],
    command: &FilterChainConfig<f64>,
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let cmd = chain_coeffs(command, t)?;
    let (a, b, encoder) = plant.with_angle(encoder_on_motor);
    let n = a.nrows();
    let np = plant.order();
    let has_i = ki != 0.0;
    let m = usize::from(has_i) + 2 * cmd.len();
    let size = n + m;
    let on_plant = |row: &RowDVector<f64>| {
        let mut r = RowDVector::zeros(size);
        r.columns_mut(0, row.len()).copy_from(row);
        Sig(r, 0.0)
    };
    let mut tach = RowDVector::zeros(n);
    tach.columns_mut(0, np).copy_from(&plant.tach);
    let e = Sig(RowDVector::zeros(size), 1.0).plus(&on_plant(&encoder).scaled(-1.0));
    let mut u_raw = e.scaled(kp).plus(&on_plant(&tach).scaled(-kd));
    if has_i {
        let mut x = RowDVector::zeros(size);
        x[n] = ki;
        u_raw = u_raw.plus(&Sig(x, 0.0));
    }
    let mut rows = Vec::new();
    if has_i {
        rows.push(e.scaled(t));
    }
    let u = filter_rows(&cmd, u_raw, n + usize::from(has_i), size, &mut rows);
    debug_assert_eq!(rows.len(), m);
    let law = Law::from_signals(u, &rows, size);
    let mut q = RowDVector::zeros(n);
    q[n - 1] = 1.0;
    close(a, b, q, timing, &law)
}

/// A linear signal of the closed loop: a row over `[x_p; x_c]` and the
/// reference's coefficient.
#[derive(Debug, Clone)]
struct Sig(RowDVector<f64>, f64);

impl Law {
    /// The law whose command is the signal `u` and whose state updates are the
    /// signals `rows`, one per controller state, over `size` loop states.
    fn from_signals(u: Sig, rows: &[Sig], size: usize) -> Law {
        let mut update = DMatrix::zeros(rows.len(), size);
        let mut update_ref = DVector::zeros(rows.len());
        for (j, r) in rows.iter().enumerate() {
            update.row_mut(j).copy_from(&r.0);
            update_ref[j] = r.1;
        }
        Law {
            u_row: u.0,
            u_ref: u.1,
            update,
            update_ref,
        }
    }
}

impl Sig {
    fn scaled(&self, k: f64) -> Sig {
        Sig(&self.0 * k, self.1 * k)
    }
    fn plus(&self, o: &Sig) -> Sig {
        Sig(&self.0 + &o.0, self.1 + o.1)
    }
}

/// Runs `input` through the chain's biquads (direct form II transposed) whose
/// states start at column `first` of `[x_p; x_c]`; pushes their update rows
/// (`x[k+1] - x[k]`) and returns the output.
fn filter_rows(
    coeffs: &[BiquadCoeffs<f64>],
    mut input: Sig,
    first: usize,
    size: usize,
    updates: &mut Vec<Sig>,
) -> Sig {
    for (j, c) in coeffs.iter().enumerate() {
        let (s0, s1) = (first + 2 * j, first + 2 * j + 1);
        let unit = |col: usize| {
            let mut r = RowDVector::zeros(size);
            r[col] = 1.0;
            Sig(r, 0.0)
        };
        let out = input.scaled(c.b[0]).plus(&unit(s0));
        // s0' = b1 x - a1 y + s1;  s1' = b2 x - a2 y (as increments).
        let n0 = input
            .scaled(c.b[1])
            .plus(&out.scaled(-c.a[0]))
            .plus(&unit(s1))
            .plus(&unit(s0).scaled(-1.0));
        let n1 = input
            .scaled(c.b[2])
            .plus(&out.scaled(-c.a[1]))
            .plus(&unit(s1).scaled(-1.0));
        updates.push(n0);
        updates.push(n1);
        input = out;
    }
    input
}

/// The designed biquads of a filter chain at the loop's sample time.
///
/// # Errors
/// [`DesignError::Infeasible`] naming the filter when it cannot be designed
/// (a frequency at or above Nyquist).
pub fn chain_coeffs(
    chain: &FilterChainConfig<f64>,
    sample_time_s: f64,
) -> Result<Vec<BiquadCoeffs<f64>>, DesignError> {
    chain
        .stages
        .iter()
        .flatten()
        .map(|k| {
            BiquadCoeffs::design(k, sample_time_s).map_err(|e| DesignError::Infeasible {
                name: e.parameter,
                value: f64::NAN,
                reason: e.allowed,
            })
        })
        .collect()
}

/// The response of a chain at `z = e^{j w T}` (1 for an empty chain).
pub fn chain_freq_response(
    coeffs: &[BiquadCoeffs<f64>],
    sample_time_s: f64,
    w: f64,
) -> Complex<f64> {
    coeffs.iter().fold(Complex::new(1.0, 0.0), |acc, c| {
        let (re, im) = c.response(w * sample_time_s);
        acc * Complex::new(re, im)
    })
}

/// The rate loops of the inertial mode around a [`RatePlant`] with the
/// controller's filters: the inner PI on the tachometer alone (`outer = None`:
/// reference = rate reference) or the cascade of Fig. 4 (`outer = Some([K_p,
/// K_i])`: outer PI on the filtered gyro); the command filter acts on the inner
/// PI's output, the gyro filter on the gyro signal, as `azel_control` runs them.
/// Output: the load's rate. Closed-loop states `[plant, gyro, u[k-1]?, x_i, x_o,
/// command filter, gyro filter]`.
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`] and [`chain_coeffs`].
pub fn rate_loops_filtered(
    plant: &RatePlant,
    gyro: &GyroParams,
    [inner_kp, inner_ki]: [f64; 2],
    outer: Option<[f64; 2]>,
    filters: [&FilterChainConfig<f64>; 2],
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let [command, gyro_chain] = filters;
    let cmd = chain_coeffs(command, t)?;
    let gyr = if outer.is_some() {
        chain_coeffs(gyro_chain, t)?
    } else {
        Vec::new()
    };
    let (a, b, g_row) = plant.with_gyro(gyro);
    let n = a.nrows();
    let np = plant.order();
    let has_outer = outer.is_some();
    // Controller states: x_i, [x_o], command filter, gyro filter.
    let m = 1 + usize::from(has_outer) + 2 * cmd.len() + 2 * gyr.len();
    let size = n + m;
    let on_plant = |row: &RowDVector<f64>| {
        let mut r = RowDVector::zeros(size);
        r.columns_mut(0, row.len()).copy_from(row);
        Sig(r, 0.0)
    };
    let unit = |col: usize| {
        let mut r = RowDVector::zeros(size);
        r[col] = 1.0;
        Sig(r, 0.0)
    };
    let mut tach = RowDVector::zeros(n);
    tach.columns_mut(0, np).copy_from(&plant.tach);
    let mut load = RowDVector::zeros(n);
    load.columns_mut(0, np).copy_from(&plant.load);
    let x_i = n;
    let x_o = n + 1;
    let first_cmd = n + 1 + usize::from(has_outer);
    let first_gyr = first_cmd + 2 * cmd.len();
    let mut filter_updates_g = Vec::new();
    let mut filter_updates_c = Vec::new();
    let (w, e_o) = match outer {
        Some([kp, ki]) => {
            let gf = filter_rows(
                &gyr,
                on_plant(&g_row),
                first_gyr,
                size,
                &mut filter_updates_g,
            );
            let e_o = Sig(RowDVector::zeros(size), 1.0).plus(&gf.scaled(-1.0));
            (e_o.scaled(kp).plus(&unit(x_o).scaled(ki)), Some(e_o))
        }
        None => (Sig(RowDVector::zeros(size), 1.0), None),
    };
    let e_i = w.plus(&on_plant(&tach).scaled(-1.0));
    let u_raw = e_i.scaled(inner_kp).plus(&unit(x_i).scaled(inner_ki));
    let u = filter_rows(&cmd, u_raw, first_cmd, size, &mut filter_updates_c);
    let mut rows = vec![e_i.scaled(t)];
    if let Some(e_o) = e_o {
        rows.push(e_o.scaled(t));
    }
    rows.extend(filter_updates_c);
    rows.extend(filter_updates_g);
    debug_assert_eq!(rows.len(), m);
    let law = Law::from_signals(u, &rows, size);
    close(a, b, load, timing, &law)
}

/// The friction-compensation loop (a PI on the filtered gyro, no inner loop)
/// around a [`RatePlant`] as `azel_control` runs it: `e = r - N_g(g)`,
/// `u = N_c(K_p e + K_i x)`, `x += T e` (the feed-forward of the friction
/// model is not a loop). Output: the load's rate. Closed-loop states `[plant,
/// gyro, u[k-1]?, x, command filter, gyro filter]`. With a rigid plant and no
/// filter it is [`gyro_pi`].
///
/// # Errors
/// As [`StateSpace::c2d_zoh_delayed`] and [`chain_coeffs`].
pub fn gyro_pi_filtered(
    plant: &RatePlant,
    gyro: &GyroParams,
    [kp, ki]: [f64; 2],
    filters: [&FilterChainConfig<f64>; 2],
    timing: Timing,
) -> Result<SampledClosedLoop, DesignError> {
    let t = timing.sample_time_s;
    let cmd = chain_coeffs(filters[0], t)?;
    let gyr = chain_coeffs(filters[1], t)?;
    let (a, b, g_row) = plant.with_gyro(gyro);
    let n = a.nrows();
    let np = plant.order();
    let m = 1 + 2 * cmd.len() + 2 * gyr.len();
    let size = n + m;
    let mut g_sig = RowDVector::zeros(size);
    g_sig.columns_mut(0, n).copy_from(&g_row);
    let mut x = RowDVector::zeros(size);
    x[n] = ki;
    let (first_cmd, first_gyr) = (n + 1, n + 1 + 2 * cmd.len());
    let mut updates_g = Vec::new();
    let mut updates_c = Vec::new();
    let gf = filter_rows(&gyr, Sig(g_sig, 0.0), first_gyr, size, &mut updates_g);
    let e = Sig(RowDVector::zeros(size), 1.0).plus(&gf.scaled(-1.0));
    let u_raw = e.scaled(kp).plus(&Sig(x, 0.0));
    let u = filter_rows(&cmd, u_raw, first_cmd, size, &mut updates_c);
    let mut rows = vec![e.scaled(t)];
    rows.extend(updates_c);
    rows.extend(updates_g);
    debug_assert_eq!(rows.len(), m);
    let law = Law::from_signals(u, &rows, size);
    let mut load = RowDVector::zeros(n);
    load.columns_mut(0, np).copy_from(&plant.load);
    close(a, b, load, timing, &law)
}

/// The gyro-rate PI of an axis's inertial mode as the controller runs it, for
/// the sampled Fig. 6 map ([`crate::map::SampledPiLoop`]) and the region checks:
/// the cascade's outer PI on the filtered gyro around the closed inner loop
/// ([`rate_loops_filtered`]), or the friction-compensation PI around the plant
/// ([`gyro_pi_filtered`]); the rate plant rigid or two-mass ([`RatePlant`]), the
/// command and gyro filters, the controller's [`Timing`] (current loop included).
///
/// What the PI drives, `P(z)`: `N_g C_i N_c P_gyro / (1 + C_i N_c P_tach)` for
/// the cascade, `N_g N_c P_gyro` for the friction compensation (`C_i` the inner
/// forward-Euler PI, `N` the filter chains, `P_*` the delayed ZOH paths).
/// Stability: the eigenvalues of the closed loop's state matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledOuterLoop {
    plant: RatePlant,
    gyro: GyroParams,
    inner: Option<[f64; 2]>,
    filters: [FilterChainConfig<f64>; 2],
    timing: Timing,
    p_tach: SampledPlant,
    p_gyro: SampledPlant,
    cmd: Vec<BiquadCoeffs<f64>>,
    gyr: Vec<BiquadCoeffs<f64>>,
    scale: crate::paper::GyroLoop,
}

impl SampledOuterLoop {
    /// The loop around `plant` with the gyro (4) on the load: the cascade with
    /// inner PI gains `inner = Some([K_p, K_i])`, the friction compensation with
    /// `None`; `filters = [command, gyro]`; `scale` the (14) model whose bound is
    /// the `K_i` scale of [`crate::map::SampledPiLoop::ki_scale`].
    ///
    /// # Errors
    /// As [`StateSpace::c2d_zoh_delayed`] and [`chain_coeffs`].
    pub fn new(
        plant: &RatePlant,
        gyro: &GyroParams,
        inner: Option<[f64; 2]>,
        filters: [&FilterChainConfig<f64>; 2],
        timing: Timing,
        scale: &crate::paper::GyroLoop,
    ) -> Result<Self, DesignError> {
        let t = timing.sample_time_s;
        let p_gyro = SampledPlant::from_state_space(&plant.gyro_path(gyro), timing)?;
        Ok(SampledOuterLoop {
            plant: plant.clone(),
            gyro: *gyro,
            inner,
            filters: [*filters[0], *filters[1]],
            timing,
            p_tach: SampledPlant::from_state_space(&plant.path(&plant.tach), timing)?,
            p_gyro,
            cmd: chain_coeffs(filters[0], t)?,
            gyr: chain_coeffs(filters[1], t)?,
            scale: *scale,
        })
    }

    /// What the loop has beyond the rigid model, in a few words for a title:
    /// `two-mass` or `rigid`, and the number of filter stages (command and gyro).
    pub fn dynamics_text(&self) -> String {
        let axis = if self.plant.order() > 1 {
            "two-mass"
        } else {
            "rigid"
        };
        match self.cmd.len() + self.gyr.len() {
            0 => axis.to_string(),
            1 => format!("{axis}, 1 filter"),
            n => format!("{axis}, {n} filters"),
        }
    }

    /// The closed loop with the gyro-rate PI `(kp, ki)`.
    ///
    /// # Errors
    /// As [`rate_loops_filtered`] / [`gyro_pi_filtered`].
    pub fn closed_loop(&self, kp: f64, ki: f64) -> Result<SampledClosedLoop, DesignError> {
        let f = [&self.filters[0], &self.filters[1]];
        match self.inner {
            Some(inner) => rate_loops_filtered(
                &self.plant,
                &self.gyro,
                inner,
                Some([kp, ki]),
                f,
                self.timing,
            ),
            None => gyro_pi_filtered(&self.plant, &self.gyro, [kp, ki], f, self.timing),
        }
    }

    /// The open loop `(K_p + K_i T/(z - 1)) P(z)` at `z = e^{j w T}`.
    pub fn loop_freq_response(&self, kp: f64, ki: f64, omega_rad_s: f64) -> Complex<f64> {
        pi_freq_response(kp, ki, self.timing.sample_time_s, omega_rad_s)
            * self.driven_freq_response(omega_rad_s)
    }

    /// What the PI drives (type docs) at `z = e^{j w T}`.
    fn driven_freq_response(&self, w: f64) -> Complex<f64> {
        let t = self.timing.sample_time_s;
        let n_c = chain_freq_response(&self.cmd, t, w);
        let n_g = chain_freq_response(&self.gyr, t, w);
        match self.inner {
            Some([ikp, iki]) => {
                let ci = pi_freq_response(ikp, iki, t, w) * n_c;
                n_g * ci * self.p_gyro.freq_response(w) / (ci * self.p_tach.freq_response(w) + 1.0)
            }
            None => n_g * n_c * self.p_gyro.freq_response(w),
        }
    }
}

impl crate::map::SampledPiLoop for SampledOuterLoop {
    fn sample_time_s(&self) -> f64 {
        self.timing.sample_time_s
    }

    fn plant_freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        self.driven_freq_response(omega_rad_s)
    }

    fn is_stable(&self, kp: f64, ki: f64) -> bool {
        kp.is_finite()
            && ki.is_finite()
            && self
                .closed_loop(kp, ki)
                .is_ok_and(|l| l.pole_radius() < 1.0)
    }

    /// The bound (14) of the model given at construction, else 1.
    fn ki_scale(&self, kp: f64) -> f64 {
        self.scale.ki_max(kp).unwrap_or(1.0)
    }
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

    /// The delayed zero-order hold of a continuous state space with `timing`.
    ///
    /// # Errors
    /// As [`StateSpace::c2d_zoh_delayed`].
    pub fn from_state_space(ss: &StateSpace, timing: Timing) -> Result<Self, DesignError> {
        Ok(Self {
            ss: ss.c2d_zoh_delayed(timing)?,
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

    /// Without a mode or filters the friction-compensation loop as run is
    /// [`gyro_pi`] (states in another order): equal traces, determinants and
    /// step responses; a unity-gain notch (0 dB deep) changes nothing either.
    #[test]
    fn gyro_pi_filtered_on_the_rigid_plant_is_gyro_pi() {
        let gyro = GyroParams::default();
        let timing = Timing::new(1e-3, 1e-4).unwrap();
        let (k, a, kp, ki) = (1.7, 0.05, 9.0, 120.0);
        let want = gyro_pi(k, a, &gyro, kp, ki, timing).unwrap();
        let none = FilterChainConfig::default();
        let got = gyro_pi_filtered(
            &RatePlant::rigid(a, k),
            &gyro,
            [kp, ki],
            [&none, &none],
            timing,
        )
        .unwrap();
        assert!((want.a.trace() - got.a.trace()).abs() < 1e-12);
        assert!((want.a.determinant() - got.a.determinant()).abs() < 1e-12);
        let (y0, y1) = (want.step_response(2000), got.step_response(2000));
        let worst = y0
            .iter()
            .zip(&y1)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-10, "{worst:e}");
    }

    /// The same closed form for the position loop around the rigid [`RatePlant`]
    /// (states `[v, q]`, the other order): trace and determinant are invariant.
    #[test]
    fn position_around_the_rigid_rate_plant_is_the_pd_closed_form() {
        let (k, t, kp, kd) = (2.0, 1e-2, 30.0, 4.0);
        let none = FilterChainConfig::default();
        let timing = Timing::new(t, 0.0).unwrap();
        let rigid = RatePlant::rigid(0.0, k);
        let l = position_filtered(&rigid, true, [kp, 0.0, kd], &none, timing).unwrap();
        let g = [k * t * t / 2.0, k * t];
        assert!((l.a.trace() - (2.0 - g[0] * kp - g[1] * kd)).abs() < 1e-14);
        let want = (1.0 - g[0] * kp) * (1.0 - g[1] * kd) - (t - g[0] * kd) * (-g[1] * kp);
        assert!((l.a.determinant() - want).abs() < 1e-13);
        // A fine PID with friction and a fractional delay: [`position`]'s response.
        let timing = Timing::new(1e-3, 3e-4).unwrap();
        let (a, ki) = (0.7, 200.0);
        let want = position(k, a, kp, ki, kd, timing)
            .unwrap()
            .step_response(3000);
        let plant = RatePlant::rigid(a, k);
        let got = position_filtered(&plant, false, [kp, ki, kd], &none, timing)
            .unwrap()
            .step_response(3000);
        let worst = want
            .iter()
            .zip(&got)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-10, "{worst:e}");
    }
}
