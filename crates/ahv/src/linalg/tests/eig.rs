//! [`eig`] and [`participation`].

use nalgebra::{Complex, DMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::super::*;
use super::random_matrix;
use crate::error::Error;

const EPS: f64 = f64::EPSILON;

fn complex(m: &DMatrix<f64>) -> DMatrix<Complex<f64>> {
    m.map(|v| Complex::new(v, 0.0))
}

/// Worst residuals over one matrix, in units of `ε ‖A‖_F ‖x‖`: right, left, and the
/// biorthogonality `‖W V − I‖_F`.
fn eig_residuals(a: &DMatrix<f64>, e: &Eigen) -> (f64, f64, f64) {
    let n = a.nrows();
    let ac = complex(a);
    let scale = EPS * a.norm().max(f64::MIN_POSITIVE);
    let (mut right, mut left) = (0.0f64, 0.0f64);
    for i in 0..n {
        let lambda = e.values[i];
        let v = e.right.column(i);
        let r = &ac * v - v * lambda;
        right = right.max(r.norm() / (scale * v.norm()));
        let w = e.left.row(i);
        let l = w * &ac - w * lambda;
        left = left.max(l.norm() / (scale * w.norm()));
    }
    let bi = (&e.left * &e.right - DMatrix::<Complex<f64>>::identity(n, n)).norm();
    (right, left, bi)
}

#[test]
fn eig_residuals_of_seeded_random_matrices() {
    // Bound: ‖A vᵢ − λᵢ vᵢ‖ ≤ c ε ‖A‖_F ‖vᵢ‖ and ‖wᵢᴴ A − λᵢ wᵢᴴ‖ ≤ c ε ‖A‖_F ‖wᵢ‖ with
    // c = 100 n; ‖W V − I‖_F ≤ 1e-8 (distinct eigenvalues of random matrices).
    let mut rng = ChaCha8Rng::seed_from_u64(20261217);
    let (mut worst_r, mut worst_l, mut worst_bi) = (0.0f64, 0.0f64, 0.0f64);
    for n in 1..=40 {
        for _ in 0..3 {
            let a = random_matrix(&mut rng, n, n);
            let e = eig(&a).unwrap();
            assert_eq!(e.values.len(), n);
            let (r, l, bi) = eig_residuals(&a, &e);
            let c = 100.0 * n as f64;
            assert!(r <= c, "n = {n}: right residual {r} ε‖A‖‖v‖ > {c}");
            assert!(l <= c, "n = {n}: left residual {l} ε‖A‖‖w‖ > {c}");
            assert!(bi <= 1e-8, "n = {n}: ‖WV − I‖ = {bi}");
            worst_r = worst_r.max(r / n as f64);
            worst_l = worst_l.max(l / n as f64);
            worst_bi = worst_bi.max(bi);
        }
    }
    eprintln!(
        "eig, 120 random matrices n = 1..40: worst right residual {worst_r:.3} n ε‖A‖‖v‖, \
         left {worst_l:.3} n ε‖A‖‖w‖, ‖WV − I‖_F {worst_bi:.3e}"
    );
}

#[test]
fn eig_of_badly_scaled_matrices_is_accurate_after_balancing() {
    // S A S⁻¹ with S spanning eight decades, like states in m, rad and m/s: the same
    // eigenvalues; residuals measured against the scaled matrix.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut worst = 0.0f64;
    for n in [3, 7, 11, 20] {
        let a = random_matrix(&mut rng, n, n);
        let s: Vec<f64> = (0..n)
            .map(|i| 10f64.powf(-4.0 + 8.0 * i as f64 / (n - 1) as f64))
            .collect();
        let scaled = DMatrix::from_fn(n, n, |i, j| s[i] * a[(i, j)] / s[j]);
        let e = eig(&scaled).unwrap();
        let (r, l, bi) = eig_residuals(&scaled, &e);
        let c = 100.0 * n as f64;
        assert!(r <= c && l <= c, "n = {n}: residuals {r} {l}");
        assert!(bi <= 1e-8, "n = {n}: ‖WV − I‖ = {bi}");
        // The eigenvalues agree with those of the unscaled matrix.
        let mut x: Vec<Complex<f64>> = eig(&a).unwrap().values;
        let mut y = e.values.clone();
        let key =
            |z: &Complex<f64>, w: &Complex<f64>| z.re.total_cmp(&w.re).then(z.im.total_cmp(&w.im));
        x.sort_by(key);
        y.sort_by(key);
        for (p, q) in x.iter().zip(&y) {
            worst = worst.max((p - q).norm());
        }
    }
    assert!(worst < 1e-9, "{worst}");
    eprintln!("eig, badly scaled: eigenvalues agree with the unscaled matrix to {worst:.3e}");
}

#[test]
fn eig_of_a_hand_built_matrix() {
    // Companion matrix of (s + 1)(s² + 0.4 s + 4): −1 and −0.2 ± i√3.96.
    let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -4.0, -4.4, -1.4]);
    let e = eig(&a).unwrap();
    let real: Vec<_> = e.values.iter().filter(|z| z.im == 0.0).collect();
    assert_eq!(real.len(), 1);
    assert!((real[0].re + 1.0).abs() < 1e-12);
    let pair: Vec<_> = e.values.iter().filter(|z| z.im != 0.0).collect();
    assert_eq!(pair.len(), 2);
    assert_eq!(pair[0].conj(), *pair[1]);
    assert!((pair[0].re + 0.2).abs() < 1e-12 && (pair[0].im.abs() - 3.96f64.sqrt()).abs() < 1e-12);
    // Conjugate eigenvalues have conjugate vectors.
    let i = e.values.iter().position(|z| z.im != 0.0).unwrap();
    for k in 0..3 {
        assert_eq!(e.right[(k, i)].conj(), e.right[(k, i + 1)]);
        assert_eq!(e.left[(i, k)].conj(), e.left[(i + 1, k)]);
    }
    // Empty and 1 × 1.
    assert!(eig(&DMatrix::zeros(0, 0)).unwrap().values.is_empty());
    let e = eig(&DMatrix::from_element(1, 1, -3.0)).unwrap();
    assert_eq!(e.values, vec![Complex::new(-3.0, 0.0)]);
    assert!((e.left[(0, 0)] * e.right[(0, 0)] - 1.0).norm() < 1e-15);
}

