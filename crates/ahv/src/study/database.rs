//! The coupled vehicle's coefficients over a tensor grid (the paper's Table 3, or a grid
//! around the cruise trim) and at random held-out points; and polynomial fits of them
//! (paper §4, eq. 39) with their quality.

use serde::Serialize;

use crate::database::{Evaluator, Grid, Row};
use crate::description::Description;
use crate::error::{Error, Result};
use crate::fit::{FitSettings, FitVehicle, fit_model, relative_error};
use crate::io::database::{COLUMNS, FORMAT, GridFile, Samples, Sidecar};
use crate::io::fit::{COEFFICIENTS, FitFile, PAPER_RE, Quality, SYMBOLS, variables};
use crate::structure::Beam;
use crate::study::{Progress, command};
use crate::trim::trim;
use crate::vehicle::{Options, Vehicle};

/// Which grid a database covers.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum GridChoice {
    /// The paper's Table 3.
    Table3,
    /// Around the trim at this Mach and the request's altitude, `levels` values per axis
    /// ([`Grid::around_trim`]).
    AroundTrim {
        /// Mach number of the trim.
        mach: f64,
        /// Values per axis (2–9).
        levels: usize,
    },
    /// A given grid.
    Given(Grid),
}

/// A database.
#[derive(Debug, Clone, PartialEq)]
pub struct DatabaseRequest {
    /// The grid.
    pub grid: GridChoice,
    /// Altitude (m).
    pub altitude: f64,
    /// Random held-out points inside the grid's box.
    pub holdout: usize,
    /// Seed of the held-out points (ChaCha8).
    pub seed: u64,
    /// The vehicle's assembly (one mode, whatever `modes` says: Table 3 has one η).
    pub options: Options,
}

/// A database: the grid's rows and the held-out rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Database {
    /// The grid evaluated.
    pub grid: Grid,
    /// Rows, α slowest … η̇ fastest.
    pub rows: Vec<Row>,
    /// Held-out rows.
    pub holdout: Vec<Row>,
    /// Altitude (m).
    pub altitude: f64,
    /// Seed of the held-out points.
    pub seed: u64,
    /// The physics options.
    pub options: Options,
    /// The vehicle's fingerprint.
    pub vehicle_sha256: String,
}

impl DatabaseRequest {
    /// Evaluates the grid and the held-out points in parallel; `progress` hears of each
    /// airframe group and each held-out point.
    ///
    /// # Errors
    /// An invalid vehicle, grid or altitude; a trim not found for [`GridChoice::AroundTrim`];
    /// the first airframe error.
    pub fn run(&self, d: &Description, progress: &dyn Progress) -> Result<Database> {
        let options = Options {
            modes: 1,
            ..self.options
        };
        let v = Vehicle::new(d, options)?;
        let grid = match &self.grid {
            GridChoice::Table3 => Grid::table3(),
            GridChoice::AroundTrim { mach, levels } => {
                crate::error::check(
                    "trim-grid levels",
                    *levels as f64,
                    crate::error::Limit::Within(2.0, 9.0),
                )?;
                let t = trim(&v, *mach, self.altitude)?;
                Grid::around_trim(&t, *levels)
            }
            GridChoice::Given(g) => g.clone(),
        };
        grid.validate()?;
        crate::study::check_count("database rows", grid.len())?;
        crate::study::check_count("held-out points", self.holdout.max(1))?;
        let e = Evaluator::new(&v, self.altitude)?;
        progress.start("database", (grid.len() / grid.fer.len()) as u64);
        let rows = e.grid(&grid, &|| progress.tick())?;
        let points = grid.random_points(self.holdout, self.seed);
        progress.start("held-out", points.len() as u64);
        let holdout = e.points(&points, &|| progress.tick())?;
        progress.finish();
        Ok(Database {
            grid,
            rows,
            holdout,
            altitude: self.altitude,
            seed: self.seed,
            options,
            vehicle_sha256: d.fingerprint(),
        })
    }

    /// The equivalent `ahv database` command writing `out`.
    pub fn command_line(&self, vehicle: Option<&str>, out: &str) -> String {
        let mut w = vec!["database".to_string(), "--grid".into()];
        match &self.grid {
            GridChoice::Table3 => w.push("table3".into()),
            GridChoice::AroundTrim { mach, levels } => w.extend([
                "trim".into(),
                "--trim-mach".into(),
                mach.to_string(),
                "--levels".into(),
                levels.to_string(),
            ]),
            GridChoice::Given(_) => w.push("GRID.toml".into()),
        }
        if self.altitude != 25_000.0 {
            w.extend(["--altitude".into(), self.altitude.to_string()]);
        }
        w.extend(["--holdout".into(), self.holdout.to_string()]);
        if !self.options.viscous {
            w.extend(["--viscous".into(), "off".into()]);
        }
        w.extend(["--out".into(), out.into()]);
        command(w, vehicle)
    }
}

