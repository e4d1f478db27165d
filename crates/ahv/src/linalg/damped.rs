//! The damped Gauss–Newton (Levenberg–Marquardt) step with unknowns held on their bounds.

use nalgebra::{DMatrix, DVector};

/// The Levenberg–Marquardt step for residual `r` with Jacobian `J` at damping `λ`: the `Δ`
/// solving `(JᵀJ + λ diag JᵀJ) Δ = −Jᵀ r` (Marquardt, J. SIAM 11, 1963; Nocedal & Wright,
/// *Numerical Optimization*, 2nd ed., §10.3), with every unknown `k` where `held[k]` kept
/// fixed: its row and column leave the system and `Δ_k = 0` (projected Gauss–Newton on a
/// box; Kelley, *Iterative Methods for Optimization*, §5.5). A zero diagonal of `JᵀJ` is
/// damped as 1e-12, so an unknown the residual does not see still gets a finite step.
///
/// `None` when the damped system is singular (LU breaks down): raise λ and retry.
pub fn damped_step(
    j: &DMatrix<f64>,
    r: &DVector<f64>,
    lambda: f64,
    held: &[bool],
) -> Option<DVector<f64>> {
    let jtj = j.transpose() * j;
    let mut rhs = -(j.transpose() * r);
    let mut a = jtj.clone();
    for k in 0..a.nrows() {
        a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
    }
    for (k, _) in held.iter().enumerate().filter(|(_, h)| **h) {
        a.row_mut(k).fill(0.0);
        a.column_mut(k).fill(0.0);
        a[(k, k)] = 1.0;
        rhs[k] = 0.0;
    }
    let step = a.lu().solve(&rhs)?;
    step.iter().all(|v| v.is_finite()).then_some(step)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undamped_it_is_the_gauss_newton_step_and_damping_shortens_it() {
        // Square, well-posed: λ → 0 gives Newton's Δ = −J⁻¹ r.
        let j = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
        let r = DVector::from_column_slice(&[1.0, 2.0]);
        let newton = -j.clone().lu().solve(&r).unwrap();
        let step = damped_step(&j, &r, 0.0, &[false, false]).unwrap();
        assert!((step - &newton).norm() < 1e-14);
        let damped = damped_step(&j, &r, 10.0, &[false, false]).unwrap();
        assert!(damped.norm() < newton.norm());
        // Large λ turns it into scaled steepest descent, −(Jᵀr)_k / (λ (JᵀJ)_kk).
        let big = 1e8;
        let sd = damped_step(&j, &r, big, &[false, false]).unwrap();
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        for k in 0..2 {
            let expect = -g[k] / (big * jtj[(k, k)]);
            assert!((sd[k] / expect - 1.0).abs() < 1e-6, "{sd} vs {expect}");
        }
    }

    #[test]
    fn a_held_unknown_does_not_move_and_the_rest_solve_the_reduced_system() {
        let j = DMatrix::from_row_slice(3, 3, &[1.0, 0.5, 0.0, 0.2, 2.0, 0.3, 0.0, 0.1, 1.5]);
        let r = DVector::from_column_slice(&[1.0, 2.0, 3.0]);
        let step = damped_step(&j, &r, 0.0, &[false, true, false]).unwrap();
        assert_eq!(step[1], 0.0);
        // The free unknowns minimise ‖J_free Δ_free + r‖: the normal equations of the
        // columns 0 and 2 alone.
        let jf = DMatrix::from_columns(&[j.column(0).into_owned(), j.column(2).into_owned()]);
        let expect = -(jf.transpose() * &jf)
            .lu()
            .solve(&(jf.transpose() * &r))
            .unwrap();
        assert!((step[0] - expect[0]).abs() < 1e-13 && (step[2] - expect[1]).abs() < 1e-13);
    }

    #[test]
    fn a_singular_system_is_none() {
        let j = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let r = DVector::from_column_slice(&[1.0, 1.0]);
        assert!(damped_step(&j, &r, 0.0, &[false, false]).is_none());
        assert!(damped_step(&j, &r, 1e-3, &[false, false]).is_some());
    }
}
