//! `F_s` of the static law from each breakaway, by the model's own breakaway
//! dynamics (output error), not by a motion threshold.
//!
//! **Why.** Under the static law (3) the axis is held exactly until the drive
//! torque exceeds `F_s`; it then accelerates by `J a = tau(t) - F(v)`, where the
//! ramp `tau(t)` keeps rising and the Stribeck drop lowers `F(v)`. The rate leaves
//! the tachometer's noise only some milliseconds (up to ~0.1 s for a weak drop)
//! after the onset, so the torque at the first sample above a threshold reads
//! `F_s` high by the ramp's rise during that latency (+1.5-2.5 % on the random
//! plants). Here the onset is the sample `j` at which the model, stuck before and
//! released at `j` (its `F_s` between the drive torques of samples `j - 1` and `j`),
//! best reproduces the logged rate from 0.2 s before detection to 50 ms after:
//! `SSR(j) = sum_{i<=j} v_i^2 + sum_{i>j} (v_sim,i(j) - v_i)^2`, searched on every
//! fourth candidate and then at each sample around the best. The model is the
//! sliding fit's (`J`, `F_c`, `F_v`, `B`).
//!
//! **Interval.** One event's profile interval is the set of candidates with
//! `SSR(j) <= SSR_min (1 + t^2 / (m - 1))` (`m` samples; the F-test of one
//! parameter on white rate noise); the `F_s` range it spans (at least one
//! sample's torque step) is taken as uniform, standard error `range / sqrt 12`.
//! `F_s` is the events' mean; its standard error the larger of the events'
//! combined one and, with three events or more, that of their spread (Student t
//! on `n - 1` degrees of freedom then), plus, as a systematic part common to all
//! events, the shift of the onset when the model's `B` is one standard error
//! larger (the slip after onset, and so the located onset, depends on `B`).

use azel_plant::PlatformParams;

use crate::fit;
use crate::identify::{AxisData, Estimate};
use crate::model::{self, Start};

/// Samples before the detected motion over which the onset is searched.
const BEFORE: usize = 200;
/// Samples after the detected motion in the compared window.
const AFTER: usize = 50;

/// One breakaway located by the model: the signed torque at the onset and the
/// half-width of its profile interval, N m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Onset {
    /// Sample index of the onset.
    pub index: usize,
    /// Signed breakaway torque, N m.
    pub torque_nm: f64,
    /// Standard error of the event's onset torque, N m: the profile interval's
    /// range of `F_s` taken as uniform (`range / sqrt 12`; one sample's torque step
    /// when the profile picks one sample).
    pub std_error_nm: f64,
    /// How far the onset torque moves when the Stribeck `B` of the model is one
    /// standard error larger, N m (the sliding fit's `B` is not exact, and the
    /// slip after the onset depends on it).
    pub b_shift_nm: f64,
}

