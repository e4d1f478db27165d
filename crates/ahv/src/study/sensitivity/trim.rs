//! Trim sensitivities: how the trimmed α, δe, δT, static bending η and L/D of level cruise
//! move with every vehicle parameter, by the implicit-function theorem at the trim
//! (`docs/sensitivity.md`).
//!
//! The trim solves `r(z; p) = 0` for `z = (α, δe, δT, η)` with `r = (V̇, α̇, Q̇, η̈)` of paper
//! eq. 38 at γ = 0, Q = 0, η̇ = 0 (θ = α). At the solution
//!
//! `dz/dp = −(∂r/∂z)⁻¹ ∂r/∂p`,
//!
//! both exact. `∂r/∂z` is the coupled vehicle's own Jacobian (its tangent pass). `∂r/∂p` at
//! the trimmed state: the panel kernel's tangent pass along every parameter (geometry, hinge,
//! c.g., as the coefficients above) with the elevator's section rotation at the moved hinge; the
//! engine in dual numbers (flow path, external-nozzle panels, reference, c.g. and the nose's
//! section rotation, [`crate::propulsion::Engine::seeded`]); the generalised forces with the
//! mode shapes' change; and the mass model's `dm`, `dI_yy` in
//! `V̇ = (T cos α − D)/m − g sin γ`, `α̇ = Q − (L + T sin α)/(mV) + g cos γ / V`,
//! `Q̇ = M/I_yy`. A uniform beam's mass-normalised modes are `φ̂(x) = M_d^{−1/2} F(x/L)`
//! (Meirovitch, *Fundamentals of Vibrations*, §8.10: the free–free modes of a uniform beam),
//! so at a station x that moves by dx
//!
//! `dφ̂ = φ̂′ dx − (x/L) φ̂′ dL − φ̂/(2M_d) dM_d`,
//! `dφ̂′ = φ̂″ dx − (φ̂′/L + (x/L) φ̂″) dL − φ̂′/(2M_d) dM_d`.
//!
//! L/D's derivative follows as `∂(L/D)/∂p + ∂(L/D)/∂z · dz/dp`.

use nalgebra::{DMatrix, DVector};
use num_dual::Dual64;
use serde::Serialize;

use std::fmt::Write as _;

use super::{Seeded, cell, resolve};
use crate::aero::{FlowCondition, kernel};
use crate::atmosphere::us76;
use crate::description::Description;
use crate::error::{Error, Limit, Result, check};
use crate::geometry::{FlowPath, Geometry};
use crate::mass::Distribution;
use crate::model::{Forces, Model, equations_of_motion, index};
use crate::parameters::{Along, Parameter, Seed};
use crate::propulsion::Engine;
use crate::thermal::{Freestream, ThermalModel};
use crate::vehicle::{Options, Vehicle};

/// The trim's derivatives at a Mach number and altitude.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimSensitivityRequest {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// Bending modes in static equilibrium (1–20).
    pub modes: usize,
    /// Skin friction, the wall at the structural temperature.
    pub viscous: bool,
    /// Structural (and wall) temperature (K).
    pub structure_temperature: f64,
    /// The engine's operating limits (dynamic pressure, mass flow) bound the trim.
    pub engine_limits: bool,
    /// The parameters ([`Parameter::key`]); empty for all.
    pub keys: Vec<String>,
}

/// The trim's derivatives with respect to one parameter, per unit of the parameter as the
/// vehicle file writes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimParameterSensitivity {
    /// The parameter.
    pub key: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// What it shapes.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// dα/dp (rad per unit).
    #[serde(rename = "dalpha_deg", serialize_with = "deg_option")]
    pub alpha: Option<f64>,
    /// dδe/dp (rad per unit).
    #[serde(rename = "delevator_deg", serialize_with = "deg_option")]
    pub elevator: Option<f64>,
    /// dδT/dp.
    #[serde(rename = "dfer")]
    pub fer: Option<f64>,
    /// dη_i/dp.
    #[serde(rename = "deta")]
    pub eta: Option<Vec<f64>>,
    /// d(L/D)/dp at the trim.
    #[serde(rename = "dLD")]
    pub lift_to_drag: Option<f64>,
    /// Why the derivatives are not given, if they are not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unavailable: Option<String>,
}

fn deg_option<S: serde::Serializer>(x: &Option<f64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    match x {
        Some(v) => s.serialize_some(&v.to_degrees()),
        None => s.serialize_none(),
    }
}

