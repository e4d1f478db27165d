//! `ahv linearize`, `ahv pole-zero`, `ahv sensitivity`: the state space at a trim, its
//! poles, zeros and participation factors (paper §5, Figs. 15–16, Tables 4–5).

use std::fmt::Write as _;
use std::path::PathBuf;

use ahv::io::state_space;
use ahv::study::Physics;
use ahv::study::linear::{LinearRequest, LinearResult, PoleZeroRequest, Swept};
use ahv::study::open_loop::OpenLoopRequest;
use ahv::vehicle::Options;
use clap::{Args, ValueEnum};

use crate::args::{Sweep, finite, sweep};
use crate::commands::aero::OnOff;
use crate::commands::flight::ModelArgs;
use crate::commands::vehicle::VehicleArgs;
use crate::output::write_atomic;

/// The flight condition and model of a linear analysis.
#[derive(Debug, Clone, Args)]
pub struct PointArgs {
    /// Number of bending modes
    #[arg(long, default_value = "1")]
    pub(crate) modes: usize,
    /// Structural temperature in K
    #[arg(long, value_name = "K", default_value = "310.15", value_parser = finite)]
    pub(crate) structure_temperature: f64,
    /// Skin friction (the wall at the structural temperature)
    #[arg(long, value_enum, default_value = "on")]
    pub(crate) viscous: OnOff,
    /// Scale the modal frequencies so that the first is this many Hz (Table 5: 2)
    #[arg(long, value_name = "HZ", value_parser = finite, allow_negative_numbers = true)]
    pub(crate) first_mode_hz: Option<f64>,
    /// The engine's operating limits (dynamic pressure, mass flow): "off" analyses trims
    /// outside the scramjet envelope too (the paper's Fig. 15 reaches q = 181 kPa at 22 km)
    #[arg(long, value_enum, default_value = "on")]
    pub(crate) engine_limits: OnOff,
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    #[command(flatten)]
    pub(crate) model: ModelArgs,
}

/// Output formats of `ahv linearize`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable matrices, poles, zeros and participation
    Text,
    /// JSON (A, B, C, D, states, inputs, outputs, poles, zeros, participation)
    Json,
    /// A MATLAB script building a named ss(A,B,C,D)
    M,
    /// A Python snippet for python-control
    Py,
}

/// Flags of `ahv linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// Mach number
    #[arg(long, value_parser = finite)]
    mach: f64,
    /// Geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    #[command(flatten)]
    point: PointArgs,
    /// Output format
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Write to this file instead of stdout
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Also write the open-loop study to this folder: margins, transfer functions, limits
    /// of feedback (open_loop.json), Bode diagrams and step and doublet responses (SVG)
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
    /// Print JSON (the same as --format json)
    #[arg(long)]
    json: bool,
}

impl PointArgs {
    /// The physics these flags choose for vehicle `d`.
    pub(crate) fn physics(&self, d: &ahv::description::Description) -> anyhow::Result<Physics> {
        let mut p = self.model.physics(
            d,
            Options::default()
                .with_modes(self.modes)
                .with_structure_temperature(self.structure_temperature)
                .with_viscous(self.viscous == OnOff::On),
        )?;
        if let Some(hz) = self.first_mode_hz.filter(|&hz| hz <= 0.0) {
            return Err(anyhow::anyhow!("--first-mode-hz {hz} must be > 0"));
        }
        p.first_mode_hz = self.first_mode_hz;
        p.engine_limits = self.engine_limits == OnOff::On;
        Ok(p)
    }
}

/// Builds the model, trims it at (`mach`, `altitude`) and analyses the trim.
fn analysis_at(p: &PointArgs, mach: f64, altitude: f64) -> anyhow::Result<LinearResult> {
    let d = p.vehicle.load()?;
    Ok(LinearRequest {
        mach,
        altitude,
        physics: p.physics(&d)?,
    }
    .run(&d)?)
}

fn fmt_complex(re: f64, im: f64) -> String {
    if im.abs() < 1e-12 * re.abs().max(1.0) {
        format!("{re:.5e}")
    } else {
        format!(
            "{re:.5e} {} {:.5e}i",
            if im < 0.0 { "−" } else { "+" },
            im.abs()
        )
    }
}

/// The participation table (Tables 4–5): one column per mode (conjugates merged).
fn participation_table(j: &LinearResult) -> String {
    let cols: Vec<usize> = (0..j.poles.len())
        .filter(|&k| j.poles[k].im >= 0.0)
        .collect();
    let mut s = format!("{:<16}", "state");
    for &k in &cols {
        let p = &j.poles[k];
        let _ = write!(
            s,
            " {:>14}",
            format!("{} {:.3}", short(p.kind), p.frequency_rad_s)
        );
    }
    s.push('\n');
    for (i, name) in j.states.iter().enumerate() {
        let _ = write!(s, "{name:<16}");
        for &k in &cols {
            let _ = write!(s, " {:>14.4}", j.participation[k][i]);
        }
        s.push('\n');
    }
    s
}

