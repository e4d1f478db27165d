//! Exact derivatives of the generated vehicle with respect to its parameters: the same
//! generator run in dual numbers ([`crate::parameters::Directions`]), eight parameters a pass.
//!
//! Every vertex is a smooth function of the parameters between the profile's break points
//! (the outlines are piecewise linear, the stations fixed fractions of the spans between
//! break points), so for a fixed topology — the one of the plain mesh, which the loft keeps
//! by welding on plain keys — the panel quantities follow by the chain rule:
//!
//! * normal `n = (b − a) × (c − a)`, area `A = |n|/2`, unit normal `n̂ = n/|n|`;
//! * centroid `(a + b + c)/3`;
//! * running length from the component's leading edge, in the same formula as the plain mesh.
//!
//! A derivative does not exist where two break points coincide (a station appears or
//! disappears): [`crate::Error::NotDifferentiable`].

use num_dual::DualSVec64;

use super::loft::Shell;
use super::{FlowPath, Geometry, Profile, body, elevator, elevators};
use crate::description::Description;
use crate::error::{Error, Result};
use crate::parameters::{Directions, Parameter};

/// Parameters differentiated in one dual pass.
const CHUNK: usize = 8;

/// The change of every panel's geometry per unit change of one parameter, in mesh order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PanelTangent {
    /// d(area) (m² per unit).
    pub area: Vec<f64>,
    /// d(centroid) x, y, z (m per unit).
    pub c: [Vec<f64>; 3],
    /// d(unit normal) x, y, z (per unit).
    pub n: [Vec<f64>; 3],
    /// d(running length) (m per unit).
    pub running_length: Vec<f64>,
}

/// The derivatives of the generated vehicle with respect to one parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryTangent {
    /// The parameter ([`Parameter::key`]).
    pub key: &'static str,
    /// d(vertex) (m per unit), as [`super::Mesh::vertices`].
    pub vertices: Vec<[f64; 3]>,
    /// The panels' derivatives, undeflected elevators, as [`super::Mesh::panels`].
    pub panels: PanelTangent,
    /// d(flow path), field by field (per unit).
    pub flow_path: FlowPath,
    /// d(elevator hinge line) `(x, z)` (m per unit).
    pub hinge: (f64, f64),
}

impl Geometry {
    /// The exact derivatives of the vehicle `d` generates — vertices, panels, flow path and
    /// elevator hinge — with respect to each parameter in `keys` (any of
    /// [`crate::parameters::PARAMETERS`]; one that shapes no geometry has zero derivatives).
    ///
    /// One result per key: [`Error::NotDifferentiable`] for a parameter under whose change
    /// the mesh changes its stations — two profile break points that coincide at this design
    /// move apart (`wing.x_te = 1` puts the trailing edge on the base: only one side of it is
    /// a valid vehicle).
    ///
    /// # Errors
    /// [`Error::InvalidVehicle`] as [`Geometry::new`]; [`Error::UnknownParameter`] for a key that is
    /// no parameter.
    pub fn tangents(d: &Description, keys: &[&str]) -> Result<Vec<Result<GeometryTangent>>> {
        Geometry::new(d)?.tangents_of(d, keys)
    }

    /// [`Geometry::tangents`] of this geometry, which `d` generated (not regenerated).
    ///
    /// # Errors
    /// As [`Geometry::tangents`]; [`Error::Unsupported`] with the elevators deflected (the
    /// derivatives are of the undeflected vehicle).
    pub fn tangents_of(
        &self,
        d: &Description,
        keys: &[&str],
    ) -> Result<Vec<Result<GeometryTangent>>> {
        if self.elevator_deflection() != 0.0 {
            return Err(Error::Unsupported {
                what: "geometric derivatives of a geometry with its elevators deflected",
            });
        }
        let plain = self;
        let keys = keys
            .iter()
            .map(|k| Parameter::lookup(k).map(|p| p.key))
            .collect::<Result<Vec<_>>>()?;
        let mut out = Vec::with_capacity(keys.len());
        for chunk in keys.chunks(CHUNK) {
            out.extend(chunk_tangents(plain, d, chunk)?);
        }
        Ok(out)
    }
}

/// The profile's break points, as [`Profile::break_point_candidates`] lists them.
const BREAK_POINTS: [&str; 12] = [
    "the nose",
    "the cowl lip",
    "the ramp end",
    "the nozzle exit",
    "the afterbody start",
    "the wing root leading edge",
    "the wing root ridge",
    "the wing tip leading edge",
    "the wing tip ridge",
    "the wing tip trailing edge",
    "the wing root trailing edge",
    "the base",
];

