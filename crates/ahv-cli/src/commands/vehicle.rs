//! `ahv vehicle`: the embedded default vehicle and checks of vehicle files.

use std::path::{Path, PathBuf};

use ahv::description::{DEFAULT_TOML, Description};
use anyhow::Context;
use clap::{Args, Subcommand};

/// `ahv vehicle` subcommands.
#[derive(Debug, Subcommand)]
pub enum VehicleCommand {
    /// Print the embedded default vehicle (the paper's X-43C-like wave-rider) as TOML
    Default,
    /// Validate a vehicle file: every key known, every value in range and consistent
    Check(CheckArgs),
}

/// Flags of `ahv vehicle check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The vehicle file (TOML)
    file: PathBuf,
    /// Print the result as JSON
    #[arg(long)]
    json: bool,
}

/// `--vehicle FILE`, shared by every command that runs on a vehicle.
#[derive(Debug, Clone, Args)]
pub struct VehicleArgs {
    /// Vehicle file (TOML); the embedded default vehicle when omitted
    #[arg(long, value_name = "FILE")]
    pub vehicle: Option<PathBuf>,
}

impl VehicleArgs {
    /// The vehicle these flags name.
    pub fn load(&self) -> anyhow::Result<Description> {
        load(self.vehicle.as_deref())
    }

    /// The file as given, for provenance; `None` for the embedded default.
    pub fn name(&self) -> Option<String> {
        self.vehicle.as_ref().map(|p| p.display().to_string())
    }
}

/// Loads the vehicle from `path`, or the embedded default.
pub fn load(path: Option<&Path>) -> anyhow::Result<Description> {
    Ok(load_with_text(path)?.0)
}

/// Loads the vehicle from `path`, or the embedded default, with the file's text (for
/// hashing it into a result's provenance).
pub fn load_with_text(path: Option<&Path>) -> anyhow::Result<(Description, String)> {
    match path {
        None => Ok((Description::default_vehicle(), DEFAULT_TOML.to_string())),
        Some(p) => {
            let text = crate::input::read_text(p, "vehicle file", ahv::io::limits::VEHICLE_FILE)?;
            let d = Description::from_toml(&text).with_context(|| format!("'{}'", p.display()))?;
            Ok((d, text))
        }
    }
}

/// Runs an `ahv vehicle` subcommand.
pub fn run(cmd: &VehicleCommand) -> anyhow::Result<()> {
    match cmd {
        VehicleCommand::Default => print!("{DEFAULT_TOML}"),
        VehicleCommand::Check(args) => {
            let d = load(Some(&args.file))?;
            ahv::study::geometry::check(&d)
                .with_context(|| format!("'{}'", args.file.display()))?;
            if args.json {
                let v = serde_json::json!({
                    // Lossy: JSON holds text, and a path need not be UTF-8.
                    "file": args.file.to_string_lossy(), "valid": true, "body_length_m": d.body.l,
                });
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!("{}: valid", args.file.display());
            }
        }
    }
    Ok(())
}