/// The trim and its derivatives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimSensitivity {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// Skin friction included.
    pub viscous: bool,
    /// Trim α (rad).
    #[serde(rename = "alpha_deg", serialize_with = "crate::study::deg")]
    pub alpha: f64,
    /// Trim δe (rad).
    #[serde(rename = "elevator_deg", serialize_with = "crate::study::deg")]
    pub elevator: f64,
    /// Trim δT.
    pub fer: f64,
    /// Static modal displacements.
    pub eta: Vec<f64>,
    /// L/D at the trim.
    pub lift_to_drag: f64,
    /// One row per parameter, in request order.
    pub parameters: Vec<TrimParameterSensitivity>,
}

/// The parameters the modes' shape derivative is not built for (the beam's mass distribution
/// beyond its total and length).
const MODE_SHAPE_UNBUILT: &[&str] = &["mass.taper"];

impl TrimSensitivityRequest {
    /// The coupled vehicle's trim and its exact derivatives.
    ///
    /// # Errors
    /// An invalid description or unknown key; the trim's errors ([`Error::TrimNotFound`]);
    /// [`Error::Unsupported`] for a vehicle whose beam is not uniform (a tapered mass or point
    /// masses: the modes' shape derivatives are not built); a structural temperature outside
    /// [1, 10⁴] K.
    pub fn run(&self, d: &Description) -> Result<TrimSensitivity> {
        self.solve(d).map(|(s, _, _)| s)
    }

    /// The equivalent `ahv sensitivity --geometry --of <of>` command (`trim`, `poles`,
    /// `design`); `extra` words after the physics.
    pub fn command_line(&self, of: &str, extra: &[String], vehicle: Option<&str>) -> String {
        let on = |b: bool| if b { "on" } else { "off" }.to_string();
        let mut w: Vec<String> = vec![
            "sensitivity".into(),
            "--geometry".into(),
            "--of".into(),
            of.into(),
            "--mach".into(),
            self.mach.to_string(),
            "--altitude".into(),
            self.altitude.to_string(),
            "--modes".into(),
            self.modes.to_string(),
            "--viscous".into(),
            on(self.viscous),
            "--structure-temperature".into(),
            self.structure_temperature.to_string(),
            "--engine-limits".into(),
            on(self.engine_limits),
        ];
        if !self.keys.is_empty() {
            w.extend(["--parameters".into(), self.keys.join(",")]);
        }
        w.extend(extra.iter().cloned());
        crate::study::command(w, vehicle)
    }

    /// The coupled vehicle of this request's physics.
    pub(crate) fn vehicle(&self, d: &Description) -> Result<Vehicle> {
        let options = Options::default()
            .with_modes(self.modes)
            .with_viscous(self.viscous)
            .with_structure_temperature(self.structure_temperature);
        let vehicle = Vehicle::new(d, options)?;
        Ok(if self.engine_limits {
            vehicle
        } else {
            vehicle.without_engine_limits()
        })
    }

