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
//! and events do not cost the method its order. The trial steps of a search all
//! start from the same state, so they share its first stage, evaluated once
//! (bit-identical to evaluating it per trial; 16 % fewer evaluations on a stiff
//! two-mass axis whose motor chatters, 1 % with noisy sensors).
//!
//! **End stops.** A contact's torque `-k (q - q_end) - c q_dot` starts and ends
//! with a jump of `c q_dot`. The contact is a mode too (`PlantModel::stops`):
//! its torque is held over the step as the mode says, and the onset (the axis
//! past a stop) and the end (back inside) are located by the same regula falsi
//! to 1e-12 s, so a bounce keeps the method's order (`tests/disturbance.rs`:
//! the restitution at order 3.9, 6e-5 off its closed form at 0.5 ms, where the
//! unlocated onset left 1.7 %).
//!
//! **LuGre reversals.** Up to a located reversal the right-hand side stays on
//! the branch of the last one (`|v|` taken as `direction v`,
//! `azel_plant::friction::lugre::terms_on`), so a trial step that crosses
//! zero is the smooth continuation of the branch and its continuous extension
//! is accurate past the crossing. The zero is found on that extension (no
//! plant evaluation, error `O(h^4)`), a trial step is aimed just past it, and
//! the reversal is taken there if it lands within a window past the zero
//! (`reversal_window_s`: 1 ns, widened as `h^4` at long steps, 10 us at 1 ms),
//! else Newton steps and the regula falsi narrow it to the window. Before, the
//! law followed the sign of `v` inside a step, so a crossing step straddled
//! the kink and its estimate was off by microseconds: a reversal cost about
//! 21 evaluations beyond its step, now about 9 (with noisy sensors, 12,800
//! reversals in the paper's 160 s: 1.15 M evaluations in all before, 0.76 M now).
//!
//! **Current loop.** The drive torque follows the held torque command through
//! the exact first-order lag of `azel_plant::actuator::CurrentLoop`,
//! `T(t) = T_c + (T_0 - T_c) e^{-w_c (t - t_0)}` from the instant `t_0` the
//! command changed: a known function of time, not a state. The event functions
//! (breakaway, arrival at rest) read it at their exact instant. The stages take
//! exponentially fitted torques: the start value `T(t_n)` and, at the mid and end
//! stages, `T_c + D (6 phi_2(x) - 1)/2` and `T_c + D (6 phi_1(x) - 12 phi_2(x) + 1)`
//! (`D = T(t_n) - T_c`, `x = -w_c s`), which differ from `T(t)` at those instants by
//! `O(x^3)` and make the RK4 weights integrate the transient exactly: the
//! velocity gains `D s phi_1(x)`, the angle `D s^2 phi_2(x)`, the exact integrals
//! of `D e^{-w_c t}`. So a torque step is exact on a rigid axis (to rounding,
//! whatever `w_c h`), and the method keeps its order elsewhere. An ideal current
//! loop (`T = T_c` at once) takes no exponential.
//!
//! **A command change inside a step.** The computation delay puts each new
//! command at `t_k + d`, inside a step; the step is not cut there. The drive
//! torque over the step is a known function of time, `T(t)`: the current loop's
//! lag towards the old target until the change, then towards the new one from
//! the torque reached (a jump with an ideal loop). Its exact response on a
//! rigid axis, `u(t) = int_0^t T / J` (rate) and `U(t) = int_0^t (t - s) T(s) ds / J`
//! (angle, and the inertial angle it integrates into), closed forms in
//! `phi_1`, `phi_2` per piece, is taken out of the state: the step integrates
//! the shifted variables `v - u`, `q - U`, `phi - U`, whose right-hand side
//! (friction, coupling, base) reads the true state `shifted + (U, u)` at each
//! stage and no longer holds the torque's jump (`J` frozen at the step's
//! start; its change within a step is second order). A frictionless rigid axis
//! is therefore exact whatever `d` (`tests/timing.rs`: the design's delayed ZOH
//! to rounding), and the default step can be the whole sample (one step per
//! sample where cutting took two). The friction still sees a velocity with a
//! kink at `t_k + d`, inside the step: the kink's local error makes the
//! method's order 2 there (observed 1.8-3.7 in `tests/jitter.rs`), at a size
//! that keeps every paper scenario within 0.1 % of its step-converged spec
//! values at one step per sample (`azel-scenario/tests/step_convergence.rs`).
//! A static-law axis held stuck takes no shift (the drive does not move it).
//! On a two-mass axis the shift is the drive's exact response through the
//! shaft: the common mode's rigid response (`J_m + J_l`) plus the twist's
//! forced response from rest (`torsion::TwistDrive`, closed forms in `e^{tL}`
//! and `phi_1`), on the motor and load sides by their shares. It solves the
//! shaft's linear part with the drive exactly, so the shifted variables see
//! the shaft's block and no torque: a frictionless two-mass axis is exact at
//! any delay (`tests/timing.rs`: the design's sampled two-mass loop to 1e-13)
//! and is not cut at the change (three steps per sample where two now do).
//! Where friction acts on the motor the step is still cut there: the light
//! motor's friction would see the kink of its rate, whose error (at the
//! built-in 123 Hz shaft with LuGre, 8e-4 of the pointing against 8e-5 cut)
//! costs more accuracy than the third step costs time (12 %).
//!
//! **Two-mass axes** (`azel_plant::resonance`): the shaft's torsional oscillator
//! (the twist `q_m - q` and its rate) is a second linear part, a 2x2 block per
//! axis frozen at the step's start (load inertia at the start's elevation; the
//! locked-load block while static friction holds the motor side), taken exactly
//! by the same ETDRK4 through its matrix `phi` functions ([`crate::torsion`]).
//! A stiff shaft therefore never forces a small step: a 9.5 kHz mode at the
//! default 0.5 ms step (`w h = 30`) conserves the undamped shaft's energy to
//! 1e-10 and a 123 Hz mode's frequency comes out within 1e-4
//! (`tests/resonance.rs`); the rest (friction, drive, coupling) keeps the
//! method's order (observed > 3 with LuGre on the motor side, same test). A
//! rigid axis takes exactly the operations it took before (bit-identical traces).
//!
//! **Gyros** are advanced by their exact discretization over each accepted step,
//! the true inertial rate held as the parabola through its values at the step's
//! start, middle and end (`GyroState::advance_quadratic`), the middle value from
//! RK4's continuous extension of order 3 (free: the step's own stages). Where
//! the command changes inside the step the rate has a kink there, so the gyro
//! takes two parabolas, on each side of the change, through the continuous
//! extension at their middles and at the change (plus the drive's exact
//! response `u`): exact for a piecewise-linear rate, as the timing test needs. The
//! error is third order in the step where the rate is smooth; events cut the
//! steps where it is not. The first-order hold used before (second order) was
//! the cause of the 0.6 % step error of the static-friction pointing at the
//! default 0.5 ms step: the gyro, a 2nd-order filter of the rate, lags by
//! `h^2 w''/12` per step, largest at the stick/slip episodes where the
//! acceleration varies fastest; a 1/8-step first-order hold took it to 1.3e-4,
//! the parabola to 2.6e-4 at no cost (`azel-scenario/tests/step_convergence.rs`:
//! every paper scenario's spec values within 0.1 % of their step-converged
//! values at the default step). On a two-mass axis the middle value comes
//! from the step's exponential continuous extension (the shaft's block at
//! half the step, `TorsionBlock::dense`; exact for a forcing quadratic in
//! time, RK4's extension where the block is zero). Before, a two-mass axis
//! put both gyros on the first-order hold: the load's gyro lost about
//! `(w h)^2 / 8` of the mode's oscillation, and on the stiff 835 Hz shaft with
//! LuGre on its motor one step per half sample came out 13 times its resolved
//! pointing, now 3 % off (`azel-scenario/tests/step_convergence.rs`); at the
//! built-in 123 Hz shaft with LuGre, 5e-5 off converged at the default step,
//! 2e-5 now; `elevation-mode`'s rigid azimuth had read the hold across the
//! command change's kink (5.6e-4 off), exact now.
//!
//! Accuracy and cost are measured in `tests/convergence.rs` and `benches/`.

use azel_plant::actuator::CurrentLoop;
use azel_plant::disturbance::StopContact;
use azel_plant::friction::stribeck;
use azel_plant::sensors::{GyroParams, GyroState, GyroStep};
use azel_plant::{AXIS_NAMES, BaseState, FrictionModel};

