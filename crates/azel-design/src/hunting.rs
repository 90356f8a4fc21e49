//! A refined hunting estimate: eq. (11) with the `(1 + M)` correction of
//! NOTES.md carried through to the period, plus the slip time.
//!
//! Cycle of PID with stiction, per half period (symmetric friction): the axis
//! sticks at error `A` while the integral ramps the torque `R K_tau u` from its
//! re-stick value to the breakaway `F_s` of the other direction; then it slips as a
//! mass-spring-damper (mass `J`, stiffness `R K_tau K_p`, damping ratio `zeta`)
//! whose equilibrium moved by `dE = (F_s - F_c)/(R K_tau K_p)` when friction fell
//! from `F_s` to `F_c`, and re-sticks at its first velocity zero, `M dE` past the
//! new equilibrium, `M = exp(-pi zeta/sqrt(1 - zeta^2))`. So:
//!
//! - amplitude `A = (1 + M) dE / 2` (as [`crate::paper::hunting_estimate`]);
//! - torque at re-stick `F_c - M (F_s - F_c)`, so the ramp covers
//!   `F_s + F_c - M (F_s - F_c)` at the rate `R K_tau K_i A`: stuck time
//!   `t_stick = 2 K_p (F_s + F_c - M (F_s - F_c)) / ((1 + M) K_i (F_s - F_c))`;
//! - slip time to the first velocity zero `t_slip = pi / (w_n sqrt(1 - zeta^2))`,
//!   `w_n = sqrt(R K_tau K_p / J)`;
//! - period `T = 2 (t_stick + t_slip)`.
//!
//! The printed (11) period `4 K_p (F_s + F_c)/(K_i (F_s - F_c))` is the limit
//! `M -> 0`, `t_slip -> 0`. Neglected: the integral's change during the slip
//! (small when `t_slip << t_stick`) and the sampling delay. For `zeta >= 1` the
//! slip has no velocity zero in this model: the axis creeps to rest under the
//! integral instead, and neither estimate holds (see
//! `azel-sim/tests/hunting_prediction.rs` for the measured discrepancy);
//! [`RefinedHunting::underdamped`] is then false.

use serde::Serialize;

use crate::error::{self, DesignError};
use crate::paper::{StictionSide, slip_overshoot};

/// Result of [`hunting_refined`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RefinedHunting {
    /// Amplitude `(1 + M)(F_s - F_c)/(2 R K_tau K_p)`, rad.
    pub amplitude_rad: f64,
    /// Period `2 (t_stick + t_slip)`, s.
    pub period_s: f64,
    /// Stuck time per half period, s.
    pub stick_s: f64,
    /// Slip time per half period (0 when not underdamped), s.
    pub slip_s: f64,
    /// Slip overshoot `M`.
    pub overshoot: f64,
    /// Slip damping ratio `(F_v + R K_tau K_d)/(2 sqrt(J R K_tau K_p))`.
    pub zeta: f64,
    /// `zeta < 1`: the model's re-stick at a velocity zero exists.
    pub underdamped: bool,
}

/// The refined estimate (module docs) for one direction's friction `side`.
///
/// # Errors
/// [`DesignError`] naming the parameter for non-positive gains, inertia or
/// drive, negative viscous friction, or `F_s <= F_c` (no hunting).
#[allow(clippy::too_many_arguments)] // the physical inputs of the formula, named
pub fn hunting_refined(
    side: StictionSide,
    gear_ratio: f64,
    k_tau_nm_per_v: f64,
    j_kg_m2: f64,
    f_v_nm_s_per_rad: f64,
    kp_v_per_rad: f64,
    ki_v_per_rad_s: f64,
    kd_v_s_per_rad: f64,
) -> Result<RefinedHunting, DesignError> {
    let (fs, fc) = (side.f_s_nm, side.f_c_nm);
    if fs.is_nan() || fc.is_nan() || fs <= fc {
        return Err(DesignError::Infeasible {
            name: "f_s_nm",
            value: fs,
            reason: "F_s <= F_c: no stiction drop, so no hunting limit cycle to estimate",
        });
    }
    let rk = error::positive("gear_ratio", gear_ratio)?
        * error::positive("k_tau_nm_per_v", k_tau_nm_per_v)?;
    let j = error::positive("j_kg_m2", j_kg_m2)?;
    let fv = error::non_negative("f_v_nm_s_per_rad", f_v_nm_s_per_rad)?;
    let kp = error::positive("kp_v_per_rad", kp_v_per_rad)?;
    let ki = error::positive("ki_v_per_rad_s", ki_v_per_rad_s)?;
    let kd = error::non_negative("kd_v_s_per_rad", kd_v_s_per_rad)?;
    let zeta = (fv + rk * kd) / (2.0 * (j * rk * kp).sqrt());
    let m = slip_overshoot(zeta)?;
    let de = (fs - fc) / (rk * kp);
    let amplitude = 0.5 * (1.0 + m) * de;
    let stick = (fs + fc - m * (fs - fc)) / (rk * ki * amplitude);
    let underdamped = zeta < 1.0;
    let slip = if underdamped {
        core::f64::consts::PI / ((rk * kp / j).sqrt() * (1.0 - zeta * zeta).sqrt())
    } else {
        0.0
    };
    Ok(RefinedHunting {
        amplitude_rad: amplitude,
        period_s: 2.0 * (stick + slip),
        stick_s: stick,
        slip_s: slip,
        overshoot: m,
        zeta,
        underdamped,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::hunting_estimate;
    use crate::test_util::assert_close;

    #[test]
    fn reduces_to_eq11_without_overshoot_and_slip() {
        // zeta >= 1: M = 0 and no slip time, so the refined estimate is (11) exactly.
        let side = StictionSide {
            f_s_nm: 30.0,
            f_c_nm: 15.0,
        };
        let (r, kt, j, fv, kp, ki): (f64, f64, f64, f64, f64, f64) =
            (202.0, 0.81, 20.0, 30.0, 500.0, 4000.0);
        let kd = 2.0 * (j * r * kt * kp).sqrt() / (r * kt); // zeta > 1
        let h = hunting_refined(side, r, kt, j, fv, kp, ki, kd).unwrap();
        assert!(!h.underdamped);
        let p = hunting_estimate(side, r, kt, kp, ki, h.zeta).unwrap();
        assert_close("amplitude", h.amplitude_rad, p.amplitude_rad, 0.0, 1e-12);
        assert_close("period", h.period_s, p.period_s, 0.0, 1e-12);
    }

    #[test]
    fn overshoot_shortens_the_stuck_time() {
        let side = StictionSide {
            f_s_nm: 30.0,
            f_c_nm: 15.0,
        };
        let h = hunting_refined(side, 202.0, 0.81, 20.0, 0.0, 500.0, 4000.0, 0.0).unwrap();
        assert!(h.underdamped && h.overshoot > 0.9);
        let p = hunting_estimate(side, 202.0, 0.81, 500.0, 4000.0, h.zeta).unwrap();
        assert!(2.0 * h.stick_s < p.period_s);
        assert!(
            hunting_refined(
                StictionSide {
                    f_s_nm: 1.0,
                    f_c_nm: 1.0
                },
                1.0,
                1.0,
                1.0,
                0.0,
                1.0,
                1.0,
                0.0
            )
            .is_err()
        );
    }
}
