//! Isentropic flow of a perfect gas (NACA Report 1135, "Isentropic flow").
//!
//! * `T₀/T = 1 + (γ−1)/2 · M²`
//! * `p₀/p = (T₀/T)^{γ/(γ−1)}`,  `ρ₀/ρ = (T₀/T)^{1/(γ−1)}`
//! * `A/A* = (1/M) [2/(γ+1) · (1 + (γ−1)/2 · M²)]^{(γ+1)/(2(γ−1))}`

use super::{Gas, Regime, check_mach};
use crate::error::{Limit, Result, check};
use crate::scalar::Scalar;
use crate::solve::{lift, newton_bisect};

/// Largest area ratio A/A* the inverse area–Mach relation accepts (Mach ≈ 100 on the
/// supersonic branch for γ = 1.4).
pub const MAX_AREA_RATIO: f64 = 1e12;

impl Gas {
    /// Stagnation-to-static temperature ratio `T₀/T = 1 + (γ−1)/2 · M²`.
    #[inline]
    pub fn total_temperature_ratio<T: Scalar>(&self, mach: T) -> T {
        mach * mach * (0.5 * (self.gamma - 1.0)) + 1.0
    }

    /// Stagnation-to-static pressure ratio `p₀/p = (T₀/T)^{γ/(γ−1)}`.
    #[inline]
    pub fn total_pressure_ratio<T: Scalar>(&self, mach: T) -> T {
        self.total_temperature_ratio(mach)
            .powf(self.gamma / (self.gamma - 1.0))
    }

    /// Stagnation-to-static density ratio `ρ₀/ρ = (T₀/T)^{1/(γ−1)}`.
    #[inline]
    pub fn total_density_ratio<T: Scalar>(&self, mach: T) -> T {
        self.total_temperature_ratio(mach)
            .powf(1.0 / (self.gamma - 1.0))
    }

