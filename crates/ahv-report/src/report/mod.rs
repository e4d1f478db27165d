//! The paper's whole study for one vehicle as a [`Plan`] of typed requests, run in process;
//! the page ([`page`]) is built from the typed results, and every figure carries the `ahv`
//! command line that regenerates it.

mod html;
pub mod page;

pub use html::{num, opt};

use std::path::{Path, PathBuf};
use std::time::Instant;

use ahv::control::Command;
use ahv::description::Description;
use ahv::fit::FitSettings;
use ahv::geometry::Geometry;
use ahv::io::database::{self as dbio, Samples};
use ahv::io::fit::FitFile;
use ahv::study::aero::{AeroBody, AeroRow, AeroSweepRequest};
use ahv::study::aeroelastic::{Divergence, DivergenceRequest, ResponseCase, ResponseRequest};
use ahv::study::control::robustness::{Robustness, RobustnessRequest, Uncertainty};
use ahv::study::control::schedule::{ScheduleRequest, ScheduleResult};
use ahv::study::control::{ControlRequest, FlyRequest, FlyResult};
use ahv::study::database::{Database, DatabaseRequest, FitRequest, GridChoice};
use ahv::study::engine::{EnginePoint, EngineRequest, ThrustLine};
use ahv::study::geometry::Summary;
use ahv::study::linear::{LinearRequest, LinearResult, PoleZero, PoleZeroRequest, Swept};
use ahv::study::open_loop::{OpenLoop, OpenLoopRequest};
use ahv::study::sensitivity::design::{DesignStep, DesignStepRequest};
use ahv::study::sensitivity::poles::{PoleSensitivity, PoleSensitivityRequest};
use ahv::study::sensitivity::trim::TrimSensitivityRequest;
use ahv::study::structure::{Modes, ModesRequest};
use ahv::study::trim::{TrimMap, TrimMapRequest};
use ahv::study::validation::{Comparison, VehicleComparison, VehicleLawsRequest};
use ahv::study::{Physics, Progress};
use ahv::vehicle::Options;
use serde::Serialize;

use crate::figures;

/// Every request of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Fig. 3: drag against α at Mach 8, viscous.
    pub drag: AeroSweepRequest,
    /// Surface Cp and heating at the cruise α (VTK).
    pub surface: AeroSweepRequest,
    /// Fig. 4: four beam modes.
    pub modes: ModesRequest,
    /// Fig. 6: the engine at Mach 8 (and its C_T map).
    pub engine: EngineRequest,
    /// Fig. 7.
    pub response: ResponseRequest,
    /// The divergence sweep.
    pub divergence: DivergenceRequest,
    /// Fig. 9: the vehicle's laws against exact theory, C_L and C_D against α.
    pub vehicle_laws: VehicleLawsRequest,
    /// Table 3's database around the cruise trim.
    pub database: DatabaseRequest,
    /// The fits of it.
    pub fit: FitSettings,
    /// Figs. 10–14.
    pub trim_map: TrimMapRequest,
    /// The design point: margins, poles, zeros, transfer functions, Bode and time
    /// responses, limits of feedback, Table 4.
    pub open_loop: OpenLoopRequest,
    /// Fig. 15.
    pub fig15: PoleZeroRequest,
    /// Fig. 16.
    pub fig16: PoleZeroRequest,
    /// Table 5: the first mode at 2 Hz.
    pub table5: LinearRequest,
    /// Geometric sensitivities at the design point (every parameter) and one design step
    /// of the free shape parameters.
    pub sensitivity: DesignStepRequest,
    /// Flight control: the design at the design point and a speed step flown.
    pub control: FlyRequest,
    /// The same design flying an altitude step.
    pub climb: FlyRequest,
    /// The gain schedule over Mach × altitude.
    pub schedule: ScheduleRequest,
    /// The closed loop's Monte Carlo.
    pub robustness: RobustnessRequest,
}

