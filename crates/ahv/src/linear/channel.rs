//! One input–output channel of a linear model `ẋ = Ax + Bu, y = Cx + Du`: its factored
//! transfer function, its frequency response, and time responses to piecewise-constant
//! inputs by exact discretisation.
//!
//! - Factored form `G(s) = k Π(s − zᵢ)/Π(s − pⱼ)` with the zeros of [`super::siso_zeros`],
//!   the poles the eigenvalues of A and `k = c Aʳ⁻¹ b` the first non-zero Markov parameter,
//!   r = n − m the relative degree (Kailath, *Linear Systems*, §2.2).
//! - `G(jω) = c (jωI − A)⁻¹ b + d` by a complex LU solve.
//! - Zero-order-hold discretisation `Φ = e^{AΔt}`, `Γ = ∫₀^Δt e^{Aτ} dτ B` from the
//!   exponential of the augmented matrix `[[A, B], [0, 0]]Δt` (Van Loan, IEEE TAC 23, 1978):
//!   exact for inputs constant over each step.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use super::{Output, StateSpace, siso_zeros};
use crate::error::{Error, Limit, Result, check};

/// A factored single-input single-output transfer function.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferFunction {
    /// Input name with unit.
    pub input: &'static str,
    /// Output name with unit.
    pub output: &'static str,
    /// High-frequency gain k (output unit per input unit × s^(m−n)).
    pub gain: f64,
    /// Zeros `[re, im]`, by increasing magnitude.
    pub zeros: Vec<[f64; 2]>,
    /// Poles `[re, im]`, by increasing magnitude.
    pub poles: Vec<[f64; 2]>,
}

impl TransferFunction {
    /// G(s) from the factored form.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        let f = |roots: &[[f64; 2]]| {
            roots.iter().fold(Complex::new(1.0, 0.0), |acc, r| {
                acc * (s - Complex::new(r[0], r[1]))
            })
        };
        f(&self.zeros) / f(&self.poles) * self.gain
    }
}

fn column(m: &DMatrix<f64>, j: usize) -> Vec<f64> {
    m.column(j).iter().copied().collect()
}

fn row(m: &DMatrix<f64>, i: usize) -> Vec<f64> {
    m.row(i).iter().copied().collect()
}

fn output_row(ss: &StateSpace, output: Output) -> Result<usize> {
    ss.outputs
        .iter()
        .position(|&o| o == output)
        .ok_or(Error::OutOfRange {
            quantity: "output of the linear model (not among its outputs)",
            value: f64::NAN,
            limit: Limit::Finite,
        })
}

fn check_input(ss: &StateSpace, input: usize) -> Result<()> {
    check(
        "input index of the linear model",
        input as f64,
        Limit::Within(0.0, ss.b.ncols() as f64 - 1.0),
    )
}

/// The factored transfer function from input column `input` to `output`.
///
/// # Errors
/// An input or output the model does not have; an identically zero channel.
pub fn transfer_function(
    ss: &StateSpace,
    input: usize,
    output: Output,
) -> Result<TransferFunction> {
    check_input(ss, input)?;
    let i = output_row(ss, output)?;
    let (b, c) = (column(&ss.b, input), row(&ss.c, i));
    let zeros = siso_zeros(&ss.a, &b, &c)?;
    let n = ss.a.nrows();
    let r = n - zeros.len();
    // k = c A^(r−1) b.
    let mut v = DVector::from_vec(b);
    for _ in 1..r {
        v = &ss.a * v;
    }
    let gain = DVector::from_vec(c).dot(&v);
    let mut poles: Vec<Complex<f64>> = ss.a.complex_eigenvalues().iter().copied().collect();
    poles.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
    Ok(TransferFunction {
        input: super::INPUT_NAMES[input],
        output: output.name(),
        gain,
        zeros: zeros.iter().map(|z| [z.re, z.im]).collect(),
        poles: poles.iter().map(|p| [p.re, p.im]).collect(),
    })
}

/// `G(jω)` of the channel at each frequency (rad/s).
///
/// # Errors
/// An input or output the model does not have; a frequency at a pole.
pub fn frequency_response(
    ss: &StateSpace,
    input: usize,
    output: Output,
    omegas: &[f64],
) -> Result<Vec<Complex<f64>>> {
    check_input(ss, input)?;
    let i = output_row(ss, output)?;
    let n = ss.a.nrows();
    let b = DVector::from_fn(n, |k, _| Complex::new(ss.b[(k, input)], 0.0));
    let c = DVector::from_fn(n, |k, _| Complex::new(ss.c[(i, k)], 0.0));
    let d = ss.d[(i, input)];
    omegas
        .iter()
        .map(|&w| {
            check("frequency (rad/s)", w, Limit::AtLeast(0.0))?;
            let m = DMatrix::from_fn(n, n, |r, k| {
                let a = Complex::new(-ss.a[(r, k)], 0.0);
                if r == k { a + Complex::new(0.0, w) } else { a }
            });
            let x = m.lu().solve(&b).ok_or(Error::NonFinite {
                quantity: "frequency response at a pole",
            })?;
            Ok(c.dot(&x) + d)
        })
        .collect()
}

