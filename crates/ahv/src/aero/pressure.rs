//! Panel pressure-coefficient methods (paper eq. 1–9 in the standard forms of
//! `docs/aero.md`, and the exact and Newtonian methods that validate them).
//!
//! Every function takes the impact angle δ (rad; δ > 0 windward, δ < 0 leeward) and the
//! freestream Mach number, is generic over the scalar, and returns Cp. Windward methods give
//! 0 for δ ≤ 0 and leeward methods 0 for δ ≥ 0. The named functions are the laws as
//! published (with their own switches made C¹, see each); [`cp`], which the aerodynamic
//! model uses, joins every approximate law to Busemann's second-order theory near δ = 0
//! ([`busemann`]), so that a panel's Cp is C¹ through δ = 0 whichever pair is chosen: value
//! 0 and slope 2/√(M² − 1) on both sides.

use crate::description::PressureMethod;
use crate::gas::detachment_weight;
use crate::gas::{Gas, ShockBranch};
use crate::scalar::{Scalar, smooth_max, smooth_min, smootherstep, smoothstep};

/// Which K(δ) Dahlem–Buck uses above 22.5° (paper eq. 2, 4–6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum DahlemBuckK {
    /// K = 2, the S/HABP Mark IV form (continuous at 22.5° by itself).
    Newtonian,
    /// The paper's eq. 4 (body, δ⁴ sign corrected), eq. 5 (wings) or eq. 6 (control
    /// surfaces), δ in degrees, clamped to [1.7, 2.4].
    PaperBody,
    /// Paper eq. 5.
    PaperWing,
    /// Paper eq. 6.
    PaperControl,
}

/// Degrees per radian.
const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;
/// Width of the blend from K = 2 to a K(δ) fit above 22.5° (rad): 5°.
const K_BLEND: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Regularisation angle δ₀ of the Dahlem–Buck Mach correction η (rad): 0.5°.
const ETA_FLOOR: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// sin δ_b of the band |δ| < δ_b = 2° in which the approximate laws are joined to
/// Busemann's theory ([`cp`]).
pub(crate) const CORE_SIN: f64 = 0.034_899_496_702_500_97; // sin 2°
/// Half-width of the C¹ limiter of the Dahlem–Buck bracket at 5 (bracket units).
pub(crate) const BRACKET_EPS: f64 = 0.25;
/// Half-width of the C¹ limiter of the K(δ) fits to [1.7, 2.4].
pub(crate) const K_EPS: f64 = 0.05;
/// Half-width of the C¹ vacuum limiter of eq. 7, as a fraction of |Cp_vac|.
pub(crate) const VACUUM_EPS: f64 = 0.01;

/// The S/HABP Mach-correction coefficients `(a, n)` of η = 1 + a δ_deg^n (paper eq. 3,
/// literature §1.1), `a` faded to 0 over Mach 19–20 by a smoothstep so that η reaches S/HABP's
/// η = 1 above Mach 20 continuously (a(20) ≈ 0.017 would leave a step).
pub(crate) fn eta_coefficients<T: Scalar>(mach: T) -> (T, T) {
    let pi = std::f64::consts::PI;
    let ln_m = mach.ln();
    let a = -mach * 0.3 + 6.0 + ((ln_m - 0.588) * (pi / 1.2)).sin();
    let n = -((ln_m - 0.916) * (pi / 3.29)).sin() * 0.5 - 1.15;
    let fade = T::cst(1.0) - smoothstep(mach - 19.0);
    (a * fade, n)
}

