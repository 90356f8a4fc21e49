//! The paper's design formulas (IFAC 2001, "Inertial stabilization controller
//! for a 2 DOF platform"), with the unit corrections of `NOTES.md`.
//!
//! Units: the control `u` is the amplifier command in volts; the torque at the
//! axis is `R K_tau u` (gear ratio `R`, amplifier-motor constant `K_tau` in
//! N m/V). Hence every plant gain below carries `R K_tau` (`NOTES.md`: the paper's
//! `K = K_tau/J` is read `K = R K_tau/J`), friction torques (N m, at the axis)
//! convert to volts through `R K_tau`, and gains are in volts per radian
//! (`K_p`), volts per radian-second (`K_d`), volts per (radian/second) for the
//! velocity loops. Angles in rad, rates in rad/s, inertias in kg m^2.
//!
//! | eq. | function | what |
//! |---|---|---|
//! | (6) | [`position_plant`] | `K = R K_tau / J_max`, `a = F_v,min / J_max` |
//! | (7), (8) | [`steady_state_error_rad`], [`kp_for_error_bound`], [`kp_for_rise_time`], [`position_kp`] | `e_ss = F_c / (R K_tau K_p)`; rise time of the critically damped (7) |
//! | (9) | [`kd_critical`], [`design_position_pd`] | `K_d = (2 sqrt(K K_p) - a)/K` |
//! | (12), (13) | [`inner_pi`] | PI poles of `K/(tau s + 1)` at `s^2 + 2 delta w_o s + w_o^2` |
//! | (14) | [`GyroLoop`] | Routh-Hurwitz boundary `K_i,max(K_p)` of PI around `K/(s+a)` and the gyro (4) |
//! | (14), sampled | [`SampledGyroLoop`] | the same loop with ZOH, forward-Euler PI and the computation delay ([`Timing`]) |
//! | (11) | [`hunting_estimate`], [`kp_for_hunting_amplitude`], [`ki_for_hunting_period`] | stiction limit cycle of the fine PID |

use nalgebra::Complex;

use crate::error::{self, DesignError};
use crate::poly::Poly;
use crate::tf::{DiscreteSs, DiscreteTf, Tf, Timing};

/// The linear position plant (6), `G_p(s) = K / (s (s + a))`, from volts to radians.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PositionPlant {
    /// `K = R K_tau / J_max`, rad/(V s^2).
    pub k: f64,
    /// `a = F_v,min / J_max`, 1/s.
    pub a: f64,
}

impl PositionPlant {
    /// `K / (s (s + a))` as a transfer function.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] if a field is not finite.
    pub fn tf(&self) -> Result<Tf, DesignError> {
        Tf::new(Poly::constant(self.k), Poly::from_desc(&[1.0, self.a, 0.0]))
    }
}

/// Eq. (6): `K = R K_tau / J_max`, `a = F_v,min / J_max`.
///
/// The design uses the largest inertia (slowest plant) and the smallest
/// viscous coefficient (least damping) over the axis's operating range.
///
/// # Errors
/// [`DesignError::Invalid`] for `gear_ratio`, `k_tau_nm_per_v` or `j_max_kg_m2`
/// not > 0; [`DesignError::Invalid`] for a negative `f_v_min_nm_s_per_rad`.
pub fn position_plant(
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    j_max_kg_m2: f64,
    f_v_min_nm_s_per_rad: f64,
) -> Result<PositionPlant, DesignError> {
    let r = error::positive("gear_ratio", gear_ratio)?;
    let kt = error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let j = error::positive("j_max_kg_m2", j_max_kg_m2)?;
    let fv = error::non_negative("f_v_min_nm_s_per_rad", f_v_min_nm_s_per_rad)?;
    Ok(PositionPlant {
        k: r * kt / j,
        a: fv / j,
    })
}

/// Eq. (8): steady-state position error `e_ss = F_c / (R K_tau K_p)`, rad, of
/// the PD (5) against Coulomb friction `F_c` (N m at the axis).
///
/// # Errors
/// [`DesignError::Invalid`] for `f_c_nm < 0`; [`DesignError::Invalid`] for the others.
pub fn steady_state_error_rad(
    f_c_nm: f64,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    kp_v_per_rad: f64,
) -> Result<f64, DesignError> {
    let fc = error::non_negative("f_c_nm", f_c_nm)?;
    let r = error::positive("gear_ratio", gear_ratio)?;
    let kt = error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let kp = error::positive("kp_v_per_rad", kp_v_per_rad)?;
    Ok(fc / (r * kt * kp))
}

/// Inverse of (8): the smallest `K_p` (V/rad) with `e_ss <= e_max_rad`.
/// Use the larger of the two directions' Coulomb torques for `f_c_nm`.
///
/// # Errors
/// [`DesignError::Invalid`] for `f_c_nm < 0`; [`DesignError::Invalid`] for the others.
pub fn kp_for_error_bound(
    f_c_nm: f64,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    e_max_rad: f64,
) -> Result<f64, DesignError> {
    let fc = error::non_negative("f_c_nm", f_c_nm)?;
    let r = error::positive("gear_ratio", gear_ratio)?;
    let kt = error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let e = error::positive("e_max_rad", e_max_rad)?;
    Ok(fc / (r * kt * e))
}

