//! Platform parameters: the paper's table (Section 4) as read in `NOTES.md`, and a
//! documented default for every parameter the paper omits.
//!
//! All values are SI at the load side of the gears: inertias in kg m^2, friction
//! torques in N m at the axis, viscous coefficients in N m s/rad, Stribeck
//! coefficients `B` in s/rad (the Stribeck speed is `1/B`), LuGre stiffness in
//! N m/rad and damping in N m s/rad. The command `u` is in volts; the torque at the
//! axis is `R * K_tau * sat(u)` (NOTES.md, "Units").
//!
//! Defaults the paper does not give, and why:
//! - amplifier limit +-10 V (a common servo-amplifier input range);
//! - Stribeck coefficients `B_1 = B_2 = 1000 s/rad` (Stribeck speed 1 mrad/s): NOTES.md
//!   asks for a sharp drop so that the fine position controller hunts as in Fig. 9;
//! - LuGre stiffness `sigma_0 = 1e6 N m/rad`: the presliding deflection at breakaway
//!   `F_s / sigma_0` is at most 0.06 mrad, well inside the 0.2 mrad spec;
//! - LuGre damping `sigma_1`: about half of critical damping of the presliding
//!   spring, `sigma_1 ~ sqrt(sigma_0 J)` (6000 N m s/rad azimuth, 4500 elevation);
//! - gyro natural frequency 30 Hz and damping 0.7 (a tactical rate gyro whose lag
//!   makes a single high-gain loop unstable, as Section 3.2 says);
//! - ideal tachometers and encoders (the seam for noise and quantization is there).

use serde::{Deserialize, Serialize};

use crate::ParamError;
use crate::check::{non_negative, positive};

/// Index of the azimuth axis in `[_; 2]` arrays.
pub const AZ: usize = 0;
/// Index of the elevation axis in `[_; 2]` arrays.
pub const EL: usize = 1;
/// Axis names, in index order, as they appear in files and reports.
pub const AXIS_NAMES: [&str; 2] = ["azimuth", "elevation"];

/// Inertias of the two bodies of eq. (1)-(2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// `I_zz1`: azimuth body about the azimuth axis, kg m^2.
    pub izz1_kg_m2: f64,
    /// `I_zz2`: head about its z axis, kg m^2.
    pub izz2_kg_m2: f64,
    /// `I_xx2`: head about its x axis, kg m^2.
    pub ixx2_kg_m2: f64,
    /// `I_yy2`: head about the elevation axis, kg m^2.
    pub iyy2_kg_m2: f64,
}

impl Inertia {
    /// The azimuth inertia of eq. (2), `I_zz1 + I_xx2 sin^2(theta) + I_zz2 cos^2(theta)`, kg m^2.
    pub fn azimuth_kg_m2(&self, theta_rad: f64) -> f64 {
        self.azimuth_kg_m2_sin_cos(theta_rad.sin_cos())
    }

    /// [`Inertia::azimuth_kg_m2`] from the elevation's `(sin, cos)`, kg m^2:
    /// `I_zz1 + I_xx2 sin^2 theta + I_zz2 cos^2 theta` (eq. 2).
    #[inline]
    pub fn azimuth_kg_m2_sin_cos(&self, (s, c): (f64, f64)) -> f64 {
        self.izz1_kg_m2 + self.ixx2_kg_m2 * s * s + self.izz2_kg_m2 * c * c
    }

    /// The largest azimuth inertia over all elevations, kg m^2 (`J_max` of eq. 6).
    pub fn azimuth_max_kg_m2(&self) -> f64 {
        self.izz1_kg_m2 + self.ixx2_kg_m2.max(self.izz2_kg_m2)
    }

    /// The smallest azimuth inertia over all elevations, kg m^2.
    pub fn azimuth_min_kg_m2(&self) -> f64 {
        self.izz1_kg_m2 + self.ixx2_kg_m2.min(self.izz2_kg_m2)
    }

    /// The largest inertia of each axis, `[J_psi,max, I_yy2]`, kg m^2.
    pub fn max_kg_m2(&self) -> [f64; 2] {
        [self.azimuth_max_kg_m2(), self.iyy2_kg_m2]
    }
}

