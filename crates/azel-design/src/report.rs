//! The per-loop analysis report behind `azel design`: for gains *as configured*
//! (designed by [`crate::design::paper_design`] or given explicitly), every loop
//! of each axis as the paper designs it and as it is built, each continuous and
//! sampled at the controller rate.
//!
//! Loops per axis (broken at the amplifier command unless stated):
//!
//! | name | continuous model | sampled model |
//! |---|---|---|
//! | `position_pd` | `(K_d s + K_p) K/(s(s+a))`, the PD (5)-(7) | `K_p P_angle + K_d P_rate` |
//! | `position_fine_pid` | `(K_d s^2 + K_p s + K_i) K/(s^2(s+a))`, the axis slipping | `(K_p + K_i T/(z-1)) P_angle + K_d P_rate` |
//! | `inner_rate_pi` | `(K_p + K_i/s) K/(tau s + 1)`, (12)-(13) | `C_i(z) P_tach(z)` |
//! | `outer_eq14_model` | PI around `w_b/(s + w_b)` x gyro (4), the (14) model | [`SampledGyroLoop`] |
//! | `cascade_as_built` | outer PI x closed inner loop x gyro (broken at the rate reference) | `C_o C_i P_gyro / (1 + C_i P_tach)` |
//! | `friction_comp` | PI around `K/(s+a)` x gyro, (14) on the raw plant | [`SampledGyroLoop`]; with a mode or filters the loop as run, [`loops::SampledOuterLoop`] |
//!
//! Sampling: the controller's [`Timing`] (sample time and computation delay) and
//! the axis's current loop (`plant.AXIS.actuator.current_loop_bandwidth_hz`, the lag
//! `w_c/(s + w_c)` in series with the motor torque, as the simulator runs it):
//! every `P_*(z)` is the exact ZOH of its plant path with the command applied
//! `d` after the sample, forward-Euler PIs; the closed-loop poles come from the
//! state spaces of [`crate::loops`], the same models as [`crate::design`]'s checks.
//! An axis with a structural mode or filters is analysed around its two-mass
//! plant with its filters wherever the controller runs them (the position loops,
//! the inner PI, the cascade as built, the friction compensation), and keeps that
//! gyro-rate loop as run for its sampled Fig. 6 map ([`AxisReport::gyro_loop_as_run`]).
//! Plant numbers: `K = R K_tau/J_max`, `a = F_v,min/J_max` (6) (worst case for
//! the margins), `tau = J_max/F_v,min`.
//!
//! For each PI loop the design point is placed against its stability region:
//! the closed-form bound (14) where it applies, and a numeric bound
//! ([`ki_limit`]: `K_i` raised from 0 at fixed `K_p` until a closed-loop pole
//! leaves the stable region) for the loops (14) does not cover (the cascade as
//! built, every sampled loop). `K_i/K_i,max >= 1` means outside: reported, not
//! an error (see [`RegionCheck::inside`]).
//!
//! The hunting limit cycle (11) per direction with the `(1 + M)` slip-overshoot
//! correction of `NOTES.md`, for the fine gains as configured.

use azel_control::{FilterChainConfig, FilterKind, InertialLaw, PlatformConfig, PositionGains};
use azel_plant::sensors::GyroParams;
use azel_plant::{AxisParams, PlatformParams};
use nalgebra::Complex;
use serde::Serialize;

use crate::error::DesignError;
use crate::loops::{self, RatePlant, SampledPlant};
use crate::margins::{self, FreqGrid};
use crate::paper::{self, GyroLoop, SampledGyroLoop, StictionSide};
use crate::tf::{Tf, Timing};

/// Continuous frequency grid of the report, rad/s.
pub fn continuous_grid() -> FreqGrid {
    FreqGrid::log(1e-3, 1e5, 2000).expect("constant grid is valid")
}

/// Sampled frequency grid of the report: 1e-3 rad/s up to Nyquist.
///
/// # Errors
/// [`DesignError::Invalid`] for a bad sample time.
pub fn sampled_grid(sample_time_s: f64) -> Result<FreqGrid, DesignError> {
    FreqGrid::up_to_nyquist(1e-3, sample_time_s, 4000)
}

/// Frequency-domain figures of one loop (continuous or sampled).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopFigures {
    /// Closed loop asymptotically stable (closed-loop poles).
    pub stable: bool,
    /// Gain margin as a ratio (`None`: the phase never crosses -180 deg, infinite).
    /// Below 1 it is a lower gain margin (conditionally stable loop).
    pub gain_margin: Option<f64>,
    /// Frequency of that phase crossover, rad/s.
    pub phase_crossover_rad_s: Option<f64>,
    /// Phase margin, degrees (`None`: `|L|` never crosses 1).
    pub phase_margin_deg: Option<f64>,
    /// Gain crossover frequency of that margin, rad/s.
    pub gain_crossover_rad_s: Option<f64>,
    /// Delay margin, s (`None`: infinite).
    pub delay_margin_s: Option<f64>,
    /// Closed-loop -3 dB bandwidth, rad/s.
    pub bandwidth_rad_s: Option<f64>,
    /// Sensitivity peak `M_s = max |1/(1 + L)|`.
    pub sensitivity_peak: f64,
    /// Where `M_s` is reached, rad/s.
    pub sensitivity_peak_rad_s: f64,
}

impl LoopFigures {
    /// Figures of the loop `l` on `grid`, with the given closed-loop stability.
    pub fn of(l: impl Fn(f64) -> Complex<f64> + Copy, grid: &FreqGrid, stable: bool) -> Self {
        // One evaluation of the loop on the grid serves all three.
        let (w, vals) = margins::tabulate(l, grid);
        let m = margins::margins_tabulated(&w, &vals, l);
        let s = margins::sensitivity_peak_tabulated(&w, &vals, l);
        let finite = |x: f64| x.is_finite().then_some(x);
        LoopFigures {
            stable,
            gain_margin: m.gain_margin.map(|c| c.gain_margin),
            phase_crossover_rad_s: m.gain_margin.map(|c| c.omega_rad_s),
            phase_margin_deg: m.phase_margin.map(|c| c.phase_margin_deg),
            gain_crossover_rad_s: m.phase_margin.map(|c| c.omega_rad_s),
            delay_margin_s: finite(m.delay_margin_s),
            bandwidth_rad_s: margins::closed_loop_bandwidth_tabulated(&w, &vals, l),
            sensitivity_peak: s.ms,
            sensitivity_peak_rad_s: s.omega_rad_s,
        }
    }

    /// Gain margin in dB (`None` if infinite).
    pub fn gain_margin_db(&self) -> Option<f64> {
        self.gain_margin.map(|g| 20.0 * g.log10())
    }
}

/// Where a PI design point lies against a stability region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegionCheck {
    /// How the bound was found: `eq. (14)` or `numeric (closed-loop poles)`.
    pub method: &'static str,
    /// Proportional gain of the design point.
    pub kp: f64,
    /// Integral gain of the design point.
    pub ki: f64,
    /// The largest stable `K_i` at `kp` (`None`: no `K_i > 0` is stable at `kp`).
    pub ki_max: Option<f64>,
    /// `ki / ki_max` (infinite when `ki_max` is `None`).
    pub ki_ratio: f64,
    /// `ki_ratio < 1`.
    pub inside: bool,
}

impl RegionCheck {
    fn new(method: &'static str, kp: f64, ki: f64, ki_max: Option<f64>) -> Self {
        let ki_ratio = ki_max.map_or(f64::INFINITY, |m| ki / m);
        RegionCheck {
            method,
            kp,
            ki,
            ki_max,
            ki_ratio,
            inside: ki_ratio < 1.0,
        }
    }
}

