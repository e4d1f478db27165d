//! A time response of the vehicle: from a level-flight state or the trim, with an elevator
//! doublet and a bending disturbance, RK4 or Dormand–Prince, on a fixed output grid. Fixed-step
//! RK4 runs on the [`Simulator`] stepper, controls held over each step.

use serde::Serialize;

use crate::atmosphere::us76;
use crate::description::Description;
use crate::dynamics::{Method, Trajectory, simulate};
use crate::error::{Limit, Result, check};
use crate::model::{FrozenRigid, Model};
use crate::study::simulator::Simulator;
use crate::study::{AnyModel, Physics};
use crate::trim::trim;

/// Most output samples one simulation may hold.
pub use crate::dynamics::MAX_SAMPLES;

/// A simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationRequest {
    /// Initial Mach number.
    pub mach: f64,
    /// Initial altitude (m).
    pub altitude: f64,
    /// Initial α (rad), level flight (θ = α); replaced by the trim with `from_trim`.
    pub alpha: f64,
    /// Start from the trimmed level cruise (α, δe, δT, η); the doublet and η₀ are added.
    pub from_trim: bool,
    /// Elevator δe (rad).
    pub elevator: f64,
    /// Fuel equivalence ratio δT.
    pub fer: f64,
    /// Duration (s).
    pub duration: f64,
    /// Output (and RK4) step (s).
    pub dt: f64,
    /// Dormand–Prince 5(4) (rtol = atol = 1e-8) instead of RK4.
    pub adaptive: bool,
    /// Elevator doublet `(amplitude rad, width s)` from t = 1 s: +A for the width, then −A.
    pub doublet: Option<(f64, f64)>,
    /// Initial first-mode displacement η₁ (added to the trim's).
    pub eta0: f64,
    /// Freeze the rigid-body states: the bending response alone (the paper's Fig. 7).
    pub structure_only: bool,
    /// The model.
    pub physics: Physics,
}

/// One output sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time (s).
    pub time_s: f64,
    /// Speed (m/s).
    #[serde(rename = "V_m_s")]
    pub speed: f64,
    /// α (rad).
    #[serde(rename = "alpha_deg", serialize_with = "crate::study::deg")]
    pub alpha: f64,
    /// Pitch rate (rad/s).
    #[serde(rename = "Q_deg_s", serialize_with = "crate::study::deg")]
    pub q: f64,
    /// Pitch angle (rad).
    #[serde(rename = "theta_deg", serialize_with = "crate::study::deg")]
    pub theta: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Modal displacements.
    pub eta: Vec<f64>,
    /// Modal rates (1/s).
    pub eta_dot: Vec<f64>,
    /// Elevator (rad).
    #[serde(rename = "elevator_deg", serialize_with = "crate::study::deg")]
    pub elevator: f64,
    /// Thrust coefficient.
    #[serde(rename = "CT")]
    pub ct: f64,
}

/// A simulated response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulation {
    /// Samples on the output grid.
    pub samples: Vec<Sample>,
    /// Derivative evaluations spent.
    pub evaluations: usize,
    /// What ran.
    pub physics: Physics,
}

