//! Reading logs: CSV with a header row, one row per sample, columns named as in
//! azel's own `trace.csv` (`t_s`, `az_cmd_v`, `az_rad`, `az_rate_rad_s`,
//! `az_gyro_rad_s`, and the `el_` ones), or any other names mapped onto those
//! roles with a unit each ([`ColumnMap`]).
//!
//! Per axis the log needs the command (V) and the encoder angle (rad); the rate is
//! taken from the tachometer column when present, else from the gyro (on a rig at
//! rest the inertial rate is the relative one), else from central differences of
//! the angle. Rows are checked as they are read: every value a finite number, time
//! strictly increasing. Everything is converted to SI at this edge.

use std::path::Path;

use azel_plant::AXIS_NAMES;
use azel_sim::run::TRACE_COLUMNS;

use crate::IdentifyError;

/// The signal roles a log can provide, by their names in azel's `trace.csv`
/// (taken from the simulator's [`TRACE_COLUMNS`], so the two cannot drift apart):
/// time, command, angle, relative rate and gyro rate of each axis.
pub const ROLES: [&str; 9] = [
    TRACE_COLUMNS[0],
    TRACE_COLUMNS[3],
    TRACE_COLUMNS[4],
    TRACE_COLUMNS[5],
    TRACE_COLUMNS[6],
    TRACE_COLUMNS[7],
    TRACE_COLUMNS[8],
    TRACE_COLUMNS[11],
    TRACE_COLUMNS[12],
];

/// Which column of a log holds each role, and in which unit.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnMap {
    /// `(role, column name, scale to SI)`, one entry per role in [`ROLES`].
    entries: Vec<(String, String, f64)>,
}

impl Default for ColumnMap {
    /// azel's own names, SI units.
    fn default() -> Self {
        ColumnMap {
            entries: ROLES
                .iter()
                .map(|r| (r.to_string(), r.to_string(), 1.0))
                .collect(),
        }
    }
}

/// The factor that converts a value in `unit` to SI, for a role's kind of quantity
/// (`"s"`, `"v"`, `"rad"`, `"rad_s"`).
fn unit_scale(kind: &str, unit: &str) -> Option<f64> {
    use std::f64::consts::PI;
    let deg = PI / 180.0;
    Some(match (kind, unit) {
        ("s", "s") => 1.0,
        ("s", "ms") => 1e-3,
        ("s", "us") => 1e-6,
        ("v", "V") | ("v", "v") => 1.0,
        ("v", "mV") | ("v", "mv") => 1e-3,
        ("rad", "rad") => 1.0,
        ("rad", "mrad") => 1e-3,
        ("rad", "urad") => 1e-6,
        ("rad", "deg") => deg,
        ("rad_s", "rad/s") => 1.0,
        ("rad_s", "mrad/s") => 1e-3,
        ("rad_s", "deg/s") => deg,
        _ => return None,
    })
}

/// The kind of quantity of a role (for its units).
fn role_kind(role: &str) -> &'static str {
    if role == "t_s" {
        "s"
    } else if role.ends_with("_cmd_v") {
        "v"
    } else if role.ends_with("_rad_s") {
        "rad_s"
    } else {
        "rad"
    }
}

/// The units a role accepts, for messages.
fn units_of(kind: &str) -> &'static str {
    match kind {
        "s" => "s, ms, us",
        "v" => "V, mV",
        "rad_s" => "rad/s, mrad/s, deg/s",
        _ => "rad, mrad, urad, deg",
    }
}

impl ColumnMap {
    /// Parses `ROLE=COLUMN[:UNIT],...` (e.g. `az_rad=enc_az:deg,t_s=time:ms`) on top
    /// of the default names; roles not named keep their azel name and SI unit.
    pub fn parse(spec: &str) -> Result<Self, IdentifyError> {
        let mut map = ColumnMap::default();
        for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (role, rest) = item
                .split_once('=')
                .ok_or_else(|| IdentifyError::invalid("--columns", item, "ROLE=COLUMN[:UNIT]"))?;
            let role = role.trim();
            let Some(entry) = map.entries.iter_mut().find(|e| e.0 == role) else {
                return Err(IdentifyError::invalid(
                    "--columns",
                    role,
                    format!("one of the roles {}", ROLES.join(", ")),
                ));
            };
            let (column, unit) = match rest.split_once(':') {
                Some((c, u)) => (c.trim(), Some(u.trim())),
                None => (rest.trim(), None),
            };
            if column.is_empty() {
                return Err(IdentifyError::invalid(
                    "--columns",
                    item,
                    "a column name after `=`",
                ));
            }
            let kind = role_kind(role);
            let scale = match unit {
                None => 1.0,
                Some(u) => unit_scale(kind, u).ok_or_else(|| {
                    IdentifyError::invalid(
                        format!("--columns {role} unit"),
                        u,
                        format!("one of {}", units_of(kind)),
                    )
                })?,
            };
            entry.1 = column.to_string();
            entry.2 = scale;
        }
        Ok(map)
    }

    fn get(&self, role: &str) -> (String, f64) {
        self.entries
            .iter()
            .find(|e| e.0 == role)
            .map(|e| (e.1.clone(), e.2))
            .unwrap_or((role.to_string(), 1.0))
    }
}

