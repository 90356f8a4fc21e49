//! `azel experiment` and `azel identify` (issue 13): thin wrappers over
//! `azel-identify`. Every check runs before anything is written, so bad input
//! (exit 2) leaves no file behind.

use std::fs;
use std::path::{Path, PathBuf};

use azel_identify::experiment::{self, ExperimentKind, Limits, Rig};
use azel_identify::identify::{Model, Options};
use azel_identify::log::{ColumnMap, Log};
use azel_identify::{IdentifyError, output};
use azel_plant::{AXIS_NAMES, PlatformParams};

use crate::commands;
use crate::{Failure, Status};

/// `azel experiment` arguments.
#[derive(Debug, clap::Args)]
pub(crate) struct ExperimentArgs {
    /// The experiment (`--list` names them).
    #[arg(required_unless_present = "list")]
    name: Option<String>,
    /// List the experiments: name, what it excites, how long it takes.
    #[arg(long)]
    list: bool,
    /// The axis to excite.
    #[arg(long, value_parser = ["azimuth", "elevation"], default_value = "azimuth")]
    axis: String,
    /// Output folder: NAME-AXIS.csv (t_s, az_cmd_v, el_cmd_v) and NAME-AXIS.toml
    /// (an open-loop scenario that rehearses it) [default: results/experiment].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// A scenario (file or built-in) whose `[plant]` is the nominal, guessed plant
    /// the experiment is designed on [default: the paper's platform].
    #[arg(long, value_name = "SCENARIO")]
    scenario: Option<String>,
    /// Allowed travel either side of the start angle, rad [default: azimuth
    /// unlimited, elevation 0.5].
    #[arg(long, value_name = "RAD")]
    travel_rad: Option<f64>,
    /// Speed limit, rad/s.
    #[arg(long, value_name = "RAD_S", default_value_t = 1.0)]
    max_speed_rad_s: f64,
    /// Elevation the experiment starts at, rad: the azimuth experiments run there
    /// (the azimuth inertia of eq. (2) depends on it; log the azimuth at two
    /// elevations or more to split it), the elevation experiments move about it
    /// [default: the scenario's initial elevation, else 0].
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    elevation_rad: Option<f64>,
}

/// `azel identify` arguments.
#[derive(Debug, clap::Args)]
pub(crate) struct IdentifyArgs {
    /// Log files (CSV; azel's trace.csv names, or see --columns), one per experiment.
    #[arg(required = true)]
    logs: Vec<PathBuf>,
    /// The friction law to identify.
    #[arg(long, value_parser = ["static", "lugre"], default_value = "static")]
    model: String,
    /// Identify only this axis [default: every axis whose command moves in the logs].
    #[arg(long, value_parser = ["azimuth", "elevation"])]
    axis: Option<String>,
    /// Print the JSON instead of the `[plant]` fragment.
    #[arg(long)]
    json: bool,
    /// Write DIR/plant.toml, DIR/identify.json and DIR/fit-N-AXIS.csv (measured
    /// against re-simulated traces).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Column mapping `ROLE=COLUMN[:UNIT],...` (roles: t_s, az_cmd_v, el_cmd_v,
    /// az_rad, el_rad, az_rate_rad_s, el_rate_rad_s, az_gyro_rad_s, el_gyro_rad_s;
    /// units e.g. ms, mV, deg, mrad, deg/s).
    #[arg(long, value_name = "MAP")]
    columns: Option<String>,
    /// A scenario whose `[plant]` gives the drives (gear ratio, torque constant,
    /// amplifier limit) and the parameters not identified [default: the paper's].
    #[arg(long, value_name = "SCENARIO")]
    scenario: Option<String>,
    /// Confidence level of the intervals.
    #[arg(long, default_value_t = 0.95)]
    confidence: f64,
}

fn bad(e: IdentifyError) -> Failure {
    Failure::BadInput(e.to_string())
}

fn nominal(scenario: Option<&str>) -> Result<(PlatformParams, [f64; 2]), Failure> {
    match scenario {
        None => Ok((PlatformParams::default(), [0.0; 2])),
        Some(s) => {
            let sc = commands::load(&commands::source(s)?)?;
            Ok((sc.plant, [sc.initial.psi_rad, sc.initial.theta_rad]))
        }
    }
}

fn axis_index(name: &str) -> usize {
    usize::from(name == AXIS_NAMES[1])
}

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    fs::write(path, text)
        .map_err(|e| Failure::BadInput(format!("{}: cannot write: {e}", path.display())))
}

fn create(dir: &Path) -> Result<(), Failure> {
    fs::create_dir_all(dir).map_err(|e| {
        Failure::BadInput(format!(
            "{}: cannot create the output folder: {e}",
            dir.display()
        ))
    })
}

