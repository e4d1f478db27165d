//! Boundary-layer edge state and reference-temperature skin friction of four panels at once:
//! the equations of [`crate::thermal::edge_state`] and [`crate::thermal::friction`] (paper
//! eq. 10–17) lane by lane, with everything that depends only on the condition (T₀, the
//! normal-shock entropy rise, the transition Reynolds number, θ_max) computed once in
//! [`Viscous::new`]. A fixed wall is evaluated here; a radiative-equilibrium wall solves
//! its wall temperature per lane with the scalar solver.

use super::shock::{Cubic, normal_ratios};
use crate::atmosphere::{R_AIR, SUTHERLAND_BETA, SUTHERLAND_S};
use crate::gas::{DETACH_BLEND, DETACH_MARGIN, Gas};
use crate::thermal::{BoundaryLayer, EdgeState, Freestream, ThermalModel, Transition, Wall};

use super::lane::N;
use super::lane::{Lane, k};
use super::{smooth_max_by, smootherstep, smoothstep, splat};

/// A viscous condition: the freestream the boundary layers grow in and the wall models.
pub(crate) struct Viscous<'a> {
    pub(super) thermal: &'a ThermalModel,
    fs: Freestream<f64>,
    gas: Gas,
}

/// The per-condition constants of the viscous terms, as lanes: constant, or carrying their
/// derivatives where a pass's directions move the freestream.
pub(super) struct Terms<'a, L> {
    pub(super) thermal: &'a ThermalModel,
    gamma: f64,
    mach: L,
    pressure: L,
    temperature: L,
    t0: L,
    /// exp(Δs/c_p) of the normal shock at M∞ (the detached limit).
    normal_entropy: L,
    /// θ_max(M∞) and the cubic, if an attached shock exists.
    shock: Option<(L, Cubic)>,
    /// log₁₀ Re_tr of the transition criterion (None: laminar or turbulent everywhere).
    log_transition: Option<L>,
}

/// The edge state of four panels.
pub(super) struct Edge<L> {
    pub pressure: L,
    pub temperature: L,
    pub density: L,
    pub mach: L,
    pub velocity: L,
}

impl<'a> Viscous<'a> {
    pub(crate) fn new(gas: Gas, fs: Freestream<f64>, thermal: &'a ThermalModel) -> Viscous<'a> {
        Viscous { thermal, fs, gas }
    }

    /// The constants as lanes, M∞, p∞ and T∞ changing by `dm[j]`, `dp[j]`, `dt[j]` along
    /// direction j.
    pub(super) fn terms<L: Lane>(&self, dm: [f64; N], dp: [f64; N], dt: [f64; N]) -> Terms<'a, L> {
        use num_dual::{Dual64, DualNum};
        let g = self.gas.gamma();
        let fs = &self.fs;
        let of_mach = |x: Dual64| L::seeded(splat(x.re), |j| splat(x.eps * dm[j]));
        let m = Dual64::from(fs.mach).derivative();
        let kappa = (g - 1.0) / g;
        let n = self.gas.normal_shock_unchecked(m);
        let normal_entropy = n.temperature_ratio * n.pressure_ratio.powf(-kappa);
        let log_transition = match self.thermal.boundary_layer.transition {
            Transition::Correlation => Some(of_mach(m * 0.2326 - m * m * 0.004015 + 5.37)),
            Transition::Reynolds(re) => Some(k(re.log10())),
            Transition::Laminar | Transition::Turbulent => None,
        };
        let ratio = 1.0 + 0.5 * (g - 1.0) * fs.mach * fs.mach;
        Terms {
            thermal: self.thermal,
            gamma: g,
            mach: of_mach(m),
            pressure: L::seeded(splat(fs.pressure), |j| splat(dp[j])),
            temperature: L::seeded(splat(fs.temperature), |j| splat(dt[j])),
            t0: L::seeded(splat(fs.temperature * ratio), |j| {
                splat(ratio * dt[j] + fs.temperature * (g - 1.0) * fs.mach * dm[j])
            }),
            normal_entropy: of_mach(normal_entropy),
            shock: self
                .gas
                .max_deflection(m)
                .ok()
                .map(|(t, _)| (of_mach(t), Cubic::new(g, fs.mach))),
            log_transition,
        }
    }
}

