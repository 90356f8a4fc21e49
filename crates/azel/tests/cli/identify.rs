//! `azel experiment` and `azel identify`: the experiment written, rehearsed in the
//! simulator on the paper's platform (whose parameters are the truth here: the
//! identifier is given no friction, only the drives), identified back; every bad
//! input refused with exit 2 and nothing written.

use super::Dir;

/// Writes `full` on elevation, runs its rehearsal scenario, returns the trace path.
fn rehearsed_trace(d: &Dir) -> std::path::PathBuf {
    d.azel(&["experiment", "full", "--axis", "elevation", "--out", "exp"])
        .code(0);
    let csv = std::fs::read_to_string(d.path().join("exp/full-elevation.csv")).unwrap();
    assert!(csv.starts_with("t_s,az_cmd_v,el_cmd_v\n"), "{}", &csv[..40]);
    d.azel(&["run", "exp/full-elevation.toml", "--out", "run"])
        .code(0);
    d.path().join("run/trace.csv")
}

#[test]
fn experiment_list_names_each_with_what_it_excites_and_how_long() {
    let d = Dir::new();
    let r = d.azel(&["experiment", "--list"]);
    r.code(0);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 5, "{}", r.stdout);
    for (line, name) in lines
        .iter()
        .zip(["breakaway", "steps", "chirp", "presliding", "full"])
    {
        assert!(line.starts_with(name), "{line}");
        assert!(line.contains(" s on azimuth"), "{line}");
    }
    d.azel(&["experiment", "nonesuch"])
        .code(2)
        .stderr_has("`nonesuch` is not an experiment");
}

#[test]
fn experiment_outside_the_travel_is_refused() {
    let d = Dir::new();
    d.azel(&[
        "experiment",
        "steps",
        "--axis",
        "elevation",
        "--travel-rad",
        "0.0001",
        "--out",
        "x",
    ])
    .code(2)
    .stderr_has("exceeds the allowed +-0.0001 rad");
    assert!(!d.path().join("x").exists());
}

