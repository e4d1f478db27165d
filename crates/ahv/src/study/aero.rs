//! Aerodynamic coefficients over a sweep of Mach, α and δe — inviscid, or with skin friction
//! and the wall's heating (the paper's Fig. 3) — on the vehicle or any closed STL body.

use rayon::prelude::*;
use serde::Serialize;

use crate::aero::{AeroModel, Coefficients, DahlemBuckK, FlowCondition, Reference};
use crate::atmosphere::{AtmosphereState, us76};
use crate::description::{Description, PressureMethod};
use crate::error::{Error, Result};
use crate::geometry::{Geometry, Mesh, export};
use crate::study::{check_count, command, sweep_text};
use crate::thermal::{BoundaryLayer, Freestream, ThermalModel, Wall};

/// A body to evaluate: its panel model, mesh and wall model.
#[derive(Debug, Clone)]
pub struct AeroBody {
    /// The panel model.
    pub model: AeroModel,
    /// The surface (for per-panel output).
    pub mesh: Mesh,
    /// Boundary layers and wall.
    pub thermal: ThermalModel,
}

impl AeroBody {
    /// The vehicle of `d`, with its `[aero]` methods and `[thermal]` wall.
    ///
    /// # Errors
    /// An invalid description.
    pub fn vehicle(d: &Description) -> Result<AeroBody> {
        let g = Geometry::new(d)?;
        Ok(AeroBody {
            model: AeroModel::new(&g, d),
            mesh: g.mesh,
            thermal: ThermalModel::from_description(d)?,
        })
    }

    /// A closed mesh with one windward and one leeward method everywhere, a radiative wall
    /// (emissivity 0.8) and the default boundary layer.
    ///
    /// # Errors
    /// A mesh the panel model cannot use.
    pub fn mesh(
        mesh: Mesh,
        windward: PressureMethod,
        leeward: PressureMethod,
        reference: Reference,
    ) -> Result<AeroBody> {
        let model = AeroModel::from_mesh(
            &mesh,
            |_| (windward, leeward, DahlemBuckK::Newtonian),
            reference,
        )?;
        Ok(AeroBody {
            model,
            mesh,
            thermal: ThermalModel::uniform(BoundaryLayer::default(), Wall::Radiative(0.8)),
        })
    }
}

/// Coefficients over every (Mach, α, δe), Mach slowest.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroSweepRequest {
    /// Mach numbers.
    pub machs: Vec<f64>,
    /// Altitude (m): the freestream state.
    pub altitude: f64,
    /// α values (rad).
    pub alphas: Vec<f64>,
    /// δe values (rad).
    pub elevators: Vec<f64>,
    /// Skin friction and heating (paper eq. 10–17).
    pub viscous: bool,
    /// The wall, in place of the body's own.
    pub wall: Option<Wall>,
}

/// One component's share of the coefficients.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentRow {
    /// Component name.
    pub component: &'static str,
    /// Axial force coefficient.
    #[serde(rename = "CA")]
    pub ca: f64,
    /// Normal force coefficient.
    #[serde(rename = "CN")]
    pub cn: f64,
    /// Pitching moment coefficient.
    #[serde(rename = "Cm")]
    pub cm: f64,
}

/// The share of detached panels above which the faces warn that the windward method does
/// not suit the body.
pub const DETACHED_WARNING: f64 = 0.1;

