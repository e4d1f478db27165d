//! The fuselage's free–free bending modes at a structural temperature (the paper's Fig. 4).

use serde::Serialize;

use crate::description::Description;
use crate::error::Result;
use crate::structure::{Beam, youngs_modulus};
use crate::study::command;

/// The modes at one temperature.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesRequest {
    /// Structural temperature (K).
    pub temperature: f64,
    /// Number of modes.
    pub modes: usize,
}

/// One mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeRow {
    /// Mode number, from 1.
    pub mode: usize,
    /// Eigenvalue λ_i of the free–free beam.
    pub lambda: f64,
    /// The paper's β_i (eq. 28): the uniform beam only.
    pub beta: Option<f64>,
    /// ω_i (rad/s).
    pub omega_rad_s: f64,
    /// f_i (Hz).
    #[serde(rename = "frequency_Hz")]
    pub frequency_hz: f64,
    /// Mode shape `(x m, φ)` at 201 stations, scaled so that a uniform beam's φ(0) = 2.
    #[serde(skip)]
    pub shape: Vec<(f64, f64)>,
}

/// The modes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Modes {
    /// Structural temperature (K).
    #[serde(rename = "temperature_K")]
    pub temperature: f64,
    /// E(T) (Pa), paper eq. 30.
    #[serde(rename = "youngs_modulus_Pa")]
    pub youngs_modulus: f64,
    /// Beam length (m).
    pub length_m: f64,
    /// Mean mass per length (kg/m).
    pub mass_per_length_kg_m: f64,
    /// Structural damping ratio.
    pub damping: f64,
    /// The modes, by frequency.
    pub modes: Vec<ModeRow>,
}

impl ModesRequest {
    /// The modes and their frequencies.
    ///
    /// # Errors
    /// An invalid vehicle, mode count or temperature.
    pub fn run(&self, d: &Description) -> Result<Modes> {
        let beam = Beam::new(d, self.modes)?;
        let omega = beam.frequencies(self.temperature)?;
        let scale = (beam.mass_per_length * beam.length).sqrt();
        Ok(Modes {
            temperature: self.temperature,
            youngs_modulus: youngs_modulus(self.temperature)?,
            length_m: beam.length,
            mass_per_length_kg_m: beam.mass_per_length,
            damping: beam.damping,
            modes: beam
                .modes
                .iter()
                .zip(&omega)
                .enumerate()
                .map(|(i, (m, &w))| ModeRow {
                    mode: i + 1,
                    lambda: m.lambda,
                    beta: m.beta,
                    omega_rad_s: w,
                    frequency_hz: w / std::f64::consts::TAU,
                    shape: (0..=200)
                        .map(|k| {
                            let x = beam.length * k as f64 / 200.0;
                            (x, m.value(x) * scale)
                        })
                        .collect(),
                })
                .collect(),
        })
    }

    /// The equivalent `ahv structure` command with `extra` flags appended.
    pub fn command_line(&self, vehicle: Option<&str>, extra: &[&str]) -> String {
        let mut w = vec!["structure".into(), "--modes".into(), self.modes.to_string()];
        if self.temperature != 310.15 {
            w.extend(["--temperature".into(), self.temperature.to_string()]);
        }
        w.extend(extra.iter().map(|s| s.to_string()));
        command(w, vehicle)
    }
}
