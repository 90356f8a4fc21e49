//! The controller of the whole platform: both axes, the two operating modes of
//! the paper (position, Section 3.1; inertial, Section 3.2) and the switching
//! between them.
//!
//! # Modes
//!
//! The mode follows the kind of the setpoint passed to
//! [`PlatformController::step`]: [`Setpoint::Position`] runs the position mode
//! ([`PositionAxis`] per axis), [`Setpoint::InertialRate`] the inertial mode
//! with the law chosen at construction ([`InertialLaw`]: the cascade of
//! Figs. 4-7 or the friction-compensation comparison). There is no separate
//! mode state to get out of step with the setpoint.
//!
//! **Bumpless mode switch.** At the first sample of a new mode every axis of
//! that mode is re-initialised from the command of the previous sample (its
//! `initialize_output`), so the command does not jump; the previous mode's state
//! is then stale and is re-initialised again at the next entry. The very first
//! step after construction or [`PlatformController::reset`] starts the mode at
//! rest (zero integrators), as at power-up.
//!
//! # Non-finite inputs (fallback policy)
//!
//! Each of the six measurement channels and each setpoint component is checked
//! every sample. A NaN or infinite value is replaced by the last finite value of
//! that channel (0 if it never had one), and the fault counter is incremented
//! once per bad value ([`PlatformController::fault_count`], saturating;
//! [`PlatformController::last_step_faulted`] tells whether the latest sample had
//! one). The controllers therefore keep running on held data, which for a single
//! dropped sample is the usual sample-and-hold behaviour; the supervisor decides
//! from the counter when to stop the platform. Independently of this, the
//! returned command is always finite and within `±limit_v` of its axis (every
//! block saturates and maps NaN to a defined value).
//!
//! # Filters
//!
//! [`PlatformConfig::filters`] ([`crate::filter`]) puts, per axis, a chain of
//! biquads on the gyro signal (every sample, in every mode, settled on the
//! first reading so it starts without a transient) and a chain on the
//! controller's output, before the amplifier limit: in inertial mode that is
//! in the rate loop, after the inner PI. The PIs' anti-windup acts on their own
//! outputs; a mode switch re-initialises the new mode from the filtered command
//! of the previous sample.
//! # Soft travel limits
//!
//! [`PlatformController::with_travel_limits`] keeps each axis's setpoint inside
//! its travel with a margin ([`crate::travel`]): the clamped setpoint is what the
//! mode's controller (and a bumpless transfer) sees.
//!
//! Axis indexing everywhere: `[azimuth, elevation]`.

use crate::cascade::{CascadeAxis, CascadeGains};
use crate::error::{ConfigError, positive};
use crate::filter::{FilterChain, PlatformFilters};
use crate::friction::{FrictionCompAxis, FrictionCompGains};
use crate::num::saturate;
use crate::position::{PositionAxis, PositionGains};
use crate::travel::TravelLimit;
use num_traits::Float;

/// Index of the azimuth axis in `[T; 2]` arrays.
pub const AZIMUTH: usize = 0;
/// Index of the elevation axis in `[T; 2]` arrays.
pub const ELEVATION: usize = 1;

/// One sample of the sensors, `[azimuth, elevation]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurements<T> {
    /// Relative axis angles from the encoders (rad).
    pub encoder_rad: [T; 2],
    /// Relative axis rates from the tachometers (rad/s).
    pub tach_rad_s: [T; 2],
    /// Inertial axis rates from the gyros (rad/s), eq. (4) dynamics included.
    pub gyro_rad_s: [T; 2],
}

/// What to control, `[azimuth, elevation]`; its kind selects the mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setpoint<T> {
    /// Position mode: relative angles (rad), Section 3.1.
    Position([T; 2]),
    /// Inertial mode: inertial rates (rad/s), Section 3.2 (0 to stabilise).
    InertialRate([T; 2]),
}

