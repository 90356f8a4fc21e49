//! Replaying a recorded base motion reproduces the motion it samples, and every bad
//! log or PSD table is reported at its place.
//!
//! Law: the gimbal responds to the base only through the body rates projected on
//! its axes (NOTES.md). A log that samples a smooth motion finely enough gives,
//! through its interpolation, the same rates to within the interpolation error
//! (linear: `h^2/8 max|r''|`; for eq. (15) at 100 Hz, `1.25e-5 * 0.00664 * 0.08^2
//! = 5e-10` rad/s, a relative 1e-7), so the closed loop, and its inertial pointing
//! error, must be the built-in eq. (15) run's. The log here is written from the
//! closed form of eq. (15), independently of the built-in motion's code.

use std::path::Path;

use azel_scenario::{builtin, load_file, simulate};

fn pointing_mrad(s: &azel_scenario::Scenario) -> [f64; 2] {
    let out = simulate(s).expect("runs");
    ["azimuth", "elevation"].map(|a| out.summary.metrics[a]["max_inertial_position_mrad"])
}

/// fig10-inertial-static with its base motion table replaced by `base_motion`.
fn fig10_with(base_motion: &str) -> String {
    let text = builtin("fig10-inertial-static").expect("built in").text;
    let a = text.find("[base_motion]").expect("has a base motion");
    let b = a + text[a..].find("\n\n").expect("table ends");
    format!("{}{}{}", &text[..a], base_motion, &text[b..])
        .replace("name = \"fig10-inertial-static\"", "name = \"replay\"")
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("writes");
    p
}

/// Eq. (15) sampled at 100 Hz over `[0, 160]` s: rates, or the attitude angles.
fn eq15_csv(angles: bool) -> String {
    let mut s = if angles {
        String::from("t_s,roll_rad,pitch_rad,yaw_rad\n")
    } else {
        String::from("t_s,roll_rate_rad_s,pitch_rate_rad_s,yaw_rate_rad_s\n")
    };
    for k in 0..=16_000 {
        let t = k as f64 / 100.0;
        let phase = 0.08 * t - std::f64::consts::FRAC_PI_2;
        let v = if angles {
            0.083 * phase.sin()
        } else {
            0.083 * 0.08 * phase.cos()
        };
        s += &format!("{t},{v:e},{v:e},{v:e}\n");
    }
    s
}

#[test]
fn replay_of_eq15_at_100_hz_gives_the_eq15_pointing_error() {
    let reference = pointing_mrad(&builtin("fig10-inertial-static").unwrap().load().unwrap());
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "rates.csv", &eq15_csv(false));
    write(dir.path(), "angles.csv", &eq15_csv(true));
    for (file, what) in [
        ("rates.csv", "rate log, linear"),
        ("angles.csv", "attitude log"),
    ] {
        let toml = fig10_with(&format!(
            "[base_motion]\nkind = \"csv\"\nfile = \"{file}\"\n"
        ));
        let s = load_file(write(dir.path(), "replay.toml", &toml)).expect("loads");
        let got = pointing_mrad(&s);
        for i in 0..2 {
            eprintln!(
                "{what}: axis {i}: {:.6} mrad vs eq. (15) {:.6} mrad",
                got[i], reference[i]
            );
            azel_testing::assert_rel(
                &format!("{what}: axis {i} pointing, mrad"),
                got[i],
                reference[i],
                0.01,
            );
        }
    }
    // The shipped 10 Hz log with cubic interpolation, as built in.
    let shipped = pointing_mrad(&builtin("replay-eq15-csv").unwrap().load().unwrap());
    for i in 0..2 {
        azel_testing::assert_rel(
            &format!("replay-eq15-csv axis {i}, mrad"),
            shipped[i],
            reference[i],
            0.01,
        );
    }
}

/// Loads `toml` (written beside `csv` as `log.csv`) and returns the error text.
fn error_of(toml: &str, csv: Option<&str>) -> String {
    let dir = tempfile::tempdir().unwrap();
    if let Some(c) = csv {
        write(dir.path(), "log.csv", c);
    }
    let p = write(dir.path(), "s.toml", toml);
    let e = load_file(&p).expect_err("refused").to_string();
    // Paths in the message are the temporary folder's: show them relative.
    e.replace(&format!("{}/", dir.path().display()), "")
}

const HEAD: &str = "name = \"bad\"\nduration_s = 1.0\n";

fn csv_scenario(extra: &str) -> String {
    format!("{HEAD}[base_motion]\nkind = \"csv\"\nfile = \"log.csv\"\n{extra}")
}