/// Busemann's second-order thin-airfoil pressure coefficient for a turning δ (compression
/// δ > 0, expansion δ < 0): `Cp = C₁δ + C₂δ²`, `C₁ = 2/√(M² − 1)`,
/// `C₂ = [(γ + 1)M⁴ − 4(M² − 1)] / [2(M² − 1)²]` (Busemann 1935; Anderson, *Modern
/// Compressible Flow*, 3rd ed., §9.7; Liepmann & Roshko, *Elements of Gasdynamics*, §4.11).
/// Exact oblique-shock and Prandtl–Meyer pressures agree with it to O(δ³). Written in
/// `s = sin δ`, which has the same value and slope at 0.
pub fn busemann<T: Scalar>(gas: Gas, s: T, mach: T) -> T {
    let m2 = mach * mach;
    let b2 = m2 - 1.0;
    let c1 = b2.sqrt().recip() * 2.0;
    let c2 = (m2 * m2 * (gas.gamma() + 1.0) - b2 * 4.0) / (b2 * b2 * 2.0);
    s * (c1 + c2 * s)
}

/// Whether [`cp`] joins `method` to Busemann's theory near δ = 0: every method but the exact
/// tangent wedge and Prandtl–Meyer expansion, whose slope at 0 is already 2/√(M² − 1).
pub fn joined_near_zero(method: PressureMethod) -> bool {
    !matches!(
        method,
        PressureMethod::TangentWedge | PressureMethod::PrandtlMeyer
    )
}

/// Vacuum pressure coefficient `−2/(γM²)`.
#[inline]
pub fn vacuum<T: Scalar>(gas: Gas, mach: T) -> T {
    -(mach * mach * gas.gamma()).recip() * 2.0
}

/// Newtonian `Cp = 2 sin²δ` for δ > 0.
pub fn newtonian<T: Scalar>(delta: T) -> T {
    if delta.re() <= 0.0 {
        return T::cst(0.0);
    }
    let s = delta.sin();
    s * s * 2.0
}

/// Stagnation Cp behind a normal shock (Rayleigh pitot formula), the Cp_max of modified
/// Newtonian: `Cp_max = (p₀₂/p∞ − 1)·2/(γM²)`, with
/// `p₀₂/p∞ = [(γ+1)²M²/(4γM² − 2(γ−1))]^{γ/(γ−1)} · (1 − γ + 2γM²)/(γ+1)` (NACA 1135).
pub fn stagnation_cp<T: Scalar>(gas: Gas, mach: T) -> T {
    let g = gas.gamma();
    let m2 = mach * mach;
    let a = (m2 * (g + 1.0) * (g + 1.0) / (m2 * (4.0 * g) - 2.0 * (g - 1.0))).powf(g / (g - 1.0));
    let ratio = a * (m2 * (2.0 * g) + (1.0 - g)) / (g + 1.0);
    (ratio - 1.0) * 2.0 / (m2 * g)
}

/// Modified Newtonian `Cp = Cp_max sin²δ` for δ > 0 (Lees).
pub fn modified_newtonian<T: Scalar>(gas: Gas, delta: T, mach: T) -> T {
    if delta.re() <= 0.0 {
        return T::cst(0.0);
    }
    let s = delta.sin();
    s * s * stagnation_cp(gas, mach)
}

