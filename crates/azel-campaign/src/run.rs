//! Running a campaign: each run samples the plant, simulates it with every
//! controller under test (gains designed from the nominal plant), and appends one
//! JSON line to `DIR/runs.jsonl` as soon as it finishes.
//!
//! Output folder:
//! - `campaign.json`: the manifest (the campaign file, the resolved base scenario,
//!   the shard, a fingerprint); `--resume` and `merge` check it;
//! - `runs.jsonl`: one [`RunRecord`] per line, in completion order (readers sort
//!   by `run`); appended and flushed line by line, so a killed campaign keeps every
//!   run it finished. A torn last line (killed while writing) is dropped on resume;
//! - `summary.json`, `report.md`, `worst-<controller>.toml` when the runs are done
//!   (these, `campaign.json` and a merged `runs.jsonl` are written atomically:
//!   [`azel_sim::output`]).
//!
//! # Records are verified, not trusted
//!
//! Each line carries what identifies it: the campaign fingerprint (the first 128
//! bits of the SHA-256 of the campaign file and the resolved base scenario, as in
//! `campaign.json`), the seed, the run index, and a CRC-32 (IEEE) of the line's
//! own content (the record serialized with an empty `checksum`). `--resume` and
//! `merge` read every line back through [`read_records`], which refuses, naming
//! the file and line: text that is not a record, a checksum that does not match
//! (a garbled key or value), a foreign fingerprint or seed, a run index outside
//! the campaign or the folder's shard, a run present twice, and parameters other
//! than those `(seed, run)` samples. Only a torn last line (no newline: the write
//! a kill interrupted) is dropped, and cut from the file on resume.
//!
//! Sharding: shard `K/N` (1-based) takes the runs `i` with `i % N == K - 1`.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use azel_scenario::Scenario;
use azel_sim::{RunOutput, RunSpec, SimError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use sha2::{Digest, Sha256};

use crate::sample::{Sample, sample};
use crate::spec::{Campaign, CampaignError, CampaignFile, Controller};

/// `--shard K/N`: the K-th (1-based) of N disjoint slices of the runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, from 1.
    pub index: u64,
    /// N.
    pub count: u64,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 1, count: 1 }
    }
}

impl Shard {
    /// Parses `K/N`; `1 <= K <= N`.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s}: expected K/N with 1 <= K <= N (e.g. 3/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            k.trim().parse::<u64>().map_err(|_| bad())?,
            n.trim().parse::<u64>().map_err(|_| bad())?,
        );
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether run `i` belongs to this shard.
    pub fn contains(&self, run: u64) -> bool {
        run % self.count == self.index - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// It ran to the end (specs may still fail).
    Ran,
    /// The plant diverged (every spec counts as failed).
    Diverged,
    /// The sampled scenario or the controller was refused (every spec counts as failed).
    Invalid,
}

/// One spec verdict of one run (the value is absent when it was not finite).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// `name.axis`, e.g. `inertial_pointing.azimuth`.
    pub spec: String,
    /// Measured value.
    pub value: Option<f64>,
    /// Limit.
    pub limit: f64,
    /// Whether it passed.
    pub pass: bool,
}

/// One controller's result in one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerResult {
    /// The controller's name.
    pub controller: String,
    /// How the simulation ended.
    pub outcome: Outcome,
    /// Why it did not run, when it did not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// Every finite metric, `axis.name` to value (units in the names).
    pub metrics: BTreeMap<String, f64>,
    /// Every spec verdict.
    pub specs: Vec<Verdict>,
    /// Whether every spec passed (false when it did not run).
    pub pass: bool,
}

