//! Soft travel limits (`[control.travel.AXIS]`) in the closed loop of a scenario.
//!
//! Law (`azel_control::travel`): in position mode the setpoint is clamped into the
//! soft band `[min + margin, max - margin]`, so a command past the travel settles
//! at the band's edge; in inertial mode an outward rate setpoint is replaced past
//! the band by `-g (q - hi)`, which makes `q = hi` the axis's equilibrium. Either
//! way the axis stays inside the travel and never reaches the end stops at the
//! travel's ends. The same scenario without the limit drives through the stop,
//! so the test can fail.

use azel_scenario::{load_str, simulate};

const STOPS: &str = "[plant.elevation.disturbance.end_stops]\nlower_rad = -0.3\nupper_rad = 0.5\n\
                     stiffness_nm_per_rad = 2e4\ndamping_nm_s_per_rad = 50.0\n";
const TRAVEL: &str =
    "[control.travel.elevation]\nmin_rad = -0.3\nmax_rad = 0.5\nmargin_rad = 0.05\n";
/// The soft band's upper edge, rad.
const HI: f64 = 0.45;

fn scenario(control: &str, travel: bool) -> String {
    format!(
        "name = \"travel\"\nduration_s = 6.0\n[plant]\nfriction_model = \"static\"\n{STOPS}\
         [simulation]\ntrace_rate_hz = 100.0\n[control]\n{control}\n{}",
        if travel { TRAVEL } else { "" }
    )
}

fn elevation(text: &str) -> Vec<f64> {
    let s = load_str(text, "travel.toml").expect("loads");
    let out = simulate(&s).expect("runs");
    out.trace.column("el_rad").expect("column")
}

const POSITION: &str = "mode = \"position\"\n[control.position.elevation]\nkind = \"step\"\n\
                        initial_rad = 0.0\nfinal_rad = 0.8\ntime_s = 0.1\n";
const INERTIAL: &str = "mode = \"inertial\"\n[control.inertial.elevation]\nkind = \"constant\"\n\
                        rate_rad_s = 0.3\n";

#[test]
fn a_position_command_past_the_travel_stops_at_the_soft_band() {
    let q = elevation(&scenario(POSITION, true));
    let peak = q.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        peak < 0.5,
        "the end stop (0.5 rad) is not reached: peak {peak}"
    );
    let last = *q.last().unwrap();
    assert!(
        (last - HI).abs() < 2e-3,
        "settles at the band edge {HI}: {last}"
    );
    // Without the limit the same command drives the axis into the stop.
    let free = elevation(&scenario(POSITION, false));
    let peak = free.iter().copied().fold(f64::MIN, f64::max);
    assert!(peak > 0.5, "unlimited, the axis reaches the stop: {peak}");
}

#[test]
fn an_inertial_rate_past_the_travel_is_held_at_the_soft_band() {
    let q = elevation(&scenario(INERTIAL, true));
    let peak = q.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        peak < 0.5,
        "the end stop (0.5 rad) is not reached: peak {peak}"
    );
    let last = *q.last().unwrap();
    assert!(
        (last - HI).abs() < 5e-3,
        "held at the band edge {HI}: {last}"
    );
    let free = elevation(&scenario(INERTIAL, false));
    let peak = free.iter().copied().fold(f64::MIN, f64::max);
    assert!(peak > 0.5, "unlimited, the axis reaches the stop: {peak}");
}

fn err(body: &str) -> String {
    load_str(&format!("name = \"t\"\nduration_s = 1.0\n{body}"), "t.toml")
        .expect_err("refused")
        .to_string()
}

#[test]
fn bad_travel_limits_are_located() {
    let e = err("[control.travel.elevation]\nmin_rad = 0.5\nmax_rad = 0.6\nmargin_rad = 0.1\n");
    assert!(
        e.starts_with("t.toml:5:11: control.travel.elevation.max_rad = 0.6"),
        "{e}"
    );
    assert!(e.contains("non-empty soft band"), "{e}");
    let e = err("[control.travel.azimuth]\nmin_rad = -1.0\nmax_rad = 1.0\nmargin_rad = -0.1\n");
    assert!(
        e.contains("control.travel.azimuth.margin_rad = -0.1"),
        "{e}"
    );
    let e = err(
        "[control.travel.elevation]\nmin_rad = -1.0\nmax_rad = 1.0\nmargin_rad = 0.1\n\
         return_gain_per_s = 0.0\n",
    );
    assert!(
        e.contains("control.travel.elevation.return_gain_per_s = 0"),
        "{e}"
    );
    // A soft band past the end stops.
    let e = err(&format!(
        "{STOPS}[control.travel.elevation]\nmin_rad = -0.3\nmax_rad = 0.7\nmargin_rad = 0.05\n"
    ));
    assert!(e.contains("control.travel.elevation.max_rad = 0.7"), "{e}");
    assert!(e.contains("inside the end stops"), "{e}");
    let e = err("[control.travel.elevation]\nmin_rad = -1.0\nmax = 1.0\nmargin_rad = 0.1\n");
    assert!(e.contains("max_rad"), "{e}");
}

#[test]
fn travel_limits_round_trip() {
    let s = load_str(&scenario(POSITION, true), "t.toml").unwrap();
    let t = s.control.as_ref().unwrap().travel.elevation.unwrap();
    assert_eq!((t.min_rad, t.max_rad, t.margin_rad), (-0.3, 0.5, 0.05));
    assert_eq!(
        t.return_gain_per_s,
        azel_scenario::control::DEFAULT_RETURN_GAIN_PER_S
    );
    let again = load_str(&s.to_toml().unwrap(), "again.toml").unwrap();
    assert_eq!(again, s);
}
