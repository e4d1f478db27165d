//! `ahv report`: the paper's whole study for one vehicle, as one self-contained HTML page
//! with the data behind every figure.
//!
//! The stages are the library's [`Plan`], run in this process; every figure carries the
//! `ahv` command line that regenerates it. The report is built in a temporary folder beside
//! DIR and renamed over it only once complete, so a failed run never leaves a half-written
//! report nor clobbers an earlier one.

use std::path::PathBuf;

use ahv_report::report::Plan;
use anyhow::Context;
use clap::Args;

use crate::commands::vehicle::{self, VehicleArgs};

/// Flags of `ahv report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Output folder: index.html and data/
    #[arg(long, value_name = "DIR", default_value = "report")]
    out: PathBuf,
    /// Coarser sweeps for a fast look (the tests use it); the same stages and figures
    #[arg(long)]
    quick: bool,
    /// Print a JSON summary (stages, seconds, status) instead of text, and no progress bar
    #[arg(long)]
    json: bool,
}

/// Runs `ahv report`.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    let (d, text) = vehicle::load_with_text(args.vehicle.vehicle.as_deref())?;
    let plan = if args.quick {
        Plan::quick()
    } else {
        Plan::full()
    };
    let name = args.vehicle.name();
    let bars = crate::progress::Bars::new(args.json);
    // Refuse a destination that is not an earlier report before the analyses run.
    ahv_report::report::check_destination(&args.out)?;
    let report = plan.run(&d, name.as_deref(), &text, &bars)?;
    report
        .write(&args.out)
        .with_context(|| format!("cannot write the report to '{}'", args.out.display()))?;
    let total: f64 = report.stages.iter().map(|o| o.seconds).sum();
    let failed = report.stages.iter().filter(|o| !o.ok).count();
    if args.json {
        let v = serde_json::json!({
            // Lossy: JSON holds text, and a path need not be UTF-8.
            "out": args.out.to_string_lossy(), "index": args.out.join("index.html").to_string_lossy(),
            "seconds": total, "failed_stages": failed, "stages": report.stages,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        for o in report.stages.iter().filter(|o| o.over_budget) {
            eprintln!(
                "warning: stage '{}' took {:.1} s, over its {:.0} s budget",
                o.title,
                o.seconds,
                ahv_report::report::STAGE_BUDGET_S
            );
        }
        for o in report.stages.iter().filter(|o| !o.ok) {
            eprintln!(
                "warning: stage '{}' failed: {}",
                o.title,
                o.error.as_deref().unwrap_or("")
            );
        }
        println!(
            "{} → {} ({} stages, {} failed, {total:.1} s)",
            args.out.join("index.html").display(),
            args.out.join("data").display(),
            report.stages.len(),
            failed
        );
    }
    Ok(())
}
