//! White gyro noise through the linear cascade: friction off, no base motion,
//! one linear outer PI, white rate noise `n_k` of variance `sigma^2 = D^2 f_s`
//! (`D` the angle random walk in rad/sqrt(s): the definition of a white density
//! sampled at `f_s`) added to each sampled gyro reading.
//!
//! The controller sees `r - (g + n) = (r - n) - g`: the noise enters the
//! design's sampled closed loop (`azel_design::loops::cascade_on`) exactly where
//! its reference does, with the sign flipped. The loop is linear and time
//! invariant, so the axis rate at the samples is `v_k = -sum_j h_j n_(k-j)` with
//! `h` the loop's response to a unit reference pulse held over one sample, and
//! by Parseval (the discrete form of `integral |T(e^{jwT})|^2 S(w) dw`)
//! `E[v^2] = sigma^2 sum_j h_j^2`. The simulated RMS inertial rate (no base
//! motion: the inertial rate is the axis rate) over a run of many loop time
//! constants must equal it within 5 % (the statistical error of 30 s of samples
//! is about 1 %).
//!
//! The inertial *angle* of a rate loop under white rate noise is a random walk,
//! `E[phi^2] ~ D^2 t`: its variance grows without bound, so it has no stationary
//! RMS. Two predictions hold for it all the same, from the same loop with the
//! angle as a state (`azel_design::noise::cascade_pointing`):
//! - the *jitter*, the RMS above `f_c > 0`, is stationary:
//!   `sqrt(integral_{f_c}^{f_N} |H|^2 2 sigma^2 T df)` is finite (the integrator's
//!   `1/f^2` is cut off at `f_c`), and the Welch-PSD jitter of one long run must
//!   match it within 5 %;
//! - the *expected* mean square over a window `[t_0, t_1)` is the average of
//!   `C P_k C^T` from the covariance recursion `P_(k+1) = A P A^T + sigma^2 B B^T`:
//!   the mean over many seeds of each run's windowed mean square must match it
//!   within 5 % (one run's windowed mean square of a random walk scatters by
//!   about 100 %, so 4000 seeds give about 2 % standard error).

use azel_control::{InertialLaw, KiSchedule};
use azel_design::loops::{self, SampledClosedLoop};
use azel_design::noise::{self, GyroErrorInput};
use azel_plant::FrictionModel;
use azel_scenario::{Scenario, builtin, resolve};
use azel_sim::RunSpec;

