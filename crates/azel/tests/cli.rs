//! The `azel` command line as users and scripts see it: commands, output files and
//! exit codes (DESIGN.md contract: 0 ok, 1 a spec failed, 2 bad usage or input,
//! 3 diverged). One test binary with a small harness, after ripgrep's `tests/`.

use std::path::{Path, PathBuf};
use std::process::Command;

use azel_scenario::{builtin, builtins, load_str};

#[path = "cli/outputs.rs"]
mod outputs;
#[path = "cli/paper.rs"]
mod paper;
#[path = "cli/validation.rs"]
mod validation;

#[path = "cli/identify.rs"]
mod identify;

#[path = "cli/budget.rs"]
mod budget;
#[path = "cli/mission.rs"]
mod mission;

/// A temporary folder to work in (deleted on drop).
struct Dir {
    tmp: tempfile::TempDir,
}

impl Dir {
    fn new() -> Self {
        Dir {
            tmp: tempfile::tempdir().expect("a temporary folder"),
        }
    }

    fn path(&self) -> &Path {
        self.tmp.path()
    }

    /// Writes `text` to `name` in the folder and returns its path.
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path().join(name);
        std::fs::write(&p, text).expect("write a test file");
        p
    }

    /// `azel ARGS` run in this folder.
    fn azel(&self, args: &[&str]) -> Run {
        let out = Command::new(env!("CARGO_BIN_EXE_azel"))
            .args(args)
            .current_dir(self.path())
            .output()
            .expect("run azel");
        Run {
            args: args.join(" "),
            code: out.status.code(),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }
}