/// Where an axis's rate signal came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RateSource {
    /// The tachometer column.
    Tachometer,
    /// The gyro column (inertial rate; equal to the relative rate on a rig at rest).
    Gyro,
    /// Central differences of the encoder angle.
    EncoderDifferences,
}

/// One axis's signals in a log, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisSignals {
    /// Command, V.
    pub command_v: Vec<f64>,
    /// Encoder angle, rad.
    pub angle_rad: Vec<f64>,
    /// Relative rate, rad/s.
    pub rate_rad_s: Vec<f64>,
    /// Where the rate came from.
    pub rate_source: RateSource,
    /// The CSV column of the command (for messages).
    pub command_column: String,
}

/// A log: sample times and the signals of each axis it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// Name for messages (the file path).
    pub name: String,
    /// Sample times, s (strictly increasing).
    pub t_s: Vec<f64>,
    /// Signals per axis (`None` when the log lacks the axis's command or angle).
    pub axes: [Option<AxisSignals>; 2],
}

impl Log {
    /// Reads a log file.
    pub fn read(path: &Path, map: &ColumnMap) -> Result<Log, IdentifyError> {
        let text = std::fs::read_to_string(path).map_err(|source| IdentifyError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Log::parse(&text, &path.display().to_string(), map)
    }

    /// Parses CSV text. `name` names the log in messages.
    pub fn parse(text: &str, name: &str, map: &ColumnMap) -> Result<Log, IdentifyError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| IdentifyError::invalid(format!("{name}: header"), e, "a CSV header row"))?
            .iter()
            .map(str::to_string)
            .collect();
        let index = |col: &str| header.iter().position(|h| h == col);
        let (t_col, t_scale) = map.get("t_s");
        let mut missing = Vec::new();
        let t_idx = index(&t_col);
        if t_idx.is_none() {
            missing.push(t_col.clone());
        }
        // Per axis: (command, angle, tach, gyro) column indices and scales.
        let mut wanted: [Option<[(usize, f64); 2]>; 2] = [None, None];
        let mut optional: [[Option<(usize, f64)>; 2]; 2] = [[None; 2]; 2];
        let mut partial = Vec::new();
        for (a, prefix) in ["az", "el"].iter().enumerate() {
            let (cmd, cs) = map.get(&format!("{prefix}_cmd_v"));
            let (ang, as_) = map.get(&format!("{prefix}_rad"));
            match (index(&cmd), index(&ang)) {
                (Some(c), Some(g)) => wanted[a] = Some([(c, cs), (g, as_)]),
                (None, None) => partial.push(format!("{cmd}, {ang}")),
                (None, Some(_)) => missing.push(cmd.to_string()),
                (Some(_), None) => missing.push(ang.to_string()),
            }
            for (j, role) in [
                format!("{prefix}_rate_rad_s"),
                format!("{prefix}_gyro_rad_s"),
            ]
            .iter()
            .enumerate()
            {
                let (col, s) = map.get(role);
                optional[a][j] = index(&col).map(|i| (i, s));
            }
        }
        if wanted.iter().all(Option::is_none) {
            missing.extend(partial);
        }
        if !missing.is_empty() {
            return Err(IdentifyError::MissingColumns {
                log: name.to_string(),
                missing: missing.join(", "),
                found: header.join(", "),
            });
        }
        let t_idx = t_idx.unwrap_or(0);
        let mut t = Vec::new();
        let mut cols: [[Vec<f64>; 4]; 2] = Default::default();
        for (row, record) in reader.records().enumerate() {
            let row = row + 1;
            let line = row + 1;
            let record = record.map_err(|e| IdentifyError::BadRow {
                log: name.to_string(),
                row,
                line,
                column: "-".into(),
                problem: e.to_string(),
            })?;
            let value = |i: usize, scale: f64| -> Result<f64, IdentifyError> {
                let field = record.get(i).unwrap_or("");
                let bad = |problem: String| IdentifyError::BadRow {
                    log: name.to_string(),
                    row,
                    line,
                    column: header[i].clone(),
                    problem,
                };
                let v: f64 = field
                    .parse()
                    .map_err(|_| bad(format!("`{field}` is not a number")))?;
                if v.is_finite() {
                    Ok(v * scale)
                } else {
                    Err(bad(format!("`{field}`: expected a finite number")))
                }
            };
            let tv = value(t_idx, t_scale)?;
            if let Some(&prev) = t.last()
                && tv <= prev
            {
                return Err(IdentifyError::BadRow {
                    log: name.to_string(),
                    row,
                    line,
                    column: header[t_idx].clone(),
                    problem: format!(
                        "time {tv} s is {} the previous row's {prev} s (time must increase strictly)",
                        if tv == prev { "equal to" } else { "before" }
                    ),
                });
            }
            t.push(tv);
            for a in 0..2 {
                if let Some([(c, cs), (g, gs)]) = wanted[a] {
                    cols[a][0].push(value(c, cs)?);
                    cols[a][1].push(value(g, gs)?);
                    for j in 0..2 {
                        if let Some((i, s)) = optional[a][j] {
                            cols[a][2 + j].push(value(i, s)?);
                        }
                    }
                }
            }
        }
        let axes = [0, 1].map(|a| {
            wanted[a].map(|[(c, _), _]| {
                let [command_v, angle_rad, tach, gyro] = std::mem::take(&mut cols[a]);
                let (rate_rad_s, rate_source) = if optional[a][0].is_some() {
                    (tach, RateSource::Tachometer)
                } else if optional[a][1].is_some() {
                    (gyro, RateSource::Gyro)
                } else {
                    (
                        differentiate(&t, &angle_rad),
                        RateSource::EncoderDifferences,
                    )
                };
                AxisSignals {
                    command_v,
                    angle_rad,
                    rate_rad_s,
                    rate_source,
                    command_column: header[c].clone(),
                }
            })
        });
        Ok(Log {
            name: name.to_string(),
            t_s: t,
            axes,
        })
    }

    /// The axes this log holds, by name.
    pub fn axis_names(&self) -> Vec<&'static str> {
        (0..2)
            .filter(|&a| self.axes[a].is_some())
            .map(|a| AXIS_NAMES[a])
            .collect()
    }
}

