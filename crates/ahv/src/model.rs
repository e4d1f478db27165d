//! The interface the analyses use: state derivatives of a longitudinal flight model.
//!
//! State `x = [V, α, Q, θ, h, η₁…η_n, η̇₁…η̇_n]` (m/s, rad, rad/s, rad, m, modal
//! coordinates), controls `u = [δe, δT]` (rad, fuel equivalence ratio). Implemented by the
//! coupled [`crate::vehicle::Vehicle`]; a second vehicle (a curve-fit model) implements it
//! too, so the analyses never know which vehicle they run on.

use crate::error::{Error, Result};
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

/// Bounds and settings of a trim.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TrimSettings {
    /// α range (rad).
    pub alpha: (f64, f64),
    /// δe range (rad).
    pub elevator: (f64, f64),
    /// δT range.
    pub fer: (f64, f64),
    /// Scaled-residual tolerance.
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Reference length for the Q̇ scale (m).
    pub length: f64,
}

impl TrimSettings {
    /// The vehicle's own limits: α in [−10°, 15°], |δe| ≤ `elevator.max_deflection`,
    /// δT in [0, `engine.max_fer`], scaled residual 1e-9, 40 iterations, Q̇ scaled by L.
    pub fn for_vehicle(d: &crate::description::Description) -> TrimSettings {
        let limit = d.elevator.max_deflection.to_radians();
        TrimSettings {
            alpha: (-10f64.to_radians(), 15f64.to_radians()),
            elevator: (-limit, limit),
            fer: (0.0, d.engine.max_fer),
            tolerance: 1e-9,
            max_iterations: 40,
            length: d.body.l,
        }
    }
}

impl Default for TrimSettings {
    /// Generic bounds for a model that states none: α in [−10°, 15°], |δe| ≤ 20°, δT in
    /// [0, 1], scaled residual 1e-9, 40 iterations, Q̇ scaled by 1 m.
    fn default() -> Self {
        TrimSettings {
            alpha: (-10f64.to_radians(), 15f64.to_radians()),
            elevator: (-20f64.to_radians(), 20f64.to_radians()),
            fer: (0.0, 1.0),
            tolerance: 1e-9,
            max_iterations: 40,
            length: 1.0,
        }
    }
}

/// What a flight model says of its state beyond ẋ, in SI with units in the JSON names.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlightOutputs {
    /// Mach number, in the model's own atmosphere.
    pub mach: f64,
    /// Dynamic pressure (Pa).
    #[serde(rename = "dynamic_pressure_Pa")]
    pub dynamic_pressure: f64,
    /// Thrust along the body axis (N).
    #[serde(rename = "thrust_N")]
    pub thrust: f64,
    /// Lift (N).
    #[serde(rename = "lift_N")]
    pub lift: f64,
    /// Drag (N).
    #[serde(rename = "drag_N")]
    pub drag: f64,
    /// Pitching moment about the c.g. (N·m).
    #[serde(rename = "pitching_moment_N_m")]
    pub moment: f64,
    /// Thrust coefficient C_T.
    #[serde(rename = "CT")]
    pub thrust_coefficient: f64,
    /// L/D.
    pub lift_to_drag: f64,
}

/// A sensor's place on the flexible body ([`Model::station`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Distance ahead of the c.g. (m): a pitch acceleration Q̇ moves the station up by
    /// `arm·Q̇`.
    pub arm: f64,
    /// `(φ_i, φ_i′)` of each mode there (mass-normalised shape, and its slope per metre):
    /// the local vertical displacement is `Σ φ_i η_i` (up), the local nose-up rotation
    /// `−atan(Σ φ_i′ η_i)`.
    pub shapes: Vec<(f64, f64)>,
}

/// A longitudinal flight model: ẋ, and what an analysis needs to know of the vehicle behind
/// it — modal frequencies, trim bounds, its atmosphere, its outputs — so that the analyses
/// never need to know which vehicle they run on.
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

    /// ẋ and its directional derivatives `(∂ẋ/∂x) dx + (∂ẋ/∂u) du`, one per direction
    /// `(dx, du)` of `directions` — the Jacobian's columns the caller asks for. Default: one
    /// dual-number pass of [`Model::derivatives`] per direction; a model may take a faster
    /// exact path (the coupled vehicle's SIMD tangent pass).
    ///
    /// # Errors
    /// As [`Model::derivatives`]; [`Error::NonFinite`] for a non-finite derivative.
    fn derivatives_along(
        &self,
        x: &[f64],
        u: &[f64; 2],
        directions: &[(Vec<f64>, [f64; 2])],
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        dual_directions(self, x, u, directions)
    }

    /// Number of states, 5 + 2n.
    fn states(&self) -> usize {
        index::RIGID + 2 * self.modes()
    }

    /// Modal frequencies ω_i (rad/s), which scale the trim residuals η̈/ω_i². Default: 1.
    fn frequencies(&self) -> Vec<f64> {
        vec![1.0; self.modes()]
    }

    /// The model's trim bounds and settings. Default: [`TrimSettings::default`].
    fn trim_settings(&self) -> TrimSettings {
        TrimSettings::default()
    }

    /// Speed of sound (m/s) at altitude `h` (m) in the model's own atmosphere (Mach
    /// numbers are converted with it). Default: the US Standard Atmosphere 1976.
    ///
    /// # Errors
    /// An altitude outside the atmosphere.
    fn speed_of_sound(&self, h: f64) -> Result<f64> {
        Ok(crate::atmosphere::us76(h)?.speed_of_sound)
    }

    /// Where a sensor at axial station `fraction` (of the body length) sits on the flexible
    /// body: its arm ahead of the c.g. and each mode's shape there, so that measurements see
    /// the local bending as on a real vehicle. Default: at the c.g., no bending (a model
    /// without mode shapes).
    fn station(&self, _fraction: f64) -> Station {
        Station {
            arm: 0.0,
            shapes: vec![(0.0, 0.0); self.modes()],
        }
    }

    /// Forces, Mach, dynamic pressure, C_T and L/D at state `x` and controls `u`.
    ///
    /// # Errors
    /// The model's validity errors; [`Error::Unsupported`] for a model that gives none.
    fn outputs(&self, _x: &[f64], _u: &[f64; 2]) -> Result<FlightOutputs> {
        Err(Error::Unsupported {
            what: "flight outputs of this model",
        })
    }
}

