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

#[test]
fn the_rehearsed_experiment_identifies_the_lugre_elevation() {
    // The truth: the built-in `open-loop-lugre` plant (the paper's platform with
    // LuGre friction). The experiment is designed on it and rehearsed in the
    // simulator; `azel identify --model lugre` sees only the logged trace and the
    // drives. The tolerances: inertia 2 %, F_c and F_v 5 %, F_s 10 %,
    // B, sigma_0 and sigma_1 30 % where the logs excite them.
    let truth = azel_scenario::builtin("open-loop-lugre")
        .unwrap()
        .load()
        .unwrap()
        .plant;
    let d = Dir::new();
    d.azel(&[
        "experiment",
        "full",
        "--axis",
        "elevation",
        "--scenario",
        "open-loop-lugre",
        "--out",
        "exp",
    ])
    .code(0);
    d.azel(&["run", "exp/full-elevation.toml", "--out", "run"])
        .code(0);
    d.azel(&[
        "identify",
        "run/trace.csv",
        "--model",
        "lugre",
        "--scenario",
        "open-loop-lugre",
        "--out",
        "id",
    ])
    .code(0);
    let fragment = std::fs::read_to_string(d.path().join("id/plant.toml")).unwrap();
    assert!(
        fragment.contains("friction_model = \"lugre\"")
            && fragment.contains("[plant.elevation.friction.lugre]"),
        "{fragment}"
    );
    let s = azel_scenario::load_str(
        &format!("name = \"pasted\"\nduration_s = 1.0\n{fragment}"),
        "pasted.toml",
    )
    .unwrap_or_else(|e| panic!("{e}\n{fragment}"));
    assert_eq!(s.plant.friction_model, azel_plant::FrictionModel::Lugre);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("id/identify.json")).unwrap())
            .unwrap();
    assert_eq!(json["model"], "lugre");
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let (t, id) = (&truth.elevation.friction, &s.plant.elevation.friction);
    assert!(
        rel(s.plant.inertia.iyy2_kg_m2, truth.inertia.iyy2_kg_m2) < 0.02,
        "{fragment}"
    );
    assert!(
        rel(
            json["axes"]["elevation"]["inertia_kg_m2"].as_f64().unwrap(),
            truth.inertia.iyy2_kg_m2
        ) < 0.02
    );
    let conf = &json["confidence"]["elevation"]["friction"];
    for (name, ts, is) in [
        ("positive", &t.positive, &id.positive),
        ("negative", &t.negative, &id.negative),
    ] {
        assert!(
            rel(is.coulomb_nm, ts.coulomb_nm) < 0.05,
            "{name}: {fragment}"
        );
        assert!(
            rel(is.viscous_nm_s_per_rad, ts.viscous_nm_s_per_rad) < 0.05,
            "{name}: {fragment}"
        );
        assert!(rel(is.static_nm, ts.static_nm) < 0.10, "{name}: {fragment}");
        let b = &conf[name]["stribeck_s_per_rad"];
        if b["excited"] == true {
            assert!(
                rel(is.stribeck_s_per_rad, ts.stribeck_s_per_rad) < 0.30,
                "{name}: {fragment}"
            );
        }
        // Every estimate carries its interval, around its value.
        for field in ["viscous_nm_s_per_rad", "coulomb_nm", "static_nm"] {
            let e = &conf[name][field];
            let (lo, v, hi) = (
                e["low"].as_f64().unwrap(),
                e["value"].as_f64().unwrap(),
                e["high"].as_f64().unwrap(),
            );
            assert!(lo <= v && v <= hi, "{name}.{field}: {e}");
        }
    }
    for (field, truth_value, value) in [
        (
            "sigma0_nm_per_rad",
            t.lugre.sigma0_nm_per_rad,
            id.lugre.sigma0_nm_per_rad,
        ),
        (
            "sigma1_nm_s_per_rad",
            t.lugre.sigma1_nm_s_per_rad,
            id.lugre.sigma1_nm_s_per_rad,
        ),
    ] {
        let e = &conf["lugre"][field];
        assert_eq!(e["value"].as_f64(), Some(value), "{field}: {e}");
        assert!(
            e["low"].as_f64().unwrap() < e["high"].as_f64().unwrap(),
            "{field}: {e}"
        );
        if e["excited"] == true {
            assert!(
                rel(value, truth_value) < 0.30,
                "{field}: {value} vs {truth_value}"
            );
        }
    }
    assert_eq!(
        json["plant"]["elevation"]["friction"]["lugre"]["sigma0_nm_per_rad"].as_f64(),
        Some(id.lugre.sigma0_nm_per_rad)
    );
    // The re-simulated LuGre plant reproduces the log within the reported NRMSE:
    // the rehearsal scenario run by the engine on the true and on the identified
    // plant, the NRMSE of the rate (rms difference over the logged range) computed
    // here.
    let reported = json["fit"][0]["rate_nrmse"].as_f64().unwrap();
    assert!(reported < 0.02, "{}", json["fit"]);
    let rehearsal = azel_scenario::load_file(d.path().join("exp/full-elevation.toml")).unwrap();
    let rate = |plant: azel_plant::PlatformParams| {
        let mut sc = rehearsal.clone();
        sc.plant = plant;
        azel_scenario::simulate(&sc)
            .unwrap()
            .trace
            .column("el_rate_rad_s")
            .unwrap()
    };
    let (log, sim) = (rate(rehearsal.plant), rate(s.plant));
    let range = log.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - log.iter().copied().fold(f64::INFINITY, f64::min);
    let rms = (log
        .iter()
        .zip(&sim)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / log.len() as f64)
        .sqrt();
    assert!(
        rms / range <= 1.05 * reported + 1e-6,
        "NRMSE {} against the reported {reported}",
        rms / range
    );
    // The rehearsed experiment kept the default elevation travel (+-0.5 rad).
    let trace = std::fs::read_to_string(d.path().join("run/trace.csv")).unwrap();
    let header: Vec<&str> = trace.lines().next().unwrap().split(',').collect();
    let el = header.iter().position(|h| *h == "el_rad").unwrap();
    let travel = trace
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(el).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(
        travel > 0.01 && travel <= 0.5,
        "elevation travel {travel} rad"
    );
    assert!(d.path().join("id/report.html").is_file());
}

