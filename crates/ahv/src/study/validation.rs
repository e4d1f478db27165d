//! The surface-pressure laws against exact inviscid theory — the place of the paper's CFD
//! comparison (Fig. 9): wedges against the exact oblique shock, cones against
//! Taylor–Maccoll, each at Mach 6–12 and 5–15°.

use serde::Serialize;

use crate::aero::pressure::{DahlemBuckK, dahlem_buck, tangent_cone, tangent_cone_edwards};
use crate::error::Result;
use crate::gas::{Gas, ShockBranch};

/// One comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// `"wedge"` or `"cone"`.
    pub body: &'static str,
    /// The approximate law.
    pub method: &'static str,
    /// Mach number.
    pub mach: f64,
    /// Wedge or cone half-angle (rad).
    #[serde(rename = "angle_deg", serialize_with = "crate::study::deg")]
    pub angle: f64,
    /// The law's Cp.
    pub cp: f64,
    /// The exact Cp.
    pub exact_cp: f64,
    /// 100 (Cp/Cp_exact − 1).
    pub error_percent: f64,
}

/// Every comparison, Mach slowest.
///
/// # Errors
/// None in practice: every case is inside the exact solutions' validity.
pub fn pressure_laws() -> Result<Vec<Comparison>> {
    let g = Gas::AIR;
    let mut out = vec![];
    let row = |body, method, mach, d: f64, cp: f64, exact: f64| Comparison {
        body,
        method,
        mach,
        angle: d,
        cp,
        exact_cp: exact,
        error_percent: 100.0 * (cp / exact - 1.0),
    };
    for mach in [6.0, 8.0, 10.0, 12.0] {
        let q = 0.5 * g.gamma() * mach * mach;
        for deg in [5.0f64, 10.0, 15.0] {
            let d = deg.to_radians();
            let s = g.oblique_shock(mach, d, ShockBranch::Weak)?;
            let exact = (s.pressure_ratio - 1.0) / q;
            let cp = dahlem_buck(d, mach, DahlemBuckK::Newtonian);
            out.push(row("wedge", "Dahlem–Buck (S/HABP)", mach, d, cp, exact));
        }
        for deg in [5.0f64, 10.0, 15.0] {
            let d = deg.to_radians();
            let exact = g.cone(mach, d)?.pressure_coefficient;
            out.push(row(
                "cone",
                "Edwards tangent cone",
                mach,
                d,
                tangent_cone_edwards(d, mach),
                exact,
            ));
            out.push(row(
                "cone",
                "Linnell–Bailey (eq. 8)",
                mach,
                d,
                tangent_cone(d, mach),
                exact,
            ));
        }
    }
    Ok(out)
}
