//! `ahv validate`: the surface-pressure laws against exact inviscid theory — the place of
//! the paper's CFD comparison (Fig. 9): wedges against the exact oblique shock, cones
//! against Taylor–Maccoll, each at Mach 6–12.

use ahv::aero::pressure::{DahlemBuckK, dahlem_buck, tangent_cone, tangent_cone_edwards};
use ahv::gas::{Gas, ShockBranch};
use clap::Args;
use serde::Serialize;

/// Flags of `ahv validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Print JSON: `[{body, method, mach, angle_deg, cp, exact_cp, error_percent}]`
    #[arg(long)]
    json: bool,
}

/// One comparison.
#[derive(Debug, Serialize)]
pub struct Comparison {
    body: &'static str,
    method: &'static str,
    mach: f64,
    angle_deg: f64,
    cp: f64,
    exact_cp: f64,
    error_percent: f64,
}

fn comparisons() -> anyhow::Result<Vec<Comparison>> {
    let g = Gas::AIR;
    let mut out = vec![];
    for mach in [6.0, 8.0, 10.0, 12.0] {
        let q = 0.5 * g.gamma() * mach * mach;
        for deg in [5.0f64, 10.0, 15.0] {
            let d = deg.to_radians();
            let s = g.oblique_shock(mach, d, ShockBranch::Weak)?;
            let exact = (s.pressure_ratio - 1.0) / q;
            let cp = dahlem_buck(d, mach, DahlemBuckK::Newtonian);
            out.push(Comparison {
                body: "wedge",
                method: "Dahlem–Buck (S/HABP)",
                mach,
                angle_deg: deg,
                cp,
                exact_cp: exact,
                error_percent: 100.0 * (cp / exact - 1.0),
            });
        }
        for deg in [5.0f64, 10.0, 15.0] {
            let d = deg.to_radians();
            let exact = g.cone(mach, d)?.pressure_coefficient;
            let laws: [(&'static str, f64); 2] = [
                ("Edwards tangent cone", tangent_cone_edwards(d, mach)),
                ("Linnell–Bailey (eq. 8)", tangent_cone(d, mach)),
            ];
            for (method, cp) in laws {
                out.push(Comparison {
                    body: "cone",
                    method,
                    mach,
                    angle_deg: deg,
                    cp,
                    exact_cp: exact,
                    error_percent: 100.0 * (cp / exact - 1.0),
                });
            }
        }
    }
    Ok(out)
}

/// Runs `ahv validate`.
pub fn run(args: &ValidateArgs) -> anyhow::Result<()> {
    let rows = comparisons()?;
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
                r.body, r.method, r.mach, r.angle_deg, r.cp, r.exact_cp, r.error_percent
            );
        }
    }
    Ok(())
}