fn range(start: f64, stop: f64, step: f64) -> Vec<f64> {
    let n = ((stop - start) / step + 1e-9).floor() as usize;
    (0..=n).map(|i| start + i as f64 * step).collect()
}

/// `quick` or `full`.
fn pick<T>(quick: bool, quick_value: T, full: T) -> T {
    if quick { quick_value } else { full }
}

fn radians(v: Vec<f64>) -> Vec<f64> {
    v.into_iter().map(f64::to_radians).collect()
}

impl Plan {
    /// The full study: the paper's sweeps at their resolution.
    pub fn full() -> Plan {
        Plan::with(false)
    }

    /// Coarser sweeps for a fast look (the tests use it); the same stages and figures.
    pub fn quick() -> Plan {
        Plan::with(true)
    }

    fn with(quick: bool) -> Plan {
        let physics = Physics::default();
        let open_loop = OpenLoopRequest {
            physics: physics.clone(),
            ..OpenLoopRequest::default()
        };
        let mut table5 = LinearRequest {
            mach: open_loop.mach,
            altitude: open_loop.altitude,
            physics: physics.clone(),
        };
        table5.physics.first_mode_hz = Some(2.0);
        // The design on the full physics; its flights on the inviscid model, whose loop
        // differs from the viscous one by < 0.2 dB and 0.1° of margin (docs/control.md) and
        // which flies three times faster.
        let design = ControlRequest {
            physics: physics.clone(),
            ..ControlRequest::default()
        };
        let control = FlyRequest {
            design: ControlRequest {
                physics: Physics::full(Options::default().with_viscous(false)),
                ..ControlRequest::default()
            },
            duration: pick(quick, 10.0, 40.0),
            ..FlyRequest::default()
        };
        let mut fig15_physics = physics.clone();
        fig15_physics.engine_limits = false;
        let sensitivity = DesignStepRequest {
            sensitivity: PoleSensitivityRequest {
                trim: TrimSensitivityRequest {
                    mach: open_loop.mach,
                    altitude: open_loop.altitude,
                    modes: physics.options.modes,
                    viscous: physics.options.viscous,
                    structure_temperature: physics.options.structure_temperature,
                    engine_limits: physics.engine_limits,
                    keys: vec![],
                },
            },
            step: 0.02,
            min_ratio: 2.5,
        };
        Plan {
            drag: AeroSweepRequest {
                machs: vec![8.0],
                altitude: 25_000.0,
                alphas: radians(pick(quick, range(-4.0, 8.0, 4.0), range(-5.0, 10.0, 1.0))),
                elevators: vec![0.0],
                viscous: true,
                wall: None,
            },
            surface: AeroSweepRequest {
                machs: vec![8.0],
                altitude: 25_000.0,
                alphas: vec![3.5f64.to_radians()],
                elevators: vec![0.0],
                viscous: true,
                wall: None,
            },
            modes: ModesRequest {
                temperature: 310.15,
                modes: 4,
            },
            engine: EngineRequest {
                mach: 8.0,
                altitude: 25_000.0,
                alpha: 3f64.to_radians(),
                fer: 0.3,
                eta: 0.0,
            },
            response: ResponseRequest {
                duration: pick(quick, 1.0, 2.0),
                ..ResponseRequest::default()
            },
            divergence: DivergenceRequest::default(),
            vehicle_laws: VehicleLawsRequest::fig9(8.0),
            database: DatabaseRequest {
                grid: GridChoice::AroundTrim {
                    mach: 8.0,
                    levels: pick(quick, 3, 4),
                },
                altitude: 25_000.0,
                holdout: pick(quick, 100, 1000),
                seed: 1,
                options: Options::default(),
            },
            fit: FitSettings::default(),
            trim_map: TrimMapRequest {
                machs: pick(quick, range(6.0, 10.0, 2.0), range(6.0, 12.0, 0.5)),
                altitudes: pick(
                    quick,
                    range(22_000.0, 28_000.0, 3000.0),
                    range(22_000.0, 34_000.0, 3000.0),
                ),
                physics: physics.clone(),
            },
            fig15: PoleZeroRequest {
                swept: Swept::Altitude,
                values: pick(
                    quick,
                    range(24_000.0, 26_000.0, 2000.0),
                    range(22_000.0, 26_000.0, 1000.0),
                ),
                mach: 8.0,
                altitude: 25_000.0,
                physics: fig15_physics,
            },
            fig16: PoleZeroRequest {
                swept: Swept::Mach,
                values: pick(quick, range(7.0, 9.0, 1.0), range(7.0, 9.0, 0.5)),
                mach: 8.0,
                altitude: 25_000.0,
                physics,
            },
            sensitivity,
            open_loop,
            table5,
            control: control.clone(),
            climb: FlyRequest {
                command: Command {
                    speed_step_m_s: 0.0,
                    altitude_step_m: 300.0,
                    at_s: 1.0,
                },
                ..control
            },
            schedule: ScheduleRequest {
                design: design.clone(),
                machs: pick(quick, vec![7.5, 8.5], vec![7.0, 7.5, 8.0, 8.5, 9.0]),
                altitudes: pick(
                    quick,
                    vec![25_000.0, 27_000.0],
                    vec![25_000.0, 27_000.0, 29_000.0],
                ),
            },
            robustness: RobustnessRequest {
                design,
                samples: pick(quick, 8, 64),
                seed: 1,
                uncertainty: Uncertainty::default(),
            },
        }
    }
}

