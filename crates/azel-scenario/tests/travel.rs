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

/// With the travel limit, `control` keeps the elevation short of the end stop
/// (0.5 rad) and settles it within `tol` of the band edge; without it the
/// same command drives the axis into the stop.
fn held_at_the_band(control: &str, tol: f64) {
    let q = elevation(&scenario(control, true));
    let peak = q.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        peak < 0.5,
        "the end stop (0.5 rad) is not reached: peak {peak}"
    );
    let last = *q.last().unwrap();
    assert!(
        (last - HI).abs() < tol,
        "settles at the band edge {HI}: {last}"
    );
    let free = elevation(&scenario(control, false));
    let peak = free.iter().copied().fold(f64::MIN, f64::max);
    assert!(peak > 0.5, "unlimited, the axis reaches the stop: {peak}");
}

#[test]
fn a_position_command_past_the_travel_stops_at_the_soft_band() {
    held_at_the_band(POSITION, 2e-3);
}

#[test]
fn an_inertial_rate_past_the_travel_is_held_at_the_soft_band() {
    held_at_the_band(INERTIAL, 5e-3);
}
