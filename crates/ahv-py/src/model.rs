//! `ahv.Model` (a vehicle with its physics: ẋ, exact Jacobians, trim, simulation) and
//! `ahv.Trim`.

use ahv::dynamics::{Method, simulate_sampled};
use ahv::linear::{INPUT_NAMES, state_names};
use ahv::model::Gravity;
use ahv::model::Model as _;
use ahv::study::{AnyModel, Physics};
use ahv::vehicle::Options;
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{IntoPy, runtime};
use crate::linear::LinearModel;
use crate::vehicle::Vehicle;

/// A 1-D array-like argument (list, tuple, any numeric dtype), converted to float64.
pub type Vector<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// The values of `v`, copied (the analyses run without the GIL: the caller's array must
/// not be read while Python may write it).
fn values(v: &Vector<'_>) -> Vec<f64> {
    v.as_array().to_vec()
}

/// A 2-D float array handed to Python.
pub type Matrix<'py> = Bound<'py, PyArray2<f64>>;

/// The physics of the command line's flags.
pub fn physics(
    modes: usize,
    viscous: bool,
    structure_temperature: f64,
    round_earth: bool,
    deflection_incidence: bool,
    first_mode_hz: Option<f64>,
    engine_limits: bool,
) -> Physics {
    let options = Options::default()
        .with_modes(modes)
        .with_viscous(viscous)
        .with_structure_temperature(structure_temperature)
        .with_gravity(if round_earth {
            Gravity::RoundEarth
        } else {
            Gravity::FlatEarth
        })
        .with_deflection_incidence(deflection_incidence);
    let mut p = Physics::full(options);
    p.first_mode_hz = first_mode_hz;
    p.engine_limits = engine_limits;
    p
}

/// A flight model: the vehicle with its physics. Immutable; pickles as its vehicle's TOML
/// and the physics arguments.
#[pyclass(frozen, module = "ahv._ahv")]
pub struct Model {
    pub(crate) vehicle: Py<Vehicle>,
    /// The `fit` argument it was made with (pickled with it), for a fitted model.
    pub(crate) fit: Option<Py<PyAny>>,
    pub(crate) physics: Physics,
    pub(crate) model: AnyModel,
}

impl Model {
    pub fn new(
        py: Python<'_>,
        vehicle: Py<Vehicle>,
        physics: Physics,
        fit: Option<Py<PyAny>>,
    ) -> PyResult<Model> {
        let d = vehicle.get().description.clone();
        let p = physics.clone();
        let model = py.detach(|| AnyModel::new(&d, &p)).py()?;
        Ok(Model {
            vehicle,
            fit,
            physics,
            model,
        })
    }

    /// Integrates from `x0` for `duration` s, sampling every `dt` s. The controls are `u`
    /// (held), or `controller(t, x) -> [δe, δT]` called once per sample and held over it
    /// (zero-order hold). RK4 at `dt` (or `step`), or Dormand–Prince 5(4) with `adaptive`.
    /// Returns `(time, states, controls, evaluations)`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn simulate_arrays<'py>(
        &self,
        py: Python<'py>,
        x0: Vector<'py>,
        u: Option<Vector<'py>>,
        controller: Option<Bound<'py, PyAny>>,
        duration: f64,
        dt: f64,
        adaptive: bool,
        step: Option<f64>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Matrix<'py>, Matrix<'py>, usize)> {
        let x0 = values(&x0);
        self.state(&x0)?;
        let held = match &u {
            Some(u) => Some(controls(&values(u))?),
            None => None,
        };
        if held.is_some() == controller.is_some() {
            return Err(PyValueError::new_err(
                "give exactly one of u (held controls) and controller (u = f(t, x))",
            ));
        }
        if adaptive && step.is_some() {
            return Err(PyValueError::new_err(
                "step is the fixed RK4 step: give it without adaptive (Dormand–Prince chooses its own)",
            ));
        }
        let method = if adaptive {
            Method::DormandPrince {
                rtol: 1e-8,
                atol: 1e-8,
            }
        } else {
            Method::Rk4 {
                step: step.unwrap_or(dt),
            }
        };
        let m = &self.model;
        let (traj, us) = match (held, controller) {
            (Some(u), _) => py
                .detach(|| simulate_sampled(m, &x0, |_, _| Ok(u), duration, dt, method))
                .py()?,
            (None, Some(f)) => {
                // The callback needs the interpreter: this one holds it.
                let mut failure: Option<PyErr> = None;
                let result = simulate_sampled(
                    m,
                    &x0,
                    |t, x| {
                        let call = || -> PyResult<[f64; 2]> {
                            let xs = PyArray1::from_slice(py, x);
                            let out = f.call1((t, xs))?;
                            let v: Vec<f64> = out.extract()?;
                            controls(&v)
                        };
                        call().map_err(|e| {
                            failure = Some(e);
                            ahv::Error::Unsupported {
                                what: "a control from the Python controller",
                            }
                        })
                    },
                    duration,
                    dt,
                    method,
                );
                match (result, failure) {
                    (_, Some(e)) => return Err(e),
                    (r, None) => r.py()?,
                }
            }
            (None, None) => unreachable!("checked above"),
        };
        let states: Vec<Vec<f64>> = traj.states;
        let us: Vec<Vec<f64>> = us.iter().map(|u| u.to_vec()).collect();
        Ok((
            PyArray1::from_vec(py, traj.time),
            PyArray2::from_vec2(py, &states).map_err(|e| runtime(e.to_string()))?,
            PyArray2::from_vec2(py, &us).map_err(|e| runtime(e.to_string()))?,
            traj.evaluations,
        ))
    }

    fn state(&self, x: &[f64]) -> PyResult<()> {
        let n = self.model.states();
        if x.len() != n {
            return Err(PyValueError::new_err(format!(
                "state length = {} is outside the valid range: must be {n} (5 + 2 × {} modes)",
                x.len(),
                self.model.modes()
            )));
        }
        finite("state", x)
    }
}