use crate::phi::{phi123, phi123_with_expm1};
use crate::plant_model::{AngleTrig, AxisMode, N, PHI, PlantModel, Q, QM, V, VM, Z};
use crate::torsion::{Op, TorquePiece, TorsionBlock, TwistDrive};
use crate::{Numerics, SimError};

/// Time tolerance of event location, s.
const EVENT_TIME_TOL_S: f64 = 1e-12;
/// Bracket of a LuGre velocity reversal at short steps, s: the reversal is
/// taken within this much past the zero of the velocity (`reversal_window_s`). LuGre
/// is continuous at `v = 0` (only its derivative kinks), so the kink falling this
/// far off the step boundary, where the velocity is `|a| delta`, costs a local
/// error of order `jump x |a| delta^2`, far below the step's own
/// (`tests/convergence.rs` keeps the fourth order down to 1e-12 rad).
const LUGRE_REVERSAL_BRACKET_S: f64 = 1e-9;
/// The window past the zero of the velocity within which a LuGre reversal
/// located in a trial step of length `s` is taken, s: [`LUGRE_REVERSAL_BRACKET_S`],
/// widened to `10 us (s / 1 ms)^4` at long steps. The kink falling `delta` off
/// the step boundary costs a local error of order `|a| delta^2` in the bristle
/// deflection (1e-10 rad at `|a| = 1 rad/s^2` and 10 us, a friction impulse
/// the presliding spring absorbs in milliseconds), which scales as `s^8` with
/// the window, far below the step's own `O(s^5)`. Where the command changes
/// inside the step, the trial steps' own kink (module docs) puts their zero
/// microseconds off the estimate; with the window the first trial step is the
/// answer for three reversals in four at 1 ms.
#[inline]
fn reversal_window_s(s: f64) -> f64 {
    let r = s / 1e-3;
    LUGRE_REVERSAL_BRACKET_S.max(1e-5 * (r * r) * (r * r))
}

/// A bristle deflection beyond this is taken as divergence, rad.
const MAX_BRISTLE_RAD: f64 = 1.0;

/// The kind of a located event.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    /// A sliding axis's velocity crossed zero.
    Reversal,
    /// A stuck axis's net torque exceeded its breakaway torque.
    Breakaway,
    /// An axis reached an end stop or left it.
    Stop,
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
    /// The current loops of the two axes, their interval starting at `current_t0`.
    current: [CurrentLoop; 2],
    /// The instant the held torque command last changed, s.
    current_t0: f64,
    /// A command change inside the coming steps (the computation delay's
    /// instant `t_k + d`): at that time the drive targets become these, N m.
    pending: Option<(f64, [f64; 2])>,
    stats: Numerics,
    /// Whether an axis has a two-mass model (its torsion is taken exactly).
    has_resonance: bool,
    /// The sines and cosines of the current state's angles (and harmonics).
    trig: AngleTrig,
    /// A base state from `BaseTrajectory::at` within [`BASE_ANCHOR_S`] of the
    /// current time: the stages' base states are advanced from it.
    base_anchor: BaseState,
    /// The gyro transitions of the two last partial step lengths (the cuts at
    /// `t_k + d` repeat them every sample).
    gyro_partial: [GyroStep; 2],
    /// Which of `gyro_partial` the next new length replaces.
    gyro_partial_next: usize,
    /// The stages of the last rigid trial step, for its continuous extension.
    dense: DenseStep,
    /// Each axis's torsional blocks of recent steps (two-mass axes).
    torsion_cache: [TorsionCache; 2],
    /// The right-hand side at the current state with the drive torque it was
    /// evaluated at: every trial step from one state (an event's search takes
    /// several) shares its first stage. Cleared when the state or a mode changes.
    start_derivative: Option<([f64; 2], [f64; N])>,
}

/// An axis's torsional blocks of its recent steps, by step length, load
/// inertia and stuck motor: they repeat from sample to sample (a step cut at
/// the command change takes three lengths, the elevation's load inertia is
/// constant), and building one costs its matrix exponential and `phi`
/// functions. A hit returns the block as built, so the cache changes no
/// result.
#[derive(Debug, Clone, Copy, Default)]
struct TorsionCache {
    entries: [Option<TorsionEntry>; 4],
    /// The entry the next new key replaces (round robin).
    next: usize,
}

/// A cached block with its key (step length, load inertia, motor stuck);
/// `None` for a pair the block refuses (not oscillatory).
type TorsionEntry = ((f64, f64, bool), Option<TorsionBlock>);

impl TorsionCache {
    /// The index of the entry for `key`, built by `make` when missing.
    #[inline]
    fn find_or_insert(
        &mut self,
        key: (f64, f64, bool),
        make: impl FnOnce() -> Option<TorsionBlock>,
    ) -> usize {
        if let Some(k) = self
            .entries
            .iter()
            .position(|e| e.as_ref().is_some_and(|(k, _)| *k == key))
        {
            return k;
        }
        let k = self.next;
        self.entries[k] = Some((key, make()));
        self.next = (k + 1) % self.entries.len();
        k
    }

    /// The block of entry `k`.
    #[inline]
    fn block(&self, k: usize) -> Option<&TorsionBlock> {
        self.entries[k].as_ref().and_then(|(_, b)| b.as_ref())
    }
}

/// What a trial step on rigid axes leaves for its continuous extension: the
/// length and the stages (RK4's slopes for the angles and rates, which have no
/// linear part).
#[derive(Debug, Clone, Copy)]
struct DenseStep {
    s: f64,
    k: [[f64; N]; 4],
}

/// The largest distance of a stage's time from the base anchor, s (then the
/// anchor is evaluated afresh, so the angle addition never chains).
const BASE_ANCHOR_S: f64 = 2e-3;

/// One axis's drive torque over a step in which its target changes: the
/// current loop's lag towards `old_nm` from `start_nm` on `[0, a_s)`, then
/// towards `new_nm` from `switch_nm` (the torque reached at `a_s`), time from
/// the step's start.
#[derive(Debug, Clone, Copy)]
struct SwitchingTorque {
    rate_per_s: f64,
    a_s: f64,
    start_nm: f64,
    old_nm: f64,
    switch_nm: f64,
    new_nm: f64,
}

impl SwitchingTorque {
    /// The moments of one exponential piece `T_c + D e^{-w t}` of length `l`:
    /// `(int_0^l T, int_0^l (l - t) T)`.
    #[inline]
    fn piece(&self, target: f64, start: f64, l: f64) -> (f64, f64) {
        if l <= 0.0 {
            return (0.0, 0.0);
        }
        let d = if self.rate_per_s.is_infinite() {
            0.0
        } else {
            start - target
        };
        if d == 0.0 {
            return (target * l, 0.5 * target * l * l);
        }
        let [p1, p2, _] = phi123(-self.rate_per_s * l);
        (
            target * l + d * l * p1,
            0.5 * target * l * l + d * l * l * p2,
        )
    }

    /// The torque at `x` after the step's start, N m.
    #[inline]
    fn at(&self, x: f64) -> f64 {
        let (target, start, e) = if x < self.a_s {
            (self.old_nm, self.start_nm, x)
        } else {
            (self.new_nm, self.switch_nm, x - self.a_s)
        };
        if self.rate_per_s.is_infinite() {
            return target;
        }
        target + (start - target) * (-self.rate_per_s * e).exp()
    }

    /// The two pieces as the twist's response reads them ([`TwistDrive`]).
    fn pieces(&self) -> [TorquePiece; 2] {
        let excess = |start: f64, target: f64| {
            if self.rate_per_s.is_infinite() {
                0.0
            } else {
                start - target
            }
        };
        [
            TorquePiece {
                start_s: 0.0,
                target_nm: self.old_nm,
                excess_nm: excess(self.start_nm, self.old_nm),
                rate_per_s: self.rate_per_s,
            },
            TorquePiece {
                start_s: self.a_s,
                target_nm: self.new_nm,
                excess_nm: excess(self.switch_nm, self.new_nm),
                rate_per_s: self.rate_per_s,
            },
        ]
    }

    /// `(int_0^x T, int_0^x (x - t) T)`.
    #[inline]
    fn moments(&self, x: f64) -> (f64, f64) {
        let a = self.a_s.min(x);
        let (i0a, i1a) = self.piece(self.old_nm, self.start_nm, a);
        let (i0b, i1b) = self.piece(self.new_nm, self.switch_nm, x - a);
        (i0a + i0b, (x - a) * i0a + i1a + i1b)
    }
}

