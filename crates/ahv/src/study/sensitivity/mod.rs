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

use std::fmt::Write as _;

use serde::Serialize;

use crate::aero::{AeroModel, FlowCondition, kernel};
use crate::atmosphere::us76;
use crate::description::Description;
use crate::error::{Error, Limit, Result, check};
use crate::geometry::Geometry;
use crate::mass::Distribution;
use crate::parameters::{Directions, PARAMETERS, Parameter, parts};
use crate::thermal::{Freestream, ThermalModel};

pub mod design;
pub mod mesh;
pub mod poles;
pub mod trim;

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
    /// Fuel equivalence ratio δT for the thrust coefficient C_T (the rigid engine at this
    /// α, no bending); `None` leaves C_T out.
    pub fer: Option<f64>,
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
    /// dC_T/dp, with a δT.
    #[serde(rename = "dCT", skip_serializing_if = "Option::is_none")]
    pub ct: Option<f64>,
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
    /// δT of C_T, if asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fer: Option<f64>,
    /// The engine's thrust coefficient C_T at δT (eq. 35 over q∞S), if asked.
    #[serde(rename = "CT", skip_serializing_if = "Option::is_none")]
    pub ct: Option<f64>,
    /// One row per parameter, in request order.
    pub parameters: Vec<CoefficientSensitivity>,
}

/// A vehicle with its exact derivatives with respect to its parameters — the geometry's
/// ([`Geometry::tangents_of`]) in the panel kernel's order and the c.g.'s from the mass
/// model — built once, for the coefficients' sensitivities at any number of conditions
/// ([`GeometricSensitivityRequest::run_with`]).
pub struct VehicleTangents {
    description: Description,
    geometry: Geometry,
    model: AeroModel,
    seeded: Seeded,
}

impl VehicleTangents {
    /// The derivatives of `d` with respect to `keys` ([`Parameter::key`]; empty for all of
    /// [`PARAMETERS`]).
    ///
    /// # Errors
    /// An invalid description, an unknown or repeated key.
    pub fn new(d: &Description, keys: &[String]) -> Result<VehicleTangents> {
        let keys = resolve(keys)?;
        let geometry = Geometry::new(d)?;
        let model = AeroModel::new(&geometry, d);
        let seeded = Seeded::new(d, &geometry, &model, &keys)?;
        Ok(VehicleTangents {
            description: d.clone(),
            geometry,
            model,
            seeded,
        })
    }

    /// The parameters, in order.
    pub fn keys(&self) -> &[&'static str] {
        &self.seeded.keys
    }
}

impl GeometricSensitivityRequest {
    /// The coefficients and their exact derivatives.
    ///
    /// # Errors
    /// An invalid description, an unknown or repeated key; a condition outside the methods'
    /// validity; a wall temperature outside [1, 10⁴] K.
    pub fn run(&self, d: &Description) -> Result<GeometricSensitivity> {
        // Before the vehicle's derivatives are built (tens of ms), not after.
        self.check()?;
        self.run_with(&VehicleTangents::new(d, &self.keys)?)
    }

    fn check(&self) -> Result<()> {
        check(
            "wall temperature (K)",
            self.wall_temperature,
            Limit::Within(1.0, 1e4),
        )
    }

