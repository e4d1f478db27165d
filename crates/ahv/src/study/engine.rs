//! The scramjet alone: stations, thrust and status at one condition, and the paper's Fig. 6
//! map of C_T against α for several fuel equivalence ratios.

use serde::Serialize;

use crate::atmosphere::us76;
use crate::description::Description;
use crate::error::Result;
use crate::geometry::Geometry;
use crate::propulsion::{Engine, EngineStatus, StationState};
use crate::structure::Beam;
use crate::study::command;

/// The engine at one condition.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineRequest {
    /// Freestream Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// α (rad).
    pub alpha: f64,
    /// δT.
    pub fer: f64,
    /// First-mode displacement η (the nose slope turns the forebody flow, eq. 36).
    pub eta: f64,
}

/// One engine evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnginePoint {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// α (rad).
    #[serde(rename = "alpha_deg", serialize_with = "crate::study::deg")]
    pub alpha: f64,
    /// δT.
    pub fer: f64,
    /// η.
    pub eta: f64,
    /// Operating status.
    pub status: EngineStatus,
    /// Thrust (N).
    #[serde(rename = "thrust_N")]
    pub thrust: f64,
    /// Thrust coefficient.
    #[serde(rename = "CT")]
    pub ct: f64,
    /// Pitching moment coefficient of the engine forces.
    #[serde(rename = "Cm")]
    pub cm: f64,
    /// Air mass flow (kg/s).
    pub mass_flow_kg_s: f64,
    /// Fuel mass flow (kg/s).
    pub fuel_flow_kg_s: f64,
    /// Specific impulse (s).
    pub specific_impulse_s: f64,
    /// Stations 0, 1, 3, 4, 9, 10.
    pub stations: Vec<StationState<f64>>,
}

/// One line of Fig. 6: C_T against α at one δT, where the engine runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustLine {
    /// δT.
    pub fer: f64,
    /// `(α rad, C_T)`; a condition where the engine cannot run (choking, unstart) is left
    /// out.
    pub points: Vec<(f64, f64)>,
}

/// Fig. 6's δT values.
pub const FIG6_FER: [f64; 5] = [0.2, 0.4, 0.6, 0.8, 1.0];

struct Setup {
    engine: Engine,
    pressure: f64,
    temperature: f64,
    turn: f64,
}

impl EngineRequest {
    fn setup(&self, d: &Description) -> Result<Setup> {
        let g = Geometry::new(d)?;
        let beam = Beam::new(d, 1)?;
        let air = us76(self.altitude)?;
        Ok(Setup {
            engine: Engine::new(&g, d),
            pressure: air.pressure,
            temperature: air.temperature,
            turn: beam.section_rotation(0.0, &[self.eta]),
        })
    }

    /// The engine at the request's condition.
    ///
    /// # Errors
    /// An invalid vehicle or condition; an engine that cannot run there.
    pub fn run(&self, d: &Description) -> Result<EnginePoint> {
        let s = self.setup(d)?;
        let r = s.engine.evaluate(
            self.mach,
            s.pressure,
            s.temperature,
            self.alpha,
            self.fer,
            s.turn,
        )?;
        Ok(EnginePoint {
            mach: self.mach,
            altitude_m: self.altitude,
            alpha: self.alpha,
            fer: self.fer,
            eta: self.eta,
            status: r.status,
            thrust: r.thrust,
            ct: r.ct,
            cm: r.cm,
            mass_flow_kg_s: r.mass_flow,
            fuel_flow_kg_s: r.fuel_flow,
            specific_impulse_s: r.specific_impulse,
            stations: r.stations.to_vec(),
        })
    }

    /// Fig. 6 at the request's Mach, altitude and η: C_T for α 0–10° by 0.5° at each of
    /// [`FIG6_FER`].
    ///
    /// # Errors
    /// An invalid vehicle or altitude.
    pub fn thrust_map(&self, d: &Description) -> Result<Vec<ThrustLine>> {
        let s = self.setup(d)?;
        Ok(FIG6_FER
            .iter()
            .map(|&fer| ThrustLine {
                fer,
                points: (0..=20)
                    .filter_map(|k| {
                        let a = (0.5 * k as f64).to_radians();
                        let r =
                            s.engine
                                .evaluate(self.mach, s.pressure, s.temperature, a, fer, s.turn);
                        r.ok().map(|r| (a, r.ct))
                    })
                    .collect(),
            })
            .collect())
    }

    /// The equivalent `ahv engine` command with `extra` flags appended.
    pub fn command_line(&self, vehicle: Option<&str>, extra: &[&str]) -> String {
        let mut w = vec![
            "engine".into(),
            "--mach".into(),
            self.mach.to_string(),
            "--alpha".into(),
            self.alpha.to_degrees().to_string(),
            "--fer".into(),
            self.fer.to_string(),
        ];
        if self.altitude != 25_000.0 {
            w.extend(["--altitude".into(), self.altitude.to_string()]);
        }
        if self.eta != 0.0 {
            w.extend(["--eta".into(), self.eta.to_string()]);
        }
        w.extend(extra.iter().map(|s| s.to_string()));
        command(w, vehicle)
    }
}
