//! Geometric sensitivities: the exact derivatives of the aerodynamic coefficients at one
//! flight condition with respect to every vehicle parameter (`docs/sensitivity.md`).
//!
//! For a parameter p, with the panel geometry's derivatives from
//! [`Geometry::tangents`] and the moment reference (the c.g.) from the mass model in dual
//! numbers, one forward-mode pass of the panel kernel differentiates
//!
//! `F = Σ_i −Cp(sin δ_i) A_i n̂_i`, `M = Σ_i (r_i − r_cg) × f_i` (plus skin friction),
//!
//! through every panel's area, normal, centroid and running length, the elevator hinge
//! and the c.g.; the reference area S and chord c̄ enter as `∂C/∂S = −C/S`,
//! `∂C_m/∂c̄ = −C_m/c̄`. `d(L/D) = (dC_L C_D − C_L dC_D)/C_D²`.

use serde::Serialize;

use crate::aero::{AeroModel, FlowCondition, kernel};
use crate::atmosphere::us76;
use crate::description::Description;
use crate::error::{Error, Limit, Result, check};
use crate::geometry::Geometry;
use crate::mass::Distribution;
use crate::parameters::{Directions, PARAMETERS, Parameter, parts};
use crate::thermal::{Freestream, ThermalModel};

/// The coefficients' derivatives at one condition.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricSensitivityRequest {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m): the freestream for the skin friction.
    pub altitude: f64,
    /// α (rad).
    pub alpha: f64,
    /// δe (rad).
    pub elevator: f64,
    /// Skin friction, the wall at `wall_temperature` (the coupled vehicle's wall).
    pub viscous: bool,
    /// Wall temperature (K) of the viscous evaluation.
    pub wall_temperature: f64,
    /// The parameters ([`Parameter::key`]); empty for all of [`PARAMETERS`].
    pub keys: Vec<String>,
}

/// The derivatives with respect to one parameter, per unit of the parameter as the vehicle
/// file writes it (m, deg, kg, fraction).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoefficientSensitivity {
    /// The parameter.
    pub key: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// What it shapes.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// dC_L/dp; `None` where not differentiable.
    #[serde(rename = "dCL")]
    pub cl: Option<f64>,
    /// dC_D/dp.
    #[serde(rename = "dCD")]
    pub cd: Option<f64>,
    /// dC_m/dp.
    #[serde(rename = "dCm")]
    pub cm: Option<f64>,
    /// dC_A/dp.
    #[serde(rename = "dCA")]
    pub ca: Option<f64>,
    /// dC_N/dp.
    #[serde(rename = "dCN")]
    pub cn: Option<f64>,
    /// d(L/D)/dp.
    #[serde(rename = "dLD")]
    pub lift_to_drag: Option<f64>,
    /// Why the derivatives do not exist, if they do not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub not_differentiable: Option<String>,
}

/// The coefficients at the condition and their derivatives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometricSensitivity {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// α (rad).
    #[serde(rename = "alpha_deg", serialize_with = "crate::study::deg")]
    pub alpha: f64,
    /// δe (rad).
    #[serde(rename = "elevator_deg", serialize_with = "crate::study::deg")]
    pub elevator: f64,
    /// Skin friction included.
    pub viscous: bool,
    /// C_L.
    #[serde(rename = "CL")]
    pub cl: f64,
    /// C_D.
    #[serde(rename = "CD")]
    pub cd: f64,
    /// C_m.
    #[serde(rename = "Cm")]
    pub cm: f64,
    /// C_A.
    #[serde(rename = "CA")]
    pub ca: f64,
    /// C_N.
    #[serde(rename = "CN")]
    pub cn: f64,
    /// L/D.
    pub lift_to_drag: f64,
    /// One row per parameter, in request order.
    pub parameters: Vec<CoefficientSensitivity>,
}

