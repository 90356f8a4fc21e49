//! Base motion: the vehicle's attitude and angular velocity, and their projection on
//! the gimbal axes.
//!
//! The base is described by its attitude angles (roll `phi_c`, pitch `theta_c`, yaw
//! `psi_c`), each a constant rate or a sum of sinusoids `A sin(w t + p)`; rates are
//! the exact derivatives. Eq. (15) is the built-in profile
//! `psi_c = phi_c = theta_c = 0.083 sin(0.08 t - pi/2)` (its rate amplitude is
//! `0.083 * 0.08 = 0.00664` rad/s, printed rounded as 0.007 in the paper).
//!
//! Body rates `(p, q, r)` from the angle rates: the paper adds the base's angular
//! velocities to what the gyros measure (Fig. 2) and takes them as the angle rates
//! ([`Kinematics::AngleRates`], the default). [`Kinematics::EulerZyx`] uses the exact
//! yaw-pitch-roll relation instead.
//!
//! Projection (NOTES.md): the azimuth axis is the base's z axis and the elevation
//! axis is the base's y axis turned by `psi`:
//! `w_az = psi_dot + r`, `w_el = theta_dot + q cos(psi) - p sin(psi)`.
//! The base motion enters what the gyros measure, not the rigid-body dynamics.
//!
//! Two sources carry data rather than a formula: random vibration from PSD
//! tables ([`psd`], generated from the run's seed before the loop) and a recorded
//! log ([`csv`], read by the scenario loader). [`BaseMotion::trajectory`] turns
//! any motion into the [`BaseTrajectory`] the integrator evaluates.

pub mod csv;
pub mod psd;

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

pub use self::csv::{BaseLog, CsvError, RateInterpolation, ReadOptions};
pub use self::psd::{PsdMotion, PsdRecord};
use crate::noise::NoiseSeed;

use crate::ParamError;
use crate::check::{
    MAX_ANGLE_RAD, MAX_BASE_RATE_RAD_S, MAX_FREQUENCY_HZ, finite, in_range, magnitude_at_most,
};

/// One sinusoid of an attitude angle: `amplitude sin(frequency t + phase)`, rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Angle amplitude, rad.
    pub amplitude_rad: f64,
    /// Angular frequency, rad/s.
    pub frequency_rad_s: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase_rad: f64,
}

impl Sinusoid {
    /// Angle and rate at time `t`.
    #[inline]
    fn eval(&self, t: f64) -> (f64, f64) {
        let (s, c) = (self.frequency_rad_s * t + self.phase_rad).sin_cos();
        (
            self.amplitude_rad * s,
            self.amplitude_rad * self.frequency_rad_s * c,
        )
    }

    /// The eq. (15) sinusoid `0.083 sin(0.08 t - pi/2)`.
    pub fn paper_eq15() -> Self {
        Sinusoid {
            amplitude_rad: 0.083,
            frequency_rad_s: 0.08,
            phase_rad: -core::f64::consts::FRAC_PI_2,
        }
    }
}

/// How body rates follow from the attitude angles and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Kinematics {
    /// Body rates equal the angle rates (the paper's reading; exact for small angles).
    #[default]
    AngleRates,
    /// Exact yaw-pitch-roll (z-y-x) Euler kinematics.
    EulerZyx,
}

/// The motion of the base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum BaseMotion {
    /// A base at rest.
    #[default]
    None,
    /// Constant attitude rates, rad/s.
    ConstantRate {
        /// Roll rate `phi_c_dot`, rad/s.
        roll_rad_s: f64,
        /// Pitch rate `theta_c_dot`, rad/s.
        pitch_rad_s: f64,
        /// Yaw rate `psi_c_dot`, rad/s.
        yaw_rad_s: f64,
        /// How body rates follow from the angle rates.
        #[serde(default)]
        kinematics: Kinematics,
    },
    /// Each attitude angle a sum of sinusoids.
    Sinusoids {
        /// Roll `phi_c` terms.
        #[serde(default)]
        roll: Vec<Sinusoid>,
        /// Pitch `theta_c` terms.
        #[serde(default)]
        pitch: Vec<Sinusoid>,
        /// Yaw `psi_c` terms.
        #[serde(default)]
        yaw: Vec<Sinusoid>,
        /// How body rates follow from the angle rates.
        #[serde(default)]
        kinematics: Kinematics,
    },
    /// Eq. (15): the same sinusoid `0.083 sin(0.08 t - pi/2)` on roll, pitch and yaw.
    PaperEq15,
    /// Random vibration: Gaussian body rates with the given PSD tables ([`psd`]).
    Psd(PsdMotion),
    /// Replay of a recorded log ([`csv`]).
    Csv(CsvMotion),
}