/// The wall-clock time a stage is expected to take at most (s): the slowest, the closed-loop
/// flights, take about 7 s on two cores. A stage cannot be stopped from outside (it runs in
/// process, on bounded work: every solver has an iteration cap); one that runs longer is
/// marked on the page's timing table and in the JSON, and the faces warn.
pub const STAGE_BUDGET_S: f64 = 120.0;

/// How one stage went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stage {
    /// Short id.
    pub id: &'static str,
    /// What it makes.
    pub title: &'static str,
    /// The `ahv` command that makes the same.
    pub command: String,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Whether it took longer than [`STAGE_BUDGET_S`].
    pub over_budget: bool,
    /// Whether it ran.
    pub ok: bool,
    /// Why not.
    pub error: Option<String>,
}

/// The typed result of every stage that ran.
#[derive(Debug, Clone, Default)]
#[allow(missing_docs)]
pub struct Results {
    pub geometry: Option<Summary>,
    pub drag: Option<Vec<AeroRow>>,
    pub modes: Option<Modes>,
    pub engine: Option<(EnginePoint, Vec<ThrustLine>)>,
    pub response: Option<Vec<ResponseCase>>,
    pub divergence: Option<Divergence>,
    pub validation: Option<Vec<Comparison>>,
    pub vehicle_laws: Option<Vec<VehicleComparison>>,
    pub database: Option<Database>,
    pub fit: Option<FitFile>,
    pub trim_map: Option<TrimMap>,
    pub linear: Option<LinearResult>,
    pub open_loop: Option<OpenLoop>,
    pub fig15: Option<PoleZero>,
    pub fig16: Option<PoleZero>,
    pub table5: Option<LinearResult>,
    pub sensitivity: Option<(PoleSensitivity, DesignStep)>,
    pub control: Option<FlyResult>,
    pub climb: Option<FlyResult>,
    pub schedule: Option<ScheduleResult>,
    pub robustness: Option<Robustness>,
}

/// A finished report: the page, the data files behind it and how each stage went.
#[derive(Debug, Clone)]
pub struct Report {
    /// `index.html`.
    pub page: String,
    /// Files under the report folder, by relative path (`data/…`).
    pub files: Vec<(String, Vec<u8>)>,
    /// The stages in order.
    pub stages: Vec<Stage>,
    /// The typed results the page was built from.
    pub results: Results,
}