/// 10-90 % rise time of a critically damped second-order step response, in
/// units of `1/w_n`: `y(t) = 1 - (1 + w_n t) e^{-w_n t}` reaches 0.1 at
/// `w_n t = 0.53181` and 0.9 at `w_n t = 3.88972`.
pub const CRITICAL_RISE_TIME_10_90: f64 = 3.357_908_561_477_817;

/// `K_p` (V/rad) giving the critically damped closed loop (7) a 10-90 % rise
/// time of `rise_time_s`: `w_n = sqrt(K K_p) = 3.3579/t_r`, so `K_p = (3.3579/t_r)^2 / K`.
///
/// # Errors
/// [`DesignError::Invalid`] for `k` or `rise_time_s` not > 0.
pub fn kp_for_rise_time(k: f64, rise_time_s: f64) -> Result<f64, DesignError> {
    let k = error::positive("k", k)?;
    let tr = error::positive("rise_time_s", rise_time_s)?;
    let wn = CRITICAL_RISE_TIME_10_90 / tr;
    Ok(wn * wn / k)
}

/// The position `K_p`: the more restrictive (larger) of [`kp_for_error_bound`]
/// and [`kp_for_rise_time`], as the paper says after (8).
///
/// # Errors
/// As the two functions it combines.
pub fn position_kp(
    plant: &PositionPlant,
    f_c_nm: f64,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    e_max_rad: f64,
    rise_time_s: f64,
) -> Result<f64, DesignError> {
    Ok(
        kp_for_error_bound(f_c_nm, gear_ratio, k_tau_nm_per_v, e_max_rad)?
            .max(kp_for_rise_time(plant.k, rise_time_s)?),
    )
}

/// Eq. (9): `K_d = (2 sqrt(K K_p) - a) / K` (V s/rad) makes (7)
/// `s^2 + (a + K K_d) s + K K_p` critically damped (double pole at `-sqrt(K K_p)`).
///
/// # Errors
/// [`DesignError::Invalid`] for `k` or `kp` not > 0, [`DesignError::Invalid`]
/// for `a < 0`, [`DesignError::Infeasible`] if `K_d` would be negative
/// (the plant's own damping `a` exceeds `2 sqrt(K K_p)`: raise `K_p`).
pub fn kd_critical(k: f64, a: f64, kp: f64) -> Result<f64, DesignError> {
    let k = error::positive("k", k)?;
    let a = error::non_negative("a", a)?;
    let kp = error::positive("kp", kp)?;
    let kd = (2.0 * (k * kp).sqrt() - a) / k;
    if kd < 0.0 {
        return Err(DesignError::Infeasible {
            name: "kd",
            value: kd,
            reason: "a > 2 sqrt(K K_p): the plant is overdamped already; raise K_p for critical damping",
        });
    }
    Ok(kd)
}

/// PD gains `u = K_p e - K_d q_dot` (5).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PdGains {
    /// Proportional gain, V/rad.
    pub kp_v_per_rad: f64,
    /// Derivative (velocity) gain, V s/rad.
    pub kd_v_s_per_rad: f64,
}

/// The complete large-move PD design: [`position_kp`] then [`kd_critical`].
///
/// # Errors
/// As the functions it combines.
pub fn design_position_pd(
    plant: &PositionPlant,
    f_c_nm: f64,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    e_max_rad: f64,
    rise_time_s: f64,
) -> Result<PdGains, DesignError> {
    let kp = position_kp(
        plant,
        f_c_nm,
        gear_ratio,
        k_tau_nm_per_v,
        e_max_rad,
        rise_time_s,
    )?;
    Ok(PdGains {
        kp_v_per_rad: kp,
        kd_v_s_per_rad: kd_critical(plant.k, plant.a, kp)?,
    })
}

/// The velocity plant of the inner loop, `K / (tau s + 1)` from volts to rad/s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VelocityPlant {
    /// DC gain `K = R K_tau / F_v`, rad/(V s).
    pub k: f64,
    /// Time constant `tau = J / F_v`, s.
    pub tau_s: f64,
}

/// The rate plant of an axis `J w' + F_v w = R K_tau u`: `K = R K_tau / F_v`, `tau = J / F_v`.
///
/// # Errors
/// [`DesignError::Invalid`] for any input not > 0.
pub fn velocity_plant(
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    j_kg_m2: f64,
    f_v_nm_s_per_rad: f64,
) -> Result<VelocityPlant, DesignError> {
    let r = error::positive("gear_ratio", gear_ratio)?;
    let kt = error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let j = error::positive("j_kg_m2", j_kg_m2)?;
    let fv = error::positive("f_v_nm_s_per_rad", f_v_nm_s_per_rad)?;
    Ok(VelocityPlant {
        k: r * kt / fv,
        tau_s: j / fv,
    })
}

/// PI gains `u = K_p e + K_i int e`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PiGains {
    /// Proportional gain (units of the loop: V/(rad/s) for the inner rate loop).
    pub kp: f64,
    /// Integral gain (`kp` per second).
    pub ki: f64,
}