/// One direction of motion of the asymmetric Stribeck curve, eq. (3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StribeckSide {
    /// `F_v`: viscous coefficient, N m s/rad.
    pub viscous_nm_s_per_rad: f64,
    /// `F_c`: Coulomb level (a magnitude), N m.
    pub coulomb_nm: f64,
    /// `F_s`: static (breakaway) level (a magnitude, `>= F_c`), N m.
    pub static_nm: f64,
    /// `B`: Stribeck coefficient, s/rad; the Stribeck speed is `1/B`.
    pub stribeck_s_per_rad: f64,
}

impl StribeckSide {
    /// The Stribeck magnitude `g(v) = F_c + (F_s - F_c) exp(-B |v|)`, N m (eq. 3 and 16
    /// with the positive `g` of NOTES.md).
    #[inline]
    pub fn stribeck_nm(&self, speed_rad_s: f64) -> f64 {
        self.coulomb_nm
            + (self.static_nm - self.coulomb_nm) * (-self.stribeck_s_per_rad * speed_rad_s).exp()
    }
}

/// LuGre bristle parameters of eq. (16).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LuGreParams {
    /// `sigma_0`: bristle stiffness, N m/rad.
    pub sigma0_nm_per_rad: f64,
    /// `sigma_1`: bristle damping, N m s/rad.
    pub sigma1_nm_s_per_rad: f64,
}

/// The friction of one axis: both directions of the Stribeck curve and the LuGre
/// bristle parameters (used when the scenario selects LuGre).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisFriction {
    /// Coefficients for positive velocity (`F_v+`, `F_c+`, `F_s+`, `B_1`).
    pub positive: StribeckSide,
    /// Coefficients for negative velocity (`F_v-`, `F_c-`, `F_s-`, `B_2`), magnitudes.
    pub negative: StribeckSide,
    /// LuGre bristle parameters.
    pub lugre: LuGreParams,
}

impl AxisFriction {
    /// The side of the curve for a direction of motion (`+1` or `-1`).
    #[inline]
    pub fn side(&self, direction: f64) -> &StribeckSide {
        if direction >= 0.0 {
            &self.positive
        } else {
            &self.negative
        }
    }

    /// The smallest viscous coefficient of the two directions, N m s/rad (`F_v,min` of eq. 6).
    pub fn viscous_min(&self) -> f64 {
        self.positive
            .viscous_nm_s_per_rad
            .min(self.negative.viscous_nm_s_per_rad)
    }
}

/// Gear, motor and amplifier of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisDrive {
    /// `R`: gear ratio (motor turns per axis turn).
    pub gear_ratio: f64,
    /// `K_tau`: motor torque per amplifier volt, N m/V (motor side).
    pub torque_constant_nm_per_v: f64,
    /// Amplifier input limit (symmetric), V.
    pub amplifier_limit_v: f64,
}

impl AxisDrive {
    /// Torque at the axis per volt, `R K_tau`, N m/V.
    #[inline]
    pub fn axis_torque_per_volt(&self) -> f64 {
        self.gear_ratio * self.torque_constant_nm_per_v
    }

    /// Torque at the axis for a command, `R K_tau sat(u)`, N m.
    #[inline]
    pub fn torque_nm(&self, command_v: f64) -> f64 {
        let lim = self.amplifier_limit_v;
        self.axis_torque_per_volt() * command_v.clamp(-lim, lim)
    }

    /// The largest torque the axis can produce, N m.
    pub fn max_torque_nm(&self) -> f64 {
        self.axis_torque_per_volt() * self.amplifier_limit_v
    }
}

/// One axis: its drive, its actuator's non-idealities, its friction and its
/// structural mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisParams {
    /// Gear, motor and amplifier.
    pub drive: AxisDrive,
    /// Command resolution, current loop, torque ripple and cogging (default: ideal).
    #[serde(default)]
    pub actuator: crate::actuator::ActuatorParams,
    /// Friction coefficients.
    pub friction: AxisFriction,
    /// The axis's first structural mode (two-mass model, [`crate::resonance`]);
    /// unset: a rigid axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resonance: Option<crate::resonance::Resonance>,
    /// Imbalance, cable restraint and extra torque (default: none, the paper's
    /// spring-balanced head).
    #[serde(
        default,
        skip_serializing_if = "crate::disturbance::AxisDisturbance::is_none"
    )]
    pub disturbance: crate::disturbance::AxisDisturbance,
}