/// One loop, continuous and sampled.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopAnalysis {
    /// Identifier (module table).
    pub name: &'static str,
    /// The model in words and symbols.
    pub model: &'static str,
    /// Open-loop numerator, descending powers of `s`.
    pub num_desc: Vec<f64>,
    /// Open-loop denominator, descending powers of `s`.
    pub den_desc: Vec<f64>,
    /// Continuous closed-loop poles `[re, im]`, 1/s.
    pub closed_loop_poles: Vec<[f64; 2]>,
    /// Continuous figures.
    pub continuous: LoopFigures,
    /// Sampled figures at `sample_time_s`.
    pub sampled: LoopFigures,
    /// Largest `|z|` of the sampled closed-loop poles (< 1 stable).
    pub sampled_pole_radius: f64,
    /// Phase margin lost by sampling, degrees (continuous minus sampled).
    pub phase_margin_loss_deg: Option<f64>,
    /// PI design point against the continuous stability region (PI loops only).
    pub region: Option<RegionCheck>,
    /// The same against the sampled loop's numeric region (PI loops only).
    pub region_sampled: Option<RegionCheck>,
    /// Anything a reader must know (e.g. a schedule's standstill gain).
    pub notes: Vec<String>,
    /// Continuous open-loop response for Bode plots: `[w rad/s, |L| dB, arg L deg
    /// (unwrapped)]` on 400 points from 1e-2 to 1e4 rad/s (not serialized).
    #[serde(skip)]
    pub bode_continuous: Vec<[f64; 3]>,
    /// The sampled one, 400 points from 1e-2 rad/s to 0.999 Nyquist (not serialized).
    #[serde(skip)]
    pub bode_sampled: Vec<[f64; 3]>,
}

/// `[w, |L| dB, arg L deg]` of `l` on `grid`, the phase unwrapped along the grid.
pub fn bode(l: impl Fn(f64) -> Complex<f64>, grid: &FreqGrid) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = Vec::with_capacity(grid.points());
    let mut offset = 0.0;
    for w in grid.omegas() {
        let v = l(w);
        let mut ph = v.arg().to_degrees() + offset;
        if let Some(prev) = out.last() {
            while ph - prev[2] > 180.0 {
                ph -= 360.0;
                offset -= 360.0;
            }
            while ph - prev[2] < -180.0 {
                ph += 360.0;
                offset += 360.0;
            }
        }
        out.push([w, 20.0 * v.norm().log10(), ph]);
    }
    out
}

/// Predicted hunting limit cycle (11) for one direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HuntingPrediction {
    /// `positive` or `negative`.
    pub direction: &'static str,
    /// Static friction of that direction, N m.
    pub f_s_nm: f64,
    /// Coulomb friction of that direction, N m.
    pub f_c_nm: f64,
    /// Slip damping ratio with the fine gains (`J_max`, that direction's `F_v`).
    pub slip_damping: f64,
    /// The estimate: amplitude, period and overshoot `M`.
    pub estimate: paper::HuntingEstimate,
    /// The refined estimate ([`crate::hunting`]): the overshoot in the period, plus the slip time.
    pub refined: crate::hunting::RefinedHunting,
}

/// Everything for one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisReport {
    /// `azimuth` or `elevation`.
    pub axis: &'static str,
    /// The axis's current-loop bandwidth in its sampled models, Hz (`None`: ideal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub current_loop_bandwidth_hz: Option<f64>,
    /// Position plant (6).
    pub position_plant: paper::PositionPlant,
    /// Rate plant `K/(tau s + 1)`.
    pub velocity_plant: paper::VelocityPlant,
    /// The loops (module table), those of the configured inertial law.
    pub loops: Vec<LoopAnalysis>,
    /// Hunting per direction (`None` entries are left out: `F_s <= F_c`).
    pub hunting: Vec<HuntingPrediction>,
    /// The gyro-rate PI loop as the controller runs it, when the axis has a
    /// structural mode or filters (the rigid (14) model otherwise stands for it):
    /// what the sampled Fig. 6 map draws (not serialized).
    #[serde(skip)]
    pub gyro_loop_as_run: Option<loops::SampledOuterLoop>,
}

/// The report of both axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlatformReport {
    /// Controller sample time, s.
    pub sample_time_s: f64,
    /// Computation delay of the sampled models, s.
    pub computation_delay_s: f64,
    /// `[azimuth, elevation]`.
    pub axes: Vec<AxisReport>,
    /// With random sampling jitter: the sampled loops again at the worst-case
    /// delay `d + 3 s` ([`PlatformReport::at_worst_case_delay`]); `None` without jitter.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jitter_worst_case: Option<JitterWorstCase>,
}

/// The sampled loops at the worst-case computation delay of a jittered loop:
/// the nominal delay plus the jitter's bound, at most one sample (sampling jitter
/// is random, so the design keeps the nominal timing; this is its bound).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JitterWorstCase {
    /// The jitter's bound (3 standard deviations), s.
    pub jitter_bound_s: f64,
    /// The delay analysed, `min(d + bound, T)`, s.
    pub delay_s: f64,
    /// Every loop of both axes at that delay.
    pub loops: Vec<WorstCaseLoop>,
}

/// One loop's sampled figures at the worst-case delay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstCaseLoop {
    /// `azimuth` or `elevation`.
    pub axis: &'static str,
    /// The loop (module table).
    pub name: &'static str,
    /// Stable at that delay.
    pub stable: bool,
    /// The sampled phase margin at that delay, deg.
    pub phase_margin_deg: Option<f64>,
    /// The nominal sampled phase margin, deg (for comparison).
    pub nominal_phase_margin_deg: Option<f64>,
}

impl PlatformReport {
    /// Every design point outside its stable region: `(axis, loop, check)`.
    pub fn outside_points(&self) -> Vec<(&'static str, &'static str, RegionCheck)> {
        let mut out = Vec::new();
        for a in &self.axes {
            for l in &a.loops {
                for r in [l.region, l.region_sampled].into_iter().flatten() {
                    if !r.inside {
                        out.push((a.axis, l.name, r));
                    }
                }
            }
        }
        out
    }
}

