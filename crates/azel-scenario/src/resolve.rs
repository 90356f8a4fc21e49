//! Resolution: a loaded [`Scenario`] becomes the one description that design,
//! simulation, reports and campaigns all read — a [`Resolved`] run.
//!
//! Made once per scenario (`azel run`, `paper`, `campaign` and `design` all call
//! [`resolve`]):
//!
//! 1. the controller configuration: the paper's design (`design = "paper"`, from
//!    the plant, the gyro, the targets and the run's own sample time) or the
//!    explicit gains, with the amplifier limits and the sample time of the run;
//! 2. the analysis of those gains *as configured* (every loop continuous and
//!    sampled at the run's sample time, `azel_design::report`);
//! 3. the [`Warning`]s that analysis gives before anything is simulated: an
//!    unstable loop, a sampled phase margin short of its target, a design point
//!    outside its stable region;
//! 4. the engine's [`RunSpec`] (plain data; the engine never designs).
//!
//! ```
//! let s = azel_scenario::builtin("fig10-inertial-lugre").unwrap().load().unwrap();
//! let r = azel_scenario::resolve(&s).unwrap();
//! // The paper's design at 1 kHz is stable with its margins: nothing to warn about.
//! assert!(r.warnings.is_empty(), "{:?}", r.warnings);
//! assert_eq!(r.spec.closed_loop().unwrap().config.sample_time_s, 1e-3);
//! ```

use azel_control::{InertialLaw, PlatformConfig};
use azel_design::design::{InertialChoice, PaperDesign};
use azel_design::report::{PlatformReport, platform_report};
use azel_design::tf::Timing;
use azel_sim::setup::{ClosedLoopSpec, Commands, RunSpec};
use azel_sim::{RunOutput, SimError};

pub use azel_sim::Warning;

use crate::control::{ControlConfig, DesignChoice, InertialLawChoice};
use crate::schema::Scenario;
use crate::validate::FieldError;

/// A phase margin this far below its target (deg) is reported: the design's
/// searches stop within a fraction of a degree of the target.
const MARGIN_TOLERANCE_DEG: f64 = 0.5;

/// A scenario resolved into what runs, with what the design analysis found.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The scenario as loaded (every default filled in).
    pub scenario: Scenario,
    /// What the engine runs.
    pub spec: RunSpec,
    /// The paper's design, when `design = "paper"`: gains with their provenance.
    pub design: Option<PaperDesign>,
    /// Every loop of the gains as configured, continuous and sampled at the run's
    /// sample time (closed loops only).
    pub analysis: Option<PlatformReport>,
    /// What the analysis found before simulating (empty: stable, margins met).
    pub warnings: Vec<Warning>,
}

impl Resolved {
    /// Simulates the run; the summary carries the warnings.
    pub fn run(&self) -> Result<RunOutput, SimError> {
        self.run_observed(&mut |_, _| {})
    }

    /// [`Resolved::run`] with a progress callback, `progress(samples_done,
    /// samples)` (see [`azel_sim::simulate_observed`]).
    pub fn run_observed(&self, progress: &mut dyn FnMut(u64, u64)) -> Result<RunOutput, SimError> {
        let mut out = match &self.spec.commands {
            Commands::ClosedLoop(c) => azel_sim::simulate_observed(
                &self.spec,
                &mut azel_sim::closed_loop::ClosedLoop::new(c)?,
                progress,
            ),
            Commands::OpenLoop(ol) => {
                azel_sim::simulate_observed(&self.spec, &mut ol.clone(), progress)
            }
        }?;
        out.summary.warnings = self.warnings.clone();
        Ok(out)
    }

    /// Whether the analysis found a loop unstable (continuous or sampled).
    pub fn design_unstable(&self) -> bool {
        self.warnings.iter().any(|w| w.code == UNSTABLE)
    }

    /// The same run (controller, setpoints, timing) on the plant, sensors, base
    /// motion and initial state of `other` — a campaign's dispersed plant under
    /// the controller designed for the nominal one — with the noise seed of
    /// `other` (a campaign run's own, `NoiseSeed::derive` of the campaign seed).
    pub fn spec_on(&self, other: &Scenario) -> RunSpec {
        RunSpec {
            plant: other.plant,
            sensors: other.sensors,
            base_motion: other.base_motion.clone(),
            initial: other.initial,
            simulation: crate::SimulationSettings {
                seed: other.simulation.seed,
                ..self.spec.simulation
            },
            ..self.spec.clone()
        }
    }

