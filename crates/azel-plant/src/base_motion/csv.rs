//! Recorded base motion: replay of a vehicle log (an IMU or INS record) given as
//! CSV text whose header names its columns.
//!
//! # Columns (SI; the header names them, in any order)
//!
//! | column | meaning |
//! |---|---|
//! | `t_s` | time, s (required; strictly increasing) |
//! | `roll_rate_rad_s`, `pitch_rate_rad_s`, `yaw_rate_rad_s` | body rates `p, q, r`, rad/s |
//! | `roll_rad`, `pitch_rad`, `yaw_rad` | attitude angles `phi, theta, psi`, rad |
//! | `accel_x_m_s2`, `accel_y_m_s2`, `accel_z_m_s2` | specific force (an accelerometer's reading: acceleration minus gravity) in base axes, x forward, y right, z down, m/s^2 (about `(0, 0, -9.81)` at rest); used by the imbalance torques |
//!
//! A log with other names maps them (`columns = { roll_rate_rad_s = "gyro_x" }` in
//! the scenario: standard name = name in the file). Every header column must be a
//! standard name or mapped to one; a rate or angle column the log lacks reads as
//! zero, and without acceleration columns the imbalance sees gravity alone. Lines that
//! are empty or start with `#` are skipped.
//!
//! # Time
//!
//! Run time `t` reads the log at `t_0 + t`, `t_0` its first time stamp: a log
//! recorded with any clock replays from its start. It must cover the run
//! (`t_last - t_0 >= duration`), and no interval may exceed the gap limit
//! (`max_gap_s`; default 5 times the log's median interval): a dropout would
//! otherwise be bridged silently by the interpolation.
//!
//! # Interpolation, and rates consistent with the kinematics
//!
//! - Rate columns present: the body rates are interpolated linearly (default) or
//!   by cubic Hermite with centred-difference slopes (`rate_interpolation =
//!   "cubic"`); angles, if the log has them too, by cubic Hermite; otherwise the
//!   reported angles are the trapezoid integral of the rates (informational: the
//!   gimbal sees the body rates).
//! - Attitude columns only: the angles are interpolated by cubic Hermite (C1),
//!   their rates are the interpolant's exact derivative, and the body rates follow
//!   from them through the scenario's kinematics (angle rates, or exact ZYX), so
//!   the rates are the derivatives of the replayed attitude.
//! - Acceleration columns: linear interpolation.
//!
//! Evaluation is a binary search over the time stamps and a few multiplies; it
//! allocates nothing.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{BaseState, Kinematics, body_state};

/// The standard column names, in the order [`BaseLog`] stores them.
pub const COLUMNS: [&str; 10] = [
    "t_s",
    "roll_rate_rad_s",
    "pitch_rate_rad_s",
    "yaw_rate_rad_s",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "accel_x_m_s2",
    "accel_y_m_s2",
    "accel_z_m_s2",
];

/// The most data rows a log may have (10^7: 10^5 s at 100 Hz).
pub const MAX_LOG_ROWS: usize = 10_000_000;

/// How body rates given as samples are interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RateInterpolation {
    /// Piecewise linear (continuous rates).
    #[default]
    Linear,
    /// Cubic Hermite with centred-difference slopes (continuous rates and
    /// accelerations' continuity at knots of smooth data).
    Cubic,
}

/// A problem in a log file, located by its line and column (both 1-based; column
/// counts characters to the start of the field).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {column_name}{}: {problem}", value.as_ref().map(|v| format!(" = {v}")).unwrap_or_default())]
pub struct CsvError {
    /// Line in the file, from 1.
    pub line: usize,
    /// Column (characters) in the line, from 1.
    pub column: usize,
    /// The column's header name (or `header` for the header itself).
    pub column_name: String,
    /// The offending text, as written.
    pub value: Option<String>,
    /// What is wrong and what is allowed.
    pub problem: String,
    /// For an unknown header name: the names allowed, for a nearest-name hint.
    pub unknown_name: bool,
}