    /// [`GeometricSensitivityRequest::run`] on a vehicle's derivatives built beforehand: the
    /// per-condition part alone.
    ///
    /// # Errors
    /// As [`GeometricSensitivityRequest::run`]; [`Error::Unsupported`] when the request
    /// names parameters other than the tangents' (empty `keys` take the tangents').
    pub fn run_with(&self, tangents: &VehicleTangents) -> Result<GeometricSensitivity> {
        self.check()?;
        if !self.keys.is_empty() && resolve(&self.keys)? != tangents.seeded.keys {
            return Err(Error::Unsupported {
                what: "a sensitivity request whose parameters differ from its tangents'",
            });
        }
        let VehicleTangents {
            description: d,
            geometry: g,
            model,
            seeded,
        } = tangents;
        let keys = &seeded.keys;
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
        let (k, dk) = seeded.coefficients(model, &c, viscous)?;
        // C_T: the engine at this condition, and in dual numbers along each parameter.
        let thrust = match self.fer {
            Some(fer) => {
                let engine = crate::propulsion::Engine::new(g, d);
                let at = |e: &crate::propulsion::Engine<num_dual::Dual64>| {
                    let cst = num_dual::Dual64::from;
                    e.evaluate(
                        cst(self.mach),
                        cst(air.pressure),
                        cst(air.temperature),
                        cst(self.alpha),
                        cst(fer),
                        cst(0.0),
                    )
                    .map(|r| r.ct)
                };
                let ct = engine
                    .evaluate(
                        self.mach,
                        air.pressure,
                        air.temperature,
                        self.alpha,
                        fer,
                        0.0,
                    )?
                    .ct;
                let slopes = keys
                    .iter()
                    .zip(&seeded.tangents)
                    .map(|(&key, t)| match t {
                        Ok(t) => {
                            let seed = crate::parameters::Along { key: Some(key) };
                            at(&trim::seeded_engine(g, &engine, t, d, &seed)).map(|x| Some(x.eps))
                        }
                        Err(_) => Ok(None),
                    })
                    .collect::<Result<Vec<_>>>()?;
                Some((ct, slopes))
            }
            None => None,
        };
        let rows = keys
            .iter()
            .zip(&dk)
            .zip(&seeded.tangents)
            .enumerate()
            .map(|(i, ((key, t), tangent))| {
                let p = Parameter::lookup(key).expect("resolved above");
                let ld = (t.cl * k.cd - k.cl * t.cd) / (k.cd * k.cd);
                let why = tangent.as_ref().err().map(ToString::to_string);
                let some = |x: f64| why.is_none().then_some(x);
                CoefficientSensitivity {
                    key: p.key,
                    unit: p.unit,
                    field: p.field,
                    value: p.get(d),
                    cl: some(t.cl),
                    cd: some(t.cd),
                    cm: some(t.cm),
                    ca: some(t.ca),
                    cn: some(t.cn),
                    lift_to_drag: some(ld),
                    ct: thrust.as_ref().and_then(|(_, slopes)| slopes[i]),
                    not_differentiable: why,
                }
            })
            .collect();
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
            fer: self.fer,
            ct: thrust.map(|(ct, _)| ct),
            parameters: rows,
        })
    }
}

/// The rows as CSV: key, unit, value, the derivatives (empty where they do not exist), and
/// why not (`ahv sensitivity --geometry --csv`).
pub fn to_csv(s: &GeometricSensitivity) -> String {
    let mut out = String::from("key,unit,value,dCL,dCD,dCm,dCA,dCN,dLD,dCT,not_differentiable\n");
    for r in &s.parameters {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},\"{}\"",
            r.key,
            r.unit,
            r.value,
            cell(r.cl),
            cell(r.cd),
            cell(r.cm),
            cell(r.ca),
            cell(r.cn),
            cell(r.lift_to_drag),
            cell(r.ct),
            r.not_differentiable
                .as_deref()
                .unwrap_or("")
                .replace('"', "'")
        );
    }
    out
}

/// A derivative as a CSV cell: empty where it does not exist.
pub(crate) fn cell(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v:.6e}"))
}

/// The keys asked for, or all of [`PARAMETERS`] for none.
///
/// # Errors
/// [`Error::UnknownParameter`]; [`Error::RepeatedParameter`] for a key given twice (each
/// direction of a pass is seeded by its key).
fn resolve(keys: &[String]) -> Result<Vec<&'static str>> {
    if keys.is_empty() {
        return Ok(PARAMETERS.iter().map(|p| p.key).collect());
    }
    let mut out: Vec<&'static str> = Vec::with_capacity(keys.len());
    for k in keys {
        let key = Parameter::lookup(k)?.key;
        if out.contains(&key) {
            return Err(Error::RepeatedParameter { key: key.into() });
        }
        out.push(key);
    }
    Ok(out)
}

/// The vehicle's derivatives with respect to its parameters, ready to seed the kernel.
pub(crate) struct Seeded {
    pub(crate) keys: Vec<&'static str>,
    /// Per key: the geometry's derivatives, or why they do not exist.
    pub(crate) tangents: Vec<Result<crate::geometry::GeometryTangent>>,
    batch: Vec<Option<kernel::BatchTangent>>,
    /// Per key: d(x_cg, z_cg).
    cg: Vec<(f64, f64)>,
}