/// The largest `K_i` of a stability interval `(0, K_i,max)` at fixed `K_p`:
/// `stable(ki)` tested from `reference` (a guess of the bound) by doubling or
/// halving to bracket the loss of stability, then bisection to relative 1e-6.
/// `None` if unstable already at `1e-9 reference` or still stable at `2^40 reference`.
pub fn ki_limit(stable: impl Fn(f64) -> bool, reference: f64) -> Option<f64> {
    let r = if reference.is_finite() && reference > 0.0 {
        reference
    } else {
        1.0
    };
    if !stable(1e-9 * r) {
        return None;
    }
    let (mut lo, mut hi);
    if stable(r) {
        lo = r;
        hi = 2.0 * r;
        let mut n = 0;
        while stable(hi) {
            lo = hi;
            hi *= 2.0;
            n += 1;
            if n > 40 {
                return None;
            }
        }
    } else {
        hi = r;
        lo = 0.5 * r;
        while !stable(lo) {
            hi = lo;
            lo *= 0.5;
        }
    }
    while hi / lo - 1.0 > 1e-6 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

fn poles_of(tf: &Tf) -> Result<Vec<Complex<f64>>, DesignError> {
    tf.closed_loop_poles()
}

fn stable_c(p: &[Complex<f64>]) -> bool {
    p.iter().all(|z| z.re < 0.0)
}

fn radius(p: &[Complex<f64>]) -> f64 {
    p.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

#[allow(clippy::too_many_arguments)] // one loop's every ingredient, named
fn analysis(
    name: &'static str,
    model: &'static str,
    lc: &Tf,
    ld: impl Fn(f64) -> Complex<f64> + Copy,
    ts: f64,
    sampled_radius: f64,
    region: Option<RegionCheck>,
    region_sampled: Option<RegionCheck>,
    notes: Vec<String>,
) -> Result<LoopAnalysis, DesignError> {
    let poles = poles_of(lc)?;
    let cont = LoopFigures::of(
        |w| lc.freq_response(w),
        &continuous_grid(),
        stable_c(&poles),
    );
    let r = sampled_radius;
    let samp = LoopFigures::of(ld, &sampled_grid(ts)?, r < 1.0);
    let loss = match (cont.phase_margin_deg, samp.phase_margin_deg) {
        (Some(a), Some(b)) => Some(a - b),
        _ => None,
    };
    Ok(LoopAnalysis {
        name,
        model,
        num_desc: lc.num().coeffs_desc(),
        den_desc: lc.den().coeffs_desc(),
        closed_loop_poles: poles.iter().map(|z| [z.re, z.im]).collect(),
        continuous: cont,
        sampled: samp,
        sampled_pole_radius: r,
        phase_margin_loss_deg: loss,
        region,
        region_sampled,
        notes,
        bode_continuous: bode(|w| lc.freq_response(w), &FreqGrid::log(1e-2, 1e4, 400)?),
        bode_sampled: bode(
            ld,
            &FreqGrid::log(1e-2, 0.999 * std::f64::consts::PI / ts, 400)?,
        ),
    })
}

/// A PI loop on the (14) model `g`: continuous and sampled, with both region checks.
fn eq14_loop(
    name: &'static str,
    model: &'static str,
    g: &GyroLoop,
    kp: f64,
    ki: f64,
    timing: Timing,
    notes: Vec<String>,
) -> Result<LoopAnalysis, DesignError> {
    let ts = timing.sample_time_s;
    let lc = g.loop_tf(kp, ki)?;
    let region = RegionCheck::new("eq. (14)", kp, ki, g.ki_max(kp));
    let sg = SampledGyroLoop::new(g, timing)?;
    let ld = |w| sg.loop_freq_response(kp, ki, w);
    let region_s = RegionCheck::new("numeric (sampled closed-loop poles)", kp, ki, sg.ki_max(kp));
    let r = sg
        .open_loop(kp, ki)?
        .closed_loop_poles()
        .map_or(f64::INFINITY, |p| radius(&p));
    analysis(
        name,
        model,
        &lc,
        ld,
        ts,
        r,
        Some(region),
        Some(region_s),
        notes,
    )
}

/// The axis's dynamics beyond the rigid `K/(s(s+a))` in the position loops' sampled
/// models: the rate plant (two-mass or rigid), whether the encoder reads the
/// motor side, and the command filter.
struct PositionDynamics<'a> {
    plant: RatePlant,
    encoder_on_motor: bool,
    command: &'a FilterChainConfig<f64>,
}

/// Position loops of one axis: continuous on `K/(s(s+a))`; sampled on the same
/// plant, or with `dynamics` around the axis's two-mass rate plant and through
/// its command filter ([`loops::position_filtered`]; margins, Bode and poles).
fn position_loops(
    pp: &paper::PositionPlant,
    g: &PositionGains<f64>,
    timing: Timing,
    dynamics: Option<&PositionDynamics<'_>>,
) -> Result<[LoopAnalysis; 2], DesignError> {
    let ts = timing.sample_time_s;
    let (k, a) = (pp.k, pp.a);
    let angle = Tf::from_desc(&[k], &[1.0, a, 0.0])?;
    let rate = Tf::from_desc(&[k], &[1.0, a])?;
    // Sampled responses from the delayed-ZOH state spaces (well conditioned at any
    // rate): the encoder's angle and the tachometer's rate per volt.
    let (angle_d, rate_d, cmd) = match dynamics {
        None => (
            SampledPlant::new(&angle, timing)?,
            SampledPlant::new(&rate, timing)?,
            Vec::new(),
        ),
        Some(d) => {
            let (pa, pb, enc) = d.plant.with_angle(d.encoder_on_motor);
            let angle_ss = crate::tf::StateSpace {
                a: pa,
                b: pb,
                c: enc,
                d: 0.0,
            };
            (
                SampledPlant::from_state_space(&angle_ss, timing)?,
                SampledPlant::from_state_space(&d.plant.path(&d.plant.tach), timing)?,
                loops::chain_coeffs(d.command, ts)?,
            )
        }
    };
    let sampled_pid = |kp: f64, ki: f64, kd: f64| {
        let (angle_d, rate_d, cmd) = (&angle_d, &rate_d, &cmd);
        move |w: f64| {
            let c = loops::pi_freq_response(kp, ki, ts, w);
            loops::chain_freq_response(cmd, ts, w)
                * (c * angle_d.freq_response(w) + kd * rate_d.freq_response(w))
        }
    };
    let radius = |kp: f64, ki: f64, kd: f64| match dynamics {
        None => loops::position(k, a, kp, ki, kd, timing).map(|l| l.pole_radius()),
        Some(d) => loops::position_filtered(
            &d.plant,
            d.encoder_on_motor,
            [kp, ki, kd],
            d.command,
            timing,
        )
        .map(|l| l.pole_radius()),
    };
    let notes = match dynamics {
        None => vec![],
        Some(d) => vec![format!(
            "sampled model around the axis's {} rate plant, encoder on the {}, {} command filter(s); the continuous model is the rigid K/(s(s+a)) without filters",
            if d.plant.order() > 1 {
                "two-mass"
            } else {
                "rigid"
            },
            if d.encoder_on_motor && d.plant.order() > 1 {
                "motor"
            } else {
                "load"
            },
            cmd.len()
        )],
    };
    // PD
    let (kp, kd) = (g.kp_v_per_rad, g.kd_v_s_per_rad);
    let pd_c = Tf::from_desc(&[k * kd, k * kp], &[1.0, a, 0.0])?;
    let pd = analysis(
        "position_pd",
        "PD (5)-(7): (K_d s + K_p) K/(s(s+a)), loop broken at the command",
        &pd_c,
        sampled_pid(kp, 0.0, kd),
        ts,
        radius(kp, 0.0, kd)?,
        None,
        None,
        notes.clone(),
    )?;
    // Fine PID
    let (kp, ki, kd) = (
        g.kp_fine_v_per_rad,
        g.ki_fine_v_per_rad_s,
        g.kd_fine_v_s_per_rad,
    );
    let fine_c = Tf::from_desc(&[k * kd, k * kp, k * ki], &[1.0, a, 0.0, 0.0])?;
    // PID around K/(s(s+a)): s^3 + (a + K K_d) s^2 + K K_p s + K K_i, Routh K_i < K_p (a + K K_d).
    let routh = kp * (a + k * kd);
    let region = RegionCheck::new("Routh: K_i < K_p (a + K K_d)", kp, ki, Some(routh));
    let stable_d = |ki: f64| radius(kp, ki, kd).is_ok_and(|r| r < 1.0);
    let region_s = RegionCheck::new(
        "numeric (sampled closed-loop poles)",
        kp,
        ki,
        ki_limit(stable_d, routh),
    );
    let fine = analysis(
        "position_fine_pid",
        "fine PID inside the ellipse (10): (K_d s^2 + K_p s + K_i) K/(s^2 (s+a)), the axis slipping (no stiction)",
        &fine_c,
        sampled_pid(kp, ki, kd),
        ts,
        radius(kp, ki, kd)?,
        Some(region),
        Some(region_s),
        notes,
    )?;
    Ok([pd, fine])
}

/// Cascade loops of one axis: inner PI, outer on the (14) model, cascade as built.
fn cascade_loops(
    vp: &paper::VelocityPlant,
    c: &azel_control::CascadeGains<f64>,
    gyro: &GyroParams,
    timing: Timing,
) -> Result<Vec<LoopAnalysis>, DesignError> {
    let ts = timing.sample_time_s;
    let (wg, dg) = (gyro.natural_frequency_rad_s(), gyro.damping);
    let rate = Tf::from_desc(&[vp.k], &[vp.tau_s, 1.0])?;
    let gyro_tf = Tf::from_desc(&[wg * wg], &[1.0, 2.0 * dg * wg, wg * wg])?;
    let (ikp, iki) = (c.inner_kp_v_s_per_rad, c.inner_ki_v_per_rad);
    let inner_c = Tf::pi(ikp, iki).series(&rate);
    let p_tach = SampledPlant::new(&rate, timing)?;
    let p_gyro = SampledPlant::new(&rate.series(&gyro_tf), timing)?;
    // C_i(z) at z = e^{jwT} (its command applied d after the sample: in P_*).
    let cid = |w: f64| loops::pi_freq_response(ikp, iki, ts, w);
    let inner_d = |w: f64| cid(w) * p_tach.freq_response(w);
    let inner = analysis(
        "inner_rate_pi",
        "inner PI (12)-(13) on the tachometer: (K_p + K_i/s) K/(tau s + 1)",
        &inner_c,
        inner_d,
        ts,
        loops::inner_rate(vp.k, vp.tau_s, ikp, iki, timing)?.pole_radius(),
        None,
        None,
        vec![],
    )?;
    let wb = inner
        .continuous
        .bandwidth_rad_s
        .ok_or(DesignError::Infeasible {
            name: "inner_bandwidth",
            value: f64::NAN,
            reason: "the closed inner loop's |T| never falls below -3 dB on the grid",
        })?;
    // Outer design point: the moving-axis gain of the schedule, and its standstill value.
    let kp = c.outer_kp_small;
    let ki_pts = c.outer_ki_schedule.points();
    let ki = ki_pts.last().map_or(c.outer_ki_large_per_s, |p| p.ki_per_s);
    let ki_standstill = c.outer_ki_schedule.ki_at(0.0);
    let g = GyroLoop::new(wb, wb, wg, dg)?;
    let mut notes = vec![format!(
        "design point = the schedule's moving-axis K_i; at standstill K_i = {ki_standstill:.6} ({:.3} of (14)): the axis is stuck there and the linear model does not hold",
        g.ki_max(kp).map_or(f64::INFINITY, |m| ki_standstill / m)
    )];
    if (c.outer_kp_large - kp).abs() > 0.0 || (c.outer_ki_large_per_s - ki).abs() > 0.0 {
        notes.push(format!(
            "large-reference region gains differ: K_p = {}, K_i = {} (not analysed separately)",
            c.outer_kp_large, c.outer_ki_large_per_s
        ));
    }
    let outer = eq14_loop(
        "outer_eq14_model",
        "outer PI on the paper's (14) model: (K_p + K_i/s) w_b/(s + w_b) x gyro (4), w_b the inner -3 dB bandwidth",
        &g,
        kp,
        ki,
        timing,
        notes,
    )?;
    // Cascade as built.
    let inner_closed = inner_c.feedback_unity();
    let plant_o = inner_closed.series(&gyro_tf);
    let casc_c = Tf::pi(kp, ki).series(&plant_o);
    let casc_d = |w: f64| {
        let co = loops::pi_freq_response(kp, ki, ts, w);
        co * cid(w) * p_gyro.freq_response(w) / (inner_d(w) + 1.0)
    };
    let stable_c_at = |ki: f64| {
        Tf::pi(kp, ki)
            .series(&plant_o)
            .closed_loop_poles()
            .is_ok_and(|p| stable_c(&p))
    };
    let casc_r = |ki: f64| {
        loops::cascade(vp.k, vp.tau_s, gyro, ikp, iki, kp, ki, timing).map(|l| l.pole_radius())
    };
    let stable_d_at = |ki: f64| casc_r(ki).is_ok_and(|r| r < 1.0);
    let reference = g.ki_max(kp).unwrap_or(ki.max(1.0));
    let region = RegionCheck::new(
        "numeric (closed-loop poles)",
        kp,
        ki,
        ki_limit(stable_c_at, reference),
    );
    let region_s = RegionCheck::new(
        "numeric (sampled closed-loop poles)",
        kp,
        ki,
        ki_limit(stable_d_at, reference),
    );
    let cascade = analysis(
        "cascade_as_built",
        "outer PI around the exact closed inner loop and the gyro: (K_p + K_i/s) T_inner(s) G_gyro(s), broken at the rate reference",
        &casc_c,
        casc_d,
        ts,
        casc_r(ki)?,
        Some(region),
        Some(region_s),
        vec![],
    )?;
    Ok(vec![inner, outer, cascade])
}

/// The gain and phase margins and the stability of a sampled loop, for the notes.
fn margin_text(
    l: impl Fn(f64) -> Complex<f64> + Copy,
    ts: f64,
    radius: f64,
) -> Result<String, DesignError> {
    let f = LoopFigures::of(l, &sampled_grid(ts)?, radius < 1.0);
    let gm = f.gain_margin.map_or("infinite".to_string(), |g| {
        format!("{:+.1} dB", 20.0 * g.log10())
    });
    let pm = f
        .phase_margin_deg
        .map_or("none".to_string(), |p| format!("{p:.1} deg"));
    let st = if radius < 1.0 { "stable" } else { "UNSTABLE" };
    Ok(format!(
        "gain margin {gm}, phase margin {pm}, closed loop {st} (max |z| = {radius:.6})"
    ))
}

/// Cascade loops of a two-mass axis or one with filters: the inner PI on the
/// tachometer and the cascade as built around the rate plant of
/// [`RatePlant::two_mass`] (or the rigid one), the command and gyro filters
/// included in the sampled models; the outer loop on the paper's (14) model as
/// for a rigid axis. The continuous models leave the (discrete) filters out.
/// For a two-mass axis the notes give the mode and a proposed notch (centre at
/// the loop's peak near the mode, depth for a 6 dB gain margin there, width
/// from the mode's damping and a +-20 % frequency uncertainty) with the
/// cascade's margins with and without it.
///
/// Returns the loops and the outer loop as run ([`loops::SampledOuterLoop`],
/// the model of the axis's sampled Fig. 6 map).
///
/// # Errors
/// A [`DesignError`] as for a rigid axis (a loop that cannot be analysed); a
/// filter that cannot be designed at the sample time.
pub fn cascade_loops_with(
    axis: &AxisParams,
    vp: &paper::VelocityPlant,
    c: &azel_control::CascadeGains<f64>,
    gyro: &GyroParams,
    timing: Timing,
    dynamics: &AxisDynamics<'_>,
) -> Result<(Vec<LoopAnalysis>, loops::SampledOuterLoop), DesignError> {
    let ts = timing.sample_time_s;
    let (wg, dg) = (gyro.natural_frequency_rad_s(), gyro.damping);
    let gyro_tf = Tf::from_desc(&[wg * wg], &[1.0, 2.0 * dg * wg, wg * wg])?;
    let rk = axis.drive.axis_torque_per_volt();
    let fv = axis.friction.viscous_min();
    // Continuous paths to the tachometer and the load, and the state-space plant.
    let (tach_tf, load_tf, plant) = match &axis.resonance {
        None => {
            let rate = Tf::from_desc(&[vp.k], &[vp.tau_s, 1.0])?;
            (
                rate.clone(),
                rate,
                RatePlant::rigid(1.0 / vp.tau_s, vp.k / vp.tau_s),
            )
        }
        Some(r) => {
            let (jm, jl) = (r.motor_inertia_kg_m2, dynamics.load_inertia_kg_m2);
            let (k, cd) = (r.stiffness_nm_per_rad, r.damping_nm_s_per_rad);
            // (J_m s + F_v)(J_l s^2 + c s + k) + J_l s (c s + k)
            let den = [
                jm * jl,
                jm * cd + fv * jl + jl * cd,
                jm * k + fv * cd + jl * k,
                fv * k,
            ];
            let motor = Tf::from_desc(&[rk * jl, rk * cd, rk * k], &den)?;
            let load = Tf::from_desc(&[rk * cd, rk * k], &den)?;
            let on_motor = r.tachometer == azel_plant::SensorSide::Motor;
            let plant = RatePlant::two_mass(rk, [jm, jl], fv, [k, cd], on_motor);
            (if on_motor { motor } else { load.clone() }, load, plant)
        }
    };
    let (ikp, iki) = (c.inner_kp_v_s_per_rad, c.inner_ki_v_per_rad);
    let inner_c = Tf::pi(ikp, iki).series(&tach_tf);
    let p_tach = SampledPlant::from_state_space(&plant.path(&plant.tach), timing)?;
    let p_gyro = SampledPlant::from_state_space(&plant.gyro_path(gyro), timing)?;
    let cmd = loops::chain_coeffs(dynamics.command, ts)?;
    let gyr = loops::chain_coeffs(dynamics.gyro, ts)?;
    let nc = |w: f64| loops::chain_freq_response(&cmd, ts, w);
    let ng = |w: f64| loops::chain_freq_response(&gyr, ts, w);
    let cid = |w: f64| loops::pi_freq_response(ikp, iki, ts, w) * nc(w);
    let inner_d = |w: f64| cid(w) * p_tach.freq_response(w);
    let filters = [dynamics.command, dynamics.gyro];
    let mut mode_notes = Vec::new();
    if let Some(r) = &axis.resonance {
        let m = r.at_load(dynamics.load_inertia_kg_m2);
        mode_notes.push(format!(
            "two-mass axis (J_l = {:.4} kg m^2, J_m = {:.4} kg m^2): anti-resonance {:.2} Hz, resonance {:.2} Hz, damping ratio {:.4}; encoder on the {}, tachometer on the {}",
            m.load_inertia_kg_m2,
            m.motor_inertia_kg_m2,
            m.anti_resonance_rad_s() / std::f64::consts::TAU,
            m.resonance_rad_s() / std::f64::consts::TAU,
            m.damping_ratio(),
            r.encoder.name(),
            r.tachometer.name()
        ));
    }
    if !(dynamics.command.is_empty() && dynamics.gyro.is_empty()) {
        mode_notes.push(format!(
            "filters in the sampled models: {} on the command, {} on the gyro (the continuous model leaves them out)",
            cmd.len(),
            gyr.len()
        ));
    }
    let inner_r =
        loops::rate_loops_filtered(&plant, gyro, [ikp, iki], None, filters, timing)?.pole_radius();
    let inner = analysis(
        "inner_rate_pi",
        "inner PI (12)-(13) on the tachometer around the axis's rate plant (two-mass when it has a mode), command filters included when sampled",
        &inner_c,
        inner_d,
        ts,
        inner_r,
        None,
        None,
        mode_notes.clone(),
    )?;
    // The outer design point on the (14) model from the rigid inner bandwidth.
    let wb_rigid = {
        let rate = Tf::from_desc(&[vp.k], &[vp.tau_s, 1.0])?;
        let rigid_inner = Tf::pi(ikp, iki).series(&rate);
        LoopFigures::of(|w| rigid_inner.freq_response(w), &continuous_grid(), true).bandwidth_rad_s
    }
    .ok_or(DesignError::Infeasible {
        name: "inner_bandwidth",
        value: f64::NAN,
        reason: "the closed inner loop's |T| never falls below -3 dB on the grid",
    })?;
    let kp = c.outer_kp_small;
    let ki = c
        .outer_ki_schedule
        .points()
        .last()
        .map_or(c.outer_ki_large_per_s, |p| p.ki_per_s);
    let g = GyroLoop::new(wb_rigid, wb_rigid, wg, dg)?;
    let outer = eq14_loop(
        "outer_eq14_model",
        "outer PI on the paper's (14) model: (K_p + K_i/s) w_b/(s + w_b) x gyro (4), w_b the rigid inner -3 dB bandwidth",
        &g,
        kp,
        ki,
        timing,
        vec![],
    )?;
    // Cascade as built: continuous C_o C_i P_load G / (1 + C_i P_tach) (no filters).
    let ci = Tf::pi(ikp, iki);
    let num = ci.num().clone() * load_tf.num().clone() * gyro_tf.num().clone();
    let den = (ci.den().clone() * tach_tf.den().clone() + ci.num().clone() * tach_tf.num().clone())
        * gyro_tf.den().clone();
    let plant_o = Tf::new(num, den)?;
    let casc_c = Tf::pi(kp, ki).series(&plant_o);
    let casc_with = |kp: f64,
                     ki: f64,
                     n_c: &dyn Fn(f64) -> Complex<f64>,
                     n_g: &dyn Fn(f64) -> Complex<f64>,
                     w: f64| {
        let co = loops::pi_freq_response(kp, ki, ts, w);
        let ci = loops::pi_freq_response(ikp, iki, ts, w) * n_c(w);
        co * n_g(w) * ci * p_gyro.freq_response(w) / (ci * p_tach.freq_response(w) + 1.0)
    };
    let casc_d = |w: f64| casc_with(kp, ki, &nc, &ng, w);
    let casc_r = |ki: f64, f: [&FilterChainConfig<f64>; 2]| {
        loops::rate_loops_filtered(&plant, gyro, [ikp, iki], Some([kp, ki]), f, timing)
            .map(|l| l.pole_radius())
    };
    let stable_c_at = |ki: f64| {
        Tf::pi(kp, ki)
            .series(&plant_o)
            .closed_loop_poles()
            .is_ok_and(|p| stable_c(&p))
    };
    let stable_d_at = |ki: f64| casc_r(ki, filters).is_ok_and(|r| r < 1.0);
    let reference = g.ki_max(kp).unwrap_or(ki.max(1.0));
    let region = RegionCheck::new(
        "numeric (closed-loop poles)",
        kp,
        ki,
        ki_limit(stable_c_at, reference),
    );
    let region_s = RegionCheck::new(
        "numeric (sampled closed-loop poles)",
        kp,
        ki,
        ki_limit(stable_d_at, reference),
    );
    let radius = casc_r(ki, filters)?;
    let mut notes = mode_notes;
    if let Some(r) = &axis.resonance {
        let m = r.at_load(dynamics.load_inertia_kg_m2);
        let nyq = std::f64::consts::PI / ts;
        let w_r = m.resonance_rad_s();
        let inner_r_now = inner_r;
        notes.push(format!(
            "as configured: inner loop {}; cascade {}",
            margin_text(inner_d, ts, inner_r_now)?,
            margin_text(casc_d, ts, radius)?
        ));
        if w_r < 0.95 * nyq {
            // The larger loop gain at the mode, inner or cascade.
            let peak = inner_d(w_r).norm().max(casc_d(w_r).norm());
            let peak_db = 20.0 * peak.log10();
            let f_r = w_r / std::f64::consts::TAU;
            let notch_of = |depth_db: f64, width_hz: f64| FilterKind::Notch {
                centre_hz: f_r,
                depth_db,
                width_hz,
            };
            // The smallest gain margin of the two loops with a notch on the command
            // (None: a loop unstable).
            let grid = sampled_grid(ts)?;
            let min_gm = |notch: FilterKind<f64>| -> Result<Option<f64>, DesignError> {
                let mut chain = *filters[0];
                if let Some(slot) = chain.stages.iter_mut().find(|s| s.is_none()) {
                    *slot = Some(notch);
                }
                let coeffs = loops::chain_coeffs(&chain, ts)?;
                let n_new = |w: f64| loops::chain_freq_response(&coeffs, ts, w);
                let f = [&chain, filters[1]];
                let ri = loops::rate_loops_filtered(&plant, gyro, [ikp, iki], None, f, timing)?
                    .pole_radius();
                if ri >= 1.0 || casc_r(ki, f)? >= 1.0 {
                    return Ok(None);
                }
                let gm = |l: &dyn Fn(f64) -> Complex<f64>| {
                    LoopFigures::of(l, &grid, true)
                        .gain_margin
                        .unwrap_or(f64::INFINITY)
                };
                let inner_new = |w: f64| {
                    loops::pi_freq_response(ikp, iki, ts, w) * n_new(w) * p_tach.freq_response(w)
                };
                let casc_new = |w: f64| casc_with(kp, ki, &n_new, &ng, w);
                Ok(Some(gm(&inner_new).min(gm(&casc_new))))
            };
            // Widths from the mode's own 2 zeta f_r up to +-20 % of the centre;
            // depths from the loop gain at the mode + 6 dB up to 40 dB in 4 dB
            // steps: the first (narrowest, shallowest) pair with a 6 dB gain
            // margin on both loops, else the one with the largest margin.
            let start = (peak_db + 6.0).clamp(6.0, 40.0);
            let mode_width = 2.0 * m.damping_ratio() * f_r;
            let mut best: Option<(f64, f64, f64)> = None;
            'search: for frac in [0.1, 0.2, 0.4] {
                let width = (frac * f_r).max(mode_width);
                let mut d = start;
                while d <= 40.0 {
                    if let Some(g) = min_gm(notch_of(d, width))? {
                        if best.is_none_or(|b| g > b.2) {
                            best = Some((d, width, g));
                        }
                        if g >= 2.0 {
                            break 'search;
                        }
                    }
                    d += 4.0;
                }
            }
            let (depth_db, width_hz, _) = best.unwrap_or((40.0, 0.4 * f_r, 0.0));
            let notch = notch_of(depth_db, width_hz);
            notes.push(format!(
                "proposed notch: centre_hz = {f_r:.2} (the resonance), depth_db = {depth_db:.1} (loop gain {peak_db:+.1} dB there), width_hz = {width_hz:.2}: the narrowest width of 0.1, 0.2, 0.4 f_r (at least 2 zeta f_r) and the shallowest depth from {start:.1} to 40 dB giving both loops a 6 dB gain margin (else the largest margin found)"
            ));
            for (place, idx) in [("command", 0usize), ("gyro", 1)] {
                let mut chain = *filters[idx];
                let Some(slot) = chain.stages.iter_mut().find(|s| s.is_none()) else {
                    notes.push(format!(
                        "no free filter stage on the {place} for the proposed notch"
                    ));
                    continue;
                };
                *slot = Some(notch);
                let coeffs = loops::chain_coeffs(&chain, ts)?;
                let n_new = |w: f64| loops::chain_freq_response(&coeffs, ts, w);
                let mut f = filters;
                f[idx] = &chain;
                let r_new = casc_r(ki, f)?;
                let text = if idx == 0 {
                    let inner_new = |w: f64| {
                        loops::pi_freq_response(ikp, iki, ts, w)
                            * n_new(w)
                            * p_tach.freq_response(w)
                    };
                    let ri = loops::rate_loops_filtered(&plant, gyro, [ikp, iki], None, f, timing)?
                        .pole_radius();
                    format!(
                        "inner loop {}; cascade {}",
                        margin_text(inner_new, ts, ri)?,
                        margin_text(|w| casc_with(kp, ki, &n_new, &ng, w), ts, r_new)?
                    )
                } else {
                    format!(
                        "inner loop unchanged; cascade {}",
                        margin_text(|w| casc_with(kp, ki, &nc, &n_new, w), ts, r_new)?
                    )
                };
                notes.push(format!("with the proposed notch on the {place}: {text}"));
            }
        } else {
            notes.push(format!(
                "the resonance {:.1} Hz is above 0.95 x Nyquist: no notch proposed (it aliases; raise the control rate)",
                w_r / std::f64::consts::TAU
            ));
        }
    }
    let cascade = analysis(
        "cascade_as_built",
        "outer PI around the exact closed inner loop and the gyro on the load, with the axis's mode and filters: C_o N_g C_i N_c P_gyro / (1 + C_i N_c P_tach), broken at the rate reference",
        &casc_c,
        casc_d,
        ts,
        radius,
        Some(region),
        Some(region_s),
        notes,
    )?;
    let as_run = loops::SampledOuterLoop::new(&plant, gyro, Some([ikp, iki]), filters, timing, &g)?;
    Ok((vec![inner, outer, cascade], as_run))
}

