//! `ahv sensitivity --geometry`: the exact derivatives of the aerodynamic coefficients with
//! respect to every vehicle parameter, at a condition or at the trim.

use std::fmt::Write as _;

use ahv::study::sensitivity::{GeometricSensitivity, GeometricSensitivityRequest};
use ahv::study::trim::TrimRequest;
use clap::ValueEnum;

use crate::commands::aero::OnOff;
use crate::commands::linearize::SensitivityArgs;

/// What `--geometry` differentiates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Of {
    /// CL, CD, Cm, CA, CN and L/D at the condition
    Coefficients,
}

/// Runs `ahv sensitivity --geometry`.
pub fn run(args: &SensitivityArgs) -> anyhow::Result<()> {
    let d = args.point.vehicle.load()?;
    let (alpha, elevator) = match (args.alpha, args.elevator) {
        (Some(a), Some(e)) => (a.to_radians(), e.to_radians()),
        (a, e) => {
            let t = TrimRequest {
                mach: args.mach,
                altitude: args.altitude,
                physics: args.point.physics(&d)?,
            }
            .run(&d)?
            .trim;
            (
                a.map_or(t.alpha, f64::to_radians),
                e.map_or(t.elevator, f64::to_radians),
            )
        }
    };
    let s = GeometricSensitivityRequest {
        mach: args.mach,
        altitude: args.altitude,
        alpha,
        elevator,
        viscous: args.point.viscous == OnOff::On,
        wall_temperature: args.point.structure_temperature,
        keys: args.parameters.clone(),
    }
    .run(&d)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else if args.csv {
        print!("{}", to_csv(&s));
    } else {
        print!("{}", table(&s));
    }
    Ok(())
}

fn cell(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v:.6e}"))
}

/// One row per parameter: key, unit, value, the derivatives, and why not where they do not
/// exist.
pub fn to_csv(s: &GeometricSensitivity) -> String {
    let mut out = String::from("key,unit,value,dCL,dCD,dCm,dCA,dCN,dLD,not_differentiable\n");
    for r in &s.parameters {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},\"{}\"",
            r.key,
            r.unit,
            r.value,
            cell(r.cl),
            cell(r.cd),
            cell(r.cm),
            cell(r.ca),
            cell(r.cn),
            cell(r.lift_to_drag),
            r.not_differentiable
                .as_deref()
                .unwrap_or("")
                .replace('"', "'")
        );
    }
    out
}

fn table(s: &GeometricSensitivity) -> String {
    let mut out = format!(
        "Mach {} at {} m, α = {:.4}°, δe = {:.4}°{}: CL = {:.6}, CD = {:.6}, Cm = {:.6}, L/D = {:.4}\n\
         derivatives per unit of each parameter as the vehicle file writes it\n",
        s.mach,
        s.altitude_m,
        s.alpha.to_degrees(),
        s.elevator.to_degrees(),
        if s.viscous { ", viscous" } else { ", inviscid" },
        s.cl,
        s.cd,
        s.cm,
        s.lift_to_drag
    );
    let _ = writeln!(
        out,
        "{:<30} {:>5} {:>11} {:>13} {:>13} {:>13} {:>13}",
        "parameter", "unit", "value", "dCL", "dCD", "dCm", "d(L/D)"
    );
    for r in &s.parameters {
        let _ = write!(out, "{:<30} {:>5} {:>11.5}", r.key, r.unit, r.value);
        match &r.not_differentiable {
            Some(why) => {
                let _ = writeln!(out, "  {why}");
            }
            None => {
                for v in [r.cl, r.cd, r.cm, r.lift_to_drag] {
                    let _ = write!(out, " {:>13}", cell(v));
                }
                out.push('\n');
            }
        }
    }
    out
}
