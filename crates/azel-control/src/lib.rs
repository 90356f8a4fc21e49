//! Controllers for inertially stabilized azimuth/elevation platforms, as they
//! would run on the gimbal's microcontroller: `no_std`, no heap, no panics,
//! deterministic, generic over the float type (`f32` on a Cortex-M, `f64` in
//! the simulator).
//!
//! The laws are those of Section 3 of "Inertial stabilization controller for a
//! 2 DOF platform" (IFAC 2001), read with the project's errata (NOTES.md):
//!
//! * [`pid`]: the PI/PID block with saturation, anti-windup (back-calculation or
//!   conditional integration, Fig. 5) and bumpless re-initialisation.
//! * [`position`]: position mode per axis, PD (5) for large moves and a fine PID
//!   inside the commutation ellipse (10) that bounds the hunting cycle (11).
//! * [`schedule`] and [`cascade`]: inertial mode per axis, the tachometer/gyro
//!   cascade (Fig. 4, eqs. 12-14) with the gain-scheduled outer loop (Figs. 6-7).
//! * [`friction`]: the single-loop comparison controller with static Stribeck
//!   friction feed-forward, eq. (3), after Altpeter.
//! * [`filter`]: biquad notch, second-order low-pass and lead-lag (bilinear with
//!   prewarping) on the gyro signals or the commands, against structural modes.
//! * [`rate`]: the encoder-difference rate estimator (backward difference and
//!   first-order low-pass, with wrap-around) for gimbals without a tachometer.
//! * [`platform`]: both axes, mode selection from the setpoint kind, bumpless
//!   mode switching and the fallback for non-finite measurements.
//! * [`travel`]: soft travel limits (setpoints kept inside the travel with a margin).
//!
//! Units are SI and named in the fields (`kp_v_per_rad`, `sample_time_s`,
//! `limit_v`); arrays `[T; 2]` are `[azimuth, elevation]`. Gains are plain `Copy`
//! structs computed at design time (`azel-design`); the step evaluates no design
//! formula. Every constructor validates and returns [`ConfigError`] naming the
//! parameter and its allowed range.
//!
//! Cost: one [`PlatformController::step`] for both axes took about 45 ns in
//! position mode and 75-81 ns in inertial mode (f64 and f32 alike) on a shared
//! x86-64 core (`cargo bench -p azel-control --bench step -- --quick`,
//! `benches/step.rs`). Size: the whole f32 controller links into 16.5 kB of
//! Cortex-M4F code (`firmware-check/check.sh`). Robustness: commands are finite
//! and within limits for arbitrary inputs, NaN and inf included
//! (`tests/properties.rs`).
//!
//! Features: `std` (no-op today; additive), `serde` (Serialize/Deserialize on
//! the gain and parameter structs, `deny_unknown_fields`; no_std compatible).
//!
//! # Example
//!
//! ```
//! use azel_control::{
//!     AntiWindup, CascadeGains, InertialLaw, IntegratorForm, KiSchedule, Measurements,
//!     PlatformConfig, PlatformController, PositionGains, Setpoint,
//! };
//!
//! let position = PositionGains {
//!     kp_v_per_rad: 400.0,
//!     kd_v_s_per_rad: 40.0,
//!     kp_fine_v_per_rad: 800.0,
//!     ki_fine_v_per_rad_s: 4000.0,
//!     kd_fine_v_s_per_rad: 40.0,
//!     e_lim_rad: 0.005,
//!     qdot_lim_rad_s: 0.05,
//!     hysteresis: 0.25,
//!     bias_decay_s: 0.05,
//!     anti_windup: AntiWindup::ConditionalIntegration,
//! };
//! let cascade = CascadeGains {
//!     inner_kp_v_s_per_rad: 60.0,
//!     inner_ki_v_per_rad: 600.0,
//!     inner_anti_windup: AntiWindup::BackCalculation { tracking_gain_per_s: 50.0 },
//!     outer_kp_large: 1.0,
//!     outer_ki_large_per_s: 5.0,
//!     outer_kp_small: 2.0,
//!     // Fig. 7: more integral action when the axis creeps.
//!     outer_ki_schedule: KiSchedule::from_points(&[(0.0, 40.0), (0.005, 20.0), (0.05, 5.0)])?,
//!     large_threshold_rad_s: 0.05,
//!     threshold_hysteresis_rad_s: 0.01,
//!     rate_limit_rad_s: 1.0,
//!     outer_anti_windup: AntiWindup::ConditionalIntegration,
//!     outer_integrator_form: IntegratorForm::GainInsideIntegral,
//! };
//! let mut ctl = PlatformController::new(PlatformConfig {
//!     sample_time_s: 1e-3,
//!     limit_v: [10.0, 10.0],
//!     position: [position; 2],
//!     inertial: InertialLaw::Cascade([cascade; 2]),
//!     filters: Default::default(),
//! })?;
//!
//! let meas = Measurements {
//!     encoder_rad: [0.0, 0.1],
//!     tach_rad_s: [0.0, 0.0],
//!     gyro_rad_s: [0.003, -0.002],
//! };
//! // Hold zero inertial rate (stabilise against base motion).
//! let u = ctl.step(&meas, &Setpoint::InertialRate([0.0, 0.0]));
//! assert!(u.iter().all(|v: &f64| v.is_finite() && v.abs() <= 10.0));
//! // A NaN from a sensor is held at its last finite value and counted.
//! let bad = Measurements { gyro_rad_s: [f64::NAN, 0.0], ..meas };
//! let u = ctl.step(&bad, &Setpoint::InertialRate([0.0, 0.0]));
//! assert!(u[0].is_finite());
//! assert_eq!(ctl.fault_count(), 1);
//! # Ok::<(), azel_control::ConfigError>(())
//! ```
#![cfg_attr(not(any(test, feature = "std")), no_std)]

pub mod cascade;
pub mod error;
pub mod filter;
pub mod friction;
mod num;
pub mod pid;
pub mod platform;
pub mod position;
pub mod rate;
pub mod schedule;
pub mod travel;

pub use cascade::{CascadeAxis, CascadeGains, CascadeRegion};
pub use error::ConfigError;
pub use filter::{
    Biquad, BiquadCoeffs, FilterChain, FilterChainConfig, FilterKind, MAX_STAGES, PlatformFilters,
};
pub use friction::{FrictionCompAxis, FrictionCompGains, StribeckVolts};
pub use pid::{AntiWindup, IntegratorForm, PidConfig, PidController};
pub use platform::{
    AZIMUTH, ELEVATION, InertialLaw, Measurements, Mode, PlatformConfig, PlatformController,
    Setpoint,
};
pub use position::{PositionAxis, PositionGains, PositionRegion};
pub use rate::{EncoderRateConfig, EncoderRateEstimator};
pub use schedule::{KiPoint, KiSchedule, MAX_KI_POINTS};
pub use travel::TravelLimit;