/// The control law of the inertial mode.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + num_traits::Float",
        deserialize = "T: serde::Deserialize<'de> + num_traits::Float"
    ))
)]
pub enum InertialLaw<T> {
    /// The gain-scheduled cascade (Figs. 4-7), per axis.
    Cascade([CascadeGains<T>; 2]),
    /// Single-loop PI with static friction compensation (after Altpeter), per axis.
    FrictionCompensation([FrictionCompGains<T>; 2]),
}

/// Everything the platform controller needs. Plain data.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + num_traits::Float",
        deserialize = "T: serde::Deserialize<'de> + num_traits::Float"
    ))
)]
pub struct PlatformConfig<T> {
    /// Controller sample time (s), `> 0` (1 ms at the default 1 kHz).
    pub sample_time_s: T,
    /// Amplifier command limit per axis (V), `> 0`: commands stay in `±limit_v`.
    pub limit_v: [T; 2],
    /// Position-mode gains per axis.
    pub position: [PositionGains<T>; 2],
    /// Inertial-mode law and gains.
    pub inertial: InertialLaw<T>,
    /// Notch, low-pass and lead-lag filters on the gyro signals and on the
    /// commands ([`crate::filter`]; default: none).
    #[cfg_attr(feature = "serde", serde(default))]
    pub filters: PlatformFilters<T>,
}

/// The active mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Position mode (Section 3.1).
    Position,
    /// Inertial mode with the configured [`InertialLaw`] (Section 3.2).
    Inertial,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum InertialAxes<T> {
    Cascade([CascadeAxis<T>; 2]),
    Friction([FrictionCompAxis<T>; 2]),
}

/// Controller of both axes (module docs). All state is inside the value; no heap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformController<T> {
    config: PlatformConfig<T>,
    position: [PositionAxis<T>; 2],
    inertial: InertialAxes<T>,
    mode: Option<Mode>,
    held: Measurements<T>,
    held_position_rad: [T; 2],
    held_rate_rad_s: [T; 2],
    last_command_v: [T; 2],
    faults: u32,
    last_step_faulted: bool,
    gyro_filters: [FilterChain<T>; 2],
    command_filters: [FilterChain<T>; 2],
    travel: [Option<TravelLimit<T>>; 2],
}

impl<T: Float> PlatformController<T> {
    /// Validates `config` and builds the controller. Errors are located, e.g.
    /// `position[1].e_lim_rad` or `limit_v[0]`.
    pub fn new(config: PlatformConfig<T>) -> Result<Self, ConfigError> {
        let ts = positive(config.sample_time_s, "sample_time_s")?;
        for (axis, &l) in config.limit_v.iter().enumerate() {
            positive(l, "limit_v").map_err(|e| e.at("platform", axis))?;
        }
        let lim = config.limit_v;
        let p = config.position;
        let position = [
            PositionAxis::new(p[0], ts, lim[0]).map_err(|e| e.at("position", 0))?,
            PositionAxis::new(p[1], ts, lim[1]).map_err(|e| e.at("position", 1))?,
        ];
        let inertial = match config.inertial {
            InertialLaw::Cascade(g) => InertialAxes::Cascade([
                CascadeAxis::new(g[0], ts, lim[0]).map_err(|e| e.at("inertial", 0))?,
                CascadeAxis::new(g[1], ts, lim[1]).map_err(|e| e.at("inertial", 1))?,
            ]),
            InertialLaw::FrictionCompensation(g) => InertialAxes::Friction([
                FrictionCompAxis::new(g[0], ts, lim[0]).map_err(|e| e.at("inertial", 0))?,
                FrictionCompAxis::new(g[1], ts, lim[1]).map_err(|e| e.at("inertial", 1))?,
            ]),
        };
        let f = &config.filters;
        let chain = |c, group, axis| FilterChain::new(c, ts).map_err(|e| e.at(group, axis));
        let gyro_filters = [
            chain(&f.gyro[0], "gyro_filter", 0)?,
            chain(&f.gyro[1], "gyro_filter", 1)?,
        ];
        let command_filters = [
            chain(&f.command[0], "command_filter", 0)?,
            chain(&f.command[1], "command_filter", 1)?,
        ];
        let zero = [T::zero(); 2];
        Ok(Self {
            gyro_filters,
            command_filters,
            config,
            position,
            inertial,
            mode: None,
            held: Measurements {
                encoder_rad: zero,
                tach_rad_s: zero,
                gyro_rad_s: zero,
            },
            held_position_rad: zero,
            held_rate_rad_s: zero,
            last_command_v: zero,
            faults: 0,
            last_step_faulted: false,
            travel: [None, None],
        })
    }

