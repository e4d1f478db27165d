//! Calorically perfect gas: isentropic flow, shocks, expansions, heat addition, cones.
//!
//! The relations are those of NACA Report 1135, *Equations, Tables, and Charts for
//! Compressible Flow* (Ames Research Staff, 1953), written for any ratio of specific heats
//! γ held by [`Gas`]. Each is generic over [`Scalar`](crate::Scalar) so the vehicle model
//! can differentiate through it; the inverse relations solve in `f64` and lift the root
//! onto the scalar (see `solve`). The Taylor–Maccoll cone solution is `f64` only: it
//! validates the engineering cone formula and is not on a differentiated path.
//!
//! ```
//! use ahv::gas::{Gas, ShockBranch};
//! let shock = Gas::AIR.oblique_shock(2.0_f64, 10f64.to_radians(), ShockBranch::Weak)?;
//! assert!((shock.wave_angle.to_degrees() - 39.3139).abs() < 1e-4); // NACA 1135 chart 2
//! # Ok::<(), ahv::Error>(())
//! ```

mod isentropic;
mod normal_shock;
mod oblique_shock;
mod prandtl_meyer;
mod rayleigh;
mod taylor_maccoll;

pub use isentropic::MAX_AREA_RATIO;
pub use normal_shock::NormalShock;
pub(crate) use oblique_shock::{DETACH_BLEND, DETACH_MARGIN};
pub use oblique_shock::{ObliqueShock, ShockBranch, detachment_weight};
pub use prandtl_meyer::Expansion;
pub use rayleigh::RayleighRatios;
pub use taylor_maccoll::{ConeFlow, MIN_CONE_HALF_ANGLE};

use crate::error::{Limit, Result, check};

/// A calorically perfect gas, fixed by its ratio of specific heats γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gas {
    gamma: f64,
}

/// Which of the two roots of a relation that has a subsonic and a supersonic one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Regime {
    /// The root with M ≤ 1.
    Subsonic,
    /// The root with M ≥ 1.
    Supersonic,
}

impl Gas {
    /// Air as the aerodynamics treats it: γ = 1.4.
    pub const AIR: Gas = Gas { gamma: 1.4 };

    /// A gas with ratio of specific heats `gamma`, which must lie in (1, 5/3].
    ///
    /// # Errors
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) for γ outside (1, 5/3] (5/3 is the
    /// monatomic limit; γ ≤ 1 makes the relations singular).
    pub fn new(gamma: f64) -> Result<Gas> {
        check("ratio of specific heats γ", gamma, Limit::Above(1.0))?;
        check("ratio of specific heats γ", gamma, Limit::AtMost(5.0 / 3.0))?;
        Ok(Gas { gamma })
    }

    /// The ratio of specific heats γ.
    #[inline]
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

impl Default for Gas {
    fn default() -> Self {
        Gas::AIR
    }
}

/// Largest Mach number the gas-dynamic relations accept: far beyond where a perfect gas
/// means anything (Mach 30), short of where their powers of M leave f64.
pub const MAX_MACH: f64 = 1e6;

/// Rejects a Mach number outside [`min`, [`MAX_MACH`]] (or non-finite) with a typed error;
/// a zero `min` means 1e-13 (the relations divide by M; the subsonic root of the largest
/// area ratio, 1e12, is 5.8e-13).
#[inline]
pub(crate) fn check_mach(mach: f64, min: f64) -> Result<()> {
    check(
        "Mach number",
        mach,
        Limit::Within(if min > 0.0 { min } else { 1e-13 }, MAX_MACH),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_validated() {
        assert!(Gas::new(1.0).is_err());
        assert!(Gas::new(1.7).is_err());
        assert!(Gas::new(f64::NAN).is_err());
        assert_eq!(Gas::new(1.4).unwrap(), Gas::AIR);
        assert_eq!(Gas::default().gamma(), 1.4);
    }
}