#[test]
fn the_rehearsed_experiment_identifies_the_papers_elevation() {
    let d = Dir::new();
    rehearsed_trace(&d);
    d.azel(&["identify", "run/trace.csv", "--out", "id"])
        .code(0);
    let fragment = std::fs::read_to_string(d.path().join("id/plant.toml")).unwrap();
    // The fragment pastes into a scenario as it is.
    let s = azel_scenario::load_str(
        &format!("name = \"pasted\"\nduration_s = 1.0\n{fragment}"),
        "pasted.toml",
    )
    .unwrap_or_else(|e| panic!("{e}\n{fragment}"));
    let el = s.plant.elevation.friction;
    let close = |a: f64, b: f64, tol: f64| (a / b - 1.0).abs() < tol;
    assert!(close(s.plant.inertia.iyy2_kg_m2, 20.0, 0.02), "{fragment}");
    assert!(close(el.positive.coulomb_nm, 15.0, 0.05), "{fragment}");
    assert!(close(el.negative.coulomb_nm, 31.0, 0.05), "{fragment}");
    assert!(
        close(el.positive.viscous_nm_s_per_rad, 30.0, 0.05),
        "{fragment}"
    );
    assert!(
        close(el.negative.viscous_nm_s_per_rad, 59.0, 0.05),
        "{fragment}"
    );
    assert!(close(el.positive.static_nm, 30.0, 0.10), "{fragment}");
    assert!(close(el.negative.static_nm, 60.0, 0.10), "{fragment}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("id/identify.json")).unwrap())
            .unwrap();
    assert!(close(
        json["axes"]["elevation"]["inertia_kg_m2"].as_f64().unwrap(),
        20.0,
        0.02
    ));
    assert_eq!(
        json["plant"]["elevation"]["friction"]["positive"]["coulomb_nm"].as_f64(),
        Some(el.positive.coulomb_nm)
    );
    let ci = &json["confidence"]["elevation"]["friction"]["negative"]["coulomb_nm"];
    assert!(ci["low"].as_f64().unwrap() < ci["high"].as_f64().unwrap());
    assert!(
        json["fit"][0]["rate_nrmse"].as_f64().unwrap() < 0.02,
        "{}",
        json["fit"]
    );
    assert!(d.path().join("id/fit-1-elevation.csv").is_file());
    // The report page: well-formed, with the friction curve, the traces and the
    // residuals as SVG and PNG beside it, and the parameter table.
    let html = std::fs::read_to_string(d.path().join("id/report.html")).unwrap();
    roxmltree::Document::parse_with_options(
        &html,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..roxmltree::ParsingOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("report.html: {e}"));
    for stem in [
        "identify-elevation-stribeck",
        "identify-elevation-log1-traces",
        "identify-elevation-log1-residuals",
    ] {
        for ext in ["svg", "png"] {
            let f = format!("{stem}.{ext}");
            assert!(d.path().join("id").join(&f).is_file(), "{f}");
            assert!(html.contains(&f), "{f} not linked");
        }
    }
    for text in [
        "F_s",
        "F_c",
        "rate NRMSE",
        "fitted curve, positive direction",
    ] {
        assert!(html.contains(text), "{text} missing from the report");
    }
    // --json prints the same document.
    let r = d.azel(&["identify", "run/trace.csv", "--json"]);
    r.code(0);
    let printed: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(printed["plant"], json["plant"]);
}

/// Rewrites a trace: `f(row index, fields)` edits each data row.
fn edited(d: &Dir, src: &std::path::Path, name: &str, f: impl Fn(usize, &mut Vec<String>)) {
    let text = std::fs::read_to_string(src).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let mut fields: Vec<String> = line.split(',').map(str::to_string).collect();
        if i > 0 {
            f(i, &mut fields);
        }
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    d.write(name, &out);
}

#[test]
fn bad_logs_exit_2_and_write_nothing() {
    let d = Dir::new();
    let trace = rehearsed_trace(&d);
    let header: Vec<String> = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (t, el_cmd) = (col("t_s"), col("el_cmd_v"));
    let check = |args: &[&str], fragment: &str| {
        let mut all = vec!["identify"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", "bad-out"]);
        d.azel(&all).code(2).stderr_has(fragment);
        assert!(!d.path().join("bad-out").exists(), "{args:?} wrote output");
    };
    // Missing columns: named, with what was found.
    d.write("nocols.csv", "time,volts\n0,0\n");
    check(&["nocols.csv"], "missing column(s) t_s");
    check(&["nocols.csv"], "found: time, volts");
    // Duplicate and decreasing time.
    edited(&d, &trace, "dup.csv", |i, f| {
        if i == 101 {
            f[t] = "9.9e-2".into();
        }
    });
    check(
        &["dup.csv"],
        "row 101 (line 102), column `t_s`: time 0.099 s is equal to",
    );
    edited(&d, &trace, "back.csv", |i, f| {
        if i == 50 {
            f[t] = "0".into();
        }
    });
    check(&["back.csv"], "row 50 (line 51)");
    // NaN.
    edited(&d, &trace, "nan.csv", |i, f| {
        if i == 7 {
            f[el_cmd] = "NaN".into();
        }
    });
    check(
        &["nan.csv"],
        "row 7 (line 8), column `el_cmd_v`: `NaN`: expected a finite number",
    );
    // Saturated command.
    edited(&d, &trace, "sat.csv", |i, f| {
        if i == 30 {
            f[el_cmd] = "10".into();
        }
    });
    check(
        &["sat.csv"],
        "row 30: `el_cmd_v` = 10 V reaches the amplifier limit",
    );
    // Too short.
    let short: String = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .take(100)
        .collect::<Vec<_>>()
        .join("\n");
    d.write("short.csv", &short);
    check(
        &["short.csv", "--axis", "elevation"],
        "fewer than the 200 needed",
    );
    // No motion in one direction: the negative commands zeroed.
    edited(&d, &trace, "oneway.csv", |_, f| {
        if f[el_cmd].parse::<f64>().unwrap() < 0.0 {
            f[el_cmd] = "0".into();
        }
    });
    d.azel(&["run", "--help"]).code(0);
    check(&["oneway.csv"], "negative direction");
    check(
        &["oneway.csv"],
        "azel experiment breakaway --axis elevation",
    );
    // Bad column mapping.
    check(
        &["run/trace.csv", "--columns", "az_rad=enc:furlong"],
        "furlong",
    );
}
