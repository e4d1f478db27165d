//! Pole and zero sensitivities: how the design-point poles and the δe → γ transmission zeros
//! move with every vehicle parameter, the trim following (`docs/sensitivity.md`).
//!
//! At the trim `z*(p)` the linear model is `A(p) = ∂f/∂x (x*(p), u*(p); p)`, `B` likewise. A
//! simple eigenvalue λ with right eigenvector v and left eigenvector wᴴ (`wᴴ v = 1`) moves as
//!
//! `dλ/dp = wᴴ (dA/dp) v`
//!
//! (Magnus, "On differentiating eigenvalues and eigenvectors", Econometric Theory 1, 1985,
//! Theorem 1). A simple zero z of the channel `G(s) = c (sI − A)⁻¹ b` solves `G(z; p) = 0`, so
//! `dz/dp = −(∂G/∂p)/G′(z)`; with `ξ = (zI − A)⁻¹ b` and `ωᴴ = c (zI − A)⁻¹` — the right and
//! left null vectors of the Rosenbrock matrix `[A − zI, b; c, 0]` scaled to a unit input and
//! output — that is
//!
//! `dz/dp = ωᴴ (dA/dp ξ + db/dp) / (ωᴴ ξ)`
//!
//! (`c` = γ's row, θ − α, does not move). `dA/dp` is the *total* derivative along the trim,
//! `∂A/∂p + Σ_k ∂A/∂z_k dz_k/dp`: a second derivative of the dynamics, which the kernels do
//! not carry (they are first order). It is the central difference of exact Jacobians along the
//! trim's exact tangent,
//!
//! `dA/dp ≈ [A(p + h, z* + h dz/dp) − A(p − h, z* − h dz/dp)] / 2h`,
//!
//! each `A` the rebuilt vehicle's dual-number Jacobian at the displaced, untrimmed state, so the
//! error is the difference's truncation `O(h²)` alone (no re-trim, no tolerance):
//! `h = 10⁻⁵ max(|p|, 10⁻²)` in the parameter's unit. On the default vehicle the truncation
//! is 7·10⁻⁵ of the largest derivative at `10⁻³`, 8·10⁻⁷ at `10⁻⁴`, and at `10⁻⁵` below the
//! 1.2·10⁻⁷ to which the re-analyses of the validation test agree.

use nalgebra::{Complex, DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

use std::fmt::Write as _;

use super::cell;
use super::trim::{TrimSensitivity, TrimSensitivityRequest};
use crate::description::Description;
use crate::error::{Error, Result};
use crate::linear::{Output, modes, siso_zeros};
use crate::model::index;
use crate::parameters::Parameter;
use crate::study::linear::{Pole, Zero};
use crate::vehicle::Vehicle;

/// The central-difference step of `dA/dp`, relative to `max(|p|, 10⁻²)`.
const STEP: f64 = 1e-5;

/// The poles' and zeros' derivatives at the trim of a [`TrimSensitivityRequest`].
#[derive(Debug, Clone, PartialEq)]
pub struct PoleSensitivityRequest {
    /// The condition, the physics and the parameters.
    pub trim: TrimSensitivityRequest,
}

/// A complex number's derivative, per unit of the parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ComplexDerivative {
    /// d(Re)/dp (1/s per unit).
    pub dre: f64,
    /// d(Im)/dp (rad/s per unit).
    pub dim: f64,
}

impl From<Complex<f64>> for ComplexDerivative {
    fn from(z: Complex<f64>) -> Self {
        ComplexDerivative {
            dre: z.re,
            dim: z.im,
        }
    }
}

/// The poles' and zeros' derivatives with respect to one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleParameterSensitivity {
    /// The parameter.
    pub key: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// What it shapes.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// d(pole)/dp, in the order of [`PoleSensitivity::poles`].
    #[serde(rename = "dpoles")]
    pub poles: Option<Vec<ComplexDerivative>>,
    /// d(zero)/dp of δe → γ, in the order of [`PoleSensitivity::zeros`]; the zero at the
    /// origin (every equilibrium has γ = 0) does not move.
    #[serde(rename = "dzeros")]
    pub zeros: Option<Vec<ComplexDerivative>>,
    /// Why the derivatives are not given, if they are not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unavailable: Option<String>,
}

/// The design-point poles and δe → γ zeros and their derivatives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoleSensitivity {
    /// The trim and its derivatives.
    pub trim: TrimSensitivity,
    /// The poles by decreasing frequency, named by their participation.
    pub poles: Vec<Pole>,
    /// The zeros of δe → γ by increasing magnitude.
    pub zeros: Vec<Zero>,
    /// One row per parameter, in request order.
    pub parameters: Vec<PoleParameterSensitivity>,
}