/// Up to [`CHUNK`] parameters' tangents in one dual pass.
fn chunk_tangents(
    plain: &Geometry,
    d: &Description,
    keys: &[&'static str],
) -> Result<Vec<Result<GeometryTangent>>> {
    type D = DualSVec64<CHUNK>;
    let seed = Directions::<CHUNK> { keys };
    let p0 = &plain.profile;
    let p = Profile::<D>::seeded(d, &seed)?;
    let (r0, l0) = elevators(p0, d, &crate::parameters::Values);
    let (right, left) = elevators(&p, d, &seed);
    let mut shell: Shell<D> = body::build_seeded(p0, &p, &d.mesh)?;
    shell.append(elevator::build(&r0, &right, d.mesh.elevator_points));
    shell.append(elevator::build(&l0, &left, d.mesh.elevator_points));
    // Welded and culled on the plain keys: the plain mesh's topology by construction.
    debug_assert!(
        shell.triangles == plain.mesh.triangles
            && shell.vertices.len() == plain.mesh.vertices.len()
    );
    // Break points that coincide here and part under a parameter's change: the stations
    // change, and the derivative along it is one-sided.
    let (c0, c) = (p0.break_point_candidates(), p.break_point_candidates());
    let mut parted: [Option<String>; CHUNK] = Default::default();
    for i in 0..c0.len() {
        for k in i + 1..c0.len() {
            if (c0[i] - c0[k]).abs() > super::profile::BREAK_POINT_MERGE * p0.length {
                continue;
            }
            let (a, b) = (eps(&c[i]), eps(&c[k]));
            for (j, slot) in parted.iter_mut().enumerate().take(keys.len()) {
                if slot.is_none() && (a[j] - b[j]).abs() > 1e-12 * (1.0 + a[j].abs()) {
                    *slot = Some(format!(
                        "{} and {} coincide at this design and part when {} changes \
                         (only a one-sided derivative exists)",
                        BREAK_POINTS[i], BREAK_POINTS[k], keys[j]
                    ));
                }
            }
        }
    }
    let flow = FlowPath::of(&p, d, &seed)?;
    let n = shell.triangles.len();
    let mut out: Vec<GeometryTangent> = keys
        .iter()
        .map(|&key| GeometryTangent {
            key,
            vertices: Vec::with_capacity(shell.vertices.len()),
            panels: PanelTangent {
                area: Vec::with_capacity(n),
                c: std::array::from_fn(|_| Vec::with_capacity(n)),
                n: std::array::from_fn(|_| Vec::with_capacity(n)),
                running_length: Vec::with_capacity(n),
            },
            flow_path: FlowPath::default(),
            hinge: (0.0, 0.0),
        })
        .collect();
    for v in &shell.vertices {
        let parts = v.map(|c| eps(&c));
        for (j, t) in out.iter_mut().enumerate() {
            t.vertices.push(parts.map(|p| p[j]));
        }
    }
    let m = &plain.mesh;
    for (j, o) in out.iter_mut().enumerate() {
        let dv = &o.vertices;
        let p = &mut o.panels;
        for (t, running) in shell.triangles.iter().zip(&shell.running) {
            let q = panel(t.map(|i| m.vertices[i as usize]), t.map(|i| dv[i as usize]));
            p.area.push(q[0]);
            for a in 0..3 {
                p.c[a].push(q[1 + a]);
                p.n[a].push(q[4 + a]);
            }
            // The plain mesh floors the running length at 1 µm: constant there.
            p.running_length.push(if running.re <= 1e-6 {
                0.0
            } else {
                eps(running)[j]
            });
        }
    }
    for (j, o) in out.iter_mut().enumerate() {
        let f = |x: D| eps(&x)[j];
        o.flow_path = FlowPath {
            ramp_angle: f(flow.ramp_angle),
            ramp_start_x: f(flow.ramp_start_x),
            cowl_lip_x: f(flow.cowl_lip_x),
            cowl_lip_z: f(flow.cowl_lip_z),
            inlet_height: f(flow.inlet_height),
            width: f(flow.width),
            exit_x: f(flow.exit_x),
            exit_height: f(flow.exit_height),
            afterbody_end_x: f(flow.afterbody_end_x),
            inlet_area: f(flow.inlet_area),
            combustor_area: f(flow.combustor_area),
            exit_area: f(flow.exit_area),
            nozzle_area_ratio: f(flow.nozzle_area_ratio),
        };
        o.hinge = (f(right.hinge_x), f(right.hinge_z));
    }
    Ok(out
        .into_iter()
        .zip(parted)
        .map(|(t, parted)| match parted {
            None => Ok(t),
            Some(reason) => Err(Error::NotDifferentiable {
                quantity: "the mesh",
                reason,
            }),
        })
        .collect())
}

impl super::Mesh {
    /// The panels' derivatives along one direction from the vertices' derivatives `dv` (one
    /// per vertex, m per unit): area, centroid and unit normal by the chain rule; the running
    /// length does not move (a mesh of its own has no component leading edges to follow).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a `dv` of another length than the vertices, or a non-finite
    /// entry.
    pub fn panel_tangent(&self, dv: &[[f64; 3]]) -> Result<PanelTangent> {
        crate::error::check(
            "vertex derivatives (one per vertex)",
            dv.len() as f64,
            crate::error::Limit::Within(self.vertices.len() as f64, self.vertices.len() as f64),
        )?;
        for v in dv.iter().flatten() {
            crate::error::check("vertex derivative", *v, crate::error::Limit::Finite)?;
        }
        let n = self.triangles.len();
        let mut p = PanelTangent {
            area: Vec::with_capacity(n),
            c: std::array::from_fn(|_| Vec::with_capacity(n)),
            n: std::array::from_fn(|_| Vec::with_capacity(n)),
            running_length: vec![0.0; n],
        };
        for t in &self.triangles {
            let q = panel(
                t.map(|i| self.vertices[i as usize]),
                t.map(|i| dv[i as usize]),
            );
            p.area.push(q[0]);
            for a in 0..3 {
                p.c[a].push(q[1 + a]);
                p.n[a].push(q[4 + a]);
            }
        }
        Ok(p)
    }
}

/// The change of a triangle's area, centroid and unit normal, as [`super::Mesh`] computes
/// them from vertices `v`, when the vertices change by `dv`: with `n = (b − a) × (c − a)`,
/// `dn = (db − da) × (c − a) + (b − a) × (dc − da)`, `dA = n̂·dn/2`,
/// `dn̂ = (dn − n̂ (n̂·dn))/|n|`, `d(centroid) = (da + db + dc)/3`.
fn panel(v: [[f64; 3]; 3], dv: [[f64; 3]; 3]) -> [f64; 7] {
    use super::mesh::{cross, dot, sub};
    let (u, w) = (sub(v[1], v[0]), sub(v[2], v[0]));
    let (du, dw) = (sub(dv[1], dv[0]), sub(dv[2], dv[0]));
    let n = cross(u, w);
    let (a, b) = (cross(du, w), cross(u, dw));
    let dn = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
    let len = dot(n, n).sqrt();
    let unit = n.map(|x| x / len);
    let along = dot(unit, dn);
    let centroid = |k: usize| (dv[0][k] + dv[1][k] + dv[2][k]) / 3.0;
    [
        0.5 * along,
        centroid(0),
        centroid(1),
        centroid(2),
        (dn[0] - unit[0] * along) / len,
        (dn[1] - unit[1] * along) / len,
        (dn[2] - unit[2] * along) / len,
    ]
}

/// The derivative parts of a dual number, zeros where it carries none.
fn eps(x: &DualSVec64<CHUNK>) -> [f64; CHUNK] {
    crate::parameters::parts(x)
}

impl Default for FlowPath {
    fn default() -> FlowPath {
        FlowPath {
            ramp_angle: 0.0,
            ramp_start_x: 0.0,
            cowl_lip_x: 0.0,
            cowl_lip_z: 0.0,
            inlet_height: 0.0,
            width: 0.0,
            exit_x: 0.0,
            exit_height: 0.0,
            afterbody_end_x: 0.0,
            inlet_area: 0.0,
            combustor_area: 0.0,
            exit_area: 0.0,
            nozzle_area_ratio: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parameters::PARAMETERS;

    /// Central differences of full re-meshes, the check: every panel quantity and
    /// vertex of the default vehicle, for every parameter, to 1e-6 of its scale.
    #[test]
    fn validate_tangents_against_central_differences_of_full_re_meshes() {
        let d = Description::default_vehicle();
        let keys: Vec<&str> = PARAMETERS.iter().map(|p| p.key).collect();
        let tangents = Geometry::tangents(&d, &keys).unwrap();
        let g0 = Geometry::new(&d).unwrap();
        for (p, t) in PARAMETERS.iter().zip(&tangents) {
            // The trailing edge sits on the base: a one-sided derivative, said as such.
            if p.key == "wing.x_te" {
                let e = t.as_ref().unwrap_err().to_string();
                assert!(e.contains("trailing edge and the base coincide"), "{e}");
                continue;
            }
            let t = t.as_ref().unwrap();
            assert_eq!(t.key, p.key);
            let v = p.get(&d);
            let h = 1e-5 * v.abs().max(1e-2);
            let at = |x: f64| {
                let mut e = d.clone();
                p.set(&mut e, x);
                Geometry::new(&e).unwrap()
            };
            let (gp, gm) = (at(v + h), at(v - h));
            assert_eq!(gp.mesh.triangles, g0.mesh.triangles, "{}: topology", p.key);
            assert_eq!(gm.mesh.triangles, g0.mesh.triangles, "{}: topology", p.key);
            let fd = |a: &[f64], b: &[f64]| -> Vec<f64> {
                a.iter().zip(b).map(|(x, y)| (x - y) / (2.0 * h)).collect()
            };
            let check = |what: &str, exact: &[f64], fd: Vec<f64>, scale: f64| {
                let (at, worst) = exact
                    .iter()
                    .zip(&fd)
                    .map(|(e, f)| (e - f).abs())
                    .enumerate()
                    .fold((0, 0.0), |a, (i, e)| if e > a.1 { (i, e) } else { a });
                assert!(
                    worst <= 1e-6 * scale,
                    "{} {what}[{at}]: exact {:e}, central difference {:e}: difference {worst:e} > 1e-6 × {scale:e}",
                    p.key,
                    exact[at],
                    fd[at]
                );
            };
            let (pp, pm, tp) = (&gp.mesh.panels, &gm.mesh.panels, &t.panels);
            // Scale: the largest derivative of each quantity — and where the parameter does not
            // move it, the central difference's rounding, K·ε·|q|/h, K = 10 (a unit normal's
            // K = 1000: those of thin elevator panels are differences of nearby vertices).
            let big = |x: &[f64]| x.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            let scale = |x: &[f64], q: &[f64]| {
                let k = if q == [1.0] { 1e3 } else { 10.0 };
                big(x).max(k * f64::EPSILON * big(q) / h / 1e-6)
            };
            check(
                "area",
                &tp.area,
                fd(&pp.area, &pm.area),
                scale(&tp.area, &g0.mesh.panels.area),
            );
            let p0 = &g0.mesh.panels;
            check("cx", &tp.c[0], fd(&pp.cx, &pm.cx), scale(&tp.c[0], &p0.cx));
            check("cy", &tp.c[1], fd(&pp.cy, &pm.cy), scale(&tp.c[1], &p0.cy));
            check("cz", &tp.c[2], fd(&pp.cz, &pm.cz), scale(&tp.c[2], &p0.cz));
            check("nx", &tp.n[0], fd(&pp.nx, &pm.nx), scale(&tp.n[0], &[1.0]));
            check("ny", &tp.n[1], fd(&pp.ny, &pm.ny), scale(&tp.n[1], &[1.0]));
            check("nz", &tp.n[2], fd(&pp.nz, &pm.nz), scale(&tp.n[2], &[1.0]));
            check(
                "running length",
                &tp.running_length,
                fd(&pp.running_length, &pm.running_length),
                scale(&tp.running_length, &p0.running_length),
            );
            let flat = |m: &[[f64; 3]]| m.iter().flatten().copied().collect::<Vec<_>>();
            let tv = flat(&t.vertices);
            check(
                "vertices",
                &tv,
                fd(&flat(&gp.mesh.vertices), &flat(&gm.mesh.vertices)),
                scale(&tv, &flat(&g0.mesh.vertices)),
            );
            let f = |g: &Geometry| {
                let f = g.flow_path;
                vec![
                    f.inlet_area,
                    f.combustor_area,
                    f.exit_area,
                    f.ramp_angle,
                    f.cowl_lip_x,
                ]
            };
            let tf = f(&Geometry {
                flow_path: t.flow_path,
                ..g0.clone()
            });
            check("flow path", &tf, fd(&f(&gp), &f(&gm)), scale(&tf, &f(&g0)));
            check(
                "hinge",
                &[t.hinge.0, t.hinge.1],
                fd(
                    &[gp.elevator.hinge_x, gp.elevator.hinge_z],
                    &[gm.elevator.hinge_x, gm.elevator.hinge_z],
                ),
                scale(&[t.hinge.0, t.hinge.1], &[g0.elevator.hinge_x]),
            );
        }
        // The body length moves every vertex but the nose; the mass moves none.
        let by = |k: &str| {
            let i = PARAMETERS.iter().position(|p| p.key == k).unwrap();
            tangents[i].as_ref().unwrap()
        };
        assert!(by("body.L").vertices.iter().filter(|v| v[0] != 0.0).count() > 1000);
        assert!(by("mass.mass").vertices.iter().flatten().all(|&v| v == 0.0));
    }

    #[test]
    fn a_key_that_is_no_parameter_is_refused() {
        let d = Description::default_vehicle();
        let e = Geometry::tangents(&d, &["body.Q"]).unwrap_err();
        assert!(
            matches!(e, Error::UnknownParameter { .. }) && e.to_string().contains("body.L, body.W"),
            "{e}"
        );
    }
}
