//! Identification of each axis's inertia and friction from logs.
//!
//! **Model.** One axis at a time, the other at rest (its coupling terms in eq. (2)
//! then vanish): `J a = R K_tau u - F(v)` with, per direction of motion, the
//! Stribeck curve (3) `F(v) = sgn(v) [F_c + (F_s - F_c) exp(-B |v|) + F_v |v|]` and,
//! for LuGre (16), the bristle parameters `sigma_0`, `sigma_1` of presliding.
//! `J` is the effective inertia at the logged elevation. The drive constant
//! `R K_tau` and the amplifier limit are taken from the nominal plant (datasheet
//! values; they cannot be separated from `J` and the friction by a log).
//!
//! **Estimates, in order.**
//! 1. *Noise and motion.* The rate noise `sigma_v` is the median absolute sample
//!    difference over `0.6745 sqrt(2)` (robust to motion); a sample moves when
//!    `|v| > max(6 sigma_v, 1e-4 rad/s)`. A *sliding run* is a maximal stretch of
//!    moving samples of one sign whose drive torque reached 0.9 of the breakaway
//!    torque in that direction (presliding wiggles never do).
//! 2. *Breakaway* (detection): where the axis starts to move after 0.2 s at rest
//!    under a ramping command (no jump in the last 0.1 s); under LuGre, moving
//!    means above 1 mrad/s at least (presliding creep is slower). The torque there
//!    starts the fits; it reads `F_s` late (the rate leaves the noise some
//!    milliseconds after the onset) and, under LuGre, low (presliding creep
//!    slips the axis below `F_s`).
//! 3. *Steady friction curve* (`F_c`, `F_v`): plateaus of constant command at least
//!    0.5 s long whose last 30 % slides at a settled speed give points
//!    `(v, R K_tau u) = (v, F(v))`; a straight line per direction (linear regression)
//!    gives `F_c` and `F_v`, the initial estimates.
//! 4. *Integral equation error.* The rigid-body equation integrated over a window
//!    `[t_s, t_e]` of a sliding run, `J (v_e - v_s) + int F(v) dt - int R K_tau u dt = 0`,
//!    needs no differentiated signal: the drive integral is exact for the held
//!    command, the friction integral is the trapezoid of `F` at the measured rates.
//!    Windows are 20 samples long and share no sample, so their rate noise is
//!    independent. With `F_s` fixed and `B` given, the equation is linear in `J`,
//!    `F_c`, `F_v`: the linear solution at the best `B` of a logarithmic grid (10 to
//!    10^5 s/rad), with `F_c`, `F_v` from the steady line where it exists, is the
//!    initial estimate; then Levenberg-Marquardt refines
//!    `[J, F_v+, F_c+, ln B+, F_v-, F_c-, ln B-]` on all windows of all logs, with the
//!    covariance `s^2 (J^T J)^-1` at the optimum and Student t quantiles. Under
//!    LuGre each run's first `6 F_s / sigma_0` of travel is left out (the bristles
//!    cross over there and the friction is not yet the steady curve).
//!    *Azimuth at several elevations:* the equation is that of the momentum,
//!    `Delta(J_psi(theta) v)` with `J_psi = J + (I_xx2 - I_zz2)(sin^2 theta - m)`
//!    (`m` the windows' mean `sin^2`); where `sin^2 theta` spans at least
//!    [`SPLIT_MIN_SIN2_RANGE`], `I_xx2 - I_zz2` is an eighth parameter
//!    ([`InertiaSplit`]).
//! 5. *`F_s` by the model's own dynamics*, with step 4's values: static law, the
//!    onset of each breakaway that best reproduces the logged rate
//!    (module `breakaway`), located twice: step 4's first `B` was fitted at the
//!    detected (late, high) `F_s`, its Stribeck drop too steep, and the onsets it
//!    locates late (+0.09 % on 20 random plants); step 4 at the located `F_s`
//!    gives the `B` of the second location; LuGre, `F_s+-`, `sigma_0`, `sigma_1` and `B+-` by
//!    output error on the breakaway ramps and the presliding stretches
//!    (module `lugre`). Step 4 runs again at the new `F_s` (its `J`, `F_c`, `F_v`
//!    are reported; under LuGre, `B` is the output error's).
//!
//! A parameter is *excited* when its relative confidence half-width is below 50 %
//! (`B`, fitted as `ln B`: when its interval spans less than a factor 1.25 either way);
//! one that is not is reported with `excited = false`, and one the logs cannot
//! determine at all is an error naming the experiment that would excite it.

use azel_plant::{AXIS_NAMES, FrictionModel, PlatformParams, StribeckSide};
use serde::Serialize;

use crate::IdentifyError;
use crate::fit::{self, Residuals};
use crate::log::{Log, RateSource};
use crate::{breakaway, lugre};

/// Which friction law to identify.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Static Stribeck curve (3): `J`, `F_v`, `F_c`, `F_s`, `B` per direction.
    Static,
    /// LuGre (16): the same and `sigma_0`, `sigma_1`.
    Lugre,
}

/// Identification settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The friction law to identify.
    pub model: Model,
    /// Which axes to identify (`[azimuth, elevation]`).
    pub axes: [bool; 2],
    /// The nominal plant: drive constants and amplifier limits (used as they are),
    /// inertia split (the azimuth's fixed parts), parameters not identified.
    pub nominal: PlatformParams,
    /// Confidence level of the intervals (e.g. 0.95).
    pub confidence: f64,
}

/// One estimated parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// The estimate (SI, the field's unit).
    pub value: f64,
    /// Its standard error (`None` when the data do not give one).
    pub std_error: Option<f64>,
    /// Lower end of the confidence interval.
    pub low: Option<f64>,
    /// Upper end of the confidence interval.
    pub high: Option<f64>,
    /// Degrees of freedom of the interval's t quantile.
    pub dof: Option<usize>,
    /// Whether the logs excite it (relative half-width below 50 %).
    pub excited: bool,
}

impl Estimate {
    pub(crate) fn from_se(value: f64, se: f64, dof: usize, level: f64) -> Self {
        if !se.is_finite() || dof == 0 {
            return Estimate {
                value,
                std_error: None,
                low: None,
                high: None,
                dof: None,
                excited: false,
            };
        }
        let h = fit::t_quantile(level, dof) * se;
        Estimate {
            value,
            std_error: Some(se),
            low: Some(value - h),
            high: Some(value + h),
            dof: Some(dof),
            excited: h < 0.5 * value.abs(),
        }
    }

    /// For `B`, fitted as `ln B` within `[0, 14]` (see `Sliding::friction_integral`).
    fn from_log_se(ln_value: f64, se: f64, dof: usize, level: f64) -> Self {
        Self::from_ln_se(ln_value.clamp(0.0, 14.0), se, dof, level)
    }

