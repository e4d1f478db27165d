//! `ahv response`: the thrust-coefficient response to a structural disturbance at several
//! Mach numbers and structural temperatures, rigid states frozen (the paper's Fig. 7).

use std::path::PathBuf;

use ahv::study::aeroelastic::ResponseRequest;
use clap::Args;

use crate::args::finite;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// Flags of `ahv response`.
#[derive(Debug, Args)]
pub struct ResponseArgs {
    /// Mach numbers, comma-separated
    #[arg(long, value_delimiter = ',', default_value = "6,7", value_parser = finite)]
    mach: Vec<f64>,
    /// Structural temperatures in K, comma-separated (cold and hot)
    #[arg(long, value_delimiter = ',', default_value = "310.15,800", value_parser = finite)]
    temperature: Vec<f64>,
    /// Geometric altitude in metres
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite)]
    altitude: f64,
    /// Angle of attack in degrees
    #[arg(long, value_name = "DEG", default_value = "3", value_parser = finite, allow_negative_numbers = true)]
    alpha: f64,
    /// Fuel equivalence ratio δT (0.2: below the combustor's thermal choking at Mach 6)
    #[arg(long, default_value = "0.2", value_parser = finite)]
    fer: f64,
    /// Number of bending modes
    #[arg(long, default_value = "3")]
    modes: usize,
    /// Initial displacement of the first mode η₁ (mass-normalised: 20 tilts the default's nose
    /// by about 1°)
    #[arg(long, default_value = "20", value_parser = finite, allow_negative_numbers = true)]
    eta0: f64,
    /// Duration in seconds
    #[arg(long, value_name = "S", default_value = "3", value_parser = finite)]
    duration: f64,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Output SVG chart of C_T against time
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

/// Runs `ahv response`.
pub fn run(args: &ResponseArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let request = ResponseRequest {
        machs: args.mach.clone(),
        temperatures: args.temperature.clone(),
        altitude: args.altitude,
        alpha: args.alpha.to_radians(),
        fer: args.fer,
        modes: args.modes,
        eta0: args.eta0,
        duration: args.duration,
    };
    let cases = request.run(&d)?;
    if let Some(path) = &args.plot {
        let svg = ahv_report::figures::thrust_response(&cases, &request);
        write_atomic(path, svg.as_bytes())?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&cases)?);
    } else {
        for c in &cases {
            let (lo, hi) =
                c.ct.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                        (a.min(v), b.max(v))
                    });
            let last = c.ct.last().copied().unwrap_or(0.0);
            println!(
                "Mach {:>5}, {:>7.2} K: C_T {:.5} … {:.5}, final {:.5}",
                c.mach, c.temperature, lo, hi, last
            );
        }
    }
    Ok(())
}