/// Dahlem–Buck with the S/HABP Mach correction (paper eq. 1–3; literature §1.1):
/// `Cp = η · Cp_DB`, `Cp_DB = [1/sin^{3/4}(4δ) + 1] sin²δ` for δ ≤ 22.5° (bracket clamped
/// to [2, 5] as in S/HABP), `K sin²δ` above; `η = 1 + a(M) δ_deg^{n(M)}` with
/// `a = 6 − 0.3M + sin(π(ln M − 0.588)/1.2)`, `n = −1.15 − 0.5 sin(π(ln M − 0.916)/3.29)`,
/// η = 1 for M > 20 (reached by fading `a` out over Mach 19–20), η evaluated at
/// √(δ² + δ₀²) with δ₀ = 0.5° so that Cp is smooth at δ = 0 (η itself diverges there). The
/// bracket limit 5 is a C¹ limiter ([`smooth_min`], ±0.25). The bracket is 2 with zero slope
/// at 22.5°, so the switch to K = 2 is C¹; a K(δ) fit is blended in from K = 2 over
/// 22.5°–27.5° by a smoothstep (C¹ too).
pub fn dahlem_buck<T: Scalar>(delta: T, mach: T, k: DahlemBuckK) -> T {
    if delta.re() <= 0.0 {
        return T::cst(0.0);
    }
    let switch = std::f64::consts::PI / 8.0;
    let s = delta.sin();
    let bracket = if delta.re() <= switch {
        let b = (delta * 4.0).sin().powf(0.75).recip() + 1.0;
        smooth_min(b, T::cst(5.0), T::cst(BRACKET_EPS))
    } else {
        let w = smoothstep((delta - switch) / K_BLEND);
        let fit = k_fit(delta * RAD_TO_DEG, k);
        (fit - 2.0) * w + 2.0
    };
    let cp_db = bracket * s * s;
    if mach.re() > 20.0 {
        return cp_db;
    }
    let (a, n) = eta_coefficients(mach);
    // η ~ δⁿ with n ≈ −1.5 diverges at δ = 0 and would make dCp/dδ infinite there:
    // evaluate it at √(δ² + δ₀²), δ₀ = 0.5° (docs/aero.md), which makes Cp smooth at 0.
    let d_eff = (delta * delta + ETA_FLOOR * ETA_FLOOR).sqrt() * RAD_TO_DEG;
    let eta = a * d_eff.powd(n) + 1.0;
    eta * cp_db
}

/// K(δ°) of paper eq. 4–6 (eq. 4 with −2.917e-7 δ⁴, docs/aero.md), limited to [1.7, 2.4] by
/// C¹ limiters (±0.05).
fn k_fit<T: Scalar>(d: T, k: DahlemBuckK) -> T {
    let c: [f64; 5] = match k {
        DahlemBuckK::Newtonian => return T::cst(2.0),
        DahlemBuckK::PaperBody => [2.38, 0.03792, -0.002521, 0.000_045_83, -2.917e-7],
        DahlemBuckK::PaperWing => [3.24, -0.08867, 0.002775, -4.333e-5, 2.5e-7],
        DahlemBuckK::PaperControl => [1.15, 0.004179, 0.000_995_8, -4.166e-6, 4.166e-8],
    };
    let v = (((d * c[4] + c[3]) * d + c[2]) * d + c[1]) * d + c[0];
    let eps = T::cst(K_EPS);
    smooth_max(smooth_min(v, T::cst(2.4), eps), T::cst(1.7), eps)
}

/// Linnell–Bailey empirical tangent cone (paper eq. 8; literature §1.3):
/// `Cp = 4 sin²δ (2.5 + 8β sinδ)/(1 + 16β sinδ)`, β = √(M² − 1), for δ > 0.
pub fn tangent_cone<T: Scalar>(delta: T, mach: T) -> T {
    if delta.re() <= 0.0 {
        return T::cst(0.0);
    }
    let s = delta.sin();
    let bs = (mach * mach - 1.0).sqrt() * s;
    s * s * 4.0 * (bs * 8.0 + 2.5) / (bs * 16.0 + 1.0)
}

/// Edwards' empirical tangent cone (NASA TP-1539 appendix, as in S/HABP/PDAS; literature
/// §1.3): `Mₙ = (0.87M − 0.544) sinδ + 0.53`, `Cp = 48 Mₙ² sin²δ / (23 Mₙ² − 5)`, δ > 0.
pub fn tangent_cone_edwards<T: Scalar>(delta: T, mach: T) -> T {
    if delta.re() <= 0.0 {
        return T::cst(0.0);
    }
    let s = delta.sin();
    let mn = (mach * 0.87 - 0.544) * s + 0.53;
    let mn2 = mn * mn;
    mn2 * s * s * 48.0 / (mn2 * 23.0 - 5.0)
}

