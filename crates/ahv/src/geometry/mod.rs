//! Parametric vehicle geometry: Table 1 parameters → closed, tagged triangle mesh, the
//! engine flow path, properties, checks and exports.
//!
//! The body, nacelle and wings are one lofted shell (`body`); each elevator is a closed
//! slab of its own (`elevator`), rotated in place by [`Geometry::set_elevator`] without
//! re-allocating anything. Frame: x aft from the nose, y starboard, z up.
//!
//! ```
//! use ahv::{description::Description, geometry::Geometry};
//! let g = Geometry::new(&Description::default_vehicle())?;
//! let report = g.mesh.check();
//! assert!(report.is_closed() && report.volume > 0.0);
//! # Ok::<(), ahv::Error>(())
//! ```

mod body;
mod check;
pub mod elevator;
pub mod export;
mod loft;
mod mesh;
pub mod profile;
pub mod stl;
mod tangent;

use std::ops::Range;

pub use check::MeshCheck;
pub use elevator::ElevatorShape;
pub use mesh::{Component, Mesh, Panels};
pub use profile::Profile;
pub use tangent::{GeometryTangent, PanelTangent};

use crate::description::Description;
use crate::error::Result;
use crate::parameters::{Seed, Values};
use crate::scalar::Scalar;

/// The engine flow path, for the propulsion model (Table 2 stations), in body axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlowPath<T = f64> {
    /// Forebody compression ramp angle τ1 (rad), the turning of paper eq. 36 at α = 0.
    pub ramp_angle: T,
    /// Station where the forebody shock starts: the nose (m).
    pub ramp_start_x: T,
    /// Cowl-lip station, station 1 (m).
    pub cowl_lip_x: T,
    /// Cowl-lip height, the engine bottom Y_E (m).
    pub cowl_lip_z: T,
    /// Inlet height at the lip, forebody to cowl (m).
    pub inlet_height: T,
    /// Engine width W_E (m).
    pub width: T,
    /// Nozzle exit station, station 9 (m).
    pub exit_x: T,
    /// Exit face height (m).
    pub exit_height: T,
    /// Station where the external nozzle (afterbody) ends, station 10: the base (m).
    pub afterbody_end_x: T,
    /// Lip face area h_lip·W_E, the inlet's geometric entry (m²).
    pub inlet_area: T,
    /// Combustor area A3 = A4 = inlet area / internal contraction (m²).
    pub combustor_area: T,
    /// Exit face area h_exit·W_E, where the internal nozzle ends (m²), station 9.
    pub exit_area: T,
    /// Internal nozzle area ratio A9/A4, from the two areas above.
    pub nozzle_area_ratio: T,
}

/// The generated vehicle: mesh, engine flow path, elevator hinge and profile.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// The whole closed surface.
    pub mesh: Mesh,
    /// The engine's own description.
    pub flow_path: FlowPath,
    /// The outline the mesh was lofted from.
    pub profile: Profile,
    /// Right elevator shape (the left one is its mirror).
    pub elevator: ElevatorShape,
    elevator_panels: Range<usize>,
    elevator_vertices: Range<usize>,
    /// Undeflected elevator vertices and panel centroids and normals `[cx, cz, nx, nz]`.
    reference_vertices: Vec<[f64; 3]>,
    reference_panels: Vec<[f64; 4]>,
    deflection: f64,
}

/// Areas and extents of a mesh.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Properties {
    /// Wetted area of each component present (m²), in component order.
    pub wetted_area: Vec<(Component, f64)>,
    /// Total surface area (m²).
    pub total_area: f64,
    /// Planform area: projection on the x–y plane (m²).
    pub planform_area: f64,
    /// Enclosed volume (m³).
    pub volume: f64,
    /// Bounding box minimum corner (m).
    pub bbox_min: [f64; 3],
    /// Bounding box maximum corner (m).
    pub bbox_max: [f64; 3],
    /// Number of panels.
    pub panels: usize,
}

impl Geometry {
    /// Generates the vehicle described by `d`.
    ///
    /// # Errors
    /// [`Error::InvalidVehicle`](crate::Error::InvalidVehicle) if `d` is not valid.
    pub fn new(d: &Description) -> Result<Geometry> {
        d.validate()?;
        let p = Profile::new(d)?;
        let (right, left) = elevators(&p, d, &Values);
        let mut shell = body::build(&p, &d.mesh);
        let (first_panel, first_vertex) = (shell.triangles.len(), shell.vertices.len());
        shell.append(elevator::build(&right, &right, d.mesh.elevator_points));
        shell.append(elevator::build(&left, &left, d.mesh.elevator_points));
        let mesh = Mesh::from_shell(shell);
        let flow_path = FlowPath::of(&p, d, &Values)?;
        let elevator = right;
        let q = &mesh.panels;
        let reference_panels = (first_panel..q.len())
            .map(|i| [q.cx[i], q.cz[i], q.nx[i], q.nz[i]])
            .collect();
        Ok(Geometry {
            elevator_panels: first_panel..mesh.panels.len(),
            elevator_vertices: first_vertex..mesh.vertices.len(),
            reference_vertices: mesh.vertices[first_vertex..].to_vec(),
            reference_panels,
            mesh,
            flow_path,
            profile: p,
            elevator,
            deflection: 0.0,
        })
    }

    /// The panels of both elevators, a contiguous range of the panel arrays.
    pub fn elevator_panels(&self) -> Range<usize> {
        self.elevator_panels.clone()
    }

