//! Continuous and discrete SISO transfer functions, state space, and exact ZOH discretization.
//!
//! - [`Tf`]: `G(s) = N(s)/D(s)`, `s` in rad/s, no pure delay. Series,
//!   parallel and feedback are polynomial arithmetic (`G/(1 + G H)` is
//!   `N_G D_H / (D_G D_H + N_G N_H)`); common factors are *not* cancelled, so
//!   the closed-loop denominator is exactly the characteristic polynomial.
//! - [`StateSpace`]: `x' = A x + B u`, `y = C x + D u` (controllable canonical
//!   realisation of a proper [`Tf`]).
//! - [`DiscreteSs`]: the zero-order-hold equivalent at sample time `T` (s):
//!   `A_d = e^{A T}`, `B_d = int_0^T e^{A t} dt B`, computed exactly (to
//!   rounding) as one matrix exponential of the augmented matrix
//!   `[[A, B], [0, 0]] T`, whose exponential is `[[A_d, B_d], [0, 1]]`
//!   (Van Loan); this needs no inverse of `A`, so integrators are fine.
//! - [`StateSpace::c2d_zoh_delayed`]: the same hold with a computation delay
//!   `0 <= d <= T` ([`Timing`]): the input computed at `t_k` is applied from
//!   `t_k + d`, the previous one held over `[t_k, t_k + d)`. Splitting the held
//!   input at `t_k + d` (the modified z-transform of the ZOH, in state space):
//!   `x[k+1] = Phi x[k] + Gamma_1 u[k-1] + Gamma_0 u[k]` with `Phi = e^{A T}`,
//!   `Gamma_0 = int_0^{T-d} e^{A t} dt B` and `Gamma_1 = e^{A (T-d)} int_0^d e^{A t} dt B`,
//!   each from the augmented exponential at `T - d` and `d`; the state is
//!   `[x; u[k-1]]`. `d = 0` is the plain ZOH (`Gamma_1 = 0`, returned without the
//!   extra state) and `d = T` is the ZOH times `z^-1` (`Gamma_0 = 0`).
//! - The actuator's current loop ([`Timing::current_loop_bandwidth_hz`], `f_c`):
//!   the torque follows the held command through the first-order lag
//!   `w_c/(s + w_c)`, `w_c = 2 pi f_c`, in series with the plant input. The delayed
//!   hold discretizes the plant augmented by that lag, `[x; x_c]' =
//!   [[A, B], [0, -w_c]] [x; x_c] + [0; w_c] u`, `y = C x + D x_c` (exactly what the
//!   simulator integrates: `azel_sim`'s current loop is the same exponential), so
//!   every sampled loop, margin and map built from [`Timing`] includes it; states
//!   `[x; x_c; u[k-1]]`.
//! - [`DiscreteTf`]: `G(z) = N(z)/D(z)` with its sample time, e.g. the
//!   forward-Euler PI `K_p + K_i T/(z - 1)` and a whole-sample delay `z^-n`.
//!
//! Frequency responses: continuous at `s = j w`, discrete at `z = e^{j w T}`,
//! `w` in rad/s for both, so one loop closure `w -> L(jw)` serves
//! [`crate::margins`] in both cases.
//!
//! Numerical note: at fast sampling (`|p| T << 1`) the poles of `A_d` crowd near
//! `z = 1` and the coefficients of a transfer function in `z` lose about
//! `n log10(1/(|p| T))` digits. [`DiscreteSs::freq_response`] therefore evaluates
//! `C (zI - A_d)^{-1} B_d + D` directly from the state space, which keeps full
//! accuracy; [`DiscreteSs::to_tf`] is for display and slow sampling.

use nalgebra::{Complex, DMatrix, DVector, RowDVector};

use crate::error::{self, DesignError};
use crate::poly::Poly;

/// The timing of a sampled controller: the sample time `T` and the computation
/// delay `d` (`0 <= d <= T`) from sampling the sensors at `t_k` to applying the
/// command computed from them. The simulator runs the same timing
/// (`azel_sim::setup::SimulationSettings`: `1/control_rate_hz` and
/// `computation_delay_s`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Timing {
    /// Sample time `T`, s.
    pub sample_time_s: f64,
    /// Computation delay `d`, s.
    pub computation_delay_s: f64,
    /// The actuator's current-loop bandwidth `f_c`, Hz: the torque lags the
    /// command by `w_c/(s + w_c)` (module docs). `None`: ideal (the torque is
    /// the command's at once). Per axis: set by [`Timing::with_current_loop`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current_loop_bandwidth_hz: Option<f64>,
}

impl Timing {
    /// `T` and `d`, checked.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for a bad `T`, [`DesignError::OutOfRange`]
    /// for `d` outside `[0, T]`.
    pub fn new(sample_time_s: f64, computation_delay_s: f64) -> Result<Self, DesignError> {
        let t = error::positive("sample_time_s", sample_time_s)?;
        let d = error::non_negative("computation_delay_s", computation_delay_s)?;
        if d > t {
            return Err(DesignError::OutOfRange {
                name: "computation_delay_s",
                value: d,
                lo: 0.0,
                hi: t,
            });
        }
        Ok(Self {
            sample_time_s: t,
            computation_delay_s: d,
            current_loop_bandwidth_hz: None,
        })
    }

    /// This timing with the current loop of bandwidth `bandwidth_hz` (`None`:
    /// ideal) in series with the plant input.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for a bandwidth that is not positive and finite.
    pub fn with_current_loop(self, bandwidth_hz: Option<f64>) -> Result<Self, DesignError> {
        if let Some(f) = bandwidth_hz {
            error::positive("current_loop_bandwidth_hz", f)?;
        }
        Ok(Self {
            current_loop_bandwidth_hz: bandwidth_hz,
            ..self
        })
    }

    /// This timing with the computation delay `computation_delay_s` instead
    /// (e.g. the worst case `d + jitter bound`, at most `T`).
    ///
    /// # Errors
    /// As [`Timing::new`].
    pub fn with_delay(self, computation_delay_s: f64) -> Result<Self, DesignError> {
        Timing::new(self.sample_time_s, computation_delay_s)?
            .with_current_loop(self.current_loop_bandwidth_hz)
    }