    /// The controller configuration (closed loops only).
    pub fn config(&self) -> Option<&PlatformConfig<f64>> {
        self.spec.closed_loop().map(|c| &c.config)
    }
}

/// Warning code: a loop is unstable (continuous or sampled at the run's rate).
pub const UNSTABLE: &str = "unstable-loop";
/// Warning code: a sampled phase margin short of its design target.
pub const MARGIN: &str = "margin-below-target";
/// Warning code: the loops of the configured gains could not be analysed.
pub const NOT_ANALYSED: &str = "not-analysed";
/// Warning code: a PI design point outside its stability region.
pub const OUTSIDE: &str = "outside-stable-region";
/// Warning code: with sampling jitter, a loop at the worst-case delay
/// `d + 3 s` (the nominal computation delay plus the jitter's bound) is unstable
/// or its sampled phase margin falls below its target.
pub const JITTER_MARGIN: &str = "jitter-margin-below-target";
/// Warning code: the scenario names a plant step coarser than the one its
/// plant gets by default (`SimulationSettings::default_step_s`: a two-mass
/// axis, friction on a two-mass motor), so its verdicts are not resolved.
pub const COARSE_STEP: &str = "step-coarser-than-resolved";

/// The [`COARSE_STEP`] warning of `scenario`, if its step is coarser than its
/// plant's default.
fn coarse_step(scenario: &Scenario) -> Option<Warning> {
    let sim = &scenario.simulation;
    let resolved = sim.default_step_s(&scenario.plant);
    (sim.step_s > resolved * (1.0 + 1e-9)).then(|| Warning {
        code: COARSE_STEP.into(),
        message: format!(
            "simulation.step_s = {} s is coarser than the {resolved:.4e} s the plant needs \
             to be resolved (a two-mass axis, and its motor's ringing where friction acts \
             on it): the run's verdicts can be far off; leave step_s out for the resolved step",
            sim.step_s
        ),
    })
}

/// Resolves a validated scenario: designs when asked to (see the module doc).
///
/// # Errors
/// A [`FieldError`] naming the field: explicit gains missing or of another law,
/// targets the paper's formulas cannot design for, gains the analysis refuses.
pub fn resolve(scenario: &Scenario) -> Result<Resolved, FieldError> {
    resolve_with_design(scenario, None)
}

/// Resolves and runs a validated scenario in one call (the warnings are in the
/// summary): the shortest way from a scenario to its verdicts.
///
/// # Errors
/// [`SimError::Invalid`] when the scenario cannot be resolved, as [`resolve`];
/// [`SimError::Diverged`] when the simulation runs away.
pub fn simulate(scenario: &Scenario) -> Result<RunOutput, SimError> {
    resolve(scenario)?.run()
}

/// As [`resolve`], with the paper's design already made for this scenario's
/// plant, gyro, targets and timing (`design` is used when `design = "paper"`,
/// ignored otherwise): `azel paper` designs once for scenarios that share a plant.
///
/// # Errors
/// As [`resolve`].
pub fn resolve_with_design(
    scenario: &Scenario,
    design: Option<PaperDesign>,
) -> Result<Resolved, FieldError> {
    let base = |commands| RunSpec {
        name: scenario.name.clone(),
        duration_s: scenario.duration_s,
        plant: scenario.plant,
        sensors: scenario.sensors,
        base_motion: scenario.base_motion.clone(),
        initial: scenario.initial,
        simulation: scenario.simulation,
        commands,
    };
    let Some(control) = &scenario.control else {
        let ol = scenario.open_loop.clone().unwrap_or_default();
        return Ok(Resolved {
            scenario: scenario.clone(),
            spec: base(Commands::OpenLoop(ol)),
            design: None,
            analysis: None,
            warnings: coarse_step(scenario).into_iter().collect(),
        });
    };
    let design = match (control.design, design) {
        (DesignChoice::Explicit, _) => None,
        (DesignChoice::Paper, Some(d)) => Some(d),
        (DesignChoice::Paper, None) => Some(paper_design(scenario)?),
    };
    let config = platform_config(scenario, control, design.as_ref())?;
    // An analysis that cannot be made does not stop the run: it is a warning.
    let jitter_bound_s =
        azel_plant::timing::JITTER_TRUNCATION_SIGMAS * scenario.simulation.sampling_jitter_s;
    let (analysis, warnings) = match timing(scenario).and_then(|tm| {
        let r = platform_report(&scenario.plant, &scenario.sensors.gyro, &config, tm)?;
        if jitter_bound_s > 0.0 {
            r.at_worst_case_delay(
                &scenario.plant,
                &scenario.sensors.gyro,
                &config,
                tm,
                jitter_bound_s,
            )
        } else {
            Ok(r)
        }
    }) {
        Ok(a) => {
            let w = warnings(&a, control);
            (Some(a), w)
        }
        Err(e) => (
            None,
            vec![Warning {
                code: NOT_ANALYSED.into(),
                message: format!("the loops of the configured gains cannot be analysed: {e}"),
            }],
        ),
    };
    let spec = base(Commands::ClosedLoop(Box::new(ClosedLoopSpec {
        mode: control.mode,
        config,
        position: control.position.clone(),
        inertial: control.inertial.clone(),
        specs: control.specs,
        segments: named_segments(&control.segments),
        travel: control.travel.to_limits(),
    })));
    let mut warnings = warnings;
    warnings.extend(coarse_step(scenario));
    Ok(Resolved {
        scenario: scenario.clone(),
        spec,
        design,
        analysis,
        warnings,
    })
}

