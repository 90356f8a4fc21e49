//! The plant as the integrator sees it: the state vector, the per-axis friction
//! mode, and the right-hand side of eq. (2) with friction (3) or (16) and the
//! disturbance torques of `azel_plant::disturbance` (imbalance, cable, extra).
//!
//! State vector `y` (SI): `[psi, theta, psi_dot, theta_dot, z_psi, z_theta,
//! phi_az, phi_el, qm_az, qm_el, vm_az, vm_el]`, where `z` are the LuGre bristle
//! deflections (unused by the other friction laws), `phi` the inertial angles of
//! the axes (the integrals of their inertial rates: the pointing error of Fig. 11
//! under a zero rate setpoint), and `qm`, `vm` the motor-side angle and rate of a
//! two-mass axis (`azel_plant::resonance`; zero and unused on a rigid axis).
//!
//! On a two-mass axis `psi`/`theta` and their rates are the *load's* (what eq. (2)
//! couples, what the gyro and the pointing error see); the drive, its ripple and
//! cogging, and friction act on the motor side, which the shaft torque
//! `T_s = k (q_m - q) + c (q_m' - q')` joins to the load. The friction mode and
//! its events follow the motor-side rate ([`PlantModel::friction_rate_index`]).
//! A rigid axis computes exactly what it did before the two-mass model existed
//! (the same operations in the same order: bit-identical, `tests/resonance.rs`).

use azel_plant::base_motion::small_sin_cos;
use azel_plant::disturbance::{self, StopContact};
use azel_plant::dynamics::RigidBody;
use azel_plant::friction::{lugre, stribeck};
use azel_plant::{BaseState, BaseTrajectory, FrictionModel, PlatformParams, Resonance, SensorSide};

/// Number of state components.
pub const N: usize = 12;
/// Index of the first angle (`psi`; `theta` follows).
pub const Q: usize = 0;
/// Index of the first rate.
pub const V: usize = 2;
/// Index of the first bristle deflection.
pub const Z: usize = 4;
/// Index of the first inertial angle.
pub const PHI: usize = 6;
/// Index of the first motor-side angle (two-mass axes).
pub const QM: usize = 8;
/// Index of the first motor-side rate (two-mass axes).
pub const VM: usize = 10;

/// `sin` and `cos` of the two axis angles near reference angles whose values are
/// known: by angle addition, with the increment's sine and cosine from their
/// series, exact to rounding for increments up to 0.01 rad (the series' next terms
/// are below 1e-23); beyond, evaluated directly. Within one integrator step the
/// angles move by far less, so the stages cost no trigonometric call.
///
/// The same holds for the actuator's ripple and cogging harmonics `sin(n q)`
/// ([`AngleTrig::with_harmonics`]): the increment is `n (q - q_0)`, up to 0.1 rad
/// by a longer series (next terms below 1e-22), so a stage costs no `sin` for
/// them either (four `sin_cos` per step instead of sixteen `sin`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleTrig {
    angle0: [f64; 2],
    sin_cos0: [(f64, f64); 2],
    /// Per axis, `[ripple, cogging]`: cycles per revolution `n` and
    /// `(sin, cos)(n q_0)` (`n = 0`: the term is off).
    harmonics: [[(f64, (f64, f64)); 2]; 2],
}

/// `sin` of an increment `d` with `|d| <= 0.1` from its series to `d^13`
/// (the next term, `d^15/15!`, is below 1e-27); Horner in `d^2` with the
/// reciprocal factorials as constants (multiplications only).
#[inline]
fn small_sin_wide(d: f64) -> f64 {
    const C: [f64; 7] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
    ];
    let d2 = d * d;
    let mut p = C[6];
    for c in C[..6].iter().rev() {
        p = p * d2 + c;
    }
    d * p
}

/// `cos` of an increment `d` with `|d| <= 0.1` from its series to `d^14`.
#[inline]
fn small_cos_wide(d: f64) -> f64 {
    const C: [f64; 8] = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
    ];
    let d2 = d * d;
    let mut p = C[7];
    for c in C[..7].iter().rev() {
        p = p * d2 + c;
    }
    p
}

impl AngleTrig {
    /// Reference values at the angles of `y`.
    #[inline]
    pub fn at(y: &[f64; N]) -> Self {
        AngleTrig {
            angle0: [y[Q], y[Q + 1]],
            sin_cos0: [y[Q].sin_cos(), y[Q + 1].sin_cos()],
            harmonics: [[(0.0, (0.0, 1.0)); 2]; 2],
        }
    }

