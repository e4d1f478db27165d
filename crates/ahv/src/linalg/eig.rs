//! Eigenvalues and right and left eigenvectors of a real non-symmetric matrix.

use faer::Mat;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use nalgebra::{Complex, DMatrix};

use super::balance::balance;
use super::{check_dim, check_finite, to_faer};
use crate::error::{Error, Result};

/// The eigendecomposition `A V = V Λ`, `W A = Λ W`, `W V = I` of a real square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// The eigenvalues λᵢ in the order faer's real Schur form leaves them; a complex
    /// conjugate pair is adjacent. A real eigenvalue has an imaginary part of exactly 0.
    pub values: Vec<Complex<f64>>,
    /// Right eigenvectors `vᵢ` as the columns of `V` (`A vᵢ = λᵢ vᵢ`), each of unit 2-norm.
    pub right: DMatrix<Complex<f64>>,
    /// Left eigenvectors as the rows `wᵢᴴ` of `W` (`wᵢᴴ A = λᵢ wᵢᴴ`), scaled so that
    /// `wᵢᴴ vᵢ = 1`; for distinct eigenvalues `W V = I` up to round-off.
    pub left: DMatrix<Complex<f64>>,
}

/// Eigenvalues with right and left eigenvectors of the real non-symmetric matrix `a`.
///
/// `a` is first balanced by an exact power-of-two diagonal similarity (Parlett–Reinsch,
/// as LAPACK `dgeev` does); faer's `linalg::evd::evd_real` then reduces it to upper
/// Hessenberg form and by the implicit double-shift (Francis) QR algorithm to the real Schur
/// form `QᵀÃQ = T`, and back-substitutes in `T` for the right and left eigenvectors
/// (Golub & Van Loan, *Matrix Computations*, 4th ed., §7.4–7.6). The vectors are
/// unbalanced, the right ones scaled to unit norm and the left ones to `wᵢᴴ vᵢ = 1`.
///
/// The result is backward stable for the eigenvalues and vectors separately; `W` is not
/// computed as `V⁻¹`, so for a nearly defective matrix (tiny `|wᵢᴴ vᵢ|` before scaling)
/// the biorthogonality of distinct modes degrades with their condition numbers.
///
/// # Errors
/// - [`Error::OutOfRange`] if `a` is not square or has a non-finite entry.
/// - [`Error::NoConvergence`] if faer's QR iteration reports no convergence (`iterations`
///   0: faer does not report the count).
/// - [`Error::NonFinite`] if an eigenvector comes out non-finite, or a left eigenvector is
///   orthogonal to its right one (an exactly defective matrix).
pub fn eig(a: &DMatrix<f64>) -> Result<Eigen> {
    let n = a.nrows();
    check_dim("columns of a square matrix (eigenvalues)", a.ncols(), n)?;
    check_finite("matrix entry (eigenvalues)", a.iter())?;
    if n == 0 {
        return Ok(Eigen {
            values: vec![],
            right: DMatrix::zeros(0, 0),
            left: DMatrix::zeros(0, 0),
        });
    }
    let (balanced, d) = balance(a);
    let fa = to_faer(&balanced);
    let par = faer::Par::Seq;
    let mut s_re = Diag::<f64>::zeros(n);
    let mut s_im = Diag::<f64>::zeros(n);
    let mut u_left = Mat::<f64>::zeros(n, n);
    let mut u_right = Mat::<f64>::zeros(n, n);
    let mut buffer = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::Yes,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    ));
    evd::evd_real(
        fa.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        Some(u_left.as_mut()),
        Some(u_right.as_mut()),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|_| Error::NoConvergence {
        solver: "Francis QR (faer evd_real)",
        iterations: 0, // faer does not report its count
    })?;

    // faer packs a complex pair (λ, λ̄) as LAPACK does: columns j and j + 1 hold the real
    // and imaginary parts of the vector of λ = s_re[j] + i s_im[j]; λ̄ has the conjugate.
    let mut values = Vec::with_capacity(n);
    let mut right = DMatrix::<Complex<f64>>::zeros(n, n);
    let mut left = DMatrix::<Complex<f64>>::zeros(n, n); // columns uᵢ, uᵢᴴ A = λᵢ uᵢᴴ
    let mut j = 0;
    while j < n {
        let im = s_im[j];
        if im == 0.0 {
            values.push(Complex::new(s_re[j], 0.0));
            for i in 0..n {
                right[(i, j)] = Complex::new(u_right[(i, j)], 0.0);
                left[(i, j)] = Complex::new(u_left[(i, j)], 0.0);
            }
            j += 1;
        } else {
            if j + 1 == n {
                return Err(Error::NonFinite {
                    quantity: "eigenvalue pair (unpaired complex eigenvalue)",
                });
            }
            values.push(Complex::new(s_re[j], im));
            values.push(Complex::new(s_re[j], -im));
            for i in 0..n {
                let r = Complex::new(u_right[(i, j)], u_right[(i, j + 1)]);
                let l = Complex::new(u_left[(i, j)], u_left[(i, j + 1)]);
                right[(i, j)] = r;
                right[(i, j + 1)] = r.conj();
                left[(i, j)] = l;
                left[(i, j + 1)] = l.conj();
            }
            j += 2;
        }
    }

    // Undo the balancing (v = D ṽ, wᴴ = w̃ᴴ D⁻¹, i.e. u = D⁻¹ ũ) and normalise.
    let fail = |quantity| Error::NonFinite { quantity };
    let mut w = DMatrix::<Complex<f64>>::zeros(n, n);
    for k in 0..n {
        for i in 0..n {
            right[(i, k)] *= d[i];
            left[(i, k)] /= d[i];
        }
        let norm = right.column(k).norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(fail("right eigenvector"));
        }
        right.column_mut(k).unscale_mut(norm);
        // s = uᴴ v; the row wᴴ = uᴴ / s has wᴴ v = 1.
        let s: Complex<f64> = (0..n).map(|i| left[(i, k)].conj() * right[(i, k)]).sum();
        if !(s.norm().is_finite() && s.norm() > 0.0) {
            return Err(fail("left eigenvector"));
        }
        for i in 0..n {
            w[(k, i)] = left[(i, k)].conj() / s;
        }
        if w.row(k)
            .iter()
            .any(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(fail("left eigenvector"));
        }
    }
    Ok(Eigen {
        values,
        right,
        left: w,
    })
}
