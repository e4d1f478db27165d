//! Flexible structure: the fuselage as a free–free Euler–Bernoulli beam with
//! temperature-dependent stiffness (paper eq. 19–30; literature §6).
//!
//! * Frequency equation (eq. 26): `cos λ cosh λ = 1`, λ = a l, solved as
//!   `cos λ − sech λ = 0` near (2i+1)π/2 to 1e-12 (the double rigid-body root λ = 0 is
//!   excluded).
//! * Mode shape (eq. 28, correct as printed up to sign and scale): in the standard form
//!   `φ_i(x) = cosh a_i x + cos a_i x − σ_i (sinh a_i x + sin a_i x)`,
//!   `σ_i = (cosh λ_i − cos λ_i)/(sinh λ_i − sin λ_i)`, which is the paper's
//!   `Φ_i = sin + sinh + β_i (cos + cosh)` times −1/σ_i (β_i = −1/σ_i). ahv mass-normalises:
//!   `φ̂_i = φ_i/√(m̃ l)`, so `∫ m̃ φ̂_i² dx = 1` and the modal equation is
//!   `η̈ = −2ζωη̇ − ω²η + N` with N the generalised force `∫ f_z(x) φ̂_i(x) dx`.
//! * Sign: x from the nose, z up; positive η gives a nose-up slope at the nose
//!   (φ̂′(0) < 0: the nose rises relative to the body behind it).
//! * Frequency (eq. 29 with its missing 1/l² and mass per unit length): `ω_i = λ_i²/l² ·
//!   √(EI/m̃)`. EI/m̃ is set from the vehicle's first-mode frequency at the reference
//!   temperature.
//! * Young's modulus (eq. 30, read in Pa with T in °C): `E(T) = 6.0822e10 − (1.6422e10/463)(T −
//!   37)`; `ω_i(T) = ω_i(T_ref) √(E(T)/E(T_ref))`.
//!
//! The expressions are evaluated in a form that does not cancel for large a x:
//! `cosh z − σ sinh z = ((1−σ)eᶻ + (1+σ)e⁻ᶻ)/2` with `1 − σ` computed directly.
//!
//! The vehicle's beam carries the mass distribution of [`crate::mass`] (uniform by default,
//! tapered or with point masses allowed). Its modes come from Rayleigh–Ritz (Meirovitch,
//! *Fundamentals of Vibrations*, §8.6) on the basis {1, x − l/2, φ_1 … φ_N} of the rigid
//! motions and the uniform beam's analytic modes (N = 30, at least n + 10): with uniform EI
//! the stiffness matrix is exactly `diag(0, 0, ω⁰_1², …)`, the mass matrix
//! `M_jk = ∫ m(x) ψ_j ψ_k dx + Σ m_p ψ_j(x_p) ψ_k(x_p)` is integrated by 5-point
//! Gauss–Legendre on 400 panels, and `K c = ω² M c` is solved by Cholesky and a symmetric
//! eigen-decomposition; the two zero roots are the rigid motions. The result is
//! mass-normalised with the actual m(x) and orthogonal to plunge and pitch about the c.g.
//! For the uniform beam the basis holds the exact modes, so Ritz returns them (tested to
//! 1e-9). EI is then scaled so that ω_1 at the reference temperature is the vehicle's
//! first-mode frequency.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::description::Description;
use crate::error::{Error, Limit, Result, check};
use crate::mass::Distribution;
use crate::scalar::Scalar;
use crate::solve::newton_bisect;

/// Young's modulus at 37 °C of paper eq. 30 (Pa).
pub const E_37: f64 = 6.0822e10;
/// Slope of paper eq. 30 (Pa per °C, equally per K).
pub const E_SLOPE: f64 = 1.6422e10 / 463.0;

/// Kelvin of 0 °C.
pub const ZERO_CELSIUS: f64 = 273.15;

/// Young's modulus of paper eq. 30 at structural temperature `kelvin` (Pa):
/// `E = E₃₇ − s (T − 310.15 K)`. The paper writes eq. 30 in °C; the slope is the same per
/// kelvin.
///
/// # Errors
/// [`Error::OutOfRange`] where eq. 30 gives E ≤ 0 (above 2024 K, 1751 °C) or for a
/// temperature ≤ 0 K.
pub fn youngs_modulus(kelvin: f64) -> Result<f64> {
    let anchor = 37.0 + ZERO_CELSIUS;
    let max = anchor + E_37 / E_SLOPE;
    check(
        "structural temperature (K)",
        kelvin,
        Limit::Within(0.0, max - 1e-6),
    )?;
    Ok(E_37 - E_SLOPE * (kelvin - anchor))
}

