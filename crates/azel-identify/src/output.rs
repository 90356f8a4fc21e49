//! What `azel identify` writes: the `[plant]` fragment (the scenario's own field
//! names, only the identified fields), the JSON (`plant` with the same structure,
//! `axes.AXIS.inertia_kg_m2`, `axes.azimuth.inertia_split` (which split of the
//! azimuth inertia the logs determine, and why), `confidence`, `fit`, `diagnostics`, `figures`) and
//! the measured-against-simulated traces per log and axis as CSV.

use std::fmt::Write as _;

use azel_plant::{AXIS_NAMES, PlatformParams, StribeckSide};
use serde_json::{Value, json};

use crate::Identification;
use crate::identify::{AxisIdentification, Model, SideEstimate};
use crate::quality::Traces;

fn side_lines(out: &mut String, head: &str, s: &StribeckSide) {
    let _ = writeln!(out, "\n[{head}]");
    let _ = writeln!(out, "viscous_nm_s_per_rad = {:?}", s.viscous_nm_s_per_rad);
    let _ = writeln!(out, "coulomb_nm = {:?}", s.coulomb_nm);
    let _ = writeln!(out, "static_nm = {:?}", s.static_nm);
    let _ = writeln!(out, "stribeck_s_per_rad = {:?}", s.stribeck_s_per_rad);
}

/// The `[plant]` fragment to paste into a scenario.
pub fn plant_fragment(id: &Identification) -> String {
    let p = &id.plant;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Identified by `azel identify` ({} model); {:.0} % confidence intervals and\n\
         # fit quality are in identify.json. Paste into a scenario.",
        match id.model {
            Model::Static => "static",
            Model::Lugre => "lugre",
        },
        100.0 * id.confidence
    );
    let _ = writeln!(
        out,
        "[plant]\nfriction_model = \"{}\"",
        p.friction_model.name()
    );
    let mut inertia = String::new();
    for a in &id.axes {
        if a.axis == AXIS_NAMES[0] {
            let split = match &a.inertia_split {
                Some(s) if s.identifiable => {
                    "# split from logs at several elevations: izz1 + izz2 and ixx2 - izz2\n\
                     #   identified, izz2 nominal (eq. 2 holds izz1, izz2 only as their sum)\n"
                }
                _ => "# one elevation: izz1 set to meet it, izz2 and ixx2 nominal\n",
            };
            let _ = write!(inertia, "{split}");
            let _ = writeln!(
                inertia,
                "# azimuth: effective inertia {:.4} kg m^2 at elevation {:.4} rad\n\
                 #   = izz1 + ixx2 sin^2(theta) + izz2 cos^2(theta)\n\
                 izz1_kg_m2 = {:?}\nizz2_kg_m2 = {:?}\nixx2_kg_m2 = {:?}",
                a.inertia_kg_m2.value,
                a.at_elevation_rad,
                p.inertia.izz1_kg_m2,
                p.inertia.izz2_kg_m2,
                p.inertia.ixx2_kg_m2
            );
        } else {
            let _ = writeln!(inertia, "iyy2_kg_m2 = {:?}", p.inertia.iyy2_kg_m2);
        }
    }
    if !inertia.is_empty() {
        let _ = write!(out, "\n[plant.inertia]\n{inertia}");
    }
    for a in &id.axes {
        let ax = if a.axis == AXIS_NAMES[0] {
            &p.azimuth
        } else {
            &p.elevation
        };
        side_lines(
            &mut out,
            &format!("plant.{}.friction.positive", a.axis),
            &ax.friction.positive,
        );
        side_lines(
            &mut out,
            &format!("plant.{}.friction.negative", a.axis),
            &ax.friction.negative,
        );
        if a.sigma0_nm_per_rad.is_some() {
            let l = &ax.friction.lugre;
            let _ = writeln!(
                out,
                "\n[plant.{}.friction.lugre]\nsigma0_nm_per_rad = {:?}\nsigma1_nm_s_per_rad = {:?}",
                a.axis, l.sigma0_nm_per_rad, l.sigma1_nm_s_per_rad
            );
        }
    }
    out
}

fn side_json(s: &SideEstimate) -> Value {
    json!({
        "viscous_nm_s_per_rad": s.viscous_nm_s_per_rad,
        "coulomb_nm": s.coulomb_nm,
        "static_nm": s.static_nm,
        "stribeck_s_per_rad": s.stribeck_s_per_rad,
    })
}

