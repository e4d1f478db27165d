//! The continuous Lyapunov and algebraic Riccati equations.
//!
//! - Lyapunov: `Aᵀ X + X A + C = 0`, solved as the Kronecker system
//!   `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = −vec C` by LU (Golub & Van Loan, *Matrix Computations*, 4th
//!   ed., §7.6.3): `n² × n²`, so kept to small `n` ([`MAX_ORDER`]), which is what a
//!   control-design model is.
//! - Riccati (CARE): `Aᵀ X + X A − X G X + Q = 0`, `G = B R⁻¹ Bᵀ`, for the stabilising
//!   `X = Xᵀ ⪰ 0`. The stable invariant subspace `[I; X]` of the Hamiltonian
//!   `H = [A −G; −Q −Aᵀ]` is the kernel of `sign(H) + I`, and the sign is the limit of the
//!   Newton iteration `Z ← (c Z + (c Z)⁻¹)/2` with Byers' determinant scaling
//!   `c = |det Z|^{−1/2n}` (Roberts, Int. J. Control 32, 1980; Byers, Linear Algebra Appl. 85,
//!   1987). The estimate is then polished by Newton–Kleinman steps — each a Lyapunov solve
//!   of the closed loop (Kleinman, IEEE Trans. AC-13, 1968) — until the residual stops
//!   falling, so the result is accurate to the equation's conditioning, not the iteration's.

use nalgebra::{DMatrix, DVector};

use super::{check_dim, check_finite};
use crate::error::{Error, Limit, Result};

/// Largest order these dense solvers take (the Kronecker system is `n² × n²`).
pub const MAX_ORDER: usize = 40;

fn check_order(quantity: &'static str, n: usize) -> Result<()> {
    if (1..=MAX_ORDER).contains(&n) {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            quantity,
            value: n as f64,
            limit: Limit::Within(1.0, MAX_ORDER as f64),
        })
    }
}

/// Solves `Aᵀ X + X A + C = 0` for X.
///
/// # Errors
/// [`Error::OutOfRange`] for non-finite or mismatched inputs or an order above
/// [`MAX_ORDER`]; [`Error::Design`] when `A` and `−A` share an eigenvalue (no unique
/// solution, e.g. a pole on the imaginary axis).
pub fn lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    check_order("Lyapunov order", n)?;
    check_dim("Lyapunov A columns", a.ncols(), n)?;
    check_dim("Lyapunov C rows", c.nrows(), n)?;
    check_dim("Lyapunov C columns", c.ncols(), n)?;
    check_finite("Lyapunov A", a.iter())?;
    check_finite("Lyapunov C", c.iter())?;
    // vec(Aᵀ X) = (I ⊗ Aᵀ) vec X and vec(X A) = (Aᵀ ⊗ I) vec X, column-major vec.
    let mut k = DMatrix::<f64>::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            let row = i + j * n;
            for l in 0..n {
                k[(row, l + j * n)] += a[(l, i)];
                k[(row, i + l * n)] += a[(l, j)];
            }
        }
    }
    let rhs = DVector::from_iterator(n * n, c.iter().map(|v| -v));
    let x = k.lu().solve(&rhs).ok_or_else(|| Error::Design {
        reason: "the Lyapunov equation has no unique solution (A and −A share an eigenvalue)"
            .into(),
    })?;
    check_finite("Lyapunov solution", x.iter())?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    Ok(symmetric(&x))
}

fn symmetric(x: &DMatrix<f64>) -> DMatrix<f64> {
    (x + x.transpose()) * 0.5
}

/// The relative residual of the CARE at `x`: `‖AᵀX + XA − XGX + Q‖_F` over the sum of the
/// terms' norms.
pub fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let ax = a.transpose() * x;
    let xgx = x * g * x;
    let r = &ax + ax.transpose() - &xgx + q;
    r.norm() / (2.0 * ax.norm() + xgx.norm() + q.norm()).max(f64::MIN_POSITIVE)
}

/// Sign-iteration steps before giving up (it converges quadratically, typically in 10–20).
const SIGN_ITERATIONS: usize = 100;
/// Newton–Kleinman polishing steps at most.
const POLISH_ITERATIONS: usize = 8;