impl Report {
    /// Writes `index.html` and `data/…` to folder `out`, all or nothing: the files are
    /// written to a temporary folder beside `out`, which is renamed over `out` only once
    /// complete, so a failed write never leaves a half-written report nor clobbers an
    /// earlier one. `out` must pass [`check_destination`].
    ///
    /// # Errors
    /// The file system's, with the path it failed on.
    pub fn write(&self, out: &Path) -> std::io::Result<()> {
        let at = |path: &Path| {
            let path = path.display().to_string();
            move |e: std::io::Error| std::io::Error::new(e.kind(), format!("'{path}': {e}"))
        };
        check_destination(out)?;
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(at(&parent))?;
        let folder = out
            .file_name()
            .map_or_else(|| "report".into(), |n| n.to_string_lossy().into_owned());
        let build = parent.join(format!(".{folder}.tmp-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&build);
        let written = (|| -> std::io::Result<()> {
            for (path, bytes) in &self.files {
                let path = build.join(path);
                if let Some(dir) = path.parent() {
                    std::fs::create_dir_all(dir).map_err(at(dir))?;
                }
                std::fs::write(&path, bytes).map_err(at(&path))?;
            }
            let index = build.join("index.html");
            std::fs::write(&index, &self.page).map_err(at(&index))
        })();
        if let Err(e) = written {
            let _ = std::fs::remove_dir_all(&build);
            return Err(e);
        }
        // Replace `out` only now that the new report is complete.
        if out.exists() {
            let old = parent.join(format!(".{folder}.old-{}", std::process::id()));
            std::fs::rename(out, &old).map_err(at(out))?;
            std::fs::rename(&build, out).map_err(at(out))?;
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&build, out).map_err(at(out))?;
        }
        Ok(())
    }
}

/// A failed stage's error, as text for the page.
type StageResult = Result<(), String>;

struct Run<'a> {
    d: &'a Description,
    files: Vec<(String, Vec<u8>)>,
    stages: Vec<Stage>,
    results: Results,
    progress: &'a dyn Progress,
}

impl Run<'_> {
    fn stage(
        &mut self,
        id: &'static str,
        title: &'static str,
        command: String,
        f: impl FnOnce(&mut Self) -> StageResult,
    ) {
        let start = Instant::now();
        let r = f(self);
        self.stages.push(Stage {
            id,
            title,
            command,
            seconds: start.elapsed().as_secs_f64(),
            over_budget: start.elapsed().as_secs_f64() > STAGE_BUDGET_S,
            ok: r.is_ok(),
            error: r.err(),
        });
        self.progress.tick();
    }

    fn file(&mut self, path: &str, bytes: impl Into<Vec<u8>>) {
        self.files.push((path.into(), bytes.into()));
    }

    fn json(&mut self, path: &str, v: &impl Serialize) -> StageResult {
        let text = serde_json::to_string_pretty(v).map_err(|e| e.to_string())? + "\n";
        self.file(path, text);
        Ok(())
    }
}

fn text<T, E: std::fmt::Display>(r: Result<T, E>) -> Result<T, String> {
    r.map_err(|e| e.to_string())
}

/// How many stages [`Plan::run`] runs (for a progress bar).
pub const STAGES: u64 = 21;

