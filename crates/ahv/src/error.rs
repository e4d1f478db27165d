//! Typed errors: every failure names the quantity, its value and the limit it broke.

use std::fmt;

/// The bound a quantity must respect, as shown in error messages.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Limit {
    /// `value ≥ min`.
    AtLeast(f64),
    /// `value > min`.
    Above(f64),
    /// `value ≤ max`.
    AtMost(f64),
    /// `value < max`.
    Below(f64),
    /// `min ≤ value ≤ max`.
    Within(f64, f64),
    /// A finite number.
    Finite,
}

impl Limit {
    /// Whether `value` respects this limit (NaN never does).
    pub fn admits(self, value: f64) -> bool {
        match self {
            Limit::AtLeast(min) => value >= min,
            Limit::Above(min) => value > min,
            Limit::AtMost(max) => value <= max,
            Limit::Below(max) => value < max,
            Limit::Within(min, max) => (min..=max).contains(&value),
            Limit::Finite => value.is_finite(),
        }
    }

    /// The same bound in another unit: `f` applied to its numbers (`f` increasing, e.g.
    /// radians to degrees for a face that speaks degrees).
    pub fn map(self, f: impl Fn(f64) -> f64) -> Limit {
        match self {
            Limit::AtLeast(min) => Limit::AtLeast(f(min)),
            Limit::Above(min) => Limit::Above(f(min)),
            Limit::AtMost(max) => Limit::AtMost(f(max)),
            Limit::Below(max) => Limit::Below(f(max)),
            Limit::Within(min, max) => Limit::Within(f(min), f(max)),
            Limit::Finite => Limit::Finite,
        }
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::AtLeast(min) => write!(f, "≥ {}", readable(*min)),
            Limit::Above(min) => write!(f, "> {}", readable(*min)),
            Limit::AtMost(max) => write!(f, "≤ {}", readable(*max)),
            Limit::Below(max) => write!(f, "< {}", readable(*max)),
            Limit::Within(min, max) => write!(f, "in [{}, {}]", readable(*min), readable(*max)),
            Limit::Finite => write!(f, "finite"),
        }
    }
}

