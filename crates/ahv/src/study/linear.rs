//! The linear model at a trim — state space, named poles, zeros, participation (paper §5,
//! Tables 4–5) — and its poles and zeros over an altitude or Mach sweep (Figs. 15–16).

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;
use serde::Serialize;

use crate::description::Description;
use crate::error::Result;
use crate::linear::{Analysis, INPUT_NAMES, analyse, state_names};
use crate::study::{AnyModel, Physics, command, sweep_text};
use crate::trim::{Trim, trim};

/// Trim at one condition, then linearize and analyse.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearRequest {
    /// Mach number.
    pub mach: f64,
    /// Geometric altitude (m).
    pub altitude: f64,
    /// The model.
    pub physics: Physics,
}

/// A pole with its frequency, damping and name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pole {
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
    /// |λ| (rad/s).
    pub frequency_rad_s: f64,
    /// ζ = −Re λ/|λ|.
    pub damping: f64,
    /// The mode it belongs to.
    pub kind: &'static str,
}

/// A transmission zero.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Zero {
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
    /// Re > 0 (exact zeros are snapped to 0 by [`crate::linear::siso_zeros`]).
    pub right_half_plane: bool,
}

/// The zeros of the two SISO channels a cruise controller closes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Zeros {
    /// δe → γ.
    pub elevator_to_gamma: Vec<Zero>,
    /// δT → V.
    pub fer_to_speed: Vec<Zero>,
}

/// The linear model at a trim, with names: what `ahv linearize` writes and the exporters
/// of [`crate::io::state_space`] read.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearResult {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    #[serde(rename = "altitude_m")]
    pub altitude: f64,
    /// The trim linearized about.
    pub trim: Trim,
    /// State names with units.
    pub states: Vec<String>,
    /// Input names with units.
    pub inputs: Vec<&'static str>,
    /// Output names with units.
    pub outputs: Vec<&'static str>,
    /// State matrix, row by row.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// Input matrix.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// Output matrix.
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    /// Feedthrough.
    #[serde(rename = "D")]
    pub d: Vec<Vec<f64>>,
    /// Poles by decreasing frequency.
    pub poles: Vec<Pole>,
    /// Zeros of δe → γ and δT → V.
    pub zeros: Zeros,
    /// `participation[mode][state]`, each row summing to 1.
    pub participation: Vec<Vec<f64>>,
    /// Largest relative disagreement of A, B with central differences.
    pub derivative_check_max_rel: f64,
    /// What ran.
    pub physics: Physics,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

/// The named poles of `modes`.
pub(crate) fn poles(modes: &[crate::linear::Mode]) -> Vec<Pole> {
    modes
        .iter()
        .map(|m| Pole {
            re: m.eigenvalue.re,
            im: m.eigenvalue.im,
            frequency_rad_s: m.frequency,
            damping: m.damping,
            kind: m.kind.name(),
        })
        .collect()
}

pub(crate) fn zeros(z: &[Complex<f64>]) -> Vec<Zero> {
    z.iter()
        .map(|z| Zero {
            re: z.re,
            im: z.im,
            right_half_plane: z.re > 0.0,
        })
        .collect()
}

impl LinearResult {
    /// The result of analysis `a` of trim `t`.
    pub fn from_analysis(
        mach: f64,
        altitude: f64,
        t: Trim,
        a: &Analysis,
        physics: &Physics,
    ) -> LinearResult {
        let ss = &a.state_space;
        LinearResult {
            mach,
            altitude,
            states: state_names(t.eta.len()),
            trim: t,
            inputs: INPUT_NAMES.to_vec(),
            outputs: ss.outputs.iter().map(|o| o.name()).collect(),
            a: rows(&ss.a),
            b: rows(&ss.b),
            c: rows(&ss.c),
            d: rows(&ss.d),
            poles: poles(&a.modes),
            zeros: Zeros {
                elevator_to_gamma: zeros(&a.elevator_to_flight_path),
                fer_to_speed: zeros(&a.fer_to_speed),
            },
            participation: a.modes.iter().map(|m| m.participation.clone()).collect(),
            derivative_check_max_rel: a.derivative_check,
            physics: physics.clone(),
        }
    }

