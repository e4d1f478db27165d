//! Dense linear algebra behind one thin interface, so the backend stays replaceable and each
//! routine is tested on its own.
//!
//! Inputs and outputs are `nalgebra` matrices (the rest of the crate speaks `nalgebra`); the
//! work is done by [faer](https://docs.rs/faer/0.24) 0.24, converted inside:
//!
//! - [`eig`]: eigenvalues with right and left eigenvectors of a real non-symmetric matrix
//!   (Hessenberg reduction and Francis QR to the real Schur form, then triangular
//!   back-substitution: `faer::linalg::evd::evd_real`; Golub & Van Loan, *Matrix
//!   Computations*, 4th ed., §7.5), after a Parlett–Reinsch balancing.
//! - [`participation`]: participation factors from those eigenvectors (Pérez-Arriaga,
//!   Verghese & Schweppe, IEEE Trans. PAS-101, 1982).
//! - [`transmission_zeros`]: finite generalized eigenvalues of the Rosenbrock system pencil
//!   by the QZ algorithm (`faer::linalg::gevd::gevd_real`; Golub & Van Loan §7.7; Emami-Naeini
//!   & Van Dooren, Automatica 18, 1982).
//! - [`jacobian`]: exact Jacobians of any function by forward-mode dual numbers, one pass
//!   per column; [`model_jacobian`]: a model's `A`, `B` from its directional derivatives
//!   ([`crate::model::Model::derivatives_along`]: the coupled vehicle's SIMD tangent pass).
//! - [`least_squares`]: `min ‖Ax − b‖₂` by Householder QR with column pivoting, or by the
//!   truncated SVD when `A` is rank-deficient (Golub & Van Loan §5.4–5.5).
//! - [`damped_step`]: the Levenberg–Marquardt step with unknowns held on their bounds, the
//!   linear algebra of the trim's bounded iteration ([`crate::trim`] keeps the policy: the
//!   bounds, the thermal-choking projection, λ, the stopping rules, which are the trim's).
//! - [`lyapunov`] and [`care`]: the continuous Lyapunov equation by its Kronecker form, and
//!   the stabilising solution of the algebraic Riccati equation by the matrix sign function
//!   of the Hamiltonian with Newton–Kleinman polishing (Roberts 1980; Byers 1987; Kleinman
//!   1968), the linear algebra of [`crate::control`]'s LQR.
//!
//! Every routine checks its inputs are finite and returns a typed [`Error`] rather than
//! panicking on them.

use faer::Mat;
use nalgebra::DMatrix;

use crate::error::{Error, Limit, Result};

mod balance;
mod damped;
mod eig;
mod jacobian;
mod lstsq;
mod participation;
mod riccati;
mod zeros;

pub use damped::damped_step;
pub use eig::{Eigen, eig};
pub use jacobian::{jacobian, model_jacobian};
pub use lstsq::least_squares;
pub use participation::participation;
pub use riccati::{MAX_ORDER, care, care_residual, lyapunov};
pub use zeros::transmission_zeros;

/// Copies a `nalgebra` matrix into a faer one.
fn to_faer(a: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Copies a faer matrix into a `nalgebra` one.
fn from_faer(a: faer::MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Largest entry magnitude the dense routines take: beyond it products of two entries (a
/// Schur step, a balancing scale, a Riccati term) overflow, and an eigenvalue of 1.8e308
/// came out as `inf` from an `Ok`.
pub const MAX_ENTRY: f64 = 1e150;

/// The first entry of `values` that is not finite or is beyond ±[`MAX_ENTRY`], as an
/// [`Error::OutOfRange`] naming `quantity`.
fn check_finite<'a>(
    quantity: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<()> {
    match values
        .into_iter()
        .find(|v| v.is_nan() || v.abs() > MAX_ENTRY)
    {
        Some(&value) => Err(Error::OutOfRange {
            quantity,
            value,
            limit: Limit::Within(-MAX_ENTRY, MAX_ENTRY),
        }),
        None => Ok(()),
    }
}

/// `Err(OutOfRange)` unless `got == want` (a dimension named by `quantity`).
fn check_dim(quantity: &'static str, got: usize, want: usize) -> Result<()> {
    if got == want {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            quantity,
            value: got as f64,
            limit: Limit::Within(want as f64, want as f64),
        })
    }
}

#[cfg(test)]
mod tests;