impl SimulationRequest {
    /// Integrates the response.
    ///
    /// # Errors
    /// A duration, step or sample count out of range; an invalid model; a trim that is not
    /// found; a state leaving the model's validity (with its time).
    pub fn run(&self, d: &Description) -> Result<Simulation> {
        check("duration (s)", self.duration, Limit::Above(0.0))?;
        check("output step (s)", self.dt, Limit::Above(0.0))?;
        check(
            "simulation output samples",
            self.duration / self.dt,
            Limit::AtMost(MAX_SAMPLES),
        )?;
        let m = AnyModel::new(d, &self.physics)?;
        let air = us76(self.altitude)?;
        let mut x0 = vec![0.0; m.states()];
        x0[0] = self.mach * air.speed_of_sound;
        x0[1] = self.alpha;
        x0[3] = self.alpha;
        x0[4] = self.altitude;
        let (mut de0, mut fer) = (self.elevator, self.fer);
        if self.from_trim {
            let t = trim(&m, self.mach, self.altitude)?;
            x0.clone_from(&t.state);
            de0 = t.elevator;
            fer = t.fer;
        }
        x0[5] += self.eta0;
        let doublet = self.doublet;
        let elevator = move |t: f64| match doublet {
            Some((amp, w)) if (1.0..1.0 + w).contains(&t) => de0 + amp,
            Some((amp, w)) if (1.0 + w..1.0 + 2.0 * w).contains(&t) => de0 - amp,
            _ => de0,
        };
        let traj = if self.adaptive || self.structure_only {
            let method = if self.adaptive {
                Method::DormandPrince {
                    rtol: 1e-8,
                    atol: 1e-8,
                }
            } else {
                Method::Rk4 { step: self.dt }
            };
            let controls = |t: f64| [elevator(t), fer];
            if self.structure_only {
                simulate(
                    &FrozenRigid(&m),
                    &x0,
                    controls,
                    self.duration,
                    self.dt,
                    method,
                )?
            } else {
                simulate(&m, &x0, controls, self.duration, self.dt, method)?
            }
        } else {
            // The stepper a co-simulation host drives (the FMU): each step's controls held,
            // sampled at its midpoint so that a switch on the grid falls on a step boundary.
            let station = m.station(d.sensors.imu_x);
            let mut sim = Simulator::new(&m, station, x0, [elevator(0.0), fer], self.dt)?;
            let steps = (self.duration / self.dt + 1e-9).floor() as usize;
            let mut traj = Trajectory {
                time: vec![0.0],
                states: vec![sim.state().x.clone()],
                evaluations: 0,
            };
            for k in 0..steps {
                let t = k as f64 * self.dt;
                sim.set_controls([elevator(t + 0.5 * self.dt), fer])?;
                sim.advance(self.dt)?;
                traj.time.push((k + 1) as f64 * self.dt);
                traj.states.push(sim.state().x.clone());
            }
            traj.evaluations = 4 * steps;
            traj
        };
        let n = m.modes();
        let samples = traj
            .time
            .iter()
            .zip(&traj.states)
            .map(|(&t, x)| {
                Ok(Sample {
                    time_s: t,
                    speed: x[0],
                    alpha: x[1],
                    q: x[2],
                    theta: x[3],
                    altitude_m: x[4],
                    eta: x[5..5 + n].to_vec(),
                    eta_dot: x[5 + n..5 + 2 * n].to_vec(),
                    elevator: elevator(t),
                    ct: m.outputs(x, &[elevator(t), fer])?.thrust_coefficient,
                })
            })
            .collect::<Result<Vec<Sample>>>()?;
        Ok(Simulation {
            samples,
            evaluations: traj.evaluations,
            physics: self.physics.clone(),
        })
    }
}

impl Simulation {
    /// The samples as CSV: `time_s,V_m_s,alpha_deg,Q_deg_s,theta_deg,altitude_m,
    /// elevator_deg,CT,eta1…,eta_dot1…`.
    pub fn to_csv(&self) -> String {
        let n = self.samples.first().map_or(0, |s| s.eta.len());
        let mut text =
            String::from("time_s,V_m_s,alpha_deg,Q_deg_s,theta_deg,altitude_m,elevator_deg,CT");
        for i in 1..=n {
            text += &format!(",eta{i}");
        }
        for i in 1..=n {
            text += &format!(",eta_dot{i}");
        }
        text.push('\n');
        for r in &self.samples {
            let mut line = [
                r.time_s,
                r.speed,
                r.alpha.to_degrees(),
                r.q.to_degrees(),
                r.theta.to_degrees(),
                r.altitude_m,
                r.elevator.to_degrees(),
                r.ct,
            ]
            .map(|v| v.to_string())
            .join(",");
            for v in r.eta.iter().chain(&r.eta_dot) {
                line += &format!(",{v}");
            }
            text += &line;
            text.push('\n');
        }
        text
    }
}