    /// The current loop's rate `w_c = 2 pi f_c`, rad/s (`None`: ideal).
    pub fn current_loop_rate_per_s(&self) -> Option<f64> {
        self.current_loop_bandwidth_hz
            .map(|f| core::f64::consts::TAU * f)
    }

    /// One whole sample of delay, `d = T` (the command applied at the next sample).
    ///
    /// # Errors
    /// As [`Timing::new`].
    pub fn one_sample(sample_time_s: f64) -> Result<Self, DesignError> {
        Self::new(sample_time_s, sample_time_s)
    }

    /// The delay as a fraction of the sample, `d/T` in `[0, 1]`.
    pub fn delay_fraction(&self) -> f64 {
        self.computation_delay_s / self.sample_time_s
    }
}

/// A continuous-time transfer function `N(s)/D(s)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tf {
    num: Poly,
    den: Poly,
}

fn poly_finite(name: &'static str, p: &Poly) -> Result<(), DesignError> {
    for &c in p.coeffs_asc() {
        error::finite(name, c)?;
    }
    Ok(())
}

/// `num(0)/den(0)` with common factors of the variable `x` removed first:
/// the limit of the rational function at the origin (±inf for a pole there).
fn ratio_at_origin(num: &Poly, den: &Poly) -> f64 {
    if num.is_zero() {
        return 0.0;
    }
    let ln = num.coeffs_asc().iter().take_while(|&&c| c == 0.0).count();
    let ld = den.coeffs_asc().iter().take_while(|&&c| c == 0.0).count();
    let (n0, d0) = (num.coeff(ln), den.coeff(ld));
    match ln.cmp(&ld) {
        core::cmp::Ordering::Greater => 0.0,
        core::cmp::Ordering::Equal => n0 / d0,
        core::cmp::Ordering::Less => f64::INFINITY.copysign(n0 * d0),
    }
}

impl Tf {
    /// `num/den`.
    ///
    /// # Errors
    /// [`DesignError::ZeroPolynomial`] if `den` is zero, [`DesignError::Invalid`]
    /// for a non-finite coefficient.
    pub fn new(num: Poly, den: Poly) -> Result<Self, DesignError> {
        poly_finite("num", &num)?;
        poly_finite("den", &den)?;
        if den.is_zero() {
            return Err(DesignError::ZeroPolynomial { name: "den" });
        }
        Ok(Self { num, den })
    }

    /// From descending coefficients: `Tf::from_desc(&[1.0], &[1.0, 1.0, 0.0])` is `1/(s^2 + s)`.
    ///
    /// # Errors
    /// As [`Tf::new`].
    pub fn from_desc(num: &[f64], den: &[f64]) -> Result<Self, DesignError> {
        Self::new(Poly::from_desc(num), Poly::from_desc(den))
    }

    /// The static gain `k`.
    pub fn gain(k: f64) -> Self {
        Self {
            num: Poly::constant(k),
            den: Poly::constant(1.0),
        }
    }

    /// Continuous PI controller `K_p + K_i/s = (K_p s + K_i)/s`.
    pub fn pi(kp: f64, ki: f64) -> Self {
        Self {
            num: Poly::from_desc(&[kp, ki]),
            den: Poly::x(),
        }
    }

    /// Numerator polynomial in `s`.
    pub fn num(&self) -> &Poly {
        &self.num
    }

    /// Denominator polynomial in `s`.
    pub fn den(&self) -> &Poly {
        &self.den
    }

    /// True if `deg N <= deg D`.
    pub fn is_proper(&self) -> bool {
        self.num.degree().unwrap_or(0) <= self.den.degree().unwrap_or(0)
    }

    /// Value at a complex `s`.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        self.num.eval_complex(s) / self.den.eval_complex(s)
    }

    /// Frequency response `G(j w)`, `w` in rad/s.
    pub fn freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        self.eval(Complex::new(0.0, omega_rad_s))
    }

    /// Series connection `self * other`.
    pub fn series(&self, other: &Tf) -> Tf {
        Tf {
            num: &self.num * &other.num,
            den: &self.den * &other.den,
        }
    }

    /// Parallel connection `self + other`.
    pub fn parallel(&self, other: &Tf) -> Tf {
        Tf {
            num: &(&self.num * &other.den) + &(&other.num * &self.den),
            den: &self.den * &other.den,
        }
    }

    /// Negative feedback `G/(1 + G H)` with `self = G` forward and `h = H` in the return path.
    pub fn feedback(&self, h: &Tf) -> Tf {
        Tf {
            num: &self.num * &h.den,
            den: &(&self.den * &h.den) + &(&self.num * &h.num),
        }
    }

    /// Negative unity feedback `G/(1 + G)`.
    pub fn feedback_unity(&self) -> Tf {
        Tf {
            num: self.num.clone(),
            den: &self.den + &self.num,
        }
    }

    /// Roots of the denominator.
    ///
    /// # Errors
    /// As [`Poly::roots`].
    pub fn poles(&self) -> Result<Vec<Complex<f64>>, DesignError> {
        self.den.roots()
    }

    /// Roots of the numerator (empty for a constant numerator).
    ///
    /// # Errors
    /// As [`Poly::roots`] ([`DesignError::ZeroPolynomial`] for a zero numerator).
    pub fn zeros(&self) -> Result<Vec<Complex<f64>>, DesignError> {
        self.num.roots()
    }

    /// Poles of the unity negative feedback loop around `self`: roots of `D + N`.
    ///
    /// # Errors
    /// As [`Poly::roots`].
    pub fn closed_loop_poles(&self) -> Result<Vec<Complex<f64>>, DesignError> {
        (&self.den + &self.num).roots()
    }

    /// Steady-state gain `lim_{s->0} G(s)`: ±infinity with a pole at the origin, 0 with a zero there.
    pub fn dc_gain(&self) -> f64 {
        ratio_at_origin(&self.num, &self.den)
    }

    /// Controllable canonical realisation.
    ///
    /// # Errors
    /// [`DesignError::Improper`] if `deg N > deg D`.
    pub fn to_state_space(&self) -> Result<StateSpace, DesignError> {
        canonical(&self.num, &self.den)
    }

    /// Exact zero-order-hold discretization at `sample_time_s`.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for a bad sample time, [`DesignError::Improper`]
    /// for an improper transfer function.
    pub fn c2d_zoh(&self, sample_time_s: f64) -> Result<DiscreteSs, DesignError> {
        self.to_state_space()?.c2d_zoh(sample_time_s)
    }

    /// Exact zero-order hold with the computation delay of `timing`
    /// ([`StateSpace::c2d_zoh_delayed`]).
    ///
    /// # Errors
    /// [`DesignError::Improper`] if not proper.
    pub fn c2d_zoh_delayed(&self, timing: Timing) -> Result<DiscreteSs, DesignError> {
        self.to_state_space()?.c2d_zoh_delayed(timing)
    }
}