impl ControllerResult {
    /// The largest spec value (the pointing error, mrad, in inertial mode);
    /// infinite when the run did not complete.
    pub fn worst_value(&self) -> f64 {
        if self.outcome != Outcome::Ran {
            return f64::INFINITY;
        }
        self.specs
            .iter()
            .map(|v| v.value.unwrap_or(f64::INFINITY))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The most runs a campaign may have: every run's record (about 1 KB) is held
/// in memory for the summary, so 10^6 runs need about 1 GB.
pub const MAX_RUNS: u64 = 1_000_000;

/// One line of `runs.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    /// Run index, from 0.
    pub run: u64,
    /// The campaign seed (the run is reproduced by `(seed, run)`).
    pub seed: u64,
    /// The campaign's fingerprint ([`Manifest::fingerprint`]).
    pub fingerprint: String,
    /// The sampled value of every dispersed parameter.
    pub params: BTreeMap<String, f64>,
    /// Parameters adjusted by clipping (`F_s` raised to `F_c`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clipped: Vec<String>,
    /// One result per controller, in the campaign's order.
    pub results: Vec<ControllerResult>,
    /// CRC-32 (IEEE), 8 hex digits, of this record serialized as one JSON line
    /// with `checksum` empty ([`RunRecord::content_checksum`]).
    pub checksum: String,
}

impl RunRecord {
    /// The checksum of the record's content: CRC-32 of its JSON line with an
    /// empty `checksum` field.
    pub fn content_checksum(&self) -> String {
        let mut bare = self.clone();
        bare.checksum.clear();
        let line = serde_json::to_string(&bare).expect("records serialize");
        format!("{:08x}", crc32fast::hash(line.as_bytes()))
    }

    /// The record as one `runs.jsonl` line (with its newline).
    pub fn to_line(&self) -> String {
        serde_json::to_string(self).expect("records serialize") + "\n"
    }
}

/// `campaign.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Version of azel that ran it.
    pub azel_version: String,
    /// Where the campaign came from.
    pub origin: String,
    /// A hash of the campaign file and the resolved base scenario: the first 128
    /// bits of SHA-256, in hex. Shards, resumed runs and every record must agree on it.
    pub fingerprint: String,
    /// The campaign file (with the run count in force).
    pub campaign: CampaignFile,
    /// The resolved base scenario, as TOML (so `merge` needs no other file).
    pub base_scenario_toml: String,
    /// Which runs this folder holds.
    pub shard: Shard,
}

impl Manifest {
    /// The manifest of a campaign run as `shard`.
    pub fn new(c: &Campaign, shard: Shard) -> Result<Manifest, CampaignError> {
        let base_scenario_toml = c.base.to_toml().map_err(|e| {
            CampaignError::Other(format!("{}: cannot write the base scenario: {e}", c.origin))
        })?;
        let file_json = serde_json::to_string(&c.file).expect("campaign files serialize");
        let digest = Sha256::new()
            .chain_update(file_json.as_bytes())
            .chain_update(b"\n")
            .chain_update(base_scenario_toml.as_bytes())
            .finalize();
        let fingerprint = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
        Ok(Manifest {
            azel_version: env!("CARGO_PKG_VERSION").into(),
            origin: c.origin.clone(),
            fingerprint,
            campaign: c.file.clone(),
            base_scenario_toml,
            shard,
        })
    }

    /// The campaign again (for merge): resolved from the stored file and base scenario.
    pub fn campaign(&self) -> Result<Campaign, CampaignError> {
        let base =
            azel_scenario::load_str(&self.base_scenario_toml, &self.origin).map_err(|source| {
                CampaignError::Base {
                    origin: self.origin.clone(),
                    source,
                }
            })?;
        crate::spec::resolve(self.campaign.clone(), base, "", &self.origin)
    }
}

/// Options of [`run`].
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Worker threads (default: rayon's, one per core).
    pub threads: Option<usize>,
    /// The slice of runs to do.
    pub shard: Shard,
    /// Complete an existing folder instead of refusing it.
    pub resume: bool,
    /// Treat the folder's `campaign.json` and `runs.jsonl` as not azel's (a
    /// folder taken with `--force`): they are replaced, never read or appended to.
    pub replace: bool,
}

/// What [`run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Runs of the shard found finished in the folder (resume).
    pub already_done: u64,
    /// Runs done now.
    pub ran: u64,
    /// Every record of the folder, sorted by run.
    pub records: Vec<RunRecord>,
}

/// The runs of a shard, in order.
pub fn shard_runs(c: &Campaign, shard: Shard) -> Vec<u64> {
    (0..c.file.runs).filter(|&i| shard.contains(i)).collect()
}

