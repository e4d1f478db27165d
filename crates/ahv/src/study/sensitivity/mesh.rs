//! Sensitivities of any closed mesh to the parameters of the user's own generator, from the
//! vertices' derivatives — PySAGAS's workflow (Pullen, Dalle et al.), exact past the
//! vertices (`docs/sensitivity.md`).
//!
//! A parametric generator (hypervehicle, a CAD script) supplies the mesh and, per parameter
//! p, every vertex's `dv/dp` (the CSV hypervehicle and PySAGAS exchange: `x, y, z`, then
//! `dxd<p>, dyd<p>, dzd<p>` per parameter, one row per vertex). The panels' area, centroid
//! and unit normal follow by the chain rule ([`crate::geometry::Mesh::panel_tangent`]) and
//! one tangent pass of the panel kernel per four parameters differentiates the coefficients
//! through them — the pressure laws in dual numbers, where PySAGAS takes `dp/dθ` by central
//! differences of relative step 10⁻³.

use serde::Serialize;

use crate::aero::{AeroModel, FlowCondition};
use crate::error::{Error, Limit, Result, check};
use crate::geometry::Mesh;

/// Most parameters one file may carry (each is a kernel pass per four).
pub const MAX_PARAMETERS: usize = 1000;

/// Most vertex derivatives (vertices × parameters) held at once: 1.2 GB.
pub const MAX_DERIVATIVES: usize = 50_000_000;

/// Largest vertex derivative accepted (m per unit of a parameter): beyond it the panel
/// derivatives overflow.
pub const MAX_VERTEX_DERIVATIVE: f64 = 1e9;

/// The vertices' derivatives with respect to named parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexSensitivities {
    /// The parameters, in the file's column order.
    pub parameters: Vec<String>,
    /// `dv/dp` per parameter, per vertex of the mesh (m per unit).
    pub vertices: Vec<Vec<[f64; 3]>>,
}

impl VertexSensitivities {
    /// Reads the hypervehicle / PySAGAS CSV for `mesh`: a header `x,y,z` then `dxd<p>,dyd<p>,
    /// dzd<p>` for each parameter p, and one row per vertex. Rows match the mesh's vertices
    /// by exact coordinates (both written from the same single-precision STL); a row
    /// matching no vertex is ignored, and every vertex must be matched.
    ///
    /// # Errors
    /// [`Error::MeshFile`] naming the line for a malformed header or row, a non-finite
    /// number or one beyond [`MAX_VERTEX_DERIVATIVE`], a parameter name given twice or with
    /// a character other than letters, digits and `_ . : -`, more than [`MAX_PARAMETERS`]
    /// parameters or [`MAX_DERIVATIVES`] derivatives in all, a vertex given twice with
    /// different
    /// derivatives, or a vertex of the mesh with no row.
    pub fn from_csv(text: &str, mesh: &Mesh) -> Result<VertexSensitivities> {
        let bad = |message: String| Error::MeshFile { message };
        // A UTF-8 byte-order mark, as some Windows tools write, is not part of the header.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| bad("vertex sensitivities: the file is empty".into()))?;
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        if columns.len() < 6 || columns[..3] != ["x", "y", "z"] || !columns.len().is_multiple_of(3)
        {
            return Err(bad(format!(
                "vertex sensitivities, line 1: the header must be x,y,z then dxd<p>,dyd<p>,dzd<p> \
                 per parameter, not '{header}'"
            )));
        }
        let mut parameters = vec![];
        for c in columns[3..].chunks(3) {
            let name = c[0].strip_prefix("dxd").unwrap_or("");
            if name.is_empty() || c[1] != format!("dyd{name}") || c[2] != format!("dzd{name}") {
                return Err(bad(format!(
                    "vertex sensitivities, line 1: columns '{}' are not dxd<p>,dyd<p>,dzd<p>",
                    c.join(",")
                )));
            }
            // Names go into CSV and terminal output unquoted: a safe alphabet only.
            if !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_.:-".contains(c))
            {
                return Err(bad(format!(
                    "vertex sensitivities, line 1: parameter name {name:?} has a character \
                     other than letters, digits and _ . : -"
                )));
            }
            if parameters.iter().any(|p| p == name) {
                return Err(bad(format!(
                    "vertex sensitivities, line 1: parameter '{name}' is given twice"
                )));
            }
            parameters.push(name.to_string());
        }
        if parameters.len() > MAX_PARAMETERS {
            return Err(bad(format!(
                "vertex sensitivities: {} parameters, more than the {MAX_PARAMETERS} accepted",
                parameters.len()
            )));
        }
        let held = mesh.vertices.len().saturating_mul(parameters.len());
        if held > MAX_DERIVATIVES {
            return Err(bad(format!(
                "vertex sensitivities: {} vertices × {} parameters = {held} derivatives, more \
                 than the {MAX_DERIVATIVES} accepted",
                mesh.vertices.len(),
                parameters.len()
            )));
        }
        let index: std::collections::HashMap<[u64; 3], usize> = mesh
            .vertices
            .iter()
            .enumerate()
            .map(|(i, v)| (v.map(key), i))
            .collect();
        let np = parameters.len();
        let mut vertices = vec![vec![[f64::NAN; 3]; mesh.vertices.len()]; np];
        for (line, row) in lines {
            let values = row
                .split(',')
                .map(|v| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .filter(|v| v.len() == columns.len())
                .ok_or_else(|| {
                    bad(format!(
                        "vertex sensitivities, line {}: {} finite numbers expected",
                        line + 1,
                        columns.len()
                    ))
                })?;
            let Some(&i) = index.get(&[values[0], values[1], values[2]].map(key)) else {
                continue;
            };
            if let Some(v) = values[3..].iter().find(|v| v.abs() > MAX_VERTEX_DERIVATIVE) {
                return Err(bad(format!(
                    "vertex sensitivities, line {}: a derivative of {v:e} m per unit is beyond \
                     the {MAX_VERTEX_DERIVATIVE:e} accepted",
                    line + 1
                )));
            }
            for (p, d) in values[3..].chunks(3).enumerate() {
                let old = vertices[p][i];
                if !old[0].is_nan() && old != [d[0], d[1], d[2]] {
                    return Err(bad(format!(
                        "vertex sensitivities, line {}: vertex ({}, {}, {}) is given twice with \
                         different derivatives",
                        line + 1,
                        values[0],
                        values[1],
                        values[2]
                    )));
                }
                vertices[p][i] = [d[0], d[1], d[2]];
            }
        }
        if let Some(i) = vertices
            .first()
            .and_then(|v| v.iter().position(|d| d[0].is_nan()))
        {
            let v = mesh.vertices[i];
            return Err(bad(format!(
                "vertex sensitivities: no row for the mesh's vertex ({}, {}, {})",
                v[0], v[1], v[2]
            )));
        }
        Ok(VertexSensitivities {
            parameters,
            vertices,
        })
    }
}

/// A coordinate as a hash key: -0 and +0 are one vertex.
fn key(x: f64) -> u64 {
    (x + 0.0).to_bits()
}

/// The coefficients' derivatives at one condition, inviscid.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSensitivityRequest {
    /// Mach number.
    pub mach: f64,
    /// α (rad).
    pub alpha: f64,
}