/// A parsed log, ready to replay.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BaseLog {
    t: Vec<f64>,
    /// `[p, q, r]`, `[phi, theta, psi]`, `[ax, ay, az]`, each present or not.
    data: [Option<Vec<f64>>; 9],
    /// Trapezoid integrals of the rates at the samples (rates only, no angles).
    integrals: [Option<Vec<f64>>; 3],
    /// The Hermite slopes at the samples of the columns of `data` read by
    /// Hermite interpolation ([`node_slope`]), computed once: a replay reads
    /// the log at every stage.
    slopes: [Option<Vec<f64>>; 9],
    rate_interpolation: RateInterpolation,
    kinematics: Kinematics,
}

/// How to read a log.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadOptions {
    /// Standard name -> name in the file.
    pub columns: BTreeMap<String, String>,
    /// Interpolation of rate columns.
    pub rate_interpolation: RateInterpolation,
    /// Kinematics for attitude-only logs.
    pub kinematics: Kinematics,
    /// The largest allowed interval, s (`None`: 5 times the median interval).
    pub max_gap_s: Option<f64>,
}

impl BaseLog {
    /// Parses `text`.
    ///
    /// # Errors
    /// The first problem, located: an unknown or duplicate header column, a
    /// missing `t_s` or no motion column, a row with the wrong number of fields,
    /// a field that is not a finite number, a time not after the previous one, a
    /// gap beyond the limit, fewer than two rows or more than [`MAX_LOG_ROWS`].
    pub fn parse(text: &str, opts: &ReadOptions) -> Result<BaseLog, CsvError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let err = |line, column, name: &str, value: Option<&str>, problem: String| CsvError {
            line,
            column,
            column_name: name.to_string(),
            value: value.map(str::to_string),
            problem,
            unknown_name: false,
        };
        let Some((hline, header)) = lines.next() else {
            return Err(err(
                1,
                1,
                "header",
                None,
                "the file is empty: expected a header line naming the columns (t_s, ...)".into(),
            ));
        };
        // Map each header field to a standard slot.
        let by_file_name: BTreeMap<&str, &str> = opts
            .columns
            .iter()
            .map(|(std_name, file_name)| (file_name.as_str(), std_name.as_str()))
            .collect();
        let mut slots: Vec<usize> = Vec::new();
        let mut seen = [false; COLUMNS.len()];
        for (name, col) in fields(header) {
            let std_name = by_file_name.get(name).copied().unwrap_or(name);
            let Some(slot) = COLUMNS.iter().position(|c| *c == std_name) else {
                let mut e = err(
                    hline,
                    col,
                    name,
                    None,
                    format!(
                        "unknown column: expected one of {} (or map it in base_motion.columns)",
                        COLUMNS.join(", ")
                    ),
                );
                e.unknown_name = true;
                return Err(e);
            };
            if seen[slot] {
                return Err(err(
                    hline,
                    col,
                    name,
                    None,
                    format!("column {std_name} appears twice"),
                ));
            }
            seen[slot] = true;
            slots.push(slot);
        }
        if !seen[0] {
            return Err(err(
                hline,
                1,
                "header",
                Some(header),
                "no t_s column: the header must name a time column t_s (s)".into(),
            ));
        }
        if !seen[1..7].iter().any(|s| *s) {
            return Err(err(
                hline,
                1,
                "header",
                Some(header),
                "no motion column: expected body rates (roll_rate_rad_s, pitch_rate_rad_s, \
                 yaw_rate_rad_s) and/or attitudes (roll_rad, pitch_rad, yaw_rad)"
                    .into(),
            ));
        }
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); COLUMNS.len()];
        let mut intervals: Vec<(f64, usize)> = Vec::new();
        let mut last_line = hline;
        for (lno, line) in lines {
            last_line = lno;
            if cols[0].len() >= MAX_LOG_ROWS {
                return Err(err(
                    lno,
                    1,
                    "t_s",
                    None,
                    format!("more than {MAX_LOG_ROWS} rows: decimate the log"),
                ));
            }
            let mut n = 0;
            for (k, (text, col)) in fields(line).enumerate() {
                let Some(&slot) = slots.get(k) else {
                    return Err(err(
                        lno,
                        col,
                        "row",
                        Some(text),
                        format!("{} fields, the header has {}", k + 1, slots.len()),
                    ));
                };
                let name = COLUMNS[slot];
                let v: f64 = text
                    .parse()
                    .map_err(|_| err(lno, col, name, Some(text), "not a number".into()))?;
                if !v.is_finite() {
                    return Err(err(
                        lno,
                        col,
                        name,
                        Some(text),
                        "not finite: expected a finite number".into(),
                    ));
                }
                if slot == 0
                    && let Some(&prev) = cols[0].last()
                {
                    if v <= prev {
                        return Err(err(
                            lno,
                            col,
                            name,
                            Some(text),
                            format!(
                                "time not after the previous row's {prev} s: expected strictly \
                                 increasing time (a duplicate or out-of-order row)"
                            ),
                        ));
                    }
                    intervals.push((v - prev, lno));
                }
                cols[slot].push(v);
                n = k + 1;
            }
            if n < slots.len() {
                return Err(err(
                    lno,
                    line.len() + 1,
                    COLUMNS[slots[n]],
                    None,
                    format!("missing: {n} fields, the header has {}", slots.len()),
                ));
            }
        }
        let t = std::mem::take(&mut cols[0]);
        if t.len() < 2 {
            return Err(err(
                last_line,
                1,
                "t_s",
                None,
                format!("{} data rows: expected at least 2", t.len()),
            ));
        }
        let limit = match opts.max_gap_s {
            Some(g) => g,
            None => {
                let mut d: Vec<f64> = intervals.iter().map(|(d, _)| *d).collect();
                d.sort_by(f64::total_cmp);
                5.0 * d[d.len() / 2]
            }
        };
        if let Some((d, lno)) = intervals.iter().find(|(d, _)| *d > limit) {
            return Err(err(
                *lno,
                1,
                "t_s",
                None,
                format!(
                    "a gap of {d} s before this row: expected intervals <= {limit} s \
                     (base_motion.max_gap_s; default 5 times the median interval)"
                ),
            ));
        }
        let mut data: [Option<Vec<f64>>; 9] = Default::default();
        for (slot, c) in cols.into_iter().enumerate().skip(1) {
            if seen[slot] {
                data[slot - 1] = Some(c);
            }
        }
        let has_angles = data[3..6].iter().any(Option::is_some);
        let integrals = [0, 1, 2].map(|i| {
            let r = data[i].as_ref()?;
            if has_angles {
                return None;
            }
            let mut acc = Vec::with_capacity(r.len());
            acc.push(0.0);
            for k in 1..r.len() {
                acc.push(acc[k - 1] + 0.5 * (r[k] + r[k - 1]) * (t[k] - t[k - 1]));
            }
            Some(acc)
        });
        // The columns read by Hermite interpolation: the angles, and the rates
        // when cubic (the accelerations are linear).
        let cubic_rates = opts.rate_interpolation == RateInterpolation::Cubic;
        let slopes = std::array::from_fn(|i| {
            let hermite_read = (3..6).contains(&i) || (i < 3 && cubic_rates);
            let v = data[i].as_ref().filter(|_| hermite_read)?;
            Some((0..v.len()).map(|k| node_slope(&t, v, k)).collect())
        });
        Ok(BaseLog {
            t,
            data,
            integrals,
            slopes,
            rate_interpolation: opts.rate_interpolation,
            kinematics: opts.kinematics,
        })
    }

    /// The first sample index whose time is after `tl` (`partition_point` of
    /// `t <= tl`), searched from where a uniform log would have it: a few
    /// comparisons for a log of near-constant rate, the binary search when the
    /// guess is more than a few samples off.
    #[inline]
    fn first_after(&self, tl: f64) -> usize {
        let t = &self.t;
        let n = t.len();
        let span = t[n - 1] - t[0];
        let guess = ((tl - t[0]) / span * (n - 1) as f64) as usize;
        let mut p = guess.min(n);
        for _ in 0..8 {
            if p > 0 && t[p - 1] > tl {
                p -= 1;
            } else if p < n && t[p] <= tl {
                p += 1;
            } else {
                return p;
            }
        }
        t.partition_point(|x| *x <= tl)
    }

    /// The slopes of column `i` (empty for an absent column, which is never read).
    #[inline]
    fn slopes_of(&self, i: usize) -> &[f64] {
        self.slopes[i].as_deref().unwrap_or(&[])
    }

    /// Whether the log holds any data (an unloaded log is empty).
    pub fn is_empty(&self) -> bool {
        self.t.len() < 2
    }

    /// The time the log covers from its first stamp, s.
    pub fn span_s(&self) -> f64 {
        match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.t.len()
    }

    /// Whether the log gives the base's linear acceleration.
    pub fn has_acceleration(&self) -> bool {
        self.data[6..9].iter().any(Option::is_some)
    }

    /// The base's state at run time `t_s` (the log read at `t_0 + t_s`; held at
    /// its ends outside). Allocates nothing.
    pub fn at(&self, t_s: f64) -> BaseState {
        if self.is_empty() {
            return BaseState::default();
        }
        let n = self.t.len();
        let tl = (self.t[0] + t_s).clamp(self.t[0], self.t[n - 1]);
        let k = self.first_after(tl).clamp(1, n - 1) - 1;
        let h = self.t[k + 1] - self.t[k];
        let u = (tl - self.t[k]) / h;
        let has_rates = self.data[0..3].iter().any(Option::is_some);
        let mut accel = [0.0; 3];
        for (i, a) in accel.iter_mut().enumerate() {
            if let Some(v) = &self.data[6 + i] {
                *a = v[k] + u * (v[k + 1] - v[k]);
            }
        }
        let mut state = if has_rates {
            let mut rates = [0.0; 3];
            let mut angles = [0.0; 3];
            for i in 0..3 {
                if let Some(v) = &self.data[i] {
                    rates[i] = match self.rate_interpolation {
                        RateInterpolation::Linear => v[k] + u * (v[k + 1] - v[k]),
                        RateInterpolation::Cubic => hermite(&self.t, v, self.slopes_of(i), k, u).0,
                    };
                    if let Some(c) = &self.integrals[i] {
                        // Exact integral of the linear interpolant within the interval.
                        angles[i] = c[k] + h * u * (v[k] + 0.5 * u * (v[k + 1] - v[k]));
                    }
                }
                if let Some(v) = &self.data[3 + i] {
                    angles[i] = hermite(&self.t, v, self.slopes_of(3 + i), k, u).0;
                }
            }
            BaseState {
                angles_rad: angles,
                body_rates_rad_s: rates,
                ..BaseState::default()
            }
        } else {
            let mut angles = [0.0; 3];
            let mut rates = [0.0; 3];
            for i in 0..3 {
                if let Some(v) = &self.data[3 + i] {
                    (angles[i], rates[i]) = hermite(&self.t, v, self.slopes_of(3 + i), k, u);
                }
            }
            body_state(angles, rates, self.kinematics)
        };
        if self.has_acceleration() {
            state.specific_force_m_s2 = Some(accel);
        }
        state
    }
}