impl Plan {
    /// Runs every stage on vehicle `d` (its file `vehicle`, whose TOML is `toml`, or the
    /// embedded default), one after the other, a failed stage recorded and the rest run.
    ///
    /// # Errors
    /// [`EveryStageFailed`] when no stage ran (an unusable vehicle).
    pub fn run(
        &self,
        d: &Description,
        vehicle: Option<&str>,
        toml: &str,
        progress: &dyn Progress,
    ) -> Result<Report, EveryStageFailed> {
        progress.start("report", STAGES);
        let mut r = Run {
            d,
            files: vec![],
            stages: vec![],
            results: Results::default(),
            progress,
        };
        let v = vehicle;
        let cmd = |words: &str| ahv_command(words, v);
        r.stage(
            "three_view",
            "Three-view",
            cmd("geometry three-view --out data/three_view.svg"),
            |r| {
                let g = text(Geometry::new(r.d))?;
                r.file(
                    "data/three_view.svg",
                    crate::three_view::three_view(&g, r.d),
                );
                let s = ahv::study::geometry::summary(&g.mesh, Some(&g.flow_path));
                r.json("data/geometry.json", &s)?;
                r.results.geometry = Some(s);
                Ok(())
            },
        );
        r.stage(
            "fig3",
            "Fig. 3: viscous share of the drag",
            self.drag
                .command_line(v, &["--json", "--plot", "data/fig3_drag.svg"]),
            |r| {
                let rows = text(AeroBody::vehicle(r.d).and_then(|b| self.drag.run(&b)))?;
                r.file(
                    "data/fig3_drag.svg",
                    figures::drag(&rows, self.drag.altitude),
                );
                r.json("data/fig3_aero.json", &rows)?;
                r.results.drag = Some(rows);
                Ok(())
            },
        );
        r.stage(
            "vtk",
            "Surface Cp and heat flux (VTK)",
            self.surface
                .command_line(v, &["--json", "--vtk", "data/mesh_cp_heat.vtk"]),
            |r| {
                let body = text(AeroBody::vehicle(r.d))?;
                let vtk = text(self.surface.surface_vtk(&body))?;
                r.file("data/mesh_cp_heat.vtk", vtk);
                let rows = text(self.surface.run(&body))?;
                r.json("data/vtk_condition.json", &rows)
            },
        );
        r.stage(
            "fig4",
            "Fig. 4: bending modes",
            self.modes
                .command_line(v, &["--json", "--plot", "data/fig4_modes.svg"]),
            |r| {
                let m = text(self.modes.run(r.d))?;
                r.file("data/fig4_modes.svg", figures::modes(&m));
                r.json("data/fig4_modes.json", &m)?;
                r.results.modes = Some(m);
                Ok(())
            },
        );
        r.stage(
            "fig6",
            "Fig. 6: thrust coefficient",
            self.engine
                .command_line(v, &["--json", "--plot", "data/fig6_ct.svg"]),
            |r| {
                let lines = text(self.engine.thrust_map(r.d))?;
                r.file(
                    "data/fig6_ct.svg",
                    figures::thrust(&lines, self.engine.mach, self.engine.altitude),
                );
                let point = text(self.engine.run(r.d))?;
                r.json("data/fig6_engine.json", &point)?;
                r.results.engine = Some((point, lines));
                Ok(())
            },
        );
        r.stage(
            "fig7",
            "Fig. 7: thrust response to a bending disturbance",
            self.response.command_line(v) + " --json --plot data/fig7_response.svg",
            |r| {
                let cases = text(self.response.run(r.d))?;
                r.file(
                    "data/fig7_response.svg",
                    figures::thrust_response(&cases, &self.response),
                );
                r.json("data/fig7_response.json", &cases)?;
                r.results.response = Some(cases);
                Ok(())
            },
        );
        r.stage(
            "divergence",
            "Structural divergence against Mach",
            self.divergence.command_line(v) + " --json",
            |r| {
                let out = text(self.divergence.run(r.d))?;
                r.json("data/divergence.json", &out)?;
                r.results.divergence = Some(out);
                Ok(())
            },
        );
        r.stage(
            "validation",
            "Fig. 9: validation against exact theory",
            self.vehicle_laws.command_line(v) + " --json --plot data/fig9_laws.svg",
            |r| {
                let rows = text(ahv::study::validation::pressure_laws())?;
                let vehicle = text(self.vehicle_laws.run(r.d))?;
                r.file("data/fig9_laws.svg", figures::vehicle_laws(&vehicle));
                r.json(
                    "data/validation.json",
                    &serde_json::json!({ "pressure_laws": rows, "vehicle": vehicle }),
                )?;
                r.results.validation = Some(rows);
                r.results.vehicle_laws = Some(vehicle);
                Ok(())
            },
        );
        r.stage(
            "database",
            "Table 3: coefficient database",
            self.database.command_line(v, "data/db.csv") + " --json",
            |r| {
                let db = text(self.database.run(r.d, &()))?;
                let sidecar = db.sidecar(v.unwrap_or("default"));
                let sidecar_text = text(serde_json::to_string_pretty(&sidecar))? + "\n";
                r.file("data/db.csv", dbio::to_csv(&db.rows));
                #[cfg(feature = "arrow")]
                r.file(
                    "data/db.arrow",
                    text(dbio::to_arrow(&db.rows, &sidecar_text))?,
                );
                r.file("data/db.holdout.csv", dbio::to_csv(&db.holdout));
                r.file("data/db.json", sidecar_text);
                r.results.database = Some(db);
                Ok(())
            },
        );
        r.stage(
            "fit",
            "Fitted formulas (eq. 39)",
            cmd("fit --database data/db.csv --out data/fit.json --json"),
            |r| {
                let Some(db) = &r.results.database else {
                    return Err("the database stage failed".into());
                };
                // Fit the file as written, so that `ahv fit` on it gives the same bits.
                let read = |rows| dbio::read_csv("data/db.csv", &dbio::to_csv(rows));
                let data = text(read(&db.rows))?;
                let holdout = if db.holdout.is_empty() {
                    Samples {
                        inputs: vec![],
                        outputs: vec![],
                    }
                } else {
                    text(read(&db.holdout))?
                };
                let request = FitRequest {
                    settings: self.fit,
                    database: "data/db.csv".into(),
                    altitude: db.altitude,
                    structure_temperature: db.options.structure_temperature,
                    vehicle_sha256: Some(db.vehicle_sha256.clone()),
                };
                let f = text(request.run(r.d, &data, &holdout))?;
                r.json("data/fit.json", &f)?;
                r.results.fit = Some(f);
                Ok(())
            },
        );
        r.stage(
            "trim_map",
            "Figs. 10–14: envelope and trim maps",
            self.trim_map.command_line(v, "data/trim_map"),
            |r| {
                let map = text(self.trim_map.run(r.d))?;
                r.file("data/trim_map/trim_map.csv", map.to_csv());
                for (name, svg) in figures::trim_maps(&map) {
                    r.file(&format!("data/trim_map/{name}"), svg);
                }
                r.file("data/trim_map/fig10_envelope.svg", figures::envelope(&map));
                r.results.trim_map = Some(map);
                Ok(())
            },
        );
        let linear = LinearRequest {
            mach: self.open_loop.mach,
            altitude: self.open_loop.altitude,
            physics: self.open_loop.physics.clone(),
        };
        r.stage(
            "linearize",
            "Open-loop poles and zeros at Mach 8, 25 km",
            linear.command_line("linearize", v) + " --json",
            |r| {
                let o = text(self.open_loop.run(r.d))?;
                r.json("data/linearize.json", &o.linear)?;
                r.results.linear = Some(o.linear.clone());
                for (name, svg) in figures::open_loop(&o) {
                    r.file(&format!("data/open_loop/{name}"), svg);
                }
                r.json("data/open_loop/open_loop.json", &o)?;
                r.results.open_loop = Some(o);
                Ok(())
            },
        );
        if let Some(s) = r.stages.last_mut() {
            // The figures come from the same run; their own command names the folder.
            s.command = format!(
                "{}; {}",
                s.command,
                self.open_loop.command_line(v, "data/open_loop")
            );
        }
        for (id, title, request, dir) in [
            (
                "fig15",
                "Fig. 15: poles and zeros against altitude",
                &self.fig15,
                "data/fig15",
            ),
            (
                "fig16",
                "Fig. 16: poles and zeros against Mach",
                &self.fig16,
                "data/fig16",
            ),
        ] {
            r.stage(id, title, request.command_line(v, dir) + " --json", |r| {
                let pz = text(request.run(r.d))?;
                r.file(&format!("{dir}/pole_zero.csv"), pz.to_csv());
                r.file(&format!("{dir}/pole_zero.svg"), figures::pole_zero(&pz));
                r.json(&format!("{dir}/pole_zero.json"), &pz)?;
                if id == "fig15" {
                    r.results.fig15 = Some(pz);
                } else {
                    r.results.fig16 = Some(pz);
                }
                Ok(())
            });
        }
        r.stage(
            "table4",
            "Table 4: mode sensitivity",
            linear.command_line("sensitivity", v) + " --json",
            |r| match &r.results.linear {
                // The design point's analysis is Table 4: the same trim, the same model.
                Some(l) => {
                    let s = l.sensitivity();
                    r.json("data/table4_sensitivity.json", &s)
                }
                None => Err("the linearize stage failed".into()),
            },
        );
        r.stage(
            "table5",
            "Table 5: mode sensitivity, first mode at 2 Hz",
            self.table5.command_line("sensitivity", v) + " --json",
            |r| {
                let l = text(self.table5.run(r.d))?;
                r.json("data/table5_sensitivity.json", &l.sensitivity())?;
                r.results.table5 = Some(l);
                Ok(())
            },
        );
        r.stage(
            "sensitivity",
            "Geometric sensitivities and a design step",
            format!(
                "{} --json; {} --json",
                self.sensitivity
                    .sensitivity
                    .trim
                    .command_line("poles", &[], v),
                self.sensitivity.command_line(v)
            ),
            |r| {
                // Every parameter for the table; the step moves the free ones among them.
                let s = text(self.sensitivity.sensitivity.run(r.d))?;
                let step = text(self.sensitivity.run_from(r.d, &s))?;
                r.json("data/sensitivity/poles.json", &s)?;
                r.file(
                    "data/sensitivity/poles.csv",
                    ahv::study::sensitivity::poles::to_csv(&s),
                );
                r.file(
                    "data/sensitivity/trim.csv",
                    ahv::study::sensitivity::trim::to_csv(&s.trim),
                );
                r.json("data/sensitivity/design.json", &step)?;
                r.results.sensitivity = Some((s, step));
                Ok(())
            },
        );
        for (id, title, request, dir) in [
            (
                "control",
                "Flight control: LQR design and a speed step",
                &self.control,
                "data/control/speed",
            ),
            (
                "climb",
                "Flight control: an altitude step",
                &self.climb,
                "data/control/climb",
            ),
        ] {
            let command = format!(
                "{}; {}",
                request.design.command_line(v) + " --json",
                request.command_line(v) + &format!(" --csv {dir}.csv --plot {dir}.svg")
            );
            r.stage(id, title, command, |r| {
                let f = text(request.run(r.d))?;
                r.file(&format!("{dir}.csv"), f.to_csv());
                r.file(&format!("{dir}.svg"), figures::closed_loop(&f));
                r.json(&format!("{dir}.json"), &f)?;
                if id == "control" {
                    let (m, p) = figures::loop_bode(&f.design);
                    r.file("data/control/loop_magnitude.svg", m);
                    r.file("data/control/loop_phase.svg", p);
                    r.results.control = Some(f);
                } else {
                    r.results.climb = Some(f);
                }
                Ok(())
            });
        }
        r.stage(
            "schedule",
            "Flight control: gain schedule over Mach and altitude",
            self.schedule.command_line(v) + " --json --csv data/control/schedule.csv",
            |r| {
                let s = text(self.schedule.run(r.d, &()))?;
                r.file(
                    "data/control/schedule_margins.svg",
                    figures::schedule_margins(&s),
                );
                r.file("data/control/schedule.csv", s.to_csv());
                r.json("data/control/schedule.json", &s)?;
                r.results.schedule = Some(s);
                Ok(())
            },
        );
        r.stage(
            "robustness",
            "Flight control: Monte Carlo of the closed loop",
            self.robustness.command_line(v) + " --json --csv data/control/robustness.csv",
            |r| {
                let m = text(self.robustness.run(r.d, &()))?;
                r.file("data/control/robustness.csv", m.to_csv());
                r.json("data/control/robustness.json", &m)?;
                r.results.robustness = Some(m);
                Ok(())
            },
        );
        progress.finish();
        if r.stages.iter().all(|s| !s.ok) {
            let first = r.stages[0].error.clone().unwrap_or_default();
            return Err(EveryStageFailed(first));
        }
        let page = page::page(&r.results, &r.stages, &r.files, vehicle, toml);
        Ok(Report {
            page,
            files: r.files,
            stages: r.stages,
            results: r.results,
        })
    }
}