    /// The same controller with soft travel limits per axis (`None`: unlimited;
    /// [`crate::travel`]): position setpoints clamped into the soft band, inertial
    /// rate setpoints clamped to draw an axis past it back.
    ///
    /// # Errors
    /// [`ConfigError`] located at `travel[axis]`.
    pub fn with_travel_limits(
        mut self,
        limits: [Option<TravelLimit<T>>; 2],
    ) -> Result<Self, ConfigError> {
        for (axis, l) in limits.iter().enumerate() {
            if let Some(l) = l {
                l.validate().map_err(|e| e.at("travel", axis))?;
            }
        }
        self.travel = limits;
        Ok(self)
    }

    /// The soft travel limits per axis.
    pub fn travel_limits(&self) -> &[Option<TravelLimit<T>>; 2] {
        &self.travel
    }

    /// The configuration.
    pub fn config(&self) -> &PlatformConfig<T> {
        &self.config
    }

    /// The active mode (`None` before the first step and after a reset).
    pub fn mode(&self) -> Option<Mode> {
        self.mode
    }

    /// The position-mode axes (region, switch counts, ...).
    pub fn position_axes(&self) -> &[PositionAxis<T>; 2] {
        &self.position
    }

    /// The cascade axes, if the inertial law is the cascade.
    pub fn cascade_axes(&self) -> Option<&[CascadeAxis<T>; 2]> {
        match &self.inertial {
            InertialAxes::Cascade(a) => Some(a),
            InertialAxes::Friction(_) => None,
        }
    }

    /// The friction-compensation axes, if that is the inertial law.
    pub fn friction_axes(&self) -> Option<&[FrictionCompAxis<T>; 2]> {
        match &self.inertial {
            InertialAxes::Friction(a) => Some(a),
            InertialAxes::Cascade(_) => None,
        }
    }

    /// The command of the last step (V).
    pub fn last_command_v(&self) -> [T; 2] {
        self.last_command_v
    }

    /// Non-finite input values replaced since construction or reset (saturating).
    pub fn fault_count(&self) -> u32 {
        self.faults
    }

    /// Whether the last step replaced at least one non-finite input value.
    pub fn last_step_faulted(&self) -> bool {
        self.last_step_faulted
    }

    /// Back to the state right after construction (all axes at rest, counters
    /// and held values cleared).
    pub fn reset(&mut self) {
        for a in &mut self.position {
            a.reset();
        }
        match &mut self.inertial {
            InertialAxes::Cascade(axes) => axes.iter_mut().for_each(CascadeAxis::reset),
            InertialAxes::Friction(axes) => axes.iter_mut().for_each(FrictionCompAxis::reset),
        }
        let zero = [T::zero(); 2];
        self.mode = None;
        self.held = Measurements {
            encoder_rad: zero,
            tach_rad_s: zero,
            gyro_rad_s: zero,
        };
        self.held_position_rad = zero;
        self.held_rate_rad_s = zero;
        self.last_command_v = zero;
        self.faults = 0;
        self.last_step_faulted = false;
        for c in self
            .gyro_filters
            .iter_mut()
            .chain(&mut self.command_filters)
        {
            c.reset();
        }
    }