/// The segments with every name given: an unnamed segment `i` is `segment-{i+1}`.
fn named_segments(segments: &[azel_sim::setup::Segment]) -> Vec<azel_sim::setup::Segment> {
    segments
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut s = s.clone();
            if s.name.is_empty() {
                s.name = format!("segment-{}", i + 1);
            }
            s
        })
        .collect()
}

/// The controller timing of the run — the design's sampled models use it as the
/// simulator does: `T = 1/simulation.control_rate_hz`, `d = simulation.computation_delay_s`.
///
/// # Errors
/// [`azel_design::DesignError`] for a timing outside `0 <= d <= T` (the loader's
/// validation refuses it first).
pub fn timing(scenario: &Scenario) -> Result<Timing, azel_design::DesignError> {
    Timing::new(
        scenario.simulation.sample_period_s(),
        scenario.simulation.computation_delay_s,
    )
}

/// What the design is made from besides the plant and gyro: the scenario's
/// targets and the run's timing (two scenarios with equal inputs share a design).
pub fn design_targets(
    scenario: &Scenario,
    control: &ControlConfig,
) -> (azel_design::design::DesignTargets, Option<Timing>) {
    (control.targets, timing(scenario).ok())
}

/// The paper's design for the scenario's plant, gyro, targets and timing.
///
/// # Errors
/// A [`FieldError`] on `control.targets` with the design's reason.
pub fn paper_design(scenario: &Scenario) -> Result<PaperDesign, FieldError> {
    let control = scenario.control.as_ref().ok_or_else(|| {
        FieldError::new("control", "(missing)", "a [control] table to design for")
    })?;
    let tm = timing(scenario).map_err(|e| {
        FieldError::new(
            "simulation.computation_delay_s",
            scenario.simulation.computation_delay_s,
            format!("0 <= d <= 1/control_rate_hz ({e})"),
        )
    })?;
    azel_design::design::paper_design(
        &scenario.plant,
        &scenario.sensors.gyro,
        &control.targets,
        tm,
    )
    .map_err(|e| {
        use azel_design::design::PaperDesignError as E;
        // Name the target the design could not meet, so the loader's locator
        // (`load::Source::field_error`) can point at its line.
        let (field, value) = match &e {
            E::Target { field, value, .. } => {
                (format!("control.targets.{field}"), value.to_string())
            }
            E::NoFeasiblePi {
                loop_name,
                target_deg,
                ..
            } => {
                let group = if loop_name.contains("friction") {
                    "friction_comp"
                } else {
                    "outer"
                };
                (
                    format!("control.targets.{group}.phase_margin_deg"),
                    target_deg.to_string(),
                )
            }
            _ => (
                "control.targets".to_string(),
                "design = \"paper\"".to_string(),
            ),
        };
        FieldError::new(
            field,
            value,
            format!("targets and a plant the paper's formulas can design for ({e})"),
        )
    })
}

