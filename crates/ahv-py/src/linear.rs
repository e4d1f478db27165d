//! `ahv.LinearModel`: the state-space model at a trim with its names, poles, zeros and
//! participation — what `ahv linearize --json` prints.

use ahv::linear::{analyse, siso_zeros};
use ahv::study::linear::LinearResult;
use nalgebra::DMatrix;
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{IntoPy, runtime};
use crate::model::{Model, Trim};

/// The linear model `δẋ = A δx + B δu`, `y = C δx + D δu` at a trim.
#[pyclass(frozen, module = "ahv._ahv")]
pub struct LinearModel {
    result: LinearResult,
    trim: Py<Trim>,
}

fn dmatrix(rows: &[Vec<f64>]) -> DMatrix<f64> {
    let (n, m) = (rows.len(), rows.first().map_or(0, Vec::len));
    DMatrix::from_fn(n, m, |i, j| rows[i][j])
}

fn array<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray2::from_vec2(py, rows).map_err(|e| runtime(e.to_string()))
}

/// The index of `name` in `names`: the full name (`gamma_rad`), the name before its unit
/// (`gamma`), or the index.
fn pick(what: &str, names: &[&str], key: &Bound<'_, PyAny>) -> PyResult<usize> {
    if key.is_instance_of::<pyo3::types::PyBool>() {
        // A bool is an int to Python; as a channel it is a mistake.
    } else if let Ok(i) = key.extract::<usize>() {
        if i < names.len() {
            return Ok(i);
        }
    } else if let Ok(s) = key.extract::<String>() {
        let short = |n: &str| n.split('_').next().unwrap_or(n).to_string();
        if let Some(i) = names.iter().position(|n| *n == s || short(n) == s) {
            return Ok(i);
        }
    }
    Err(PyValueError::new_err(format!(
        "{what} {key} is not one of {names:?} (or their index)"
    )))
}

impl LinearModel {
    pub fn at(model: &Bound<'_, Model>, trim: &Trim) -> PyResult<LinearModel> {
        let py = model.py();
        let m = model.get();
        let theirs = trim.model.get();
        let same_vehicle = theirs.vehicle.get().description == m.vehicle.get().description;
        if !trim.model.is(model) && (theirs.physics != m.physics || !same_vehicle) {
            return Err(PyValueError::new_err(
                "the trim was found on another vehicle or with other physics: trim this model",
            ));
        }
        let t = trim.trim.clone();
        let inner = &m.model;
        let physics = &m.physics;
        let result = py
            .detach(|| -> ahv::Result<LinearResult> {
                let a = analyse(inner, &t.state, &[t.elevator, t.fer])?;
                Ok(LinearResult::from_analysis(
                    t.mach,
                    t.altitude,
                    t.clone(),
                    &a,
                    physics,
                ))
            })
            .py()?;
        let trim = Py::new(
            py,
            Trim {
                trim: trim.trim.clone(),
                lift_to_drag: trim.lift_to_drag,
                model: model.clone().unbind(),
            },
        )?;
        Ok(LinearModel { result, trim })
    }
}