    /// One controller sample: sensors `meas`, setpoint `setpoint` (its kind
    /// selects the mode). Returns the amplifier commands `[azimuth, elevation]`
    /// in V, always finite and within `±limit_v`.
    pub fn step(&mut self, meas: &Measurements<T>, setpoint: &Setpoint<T>) -> [T; 2] {
        let mut bad = 0u32;
        hold(&mut self.held.encoder_rad, &meas.encoder_rad, &mut bad);
        hold(&mut self.held.tach_rad_s, &meas.tach_rad_s, &mut bad);
        hold(&mut self.held.gyro_rad_s, &meas.gyro_rad_s, &mut bad);
        let (mode, mut sp) = match setpoint {
            Setpoint::Position(p) => {
                hold(&mut self.held_position_rad, p, &mut bad);
                (Mode::Position, self.held_position_rad)
            }
            Setpoint::InertialRate(w) => {
                hold(&mut self.held_rate_rad_s, w, &mut bad);
                (Mode::Inertial, self.held_rate_rad_s)
            }
        };
        for (i, limit) in self.travel.iter().enumerate() {
            if let Some(l) = limit {
                sp[i] = match mode {
                    Mode::Position => l.clamp_position(sp[i]),
                    Mode::Inertial => l.clamp_rate(sp[i], self.held.encoder_rad[i]),
                };
            }
        }
        self.faults = self.faults.saturating_add(bad);
        self.last_step_faulted = bad > 0;
        let mut m = self.held;
        // The gyro filters start settled on the first reading (no false transient).
        for (g, f) in m.gyro_rad_s.iter_mut().zip(&mut self.gyro_filters) {
            if self.mode.is_none() {
                f.settle(*g);
            }
            *g = f.step(*g);
        }

        if let Some(previous) = self.mode
            && previous != mode
        {
            self.transfer(mode, &m, &sp);
        }
        self.mode = Some(mode);

        let mut u = [T::zero(); 2];
        for (i, ui) in u.iter_mut().enumerate() {
            let raw = match mode {
                Mode::Position => self.position[i].step(sp[i] - m.encoder_rad[i], m.tach_rad_s[i]),
                Mode::Inertial => match &mut self.inertial {
                    InertialAxes::Cascade(a) => a[i].step(sp[i], m.gyro_rad_s[i], m.tach_rad_s[i]),
                    InertialAxes::Friction(a) => a[i].step(sp[i], m.gyro_rad_s[i], m.tach_rad_s[i]),
                },
            };
            let l = self.config.limit_v[i];
            *ui = saturate(self.command_filters[i].step(raw), -l, l);
        }
        self.last_command_v = u;
        u
    }

    /// Re-initialises the axes of `mode` from the last command (bumpless).
    fn transfer(&mut self, mode: Mode, m: &Measurements<T>, sp: &[T; 2]) {
        let u = self.last_command_v;
        for i in 0..2 {
            match mode {
                Mode::Position => {
                    self.position[i].initialize_output(
                        u[i],
                        sp[i] - m.encoder_rad[i],
                        m.tach_rad_s[i],
                    );
                }
                Mode::Inertial => match &mut self.inertial {
                    InertialAxes::Cascade(a) => {
                        a[i].initialize_output(u[i], sp[i], m.gyro_rad_s[i], m.tach_rad_s[i]);
                    }
                    InertialAxes::Friction(a) => {
                        a[i].initialize_output(u[i], sp[i], m.gyro_rad_s[i], m.tach_rad_s[i]);
                    }
                },
            }
        }
    }
}

/// Copies the finite values of `new` into `held`, counting the others.
#[inline]
fn hold<T: Float>(held: &mut [T; 2], new: &[T; 2], bad: &mut u32) {
    for (h, &v) in held.iter_mut().zip(new) {
        if v.is_finite() {
            *h = v;
        } else {
            *bad += 1;
        }
    }
}
