//! What an exported FMU is: the vehicle, the model's structural choices (bending modes, skin
//! friction) and the parameters' start values, written to `resources/fmu.toml` beside the
//! vehicle's TOML and read back by the binary at `fmi2Instantiate`.

use ahv::description::Description;
use ahv::study::Physics;
use ahv::vehicle::Options;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The export settings ([module docs](self)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Export {
    /// The model description's GUID; the binary refuses an instance asked for another one.
    pub guid: String,
    /// Bending modes (1–4): fixes the number of η outputs.
    pub modes: usize,
    /// Skin friction and the viscous drag it brings.
    pub viscous: bool,
    /// Start value of the trim Mach number.
    pub mach: f64,
    /// Start value of the trim altitude (m).
    pub altitude_m: f64,
    /// Start value of the structural temperature (K).
    #[serde(rename = "structure_temperature_K")]
    pub structure_temperature: f64,
    /// Start value of the integrator step (s).
    pub step_s: f64,
}

impl Export {
    /// Settings for vehicle `d` with the GUID derived from everything that defines the
    /// unit: the vehicle's fingerprint, the settings and the crate version.
    pub fn new(
        d: &Description,
        modes: usize,
        viscous: bool,
        mach: f64,
        altitude_m: f64,
        structure_temperature: f64,
        step_s: f64,
    ) -> Export {
        let mut e = Export {
            guid: String::new(),
            modes,
            viscous,
            mach,
            altitude_m,
            structure_temperature,
            step_s,
        };
        let identity = format!(
            "{} {} ahv-fmu {}",
            d.fingerprint(),
            toml::to_string(&e).unwrap_or_default(),
            env!("CARGO_PKG_VERSION")
        );
        let h = Sha256::digest(identity.as_bytes());
        let hex: String = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
        e.guid = format!(
            "{{{}-{}-{}-{}-{}}}",
            &hex[0..8],
            &hex[8..12],
            &hex[12..16],
            &hex[16..20],
            &hex[20..32]
        );
        e
    }

    /// The physics at structural temperature `kelvin`: full coupled model, engine limits
    /// on (an unstart or a choke ends a step), flat earth.
    pub fn physics(&self, kelvin: f64) -> Physics {
        Physics::full(
            Options::default()
                .with_modes(self.modes)
                .with_viscous(self.viscous)
                .with_structure_temperature(kelvin),
        )
    }
}