/// `azel experiment`.
pub(crate) fn experiment(args: ExperimentArgs) -> Result<Status, Failure> {
    let (plant, mut start_rad) = nominal(args.scenario.as_deref())?;
    if let Some(el) = args.elevation_rad {
        if !(el.is_finite() && el.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(Failure::BadInput(format!(
                "--elevation-rad: {el} is not allowed (allowed: a finite elevation with \
                 |theta| < pi/2 rad)"
            )));
        }
        start_rad[1] = el;
    }
    let rig = Rig {
        plant,
        start_rad,
        control_rate_hz: 1000.0,
    };
    let axis = axis_index(&args.axis);
    let mut limits = Limits::default_for(axis);
    limits.max_speed_rad_s = args.max_speed_rad_s;
    if let Some(t) = args.travel_rad {
        limits.travel_half_range_rad = t;
    }
    if args.list {
        let width = ExperimentKind::ALL
            .iter()
            .map(|k| k.name().len())
            .max()
            .unwrap_or(0);
        let mut out = String::new();
        for k in ExperimentKind::ALL {
            // Durations as designed for this axis on the nominal plant.
            let dur = experiment::design(k, axis, &rig, &limits)
                .map(|e| format!("{:.0} s", e.duration_s()))
                .unwrap_or_else(|_| "does not fit the limits".into());
            out.push_str(&format!(
                "{:width$}  {dur:>8} on {}  {}\n",
                k.name(),
                args.axis,
                k.excites()
            ));
        }
        crate::out!("{out}");
        return Ok(Status::Ok);
    }
    let name = args.name.unwrap_or_default();
    let kind = ExperimentKind::from_name(&name).ok_or_else(|| {
        let names: Vec<&str> = ExperimentKind::ALL.iter().map(|k| k.name()).collect();
        Failure::BadInput(format!(
            "`{name}` is not an experiment (experiments: {}; `azel experiment --list`)",
            names.join(", ")
        ))
    })?;
    let e = experiment::design(kind, axis, &rig, &limits).map_err(bad)?;
    let dir = args
        .out
        .unwrap_or_else(|| PathBuf::from("results/experiment"));
    create(&dir)?;
    let stem = format!("{}-{}", kind.name(), args.axis);
    let csv = dir.join(format!("{stem}.csv"));
    let toml = dir.join(format!("{stem}.toml"));
    write(&csv, &e.to_csv())?;
    write(&toml, &e.scenario_toml(&rig))?;
    crate::outln!(
        "{stem}: {:.1} s from elevation {} rad; predicted travel {:.4} rad, speed {:.3} rad/s on the nominal plant \
         ({:.4} rad, {:.3} rad/s with 70 % of its friction)\nwrote {} and {}",
        e.duration_s(),
        rig.start_rad[1],
        e.predicted_travel_rad[0],
        e.predicted_speed_rad_s[0],
        e.predicted_travel_rad[1],
        e.predicted_speed_rad_s[1],
        csv.display(),
        toml.display()
    );
    Ok(Status::Ok)
}

/// `azel identify`.
pub(crate) fn identify(args: IdentifyArgs) -> Result<Status, Failure> {
    let (plant, _) = nominal(args.scenario.as_deref())?;
    let map = match &args.columns {
        Some(s) => ColumnMap::parse(s).map_err(bad)?,
        None => ColumnMap::default(),
    };
    let logs = args
        .logs
        .iter()
        .map(|p| Log::read(p, &map))
        .collect::<Result<Vec<_>, _>>()
        .map_err(bad)?;
    let axes = match &args.axis {
        Some(a) => {
            let mut v = [false; 2];
            v[axis_index(a)] = true;
            v
        }
        None => [0, 1].map(|a| {
            logs.iter().any(|l| {
                l.axes[a]
                    .as_ref()
                    .is_some_and(|s| s.command_v.iter().any(|u| *u != 0.0))
            })
        }),
    };
    if axes == [false; 2] {
        return Err(Failure::BadInput(
            "no axis is commanded in the logs (every command is 0 V); run `azel experiment full --axis AXIS`"
                .into(),
        ));
    }
    let opts = Options {
        model: if args.model == "lugre" {
            Model::Lugre
        } else {
            Model::Static
        },
        axes,
        nominal: plant,
        confidence: args.confidence,
    };
    let id = azel_identify::run(&logs, &opts).map_err(bad)?;
    let names: Vec<String> = args.logs.iter().map(|p| p.display().to_string()).collect();
    let fragment = output::plant_fragment(&id);
    let json = output::to_json(&id, &names);
    let json_text = serde_json::to_string_pretty(&json)
        .map_err(|e| Failure::BadInput(format!("cannot write the JSON: {e}")))?;
    if let Some(dir) = &args.out {
        create(dir)?;
        write(&dir.join("plant.toml"), &fragment)?;
        write(&dir.join("identify.json"), &json_text)?;
        for (i, f) in id.fit.iter().enumerate() {
            if let Some(tr) = &f.traces {
                write(
                    &dir.join(format!("fit-{}-{}.csv", i + 1, f.axis)),
                    &output::traces_csv(tr),
                )?;
            }
        }
        azel_report::html::identify::write_identify_report(dir, &id, &names).map_err(|e| {
            Failure::BadInput(format!("{}: cannot write the report: {e}", dir.display()))
        })?;
    }
    if args.json {
        crate::outln!("{json_text}");
    } else {
        crate::out!("{fragment}");
        for f in &id.fit {
            crate::errln!(
                "fit {} {}: rate NRMSE {:.4}, angle NRMSE {:.4} ({} samples)",
                f.log,
                f.axis,
                f.rate_nrmse,
                f.angle_nrmse,
                f.samples
            );
        }
    }
    Ok(Status::Ok)
}
