//! Rayleigh flow: frictionless constant-area flow with heat addition (NACA Report 1135,
//! "Rayleigh flow"; Anderson, *Modern Compressible Flow*, 3rd ed., §3.8; Heiser & Pratt,
//! *Hypersonic Airbreathing Propulsion*, 1994, ch. 2).
//!
//! Ratios to the sonic (thermally choked) state `*` at the same mass flux and stream thrust:
//! * `p/p* = (1 + γ) / (1 + γM²)`
//! * `T/T* = M² (1 + γ)² / (1 + γM²)²`
//! * `ρ/ρ* = (1 + γM²) / ((1 + γ) M²)`
//! * `T₀/T₀* = (γ+1) M² (2 + (γ−1) M²) / (1 + γM²)²`
//! * `p₀/p₀* = (1 + γ)/(1 + γM²) · [(2 + (γ−1)M²)/(γ+1)]^{γ/(γ−1)}`
//!
//! `T₀/T₀*` rises to 1 at M = 1 from either side: heating drives both subsonic and
//! supersonic flow toward Mach 1, and heat beyond that chokes the duct. On the supersonic
//! branch `T₀/T₀*` falls toward `(γ² − 1)/γ²` as M → ∞.

use super::{Gas, Regime};
use crate::error::{Error, Limit, Result, check};
use crate::scalar::Scalar;
use crate::solve::{lift, newton_bisect};

/// Rayleigh-flow ratios to the sonic state at one Mach number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayleighRatios<T> {
    /// p/p*.
    pub pressure: T,
    /// T/T*.
    pub temperature: T,
    /// ρ/ρ*.
    pub density: T,
    /// T₀/T₀*.
    pub total_temperature: T,
    /// p₀/p₀*.
    pub total_pressure: T,
}

impl Gas {
    /// Rayleigh-flow ratios to the sonic state at Mach `mach` in [1e-6, 1e6] (beyond, the
    /// ratios leave f64: ρ/ρ* ∝ 1/M² and p₀/p₀* ∝ M⁷ for γ = 1.4).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for M outside [1e-6, 1e6].
    pub fn rayleigh<T: Scalar>(&self, mach: T) -> Result<RayleighRatios<T>> {
        check("Mach number", mach.re(), Limit::Within(1e-6, 1e6))?;
        let g = self.gamma;
        let m2 = mach * mach;
        let d = m2 * g + 1.0;
        let pressure = d.recip() * (1.0 + g);
        Ok(RayleighRatios {
            pressure,
            temperature: pressure * pressure * m2,
            density: d / (m2 * (1.0 + g)),
            total_temperature: self.rayleigh_total_temperature(mach),
            total_pressure: pressure * ((m2 * (g - 1.0) + 2.0) / (g + 1.0)).powf(g / (g - 1.0)),
        })
    }

    /// `T₀/T₀*(M)` of Rayleigh flow.
    #[inline]
    fn rayleigh_total_temperature<T: Scalar>(&self, mach: T) -> T {
        let g = self.gamma;
        let m2 = mach * mach;
        let d = m2 * g + 1.0;
        m2 * (g + 1.0) * (m2 * (g - 1.0) + 2.0) / (d * d)
    }

    /// `d(T₀/T₀*)/dM = 4(γ+1) M (1 − M²) / (1 + γM²)³`.
    #[inline]
    fn rayleigh_total_temperature_slope(&self, m: f64) -> f64 {
        let g = self.gamma;
        4.0 * (g + 1.0) * m * (1.0 - m * m) / (1.0 + g * m * m).powi(3)
    }

    /// The Mach number with `T₀/T₀* = ratio` on the chosen branch.
    ///
    /// At `ratio = 1` both branches give M = 1, with zero derivative parts (dM/d ratio is
    /// infinite there).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for a ratio outside (0, 1] on the subsonic branch or outside
    /// ((γ²−1)/γ², 1] on the supersonic one.
    pub fn mach_from_rayleigh_total_temperature<T: Scalar>(
        &self,
        ratio: T,
        regime: Regime,
    ) -> Result<T> {
        let r = ratio.re();
        let g = self.gamma;
        let (quantity, low) = match regime {
            Regime::Subsonic => ("subsonic Rayleigh ratio T0/T0*", 0.0),
            Regime::Supersonic => ("supersonic Rayleigh ratio T0/T0*", (g * g - 1.0) / (g * g)),
        };
        check(quantity, r, Limit::Above(low))?;
        check(quantity, r, Limit::AtMost(1.0))?;
        if r == 1.0 {
            return Ok(T::cst(1.0));
        }
        let f = |m: f64| {
            (
                self.rayleigh_total_temperature(m) - r,
                self.rayleigh_total_temperature_slope(m),
            )
        };
        let m = match regime {
            Regime::Subsonic => newton_bisect("subsonic Rayleigh", f, 0.0, 1.0, None, 1e-15)?,
            Regime::Supersonic => {
                let mut hi = 2.0;
                while f(hi).0 > 0.0 {
                    hi *= 2.0;
                    if hi > 1e15 {
                        return Err(Error::OutOfRange {
                            quantity,
                            value: r,
                            limit: Limit::Above(self.rayleigh_total_temperature(1e15)),
                        });
                    }
                }
                newton_bisect("supersonic Rayleigh", f, 1.0, hi, None, 1e-15)?
            }
        };
        Ok(lift(m, self.rayleigh_total_temperature_slope(m), |m: T| {
            self.rayleigh_total_temperature(m) - ratio
        }))
    }

