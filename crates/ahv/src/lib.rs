//! # ahv — control-oriented multi-field model of an air-breathing hypersonic vehicle
//!
//! The library holds the physics and the analyses; it prints nothing and knows nothing of
//! the command line. Data flows one way, from the fields (atmosphere, gas dynamics,
//! geometry, structure) through the methods (aerodynamics, heating, propulsion) to the
//! coupled vehicle model and the analyses built on it.
//!
//! Units are SI and angles radians everywhere inside. Every physics function is generic
//! over [`Scalar`], so the same code gives values (`f64`) and exact derivatives (dual
//! numbers from `num-dual`).
//!
//! ```
//! use ahv::{atmosphere, gas::{Gas, ShockBranch}};
//! let air = atmosphere::us76(25_000.0)?;
//! let mach = 8.0;
//! let ramp = Gas::AIR.oblique_shock(mach, 3f64.to_radians(), ShockBranch::Weak)?;
//! let p1 = air.pressure * ramp.pressure_ratio;
//! assert!(p1 > air.pressure);
//! # Ok::<(), ahv::Error>(())
//! ```

pub mod aero;
pub mod atmosphere;
pub mod control;
pub mod database;
pub mod description;
pub mod dynamics;
pub mod error;
pub mod fit;
pub mod gas;
pub mod geometry;
pub mod io;
pub mod linalg;
pub mod linear;
pub mod mass;
pub mod model;
pub mod parameters;
pub mod propulsion;
pub mod scalar;
mod solve;
pub mod structure;
pub mod study;
pub mod thermal;
pub mod trim;
pub mod vehicle;
pub mod winged_cone;

pub use error::{Error, Limit, Result};

/// What a study needs in one import: `use ahv::prelude::*;`.
pub mod prelude {
    pub use crate::description::Description;
    pub use crate::error::{Error, Result};
    pub use crate::model::{FlightOutputs, Model, TrimSettings};
    pub use crate::study::aero::{AeroBody, AeroSweepRequest};
    pub use crate::study::aeroelastic::{DivergenceRequest, ResponseRequest};
    pub use crate::study::database::{DatabaseRequest, FitRequest, GridChoice};
    pub use crate::study::engine::EngineRequest;
    pub use crate::study::linear::{LinearRequest, PoleZeroRequest, Swept};
    pub use crate::study::open_loop::OpenLoopRequest;
    pub use crate::study::simulate::SimulationRequest;
    pub use crate::study::structure::ModesRequest;
    pub use crate::study::trim::{TrimMapRequest, TrimRequest};
    pub use crate::study::{AnyModel, Physics, Progress};
    pub use crate::trim::trim;
    pub use crate::vehicle::{Options, Vehicle};
}
pub use scalar::Scalar;