impl PoleSensitivity {
    /// The index of the unstable short-period pole (real, Re > 0), if there is one.
    pub fn unstable_short_period(&self) -> Option<usize> {
        self.poles
            .iter()
            .position(|p| p.kind == "short period" && p.im == 0.0 && p.re > 0.0)
    }

    /// The index of the elevator's non-minimum-phase zero of δe → γ — the real
    /// right-half-plane zero of largest magnitude — if there is one. (A slow real zero near
    /// the origin, from the phugoid and altitude coupling, can be in the right half plane too;
    /// it does not limit the pitch loop.)
    pub fn right_half_plane_zero(&self) -> Option<usize> {
        (0..self.zeros.len())
            .filter(|&i| self.zeros[i].right_half_plane && self.zeros[i].im == 0.0)
            .max_by(|&a, &b| self.zeros[a].re.total_cmp(&self.zeros[b].re))
    }
}

impl PoleSensitivityRequest {
    /// The poles and zeros at the trim and their derivatives with respect to every requested
    /// parameter (in parallel across parameters; the result does not depend on the thread
    /// count).
    ///
    /// # Errors
    /// As [`TrimSensitivityRequest::run`]; a failed eigen-decomposition; a rebuilt vehicle
    /// that cannot be built at `p ± h`; [`Error::NotDifferentiable`] for a multiple pole or
    /// zero, or a zero that is also a pole.
    pub fn run(&self, d: &Description) -> Result<PoleSensitivity> {
        let (trim, vehicle, t) = self.trim.solve(d)?;
        let x = t.state.clone();
        let u = [t.elevator, t.fer];
        let gamma = Output::FlightPath;
        let ss = crate::linear::linearize(&vehicle, &x, &u, &[gamma])?;
        let named = modes(&ss.a)?;
        let eigen = crate::linalg::eig(&ss.a)?;
        // The eigen-decomposition's order → the named (by frequency) order; `modes` runs the
        // same decomposition, so the values are equal bit for bit.
        let order: Vec<usize> = named
            .iter()
            .map(|m| {
                eigen
                    .values
                    .iter()
                    .position(|&l| l == m.eigenvalue)
                    .ok_or(Error::NonFinite {
                        quantity: "eigenvalue order (pole sensitivity)",
                    })
            })
            .collect::<Result<_>>()?;
        let b: Vec<f64> = ss.b.column(0).iter().copied().collect();
        let c: Vec<f64> = ss.c.row(0).iter().copied().collect();
        let zeros = siso_zeros(&ss.a, &b, &c)?;
        let channel = zeros
            .iter()
            .map(|&z| ZeroVectors::new(&ss.a, &b, &c, z))
            .collect::<Result<Vec<_>>>()?;
        let rows: Vec<Result<PoleParameterSensitivity>> = trim
            .parameters
            .par_iter()
            .map(|row| {
                let p = Parameter::lookup(row.key)?;
                let mut out = PoleParameterSensitivity {
                    key: row.key,
                    unit: row.unit,
                    field: row.field,
                    value: row.value,
                    poles: None,
                    zeros: None,
                    unavailable: row.unavailable.clone(),
                };
                let (Some(da), Some(de), Some(df), Some(deta)) =
                    (row.alpha, row.elevator, row.fer, row.eta.as_ref())
                else {
                    return Ok(out);
                };
                let h = STEP * row.value.abs().max(1e-2);
                let at = |s: f64| -> Result<(DMatrix<f64>, DMatrix<f64>)> {
                    let mut e = d.clone();
                    p.set(&mut e, row.value + s);
                    let v = self.trim.vehicle(&e)?;
                    let mut xs = x.clone();
                    xs[index::ALPHA] += s * da;
                    xs[index::THETA] += s * da;
                    for (k, de) in deta.iter().enumerate() {
                        xs[index::RIGID + k] += s * de;
                    }
                    let us = [u[0] + s * de, u[1] + s * df];
                    crate::linalg::model_jacobian(&v, &xs, &us)
                };
                let ((ap, bp), (am, bm)) = (at(h)?, at(-h)?);
                let da_dp = (ap - am) / (2.0 * h);
                let db_dp: Vec<f64> = (0..b.len())
                    .map(|i| (bp[(i, 0)] - bm[(i, 0)]) / (2.0 * h))
                    .collect();
                let dac = da_dp.map(|v| Complex::new(v, 0.0));
                out.poles = Some(
                    order
                        .iter()
                        .map(|&k| {
                            let dl = (eigen.left.row(k) * &dac * eigen.right.column(k))[(0, 0)];
                            ComplexDerivative::from(dl)
                        })
                        .collect(),
                );
                out.zeros = Some(
                    channel
                        .iter()
                        .map(|z| z.derivative(&dac, &db_dp).into())
                        .collect(),
                );
                Ok(out)
            })
            .collect();
        let parameters = rows.into_iter().collect::<Result<Vec<_>>>()?;
        let poles = crate::study::linear::poles(&named);
        Ok(PoleSensitivity {
            trim,
            poles,
            zeros: crate::study::linear::zeros(&zeros),
            parameters,
        })
    }