impl<L: Lane> Terms<'_, L> {
    /// ρ_e V_e²/(γ p∞ M∞²): the edge's dynamic pressure over q∞, so that τ/q∞ = C_f,e
    /// times it.
    #[inline(always)]
    pub(super) fn q_ratio(&self, e: &Edge<L>) -> L {
        e.density * e.velocity * e.velocity / (self.pressure * self.mach * self.mach * self.gamma)
    }

    /// Edge state of panels with impact angle `d` and pressure coefficient `cp`
    /// ([`crate::thermal::edge_state`]).
    pub(super) fn edge(&self, d: L, cp: L) -> Edge<L> {
        let g = self.gamma;
        let m2 = self.mach * self.mach;
        let floor = self.pressure * 1e-6;
        let p_e = smooth_max_by(
            (cp * m2 * (0.5 * g) + 1.0) * self.pressure,
            floor,
            floor * 0.5,
        );
        let entropy = self.entropy(d);
        let kappa = (g - 1.0) / g;
        let t_e = ((p_e / self.pressure).ln() * kappa).exp() * entropy * self.temperature;
        let t_e = t_e.min(self.t0);
        let cp_gas = g * R_AIR / (g - 1.0);
        let v2 = (self.t0 - t_e) * (2.0 * cp_gas);
        let velocity = L::select(v2.v().simd_gt(splat(0.0)), v2.max(k(0.0)).sqrt(), k(0.0));
        let a_e = (t_e * (g * R_AIR)).sqrt();
        Edge {
            pressure: p_e,
            temperature: t_e,
            density: p_e / (t_e * R_AIR),
            mach: velocity / a_e,
            velocity,
        }
    }

    /// exp(Δs/c_p) behind the weak shock of deflection `d`, blended into the normal shock's
    /// over the last degree before detachment; 1 where δ ≤ 1e-6 (no shock).
    fn entropy(&self, d: L) -> L {
        let shocked = d.v().simd_gt(splat(1e-6));
        if !shocked.any() {
            return k(1.0);
        }
        let normal = self.normal_entropy;
        let value = match &self.shock {
            None => normal,
            Some((theta_max, cubic)) => {
                let w = smootherstep(
                    (d - *theta_max + (DETACH_MARGIN + DETACH_BLEND)) * (1.0 / DETACH_BLEND),
                );
                let attached = w.v().simd_lt(splat(1.0)) & shocked;
                if attached.any() {
                    let g = self.gamma;
                    let theta = L::select(attached, d, k(1e-3));
                    let beta = cubic.weak_wave_angle(theta, self.mach);
                    let mn = (beta.sin_cos().0 * self.mach).max(k(1.0));
                    let (p, t) = normal_ratios(g, mn);
                    let oblique = t * (p.ln() * (-(g - 1.0) / g)).exp();
                    L::select(attached, oblique + (normal - oblique) * w, normal)
                } else {
                    normal
                }
            }
        };
        L::select(shocked, value, k(1.0))
    }

    /// Skin-friction coefficient on edge dynamic pressure of panels at running length `x`
    /// on a wall at `wall` (K) ([`crate::thermal::friction`]).
    pub(super) fn friction(&self, e: &Edge<L>, x: L, wall: f64) -> L {
        let bl: &BoundaryLayer = &self.thermal.boundary_layer;
        let gas_g = 1.4;
        let ln10 = std::f64::consts::LN_10;
        let t15 = e.temperature * e.temperature.sqrt();
        let mu_e = t15 * SUTHERLAND_BETA / (e.temperature + SUTHERLAND_S);
        let reynolds = e.density * e.velocity * x / mu_e;
        let stagnant = reynolds.v().simd_lt(splat(1e-3));
        let log_re = reynolds.max(k(1e-300)).ln() * (1.0 / ln10);
        let turbulent = match (bl.transition, self.log_transition) {
            (Transition::Turbulent, _) => k(1.0),
            (_, Some(log_tr)) => smoothstep((log_re - log_tr) * (1.0 / 2f64.log10())),
            _ => k(0.0),
        };
        let (r_lam, r_turb) = (bl.prandtl.sqrt(), bl.prandtl.cbrt());
        let r = turbulent * (r_turb - r_lam) + r_lam;
        let recovery = e.temperature * (e.mach * e.mach * r * (0.5 * (gas_g - 1.0)) + 1.0);
        let t_star = e.temperature * 0.5 + wall * 0.5 + (recovery - e.temperature) * 0.22;
        let mu_star = match bl.viscosity {
            crate::thermal::ViscosityLaw::PowerLaw => {
                mu_e * ((t_star / e.temperature).ln() * 0.75).exp()
            }
            crate::thermal::ViscosityLaw::Sutherland => {
                t_star * t_star.sqrt() * SUTHERLAND_BETA / (t_star + SUTHERLAND_S)
            }
        };
        let rho_star = e.pressure / (t_star * R_AIR);
        let re_star = (rho_star * e.velocity * x / mu_star).max(k(1e-300));
        let ln_re_star = re_star.ln();
        let cf_lam = re_star.sqrt().recip() * 0.664;
        let power = (ln_re_star * -0.2).exp() * 0.0592;
        let w_log = smoothstep((log_re - 6.9) * 5.0);
        let logged = w_log.v().simd_gt(splat(0.0));
        let cf_turb = if logged.any() {
            let log_law = ((ln_re_star * (1.0 / ln10)).ln() * -2.584).exp() * 0.37;
            L::select(logged, power + (log_law - power) * w_log, power)
        } else {
            power
        };
        let cf_star = cf_lam + (cf_turb - cf_lam) * turbulent;
        let cf = cf_star * rho_star / e.density;
        L::select(stagnant, k(0.0), cf)
    }

    /// The temperature (K) of a component's fixed wall; `None` for a radiative-equilibrium
    /// wall, which each lane solves for.
    pub(super) fn fixed_wall(&self, component: crate::geometry::Component) -> Option<f64> {
        match self.thermal.wall(component) {
            Wall::Fixed(tw) => Some(tw),
            Wall::Radiative(_) => None,
        }
    }
}

impl<L: Lane> Edge<L> {
    /// Lane `j` as the scalar edge state (values only).
    pub(super) fn lane(&self, j: usize) -> EdgeState<f64> {
        EdgeState {
            pressure: self.pressure.v().to_array()[j],
            temperature: self.temperature.v().to_array()[j],
            density: self.density.v().to_array()[j],
            mach: self.mach.v().to_array()[j],
            velocity: self.velocity.v().to_array()[j],
        }
    }
}
