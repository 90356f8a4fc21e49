//! The first structural mode of one axis: a two-mass model (motor side and load
//! side joined by a torsional spring and damper), after Hilkert (IEEE CSM 2008)
//! and Masten (IEEE CSM 2008).
//!
//! ```text
//! J_m q_m'' = T_drive - F(q_m') - T_s          motor side (rotor and gears, at the axis)
//! J_l q''   = T_s - bias(q, q')                load side: eq. (2) with the shaft torque
//! T_s       = k (q_m - q) + c (q_m' - q')       shaft torque
//! ```
//!
//! - `J_m` is the motor-side inertia *reflected to the axis* (rotor inertia times
//!   `R^2` plus the gears'), kg m^2; `J_l` is the load's inertia as eq. (2) gives it
//!   (`I_yy2` for elevation, `J_psi(theta)` for azimuth: `plant.inertia` stays the
//!   one source of the load's inertia, so the table does not repeat it).
//! - `k` (N m/rad) and `c` (N m s/rad) are the shaft's torsional stiffness and
//!   damping at the axis. They are given in SI rather than as a mode frequency and
//!   damping ratio because the azimuth load inertia varies with elevation: one
//!   shaft has one `k`, but its mode moves with `theta`; the design report prints
//!   the frequencies and the damping ratio the pair implies ([`TwoMass`]).
//! - **Friction acts on the motor side**: the paper's friction is that of the
//!   motor bearings, the gear mesh and the seals, all before the compliance (the
//!   output shaft and the payload's structure), and the breakaway and stick of
//!   the motor-side mass are what the current loop "feels".
//! - The gyro sits on the load (it measures the payload's inertial rate); the
//!   encoder and the tachometer are on the side [`SensorSide`] names (a motor
//!   encoder or tachometer sees the motor side, one on the axis sees the load).
//!
//! The transfer from drive torque to motor rate,
//! `q_m'/T = (J_l s^2 + c s + k) / (s (J_m J_l s^2 + c (J_m + J_l) s + k (J_m + J_l)))`,
//! has its anti-resonance (zeros) at `w_a = sqrt(k / J_l)` and its resonance
//! (poles) at `w_r = sqrt(k (1/J_m + 1/J_l))`; the load sees only the poles.
//! Without the table an axis is rigid (today's eq. (2)).

use serde::{Deserialize, Serialize};

use crate::ParamError;
use crate::check::{in_range, positive};

/// The largest damping ratio of the free mode accepted, `zeta = c / (2 sqrt(k J_r))`
/// with `1/J_r = 1/J_m + 1/J_l`: a structural mode is lightly damped; at 0.9 and
/// above there is no resonance to speak of (and the integrator's exact torsional
/// update needs the complex pair, [`MAX_DAMPING_RATIO`] below 1).
pub const MAX_DAMPING_RATIO: f64 = 0.9;

/// The stiffest shaft accepted, N m/rad: 1e12 N m/rad on a 1 kg m^2 motor side is
/// a mode near 160 kHz, far above any control rate (a typo, not a shaft).
pub const MAX_STIFFNESS_NM_PER_RAD: f64 = 1.0e12;

/// Which side of the compliance a relative sensor (encoder, tachometer) reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SensorSide {
    /// On the motor (or before the gears, referred to the axis).
    #[default]
    Motor,
    /// On the load (the axis itself, after the compliance).
    Load,
}

impl SensorSide {
    /// The name as files spell it.
    pub fn name(self) -> &'static str {
        match self {
            SensorSide::Motor => "motor",
            SensorSide::Load => "load",
        }
    }
}

/// The two-mass model of one axis (`[plant.elevation.resonance]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resonance {
    /// `J_m`: motor-side inertia reflected to the axis (rotor times `R^2`, plus
    /// the gears), kg m^2; `> 0`.
    pub motor_inertia_kg_m2: f64,
    /// `k`: torsional stiffness between motor side and load, N m/rad; `> 0`.
    pub stiffness_nm_per_rad: f64,
    /// `c`: torsional damping, N m s/rad; `>= 0`, with the free mode's damping
    /// ratio at most [`MAX_DAMPING_RATIO`].
    #[serde(default)]
    pub damping_nm_s_per_rad: f64,
    /// Where the encoder reads the angle (default: the motor).
    #[serde(default)]
    pub encoder: SensorSide,
    /// Where the tachometer reads the rate (default: the motor).
    #[serde(default)]
    pub tachometer: SensorSide,
}

/// The mode of a two-mass axis at one load inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoMass {
    /// `J_m`, kg m^2.
    pub motor_inertia_kg_m2: f64,
    /// `J_l`, kg m^2.
    pub load_inertia_kg_m2: f64,
    /// `k`, N m/rad.
    pub stiffness_nm_per_rad: f64,
    /// `c`, N m s/rad.
    pub damping_nm_s_per_rad: f64,
}

impl TwoMass {
    /// `w_a = sqrt(k / J_l)`: the anti-resonance of the motor-side response (the
    /// load's natural frequency with the motor held), rad/s.
    pub fn anti_resonance_rad_s(&self) -> f64 {
        (self.stiffness_nm_per_rad / self.load_inertia_kg_m2).sqrt()
    }

