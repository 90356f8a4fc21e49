//! The other linear noise sources through the linear cascade (friction off, one
//! linear outer PI, no travel limits): tachometer noise, command quantization,
//! encoder quantization through the encoder-difference rate estimator, gyro
//! quantization. Each must match the prediction of the design's sampled loop with
//! the error at its own entry (`azel_design::noise::cascade_noise_path`) within
//! 5 %, the standard.
//!
//! - **Tachometer noise** `D sqrt(f_s) n_k` on the inner loop's rate reading: the
//!   outer PI integrates the gyro, i.e. holds the angle, so the angle is
//!   stationary and one long run's RMS after settling is its expected value
//!   (the covariance recursion `P = A P A^T + sigma^2 B B^T` averaged over the
//!   window, `B` the tachometer's column).
//! - **Quantizers.** A quantizer's error `e_k = Q(x_k) - x_k` is white and uniform
//!   on one step (variance `LSB^2/12`) only while `x` crosses many steps between
//!   samples; at rest it sits on one code. So each quantizer is tested on a
//!   signal kept busy by another noise (the *dither*), by superposition: two runs
//!   with the same seed, the dither alone and the dither with the quantizer. The
//!   loop is linear, so the difference of their traces is exactly the loop's
//!   response to the quantizer's error sequence, whose RMS must match the
//!   prediction with `sigma^2 = LSB^2/12` at the quantizer's entry.
//!   - command (DAC) quantization, dithered by tachometer noise (the command
//!     carries `K_p` times it): the angle is held, one run's RMS;
//!   - encoder quantization with `rate_source = "encoder-difference"` (the
//!     estimator's difference and low-pass in the model), dithered by gyro white
//!     noise that walks the angle across many counts per sample: the angle is held
//!     against the encoder's error, one run's RMS;
//!   - gyro quantization, dithered by the gyro's own white noise: it enters where
//!     the angle random walk does, so the angle walks (no stationary RMS, checked
//!     over seeds for the angle random walk in `gyro_noise_linear.rs`); the
//!     stationary inertial *rate* of the difference is compared with the same
//!     loop's rate output.

use azel_control::{InertialLaw, KiSchedule};
use azel_design::loops::SampledClosedLoop;
use azel_design::noise::{self, GyroErrorInput, NoiseEntry, RateMeasurement};
use azel_plant::FrictionModel;
use azel_plant::sensors::RateSource;
use azel_scenario::{Scenario, builtin, resolve};
use azel_sim::RunSpec;

const SETTLING_S: f64 = 1.0;
const AXES: [&str; 2] = ["azimuth", "elevation"];

/// The linear setup: the LuGre Fig. 10 scenario with friction and base motion
/// off, ideal sensors, the outer PI linear, every sample traced, `rate_source`
/// as given. Returns the scenario, its run and, per axis, `[inner, outer]` gains.
fn linear(duration_s: f64, rate: RateSource) -> (Scenario, RunSpec, [[[f64; 2]; 2]; 2]) {
    let mut s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    s.plant.friction_model = FrictionModel::None;
    s.base_motion = azel_plant::BaseMotion::None;
    s.duration_s = duration_s;
    s.sensors.rate_source = rate;
    s.simulation.trace_rate_hz = s.simulation.control_rate_hz;
    let mut spec = resolve(&s).unwrap().spec;
    let azel_sim::setup::Commands::ClosedLoop(c) = &mut spec.commands else {
        unreachable!()
    };
    c.specs.settling_s = SETTLING_S;
    let InertialLaw::Cascade(g) = &mut c.config.inertial else {
        unreachable!()
    };
    let mut gains = [[[0.0; 2]; 2]; 2];
    for (i, g) in g.iter_mut().enumerate() {
        let (okp, oki) = (g.outer_kp_small, g.outer_ki_large_per_s);
        g.outer_kp_large = okp;
        g.outer_ki_schedule = KiSchedule::from_points(&[(0.0, oki)]).unwrap();
        g.rate_limit_rad_s = 1e6;
        gains[i] = [[g.inner_kp_v_s_per_rad, g.inner_ki_v_per_rad], [okp, oki]];
    }
    (s, spec, gains)
}

