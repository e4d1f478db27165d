//! `ahv sensitivity --geometry`: the exact derivatives of the aerodynamic coefficients with
//! respect to every vehicle parameter, at a condition or at the trim.

use std::fmt::Write as _;

use ahv::study::sensitivity::design::{DesignStep, DesignStepRequest};
use ahv::study::sensitivity::poles::{PoleSensitivity, PoleSensitivityRequest};
use ahv::study::sensitivity::trim::{TrimSensitivity, TrimSensitivityRequest};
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
    /// The trim's α, δe, δT, η and L/D (implicit-function theorem at the trim)
    Trim,
    /// The design-point poles and δe → γ zeros, the trim following
    Poles,
    /// One gradient step of the free shape parameters raising trimmed L/D with the
    /// RHP-zero-to-unstable-pole ratio held at --min-ratio (--parameters: the free ones)
    Design,
}

/// Runs `ahv sensitivity --geometry`.
pub fn run(args: &SensitivityArgs) -> anyhow::Result<()> {
    let d = args.point.vehicle.load()?;
    if args.point.model.model.is_some() || args.point.first_mode_hz.is_some() {
        return Err(anyhow::anyhow!(
            "--geometry differentiates the full physics of the vehicle file: --model and \
             --first-mode-hz do not apply"
        ));
    }
    if args.of != Of::Design && (args.step.is_some() || args.min_ratio.is_some()) {
        return Err(anyhow::anyhow!(
            "--step and --min-ratio are the design step's: give --of design"
        ));
    }
    if args.of != Of::Coefficients {
        if args.alpha.is_some() || args.elevator.is_some() || args.fer.is_some() {
            return Err(anyhow::anyhow!(
                "--of trim, poles and design differentiate at the trim itself: --alpha, \
                 --elevator and --fer do not apply"
            ));
        }
        let request = TrimSensitivityRequest {
            mach: args.mach,
            altitude: args.altitude,
            modes: args.point.modes,
            viscous: args.point.viscous == OnOff::On,
            structure_temperature: args.point.structure_temperature,
            engine_limits: args.point.engine_limits == OnOff::On,
            keys: args.parameters.clone(),
        };
        if args.of == Of::Design {
            if args.csv {
                return Err(anyhow::anyhow!(
                    "--of design prints a table or --json, not --csv"
                ));
            }
            let s = DesignStepRequest {
                sensitivity: PoleSensitivityRequest { trim: request },
                step: args.step.unwrap_or(0.02),
                min_ratio: args.min_ratio.unwrap_or(2.5),
            }
            .run(&d)?;
            if args.json {
                println!("{}", serde_json::to_string_pretty(&s)?);
            } else {
                print!("{}", design_table(&s));
            }
            return Ok(());
        }
        if args.of == Of::Poles {
            let s = PoleSensitivityRequest { trim: request }.run(&d)?;
            if args.json {
                println!("{}", serde_json::to_string_pretty(&s)?);
            } else if args.csv {
                print!("{}", ahv::study::sensitivity::poles::to_csv(&s));
            } else {
                print!("{}", pole_table(&s));
            }
            return Ok(());
        }
        let s = request.run(&d)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&s)?);
        } else if args.csv {
            print!("{}", ahv::study::sensitivity::trim::to_csv(&s));
        } else {
            print!("{}", trim_table(&s));
        }
        return Ok(());
    }
    let (alpha, elevator, fer) = match (args.alpha, args.elevator) {
        (Some(a), Some(e)) => (a.to_radians(), e.to_radians(), args.fer),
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
                Some(args.fer.unwrap_or(t.fer)),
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
        fer,
        keys: args.parameters.clone(),
    }
    .run(&d)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
    } else if args.csv {
        print!("{}", ahv::study::sensitivity::to_csv(&s));
    } else {
        print!("{}", table(&s));
    }
    Ok(())
}

fn cell(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v:.6e}"))
}

fn table(s: &GeometricSensitivity) -> String {
    let thrust = match (s.fer, s.ct) {
        (Some(fer), Some(ct)) => format!(", CT = {ct:.6} at δT = {fer:.4}"),
        _ => String::new(),
    };
    let mut out = format!(
        "Mach {} at {} m, α = {:.4}°, δe = {:.4}°{}: CL = {:.6}, CD = {:.6}, Cm = {:.6}, L/D = {:.4}{thrust}\n\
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
    let _ = write!(
        out,
        "{:<30} {:>5} {:>11} {:>13} {:>13} {:>13} {:>13}",
        "parameter", "unit", "value", "dCL", "dCD", "dCm", "d(L/D)"
    );
    if s.ct.is_some() {
        let _ = write!(out, " {:>13}", "dCT");
    }
    out.push('\n');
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
                if s.ct.is_some() {
                    let _ = write!(out, " {:>13}", cell(r.ct));
                }
                out.push('\n');
            }
        }
    }
    out
}