/// Whether `out` may receive a report: absent, an empty folder, or a folder holding a
/// previous report (its `index.html` and `data/`), whose parent folder can be written. A
/// report never replaces anything else — a file, or a folder of the user's.
///
/// # Errors
/// `InvalidInput` naming what is in the way; the file system's error for a parent that
/// cannot be created or written.
pub fn check_destination(out: &Path) -> std::io::Result<()> {
    use std::io::{Error, ErrorKind};
    let refuse = |why: &str| {
        Error::new(
            ErrorKind::InvalidInput,
            format!(
                "'{}' {why}: a report replaces only an earlier report",
                out.display()
            ),
        )
    };
    if out.is_file() {
        return Err(refuse("is a file"));
    }
    if out.is_dir() {
        let previous = out.join("index.html").is_file() && out.join("data").is_dir();
        let empty = std::fs::read_dir(out)?.next().is_none();
        if !previous && !empty {
            return Err(refuse("is a folder that holds no report"));
        }
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent)
        .map_err(|e| Error::new(e.kind(), format!("'{}': {e}", parent.display())))?;
    let probe = parent.join(format!(".ahv-report-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| {
        Error::new(
            e.kind(),
            format!("'{}' cannot be written: {e}", parent.display()),
        )
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// No stage of a report ran; the first stage's error.
#[derive(Debug, Clone, PartialEq)]
pub struct EveryStageFailed(pub String);

impl std::fmt::Display for EveryStageFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "every stage of the report failed; the first: {}", self.0)
    }
}