/// The i-th root (i ≥ 1) of `cos λ cosh λ = 1` (eq. 26).
pub fn frequency_root(i: usize) -> f64 {
    let centre = (2 * i + 1) as f64 * std::f64::consts::FRAC_PI_2;
    let quarter = std::f64::consts::FRAC_PI_4;
    let f = |l: f64| (l.cos() - 1.0 / l.cosh(), -l.sin() + l.tanh() / l.cosh());
    // The bracket always holds one sign change; the solver failing would be a defect.
    newton_bisect(
        "beam frequency equation",
        f,
        centre - quarter,
        centre + quarter,
        Some(centre),
        1e-15,
    )
    .unwrap_or(centre)
}

/// One free–free bending mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// λ_i = a_i l.
    pub lambda: f64,
    /// σ_i of the standard form.
    pub sigma: f64,
    /// 1 − σ_i, computed without cancellation.
    one_minus_sigma: f64,
    /// Beam length l (m).
    pub length: f64,
    /// Mass normalisation 1/√(m̃ l).
    scale: f64,
}

impl Mode {
    /// Mode i (≥ 1) of a free–free beam of length `length` and mass per length `mass`.
    pub fn new(i: usize, length: f64, mass_per_length: f64) -> Mode {
        let l = frequency_root(i);
        let (sl, cl, shl) = (l.sin(), l.cos(), l.sinh());
        let den = shl - sl;
        Mode {
            lambda: l,
            sigma: (l.cosh() - cl) / den,
            one_minus_sigma: (cl - sl - (-l).exp()) / den,
            length,
            scale: 1.0 / (mass_per_length * length).sqrt(),
        }
    }

    /// The paper's β_i of eq. 28 (= −1/σ_i).
    pub fn beta(&self) -> f64 {
        -1.0 / self.sigma
    }

    /// Mass-normalised shape φ̂(x) and its first three derivatives at `x` (m from the nose).
    pub fn shape(&self, x: f64) -> [f64; 4] {
        let a = self.lambda / self.length;
        let z = a * x;
        let (ep, em) = (z.exp(), (-z).exp());
        let (s, c) = z.sin_cos();
        let (d, sg) = (self.one_minus_sigma, self.sigma);
        // cosh z − σ sinh z and sinh z − σ cosh z without cancellation.
        let ch_minus = 0.5 * (d * ep + (1.0 + sg) * em);
        let sh_minus = 0.5 * (d * ep - (1.0 + sg) * em);
        let k = self.scale;
        [
            k * (ch_minus + c - sg * s),
            k * a * (sh_minus - s - sg * c),
            k * a * a * (ch_minus - c + sg * s),
            k * a * a * a * (sh_minus + s + sg * c),
        ]
    }

    /// φ̂(x) alone.
    pub fn value(&self, x: f64) -> f64 {
        self.shape(x)[0]
    }

    /// φ̂′(x).
    pub fn slope(&self, x: f64) -> f64 {
        self.shape(x)[1]
    }
}

/// One term of the Ritz basis.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Basis {
    /// Rigid plunge, ψ = 1.
    Plunge,
    /// Rigid pitch, ψ = x − x_ref.
    Pitch(f64),
    /// A uniform beam's free–free mode.
    Flex(Mode),
}

impl Basis {
    /// ψ(x) and ψ′(x).
    fn shape(&self, x: f64) -> (f64, f64) {
        match self {
            Basis::Plunge => (1.0, 0.0),
            Basis::Pitch(r) => (x - r, 1.0),
            Basis::Flex(m) => {
                let s = m.shape(x);
                (s[0], s[1])
            }
        }
    }
}

/// One bending mode of the vehicle's beam, mass-normalised with its m(x).
#[derive(Debug, Clone, PartialEq)]
pub struct BeamMode {
    /// The equivalent eigenvalue `λ_i = l (ω_i² m̄/EI)^{1/4}` (m̄ the mean mass per length):
    /// the root of `cos λ cosh λ = 1` for the uniform beam.
    pub lambda: f64,
    /// The paper's β_i of eq. 28 — defined for the uniform beam only.
    pub beta: Option<f64>,
    terms: Vec<(f64, Basis)>,
}

