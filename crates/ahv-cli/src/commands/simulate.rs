//! `ahv simulate`: time response of the coupled vehicle.

use std::path::PathBuf;

use ahv::atmosphere::us76;
use ahv::dynamics::{Method, simulate};
use ahv::model::{FrozenRigid, Gravity, Model};
use ahv::vehicle::Options;
use clap::{Args, ValueEnum};
use serde::Serialize;

use crate::args::finite;
use crate::commands::aero::OnOff;
use crate::commands::flight::{Flight, ModelArgs};
use crate::commands::vehicle;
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
    /// Vehicle file (TOML); the embedded default vehicle when omitted
    #[arg(long, value_name = "FILE")]
    vehicle: Option<PathBuf>,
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

/// One output row; JSON field names are part of the stable interface.
#[derive(Debug, Serialize)]
struct Row {
    time_s: f64,
    #[serde(rename = "V_m_s")]
    v_m_s: f64,
    alpha_deg: f64,
    #[serde(rename = "Q_deg_s")]
    q_deg_s: f64,
    theta_deg: f64,
    altitude_m: f64,
    eta: Vec<f64>,
    eta_dot: Vec<f64>,
    elevator_deg: f64,
    #[serde(rename = "CT")]
    ct: f64,
}

/// Runs `ahv simulate`.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let d = vehicle::load(args.vehicle.as_deref())?;
    let options = Options {
        modes: args.modes,
        structure_temperature: args.structure_temperature,
        viscous: args.viscous == OnOff::On,
        deflection_incidence: args.deflection_incidence,
        gravity: if args.round_earth {
            Gravity::RoundEarth
        } else {
            Gravity::FlatEarth
        },
    };
    let v = Flight::new(&args.model, &d, options)?;
    let air = us76(args.altitude)?;
    let a = args.alpha.to_radians();
    let mut x0 = vec![0.0; v.states()];
    x0[0] = args.mach * air.speed_of_sound;
    x0[1] = a;
    x0[3] = a;
    x0[4] = args.altitude;
    x0[5] = args.eta0;
    let (mut de0, mut fer) = (args.elevator.to_radians(), args.fer);
    if args.from_trim {
        let settings = v.trim_settings(&d);
        let t = ahv::trim::trim(&v, args.mach, args.altitude, &v.omega(), &settings)?;
        x0.clone_from(&t.state);
        x0[5] += args.eta0;
        de0 = t.elevator;
        fer = t.fer;
    }
    let doublet = args.elevator_doublet;
    let elevator = move |t: f64| match doublet {
        Some((amp, w)) if (1.0..1.0 + w).contains(&t) => de0 + amp.to_radians(),
        Some((amp, w)) if (1.0 + w..1.0 + 2.0 * w).contains(&t) => de0 - amp.to_radians(),
        _ => de0,
    };
    let method = match args.integrator {
        Integrator::Rk4 => Method::Rk4 { step: args.dt },
        Integrator::Dopri5 => Method::DormandPrince {
            rtol: 1e-8,
            atol: 1e-8,
        },
    };
    let controls = |t: f64| [elevator(t), fer];
    let traj = if args.structure_only {
        simulate(
            &FrozenRigid(&v),
            &x0,
            controls,
            args.duration,
            args.dt,
            method,
        )?
    } else {
        simulate(&v, &x0, controls, args.duration, args.dt, method)?
    };
    let n = args.modes;
    let rows = traj
        .time
        .iter()
        .zip(&traj.states)
        .map(|(&t, x)| {
            let ct = v.ct(x, &[elevator(t), fer])?;
            Ok(Row {
                time_s: t,
                v_m_s: x[0],
                alpha_deg: x[1].to_degrees(),
                q_deg_s: x[2].to_degrees(),
                theta_deg: x[3].to_degrees(),
                altitude_m: x[4],
                eta: x[5..5 + n].to_vec(),
                eta_dot: x[5 + n..5 + 2 * n].to_vec(),
                elevator_deg: elevator(t).to_degrees(),
                ct,
            })
        })
        .collect::<Result<Vec<Row>, ahv::Error>>()?;
    if let Some(path) = &args.out {
        let mut text =
            String::from("time_s,V_m_s,alpha_deg,Q_deg_s,theta_deg,altitude_m,elevator_deg,CT");
        for i in 1..=n {
            text += &format!(",eta{i}");
        }
        for i in 1..=n {
            text += &format!(",eta_dot{i}");
        }
        text.push('\n');
        for r in &rows {
            let mut line = [
                r.time_s,
                r.v_m_s,
                r.alpha_deg,
                r.q_deg_s,
                r.theta_deg,
                r.altitude_m,
                r.elevator_deg,
                r.ct,
            ]
            .map(|v| v.to_string())
            .join(",");
            for v in r.eta.iter().chain(&r.eta_dot) {
                line += &format!(",{v}");
            }
            text += &line;
            text.push('\n');
        }
        write_atomic(path, text.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        use ahv_report::chart::{LineChart, Series};
        let norm = |f: fn(&Row) -> f64| -> Vec<(f64, f64)> {
            let first = f(&rows[0]);
            let scale = rows
                .iter()
                .map(|r| (f(r) - first).abs())
                .fold(0.0, f64::max)
                .max(1e-12);
            rows.iter()
                .map(|r| (r.time_s, (f(r) - first) / scale))
                .collect()
        };
        let chart = LineChart {
            title: format!(
                "Response from Mach {} at {:.0} km (change, scaled to ±1)",
                args.mach,
                args.altitude / 1000.0
            ),
            x_label: "time (s)".into(),
            y_label: "normalised change".into(),
            series: vec![
                Series {
                    marker: None,
                    name: "V".into(),
                    points: norm(|r| r.v_m_s),
                },
                Series {
                    marker: None,
                    name: "α".into(),
                    points: norm(|r| r.alpha_deg),
                },
                Series {
                    marker: None,
                    name: "h".into(),
                    points: norm(|r| r.altitude_m),
                },
                Series {
                    marker: None,
                    name: "η₁".into(),
                    points: norm(|r| r.eta[0]),
                },
                Series {
                    marker: None,
                    name: "C_T".into(),
                    points: norm(|r| r.ct),
                },
            ],
        };
        write_atomic(path, chart.to_svg().as_bytes())?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else if args.out.is_none() {
        println!(
            "{:>7} {:>10} {:>9} {:>9} {:>11} {:>10} {:>9}",
            "t (s)", "V (m/s)", "α (°)", "Q (°/s)", "h (m)", "η₁", "C_T"
        );
        let every = (rows.len() / 20).max(1);
        for r in rows.iter().step_by(every) {
            println!(
                "{:>7.3} {:>10.3} {:>9.4} {:>9.4} {:>11.2} {:>10.5} {:>9.5}",
                r.time_s, r.v_m_s, r.alpha_deg, r.q_deg_s, r.altitude_m, r.eta[0], r.ct
            );
        }
    }
    Ok(())
}
