//! Controller design and linear analysis for azimuth/elevation gimbals.
//!
//! Pure `f64` design-time math: the paper's gain formulas and the linear-systems
//! tools to check them. Gains computed here are plain numbers handed to the
//! run-time controllers; nothing here runs in a control step.
//!
//! | module | computes |
//! |---|---|
//! | [`poly`] | real polynomials, roots by balanced companion-matrix eigenvalues with a backward-error check |
//! | [`routh`] | Routh-Hurwitz test: stable / marginal / unstable and the number of RHP roots |
//! | [`tf`] | continuous and discrete transfer functions, state space, exact ZOH discretization (with a fractional computation delay, [`tf::Timing`]), discrete PI and delay |
//! | [`loops`] | the sampled loop models (closed-loop state spaces, delayed plant paths) the design checks, the report and the map share |
//! | [`margins`] | gain, phase and delay margins, `M_s`, closed-loop bandwidth of any loop given as `w -> L(jw)` |
//! | [`paper`] | eqs. (6)-(14) of the paper with the unit corrections of `NOTES.md` |
//! | [`hunting`] | a refined hunting estimate: (11) with the overshoot in the period and the slip time |
//! | [`map`] | the phase-margin map of Fig. 6 and the boundary (14); the sampled map by D-decomposition |
//! | [`report`] | every loop of both axes for gains as configured: margins continuous and sampled, poles, bandwidth, `M_s`, stability regions, hunting (11) |
//!
//! Units follow the paper as corrected in `NOTES.md`: command in volts, axis
//! torque `R K_tau u` in N m, angles in rad, frequencies in rad/s, times in s.
//!
//! Accuracy and cost, each shown by a test or bench: roots have relative
//! backward error below [`poly::ROOT_BACKWARD_TOL`] (checked on every call);
//! margins of textbook loops match closed forms to 1e-9 relative
//! (`margins::tests`); the boundary (14) agrees with the characteristic
//! polynomial's roots at +-1 % (`paper::tests`); a 200 x 200 continuous map takes
//! 16-21 ms in release on a shared 2-core machine, the sampled (1 kHz) map about
//! 36 ms (0.15 s with an eigenvalue test per pair; `benches/phase_map.rs`), equal
//! on every pixel to that per-pair test (`map::tests`); the sampled loop's stable `K_i` lies below
//! (14) and converges to it as the sample rate grows
//! (`paper::tests::sampled_boundary_below_and_converging_to_eq14`).
//!
//! # Example
//!
//! Design the outer PI of the azimuth gyro loop (14) and check its margins,
//! continuous and sampled at 1 kHz:
//!
//! ```
//! use azel_design::margins::{margins, FreqGrid};
//! use azel_design::paper::GyroLoop;
//! use azel_design::tf::{DiscreteTf, Timing};
//!
//! // K = 3.5, a = 0.95 1/s, a 20 Hz gyro with damping 0.7.
//! let g = GyroLoop::new(3.5, 0.95, 2.0 * std::f64::consts::PI * 20.0, 0.7)?;
//! let kp = 5.0;
//! let ki_max = g.ki_max(kp).expect("kp inside the stable range");
//! let ki = 0.1 * ki_max;
//! assert!(g.is_stable(kp, ki));
//!
//! let m = margins(|w| g.loop_freq_response(kp, ki, w), &FreqGrid::default());
//! assert!(m.phase_margin_deg() > 30.0);
//!
//! // The same loop sampled at 1 kHz, the command applied 0.1 ms after the
//! // sample: ZOH plant with that delay, forward-Euler PI.
//! let t = 1e-3;
//! let plant = g.plant_tf()?.c2d_zoh_delayed(Timing::new(t, 1e-4)?)?;
//! let pi = DiscreteTf::pi_forward_euler(kp, ki, t)?;
//! let md = margins(
//!     |w| pi.freq_response(w) * plant.freq_response(w),
//!     &FreqGrid::up_to_nyquist(1e-3, t, 4000)?,
//! );
//! assert!(md.phase_margin_deg() < m.phase_margin_deg());
//! # Ok::<(), azel_design::DesignError>(())
//! ```

pub mod design;
pub mod error;
pub mod hunting;
pub mod loops;
pub mod map;
pub mod margins;
pub mod noise;
pub mod paper;
pub mod poly;
pub mod report;
pub mod routh;
#[cfg(test)]
mod test_util;
pub mod tf;

pub use error::DesignError;