impl BeamMode {
    /// φ̂(x) and φ̂′(x) at `x` (m from the nose).
    pub fn shape(&self, x: f64) -> (f64, f64) {
        self.terms.iter().fold((0.0, 0.0), |(v, d), (c, b)| {
            let (bv, bd) = b.shape(x);
            (v + c * bv, d + c * bd)
        })
    }

    /// φ̂″(x).
    pub fn curvature(&self, x: f64) -> f64 {
        self.terms.iter().fold(0.0, |v, (c, b)| {
            v + c * match b {
                Basis::Plunge | Basis::Pitch(_) => 0.0,
                Basis::Flex(m) => m.shape(x)[2],
            }
        })
    }

    /// φ̂(x).
    pub fn value(&self, x: f64) -> f64 {
        self.shape(x).0
    }

    /// φ̂′(x).
    pub fn slope(&self, x: f64) -> f64 {
        self.shape(x).1
    }
}

/// The vehicle's beam: its modes, stiffness and damping.
#[derive(Debug, Clone, PartialEq)]
pub struct Beam {
    /// Modes 1…n.
    pub modes: Vec<BeamMode>,
    /// Length l (m): the body length.
    pub length: f64,
    /// Mean mass per unit length m̄ = M_d/l of the distributed mass (kg/m).
    pub mass_per_length: f64,
    /// EI/m̄ at the reference temperature (m⁴/s²).
    pub stiffness_ratio: f64,
    /// Reference temperature (K), where the modes were computed.
    pub reference_temperature: f64,
    /// Modal damping ratio ζ.
    pub damping: f64,
    /// ω_i at the reference temperature (rad/s).
    omega_reference: Vec<f64>,
}

/// Uniform-beam modes in the Ritz basis (at least n + 10).
const RITZ_MODES: usize = 60;
/// Gauss–Legendre panels over the beam for the mass matrix.
const RITZ_PANELS: usize = 400;

impl Beam {
    /// The first `n` modes (1 ≤ n ≤ 20) of the vehicle described by `d`: l = L, the mass
    /// distribution of `[mass]` ([`crate::mass`]), uniform EI set so that the first mode has
    /// the vehicle's first-mode frequency at the reference temperature.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for n outside 1…20; [`Error::NonFinite`] if the Ritz mass
    /// matrix is not positive definite (a defect).
    pub fn new(d: &Description, n: usize) -> Result<Beam> {
        check("number of modes", n as f64, Limit::Within(1.0, 20.0))?;
        let dist = Distribution::of(d);
        let (modes, omega, ei) = ritz(&dist, n, d.structure.first_mode_frequency)?;
        Ok(Beam {
            modes,
            length: dist.length,
            mass_per_length: dist.mean_line_density(),
            stiffness_ratio: ei,
            reference_temperature: d.structure.reference_temperature,
            damping: d.structure.damping,
            omega_reference: omega,
        })
    }
    /// ω_i (rad/s) at structural temperature `kelvin` (eq. 29–30).
    ///
    /// # Errors
    /// As [`youngs_modulus`].
    pub fn frequencies(&self, kelvin: f64) -> Result<Vec<f64>> {
        let ratio = (youngs_modulus(kelvin)? / youngs_modulus(self.reference_temperature)?).sqrt();
        Ok(self.omega_reference.iter().map(|w| w * ratio).collect())
    }

    /// Vertical velocity of each panel at axial stations `x` for modal rates η̇ (eq. 31:
    /// `w = Σ φ̂_i(x) η̇_i`), m/s, up positive.
    pub fn panel_velocity<T: Scalar>(&self, x: &[f64], eta_dot: &[T]) -> Vec<T> {
        let shapes: Vec<Vec<f64>> = self
            .modes
            .iter()
            .map(|m| x.iter().map(|&xi| m.value(xi)).collect())
            .collect();
        (0..x.len())
            .map(|p| {
                shapes
                    .iter()
                    .zip(eta_dot)
                    .fold(T::cst(0.0), |acc, (s, &r)| acc + r * s[p])
            })
            .collect()
    }