/// A serialisable value as Python data (through its JSON form: the command line's keys).
pub(crate) fn loads<'py, T: serde::Serialize>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| runtime(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

pub(crate) fn finite(what: &str, v: &[f64]) -> PyResult<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(PyValueError::new_err(format!(
            "{what}[{i}] = {} is outside the valid range: must be a finite number",
            v[i]
        ))),
        None => Ok(()),
    }
}

fn controls(u: &[f64]) -> PyResult<[f64; 2]> {
    match u {
        [e, f] => {
            finite("controls", u)?;
            Ok([*e, *f])
        }
        _ => Err(PyValueError::new_err(format!(
            "controls length = {} is outside the valid range: must be 2 (elevator rad, fer)",
            u.len()
        ))),
    }
}

fn matrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect();
    // Rectangular by construction.
    PyArray2::from_vec2(py, &rows).unwrap_or_else(|_| PyArray2::zeros(py, [0, 0], false))
}

#[pymethods]
impl Model {
    /// The vehicle.
    #[getter]
    fn vehicle(&self, py: Python<'_>) -> Py<Vehicle> {
        self.vehicle.clone_ref(py)
    }

    /// Flexible modes n (the state has 5 + 2n entries).
    #[getter]
    fn modes(&self) -> usize {
        self.model.modes()
    }

    /// State names with units: V_m_s, alpha_rad, Q_rad_s, theta_rad, h_m, eta1…, eta_dot1….
    #[getter]
    fn states(&self) -> Vec<String> {
        state_names(self.model.modes())
    }

