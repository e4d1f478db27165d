//! One FMU instance's life, in safe Rust: the FMI 2.0 co-simulation state machine
//! (FMI 2.0.4 §4.2.4: instantiated → initialisation → stepping → terminated) over the
//! library's [`Simulator`]. The C API (`api.rs`) only translates pointers into the
//! calls here and their outcomes into `fmi2Status`.

use ahv::description::Description;
use ahv::model::{Model, TrimSettings};
use ahv::study::AnyModel;
use ahv::study::simulator::{Loads, Readout, Simulator, SimulatorState};
use ahv::trim::{Trim, trim};

use crate::export::Export;
use crate::variables::{Causality, Quantity, Variable, table};

/// Most RK4 sub-steps one `fmi2DoStep` may take (1 000 s of flight at the default 10 ms):
/// the work of a call is bounded before it starts.
pub const MAX_SUB_STEPS: f64 = 1e5;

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
    Err(fail(message))
}

fn fail(message: impl Into<String>) -> Failure {
    Failure {
        status: Status::Error,
        message: message.into(),
    }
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

/// What `fmi2GetFMUstate` saves: everything that decides the next step, so a restore
/// replays it bit for bit — also onto an instance that was reset or has other parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    guid: String,
    phase: Phase,
    parameters: [f64; 4],
    start_time: f64,
    last_successful_time: f64,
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
    /// A model not in use by a [`Running`] (built at instantiation), with its structural
    /// temperature, kept for the next trim.
    model: Option<(f64, AnyModel)>,
    parameters: [f64; 4],
    inputs: [f64; 2],
    inputs_set: [bool; 2],
    phase: Phase,
    start_time: f64,
    running: Option<Running>,
    readout: Option<Readout>,
    loads: Option<Loads>,
    /// The last loads computed, and when: what an output that needs the model reports, with
    /// a warning, where the model has no value at the current state and inputs.
    last_loads: Option<(f64, Loads)>,
    warning: Option<String>,
    last_successful_time: f64,
}

