//! Semantic checks of a resolved [`Scenario`]: what the schema's types cannot say
//! (positive inertias, a plant step that divides the sample period, increasing table
//! times, ...). Usable from Rust without any file: build a `Scenario`, call
//! [`Scenario::validate`].
//!
//! Every check names the field by its dotted path in the scenario file (the same
//! path a user edits, e.g. `simulation.step_s`), the offending value and what is
//! allowed. The file loader ([`super::load_str`]) adds the file and line.
//!
//! Everything a file can get wrong is checked here, in one pass at load, so that
//! `resolve`, the design and the engine never meet a value they would refuse late
//! (with no line) or silently misuse:
//! - exactly one of `[open_loop]` and `[control]`; `[control.gains]` only with
//!   `design = "explicit"` (and then required);
//! - every profile (open-loop commands, position and rate setpoints) through its
//!   own `validate` method: non-empty tables, finite values, times in
//!   `[0, MAX_TIME_S]` and strictly increasing;
//! - the design targets (`DesignTargets::validate`), the explicit gains (as the
//!   controller's constructor checks them, at the run's sample time and
//!   amplifier limits) and the spec limits (finite, `> 0`);
//! - physical magnitudes bounded (see `azel_plant::check`): angles
//!   `|q| <= MAX_ANGLE_RAD` (100 rad), rate setpoints
//!   `|w| <= simulation.max_rate_rad_s`, initial rates and the divergence limit
//!   `<= MAX_RATE_RAD_S` (1e6 rad/s), command voltages `|u| <= MAX_COMMAND_V` (1 kV).
//!
//! What only the design can find (targets its formulas cannot reach, e.g. a phase
//! margin no PI inside (14) attains) is reported by `resolve`, naming the target.

use azel_control::{ConfigError, InertialLaw, PlatformController};
use azel_plant::ParamError;
use azel_plant::check::{
    MAX_ANGLE_RAD, MAX_COMMAND_V, MAX_FREQUENCY_HZ, MAX_RATE_RAD_S, in_range, magnitude_at_most,
    positive,
};

use super::control::{ControlConfig, DesignChoice, InertialLawChoice};
use super::schema::{OpenLoop, Scenario};
use azel_sim::setup::{RAD_PER_S, RADIANS, VOLTS};

/// The largest spec limit, mrad: the largest angle a scenario may hold
/// ([`MAX_ANGLE_RAD`]).
pub const MAX_SPEC_MRAD: f64 = MAX_ANGLE_RAD * 1e3;

/// The most trace rows a scenario may ask for (`duration_s * trace_rate_hz`); the
/// trace is preallocated, so this bounds its memory (about 2 GB at 25 columns).
pub const MAX_TRACE_ROWS: f64 = 1.0e7;

/// The most plant steps per controller sample (`step_s` at least a millionth of the
/// sample period).
pub const MAX_STEPS_PER_SAMPLE: f64 = 1.0e6;

/// Relative tolerance for "divides into a whole number" checks on rates and steps
/// written as decimals (`1/3000` cannot be written exactly).
const WHOLE_TOLERANCE: f64 = 1e-9;

