//! `ahv fmu`: the vehicle as an FMI 2.0 co-simulation unit (docs/fmu.md).

use std::path::{Path, PathBuf};

use ahv_fmu::Export;
use clap::Args;

use crate::args::finite;
use crate::commands::aero::OnOff;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// The FMU library's file name as cargo builds it.
const LIBRARY: &str = "libahv_fmu.so";
/// Largest library accepted (the release build is a few MB).
const MAX_LIBRARY_BYTES: u64 = 512 << 20;

/// Flags of `ahv fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// Write the FMU here (an .fmu archive)
    #[arg(long, value_name = "FILE.fmu")]
    out: PathBuf,
    /// Start value of the trim Mach number (an FMU parameter)
    #[arg(long, default_value = "8", value_parser = finite)]
    mach: f64,
    /// Start value of the trim altitude in metres, 0–86000 (an FMU parameter)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Start value of the structural temperature in K (an FMU parameter)
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    structure_temperature: f64,
    /// Start value of the integrator step in seconds (an FMU parameter; as `ahv simulate --dt`)
    #[arg(long, value_name = "S", default_value = "0.01", value_parser = finite)]
    step: f64,
    /// Number of bending modes (1–4), fixed in the unit
    #[arg(long, default_value = "1")]
    modes: usize,
    /// Skin friction, fixed in the unit
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    /// The compiled FMU library (default: libahv_fmu.so next to the ahv executable, where
    /// `cargo build` puts it)
    #[arg(long, value_name = "FILE.so")]
    library: Option<PathBuf>,
    #[command(flatten)]
    vehicle: VehicleArgs,
}

fn library(args: &FmuArgs) -> anyhow::Result<(PathBuf, Vec<u8>)> {
    let path = match &args.library {
        Some(p) => p.clone(),
        None => std::env::current_exe()
            .ok()
            .and_then(|e| e.parent().map(|d| d.join(LIBRARY)))
            .unwrap_or_else(|| PathBuf::from(LIBRARY)),
    };
    if !path.exists() {
        return Err(anyhow::anyhow!(
            "the FMU library '{}' is not there: build it with `cargo build --release -p \
             ahv-fmu` (it lands next to ahv) or pass --library",
            path.display()
        ));
    }
    let bytes = crate::input::read(&path, "FMU library", MAX_LIBRARY_BYTES)?;
    Ok((path, bytes))
}

/// Runs `ahv fmu`.
pub fn run(args: &FmuArgs) -> anyhow::Result<()> {
    if !(1..=4).contains(&args.modes) {
        return Err(anyhow::anyhow!("--modes {} must be in 1..=4", args.modes));
    }
    let d = args.vehicle.load()?;
    let (path, binary) = library(args)?;
    let export = Export::new(
        &d,
        args.modes,
        args.viscous == OnOff::On,
        args.mach,
        args.altitude,
        args.structure_temperature,
        args.step,
    );
    let name = args
        .vehicle
        .name()
        .unwrap_or_else(|| "the embedded default vehicle".to_string());
    let fmu = ahv_fmu::package(&d, &name, &export, &binary).map_err(|e| match e {
        ahv_fmu::PackageError::Library(m) => {
            anyhow::anyhow!("the FMU library '{}': {m}", path.display())
        }
        e => anyhow::Error::new(e),
    })?;
    write_atomic(&args.out, &fmu)?;
    eprintln!(
        "wrote {} ({} bytes, GUID {}, library {})",
        args.out.display(),
        fmu.len(),
        export.guid,
        Path::new(&path).display()
    );
    Ok(())
}