/// A recorded log to replay: the file, how to read it, and (once the scenario
/// loader has read it) its data.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvMotion {
    /// The log, relative to the scenario file's folder.
    pub file: String,
    /// Standard column name -> the name the file's header uses, for logs that name
    /// their columns otherwise (e.g. `roll_rate_rad_s = "gyro_x"`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub columns: BTreeMap<String, String>,
    /// How rate columns are interpolated (`linear`, default, or `cubic`).
    #[serde(default)]
    pub rate_interpolation: RateInterpolation,
    /// How body rates follow from attitude columns in a log without rates.
    #[serde(default)]
    pub kinematics: Kinematics,
    /// The largest interval between rows, s (default: 5 times the median interval).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_gap_s: Option<f64>,
    /// The parsed log (filled by the loader; empty until then).
    #[serde(skip)]
    pub log: Arc<BaseLog>,
}

impl CsvMotion {
    /// How to read the log, from the fields above.
    pub fn read_options(&self) -> ReadOptions {
        ReadOptions {
            columns: self.columns.clone(),
            rate_interpolation: self.rate_interpolation,
            kinematics: self.kinematics,
            max_gap_s: self.max_gap_s,
        }
    }
}

/// A base motion ready to evaluate: the analytic profiles as given, PSD motion
/// generated, a log parsed. Cloning shares the data.
#[derive(Debug, Clone, PartialEq)]
pub enum BaseTrajectory {
    /// A closed-form profile (none, constant rate, sinusoids, eq. 15).
    Analytic(BaseMotion),
    /// Generated random vibration.
    Psd(Arc<PsdRecord>),
    /// A recorded log.
    Log(Arc<BaseLog>),
}

impl From<BaseMotion> for BaseTrajectory {
    /// The trajectory of an analytic motion (PSD motion with seed 0 and a 1 s
    /// record; use [`BaseMotion::trajectory`] to choose).
    fn from(m: BaseMotion) -> Self {
        m.trajectory(NoiseSeed(0), 1.0)
    }
}

/// `sin` and `cos` of a small increment `d` (`|d| <= 0.01`) from their series
/// to `d^7` and `d^8` (the next terms are below 1e-23), in Horner form with
/// the reciprocal factorials' ratios as constants: multiplications only, no
/// division in the dependency chain. For angle addition from a known
/// reference, `sin(a + d) = sin a cos d + cos a sin d`.
#[inline]
pub fn small_sin_cos(d: f64) -> (f64, f64) {
    let d2 = d * d;
    let sd = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
    let cd = 1.0
        - d2 * 0.5
            * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
    (sd, cd)
}

impl BaseTrajectory {
    /// The base's state at time `t` from `anchor`, this trajectory's state at a
    /// nearby time `t_a` (from [`BaseTrajectory::at`]; within 1 s, say): equal to
    /// [`BaseTrajectory::at`] to rounding. The paper's motion (15), one
    /// sinusoid `A sin(w t + p)` on every angle, is advanced by angle addition:
    /// `sin(w t_a + p) = a/A` and `cos(w t_a + p) = r/(A w)` are read from the
    /// anchor's angle `a` and rate `r`, the increment `w (t - t_a)` (at most 0.01
    /// rad) takes its sine and cosine from their series (truncation below 1e-20),
    /// so no trigonometric call. Every other motion is evaluated at `t`.
    #[inline]
    pub fn at_near(&self, t_s: f64, anchor: &BaseState) -> BaseState {
        if let BaseTrajectory::Analytic(BaseMotion::PaperEq15) = self {
            let p = Sinusoid::paper_eq15();
            let d = p.frequency_rad_s * (t_s - anchor.t_s);
            if d.abs() <= 0.01 {
                let s0 = anchor.angles_rad[0] / p.amplitude_rad;
                let c0 = anchor.body_rates_rad_s[0] / (p.amplitude_rad * p.frequency_rad_s);
                let (sd, cd) = small_sin_cos(d);
                let a = p.amplitude_rad * (s0 * cd + c0 * sd);
                let r = p.amplitude_rad * p.frequency_rad_s * (c0 * cd - s0 * sd);
                let mut state = body_state([a; 3], [r; 3], Kinematics::AngleRates);
                state.t_s = t_s;
                return state;
            }
        }
        self.at(t_s)
    }