/// Eqs. (12)-(13): PI for `K/(tau s + 1)` with closed-loop poles at the roots of
/// `s^2 + 2 delta w_o s + w_o^2`: `K_p = (2 delta w_o tau - 1)/K`, `K_i = w_o^2 tau / K`.
///
/// The closed loop is `tau s^2 + (1 + K K_p) s + K K_i`, whose monic form is the target.
///
/// # Errors
/// [`DesignError::Invalid`] for inputs not > 0, [`DesignError::Infeasible`]
/// when `K_p < 0` (`2 delta w_o tau < 1`: the target is slower than the open loop;
/// raise `w_o` or `delta`).
pub fn inner_pi(
    plant: &VelocityPlant,
    omega_o_rad_s: f64,
    delta: f64,
) -> Result<PiGains, DesignError> {
    let k = error::positive("plant.k", plant.k)?;
    let tau = error::positive("plant.tau_s", plant.tau_s)?;
    let w = error::positive("omega_o_rad_s", omega_o_rad_s)?;
    let d = error::positive("delta", delta)?;
    let kp = (2.0 * d * w * tau - 1.0) / k;
    if kp < 0.0 {
        return Err(DesignError::Infeasible {
            name: "kp",
            value: kp,
            reason: "2 delta w_o tau < 1: target slower than the open loop; raise omega_o or delta",
        });
    }
    Ok(PiGains {
        kp,
        ki: w * w * tau / k,
    })
}

/// The outer (gyro) loop of eq. (14): PI `K_p + K_i/s` around `K/(s + a)` in
/// series with the gyro (4) `w_g^2 / (s^2 + 2 d_g w_g s + w_g^2)`.
///
/// Characteristic polynomial (unity feedback through the gyro):
/// `s^4 + a3 s^3 + a2 s^2 + a1 s + a0` with `a3 = 2 d_g w_g + a`,
/// `a2 = w_g^2 + 2 d_g w_g a`, `a1 = w_g^2 a + K K_p w_g^2`, `a0 = K w_g^2 K_i`.
/// Hurwitz iff all `a_i > 0`, `a3 a2 - a1 > 0` and
/// `a3 a2 a1 - a1^2 - a3^2 a0 > 0`; the last is (14) solved for `K_i`:
/// `K_i,max = a1 (a3 a2 - a1) / (a3^2 K w_g^2)` (the paper's `alpha` is `a3`).
/// The first two give the `K_p` range in which some `K_i > 0` is stable:
/// `-a/K < K_p < (a3 a2 - a w_g^2)/(K w_g^2)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GyroLoop {
    /// Plant gain `K`, (rad/s) per unit of controller output per second.
    pub k: f64,
    /// Plant pole `a`, 1/s (>= 0).
    pub a: f64,
    /// Gyro natural frequency `w_g`, rad/s.
    pub omega_g_rad_s: f64,
    /// Gyro damping ratio `d_g`.
    pub damping_g: f64,
}

impl GyroLoop {
    /// Validated constructor.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for `k`, `omega_g_rad_s`, `damping_g` not > 0,
    /// [`DesignError::Invalid`] for `a < 0`.
    pub fn new(k: f64, a: f64, omega_g_rad_s: f64, damping_g: f64) -> Result<Self, DesignError> {
        Ok(Self {
            k: error::positive("k", k)?,
            a: error::non_negative("a", a)?,
            omega_g_rad_s: error::positive("omega_g_rad_s", omega_g_rad_s)?,
            damping_g: error::positive("damping_g", damping_g)?,
        })
    }

    fn a3_a2(&self) -> (f64, f64) {
        let wg = self.omega_g_rad_s;
        let a3 = 2.0 * self.damping_g * wg + self.a;
        let a2 = wg * wg + 2.0 * self.damping_g * wg * self.a;
        (a3, a2)
    }

    /// The characteristic polynomial (see the type docs).
    pub fn char_poly(&self, kp: f64, ki: f64) -> Poly {
        let wg2 = self.omega_g_rad_s * self.omega_g_rad_s;
        let (a3, a2) = self.a3_a2();
        let a1 = wg2 * self.a + self.k * kp * wg2;
        let a0 = self.k * wg2 * ki;
        Poly::from_desc(&[1.0, a3, a2, a1, a0])
    }

    /// The open interval of `K_p` for which some `K_i > 0` is stable.
    pub fn kp_range(&self) -> (f64, f64) {
        let wg2 = self.omega_g_rad_s * self.omega_g_rad_s;
        let (a3, a2) = self.a3_a2();
        (-self.a / self.k, (a3 * a2 - self.a * wg2) / (self.k * wg2))
    }

    /// Eq. (14): the largest stable `K_i` at `kp`; `None` outside [`GyroLoop::kp_range`].
    /// Stable iff `0 < K_i < K_i,max`.
    pub fn ki_max(&self, kp: f64) -> Option<f64> {
        let (lo, hi) = self.kp_range();
        if !(kp > lo && kp < hi) {
            return None;
        }
        let wg2 = self.omega_g_rad_s * self.omega_g_rad_s;
        let (a3, a2) = self.a3_a2();
        let a1 = wg2 * self.a + self.k * kp * wg2;
        Some(a1 * (a3 * a2 - a1) / (a3 * a3 * self.k * wg2))
    }

    /// True if the closed loop with PI gains `(kp, ki)` is asymptotically stable.
    pub fn is_stable(&self, kp: f64, ki: f64) -> bool {
        ki > 0.0 && self.ki_max(kp).is_some_and(|m| ki < m)
    }