/// The drive's exact response over a step in which the command changes, at
/// the stage times `k` = start, mid, end: the torque `T(t_k)`, N m, the angle
/// `int_0^t (t - u) T du / J` (rad) and rate `int_0^t T du / J` (rad/s) it adds
/// (`J` the axis's inertia at the step's start), and the acceleration `T / J`.
/// On a two-mass axis the response of the shaft's linear system: the common
/// mode's (`J = J_m + J_l`) plus the twist's ([`TwistDrive`]) on the motor
/// and the load sides.
#[derive(Debug, Clone, Copy)]
struct DriveShift {
    /// The change's instant after the step's start, s.
    a_s: f64,
    torque: StageTorques,
    /// The load's (a rigid axis's) angle and rate at the stage times, then at
    /// `a/2`, `a`, `(a + s)/2` (the gyro's split, rigid axes only).
    angle: [[f64; 2]; 6],
    rate: [[f64; 2]; 6],
    /// The load's acceleration at the stage times, rad/s^2.
    acc: StageTorques,
    /// A two-mass axis's motor side at the stage times: angle, rate and
    /// acceleration (zero on a rigid axis).
    motor: [StageTorques; 3],
}

/// The drive torques at the stage times of one trial step: start, mid, end.
type StageTorques = [[f64; 2]; 3];

/// The shafts' corrections (angles, rates) to RK4's continuous extension at
/// `theta` of a step with two-mass axes (`TorsionBlock::dense`).
type TwistExtension<'a> = Option<&'a dyn Fn(f64) -> ([f64; 2], [f64; 2])>;

/// A trial step's end state and what its gyros are fed.
type Trial = ([f64; N], GyroInput);

