//! `azel sweep` and mission profiles (`[[control.segments]]`) on the command line:
//! outputs, the model comparison, and bad input (exit 2 naming what is allowed).

use super::Dir;

/// The paper's platform with friction off and the base still: the rate loop is
/// linear, so the measurement must equal the model.
const LINEAR: &str = r#"
name = "linear"
duration_s = 1.0
[plant]
friction_model = "none"
[control]
mode = "inertial"
"#;

/// The same with the paper's static friction.
const STATIC: &str = r#"
name = "static"
duration_s = 1.0
[plant]
friction_model = "static"
[control]
mode = "inertial"
"#;

const QUICK: [&str; 4] = ["--realizations", "2", "--periods", "1"];

#[test]
fn sweep_json_matches_the_model_and_out_writes_marked_files_that_parse() {
    let d = Dir::new();
    d.write("linear.toml", LINEAR);
    let mut args = vec![
        "sweep",
        "linear.toml",
        "--loop",
        "rate",
        "--axis",
        "elevation",
        "--json",
        "--out",
        "sw",
    ];
    args.extend(QUICK);
    let r = d.azel(&args);
    r.code(0);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("JSON on stdout");
    let points = v["points"].as_array().expect("points");
    assert!(points.len() >= 25, "{}", points.len());
    for p in points {
        for k in [
            "frequency_hz",
            "gain_db",
            "phase_deg",
            "coherence",
            "model_gain_db",
            "model_phase_deg",
        ] {
            assert!(p[k].as_f64().is_some_and(f64::is_finite), "{k} in {p}");
        }
        let dg = (p["gain_db"].as_f64().unwrap() - p["model_gain_db"].as_f64().unwrap()).abs();
        let dp = (p["phase_deg"].as_f64().unwrap() - p["model_phase_deg"].as_f64().unwrap()).abs();
        assert!(dg < 1e-6 && dp < 1e-5, "{p}");
        assert!(p["coherence"].as_f64().unwrap() > 1.0 - 1e-9, "{p}");
    }
    assert_eq!(v["low_coherence_points"], 0);
    let dir = d.path().join("sw");
    for f in [
        ".azel-sweep",
        "sweep.json",
        "sweep-rate-elevation.svg",
        "sweep-rate-elevation.png",
        "report.html",
    ] {
        assert!(dir.join(f).is_file(), "{f} written");
    }
    let svg = std::fs::read_to_string(dir.join("sweep-rate-elevation.svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("the SVG parses");
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    roxmltree::Document::parse_with_options(
        &page,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        },
    )
    .expect("the page is well-formed");
    assert!(page.contains("model (design)"), "the model is on the page");
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(file["points"], v["points"]);
    // A second sweep refreshes its own folder; a run folder is another command's.
    d.azel(&args).code(0);
    d.azel(&["run", "linear.toml", "--out", "sw"])
        .code(2)
        .stderr_has("--force");
}

#[test]
fn sweep_with_friction_says_where_the_coherence_is_low() {
    let d = Dir::new();
    d.write("static.toml", STATIC);
    let r = d.azel(&[
        "sweep",
        "static.toml",
        "--loop",
        "rate",
        "--axis",
        "elevation",
        "--amplitude",
        "0.003",
    ]);
    r.code(0);
    assert!(
        r.stdout.contains("note: coherence below 0.95 at"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("  low"),
        "low points are marked: {}",
        r.stdout
    );
}

#[test]
fn sweep_bad_input_exits_2_naming_the_allowed_values() {
    let d = Dir::new();
    d.write("linear.toml", LINEAR);
    d.azel(&[
        "sweep",
        "linear.toml",
        "--loop",
        "speed",
        "--axis",
        "azimuth",
    ])
    .code(2)
    .stderr_has("rate")
    .stderr_has("stabilization")
    .stderr_has("position");
    d.azel(&["sweep", "linear.toml", "--loop", "rate", "--axis", "roll"])
        .code(2)
        .stderr_has("azimuth")
        .stderr_has("elevation");
    d.azel(&[
        "sweep",
        "linear.toml",
        "--loop",
        "rate",
        "--axis",
        "azimuth",
        "--amplitude=-1",
    ])
    .code(2)
    .stderr_has("--amplitude")
    .stderr_has("(0, 10]");
    d.azel(&[
        "sweep",
        "linear.toml",
        "--loop",
        "rate",
        "--axis",
        "azimuth",
        "--max-hz",
        "600",
    ])
    .code(2)
    .stderr_has("--max-hz")
    .stderr_has("Nyquist");
    d.azel(&[
        "sweep",
        "open-loop-static",
        "--loop",
        "rate",
        "--axis",
        "azimuth",
    ])
    .code(2)
    .stderr_has("open-loop");
    d.azel(&[
        "sweep",
        "comparison-friction-comp-lugre",
        "--loop",
        "rate",
        "--axis",
        "azimuth",
    ])
    .code(2)
    .stderr_has("no tachometer loop");
}

fn mission(segments: &str) -> String {
    format!("name = \"m\"\nduration_s = 4.0\n[control]\ndesign = \"paper\"\n{segments}")
}

#[test]
fn segments_bad_input_exits_2_with_location_and_allowed_values() {
    let d = Dir::new();
    let cases: [(&str, &[&str]); 5] = [
        (
            "[[control.segments]]\nstart_s = 0.5\nmode = \"position\"\n",
            &["control.segments[0].start_s", "0 for the first segment"],
        ),
        (
            "[[control.segments]]\nstart_s = 0.0\nmode = \"position\"\n[[control.segments]]\nstart_s = 2.0\nmode = \"inertial\"\n[[control.segments]]\nstart_s = 1.0\nmode = \"position\"\n",
            &["control.segments[2].start_s", "may not overlap", "2 s"],
        ),
        (
            "[[control.segments]]\nstart_s = 0.0\nmode = \"position\"\n[[control.segments]]\nstart_s = 9.0\nmode = \"inertial\"\n",
            &["control.segments[1].start_s", "duration_s = 4 s"],
        ),
        (
            "[[control.segments]]\nstart_s = 0.0\nmode = \"inertal\"\n",
            &["mode", "inertial"],
        ),
        (
            "[[control.segments]]\nstart_s = 0.0\nmode = \"position\"\n[control.segments.specs]\nsettling_s = 5.0\n",
            &["control.segments[0].specs.settling_s", "segment's length"],
        ),
    ];
    for (i, (segments, fragments)) in cases.iter().enumerate() {
        let name = format!("m{i}.toml");
        d.write(&name, &mission(segments));
        let r = d.azel(&["run", &name, "--out", &format!("o{i}")]);
        r.code(2).stderr_has(&name);
        for f in *fragments {
            r.stderr_has(f);
        }
    }
}

#[test]
fn a_mission_run_reports_its_segments_and_marks_them_on_the_page() {
    let d = Dir::new();
    d.write(
        "m.toml",
        &mission(
            "[[control.segments]]\nname = \"hold\"\nstart_s = 0.0\nmode = \"position\"\n\
             [[control.segments]]\nname = \"stab\"\nstart_s = 2.0\nmode = \"inertial\"\n\
             [control.segments.specs]\nsettling_s = 0.5\n",
        ),
    );
    let r = d.azel(&["run", "m.toml", "--out", "o"]);
    r.code(0);
    assert!(r.stdout.contains("stab/inertial_pointing"), "{}", r.stdout);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("o/summary.json")).unwrap())
            .unwrap();
    let segs = s["segments"].as_array().expect("segments in summary.json");
    assert_eq!(segs.len(), 2);
    assert_eq!(segs[1]["name"], "stab");
    assert_eq!(segs[1]["mode"], "inertial");
    assert_eq!(segs[1]["start_s"], 2.0);
    assert_eq!(segs[0]["end_s"], 2.0);
    let page = std::fs::read_to_string(d.path().join("o/report.html")).unwrap();
    assert!(
        page.contains("Segments") && page.contains("stab"),
        "segment table"
    );
    let svg = std::fs::read_to_string(d.path().join("o/mission-angles.svg")).unwrap();
    assert!(
        svg.contains("stab (inertial) from 2 s"),
        "the boundary is marked"
    );
    // A run without segments has no segments field (unchanged summary).
    d.azel(&["run", "fig8-position-steps", "--out", "p"])
        .code(0);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("p/summary.json")).unwrap())
            .unwrap();
    assert!(s.get("segments").is_none());
}
