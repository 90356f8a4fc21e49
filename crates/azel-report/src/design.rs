//! What `azel design` shows: the gains with their formulas and inputs, every
//! loop's analysis (continuous and sampled, from `azel_design::report`) as text
//! ([`render_text`]), the Bode plot of each loop ([`write_bode_plots`]) and the
//! Fig. 6 phase-margin maps ([`fig6_maps`], also drawn on the scenario pages;
//! computed by [`fig6_heat_maps`] and drawn by [`write_fig6_maps`]).
//!
//! # The text
//!
//! Values in engineering notation with SI units ([`crate::units::eng`]): `41 kg m^2`,
//! `1 mrad`, `346.8 V/rad`; dimensionless values without a unit. Only the
//! gains of the inertial law in use are listed unless [`DesignView::all`] is
//! set. The loop tables separate their columns with ` | `. A sensitivity peak
//! found at an edge of the frequency grid is not a peak (the true supremum lies
//! beyond the grid, `|S| -> 1` there): it is reported as "no peak inside the
//! grid". A design point with no stable `K_i` at its `K_p` has `K_i,max`
//! "none" (not `inf`).
//!
//! # The plots
//!
//! Bode: magnitude over phase, continuous and sampled. The phase is unwrapped
//! and placed on the branch of the loop's type: with `n` integrators (poles at
//! the origin, counted from the open-loop denominator less its numerator's
//! zeros at the origin) the low-frequency phase is `-90 n` deg (180 deg less
//! for a negative DC gain), so the `-180 deg` line is the one the margins are
//! measured against. The gain margin is drawn as a segment from `|L|` to 0 dB at
//! the phase crossover, the phase margin as a segment from -180 deg to the phase
//! at the gain crossover, with the values the text reports.

use std::fmt::Write as _;
use std::path::Path;

use azel_design::design::GainProvenance;
use azel_design::loops::SampledOuterLoop;
use azel_design::map::{GainRange, MapSpec, phase_margin_map, sampled_phase_margin_map};
use azel_design::paper::{GyroLoop, SampledGyroLoop};
use azel_design::report::{
    self, AxisReport, LoopAnalysis, LoopFigures, PlatformReport, RegionCheck,
};
use azel_plant::sensors::GyroParams;
use serde::Serialize;

use crate::ReportError;
use crate::plot::{HeatMap, LineChart, Mark, Series, palette, render_panels};
use crate::units::{eng, named, sig};

/// The simulator's measured limit cycle of one axis (position mode), shown
/// beside the prediction (11).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulatedCycle {
    /// `azimuth` or `elevation`.
    pub axis: String,
    /// Peak amplitude of the error over the window, mrad (`None`: no cycle).
    pub amplitude_mrad: Option<f64>,
    /// Period, s (`None`: no cycle).
    pub period_s: Option<f64>,
    /// The window it was measured over (the last seconds of the run), s.
    pub window_s: f64,
}

/// Everything the design text shows (plain data, borrowed).
#[derive(Debug, Clone, Copy)]
pub struct DesignView<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// `paper` or `explicit`.
    pub design: &'a str,
    /// `cascade` or `friction_compensation`.
    pub inertial_law: &'a str,
    /// `position` or `inertial`.
    pub mode: &'a str,
    /// One record per designed gain (empty for explicit gains).
    pub provenance: &'a [GainProvenance],
    /// The loop analysis of the gains as configured.
    pub report: &'a PlatformReport,
    /// Measured by simulation (position mode), per axis.
    pub simulated: &'a [SimulatedCycle],
    /// Files written by `--plot`.
    pub plots: &'a [String],
    /// List the gains of both inertial laws, not only the one in use.
    pub all: bool,
}

/// A loop's name for a reader (titles of plots): `cascade_as_built` is "outer
/// loop, cascade as built".
pub fn loop_title(name: &str) -> &str {
    match name {
        "position_pd" => "position PD (5)",
        "position_fine_pid" => "fine position PID",
        "inner_rate_pi" => "inner rate PI (12)-(13)",
        "outer_eq14_model" => "outer loop on the (14) model",
        "cascade_as_built" => "outer loop, cascade as built",
        "friction_comp" => "friction-compensation loop",
        other => other,
    }
}

/// Whether a provenance record belongs to the inertial law in use.
pub(crate) fn in_use(gain: &str, law: &str) -> bool {
    let cascade = gain.starts_with("cascade.") || gain.starts_with("checks.inner_");
    let friction = gain.starts_with("friction_comp.");
    match law {
        "cascade" => !friction,
        "friction_compensation" => !cascade,
        _ => true,
    }
}

/// `M_s` as a reader should see it: a peak at a grid edge is no peak.
fn sensitivity(f: &LoopFigures, grid: (f64, f64)) -> String {
    let at_edge = |w: f64| (w / grid.0 - 1.0).abs() < 1e-3 || (w / grid.1 - 1.0).abs() < 1e-3;
    if at_edge(f.sensitivity_peak_rad_s) {
        format!(
            "no peak inside the grid (max |S| = {} at its edge)",
            sig(f.sensitivity_peak, 4)
        )
    } else {
        format!(
            "{} at {}",
            sig(f.sensitivity_peak, 4),
            eng(f.sensitivity_peak_rad_s, "rad/s")
        )
    }
}

