//! What a control engineer asks first of the design point: how far the trim is from every
//! limit, the factored transfer functions of the channels a cruise controller closes, their
//! frequency responses with the bending mode, open-loop step and doublet responses, and the
//! limits the unstable poles and right-half-plane zeros put on any feedback.
//!
//! - Time to double of an unstable pole p: ln 2 / Re p.
//! - One real RHP zero z and one real RHP pole p in a channel bound the peak of the
//!   sensitivity of any stabilising loop closed on it: ‖S‖∞ ≥ |z + p|/|z − p|
//!   (Skogestad & Postlethwaite, *Multivariable Feedback Control*, 2nd ed., 2005, §5.9).
//! - A zero and a pole near each other (z ≈ p) make the channel practically uncontrollable;
//!   z ≫ p leaves room (the bound tends to 1).

use serde::Serialize;

use crate::atmosphere::us76;
use crate::description::Description;
use crate::error::{Error, Result};
use crate::linear::{
    Output, StateSpace, TransferFunction, analyse, frequency_response, time_response,
    transfer_function,
};
use crate::model::Model;
use crate::study::linear::LinearResult;
use crate::study::{AnyModel, Physics};
use crate::trim::trim;

/// The open-loop study of one trim.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopRequest {
    /// Mach number.
    pub mach: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// The model.
    pub physics: Physics,
    /// Elevator step and doublet amplitude (rad).
    pub elevator_step: f64,
    /// Fuel step amplitude.
    pub fer_step: f64,
    /// Length of the time responses (s).
    pub duration: f64,
}

impl Default for OpenLoopRequest {
    /// Mach 8 at 25 km with the default physics; 0.1° and 0.01 steps over 3 s.
    fn default() -> Self {
        OpenLoopRequest {
            mach: 8.0,
            altitude: 25_000.0,
            physics: Physics::default(),
            elevator_step: 0.1f64.to_radians(),
            fer_step: 0.01,
            duration: 3.0,
        }
    }
}

/// A quantity at the trim and its distance to a limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margin {
    /// What is limited, with its unit.
    pub quantity: &'static str,
    /// Its value at the trim.
    pub value: f64,
    /// The nearest limit.
    pub limit: f64,
    /// Distance from the value to the limit, |limit − value|, in the quantity's unit.
    pub margin: f64,
    /// What the limit is.
    pub kind: &'static str,
}

/// The design point: flight condition, trim and margins.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPoint {
    /// Speed (m/s).
    pub speed_m_s: f64,
    /// Dynamic pressure (Pa).
    pub dynamic_pressure_pa: f64,
    /// L/D at the trim.
    pub lift_to_drag: f64,
    /// Distance to each limit.
    pub margins: Vec<Margin>,
}

/// A frequency response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bode {
    /// Input name.
    pub input: &'static str,
    /// Output name.
    pub output: &'static str,
    /// Frequencies (rad/s).
    pub omega_rad_s: Vec<f64>,
    /// |G| (dB).
    pub magnitude_db: Vec<f64>,
    /// ∠G (deg), unwrapped.
    pub phase_deg: Vec<f64>,
}

/// An open-loop time response of the linear model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Response {
    /// What was applied.
    pub name: String,
    /// Times (s).
    pub time_s: Vec<f64>,
    /// Output names.
    pub outputs: Vec<&'static str>,
    /// `values[k][i]`: output i at time k (SI).
    pub values: Vec<Vec<f64>>,
}

/// An unstable pole and how fast it grows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unstable {
    /// The mode.
    pub kind: &'static str,
    /// Re p (1/s).
    pub re: f64,
    /// Im p (rad/s).
    pub im: f64,
    /// ln 2 / Re p (s).
    pub time_to_double_s: f64,
}