    /// [`TrimSensitivityRequest::run`], with the vehicle and its trim.
    pub(crate) fn solve(
        &self,
        d: &Description,
    ) -> Result<(TrimSensitivity, Vehicle, crate::trim::Trim)> {
        check(
            "structural temperature (K)",
            self.structure_temperature,
            Limit::Within(1.0, 1e4),
        )?;
        if !Distribution::of(d).is_uniform() {
            return Err(Error::Unsupported {
                what: "a trim sensitivity of a vehicle with a tapered mass or point masses \
                       (the modes' shape derivatives)",
            });
        }
        let keys = resolve(&self.keys)?;
        let vehicle = self.vehicle(d)?;
        let t = crate::trim::trim(&vehicle, self.mach, self.altitude)?;
        let x = t.state.clone();
        let u = [t.elevator, t.fer];
        let n = self.modes;
        // The unknowns z = (α with θ, δe, δT, η) and the residual rows (V̇, α̇, Q̇, η̈).
        let rows: Vec<usize> = [index::V, index::ALPHA, index::Q]
            .into_iter()
            .chain((0..n).map(|i| index::RIGID + n + i))
            .collect();
        let unknowns: Vec<(Vec<f64>, [f64; 2])> = (0..3 + n)
            .map(|k| {
                let mut dx = vec![0.0; x.len()];
                let mut du = [0.0; 2];
                match k {
                    0 => (dx[index::ALPHA], dx[index::THETA]) = (1.0, 1.0),
                    1 => du[0] = 1.0,
                    2 => du[1] = 1.0,
                    _ => dx[index::RIGID + k - 3] = 1.0,
                }
                (dx, du)
            })
            .collect();
        let (_, columns) = vehicle.derivatives_along(&x, &u, &unknowns)?;
        let m = 3 + n;
        let jacobian = DMatrix::from_fn(m, m, |r, c| columns[c][rows[r]]);
        // L/D along the unknowns, by dual numbers through the vehicle's own forces.
        let ld_z = DVector::from_iterator(
            m,
            unknowns
                .iter()
                .map(|(dx, du)| {
                    let xd: Vec<Dual64> =
                        x.iter().zip(dx).map(|(&v, &e)| Dual64::new(v, e)).collect();
                    let ud = [Dual64::new(u[0], du[0]), Dual64::new(u[1], du[1])];
                    vehicle.forces(&xd, &ud).map(|f| (f.lift / f.drag).eps)
                })
                .collect::<Result<Vec<_>>>()?,
        );
        let lu = jacobian.lu();
        if !lu.is_invertible() {
            return Err(Error::NotDifferentiable {
                quantity: "the trim",
                reason: "its Jacobian ∂(V̇, α̇, Q̇, η̈)/∂(α, δe, δT, η) is singular here".into(),
            });
        }
        let partials = ParameterPartials::new(d, &vehicle, &x, &u, &keys)?;
        let base = vehicle.forces(&x, &u)?;
        let mut out = Vec::with_capacity(keys.len());
        for (i, key) in keys.iter().enumerate() {
            let p = Parameter::lookup(key).expect("resolved above");
            let why = if MODE_SHAPE_UNBUILT.contains(key) {
                Some(format!(
                    "not provided: the modes' shape derivative with respect to {key} (a \
                     non-uniform beam's Ritz modes) is not built"
                ))
            } else {
                partials.tangents.tangents[i]
                    .as_ref()
                    .err()
                    .map(ToString::to_string)
            };
            let row = match why {
                Some(why) => TrimParameterSensitivity {
                    key: p.key,
                    unit: p.unit,
                    field: p.field,
                    value: p.get(d),
                    alpha: None,
                    elevator: None,
                    fer: None,
                    eta: None,
                    lift_to_drag: None,
                    unavailable: Some(why),
                },
                None => {
                    let (rates, ld_p) = partials.along(i)?;
                    let rhs = -DVector::from_iterator(m, rows.iter().map(|&r| rates[r]));
                    let dz = lu.solve(&rhs).ok_or(Error::NonFinite {
                        quantity: "trim sensitivity",
                    })?;
                    TrimParameterSensitivity {
                        key: p.key,
                        unit: p.unit,
                        field: p.field,
                        value: p.get(d),
                        alpha: Some(dz[0]),
                        elevator: Some(dz[1]),
                        fer: Some(dz[2]),
                        eta: Some(dz.iter().skip(3).copied().collect()),
                        lift_to_drag: Some(ld_p + ld_z.dot(&dz)),
                        unavailable: None,
                    }
                }
            };
            out.push(row);
        }
        let s = TrimSensitivity {
            mach: t.mach,
            altitude_m: t.altitude,
            viscous: self.viscous,
            alpha: t.alpha,
            elevator: t.elevator,
            fer: t.fer,
            eta: t.eta.clone(),
            lift_to_drag: base.lift / base.drag,
            parameters: out,
        };
        Ok((s, vehicle, t))
    }
}

/// ẋ's and L/D's partial derivatives with respect to the parameters at a fixed state.
struct ParameterPartials<'a> {
    d: &'a Description,
    vehicle: &'a Vehicle,
    x: &'a [f64],
    u: [f64; 2],
    keys: Vec<&'static str>,
    tangents: Seeded,
    geometry: Geometry,
    /// Per key (batch of four): the coefficients' and modal forces' tangents, the elevator's
    /// and the nose's section-rotation changes, the modes' change at the nozzle panels.
    aero: Vec<AeroPartial>,
    base: crate::aero::Coefficients<f64>,
    base_modal: Vec<f64>,
    /// The freestream at the state.
    air: crate::atmosphere::AtmosphereState<f64>,
}

