//! The fit file: the fitted model (what `--model` flies), its normalised variables, and
//! per coefficient the number of terms, the formula and its errors (paper eq. 39) on the
//! grid, by cross-validation and on held-out points, beside the paper's.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::fit::{FORMULA_NAMES, FitSettings, FittedModel, Normalisation};

/// Format name and version. Version 2: the vehicle is identified by
/// [`crate::description::Description::fingerprint`].
pub const FORMAT: &str = "ahv-fit-2";

/// The coefficient names, in [`FittedModel::coefficients`] order.
pub const COEFFICIENTS: [&str; 5] = ["cl", "cd", "cm", "ct", "cn"];

/// Their symbols in the formulas.
pub const SYMBOLS: [&str; 5] = ["C_L", "C_D", "C_M", "C_T", "C_N"];

/// The paper's eq. 39 errors (%), in [`COEFFICIENTS`] order.
pub const PAPER_RE: [f64; 5] = [7.81, 6.17, 17.95, 12.68, 21.84];

/// The quality of one fitted coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quality {
    /// Coefficient name.
    pub coefficient: String,
    /// Terms kept.
    pub terms: usize,
    /// Rows fitted.
    pub rows: usize,
    /// eq. 39 on the fitted rows (%).
    pub re_fit_percent: f64,
    /// eq. 39 by cross-validation (%).
    pub re_cv_percent: f64,
    /// eq. 39 on the held-out rows (%), when given.
    pub re_holdout_percent: Option<f64>,
    /// Held-out rows used.
    pub holdout_rows: usize,
    /// The paper's RE for this coefficient (%).
    pub paper_re_percent: f64,
    /// The formula, human-readable.
    pub formula: String,
}

/// A normalised variable: `x̂ = (x − offset)/scale`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Name.
    pub name: String,
    /// Its symbol in the formulas.
    pub symbol: String,
    /// Unit of offset and scale.
    pub unit: String,
    /// Offset.
    pub offset: f64,
    /// Scale.
    pub scale: f64,
}

/// The variables of normalisation `n`.
pub fn variables(n: &Normalisation) -> Vec<Variable> {
    let units = ["rad", "-", "rad", "-", "-", "1/s"];
    (0..6)
        .map(|j| Variable {
            name: crate::database::VARIABLES[j].into(),
            symbol: FORMULA_NAMES[j].into(),
            unit: units[j].into(),
            offset: n.offset[j],
            scale: n.scale[j],
        })
        .collect()
}

/// The file `ahv fit` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitFile {
    /// Format name and version ([`FORMAT`]).
    pub format: String,
    /// ahv version.
    pub ahv_version: String,
    /// Database fitted.
    pub database: String,
    /// The vehicle's fingerprint.
    pub vehicle_sha256: String,
    /// Altitude of the database (m).
    pub altitude_m: f64,
    /// Fit settings.
    pub settings: FitSettings,
    /// The normalised variables.
    pub variables: Vec<Variable>,
    /// Per-coefficient quality and formula.
    pub quality: Vec<Quality>,
    /// The model itself (what `--model` loads).
    pub model: FittedModel,
}

impl FitFile {
    /// Parses and checks a fit file's text (`path` names it in errors).
    ///
    /// # Errors
    /// [`Error::File`] for anything but a fit file of this format; the model's own checks.
    pub fn parse(path: &str, text: &str) -> Result<FitFile> {
        super::limits::check("model file", path, text.len(), super::limits::MODEL_FILE)?;
        let f: FitFile = serde_json::from_str(text).map_err(|e| Error::File {
            path: path.into(),
            message: format!("not an `ahv fit` output ({e})"),
        })?;
        if f.format != FORMAT {
            return Err(Error::File {
                path: path.into(),
                message: format!("format '{}', expected '{FORMAT}'", f.format),
            });
        }
        f.model.validate()?;
        Ok(f)
    }
}