    /// One line naming the condition and the trim, for exported files.
    pub fn condition(&self) -> String {
        format!(
            "Mach {} at {} m (alpha {:.4} deg, elevator {:.4} deg, fer {:.4})",
            self.mach,
            self.altitude,
            self.trim.alpha.to_degrees(),
            self.trim.elevator.to_degrees(),
            self.trim.fer,
        )
    }

    /// The named view the exporters of [`crate::io::state_space`] take; `condition` is
    /// [`LinearResult::condition`]'s text.
    pub fn named<'a>(&'a self, condition: &'a str) -> crate::io::state_space::Named<'a> {
        crate::io::state_space::Named {
            a: &self.a,
            b: &self.b,
            c: &self.c,
            d: &self.d,
            states: &self.states,
            inputs: &self.inputs,
            outputs: &self.outputs,
            condition,
        }
    }

    /// The mode-sensitivity view (Tables 4–5): each pole with its participation row.
    pub fn sensitivity(&self) -> Sensitivity {
        Sensitivity {
            mach: self.mach,
            altitude: self.altitude,
            states: self.states.clone(),
            modes: self
                .poles
                .iter()
                .zip(&self.participation)
                .map(|(p, part)| SensitivityMode {
                    pole: p.clone(),
                    participation: part.clone(),
                })
                .collect(),
            physics: self.physics.clone(),
        }
    }
}

/// Mode sensitivity: the participation of each state in each pole (Tables 4–5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    #[serde(rename = "altitude_m")]
    pub altitude: f64,
    /// State names.
    pub states: Vec<String>,
    /// One entry per pole.
    pub modes: Vec<SensitivityMode>,
    /// What ran.
    pub physics: Physics,
}

/// A pole and the participation of each state in it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityMode {
    /// The pole.
    #[serde(flatten)]
    pub pole: Pole,
    /// Participation per state, summing to 1.
    pub participation: Vec<f64>,
}

fn analysis_on(m: &AnyModel, mach: f64, altitude: f64, physics: &Physics) -> Result<LinearResult> {
    let t = trim(m, mach, altitude)?;
    let a = analyse(m, &t.state, &[t.elevator, t.fer])?;
    Ok(LinearResult::from_analysis(mach, altitude, t, &a, physics))
}

impl LinearRequest {
    /// Trims, linearizes with exact derivatives and analyses.
    ///
    /// # Errors
    /// An invalid model or condition, a condition that does not trim, a failed
    /// eigen-decomposition.
    pub fn run(&self, d: &Description) -> Result<LinearResult> {
        let m = AnyModel::new(d, &self.physics)?;
        analysis_on(&m, self.mach, self.altitude, &self.physics)
    }

    /// The equivalent `ahv <verb>` command (`linearize` or `sensitivity`).
    pub fn command_line(&self, verb: &str, vehicle: Option<&str>) -> String {
        let mut w = vec![
            verb.into(),
            "--mach".into(),
            self.mach.to_string(),
            "--altitude".into(),
            self.altitude.to_string(),
        ];
        w.extend(self.physics.flags());
        command(w, vehicle)
    }
}

/// What a pole-zero sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Swept {
    /// Altitude (Fig. 15).
    Altitude,
    /// Mach number (Fig. 16).
    Mach,
}

/// Poles and zeros over a sweep of altitude at one Mach, or of Mach at one altitude.
#[derive(Debug, Clone, PartialEq)]
pub struct PoleZeroRequest {
    /// What varies.
    pub swept: Swept,
    /// Its values (m for altitude).
    pub values: Vec<f64>,
    /// Mach number when altitude varies.
    pub mach: f64,
    /// Altitude (m) when Mach varies.
    pub altitude: f64,
    /// The model.
    pub physics: Physics,
}

/// One pole or zero of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleZeroRow {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// `"pole"` or `"zero"`.
    pub kind: &'static str,
    /// The mode of a pole; `"elevator to gamma"` for a zero.
    pub name: &'static str,
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
}