/// The linear setup: the LuGre Fig. 10 scenario with friction and base motion
/// off, white gyro noise of `arw_deg_per_rt_hr` only, the outer PI linear. Returns
/// the scenario, its run and, per axis, the inner and outer gains.
fn linear(duration_s: f64, arw_deg_per_rt_hr: f64) -> (Scenario, RunSpec, [[[f64; 2]; 2]; 2]) {
    let mut s = builtin("fig10-inertial-lugre").unwrap().load().unwrap();
    s.plant.friction_model = FrictionModel::None;
    s.base_motion = azel_plant::BaseMotion::None;
    s.duration_s = duration_s;
    s.sensors.gyro.angle_random_walk_deg_per_rt_hr = Some(arw_deg_per_rt_hr);
    let mut spec = resolve(&s).unwrap().spec;
    let azel_sim::setup::Commands::ClosedLoop(c) = &mut spec.commands else {
        unreachable!()
    };
    let InertialLaw::Cascade(g) = &mut c.config.inertial else {
        unreachable!()
    };
    // One linear outer PI per axis: the schedule and both regions at the same gains.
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

/// The per-axis rate-plant gains `b = R K_tau / J` of the scenario.
fn plant_gain(s: &Scenario) -> [f64; 2] {
    [
        s.plant.azimuth.drive.axis_torque_per_volt() / s.plant.inertia.azimuth_kg_m2(0.0),
        s.plant.elevation.drive.axis_torque_per_volt() / s.plant.inertia.iyy2_kg_m2,
    ]
}

/// Per-sample variance of the white gyro noise, (rad/s)^2: `D^2 f_s`.
fn white_variance(s: &Scenario, arw_deg_per_rt_hr: f64) -> f64 {
    let d_rad_per_rt_s = arw_deg_per_rt_hr.to_radians() / 60.0;
    d_rad_per_rt_s.powi(2) * s.simulation.control_rate_hz
}

fn pointing_models(s: &Scenario, gains: &[[[f64; 2]; 2]; 2]) -> [SampledClosedLoop; 2] {
    let timing = azel_scenario::resolve::timing(s).unwrap();
    let b = plant_gain(s);
    [0, 1].map(|i| {
        noise::cascade_pointing(0.0, b[i], &s.sensors.gyro, gains[i][0], gains[i][1], timing)
            .unwrap()
    })
}

#[test]
fn rms_rate_under_white_gyro_noise_is_the_closed_loop_prediction() {
    let arw_deg_per_rt_hr = 0.24;
    let (mut s, mut spec, gains) = linear(30.0, arw_deg_per_rt_hr);
    s.simulation.seed = 5;
    spec.simulation.seed = 5;
    let timing = azel_scenario::resolve::timing(&s).unwrap();
    let out = azel_sim::simulate(&spec).unwrap();
    let sigma = white_variance(&s, arw_deg_per_rt_hr).sqrt();
    let b = plant_gain(&s);
    for (i, axis) in ["azimuth", "elevation"].iter().enumerate() {
        let model = loops::cascade_on(0.0, b[i], &s.sensors.gyro, gains[i][0], gains[i][1], timing)
            .unwrap();
        let step = model.step_response(20_000);
        // The pulse response: a unit step minus the same step one sample later.
        let sum_sq: f64 = (0..step.len())
            .map(|k| step[k] - if k > 0 { step[k - 1] } else { 0.0 })
            .map(|h| h * h)
            .sum();
        assert!(step[step.len() - 1] > 0.999, "the model settles");
        let predicted = sigma * sum_sq.sqrt();
        let simulated = out.summary.metrics[*axis]["rms_inertial_rate_rad_s"];
        eprintln!(
            "{axis}: RMS inertial rate simulated {simulated:.5e} rad/s, predicted {predicted:.5e} rad/s ({:+.2} %)",
            100.0 * (simulated / predicted - 1.0)
        );
        assert!(
            (simulated / predicted - 1.0).abs() < 0.05,
            "{axis}: {simulated} vs {predicted}"
        );
    }
}

#[test]
fn jitter_under_white_gyro_noise_is_the_band_integral() {
    let arw = 0.24;
    let f_c = 10.0;
    let (s, mut spec, gains) = linear(60.0, arw);
    spec.simulation.seed = 7;
    let azel_sim::setup::Commands::ClosedLoop(c) = &mut spec.commands else {
        unreachable!()
    };
    c.specs.settling_s = 1.0;
    c.specs.jitter_cutoff_hz = Some(f_c);
    let out = azel_sim::simulate(&spec).unwrap();
    let models = pointing_models(&s, &gains);
    let input = GyroErrorInput::White {
        variance: white_variance(&s, arw),
    };
    let f_n = 0.5 * s.simulation.control_rate_hz;
    for (i, axis) in ["azimuth", "elevation"].iter().enumerate() {
        let predicted = 1e3 * noise::band_mean_square(&models[i], input, f_c, f_n).sqrt();
        let m = &out.summary.metrics[*axis];
        let simulated = m["jitter_mrad"];
        assert_eq!(m["jitter_cutoff_hz"], f_c);
        eprintln!(
            "{axis}: jitter above {f_c} Hz simulated {simulated:.5e} mrad, predicted \
             {predicted:.5e} mrad ({:+.2} %)",
            100.0 * (simulated / predicted - 1.0)
        );
        assert!(
            (simulated / predicted - 1.0).abs() < 0.05,
            "{axis}: {simulated} vs {predicted}"
        );
        // The PSD is returned with the metric: its band RMS is the metric.
        let psd = &out.pointing_psd.as_ref().expect("psd")[i];
        assert_eq!(1e3 * psd.band_rms(f_c), simulated);
    }
}

#[test]
fn windowed_mean_square_over_seeds_is_the_covariance_recursion() {
    let arw = 0.24;
    let (duration, settling) = (0.5, 0.2);
    let seeds = 4000u64;
    let (s, mut spec, gains) = linear(duration, arw);
    let azel_sim::setup::Commands::ClosedLoop(c) = &mut spec.commands else {
        unreachable!()
    };
    c.specs.settling_s = settling;
    let mut mean_sq = [0.0; 2];
    for seed in 0..seeds {
        spec.simulation.seed = 1000 + seed;
        let out = azel_sim::simulate(&spec).unwrap();
        for (i, axis) in ["azimuth", "elevation"].iter().enumerate() {
            let rms_rad = 1e-3 * out.summary.metrics[*axis]["rms_inertial_position_mrad"];
            mean_sq[i] += rms_rad * rms_rad / seeds as f64;
        }
    }
    let models = pointing_models(&s, &gains);
    let input = GyroErrorInput::White {
        variance: white_variance(&s, arw),
    };
    let f_s = s.simulation.control_rate_hz;
    // The loop's samples k = 0..N-1 with t_k >= settling_s.
    let (start, end) = (
        (settling * f_s).round() as usize,
        (duration * f_s).round() as usize,
    );
    for (i, axis) in ["azimuth", "elevation"].iter().enumerate() {
        let predicted = noise::windowed_mean_square(&models[i], input, start, end);
        eprintln!(
            "{axis}: windowed mean square over {seeds} seeds {:.5e} rad^2, recursion {predicted:.5e} \
             rad^2 ({:+.2} %)",
            mean_sq[i],
            100.0 * (mean_sq[i] / predicted - 1.0)
        );
        assert!(
            (mean_sq[i] / predicted - 1.0).abs() < 0.05,
            "{axis}: {} vs {predicted}",
            mean_sq[i]
        );
    }
}