#[test]
fn a_non_finite_or_non_square_matrix_is_a_typed_error() {
    let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
    a[(1, 0)] = f64::NAN;
    assert!(matches!(eig(&a), Err(Error::OutOfRange { .. })));
    a[(1, 0)] = f64::INFINITY;
    assert!(matches!(eig(&a), Err(Error::OutOfRange { .. })));
    assert!(matches!(
        eig(&DMatrix::zeros(2, 3)),
        Err(Error::OutOfRange { .. })
    ));
}

#[test]
fn participation_rows_sum_to_one_and_a_decoupled_system_is_the_identity() {
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -3.0]);
    let e = eig(&a).unwrap();
    let p = participation(&e);
    for (i, lambda) in e.values.iter().enumerate() {
        let k = if lambda.re == -1.0 { 0 } else { 1 };
        assert!(
            (p[i][k] - 1.0).abs() < 1e-15 && p[i][1 - k].abs() < 1e-15,
            "{p:?}"
        );
    }
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for n in 1..=20 {
        let e = eig(&random_matrix(&mut rng, n, n)).unwrap();
        for row in participation(&e) {
            assert_eq!(row.len(), n);
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(row.iter().all(|p| *p >= 0.0));
        }
    }
}

/// The participation factors as `crate::linear::modes` computed them before it used this
/// module: eigenvalues of the balanced matrix by nalgebra, right and left vectors by inverse
/// iteration on `Ã` and `Ãᵀ` (the products `ṽ_k w̃_k` are balancing-invariant).
fn inverse_iteration_participation(a: &DMatrix<f64>) -> Vec<(Complex<f64>, Vec<f64>)> {
    let n = a.nrows();
    let (bal, _) = super::super::balance::balance(a);
    let vector = |m: &DMatrix<Complex<f64>>, lambda: Complex<f64>| {
        let scale = m.iter().map(|v| v.norm()).fold(0.0, f64::max).max(1.0);
        let shift = lambda + Complex::new(scale * 1e-10, scale * 1e-10);
        let lu = (m - DMatrix::<Complex<f64>>::identity(n, n) * shift).lu();
        let mut v = nalgebra::DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
        for _ in 0..4 {
            v = lu.solve(&v).unwrap();
            let norm = v.norm();
            v /= Complex::new(norm, 0.0);
        }
        v
    };
    let mc = complex(&bal);
    let mt = mc.transpose();
    bal.complex_eigenvalues()
        .iter()
        .map(|&lambda| {
            let (v, w) = (vector(&mc, lambda), vector(&mt, lambda));
            let raw: Vec<f64> = (0..n).map(|k| (v[k] * w[k]).norm()).collect();
            let total: f64 = raw.iter().sum();
            (lambda, raw.iter().map(|p| p / total).collect())
        })
        .collect()
}

#[test]
fn participation_matches_inverse_iteration() {
    // The same factors as the inverse iteration `crate::linear::modes` used before, mode by
    // mode, matched by eigenvalue.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut worst = 0.0f64;
    for n in 1..=12 {
        for _ in 0..3 {
            let a = random_matrix(&mut rng, n, n);
            let e = eig(&a).unwrap();
            let p = participation(&e);
            for (lambda, reference) in inverse_iteration_participation(&a) {
                let i = (0..n)
                    .min_by(|&x, &y| {
                        (e.values[x] - lambda)
                            .norm()
                            .total_cmp(&(e.values[y] - lambda).norm())
                    })
                    .unwrap();
                assert!((e.values[i] - lambda).norm() < 1e-10);
                for (x, y) in p[i].iter().zip(&reference) {
                    worst = worst.max((x - y).abs());
                }
            }
        }
    }
    assert!(worst < 1e-8, "{worst}");
    eprintln!("participation vs inverse iteration, 36 random matrices n = 1..12: {worst:.3e}");
}
