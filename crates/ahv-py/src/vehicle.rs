//! `ahv.Vehicle`: a vehicle description, immutable, picklable from its TOML text.

use std::sync::OnceLock;

use ahv::aero::FlowCondition;
use ahv::description::{DEFAULT_TOML, Description};
use ahv::study::aero::{AeroBody, AeroSweepRequest};
use ahv::study::engine::EngineRequest;
use ahv::study::linear::{PoleZeroRequest, Swept};
use ahv::study::structure::ModesRequest;
use ahv::study::trim::TrimMapRequest;
use ahv::vehicle::Options;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{IntoPy, count, file_error, runtime};
use crate::model::{Matrix, Model, physics};
use crate::pool::install;

/// Vertices, triangles and component names.
type MeshArrays<'py> = (Matrix<'py>, Bound<'py, PyArray2<u32>>, Vec<&'static str>);

/// A vehicle description (the TOML file of the command line), validated.
#[pyclass(frozen, module = "ahv._ahv")]
pub struct Vehicle {
    pub(crate) description: Description,
    /// The text it was read from: what pickling and `to_toml` give back.
    pub(crate) toml: String,
    /// The panel model, built at the first `aero` call and kept (tens of ms to build).
    body: OnceLock<AeroBody>,
}

impl Vehicle {
    pub(crate) fn parse(text: &str) -> PyResult<Vehicle> {
        Vehicle::parse_text(text).py()
    }

    fn parse_text(text: &str) -> ahv::Result<Vehicle> {
        Ok(Vehicle {
            description: Description::from_toml(text)?,
            toml: text.to_string(),
            body: OnceLock::new(),
        })
    }
}