/// The Hermite slope of column `v` at sample `i`: the centred difference
/// (one-sided at the ends).
fn node_slope(t: &[f64], v: &[f64], i: usize) -> f64 {
    let n = t.len();
    if i == 0 {
        (v[1] - v[0]) / (t[1] - t[0])
    } else if i == n - 1 {
        (v[n - 1] - v[n - 2]) / (t[n - 1] - t[n - 2])
    } else {
        (v[i + 1] - v[i - 1]) / (t[i + 1] - t[i - 1])
    }
}

/// Cubic Hermite interpolation on interval `k` at fraction `u` with the
/// samples' slopes `slope` ([`node_slope`]): value and time derivative.
#[inline]
fn hermite(t: &[f64], v: &[f64], slope: &[f64], k: usize, u: f64) -> (f64, f64) {
    let h = t[k + 1] - t[k];
    let (m0, m1) = (slope[k] * h, slope[k + 1] * h);
    let (p0, p1) = (v[k], v[k + 1]);
    let (u2, u3) = (u * u, u * u * u);
    let value = (2.0 * u3 - 3.0 * u2 + 1.0) * p0
        + (u3 - 2.0 * u2 + u) * m0
        + (-2.0 * u3 + 3.0 * u2) * p1
        + (u3 - u2) * m1;
    let d = (6.0 * u2 - 6.0 * u) * p0
        + (3.0 * u2 - 4.0 * u + 1.0) * m0
        + (-6.0 * u2 + 6.0 * u) * p1
        + (3.0 * u2 - 2.0 * u) * m1;
    (value, d / h)
}