#[test]
fn lugre_without_a_presliding_log_names_the_experiment() {
    // Breakaway ramps and steady steps give F_s, J, F_c, F_v, but nothing holds
    // the axis below breakaway long enough for sigma_0, sigma_1.
    let d = Dir::new();
    for name in ["breakaway", "steps"] {
        d.azel(&[
            "experiment",
            name,
            "--axis",
            "elevation",
            "--scenario",
            "open-loop-lugre",
            "--out",
            "exp",
        ])
        .code(0);
        d.azel(&[
            "run",
            &format!("exp/{name}-elevation.toml"),
            "--out",
            &format!("run-{name}"),
        ])
        .code(0);
    }
    d.azel(&[
        "identify",
        "run-breakaway/trace.csv",
        "run-steps/trace.csv",
        "--model",
        "lugre",
        "--scenario",
        "open-loop-lugre",
        "--out",
        "id",
    ])
    .code(2)
    .stderr_has("sigma_0")
    .stderr_has("azel experiment presliding --axis elevation");
    assert!(!d.path().join("id").exists());
}

#[test]
fn experiment_beyond_the_speed_limit_is_refused() {
    let d = Dir::new();
    d.azel(&[
        "experiment",
        "chirp",
        "--axis",
        "azimuth",
        "--max-speed-rad-s",
        "0.001",
        "--out",
        "x",
    ])
    .code(2)
    .stderr_has("exceeds the limit 0.001 rad/s");
    assert!(!d.path().join("x").exists());
}

#[test]
fn experiment_elevation_sets_the_start_and_is_checked() {
    let d = Dir::new();
    d.azel(&[
        "experiment",
        "steps",
        "--axis",
        "azimuth",
        "--elevation-rad",
        "0.8",
        "--out",
        "e08",
    ])
    .code(0)
    .stdout_has("from elevation 0.8 rad");
    let toml = std::fs::read_to_string(d.path().join("e08/steps-azimuth.toml")).unwrap();
    let s = azel_scenario::load_str(&toml, "steps-azimuth.toml").unwrap();
    assert_eq!(s.initial.theta_rad, 0.8);
    for bad in ["2", "nan", "-1.6"] {
        d.azel(&[
            "experiment",
            "steps",
            "--elevation-rad",
            bad,
            "--out",
            "bad",
        ])
        .code(2)
        .stderr_has("--elevation-rad");
        assert!(!d.path().join("bad").exists(), "{bad}");
    }
}