/// Controllable canonical realisation of a proper `num/den` (the same matrices
/// serve continuous and discrete time).
fn canonical(num: &Poly, den: &Poly) -> Result<StateSpace, DesignError> {
    let nd = den.degree().unwrap_or(0);
    let nn = num.degree().unwrap_or(0);
    if nn > nd {
        return Err(DesignError::Improper {
            name: "self",
            num_degree: nn,
            den_degree: nd,
        });
    }
    let lead = den.leading();
    let d = num.coeff(nd) / lead;
    let a = DMatrix::from_fn(nd, nd, |i, j| {
        if i + 1 == nd {
            -den.coeff(j) / lead
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    let mut b = DVector::zeros(nd);
    if nd > 0 {
        b[nd - 1] = 1.0;
    }
    // Strictly proper part: N/lead - d D/lead.
    let c = RowDVector::from_fn(nd, |_, j| num.coeff(j) / lead - d * den.coeff(j) / lead);
    Ok(StateSpace { a, b, c, d })
}

/// A continuous-time SISO state-space model `x' = A x + B u`, `y = C x + D u`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix `A` (n x n).
    pub a: DMatrix<f64>,
    /// Input vector `B` (n).
    pub b: DVector<f64>,
    /// Output row `C` (n).
    pub c: RowDVector<f64>,
    /// Feed-through `D`.
    pub d: f64,
}

/// `C (zI - A)^{-1} B + D` at a complex point: Gaussian elimination with
/// partial pivoting (the pivot of largest `|re| + |im|`, as nalgebra's LU) on
/// `(zI - A) x = B`.
///
/// Every margin search and check evaluates this thousands of times for
/// matrices of a few states, so up to 16 states it works in an array on the
/// stack sized to the next of 4, 8 or 16 states: no heap, no generic dispatch
/// (about 10x faster than `DMatrix::lu` at n = 5; the two agree to rounding,
/// ~1e-15 relative, checked by `resolvent_matches_nalgebra_lu`). A zero pivot
/// (`z` an eigenvalue of `A`, a pole on the contour) gives an infinite response.
pub(crate) fn resolvent(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &RowDVector<f64>,
    d: f64,
    z: Complex<f64>,
) -> Complex<f64> {
    match a.nrows() {
        0 => Complex::new(d, 0.0),
        1..=4 => resolvent_stack::<4>(a, b, c, d, z),
        5..=8 => resolvent_stack::<8>(a, b, c, d, z),
        9..=16 => resolvent_stack::<16>(a, b, c, d, z),
        _ => resolvent_lu(a, b, c, d, z),
    }
}

/// [`resolvent`] for `1 <= n <= N` states in `N x N` stack arrays.
fn resolvent_stack<const N: usize>(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &RowDVector<f64>,
    d: f64,
    z: Complex<f64>,
) -> Complex<f64> {
    let n = a.nrows();
    let zero = Complex::new(0.0, 0.0);
    let mut m = [[zero; N]; N];
    let mut x = [zero; N];
    for i in 0..n {
        for j in 0..n {
            m[i][j] = Complex::new(-a[(i, j)], 0.0);
        }
        m[i][i] += z;
        x[i] = Complex::new(b[i], 0.0);
    }
    let norm1 = |v: Complex<f64>| v.re.abs() + v.im.abs();
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if norm1(m[i][k]) > norm1(m[p][k]) {
                p = i;
            }
        }
        if norm1(m[p][k]) == 0.0 {
            return Complex::new(f64::INFINITY, 0.0);
        }
        if p != k {
            m.swap(p, k);
            x.swap(p, k);
        }
        let inv = Complex::new(1.0, 0.0) / m[k][k];
        let (pivot, xk) = (m[k], x[k]);
        for i in k + 1..n {
            let f = m[i][k] * inv;
            if f == zero {
                continue;
            }
            for (mij, &mkj) in m[i][k + 1..n].iter_mut().zip(&pivot[k + 1..n]) {
                *mij -= f * mkj;
            }
            x[i] -= f * xk;
        }
    }
    for k in (0..n).rev() {
        let mut v = x[k];
        for j in k + 1..n {
            v -= m[k][j] * x[j];
        }
        x[k] = v / m[k][k];
    }
    x[..n]
        .iter()
        .zip(c.iter())
        .fold(Complex::new(d, 0.0), |acc, (xi, &ci)| acc + xi * ci)
}

/// [`resolvent`] by nalgebra's LU (any size).
fn resolvent_lu(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &RowDVector<f64>,
    d: f64,
    z: Complex<f64>,
) -> Complex<f64> {
    let n = a.nrows();
    let m = DMatrix::from_fn(n, n, |i, j| {
        let v = Complex::new(-a[(i, j)], 0.0);
        if i == j { v + z } else { v }
    });
    let rhs = DVector::from_fn(n, |i, _| Complex::new(b[i], 0.0));
    match m.lu().solve(&rhs) {
        Some(x) => x
            .iter()
            .zip(c.iter())
            .fold(Complex::new(d, 0.0), |acc, (xi, &ci)| acc + xi * ci),
        // z is an eigenvalue of A: a pole on the evaluation contour.
        None => Complex::new(f64::INFINITY, 0.0),
    }
}

