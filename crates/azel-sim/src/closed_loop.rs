//! The controller in the loop: `azel-control`'s [`PlatformController`] (f64) as the
//! command source of the sample loop, fed the sampled sensors and the setpoints.
//!
//! A mission profile (`ClosedLoopSpec::segments`) switches the mode and the
//! setpoints at each segment's start; its profiles are evaluated at the time since
//! that start. The one controller runs through every segment, so its mode switch
//! is the bumpless transfer of `PlatformController` (the new mode's axes start from
//! the previous command). Finding the active segment is a binary search over the
//! start times: no allocation in the sample loop.

use azel_control::{PlatformController, Setpoint};

use crate::SimError;
use crate::command::{CommandSource, Measurements};
use crate::setup::{ClosedLoopSpec, ControlMode, PositionSetpoints, RateSetpoints, Segment};

/// The platform controller with its setpoint schedule.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    controller: PlatformController<f64>,
    mode: ControlMode,
    position: PositionSetpoints,
    inertial: RateSetpoints,
    segments: Vec<Segment>,
}

impl ClosedLoop {
    /// The controller of a closed-loop spec, its configuration checked by
    /// `azel-control` (an invalid gain is named as `control.gains.GROUP[AXIS].NAME`).
    pub fn new(spec: &ClosedLoopSpec) -> Result<Self, SimError> {
        let controller = PlatformController::new(spec.config)
            .and_then(|c| c.with_travel_limits(spec.travel))
            .map_err(|e| {
                // The controller's own error locates the parameter as group[axis].name;
                // a travel limit's as control.travel.AXIS.name (the scenario's table).
                let mut field = String::from("control.");
                if e.group == "travel" {
                    field.push_str("travel.");
                    let axis = e.axis.and_then(|a| azel_plant::AXIS_NAMES.get(a));
                    field.push_str(axis.copied().unwrap_or("(axis)"));
                    field.push('.');
                } else {
                    field.push_str("gains.");
                    if !e.group.is_empty() {
                        field.push_str(e.group);
                        if let Some(axis) = e.axis {
                            field.push_str(&format!("[{axis}]"));
                        }
                        field.push('.');
                    }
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
            mode: spec.mode,
            position: spec.position.clone(),
            inertial: spec.inertial.clone(),
            segments: spec.segments.clone(),
        })
    }

    /// The mode and the setpoints at `t_s` (rad in position mode, rad/s in
    /// inertial mode): the active segment's, at the time since its start, or the
    /// run's own without segments.
    #[inline]
    pub fn mode_and_setpoint(&self, t_s: f64) -> (ControlMode, [f64; 2]) {
        let (mode, position, inertial, t) = match self.active(t_s) {
            Some(s) => (s.mode, &s.position, &s.inertial, t_s - s.start_s),
            None => (self.mode, &self.position, &self.inertial, t_s),
        };
        let sp = match mode {
            ControlMode::Position => [position.azimuth.at(t), position.elevation.at(t)],
            ControlMode::Inertial => [inertial.azimuth.at(t), inertial.elevation.at(t)],
        };
        (mode, sp)
    }

    #[inline]
    fn active(&self, t_s: f64) -> Option<&Segment> {
        if self.segments.is_empty() {
            return None;
        }
        let i = self
            .segments
            .partition_point(|s| s.start_s <= t_s)
            .saturating_sub(1);
        self.segments.get(i)
    }

    /// The controller.
    pub fn controller(&self) -> &PlatformController<f64> {
        &self.controller
    }
}

impl CommandSource for ClosedLoop {
    #[inline]
    fn command(&mut self, t_s: f64, measurements: &Measurements) -> [f64; 2] {
        let (mode, sp) = self.mode_and_setpoint(t_s);
        let sp = match mode {
            ControlMode::Position => Setpoint::Position(sp),
            ControlMode::Inertial => Setpoint::InertialRate(sp),
        };
        self.controller.step(measurements, &sp)
    }

    fn setpoint(&self, t_s: f64) -> [f64; 2] {
        self.mode_and_setpoint(t_s).1
    }
}