impl Vehicle {
    /// Aerodynamic coefficients at scattered conditions (1-D arrays of equal length; the
    /// Python `aero` broadcasts): columns `CL, CD, Cm, CA, CN, CD_inviscid, CD_viscous,
    /// lift_to_drag, detached_panels` (and `mean_wall_temperature_K` when viscous).
    fn aero_points<'py>(
        &self,
        py: Python<'py>,
        mach: PyReadonlyArray1<'py, f64>,
        alpha: PyReadonlyArray1<'py, f64>,
        elevator: PyReadonlyArray1<'py, f64>,
        altitude: f64,
        viscous: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        // Copied: the sweep runs without the GIL, while Python could write the arrays.
        let (m, a, e) = (
            mach.as_array().to_vec(),
            alpha.as_array().to_vec(),
            elevator.as_array().to_vec(),
        );
        if a.len() != m.len() || e.len() != m.len() {
            return Err(PyValueError::new_err(format!(
                "mach, alpha and elevator must have one length: {}, {}, {}",
                m.len(),
                a.len(),
                e.len()
            )));
        }
        let request = AeroSweepRequest {
            machs: vec![],
            altitude,
            alphas: vec![],
            elevators: vec![],
            viscous,
            wall: None,
        };
        let d = &self.description;
        let cache = &self.body;
        let rows = py.detach(|| {
            install(|| -> ahv::Result<_> {
                let body = match cache.get() {
                    Some(b) => b,
                    None => {
                        let b = AeroBody::vehicle(d)?;
                        cache.get_or_init(|| b)
                    }
                };
                let sound = ahv::atmosphere::us76(altitude)?.speed_of_sound;
                let conditions: Vec<FlowCondition<f64>> = (0..m.len())
                    .map(|i| {
                        let mut c = FlowCondition::new(m[i], a[i], e[i]);
                        c.speed = m[i] * sound;
                        c
                    })
                    .collect();
                request.run_at(body, &conditions)
            })
        });
        let rows = rows.py()?;
        let out = PyDict::new(py);
        let column =
            |f: fn(&ahv::study::aero::AeroRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
        out.set_item("CL", PyArray1::from_vec(py, column(|r| r.cl)))?;
        out.set_item("CD", PyArray1::from_vec(py, column(|r| r.cd)))?;
        out.set_item("Cm", PyArray1::from_vec(py, column(|r| r.cm)))?;
        out.set_item("CA", PyArray1::from_vec(py, column(|r| r.ca)))?;
        out.set_item("CN", PyArray1::from_vec(py, column(|r| r.cn)))?;
        out.set_item(
            "CD_inviscid",
            PyArray1::from_vec(py, column(|r| r.cd_inviscid)),
        )?;
        out.set_item(
            "CD_viscous",
            PyArray1::from_vec(py, column(|r| r.cd_viscous)),
        )?;
        out.set_item(
            "lift_to_drag",
            PyArray1::from_vec(py, column(|r| r.lift_to_drag)),
        )?;
        let detached: Vec<u64> = rows.iter().map(|r| r.detached_panels as u64).collect();
        out.set_item("detached_panels", PyArray1::from_vec(py, detached))?;
        if viscous {
            let wall = column(|r| r.mean_wall_temperature.unwrap_or(f64::NAN));
            out.set_item("mean_wall_temperature_K", PyArray1::from_vec(py, wall))?;
        }
        Ok(out)
    }
    /// The engine at one condition as JSON text (`ahv engine --json`).
    fn engine_json(
        &self,
        py: Python<'_>,
        mach: f64,
        altitude: f64,
        alpha: f64,
        fer: f64,
        eta: f64,
    ) -> PyResult<String> {
        let r = EngineRequest {
            mach,
            altitude,
            alpha,
            fer,
            eta,
        };
        let d = &self.description;
        json(&py.detach(|| r.run(d)).py()?)
    }
    /// The beam's modes at a structural temperature (K) as JSON text (`ahv structure
    /// --json`).
    fn structure_json(&self, py: Python<'_>, temperature: f64, modes: usize) -> PyResult<String> {
        let r = ModesRequest { temperature, modes };
        let d = &self.description;
        json(&py.detach(|| r.run(d)).py()?)
    }
    /// Trims over every (altitude, Mach) pair, with the envelope, as JSON text (`ahv
    /// trim-map --json`).
    fn trim_map_json(
        &self,
        py: Python<'_>,
        machs: Vec<f64>,
        altitudes: Vec<f64>,
        viscous: bool,
        structure_temperature: f64,
    ) -> PyResult<String> {
        let r = TrimMapRequest {
            machs,
            altitudes,
            physics: physics(1, viscous, structure_temperature, false, false, None, true),
        };
        let d = &self.description;
        let map = py.detach(|| install(|| r.run(d))).py()?;
        json(&serde_json::json!({ "cells": map.cells, "envelope": map.envelope() }))
    }
    /// The LQR cruise controller at a trim as JSON text (`ahv control design --json`);
    /// `weights_json` a JSON object of Bryson's excursions.
    #[allow(clippy::too_many_arguments)]
    fn design_lqr_json(
        &self,
        py: Python<'_>,
        mach: f64,
        altitude: f64,
        weights_json: Option<String>,
        notch: bool,
        modes: usize,
        viscous: bool,
    ) -> PyResult<String> {
        let r = control_request(mach, altitude, weights_json, notch, modes, viscous)?;
        let d = &self.description;
        json(&py.detach(|| install(|| r.run(d))).py()?.result)
    }
    /// The closed loop flown on the nonlinear flexible vehicle as JSON text: the figures of
    /// `ahv control fly --json` and the flight itself under `flight`.
    #[allow(clippy::too_many_arguments)]
    fn fly_json(
        &self,
        py: Python<'_>,
        mach: f64,
        altitude: f64,
        speed_step: f64,
        altitude_step: f64,
        at: f64,
        duration: f64,
        dt: f64,
        output_step: f64,
        weights_json: Option<String>,
        notch: bool,
        modes: usize,
        viscous: bool,
    ) -> PyResult<String> {
        let r = ahv::study::control::FlyRequest {
            design: control_request(mach, altitude, weights_json, notch, modes, viscous)?,
            command: ahv::control::Command {
                speed_step_m_s: speed_step,
                altitude_step_m: altitude_step,
                at_s: at,
            },
            duration,
            dt,
            output_step,
        };
        let d = &self.description;
        let f = py.detach(|| install(|| r.run(d))).py()?;
        json(&serde_json::json!({ "result": f, "flight": f.flight }))
    }
    /// Poles and zeros over an altitude sweep at one Mach (`swept="altitude"`) or a Mach
    /// sweep at one altitude (`swept="mach"`), as JSON text (`ahv pole-zero --json`).
    #[allow(clippy::too_many_arguments)]
    fn pole_zero_json(
        &self,
        py: Python<'_>,
        swept: &str,
        mach: f64,
        altitude: f64,
        values: Vec<f64>,
        modes: usize,
        viscous: bool,
    ) -> PyResult<String> {
        let swept = match swept {
            "altitude" => Swept::Altitude,
            "mach" => Swept::Mach,
            other => {
                return Err(PyValueError::new_err(format!(
                    "swept = {other:?}: must be \"altitude\" or \"mach\""
                )));
            }
        };
        let r = PoleZeroRequest {
            swept,
            mach,
            altitude,
            values,
            physics: physics(modes, viscous, 310.15, false, false, None, true),
        };
        let d = &self.description;
        json(&py.detach(|| install(|| r.run(d))).py()?)
    }
}