fn gain_margin(f: &LoopFigures) -> String {
    match (f.gain_margin, f.gain_margin_db(), f.phase_crossover_rad_s) {
        (Some(g), Some(db), Some(w)) => {
            format!("{} ({db:+.1} dB) at {}", sig(g, 4), eng(w, "rad/s"))
        }
        _ => "infinite (no -180 deg crossing)".into(),
    }
}

fn phase_margin(f: &LoopFigures) -> String {
    match (f.phase_margin_deg, f.gain_crossover_rad_s) {
        (Some(p), Some(w)) => format!("{p:.1} deg at {}", eng(w, "rad/s")),
        _ => "none (|L| never crosses 1)".into(),
    }
}

fn stable(b: bool) -> &'static str {
    if b { "yes" } else { "NO (UNSTABLE)" }
}

/// A table with columns separated by ` | ` and padded to their widest cell.
fn table(out: &mut String, indent: &str, rows: &[[String; 3]]) {
    let w0 = rows.iter().map(|r| r[0].chars().count()).max().unwrap_or(0);
    let w1 = rows.iter().map(|r| r[1].chars().count()).max().unwrap_or(0);
    for r in rows {
        let line = format!("{indent}{:w0$} | {:w1$} | {}", r[0], r[1], r[2]);
        let _ = writeln!(out, "{}", line.trim_end());
    }
}

/// `K_i,max` of a region check: `none` when no `K_i > 0` is stable.
fn ki_max(r: &RegionCheck) -> String {
    r.ki_max.map_or_else(
        || "none (no K_i > 0 is stable at this K_p)".into(),
        |m| sig(m, 5),
    )
}

fn render_loop(out: &mut String, l: &LoopAnalysis, ts: f64) {
    let (c, d) = (&l.continuous, &l.sampled);
    let _ = writeln!(out, "  {}: {}", l.name, l.model);
    let cg = report::continuous_grid();
    let cgrid = (cg.omega_min_rad_s(), cg.omega_max_rad_s());
    let sgrid = report::sampled_grid(ts).map_or((f64::NAN, f64::NAN), |g| {
        (g.omega_min_rad_s(), g.omega_max_rad_s())
    });
    let rows = [
        [
            String::new(),
            "continuous".into(),
            format!("sampled at {}", eng(1.0 / ts, "Hz")),
        ],
        ["gain margin".into(), gain_margin(c), gain_margin(d)],
        ["phase margin".into(), phase_margin(c), phase_margin(d)],
        [
            "delay margin".into(),
            c.delay_margin_s
                .map_or_else(|| "infinite".into(), |v| eng(v, "s")),
            d.delay_margin_s
                .map_or_else(|| "infinite".into(), |v| eng(v, "s")),
        ],
        [
            "bandwidth (-3 dB)".into(),
            c.bandwidth_rad_s
                .map_or_else(|| "none".into(), |v| eng(v, "rad/s")),
            d.bandwidth_rad_s
                .map_or_else(|| "none".into(), |v| eng(v, "rad/s")),
        ],
        [
            "sensitivity peak M_s".into(),
            sensitivity(c, cgrid),
            sensitivity(d, sgrid),
        ],
        [
            "closed loop stable".into(),
            stable(c.stable).into(),
            format!(
                "{} (max |z| = {})",
                stable(d.stable),
                sig(l.sampled_pole_radius, 6)
            ),
        ],
        [
            "phase margin lost".into(),
            String::new(),
            l.phase_margin_loss_deg
                .map_or_else(String::new, |x| format!("{x:.1} deg by sampling")),
        ],
    ];
    table(out, "    ", &rows);
    let poles: Vec<String> = l
        .closed_loop_poles
        .iter()
        .filter(|p| p[1] >= 0.0)
        .map(|p| {
            if p[1] == 0.0 {
                sig(p[0], 5)
            } else {
                format!("{} ± {}j", sig(p[0], 5), sig(p[1], 5))
            }
        })
        .collect();
    let _ = writeln!(out, "    closed-loop poles (1/s): {}", poles.join(", "));
    for (what, r) in [("continuous", l.region), ("sampled", l.region_sampled)] {
        if let Some(r) = r {
            let verdict = if r.inside {
                format!(
                    "inside (margin {:.1} % of K_i,max)",
                    100.0 * (1.0 - r.ki_ratio)
                )
            } else {
                "!!! OUTSIDE THE STABLE REGION !!!".into()
            };
            let ratio = if r.ki_max.is_some() {
                format!("K_i/K_i,max = {}", sig(r.ki_ratio, 4))
            } else {
                "K_i/K_i,max undefined".into()
            };
            let _ = writeln!(
                out,
                "    design point ({what}): K_p = {}, K_i = {}, K_i,max = {} [{}]: {ratio}, {verdict}",
                sig(r.kp, 5),
                sig(r.ki, 5),
                ki_max(&r),
                r.method,
            );
        }
    }
    for n in &l.notes {
        let _ = writeln!(out, "    note: {n}");
    }
}

