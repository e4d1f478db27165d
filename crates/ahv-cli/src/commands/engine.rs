//! `ahv engine`: the scramjet's stations, thrust and status at one condition, and the
//! paper's Fig. 6 (CT against α and FER).

use std::path::PathBuf;

use ahv::atmosphere::us76;
use ahv::geometry::Geometry;
use ahv::propulsion::{Engine, EngineResult, EngineStatus};
use ahv::structure::Beam;
use clap::Args;
use serde::Serialize;

use crate::args::finite;
use crate::commands::vehicle;
use crate::output::write_atomic;

/// Flags of `ahv engine`.
#[derive(Debug, Args)]
pub struct EngineArgs {
    /// Freestream Mach number
    #[arg(long, value_parser = finite)]
    mach: f64,
    /// Geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Angle of attack in degrees
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true)]
    alpha: f64,
    /// Fuel equivalence ratio δT
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    fer: f64,
    /// First-mode displacement η (the nose slope turns the forebody flow, eq. 36)
    #[arg(long, default_value = "0", value_parser = finite, allow_negative_numbers = true)]
    eta: f64,
    /// Vehicle file (TOML); the embedded default vehicle when omitted
    #[arg(long, value_name = "FILE")]
    vehicle: Option<PathBuf>,
    /// Write CT against α (0–10°) for FER 0.2–1 at this Mach and altitude (the paper's Fig. 6)
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct Output {
    mach: f64,
    altitude_m: f64,
    alpha_deg: f64,
    fer: f64,
    eta: f64,
    status: EngineStatus,
    #[serde(rename = "thrust_N")]
    thrust_n: f64,
    #[serde(rename = "CT")]
    ct: f64,
    #[serde(rename = "Cm")]
    cm: f64,
    mass_flow_kg_s: f64,
    fuel_flow_kg_s: f64,
    specific_impulse_s: f64,
    stations: Vec<StationRow>,
}

#[derive(Debug, Serialize)]
struct StationRow {
    station: u8,
    mach: f64,
    #[serde(rename = "pressure_Pa")]
    pressure_pa: f64,
    #[serde(rename = "temperature_K")]
    temperature_k: f64,
    density_kg_m3: f64,
    velocity_m_s: f64,
    area_m2: f64,
    mass_flow_kg_s: f64,
}

/// Runs `ahv engine`.
pub fn run(args: &EngineArgs) -> anyhow::Result<()> {
    let d = vehicle::load(args.vehicle.as_deref())?;
    let g = Geometry::new(&d)?;
    let engine = Engine::new(&g, &d);
    let beam = Beam::new(&d, 1)?;
    let air = us76(args.altitude)?;
    let turn = beam.section_rotation(0.0, &[args.eta]);
    let eval = |alpha_deg: f64, fer: f64| -> Result<EngineResult<f64>, ahv::Error> {
        engine.evaluate(
            args.mach,
            air.pressure,
            air.temperature,
            alpha_deg.to_radians(),
            fer,
            turn,
        )
    };
    if let Some(path) = &args.plot {
        use ahv_report::chart::{LineChart, Series};
        let series = [0.2, 0.4, 0.6, 0.8, 1.0]
            .iter()
            .map(|&f| Series {
                marker: None,
                name: format!("δT = {f}"),
                // A condition the engine cannot run (choking, unstart) is left out of the line.
                points: (0..=20)
                    .filter_map(|k| {
                        let a = 0.5 * k as f64;
                        eval(a, f).ok().map(|r| (a, r.ct))
                    })
                    .collect(),
            })
            .collect();
        let chart = LineChart {
            title: format!(
                "Thrust coefficient at Mach {} and {:.0} km",
                args.mach,
                args.altitude / 1000.0
            ),
            x_label: "angle of attack α (deg)".into(),
            y_label: "thrust coefficient C_T".into(),
            series,
        };
        write_atomic(path, chart.to_svg().as_bytes())?;
    }
    let r = eval(args.alpha, args.fer)?;
    let out = Output {
        mach: args.mach,
        altitude_m: args.altitude,
        alpha_deg: args.alpha,
        fer: args.fer,
        eta: args.eta,
        status: r.status,
        thrust_n: r.thrust,
        ct: r.ct,
        cm: r.cm,
        mass_flow_kg_s: r.mass_flow,
        fuel_flow_kg_s: r.fuel_flow,
        specific_impulse_s: r.specific_impulse,
        stations: r
            .stations
            .iter()
            .map(|s| StationRow {
                station: s.station,
                mach: s.mach,
                pressure_pa: s.pressure,
                temperature_k: s.temperature,
                density_kg_m3: s.density,
                velocity_m_s: s.velocity,
                area_m2: s.area,
                mass_flow_kg_s: s.mass_flow,
            })
            .collect(),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{:>7} {:>8} {:>11} {:>9} {:>10} {:>9} {:>9} {:>10}",
        "station", "M", "p (Pa)", "T (K)", "ρ (kg/m³)", "V (m/s)", "A (m²)", "ṁ (kg/s)"
    );
    for s in &out.stations {
        println!(
            "{:>7} {:>8.4} {:>11.4e} {:>9.2} {:>10.4e} {:>9.2} {:>9.4} {:>10.3}",
            s.station,
            s.mach,
            s.pressure_pa,
            s.temperature_k,
            s.density_kg_m3,
            s.velocity_m_s,
            s.area_m2,
            s.mass_flow_kg_s
        );
    }
    println!(
        "thrust {:.4e} N, CT {:.5}, Cm {:.5}, Isp {:.0} s, status {}",
        out.thrust_n,
        out.ct,
        out.cm,
        out.specific_impulse_s,
        serde_json::to_value(out.status)?.as_str().unwrap_or("?")
    );
    Ok(())
}