/// The run of one sample with one controller: the controller's nominal run
/// ([`azel_scenario::Resolved::spec_on`]: its gains, timing and specs) on the
/// sample's plant, sensors, base motion, initial state and noise seed, with the
/// trace cut to what the record needs ([`untraced`]).
pub fn run_spec(scenario: &Scenario, controller: &Controller) -> RunSpec {
    let mut spec = controller.resolved.spec_on(scenario);
    untraced(&mut spec);
    spec
}

/// Cuts the trace of a run whose metrics read no trace row but the last
/// ([`azel_sim::metrics::reads_trace_rows`]) to its first and last rows: one row
/// every `N` samples for a run of `N` samples, so the trace holds 3 rows
/// whatever the duration (a campaign never writes the trace; the 160 s paper
/// scenario's 100 Hz trace is 16,002 rows, 2.7 MB, per simulation). The metrics,
/// verdicts and so the record are bit for bit those of the full trace
/// (`tests/memory.rs` checks it). A position-mode run or a mission profile
/// keeps its trace rate; so does a run too short to simulate (the engine
/// refuses it with its own message).
pub fn untraced(spec: &mut RunSpec) {
    if azel_sim::metrics::reads_trace_rows(spec) {
        return;
    }
    if let Ok(cost) = azel_sim::estimate(spec) {
        // The engine's decimation is a u32 of samples per row.
        let per_row = cost.samples.min(u64::from(u32::MAX)) as f64;
        spec.simulation.trace_rate_hz = spec.simulation.control_rate_hz / per_row;
    }
}

/// Simulates one sample with one controller.
pub fn simulate(sample: &Sample, controller: &Controller) -> ControllerResult {
    match &sample.scenario {
        Ok(s) => result(controller, azel_sim::simulate(&run_spec(s, controller))),
        Err(e) => failed(controller, Outcome::Invalid, e.clone()),
    }
}

fn failed(controller: &Controller, outcome: Outcome, message: String) -> ControllerResult {
    ControllerResult {
        controller: controller.name.clone(),
        outcome,
        message: Some(message),
        metrics: BTreeMap::new(),
        specs: Vec::new(),
        pass: false,
    }
}

/// The record of one simulation of `controller`: its finite metrics as
/// `axis.name`, its verdicts, or how it failed.
pub fn result(controller: &Controller, out: Result<RunOutput, SimError>) -> ControllerResult {
    match out {
        Ok(out) => {
            let s = out.summary;
            let metrics = s
                .metrics
                .iter()
                .flat_map(|(axis, m)| {
                    m.iter()
                        .filter(|(_, v)| v.is_finite())
                        .map(move |(k, v)| (format!("{axis}.{k}"), *v))
                })
                .collect();
            let specs = s
                .specs
                .iter()
                .map(|v| Verdict {
                    spec: format!("{}.{}", v.name, v.axis),
                    value: v.value.is_finite().then_some(v.value),
                    limit: v.limit,
                    pass: v.pass,
                })
                .collect();
            ControllerResult {
                controller: controller.name.clone(),
                outcome: Outcome::Ran,
                message: None,
                metrics,
                specs,
                pass: s.pass,
            }
        }
        Err(e @ SimError::Diverged { .. }) => failed(controller, Outcome::Diverged, e.to_string()),
        Err(e) => failed(controller, Outcome::Invalid, e.to_string()),
    }
}

/// One whole run: the sample, simulated with every controller.
pub fn run_one(c: &Campaign, run: u64) -> Result<RunRecord, CampaignError> {
    Ok(run_with(
        c,
        &Manifest::new(c, Shard::default())?.fingerprint,
        run,
    ))
}

/// [`run_one`] with the campaign's fingerprint already computed.
fn run_with(c: &Campaign, fingerprint: &str, run: u64) -> RunRecord {
    let s = sample(c, run);
    let mut rec = RunRecord {
        run,
        seed: c.file.seed,
        fingerprint: fingerprint.to_string(),
        params: s.values.iter().cloned().collect(),
        clipped: s.clipped.clone(),
        results: c.controllers.iter().map(|k| simulate(&s, k)).collect(),
        checksum: String::new(),
    };
    rec.checksum = rec.content_checksum();
    rec
}