impl std::error::Error for EveryStageFailed {}

/// `ahv WORDS` with the vehicle flag where one was given.
fn ahv_command(words: &str, vehicle: Option<&str>) -> String {
    match vehicle {
        Some(f) => format!("ahv {words} --vehicle {f}"),
        None => format!("ahv {words}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_report_replaces_only_an_earlier_report() {
        let root = std::env::temp_dir().join(format!("ahv-destination-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).unwrap();
        // Absent, or an empty folder: fine.
        assert!(check_destination(&root.join("new")).is_ok());
        std::fs::create_dir(root.join("empty")).unwrap();
        assert!(check_destination(&root.join("empty")).is_ok());
        // A file, or a folder of the user's: refused, and left as it was.
        std::fs::write(root.join("thesis.tex"), "x").unwrap();
        let e = check_destination(&root.join("thesis.tex")).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        std::fs::create_dir(root.join("mine")).unwrap();
        std::fs::write(root.join("mine/notes.txt"), "x").unwrap();
        assert!(check_destination(&root.join("mine")).is_err());
        let report = Report {
            page: "<html></html>".into(),
            files: vec![("data/x.json".into(), b"{}".to_vec())],
            stages: vec![],
            results: Results::default(),
        };
        assert!(report.write(&root.join("mine")).is_err());
        assert_eq!(
            std::fs::read_to_string(root.join("mine/notes.txt")).unwrap(),
            "x"
        );
        // An earlier report is replaced whole.
        report.write(&root.join("r")).unwrap();
        assert!(check_destination(&root.join("r")).is_ok());
        report.write(&root.join("r")).unwrap();
        assert!(root.join("r/index.html").is_file() && root.join("r/data/x.json").is_file());
        let _ = std::fs::remove_dir_all(&root);
    }
}
