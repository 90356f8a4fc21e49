//! Disturbance torques on each axis beside the motor and friction: mass imbalance
//! (gravity and the base's linear acceleration acting on an off-axis centre of
//! mass), cable restraint (a spring and damper about a neutral angle), and an
//! extra sinusoidal torque for anything else (Hilkert 2008, Masten 2008: the
//! usual disturbance list of an inertially stabilized platform).
//!
//! # Frames (right-handed, the aerospace convention of roll, pitch and yaw)
//!
//! - Base: `x` forward, `y` right, `z` down; the azimuth axis is the base's `z`.
//! - Azimuth body: the base turned by `psi` about `z`.
//! - Head: the azimuth body turned by `theta` about its `y` (the elevation axis);
//!   `theta > 0` raises the boresight `x`.
//!
//! # Imbalance
//!
//! A mass `m` whose centre sits at `r` from the axis (in the frame of the body the
//! axis turns: azimuth body for azimuth, head for elevation) feels, in the base's
//! accelerating frame, the force `-m f`, `f` the specific force (what an
//! accelerometer on the base reads: `f = a - g`, so `(0, 0, -g)` at rest and
//! level, z down). Its torque about the axis is the axis component of
//!
//! ```text
//! tau = r x (-m f_body),   f_body = R^T f_base
//! ```
//!
//! so at rest on a level base a head with its centre a distance `r_x` along the
//! boresight holds `tau_theta = -m g r_x cos(theta)` (the boresight drops). The
//! potential is `V = m f_body . r` (`tau = -dV/dq`): the torque is conservative.
//! `f_base` is the base log's specific force where it gives one
//! (`BaseState::specific_force_m_s2`), otherwise gravity, `g = 9.80665 m/s^2`,
//! seen through the base's attitude: `f_base = g (sin theta_c, -sin phi_c cos
//! theta_c, -cos phi_c cos theta_c)`. The azimuth imbalance is the azimuth body's
//! own (without the head), in its frame; the head's imbalance loads both axes (its
//! offset seen from the azimuth axis is `R_y(theta) r`), so the torques derive from
//! one potential on a tilted or accelerating base too. The inertias of eq. (2)
//! are taken to include the masses.
//!
//! # Cable
//!
//! `tau = -k (q - q_0) - c q_dot`: a linear torsion spring of stiffness `k` about
//! the neutral angle `q_0` and a viscous damper `c` (cable bundles and slip-ring
//! drag; the spring's energy `k (q - q_0)^2 / 2` joins the potential).
//!
//! # Extra torque
//!
//! `tau = offset + A sin(2 pi f t + phase)`, N m (e.g. a wind load, a bearing's
//! once-per-revolution torque).
//!
//! # Torque table
//!
//! `tau = T(x)`, N m, linearly interpolated in a table of `[x, tau]` points
//! (at least 2, at most [`MAX_TABLE_POINTS`], `x` strictly increasing, the end
//! values held outside), where the argument `x` is either the time `t` (s: a
//! measured or specified disturbance history, e.g. a gust or a shock profile)
//! or the axis's angle `q` (rad: a position-dependent torque, e.g. a measured
//! cable or slip-ring torque map, a non-linear spring). The table is stored
//! inline at a fixed capacity so `PlatformParams` stays `Copy` and the engine
//! needs no separate place for it: a table is a handful of breakpoints, a long
//! recording is a base-motion log's business. An angle table is conservative
//! (`V = -int tau dq`) but is not part of [`potential_energy_j`].
//!
//! # End stops
//!
//! Past an end `q_end` of the travel the axis meets a stiff, damped contact,
//! `tau = -k (q - q_end) - c q_dot` (Kelvin-Voigt: linear, with the closed form of
//! a damped half-oscillation: restitution `e = exp(-zeta pi / sqrt(1 - zeta^2))`,
//! `zeta = c / (2 sqrt(k J))`; like that model it may pull slightly just before
//! separation). The contact is part of the right-hand side: the integrator does
//! not locate its onset, so the step containing it sees a kink in the torque. The
//! scenario bounds the stiffness by the step (`sqrt(k/J) step_s <= 0.5`, so a
//! contact spans at least six steps); `azel-sim/tests/disturbance.rs` measures the
//! restitution and penetration against the closed form: at `sqrt(k/J) step_s =
//! 0.25` within 1.7 % and 2.2 %, below 0.6 % at an eighth of the step, not
//! converging smoothly (the error depends on where the onset falls in a step).
//! Locating the contact as an event, as the stick/slip switches are, would remove
//! that; it is not done yet.
//!
//! All terms are evaluated with the plant's state and the base's state at the same
//! instant (the integrator's stage), and enter eq. (2) beside the drive torque, so
//! the stick/slip logic sees them as it sees the motor's. Units: SI (N m, rad,
//! rad/s, kg, m).