/// The rate plant of `axis` for its rate and gyro loops: rigid `K/(s + a)`
/// (`pp`, eq. 6) or, with a structural mode, [`RatePlant::two_mass`] with the
/// load inertia `load_inertia_kg_m2`.
fn rate_plant_of(
    axis: &AxisParams,
    pp: &paper::PositionPlant,
    load_inertia_kg_m2: f64,
) -> RatePlant {
    match &axis.resonance {
        None => RatePlant::rigid(pp.a, pp.k),
        Some(res) => RatePlant::two_mass(
            axis.drive.axis_torque_per_volt(),
            [res.motor_inertia_kg_m2, load_inertia_kg_m2],
            axis.friction.viscous_min(),
            [res.stiffness_nm_per_rad, res.damping_nm_s_per_rad],
            res.tachometer == azel_plant::SensorSide::Motor,
        ),
    }
}

/// The friction-compensation PI of an axis with a structural mode or filters:
/// continuous on the (14) model `g` (rigid, no filters), sampled as run
/// (`as_run`: the two-mass plant and the filters), the sampled region by the
/// closed-loop poles of `as_run`.
fn friction_comp_as_run(
    g: &GyroLoop,
    as_run: &loops::SampledOuterLoop,
    kp: f64,
    ki: f64,
    timing: Timing,
) -> Result<LoopAnalysis, DesignError> {
    use crate::map::SampledPiLoop;
    let lc = g.loop_tf(kp, ki)?;
    let region = RegionCheck::new("eq. (14)", kp, ki, g.ki_max(kp));
    let region_s = RegionCheck::new(
        "numeric (sampled closed-loop poles, as run)",
        kp,
        ki,
        ki_limit(
            |k| as_run.is_stable(kp, k),
            g.ki_max(kp).unwrap_or(ki.max(1.0)),
        ),
    );
    analysis(
        "friction_comp",
        "friction-compensation PI on the gyro rate: (K_p + K_i/s) K/(s + a) x gyro (4), (14) on the raw plant; sampled around the axis's rate plant (two-mass when it has a mode) with its filters",
        &lc,
        |w| as_run.loop_freq_response(kp, ki, w),
        timing.sample_time_s,
        as_run.closed_loop(kp, ki)?.pole_radius(),
        Some(region),
        Some(region_s),
        vec!["sampled model around the axis's rate plant with its mode and filters; the continuous model is the rigid (14) loop without filters".to_string()],
    )
}