impl GeometricSensitivityRequest {
    /// The coefficients and their exact derivatives.
    ///
    /// # Errors
    /// An invalid description or unknown key; a condition outside the methods' validity; a
    /// wall temperature outside (0, 1e4] K.
    pub fn run(&self, d: &Description) -> Result<GeometricSensitivity> {
        check(
            "wall temperature (K)",
            self.wall_temperature,
            Limit::Within(1.0, 1e4),
        )?;
        let keys: Vec<&'static str> = if self.keys.is_empty() {
            PARAMETERS.iter().map(|p| p.key).collect()
        } else {
            self.keys
                .iter()
                .map(|k| Parameter::lookup(k).map(|p| p.key))
                .collect::<Result<_>>()?
        };
        let g = Geometry::new(d)?;
        let model = AeroModel::new(&g, d);
        let air = us76(self.altitude)?;
        let mut c = FlowCondition::new(self.mach, self.alpha, self.elevator);
        c.speed = self.mach * air.speed_of_sound;
        let fs = Freestream {
            mach: self.mach,
            pressure: air.pressure,
            temperature: air.temperature,
        };
        let thermal = ThermalModel::from_description(d)?.with_fixed_wall(self.wall_temperature);
        let viscous = self.viscous.then_some((&fs, &thermal));
        let tangents = Geometry::tangents(d, &keys)?;
        let cg = cg_tangents(d, &keys);
        let reference = model.reference();
        let batch = tangents
            .iter()
            .map(|t| {
                t.as_ref()
                    .ok()
                    .map(|t| model.batch_tangent(&t.panels))
                    .transpose()
            })
            .collect::<Result<Vec<_>>>()?;
        // Four directions a pass; a parameter whose mesh derivative does not exist rides
        // along with zero seeds and is reported as such.
        let mut rows = Vec::with_capacity(keys.len());
        let mut base = None;
        let indices: Vec<usize> = (0..keys.len()).collect();
        for chunk in indices.chunks(kernel::N) {
            let mut seeds = kernel::Seeds::default();
            for (j, &i) in chunk.iter().enumerate() {
                if let (Ok(t), Some(b)) = (&tangents[i], &batch[i]) {
                    seeds.geometry[j] = Some(b);
                    seeds.hinge[j] = t.hinge;
                }
                seeds.moment[j] = [cg[i].0, 0.0, cg[i].1];
            }
            let (k, _, dk) = model
                .evaluate_tangent(&c, viscous, None, &[], &seeds)?
                .ok_or(Error::Unsupported {
                    what: "a geometric sensitivity with a radiative wall",
                })?;
            for (j, &i) in chunk.iter().enumerate() {
                let p = Parameter::by_key(keys[i]).expect("checked above");
                let t = &dk[j];
                let (mut dcl, mut dcd, mut dcm, mut dca, mut dcn) = (t.cl, t.cd, t.cm, t.ca, t.cn);
                match p.key {
                    "reference.area" => {
                        let s = reference.area;
                        (dcl, dcd, dcm, dca, dcn) =
                            (-k.cl / s, -k.cd / s, -k.cm / s, -k.ca / s, -k.cn / s);
                    }
                    "reference.chord" => dcm = -k.cm / reference.length,
                    _ => {}
                }
                let ld = (dcl * k.cd - k.cl * dcd) / (k.cd * k.cd);
                let (ok, why) = match &tangents[i] {
                    Ok(_) => (true, None),
                    Err(e) => (false, Some(e.to_string())),
                };
                let some = |x: f64| ok.then_some(x);
                rows.push(CoefficientSensitivity {
                    key: p.key,
                    unit: p.unit,
                    field: p.field,
                    value: p.get(d),
                    cl: some(dcl),
                    cd: some(dcd),
                    cm: some(dcm),
                    ca: some(dca),
                    cn: some(dcn),
                    lift_to_drag: some(ld),
                    not_differentiable: why,
                });
            }
            base = Some(k);
        }
        let k = base.expect("at least one parameter");
        Ok(GeometricSensitivity {
            mach: self.mach,
            altitude_m: self.altitude,
            alpha: self.alpha,
            elevator: self.elevator,
            viscous: self.viscous,
            cl: k.cl,
            cd: k.cd,
            cm: k.cm,
            ca: k.ca,
            cn: k.cn,
            lift_to_drag: k.cl / k.cd,
            parameters: rows,
        })
    }
}

