//! Rigid-body dynamics of the 2-DOF platform, eq. (2).
//!
//! From the kinetic energy (eq. 1 with the erratum of NOTES.md)
//! `T = 1/2 psi_dot^2 (I_zz1 + I_xx2 sin^2 theta + I_zz2 cos^2 theta) + 1/2 I_yy2 theta_dot^2`,
//! Lagrange's equations give eq. (2):
//!
//! ```text
//! J_psi(theta) psi_ddot + psi_dot theta_dot sin(2 theta) (I_xx2 - I_zz2) + F_psi = tau_psi
//! I_yy2 theta_ddot - 1/2 psi_dot^2 sin(2 theta) (I_xx2 - I_zz2)      + F_theta = tau_theta
//! ```
//!
//! The mass matrix is diagonal, so an axis that sticks (zero velocity and
//! acceleration) exerts no reaction on the other: the coupling terms of a stuck
//! axis vanish with its velocity. The head is spring-balanced: no gravity (paper,
//! Section 2). The base motion does not enter here (the paper's reading, NOTES.md).

use crate::params::Inertia;

/// The configuration-dependent terms of eq. (2) at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Inertia of each axis, `[J_psi(theta), I_yy2]`, kg m^2.
    pub inertia_kg_m2: [f64; 2],
    /// Velocity-dependent (Coriolis and centrifugal) torques on the left side of
    /// eq. (2), N m: `[psi_dot theta_dot sin2theta dI, -1/2 psi_dot^2 sin2theta dI]`.
    pub bias_nm: [f64; 2],
}

impl RigidBody {
    /// Evaluates eq. (2)'s terms at elevation `theta` and rates `rates = [psi_dot, theta_dot]`.
    #[inline]
    pub fn at(inertia: &Inertia, theta_rad: f64, rates_rad_s: [f64; 2]) -> Self {
        Self::at_sin_cos(inertia, theta_rad.sin_cos(), rates_rad_s)
    }

    /// As [`RigidBody::at`] with `(sin theta, cos theta)` given (an integrator that
    /// already has them saves the evaluation).
    #[inline]
    pub fn at_sin_cos(inertia: &Inertia, (s, c): (f64, f64), rates_rad_s: [f64; 2]) -> Self {
        let d = inertia.ixx2_kg_m2 - inertia.izz2_kg_m2;
        let s2 = 2.0 * s * c;
        let [psi_dot, theta_dot] = rates_rad_s;
        RigidBody {
            inertia_kg_m2: [inertia.azimuth_kg_m2_sin_cos((s, c)), inertia.iyy2_kg_m2],
            bias_nm: [
                psi_dot * theta_dot * s2 * d,
                -0.5 * psi_dot * psi_dot * s2 * d,
            ],
        }
    }

    /// The torque on each axis from the drive and the rigid-body coupling, before
    /// friction: `tau - bias`, N m. An axis sticks while this stays within its breakaway torque.
    #[inline]
    pub fn net_torque_nm(&self, drive_torque_nm: [f64; 2]) -> [f64; 2] {
        [
            drive_torque_nm[0] - self.bias_nm[0],
            drive_torque_nm[1] - self.bias_nm[1],
        ]
    }
}

/// Kinetic energy `T` of eq. (1) (corrected), J.
pub fn kinetic_energy_j(inertia: &Inertia, theta_rad: f64, rates_rad_s: [f64; 2]) -> f64 {
    let [psi_dot, theta_dot] = rates_rad_s;
    0.5 * inertia.azimuth_kg_m2(theta_rad) * psi_dot * psi_dot
        + 0.5 * inertia.iyy2_kg_m2 * theta_dot * theta_dot
}

/// Azimuth angular momentum `J_psi(theta) psi_dot`, conserved without azimuth torque, N m s.
pub fn azimuth_momentum_nms(inertia: &Inertia, theta_rad: f64, psi_dot_rad_s: f64) -> f64 {
    inertia.azimuth_kg_m2(theta_rad) * psi_dot_rad_s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PlatformParams;

    /// Eq. (2) must follow from the Lagrangian: check the coupling terms against
    /// numerical derivatives of `T` (d/dt dT/dq_dot - dT/dq).
    #[test]
    fn coupling_terms_follow_from_the_lagrangian() {
        let i = PlatformParams::default().inertia;
        let (theta, rates) = (0.4, [0.5, 0.3]);
        let h = 1e-6;
        // dT/dtheta
        let dt_dtheta = (kinetic_energy_j(&i, theta + h, rates)
            - kinetic_energy_j(&i, theta - h, rates))
            / (2.0 * h);
        let rb = RigidBody::at(&i, theta, rates);
        // theta equation: I_yy theta_ddot - dT/dtheta = tau  => bias_theta = -dT/dtheta
        assert!(
            (rb.bias_nm[1] + dt_dtheta).abs() < 1e-8,
            "{} vs {}",
            rb.bias_nm[1],
            -dt_dtheta
        );
        // psi equation: d/dt (J psi_dot) = J psi_ddot + dJ/dtheta theta_dot psi_dot
        let dj = (i.azimuth_kg_m2(theta + h) - i.azimuth_kg_m2(theta - h)) / (2.0 * h);
        assert!((rb.bias_nm[0] - dj * rates[1] * rates[0]).abs() < 1e-8);
    }
}
