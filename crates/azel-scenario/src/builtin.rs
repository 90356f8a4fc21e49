//! The scenario files of `scenarios/` at the repository root, built into the
//! library (and so the `azel` binary), so they run with no files at hand.

/// One built-in scenario: its file, embedded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltinScenario {
    /// The name used on the command line (equal to the file's `name`).
    pub name: &'static str,
    /// One line saying what it shows.
    pub description: &'static str,
    /// The file's path in the repository, e.g. `scenarios/open-loop-static.toml`.
    pub path: &'static str,
    /// The file's text, as written.
    pub text: &'static str,
    /// The data files the scenario reads (a replayed log), as repository paths;
    /// built in too ([`builtin_file`]).
    pub files: &'static [&'static str],
}

impl BuiltinScenario {
    /// The origin used in error messages, `builtin:<name>`.
    pub fn origin(&self) -> String {
        format!("builtin:{}", self.name)
    }

    /// Loads and validates the scenario.
    pub fn load(&self) -> Result<super::Scenario, super::ScenarioError> {
        super::load_str(self.text, &self.origin())
    }
}

macro_rules! builtin {
    ($name:literal, $description:literal) => {
        builtin!($name, $description, [])
    };
    ($name:literal, $description:literal, [$($file:literal),*]) => {
        BuiltinScenario {
            name: $name,
            description: $description,
            path: concat!("scenarios/", $name, ".toml"),
            text: include_str!(concat!("../../../scenarios/", $name, ".toml")),
            files: &[$(concat!("scenarios/", $file)),*],
        }
    };
    ($dir:literal / $name:literal, $description:literal) => {
        BuiltinScenario {
            name: $name,
            description: $description,
            path: concat!("scenarios/", $dir, "/", $name, ".toml"),
            text: include_str!(concat!("../../../scenarios/", $dir, "/", $name, ".toml")),
            files: &[],
        }
    };
}

static BUILTINS: &[BuiltinScenario] = &[
    builtin!(
        "open-loop-static",
        "Identification run: azimuth voltage staircase, elevation sine, static friction"
    ),
    builtin!(
        "open-loop-lugre",
        "The same identification run with LuGre friction (presliding, Stribeck drop)"
    ),
    builtin!(
        "coasting-frictionless",
        "No friction, no command: the axes coast (energy and coupling check)"
    ),
    builtin!(
        "fig10-inertial-lugre-consumer-mems",
        "Figs. 10-11 LuGre case with a consumer MEMS gyro (ICM-20602 class): noise, bias drift, 1 % scale"
    ),
    builtin!(
        "slew-then-stabilize",
        "Mission: position-mode slew to (0.1, -0.05) rad, then inertial stabilization under base motion (15)"
    ),
    builtin!(
        "fig10-inertial-lugre-tactical-mems",
        "Figs. 10-11 LuGre case with a tactical MEMS gyro (STIM300 class): 0.15 deg/rt-h ARW, 0.5 deg/h bias instability"
    ),
    builtin!(
        "fig10-inertial-lugre-fog",
        "Figs. 10-11 LuGre case with a fibre-optic gyro (KVH 1750 class): 0.012 deg/rt-h ARW, 0.05 deg/h bias instability"
    ),
    builtin!(
        "uav-camera-gimbal",
        "Small UAV camera gimbal: direct-drive BLDC, consumer MEMS gyro, encoder-difference rate, 500 Hz"
    ),
    builtin!(
        "elevation-mode",
        "Figs. 10-11 run, friction off, with a 123 Hz elevation structural mode (tach on the load), no notch: unstable"
    ),
    builtin!(
        "elevation-mode-notch",
        "The same structural mode with the notch azel design proposes on the elevation command: stable again"
    ),
    builtin!(
        "vehicle-vibration-psd",
        "Cascade, zero inertial rate on a vehicle with random angular vibration from PSD tables (0.5-50 Hz)"
    ),
    builtin!(
        "replay-eq15-csv",
        "Figs. 10-11 with the base motion (15) replayed from a 10 Hz CSV log of its rates",
        ["data/eq15-rates-10hz.csv"]
    ),
    builtin!(
        "replay-vehicle-log",
        "Cascade, zero inertial rate, base motion replayed from a recorded-like 50 Hz IMU log",
        ["data/vehicle-imu-log.csv"]
    ),
    builtin!(
        "paper" / "fig8-position-steps",
        "Figs. 8-9: position steps on both axes, PD + ellipse + fine controller, static friction"
    ),
    builtin!(
        "paper" / "fig10-inertial-static",
        "Figs. 10-11: cascade, zero inertial rate under base motion (15), static friction, 160 s"
    ),
    builtin!(
        "paper" / "fig10-inertial-lugre",
        "Figs. 10-11: cascade, zero inertial rate under base motion (15), lugre friction, 160 s"
    ),
    builtin!(
        "paper" / "comparison-friction-comp-lugre",
        "Comparison: single loop with static friction compensation on the LuGre plant, base motion (15)"
    ),
];

/// The data files built in (logs the built-in scenarios replay): repository
/// path and text.
static FILES: &[(&str, &str)] = &[
    (
        "scenarios/data/eq15-rates-10hz.csv",
        include_str!("../../../scenarios/data/eq15-rates-10hz.csv"),
    ),
    (
        "scenarios/data/vehicle-imu-log.csv",
        include_str!("../../../scenarios/data/vehicle-imu-log.csv"),
    ),
];

/// The built-in data file at repository path `path` (e.g.
/// `scenarios/data/eq15-rates-10hz.csv`).
pub fn builtin_file(path: &str) -> Option<&'static str> {
    FILES.iter().find(|(p, _)| *p == path).map(|(_, t)| *t)
}

impl BuiltinScenario {
    /// The scenario's data files: the path relative to the scenario file (as its
    /// `file` field names it) and the text, to write beside a copy.
    pub fn data_files(&self) -> impl Iterator<Item = (&'static str, &'static str)> {
        let dir = self.path.rsplit_once('/').map_or("", |(d, _)| d);
        self.files.iter().filter_map(move |p| {
            let rel = p.strip_prefix(dir)?.trim_start_matches('/');
            Some((rel, builtin_file(p)?))
        })
    }
}

/// All built-in scenarios, in the order `azel scenarios` lists them.
pub fn builtins() -> &'static [BuiltinScenario] {
    BUILTINS
}

/// The built-in scenario called `name`.
pub fn builtin(name: &str) -> Option<&'static BuiltinScenario> {
    BUILTINS.iter().find(|b| b.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_validates_and_matches_its_entry() {
        assert!(!builtins().is_empty());
        for b in builtins() {
            let s = b.load().unwrap_or_else(|e| panic!("{}: {e}", b.name));
            assert_eq!(s.name, b.name, "{}: file name vs entry", b.path);
            assert_eq!(s.description, b.description, "{}: description", b.path);
            assert!(!b.description.contains('\n'));
            assert_eq!(b.data_files().count(), b.files.len(), "{}", b.name);
        }
        // Every built-in data file is some scenario's.
        for (p, _) in FILES {
            assert!(builtins().iter().any(|b| b.files.contains(p)), "{p}");
        }
    }

    #[test]
    fn lookup_by_name() {
        assert_eq!(
            builtin("coasting-frictionless").map(|b| b.path),
            Some("scenarios/coasting-frictionless.toml")
        );
        assert!(builtin("nope").is_none());
    }
}