    /// The base's state at time `t`. Allocates nothing.
    #[inline]
    pub fn at(&self, t_s: f64) -> BaseState {
        let mut s = match self {
            BaseTrajectory::Analytic(m) => m.at(t_s),
            BaseTrajectory::Psd(r) => {
                let (angles, rates) = r.at(t_s);
                BaseState {
                    angles_rad: angles,
                    body_rates_rad_s: rates,
                    ..BaseState::default()
                }
            }
            BaseTrajectory::Log(l) => l.at(t_s),
        };
        s.t_s = t_s;
        s
    }
}

/// The base's attitude and body rates at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseState {
    /// Attitude angles `[roll, pitch, yaw]`, rad.
    pub angles_rad: [f64; 3],
    /// Body rates `[p, q, r]` (roll, pitch, yaw axes), rad/s.
    pub body_rates_rad_s: [f64; 3],
    /// The specific force on the base (what an accelerometer on it reads,
    /// acceleration minus gravity) in base axes (x forward, y right, z down), m/s^2,
    /// where a log gives it; `None`: gravity alone, seen through the attitude
    /// (`disturbance::base_specific_force_m_s2`).
    pub specific_force_m_s2: Option<[f64; 3]>,
    /// The time of this state, s.
    pub t_s: f64,
}

impl BaseState {
    /// The base's angular velocity seen by each gimbal axis at azimuth `psi`:
    /// `[r, q cos(psi) - p sin(psi)]`, rad/s (NOTES.md).
    #[inline]
    pub fn projected_rates_rad_s(&self, psi_rad: f64) -> [f64; 2] {
        self.projected_rates_sin_cos(psi_rad.sin_cos())
    }

    /// As [`BaseState::projected_rates_rad_s`] with `(sin psi, cos psi)` given.
    #[inline]
    pub fn projected_rates_sin_cos(&self, (s, c): (f64, f64)) -> [f64; 2] {
        let [p, q, r] = self.body_rates_rad_s;
        [r, q * c - p * s]
    }
}

impl BaseMotion {
    /// The motion ready to evaluate: PSD tables generated from `seed` for a run
    /// of `duration_s` (before the loop: the record is the only allocation), a
    /// log shared, an analytic profile as is.
    pub fn trajectory(&self, seed: NoiseSeed, duration_s: f64) -> BaseTrajectory {
        match self {
            BaseMotion::Psd(p) => BaseTrajectory::Psd(Arc::new(p.generate(seed, duration_s))),
            BaseMotion::Csv(c) => BaseTrajectory::Log(Arc::clone(&c.log)),
            other => BaseTrajectory::Analytic(other.clone()),
        }
    }

    /// The base's state at time `t` for the analytic profiles; PSD and CSV motion
    /// need their data: evaluate their [`BaseMotion::trajectory`] (here a log is
    /// read as loaded, PSD motion reads as a base at rest).
    pub fn at(&self, t_s: f64) -> BaseState {
        let mut state = self.at_untimed(t_s);
        state.t_s = t_s;
        state
    }

