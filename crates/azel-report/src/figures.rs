//! The paper's figures drawn from a run: what each figure shows is chosen by the
//! scenario's mode, so `azel run` and `azel paper` write the same figures.
//!
//! | file | paper | mode | shows |
//! |---|---|---|---|
//! | `fig6-map-AXIS.svg` | Fig. 6 | inertial | phase margin over (`K_p`, `K_i`), boundary (14), design point |
//! | `fig7-ki-schedule.svg` | Fig. 7 | inertial, cascade | outer-loop `K_i` against axis speed |
//! | `fig8-step-responses.svg/.png` | Fig. 8 | position | angle and reference, switch into the ellipse (10) |
//! | `fig9-limit-cycle.svg` | Fig. 9 | position | error after settling with the precision limit |
//! | `fig9-phase-plane.svg` | Fig. 9 | position | (error, velocity) with the ellipse (10) |
//! | `fig10-inertial-rate.svg` | Fig. 10 | inertial | inertial rate under the base motion (15) |
//! | `fig11-inertial-position.svg/.png` | Fig. 11 | inertial | inertial position with the ±limit band |
//! | `comparison-inertial-position.svg/.png` | Sect. 4 | two inertial runs | cascade against friction compensation |
//!
//! Units at this edge: angles in mrad and rates in mrad/s (the specs are in mrad),
//! time in s; each axis label names its unit. Long traces are thinned for drawing
//! by keeping each bucket's minimum and maximum ([`thin`]), so peaks survive.

use std::path::Path;

use azel_control::{InertialLaw, PlatformConfig};

use crate::ReportError;
use crate::plot::{LineChart, Series, render_panels};
use crate::sc::{ControlMode, RunOutput, Scenario, Trace};

/// One written figure, as the HTML report shows it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// File name of the SVG inside the scenario folder.
    pub svg: String,
    /// File name of the PNG beside it, if one was written.
    pub png: Option<String>,
    /// Heading.
    pub title: String,
    /// What to look at, for a newcomer.
    pub caption: String,
}

/// Points drawn per series at most (two per bucket).
const MAX_POINTS: usize = 2400;

const AXES: [(&str, &str); 2] = [("azimuth", "az"), ("elevation", "el")];

/// Keeps, per bucket of consecutive points, the one with the smallest and the one
/// with the largest `y` (in time order): a thinned curve with every peak.
pub fn thin(points: Vec<(f64, f64)>, max_points: usize) -> Vec<(f64, f64)> {
    let buckets = (max_points / 2).max(1);
    if points.len() <= max_points {
        return points;
    }
    let per = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// A dense time-series curve (thinned, drawn 1 px wide: see [`Series::width`]).
fn trace_series(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
    let mut s = Series::new(name, thin(points, MAX_POINTS));
    s.width = 1;
    s
}

fn col(trace: &Trace, name: &str) -> Result<Vec<f64>, ReportError> {
    trace
        .column(name)
        .ok_or_else(|| ReportError::MissingColumn(name.to_string()))
}

fn xy(t: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    t.iter().zip(y).map(|(&t, &y)| (t, scale * y)).collect()
}

/// A vertical marker drawn as a two-point series from `y0` to `y1` at `x`.
fn vline(name: String, x: f64, y0: f64, y1: f64) -> Series {
    let mut s = Series::new(name, vec![(x, y0), (x, y1)]);
    s.color = Some(plotters::style::RGBColor(90, 90, 90));
    s
}

fn y_extent(s: &[Series]) -> (f64, f64) {
    s.iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)))
}

/// Writes the figures of one run into `dir` and returns them in reading order.
/// `config` is the controller configuration the run used (for the ellipse (10)
/// and the `K_i` schedule); `fig6` draws the Fig. 6 maps (costly: a grid of
/// margins) when given the scenario's design report.
pub fn scenario_figures(
    s: &Scenario,
    out: &RunOutput,
    config: Option<&PlatformConfig<f64>>,
    dir: &Path,
) -> Result<Vec<Figure>, ReportError> {
    let Some(control) = &s.control else {
        return open_loop_figures(out, dir);
    };
    match control.mode {
        ControlMode::Position => position_figures(s, out, config, dir),
        ControlMode::Inertial => inertial_figures(s, out, config, dir),
    }
}