/// Hypersonic small-disturbance leeward expansion (paper eq. 7; literature §1.4):
/// `Cp = −(γ+1)/2 · δ² {√(1 + [4/((γ+1)Mδ)]²) − 1}` for δ < 0, limited below at the vacuum
/// value −2/(γM²) by a C¹ limiter ([`smooth_max`], ±1 % of the vacuum value; eq. 7
/// undershoots vacuum for large Mδ).
pub fn prandtl_meyer_fit<T: Scalar>(gas: Gas, delta: T, mach: T) -> T {
    if delta.re() >= 0.0 {
        return T::cst(0.0);
    }
    let g = gas.gamma();
    let d = -delta;
    // δ²(√(1 + (k/δ)²) − 1) = δ√(k² + δ²) − δ² with k = 4/((γ+1)M): no overflow as δ → 0.
    let k = (mach * (g + 1.0)).recip() * 4.0;
    let cp = -(d * (k * k + d * d).sqrt() - d * d) * (0.5 * (g + 1.0));
    let vac = vacuum(gas, mach);
    smooth_max(cp, vac, -vac * VACUUM_EPS)
}

/// Hypersonic shock-expansion leeward formula (paper eq. 9; literature §1.5):
/// `Cp = 2/(γM²) [(1 + (γ−1)/2 · M sinδ)^{2γ/(γ−1)} − 1]` for δ < 0, the base of the power
/// clamped at 0 (vacuum), which the formula reaches continuously.
pub fn shock_expansion<T: Scalar>(gas: Gas, delta: T, mach: T) -> T {
    if delta.re() >= 0.0 {
        return T::cst(0.0);
    }
    let g = gas.gamma();
    let base = mach * delta.sin() * (0.5 * (g - 1.0)) + 1.0;
    if base.re() <= 0.0 {
        return vacuum(gas, mach);
    }
    (base.powf(2.0 * g / (g - 1.0)) - 1.0) * 2.0 / (mach * mach * g)
}

/// Tangent wedge by the exact weak oblique shock: `Cp = (p₂/p∞ − 1)·2/(γM²)` for δ > 0.
/// Over θ_max(M) − 1.25° … θ_max − 0.25° it is blended (`detachment_weight`) into
/// modified Newtonian, which it is from there on; the second value is `true` where the shock is detached or blended.
pub fn tangent_wedge<T: Scalar>(gas: Gas, delta: T, mach: T) -> (T, bool) {
    if delta.re() <= 0.0 {
        return (T::cst(0.0), false);
    }
    let q = (mach * mach * gas.gamma()).recip() * 2.0;
    let Ok((theta_max, _)) = gas.max_deflection(mach) else {
        return (modified_newtonian(gas, delta, mach), true);
    };
    let w = detachment_weight(delta, theta_max);
    if w.re() >= 1.0 {
        return (modified_newtonian(gas, delta, mach), true);
    }
    let wedge = match gas.oblique_shock(mach, delta, ShockBranch::Weak) {
        Ok(s) => (s.pressure_ratio - 1.0) * q,
        Err(_) => return (modified_newtonian(gas, delta, mach), true),
    };
    if w.re() <= 0.0 {
        (wedge, false)
    } else {
        (
            wedge + (modified_newtonian(gas, delta, mach) - wedge) * w,
            true,
        )
    }
}

/// Exact Prandtl–Meyer expansion from the freestream by |δ| for δ < 0; vacuum beyond the
/// largest possible turning (reached continuously).
pub fn prandtl_meyer<T: Scalar>(gas: Gas, delta: T, mach: T) -> T {
    if delta.re() >= 0.0 {
        return T::cst(0.0);
    }
    match gas.expansion(mach, -delta) {
        Ok(e) => (e.pressure_ratio - 1.0) * 2.0 / (mach * mach * gas.gamma()),
        Err(_) => vacuum(gas, mach),
    }
}

