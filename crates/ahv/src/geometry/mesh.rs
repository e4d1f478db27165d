//! Triangle surface mesh with per-panel data in struct-of-arrays form.

use serde::Serialize;

/// What part of the vehicle a panel belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
#[repr(u8)]
#[non_exhaustive]
pub enum Component {
    /// Upper surface of the body.
    UpperSurface = 0,
    /// Lower surface ahead of the engine, and outboard of it up to the nozzle exit.
    Forebody = 1,
    /// Outside of the engine nacelle: cowl bottom and side walls.
    Nacelle = 2,
    /// Inlet face at the cowl lip: the propulsion model's, not the panel method's.
    EngineInlet = 3,
    /// Nozzle exit face: the propulsion model's.
    EngineExit = 4,
    /// Lower surface behind the exit, inside the engine width: the external nozzle, whose
    /// pressure the propulsion model integrates.
    Nozzle = 5,
    /// Lower surface behind the exit, outboard of the engine.
    Afterbody = 6,
    /// Flat side walls of the body.
    Side = 7,
    /// Base at the end of the body.
    Base = 8,
    /// Wings.
    Wing = 9,
    /// Elevators.
    Elevator = 10,
    /// A user mesh loaded from a file.
    UserMesh = 11,
}

impl Component {
    /// Every component, in id order.
    pub const ALL: [Component; 12] = [
        Component::UpperSurface,
        Component::Forebody,
        Component::Nacelle,
        Component::EngineInlet,
        Component::EngineExit,
        Component::Nozzle,
        Component::Afterbody,
        Component::Side,
        Component::Base,
        Component::Wing,
        Component::Elevator,
        Component::UserMesh,
    ];

    /// The numeric id written to VTK files.
    pub fn id(self) -> u8 {
        self as u8
    }

    /// Name as used in JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Component::UpperSurface => "upper-surface",
            Component::Forebody => "forebody",
            Component::Nacelle => "nacelle",
            Component::EngineInlet => "engine-inlet",
            Component::EngineExit => "engine-exit",
            Component::Nozzle => "nozzle",
            Component::Afterbody => "afterbody",
            Component::Side => "side",
            Component::Base => "base",
            Component::Wing => "wing",
            Component::Elevator => "elevator",
            Component::UserMesh => "user-mesh",
        }
    }

    /// Whether the panel method integrates this component (the engine faces and the
    /// external nozzle belong to the propulsion model).
    pub fn is_aerodynamic(self) -> bool {
        !matches!(
            self,
            Component::EngineInlet | Component::EngineExit | Component::Nozzle
        )
    }

    /// Whether a boundary layer grows on it (wetted by the external flow).
    pub fn is_wetted(self) -> bool {
        !matches!(
            self,
            Component::EngineInlet | Component::EngineExit | Component::Base
        )
    }
}

/// Per-panel data, one entry per triangle, struct-of-arrays for the panel kernels.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panels {
    /// Area (m²).
    pub area: Vec<f64>,
    /// Centroid x (m): also the panel's axial station for the beam modes.
    pub cx: Vec<f64>,
    /// Centroid y (m).
    pub cy: Vec<f64>,
    /// Centroid z (m).
    pub cz: Vec<f64>,
    /// Outward unit normal, x.
    pub nx: Vec<f64>,
    /// Outward unit normal, y.
    pub ny: Vec<f64>,
    /// Outward unit normal, z.
    pub nz: Vec<f64>,
    /// Component tag.
    pub component: Vec<Component>,
    /// Distance along x from the component's leading edge (m), for the boundary layer.
    pub running_length: Vec<f64>,
}

impl Panels {
    /// Number of panels.
    pub fn len(&self) -> usize {
        self.area.len()
    }

    /// Whether there are no panels.
    pub fn is_empty(&self) -> bool {
        self.area.is_empty()
    }

    /// The axial station of each panel (its centroid x), for the beam mode shapes.
    pub fn axial_station(&self) -> &[f64] {
        &self.cx
    }
}