    fn at_untimed(&self, t_s: f64) -> BaseState {
        match self {
            BaseMotion::None | BaseMotion::Psd(_) => BaseState::default(),
            BaseMotion::Csv(c) => c.log.at(t_s),
            BaseMotion::ConstantRate {
                roll_rad_s,
                pitch_rad_s,
                yaw_rad_s,
                kinematics,
            } => {
                let rates = [*roll_rad_s, *pitch_rad_s, *yaw_rad_s];
                let angles = rates.map(|r| r * t_s);
                body_state(angles, rates, *kinematics)
            }
            BaseMotion::Sinusoids {
                roll,
                pitch,
                yaw,
                kinematics,
            } => {
                let sum = |terms: &[Sinusoid]| {
                    terms.iter().fold((0.0, 0.0), |(a, r), s| {
                        let (sa, sr) = s.eval(t_s);
                        (a + sa, r + sr)
                    })
                };
                let (ra, rr) = sum(roll);
                let (pa, pr) = sum(pitch);
                let (ya, yr) = sum(yaw);
                body_state([ra, pa, ya], [rr, pr, yr], *kinematics)
            }
            BaseMotion::PaperEq15 => {
                let (a, r) = Sinusoid::paper_eq15().eval(t_s);
                body_state([a; 3], [r; 3], Kinematics::AngleRates)
            }
        }
    }

    /// The same motion written out as sinusoids (eq. 15 expanded), for reports and files.
    pub fn expanded(&self) -> BaseMotion {
        match self {
            BaseMotion::PaperEq15 => BaseMotion::Sinusoids {
                roll: vec![Sinusoid::paper_eq15()],
                pitch: vec![Sinusoid::paper_eq15()],
                yaw: vec![Sinusoid::paper_eq15()],
                kinematics: Kinematics::AngleRates,
            },
            other => other.clone(),
        }
    }

    /// Checks the parameters; the error's field is relative to the base-motion table.
    /// A CSV motion's file and column names are checked where the file is read
    /// (the scenario loader).
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            BaseMotion::None | BaseMotion::PaperEq15 => Ok(()),
            BaseMotion::Psd(p) => p.validate(),
            BaseMotion::Csv(c) => {
                if let Some(g) = c.max_gap_s {
                    crate::check::positive("max_gap_s", g)?;
                }
                Ok(())
            }
            BaseMotion::ConstantRate {
                roll_rad_s,
                pitch_rad_s,
                yaw_rad_s,
                ..
            } => {
                for (field, v) in [
                    ("roll_rad_s", roll_rad_s),
                    ("pitch_rad_s", pitch_rad_s),
                    ("yaw_rad_s", yaw_rad_s),
                ] {
                    magnitude_at_most(field, *v, MAX_BASE_RATE_RAD_S, "rad/s")?;
                }
                Ok(())
            }
            BaseMotion::Sinusoids {
                roll, pitch, yaw, ..
            } => {
                for (name, terms) in [("roll", roll), ("pitch", pitch), ("yaw", yaw)] {
                    for (i, s) in terms.iter().enumerate() {
                        magnitude_at_most(
                            &format!("{name}[{i}].amplitude_rad"),
                            s.amplitude_rad,
                            MAX_ANGLE_RAD,
                            "rad",
                        )?;
                        let w_max = core::f64::consts::TAU * MAX_FREQUENCY_HZ;
                        in_range(
                            &format!("{name}[{i}].frequency_rad_s"),
                            s.frequency_rad_s,
                            0.0,
                            w_max,
                            "rad/s",
                        )?;
                        finite(&format!("{name}[{i}].phase_rad"), s.phase_rad)?;
                        let rate = (s.amplitude_rad * s.frequency_rad_s).abs();
                        if rate > MAX_BASE_RATE_RAD_S {
                            return Err(ParamError::new(
                                format!("{name}[{i}].amplitude_rad"),
                                s.amplitude_rad,
                                format!(
                                    "a peak rate amplitude_rad * frequency_rad_s <= {MAX_BASE_RATE_RAD_S} rad/s (this term's is {rate} rad/s)"
                                ),
                            ));
                        }
                    }
                }
                Ok(())
            }
        }
    }
}