/// What one invocation did.
struct Run {
    args: String,
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Run {
    /// Asserts the exit code, printing everything on failure.
    fn code(&self, want: i32) -> &Self {
        assert_eq!(
            self.code,
            Some(want),
            "azel {}\n--- stdout\n{}\n--- stderr\n{}",
            self.args,
            self.stdout,
            self.stderr
        );
        self
    }

    fn stderr_has(&self, fragment: &str) -> &Self {
        assert!(
            self.stderr.contains(fragment),
            "azel {}: {fragment:?} not in stderr:\n{}",
            self.args,
            self.stderr
        );
        self
    }
}

#[test]
fn scenarios_lists_every_builtin() {
    let d = Dir::new();
    let r = d.azel(&["scenarios"]);
    r.code(0);
    for b in builtins() {
        assert!(r.stdout.contains(b.name), "{}", r.stdout);
        assert!(r.stdout.contains(b.description), "{}", r.stdout);
    }
}

#[test]
fn scenarios_show_prints_the_file_as_written() {
    let d = Dir::new();
    for b in builtins() {
        let r = d.azel(&["scenarios", "show", b.name]);
        r.code(0);
        assert_eq!(r.stdout, b.text);
        // What a user copies loads to the same scenario.
        assert_eq!(
            load_str(&r.stdout, "shown.toml").unwrap(),
            b.load().unwrap()
        );
    }
}

#[test]
fn scenarios_show_resolved_round_trips() {
    let d = Dir::new();
    for b in builtins() {
        let r = d.azel(&["scenarios", "show", b.name, "--resolved"]);
        r.code(0);
        assert!(r.stdout.contains("[plant.inertia]"), "{}", r.stdout);
        assert!(r.stdout.contains("[simulation]"), "{}", r.stdout);
        assert_eq!(
            load_str(&r.stdout, "resolved.toml").unwrap_or_else(|e| panic!("{e}")),
            b.load().unwrap()
        );
    }
}

#[test]
fn scenarios_show_accepts_a_file() {
    let d = Dir::new();
    d.write("mine.toml", "name = \"mine\"\nduration_s = 2.0\n");
    let r = d.azel(&["scenarios", "show", "mine.toml", "--resolved"]);
    r.code(0);
    assert!(r.stdout.contains("gear_ratio = 108.0"), "{}", r.stdout);
}

#[test]
fn bad_scenario_file_exits_2_naming_file_line_field_value_and_range() {
    let d = Dir::new();
    d.write(
        "bad.toml",
        "name = \"bad\"\nduration_s = 1.0\n[plant.elevation.drive]\ngear_ratio = -202\n",
    );
    d.azel(&["run", "bad.toml"])
        .code(2)
        .stderr_has("error: bad.toml:4:14: plant.elevation.drive.gear_ratio = -202")
        .stderr_has("expected a finite number > 0");
    // No output folder for a scenario that did not load.
    assert!(!d.path().join("results").exists());
}

#[test]
fn unknown_field_exits_2_with_a_suggestion() {
    let d = Dir::new();
    d.write("typo.toml", "name = \"typo\"\nduration = 1.0\n");
    d.azel(&["run", "typo.toml"])
        .code(2)
        .stderr_has("typo.toml:2:1: duration: unknown field")
        .stderr_has("did you mean `duration_s`?");
}

#[test]
fn missing_file_exits_2_naming_the_path() {
    let d = Dir::new();
    d.azel(&["run", "no/such/scenario.toml"])
        .code(2)
        .stderr_has("no/such/scenario.toml: cannot read the scenario file");
    d.azel(&["run", "no-such-builtin"])
        .code(2)
        .stderr_has("`no-such-builtin` is neither a scenario file nor a built-in")
        .stderr_has("coasting-frictionless");
    d.azel(&["scenarios", "show", "no-such-builtin"]).code(2);
}

#[test]
fn bad_usage_exits_2() {
    let d = Dir::new();
    d.azel(&["frobnicate"]).code(2).stderr_has("frobnicate");
    d.azel(&["run"]).code(2).stderr_has("SCENARIO");
    d.azel(&["run", "coasting-frictionless", "--bogus"]).code(2);
    d.azel(&["scenarios", "show"]).code(2);
}

#[test]
fn no_subcommand_prints_help() {
    let d = Dir::new();
    let r = d.azel(&[]);
    r.code(0);
    assert!(r.stdout.contains("Usage"), "{}", r.stdout);
    assert!(r.stdout.contains("scenarios"), "{}", r.stdout);
    d.azel(&["--help"]).code(0);
    d.azel(&["--version"]).code(0);
}

#[test]
fn unwritable_output_folder_exits_2_naming_it() {
    let d = Dir::new();
    // A file where the folder should be.
    d.write("taken", "");
    d.azel(&["run", "coasting-frictionless", "--out", "taken/sub"])
        .code(2)
        .stderr_has("taken/sub: cannot create the output folder");
}

#[test]
fn run_builtin_writes_summary_and_trace() {
    let d = Dir::new();
    let r = d.azel(&["run", "coasting-frictionless", "--out", "out"]);
    r.code(0);
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(d.path().join("out/summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    assert_eq!(summary["scenario"], "coasting-frictionless");
    assert_eq!(summary["duration_s"], 20.0);
    assert!(summary["metrics"].is_object());
    assert!(summary["specs"].is_array());
    let _: azel_sim::Summary =
        serde_json::from_value(summary).expect("summary.json has the Summary fields");
    let trace = std::fs::read_to_string(d.path().join("out/trace.csv")).expect("trace.csv");
    let header = trace.lines().next().expect("a header row");
    assert!(header.split(',').any(|c| c == "t_s"), "{header}");
    assert!(trace.lines().count() > 1, "no data rows");
    assert!(r.stdout.contains("coasting-frictionless"), "{}", r.stdout);
}

#[test]
fn run_defaults_to_results_named_after_the_scenario() {
    let d = Dir::new();
    d.write(
        "mine.toml",
        &builtin("coasting-frictionless")
            .unwrap()
            .text
            .replace("name = \"coasting-frictionless\"", "name = \"mine\"")
            .replace("duration_s = 20.0", "duration_s = 1.0"),
    );
    d.azel(&["run", "mine.toml"]).code(0);
    assert!(d.path().join("results/mine/summary.json").is_file());
    assert!(d.path().join("results/mine/trace.csv").is_file());
}

#[test]
fn run_check_passes_without_specs() {
    // Open-loop scenarios carry no specs: `--check` passes (exit 0) and says so.
    let d = Dir::new();
    d.azel(&["run", "open-loop-static", "--out", "o", "--check"])
        .code(0)
        .stderr_has("has no specs (an open-loop run): nothing was checked");
}

#[test]
fn run_diverged_exits_3_with_time_and_state() {
    // The coasting axes start at 0.5 rad/s; a divergence limit of 0.1 rad/s stops
    // the run at once.
    let d = Dir::new();
    let text = builtin("coasting-frictionless")
        .unwrap()
        .text
        .replace("[simulation]", "[simulation]\nmax_rate_rad_s = 0.1");
    d.write("runaway.toml", &text);
    d.azel(&["run", "runaway.toml", "--out", "o"])
        .code(3)
        .stderr_has("diverged at t = ");
}

#[test]
fn run_check_exits_1_when_a_spec_fails() {
    // The paper's pointing spec with an impossible limit: the run completes, and
    // `--check` reports the failed spec with exit 1 (0 without --check).
    let d = Dir::new();
    let text = builtin("fig10-inertial-lugre")
        .unwrap()
        .text
        .replace("duration_s = 160.0", "duration_s = 20.0")
        .replace(
            "[control]",
            "[control.specs]\ninertial_pointing_mrad = 1e-4\n\n[control]",
        );
    d.write("strict.toml", &text);
    d.azel(&["run", "strict.toml", "--out", "o", "--check"])
        .code(1);
    d.azel(&["run", "strict.toml", "--out", "o2"]).code(0);
}

#[test]
fn invalid_explicit_gains_exit_2_naming_the_gain() {
    // Explicit gains written out from the paper design, with one made negative.
    let mut s = builtin("fig8-position-steps").unwrap().load().unwrap();
    let mut control = s.control.clone().unwrap();
    let mut cfg = *azel_scenario::resolve(&s).unwrap().config().unwrap();
    cfg.position[1].kd_v_s_per_rad = -1.0;
    control.design = azel_scenario::DesignChoice::Explicit;
    control.gains = Some(cfg);
    s.control = Some(control);
    let d = Dir::new();
    d.write("gains.toml", &s.to_toml().unwrap());
    d.azel(&["run", "gains.toml", "--out", "o"])
        .code(2)
        .stderr_has("control.gains.position[1].kd_v_s_per_rad");
}

/// A two-run campaign of 0.3 s scenarios, quick enough for the CLI tests.
const TINY_CAMPAIGN: &str = r#"
name = "tiny"
base = "fig10-inertial-lugre"
duration_s = 0.3
controllers = ["cascade", "friction-compensation"]
runs = 4
seed = 7

[[dispersion]]
parameter = "plant.*.friction.*.coulomb_nm"
distribution = "uniform"
width = 0.3
"#;

#[test]
fn campaign_runs_shards_merges_and_resumes() {
    let d = Dir::new();
    d.write("c.toml", TINY_CAMPAIGN);
    let r = d.azel(&[
        "campaign",
        "c.toml",
        "--out",
        "all",
        "--quiet",
        "--threads",
        "2",
    ]);
    r.code(0);
    assert!(r.stdout.contains("pass rate"), "{}", r.stdout);
    for f in [
        "campaign.json",
        "runs.jsonl",
        "summary.json",
        "report.md",
        "report.html",
        "pointing-histogram.svg",
        "worst-cascade.toml",
    ] {
        assert!(d.path().join("all").join(f).is_file(), "{f}");
    }
    // The HTML report is well-formed XML, names both controllers, fetches nothing.
    let html = std::fs::read_to_string(d.path().join("all/report.html")).unwrap();
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    roxmltree::Document::parse_with_options(&html, opts).expect("report.html is well-formed");
    assert!(html.contains("cascade") && html.contains("friction-compensation"));
    for bad in ["<script", "<link", "src=\"http", "href=\"http"] {
        assert!(!html.contains(bad), "report.html has {bad}");
    }
    // The worst run re-runs alone with `azel run`.
    d.azel(&["run", "all/worst-cascade.toml", "--out", "worst"])
        .code(0);
    // A second run into the same folder is refused; --resume finds nothing to do.
    d.azel(&["campaign", "c.toml", "--out", "all", "--quiet"])
        .code(2)
        .stderr_has("--resume");
    let r = d.azel(&["campaign", "c.toml", "--out", "all", "--quiet", "--resume"]);
    r.code(0);
    assert!(
        r.stdout.contains("0 runs now (4 already done)"),
        "{}",
        r.stdout
    );
    d.azel(&[
        "campaign", "c.toml", "--out", "s1", "--shard", "1/2", "--quiet",
    ])
    .code(0);
    d.azel(&["campaign", "merge", "s1", "--out", "m"])
        .code(2)
        .stderr_has("missing");
    d.azel(&[
        "campaign", "c.toml", "--out", "s2", "--shard", "2/2", "--quiet",
    ])
    .code(0);
    d.azel(&["campaign", "merge", "s1", "s2", "all", "--out", "m"])
        .code(2)
        .stderr_has("overlapping");
    d.azel(&["campaign", "merge", "s1", "s2", "--out", "m"])
        .code(0);
    let read = |p: &str| std::fs::read_to_string(d.path().join(p)).unwrap();
    assert_eq!(read("m/summary.json"), read("all/summary.json"));
}

#[test]
fn campaign_bad_input_exits_2_before_running() {
    let d = Dir::new();
    d.write(
        "typo.toml",
        &TINY_CAMPAIGN.replace("coulomb_nm\"", "coulom_nm\""),
    );
    d.azel(&["campaign", "typo.toml", "--out", "o"])
        .code(2)
        .stderr_has("did you mean `plant.*.friction.*.coulomb_nm`");
    d.write("c.toml", TINY_CAMPAIGN);
    d.azel(&["campaign", "c.toml", "--runs", "0", "--out", "o"])
        .code(2)
        .stderr_has("at least 1 run");
    d.azel(&["campaign", "c.toml", "--shard", "3/2", "--out", "o"])
        .code(2)
        .stderr_has("1 <= K <= N");
    d.azel(&["campaign", "nope.toml", "--out", "o"])
        .code(2)
        .stderr_has("nope.toml");
    assert!(!d.path().join("o").join("runs.jsonl").exists());
}

#[test]
fn paper_robustness_is_listed_and_shown() {
    let d = Dir::new();
    let r = d.azel(&["scenarios"]);
    r.code(0);
    assert!(r.stdout.contains("paper-robustness"), "{}", r.stdout);
    let r = d.azel(&["scenarios", "show", "paper-robustness"]);
    r.code(0);
    assert_eq!(
        r.stdout,
        azel_campaign::builtin::builtin("paper-robustness")
            .unwrap()
            .text
    );
}

// ---------------------------------------------------------------- azel design

impl Run {
    fn stdout_has(&self, fragment: &str) -> &Self {
        assert!(
            self.stdout.contains(fragment),
            "azel {}: {fragment:?} not in stdout:\n{}",
            self.args,
            self.stdout
        );
        self
    }
}

#[test]
fn design_prints_gains_formulas_margins_and_regions() {
    let d = Dir::new();
    let r = d.azel(&["design", "fig10-inertial-lugre"]);
    r.code(0)
        .stdout_has("=== azimuth ===")
        .stdout_has("=== elevation ===")
        .stdout_has("position.kd_v_s_per_rad")
        .stdout_has("eq. (9): K_d = (2 sqrt(K K_p) - a)/K")
        .stdout_has("inputs: K = ")
        .stdout_has("sampled at 1000 Hz")
        .stdout_has("phase margin ")
        .stdout_has("closed-loop poles")
        .stdout_has("cascade_as_built")
        .stdout_has("K_i/K_i,max")
        .stdout_has("deg by sampling")
        .stdout_has("predicted amplitude")
        .stdout_has("every design point is inside its stable region");
}

/// Issue 9: the text reads in engineering notation with SI units, lists only
/// the inertial law in use (all with `--all`), separates its columns, and
/// reports no sensitivity peak at the edge of the frequency grid.
#[test]
fn design_text_reads_as_an_engineer_writes() {
    let d = Dir::new();
    let r = d.azel(&["design", "fig10-inertial-lugre"]);
    r.code(0)
        .stdout_has("J_max = 41 kg m^2")
        .stdout_has("e_max = 1 mrad")
        .stdout_has("position.kp_v_per_rad = 346.8 V/rad")
        .stdout_has("position.e_lim_rad = 3.12 mrad")
        .stdout_has("no peak inside the grid")
        .stdout_has(" | continuous ")
        .stdout_has("--all lists them");
    let out = &r.stdout;
    // A dimensionless gain is a bare number: no unit "1" or "-" after it.
    let kp = out
        .lines()
        .find_map(|l| l.trim().strip_prefix("cascade.outer_kp_small = "))
        .expect("the outer K_p is listed");
    assert!(kp.parse::<f64>().is_ok(), "a bare number: {kp:?}");
    // No scientific notation with six decimals, no unit "1" or "-" after a value.
    for line in out.lines() {
        let l = line.trim_end();
        assert!(
            !l.contains("e0 ") && !l.contains("e1 ") && !l.contains("e-1"),
            "{l}"
        );
        assert!(
            !l.ends_with(" 1") && !l.ends_with(" -"),
            "unit 1 or - in {l:?}"
        );
        assert!(!l.contains("100000"), "grid edge in {l:?}");
        assert!(!l.contains("= inf"), "inf in {l:?}");
    }
    assert!(
        !out.contains("friction_comp.kp_v_s_per_rad"),
        "not the law in use"
    );
    let all = d.azel(&["design", "fig10-inertial-lugre", "--all"]);
    all.code(0).stdout_has("friction_comp.kp_v_s_per_rad = ");
    assert!(!all.stdout.contains("--all lists them"));
}

#[test]
fn design_json_parses_with_continuous_and_sampled_margins() {
    let d = Dir::new();
    let r = d.azel(&["design", "fig10-inertial-lugre", "--json"]);
    r.code(0);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).expect("--json prints JSON");
    assert_eq!(v["scenario"], "fig10-inertial-lugre");
    assert!(!v["provenance"].as_array().unwrap().is_empty());
    let axes = v["report"]["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 2);
    for a in axes {
        let names: Vec<&str> = a["loops"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["name"].as_str().unwrap())
            .collect();
        assert_eq!(
            names,
            [
                "position_pd",
                "position_fine_pid",
                "inner_rate_pi",
                "outer_eq14_model",
                "cascade_as_built"
            ]
        );
        let c = &a["loops"][4];
        let pm_c = c["continuous"]["phase_margin_deg"].as_f64().unwrap();
        let pm_d = c["sampled"]["phase_margin_deg"].as_f64().unwrap();
        assert!(pm_d < pm_c, "sampled {pm_d} < continuous {pm_c}");
        assert!(c["region_sampled"]["inside"].as_bool().unwrap());
        assert!(!a["hunting"].as_array().unwrap().is_empty());
    }
}

#[test]
fn design_in_position_mode_shows_the_simulated_limit_cycle() {
    let d = Dir::new();
    d.azel(&["design", "fig8-position-steps"])
        .code(0)
        .stdout_has("simulated (last 3 s of the run): amplitude");
}

#[test]
fn design_plot_writes_bode_and_fig6_svgs_that_parse() {
    let d = Dir::new();
    d.azel(&[
        "design",
        "fig10-inertial-lugre",
        "--plot",
        "plots",
        "--map-points",
        "40",
    ])
    .code(0)
    .stdout_has("wrote ");
    let dir = d.path().join("plots");
    for axis in ["azimuth", "elevation"] {
        for l in [
            "position_pd",
            "position_fine_pid",
            "inner_rate_pi",
            "outer_eq14_model",
            "cascade_as_built",
        ] {
            let text = std::fs::read_to_string(dir.join(format!("bode-{axis}-{l}.svg")))
                .unwrap_or_else(|e| panic!("bode-{axis}-{l}.svg: {e}"));
            let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
            let texts: Vec<&str> = doc
                .descendants()
                .filter(|n| n.has_tag_name("text"))
                .filter_map(|n| n.text())
                .map(str::trim)
                .collect();
            for want in [
                "continuous",
                "sampled 1000 Hz",
                "magnitude (dB)",
                "phase (deg)",
                "frequency (rad/s)",
            ] {
                assert!(
                    texts.contains(&want),
                    "{axis} {l}: {want:?} not in {texts:?}"
                );
            }
            assert!(
                doc.descendants().any(|n| n.has_tag_name("polyline")),
                "{axis} {l}: no curve"
            );
            // The margins are marked on the plot with the values of the text.
            let all: String = texts.join("\n");
            if l == "cascade_as_built" {
                assert!(all.contains("phase margin 50.0 deg"), "{axis} {l}: {all}");
                assert!(all.contains("gain margin +"), "{axis} {l}: {all}");
            }
        }
        let text = std::fs::read_to_string(dir.join(format!("fig6-map-{axis}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("the map SVG is XML");
        let all: String = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(all.contains("boundary (14)"), "{axis}: {all}");
        assert!(all.contains("design point"), "{axis}: {all}");
        assert!(all.contains("phase margin (deg)"), "{axis}: {all}");
        assert!(
            !all.contains("outer_eq14_model") && !all.contains("cascade_as_built"),
            "{axis}: internal loop names in the title: {all}"
        );
        let text =
            std::fs::read_to_string(dir.join(format!("fig6-map-sampled-{axis}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("the sampled map SVG is XML");
        let all: String = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(
            all.contains("sampled boundary (1000 Hz, numeric)"),
            "{axis}: {all}"
        );
        assert!(all.contains("boundary (14)"), "{axis}: {all}");
    }
}

#[test]
fn design_bad_input_exits_2() {
    let d = Dir::new();
    d.azel(&["design", "no-such-scenario"])
        .code(2)
        .stderr_has("no-such-scenario");
    // Inverted and empty map ranges.
    d.azel(&[
        "design",
        "fig10-inertial-lugre",
        "--plot",
        "p",
        "--map-kp",
        "5,1",
    ])
    .code(2)
    .stderr_has("kp");
    d.azel(&[
        "design",
        "fig10-inertial-lugre",
        "--plot",
        "p",
        "--map-ki",
        "3,3",
    ])
    .code(2)
    .stderr_has("ki");
    // A grid where every gain is unstable.
    d.azel(&[
        "design",
        "fig10-inertial-lugre",
        "--plot",
        "p",
        "--map-ki",
        "1e4,2e4",
        "--map-points",
        "10",
    ])
    .code(2)
    .stderr_has("unstable");
    // Non-physical parameters.
    let p = d.write(
        "bad.toml",
        "name = \"bad\"\nduration_s = 1.0\n[plant.inertia]\niyy2_kg_m2 = -20.0\n",
    );
    d.azel(&["design", p.to_str().unwrap()])
        .code(2)
        .stderr_has("iyy2");
}

#[test]
fn an_unstable_explicit_design_is_warned_about_before_simulating_and_fails_check() {
    // The paper's cascade with its inner rate gain 100 times too high: the sampled
    // inner loop is unstable at 1 kHz. It must be said before the run, recorded in
    // summary.json, and fail --check even if no spec is violated.
    let mut s = builtin("fig10-inertial-static").unwrap().load().unwrap();
    let mut cfg = *azel_scenario::resolve(&s).unwrap().config().unwrap();
    if let azel_control::InertialLaw::Cascade(c) = &mut cfg.inertial {
        for axis in c.iter_mut() {
            axis.inner_kp_v_s_per_rad *= 100.0;
        }
    }
    let mut control = s.control.clone().unwrap();
    control.design = azel_scenario::DesignChoice::Explicit;
    control.gains = Some(cfg);
    s.control = Some(control);
    s.duration_s = 0.5;
    let d = Dir::new();
    d.write("hot.toml", &s.to_toml().unwrap());
    let r = d.azel(&["run", "hot.toml", "--out", "o", "--check"]);
    r.code(1).stderr_has("[unstable-loop]");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("o/summary.json")).unwrap())
            .unwrap();
    let warnings = summary["warnings"].as_array().expect("a warnings list");
    assert!(
        warnings
            .iter()
            .any(|w| w["code"] == "unstable-loop"
                && w["message"].as_str().unwrap().contains("inner")),
        "{warnings:?}"
    );
    // The paper's own design warns about nothing.
    let ok = d.azel(&["run", "fig10-inertial-static", "--out", "p"]);
    assert!(!ok.stderr.contains("warning:"), "{}", ok.stderr);
}

#[test]
fn impossible_timing_exits_2_naming_the_field_and_range() {
    let d = Dir::new();
    d.write(
        "late.toml",
        "name = \"late\"\nduration_s = 1.0\n[simulation]\ncomputation_delay_s = 2e-3\n",
    );
    d.azel(&["run", "late.toml"])
        .code(2)
        .stderr_has("late.toml:4:")
        .stderr_has("simulation.computation_delay_s = 2e-3")
        .stderr_has("[0, 0.001] s");
    d.write(
        "rate.toml",
        "name = \"rate\"\nduration_s = 1.0\n[simulation]\ncontrol_rate_hz = 300\ntrace_rate_hz = 300\nstep_s = 5e-4\n",
    );
    d.azel(&["run", "rate.toml"])
        .code(2)
        .stderr_has("rate.toml:6:")
        .stderr_has("simulation.step_s")
        .stderr_has("whole number");
    // Without a step the default is one per sample, whatever the rate.
    d.write(
        "any.toml",
        "name = \"any\"\nduration_s = 1.0\n[simulation]\ncontrol_rate_hz = 300\ntrace_rate_hz = 300\n",
    );
    d.azel(&["run", "any.toml"])
        .code(0)
        .stdout_has("300 Hz control, step 3.333 ms)");
    d.write(
        "old.toml",
        "name = \"old\"\nduration_s = 1.0\n[control]\ndesign = \"paper\"\n[control.targets]\nsample_time_s = 1e-3\n",
    );
    d.azel(&["run", "old.toml"])
        .code(2)
        .stderr_has("control.targets.sample_time_s")
        .stderr_has("simulation.control_rate_hz");
}

#[test]
fn scenarios_show_copy_writes_the_scenario_beside_its_log() {
    let d = Dir::new();
    for b in builtins().iter().filter(|b| !b.files.is_empty()) {
        let r = d.azel(&["scenarios", "show", b.name, "--copy", "copy"]);
        r.code(0);
        let toml = d.path().join("copy").join(format!("{}.toml", b.name));
        assert_eq!(std::fs::read_to_string(&toml).unwrap(), b.text);
        for (rel, text) in b.data_files() {
            assert_eq!(
                std::fs::read_to_string(d.path().join("copy").join(rel)).unwrap(),
                text
            );
        }
        // The copy loads from its folder to the built-in scenario, log and all.
        assert_eq!(
            azel_scenario::load_file(&toml).unwrap_or_else(|e| panic!("{e}")),
            b.load().unwrap()
        );
        // A second copy would replace files: refused, nothing written.
        d.azel(&["scenarios", "show", b.name, "--copy", "copy"])
            .code(2)
            .stderr_has("exists");
    }
    d.azel(&["scenarios", "show", "no-such", "--copy", "x"])
        .code(2)
        .stderr_has("built-in");
}
