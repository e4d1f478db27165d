//! The interface the analyses use: state derivatives of a longitudinal flight model.
//!
//! State `x = [V, α, Q, θ, h, η₁…η_n, η̇₁…η̇_n]` (m/s, rad, rad/s, rad, m, modal
//! coordinates), controls `u = [δe, δT]` (rad, fuel equivalence ratio). Implemented by the
//! coupled [`crate::vehicle::Vehicle`]; a second vehicle (a curve-fit model) implements it
//! too, so the analyses never know which vehicle they run on.

use crate::error::Result;
use crate::scalar::Scalar;

/// Indices of the rigid-body states.
pub mod index {
    /// Speed V (m/s).
    pub const V: usize = 0;
    /// Angle of attack α (rad).
    pub const ALPHA: usize = 1;
    /// Pitch rate Q (rad/s).
    pub const Q: usize = 2;
    /// Pitch angle θ (rad).
    pub const THETA: usize = 3;
    /// Altitude h (m).
    pub const H: usize = 4;
    /// Number of rigid-body states.
    pub const RIGID: usize = 5;
}

/// A longitudinal flight model.
pub trait Model {
    /// Number of flexible modes n (the state has 5 + 2n entries).
    fn modes(&self) -> usize;

    /// ẋ at state `x` and controls `u = [δe, δT]`.
    ///
    /// # Errors
    /// A typed error where the state leaves a model's validity (altitude, Mach, engine
    /// operability); never a NaN.
    fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>>;

    /// ẋ in `f64`: the same as [`Model::derivatives`], where a model may take a faster path
    /// (the coupled vehicle's SIMD panel kernel). Simulation uses it.
    ///
    /// # Errors
    /// As [`Model::derivatives`].
    fn derivatives_f64(&self, x: &[f64], u: &[f64; 2]) -> Result<Vec<f64>> {
        self.derivatives(x, u)
    }

    /// Number of states, 5 + 2n.
    fn states(&self) -> usize {
        index::RIGID + 2 * self.modes()
    }
}

/// Forces and moment acting on the vehicle (N, N·m), and the modal forces.
#[derive(Debug, Clone, PartialEq)]
pub struct Forces<T> {
    /// Thrust along the body axis, forward.
    pub thrust: T,
    /// Lift (wind axes, up).
    pub lift: T,
    /// Drag (wind axes, aft).
    pub drag: T,
    /// Pitching moment about the c.g., nose-up.
    pub moment: T,
    /// Generalised forces N_i (per unit generalised mass).
    pub generalized: Vec<T>,
}

/// Gravity model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gravity {
    /// Constant g₀ over a flat earth (the paper's eq. 37).
    FlatEarth,
    /// Inverse-square g(h) = g₀(R/(R+h))² with the round-earth centripetal term V²/(R+h)
    /// in the flight-path equation (Wang & Stengel).
    RoundEarth,
    /// Inverse-square gravity of a given parameter: g = μ/r², r = R + h, with the
    /// centripetal term (a vehicle model that fixes its own μ and R, e.g. Wang & Stengel's
    /// μ = 1.39e16 ft³/s²).
    InverseSquare {
        /// Gravitational parameter μ (m³/s²).
        #[serde(rename = "mu_m3_s2")]
        mu: f64,
        /// Planet radius R (m).
        #[serde(rename = "radius_m")]
        radius: f64,
    },
}

/// Mean Earth radius for the round-earth option (m), Wang & Stengel's 20 903 500 ft.
pub const EARTH_RADIUS: f64 = 6_371_386.8;

/// The longitudinal equations of motion (paper eq. 37) with n flexible modes:
/// γ = θ − α; V̇ = (T cos α − D)/m − g sin γ; α̇ = Q − γ̇ with
/// γ̇ = (L + T sin α)/(mV) − (g/V − V/r) cos γ (the V/r term only for a round earth);
/// Q̇ = M/I_yy; θ̇ = Q; ḣ = V sin γ; η̈_i = −2ζω_iη̇_i − ω_i²η_i + N_i.
#[allow(clippy::too_many_arguments)]
pub fn equations_of_motion<T: Scalar>(
    x: &[T],
    f: &Forces<T>,
    mass: f64,
    inertia: f64,
    gravity: Gravity,
    omega: &[f64],
    zeta: f64,
) -> Vec<T> {
    use index::*;
    let n = omega.len();
    let (v, alpha, q, theta, h) = (x[V], x[ALPHA], x[Q], x[THETA], x[H]);
    let gamma = theta - alpha;
    let (sg, cg) = gamma.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    let (g, centripetal) = match gravity {
        Gravity::FlatEarth => (T::cst(crate::atmosphere::G0), T::cst(0.0)),
        Gravity::RoundEarth => {
            let r = h + EARTH_RADIUS;
            let ratio = T::cst(EARTH_RADIUS) / r;
            (ratio * ratio * crate::atmosphere::G0, v * v / r)
        }
        Gravity::InverseSquare { mu, radius } => {
            let r = h + radius;
            (T::cst(mu) / (r * r), v * v / r)
        }
    };
    let gamma_dot = (f.lift + f.thrust * sa) / (v * mass) - (g - centripetal) * cg / v;
    let mut dx = vec![T::cst(0.0); RIGID + 2 * n];
    dx[V] = (f.thrust * ca - f.drag) / mass - g * sg;
    dx[ALPHA] = q - gamma_dot;
    dx[Q] = f.moment / inertia;
    dx[THETA] = q;
    dx[H] = v * sg;
    for i in 0..n {
        let (eta, rate) = (x[RIGID + i], x[RIGID + n + i]);
        dx[RIGID + i] = rate;
        dx[RIGID + n + i] =
            f.generalized[i] - rate * (2.0 * zeta * omega[i]) - eta * (omega[i] * omega[i]);
    }
    dx
}

/// A model with its rigid-body states frozen: only the flexible modes evolve, at the flight
/// condition of the state (the aeroelastic response to a structural disturbance, the
/// paper's Fig. 7, and the structural divergence sweep).
#[derive(Debug, Clone, Copy)]
pub struct FrozenRigid<'a, M>(pub &'a M);

impl<M: Model> Model for FrozenRigid<'_, M> {
    fn modes(&self) -> usize {
        self.0.modes()
    }

    fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
        let mut dx = self.0.derivatives(x, u)?;
        dx[..index::RIGID].iter_mut().for_each(|d| *d = T::cst(0.0));
        Ok(dx)
    }

    fn derivatives_f64(&self, x: &[f64], u: &[f64; 2]) -> Result<Vec<f64>> {
        let mut dx = self.0.derivatives_f64(x, u)?;
        dx[..index::RIGID].iter_mut().for_each(|d| *d = 0.0);
        Ok(dx)
    }
}
