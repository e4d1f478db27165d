//! One FMU instance's life, in safe Rust: the FMI 2.0 co-simulation state machine
//! (FMI 2.0.4 §4.2.4: instantiated → initialisation → stepping → terminated) over the
//! library's [`Simulator`]. The C API ([`crate::api`]) only translates pointers into the
//! calls here and their outcomes into `fmi2Status`.

use ahv::description::Description;
use ahv::model::{Model, TrimSettings};
use ahv::study::AnyModel;
use ahv::study::simulator::{Readout, Simulator, SimulatorState};
use ahv::trim::{Trim, trim};

use crate::export::Export;
use crate::variables::{Causality, Quantity, Variable, table};

/// How a call ended, as FMI counts it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Done.
    Ok,
    /// The step stopped early (an unstart, a choke, leaving the envelope); the instance
    /// stays at its last successful time.
    Discard,
    /// The call was refused; the instance is unchanged.
    Error,
}

/// A refused or stopped call: its status and the reason to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// [`Status::Error`] or [`Status::Discard`].
    pub status: Status,
    /// One line naming the quantity, the value and the limit.
    pub message: String,
}

/// A call's outcome.
pub type Outcome<T = ()> = Result<T, Failure>;

fn error<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure {
        status: Status::Error,
        message: message.into(),
    })
}

/// Where the instance is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Parameters and inputs may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Stepping.
    Stepping,
    /// A step stopped early; only a restored state (or a reset) steps again.
    Discarded,
    /// `fmi2Terminate` was called.
    Terminated,
}

/// What `fmi2GetFMUstate` saves: enough to roll back a step bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    phase: Phase,
    inputs: [f64; 2],
    inputs_set: [bool; 2],
    sim: Option<SimulatorState>,
}

/// The initialised vehicle: the trim it started from and the stepper.
#[derive(Debug, Clone)]
struct Running {
    trim: Trim,
    sim: Simulator,
    /// The parameters it was initialised with (a change before the end of the
    /// initialisation re-trims).
    parameters: [f64; 4],
}

/// One instance ([module docs](self)).
#[derive(Debug)]
pub struct Instance {
    export: Export,
    description: Description,
    variables: Vec<Variable>,
    limits: TrimSettings,
    /// The model built at instantiation (its structural temperature), kept for the trim
    /// while the parameter is unchanged.
    model: Option<(f64, AnyModel)>,
    parameters: [f64; 4],
    inputs: [f64; 2],
    inputs_set: [bool; 2],
    phase: Phase,
    start_time: f64,
    running: Option<Running>,
    readout: Option<Readout>,
    last_successful_time: f64,
}

impl Instance {
    /// An instance of the FMU whose resources hold `vehicle_toml` and `export_toml`, asked for
    /// GUID `guid`.
    ///
    /// # Errors
    /// A GUID that is not this FMU's; an unreadable settings file; an invalid vehicle (the
    /// reason names the key, value and limit).
    pub fn new(guid: &str, vehicle_toml: &str, export_toml: &str) -> Result<Instance, String> {
        let export: Export = toml::from_str(export_toml)
            .map_err(|e| format!("resources/fmu.toml: {}", e.message()))?;
        if guid != export.guid {
            return Err(format!(
                "GUID {guid} is not this FMU's ({}): the model description and the resources \
                 come from different exports",
                export.guid
            ));
        }
        if !(1..=4).contains(&export.modes) {
            return Err(format!(
                "resources/fmu.toml: modes = {} must be in 1..=4",
                export.modes
            ));
        }
        let description = Description::from_toml(vehicle_toml)
            .map_err(|e| format!("resources/vehicle.toml: {e}"))?;
        let model = AnyModel::new(&description, &export.physics(export.structure_temperature))
            .map_err(|e| format!("resources/vehicle.toml: {e}"))?;
        let limits = model.trim_settings();
        let parameters = [
            export.mach,
            export.altitude_m,
            export.structure_temperature,
            export.step_s,
        ];
        Ok(Instance {
            variables: table(export.modes),
            model: Some((export.structure_temperature, model)),
            export,
            description,
            limits,
            parameters,
            inputs: [0.0; 2],
            inputs_set: [false; 2],
            phase: Phase::Instantiated,
            start_time: 0.0,
            running: None,
            readout: None,
            last_successful_time: 0.0,
        })
    }

