//! `report.html` of `azel identify --out DIR`: per identified axis, the steady
//! friction points with the fitted Stribeck curve of each direction (eq. 3,
//! `F(v) = sgn(v) [F_c + (F_s - F_c) exp(-B |v|) + F_v |v|]`) and the located
//! breakaways; per log, the re-simulated rate and angle against the measured ones
//! and their residuals; the parameter table with its confidence intervals, and
//! the fit quality (NRMSE of the re-simulation). Same page rules as the scenario
//! reports ([`super`]): self-contained XHTML, inline SVG, every string escaped.
//!
//! Units at this edge: rates in rad/s, angles in mrad (the residuals are small),
//! torques in N m; the data files (`identify.json`, `fit-*.csv`) stay SI.

use std::path::Path;

use azel_identify::Identification;
use azel_identify::identify::{AxisIdentification, Estimate, Model, SideEstimate};
use azel_identify::quality::LogFit;
use azel_plant::{AXIS_NAMES, StribeckSide};
use maud::{Markup, html};

use super::{figure, num, page, write};
use crate::ReportError;
use crate::figures::{Figure, both_formats, thin};
use crate::plot::{LineChart, Series, render_panels};
use crate::units::sig;

/// Points drawn per trace at most.
const MAX_POINTS: usize = 2400;

/// Each point drawn as a small `+` (a series whose segments are broken by
/// non-finite points), sized relative to the data's extent.
fn crosses(name: &str, pts: &[(f64, f64)], size: (f64, f64)) -> Series {
    let (dx, dy) = (0.012 * size.0, 0.02 * size.1);
    let mut v = Vec::with_capacity(6 * pts.len());
    for &(x, y) in pts {
        v.extend([
            (x - dx, y),
            (x + dx, y),
            (f64::NAN, f64::NAN),
            (x, y - dy),
            (x, y + dy),
            (f64::NAN, f64::NAN),
        ]);
    }
    Series::new(name, v)
}

/// The Stribeck curve of one direction, signed: `(s v, s F(v))` for speeds up to `vmax`.
fn curve(side: &StribeckSide, sign: f64, vmax: f64) -> Vec<(f64, f64)> {
    (0..=80)
        .map(|i| {
            let v = vmax * (f64::from(i) / 80.0).powi(2);
            (
                sign * v,
                sign * (side.stribeck_nm(v) + side.viscous_nm_s_per_rad * v),
            )
        })
        .collect()
}

fn stribeck_figure(
    dir: &Path,
    a: &AxisIdentification,
    sides: [StribeckSide; 2],
) -> Result<Figure, ReportError> {
    let pts: Vec<(f64, f64)> = a
        .steady_points
        .iter()
        .map(|p| (p.rate_rad_s, p.torque_nm))
        .collect();
    let brk: Vec<(f64, f64)> = a.breakaways.iter().map(|b| (0.0, b.torque_nm)).collect();
    let vmax = |sign: f64| {
        pts.iter()
            .filter(|p| p.0 * sign > 0.0)
            .map(|p| p.0.abs())
            .fold(0.05, f64::max)
            * 1.1
    };
    let curves = [
        curve(&sides[0], 1.0, vmax(1.0)),
        curve(&sides[1], -1.0, vmax(-1.0)),
    ];
    let all: Vec<(f64, f64)> = pts
        .iter()
        .chain(&brk)
        .chain(curves.iter().flatten())
        .copied()
        .collect();
    let ext = |f: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = all
            .iter()
            .map(f)
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
        (hi - lo).max(1e-9)
    };
    let size = (ext(|p| p.0), ext(|p| p.1));
    let mut c = LineChart::new(
        format!("{}: steady friction and the fitted Stribeck curve", a.axis),
        "rate (rad/s)",
        "friction torque (N m)",
    );
    c.series.push(Series::new(
        "fitted curve, positive direction",
        curves[0].clone(),
    ));
    c.series.push(Series::new(
        "fitted curve, negative direction",
        curves[1].clone(),
    ));
    c.series.push(crosses(
        "steady points (drive torque at a settled speed)",
        &pts,
        size,
    ));
    c.series.push(crosses(
        "breakaways (drive torque at the onset)",
        &brk,
        size,
    ));
    both_formats(
        dir,
        &format!("identify-{}-stribeck", a.axis),
        format!("{}: friction curve", a.axis),
        "Each cross on a branch is a constant-voltage step that settled: its speed and \
         the drive torque that held it. The lines are the identified Stribeck curve of each \
         direction; the crosses at zero rate are the breakaways (F_s, as the model locates \
         the onset). A good fit threads the crosses; a curve that misses them at low speed \
         has the wrong Stribeck speed B."
            .into(),
        |path| Ok(c.render(path)?),
    )
}