    /// For a parameter fitted as `ln p`: the interval is mapped through `exp`.
    /// Excited: the interval spans less than a factor 1.25 either way.
    fn from_ln_se(ln_value: f64, se: f64, dof: usize, level: f64) -> Self {
        let value = ln_value.exp();
        if !se.is_finite() || dof == 0 {
            return Estimate::from_se(value, f64::INFINITY, 0, level);
        }
        let h = fit::t_quantile(level, dof) * se;
        Estimate {
            value,
            std_error: Some(value * se),
            low: Some((ln_value - h).exp()),
            high: Some((ln_value + h).exp()),
            dof: Some(dof),
            excited: h < 0.22,
        }
    }

    /// Whether `x` lies in the interval.
    pub fn covers(&self, x: f64) -> Option<bool> {
        Some(self.low? <= x && x <= self.high?)
    }
}

/// The Stribeck curve of one direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SideEstimate {
    /// `F_v`, N m s/rad.
    pub viscous_nm_s_per_rad: Estimate,
    /// `F_c`, N m.
    pub coulomb_nm: Estimate,
    /// `F_s`, N m.
    pub static_nm: Estimate,
    /// `B`, s/rad.
    pub stribeck_s_per_rad: Estimate,
}

impl SideEstimate {
    /// The values as the plant's type.
    pub fn side(&self) -> StribeckSide {
        StribeckSide {
            viscous_nm_s_per_rad: self.viscous_nm_s_per_rad.value,
            coulomb_nm: self.coulomb_nm.value,
            static_nm: self.static_nm.value.max(self.coulomb_nm.value),
            stribeck_s_per_rad: self.stribeck_s_per_rad.value,
        }
    }
}

/// A steady sliding point of the friction curve: speed and the torque that held it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyPoint {
    /// Signed speed, rad/s.
    pub rate_rad_s: f64,
    /// Signed drive torque, N m.
    pub torque_nm: f64,
}

/// A located breakaway.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakaway {
    /// The log.
    pub log: String,
    /// Onset time, s.
    pub t_s: f64,
    /// Signed drive torque at the onset, N m.
    pub torque_nm: f64,
    /// Index of the log among the axis's logs.
    #[serde(skip)]
    pub(crate) log_index: usize,
    /// Sample index of the detected motion (the first moving sample).
    #[serde(skip)]
    pub(crate) detected: usize,
}

/// The azimuth inertia split into the parts of eq. (2),
/// `J_psi(theta) = (I_zz1 + I_zz2) + (I_xx2 - I_zz2) sin^2 theta`.
///
/// Eq. (2) holds `I_zz1` and `I_zz2` only as their sum (in `J_psi`; the coupling
/// terms hold `I_xx2 - I_zz2`), so no log separates them: what logs at several
/// elevations determine is the sum and the difference. The written plant keeps
/// the nominal `I_zz2` and takes `I_zz1`, `I_xx2` from them; it moves exactly as
/// any other split with the same sum and difference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InertiaSplit {
    /// Whether the difference was determined (the logs' elevation varied enough).
    pub identifiable: bool,
    /// Why (or why not), for the reader.
    pub reason: String,
    /// `sin^2 theta` over the sliding windows, `[min, max]`.
    pub sin2_elevation_range: [f64; 2],
    /// `I_zz1 + I_zz2`, the azimuth inertia at zero elevation, kg m^2.
    pub izz1_plus_izz2_kg_m2: Option<Estimate>,
    /// `I_xx2 - I_zz2`, kg m^2.
    pub ixx2_minus_izz2_kg_m2: Option<Estimate>,
}

/// Everything identified about one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisIdentification {
    /// `azimuth` or `elevation`.
    pub axis: &'static str,
    /// Effective inertia at the logged elevation, kg m^2.
    pub inertia_kg_m2: Estimate,
    /// The mean elevation of the logs, rad (the azimuth inertia depends on it;
    /// with a split, the elevation whose `sin^2` is the windows' mean).
    pub at_elevation_rad: f64,
    /// The azimuth's inertia split (azimuth only).
    pub inertia_split: Option<InertiaSplit>,
    /// Positive direction.
    pub positive: SideEstimate,
    /// Negative direction (magnitudes).
    pub negative: SideEstimate,
    /// LuGre `sigma_0`, N m/rad (LuGre model only).
    pub sigma0_nm_per_rad: Option<Estimate>,
    /// LuGre `sigma_1`, N m s/rad (LuGre model only).
    pub sigma1_nm_s_per_rad: Option<Estimate>,
    /// Steady points of step 3 (initial estimates; figure data).
    pub steady_points: Vec<SteadyPoint>,
    /// Breakaways of step 2.
    pub breakaways: Vec<Breakaway>,
    /// Rate noise, rad/s.
    pub rate_noise_rad_s: f64,
    /// Motion threshold, rad/s.
    pub moving_threshold_rad_s: f64,
    /// Windows in the sliding fit.
    pub sliding_windows: usize,
    /// RMS window residual of the sliding fit, N m s.
    pub sliding_residual_rms_nm_s: f64,
    /// Samples of presliding stretches in the LuGre output-error fit.
    pub presliding_samples: usize,
    /// Where the rate came from, per log.
    pub rate_sources: Vec<RateSource>,
}

/// The per-log signals of one axis, SI, with the drive torque.
pub(crate) struct AxisData<'a> {
    pub log: &'a Log,
    pub t: &'a [f64],
    pub torque: Vec<f64>,
    pub command_v: &'a [f64],
    /// The log's elevation angle when this is the azimuth (its inertia depends on it).
    pub elevation: Option<&'a [f64]>,
    pub x: &'a [f64],
    pub v: &'a [f64],
}

/// A window of a sliding run.
#[derive(Debug, Clone, Copy)]
struct Window {
    log: usize,
    start: usize,
    end: usize,
    /// `+1` or `-1`.
    sign: f64,
    /// `int R K_tau u dt`, N m s.
    drive: f64,
    /// `v_e - v_s`, rad/s.
    dv: f64,
    /// `sin^2(theta)` at the window's start and end (azimuth; 0 for elevation).
    s2: [f64; 2],
    /// `(sin^2 theta_e - m) v_e - (sin^2 theta_s - m) v_s` with `m` the mean of
    /// `sin^2 theta` over the windows: the azimuth momentum's elevation part per
    /// unit `I_xx2 - I_zz2`, rad/s.
    dm: f64,
}