/// One parameter's coefficient derivatives (per unit of the parameter).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshParameterSensitivity {
    /// The parameter.
    pub name: String,
    /// dC_L/dp.
    #[serde(rename = "dCL")]
    pub cl: f64,
    /// dC_D/dp.
    #[serde(rename = "dCD")]
    pub cd: f64,
    /// dC_m/dp.
    #[serde(rename = "dCm")]
    pub cm: f64,
    /// dC_A/dp.
    #[serde(rename = "dCA")]
    pub ca: f64,
    /// dC_N/dp.
    #[serde(rename = "dCN")]
    pub cn: f64,
}

/// The coefficients and their derivatives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshSensitivity {
    /// C_L.
    #[serde(rename = "CL")]
    pub cl: f64,
    /// C_D.
    #[serde(rename = "CD")]
    pub cd: f64,
    /// C_m.
    #[serde(rename = "Cm")]
    pub cm: f64,
    /// Panels beyond shock detachment (their windward law falls back to modified Newtonian).
    pub detached_panels: usize,
    /// Their share of all the panels (the faces warn above
    /// [`crate::study::aero::DETACHED_WARNING`]).
    pub detached_share: f64,
    /// One row per parameter, in the file's order.
    pub parameters: Vec<MeshParameterSensitivity>,
}

impl MeshSensitivityRequest {
    /// The coefficients of `model` (the panel model of `mesh`, its reference fixed) and their
    /// derivatives along every parameter of `s`.
    ///
    /// # Errors
    /// An invalid condition; derivatives of another mesh (a length that is not the vertex
    /// count).
    pub fn run(
        &self,
        model: &AeroModel,
        mesh: &Mesh,
        s: &VertexSensitivities,
    ) -> Result<MeshSensitivity> {
        check("Mach number", self.mach, Limit::Within(1.0, 50.0))?;
        let c = FlowCondition::new(self.mach, self.alpha, 0.0);
        let batches = s
            .vertices
            .iter()
            .map(|dv| model.batch_tangent(&mesh.panel_tangent(dv)?))
            .collect::<Result<Vec<_>>>()?;
        // The reverse form: one gradient pass, a dot product per parameter (the reference
        // and the moment point are the file's, fixed).
        let gradient = model
            .geometric_gradient(&c, None)?
            .ok_or(Error::Unsupported {
                what: "a mesh sensitivity the kernel cannot take",
            })?;
        let directions: Vec<_> = batches
            .iter()
            .map(|b| (Some(b), (0.0, 0.0), [0.0; 3]))
            .collect();
        let tangents = super::coefficient_tangents(model, &c, &gradient.along(&directions))?;
        let parameters = s
            .parameters
            .iter()
            .zip(tangents)
            .map(|(name, t)| MeshParameterSensitivity {
                name: name.clone(),
                cl: t.cl,
                cd: t.cd,
                cm: t.cm,
                ca: t.ca,
                cn: t.cn,
            })
            .collect();
        let k = model.evaluate(&c, None)?;
        Ok(MeshSensitivity {
            cl: k.cl,
            cd: k.cd,
            cm: k.cm,
            detached_panels: k.detached_panels,
            detached_share: k.detached_panels as f64 / mesh.triangles.len().max(1) as f64,
            parameters,
        })
    }
}

