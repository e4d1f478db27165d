//! Any closed mesh's coefficient sensitivities from its generator's vertex derivatives.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::IntoPy as _;
use ahv::aero::{AeroModel, DahlemBuckK, Reference};
use ahv::description::PressureMethod;
use ahv::study::sensitivity::mesh::{MeshSensitivityRequest, VertexSensitivities};

/// A pressure method by its name (`"tangent-wedge"`, `"prandtl-meyer"`, …).
fn method(name: &str) -> PyResult<PressureMethod> {
    serde_json::from_value(serde_json::Value::String(name.into()))
        .map_err(|_| PyValueError::new_err(format!("unknown pressure method '{name}'")))
}

/// The exact dC_L, dC_D, dC_m, dC_A, dC_N of the closed STL body `mesh` with respect to the
/// parameters of `vertex_sensitivities` (the hypervehicle / PySAGAS CSV: `x, y, z`, then
/// `dxd<p>, dyd<p>, dzd<p>` per parameter, one row per vertex) at Mach `mach` and angle of
/// attack `alpha` (rad), inviscid (`ahv aero --mesh … --vertex-sensitivities … --json`), as an
/// `xarray.DataArray` over (parameter, coefficient); the coefficients in `attrs`.
#[pyfunction]
#[pyo3(signature = (mesh, vertex_sensitivities, mach, alpha, ref_area, ref_length, moment_ref=(0.0, 0.0, 0.0), windward="tangent-wedge", leeward="prandtl-meyer"))]
#[allow(clippy::too_many_arguments)] // the Python keyword arguments
pub fn mesh_sensitivity<'py>(
    py: Python<'py>,
    mesh: PathBuf,
    vertex_sensitivities: PathBuf,
    mach: f64,
    alpha: f64,
    ref_area: f64,
    ref_length: f64,
    moment_ref: (f64, f64, f64),
    windward: &str,
    leeward: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let (windward, leeward) = (method(windward)?, method(leeward)?);
    let stl = crate::vehicle::read_bytes(&mesh, ahv::io::limits::MESH_FILE)?;
    let csv = crate::vehicle::read_bytes(&vertex_sensitivities, ahv::io::limits::MESH_FILE)?;
    let csv = String::from_utf8(csv)
        .map_err(|_| PyValueError::new_err("vertex sensitivities: not UTF-8 text"))?;
    let result = py
        .detach(|| -> ahv::Result<_> {
            let mesh = ahv::geometry::stl::read_stl(&stl)?;
            let model = AeroModel::from_mesh(
                &mesh,
                |_| (windward, leeward, DahlemBuckK::Newtonian),
                Reference {
                    area: ref_area,
                    length: ref_length,
                    moment: [moment_ref.0, moment_ref.1, moment_ref.2],
                },
            )?;
            let s = VertexSensitivities::from_csv(&csv, &mesh)?;
            MeshSensitivityRequest { mach, alpha }.run(&model, &mesh, &s)
        })
        .py()?;
    let text = serde_json::to_string(&result).map_err(|e| crate::errors::runtime(e.to_string()))?;
    let value = py.import("json")?.call_method1("loads", (text,))?;
    py.import("ahv._py")?
        .getattr("mesh_sensitivity")?
        .call1((value,))
}