fn short(kind: &str) -> &str {
    match kind {
        "short period" => "SP",
        "phugoid" => "Ph",
        "altitude" => "Alt",
        "aeroelastic" => "AE",
        _ => "?",
    }
}

fn text(j: &LinearResult) -> String {
    let mut s = format!(
        "Mach {} at {} m: trim α = {:.4}°, δe = {:.4}°, δT = {:.4}, η = {:?}\n\npoles:\n",
        j.mach,
        j.altitude,
        j.trim.alpha.to_degrees(),
        j.trim.elevator.to_degrees(),
        j.trim.fer,
        j.trim.eta
    );
    for p in &j.poles {
        let _ = writeln!(
            s,
            "  {:<28} ω = {:>10.4e} rad/s  ζ = {:>8.4}  {}",
            fmt_complex(p.re, p.im),
            p.frequency_rad_s,
            p.damping,
            p.kind
        );
    }
    for (name, z) in [
        ("δe → γ", &j.zeros.elevator_to_gamma),
        ("δT → V", &j.zeros.fer_to_speed),
    ] {
        let _ = writeln!(s, "\nzeros {name}:");
        for z in z {
            let _ = writeln!(
                s,
                "  {}{}",
                fmt_complex(z.re, z.im),
                if z.right_half_plane {
                    "  (right half plane)"
                } else {
                    ""
                }
            );
        }
    }
    let _ = writeln!(
        s,
        "\nparticipation (mode sensitivity, each column sums to 1):\n{}",
        participation_table(j)
    );
    let _ = writeln!(
        s,
        "A and B: exact (dual numbers); central differences agree to {:.1e} (relative)",
        j.derivative_check_max_rel
    );
    s
}

/// Runs `ahv linearize`.
pub fn run(args: &LinearizeArgs) -> anyhow::Result<()> {
    let j = match &args.figures {
        None => analysis_at(&args.point, args.mach, args.altitude)?,
        Some(dir) => {
            let d = args.point.vehicle.load()?;
            let o = OpenLoopRequest {
                mach: args.mach,
                altitude: args.altitude,
                physics: args.point.physics(&d)?,
                ..OpenLoopRequest::default()
            }
            .run(&d)?;
            crate::output::output_dir(dir)?;
            let json = serde_json::to_string_pretty(&o)? + "\n";
            write_atomic(&dir.join("open_loop.json"), json.as_bytes())?;
            for (name, svg) in ahv_report::figures::open_loop(&o) {
                write_atomic(&dir.join(name), svg.as_bytes())?;
            }
            o.linear
        }
    };
    let format = if args.json { Format::Json } else { args.format };
    let out = match format {
        Format::Text => text(&j),
        Format::Json => serde_json::to_string_pretty(&j)? + "\n",
        Format::M => state_space::matlab(&j.named(&j.condition())),
        Format::Py => state_space::python(&j.named(&j.condition())),
    };
    match &args.out {
        Some(path) => write_atomic(path, out.as_bytes())?,
        None => print!("{out}"),
    }
    Ok(())
}

