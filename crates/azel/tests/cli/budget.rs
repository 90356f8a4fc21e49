//! `azel budget`: the table, the JSON contract, the output folder and bad input;
//! `azel run --out` with a jitter cut-off writes the PSD figure and CSV.

use super::Dir;

/// The consumer-MEMS LuGre case, 3 s, with a jitter cut-off: a budget in seconds.
fn short_scenario(d: &Dir) -> std::path::PathBuf {
    let text = azel_scenario::builtin("fig10-inertial-lugre-consumer-mems")
        .expect("built-in")
        .text
        .replace("duration_s = 160.0", "duration_s = 3.0")
        .replace(
            "[control.inertial.azimuth]",
            "[control.specs]\nsettling_s = 1.0\njitter_cutoff_hz = 10.0\n\n[control.inertial.azimuth]",
        );
    d.write("short.toml", &text)
}

#[test]
fn budget_prints_the_table_writes_json_and_the_folder() {
    let d = Dir::new();
    let file = short_scenario(&d);
    let f = file.to_str().unwrap();
    let r = d.azel(&["budget", f]);
    r.code(0);
    for row in [
        "base motion",
        "gyro angle random walk",
        "gyro bias instability",
        "root-sum-square",
        "all together",
        "az jit",
        "not in this scenario:",
    ] {
        assert!(r.stdout.contains(row), "{row} in\n{}", r.stdout);
    }
    let r = d.azel(&["budget", f, "--json", "--out", "b"]);
    r.code(0);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("JSON on stdout");
    let sources = v["sources"].as_array().expect("sources");
    assert!(sources.iter().any(|s| s["source"] == "base motion"));
    for s in sources.iter().chain([&v["total"]]) {
        for axis in ["azimuth", "elevation"] {
            assert!(s[axis]["rms_mrad"].is_number(), "{s}");
            assert!(s[axis]["peak_mrad"].is_number(), "{s}");
        }
    }
    // The ARW row carries the linear prediction.
    let arw = sources
        .iter()
        .find(|s| s["source"] == "gyro angle random walk")
        .expect("ARW row");
    assert!(arw["azimuth"]["predicted_rms_mrad"].is_number(), "{arw}");
    assert!(arw["azimuth"]["predicted_jitter_mrad"].is_number(), "{arw}");
    let dir = d.path().join("b");
    for file in [
        ".azel-budget",
        "budget.json",
        "report.html",
        "budget-rms.svg",
        "budget-rms.png",
        "budget-peak.svg",
    ] {
        assert!(dir.join(file).is_file(), "{file}");
    }
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("budget.json")).unwrap()).unwrap();
    assert_eq!(written, v);
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(&page, options).expect("well-formed page");
    assert!(page.contains("Pointing-error budget"));
    // Its own folder again: refreshed; a run folder: refused, naming --force.
    d.azel(&["budget", f, "--out", "b"]).code(0);
    d.azel(&["run", f, "--out", "r"]).code(0);
    d.azel(&["budget", f, "--out", "r"])
        .code(2)
        .stderr_has("--force");
}

#[test]
fn budget_bad_input_exits_2() {
    let d = Dir::new();
    d.azel(&["budget", "fig10-inertial-lugre-consumer-mem"])
        .code(2)
        .stderr_has("did you mean `fig10-inertial-lugre-consumer-mems`?");
    d.azel(&["budget", "fig8-position-steps"])
        .code(2)
        .stderr_has("inertial");
    d.azel(&["budget", "open-loop-static"])
        .code(2)
        .stderr_has("open loop");
    let file = short_scenario(&d);
    d.azel(&["budget", file.to_str().unwrap(), "--seed", "-1"])
        .code(2);
}

#[test]
fn run_with_a_jitter_cutoff_writes_the_psd() {
    let d = Dir::new();
    let file = short_scenario(&d);
    let r = d.azel(&["run", file.to_str().unwrap(), "--out", "r"]);
    r.code(0);
    assert!(r.stdout.contains("jitter_mrad"), "{}", r.stdout);
    let dir = d.path().join("r");
    for file in [
        "pointing-error-psd.svg",
        "pointing-error-psd.png",
        "pointing-psd.csv",
    ] {
        assert!(dir.join(file).is_file(), "{file}");
    }
    let csv = std::fs::read_to_string(dir.join("pointing-psd.csv")).unwrap();
    assert!(csv.starts_with("frequency_hz,az_psd_rad2_per_hz,el_psd_rad2_per_hz\n0,"));
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(page.contains("Pointing-error PSD and jitter"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["metrics"]["azimuth"]["jitter_cutoff_hz"], 10.0);
    assert!(
        summary["metrics"]["elevation"]["jitter_mrad"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

#[test]
fn a_jitter_spec_without_a_cutoff_is_refused() {
    let d = Dir::new();
    let text = azel_scenario::builtin("fig10-inertial-lugre")
        .unwrap()
        .text
        .replace("duration_s = 160.0", "duration_s = 1.0")
        + "\n[control.specs]\ninertial_pointing_jitter_mrad = 0.1\n";
    let f = d.write("j.toml", &text);
    d.azel(&["run", f.to_str().unwrap()])
        .code(2)
        .stderr_has("control.specs.inertial_pointing_jitter_mrad");
    let text = text.replace(
        "inertial_pointing_jitter_mrad = 0.1",
        "jitter_cutoff_hz = 600.0",
    );
    let f = d.write("k.toml", &text);
    d.azel(&["run", f.to_str().unwrap()])
        .code(2)
        .stderr_has("control.specs.jitter_cutoff_hz");
}

/// `azel run --seed N` overrides `simulation.seed` and `summary.json` records it:
/// the same seed gives the same noise, another seed other noise.
#[test]
fn run_seed_is_recorded_and_keys_the_noise() {
    let d = Dir::new();
    let file = short_scenario(&d);
    let f = file.to_str().unwrap();
    let rms = |out: &str, seed: &str| {
        d.azel(&["run", f, "--seed", seed, "--out", out]).code(0);
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(d.path().join(out).join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(summary["seed"].as_u64(), Some(seed.parse().unwrap()));
        summary["metrics"]["azimuth"]["rms_inertial_position_mrad"]
            .as_f64()
            .unwrap()
    };
    let a = rms("a", "42");
    assert_eq!(a, rms("b", "42"));
    assert_ne!(a, rms("c", "43"));
}

/// The budget's JSON gives the gyro quantization (the consumer MEMS preset's
/// 1/131 deg/s) its linear prediction beside the simulated values.
#[test]
fn budget_json_predicts_the_gyro_quantization() {
    let d = Dir::new();
    let file = short_scenario(&d);
    let r = d.azel(&["budget", file.to_str().unwrap(), "--json"]);
    r.code(0);
    let json: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let row = json["sources"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["source"] == "gyro quantization")
        .expect("a gyro quantization row");
    for axis in ["azimuth", "elevation"] {
        assert!(row[axis]["rms_mrad"].is_number());
        assert!(row[axis]["predicted_rms_mrad"].as_f64().unwrap() > 0.0);
    }
}
