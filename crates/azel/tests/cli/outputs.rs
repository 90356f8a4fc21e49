//! Output folders, records, resource caps and failure modes (issue 10): every
//! command that writes a folder follows one rule (missing, empty or marked by
//! the same command; anything else needs `--force`, which writes only azel's
//! files), runs are bounded before they start, and no input makes azel panic.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};

use super::{Dir, TINY_CAMPAIGN};

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("list")
        .map(|e| {
            let e = e.expect("entry");
            let bytes = if e.path().is_file() {
                std::fs::read(e.path()).expect("read")
            } else {
                Vec::new()
            };
            (e.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect()
}

/// A folder holding a user's `summary.json`, `report.md`, `runs.jsonl` and notes.
fn foreign(d: &Dir, name: &str) {
    std::fs::create_dir(d.path().join(name)).expect("mkdir");
    for f in ["summary.json", "report.md", "runs.jsonl", "notes.txt"] {
        d.write(&format!("{name}/{f}"), &format!("the user's {f}\n"));
    }
}

/// Refused without `--force` (nothing touched); with it, only azel's files change.
fn refused_then_forced(d: &Dir, out: &str, args: &[&str], ours: &[&str]) {
    foreign(d, out);
    let before = snapshot(&d.path().join(out));
    d.azel(args).code(2).stderr_has("--force");
    assert_eq!(
        snapshot(&d.path().join(out)),
        before,
        "azel {}: touched on refusal",
        args.join(" ")
    );
    let mut forced = args.to_vec();
    forced.push("--force");
    d.azel(&forced).code(0);
    let after = snapshot(&d.path().join(out));
    for (name, bytes) in &before {
        if !ours.contains(&name.as_str()) {
            assert_eq!(after.get(name), Some(bytes), "{name} changed by --force");
        }
    }
    for name in after.keys() {
        assert!(
            before.contains_key(name) || ours.contains(&name.as_str()),
            "azel {} wrote {name}, not one of its files",
            args.join(" ")
        );
        assert!(!name.ends_with(".tmp"), "a temporary file was left: {name}");
    }
}

#[test]
fn run_keeps_foreign_files_and_force_writes_only_its_own() {
    let d = Dir::new();
    d.write(
        "short.toml",
        &azel_scenario::builtin("open-loop-static")
            .expect("built-in")
            .text
            .replace("duration_s = ", "duration_s = 1.0\n# was "),
    );
    // azel run's own files: what it writes into a fresh folder.
    d.azel(&["run", "short.toml", "--out", "probe"]).code(0);
    let ours: Vec<String> = snapshot(&d.path().join("probe")).into_keys().collect();
    assert!(ours.iter().any(|n| n == ".azel-run"), "{ours:?}");
    let all: Vec<&str> = ours.iter().map(String::as_str).collect();
    refused_then_forced(&d, "o", &["run", "short.toml", "--out", "o"], &all);
    // A second run refreshes its own folder without --force.
    d.azel(&["run", "short.toml", "--out", "o"]).code(0);
    // Another command's folder is foreign.
    d.write("c.toml", TINY_CAMPAIGN);
    d.azel(&["campaign", "c.toml", "--out", "o", "--quiet"])
        .code(2)
        .stderr_has(".azel-run");
}

#[test]
fn campaign_and_merge_keep_foreign_files() {
    let d = Dir::new();
    d.write("c.toml", TINY_CAMPAIGN);
    // azel's own files: what each command writes into a fresh folder.
    let files = |dir: &str| -> Vec<String> { snapshot(&d.path().join(dir)).into_keys().collect() };
    d.azel(&["campaign", "c.toml", "--out", "p", "--quiet"])
        .code(0);
    d.azel(&["campaign", "merge", "p", "--out", "pm"]).code(0);
    let (campaign_files, merge_files) = (files("p"), files("pm"));
    for f in [
        ".azel-campaign",
        "campaign.json",
        "runs.jsonl",
        "summary.json",
        "report.md",
    ] {
        assert!(
            campaign_files.iter().any(|n| n == f),
            "{f} not in {campaign_files:?}"
        );
    }
    let ours: Vec<&str> = campaign_files.iter().map(String::as_str).collect();
    let ours_merge: Vec<&str> = merge_files.iter().map(String::as_str).collect();
    refused_then_forced(
        &d,
        "c",
        &["campaign", "c.toml", "--out", "c", "--quiet"],
        &ours,
    );
    refused_then_forced(
        &d,
        "m",
        &["campaign", "merge", "c", "--out", "m"],
        &ours_merge,
    );
}

#[test]
fn a_corrupt_record_stops_resume_and_merge_naming_file_and_line() {
    let d = Dir::new();
    d.write("c.toml", TINY_CAMPAIGN);
    d.azel(&["campaign", "c.toml", "--out", "c", "--quiet"])
        .code(0);
    let p = d.path().join("c/runs.jsonl");
    let text = std::fs::read_to_string(&p).expect("runs");
    let first = text.lines().next().expect("a line").to_string();
    // "5 of 4 runs": a duplicated line.
    std::fs::write(&p, format!("{text}{first}\n")).expect("write");
    d.azel(&["campaign", "c.toml", "--out", "c", "--quiet", "--resume"])
        .code(2)
        .stderr_has("runs.jsonl:5: run ")
        .stderr_has("appears again (first at line 1)");
    d.azel(&["campaign", "merge", "c", "--out", "m"])
        .code(2)
        .stderr_has("runs.jsonl:5:");
    // A garbled parameter key.
    std::fs::write(&p, text.replacen("coulomb_nm", "coulomb_mn", 1)).expect("write");
    d.azel(&["campaign", "c.toml", "--out", "c", "--quiet", "--resume"])
        .code(2)
        .stderr_has("runs.jsonl:1: corrupt record: checksum");
    // A torn last line is recovered: the run is redone.
    let cut = text.len() - 20;
    std::fs::write(&p, &text[..cut]).expect("write");
    d.azel(&["campaign", "c.toml", "--out", "c", "--quiet", "--resume"])
        .code(0);
    assert_eq!(
        std::fs::read_to_string(&p).expect("runs").lines().count(),
        4
    );
}

#[test]
fn runs_past_their_caps_exit_2_with_the_estimate_and_the_way_up() {
    let d = Dir::new();
    let base = azel_scenario::builtin("coasting-frictionless")
        .expect("built-in")
        .text;
    d.write(
        "long.toml",
        &base
            .replace("duration_s = 20.0", "duration_s = 1e6")
            .replace("trace_rate_hz = 100.0", "trace_rate_hz = 1.0"),
    );
    d.azel(&["run", "long.toml", "--out", "o"])
        .code(2)
        .stderr_has("1000000000 controller samples")
        .stderr_has("--max-samples 1000000000")
        .stderr_has("duration_s");
    // 7,000 s traced at 1 kHz: 7e6 rows of 22 values, 1.23 GB of trace.
    d.write(
        "dense.toml",
        &base
            .replace("duration_s = 20.0", "duration_s = 7000.0")
            .replace("trace_rate_hz = 100.0", "trace_rate_hz = 1000.0"),
    );
    d.azel(&["run", "dense.toml", "--out", "o"])
        .code(2)
        .stderr_has("7000002 rows of 22 values) needs 1232 MB of memory")
        .stderr_has("simulation.trace_rate_hz")
        .stderr_has("--max-trace-mb");
    d.azel(&[
        "run",
        "coasting-frictionless",
        "--out",
        "o",
        "--max-output-mb",
        "0",
    ])
    .code(2)
    .stderr_has("trace.csv would take about")
    .stderr_has("--max-output-mb 1");
    assert!(
        !d.path().join("o").exists(),
        "no folder made for a refused run"
    );
    // Shorter than one sample.
    d.write(
        "blink.toml",
        &base.replace("duration_s = 20.0", "duration_s = 0.0004"),
    );
    d.azel(&["run", "blink.toml", "--out", "o"])
        .code(2)
        .stderr_has("duration_s")
        .stderr_has("at least one controller sample");
}

#[test]
fn flags_past_their_caps_exit_2() {
    let d = Dir::new();
    d.write("c.toml", TINY_CAMPAIGN);
    d.azel(&[
        "campaign",
        "c.toml",
        "--out",
        "o",
        "--threads",
        "100000",
        "--force",
    ])
    .code(2)
    .stderr_has("--threads 100000: at most 1024");
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let more = (cores + 1).to_string();
    d.azel(&["campaign", "c.toml", "--out", "o", "--threads", &more])
        .code(2)
        .stderr_has("pass --force");
    d.azel(&["campaign", "c.toml", "--out", "o", "--runs", "10000000000"])
        .code(2)
        .stderr_has("at most 1000000 runs");
    d.azel(&["design", "fig10-inertial-static", "--map-points", "100000"])
        .code(2)
        .stderr_has("--map-points 100000: at most 1000");
    // An input file of 17 MiB is refused before it is read.
    let big = "# padding\n".repeat((17 << 20) / 10 + 1);
    d.write("big.toml", &big);
    d.azel(&["run", "big.toml", "--out", "o"])
        .code(2)
        .stderr_has("at most 16 MiB");
    assert!(!d.path().join("o").exists());
}

#[test]
fn a_closed_stdout_ends_quietly() {
    let d = Dir::new();
    for args in [
        &["scenarios"][..],
        &["scenarios", "show", "fig10-inertial-lugre", "--resolved"],
    ] {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader); // the reader is gone, as after `| head -c1`
        let out = Command::new(env!("CARGO_BIN_EXE_azel"))
            .args(args)
            .current_dir(d.path())
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .expect("run azel");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn trace_time_is_k_over_rate_in_plain_decimals() {
    let d = Dir::new();
    d.azel(&["run", "coasting-frictionless", "--out", "o"])
        .code(0);
    let trace = std::fs::read_to_string(d.path().join("o/trace.csv")).expect("trace");
    for (k, line) in trace.lines().skip(1).enumerate() {
        let t = line.split(',').next().expect("t_s");
        // 100 Hz rows: t = k / 100, printed as the decimal it is.
        assert_eq!(t.parse::<f64>().expect("a number"), k as f64 / 100.0, "{t}");
        assert!(!t.contains('e') && t.len() <= 5, "row {k}: {t}");
    }
    assert!(
        !trace.contains("e-2,"),
        "exponent form where a decimal fits"
    );
}

#[test]
fn a_long_run_reports_progress_on_stderr() {
    let d = Dir::new();
    let base = azel_scenario::builtin("coasting-frictionless")
        .expect("built-in")
        .text;
    // 5,000 s at 1 kHz, 1 Hz trace: 5 * 10^6 samples, the progress threshold.
    d.write(
        "long.toml",
        &base
            .replace("duration_s = 20.0", "duration_s = 5000.0")
            .replace("trace_rate_hz = 100.0", "trace_rate_hz = 1.0"),
    );
    d.azel(&["run", "long.toml", "--out", "o"])
        .code(0)
        .stderr_has("coasting-frictionless: simulating 5000 s; progress every 10 s");
}
