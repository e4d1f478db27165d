//! `ahv aero`: inviscid aerodynamic coefficients of the vehicle or of any STL body, at one
//! condition or a sweep.

use std::path::PathBuf;

use ahv::aero::{AeroModel, DahlemBuckK, FlowCondition, Reference};
use ahv::atmosphere::us76;
use ahv::description::PressureMethod;
use ahv::geometry::{Geometry, export};
use ahv::thermal::{BoundaryLayer, Freestream, ThermalModel, Wall};
use clap::{Args, ValueEnum};
use serde::Serialize;

use crate::args::{Sweep, finite, sweep};
use crate::commands::{geometry::read_mesh, vehicle};
use crate::output::write_atomic;

/// Flags of `ahv aero`.
#[derive(Debug, Args)]
pub struct AeroArgs {
    /// Freestream Mach number, or a sweep START:STOP:STEP
    #[arg(long, value_parser = sweep, allow_hyphen_values = true)]
    mach: Sweep,
    /// Geometric altitude in metres (0–86000); sets the freestream state
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Angle of attack in degrees, or a sweep START:STOP:STEP
    #[arg(long, value_name = "DEG", value_parser = sweep, allow_hyphen_values = true)]
    alpha: Sweep,
    /// Elevator deflection in degrees (trailing edge down positive), or a sweep
    #[arg(long, value_name = "DEG", default_value = "0", value_parser = sweep, allow_hyphen_values = true)]
    elevator: Sweep,
    /// Vehicle file (TOML); the embedded default vehicle when omitted
    #[arg(long, value_name = "FILE", conflicts_with = "mesh")]
    vehicle: Option<PathBuf>,
    /// A closed body from an STL file (metres) instead of the vehicle
    #[arg(long, value_name = "FILE.stl", requires_all = ["ref_area", "ref_length"])]
    mesh: Option<PathBuf>,
    /// Windward method for --mesh
    #[arg(long, value_enum, default_value = "tangent-wedge", requires = "mesh")]
    windward: Method,
    /// Leeward method for --mesh
    #[arg(long, value_enum, default_value = "prandtl-meyer", requires = "mesh")]
    leeward: Method,
    /// Reference area in m² for --mesh
    #[arg(long, value_name = "M2", value_parser = finite, requires = "mesh")]
    ref_area: Option<f64>,
    /// Reference length in m for --mesh
    #[arg(long, value_name = "M", value_parser = finite, requires = "mesh")]
    ref_length: Option<f64>,
    /// Moment reference point X,Y,Z in metres for --mesh (default the origin)
    #[arg(long, value_name = "X,Y,Z", value_parser = point, requires = "mesh", allow_negative_numbers = true)]
    moment_ref: Option<[f64; 3]>,
    /// Skin friction from the boundary layers (paper eq. 10–17)
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    /// Wall temperature: "radiative" (equilibrium) or a fixed temperature in K; the vehicle
    /// file's [thermal] section when omitted
    #[arg(long, value_name = "K|radiative", value_parser = wall_spec)]
    wall_temperature: Option<Wall>,
    /// Also write the mesh with per-panel Cp (and, viscous, wall temperature and heat flux)
    /// at the first condition as legacy VTK
    #[arg(long, value_name = "FILE.vtk")]
    vtk: Option<PathBuf>,
    /// Write the drag against α (inviscid and total, the paper's Fig. 3) as an SVG chart
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Print JSON (an array, one object per condition)
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print CSV (a header and one row per condition)
    #[arg(long)]
    csv: bool,
}

/// A switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    /// Enabled
    On,
    /// Disabled
    Off,
}

fn wall_spec(s: &str) -> Result<Wall, String> {
    if s == "radiative" {
        return Ok(Wall::Radiative(0.8));
    }
    let t =
        finite(s).map_err(|_| format!("'{s}' is neither \"radiative\" nor a temperature in K"))?;
    if t > 0.0 && t < 5000.0 {
        Ok(Wall::Fixed(t))
    } else {
        Err(format!("wall temperature {t} K must be in (0, 5000)"))
    }
}

/// Pressure methods by their command-line names.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Method {
    /// Modified Dahlem–Buck with the S/HABP Mach correction (paper eq. 1–3)
    DahlemBuck,
    /// Hypersonic small-disturbance expansion, leeward (paper eq. 7)
    PrandtlMeyerFit,
    /// Linnell–Bailey tangent cone (paper eq. 8)
    TangentCone,
    /// Edwards tangent cone (NASA TP-1539)
    TangentConeEdwards,
    /// Hypersonic shock-expansion, leeward (paper eq. 9)
    ShockExpansion,
    /// Newtonian 2 sin²δ
    Newtonian,
    /// Modified Newtonian Cp_max sin²δ
    ModifiedNewtonian,
    /// Tangent wedge, exact oblique shock
    TangentWedge,
    /// Exact Prandtl–Meyer expansion
    PrandtlMeyer,
}

