//! Participation factors of the modes of a linear system.

use super::Eigen;

/// Participation factors `p[i][k]`: the share of state k in mode i,
/// `p_ki = |w_ik v_ki| / Σ_k |w_ik v_ki|` with `vᵢ` the right and `wᵢ` the left
/// eigenvector of mode i (Pérez-Arriaga, Verghese & Schweppe, "Selective modal analysis
/// with applications to electric power systems, Part I", IEEE Trans. PAS-101, 1982), as
/// `crate::linear::modes` defines them. Each mode's row sums to 1; the factors do not
/// depend on the scaling of the eigenvectors nor on the states' units, and conjugate modes
/// have the same row.
///
/// The rows follow `eigen.values`.
pub fn participation(eigen: &Eigen) -> Vec<Vec<f64>> {
    let n = eigen.values.len();
    (0..n)
        .map(|i| {
            let raw: Vec<f64> = (0..n)
                .map(|k| (eigen.left[(i, k)] * eigen.right[(k, i)]).norm())
                .collect();
            // wᵢᴴ vᵢ = 1 bounds the sum below by 1 (triangle inequality).
            let total: f64 = raw.iter().sum();
            raw.iter().map(|p| p / total).collect()
        })
        .collect()
}
