//! The plant as the integrator sees it: the state vector, the per-axis friction
//! mode, and the right-hand side of eq. (2) with friction (3) or (16) and the
//! disturbance torques of `azel_plant::disturbance` (imbalance, cable, extra).
//!
//! State vector `y` (SI): `[psi, theta, psi_dot, theta_dot, z_psi, z_theta,
//! phi_az, phi_el]`, where `z` are the LuGre bristle deflections (unused by the
//! other friction laws) and `phi` the inertial angles of the axes (the integrals of
//! their inertial rates: the pointing error of Fig. 11 under a zero rate setpoint).

use azel_plant::disturbance;
use azel_plant::dynamics::RigidBody;
use azel_plant::friction::{lugre, stribeck};
use azel_plant::{BaseState, BaseTrajectory, FrictionModel, PlatformParams};

/// Number of state components.
pub const N: usize = 8;
/// Index of the first angle (`psi`; `theta` follows).
pub const Q: usize = 0;
/// Index of the first rate.
pub const V: usize = 2;
/// Index of the first bristle deflection.
pub const Z: usize = 4;
/// Index of the first inertial angle.
pub const PHI: usize = 6;

/// `sin` and `cos` of the two axis angles near reference angles whose values are
/// known: by angle addition, with the increment's sine and cosine from their
/// series, exact to rounding for increments up to 0.01 rad (the series' next terms
/// are below 1e-23); beyond, evaluated directly. Within one integrator step the
/// angles move by far less, so the stages cost no trigonometric call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleTrig {
    angle0: [f64; 2],
    sin_cos0: [(f64, f64); 2],
}

impl AngleTrig {
    /// Reference values at the angles of `y`.
    #[inline]
    pub fn at(y: &[f64; N]) -> Self {
        AngleTrig {
            angle0: [y[Q], y[Q + 1]],
            sin_cos0: [y[Q].sin_cos(), y[Q + 1].sin_cos()],
        }
    }

    /// `(sin, cos)` of angle `i` (0: psi, 1: theta) at the value `angle`.
    #[inline]
    pub fn sin_cos(&self, i: usize, angle: f64) -> (f64, f64) {
        let d = angle - self.angle0[i];
        if d.abs() > 0.01 {
            return angle.sin_cos();
        }
        let d2 = d * d;
        let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        let cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
        let (s0, c0) = self.sin_cos0[i];
        (s0 * cd + c0 * sd, c0 * cd - s0 * sd)
    }
}

/// The friction state of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxisMode {
    /// Static friction holds the axis (static model only): velocity and
    /// acceleration are exactly zero and friction equals the net torque.
    Stuck,
    /// Moving in `direction` (`+1` or `-1`). The static law uses that side of
    /// eq. (3); for LuGre (whose law is continuous and follows the sign of `v`) the
    /// direction only marks the last located reversal, so the kink at `v = 0` falls
    /// on a step boundary.
    Sliding {
        /// `+1` or `-1`.
        direction: f64,
    },
}

impl AxisMode {
    /// The side of the friction curve in use.
    #[inline]
    pub fn direction(self) -> f64 {
        match self {
            AxisMode::Stuck => 0.0,
            AxisMode::Sliding { direction } => direction,
        }
    }
}

/// The plant: parameters and base motion, and the derivative of the state.
#[derive(Debug, Clone)]
pub struct PlantModel {
    /// The platform.
    pub params: PlatformParams,
    /// The vehicle's motion, ready to evaluate (PSD motion generated, logs read).
    pub base: BaseTrajectory,
}

impl PlantModel {
    /// The torque at each axis for amplifier commands (saturated), N m.
    #[inline]
    pub fn drive_torque_nm(&self, command_v: [f64; 2]) -> [f64; 2] {
        [
            self.params.azimuth.drive.torque_nm(command_v[0]),
            self.params.elevation.drive.torque_nm(command_v[1]),
        ]
    }

    /// The drive torque at the shaft angles of `y`, N m: the commanded torque
    /// `T` plus the actuator's ripple `T r sin(n_r q)` and cogging
    /// `A sin(n_c q)` (`azel_plant::actuator`; zero when both are off).
    #[inline]
    pub fn shaft_torque_nm(&self, y: &[f64; N], drive_nm: [f64; 2]) -> [f64; 2] {
        let a = [
            &self.params.azimuth.actuator,
            &self.params.elevation.actuator,
        ];
        [0, 1].map(|i| drive_nm[i] + a[i].ripple_torque_nm(y[Q + i], drive_nm[i]))
    }

    /// The shaft torque plus the disturbance torques (imbalance, cable, extra:
    /// `azel_plant::disturbance`) at `y` with the base in state `base`, N m.
    #[inline]
    pub fn applied_torque_nm(
        &self,
        y: &[f64; N],
        drive_nm: [f64; 2],
        base: &BaseState,
    ) -> [f64; 2] {
        let shaft = self.shaft_torque_nm(y, drive_nm);
        let d = [
            &self.params.azimuth.disturbance,
            &self.params.elevation.disturbance,
        ];
        if d[0].is_none() && d[1].is_none() {
            return shaft;
        }
        let tau = disturbance::torques_nm(d, [y[Q], y[Q + 1]], [y[V], y[V + 1]], base);
        [shaft[0] + tau[0], shaft[1] + tau[1]]
    }