    /// Local nose-up rotation of the beam section at `x` for modal displacements η:
    /// `−atan(Σ φ̂_i′(x) η_i)` (rad). This is the paper's `atan(Φ′(x) η)` in ahv's axes (z up,
    /// nose-up positive): the elevator increment Δδe of eq. 33 at the hinge (trailing edge
    /// down is the same rotation sense as nose-up) and the inlet-turning increment Δδ of
    /// eq. 36 at the nose.
    pub fn section_rotation<T: Scalar>(&self, x: f64, eta: &[T]) -> T {
        let slope = self
            .modes
            .iter()
            .zip(eta)
            .fold(T::cst(0.0), |acc, (m, &e)| acc + e * m.slope(x));
        -slope.atan()
    }

    /// Generalised forces `N_i = Σ_p f_z,p φ̂_i(x_p)` of panel vertical forces `fz` at
    /// stations `x` (the projection of the pressure field on each mode).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] if the arrays differ in length.
    pub fn generalized_forces<T: Scalar>(&self, x: &[f64], fz: &[T]) -> Result<Vec<T>> {
        if x.len() != fz.len() {
            return Err(Error::OutOfRange {
                quantity: "panel force array length",
                value: fz.len() as f64,
                limit: Limit::Within(x.len() as f64, x.len() as f64),
            });
        }
        Ok(self
            .modes
            .iter()
            .map(|m| {
                x.iter()
                    .zip(fz)
                    .fold(T::cst(0.0), |acc, (&xi, &f)| acc + f * m.value(xi))
            })
            .collect())
    }
}

