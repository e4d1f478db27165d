//! `ahv validate`: the surface-pressure laws against exact inviscid theory — the place of
//! the paper's CFD comparison (Fig. 9): wedges against the exact oblique shock, cones
//! against Taylor–Maccoll, each at Mach 6–12.

use clap::Args;

/// Flags of `ahv validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print JSON: `[{body, method, mach, angle_deg, cp, exact_cp, error_percent}]`
    #[arg(long)]
    json: bool,
}

/// Runs `ahv validate`.
pub fn run(args: &ValidateArgs) -> anyhow::Result<()> {
    let rows = ahv::study::validation::pressure_laws()?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        println!(
            "{:<6} {:<24} {:>5} {:>7} {:>10} {:>10} {:>8}",
            "body", "method", "Mach", "angle°", "Cp", "exact Cp", "error %"
        );
        for r in &rows {
            println!(
                "{:<6} {:<24} {:>5} {:>7} {:>10.5} {:>10.5} {:>8.2}",
                r.body,
                r.method,
                r.mach,
                r.angle.to_degrees(),
                r.cp,
                r.exact_cp,
                r.error_percent
            );
        }
    }
    Ok(())
}