#[pymethods]
impl LinearModel {
    /// State matrix A.
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array(py, &self.result.a)
    }
    /// Input matrix B (columns δe, δT).
    #[getter(B)]
    fn b<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array(py, &self.result.b)
    }
    /// Output matrix C (rows γ, V, h, α, θ, Q).
    #[getter(C)]
    fn c<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array(py, &self.result.c)
    }
    /// Feedthrough D (zero).
    #[getter(D)]
    fn d<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array(py, &self.result.d)
    }
    /// State names with units.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.result.states.clone()
    }
    /// Input names with units.
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        self.result.inputs.clone()
    }
    /// Output names with units.
    #[getter]
    fn outputs(&self) -> Vec<&'static str> {
        self.result.outputs.clone()
    }
    /// The trim it linearizes about.
    #[getter]
    fn trim(&self, py: Python<'_>) -> Py<Trim> {
        self.trim.clone_ref(py)
    }
    /// Largest relative disagreement of A, B with central differences (a check).
    #[getter]
    fn derivative_check(&self) -> f64 {
        self.result.derivative_check_max_rel
    }

    /// The poles (eigenvalues of A), by decreasing frequency.
    fn poles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        let p: Vec<Complex64> = self
            .result
            .poles
            .iter()
            .map(|p| Complex64::new(p.re, p.im))
            .collect();
        PyArray1::from_vec(py, p)
    }

    /// The poles with their frequency (rad/s), damping ratio and mode name.
    fn pole_table<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.result
            .poles
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("re", p.re)?;
                d.set_item("im", p.im)?;
                d.set_item("frequency_rad_s", p.frequency_rad_s)?;
                d.set_item("damping", p.damping)?;
                d.set_item("kind", p.kind)?;
                d.set_item("right_half_plane", p.re > 0.0)?;
                Ok(d)
            })
            .collect()
    }

    /// Transmission zeros of the channel `input` → `output` (names as in `inputs` and
    /// `outputs`, with or without their unit, or indices), by increasing magnitude.
    fn zeros<'py>(
        &self,
        py: Python<'py>,
        input: &Bound<'py, PyAny>,
        output: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let i = pick("input", &self.result.inputs, input)?;
        let o = pick("output", &self.result.outputs, output)?;
        let a = dmatrix(&self.result.a);
        let b: Vec<f64> = self.result.b.iter().map(|r| r[i]).collect();
        let c = self.result.c[o].clone();
        let z = py.detach(|| siso_zeros(&a, &b, &c)).py()?;
        Ok(PyArray1::from_vec(
            py,
            z.iter().map(|z| Complex64::new(z.re, z.im)).collect(),
        ))
    }

    /// Participation factors, `participation()[mode, state]`, each row summing to 1 (the
    /// paper's mode sensitivity, Tables 4–5), modes in the order of `poles()`.
    fn participation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        array(py, &self.result.participation)
    }

    /// A `control.StateSpace` with the state, input and output names (python-control).
    fn to_control<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("ahv._py")?
            .getattr("to_control")?
            .call1((slf,))
    }

    /// The linear model as a dict, keyed as `ahv linearize --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.to_json()?,))
    }

    /// The linear model as JSON text, exactly as `ahv linearize --json` prints it.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.result).map_err(|e| runtime(e.to_string()))
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        // Rebuilt by linearizing its (pickled) trim again: the same bits.
        let py = slf.py();
        let rebuild = py.import("ahv._py")?.getattr("linearize")?;
        Ok((rebuild, PyTuple::new(py, [slf.get().trim.clone_ref(py)])?))
    }

    fn __repr__(&self) -> String {
        let unstable = self.result.poles.iter().filter(|p| p.re > 0.0).count();
        format!(
            "LinearModel({} states at Mach {}, {} m; {} poles, {unstable} in the right half-plane)",
            self.result.states.len(),
            self.result.mach,
            self.result.altitude,
            self.result.poles.len()
        )
    }

    /// The named-pole table with right-half-plane flags, for Jupyter.
    fn _repr_html_(&self) -> String {
        let mut s = format!(
            "<table><caption>ahv linear model at Mach {}, {} m ({} states)</caption>\
             <tr><th>pole</th><th>ω (rad/s)</th><th>ζ</th><th>mode</th><th>RHP</th></tr>",
            self.result.mach,
            self.result.altitude,
            self.result.states.len()
        );
        for p in &self.result.poles {
            let sign = if p.im < 0.0 { '−' } else { '+' };
            s += &format!(
                "<tr><td>{:.4} {sign} {:.4}i</td><td>{:.4}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                p.re,
                p.im.abs(),
                p.frequency_rad_s,
                if p.im == 0.0 {
                    "—".to_string()
                } else {
                    format!("{:.4}", p.damping)
                },
                p.kind,
                if p.re > 0.0 { "<b>yes</b>" } else { "" }
            );
        }
        s + "</table>"
    }
}