fn render_gain(out: &mut String, p: &GainProvenance) {
    if p.unit.trim() == "-" {
        // A record of a choice, not of a number.
        let _ = writeln!(out, "  {}: {}", p.gain, p.formula);
    } else {
        let _ = writeln!(out, "  {} = {}", p.gain, eng(p.value, p.unit));
        let _ = writeln!(out, "      {}", p.formula);
    }
    if !p.inputs.is_empty() {
        let ins: Vec<String> = p.inputs.iter().map(|i| named((i.name, i.value))).collect();
        let _ = writeln!(out, "      inputs: {}", ins.join(", "));
    }
    if let Some(n) = &p.note {
        let _ = writeln!(out, "      note: {n}");
    }
}

fn render_axis(out: &mut String, v: &DesignView, a: &AxisReport) {
    let _ = writeln!(out, "\n=== {} ===", a.axis);
    let _ = writeln!(
        out,
        "plant (6), worst case (J_max, F_v,min): K = {}, a = {}; rate plant K = {}, tau = {}",
        eng(a.position_plant.k, "rad/(V s^2)"),
        eng(a.position_plant.a, "1/s"),
        eng(a.velocity_plant.k, "rad/(V s)"),
        eng(a.velocity_plant.tau_s, "s"),
    );
    let prov: Vec<&GainProvenance> = v.provenance.iter().filter(|p| p.axis == a.axis).collect();
    if prov.is_empty() {
        let _ = writeln!(out, "gains: explicit ([control.gains]), no formula");
    } else {
        let _ = writeln!(out, "gains (design = paper):");
        let (shown, hidden): (Vec<&GainProvenance>, Vec<&GainProvenance>) = prov
            .into_iter()
            .partition(|p| v.all || in_use(p.gain, v.inertial_law));
        for p in shown {
            render_gain(out, p);
        }
        if !hidden.is_empty() {
            let _ = writeln!(
                out,
                "  ({} gains of the other inertial law, not in use, left out: --all lists them)",
                hidden.len()
            );
        }
    }
    let _ = writeln!(out, "loops:");
    for l in &a.loops {
        render_loop(out, l, v.report.sample_time_s);
    }
    let _ = writeln!(
        out,
        "hunting limit cycle (11) with the (1 + M) slip overshoot, fine gains:"
    );
    if a.hunting.is_empty() {
        let _ = writeln!(out, "  none predicted (F_s <= F_c in both directions)");
    }
    for h in &a.hunting {
        let _ = writeln!(
            out,
            "  {:8} F_s = {}, F_c = {}, zeta = {}, M = {}: predicted amplitude {}, period {} (11); refined period {} (stick {} + slip {} per half{})",
            h.direction,
            eng(h.f_s_nm, "N m"),
            eng(h.f_c_nm, "N m"),
            sig(h.slip_damping, 4),
            sig(h.estimate.overshoot, 4),
            eng(h.estimate.amplitude_rad, "rad"),
            eng(h.estimate.period_s, "s"),
            eng(h.refined.period_s, "s"),
            eng(h.refined.stick_s, "s"),
            eng(h.refined.slip_s, "s"),
            if h.refined.underdamped {
                ""
            } else {
                "; zeta >= 1: no re-stick at a velocity zero, neither estimate reliable"
            }
        );
    }
    if let Some(m) = v.simulated.iter().find(|m| m.axis == a.axis) {
        let _ = writeln!(
            out,
            "  simulated (last {} of the run): amplitude {}, period {}",
            eng(m.window_s, "s"),
            m.amplitude_mrad
                .map_or_else(|| "none".into(), |x| eng(1e-3 * x, "rad")),
            m.period_s
                .map_or_else(|| "none (no cycle)".into(), |x| eng(x, "s")),
        );
    }
}