/// [`Model::derivatives_along`] by one dual-number pass per direction.
///
/// # Errors
/// As [`Model::derivatives_along`].
pub fn dual_directions<M: Model + ?Sized>(
    model: &M,
    x: &[f64],
    u: &[f64; 2],
    directions: &[(Vec<f64>, [f64; 2])],
) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    use num_dual::Dual64;
    let value = model.derivatives_f64(x, u)?;
    let columns = directions
        .iter()
        .map(|(dx, du)| {
            let xd: Vec<Dual64> = x.iter().zip(dx).map(|(&v, &d)| Dual64::new(v, d)).collect();
            let ud = [Dual64::new(u[0], du[0]), Dual64::new(u[1], du[1])];
            let column: Vec<f64> = model.derivatives(&xd, &ud)?.iter().map(|d| d.eps).collect();
            if column.iter().any(|d| !d.is_finite()) {
                return Err(Error::NonFinite {
                    quantity: "exact derivative",
                });
            }
            Ok(column)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((value, columns))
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
#[non_exhaustive]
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

/// A borrowed model is the model: analyses that own their model (the
/// [`Simulator`](crate::study::simulator::Simulator)) can run on a borrowed one.
impl<M: Model + ?Sized> Model for &M {
    fn modes(&self) -> usize {
        (**self).modes()
    }
    fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
        (**self).derivatives(x, u)
    }
    fn derivatives_f64(&self, x: &[f64], u: &[f64; 2]) -> Result<Vec<f64>> {
        (**self).derivatives_f64(x, u)
    }
    fn derivatives_along(
        &self,
        x: &[f64],
        u: &[f64; 2],
        directions: &[(Vec<f64>, [f64; 2])],
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        (**self).derivatives_along(x, u, directions)
    }
    fn states(&self) -> usize {
        (**self).states()
    }
    fn frequencies(&self) -> Vec<f64> {
        (**self).frequencies()
    }
    fn trim_settings(&self) -> TrimSettings {
        (**self).trim_settings()
    }
    fn speed_of_sound(&self, h: f64) -> Result<f64> {
        (**self).speed_of_sound(h)
    }
    fn station(&self, fraction: f64) -> Station {
        (**self).station(fraction)
    }
    fn outputs(&self, x: &[f64], u: &[f64; 2]) -> Result<FlightOutputs> {
        (**self).outputs(x, u)
    }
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

    fn frequencies(&self) -> Vec<f64> {
        self.0.frequencies()
    }

    fn trim_settings(&self) -> TrimSettings {
        self.0.trim_settings()
    }

    fn speed_of_sound(&self, h: f64) -> Result<f64> {
        self.0.speed_of_sound(h)
    }

    fn outputs(&self, x: &[f64], u: &[f64; 2]) -> Result<FlightOutputs> {
        self.0.outputs(x, u)
    }

    fn derivatives<T: Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
        let mut dx = self.0.derivatives(x, u)?;
        dx[..index::RIGID].iter_mut().for_each(|d| *d = T::cst(0.0));
        Ok(dx)
    }

    fn derivatives_along(
        &self,
        x: &[f64],
        u: &[f64; 2],
        directions: &[(Vec<f64>, [f64; 2])],
    ) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let (mut dx, mut columns) = self.0.derivatives_along(x, u, directions)?;
        for d in std::iter::once(&mut dx).chain(columns.iter_mut()) {
            d[..index::RIGID].iter_mut().for_each(|v| *v = 0.0);
        }
        Ok((dx, columns))
    }

    fn derivatives_f64(&self, x: &[f64], u: &[f64; 2]) -> Result<Vec<f64>> {
        let mut dx = self.0.derivatives_f64(x, u)?;
        dx[..index::RIGID].iter_mut().for_each(|d| *d = 0.0);
        Ok(dx)
    }
}