#[derive(Debug, Clone, Default)]
struct AeroPartial {
    cl: f64,
    cd: f64,
    cm: f64,
    /// d(Σ f_z φ̂_i)/dp / S: the forces' change and the modes' change.
    modal: Vec<f64>,
    /// d(nose section rotation)/dp.
    turn: f64,
    /// The modes' change at the external-nozzle panels, one row per mode.
    nozzle_modes: Vec<Vec<f64>>,
}

impl<'a> ParameterPartials<'a> {
    fn new(
        d: &'a Description,
        vehicle: &'a Vehicle,
        x: &'a [f64],
        u: &[f64; 2],
        keys: &[&'static str],
    ) -> Result<ParameterPartials<'a>> {
        let model = vehicle.aero();
        let geometry = Geometry::new(d)?;
        let tangents = Seeded::new(d, &geometry, model, keys)?;
        let beam = vehicle.beam();
        let n = beam.modes.len();
        let eta = &x[index::RIGID..index::RIGID + n];
        let air = us76(x[index::H])?;
        let v = x[index::V];
        let mach = v / air.speed_of_sound;
        let hinge = geometry.elevator.hinge_x;
        let mut c = FlowCondition::new(
            mach,
            x[index::ALPHA],
            u[0] + beam.section_rotation(hinge, eta),
        );
        c.speed = v;
        let fs = Freestream {
            mach,
            pressure: air.pressure,
            temperature: air.temperature,
        };
        let thermal = ThermalModel::from_description(d)?
            .with_fixed_wall(vehicle.options().structure_temperature);
        let viscous = vehicle.options().viscous.then_some((&fs, &thermal));
        let stations = geometry.mesh.panels.axial_station();
        let shapes: Vec<Vec<f64>> = beam
            .modes
            .iter()
            .map(|mode| stations.iter().map(|&s| mode.value(s)).collect())
            .collect();
        let (l, md) = (d.body.l, d.mass.mass);
        let mass = |key: &str| -> (f64, f64) {
            match key {
                "body.L" => (1.0, 0.0),
                "mass.mass" => (0.0, 1.0),
                _ => (0.0, 0.0),
            }
        };
        // dφ̂ at a station x moving by dx, and dφ̂′ (module docs).
        let d_value = |mode: &crate::structure::BeamMode, s: f64, ds: f64, dl: f64, dm: f64| {
            let (v, sl) = mode.shape(s);
            sl * ds - s / l * sl * dl - v / (2.0 * md) * dm
        };
        let d_slope = |mode: &crate::structure::BeamMode, s: f64, ds: f64, dl: f64, dm: f64| {
            let (_, sl) = mode.shape(s);
            let k = mode.curvature(s);
            k * ds - (sl / l + s / l * k) * dl - sl / (2.0 * md) * dm
        };
        let rotation_change = |s: f64, ds: f64, dl: f64, dm: f64| {
            // d(−atan σ) = −dσ/(1 + σ²), σ = Σ η_i φ̂_i′(s).
            let sigma: f64 = beam
                .modes
                .iter()
                .zip(eta)
                .map(|(m, e)| e * m.slope(s))
                .sum();
            let dsigma: f64 = beam
                .modes
                .iter()
                .zip(eta)
                .map(|(m, e)| e * d_slope(m, s, ds, dl, dm))
                .sum();
            -dsigma / (1.0 + sigma * sigma)
        };
        let nozzle = vehicle.engine().nozzle_panels().to_vec();
        let mut aero = Vec::with_capacity(keys.len());
        let mut base = None;
        let mut base_modal = vec![];
        let indices: Vec<usize> = (0..keys.len()).collect();
        let s_ref = model.reference().area;
        for chunk in indices.chunks(kernel::N) {
            let mut seeds = kernel::Seeds::default();
            let mut rows = shapes.clone();
            let mut partial = vec![];
            for (j, &i) in chunk.iter().enumerate() {
                tangents.seed(&mut seeds, j, i);
                let (dl, dm) = mass(keys[i]);
                let t = tangents.tangents[i].as_ref().ok();
                let dx = |p: usize| t.map_or(0.0, |t| t.panels.c[0][p]);
                let dh = t.map_or(0.0, |t| t.hinge.0);
                seeds.elevator[j] = rotation_change(hinge, dh, dl, dm);
                for mode in &beam.modes {
                    rows.push(
                        stations
                            .iter()
                            .enumerate()
                            .map(|(p, &s)| d_value(mode, s, dx(p), dl, dm))
                            .collect(),
                    );
                }
                partial.push(AeroPartial {
                    turn: rotation_change(0.0, 0.0, dl, dm),
                    nozzle_modes: beam
                        .modes
                        .iter()
                        .map(|mode| {
                            nozzle
                                .iter()
                                .map(|&p| d_value(mode, stations[p], dx(p), dl, dm))
                                .collect()
                        })
                        .collect(),
                    ..AeroPartial::default()
                });
            }
            let (k, modal, dk) = model
                .evaluate_tangent(&c, viscous, None, &rows, &seeds)?
                .ok_or(Error::Unsupported {
                    what: "a geometric sensitivity with a radiative wall",
                })?;
            for (j, (&i, mut a)) in chunk.iter().zip(partial).enumerate() {
                let t = &dk[j];
                (a.cl, a.cd, a.cm) = (t.cl, t.cd, t.cm);
                a.modal = (0..n).map(|q| t.modal[q] + modal[n + j * n + q]).collect();
                match keys[i] {
                    "reference.area" => {
                        (a.cl, a.cd, a.cm) = (-k.cl / s_ref, -k.cd / s_ref, -k.cm / s_ref);
                        a.modal = (0..n).map(|q| -modal[q] / s_ref).collect();
                    }
                    "reference.chord" => a.cm = -k.cm / model.reference().length,
                    _ => {}
                }
                aero.push(a);
            }
            base_modal = modal[..n].to_vec();
            base = Some(k);
        }
        let base = base.ok_or(Error::Unsupported {
            what: "a trim sensitivity to no parameter",
        })?;
        Ok(ParameterPartials {
            d,
            vehicle,
            x,
            u: *u,
            keys: keys.to_vec(),
            tangents,
            geometry,
            aero,
            base,
            base_modal,
            air,
        })
    }