fn trim_table(s: &TrimSensitivity) -> String {
    let mut out = format!(
        "trim at Mach {} and {} m{}: α = {:.4}°, δe = {:.4}°, δT = {:.4}, η = {:?}, L/D = {:.4}\n\
         derivatives per unit of each parameter as the vehicle file writes it (angles in degrees)\n",
        s.mach,
        s.altitude_m,
        if s.viscous { ", viscous" } else { ", inviscid" },
        s.alpha.to_degrees(),
        s.elevator.to_degrees(),
        s.fer,
        s.eta,
        s.lift_to_drag
    );
    let _ = writeln!(
        out,
        "{:<30} {:>5} {:>11} {:>13} {:>13} {:>13} {:>13}",
        "parameter", "unit", "value", "dα", "dδe", "dδT", "d(L/D)"
    );
    for r in &s.parameters {
        let _ = write!(out, "{:<30} {:>5} {:>11.5}", r.key, r.unit, r.value);
        match &r.unavailable {
            Some(why) => {
                let _ = writeln!(out, "  {why}");
            }
            None => {
                for v in [
                    r.alpha.map(f64::to_degrees),
                    r.elevator.map(f64::to_degrees),
                    r.fer,
                    r.lift_to_drag,
                ] {
                    let _ = write!(out, " {:>13}", cell(v));
                }
                out.push('\n');
            }
        }
    }
    out
}

fn pole_table(s: &PoleSensitivity) -> String {
    let t = &s.trim;
    let mut out = format!(
        "trim at Mach {} and {} m{}: α = {:.4}°, δe = {:.4}°, δT = {:.4}, L/D = {:.4}\npoles:",
        t.mach,
        t.altitude_m,
        if t.viscous { ", viscous" } else { ", inviscid" },
        t.alpha.to_degrees(),
        t.elevator.to_degrees(),
        t.fer,
        t.lift_to_drag
    );
    for p in &s.poles {
        let _ = write!(out, " {:.5}{:+.5}i ({})", p.re, p.im, p.kind);
    }
    out += "\nzeros of δe → γ:";
    for z in &s.zeros {
        let _ = write!(out, " {:.5}{:+.5}i", z.re, z.im);
    }
    let (sp, zero) = (s.unstable_short_period(), s.right_half_plane_zero());
    let value = |i: Option<usize>, of: &[f64]| i.map(|i| of[i]);
    let pole_re: Vec<f64> = s.poles.iter().map(|p| p.re).collect();
    let zero_re: Vec<f64> = s.zeros.iter().map(|z| z.re).collect();
    let (p0, z0) = (value(sp, &pole_re), value(zero, &zero_re));
    if let (Some(p0), Some(z0)) = (p0, z0) {
        let _ = write!(out, "\nRHP zero / unstable pole = {:.4}", z0 / p0);
    }
    out += "\nderivatives per unit of each parameter as the vehicle file writes it (1/s per unit); \
            the JSON and CSV give every pole and zero\n";
    let _ = writeln!(
        out,
        "{:<30} {:>5} {:>11} {:>13} {:>13} {:>13}",
        "parameter", "unit", "value", "d(pole sp+)", "d(RHP zero)", "d(ratio)"
    );
    for r in &s.parameters {
        let _ = write!(out, "{:<30} {:>5} {:>11.5}", r.key, r.unit, r.value);
        match (&r.unavailable, &r.poles, &r.zeros) {
            (None, Some(dp), Some(dz)) => {
                let dp0 = sp.map(|i| dp[i].dre);
                let dz0 = zero.map(|i| dz[i].dre);
                let ratio = match (p0, z0, dp0, dz0) {
                    (Some(p), Some(z), Some(dp), Some(dz)) => Some((dz * p - z * dp) / (p * p)),
                    _ => None,
                };
                for v in [dp0, dz0, ratio] {
                    let _ = write!(out, " {:>13}", cell(v));
                }
                out.push('\n');
            }
            (why, ..) => {
                let _ = writeln!(out, "  {}", why.as_deref().unwrap_or("not provided"));
            }
        }
    }
    out
}

fn design_table(s: &DesignStep) -> String {
    let mut out = format!(
        "one design step: the largest change {:.3} % of a parameter{}, the RHP zero held at ≥ {} × \
         the unstable pole{}\n{:<10} {:>10} {:>14} {:>14} {:>8}\n",
        100.0 * s.step,
        match s.halvings {
            0 => String::new(),
            1 => " (the asked step halved once)".into(),
            n => format!(" (the asked step halved {n} times)"),
        },
        s.min_ratio,
        if s.projected {
            " (gradient projected to hold the ratio)"
        } else {
            ""
        },
        "",
        "L/D",
        "pole (1/s)",
        "zero (1/s)",
        "ratio"
    );
    for (name, p) in [
        ("before", &s.before),
        ("predicted", &s.predicted),
        ("after", &s.after),
    ] {
        let _ = writeln!(
            out,
            "{name:<10} {:>10.5} {:>14.6} {:>14.6} {:>8.4}",
            p.lift_to_drag, p.unstable_pole_per_s, p.rhp_zero_per_s, p.ratio
        );
    }
    let _ = writeln!(
        out,
        "{:<30} {:>5} {:>13} {:>13} {:>9}",
        "parameter", "unit", "from", "to", "change"
    );
    for m in &s.moves {
        let _ = writeln!(
            out,
            "{:<30} {:>5} {:>13.6} {:>13.6} {:>8.3}%",
            m.key,
            m.unit,
            m.from,
            m.to,
            100.0 * (m.to - m.from) / m.from.abs().max(1e-2)
        );
    }
    for (key, why) in &s.fixed {
        let _ = writeln!(out, "{key:<30} not moved: {why}");
    }
    out
}