    /// Exit Mach number of a constant-area duct entered at Mach `mach` whose total
    /// temperature is raised by the factor `tt_ratio` = T₀₂/T₀₁ ≥ 1, staying on the entry
    /// branch (no shock in the duct).
    ///
    /// # Errors
    /// [`Error::ThermalChoking`] when `tt_ratio` exceeds `1/(T₀/T₀*)(M₁)`, the heat that
    /// brings the exit to Mach 1; [`Error::OutOfRange`] for M₁ ≤ 0 or `tt_ratio` < 1.
    pub fn rayleigh_heat_addition<T: Scalar>(&self, mach: T, tt_ratio: T) -> Result<T> {
        let m1 = mach.re();
        check("Mach number", m1, Limit::Within(1e-6, 1e6))?;
        check(
            "total-temperature ratio Tt2/Tt1",
            tt_ratio.re(),
            Limit::AtLeast(1.0),
        )?;
        let entry = self.rayleigh_total_temperature(mach);
        let max_ratio = 1.0 / entry.re();
        if tt_ratio.re() > max_ratio {
            return Err(Error::ThermalChoking {
                mach: m1,
                ratio: tt_ratio.re(),
                max_ratio,
            });
        }
        let regime = if m1 < 1.0 {
            Regime::Subsonic
        } else {
            Regime::Supersonic
        };
        // Round-off can push entry·ratio a hair above 1 at the choking limit.
        let exit = entry * tt_ratio;
        let exit = if exit.re() > 1.0 { T::cst(1.0) } else { exit };
        self.mach_from_rayleigh_total_temperature(exit, regime)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_carries_the_exact_derivative() {
        use num_dual::{Dual64, first_derivative};
        let gas = Gas::AIR;
        for (m, regime) in [(0.4, Regime::Subsonic), (2.5, Regime::Supersonic)] {
            let r = gas.rayleigh(m).unwrap().total_temperature;
            let (_, dm_dr) = first_derivative(
                |r: Dual64| gas.mach_from_rayleigh_total_temperature(r, regime).unwrap(),
                r,
            );
            let (_, dr_dm) =
                first_derivative(|m: Dual64| gas.rayleigh(m).unwrap().total_temperature, m);
            assert!((dm_dr * dr_dm - 1.0).abs() < 1e-12, "M {m}");
        }
    }

    #[test]
    fn the_sonic_state_has_unit_ratios() {
        let r = Gas::AIR.rayleigh(1.0_f64).unwrap();
        for x in [
            r.pressure,
            r.temperature,
            r.density,
            r.total_temperature,
            r.total_pressure,
        ] {
            assert!((x - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn heating_at_the_choking_limit_gives_exactly_mach_one() {
        let gas = Gas::AIR;
        for m1 in [0.3, 2.5, 4.0] {
            let limit = 1.0 / gas.rayleigh(m1).unwrap().total_temperature;
            assert_eq!(gas.rayleigh_heat_addition(m1, limit).unwrap(), 1.0);
            assert!(matches!(
                gas.rayleigh_heat_addition(m1, limit * (1.0 + 1e-9)),
                Err(Error::ThermalChoking { .. })
            ));
        }
    }

    #[test]
    fn heating_drives_supersonic_flow_down_and_subsonic_flow_up() {
        let gas = Gas::AIR;
        assert!(gas.rayleigh_heat_addition(3.0, 1.2).unwrap() < 3.0);
        assert!(gas.rayleigh_heat_addition(0.3, 1.2).unwrap() > 0.3);
        assert!((gas.rayleigh_heat_addition(3.0_f64, 1.0).unwrap() - 3.0).abs() < 1e-12);
    }
}