/// The text `azel design` prints.
///
/// ```
/// use azel_design::design::{paper_design, DesignTargets, InertialChoice};
/// use azel_design::report::platform_report;
/// use azel_design::tf::Timing;
/// use azel_plant::{sensors::GyroParams, FrictionModel, PlatformParams};
/// use azel_report::design::{render_text, DesignView};
///
/// let plant = PlatformParams::paper(FrictionModel::Static);
/// let gyro = GyroParams::default();
/// let timing = Timing::new(1e-3, 1e-4)?;
/// let d = paper_design(&plant, &gyro, &DesignTargets::default(), timing)?;
/// let config = d.platform_config(InertialChoice::Cascade);
/// let report = platform_report(&plant, &gyro, &config, timing)?;
/// let view = DesignView {
///     scenario: "paper", design: "paper", inertial_law: "cascade", mode: "inertial",
///     provenance: &d.provenance, report: &report, simulated: &[], plots: &[], all: false,
/// };
/// let text = render_text(&view);
/// assert!(text.contains("inputs: R = 108, K_tau = 1.335 N m/V, J_max = 41 kg m^2"));
/// assert!(text.contains("position.e_lim_rad = 3.12 mrad"));
/// assert!(!text.contains("friction_comp.kp_v_s_per_rad"), "not the law in use");
/// assert!(text.contains("command applied 100 µs after the sample"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn render_text(v: &DesignView) -> String {
    let ts = v.report.sample_time_s;
    let mut out = format!(
        "{}: design = {}, mode = {}, inertial law = {}, controller at {} (T = {}; sampled models: exact ZOH with the command applied {} after the sample, forward-Euler PIs)\n",
        v.scenario,
        v.design,
        v.mode,
        v.inertial_law,
        eng(1.0 / ts, "Hz"),
        eng(ts, "s"),
        eng(v.report.computation_delay_s, "s"),
    );
    for a in &v.report.axes {
        render_axis(&mut out, v, a);
    }
    let outside = v.report.outside_points();
    if outside.is_empty() {
        out.push_str("\nevery design point is inside its stable region\n");
    } else {
        out.push_str("\n!!! DESIGN POINTS OUTSIDE THE STABLE REGION !!!\n");
        for (axis, loop_name, check) in outside {
            let ratio = if check.ki_max.is_some() {
                format!("K_i/K_i,max = {}", sig(check.ki_ratio, 4))
            } else {
                "no stable K_i at this K_p".into()
            };
            let _ = writeln!(out, "!!! {axis} {loop_name}: {ratio} [{}]", check.method);
        }
    }
    for p in v.plots {
        let _ = writeln!(out, "wrote {p}");
    }
    out
}

// ---------------------------------------------------------------- plots

/// Fig. 6 map settings (`azel design --map-kp/--map-ki/--map-points`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapOptions {
    /// `K_p` range `(min, max)`; `None`: the stable range of (14).
    pub kp: Option<(f64, f64)>,
    /// `K_i` range; `None`: up to 1.1 times the largest `K_i,max` over the `K_p` range.
    pub ki: Option<(f64, f64)>,
    /// Points per axis (at least 2).
    pub points: usize,
}

impl Default for MapOptions {
    /// The `azel design --plot` default: 200 points per axis, automatic ranges.
    fn default() -> Self {
        MapOptions {
            kp: None,
            ki: None,
            points: 200,
        }
    }
}

/// The low-frequency phase of a loop, deg: `-90` per integrator, `-180` more
/// for a negative DC gain (see the module doc).
fn low_frequency_phase_deg(num_desc: &[f64], den_desc: &[f64]) -> Option<f64> {
    let zeros_at_origin = |p: &[f64]| p.iter().rev().take_while(|c| **c == 0.0).count();
    let (nz, dz) = (zeros_at_origin(num_desc), zeros_at_origin(den_desc));
    let n0 = *num_desc.iter().rev().find(|c| **c != 0.0)?;
    let d0 = *den_desc.iter().rev().find(|c| **c != 0.0)?;
    let sign = if n0 / d0 < 0.0 { -180.0 } else { 0.0 };
    Some(-90.0 * (dz as f64 - nz as f64) + sign)
}

/// The phase of a Bode curve moved by whole turns so its first point sits on
/// the branch of `phase0` (the loop's low-frequency phase).
fn on_branch(bode: &[[f64; 3]], phase0: Option<f64>) -> Vec<[f64; 3]> {
    let shift = match (phase0, bode.first()) {
        (Some(p0), Some(first)) => 360.0 * ((p0 - first[2]) / 360.0).round(),
        _ => 0.0,
    };
    bode.iter().map(|r| [r[0], r[1], r[2] + shift]).collect()
}