    /// Input names with units: elevator_rad, fer.
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        INPUT_NAMES.to_vec()
    }

    /// The physics as JSON text, as every result of the command line records it.
    fn physics_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.physics).map_err(|e| runtime(e.to_string()))
    }

    /// ẋ at state `x` and controls `u = [δe, δT]`.
    fn derivatives<'py>(
        &self,
        py: Python<'py>,
        x: Vector<'py>,
        u: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (x, u) = (values(&x), controls(&values(&u))?);
        let x = x.as_slice();
        self.state(x)?;
        let m = &self.model;
        let dx = py.detach(|| m.derivatives_f64(x, &u)).py()?;
        Ok(PyArray1::from_vec(py, dx))
    }

    /// The exact Jacobians `(A, B) = (∂ẋ/∂x, ∂ẋ/∂u)` at `(x, u)` (forward-mode derivatives:
    /// the vehicle's SIMD tangent pass, dual numbers otherwise).
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        x: Vector<'py>,
        u: Vector<'py>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>)> {
        let (x, u) = (values(&x), controls(&values(&u))?);
        let x = x.as_slice();
        self.state(x)?;
        let m = &self.model;
        let (a, b) = py.detach(|| ahv::linalg::model_jacobian(m, x, &u)).py()?;
        Ok((matrix(py, &a), matrix(py, &b)))
    }

    /// Thrust, lift, drag, moment (N, N·m), q (Pa), Mach, C_T and L/D at `(x, u)`, keyed
    /// as the command line's JSON (`thrust_N`, `dynamic_pressure_Pa`, …).
    fn outputs<'py>(
        &self,
        py: Python<'py>,
        x: Vector<'py>,
        u: Vector<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (x, u) = (values(&x), controls(&values(&u))?);
        let x = x.as_slice();
        self.state(x)?;
        let m = &self.model;
        let o = py.detach(|| m.outputs(x, &u)).py()?;
        loads(py, &o)
    }

    /// Simulates from `x0` : a dict of arrays keyed by state name
    /// with `time_s`, `elevator_rad`, `fer` and `evaluations`, or with `dataset=True` an
    /// `xarray.Dataset` with units.
    #[pyo3(signature = (x0, u=None, controller=None, duration=10.0, dt=0.01, adaptive=false, step=None, dataset=false))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        slf: &Bound<'py, Self>,
        x0: Vector<'py>,
        u: Option<Vector<'py>>,
        controller: Option<Bound<'py, PyAny>>,
        duration: f64,
        dt: f64,
        adaptive: bool,
        step: Option<f64>,
        dataset: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let (t, x, us, n) = slf
            .get()
            .simulate_arrays(py, x0, u, controller, duration, dt, adaptive, step)?;
        py.import("ahv._py")?
            .getattr("simulation")?
            .call1((slf, t, x, us, n, dataset))
    }

    /// A `control.NonlinearIOSystem` whose right-hand side is this model (states x,
    /// inputs [δe, δT], outputs x); `trim.x`, `trim.u` is an equilibrium of it.
    fn to_nlsys<'py>(
        slf: &Bound<'py, Self>,
        trim: &Bound<'py, Trim>,
    ) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("ahv._py")?
            .getattr("to_nlsys")?
            .call1((slf, trim))
    }

    /// Trimmed level cruise at Mach `mach` and altitude `altitude` (m).
    fn trim(slf: &Bound<'_, Self>, mach: f64, altitude: f64) -> PyResult<Trim> {
        let py = slf.py();
        let m = &slf.get().model;
        let (t, lift_to_drag) = py
            .detach(|| -> ahv::Result<_> {
                let t = ahv::trim::trim(m, mach, altitude)?;
                let l = m.outputs(&t.state, &[t.elevator, t.fer])?.lift_to_drag;
                Ok((t, l))
            })
            .py()?;
        Ok(Trim {
            trim: t,
            lift_to_drag,
            model: slf.clone().unbind(),
        })
    }

    /// The linear model at `trim`: A, B, C, D with names, poles, zeros, participation.
    fn linearize(slf: &Bound<'_, Self>, trim: &Trim) -> PyResult<LinearModel> {
        LinearModel::at(slf, trim)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let this = slf.get();
        let o = this.physics.options;
        let kwargs = PyDict::new(py);
        kwargs.set_item("modes", o.modes)?;
        kwargs.set_item("viscous", o.viscous)?;
        kwargs.set_item("structure_temperature", o.structure_temperature)?;
        kwargs.set_item("round_earth", o.gravity == Gravity::RoundEarth)?;
        kwargs.set_item("deflection_incidence", o.deflection_incidence)?;
        kwargs.set_item("first_mode_hz", this.physics.first_mode_hz)?;
        kwargs.set_item("engine_limits", this.physics.engine_limits)?;
        if let Some(f) = &this.fit {
            kwargs.set_item("fit", f.clone_ref(py))?;
        }
        let rebuild = py.import("ahv._py")?.getattr("model")?;
        let args = PyTuple::new(
            py,
            [
                this.vehicle
                    .get()
                    .toml
                    .clone()
                    .into_pyobject(py)?
                    .into_any(),
                kwargs.into_any(),
            ],
        )?;
        Ok((rebuild, args))
    }

    fn __repr__(&self) -> String {
        let o = self.physics.options;
        let source = match &self.physics.source {
            ahv::study::Source::Fitted { name, .. } => format!("fitted {name:?}, "),
            _ => String::new(),
        };
        format!(
            "Model({source}modes={}, viscous={}, structure_temperature={} K)",
            o.modes,
            if o.viscous { "True" } else { "False" },
            o.structure_temperature
        )
    }
}