    /// Net torque (drive with ripple and cogging, plus the disturbances, minus
    /// Coriolis/centrifugal) on each axis at state `y`, N m.
    #[inline]
    pub fn net_torque_nm(&self, y: &[f64; N], drive_nm: [f64; 2], base: &BaseState) -> [f64; 2] {
        RigidBody::at(&self.params.inertia, y[Q + 1], [y[V], y[V + 1]])
            .net_torque_nm(self.applied_torque_nm(y, drive_nm, base))
    }

    /// The LuGre relaxation rate `lambda` of each axis at `y` (0 for other laws), 1/s.
    #[inline]
    pub fn lugre_rates(&self, y: &[f64; N]) -> [f64; 2] {
        if self.params.friction_model != FrictionModel::Lugre {
            return [0.0; 2];
        }
        let axes = self.params.axes();
        [0, 1].map(|i| lugre::terms(&axes[i].friction, y[V + i], y[Z + i]).rate_per_s)
    }

    /// Friction torque on each axis at `y`, N m (for a stuck axis: the net torque it holds).
    pub fn friction_torque_nm(
        &self,
        y: &[f64; N],
        modes: &[AxisMode; 2],
        drive_nm: [f64; 2],
        base: &BaseState,
    ) -> [f64; 2] {
        let net = self.net_torque_nm(y, drive_nm, base);
        let axes = self.params.axes();
        [0, 1].map(|i| {
            let f = &axes[i].friction;
            let v = y[V + i];
            match (self.params.friction_model, modes[i]) {
                (FrictionModel::None, _) => 0.0,
                (FrictionModel::Static, AxisMode::Stuck) => net[i],
                (FrictionModel::Static, AxisMode::Sliding { direction }) => {
                    stribeck::sliding_torque_nm(f, direction, v)
                }
                (FrictionModel::Lugre, _) => lugre::terms(f, v, y[Z + i]).torque_nm,
            }
        })
    }

    /// The right-hand side `dy/dt` at time `t` (the base state at `t` is passed in,
    /// so the integrator evaluates the base motion once per distinct stage time).
    #[inline]
    pub fn derivative(
        &self,
        y: &[f64; N],
        modes: &[AxisMode; 2],
        drive_nm: [f64; 2],
        base: &BaseState,
    ) -> [f64; N] {
        self.derivative_with(y, modes, drive_nm, base, &AngleTrig::at(y))
    }

    /// As [`PlantModel::derivative`], with the angles' sines and cosines taken from
    /// `trig` (reference values near `y`'s angles).
    #[inline]
    pub fn derivative_with(
        &self,
        y: &[f64; N],
        modes: &[AxisMode; 2],
        drive_nm: [f64; 2],
        base: &BaseState,
        trig: &AngleTrig,
    ) -> [f64; N] {
        let rb = RigidBody::at_sin_cos(
            &self.params.inertia,
            trig.sin_cos(1, y[Q + 1]),
            [y[V], y[V + 1]],
        );
        let net = rb.net_torque_nm(self.applied_torque_nm(y, drive_nm, base));
        let axes = self.params.axes();
        let mut dy = [0.0; N];
        for i in 0..2 {
            let f = &axes[i].friction;
            let v = y[V + i];
            let (acc, z_dot) = match (self.params.friction_model, modes[i]) {
                (FrictionModel::None, _) => (net[i] / rb.inertia_kg_m2[i], 0.0),
                (FrictionModel::Static, AxisMode::Stuck) => (0.0, 0.0),
                (FrictionModel::Static, AxisMode::Sliding { direction }) => {
                    let tf = stribeck::sliding_torque_nm(f, direction, v);
                    ((net[i] - tf) / rb.inertia_kg_m2[i], 0.0)
                }
                (FrictionModel::Lugre, _) => {
                    let lt = lugre::terms(f, v, y[Z + i]);
                    ((net[i] - lt.torque_nm) / rb.inertia_kg_m2[i], lt.z_dot)
                }
            };
            dy[Q + i] = v;
            dy[V + i] = acc;
            dy[Z + i] = z_dot;
        }
        let w = base.projected_rates_sin_cos(trig.sin_cos(0, y[Q]));
        dy[PHI] = y[V] + w[0];
        dy[PHI + 1] = y[V + 1] + w[1];
        dy
    }

    /// The true inertial rate of each axis at `y` with the base in state `base`, rad/s.
    #[inline]
    pub fn inertial_rates_rad_s(&self, y: &[f64; N], base: &BaseState) -> [f64; 2] {
        let w = base.projected_rates_rad_s(y[Q]);
        [y[V] + w[0], y[V + 1] + w[1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_addition_matches_sin_cos_to_rounding() {
        let mut y = [0.0; N];
        for a0 in [-3.0, -0.4, 0.0, 0.4, 1.5, 2.9] {
            y[Q] = a0;
            y[Q + 1] = -a0;
            let t = AngleTrig::at(&y);
            for d in [
                -0.02, -0.01, -1e-3, -1e-7, 0.0, 1e-9, 1e-4, 0.005, 0.01, 0.5,
            ] {
                for (i, a) in [(0, a0 + d), (1, -a0 + d)] {
                    let (s, c) = t.sin_cos(i, a);
                    let (se, ce) = a.sin_cos();
                    assert!(
                        (s - se).abs() < 4e-16 && (c - ce).abs() < 4e-16,
                        "{a0} + {d}: {s} vs {se}, {c} vs {ce}"
                    );
                }
            }
        }
    }
}