impl StateSpace {
    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// Frequency response `C (j w I - A)^{-1} B + D`, `w` in rad/s.
    pub fn freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        resolvent(
            &self.a,
            &self.b,
            &self.c,
            self.d,
            Complex::new(0.0, omega_rad_s),
        )
    }

    /// Exact zero-order-hold discretization at `sample_time_s` (augmented matrix exponential).
    ///
    /// # Errors
    /// [`DesignError::Invalid`] if the sample time is not a positive finite number.
    pub fn c2d_zoh(&self, sample_time_s: f64) -> Result<DiscreteSs, DesignError> {
        let t = error::positive("sample_time_s", sample_time_s)?;
        let n = self.order();
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * t));
        m.view_mut((0, n), (n, 1)).copy_from(&(&self.b * t));
        let e = m.exp();
        Ok(DiscreteSs {
            ad: e.view((0, 0), (n, n)).into_owned(),
            bd: e.view((0, n), (n, 1)).column(0).into_owned(),
            c: self.c.clone(),
            d: self.d,
            sample_time_s: t,
        })
    }

    /// The system driven through the first-order lag `w/(s + w)` of its input:
    /// states `[x; x_c]`, `x' = A x + B x_c`, `x_c' = w (u - x_c)`, `y = C x + D x_c`.
    pub fn with_input_lag(&self, w: f64) -> StateSpace {
        let n = self.order();
        let mut a = DMatrix::zeros(n + 1, n + 1);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a);
        a.view_mut((0, n), (n, 1)).copy_from(&self.b);
        a[(n, n)] = -w;
        let mut b = DVector::zeros(n + 1);
        b[n] = w;
        let mut c = RowDVector::zeros(n + 1);
        c.columns_mut(0, n).copy_from(&self.c);
        c[n] = self.d;
        StateSpace { a, b, c, d: 0.0 }
    }

    /// `(e^{A tau}, int_0^tau e^{A t} dt B)` from one augmented exponential
    /// (`tau = 0` gives `(I, 0)`).
    fn hold_over(&self, tau: f64) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.order();
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * tau));
        m.view_mut((0, n), (n, 1)).copy_from(&(&self.b * tau));
        let e = m.exp();
        (
            e.view((0, 0), (n, n)).into_owned(),
            e.view((0, n), (n, 1)).column(0).into_owned(),
        )
    }

    /// Exact zero-order hold with a computation delay `d` (module docs): states
    /// `[x; u[k-1]]`, `x[k+1] = Phi x + Gamma_1 u[k-1] + Gamma_0 u[k]`,
    /// `u[k-1]` advanced by `u[k]`; the output at `t_k` is `C x + D u[k-1]`
    /// (the previous input is still applied at the sample instant). `d = 0`
    /// returns [`StateSpace::c2d_zoh`] (no extra state).
    ///
    /// # Errors
    /// Never for a valid [`Timing`] (kept fallible like [`StateSpace::c2d_zoh`]).
    pub fn c2d_zoh_delayed(&self, timing: Timing) -> Result<DiscreteSs, DesignError> {
        if let Some(w) = timing.current_loop_rate_per_s() {
            return self.with_input_lag(w).c2d_zoh_delayed(Timing {
                current_loop_bandwidth_hz: None,
                ..timing
            });
        }
        let (t, d) = (timing.sample_time_s, timing.computation_delay_s);
        if d == 0.0 {
            return self.c2d_zoh(t);
        }
        let n = self.order();
        let (e_late, gamma_0) = self.hold_over(t - d);
        let (e_early, gamma_early) = self.hold_over(d);
        let mut ad = DMatrix::zeros(n + 1, n + 1);
        ad.view_mut((0, 0), (n, n)).copy_from(&(&e_late * &e_early));
        ad.view_mut((0, n), (n, 1))
            .copy_from(&(&e_late * &gamma_early));
        let mut bd = DVector::zeros(n + 1);
        bd.rows_mut(0, n).copy_from(&gamma_0);
        bd[n] = 1.0;
        let mut c = RowDVector::zeros(n + 1);
        c.columns_mut(0, n).copy_from(&self.c);
        c[n] = self.d;
        Ok(DiscreteSs {
            ad,
            bd,
            c,
            d: 0.0,
            sample_time_s: t,
        })
    }
}

/// Characteristic polynomial `det(x I - M)` from the eigenvalues.
fn char_poly(m: &DMatrix<f64>) -> Poly {
    let eig: Vec<_> = m.complex_eigenvalues().iter().copied().collect();
    Poly::from_roots(&eig)
}

/// A discrete-time SISO state-space model `x[k+1] = A_d x[k] + B_d u[k]`, `y = C x + D u`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteSs {
    /// State matrix `A_d`.
    pub ad: DMatrix<f64>,
    /// Input vector `B_d`.
    pub bd: DVector<f64>,
    /// Output row `C`.
    pub c: RowDVector<f64>,
    /// Feed-through `D`.
    pub d: f64,
    /// Sample time `T`, s.
    pub sample_time_s: f64,
}