use serde::{Deserialize, Serialize};

use crate::ParamError;
use crate::base_motion::BaseState;
use crate::check::{MAX_FREQUENCY_HZ, finite, in_range};

/// Standard gravity, m/s^2 (CGPM 1901).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// The largest disturbance mass, kg.
pub const MAX_MASS_KG: f64 = 1.0e4;
/// The largest centre-of-mass offset per component, m.
pub const MAX_OFFSET_M: f64 = 10.0;
/// The largest cable stiffness, N m/rad, and damping, N m s/rad.
pub const MAX_CABLE_COEFFICIENT: f64 = 1.0e7;
/// The largest end-stop stiffness, N m/rad (the scenario also bounds it by the
/// integration step: `sqrt(k / J) step_s <= END_STOP_MAX_W_STEP`).
pub const MAX_END_STOP_STIFFNESS: f64 = 1.0e9;
/// The largest `sqrt(k / J) * step_s` of an end-stop contact: the contact's
/// half-period `pi / w` then spans at least `2 pi` steps.
pub const END_STOP_MAX_W_STEP: f64 = 0.5;
/// The largest extra torque amplitude and offset, N m.
pub const MAX_TORQUE_NM: f64 = 1.0e6;
/// The most points a [`TorqueTable`] holds.
pub const MAX_TABLE_POINTS: usize = 64;

/// The disturbances of one axis (`[plant.AXIS.disturbance]`); all optional.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisDisturbance {
    /// An off-axis centre of mass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imbalance: Option<Imbalance>,
    /// Cable restraint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cable: Option<Cable>,
    /// An extra sinusoidal torque.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<SineTorque>,
    /// Hard end stops (usually the elevation axis's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_stops: Option<EndStops>,
    /// A torque interpolated in a table of time or angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_table: Option<TorqueTable>,
}

/// What a [`TorqueTable`]'s first column is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TableArgument {
    /// The time since the run's start, s.
    #[default]
    Time,
    /// The axis's angle (relative to the base; the load's on a two-mass axis), rad.
    Angle,
}

/// `tau = T(x)`: a torque linearly interpolated in `[x, tau_nm]` points, the
/// end values held outside the table (module doc, "Torque table").
///
/// ```toml
/// [plant.elevation.disturbance.torque_table]
/// argument = "time"                           # time (s) | angle (rad)
/// points = [[0.0, 0.0], [0.5, 1.5], [2.0, 1.5]]   # [x, N m], x increasing
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TorqueTableFile", into = "TorqueTableFile")]
pub struct TorqueTable {
    argument: TableArgument,
    len: usize,
    points: [[f64; 2]; MAX_TABLE_POINTS],
}

/// A [`TorqueTable`] as a file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TorqueTableFile {
    #[serde(default)]
    argument: TableArgument,
    points: Vec<[f64; 2]>,
}

impl TryFrom<TorqueTableFile> for TorqueTable {
    type Error = String;
    fn try_from(f: TorqueTableFile) -> Result<Self, String> {
        TorqueTable::new(f.argument, &f.points).ok_or_else(|| {
            format!(
                "torque_table.points has {} points: at most {MAX_TABLE_POINTS} (a table of \
                 breakpoints; a long recording belongs in a base-motion log)",
                f.points.len()
            )
        })
    }
}

impl From<TorqueTable> for TorqueTableFile {
    fn from(t: TorqueTable) -> Self {
        TorqueTableFile {
            argument: t.argument,
            points: t.points().to_vec(),
        }
    }
}