    /// The undeflected elevator panels as `[cx, cz, nx, nz]`, one per panel of
    /// [`Geometry::elevator_panels`], and the hinge line `(x, z)`.
    pub fn elevator_reference(&self) -> (&[[f64; 4]], (f64, f64)) {
        (
            &self.reference_panels,
            (self.elevator.hinge_x, self.elevator.hinge_z),
        )
    }

    /// The current elevator deflection δe (rad).
    pub fn elevator_deflection(&self) -> f64 {
        self.deflection
    }

    /// Sets the elevator deflection δe (rad, trailing edge down positive), rotating the
    /// elevator vertices, centroids and normals in place from their undeflected positions.
    pub fn set_elevator(&mut self, delta: f64) {
        self.deflection = delta;
        let (hx, hz) = (self.elevator.hinge_x, self.elevator.hinge_z);
        let vertices = &mut self.mesh.vertices[self.elevator_vertices.clone()];
        for (v, &[x, y, z]) in vertices.iter_mut().zip(&self.reference_vertices) {
            let (rx, rz) = elevator::rotate_about_hinge(x - hx, z - hz, delta);
            *v = [hx + rx, y, hz + rz];
        }
        let p = &mut self.mesh.panels;
        for (i, &[cx, cz, nx, nz]) in self.elevator_panels.clone().zip(&self.reference_panels) {
            let (rx, rz) = elevator::rotate_about_hinge(cx - hx, cz - hz, delta);
            p.cx[i] = hx + rx;
            p.cz[i] = hz + rz;
            (p.nx[i], p.nz[i]) = elevator::rotate_about_hinge(nx, nz, delta);
        }
    }
}

/// The right and left elevator shapes of profile `p`, in `T`.
fn elevators<T: Scalar>(
    p: &Profile<T>,
    d: &Description,
    seed: &impl Seed<T>,
) -> (ElevatorShape<T>, ElevatorShape<T>) {
    let half_w = p.width * 0.5;
    let span = seed.value("elevator.span", d.elevator.span);
    let right = ElevatorShape {
        hinge_x: p.wing_te,
        hinge_z: p.wing_z,
        chord: seed.value("elevator.chord", d.elevator.chord),
        y_range: (half_w, half_w + span),
        thickness: seed.value("elevator.thickness", d.elevator.thickness),
    };
    let left = ElevatorShape {
        y_range: (-half_w - span, -half_w),
        ..right
    };
    (right, left)
}

impl<T: Scalar> FlowPath<T> {
    /// The flow path of profile `p` and the engine of `d`, in `T`.
    ///
    /// # Errors
    /// [`Error::InvalidVehicle`](crate::Error::InvalidVehicle) for an internal contraction
    /// that makes the internal nozzle converge.
    fn of(p: &Profile<T>, d: &Description, seed: &impl Seed<T>) -> Result<FlowPath<T>> {
        let contraction = seed.value("engine.internal_contraction", d.engine.internal_contraction);
        let flow_path = FlowPath {
            ramp_angle: p.ramp_angle,
            ramp_start_x: T::cst(0.0),
            cowl_lip_x: p.x_lip,
            cowl_lip_z: p.cowl_z,
            inlet_height: p.inlet_height(),
            width: p.engine_width,
            exit_x: p.x_exit,
            exit_height: p.exit_height(),
            afterbody_end_x: p.length,
            inlet_area: p.inlet_height() * p.engine_width,
            combustor_area: p.inlet_height() * p.engine_width / contraction,
            exit_area: p.exit_height() * p.engine_width,
            nozzle_area_ratio: p.exit_height() * contraction / p.inlet_height(),
        };
        if flow_path.nozzle_area_ratio.re() < 1.0 {
            return Err(crate::Error::InvalidVehicle {
                key: "engine.internal_contraction",
                value: d.engine.internal_contraction,
                constraint: format!(
                    "≥ inlet height / exit height = {:.4} (the internal nozzle must diverge)",
                    (p.inlet_height() / p.exit_height()).re()
                ),
            });
        }
        Ok(flow_path)
    }
}

impl Mesh {
    /// Areas, volume and extents.
    pub fn properties(&self) -> Properties {
        let p = &self.panels;
        let mut wetted = [0.0; Component::ALL.len()];
        let mut present = [false; Component::ALL.len()];
        let (mut total, mut planform, mut volume) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            let c = p.component[i] as usize;
            present[c] = true;
            if p.component[i].is_wetted() {
                wetted[c] += p.area[i];
            }
            total += p.area[i];
            planform += p.area[i] * p.nz[i].max(0.0);
            volume += p.area[i] * (p.cx[i] * p.nx[i] + p.cy[i] * p.ny[i] + p.cz[i] * p.nz[i]);
        }
        let mut bbox_min = [f64::INFINITY; 3];
        let mut bbox_max = [f64::NEG_INFINITY; 3];
        for v in &self.vertices {
            for k in 0..3 {
                bbox_min[k] = bbox_min[k].min(v[k]);
                bbox_max[k] = bbox_max[k].max(v[k]);
            }
        }
        Properties {
            wetted_area: Component::ALL
                .iter()
                .filter(|c| present[**c as usize] && c.is_wetted())
                .map(|&c| (c, wetted[c as usize]))
                .collect(),
            total_area: total,
            planform_area: planform,
            volume: volume / 3.0,
            bbox_min,
            bbox_max,
            panels: p.len(),
        }
    }
}

#[cfg(test)]
mod tests;
