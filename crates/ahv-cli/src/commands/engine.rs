//! `ahv engine`: the scramjet's stations, thrust and status at one condition, and the
//! paper's Fig. 6 (CT against α and FER).

use std::path::PathBuf;

use ahv::study::engine::EngineRequest;
use clap::Args;

use crate::args::finite;
use crate::commands::vehicle::VehicleArgs;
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
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Write CT against α (0–10°) for FER 0.2–1 at this Mach and altitude (the paper's Fig. 6)
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

/// Runs `ahv engine`.
pub fn run(args: &EngineArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let request = EngineRequest {
        mach: args.mach,
        altitude: args.altitude,
        alpha: args.alpha.to_radians(),
        fer: args.fer,
        eta: args.eta,
    };
    let svg = match &args.plot {
        Some(_) => Some(ahv_report::figures::thrust(
            &request.thrust_map(&d)?,
            args.mach,
            args.altitude,
        )),
        None => None,
    };
    let out = request.run(&d)?;
    if let (Some(path), Some(svg)) = (&args.plot, svg) {
        write_atomic(path, svg.as_bytes())?;
    }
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
            s.pressure,
            s.temperature,
            s.density,
            s.velocity,
            s.area,
            s.mass_flow
        );
    }
    println!(
        "thrust {:.4e} N, CT {:.5}, Cm {:.5}, Isp {:.0} s, status {}",
        out.thrust,
        out.ct,
        out.cm,
        out.specific_impulse_s,
        serde_json::to_value(out.status)?.as_str().unwrap_or("?")
    );
    Ok(())
}
