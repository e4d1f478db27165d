//! Every [`ahv::Error`] as an instance of its Python class (`ahv._errors`), with the
//! quantity, value and limit as attributes.

use ahv::error::{Limit, TrimLimit};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// `ahv.Error` and its subclasses, raised from a library error.
pub fn to_py(e: ahv::Error) -> PyErr {
    Python::attach(|py| build(py, &e).unwrap_or_else(|err| err))
}

/// The limit as text, as the library prints it ("in [0, 86000]").
fn limit_text(l: Limit) -> String {
    l.to_string()
}

fn trim_limit<'py>(py: Python<'py>, l: &TrimLimit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("quantity", l.quantity)?;
    d.set_item("bound", l.bound)?;
    d.set_item("value", l.value)?;
    Ok(d)
}

fn build(py: Python<'_>, e: &ahv::Error) -> Result<PyErr, PyErr> {
    use ahv::Error as E;
    let kw = PyDict::new(py);
    let class = match e {
        E::OutOfRange {
            quantity,
            value,
            limit,
        } => {
            kw.set_item("quantity", *quantity)?;
            kw.set_item("value", *value)?;
            kw.set_item("limit", limit_text(*limit))?;
            "OutOfRangeError"
        }
        E::DetachedShock {
            geometry,
            mach,
            deflection_deg,
            max_deflection_deg,
        } => {
            kw.set_item("geometry", *geometry)?;
            kw.set_item("mach", *mach)?;
            kw.set_item("deflection_deg", *deflection_deg)?;
            kw.set_item("max_deflection_deg", *max_deflection_deg)?;
            "DetachedShockError"
        }
        E::ThermalChoking {
            mach,
            ratio,
            max_ratio,
        } => {
            kw.set_item("mach", *mach)?;
            kw.set_item("ratio", *ratio)?;
            kw.set_item("max_ratio", *max_ratio)?;
            "ThermalChokingError"
        }
        E::VehicleFile { message } => {
            kw.set_item("detail", message)?;
            "VehicleFileError"
        }
        E::InvalidVehicle {
            key,
            value,
            constraint,
        } => {
            kw.set_item("key", *key)?;
            kw.set_item("value", *value)?;
            kw.set_item("constraint", constraint)?;
            "InvalidVehicleError"
        }
        E::MeshFile { message } => {
            kw.set_item("detail", message)?;
            "MeshFileError"
        }
        E::InletUnstart {
            mach,
            contraction,
            needed,
        } => {
            kw.set_item("mach", *mach)?;
            kw.set_item("contraction", *contraction)?;
            kw.set_item("needed", *needed)?;
            "InletUnstartError"
        }
        E::TrimNotFound {
            mach,
            altitude_m,
            reason,
            limit,
            residuals,
        } => {
            kw.set_item("mach", *mach)?;
            kw.set_item("altitude", *altitude_m)?;
            kw.set_item("reason", reason)?;
            match limit {
                Some(l) => kw.set_item("limit", trim_limit(py, l)?)?,
                None => kw.set_item("limit", py.None())?,
            }
            kw.set_item("residuals", PyList::new(py, residuals)?)?;
            "TrimError"
        }
        E::AtTime { time, error } => {
            kw.set_item("time", *time)?;
            kw.set_item("cause", build(py, error)?.into_value(py))?;
            "SimulationError"
        }
        E::NonFinite { quantity } => {
            kw.set_item("quantity", *quantity)?;
            "NonFiniteError"
        }
        E::Unsupported { what } => {
            kw.set_item("what", *what)?;
            "UnsupportedError"
        }
        E::File { path, message } => {
            kw.set_item("path", path)?;
            kw.set_item("detail", message)?;
            "FileError"
        }
        E::NoConvergence { solver, iterations } => {
            kw.set_item("solver", *solver)?;
            kw.set_item("iterations", *iterations)?;
            "ConvergenceError"
        }
        _ => "Error",
    };
    let module = py.import("ahv._errors")?;
    let cls = module.getattr(class)?;
    let instance = cls.call((e.to_string(),), Some(&kw))?;
    Ok(PyErr::from_value(instance))
}

/// A Python-side failure inside a callback, or any other non-library error, as
/// `RuntimeError` with its text.
pub fn runtime(message: impl Into<String>) -> PyErr {
    PyRuntimeError::new_err(message.into())
}

/// `ahv::Result<T>` → `PyResult<T>`.
pub trait IntoPy<T> {
    /// The library error as its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for ahv::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

/// An integer argument within `[lo, hi]` as `usize`: a negative or oversized value gives a
/// `ValueError` naming the argument and the range (not an `OverflowError`).
pub fn count(name: &str, value: i64, lo: u64, hi: u64) -> PyResult<usize> {
    let v = i128::from(value);
    if v < i128::from(lo) || v > i128::from(hi) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{name} = {value} is outside the valid range: must be an integer in [{lo}, {hi}]"
        )));
    }
    Ok(value as usize)
}

/// An I/O failure on `path` as `ahv.FileError`.
pub fn file_error(path: &std::path::Path, e: &std::io::Error) -> PyErr {
    to_py(ahv::Error::File {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}
