//! Friction laws of the paper, per axis and per direction of motion:
//! the static asymmetric Stribeck model, eq. (3), and the asymmetric LuGre model,
//! eq. (16) with the positive `g` of NOTES.md.
//!
//! The static model is discontinuous at zero velocity; its stick/slip logic (the
//! axis stays stuck while the net torque is within the breakaway torque of the side
//! it pushes) lives in the simulator's integrator, which locates the velocity zero
//! crossings and the breakaway instants exactly. This module gives the smooth
//! pieces it needs.

pub mod lugre;
pub mod stribeck;
