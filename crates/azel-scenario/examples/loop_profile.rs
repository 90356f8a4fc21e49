//! Profiling helper (not committed): the bench's closed loop of a built-in.
use azel_scenario::builtin;
use azel_sim::closed_loop::ClosedLoop;
use azel_sim::run::{CommandSource, integrator_for, realize_command};
use azel_sim::sensing::Sensing;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("fig10-inertial-lugre");
    let mut sc = match builtin(name) {
        Some(b) => b.load().unwrap(),
        None => azel_scenario::load::load_file(name).unwrap(),
    };
    if let Some(h) = args.get(2).filter(|h| !h.is_empty()) {
        sc.simulation.step_s = h.parse().unwrap();
    }
    if let Some(d) = args.get(4) {
        sc.simulation.computation_delay_s = d.parse().unwrap();
    }
    let full = args.get(3).is_some_and(|a| a == "sim");
    let r = azel_scenario::resolve(&sc).unwrap();
    let s = &r.spec;
    let t0 = std::time::Instant::now();
    if full {
        let out = azel_sim::simulate(s).unwrap();
        println!("{:?}", out.summary.numerics);
        for (axis, m) in &out.summary.metrics {
            for key in [
                "max_inertial_position_mrad",
                "rms_inertial_position_mrad",
                "max_error_mrad",
            ] {
                if let Some(x) = m.get(key) {
                    println!("{axis} {key} {x:.8}");
                }
            }
        }
    } else {
        let mut cl = ClosedLoop::new(s.closed_loop().unwrap()).unwrap();
        let mut it = integrator_for(s);
        let mut sensing = Sensing::new(s).unwrap();
        let period = s.simulation.sample_period_s();
        let steps = s.simulation.steps_per_sample();
        let n = (s.duration_s / period).round() as u64;
        let d = s.simulation.computation_delay_s;
        let mut held = [0.0; 2];
        for k in 0..n {
            let t = k as f64 * period;
            let meas = sensing.measure(s, &it);
            let u = realize_command(s, cl.command(t, &meas));
            it.advance_steps_switching([held, u], t + d, t, 1, steps)
                .unwrap();
            held = u;
        }
        println!("{:?} {:?}", it.stats(), it.state());
    }
    eprintln!("{:.3} s", t0.elapsed().as_secs_f64());
}