fn trace_figures(dir: &Path, i: usize, f: &LogFit) -> Result<Vec<Figure>, ReportError> {
    let Some(tr) = &f.traces else {
        return Ok(Vec::new());
    };
    let xy = |y: &[f64], scale: f64| -> Vec<(f64, f64)> {
        let p = tr.t_s.iter().zip(y).map(|(t, y)| (*t, scale * y)).collect();
        thin(p, MAX_POINTS)
    };
    let thin_series = |name: &str, pts: Vec<(f64, f64)>| {
        let mut s = Series::new(name, pts);
        s.width = 1;
        s
    };
    let diff = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
    let mut rate = LineChart::new(
        format!("{} ({}): rate, measured and re-simulated", f.log, f.axis),
        "time (s)",
        "rate (rad/s)",
    );
    rate.series
        .push(thin_series("measured", xy(&tr.rate_log, 1.0)));
    rate.series
        .push(thin_series("re-simulated", xy(&tr.rate_sim, 1.0)));
    let mut angle = LineChart::new(
        format!("{} ({}): angle, measured and re-simulated", f.log, f.axis),
        "time (s)",
        "angle (mrad)",
    );
    angle
        .series
        .push(thin_series("measured", xy(&tr.angle_log, 1e3)));
    angle
        .series
        .push(thin_series("re-simulated", xy(&tr.angle_sim, 1e3)));
    let mut r_rate = LineChart::new(
        "rate residual, re-simulated - measured",
        "time (s)",
        "rate residual (rad/s)",
    );
    r_rate.series.push(thin_series(
        "rate residual",
        xy(&diff(&tr.rate_sim, &tr.rate_log), 1.0),
    ));
    let mut r_angle = LineChart::new(
        "angle residual, re-simulated - measured",
        "time (s)",
        "angle residual (mrad)",
    );
    r_angle.series.push(thin_series(
        "angle residual",
        xy(&diff(&tr.angle_sim, &tr.angle_log), 1e3),
    ));
    let stem = format!("identify-{}-log{}", f.axis, i + 1);
    let traces = both_formats(
        dir,
        &format!("{stem}-traces"),
        format!("{} on {}: re-simulated against measured", f.axis, f.log),
        format!(
            "The identified plant run open loop under the log's own commands from its first \
             angle, at rest (what `azel run` would do with the written fragment), over the \
             measured signals. Rate NRMSE {}, angle NRMSE {}. In open loop the angle \
             accumulates every rate error, so a slow drift apart is expected; a rate that \
             misses the shape of a step or a breakaway is not.",
            sig(f.rate_nrmse, 3),
            sig(f.angle_nrmse, 3)
        ),
        |path| Ok(render_panels(path, (900, 340), &[&rate, &angle])?),
    )?;
    let residuals = both_formats(
        dir,
        &format!("{stem}-residuals"),
        format!("{} on {}: residuals", f.axis, f.log),
        "Re-simulated minus measured. White noise around zero is the sensor; spikes at \
         reversals and breakaways are where the friction model is least exact; a ramp in \
         the angle residual is a small rate bias integrated."
            .into(),
        |path| Ok(render_panels(path, (900, 300), &[&r_rate, &r_angle])?),
    )?;
    Ok(vec![traces, residuals])
}

fn interval(e: &Estimate) -> String {
    match (e.low, e.high) {
        (Some(l), Some(h)) => format!("{} … {}", sig(l, 4), sig(h, 4)),
        _ => "—".into(),
    }
}

