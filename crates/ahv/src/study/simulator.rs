//! A fixed-step simulator that a host advances one communication step at a time — a
//! co-simulation master (the FMU), a user's own loop, `ahv simulate` — with the state it can
//! save and restore.
//!
//! - Integrator: classical RK4 ([`crate::dynamics::rk4_step`]); a step of length H is taken
//!   as `k = ⌈H / h_max⌉` equal sub-steps, so no sub-step exceeds the integrator step h_max.
//! - Controls are held over the step (zero-order hold, as a sampled-data host applies them;
//!   Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., §4.3), and
//!   must lie within the vehicle's limits (|δe| ≤ the elevator's maximum deflection,
//!   0 ≤ δT ≤ the engine's maximum).
//! - A sub-step that leaves the model's validity (an unstart, a choked combustor, a state
//!   outside the atmosphere) stops the step there: the state stays at the last sub-step that
//!   succeeded, with its time, so the host can roll back or end the run.

use crate::description::Description;
use crate::dynamics::{MAX_STEPS, rk4_step};
use crate::error::{Error, Limit, Result, check};
use crate::model::{FlightOutputs, Model, Station, TrimSettings, index};
use crate::study::{AnyModel, Physics};
use crate::trim::{Trim, trim};

/// What a simulator carries from step to step: everything a host needs to roll it back.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatorState {
    /// Time (s).
    pub time: f64,
    /// Plant state `(V, α, Q, θ, h, η, η̇)`.
    pub x: Vec<f64>,
    /// Controls `(δe rad, δT)` held over the next step.
    pub controls: [f64; 2],
}

/// What the state alone shows: the flight-path angle, the IMU's readings, Mach and dynamic
/// pressure — available at any valid state, whatever the controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readout {
    /// Flight-path angle γ = θ − α (rad).
    pub gamma: f64,
    /// Measurements `(V, α_m, Q_m, θ_m, h)` at the IMU ([`crate::control::sensors`]).
    pub measured: [f64; 5],
    /// Mach number, in the model's speed of sound.
    pub mach: f64,
    /// Dynamic pressure ½ρV² (Pa), ρ of the US Standard Atmosphere 1976.
    pub dynamic_pressure: f64,
}

/// What the state and the held controls make: the forces and the accelerometer, which need
/// the model evaluated (and so its validity: an engine that chokes at these controls has no
/// thrust to report).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// The accelerometer's normal load factor at the IMU (g).
    pub normal_acceleration_g: f64,
    /// Mach, dynamic pressure, forces, C_T, L/D.
    pub flight: FlightOutputs,
}

/// The stepper ([module docs](self)).
#[derive(Debug, Clone)]
pub struct Simulator<M = AnyModel> {
    model: M,
    station: Station,
    limits: TrimSettings,
    step: f64,
    state: SimulatorState,
}

impl Simulator<AnyModel> {
    /// A simulator of vehicle `d` with `physics`, started at the trimmed level cruise at
    /// `mach` and `altitude` (m), its IMU at the vehicle's sensor station, integrator step
    /// `step` (s). Returns the trim as well.
    ///
    /// # Errors
    /// An invalid vehicle or physics; a trim that is not found; a step out of range.
    pub fn at_trim(
        d: &Description,
        physics: &Physics,
        mach: f64,
        altitude: f64,
        step: f64,
    ) -> Result<(Simulator, Trim)> {
        let model = AnyModel::new(d, physics)?;
        let t = trim(&model, mach, altitude)?;
        let station = model.station(d.sensors.imu_x);
        let sim = Simulator::new(model, station, t.state.clone(), [t.elevator, t.fer], step)?;
        Ok((sim, t))
    }
}