/// The coefficients at one condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroRow {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude_m: f64,
    /// α (rad).
    #[serde(rename = "alpha_deg", serialize_with = "crate::study::deg")]
    pub alpha: f64,
    /// δe (rad).
    #[serde(rename = "elevator_deg", serialize_with = "crate::study::deg")]
    pub elevator: f64,
    /// Lift coefficient.
    #[serde(rename = "CL")]
    pub cl: f64,
    /// Drag coefficient, pressure and friction.
    #[serde(rename = "CD")]
    pub cd: f64,
    /// Pressure drag.
    #[serde(rename = "CD_inviscid")]
    pub cd_inviscid: f64,
    /// Friction drag.
    #[serde(rename = "CD_viscous")]
    pub cd_viscous: f64,
    /// Friction share of the drag.
    pub viscous_share: f64,
    /// Area-weighted mean wall temperature (K), viscous only.
    #[serde(
        rename = "mean_wall_temperature_K",
        skip_serializing_if = "Option::is_none"
    )]
    pub mean_wall_temperature: Option<f64>,
    /// Pitching moment coefficient.
    #[serde(rename = "Cm")]
    pub cm: f64,
    /// Axial force coefficient.
    #[serde(rename = "CA")]
    pub ca: f64,
    /// Normal force coefficient.
    #[serde(rename = "CN")]
    pub cn: f64,
    /// L/D.
    pub lift_to_drag: f64,
    /// Panels beyond shock detachment (their windward law falls back to modified
    /// Newtonian there).
    pub detached_panels: usize,
    /// Their share of all the panels: above [`DETACHED_WARNING`] the windward method does
    /// not suit the body (a blunt one wants Newtonian).
    pub detached_share: f64,
    /// Per component.
    pub components: Vec<ComponentRow>,
}

impl AeroSweepRequest {
    fn air(&self) -> Result<AtmosphereState<f64>> {
        us76(self.altitude)
    }

    /// The conditions, Mach slowest, then α, then δe.
    pub fn conditions(&self) -> Result<Vec<FlowCondition<f64>>> {
        check_count(
            "aerodynamic conditions",
            self.machs.len() * self.alphas.len() * self.elevators.len(),
        )?;
        let a = self.air()?.speed_of_sound;
        let mut out = vec![];
        for &m in &self.machs {
            for &alpha in &self.alphas {
                for &e in &self.elevators {
                    let mut c = FlowCondition::new(m, alpha, e);
                    c.speed = m * a;
                    out.push(c);
                }
            }
        }
        Ok(out)
    }

    fn thermal(&self, body: &AeroBody) -> ThermalModel {
        match self.wall {
            Some(w) => ThermalModel::uniform(body.thermal.boundary_layer, w),
            None => body.thermal.clone(),
        }
    }

    fn freestream(air: &AtmosphereState<f64>, mach: f64) -> Freestream<f64> {
        Freestream {
            mach,
            pressure: air.pressure,
            temperature: air.temperature,
        }
    }

    /// The coefficients at every condition, in order.
    ///
    /// # Errors
    /// Conditions outside the methods' validity; an empty or oversized sweep.
    pub fn run(&self, body: &AeroBody) -> Result<Vec<AeroRow>> {
        self.run_at(body, &self.conditions()?)
    }

    /// The coefficients at `conditions` (each with its own Mach, α, δe and speed) in this
    /// request's atmosphere, viscosity and wall, in order — the grid's `machs`, `alphas`
    /// and `elevators` unused: the entry for scattered points (the Python package's
    /// vectorised `aero`).
    ///
    /// # Errors
    /// As [`AeroSweepRequest::run`].
    pub fn run_at(
        &self,
        body: &AeroBody,
        conditions: &[FlowCondition<f64>],
    ) -> Result<Vec<AeroRow>> {
        check_count("aerodynamic conditions", conditions.len())?;
        let air = self.air()?;
        let thermal = self.thermal(body);
        let results: Vec<(Coefficients<f64>, Option<f64>)> = if self.viscous {
            conditions
                .par_iter()
                .map(|c| {
                    let fs = Self::freestream(&air, c.mach);
                    let (k, _) = body.model.evaluate_viscous(c, &fs, &thermal, None, &[])?;
                    let h = body.model.heating(c, &fs, &thermal)?;
                    Ok((k, Some(h.mean_wall_temperature)))
                })
                .collect::<Result<_>>()?
        } else {
            body.model
                .sweep(conditions)?
                .into_iter()
                .map(|k| (k, None))
                .collect()
        };
        let panels = body.mesh.panels.area.len().max(1) as f64;
        Ok(results
            .into_iter()
            .zip(conditions)
            .map(|((r, wall), c)| AeroRow {
                mach: c.mach,
                altitude_m: self.altitude,
                alpha: c.alpha,
                elevator: c.elevator,
                cl: r.cl,
                cd: r.cd,
                cd_inviscid: r.cd_inviscid,
                cd_viscous: r.cd_viscous,
                viscous_share: if r.cd != 0.0 {
                    r.cd_viscous / r.cd
                } else {
                    0.0
                },
                mean_wall_temperature: wall,
                cm: r.cm,
                ca: r.ca,
                cn: r.cn,
                lift_to_drag: if r.cd != 0.0 { r.cl / r.cd } else { 0.0 },
                detached_panels: r.detached_panels,
                detached_share: r.detached_panels as f64 / panels,
                components: r
                    .components
                    .iter()
                    .map(|(k, f)| ComponentRow {
                        component: k.name(),
                        ca: f.ca,
                        cn: f.cn,
                        cm: f.cm,
                    })
                    .collect(),
            })
            .collect())
    }