/// The run-time configuration: the design's gains with the scenario's law, or
/// the explicit gains (which must carry that law); the run's sample time and the
/// amplifier limits either way.
fn platform_config(
    scenario: &Scenario,
    control: &ControlConfig,
    design: Option<&PaperDesign>,
) -> Result<PlatformConfig<f64>, FieldError> {
    let law = match control.law {
        InertialLawChoice::Cascade => InertialChoice::Cascade,
        InertialLawChoice::FrictionCompensation => InertialChoice::FrictionCompensation,
    };
    let mut cfg = match design {
        Some(d) => d.platform_config(law),
        None => control.gains.ok_or_else(|| {
            FieldError::new(
                "control.gains",
                "(missing)",
                "a [control.gains] table when design = \"explicit\"",
            )
        })?,
    };
    let matches = matches!(
        (law, &cfg.inertial),
        (InertialChoice::Cascade, InertialLaw::Cascade(_))
            | (
                InertialChoice::FrictionCompensation,
                InertialLaw::FrictionCompensation(_)
            )
    );
    if !matches {
        return Err(FieldError::new(
            "control.gains.inertial",
            "(a different law)",
            format!("gains of the law control.law = {:?}", control.law),
        ));
    }
    cfg.sample_time_s = scenario.simulation.sample_period_s();
    cfg.limit_v = [
        scenario.plant.azimuth.drive.amplifier_limit_v,
        scenario.plant.elevation.drive.amplifier_limit_v,
    ];
    cfg.filters = control.filters.to_platform();
    Ok(cfg)
}

/// What the analysis of the configured gains says before simulating.
fn warnings(analysis: &PlatformReport, control: &ControlConfig) -> Vec<Warning> {
    let ts_ms = analysis.sample_time_s * 1e3;
    let d_ms = analysis.computation_delay_s * 1e3;
    let mut out = Vec::new();
    for axis in &analysis.axes {
        for l in &axis.loops {
            if !l.continuous.stable {
                out.push(Warning {
                    code: UNSTABLE.into(),
                    message: format!(
                        "{} {}: the continuous closed loop is unstable",
                        axis.axis, l.name
                    ),
                });
            }
            if !l.sampled.stable {
                out.push(Warning {
                    code: UNSTABLE.into(),
                    message: format!(
                        "{} {}: unstable sampled at {ts_ms} ms with a {d_ms} ms computation delay (largest closed-loop pole |z| = {:.3})",
                        axis.axis, l.name, l.sampled_pole_radius
                    ),
                });
            }
            let target = match l.name {
                "cascade_as_built" => Some(control.targets.outer.phase_margin_deg),
                "friction_comp" => Some(control.targets.friction_comp.phase_margin_deg),
                _ => None,
            };
            if let (Some(target), Some(pm), true) =
                (target, l.sampled.phase_margin_deg, l.sampled.stable)
                && pm < target - MARGIN_TOLERANCE_DEG
            {
                out.push(Warning {
                    code: MARGIN.into(),
                    message: format!(
                        "{} {}: sampled phase margin {pm:.1} deg at {ts_ms} ms with a {d_ms} ms computation delay, target {target} deg",
                        axis.axis, l.name
                    ),
                });
            }
        }
    }
    if let Some(worst) = &analysis.jitter_worst_case {
        let (b_ms, dw_ms) = (worst.jitter_bound_s * 1e3, worst.delay_s * 1e3);
        for l in &worst.loops {
            let target = match l.name {
                "cascade_as_built" => Some(control.targets.outer.phase_margin_deg),
                "friction_comp" => Some(control.targets.friction_comp.phase_margin_deg),
                _ => None,
            };
            let nominal = l
                .nominal_phase_margin_deg
                .map_or("none".to_string(), |p| format!("{p:.1} deg"));
            if !l.stable {
                out.push(Warning {
                    code: JITTER_MARGIN.into(),
                    message: format!(
                        "{} {}: unstable sampled at {ts_ms} ms with the worst-case delay {dw_ms:.4} ms ({d_ms} ms computation delay + {b_ms:.4} ms jitter bound; nominal phase margin {nominal})",
                        l.axis, l.name
                    ),
                });
            } else if let (Some(target), Some(pm)) = (target, l.phase_margin_deg)
                && pm < target - MARGIN_TOLERANCE_DEG
            {
                out.push(Warning {
                    code: JITTER_MARGIN.into(),
                    message: format!(
                        "{} {}: sampled phase margin {pm:.1} deg at the worst-case delay {dw_ms:.4} ms ({d_ms} ms computation delay + {b_ms:.4} ms jitter bound; nominal {nominal}), target {target} deg",
                        l.axis, l.name
                    ),
                });
            }
        }
    }
    for (axis, name, r) in analysis.outside_points() {
        let max = r.ki_max.map_or("none".to_string(), |m| format!("{m:.4}"));
        out.push(Warning {
            code: OUTSIDE.into(),
            message: format!(
                "{axis} {name}: K_i = {:.4} at K_p = {:.4} is outside the stable region ({}: K_i,max {max})",
                r.ki, r.kp, r.method
            ),
        });
    }
    out
}