impl<M: Model> Simulator<M> {
    /// A simulator of `model` from state `x0` with controls `controls`, sensors at
    /// `station`, integrator step `step` (s).
    ///
    /// # Errors
    /// A state of the wrong length or not finite; controls outside the limits; a step not in
    /// (0, 1] s.
    pub fn new(
        model: M,
        station: Station,
        x0: Vec<f64>,
        controls: [f64; 2],
        step: f64,
    ) -> Result<Simulator<M>> {
        check("integrator step (s)", step, Limit::Within(1e-9, 1.0))?;
        let limits = model.trim_settings();
        let mut sim = Simulator {
            model,
            station,
            limits,
            step,
            state: SimulatorState {
                time: 0.0,
                x: Vec::new(),
                controls,
            },
        };
        sim.restore(SimulatorState {
            time: 0.0,
            x: x0,
            controls,
        })?;
        Ok(sim)
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The model back, the simulator dropped.
    pub fn into_model(self) -> M {
        self.model
    }

    /// The integrator step (s).
    pub fn step(&self) -> f64 {
        self.step
    }

    /// The state: time, plant state, held controls.
    pub fn state(&self) -> &SimulatorState {
        &self.state
    }

    /// The bounds the controls must lie in: `(δe min, δe max)` rad and `(δT min, δT max)`.
    pub fn control_limits(&self) -> [(f64, f64); 2] {
        [self.limits.elevator, self.limits.fer]
    }

    /// Restores a state saved by [`Simulator::state`] (a rollback), or sets one.
    ///
    /// # Errors
    /// A state of the wrong length or not finite; controls outside the limits.
    pub fn restore(&mut self, state: SimulatorState) -> Result<()> {
        crate::error::check_len("state length", state.x.len(), self.model.states())?;
        check("time (s)", state.time, Limit::Finite)?;
        for (&v, name) in state
            .x
            .iter()
            .zip(STATE_NAMES.iter().chain(MODAL_NAME.iter().cycle()))
        {
            check(name, v, Limit::Finite)?;
        }
        self.check_controls(state.controls)?;
        self.state = state;
        Ok(())
    }

    /// Sets the controls `(δe rad, δT)` held from now on.
    ///
    /// # Errors
    /// A control not finite or outside the limits.
    pub fn set_controls(&mut self, controls: [f64; 2]) -> Result<()> {
        self.check_controls(controls)?;
        self.state.controls = controls;
        Ok(())
    }

    fn check_controls(&self, [de, fer]: [f64; 2]) -> Result<()> {
        let (lo, hi) = self.limits.elevator;
        check("elevator δe (rad)", de, Limit::Within(lo, hi))?;
        let (lo, hi) = self.limits.fer;
        check("fuel equivalence ratio δT", fer, Limit::Within(lo, hi))
    }

    /// Advances by `duration` (s) in `⌈duration / step⌉` equal RK4 sub-steps with the
    /// controls held.
    ///
    /// # Errors
    /// A duration not positive or needing more than [`MAX_STEPS`] sub-steps (nothing is
    /// done); [`Error::AtTime`] where a sub-step leaves the model's validity — the state is
    /// then that of the last sub-step that succeeded ([module docs](self)).
    pub fn advance(&mut self, duration: f64) -> Result<()> {
        check("step duration (s)", duration, Limit::Above(0.0))?;
        let ratio = duration / self.step;
        check(
            "integrator sub-steps in one step",
            ratio,
            Limit::AtMost(MAX_STEPS),
        )?;
        let k = (ratio - 1e-9).ceil().max(1.0) as usize;
        let h = duration / k as f64;
        let u = self.state.controls;
        let start = self.state.time;
        for i in 0..k {
            let t = start + i as f64 * h;
            let model = &self.model;
            let mut f = |_: f64, x: &[f64]| model.derivatives_f64(x, &u);
            let next = rk4_step(&mut f, t, &self.state.x, h).and_then(|x| {
                match x.iter().all(|v| v.is_finite()) {
                    true => Ok(x),
                    false => Err(Error::NonFinite {
                        quantity: "simulated state",
                    }),
                }
            });
            match next {
                Ok(x) => self.state.x = x,
                Err(e) => {
                    self.state.time = t;
                    return Err(Error::AtTime {
                        time: t,
                        error: Box::new(e),
                    });
                }
            }
        }
        self.state.time = start + duration;
        Ok(())
    }

    /// What the state shows ([`Readout`]).
    ///
    /// # Errors
    /// An altitude outside the atmosphere.
    pub fn readout(&self) -> Result<Readout> {
        let x = &self.state.x;
        let air = crate::atmosphere::us76(x[index::H])?;
        Ok(Readout {
            gamma: x[index::THETA] - x[index::ALPHA],
            measured: crate::control::sensors::measure(&self.station, x),
            mach: x[index::V] / self.model.speed_of_sound(x[index::H])?,
            dynamic_pressure: 0.5 * air.density * x[index::V] * x[index::V],
        })
    }

    /// The forces and the accelerometer at the state and the held controls ([`Loads`]).
    ///
    /// # Errors
    /// The model's validity errors there (e.g. a control just set that chokes the engine).
    pub fn loads(&self) -> Result<Loads> {
        let (x, u) = (&self.state.x, &self.state.controls);
        let xd = self.model.derivatives_f64(x, u)?;
        Ok(Loads {
            normal_acceleration_g: crate::control::sensors::normal_acceleration_g(
                &self.station,
                x,
                &xd,
            ),
            flight: self.model.outputs(x, u)?,
        })
    }
}

/// Names of the rigid states in errors.
const STATE_NAMES: [&str; 5] = [
    "speed V (m/s)",
    "angle of attack α (rad)",
    "pitch rate Q (rad/s)",
    "pitch angle θ (rad)",
    "altitude h (m)",
];
const MODAL_NAME: [&str; 1] = ["modal state"];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{Method, simulate};