/// Magnitude and phase charts of one loop, continuous and sampled, with the
/// margins marked.
pub fn bode_charts(axis: &str, l: &LoopAnalysis, ts: f64) -> (LineChart, LineChart) {
    let phase0 = low_frequency_phase_deg(&l.num_desc, &l.den_desc);
    let title = format!("{axis} {}", loop_title(l.name));
    let mut m = LineChart::new(
        format!("{title}: open-loop magnitude |L(jw)|"),
        "frequency (rad/s)",
        "magnitude (dB)",
    );
    let mut p = LineChart::new(
        format!("{title}: open-loop phase arg L(jw), unwrapped"),
        "frequency (rad/s)",
        "phase (deg)",
    );
    m.log_x = true;
    p.log_x = true;
    let rate = eng(1.0 / ts, "Hz");
    for (k, (name, bode, f)) in [
        ("continuous".to_string(), &l.bode_continuous, &l.continuous),
        (format!("sampled {rate}"), &l.bode_sampled, &l.sampled),
    ]
    .into_iter()
    .enumerate()
    {
        if bode.is_empty() {
            continue;
        }
        let b = on_branch(bode, phase0);
        let colour = palette(k);
        let mut sm = Series::new(name.clone(), b.iter().map(|r| (r[0], r[1])).collect());
        sm.color = Some(colour);
        m.series.push(sm);
        let mut sp = Series::new(name.clone(), b.iter().map(|r| (r[0], r[2])).collect());
        sp.color = Some(colour);
        p.series.push(sp);
        let dark = plotters::style::RGBColor(colour.0 / 2, colour.1 / 2, colour.2 / 2);
        if let (Some(db), Some(w)) = (f.gain_margin_db(), f.phase_crossover_rad_s) {
            let mut s = Series::new(
                format!("{name}: gain margin {db:+.1} dB at {}", eng(w, "rad/s")),
                vec![(w, -db), (w, 0.0)],
            );
            s.color = Some(dark);
            s.width = 4;
            m.series.push(s);
        }
        if let (Some(pm), Some(w)) = (f.phase_margin_deg, f.gain_crossover_rad_s) {
            let mut s = Series::new(
                format!("{name}: phase margin {pm:.1} deg at {}", eng(w, "rad/s")),
                vec![(w, -180.0), (w, -180.0 + pm)],
            );
            s.color = Some(dark);
            s.width = 4;
            p.series.push(s);
        }
    }
    m.hline("0 dB", 0.0);
    p.hline("-180 deg", -180.0);
    (m, p)
}

/// Writes `dir/bode-AXIS-LOOP.EXT` for every loop of `rep`; returns the paths.
///
/// # Errors
/// [`ReportError::Io`] if `dir` cannot be created, [`ReportError::Plot`] if a
/// plot cannot be drawn.
pub fn write_bode_plots(
    rep: &PlatformReport,
    dir: &Path,
    ext: &str,
) -> Result<Vec<String>, ReportError> {
    std::fs::create_dir_all(dir).map_err(ReportError::io(dir, "cannot create the plot folder"))?;
    let mut written = Vec::new();
    for a in &rep.axes {
        for l in &a.loops {
            let (m, p) = bode_charts(a.axis, l, rep.sample_time_s);
            let path = dir.join(format!("bode-{}-{}.{ext}", a.axis, l.name));
            render_panels(&path, (900, 470), &[&m, &p])?;
            written.push(path.display().to_string());
        }
    }
    Ok(written)
}

/// One Fig. 6 map file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fig6Map {
    /// The axis it belongs to.
    pub axis: String,
    /// Where it was written.
    pub path: String,
    /// Whether it is the map of the sampled loop (numeric boundary) rather than (14).
    pub sampled: bool,
}

/// A Fig. 6 map computed and laid out, not yet drawn ([`fig6_heat_maps`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Fig6HeatMap {
    /// The axis it belongs to.
    pub axis: String,
    /// Whether it is the map of the sampled loop (numeric boundary) rather than (14).
    pub sampled: bool,
    /// The map as drawn.
    pub map: HeatMap,
}

impl Fig6HeatMap {
    /// Its file name: `fig6-map-AXIS.EXT` or `fig6-map-sampled-AXIS.EXT`.
    pub fn file_name(&self, ext: &str) -> String {
        let sampled = if self.sampled { "sampled-" } else { "" };
        format!("fig6-map-{sampled}{}.{ext}", self.axis)
    }
}

/// The Fig. 6 phase-margin map of each axis, on the loop that (14) models
/// (`outer_eq14_model` for the cascade, `friction_comp` for the single loop), as
/// `dir/fig6-map-AXIS.EXT`, and the same map for the loop sampled at the
/// controller rate with its numeric boundary as `dir/fig6-map-sampled-AXIS.EXT`
/// (for an axis with a structural mode or filters, the gyro-rate loop as the
/// controller runs it, [`AxisReport::gyro_loop_as_run`]);
/// returns each map written. `azel design --plot` and the scenario pages both
/// draw it here: [`fig6_heat_maps`], then [`write_fig6_maps`].
///
/// # Errors
/// [`ReportError::Map`] for a loop with no stable gain or a range outside the
/// stable region, [`ReportError::Plot`] if a map cannot be drawn.
pub fn fig6_maps(
    rep: &PlatformReport,
    gyro: &GyroParams,
    dir: &Path,
    ext: &str,
    opts: &MapOptions,
) -> Result<Vec<Fig6Map>, ReportError> {
    write_fig6_maps(&fig6_heat_maps(rep, gyro, opts)?, dir, ext)
}

