//! "Design = paper": every controller gain of the platform from the plant
//! parameters, the gyro and the specifications ([`DesignTargets`]), by the
//! paper's formulas (6)-(14) as corrected in `NOTES.md`, with a provenance
//! record per gain (value, unit, formula, inputs) that reports can print.
//!
//! Per axis (independent joint control):
//!
//! - **Position** ([`PositionGains`]): `K`, `a` from (6) with `J_max`,
//!   `F_v,min`; `K_p = max(` (8) with `F_c,max` and the PD error bound`,`
//!   the rise time`)`; `K_d` from (9). Fine PID: `K_p` from the hunting
//!   amplitude (11) with the `(1 + M)` slip overshoot, for an amplitude of
//!   `hunting_margin * precision` in the worse direction; `K_d` for the slip
//!   damping ratio `zeta` (mass `J_max`, stiffness `R K_tau K_p`, damping
//!   `F_v,min + R K_tau K_d`); `K_i` from the period (11), limited to a fraction
//!   of the Routh bound `K_i < K_p (a + K K_d)` of PID around `K/(s(s+a))`.
//!   Ellipse (10): `e_lim` a multiple of the PD's stick error
//!   `F_s,max/(R K_tau K_p)`, `qdot_lim = w_n e_lim` with `w_n = sqrt(K min(K_p, K_p,fine))`.
//! - **Cascade** ([`CascadeGains`]): inner PI by (12)-(13) on
//!   `K/(tau s + 1)`, `K = R K_tau/F_v,min`, `tau = J_max/F_v,min`. Outer PI on
//!   the paper's (14) model, *reading* the closed inner loop as the first-order
//!   lag `w_b/(s + w_b)` (`K_eq = a_eq = w_b`, its -3 dB bandwidth, unit DC
//!   gain) times the gyro (4): the largest `K_i` whose phase margin is at least
//!   the target, searched over `K_p` (see [`search_pi`]). The margins of the
//!   cascade as built (outer PI around the exact closed inner loop and the
//!   gyro) are then computed and reported.
//! - **Friction compensation** ([`FrictionCompGains`]): PI on the gyro rate,
//!   designed like the outer loop on the raw plant `K = R K_tau/J_max`,
//!   `a = F_v,min/J_max`; feed-forward = the nominal static friction model
//!   divided by `R K_tau`.
//!
//! The paper designs in continuous time; `NOTES.md` warns that the sampled
//! loop has less margin. Every loop is therefore also checked sampled with the
//! controller's [`Timing`] (the run's sample time `T = 1/control_rate_hz` and
//! computation delay `d`: exact ZOH of the plant paths with the command applied
//! `d` after the sample, forward-Euler PIs; the models of [`crate::loops`]) and
//! the margins are reported in [`AxisChecks`]. For the paper's platform with the default targets the
//! outer loop designed on the paper's model (50 deg there) keeps only about
//! 25 deg as built and 9 deg sampled: `outer.design_model = "sampled"` imposes
//! the target on the sampled cascade instead (`tests::outer_design_on_as_built_and_sampled_loops`).
//!
//! # Choices the paper leaves open (each configurable or documented here)
//!
//! - Fine `K_i`: the period target of (11) is met in *both* directions (the
//!   larger of the two `K_i`), then limited to `fine_routh_fraction` of the
//!   Routh bound; at 0.5 the sampled fine loop has a lower gain margin of 0.5
//!   (6 dB) when the limit is active.
//! - Fine `K_d`: for the slip damping ratio with the *least* viscous friction
//!   and the largest inertia (worst damping); clipped at 0 if friction alone suffices.
//! - Inner anti-windup: back-calculation with `k_t = K_i/K_p = 1/T_i` (the
//!   usual `1/T_i`-order choice for a PI), at most `1/T_s`.
//! - Outer schedule: the standstill `m K_i` is reported relative to (14)
//!   ([`AxisChecks::standstill_ki_ratio`]) but not limited: the axis is stuck
//!   there and the linear model does not hold.
//!
//! # Example
//!
//! ```
//! use azel_design::design::{paper_design, DesignTargets, InertialChoice};
//! use azel_design::tf::Timing;
//! use azel_plant::{sensors::GyroParams, FrictionModel, PlatformParams};
//!
//! let plant = PlatformParams::paper(FrictionModel::Static);
//! // Sampled at 1 kHz, the command applied 0.1 ms after the sensors are read.
//! let timing = Timing::new(1e-3, 1e-4).expect("0 <= d <= T");
//! let d = paper_design(&plant, &GyroParams::default(), &DesignTargets::default(), timing)?;
//! let az = &d.axes[0];
//! assert!(az.checks.cascade_as_built.stable);
//! // Every gain explains itself:
//! let kd = d.provenance.iter().find(|p| p.gain == "position.kd_v_s_per_rad").unwrap();
//! assert!(kd.formula.starts_with("eq. (9)"));
//! let config = d.platform_config(InertialChoice::Cascade);
//! azel_control::PlatformController::new(config).expect("azel-control accepts the design");
//! # Ok::<(), azel_design::design::PaperDesignError>(())
//! ```
//!
//! Cost: one design of both axes takes about 1 s in a debug build (the PI
//! searches dominate; `cargo test -p azel-design design::`).

mod targets;
#[cfg(test)]
mod tests;

pub use targets::{
    DesignTargets, FrictionCompTargets, InnerTargets, OuterDesignModel, OuterTargets,
    PositionTargets,
};

use azel_control::{
    AntiWindup, CascadeGains, FrictionCompGains, InertialLaw, IntegratorForm, KiSchedule,
    PlatformConfig, PositionGains, StribeckVolts,
};
use azel_plant::sensors::GyroParams;
use azel_plant::{AxisParams, ParamError, PlatformParams};
use nalgebra::Complex;
use serde::Serialize;

use crate::error::DesignError;
use crate::loops::{self, SampledPlant};
use crate::margins::{self, FreqGrid, PiLoopTable};
use crate::paper::{self, GyroLoop, StictionSide};
use crate::poly::Poly;
use crate::tf::{DiscreteTf, Tf, Timing};

/// Axis names in index order.
pub const AXES: [&str; 2] = ["azimuth", "elevation"];

/// Why [`paper_design`] refused or failed. Each variant names the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PaperDesignError {
    /// The platform parameters are not physical.
    #[error("plant: {0}")]
    Plant(ParamError),
    /// The gyro parameters are not physical.
    #[error("gyro: {0}")]
    Gyro(ParamError),
    /// A design target is out of range.
    #[error("targets.{field} = {value}: expected {allowed}")]
    Target {
        /// Dotted field path inside [`DesignTargets`].
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A formula refused its inputs for one axis.
    #[error("{axis}: {step}: {source}")]
    Step {
        /// Axis name.
        axis: &'static str,
        /// Which gain was being designed.
        step: &'static str,
        /// The formula's error (names its input).
        #[source]
        source: DesignError,
    },
    /// No PI gains inside (14) reach the phase-margin target.
    #[error(
        "{axis}: no PI gains for the {loop_name} reach a phase margin of {target_deg} deg inside (14); lower the target"
    )]
    NoFeasiblePi {
        /// Axis name.
        axis: &'static str,
        /// `outer loop` or `friction compensation`.
        loop_name: &'static str,
        /// The target, degrees.
        target_deg: f64,
    },
    /// azel-control refused a designed parameter (a bug of the design if it happens).
    #[error("{axis}: azel-control refused `{parameter}` (allowed: {allowed})")]
    Control {
        /// Axis name.
        axis: &'static str,
        /// Parameter named by azel-control.
        parameter: &'static str,
        /// What azel-control allows.
        allowed: &'static str,
    },
}