    /// Reference values at the angles of `y`, with the ripple and cogging
    /// harmonics of `params`' actuators (those with a non-zero amplitude).
    #[inline]
    pub fn with_harmonics(y: &[f64; N], params: &PlatformParams) -> Self {
        let mut t = Self::at(y);
        for (i, axis) in params.axes().iter().enumerate() {
            let a = &axis.actuator;
            let on = [
                (a.torque_ripple_fraction, a.torque_ripple_cycles_per_rev),
                (a.cogging_amplitude_nm, a.cogging_cycles_per_rev),
            ];
            for (h, (amplitude, n)) in on.into_iter().enumerate() {
                if amplitude > 0.0 && n != 0.0 {
                    t.harmonics[i][h] = (n, (n * y[Q + i]).sin_cos());
                }
            }
        }
        t
    }

    /// `sin(n q)` of harmonic `h` (0: ripple, 1: cogging) of axis `i` at `angle`.
    #[inline]
    pub fn harmonic_sin(&self, i: usize, h: usize, angle: f64) -> f64 {
        let (n, (s0, c0)) = self.harmonics[i][h];
        if n == 0.0 {
            return 0.0;
        }
        let d = n * (angle - self.angle0[i]);
        if d.abs() > 0.1 {
            return (n * angle).sin();
        }
        s0 * small_cos_wide(d) + c0 * small_sin_wide(d)
    }

    /// `(sin, cos)` of angle `i` (0: psi, 1: theta) at the value `angle`.
    #[inline]
    pub fn sin_cos(&self, i: usize, angle: f64) -> (f64, f64) {
        let d = angle - self.angle0[i];
        if d.abs() > 0.01 {
            return angle.sin_cos();
        }
        let (sd, cd) = small_sin_cos(d);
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
    /// The end stops' contacts as the integrator has located them, held over
    /// its steps like the friction modes (`None`: read from the angles).
    pub stops: Option<[StopContact; 2]>,
}

impl PlantModel {
    /// The state at rest-relative start: angles and rates of the load, the motor
    /// side of a two-mass axis aligned with its load (the shaft untwisted).
    pub fn initial_state(&self, angles_rad: [f64; 2], rates_rad_s: [f64; 2]) -> [f64; N] {
        let mut y = [0.0; N];
        for i in 0..2 {
            y[Q + i] = angles_rad[i];
            y[V + i] = rates_rad_s[i];
            if self.resonance(i).is_some() {
                y[QM + i] = angles_rad[i];
                y[VM + i] = rates_rad_s[i];
            }
        }
        y
    }

    /// The two-mass model of axis `i` (0: azimuth, 1: elevation), if it has one.
    #[inline]
    pub fn resonance(&self, i: usize) -> Option<&Resonance> {
        if i == 0 {
            self.params.azimuth.resonance.as_ref()
        } else {
            self.params.elevation.resonance.as_ref()
        }
    }

    /// The index in `y` of the rate friction acts on: the motor side of a
    /// two-mass axis, else the axis rate.
    #[inline]
    pub fn friction_rate_index(&self, i: usize) -> usize {
        if self.resonance(i).is_some() {
            VM + i
        } else {
            V + i
        }
    }

    /// The angles the encoders read, rad: the load's, or the motor side's of a
    /// two-mass axis whose encoder is on the motor.
    #[inline]
    pub fn encoder_angles_rad(&self, y: &[f64; N]) -> [f64; 2] {
        [0, 1].map(|i| match self.resonance(i) {
            Some(r) if r.encoder == SensorSide::Motor => y[QM + i],
            _ => y[Q + i],
        })
    }

    /// The rates the tachometers read, rad/s (as [`PlantModel::encoder_angles_rad`]).
    #[inline]
    pub fn tachometer_rates_rad_s(&self, y: &[f64; N]) -> [f64; 2] {
        [0, 1].map(|i| match self.resonance(i) {
            Some(r) if r.tachometer == SensorSide::Motor => y[VM + i],
            _ => y[V + i],
        })
    }

    /// The shaft torque `k (q_m - q) + c (q_m' - q')` of a two-mass axis, N m.
    #[inline]
    pub fn shaft_coupling_nm(&self, y: &[f64; N], i: usize) -> Option<f64> {
        self.resonance(i).map(|r| {
            r.stiffness_nm_per_rad * (y[QM + i] - y[Q + i])
                + r.damping_nm_s_per_rad * (y[VM + i] - y[V + i])
        })
    }

