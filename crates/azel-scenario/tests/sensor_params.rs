//! The sensor and actuator error parameters through the scenario loader: every
//! gyro grade loads from a scenario file and keeps the existing defaults
//! elsewhere; an explicit field overrides the preset; bad values and an unknown
//! grade are input errors naming the file, line, field, value and what is
//! allowed (the grade with the nearest valid name offered).

use azel_plant::sensors::{GyroErrorSpec, GyroGrade, RateSource};
use azel_scenario::load_str;

const HEAD: &str = "name = \"t\"\nduration_s = 1.0\n";

#[test]
fn every_grade_loads_from_a_scenario() {
    for grade in GyroGrade::ALL {
        let text = format!("{HEAD}[sensors.gyro]\ngrade = \"{}\"\n", grade.name());
        let s = load_str(&text, "user.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.sensors.gyro.grade, grade);
        assert_eq!(s.sensors.gyro.error_spec(), grade.preset());
        // eq. (4)'s defaults are untouched.
        assert_eq!(s.sensors.gyro.natural_frequency_hz, 30.0);
        // The resolved scenario round-trips through TOML.
        let again = load_str(&s.to_toml().unwrap(), "resolved").unwrap();
        assert_eq!(again.sensors, s.sensors);
    }
}

#[test]
fn overrides_and_new_tables_load() {
    let text = format!(
        "{HEAD}[sensors]\nrate_source = \"encoder-difference\"\nencoder_rate_filter_hz = 80.0\n\
         [sensors.gyro]\ngrade = \"tactical-mems\"\nbias_instability_deg_per_hr = 1.0\n\
         [sensors.tachometer]\nnoise_density_rad_s_per_rt_hz = 1e-4\n\
         [sensors.encoder]\ncounts_per_rev = 65536\nlines_per_rev = 2048\ninterpolation_error_rad = 1e-6\n\
         [plant.azimuth.actuator]\ncommand_bits = 12\n"
    );
    let s = load_str(&text, "user.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        s.sensors.gyro.error_spec(),
        GyroErrorSpec {
            bias_instability_deg_per_hr: 1.0,
            ..GyroGrade::TacticalMems.preset()
        }
    );
    assert_eq!(s.sensors.rate_source, RateSource::EncoderDifference);
    assert_eq!(s.sensors.encoder_rate_filter_hz_at(1000.0), 80.0);
    assert_eq!(s.plant.azimuth.actuator.command_bits, 12);
    assert_eq!(s.plant.elevation.actuator, Default::default());
}

fn error(body: &str) -> String {
    match load_str(&format!("{HEAD}{body}"), "user.toml") {
        Ok(s) => panic!("accepted: {s:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn an_unknown_grade_offers_the_nearest_name() {
    let e = error("[sensors.gyro]\ngrade = \"tactical-mem\"\n");
    assert!(e.starts_with("user.toml:4:"), "{e}");
    assert!(e.contains("sensors.gyro.grade"), "{e}");
    assert!(e.contains("did you mean `tactical-mems`?"), "{e}");
    assert!(e.contains("consumer-mems"), "{e}");
}

#[test]
fn bad_values_name_the_line_field_and_range() {
    let e = error("[sensors.gyro]\nangle_random_walk_deg_per_rt_hr = -0.1\n");
    assert!(e.starts_with("user.toml:4:"), "{e}");
    assert!(
        e.contains("sensors.gyro.angle_random_walk_deg_per_rt_hr"),
        "{e}"
    );
    assert!(e.contains(">= 0"), "{e}");
    let e = error("[sensors.gyro]\nbias_correlation_time_s = 0.0\n");
    assert!(e.contains("sensors.gyro.bias_correlation_time_s"), "{e}");
    let e = error("[sensors.gyro]\nresolution_rad_s = 0.1\nrange_rad_s = 0.01\n");
    assert!(e.contains("sensors.gyro.resolution_rad_s"), "{e}");
    assert!(e.contains("range_rad_s = 0.01"), "{e}");
    let e = error("[plant.elevation.actuator]\ncommand_bits = 40\n");
    assert!(e.contains("plant.elevation.actuator.command_bits"), "{e}");
}

/// The jitter's bound (3 standard deviations) must stay within half the sample
/// period, so the samples keep their order; a current loop needs a positive
/// bandwidth. Both are simulated, so valid values load.
#[test]
fn jitter_and_current_loop_are_checked_and_accepted() {
    let e = error("[simulation]\nsampling_jitter_s = 2e-4\n");
    assert!(e.starts_with("user.toml:4:"), "{e}");
    assert!(e.contains("simulation.sampling_jitter_s"), "{e}");
    assert!(e.contains("half the sample period"), "{e}");
    let e = error("[plant.elevation.actuator]\ncurrent_loop_bandwidth_hz = 0.0\n");
    assert!(e.starts_with("user.toml:4:"), "{e}");
    assert!(
        e.contains("plant.elevation.actuator.current_loop_bandwidth_hz"),
        "{e}"
    );
    let s = load_str(
        &format!(
            "{HEAD}[simulation]\nsampling_jitter_s = 1e-5\n\
             [plant.elevation.actuator]\ncurrent_loop_bandwidth_hz = 500.0\n"
        ),
        "u.toml",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.simulation.sampling_jitter_s, 1e-5);
    assert_eq!(
        s.plant.elevation.actuator.current_loop_bandwidth_hz,
        Some(500.0)
    );
}

#[test]
fn seeds_and_rms_specs_are_checked() {
    let s = load_str(
        &format!("{HEAD}[simulation]\nseed = 9223372036854775807\n"),
        "u.toml",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.simulation.seed, i64::MAX as u64);
    assert_eq!(
        load_str(HEAD, "u.toml").unwrap().simulation.seed,
        azel_sim::setup::DEFAULT_SEED
    );
    let e = error("[simulation]\nseed = -1\n");
    assert!(e.contains("simulation.seed"), "{e}");
    let e = error(
        "[control]\nmode = \"inertial\"\n[control.specs]\ninertial_pointing_rms_mrad = 0.0\n",
    );
    assert!(
        e.contains("control.specs.inertial_pointing_rms_mrad"),
        "{e}"
    );
    let e = error("[control]\nmode = \"inertial\"\n[control.specs]\nsettling_s = 1.0\n");
    assert!(e.contains("control.specs.settling_s"), "{e}");
    let e =
        error("[sensors]\nrate_source = \"encoder-difference\"\nencoder_rate_filter_hz = 600.0\n");
    assert!(e.contains("sensors.encoder_rate_filter_hz"), "{e}");
}

/// The bad inputs, each located at its line with the field, the value
/// and the allowed range: every noise density negative, a correlation time
/// `<= 0`, a resolution above the range (checked for the gyro after a grade's
/// preset too), a tachometer noise density negative.
#[test]
fn every_bad_sensor_input_names_line_field_and_allowed_range() {
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "user.toml:4:35:",
            "[sensors.gyro]\nangle_random_walk_deg_per_rt_hr = -0.1\n",
            "sensors.gyro.angle_random_walk_deg_per_rt_hr = -0.1",
            ">= 0",
        ),
        (
            "user.toml:4:31:",
            "[sensors.gyro]\nbias_instability_deg_per_hr = -1\n",
            "sensors.gyro.bias_instability_deg_per_hr = -1",
            ">= 0",
        ),
        (
            "user.toml:4:41:",
            "[sensors.gyro]\nrate_random_walk_deg_per_hr_per_rt_hr = -2\n",
            "sensors.gyro.rate_random_walk_deg_per_hr_per_rt_hr = -2",
            ">= 0",
        ),
        (
            "user.toml:5:33:",
            "[sensors.tachometer]\nscale_factor = 1.0\nnoise_density_rad_s_per_rt_hz = -1e-4\n",
            "sensors.tachometer.noise_density_rad_s_per_rt_hz = -1e-4",
            ">= 0",
        ),
        (
            "user.toml:4:27:",
            "[sensors.gyro]\nbias_correlation_time_s = 0.0\n",
            "sensors.gyro.bias_correlation_time_s = 0",
            "> 0",
        ),
        (
            "user.toml:4:27:",
            "[sensors.gyro]\nbias_correlation_time_s = -5.0\n",
            "sensors.gyro.bias_correlation_time_s = -5",
            "> 0",
        ),
        (
            "user.toml:4:20:",
            "[sensors.gyro]\nresolution_rad_s = 0.1\nrange_rad_s = 0.01\n",
            "sensors.gyro.resolution_rad_s = 0.1",
            "range_rad_s = 0.01",
        ),
        // The grade's resolution (1/131 deg/s) above an explicit range: located
        // at the table that takes the preset.
        (
            "user.toml:3:",
            "[sensors.gyro]\ngrade = \"consumer-mems\"\nrange_rad_s = 1e-4\n",
            "sensors.gyro.resolution_rad_s = 0.000133",
            "range_rad_s = 0.0001",
        ),
    ];
    for (at, body, field, allowed) in cases {
        let e = error(body);
        assert!(e.starts_with(at), "{at}: {e}");
        assert!(e.contains(field), "{field}: {e}");
        assert!(e.contains(allowed), "{allowed}: {e}");
    }
}