/// One named input of a formula.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Input {
    /// Name as in the formula.
    pub name: &'static str,
    /// Value (unit in the name or the formula).
    pub value: f64,
}

/// Where one gain came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainProvenance {
    /// `azimuth` or `elevation`.
    pub axis: &'static str,
    /// Gain path, e.g. `position.kp_v_per_rad`.
    pub gain: &'static str,
    /// Designed value.
    pub value: f64,
    /// Unit of `value`.
    pub unit: &'static str,
    /// The equation used, e.g. `eq. (9): K_d = (2 sqrt(K K_p) - a)/K`.
    pub formula: &'static str,
    /// Its inputs.
    pub inputs: Vec<Input>,
    /// What was limited or chosen, if anything.
    pub note: Option<String>,
}

/// Result of [`search_pi`]: the chosen PI point and its margins on the design loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PiPoint {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain, 1/s times `kp`'s unit.
    pub ki: f64,
    /// Boundary (14) at `kp`.
    pub ki_max: f64,
    /// `ki / ki_max` (< 1 inside (14)).
    pub ki_ratio: f64,
    /// Phase margin of the design loop, degrees.
    pub phase_margin_deg: f64,
    /// Gain margin of the design loop (ratio).
    pub gain_margin: f64,
}

/// Margins of a loop as actually built.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopCheck {
    /// Closed loop asymptotically stable (roots of its characteristic polynomial).
    pub stable: bool,
    /// Largest real part of the closed-loop poles, 1/s.
    pub max_pole_real: f64,
    /// Phase margin, degrees.
    pub phase_margin_deg: f64,
    /// Gain margin (ratio; infinite if the phase never crosses -180 deg).
    pub gain_margin: f64,
    /// Delay margin, s.
    pub delay_margin_s: f64,
}

/// Margins of a loop sampled with the controller's [`Timing`] (ZOH plant with
/// the computation delay, forward-Euler PI), on a grid up to Nyquist.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampledMargins {
    /// Phase margin, degrees.
    pub phase_margin_deg: f64,
    /// Gain margin (ratio).
    pub gain_margin: f64,
    /// Delay margin, s.
    pub delay_margin_s: f64,
}

impl SampledMargins {
    fn of(l: impl Fn(f64) -> Complex<f64>, ts: f64) -> Result<Self, DesignError> {
        let m = margins::margins(l, &FreqGrid::up_to_nyquist(1e-3, ts, 4000)?);
        Ok(Self {
            phase_margin_deg: m.phase_margin_deg(),
            gain_margin: m.gain_margin_ratio(),
            delay_margin_s: m.delay_margin_s,
        })
    }
}

/// Intermediate results of one axis, for reports and tests: the loops on the
/// design's own models (a two-mass axis designed as one rigid body, no filters:
/// [`paper_design`] is given neither). The checks of the gains as run, with the
/// mode and the filters, and the warnings, are [`crate::report::platform_report`]'s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisChecks {
    /// Position plant (6) `K/(s(s+a))`.
    pub position_plant: paper::PositionPlant,
    /// Rate plant of the inner loop.
    pub velocity_plant: paper::VelocityPlant,
    /// Predicted hunting per direction `[positive, negative]` with the fine gains
    /// (`None` for a direction without stiction drop, `F_s <= F_c`).
    pub hunting: [Option<paper::HuntingEstimate>; 2],
    /// The coarse PD sampled with the timing (loop broken at the command:
    /// `K_p P_angle + K_d P_rate`, delayed ZOH of `K/(s(s+a))` and `K/(s+a)`).
    pub pd_sampled: SampledMargins,
    /// The fine PID sampled likewise, `(K_p + K_i T/(z-1)) P_angle + K_d P_rate`
    /// (linear plant: the axis slipping, no stiction). Conditionally stable: its
    /// gain margin can be a lower one (< 1; equal to `fine_routh_fraction` when
    /// `K_i` is Routh-limited).
    pub fine_sampled: SampledMargins,
    /// Slip damping ratio achieved with the fine `K_d` (>= target if `K_d` clipped at 0).
    pub fine_slip_damping: f64,
    /// Routh bound `K_p (a + K K_d)` of the fine PID, V/(rad s).
    pub fine_ki_routh_bound: f64,
    /// True if the period target asked for more `K_i` than allowed.
    pub fine_ki_limited: bool,
    /// Inner closed-loop -3 dB bandwidth `w_b`, rad/s (the outer design's `K_eq = a_eq`).
    pub inner_bandwidth_rad_s: f64,
    /// Outer PI on the design model (14).
    pub outer_design: PiPoint,
    /// The cascade as built (exact inner closed loop) with the outer PI.
    pub cascade_as_built: LoopCheck,
    /// The cascade sampled with the timing: outer PI around the sampled inner
    /// loop, delayed ZOH of the tachometer and gyro paths.
    pub cascade_sampled: SampledMargins,
    /// `m K_i / K_i,max`: the standstill gain relative to (14) (the axis is stuck
    /// there, so the linear model does not apply; reported, not limited).
    pub standstill_ki_ratio: f64,
    /// Friction-compensation PI on its design loop (14).
    pub friction_comp_design: PiPoint,
    /// The friction-compensation loop sampled with the timing.
    pub friction_comp_sampled: SampledMargins,
}

/// The complete design of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisDesign {
    /// Position mode.
    pub position: PositionGains<f64>,
    /// Inertial cascade.
    pub cascade: CascadeGains<f64>,
    /// Friction-compensation inertial controller.
    pub friction_comp: FrictionCompGains<f64>,
    /// Intermediate results and verifications.
    pub checks: AxisChecks,
}

/// Which inertial-mode law [`PaperDesign::platform_config`] installs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InertialChoice {
    /// The cascade of Fig. 4.
    Cascade,
    /// Single loop with static friction compensation.
    FrictionCompensation,
}

/// Output of [`paper_design`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperDesign {
    /// The targets used.
    pub targets: DesignTargets,
    /// The controller timing the sampled checks and searches used.
    pub timing: Timing,
    /// Amplifier limits `[az, el]`, V.
    pub limit_v: [f64; 2],
    /// Per axis `[azimuth, elevation]`.
    pub axes: [AxisDesign; 2],
    /// One record per designed gain, both axes.
    pub provenance: Vec<GainProvenance>,
}

impl PaperDesign {
    /// The run-time configuration with the chosen inertial law,
    /// `limit_v` = the amplifier limits.
    pub fn platform_config(&self, law: InertialChoice) -> PlatformConfig<f64> {
        let [a, e] = &self.axes;
        PlatformConfig {
            sample_time_s: self.timing.sample_time_s,
            limit_v: self.limit_v,
            position: [a.position, e.position],
            inertial: match law {
                InertialChoice::Cascade => InertialLaw::Cascade([a.cascade, e.cascade]),
                InertialChoice::FrictionCompensation => {
                    InertialLaw::FrictionCompensation([a.friction_comp, e.friction_comp])
                }
            },
            filters: Default::default(),
        }
    }
}