fn io(path: &Path, what: &str, e: std::io::Error) -> CampaignError {
    CampaignError::Other(format!("{}: cannot {what}: {e}", path.display()))
}

/// What every record of a folder must agree with ([`read_records`]).
#[derive(Debug, Clone, Copy)]
pub struct Expected<'a> {
    /// The campaign (its seed, run count and samples).
    pub campaign: &'a Campaign,
    /// Its fingerprint ([`Manifest::fingerprint`]).
    pub fingerprint: &'a str,
    /// The folder's shard.
    pub shard: Shard,
}

impl<'a> Expected<'a> {
    /// The expectations of a folder written with `manifest`, for `campaign`.
    pub fn of(campaign: &'a Campaign, manifest: &'a Manifest) -> Self {
        Expected {
            campaign,
            fingerprint: &manifest.fingerprint,
            shard: manifest.shard,
        }
    }
}

/// Why one record is refused (`None`: it is what `exp` expects).
fn refusal(r: &RunRecord, exp: &Expected) -> Option<String> {
    let c = exp.campaign;
    if r.checksum != r.content_checksum() {
        return Some(format!(
            "corrupt record: checksum {} does not match its content ({}); the line was \
             changed after azel wrote it",
            r.checksum,
            r.content_checksum()
        ));
    }
    if r.fingerprint != exp.fingerprint {
        return Some(format!(
            "run {} belongs to another campaign (fingerprint {}, this one {})",
            r.run, r.fingerprint, exp.fingerprint
        ));
    }
    if r.seed != c.file.seed {
        return Some(format!(
            "run {} has seed {}, the campaign seed {}",
            r.run, r.seed, c.file.seed
        ));
    }
    if r.run >= c.file.runs {
        return Some(format!(
            "run index {} is out of range: the campaign has {} runs (0 to {})",
            r.run,
            c.file.runs,
            c.file.runs - 1
        ));
    }
    if !exp.shard.contains(r.run) {
        return Some(format!(
            "run {} is not in this folder's shard {}",
            r.run, exp.shard
        ));
    }
    let s = sample(c, r.run);
    let want: BTreeMap<String, f64> = s.values.iter().cloned().collect();
    if r.params != want || r.clipped != s.clipped {
        let key = want
            .iter()
            .find(|(k, v)| r.params.get(*k) != Some(v))
            .map(|(k, _)| k.clone())
            .or_else(|| r.params.keys().find(|k| !want.contains_key(*k)).cloned())
            .unwrap_or_else(|| "clipped".into());
        return Some(format!(
            "run {}: parameters differ from what seed {} samples for it (first at `{key}`)",
            r.run, c.file.seed
        ));
    }
    if r.results.len() != c.controllers.len()
        || r.results
            .iter()
            .zip(&c.controllers)
            .any(|(x, k)| x.controller != k.name)
    {
        return Some(format!(
            "run {}: results are not one per controller of the campaign ({})",
            r.run,
            c.controllers
                .iter()
                .map(|k| k.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    None
}

/// Reads and verifies `runs.jsonl` (see the module doc: every line is checked
/// against `exp`, and refused with `FILE:LINE: why`); a torn last line (no
/// newline) is dropped and, when `repair`, cut from the file. A missing file
/// holds no records. Records are returned in file order.
pub fn read_records(
    path: &Path,
    exp: &Expected,
    repair: bool,
) -> Result<Vec<RunRecord>, CampaignError> {
    let text = match fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(path, "read", e)),
    };
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    if repair && complete < text.len() {
        let f = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| io(path, "open", e))?;
        f.set_len(complete as u64)
            .map_err(|e| io(path, "truncate", e))?;
    }
    let at = |n: usize, why: String| {
        CampaignError::Other(format!("{}:{}: {why}", path.display(), n + 1))
    };
    let mut out = Vec::new();
    let mut first_line: BTreeMap<u64, usize> = BTreeMap::new();
    for (n, line) in text[..complete].lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let r: RunRecord =
            serde_json::from_str(line).map_err(|e| at(n, format!("not a run record: {e}")))?;
        if let Some(why) = refusal(&r, exp) {
            return Err(at(n, why));
        }
        if let Some(m) = first_line.insert(r.run, n) {
            return Err(at(
                n,
                format!("run {} appears again (first at line {})", r.run, m + 1),
            ));
        }
        out.push(r);
    }
    Ok(out)
}