/// The limits of feedback on the δe → γ channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limits {
    /// Unstable poles, fastest first.
    pub unstable: Vec<Unstable>,
    /// Real RHP zeros of δe → γ (1/s).
    pub rhp_zeros: Vec<f64>,
    /// |z + p|/|z − p| for every real RHP zero and real unstable pole of δe → γ.
    pub pairs: Vec<PairBound>,
    /// The largest of them: a lower bound on the peak sensitivity of any loop closed on
    /// δe → γ.
    pub peak_sensitivity_bound: Option<f64>,
    /// The fastest RHP zero over the fastest unstable pole (≫ 1 leaves room for a loop).
    pub zero_over_pole: Option<f64>,
    /// The first bending frequency over the short-period's largest |λ|.
    pub bending_separation: Option<f64>,
}

/// The sensitivity bound of one RHP zero and one unstable pole.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairBound {
    /// The zero z (1/s).
    pub zero: f64,
    /// The pole p (1/s).
    pub pole: f64,
    /// The pole's mode.
    pub kind: &'static str,
    /// |z + p|/|z − p|.
    pub bound: f64,
}

/// The open-loop study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OpenLoop {
    /// The linear model at the trim (what `ahv linearize` gives).
    pub linear: LinearResult,
    /// Condition and margins.
    pub design_point: DesignPoint,
    /// δe → γ, α, Q and δT → V, γ.
    pub transfer_functions: Vec<TransferFunction>,
    /// Frequency responses of δe → Q and δe → γ, 10⁻³–10³ rad/s.
    pub bode: Vec<Bode>,
    /// Elevator step, elevator doublet, fuel step.
    pub responses: Vec<Response>,
    /// Limits of feedback.
    pub limits: Limits,
}

/// Channels of the transfer-function table: (input column, output).
pub const CHANNELS: [(usize, Output); 5] = [
    (0, Output::FlightPath),
    (0, Output::Alpha),
    (0, Output::PitchRate),
    (1, Output::Speed),
    (1, Output::FlightPath),
];

fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| 10f64.powf(lo + (hi - lo) * k as f64 / (n - 1) as f64))
        .collect()
}