    /// The torque at each axis for amplifier commands (saturated), N m.
    #[inline]
    pub fn drive_torque_nm(&self, command_v: [f64; 2]) -> [f64; 2] {
        [
            self.params.azimuth.drive.torque_nm(command_v[0]),
            self.params.elevation.drive.torque_nm(command_v[1]),
        ]
    }

    /// The drive torque at the motor-side angles of `y` (the axis angles of a
    /// rigid axis), N m: the commanded torque `T` plus the actuator's ripple
    /// `T r sin(n_r q)` and cogging `A sin(n_c q)` (`azel_plant::actuator`; zero
    /// when both are off).
    #[inline]
    pub fn shaft_torque_nm(&self, y: &[f64; N], drive_nm: [f64; 2]) -> [f64; 2] {
        let a = [
            &self.params.azimuth.actuator,
            &self.params.elevation.actuator,
        ];
        per_axis(|i| {
            let q = if self.resonance(i).is_some() {
                y[QM + i]
            } else {
                y[Q + i]
            };
            drive_nm[i] + a[i].ripple_torque_nm(q, drive_nm[i])
        })
    }

    /// The disturbance torques (imbalance, cable, extra: `azel_plant::disturbance`)
    /// on the load of each axis at `y` with the base in state `base`, N m
    /// (zero without disturbances).
    #[inline]
    fn disturbance_torques_nm(&self, y: &[f64; N], base: &BaseState) -> [f64; 2] {
        let d = [
            &self.params.azimuth.disturbance,
            &self.params.elevation.disturbance,
        ];
        if d[0].is_none() && d[1].is_none() {
            return [0.0; 2];
        }
        disturbance::torques_in_contact_nm(d, [y[Q], y[Q + 1]], [y[V], y[V + 1]], base, self.stops)
    }

    /// The torque on the load of each axis given the motor torques `drive` (with
    /// ripple and cogging): the drive of a rigid axis, the shaft torque of a
    /// two-mass axis, plus the disturbances on the load, N m.
    #[inline]
    fn load_torques_nm(&self, y: &[f64; N], drive: [f64; 2], base: &BaseState) -> [f64; 2] {
        let d = self.disturbance_torques_nm(y, base);
        per_axis(|i| self.shaft_coupling_nm(y, i).unwrap_or(drive[i]) + d[i])
    }

    /// Net torque on the friction-bearing side of each axis at state `y`, N m:
    /// drive with ripple and cogging plus the disturbances minus
    /// Coriolis/centrifugal on a rigid axis; drive with ripple and cogging minus
    /// the shaft torque on the motor side of a two-mass axis.
    #[inline]
    pub fn net_torque_nm(&self, y: &[f64; N], drive_nm: [f64; 2], base: &BaseState) -> [f64; 2] {
        let drive = self.shaft_torque_nm(y, drive_nm);
        let load = self.load_torques_nm(y, drive, base);
        let net =
            RigidBody::at(&self.params.inertia, y[Q + 1], [y[V], y[V + 1]]).net_torque_nm(load);
        per_axis(|i| match self.shaft_coupling_nm(y, i) {
            Some(shaft) => drive[i] - shaft,
            None => net[i],
        })
    }