    /// The mesh with per-panel Cp — and, viscous, wall temperature, heat flux and skin
    /// friction — at the first condition, as legacy VTK.
    ///
    /// # Errors
    /// As [`AeroSweepRequest::run`].
    pub fn surface_vtk(&self, body: &AeroBody) -> Result<Vec<u8>> {
        let conditions = self.conditions()?;
        let first = &conditions[0];
        let cp = body.model.pressure_coefficients(first)?;
        let mut bytes = Vec::new();
        let written = if self.viscous {
            let fs = Self::freestream(&self.air()?, first.mach);
            let h = body.model.heating(first, &fs, &self.thermal(body))?;
            let fields: [(&str, &[f64]); 4] = [
                ("Cp", &cp),
                ("wall_temperature_K", &h.wall_temperature),
                ("heat_flux_W_m2", &h.heat_flux),
                ("skin_friction", &h.skin_friction),
            ];
            export::write_vtk(&body.mesh, &fields, &mut bytes)
        } else {
            export::write_vtk(&body.mesh, &[("Cp", &cp)], &mut bytes)
        };
        written.map_err(|e| Error::File {
            path: "VTK output".into(),
            message: e.to_string(),
        })?;
        Ok(bytes)
    }

    /// The equivalent `ahv aero` command on the vehicle, with `extra` flags appended
    /// (`--json`, `--plot FILE`, …).
    pub fn command_line(&self, vehicle: Option<&str>, extra: &[&str]) -> String {
        let deg: Vec<f64> = self.alphas.iter().map(|a| a.to_degrees()).collect();
        let mut w = vec![
            "aero".into(),
            "--mach".into(),
            sweep_text(&self.machs),
            "--alpha".into(),
            sweep_text(&deg),
        ];
        if self.elevators.iter().any(|&e| e != 0.0) {
            let deg: Vec<f64> = self.elevators.iter().map(|a| a.to_degrees()).collect();
            w.extend(["--elevator".into(), sweep_text(&deg)]);
        }
        if self.altitude != 25_000.0 {
            w.extend(["--altitude".into(), self.altitude.to_string()]);
        }
        w.extend([
            "--viscous".into(),
            if self.viscous { "on" } else { "off" }.into(),
        ]);
        w.extend(extra.iter().map(|s| s.to_string()));
        command(w, vehicle)
    }
}

/// The rows as CSV (the command line's `--csv`).
pub fn to_csv(rows: &[AeroRow]) -> String {
    let mut s = String::from(
        "mach,altitude_m,alpha_deg,elevator_deg,CL,CD,CD_inviscid,CD_viscous,viscous_share,Cm,CA,CN,lift_to_drag,mean_wall_temperature_K,detached_panels\n",
    );
    for r in rows {
        let wall = r
            .mean_wall_temperature
            .map(|t| t.to_string())
            .unwrap_or_default();
        let fields = [
            r.mach,
            r.altitude_m,
            r.alpha.to_degrees(),
            r.elevator.to_degrees(),
            r.cl,
            r.cd,
            r.cd_inviscid,
            r.cd_viscous,
            r.viscous_share,
            r.cm,
            r.ca,
            r.cn,
            r.lift_to_drag,
        ]
        .map(|v| v.to_string());
        s += &format!("{},{wall},{}\n", fields.join(","), r.detached_panels);
    }
    s
}