/// Rayleigh–Ritz modes of the beam with distribution `dist` (module docs): the first `n`
/// mass-normalised modes, their frequencies scaled so that ω_1 = `first_mode`, and EI/m̄.
fn ritz(dist: &Distribution, n: usize, first_mode: f64) -> Result<(Vec<BeamMode>, Vec<f64>, f64)> {
    let (l, mbar) = (dist.length, dist.mean_line_density());
    let flex = RITZ_MODES.max(n + 10);
    let mut basis = vec![Basis::Plunge, Basis::Pitch(0.5 * l)];
    basis.extend((1..=flex).map(|i| Basis::Flex(Mode::new(i, l, mbar))));
    let nb = basis.len();
    // Uniform-beam frequencies for EI₀/m̄ = (ω₁ l²/λ₁²)² (the uniform vehicle's EI).
    let l1 = frequency_root(1);
    let ei0 = (first_mode * l * l / (l1 * l1)).powi(2);
    let mut k = DMatrix::zeros(nb, nb);
    for (j, b) in basis.iter().enumerate() {
        if let Basis::Flex(m) = b {
            k[(j, j)] = m.lambda.powi(4) * ei0 / l.powi(4);
        }
    }
    let mut mass = DMatrix::zeros(nb, nb);
    let mut add = |x: f64, w: f64| {
        let psi: Vec<f64> = basis.iter().map(|b| b.shape(x).0).collect();
        for a in 0..nb {
            for c in a..nb {
                mass[(a, c)] += w * psi[a] * psi[c];
            }
        }
    };
    const NODES: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683_1,
        0.0,
        0.538_469_310_105_683_1,
        0.906_179_845_938_664,
    ];
    const WEIGHTS: [f64; 5] = [
        0.236_926_885_056_189_1,
        0.478_628_670_499_366_5,
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
    ];
    let h = l / RITZ_PANELS as f64;
    for p in 0..RITZ_PANELS {
        let mid = (p as f64 + 0.5) * h;
        for (t, w) in NODES.iter().zip(WEIGHTS) {
            let x = mid + 0.5 * h * t;
            add(x, 0.5 * h * w * dist.line_density(x));
        }
    }
    for &(m, x, _) in &dist.points {
        add(x, m);
    }
    let mass = DMatrix::from_fn(nb, nb, |a, c| mass[(a.min(c), a.max(c))]);
    let defect = Error::NonFinite {
        quantity: "beam mass matrix (Rayleigh–Ritz)",
    };
    let chol = mass.cholesky().ok_or(defect.clone())?;
    let lower = chol.l();
    // C = L⁻¹ K L⁻ᵀ, symmetric; c = L⁻ᵀ y.
    let left = lower.solve_lower_triangular(&k).ok_or(defect.clone())?;
    let c = lower
        .solve_lower_triangular(&left.transpose())
        .ok_or(defect.clone())?;
    let c = (&c + c.transpose()) * 0.5;
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    // The two smallest are the rigid motions (zero).
    let upper = lower.transpose();
    let mut modes = Vec::with_capacity(n);
    let mut omega = Vec::with_capacity(n);
    for &i in &order[2..2 + n] {
        let w2 = eig.eigenvalues[i];
        if !(w2.is_finite() && w2 > 0.0) {
            return Err(defect);
        }
        let y = eig.eigenvectors.column(i).into_owned();
        let coef = upper.solve_upper_triangular(&y).ok_or(defect.clone())?;
        // Terms below 1e-13 of the largest are round-off (for the uniform beam every term
        // but the mode's own): dropping them keeps the modes cheap to evaluate per panel.
        let big = coef.amax();
        let mut terms: Vec<(f64, Basis)> = coef
            .iter()
            .copied()
            .zip(basis.iter().copied())
            .filter(|(c, _)| c.abs() > 1e-13 * big)
            .collect();
        // Sign: positive η lifts the nose relative to the body behind it (φ̂′(0) < 0).
        let mode = BeamMode {
            lambda: 0.0,
            beta: None,
            terms: terms.clone(),
        };
        if mode.slope(0.0) > 0.0 {
            terms.iter_mut().for_each(|t| t.0 = -t.0);
        }
        omega.push(w2.sqrt());
        modes.push(BeamMode {
            lambda: 0.0,
            beta: None,
            terms,
        });
    }
    let scale = first_mode / omega[0];
    let ei = ei0 * scale * scale;
    for (i, (m, w)) in modes.iter_mut().zip(omega.iter_mut()).enumerate() {
        *w *= scale;
        m.lambda = l * (*w * *w / ei).powf(0.25);
        m.beta = dist.is_uniform().then(|| Mode::new(i + 1, l, mbar).beta());
    }
    Ok((modes, omega, ei))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for k in 1..n {
            s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    /// literature.md §6.1 (30-digit mpmath): 4.73004074486, 7.85320462410, 10.9956078380,
    /// 14.1371654913; and the textbook 4.730041, 7.853205, 10.995608, 14.137165 — 1e-9.
    #[test]
    fn validate_frequency_roots() {
        for (i, r) in [
            (1, 4.730_040_744_86),
            (2, 7.853_204_624_10),
            (3, 10.995_607_838_0),
            (4, 14.137_165_491_3),
        ] {
            let l = frequency_root(i);
            assert!((l - r).abs() < 1e-9, "λ{i} = {l}");
            assert!((l.cos() * l.cosh() - 1.0).abs() < 1e-12 * l.cosh());
        }
    }

    #[test]
    fn free_ends_and_the_paper_beta() {
        let (l, m) = (30.48, 4000.0);
        for i in 1..=4 {
            let mode = Mode::new(i, l, m);
            for x in [0.0, l] {
                let [_, _, d2, d3] = mode.shape(x);
                let a = mode.lambda / l;
                let k = mode.scale;
                assert!(
                    d2.abs() < 1e-9 * k * a * a && d3.abs() < 1e-9 * k * a * a * a,
                    "mode {i} at {x}"
                );
            }
            // Nose-up slope for positive η.
            assert!(mode.slope(0.0) < 0.0);
        }
        // literature §6.2: β1 = −1.017809, β2 = −0.999223.
        assert!((Mode::new(1, l, m).beta() + 1.017_809).abs() < 1e-6);
        assert!((Mode::new(2, l, m).beta() + 0.999_223).abs() < 1e-6);
        // φ(0) = 2 for the unnormalised standard form; φ′(0)/φ(0) = −4.6473/l for mode 1.
        let m1 = Mode::new(1, l, m);
        assert!((m1.value(0.0) / m1.scale - 2.0).abs() < 1e-12);
        assert!((m1.slope(0.0) / m1.value(0.0) * l + 4.6473).abs() < 1e-3);
    }

    #[test]
    fn modes_are_mass_orthonormal_and_orthogonal_to_rigid_motion() {
        let (l, m) = (30.48, 4166.7);
        let modes: Vec<Mode> = (1..=4).map(|i| Mode::new(i, l, m)).collect();
        let n = 200_000;
        for (i, a) in modes.iter().enumerate() {
            let plunge = simpson(|x| m * a.value(x), 0.0, l, n);
            let pitch = simpson(|x| m * x * a.value(x), 0.0, l, n);
            assert!(
                plunge.abs() < 1e-9 * (m * l).sqrt(),
                "mode {} plunge {plunge}",
                i + 1
            );
            assert!(
                pitch.abs() < 1e-9 * (m * l).sqrt() * l,
                "mode {} pitch {pitch}",
                i + 1
            );
            for (j, b) in modes.iter().enumerate() {
                let g = simpson(|x| m * a.value(x) * b.value(x), 0.0, l, n);
                let expect = if i == j { 1.0 } else { 0.0 };
                assert!((g - expect).abs() < 1e-9, "⟨{i},{j}⟩ = {g}");
            }
        }
    }

    fn tapered(taper: f64, points: Vec<crate::description::PointMass>) -> Description {
        let mut d = Description::default_vehicle();
        d.mass.taper = taper;
        d.mass.points = points;
        d.validate().unwrap();
        d
    }

    /// The Ritz modes of the uniform beam are the analytic ones (values, slopes and
    /// frequencies to 1e-9).
    #[test]
    fn validate_ritz_reproduces_the_analytic_uniform_modes() {
        let d = Description::default_vehicle();
        let beam = Beam::new(&d, 4).unwrap();
        let (l, m) = (d.body.l, d.mass.mass / d.body.l);
        let omega = beam.frequencies(beam.reference_temperature).unwrap();
        for (i, mode) in beam.modes.iter().enumerate() {
            let exact = Mode::new(i + 1, l, m);
            let scale = exact.value(0.0).abs();
            for k in 0..=20 {
                let x = l * k as f64 / 20.0;
                assert!(
                    (mode.value(x) - exact.value(x)).abs() < 1e-9 * scale,
                    "mode {} at {x}",
                    i + 1
                );
                assert!((mode.slope(x) - exact.slope(x)).abs() < 1e-9 * scale * exact.lambda / l);
            }
            assert!((mode.lambda / exact.lambda - 1.0).abs() < 1e-9);
            assert_eq!(mode.beta, Some(exact.beta()));
            let ratio = (exact.lambda / frequency_root(1)).powi(2);
            assert!((omega[i] / (d.structure.first_mode_frequency * ratio) - 1.0).abs() < 1e-9);
        }
    }

    /// A tapered beam with two point masses: Ritz against an independent finite-element
    /// solution (300 Hermite-cubic elements, consistent mass), ω_i to 1e-6; modes
    /// mass-orthonormal with the actual m(x) and orthogonal to plunge and to pitch about the
    /// c.g. to 1e-9.
    #[test]
    fn validate_ritz_against_finite_elements_for_a_non_uniform_beam() {
        use crate::description::PointMass;
        use crate::mass::Distribution;
        let d = tapered(
            0.4,
            vec![
                PointMass {
                    mass: 2.0e4,
                    x: 0.7,
                    z: 0.0,
                },
                PointMass {
                    mass: 5.0e3,
                    x: 0.1,
                    z: 0.0,
                },
            ],
        );
        let beam = Beam::new(&d, 3).unwrap();
        let dist = Distribution::of(&d);
        let omega = beam.frequencies(beam.reference_temperature).unwrap();
        let fe =
            finite_element_frequencies(&dist, beam.stiffness_ratio * beam.mass_per_length, 300);
        for i in 0..3 {
            assert!(
                (omega[i] / fe[i] - 1.0).abs() < 1e-6,
                "mode {}: Ritz {} FE {}",
                i + 1,
                omega[i],
                fe[i]
            );
        }
        assert!((omega[0] - d.structure.first_mode_frequency).abs() < 1e-9);
        let cg = dist.properties().x_cg;
        let integral = |f: &dyn Fn(f64) -> f64| {
            let l = dist.length;
            simpson(|x| dist.line_density(x) * f(x), 0.0, l, 20_000)
                + dist.points.iter().map(|&(m, x, _)| m * f(x)).sum::<f64>()
        };
        for (i, a) in beam.modes.iter().enumerate() {
            assert!(a.beta.is_none() && a.slope(0.0) < 0.0);
            assert!(integral(&|x| a.value(x)).abs() < 1e-9 * 400.0, "plunge {i}");
            assert!(
                integral(&|x| (x - cg) * a.value(x)).abs() < 1e-9 * 400.0 * 30.0,
                "pitch {i}"
            );
            for (j, b) in beam.modes.iter().enumerate() {
                let g = integral(&|x| a.value(x) * b.value(x));
                assert!(
                    (g - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9,
                    "⟨{i},{j}⟩ = {g}"
                );
            }
        }
    }

    /// Free–free Euler–Bernoulli beam by Hermite-cubic finite elements: the first three
    /// non-zero natural frequencies (rad/s) for bending stiffness `ei` (N m²). Point masses
    /// go to the nearest node.
    fn finite_element_frequencies(
        d: &crate::mass::Distribution,
        ei: f64,
        elements: usize,
    ) -> Vec<f64> {
        let (l, ne) = (d.length, elements);
        let h = l / ne as f64;
        let dof = 2 * (ne + 1);
        let mut k = DMatrix::zeros(dof, dof);
        let mut m = DMatrix::zeros(dof, dof);
        let ke = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        for e in 0..ne {
            let x0 = e as f64 * h;
            // Hermite shape functions on ξ ∈ [0, 1].
            let n = |xi: f64| {
                [
                    1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
                    h * (xi - 2.0 * xi * xi + xi.powi(3)),
                    3.0 * xi * xi - 2.0 * xi.powi(3),
                    h * (-xi * xi + xi.powi(3)),
                ]
            };
            for a in 0..4 {
                for b in 0..4 {
                    k[(2 * e + a, 2 * e + b)] += ei / h.powi(3) * ke[a][b];
                }
            }
            for q in 0..8 {
                // 8-point midpoint rule per element: the integrand is a polynomial of degree
                // 7, and 64 sub-points make its error far below the FE error.
                for r in 0..8 {
                    let xi = (q as f64 * 8.0 + r as f64 + 0.5) / 64.0;
                    let w = d.line_density(x0 + xi * h) * h / 64.0;
                    let s = n(xi);
                    for a in 0..4 {
                        for b in 0..4 {
                            m[(2 * e + a, 2 * e + b)] += w * s[a] * s[b];
                        }
                    }
                }
            }
        }
        for &(pm, x, _) in &d.points {
            let node = (x / h).round() as usize;
            m[(2 * node, 2 * node)] += pm;
        }
        let lower = m.cholesky().unwrap().l();
        let left = lower.solve_lower_triangular(&k).unwrap();
        let c = lower.solve_lower_triangular(&left.transpose()).unwrap();
        let c = (&c + c.transpose()) * 0.5;
        let mut w: Vec<f64> = SymmetricEigen::new(c).eigenvalues.iter().copied().collect();
        w.sort_by(f64::total_cmp);
        w[2..5].iter().map(|v| v.sqrt()).collect()
    }

    #[test]
    fn stiffness_falls_with_temperature() {
        let d = Description::default_vehicle();
        let beam = Beam::new(&d, 3).unwrap();
        let cold = beam.frequencies(37.0 + ZERO_CELSIUS).unwrap();
        assert!((cold[0] - d.structure.first_mode_frequency).abs() < 1e-9);
        // The Ritz frequencies of the uniform beam (1e-9, see validate_ritz_…).
        assert!((cold[1] / cold[0] - (frequency_root(2) / frequency_root(1)).powi(2)).abs() < 1e-9);
        let hot = beam.frequencies(500.0 + ZERO_CELSIUS).unwrap();
        assert!(hot.iter().zip(&cold).all(|(h, c)| h < c));
        // E(500)/E(37) = 0.730 (literature §6.3: 4.44e10/6.08e10).
        assert!((hot[0] / cold[0] - (0.7300_f64).sqrt()).abs() < 1e-3);
        assert!(beam.frequencies(2000.0 + ZERO_CELSIUS).is_err());
    }

    #[test]
    fn couplings_follow_the_mode_shapes() {
        let d = Description::default_vehicle();
        let beam = Beam::new(&d, 2).unwrap();
        let x = [0.0, 10.0, 30.48];
        let w = beam.panel_velocity(&x, &[1.0, 0.0]);
        assert!((w[0] - beam.modes[0].value(0.0)).abs() < 1e-15);
        // Positive η tilts the nose up.
        assert!(beam.section_rotation(0.0, &[0.1, 0.0]) > 0.0);
        let n = beam.generalized_forces(&x, &[1.0, 1.0, 1.0]).unwrap();
        assert_eq!(n.len(), 2);
        assert!(beam.generalized_forces(&x, &[1.0]).is_err());
    }
}
