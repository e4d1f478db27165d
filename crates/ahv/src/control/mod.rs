//! Flight control on the model: LQR with integral action, its stability margins, and the
//! closed loop flown on the nonlinear flexible vehicle with actuators and body-mounted
//! sensors (docs/control.md).
//!
//! - [`mod@lqr`]: the regulator and Bryson's rule, on [`crate::linalg::care`].
//! - [`margins`]: gain, phase and disk margins, loop at a time at the plant inputs.
//! - [`mod@design`]: the cruise controller at a trim — residualised design model, integrators on
//!   V and h, measurements at the IMU station, the structural notch, the actuators.
//! - [`mod@fly`]: the nonlinear closed loop.
//! - [`sensors`]: what body-mounted sensors read on the bending vehicle.
//! - [`schedule`]: controllers over Mach × altitude, interpolated C¹ between the nodes.

pub mod design;
pub mod fly;
pub mod lqr;
pub mod margins;
pub mod schedule;
pub mod sensors;

pub use design::{Controller, DesignSettings, NOTCH_DAMPING, Notch, Weights, design, residualise};
pub use fly::{Command, Flight, fly};
pub use lqr::{Lqr, bryson, lqr};
pub use margins::{Grid, LoopMargins, at_inputs, input_loop, loop_matrix, siso};
pub use schedule::Schedule;