/// The report of one axis.
///
/// # Errors
/// A [`DesignError`] naming the parameter when the plant, gyro or gains are not
/// physical (e.g. zero inertia, negative gains) or a loop cannot be analysed.
pub fn axis_report(
    name: &'static str,
    axis: &AxisParams,
    j_max_kg_m2: f64,
    gyro: &GyroParams,
    position: &PositionGains<f64>,
    inertial: InertialGains<'_>,
    timing: Timing,
) -> Result<AxisReport, DesignError> {
    let none = FilterChainConfig::default();
    axis_report_with(
        name,
        axis,
        j_max_kg_m2,
        gyro,
        position,
        inertial,
        timing,
        AxisDynamics {
            load_inertia_kg_m2: j_max_kg_m2,
            command: &none,
            gyro: &none,
        },
    )
}

/// What the rate loops of an axis see beyond the rigid plant: the load inertia
/// of a two-mass axis (`axis.resonance`) and the controller's filters.
#[derive(Debug, Clone, Copy)]
pub struct AxisDynamics<'a> {
    /// The load's largest inertia (the two-mass model's `J_l`), kg m^2.
    pub load_inertia_kg_m2: f64,
    /// The filters on the axis's command.
    pub command: &'a FilterChainConfig<f64>,
    /// The filters on the axis's gyro.
    pub gyro: &'a FilterChainConfig<f64>,
}

