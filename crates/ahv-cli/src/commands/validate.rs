//! `ahv validate`: the surface-pressure laws against exact inviscid theory — the place of
//! the paper's CFD comparison (Fig. 9): wedges against the exact oblique shock, cones
//! against Taylor–Maccoll, each at Mach 6–12; and the whole vehicle's C_L, C_D against α
//! with its laws beside the exact methods (shock-expansion theory) on the same mesh.

use std::path::PathBuf;

use ahv::study::degrees;
use ahv::study::validation::VehicleLawsRequest;
use clap::Args;

use crate::args::{Sweep, finite, sweep};
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// Flags of `ahv validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Mach number of the vehicle comparison (above 1)
    #[arg(long, default_value = "8", value_parser = finite)]
    mach: f64,
    /// Angles of attack of the vehicle comparison in degrees (±30), or a sweep START:STOP:STEP
    #[arg(long, value_name = "DEG", default_value = "-2:10:1", value_parser = sweep, allow_hyphen_values = true)]
    alpha: Sweep,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Draw the vehicle comparison (the paper's Fig. 9: C_L and C_D against α) to this SVG
    #[arg(long, value_name = "FIG9.svg")]
    plot: Option<PathBuf>,
    /// Print JSON: `{pressure_laws: [{body, method, mach, angle_deg, cp, exact_cp,
    /// error_percent}], vehicle: [{mach, alpha_deg, CL, CD, Cm, CL_exact, CD_exact, Cm_exact}]}`
    #[arg(long)]
    json: bool,
}

/// Runs `ahv validate`.
pub fn run(args: &ValidateArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let laws = ahv::study::validation::pressure_laws()?;
    let request = VehicleLawsRequest {
        mach: args.mach,
        alphas: args.alpha.values().iter().map(|a| a.to_radians()).collect(),
    };
    let vehicle = request.run(&d)?;
    if let Some(path) = &args.plot {
        write_atomic(path, ahv_report::figures::vehicle_laws(&vehicle).as_bytes())?;
    }
    if args.json {
        let out = serde_json::json!({ "pressure_laws": laws, "vehicle": vehicle });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{:<6} {:<24} {:>5} {:>7} {:>10} {:>10} {:>8}",
        "body", "method", "Mach", "angle°", "Cp", "exact Cp", "error %"
    );
    for r in &laws {
        println!(
            "{:<6} {:<24} {:>5} {:>7} {:>10.5} {:>10.5} {:>8.2}",
            r.body,
            r.method,
            r.mach,
            degrees(r.angle),
            r.cp,
            r.exact_cp,
            r.error_percent
        );
    }
    println!();
    println!(
        "vehicle at Mach {}, δe = 0, inviscid: its laws against the exact methods (tangent wedge, Prandtl–Meyer)",
        args.mach
    );
    println!(
        "{:>6} {:>9} {:>9} {:>8} {:>9} {:>9} {:>8} {:>9} {:>9}",
        "α (°)", "CL", "CL exact", "error %", "CD", "CD exact", "error %", "Cm", "Cm exact"
    );
    for r in &vehicle {
        println!(
            "{:>6} {:>9.5} {:>9.5} {:>8.2} {:>9.5} {:>9.5} {:>8.2} {:>9.5} {:>9.5}",
            degrees(r.alpha),
            r.cl,
            r.cl_exact,
            100.0 * (r.cl / r.cl_exact - 1.0),
            r.cd,
            r.cd_exact,
            100.0 * (r.cd / r.cd_exact - 1.0),
            r.cm,
            r.cm_exact
        );
    }
    Ok(())
}