fn open_loop_figures(out: &RunOutput, dir: &Path) -> Result<Vec<Figure>, ReportError> {
    let t = col(&out.trace, "t_s")?;
    let mut charts = Vec::new();
    for (axis, p) in AXES {
        let mut c = LineChart::new(
            format!("{axis}: angle relative to the base"),
            "time (s)",
            "angle (mrad)",
        );
        c.series.push(trace_series(
            format!("{axis} angle"),
            thin(
                xy(&t, &col(&out.trace, &format!("{p}_rad"))?, 1e3),
                MAX_POINTS,
            ),
        ));
        charts.push(c);
    }
    let file = "angles.svg";
    render_panels(&dir.join(file), (900, 360), &[&charts[0], &charts[1]])?;
    Ok(vec![Figure {
        svg: file.into(),
        png: None,
        title: "Axis angles".into(),
        caption: "The encoder angles of both axes (open loop: the commands are prescribed).".into(),
    }])
}

/// The first sample after the step where the ellipse value (10) drops below 1.
fn ellipse_entry(t: &[f64], e: &[f64], v: &[f64], e_lim: f64, v_lim: f64) -> Option<usize> {
    let value = |k: usize| (e[k] / e_lim).powi(2) + (v[k] / v_lim).powi(2);
    // Wait until the state has left the ellipse (the step), then find the entry.
    let left = (0..t.len()).find(|&k| value(k) > 1.0)?;
    (left..t.len()).find(|&k| value(k) < 1.0)
}

/// `(step time, end of the move)` of one axis: the step is the first sample
/// whose reference differs from the first; the move ends at 2.5 times the time
/// from the step to the switch into the ellipse (10) (or, with no switch, to the
/// last sample whose error exceeds 2 % of the step), at least 0.1 s after the
/// step and at most at the end of the run.
fn transient_end(t: &[f64], r: &[f64], e: &[f64], entry: Option<usize>) -> (f64, f64) {
    let (Some(&first), Some(&t_last)) = (r.first(), t.last()) else {
        return (0.0, 0.0);
    };
    let k_step = r.iter().position(|&x| x != first).unwrap_or(0);
    let t_step = t[k_step];
    let step = (r.last().copied().unwrap_or(first) - first).abs();
    let settled = entry
        .map(|k| t[k])
        .or_else(|| e.iter().rposition(|x| x.abs() > 0.02 * step).map(|k| t[k]));
    let end = settled.map_or(t_last, |ts| t_step + 2.5 * (ts - t_step));
    (t_step, end.max(t_step + 0.1).min(t_last))
}