/// A field of a scenario outside what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: expected {allowed}")]
pub struct FieldError {
    /// Dotted path in the scenario file, e.g. `plant.azimuth.drive.gear_ratio`.
    pub field: String,
    /// The offending value (formatted from the resolved scenario).
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl FieldError {
    /// A new error.
    pub fn new(field: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// From a parameter error (of `azel_plant::check`), whose path is relative to
    /// `prefix`.
    pub fn from_param(prefix: &str, e: ParamError) -> Self {
        FieldError::from(e.prefixed(prefix))
    }
}

impl From<ParamError> for FieldError {
    fn from(e: ParamError) -> Self {
        FieldError::new(e.field, e.value, e.allowed)
    }
}

impl From<FieldError> for azel_sim::SimError {
    fn from(e: FieldError) -> Self {
        azel_sim::SimError::Invalid {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

/// Whether `ratio` is a whole number (within [`WHOLE_TOLERANCE`] relative).
fn is_whole(ratio: f64) -> bool {
    ratio.is_finite() && ratio >= 1.0 - WHOLE_TOLERANCE && {
        let r = ratio.round();
        (ratio - r).abs() <= WHOLE_TOLERANCE * r
    }
}

impl Scenario {
    /// Checks everything the types do not: names, positive and finite numbers, the
    /// plant's and sensors' physical ranges, the numerics (the plant step divides
    /// the sample period, the trace rate divides the control rate) and the command
    /// profiles. Returns the first problem found.
    pub fn validate(&self) -> Result<(), FieldError> {
        validate_name(&self.name)?;
        positive("duration_s", self.duration_s)?;
        self.plant
            .validate()
            .map_err(|e| FieldError::from_param("plant", e))?;
        self.sensors
            .validate()
            .map_err(|e| FieldError::from_param("sensors", e))?;
        self.base_motion
            .validate()
            .map_err(|e| FieldError::from_param("base_motion", e))?;
        self.validate_simulation()?;
        self.validate_end_stops()?;
        self.validate_initial()?;
        match (&self.open_loop, &self.control) {
            (Some(_), Some(_)) => {
                return Err(FieldError::new(
                    "open_loop",
                    "(a table)",
                    "either [open_loop] (prescribed commands) or [control] (the \
                     controller), not both: remove one",
                ));
            }
            (Some(ol), None) => validate_open_loop(ol)?,
            (None, Some(c)) => self.validate_control(c)?,
            (None, None) => {}
        }
        Ok(())
    }

    /// An end stop's contact must be resolved by the plant step:
    /// `sqrt(k / J_min) step_s <= END_STOP_MAX_W_STEP` (`J_min` the axis's least
    /// inertia: `I_yy2` for elevation, `I_zz1 + min(I_xx2, I_zz2)` for azimuth).
    fn validate_end_stops(&self) -> Result<(), FieldError> {
        use azel_plant::disturbance::END_STOP_MAX_W_STEP;
        let i = &self.plant.inertia;
        let j_min = [i.izz1_kg_m2 + i.ixx2_kg_m2.min(i.izz2_kg_m2), i.iyy2_kg_m2];
        let h = self.simulation.step_s;
        for (axis, (name, a)) in azel_plant::AXIS_NAMES
            .iter()
            .zip(self.plant.axes())
            .enumerate()
        {
            if let Some(e) = &a.disturbance.end_stops {
                let k_max = j_min[axis] * (END_STOP_MAX_W_STEP / h).powi(2);
                if e.stiffness_nm_per_rad > k_max {
                    return Err(FieldError::new(
                        format!("plant.{name}.disturbance.end_stops.stiffness_nm_per_rad"),
                        e.stiffness_nm_per_rad,
                        format!(
                            "at most J (0.5 / step_s)^2 = {k_max:.4e} N m/rad, so the plant step \
                             resolves the contact (sqrt(k/J) step_s <= {END_STOP_MAX_W_STEP}, \
                             J = {} kg m^2, step_s = {h} s); or a smaller simulation.step_s",
                            j_min[axis]
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Initial angles within [`MAX_ANGLE_RAD`], initial rates within
    /// [`MAX_RATE_RAD_S`] (a start beyond the run's divergence limit
    /// `simulation.max_rate_rad_s` is the engine's to report: diverged at `t = 0`).
    fn validate_initial(&self) -> Result<(), FieldError> {
        let i = &self.initial;
        let max_rate = MAX_RATE_RAD_S;
        let rate_unit = "rad/s";
        magnitude_at_most("initial.psi_rad", i.psi_rad, MAX_ANGLE_RAD, "rad")?;
        magnitude_at_most("initial.theta_rad", i.theta_rad, MAX_ANGLE_RAD, "rad")?;
        magnitude_at_most(
            "initial.psi_dot_rad_s",
            i.psi_dot_rad_s,
            max_rate,
            rate_unit,
        )?;
        magnitude_at_most(
            "initial.theta_dot_rad_s",
            i.theta_dot_rad_s,
            max_rate,
            rate_unit,
        )?;
        Ok(())
    }

    /// The `[control]` table: setpoints, spec limits, design targets and gains.
    fn validate_control(&self, c: &ControlConfig) -> Result<(), FieldError> {
        let axes = |p: &str| [format!("{p}.azimuth"), format!("{p}.elevation")];
        let [az, el] = axes("control.position");
        c.position
            .azimuth
            .validate(RADIANS, MAX_ANGLE_RAD, "rad")
            .map_err(|e| FieldError::from_param(&az, e))?;
        c.position
            .elevation
            .validate(RADIANS, MAX_ANGLE_RAD, "rad")
            .map_err(|e| FieldError::from_param(&el, e))?;
        let max_rate = self.simulation.max_rate_rad_s;
        let [az, el] = axes("control.inertial");
        c.inertial
            .azimuth
            .validate(RAD_PER_S, max_rate, "rad/s")
            .map_err(|e| FieldError::from_param(&az, e))?;
        c.inertial
            .elevation
            .validate(RAD_PER_S, max_rate, "rad/s")
            .map_err(|e| FieldError::from_param(&el, e))?;
        let sp = &c.specs;
        // A spec limit is an angle: at most the largest angle a scenario may hold
        // (a limit of 1e308 mrad used to hang the figures' axis code).
        let limit = |field: &str, v: f64| -> Result<(), FieldError> {
            positive(field, v)?;
            magnitude_at_most(field, v, MAX_SPEC_MRAD, "mrad (the largest angle, 100 rad)")?;
            Ok(())
        };
        limit(
            "control.specs.position_precision_mrad",
            sp.position_precision_mrad,
        )?;
        limit(
            "control.specs.inertial_pointing_mrad",
            sp.inertial_pointing_mrad,
        )?;
        positive("control.specs.precision_window_s", sp.precision_window_s)?;
        if !(sp.settling_s.is_finite() && (0.0..self.duration_s).contains(&sp.settling_s)) {
            return Err(FieldError::new(
                "control.specs.settling_s",
                sp.settling_s,
                format!(
                    "a time in [0, duration_s = {} s): the RMS pointing window starts there",
                    self.duration_s
                ),
            ));
        }
        if let Some(rms) = sp.inertial_pointing_rms_mrad {
            limit("control.specs.inertial_pointing_rms_mrad", rms)?;
        }
        self.validate_segments(c, &limit)?;
        if let Some(f_c) = sp.jitter_cutoff_hz {
            // Above the Welch resolution of the window, below the Nyquist frequency.
            let nyquist = 0.5 * self.simulation.control_rate_hz;
            let lowest = 1.0 / (self.duration_s - sp.settling_s);
            if !(f_c.is_finite() && f_c >= lowest && f_c < nyquist) {
                return Err(FieldError::new(
                    "control.specs.jitter_cutoff_hz",
                    f_c,
                    format!(
                        "a frequency in [1/(duration_s - settling_s) = {lowest} Hz, \
                         control_rate_hz/2 = {nyquist} Hz) (e.g. 1 / exposure time)"
                    ),
                ));
            }
        }
        if let Some(jitter) = sp.inertial_pointing_jitter_mrad {
            limit("control.specs.inertial_pointing_jitter_mrad", jitter)?;
            if sp.jitter_cutoff_hz.is_none() {
                return Err(FieldError::new(
                    "control.specs.inertial_pointing_jitter_mrad",
                    jitter,
                    "a jitter limit with control.specs.jitter_cutoff_hz set (the jitter is \
                     the RMS above that frequency)",
                ));
            }
        }
        // The targets (the run's timing is checked with the simulation settings).
        if let Err(e) = c.targets.validate() {
            return Err(match e {
                azel_design::design::PaperDesignError::Target {
                    field,
                    value,
                    allowed,
                } => FieldError::new(format!("control.targets.{field}"), value, allowed),
                other => FieldError::new("control.targets", "(the targets)", other.to_string()),
            });
        }
        self.validate_filters(c)?;
        self.validate_travel(c)?;
        match (c.design, &c.gains) {
            (DesignChoice::Paper, Some(_)) => Err(FieldError::new(
                "control.gains",
                "(a table)",
                "no [control.gains] with design = \"paper\" (the design computes the \
                 gains; write design = \"explicit\" to use these)",
            )),
            (DesignChoice::Explicit, None) => Err(FieldError::new(
                "control.design",
                "\"explicit\"",
                "a [control.gains] table with design = \"explicit\" (or design = \"paper\")",
            )),
            (DesignChoice::Explicit, Some(g)) => self.validate_gains(c, g),
            (DesignChoice::Paper, None) => Ok(()),
        }
    }

    /// The mission profile `[[control.segments]]`: the first starts at 0, starts
    /// strictly increasing and inside the run, each segment's setpoints as the
    /// run's, its settling shorter than the segment, its limits as the run's.
    fn validate_segments(
        &self,
        c: &ControlConfig,
        limit: &dyn Fn(&str, f64) -> Result<(), FieldError>,
    ) -> Result<(), FieldError> {
        // The timeline first (a segment's length depends on the next one's start).
        for (i, seg) in c.segments.iter().enumerate() {
            let at = |field: &str| format!("control.segments[{i}].{field}");
            let start = seg.start_s;
            if i == 0 && start != 0.0 {
                return Err(FieldError::new(
                    at("start_s"),
                    start,
                    "0 for the first segment (the mission starts with the run)",
                ));
            }
            if i > 0 {
                let previous = c.segments[i - 1].start_s;
                if !(start.is_finite() && start > previous) {
                    return Err(FieldError::new(
                        at("start_s"),
                        start,
                        format!(
                            "a start after the previous segment's ({previous} s): segments \
                             follow each other in time and may not overlap"
                        ),
                    ));
                }
            }
            if !(start.is_finite() && start < self.duration_s) {
                return Err(FieldError::new(
                    at("start_s"),
                    start,
                    format!("a time in [0, duration_s = {} s)", self.duration_s),
                ));
            }
        }
        let max_rate = self.simulation.max_rate_rad_s;
        for (i, seg) in c.segments.iter().enumerate() {
            let at = |field: &str| format!("control.segments[{i}].{field}");
            let start = seg.start_s;
            if seg.name.len() > 64 || seg.name.chars().any(|ch| ch.is_control() || ch == '/') {
                return Err(FieldError::new(
                    at("name"),
                    format!("{:?}", seg.name),
                    "at most 64 characters, no '/' or control characters",
                ));
            }
            if let Some(j) = c.segments[..i]
                .iter()
                .position(|o| !seg.name.is_empty() && o.name == seg.name)
            {
                return Err(FieldError::new(
                    at("name"),
                    format!("{:?}", seg.name),
                    format!("a name no other segment has (segment {j} has it)"),
                ));
            }
            for (axis, p) in [
                ("azimuth", &seg.position.azimuth),
                ("elevation", &seg.position.elevation),
            ] {
                p.validate(RADIANS, MAX_ANGLE_RAD, "rad")
                    .map_err(|e| FieldError::from_param(&at(&format!("position.{axis}")), e))?;
            }
            for (axis, p) in [
                ("azimuth", &seg.inertial.azimuth),
                ("elevation", &seg.inertial.elevation),
            ] {
                p.validate(RAD_PER_S, max_rate, "rad/s")
                    .map_err(|e| FieldError::from_param(&at(&format!("inertial.{axis}")), e))?;
            }
            let length = c.segments.get(i + 1).map_or(self.duration_s, |n| n.start_s) - start;
            let settling = seg.specs.settling_s;
            if !(settling.is_finite() && (0.0..length).contains(&settling)) {
                return Err(FieldError::new(
                    at("specs.settling_s"),
                    settling,
                    format!("a time in [0, {length} s): the segment's length"),
                ));
            }
            for (field, v) in [
                ("position_precision_mrad", seg.specs.position_precision_mrad),
                ("inertial_pointing_mrad", seg.specs.inertial_pointing_mrad),
                (
                    "inertial_pointing_rms_mrad",
                    seg.specs.inertial_pointing_rms_mrad,
                ),
            ] {
                if let Some(v) = v {
                    limit(&at(&format!("specs.{field}")), v)?;
                }
            }
        }
        Ok(())
    }

    /// `[control.filters]`: at most `MAX_STAGES` per list, each designable at the
    /// run's sample time (every frequency below Nyquist); none in `[control.gains]`.
    fn validate_filters(&self, c: &ControlConfig) -> Result<(), FieldError> {
        use azel_control::{BiquadCoeffs, FilterKind, MAX_STAGES};
        if let Some(g) = &c.gains
            && g.filters != azel_control::PlatformFilters::default()
        {
            return Err(FieldError::new(
                "control.gains.filters",
                "(a table)",
                "no filters in [control.gains]: give them in [control.filters]",
            ));
        }
        let ts = self.simulation.sample_period_s();
        let f = &c.filters;
        for (axis, a) in [("azimuth", &f.azimuth), ("elevation", &f.elevation)] {
            for (place, list) in [("gyro", &a.gyro), ("command", &a.command)] {
                let path = format!("control.filters.{axis}.{place}");
                if list.len() > MAX_STAGES {
                    return Err(FieldError::new(
                        path,
                        list.len(),
                        format!("at most {MAX_STAGES} filters"),
                    ));
                }
                for (j, k) in list.iter().enumerate() {
                    if let Err(e) = BiquadCoeffs::design(k, ts) {
                        let value = match (*k, e.parameter) {
                            (FilterKind::Notch { centre_hz: v, .. }, "centre_hz")
                            | (FilterKind::Notch { depth_db: v, .. }, "depth_db")
                            | (FilterKind::Notch { width_hz: v, .. }, "width_hz")
                            | (FilterKind::LowPass { cutoff_hz: v, .. }, "cutoff_hz")
                            | (FilterKind::LowPass { damping: v, .. }, "damping")
                            | (FilterKind::LeadLag { zero_hz: v, .. }, "zero_hz")
                            | (FilterKind::LeadLag { pole_hz: v, .. }, "pole_hz") => v.to_string(),
                            _ => "(as written)".to_string(),
                        };
                        let allowed = if e.allowed.contains("Nyquist") {
                            format!(
                                "a frequency in (0, {}) Hz (below Nyquist at control_rate_hz = {})",
                                0.5 / ts,
                                self.simulation.control_rate_hz
                            )
                        } else {
                            e.allowed.to_string()
                        };
                        return Err(FieldError::new(
                            format!("{path}[{j}].{}", e.parameter),
                            value,
                            allowed,
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// `[control.travel]`: each limit as the controller checks it (finite ends
    /// within [`MAX_ANGLE_RAD`], a non-negative margin leaving a non-empty soft
    /// band, a positive return gain), and inside the elevation end stops when
    /// the plant has them (a soft band reaching past a stop would let the loop
    /// drive the axis into it).
    fn validate_travel(&self, c: &ControlConfig) -> Result<(), FieldError> {
        let t = &c.travel;
        for (axis, a) in [("azimuth", t.azimuth), ("elevation", t.elevation)] {
            let Some(a) = a else { continue };
            let at = |f: &str| format!("control.travel.{axis}.{f}");
            magnitude_at_most(&at("min_rad"), a.min_rad, MAX_ANGLE_RAD, "rad")?;
            magnitude_at_most(&at("max_rad"), a.max_rad, MAX_ANGLE_RAD, "rad")?;
            if !(a.margin_rad.is_finite() && a.margin_rad >= 0.0) {
                return Err(FieldError::new(
                    at("margin_rad"),
                    a.margin_rad,
                    "a finite margin >= 0 rad",
                ));
            }
            positive(&at("return_gain_per_s"), a.return_gain_per_s)?;
            magnitude_at_most(
                &at("return_gain_per_s"),
                a.return_gain_per_s,
                MAX_FREQUENCY_HZ,
                "1/s",
            )?;
            let (lo, hi) = a.to_limit().band();
            if hi <= lo {
                return Err(FieldError::new(
                    at("max_rad"),
                    a.max_rad,
                    format!(
                        "greater than min_rad + 2 margin_rad = {} rad (a non-empty soft band)",
                        a.min_rad + 2.0 * a.margin_rad
                    ),
                ));
            }
            let stops = if axis == "elevation" {
                self.plant.elevation.disturbance.end_stops
            } else {
                self.plant.azimuth.disturbance.end_stops
            };
            if let Some(e) = stops
                && (lo < e.lower_rad || hi > e.upper_rad)
            {
                return Err(FieldError::new(
                    at(if lo < e.lower_rad {
                        "min_rad"
                    } else {
                        "max_rad"
                    }),
                    if lo < e.lower_rad {
                        a.min_rad
                    } else {
                        a.max_rad
                    },
                    format!(
                        "a soft band [{lo}, {hi}] rad inside the end stops \
                         plant.{axis}.disturbance.end_stops [{}, {}] rad",
                        e.lower_rad, e.upper_rad
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Explicit gains, checked as the controller's constructor checks them, at the
    /// run's sample time and amplifier limits (which replace the file's).
    fn validate_gains(
        &self,
        c: &ControlConfig,
        gains: &azel_control::PlatformConfig<f64>,
    ) -> Result<(), FieldError> {
        let key = |law: &InertialLaw<f64>| match law {
            InertialLaw::Cascade(_) => "Cascade",
            InertialLaw::FrictionCompensation(_) => "FrictionCompensation",
        };
        let want = match c.law {
            InertialLawChoice::Cascade => "Cascade",
            InertialLawChoice::FrictionCompensation => "FrictionCompensation",
        };
        let given = key(&gains.inertial);
        if given != want {
            return Err(FieldError::new(
                format!("control.gains.inertial.{given}"),
                "(gains of another law)",
                format!(
                    "gains of the law control.law = {:?}: a [control.gains.inertial] \
                     table with `{want}`",
                    c.law
                ),
            ));
        }
        let mut cfg = *gains;
        cfg.sample_time_s = self.simulation.sample_period_s();
        cfg.limit_v = [
            self.plant.azimuth.drive.amplifier_limit_v,
            self.plant.elevation.drive.amplifier_limit_v,
        ];
        match PlatformController::new(cfg) {
            Ok(_) => Ok(()),
            Err(e) => Err(gain_error(&cfg, given, &e)),
        }
    }

    fn validate_simulation(&self) -> Result<(), FieldError> {
        let s = &self.simulation;
        positive("simulation.control_rate_hz", s.control_rate_hz)?;
        positive("simulation.step_s", s.step_s)?;
        positive("simulation.trace_rate_hz", s.trace_rate_hz)?;
        in_range(
            "simulation.max_rate_rad_s",
            s.max_rate_rad_s,
            f64::MIN_POSITIVE,
            MAX_RATE_RAD_S,
            "rad/s",
        )?;
        let period = s.sample_period_s();
        let steps = period / s.step_s;
        if steps < 1.0 - WHOLE_TOLERANCE {
            return Err(FieldError::new(
                "simulation.step_s",
                s.step_s,
                format!("a step <= the sample period 1/control_rate_hz = {period} s"),
            ));
        }
        if !is_whole(steps) || steps > MAX_STEPS_PER_SAMPLE {
            return Err(FieldError::new(
                "simulation.step_s",
                s.step_s,
                format!(
                    "a step that divides the sample period {period} s into a whole number \
                     of steps (at most {MAX_STEPS_PER_SAMPLE}), e.g. {} s or {} s; this one \
                     gives {steps:.4} steps",
                    period / 2.0,
                    period / 4.0
                ),
            ));
        }
        let d = s.computation_delay_s;
        if !d.is_finite() || !(0.0..=period * (1.0 + WHOLE_TOLERANCE)).contains(&d) {
            return Err(FieldError::new(
                "simulation.computation_delay_s",
                d,
                format!(
                    "a delay in [0, {period}] s: 0 <= d <= the sample period \
                     1/control_rate_hz (the command computed at t_k takes effect at t_k + d, \
                     before the next sample)"
                ),
            ));
        }
        if s.seed > azel_sim::setup::MAX_SEED {
            return Err(FieldError::new(
                "simulation.seed",
                s.seed,
                format!(
                    "a whole number in [0, {}] (a TOML integer)",
                    azel_sim::setup::MAX_SEED
                ),
            ));
        }
        // The jitter's bound 3 s must keep each sample inside its own period.
        azel_plant::timing::SamplingJitter::new(
            s.sampling_jitter_s,
            period,
            azel_plant::NoiseSeed(s.seed),
        )
        .map_err(|e| FieldError::new(format!("simulation.{}", e.field), e.value, e.allowed))?;
        if self.sensors.rate_source == azel_plant::sensors::RateSource::EncoderDifference {
            let fc = self.sensors.encoder_rate_filter_hz_at(s.control_rate_hz);
            if fc > 0.5 * s.control_rate_hz {
                return Err(FieldError::new(
                    "sensors.encoder_rate_filter_hz",
                    fc,
                    format!(
                        "a cut-off in (0, {}] Hz (half the control rate)",
                        0.5 * s.control_rate_hz
                    ),
                ));
            }
        }
        let per_row = s.control_rate_hz / s.trace_rate_hz;
        if !is_whole(per_row) {
            return Err(FieldError::new(
                "simulation.trace_rate_hz",
                s.trace_rate_hz,
                format!(
                    "a rate that divides the control rate {} Hz (e.g. {} Hz, every \
                     sample, or {} Hz, every 10th)",
                    s.control_rate_hz,
                    s.control_rate_hz,
                    s.control_rate_hz / 10.0
                ),
            ));
        }
        let rows = self.duration_s * s.trace_rate_hz;
        if rows > MAX_TRACE_ROWS {
            return Err(FieldError::new(
                "simulation.trace_rate_hz",
                s.trace_rate_hz,
                format!(
                    "at most {MAX_TRACE_ROWS} trace rows over duration_s = {} s \
                     (lower trace_rate_hz or duration_s)",
                    self.duration_s
                ),
            ));
        }
        Ok(())
    }
}

/// Names become folder names (`results/<name>`): refuse what would escape or
/// confuse a file system.
fn validate_name(name: &str) -> Result<(), FieldError> {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(())
    } else {
        Err(FieldError::new(
            "name",
            format!("{name:?}"),
            "a non-empty name of letters, digits, `-`, `_` and `.` (not starting \
             with `.`), used as the output folder name",
        ))
    }
}

fn validate_open_loop(ol: &OpenLoop) -> Result<(), FieldError> {
    for (axis, profile) in [("azimuth", &ol.azimuth), ("elevation", &ol.elevation)] {
        profile
            .validate(VOLTS, MAX_COMMAND_V, "V")
            .map_err(|e| FieldError::from_param(&format!("open_loop.{axis}"), e))?;
    }
    Ok(())
}

/// A controller configuration error as a field of the scenario file:
/// `control.gains.position[1].e_lim_rad`, `control.gains.inertial.Cascade[0]...`,
/// with the value read from the configuration when the path names a number.
fn gain_error(
    cfg: &azel_control::PlatformConfig<f64>,
    law_key: &str,
    e: &ConfigError,
) -> FieldError {
    let mut rel = match e.group {
        "inertial" => format!("inertial.{law_key}"),
        "" | "platform" => String::new(),
        g => g.to_string(),
    };
    if let Some(axis) = e.axis
        && !rel.is_empty()
    {
        rel.push_str(&format!("[{axis}]"));
    }
    // The controller names the schedule `ki_schedule`; the file's field is
    // `outer_ki_schedule.points` (a list of {speed_rad_s, ki_per_s}).
    let parameter = e
        .parameter
        .replace("ki_schedule", "outer_ki_schedule.points");
    rel = if rel.is_empty() {
        parameter
    } else {
        format!("{rel}.{parameter}")
    };
    let value = toml::Value::try_from(cfg)
        .ok()
        .and_then(|v| value_at(&v, &rel))
        .unwrap_or_else(|| "(as written)".to_string());
    FieldError::new(format!("control.gains.{rel}"), value, e.allowed)
}

/// The number at a dotted path (`a.b[1].c`) of a TOML value, formatted.
fn value_at(root: &toml::Value, path: &str) -> Option<String> {
    let mut node = root;
    for part in path.split('.') {
        let (key, rest) = part.split_once('[').unwrap_or((part, ""));
        node = node.get(key)?;
        for idx in rest.split('[') {
            let idx = idx.trim_end_matches(']');
            if !idx.is_empty() {
                node = node.get(idx.parse::<usize>().ok()?)?;
            }
        }
    }
    match node {
        toml::Value::Float(f) => Some(f.to_string()),
        toml::Value::Integer(i) => Some(i.to_string()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{InitialState, Profile, SimulationSettings};
    use azel_plant::{BaseMotion, FrictionModel, PlatformParams, SensorParams};

    fn scenario() -> Scenario {
        Scenario {
            name: "t".into(),
            description: String::new(),
            duration_s: 1.0,
            plant: PlatformParams::paper(FrictionModel::Static),
            sensors: SensorParams::default(),
            base_motion: BaseMotion::None,
            initial: InitialState::default(),
            simulation: SimulationSettings::default(),
            open_loop: None,
            control: None,
        }
    }

    #[test]
    fn defaults_are_valid() {
        scenario().validate().unwrap();
    }

    #[test]
    fn whole_ratios() {
        assert!(is_whole(1.0));
        assert!(is_whole(2.0 + 1e-12));
        assert!(!is_whole(2.5));
        assert!(!is_whole(0.5));
        assert!(!is_whole(f64::NAN));
    }

    #[test]
    fn step_must_divide_the_sample_period() {
        let mut s = scenario();
        s.simulation.step_s = 3e-4;
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "simulation.step_s");
        assert!(e.allowed.contains("whole number"), "{e}");
        s.simulation.step_s = 2e-3;
        let e = s.validate().unwrap_err();
        assert!(e.allowed.contains("<= the sample period"), "{e}");
        // 1/3 ms is not a finite decimal; the tolerance accepts it.
        s.simulation.step_s = 1.0 / 3000.0;
        s.validate().unwrap();
    }

    #[test]
    fn trace_rate_must_divide_the_control_rate() {
        let mut s = scenario();
        s.simulation.trace_rate_hz = 300.0;
        assert_eq!(s.validate().unwrap_err().field, "simulation.trace_rate_hz");
        s.simulation.trace_rate_hz = 2000.0;
        assert_eq!(s.validate().unwrap_err().field, "simulation.trace_rate_hz");
        s.simulation.trace_rate_hz = 100.0;
        s.validate().unwrap();
    }

    #[test]
    fn bad_names_are_refused() {
        for name in ["", "../up", "a/b", ".hidden", "with space"] {
            let mut s = scenario();
            s.name = name.into();
            assert_eq!(s.validate().unwrap_err().field, "name", "{name:?}");
        }
    }

    #[test]
    fn plant_errors_are_prefixed() {
        let mut s = scenario();
        s.plant.azimuth.drive.gear_ratio = 0.0;
        assert_eq!(
            s.validate().unwrap_err().field,
            "plant.azimuth.drive.gear_ratio"
        );
    }

    #[test]
    fn sensor_and_base_motion_errors_are_prefixed() {
        let mut s = scenario();
        s.sensors.tachometer.scale_factor = 0.0;
        assert_eq!(
            s.validate().unwrap_err().field,
            "sensors.tachometer.scale_factor"
        );
        let mut s = scenario();
        s.base_motion = BaseMotion::ConstantRate {
            roll_rad_s: 0.0,
            pitch_rad_s: f64::INFINITY,
            yaw_rad_s: 0.0,
            kinematics: Default::default(),
        };
        assert_eq!(s.validate().unwrap_err().field, "base_motion.pitch_rad_s");
    }

    #[test]
    fn table_times_must_increase() {
        let mut s = scenario();
        s.open_loop = Some(OpenLoop {
            azimuth: Profile::Table {
                points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 2.0]],
            },
            elevation: Profile::default(),
        });
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "open_loop.azimuth.points[2][0]");
        s.open_loop = Some(OpenLoop {
            azimuth: Profile::default(),
            elevation: Profile::Table { points: vec![] },
        });
        assert_eq!(
            s.validate().unwrap_err().field,
            "open_loop.elevation.points"
        );
    }

    #[test]
    fn huge_traces_are_refused() {
        let mut s = scenario();
        s.duration_s = 1e9;
        assert_eq!(s.validate().unwrap_err().field, "simulation.trace_rate_hz");
    }
}
