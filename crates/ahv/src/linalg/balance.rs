//! Diagonal balancing before a non-symmetric eigenvalue problem.

use nalgebra::DMatrix;

/// Balances `a` by a diagonal similarity `Ã = D⁻¹ A D` with `D = diag(d)`, whose entries are
/// powers of two (so the scaling is exact), until each off-diagonal row and column norm pair
/// is within a factor 2 (Parlett & Reinsch, Numer. Math. 13, 1969; Golub & Van Loan, *Matrix
/// Computations*, 4th ed., §7.5.7; LAPACK `dgebal` with job `'S'`). States in very
/// different units (m, rad, m/s) otherwise cost the eigenvectors digits.
///
/// Eigenvalues are unchanged; a right eigenvector ṽ of `Ã` is `v = D ṽ` for `A`, a left
/// eigenvector row `w̃ᴴ` is `wᴴ = w̃ᴴ D⁻¹`.
pub(super) fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut m = a.clone();
    let mut d = vec![1.0; n];
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let col: f64 = (0..n).filter(|&k| k != i).map(|k| m[(k, i)].abs()).sum();
            let row: f64 = (0..n).filter(|&k| k != i).map(|k| m[(i, k)].abs()).sum();
            if col == 0.0 || row == 0.0 {
                continue;
            }
            let (mut c, mut r, mut f) = (col, row, 1.0);
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c > r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if c + r < 0.95 * (col + row) {
                converged = false;
                d[i] *= f;
                for k in 0..n {
                    m[(i, k)] /= f;
                    m[(k, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    (m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balancing_is_an_exact_similarity_that_evens_rows_and_columns() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1e6, 0.0, 1e-6, 2.0, 1e3, 0.0, 1e-3, 3.0]);
        let (b, d) = balance(&a);
        for i in 0..3 {
            for j in 0..3 {
                // Powers of two: exact.
                assert_eq!(b[(i, j)], a[(i, j)] / d[i] * d[j]);
            }
        }
        assert!(b.amax() < 10.0, "{b}");
    }
}
