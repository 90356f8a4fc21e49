//! Robustness of the scenario path the CLI takes (load -> validate -> resolve ->
//! simulate), as a property: for any built-in scenario with one key deleted, its
//! value swapped for an extreme one (0, -0, +-1e308, NaN, +-inf, a string, a
//! boolean, an empty or a 10,000-row array, an empty table) or its key misspelt,
//!
//! - nothing panics;
//! - the outcome is one of the CLI's exit statuses 0 (ran, specs met), 1 (a spec
//!   failed), 2 (bad input) or 3 (diverged);
//! - every load error carries a file:line location, and a misspelt key is
//!   answered with the key it was misspelt from.
//!
//! Each case runs 20 ms of simulated time (the duration is overridden before the
//! mutation, which may then change it). Each built-in is mutated as written and
//! resolved (every field written out). The paper's design is made once per
//! built-in and reused when the mutation leaves what it depends on unchanged.
//!
//! Bounded for CI: `CASES` cases (proptest with a fixed seed, so every run draws
//! the same cases), about 10 s in the test profile on 2 cores (4 s for 192 cases under a load of 15).

#[path = "common/mutate.rs"]
mod mutate;

use std::sync::OnceLock;

use azel_design::design::PaperDesign;
use azel_scenario::{InputErrorKind, Scenario, builtins, load_str, resolve_with_design};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Cases drawn over all the built-ins.
const CASES: u32 = 512;

/// The simulated time of every case, s.
const DURATION_S: f64 = 0.02;

/// A built-in's text with the short duration, its scenario and its paper design.
struct Base {
    name: &'static str,
    table: toml::Table,
    scenario: Scenario,
    design: Option<PaperDesign>,
}

fn bases() -> &'static [Base] {
    static B: OnceLock<Vec<Base>> = OnceLock::new();
    B.get_or_init(|| {
        // Each built-in twice: as written (what users copy) and resolved, every
        // field written out (`azel scenarios show --resolved`), so that every
        // plant, sensor, numerics and controller field is mutated too.
        builtins()
            .iter()
            .flat_map(|b| {
                let resolved = b
                    .load()
                    .expect("built-ins load")
                    .to_toml()
                    .expect("serializes");
                [(b, b.text.to_string()), (b, resolved)]
            })
            .map(|(b, text)| {
                let mut table: toml::Table = toml::from_str(&text).expect("built-ins parse");
                table.insert("duration_s".into(), toml::Value::Float(DURATION_S));
                spread_segments(&mut table);
                // Windows that need the full duration go with it (a settling time
                // and a jitter cut-off are bounded by the run's length).
                if let Some(specs) = table
                    .get_mut("control")
                    .and_then(|c| c.get_mut("specs"))
                    .and_then(|s| s.as_table_mut())
                {
                    for key in [
                        "settling_s",
                        "jitter_cutoff_hz",
                        "inertial_pointing_jitter_mrad",
                    ] {
                        specs.remove(key);
                    }
                }
                let text = toml::to_string(&table).expect("serializes");
                let scenario = load_str(&text, b.name).expect("built-ins load");
                let design = scenario
                    .control
                    .as_ref()
                    .filter(|c| c.design == azel_scenario::DesignChoice::Paper)
                    .map(|_| azel_scenario::resolve::paper_design(&scenario).expect("designs"));
                Base {
                    name: b.name,
                    table,
                    scenario,
                    design,
                }
            })
            .collect()
    })
}

/// A mission's segments must start inside the run and settle inside their
/// segment: spread them evenly over the shortened run, without settling time.
fn spread_segments(table: &mut toml::Table) {
    let segments = table
        .get_mut("control")
        .and_then(|c| c.get_mut("segments"))
        .and_then(|s| s.as_array_mut());
    if let Some(segments) = segments {
        let n = segments.len() as f64;
        for (i, seg) in segments.iter_mut().enumerate() {
            if let Some(t) = seg.as_table_mut() {
                t.insert(
                    "start_s".into(),
                    toml::Value::Float(DURATION_S * i as f64 / n),
                );
                if let Some(specs) = t.get_mut("specs").and_then(|v| v.as_table_mut()) {
                    specs.remove("settling_s");
                }
            }
        }
    }
}