/// A pole-zero sweep: the analysed points, and those that could not be analysed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleZero {
    /// What varied.
    pub swept: Swept,
    /// Every pole and δe → γ zero, point by point in sweep order.
    pub rows: Vec<PoleZeroRow>,
    /// The points analysed, in sweep order.
    #[serde(skip)]
    pub points: Vec<LinearResult>,
    /// The points left out, with the reason (no trim there).
    pub skipped: Vec<String>,
    /// What ran.
    pub physics: Physics,
}

/// Most points a pole-zero sweep may hold.
pub const MAX_SWEEP_POINTS: f64 = 1e4;

impl PoleZeroRequest {
    /// Analyses every point in parallel; a point that does not trim is skipped with its
    /// reason.
    ///
    /// # Errors
    /// An empty or oversized sweep, an invalid model, or no point that can be analysed.
    pub fn run(&self, d: &Description) -> Result<PoleZero> {
        // Each point is a trim and a linearization (tens of ms): 10⁴ is minutes, 10⁵ an hour.
        crate::error::check(
            "pole-zero sweep points",
            self.values.len() as f64,
            crate::error::Limit::Within(1.0, MAX_SWEEP_POINTS),
        )?;
        let m = AnyModel::new(d, &self.physics)?;
        let all: Vec<(f64, f64, Result<LinearResult>)> = self
            .values
            .par_iter()
            .map(|&v| {
                let (mach, altitude) = match self.swept {
                    Swept::Altitude => (self.mach, v),
                    Swept::Mach => (v, self.altitude),
                };
                (
                    mach,
                    altitude,
                    analysis_on(&m, mach, altitude, &self.physics),
                )
            })
            .collect();
        let mut points = vec![];
        let mut skipped = vec![];
        let mut first_error = None;
        for (mach, altitude, r) in all {
            match r {
                Ok(l) => points.push(l),
                Err(e) => {
                    skipped.push(format!("Mach {mach} at {altitude} m: {e}"));
                    first_error.get_or_insert(e);
                }
            }
        }
        if let (true, Some(e)) = (points.is_empty(), first_error) {
            return Err(e);
        }
        let mut rows = vec![];
        for p in &points {
            for pole in &p.poles {
                rows.push(PoleZeroRow {
                    mach: p.mach,
                    altitude_m: p.altitude,
                    kind: "pole",
                    name: pole.kind,
                    re: pole.re,
                    im: pole.im,
                });
            }
            for z in &p.zeros.elevator_to_gamma {
                rows.push(PoleZeroRow {
                    mach: p.mach,
                    altitude_m: p.altitude,
                    kind: "zero",
                    name: "elevator to gamma",
                    re: z.re,
                    im: z.im,
                });
            }
        }
        Ok(PoleZero {
            swept: self.swept,
            rows,
            points,
            skipped,
            physics: self.physics.clone(),
        })
    }

    /// The equivalent `ahv pole-zero` command writing to `out`.
    pub fn command_line(&self, vehicle: Option<&str>, out: &str) -> String {
        let (name, fixed) = match self.swept {
            Swept::Altitude => ("altitude", ["--mach".into(), self.mach.to_string()]),
            Swept::Mach => ("mach", ["--altitude".into(), self.altitude.to_string()]),
        };
        let mut w = vec![
            "pole-zero".into(),
            "--sweep".into(),
            name.into(),
            sweep_text(&self.values),
        ];
        w.extend(fixed);
        w.extend(self.physics.flags());
        w.extend(["--out".into(), out.into()]);
        command(w, vehicle)
    }
}

impl PoleZero {
    /// The rows as CSV: `mach,altitude_m,kind,name,re,im`.
    pub fn to_csv(&self) -> String {
        let mut csv = String::from("mach,altitude_m,kind,name,re,im\n");
        for r in &self.rows {
            csv += &format!(
                "{},{},{},{},{},{}\n",
                r.mach, r.altitude_m, r.kind, r.name, r.re, r.im
            );
        }
        csv
    }
}