impl TorqueTable {
    /// A table of `points` (`[x, tau_nm]`), `None` past [`MAX_TABLE_POINTS`];
    /// [`AxisDisturbance::validate`] checks the points themselves.
    pub fn new(argument: TableArgument, points: &[[f64; 2]]) -> Option<Self> {
        if points.len() > MAX_TABLE_POINTS {
            return None;
        }
        let mut p = [[0.0; 2]; MAX_TABLE_POINTS];
        p[..points.len()].copy_from_slice(points);
        Some(TorqueTable {
            argument,
            len: points.len(),
            points: p,
        })
    }

    /// What the first column is.
    pub fn argument(&self) -> TableArgument {
        self.argument
    }

    /// The points `[x, tau_nm]`.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points[..self.len]
    }

    /// `T(x)`, N m: linear between the points around `x` (found by bisection), the
    /// first or last value outside them; 0 for an empty table. Allocates nothing.
    #[inline]
    pub fn torque_nm(&self, x: f64) -> f64 {
        let p = self.points();
        let (Some(first), Some(last)) = (p.first(), p.last()) else {
            return 0.0;
        };
        let i = p.partition_point(|r| r[0] <= x);
        if i == 0 {
            return first[1];
        }
        if i >= p.len() {
            return last[1];
        }
        let (a, b) = (p[i - 1], p[i]);
        a[1] + (b[1] - a[1]) * ((x - a[0]) / (b[0] - a[0]))
    }

    /// Checks the points: at least 2, every value finite (torques within
    /// [`MAX_TORQUE_NM`], angles within `MAX_ANGLE_RAD`), `x` strictly increasing.
    ///
    /// # Errors
    /// [`ParamError`] naming `torque_table.points[i][j]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self.points();
        if p.len() < 2 {
            return Err(ParamError::new(
                "torque_table.points",
                p.len() as f64,
                "a table of at least 2 points [x, N m] (the value is the count)",
            ));
        }
        let (bound, unit) = match self.argument {
            TableArgument::Time => (crate::check::MAX_TIME_S, "s"),
            TableArgument::Angle => (crate::check::MAX_ANGLE_RAD, "rad"),
        };
        for (i, r) in p.iter().enumerate() {
            in_range(
                &format!("torque_table.points[{i}][0]"),
                r[0],
                -bound,
                bound,
                unit,
            )?;
            in_range(
                &format!("torque_table.points[{i}][1]"),
                r[1],
                -MAX_TORQUE_NM,
                MAX_TORQUE_NM,
                "N m",
            )?;
            if i > 0 && r[0] <= p[i - 1][0] {
                return Err(ParamError::new(
                    format!("torque_table.points[{i}][0]"),
                    r[0],
                    format!(
                        "greater than the previous point's {} (strictly increasing)",
                        p[i - 1][0]
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Hard end stops: a stiff, damped contact (Kelvin-Voigt) past each end of the
/// travel, `tau = -k (q - q_end) - c q_dot` while the axis is beyond `q_end`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndStops {
    /// The lower stop, rad.
    pub lower_rad: f64,
    /// The upper stop, rad (`> lower_rad`).
    pub upper_rad: f64,
    /// Contact stiffness `k`, N m/rad.
    pub stiffness_nm_per_rad: f64,
    /// Contact damping `c`, N m s/rad.
    #[serde(default)]
    pub damping_nm_s_per_rad: f64,
}

/// Which end stop an axis is in contact with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StopContact {
    /// Inside the travel: no contact torque.
    #[default]
    Free,
    /// Past the upper stop.
    Upper,
    /// Past the lower stop.
    Lower,
}

impl EndStops {
    /// The contact at angle `q`: past a stop or free.
    #[inline]
    pub fn contact_at(&self, q_rad: f64) -> StopContact {
        if q_rad > self.upper_rad {
            StopContact::Upper
        } else if q_rad < self.lower_rad {
            StopContact::Lower
        } else {
            StopContact::Free
        }
    }

    /// The contact torque at angle `q` and rate `v`, N m (0 inside the travel).
    #[inline]
    pub fn torque_nm(&self, q_rad: f64, v_rad_s: f64) -> f64 {
        self.torque_in(self.contact_at(q_rad), q_rad, v_rad_s)
    }

    /// The contact torque with the contact `contact` held whatever the angle,
    /// N m: `-k (q - q_end) - c q_dot` in contact, 0 free. Equal to
    /// [`EndStops::torque_nm`] where `contact` is [`EndStops::contact_at`]`(q)`;
    /// elsewhere the continuation an integrator uses up to the located onset or
    /// end of a contact (the torque jumps there by `c q_dot`).
    #[inline]
    pub fn torque_in(&self, contact: StopContact, q_rad: f64, v_rad_s: f64) -> f64 {
        let end = match contact {
            StopContact::Free => return 0.0,
            StopContact::Upper => self.upper_rad,
            StopContact::Lower => self.lower_rad,
        };
        -self.stiffness_nm_per_rad * (q_rad - end) - self.damping_nm_s_per_rad * v_rad_s
    }

    /// The event function of the contact `contact` at angle `q`: non-negative
    /// while it holds (inside the travel when free, past the stop in contact),
    /// negative once the axis has crossed into the next one, rad.
    #[inline]
    pub fn contact_margin_rad(&self, contact: StopContact, q_rad: f64) -> f64 {
        match contact {
            StopContact::Free => (self.upper_rad - q_rad).min(q_rad - self.lower_rad),
            StopContact::Upper => q_rad - self.upper_rad,
            StopContact::Lower => self.lower_rad - q_rad,
        }
    }
}

/// A mass whose centre is off the axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Imbalance {
    /// The unbalanced mass, kg.
    pub mass_kg: f64,
    /// Its centre from the axis in the frame of the body the axis turns
    /// (`[x, y, z]`: boresight, elevation axis, down at zero elevation), m.
    pub offset_m: [f64; 3],
}

/// Cable restraint: a torsion spring and a damper about a neutral angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cable {
    /// Stiffness `k`, N m/rad.
    pub stiffness_nm_per_rad: f64,
    /// Damping `c`, N m s/rad.
    #[serde(default)]
    pub damping_nm_s_per_rad: f64,
    /// The angle at which the spring is relaxed, rad.
    #[serde(default)]
    pub neutral_rad: f64,
}

/// `offset_nm + amplitude_nm sin(2 pi frequency_hz t + phase_rad)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineTorque {
    /// Amplitude, N m.
    pub amplitude_nm: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase_rad: f64,
    /// Constant part, N m.
    #[serde(default)]
    pub offset_nm: f64,
}