fn row(name: &str, direction: &str, unit: &str, e: &Estimate) -> Markup {
    html! {
        tr {
            td { (name) } td { (direction) }
            td.num { (sig(e.value, 5)) } td.num { (interval(e)) } td { (unit) }
            td { @if e.excited { "yes" } @else { "no (interval too wide)" } }
        }
    }
}

fn side_rows(dir: &str, s: &SideEstimate) -> Markup {
    html! {
        (row("F_v", dir, "N m s/rad", &s.viscous_nm_s_per_rad))
        (row("F_c", dir, "N m", &s.coulomb_nm))
        (row("F_s", dir, "N m", &s.static_nm))
        (row("B", dir, "s/rad", &s.stribeck_s_per_rad))
    }
}

fn parameter_table(a: &AxisIdentification) -> Markup {
    html! {
        div.wide { table {
            tr { th { "parameter" } th { "direction" } th { "estimate" } th { "interval" }
                 th { "unit" } th { "excited" } }
            (row("inertia (effective)", "—", "kg m^2", &a.inertia_kg_m2))
            (side_rows("positive", &a.positive))
            (side_rows("negative", &a.negative))
            @if let Some(s0) = &a.sigma0_nm_per_rad { (row("sigma_0", "—", "N m/rad", s0)) }
            @if let Some(s1) = &a.sigma1_nm_s_per_rad { (row("sigma_1", "—", "N m s/rad", s1)) }
        } }
    }
}

/// Writes the figures and `dir/report.html` of an identification; returns the
/// figures. `logs` names the logs in the order of `id.fit`'s log indices.
///
/// # Errors
/// [`ReportError`] if a figure or the page cannot be written.
pub fn write_identify_report(
    dir: &Path,
    id: &Identification,
    logs: &[String],
) -> Result<Vec<Figure>, ReportError> {
    let mut sections = Vec::new();
    let mut all = Vec::new();
    for a in &id.axes {
        let ax = if a.axis == AXIS_NAMES[0] {
            &id.plant.azimuth
        } else {
            &id.plant.elevation
        };
        let mut figs = vec![stribeck_figure(
            dir,
            a,
            [ax.friction.positive, ax.friction.negative],
        )?];
        for (i, f) in id.fit.iter().enumerate().filter(|(_, f)| f.axis == a.axis) {
            figs.extend(trace_figures(dir, i, f)?);
        }
        let markup = figs
            .iter()
            .map(|f| figure(dir, "", f, &f.title))
            .collect::<Result<Vec<_>, ReportError>>()?;
        sections.push((a, markup));
        all.extend(figs);
    }
    let model = match id.model {
        Model::Static => "static (Stribeck, eq. 3)",
        Model::Lugre => "LuGre (eq. 16)",
    };
    let body = html! {
        h1 { "Identification" }
        p { "Model " (model) "; " (num(100.0 * id.confidence)) " % confidence intervals; logs: "
            @for (i, l) in logs.iter().enumerate() { @if i > 0 { ", " } code { (l) } } ". "
            "The identified values are in " a href="plant.toml" { "plant.toml" }
            " (paste it into a scenario) and, with their intervals, in "
            a href="identify.json" { "identify.json" } "." }
        h2 { "Fit quality" }
        div.wide { table {
            tr { th { "log" } th { "axis" } th { "samples" } th { "rate NRMSE" } th { "angle NRMSE" } }
            @for f in &id.fit {
                tr { td { code { (f.log) } } td { (f.axis) } td.num { (f.samples) }
                     td.num { (sig(f.rate_nrmse, 3)) } td.num { (sig(f.angle_nrmse, 3)) } }
            }
        } }
        p { "NRMSE: root mean square of re-simulated minus measured over the measured range \
             (0 is perfect)." }
        @for (a, figs) in &sections {
            h2 { (a.axis) }
            p { "Effective inertia at the logged elevation " (sig(a.at_elevation_rad, 4))
                " rad; rate noise " (sig(a.rate_noise_rad_s, 3)) " rad/s; "
                (a.sliding_windows) " sliding windows, " (a.breakaways.len()) " breakaways." }
            (parameter_table(a))
            @for f in figs { (f) }
        }
    };
    write(&dir.join("report.html"), &page("azel identify", body))?;
    Ok(all)
}