fn parameter_index(q: Quantity) -> usize {
    match q {
        Quantity::TrimMach => 0,
        Quantity::TrimAltitude => 1,
        Quantity::StructureTemperature => 2,
        _ => 3,
    }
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
            loads: None,
            last_loads: None,
            warning: None,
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

    /// A warning the last call left (an output reported from an earlier time), taken.
    pub fn take_warning(&mut self) -> Option<String> {
        self.warning.take()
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

    /// A running vehicle for parameters `p`: the trim there, the inputs (those not set at the
    /// trim's values), the time `start`. The instance is unchanged but for its spare model.
    fn build(
        &mut self,
        p: [f64; 4],
        inputs: [f64; 2],
        set: [bool; 2],
        start: f64,
    ) -> Outcome<Running> {
        let [mach, altitude, kelvin, step] = p;
        if !(1e-9..=1.0).contains(&step) {
            return error(format!("step = {step} s is outside [1e-9, 1] s"));
        }
        let model = match self.model.take() {
            Some((t, m)) if t == kelvin => m,
            other => {
                self.model = other;
                AnyModel::new(&self.description, &self.export.physics(kelvin))
                    .map_err(|e| fail(format!("structure_temperature = {kelvin} K: {e}")))?
            }
        };
        let t = match trim(&model, mach, altitude) {
            Ok(t) => t,
            Err(e) => {
                self.model = Some((kelvin, model));
                return error(format!(
                    "no trim at trim.Mach = {mach}, trim.altitude = {altitude} m: {e}"
                ));
            }
        };
        let u = [
            if set[0] { inputs[0] } else { t.elevator },
            if set[1] { inputs[1] } else { t.fer },
        ];
        let station = model.station(self.description.sensors.imu_x);
        let mut sim = Simulator::new(model, station, t.state.clone(), u, step)
            .map_err(|e| fail(e.to_string()))?;
        let mut s = sim.state().clone();
        s.time = start;
        sim.restore(s).map_err(|e| fail(e.to_string()))?;
        Ok(Running {
            trim: t,
            sim,
            parameters: p,
        })
    }

    /// The running vehicle for the current parameters and inputs, trimmed if not yet.
    fn initialise(&mut self) -> Outcome<&mut Running> {
        let p = self.parameters;
        if self.running.as_ref().is_none_or(|r| r.parameters != p) {
            if let Some(old) = self.running.take() {
                self.model = Some((old.parameters[2], old.sim.into_model()));
            }
            let r = self.build(p, self.inputs, self.inputs_set, self.start_time)?;
            self.inputs = r.sim.state().controls;
            self.forget_outputs();
            self.running = Some(r);
        }
        match self.running.as_mut() {
            Some(r) => Ok(r),
            None => error("the vehicle is not initialised (a defect)"),
        }
    }

    fn forget_outputs(&mut self) {
        self.readout = None;
        self.loads = None;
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
                self.parameters[parameter_index(q)] = value;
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
                if self.phase == Phase::Terminated {
                    return error(format!("{name}: the instance is terminated"));
                }
                if let Some(r) = self.running.as_mut() {
                    let mut u = r.sim.state().controls;
                    u[i] = value;
                    r.sim.set_controls(u).map_err(|e| fail(e.to_string()))?;
                    self.loads = None;
                }
                self.inputs[i] = value;
                self.inputs_set[i] = true;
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
            Causality::Parameter => return Ok(self.parameters[parameter_index(quantity)]),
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
        let value = match quantity {
            Quantity::Elevator => r.sim.state().controls[0],
            Quantity::Fer => r.sim.state().controls[1],
            Quantity::TrimAlpha => r.trim.alpha,
            Quantity::TrimElevator => r.trim.elevator,
            Quantity::TrimFer => r.trim.fer,
            Quantity::Speed => x[0],
            Quantity::Alpha => x[1],
            Quantity::PitchRate => x[2],
            Quantity::Pitch => x[3],
            Quantity::Altitude => x[4],
            Quantity::Eta(i) => x[5 + i],
            Quantity::EtaDot(i) => x[5 + n + i],
            q if q.feedthrough() => {
                let l = self.current_loads(&name)?;
                match q {
                    Quantity::ImuNormalLoad => l.normal_acceleration_g,
                    Quantity::ThrustCoefficient => l.flight.thrust_coefficient,
                    Quantity::LiftToDrag => l.flight.lift_to_drag,
                    Quantity::Thrust => l.flight.thrust,
                    Quantity::Lift => l.flight.lift,
                    _ => l.flight.drag,
                }
            }
            q => {
                if self.readout.is_none() {
                    let Some(r) = self.running.as_ref() else {
                        return error("the vehicle is not initialised (a defect)");
                    };
                    let time = r.sim.state().time;
                    let o = r
                        .sim
                        .readout()
                        .map_err(|e| fail(format!("{name} at t = {time} s: {e}")))?;
                    self.readout = Some(o);
                }
                let Some(o) = self.readout.as_ref() else {
                    return error("no readout (a defect)");
                };
                match q {
                    Quantity::Gamma => o.gamma,
                    Quantity::ImuAlpha => o.measured[1],
                    Quantity::ImuPitchRate => o.measured[2],
                    Quantity::ImuPitch => o.measured[3],
                    Quantity::Mach => o.mach,
                    Quantity::DynamicPressure => o.dynamic_pressure,
                    _ => return error(format!("{name} has no value (a defect)")),
                }
            }
        };
        Ok(value)
    }

    /// The loads at the state and the held inputs; where the model has none there (an input
    /// just set that chokes the engine, the state a step stopped at), the last ones computed,
    /// with a warning naming their time and why.
    fn current_loads(&mut self, name: &str) -> Outcome<Loads> {
        if let Some(l) = self.loads {
            return Ok(l);
        }
        let Some(r) = self.running.as_ref() else {
            return error("the vehicle is not initialised (a defect)");
        };
        let time = r.sim.state().time;
        match r.sim.loads() {
            Ok(l) => {
                self.loads = Some(l);
                self.last_loads = Some((time, l));
                Ok(l)
            }
            Err(e) => match self.last_loads {
                Some((t, l)) => {
                    self.warning = Some(format!(
                        "{name} at t = {time} s: {e}; the value given is the last computed, at \
                         t = {t} s"
                    ));
                    Ok(l)
                }
                None => error(format!("{name} at t = {time} s: {e}")),
            },
        }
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
            Phase::Terminated => return error("the instance is terminated (fmi2Terminate)"),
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
        let sub_steps = step / r.sim.step();
        if sub_steps > MAX_SUB_STEPS {
            return error(format!(
                "communication step {step} s needs {sub_steps:.0} sub-steps of {} s, more than \
                 {MAX_SUB_STEPS}: shorten it",
                r.sim.step()
            ));
        }
        self.readout = None;
        self.loads = None;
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

    /// `fmi2Terminate`: after the initialisation only.
    pub fn terminate(&mut self) -> Outcome {
        if !matches!(self.phase, Phase::Stepping | Phase::Discarded) {
            return error("fmi2Terminate is allowed only after fmi2ExitInitializationMode");
        }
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
            self.model = Some((r.parameters[2], r.sim.into_model()));
        }
        self.forget_outputs();
        self.last_loads = None;
        self.warning = None;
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
            guid: self.export.guid.clone(),
            phase: self.phase,
            parameters: self.parameters,
            start_time: self.start_time,
            last_successful_time: self.last_successful_time,
            inputs: self.inputs,
            inputs_set: self.inputs_set,
            sim: self.running.as_ref().map(|r| r.sim.state().clone()),
        }
    }

    /// `fmi2SetFMUstate`: any saved state of this FMU, in any phase; a state with other
    /// parameters re-trims for them. A state that is not one this FMU could have saved
    /// (another GUID, an inconsistent phase, inputs outside the limits) is refused and the
    /// instance left unchanged.
    pub fn restore(&mut self, s: &Saved) -> Outcome {
        if s.guid != self.export.guid {
            return error(format!(
                "the saved state is of another FMU (GUID {}, this is {})",
                s.guid, self.export.guid
            ));
        }
        let consistent = match s.phase {
            Phase::Instantiated => s.sim.is_none(),
            Phase::Initialization => true,
            Phase::Stepping | Phase::Discarded | Phase::Terminated => s.sim.is_some(),
        };
        if !consistent {
            return error(
                "the saved state is inconsistent: its phase and its vehicle state disagree",
            );
        }
        if !(s.start_time.is_finite()
            && s.last_successful_time.is_finite()
            && s.parameters.iter().all(|p| p.is_finite()))
        {
            return error("the saved state has a non-finite time or parameter");
        }
        let limits = self.control_limits();
        for (i, (&u, &set)) in s.inputs.iter().zip(&s.inputs_set).enumerate() {
            let (lo, hi) = limits[i];
            if (set || s.sim.is_some()) && !(lo..=hi).contains(&u) {
                return error(format!(
                    "the saved state's input {} = {u} is outside the limits [{lo}, {hi}]",
                    ["delta_e", "delta_T"][i]
                ));
            }
        }
        match &s.sim {
            Some(st) if st.controls != s.inputs => {
                return error(
                    "the saved state is inconsistent: its inputs and held controls differ",
                );
            }
            Some(st) => {
                let same = self
                    .running
                    .as_ref()
                    .is_some_and(|r| r.parameters == s.parameters);
                if same {
                    if let Some(r) = self.running.as_mut() {
                        r.sim
                            .restore(st.clone())
                            .map_err(|e| fail(format!("the saved state: {e}")))?;
                    }
                } else {
                    let mut r = self.build(s.parameters, s.inputs, [true; 2], s.start_time)?;
                    r.sim
                        .restore(st.clone())
                        .map_err(|e| fail(format!("the saved state: {e}")))?;
                    if let Some(old) = self.running.replace(r) {
                        self.model = Some((old.parameters[2], old.sim.into_model()));
                    }
                }
            }
            None => {
                if let Some(old) = self.running.take() {
                    self.model = Some((old.parameters[2], old.sim.into_model()));
                }
            }
        }
        self.phase = s.phase;
        self.parameters = s.parameters;
        self.start_time = s.start_time;
        self.last_successful_time = s.last_successful_time;
        self.inputs = s.inputs;
        self.inputs_set = s.inputs_set;
        self.forget_outputs();
        self.last_loads = None;
        Ok(())
    }
}