fn position_figures(
    s: &Scenario,
    out: &RunOutput,
    config: Option<&PlatformConfig<f64>>,
    dir: &Path,
) -> Result<Vec<Figure>, ReportError> {
    let tr = &out.trace;
    let t = col(tr, "t_s")?;
    let specs = s.control.as_ref().map(|c| c.specs).unwrap_or_default();
    let (limit, window) = (specs.position_precision_mrad, specs.precision_window_s);
    let t_end = t.last().copied().unwrap_or(0.0);
    let mut figs = Vec::new();

    // Fig. 8: step responses with the switch into the ellipse.
    let mut steps = Vec::new();
    let mut transients = Vec::new();
    let mut planes = Vec::new();
    let mut cycle = LineChart::new(
        format!("Fig. 9: error after settling (last {window} s)"),
        "time (s)",
        "error r - q (mrad)",
    );
    for (i, (axis, p)) in AXES.into_iter().enumerate() {
        let q = col(tr, &format!("{p}_rad"))?;
        let r = col(tr, &format!("{p}_ref"))?;
        let v = col(tr, &format!("{p}_rate_rad_s"))?;
        let e: Vec<f64> = r.iter().zip(&q).map(|(r, q)| r - q).collect();
        let mut c = LineChart::new(
            format!("Fig. 8: {axis} step response"),
            "time (s)",
            "angle (mrad)",
        );
        c.series.push(Series::new(
            format!("{axis} reference r"),
            thin(xy(&t, &r, 1e3), MAX_POINTS),
        ));
        c.series.push(Series::new(
            format!("{axis} angle q"),
            thin(xy(&t, &q, 1e3), MAX_POINTS),
        ));
        let gains = config.map(|c| c.position[i]);
        let entry = gains.and_then(|g| ellipse_entry(&t, &e, &v, g.e_lim_rad, g.qdot_lim_rad_s));
        transients.push(transient_end(&t, &r, &e, entry));
        if let Some(k) = entry {
            let (y0, y1) = y_extent(&c.series);
            c.series.push(vline(
                format!("switch into ellipse (10) at {:.3} s", t[k]),
                t[k],
                y0,
                y1,
            ));
        }
        steps.push(c);

        // Fig. 9: the error after settling.
        let settled: Vec<(f64, f64)> = t
            .iter()
            .zip(&e)
            .filter(|(t, _)| **t >= t_end - window)
            .map(|(&t, &e)| (t, 1e3 * e))
            .collect();
        cycle.series.push(trace_series(
            format!("{axis} error"),
            thin(settled, MAX_POINTS),
        ));

        // Fig. 9: phase plane from the entry into the ellipse on, with the ellipse.
        let mut pp = LineChart::new(
            format!("Fig. 9: {axis} phase plane inside the ellipse (10)"),
            "error r - q (mrad)",
            "velocity (mrad/s)",
        );
        let from = entry.unwrap_or(0);
        let traj: Vec<(f64, f64)> = (from..t.len()).map(|k| (1e3 * e[k], 1e3 * v[k])).collect();
        let traj = if traj.len() > 4 * MAX_POINTS {
            let step = traj.len().div_ceil(4 * MAX_POINTS);
            traj.into_iter().step_by(step).collect()
        } else {
            traj
        };
        pp.series.push(trace_series(
            format!("{axis} trajectory after the switch"),
            traj,
        ));
        let last: Vec<(f64, f64)> = (0..t.len())
            .filter(|&k| t[k] >= t_end - window)
            .map(|k| (1e3 * e[k], 1e3 * v[k]))
            .collect();
        pp.series.push(trace_series(
            format!("{axis} limit cycle (last {window} s)"),
            last,
        ));
        if let Some(g) = gains {
            let ring: Vec<(f64, f64)> = (0..=200)
                .map(|k| {
                    let a = std::f64::consts::TAU * f64::from(k) / 200.0;
                    (
                        1e3 * g.e_lim_rad * a.cos(),
                        1e3 * g.qdot_lim_rad_s * a.sin(),
                    )
                })
                .collect();
            let mut el = Series::new(
                format!(
                    "ellipse (10): e_lim = {:.3} mrad, qdot_lim = {:.3} mrad/s",
                    1e3 * g.e_lim_rad,
                    1e3 * g.qdot_lim_rad_s
                ),
                ring,
            );
            el.color = Some(plotters::style::RGBColor(0, 0, 0));
            pp.series.push(el);
        }
        planes.push(pp);
    }
    cycle.hline(format!("spec +{limit} mrad"), limit);
    cycle.hline(format!("spec -{limit} mrad"), -limit);

    // Fig. 8 shows the transient: the move lasts a fraction of a second of a
    // run of seconds, and the hunting after it is Fig. 9's.
    let (t0, t1) = transients
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(s, e)| {
            (a.min(s), b.max(e))
        });
    if t0.is_finite() && t1 > t0 {
        let from = (t0 - 0.1 * (t1 - t0)).max(t.first().copied().unwrap_or(0.0));
        for c in &mut steps {
            for s in &mut c.series {
                s.points.retain(|p| p.0 >= from && p.0 <= t1);
            }
            c.title = format!("{} (the move: {from:.2} s to {t1:.2} s)", c.title);
        }
    }
    let f8 = "fig8-step-responses";
    figs.push(both_formats(
        dir,
        f8,
        "Fig. 8: position steps on both axes".into(),
        "Each axis moves to its new reference (r) under the PD (5): the command \
                  saturates, the axis accelerates and brakes. The time axis covers the move \
                  (from just before the step to well after the switch); what follows, the \
                  hunting, is Fig. 9. The grey vertical line marks the sample where the state \
                  (error, velocity) enters the ellipse (10) and the fine controller (PID) \
                  takes over."
            .into(),
        |path| Ok(render_panels(path, (900, 380), &[&steps[0], &steps[1]])?),
    )?);
    let f9 = "fig9-limit-cycle";
    figs.push(both_formats(
        dir,
        f9,
        "Fig. 9: the hunting limit cycle after settling".into(),
        format!(
            "The error of each axis over the last {window} s. Static friction makes the fine \
             PID hunt (stick, integrate, slip); the spec holds if every sample stays inside \
             the dashed ±{limit} mrad lines."
        ),
        |path| Ok(cycle.render(path)?),
    )?);
    let f9p = "fig9-phase-plane";
    figs.push(both_formats(
        dir,
        f9p,
        "Fig. 9: phase plane (error, velocity) with the ellipse (10)".into(),
        "The black curve is the commutation ellipse (10): inside it the fine \
                  controller acts. The first curve is the trajectory from the switch on; the \
                  second, the limit cycle of the last seconds, a small loop near the origin."
            .into(),
        |path| Ok(render_panels(path, (900, 420), &[&planes[0], &planes[1]])?),
    )?);
    Ok(figs)
}

