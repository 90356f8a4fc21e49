//! The output-folder rule, one implementation for every command that writes a
//! folder (`azel paper`, `azel run`, `azel campaign`, `azel campaign merge`,
//! `azel sweep`, `azel budget`).
//!
//! Checked before anything is computed, so nothing runs for a folder that cannot
//! take it and nothing is overwritten that the user did not ask for:
//!
//! * missing or empty: created, marked, written;
//! * holding an earlier output of the same command (its marker file, [`Kind::marker`],
//!   is there): refreshed — the files the command writes are rewritten, anything
//!   else in the folder is left alone;
//! * holding anything else (including another command's output): exit 2 naming
//!   some of the files and the flag `--force`, which allows writing into it (again
//!   only the command's own files are written; nothing is deleted);
//! * not a folder, not creatable or not writable: exit 2.
//!
//! One marker per command (`.azel-paper`, `.azel-run`, `.azel-campaign`,
//! `.azel-sweep`, `.azel-budget`), not one
//! for all: `azel run --out` into a paper folder would otherwise overwrite the
//! paper's `summary.json` (an array of four summaries) with one run's, silently.

use std::fs;
use std::path::Path;

use crate::Failure;

/// Which command owns a folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `azel paper`.
    Paper,
    /// `azel run`.
    Run,
    /// `azel campaign` and `azel campaign merge`.
    Campaign,
    /// `azel sweep`.
    Sweep,
    /// `azel budget`.
    Budget,
}

impl Kind {
    /// The marker file naming the command that wrote the folder.
    pub(crate) fn marker(self) -> &'static str {
        match self {
            Kind::Paper => ".azel-paper",
            Kind::Run => ".azel-run",
            Kind::Campaign => ".azel-campaign",
            Kind::Sweep => ".azel-sweep",
            Kind::Budget => ".azel-budget",
        }
    }

    /// The command, as users type it.
    fn command(self) -> &'static str {
        match self {
            Kind::Paper => "azel paper",
            Kind::Run => "azel run",
            Kind::Campaign => "azel campaign",
            Kind::Sweep => "azel sweep",
            Kind::Budget => "azel budget",
        }
    }
}

/// How a folder was taken by [`check_out_dir`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Taken {
    /// Missing, empty, or the command's own earlier output.
    Ours,
    /// Holding files azel did not write, taken with `--force`: files there with
    /// azel's names are not azel's and are replaced, never read or appended to.
    Forced,
}

/// The rule of the module doc; on success the folder exists, is writable and
/// carries `kind`'s marker.
pub(crate) fn check_out_dir(dir: &Path, force: bool, kind: Kind) -> Result<Taken, Failure> {
    let mut taken = Taken::Ours;
    let shown = dir.display();
    let cmd = kind.command();
    if dir.exists() {
        if !dir.is_dir() {
            return Err(Failure::BadInput(format!(
                "{shown}: exists and is not a folder; choose another --out"
            )));
        }
        let mut names: Vec<String> = fs::read_dir(dir)
            .map_err(|e| Failure::BadInput(format!("{shown}: cannot read the folder: {e}")))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        let ours = names.iter().any(|n| n == kind.marker());
        if !names.is_empty() && !ours && !force {
            let shown_names: Vec<&str> = names.iter().take(5).map(String::as_str).collect();
            let more = if names.len() > 5 {
                format!(" and {} more", names.len() - 5)
            } else {
                String::new()
            };
            return Err(Failure::BadInput(format!(
                "{shown}: the folder already holds files {cmd} did not write ({}{more}); \
                 choose another --out, or pass --force to write into it ({cmd}'s own \
                 files are then overwritten, the others left alone)",
                shown_names.join(", ")
            )));
        }
        if !names.is_empty() && !ours {
            taken = Taken::Forced;
        }
    } else {
        fs::create_dir_all(dir).map_err(|e| {
            Failure::BadInput(format!(
                "{shown}: cannot create the output folder ({e}); choose another --out"
            ))
        })?;
    }
    let marker = dir.join(kind.marker());
    azel_sim::output::write_atomic(
        &marker,
        format!(
            "written by azel {} `{cmd}`; a later `{cmd} --out` may refresh this folder\n",
            env!("CARGO_PKG_VERSION")
        )
        .as_bytes(),
    )
    .map_err(|e| {
        Failure::BadInput(format!(
            "{shown}: the output folder is not writable ({e}); choose another --out"
        ))
    })?;
    Ok(taken)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_missing_or_empty_folder_is_taken_and_marked() {
        let tmp = tempfile::tempdir().expect("tmp");
        let d = tmp.path().join("a/b");
        check_out_dir(&d, false, Kind::Paper).expect("created");
        assert_eq!(names(&d), [".azel-paper"]);
        let e = tmp.path().join("empty");
        fs::create_dir(&e).expect("mkdir");
        check_out_dir(&e, false, Kind::Run).expect("empty is fine");
        assert_eq!(names(&e), [".azel-run"]);
    }

    #[test]
    fn an_earlier_output_is_refreshed_leaving_other_files_alone() {
        let tmp = tempfile::tempdir().expect("tmp");
        let d = tmp.path();
        check_out_dir(d, false, Kind::Campaign).expect("first");
        fs::write(d.join("notes.txt"), "mine").expect("write");
        check_out_dir(d, false, Kind::Campaign).expect("the marker allows a refresh");
        assert_eq!(
            fs::read_to_string(d.join("notes.txt")).expect("kept"),
            "mine"
        );
    }

    #[test]
    fn another_commands_folder_is_foreign() {
        let tmp = tempfile::tempdir().expect("tmp");
        let d = tmp.path();
        check_out_dir(d, false, Kind::Paper).expect("paper");
        let Err(Failure::BadInput(msg)) = check_out_dir(d, false, Kind::Run) else {
            panic!("a paper folder was taken by azel run");
        };
        assert!(
            msg.contains(".azel-paper") && msg.contains("azel run"),
            "{msg}"
        );
    }

    #[test]
    fn a_foreign_folder_needs_force_and_keeps_its_files() {
        let tmp = tempfile::tempdir().expect("tmp");
        let d = tmp.path();
        fs::write(d.join("thesis.tex"), "x").expect("write");
        let Err(Failure::BadInput(msg)) = check_out_dir(d, false, Kind::Paper) else {
            panic!("a foreign folder was accepted");
        };
        assert!(
            msg.contains("thesis.tex") && msg.contains("--force"),
            "{msg}"
        );
        assert_eq!(names(d), ["thesis.tex"], "nothing written on refusal");
        check_out_dir(d, true, Kind::Paper).expect("--force");
        assert_eq!(fs::read_to_string(d.join("thesis.tex")).expect("kept"), "x");
    }

    #[test]
    fn a_file_in_place_of_the_folder_is_refused() {
        let tmp = tempfile::tempdir().expect("tmp");
        let f = tmp.path().join("f");
        fs::write(&f, "x").expect("write");
        assert!(
            matches!(check_out_dir(&f, true, Kind::Run), Err(Failure::BadInput(m)) if m.contains("--out"))
        );
    }
}