/// The true inertial rate over a trial step as the gyros are fed it, between
/// the rates at its ends (module docs, gyros).
#[derive(Debug, Clone, Copy, PartialEq)]
enum GyroInput {
    /// The parabola through the start, these mid-step rates (rad/s) and the end.
    Parabola([f64; 2]),
    /// The command changes `a_s` into the step, where the rate has a kink: one
    /// parabola on `[0, a_s]` and one on `[a_s, s]`, through the rates (rad/s)
    /// at `a_s/2`, `a_s` and `(a_s + s)/2`.
    Split { a_s: f64, rates: [[f64; 2]; 3] },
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
            let v = y0[model.friction_rate_index(i)];
            match model.params.friction_model {
                FrictionModel::Static if v == 0.0 => AxisMode::Stuck,
                _ => AxisMode::Sliding {
                    direction: if v < 0.0 { -1.0 } else { 1.0 },
                },
            }
        });
        let current = [0, 1].map(|i| CurrentLoop::new(&model.params.axes()[i].actuator));
        let mut model = model;
        if model
            .params
            .axes()
            .iter()
            .any(|a| a.disturbance.end_stops.is_some())
        {
            let axes = model.params.axes();
            model.stops = Some([0, 1].map(|i| {
                axes[i]
                    .disturbance
                    .end_stops
                    .map_or(StopContact::Free, |e| e.contact_at(y0[Q + i]))
            }));
        }
        let params = model.params;
        Integrator {
            has_resonance: model.resonance(0).is_some() || model.resonance(1).is_some(),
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
            current,
            current_t0: 0.0,
            pending: None,
            stats: Numerics::default(),
            trig: AngleTrig::with_harmonics(&y0, &params),
            base_anchor: base_now,
            gyro_partial: [GyroStep::new(&gyro_params, step_s); 2],
            gyro_partial_next: 0,
            dense: DenseStep {
                s: 0.0,
                k: [[0.0; N]; 4],
            },
            start_derivative: None,
            torsion_cache: [TorsionCache::default(); 2],
        }
    }

    /// The base state at `t`, advanced from the anchor (exact to rounding,
    /// `BaseTrajectory::at_near`), the anchor renewed when `t` is far from it.
    #[inline]
    fn base_at(&mut self, t: f64) -> BaseState {
        if (t - self.base_anchor.t_s).abs() > BASE_ANCHOR_S {
            self.base_anchor = self.model.base.at(t);
            return self.base_anchor;
        }
        self.model.base.at_near(t, &self.base_anchor)
    }

    /// The drive torque of each axis at the current time (the current loop's
    /// output for the held command), N m.
    pub fn drive_torque_nm(&self) -> [f64; 2] {
        self.torque_at(self.t)
    }

    /// The drive torques at time `t` (no earlier than the last command change), N m.
    #[inline]
    fn torque_at(&self, t: f64) -> [f64; 2] {
        if let Some((tc, new)) = self.pending
            && t > tc
        {
            let e0 = tc - self.current_t0;
            return [0, 1].map(|i| {
                let mut c = self.current[i];
                c.advance(e0);
                c.set_target(new[i]);
                c.torque_at(t - tc)
            });
        }
        let e = t - self.current_t0;
        [self.current[0].torque_at(e), self.current[1].torque_at(e)]
    }

    /// Takes the pending command change once the clock has reached its instant
    /// (`force`: at the end of the sample, where `t_k + d = t_{k+1}`).
    #[inline]
    fn apply_pending_command(&mut self, force: bool) {
        if let Some((tc, new)) = self.pending
            && (force || self.t >= tc - EVENT_TIME_TOL_S)
        {
            let e = tc - self.current_t0;
            for (c, target) in self.current.iter_mut().zip(new) {
                c.advance(e);
                c.set_target(target);
            }
            self.current_t0 = tc;
            self.pending = None;
        }
    }

    /// Holds the torque command `target_nm` from the current time on: the
    /// current loops continue from the torque they have reached.
    #[inline]
    fn hold_torque(&mut self, target_nm: [f64; 2]) {
        let e = self.t - self.current_t0;
        for (c, target) in self.current.iter_mut().zip(target_nm) {
            c.advance(e);
            c.set_target(target);
        }
        self.current_t0 = self.t;
    }

    /// The stage torques of a trial step of length `s` from the current time
    /// (module docs: exponentially fitted so the RK4 weights integrate the
    /// current loop's transient exactly).
    #[inline]
    fn stage_torques(&self, s: f64) -> StageTorques {
        let start = self.torque_at(self.t);
        let mut out = [start; 3];
        for (i, c) in self.current.iter().enumerate() {
            let target = c.target_nm();
            let d = start[i] - target;
            if d == 0.0 {
                out[1][i] = target;
                out[2][i] = target;
                continue;
            }
            let [p1, p2, _] = phi123(-c.rate_per_s() * s);
            out[1][i] = target + d * (3.0 * p2 - 0.5);
            out[2][i] = target + d * (6.0 * p1 - 12.0 * p2 + 1.0);
        }
        out
    }

    /// The drive torque of `axis` from the current time on when its target
    /// becomes `new` (N m) `a` later.
    fn switching_profile(&self, axis: usize, a: f64, new: f64) -> SwitchingTorque {
        let c = &self.current[axis];
        let e = self.t - self.current_t0;
        SwitchingTorque {
            rate_per_s: c.rate_per_s(),
            a_s: a.max(0.0),
            start_nm: c.torque_at(e),
            old_nm: c.target_nm(),
            switch_nm: c.torque_at(e + a.max(0.0)),
            new_nm: new,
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
        if first > last {
            return Ok(());
        }
        self.hold_command(command_v);
        self.advance_grid_steps(t_start, first, last)
    }

    /// Advances through the nominal steps `first..=last` of the step grid that
    /// starts at `t_start` (as [`Integrator::advance_steps`]) with the amplifier
    /// commands `old` held until `t_change` and `new` from then on, the change
    /// taken inside the step that contains it (module docs), not by cutting it;
    /// `new` is held at the end even when `t_change` is the end.
    pub fn advance_steps_switching(
        &mut self,
        [old, new]: [[f64; 2]; 2],
        t_change: f64,
        t_start: f64,
        first: u32,
        last: u32,
    ) -> Result<(), SimError> {
        self.hold_command(old);
        self.schedule_command(new, t_change);
        self.advance_grid_steps(t_start, first, last)?;
        self.finish_command_change();
        Ok(())
    }

    /// Holds the amplifier commands `command_v` from the current time on (no
    /// change pending).
    pub fn hold_command(&mut self, command_v: [f64; 2]) {
        let drive = self.model.drive_torque_nm(command_v);
        self.pending = None;
        self.hold_torque(drive);
    }

    /// Schedules the amplifier commands `command_v` to take effect at
    /// `t_change` (no earlier than the current time): the steps after it take
    /// the change inside the step that contains it.
    pub fn schedule_command(&mut self, command_v: [f64; 2], t_change: f64) {
        let drive = self.model.drive_torque_nm(command_v);
        self.pending = Some((t_change, drive));
        self.apply_pending_command(false);
    }

    /// Takes a scheduled change whose instant is the current time (the end of
    /// the interval it was scheduled in).
    pub fn finish_command_change(&mut self) {
        self.apply_pending_command(true);
    }

    /// The nominal steps `first..=last` of the grid from `t_start` with the
    /// held command and any scheduled change.
    pub fn advance_grid_steps(
        &mut self,
        t_start: f64,
        first: u32,
        last: u32,
    ) -> Result<(), SimError> {
        for k in first..=last {
            self.advance_step_to(t_start + f64::from(k) * self.step_s)?;
        }
        Ok(())
    }

    /// Advances to `t_end` with the amplifier commands held, in one step (cut by
    /// events as every step is): a partial step, to the instant a new command
    /// takes effect inside a nominal step (`t_end` no later than the current
    /// time plus `step_s`).
    pub fn advance_until(&mut self, command_v: [f64; 2], t_end: f64) -> Result<(), SimError> {
        self.hold_command(command_v);
        self.advance_step_to(t_end)
    }

    /// Advances to `t_end` (at most one nominal step ahead) with the held
    /// command and any scheduled change: one step, cut by events, and at the
    /// change where friction acts on a two-mass axis's motor (module docs:
    /// the change inside the step leaves the light motor's friction a kink;
    /// each piece is exact as with any held command).
    pub fn advance_step_to(&mut self, t_end: f64) -> Result<(), SimError> {
        if !self.shift_takes_change()
            && let Some((tc, _)) = self.pending
            && tc < t_end - EVENT_TIME_TOL_S
        {
            self.advance_to(tc)?;
            self.apply_pending_command(true);
        }
        self.advance_to(t_end)
    }

    /// The azimuth inertia at the current elevation, kg m^2, from the step's
    /// reference sine and cosine (no trigonometric call).
    #[inline]
    fn azimuth_inertia_now(&self) -> f64 {
        let sc = self.trig.sin_cos(1, self.y[Q + 1]);
        self.model.params.inertia.azimuth_kg_m2_sin_cos(sc)
    }

    /// Whether a command change inside a step is taken by the drive's exact
    /// response (shifted variables) rather than by cutting the step: always on
    /// rigid axes, and on two-mass axes without friction.
    #[inline]
    fn shift_takes_change(&self) -> bool {
        !self.has_resonance || self.model.params.friction_model == FrictionModel::None
    }

    /// Integrates to `t_end` (one nominal step, possibly cut by events).
    fn advance_to(&mut self, t_end: f64) -> Result<(), SimError> {
        // A guard against an event cascade that makes no progress.
        for _ in 0..64 {
            self.apply_pending_events();
            let s = t_end - self.t;
            if s <= EVENT_TIME_TOL_S {
                self.t = t_end;
                return Ok(());
            }
            let (y1, mid) = self.trial_step(s);
            match self.earliest_event(s, &y1, mid) {
                None => {
                    self.accept(y1, mid, s, t_end)?;
                    return Ok(());
                }
                Some((axis, kind, s_hit, (y_hit, mid_hit))) => {
                    let t_hit = self.t + s_hit;
                    self.accept(y_hit, mid_hit, s_hit, t_hit)?;
                    self.apply_event(axis, kind);
                }
            }
        }
        Err(SimError::Diverged {
            t_s: self.t,
            what: "the friction events did not resolve within one step (chattering stick/slip)"
                .into(),
        })
    }

    /// Makes sure [`Integrator::torsion_cache`] holds the torsional block of
    /// each two-mass axis over a step of length `s` from the current state
    /// (load inertia frozen at the step's start; the locked-load block while
    /// static friction holds the motor side), and returns where.
    fn prepare_torsion_blocks(&mut self, s: f64) -> [Option<usize>; 2] {
        let loads = [
            self.azimuth_inertia_now(),
            self.model.params.inertia.iyy2_kg_m2,
        ];
        let mut at = [None; 2];
        for (i, slot) in at.iter_mut().enumerate() {
            let Some(r) = self.model.resonance(i) else {
                continue;
            };
            let key = (s, loads[i], self.modes[i] == AxisMode::Stuck);
            *slot = Some(self.torsion_cache[i].find_or_insert(key, || {
                TorsionBlock::new(
                    i,
                    s,
                    [r.motor_inertia_kg_m2, loads[i]],
                    [r.stiffness_nm_per_rad, r.damping_nm_s_per_rad],
                    key.2,
                )
            }));
        }
        at
    }

    /// One ETDRK4 step of length `s` from the current state with the modes held:
    /// the end state, and the inertial rates at mid-step from the method's dense
    /// output (rigid axes only; `None` with a two-mass axis).
    fn trial_step(&mut self, s: f64) -> Trial {
        if let Some((tc, new)) = self.pending
            && tc < self.t + s
            && self.shift_takes_change()
        {
            let shift = self.drive_shift(s, tc - self.t, new);
            return self.trial_step_with(s, shift.torque, Some(&shift));
        }
        let stages = self.stage_torques(s);
        self.trial_step_with(s, stages, None)
    }

    /// The drive's exact response over a step of length `s` in which the
    /// targets become `new` (N m) `a` after its start (module docs: a command
    /// change inside a step).
    fn drive_shift(&self, s: f64, a: f64, new: [f64; 2]) -> DriveShift {
        let inertia = &self.model.params.inertia;
        let j = [self.azimuth_inertia_now(), inertia.iyy2_kg_m2];
        let a = a.clamp(0.0, s);
        let mut d = DriveShift {
            a_s: a,
            torque: [[0.0; 2]; 3],
            angle: [[0.0; 2]; 6],
            rate: [[0.0; 2]; 6],
            acc: [[0.0; 2]; 3],
            motor: [[[0.0; 2]; 3]; 3],
        };
        let times = [0.0, 0.5 * s, s, 0.5 * a, a, 0.5 * (a + s)];
        for i in 0..2 {
            let p = self.switching_profile(i, a, new[i]);
            // A stuck axis does not move whatever the drive (static law).
            let moves = self.modes[i] != AxisMode::Stuck;
            if let Some(r) = self.model.resonance(i) {
                let (j_m, j_l) = (r.motor_inertia_kg_m2, j[i]);
                let j_t = j_m + j_l;
                let (w_m, w_l) = (j_l / j_t, j_m / j_t);
                let twist = TwistDrive::new(
                    [j_m, j_l],
                    [r.stiffness_nm_per_rad, r.damping_nm_s_per_rad],
                    p.pieces(),
                );
                for (k, tau) in times.into_iter().enumerate() {
                    let t_nm = p.at(tau);
                    if k < 3 {
                        d.torque[k][i] = t_nm;
                    }
                    if !moves {
                        continue;
                    }
                    let (i0, i1) = p.moments(tau);
                    let (x, xdd) = twist.map_or(([0.0; 2], 0.0), |tw| {
                        let x = tw.at(tau);
                        (x, tw.acceleration(x, t_nm))
                    });
                    let (big_u, u, acc) = (i1 / j_t, i0 / j_t, t_nm / j_t);
                    d.angle[k][i] = big_u - w_l * x[0];
                    d.rate[k][i] = u - w_l * x[1];
                    if k < 3 {
                        d.acc[k][i] = acc - w_l * xdd;
                        d.motor[0][k][i] = big_u + w_m * x[0];
                        d.motor[1][k][i] = u + w_m * x[1];
                        d.motor[2][k][i] = acc + w_m * xdd;
                    }
                }
                continue;
            }
            for (k, tau) in times.into_iter().enumerate() {
                let (i0, i1) = p.moments(tau);
                if k < 3 {
                    d.torque[k][i] = p.at(tau);
                    if moves {
                        d.acc[k][i] = d.torque[k][i] / j[i];
                    }
                }
                if moves {
                    d.rate[k][i] = i0 / j[i];
                    d.angle[k][i] = i1 / j[i];
                }
            }
        }
        d
    }

    /// The right-hand side at the current state with drive torques `drive`,
    /// evaluated once per state and drive (the first stage of every trial step
    /// from here; counted as one evaluation when computed).
    #[inline]
    fn derivative_at_start(&mut self, drive: [f64; 2]) -> [f64; N] {
        if let Some((d, f)) = &self.start_derivative
            && *d == drive
        {
            debug_assert_eq!(
                *f,
                self.model
                    .derivative_with(&self.y, &self.modes, drive, &self.base_now, &self.trig),
                "a stale first stage at t = {}",
                self.t
            );
            return *f;
        }
        self.stats.derivative_evaluations += 1;
        let f = self
            .model
            .derivative_with(&self.y, &self.modes, drive, &self.base_now, &self.trig);
        self.start_derivative = Some((drive, f));
        f
    }

    /// [`Integrator::trial_step`] with its stage torques, in the variables
    /// relative to the drive's exact response when `shift` is given.
    fn trial_step_with(
        &mut self,
        s: f64,
        stages: StageTorques,
        shift: Option<&DriveShift>,
    ) -> Trial {
        let [drive0, drive_mid, drive_end] = stages;
        let f0_raw = self.derivative_at_start(drive0);
        self.stats.derivative_evaluations += 3;
        let cached = if self.has_resonance {
            self.prepare_torsion_blocks(s)
        } else {
            [None, None]
        };
        let base_mid = self.base_at(self.t + 0.5 * s);
        let base_end = self.base_at(self.t + s);
        self.base_end = (self.t + s, base_end);
        let blocks: [Option<&TorsionBlock>; 2] = if self.has_resonance {
            [0, 1].map(|i| cached[i].and_then(|k| self.torsion_cache[i].block(k)))
        } else {
            [None, None]
        };
        // The base's part of the inertial rates at the step's start.
        let w_start = [self.omega[0] - self.y[V], self.omega[1] - self.y[V + 1]];
        let m = &self.model;
        let modes = &self.modes;
        let y0 = &self.y;
        // The linear part is frozen at the velocity predicted for mid-step, the
        // best single value over the step (a start-of-step value misses most of the
        // change of lambda during a breakaway).
        // The stages take sin/cos of the angles by angle addition from y0's.
        let trig = self.trig;
        // The true state at stage time k (0: start, 1: mid, 2: end) from the
        // shifted one, and the shifted derivative from the true one.
        let two_mass = self.has_resonance;
        let lift = |y: &[f64; N], k: usize| -> [f64; N] {
            let mut out = *y;
            if let Some(d) = &shift {
                for i in 0..2 {
                    out[Q + i] += d.angle[k][i];
                    out[PHI + i] += d.angle[k][i];
                    out[V + i] += d.rate[k][i];
                    if two_mass {
                        out[QM + i] += d.motor[0][k][i];
                        out[VM + i] += d.motor[1][k][i];
                    }
                }
            }
            out
        };
        let lower = |f: &mut [f64; N], k: usize| {
            if let Some(d) = &shift {
                for i in 0..2 {
                    f[Q + i] -= d.rate[k][i];
                    f[PHI + i] -= d.rate[k][i];
                    if modes[i] != AxisMode::Stuck {
                        f[V + i] -= d.acc[k][i];
                    }
                    if two_mass {
                        f[QM + i] -= d.motor[1][k][i];
                        f[VM + i] -= d.motor[2][k][i];
                    }
                }
            }
        };
        let mut f0 = f0_raw;
        lower(&mut f0, 0);
        let mut y_mid = *y0;
        for j in [V, V + 1, VM, VM + 1] {
            y_mid[j] += 0.5 * s * f0[j];
        }
        let lam = m.lugre_rates(&lift(&y_mid, 1));
        // Linear coefficient c of each component (non-zero only for the z's),
        // and the shafts' torsional blocks.
        let mut c = [0.0; N];
        c[Z] = -lam[0];
        c[Z + 1] = -lam[1];
        let blocks = blocks.iter().flatten().copied();
        // N(y) = f(y) - L y
        let nl = |y: &[f64; N], base: &BaseState, drive: [f64; 2], k: usize| {
            let mut f = m.derivative_with(&lift(y, k), modes, drive, base, &trig);
            lower(&mut f, k);
            f[Z] -= c[Z] * y[Z];
            f[Z + 1] -= c[Z + 1] * y[Z + 1];
            for b in blocks.clone() {
                b.subtract_linear(y, &mut f);
            }
            f
        };
        if lam == [0.0; 2] && blocks.clone().next().is_none() {
            // Classical RK4 (ETDRK4 with a zero linear part).
            let k1 = f0;
            let ya = add(y0, 0.5 * s, &k1);
            let k2 = nl(&ya, &base_mid, drive_mid, 1);
            let yb = add(y0, 0.5 * s, &k2);
            let k3 = nl(&yb, &base_mid, drive_mid, 1);
            let yc = add(y0, s, &k3);
            let k4 = nl(&yc, &base_end, drive_end, 2);
            let mut y1 = *y0;
            for j in 0..N {
                y1[j] += s / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
            }
            let ks = [&k1, &k2, &k3, &k4];
            let y1 = lift(&y1, 2);
            let ends = (w_start, &base_end, &y1);
            let gyro = Self::gyro_input(y0, s, ks, &base_mid, &trig, shift, ends, None);
            self.dense = DenseStep {
                s,
                k: [k1, k2, k3, k4],
            };
            return (y1, gyro);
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
        // `out = diag(p) u + diag(r) v` plus the blocks' corrections of both terms.
        let combine =
            |p: &[f64; N], op_u: Op, u: &[f64; N], r: &[f64; N], op_v: Op, v: &[f64; N]| {
                let mut out = [0.0; N];
                for j in 0..N {
                    out[j] = p[j] * u[j] + r[j] * v[j];
                }
                for b in blocks.clone() {
                    b.apply(op_u, u, &mut out);
                    b.apply(op_v, v, &mut out);
                }
                out
            };
        let mut nu = f0;
        nu[Z] -= c[Z] * y0[Z];
        nu[Z + 1] -= c[Z + 1] * y0[Z + 1];
        for b in blocks.clone() {
            b.subtract_linear(y0, &mut nu);
        }
        let a = combine(&e2, Op::HalfExp, y0, &q, Op::HalfPhi1, &nu);
        let na = nl(&a, &base_mid, drive_mid, 1);
        let b = combine(&e2, Op::HalfExp, y0, &q, Op::HalfPhi1, &na);
        let nb = nl(&b, &base_mid, drive_mid, 1);
        let mut nbu = [0.0; N];
        for j in 0..N {
            nbu[j] = 2.0 * nb[j] - nu[j];
        }
        let cc = combine(&e2, Op::HalfExp, &a, &q, Op::HalfPhi1, &nbu);
        let nc = nl(&cc, &base_end, drive_end, 2);
        let mut y1 = [0.0; N];
        for j in 0..N {
            y1[j] = e[j] * y0[j] + w[j][0] * nu[j] + w[j][1] * (na[j] + nb[j]) + w[j][2] * nc[j];
        }
        for blk in blocks.clone() {
            let mut nab = [0.0; N];
            for j in 0..N {
                nab[j] = na[j] + nb[j];
            }
            blk.apply(Op::Exp, y0, &mut y1);
            blk.apply(Op::W0, &nu, &mut y1);
            blk.apply(Op::W1, &nab, &mut y1);
            blk.apply(Op::W2, &nc, &mut y1);
        }
        // A rigid axis's angle and rate have no linear part: their stages are
        // RK4's, which its gyro's parabola reads (a two-mass axis's gyro takes
        // the first-order hold, `gyro_input`).
        let y1 = lift(&y1, 2);
        let ks = [&nu, &na, &nb, &nc];
        let ends = (w_start, &base_end, &y1);
        // The shafts' part of the continuous extension at theta (the angles'
        // and rates' corrections to RK4's, which the scalar part is).
        let mut nab = [0.0; N];
        for j in 0..N {
            nab[j] = na[j] + nb[j];
        }
        let twist = |theta: f64| -> ([f64; 2], [f64; 2]) {
            let mut out = [0.0; N];
            for blk in blocks.clone() {
                blk.dense(theta, [y0, &nu, &nab, &nc], &mut out);
            }
            ([out[Q], out[Q + 1]], [out[V], out[V + 1]])
        };
        let twist: TwistExtension = if blocks.clone().next().is_some() {
            Some(&twist)
        } else {
            None
        };
        let gyro = Self::gyro_input(y0, s, ks, &base_mid, &trig, shift, ends, twist);
        if blocks.clone().next().is_none() {
            self.dense = DenseStep {
                s,
                k: [nu, na, nb, nc],
            };
        }
        (y1, gyro)
    }

    /// What the gyros are fed over a step of length `s` from `y0` with stages
    /// `k`: the parabola through the mid-step rates, or with a command change
    /// inside the step (`shift`) two parabolas meeting at the change. `ends`:
    /// the base's part of the rates at the start, the base and the state at the
    /// end. `twist`: on a two-mass axis, the shaft's corrections (angles, rates)
    /// to RK4's continuous extension at `theta`
    /// ([`crate::torsion::TorsionBlock::dense`]).
    ///
    /// At the split points the axis rates come from the continuous extension
    /// plus the drive's exact response; the base's part, smooth across the
    /// change, from its parabola through the start, middle and end (the order
    /// of the hold itself), so the split costs no base evaluation.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn gyro_input(
        y0: &[f64; N],
        s: f64,
        k: [&[f64; N]; 4],
        base_mid: &BaseState,
        trig: &AngleTrig,
        shift: Option<&DriveShift>,
        (w_start, base_end, y1): ([f64; 2], &BaseState, &[f64; N]),
        twist: TwistExtension,
    ) -> GyroInput {
        let correction = |theta: f64| twist.map(|f| f(theta));
        let off = shift.map_or(([0.0; 2], [0.0; 2]), |d| (d.angle[1], d.rate[1]));
        let mid = Self::dense_at(y0, s, k, 0.5, base_mid, trig, off, correction(0.5));
        match shift {
            Some(d) if s > 0.0 => {
                let mut v_mid = Self::dense_rates(y0, s, k, 0.5, off.1);
                let w_end = base_end.projected_rates_sin_cos(trig.sin_cos(0, y1[Q]));
                if let Some((_, dv)) = correction(0.5) {
                    v_mid = [v_mid[0] + dv[0], v_mid[1] + dv[1]];
                }
                let w_mid = [mid[0] - v_mid[0], mid[1] - v_mid[1]];
                let thetas = [0.5 * d.a_s / s, d.a_s / s, 0.5 * (d.a_s + s) / s];
                let mut rates = [[0.0; 2]; 3];
                for j in 0..3 {
                    let th = thetas[j];
                    let mut v = Self::dense_rates(y0, s, k, th, d.rate[j + 3]);
                    if let Some((_, dv)) = correction(th) {
                        v = [v[0] + dv[0], v[1] + dv[1]];
                    }
                    // Lagrange's parabola through theta = 0, 1/2, 1.
                    let l = [
                        (2.0 * th - 1.0) * (th - 1.0),
                        4.0 * th * (1.0 - th),
                        th * (2.0 * th - 1.0),
                    ];
                    for i in 0..2 {
                        rates[j][i] = v[i] + l[0] * w_start[i] + l[1] * w_mid[i] + l[2] * w_end[i];
                    }
                }
                GyroInput::Split { a_s: d.a_s, rates }
            }
            _ => GyroInput::Parabola(mid),
        }
    }

    /// The continuous extension's weights at `theta` (`b_1`, `b_2 = b_3`, `b_4`).
    #[inline]
    fn dense_weights(theta: f64) -> (f64, f64, f64) {
        if theta == 0.5 {
            (5.0 / 24.0, 1.0 / 6.0, -1.0 / 24.0)
        } else {
            let (t2, t3) = (theta * theta, theta * theta * theta);
            (
                theta - 1.5 * t2 + 2.0 / 3.0 * t3,
                t2 - 2.0 / 3.0 * t3,
                -0.5 * t2 + 2.0 / 3.0 * t3,
            )
        }
    }

    /// The axis rates at `theta s` by the continuous extension, plus `shift`
    /// (the drive's exact response there), rad/s.
    #[inline]
    fn dense_rates(
        y0: &[f64; N],
        s: f64,
        k: [&[f64; N]; 4],
        theta: f64,
        shift: [f64; 2],
    ) -> [f64; 2] {
        let b = Self::dense_weights(theta);
        [
            Self::dense_value(y0, s, k, b, V) + shift[0],
            Self::dense_value(y0, s, k, b, V + 1) + shift[1],
        ]
    }

    /// Component `j` of the continuous extension with weights `b`.
    #[inline]
    fn dense_value(
        y0: &[f64; N],
        s: f64,
        k: [&[f64; N]; 4],
        (b1, b2, b4): (f64, f64, f64),
        j: usize,
    ) -> f64 {
        y0[j] + s * (b1 * k[0][j] + b2 * (k[1][j] + k[2][j]) + b4 * k[3][j])
    }

    /// The inertial rates at `theta s` into a step of length `s` from `y0` with
    /// stages `k` (the base there `base`): the angles and rates by RK4's
    /// continuous extension of order 3, weights `b_1 = theta - 3 theta^2/2 + 2
    /// theta^3/3`, `b_2 = b_3 = theta^2 - 2 theta^3/3`, `b_4 = -theta^2/2 + 2
    /// theta^3/3` (Hairer, Norsett and Wanner, *Solving ODEs I*, II.6; at
    /// one half `(5/24, 1/6, 1/6, -1/24)`), local error `O(s^4)`; plus
    /// `shift`, the drive's exact response there (angles, rates) when the
    /// stages are those of the shifted variables; `twist`, a two-mass axis's
    /// shaft corrections there (angles, rates; the load's angle and rate are
    /// inside its block).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn dense_at(
        y0: &[f64; N],
        s: f64,
        k: [&[f64; N]; 4],
        theta: f64,
        base: &BaseState,
        trig: &AngleTrig,
        (angle, rate): ([f64; 2], [f64; 2]),
        twist: Option<([f64; 2], [f64; 2])>,
    ) -> [f64; 2] {
        let b = Self::dense_weights(theta);
        let at = |j: usize| Self::dense_value(y0, s, k, b, j);
        let Some((dq, dv)) = twist else {
            let w = base.projected_rates_sin_cos(trig.sin_cos(0, at(Q) + angle[0]));
            return [at(V) + rate[0] + w[0], at(V + 1) + rate[1] + w[1]];
        };
        let w = base.projected_rates_sin_cos(trig.sin_cos(0, at(Q) + angle[0] + dq[0]));
        [
            at(V) + rate[0] + dv[0] + w[0],
            at(V + 1) + rate[1] + dv[1] + w[1],
        ]
    }

    /// The value of an axis's event function at `y` at time `t`: non-negative
    /// while no event, negative once the event has happened.
    fn event_value(&self, axis: usize, y: &[f64; N], t: f64) -> Option<(Event, f64)> {
        match (self.model.params.friction_model, self.modes[axis]) {
            (FrictionModel::None, _) => None,
            (_, AxisMode::Sliding { direction }) => Some((
                Event::Reversal,
                direction * y[self.model.friction_rate_index(axis)],
            )),
            (_, AxisMode::Stuck) => {
                let f = &self.model.params.axes()[axis].friction;
                let net = self
                    .model
                    .net_torque_nm(y, self.torque_at(t), &self.base_now)[axis];
                Some((
                    Event::Breakaway,
                    (f.positive.static_nm - net).min(f.negative.static_nm + net),
                ))
            }
        }
    }

    /// The end-stop event function of `axis` at `y`: the margin of its contact
    /// (`EndStops::contact_margin_rad`), `None` without end stops.
    #[inline]
    fn stop_event_value(&self, axis: usize, y: &[f64; N]) -> Option<f64> {
        let e = self.model.params.axes()[axis].disturbance.end_stops?;
        let contact = self.model.stops?[axis];
        Some(e.contact_margin_rad(contact, y[Q + axis]))
    }

    /// The event function of `kind` for `axis` at `y` at time `t`.
    #[inline]
    fn event_g(&self, axis: usize, kind: Event, y: &[f64; N], t: f64) -> f64 {
        if kind == Event::Stop {
            return self.stop_event_value(axis, y).unwrap_or(0.0);
        }
        self.event_value(axis, y, t).map_or(0.0, |(_, g)| g)
    }

    /// Finds the earliest event within a trial step of length `s` ending in `y1`:
    /// the axis, the kind, the located step length and the state just past the event.
    fn earliest_event(
        &mut self,
        s: f64,
        y1: &[f64; N],
        mid: GyroInput,
    ) -> Option<(usize, Event, f64, Trial)> {
        let mut best: Option<(usize, Event, f64, Trial)> = None;
        // The crossing step's extension: each axis's search starts from it (the
        // first axis's trial steps replace `self.dense`).
        // Copied only when a second search may need it back.
        let mut dense: Option<DenseStep> = None;
        for axis in 0..2 {
            let friction = self.event_value(axis, y1, self.t + s);
            let stop = self.stop_event_value(axis, y1).map(|g| (Event::Stop, g));
            for (kind, g1) in [friction, stop].into_iter().flatten() {
                if g1 >= 0.0 {
                    continue;
                }
                match &dense {
                    None => dense = Some(self.dense),
                    Some(d) => self.dense = *d,
                }
                let (s_hit, y_hit) = self.locate(axis, kind, s, g1, (*y1, mid));
                if best.as_ref().is_none_or(|b| s_hit < b.2) {
                    best = Some((axis, kind, s_hit, y_hit));
                }
            }
        }
        if best.is_some() {
            self.stats.events += 1;
        }
        best
    }

    /// Where the velocity of `axis` crosses zero within the last trial step
    /// (length `s`, rigid axes), found on the step's continuous extension
    /// (`dense_weights`, plus the drive's exact response where the command
    /// changes inside the step), with the extension's slope there (rad/s^2): no
    /// plant evaluation, local error `O(s^4)` like the Hermite estimate's.
    fn extension_reversal(&self, axis: usize, s: f64) -> (f64, f64) {
        let d = &self.dense;
        debug_assert_eq!(d.s, s);
        let k = [&d.k[0], &d.k[1], &d.k[2], &d.k[3]];
        let profile = self
            .pending
            .filter(|&(tc, _)| tc < self.t + s)
            .map(|(tc, new)| {
                let inertia = &self.model.params.inertia;
                let j = [self.azimuth_inertia_now(), inertia.iyy2_kg_m2][axis];
                (self.switching_profile(axis, tc - self.t, new[axis]), j)
            });
        let v = |th: f64| {
            Self::dense_value(&self.y, s, k, Self::dense_weights(th), V + axis)
                + profile.map_or(0.0, |(p, j)| p.moments(th * s).0 / j)
        };
        let direction = self.modes[axis].direction();
        // Illinois regula falsi on the extension: `lo` short of the zero, `hi` past.
        let (mut lo, mut g_lo) = (0.0, (direction * v(0.0)).max(0.0));
        let (mut hi, mut g_hi) = (1.0, (direction * v(1.0)).min(0.0));
        let mut side = 0i8;
        for _ in 0..100 {
            if hi - lo <= 1e-14 {
                break;
            }
            let secant = lo + (hi - lo) * g_lo / (g_lo - g_hi);
            let margin = 1e-3 * (hi - lo);
            let m = if secant.is_finite() {
                secant.max(lo + margin).min(hi - margin)
            } else {
                0.5 * (lo + hi)
            };
            let g_m = direction * v(m);
            if g_m < 0.0 {
                (hi, g_hi) = (m, g_m);
                if side == -1 {
                    g_lo *= 0.5;
                }
                side = -1;
            } else {
                (lo, g_lo) = (m, g_m);
                if side == 1 {
                    g_hi *= 0.5;
                }
                side = 1;
            }
        }
        // The slope: the weights' derivatives, plus the drive's torque there.
        let (t, t2) = (hi, hi * hi);
        let j = V + axis;
        let slope = (1.0 - 3.0 * t + 2.0 * t2) * k[0][j]
            + (2.0 * t - 2.0 * t2) * (k[1][j] + k[2][j])
            + (2.0 * t2 - t) * k[3][j]
            + profile.map_or(0.0, |(p, jj)| p.at(hi * s) / jj);
        (hi * s, slope)
    }

    /// Where the velocity of `axis` crosses zero within a trial step of length
    /// `s` ending in `y1`, estimated from the cubic Hermite interpolant of the
    /// velocity through its values and accelerations at both ends (two derivative
    /// evaluations, no trial step; error `O(s^4)`), with the interpolant's slope
    /// there (rad/s^2); `None` without a sign change. When the command changes
    /// inside the step the cubic interpolates the velocity less the drive's
    /// exact response (the shifted variable, smooth) and the response is added
    /// back: the kink no longer spoils the estimate. Used on two-mass axes,
    /// whose steps leave no continuous extension
    /// ([`Integrator::extension_reversal`] on rigid ones).
    fn reversal_estimate(&mut self, axis: usize, s: f64, y1: &[f64; N]) -> Option<(f64, f64)> {
        // The friction-bearing rate: a two-mass axis's motor.
        let vi = self.model.friction_rate_index(axis);
        let (v0, v1) = (self.y[vi], y1[vi]);
        if v0 == 0.0 || v0.signum() == v1.signum() {
            return None;
        }
        let a0 = self.derivative_at_start(self.torque_at(self.t))[vi] * s;
        self.stats.derivative_evaluations += 1;
        let m = &self.model;
        let trig = self.trig;
        let t1 = self.t + s;
        let base1 = if self.base_end.0 == t1 {
            self.base_end.1
        } else {
            m.base.at(t1)
        };
        let a1 = m.derivative_with(y1, &self.modes, self.torque_at(t1), &base1, &trig)[vi] * s;
        // A command change inside the step: the velocity is the drive's exact
        // response `u` plus a smooth rest; the cubic interpolates the rest.
        let shift = match self.pending {
            Some((tc, new)) if tc < t1 && !self.has_resonance => {
                let inertia = &self.model.params.inertia;
                let j = [self.azimuth_inertia_now(), inertia.iyy2_kg_m2][axis];
                Some((self.switching_profile(axis, tc - self.t, new[axis]), j))
            }
            _ => None,
        };
        let rate = |u: f64| shift.map_or(0.0, |(p, j)| p.moments(u * s).0 / j);
        let torque = |u: f64| shift.map_or(0.0, |(p, j)| p.at(u * s) / j);
        let (a0, a1) = (a0 - torque(0.0) * s, a1 - torque(1.0) * s);
        let v1 = v1 - rate(1.0);
        let p = |u: f64| {
            let (u2, u3) = (u * u, u * u * u);
            (2.0 * u3 - 3.0 * u2 + 1.0) * v0
                + (u3 - 2.0 * u2 + u) * a0
                + (3.0 * u2 - 2.0 * u3) * v1
                + (u3 - u2) * a1
                + rate(u)
        };
        // Bisection on the cubic (cheap: no plant evaluation), to 2^-50 of the step.
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if p(mid).signum() == v0.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let u = 0.5 * (lo + hi);
        // The interpolant's slope there, rad/s^2.
        let (u2, u1) = (u * u, u);
        let dp = (6.0 * u2 - 6.0 * u1) * v0
            + (3.0 * u2 - 4.0 * u1 + 1.0) * a0
            + (6.0 * u1 - 6.0 * u2) * v1
            + (3.0 * u2 - 2.0 * u1) * a1
            + torque(u) * s;
        Some((u * s, dp / s))
    }

    /// Bracketed root search for the event of `axis` over the step length: returns
    /// the step length just past the crossing and the state there.
    ///
    /// A LuGre velocity reversal is first tried at its estimate (the
    /// continuous extension's zero on rigid axes, [`Integrator::extension_reversal`];
    /// the Hermite cubic's on two-mass axes, [`Integrator::reversal_estimate`])
    /// and refined by Newton steps with the estimate's slope: a trial past the
    /// zero by less than the window (`reversal_window_s`; its velocity over the
    /// slope) is the answer (one trial step for most); otherwise the search goes
    /// on from the bracket so narrowed (Illinois regula falsi to the same
    /// window). The static law's arrival at rest (which sets the velocity to
    /// zero and decides sticking there) is found the same way to
    /// [`EVENT_TIME_TOL_S`] (7 trial steps each by the regula falsi alone, 3
    /// now). A breakaway is tried at a command change inside the bracket first
    /// (the breakaway function jumps there), then by the regula falsi to
    /// [`EVENT_TIME_TOL_S`].
    fn locate(
        &mut self,
        axis: usize,
        kind: Event,
        s: f64,
        g_end: f64,
        y_end: Trial,
    ) -> (f64, Trial) {
        let g0 = self.event_g(axis, kind, &self.y, self.t).max(0.0);
        let (mut lo, mut g_lo) = (0.0, g0);
        let (mut hi, mut g_hi, mut y_hi) = (s, g_end, y_end);
        let lugre = self.model.params.friction_model == FrictionModel::Lugre;
        if kind == Event::Reversal
            && let Some((m, slope)) = if self.has_resonance {
                self.reversal_estimate(axis, s, &y_end.0)
            } else {
                Some(self.extension_reversal(axis, s))
            }
        {
            // g = direction v falls through zero: its slope is sgn(v0) v'.
            let dg = self.y[self.model.friction_rate_index(axis)].signum() * slope;
            // LuGre's window; the static law's arrival at rest to the full
            // tolerance (Newton from an O(s^4) estimate gets there in one or two).
            let eps = if lugre {
                reversal_window_s(s)
            } else {
                EVENT_TIME_TOL_S
            };
            // Aim half the bracket past the zero; accept a probe past it whose
            // distance to the zero (-g / g', to first order) is below the bracket;
            // else a Newton step with the interpolant's slope.
            let mut probe = m + 0.5 * eps;
            for _ in 0..3 {
                if dg >= 0.0 || !(probe > lo && probe < hi) {
                    break;
                }
                let y_m = self.trial_step(probe);
                let g_m = self.event_g(axis, kind, &y_m.0, self.t + probe);
                if g_m < 0.0 {
                    (hi, g_hi, y_hi) = (probe, g_m, y_m);
                    if g_m / dg <= eps {
                        return (hi, y_hi);
                    }
                } else {
                    (lo, g_lo) = (probe, g_m);
                }
                probe -= g_m / dg - 0.5 * eps;
            }
        }
        // A command change inside the bracket makes a stuck axis's breakaway
        // function jump there (an ideal current loop's torque steps): a
        // breakaway at the change itself, the new command breaking the axis
        // loose, is found by one trial step to the change, where the regula
        // falsi on the jump would bisect to the tolerance (40 trial steps).
        // Else the bracket keeps the smooth side that holds the crossing.
        if kind == Event::Breakaway
            && let Some((tc, _)) = self.pending
            && tc - self.t > lo
            && tc - self.t < hi
        {
            let a = tc - self.t;
            let y_a = self.trial_step(a);
            let g_before = self.event_g(axis, kind, &y_a.0, tc);
            if g_before < 0.0 {
                (hi, g_hi, y_hi) = (a, g_before, y_a);
            } else {
                // Just past the change: the new target's torque.
                let after = tc + EVENT_TIME_TOL_S;
                let g_after = self.event_g(axis, kind, &y_a.0, after);
                if g_after < 0.0 {
                    return (a, y_a);
                }
                (lo, g_lo) = (a, g_after);
            }
        }
        // A LuGre reversal is taken within its bracket past the zero (module
        // docs); the static law's events to the full tolerance.
        let tol = if kind == Event::Reversal
            && self.model.params.friction_model == FrictionModel::Lugre
        {
            reversal_window_s(s)
        } else {
            EVENT_TIME_TOL_S
        };
        let mut side = 0i8;
        for _ in 0..100 {
            if hi - lo <= tol {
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
            let y_m = self.trial_step(m);
            let g_m = self.event_g(axis, kind, &y_m.0, self.t + m);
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
    fn apply_event(&mut self, axis: usize, kind: Event) {
        self.start_derivative = None;
        let model = self.model.params.friction_model;
        let drive = self.torque_at(self.t);
        match (kind, model) {
            (Event::Stop, _) => {
                if let (Some(e), Some(stops)) = (
                    self.model.params.axes()[axis].disturbance.end_stops,
                    self.model.stops.as_mut(),
                ) {
                    stops[axis] = e.contact_at(self.y[Q + axis]);
                }
            }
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
        self.y[self.model.friction_rate_index(axis)] = 0.0;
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
    fn apply_pending_events(&mut self) {
        for axis in 0..2 {
            if let Some((kind, g)) = self.event_value(axis, &self.y, self.t)
                && g < 0.0
            {
                self.stats.events += 1;
                self.apply_event(axis, kind);
            }
            if self
                .stop_event_value(axis, &self.y)
                .is_some_and(|g| g < 0.0)
            {
                self.stats.events += 1;
                self.apply_event(axis, Event::Stop);
            }
        }
    }

    /// Accepts a step of length `s` ending at `t_new` in state `y1`, the
    /// inertial rates at mid-step `mid` when known.
    fn accept(
        &mut self,
        y1: [f64; N],
        gyro: GyroInput,
        s: f64,
        t_new: f64,
    ) -> Result<(), SimError> {
        self.stats.steps += 1;
        let base1 = if self.base_end.0 == self.t + s {
            self.base_end.1
        } else {
            self.base_at(t_new)
        };
        // The inertial rates at y1 with psi's sine and cosine by angle addition.
        let w = base1.projected_rates_sin_cos(self.trig.sin_cos(0, y1[Q]));
        let omega1 = [y1[V] + w[0], y1[V + 1] + w[1]];
        match gyro {
            // A step of at most the event tolerance (a reversal at the step's
            // start): the gyro is held (its change is below 1e-12 of its rate;
            // the holds' coefficients, divided by the step's square, would only
            // amplify rounding).
            _ if s <= EVENT_TIME_TOL_S => {}
            GyroInput::Parabola(w_mid) => {
                let step = self.gyro_step_for(s);
                for i in 0..2 {
                    self.gyro[i].advance_quadratic(&step, self.omega[i], w_mid[i], omega1[i]);
                }
            }
            GyroInput::Split { a_s, rates } => {
                let first = self.gyro_step_for(a_s);
                let second = self.gyro_step_for(s - a_s);
                for i in 0..2 {
                    let g = &mut self.gyro[i];
                    g.advance_quadratic(&first, self.omega[i], rates[0][i], rates[1][i]);
                    g.advance_quadratic(&second, rates[1][i], rates[2][i], omega1[i]);
                }
            }
        }
        self.y = y1;
        self.start_derivative = None;
        self.trig = AngleTrig::with_harmonics(&y1, &self.model.params);
        self.t = t_new;
        self.apply_pending_command(false);
        self.omega = omega1;
        self.base_now = base1;
        self.check_divergence()
    }

    /// The gyro transition over a step of length `s`: a nominal step (its
    /// length differs from `step_s` only by the clock's rounding, ~1e-15 s at
    /// t ~ 100 s) reuses the precomputed one, and so does a partial step of one
    /// of the two last partial lengths (the pieces of a step that a command
    /// change or a cut splits repeat every sample).
    #[inline]
    fn gyro_step_for(&mut self, s: f64) -> GyroStep {
        if (s - self.step_s).abs() <= 1e-12 {
            return self.gyro_step;
        }
        if let Some(g) = self
            .gyro_partial
            .iter()
            .find(|g| (s - g.step_s()).abs() <= 1e-12)
        {
            return *g;
        }
        let g = GyroStep::new(&self.gyro_params, s);
        self.gyro_partial[self.gyro_partial_next] = g;
        self.gyro_partial_next ^= 1;
        g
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
            "qm_az_rad",
            "qm_el_rad",
            "vm_az_rad_s",
            "vm_el_rad_s",
        ];
        for (j, v) in self.y.iter().enumerate() {
            if !v.is_finite() {
                return Err(self.diverged(format!("state {} = {v} is not finite", NAMES[j])));
            }
        }
        for i in 0..2 {
            // The load's rate, and a two-mass axis's motor side.
            for vi in [V + i, self.model.friction_rate_index(i)] {
                let v = self.y[vi];
                if v.abs() > self.max_rate_rad_s {
                    return Err(self.diverged(format!(
                        "{} rate {} = {v:.6e} rad/s exceeds simulation.max_rate_rad_s = {}",
                        AXIS_NAMES[i], NAMES[vi], self.max_rate_rad_s
                    )));
                }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The cache builds a block once per key and returns that block on every
    /// hit, equal to one built afresh; a fifth key replaces the oldest.
    #[test]
    fn the_torsion_cache_builds_once_per_key_and_evicts_the_oldest() {
        let build = |h: f64| TorsionBlock::new(1, h, [4.0, 20.0], [2.0e6, 103.0], false);
        let mut cache = TorsionCache::default();
        let built = std::cell::Cell::new(0);
        let get = |cache: &mut TorsionCache, h: f64| {
            cache.find_or_insert((h, 20.0, false), || {
                built.set(built.get() + 1);
                build(h)
            })
        };
        let steps = [1e-4, 4e-4, 5e-4];
        let first: Vec<usize> = steps.iter().map(|&h| get(&mut cache, h)).collect();
        for _ in 0..10 {
            for (&h, &k) in steps.iter().zip(&first) {
                assert_eq!(get(&mut cache, h), k);
                assert_eq!(cache.block(k), build(h).as_ref());
            }
        }
        assert_eq!(built.get(), 3);
        // A fourth key fills the last entry, a fifth replaces the oldest (1e-4).
        get(&mut cache, 2e-4);
        get(&mut cache, 3e-4);
        assert_eq!(built.get(), 5);
        get(&mut cache, 4e-4);
        assert_eq!(built.get(), 5, "4e-4 is still cached");
        get(&mut cache, 1e-4);
        assert_eq!(built.get(), 6, "1e-4 was evicted");
        // A stuck motor is another block.
        let k = cache.find_or_insert((5e-4, 20.0, true), || {
            TorsionBlock::new(1, 5e-4, [4.0, 20.0], [2.0e6, 103.0], true)
        });
        assert_ne!(
            cache.block(k),
            build(5e-4).as_ref(),
            "the locked-load block differs"
        );
    }
}