impl From<Method> for PressureMethod {
    fn from(m: Method) -> Self {
        match m {
            Method::DahlemBuck => PressureMethod::DahlemBuck,
            Method::PrandtlMeyerFit => PressureMethod::PrandtlMeyerFit,
            Method::TangentCone => PressureMethod::TangentCone,
            Method::TangentConeEdwards => PressureMethod::TangentConeEdwards,
            Method::ShockExpansion => PressureMethod::ShockExpansion,
            Method::Newtonian => PressureMethod::Newtonian,
            Method::ModifiedNewtonian => PressureMethod::ModifiedNewtonian,
            Method::TangentWedge => PressureMethod::TangentWedge,
            Method::PrandtlMeyer => PressureMethod::PrandtlMeyer,
        }
    }
}

fn point(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s.split(',').map(finite).collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(v).map_err(|_| format!("'{s}' is not X,Y,Z"))
}

/// One output row; the JSON field names are part of the stable interface.
#[derive(Debug, Serialize)]
struct Row {
    mach: f64,
    altitude_m: f64,
    alpha_deg: f64,
    elevator_deg: f64,
    #[serde(rename = "CL")]
    cl: f64,
    #[serde(rename = "CD")]
    cd: f64,
    #[serde(rename = "CD_inviscid")]
    cd_inviscid: f64,
    #[serde(rename = "CD_viscous")]
    cd_viscous: f64,
    viscous_share: f64,
    #[serde(
        rename = "mean_wall_temperature_K",
        skip_serializing_if = "Option::is_none"
    )]
    mean_wall_temperature_k: Option<f64>,
    #[serde(rename = "Cm")]
    cm: f64,
    #[serde(rename = "CA")]
    ca: f64,
    #[serde(rename = "CN")]
    cn: f64,
    lift_to_drag: f64,
    detached_panels: usize,
    components: Vec<ComponentRow>,
}

#[derive(Debug, Serialize)]
struct ComponentRow {
    component: &'static str,
    #[serde(rename = "CA")]
    ca: f64,
    #[serde(rename = "CN")]
    cn: f64,
    #[serde(rename = "Cm")]
    cm: f64,
}

