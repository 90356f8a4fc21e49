//! The controller in the loop: `azel-control`'s [`PlatformController`] (f64) as the
//! command source of the sample loop, fed the sampled sensors and the setpoints.

use azel_control::{InertialLaw, PlatformConfig, PlatformController, Setpoint};

use crate::SimError;
use crate::run::{CommandSource, Measurements};
use crate::scenario::{ControlConfig, ControlMode, DesignChoice, InertialLawChoice, Scenario};

/// The platform controller with its setpoint schedule.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    controller: PlatformController<f64>,
    control: ControlConfig,
}

impl ClosedLoop {
    /// The closed loop of a scenario with the given controller configuration.
    pub fn new(config: PlatformConfig<f64>, control: ControlConfig) -> Result<Self, SimError> {
        let controller = PlatformController::new(config).map_err(|e| {
            // The controller's own error locates the parameter as group[axis].name.
            let mut field = String::from("control.gains.");
            if !e.group.is_empty() {
                field.push_str(e.group);
                if let Some(axis) = e.axis {
                    field.push_str(&format!("[{axis}]"));
                }
                field.push('.');
            }
            field.push_str(e.parameter);
            SimError::Invalid {
                field,
                value: "(as given)".into(),
                allowed: e.allowed.into(),
            }
        })?;
        Ok(ClosedLoop {
            controller,
            control,
        })
    }

    /// The controller.
    pub fn controller(&self) -> &PlatformController<f64> {
        &self.controller
    }
}

impl CommandSource for ClosedLoop {
    #[inline]
    fn command(&mut self, t_s: f64, measurements: &Measurements) -> [f64; 2] {
        let sp = self.setpoint(t_s);
        let sp = match self.control.mode {
            ControlMode::Position => Setpoint::Position(sp),
            ControlMode::Inertial => Setpoint::InertialRate(sp),
        };
        self.controller.step(measurements, &sp)
    }

    fn setpoint(&self, t_s: f64) -> [f64; 2] {
        match self.control.mode {
            ControlMode::Position => [
                self.control.position.azimuth.at(t_s),
                self.control.position.elevation.at(t_s),
            ],
            ControlMode::Inertial => [
                self.control.inertial.azimuth.at(t_s),
                self.control.inertial.elevation.at(t_s),
            ],
        }
    }
}

/// The controller configuration a scenario asks for: designed from the plant by
/// the paper's formulas, or given explicitly; with the chosen inertial law.
pub fn platform_config(
    scenario: &Scenario,
    control: &ControlConfig,
) -> Result<PlatformConfig<f64>, SimError> {
    let design = match control.design {
        DesignChoice::Explicit => None,
        DesignChoice::Paper => Some(paper_design_of(scenario, control)?),
    };
    platform_config_with(scenario, control, design.as_ref())
}

/// As [`platform_config`], with the paper's design already made (`design` is
/// used when `control.design = "paper"` and ignored otherwise): a caller that
/// also reports the design's provenance, or runs several scenarios with the same
/// plant, designs once (`paper_design` is the costly part of the set-up).
pub fn platform_config_with(
    scenario: &Scenario,
    control: &ControlConfig,
    design: Option<&azel_design::design::PaperDesign>,
) -> Result<PlatformConfig<f64>, SimError> {
    let mut cfg = match (control.design, design) {
        (DesignChoice::Explicit, _) => control.gains.ok_or_else(|| SimError::Invalid {
            field: "control.gains".into(),
            value: "(missing)".into(),
            allowed: "a [control.gains] table when design = \"explicit\"".into(),
        })?,
        (DesignChoice::Paper, Some(d)) => paper_config(d, control),
        (DesignChoice::Paper, None) => paper_config(&paper_design_of(scenario, control)?, control),
    };
    cfg.sample_time_s = scenario.simulation.sample_period_s();
    cfg.limit_v = [
        scenario.plant.azimuth.drive.amplifier_limit_v,
        scenario.plant.elevation.drive.amplifier_limit_v,
    ];
    if control.design == DesignChoice::Explicit {
        // The law follows `control.law`; explicit gains must carry that law.
        let matches = matches!(
            (control.law, &cfg.inertial),
            (InertialLawChoice::Cascade, InertialLaw::Cascade(_))
                | (
                    InertialLawChoice::FrictionCompensation,
                    InertialLaw::FrictionCompensation(_)
                )
        );
        if !matches {
            return Err(SimError::Invalid {
                field: "control.gains.inertial".into(),
                value: "(a different law)".into(),
                allowed: format!("gains of the law control.law = {:?}", control.law),
            });
        }
    }
    Ok(cfg)
}

/// The paper's design for the scenario's plant, gyro and targets
/// (`azel_design::design::paper_design`), its error as a scenario error.
pub fn paper_design_of(
    scenario: &Scenario,
    control: &ControlConfig,
) -> Result<azel_design::design::PaperDesign, SimError> {
    azel_design::design::paper_design(&scenario.plant, &scenario.sensors.gyro, &control.targets)
        .map_err(|e| SimError::Invalid {
            field: "control.targets".into(),
            value: "design = \"paper\"".into(),
            allowed: format!("targets and a plant the paper's formulas can design for ({e})"),
        })
}

/// The run-time gains of a paper design with the scenario's inertial law.
fn paper_config(
    design: &azel_design::design::PaperDesign,
    control: &ControlConfig,
) -> PlatformConfig<f64> {
    let law = match control.law {
        InertialLawChoice::Cascade => azel_design::design::InertialChoice::Cascade,
        InertialLawChoice::FrictionCompensation => {
            azel_design::design::InertialChoice::FrictionCompensation
        }
    };
    design.platform_config(law)
}
