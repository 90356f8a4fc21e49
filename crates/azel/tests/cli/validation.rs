//! Bad input refused at load, as the command line reports it (issue 10): exit 2,
//! never 1 (a failed spec) or 0, with `file:line:col`, the field and the nearest
//! valid name; one test per class.

use super::Dir;

const HEAD: &str = "name = \"t\"\nduration_s = 0.05\n";

#[test]
fn spec_limit_negative_is_bad_input_not_a_failed_spec() {
    let d = Dir::new();
    d.write(
        "s.toml",
        &format!("{HEAD}[control.specs]\nposition_precision_mrad = -1\n"),
    );
    d.azel(&["run", "s.toml", "--check"])
        .code(2)
        .stderr_has("s.toml:4:27: control.specs.position_precision_mrad = -1");
}

#[test]
fn open_loop_and_control_together_exit_2() {
    let d = Dir::new();
    d.write(
        "s.toml",
        &format!("{HEAD}[open_loop.azimuth]\nkind = \"constant\"\nvolts = 1.0\n[control]\n"),
    );
    d.azel(&["run", "s.toml"])
        .code(2)
        .stderr_has("s.toml:3:")
        .stderr_has("not both");
}

#[test]
fn step_time_negative_exit_2() {
    let d = Dir::new();
    d.write(
        "s.toml",
        &format!(
            "{HEAD}[control.position.azimuth]\nkind = \"step\"\ninitial_rad = 0\nfinal_rad = 0.1\ntime_s = -1\n"
        ),
    );
    d.azel(&["run", "s.toml"])
        .code(2)
        .stderr_has("s.toml:7:10: control.position.azimuth.time_s = -1");
}

#[test]
fn misspelt_mode_gets_did_you_mean() {
    let d = Dir::new();
    d.write("s.toml", &format!("{HEAD}[control]\nmdoe = \"inertial\"\n"));
    d.azel(&["run", "s.toml"])
        .code(2)
        .stderr_has("s.toml:4:1: control.mdoe")
        .stderr_has("did you mean `mode`?");
}

#[test]
fn unknown_campaign_name_lists_and_suggests_the_builtins() {
    let d = Dir::new();
    let r = d.azel(&["campaign", "paper-robustnes", "--runs", "1"]);
    r.code(2)
        .stderr_has("did you mean `paper-robustness`?")
        .stderr_has("built-ins: paper-robustness");
    assert!(!r.stderr.contains("cannot read"), "{}", r.stderr);
}

#[test]
fn unknown_scenario_name_suggests_a_builtin() {
    let d = Dir::new();
    d.azel(&["run", "fig8-position-step"])
        .code(2)
        .stderr_has("did you mean `fig8-position-steps`?");
}

#[test]
fn campaign_type_error_names_the_field() {
    let d = Dir::new();
    d.write(
        "c.toml",
        "name = \"c\"\nbase = \"fig10-inertial-lugre\"\ncontrollers = [\"cascade\"]\nruns = -5\nseed = 1\n",
    );
    d.azel(&["campaign", "c.toml", "--out", "out"])
        .code(2)
        .stderr_has("c.toml:4:8: runs = -5");
}

#[test]
fn unreachable_design_target_is_located() {
    // In range alone, but the paper's formulas cannot design an inner loop this
    // fast: refused (exit 2) at the targets the user wrote, before any run.
    let d = Dir::new();
    d.write(
        "s.toml",
        &format!(
            "{HEAD}[control]\nmode = \"inertial\"\n[control.targets.inner]\nomega_o_rad_s = 1e5\n"
        ),
    );
    d.azel(&["run", "s.toml", "--out", "o"])
        .code(2)
        .stderr_has("s.toml:5:10: control.targets");
}

/// Issue 11's bad sensor input at the command line: exit 2, the file and line,
/// the field and what is allowed (the nearest grade for a misspelt one).
#[test]
fn bad_sensor_input_exit_2_with_line_and_allowed_range() {
    let d = Dir::new();
    let cases = [
        (
            "[sensors.gyro]\ngrade = \"fgo\"\n",
            "s.toml:4:",
            "did you mean `fog`?",
        ),
        (
            "[sensors.gyro]\nangle_random_walk_deg_per_rt_hr = -0.1\n",
            "s.toml:4:35: sensors.gyro.angle_random_walk_deg_per_rt_hr = -0.1",
            ">= 0",
        ),
        (
            "[sensors.gyro]\nbias_correlation_time_s = 0\n",
            "s.toml:4:27: sensors.gyro.bias_correlation_time_s = 0",
            "> 0",
        ),
        (
            "[sensors.gyro]\nresolution_rad_s = 0.1\nrange_rad_s = 0.01\n",
            "s.toml:4:20: sensors.gyro.resolution_rad_s = 0.1",
            "range_rad_s = 0.01",
        ),
    ];
    for (body, at, allowed) in cases {
        d.write("s.toml", &format!("{HEAD}{body}"));
        d.azel(&["run", "s.toml", "--check"])
            .code(2)
            .stderr_has(at)
            .stderr_has(allowed);
    }
}