/// d(x_cg, z_cg)/dp for each key, from the mass model in dual numbers.
fn cg_tangents(d: &Description, keys: &[&'static str]) -> Vec<(f64, f64)> {
    const D: usize = 8;
    let mut out = Vec::with_capacity(keys.len());
    for chunk in keys.chunks(D) {
        let m = Distribution::seeded(d, &Directions::<D> { keys: chunk }).properties();
        let (x, z) = (parts(&m.x_cg), parts(&m.z_cg));
        out.extend((0..chunk.len()).map(|j| (x[j], z[j])));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check: central differences of full re-meshes (geometry, mass, panel model
    /// rebuilt) of C_L, C_D, C_m, inviscid and viscous, at Mach 8 with the elevator deflected,
    /// for every parameter: to 1e-6 of the largest derivative of each coefficient.
    #[test]
    fn validate_coefficient_sensitivities_against_central_differences() {
        let d = Description::default_vehicle();
        for viscous in [false, true] {
            let request = GeometricSensitivityRequest {
                mach: 8.0,
                altitude: 25_000.0,
                alpha: 2f64.to_radians(),
                elevator: 5f64.to_radians(),
                viscous,
                wall_temperature: 310.15,
                keys: vec![],
            };
            let s = request.run(&d).unwrap();
            let at = |e: &Description| {
                let g = Geometry::new(e).unwrap();
                let model = AeroModel::new(&g, e);
                let air = us76(request.altitude).unwrap();
                let mut c = FlowCondition::new(8.0, request.alpha, request.elevator);
                c.speed = 8.0 * air.speed_of_sound;
                let fs = Freestream {
                    mach: 8.0,
                    pressure: air.pressure,
                    temperature: air.temperature,
                };
                let th = ThermalModel::from_description(e)
                    .unwrap()
                    .with_fixed_wall(310.15);
                let k = if viscous {
                    model.evaluate_viscous(&c, &fs, &th, None, &[]).unwrap().0
                } else {
                    model.evaluate(&c, None).unwrap()
                };
                [k.cl, k.cd, k.cm]
            };
            let fd: Vec<Option<[f64; 3]>> = s
                .parameters
                .iter()
                .map(|row| {
                    row.cl?;
                    let p = Parameter::by_key(row.key).unwrap();
                    let h = 1e-5 * row.value.abs().max(1e-2);
                    let shifted = |x: f64| {
                        let mut e = d.clone();
                        p.set(&mut e, x);
                        at(&e)
                    };
                    let (a, b) = (shifted(row.value + h), shifted(row.value - h));
                    Some(std::array::from_fn(|q| (a[q] - b[q]) / (2.0 * h)))
                })
                .collect();
            for q in 0..3 {
                let exact = |row: &CoefficientSensitivity| [row.cl, row.cd, row.cm][q];
                // Per unit of each parameter; scaled by the parameter to compare across them.
                let scale = s
                    .parameters
                    .iter()
                    .filter_map(|r| exact(r).map(|x| (x * r.value).abs()))
                    .fold(0.0, f64::max);
                for (row, fd) in s.parameters.iter().zip(&fd) {
                    let (Some(e), Some(f)) = (exact(row), fd) else {
                        continue;
                    };
                    let err = ((e - f[q]) * row.value.abs().max(1e-2)).abs();
                    assert!(
                        err <= 1e-6 * scale,
                        "viscous {viscous}, {} d{}: exact {e:e}, central difference {:e}",
                        row.key,
                        ["CL", "CD", "Cm"][q],
                        f[q]
                    );
                }
            }
            let row = |k: &str| s.parameters.iter().find(|r| r.key == k).unwrap();
            assert!(row("wing.x_te").not_differentiable.is_some());
            // A larger reference area divides every coefficient.
            assert_eq!(row("reference.area").cl, Some(-s.cl / d.reference.area));
        }
    }
}
