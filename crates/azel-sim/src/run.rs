//! Running a scenario end to end: build the plant, integrate between samples with
//! the command held, sample the sensors, record the trace, measure.
//!
//! The sample loop is the one a gimbal runs: at each sample instant `t_k = k T`
//! the sensors are read and the command source (a prescribed profile or the
//! controller) computes the amplifier command `u_k`, which takes effect after
//! the computation delay `d` (`simulation.computation_delay_s`, `0 <= d <= T`):
//! the plant is integrated over `[t_k, t_k + d)` with `u_{k-1}` held and over
//! `[t_k + d, t_{k+1})` with `u_k` held (zero-order hold with a delay; `u_{-1} = 0`).
//! The design's sampled models use the same `d` (`azel_design::tf::Timing`).
//!
//! The sensors are read through [`Sensing`] (every error model of
//! `azel_plant::sensors`: the gyro's IEEE 952 terms on the eq. (4) output, the
//! tachometer's scale, ripple and noise, the encoder's interpolation error and
//! counts, and the encoder-difference rate when `sensors.rate_source` says so),
//! their noise seeded by `simulation.seed`. The command is realized by each
//! axis's DAC ([`realize_command`]: saturation, `command_bits` quantization);
//! torque ripple and cogging act in the plant model's drive torque. The current
//! loop's lag and the sampling jitter are refused before the loop
//! ([`refuse_unsimulated`]) until they are simulated.
//!
//! The integration is split exactly at `t_k + d`: the plant steps stay on the grid
//! `t_k + j h` (`h = step_s` divides `T`), and when `t_k + d` falls inside a step,
//! that step is cut there into two partial steps, integrated like any step (a
//! located stick/slip event cuts steps the same way). Nothing in the loop allocates
//! or does I/O: the trace is preallocated.

use std::time::Instant;

use azel_plant::FrictionModel;

use crate::closed_loop::ClosedLoop;
pub use crate::command::{CommandSource, Measurements};
use crate::integrator::Integrator;
use crate::metrics;
use crate::plant_model::{AxisMode, N, PHI, PlantModel, Q, V, Z};
use crate::sensing::Sensing;
use crate::setup::{Commands, ControlMode, RunSpec};
use crate::{SimError, Summary, Trace};

/// What a run produces.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The recorded time series.
    pub trace: Trace,
    /// Metrics and verdicts.
    pub summary: Summary,
}

/// Trace columns, SI units in the names.
pub const TRACE_COLUMNS: [&str; 21] = [
    "t_s",
    "az_ref",
    "el_ref",
    "az_cmd_v",
    "el_cmd_v",
    "az_rad",
    "el_rad",
    "az_rate_rad_s",
    "el_rate_rad_s",
    "az_inertial_rate_rad_s",
    "el_inertial_rate_rad_s",
    "az_gyro_rad_s",
    "el_gyro_rad_s",
    "az_inertial_angle_rad",
    "el_inertial_angle_rad",
    "az_friction_nm",
    "el_friction_nm",
    "az_bristle_rad",
    "el_bristle_rad",
    "az_stuck",
    "el_stuck",
];

/// Builds the integrator for a run's plant at `t = 0`.
pub fn integrator_for(spec: &RunSpec) -> Integrator {
    let i = &spec.initial;
    let mut y0 = [0.0; N];
    y0[Q] = i.psi_rad;
    y0[Q + 1] = i.theta_rad;
    y0[V] = i.psi_dot_rad_s;
    y0[V + 1] = i.theta_dot_rad_s;
    let model = PlantModel {
        params: spec.plant,
        base: spec
            .base_motion
            .trajectory(azel_plant::NoiseSeed(spec.simulation.seed), spec.duration_s),
    };
    Integrator::new(
        model,
        y0,
        spec.sensors.gyro,
        spec.simulation.step_s,
        spec.simulation.max_rate_rad_s,
    )
}

/// Refuses, before the loop, the non-ideal settings the engine does not
/// simulate yet (so no run is silently ideal): the current-loop bandwidth and
/// the sampling jitter.
///
/// # Errors
/// [`SimError::Invalid`] naming the field, with "not simulated yet".
pub fn refuse_unsimulated(spec: &RunSpec) -> Result<(), SimError> {
    let not_yet = |field: String, value: f64, what: &str| SimError::Invalid {
        field,
        value: value.to_string(),
        allowed: format!("not simulated yet: {what}; remove the field (ideal) to run"),
    };
    if spec.simulation.sampling_jitter_s != 0.0 {
        return Err(not_yet(
            "simulation.sampling_jitter_s".into(),
            spec.simulation.sampling_jitter_s,
            "random sampling jitter (the engine samples at t_k = k T exactly)",
        ));
    }
    // A replayed log must have been read (by the scenario loader) and cover the run.
    if let azel_plant::BaseMotion::Csv(c) = &spec.base_motion
        && c.log.span_s() < spec.duration_s
    {
        return Err(SimError::Invalid {
            field: "base_motion.file".into(),
            value: format!("{:?} ({} rows, {} s)", c.file, c.log.rows(), c.log.span_s()),
            allowed: format!(
                "a log read by the scenario loader that covers the run's {} s",
                spec.duration_s
            ),
        });
    }
    for (name, axis) in azel_plant::AXIS_NAMES.iter().zip(spec.plant.axes()) {
        if let Some(f) = axis.actuator.current_loop_bandwidth_hz {
            return Err(not_yet(
                format!("plant.{name}.actuator.current_loop_bandwidth_hz"),
                f,
                "the current loop's lag (the engine applies the commanded torque at once)",
            ));
        }
    }
    Ok(())
}