/// The database request of the Python arguments.
#[allow(clippy::too_many_arguments)]
fn database_request(
    grid: &str,
    mach: f64,
    levels: i64,
    altitude: f64,
    holdout: i64,
    seed: i64,
    viscous: bool,
    structure_temperature: f64,
) -> PyResult<ahv::study::database::DatabaseRequest> {
    use ahv::study::database::{DatabaseRequest, GridChoice};
    let (levels, holdout, seed) = (
        count("levels", levels, 0, 1 << 32)?,
        count("holdout", holdout, 0, 1 << 40)?,
        count("seed", seed, 0, i64::MAX as u64)? as u64,
    );
    let grid = match grid {
        "table3" => GridChoice::Table3,
        "trim" => GridChoice::AroundTrim { mach, levels },
        other => {
            return Err(PyValueError::new_err(format!(
                "grid = {other:?}: must be \"table3\" or \"trim\""
            )));
        }
    };
    Ok(DatabaseRequest {
        grid,
        altitude,
        holdout,
        seed,
        options: Options::default()
            .with_viscous(viscous)
            .with_structure_temperature(structure_temperature),
    })
}

/// The fitted model `fit` names: a dict (as `Vehicle.fit` returns), a path, JSON text, or
/// "paper" (the paper's polynomials, its normalisation (a): Mach over 12).
/// Also returns what pickles it: "paper", or the fit file's JSON text.
fn fitted(
    d: &Description,
    fit: &Bound<'_, PyAny>,
) -> PyResult<(String, Box<ahv::fit::FittedModel>, String)> {
    use ahv::fit::{FitVehicle, FittedModel, PaperNormalisation};
    let py = fit.py();
    let (name, text) = if fit.is_instance_of::<PyDict>() {
        let text: String = py
            .import("json")?
            .call_method1("dumps", (fit,))?
            .extract()?;
        ("in memory".to_string(), text)
    } else {
        let spec: String = fit.str()?.extract()?;
        if spec == "paper" {
            let omega = ahv::structure::Beam::new(d, 1)
                .and_then(|b| b.frequencies(310.15))
                .py()?[0];
            let m = FittedModel::paper_calibrated(
                PaperNormalisation::MachOver12,
                FitVehicle::from_description(d, omega),
            )
            .py()?;
            return Ok(("paper".into(), Box::new(m), "paper".into()));
        }
        if spec.trim_start().starts_with('{') {
            ("in memory".to_string(), spec)
        } else {
            (spec.clone(), read(std::path::Path::new(&spec))?)
        }
    };
    let file = ahv::io::fit::FitFile::parse(&name, &text).py()?;
    Ok((name, Box::new(file.model), text))
}

/// The database rows as numpy columns named `prefix` + column.
fn columns<'py>(
    py: Python<'py>,
    out: &Bound<'py, PyDict>,
    prefix: &str,
    rows: &[ahv::database::Row],
) -> PyResult<()> {
    type Column = (&'static str, fn(&ahv::database::Row) -> f64);
    let numbers: [Column; 12] = [
        ("alpha_rad", |r| r.point.alpha),
        ("mach", |r| r.point.mach),
        ("elevator_rad", |r| r.point.elevator),
        ("fer", |r| r.point.fer),
        ("eta", |r| r.point.eta),
        ("eta_dot_per_s", |r| r.point.eta_dot),
        ("CL", |r| r.cl),
        ("CD", |r| r.cd),
        ("Cm", |r| r.cm),
        ("CT", |r| r.ct.unwrap_or(f64::NAN)),
        ("CN", |r| r.cn),
        ("viscous_share", |r| r.viscous_share),
    ];
    for (name, f) in numbers {
        let v: Vec<f64> = rows.iter().map(f).collect();
        out.set_item(format!("{prefix}{name}"), PyArray1::from_vec(py, v))?;
    }
    let status: Vec<&str> = rows.iter().map(|r| r.status.name()).collect();
    out.set_item(format!("{prefix}status"), status)?;
    Ok(())
}

/// Largest vehicle file read: the library's cap.
const MAX_FILE: u64 = ahv::io::limits::VEHICLE_FILE;

/// The text of a regular file of at most [`MAX_FILE`] bytes (never a FIFO or a device).
fn read(path: &std::path::Path) -> PyResult<String> {
    let bytes = read_bytes(path, MAX_FILE)?;
    String::from_utf8(bytes).map_err(|_| {
        crate::errors::to_py(ahv::Error::File {
            path: path.display().to_string(),
            message: "not UTF-8 text".into(),
        })
    })
}

/// The bytes of a regular file of at most `limit` bytes (never a FIFO or a device).
pub(crate) fn read_bytes(path: &std::path::Path, limit: u64) -> PyResult<Vec<u8>> {
    use std::io::Read;
    let fail = |message: String| {
        crate::errors::to_py(ahv::Error::File {
            path: path.display().to_string(),
            message,
        })
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail("not a regular file".into()));
    }
    if meta.len() > limit {
        return Err(fail(format!("{} bytes: larger than {limit}", meta.len())));
    }
    let mut bytes = vec![];
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(fail(format!("larger than {limit} bytes")));
    }
    Ok(bytes)
}