/// Locates one breakaway detected at sample `k` (first moving sample, moving in
/// direction `sign`) with `plant` (the axis's current estimate; its `F_s` in the
/// direction of motion is replaced for each candidate).
pub(crate) fn locate(
    plant: &PlatformParams,
    axis: usize,
    d: &AxisData<'_>,
    k: usize,
    sign: f64,
    ln_b_se: f64,
    level: f64,
) -> Option<Onset> {
    let n = d.t.len();
    let from = k.checked_sub(BEFORE)?;
    let to = (k + AFTER).min(n);
    if to <= k + 5 {
        return None;
    }
    let mut buf = vec![0.0; to - from];
    // Prefix sums of v^2 over the window: the stuck part of each candidate.
    let mut pre = vec![0.0; to - from + 1];
    for i in from..to {
        pre[i - from + 1] = pre[i - from] + d.v[i] * d.v[i];
    }
    let mut p = *plant;
    let ssr = |j: usize, buf: &mut [f64], p: &mut PlatformParams| -> f64 {
        let (lo, hi) = (d.torque[j - 1] * sign, d.torque[j] * sign);
        if hi <= lo || lo <= 0.0 {
            return f64::INFINITY;
        }
        let fs = 0.5 * (lo + hi);
        let ax = if axis == 0 {
            &mut p.azimuth
        } else {
            &mut p.elevation
        };
        let side = if sign > 0.0 {
            &mut ax.friction.positive
        } else {
            &mut ax.friction.negative
        };
        side.static_nm = fs.max(side.coulomb_nm);
        let out = &mut buf[..to - j];
        model::simulate_rate(p, axis, d, j, to, Start::REST, out);
        let mut s = pre[j - from + 1];
        for (i, vs) in (j + 1..to).zip(&out[1..]) {
            s += (vs - d.v[i]).powi(2);
        }
        if s.is_finite() { s } else { f64::INFINITY }
    };
    let first = from + 1;
    let last = (k + 3).min(to - 2);
    let mut best = (f64::INFINITY, first);
    for j in (first..=last).step_by(4) {
        let s = ssr(j, &mut buf, &mut p);
        if s < best.0 {
            best = (s, j);
        }
    }
    let lo = best.1.saturating_sub(8).max(first);
    let hi = (best.1 + 8).min(last);
    let fine: Vec<(usize, f64)> = (lo..=hi).map(|j| (j, ssr(j, &mut buf, &mut p))).collect();
    let (j_best, s_min) = fine
        .iter()
        .copied()
        .fold((best.1, best.0), |a, b| if b.1 < a.1 { b } else { a });
    if !s_min.is_finite() {
        return None;
    }
    let m = to - from;
    let q = fit::t_quantile(level, m - 1);
    let cut = s_min * (1.0 + q * q / (m - 1) as f64);
    let inside: Vec<usize> = fine
        .iter()
        .filter(|(_, s)| *s <= cut)
        .map(|(j, _)| *j)
        .collect();
    let (j_lo, j_hi) = (
        inside.first().copied().unwrap_or(j_best),
        inside.last().copied().unwrap_or(j_best),
    );
    let torque_at = |j: usize| 0.5 * (d.torque[j - 1] + d.torque[j]);
    let range = (d.torque[j_hi] - d.torque[j_lo - 1]).abs();
    // The onset again with B one standard error larger, around the best sample.
    let mut pb = *plant;
    {
        let ax = if axis == 0 {
            &mut pb.azimuth
        } else {
            &mut pb.elevation
        };
        let side = if sign > 0.0 {
            &mut ax.friction.positive
        } else {
            &mut ax.friction.negative
        };
        side.stribeck_s_per_rad *= ln_b_se.clamp(0.0, 2.0).exp();
    }
    let lo = j_best.saturating_sub(12).max(first);
    let hi = (j_best + 12).min(last);
    let (_, j_b) =
        (lo..=hi)
            .map(|j| (ssr(j, &mut buf, &mut pb), j))
            .fold(
                (f64::INFINITY, j_best),
                |a, b| if b.0 < a.0 { b } else { a },
            );
    Some(Onset {
        index: j_best,
        torque_nm: torque_at(j_best),
        std_error_nm: range / 12f64.sqrt(),
        b_shift_nm: (torque_at(j_b) - torque_at(j_best)).abs(),
    })
}

/// `F_s` of one direction from its located onsets (see the module doc).
pub(crate) fn combine(onsets: &[Onset], level: f64) -> Option<Estimate> {
    let n = onsets.len();
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    let vals: Vec<f64> = onsets.iter().map(|o| o.torque_nm.abs()).collect();
    let mean = vals.iter().sum::<f64>() / nf;
    let within = onsets
        .iter()
        .map(|o| o.std_error_nm.powi(2))
        .sum::<f64>()
        .sqrt()
        / nf;
    let between = if n >= 3 {
        let var = vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (nf - 1.0);
        (var / nf).sqrt()
    } else {
        0.0
    };
    // B's error moves every event alike: it adds to the mean's error as it is.
    let b_shift = onsets.iter().map(|o| o.b_shift_nm).sum::<f64>() / nf;
    let (se, dof) = if between > within {
        (between, n - 1)
    } else {
        (within, 100_000)
    };
    Some(Estimate::from_se(
        mean,
        (se * se + b_shift * b_shift).sqrt(),
        dof,
        level,
    ))
}
