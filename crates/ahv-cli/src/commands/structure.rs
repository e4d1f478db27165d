//! `ahv structure`: the free–free beam modes of the fuselage at a structural temperature.

use std::path::PathBuf;

use ahv::study::structure::ModesRequest;
use clap::Args;

use crate::args::finite;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// Flags of `ahv structure`.
#[derive(Debug, Args)]
pub struct StructureArgs {
    /// Structural temperature in K (E(T) of paper eq. 30 is evaluated in °C)
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite, allow_negative_numbers = true)]
    temperature: f64,
    /// Number of bending modes (1–20)
    #[arg(long, default_value = "4")]
    modes: usize,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Write the mode shapes (the paper's Fig. 4) as an SVG chart
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

/// Runs `ahv structure`.
pub fn run(args: &StructureArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let out = ModesRequest {
        temperature: args.temperature,
        modes: args.modes,
    }
    .run(&d)?;
    if let Some(path) = &args.plot {
        write_atomic(path, ahv_report::figures::modes(&out).as_bytes())?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "T = {:.2} K, E = {:.4e} Pa, l = {:.3} m, m̃ = {:.1} kg/m, ζ = {}",
        out.temperature, out.youngs_modulus, out.length_m, out.mass_per_length_kg_m, out.damping
    );
    println!(
        "{:>4} {:>12} {:>10} {:>12} {:>10}",
        "mode", "λ", "β", "ω (rad/s)", "f (Hz)"
    );
    for m in &out.modes {
        println!(
            "{:>4} {:>12.6} {:>10} {:>12.4} {:>10.4}",
            m.mode,
            m.lambda,
            m.beta.map_or("–".into(), |b| format!("{b:.6}")),
            m.omega_rad_s,
            m.frequency_hz
        );
    }
    Ok(())
}