    fn trimmed() -> (Simulator, Trim) {
        let d = Description::default_vehicle();
        let physics = Physics::full(crate::vehicle::Options::default().with_viscous(false));
        Simulator::at_trim(&d, &physics, 8.0, 25_000.0, 0.01).expect("trim")
    }

    /// Held at the trim, the state stays there (the trim's residual is 1e-9 scaled).
    #[test]
    fn trim_is_an_equilibrium() {
        let (mut sim, t) = trimmed();
        sim.advance(0.5).expect("step");
        let x = &sim.state().x;
        assert!((x[index::V] - t.state[index::V]).abs() < 1e-4);
        assert!((x[index::ALPHA] - t.alpha).abs() < 1e-7);
        assert_eq!(sim.state().time, 0.5);
        let l = sim.loads().expect("loads");
        let nz = l.normal_acceleration_g;
        assert!((nz - 1.0).abs() < 1e-6, "{nz}");
        let r = sim.readout().expect("readout");
        assert_eq!(r.mach, l.flight.mach);
        assert_eq!(r.dynamic_pressure, l.flight.dynamic_pressure);
    }

    /// With constant controls, steps of 10 ms are the RK4 of `dynamics::simulate` with
    /// the same step, bit for bit; a long step is split into sub-steps no longer than h.
    #[test]
    fn steps_are_the_integrators() {
        let (mut sim, t) = trimmed();
        let u = [t.elevator + 0.01, t.fer];
        sim.set_controls(u).expect("controls");
        for _ in 0..20 {
            sim.advance(0.01).expect("step");
        }
        let traj = simulate(
            sim.model(),
            &t.state,
            |_| u,
            0.2,
            0.01,
            Method::Rk4 { step: 0.01 },
        )
        .expect("simulate");
        assert_eq!(&sim.state().x, traj.states.last().expect("states"));
        let (mut long, _) = trimmed();
        long.set_controls(u).expect("controls");
        long.advance(0.1).expect("step");
        long.advance(0.1).expect("step");
        assert_eq!(&long.state().x, traj.states.last().expect("states"));
    }

    /// A saved state restored reproduces the step bit for bit.
    #[test]
    fn rollback_reproduces_a_step() {
        let (mut sim, t) = trimmed();
        sim.set_controls([t.elevator - 0.02, t.fer])
            .expect("controls");
        let saved = sim.state().clone();
        sim.advance(0.05).expect("step");
        let first = sim.state().clone();
        sim.restore(saved).expect("restore");
        sim.advance(0.05).expect("step");
        assert_eq!(sim.state(), &first);
    }

    /// Controls outside the vehicle's limits, bad states and steps are typed errors.
    #[test]
    fn bad_inputs_are_refused() {
        let (mut sim, t) = trimmed();
        assert!(sim.set_controls([1.0, t.fer]).is_err());
        assert!(sim.set_controls([t.elevator, -0.1]).is_err());
        assert!(sim.set_controls([f64::NAN, t.fer]).is_err());
        assert!(sim.advance(0.0).is_err());
        assert!(sim.advance(1e9).is_err());
        let mut bad = sim.state().clone();
        bad.x.pop();
        assert!(sim.restore(bad).is_err());
        let mut bad = sim.state().clone();
        bad.x[6] = f64::INFINITY;
        assert!(sim.restore(bad).is_err());
        assert_eq!(sim.state().time, 0.0);
    }

    /// A steep dive out of the engine's envelope stops at the last good sub-step, with its
    /// time, and says when.
    #[test]
    fn leaving_the_model_stops_at_the_last_good_sub_step() {
        let (mut sim, t) = trimmed();
        let mut s = sim.state().clone();
        s.x[index::THETA] = t.alpha - 0.3;
        sim.restore(s).expect("restore");
        let e = sim.advance(5.0).expect_err("the ground is reached");
        let Error::AtTime { time, .. } = e else {
            panic!("{e}")
        };
        assert!(time > 1.0 && time < 5.0, "{time}"); // the limit is reached at 2.39 s
        assert_eq!(sim.state().time, time);
        assert!(sim.state().x.iter().all(|v| v.is_finite()));
    }
}