/// Cp of a panel with impact angle `delta` under `method` (its windward method for δ ≥ 0,
/// its leeward one for δ < 0); `k` is the Dahlem–Buck K for this panel. The flag is set
/// where the tangent wedge fell back to modified Newtonian.
///
/// For |δ| < δ_b = 2° an approximate law ([`joined_near_zero`]) is joined to Busemann's
/// theory: `Cp = Cp_B + w (Cp_law − Cp_B)`, `w = smootherstep(|sin δ| / sin δ_b)`. At δ = 0
/// every method then has value 0 and slope 2/√(M² − 1) from either side (the exact value of
/// linearised theory), so the windward/leeward switch is C¹; at δ_b the law takes over with
/// value, slope and curvature (w = 1, w′ = w″ = 0). Published laws differ there: Dahlem–Buck and the cone
/// and Newtonian laws have slope 0 at δ = 0, eq. 7 and eq. 9 have 2/M.
pub fn cp<T: Scalar>(
    method: PressureMethod,
    gas: Gas,
    delta: T,
    mach: T,
    k: DahlemBuckK,
) -> (T, bool) {
    let (value, detached) = law(method, gas, delta, mach, k);
    let s = delta.sin();
    let a = s.re().abs() / CORE_SIN;
    if a >= 1.0 || (!joined_near_zero(method) && a > 0.0) {
        return (value, detached);
    }
    // At δ = 0 exactly the laws return a constant 0: the core carries the slope there.
    let core = busemann(gas, s, mach);
    let magnitude = if s.re() >= 0.0 { s } else { -s };
    let w = smootherstep(magnitude / CORE_SIN);
    (core + (value - core) * w, detached)
}

