//! The README as a user reads it, checked:
//!
//! - its first two commands are the main job and the test command, and `.ci/run`
//!   calls exactly that test command;
//! - every `azel` command of its `sh` blocks runs as written, in order, in one fresh
//!   folder (a later command may use what an earlier one wrote, as a reader would),
//!   with the `azel` under test first on `PATH`, and exits 0;
//! - the numbers it states are the ones those commands produce: each check below
//!   formats a value from the commands' own outputs and asserts that the README
//!   holds that exact text, so a change of the code that moves a number fails here
//!   until the README says the new one.
//!
//! Commands that cannot run in a test are named in [`SKIPPED`] with the reason.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Command prefixes not run here, and why.
const SKIPPED: [(&str, &str); 4] = [
    (
        "cargo ",
        "the toolchain's own commands (build, test, install, bench)",
    ),
    ("sbatch ", "needs a Slurm cluster"),
    (
        "azel campaign merge shards/",
        "merges the Slurm array's shards",
    ),
    (
        "sh firmware-check/",
        "needs the thumbv7em target; CI runs it",
    ),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn readme() -> String {
    std::fs::read_to_string(root().join("README.md")).expect("README.md")
}

/// The lines of every ```sh block, comments and blank lines removed.
fn sh_blocks(text: &str) -> Vec<Vec<String>> {
    let mut blocks = Vec::new();
    let mut current: Option<Vec<String>> = None;
    for line in text.lines() {
        let t = line.trim_end();
        match (&mut current, t) {
            (None, "```sh") => current = Some(Vec::new()),
            (Some(_), "```") => blocks.push(current.take().expect("open block")),
            (Some(b), _) => {
                let cmd = match t.find(" #") {
                    Some(i) => t[..i].trim(),
                    None => t.trim(),
                };
                if !cmd.is_empty() && !cmd.starts_with('#') {
                    b.push(cmd.to_string());
                }
            }
            (None, _) => {}
        }
    }
    blocks
}

#[test]
fn the_first_two_commands_are_the_main_job_and_the_test_command_ci_runs() {
    let text = readme();
    let first = &sh_blocks(&text)[0];
    assert_eq!(
        first.len(),
        2,
        "the README opens with two commands: {first:?}"
    );
    assert_eq!(first[0], "cargo run --release -- paper");
    let test = &first[1];
    let ci = std::fs::read_to_string(root().join(".ci/run")).expect(".ci/run");
    assert!(
        ci.lines().any(|l| l.trim() == test),
        ".ci/run must call the README's test command `{test}` exactly"
    );
}

/// What one README command printed.
struct Ran {
    stdout: String,
}

/// Runs every README command (see the module doc) in a fresh folder; returns the
/// folder and each command's output.
fn run_readme_commands() -> (tempfile::TempDir, BTreeMap<String, Ran>) {
    let text = readme();
    let dir = tempfile::tempdir().expect("a temporary folder");
    let bin = Path::new(env!("CARGO_BIN_EXE_azel"))
        .parent()
        .expect("the binary's folder")
        .to_path_buf();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = BTreeMap::new();
    for block in sh_blocks(&text).iter().skip(1) {
        for cmd in block {
            if let Some((_, why)) = SKIPPED.iter().find(|(p, _)| cmd.starts_with(p)) {
                eprintln!("not run here ({why}): {cmd}");
                continue;
            }
            assert!(
                cmd.starts_with("azel "),
                "a README command this test does not know how to run: `{cmd}` \
                 (run it here, or name it in SKIPPED with the reason)"
            );
            let out = Command::new("sh")
                .arg("-c")
                .arg(cmd)
                .current_dir(dir.path())
                .env("PATH", &path)
                .output()
                .expect("run sh");
            let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
            assert!(
                out.status.success(),
                "README command `{cmd}` failed ({:?})\n--- stdout\n{stdout}\n--- stderr\n{}",
                out.status.code(),
                String::from_utf8_lossy(&out.stderr)
            );
            ran.insert(cmd.clone(), Ran { stdout });
        }
    }
    (dir, ran)
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The spec value of `spec` on `axis` in a summary.json.
fn spec_value(summary: &serde_json::Value, spec: &str, axis: &str) -> f64 {
    summary["specs"]
        .as_array()
        .expect("specs")
        .iter()
        .find(|v| v["name"] == spec && v["axis"] == axis)
        .and_then(|v| v["value"].as_f64())
        .unwrap_or_else(|| panic!("no {spec} {axis} in {summary}"))
}

/// Claims the README does not hold, all reported together at the end of the
/// test (one run of every command shows every stale number).
static MISSING: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Records a miss unless the README holds `claim` verbatim.
fn states(readme: &str, claim: &str) {
    if !readme.contains(claim) {
        MISSING.lock().expect("lock").push(claim.to_string());
    }
}

/// Fails on every claim [`states`] found missing.
fn assert_every_claim_stated() {
    let missing = std::mem::take(&mut *MISSING.lock().expect("lock"));
    assert!(
        missing.is_empty(),
        "the README must state what the code computes (update the README):\n    {}",
        missing.join("\n    ")
    );
}

#[test]
fn every_readme_command_runs_and_every_number_is_what_it_computes() {
    let text = readme();
    let (dir, ran) = run_readme_commands();

    // The verdict table `azel paper` prints, verbatim.
    let paper = ran.get("azel paper").expect("the README runs `azel paper`");
    let table: String = paper
        .stdout
        .lines()
        .skip_while(|l| !l.starts_with("scenario "))
        .take_while(|l| !l.starts_with("wrote "))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(
        !table.is_empty(),
        "azel paper printed no table:\n{}",
        paper.stdout
    );
    states(&text, &table);

    // The quick tour's per-scenario numbers.
    let summary = |name: &str| json(&dir.path().join("results").join(name).join("summary.json"));
    let f3 = |v: f64| format!("{v:.3}");
    let pos = summary("fig8-position-steps");
    states(
        &text,
        &format!(
            "precision {} / {} mrad (az / el), spec 0.2",
            f3(spec_value(&pos, "position_precision", "azimuth")),
            f3(spec_value(&pos, "position_precision", "elevation"))
        ),
    );
    let st = summary("fig10-inertial-static");
    states(
        &text,
        &format!(
            "pointing {} / {} mrad, spec 0.5",
            f3(spec_value(&st, "inertial_pointing", "azimuth")),
            f3(spec_value(&st, "inertial_pointing", "elevation"))
        ),
    );
    let lu = summary("fig10-inertial-lugre");
    states(
        &text,
        &format!(
            "the same on LuGre friction: {} / {} mrad",
            f3(spec_value(&lu, "inertial_pointing", "azimuth")),
            f3(spec_value(&lu, "inertial_pointing", "elevation"))
        ),
    );

    // The consumer-MEMS gyro on the paper's LuGre case (seeded noise).
    let mems = summary("fig10-inertial-lugre-consumer-mems");
    let metric = |axis: &str, name: &str| {
        mems["metrics"][axis][name]
            .as_f64()
            .unwrap_or_else(|| panic!("no {name} on {axis}"))
    };
    states(
        &text,
        &format!(
            "{:.2} / {:.2} mrad peak, {:.2} / {:.2} mrad RMS (az / el, seed {})",
            metric("azimuth", "max_inertial_position_mrad"),
            metric("elevation", "max_inertial_position_mrad"),
            metric("azimuth", "rms_inertial_position_mrad"),
            metric("elevation", "rms_inertial_position_mrad"),
            mems["seed"].as_u64().expect("the seed is recorded"),
        ),
    );

    // What the 0.5 mrad spec becomes with each gyro grade: the table, row by row.
    for claim in grade_rows(&|name| summary(name)) {
        states(&text, &claim);
    }

    // The budget of the tactical-MEMS case: the leading sources, their RSS, the total.
    let budget = json(&dir.path().join("results/budget-tactical/budget.json"));
    for claim in budget_claims(&budget) {
        states(&text, &claim);
    }

    // The UAV camera gimbal.
    let uav = summary("uav-camera-gimbal");
    let m = |axis: &str, name: &str| {
        uav["metrics"][axis][name]
            .as_f64()
            .unwrap_or_else(|| panic!("no {name} on {axis}"))
    };
    states(
        &text,
        &format!(
            "{:.2} / {:.2} mrad peak, {:.2} / {:.2} mrad RMS after {} s, jitter above {} Hz \
             {:.3} / {:.3} mrad",
            m("azimuth", "max_inertial_position_mrad"),
            m("elevation", "max_inertial_position_mrad"),
            m("azimuth", "rms_inertial_position_mrad"),
            m("elevation", "rms_inertial_position_mrad"),
            2,
            m("azimuth", "jitter_cutoff_hz"),
            m("azimuth", "jitter_mrad"),
            m("elevation", "jitter_mrad"),
        ),
    );

    // The real environment: PSD and replayed base motion, the structural mode and
    // its notch, the mission, the sweep.
    let pair = |s: &serde_json::Value, spec: &str, digits: usize| {
        format!(
            "{:.digits$} / {:.digits$}",
            spec_value(s, spec, "azimuth"),
            spec_value(s, spec, "elevation")
        )
    };
    let psd = summary("vehicle-vibration-psd");
    states(
        &text,
        &format!("{} mrad peak", pair(&psd, "inertial_pointing", 3)),
    );
    let replay = pair(&summary("replay-eq15-csv"), "inertial_pointing", 4);
    assert_eq!(
        replay,
        pair(&st, "inertial_pointing", 4),
        "replay vs eq. (15)"
    );
    states(
        &text,
        &format!("eq. (15) gives the built-in run's pointing: {replay} mrad (az / el)."),
    );
    let printed = |cmd: &str, claim: &str| {
        let out = &ran
            .get(cmd)
            .unwrap_or_else(|| panic!("the README runs `{cmd}`"))
            .stdout;
        assert!(
            out.contains(claim),
            "`{cmd}` no longer prints {claim:?}:\n{out}"
        );
        states(&text, &format!("\"{claim}\""));
    };
    for claim in [
        "anti-resonance 50.33 Hz, resonance 123.28 Hz",
        "centre_hz = 123.28 (the resonance), depth_db = 37.6 (loop gain +11.6 dB there), \
         width_hz = 49.31",
        "inner loop gain margin +5.6 dB, phase margin 59.4 deg",
        "cascade gain margin +6.2 dB, phase margin 48.0 deg",
    ] {
        printed("azel design elevation-mode", claim);
    }
    let notch = summary("elevation-mode-notch");
    states(
        &text,
        &format!(
            "points to {:.3} mrad in\nelevation",
            spec_value(&notch, "inertial_pointing", "elevation")
        ),
    );
    let mission = summary("slew-then-stabilize");
    states(
        &text,
        &format!(
            "precision {} mrad (spec 0.2), then pointing {} mrad (spec 0.5)",
            pair(&mission, "slew/position_precision", 3),
            pair(&mission, "stabilize/inertial_pointing", 3)
        ),
    );
    printed(
        "azel sweep fig10-inertial-static --loop stabilization --axis elevation --out sweep",
        "26 of 26 points with coherence >= 0.95",
    );

    // The azimuth inertia split from the rehearsals at two elevations, against
    // the plant they ran on (the guess, `fig10-inertial-static`'s).
    let id_az = json(&dir.path().join("id-az/identify.json"));
    let split = &id_az["axes"]["azimuth"]["inertia_split"];
    assert_eq!(split["identifiable"], true, "{split}");
    let truth = azel_scenario::builtin("fig10-inertial-static")
        .expect("the built-in")
        .load()
        .expect("it loads")
        .plant
        .inertia;
    let value = |k: &str| split[k]["value"].as_f64().unwrap_or(f64::NAN);
    states(
        &text,
        &format!(
            "gives I_zz1 + I_zz2 = {:.3} kg m^2 and I_xx2 - I_zz2 = {:.3} kg m^2 (the plant's\n{:.3} and {:.3}",
            value("izz1_plus_izz2_kg_m2"),
            value("ixx2_minus_izz2_kg_m2"),
            truth.izz1_kg_m2 + truth.izz2_kg_m2,
            truth.ixx2_kg_m2 - truth.izz2_kg_m2
        ),
    );

    // The robustness campaign: its table and the numbers of the text around it.
    let campaign = json(&dir.path().join("results/paper-robustness/summary.json"));
    for claim in campaign_claims(&campaign) {
        states(&text, &claim);
    }
    assert_every_claim_stated();
}

/// The README's per-grade table rows: gyro, scenario, peak and RMS per axis
/// (mrad, three decimals) and the 0.5 mrad verdict, from each run's summary.
fn grade_rows(summary: &dyn Fn(&str) -> serde_json::Value) -> Vec<String> {
    [
        ("ideal (the paper's)", "fig10-inertial-lugre"),
        ("consumer MEMS", "fig10-inertial-lugre-consumer-mems"),
        ("tactical MEMS", "fig10-inertial-lugre-tactical-mems"),
        ("fibre-optic (FOG)", "fig10-inertial-lugre-fog"),
    ]
    .iter()
    .map(|(gyro, name)| {
        let s = summary(name);
        let m = |axis: &str, k: &str| s["metrics"][axis][k].as_f64().expect("metric");
        format!(
            "| {gyro} | `{name}` | {:.3} / {:.3} | {:.3} / {:.3} | {} |",
            m("azimuth", "max_inertial_position_mrad"),
            m("elevation", "max_inertial_position_mrad"),
            m("azimuth", "rms_inertial_position_mrad"),
            m("elevation", "rms_inertial_position_mrad"),
            if s["pass"].as_bool().expect("pass") {
                "pass"
            } else {
                "FAIL"
            }
        )
    })
    .collect()
}

/// The numbers the README gives from a `budget.json`: each source's RMS per
/// axis with its linear prediction where it has one, the RSS and the total.
fn budget_claims(b: &serde_json::Value) -> Vec<String> {
    let f = |v: &serde_json::Value| format!("{:.3}", v.as_f64().expect("a number"));
    let mut out = Vec::new();
    for s in b["sources"].as_array().expect("sources") {
        let name = s["source"].as_str().expect("source");
        let rms = |axis: &str| f(&s[axis]["rms_mrad"]);
        if matches!(
            name,
            "base motion" | "gyro angle random walk" | "gyro bias instability"
        ) {
            let mut claim = format!("{name}: {} / {} mrad RMS", rms("azimuth"), rms("elevation"));
            if let Some(p) = s["azimuth"].get("predicted_rms_mrad") {
                claim.push_str(&format!(
                    " (predicted {} / {})",
                    f(p),
                    f(&s["elevation"]["predicted_rms_mrad"])
                ));
            }
            out.push(claim);
        }
    }
    out.push(format!(
        "root-sum-square {} / {} mrad against {} / {} mrad all together",
        f(&b["rss"]["azimuth"]["rms_mrad"]),
        f(&b["rss"]["elevation"]["rms_mrad"]),
        f(&b["total"]["azimuth"]["rms_mrad"]),
        f(&b["total"]["elevation"]["rms_mrad"]),
    ));
    out
}

/// A proportion as the README writes it: `100 %`, `84.9 %`.
fn percent(rate: f64) -> String {
    let p = 100.0 * rate;
    if (p - p.round()).abs() < 1e-9 {
        format!("{p:.0} %")
    } else {
        format!("{p:.1} %")
    }
}

/// The campaign table and the sentences of the README's robustness section,
/// formatted from `summary.json` of `azel campaign paper-robustness`.
fn campaign_claims(s: &serde_json::Value) -> Vec<String> {
    let controller = |name: &str| {
        s["controllers"]
            .as_array()
            .expect("controllers")
            .iter()
            .find(|c| c["controller"] == name)
            .unwrap_or_else(|| panic!("no controller {name}"))
            .clone()
    };
    let f = |v: &serde_json::Value| v.as_f64().expect("a number");
    let u = |v: &serde_json::Value| v.as_u64().expect("a count");
    let mut claims = Vec::new();
    for (name, label) in [
        ("cascade", "cascade"),
        ("friction-compensation", "friction compensation"),
    ] {
        let c = controller(name);
        let (p, w) = (&c["pass_all"], &c["worst_spec_value"]);
        let ci = |x: f64| {
            let t = percent(x);
            t.trim_end_matches(" %").to_string()
        };
        claims.push(format!(
            "| {label} | {} / {} = {} | {} – {} % | {:.4} / {:.4} / {:.4} mrad (run {}) |",
            u(&p["pass"]),
            u(&p["runs"]),
            percent(f(&p["rate"])),
            ci(f(&p["ci95_low"])),
            ci(f(&p["ci95_high"])),
            f(&w["p50"]),
            f(&w["p95"]),
            f(&w["max"]),
            u(&w["max_run"]),
        ));
    }
    let casc = controller("cascade");
    claims.push(format!(
        "({:.4} – {:.4} mrad over all runs",
        f(&casc["worst_spec_value"]["min"]),
        f(&casc["worst_spec_value"]["max"])
    ));
    let fc = controller("friction-compensation");
    claims.push(format!(
        "median of {:.3} mrad and fails in {} of the plants",
        f(&fc["worst_spec_value"]["p50"]),
        percent(1.0 - f(&fc["pass_all"]["rate"]))
    ));
    claims.push(format!(
        "its worst case at {:.1} times the spec",
        f(&fc["worst_spec_value"]["max"]) / 0.5
    ));
    let paired = &s["paired"][0];
    claims.push(format!(
        "the cascade has the smaller error in {} of {} runs; {} plants pass only with \
         the cascade, {} only with the compensation",
        u(&paired["a_better"]["pass"]),
        u(&paired["a_better"]["runs"]),
        u(&paired["only_a_passes"]),
        u(&paired["only_b_passes"])
    ));
    let rho = |param: &str| {
        fc["sensitivity"]
            .as_array()
            .expect("sensitivity")
            .iter()
            .find(|x| x["parameter"] == param)
            .and_then(|x| x["spearman_abs_deviation"].as_f64())
            .unwrap_or_else(|| panic!("no sensitivity to {param}"))
    };
    claims.push(format!(
        "|F_c− − nominal| of elevation {:.2}",
        rho("plant.elevation.friction.negative.coulomb_nm")
    ));
    claims.push(format!(
        "({} of the {} samples had some F_s drawn below F_c",
        u(&s["runs_clipped"]),
        u(&s["runs_done"])
    ));
    claims
}

#[test]
fn percentages_read_as_the_readme_writes_them() {
    assert_eq!(percent(1.0), "100 %");
    assert_eq!(percent(0.849), "84.9 %");
    assert_eq!(percent(0.996), "99.6 %");
}

/// The README's closed form for each grade's angle random walk over a whole run:
/// white rate noise of density `N` integrates to `E[phi^2] = N^2 t`, whose mean
/// over `[0, T]` is `N^2 T / 2`; computed here from each scenario's own gyro
/// (grade preset under explicit fields) and duration.
#[test]
fn the_grades_random_walk_is_the_readme_s_closed_form() {
    let text = readme();
    let walk = |name: &str| {
        let s = azel_scenario::builtin(name)
            .expect("built-in")
            .load()
            .expect("loads");
        let n = s
            .sensors
            .gyro
            .error_spec()
            .to_si()
            .white_noise_rad_s_per_rt_hz;
        (1e3 * n * (s.duration_s / 2.0).sqrt(), s.duration_s)
    };
    let (c, t) = walk("fig10-inertial-lugre-consumer-mems");
    let (m, _) = walk("fig10-inertial-lugre-tactical-mems");
    let (f, _) = walk("fig10-inertial-lugre-fog");
    let claim = format!(
        "here {c:.3} / {m:.3} / {f:.3} mrad for the consumer MEMS /\ntactical MEMS / FOG gyro over {t:.0} s"
    );
    states(&text, &claim);
}