/// Body rates from attitude angles `[phi, theta, psi]` and their rates.
pub(crate) fn body_state(angles: [f64; 3], rates: [f64; 3], kinematics: Kinematics) -> BaseState {
    let body = match kinematics {
        Kinematics::AngleRates => rates,
        Kinematics::EulerZyx => {
            let [phi, theta, _] = angles;
            let [dphi, dtheta, dpsi] = rates;
            let (sp, cp) = phi.sin_cos();
            let (st, ct) = theta.sin_cos();
            [
                dphi - dpsi * st,
                dtheta * cp + dpsi * sp * ct,
                -dtheta * sp + dpsi * cp * ct,
            ]
        }
    };
    BaseState {
        angles_rad: angles,
        body_rates_rad_s: body,
        specific_force_m_s2: None,
        t_s: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. (15) advanced from a nearby anchor equals its direct evaluation to
    /// rounding (that of the direct evaluation's argument `w t + p`, ~2e-15 at
    /// `t` = 160 s, times the amplitudes 0.083 rad and 0.0066 rad/s).
    #[test]
    fn eq15_from_an_anchor_matches_direct_evaluation() {
        let b = BaseTrajectory::from(BaseMotion::PaperEq15);
        for t_a in [0.0, 3.7, 19.6, 80.0, 159.9] {
            let anchor = b.at(t_a);
            for dt in [-1e-3, -2.5e-4, 0.0, 1e-7, 1e-4, 5e-4, 1e-3, 0.1, 2.0] {
                let (near, direct) = (b.at_near(t_a + dt, &anchor), b.at(t_a + dt));
                assert_eq!(near.t_s, direct.t_s);
                for k in 0..3 {
                    let (a, ad) = (near.angles_rad[k], direct.angles_rad[k]);
                    assert!((a - ad).abs() < 1e-15, "{t_a} + {dt}: {a} vs {ad}");
                    let (r, rd) = (near.body_rates_rad_s[k], direct.body_rates_rad_s[k]);
                    assert!((r - rd).abs() < 1e-16, "{t_a} + {dt}: {r} vs {rd}");
                }
            }
        }
    }

    #[test]
    fn eq15_has_the_paper_amplitudes() {
        let m = BaseMotion::PaperEq15;
        // At t = 0: angle = 0.083 sin(-pi/2) = -0.083, rate = 0.00664 cos(-pi/2) = 0.
        let s = m.at(0.0);
        assert!((s.angles_rad[2] + 0.083).abs() < 1e-15);
        assert!(s.body_rates_rad_s[2].abs() < 1e-15);
        // A quarter period later the rate peaks at 0.083*0.08.
        let t = core::f64::consts::FRAC_PI_2 / 0.08;
        assert!((m.at(t).body_rates_rad_s[0] - 0.00664).abs() < 1e-12);
        assert_eq!(m.expanded().at(t), m.at(t));
    }

    /// The rates are the exact derivatives of the angles (central differences).
    #[test]
    fn rates_are_derivatives_of_angles() {
        let m = BaseMotion::Sinusoids {
            roll: vec![Sinusoid {
                amplitude_rad: 0.1,
                frequency_rad_s: 0.7,
                phase_rad: 0.3,
            }],
            pitch: vec![],
            yaw: vec![
                Sinusoid {
                    amplitude_rad: 0.05,
                    frequency_rad_s: 2.0,
                    phase_rad: 0.0,
                },
                Sinusoid {
                    amplitude_rad: 0.01,
                    frequency_rad_s: 5.0,
                    phase_rad: 1.0,
                },
            ],
            kinematics: Kinematics::AngleRates,
        };
        let (t, h) = (1.3, 1e-6);
        let d = |i: usize| (m.at(t + h).angles_rad[i] - m.at(t - h).angles_rad[i]) / (2.0 * h);
        for i in 0..3 {
            assert!((m.at(t).body_rates_rad_s[i] - d(i)).abs() < 1e-8);
        }
    }

    #[test]
    fn projection_on_the_gimbal_axes() {
        let s = BaseState {
            body_rates_rad_s: [0.1, 0.2, 0.3],
            ..BaseState::default()
        };
        assert_eq!(s.projected_rates_rad_s(0.0), [0.3, 0.2]);
        let w = s.projected_rates_rad_s(core::f64::consts::FRAC_PI_2);
        assert!((w[1] + 0.1).abs() < 1e-15);
    }

    #[test]
    fn zyx_reduces_to_angle_rates_at_zero_attitude() {
        let m = BaseMotion::ConstantRate {
            roll_rad_s: 0.1,
            pitch_rad_s: 0.2,
            yaw_rad_s: 0.3,
            kinematics: Kinematics::EulerZyx,
        };
        let s = m.at(0.0);
        for i in 0..3 {
            assert!((s.body_rates_rad_s[i] - [0.1, 0.2, 0.3][i]).abs() < 1e-15);
        }
    }
}
