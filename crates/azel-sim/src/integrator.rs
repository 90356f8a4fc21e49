//! Integration of the plant between controller samples, with exact stick/slip.
//!
//! **Method.** A fixed-step exponential Runge-Kutta method of order 4 (Cox and
//! Matthews' ETDRK4). The LuGre bristle equation is linear in `z` at a fixed
//! velocity, `dz/dt = -lambda(v) z + v`, with a rate `lambda = sigma_0 |v| / g(v)` that
//! is large while sliding fast (stiff: `lambda h` reaches 100 at a few rad/s with a
//! 1 ms step). ETDRK4 integrates the linear part `-lambda_n z` exactly, with
//! `lambda_n` frozen at the start of each step, and the rest explicitly; so it is
//! stable at any sliding speed and exact for the steady sliding state. Every other
//! component (and all components for the static and frictionless laws) has a zero
//! linear part, where ETDRK4 is exactly the classical RK4.
//!
//! **Stick/slip and reversals.** Friction is not smooth at zero velocity: the static
//! law (3) is discontinuous there and LuGre's `|v|` and `g(v)` have kinks. Each axis
//! therefore carries a mode ([`AxisMode`]): stuck (static law only: velocity and
//! acceleration exactly zero) or sliding on one side of the curve, whose smooth law
//! is used across the whole step. After each step the integrator checks the events:
//! a sliding axis whose velocity changed sign, a stuck axis whose net torque left
//! `[-F_s-, F_s+]`. It locates the earliest one by a bracketed root search over the
//! step length (Illinois regula falsi, to 1e-12 s), restarts from there, and switches
//! the mode: a static axis arriving at zero velocity sticks if its net torque is
//! within the breakaway torque of the side it pushes, else slides the other way; a
//! LuGre axis changes side of `g`. The breakaway torque thus holds an axis exactly,
//! and events do not cost the method its order.
//!
//! **Gyros** are advanced by their exact discretization over each accepted step
//! (first-order hold of the true inertial rate between the step's ends).
//!
//! Accuracy and cost are measured in `tests/convergence.rs` and `benches/`.

use azel_plant::friction::stribeck;
use azel_plant::sensors::{GyroParams, GyroState, GyroStep};
use azel_plant::{AXIS_NAMES, BaseState, FrictionModel};

use crate::phi::phi123_with_expm1;
use crate::plant_model::{AngleTrig, AxisMode, N, PlantModel, V, Z};
use crate::{Numerics, SimError};

/// Time tolerance of event location, s.
const EVENT_TIME_TOL_S: f64 = 1e-12;
/// A bristle deflection beyond this is taken as divergence, rad.
const MAX_BRISTLE_RAD: f64 = 1.0;

/// The kind of a located event.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    /// A sliding axis's velocity crossed zero.
    Reversal,
    /// A stuck axis's net torque exceeded its breakaway torque.
    Breakaway,
}

/// The plant's continuous state, its friction modes, the gyros, and the clock.
#[derive(Debug, Clone)]
pub struct Integrator {
    model: PlantModel,
    y: [f64; N],
    t: f64,
    modes: [AxisMode; 2],
    gyro: [GyroState; 2],
    gyro_params: GyroParams,
    gyro_step: GyroStep,
    step_s: f64,
    max_rate_rad_s: f64,
    /// Inertial rates at the current time (the gyro input at the next step's start).
    omega: [f64; 2],
    base_now: BaseState,
    /// The base state at the end of the last trial step, reused when it is accepted.
    base_end: (f64, BaseState),
    stats: Numerics,
}

impl Integrator {
    /// A new integrator at `t = 0` with state `y0` (bristles as given, usually 0).
    /// Axes at rest start stuck under the static law; gyros start settled on the
    /// initial inertial rates.
    pub fn new(
        model: PlantModel,
        y0: [f64; N],
        gyro_params: GyroParams,
        step_s: f64,
        max_rate_rad_s: f64,
    ) -> Self {
        let base_now = model.base.at(0.0);
        let omega = model.inertial_rates_rad_s(&y0, &base_now);
        let modes = [0, 1].map(|i| {
            let v = y0[V + i];
            match model.params.friction_model {
                FrictionModel::Static if v == 0.0 => AxisMode::Stuck,
                _ => AxisMode::Sliding {
                    direction: if v < 0.0 { -1.0 } else { 1.0 },
                },
            }
        });
        Integrator {
            gyro: omega.map(GyroState::settled),
            gyro_step: GyroStep::new(&gyro_params, step_s),
            gyro_params,
            model,
            y: y0,
            t: 0.0,
            modes,
            step_s,
            max_rate_rad_s,
            omega,
            base_now,
            base_end: (0.0, base_now),
            stats: Numerics::default(),
        }
    }