/// The comma-separated fields of `line`, trimmed, with the 1-based character
/// column where each starts.
fn fields(line: &str) -> impl Iterator<Item = (&str, usize)> {
    let mut start = 0;
    line.split(',').map(move |f| {
        let lead = f.len() - f.trim_start().len();
        let col = line[..start + lead].chars().count() + 1;
        start += f.len() + 1;
        (f.trim(), col)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<BaseLog, CsvError> {
        BaseLog::parse(text, &ReadOptions::default())
    }

    /// The interval search from the uniform guess finds what the binary
    /// search finds, on a log whose rate changes tenfold (so the guess is far
    /// off in places) and at every sample time, between samples and outside.
    #[test]
    fn the_interval_search_equals_the_binary_search() {
        let mut text = String::from("t_s,roll_rate_rad_s\n");
        let mut t = 0.0;
        for k in 0..400 {
            text.push_str(&format!("{t},{}\n", (0.1 * k as f64).sin()));
            t += if k < 200 { 0.01 } else { 0.001 };
        }
        let opts = ReadOptions {
            max_gap_s: Some(1.0),
            ..ReadOptions::default()
        };
        let log = BaseLog::parse(&text, &opts).expect("parses");
        let probes = log
            .t
            .iter()
            .flat_map(|&x| [x, x + 1e-4, x - 1e-4])
            .chain([-1.0, 1e9]);
        for tl in probes {
            assert_eq!(
                log.first_after(tl),
                log.t.partition_point(|x| *x <= tl),
                "at {tl}"
            );
        }
    }

    /// The log's specific force, interpolated, reaches the imbalance torque: a
    /// head whose centre sits `r_z` below the elevation axis, at zero angles, feels
    /// `tau = -m r_z f_x` from a forward specific force `f_x` (the axis component
    /// of `r x (-m f)`, `disturbance` module doc), and gravity's `f_z` not at all.
    #[test]
    fn the_logged_specific_force_drives_the_imbalance() {
        let log = parse(
            "t_s,pitch_rate_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2\n0,0,1,0,-9.8\n1,0,3,0,-9.8\n",
        )
        .unwrap();
        assert!(log.has_acceleration());
        let s = log.at(0.5);
        assert_eq!(s.specific_force_m_s2, Some([2.0, 0.0, -9.8]));
        let (m, rz) = (5.0, 0.1);
        let head = crate::disturbance::AxisDisturbance {
            imbalance: Some(crate::disturbance::Imbalance {
                mass_kg: m,
                offset_m: [0.0, 0.0, rz],
            }),
            ..Default::default()
        };
        let none = crate::disturbance::AxisDisturbance::default();
        let tau = crate::disturbance::torques_nm([&none, &head], [0.0; 2], [0.0; 2], &s);
        assert!((tau[1] - (-m * rz * 2.0)).abs() < 1e-12, "{tau:?}");
        // Without the acceleration columns: gravity alone, level, no torque here.
        let plain = parse("t_s,pitch_rate_rad_s\n0,0\n1,0\n").unwrap();
        assert!(!plain.has_acceleration());
        let tau =
            crate::disturbance::torques_nm([&none, &head], [0.0; 2], [0.0; 2], &plain.at(0.5));
        assert!(tau[1].abs() < 1e-12, "{tau:?}");
    }

    #[test]
    fn linear_rates_and_their_integral() {
        let log = parse("t_s,yaw_rate_rad_s\n0,0\n1,2\n2,2\n").unwrap();
        let s = log.at(0.5);
        assert_eq!(s.body_rates_rad_s, [0.0, 0.0, 1.0]);
        // ∫0^0.5 2t dt = 0.25.
        assert!((s.angles_rad[2] - 0.25).abs() < 1e-15);
        assert!((log.at(1.5).angles_rad[2] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn attitude_rates_are_the_derivative_of_the_replayed_attitude() {
        let mut text = String::from("t_s,roll_rad,pitch_rad,yaw_rad\n");
        for k in 0..=200 {
            let t = k as f64 * 0.05;
            text += &format!(
                "{t},{},{},{}\n",
                0.1 * t.sin(),
                0.2 * (0.5 * t).cos(),
                0.05 * t
            );
        }
        for kin in [Kinematics::AngleRates, Kinematics::EulerZyx] {
            let opts = ReadOptions {
                kinematics: kin,
                ..Default::default()
            };
            let log = BaseLog::parse(&text, &opts).unwrap();
            let t = 3.3;
            let h = 1e-6;
            let (a, b) = (log.at(t - h).angles_rad, log.at(t + h).angles_rad);
            let d = [0, 1, 2].map(|i| (b[i] - a[i]) / (2.0 * h));
            let want = body_state(log.at(t).angles_rad, d, kin).body_rates_rad_s;
            for (got, want) in log.at(t).body_rates_rad_s.iter().zip(want) {
                assert!((got - want).abs() < 1e-7, "{got} vs {want}");
            }
        }
    }

    #[test]
    fn a_mapped_column_is_read() {
        let opts = ReadOptions {
            columns: [
                ("t_s".to_string(), "time".to_string()),
                ("pitch_rate_rad_s".into(), "gy".into()),
            ]
            .into_iter()
            .collect(),
            ..Default::default()
        };
        let log = BaseLog::parse("time, gy\n0, 1\n1, 3\n", &opts).unwrap();
        assert_eq!(log.at(0.5).body_rates_rad_s[1], 2.0);
    }

    #[test]
    fn the_log_starts_at_its_first_stamp_and_covers_its_span() {
        let log = parse("t_s,roll_rate_rad_s\n100,1\n101,3\n").unwrap();
        assert_eq!(log.at(0.5).body_rates_rad_s[0], 2.0);
        assert_eq!(log.span_s(), 1.0);
    }

    #[test]
    fn each_problem_is_located() {
        let e = |text: &str| parse(text).unwrap_err();
        let u = e("t_s,rol_rate_rad_s\n0,1\n");
        assert_eq!((u.line, u.column, u.unknown_name), (1, 5, true));
        assert_eq!(u.column_name, "rol_rate_rad_s");
        let nan = e("t_s,roll_rad\n0,0\n0.1,NaN\n");
        assert_eq!(
            (nan.line, nan.column, nan.value.as_deref()),
            (3, 5, Some("NaN"))
        );
        let dup = e("t_s,roll_rad\n0,0\n0.1,0\n0.1,0\n");
        assert_eq!((dup.line, dup.column), (4, 1));
        let back = e("t_s,roll_rad\n0,0\n0.2,0\n0.1,0\n");
        assert_eq!(back.line, 4);
        let gap = e("t_s,roll_rad\n0,0\n0.1,0\n0.2,0\n0.3,0\n5.0,0\n5.1,0\n");
        assert_eq!((gap.line, gap.column_name.as_str()), (6, "t_s"));
        assert!(gap.problem.contains("gap"), "{gap}");
        let short = e("t_s,roll_rad\n0,0\n");
        assert!(short.problem.contains("at least 2"), "{short}");
        let fields = e("t_s,roll_rad\n0,0\n0.1\n");
        assert_eq!(fields.line, 3);
        assert!(
            e("t_s,accel_x_m_s2\n0,0\n1,0\n")
                .problem
                .contains("no motion column")
        );
        assert!(e("roll_rad\n0\n1\n").problem.contains("no t_s"));
        assert!(e("t_s,roll_rad,roll_rad\n").problem.contains("twice"));
        assert_eq!(
            e("t_s,roll_rad\n0,0\n0.1,abc\n").value.as_deref(),
            Some("abc")
        );
    }
}