/// The amplifier commands as the DAC/PWM realizes them: each axis's command
/// saturated at its amplifier limit and rounded to its `command_bits` code
/// (`ActuatorParams::quantize_command`; unchanged for an ideal command).
#[inline]
pub fn realize_command(spec: &RunSpec, command_v: [f64; 2]) -> [f64; 2] {
    let a = &spec.plant.azimuth;
    let e = &spec.plant.elevation;
    [
        a.actuator
            .quantize_command(command_v[0], a.drive.amplifier_limit_v),
        e.actuator
            .quantize_command(command_v[1], e.drive.amplifier_limit_v),
    ]
}

/// Runs a validated run with the given command source (the spec's own
/// [`Commands`] are used only for the metrics and verdicts: mode, setpoints, limits).
pub fn simulate_with(
    spec: &RunSpec,
    source: &mut dyn CommandSource,
) -> Result<RunOutput, SimError> {
    simulate_observed(spec, source, &mut |_, _| {})
}

/// Samples between two calls of the progress callback of [`simulate_observed`]
/// (about 4 ms of wall time at the measured 10^6 samples per second).
pub const PROGRESS_STRIDE: u64 = 4096;

/// [`simulate_with`], calling `progress(samples_done, samples)` every
/// [`PROGRESS_STRIDE`] samples and once at the end (for a progress bar; the
/// callback must not allocate if the loop is to stay allocation-free).
///
/// Refuses, before the loop, a duration shorter than one sample and a trace that
/// cannot be allocated ([`crate::estimate()`]).
pub fn simulate_observed(
    spec: &RunSpec,
    source: &mut dyn CommandSource,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutput, SimError> {
    let start = Instant::now();
    let cost = crate::estimate::estimate(spec)?;
    let sim = &spec.simulation;
    let period = sim.sample_period_s();
    let samples = cost.samples;
    let steps = sim.steps_per_sample();
    let decimation = u64::from(sim.samples_per_trace_row().max(1));
    refuse_unsimulated(spec)?;
    let mut it = integrator_for(spec);
    let mut sensing = Sensing::new(spec)?;
    let mut trace = usize::try_from(cost.trace_rows)
        .ok()
        .and_then(|rows| Trace::try_with_capacity(TRACE_COLUMNS.to_vec(), rows))
        .ok_or_else(|| SimError::Invalid {
            field: "simulation.trace_rate_hz".into(),
            value: sim.trace_rate_hz.to_string(),
            allowed: format!(
                "a trace that fits in memory ({} rows of {} values, {} bytes, cannot be                  allocated): lower the trace rate or the duration",
                cost.trace_rows,
                TRACE_COLUMNS.len(),
                cost.trace_bytes
            ),
        })?;
    let mut command = [0.0; 2];
    // The previous command, held until the new one takes effect.
    let mut held = [0.0; 2];
    let split = DelaySplit::new(sim.computation_delay_s, sim.step_s, steps);
    let closed = spec.closed_loop();
    let position_mode = closed.is_some_and(|c| c.mode == ControlMode::Position);
    let window_s = closed.map_or(0.0, |c| c.specs.precision_window_s);
    let settling_s = closed.map_or(0.0, |c| c.specs.settling_s);
    let mut stats = metrics::SampleStats::new(spec.duration_s - window_s).with_settling(settling_s);
    // Sample instants as k / f_c, not accumulated: t_k is the double nearest
    // k T, so the trace's time column reads 0.01, not 1.0000000000000002e-2.
    let rate_hz = sim.control_rate_hz;
    for k in 0..samples {
        let t = k as f64 / rate_hz;
        let meas = sensing.measure(spec, &it);
        stats.record(t, &it, position_mode.then(|| source.setpoint(t)));
        command = realize_command(spec, source.command(t, &meas));
        if k % decimation == 0 {
            record(&mut trace, t, &it, &meas, command, source.setpoint(t));
        }
        if k % PROGRESS_STRIDE == 0 {
            progress(k, samples);
        }
        split.advance(&mut it, held, command, t)?;
        held = command;
    }
    progress(samples, samples);
    let meas = sensing.measure(spec, &it);
    let t_end = samples as f64 / rate_hz;
    record(
        &mut trace,
        t_end,
        &it,
        &meas,
        command,
        source.setpoint(t_end),
    );
    let numerics = it.stats();
    let mut metrics = stats.metrics(&trace, period);
    let mut specs = Vec::new();
    if let Some(control) = closed {
        metrics::closed_loop(&trace, &stats, control, &mut metrics, &mut specs);
    }
    let pass = specs.iter().all(|s: &crate::SpecVerdict| s.pass);
    let summary = Summary {
        scenario: spec.name.clone(),
        azel_version: env!("CARGO_PKG_VERSION").to_string(),
        duration_s: spec.duration_s,
        control_rate_hz: sim.control_rate_hz,
        step_s: sim.step_s,
        computation_delay_s: sim.computation_delay_s,
        seed: sim.seed,
        friction_model: spec.plant.friction_model.name().to_string(),
        metrics,
        specs,
        pass,
        numerics,
        warnings: Vec::new(),
        wall_time_s: start.elapsed().as_secs_f64(),
    };
    Ok(RunOutput { trace, summary })
}

/// Where the computation delay splits one sample period into plant steps.
#[derive(Debug, Clone, Copy)]
struct DelaySplit {
    /// Whole steps before `t_k + d`.
    whole: u32,
    /// The instant `t_k + d` lies this far into step `whole + 1`, s (0: on the grid).
    rest_s: f64,
    /// Steps per sample.
    steps: u32,
    /// The delay `d`, s.
    delay_s: f64,
}

impl DelaySplit {
    /// Relative tolerance below which `d` is taken to lie on the step grid (a
    /// delay written as a decimal, e.g. `d = 3 h` with `h = 1/3000`).
    const ON_GRID: f64 = 1e-9;

    fn new(delay_s: f64, step_s: f64, steps: u32) -> Self {
        let x = delay_s / step_s;
        let nearest = x.round();
        if (x - nearest).abs() <= Self::ON_GRID * x.max(1.0) {
            let whole = (nearest as u32).min(steps);
            return DelaySplit {
                whole,
                rest_s: 0.0,
                steps,
                delay_s,
            };
        }
        let whole = (x.floor() as u32).min(steps.saturating_sub(1));
        DelaySplit {
            whole,
            rest_s: delay_s - f64::from(whole) * step_s,
            steps,
            delay_s,
        }
    }

    /// Integrates the sample period starting at `t_k`: `old` until `t_k + d`,
    /// `new` from then on.
    fn advance(
        &self,
        it: &mut Integrator,
        old: [f64; 2],
        new: [f64; 2],
        t_k: f64,
    ) -> Result<(), SimError> {
        it.advance_steps(old, t_k, 1, self.whole)?;
        let mut first_new = self.whole + 1;
        if self.rest_s > 0.0 {
            it.advance_until(old, t_k + self.delay_s)?;
            // The rest of the cut step with the new command, then whole steps.
            it.advance_steps(new, t_k, first_new, first_new)?;
            first_new += 1;
        }
        it.advance_steps(new, t_k, first_new, self.steps)
    }
}

/// Runs a validated run with its own command source: the controller of a
/// closed loop, or the prescribed voltages.
pub fn simulate(spec: &RunSpec) -> Result<RunOutput, SimError> {
    match &spec.commands {
        Commands::ClosedLoop(c) => simulate_with(spec, &mut ClosedLoop::new(c)?),
        Commands::OpenLoop(ol) => simulate_with(spec, &mut ol.clone()),
    }
}

/// Appends the current state as one trace row at the sample instant `t_s`.
fn record(
    trace: &mut Trace,
    t_s: f64,
    it: &Integrator,
    meas: &Measurements,
    command: [f64; 2],
    reference: [f64; 2],
) {
    let y = it.state();
    let model = it.model();
    let drive = model.drive_torque_nm(command);
    let friction = model.friction_torque_nm(y, it.modes(), drive, it.base_state());
    let w = it.inertial_rates_rad_s();
    let lugre = model.params.friction_model == FrictionModel::Lugre;
    let stuck = |i: usize| {
        if it.modes()[i] == AxisMode::Stuck {
            1.0
        } else {
            0.0
        }
    };
    let z = |i: usize| if lugre { y[Z + i] } else { 0.0 };
    trace.push(&[
        t_s,
        reference[0],
        reference[1],
        command[0],
        command[1],
        y[Q],
        y[Q + 1],
        y[V],
        y[V + 1],
        w[0],
        w[1],
        meas.gyro_rad_s[0],
        meas.gyro_rad_s[1],
        y[PHI],
        y[PHI + 1],
        friction[0],
        friction[1],
        z(0),
        z(1),
        stuck(0),
        stuck(1),
    ]);
}
