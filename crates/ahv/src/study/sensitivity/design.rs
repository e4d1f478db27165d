//! A gradient design step: one move of the vehicle's free shape parameters that raises the
//! trimmed L/D while keeping the δe → γ right-half-plane zero a set multiple above the
//! unstable short-period pole (`docs/sensitivity.md`).
//!
//! In scaled parameters `q_i = p_i / s_i` (`s_i = max(|p_i|, 10⁻²)` in the parameter's unit,
//! so a unit of q is a 100 % change), with `g = ∂(L/D)/∂q` and `c = ∂r/∂q` for the ratio
//! `r = z / λ_sp` (`dr = (dz λ − z dλ)/λ²`), the move is steepest ascent
//!
//! `Δq = t · d / ‖d‖∞`, `d = g` if the first-order ratio `r + t c·d/‖d‖∞` stays at or above
//! `r_min`, else `d = g − (g·c / c·c) c`
//!
//! — the gradient projected onto the constraint's tangent plane (Rosen's gradient projection,
//! J. SIAM 8, 1960), so the ratio holds to first order — with `t` the largest relative change of
//! any one parameter. The moved vehicle is then rebuilt, trimmed and analysed again: the
//! result reports the first-order prediction and what the moved vehicle does.

use serde::Serialize;

use super::poles::{PoleSensitivity, PoleSensitivityRequest};
use crate::description::Description;
use crate::error::{Error, Limit, Result, check};
use crate::linear::{ModeKind, analyse};
use crate::model::Model as _;
use crate::parameters::Parameter;

/// Most halvings of a step whose moved vehicle does not keep the promise (1/64 of it).
const MAX_HALVINGS: u32 = 6;

/// The parameters a designer moves: the shape of the body, wing, elevator and inlet. Not the
/// mass (a budget, not a shape), the reference area and chord (normalisations, which move
/// nothing physical), `wing.x_te` (not differentiable at the default) nor `mass.taper`.
pub const FREE: &[&str] = &[
    "body.L",
    "body.W",
    "body.H",
    "body.W_E",
    "body.Y_E",
    "body.D_1F",
    "body.X_1F",
    "body.X_N",
    "body.D_ON",
    "body.X_1E",
    "body.X_2E",
    "wing.L_WR",
    "wing.L_WT",
    "wing.L_WS",
    "wing.T_S",
    "wing.C_W",
    "wing.z_fraction",
    "elevator.chord",
    "elevator.span",
    "elevator.thickness",
    "engine.internal_contraction",
];

/// One design step from the vehicle of a [`PoleSensitivityRequest`] (its keys the free
/// parameters; empty for [`FREE`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignStepRequest {
    /// The condition, the physics and the free parameters.
    pub sensitivity: PoleSensitivityRequest,
    /// The largest relative change of any one parameter, in [10⁻⁶, 0.2].
    pub step: f64,
    /// The least ratio of the right-half-plane zero to the unstable pole, from 1 to the
    /// vehicle's own.
    pub min_ratio: f64,
}

/// L/D and the two roots at a design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignPoint {
    /// Trimmed L/D.
    pub lift_to_drag: f64,
    /// The unstable short-period pole (1/s).
    pub unstable_pole_per_s: f64,
    /// The δe → γ right-half-plane zero (1/s).
    pub rhp_zero_per_s: f64,
    /// Their ratio, zero over pole.
    pub ratio: f64,
}

/// One parameter's move.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Move {
    /// The parameter.
    pub key: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Its value before.
    pub from: f64,
    /// After.
    pub to: f64,
}

/// The step: the moves, the design before, the first-order prediction and the moved vehicle
/// trimmed and analysed again.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignStep {
    /// The largest relative change of any one parameter taken (the asked one, halved
    /// [`DesignStep::halvings`] times).
    pub step: f64,
    /// The least ratio asked.
    pub min_ratio: f64,
    /// Whether the gradient was projected to hold the ratio.
    pub projected: bool,
    /// How many times the step was halved before the moved vehicle kept the promise.
    pub halvings: u32,
    /// Every free parameter's move (those with derivatives), in request order.
    pub moves: Vec<Move>,
    /// The free parameters that do not move, with the reason (no derivative here).
    pub fixed: Vec<(&'static str, String)>,
    /// The vehicle as it was.
    pub before: DesignPoint,
    /// The first-order prediction.
    pub predicted: DesignPoint,
    /// The moved vehicle, trimmed and analysed again.
    pub after: DesignPoint,
}