/// Frequency grid of the design searches and checks, rad/s.
fn design_grid() -> FreqGrid {
    FreqGrid::log(1e-3, 1e5, 2000).expect("constant grid is valid")
}

struct Recorder<'a> {
    axis: &'static str,
    out: &'a mut Vec<GainProvenance>,
}

impl Recorder<'_> {
    fn rec(
        &mut self,
        gain: &'static str,
        value: f64,
        unit: &'static str,
        formula: &'static str,
        inputs: &[(&'static str, f64)],
        note: Option<String>,
    ) -> f64 {
        self.out.push(GainProvenance {
            axis: self.axis,
            gain,
            value,
            unit,
            formula,
            inputs: inputs
                .iter()
                .map(|&(name, value)| Input { name, value })
                .collect(),
            note,
        });
        value
    }
}

/// The PI point on `loop_` with phase margin `>= pm_target_deg` (and stable,
/// inside (14)) that maximises `K_i`.
///
/// For each `K_p` of a grid over the stable range of (14) the largest
/// admissible `K_i` is found by bisection on `(0, K_i,max)` (the phase margin of
/// a PI loop falls as `K_i` grows at fixed `K_p`); a second, finer grid around
/// the best `K_p` refines it. `None` if no `K_p` reaches the target.
pub fn search_pi(loop_: &GyroLoop, pm_target_deg: f64) -> Option<PiPoint> {
    let table = PiLoopTable::new(
        &design_grid(),
        |w| loop_.plant_freq_response(w),
        |w| loop_.plant_freq_response(w) * Complex::new(0.0, -1.0 / w),
    );
    search_pi_with(loop_, 60, &|kp, ki| {
        loop_.is_stable(kp, ki)
            && table.phase_margin_deg(kp, ki, |w| loop_.loop_freq_response(kp, ki, w))
                >= pm_target_deg
    })
}

/// As [`search_pi`] with any admissibility test `ok(kp, ki)` (e.g. the margin of
/// another model of the same loop), searched inside (14) of `loop_` on `n`
/// values of `K_p`; the returned margins are those of `loop_`.
pub fn search_pi_with(loop_: &GyroLoop, n: u32, ok: &dyn Fn(f64, f64) -> bool) -> Option<PiPoint> {
    let grid = design_grid();
    let best_ki_at = |kp: f64| -> Option<f64> {
        let ki_max = loop_.ki_max(kp)?;
        let mut lo = 1e-6 * ki_max;
        if !ok(kp, lo) {
            return None;
        }
        let mut hi = ki_max;
        for _ in 0..60 {
            if hi / lo - 1.0 < 1e-5 {
                break;
            }
            let mid = (lo * hi).sqrt();
            if ok(kp, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    };
    let (_, kp_hi) = loop_.kp_range();
    let mut best: Option<(f64, f64)> = None;
    let scan = |kps: &mut dyn Iterator<Item = f64>, best: &mut Option<(f64, f64)>| {
        for kp in kps {
            if let Some(ki) = best_ki_at(kp)
                && best.is_none_or(|(_, b)| ki > b)
            {
                *best = Some((kp, ki));
            }
        }
    };
    let step = kp_hi / f64::from(n + 1);
    scan(&mut (1..=n).map(|j| step * f64::from(j)), &mut best);
    let (kp0, _) = best?;
    let fine = step / 10.0;
    scan(
        &mut (-10..=10)
            .map(|j| kp0 + fine * f64::from(j))
            .filter(|&kp| kp > 0.0 && kp < kp_hi),
        &mut best,
    );
    let (kp, ki) = best?;
    let ki_max = loop_.ki_max(kp)?;
    let m = margins::margins(|w| loop_.loop_freq_response(kp, ki, w), &grid);
    Some(PiPoint {
        kp,
        ki,
        ki_max,
        ki_ratio: ki / ki_max,
        phase_margin_deg: m.phase_margin_deg(),
        gain_margin: m.gain_margin_ratio(),
    })
}

/// Outer PI around the exact closed inner loop and the gyro.
struct CascadeModel {
    k: f64,
    tau_s: f64,
    inner_kp: f64,
    inner_ki: f64,
    omega_g: f64,
    damping_g: f64,
}

impl CascadeModel {
    fn inner_open(&self, s: Complex<f64>) -> Complex<f64> {
        (Complex::new(self.inner_kp, 0.0) + Complex::new(self.inner_ki, 0.0) / s) * self.k
            / (s * self.tau_s + 1.0)
    }

    fn inner_closed(&self, s: Complex<f64>) -> Complex<f64> {
        let l = self.inner_open(s);
        l / (l + 1.0)
    }

    fn gyro(&self, s: Complex<f64>) -> Complex<f64> {
        let wg = self.omega_g;
        Complex::new(wg * wg, 0.0) / (s * s + s * (2.0 * self.damping_g * wg) + wg * wg)
    }

    fn outer_loop(&self, kp: f64, ki: f64, w: f64) -> Complex<f64> {
        let s = Complex::new(0.0, w);
        (Complex::new(kp, 0.0) + Complex::new(ki, 0.0) / s) * self.inner_closed(s) * self.gyro(s)
    }

    /// Characteristic polynomial `s D_i D_g + (kp s + ki) N_i w_g^2`.
    fn char_poly(&self, kp: f64, ki: f64) -> Poly {
        let wg = self.omega_g;
        let n_i = Poly::from_desc(&[self.k * self.inner_kp, self.k * self.inner_ki]);
        let d_i = Poly::from_desc(&[
            self.tau_s,
            1.0 + self.k * self.inner_kp,
            self.k * self.inner_ki,
        ]);
        let d_g = Poly::from_desc(&[1.0, 2.0 * self.damping_g * wg, wg * wg]);
        let lhs = &(&Poly::x() * &d_i) * &d_g;
        let rhs = &(&Poly::from_desc(&[kp, ki]) * &n_i).scale(wg * wg);
        &lhs + rhs
    }

    fn check(&self, kp: f64, ki: f64) -> Result<LoopCheck, DesignError> {
        let roots = self.char_poly(kp, ki).roots()?;
        let max_re = roots.iter().map(|r| r.re).fold(f64::NEG_INFINITY, f64::max);
        let m = margins::margins(|w| self.outer_loop(kp, ki, w), &design_grid());
        Ok(LoopCheck {
            stable: max_re < 0.0,
            max_pole_real: max_re,
            phase_margin_deg: m.phase_margin_deg(),
            gain_margin: m.gain_margin_ratio(),
            delay_margin_s: m.delay_margin_s,
        })
    }
}

impl CascadeModel {
    /// Sampled cascade: `u = C_i (r - y_tach)` applied `d` after the sample,
    /// `r = C_o (0 - y_gyro)`, with the delayed ZOH of `u -> tach` and `u -> gyro`,
    /// so the outer loop broken at `r` is `C_o C_i P_gyro / (1 + C_i P_tach)`.
    fn sampled_parts(&self, timing: Timing) -> Result<SampledCascade, DesignError> {
        let wg = self.omega_g;
        let rate = Tf::from_desc(&[self.k], &[self.tau_s, 1.0])?;
        let gyro = Tf::from_desc(&[wg * wg], &[1.0, 2.0 * self.damping_g * wg, wg * wg])?;
        let ts = timing.sample_time_s;
        Ok(SampledCascade {
            p_tach: SampledPlant::new(&rate, timing)?,
            p_gyro: SampledPlant::new(&rate.series(&gyro), timing)?,
            ci: DiscreteTf::pi_forward_euler(self.inner_kp, self.inner_ki, ts)?,
            ts,
        })
    }

    fn sampled(&self, kp: f64, ki: f64, timing: Timing) -> Result<SampledMargins, DesignError> {
        let parts = self.sampled_parts(timing)?;
        SampledMargins::of(|w| parts.outer_loop(kp, ki, w), timing.sample_time_s)
    }

    /// Hurwitz test of the characteristic polynomial by its Routh array (a
    /// few divisions, where the roots cost an eigenvalue problem per call of
    /// the outer search). It can differ from the roots' signs only within
    /// rounding of the stability boundary, where the phase margin is ~0 and
    /// the search refuses the point either way.
    fn is_stable(&self, kp: f64, ki: f64) -> bool {
        crate::routh::routh_hurwitz(&self.char_poly(kp, ki)).is_ok_and(|r| r.is_stable())
    }
}

struct SampledCascade {
    p_tach: SampledPlant,
    p_gyro: SampledPlant,
    ci: DiscreteTf,
    ts: f64,
}

impl SampledCascade {
    /// The sampled outer PI (forward Euler) at `w`.
    fn outer_pi(&self, kp: f64, ki: f64, w: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, w * self.ts);
        Complex::new(kp, 0.0) + ki * self.ts / (z1 - 1.0)
    }

    /// What the outer PI drives: `C_i P_gyro / (1 + C_i P_tach)` at `w`.
    fn outer_plant(&self, w: f64) -> Complex<f64> {
        let cid = self.ci.freq_response(w);
        cid * self.p_gyro.freq_response(w) / (cid * self.p_tach.freq_response(w) + 1.0)
    }

    fn outer_loop(&self, kp: f64, ki: f64, w: f64) -> Complex<f64> {
        self.outer_pi(kp, ki, w) * self.outer_plant(w)
    }
}

/// Sampled position loops (see [`AxisChecks::pd_sampled`]).
fn sampled_position_loop(
    pp: &paper::PositionPlant,
    g: &PositionGains<f64>,
    fine: bool,
    timing: Timing,
) -> Result<SampledMargins, DesignError> {
    let angle = SampledPlant::new(&Tf::from_desc(&[pp.k], &[1.0, pp.a, 0.0])?, timing)?;
    let rate = SampledPlant::new(&Tf::from_desc(&[pp.k], &[1.0, pp.a])?, timing)?;
    let (kp, ki, kd) = if fine {
        (
            g.kp_fine_v_per_rad,
            g.ki_fine_v_per_rad_s,
            g.kd_fine_v_s_per_rad,
        )
    } else {
        (g.kp_v_per_rad, 0.0, g.kd_v_s_per_rad)
    };
    let ts = timing.sample_time_s;
    SampledMargins::of(
        |w| {
            let c = loops::pi_freq_response(kp, ki, ts, w);
            c * angle.freq_response(w) + kd * rate.freq_response(w)
        },
        ts,
    )
}

fn sampled_gyro_loop(
    g: &GyroLoop,
    kp: f64,
    ki: f64,
    timing: Timing,
) -> Result<SampledMargins, DesignError> {
    let plant = SampledPlant::new(&g.plant_tf()?, timing)?;
    let ts = timing.sample_time_s;
    SampledMargins::of(
        |w| loops::pi_freq_response(kp, ki, ts, w) * plant.freq_response(w),
        ts,
    )
}

fn stiction_sides(axis: &AxisParams) -> [StictionSide; 2] {
    let f = &axis.friction;
    [f.positive, f.negative].map(|s| StictionSide {
        f_s_nm: s.static_nm,
        f_c_nm: s.coulomb_nm,
    })
}

/// Designs every gain of both axes (module docs) and records where each came from.
///
/// # Errors
/// [`PaperDesignError::Plant`] / [`PaperDesignError::Gyro`] for non-physical
/// parameters, [`PaperDesignError::Target`] for a bad target, and
/// [`PaperDesignError::Step`] / [`PaperDesignError::NoFeasiblePi`] when a
/// formula has no solution for the given numbers.
pub fn paper_design(
    plant: &PlatformParams,
    gyro: &GyroParams,
    targets: &DesignTargets,
    timing: Timing,
) -> Result<PaperDesign, PaperDesignError> {
    plant.validate().map_err(PaperDesignError::Plant)?;
    gyro.validate().map_err(PaperDesignError::Gyro)?;
    targets.validate()?;
    // A two-mass axis is designed as one rigid body below its mode (J_m + J_l).
    let j_max = plant.rigid_max_inertia_kg_m2();
    let design_axis = |i: usize| -> Result<(AxisDesign, Vec<GainProvenance>), PaperDesignError> {
        let mut provenance = Vec::new();
        let mut rec = Recorder {
            axis: AXES[i],
            out: &mut provenance,
        };
        // The axis's current loop in series with its torque in every sampled check.
        let timing = timing
            .with_current_loop(plant.axes()[i].actuator.current_loop_bandwidth_hz)
            .map_err(|source| PaperDesignError::Step {
                axis: AXES[i],
                step: "current loop",
                source,
            })?;
        let d = design_one_axis(plant.axes()[i], j_max[i], gyro, targets, timing, &mut rec)?;
        Ok((d, provenance))
    };
    // The axes are independent: designed on two threads, recorded in axis
    // order, the azimuth's refusal reported first (as when designed in turn).
    let (az, el) = std::thread::scope(|sc| {
        let el = sc.spawn(|| design_axis(1));
        let az = design_axis(0);
        (
            az,
            el.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
        )
    });
    let (az, mut provenance) = az?;
    let (el, el_provenance) = el?;
    provenance.extend(el_provenance);
    Ok(PaperDesign {
        targets: *targets,
        timing,
        limit_v: [
            plant.azimuth.drive.amplifier_limit_v,
            plant.elevation.drive.amplifier_limit_v,
        ],
        axes: [az, el],
        provenance,
    })
}

/// What every per-loop step of one axis reads: its parameters, `J_max` and the
/// drive and friction numbers the formulas use.
struct AxisData<'a> {
    axis: &'a AxisParams,
    j_max: f64,
    /// Gear ratio `R`.
    r: f64,
    /// Torque constant `K_tau`, N m/V.
    kt: f64,
    /// `R K_tau`, N m/V.
    rk: f64,
    /// `F_v,min`, N m s/rad.
    fv: f64,
    /// Stiction per direction `[positive, negative]`.
    sides: [StictionSide; 2],
}

/// Maps a formula's error to the step of the axis design it failed in.
fn step(axis: &'static str, step: &'static str) -> impl Fn(DesignError) -> PaperDesignError {
    move |source| PaperDesignError::Step { axis, step, source }
}

/// Maps `azel-control`'s refusal of a designed parameter.
fn control(axis: &'static str, e: azel_control::ConfigError) -> PaperDesignError {
    PaperDesignError::Control {
        axis,
        parameter: e.parameter,
        allowed: e.allowed,
    }
}

/// The designed gains of every loop of one axis, in the order of the paper:
/// position PD (8)-(9), fine PID (11), ellipse (10), inner PI (12)-(13), outer
/// PI (14) with its schedule, friction compensation; then the sampled checks.
fn design_one_axis(
    axis: &AxisParams,
    j_max: f64,
    gyro: &GyroParams,
    t: &DesignTargets,
    timing: Timing,
    rec: &mut Recorder<'_>,
) -> Result<AxisDesign, PaperDesignError> {
    let name = rec.axis;
    let ax = AxisData {
        axis,
        j_max,
        r: axis.drive.gear_ratio,
        kt: axis.drive.torque_constant_nm_per_v,
        rk: axis.drive.axis_torque_per_volt(),
        fv: axis.friction.viscous_min(),
        sides: stiction_sides(axis),
    };
    let p = &t.position;
    let (pp, kp, kd) = position_pd(&ax, p, rec)?;
    let fine = fine_pid(&ax, &pp, kp, p, rec)?;
    let (e_lim, qdot_lim) = ellipse(&ax, &pp, kp, fine.kp, p, rec);
    let position = PositionGains {
        kp_v_per_rad: kp,
        kd_v_s_per_rad: kd,
        kp_fine_v_per_rad: fine.kp,
        ki_fine_v_per_rad_s: fine.ki,
        kd_fine_v_s_per_rad: fine.kd,
        e_lim_rad: e_lim,
        qdot_lim_rad_s: qdot_lim,
        hysteresis: p.hysteresis,
        bias_decay_s: p.bias_decay_s,
        anti_windup: AntiWindup::ConditionalIntegration,
    };
    let pd_sampled = sampled_position_loop(&pp, &position, false, timing)
        .map_err(step(name, "position PD sampled"))?;
    let fine_sampled = sampled_position_loop(&pp, &position, true, timing)
        .map_err(step(name, "position fine PID sampled"))?;

    let inner = inner_pi_design(&ax, gyro, t, timing.sample_time_s, rec)?;
    let outer = outer_pi_design(&ax, &inner, gyro, t, timing, rec)?;
    let cascade = CascadeGains {
        inner_kp_v_s_per_rad: inner.kp,
        inner_ki_v_per_rad: inner.ki,
        inner_anti_windup: AntiWindup::BackCalculation {
            tracking_gain_per_s: inner.tracking_gain_per_s,
        },
        outer_kp_large: outer.point.kp,
        outer_ki_large_per_s: outer.point.ki,
        outer_kp_small: outer.point.kp,
        outer_ki_schedule: outer.schedule,
        large_threshold_rad_s: t.outer.large_threshold_rad_s,
        threshold_hysteresis_rad_s: t.outer.threshold_hysteresis_rad_s,
        rate_limit_rad_s: outer.rate_limit_rad_s,
        outer_anti_windup: AntiWindup::ConditionalIntegration,
        outer_integrator_form: IntegratorForm::GainOutsideIntegral,
    };
    let (friction_comp, fcp, friction_comp_sampled) =
        friction_comp_design(&ax, &pp, gyro, t, timing, rec)?;
    choice_records(&ax, t, &outer.point, &friction_comp, rec);

    Ok(AxisDesign {
        position,
        cascade,
        friction_comp,
        checks: AxisChecks {
            position_plant: pp,
            velocity_plant: inner.plant,
            hunting: fine.hunting,
            pd_sampled,
            fine_sampled,
            fine_slip_damping: fine.slip_damping,
            fine_ki_routh_bound: fine.routh_bound,
            fine_ki_limited: fine.ki_limited,
            inner_bandwidth_rad_s: inner.bandwidth_rad_s,
            outer_design: outer.point,
            cascade_as_built: outer.as_built,
            cascade_sampled: outer.sampled,
            standstill_ki_ratio: outer.standstill_ki_ratio,
            friction_comp_design: fcp,
            friction_comp_sampled,
        },
    })
}

/// The position plant (6) and the coarse PD: `K_p` the larger of (8) (the
/// error bound against `F_c,max`) and the rise time; `K_d` by (9).
fn position_pd(
    ax: &AxisData<'_>,
    p: &PositionTargets,
    rec: &mut Recorder<'_>,
) -> Result<(paper::PositionPlant, f64, f64), PaperDesignError> {
    let name = rec.axis;
    let (r, kt, rk, fv, j_max) = (ax.r, ax.kt, ax.rk, ax.fv, ax.j_max);
    let fc_max = ax.sides[0].f_c_nm.max(ax.sides[1].f_c_nm);
    // ---- Position: coarse PD (6), (8), (9).
    let pp = paper::position_plant(r, kt, j_max, fv).map_err(step(name, "position plant (6)"))?;
    rec.rec(
        "plant.K",
        pp.k,
        "rad/(V s^2)",
        "eq. (6): K = R K_tau / J_max",
        &[("R", r), ("K_tau_nm_per_v", kt), ("J_max_kg_m2", j_max)],
        None,
    );
    rec.rec(
        "plant.a",
        pp.a,
        "1/s",
        "eq. (6): a = F_v,min / J_max",
        &[("F_v_min_nm_s_per_rad", fv), ("J_max_kg_m2", j_max)],
        None,
    );
    let e_pd = p.pd_error_bound_mrad * 1e-3;
    let kp_err = paper::kp_for_error_bound(fc_max, r, kt, e_pd)
        .map_err(step(name, "position.kp_v_per_rad"))?;
    let kp_rise = paper::kp_for_rise_time(pp.k, p.rise_time_s)
        .map_err(step(name, "position.kp_v_per_rad"))?;
    let kp = kp_err.max(kp_rise);
    rec.rec(
        "position.kp_v_per_rad",
        kp,
        "V/rad",
        "max of eq. (8) K_p = F_c,max/(R K_tau e_max) and the rise time K_p = (3.3579/t_r)^2/K",
        &[
            ("F_c_max_nm", fc_max),
            ("R_K_tau_nm_per_v", rk),
            ("e_max_rad", e_pd),
            ("kp_eq8", kp_err),
            ("rise_time_s", p.rise_time_s),
            ("K", pp.k),
            ("kp_rise", kp_rise),
        ],
        Some(if kp_err >= kp_rise {
            "the error bound (8) dominates".into()
        } else {
            "the rise time dominates".into()
        }),
    );
    let kd = paper::kd_critical(pp.k, pp.a, kp).map_err(step(name, "position.kd_v_s_per_rad"))?;
    rec.rec(
        "position.kd_v_s_per_rad",
        kd,
        "V s/rad",
        "eq. (9): K_d = (2 sqrt(K K_p) - a)/K",
        &[("K", pp.k), ("a", pp.a), ("K_p", kp)],
        None,
    );

    Ok((pp, kp, kd))
}

/// The fine PID (11) with the `(1 + M)` slip-overshoot correction of `NOTES.md`
/// (module docs: `K_p` from the hunting amplitude, `K_d` for the slip damping,
/// `K_i` from the period, Routh-limited).
struct FinePid {
    kp: f64,
    ki: f64,
    kd: f64,
    slip_damping: f64,
    routh_bound: f64,
    ki_limited: bool,
    hunting: [Option<paper::HuntingEstimate>; 2],
}

fn fine_pid(
    ax: &AxisData<'_>,
    pp: &paper::PositionPlant,
    kp: f64,
    p: &PositionTargets,
    rec: &mut Recorder<'_>,
) -> Result<FinePid, PaperDesignError> {
    let name = rec.axis;
    let (r, kt, rk, fv, j_max, sides) = (ax.r, ax.kt, ax.rk, ax.fv, ax.j_max, ax.sides);
    // ---- Fine PID (11) with the (1 + M) correction of NOTES.md.
    let a_target = p.hunting_margin * p.precision_mrad * 1e-3;
    let zeta = p.fine_damping;
    let m_over = paper::slip_overshoot(zeta).map_err(step(name, "position.kp_fine_v_per_rad"))?;
    let stick: Vec<(usize, StictionSide)> = sides
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, s)| s.f_s_nm > s.f_c_nm)
        .collect();
    let mut kp_fine = 0.0f64;
    let mut worst = 0.0f64;
    for (_, s) in &stick {
        kp_fine = kp_fine.max(
            paper::kp_for_hunting_amplitude(*s, r, kt, zeta, a_target)
                .map_err(step(name, "position.kp_fine_v_per_rad"))?,
        );
        worst = worst.max(s.f_s_nm - s.f_c_nm);
    }
    let kp_fine = if stick.is_empty() {
        rec.rec(
            "position.kp_fine_v_per_rad",
            kp,
            "V/rad",
            "no stiction drop (F_s <= F_c both ways): K_p,fine = K_p",
            &[("K_p", kp)],
            Some("no hunting to bound".into()),
        )
    } else {
        rec.rec("position.kp_fine_v_per_rad", kp_fine, "V/rad",
            "eq. (11) with NOTES.md: K_p = (1 + M)(F_s - F_c)_max / (2 R K_tau A), M = exp(-pi zeta/sqrt(1 - zeta^2))",
            &[("F_s_minus_F_c_max_nm", worst), ("M", m_over), ("zeta", zeta), ("R_K_tau_nm_per_v", rk),
              ("A_rad", a_target), ("hunting_margin", p.hunting_margin), ("precision_rad", p.precision_mrad * 1e-3)],
            None)
    };
    let kd_raw = (2.0 * zeta * (j_max * rk * kp_fine).sqrt() - fv) / rk;
    let kd_fine = kd_raw.max(0.0);
    rec.rec(
        "position.kd_fine_v_s_per_rad",
        kd_fine,
        "V s/rad",
        "slip damping: K_d = (2 zeta sqrt(J_max R K_tau K_p,fine) - F_v,min) / (R K_tau)",
        &[
            ("zeta", zeta),
            ("J_max_kg_m2", j_max),
            ("R_K_tau_nm_per_v", rk),
            ("K_p_fine", kp_fine),
            ("F_v_min_nm_s_per_rad", fv),
        ],
        (kd_raw < 0.0).then(|| {
            format!("clipped at 0 from {kd_raw}: the viscous friction alone damps more than zeta")
        }),
    );
    let fine_slip_damping = paper::slip_damping_ratio(j_max, fv, r, kt, kp_fine, kd_fine)
        .map_err(step(name, "position.kd_fine_v_s_per_rad"))?;
    let routh = kp_fine * (pp.a + pp.k * kd_fine);
    let ki_cap = p.fine_routh_fraction * routh;
    let mut ki_period = 0.0f64;
    for (_, s) in &stick {
        ki_period = ki_period.max(
            paper::ki_for_hunting_period(*s, kp_fine, p.hunting_period_s)
                .map_err(step(name, "position.ki_fine_v_per_rad_s"))?,
        );
    }
    let fine_ki_limited = stick.is_empty() || ki_period > ki_cap;
    let ki_fine = if fine_ki_limited { ki_cap } else { ki_period };
    rec.rec("position.ki_fine_v_per_rad_s", ki_fine, "V/(rad s)",
        "eq. (11) period: K_i = 4 K_p (F_s + F_c)/(T (F_s - F_c)) (max over directions), limited to f K_p (a + K K_d) (Routh, PID on K/(s(s+a)))",
        &[("T_s", p.hunting_period_s), ("K_p_fine", kp_fine), ("ki_period", ki_period), ("routh_bound", routh),
          ("fraction", p.fine_routh_fraction)],
        fine_ki_limited.then(|| format!(
            "limited by the Routh bound: the period target asked {ki_period:.6e}, the predicted periods are longer")));
    let hunting = [0, 1].map(|d| {
        stick.iter().find(|(i, _)| *i == d).and_then(|(_, s)| {
            paper::hunting_estimate(*s, r, kt, kp_fine, ki_fine, fine_slip_damping).ok()
        })
    });
    Ok(FinePid {
        kp: kp_fine,
        ki: ki_fine,
        kd: kd_fine,
        slip_damping: fine_slip_damping,
        routh_bound: routh,
        ki_limited: fine_ki_limited,
        hunting,
    })
}