    /// The bounds the inputs must lie in: `(δe min, δe max)` rad and `(δT min, δT max)`.
    pub fn control_limits(&self) -> [(f64, f64); 2] {
        [self.limits.elevator, self.limits.fer]
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// `fmi2SetupExperiment`: the start time.
    pub fn setup(&mut self, start_time: f64) -> Outcome {
        if self.phase != Phase::Instantiated {
            return error("fmi2SetupExperiment is allowed only before the initialisation");
        }
        if !start_time.is_finite() {
            return error(format!("start time {start_time} s is not finite"));
        }
        self.start_time = start_time;
        self.last_successful_time = start_time;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Outcome {
        if self.phase != Phase::Instantiated {
            return error("fmi2EnterInitializationMode is allowed only once, after instantiation");
        }
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: trims at the parameters (if not already done for
    /// them) and starts stepping.
    pub fn exit_initialization(&mut self) -> Outcome {
        if self.phase != Phase::Initialization {
            return error("fmi2ExitInitializationMode is allowed only in the initialisation");
        }
        self.initialise()?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    /// Builds the running vehicle for the current parameters and inputs.
    fn initialise(&mut self) -> Outcome<&mut Running> {
        let p = self.parameters;
        if self.running.as_ref().is_none_or(|r| r.parameters != p) {
            let [mach, altitude, kelvin, step] = p;
            let model = match self.model.take() {
                Some((t, m)) if t == kelvin => m,
                _ => AnyModel::new(&self.description, &self.export.physics(kelvin))
                    .map_err(|e| fail(format!("structure_temperature = {kelvin} K: {e}")))?,
            };
            let t = trim(&model, mach, altitude).map_err(|e| {
                fail(format!(
                    "no trim at trim.Mach = {mach}, trim.altitude = {altitude} m: {e}"
                ))
            })?;
            let u = [
                if self.inputs_set[0] {
                    self.inputs[0]
                } else {
                    t.elevator
                },
                if self.inputs_set[1] {
                    self.inputs[1]
                } else {
                    t.fer
                },
            ];
            let station = model.station(self.description.sensors.imu_x);
            let mut sim = Simulator::new(model, station, t.state.clone(), u, step)
                .map_err(|e| fail(e.to_string()))?;
            let mut s = sim.state().clone();
            s.time = self.start_time;
            sim.restore(s).map_err(|e| fail(e.to_string()))?;
            self.inputs = u;
            self.readout = None;
            self.running = Some(Running {
                trim: t,
                sim,
                parameters: p,
            });
        }
        match self.running.as_mut() {
            Some(r) => Ok(r),
            None => error("the vehicle is not initialised (a defect)"),
        }
    }

    /// `fmi2SetReal` of value reference `vr`.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Outcome {
        let Some(v) = self.variables.get(vr as usize) else {
            return error(format!("no Real variable has value reference {vr}"));
        };
        let name = v.name.clone();
        if !value.is_finite() {
            return error(format!("{name} = {value} is not finite"));
        }
        match (v.causality, v.quantity) {
            (Causality::Parameter, q) => {
                if !matches!(self.phase, Phase::Instantiated | Phase::Initialization) {
                    return error(format!(
                        "{name} is a fixed parameter: it can be set only before \
                         fmi2ExitInitializationMode"
                    ));
                }
                let i = match q {
                    Quantity::TrimMach => 0,
                    Quantity::TrimAltitude => 1,
                    Quantity::StructureTemperature => 2,
                    _ => 3,
                };
                self.parameters[i] = value;
                Ok(())
            }
            (Causality::Input, q) => {
                let i = usize::from(q == Quantity::Fer);
                let (lo, hi) = [self.limits.elevator, self.limits.fer][i];
                if !(lo..=hi).contains(&value) {
                    return error(format!(
                        "{name} = {value} is outside the vehicle's limits [{lo}, {hi}]"
                    ));
                }
                if matches!(self.phase, Phase::Terminated) {
                    return error(format!("{name}: the instance is terminated"));
                }
                self.inputs[i] = value;
                self.inputs_set[i] = true;
                if let Some(r) = self.running.as_mut() {
                    r.sim
                        .set_controls(self.inputs)
                        .map_err(|e| fail(e.to_string()))?;
                    self.readout = None;
                }
                Ok(())
            }
            _ => error(format!(
                "{name} is not an input or a parameter: it cannot be set"
            )),
        }
    }

    /// `fmi2GetReal` of value reference `vr`.
    pub fn get_real(&mut self, vr: u32) -> Outcome<f64> {
        let Some(v) = self.variables.get(vr as usize) else {
            return error(format!("no Real variable has value reference {vr}"));
        };
        let (quantity, name) = (v.quantity, v.name.clone());
        match v.causality {
            Causality::Parameter => {
                return Ok(self.parameters[match quantity {
                    Quantity::TrimMach => 0,
                    Quantity::TrimAltitude => 1,
                    Quantity::StructureTemperature => 2,
                    _ => 3,
                }]);
            }
            Causality::Input if self.phase == Phase::Instantiated => {
                // Before the trim an input unset is the trim's value, not yet known.
                let i = usize::from(quantity == Quantity::Fer);
                if self.inputs_set[i] {
                    return Ok(self.inputs[i]);
                }
            }
            _ => {}
        }
        if self.phase == Phase::Instantiated {
            return error(format!(
                "{name} is computed at the initialisation: read it after \
                 fmi2EnterInitializationMode"
            ));
        }
        let r = self.initialise()?;
        let x = &r.sim.state().x;
        let n = x.len().saturating_sub(5) / 2;
        let state = |i: usize| x[i];
        let value = match quantity {
            Quantity::Elevator => r.sim.state().controls[0],
            Quantity::Fer => r.sim.state().controls[1],
            Quantity::TrimAlpha => r.trim.alpha,
            Quantity::TrimElevator => r.trim.elevator,
            Quantity::TrimFer => r.trim.fer,
            Quantity::Speed => state(0),
            Quantity::Alpha => state(1),
            Quantity::PitchRate => state(2),
            Quantity::Pitch => state(3),
            Quantity::Altitude => state(4),
            Quantity::Gamma => state(3) - state(1),
            Quantity::Eta(i) => state(5 + i),
            Quantity::EtaDot(i) => state(5 + n + i),
            _ => {
                if self.readout.is_none() {
                    let Some(r) = self.running.as_ref() else {
                        return error("the vehicle is not initialised (a defect)");
                    };
                    let readout = r.sim.readout().map_err(|e| {
                        fail(format!("outputs at t = {} s: {e}", r.sim.state().time))
                    })?;
                    self.readout = Some(readout);
                }
                let Some(o) = self.readout.as_ref() else {
                    return error("no readout (a defect)");
                };
                match quantity {
                    Quantity::ImuAlpha => o.measured[1],
                    Quantity::ImuPitchRate => o.measured[2],
                    Quantity::ImuPitch => o.measured[3],
                    Quantity::ImuNormalLoad => o.normal_acceleration_g,
                    Quantity::Mach => o.flight.mach,
                    Quantity::DynamicPressure => o.flight.dynamic_pressure,
                    Quantity::ThrustCoefficient => o.flight.thrust_coefficient,
                    Quantity::LiftToDrag => o.flight.lift_to_drag,
                    Quantity::Thrust => o.flight.thrust,
                    Quantity::Lift => o.flight.lift,
                    Quantity::Drag => o.flight.drag,
                    _ => return error(format!("{name} has no value (a defect)")),
                }
            }
        };
        Ok(value)
    }

    /// `fmi2DoStep` from `time` by `step` (s).
    pub fn do_step(&mut self, time: f64, step: f64) -> Outcome {
        match self.phase {
            Phase::Stepping => {}
            Phase::Discarded => {
                return error(format!(
                    "the last step stopped at t = {} s: restore a state (fmi2SetFMUstate) or \
                     reset before stepping again",
                    self.last_successful_time
                ));
            }
            _ => return error("fmi2DoStep is allowed only after fmi2ExitInitializationMode"),
        }
        let Some(r) = self.running.as_mut() else {
            return error("the vehicle is not initialised (a defect)");
        };
        let now = r.sim.state().time;
        if !time.is_finite() || (time - now).abs() > 1e-9 * now.abs().max(1.0) {
            return error(format!(
                "communication point {time} s is not the FMU's time {now} s"
            ));
        }
        if !(step.is_finite() && step > 0.0) {
            return error(format!("communication step {step} s must be > 0"));
        }
        self.readout = None;
        let result = r.sim.advance(step);
        match result {
            Ok(()) => {
                // The host's own clock, so that communication points add up exactly.
                let mut s = r.sim.state().clone();
                s.time = time + step;
                r.sim.restore(s).map_err(|e| fail(e.to_string()))?;
                self.last_successful_time = time + step;
                Ok(())
            }
            // The vehicle left its envelope inside the step: the state is at the last
            // sub-step that succeeded.
            Err(ahv::Error::AtTime { time: at, error }) => {
                self.last_successful_time = r.sim.state().time;
                self.phase = Phase::Discarded;
                Err(Failure {
                    status: Status::Discard,
                    message: format!("step stopped at t = {at} s: {error}"),
                })
            }
            Err(e) => error(e.to_string()),
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Outcome {
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to just after instantiation, parameters at their start values.
    pub fn reset(&mut self) {
        self.parameters = [
            self.export.mach,
            self.export.altitude_m,
            self.export.structure_temperature,
            self.export.step_s,
        ];
        self.inputs = [0.0; 2];
        self.inputs_set = [false; 2];
        self.phase = Phase::Instantiated;
        self.start_time = 0.0;
        self.last_successful_time = 0.0;
        if let Some(r) = self.running.take() {
            let kelvin = r.parameters[2];
            let Running { sim, .. } = r;
            self.model = Some((kelvin, sim.into_model()));
        }
        self.readout = None;
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: a step stopped and the run cannot go on.
    pub fn terminated(&self) -> bool {
        matches!(self.phase, Phase::Discarded | Phase::Terminated)
    }

    /// `fmi2GetFMUstate`.
    pub fn save(&self) -> Saved {
        Saved {
            phase: self.phase,
            inputs: self.inputs,
            inputs_set: self.inputs_set,
            sim: self.running.as_ref().map(|r| r.sim.state().clone()),
        }
    }

    /// `fmi2SetFMUstate`.
    pub fn restore(&mut self, s: &Saved) -> Outcome {
        match (&s.sim, self.running.as_mut()) {
            (Some(state), Some(r)) => r
                .sim
                .restore(state.clone())
                .map_err(|e| fail(format!("the saved state: {e}")))?,
            (None, None) => {}
            _ => {
                return error(
                    "the saved state is of another phase (before or after the initialisation)",
                );
            }
        }
        self.phase = match s.phase {
            Phase::Discarded => Phase::Stepping,
            p => p,
        };
        if let Some(st) = &s.sim {
            self.last_successful_time = st.time;
        }
        self.inputs = s.inputs;
        self.inputs_set = s.inputs_set;
        self.readout = None;
        Ok(())
    }
}

fn fail(message: String) -> Failure {
    Failure {
        status: Status::Error,
        message,
    }
}

impl Saved {
    /// The state as bytes (`fmi2SerializeFMUstate`): a magic, the phase and flags, then
    /// little-endian f64s.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = MAGIC.to_vec();
        b.push(match self.phase {
            Phase::Instantiated => 0,
            Phase::Initialization => 1,
            Phase::Stepping => 2,
            Phase::Discarded => 3,
            Phase::Terminated => 4,
        });
        b.push(u8::from(self.inputs_set[0]) | (u8::from(self.inputs_set[1]) << 1));
        let mut reals = self.inputs.to_vec();
        if let Some(s) = &self.sim {
            b.push(1);
            reals.push(s.time);
            reals.extend_from_slice(&s.controls);
            reals.extend_from_slice(&s.x);
        } else {
            b.push(0);
        }
        b.extend_from_slice(&(reals.len() as u64).to_le_bytes());
        for r in reals {
            b.extend_from_slice(&r.to_le_bytes());
        }
        b
    }

    /// The state back from [`Saved::to_bytes`].
    ///
    /// # Errors
    /// Bytes that are not a serialised state of this FMU.
    pub fn from_bytes(b: &[u8]) -> Result<Saved, String> {
        let bad = || "the bytes are not a serialised ahv FMU state".to_string();
        let rest = b.strip_prefix(MAGIC.as_slice()).ok_or_else(bad)?;
        let [phase, flags, has_sim, rest @ ..] = rest else {
            return Err(bad());
        };
        let (count, rest) = rest.split_first_chunk::<8>().ok_or_else(bad)?;
        let count = u64::from_le_bytes(*count);
        if count as usize != rest.len() / 8 || rest.len() % 8 != 0 {
            return Err(bad());
        }
        let reals: Vec<f64> = rest
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect();
        let phase = match phase {
            0 => Phase::Instantiated,
            1 => Phase::Initialization,
            2 => Phase::Stepping,
            3 => Phase::Discarded,
            4 => Phase::Terminated,
            _ => return Err(bad()),
        };
        let (inputs, rest) = reals.split_first_chunk::<2>().ok_or_else(bad)?;
        let sim = match has_sim {
            0 if rest.is_empty() => None,
            1 if rest.len() >= 3 => Some(SimulatorState {
                time: rest[0],
                controls: [rest[1], rest[2]],
                x: rest[3..].to_vec(),
            }),
            _ => return Err(bad()),
        };
        Ok(Saved {
            phase,
            inputs: *inputs,
            inputs_set: [flags & 1 != 0, flags & 2 != 0],
            sim,
        })
    }
}

const MAGIC: [u8; 8] = *b"ahvfmu1\0";

#[cfg(test)]
mod tests {
    use super::*;

    fn export_files(viscous: bool) -> (Export, String, String) {
        let d = Description::default_vehicle();
        let e = Export::new(&d, 1, viscous, 8.0, 25_000.0, 310.15, 0.01);
        let vehicle = toml::to_string(&d).expect("vehicle TOML");
        let export = toml::to_string(&e).expect("export TOML");
        (e, vehicle, export)
    }

    fn vr(q: Quantity) -> u32 {
        table(1)
            .iter()
            .position(|v| v.quantity == q)
            .expect("in the table") as u32
    }

    fn stepping() -> Instance {
        let (e, vehicle, export) = export_files(false);
        let mut i = Instance::new(&e.guid, &vehicle, &export).expect("instance");
        i.setup(0.0).expect("setup");
        i.enter_initialization().expect("enter");
        i.exit_initialization().expect("exit");
        i
    }

    /// The life of an instance: trimmed at the start parameters, the inputs at the trim,
    /// level flight at 1 g, then a step that moves it.
    #[test]
    fn an_instance_trims_and_steps() {
        let mut i = stepping();
        let de0 = i.get_real(vr(Quantity::TrimElevator)).expect("trim δe");
        assert_eq!(i.get_real(vr(Quantity::Elevator)).expect("δe"), de0);
        let nz = i.get_real(vr(Quantity::ImuNormalLoad)).expect("n_z");
        assert!((nz - 1.0).abs() < 1e-6, "{nz}");
        let mach = i.get_real(vr(Quantity::Mach)).expect("Mach");
        assert!((mach - 8.0).abs() < 1e-9, "{mach}");
        i.set_real(vr(Quantity::Elevator), de0 + 0.02).expect("δe");
        let a0 = i.get_real(vr(Quantity::Alpha)).expect("α");
        i.do_step(0.0, 0.1).expect("step");
        assert_ne!(i.get_real(vr(Quantity::Alpha)).expect("α"), a0);
        assert_eq!(i.last_successful_time(), 0.1);
    }

    /// Calls out of order, values out of range and unknown references are refused with the
    /// name, value and limit; the instance is unchanged.
    #[test]
    fn refusals_name_what_and_why() {
        let (e, vehicle, export) = export_files(false);
        let mut i = Instance::new(&e.guid, &vehicle, &export).expect("instance");
        let msg = |o: Outcome| o.expect_err("refused").message;
        assert!(msg(i.do_step(0.0, 0.1)).contains("after fmi2ExitInitializationMode"));
        assert!(msg(i.set_real(vr(Quantity::Elevator), 1.0)).contains("delta_e = 1"));
        assert!(msg(i.set_real(vr(Quantity::Fer), f64::NAN)).contains("not finite"));
        assert!(msg(i.set_real(vr(Quantity::Speed), 1.0)).contains("cannot be set"));
        assert!(msg(i.set_real(500, 1.0)).contains("value reference 500"));
        assert!(
            i.get_real(vr(Quantity::Speed)).is_err(),
            "no state before the trim"
        );
        i.set_real(vr(Quantity::TrimMach), 0.5)
            .expect("a parameter may be set");
        i.enter_initialization().expect("enter");
        assert!(msg(i.exit_initialization()).contains("trim.Mach = 0.5"));
        let mut i = stepping();
        assert!(msg(i.set_real(vr(Quantity::TrimMach), 7.0)).contains("fixed parameter"));
        assert!(msg(i.do_step(0.5, 0.1)).contains("communication point"));
        assert!(msg(i.do_step(0.0, -0.1)).contains("must be > 0"));
    }

    /// The resources must be this export's and a valid vehicle.
    #[test]
    fn foreign_or_bad_resources_are_refused() {
        let (e, vehicle, export) = export_files(false);
        let err = Instance::new("{x}", &vehicle, &export).expect_err("GUID");
        assert!(err.contains("GUID"), "{err}");
        let bad = vehicle.replace("L = 30.48", "L = -1.0");
        let err = Instance::new(&e.guid, &bad, &export).expect_err("vehicle");
        assert!(
            err.contains("vehicle.toml") && err.contains("body.L"),
            "{err}"
        );
        let err = Instance::new(&e.guid, &vehicle, "modes = ").expect_err("settings");
        assert!(err.contains("fmu.toml"), "{err}");
    }

    /// A saved state, also through its bytes, replays a step bit for bit; garbage bytes are
    /// refused.
    #[test]
    fn saved_states_replay_bit_for_bit() {
        let mut i = stepping();
        let de0 = i.get_real(vr(Quantity::TrimElevator)).expect("trim δe");
        i.set_real(vr(Quantity::Elevator), de0 - 0.03).expect("δe");
        let saved = i.save();
        i.do_step(0.0, 0.05).expect("step");
        let first: Vec<f64> = (9..28).map(|r| i.get_real(r).expect("output")).collect();
        let bytes = saved.to_bytes();
        let back = Saved::from_bytes(&bytes).expect("bytes");
        assert_eq!(back, saved);
        i.restore(&back).expect("restore");
        i.do_step(0.0, 0.05).expect("step");
        let again: Vec<f64> = (9..28).map(|r| i.get_real(r).expect("output")).collect();
        assert_eq!(first, again);
        for bad in [&bytes[..bytes.len() - 1], b"ahvfmu1\0\x09", &[][..]] {
            assert!(Saved::from_bytes(bad).is_err());
        }
    }

    /// Reset returns to the start parameters and the instantiated phase.
    #[test]
    fn reset_starts_over() {
        let mut i = stepping();
        i.do_step(0.0, 0.05).expect("step");
        i.reset();
        assert_eq!(i.phase(), Phase::Instantiated);
        assert_eq!(i.get_real(vr(Quantity::TrimMach)).expect("Mach"), 8.0);
        i.setup(0.0).expect("setup");
        i.enter_initialization().expect("enter");
        i.exit_initialization().expect("exit");
        i.do_step(0.0, 0.05).expect("step");
    }
}
