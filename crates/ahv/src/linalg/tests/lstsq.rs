//! [`least_squares`].

use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::super::*;
use super::random_matrix;
use crate::error::Error;

#[test]
fn least_squares_recovers_an_exact_solution() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for (m, n) in [(1, 1), (5, 3), (20, 5), (40, 40), (60, 12)] {
        let a = random_matrix(&mut rng, m, n);
        let x = random_matrix(&mut rng, n, 1).column(0).into_owned();
        let b = &a * &x;
        let got = least_squares(&a, &b).unwrap();
        let e = (&got - &x).norm() / x.norm();
        assert!(e < 1e-12, "{m} × {n}: {e}");
    }
}

#[test]
fn least_squares_of_a_noisy_system_matches_the_normal_equations() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut worst = 0.0f64;
    for (m, n) in [(10, 2), (30, 6), (100, 10)] {
        let a = random_matrix(&mut rng, m, n);
        let x = random_matrix(&mut rng, n, 1).column(0).into_owned();
        let noise = random_matrix(&mut rng, m, 1).column(0).into_owned() * 0.1;
        let b = &a * &x + noise;
        let got = least_squares(&a, &b).unwrap();
        let normal = (a.transpose() * &a)
            .cholesky()
            .unwrap()
            .solve(&(a.transpose() * &b));
        let e = (&got - &normal).norm() / normal.norm();
        assert!(e < 1e-12, "{m} × {n}: {e}");
        // The residual is orthogonal to the columns.
        let r = &b - &a * &got;
        assert!((a.transpose() * r).norm() < 1e-12 * a.norm() * b.norm());
        worst = worst.max(e);
    }
    eprintln!("least squares vs normal equations (well conditioned): {worst:.3e}");
}

#[test]
fn least_squares_of_a_rank_deficient_or_wide_system_has_the_least_norm() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    // Columns 1 and 2 equal: the minimum-norm solution splits their weight evenly.
    let base = random_matrix(&mut rng, 8, 3);
    let a = DMatrix::from_fn(8, 4, |i, j| base[(i, if j == 3 { 2 } else { j })]);
    let b = &base * DVector::from_vec(vec![1.0, -2.0, 3.0]);
    let x = least_squares(&a, &b).unwrap();
    let want = DVector::from_vec(vec![1.0, -2.0, 1.5, 1.5]);
    assert!((&x - &want).norm() < 1e-12, "{x}");
    // Fewer equations than unknowns: x = Aᵀ (A Aᵀ)⁻¹ b.
    let a = random_matrix(&mut rng, 3, 7);
    let b = random_matrix(&mut rng, 3, 1).column(0).into_owned();
    let x = least_squares(&a, &b).unwrap();
    let want = a.transpose() * (&a * a.transpose()).cholesky().unwrap().solve(&b);
    assert!((&x - &want).norm() < 1e-12 * want.norm(), "{x} {want}");
    // A zero matrix: x = 0.
    let x = least_squares(&DMatrix::zeros(4, 2), &DVector::from_element(4, 1.0)).unwrap();
    assert_eq!(x, DVector::zeros(2));
}

#[test]
fn non_finite_or_inconsistent_input_is_a_typed_error() {
    let ok = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
    let mut a = ok.clone();
    a[(1, 0)] = f64::INFINITY;
    let b = DVector::from_vec(vec![1.0, f64::NAN]);
    assert!(matches!(
        least_squares(&ok, &b),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        least_squares(&a, &DVector::zeros(2)),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        least_squares(&ok, &DVector::zeros(3)),
        Err(Error::OutOfRange { .. })
    ));
}