fn inertial_figures(
    s: &Scenario,
    out: &RunOutput,
    config: Option<&PlatformConfig<f64>>,
    dir: &Path,
) -> Result<Vec<Figure>, ReportError> {
    let tr = &out.trace;
    let t = col(tr, "t_s")?;
    let limit = s
        .control
        .as_ref()
        .map(|c| c.specs)
        .unwrap_or_default()
        .inertial_pointing_mrad;
    let mut figs = Vec::new();

    // One panel per axis: their rates differ by a factor of a few.
    let mut rates = Vec::new();
    let mut pos = LineChart::new(
        "Fig. 11: inertial position (pointing error)",
        "time (s)",
        "inertial position (mrad)",
    );
    for (axis, p) in AXES {
        let mut rate = LineChart::new(
            format!("Fig. 10: {axis} inertial rate, zero setpoint, base motion (15)"),
            "time (s)",
            "inertial rate (mrad/s)",
        );
        rate.series.push(trace_series(
            format!("{axis} inertial rate"),
            xy(&t, &col(tr, &format!("{p}_inertial_rate_rad_s"))?, 1e3),
        ));
        rates.push(rate);
        pos.series.push(trace_series(
            format!("{axis} inertial position"),
            thin(
                xy(&t, &col(tr, &format!("{p}_inertial_angle_rad"))?, 1e3),
                MAX_POINTS,
            ),
        ));
    }
    pos.hline(format!("spec +{limit} mrad"), limit);
    pos.hline(format!("spec -{limit} mrad"), -limit);

    if let Some(InertialLaw::Cascade(g)) = config.map(|c| &c.inertial) {
        let mut c = LineChart::new(
            "Fig. 7: outer-loop K_i schedule (small-reference region)",
            "axis speed |q_dot| (mrad/s)",
            "outer K_i (1/s)",
        );
        for (i, (axis, _)) in AXES.into_iter().enumerate() {
            let sched = &g[i].outer_ki_schedule;
            let top = sched
                .points()
                .last()
                .map_or(0.01, |p| p.speed_rad_s)
                .max(1e-6);
            let pts: Vec<(f64, f64)> = (0..=300)
                .map(|k| {
                    let v = 1.5 * top * f64::from(k) / 300.0;
                    (1e3 * v, sched.ki_at(v))
                })
                .collect();
            c.series
                .push(Series::new(format!("{axis} K_i(speed)"), pts));
        }
        let f = "fig7-ki-schedule";
        figs.push(both_formats(
            dir,
            f,
            "Fig. 7: the outer loop's K_i against axis speed".into(),
            "With a small or zero rate reference the outer PI's integral gain is \
                      scheduled on the axis speed (tachometer): high near standstill, where \
                      friction holds the shaft, lower when the axis moves. Between the table's \
                      points the gain is interpolated linearly; beyond them it is held (when both axes \
                      use the same table, their curves overlap)."
                .into(),
            |path| Ok(c.render(path)?),
        )?);
    }

    let f10 = "fig10-inertial-rate";
    figs.push(both_formats(
        dir,
        f10,
        "Fig. 10: inertial rate under the base motion (15)".into(),
        "The rate of each axis in inertial space (what the gyro should read, zero \
                  setpoint). The base rolls, pitches and yaws slowly; the axes must creep \
                  against friction to cancel it. The peaks come at each velocity reversal, \
                  where the shaft sticks."
            .into(),
        |path| Ok(render_panels(path, (900, 360), &[&rates[0], &rates[1]])?),
    )?);
    let f11 = "fig11-inertial-position";
    figs.push(both_formats(
        dir,
        f11,
        "Fig. 11: inertial position with the ±spec band".into(),
        format!(
            "The integral of the inertial rate: with a zero rate setpoint it is the pointing \
             error. The spec holds if both curves stay inside the dashed ±{limit} mrad lines."
        ),
        |path| Ok(pos.render(path)?),
    )?);
    Ok(figs)
}