/// Runs `ahv aero`.
pub fn run(args: &AeroArgs) -> anyhow::Result<()> {
    let air = us76(args.altitude)?;
    let machs = args.mach.values();
    let (model, mesh, mut thermal) = match &args.mesh {
        Some(path) => {
            let mesh = read_mesh(path)?;
            let (w, l) = (args.windward.into(), args.leeward.into());
            let reference = Reference {
                area: args.ref_area.unwrap_or(1.0),
                length: args.ref_length.unwrap_or(1.0),
                moment: args.moment_ref.unwrap_or([0.0; 3]),
            };
            let model = AeroModel::from_mesh(&mesh, |_| (w, l, DahlemBuckK::Newtonian), reference)?;
            let thermal = ThermalModel::uniform(BoundaryLayer::default(), Wall::Radiative(0.8));
            (model, mesh, thermal)
        }
        None => {
            let d = vehicle::load(args.vehicle.as_deref())?;
            let g = Geometry::new(&d)?;
            (
                AeroModel::new(&g, &d),
                g.mesh,
                ThermalModel::from_description(&d),
            )
        }
    };
    if let Some(wall) = args.wall_temperature {
        thermal = ThermalModel::uniform(thermal.boundary_layer, wall);
    }
    let viscous = args.viscous == OnOff::On;
    let mut conditions = Vec::new();
    for &m in &machs {
        for a in args.alpha.values() {
            for e in args.elevator.values() {
                let mut c = FlowCondition::new(m, a.to_radians(), e.to_radians());
                c.speed = m * air.speed_of_sound;
                conditions.push(c);
            }
        }
    }
    let freestream = |mach: f64| Freestream {
        mach,
        pressure: air.pressure,
        temperature: air.temperature,
    };
    if let (Some(path), Some(first)) = (&args.vtk, conditions.first()) {
        let cp = model.pressure_coefficients(first)?;
        let mut bytes = Vec::new();
        if viscous {
            let h = model.heating(first, &freestream(first.mach), &thermal)?;
            let fields: [(&str, &[f64]); 4] = [
                ("Cp", &cp),
                ("wall_temperature_K", &h.wall_temperature),
                ("heat_flux_W_m2", &h.heat_flux),
                ("skin_friction", &h.skin_friction),
            ];
            export::write_vtk(&mesh, &fields, &mut bytes)?;
        } else {
            export::write_vtk(&mesh, &[("Cp", &cp)], &mut bytes)?;
        }
        write_atomic(path, &bytes)?;
    }
    let (results, walls): (Vec<_>, Vec<Option<f64>>) = if viscous {
        use rayon::prelude::*;
        let r = conditions
            .par_iter()
            .map(|c| {
                let fs = freestream(c.mach);
                let k = model.coefficients_viscous(c, &fs, &thermal, None)?;
                let h = model.heating(c, &fs, &thermal)?;
                Ok((k, Some(h.mean_wall_temperature)))
            })
            .collect::<Result<Vec<_>, ahv::Error>>()?;
        r.into_iter().unzip()
    } else {
        let r = model.sweep(&conditions)?;
        let n = r.len();
        (r, vec![None; n])
    };
    let rows: Vec<Row> = results
        .into_iter()
        .zip(&conditions)
        .zip(walls)
        .map(|((r, c), wall)| Row {
            mach: c.mach,
            altitude_m: args.altitude,
            alpha_deg: c.alpha.to_degrees(),
            elevator_deg: c.elevator.to_degrees(),
            cl: r.cl,
            cd: r.cd,
            cd_inviscid: r.cd_inviscid,
            cd_viscous: r.cd_viscous,
            viscous_share: if r.cd != 0.0 {
                r.cd_viscous / r.cd
            } else {
                0.0
            },
            mean_wall_temperature_k: wall,
            cm: r.cm,
            ca: r.ca,
            cn: r.cn,
            lift_to_drag: if r.cd != 0.0 { r.cl / r.cd } else { 0.0 },
            detached_panels: r.detached_panels,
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
        .collect();
    if let Some(path) = &args.plot {
        write_atomic(path, drag_chart(&rows, args.altitude).as_bytes())?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else if args.csv {
        println!(
            "mach,altitude_m,alpha_deg,elevator_deg,CL,CD,CD_inviscid,CD_viscous,viscous_share,Cm,CA,CN,lift_to_drag,mean_wall_temperature_K,detached_panels"
        );
        for r in &rows {
            let wall = r
                .mean_wall_temperature_k
                .map(|t| t.to_string())
                .unwrap_or_default();
            let fields = [
                r.mach,
                r.altitude_m,
                r.alpha_deg,
                r.elevator_deg,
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
            println!("{},{wall},{}", fields.join(","), r.detached_panels);
        }
    } else {
        println!(
            "{:>6} {:>8} {:>8} {:>10} {:>10} {:>10} {:>7} {:>10} {:>10} {:>10} {:>7}",
            "Mach", "α (°)", "δe (°)", "CL", "CD", "CD visc", "visc %", "Cm", "CA", "CN", "L/D"
        );
        for r in &rows {
            println!(
                "{:>6.2} {:>8.3} {:>8.3} {:>10.5} {:>10.5} {:>10.5} {:>7.1} {:>10.5} {:>10.5} {:>10.5} {:>7.3}",
                r.mach,
                r.alpha_deg,
                r.elevator_deg,
                r.cl,
                r.cd,
                r.cd_viscous,
                100.0 * r.viscous_share,
                r.cm,
                r.ca,
                r.cn,
                r.lift_to_drag
            );
        }
    }
    Ok(())
}

/// The paper's Fig. 3 for this vehicle: C_D inviscid and total against α, one pair of lines
/// per Mach number and elevator setting.
fn drag_chart(rows: &[Row], altitude: f64) -> String {
    use ahv_report::chart::{LineChart, Series};
    let mut series = Vec::new();
    let mut keys: Vec<(f64, f64)> = rows.iter().map(|r| (r.mach, r.elevator_deg)).collect();
    keys.dedup();
    keys.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    keys.dedup();
    let max_share = rows.iter().map(|r| r.viscous_share).fold(0.0_f64, f64::max);
    for (mach, e) in keys {
        let pick = |f: fn(&Row) -> f64| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.mach == mach && r.elevator_deg == e)
                .map(|r| (r.alpha_deg, f(r)))
                .collect()
        };
        let tag = format!("M {mach}, δe {e}°");
        series.push(Series {
            marker: None,
            name: format!("C_D inviscid, {tag}"),
            points: pick(|r| r.cd_inviscid),
        });
        series.push(Series {
            marker: None,
            name: format!("C_D total, {tag}"),
            points: pick(|r| r.cd),
        });
    }
    LineChart {
        title: format!(
            "Drag at {:.0} km: viscous share up to {:.0} %",
            altitude / 1000.0,
            100.0 * max_share
        ),
        x_label: "angle of attack α (deg)".into(),
        y_label: "drag coefficient C_D".into(),
        series,
    }
    .to_svg()
}
