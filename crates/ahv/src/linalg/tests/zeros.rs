//! [`transmission_zeros`].

use nalgebra::{Complex, DMatrix, DVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::super::*;
use super::random_matrix;
use crate::error::Error;

/// Companion form of s^n + a_{n−1} s^{n−1} + … + a_0 (a given low order first), input
/// b = e_n: y = c x has transfer function (c_0 + c_1 s + …)/(s^n + …).
fn companion(a: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.len();
    let m = DMatrix::from_fn(n, n, |i, j| {
        if i + 1 < n {
            if j == i + 1 { 1.0 } else { 0.0 }
        } else {
            -a[j]
        }
    });
    let b = DMatrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    (m, b)
}

fn row(c: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(1, c.len(), c)
}

#[test]
fn zeros_of_hand_derived_transfer_functions() {
    let d0 = DMatrix::zeros(1, 1);
    // (s + 1)/((s + 1)(s + 2)): the zero −1 (cancelling a pole: still a zero of the pencil).
    let (a, b) = companion(&[2.0, 3.0]);
    let z = transmission_zeros(&a, &b, &row(&[1.0, 1.0]), &d0).unwrap();
    assert_eq!(z.len(), 1, "{z:?}");
    assert!((z[0] - Complex::new(-1.0, 0.0)).norm() < 1e-12, "{z:?}");
    // (s − 2)/((s + 1)(s + 3)): the right-half-plane zero +2.
    let (a, b) = companion(&[3.0, 4.0]);
    let z = transmission_zeros(&a, &b, &row(&[-2.0, 1.0]), &d0).unwrap();
    assert_eq!(z.len(), 1, "{z:?}");
    assert!((z[0] - Complex::new(2.0, 0.0)).norm() < 1e-12, "{z:?}");
    // (s² + 2s + 5)/((s + 1)(s + 2)(s + 3)): −1 ± 2i.
    let (a, b) = companion(&[6.0, 11.0, 6.0]);
    let z = transmission_zeros(&a, &b, &row(&[5.0, 2.0, 1.0]), &d0).unwrap();
    assert_eq!(z.len(), 2, "{z:?}");
    assert!(
        z.iter()
            .all(|z| (z.re + 1.0).abs() < 1e-12 && (z.im.abs() - 2.0).abs() < 1e-12)
    );
    // 1/((s + 1)(s + 2)(s + 3)): relative degree 3, no finite zero.
    assert!(
        transmission_zeros(&a, &b, &row(&[1.0, 0.0, 0.0]), &d0)
            .unwrap()
            .is_empty()
    );
    // A feedthrough: 1 + 1/(s + 1) = (s + 2)/(s + 1), the zero −2.
    let one = DMatrix::from_element(1, 1, 1.0);
    let z = transmission_zeros(&-&one, &one, &one, &one).unwrap();
    assert_eq!(z.len(), 1);
    assert!((z[0] - Complex::new(-2.0, 0.0)).norm() < 1e-12);
    // A static gain has no zero; an identically zero channel is an error.
    let empty = DMatrix::zeros(0, 0);
    assert!(
        transmission_zeros(&empty, &DMatrix::zeros(0, 1), &DMatrix::zeros(1, 0), &one)
            .unwrap()
            .is_empty()
    );
    assert!(matches!(
        transmission_zeros(&a, &b, &row(&[0.0, 0.0, 0.0]), &d0),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn zeros_of_a_two_by_two_system() {
    // Two decoupled channels (s − 2)/((s + 1)(s + 3)) and (s + 4)/(s + 5) side by side: the
    // system's zeros are both channels' zeros, 2 and −4.
    let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -3.0, -4.0, 0.0, 0.0, 0.0, -5.0]);
    let b = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
    // (s + 4)/(s + 5) = 1 − 1/(s + 5): c = −1, d = 1.
    let c = DMatrix::from_row_slice(2, 3, &[-2.0, 1.0, 0.0, 0.0, 0.0, -1.0]);
    let d = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    let z = transmission_zeros(&a, &b, &c, &d).unwrap();
    assert_eq!(z.len(), 2, "{z:?}");
    assert!((z[0] - Complex::new(2.0, 0.0)).norm() < 1e-12, "{z:?}");
    assert!((z[1] - Complex::new(-4.0, 0.0)).norm() < 1e-12, "{z:?}");
}

/// The zeros as eigenvalues of the zero dynamics (Isidori, *Nonlinear Control Systems*, 3rd
/// ed., §4.3): with relative degree r, the closed loop `A − b c Aʳ/(c Aʳ⁻¹ b)` restricted to
/// `ker[c; …; c Aʳ⁻¹]` — a method independent of the pencil's, kept as the tests' oracle.
fn zero_dynamics(
    a: &DMatrix<f64>,
    b: &[f64],
    c: &[f64],
) -> crate::error::Result<Vec<Complex<f64>>> {
    let n = a.nrows();
    let (bal, d) = crate::linalg::balance::balance(a);
    // The same similarity on b and c leaves the zeros unchanged.
    let b = DVector::from_fn(n, |i, _| b[i] / d[i]);
    let c = DVector::from_fn(n, |i, _| c[i] * d[i]);
    // Relative degree r: the first k with c Aᵏ⁻¹ b ≠ 0; the rows c Aʲ (j < r) span the
    // output and its first r − 1 derivatives.
    let a_norm = bal.norm().max(1e-300);
    let mut rows: Vec<DVector<f64>> = vec![c.clone()];
    let mut markov = c.dot(&b);
    while markov.abs() <= 1e-12 * c.norm() * b.norm() * a_norm.powi(rows.len() as i32 - 1) {
        if rows.len() == n {
            return Err(Error::NonFinite {
                quantity: "transmission zeros of an identically zero channel",
            });
        }
        let next = bal.transpose() * rows[rows.len() - 1].clone();
        markov = next.dot(&b);
        rows.push(next);
    }
    let r = rows.len();
    let last = bal.transpose() * rows[r - 1].clone(); // (c Aʳ)ᵀ
    // Zero dynamics: u = −(c Aʳ x)/(c Aʳ⁻¹ b) keeps x in ker[c; …; c Aʳ⁻¹], where the
    // closed loop A − b c Aʳ/(c Aʳ⁻¹ b) has the zeros as eigenvalues.
    let closed = &bal - &b * last.transpose() / markov;
    // Orthonormal basis of that kernel: orthonormalise the rows, then complete with unit
    // vectors and keep what is left over.
    let mut basis: Vec<DVector<f64>> = vec![];
    let orth = |mut v: DVector<f64>, basis: &mut Vec<DVector<f64>>| -> Option<DVector<f64>> {
        let n0 = v.norm();
        for _ in 0..2 {
            for q in basis.iter() {
                let s = q.dot(&v);
                v -= q * s;
            }
        }
        let norm = v.norm();
        (norm > 1e-8 * n0).then(|| v / norm)
    };
    for row in &rows {
        if let Some(q) = orth(row.clone(), &mut basis) {
            basis.push(q);
        }
    }
    let span = basis.len();
    for i in 0..n {
        if basis.len() == n {
            break;
        }
        let e = DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 });
        if let Some(q) = orth(e, &mut basis) {
            basis.push(q);
        }
    }
    if n == span {
        return Ok(vec![]);
    }
    let kernel = DMatrix::from_columns(&basis[span..]);
    let reduced = kernel.transpose() * closed * &kernel;
    // Parts below round-off of the balanced matrix are zero (γ's zero at the origin: every
    // equilibrium has γ = 0, so δe → γ has no DC gain).
    let tiny = 1e-10 * a_norm;
    let snap = |v: f64| if v.abs() < tiny { 0.0 } else { v };
    let mut zeros: Vec<Complex<f64>> = reduced
        .complex_eigenvalues()
        .iter()
        .map(|z| Complex::new(snap(z.re), snap(z.im)))
        .collect();
    zeros.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
    Ok(zeros)
}

