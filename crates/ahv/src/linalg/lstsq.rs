//! Linear least squares.

use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use nalgebra::{DMatrix, DVector};

use super::{check_dim, check_finite, from_faer, to_faer};
use crate::error::{Error, Result};

/// The least-squares solution of `A x ≈ b`: the `x` minimising `‖A x − b‖₂`, and among
/// those (when `A` is rank-deficient or has fewer rows than columns) the one of least norm.
///
/// `A` (m × n) is factored by Householder QR with column pivoting, `A P = Q R`
/// (faer's `Mat::col_piv_qr`; Golub & Van Loan, *Matrix Computations*, 4th ed., §5.4.2). With
/// m ≥ n and every `|R_kk| > max(m, n) ε |R_00|` (full numerical rank) the solution is
/// `P R⁻¹ Qᵀ b` (faer's `SolveLstsq::solve_lstsq`); otherwise it is the truncated-SVD
/// minimum-norm solution `Σ_{σᵢ > max(m, n) ε σ₁} vᵢ (uᵢᵀ b)/σᵢ` (faer's `Mat::thin_svd`;
/// Golub & Van Loan §5.5.4).
///
/// # Errors
/// - [`Error::OutOfRange`] if `b` does not have as many rows as `A`, or an entry is not
///   finite.
/// - [`Error::NoConvergence`] if faer's SVD does not converge (rank-deficient or wide
///   case only; `iterations` 0: faer does not report the count).
pub fn least_squares(a: &DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>> {
    let (m, n) = a.shape();
    check_dim("rows of b (least squares: as many as A has)", b.nrows(), m)?;
    check_finite("entry of A (least squares)", a.iter())?;
    check_finite("entry of b (least squares)", b.iter())?;
    if n == 0 {
        return Ok(DVector::zeros(0));
    }
    if m == 0 {
        return Ok(DVector::zeros(n));
    }
    let fa = to_faer(a);
    let rhs = Mat::<f64>::from_fn(m, 1, |i, _| b[i]);
    let tol = m.max(n) as f64 * f64::EPSILON;
    if m >= n {
        let qr = fa.col_piv_qr();
        let r = qr.R();
        let r00 = r[(0, 0)].abs();
        if r00 > 0.0 && (0..n).all(|k| r[(k, k)].abs() > tol * r00) {
            let x = from_faer(qr.solve_lstsq(&rhs).as_ref());
            return Ok(DVector::from_fn(n, |i, _| x[(i, 0)]));
        }
    }
    let svd = fa.thin_svd().map_err(|_| Error::NoConvergence {
        solver: "SVD (faer thin_svd)",
        iterations: 0, // faer does not report its count
    })?;
    let (u, s, v) = (svd.U(), svd.S(), svd.V());
    let k = s.dim();
    let smax = (0..k).map(|i| s[i]).fold(0.0, f64::max);
    let mut x = DVector::<f64>::zeros(n);
    for i in (0..k).filter(|&i| s[i] > tol * smax) {
        let coefficient = (0..m).map(|r| u[(r, i)] * b[r]).sum::<f64>() / s[i];
        for j in 0..n {
            x[j] += v[(j, i)] * coefficient;
        }
    }
    Ok(x)
}
