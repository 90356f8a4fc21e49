//! The static asymmetric Stribeck model, eq. (3).
//!
//! ```text
//! tau_f = [F_v+ |v| + F_c+ + (F_s+ - F_c+) exp(-B_1 |v|)] sgn+(v)
//!       + [F_v- |v| + F_c- + (F_s- - F_c-) exp(-B_2 |v|)] sgn-(v)
//! ```
//!
//! with `sgn+ = 1` for `v >= 0` and `sgn- = -1` for `v < 0`. Friction is the torque
//! that opposes motion, with the sign of `v`. At rest the model is set-valued: the
//! friction equals the net applied torque while it lies in `[-F_s-, F_s+]`.

use crate::params::AxisFriction;

/// Friction torque, N m, of an axis sliding in `direction` (`+1` or `-1`) at
/// velocity `v`. The direction selects the side of eq. (3). Past zero (a trial
/// step that overshoots the velocity reversal, before the integrator locates it)
/// the side is continued flat at `F_s` (the exponential would blow up), plus the
/// viscous term, so the law stays bounded and continuous.
#[inline]
pub fn sliding_torque_nm(f: &AxisFriction, direction: f64, v_rad_s: f64) -> f64 {
    let side = f.side(direction);
    let speed = (direction * v_rad_s).max(0.0);
    direction * side.stribeck_nm(speed) + side.viscous_nm_s_per_rad * v_rad_s
}

/// Friction torque of eq. (3) read literally, N m (with `sgn+(0) = 1`: at rest it
/// pushes with `F_s+`). Useful for plots of the curve; not for simulation at rest.
pub fn curve_nm(f: &AxisFriction, v_rad_s: f64) -> f64 {
    let direction = if v_rad_s >= 0.0 { 1.0 } else { -1.0 };
    sliding_torque_nm(f, direction, v_rad_s)
}

/// The breakaway torque of the side a net torque pushes towards, N m (`F_s+` for
/// a positive push, `F_s-` for a negative one).
#[inline]
pub fn breakaway_nm(f: &AxisFriction, net_torque_nm: f64) -> f64 {
    f.side(net_torque_nm).static_nm
}

/// At rest under `net_torque`: `None` while friction holds the axis (the net
/// torque is within `[-F_s-, F_s+]`), else the direction it breaks away in.
#[inline]
pub fn breakaway_direction(f: &AxisFriction, net_torque_nm: f64) -> Option<f64> {
    if net_torque_nm > f.positive.static_nm {
        Some(1.0)
    } else if net_torque_nm < -f.negative.static_nm {
        Some(-1.0)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PlatformParams;

    #[test]
    fn curve_matches_equation_3_on_both_sides() {
        let f = PlatformParams::default().azimuth.friction;
        // At high speed the Stribeck term has vanished: F_c + F_v |v|.
        assert!((curve_nm(&f, 1.0) - (5.0 + 61.0)).abs() < 1e-9);
        assert!((curve_nm(&f, -1.0) + (50.0 + 39.0)).abs() < 1e-9);
        // Just off zero the static levels.
        assert!((curve_nm(&f, 1e-12) - 6.0).abs() < 1e-6);
        assert!((curve_nm(&f, -1e-12) + 52.0).abs() < 1e-6);
    }

    #[test]
    fn breakaway_is_asymmetric() {
        let f = PlatformParams::default().azimuth.friction;
        assert_eq!(breakaway_direction(&f, 5.9), None);
        assert_eq!(breakaway_direction(&f, 6.1), Some(1.0));
        assert_eq!(breakaway_direction(&f, -51.9), None);
        assert_eq!(breakaway_direction(&f, -52.1), Some(-1.0));
    }
}