/// Per axis, the loop with the error at `entry` (output: the inertial angle).
fn paths(s: &Scenario, gains: &[[[f64; 2]; 2]; 2], entry: NoiseEntry) -> [SampledClosedLoop; 2] {
    let timing = azel_scenario::resolve::timing(s).unwrap();
    let b = [
        s.plant.azimuth.drive.axis_torque_per_volt() / s.plant.inertia.azimuth_kg_m2(0.0),
        s.plant.elevation.drive.axis_torque_per_volt() / s.plant.inertia.iyy2_kg_m2,
    ];
    let rate = match s.sensors.rate_source {
        RateSource::Tachometer => RateMeasurement::Tachometer,
        RateSource::EncoderDifference => RateMeasurement::EncoderDifference {
            cutoff_hz: s
                .sensors
                .encoder_rate_filter_hz_at(s.simulation.control_rate_hz),
        },
    };
    [0, 1].map(|i| {
        let p = noise::cascade_noise_path(
            0.0,
            b[i],
            &s.sensors.gyro,
            gains[i][0],
            gains[i][1],
            timing,
            rate,
            entry,
        )
        .unwrap();
        // The angle appended to the loop is its one pole at z = 1; no pole outside.
        assert!(
            p.pole_radius() < 1.0 + 1e-9,
            "axis {i}: the linear loop is stable"
        );
        assert!(
            p.b.iter().any(|x| *x != 0.0),
            "axis {i}: the error has a path"
        );
        p
    })
}

/// The settled window's samples `k` (`t_k >= SETTLING_S`, `k < N`).
fn window(s: &Scenario) -> (usize, usize) {
    let f_s = s.simulation.control_rate_hz;
    (
        (SETTLING_S * f_s).ceil() as usize,
        (s.duration_s * f_s).round() as usize,
    )
}

/// The predicted RMS, rad, of `path`'s output under white error of `variance`.
fn predicted_rms(path: &SampledClosedLoop, variance: f64, (start, end): (usize, usize)) -> f64 {
    noise::windowed_mean_square(path, GyroErrorInput::White { variance }, start, end).sqrt()
}

/// The RMS over the window of the difference of one trace column in two runs
/// traced at every sample.
fn rms_difference(
    a: &azel_sim::RunOutput,
    b: &azel_sim::RunOutput,
    column: &str,
    (start, end): (usize, usize),
) -> f64 {
    let (x, y) = (
        a.trace.column(column).unwrap(),
        b.trace.column(column).unwrap(),
    );
    let sum: f64 = (start..end).map(|k| (y[k] - x[k]).powi(2)).sum();
    (sum / (end - start) as f64).sqrt()
}

fn check(what: &str, axis: &str, simulated: f64, predicted: f64) {
    eprintln!(
        "{what}, {axis}: simulated {simulated:.5e}, predicted {predicted:.5e} ({:+.2} %)",
        100.0 * (simulated / predicted - 1.0)
    );
    assert!(
        (simulated / predicted - 1.0).abs() < 0.05,
        "{what}, {axis}: simulated {simulated} vs predicted {predicted}"
    );
}

#[test]
fn tachometer_noise_alone_gives_the_predicted_rms_pointing_error() {
    let density = 2e-3; // rad/s/sqrt(Hz)
    let (mut s, mut spec, gains) = linear(120.0, RateSource::Tachometer);
    s.sensors.tachometer.noise_density_rad_s_per_rt_hz = density;
    spec.sensors.tachometer.noise_density_rad_s_per_rt_hz = density;
    spec.simulation.seed = 11;
    let out = azel_sim::simulate(&spec).unwrap();
    let paths = paths(&s, &gains, NoiseEntry::Tachometer);
    let variance = density * density * s.simulation.control_rate_hz;
    for (i, axis) in AXES.iter().enumerate() {
        let predicted = 1e3 * predicted_rms(&paths[i], variance, window(&s));
        let simulated = out.summary.metrics[*axis]["rms_inertial_position_mrad"];
        check(
            "tachometer noise, RMS pointing mrad",
            axis,
            simulated,
            predicted,
        );
    }
}