    /// Plant and gyro, `K w_g^2 / ((s + a)(s^2 + 2 d_g w_g s + w_g^2))`, at `s = j w`.
    pub fn plant_freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        let wg = self.omega_g_rad_s;
        let w = omega_rad_s;
        let first = Complex::new(self.a, w);
        let gyro = Complex::new(wg * wg - w * w, 2.0 * self.damping_g * wg * w);
        Complex::new(self.k * wg * wg, 0.0) / (first * gyro)
    }

    /// Loop `(K_p + K_i/(j w)) P(j w)`.
    pub fn loop_freq_response(&self, kp: f64, ki: f64, omega_rad_s: f64) -> Complex<f64> {
        Complex::new(kp, -ki / omega_rad_s) * self.plant_freq_response(omega_rad_s)
    }

    /// Plant and gyro as a transfer function.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] if a field is not finite.
    pub fn plant_tf(&self) -> Result<Tf, DesignError> {
        let wg = self.omega_g_rad_s;
        let gyro = Poly::from_desc(&[1.0, 2.0 * self.damping_g * wg, wg * wg]);
        let den = &Poly::from_desc(&[1.0, self.a]) * &gyro;
        Tf::new(Poly::constant(self.k * wg * wg), den)
    }

    /// The loop `(K_p + K_i/s) P(s)` as a transfer function.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] if a field or gain is not finite.
    pub fn loop_tf(&self, kp: f64, ki: f64) -> Result<Tf, DesignError> {
        Ok(Tf::new(Poly::from_desc(&[kp, ki]), Poly::x())?.series(&self.plant_tf()?))
    }
}

/// The outer loop (14) as the controller really runs it: forward-Euler PI
/// `K_p + K_i T/(z - 1)`, its command applied `d` after the sample (the
/// [`Timing`]), then the zero-order-hold equivalent of plant and gyro: the
/// delayed hold of [`crate::tf::StateSpace::c2d_zoh_delayed`]. Built once per
/// timing and reused for any gains.
///
/// `NOTES.md`: at 1 kHz with the gyro's lag the stable region shrinks below (14);
/// [`SampledGyroLoop::ki_max`] measures by how much.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledGyroLoop {
    /// Delayed ZOH plant (everything after the PI).
    after_pi: DiscreteSs,
    sample_time_s: f64,
    continuous: GyroLoop,
}

impl SampledGyroLoop {
    /// Discretizes `continuous` with `timing`.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for non-finite loop fields.
    pub fn new(continuous: &GyroLoop, timing: Timing) -> Result<Self, DesignError> {
        let after_pi = continuous.plant_tf()?.c2d_zoh_delayed(timing)?;
        Ok(Self {
            after_pi,
            sample_time_s: timing.sample_time_s,
            continuous: *continuous,
        })
    }