impl Seeded {
    /// The derivatives of `g` (the geometry of `d`, undeflected) and `model` (its panel model)
    /// with respect to `keys`.
    pub(crate) fn new(
        d: &Description,
        g: &Geometry,
        model: &AeroModel,
        keys: &[&'static str],
    ) -> Result<Seeded> {
        let tangents = g.tangents_of(d, keys)?;
        let batch = tangents
            .iter()
            .map(|t| {
                t.as_ref()
                    .ok()
                    .map(|t| model.batch_tangent(&t.panels))
                    .transpose()
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Seeded {
            keys: keys.to_vec(),
            tangents,
            batch,
            cg: cg_tangents(d, keys),
        })
    }

    /// Seeds direction `j` of a kernel pass with parameter `i` (its geometry, hinge, c.g.).
    pub(crate) fn seed<'s>(&'s self, seeds: &mut kernel::Seeds<'s>, j: usize, i: usize) {
        if let (Ok(t), Some(b)) = (&self.tangents[i], &self.batch[i]) {
            seeds.geometry[j] = Some(b);
            seeds.hinge[j] = t.hinge;
        }
        seeds.moment[j] = [self.cg[i].0, 0.0, self.cg[i].1];
    }

    /// The coefficients at `c` and their derivatives with respect to every key: one reverse
    /// pass of the kernel ([`AeroModel::geometric_gradient`]) and a dot product per key with
    /// its panel tangent (a parameter whose mesh derivative does not exist keeps only its
    /// c.g.'s); the reference area and chord enter as `∂C/∂S = −C/S`, `∂C_m/∂c̄ = −C_m/c̄`.
    ///
    /// # Errors
    /// A condition outside the methods' validity; [`Error::Unsupported`] with a radiative
    /// wall.
    pub(crate) fn coefficients(
        &self,
        model: &AeroModel,
        c: &FlowCondition<f64>,
        viscous: Option<(&Freestream<f64>, &ThermalModel)>,
    ) -> Result<(crate::aero::Coefficients<f64>, Vec<CoefficientTangent>)> {
        let gradient = model
            .geometric_gradient(c, viscous)?
            .ok_or(Error::Unsupported {
                what: "a geometric sensitivity with a radiative wall",
            })?;
        let k = match viscous {
            Some((fs, thermal)) => model.evaluate_viscous(c, fs, thermal, None, &[])?.0,
            None => model.evaluate(c, None)?,
        };
        let directions: Vec<_> = (0..self.keys.len())
            .map(|i| {
                let (hinge, moved) = match (&self.tangents[i], &self.batch[i]) {
                    (Ok(t), Some(b)) => (t.hinge, Some(b)),
                    _ => ((0.0, 0.0), None),
                };
                (moved, hinge, [self.cg[i].0, 0.0, self.cg[i].1])
            })
            .collect();
        let reference = model.reference();
        let (s, l) = (reference.area, reference.length);
        let out = self
            .keys
            .iter()
            .zip(coefficient_tangents(
                model,
                c,
                &gradient.along(&directions),
            )?)
            .map(|(key, t)| match *key {
                "reference.area" => CoefficientTangent {
                    cl: -k.cl / s,
                    cd: -k.cd / s,
                    cm: -k.cm / s,
                    ca: -k.ca / s,
                    cn: -k.cn / s,
                },
                "reference.chord" => CoefficientTangent { cm: -k.cm / l, ..t },
                _ => t,
            })
            .collect();
        Ok((k, out))
    }

    /// [`Seeded::coefficients`] by forward tangent passes of the kernel, four keys a pass
    /// (a parameter whose mesh derivative does not exist rides along with zero seeds): the
    /// tests' reference for the reverse form.
    #[cfg(test)]
    pub(crate) fn coefficients_forward(
        &self,
        model: &AeroModel,
        c: &FlowCondition<f64>,
        viscous: Option<(&Freestream<f64>, &ThermalModel)>,
    ) -> Result<(crate::aero::Coefficients<f64>, Vec<CoefficientTangent>)> {
        let reference = model.reference();
        let mut out = Vec::with_capacity(self.keys.len());
        let mut base = None;
        let indices: Vec<usize> = (0..self.keys.len()).collect();
        for chunk in indices.chunks(kernel::N) {
            let mut seeds = kernel::Seeds::default();
            for (j, &i) in chunk.iter().enumerate() {
                self.seed(&mut seeds, j, i);
            }
            let (k, _, dk) = model
                .evaluate_tangent(c, viscous, None, &[], &seeds)?
                .ok_or(Error::Unsupported {
                    what: "a geometric sensitivity with a radiative wall",
                })?;
            for (&i, t) in chunk.iter().zip(dk) {
                let mut t = CoefficientTangent {
                    cl: t.cl,
                    cd: t.cd,
                    cm: t.cm,
                    ca: t.ca,
                    cn: t.cn,
                };
                match self.keys[i] {
                    "reference.area" => {
                        let s = reference.area;
                        t = CoefficientTangent {
                            cl: -k.cl / s,
                            cd: -k.cd / s,
                            cm: -k.cm / s,
                            ca: -k.ca / s,
                            cn: -k.cn / s,
                        };
                    }
                    "reference.chord" => t.cm = -k.cm / reference.length,
                    _ => {}
                }
                out.push(t);
            }
            base = Some(k);
        }
        let k = match (base, viscous) {
            (Some(k), _) => k,
            (None, Some((fs, thermal))) => model.evaluate_viscous(c, fs, thermal, None, &[])?.0,
            (None, None) => model.evaluate(c, None)?,
        };
        Ok((k, out))
    }
}

/// The derivatives of the rigid coefficients along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CoefficientTangent {
    pub(crate) cl: f64,
    pub(crate) cd: f64,
    pub(crate) cm: f64,
    pub(crate) ca: f64,
    pub(crate) cn: f64,
}