/// The maps [`fig6_maps`] draws, computed (the costly part: the sampled map
/// tests the stability of every gain pair) but not drawn, in axis order, each
/// axis's (14) map before its sampled one. They depend on the analysis alone,
/// so `azel run` computes them while the simulation runs.
///
/// # Errors
/// [`ReportError::Map`] for a loop with no stable gain or a range outside the
/// stable region (the first axis's in order).
pub fn fig6_heat_maps(
    rep: &PlatformReport,
    gyro: &GyroParams,
    opts: &MapOptions,
) -> Result<Vec<Fig6HeatMap>, ReportError> {
    let one = |a: &AxisReport| -> Result<Option<[Fig6HeatMap; 2]>, ReportError> {
        let Some(l) = a
            .loops
            .iter()
            .find(|l| l.name == "outer_eq14_model" || l.name == "friction_comp")
        else {
            return Ok(None);
        };
        let map_err = |reason: String| ReportError::Map {
            axis: a.axis.to_string(),
            loop_name: l.name.to_string(),
            reason,
        };
        let g = eq14_loop_of(a, l, gyro).map_err(|e| map_err(e.to_string()))?;
        let timing = azel_design::tf::Timing::new(rep.sample_time_s, rep.computation_delay_s)
            .and_then(|t| t.with_current_loop(a.current_loop_bandwidth_hz))
            .map_err(|e| map_err(e.to_string()))?;
        // The sampled map on the loop as run where the axis has a mode or filters;
        // its design point checked against that loop (the cascade as built's
        // region for the cascade, the friction compensation's own otherwise).
        let as_run = a.gyro_loop_as_run.as_ref().map(|m| {
            let region = if l.name == "outer_eq14_model" {
                a.loops
                    .iter()
                    .find(|c| c.name == "cascade_as_built")
                    .and_then(|c| c.region_sampled)
            } else {
                l.region_sampled
            };
            (m, region)
        });
        let [continuous, sampled] = map_pair(&g, l, a.axis, opts, timing, as_run)?;
        let axis = a.axis.to_string();
        Ok(Some([
            Fig6HeatMap {
                axis: axis.clone(),
                sampled: false,
                map: continuous,
            },
            Fig6HeatMap {
                axis,
                sampled: true,
                map: sampled,
            },
        ]))
    };
    // The axes' maps (the sampled one's per-pair stability test dominates) on
    // two threads; results in axis order, the first failure reported.
    let one = &one;
    let per_axis: Vec<_> = std::thread::scope(|sc| {
        let handles: Vec<_> = rep.axes.iter().map(|a| sc.spawn(move || one(a))).collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    });
    let mut maps = Vec::new();
    for pair in per_axis {
        maps.extend(pair?.into_iter().flatten());
    }
    Ok(maps)
}

/// Draws `maps` as `dir/NAME.EXT` ([`Fig6HeatMap::file_name`]; `ext` `svg` or
/// `png`), in order; returns each map written.
///
/// # Errors
/// [`ReportError::Plot`] if a map cannot be drawn or written.
pub fn write_fig6_maps(
    maps: &[Fig6HeatMap],
    dir: &Path,
    ext: &str,
) -> Result<Vec<Fig6Map>, ReportError> {
    let mut written = Vec::with_capacity(maps.len());
    for m in maps {
        let path = dir.join(m.file_name(ext));
        m.map.render(&path)?;
        written.push(Fig6Map {
            axis: m.axis.clone(),
            path: path.display().to_string(),
            sampled: m.sampled,
        });
    }
    Ok(written)
}

/// A Fig. 6 map and its SVG document, drawn in memory ([`render_fig6_svgs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Fig6Svg {
    /// The map.
    pub map: Fig6HeatMap,
    /// Its SVG document, as [`write_fig6_maps`] would write it.
    pub svg: String,
}

/// Draws each map's SVG document in memory: `azel run` draws them while the
/// simulation runs and writes them ([`write_fig6_svgs`]) once it succeeded.
///
/// # Errors
/// [`ReportError::Plot`] if a map cannot be drawn (naming its file name).
pub fn render_fig6_svgs(maps: Vec<Fig6HeatMap>) -> Result<Vec<Fig6Svg>, ReportError> {
    maps.into_iter()
        .map(|m| {
            let svg = m.map.render_svg(Path::new(&m.file_name("svg")))?;
            Ok(Fig6Svg { map: m, svg })
        })
        .collect()
}

/// Writes maps drawn by [`render_fig6_svgs`] as `dir/fig6-map-*.svg`
/// (the files [`write_fig6_maps`] writes).
///
/// # Errors
/// [`ReportError::Io`] if a file cannot be written.
pub fn write_fig6_svgs(maps: &[Fig6Svg], dir: &Path) -> Result<Vec<Fig6Map>, ReportError> {
    maps.iter()
        .map(|m| {
            let path = dir.join(m.map.file_name("svg"));
            std::fs::write(&path, &m.svg).map_err(ReportError::io(&path, "cannot write"))?;
            Ok(Fig6Map {
                axis: m.map.axis.clone(),
                path: path.display().to_string(),
                sampled: m.map.sampled,
            })
        })
        .collect()
}