    /// ẋ's change (every row) and L/D's along parameter `i`, at the fixed state.
    fn along(&self, i: usize) -> Result<(Vec<f64>, f64)> {
        let (d, vehicle, x, u) = (self.d, self.vehicle, self.x, self.u);
        let key = self.keys[i];
        let seed = Along { key: Some(key) };
        let a = &self.aero[i];
        let k = &self.base;
        let beam = vehicle.beam();
        let n = beam.modes.len();
        let eta = &x[index::RIGID..index::RIGID + n];
        let air = &self.air;
        let v = x[index::V];
        let mach = v / air.speed_of_sound;
        let cst = Dual64::from;
        // The engine along p: its geometry, and the nose's section rotation.
        let tangent = self.tangents.tangents[i].as_ref().map_err(Clone::clone)?;
        let engine = seeded_engine(&self.geometry, vehicle.engine(), tangent, d, &seed);
        let turn = Dual64::new(beam.section_rotation(0.0, eta), a.turn);
        let stations = self.geometry.mesh.panels.axial_station();
        let mut rows: Vec<Vec<f64>> = beam
            .modes
            .iter()
            .map(|mode| {
                vehicle
                    .engine()
                    .nozzle_panels()
                    .iter()
                    .map(|&p| mode.value(stations[p]))
                    .collect()
            })
            .collect();
        rows.extend(a.nozzle_modes.iter().cloned());
        let (e, engine_modal) = engine.evaluate_with_modes(
            cst(mach),
            cst(air.pressure),
            cst(air.temperature),
            cst(x[index::ALPHA]),
            cst(u[1]),
            turn,
            &rows,
        )?;
        let f = vehicle.factors();
        let s = seed.value("reference.area", d.reference.area);
        let chord = seed.value("reference.chord", d.reference.chord);
        let qs = s * (0.5 * air.density * v * v);
        let (sa, ca) = x[index::ALPHA].sin_cos();
        let cz = e.force_coefficients[1] * f.thrust;
        let (cl, cd, cm) = (
            Dual64::new(k.cl, a.cl),
            Dual64::new(k.cd, a.cd),
            Dual64::new(k.cm, a.cm),
        );
        let forces = Forces {
            thrust: e.ct * f.thrust * qs,
            lift: (cl * f.lift + cz * ca) * qs,
            drag: (cd * f.drag + cz * sa) * qs,
            moment: (cm * f.moment + e.cm * f.thrust) * qs * chord,
            generalized: (0..n)
                .map(|q| {
                    let aero = Dual64::new(self.base_modal[q], a.modal[q]);
                    // The nozzle's modal force, and the modes' change (the value of its
                    // extra rows) in its derivative.
                    let nozzle = engine_modal[q] + Dual64::new(0.0, engine_modal[n + q].re);
                    (aero + nozzle * f.thrust) * qs
                })
                .collect(),
        };
        let xd: Vec<Dual64> = x.iter().map(|&v| cst(v)).collect();
        let mass = vehicle.mass();
        let inertia = mass.pitch_inertia * f.pitch_inertia;
        let dx = equations_of_motion(
            &xd,
            &forces,
            mass.mass,
            inertia,
            vehicle.options().gravity,
            vehicle.omega(),
            beam.damping,
        );
        let mut rates: Vec<f64> = dx.iter().map(|r| r.eps).collect();
        // The mass model's share: V̇ and α̇ go as 1/m, Q̇ as 1/I_yy.
        let m = Distribution::seeded(d, &seed).properties();
        let (dm, di) = (
            m.mass.eps / mass.mass,
            m.pitch_inertia.eps / mass.pitch_inertia,
        );
        let (t0, l0, d0, m0) = (
            forces.thrust.re,
            forces.lift.re,
            forces.drag.re,
            forces.moment.re,
        );
        rates[index::V] -= (t0 * ca - d0) / mass.mass * dm;
        rates[index::ALPHA] += (l0 + t0 * sa) / (v * mass.mass) * dm;
        rates[index::Q] -= m0 / inertia * di;
        Ok((rates, (forces.lift / forces.drag).eps))
    }
}