impl AxisParams {
    /// The steady speed the axis reaches at full command in each direction,
    /// `(R K_tau u_max - F_c) / F_v` (static model, beyond the Stribeck region), rad/s.
    /// The smaller of the two directions is the axis's reachable rate.
    pub fn reachable_rate_rad_s(&self) -> f64 {
        let t = self.drive.max_torque_nm();
        let side = |s: &StribeckSide| {
            if s.viscous_nm_s_per_rad > 0.0 {
                ((t - s.coulomb_nm) / s.viscous_nm_s_per_rad).max(0.0)
            } else {
                f64::INFINITY
            }
        };
        side(&self.friction.positive).min(side(&self.friction.negative))
    }
}

/// Which friction law acts on the axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FrictionModel {
    /// No friction at all (for energy checks and identification).
    None,
    /// The static asymmetric Stribeck model (3) with exact stick/slip.
    #[default]
    Static,
    /// The asymmetric LuGre model (16) with positive `g` (NOTES.md).
    Lugre,
}

impl FrictionModel {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            FrictionModel::None => "none",
            FrictionModel::Static => "static",
            FrictionModel::Lugre => "lugre",
        }
    }
}

/// The mechanical platform: inertias, friction law and both axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformParams {
    /// The friction law for both axes.
    pub friction_model: FrictionModel,
    /// Inertias of eq. (2).
    pub inertia: Inertia,
    /// The azimuth axis (psi).
    pub azimuth: AxisParams,
    /// The elevation axis (theta).
    pub elevation: AxisParams,
}

impl PlatformParams {
    /// The paper's platform (Section 4 table, read as in NOTES.md) with the documented
    /// defaults for what the paper omits, and the given friction law.
    pub fn paper(friction_model: FrictionModel) -> Self {
        let side = |fv: f64, fc: f64, fs: f64| StribeckSide {
            viscous_nm_s_per_rad: fv,
            coulomb_nm: fc,
            static_nm: fs,
            stribeck_s_per_rad: 1000.0,
        };
        PlatformParams {
            friction_model,
            inertia: Inertia {
                izz1_kg_m2: 16.0,
                izz2_kg_m2: 13.0,
                ixx2_kg_m2: 25.0,
                iyy2_kg_m2: 20.0,
            },
            azimuth: AxisParams {
                drive: AxisDrive {
                    gear_ratio: 108.0,
                    torque_constant_nm_per_v: 1.335,
                    amplifier_limit_v: 10.0,
                },
                actuator: Default::default(),
                resonance: None,
                disturbance: Default::default(),
                friction: AxisFriction {
                    positive: side(61.0, 5.0, 6.0),
                    negative: side(39.0, 50.0, 52.0),
                    lugre: LuGreParams {
                        sigma0_nm_per_rad: 1.0e6,
                        sigma1_nm_s_per_rad: 6000.0,
                    },
                },
            },
            elevation: AxisParams {
                drive: AxisDrive {
                    gear_ratio: 202.0,
                    torque_constant_nm_per_v: 0.81,
                    amplifier_limit_v: 10.0,
                },
                actuator: Default::default(),
                resonance: None,
                disturbance: Default::default(),
                friction: AxisFriction {
                    positive: side(30.0, 15.0, 30.0),
                    negative: side(59.0, 31.0, 60.0),
                    lugre: LuGreParams {
                        sigma0_nm_per_rad: 1.0e6,
                        sigma1_nm_s_per_rad: 4500.0,
                    },
                },
            },
        }
    }

    /// The largest inertia each axis drives as a rigid body, kg m^2: the load's
    /// ([`Inertia::max_kg_m2`]) plus a two-mass axis's motor side (below its
    /// mode the shaft moves both as one).
    pub fn rigid_max_inertia_kg_m2(&self) -> [f64; 2] {
        let mut j = self.inertia.max_kg_m2();
        for (j, a) in j.iter_mut().zip(self.axes()) {
            if let Some(r) = &a.resonance {
                *j += r.motor_inertia_kg_m2;
            }
        }
        j
    }

    /// Both axes in index order ([`AZ`], [`EL`]).
    pub fn axes(&self) -> [&AxisParams; 2] {
        [&self.azimuth, &self.elevation]
    }