/// Cp of `method` as published (no join near δ = 0); see [`cp`].
pub fn law<T: Scalar>(
    method: PressureMethod,
    gas: Gas,
    delta: T,
    mach: T,
    k: DahlemBuckK,
) -> (T, bool) {
    let plain = |v: T| (v, false);
    match method {
        PressureMethod::DahlemBuck => plain(dahlem_buck(delta, mach, k)),
        PressureMethod::PrandtlMeyerFit => plain(prandtl_meyer_fit(gas, delta, mach)),
        PressureMethod::TangentCone => plain(tangent_cone(delta, mach)),
        PressureMethod::TangentConeEdwards => plain(tangent_cone_edwards(delta, mach)),
        PressureMethod::ShockExpansion => plain(shock_expansion(gas, delta, mach)),
        PressureMethod::Newtonian => plain(newtonian(delta)),
        PressureMethod::ModifiedNewtonian => plain(modified_newtonian(gas, delta, mach)),
        PressureMethod::TangentWedge => tangent_wedge(gas, delta, mach),
        PressureMethod::PrandtlMeyer => plain(prandtl_meyer(gas, delta, mach)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual64, DualNum, first_derivative};

    const AIR: Gas = Gas::AIR;
    fn deg(d: f64) -> f64 {
        d.to_radians()
    }

    /// literature.md §1.1 oracle table: η·Cp_DB at M = 8 (η 1.222 at 5°, 1.073 at 10°,
    /// 1.024 at 20°) times Cp_DB (0.0246, 0.0722, 0.2353); 0.5 % (the table is rounded).
    #[test]
    fn dahlem_buck_matches_the_s_habp_table() {
        for (d, eta, cp_db) in [
            (5.0, 1.222, 0.0246),
            (10.0, 1.073, 0.0722),
            (20.0, 1.024, 0.2353),
        ] {
            let cp = dahlem_buck(deg(d), 8.0, DahlemBuckK::Newtonian);
            assert!((cp / (eta * cp_db) - 1.0).abs() < 5e-3, "{d}°: {cp}");
        }
        // At and above 22.5° with K = 2: η·2 sin²δ.
        let cp = dahlem_buck(deg(45.0), 20.5, DahlemBuckK::Newtonian);
        assert!((cp - 1.0).abs() < 1e-12);
    }

    /// literature.md §1.4–1.5 oracle tables at M = 8 (3 digits).
    #[test]
    fn leeward_formulas_match_the_literature_tables() {
        for (d, eq7, eq9, exact) in [
            (2.0, -0.00739, -0.00739, -0.00745),
            (5.0, -0.01451, -0.01452, -0.01464),
            (10.0, -0.02037, -0.02003, -0.02016),
            (15.0, -0.02232_f64.max(-0.02286), -0.02179, -0.02187),
        ] {
            let m = 8.0;
            assert!(
                (prandtl_meyer_fit(AIR, -deg(d), m) / eq7 - 1.0).abs() < 2e-3,
                "eq7 {d}"
            );
            assert!(
                (shock_expansion(AIR, -deg(d), m) / eq9 - 1.0).abs() < 2e-3,
                "eq9 {d}"
            );
            assert!(
                (prandtl_meyer(AIR, -deg(d), m) / exact - 1.0).abs() < 2e-3,
                "PM {d}"
            );
        }
        // eq. 7 below vacuum at 20° is limited there.
        assert_eq!(prandtl_meyer_fit(AIR, -deg(20.0), 8.0), vacuum(AIR, 8.0));
    }

    /// literature.md §1.5 compression table at M = 8: exact wedge, Linnell–Bailey cone.
    #[test]
    fn windward_formulas_match_the_literature_tables() {
        for (d, wedge, cone) in [
            (5.0, 0.0330, 0.0202),
            (10.0, 0.0934, 0.0708),
            (20.0, 0.3085, 0.2550),
        ] {
            let (tw, detached) = tangent_wedge(AIR, deg(d), 8.0);
            assert!(
                !detached && (tw / wedge - 1.0).abs() < 2e-3,
                "wedge {d}: {tw}"
            );
            assert!(
                (tangent_cone(deg(d), 8.0) / cone - 1.0).abs() < 2e-3,
                "cone {d}"
            );
        }
        // Modified Newtonian Cp_max 1.818, 1.827, 1.832, 1.834 at M 6, 8, 10, 12.
        for (m, cpmax) in [(6.0_f64, 1.818), (8.0, 1.827), (10.0, 1.832), (12.0, 1.834)] {
            assert!((stagnation_cp(AIR, m) - cpmax).abs() < 1e-3, "M {m}");
        }
    }

    #[test]
    fn every_method_is_continuous_through_its_switches() {
        let methods = ALL;
        let (theta_max, _) = AIR.max_deflection(6.0_f64).unwrap();
        let switches = [
            0.0,
            deg(22.5),
            deg(27.5),
            theta_max - deg(1.25),
            theta_max - deg(0.25),
            -deg(60.0),
        ];
        for m in methods {
            for k in [
                DahlemBuckK::Newtonian,
                DahlemBuckK::PaperBody,
                DahlemBuckK::PaperControl,
            ] {
                for &s in &switches {
                    let (a, _) = cp(m, AIR, s - 1e-9, 6.0, k);
                    let (b, _) = cp(m, AIR, s + 1e-9, 6.0, k);
                    assert!(
                        (a - b).abs() < 1e-6,
                        "{m:?} {k:?} at {}°: {a} vs {b}",
                        s.to_degrees()
                    );
                }
            }
        }
    }

    const ALL: [PressureMethod; 9] = [
        PressureMethod::DahlemBuck,
        PressureMethod::PrandtlMeyerFit,
        PressureMethod::TangentCone,
        PressureMethod::TangentConeEdwards,
        PressureMethod::ShockExpansion,
        PressureMethod::Newtonian,
        PressureMethod::ModifiedNewtonian,
        PressureMethod::TangentWedge,
        PressureMethod::PrandtlMeyer,
    ];

    fn value_and_slope(m: PressureMethod, k: DahlemBuckK, d: f64, mach: f64) -> (f64, f64) {
        first_derivative(|x: Dual64| cp(m, AIR, x, Dual64::from(mach), k).0, d)
    }

    /// Every method, at δ = 0 from either side: value 0 and slope 2/√(M² − 1), so any
    /// windward/leeward pair is C¹ through the switch.
    #[test]
    fn every_method_has_the_linear_theory_slope_at_zero() {
        for m in ALL {
            for mach in [1.5, 4.0, 8.0, 14.0, 25.0] {
                let c1 = 2.0 / (mach * mach - 1.0_f64).sqrt();
                let k = DahlemBuckK::PaperBody;
                let (v, s) = value_and_slope(m, k, 0.0, mach);
                assert_eq!(v, 0.0, "{m:?}");
                assert!((s / c1 - 1.0).abs() < 1e-12, "{m:?} M{mach}: {s} vs {c1}");
                // On the method's own side, 1e-4 rad from the switch, the slope is still
                // Busemann's to 1e-4 (Dahlem–Buck's own slope there is ~0, eq. 7's 2/M).
                let d = side_of(m) * 1e-4;
                let (_, s) = value_and_slope(m, k, d, mach);
                let (_, core) =
                    first_derivative(|x: Dual64| busemann(AIR, x.sin(), Dual64::from(mach)), d);
                assert!(
                    (s / core - 1.0).abs() < 1e-4,
                    "{m:?} M{mach} next to 0: {s} vs {core}"
                );
            }
        }
    }

    /// Hunts corners and wrong derivatives of `f` on [lo, hi]: the range is cut into `n`
    /// intervals; at each midpoint the exact slope (dual numbers) must match a central
    /// difference (step 1e-7) to 1e-6 (|slope| + `scale`); then the half whose end slopes
    /// differ more is kept, 30 times over. A slope jump J survives every halving, a smooth
    /// slope's difference shrinks with the width (1e-9 of the interval at the end). Required
    /// at the end: value jump (beyond the slope's share) ≤ 1e-10, slope difference ≤ 1e-6 (|slope| + `scale`).
    fn hunt(
        f: impl Fn(Dual64) -> Dual64,
        lo: f64,
        hi: f64,
        n: usize,
        scale: f64,
    ) -> Result<(), String> {
        let at = |x: f64| {
            let v = f(Dual64::from(x).derivative());
            (v.re, v.eps)
        };
        let width = (hi - lo) / n as f64;
        for i in 0..n {
            let (mut a, mut b) = (lo + i as f64 * width, lo + (i + 1) as f64 * width);
            let mid = 0.5 * (a + b);
            let h = 1e-7 * mid.abs().max(1.0);
            let fd = (at(mid + h).0 - at(mid - h).0) / (2.0 * h);
            let exact = at(mid).1;
            if (fd - exact).abs() > 1e-6 * (exact.abs() + scale) {
                return Err(format!("slope at {mid}: exact {exact}, differences {fd}"));
            }
            let (mut fa, mut fb) = (at(a), at(b));
            for _ in 0..30 {
                let mid = 0.5 * (a + b);
                let fm = at(mid);
                if (fm.1 - fa.1).abs() >= (fb.1 - fm.1).abs() {
                    (b, fb) = (mid, fm);
                } else {
                    (a, fa) = (mid, fm);
                }
            }
            if (fb.0 - fa.0 - fa.1 * (b - a)).abs() > 1e-10
                || (fb.1 - fa.1).abs() > 1e-6 * (fa.1.abs() + scale)
            {
                return Err(format!(
                    "corner at {a}: value {} → {}, slope {} → {}",
                    fa.0, fb.0, fa.1, fb.1
                ));
            }
        }
        Ok(())
    }

    fn ks_of(m: PressureMethod) -> &'static [DahlemBuckK] {
        if m == PressureMethod::DahlemBuck {
            &[
                DahlemBuckK::Newtonian,
                DahlemBuckK::PaperBody,
                DahlemBuckK::PaperWing,
                DahlemBuckK::PaperControl,
            ]
        } else {
            &[DahlemBuckK::Newtonian]
        }
    }

    fn side_of(m: PressureMethod) -> f64 {
        if matches!(
            m,
            PressureMethod::PrandtlMeyerFit
                | PressureMethod::ShockExpansion
                | PressureMethod::PrandtlMeyer
        ) {
            -1.0
        } else {
            1.0
        }
    }

    /// C¹ in δ on each side up to 86° (1 500 intervals per side), exact slopes right.
    #[test]
    fn every_method_is_c1_in_the_impact_angle() {
        for m in ALL {
            let sign = side_of(m);
            for &k in ks_of(m) {
                for mach in [4.0, 8.0, 19.5, 21.0] {
                    let c1 = 2.0 / (mach * mach - 1.0_f64).sqrt();
                    let f = |d: Dual64| cp(m, AIR, d * sign, Dual64::from(mach), k).0;
                    hunt(f, 0.0, deg(86.0), 1500, c1)
                        .unwrap_or_else(|e| panic!("{m:?} {k:?} M{mach}: {e}"));
                }
            }
        }
    }

    /// C¹ in Mach (1.5–25) at impact angles across every law's range, exact slopes right
    /// (Mach enters through η, β, Cp_max, θ_max, the vacuum limit and the Busemann core).
    #[test]
    fn every_method_is_c1_in_mach() {
        for m in ALL {
            let sign = side_of(m);
            for &k in ks_of(m) {
                for d in [
                    0.3, 1.0, 1.9, 2.3, 4.0, 8.0, 12.5, 15.0, 22.6, 25.0, 35.0, 44.0, 60.0,
                ] {
                    let d = deg(d) * sign;
                    let f = |mach: Dual64| cp(m, AIR, Dual64::from(d), mach, k).0;
                    hunt(f, 1.5, 25.0, 300, 0.1)
                        .unwrap_or_else(|e| panic!("{m:?} {k:?} δ {}°: {e}", d.to_degrees()));
                }
            }
        }
    }

    /// Outside the ±2° join every method is the published law.
    #[test]
    fn the_join_leaves_the_laws_alone_beyond_two_degrees() {
        for m in ALL {
            for d in [2.01, 5.0, 30.0] {
                let d = if matches!(
                    m,
                    PressureMethod::PrandtlMeyerFit
                        | PressureMethod::ShockExpansion
                        | PressureMethod::PrandtlMeyer
                ) {
                    -deg(d)
                } else {
                    deg(d)
                };
                let k = DahlemBuckK::PaperBody;
                assert_eq!(cp(m, AIR, d, 8.0, k), law(m, AIR, d, 8.0, k), "{m:?}");
            }
        }
    }

    #[test]
    fn derivatives_are_finite_and_agree_with_differences() {
        for (m, d) in [
            (PressureMethod::DahlemBuck, deg(12.0)),
            (PressureMethod::DahlemBuck, deg(24.0)),
            (PressureMethod::TangentWedge, deg(12.0)),
            (PressureMethod::PrandtlMeyer, -deg(12.0)),
            (PressureMethod::ShockExpansion, -deg(12.0)),
            (PressureMethod::TangentCone, deg(12.0)),
        ] {
            let k = DahlemBuckK::PaperBody;
            let (_, exact) = first_derivative(|x: Dual64| cp(m, AIR, x, Dual64::from(7.0), k).0, d);
            let h = 1e-6;
            let fd = (cp(m, AIR, d + h, 7.0, k).0 - cp(m, AIR, d - h, 7.0, k).0) / (2.0 * h);
            assert!((exact / fd - 1.0).abs() < 1e-6, "{m:?}: {exact} vs {fd}");
        }
        // At δ = 0 exactly every method returns a constant: no infinite slope leaks out.
        let (_, d0) = first_derivative(
            |x: Dual64| dahlem_buck(x, Dual64::from(8.0), DahlemBuckK::Newtonian),
            0.0,
        );
        assert_eq!(d0, 0.0);
    }
}
