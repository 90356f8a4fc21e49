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
//! the drive torque follows it through the current loop's first-order lag
//! (`plant.AXIS.actuator.current_loop_bandwidth_hz`, exact, inside the
//! integrator's steps: [`crate::integrator`]), with torque ripple and cogging in
//! the plant model's drive torque.
//!
//! **Sampling jitter** (`simulation.sampling_jitter_s = s > 0`) models the jitter
//! of the sampling interrupt: sample `k >= 1` reads the sensors at
//! `t_k = k T + delta_k`, `delta_k` white, a normal of standard deviation `s`
//! truncated to `+-3 s` (`azel_plant::timing::SamplingJitter`, its own ChaCha8
//! stream `timing.sampling_jitter`), and the PWM update follows the interrupt: the
//! command computed from those readings takes effect at `t_k + d`. Sample 0
//! starts the loop at `t = 0`. The controller still believes its sample time is
//! `T` (firmware counts interrupts, it does not time them): its setpoint schedule
//! reads `k T`, its integrators and differences use `T`. The trace and the
//! metrics record the state at the true instant `t_k`. Since `3 s <= T/2` and
//! `d <= T`, the instants stay in order and at most one command is pending at a
//! read; the engine's steps end exactly at every `t_k` and take the change at
//! `t_k + d` exactly inside a step
//! (the design's models keep the nominal timing: jitter is random; the design
//! reports the phase margin also at the worst-case delay `d + 3 s`). With `s = 0`
//! nothing is drawn and the run is bit-identical to the unjittered loop.
//!
//! The plant steps stay on the grid `k T + j h` (`h = step_s` divides `T`). The
//! command change at `t_k + d` is taken inside the step that contains it, the
//! drive torque's exact moments over the step set its stage torques
//! (`Integrator::advance_steps_switching`; a two-mass axis with friction on
//! its motor cuts the step there instead); so the default one step per sample (`h = T`) costs one step per
//! sample, not two. With jitter the steps run from reading to reading instead:
//! the span `t_{k+1} - t_k = T + delta_{k+1} - delta_k` is divided into the
//! nearest whole number of equal steps of about `h` (one at the default), so a
//! jittered instant costs no extra step (cutting the grid step that held it
//! took two per sample). A command that takes effect after the next reading
//! (`d` near `T`) ends a span there. Nothing in the loop allocates or does
//! I/O: the trace is preallocated.

use std::time::Instant;

use azel_plant::FrictionModel;
use azel_plant::noise::NoiseSeed;
use azel_plant::timing::SamplingJitter;

use crate::closed_loop::ClosedLoop;
pub use crate::command::{CommandSource, Measurements};
use crate::integrator::Integrator;
use crate::metrics;
use crate::plant_model::{AxisMode, PHI, PlantModel, Q, V, Z};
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
    /// Welch PSDs of the azimuth and elevation pointing error after settling,
    /// rad^2/Hz, when `specs.jitter_cutoff_hz` is set on an inertial run.
    pub pointing_psd: Option<[crate::psd::Psd; 2]>,
}

/// Trace columns, SI units in the names; `segment` is the index (from 0) of the
/// mission segment active at the row's sample (`summary.segments[i]`; 0 for a
/// run without a mission).
pub const TRACE_COLUMNS: [&str; 22] = [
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
    "segment",
];

/// Builds the integrator for a run's plant at `t = 0`.
pub fn integrator_for(spec: &RunSpec) -> Integrator {
    let i = &spec.initial;
    let model = PlantModel {
        params: spec.plant,
        base: spec
            .base_motion
            .trajectory(azel_plant::NoiseSeed(spec.simulation.seed), spec.duration_s),
        stops: None,
    };
    let y0 = model.initial_state(
        [i.psi_rad, i.theta_rad],
        [i.psi_dot_rad_s, i.theta_dot_rad_s],
    );
    Integrator::new(
        model,
        y0,
        spec.sensors.gyro,
        spec.simulation.step_s,
        spec.simulation.max_rate_rad_s,
    )
}