impl AxisDisturbance {
    /// Whether the axis has no disturbance (the file then writes none).
    pub fn is_none(&self) -> bool {
        *self == AxisDisturbance::default()
    }

    /// Checks the parameters; the field is relative to `disturbance`.
    ///
    /// # Errors
    /// [`ParamError`] naming the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(i) = &self.imbalance {
            in_range("imbalance.mass_kg", i.mass_kg, 0.0, MAX_MASS_KG, "kg")?;
            for (k, r) in i.offset_m.iter().enumerate() {
                in_range(
                    &format!("imbalance.offset_m[{k}]"),
                    *r,
                    -MAX_OFFSET_M,
                    MAX_OFFSET_M,
                    "m",
                )?;
            }
        }
        if let Some(c) = &self.cable {
            in_range(
                "cable.stiffness_nm_per_rad",
                c.stiffness_nm_per_rad,
                0.0,
                MAX_CABLE_COEFFICIENT,
                "N m/rad",
            )?;
            in_range(
                "cable.damping_nm_s_per_rad",
                c.damping_nm_s_per_rad,
                0.0,
                MAX_CABLE_COEFFICIENT,
                "N m s/rad",
            )?;
            in_range(
                "cable.neutral_rad",
                c.neutral_rad,
                -crate::check::MAX_ANGLE_RAD,
                crate::check::MAX_ANGLE_RAD,
                "rad",
            )?;
        }
        if let Some(e) = &self.end_stops {
            let a = crate::check::MAX_ANGLE_RAD;
            in_range("end_stops.lower_rad", e.lower_rad, -a, a, "rad")?;
            in_range("end_stops.upper_rad", e.upper_rad, -a, a, "rad")?;
            if e.upper_rad <= e.lower_rad {
                return Err(ParamError::new(
                    "end_stops.upper_rad",
                    e.upper_rad,
                    format!("greater than end_stops.lower_rad = {} rad", e.lower_rad),
                ));
            }
            in_range(
                "end_stops.stiffness_nm_per_rad",
                e.stiffness_nm_per_rad,
                0.0,
                MAX_END_STOP_STIFFNESS,
                "N m/rad",
            )?;
            in_range(
                "end_stops.damping_nm_s_per_rad",
                e.damping_nm_s_per_rad,
                0.0,
                MAX_CABLE_COEFFICIENT,
                "N m s/rad",
            )?;
        }
        if let Some(t) = &self.torque {
            in_range(
                "torque.amplitude_nm",
                t.amplitude_nm,
                -MAX_TORQUE_NM,
                MAX_TORQUE_NM,
                "N m",
            )?;
            in_range(
                "torque.offset_nm",
                t.offset_nm,
                -MAX_TORQUE_NM,
                MAX_TORQUE_NM,
                "N m",
            )?;
            in_range(
                "torque.frequency_hz",
                t.frequency_hz,
                0.0,
                MAX_FREQUENCY_HZ,
                "Hz",
            )?;
            finite("torque.phase_rad", t.phase_rad)?;
        }
        if let Some(t) = &self.torque_table {
            t.validate()?;
        }
        Ok(())
    }
}