impl Saved {
    /// The state as bytes (`fmi2SerializeFMUstate`): a magic, the GUID, the phase and flags,
    /// then little-endian f64s.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = MAGIC.to_vec();
        let guid = self.guid.as_bytes();
        b.extend_from_slice(&(guid.len() as u64).to_le_bytes());
        b.extend_from_slice(guid);
        b.push(match self.phase {
            Phase::Instantiated => 0,
            Phase::Initialization => 1,
            Phase::Stepping => 2,
            Phase::Discarded => 3,
            Phase::Terminated => 4,
        });
        b.push(u8::from(self.inputs_set[0]) | (u8::from(self.inputs_set[1]) << 1));
        let mut reals = self.parameters.to_vec();
        reals.extend_from_slice(&[self.start_time, self.last_successful_time]);
        reals.extend_from_slice(&self.inputs);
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

    /// The state back from [`Saved::to_bytes`] (checked again by [`Instance::restore`]).
    ///
    /// # Errors
    /// Bytes that are not a serialised state of an ahv FMU.
    pub fn from_bytes(b: &[u8]) -> Result<Saved, String> {
        let bad = || "the bytes are not a serialised ahv FMU state".to_string();
        let rest = b.strip_prefix(MAGIC.as_slice()).ok_or_else(bad)?;
        let (len, rest) = rest.split_first_chunk::<8>().ok_or_else(bad)?;
        let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad())?;
        if len > 256 || len > rest.len() {
            return Err(bad());
        }
        let (guid, rest) = rest.split_at(len);
        let guid = String::from_utf8(guid.to_vec()).map_err(|_| bad())?;
        let [phase, flags, has_sim, rest @ ..] = rest else {
            return Err(bad());
        };
        let (count, rest) = rest.split_first_chunk::<8>().ok_or_else(bad)?;
        let count = u64::from_le_bytes(*count);
        if rest.len() % 8 != 0 || count != (rest.len() / 8) as u64 {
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
        let (fixed, rest) = reals.split_first_chunk::<8>().ok_or_else(bad)?;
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
            guid,
            phase,
            parameters: [fixed[0], fixed[1], fixed[2], fixed[3]],
            start_time: fixed[4],
            last_successful_time: fixed[5],
            inputs: [fixed[6], fixed[7]],
            inputs_set: [flags & 1 != 0, flags & 2 != 0],
            sim,
        })
    }
}