    /// The plant model.
    pub fn model(&self) -> &PlantModel {
        &self.model
    }

    /// Current time, s.
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// Current state vector (layout in [`crate::plant_model`]).
    pub fn state(&self) -> &[f64; N] {
        &self.y
    }

    /// Current friction modes.
    pub fn modes(&self) -> &[AxisMode; 2] {
        &self.modes
    }

    /// Gyro outputs (measured inertial rates), rad/s.
    pub fn gyro_rates_rad_s(&self) -> [f64; 2] {
        [self.gyro[0].rate_rad_s, self.gyro[1].rate_rad_s]
    }

    /// True inertial rates at the current time, rad/s.
    pub fn inertial_rates_rad_s(&self) -> [f64; 2] {
        self.omega
    }

    /// The base's state at the current time.
    pub fn base_state(&self) -> &BaseState {
        &self.base_now
    }

    /// Counters of steps, derivative evaluations and events.
    pub fn stats(&self) -> Numerics {
        self.stats
    }

    /// Advances by `steps` plant steps of the nominal length with the amplifier
    /// commands held (zero-order hold), ending exactly at `t + steps * step_s`
    /// measured from `t_start` (so the clock does not drift).
    pub fn advance(
        &mut self,
        command_v: [f64; 2],
        t_start: f64,
        steps: u32,
    ) -> Result<(), SimError> {
        self.advance_steps(command_v, t_start, 1, steps)
    }

    /// Advances through the nominal steps `first..=last` of the step grid that
    /// starts at `t_start` (step `k` ends at `t_start + k * step_s`) with the
    /// amplifier commands held; no step when `first > last`. The current time must
    /// lie in `[t_start + (first - 1) step_s, t_start + first step_s)`, so the first
    /// step may be partial (it starts where a split of the sample left off).
    pub fn advance_steps(
        &mut self,
        command_v: [f64; 2],
        t_start: f64,
        first: u32,
        last: u32,
    ) -> Result<(), SimError> {
        let drive = self.model.drive_torque_nm(command_v);
        for k in first..=last {
            let t_end = t_start + f64::from(k) * self.step_s;
            self.advance_to(t_end, drive)?;
        }
        Ok(())
    }

    /// Advances to `t_end` with the amplifier commands held, in one step (cut by
    /// events as every step is): a partial step, to the instant a new command
    /// takes effect inside a nominal step (`t_end` no later than the current
    /// time plus `step_s`).
    pub fn advance_until(&mut self, command_v: [f64; 2], t_end: f64) -> Result<(), SimError> {
        let drive = self.model.drive_torque_nm(command_v);
        self.advance_to(t_end, drive)
    }

    /// Integrates to `t_end` (one nominal step, possibly cut by events).
    fn advance_to(&mut self, t_end: f64, drive: [f64; 2]) -> Result<(), SimError> {
        // A guard against an event cascade that makes no progress.
        for _ in 0..64 {
            self.apply_pending_events(drive);
            let s = t_end - self.t;
            if s <= EVENT_TIME_TOL_S {
                self.t = t_end;
                return Ok(());
            }
            let y1 = self.trial_step(s, drive);
            match self.earliest_event(s, &y1, drive) {
                None => {
                    self.accept(y1, s, t_end)?;
                    return Ok(());
                }
                Some((axis, kind, s_hit, y_hit)) => {
                    let t_hit = self.t + s_hit;
                    self.accept(y_hit, s_hit, t_hit)?;
                    self.apply_event(axis, kind, drive);
                }
            }
        }
        Err(SimError::Diverged {
            t_s: self.t,
            what: "the friction events did not resolve within one step (chattering stick/slip)"
                .into(),
        })
    }