    /// Checks that every parameter is physical. The error names the field path
    /// (relative to the platform), the value and what is allowed.
    pub fn validate(&self) -> Result<(), ParamError> {
        let i = &self.inertia;
        positive("inertia.izz1_kg_m2", i.izz1_kg_m2)?;
        positive("inertia.izz2_kg_m2", i.izz2_kg_m2)?;
        positive("inertia.ixx2_kg_m2", i.ixx2_kg_m2)?;
        positive("inertia.iyy2_kg_m2", i.iyy2_kg_m2)?;
        let min_loads = [i.azimuth_min_kg_m2(), i.iyy2_kg_m2];
        for ((name, axis), min_load) in AXIS_NAMES.iter().zip(self.axes()).zip(min_loads) {
            let d = &axis.drive;
            positive(&format!("{name}.drive.gear_ratio"), d.gear_ratio)?;
            positive(
                &format!("{name}.drive.torque_constant_nm_per_v"),
                d.torque_constant_nm_per_v,
            )?;
            positive(
                &format!("{name}.drive.amplifier_limit_v"),
                d.amplifier_limit_v,
            )?;
            axis.actuator
                .validate()
                .map_err(|e| e.prefixed(&format!("{name}.actuator")))?;
            axis.disturbance
                .validate()
                .map_err(|e| e.prefixed(&format!("{name}.disturbance")))?;
            for (side_name, s) in [
                ("positive", &axis.friction.positive),
                ("negative", &axis.friction.negative),
            ] {
                let p = format!("{name}.friction.{side_name}");
                non_negative(&format!("{p}.viscous_nm_s_per_rad"), s.viscous_nm_s_per_rad)?;
                non_negative(&format!("{p}.coulomb_nm"), s.coulomb_nm)?;
                non_negative(&format!("{p}.static_nm"), s.static_nm)?;
                non_negative(&format!("{p}.stribeck_s_per_rad"), s.stribeck_s_per_rad)?;
                if s.static_nm < s.coulomb_nm {
                    return Err(ParamError::new(
                        format!("{p}.static_nm"),
                        s.static_nm,
                        format!(
                            "a static level F_s >= the Coulomb level F_c = {} N m",
                            s.coulomb_nm
                        ),
                    ));
                }
            }
            if let Some(r) = &axis.resonance {
                r.validate(min_load)
                    .map_err(|e| e.prefixed(&format!("{name}.resonance")))?;
            }
            let l = &axis.friction.lugre;
            positive(
                &format!("{name}.friction.lugre.sigma0_nm_per_rad"),
                l.sigma0_nm_per_rad,
            )?;
            non_negative(
                &format!("{name}.friction.lugre.sigma1_nm_s_per_rad"),
                l.sigma1_nm_s_per_rad,
            )?;
        }
        Ok(())
    }
}

impl Default for PlatformParams {
    fn default() -> Self {
        Self::paper(FrictionModel::Static)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_platform_is_valid_and_matches_the_table() {
        let p = PlatformParams::paper(FrictionModel::Lugre);
        p.validate().unwrap();
        assert_eq!(p.inertia.azimuth_max_kg_m2(), 41.0);
        assert_eq!(p.inertia.azimuth_min_kg_m2(), 29.0);
        assert!((p.inertia.azimuth_kg_m2(0.0) - 29.0).abs() < 1e-12);
        assert!((p.inertia.azimuth_kg_m2(std::f64::consts::FRAC_PI_2) - 41.0).abs() < 1e-12);
        assert!((p.azimuth.drive.axis_torque_per_volt() - 144.18).abs() < 1e-9);
    }

    #[test]
    fn static_below_coulomb_is_refused() {
        let mut p = PlatformParams::default();
        p.elevation.friction.negative.static_nm = 10.0;
        let e = p.validate().unwrap_err();
        assert_eq!(e.field, "elevation.friction.negative.static_nm");
    }

    #[test]
    fn non_finite_and_negative_inertia_are_refused() {
        let mut p = PlatformParams::default();
        p.inertia.iyy2_kg_m2 = -1.0;
        assert_eq!(p.validate().unwrap_err().field, "inertia.iyy2_kg_m2");
        p.inertia.iyy2_kg_m2 = f64::NAN;
        assert_eq!(p.validate().unwrap_err().field, "inertia.iyy2_kg_m2");
    }
}
