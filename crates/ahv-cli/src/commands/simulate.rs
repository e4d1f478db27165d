//! `ahv simulate`: time response of the coupled vehicle.

use std::path::PathBuf;

use ahv::model::Gravity;
use ahv::study::simulate::SimulationRequest;
use ahv::vehicle::Options;
use clap::{Args, ValueEnum};

use crate::args::finite;
use crate::commands::aero::OnOff;
use crate::commands::flight::ModelArgs;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// Integrators by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Integrator {
    /// Classical fixed-step RK4
    Rk4,
    /// Adaptive Dormand–Prince 5(4)
    Dopri5,
}

/// Flags of `ahv simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Initial Mach number
    #[arg(long, value_parser = finite)]
    mach: f64,
    /// Initial geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    /// Initial angle of attack in degrees (level flight: θ = α); --from-trim replaces it
    #[arg(long, value_name = "DEG", default_value = "4", value_parser = finite, allow_negative_numbers = true)]
    alpha: f64,
    /// Start from the trimmed level cruise at this Mach and altitude (α, δe, δT, η); the
    /// doublet and η₀ are added to it
    #[arg(long)]
    from_trim: bool,
    /// Elevator deflection in degrees (trailing edge down positive)
    #[arg(long, value_name = "DEG", default_value = "0", value_parser = finite, allow_negative_numbers = true)]
    elevator: f64,
    /// Fuel equivalence ratio δT
    #[arg(long, default_value = "0.3", value_parser = finite)]
    fer: f64,
    /// Duration in seconds
    #[arg(long, value_name = "S", default_value = "5", value_parser = finite)]
    duration: f64,
    /// Output (and RK4) step in seconds
    #[arg(long, value_name = "S", default_value = "0.01", value_parser = finite)]
    dt: f64,
    /// Integrator
    #[arg(long, value_enum, default_value = "rk4")]
    integrator: Integrator,
    /// Elevator doublet AMPLITUDE_DEG:WIDTH_S starting at t = 1 s (+A for WIDTH, then −A)
    #[arg(long, value_name = "DEG:S", value_parser = doublet, allow_hyphen_values = true)]
    elevator_doublet: Option<(f64, f64)>,
    /// Initial displacement of the first bending mode η₁
    #[arg(long, default_value = "0", value_parser = finite, allow_negative_numbers = true)]
    eta0: f64,
    /// Number of bending modes (1–4)
    #[arg(long, default_value = "1")]
    modes: usize,
    /// Structural temperature in K (stiffness by eq. 30; the wall for skin friction)
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    structure_temperature: f64,
    /// Skin friction
    #[arg(long, value_enum, default_value = "on")]
    viscous: OnOff,
    /// Freeze the rigid-body states: the bending response alone at this flight condition
    /// (the paper's Fig. 7)
    #[arg(long)]
    structure_only: bool,
    /// Let the static bending tilt the panels (the quasi-static incidence of the deflected
    /// body; not in the paper's equations)
    #[arg(long)]
    deflection_incidence: bool,
    /// Inverse-square gravity with the round-earth centripetal term (flat earth otherwise)
    #[arg(long)]
    round_earth: bool,
    #[command(flatten)]
    vehicle: VehicleArgs,
    #[command(flatten)]
    model: ModelArgs,
    /// Write the trajectory as CSV
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Plot V, α, h, η₁ and C_T against time (SVG)
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Print the trajectory as JSON
    #[arg(long)]
    json: bool,
}

fn doublet(s: &str) -> Result<(f64, f64), String> {
    let (a, w) = s
        .split_once(':')
        .ok_or_else(|| format!("'{s}' is not AMPLITUDE_DEG:WIDTH_S"))?;
    let (a, w) = (
        finite(a.trim_end_matches("deg"))?,
        finite(w.trim_end_matches('s'))?,
    );
    if w <= 0.0 {
        return Err(format!("doublet width {w} s must be > 0"));
    }
    Ok((a, w))
}

/// Runs `ahv simulate`.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let d = args.vehicle.load()?;
    let options = Options::default()
        .with_modes(args.modes)
        .with_structure_temperature(args.structure_temperature)
        .with_viscous(args.viscous == OnOff::On)
        .with_deflection_incidence(args.deflection_incidence)
        .with_gravity(if args.round_earth {
            Gravity::RoundEarth
        } else {
            Gravity::FlatEarth
        });
    let sim = SimulationRequest {
        mach: args.mach,
        altitude: args.altitude,
        alpha: args.alpha.to_radians(),
        from_trim: args.from_trim,
        elevator: args.elevator.to_radians(),
        fer: args.fer,
        duration: args.duration,
        dt: args.dt,
        adaptive: args.integrator == Integrator::Dopri5,
        doublet: args.elevator_doublet.map(|(a, w)| (a.to_radians(), w)),
        eta0: args.eta0,
        structure_only: args.structure_only,
        physics: args.model.physics(&d, options)?,
    }
    .run(&d)?;
    if let Some(path) = &args.out {
        write_atomic(path, sim.to_csv().as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let svg = ahv_report::figures::response(&sim, args.mach, args.altitude);
        write_atomic(path, svg.as_bytes())?;
    }
    let rows = &sim.samples;
    if args.json {
        println!("{}", serde_json::to_string_pretty(rows)?);
    } else if args.out.is_none() {
        println!(
            "{:>7} {:>10} {:>9} {:>9} {:>11} {:>10} {:>9}",
            "t (s)", "V (m/s)", "α (°)", "Q (°/s)", "h (m)", "η₁", "C_T"
        );
        let every = (rows.len() / 20).max(1);
        for r in rows.iter().step_by(every) {
            println!(
                "{:>7.3} {:>10.3} {:>9.4} {:>9.4} {:>11.2} {:>10.5} {:>9.5}",
                r.time_s,
                r.speed,
                r.alpha.to_degrees(),
                r.q.to_degrees(),
                r.altitude_m,
                r.eta[0],
                r.ct
            );
        }
    }
    Ok(())
}
