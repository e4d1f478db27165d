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

use crate::errors::{IntoPy, runtime};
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
        Ok(Vehicle {
            description: Description::from_toml(text).py()?,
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
        let (m, a, e) = (mach.as_slice()?, alpha.as_slice()?, elevator.as_slice()?);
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

fn read(path: &std::path::Path) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| {
        crate::errors::to_py(ahv::Error::File {
            path: path.display().to_string(),
            message: e.to_string(),
        })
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
        let is_path = source.is_instance(&os.getattr("PathLike")?)?;
        let text: String = if is_path {
            let path: std::path::PathBuf = source.extract()?;
            read(&path)?
        } else {
            let s: String = source.extract()?;
            // A vehicle file always has a table header or a key; a one-line string
            // without either is a path.
            if !s.contains('\n') && !s.contains('=') {
                read(std::path::Path::new(&s))?
            } else {
                s
            }
        };
        Vehicle::parse(&text)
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
            .call1((mach, alpha, elevator))?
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

    /// The beam's modes at a structural temperature (K) (`ahv structure --json`).
    #[pyo3(signature = (temperature=310.15, modes=4))]
    fn structure<'py>(
        &self,
        py: Python<'py>,
        temperature: f64,
        modes: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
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
        modes: usize,
        viscous: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let text = self.pole_zero_json(py, swept, mach, altitude, values, modes, viscous)?;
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
    #[pyo3(signature = (modes=1, viscous=true, structure_temperature=310.15, round_earth=false, deflection_incidence=false, first_mode_hz=None, engine_limits=true))]
    #[allow(clippy::too_many_arguments)]
    fn model(
        slf: &Bound<'_, Self>,
        py: Python<'_>,
        modes: usize,
        viscous: bool,
        structure_temperature: f64,
        round_earth: bool,
        deflection_incidence: bool,
        first_mode_hz: Option<f64>,
        engine_limits: bool,
    ) -> PyResult<Model> {
        let p = physics(
            modes,
            viscous,
            structure_temperature,
            round_earth,
            deflection_incidence,
            first_mode_hz,
            engine_limits,
        );
        Model::new(py, slf.clone().unbind(), p)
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
        levels: usize,
        altitude: f64,
        holdout: usize,
        seed: u64,
        viscous: bool,
        structure_temperature: f64,
        frame: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        use ahv::study::database::{DatabaseRequest, GridChoice};
        let grid = match grid {
            "table3" => GridChoice::Table3,
            "trim" => GridChoice::AroundTrim { mach, levels },
            other => {
                return Err(PyValueError::new_err(format!(
                    "grid = {other:?}: must be \"table3\" or \"trim\""
                )));
            }
        };
        let r = DatabaseRequest {
            grid,
            altitude,
            holdout,
            seed,
            options: Options::default()
                .with_viscous(viscous)
                .with_structure_temperature(structure_temperature),
        };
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
        let d = &self.description;
        let toml = &self.toml;
        let page = py
            .detach(|| install(|| ahv_report_run(d, toml, &out, quick)))
            .map_err(runtime)?;
        Ok(page)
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
}

/// Runs the report and writes it; the page's path, or why it could not be made.
fn ahv_report_run(
    d: &Description,
    toml: &str,
    out: &std::path::Path,
    quick: bool,
) -> Result<String, String> {
    let plan = if quick {
        ahv_report::report::Plan::quick()
    } else {
        ahv_report::report::Plan::full()
    };
    let report = plan.run(d, None, toml, &()).map_err(|e| e.to_string())?;
    report.write(out).map_err(|e| e.to_string())?;
    Ok(out.join("index.html").display().to_string())
}