/// The α (rad) nearest the trim's where `ok(α)` first fails, searched over `(from, to]`:
/// a scan of 0.25° then bisection to 1e-6 rad.
fn first_failure(from: f64, to: f64, ok: impl Fn(f64) -> bool) -> Option<f64> {
    let step = 0.25f64.to_radians() * (to - from).signum();
    let n = ((to - from) / step).abs().ceil() as usize;
    let mut good = from;
    for k in 1..=n {
        let a = if k == n { to } else { from + k as f64 * step };
        if !ok(a) {
            let mut bad = a;
            while (bad - good).abs() > 1e-6 {
                let mid = 0.5 * (good + bad);
                if ok(mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            return Some(bad);
        }
        good = a;
    }
    None
}

/// (|λ|, Im λ, ζ) of every pole.
fn linear_poles(a: &crate::linear::Analysis) -> Vec<(f64, f64, f64)> {
    a.modes
        .iter()
        .map(|m| (m.frequency, m.eigenvalue.im, m.damping))
        .collect()
}

fn margin(quantity: &'static str, value: f64, limit: f64, kind: &'static str) -> Margin {
    Margin {
        quantity,
        value,
        limit,
        margin: (limit - value).abs(),
        kind,
    }
}

impl OpenLoopRequest {
    /// The equivalent `ahv linearize` command writing the open-loop figures to `dir`.
    pub fn command_line(&self, vehicle: Option<&str>, dir: &str) -> String {
        let mut w = vec![
            "linearize".into(),
            "--mach".into(),
            self.mach.to_string(),
            "--altitude".into(),
            self.altitude.to_string(),
        ];
        w.extend(self.physics.flags());
        w.extend(["--figures".into(), dir.into()]);
        crate::study::command(w, vehicle)
    }

    /// Trims, linearizes and studies the open loop.
    ///
    /// # Errors
    /// As [`crate::study::linear::LinearRequest::run`]; out-of-range step sizes or
    /// duration.
    pub fn run(&self, d: &Description) -> Result<OpenLoop> {
        let m = AnyModel::new(d, &self.physics)?;
        let settings = m.trim_settings();
        let t = trim(&m, self.mach, self.altitude)?;
        let u = [t.elevator, t.fer];
        let analysis = analyse(&m, &t.state, &u)?;
        let ss: &StateSpace = &analysis.state_space;
        let air = us76(self.altitude)?;
        let speed = t.state[0];
        let q = 0.5 * air.density * speed * speed;
        let lift_to_drag = m.outputs(&t.state, &u)?.lift_to_drag;

        let deg = f64::to_degrees;
        let mut margins = vec![
            margin(
                "angle of attack (deg)",
                deg(t.alpha),
                deg(if t.alpha - settings.alpha.0 < settings.alpha.1 - t.alpha {
                    settings.alpha.0
                } else {
                    settings.alpha.1
                }),
                "trim bound",
            ),
            margin(
                "elevator (deg)",
                deg(t.elevator),
                deg(if t.elevator < 0.0 {
                    settings.elevator.0
                } else {
                    settings.elevator.1
                }),
                "deflection limit",
            ),
            margin(
                "fuel equivalence ratio",
                t.fer,
                settings.fer.1,
                "maximum fuel",
            ),
        ];
        if let AnyModel::Full(v) = &m {
            let (qlo, qhi) = v.engine().dynamic_pressure_range();
            let near = if q - qlo < qhi - q { qlo } else { qhi };
            margins.push(margin(
                "dynamic pressure (Pa)",
                q,
                near,
                "engine operating range",
            ));
            let runs_at = |x: &[f64], fer: f64| v.engine_at(v.engine(), x, fer).is_ok();
            // δT up to thermal choking (or the maximum), at the trim state.
            let fer_fails = first_failure(t.fer, settings.fer.1, |f| runs_at(&t.state, f));
            if let Some(f) = fer_fails {
                margins.push(margin(
                    "fuel equivalence ratio",
                    t.fer,
                    f,
                    "engine stops running (thermal choking)",
                ));
            }
            let at_alpha = |a: f64| {
                let mut x = t.state.clone();
                x[1] = a;
                x[3] = a;
                runs_at(&x, t.fer)
            };
            for (to, kind) in [
                (settings.alpha.1, "engine stops running above (unstart)"),
                (settings.alpha.0, "engine stops running below"),
            ] {
                if let Some(a) = first_failure(t.alpha, to, at_alpha) {
                    margins.push(margin("angle of attack (deg)", deg(t.alpha), deg(a), kind));
                }
            }
        }

        let transfer_functions = CHANNELS
            .iter()
            .map(|&(i, o)| transfer_function(ss, i, o))
            .collect::<Result<Vec<_>>>()?;
        // 40 points a decade, and 41 across each lightly damped resonance (±5ζω) so that
        // its peak is resolved.
        let mut omega = logspace(-3.0, 3.0, 241);
        for p in linear_poles(&analysis) {
            if p.1 > 0.0 && p.2 < 0.2 {
                let (w, z) = (p.0, p.2.max(1e-3));
                omega.extend((0..=40).map(|k| w * (1.0 + 5.0 * z * (k as f64 / 20.0 - 1.0))));
            }
        }
        omega.retain(|w| (1e-3..=1e3).contains(w));
        omega.sort_by(f64::total_cmp);
        omega.dedup();
        let bode = [(0, Output::PitchRate), (0, Output::FlightPath)]
            .iter()
            .map(|&(i, o)| {
                let g = frequency_response(ss, i, o, &omega)?;
                let mut phase: Vec<f64> = g.iter().map(|g| g.arg().to_degrees()).collect();
                for k in 1..phase.len() {
                    while phase[k] - phase[k - 1] > 180.0 {
                        phase[k] -= 360.0;
                    }
                    while phase[k] - phase[k - 1] < -180.0 {
                        phase[k] += 360.0;
                    }
                }
                Ok(Bode {
                    input: crate::linear::INPUT_NAMES[i],
                    output: o.name(),
                    omega_rad_s: omega.clone(),
                    magnitude_db: g
                        .iter()
                        .map(|g| 20.0 * g.norm().max(1e-300).log10())
                        .collect(),
                    phase_deg: phase,
                })
            })
            .collect::<Result<Vec<_>>>()?;

        crate::error::check(
            "open-loop response duration (s)",
            self.duration,
            crate::error::Limit::Within(0.01, 600.0),
        )?;
        let (de, df) = (self.elevator_step, self.fer_step);
        let dt = 0.005;
        let outputs: Vec<&'static str> = ss.outputs.iter().map(|o| o.name()).collect();
        let run = |name: String, u: &dyn Fn(f64) -> Vec<f64>| -> Result<Response> {
            let r = time_response(ss, u, dt, self.duration)?;
            Ok(Response {
                name,
                time_s: r.iter().map(|p| p.0).collect(),
                outputs: outputs.clone(),
                values: r.into_iter().map(|p| p.1).collect(),
            })
        };
        let responses = vec![
            run(format!("elevator step {:.2}°", de.to_degrees()), &|_| {
                vec![de, 0.0]
            })?,
            run(
                format!("elevator doublet ±{:.2}°, 0.5 s each", de.to_degrees()),
                &|t| {
                    let v = if t < 0.5 {
                        de
                    } else if t < 1.0 {
                        -de
                    } else {
                        0.0
                    };
                    vec![v, 0.0]
                },
            )?,
            run(format!("fuel step {df}"), &|_| vec![0.0, df])?,
        ];

        let linear =
            LinearResult::from_analysis(self.mach, self.altitude, t, &analysis, &self.physics);
        let mut unstable: Vec<Unstable> = linear
            .poles
            .iter()
            .filter(|p| p.re > 0.0 && p.im >= 0.0)
            .map(|p| Unstable {
                kind: p.kind,
                re: p.re,
                im: p.im,
                time_to_double_s: std::f64::consts::LN_2 / p.re,
            })
            .collect();
        unstable.sort_by(|a, b| b.re.total_cmp(&a.re));
        // γ's structural zero at the origin is snapped to exactly 0 by the zero solver.
        let rhp_zeros: Vec<f64> = linear
            .zeros
            .elevator_to_gamma
            .iter()
            .filter(|z| z.im == 0.0 && z.re > 0.0)
            .map(|z| z.re)
            .collect();
        let pairs: Vec<PairBound> = rhp_zeros
            .iter()
            .flat_map(|&z| {
                unstable
                    .iter()
                    .filter(|u| u.im == 0.0)
                    .map(move |u| PairBound {
                        zero: z,
                        pole: u.re,
                        kind: u.kind,
                        bound: (z + u.re).abs() / (z - u.re).abs(),
                    })
            })
            .filter(|b| b.bound.is_finite())
            .collect();
        let peak_sensitivity_bound = pairs.iter().map(|b| b.bound).reduce(f64::max);
        let fastest_zero = rhp_zeros.iter().copied().reduce(f64::max);
        let zero_over_pole = match (fastest_zero, unstable.first()) {
            (Some(z), Some(p)) => Some(z / p.re),
            _ => None,
        };
        let sp = linear
            .poles
            .iter()
            .filter(|p| p.kind == "short period")
            .map(|p| p.frequency_rad_s)
            .reduce(f64::max);
        let bending_separation = match (m.frequencies().first(), sp) {
            (Some(w), Some(s)) if s > 0.0 => Some(w / s),
            _ => None,
        };
        if !q.is_finite() {
            return Err(Error::NonFinite {
                quantity: "dynamic pressure at the design point",
            });
        }
        Ok(OpenLoop {
            linear,
            design_point: DesignPoint {
                speed_m_s: speed,
                dynamic_pressure_pa: q,
                lift_to_drag,
                margins,
            },
            transfer_functions,
            bode,
            responses,
            limits: Limits {
                unstable,
                rhp_zeros,
                pairs,
                peak_sensitivity_bound,
                zero_over_pole,
                bending_separation,
            },
        })
    }
}
