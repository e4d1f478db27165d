//! The Wang–Stengel winged-cone pitch-axis model: a second, independent vehicle on which
//! the analyses (trim, linearization, simulation) are checked against published numbers.
//!
//! Q. Wang and R. F. Stengel, "Robust nonlinear control of a hypersonic aircraft", JGCD
//! 23(4), 2000, Appendix (eq. A5–A13), after Marrison & Stengel (JGCD 21(1), 1998) and
//! NASA TM-102610. English units in the source; here every formula is evaluated in its
//! own units and the results converted to SI at the boundary. Curve fits (radians):
//!
//! * ρ = 0.00238 e^(−h/24000) slug/ft³, a = 8.99e-9 h² − 9.16e-4 h + 996 ft/s, M = V/a;
//! * C_L = α (0.493 + 1.91/M);
//! * C_D = 0.0082 (171 α² + 1.15 α + 1)(0.0012 M² − 0.054 M + 1);
//! * C_M = 1e-4 (0.06 − e^(−M/3))(−6565 α² + 6875 α + 1)
//!   + (c̄/2V) q (−0.025 M + 1.37)(−6.83 α² + 0.303 α − 0.23) + 0.0292 (δe − α);
//! * C_T = 0.02576 β (throttle β < 1);
//! * inverse-square gravity μ = 1.39e16 ft³/s² about R_E = 20 903 500 ft, with the
//!   centripetal term (a third of the weight at the published trim).
//!
//! The elevator follows the source's sign: positive δe pitches the nose *up* (the opposite
//! of ahv's vehicle convention). Controls `u = [δe, β]`. Rigid body only (no modes).

use crate::error::{Limit, Result, check};
use crate::model::{Forces, Gravity, Model, equations_of_motion, index};
use crate::scalar::Scalar;

const FT: f64 = 0.3048;
const SLUG: f64 = 14.593_902_937;
const LBF: f64 = 4.448_221_615_260_5;

/// The winged cone (Wang & Stengel 2000).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WingedCone;

impl WingedCone {
    /// Mass (kg): 9 375 slug.
    pub const MASS: f64 = 9375.0 * SLUG;
    /// Pitch inertia (kg m²): 7.0e6 slug ft².
    pub const INERTIA: f64 = 7.0e6 * SLUG * FT * FT;
    /// Reference area (m²): 3 603 ft².
    pub const AREA: f64 = 3603.0 * FT * FT;
    /// Mean aerodynamic chord (m): 80 ft.
    pub const CHORD: f64 = 80.0 * FT;

    /// The source's gravity: μ = 1.39e16 ft³/s², R_E = 20 903 500 ft (in SI).
    pub fn gravity() -> Gravity {
        Gravity::InverseSquare {
            mu: 1.39e16 * FT * FT * FT,
            radius: 20_903_500.0 * FT,
        }
    }

    /// Forces at state `x` (SI) and controls `u = [δe, β]` (eq. A5–A13).
    ///
    /// # Errors
    /// [`crate::Error::OutOfRange`] for β outside [0, 1) (the thrust fit's range), a speed
    /// that is not positive or an altitude outside 0–150 000 ft (where the speed-of-sound
    /// fit stays positive and near the standard atmosphere).
    pub fn forces<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Forces<T>> {
        use index::*;
        check(
            "winged-cone state length",
            x.len() as f64,
            Limit::Within(5.0, 5.0),
        )?;
        check(
            "winged-cone throttle β",
            u[1].re(),
            Limit::Within(0.0, 0.999_999),
        )?;
        check("winged-cone speed (m/s)", x[V].re(), Limit::Above(0.0))?;
        check(
            "winged-cone altitude (m)",
            x[H].re(),
            Limit::Within(0.0, 150_000.0 * FT),
        )?;
        let (v, alpha, q, h) = (x[V] / FT, x[ALPHA], x[Q], x[H] / FT);
        let rho = (h / -24_000.0).exp() * 0.00238;
        let a = h * h * 8.99e-9 - h * 9.16e-4 + 996.0;
        let mach = v / a;
        let qbar = rho * v * v * 0.5; // lbf/ft²
        let cl = alpha * (mach.recip() * 1.91 + 0.493);
        let cd = (alpha * alpha * 171.0 + alpha * 1.15 + 1.0)
            * (mach * mach * 0.0012 - mach * 0.054 + 1.0)
            * 0.0082;
        let c = 80.0;
        let cm_alpha = ((mach / -3.0).exp() * -1.0 + 0.06)
            * (alpha * alpha * -6565.0 + alpha * 6875.0 + 1.0)
            * 1e-4;
        let cm_q = q * c / (v * 2.0)
            * (mach * -0.025 + 1.37)
            * (alpha * alpha * -6.83 + alpha * 0.303 - 0.23);
        let cm_de = (u[0] - alpha) * 0.0292;
        let ct = u[1] * 0.02576;
        let qs = qbar * 3603.0 * LBF; // N per unit coefficient
        Ok(Forces {
            thrust: ct * qs,
            lift: cl * qs,
            drag: cd * qs,
            moment: (cm_alpha + cm_q + cm_de) * qs * (c * FT),
            generalized: vec![],
        })
    }
}

impl WingedCone {
    /// Speed of sound of the source's fit (m/s), a = 8.99e-9 h² − 9.16e-4 h + 996 ft/s.
    fn sound(h: f64) -> f64 {
        let hf = h / FT;
        (8.99e-9 * hf * hf - 9.16e-4 * hf + 996.0) * FT
    }
}