    /// One ETDRK4 step of length `s` from the current state with the modes held.
    fn trial_step(&mut self, s: f64, drive: [f64; 2]) -> [f64; N] {
        self.stats.derivative_evaluations += 4;
        let m = &self.model;
        let modes = &self.modes;
        let y0 = &self.y;
        // The linear part is frozen at the velocity predicted for mid-step, the
        // best single value over the step (a start-of-step value misses most of the
        // change of lambda during a breakaway).
        // The stages take sin/cos of the angles by angle addition from y0's.
        let trig = AngleTrig::at(y0);
        let f0 = m.derivative_with(y0, modes, drive, &self.base_now, &trig);
        let mut y_mid = *y0;
        y_mid[V] += 0.5 * s * f0[V];
        y_mid[V + 1] += 0.5 * s * f0[V + 1];
        let lam = m.lugre_rates(&y_mid);
        // Linear coefficient c of each component (non-zero only for the z's).
        let mut c = [0.0; N];
        c[Z] = -lam[0];
        c[Z + 1] = -lam[1];
        let base_mid = m.base.at(self.t + 0.5 * s);
        let base_end = m.base.at(self.t + s);
        self.base_end = (self.t + s, base_end);
        // N(y) = f(y) - c y
        let nl = |y: &[f64; N], base: &BaseState| {
            let mut f = m.derivative_with(y, modes, drive, base, &trig);
            f[Z] -= c[Z] * y[Z];
            f[Z + 1] -= c[Z + 1] * y[Z + 1];
            f
        };
        if lam == [0.0; 2] {
            // Classical RK4 (ETDRK4 with a zero linear part).
            let k1 = f0;
            let ya = add(y0, 0.5 * s, &k1);
            let k2 = nl(&ya, &base_mid);
            let yb = add(y0, 0.5 * s, &k2);
            let k3 = nl(&yb, &base_mid);
            let yc = add(y0, s, &k3);
            let k4 = nl(&yc, &base_end);
            let mut y1 = *y0;
            for j in 0..N {
                y1[j] += s / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
            }
            return y1;
        }
        // Coefficients per component: e^{x/2}, (s/2) phi1(x/2), e^x and the weights.
        let mut e2 = [1.0; N];
        let mut q = [0.5 * s; N];
        let mut e = [1.0; N];
        let mut w = [[s / 6.0, s / 3.0, s / 6.0]; N];
        for j in [Z, Z + 1] {
            let x = c[j] * s;
            // One expm1 gives every exponential: e^{x/2} = 1 + m,
            // e^x - 1 = m (m + 2), phi_1(x/2) = m / (x/2).
            let m = (0.5 * x).exp_m1();
            e2[j] = 1.0 + m;
            e[j] = e2[j] * e2[j];
            q[j] = 0.5 * s * if x == 0.0 { 1.0 } else { m / (0.5 * x) };
            let [p1, p2, p3] = phi123_with_expm1(x, m * (m + 2.0));
            w[j] = [
                s * (p1 - 3.0 * p2 + 4.0 * p3),
                s * 2.0 * (p2 - 2.0 * p3),
                s * (4.0 * p3 - p2),
            ];
        }
        let mut nu = f0;
        nu[Z] -= c[Z] * y0[Z];
        nu[Z + 1] -= c[Z + 1] * y0[Z + 1];
        let mut a = [0.0; N];
        for j in 0..N {
            a[j] = e2[j] * y0[j] + q[j] * nu[j];
        }
        let na = nl(&a, &base_mid);
        let mut b = [0.0; N];
        for j in 0..N {
            b[j] = e2[j] * y0[j] + q[j] * na[j];
        }
        let nb = nl(&b, &base_mid);
        let mut cc = [0.0; N];
        for j in 0..N {
            cc[j] = e2[j] * a[j] + q[j] * (2.0 * nb[j] - nu[j]);
        }
        let nc = nl(&cc, &base_end);
        let mut y1 = [0.0; N];
        for j in 0..N {
            y1[j] = e[j] * y0[j] + w[j][0] * nu[j] + w[j][1] * (na[j] + nb[j]) + w[j][2] * nc[j];
        }
        y1
    }

