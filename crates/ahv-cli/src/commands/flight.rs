//! The model a flight command runs on: the full coupled physics or a fitted model
//! (`--model fit.json|paper`), behind one [`Model`].

use ahv::description::Description;
use ahv::fit::FittedModel;
use ahv::model::Model;
use ahv::trim::TrimSettings;
use ahv::vehicle::{Options, Vehicle};
use ahv::{Result, Scalar};
use clap::Args;

use crate::commands::fit::{PaperChoice, load_model};

/// `--model` flags shared by the flight commands.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Run on a fitted model instead of the full physics: an `ahv fit` output, or "paper"
    /// for the paper's published polynomials
    #[arg(long, value_name = "FILE.json|paper")]
    pub model: Option<String>,
    /// Input normalisation of `--model paper` (the paper does not state it; docs/fit.md)
    #[arg(long, value_enum, default_value = "a")]
    pub paper_normalisation: PaperChoice,
}

/// The full physics or a fitted model.
#[derive(Debug, Clone)]
pub enum Flight {
    /// The coupled vehicle.
    Full(Box<Vehicle>),
    /// Polynomial coefficients (one mode).
    Fit(Box<FittedModel>),
}

impl Flight {
    /// The model of `m` for vehicle `d` with `options` (which a fitted model ignores but
    /// for its one mode).
    pub fn new(m: &ModelArgs, d: &Description, options: Options) -> anyhow::Result<Flight> {
        match &m.model {
            None => Ok(Flight::Full(Box::new(Vehicle::new(d, options)?))),
            Some(spec) => {
                if options.modes != 1 {
                    return Err(crate::bad_input(anyhow::anyhow!(
                        "a fitted model has exactly one bending mode (--modes {} given)",
                        options.modes
                    )));
                }
                let mut f = load_model(spec, m.paper_normalisation, d)?;
                f.gravity = options.gravity;
                Ok(Flight::Fit(Box::new(f)))
            }
        }
    }

    /// Scales every modal frequency so that the first is `omega` (rad/s): the paper's
    /// low-frequency structure case (Table 5, first mode at 2 Hz).
    pub fn scale_first_mode(&mut self, omega: f64) {
        match self {
            Flight::Full(v) => {
                let k = omega / v.omega[0];
                v.omega.iter_mut().for_each(|w| *w *= k);
            }
            Flight::Fit(f) => f.vehicle.omega_rad_s = omega,
        }
    }

    /// Lifts the engine's operating limits (q, ṁ) of the full physics; a fitted model has
    /// none.
    pub fn lift_engine_limits(&mut self) {
        if let Flight::Full(v) = self {
            v.engine = v.engine.without_operating_limits();
        }
    }

    /// Modal frequencies (rad/s).
    pub fn omega(&self) -> Vec<f64> {
        match self {
            Flight::Full(v) => v.omega.clone(),
            Flight::Fit(f) => vec![f.vehicle.omega_rad_s],
        }
    }

    /// The vehicle's trim bounds, narrowed to a fitted model's box.
    pub fn trim_settings(&self, d: &Description) -> TrimSettings {
        let s = TrimSettings::for_vehicle(d);
        match self {
            Flight::Full(_) => s,
            Flight::Fit(f) => f.trim_settings(s),
        }
    }

    /// Thrust coefficient at state `x` and controls `u` (the engine alone on the full
    /// physics).
    pub fn ct(&self, x: &[f64], u: &[f64; 2]) -> Result<f64> {
        match self {
            Flight::Full(v) => Ok(v.engine_at(&v.engine, x, u[1])?.ct),
            Flight::Fit(f) => Ok(f.state_coefficients(x, u)?.0[3]),
        }
    }

    /// Lift-to-drag ratio at state `x` and controls `u`.
    pub fn lift_to_drag(&self, x: &[f64], u: &[f64; 2]) -> Result<f64> {
        match self {
            Flight::Full(v) => {
                let f = v.forces(x, u)?;
                Ok(f.lift / f.drag)
            }
            Flight::Fit(f) => {
                let (c, _) = f.state_coefficients(x, u)?;
                Ok(c[0] / c[1])
            }
        }
    }
}

impl Model for Flight {
    fn modes(&self) -> usize {
        match self {
            Flight::Full(v) => v.modes(),
            Flight::Fit(f) => f.modes(),
        }
    }

    fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
        match self {
            Flight::Full(v) => v.derivatives(x, u),
            Flight::Fit(f) => f.derivatives(x, u),
        }
    }

    fn derivatives_f64(&self, x: &[f64], u: &[f64; 2]) -> Result<Vec<f64>> {
        match self {
            Flight::Full(v) => v.derivatives_f64(x, u),
            Flight::Fit(f) => f.derivatives_f64(x, u),
        }
    }
}