/// The commutation ellipse (10): `e_lim` a multiple of the PD's stick error,
/// `qdot_lim = w_n e_lim` with the slower loop's `w_n`.
fn ellipse(
    ax: &AxisData<'_>,
    pp: &paper::PositionPlant,
    kp: f64,
    kp_fine: f64,
    p: &PositionTargets,
    rec: &mut Recorder<'_>,
) -> (f64, f64) {
    let rk = ax.rk;
    let fs_max = ax.sides[0].f_s_nm.max(ax.sides[1].f_s_nm);
    let e_stick = fs_max / (rk * kp);
    let e_lim = p.ellipse_scale * e_stick;
    rec.rec(
        "position.e_lim_rad",
        e_lim,
        "rad",
        "eq. (10): e_lim = c F_s,max/(R K_tau K_p) (c times the PD's stick error)",
        &[
            ("c", p.ellipse_scale),
            ("F_s_max_nm", fs_max),
            ("R_K_tau_nm_per_v", rk),
            ("K_p", kp),
        ],
        None,
    );
    // The slower of the two loops sets the velocity axis: a state entering at
    // (0, qdot_lim) travels about qdot_lim / w_n before the fine controller stops
    // it, which must stay inside e_lim, else the state leaves the ellipse again
    // (with the PD's w_n the azimuth entered, left and re-entered).
    let wn = (pp.k * kp.min(kp_fine)).sqrt();
    let qdot_lim = wn * e_lim;
    rec.rec(
        "position.qdot_lim_rad_s",
        qdot_lim,
        "rad/s",
        "eq. (10): qdot_lim = w_n e_lim, w_n = sqrt(K min(K_p, K_p,fine)) (the slower loop)",
        &[("w_n_rad_s", wn), ("e_lim_rad", e_lim)],
        None,
    );
    (e_lim, qdot_lim)
}