/// The design of `base` when `s` would be designed the same way.
fn reusable(base: &Base, s: &Scenario) -> Option<PaperDesign> {
    let (Some(c), Some(bc)) = (&s.control, &base.scenario.control) else {
        return None;
    };
    let same = s.plant == base.scenario.plant
        && s.sensors.gyro == base.scenario.sensors.gyro
        && c.targets == bc.targets
        && s.simulation.control_rate_hz == base.scenario.simulation.control_rate_hz;
    if same { base.design.clone() } else { None }
}

/// The exit status the CLI gives for `text` (`main.rs`: 0 ok, 1 spec failed,
/// 2 bad input, 3 diverged), checking what a load error must carry.
fn outcome(base: &Base, text: &str, misspelt: Option<&str>) -> Result<i32, TestCaseError> {
    let origin = format!("{}.toml", base.name);
    let s = match load_str(text, &origin) {
        Ok(s) => s,
        Err(e) => {
            let msg = e.to_string();
            let input = e.input().expect("text inputs give input errors");
            prop_assert!(
                input.location.is_some(),
                "a load error without a location:\n{msg}\n--- input:\n{text}"
            );
            // Located in the scenario, or in the log it replays (a mutated
            // `columns` table makes the log's header the error).
            let log = base
                .table
                .get("base_motion")
                .and_then(|b| b.get("file"))
                .and_then(|f| f.as_str())
                .and_then(|f| f.rsplit('/').next());
            let in_log = log.is_some_and(|f| msg.contains(&format!("{f}:")));
            prop_assert!(msg.starts_with(&format!("{origin}:")) || in_log, "{msg}");
            if let (Some(key), InputErrorKind::UnknownField) = (misspelt, input.kind)
                && key.chars().count() >= 4
            {
                prop_assert!(
                    input.suggestion.is_some(),
                    "misspelt `{key}` without a suggestion:\n{msg}"
                );
            }
            return Ok(2);
        }
    };
    let r = match resolve_with_design(&s, reusable(base, &s)) {
        Ok(r) => r,
        Err(_) => return Ok(2),
    };
    Ok(match r.run() {
        Ok(out) if out.summary.pass => 0,
        Ok(_) => 1,
        Err(azel_sim::SimError::Diverged { .. }) => 3,
        Err(azel_sim::SimError::Invalid { .. }) => 2,
    })
}

#[test]
fn mutated_builtin_scenarios_give_an_exit_status_and_located_errors() {
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let n = bases().len();
    let counts_cell = std::cell::RefCell::new([0u32; 4]);
    runner
        .run(&(0..n, mutate::mutation()), |(b, (p, m))| {
            let base = &bases()[b];
            let mut table = base.table.clone();
            let paths = mutate::paths(&table);
            let path = &paths[p % paths.len()];
            let misspelt = mutate::apply(&mut table, path, &m);
            let Ok(text) = toml::to_string(&table) else {
                // Not every mutated tree is a TOML document (e.g. an array of
                // tables turned into a mixed array); nothing to load.
                return Ok(());
            };
            let code = outcome(base, &text, misspelt.as_deref())?;
            prop_assert!((0..=3).contains(&code));
            counts_cell.borrow_mut()[code as usize] += 1;
            Ok(())
        })
        .unwrap();
    // The property saw every kind of outcome it claims to cover.
    let counts = counts_cell.into_inner();
    eprintln!("exit statuses 0/1/2/3: {counts:?}");
    assert!(
        counts[0] + counts[1] > 0,
        "no mutated scenario ran: {counts:?}"
    );
    assert!(counts[2] > 0, "no mutated scenario was refused: {counts:?}");
}