#[test]
fn zeros_agree_with_the_zero_dynamics_on_seeded_random_systems() {
    // Sorted by magnitude then imaginary part, each zero within 1e-8 (1 + |z|) of the zero
    // dynamics' ([`zero_dynamics`]); random systems of relative degree 1, and of
    // higher degree by making c orthogonal to b, A b.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst = 0.0f64;
    let mut systems = 0;
    for n in 1..=10 {
        for degree in 1..=3.min(n) {
            for _ in 0..4 {
                let a = random_matrix(&mut rng, n, n);
                let b = random_matrix(&mut rng, n, 1);
                let mut c = random_matrix(&mut rng, 1, n);
                // Project c off b, A b, …, A^(degree − 2) b (Gram–Schmidt).
                let mut krylov: Vec<DVector<f64>> = vec![];
                let mut k = b.column(0).into_owned();
                for _ in 1..degree {
                    let mut q = k.clone();
                    for p in &krylov {
                        q -= p * p.dot(&q);
                    }
                    krylov.push(q.normalize());
                    k = &a * k;
                }
                let mut ct = c.row(0).transpose();
                for _ in 0..2 {
                    for p in &krylov {
                        ct -= p * p.dot(&ct);
                    }
                }
                c.set_row(0, &ct.transpose());
                let ours = transmission_zeros(&a, &b, &c, &DMatrix::zeros(1, 1)).unwrap();
                let bv: Vec<f64> = b.iter().copied().collect();
                let cv: Vec<f64> = c.iter().copied().collect();
                let theirs = zero_dynamics(&a, &bv, &cv).unwrap();
                assert_eq!(
                    ours.len(),
                    theirs.len(),
                    "n = {n}, r = {degree}: {ours:?} vs {theirs:?}"
                );
                assert_eq!(ours.len(), n - degree);
                for (p, q) in ours.iter().zip(&theirs) {
                    let e = (p - q).norm() / (1.0 + q.norm());
                    assert!(e < 1e-8, "n = {n}, r = {degree}: {ours:?} vs {theirs:?}");
                    worst = worst.max(e);
                }
                systems += 1;
            }
        }
    }
    eprintln!("transmission_zeros vs zero dynamics, {systems} random SISO systems: {worst:.3e}");
}

#[test]
fn non_finite_or_inconsistent_input_is_a_typed_error() {
    let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
    a[(1, 0)] = f64::NAN;
    let ok = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
    let col = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let row = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let d = DMatrix::zeros(1, 1);
    assert!(matches!(
        transmission_zeros(&a, &col, &row, &d),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        transmission_zeros(&ok, &col, &row, &DMatrix::from_element(1, 1, f64::NAN)),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        transmission_zeros(&ok, &DMatrix::zeros(2, 2), &row, &d),
        Err(Error::OutOfRange { .. })
    ));
}