const WINDOW: usize = 20;
/// The range of `sin^2 theta` over the azimuth's sliding windows from which the
/// elevation part of its inertia is fitted (0.1: e.g. logs at 0 and 0.33 rad).
pub const SPLIT_MIN_SIN2_RANGE: f64 = 0.1;

/// What the sliding fit says about the azimuth inertia's dependence on elevation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SplitFit {
    /// `sin^2 theta` range over the windows.
    sin2: [f64; 2],
    /// Its mean.
    mean_sin2: f64,
    /// `I_xx2 - I_zz2`: estimate, standard error, dof (when fitted).
    difference: Option<(f64, f64, usize)>,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn not_excited(axis: usize, what: impl Into<String>, experiment: &str) -> IdentifyError {
    IdentifyError::NotExcited {
        axis: AXIS_NAMES[axis].into(),
        what: what.into(),
        experiment: experiment.into(),
    }
}

/// Identifies the requested axes from the logs (see the module doc).
pub fn identify(logs: &[Log], opts: &Options) -> Result<Vec<AxisIdentification>, IdentifyError> {
    if !(opts.confidence > 0.0 && opts.confidence < 1.0) {
        return Err(IdentifyError::invalid(
            "confidence",
            opts.confidence,
            "a level in (0, 1)",
        ));
    }
    let mut out = Vec::new();
    for axis in 0..2 {
        if !opts.axes[axis] {
            continue;
        }
        out.push(identify_axis(logs, axis, opts)?);
    }
    Ok(out)
}

/// Checks that no identified command saturates; returns each log's axis data.
fn axis_data<'a>(
    logs: &'a [Log],
    axis: usize,
    nominal: &PlatformParams,
) -> Result<Vec<AxisData<'a>>, IdentifyError> {
    let drive = nominal.axes()[axis].drive;
    let mut out = Vec::new();
    for log in logs {
        let Some(s) = &log.axes[axis] else { continue };
        let lim = drive.amplifier_limit_v;
        if let Some(k) = s.command_v.iter().position(|u| u.abs() >= lim) {
            return Err(IdentifyError::Saturated {
                log: log.name.clone(),
                row: k + 1,
                column: s.command_column.clone(),
                value: s.command_v[k],
                limit: lim,
            });
        }
        out.push(AxisData {
            log,
            t: &log.t_s,
            torque: s
                .command_v
                .iter()
                .map(|u| drive.axis_torque_per_volt() * u)
                .collect(),
            command_v: &s.command_v,
            elevation: if axis == 0 {
                log.axes[1].as_ref().map(|e| e.angle_rad.as_slice())
            } else {
                None
            },
            x: &s.angle_rad,
            v: &s.rate_rad_s,
        });
    }
    Ok(out)
}