/// Reads `DIR/campaign.json`.
pub fn read_manifest(dir: &Path) -> Result<Manifest, CampaignError> {
    let p = dir.join("campaign.json");
    let text = fs::read_to_string(&p).map_err(|e| io(&p, "read the campaign manifest", e))?;
    serde_json::from_str(&text)
        .map_err(|e| CampaignError::Other(format!("{}: not a campaign manifest: {e}", p.display())))
}

/// Writes `campaign.json`.
pub fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), CampaignError> {
    let p = dir.join("campaign.json");
    let text = serde_json::to_string_pretty(m).expect("manifests serialize");
    azel_sim::output::write_atomic(&p, (text + "\n").as_bytes()).map_err(|e| io(&p, "write", e))
}

/// Checks the output folder before any run (fresh, or a matching folder with
/// `resume`), writes the manifest, and returns the runs of the shard still to do
/// and the records already there.
pub fn prepare(
    c: &Campaign,
    out: &Path,
    opts: &RunOptions,
) -> Result<(Vec<u64>, Vec<RunRecord>), CampaignError> {
    check_runs(c)?;
    let manifest = Manifest::new(c, opts.shard)?;
    fs::create_dir_all(out).map_err(|e| io(out, "create the output folder", e))?;
    let runs_path = out.join("runs.jsonl");
    let existing = out.join("campaign.json").exists() || runs_path.exists();
    let mut done = Vec::new();
    if opts.replace && runs_path.exists() {
        fs::File::create(&runs_path).map_err(|e| io(&runs_path, "replace", e))?;
    }
    if existing && !opts.replace {
        if !opts.resume {
            return Err(CampaignError::Other(format!(
                "{}: already holds campaign results; pass --resume to complete them, or choose another --out",
                out.display()
            )));
        }
        let old = read_manifest(out)?;
        if old.fingerprint != manifest.fingerprint || old.shard != manifest.shard {
            return Err(CampaignError::Other(format!(
                "{}: --resume: the folder holds another campaign or shard ({} shard {}, fingerprint {}; now {} shard {}, fingerprint {})",
                out.display(),
                old.campaign.name,
                old.shard,
                old.fingerprint,
                manifest.campaign.name,
                manifest.shard,
                manifest.fingerprint
            )));
        }
        done = read_records(&runs_path, &Expected::of(c, &manifest), true)?;
    }
    write_manifest(out, &manifest)?;
    let have: BTreeSet<u64> = done.iter().map(|r| r.run).collect();
    let todo = shard_runs(c, opts.shard)
        .into_iter()
        .filter(|i| !have.contains(i))
        .collect();
    Ok((todo, done))
}

/// Refuses a campaign of more than [`MAX_RUNS`] runs.
pub fn check_runs(c: &Campaign) -> Result<(), CampaignError> {
    if c.file.runs > MAX_RUNS {
        return Err(CampaignError::Other(format!(
            "{}: runs = {}: at most {MAX_RUNS} runs per campaign (every run's record, about \
             1 KB, is kept in memory for the summary: {} would need about {} GB); lower \
             `runs` or --runs",
            c.origin,
            c.file.runs,
            c.file.runs,
            c.file.runs / 1_000_000
        )));
    }
    Ok(())
}

/// Runs the campaign's shard into `out` (see the module doc), calling `on_done`
/// after each run is written. The summary files are not written here
/// ([`crate::summary::write`]).
pub fn run(
    c: &Campaign,
    out: &Path,
    opts: &RunOptions,
    on_done: &(dyn Fn(&RunRecord) + Sync),
) -> Result<RunReport, CampaignError> {
    let (todo, done) = prepare(c, out, opts)?;
    run_prepared(c, out, opts, todo, done, on_done)
}