/// A weights mapping as JSON text (`None` stays `None`).
fn weights_text(py: Python<'_>, weights: Option<Bound<'_, PyAny>>) -> PyResult<Option<String>> {
    match weights {
        None => Ok(None),
        Some(w) => Ok(Some(
            py.import("json")?
                .call_method1("dumps", (w,))?
                .extract::<String>()?,
        )),
    }
}

/// The control design request of the Python arguments.
fn control_request(
    mach: f64,
    altitude: f64,
    weights_json: Option<String>,
    notch: bool,
    modes: usize,
    viscous: bool,
) -> PyResult<ahv::study::control::ControlRequest> {
    let weights = match weights_json {
        Some(text) => serde_json::from_str::<ahv::control::Weights>(&text)
            .map_err(|e| PyValueError::new_err(format!("weights: {e}")))?,
        None => ahv::control::Weights::default(),
    };
    Ok(ahv::study::control::ControlRequest {
        mach,
        altitude,
        physics: physics(modes, viscous, 310.15, false, false, None, true),
        settings: ahv::control::DesignSettings {
            weights,
            notch,
            ..ahv::control::DesignSettings::default()
        },
        grid: ahv::control::Grid::default(),
    })
}

/// The trim-sensitivity request of the Python arguments (trim, pole and design sensitivities).
fn trim_request(
    mach: f64,
    altitude: f64,
    modes: i64,
    viscous: bool,
    structure_temperature: f64,
    engine_limits: bool,
    parameters: Option<Vec<String>>,
) -> PyResult<ahv::study::sensitivity::trim::TrimSensitivityRequest> {
    Ok(ahv::study::sensitivity::trim::TrimSensitivityRequest {
        mach,
        altitude,
        modes: count("modes", modes, 1, 20)?,
        viscous,
        structure_temperature,
        engine_limits,
        keys: parameters.unwrap_or_default(),
    })
}

fn json<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| runtime(e.to_string()))
}

#[pymethods]
impl Vehicle {
    /// The embedded default vehicle (the paper's X-43C-like wave-rider).
    #[staticmethod]
    fn default() -> PyResult<Vehicle> {
        Vehicle::parse(DEFAULT_TOML)
    }

    /// A vehicle from a vehicle file (TOML): its path (`str` or `os.PathLike`), or its
    /// text.
    #[staticmethod]
    fn from_toml(source: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
        let py = source.py();
        let os = py.import("os")?;
        let text: String = if source.is_instance(&os.getattr("PathLike")?)? {
            let path: std::path::PathBuf = source.extract()?;
            py.detach(|| read(&path))?
        } else {
            let s: String = source.extract()?;
            // A file that exists is read; otherwise a vehicle file always has a table
            // header or a key, and a one-line string without either is a path.
            let path = std::path::Path::new(&s);
            if (!s.contains('\n') && path.is_file()) || (!s.contains('\n') && !s.contains('=')) {
                py.detach(|| read(path))?
            } else {
                s
            }
        };
        py.detach(|| Vehicle::parse_text(&text)).py()
    }