/// The rows as CSV: `parameter,dCL,dCD,dCm,dCA,dCN` (`ahv aero --mesh … --vertex-sensitivities
/// … --csv`; the names are from a safe alphabet, so no quoting is needed).
pub fn to_csv(s: &MeshSensitivity) -> String {
    let mut out = String::from("parameter,dCL,dCD,dCm,dCA,dCN\n");
    for p in &s.parameters {
        out += &format!("{},{},{},{},{},{}\n", p.name, p.cl, p.cd, p.cm, p.ca, p.cn);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit tetrahedron, outward.
    fn tetrahedron() -> Mesh {
        let facet = |v: [[f64; 3]; 3]| {
            let mut s = String::from("facet normal 0 0 0\nouter loop\n");
            for p in v {
                s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
            }
            s + "endloop\nendfacet\n"
        };
        let (o, x, y, z) = ([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        let text = format!(
            "solid t\n{}{}{}{}endsolid t\n",
            facet([o, y, x]),
            facet([o, x, z]),
            facet([o, z, y]),
            facet([x, y, z])
        );
        crate::geometry::stl::read_stl(text.as_bytes()).unwrap()
    }

    #[test]
    fn the_csv_is_read_by_coordinates_and_every_defect_is_named() {
        let m = tetrahedron();
        let rows = "x,y,z,dxds,dyds,dzds\n0,0,0,0,0,0\n1,0,0,1,0,0\n0,1,0,0,1,0\n0,0,1,0,0,1\n9,9,9,5,5,5\n";
        let s = VertexSensitivities::from_csv(rows, &m).unwrap();
        assert_eq!(s.parameters, ["s"]);
        let bom = format!("\u{feff}{}", rows.replace('\n', "\r\n"));
        assert_eq!(VertexSensitivities::from_csv(&bom, &m).unwrap(), s);
        for (v, d) in m.vertices.iter().zip(&s.vertices[0]) {
            assert_eq!(v, d, "a uniform scaling: dv/ds = v");
        }
        // A uniform scaling about the origin: every coefficient is unchanged (area over S
        // scales, but the reference is fixed, so C scales as s²: dC/ds = 2C at s = 1).
        let model = AeroModel::from_mesh(
            &m,
            |_| {
                (
                    crate::description::PressureMethod::TangentWedge,
                    crate::description::PressureMethod::PrandtlMeyer,
                    crate::aero::DahlemBuckK::Newtonian,
                )
            },
            crate::aero::Reference {
                area: 1.0,
                length: 1.0,
                moment: [0.0; 3],
            },
        )
        .unwrap();
        let r = MeshSensitivityRequest {
            mach: 6.0,
            alpha: 0.1,
        }
        .run(&model, &m, &s)
        .unwrap();
        let p = &r.parameters[0];
        assert!(
            (p.cl - 2.0 * r.cl).abs() < 1e-12 * r.cl.abs().max(1e-3),
            "{} {}",
            p.cl,
            r.cl
        );
        assert!((p.cd - 2.0 * r.cd).abs() < 1e-12 * r.cd.abs().max(1e-3));
        let csv = to_csv(&r);
        assert_eq!(csv.lines().count(), 2);
        assert!(
            csv.starts_with("parameter,dCL,dCD,dCm,dCA,dCN\ns,"),
            "{csv}"
        );
        // The moment about the origin scales as s³.
        assert!((p.cm - 3.0 * r.cm).abs() < 1e-12 * r.cm.abs().max(1e-3));
        for (text, says) in [
            ("", "empty"),
            ("x,y,z\n", "header"),
            ("x,y,z,dxds,dyds,dzq\n", "columns"),
            ("x,y,z,dxds,dyds,dzds\n0,0,0,0,0\n", "line 2"),
            ("x,y,z,dxds,dyds,dzds\n0,0,0,0,0,nan\n", "line 2"),
            ("x,y,z,dxds,dyds,dzds\n0,0,0,0,0,0\n0,0,0,1,0,0\n", "twice"),
            ("x,y,z,dxds,dyds,dzds\n0,0,0,0,0,0\n", "no row"),
            ("x,y,z,dxds,dyds,dzds\n0,0,0,0,0,1e300\n", "beyond"),
            ("x,y,z,dxds,dyds,dzds,dxds,dyds,dzds\n", "twice"),
            ("x,y,z,dxda\"b,dyda\"b,dzda\"b\n", "character"),
        ] {
            let e = VertexSensitivities::from_csv(text, &m)
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{text:?}: {e}");
        }
    }
}