/// Refuses, before the loop, a replayed base-motion log that was not read or
/// does not cover the run.
///
/// # Errors
/// [`SimError::Invalid`] naming `base_motion.file`.
pub fn refuse_uncovered_log(spec: &RunSpec) -> Result<(), SimError> {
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
    refuse_uncovered_log(spec)?;
    let cost = crate::estimate::estimate(spec)?;
    let sim = &spec.simulation;
    let period = sim.sample_period_s();
    let samples = cost.samples;
    let steps = sim.steps_per_sample();
    let decimation = u64::from(sim.samples_per_trace_row().max(1));
    let mut it = integrator_for(spec);
    let mut jitter = SamplingJitter::new(sim.sampling_jitter_s, period, NoiseSeed(sim.seed))
        .map_err(|e| SimError::Invalid {
            field: format!("simulation.{}", e.field),
            value: e.value.to_string(),
            allowed: e.allowed,
        })?;
    let jittered = sim.sampling_jitter_s > 0.0;
    let grid = StepGrid {
        rate_hz: sim.control_rate_hz,
        step_s: sim.step_s,
        steps,
    };
    // A command computed at a jittered sample whose instant t_k + d lies beyond
    // the next sample's reading (at most one).
    let mut pending: Option<(f64, [f64; 2])> = None;
    // The instant of the next reading (the integrator's clock reaches it to
    // within the event tolerance).
    let mut t_read_next = 0.0;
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
    let closed = spec.closed_loop();
    let position_mode = closed.is_some_and(|c| c.mode == ControlMode::Position);
    let window_s = closed.map_or(0.0, |c| c.specs.precision_window_s);
    let settling_s = closed.map_or(0.0, |c| c.specs.settling_s);
    let mut stats = metrics::SampleStats::new(spec.duration_s - window_s).with_settling(settling_s);
    let mut series = match cost.jitter_samples {
        0 => metrics::PointingSeries::disabled(),
        n => metrics::PointingSeries::try_with_capacity(settling_s, n).ok_or_else(|| {
            SimError::Invalid {
                field: "control.specs.jitter_cutoff_hz".into(),
                value: closed
                    .and_then(|c| c.specs.jitter_cutoff_hz)
                    .unwrap_or(f64::NAN)
                    .to_string(),
                allowed: format!(
                    "a pointing-error series that fits in memory ({n} samples of 2 axes \
                     cannot be allocated): shorten the run or remove the cut-off"
                ),
            }
        })?,
    };
    // Sample instants as k / f_c, not accumulated: t_k is the double nearest
    // k T, so the trace's time column reads 0.01, not 1.0000000000000002e-2.
    let rate_hz = sim.control_rate_hz;
    for k in 0..samples {
        // The controller's clock, k T; the state is read at the true instant.
        let t = k as f64 / rate_hz;
        let t_read = if jittered { t_read_next } else { t };
        let meas = sensing.measure(spec, &it);
        stats.record(t_read, &it, position_mode.then(|| source.setpoint(t)));
        series.record(t_read, &it);
        command = realize_command(spec, source.command(t, &meas));
        if k % decimation == 0 {
            let segment = segment_of(closed, t);
            record(
                &mut trace,
                t_read,
                &it,
                &meas,
                command,
                source.setpoint(t),
                segment,
            );
        }
        if k % PROGRESS_STRIDE == 0 {
            progress(k, samples);
        }
        if jittered {
            // The next reading: jittered, except the end of the run.
            let next = (k + 1) as f64 / rate_hz;
            let t_next = if k + 1 < samples {
                next + jitter.next_offset_s()
            } else {
                next
            };
            if let Some((t_apply, u)) = pending.take() {
                it.hold_command(held);
                grid.advance_to(&mut it, t_apply)?;
                held = u;
            }
            let t_apply = t_read + sim.computation_delay_s;
            it.hold_command(held);
            if t_apply <= t_next {
                it.schedule_command(command, t_apply);
                held = command;
            } else {
                pending = Some((t_apply, command));
            }
            grid.advance_to(&mut it, t_next)?;
            it.finish_command_change();
            t_read_next = t_next;
        } else {
            it.advance_steps_switching([held, command], t + sim.computation_delay_s, t, 1, steps)?;
            held = command;
        }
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
        segment_of(closed, t_end),
    );
    let numerics = it.stats();
    let mut metrics = stats.metrics(&trace, period);
    let mut specs = Vec::new();
    let mut segments = Vec::new();
    let mut pointing_psd = None;
    if let Some(control) = closed {
        if control.segments.is_empty() {
            pointing_psd = metrics::closed_loop(
                &trace,
                &stats,
                &series,
                rate_hz,
                control,
                &mut metrics,
                &mut specs,
            );
        } else {
            // A mission profile: verdicts per segment (one mode's whole-run
            // metrics would judge the slew by the stabilization's spec).
            (segments, specs) = crate::segments::evaluate(&trace, control, spec.duration_s, period);
        }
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
        segments,
        wall_time_s: start.elapsed().as_secs_f64(),
    };
    Ok(RunOutput {
        trace,
        summary,
        pointing_psd,
    })
}