    /// The description as a dict (the TOML's sections and keys).
    #[getter]
    fn description<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::model::loads(py, &self.description)
    }

    /// `Vehicle.model(**physics).trim(mach, altitude)`.
    #[pyo3(signature = (mach, altitude, **physics))]
    fn trim<'py>(
        slf: &Bound<'py, Self>,
        mach: f64,
        altitude: f64,
        physics: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let model = slf.call_method("model", (), physics)?;
        model.call_method1("trim", (mach, altitude))
    }

    /// Aerodynamic coefficients, vectorised: `mach`, `alpha` (rad) and `elevator` (rad)
    /// broadcast against each other (numpy rules); a dict of arrays of that shape — `CL`,
    /// `CD`, `Cm`, `CA`, `CN`, `CD_inviscid`, `CD_viscous`, `lift_to_drag`,
    /// `detached_panels` and, viscous, `mean_wall_temperature_K` — at `altitude` (m).
    /// Viscous by default, as every command and `Vehicle.model`.
    #[pyo3(signature = (mach, alpha, elevator=None, altitude=25_000.0, viscous=true))]
    fn aero<'py>(
        &self,
        py: Python<'py>,
        mach: &Bound<'py, PyAny>,
        alpha: &Bound<'py, PyAny>,
        elevator: Option<&Bound<'py, PyAny>>,
        altitude: f64,
        viscous: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let helpers = py.import("ahv._py")?;
        let zero = 0.0f64.into_pyobject(py)?.into_any();
        let elevator = elevator.cloned().unwrap_or(zero);
        let (flat, shape): (Vec<Bound<'py, PyAny>>, Bound<'py, PyAny>) = helpers
            .getattr("broadcast")?
            .call1((ahv::study::MAX_CONDITIONS, mach, alpha, elevator))?
            .extract()?;
        let [m, a, e] = [0, 1, 2].map(|i| flat[i].extract::<PyReadonlyArray1<'py, f64>>());
        let columns = self.aero_points(py, m?, a?, e?, altitude, viscous)?;
        helpers.getattr("reshape")?.call1((columns, shape))
    }

    /// The engine at one condition (`ahv engine --json`): thrust, C_T, flows, stations.
    #[pyo3(signature = (mach, altitude, alpha, fer, eta=0.0))]
    fn engine<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        altitude: f64,
        alpha: f64,
        fer: f64,
        eta: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let text = self.engine_json(py, mach, altitude, alpha, fer, eta)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The exact derivatives of C_L, C_D, C_m, C_A, C_N and L/D with respect to the vehicle's
    /// parameters at one condition (`ahv sensitivity --geometry --json`), as an
    /// `xarray.DataArray` over (parameter, coefficient); α and δe in radians, the wall at
    /// `wall_temperature` (K) when `viscous`, C_T too with a fuel equivalence ratio `fer`,
    /// `parameters` keys such as `"body.L"` (all when `None`).
    #[pyo3(signature = (mach, alpha, elevator=0.0, altitude=25000.0, viscous=true, wall_temperature=310.15, fer=None, parameters=None))]
    #[allow(clippy::too_many_arguments)] // the Python keyword arguments
    fn geometric_sensitivity<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        alpha: f64,
        elevator: f64,
        altitude: f64,
        viscous: bool,
        wall_temperature: f64,
        fer: Option<f64>,
        parameters: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = ahv::study::sensitivity::GeometricSensitivityRequest {
            mach,
            altitude,
            alpha,
            elevator,
            viscous,
            wall_temperature,
            fer,
            keys: parameters.unwrap_or_default(),
        };
        let d = &self.description;
        let text = json(&py.detach(|| r.run(d)).py()?)?;
        let value = py.import("json")?.call_method1("loads", (text,))?;
        py.import("ahv._py")?
            .getattr("sensitivity")?
            .call1((value,))
    }

    /// The exact derivatives of the trim — α, δe (rad), δT, η_i and L/D — with respect to the
    /// vehicle's parameters at a Mach number and altitude (`ahv sensitivity --geometry --of
    /// trim --json`), as an `xarray.DataArray` over (parameter, quantity).
    #[pyo3(signature = (mach=8.0, altitude=25000.0, modes=1, viscous=true, structure_temperature=310.15, engine_limits=true, parameters=None))]
    #[allow(clippy::too_many_arguments)] // the Python keyword arguments
    fn trim_sensitivity<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        altitude: f64,
        modes: i64,
        viscous: bool,
        structure_temperature: f64,
        engine_limits: bool,
        parameters: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = trim_request(
            mach,
            altitude,
            modes,
            viscous,
            structure_temperature,
            engine_limits,
            parameters,
        )?;
        let d = &self.description;
        let text = json(&py.detach(|| r.run(d)).py()?)?;
        let value = py.import("json")?.call_method1("loads", (text,))?;
        py.import("ahv._py")?
            .getattr("trim_sensitivity")?
            .call1((value,))
    }

    /// The exact derivatives of the design-point poles and δe → γ zeros, the trim following,
    /// with respect to the vehicle's parameters (`ahv sensitivity --geometry --of poles
    /// --json`), as a complex `xarray.DataArray` over (parameter, root): d(Re) + i d(Im) in
    /// 1/s per unit of the parameter.
    #[pyo3(signature = (mach=8.0, altitude=25000.0, modes=1, viscous=true, structure_temperature=310.15, engine_limits=true, parameters=None))]
    #[allow(clippy::too_many_arguments)] // the Python keyword arguments
    fn pole_sensitivity<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        altitude: f64,
        modes: i64,
        viscous: bool,
        structure_temperature: f64,
        engine_limits: bool,
        parameters: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = ahv::study::sensitivity::poles::PoleSensitivityRequest {
            trim: trim_request(
                mach,
                altitude,
                modes,
                viscous,
                structure_temperature,
                engine_limits,
                parameters,
            )?,
        };
        let d = &self.description;
        let text = json(&py.detach(|| r.run(d)).py()?)?;
        let value = py.import("json")?.call_method1("loads", (text,))?;
        py.import("ahv._py")?
            .getattr("pole_sensitivity")?
            .call1((value,))
    }

    /// One gradient step of the free shape parameters (`parameters`, default the 21 of
    /// `ahv::study::sensitivity::design::FREE`) raising trimmed L/D with the δe → γ RHP zero
    /// held at ≥ `min_ratio` × the unstable short-period pole, the largest relative change
    /// `step` (`ahv sensitivity --geometry --of design --json`): a dict of `moves`, `before`,
    /// `predicted` and `after` (the moved vehicle trimmed and analysed again), and `vehicle`,
    /// the moved vehicle.
    #[pyo3(signature = (mach=8.0, altitude=25000.0, step=0.02, min_ratio=2.5, modes=1, viscous=true, structure_temperature=310.15, engine_limits=true, parameters=None))]
    #[allow(clippy::too_many_arguments)] // the Python keyword arguments
    fn design_step<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        altitude: f64,
        step: f64,
        min_ratio: f64,
        modes: i64,
        viscous: bool,
        structure_temperature: f64,
        engine_limits: bool,
        parameters: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = ahv::study::sensitivity::design::DesignStepRequest {
            sensitivity: ahv::study::sensitivity::poles::PoleSensitivityRequest {
                trim: trim_request(
                    mach,
                    altitude,
                    modes,
                    viscous,
                    structure_temperature,
                    engine_limits,
                    parameters,
                )?,
            },
            step,
            min_ratio,
        };
        let d = &self.description;
        let (s, moved) = py
            .detach(|| -> ahv::Result<_> {
                let s = r.run(d)?;
                let moved = s.apply(d)?.to_toml();
                Ok((s, moved))
            })
            .py()?;
        let value = py.import("json")?.call_method1("loads", (json(&s)?,))?;
        value.set_item("vehicle", Vehicle::parse(&moved)?)?;
        Ok(value)
    }

    /// The beam's modes at a structural temperature (K) (`ahv structure --json`).
    #[pyo3(signature = (temperature=310.15, modes=4))]
    fn structure<'py>(
        &self,
        py: Python<'py>,
        temperature: f64,
        modes: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let modes = count("modes", modes, 0, 1 << 32)?;
        let text = self.structure_json(py, temperature, modes)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Trims over every (altitude, Mach) pair (`ahv trim-map --json`): `cells` and the
    /// scramjet-powered `envelope`.
    #[pyo3(signature = (machs, altitudes, viscous=true, structure_temperature=310.15))]
    fn trim_map<'py>(
        &self,
        py: Python<'py>,
        machs: Vec<f64>,
        altitudes: Vec<f64>,
        viscous: bool,
        structure_temperature: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let text = self.trim_map_json(py, machs, altitudes, viscous, structure_temperature)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Poles and zeros over a sweep (`ahv pole-zero --json`): `swept` is "altitude" (at
    /// `mach`) or "mach" (at `altitude`), `values` the swept values.
    #[pyo3(signature = (swept, mach, altitude, values, modes=1, viscous=true))]
    #[allow(clippy::too_many_arguments)]
    fn pole_zero<'py>(
        &self,
        py: Python<'py>,
        swept: &str,
        mach: f64,
        altitude: f64,
        values: Vec<f64>,
        modes: i64,
        viscous: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let modes = count("modes", modes, 0, 1 << 32)?;
        let text = self.pole_zero_json(py, swept, mach, altitude, values, modes, viscous)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The LQR cruise controller with integral action on V and h at the trim of `mach`,
    /// `altitude` (`ahv control design --json`): gains, Riccati solution, design model,
    /// closed-loop poles, margins. `weights`: Bryson's excursions by name (docs/control.md).
    #[pyo3(signature = (mach=8.0, altitude=25000.0, weights=None, notch=true, modes=1, viscous=true))]
    #[allow(clippy::too_many_arguments)]
    fn design_lqr<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        altitude: f64,
        weights: Option<Bound<'py, PyAny>>,
        notch: bool,
        modes: i64,
        viscous: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let modes = count("modes", modes, 0, 20)?;
        let weights = weights_text(py, weights)?;
        let text = self.design_lqr_json(py, mach, altitude, weights, notch, modes, viscous)?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The design flown on the nonlinear flexible vehicle with speed and altitude command
    /// steps (`ahv control fly --json`): `result` (tracking, limits, the design) and
    /// `flight` (time series, SI and radians).
    #[pyo3(signature = (mach=8.0, altitude=25000.0, speed_step=30.0, altitude_step=0.0, at=1.0, duration=60.0, dt=0.01, output_step=0.05, weights=None, notch=true, modes=1, viscous=true))]
    #[allow(clippy::too_many_arguments)]
    fn fly<'py>(
        &self,
        py: Python<'py>,
        mach: f64,
        altitude: f64,
        speed_step: f64,
        altitude_step: f64,
        at: f64,
        duration: f64,
        dt: f64,
        output_step: f64,
        weights: Option<Bound<'py, PyAny>>,
        notch: bool,
        modes: i64,
        viscous: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let modes = count("modes", modes, 0, 20)?;
        let weights = weights_text(py, weights)?;
        let text = self.fly_json(
            py,
            mach,
            altitude,
            speed_step,
            altitude_step,
            at,
            duration,
            dt,
            output_step,
            weights,
            notch,
            modes,
            viscous,
        )?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The TOML text of the vehicle file.
    fn to_toml(&self) -> String {
        self.toml.clone()
    }

    /// SHA-256 of the description's canonical TOML (databases and fits record it).
    fn fingerprint(&self) -> String {
        self.description.fingerprint()
    }

    /// The surface mesh: vertices (n × 3, m), triangles (m × 3, vertex indices) and each
    /// triangle's component name.
    fn mesh<'py>(&self, py: Python<'py>) -> PyResult<MeshArrays<'py>> {
        let g = ahv::geometry::Geometry::new(&self.description).py()?;
        let m = &g.mesh;
        let v: Vec<Vec<f64>> = m.vertices.iter().map(|p| p.to_vec()).collect();
        let t: Vec<Vec<u32>> = m.triangles.iter().map(|p| p.to_vec()).collect();
        let names = m.panels.component.iter().map(|c| c.name()).collect();
        Ok((
            PyArray2::from_vec2(py, &v).map_err(|e| runtime(e.to_string()))?,
            PyArray2::from_vec2(py, &t).map_err(|e| runtime(e.to_string()))?,
            names,
        ))
    }

    /// The flight model of this vehicle with the given physics (see `ahv.Model`).
    /// With `fit` — a fit as `Vehicle.fit` returns it, a fit file's path or JSON text, or
    /// `"paper"` for the paper's own polynomials — the model flies those polynomials (one
    /// mode) instead of the full physics, as `--model` does on the command line.
    #[pyo3(signature = (modes=1, viscous=true, structure_temperature=310.15, round_earth=false, deflection_incidence=false, first_mode_hz=None, engine_limits=true, fit=None))]
    #[allow(clippy::too_many_arguments)]
    fn model(
        slf: &Bound<'_, Self>,
        py: Python<'_>,
        modes: i64,
        viscous: bool,
        structure_temperature: f64,
        round_earth: bool,
        deflection_incidence: bool,
        first_mode_hz: Option<f64>,
        engine_limits: bool,
        fit: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Model> {
        let modes = count("modes", modes, 0, 1 << 32)?;
        let mut p = physics(
            modes,
            viscous,
            structure_temperature,
            round_earth,
            deflection_incidence,
            first_mode_hz,
            engine_limits,
        );
        let mut source = None;
        if let Some(fit) = fit {
            let (name, model, text) = fitted(&slf.get().description, fit)?;
            source = Some(text.into_pyobject(py)?.into_any().unbind());
            let options = p.options;
            p = ahv::study::Physics::fitted(name, *model);
            p.options = options;
            p.first_mode_hz = first_mode_hz;
            p.engine_limits = engine_limits;
        }
        Model::new(py, slf.clone().unbind(), p, source)
    }

    /// Fits the paper's polynomials (eq. 39) to a database of this vehicle (`ahv
    /// database` then `ahv fit`): the fit file as a dict — the five polynomials, their
    /// relative errors on the grid, by cross-validation and on the held-out points — which
    /// `Vehicle.model(fit=…)` flies.
    #[pyo3(signature = (grid="table3", mach=8.0, levels=5, altitude=25_000.0, holdout=1000, seed=1, viscous=true, structure_temperature=310.15, max_degree=4, max_terms=50, folds=5))]
    #[allow(clippy::too_many_arguments)]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        grid: &str,
        mach: f64,
        levels: i64,
        altitude: f64,
        holdout: i64,
        seed: i64,
        viscous: bool,
        structure_temperature: f64,
        max_degree: i64,
        max_terms: i64,
        folds: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let max_degree = count("max_degree", max_degree, 0, 255)? as u8;
        let max_terms = count("max_terms", max_terms, 0, 1 << 32)?;
        let folds = count("folds", folds, 0, 1 << 32)?;
        use ahv::study::database::{Database, FitRequest};
        let r = database_request(
            grid,
            mach,
            levels,
            altitude,
            holdout,
            seed,
            viscous,
            structure_temperature,
        )?;
        let fit = FitRequest {
            settings: ahv::fit::FitSettings::new(max_degree, max_terms, folds, 1),
            database: "in memory".into(),
            altitude,
            structure_temperature,
            vehicle_sha256: None,
        };
        let d = &self.description;
        let file = py
            .detach(|| {
                install(|| -> ahv::Result<_> {
                    let db = r.run(d, &())?;
                    fit.run(
                        d,
                        &Database::samples(&db.rows),
                        &Database::samples(&db.holdout),
                    )
                })
            })
            .py()?;
        crate::model::loads(py, &file)
    }

    /// The coefficient database (`ahv database`): `grid="table3"` (the paper's Table 3) or
    /// `"trim"` (`levels` values per axis around the trim at `mach`), at `altitude` (m),
    /// with `holdout` random held-out points. A dict of columns — `alpha_rad`, `mach`,
    /// `elevator_rad`, `fer`, `eta`, `eta_dot_per_s`, `CL`, `CD`, `Cm`, `CT` (NaN where the
    /// engine fails), `CN`, `viscous_share`, `status` — for the grid and for the held-out
    /// points (`holdout_` prefix), or a pandas DataFrame of the grid with `frame=True`.
    #[pyo3(signature = (grid="table3", mach=8.0, levels=5, altitude=25_000.0, holdout=1000, seed=1, viscous=true, structure_temperature=310.15, frame=false))]
    #[allow(clippy::too_many_arguments)]
    fn database<'py>(
        &self,
        py: Python<'py>,
        grid: &str,
        mach: f64,
        levels: i64,
        altitude: f64,
        holdout: i64,
        seed: i64,
        viscous: bool,
        structure_temperature: f64,
        frame: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = database_request(
            grid,
            mach,
            levels,
            altitude,
            holdout,
            seed,
            viscous,
            structure_temperature,
        )?;
        let d = &self.description;
        let db = py.detach(|| install(|| r.run(d, &()))).py()?;
        let out = PyDict::new(py);
        columns(py, &out, "", &db.rows)?;
        if !frame {
            columns(py, &out, "holdout_", &db.holdout)?;
            out.set_item("vehicle_sha256", &db.vehicle_sha256)?;
            return Ok(out.into_any());
        }
        py.import("ahv._py")?.getattr("frame")?.call1((out,))
    }

    /// Writes the paper's whole study as an HTML report to directory `out` (`ahv report`);
    /// `quick` for the short preset. Returns the path of the page.
    #[pyo3(signature = (out, quick=false))]
    fn report(&self, py: Python<'_>, out: std::path::PathBuf, quick: bool) -> PyResult<String> {
        // Refused before the analyses run: a destination that is not an earlier report.
        ahv_report::report::check_destination(&out).map_err(|e| file_error(&out, &e))?;
        let d = &self.description;
        let toml = &self.toml;
        let plan = if quick {
            ahv_report::report::Plan::quick()
        } else {
            ahv_report::report::Plan::full()
        };
        let report = py
            .detach(|| install(|| plan.run(d, None, toml, &())))
            .map_err(|e| runtime(e.to_string()))?;
        py.detach(|| report.write(&out))
            .map_err(|e| file_error(&out, &e))?;
        Ok(out.join("index.html").display().to_string())
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let from = py.get_type::<Vehicle>().getattr("from_toml")?;
        Ok((from, PyTuple::new(py, [slf.get().toml.clone()])?))
    }

    fn __repr__(&self) -> String {
        format!(
            "Vehicle(L = {} m, fingerprint {}…)",
            self.description.body.l,
            &self.description.fingerprint()[..12]
        )
    }

    fn __eq__(&self, other: &Vehicle) -> bool {
        self.description == other.description
    }

    fn __hash__(&self) -> u64 {
        // Equal descriptions have equal fingerprints.
        let f = self.description.fingerprint();
        u64::from_str_radix(&f[..16], 16).unwrap_or(0)
    }
}