/// The (14) loop behind `l` (`outer_eq14_model` or `friction_comp`) of axis `a`.
fn eq14_loop_of(
    a: &AxisReport,
    l: &LoopAnalysis,
    gyro: &GyroParams,
) -> Result<GyroLoop, azel_design::DesignError> {
    let (wg, dg) = (gyro.natural_frequency_rad_s(), gyro.damping);
    if l.name == "friction_comp" {
        GyroLoop::new(a.position_plant.k, a.position_plant.a, wg, dg)
    } else {
        let wb = a
            .loops
            .iter()
            .find(|l| l.name == "inner_rate_pi")
            .and_then(|l| l.continuous.bandwidth_rad_s)
            .unwrap_or(f64::NAN);
        GyroLoop::new(wb, wb, wg, dg)
    }
}

/// Axis labels of a map of loop `name`: the outer loop's PI maps a rate error
/// to a rate reference (`K_p` dimensionless), the friction compensation's to volts.
fn gain_labels(name: &str) -> (&'static str, &'static str) {
    if name == "friction_comp" {
        ("K_p (V s/rad)", "K_i (V/rad)")
    } else {
        (
            "K_p (dimensionless: rad/s of reference per rad/s of error)",
            "K_i (1/s)",
        )
    }
}

/// Fig. 6 of the (14) loop `g`, and the same loop sampled with `timing` (ZOH
/// with the computation delay, forward-Euler PI) or, given `as_run` (an axis
/// with a mode or filters), the gyro-rate loop as the controller runs it with
/// its design point's check, with the numeric boundary beside (14).
fn map_pair(
    g: &GyroLoop,
    l: &LoopAnalysis,
    axis: &str,
    opts: &MapOptions,
    timing: azel_design::tf::Timing,
    as_run: Option<(&SampledOuterLoop, Option<RegionCheck>)>,
) -> Result<[HeatMap; 2], ReportError> {
    let ts = timing.sample_time_s;
    let map_err = |reason: String| ReportError::Map {
        axis: axis.to_string(),
        loop_name: l.name.to_string(),
        reason,
    };
    let n = opts.points.max(2);
    let (_, kp_hi) = g.kp_range();
    if kp_hi.is_nan() || kp_hi <= 0.0 {
        return Err(map_err(format!(
            "no K_p > 0 is stable on the (14) model (K_p < {kp_hi}): the loop is unstable for every gain"
        )));
    }
    let (kp0, kp1) = opts.kp.unwrap_or((kp_hi / n as f64, 0.999 * kp_hi));
    let ki_top = (0..=50)
        .filter_map(|k| g.ki_max(kp0 + (kp1 - kp0) * f64::from(k) / 50.0))
        .fold(0.0f64, f64::max);
    let (ki0, ki1) = opts
        .ki
        .unwrap_or((1.1 * ki_top / n as f64, 1.1 * ki_top.max(f64::MIN_POSITIVE)));
    let spec = MapSpec::new(
        GainRange {
            min: kp0,
            max: kp1,
            count: n,
        },
        GainRange {
            min: ki0,
            max: ki1,
            count: n,
        },
    )
    .map_err(|e| map_err(e.to_string()))?;
    let map = phase_margin_map(g, &spec).map_err(|e| map_err(format!("map grid: {e}")))?;
    if !map.stable.iter().any(|&s| s) {
        return Err(map_err(format!(
            "every (K_p, K_i) of the map grid K_p {kp0}..{kp1}, K_i {ki0}..{ki1} is unstable: choose ranges inside (14)"
        )));
    }
    let boundary: Vec<(f64, f64)> = map
        .boundary
        .iter()
        .map(|b| (b.kp, b.ki_max.unwrap_or(f64::NAN)))
        .collect();
    let mut b14 = Series::new("boundary (14) K_i,max(K_p)", boundary);
    b14.color = Some(plotters::style::WHITE);
    let mark = |r: Option<RegionCheck>| {
        r.map(|r| Mark {
            label: format!("design point (K_i/K_i,max = {})", sig(r.ki_ratio, 3)),
            x: r.kp,
            y: r.ki,
        })
    };
    let (x_label, y_label) = gain_labels(l.name);
    let heat = |title: String,
                m: azel_design::map::PhaseMap,
                curves: Vec<Series>,
                marks: Vec<Mark>| HeatMap {
        title,
        x_label: x_label.into(),
        y_label: y_label.into(),
        value_label: "phase margin (deg)".into(),
        nan_label: "unstable".into(),
        values: m
            .phase_margin_deg
            .iter()
            .map(|&v| if v.is_infinite() { 90.0 } else { v })
            .collect(),
        x: m.kp,
        y: m.ki,
        range: Some((0.0, 90.0)),
        curves,
        marks,
        size: (900, 720),
    };
    let what = loop_title(l.name);
    let continuous = heat(
        format!("Fig. 6: phase margin of the {axis} {what}"),
        map,
        vec![b14.clone()],
        mark(l.region).into_iter().collect(),
    );
    // The sampled loop: numeric boundary (closed-loop poles) beside (14).
    let (smap, sampled_what, sampled_region) = match as_run {
        None => {
            let sg = SampledGyroLoop::new(g, timing).map_err(|e| map_err(e.to_string()))?;
            let m = sampled_phase_margin_map(&sg, &spec)
                .map_err(|e| map_err(format!("sampled map: {e}")))?;
            (m, what.to_string(), l.region_sampled)
        }
        Some((m, region)) => {
            let what = if l.name == "outer_eq14_model" {
                "outer loop as run"
            } else {
                "friction-compensation loop as run"
            };
            let dynamics = m.dynamics_text();
            let m = sampled_phase_margin_map(m, &spec)
                .map_err(|e| map_err(format!("sampled map: {e}")))?;
            (m, format!("{what} ({dynamics})"), region)
        }
    };
    // The sampled map's boundary is `sg.ki_max` at each of its `K_p` (computed once).
    let sb: Vec<(f64, f64)> = smap
        .boundary
        .iter()
        .map(|b| (b.kp, b.ki_max.unwrap_or(f64::NAN)))
        .collect();
    let mut sb = Series::new(
        format!("sampled boundary ({:.0} Hz, numeric)", 1.0 / ts),
        sb,
    );
    sb.color = Some(plotters::style::RGBColor(255, 140, 0));
    let sampled = heat(
        format!(
            "Fig. 6 sampled at {}: the {axis} {sampled_what}",
            eng(1.0 / ts, "Hz")
        ),
        smap,
        vec![b14, sb],
        mark(sampled_region).into_iter().collect(),
    );
    Ok([continuous, sampled])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_low_frequency_phase_counts_integrators() {
        // K/(s(s+a)): type 1.
        assert_eq!(
            low_frequency_phase_deg(&[2.0], &[1.0, 3.0, 0.0]),
            Some(-90.0)
        );
        // (K_d s^2 + K_p s + K_i) K/(s^2 (s+a)): type 2.
        assert_eq!(
            low_frequency_phase_deg(&[1.0, 2.0, 3.0], &[1.0, 1.0, 0.0, 0.0]),
            Some(-180.0)
        );
        // A zero at the origin cancels an integrator; a negative DC gain adds -180.
        assert_eq!(
            low_frequency_phase_deg(&[-1.0, 0.0], &[1.0, 1.0, 0.0]),
            Some(-180.0)
        );
    }

    #[test]
    fn a_bode_phase_is_moved_by_whole_turns_onto_its_branch() {
        // A type-2 loop whose first phase came out as +179 deg (arg's branch).
        let b = [[0.01, 40.0, 179.0], [0.1, 20.0, 175.0]];
        let on = on_branch(&b, Some(-180.0));
        assert_eq!(on[0][2], -181.0);
        assert_eq!(on[1][2], -185.0);
        assert_eq!(on[1][1], 20.0);
    }

    #[test]
    fn a_peak_at_the_grid_edge_is_not_reported_as_a_peak() {
        let mut f = LoopFigures {
            stable: true,
            gain_margin: None,
            phase_crossover_rad_s: None,
            phase_margin_deg: Some(70.0),
            gain_crossover_rad_s: Some(71.0),
            delay_margin_s: Some(0.017),
            bandwidth_rad_s: Some(85.0),
            sensitivity_peak: 1.0,
            sensitivity_peak_rad_s: 1e5,
        };
        let s = sensitivity(&f, (1e-3, 1e5));
        assert!(s.starts_with("no peak inside the grid"), "{s}");
        assert!(!s.contains("100000"), "{s}");
        f.sensitivity_peak = 1.317;
        f.sensitivity_peak_rad_s = 12.4;
        assert_eq!(sensitivity(&f, (1e-3, 1e5)), "1.317 at 12.4 rad/s");
        assert_eq!(gain_margin(&f), "infinite (no -180 deg crossing)");
    }

    #[test]
    fn no_stable_ki_reads_none() {
        let r = RegionCheck {
            method: "eq. (14)",
            kp: 1.0,
            ki: 2.0,
            ki_max: None,
            ki_ratio: f64::INFINITY,
            inside: false,
        };
        let k = ki_max(&r);
        assert!(k.starts_with("none"), "{k}");
        assert!(!k.contains("inf"), "{k}");
    }

    #[test]
    fn only_the_law_in_use_is_listed() {
        assert!(in_use("cascade.outer_ki_schedule", "cascade"));
        assert!(in_use("position.kp_v_per_rad", "friction_compensation"));
        assert!(!in_use("friction_comp.kp_v_s_per_rad", "cascade"));
        assert!(!in_use(
            "checks.inner_bandwidth_rad_s",
            "friction_compensation"
        ));
        assert!(!in_use(
            "cascade.inner_kp_v_s_per_rad",
            "friction_compensation"
        ));
    }

    #[test]
    fn table_columns_are_separated_and_aligned() {
        let mut out = String::new();
        table(
            &mut out,
            "",
            &[
                ["a".into(), "long value here".into(), "x".into()],
                ["bb".into(), "v".into(), "y".into()],
            ],
        );
        assert_eq!(out, "a  | long value here | x\nbb | v               | y\n");
    }
}