    /// The value of an axis's event function at `y`: non-negative while no event,
    /// negative once the event has happened.
    fn event_value(&self, axis: usize, y: &[f64; N], drive: [f64; 2]) -> Option<(Event, f64)> {
        match (self.model.params.friction_model, self.modes[axis]) {
            (FrictionModel::None, _) => None,
            (_, AxisMode::Sliding { direction }) => {
                Some((Event::Reversal, direction * y[V + axis]))
            }
            (_, AxisMode::Stuck) => {
                let f = &self.model.params.axes()[axis].friction;
                let net = self.model.net_torque_nm(y, drive, &self.base_now)[axis];
                Some((
                    Event::Breakaway,
                    (f.positive.static_nm - net).min(f.negative.static_nm + net),
                ))
            }
        }
    }

    /// Finds the earliest event within a trial step of length `s` ending in `y1`:
    /// the axis, the kind, the located step length and the state just past the event.
    fn earliest_event(
        &mut self,
        s: f64,
        y1: &[f64; N],
        drive: [f64; 2],
    ) -> Option<(usize, Event, f64, [f64; N])> {
        let mut best: Option<(usize, Event, f64, [f64; N])> = None;
        for axis in 0..2 {
            let Some((kind, g1)) = self.event_value(axis, y1, drive) else {
                continue;
            };
            if g1 >= 0.0 {
                continue;
            }
            let (s_hit, y_hit) = self.locate(axis, s, g1, *y1, drive);
            if best.as_ref().is_none_or(|b| s_hit < b.2) {
                best = Some((axis, kind, s_hit, y_hit));
            }
        }
        if best.is_some() {
            self.stats.events += 1;
        }
        best
    }

    /// Bracketed root search for the event of `axis` over the step length: returns
    /// the step length just past the crossing and the state there.
    fn locate(
        &mut self,
        axis: usize,
        s: f64,
        g_end: f64,
        y_end: [f64; N],
        drive: [f64; 2],
    ) -> (f64, [f64; N]) {
        let g0 = self
            .event_value(axis, &self.y, drive)
            .map_or(0.0, |(_, g)| g.max(0.0));
        let (mut lo, mut g_lo) = (0.0, g0);
        let (mut hi, mut g_hi, mut y_hi) = (s, g_end, y_end);
        let mut side = 0i8;
        for _ in 0..100 {
            if hi - lo <= EVENT_TIME_TOL_S {
                break;
            }
            let secant = lo + (hi - lo) * g_lo / (g_lo - g_hi);
            // Bisect when the secant is unusable (no positive end yet, or non-finite);
            // keep the trial strictly inside the bracket.
            let margin = 1e-3 * (hi - lo);
            let m = if g_lo > 0.0 && secant.is_finite() {
                secant.max(lo + margin).min(hi - margin)
            } else {
                0.5 * (lo + hi)
            };
            let y_m = self.trial_step(m, drive);
            let g_m = self.event_value(axis, &y_m, drive).map_or(0.0, |(_, g)| g);
            if g_m < 0.0 {
                hi = m;
                g_hi = g_m;
                y_hi = y_m;
                if side == -1 {
                    g_lo *= 0.5; // Illinois: the retained end shrinks its weight.
                }
                side = -1;
            } else {
                lo = m;
                g_lo = g_m;
                if side == 1 {
                    g_hi *= 0.5;
                }
                side = 1;
            }
        }
        (hi, y_hi)
    }

    /// Switches the mode of `axis` at the current state after its event.
    fn apply_event(&mut self, axis: usize, kind: Event, drive: [f64; 2]) {
        let model = self.model.params.friction_model;
        match (kind, model) {
            (Event::Reversal, FrictionModel::Static) => self.arrive_at_rest(axis, drive),
            (Event::Reversal, _) => {
                let d = self.modes[axis].direction();
                self.modes[axis] = AxisMode::Sliding { direction: -d };
            }
            (Event::Breakaway, _) => {
                let net = self.model.net_torque_nm(&self.y, drive, &self.base_now)[axis];
                let f = &self.model.params.axes()[axis].friction;
                let direction = stribeck::breakaway_direction(f, net).unwrap_or(net.signum());
                self.modes[axis] = AxisMode::Sliding { direction };
            }
        }
    }

