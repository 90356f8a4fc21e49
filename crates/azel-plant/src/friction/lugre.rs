//! The asymmetric LuGre model, eq. (16), with the positive `g` of NOTES.md.
//!
//! ```text
//! dz/dt = v - sigma_0 |v| z / g(v)
//! g(v)  = F_c+ + (F_s+ - F_c+) exp(-B_1 |v|)   (v >= 0),  F_c- + (F_s- - F_c-) exp(-B_2 |v|)   (v < 0)
//! tau_f = sigma_0 z + sigma_1 dz/dt + F_v(v) v
//! ```
//!
//! The viscous term is printed as `(F_v+ v) sgn+(v) + (F_v- v) sgn-(v)`, which for
//! `v < 0` would give `-F_v- v > 0` and accelerate the axis; as in eq. (3) the intended
//! term opposes motion: `F_v+ v` for `v >= 0` and `F_v- v` for `v < 0`.
//!
//! The bristle equation is linear in `z` at a fixed velocity:
//! `dz/dt = -lambda(v) (z - z_ss(v))` with the rate `lambda = sigma_0 |v| / g(v)` and
//! the sliding deflection `z_ss = g(v) sgn(v) / sigma_0`. While sliding fast the rate
//! is large (stiff); the integrator treats this linear part exactly (an exponential
//! integrator), so its step is not limited by it.

use crate::params::AxisFriction;

/// The LuGre terms of one axis at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LuGreTerms {
    /// The bristle rate `dz/dt`, rad/s.
    pub z_dot: f64,
    /// The friction torque `tau_f`, N m.
    pub torque_nm: f64,
    /// The relaxation rate `lambda = sigma_0 |v| / g(v)`, 1/s.
    pub rate_per_s: f64,
}

/// Evaluates eq. (16) at velocity `v` and bristle deflection `z` (the side of `g`
/// and of the viscous term is that of the sign of `v`).
#[inline]
pub fn terms(f: &AxisFriction, v_rad_s: f64, z_rad: f64) -> LuGreTerms {
    terms_on(f, if v_rad_s >= 0.0 { 1.0 } else { -1.0 }, v_rad_s, z_rad)
}

/// Eq. (16) on the branch of `direction` (`+1` or `-1`): `|v|` taken as
/// `direction v`, and that side's `g` and viscous term. Equal to [`terms`] where
/// `v` has the sign of `direction`; past a zero of `v` it is the branch's smooth
/// continuation, which an integrator uses up to a located reversal so that no
/// step straddles the kink of `|v|` (the kink of eq. (16) at `v = 0`).
#[inline]
pub fn terms_on(f: &AxisFriction, direction: f64, v_rad_s: f64, z_rad: f64) -> LuGreTerms {
    let side = f.side(direction);
    let speed = direction * v_rad_s;
    let g = side.stribeck_nm(speed);
    let l = &f.lugre;
    let rate = l.sigma0_nm_per_rad * speed / g;
    let z_dot = v_rad_s - rate * z_rad;
    LuGreTerms {
        z_dot,
        torque_nm: l.sigma0_nm_per_rad * z_rad
            + l.sigma1_nm_s_per_rad * z_dot
            + side.viscous_nm_s_per_rad * v_rad_s,
        rate_per_s: rate,
    }
}

/// The steady-state friction at a constant velocity, N m: with `z = z_ss` the
/// bristle rate vanishes and `tau_f = g(v) sgn(v) + F_v v`, the Stribeck curve.
pub fn steady_state_torque_nm(f: &AxisFriction, v_rad_s: f64) -> f64 {
    let direction = if v_rad_s >= 0.0 { 1.0 } else { -1.0 };
    let side = f.side(direction);
    direction * side.stribeck_nm(direction * v_rad_s) + side.viscous_nm_s_per_rad * v_rad_s
}

/// The steady sliding deflection `z_ss = g(v) sgn(v) / sigma_0`, rad.
pub fn steady_state_deflection_rad(f: &AxisFriction, v_rad_s: f64) -> f64 {
    let direction = if v_rad_s >= 0.0 { 1.0 } else { -1.0 };
    direction * f.side(direction).stribeck_nm(direction * v_rad_s) / f.lugre.sigma0_nm_per_rad
}