/// The plant's steps of the jittered loop: between two of its instants (the
/// readings, a command's late change) the span is divided into equal steps of
/// about `h`, the nearest whole number of them (module docs); between two
/// instants on the step grid `k T + j h` (jitter vanishing in rounding), the
/// grid's own steps, so that such a run is the unjittered one bit for bit.
#[derive(Debug, Clone, Copy)]
struct StepGrid {
    rate_hz: f64,
    step_s: f64,
    steps: u32,
}

impl StepGrid {
    /// Instants closer than this are one instant, s (the integrator's event
    /// time tolerance).
    const TOL_S: f64 = 1e-12;

    /// Integrates from the integrator's time to `t_end` with its held command
    /// and any scheduled change (taken inside the step that contains it).
    fn advance_to(&self, it: &mut Integrator, t_end: f64) -> Result<(), SimError> {
        let t = it.time_s();
        // Within the tolerance the clock stays where it is.
        if t_end - t <= Self::TOL_S {
            return Ok(());
        }
        if self.on_grid(t) && self.on_grid(t_end) {
            return self.advance_on_grid(it, t_end);
        }
        let span = t_end - t;
        let n = (span / self.step_s).round().max(1.0);
        let mut i = 1.0;
        while i < n {
            it.advance_step_to(t + span * i / n)?;
            i += 1.0;
        }
        it.advance_step_to(t_end)
    }

    /// Whether `t` is an instant of the step grid, to the tolerance.
    fn on_grid(&self, t: f64) -> bool {
        let t_k = (t * self.rate_hz).floor() / self.rate_hz;
        let j = ((t - t_k) / self.step_s).round();
        (t - (t_k + j * self.step_s)).abs() <= Self::TOL_S
            || (t - (t_k + 1.0 / self.rate_hz)).abs() <= Self::TOL_S
    }

    /// [`StepGrid::advance_to`] between grid instants: whole grid steps.
    fn advance_on_grid(&self, it: &mut Integrator, t_end: f64) -> Result<(), SimError> {
        loop {
            let t = it.time_s();
            // Within the tolerance the clock stays where the grid put it.
            if t_end - t <= Self::TOL_S {
                return Ok(());
            }
            // The grid step after t: period k, step j (ends at k T + j h).
            let mut k = (t * self.rate_hz).floor();
            let mut t_k = k / self.rate_hz;
            let mut j = ((t - t_k) / self.step_s).floor() + 1.0;
            if t_k + j * self.step_s - t <= Self::TOL_S {
                j += 1.0;
            }
            if j > f64::from(self.steps) {
                k += 1.0;
                t_k = k / self.rate_hz;
                j = 1.0;
            }
            let j = j as u32;
            if t_k + f64::from(j) * self.step_s <= t_end + Self::TOL_S {
                it.advance_grid_steps(t_k, j, j)?;
            } else {
                it.advance_step_to(t_end)?;
            }
        }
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

/// Appends the current state as one trace row at the sample instant `t_s`
/// (friction from the torque acting then: the current loop's, of the held command).
/// The trace's `segment` value at the controller's time `t_s`: the active
/// mission segment's index, 0 without a mission.
#[inline]
fn segment_of(closed: Option<&crate::setup::ClosedLoopSpec>, t_s: f64) -> f64 {
    closed
        .and_then(|c| c.segment_at(t_s))
        .map_or(0.0, |i| i as f64)
}

fn record(
    trace: &mut Trace,
    t_s: f64,
    it: &Integrator,
    meas: &Measurements,
    command: [f64; 2],
    reference: [f64; 2],
    segment: f64,
) {
    let y = it.state();
    let model = it.model();
    let friction = model.friction_torque_nm(y, it.modes(), it.drive_torque_nm(), it.base_state());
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
        segment,
    ]);
}
