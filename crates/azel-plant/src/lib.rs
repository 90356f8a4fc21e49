//! The physical model of a 2-DOF azimuth/elevation platform on a moving base, after
//! "Inertial stabilization controller for a 2 DOF platform" (IFAC 2001; the paper
//! and our reading of it, `NOTES.md`, are in `shared/paper/`).
//!
//! - [`params`]: the paper's parameter table and documented defaults;
//! - [`dynamics`]: the coupled rigid-body equations, eq. (2);
//! - [`friction`]: the asymmetric static Stribeck model (3) and LuGre model (16);
//! - [`sensors`]: gyro (4) with the IEEE 952 error model and its grades, tachometer,
//!   encoder;
//! - [`noise`]: reproducible noise, one ChaCha8 stream per named source;
//! - [`allan`]: the overlapping Allan deviation (IEEE 952), to check noise models;
//! - [`resonance`]: the optional two-mass model of an axis's first structural mode;
//! - [`actuator`]: command resolution, current-loop bandwidth, torque ripple and cogging;
//! - [`timing`]: random sampling jitter;
//! - [`base_motion`]: the vehicle's motion, eq. (15), random vibration from PSD
//!   tables, recorded logs, and its projection on the axes;
//! - [`disturbance`]: mass imbalance, cable restraint and extra torques;
//! - [`check`]: the range checks every crate reading user input shares.
//!
//! Everything is a pure function of state and input, in SI units; the time loop
//! (integration, stick/slip events, sampling) is in `azel-sim`.
//!
//! ```
//! use azel_plant::{params::{PlatformParams, FrictionModel, AZ}, dynamics::RigidBody};
//! let p = PlatformParams::paper(FrictionModel::Static);
//! let rb = RigidBody::at(&p.inertia, 0.0, [0.0, 0.0]);
//! // At theta = 0 the azimuth inertia is I_zz1 + I_zz2 = 29 kg m^2.
//! assert_eq!(rb.inertia_kg_m2[AZ], 29.0);
//! // One volt gives R K_tau = 144.18 N m at the azimuth axis.
//! assert!((p.azimuth.drive.torque_nm(1.0) - 144.18).abs() < 1e-9);
//! ```

pub mod actuator;
pub mod allan;
pub mod base_motion;
pub mod check;
pub mod disturbance;
pub mod dynamics;
pub mod friction;
pub mod noise;
pub mod params;
pub mod resonance;
pub mod sensors;
pub mod timing;

pub use actuator::{ActuatorParams, CurrentLoop};
pub use base_motion::{
    BaseMotion, BaseState, BaseTrajectory, CsvMotion, Kinematics, PsdMotion, Sinusoid,
};
pub use noise::NoiseSeed;
pub use params::{
    AXIS_NAMES, AZ, AxisDrive, AxisFriction, AxisParams, EL, FrictionModel, Inertia, LuGreParams,
    PlatformParams, StribeckSide,
};
pub use resonance::{Resonance, SensorSide, TwoMass};
pub use sensors::SensorParams;

/// A parameter outside its physical range: the field (a dotted path relative to
/// the table it was checked in), the value, and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: expected {allowed}")]
pub struct ParamError {
    /// Dotted field path, e.g. `azimuth.friction.negative.static_nm`.
    pub field: String,
    /// The offending value.
    pub value: f64,
    /// What is allowed.
    pub allowed: String,
}

impl ParamError {
    /// A new error for `field`.
    pub fn new(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        ParamError {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// The same error with `prefix.` in front of its field path.
    pub fn prefixed(mut self, prefix: &str) -> Self {
        self.field = format!("{prefix}.{}", self.field);
        self
    }
}