/// The fitted Stribeck curve of one direction at 60 speeds up to the largest
/// logged one: `[[v, F(v)], ...]` (figure data).
fn curve(s: &StribeckSide, vmax: f64) -> Vec<[f64; 2]> {
    (0..=60)
        .map(|i| {
            let v = vmax * (i as f64 / 60.0).powi(2);
            [v, s.stribeck_nm(v) + s.viscous_nm_s_per_rad * v]
        })
        .collect()
}

fn axis_json(a: &AxisIdentification, plant: &PlatformParams) -> (Value, Value, Value) {
    let mut confidence = json!({
        "inertia_kg_m2": a.inertia_kg_m2,
        "friction": { "positive": side_json(&a.positive), "negative": side_json(&a.negative) },
    });
    if let (Some(s0), Some(s1)) = (a.sigma0_nm_per_rad, a.sigma1_nm_s_per_rad) {
        confidence["friction"]["lugre"] =
            json!({ "sigma0_nm_per_rad": s0, "sigma1_nm_s_per_rad": s1 });
    }
    let diagnostics = json!({
        "rate_noise_rad_s": a.rate_noise_rad_s,
        "moving_threshold_rad_s": a.moving_threshold_rad_s,
        "sliding_windows": a.sliding_windows,
        "sliding_residual_rms_nm_s": a.sliding_residual_rms_nm_s,
        "presliding_samples": a.presliding_samples,
        "rate_sources": a.rate_sources,
    });
    let ax = if a.axis == AXIS_NAMES[0] {
        &plant.azimuth
    } else {
        &plant.elevation
    };
    let vmax = |sign: f64| {
        a.steady_points
            .iter()
            .filter(|p| p.rate_rad_s * sign > 0.0)
            .map(|p| p.rate_rad_s.abs())
            .fold(0.05, f64::max)
    };
    let figures = json!({
        "steady_points": a.steady_points,
        "breakaways": a.breakaways,
        "stribeck_curve": {
            "positive": curve(&ax.friction.positive, vmax(1.0)),
            "negative": curve(&ax.friction.negative, vmax(-1.0)),
        },
    });
    (confidence, diagnostics, figures)
}

/// The JSON document (see the module doc).
pub fn to_json(id: &Identification, logs: &[String]) -> Value {
    let mut axes = serde_json::Map::new();
    let mut confidence = serde_json::Map::new();
    let mut diagnostics = serde_json::Map::new();
    let mut figures = serde_json::Map::new();
    for a in &id.axes {
        axes.insert(
            a.axis.into(),
            match &a.inertia_split {
                Some(split) => json!({
                    "inertia_kg_m2": a.inertia_kg_m2.value,
                    "at_elevation_rad": a.at_elevation_rad,
                    "inertia_split": split,
                }),
                None => json!({
                    "inertia_kg_m2": a.inertia_kg_m2.value,
                    "at_elevation_rad": a.at_elevation_rad,
                }),
            },
        );
        let (c, d, f) = axis_json(a, &id.plant);
        confidence.insert(a.axis.into(), c);
        diagnostics.insert(a.axis.into(), d);
        figures.insert(a.axis.into(), f);
    }
    json!({
        "azel_version": env!("CARGO_PKG_VERSION"),
        "model": id.model,
        "confidence_level": id.confidence,
        "logs": logs,
        "plant": id.plant,
        "axes": axes,
        "confidence": confidence,
        "fit": id.fit,
        "diagnostics": diagnostics,
        "figures": figures,
    })
}

/// One log's measured and re-simulated signals of one axis as CSV.
pub fn traces_csv(tr: &Traces) -> String {
    let mut s = String::from(
        "t_s,command_v,rate_log_rad_s,rate_sim_rad_s,rate_residual_rad_s,angle_log_rad,angle_sim_rad,angle_residual_rad\n",
    );
    for i in 0..tr.t_s.len() {
        let _ = writeln!(
            s,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            tr.t_s[i],
            tr.command_v[i],
            tr.rate_log[i],
            tr.rate_sim[i],
            tr.rate_sim[i] - tr.rate_log[i],
            tr.angle_log[i],
            tr.angle_sim[i],
            tr.angle_sim[i] - tr.angle_log[i]
        );
    }
    s
}