impl DiscreteSs {
    /// Frequency response on the unit circle, `z = e^{j w T}`, `w` in rad/s.
    pub fn freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        let z = Complex::from_polar(1.0, omega_rad_s * self.sample_time_s);
        resolvent(&self.ad, &self.bd, &self.c, self.d, z)
    }

    /// Series connection: `self` first, then `next` (`y = next(self(u))`).
    ///
    /// # Errors
    /// [`DesignError::SampleTimeMismatch`] if the sample times differ.
    pub fn series(&self, next: &DiscreteSs) -> Result<DiscreteSs, DesignError> {
        if self.sample_time_s != next.sample_time_s {
            return Err(DesignError::SampleTimeMismatch {
                left_s: self.sample_time_s,
                right_s: next.sample_time_s,
            });
        }
        let (n1, n2) = (self.ad.nrows(), next.ad.nrows());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.ad);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&next.ad);
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(&next.bd * &self.c));
        let mut b = DVector::zeros(n1 + n2);
        b.rows_mut(0, n1).copy_from(&self.bd);
        b.rows_mut(n1, n2).copy_from(&(&next.bd * self.d));
        let mut c = RowDVector::zeros(n1 + n2);
        c.columns_mut(0, n1).copy_from(&(&self.c * next.d));
        c.columns_mut(n1, n2).copy_from(&next.c);
        Ok(DiscreteSs {
            ad: a,
            bd: b,
            c,
            d: self.d * next.d,
            sample_time_s: self.sample_time_s,
        })
    }

    /// Poles of the unity negative feedback loop `u = r - y` around `self`:
    /// eigenvalues of `A_d - B_d C / (1 + D)`.
    ///
    /// # Errors
    /// [`DesignError::Infeasible`] if `1 + D = 0` (an algebraic loop without solution).
    pub fn closed_loop_poles(&self) -> Result<Vec<Complex<f64>>, DesignError> {
        let den = 1.0 + self.d;
        if den == 0.0 {
            return Err(DesignError::Infeasible {
                name: "d",
                value: self.d,
                reason: "1 + D = 0: the unity feedback loop is not well posed",
            });
        }
        let acl = &self.ad - &self.bd * &self.c / den;
        Ok(acl.complex_eigenvalues().iter().copied().collect())
    }

    /// True if the unity negative feedback loop around `self` has every pole
    /// strictly inside the unit circle.
    ///
    /// # Errors
    /// As [`DiscreteSs::closed_loop_poles`].
    pub fn closed_loop_is_stable(&self) -> Result<bool, DesignError> {
        Ok(self.closed_loop_poles()?.iter().all(|p| p.norm() < 1.0))
    }

    /// Transfer function in `z`: `D(z) = det(zI - A_d)`, and
    /// `N(z) = det(zI - A_d + B_d C) - D(z) + d D(z)` (the SISO determinant identity).
    /// Ill-conditioned at fast sampling (see the module docs).
    pub fn to_tf(&self) -> DiscreteTf {
        let den = char_poly(&self.ad);
        let closed = &self.ad - &self.bd * &self.c;
        let num = &(&char_poly(&closed) - &den) + &den.scale(self.d);
        DiscreteTf {
            num,
            den,
            sample_time_s: self.sample_time_s,
        }
    }
}

/// A discrete-time transfer function `N(z)/D(z)` at sample time `T`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DiscreteTf {
    num: Poly,
    den: Poly,
    sample_time_s: f64,
}

impl DiscreteTf {
    /// `num/den` at `sample_time_s`.
    ///
    /// # Errors
    /// [`DesignError::ZeroPolynomial`] if `den` is zero, [`DesignError::Invalid`]
    /// for a non-finite coefficient, [`DesignError::Invalid`] for a bad sample time.
    pub fn new(num: Poly, den: Poly, sample_time_s: f64) -> Result<Self, DesignError> {
        poly_finite("num", &num)?;
        poly_finite("den", &den)?;
        if den.is_zero() {
            return Err(DesignError::ZeroPolynomial { name: "den" });
        }
        let sample_time_s = error::positive("sample_time_s", sample_time_s)?;
        Ok(Self {
            num,
            den,
            sample_time_s,
        })
    }

    /// Forward-Euler PI `K_p + K_i T/(z - 1) = (K_p z + K_i T - K_p)/(z - 1)`.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for non-finite gains, [`DesignError::Invalid`]
    /// for a bad sample time.
    pub fn pi_forward_euler(kp: f64, ki: f64, sample_time_s: f64) -> Result<Self, DesignError> {
        error::finite("kp", kp)?;
        error::finite("ki", ki)?;
        let t = error::positive("sample_time_s", sample_time_s)?;
        Self::new(
            Poly::from_desc(&[kp, ki * t - kp]),
            Poly::from_desc(&[1.0, -1.0]),
            t,
        )
    }

    /// The delay `z^{-n}` (`n` whole samples; a delay within the sample is
    /// [`StateSpace::c2d_zoh_delayed`]).
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for a bad sample time.
    pub fn delay(samples: usize, sample_time_s: f64) -> Result<Self, DesignError> {
        Self::new(
            Poly::constant(1.0),
            Poly::constant(1.0).shift(samples),
            sample_time_s,
        )
    }

    /// Controllable canonical state-space realisation.
    ///
    /// # Errors
    /// [`DesignError::Improper`] if `deg N > deg D` (non-causal).
    pub fn to_state_space(&self) -> Result<DiscreteSs, DesignError> {
        let ss = canonical(&self.num, &self.den)?;
        Ok(DiscreteSs {
            ad: ss.a,
            bd: ss.b,
            c: ss.c,
            d: ss.d,
            sample_time_s: self.sample_time_s,
        })
    }

    /// Numerator polynomial in `z`.
    pub fn num(&self) -> &Poly {
        &self.num
    }

    /// Denominator polynomial in `z`.
    pub fn den(&self) -> &Poly {
        &self.den
    }

