//! `ahv divergence`: the flexible poles against Mach at one altitude, and the Mach number
//! where the structure first diverges (a pole crosses into the right half-plane).

use ahv::study::aeroelastic::DivergenceRequest;
use ahv::vehicle::Options;
use clap::Args;

use crate::args::{Sweep, finite, sweep};
use crate::commands::aero::OnOff;
use crate::commands::vehicle::VehicleArgs;

/// Flags of `ahv divergence`.
#[derive(Debug, Args)]
pub struct DivergenceArgs {
    /// Mach sweep START:STOP:STEP (or one Mach number)
    #[arg(long, default_value = "5:12:0.5", value_parser = sweep, allow_hyphen_values = true)]
    mach: Sweep,
    /// Geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Angle of attack in degrees (level flight, rigid states frozen)
    #[arg(long, value_name = "DEG", default_value = "3", value_parser = finite, allow_negative_numbers = true)]
    alpha: f64,
    /// Elevator deflection in degrees
    #[arg(long, value_name = "DEG", default_value = "0", value_parser = finite, allow_negative_numbers = true)]
    elevator: f64,
    /// Fuel equivalence ratio δT (0.2: below the combustor's thermal choking at Mach 6)
    #[arg(long, default_value = "0.2", value_parser = finite)]
    fer: f64,
    /// Number of bending modes
    #[arg(long, default_value = "3")]
    modes: usize,
    /// Structural temperature in K
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    structure_temperature: f64,
    /// Skin friction
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    /// Let the static bending tilt the panels (the quasi-static incidence of the deflected
    /// body; not in the paper's equations)
    #[arg(long)]
    deflection_incidence: bool,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Print JSON
    #[arg(long)]
    json: bool,
}

/// Runs `ahv divergence`.
pub fn run(args: &DivergenceArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let out = DivergenceRequest {
        machs: args.mach.values(),
        altitude: args.altitude,
        alpha: args.alpha.to_radians(),
        elevator: args.elevator.to_radians(),
        fer: args.fer,
        options: Options::default()
            .with_modes(args.modes)
            .with_structure_temperature(args.structure_temperature)
            .with_viscous(args.viscous == OnOff::On)
            .with_deflection_incidence(args.deflection_incidence),
    }
    .run(&d)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{:>6} {:>16}   flexible poles (1/s)",
        "Mach", "max Re (1/s)"
    );
    for r in &out.rows {
        match (&r.max_real_part_1_s, &r.error) {
            (Some(m), _) => {
                let poles: Vec<String> = r
                    .poles
                    .iter()
                    .map(|p| format!("{:.3}{:+.3}i", p[0], p[1]))
                    .collect();
                println!("{:>6.2} {:>16.5}   {}", r.mach, m, poles.join("  "));
            }
            (None, Some(e)) => println!("{:>6.2} {:>16}   ({e})", r.mach, "—"),
            (None, None) => {}
        }
    }
    match out.divergence_mach {
        Some(m) => println!("first divergent Mach in the sweep: {m}"),
        None => println!("no divergence in the sweep"),
    }
    Ok(())
}