/// The comparison (end of Section 4): inertial position of two runs on the same
/// plant and disturbance, per axis, with the spec band. Written into `dir`.
pub fn comparison_figure(
    runs: [(&str, &RunOutput); 2],
    limit_mrad: f64,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let mut charts = Vec::new();
    for (axis, p) in AXES {
        let mut c = LineChart::new(
            format!("Comparison: {axis} inertial position, LuGre plant, base motion (15)"),
            "time (s)",
            "inertial position (mrad)",
        );
        for (label, out) in runs {
            let t = col(&out.trace, "t_s")?;
            let y = col(&out.trace, &format!("{p}_inertial_angle_rad"))?;
            c.series
                .push(trace_series(label, thin(xy(&t, &y, 1e3), MAX_POINTS)));
        }
        c.hline(format!("spec +{limit_mrad} mrad"), limit_mrad);
        c.hline(format!("spec -{limit_mrad} mrad"), -limit_mrad);
        charts.push(c);
    }
    let f = "comparison-inertial-position";
    both_formats(
        dir,
        f,
        "Comparison: cascade against friction compensation".into(),
        format!(
            "The same LuGre plant, the same base motion (15) and zero setpoint: the cascade \
             of Fig. 4 against the single loop with static-model friction compensation \
             (after Altpeter 1999). The compensation's friction model is static while the \
             plant's is dynamic. Inside the dashed ±{limit_mrad} mrad lines the spec holds."
        ),
        |path| Ok(render_panels(path, (900, 380), &[&charts[0], &charts[1]])?),
    )
}

/// Draws one figure as `STEM.svg` and `STEM.png` in `dir` (`draw` is called once
/// per file) and describes it for the page.
pub(crate) fn both_formats(
    dir: &Path,
    stem: &str,
    title: String,
    caption: String,
    draw: impl Fn(&Path) -> Result<(), ReportError>,
) -> Result<Figure, ReportError> {
    for ext in ["svg", "png"] {
        draw(&dir.join(format!("{stem}.{ext}")))?;
    }
    Ok(Figure {
        svg: format!("{stem}.svg"),
        png: Some(format!("{stem}.png")),
        title,
        caption,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_peaks_and_the_order() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|k| (f64::from(k), if k == 4321 { 9.0 } else { 0.0 }))
            .collect();
        let th = thin(pts, 100);
        assert!(th.len() <= 100, "{}", th.len());
        assert!(th.contains(&(4321.0, 9.0)));
        assert!(th.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn markup_characters_in_labels_leave_the_svg_well_formed() {
        let tmp = tempfile::tempdir().expect("tmp");
        let path = tmp.path().join("x.svg");
        let mut c = LineChart::new("a & b < c", "t (s)", "e \"q\" (mrad)");
        c.series
            .push(Series::new("r > q & 'x'", vec![(0.0, 0.0), (1.0, 1.0)]));
        c.render(&path).expect("render");
        let text = std::fs::read_to_string(&path).expect("read");
        let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
        let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
        assert!(texts.iter().any(|t| t.contains("a & b < c")), "{texts:?}");
    }

    #[test]
    fn the_move_window_spans_the_step_to_well_after_the_switch() {
        // 10 s at 1 kHz, a step at 0.1 s, the switch into the ellipse at 0.4 s.
        let t: Vec<f64> = (0..10_000).map(|k| f64::from(k) / 1000.0).collect();
        let r: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 0.1 { 0.1 } else { 0.0 })
            .collect();
        let e = vec![0.0; t.len()];
        let (t0, t1) = transient_end(&t, &r, &e, Some(400));
        assert_eq!(t0, 0.1);
        assert!((t1 - (0.1 + 2.5 * 0.3)).abs() < 1e-12, "{t1}");
        assert!(
            t1 < 0.1 * t[t.len() - 1],
            "the window is the move, not the run"
        );
        // Without a switch, the last error above 2 % of the step ends the move.
        let e: Vec<f64> = t
            .iter()
            .map(|&t| if t < 0.5 { 0.05 } else { 0.0 })
            .collect();
        let (_, t1) = transient_end(&t, &r, &e, None);
        assert!((t1 - (0.1 + 2.5 * 0.399)).abs() < 1e-9, "{t1}");
    }

    #[test]
    fn ellipse_entry_is_found_after_leaving() {
        let t: Vec<f64> = (0..5).map(f64::from).collect();
        let e = [0.0, 2.0, 1.5, 0.5, 0.1];
        let v = [0.0; 5];
        assert_eq!(ellipse_entry(&t, &e, &v, 1.0, 1.0), Some(3));
    }
}