/// The stabilising solution of `Aᵀ X + X A − X B R⁻¹ Bᵀ X + Q = 0`.
///
/// # Errors
/// [`Error::OutOfRange`] for non-finite or mismatched inputs, an order above
/// [`MAX_ORDER`], or an `R` that is not positive definite; [`Error::Design`] when no
/// stabilising solution exists — `(A, B)` not stabilisable or `(A, Q)` with an unobservable
/// mode on the imaginary axis; [`Error::NoConvergence`] if the sign iteration stalls.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let m = b.ncols();
    check_order("Riccati order", n)?;
    check_order("Riccati inputs (columns of B)", m)?;
    check_dim("Riccati A columns", a.ncols(), n)?;
    check_dim("Riccati B rows", b.nrows(), n)?;
    check_dim("Riccati Q rows", q.nrows(), n)?;
    check_dim("Riccati Q columns", q.ncols(), n)?;
    check_dim("Riccati R rows", r.nrows(), m)?;
    check_dim("Riccati R columns", r.ncols(), m)?;
    for (name, mat) in [
        ("Riccati A", a),
        ("Riccati B", b),
        ("Riccati Q", q),
        ("Riccati R", r),
    ] {
        check_finite(name, mat.iter())?;
    }
    // The eigenvalue only for the message: computed when the factorisation fails.
    let r_chol = symmetric(r).cholesky().ok_or_else(|| Error::OutOfRange {
        quantity: "Riccati R (positive definite)",
        value: r.symmetric_eigenvalues().min(),
        limit: Limit::Above(0.0),
    })?;
    let g = symmetric(&(b * r_chol.solve(&b.transpose())));
    let q = symmetric(q);

    // The Hamiltonian and its sign.
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-&g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-&q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let no_solution = || Error::Design {
        reason: "the Riccati equation has no stabilising solution: (A, B) is not stabilisable \
                 or a mode on the imaginary axis is unobservable in Q"
            .into(),
    };
    let mut converged = false;
    let mut last_change = f64::INFINITY;
    for _ in 0..SIGN_ITERATIONS {
        let lu = z.clone().lu();
        // log|det Z| from U's diagonal: the determinant itself over- or underflows at
        // larger orders.
        let u = lu.u();
        let log_det: f64 = (0..2 * n).map(|i| u[(i, i)].abs().ln()).sum();
        if !log_det.is_finite() {
            return Err(no_solution());
        }
        let inv = lu.try_inverse().ok_or_else(no_solution)?;
        let c = (-log_det / (2 * n) as f64).exp();
        let next = (&z * c + inv / c) * 0.5;
        check_finite("Riccati sign iterate", next.iter())?;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        // Converged at round-off, or stalled on the round-off floor of an ill-conditioned
        // Hamiltonian (the Newton–Kleinman polish below finishes the job).
        if change <= 1e-13 || (change <= 1e-8 && change >= last_change) {
            converged = true;
            break;
        }
        last_change = change;
    }
    if !converged {
        return Err(Error::NoConvergence {
            solver: "Riccati matrix-sign iteration",
            iterations: SIGN_ITERATIONS,
        });
    }

    // [W12; W22 + I] X = −[W11 + I; W21], column by column in the least-squares sense.
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + DMatrix::identity(n, n)));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + DMatrix::identity(n, n))));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let mut x = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        let col = super::least_squares(&lhs, &rhs.column(j).into_owned())?;
        x.set_column(j, &col);
    }
    let mut x = symmetric(&x);

    // Newton–Kleinman polish: X ← solution of (A − G X)ᵀ X' + X' (A − G X) + Q + X G X = 0.
    let mut residual = care_residual(a, &g, &q, &x);
    for _ in 0..POLISH_ITERATIONS {
        if residual <= 1e-15 {
            break;
        }
        let closed = a - &g * &x;
        let next = match lyapunov(&closed, &(&q + &x * &g * &x)) {
            Ok(next) => next,
            Err(_) => break,
        };
        let r_next = care_residual(a, &g, &q, &next);
        if r_next >= residual {
            break;
        }
        x = next;
        residual = r_next;
    }
    // The stabilising solution makes A − G X Hurwitz; anything else is not the one sought.
    let closed = a - &g * &x;
    let eig = super::eig(&closed)?;
    if eig.values.iter().any(|l| l.re >= 0.0) {
        return Err(no_solution());
    }
    if residual > 1e-8 {
        return Err(Error::Design {
            reason: format!(
                "the Riccati solution satisfies its equation only to {residual:.1e} (relative): \
                 the problem is too ill-conditioned (weights or model scaling)"
            ),
        });
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_integrator_has_its_closed_form() {
        // ẍ = u, Q = I, R = 1: X = [[√3, 1], [1, √3]], K = [1, √3] (Anderson & Moore,
        // *Optimal Control: Linear Quadratic Methods*, 1990, §3.2-style closed form).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let x = care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        let s3 = 3f64.sqrt();
        let want = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
        assert!((&x - &want).abs().max() < 1e-13, "{x}");
    }

    #[test]
    fn scalar_riccati_is_the_positive_root() {
        // a x + x a − x² b²/r + q = 0 → x = r(a + √(a² + b² q / r))/b².
        let (a, b, q, r) = (1.5, 2.0, 3.0, 0.5);
        let x = care(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b),
            &DMatrix::from_element(1, 1, q),
            &DMatrix::from_element(1, 1, r),
        )
        .unwrap();
        let want = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
        assert!((x[(0, 0)] - want).abs() < 1e-14 * want);
    }

    #[test]
    fn lyapunov_of_a_stable_matrix_matches_its_integral() {
        // For A = diag(−1, −2), C = I: X = diag(1/2, 1/4).
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]);
        let x = lyapunov(&a, &DMatrix::identity(2, 2)).unwrap();
        assert!((x[(0, 0)] - 0.5).abs() < 1e-15 && (x[(1, 1)] - 0.25).abs() < 1e-15);
        assert!(x[(0, 1)].abs() < 1e-15);
    }

    #[test]
    fn random_systems_satisfy_the_equation_and_are_stabilised() {
        // Deterministic pseudo-random unstable systems of order 2–12 with two inputs.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for n in 2..=12 {
            let a = DMatrix::from_fn(n, n, |_, _| next() * 2.0);
            let b = DMatrix::from_fn(n, 2, |_, _| next());
            let q = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 + next().abs() } else { 0.0 });
            let r = DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 0.5]);
            let x = care(&a, &b, &q, &r).unwrap();
            let g = &b * r.clone().try_inverse().unwrap() * b.transpose();
            let res = care_residual(&a, &g, &q, &x);
            // A backward error of a few thousand ε at these orders.
            assert!(res < 1e-12, "n = {n}: {res:e}");
            assert!(x.symmetric_eigenvalues().min() > 0.0, "X ≻ 0 for Q ≻ 0");
        }
    }

    #[test]
    fn a_hamiltonian_whose_determinant_overflows_is_solved() {
        // A, B, Q, R all scaled by s leave X unchanged (the equation scales by s), while
        // det H scales by s^2n: with n = 30 and s = 1e6, |det H| ≈ 1e360 overflows f64, which
        // the sign iteration's scaling must not need.
        let n = 30;
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        // Fully actuated, so X is well conditioned and the test is about the scaling alone.
        let a = DMatrix::from_fn(n, n, |_, _| next());
        let b = DMatrix::from_fn(n, n, |i, j| next() * 0.3 + if i == j { 1.0 } else { 0.0 });
        let (q, r) = (DMatrix::identity(n, n), DMatrix::identity(n, n));
        let x0 = care(&a, &b, &q, &r).unwrap();
        let s = 1e6;
        let x = care(&(&a * s), &(&b * s), &(&q * s), &(&r * s)).unwrap();
        let rel = (&x - &x0).norm() / x0.norm();
        assert!(rel < 1e-10, "{rel:e}");
    }

    #[test]
    fn an_uncontrollable_unstable_mode_has_no_stabilising_solution() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let e = care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap_err();
        assert!(matches!(e, Error::Design { .. }), "{e}");
        let e = care(
            &a,
            &b,
            &DMatrix::identity(2, 2),
            &DMatrix::from_element(1, 1, -1.0),
        );
        assert!(matches!(e, Err(Error::OutOfRange { .. })));
    }
}