/// The specific force on the base in base axes, m/s^2: the log's, or gravity
/// through the base's attitude.
#[inline]
pub fn base_specific_force_m_s2(base: &BaseState) -> [f64; 3] {
    if let Some(f) = base.specific_force_m_s2 {
        return f;
    }
    let [phi, theta, _] = base.angles_rad;
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let g = STANDARD_GRAVITY_M_S2;
    [g * st, -g * sp * ct, -g * cp * ct]
}

/// The specific force in the azimuth body's and the head's frames at `(psi, theta)`.
#[inline]
pub fn body_specific_forces(f_base: [f64; 3], psi_rad: f64, theta_rad: f64) -> [[f64; 3]; 2] {
    let (sp, cp) = psi_rad.sin_cos();
    let (st, ct) = theta_rad.sin_cos();
    let fa = [
        cp * f_base[0] + sp * f_base[1],
        -sp * f_base[0] + cp * f_base[1],
        f_base[2],
    ];
    let fh = [ct * fa[0] - st * fa[2], fa[1], st * fa[0] + ct * fa[2]];
    [fa, fh]
}

/// The disturbance torque on each axis, `[azimuth, elevation]`, N m, at angles
/// `q`, rates `v` and base state `base` (whose `t_s` times the extra torque).
#[inline]
pub fn torques_nm(
    axes: [&AxisDisturbance; 2],
    q_rad: [f64; 2],
    v_rad_s: [f64; 2],
    base: &BaseState,
) -> [f64; 2] {
    torques_in_contact_nm(axes, q_rad, v_rad_s, base, None)
}

/// As [`torques_nm`], the end stops' contacts given (`None`: from the angles).
#[inline]
pub fn torques_in_contact_nm(
    axes: [&AxisDisturbance; 2],
    q_rad: [f64; 2],
    v_rad_s: [f64; 2],
    base: &BaseState,
    contact: Option<[StopContact; 2]>,
) -> [f64; 2] {
    let mut tau = [0.0; 2];
    let needs_force = axes.iter().any(|a| a.imbalance.is_some());
    let forces = if needs_force {
        body_specific_forces(base_specific_force_m_s2(base), q_rad[0], q_rad[1])
    } else {
        [[0.0; 3]; 2]
    };
    for i in 0..2 {
        let d = axes[i];
        if let Some(im) = &d.imbalance {
            let (r, f) = (im.offset_m, forces[i]);
            // Axis component of r x (-m f): z for azimuth, y for elevation.
            let cross = if i == 0 {
                r[0] * f[1] - r[1] * f[0]
            } else {
                r[2] * f[0] - r[0] * f[2]
            };
            tau[i] -= im.mass_kg * cross;
            if i == 1 {
                // The head's mass also loads the azimuth axis: its offset in the
                // azimuth body's frame, r_a = R_y(theta) r, crossed with the force.
                let (st, ct) = q_rad[1].sin_cos();
                let ra = [ct * r[0] + st * r[2], r[1], -st * r[0] + ct * r[2]];
                let fa = forces[0];
                tau[0] -= im.mass_kg * (ra[0] * fa[1] - ra[1] * fa[0]);
            }
        }
        if let Some(c) = &d.cable {
            tau[i] -= c.stiffness_nm_per_rad * (q_rad[i] - c.neutral_rad)
                + c.damping_nm_s_per_rad * v_rad_s[i];
        }
        if let Some(e) = &d.end_stops {
            let c = contact.map_or_else(|| e.contact_at(q_rad[i]), |c| c[i]);
            tau[i] += e.torque_in(c, q_rad[i], v_rad_s[i]);
        }
        if let Some(t) = &d.torque {
            let w = core::f64::consts::TAU * t.frequency_hz;
            tau[i] += t.offset_nm + t.amplitude_nm * (w * base.t_s + t.phase_rad).sin();
        }
        if let Some(t) = &d.torque_table {
            tau[i] += t.torque_nm(match t.argument {
                TableArgument::Time => base.t_s,
                TableArgument::Angle => q_rad[i],
            });
        }
    }
    tau
}

