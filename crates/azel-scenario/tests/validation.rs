//! One regression test per class of input that used to be checked late or not at
//! all (issue 10): each is refused at load, with the file, line and column, the
//! field path, the value as written and what is allowed.

use azel_scenario::{InputError, InputErrorKind, load_str};

const HEAD: &str = "name = \"t\"\nduration_s = 1.0\n";

/// Loads `HEAD + body`, expects a refusal at `field` on `line` and returns it.
fn refused(body: &str, field: &str, line: usize) -> InputError {
    let text = format!("{HEAD}{body}");
    let e = match load_str(&text, "user.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    };
    let msg = e.to_string();
    let i = e.input().expect("an input error").clone();
    assert_eq!(i.field, field, "{msg}");
    let loc = i.location.expect("a location");
    assert_eq!(loc.line, line, "{msg}");
    assert!(
        msg.starts_with(&format!("user.toml:{line}:{}: {field}", loc.column)),
        "{msg}"
    );
    assert!(!i.allowed.is_empty(), "{msg}");
    i
}

#[test]
fn position_table_unsorted() {
    let e = refused(
        "[control.position.azimuth]\nkind = \"table\"\npoints = [[0.0, 0.0], [1.0, 0.1], [0.5, 0.2]]\n",
        "control.position.azimuth.points[2][0]",
        5,
    );
    assert!(e.allowed.contains("strictly increasing"), "{e}");
}

#[test]
fn position_table_empty() {
    let e = refused(
        "[control.position.elevation]\nkind = \"table\"\npoints = []\n",
        "control.position.elevation.points",
        5,
    );
    assert_eq!(e.value.as_deref(), Some("[]"));
}

#[test]
fn step_time_negative() {
    let e = refused(
        "[control.position.azimuth]\nkind = \"step\"\ninitial_rad = 0.0\nfinal_rad = 0.1\ntime_s = -1\n",
        "control.position.azimuth.time_s",
        7,
    );
    assert_eq!(e.value.as_deref(), Some("-1"));
    assert!(e.allowed.contains("[0, "), "{e}");
}

#[test]
fn rate_table_not_finite_or_beyond_the_divergence_limit() {
    refused(
        "[control]\nmode = \"inertial\"\n[control.inertial.azimuth]\nkind = \"table\"\npoints = [[0.0, 0.0], [1.0, 5000.0]]\n",
        "control.inertial.azimuth.points[1][1]",
        7,
    );
}

#[test]
fn spec_limit_negative() {
    let e = refused(
        "[control.specs]\nposition_precision_mrad = -1\n",
        "control.specs.position_precision_mrad",
        4,
    );
    assert_eq!(e.kind, InputErrorKind::OutOfRange);
    assert!(e.allowed.contains("> 0"), "{e}");
}

/// A limit of 1e308 mrad used to hang the figures' axis code; a spec limit is an
/// angle, bounded like every angle of a scenario.
#[test]
fn spec_limit_beyond_any_angle() {
    let e = refused(
        "[control.specs]\ninertial_pointing_mrad = 1e308\n",
        "control.specs.inertial_pointing_mrad",
        4,
    );
    assert!(e.allowed.contains("100000"), "{e}");
}

#[test]
fn open_loop_and_control_together() {
    let e = refused(
        "[open_loop.azimuth]\nkind = \"constant\"\nvolts = 1.0\n[control]\nmode = \"position\"\n",
        "open_loop",
        3,
    );
    assert!(e.allowed.contains("not both"), "{e}");
}

#[test]
fn hysteresis_negative() {
    let e = refused(
        "[control.targets.position]\nhysteresis = -0.25\n",
        "control.targets.position.hysteresis",
        4,
    );
    assert_eq!(e.value.as_deref(), Some("-0.25"));
    refused(
        "[control.targets.outer]\nthreshold_hysteresis_rad_s = -0.01\n",
        "control.targets.outer.threshold_hysteresis_rad_s",
        4,
    );
}

#[test]
fn design_targets_out_of_range_are_located() {
    let e = refused(
        "[control.targets.outer]\nphase_margin_deg = 95\n",
        "control.targets.outer.phase_margin_deg",
        4,
    );
    assert!(e.allowed.contains("(0, 90)"), "{e}");
}

#[test]
fn initial_angle_huge() {
    let e = refused("[initial]\npsi_rad = 1e308\n", "initial.psi_rad", 4);
    assert!(e.allowed.contains("100 rad"), "{e}");
    refused(
        "[initial]\ntheta_dot_rad_s = 2e6\n",
        "initial.theta_dot_rad_s",
        4,
    );
}

#[test]
fn command_voltage_huge() {
    refused(
        "[open_loop.azimuth]\nkind = \"constant\"\nvolts = 1e308\n",
        "open_loop.azimuth.volts",
        5,
    );
}

#[test]
fn misspelt_key_under_control() {
    let e = refused("[control]\nmdoe = \"inertial\"\n", "control.mdoe", 4);
    assert_eq!(e.kind, InputErrorKind::UnknownField);
    assert_eq!(e.suggestion.as_deref(), Some("mode"));
    assert!(e.to_string().contains("did you mean `mode`"), "{e}");
}

#[test]
fn type_error_names_the_field() {
    let e = refused(
        "[simulation]\ncontrol_rate_hz = \"fast\"\n",
        "simulation.control_rate_hz",
        4,
    );
    assert_eq!(e.kind, InputErrorKind::WrongType);
    assert!(e.to_string().contains("expected a number"), "{e}");
}

#[test]
fn missing_top_level_field_is_located_at_the_start() {
    let e = match load_str("duration_s = 1.0\n", "user.toml") {
        Err(e) => e.input().expect("an input error").clone(),
        Ok(_) => panic!("accepted"),
    };
    assert_eq!(e.kind, InputErrorKind::MissingField);
    assert_eq!(e.location.map(|l| l.line), Some(1));
}

/// The explicit gains of `fig8-position-steps` as designed, in a scenario file,
/// with one gain changed by `edit`.
fn explicit(edit: impl FnOnce(&mut toml::Table)) -> String {
    let s = azel_scenario::builtin("fig8-position-steps")
        .unwrap()
        .load()
        .unwrap();
    let r = azel_scenario::resolve(&s).unwrap();
    let mut e = s.clone();
    let c = e.control.as_mut().unwrap();
    c.design = azel_scenario::DesignChoice::Explicit;
    c.gains = r.config().copied();
    let mut t: toml::Table = toml::from_str(&e.to_toml().unwrap()).unwrap();
    edit(&mut t);
    toml::to_string(&t).unwrap()
}

#[test]
fn explicit_gains_checked_at_load() {
    // As designed, the explicit gains load.
    load_str(&explicit(|_| {}), "gains.toml").unwrap();
    let text = explicit(|t| {
        let p = t["control"]["gains"]["position"].as_array_mut().unwrap()[1]
            .as_table_mut()
            .unwrap();
        p.insert("hysteresis".into(), toml::Value::Float(-0.5));
    });
    let e = match load_str(&text, "gains.toml") {
        Err(e) => e.input().unwrap().clone(),
        Ok(_) => panic!("accepted a negative hysteresis"),
    };
    assert_eq!(e.field, "control.gains.position[1].hysteresis", "{e}");
    assert_eq!(e.value.as_deref(), Some("-0.5"), "{e}");
    let line = text
        .lines()
        .position(|l| l.contains("hysteresis = -0.5"))
        .unwrap()
        + 1;
    assert_eq!(e.location.map(|l| l.line), Some(line), "{e}");
}

#[test]
fn gains_with_the_paper_design_are_refused() {
    let text = explicit(|t| {
        t["control"]
            .as_table_mut()
            .unwrap()
            .insert("design".into(), toml::Value::String("paper".into()));
    });
    let e = load_str(&text, "gains.toml").unwrap_err();
    assert_eq!(e.input().unwrap().field, "control.gains", "{e}");
}

#[test]
fn notch_above_nyquist_is_refused() {
    let e = refused(
        "[control]\nmode = \"inertial\"\n[[control.filters.elevation.command]]\nkind = \"notch\"\ncentre_hz = 600.0\ndepth_db = 20.0\nwidth_hz = 30.0\n",
        "control.filters.elevation.command[0].centre_hz",
        7,
    );
    assert_eq!(e.value.as_deref(), Some("600.0"));
    assert!(e.allowed.contains("Nyquist"), "{e}");
}

#[test]
fn misspelt_filter_field_is_refused() {
    let text = format!(
        "{HEAD}[control]\n[[control.filters.azimuth.gyro]]\nkind = \"low-pass\"\ncutof_hz = 50.0\ndamping = 0.7\n"
    );
    let e = load_str(&text, "user.toml").unwrap_err().to_string();
    assert!(e.contains("cutof_hz"), "{e}");
}

#[test]
fn overdamped_structural_mode_is_refused() {
    let e = refused(
        "[plant.elevation.resonance]\nmotor_inertia_kg_m2 = 4.0\nstiffness_nm_per_rad = 2.0e6\ndamping_nm_s_per_rad = 1.0e5\n",
        "plant.elevation.resonance.damping_nm_s_per_rad",
        6,
    );
    assert!(e.allowed.contains("0.9"), "{e}");
}
