//! Mission profiles switch modes bumplessly and change nothing else.
//!
//! At a segment's start the one platform controller changes mode and
//! `azel-control` re-initialises the new mode's axes so that, with the inputs of
//! that sample, they return the previous command (`initialize_output`): the
//! command at the first sample of the new segment equals the last one of the old
//! segment, up to rounding. The bound below (1e-9 V) is ten orders under the
//! jump a controller started afresh at the switch would make (computed here from
//! the same measurements), so the test tells the two apart.
//!
//! A profile of one segment at `t = 0` with the run's own mode and setpoints is
//! the run without segments: the controller sees the same setpoints at every
//! sample, so the traces are bit for bit the same.

use azel_control::{PlatformController, Setpoint};
use azel_scenario::{builtin, resolve};
use azel_sim::setup::{Commands, ControlMode, Segment};

/// The largest command jump a bumpless switch may make, V.
const BUMPLESS_V: f64 = 1e-9;

#[test]
fn slew_then_stabilize_switches_bumplessly_and_meets_its_segment_specs() {
    let s = builtin("slew-then-stabilize").unwrap().load().unwrap();
    let r = resolve(&s).unwrap();
    let out = r.run().unwrap();
    let segs = &out.summary.segments;
    assert_eq!(segs.len(), 2);
    let switch = &segs[1];
    assert_eq!(switch.mode, ControlMode::Inertial);
    for a in &switch.axes {
        eprintln!(
            "{}: command jump at the switch {:.3e} V; stabilize peak {:.4} mrad, RMS {:.4} mrad",
            a.axis, a.command_jump_v, a.peak_error_mrad, a.rms_error_mrad
        );
        assert!(a.command_jump_v < BUMPLESS_V, "{a:?}");
    }
    for a in &segs[0].axes {
        eprintln!("{}: slew precision {:.4} mrad", a.axis, a.peak_error_mrad);
    }
    assert!(out.summary.pass, "{:?}", out.summary.specs);
    assert_eq!(out.summary.specs.len(), 4);

    // The jump a controller started afresh at the switch would make.
    let t = out.trace.column("t_s").unwrap();
    let k = t.iter().position(|&x| x >= switch.start_s).unwrap();
    // The trace's segment column: 0 before the switch, 1 from its first sample on.
    let segment = out.trace.column("segment").unwrap();
    assert!(segment[..k].iter().all(|&s| s == 0.0), "slew rows");
    assert!(segment[k..].iter().all(|&s| s == 1.0), "stabilize rows");
    let col = |n: &str| out.trace.column(n).unwrap()[k];
    let meas = azel_control::Measurements {
        encoder_rad: [col("az_rad"), col("el_rad")],
        tach_rad_s: [col("az_rate_rad_s"), col("el_rate_rad_s")],
        gyro_rad_s: [col("az_gyro_rad_s"), col("el_gyro_rad_s")],
    };
    let mut fresh = PlatformController::new(r.spec.closed_loop().unwrap().config).unwrap();
    let u = fresh.step(&meas, &Setpoint::InertialRate([0.0, 0.0]));
    let prev = [
        out.trace.column("az_cmd_v").unwrap()[k - 1],
        out.trace.column("el_cmd_v").unwrap()[k - 1],
    ];
    let cold = (u[0] - prev[0]).abs().max((u[1] - prev[1]).abs());
    eprintln!("a cold start at the switch would jump by {cold:.3} V");
    assert!(cold > 1e6 * BUMPLESS_V, "{cold}");
}

#[test]
fn one_segment_with_the_runs_own_mode_is_the_run_without_segments() {
    let s = builtin("fig8-position-steps").unwrap().load().unwrap();
    let plain = resolve(&s).unwrap();
    let mut seg = plain.clone();
    let Commands::ClosedLoop(c) = &mut seg.spec.commands else {
        unreachable!()
    };
    c.segments = vec![Segment {
        name: "all".into(),
        start_s: 0.0,
        mode: c.mode,
        position: c.position.clone(),
        inertial: c.inertial.clone(),
        specs: Default::default(),
    }];
    let a = plain.run().unwrap();
    let b = seg.run().unwrap();
    assert_eq!(a.trace.len(), b.trace.len());
    for k in 0..a.trace.len() {
        assert_eq!(a.trace.row(k), b.trace.row(k), "row {k}");
    }
    assert!(b.summary.segments.len() == 1 && a.summary.segments.is_empty());
}

/// Switches while the axes move: a slew cut short at 0.3 s (mid-move), an
/// inertial segment following a rate of 0.05 rad/s, then back to position mode
/// holding a new angle while the axes still turn. Every switch is bumpless.
#[test]
fn switches_in_motion_are_bumpless_in_both_directions() {
    use azel_sim::setup::{Profile, RateSetpoints};
    let s = builtin("fig8-position-steps").unwrap().load().unwrap();
    let mut r = resolve(&s).unwrap();
    let Commands::ClosedLoop(c) = &mut r.spec.commands else {
        unreachable!()
    };
    let follow = RateSetpoints {
        azimuth: Profile::Constant { value: 0.05 },
        elevation: Profile::Constant { value: -0.05 },
    };
    let hold = azel_sim::setup::PositionSetpoints {
        azimuth: Profile::Constant { value: 0.2 },
        elevation: Profile::Constant { value: -0.1 },
    };
    c.segments = vec![
        Segment {
            name: "slew".into(),
            start_s: 0.0,
            mode: ControlMode::Position,
            position: c.position.clone(),
            inertial: Default::default(),
            specs: Default::default(),
        },
        Segment {
            name: "follow".into(),
            start_s: 0.3,
            mode: ControlMode::Inertial,
            position: Default::default(),
            inertial: follow,
            specs: Default::default(),
        },
        Segment {
            name: "hold".into(),
            start_s: 1.5,
            mode: ControlMode::Position,
            position: hold,
            inertial: Default::default(),
            specs: Default::default(),
        },
    ];
    r.spec.duration_s = 3.0;
    let out = r.run().unwrap();
    let rate = out.trace.column("az_rate_rad_s").unwrap();
    let t = out.trace.column("t_s").unwrap();
    for seg in &out.summary.segments[1..] {
        let k = t.iter().position(|&x| x >= seg.start_s).unwrap();
        assert!(
            rate[k].abs() > 1e-3,
            "{} starts in motion: {}",
            seg.name,
            rate[k]
        );
        for a in &seg.axes {
            eprintln!("{} {}: jump {:.3e} V", seg.name, a.axis, a.command_jump_v);
            assert!(a.command_jump_v < BUMPLESS_V, "{} {a:?}", seg.name);
        }
    }
}