    /// Sample time `T`, s.
    pub fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }

    /// The delayed ZOH plant (everything after the PI) at `z = e^{j w T}`.
    pub fn plant_freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        self.after_pi.freq_response(omega_rad_s)
    }

    /// The forward-Euler integrator per unit `K_i`, `T/(z - 1)`, at `z = e^{j w T}`.
    pub fn integral_freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        let z = Complex::from_polar(1.0, omega_rad_s * self.sample_time_s);
        Complex::new(self.sample_time_s, 0.0) / (z - 1.0)
    }

    /// The open loop `(K_p + K_i T/(z - 1)) P_d(z)` at `z = e^{j w T}`
    /// (`P_d`: the delayed ZOH plant).
    pub fn loop_freq_response(&self, kp: f64, ki: f64, omega_rad_s: f64) -> Complex<f64> {
        (Complex::new(kp, 0.0) + self.integral_freq_response(omega_rad_s) * ki)
            * self.plant_freq_response(omega_rad_s)
    }

    /// The open loop in state space.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for non-finite gains.
    pub fn open_loop(&self, kp: f64, ki: f64) -> Result<DiscreteSs, DesignError> {
        DiscreteTf::pi_forward_euler(kp, ki, self.sample_time_s)?
            .to_state_space()?
            .series(&self.after_pi)
    }

    /// True if the sampled closed loop has all poles strictly inside the unit
    /// circle (eigenvalues of the closed-loop state matrix); false for non-finite gains.
    pub fn is_stable(&self, kp: f64, ki: f64) -> bool {
        self.open_loop(kp, ki)
            .and_then(|l| l.closed_loop_is_stable())
            .unwrap_or(false)
    }

    /// The sampled counterpart of (14): the `K_i` at which the sampled loop
    /// loses stability as `K_i` grows from 0 at this `kp`, to relative 1e-10;
    /// `None` if it is unstable already for `K_i` near 0 (1e-6 of the continuous
    /// bound) or stays stable up to 2^40 times the continuous bound.
    ///
    /// Assumes, as in continuous time, that the stable `K_i` at fixed `K_p` form
    /// one interval starting at 0; found by doubling from the continuous bound,
    /// then bisection.
    pub fn ki_max(&self, kp: f64) -> Option<f64> {
        let reference = self.continuous.ki_max(kp).unwrap_or(1.0);
        let mut lo = 1e-6 * reference;
        if !self.is_stable(kp, lo) {
            return None;
        }
        let mut hi = reference;
        let mut doublings = 0;
        while self.is_stable(kp, hi) {
            lo = hi;
            hi *= 2.0;
            doublings += 1;
            if doublings > 40 {
                return None;
            }
        }
        while hi - lo > 1e-10 * hi {
            let mid = 0.5 * (lo + hi);
            if self.is_stable(kp, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

impl crate::map::SampledPiLoop for SampledGyroLoop {
    fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }

    fn plant_freq_response(&self, omega_rad_s: f64) -> Complex<f64> {
        SampledGyroLoop::plant_freq_response(self, omega_rad_s)
    }

    fn is_stable(&self, kp: f64, ki: f64) -> bool {
        SampledGyroLoop::is_stable(self, kp, ki)
    }

    /// The continuous bound (14), else 1: the scale [`SampledGyroLoop::ki_max`] starts from.
    fn ki_scale(&self, kp: f64) -> f64 {
        self.continuous.ki_max(kp).unwrap_or(1.0)
    }
}

/// Overshoot of the slip phase, `M = exp(-pi zeta / sqrt(1 - zeta^2))`, 0 for `zeta >= 1`.
///
/// # Errors
/// [`DesignError::Invalid`] for `zeta < 0`.
pub fn slip_overshoot(zeta: f64) -> Result<f64, DesignError> {
    let z = error::non_negative("zeta", zeta)?;
    Ok(if z >= 1.0 {
        0.0
    } else {
        (-core::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp()
    })
}

/// Damping ratio of the slip phase, a mass-spring-damper with stiffness
/// `R K_tau K_p` and damping `F_v + R K_tau K_d`:
/// `zeta = (F_v + R K_tau K_d) / (2 sqrt(J R K_tau K_p))`.
///
/// # Errors
/// [`DesignError::Invalid`] naming the bad input.
pub fn slip_damping_ratio(
    j_kg_m2: f64,
    f_v_nm_s_per_rad: f64,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    kp_v_per_rad: f64,
    kd_v_s_per_rad: f64,
) -> Result<f64, DesignError> {
    let j = error::positive("j_kg_m2", j_kg_m2)?;
    let fv = error::non_negative("f_v_nm_s_per_rad", f_v_nm_s_per_rad)?;
    let rk = error::positive("gear_ratio", gear_ratio)?
        * error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let kp = error::positive("kp_v_per_rad", kp_v_per_rad)?;
    let kd = error::non_negative("kd_v_s_per_rad", kd_v_s_per_rad)?;
    Ok((fv + rk * kd) / (2.0 * (j * rk * kp).sqrt()))
}

/// Breakaway and Coulomb friction torques of one direction of motion (N m, at the axis, magnitudes).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StictionSide {
    /// Breakaway (static, Stribeck peak) torque `F_s`, N m.
    pub f_s_nm: f64,
    /// Coulomb torque `F_c`, N m.
    pub f_c_nm: f64,
}

impl StictionSide {
    fn validated(&self) -> Result<(f64, f64), DesignError> {
        let fs = error::non_negative("f_s_nm", self.f_s_nm)?;
        let fc = error::non_negative("f_c_nm", self.f_c_nm)?;
        if fs <= fc {
            return Err(DesignError::Infeasible {
                name: "f_s_nm",
                value: fs,
                reason: "F_s <= F_c: no stiction drop, so no hunting limit cycle to estimate",
            });
        }
        Ok((fs, fc))
    }
}

/// Estimated hunting limit cycle of one direction of motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HuntingEstimate {
    /// Amplitude `A = (1 + M)(F_s - F_c) / (2 R K_tau K_p)`, rad.
    pub amplitude_rad: f64,
    /// Period `T = 4 K_p (F_s + F_c) / (K_i (F_s - F_c))`, s.
    pub period_s: f64,
    /// Slip overshoot `M` used.
    pub overshoot: f64,
}

/// Eq. (11) as corrected in `NOTES.md`: the stiction limit cycle of the fine
/// PID for one direction (`side`), with the slip phase's damping ratio `zeta`
/// (see [`slip_damping_ratio`]).
///
/// Units: `K_p' = R K_tau K_p` (N m/rad) sets the amplitude; the period only
/// involves the ratio `K_p/K_i` (s), the same in volts or newton-metres.
/// With asymmetric friction evaluate both sides; the cycle need not be
/// periodic, so these are per-direction estimates to verify by simulation.
///
/// # Errors
/// [`DesignError::Infeasible`] if `F_s <= F_c`; [`DesignError::Invalid`] /
/// [`DesignError::Invalid`] naming any other bad input.
pub fn hunting_estimate(
    side: StictionSide,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    kp_v_per_rad: f64,
    ki_v_per_rad_s: f64,
    zeta: f64,
) -> Result<HuntingEstimate, DesignError> {
    let (fs, fc) = side.validated()?;
    let rk = error::positive("gear_ratio", gear_ratio)?
        * error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let kp = error::positive("kp_v_per_rad", kp_v_per_rad)?;
    let ki = error::positive("ki_v_per_rad_s", ki_v_per_rad_s)?;
    let m = slip_overshoot(zeta)?;
    Ok(HuntingEstimate {
        amplitude_rad: (1.0 + m) * (fs - fc) / (2.0 * rk * kp),
        period_s: 4.0 * kp * (fs + fc) / (ki * (fs - fc)),
        overshoot: m,
    })
}

/// Inverse of the amplitude in (11): the smallest `K_p` (V/rad) with
/// `A <= amplitude_max_rad`, for a given slip damping ratio `zeta` (if `zeta`
/// depends on `K_p`, iterate with [`slip_damping_ratio`]). For two directions
/// take the larger result.
///
/// # Errors
/// As [`hunting_estimate`].
pub fn kp_for_hunting_amplitude(
    side: StictionSide,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    zeta: f64,
    amplitude_max_rad: f64,
) -> Result<f64, DesignError> {
    let (fs, fc) = side.validated()?;
    let rk = error::positive("gear_ratio", gear_ratio)?
        * error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let a = error::positive("amplitude_max_rad", amplitude_max_rad)?;
    let m = slip_overshoot(zeta)?;
    Ok((1.0 + m) * (fs - fc) / (2.0 * rk * a))
}

/// Inverse of the period in (11): `K_i = 4 K_p (F_s + F_c) / (T (F_s - F_c))`, in
/// `kp`'s units per second.
///
/// # Errors
/// As [`hunting_estimate`], naming `period_s` for a bad period.
pub fn ki_for_hunting_period(
    side: StictionSide,
    kp: f64,
    period_s: f64,
) -> Result<f64, DesignError> {
    let (fs, fc) = side.validated()?;
    let kp = error::positive("kp", kp)?;
    let t = error::positive("period_s", period_s)?;
    Ok(4.0 * kp * (fs + fc) / (t * (fs - fc)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::routh::routh_hurwitz;
    use crate::test_util::assert_close;
    use azel_plant::ParamError;

    #[test]
    fn eq6_azimuth_numbers() {
        // Azimuth: R = 108, K_tau = 1.335 N m/V, J_max = 16 + 25 = 41 kg m^2, F_v,min = 39.
        let p = position_plant(108.0, 1.335, 41.0, 39.0).unwrap();
        assert_close("K", p.k, 108.0 * 1.335 / 41.0, 0.0, 1e-15);
        assert_close("a", p.a, 39.0 / 41.0, 0.0, 1e-15);
        assert!(matches!(
            position_plant(108.0, 1.335, 0.0, 39.0),
            Err(DesignError::Invalid(ParamError { ref field, .. })) if field == "j_max_kg_m2"
        ));
    }

    #[test]
    fn eq8_error_bound_round_trip() {
        // F_c = 50 N m, R K_tau = 144.18 N m/V, K_p = 100 V/rad: e = 50/14418 rad.
        let e = steady_state_error_rad(50.0, 108.0, 1.335, 100.0).unwrap();
        assert_close("e_ss", e, 50.0 / 14_418.0, 0.0, 1e-14);
        let kp = kp_for_error_bound(50.0, 108.0, 1.335, e).unwrap();
        assert_close("K_p round trip", kp, 100.0, 0.0, 1e-14);
    }

    /// Solves `(1 + x) e^{-x} = level` by bisection: the critically damped step reaches `1 - level` at `x = w_n t`.
    fn crit_time(level: f64) -> f64 {
        let (mut lo, mut hi) = (0.0f64, 50.0f64);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if (1.0 + m) * (-m).exp() > level {
                lo = m
            } else {
                hi = m
            }
        }
        lo
    }

    #[test]
    fn rise_time_constant_and_design() {
        assert_close(
            "10-90 rise",
            crit_time(0.1) - crit_time(0.9),
            CRITICAL_RISE_TIME_10_90,
            1e-12,
            0.0,
        );
        let plant = position_plant(108.0, 1.335, 41.0, 39.0).unwrap();
        let kp = kp_for_rise_time(plant.k, 0.5).unwrap();
        let wn = (plant.k * kp).sqrt();
        assert_close("t_r", CRITICAL_RISE_TIME_10_90 / wn, 0.5, 0.0, 1e-14);
        // The larger requirement wins.
        let by_error = kp_for_error_bound(50.0, 108.0, 1.335, 2e-4).unwrap();
        let both = position_kp(&plant, 50.0, 108.0, 1.335, 2e-4, 0.5).unwrap();
        assert_eq!(both, by_error.max(kp));
        let loose = position_kp(&plant, 50.0, 108.0, 1.335, 1.0, 0.5).unwrap();
        assert_eq!(loose, kp);
    }

    /// (9) against pole placement: (7)'s denominator must have a double root at -sqrt(K K_p).
    #[test]
    fn eq9_critical_damping_by_roots() {
        for (k, a, kp) in [
            (3.5166, 0.951, 20.0),
            (0.81 * 202.0 / 20.0, 1.5, 3.0),
            (1.0, 0.0, 1.0),
        ] {
            let kd = kd_critical(k, a, kp).unwrap();
            let cl = Poly::from_desc(&[1.0, a + k * kd, k * kp]);
            let expected = -(k * kp).sqrt();
            for r in cl.roots().unwrap() {
                // A double root is resolved to about sqrt(eps).
                assert!(
                    (r - expected).norm() <= 1e-7 * expected.abs(),
                    "root {r} vs {expected}"
                );
            }
        }
        assert!(matches!(
            kd_critical(1.0, 10.0, 1.0),
            Err(DesignError::Infeasible { name: "kd", .. })
        ));
        let pd = design_position_pd(
            &position_plant(108.0, 1.335, 41.0, 39.0).unwrap(),
            50.0,
            108.0,
            1.335,
            2e-4,
            0.5,
        )
        .unwrap();
        assert!(pd.kd_v_s_per_rad > 0.0);
    }

    /// (12)-(13) against pole placement: the closed loop of PI and K/(tau s + 1)
    /// must have the roots of s^2 + 2 delta w_o s + w_o^2.
    #[test]
    fn eq12_13_pole_placement() {
        for (k, tau, w, d) in [
            (3.7, 0.41, 30.0, 0.7),
            (0.5, 2.0, 5.0, 1.0),
            (10.0, 0.05, 100.0, 0.4),
        ] {
            let plant = VelocityPlant { k, tau_s: tau };
            let g = inner_pi(&plant, w, d).unwrap();
            let open = Tf::pi(g.kp, g.ki).series(&Tf::from_desc(&[k], &[tau, 1.0]).unwrap());
            let mut got = open.closed_loop_poles().unwrap();
            got.sort_by(|a, b| a.im.total_cmp(&b.im));
            let disc = Complex::new(d * d - 1.0, 0.0).sqrt() * w;
            let mut want = [
                Complex::new(-d * w, 0.0) - disc,
                Complex::new(-d * w, 0.0) + disc,
            ];
            want.sort_by(|a, b| a.im.total_cmp(&b.im));
            for (g, e) in got.iter().zip(want.iter()) {
                let tol = if d == 1.0 { 1e-7 } else { 1e-10 };
                assert!((g - e).norm() <= tol * w, "pole {g} vs {e}");
            }
        }
        assert!(matches!(
            inner_pi(
                &VelocityPlant {
                    k: 1.0,
                    tau_s: 0.01
                },
                10.0,
                0.7
            ),
            Err(DesignError::Infeasible { name: "kp", .. })
        ));
    }

    /// (14) against the characteristic polynomial's roots: just inside the
    /// boundary all roots are in the LHP; just outside a complex pair is in the RHP.
    #[test]
    fn eq14_boundary_against_roots() {
        let tau = 2.0 * core::f64::consts::PI;
        let loops = [
            GyroLoop::new(3.5, 0.95, tau * 20.0, 0.7).unwrap(),
            GyroLoop::new(1.4, 0.1, tau * 5.0, 0.3).unwrap(),
            GyroLoop::new(20.0, 3.0, tau * 50.0, 1.2).unwrap(),
            GyroLoop::new(0.8, 0.0, tau * 10.0, 0.5).unwrap(),
        ];
        for g in loops {
            let (lo, hi) = g.kp_range();
            for i in 1..20 {
                let kp = lo.max(0.0) + (hi - lo.max(0.0)) * i as f64 / 20.0;
                let kmax = g.ki_max(kp).expect("in range");
                let inside = g.char_poly(kp, 0.99 * kmax).roots().unwrap();
                assert!(
                    inside.iter().all(|r| r.re < 0.0),
                    "{g:?} kp {kp}: {inside:?}"
                );
                assert!(g.is_stable(kp, 0.99 * kmax));
                let outside = g.char_poly(kp, 1.01 * kmax).roots().unwrap();
                let rhp: Vec<_> = outside.iter().filter(|r| r.re > 0.0).collect();
                assert_eq!(rhp.len(), 2, "{g:?} kp {kp}: {outside:?}");
                assert!(
                    rhp.iter().all(|r| r.im.abs() > 0.0),
                    "not a complex pair: {rhp:?}"
                );
                assert!(!g.is_stable(kp, 1.01 * kmax));
                assert!(
                    routh_hurwitz(&g.char_poly(kp, 0.99 * kmax))
                        .unwrap()
                        .is_stable()
                );
            }
            // Outside the K_p range no positive K_i is stable.
            for kp in [hi * 1.01, lo - 0.1 * (hi - lo)] {
                assert!(g.ki_max(kp).is_none());
                for ki in [1e-3, 1.0, 1e3] {
                    assert!(!routh_hurwitz(&g.char_poly(kp, ki)).unwrap().is_stable());
                }
            }
        }
    }

    #[test]
    fn eq14_loop_tf_matches_char_poly() {
        let g = GyroLoop::new(3.5, 0.95, 2.0 * core::f64::consts::PI * 20.0, 0.7).unwrap();
        let l = g.loop_tf(4.0, 30.0).unwrap();
        let cl = l.den() + l.num();
        let cp = g.char_poly(4.0, 30.0);
        for (x, y) in cl.coeffs_asc().iter().zip(cp.coeffs_asc()) {
            assert_close("coefficient", *x, *y, 1e-9, 1e-12);
        }
        for w in [0.1, 10.0, 300.0] {
            assert!(
                (l.freq_response(w) - g.loop_freq_response(4.0, 30.0, w)).norm()
                    < 1e-12 * l.freq_response(w).norm()
            );
        }
    }

    /// The sampled loop's stability bound lies below (14) and converges to it
    /// as the sample rate grows; the bound is confirmed by an independent path
    /// (roots of the characteristic polynomial of the loop's TF in z).
    #[test]
    fn sampled_boundary_below_and_converging_to_eq14() {
        let g = GyroLoop::new(3.5, 0.95, 2.0 * core::f64::consts::PI * 20.0, 0.7).unwrap();
        for kp in [2.0, 10.0, 25.0] {
            let cont = g.ki_max(kp).unwrap();
            let mut last_gap = f64::INFINITY;
            for rate_hz in [1e3, 1e4, 1e5] {
                let s =
                    SampledGyroLoop::new(&g, Timing::one_sample(1.0 / rate_hz).unwrap()).unwrap();
                let k = s.ki_max(kp).unwrap();
                let gap = (cont - k) / cont;
                assert!(
                    gap > 0.0,
                    "{rate_hz} Hz, kp {kp}: sampled {k} not below {cont}"
                );
                assert!(
                    gap < last_gap,
                    "{rate_hz} Hz, kp {kp}: gap {gap} not shrinking from {last_gap}"
                );
                last_gap = gap;
            }
            assert!(last_gap < 0.02, "kp {kp}: still {last_gap} off at 100 kHz");
            // Independent check at 1 kHz through polynomial roots.
            let t = 1e-3;
            let s = SampledGyroLoop::new(&g, Timing::one_sample(t).unwrap()).unwrap();
            let k = s.ki_max(kp).unwrap();
            let plant = g.plant_tf().unwrap().c2d_zoh(t).unwrap().to_tf();
            let delay = DiscreteTf::delay(1, t).unwrap();
            let radius = |ki: f64| {
                let pi = DiscreteTf::pi_forward_euler(kp, ki, t).unwrap();
                let l = pi.series(&delay).unwrap().series(&plant).unwrap();
                l.closed_loop_poles()
                    .unwrap()
                    .iter()
                    .map(|p| p.norm())
                    .fold(0.0, f64::max)
            };
            assert!(radius(0.99 * k) < 1.0, "kp {kp}: 0.99 ki_max not stable");
            assert!(radius(1.01 * k) > 1.0, "kp {kp}: 1.01 ki_max not unstable");
        }
    }

    #[test]
    fn eq11_hand_computed() {
        // Azimuth positive side: F_s = 6, F_c = 5; R K_tau = 144.18; K_p = 50 V/rad, K_i = 500 V/(rad s).
        let side = StictionSide {
            f_s_nm: 6.0,
            f_c_nm: 5.0,
        };
        let h = hunting_estimate(side, 108.0, 1.335, 50.0, 500.0, 1.0).unwrap();
        assert_eq!(h.overshoot, 0.0);
        assert_close(
            "A",
            h.amplitude_rad,
            1.0 / (2.0 * 144.18 * 50.0),
            0.0,
            1e-14,
        );
        assert_close("T", h.period_s, 4.0 * 50.0 * 11.0 / 500.0, 0.0, 1e-14);
        // zeta = 0.5: M = exp(-pi 0.5/sqrt(0.75)) = 0.163033...
        let h = hunting_estimate(side, 108.0, 1.335, 50.0, 500.0, 0.5).unwrap();
        assert_close("M", h.overshoot, 0.163_033_534_821_58, 0.0, 1e-12);
        assert_close(
            "A",
            h.amplitude_rad,
            1.163_033_534_821_58 / (2.0 * 144.18 * 50.0),
            0.0,
            1e-12,
        );
        // Negative side of azimuth: F_s = 52, F_c = 50.
        let neg = StictionSide {
            f_s_nm: 52.0,
            f_c_nm: 50.0,
        };
        let h = hunting_estimate(neg, 108.0, 1.335, 50.0, 500.0, 1.0).unwrap();
        assert_close(
            "T-",
            h.period_s,
            4.0 * 50.0 * 102.0 / (500.0 * 2.0),
            0.0,
            1e-14,
        );
        assert!(matches!(
            hunting_estimate(
                StictionSide {
                    f_s_nm: 5.0,
                    f_c_nm: 5.0
                },
                108.0,
                1.335,
                50.0,
                500.0,
                1.0
            ),
            Err(DesignError::Infeasible { name: "f_s_nm", .. })
        ));
    }

    #[test]
    fn eq11_inverse_round_trips() {
        let side = StictionSide {
            f_s_nm: 60.0,
            f_c_nm: 31.0,
        };
        for zeta in [0.2, 0.7, 1.5] {
            let kp = kp_for_hunting_amplitude(side, 202.0, 0.81, zeta, 1e-4).unwrap();
            let ki = ki_for_hunting_period(side, kp, 0.8).unwrap();
            let h = hunting_estimate(side, 202.0, 0.81, kp, ki, zeta).unwrap();
            assert_close("A", h.amplitude_rad, 1e-4, 0.0, 1e-13);
            assert_close("T", h.period_s, 0.8, 0.0, 1e-13);
        }
        // zeta of a spring-damper with hand numbers: (F_v + R K_tau K_d)/(2 sqrt(J R K_tau K_p)).
        let z = slip_damping_ratio(20.0, 30.0, 202.0, 0.81, 10.0, 0.5).unwrap();
        let rk = 202.0 * 0.81;
        assert_close(
            "zeta",
            z,
            (30.0 + rk * 0.5) / (2.0 * (20.0 * rk * 10.0f64).sqrt()),
            0.0,
            1e-15,
        );
    }
}