    /// The vehicle of this request's physics (for a caller re-analysing a moved vehicle).
    pub fn vehicle(&self, d: &Description) -> Result<Vehicle> {
        self.trim.vehicle(d)
    }
}

/// A zero's null vectors `ξ = (zI − A)⁻¹ b`, `ωᴴ = c (zI − A)⁻¹` and `ωᴴ ξ` (module docs).
struct ZeroVectors {
    xi: DVector<Complex<f64>>,
    omega: DVector<Complex<f64>>,
    scale: Complex<f64>,
}

impl ZeroVectors {
    fn new(a: &DMatrix<f64>, b: &[f64], c: &[f64], z: Complex<f64>) -> Result<ZeroVectors> {
        let n = a.nrows();
        let singular = || Error::NotDifferentiable {
            quantity: "a zero of δe → γ",
            reason: format!("the zero {z} is multiple or also a pole"),
        };
        if z == Complex::new(0.0, 0.0) {
            // γ's zero at the origin is exact for every vehicle: no derivative to take.
            return Ok(ZeroVectors {
                xi: DVector::zeros(n),
                omega: DVector::zeros(n),
                scale: Complex::new(1.0, 0.0),
            });
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(if i == j { 1.0 } else { 0.0 }, 0.0) * z - Complex::new(a[(i, j)], 0.0)
        });
        let lu = m.clone().lu();
        let bc = DVector::from_iterator(n, b.iter().map(|&v| Complex::new(v, 0.0)));
        let cc = DVector::from_iterator(n, c.iter().map(|&v| Complex::new(v, 0.0)));
        let xi = lu.solve(&bc).ok_or_else(singular)?;
        // ωᴴ = c (zI − A)⁻¹ ⇔ (zI − A)ᵀ ω̄ = cᵀ; kept as ω̄ (a row in column form).
        let omega = m.transpose().lu().solve(&cc).ok_or_else(singular)?;
        let scale = omega.dot(&xi);
        let size = omega.norm() * xi.norm();
        // A NaN fails the comparison too.
        if scale.norm().partial_cmp(&(1e-10 * size)) != Some(std::cmp::Ordering::Greater)
            || !size.is_finite()
        {
            return Err(singular());
        }
        Ok(ZeroVectors { xi, omega, scale })
    }

    fn derivative(&self, da: &DMatrix<Complex<f64>>, db: &[f64]) -> Complex<f64> {
        let dbc = DVector::from_iterator(db.len(), db.iter().map(|&v| Complex::new(v, 0.0)));
        (self.omega.dot(&(da * &self.xi)) + self.omega.dot(&dbc)) / self.scale
    }
}