/// `v` as a person reads it: plain for ordinary magnitudes (`0.5`, `25000`), scientific
/// outside them (`1e300`, `2.5e-9`), never three hundred digits; the shortest text that
/// reads back as the same `f64` either way.
pub fn readable(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `v` to four decimals where that reads well, else as [`readable`].
fn fixed4(v: f64) -> String {
    if v.is_finite() && v.abs() < 1e9 {
        format!("{v:.4}")
    } else {
        readable(v)
    }
}

/// Everything that can go wrong in the library.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input lies outside the range where the method is valid.
    #[error("{quantity} = {} is outside the valid range: must be {limit}", readable(*value))]
    OutOfRange {
        /// What the number is, with its unit, e.g. `"geometric altitude (m)"`.
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// The bound it broke.
        limit: Limit,
    },
    /// The flow deflection exceeds the maximum an attached oblique shock (or conical shock)
    /// can turn at this Mach number.
    #[error(
        "detached shock: deflection {}° exceeds the maximum {max_deflection_deg:.4}° for an \
         attached {geometry} shock at Mach {}",
        fixed4(*deflection_deg),
        readable(*mach)
    )]
    DetachedShock {
        /// `"wedge"` (plane oblique shock) or `"cone"` (Taylor–Maccoll).
        geometry: &'static str,
        /// Upstream Mach number.
        mach: f64,
        /// Requested deflection (degrees).
        deflection_deg: f64,
        /// Largest deflection with an attached shock (degrees).
        max_deflection_deg: f64,
    },
    /// Heat addition beyond what brings the flow to Mach 1 (Rayleigh flow).
    #[error(
        "thermal choking: total-temperature ratio {} exceeds the choking limit {} for entry \
         Mach {}",
        readable(*ratio),
        readable(*max_ratio),
        readable(*mach)
    )]
    ThermalChoking {
        /// Entry Mach number of the heated duct.
        mach: f64,
        /// Requested exit-to-entry total-temperature ratio.
        ratio: f64,
        /// The ratio at which the exit reaches Mach 1.
        max_ratio: f64,
    },
    /// The vehicle file is not valid TOML, misses a key, has an unknown one or a value of
    /// the wrong type.
    #[error("vehicle file: {message}")]
    VehicleFile {
        /// The parser's message, with line and column.
        message: String,
    },
    /// A vehicle parameter is outside its physical range or inconsistent with another.
    #[error("vehicle parameter {key} = {} violates: must be {constraint}", readable(*value))]
    InvalidVehicle {
        /// The key, `section.name` as in the file.
        key: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        constraint: String,
    },
    /// A mesh file cannot be read.
    #[error("mesh file: {message}")]
    MeshFile {
        /// Where and why it breaks.
        message: String,
    },
    /// The inlet cannot swallow its flow: the combustor area would need a mass flux above
    /// the largest the compression can deliver (the flow chokes and the shock system is
    /// expelled).
    #[error(
        "inlet unstart: internal contraction {contraction} needs {needed:.4}× the largest mass flux the inlet passes at inlet Mach {mach:.4}"
    )]
    InletUnstart {
        /// Inlet (station 1) Mach number.
        mach: f64,
        /// Internal contraction A_lip/A3.
        contraction: f64,
        /// Required mass flux over the largest possible (> 1).
        needed: f64,
    },
    /// No trimmed level flight within the control limits.
    #[error("trim not found at Mach {mach}, {altitude_m} m: {reason}")]
    TrimNotFound {
        /// Flight Mach number.
        mach: f64,
        /// Altitude (m).
        altitude_m: f64,
        /// Which limit binds, or why the iteration stopped.
        reason: String,
        /// The control limit the iteration ended against, if one binds.
        limit: Option<TrimLimit>,
        /// The scaled residual (max-norm) of every iteration, the last included.
        residuals: Vec<f64>,
    },
    /// A simulation left a model's validity at some time.
    #[error("at t = {time:.4} s: {error}")]
    AtTime {
        /// Simulated time (s).
        time: f64,
        /// What went wrong there.
        error: Box<Error>,
    },
    /// A result came out non-finite: a defect (the inputs were accepted), never returned as
    /// a number.
    #[error("{quantity} came out non-finite for accepted inputs (a defect: please report it)")]
    NonFinite {
        /// Which result.
        quantity: &'static str,
    },
    /// A derivative asked for does not exist at this point: the result changes its form
    /// (not only its value) under a small change of the parameters.
    #[error("{quantity} is not differentiable here: {reason}")]
    NotDifferentiable {
        /// What would be differentiated.
        quantity: &'static str,
        /// Why it is not.
        reason: String,
    },
    /// A sensitivity asked with respect to a key that is no vehicle parameter.
    #[error(
        "unknown vehicle parameter '{key}': one of {}",
        crate::parameters::PARAMETERS.iter().map(|p| p.key).collect::<Vec<_>>().join(", ")
    )]
    UnknownParameter {
        /// The key, as given.
        key: String,
    },
    /// A sensitivity asked twice with respect to the same parameter.
    #[error("vehicle parameter '{key}' is given twice")]
    RepeatedParameter {
        /// The key.
        key: String,
    },
    /// A model or method does not provide what was asked of it.
    #[error("{what} is not provided")]
    Unsupported {
        /// What was asked.
        what: &'static str,
    },
    /// A file (database, fit, grid, mesh) cannot be read or does not hold what it should.
    #[error("{path}: {message}")]
    File {
        /// The file, as given.
        path: String,
        /// What went wrong: unreadable, malformed, or not what it claims to be.
        message: String,
    },
    /// A vehicle design step cannot be taken as asked: no step of the allowed size keeps its
    /// promise (L/D up, the zero-to-pole ratio held) on the moved vehicle.
    #[error("design step: {reason}")]
    NoDesignStep {
        /// Why, in words, with the numbers.
        reason: String,
    },
    /// A control design cannot be made as asked: no stabilising gain, a loop that cannot
    /// be closed, a weight that is not positive.
    #[error("control design: {reason}")]
    Design {
        /// Why, in words.
        reason: String,
    },
    /// An iterative solver did not converge (a defect: report it).
    #[error("{solver} did not converge in {iterations} iterations")]
    NoConvergence {
        /// Which solver.
        solver: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
}

/// A control limit that keeps a trim from being found.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrimLimit {
    /// `"angle of attack"`, `"elevator deflection"` or `"fuel equivalence ratio"`.
    pub quantity: &'static str,
    /// `"lower"`, `"upper"` or `"thermal-choking"` (δT's limit where the combustor chokes).
    pub bound: &'static str,
    /// The bound's value (rad for angles, δT dimensionless).
    pub value: f64,
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that a slice has the `expected` length, or names it in an [`Error::OutOfRange`]
/// with the length found.
#[inline]
pub(crate) fn check_len(quantity: &'static str, len: usize, expected: usize) -> Result<()> {
    check(
        quantity,
        len as f64,
        Limit::Within(expected as f64, expected as f64),
    )
}

/// Checks `value` against `limit`, or names it in an [`Error::OutOfRange`].
#[inline]
pub(crate) fn check(quantity: &'static str, value: f64, limit: Limit) -> Result<()> {
    if value.is_finite() && limit.admits(value) {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            quantity,
            value,
            limit,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_names_quantity_value_and_limit() {
        let e = check(
            "geometric altitude (m)",
            90_000.0,
            Limit::Within(0.0, 86_000.0),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "geometric altitude (m) = 90000 is outside the valid range: must be in [0, 86000]"
        );
    }

    #[test]
    fn nan_and_infinity_are_never_admitted() {
        assert!(check("x", f64::NAN, Limit::AtLeast(0.0)).is_err());
        assert!(check("x", f64::INFINITY, Limit::AtLeast(0.0)).is_err());
        assert!(check("x", f64::NAN, Limit::Finite).is_err());
        assert!(check("x", 0.0, Limit::AtLeast(0.0)).is_ok());
        assert!(check("x", 0.0, Limit::Above(0.0)).is_err());
    }
}