/// [`axis_report`] with the axis's structural mode and filters in its rate
/// loops (the inner PI and the cascade as built, sampled: [`cascade_loops_with`]).
///
/// # Errors
/// As [`axis_report`].
#[allow(clippy::too_many_arguments)] // axis_report's inputs and the dynamics, named
pub fn axis_report_with(
    name: &'static str,
    axis: &AxisParams,
    j_max_kg_m2: f64,
    gyro: &GyroParams,
    position: &PositionGains<f64>,
    inertial: InertialGains<'_>,
    timing: Timing,
    dynamics: AxisDynamics<'_>,
) -> Result<AxisReport, DesignError> {
    // The axis's current loop in series with its motor torque, in every sampled loop.
    let timing = timing.with_current_loop(axis.actuator.current_loop_bandwidth_hz)?;
    let r = axis.drive.gear_ratio;
    let kt = axis.drive.torque_constant_nm_per_v;
    let fv = axis.friction.viscous_min();
    let pp = paper::position_plant(r, kt, j_max_kg_m2, fv)?;
    let vp = paper::velocity_plant(r, kt, j_max_kg_m2, fv)?;
    let position_dynamics = match &axis.resonance {
        None if dynamics.command.is_empty() => None,
        None => Some(PositionDynamics {
            plant: RatePlant::rigid(pp.a, pp.k),
            encoder_on_motor: false,
            command: dynamics.command,
        }),
        Some(res) => Some(PositionDynamics {
            plant: RatePlant::two_mass(
                axis.drive.axis_torque_per_volt(),
                [res.motor_inertia_kg_m2, dynamics.load_inertia_kg_m2],
                fv,
                [res.stiffness_nm_per_rad, res.damping_nm_s_per_rad],
                res.tachometer == azel_plant::SensorSide::Motor,
            ),
            encoder_on_motor: res.encoder == azel_plant::SensorSide::Motor,
            command: dynamics.command,
        }),
    };
    let mut loops: Vec<LoopAnalysis> =
        position_loops(&pp, position, timing, position_dynamics.as_ref())?.into();
    let rigid = axis.resonance.is_none() && dynamics.command.is_empty() && dynamics.gyro.is_empty();
    let mut gyro_loop_as_run = None;
    match inertial {
        InertialGains::Cascade(c) if rigid => {
            loops.extend(cascade_loops(&vp, c, gyro, timing)?);
        }
        InertialGains::Cascade(c) => {
            let (l, as_run) = cascade_loops_with(axis, &vp, c, gyro, timing, &dynamics)?;
            loops.extend(l);
            gyro_loop_as_run = Some(as_run);
        }
        InertialGains::FrictionCompensation(f) => {
            let g = GyroLoop::new(pp.k, pp.a, gyro.natural_frequency_rad_s(), gyro.damping)?;
            let (kp, ki) = (f.kp_v_s_per_rad, f.ki_v_per_rad);
            if rigid {
                loops.push(eq14_loop(
                    "friction_comp",
                    "friction-compensation PI on the gyro rate: (K_p + K_i/s) K/(s + a) x gyro (4), (14) on the raw plant",
                    &g,
                    kp,
                    ki,
                    timing,
                    vec![],
                )?);
            } else {
                let plant = rate_plant_of(axis, &pp, dynamics.load_inertia_kg_m2);
                let as_run = loops::SampledOuterLoop::new(
                    &plant,
                    gyro,
                    None,
                    [dynamics.command, dynamics.gyro],
                    timing,
                    &g,
                )?;
                loops.push(friction_comp_as_run(&g, &as_run, kp, ki, timing)?);
                gyro_loop_as_run = Some(as_run);
            }
        }
    }
    let f = &axis.friction;
    let mut hunting = Vec::new();
    for (direction, side) in [("positive", &f.positive), ("negative", &f.negative)] {
        let s = StictionSide {
            f_s_nm: side.static_nm,
            f_c_nm: side.coulomb_nm,
        };
        if s.f_s_nm <= s.f_c_nm {
            continue;
        }
        let zeta = paper::slip_damping_ratio(
            j_max_kg_m2,
            side.viscous_nm_s_per_rad,
            r,
            kt,
            position.kp_fine_v_per_rad,
            position.kd_fine_v_s_per_rad,
        )?;
        let estimate = paper::hunting_estimate(
            s,
            r,
            kt,
            position.kp_fine_v_per_rad,
            position.ki_fine_v_per_rad_s,
            zeta,
        )?;
        let refined = crate::hunting::hunting_refined(
            s,
            r,
            kt,
            j_max_kg_m2,
            side.viscous_nm_s_per_rad,
            position.kp_fine_v_per_rad,
            position.ki_fine_v_per_rad_s,
            position.kd_fine_v_s_per_rad,
        )?;
        hunting.push(HuntingPrediction {
            refined,
            direction,
            f_s_nm: s.f_s_nm,
            f_c_nm: s.f_c_nm,
            slip_damping: zeta,
            estimate,
        });
    }
    Ok(AxisReport {
        axis: name,
        current_loop_bandwidth_hz: timing.current_loop_bandwidth_hz,
        position_plant: pp,
        velocity_plant: vp,
        loops,
        hunting,
        gyro_loop_as_run,
    })
}