#[test]
fn command_quantization_through_the_plant_is_lsb_squared_over_12() {
    let bits = 16;
    let (s, mut spec, gains) = linear(60.0, RateSource::Tachometer);
    // Dither: tachometer noise puts ~100 LSB RMS of K_p n on each command.
    let lsb = |a: &azel_plant::AxisParams| {
        let mut act = a.actuator;
        act.command_bits = bits;
        act.command_lsb_v(a.drive.amplifier_limit_v)
    };
    let lsbs = [lsb(&s.plant.azimuth), lsb(&s.plant.elevation)];
    let kp_min = gains[0][0][0].min(gains[1][0][0]);
    let f_s = s.simulation.control_rate_hz;
    let density = 100.0 * lsbs[0].max(lsbs[1]) / (kp_min * f_s.sqrt());
    spec.sensors.tachometer.noise_density_rad_s_per_rt_hz = density;
    spec.simulation.seed = 12;
    let dither = azel_sim::simulate(&spec).unwrap();
    spec.plant.azimuth.actuator.command_bits = bits;
    spec.plant.elevation.actuator.command_bits = bits;
    let quantized = azel_sim::simulate(&spec).unwrap();
    let paths = paths(&s, &gains, NoiseEntry::Command);
    for (i, axis) in AXES.iter().enumerate() {
        let column = ["az_inertial_angle_rad", "el_inertial_angle_rad"][i];
        let simulated = rms_difference(&dither, &quantized, column, window(&s));
        let predicted = predicted_rms(&paths[i], noise::quantization_variance(lsbs[i]), window(&s));
        check(
            "command quantization, RMS pointing rad",
            axis,
            simulated,
            predicted,
        );
    }
}

#[test]
fn encoder_quantization_through_the_encoder_difference_is_lsb_squared_over_12() {
    let counts_per_rev = 1u64 << 24;
    let (s, mut spec, gains) = linear(60.0, RateSource::EncoderDifference);
    let lsb = std::f64::consts::TAU / counts_per_rev as f64;
    // Dither: gyro white noise of 0.1 deg/sqrt(s) moves the angle by tens of
    // counts per sample, with a sample-to-sample change of many counts.
    spec.sensors.gyro.angle_random_walk_deg_per_rt_hr = Some(6.0);
    spec.simulation.seed = 13;
    let dither = azel_sim::simulate(&spec).unwrap();
    let rates = dither.trace.column("az_rate_rad_s").unwrap();
    let (start, end) = window(&s);
    let moved = (start..end).map(|k| rates[k].abs()).sum::<f64>()
        / ((end - start) as f64 * s.simulation.control_rate_hz);
    assert!(
        moved > 10.0 * lsb,
        "the dither moves the angle {moved:e} rad per sample, LSB {lsb:e}"
    );
    spec.sensors.encoder.counts_per_rev = counts_per_rev;
    let quantized = azel_sim::simulate(&spec).unwrap();
    let paths = paths(&s, &gains, NoiseEntry::Encoder);
    for (i, axis) in AXES.iter().enumerate() {
        let column = ["az_inertial_angle_rad", "el_inertial_angle_rad"][i];
        let simulated = rms_difference(&dither, &quantized, column, window(&s));
        let predicted = predicted_rms(&paths[i], noise::quantization_variance(lsb), window(&s));
        check(
            "encoder quantization, RMS pointing rad",
            axis,
            simulated,
            predicted,
        );
    }
}

#[test]
fn gyro_quantization_is_white_at_the_gyro_reading() {
    let (s, mut spec, gains) = linear(60.0, RateSource::Tachometer);
    let arw_deg_per_rt_hr: f64 = 3.0;
    let sigma = (arw_deg_per_rt_hr.to_radians() / 60.0) * s.simulation.control_rate_hz.sqrt();
    // One LSB a twentieth of the dither's per-sample deviation.
    let lsb = sigma / 20.0;
    spec.sensors.gyro.angle_random_walk_deg_per_rt_hr = Some(arw_deg_per_rt_hr);
    spec.simulation.seed = 14;
    let dither = azel_sim::simulate(&spec).unwrap();
    spec.sensors.gyro.resolution_rad_s = Some(lsb);
    let quantized = azel_sim::simulate(&spec).unwrap();
    let paths = paths(&s, &gains, NoiseEntry::Gyro);
    for (i, axis) in AXES.iter().enumerate() {
        // The same loop, its output the inertial rate (the first state).
        let mut rate = paths[i].clone();
        rate.c.fill(0.0);
        rate.c[0] = 1.0;
        let column = ["az_inertial_rate_rad_s", "el_inertial_rate_rad_s"][i];
        let simulated = rms_difference(&dither, &quantized, column, window(&s));
        let predicted = predicted_rms(&rate, noise::quantization_variance(lsb), window(&s));
        check(
            "gyro quantization, RMS inertial rate rad/s",
            axis,
            simulated,
            predicted,
        );
    }
}
