//! `ahv fit`: polynomial fits of a coefficient database (paper §4, eq. 39), and loading the
//! fitted model (or the paper's own polynomials) for `--model`.

use std::path::{Path, PathBuf};

use ahv::fit::{FitSettings, FitVehicle, FittedModel, PaperNormalisation};
use ahv::io::database as io;
use ahv::io::fit::FitFile;
use ahv::structure::Beam;
use ahv::study::database::FitRequest;
use anyhow::Context;
use clap::{Args, ValueEnum};

use crate::commands::database::beside;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// Flags of `ahv fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Database CSV written by `ahv database` (its FILE.json sidecar is read if present)
    #[arg(long, value_name = "FILE.csv")]
    database: PathBuf,
    /// Held-out rows to judge the fits; FILE.holdout.csv beside the database by default
    #[arg(long, value_name = "FILE.csv")]
    holdout: Option<PathBuf>,
    /// Output JSON: coefficients, formulas and errors
    #[arg(long, value_name = "FILE.json")]
    out: PathBuf,
    /// Highest total degree of a monomial
    #[arg(long, default_value = "4", value_parser = clap::value_parser!(u8).range(1..=6))]
    max_degree: u8,
    /// Most terms per polynomial
    #[arg(long, default_value = "50", value_parser = clap::value_parser!(u16).range(1..=400))]
    max_terms: u16,
    /// Cross-validation folds
    #[arg(long, default_value = "5", value_parser = clap::value_parser!(u16).range(2..=50))]
    folds: u16,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Print the result as JSON
    #[arg(long)]
    json: bool,
}

fn read(path: &Path, what: &str) -> anyhow::Result<Vec<u8>> {
    crate::input::read(path, what, ahv::io::limits::DATABASE_FILE)
}

/// Runs `ahv fit`.
pub fn run(args: &FitArgs) -> anyhow::Result<()> {
    let name = args.database.display().to_string();
    let rows = io::read_csv(&name, &read(&args.database, "database")?)?;
    let holdout_path = args
        .holdout
        .clone()
        .unwrap_or_else(|| beside(&args.database, ".holdout.csv"));
    let holdout = if args.holdout.is_some() || holdout_path.exists() {
        let held = holdout_path.display().to_string();
        io::read_csv(&held, &read(&holdout_path, "held-out rows")?)?
    } else {
        io::Samples {
            inputs: vec![],
            outputs: vec![],
        }
    };
    let d = args.vehicle.load()?;
    let sidecar_path = beside(&args.database, ".json");
    let sidecar = if sidecar_path.exists() {
        let text = String::from_utf8_lossy(&read(&sidecar_path, "sidecar")?).into_owned();
        Some(io::Sidecar::parse(
            &sidecar_path.display().to_string(),
            &text,
        )?)
    } else {
        None
    };
    let request = FitRequest {
        settings: FitSettings::new(
            args.max_degree,
            args.max_terms as usize,
            args.folds as usize,
            1,
        ),
        database: name,
        altitude: sidecar.as_ref().map_or(25_000.0, |s| s.altitude_m),
        structure_temperature: sidecar
            .as_ref()
            .map_or(310.15, |s| s.options.structure_temperature),
        vehicle_sha256: sidecar.map(|s| s.vehicle_sha256),
    };
    let start = std::time::Instant::now();
    let file = request.run(&d, &rows, &holdout)?;
    let fit_seconds = start.elapsed().as_secs_f64();
    let text = serde_json::to_string_pretty(&file)? + "\n";
    write_atomic(&args.out, text.as_bytes())?;
    if args.json {
        print!("{text}");
    } else {
        println!("inputs of the formulas, normalised: x = (x_SI − offset)/scale (angles in rad):");
        for v in &file.variables {
            println!(
                "  {:<3} = ({} − {:.6})/{:.6}  [{}]",
                v.symbol, v.name, v.offset, v.scale, v.unit
            );
        }
        println!(
            "{:<4} {:>5} {:>6} {:>9} {:>9} {:>11} {:>9}",
            "", "terms", "rows", "RE fit %", "RE cv %", "RE held %", "paper %"
        );
        for q in &file.quality {
            println!(
                "{:<4} {:>5} {:>6} {:>9.3} {:>9.3} {:>11} {:>9.2}",
                q.coefficient,
                q.terms,
                q.rows,
                q.re_fit_percent,
                q.re_cv_percent,
                q.re_holdout_percent
                    .map_or_else(|| "-".into(), |r| format!("{r:.3}")),
                q.paper_re_percent
            );
        }
        for q in &file.quality {
            println!("{}", q.formula);
        }
        println!("→ {} ({fit_seconds:.2} s)", args.out.display());
    }
    Ok(())
}

/// The paper's normalisation choices on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PaperChoice {
    /// (A) Ma/12, other inputs min–max to [0, 1]
    A,
    /// (B) every input over its Table 3 maximum
    B,
    /// every input min–max to [0, 1]
    Minmax,
}

/// Loads `--model`: "paper" (the published polynomials under `paper`'s normalisation, flying
/// with vehicle `d`'s constants) or a fit file.
pub fn load_model(
    spec: &str,
    paper: PaperChoice,
    d: &ahv::description::Description,
) -> anyhow::Result<FittedModel> {
    if spec == "paper" {
        let n = match paper {
            PaperChoice::A => PaperNormalisation::MachOver12,
            PaperChoice::B => PaperNormalisation::OverMaximum,
            PaperChoice::Minmax => PaperNormalisation::MinMax,
        };
        let omega = Beam::new(d, 1)?.frequencies(310.15)?[0];
        return Ok(FittedModel::paper_calibrated(
            n,
            FitVehicle::from_description(d, omega),
        )?);
    }
    let text = crate::input::read_text(Path::new(spec), "model file", ahv::io::limits::MODEL_FILE)?;
    Ok(FitFile::parse(spec, &text)
        .with_context(|| format!("model file '{spec}'"))?
        .model)
}