    /// Area ratio to the sonic throat, `A/A*` (NACA 1135, area–Mach relation).
    ///
    /// # Errors
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) for M < 1e-13 (the ratio is
    /// infinite at 0) or above [`MAX_MACH`](super::MAX_MACH).
    pub fn area_ratio<T: Scalar>(&self, mach: T) -> Result<T> {
        check_mach(mach.re(), 0.0)?;
        Ok(self.area_ratio_unchecked(mach))
    }

    #[inline]
    fn area_ratio_unchecked<T: Scalar>(&self, mach: T) -> T {
        let g = self.gamma;
        let exponent = (g + 1.0) / (2.0 * (g - 1.0));
        (self.total_temperature_ratio(mach) * (2.0 / (g + 1.0))).powf(exponent) / mach
    }

    /// Mach number for a total-to-static pressure ratio `p₀/p ≥ 1` (inverse of
    /// [`Gas::total_pressure_ratio`]).
    ///
    /// # Errors
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) for `p₀/p < 1` or beyond its value
    /// at [`MAX_MACH`](super::MAX_MACH).
    pub fn mach_from_total_pressure_ratio<T: Scalar>(&self, ratio: T) -> Result<T> {
        check(
            "total-to-static pressure ratio p0/p",
            ratio.re(),
            Limit::Within(1.0, self.total_pressure_ratio(super::MAX_MACH)),
        )?;
        let g = self.gamma;
        let t_ratio = ratio.powf((g - 1.0) / g);
        Ok(((t_ratio - 1.0) * (2.0 / (g - 1.0))).sqrt())
    }

    /// Mach number for an area ratio `1 ≤ A/A* ≤ 1e12` ([`MAX_AREA_RATIO`]) on the chosen branch
    /// (inverse area–Mach).
    ///
    /// At `A/A* = 1` both branches give M = 1, where dM/d(A/A*) is infinite: the result
    /// then carries zero derivative parts.
    ///
    /// # Errors
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) for `A/A* < 1` (no isentropic
    /// solution: the duct would choke) or above 1e12.
    pub fn mach_from_area_ratio<T: Scalar>(&self, ratio: T, regime: Regime) -> Result<T> {
        let a = ratio.re();
        // Above 1e12 the supersonic root is past Mach 100 and the subsonic one below
        // Mach 1e-12: no duct of this model, and the log-form root finding loses its bracket.
        check("area ratio A/A*", a, Limit::Within(1.0, MAX_AREA_RATIO))?;
        if a == 1.0 {
            return Ok(T::cst(1.0));
        }
        let target = a.ln();
        // Residual in log form, which is well scaled on both branches.
        let f = |m: f64| {
            let value = self.area_ratio_unchecked(m).ln() - target;
            (value, self.log_area_ratio_slope(m))
        };
        let m = match regime {
            Regime::Subsonic => newton_bisect("subsonic area–Mach", f, 1e-300, 1.0, None, 1e-15)?,
            Regime::Supersonic => {
                let mut hi = 2.0;
                while f(hi).0 < 0.0 {
                    hi *= 2.0;
                }
                newton_bisect("supersonic area–Mach", f, 1.0, hi, None, 1e-15)?
            }
        };
        let slope = self.log_area_ratio_slope(m);
        Ok(lift(m, slope, |m: T| {
            self.area_ratio_unchecked(m).ln() - ratio.ln()
        }))
    }

    /// `d ln(A/A*) / dM = (M² − 1) / (M (1 + (γ−1)/2 · M²))`.
    #[inline]
    fn log_area_ratio_slope(&self, m: f64) -> f64 {
        (m * m - 1.0) / (m * self.total_temperature_ratio(m))
    }

    /// Mach number for a total-to-static temperature ratio `T₀/T ≥ 1`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) for `T₀/T < 1` or beyond its value
    /// at [`MAX_MACH`](super::MAX_MACH).
    pub fn mach_from_total_temperature_ratio<T: Scalar>(&self, ratio: T) -> Result<T> {
        check(
            "total-to-static temperature ratio T0/T",
            ratio.re(),
            Limit::Within(1.0, self.total_temperature_ratio(super::MAX_MACH)),
        )?;
        Ok(((ratio - 1.0) * (2.0 / (self.gamma - 1.0))).sqrt())
    }

    /// Static-pressure ratio `p₂/p₁` of an isentropic change from Mach `m1` to `m2`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) for a negative Mach number.
    pub fn isentropic_pressure_ratio<T: Scalar>(&self, m1: T, m2: T) -> Result<T> {
        check_mach(m1.re(), 0.0)?;
        check_mach(m2.re(), 0.0)?;
        Ok(self.total_pressure_ratio(m1) / self.total_pressure_ratio(m2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual64, first_derivative};

    /// Both branches hold to the cap, and beyond it (and at ∞ or NaN) a typed error, never
    /// an `Ok` that is not finite.
    #[test]
    fn area_ratio_inverse_is_finite_or_refused() {
        let gas = Gas::AIR;
        for regime in [Regime::Subsonic, Regime::Supersonic] {
            let m = gas
                .mach_from_area_ratio(MAX_AREA_RATIO, regime)
                .expect("at the cap");
            assert!(m.is_finite() && m > 0.0);
            let back = gas.area_ratio(m).expect("area ratio");
            assert!(
                (back / MAX_AREA_RATIO - 1.0).abs() < 1e-9,
                "{regime:?}: {back}"
            );
            for bad in [1e300, f64::INFINITY, f64::NAN, 0.5] {
                assert!(gas.mach_from_area_ratio(bad, regime).is_err(), "{bad}");
            }
        }
    }

    #[test]
    fn area_ratio_inverse_derivative_is_the_reciprocal_slope() {
        let gas = Gas::AIR;
        let m = 3.0;
        let a = gas.area_ratio(m).unwrap();
        let (_, dm_da) = first_derivative(
            |a: Dual64| gas.mach_from_area_ratio(a, Regime::Supersonic).unwrap(),
            a,
        );
        let (_, da_dm) = first_derivative(|m: Dual64| gas.area_ratio(m).unwrap(), m);
        assert!((dm_da * da_dm - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sonic_throat_is_finite_on_both_branches() {
        for regime in [Regime::Subsonic, Regime::Supersonic] {
            let m = Gas::AIR
                .mach_from_area_ratio(Dual64::from(1.0).derivative(), regime)
                .unwrap();
            assert_eq!(m.re, 1.0);
            assert!(m.eps.is_finite());
        }
        assert!(
            Gas::AIR
                .mach_from_area_ratio(0.99, Regime::Subsonic)
                .is_err()
        );
    }
}
