//! `ahv database`: the coupled vehicle's coefficients over a tensor grid (the paper's
//! Table 3 by default) and at random held-out points, as CSV, Arrow IPC and a JSON sidecar.

use std::path::{Path, PathBuf};

use ahv::io::database::{self as io, GridFile};
use ahv::study::database::{DatabaseRequest, GridChoice};
use ahv::vehicle::Options;
use anyhow::Context;
use clap::Args;
use serde::Serialize;

use crate::args::finite;
use crate::commands::aero::OnOff;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_set;

/// Flags of `ahv database`.
#[derive(Debug, Args)]
pub struct DatabaseArgs {
    /// The grid: "table3" (α −5…10° by 5°, Ma 6…12 by 2, δe −10…15° by 5°, δT 0.3…0.9 by
    /// 0.3, η −0.2…0.4 by 0.2, η̇ −2…4 by 2), "trim" (around the trim at --trim-mach and
    /// --altitude: α ±3°, Mach ±1, δe ±4°, δT ±0.12, η ± max(2, |η|), η̇ ±1, --levels values
    /// per axis) or a TOML file with arrays alpha_deg, mach, elevator_deg, fer, eta,
    /// eta_dot_per_s
    #[arg(long, value_name = "table3|trim|FILE", default_value = "table3")]
    grid: String,
    /// Mach number of the trim a "trim" grid is centred on
    #[arg(long, default_value = "8", value_parser = finite)]
    trim_mach: f64,
    /// Values per axis of a "trim" grid (2–9; η̇ always 2)
    #[arg(long, default_value = "5", value_parser = clap::value_parser!(u16).range(2..=9))]
    levels: u16,
    /// Geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Output CSV; FILE.arrow (Arrow IPC), FILE.json (sidecar) and FILE.holdout.csv are
    /// written beside it
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// Random held-out points drawn inside the grid's box (0 for none)
    #[arg(long, value_name = "N", default_value = "1000")]
    holdout: usize,
    /// Seed of the held-out points (ChaCha8)
    #[arg(long, default_value = "1")]
    seed: u64,
    /// Skin friction with the wall at the structural temperature
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    /// Structural temperature in K (stiffness and wall temperature)
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    structure_temperature: f64,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Print the summary as JSON (and no progress bar)
    #[arg(long)]
    json: bool,
}

/// `path` with `suffix` in place of its extension (`db.csv` → `db.arrow`).
pub fn beside(path: &Path, suffix: &str) -> PathBuf {
    let stem = path.file_stem().map_or_else(
        || "database".to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    path.with_file_name(format!("{stem}{suffix}"))
}

fn load_grid(spec: &str) -> anyhow::Result<GridChoice> {
    if spec == "table3" {
        return Ok(GridChoice::Table3);
    }
    let text = crate::input::read_text(
        std::path::Path::new(spec),
        "grid file",
        ahv::io::limits::SETTINGS_FILE,
    )?;
    Ok(GridChoice::Given(
        GridFile::parse(spec, &text).with_context(|| format!("grid file '{spec}'"))?,
    ))
}

#[derive(Debug, Serialize)]
struct Summary {
    out: PathBuf,
    arrow: PathBuf,
    sidecar: PathBuf,
    holdout: Option<PathBuf>,
    rows: usize,
    holdout_rows: usize,
    status_counts: Vec<(String, usize)>,
    seconds: f64,
}

/// Runs `ahv database`.
pub fn run(args: &DatabaseArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let grid = if args.grid == "trim" {
        GridChoice::AroundTrim {
            mach: args.trim_mach,
            levels: args.levels.into(),
        }
    } else {
        load_grid(&args.grid)?
    };
    let request = DatabaseRequest {
        grid,
        altitude: args.altitude,
        holdout: args.holdout,
        seed: args.seed,
        options: Options::default()
            .with_modes(1)
            .with_structure_temperature(args.structure_temperature)
            .with_viscous(args.viscous == OnOff::On),
    };
    let start = std::time::Instant::now();
    let db = request.run(&d, &crate::progress::Bars::new(args.json))?;
    let seconds = start.elapsed().as_secs_f64();
    let name = args.vehicle.name().unwrap_or_else(|| "default".into());
    let sidecar = db.sidecar(&name);
    let sidecar_text = serde_json::to_string_pretty(&sidecar)? + "\n";
    let arrow_path = beside(&args.out, ".arrow");
    let sidecar_path = beside(&args.out, ".json");
    let holdout_path = beside(&args.out, ".holdout.csv");
    // Everything is computed before the first file is written.
    let csv = io::to_csv(&db.rows);
    let arrow = io::to_arrow(&db.rows, &sidecar_text)?;
    let held = (!db.holdout.is_empty()).then(|| io::to_csv(&db.holdout));
    // The database is its four files: all of them or none.
    let mut files: Vec<(&Path, &[u8])> = vec![
        (&args.out, &csv),
        (&arrow_path, &arrow),
        (&sidecar_path, sidecar_text.as_bytes()),
    ];
    if let Some(h) = &held {
        files.push((&holdout_path, h));
    }
    write_set(&files)?;
    let summary = Summary {
        out: args.out.clone(),
        arrow: arrow_path,
        sidecar: sidecar_path,
        holdout: held.map(|_| holdout_path),
        rows: db.rows.len(),
        holdout_rows: db.holdout.len(),
        status_counts: sidecar.status_counts,
        seconds,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!(
            "{} rows → {} (+ {}, {}), {} held-out rows, {:.2} s; engine status: {}",
            summary.rows,
            summary.out.display(),
            summary.arrow.display(),
            summary.sidecar.display(),
            summary.holdout_rows,
            seconds,
            summary
                .status_counts
                .iter()
                .map(|(s, n)| format!("{s} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}
