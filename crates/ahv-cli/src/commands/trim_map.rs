//! `ahv trim-map` and `ahv envelope`: level-cruise trims over Mach and altitude (the paper's
//! Figs. 10–14), in parallel, rows in a fixed order.

use std::path::PathBuf;

use ahv::study::{Physics, trim::TrimMap, trim::TrimMapRequest};
use ahv::vehicle::Options;
use ahv_report::figures;
use clap::Args;

use crate::args::{Sweep, finite, sweep};
use crate::commands::aero::OnOff;
use crate::commands::vehicle::VehicleArgs;

/// Flags of `ahv trim-map` and `ahv envelope`.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// Mach sweep START:STOP:STEP
    #[arg(long, default_value = "6:12:0.5", value_parser = sweep, allow_hyphen_values = true)]
    mach: Sweep,
    /// Altitude sweep in metres START:STOP:STEP
    #[arg(long, value_name = "M", default_value = "22000:34000:3000", value_parser = sweep, allow_hyphen_values = true)]
    altitude: Sweep,
    /// Skin friction (the wall at the structural temperature)
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    /// Structural temperature in K
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    structure_temperature: f64,
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Output folder (trim_map.csv and the figures)
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

fn map(args: &MapArgs) -> anyhow::Result<TrimMap> {
    let d = args.vehicle.load()?;
    let physics = Physics::full(
        Options::default()
            .with_viscous(args.viscous == OnOff::On)
            .with_structure_temperature(args.structure_temperature),
    );
    Ok(TrimMapRequest {
        machs: args.mach.values(),
        altitudes: args.altitude.values(),
        physics,
    }
    .run(&d)?)
}

/// Runs `ahv trim-map`: CSV and the five trim figures (Figs. 10–14).
pub fn run_map(args: &MapArgs) -> anyhow::Result<()> {
    let map = map(args)?;
    let mut files = vec![("trim_map.csv", map.to_csv())];
    files.extend(figures::trim_maps(&map));
    files.push(("fig10_envelope.svg", figures::envelope(&map)));
    write(args, &files)?;
    println!(
        "{} of {} conditions trim; trim_map.csv and 5 figures (Figs. 10–14) in {}",
        map.trimmed(),
        map.cells.len(),
        args.out.display()
    );
    Ok(())
}

/// Runs `ahv envelope`: the (Mach, altitude) cells where the engine runs within its limits
/// and the vehicle trims (the paper's Fig. 10), as CSV and a chart of its altitude bounds.
pub fn run_envelope(args: &MapArgs) -> anyhow::Result<()> {
    let map = map(args)?;
    write(
        args,
        &[
            ("trim_map.csv", map.to_csv()),
            ("fig10_envelope.svg", figures::envelope(&map)),
        ],
    )?;
    println!(
        "{} of {} conditions inside the envelope; trim_map.csv and fig10_envelope.svg in {}",
        map.trimmed(),
        map.cells.len(),
        args.out.display()
    );
    Ok(())
}

fn write(args: &MapArgs, files: &[(&str, String)]) -> anyhow::Result<()> {
    crate::output::output_dir(&args.out)?;
    let paths: Vec<std::path::PathBuf> = files.iter().map(|(n, _)| args.out.join(n)).collect();
    let set: Vec<(&std::path::Path, &[u8])> = paths
        .iter()
        .zip(files)
        .map(|(p, (_, text))| (p.as_path(), text.as_bytes()))
        .collect();
    crate::output::write_set(&set)?;
    Ok(())
}