/// Flags of `ahv sensitivity`.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// Mach number
    #[arg(long, default_value = "8", value_parser = finite)]
    pub(crate) mach: f64,
    /// Geometric altitude in metres (0–86000)
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    pub(crate) altitude: f64,
    #[command(flatten)]
    pub(crate) point: PointArgs,
    /// Geometric sensitivities instead: the exact derivatives of CL, CD, Cm, CA, CN and L/D
    /// with respect to every vehicle parameter, per unit of the parameter as the vehicle
    /// file writes it (m, deg, kg, fraction)
    #[arg(long)]
    pub(crate) geometry: bool,
    /// With --geometry: what to differentiate
    #[arg(
        long,
        value_enum,
        default_value = "coefficients",
        requires = "geometry"
    )]
    pub(crate) of: crate::commands::geometric::Of,
    /// With --geometry --of coefficients: angle of attack in degrees (default: the trim's)
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true, requires = "geometry")]
    pub(crate) alpha: Option<f64>,
    /// With --geometry --of coefficients: elevator deflection in degrees (default: the trim's)
    #[arg(long, value_name = "DEG", value_parser = finite, allow_negative_numbers = true, requires = "geometry")]
    pub(crate) elevator: Option<f64>,
    /// With --geometry --of coefficients: fuel equivalence ratio δT for C_T (default: the
    /// trim's when α and δe are the trim's, else no C_T)
    #[arg(long, value_name = "FER", value_parser = finite, requires = "geometry")]
    pub(crate) fer: Option<f64>,
    /// With --geometry: the parameters, comma-separated keys such as body.L,wing.C_W (default: all)
    #[arg(
        long,
        value_name = "KEYS",
        value_delimiter = ',',
        requires = "geometry"
    )]
    pub(crate) parameters: Vec<String>,
    /// With --geometry --of design: the largest relative change of any one parameter
    /// (1e-6 to 0.2; default 0.02)
    #[arg(long, value_name = "STEP", value_parser = finite, requires = "geometry", allow_negative_numbers = true)]
    pub(crate) step: Option<f64>,
    /// With --geometry --of design: the least ratio of the δe → γ right-half-plane zero to the
    /// unstable short-period pole (from 1 to the vehicle's own; default 2.5)
    #[arg(long, value_name = "RATIO", value_parser = finite, requires = "geometry", allow_negative_numbers = true)]
    pub(crate) min_ratio: Option<f64>,
    /// With --geometry: print CSV
    #[arg(long, conflicts_with = "json", requires = "geometry")]
    pub(crate) csv: bool,
    /// Print JSON: `states, modes[{re, im, frequency_rad_s, damping, kind, participation}]`;
    /// with --geometry, the sensitivities (docs/sensitivity.md)
    #[arg(long)]
    pub(crate) json: bool,
}

/// Runs `ahv sensitivity`: the participation table alone (Tables 4–5), or with `--geometry`
/// the geometric sensitivities.
pub fn run_sensitivity(args: &SensitivityArgs) -> anyhow::Result<()> {
    if args.geometry {
        return crate::commands::geometric::run(args);
    }
    let j = analysis_at(&args.point, args.mach, args.altitude)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&j.sensitivity())?);
    } else {
        print!("{}", participation_table(&j));
    }
    Ok(())
}

/// Flags of `ahv pole-zero`.
#[derive(Debug, Args)]
pub struct PoleZeroArgs {
    /// What to sweep and its range START:STOP:STEP (altitude in metres)
    #[arg(long, num_args = 2, value_names = ["altitude|mach", "RANGE"], required = true)]
    sweep: Vec<String>,
    /// Mach number when sweeping altitude
    #[arg(long, default_value = "8", value_parser = finite)]
    mach: f64,
    /// Altitude in metres when sweeping Mach
    #[arg(long, value_name = "M", default_value = "25000", value_parser = finite, allow_negative_numbers = true)]
    altitude: f64,
    #[command(flatten)]
    point: PointArgs,
    /// Output folder: pole_zero.csv and pole_zero.svg
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Print the rows as JSON
    #[arg(long)]
    json: bool,
}

/// Runs `ahv pole-zero`.
pub fn run_pole_zero(args: &PoleZeroArgs) -> anyhow::Result<()> {
    let what = match args.sweep[0].to_ascii_lowercase().as_str() {
        "altitude" => Swept::Altitude,
        "mach" => Swept::Mach,
        _ => {
            return Err(anyhow::anyhow!(
                "--sweep takes 'altitude' or 'mach', not '{}'",
                args.sweep[0]
            ));
        }
    };
    let range: Sweep =
        sweep(&args.sweep[1]).map_err(|e| anyhow::anyhow!("--sweep {}: {e}", args.sweep[0]))?;
    let d = args.point.vehicle.load()?;
    let pz = PoleZeroRequest {
        swept: what,
        values: range.values(),
        mach: args.mach,
        altitude: args.altitude,
        physics: args.point.physics(&d)?,
    }
    .run(&d)?;
    crate::output::output_dir(&args.out)?;
    write_atomic(&args.out.join("pole_zero.csv"), pz.to_csv().as_bytes())?;
    let svg = ahv_report::figures::pole_zero(&pz);
    write_atomic(&args.out.join("pole_zero.svg"), svg.as_bytes())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&pz)?);
    } else {
        for s in &pz.skipped {
            println!("skipped {s}");
        }
        for p in &pz.points {
            let sp: Vec<String> = p
                .poles
                .iter()
                .filter(|m| m.kind == "short period")
                .map(|m| fmt_complex(m.re, m.im))
                .collect();
            let z: Vec<String> = p
                .zeros
                .elevator_to_gamma
                .iter()
                .filter(|z| z.re.abs() < 50.0)
                .map(|z| fmt_complex(z.re, z.im))
                .collect();
            println!(
                "Mach {} at {} m: short period {}; δe→γ zeros {}",
                p.mach,
                p.altitude,
                sp.join(", "),
                z.join(", ")
            );
        }
        println!("→ {}", args.out.display());
    }
    Ok(())
}