fn identify_axis(
    logs: &[Log],
    axis: usize,
    opts: &Options,
) -> Result<AxisIdentification, IdentifyError> {
    let data = axis_data(logs, axis, &opts.nominal)?;
    if data.is_empty() {
        return Err(not_excited(
            axis,
            "no log holds this axis's command and angle",
            "full",
        ));
    }
    let samples: usize = data.iter().map(|d| d.t.len()).sum();
    if samples < 200 {
        return Err(not_excited(
            axis,
            format!("the logs hold {samples} samples, fewer than the 200 needed"),
            "full",
        ));
    }
    // Elevation during the logs (for the azimuth inertia).
    let mut el = Vec::new();
    for d in &data {
        if let Some(e) = &d.log.axes[1] {
            el.extend_from_slice(&e.angle_rad);
        }
    }
    let at_elevation_rad = if el.is_empty() {
        0.0
    } else {
        el.iter().sum::<f64>() / el.len() as f64
    };

    // 1. Noise and motion.
    let mut diffs = Vec::with_capacity(samples);
    for d in &data {
        diffs.extend(d.v.windows(2).map(|w| (w[1] - w[0]).abs()));
    }
    let noise = median(diffs) / (0.6745 * std::f64::consts::SQRT_2);
    let thr = (6.0 * noise).max(1e-4);

    // 2. Breakaways (detected; refined in step 4).
    // Under LuGre a ramp's presliding creep (`d tau/dt / sigma_0`, 6e-5 rad/s for
    // 60 N m/s on 1e6 N m/rad) passes a noise-free log's 1e-4 rad/s floor long
    // before breakaway, so nothing would look at rest before it: motion from rest
    // is counted from 1 mrad/s there (the breakaway only starts the output error).
    let thr_breakaway = match opts.model {
        Model::Static => thr,
        Model::Lugre => thr.max(1e-3),
    };
    let mut breakaways = find_breakaways(&data, thr_breakaway, opts.model == Model::Static);
    let lvl = opts.confidence;
    let mut fs_detected = [0.0; 2];
    for (i, sign) in [1.0, -1.0].into_iter().enumerate() {
        let vals: Vec<f64> = breakaways
            .iter()
            .filter(|b| b.torque_nm * sign > 0.0)
            .map(|b| b.torque_nm.abs())
            .collect();
        if vals.is_empty() {
            return Err(not_excited(
                axis,
                format!(
                    "no breakaway from rest under a slow ramp in the {} direction (F_s)",
                    if sign > 0.0 { "positive" } else { "negative" }
                ),
                "breakaway",
            ));
        }
        fs_detected[i] = vals.iter().sum::<f64>() / vals.len() as f64;
    }

    // 3. Steady points and the line per direction.
    let steady_points = steady_points(&data, thr);
    let init = steady_lines(&steady_points);
    // LuGre's presliding creep can pass the motion threshold below F_c (where no
    // steady sliding exists): the sliding fit's first pass starts at no less
    // than 1.05 F_c of the steady line.
    if opts.model == Model::Lugre {
        for (fs, line) in fs_detected.iter_mut().zip(&init) {
            if line[0].is_finite() {
                *fs = fs.max(1.05 * line[0]);
            }
        }
    }

    // 4. The sliding fit at the detected F_s; F_s (and LuGre's sigma_0, sigma_1)
    // by the model's own dynamics with the sliding fit's J, F_c, F_v, B; the
    // sliding fit again at that F_s.
    // LuGre: each run's first 6 g / sigma_0 of travel (three times the bristles'
    // crossing) is left out, at the nominal sigma_0 first, then at the fitted one.
    let skip = |fs: [f64; 2], sigma0: f64| match opts.model {
        Model::Static => 0.0,
        Model::Lugre => 6.0 * fs[0].max(fs[1]) / sigma0,
    };
    let sigma0_nominal = opts.nominal.axes()[axis].friction.lugre.sigma0_nm_per_rad;
    let (_, mut f0, mut split0) = sliding_fit(
        &data,
        axis,
        thr,
        fs_detected,
        &init,
        skip(fs_detected, sigma0_nominal),
    )?;
    // A detected F_s below the fitted F_c (LuGre creep where the steady line had
    // too few points to catch it): once more at 1.3 F_c.
    let fc0 = [f0.params[2], f0.params[5]];
    if opts.model == Model::Lugre && (0..2).any(|i| fs_detected[i] < 1.02 * fc0[i]) {
        for i in 0..2 {
            fs_detected[i] = fs_detected[i].max(1.3 * fc0[i]);
        }
        (_, f0, split0) = sliding_fit(
            &data,
            axis,
            thr,
            fs_detected,
            &init,
            skip(fs_detected, sigma0_nominal),
        )?;
    }
    let plant0 = axis_plant(
        &opts.nominal,
        axis,
        at_elevation_rad,
        &f0.params,
        fs_detected,
        None,
        split0.mean_sin2,
    );
    let (fs_est, sigma) = match opts.model {
        Model::Static => {
            // Twice: the first sliding fit's B was fitted at the detected F_s (late,
            // high), so its Stribeck drop `(F_s - F_c) B` is too steep and the onsets
            // it locates come late; the sliding fit at the located F_s gives the B
            // the second location uses.
            let locate_all = |plant: &PlatformParams, f: &fit::Fit, bs: &mut [Breakaway]| {
                let mut onsets = [Vec::new(), Vec::new()];
                for b in bs.iter_mut() {
                    let sign = b.torque_nm.signum();
                    let d = &data[b.log_index];
                    let ln_b_se = f.std_errors[if sign > 0.0 { 3 } else { 6 }];
                    let located = breakaway::locate(plant, axis, d, b.detected, sign, ln_b_se, lvl);
                    if let Some(o) = located {
                        b.t_s = d.t[o.index];
                        b.torque_nm = o.torque_nm;
                        onsets[usize::from(sign < 0.0)].push(o);
                    }
                }
                [0, 1].map(|i| {
                    breakaway::combine(&onsets[i], lvl).unwrap_or(Estimate::from_se(
                        fs_detected[i],
                        f64::INFINITY,
                        0,
                        lvl,
                    ))
                })
            };
            let detected = breakaways.clone();
            let first = locate_all(&plant0, &f0, &mut breakaways);
            let fs1 = [first[0].value, first[1].value];
            let (_, f1, split1) = sliding_fit(&data, axis, thr, fs1, &init, 0.0)?;
            let plant1 = axis_plant(
                &opts.nominal,
                axis,
                at_elevation_rad,
                &f1.params,
                fs1,
                None,
                split1.mean_sin2,
            );
            breakaways = detected;
            (locate_all(&plant1, &f1, &mut breakaways), None)
        }
        Model::Lugre => {
            let (fs_est, s0, s1, b, samples) = lugre_fit(
                &data,
                axis,
                thr,
                &plant0,
                fs_detected,
                &f0,
                &breakaways,
                lvl,
            )?;
            (fs_est, Some((s0, s1, b, samples)))
        }
    };
    let fs = [fs_est[0].value, fs_est[1].value];
    let sigma0_fitted = sigma.map_or(sigma0_nominal, |s| s.0.value);
    let (windows, f, split) = sliding_fit(&data, axis, thr, fs, &init, skip(fs, sigma0_fitted))?;
    let est = |i: usize| Estimate::from_se(f.params[i], f.std_errors[i], f.dof, lvl);
    let est_b = |i: usize| Estimate::from_log_se(f.params[i], f.std_errors[i], f.dof, lvl);
    // LuGre: B from the output-error fit (the model's own dynamics).
    let b_est = |i: usize| sigma.map_or(est_b(3 + 3 * i), |s| s.2[i]);
    let positive = SideEstimate {
        viscous_nm_s_per_rad: est(1),
        coulomb_nm: est(2),
        static_nm: fs_est[0],
        stribeck_s_per_rad: b_est(0),
    };
    let negative = SideEstimate {
        viscous_nm_s_per_rad: est(4),
        coulomb_nm: est(5),
        static_nm: fs_est[1],
        stribeck_s_per_rad: b_est(1),
    };
    let inertia = est(0);
    let (inertia_split, at_elevation_rad) = if axis == 0 {
        let (split, at) = inertia_split(&split, &inertia, lvl);
        (Some(split), at.unwrap_or(at_elevation_rad))
    } else {
        (None, at_elevation_rad)
    };
    let (sigma0, sigma1, presliding_samples) = match sigma {
        Some((s0, s1, _, n)) => (Some(s0), Some(s1), n),
        None => (None, None, 0),
    };
    Ok(AxisIdentification {
        axis: AXIS_NAMES[axis],
        inertia_kg_m2: inertia,
        at_elevation_rad,
        inertia_split,
        positive,
        negative,
        sigma0_nm_per_rad: sigma0,
        sigma1_nm_s_per_rad: sigma1,
        steady_points,
        breakaways,
        rate_noise_rad_s: noise,
        moving_threshold_rad_s: thr,
        sliding_windows: windows.len(),
        sliding_residual_rms_nm_s: f.rms,
        presliding_samples,
        rate_sources: data
            .iter()
            .filter_map(|d| d.log.axes[axis].as_ref().map(|s| s.rate_source))
            .collect(),
    })
}

/// The azimuth's [`InertiaSplit`] from the sliding fit, and the elevation its
/// effective inertia is at when split.
fn inertia_split(s: &SplitFit, j: &Estimate, level: f64) -> (InertiaSplit, Option<f64>) {
    let [lo, hi] = s.sin2;
    let range = format!("sin^2(elevation) over the sliding windows spans {lo:.3} to {hi:.3}");
    let not = |reason: String| InertiaSplit {
        identifiable: false,
        reason,
        sin2_elevation_range: s.sin2,
        izz1_plus_izz2_kg_m2: None,
        ixx2_minus_izz2_kg_m2: None,
    };
    let Some((d, se_d, dof)) = s.difference else {
        return (
            not(format!(
                "{range}, less than {SPLIT_MIN_SIN2_RANGE}: only the effective inertia at the \
                 logged elevation is determined; log the azimuth experiments at two \
                 elevations or more (e.g. 0 and 0.8 rad) to split it"
            )),
            None,
        );
    };
    let diff = Estimate::from_se(d, se_d, dof, level);
    // J at the mean sin^2 is the fitted J; the sum at zero elevation is
    // J - D mean (the centred regressor leaves the two nearly uncorrelated).
    let se_sum = j.std_error.map_or(f64::INFINITY, |se| {
        (se * se + (s.mean_sin2 * se_d).powi(2)).sqrt()
    });
    let sum = Estimate::from_se(j.value - d * s.mean_sin2, se_sum, dof, level);
    let at = s.mean_sin2.clamp(0.0, 1.0).sqrt().asin();
    let identifiable = diff.low.zip(diff.high).is_some_and(|(l, h)| {
        let scale = sum.value.abs().max(d.abs());
        h - l < 0.2 * scale
    });
    let reason = if identifiable {
        format!(
            "{range}: eq. (2) determines I_zz1 + I_zz2 and I_xx2 - I_zz2 (and I_yy2, from the \
             elevation axis); it holds I_zz1 and I_zz2 only as their sum, so the written plant \
             keeps the nominal I_zz2"
        )
    } else {
        format!(
            "{range}, but I_xx2 - I_zz2 is not determined (its interval is wider than 20 % of \
             the inertia): log the azimuth experiments at elevations further apart"
        )
    };
    (
        InertiaSplit {
            identifiable,
            reason,
            sin2_elevation_range: s.sin2,
            izz1_plus_izz2_kg_m2: Some(sum),
            ixx2_minus_izz2_kg_m2: Some(diff),
        },
        Some(at),
    )
}