fn eta_cells(eta: Option<&Vec<f64>>, n: usize) -> Vec<String> {
    (0..n).map(|i| cell(eta.map(|e| e[i]))).collect()
}

/// The rows as CSV: key, unit, value, dα (deg), dδe (deg), dδT, dη_i, d(L/D), and why not
/// (`ahv sensitivity --geometry --of trim --csv`).
pub fn to_csv(s: &TrimSensitivity) -> String {
    let n = s.eta.len();
    let etas: Vec<String> = (1..=n).map(|i| format!("deta{i}")).collect();
    let mut out = format!(
        "key,unit,value,dalpha_deg,delevator_deg,dfer,{},dLD,unavailable\n",
        etas.join(",")
    );
    for r in &s.parameters {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},\"{}\"",
            r.key,
            r.unit,
            r.value,
            cell(r.alpha.map(f64::to_degrees)),
            cell(r.elevator.map(f64::to_degrees)),
            cell(r.fer),
            eta_cells(r.eta.as_ref(), n).join(","),
            cell(r.lift_to_drag),
            r.unavailable.as_deref().unwrap_or("").replace('"', "'")
        );
    }
    out
}

/// The engine of `g` in dual numbers along one parameter: its flow path and external-nozzle
/// panels from the geometry's derivatives, the rest of `d` through `seed`.
pub(crate) fn seeded_engine(
    g: &Geometry,
    plain: &Engine,
    t: &crate::geometry::GeometryTangent,
    d: &Description,
    seed: &Along,
) -> Engine<Dual64> {
    let (f, df) = (&g.flow_path, &t.flow_path);
    let du = |a: f64, b: f64| Dual64::new(a, b);
    let flow = FlowPath {
        ramp_angle: du(f.ramp_angle, df.ramp_angle),
        ramp_start_x: du(f.ramp_start_x, df.ramp_start_x),
        cowl_lip_x: du(f.cowl_lip_x, df.cowl_lip_x),
        cowl_lip_z: du(f.cowl_lip_z, df.cowl_lip_z),
        inlet_height: du(f.inlet_height, df.inlet_height),
        width: du(f.width, df.width),
        exit_x: du(f.exit_x, df.exit_x),
        exit_height: du(f.exit_height, df.exit_height),
        afterbody_end_x: du(f.afterbody_end_x, df.afterbody_end_x),
        inlet_area: du(f.inlet_area, df.inlet_area),
        combustor_area: du(f.combustor_area, df.combustor_area),
        exit_area: du(f.exit_area, df.exit_area),
        nozzle_area_ratio: du(f.nozzle_area_ratio, df.nozzle_area_ratio),
    };
    let (p, dp) = (&g.mesh.panels, &t.panels);
    let source = plain.nozzle_panels().to_vec();
    let panels = source
        .iter()
        .map(|&i| {
            [
                du(p.area[i], dp.area[i]),
                du(p.cx[i], dp.c[0][i]),
                du(p.cz[i], dp.c[2][i]),
                du(p.nx[i], dp.n[0][i]),
                du(p.nz[i], dp.n[2][i]),
            ]
        })
        .collect();
    // The plain engine's limits: lifted when the vehicle's are (`engine_limits` off).
    Engine::seeded(&flow, panels, source, d, seed).with_operating_limits_of(plain)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parameters::PARAMETERS;

    /// α, δe, δT, η₁ and L/D of the vehicle `d` trimmed at Mach 8, 25 km.
    fn trimmed(d: &Description, viscous: bool) -> [f64; 5] {
        let options = Options::default().with_modes(1).with_viscous(viscous);
        let v = Vehicle::new(d, options).unwrap();
        let t = crate::trim::trim(&v, 8.0, 25_000.0).unwrap();
        let ld = v
            .outputs(&t.state, &[t.elevator, t.fer])
            .unwrap()
            .lift_to_drag;
        [t.alpha, t.elevator, t.fer, t.eta[0], ld]
    }

    /// The check: central differences of full re-trims (the vehicle rebuilt — mesh,
    /// mass, beam modes, engine — and trimmed again at p ± h) of α, δe, δT, η and L/D, to
    /// 1e-6 of the largest `|p ∂y/∂p|` of each: inviscid for every parameter, viscous (the
    /// default physics) for those with the largest effect.
    #[test]
    fn validate_trim_sensitivities_against_central_differences_of_re_trims() {
        let d = Description::default_vehicle();
        for (viscous, keys) in [
            (false, vec![]),
            (
                true,
                vec![
                    "body.L",
                    "body.D_1F",
                    "wing.C_W",
                    "body.X_1E",
                    "mass.mass",
                    "reference.area",
                ],
            ),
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
            let s = request.run(&d).unwrap();
            let base = trimmed(&d, viscous);
            assert_eq!(s.alpha, base[0]);
            assert!(
                (s.lift_to_drag / base[4] - 1.0).abs() < 1e-12,
                "{} {}",
                s.lift_to_drag,
                base[4]
            );
            assert_eq!(
                s.parameters.len(),
                if keys.is_empty() {
                    PARAMETERS.len()
                } else {
                    keys.len()
                }
            );
            let mut worst = [0.0f64; 5];
            let mut checked = vec![];
            for row in &s.parameters {
                let Some(da) = row.alpha else {
                    assert!(
                        ["wing.x_te", "mass.taper"].contains(&row.key),
                        "{}",
                        row.key
                    );
                    assert!(row.unavailable.is_some());
                    continue;
                };
                let p = Parameter::lookup(row.key).unwrap();
                let h = 1e-5 * row.value.abs().max(1e-2);
                let at = |x: f64| {
                    let mut e = d.clone();
                    p.set(&mut e, x);
                    trimmed(&e, viscous)
                };
                let (a, b) = (at(row.value + h), at(row.value - h));
                let fd: [f64; 5] = std::array::from_fn(|q| (a[q] - b[q]) / (2.0 * h));
                let exact = [
                    da,
                    row.elevator.unwrap(),
                    row.fer.unwrap(),
                    row.eta.as_ref().unwrap()[0],
                    row.lift_to_drag.unwrap(),
                ];
                let scale = row.value.abs().max(1e-2);
                for q in 0..5 {
                    worst[q] = worst[q].max((exact[q] * scale).abs());
                }
                checked.push((row.key, exact, fd, scale));
            }
            let mut failures = vec![];
            for (key, exact, fd, scale) in checked {
                for q in 0..5 {
                    let err = ((exact[q] - fd[q]) * scale).abs();
                    if err > 1e-6 * worst[q] {
                        failures.push(format!(
                            "viscous {viscous}, {key} d{}: exact {:e}, central difference {:e} ({:.1e} of the largest)",
                            ["alpha", "elevator", "fer", "eta", "L/D"][q],
                            exact[q],
                            fd[q],
                            err / worst[q]
                        ));
                    }
                }
            }
            assert!(failures.is_empty(), "{}", failures.join("\n"));
        }
    }
}