/// [`run`] after [`prepare`] (so a caller can size a progress bar in between).
pub fn run_prepared(
    c: &Campaign,
    out: &Path,
    opts: &RunOptions,
    todo: Vec<u64>,
    done: Vec<RunRecord>,
    on_done: &(dyn Fn(&RunRecord) + Sync),
) -> Result<RunReport, CampaignError> {
    let runs_path: PathBuf = out.join("runs.jsonl");
    let file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(&runs_path)
        .map_err(|e| io(&runs_path, "open", e))?;
    let writer = Mutex::new(file);
    let fingerprint = Manifest::new(c, opts.shard)?.fingerprint;
    let fresh: Mutex<Vec<RunRecord>> = Mutex::new(Vec::with_capacity(todo.len()));
    let work = || {
        todo.par_iter().try_for_each(|&i| {
            let rec = run_with(c, &fingerprint, i);
            let line = rec.to_line();
            {
                let mut w = writer.lock().unwrap_or_else(|p| p.into_inner());
                w.write_all(line.as_bytes())
                    .and_then(|()| w.flush())
                    .map_err(|e| io(&runs_path, "write", e))?;
            }
            on_done(&rec);
            fresh.lock().unwrap_or_else(|p| p.into_inner()).push(rec);
            Ok::<(), CampaignError>(())
        })
    };
    match opts.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| CampaignError::Other(format!("cannot start {n} threads: {e}")))?
            .install(work)?,
        None => work()?,
    }
    let fresh = fresh.into_inner().unwrap_or_else(|p| p.into_inner());
    let ran = fresh.len() as u64;
    let already_done = done.len() as u64;
    let mut records = done;
    records.extend(fresh);
    records.sort_by_key(|r| r.run);
    Ok(RunReport {
        already_done,
        ran,
        records,
    })
}

/// `merge DIR... --out DIR`: combines shard folders of one campaign. Refuses
/// folders of different campaigns, a run present twice, and any run missing.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Campaign, Vec<RunRecord>), CampaignError> {
    let Some(first) = dirs.first() else {
        return Err(CampaignError::Other(
            "merge: name at least one shard folder".into(),
        ));
    };
    let m0 = read_manifest(first)?;
    let c = m0.campaign()?;
    check_runs(&c)?;
    let mut seen: BTreeMap<u64, &Path> = BTreeMap::new();
    let mut all = Vec::new();
    for d in dirs {
        let m = read_manifest(d)?;
        if m.fingerprint != m0.fingerprint {
            return Err(CampaignError::Other(format!(
                "merge: {} holds another campaign than {} (fingerprint {} vs {})",
                d.display(),
                first.display(),
                m.fingerprint,
                m0.fingerprint
            )));
        }
        let exp = Expected {
            campaign: &c,
            fingerprint: &m0.fingerprint,
            shard: m.shard,
        };
        for r in read_records(&d.join("runs.jsonl"), &exp, false)? {
            if let Some(prev) = seen.insert(r.run, d) {
                return Err(CampaignError::Other(format!(
                    "merge: run {} is in both {} and {} (overlapping shards)",
                    r.run,
                    prev.display(),
                    d.display()
                )));
            }
            all.push(r);
        }
    }
    let runs = m0.campaign.runs;
    let missing: Vec<u64> = (0..runs).filter(|i| !seen.contains_key(i)).collect();
    if !missing.is_empty() {
        let first: Vec<String> = missing.iter().take(10).map(u64::to_string).collect();
        return Err(CampaignError::Other(format!(
            "merge: {} of {runs} runs are missing (runs {}{}): a shard is absent or unfinished (`azel campaign ... --shard K/N --resume` completes it)",
            missing.len(),
            first.join(", "),
            if missing.len() > 10 { ", ..." } else { "" }
        )));
    }
    fs::create_dir_all(out).map_err(|e| io(out, "create the output folder", e))?;
    all.sort_by_key(|r| r.run);
    let mut m = m0.clone();
    m.shard = Shard::default();
    write_manifest(out, &m)?;
    let p = out.join("runs.jsonl");
    azel_sim::output::write_atomic_with(&p, |w| {
        all.iter()
            .try_for_each(|r| w.write_all(r.to_line().as_bytes()))
    })
    .map_err(|e| io(&p, "write", e))?;
    Ok((c, all))
}