/// The inertial-mode gains of one axis, whichever law is configured.
#[derive(Debug, Clone, Copy)]
pub enum InertialGains<'a> {
    /// The cascade of Fig. 4.
    Cascade(&'a azel_control::CascadeGains<f64>),
    /// The single loop with friction compensation.
    FrictionCompensation(&'a azel_control::FrictionCompGains<f64>),
}

/// The report of both axes for `config` (gains as run), on `plant` with `gyro`.
///
/// # Errors
/// As [`axis_report`]; [`DesignError::SampleTimeMismatch`] when
/// `config.sample_time_s` is not the timing's.
///
/// # Example
///
/// ```
/// use azel_design::design::{paper_design, DesignTargets, InertialChoice};
/// use azel_design::report::platform_report;
/// use azel_design::tf::Timing;
/// use azel_plant::{sensors::GyroParams, FrictionModel, PlatformParams};
///
/// let plant = PlatformParams::paper(FrictionModel::Static);
/// let gyro = GyroParams::default();
/// let timing = Timing::new(1e-3, 1e-4)?;
/// let d = paper_design(&plant, &gyro, &DesignTargets::default(), timing)?;
/// let cfg = d.platform_config(InertialChoice::Cascade);
/// let r = platform_report(&plant, &gyro, &cfg, timing)?;
/// let casc = r.axes[0].loops.iter().find(|l| l.name == "cascade_as_built").unwrap();
/// // Sampling costs phase margin.
/// assert!(casc.phase_margin_loss_deg.unwrap() > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn platform_report(
    plant: &PlatformParams,
    gyro: &GyroParams,
    config: &PlatformConfig<f64>,
    timing: Timing,
) -> Result<PlatformReport, DesignError> {
    plant.validate().map_err(|_| DesignError::Infeasible {
        name: "plant",
        value: f64::NAN,
        reason: "the platform parameters are not physical (PlatformParams::validate)",
    })?;
    if config.sample_time_s != timing.sample_time_s {
        return Err(DesignError::SampleTimeMismatch {
            left_s: config.sample_time_s,
            right_s: timing.sample_time_s,
        });
    }
    let j_max = plant.rigid_max_inertia_kg_m2();
    let one = |i: usize| {
        let inertial = match &config.inertial {
            InertialLaw::Cascade(c) => InertialGains::Cascade(&c[i]),
            InertialLaw::FrictionCompensation(f) => InertialGains::FrictionCompensation(&f[i]),
        };
        axis_report_with(
            crate::design::AXES[i],
            plant.axes()[i],
            j_max[i],
            gyro,
            &config.position[i],
            inertial,
            timing,
            AxisDynamics {
                load_inertia_kg_m2: plant.inertia.max_kg_m2()[i],
                command: &config.filters.command[i],
                gyro: &config.filters.gyro[i],
            },
        )
    };
    // The axes are independent: analysed on two threads, in axis order, the
    // azimuth's error reported first.
    let (az, el) = std::thread::scope(|sc| {
        let el = sc.spawn(|| one(1));
        let az = one(0);
        (
            az,
            el.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
        )
    });
    let axes = vec![az?, el?];
    Ok(PlatformReport {
        sample_time_s: timing.sample_time_s,
        computation_delay_s: timing.computation_delay_s,
        axes,
        jitter_worst_case: None,
    })
}