/// The potential energy of the imbalances and cable springs, J (`tau = -dV/dq`
/// for the conservative parts), with the specific force held at `f_base`.
pub fn potential_energy_j(axes: [&AxisDisturbance; 2], q_rad: [f64; 2], f_base: [f64; 3]) -> f64 {
    let forces = body_specific_forces(f_base, q_rad[0], q_rad[1]);
    let mut v = 0.0;
    for i in 0..2 {
        if let Some(im) = &axes[i].imbalance {
            let f = forces[i];
            v += im.mass_kg
                * (f[0] * im.offset_m[0] + f[1] * im.offset_m[1] + f[2] * im.offset_m[2]);
        }
        if let Some(c) = &axes[i].cable {
            v += 0.5 * c.stiffness_nm_per_rad * (q_rad[i] - c.neutral_rad).powi(2);
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn head(mass_kg: f64, offset_m: [f64; 3]) -> AxisDisturbance {
        AxisDisturbance {
            imbalance: Some(Imbalance { mass_kg, offset_m }),
            ..Default::default()
        }
    }

    /// At rest on a level base: `tau = -m g r cos(theta)` for an offset `r` along
    /// the boresight (the boresight drops); an offset along `z` is a pendulum.
    #[test]
    fn static_imbalance_torque_is_m_g_r_cos_theta() {
        let none = AxisDisturbance::default();
        let (m, r) = (2.0, 0.05);
        let el = head(m, [r, 0.0, 0.0]);
        for theta in [-1.2, -0.3, 0.0, 0.4, 1.0] {
            let t = torques_nm([&none, &el], [0.3, theta], [0.0; 2], &BaseState::default());
            let want = -m * STANDARD_GRAVITY_M_S2 * r * theta.cos();
            assert!((t[1] - want).abs() < 1e-12, "{theta}: {} vs {want}", t[1]);
            assert_eq!(t[0], 0.0);
        }
        // An offset along z (below the axis at zero elevation) is a pendulum:
        // tau = -m g r_z sin(theta), restoring toward theta = 0.
        let el = head(m, [0.0, 0.0, r]);
        let t = torques_nm([&none, &el], [0.0, 0.5], [0.0; 2], &BaseState::default());
        assert!((t[1] + m * STANDARD_GRAVITY_M_S2 * r * 0.5f64.sin()).abs() < 1e-12);
    }

    /// The torques are minus the gradient of the potential (central differences).
    #[test]
    fn torques_derive_from_the_potential() {
        let az = AxisDisturbance {
            imbalance: Some(Imbalance {
                mass_kg: 3.0,
                offset_m: [0.02, -0.01, 0.03],
            }),
            cable: Some(Cable {
                stiffness_nm_per_rad: 4.0,
                damping_nm_s_per_rad: 0.0,
                neutral_rad: 0.2,
            }),
            ..Default::default()
        };
        let el = AxisDisturbance {
            imbalance: Some(Imbalance {
                mass_kg: 1.5,
                offset_m: [0.04, 0.01, -0.02],
            }),
            cable: Some(Cable {
                stiffness_nm_per_rad: 2.0,
                damping_nm_s_per_rad: 0.0,
                neutral_rad: -0.1,
            }),
            ..Default::default()
        };
        let base = BaseState {
            specific_force_m_s2: Some([1.2, -0.7, -9.6]),
            ..BaseState::default()
        };
        let f = base.specific_force_m_s2.unwrap();
        let (q, h) = ([0.7, 0.3], 1e-6);
        let t = torques_nm([&az, &el], q, [0.0; 2], &base);
        for i in 0..2 {
            let (mut a, mut b) = (q, q);
            a[i] -= h;
            b[i] += h;
            let grad = (potential_energy_j([&az, &el], b, f)
                - potential_energy_j([&az, &el], a, f))
                / (2.0 * h);
            assert!(
                (t[i] + grad).abs() < 1e-7,
                "axis {i}: {} vs {}",
                t[i],
                -grad
            );
        }
    }

    #[test]
    fn gravity_follows_the_base_attitude() {
        let level = base_specific_force_m_s2(&BaseState::default());
        assert_eq!(level, [0.0, 0.0, -STANDARD_GRAVITY_M_S2]);
        // Nose up by 0.1 rad: gravity gains a forward component of the specific force.
        let up = BaseState {
            angles_rad: [0.0, 0.1, 0.0],
            ..BaseState::default()
        };
        let f = base_specific_force_m_s2(&up);
        assert!((f[0] - STANDARD_GRAVITY_M_S2 * 0.1f64.sin()).abs() < 1e-12);
        let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        assert!((n - STANDARD_GRAVITY_M_S2).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_named() {
        let d = AxisDisturbance {
            cable: Some(Cable {
                stiffness_nm_per_rad: -1.0,
                damping_nm_s_per_rad: 0.0,
                neutral_rad: 0.0,
            }),
            ..Default::default()
        };
        assert_eq!(
            d.validate().unwrap_err().field,
            "cable.stiffness_nm_per_rad"
        );
        assert_eq!(
            head(-1.0, [0.0; 3]).validate().unwrap_err().field,
            "imbalance.mass_kg"
        );
        assert_eq!(
            head(1.0, [0.0, f64::NAN, 0.0])
                .validate()
                .unwrap_err()
                .field,
            "imbalance.offset_m[1]"
        );
    }

    fn table(points: &[[f64; 2]]) -> TorqueTable {
        TorqueTable::new(TableArgument::Time, points).unwrap()
    }

    #[test]
    fn the_table_interpolates_linearly_and_holds_its_ends() {
        let t = table(&[[0.0, 1.0], [2.0, 5.0], [3.0, -1.0]]);
        assert!(t.validate().is_ok());
        // By hand: halfway between (0, 1) and (2, 5) is 3; a quarter of the way
        // from (2, 5) to (3, -1) is 5 - 6/4 = 3.5; at a breakpoint, its value.
        assert_eq!(t.torque_nm(1.0), 3.0);
        assert_eq!(t.torque_nm(2.25), 3.5);
        assert_eq!(t.torque_nm(2.0), 5.0);
        assert_eq!(t.torque_nm(-7.0), 1.0);
        assert_eq!(t.torque_nm(9.0), -1.0);
        // In the axis torques: time for a time table, the axis angle for an angle table.
        let at = |arg: TableArgument| {
            let d = AxisDisturbance {
                torque_table: TorqueTable::new(arg, &[[0.0, 0.0], [1.0, 10.0]]),
                ..Default::default()
            };
            let base = BaseState {
                t_s: 0.25,
                ..BaseState::default()
            };
            torques_nm(
                [&AxisDisturbance::default(), &d],
                [0.0, 0.5],
                [0.0; 2],
                &base,
            )
        };
        assert_eq!(at(TableArgument::Time), [0.0, 2.5]);
        assert_eq!(at(TableArgument::Angle), [0.0, 5.0]);
    }

    #[test]
    fn bad_tables_are_named() {
        let field = |p: &[[f64; 2]]| table(p).validate().unwrap_err().field;
        assert_eq!(field(&[[0.0, 1.0]]), "torque_table.points");
        assert_eq!(
            field(&[[0.0, 1.0], [0.0, 2.0]]),
            "torque_table.points[1][0]"
        );
        assert_eq!(
            field(&[[1.0, 1.0], [0.5, 2.0]]),
            "torque_table.points[1][0]"
        );
        assert_eq!(
            field(&[[0.0, 1.0], [1.0, f64::NAN]]),
            "torque_table.points[1][1]"
        );
        assert_eq!(
            field(&[[f64::INFINITY, 1.0], [1.0, 0.0]]),
            "torque_table.points[0][0]"
        );
        assert!(
            TorqueTable::new(TableArgument::Angle, &[[0.0; 2]; MAX_TABLE_POINTS + 1]).is_none()
        );
    }
}