/// The inner rate PI (12)-(13) and the closed inner loop it gives the outer design.
struct InnerDesign {
    plant: paper::VelocityPlant,
    kp: f64,
    ki: f64,
    tracking_gain_per_s: f64,
    model: CascadeModel,
    bandwidth_rad_s: f64,
}

fn inner_pi_design(
    ax: &AxisData<'_>,
    gyro: &GyroParams,
    t: &DesignTargets,
    ts: f64,
    rec: &mut Recorder<'_>,
) -> Result<InnerDesign, PaperDesignError> {
    let name = rec.axis;
    let (r, kt, fv, j_max) = (ax.r, ax.kt, ax.fv, ax.j_max);
    // ---- Cascade: inner PI (12)-(13).
    let vp = paper::velocity_plant(r, kt, j_max, fv).map_err(step(name, "velocity plant"))?;
    let inner = paper::inner_pi(&vp, t.inner.omega_o_rad_s, t.inner.delta)
        .map_err(step(name, "cascade.inner_kp_v_s_per_rad"))?;
    let (w_o, delta) = (t.inner.omega_o_rad_s, t.inner.delta);
    rec.rec(
        "cascade.inner_kp_v_s_per_rad",
        inner.kp,
        "V s/rad",
        "eq. (12): K_p = (2 delta w_o tau - 1)/K, K = R K_tau/F_v,min, tau = J_max/F_v,min",
        &[
            ("delta", delta),
            ("w_o_rad_s", w_o),
            ("tau_s", vp.tau_s),
            ("K", vp.k),
        ],
        None,
    );
    rec.rec(
        "cascade.inner_ki_v_per_rad",
        inner.ki,
        "V/rad",
        "eq. (13): K_i = w_o^2 tau / K",
        &[("w_o_rad_s", w_o), ("tau_s", vp.tau_s), ("K", vp.k)],
        None,
    );
    let kt_raw = inner.ki / inner.kp.max(f64::MIN_POSITIVE);
    let kt_aw = kt_raw.min(1.0 / ts);
    rec.rec(
        "cascade.inner_anti_windup.tracking_gain_per_s",
        kt_aw,
        "1/s",
        "back-calculation tracking gain k_t = K_i/K_p (1/T_i), at most 1/T_s",
        &[("K_i", inner.ki), ("K_p", inner.kp), ("T_s", ts)],
        (kt_raw > kt_aw).then(|| format!("clipped from {kt_raw} to 1/T_s")),
    );
    let model = CascadeModel {
        k: vp.k,
        tau_s: vp.tau_s,
        inner_kp: inner.kp,
        inner_ki: inner.ki,
        omega_g: gyro.natural_frequency_rad_s(),
        damping_g: gyro.damping,
    };
    let grid = design_grid();
    let wb = margins::closed_loop_bandwidth(|w| model.inner_open(Complex::new(0.0, w)), &grid)
        .ok_or(PaperDesignError::Step {
            axis: name,
            step: "inner bandwidth",
            source: DesignError::Infeasible {
                name: "inner_bandwidth",
                value: f64::NAN,
                reason: "|T| never falls below -3 dB on the grid",
            },
        })?;
    rec.rec(
        "checks.inner_bandwidth_rad_s",
        wb,
        "rad/s",
        "-3 dB bandwidth of the closed inner loop (12)-(13), numerically",
        &[("w_o_rad_s", w_o), ("delta", delta)],
        None,
    );

    Ok(InnerDesign {
        plant: vp,
        kp: inner.kp,
        ki: inner.ki,
        tracking_gain_per_s: kt_aw,
        model,
        bandwidth_rad_s: wb,
    })
}