const MAGIC: [u8; 8] = *b"ahvfmu2\0";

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

    /// A state restores onto an instance that was reset, or that runs other parameters (it
    /// re-trims for the state's), and a state saved before the initialisation takes the
    /// instance back there; the outputs are the saved run's.
    #[test]
    fn states_restore_across_phases_and_parameters() {
        let mut a = stepping();
        a.do_step(0.0, 0.05).expect("step");
        let saved = a.save();
        a.do_step(0.05, 0.05).expect("step");
        let expected: Vec<f64> = (9..28).map(|r| a.get_real(r).expect("output")).collect();
        let (e, vehicle, export) = export_files(false);
        let mut b = Instance::new(&e.guid, &vehicle, &export).expect("instance");
        b.set_real(vr(Quantity::TrimMach), 7.0).expect("Mach");
        b.enter_initialization().expect("enter");
        b.exit_initialization().expect("exit");
        b.restore(&saved).expect("restore onto other parameters");
        assert_eq!(b.get_real(vr(Quantity::TrimMach)).expect("Mach"), 8.0);
        b.do_step(0.05, 0.05).expect("step");
        let got: Vec<f64> = (9..28).map(|r| b.get_real(r).expect("output")).collect();
        assert_eq!(got, expected);
        b.reset();
        b.restore(&saved).expect("restore onto a reset instance");
        assert_eq!(b.phase(), Phase::Stepping);
        let early = {
            let (e, vehicle, export) = export_files(false);
            Instance::new(&e.guid, &vehicle, &export)
                .expect("instance")
                .save()
        };
        b.restore(&early).expect("back before the initialisation");
        assert_eq!(b.phase(), Phase::Instantiated);
        assert!(b.get_real(vr(Quantity::Speed)).is_err());
    }

    /// Saved states this FMU could not have made are refused, the instance unchanged.
    #[test]
    fn hostile_states_are_refused() {
        let mut i = stepping();
        let good = i.save();
        let before = i.save();
        let mut bad = good.clone();
        bad.inputs[1] = f64::NAN;
        let mut bad2 = good.clone();
        bad2.phase = Phase::Instantiated;
        let mut bad3 = good.clone();
        bad3.guid = "{other}".to_string();
        let mut bad4 = good.clone();
        bad4.inputs[0] += 0.01;
        for (b, why) in [
            (bad, "outside the limits"),
            (bad2, "inconsistent"),
            (bad3, "another FMU"),
            (bad4, "differ"),
        ] {
            let bytes = b.to_bytes();
            let back = Saved::from_bytes(&bytes).expect("well-formed bytes");
            let m = i.restore(&back).expect_err("refused").message;
            assert!(m.contains(why), "{m}");
            assert_eq!(i.save(), before);
        }
    }

    /// An input that chokes the engine leaves the state's outputs as they are and the
    /// loads at their last value with a warning; the next step is discarded at once.
    #[test]
    fn outputs_survive_an_input_the_engine_cannot_take() {
        let mut i = stepping();
        let ct = i.get_real(vr(Quantity::ThrustCoefficient)).expect("C_T");
        assert!(i.take_warning().is_none());
        i.set_real(vr(Quantity::Fer), 1.0)
            .expect("within the limits");
        let mach = i.get_real(vr(Quantity::Mach)).expect("Mach from the state");
        assert!((mach - 8.0).abs() < 1e-9);
        assert!(i.take_warning().is_none());
        assert_eq!(
            i.get_real(vr(Quantity::ThrustCoefficient))
                .expect("last C_T"),
            ct
        );
        let w = i.take_warning().expect("a warning");
        assert!(w.contains("CT at t = 0") && w.contains("choking"), "{w}");
        let f = i.do_step(0.0, 0.01).expect_err("discarded");
        assert_eq!(f.status, Status::Discard);
        assert_eq!(i.last_successful_time(), 0.0);
    }

    /// Terminate only after the initialisation; a step's work is capped before it starts.
    #[test]
    fn terminate_and_step_bounds() {
        let (e, vehicle, export) = export_files(false);
        let mut i = Instance::new(&e.guid, &vehicle, &export).expect("instance");
        assert!(i.terminate().is_err());
        let mut i = stepping();
        let m = i.do_step(0.0, 1e4).expect_err("too long").message;
        assert!(m.contains("sub-steps"), "{m}");
        i.terminate().expect("terminate");
        assert!(
            i.do_step(0.0, 0.01)
                .expect_err("terminated")
                .message
                .contains("terminated")
        );
        assert!(i.get_real(vr(Quantity::Speed)).is_ok());
    }
}