/// The rows as CSV: key, unit, value, then d(Re), d(Im) of every pole and zero, and why not
/// (`ahv sensitivity --geometry --of poles --csv`).
pub fn to_csv(s: &PoleSensitivity) -> String {
    let mut head = String::from("key,unit,value");
    for (i, p) in s.poles.iter().enumerate() {
        let name = p.kind.replace(' ', "_");
        let _ = write!(head, ",dre_pole{i}_{name},dim_pole{i}_{name}");
    }
    for i in 0..s.zeros.len() {
        let _ = write!(head, ",dre_zero{i},dim_zero{i}");
    }
    let mut out = head + ",unavailable\n";
    for r in &s.parameters {
        let _ = write!(out, "{},{},{}", r.key, r.unit, r.value);
        for (list, len) in [(&r.poles, s.poles.len()), (&r.zeros, s.zeros.len())] {
            for i in 0..len {
                let v = list.as_ref().map(|l| l[i]);
                let _ = write!(
                    out,
                    ",{},{}",
                    cell(v.map(|v| v.dre)),
                    cell(v.map(|v| v.dim))
                );
            }
        }
        let _ = writeln!(
            out,
            ",\"{}\"",
            r.unavailable.as_deref().unwrap_or("").replace('"', "'")
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::analyse;

    /// The poles and the δe → γ zeros of the vehicle `d` (`request`'s physics) trimmed again.
    fn analysed(
        request: &TrimSensitivityRequest,
        d: &Description,
    ) -> (Vec<Complex<f64>>, Vec<Complex<f64>>) {
        let v = request.vehicle(d).unwrap();
        let t = crate::trim::trim(&v, request.mach, request.altitude).unwrap();
        let a = analyse(&v, &t.state, &[t.elevator, t.fer]).unwrap();
        (
            a.modes.iter().map(|m| m.eigenvalue).collect(),
            a.elevator_to_flight_path,
        )
    }

    fn nearest(list: &[Complex<f64>], z: Complex<f64>) -> Complex<f64> {
        *list
            .iter()
            .min_by(|a, b| (*a - z).norm().total_cmp(&(*b - z).norm()))
            .unwrap()
    }

    /// The check: central differences of full re-analyses (the vehicle rebuilt at
    /// p ± h — mesh, mass, beam modes, engine — trimmed again, linearized, its poles and zeros
    /// found again) to 1e-6 of the largest `|p ∂λ/∂p|` of each pole and zero over the
    /// parameters checked: inviscid and viscous, for parameters of every kind (body, wing,
    /// elevator, engine, mass, reference).
    #[test]
    fn validate_pole_and_zero_sensitivities_against_central_differences_of_re_analyses() {
        let d = Description::default_vehicle();
        for (viscous, keys) in [
            (
                false,
                vec![
                    "body.L",
                    "body.D_1F",
                    "body.X_1E",
                    "wing.C_W",
                    "elevator.chord",
                    "engine.internal_contraction",
                    "mass.mass",
                    "mass.z",
                    "reference.area",
                ],
            ),
            (true, vec!["body.L", "wing.C_W"]),
        ] {
            let request = TrimSensitivityRequest {
                mach: 8.0,
                altitude: 25_000.0,
                modes: 1,
                viscous,
                structure_temperature: 310.15,
                engine_limits: true,
                keys: keys.iter().map(|k| k.to_string()).collect(),
            };
            let s = PoleSensitivityRequest {
                trim: request.clone(),
            }
            .run(&d)
            .unwrap();
            let (poles, zeros) = analysed(&request, &d);
            assert_eq!(s.poles.len(), poles.len());
            assert_eq!(s.zeros.len(), zeros.len());
            assert!(s.unstable_short_period().is_some());
            assert!(s.right_half_plane_zero().is_some());
            let base: Vec<Complex<f64>> = s
                .poles
                .iter()
                .map(|p| Complex::new(p.re, p.im))
                .chain(s.zeros.iter().map(|z| Complex::new(z.re, z.im)))
                .collect();
            let mut worst = vec![0.0f64; base.len()];
            let mut checked = vec![];
            for row in &s.parameters {
                let p = Parameter::lookup(row.key).unwrap();
                let exact: Vec<Complex<f64>> = row
                    .poles
                    .as_ref()
                    .unwrap()
                    .iter()
                    .chain(row.zeros.as_ref().unwrap())
                    .map(|d| Complex::new(d.dre, d.dim))
                    .collect();
                let h = 1e-5 * row.value.abs().max(1e-2);
                let at = |x: f64| {
                    let mut e = d.clone();
                    p.set(&mut e, x);
                    let (p, z) = analysed(&request, &e);
                    let np = s.poles.len();
                    (0..base.len())
                        .map(|k| nearest(if k < np { &p } else { &z }, base[k]))
                        .collect::<Vec<_>>()
                };
                let (a, b) = (at(row.value + h), at(row.value - h));
                let fd: Vec<Complex<f64>> =
                    (0..base.len()).map(|k| (a[k] - b[k]) / (2.0 * h)).collect();
                let scale = row.value.abs().max(1e-2);
                for k in 0..base.len() {
                    worst[k] = worst[k].max((exact[k] * scale).norm());
                }
                checked.push((row.key, exact, fd, scale));
            }
            let mut failures = vec![];
            for (key, exact, fd, scale) in checked {
                for k in 0..base.len() {
                    let err = ((exact[k] - fd[k]) * scale).norm();
                    if err > 1e-6 * worst[k] {
                        failures.push(format!(
                            "viscous {viscous}, {key}, d({}): exact {}, central difference {} ({:.1e} of the largest)",
                            base[k], exact[k], fd[k], err / worst[k]
                        ));
                    }
                }
            }
            assert!(failures.is_empty(), "{}", failures.join("\n"));
        }
    }
}