impl Database {
    /// Rows per engine status, in order of first appearance.
    pub fn status_counts(&self) -> Vec<(String, usize)> {
        let mut counts: Vec<(String, usize)> = Vec::new();
        for r in &self.rows {
            match counts.iter_mut().find(|(s, _)| s == r.status.name()) {
                Some((_, n)) => *n += 1,
                None => counts.push((r.status.name().to_string(), 1)),
            }
        }
        counts
    }

    /// The sidecar, naming the vehicle file `vehicle` ("default" for the embedded one).
    pub fn sidecar(&self, vehicle: &str) -> Sidecar {
        Sidecar {
            format: FORMAT.into(),
            ahv_version: env!("CARGO_PKG_VERSION").into(),
            vehicle_sha256: self.vehicle_sha256.clone(),
            vehicle: vehicle.into(),
            altitude_m: self.altitude,
            options: self.options,
            grid: GridFile::from_grid(&self.grid),
            rows: self.rows.len(),
            holdout_rows: self.holdout.len(),
            holdout_seed: self.seed,
            columns: COLUMNS
                .iter()
                .map(|(n, u)| (n.to_string(), u.to_string()))
                .collect(),
            status_counts: self.status_counts(),
        }
    }

    /// The rows as fitting samples.
    pub fn samples(rows: &[Row]) -> Samples {
        Samples {
            inputs: rows.iter().map(|r| r.point.to_array()).collect(),
            outputs: rows.iter().map(Row::outputs).collect(),
        }
    }
}

/// Fits of a database.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitRequest {
    /// Term selection and cross-validation.
    pub settings: FitSettings,
    /// The database's name, for the fit file.
    pub database: String,
    /// The database's altitude (m).
    pub altitude: f64,
    /// The structural temperature (K) of the database: sets the first mode's ω.
    pub structure_temperature: f64,
    /// The vehicle the database was made with, when known: a fit on another vehicle is
    /// refused.
    pub vehicle_sha256: Option<String>,
}

impl FitRequest {
    /// Fits the five coefficients to `data` and judges them on `holdout`.
    ///
    /// # Errors
    /// A database made with another vehicle than `d`; the fits' own errors.
    pub fn run(&self, d: &Description, data: &Samples, holdout: &Samples) -> Result<FitFile> {
        let hash = d.fingerprint();
        if let Some(h) = &self.vehicle_sha256
            && *h != hash
        {
            return Err(Error::File {
                path: self.database.clone(),
                message: format!(
                    "made with another vehicle (SHA-256 {}…, this vehicle {}…); pass it with --vehicle",
                    &h[..12.min(h.len())],
                    &hash[..12]
                ),
            });
        }
        let omega = Beam::new(d, 1)?.frequencies(self.structure_temperature)?[0];
        let (model, fits) = fit_model(
            &data.inputs,
            &data.outputs,
            FitVehicle::from_description(d, omega),
            &self.settings,
        )?;
        let norm = model.normalisation;
        let quality = (0..5)
            .map(|k| {
                let (actual, fitted): (Vec<f64>, Vec<f64>) = holdout
                    .inputs
                    .iter()
                    .zip(&holdout.outputs)
                    .filter_map(|(x, y)| Some((y[k]?, fits[k].polynomial.eval(&norm.apply(x)))))
                    .unzip();
                Ok(Quality {
                    coefficient: COEFFICIENTS[k].into(),
                    terms: fits[k].polynomial.terms.len(),
                    rows: fits[k].rows,
                    re_fit_percent: fits[k].re_fit_percent,
                    re_cv_percent: fits[k].re_cv_percent,
                    re_holdout_percent: if actual.is_empty() {
                        None
                    } else {
                        Some(relative_error(&actual, &fitted)?)
                    },
                    holdout_rows: actual.len(),
                    paper_re_percent: PAPER_RE[k],
                    formula: format!(
                        "{} = {}",
                        SYMBOLS[k],
                        fits[k].polynomial.formula(&crate::fit::FORMULA_NAMES)
                    ),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(FitFile {
            format: crate::io::fit::FORMAT.into(),
            ahv_version: env!("CARGO_PKG_VERSION").into(),
            database: self.database.clone(),
            vehicle_sha256: hash,
            altitude_m: self.altitude,
            settings: self.settings,
            variables: variables(&norm),
            quality,
            model,
        })
    }
}
