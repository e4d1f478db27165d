//! `import ahv`: the library's study layer for Python — numpy in and out, typed exceptions,
//! immutable picklable objects, the GIL released for every analysis.
//!
//! This crate is the native half (`ahv._ahv`); the Python half (`python/ahv`) adds the
//! conveniences that belong to Python: broadcasting, python-control and xarray hand-offs,
//! the exception classes. Every number is SI with angles in radians unless a name says
//! `_deg`.

mod errors;
mod linear;
mod mesh;
mod model;
mod pool;
mod vehicle;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _ahv(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<model::Model>()?;
    m.add_class::<model::Trim>()?;
    m.add_class::<linear::LinearModel>()?;
    m.add_function(wrap_pyfunction!(mesh::mesh_sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(pool::set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(pool::get_num_threads, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