    /// `w_r = sqrt(k (1/J_m + 1/J_l))`: the free mode, rad/s.
    pub fn resonance_rad_s(&self) -> f64 {
        (self.stiffness_nm_per_rad * self.inverse_reduced_inertia()).sqrt()
    }

    /// `1/J_m + 1/J_l`, 1/(kg m^2).
    pub fn inverse_reduced_inertia(&self) -> f64 {
        1.0 / self.motor_inertia_kg_m2 + 1.0 / self.load_inertia_kg_m2
    }

    /// The free mode's damping ratio `zeta = c (1/J_m + 1/J_l) / (2 w_r)`.
    pub fn damping_ratio(&self) -> f64 {
        self.damping_nm_s_per_rad * self.inverse_reduced_inertia() / (2.0 * self.resonance_rad_s())
    }

    /// The anti-resonance's damping ratio `zeta_a = c / (2 sqrt(k J_l))` (of the
    /// zeros `J_l s^2 + c s + k`).
    pub fn anti_resonance_damping_ratio(&self) -> f64 {
        self.damping_nm_s_per_rad
            / (2.0 * (self.stiffness_nm_per_rad * self.load_inertia_kg_m2).sqrt())
    }
}

impl Resonance {
    /// The mode at load inertia `load_inertia_kg_m2`.
    pub fn at_load(&self, load_inertia_kg_m2: f64) -> TwoMass {
        TwoMass {
            motor_inertia_kg_m2: self.motor_inertia_kg_m2,
            load_inertia_kg_m2,
            stiffness_nm_per_rad: self.stiffness_nm_per_rad,
            damping_nm_s_per_rad: self.damping_nm_s_per_rad,
        }
    }

    /// Checks the fields; `min_load_inertia_kg_m2` is the smallest load inertia
    /// the axis takes (it gives the free mode its largest damping ratio). Fields
    /// are named relative to the table.
    ///
    /// # Errors
    /// [`ParamError`] naming the field, its value and the allowed range.
    pub fn validate(&self, min_load_inertia_kg_m2: f64) -> Result<(), ParamError> {
        positive("motor_inertia_kg_m2", self.motor_inertia_kg_m2)?;
        in_range(
            "stiffness_nm_per_rad",
            self.stiffness_nm_per_rad,
            f64::MIN_POSITIVE,
            MAX_STIFFNESS_NM_PER_RAD,
            "N m/rad (> 0)",
        )?;
        let m = self.at_load(min_load_inertia_kg_m2);
        // c at the largest allowed damping ratio, for the message.
        let c_max = MAX_DAMPING_RATIO * 2.0 * m.resonance_rad_s() / m.inverse_reduced_inertia();
        in_range(
            "damping_nm_s_per_rad",
            self.damping_nm_s_per_rad,
            0.0,
            c_max,
            &format!(
                "N m s/rad (a free-mode damping ratio c (1/J_m + 1/J_l) / (2 w_r) of at most \
                 {MAX_DAMPING_RATIO} at the smallest load inertia {min_load_inertia_kg_m2} kg m^2)"
            ),
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shaft() -> Resonance {
        Resonance {
            motor_inertia_kg_m2: 5.0,
            stiffness_nm_per_rad: 2.0e5,
            damping_nm_s_per_rad: 20.0,
            encoder: SensorSide::Motor,
            tachometer: SensorSide::Motor,
        }
    }

    /// The roots of `J_m J_l s^2 + c (J_m + J_l) s + k (J_m + J_l)` have modulus
    /// `w_r` and real part `-zeta w_r`: check both definitions against the quadratic.
    #[test]
    fn mode_matches_the_characteristic_quadratic() {
        let m = shaft().at_load(20.0);
        let (jm, jl, k, c) = (5.0, 20.0, 2.0e5, 20.0);
        let (a2, a1, a0) = (jm * jl, c * (jm + jl), k * (jm + jl));
        // Complex pair: |s|^2 = a0 / a2, Re s = -a1 / (2 a2).
        assert!((m.resonance_rad_s().powi(2) - a0 / a2).abs() < 1e-9 * a0 / a2);
        let re = -a1 / (2.0 * a2);
        assert!((m.damping_ratio() * m.resonance_rad_s() + re).abs() < 1e-12);
        assert!((m.anti_resonance_rad_s() - (k / jl).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn bad_fields_are_named() {
        let mut r = shaft();
        r.motor_inertia_kg_m2 = 0.0;
        assert_eq!(r.validate(20.0).unwrap_err().field, "motor_inertia_kg_m2");
        let mut r = shaft();
        r.stiffness_nm_per_rad = f64::INFINITY;
        assert_eq!(r.validate(20.0).unwrap_err().field, "stiffness_nm_per_rad");
        let mut r = shaft();
        r.damping_nm_s_per_rad = 1.0e5;
        let e = r.validate(20.0).unwrap_err();
        assert_eq!(e.field, "damping_nm_s_per_rad");
        assert!(e.allowed.contains("0.9"), "{}", e.allowed);
        shaft().validate(20.0).unwrap();
    }
}