impl PlatformReport {
    /// This report with [`PlatformReport::jitter_worst_case`] filled in: every
    /// loop analysed again (same plant, gyro and gains) with the computation delay
    /// `min(d + jitter_bound_s, T)`.
    ///
    /// # Errors
    /// As [`platform_report`].
    pub fn at_worst_case_delay(
        mut self,
        plant: &PlatformParams,
        gyro: &GyroParams,
        config: &PlatformConfig<f64>,
        timing: Timing,
        jitter_bound_s: f64,
    ) -> Result<Self, DesignError> {
        let delay_s = (timing.computation_delay_s + jitter_bound_s).min(timing.sample_time_s);
        let worst = platform_report(plant, gyro, config, timing.with_delay(delay_s)?)?;
        let mut loops = Vec::new();
        for (a, w) in self.axes.iter().zip(&worst.axes) {
            for (l, lw) in a.loops.iter().zip(&w.loops) {
                loops.push(WorstCaseLoop {
                    axis: a.axis,
                    name: l.name,
                    stable: lw.sampled.stable,
                    phase_margin_deg: lw.sampled.phase_margin_deg,
                    nominal_phase_margin_deg: l.sampled.phase_margin_deg,
                });
            }
        }
        self.jitter_worst_case = Some(JitterWorstCase {
            jitter_bound_s,
            delay_s,
            loops,
        });
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{DesignTargets, InertialChoice, paper_design};

    /// The default timing: 1 kHz, 0.1 ms computation delay.
    fn timing() -> Timing {
        Timing::new(1e-3, 1e-4).unwrap()
    }
    use azel_plant::FrictionModel;

    fn paper_report(law: InertialChoice) -> PlatformReport {
        let plant = PlatformParams::paper(FrictionModel::Static);
        let gyro = GyroParams::default();
        let d = paper_design(&plant, &gyro, &DesignTargets::default(), timing()).unwrap();
        platform_report(&plant, &gyro, &d.platform_config(law), timing()).unwrap()
    }

    #[test]
    fn numeric_ki_limit_matches_eq14_closed_form() {
        // Independent truths: the closed form (14) and the roots of the characteristic polynomial.
        let g = GyroLoop::new(3.5, 0.95, 2.0 * std::f64::consts::PI * 20.0, 0.7).unwrap();
        for kp in [0.5, 2.0, 5.0, 10.0] {
            let exact = g.ki_max(kp).unwrap();
            let numeric = ki_limit(
                |ki| g.char_poly(kp, ki).roots().is_ok_and(|r| stable_c(&r)),
                1.0,
            )
            .unwrap();
            assert!(
                (numeric / exact - 1.0).abs() < 1e-5,
                "kp {kp}: {numeric} vs {exact}"
            );
        }
    }

    #[test]
    fn fine_pid_numeric_bound_matches_routh() {
        // PID around K/(s(s+a)): s^3 + (a + K K_d) s^2 + K K_p s + K K_i, stable iff K_i < K_p (a + K K_d).
        let (k, a, kp, kd) = (4.0, 1.5, 20.0, 0.8);
        let numeric = ki_limit(
            |ki| {
                Tf::from_desc(&[k * kd, k * kp, k * ki], &[1.0, a, 0.0, 0.0])
                    .unwrap()
                    .closed_loop_poles()
                    .is_ok_and(|p| stable_c(&p))
            },
            1.0,
        )
        .unwrap();
        let routh = kp * (a + k * kd);
        assert!((numeric / routh - 1.0).abs() < 1e-5, "{numeric} vs {routh}");
    }

    #[test]
    fn paper_design_is_stable_and_inside_everywhere() {
        for law in [
            InertialChoice::Cascade,
            InertialChoice::FrictionCompensation,
        ] {
            let r = paper_report(law);
            for a in &r.axes {
                for l in &a.loops {
                    assert!(l.continuous.stable, "{} {}", a.axis, l.name);
                    assert!(
                        l.sampled.stable,
                        "{} {} radius {}",
                        a.axis, l.name, l.sampled_pole_radius
                    );
                    assert!(
                        l.sampled.phase_margin_deg.is_some(),
                        "{} {}",
                        a.axis,
                        l.name
                    );
                }
                assert!(!a.hunting.is_empty());
            }
            assert!(r.outside_points().is_empty(), "{:?}", r.outside_points());
        }
    }

    #[test]
    fn sampled_margins_approach_continuous_as_rate_grows() {
        let plant = PlatformParams::paper(FrictionModel::Static);
        let gyro = GyroParams::default();
        let d = paper_design(&plant, &gyro, &DesignTargets::default(), timing()).unwrap();
        let mut cfg = d.platform_config(InertialChoice::Cascade);
        let mut last = f64::INFINITY;
        for ts in [1e-3, 1e-4, 1e-5] {
            cfg.sample_time_s = ts;
            let tm = Timing::new(ts, 0.1 * ts).unwrap();
            let r = platform_report(&plant, &gyro, &cfg, tm).unwrap();
            let l = r.axes[0]
                .loops
                .iter()
                .find(|l| l.name == "cascade_as_built")
                .unwrap();
            let loss = l.phase_margin_loss_deg.unwrap();
            assert!(
                loss > 0.0 && loss < last,
                "ts {ts}: loss {loss} after {last}"
            );
            last = loss;
        }
        assert!(last < 0.2, "at 100 kHz the loss is {last} deg");
    }

    #[test]
    fn design_point_outside_is_flagged_not_an_error() {
        let plant = PlatformParams::paper(FrictionModel::Static);
        let gyro = GyroParams::default();
        let d = paper_design(&plant, &gyro, &DesignTargets::default(), timing()).unwrap();
        let mut cfg = d.platform_config(InertialChoice::FrictionCompensation);
        let InertialLaw::FrictionCompensation(f) = &mut cfg.inertial else {
            unreachable!()
        };
        let ratio = d.axes[0].checks.friction_comp_design.ki_ratio;
        f[0].ki_v_per_rad *= 2.0 / ratio;
        let r = platform_report(&plant, &gyro, &cfg, timing()).unwrap();
        let out = r.outside_points();
        assert!(
            out.iter().any(|(a, l, c)| *a == "azimuth"
                && *l == "friction_comp"
                && (c.ki_ratio - 2.0).abs() < 1e-9
                && c.method == "eq. (14)"),
            "{out:?}"
        );
        let l = r.axes[0]
            .loops
            .iter()
            .find(|l| l.name == "friction_comp")
            .unwrap();
        assert!(!l.continuous.stable && !l.sampled.stable);
    }
}