    /// The LuGre relaxation rate `lambda` of each axis at `y` (0 for other laws), 1/s.
    #[inline]
    pub fn lugre_rates(&self, y: &[f64; N]) -> [f64; 2] {
        if self.params.friction_model != FrictionModel::Lugre {
            return [0.0; 2];
        }
        let axes = self.params.axes();
        per_axis(|i| {
            lugre::terms(&axes[i].friction, y[self.friction_rate_index(i)], y[Z + i]).rate_per_s
        })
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
        per_axis(|i| {
            let f = &axes[i].friction;
            let v = y[self.friction_rate_index(i)];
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
        let axes = self.params.axes();
        // Ripple and cogging from the reference harmonics (`AngleTrig` docs), at
        // the motor-side angle (the axis angle of a rigid axis); with
        // `AngleTrig::at` (no harmonics) as `shaft_torque_nm`.
        let drive = per_axis(|i| {
            let a = &axes[i].actuator;
            let q = if axes[i].resonance.is_some() {
                y[QM + i]
            } else {
                y[Q + i]
            };
            let mut t = drive_nm[i];
            if a.torque_ripple_fraction > 0.0 {
                let s = if trig.harmonics[i][0].0 != 0.0 {
                    trig.harmonic_sin(i, 0, q)
                } else {
                    (a.torque_ripple_cycles_per_rev * q).sin()
                };
                t += drive_nm[i] * a.torque_ripple_fraction * s;
            }
            if a.cogging_amplitude_nm > 0.0 {
                let s = if trig.harmonics[i][1].0 != 0.0 {
                    trig.harmonic_sin(i, 1, q)
                } else {
                    (a.cogging_cycles_per_rev * q).sin()
                };
                t += a.cogging_amplitude_nm * s;
            }
            t
        });
        let load = self.load_torques_nm(y, drive, base);
        let net = rb.net_torque_nm(load);
        let mut dy = [0.0; N];
        for i in 0..2 {
            let f = &axes[i].friction;
            // The friction-bearing side: the axis, or a two-mass axis's motor.
            let (qi, vi, net_f, j_f) = match axes[i].resonance {
                None => (Q + i, V + i, net[i], rb.inertia_kg_m2[i]),
                Some(r) => (QM + i, VM + i, drive[i] - load[i], r.motor_inertia_kg_m2),
            };
            let v = y[vi];
            let (acc, z_dot) = match (self.params.friction_model, modes[i]) {
                (FrictionModel::None, _) => (net_f / j_f, 0.0),
                (FrictionModel::Static, AxisMode::Stuck) => (0.0, 0.0),
                (FrictionModel::Static, AxisMode::Sliding { direction }) => {
                    let tf = stribeck::sliding_torque_nm(f, direction, v);
                    ((net_f - tf) / j_f, 0.0)
                }
                (FrictionModel::Lugre, mode) => {
                    // Up to a located reversal, the branch of the last one.
                    let direction = match mode {
                        AxisMode::Sliding { direction } => direction,
                        AxisMode::Stuck => v.signum(),
                    };
                    let lt = lugre::terms_on(f, direction, v, y[Z + i]);
                    ((net_f - lt.torque_nm) / j_f, lt.z_dot)
                }
            };
            dy[qi] = v;
            dy[vi] = acc;
            dy[Z + i] = z_dot;
            if vi != V + i {
                // The load of a two-mass axis: eq. (2) driven by the shaft.
                dy[Q + i] = y[V + i];
                dy[V + i] = net[i] / rb.inertia_kg_m2[i];
            }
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

/// `[f(0), f(1)]`: the per-axis arrays of the right-hand side without
/// `array::map`'s iterator (it does not always inline away in this hot path).
#[inline(always)]
fn per_axis<T>(f: impl Fn(usize) -> T) -> [T; 2] {
    [f(0), f(1)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harmonics by angle addition equal `sin(n q)` evaluated directly, to
    /// the rounding of the argument `n q` (a few ulps of `n q`).
    #[test]
    fn harmonics_by_angle_addition_match_sin() {
        let mut p = PlatformParams::paper(azel_plant::FrictionModel::None);
        p.azimuth.actuator.torque_ripple_fraction = 0.02;
        p.azimuth.actuator.torque_ripple_cycles_per_rev = 24.0;
        p.elevation.actuator.cogging_amplitude_nm = 0.1;
        p.elevation.actuator.cogging_cycles_per_rev = 48.5;
        let mut y = [0.0; N];
        for a0 in [-3.0, -0.4, 0.0, 0.4, 1.5, 2.9] {
            y[Q] = a0;
            y[Q + 1] = -a0;
            let t = AngleTrig::with_harmonics(&y, &p);
            for d in [
                -3e-3, -1e-3, -1e-4, -1e-7, 0.0, 1e-9, 1e-5, 2e-4, 2.05e-3, 0.05,
            ] {
                let s = t.harmonic_sin(0, 0, a0 + d);
                let want = (24.0 * (a0 + d)).sin();
                assert!((s - want).abs() < 2e-14, "ripple {a0} + {d}: {s} vs {want}");
                let s = t.harmonic_sin(1, 1, -a0 + d);
                let want = (48.5 * (-a0 + d)).sin();
                assert!(
                    (s - want).abs() < 2e-14,
                    "cogging {a0} + {d}: {s} vs {want}"
                );
                assert_eq!(t.harmonic_sin(0, 1, a0 + d), 0.0);
            }
        }
    }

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