/// The outer PI (14) on the chosen model ([`OuterDesignModel`]; `sampled`: the
/// cascade with the run's [`Timing`]), its checks, and the schedule of Fig. 7.
struct OuterDesign {
    point: PiPoint,
    as_built: LoopCheck,
    sampled: SampledMargins,
    schedule: KiSchedule<f64>,
    standstill_ki_ratio: f64,
    rate_limit_rad_s: f64,
}

fn outer_pi_design(
    ax: &AxisData<'_>,
    inner: &InnerDesign,
    gyro: &GyroParams,
    t: &DesignTargets,
    timing: Timing,
    rec: &mut Recorder<'_>,
) -> Result<OuterDesign, PaperDesignError> {
    let name = rec.axis;
    let (axis, rk) = (ax.axis, ax.rk);
    let (model, wb, ts) = (&inner.model, inner.bandwidth_rad_s, timing.sample_time_s);
    // ---- Outer PI on (14) with K_eq = a_eq = w_b.
    let g_outer = GyroLoop::new(wb, wb, gyro.natural_frequency_rad_s(), gyro.damping)
        .map_err(step(name, "outer loop model"))?;
    let pm_o = t.outer.phase_margin_deg;
    let coarse = FreqGrid::log(1e-2, 1e4, 1000).map_err(step(name, "outer search grid"))?;
    let outer = match t.outer.design_model {
        OuterDesignModel::FirstOrderLag => search_pi(&g_outer, pm_o),
        OuterDesignModel::AsBuilt => {
            let plant = |w: f64| {
                let s = Complex::new(0.0, w);
                model.inner_closed(s) * model.gyro(s)
            };
            let table =
                PiLoopTable::new(&coarse, plant, |w| plant(w) * Complex::new(0.0, -1.0 / w));
            search_pi_with(&g_outer, 30, &|kp, ki| {
                let pi = |w: f64| Complex::new(kp, 0.0) + Complex::new(0.0, -ki / w);
                model.is_stable(kp, ki)
                    && table.phase_margin_deg(kp, ki, |w| pi(w) * plant(w)) >= pm_o
            })
        }
        OuterDesignModel::Sampled => {
            let parts = model
                .sampled_parts(timing)
                .map_err(step(name, "cascade sampled"))?;
            let grid =
                FreqGrid::up_to_nyquist(1e-2, ts, 1000).map_err(step(name, "cascade sampled"))?;
            let table = PiLoopTable::new(
                &grid,
                |w| parts.outer_plant(w),
                |w| parts.outer_pi(0.0, 1.0, w) * parts.outer_plant(w),
            );
            search_pi_with(&g_outer, 30, &|kp, ki| {
                model.is_stable(kp, ki)
                    && table.phase_margin_deg(kp, ki, |w| parts.outer_loop(kp, ki, w)) >= pm_o
            })
        }
    }
    .ok_or(PaperDesignError::NoFeasiblePi {
        axis: name,
        loop_name: "outer loop",
        target_deg: pm_o,
    })?;
    let outer_inputs = [
        ("K_eq", wb),
        ("a_eq", wb),
        ("w_g_rad_s", gyro.natural_frequency_rad_s()),
        ("d_g", gyro.damping),
        ("pm_target_deg", pm_o),
        ("pm_deg", outer.phase_margin_deg),
        ("ki_max_eq14", outer.ki_max),
    ];
    rec.rec("cascade.outer_kp_small", outer.kp, "1",
        match t.outer.design_model {
            OuterDesignModel::FirstOrderLag => "eq. (14) model K_eq/(s + a_eq) x gyro (4), K_eq = a_eq = w_b: the K_p whose largest K_i with PM >= target is largest",
            OuterDesignModel::AsBuilt => "inside eq. (14) of K_eq/(s + a_eq) x gyro, PM >= target on the exact closed inner loop x gyro: the K_p with the largest K_i",
            OuterDesignModel::Sampled => "inside eq. (14) of K_eq/(s + a_eq) x gyro, PM >= target on the sampled cascade (ZOH with the computation delay, Euler PIs): the K_p with the largest K_i",
        },
        &outer_inputs, None);
    rec.rec(
        "cascade.outer_ki (schedule base)",
        outer.ki,
        "1/s",
        "largest K_i with PM >= target on the chosen model (bisection at K_p), inside (14)",
        &outer_inputs,
        Some(format!("K_i/K_i,max = {:.4}", outer.ki_ratio)),
    );
    let cascade_as_built = model
        .check(outer.kp, outer.ki)
        .map_err(step(name, "cascade as built"))?;
    let cascade_sampled = model
        .sampled(outer.kp, outer.ki, timing)
        .map_err(step(name, "cascade sampled"))?;
    let mult = t.outer.standstill_ki_multiplier;
    let [v1, v2] = t.outer.schedule_speeds_rad_s;
    let schedule = KiSchedule::from_points(&[
        (0.0, mult * outer.ki),
        (v1, mult * outer.ki),
        (v2, outer.ki),
    ])
    .map_err(|e| control(name, e))?;
    let standstill_ki_ratio = mult * outer.ki / outer.ki_max;
    rec.rec("cascade.outer_ki_schedule", mult * outer.ki, "1/s",
        "Fig. 7: [(0, m K_i), (v1, m K_i), (v2, K_i)]",
        &[("m", mult), ("K_i", outer.ki), ("v1_rad_s", v1), ("v2_rad_s", v2)],
        Some(format!("standstill m K_i / K_i,max = {standstill_ki_ratio:.4} (axis stuck there: linear model does not hold)")));
    let rate_limit = axis.reachable_rate_rad_s();
    rec.rec(
        "cascade.rate_limit_rad_s",
        rate_limit,
        "rad/s",
        "(R K_tau u_max - F_c)/F_v, smaller direction (AxisParams::reachable_rate_rad_s)",
        &[
            ("u_max_v", axis.drive.amplifier_limit_v),
            ("R_K_tau_nm_per_v", rk),
        ],
        None,
    );
    Ok(OuterDesign {
        point: outer,
        as_built: cascade_as_built,
        sampled: cascade_sampled,
        schedule,
        standstill_ki_ratio,
        rate_limit_rad_s: rate_limit,
    })
}

