//! The disturbance tables of `[plant.AXIS.disturbance]` load, round-trip, and are
//! refused at their place when out of range (including an end stop too stiff for
//! the plant step a file names, `sqrt(k/J) step_s <= 0.5`; the default step
//! shortens for it).

use azel_scenario::load_str;

const HEAD: &str = "name = \"d\"\nduration_s = 1.0\n";

fn err(body: &str) -> String {
    load_str(&format!("{HEAD}{body}"), "d.toml")
        .expect_err("refused")
        .to_string()
}

#[test]
fn disturbances_load_and_round_trip() {
    let text = format!(
        "{HEAD}[plant.elevation.disturbance.imbalance]\nmass_kg = 2.0\noffset_m = [0.05, 0.0, 0.0]\n\
         [plant.elevation.disturbance.cable]\nstiffness_nm_per_rad = 10.0\n\
         [plant.elevation.disturbance.end_stops]\nlower_rad = -0.3\nupper_rad = 1.2\nstiffness_nm_per_rad = 1e6\n\
         [plant.azimuth.disturbance.torque]\namplitude_nm = 3.0\nfrequency_hz = 2.0\n"
    );
    let s = load_str(&text, "d.toml").expect("loads");
    let d = s.plant.elevation.disturbance;
    assert_eq!(d.imbalance.unwrap().offset_m, [0.05, 0.0, 0.0]);
    assert_eq!(d.end_stops.unwrap().upper_rad, 1.2);
    assert_eq!(
        s.plant.azimuth.disturbance.torque.unwrap().amplitude_nm,
        3.0
    );
    let again = load_str(&s.to_toml().unwrap(), "again.toml").unwrap();
    assert_eq!(again, s);
    // A scenario without disturbances writes none.
    let plain = load_str(HEAD, "p.toml").unwrap().to_toml().unwrap();
    assert!(!plain.contains("disturbance"), "{plain}");
}

#[test]
fn bad_disturbances_are_located() {
    let e = err(
        "[plant.elevation.disturbance.imbalance]\nmass_kg = -2.0\noffset_m = [0.05, 0.0, 0.0]\n",
    );
    assert!(
        e.starts_with("d.toml:4:11: plant.elevation.disturbance.imbalance.mass_kg = -2.0"),
        "{e}"
    );
    let e = err(
        "[plant.elevation.disturbance.end_stops]\nlower_rad = 1.0\nupper_rad = 0.5\nstiffness_nm_per_rad = 1e6\n",
    );
    assert!(
        e.starts_with("d.toml:5:13: plant.elevation.disturbance.end_stops.upper_rad = 0.5"),
        "{e}"
    );
    // Too stiff for the step the file names: refused.
    let stiff = "[plant.elevation.disturbance.end_stops]\nlower_rad = -1.0\nupper_rad = 0.5\nstiffness_nm_per_rad = 1e8\n";
    let e = err(&format!("{stiff}[simulation]\nstep_s = 1e-3\n"));
    assert!(
        e.starts_with(
            "d.toml:6:24: plant.elevation.disturbance.end_stops.stiffness_nm_per_rad = 1e8"
        ),
        "{e}"
    );
    assert!(e.contains("resolves the contact"), "{e}");
    // Without a step the default is short enough: the least whole division of
    // the sample with sqrt(k / J) h <= 0.5 (J = I_yy2 = 20 kg m^2: 2236 rad/s,
    // h <= 0.2236 ms, so T/5).
    let s = load_str(&format!("{HEAD}{stiff}"), "d.toml").expect("loads");
    assert_eq!(s.simulation.step_s, 1e-3 / 5.0);
    let e = err("[plant.elevation.disturbance.cabel]\nstiffness_nm_per_rad = 1.0\n");
    assert!(e.contains("did you mean `cable`?"), "{e}");
}

#[test]
fn torque_tables_load_round_trip_and_are_located() {
    let text = format!(
        "{HEAD}[plant.elevation.disturbance.torque_table]\nargument = \"angle\"\n\
         points = [[-0.5, 1.0], [0.5, -1.0]]\n"
    );
    let s = load_str(&text, "d.toml").expect("loads");
    let t = s.plant.elevation.disturbance.torque_table.unwrap();
    assert_eq!(t.points(), &[[-0.5, 1.0], [0.5, -1.0]]);
    assert_eq!(t.argument(), azel_plant::disturbance::TableArgument::Angle);
    let again = load_str(&s.to_toml().unwrap(), "again.toml").unwrap();
    assert_eq!(again, s);
    let e = err("[plant.elevation.disturbance.torque_table]\npoints = [[0.0, 1.0], [0.0, 2.0]]\n");
    assert!(
        e.contains("plant.elevation.disturbance.torque_table.points[1][0] = 0"),
        "{e}"
    );
    assert!(e.contains("strictly increasing"), "{e}");
    let e = err("[plant.elevation.disturbance.torque_table]\npoints = [[0.0, 1.0]]\n");
    assert!(e.contains("torque_table.points"), "{e}");
    assert!(e.contains("at least 2 points"), "{e}");
    let e = err(
        "[plant.azimuth.disturbance.torque_table]\nargument = \"speed\"\npoints = [[0.0, 1.0], [1.0, 2.0]]\n",
    );
    assert!(e.contains("argument"), "{e}");
    let many: Vec<String> = (0..70).map(|i| format!("[{i}.0, 0.0]")).collect();
    let e = err(&format!(
        "[plant.azimuth.disturbance.torque_table]\npoints = [{}]\n",
        many.join(", ")
    ));
    assert!(e.contains("at most 64"), "{e}");
    assert!(e.starts_with("d.toml:"), "{e}");
}