impl Model for WingedCone {
    fn modes(&self) -> usize {
        0
    }

    /// α in [−0.2, 0.3] rad, |δe| ≤ 0.5 rad, β in [0, 0.999] (the thrust fit holds below
    /// 1), Q̇ scaled by the chord.
    fn trim_settings(&self) -> crate::trim::TrimSettings {
        crate::trim::TrimSettings {
            alpha: (-0.2, 0.3),
            elevator: (-0.5, 0.5),
            fer: (0.0, 0.999),
            length: Self::CHORD,
            ..crate::trim::TrimSettings::default()
        }
    }

    /// The source's own fit, so that a Mach number means what it means in the source.
    fn speed_of_sound(&self, h: f64) -> Result<f64> {
        check(
            "winged-cone altitude (m)",
            h,
            Limit::Within(0.0, 150_000.0 * FT),
        )?;
        Ok(Self::sound(h))
    }

    fn outputs(&self, x: &[f64], u: &[f64; 2]) -> Result<crate::model::FlightOutputs> {
        use index::*;
        let f = self.forces(x, u)?;
        let rho = 0.00238 * (-x[H] / FT / 24_000.0).exp() * SLUG / (FT * FT * FT);
        let q = 0.5 * rho * x[V] * x[V];
        Ok(crate::model::FlightOutputs {
            mach: x[V] / Self::sound(x[H]),
            dynamic_pressure: q,
            thrust: f.thrust,
            lift: f.lift,
            drag: f.drag,
            moment: f.moment,
            thrust_coefficient: f.thrust / (q * Self::AREA),
            lift_to_drag: f.lift / f.drag,
        })
    }

    fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
        let f = self.forces(x, u)?;
        Ok(equations_of_motion(
            x,
            &f,
            Self::MASS,
            Self::INERTIA,
            Self::gravity(),
            &[],
            0.0,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trim::{TrimSettings, trim_at_speed};

    fn settings() -> TrimSettings {
        TrimSettings {
            alpha: (-0.2, 0.3),
            elevator: (-0.5, 0.5),
            fer: (0.0, 0.999),
            tolerance: 1e-9,
            max_iterations: 40,
            length: WingedCone::CHORD,
        }
    }

    #[test]
    fn validate_wang_stengel_published_trim() {
        // Wang & Stengel (2000): V = 15 060 ft/s, h = 110 000 ft, γ = 0 trims at
        // α = 0.0315 rad, β = 0.183, δe = −0.0066 rad (three digits). Tolerances: α 2 %,
        // β and δe 10 % (literature §4.1: the exact balance is α 0.0312, β 0.176,
        // δe −0.0070).
        let t = trim_at_speed(&WingedCone, 15_060.0 * FT, 110_000.0 * FT, &settings()).unwrap();
        assert!(t.residual <= 1e-9);
        assert!((t.alpha / 0.0315 - 1.0).abs() < 0.02, "α {}", t.alpha);
        assert!((t.fer / 0.183 - 1.0).abs() < 0.10, "β {}", t.fer);
        assert!(
            (t.elevator / -0.0066 - 1.0).abs() < 0.10,
            "δe {}",
            t.elevator
        );
    }

    #[test]
    fn the_generic_analyses_run_on_it_with_its_own_bounds_and_atmosphere() {
        // A Mach number in the source's own speed-of-sound fit gives the published speed's
        // trim, with the model's trim bounds: the analyses need nothing of the vehicle.
        let h = 110_000.0 * FT;
        let mach = 15_060.0 * FT / WingedCone.speed_of_sound(h).unwrap();
        assert!((mach - 15.0).abs() < 0.01, "Mach {mach}");
        let by_mach = crate::trim::trim(&WingedCone, mach, h).unwrap();
        let by_speed = trim_at_speed(&WingedCone, 15_060.0 * FT, h, &settings()).unwrap();
        assert!((by_mach.alpha - by_speed.alpha).abs() < 1e-9);
        let out = WingedCone
            .outputs(&by_mach.state, &[by_mach.elevator, by_mach.fer])
            .unwrap();
        assert!((out.mach - mach).abs() < 1e-12);
        // Level flight: thrust balances drag to within the flight-path terms.
        assert!(out.lift_to_drag > 1.0 && out.thrust > 0.0);
        let a = crate::linear::analyse(
            &WingedCone,
            &by_mach.state,
            &[by_mach.elevator, by_mach.fer],
        );
        assert_eq!(a.unwrap().modes.len(), 5);
    }

    #[test]
    fn a_flat_earth_cannot_reproduce_it() {
        // The centripetal term carries a third of the weight: without it the trim α is far
        // off (literature §4.1).
        #[derive(Debug)]
        struct Flat;
        impl Model for Flat {
            fn modes(&self) -> usize {
                0
            }
            fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
                let f = WingedCone.forces(x, u)?;
                Ok(equations_of_motion(
                    x,
                    &f,
                    WingedCone::MASS,
                    WingedCone::INERTIA,
                    Gravity::FlatEarth,
                    &[],
                    0.0,
                ))
            }
        }
        let t = trim_at_speed(&Flat, 15_060.0 * FT, 110_000.0 * FT, &settings()).unwrap();
        assert!(t.alpha / 0.0315 - 1.0 > 0.2, "α {}", t.alpha);
    }
}