/// A closed triangle mesh: vertices, triangles and their panel data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Per-triangle data.
    pub panels: Panels,
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Mesh {
    /// A mesh of one component from vertices and counter-clockwise (seen from outside)
    /// triangles; zero-area triangles are dropped. Running lengths are measured from the
    /// smallest x.
    ///
    /// # Errors
    /// [`Error::MeshFile`](crate::Error::MeshFile) for an index past the vertices or a
    /// non-finite coordinate.
    pub fn from_triangles(
        vertices: Vec<[f64; 3]>,
        triangles: &[[u32; 3]],
        component: Component,
    ) -> crate::Result<Mesh> {
        let bad = |message: String| crate::Error::MeshFile { message };
        if let Some(v) = vertices
            .iter()
            .position(|v| v.iter().any(|c| !c.is_finite()))
        {
            return Err(bad(format!("vertex {v} has a non-finite coordinate")));
        }
        let x_min = vertices.iter().map(|v| v[0]).fold(f64::INFINITY, f64::min);
        let mut mesh = Mesh {
            vertices,
            ..Mesh::default()
        };
        for (k, &t) in triangles.iter().enumerate() {
            if t.iter().any(|&i| i as usize >= mesh.vertices.len()) {
                return Err(bad(format!(
                    "triangle {k} indexes past the {} vertices",
                    mesh.vertices.len()
                )));
            }
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            let n = cross(sub(b, a), sub(c, a));
            if dot(n, n) > 0.0 {
                let cx = (a[0] + b[0] + c[0]) / 3.0;
                mesh.push_triangle(t, component, cx - x_min);
            }
        }
        Ok(mesh)
    }

    /// The mesh of a lofted shell.
    pub(crate) fn from_shell(shell: super::loft::Shell<f64>) -> Mesh {
        let mut mesh = Mesh {
            vertices: shell.vertices,
            ..Mesh::default()
        };
        for ((&t, &component), &running) in shell
            .triangles
            .iter()
            .zip(&shell.component)
            .zip(&shell.running)
        {
            mesh.push_triangle(t, component, running);
        }
        mesh
    }

    /// Appends a triangle with its tag and running length, computing area, centroid and
    /// normal from the vertices.
    pub(crate) fn push_triangle(&mut self, t: [u32; 3], component: Component, running: f64) {
        let [a, b, c] = t.map(|i| self.vertices[i as usize]);
        let n = cross(sub(b, a), sub(c, a));
        let twice_area = dot(n, n).sqrt();
        let p = &mut self.panels;
        p.area.push(0.5 * twice_area);
        p.cx.push((a[0] + b[0] + c[0]) / 3.0);
        p.cy.push((a[1] + b[1] + c[1]) / 3.0);
        p.cz.push((a[2] + b[2] + c[2]) / 3.0);
        p.nx.push(n[0] / twice_area);
        p.ny.push(n[1] / twice_area);
        p.nz.push(n[2] / twice_area);
        p.component.push(component);
        p.running_length.push(running.max(1e-6));
        self.triangles.push(t);
    }

    /// Appends `other` (a separate shell), renumbering its vertices.
    pub fn append(&mut self, other: Mesh) {
        let offset = self.vertices.len() as u32;
        self.vertices.extend(other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
        let (p, q) = (&mut self.panels, other.panels);
        p.area.extend(q.area);
        p.cx.extend(q.cx);
        p.cy.extend(q.cy);
        p.cz.extend(q.cz);
        p.nx.extend(q.nx);
        p.ny.extend(q.ny);
        p.nz.extend(q.nz);
        p.component.extend(q.component);
        p.running_length.extend(q.running_length);
    }
}

/// Merges vertices with bit-identical coordinates (−0 and +0 are the same), so that
/// surfaces built piece by piece share their edges. Only looked up, never iterated: the
/// hash cannot change the mesh. The loft's own points weld with the fast, unkeyed FxHash;
/// a file's points must use a keyed hash (`RandomState`), since coordinates chosen to
/// collide under FxHash would make welding quadratic.
#[derive(Debug, Default)]
pub(crate) struct Welder<S = rustc_hash::FxBuildHasher> {
    index: std::collections::HashMap<[u64; 3], u32, S>,
    pub(crate) vertices: Vec<[f64; 3]>,
}

impl<S: std::hash::BuildHasher> Welder<S> {
    pub(crate) fn id(&mut self, p: [f64; 3]) -> u32 {
        let key = p.map(|c| (c + 0.0).to_bits());
        let next = self.vertices.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.vertices.push(p.map(|c| c + 0.0));
            next
        })
    }
}