impl DesignStep {
    /// The moved vehicle.
    pub fn apply(&self, d: &Description) -> Result<Description> {
        let mut e = d.clone();
        for m in &self.moves {
            Parameter::lookup(m.key)?.set(&mut e, m.to);
        }
        e.validate()?;
        Ok(e)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The scaled move `Δq` from the gradients `g` of L/D and `c` of the ratio `r`, and whether it
/// was projected to hold `r ≥ r_min` (module docs).
fn direction(
    g: &[f64],
    c: &[f64],
    r: f64,
    r_min: f64,
    t: f64,
    lift_to_drag: f64,
) -> Result<(Vec<f64>, bool)> {
    let flat = |what: &'static str| Error::Unsupported { what };
    // A gradient at round-off (the reference area and chord only normalise) has no direction.
    if inf(g) <= 1e-12 * lift_to_drag.abs() {
        return Err(flat(
            "a design step where L/D does not move with any free parameter",
        ));
    }
    let along = |dir: &[f64]| -> Vec<f64> {
        let n = inf(dir);
        dir.iter().map(|x| t * x / n).collect()
    };
    let dq = along(g);
    if r + dot(c, &dq) >= r_min {
        return Ok((dq, false));
    }
    let k = dot(g, c) / dot(c, c);
    let d: Vec<f64> = g.iter().zip(c).map(|(g, c)| g - k * c).collect();
    if inf(&d) == 0.0 {
        return Err(flat(
            "a design step where L/D's gradient is parallel to the ratio's",
        ));
    }
    Ok((along(&d), true))
}

/// The point of a pole sensitivity: L/D, the unstable pole, the RHP zero.
fn point(s: &PoleSensitivity) -> Result<(DesignPoint, usize, usize)> {
    let missing = |what: &'static str| Error::Unsupported { what };
    let sp = s.unstable_short_period().ok_or(missing(
        "a design step of a vehicle without an unstable short-period pole",
    ))?;
    let z = s.right_half_plane_zero().ok_or(missing(
        "a design step of a vehicle without a real RHP zero of δe → γ",
    ))?;
    let (pole, zero) = (s.poles[sp].re, s.zeros[z].re);
    Ok((
        DesignPoint {
            lift_to_drag: s.trim.lift_to_drag,
            unstable_pole_per_s: pole,
            rhp_zero_per_s: zero,
            ratio: zero / pole,
        },
        sp,
        z,
    ))
}

impl DesignStepRequest {
    /// The equivalent `ahv sensitivity --geometry --of design` command.
    pub fn command_line(&self, vehicle: Option<&str>) -> String {
        self.sensitivity.trim.command_line(
            "design",
            &[
                "--step".into(),
                self.step.to_string(),
                "--min-ratio".into(),
                self.min_ratio.to_string(),
            ],
            vehicle,
        )
    }

    /// The pole sensitivities, then the step from them.
    ///
    /// # Errors
    /// As [`PoleSensitivityRequest::run`] and [`DesignStepRequest::run_from`].
    pub fn run(&self, d: &Description) -> Result<DesignStep> {
        let mut request = self.sensitivity.clone();
        request.trim.keys = self.free().iter().map(|k| k.to_string()).collect();
        self.run_from(d, &request.run(d)?)
    }

    /// The free parameters: the request's keys, or [`FREE`].
    fn free(&self) -> Vec<&str> {
        match self.sensitivity.trim.keys.as_slice() {
            [] => FREE.to_vec(),
            keys => keys.iter().map(String::as_str).collect(),
        }
    }

    /// The step from pole sensitivities `s` already computed for `d` with this request's
    /// physics (over these or more parameters): the free parameters of `s` with derivatives
    /// move, the rest stay.
    ///
    /// # Errors
    /// A step outside [10⁻⁶, 0.2], a least ratio below 1 or above the vehicle's own;
    /// [`Error::Unsupported`] for a vehicle with no unstable short-period pole or no real RHP
    /// zero; [`Error::NoDesignStep`] when no step down to 1/64 of the asked one leaves a
    /// moved vehicle that is valid, trims, and keeps L/D rising with the ratio held.
    pub fn run_from(&self, d: &Description, s: &PoleSensitivity) -> Result<DesignStep> {
        check(
            "design step (largest relative change)",
            self.step,
            Limit::Within(1e-6, 0.2),
        )?;
        let (before, sp, zi) = point(s)?;
        check(
            "least zero-to-pole ratio (at most the vehicle's own)",
            self.min_ratio,
            Limit::Within(1.0, before.ratio.clamp(1.0, 1e3)),
        )?;
        // Scaled gradients of L/D and of the ratio, over the parameters with derivatives.
        let keys = self.free();
        for k in &keys {
            if !s.parameters.iter().any(|r| r.key == *k) {
                Parameter::lookup(k)?;
                return Err(Error::Unsupported {
                    what: "a design step over a parameter its sensitivities were not computed for",
                });
            }
        }
        let free: Vec<usize> = (0..s.parameters.len())
            .filter(|&i| {
                keys.contains(&s.parameters[i].key)
                    && s.parameters[i].poles.is_some()
                    && s.trim.parameters[i].lift_to_drag.is_some()
            })
            .collect();
        let fixed: Vec<(&'static str, String)> = (0..s.parameters.len())
            .filter(|&i| keys.contains(&s.parameters[i].key) && !free.contains(&i))
            .map(|i| {
                let why = s.parameters[i]
                    .unavailable
                    .clone()
                    .unwrap_or_else(|| "no derivative here".into());
                (s.parameters[i].key, why)
            })
            .collect();
        if free.is_empty() {
            return Err(Error::Unsupported {
                what: "a design step with no free parameter that has derivatives here",
            });
        }
        let scale = |i: usize| s.parameters[i].value.abs().max(1e-2);
        let (p, z) = (before.unstable_pole_per_s, before.rhp_zero_per_s);
        let g: Vec<f64> = free
            .iter()
            .map(|&i| s.trim.parameters[i].lift_to_drag.unwrap_or(0.0) * scale(i))
            .collect();
        let c: Vec<f64> = free
            .iter()
            .map(|&i| {
                let r = &s.parameters[i];
                let dp = r.poles.as_ref().map_or(0.0, |v| v[sp].dre);
                let dz = r.zeros.as_ref().map_or(0.0, |v| v[zi].dre);
                (dz * p - z * dp) / (p * p) * scale(i)
            })
            .collect();
        let (dq, projected) = direction(
            &g,
            &c,
            before.ratio,
            self.min_ratio,
            self.step,
            before.lift_to_drag,
        )?;
        // Backtracking (Nocedal & Wright, *Numerical Optimization*, 2nd ed., §3.1): the
        // first-order step can overshoot — a moved vehicle that is not valid, does not trim,
        // or breaks the promise to second order — so it is halved until the moved vehicle,
        // analysed afresh, keeps it.
        let mut last = String::new();
        for halvings in 0..=MAX_HALVINGS {
            let t = 0.5f64.powi(halvings as i32);
            let moves: Vec<Move> = free
                .iter()
                .zip(&dq)
                .map(|(&i, q)| {
                    let r = &s.parameters[i];
                    Move {
                        key: r.key,
                        unit: r.unit,
                        from: r.value,
                        to: r.value + t * q * scale(i),
                    }
                })
                .collect();
            let along = |k: usize, zero: bool| -> f64 {
                free.iter()
                    .zip(&dq)
                    .map(|(&i, q)| {
                        let r = &s.parameters[i];
                        let v = if zero { &r.zeros } else { &r.poles };
                        v.as_ref().map_or(0.0, |v| v[k].dre) * t * q * scale(i)
                    })
                    .sum()
            };
            let predicted = DesignPoint {
                lift_to_drag: before.lift_to_drag + t * dot(&g, &dq),
                unstable_pole_per_s: p + along(sp, false),
                rhp_zero_per_s: z + along(zi, true),
                ratio: before.ratio + t * dot(&c, &dq),
            };
            let step = DesignStep {
                step: t * self.step,
                min_ratio: self.min_ratio,
                projected,
                halvings,
                moves,
                fixed: fixed.clone(),
                before,
                predicted,
                after: before,
            };
            let after = step.apply(d).and_then(|e| self.analysed(&e));
            match after {
                Ok(a) if a.lift_to_drag > before.lift_to_drag && a.ratio >= self.min_ratio => {
                    return Ok(DesignStep { after: a, ..step });
                }
                Ok(a) => {
                    last = format!(
                        "at a largest change of {:.3} % the moved vehicle has L/D {:.5} (from \
                         {:.5}) and a zero-to-pole ratio {:.4} (at least {} asked)",
                        100.0 * t * self.step,
                        a.lift_to_drag,
                        before.lift_to_drag,
                        a.ratio,
                        self.min_ratio
                    );
                }
                Err(e) => {
                    last = format!("at a largest change of {:.3} %: {e}", 100.0 * t * self.step);
                }
            }
        }
        Err(Error::NoDesignStep {
            reason: format!(
                "no step of {MAX_HALVINGS} halvings of {} % keeps L/D rising and the ratio at \
                 least {}; the last tried: {last}",
                100.0 * self.step,
                self.min_ratio
            ),
        })
    }

    /// L/D, the unstable pole and the RHP zero of vehicle `d`, trimmed and analysed afresh.
    fn analysed(&self, d: &Description) -> Result<DesignPoint> {
        let r = &self.sensitivity.trim;
        let v = r.vehicle(d)?;
        let t = crate::trim::trim(&v, r.mach, r.altitude)?;
        let u = [t.elevator, t.fer];
        let a = analyse(&v, &t.state, &u)?;
        let lift_to_drag = v.outputs(&t.state, &u)?.lift_to_drag;
        let pole = a
            .modes
            .iter()
            .filter(|m| m.kind == ModeKind::ShortPeriod && m.eigenvalue.im == 0.0)
            .map(|m| m.eigenvalue.re)
            .find(|&re| re > 0.0)
            .ok_or(Error::Unsupported {
                what: "a moved vehicle without an unstable short-period pole",
            })?;
        // The largest real RHP zero, as [`PoleSensitivity::right_half_plane_zero`].
        let zero = a
            .elevator_to_flight_path
            .iter()
            .filter(|z| z.re > 0.0 && z.im == 0.0)
            .map(|z| z.re)
            .reduce(f64::max)
            .ok_or(Error::Unsupported {
                what: "a moved vehicle without a real RHP zero of δe → γ",
            })?;
        Ok(DesignPoint {
            lift_to_drag,
            unstable_pole_per_s: pole,
            rhp_zero_per_s: zero,
            ratio: zero / pole,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sensitivity::trim::TrimSensitivityRequest;

    /// The design step on the default vehicle at Mach 8 / 25 km (viscous, one mode):
    /// the moved vehicle, trimmed again, has a higher L/D and keeps the RHP zero at least 2.5×
    /// the unstable pole; the first-order prediction of the L/D gain is right to 10 %.
    #[test]
    fn validate_one_design_step_raises_trimmed_lift_to_drag_and_keeps_the_zero_ratio() {
        let d = Description::default_vehicle();
        let request = DesignStepRequest {
            sensitivity: PoleSensitivityRequest {
                trim: TrimSensitivityRequest {
                    mach: 8.0,
                    altitude: 25_000.0,
                    modes: 1,
                    viscous: true,
                    structure_temperature: 310.15,
                    engine_limits: true,
                    keys: vec![],
                },
            },
            step: 0.02,
            min_ratio: 2.5,
        };
        let s = request.run(&d).unwrap();
        assert!(s.after.lift_to_drag > s.before.lift_to_drag, "{s:?}");
        assert!(s.after.ratio >= 2.5, "{s:?}");
        let (gain, predicted) = (
            s.after.lift_to_drag - s.before.lift_to_drag,
            s.predicted.lift_to_drag - s.before.lift_to_drag,
        );
        assert!((gain / predicted - 1.0).abs() < 0.1, "{gain} {predicted}");
        let largest = s
            .moves
            .iter()
            .map(|m| ((m.to - m.from) / m.from.abs().max(1e-2)).abs())
            .fold(0.0, f64::max);
        assert!((largest - 0.02).abs() < 1e-12, "{largest}");
        assert_eq!(s.moves.len(), FREE.len());
        assert_eq!(s.halvings, 0);
        // A floor just below the vehicle's own ratio: the projected step holds it to first
        // order only, loses it to second order, and is halved until the moved vehicle keeps it.
        let tight = DesignStepRequest {
            sensitivity: PoleSensitivityRequest {
                trim: TrimSensitivityRequest {
                    keys: vec!["body.L".into(), "body.W_E".into()],
                    ..request.sensitivity.trim.clone()
                },
            },
            min_ratio: 3.91,
            ..request
        };
        let s = tight.run(&d).unwrap();
        assert!(s.projected && s.halvings >= 1, "{s:?}");
        assert!(s.after.ratio >= 3.91 && s.after.lift_to_drag > s.before.lift_to_drag);
    }

    #[test]
    fn a_step_that_would_break_the_ratio_is_projected_onto_its_tangent_plane() {
        // L/D rises along q₁ and q₂; the ratio falls along q₁.
        let (g, c) = ([1.0, 1.0], [-10.0, 0.0]);
        let (dq, projected) = direction(&g, &c, 3.0, 2.5, 0.1, 5.0).unwrap();
        assert!(projected);
        assert_eq!(dq, vec![0.0, 0.1]);
        // With room to spare, steepest ascent.
        let (dq, projected) = direction(&g, &c, 4.0, 2.5, 0.1, 5.0).unwrap();
        assert!(!projected);
        assert_eq!(dq, vec![0.1, 0.1]);
        // Parallel gradients: no move holds the ratio.
        assert!(direction(&g, &[-1.0, -1.0], 3.0, 2.9, 0.1, 5.0).is_err());
        assert!(direction(&[1e-15, 0.0], &c, 3.0, 2.5, 0.1, 5.0).is_err());
    }
}