#[test]
fn each_log_problem_is_located_in_the_log() {
    let cases: [(&str, &str); 7] = [
        // Unknown column, with the nearest standard name.
        (
            "t_s,rol_rate_rad_s\n0,0\n1,0\n",
            "log.csv:1:5: rol_rate_rad_s: unknown column",
        ),
        (
            "t_s,roll_rad\n0,0\n0.5,NaN\n1,0\n",
            "log.csv:3:5: roll_rad = NaN: not finite",
        ),
        (
            "t_s,roll_rad\n0,0\n0.5,0\n0.5,0\n1,0\n",
            "log.csv:4:1: t_s = 0.5: time not after",
        ),
        (
            "t_s,roll_rad\n0,0\n0.6,0\n0.5,0\n1,0\n",
            "log.csv:4:1: t_s = 0.5: time not after",
        ),
        (
            "t_s,roll_rad\n0,0\n0.1,0\n0.2,0\n0.3,0\n2,0\n",
            "log.csv:6:1: t_s: a gap of 1.7 s",
        ),
        (
            "t_s,roll_rad\n0,0\n0.5,0,3\n1,0\n",
            "log.csv:3:7: row = 3: 3 fields",
        ),
        (
            "t_s,roll_rad\n0,0\n0.5,x\n",
            "log.csv:3:5: roll_rad = x: not a number",
        ),
    ];
    for (csv, want) in cases {
        let e = error_of(&csv_scenario(""), Some(csv));
        assert!(e.starts_with(want), "want {want:?}, got:\n{e}");
    }
    let e = error_of(&csv_scenario(""), Some("t_s,rol_rate_rad_s\n0,0\n1,0\n"));
    assert!(e.contains("did you mean `roll_rate_rad_s`?"), "{e}");
    assert!(e.contains("1 | t_s,rol_rate_rad_s"), "snippet: {e}");
}

#[test]
fn each_scenario_side_problem_is_located_in_the_scenario() {
    // A log shorter than the run: at the file field, with both spans.
    let e = error_of(&csv_scenario(""), Some("t_s,roll_rad\n0,0\n0.5,0\n"));
    assert!(
        e.starts_with("s.toml:5:8: base_motion.file = \"log.csv\""),
        "{e}"
    );
    assert!(e.contains("covers 0.5 s"), "{e}");
    // A missing file.
    let e = error_of(&csv_scenario(""), None);
    assert!(e.starts_with("s.toml:5:8: base_motion.file"), "{e}");
    assert!(e.contains("readable CSV file"), "{e}");
    // An unknown standard name in the columns table.
    let e = error_of(
        &csv_scenario("columns = { rol_rad = \"phi\" }\n"),
        Some("t_s,phi\n0,0\n1,0\n"),
    );
    assert!(
        e.starts_with("s.toml:6:13: base_motion.columns.rol_rad"),
        "{e}"
    );
    assert!(e.contains("did you mean `roll_rad`?"), "{e}");
}

#[test]
fn each_psd_table_problem_is_located() {
    let psd = |table: &str| {
        error_of(
            &format!("{HEAD}[base_motion]\nkind = \"psd\"\nroll_rate_psd = {table}\n"),
            None,
        )
    };
    let e = psd("[[1.0, 1e-4], [0.5, 1e-4]]");
    assert!(
        e.starts_with("s.toml:5:32: base_motion.roll_rate_psd[1][0] = 0.5"),
        "{e}"
    );
    assert!(e.contains("strictly increasing"), "{e}");
    let e = psd("[[1.0, 1e-4], [2.0, -1e-4]]");
    assert!(
        e.starts_with("s.toml:5:37: base_motion.roll_rate_psd[1][1] = -1e-4"),
        "{e}"
    );
    let e = psd("[[1.0, 1e-4]]");
    assert!(
        e.starts_with("s.toml:5:17: base_motion.roll_rate_psd = [[1.0, 1e-4]]"),
        "{e}"
    );
    assert!(e.contains("2 to 256"), "{e}");
    let e = error_of(&format!("{HEAD}[base_motion]\nkind = \"psd\"\n"), None);
    assert!(e.contains("at least one of roll_rate_psd"), "{e}");
    let e = error_of(
        &format!(
            "{HEAD}[base_motion]\nkind = \"psd\"\nrol_rate_psd = [[1.0, 1e-4], [2.0, 1e-4]]\n"
        ),
        None,
    );
    assert!(e.contains("did you mean `roll_rate_psd`?"), "{e}");
}