/// The friction-compensation loop: PI on (14) with the raw plant, the nominal
/// static friction as feed-forward; with its sampled check.
fn friction_comp_design(
    ax: &AxisData<'_>,
    pp: &paper::PositionPlant,
    gyro: &GyroParams,
    t: &DesignTargets,
    timing: Timing,
    rec: &mut Recorder<'_>,
) -> Result<(FrictionCompGains<f64>, PiPoint, SampledMargins), PaperDesignError> {
    let name = rec.axis;
    let (axis, rk) = (ax.axis, ax.rk);
    // ---- Friction compensation: PI on (14) with the raw plant, static feed-forward.
    let g_fc = GyroLoop::new(pp.k, pp.a, gyro.natural_frequency_rad_s(), gyro.damping)
        .map_err(step(name, "friction-compensation loop model"))?;
    let pm_f = t.friction_comp.phase_margin_deg;
    let fcp = search_pi(&g_fc, pm_f).ok_or(PaperDesignError::NoFeasiblePi {
        axis: name,
        loop_name: "friction compensation",
        target_deg: pm_f,
    })?;
    let fc_inputs = [
        ("K", pp.k),
        ("a", pp.a),
        ("w_g_rad_s", gyro.natural_frequency_rad_s()),
        ("d_g", gyro.damping),
        ("pm_target_deg", pm_f),
        ("pm_deg", fcp.phase_margin_deg),
        ("ki_max_eq14", fcp.ki_max),
    ];
    rec.rec("friction_comp.kp_v_s_per_rad", fcp.kp, "V s/rad",
        "eq. (14) on K/(s + a) x gyro (4), K = R K_tau/J_max, a = F_v,min/J_max: K_p of the largest K_i with PM >= target",
        &fc_inputs, None);
    rec.rec(
        "friction_comp.ki_v_per_rad",
        fcp.ki,
        "V/rad",
        "largest K_i with PM >= target, inside (14)",
        &fc_inputs,
        Some(format!("K_i/K_i,max = {:.4}", fcp.ki_ratio)),
    );
    let friction_comp_sampled = sampled_gyro_loop(&g_fc, fcp.kp, fcp.ki, timing)
        .map_err(step(name, "friction compensation sampled"))?;
    let volts = |s: &azel_plant::StribeckSide| StribeckVolts {
        coulomb_v: s.coulomb_nm / rk,
        static_v: s.static_nm / rk,
        viscous_v_s_per_rad: s.viscous_nm_s_per_rad / rk,
        stribeck_s_per_rad: s.stribeck_s_per_rad,
    };
    let (pos, neg) = (
        volts(&axis.friction.positive),
        volts(&axis.friction.negative),
    );
    for (g, v) in [
        ("friction_comp.positive.static_v", pos.static_v),
        ("friction_comp.negative.static_v", neg.static_v),
    ] {
        rec.rec(
            g,
            v,
            "V",
            "eq. (3) / (R K_tau): nominal static friction in volts (coulomb_v, viscous likewise)",
            &[("R_K_tau_nm_per_v", rk)],
            None,
        );
    }
    let friction_comp = FrictionCompGains {
        kp_v_s_per_rad: fcp.kp,
        ki_v_per_rad: fcp.ki,
        positive: pos,
        negative: neg,
        direction_rate_threshold_rad_s: t.friction_comp.direction_rate_threshold_rad_s,
        direction_blend_v: t.friction_comp.direction_blend_v,
        anti_windup: AntiWindup::ConditionalIntegration,
    };

    Ok((friction_comp, fcp, friction_comp_sampled))
}