/// The coefficients' derivatives from the body-axis d(F_x, F_z, M_y) (per unit dynamic
/// pressure) at α of `c`, normalised by `model`'s reference (fixed).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite derivative (a defect).
pub(crate) fn coefficient_tangents(
    model: &AeroModel,
    c: &FlowCondition<f64>,
    forces: &[[f64; 3]],
) -> Result<Vec<CoefficientTangent>> {
    let reference = model.reference();
    let (s, l) = (reference.area, reference.length);
    let (sa, ca) = c.alpha.sin_cos();
    forces
        .iter()
        .map(|&[fx, fz, my]| {
            let (fa, fn_) = (fx / s, fz / s);
            let t = CoefficientTangent {
                cl: fn_ * ca - fa * sa,
                cd: fn_ * sa + fa * ca,
                cm: my / (s * l),
                ca: fa,
                cn: fn_,
            };
            if [t.cl, t.cd, t.cm, t.ca, t.cn].iter().all(|x| x.is_finite()) {
                Ok(t)
            } else {
                Err(Error::NonFinite {
                    quantity: "exact derivative",
                })
            }
        })
        .collect()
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

    /// The reverse form (one gradient pass, a dot product per parameter) against the
    /// kernel's forward tangent passes, which the central-difference test below checks:
    /// every parameter, inviscid and viscous, elevator deflected, with and without sideslip,
    /// to 1e-12 of each coefficient's largest |p ∂C/∂p| (rounding only).
    #[test]
    fn reverse_form_equals_the_forward_tangent_passes() {
        let d = Description::default_vehicle();
        let g = Geometry::new(&d).unwrap();
        let model = AeroModel::new(&g, &d);
        let keys: Vec<&'static str> = PARAMETERS.iter().map(|p| p.key).collect();
        let seeded = Seeded::new(&d, &g, &model, &keys).unwrap();
        let air = us76(25_000.0).unwrap();
        let fs = Freestream {
            mach: 8.0,
            pressure: air.pressure,
            temperature: air.temperature,
        };
        let thermal = ThermalModel::from_description(&d)
            .unwrap()
            .with_fixed_wall(310.15);
        for viscous in [false, true] {
            for (alpha, elevator, sideslip) in [(2.0, 5.0, 0.0), (-3.0, -8.0, 2.0), (6.0, 0.0, 0.0)]
            {
                let f = f64::to_radians;
                let mut c = FlowCondition::new(8.0, f(alpha), f(elevator));
                c.sideslip = f(sideslip);
                c.speed = 8.0 * air.speed_of_sound;
                let v = viscous.then_some((&fs, &thermal));
                let (k, reverse) = seeded.coefficients(&model, &c, v).unwrap();
                let (k0, forward) = seeded.coefficients_forward(&model, &c, v).unwrap();
                assert!((k.cl - k0.cl).abs() <= 1e-12 * k0.cl.abs().max(1e-3));
                let value = |i: usize| Parameter::lookup(keys[i]).unwrap().get(&d).abs().max(1e-2);
                type Of = fn(&CoefficientTangent) -> f64;
                let of: [(&str, Of); 5] = [
                    ("CL", |t| t.cl),
                    ("CD", |t| t.cd),
                    ("Cm", |t| t.cm),
                    ("CA", |t| t.ca),
                    ("CN", |t| t.cn),
                ];
                for (name, q) in of {
                    let scale = (0..keys.len())
                        .map(|i| (q(&forward[i]) * value(i)).abs())
                        .fold(0.0, f64::max);
                    for i in 0..keys.len() {
                        let (r, fw) = (q(&reverse[i]), q(&forward[i]));
                        assert!(
                            ((r - fw) * value(i)).abs() <= 1e-12 * scale,
                            "viscous {viscous}, α {alpha}, δe {elevator}, β {sideslip}: \
                             d{name}/d {}: reverse {r:e}, forward {fw:e}",
                            keys[i]
                        );
                    }
                }
            }
        }
    }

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
                fer: Some(0.3),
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
                let ct = crate::propulsion::Engine::new(&g, e)
                    .evaluate(8.0, air.pressure, air.temperature, request.alpha, 0.3, 0.0)
                    .unwrap()
                    .ct;
                [k.cl, k.cd, k.cm, ct]
            };
            let fd: Vec<Option<[f64; 4]>> = s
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
            for q in 0..4 {
                let exact = |row: &CoefficientSensitivity| [row.cl, row.cd, row.cm, row.ct][q];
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
                        ["CL", "CD", "Cm", "CT"][q],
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
