//! `ahv trim`: steady level cruise at a Mach number and altitude.

use ahv::study::trim::TrimRequest;
use ahv::vehicle::Options;
use clap::Args;

use crate::args::finite;
use crate::commands::aero::OnOff;
use crate::commands::flight::ModelArgs;
use crate::commands::vehicle::VehicleArgs;

/// Flags of `ahv trim`.
#[derive(Debug, Args)]
pub struct TrimArgs {
    /// Mach number
    #[arg(long, value_parser = finite)]
    mach: f64,
    /// Geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Number of bending modes in static equilibrium
    #[arg(long, default_value = "1")]
    modes: usize,
    /// Structural temperature in K
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    structure_temperature: f64,
    /// Skin friction (the wall at the structural temperature)
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    #[command(flatten)]
    vehicle: VehicleArgs,
    #[command(flatten)]
    model: ModelArgs,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

/// Runs `ahv trim`.
pub fn run(args: &TrimArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let options = Options::default()
        .with_modes(args.modes)
        .with_structure_temperature(args.structure_temperature)
        .with_viscous(args.viscous == OnOff::On);
    let r = TrimRequest {
        mach: args.mach,
        altitude: args.altitude,
        physics: args.model.physics(&d, options)?,
    }
    .run(&d)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        let t = &r.trim;
        println!(
            "Mach {} at {} m: α = {:.4}°, δe = {:.4}°, δT = {:.4}, η = {:?}, L/D = {:.3} (scaled residual {:.1e}, {} iterations)",
            t.mach,
            t.altitude,
            t.alpha.to_degrees(),
            t.elevator.to_degrees(),
            t.fer,
            t.eta,
            r.lift_to_drag,
            t.residual,
            t.iterations
        );
    }
    Ok(())
}