/// A trimmed level-flight condition (`Model.trim`).
#[pyclass(frozen, module = "ahv._ahv")]
pub struct Trim {
    pub(crate) trim: ahv::trim::Trim,
    pub(crate) lift_to_drag: f64,
    pub(crate) model: Py<Model>,
}

#[pymethods]
impl Trim {
    /// Mach number.
    #[getter]
    fn mach(&self) -> f64 {
        self.trim.mach
    }
    /// Altitude (m).
    #[getter]
    fn altitude(&self) -> f64 {
        self.trim.altitude
    }
    /// Angle of attack (rad).
    #[getter]
    fn alpha(&self) -> f64 {
        self.trim.alpha
    }
    /// Elevator deflection (rad, trailing edge down positive).
    #[getter]
    fn elevator(&self) -> f64 {
        self.trim.elevator
    }
    /// Fuel equivalence ratio δT.
    #[getter]
    fn fer(&self) -> f64 {
        self.trim.fer
    }
    /// Static modal displacements η.
    #[getter]
    fn eta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.trim.eta)
    }
    /// The trimmed state x (V, α, Q, θ, h, η…, η̇…); a copy, as every array returned.
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.trim.state)
    }
    /// The trimmed controls u = [δe (rad), δT].
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &[self.trim.elevator, self.trim.fer])
    }
    /// Scaled residual (∞-norm) at the solution.
    #[getter]
    fn residual(&self) -> f64 {
        self.trim.residual
    }
    /// Newton iterations used.
    #[getter]
    fn iterations(&self) -> usize {
        self.trim.iterations
    }
    /// L/D at the trim.
    #[getter]
    fn lift_to_drag(&self) -> f64 {
        self.lift_to_drag
    }
    /// The model it trims.
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<Model> {
        self.model.clone_ref(py)
    }

    /// The trim as a dict, keyed as `ahv trim --json` (angles in degrees there).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.to_json()?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The trim as JSON text, exactly as `ahv trim --json` prints it.
    fn to_json(&self) -> PyResult<String> {
        let r = ahv::study::trim::TrimResult {
            trim: self.trim.clone(),
            lift_to_drag: self.lift_to_drag,
            physics: self.model.get().physics.clone(),
        };
        serde_json::to_string(&r).map_err(|e| runtime(e.to_string()))
    }

    /// The linear model at this trim.
    fn linearize(&self, py: Python<'_>) -> PyResult<LinearModel> {
        let model = self.model.bind(py);
        LinearModel::at(model, self)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        // A trim is rebuilt by trimming again: deterministic, bit-identical.
        let py = slf.py();
        let this = slf.get();
        let rebuild = py.import("ahv._py")?.getattr("trim")?;
        let args = PyTuple::new(
            py,
            [
                this.model.clone_ref(py).into_any(),
                this.trim.mach.into_pyobject(py)?.into_any().unbind(),
                this.trim.altitude.into_pyobject(py)?.into_any().unbind(),
            ],
        )?;
        Ok((rebuild, args))
    }

    fn __repr__(&self) -> String {
        let t = &self.trim;
        format!(
            "Trim(Mach {}, {} m: alpha {:.4}°, elevator {:.4}°, fer {:.4}, L/D {:.3}, {} iterations)",
            t.mach,
            t.altitude,
            t.alpha.to_degrees(),
            t.elevator.to_degrees(),
            t.fer,
            self.lift_to_drag,
            t.iterations
        )
    }

    fn _repr_html_(&self) -> String {
        let t = &self.trim;
        let row = |k: &str, v: String| {
            format!("<tr><th style=\"text-align:left\">{k}</th><td>{v}</td></tr>")
        };
        let mut s = String::from("<table><caption>ahv trim</caption>");
        s += &row("Mach", t.mach.to_string());
        s += &row("altitude (m)", t.altitude.to_string());
        s += &row("α (deg)", format!("{:.4}", t.alpha.to_degrees()));
        s += &row("δe (deg)", format!("{:.4}", t.elevator.to_degrees()));
        s += &row("δT", format!("{:.4}", t.fer));
        for (i, e) in t.eta.iter().enumerate() {
            s += &row(&format!("η{}", i + 1), format!("{e:.6}"));
        }
        s += &row("L/D", format!("{:.3}", self.lift_to_drag));
        s += &row(
            "residual",
            format!("{:.2e} ({} iterations)", t.residual, t.iterations),
        );
        s + "</table>"
    }
}
