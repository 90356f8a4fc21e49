//! Reading the log of a `base_motion.kind = "csv"` scenario (the format is
//! `azel_plant::base_motion::csv`): where the file is, reading it within a size
//! cap, and every problem reported at its place — in the scenario for the fields
//! (`base_motion.file`, `base_motion.columns.NAME`), in the log for its contents
//! (`log.csv:LINE:COLUMN: COLUMN = VALUE: problem`, with the line and a marker).
//!
//! Where `file` is looked for: relative to the scenario file's folder
//! ([`super::load_file`]); for a built-in scenario, among the files built in
//! beside it ([`super::builtin::builtin_file`]); for text loaded with
//! [`super::load_str`] under another origin, relative to the current folder, and
//! when no such file exists and the path names a built-in log relative to
//! `scenarios/` (`data/eq15-rates-10hz.csv`), that log: a built-in scenario's text
//! printed by `azel scenarios show` and loaded again as text reads the same data.
//! A scenario file on disk ([`super::load_file`]) reads only files beside it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use azel_plant::BaseMotion;
use azel_plant::base_motion::csv::{BaseLog, COLUMNS, CsvError};

use super::error::{InputError, InputErrorKind, Location, ScenarioError};
use super::load::Source;
use super::schema::Scenario;

/// The largest log read, bytes (256 MiB: 10^7 rows of seven columns).
pub const MAX_LOG_BYTES: u64 = 256 << 20;

/// Where the scenario text came from, for finding its log.
#[derive(Debug, Clone, Copy)]
pub enum Origin<'a> {
    /// A file in this folder.
    Folder(&'a Path),
    /// The built-in scenario at this repository path (`scenarios/NAME.toml`).
    Builtin(&'a str),
    /// Text with no folder: the current folder.
    Text,
}

/// Reads the log of a CSV base motion into the scenario (nothing for other kinds).
///
/// # Errors
/// A located error: an unknown `columns` key, a file that cannot be read, a
/// problem in the log (line and column), or a log shorter than the run.
pub fn attach(
    scenario: &mut Scenario,
    src: &Source<'_>,
    origin: Origin<'_>,
) -> Result<(), ScenarioError> {
    let duration_s = scenario.duration_s;
    let BaseMotion::Csv(c) = &mut scenario.base_motion else {
        return Ok(());
    };
    for key in c.columns.keys() {
        if !COLUMNS.contains(&key.as_str()) {
            return Err(ScenarioError::Input(src.error(
                InputErrorKind::UnknownField,
                &format!("base_motion.columns.{key}"),
                None,
                format!(
                    "a standard column name (= the name in the file): {}",
                    COLUMNS.join(", ")
                ),
                super::suggest::nearest(key, COLUMNS),
            )));
        }
    }
    let written = format!("{:?}", c.file);
    let file_err = |allowed: String| {
        ScenarioError::Input(src.error(
            InputErrorKind::OutOfRange,
            "base_motion.file",
            Some(written.clone()),
            allowed,
            None,
        ))
    };
    let (text, shown): (String, String) = match origin {
        Origin::Builtin(path) => {
            let dir = Path::new(path).parent().unwrap_or(Path::new(""));
            let repo_path = normalize(&dir.join(&c.file));
            match super::builtin::builtin_file(&repo_path) {
                Some(t) => (t.to_string(), format!("builtin:{repo_path}")),
                None => {
                    return Err(file_err(format!(
                        "a file built in beside the scenario ({repo_path} is not one)"
                    )));
                }
            }
        }
        Origin::Text
            if !Path::new(&c.file).exists()
                && super::builtin::builtin_file(&format!("scenarios/{}", c.file)).is_some() =>
        {
            // Text without a folder naming a built-in log (a built-in scenario's
            // text, printed and loaded again): the built-in file.
            let repo_path = format!("scenarios/{}", c.file);
            let text = super::builtin::builtin_file(&repo_path).unwrap_or_default();
            (text.to_string(), format!("builtin:{repo_path}"))
        }
        Origin::Folder(_) | Origin::Text => {
            let path = match origin {
                Origin::Folder(d) => d.join(&c.file),
                _ => PathBuf::from(&c.file),
            };
            let shown = path.display().to_string();
            match std::fs::metadata(&path) {
                Ok(m) if m.len() > MAX_LOG_BYTES => {
                    return Err(file_err(format!(
                        "a log of at most {} MiB ({shown} has {} bytes): decimate it",
                        MAX_LOG_BYTES >> 20,
                        m.len()
                    )));
                }
                Ok(_) => {}
                Err(e) => {
                    return Err(file_err(format!(
                        "a readable CSV file, relative to the scenario's folder ({shown}: {e})"
                    )));
                }
            }
            match std::fs::read_to_string(&path) {
                Ok(t) => (t, shown),
                Err(e) => {
                    return Err(file_err(format!(
                        "a readable UTF-8 CSV file ({shown}: {e})"
                    )));
                }
            }
        }
    };
    let log = BaseLog::parse(&text, &c.read_options()).map_err(|e| log_error(&text, &shown, e))?;
    if log.span_s() < duration_s {
        return Err(file_err(format!(
            "a log covering the run's duration_s = {duration_s} s from its first time stamp \
             ({shown} covers {} s in {} rows)",
            log.span_s(),
            log.rows()
        )));
    }
    c.log = Arc::new(log);
    Ok(())
}

/// A log problem as an input error located in the log.
fn log_error(text: &str, shown: &str, e: CsvError) -> ScenarioError {
    let suggestion = if e.unknown_name {
        super::suggest::nearest(&e.column_name, COLUMNS)
    } else {
        None
    };
    let snippet = text
        .lines()
        .nth(e.line - 1)
        .map(|l| l.trim_end_matches('\r'))
        .map(|l| {
            let number = e.line.to_string();
            let pad = " ".repeat(number.len());
            let width = e
                .value
                .as_ref()
                .map_or(e.column_name.chars().count(), |v| v.chars().count())
                .max(1);
            format!(
                "{pad} |\n{number} | {l}\n{pad} | {}{}",
                " ".repeat(e.column.saturating_sub(1)),
                "^".repeat(width)
            )
        });
    ScenarioError::Input(Box::new(InputError {
        origin: shown.to_string(),
        kind: if e.unknown_name {
            InputErrorKind::UnknownField
        } else {
            InputErrorKind::OutOfRange
        },
        location: Some(Location {
            line: e.line,
            column: e.column,
        }),
        field: e.column_name,
        value: e.value,
        problem: e.problem,
        allowed: String::new(),
        suggestion,
        snippet,
    }))
}

/// `a/./b/../c` as `a/c`, with `/` separators (built-in paths are repository paths).
fn normalize(p: &Path) -> String {
    let mut parts: Vec<String> = Vec::new();
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => {
                parts.pop();
            }
            std::path::Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
            _ => {}
        }
    }
    parts.join("/")
}