    /// Sample time `T`, s.
    pub fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }

    /// Value at a complex `z`.
    pub fn eval(&self, z: Complex<f64>) -> Complex<f64> {
        self.num.eval_complex(z) / self.den.eval_complex(z)
    }

    /// Frequency response at `z = e^{j w T}`, `w` in rad/s.
    pub fn freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        self.eval(Complex::from_polar(1.0, omega_rad_s * self.sample_time_s))
    }

    fn same_rate(&self, other: &Self) -> Result<(), DesignError> {
        if self.sample_time_s == other.sample_time_s {
            Ok(())
        } else {
            Err(DesignError::SampleTimeMismatch {
                left_s: self.sample_time_s,
                right_s: other.sample_time_s,
            })
        }
    }

    /// Series connection `self * other`.
    ///
    /// # Errors
    /// [`DesignError::SampleTimeMismatch`] if the sample times differ.
    pub fn series(&self, other: &Self) -> Result<Self, DesignError> {
        self.same_rate(other)?;
        Ok(Self {
            num: &self.num * &other.num,
            den: &self.den * &other.den,
            sample_time_s: self.sample_time_s,
        })
    }

    /// Parallel connection `self + other`.
    ///
    /// # Errors
    /// [`DesignError::SampleTimeMismatch`] if the sample times differ.
    pub fn parallel(&self, other: &Self) -> Result<Self, DesignError> {
        self.same_rate(other)?;
        Ok(Self {
            num: &(&self.num * &other.den) + &(&other.num * &self.den),
            den: &self.den * &other.den,
            sample_time_s: self.sample_time_s,
        })
    }

    /// Negative feedback `G/(1 + G H)`.
    ///
    /// # Errors
    /// [`DesignError::SampleTimeMismatch`] if the sample times differ.
    pub fn feedback(&self, h: &Self) -> Result<Self, DesignError> {
        self.same_rate(h)?;
        Ok(Self {
            num: &self.num * &h.den,
            den: &(&self.den * &h.den) + &(&self.num * &h.num),
            sample_time_s: self.sample_time_s,
        })
    }

    /// Negative unity feedback `G/(1 + G)`.
    pub fn feedback_unity(&self) -> Self {
        Self {
            num: self.num.clone(),
            den: &self.den + &self.num,
            sample_time_s: self.sample_time_s,
        }
    }

    /// Roots of the denominator.
    ///
    /// # Errors
    /// As [`Poly::roots`].
    pub fn poles(&self) -> Result<Vec<Complex<f64>>, DesignError> {
        self.den.roots()
    }

    /// Poles of the unity negative feedback loop around `self`: roots of `D + N`.
    ///
    /// # Errors
    /// As [`Poly::roots`].
    pub fn closed_loop_poles(&self) -> Result<Vec<Complex<f64>>, DesignError> {
        (&self.den + &self.num).roots()
    }

    /// True if every pole is strictly inside the unit circle.
    ///
    /// # Errors
    /// As [`Poly::roots`].
    pub fn is_stable(&self) -> Result<bool, DesignError> {
        Ok(self.poles()?.iter().all(|p| p.norm() < 1.0))
    }

    /// Steady-state gain `lim_{z->1} G(z)` (±infinity with a pole at `z = 1`).
    pub fn dc_gain(&self) -> f64 {
        // Substitute z = 1 + x and take the limit at x = 0.
        let shift = |p: &Poly| {
            let x1 = Poly::from_desc(&[1.0, 1.0]);
            p.coeffs_asc()
                .iter()
                .rev()
                .fold(Poly::from_asc(&[]), |acc, &c| {
                    &(&acc * &x1) + &Poly::constant(c)
                })
        };
        ratio_at_origin(&shift(&self.num), &shift(&self.den))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::assert_close;

    #[test]
    fn interconnections_and_evaluation() {
        let g = Tf::from_desc(&[1.0], &[1.0, 1.0]).unwrap(); // 1/(s+1)
        let h = Tf::from_desc(&[2.0], &[1.0, 3.0]).unwrap(); // 2/(s+3)
        let s = g.series(&h);
        assert_eq!(s.den().coeffs_desc(), vec![1.0, 4.0, 3.0]);
        let p = g.parallel(&h); // (s + 3 + 2 s + 2)/((s+1)(s+3))
        assert_eq!(p.num().coeffs_desc(), vec![3.0, 5.0]);
        let f = g.feedback(&h); // (s+3)/((s+1)(s+3) + 2)
        assert_eq!(f.den().coeffs_desc(), vec![1.0, 4.0, 5.0]);
        assert_close("dc of feedback", f.dc_gain(), 3.0 / 5.0, 0.0, 1e-15);
        let u = g.feedback_unity(); // 1/(s+2)
        assert_eq!(u.den().coeffs_desc(), vec![1.0, 2.0]);
        let v = g.freq_response(1.0); // 1/(1+j) = (1-j)/2
        assert_close("Re", v.re, 0.5, 1e-15, 0.0);
        assert_close("Im", v.im, -0.5, 1e-15, 0.0);
        let integ = Tf::from_desc(&[1.0], &[1.0, 0.0]).unwrap();
        assert_eq!(integ.dc_gain(), f64::INFINITY);
        assert_eq!(
            Tf::from_desc(&[1.0, 0.0], &[1.0, 1.0]).unwrap().dc_gain(),
            0.0
        );
        let cl = Tf::from_desc(&[2.0], &[1.0, 3.0, 0.0]).unwrap();
        let mut poles = cl.closed_loop_poles().unwrap(); // s^2 + 3 s + 2
        poles.sort_by(|a, b| a.re.total_cmp(&b.re));
        assert_close("pole 1", poles[0].re, -2.0, 1e-12, 0.0);
        assert_close("pole 2", poles[1].re, -1.0, 1e-12, 0.0);
    }

    #[test]
    fn state_space_reproduces_tf() {
        let g = Tf::from_desc(&[2.0, 1.0, 5.0], &[3.0, 1.0, 4.0, 2.0]).unwrap();
        let ss = g.to_state_space().unwrap();
        for w in [0.01, 0.3, 1.0, 7.0, 100.0] {
            let (a, b) = (g.freq_response(w), ss.freq_response(w));
            assert!((a - b).norm() <= 1e-12 * a.norm(), "w = {w}: {a} vs {b}");
        }
        let biproper = Tf::from_desc(&[2.0, 1.0], &[1.0, 3.0]).unwrap();
        assert_close("D", biproper.to_state_space().unwrap().d, 2.0, 0.0, 1e-15);
        assert!(matches!(
            Tf::from_desc(&[1.0, 0.0, 0.0], &[1.0, 1.0])
                .unwrap()
                .to_state_space(),
            Err(DesignError::Improper { .. })
        ));
    }

    /// ZOH of 1/(s + a) is `(1 - e^{-aT})/a / (z - e^{-aT})`.
    #[test]
    fn zoh_first_order_exact() {
        let (a, t) = (3.0, 0.1);
        let d = Tf::from_desc(&[1.0], &[1.0, a])
            .unwrap()
            .c2d_zoh(t)
            .unwrap()
            .to_tf();
        let p = (-a * t).exp();
        let lead = d.den().leading();
        assert_close("pole", -d.den().coeff(0) / lead, p, 0.0, 1e-14);
        assert_close("gain", d.num().coeff(0) / lead, (1.0 - p) / a, 0.0, 1e-13);
        assert_close("dc", d.dc_gain(), 1.0 / a, 0.0, 1e-12);
    }

    /// ZOH of the double integrator 1/s^2 is `T^2 (z + 1) / (2 (z - 1)^2)`.
    #[test]
    fn zoh_double_integrator_exact() {
        let t = 0.05;
        let dss = Tf::from_desc(&[1.0], &[1.0, 0.0, 0.0])
            .unwrap()
            .c2d_zoh(t)
            .unwrap();
        let d = dss.to_tf();
        let lead = d.den().leading();
        let den: Vec<f64> = d.den().coeffs_desc().iter().map(|c| c / lead).collect();
        let num: Vec<f64> = d.num().coeffs_desc().iter().map(|c| c / lead).collect();
        assert_close("den z^1", den[1], -2.0, 1e-12, 0.0);
        assert_close("den z^0", den[2], 1.0, 1e-12, 0.0);
        assert_close("num z^1", num[num.len() - 2], t * t / 2.0, 1e-14, 1e-9);
        assert_close("num z^0", num[num.len() - 1], t * t / 2.0, 1e-14, 1e-9);
        // The state-space response agrees with the exact formula on the unit circle.
        let exact = |w: f64| {
            let z = Complex::from_polar(1.0, w * t);
            (z + 1.0) * (t * t / 2.0) / ((z - 1.0) * (z - 1.0))
        };
        for w in [0.1, 1.0, 10.0, 60.0] {
            let (a, b) = (dss.freq_response(w), exact(w));
            assert!((a - b).norm() <= 1e-10 * b.norm(), "w = {w}: {a} vs {b}");
        }
    }

    /// The delayed hold of `a/(s + a)` against its closed form: over one
    /// sample, `u_prev` for `d` then `u` for `T - d`, so
    /// `x(T) = e^{-aT} x0 + (e^{-a(T-d)} - e^{-aT}) u_prev + (1 - e^{-a(T-d)}) u`;
    /// and of `1/s^2` (position and rate of a unit mass): `Gamma_0 = [(T-d)^2/2, T-d]`,
    /// `Gamma_1 = [d^2/2 + d (T-d), d]`. `d = 0` and `d = T` reduce to the ZOH
    /// and to the ZOH times `z^-1` (frequency responses).
    #[test]
    fn zoh_with_fractional_delay_exact() {
        let (a, t) = (30.0, 1e-2);
        let g = Tf::from_desc(&[a], &[1.0, a]).unwrap();
        for d in [0.25 * t, 0.5 * t, 0.9 * t, t] {
            let s = g.c2d_zoh_delayed(Timing::new(t, d).unwrap()).unwrap();
            assert_eq!(s.ad.nrows(), 2);
            let x = s.ad[(0, 0)];
            let (u_prev, u) = (s.ad[(0, 1)] * s.c[0], s.bd[0] * s.c[0]);
            assert_close("Phi", x, (-a * t).exp(), 1e-14, 0.0);
            let late = (-a * (t - d)).exp();
            assert_close("Gamma_1", u_prev, late - (-a * t).exp(), 1e-13, 1e-16);
            assert_close("Gamma_0", u, 1.0 - late, 1e-13, 1e-16);
        }
        let mass = Tf::from_desc(&[1.0], &[1.0, 0.0, 0.0])
            .unwrap()
            .to_state_space()
            .unwrap();
        let d = 0.3 * t;
        let s = mass.c2d_zoh_delayed(Timing::new(t, d).unwrap()).unwrap();
        // Map the canonical states to (position, rate) through C and C A.
        let to_pos = |v: &DVector<f64>| (&mass.c * v.rows(0, 2))[0];
        let to_rate = |v: &DVector<f64>| (&mass.c * &mass.a * v.rows(0, 2))[0];
        let g0 = s.bd.clone();
        let g1 = s.ad.column(2).into_owned();
        assert_close(
            "Gamma_0 pos",
            to_pos(&g0),
            (t - d).powi(2) / 2.0,
            1e-13,
            0.0,
        );
        assert_close("Gamma_0 rate", to_rate(&g0), t - d, 1e-13, 0.0);
        assert_close(
            "Gamma_1 pos",
            to_pos(&g1),
            d * d / 2.0 + d * (t - d),
            1e-13,
            0.0,
        );
        assert_close("Gamma_1 rate", to_rate(&g1), d, 1e-13, 0.0);
        // The two ends.
        let plain = g.c2d_zoh(t).unwrap();
        let at_0 = g.c2d_zoh_delayed(Timing::new(t, 0.0).unwrap()).unwrap();
        assert_eq!(at_0, plain);
        let at_t = g.c2d_zoh_delayed(Timing::one_sample(t).unwrap()).unwrap();
        let z1 = DiscreteTf::delay(1, t).unwrap();
        for w in [0.1, 3.0, 100.0, 300.0] {
            let want = plain.freq_response(w) * z1.freq_response(w);
            let got = at_t.freq_response(w);
            assert_close("d = T", (got - want).norm(), 0.0, 1e-14, 0.0);
        }
        assert!(Timing::new(t, 1.01 * t).is_err());
        assert!(Timing::new(t, -1e-9).is_err());
    }

    /// The current loop in series: a unit step of the command into
    /// `w/(s + w) x 1/s` from rest, applied `d` after the sample at `t = 0`, has
    /// the closed form `y(t) = tau - (1 - e^{-w tau})/w` with `tau = t - d` (0
    /// before). The discrete state space of the delayed hold with the lag,
    /// stepped with `u[k] = 1`, must give it at every sample.
    #[test]
    fn zoh_with_the_current_loop_exact() {
        let t = 1e-3;
        let integrator = Tf::from_desc(&[1.0], &[1.0, 0.0]).unwrap();
        for (f_c, d) in [(100.0, 0.0), (500.0, 0.3 * t), (3000.0, t)] {
            let w = core::f64::consts::TAU * f_c;
            let tm = Timing::new(t, d)
                .unwrap()
                .with_current_loop(Some(f_c))
                .unwrap();
            let s = integrator.c2d_zoh_delayed(tm).unwrap();
            let n = s.ad.nrows();
            assert_eq!(n, if d == 0.0 { 2 } else { 3 });
            let mut x = DVector::zeros(n);
            for k in 0..50 {
                let tau = (k as f64 * t - d).max(0.0);
                let want = tau + (-w * tau).exp_m1() / w;
                let got = (&s.c * &x)[0];
                assert_close("lagged ramp", got, want, 1e-11, 1e-15);
                x = &s.ad * &x + &s.bd;
            }
        }
        assert!(
            Timing::new(t, 0.0)
                .unwrap()
                .with_current_loop(Some(0.0))
                .is_err()
        );
    }

    #[test]
    fn discrete_pi_and_delay() {
        let t = 1e-3;
        let c = DiscreteTf::pi_forward_euler(2.0, 50.0, t).unwrap();
        // u[k] = u[k-1] + kp e[k] + (ki T - kp) e[k-1]; at z = e^{jwT} -> kp + ki T/(z - 1)
        let w = 10.0;
        let z = Complex::from_polar(1.0, w * t);
        let expected = Complex::new(2.0, 0.0) + (50.0 * t) / (z - 1.0);
        assert!((c.freq_response(w) - expected).norm() < 1e-12);
        let d = DiscreteTf::delay(1, t).unwrap();
        let v = d.freq_response(w);
        assert_close("|z^-1|", v.norm(), 1.0, 1e-15, 0.0);
        assert_close("arg z^-1", v.arg(), -w * t, 1e-15, 0.0);
        assert_eq!(c.dc_gain(), f64::INFINITY);
        let g = DiscreteTf::new(Poly::constant(0.5), Poly::from_desc(&[1.0, -0.5]), t).unwrap();
        assert!(g.is_stable().unwrap());
        assert_close("dc", g.dc_gain(), 1.0, 0.0, 1e-15);
        assert!(matches!(
            g.series(&DiscreteTf::delay(1, 2e-3).unwrap()),
            Err(DesignError::SampleTimeMismatch { .. })
        ));
        let cl = g.series(&c).unwrap().feedback_unity();
        assert_eq!(cl.den().degree(), Some(2));
    }

    /// The state-space series connection and feedback agree with polynomial arithmetic.
    #[test]
    fn discrete_state_space_interconnection() {
        let t = 1e-2;
        let plant = Tf::from_desc(&[4.0], &[1.0, 2.0, 0.0])
            .unwrap()
            .c2d_zoh(t)
            .unwrap();
        let pi = DiscreteTf::pi_forward_euler(3.0, 2.0, t).unwrap();
        let delay = DiscreteTf::delay(1, t).unwrap();
        let ss = pi
            .to_state_space()
            .unwrap()
            .series(&delay.to_state_space().unwrap())
            .unwrap()
            .series(&plant)
            .unwrap();
        let tf = pi.series(&delay).unwrap().series(&plant.to_tf()).unwrap();
        for w in [0.1, 1.0, 30.0, 200.0] {
            let (a, b) = (ss.freq_response(w), tf.freq_response(w));
            // The TF-in-z path loses digits near z = 1 (module docs); 1e-6 is its accuracy here.
            assert!((a - b).norm() <= 1e-6 * b.norm(), "w = {w}: {a} vs {b}");
        }
        let mut p_ss: Vec<f64> = ss
            .closed_loop_poles()
            .unwrap()
            .iter()
            .map(|p| p.norm())
            .collect();
        let mut p_tf: Vec<f64> = tf
            .closed_loop_poles()
            .unwrap()
            .iter()
            .map(|p| p.norm())
            .collect();
        p_ss.sort_by(f64::total_cmp);
        p_tf.sort_by(f64::total_cmp);
        assert_eq!(p_ss.len(), p_tf.len());
        for (a, b) in p_ss.iter().zip(&p_tf) {
            assert_close("|pole|", *a, *b, 1e-7, 0.0);
        }
        assert!(ss.closed_loop_is_stable().unwrap());
    }

    /// The stack solve of [`resolvent`] against nalgebra's LU (an independent
    /// implementation) on dense pseudo-random systems of 1 to 18 states, and
    /// against the closed form `c b/(z - a) + d` of one state; a pole on the
    /// contour gives an infinite response.
    #[test]
    fn resolvent_matches_nalgebra_lu() {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for n in 1..=18 {
            let a = DMatrix::from_fn(n, n, |_, _| next());
            let b = DVector::from_fn(n, |_, _| next());
            let c = RowDVector::from_fn(n, |_, _| next());
            for w in [1e-3, 0.3, 1.0, 3.0] {
                let z = Complex::from_polar(1.0 + 0.1 * next(), w);
                let (fast, lu) = (
                    resolvent(&a, &b, &c, 0.5, z),
                    resolvent_lu(&a, &b, &c, 0.5, z),
                );
                assert!(
                    (fast - lu).norm() <= 1e-11 * lu.norm().max(1.0),
                    "n = {n}: {fast} vs {lu}"
                );
            }
        }
        let one = |v: f64| DMatrix::from_element(1, 1, v);
        let z = Complex::new(0.3, 0.8);
        let want = 2.0 * 3.0 / (z - 0.9) + 0.25;
        let got = resolvent(
            &one(0.9),
            &DVector::from_element(1, 2.0),
            &RowDVector::from_element(1, 3.0),
            0.25,
            z,
        );
        assert!((got - want).norm() < 1e-15 * want.norm(), "{got} vs {want}");
        let pole = resolvent(
            &one(0.9),
            &DVector::from_element(1, 2.0),
            &RowDVector::from_element(1, 3.0),
            0.0,
            Complex::new(0.9, 0.0),
        );
        assert!(pole.re.is_infinite(), "{pole}");
    }
}
