//! The closed loop flown on the nonlinear flexible vehicle: plant, actuators with their
//! position and rate limits, body-mounted sensors, notch filters and integrators in one
//! state, integrated by fixed-step RK4 ([`crate::dynamics::integrate`]).

use serde::Serialize;

use super::design::Controller;
use super::sensors::normal_acceleration_g;
use crate::dynamics::{Method, integrate};
use crate::error::{Error, Limit, Result, check};
use crate::model::{Model, index};

/// Steps in the speed and altitude commands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Command {
    /// Speed step (m/s).
    pub speed_step_m_s: f64,
    /// Altitude step (m).
    pub altitude_step_m: f64,
    /// When both steps are applied (s).
    pub at_s: f64,
}

/// A closed-loop flight, one row per output sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Flight {
    /// Times (s).
    pub time_s: Vec<f64>,
    /// Plant states, one per time.
    pub states: Vec<Vec<f64>>,
    /// Elevator position delivered by the actuator (rad).
    pub elevator_rad: Vec<f64>,
    /// Elevator rate (rad/s).
    pub elevator_rate_rad_s: Vec<f64>,
    /// Fuel equivalence ratio delivered.
    pub fer: Vec<f64>,
    /// Controller commands (δe rad, δT), before the actuators' limits.
    pub commands: Vec<[f64; 2]>,
    /// Pitch rate the IMU measures (rad/s).
    pub measured_pitch_rate_rad_s: Vec<f64>,
    /// Normal specific force at the IMU (g), up positive.
    pub normal_acceleration_g: Vec<f64>,
    /// Speed and altitude commands.
    pub reference: Vec<[f64; 2]>,
    /// Derivative evaluations spent.
    pub evaluations: usize,
}

/// Flies `controller` on `model` from its trim for `duration` s, commands `command`, RK4
/// step `dt`, one sample every `output_step`.
///
/// # Errors
/// The model's errors along the way (with the time: an unstart, choking, leaving the
/// atmosphere); a bad duration or step.
pub fn fly<M: Model>(
    model: &M,
    controller: &Controller,
    command: Command,
    duration: f64,
    dt: f64,
    output_step: f64,
) -> Result<Flight> {
    check("command time (s)", command.at_s, Limit::AtLeast(0.0))?;
    check(
        "command time (s, before the end of the flight)",
        command.at_s,
        Limit::Below(duration),
    )?;
    check(
        "speed step (m/s)",
        command.speed_step_m_s,
        Limit::Within(-500.0, 500.0),
    )?;
    check(
        "altitude step (m)",
        command.altitude_step_m,
        Limit::Within(-5000.0, 5000.0),
    )?;
    let lay = controller.layout();
    let p = lay.plant;
    let mut x0 = vec![0.0; lay.states];
    x0[..p].copy_from_slice(&controller.x0);
    x0[lay.actuators] = controller.u0[0];
    x0[lay.actuators + 2] = controller.u0[1];
    let reference = |t: f64| {
        let on = if t >= command.at_s { 1.0 } else { 0.0 };
        [
            controller.x0[index::V] + on * command.speed_step_m_s,
            controller.x0[index::H] + on * command.altitude_step_m,
        ]
    };
    let split = |x: &[f64]| {
        let y = controller.measure(&x[..p]);
        let dy: [f64; 5] = std::array::from_fn(|i| y[i] - controller.y0[i]);
        let z = [x[lay.integrators], x[lay.integrators + 1]];
        let c = controller.command(&dy, &x[lay.filters..lay.integrators], &z);
        (dy, c)
    };
    let mut rhs = |t: f64, x: &[f64]| -> Result<Vec<f64>> {
        let (dy, c) = split(x);
        let xa = &x[lay.actuators..lay.actuators + 4];
        let u = controller.plant_controls(xa);
        let mut f = model
            .derivatives_f64(&x[..p], &u)
            .map_err(|e| Error::AtTime {
                time: t,
                error: Box::new(e),
            })?;
        f.extend_from_slice(&controller.actuator_rates(xa, c));
        f.extend(controller.filter_rates(&dy, &x[lay.filters..lay.integrators]));
        let r = reference(t);
        f.push(x[index::V] - r[0]);
        f.push(x[index::H] - r[1]);
        Ok(f)
    };
    let traj = integrate(
        &mut rhs,
        &x0,
        duration,
        output_step,
        Method::Rk4 { step: dt },
    )?;
    let mut flight = Flight {
        time_s: traj.time.clone(),
        states: Vec::with_capacity(traj.time.len()),
        elevator_rad: Vec::new(),
        elevator_rate_rad_s: Vec::new(),
        fer: Vec::new(),
        commands: Vec::new(),
        measured_pitch_rate_rad_s: Vec::new(),
        normal_acceleration_g: Vec::new(),
        reference: Vec::new(),
        evaluations: traj.evaluations,
    };
    for (&t, x) in traj.time.iter().zip(&traj.states) {
        let (dy, c) = split(x);
        let xa = &x[lay.actuators..lay.actuators + 4];
        let u = controller.plant_controls(xa);
        let rate = controller.actuator_rates(xa, c)[0];
        let xd = model
            .derivatives_f64(&x[..p], &u)
            .map_err(|e| Error::AtTime {
                time: t,
                error: Box::new(e),
            })?;
        let nz = normal_acceleration_g(&controller.station, &x[..p], &xd);
        flight.states.push(x[..p].to_vec());
        flight.elevator_rad.push(u[0]);
        flight.elevator_rate_rad_s.push(rate);
        flight.fer.push(u[1]);
        flight.commands.push(c);
        flight
            .measured_pitch_rate_rad_s
            .push(dy[2] + controller.y0[2]);
        flight.normal_acceleration_g.push(nz);
        flight.reference.push(reference(t));
    }
    Ok(flight)
}