/// Step 3's straight line per direction, `[side][F_c, F_v]` (`NAN` with fewer than
/// two points in a direction).
fn steady_lines(points: &[SteadyPoint]) -> [[f64; 2]; 2] {
    let mut init = [[f64::NAN; 2]; 2];
    for (i, sign) in [1.0, -1.0].into_iter().enumerate() {
        let pts: Vec<&SteadyPoint> = points
            .iter()
            .filter(|p| p.rate_rad_s * sign > 0.0)
            .collect();
        if pts.len() >= 2 {
            let mut a = vec![1.0; pts.len()];
            a.extend(pts.iter().map(|p| p.rate_rad_s.abs()));
            let b: Vec<f64> = pts.iter().map(|p| p.torque_nm.abs()).collect();
            let f = fit::linear(&a, &b, 2);
            init[i] = [f.params[0], f.params[1]];
        }
    }
    init
}

/// Step 4: the sliding windows at `F_s = fs` and the Levenberg-Marquardt fit of
/// `[J, F_v+, F_c+, ln B+, F_v-, F_c-, ln B-]` on them.
fn sliding_fit(
    data: &[AxisData<'_>],
    axis: usize,
    thr: f64,
    fs: [f64; 2],
    init: &[[f64; 2]; 2],
    skip_rad: f64,
) -> Result<(Vec<Window>, fit::Fit, SplitFit), IdentifyError> {
    let mut windows = sliding_windows(data, thr, fs, skip_rad);
    for (sign, name) in [(1.0, "positive"), (-1.0, "negative")] {
        let n = windows.iter().filter(|w| w.sign == sign).count();
        if n < 10 {
            return Err(not_excited(
                axis,
                format!(
                    "only {n} windows of sliding motion in the {name} direction (J, F_c, F_v, B)"
                ),
                "steps",
            ));
        }
    }
    // Elevation varied enough (sin^2 theta over the windows spans at least
    // SPLIT_MIN_SIN2_RANGE): the azimuth inertia's elevation part is fitted too.
    let (lo, hi) = windows
        .iter()
        .flat_map(|w| w.s2)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let split = axis == 0 && hi - lo >= SPLIT_MIN_SIN2_RANGE;
    let mean_s2 = windows
        .iter()
        .map(|w| 0.5 * (w.s2[0] + w.s2[1]))
        .sum::<f64>()
        / windows.len().max(1) as f64;
    for w in &mut windows {
        let d = &data[w.log];
        w.dm = (w.s2[1] - mean_s2) * d.v[w.end] - (w.s2[0] - mean_s2) * d.v[w.start];
    }
    let problem = Sliding {
        data,
        windows: &windows,
        fs,
        split,
    };
    // Initial values: for each B of a logarithmic grid (10 to 10^5 s/rad, both
    // directions alike) the integral equation is linear in (J, F_c+-, F_v+-);
    // the grid point with the smallest residual starts Levenberg-Marquardt. The
    // steady line (step 3), where it has two points per direction, replaces the
    // linear F_c, F_v.
    let mut best = (f64::INFINITY, Vec::new());
    for g in 0..=16 {
        let lnb = (10f64).ln() + g as f64 * (1e4f64).ln() / 16.0;
        let (fit_g, p) = problem.linear_at(lnb);
        if fit_g < best.0 {
            best = (fit_g, p);
        }
    }
    let mut p0 = best.1;
    if split {
        p0.push(0.0);
    }
    for (i, side) in init.iter().enumerate() {
        if side[0].is_finite() {
            p0[2 + 3 * i] = side[0];
            p0[1 + 3 * i] = side[1];
        }
    }
    let f = fit::levenberg_marquardt(&problem, &p0);
    let split = SplitFit {
        sin2: [lo, hi],
        mean_sin2: mean_s2,
        difference: split.then(|| (f.params[7], f.std_errors[7], f.dof)),
    };
    Ok((windows, f, split))
}

/// The nominal plant with one axis's sliding-fit values `p` (step 4's layout),
/// `F_s = fs` and, if given, LuGre's `(sigma_0, sigma_1)`.
fn axis_plant(
    nominal: &PlatformParams,
    axis: usize,
    at_elevation_rad: f64,
    p: &[f64],
    fs: [f64; 2],
    sigma: Option<(f64, f64)>,
    mean_sin2: f64,
) -> PlatformParams {
    let side = |o: usize, fs: f64| StribeckSide {
        viscous_nm_s_per_rad: p[1 + o],
        coulomb_nm: p[2 + o],
        static_nm: fs.max(p[2 + o]),
        stribeck_s_per_rad: p[3 + o].clamp(0.0, 14.0).exp(),
    };
    let mut q = *nominal;
    set_axis(
        &mut q,
        axis,
        p[0],
        at_elevation_rad,
        [side(0, fs[0]), side(3, fs[1])],
        sigma,
        // Fitted around the windows' mean sin^2: the sum at zero elevation.
        p.get(7).map(|d| (p[0] - d * mean_sin2, *d)),
    );
    q
}

/// Sets one axis's inertia (see [`identified_plant`]), friction sides and LuGre
/// parameters in `p`.
fn set_axis(
    p: &mut PlatformParams,
    axis: usize,
    j: f64,
    at_elevation_rad: f64,
    sides: [StribeckSide; 2],
    sigma: Option<(f64, f64)>,
    split: Option<(f64, f64)>,
) {
    let ax = if axis == 0 {
        &mut p.azimuth
    } else {
        &mut p.elevation
    };
    ax.friction.positive = sides[0];
    ax.friction.negative = sides[1];
    if let Some((s0, s1)) = sigma {
        ax.friction.lugre.sigma0_nm_per_rad = s0;
        ax.friction.lugre.sigma1_nm_s_per_rad = s1.max(0.0);
    }
    if let (0, Some((sum, diff))) = (axis, split) {
        // I_zz2 nominal if that keeps every part positive, else the middle of
        // the range that does.
        let i = &mut p.inertia;
        let (lo, hi) = ((-diff).max(0.0), sum);
        if !(lo < i.izz2_kg_m2 && i.izz2_kg_m2 < hi) && lo < hi {
            i.izz2_kg_m2 = 0.5 * (lo + hi);
        }
        i.izz1_kg_m2 = sum - i.izz2_kg_m2;
        i.ixx2_kg_m2 = diff + i.izz2_kg_m2;
    } else if axis == 0 {
        let i = &mut p.inertia;
        let (s, c) = at_elevation_rad.sin_cos();
        let rest = i.ixx2_kg_m2 * s * s + i.izz2_kg_m2 * c * c;
        if j - rest > 0.05 * j {
            i.izz1_kg_m2 = j - rest;
        } else {
            let k = j / i.azimuth_kg_m2(at_elevation_rad);
            i.izz1_kg_m2 *= k;
            i.ixx2_kg_m2 *= k;
            i.izz2_kg_m2 *= k;
        }
    } else {
        p.inertia.iyy2_kg_m2 = j;
    }
}

/// LuGre's `F_s+-`, `sigma_0`, `sigma_1`, `B+-` by output error
/// (module `lugre`): `(F_s, sigma_0, sigma_1, B, presliding samples)`.
#[allow(clippy::too_many_arguments)] // the fit's inputs, each used once
fn lugre_fit(
    data: &[AxisData<'_>],
    axis: usize,
    thr: f64,
    plant: &PlatformParams,
    fs: [f64; 2],
    sliding_fit: &fit::Fit,
    breakaways: &[Breakaway],
    level: f64,
) -> Result<LugreFit, IdentifyError> {
    let sliding = &sliding_fit.params;
    let j = sliding[0];
    // The held values' covariance (module `lugre`, `HELD`), when the sliding fit
    // gives all of it.
    let n0 = sliding.len();
    let mut held = [0.0; 25];
    for (a, &ia) in lugre::HELD.iter().enumerate() {
        for (b, &ib) in lugre::HELD.iter().enumerate() {
            held[a * 5 + b] = sliding_fit.covariance[ia * n0 + ib];
        }
    }
    let held_covariance = held.iter().all(|v| v.is_finite()).then_some(held);
    let stretches = lugre_stretches(data, thr, fs, breakaways);
    let presliding_samples: usize = stretches
        .iter()
        .filter(|s| s.presliding)
        .map(|s| s.to - s.from)
        .sum();
    if presliding_samples < 500 {
        return Err(not_excited(
            axis,
            "no presliding stretch (at least 1 s below breakaway, starting from rest) for LuGre sigma_0, sigma_1",
            "presliding",
        ));
    }
    let problem = lugre::OutputError {
        data,
        stretches: &stretches,
        axis,
        plant: *plant,
        inertia_kg_m2: j,
        held_covariance,
    };
    let fc = [sliding[2], sliding[5]];
    let excess = |i: usize| (fs[i] - fc[i]).max(0.02 * fs[i]).ln();
    let mut p0 = vec![
        excess(0),
        excess(1),
        0.0,
        0.0,
        sliding[3].clamp(0.0, 14.0),
        sliding[6].clamp(0.0, 14.0),
    ];
    let [a, b] = problem.scan_sigma0(&p0, |s| s.presliding);
    p0[2] = a;
    p0[3] = b;
    p0[0] = problem.scan_fs(&p0, 0);
    p0[1] = problem.scan_fs(&p0, 1);
    let lugre::LugreFit { fit: f, cross } = problem.fit(&p0);
    // F_s = F_c + exp(q): Var F_s = e^2q Var q + Var F_c + 2 e^q Cov(q, F_c), with
    // Var q carrying the held values' error and Cov(q, F_c) = (G C_theta)_{q, F_c}
    // (fit::newey_west_propagated). F_c is HELD's 2 (positive) and 4 (negative).
    let fs_est = |i: usize| {
        let e = f.params[i].exp();
        let value = fc[i] + e;
        let ih = 2 + 2 * i;
        let (var_fc, cov_q_fc) = match held_covariance {
            Some(c) => (c[ih * 5 + ih], cross[i * 5 + ih]),
            None => (0.0, 0.0),
        };
        let var = e * e * f.std_errors[i].powi(2) + var_fc + 2.0 * e * cov_q_fc;
        let est = Estimate::from_se(value, var.max(0.0).sqrt(), f.dof, level);
        Estimate {
            excited: est.low.zip(est.high).is_some_and(|(l, h)| h - l < value),
            ..est
        }
    };
    let ln_est = |i: usize| Estimate::from_ln_se(f.params[i], f.std_errors[i], f.dof, level);
    Ok((
        [fs_est(0), fs_est(1)],
        ln_est(2),
        ln_est(3),
        [ln_est(4), ln_est(5)],
        presliding_samples,
    ))
}

/// What [`lugre_fit`] returns: `(F_s+-, sigma_0, sigma_1, B+-, presliding samples)`.
type LugreFit = ([Estimate; 2], Estimate, Estimate, [Estimate; 2], usize);

/// The stretches of the LuGre output-error fit, each starting at rest with no
/// command: every breakaway ramp from its start to 0.25 s past the detected
/// motion, and every stretch of commands below 0.7 `F_s` (nonzero, at least 1 s)
/// after at least 0.5 s at rest under no command.
fn lugre_stretches(
    data: &[AxisData<'_>],
    thr: f64,
    fs: [f64; 2],
    breakaways: &[Breakaway],
) -> Vec<lugre::Stretch> {
    let mut out = Vec::new();
    for b in breakaways {
        let d = &data[b.log_index];
        let k = b.detected;
        let sign = b.torque_nm.signum();
        let dt = (d.t[d.t.len() - 1] - d.t[0]) / (d.t.len() - 1) as f64;
        let longest = (2.0 / dt) as usize;
        let mut i = k;
        while i > 0 && d.torque[i] * sign > 0.0 && k - i < longest {
            i -= 1;
        }
        if d.torque[i] != 0.0 {
            continue;
        }
        out.push(lugre::Stretch {
            log: b.log_index,
            from: i,
            to: (k + (0.25 / dt).round() as usize).min(d.t.len()),
            presliding: false,
            sign,
        });
    }
    let fs_min = fs[0].min(fs[1]);
    for (li, d) in data.iter().enumerate() {
        let n = d.t.len();
        let dt = (d.t[n - 1] - d.t[0]) / (n - 1) as f64;
        let rest = (0.5 / dt).round() as usize;
        let ok = |i: usize| d.torque[i].abs() < 0.7 * fs_min && d.torque[i] != 0.0;
        let mut k = 0;
        while k < n {
            if !ok(k) {
                k += 1;
                continue;
            }
            let s = k;
            while k < n && ok(k) {
                k += 1;
            }
            if d.t[k - 1] - d.t[s] < 1.0 || s < rest + 1 {
                continue;
            }
            let at_rest = (s - 1 - rest..s).all(|i| d.torque[i] == 0.0 && d.v[i].abs() <= thr);
            if at_rest {
                out.push(lugre::Stretch {
                    log: li,
                    from: s - 1,
                    to: k,
                    presliding: true,
                    sign: 0.0,
                });
            }
        }
    }
    out
}

/// Step 2: breakaways from rest under slowly ramping commands.
fn find_breakaways(data: &[AxisData<'_>], thr: f64, use_encoder: bool) -> Vec<Breakaway> {
    let mut out = Vec::new();
    for (li, d) in data.iter().enumerate() {
        let n = d.t.len();
        let dt = (d.t[n - 1] - d.t[0]) / (n - 1) as f64;
        let rest = (0.2 / dt).round() as usize;
        let ramp = (0.1 / dt).round().max(1.0) as usize;
        let fit_n = (0.01 / dt).round().max(3.0) as usize;
        let mut still = 0usize;
        for k in 0..n {
            let moving = d.v[k].abs() > thr;
            if !moving {
                still += 1;
                continue;
            }
            let was_still = still >= rest;
            still = 0;
            if !was_still || k < ramp || k + fit_n >= n {
                continue;
            }
            let sign = d.v[k].signum();
            let tau = d.torque[k];
            let earlier = d.torque[k - ramp];
            // A ramp in the direction of motion: rising in magnitude over the last
            // 0.1 s with no jump (each sample changes it by less than 1 %), and
            // pushing the way the axis goes.
            let rising = (tau - earlier) * sign > 0.0;
            let smooth = (k - ramp..k).all(|i| {
                let step = (d.torque[i + 1] - d.torque[i]) * sign;
                step >= 0.0 && step < 0.01 * tau.abs()
            });
            if tau * sign <= 0.0 || !rising || !smooth {
                continue;
            }
            // The first 10 ms of motion, extrapolated back to zero rate.
            let (mut st, mut sv, mut stt, mut stv) = (0.0, 0.0, 0.0, 0.0);
            for i in k..k + fit_n {
                let (t, v) = (d.t[i] - d.t[k], d.v[i]);
                st += t;
                sv += v;
                stt += t * t;
                stv += t * v;
            }
            let m = fit_n as f64;
            let slope = (m * stv - st * sv) / (m * stt - st * st);
            let icpt = (sv - slope * st) / m;
            let back = if slope * sign > 0.0 {
                -icpt / slope
            } else {
                0.0
            };
            let back = back.clamp(-0.05, 0.0);
            let mut t0 = d.t[k] + back;
            // Static friction holds the axis exactly: the last sample whose encoder
            // reading is still the one at rest bounds the onset more tightly when
            // the rate grows slowly (a small Stribeck drop). LuGre's presliding
            // creep moves the encoder before breakaway, so it is used there not.
            if use_encoder {
                let x_rest = d.x[k - rest];
                if let Some(i) = (k - rest..=k).find(|&i| d.x[i] != x_rest) {
                    t0 = t0.min(d.t[i.saturating_sub(1)]);
                }
            }
            // Drive torque at t0 (held commands: the sample at or before t0).
            let j = d.t.partition_point(|&t| t <= t0).saturating_sub(1);
            out.push(Breakaway {
                log: d.log.name.clone(),
                t_s: t0,
                torque_nm: d.torque[j],
                log_index: li,
                detected: k,
            });
        }
    }
    out
}

/// Sliding runs cut into windows (module doc, steps 1 and 4).
///
/// `skip_rad`: each run's first stretch of travel left out (LuGre: the bristles
/// cross from one side's deflection to the other's after a reversal or a
/// breakaway, `2 g / sigma_0`, while the friction is far from the steady curve;
/// 0 for the static law, whose friction is the curve at once).
fn sliding_windows(data: &[AxisData<'_>], thr: f64, fs: [f64; 2], skip_rad: f64) -> Vec<Window> {
    let mut out = Vec::new();
    for (li, d) in data.iter().enumerate() {
        let n = d.t.len();
        let mut k = 0;
        while k < n {
            if d.v[k].abs() <= thr {
                k += 1;
                continue;
            }
            let sign = d.v[k].signum();
            let start = k;
            while k < n && d.v[k].abs() > thr && d.v[k].signum() == sign {
                k += 1;
            }
            let end = k; // exclusive
            let f_s = if sign > 0.0 { fs[0] } else { fs[1] };
            let pushed = (start..end).any(|i| d.torque[i] * sign >= 0.9 * f_s);
            // Also count runs entered at speed (coasting on from a reversal).
            if !pushed || end - start < 5 {
                continue;
            }
            let mut s = start;
            let mut travel = 0.0;
            while s + 1 < end && travel < skip_rad {
                travel += 0.5 * (d.v[s].abs() + d.v[s + 1].abs()) * (d.t[s + 1] - d.t[s]);
                s += 1;
            }
            while s + 5 <= end {
                let e = (s + WINDOW).min(end) - 1; // inclusive end sample
                let drive: f64 = (s..e).map(|i| d.torque[i] * (d.t[i + 1] - d.t[i])).sum();
                out.push(Window {
                    log: li,
                    start: s,
                    end: e,
                    sign,
                    drive,
                    dv: d.v[e] - d.v[s],
                    s2: d
                        .elevation
                        .map_or([0.0; 2], |el| [el[s].sin().powi(2), el[e].sin().powi(2)]),
                    dm: 0.0,
                });
                s = e + 1;
            }
        }
    }
    out
}

/// Step 3: settled speeds at constant commands.
fn steady_points(data: &[AxisData<'_>], thr: f64) -> Vec<SteadyPoint> {
    let mut out = Vec::new();
    for d in data {
        let n = d.t.len();
        let mut k = 0;
        while k < n {
            let s = k;
            while k + 1 < n && d.torque[k + 1] == d.torque[s] {
                k += 1;
            }
            let e = k; // inclusive
            k += 1;
            if d.t[e] - d.t[s] < 0.5 || d.torque[s] == 0.0 {
                continue;
            }
            let from = e - (e - s) * 3 / 10;
            let seg = &d.v[from..=e];
            let sign = d.torque[s].signum();
            if !seg.iter().all(|v| v.abs() > thr && v.signum() == sign) {
                continue;
            }
            let half = seg.len() / 2;
            let m1 = seg[..half].iter().sum::<f64>() / half as f64;
            let m2 = seg[half..].iter().sum::<f64>() / (seg.len() - half) as f64;
            if (m2 - m1).abs() > 0.01 * m2.abs() + 3.0 * thr / (half as f64).sqrt() {
                continue;
            }
            out.push(SteadyPoint {
                rate_rad_s: seg.iter().sum::<f64>() / seg.len() as f64,
                torque_nm: d.torque[s],
            });
        }
    }
    out
}

/// The sliding fit's residuals: parameters `[J, F_v+, F_c+, ln B+, F_v-, F_c-, ln B-]`.
struct Sliding<'a, 'b> {
    data: &'a [AxisData<'b>],
    windows: &'a [Window],
    fs: [f64; 2],
    /// Whether `p[7] = I_xx2 - I_zz2` is fitted (azimuth, elevation varied).
    split: bool,
}

impl Sliding<'_, '_> {
    /// `int F dt` over a window and its derivatives by `(F_v, F_c, ln B)`.
    #[inline]
    fn friction_integral(&self, w: &Window, p: &[f64]) -> (f64, [f64; 3]) {
        let d = &self.data[w.log];
        let o = if w.sign > 0.0 { 0 } else { 3 };
        // ln B is kept within [0, 14] (B from 1 to 1.2e6 s/rad) so exp cannot overflow.
        let (fv, fc, b) = (p[1 + o], p[2 + o], p[3 + o].clamp(0.0, 14.0).exp());
        let fs = self.fs[o / 3];
        let (mut f, mut dfv, mut dfc, mut dlnb) = (0.0, 0.0, 0.0, 0.0);
        let eval = |i: usize| {
            let s = d.v[i].abs();
            let e = (-b * s).exp();
            (
                fc + (fs - fc) * e + fv * s,
                s,
                1.0 - e,
                -(fs - fc) * b * s * e,
            )
        };
        let mut prev = eval(w.start);
        for i in w.start + 1..=w.end {
            let cur = eval(i);
            let h = 0.5 * (d.t[i] - d.t[i - 1]);
            f += h * (prev.0 + cur.0);
            dfv += h * (prev.1 + cur.1);
            dfc += h * (prev.2 + cur.2);
            dlnb += h * (prev.3 + cur.3);
            prev = cur;
        }
        (w.sign * f, [w.sign * dfv, w.sign * dfc, w.sign * dlnb])
    }

    /// The linear least-squares solution for `(J, F_v, F_c)` of both directions
    /// with `ln B = lnb` on both: `(SSR, parameters)`.
    fn linear_at(&self, lnb: f64) -> (f64, Vec<f64>) {
        let m = self.windows.len();
        let mut a = vec![0.0; m * 5];
        let mut rhs = vec![0.0; m];
        let b = lnb.exp();
        for (i, w) in self.windows.iter().enumerate() {
            let d = &self.data[w.log];
            let side = if w.sign > 0.0 { 0 } else { 1 };
            let fs = self.fs[side];
            let (mut iv, mut i1e, mut ie) = (0.0, 0.0, 0.0);
            for k in w.start + 1..=w.end {
                let h = 0.5 * (d.t[k] - d.t[k - 1]);
                let (s0, s1) = (d.v[k - 1].abs(), d.v[k].abs());
                let (e0, e1) = ((-b * s0).exp(), (-b * s1).exp());
                iv += h * (s0 + s1);
                i1e += h * (2.0 - e0 - e1);
                ie += h * (e0 + e1);
            }
            a[i] = w.dv;
            a[(1 + 2 * side) * m + i] = w.sign * iv;
            a[(2 + 2 * side) * m + i] = w.sign * i1e;
            rhs[i] = w.drive - w.sign * fs * ie;
        }
        let f = fit::linear(&a, &rhs, 5);
        let q = &f.params;
        let ssr = f.rms * f.rms * m as f64;
        let ssr = if ssr.is_finite() { ssr } else { f64::INFINITY };
        (ssr, vec![q[0], q[1], q[2], lnb, q[3], q[4], lnb])
    }
}

impl Residuals for Sliding<'_, '_> {
    fn len(&self) -> usize {
        self.windows.len()
    }

    fn eval(&self, p: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) {
        let m = self.windows.len();
        match jac {
            None => {
                for (i, w) in self.windows.iter().enumerate() {
                    let (f, _) = self.friction_integral(w, p);
                    r[i] = p[0] * w.dv + f - w.drive;
                    if self.split {
                        r[i] += p[7] * w.dm;
                    }
                }
            }
            Some(j) => {
                j.fill(0.0);
                for (i, w) in self.windows.iter().enumerate() {
                    let (f, g) = self.friction_integral(w, p);
                    r[i] = p[0] * w.dv + f - w.drive;
                    if self.split {
                        r[i] += p[7] * w.dm;
                        j[7 * m + i] = w.dm;
                    }
                    let o = if w.sign > 0.0 { 1 } else { 4 };
                    j[i] = w.dv;
                    for (c, gc) in g.iter().enumerate() {
                        j[(o + c) * m + i] = *gc;
                    }
                }
            }
        }
    }
}

/// The identified plant: the nominal one with each identified axis's friction and
/// inertia replaced (the azimuth's effective inertia at the logged elevation is
/// met by changing `I_zz1`, or all three azimuth parts in proportion if `I_zz1`
/// would turn negative), and `friction_model` set to the identified law.
pub fn identified_plant(
    nominal: &PlatformParams,
    model: Model,
    axes: &[AxisIdentification],
) -> PlatformParams {
    let mut p = *nominal;
    p.friction_model = match model {
        Model::Static => FrictionModel::Static,
        Model::Lugre => FrictionModel::Lugre,
    };
    for a in axes {
        let axis = usize::from(a.axis != AXIS_NAMES[0]);
        let sigma = a
            .sigma0_nm_per_rad
            .zip(a.sigma1_nm_s_per_rad)
            .map(|(s0, s1)| (s0.value, s1.value));
        set_axis(
            &mut p,
            axis,
            a.inertia_kg_m2.value,
            a.at_elevation_rad,
            [a.positive.side(), a.negative.side()],
            sigma,
            a.inertia_split
                .as_ref()
                .filter(|s| s.identifiable)
                .and_then(|s| {
                    Some((
                        s.izz1_plus_izz2_kg_m2?.value,
                        s.ixx2_minus_izz2_kg_m2?.value,
                    ))
                }),
        );
    }
    p
}