    /// A static-law axis reaching zero velocity: it sticks while the net torque is
    /// within the breakaway torque of the side it pushes, else slides that way.
    fn arrive_at_rest(&mut self, axis: usize, drive: [f64; 2]) {
        self.y[V + axis] = 0.0;
        let net = self.model.net_torque_nm(&self.y, drive, &self.base_now)[axis];
        let f = &self.model.params.axes()[axis].friction;
        self.modes[axis] = match stribeck::breakaway_direction(f, net) {
            Some(direction) => AxisMode::Sliding { direction },
            None => AxisMode::Stuck,
        };
        self.omega = self.model.inertial_rates_rad_s(&self.y, &self.base_now);
    }

    /// Events already due at the current state (a new command made a stuck axis
    /// break away; a velocity sits past zero after another axis's event).
    fn apply_pending_events(&mut self, drive: [f64; 2]) {
        for axis in 0..2 {
            if let Some((kind, g)) = self.event_value(axis, &self.y, drive)
                && g < 0.0
            {
                self.stats.events += 1;
                self.apply_event(axis, kind, drive);
            }
        }
    }

    /// Accepts a step of length `s` ending at `t_new` in state `y1`.
    fn accept(&mut self, y1: [f64; N], s: f64, t_new: f64) -> Result<(), SimError> {
        self.stats.steps += 1;
        let base1 = if self.base_end.0 == self.t + s {
            self.base_end.1
        } else {
            self.model.base.at(t_new)
        };
        let omega1 = self.model.inertial_rates_rad_s(&y1, &base1);
        // A nominal step (its length differs from step_s only by the clock's
        // rounding, ~1e-15 s at t ~ 100 s) reuses the precomputed transition.
        let step = if (s - self.step_s).abs() <= 1e-12 {
            self.gyro_step
        } else {
            GyroStep::new(&self.gyro_params, s)
        };
        for ((g, w0), w1) in self.gyro.iter_mut().zip(self.omega).zip(omega1) {
            g.advance(&step, w0, w1);
        }
        self.y = y1;
        self.t = t_new;
        self.omega = omega1;
        self.base_now = base1;
        self.check_divergence()
    }

    /// Stops a run whose state is non-finite or runs away, saying when and where.
    fn check_divergence(&self) -> Result<(), SimError> {
        const NAMES: [&str; N] = [
            "psi_rad",
            "theta_rad",
            "psi_dot_rad_s",
            "theta_dot_rad_s",
            "z_psi_rad",
            "z_theta_rad",
            "phi_az_rad",
            "phi_el_rad",
        ];
        for (j, v) in self.y.iter().enumerate() {
            if !v.is_finite() {
                return Err(self.diverged(format!("state {} = {v} is not finite", NAMES[j])));
            }
        }
        for i in 0..2 {
            let v = self.y[V + i];
            if v.abs() > self.max_rate_rad_s {
                return Err(self.diverged(format!(
                    "{} rate {} = {v:.6e} rad/s exceeds simulation.max_rate_rad_s = {}",
                    AXIS_NAMES[i],
                    NAMES[V + i],
                    self.max_rate_rad_s
                )));
            }
            let z = self.y[Z + i];
            if z.abs() > MAX_BRISTLE_RAD {
                return Err(self.diverged(format!(
                    "{} LuGre bristle deflection {} = {z:.6e} rad exceeds {MAX_BRISTLE_RAD} rad",
                    AXIS_NAMES[i],
                    NAMES[Z + i]
                )));
            }
            let g = self.gyro[i].rate_rad_s;
            if !g.is_finite() {
                return Err(
                    self.diverged(format!("{} gyro output = {g} is not finite", AXIS_NAMES[i]))
                );
            }
        }
        Ok(())
    }

    fn diverged(&self, what: String) -> SimError {
        SimError::Diverged { t_s: self.t, what }
    }
}

#[inline]
fn add(y: &[f64; N], h: f64, k: &[f64; N]) -> [f64; N] {
    let mut out = *y;
    for j in 0..N {
        out[j] += h * k[j];
    }
    out
}