/// Records of the gains taken from the targets as given or copied from another.
fn choice_records(
    ax: &AxisData<'_>,
    t: &DesignTargets,
    outer: &PiPoint,
    fc: &FrictionCompGains<f64>,
    rec: &mut Recorder<'_>,
) {
    let rk = ax.rk;
    let p = &t.position;
    let (pos, neg) = (fc.positive, fc.negative);
    let choice = "target choice (DesignTargets), used as given";
    let same = "same as the small-reference gain (one design point, Fig. 7 large-reference region)";
    let records: [(&'static str, f64, &'static str, &'static str); 12] = [
        ("position.hysteresis", p.hysteresis, "1", choice),
        ("position.bias_decay_s", p.bias_decay_s, "s", choice),
        ("cascade.outer_kp_large", outer.kp, "1", same),
        ("cascade.outer_ki_large_per_s", outer.ki, "1/s", same),
        (
            "cascade.large_threshold_rad_s",
            t.outer.large_threshold_rad_s,
            "rad/s",
            choice,
        ),
        (
            "cascade.threshold_hysteresis_rad_s",
            t.outer.threshold_hysteresis_rad_s,
            "rad/s",
            choice,
        ),
        (
            "friction_comp.direction_rate_threshold_rad_s",
            t.friction_comp.direction_rate_threshold_rad_s,
            "rad/s",
            choice,
        ),
        (
            "friction_comp.direction_blend_v",
            t.friction_comp.direction_blend_v,
            "V",
            choice,
        ),
        (
            "friction_comp.positive.coulomb_v",
            pos.coulomb_v,
            "V",
            "eq. (3) / (R K_tau): F_c+ / (R K_tau)",
        ),
        (
            "friction_comp.negative.coulomb_v",
            neg.coulomb_v,
            "V",
            "eq. (3) / (R K_tau): F_c- / (R K_tau)",
        ),
        (
            "friction_comp.positive.viscous_v_s_per_rad",
            pos.viscous_v_s_per_rad,
            "V s/rad",
            "eq. (3) / (R K_tau): F_v+ / (R K_tau)",
        ),
        (
            "friction_comp.negative.viscous_v_s_per_rad",
            neg.viscous_v_s_per_rad,
            "V s/rad",
            "eq. (3) / (R K_tau): F_v- / (R K_tau)",
        ),
    ];
    for (gain, value, unit, formula) in records {
        rec.rec(
            gain,
            value,
            unit,
            formula,
            &[("R_K_tau_nm_per_v", rk)],
            None,
        );
    }
    rec.rec("anti_windup", 0.0, "-",
        "position fine PID, cascade outer PI, friction compensation: conditional integration; cascade inner: back-calculation (above)",
        &[], None);
}
