//! Level-cruise trim at one condition, and over a Mach × altitude map with its
//! scramjet-powered envelope (the paper's Figs. 10–14).

use rayon::prelude::*;
use serde::Serialize;

use crate::description::Description;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::study::{AnyModel, Physics, check_count, command, sweep_text};
use crate::trim::{Trim, trim};

/// Trim at one Mach number and altitude.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimRequest {
    /// Mach number.
    pub mach: f64,
    /// Geometric altitude (m).
    pub altitude: f64,
    /// The model.
    pub physics: Physics,
}

/// A trim and what it flies like.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimResult {
    /// The trimmed condition.
    #[serde(flatten)]
    pub trim: Trim,
    /// L/D at the trim.
    pub lift_to_drag: f64,
    /// What ran.
    pub physics: Physics,
}

impl TrimRequest {
    /// Trims the model of `d`.
    ///
    /// # Errors
    /// An invalid model or condition; [`Error::TrimNotFound`] where it does not trim.
    pub fn run(&self, d: &Description) -> Result<TrimResult> {
        let m = AnyModel::new(d, &self.physics)?;
        trim_on(&m, self.mach, self.altitude, &self.physics)
    }

    /// The equivalent `ahv` command.
    pub fn command_line(&self, vehicle: Option<&str>) -> String {
        let mut w = vec![
            "trim".into(),
            "--mach".into(),
            self.mach.to_string(),
            "--altitude".into(),
            self.altitude.to_string(),
        ];
        w.extend(self.physics.flags());
        command(w, vehicle)
    }
}

fn trim_on(m: &AnyModel, mach: f64, altitude: f64, physics: &Physics) -> Result<TrimResult> {
    let t = trim(m, mach, altitude)?;
    let lift_to_drag = m.outputs(&t.state, &[t.elevator, t.fer])?.lift_to_drag;
    Ok(TrimResult {
        trim: t,
        lift_to_drag,
        physics: physics.clone(),
    })
}

/// Trims over every (altitude, Mach) pair, altitude slowest.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimMapRequest {
    /// Mach numbers.
    pub machs: Vec<f64>,
    /// Altitudes (m).
    pub altitudes: Vec<f64>,
    /// The model.
    pub physics: Physics,
}

/// One cell of a trim map: the trim, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapCell {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    #[serde(rename = "altitude_m")]
    pub altitude: f64,
    /// Whether it trims.
    pub trimmed: bool,
    /// α (rad).
    #[serde(rename = "alpha_deg", serialize_with = "crate::study::deg_opt")]
    pub alpha: Option<f64>,
    /// δe (rad).
    #[serde(rename = "elevator_deg", serialize_with = "crate::study::deg_opt")]
    pub elevator: Option<f64>,
    /// δT.
    pub fer: Option<f64>,
    /// L/D.
    pub lift_to_drag: Option<f64>,
    /// Why it does not trim (the binding limit, the engine's state).
    pub reason: Option<String>,
}

/// A trim map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimMap {
    /// The Mach numbers.
    pub machs: Vec<f64>,
    /// The altitudes (m).
    #[serde(rename = "altitudes_m")]
    pub altitudes: Vec<f64>,
    /// Cells, altitude slowest, Mach fastest.
    pub cells: Vec<MapCell>,
    /// What ran.
    pub physics: Physics,
}

/// The envelope at one Mach number: the lowest and highest trimmed altitude (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnvelopeEdge {
    /// Mach number.
    pub mach: f64,
    /// Lowest trimmed altitude (m).
    #[serde(rename = "lower_m")]
    pub lower: f64,
    /// Highest trimmed altitude (m).
    #[serde(rename = "upper_m")]
    pub upper: f64,
}

impl TrimMapRequest {
    /// Runs every trim in parallel, cells in a fixed order.
    ///
    /// # Errors
    /// An empty or oversized map, an invalid model; a cell that does not trim is a cell
    /// with a reason, not an error.
    pub fn run(&self, d: &Description) -> Result<TrimMap> {
        check_count("trim-map cells", self.machs.len() * self.altitudes.len())?;
        let m = AnyModel::new(d, &self.physics)?;
        let grid: Vec<(f64, f64)> = self
            .altitudes
            .iter()
            .flat_map(|&h| self.machs.iter().map(move |&mach| (h, mach)))
            .collect();
        let cells = grid
            .par_iter()
            .map(|&(h, mach)| cell(trim_on(&m, mach, h, &self.physics), mach, h))
            .collect();
        Ok(TrimMap {
            machs: self.machs.clone(),
            altitudes: self.altitudes.clone(),
            cells,
            physics: self.physics.clone(),
        })
    }

    /// The equivalent `ahv trim-map` command writing to `out`.
    pub fn command_line(&self, vehicle: Option<&str>, out: &str) -> String {
        let mut w = vec![
            "trim-map".into(),
            "--mach".into(),
            sweep_text(&self.machs),
            "--altitude".into(),
            sweep_text(&self.altitudes),
        ];
        w.extend(self.physics.flags());
        w.extend(["--out".into(), out.into()]);
        command(w, vehicle)
    }
}

fn cell(r: Result<TrimResult, Error>, mach: f64, altitude: f64) -> MapCell {
    match r {
        Ok(t) => MapCell {
            mach,
            altitude,
            trimmed: true,
            alpha: Some(t.trim.alpha),
            elevator: Some(t.trim.elevator),
            fer: Some(t.trim.fer),
            lift_to_drag: Some(t.lift_to_drag),
            reason: None,
        },
        Err(e) => MapCell {
            mach,
            altitude,
            trimmed: false,
            alpha: None,
            elevator: None,
            fer: None,
            lift_to_drag: None,
            reason: Some(e.to_string()),
        },
    }
}

impl TrimMap {
    /// The scramjet-powered envelope (Fig. 10): at each Mach with a trim, the lowest and
    /// highest altitude that trims.
    pub fn envelope(&self) -> Vec<EnvelopeEdge> {
        self.machs
            .iter()
            .filter_map(|&mach| {
                let hs = self
                    .cells
                    .iter()
                    .filter(|c| c.mach == mach && c.trimmed)
                    .map(|c| c.altitude);
                let lower = hs.clone().reduce(f64::min)?;
                let upper = hs.reduce(f64::max)?;
                Some(EnvelopeEdge { mach, lower, upper })
            })
            .collect()
    }

    /// How many cells trim.
    pub fn trimmed(&self) -> usize {
        self.cells.iter().filter(|c| c.trimmed).count()
    }

    /// The map as CSV: `mach,altitude_m,trimmed,alpha_deg,elevator_deg,fer,lift_to_drag,reason`.
    pub fn to_csv(&self) -> String {
        let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        let mut text = String::from(
            "mach,altitude_m,trimmed,alpha_deg,elevator_deg,fer,lift_to_drag,reason\n",
        );
        for c in &self.cells {
            let reason = c.reason.as_deref().unwrap_or("").replace('"', "'");
            text += &format!(
                "{},{},{},{},{},{},{},\"{}\"\n",
                c.mach,
                c.altitude,
                c.trimmed,
                opt(c.alpha.map(f64::to_degrees)),
                opt(c.elevator.map(f64::to_degrees)),
                opt(c.fer),
                opt(c.lift_to_drag),
                reason
            );
        }
        text
    }
}