/// Central differences (one-sided at the ends), rad/s.
fn differentiate(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (x[b] - x[a]) / (t[b] - t[a])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_roles_are_the_traces_time_command_angle_rate_and_gyro_columns() {
        // Indexed out of the simulator's column list: this pins what each index means.
        assert_eq!(ROLES[0], "t_s");
        for (i, axis) in ["az", "el"].into_iter().enumerate() {
            assert_eq!(ROLES[1 + i], format!("{axis}_cmd_v"));
            assert_eq!(ROLES[3 + i], format!("{axis}_rad"));
            assert_eq!(ROLES[5 + i], format!("{axis}_rate_rad_s"));
            assert_eq!(ROLES[7 + i], format!("{axis}_gyro_rad_s"));
        }
    }

    #[test]
    fn a_mapped_log_is_converted_to_si() {
        let map = ColumnMap::parse("t_s=time:ms,az_cmd_v=u,az_rad=enc:deg").unwrap();
        let log = Log::parse("time,u,enc\n0,1.0,0\n1,1.5,90\n", "m.csv", &map).unwrap();
        assert_eq!(log.t_s, vec![0.0, 1e-3]);
        let az = log.axes[0].as_ref().unwrap();
        assert!((az.angle_rad[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // Rate from differences: (pi/2) / 1 ms.
        assert!((az.rate_rad_s[0] - std::f64::consts::FRAC_PI_2 / 1e-3).abs() < 1e-9);
        assert_eq!(az.rate_source, RateSource::EncoderDifferences);
        assert!(log.axes[1].is_none());
    }

    #[test]
    fn missing_time_names_it_and_what_was_found() {
        let e = Log::parse("a,b\n1,2\n", "x.csv", &ColumnMap::default()).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("missing column(s) t_s"), "{m}");
        assert!(m.contains("found: a, b"), "{m}");
    }

    #[test]
    fn unknown_role_and_unit_are_refused() {
        assert!(ColumnMap::parse("speed=v").is_err());
        assert!(ColumnMap::parse("az_rad=enc:furlong").is_err());
    }
}