/// The outputs (every row of C) at `0, Δt, 2Δt, …, duration` from x = 0 under inputs
/// `u(t)`, held constant over each step (zero-order hold, exact).
///
/// # Errors
/// A step or duration out of range, or more than 10⁶ samples.
pub fn time_response(
    ss: &StateSpace,
    u: impl Fn(f64) -> Vec<f64>,
    dt: f64,
    duration: f64,
) -> Result<Vec<(f64, Vec<f64>)>> {
    check("time step (s)", dt, Limit::Above(0.0))?;
    check("duration (s)", duration, Limit::Within(0.0, 1e6 * dt))?;
    let (n, m) = (ss.a.nrows(), ss.b.ncols());
    let mut aug = DMatrix::<f64>::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(&ss.a * dt));
    aug.view_mut((0, n), (n, m)).copy_from(&(&ss.b * dt));
    let e = aug.exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, m)).into_owned();
    let steps = (duration / dt + 1e-9).floor() as usize;
    let mut x = DVector::<f64>::zeros(n);
    let mut out = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = k as f64 * dt;
        let uk = DVector::from_vec(u(t));
        let y = &ss.c * &x + &ss.d * &uk;
        if y.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "linear time response",
            });
        }
        out.push((t, y.iter().copied().collect()));
        x = &phi * x + &gamma * uk;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẋ₁ = x₂, ẋ₂ = −2x₁ − 3x₂ + u, y = x₁ + x₂: G(s) = (s + 1)/((s + 1)(s + 2)) with the
    /// (uncancelled) zero −1, poles −1 and −2, k = 1 (Ogata, *Modern Control Engineering*,
    /// the companion form of §2-4).
    fn second_order() -> StateSpace {
        StateSpace {
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
            b: DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 0.0]),
            c: DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            d: DMatrix::zeros(1, 2),
            outputs: vec![Output::FlightPath],
        }
    }

    #[test]
    fn validate_a_companion_form_factors_as_ogata() {
        let tf = transfer_function(&second_order(), 0, Output::FlightPath).unwrap();
        assert!((tf.gain - 1.0).abs() < 1e-12);
        assert_eq!(tf.zeros.len(), 1);
        assert!((tf.zeros[0][0] + 1.0).abs() < 1e-10 && tf.zeros[0][1] == 0.0);
        assert!((tf.poles[0][0] + 1.0).abs() < 1e-10 && (tf.poles[1][0] + 2.0).abs() < 1e-10);
    }

    #[test]
    fn the_factored_form_is_the_resolvent() {
        let ss = second_order();
        let tf = transfer_function(&ss, 0, Output::FlightPath).unwrap();
        let w = [0.0, 0.3, 1.0, 7.0, 100.0];
        let g = frequency_response(&ss, 0, Output::FlightPath, &w).unwrap();
        for (&w, g) in w.iter().zip(g) {
            let f = tf.eval(Complex::new(0.0, w));
            assert!(
                (f - g).norm() <= 1e-12 * g.norm().max(1e-3),
                "{w}: {f} vs {g}"
            );
            // 1/(jω + 2), closed form.
            let exact = Complex::new(1.0, 0.0) / Complex::new(2.0, w);
            assert!((g - exact).norm() < 1e-14);
        }
    }

    #[test]
    fn validate_the_step_response_is_the_closed_form() {
        // Unit step: y(t) = ½(1 − e^{−2t}) (the 1/(s + 2) the zero leaves).
        let ss = second_order();
        let y = time_response(&ss, |_| vec![1.0, 0.0], 0.01, 2.0).unwrap();
        assert_eq!(y.len(), 201);
        for (t, y) in &y {
            let exact = 0.5 * (1.0 - (-2.0 * t).exp());
            assert!((y[0] - exact).abs() < 1e-12, "{t}: {} vs {exact}", y[0]);
        }
    }

    #[test]
    fn bad_channels_and_steps_are_refused() {
        let ss = second_order();
        assert!(transfer_function(&ss, 2, Output::FlightPath).is_err());
        assert!(transfer_function(&ss, 0, Output::Speed).is_err());
        assert!(time_response(&ss, |_| vec![1.0, 0.0], 0.0, 1.0).is_err());
        assert!(time_response(&ss, |_| vec![1.0, 0.0], 1e-9, 1.0).is_err());
    }
}
