//! Transmission zeros of a square linear system.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::gevd::{self, ComputeEigenvectors};
use nalgebra::{Complex, DMatrix};

use super::balance::balance;
use super::{check_dim, check_finite, from_faer, to_faer};
use crate::error::{Error, Result};

/// A singular value below `RANK ‖M‖_F` (`M` the balanced system matrix `[A B; C D]`) counts
/// as zero in the rank decisions of the reduction (the threshold `crate::linear::siso_zeros`
/// uses for its Markov parameters).
const RANK: f64 = 1e-12;

/// A generalized eigenvalue `α/β` of the reduced pencil is infinite when
/// `|β| ‖M‖_F ≤ INFINITE |α|`, i.e. `|λ| ≥ ‖M‖_F / INFINITE`. After the reduction the
/// pencil has no infinite eigenvalue in exact arithmetic; this only guards round-off.
const INFINITE: f64 = 1e-8;

/// A state-space system `(A, B, C, D)`.
struct System {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl System {
    /// The dual system `(Aᵀ, Cᵀ, Bᵀ, Dᵀ)`, which has the same zeros.
    fn dual(self) -> System {
        System {
            a: self.a.transpose(),
            b: self.c.transpose(),
            c: self.b.transpose(),
            d: self.d.transpose(),
        }
    }
}

/// The full SVD `M = U Σ Vᵀ` (faer's `Mat::svd`): `U`, the singular values (non-increasing)
/// and `V`, with `U` and `V` square orthogonal.
fn svd(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>, DMatrix<f64>)> {
    let (rows, cols) = m.shape();
    if rows == 0 || cols == 0 {
        return Ok((
            DMatrix::identity(rows, rows),
            vec![],
            DMatrix::identity(cols, cols),
        ));
    }
    let s = to_faer(m).svd().map_err(|_| Error::NoConvergence {
        solver: "SVD (faer svd)",
        iterations: 0, // faer does not report its count
    })?;
    let sigma = (0..rows.min(cols)).map(|i| s.S()[i]).collect();
    Ok((from_faer(s.U()), sigma, from_faer(s.V())))
}

/// Removes the infinite zeros from the left: Emami-Naeini & Van Dooren's procedure
/// *reduce* (Automatica 18, 1982, §3). While `D` lacks full row rank, the outputs `C₂ x`
/// that `D` cannot reach (`Uᵀ D = [D̄; 0]`, `Uᵀ C = [C̄; C₂]`) must vanish at a zero; with
/// `C₂ V = [0 Ĉ₂]`, `Ĉ₂` of full column rank ρ, that fixes the last ρ states of `Vᵀ x` at 0,
/// and their derivatives `Ā₂₁ x₁ + B̄₂ u` become outputs of a system with ρ states fewer:
/// `(Ā₁₁, B̄₁, [C̄₁; Ā₂₁], [D̄; B̄₂])`. Orthogonal transformations throughout, so the zeros
/// are computed backward-stably. Returns a system with `D` of full row rank.
fn reduce(mut s: System, tol: f64) -> Result<System> {
    loop {
        let (n, p) = (s.a.nrows(), s.c.nrows());
        let (u, sigma, _) = svd(&s.d)?;
        let rank_d = sigma.iter().filter(|&&v| v > tol).count();
        if rank_d == p {
            return Ok(s);
        }
        let ud = u.transpose() * &s.d;
        let uc = u.transpose() * &s.c;
        let d_bar = ud.rows(0, rank_d).into_owned();
        let c_bar = uc.rows(0, rank_d).into_owned();
        let c2 = uc.rows(rank_d, p - rank_d).into_owned();
        let (_, sigma2, v2) = svd(&c2)?;
        let rho = sigma2.iter().filter(|&&v| v > tol).count();
        if rho == 0 {
            // Outputs identically zero: they constrain nothing (the normal rank drops, which
            // the caller sees as a non-square reduced system).
            s.c = c_bar;
            s.d = d_bar;
            continue;
        }
        // V = [null space of C₂, its row space]: C₂ V = [0 Ĉ₂].
        let k = n - rho;
        let v = DMatrix::from_fn(n, n, |i, j| {
            if j < k {
                v2[(i, rho + j)]
            } else {
                v2[(i, j - k)]
            }
        });
        let a = v.transpose() * &s.a * &v;
        let b = v.transpose() * &s.b;
        let c = c_bar * &v;
        let m = s.b.ncols();
        s = System {
            a: a.view((0, 0), (k, k)).into_owned(),
            b: b.rows(0, k).into_owned(),
            c: DMatrix::from_fn(rank_d + rho, k, |i, j| {
                if i < rank_d {
                    c[(i, j)]
                } else {
                    a[(k + i - rank_d, j)]
                }
            }),
            d: DMatrix::from_fn(rank_d + rho, m, |i, j| {
                if i < rank_d {
                    d_bar[(i, j)]
                } else {
                    b[(k + i - rank_d, j)]
                }
            }),
        };
    }
}

/// Transmission zeros of the square system `ẋ = A x + B u`, `y = C x + D u` (as many
/// outputs as inputs, transfer matrix of full normal rank): the finite generalized
/// eigenvalues of the Rosenbrock system pencil `[A B; C D] − λ [I 0; 0 0]`, sorted by
/// increasing magnitude, then imaginary part.
///
/// The method is Emami-Naeini & Van Dooren's ("Computation of zeros of linear multivariable
/// systems", Automatica 18, 1982): the states are balanced (`D⁻¹AD`, `D⁻¹B`, `CD`, the exact
/// power-of-two Parlett–Reinsch scaling, which leaves the zeros unchanged); the infinite
/// zeros are removed by orthogonal row and column compressions of the system and of its dual
/// (a singular value ≤ 1e-12 ‖M‖_F counts as zero, `M` the balanced `[A B; C D]`) until `D`
/// is square and invertible; a last column compression `[C D] W = [0 D_f]` leaves the
/// regular n_f × n_f pencil `[A B] W₁ − λ [I 0] W₁`, whose generalized eigenvalues `α/β`
/// faer's `linalg::gevd::gevd_real` computes by the QZ algorithm (Moler & Stewart, SIAM J.
/// Numer. Anal. 10, 1973; Golub & Van Loan, *Matrix Computations*, 4th ed., §7.7). An
/// eigenvalue with `|β| ‖M‖_F ≤ 1e-8 |α|`
/// (`|λ| ≥ 1e8 ‖M‖_F`), still infinite up to round-off, is dropped.
///
/// QZ on the unreduced pencil is not enough: for relative degree r its infinite eigenvalue
/// is a Jordan block of size r + 1, which round-off splits into "zeros" of magnitude about
/// `ε^(−1/(r+1)) ‖M‖` (e.g. 4·10⁴ for r = 3) that no tolerance tells from real ones.
///
/// # Errors
/// - [`Error::OutOfRange`] for inconsistent or non-square dimensions or a non-finite entry.
/// - [`Error::NoConvergence`] if faer's SVD or QZ iteration does not converge
///   (`iterations` 0: faer does not report the count).
/// - [`Error::NonFinite`] for a system whose transfer matrix is singular for every s (e.g.
///   an identically zero channel), whose pencil is singular.
pub fn transmission_zeros(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
) -> Result<Vec<Complex<f64>>> {
    let n = a.nrows();
    let m = b.ncols();
    check_dim("columns of A (transmission zeros)", a.ncols(), n)?;
    check_dim("rows of B (transmission zeros)", b.nrows(), n)?;
    check_dim("columns of C (transmission zeros)", c.ncols(), n)?;
    check_dim(
        "outputs, rows of C (square system: as many as inputs)",
        c.nrows(),
        m,
    )?;
    check_dim("rows of D (transmission zeros)", d.nrows(), m)?;
    check_dim("columns of D (transmission zeros)", d.ncols(), m)?;
    for (quantity, x) in [
        ("entry of A (transmission zeros)", a),
        ("entry of B (transmission zeros)", b),
        ("entry of C (transmission zeros)", c),
        ("entry of D (transmission zeros)", d),
    ] {
        check_finite(quantity, x.iter())?;
    }
    let (bal, scale) = balance(a);
    let system = System {
        a: bal,
        b: DMatrix::from_fn(n, m, |i, j| b[(i, j)] / scale[i]),
        c: DMatrix::from_fn(m, n, |i, j| c[(i, j)] * scale[j]),
        d: d.clone(),
    };
    let norm = (system.a.norm_squared()
        + system.b.norm_squared()
        + system.c.norm_squared()
        + system.d.norm_squared())
    .sqrt();
    if norm == 0.0 {
        return Err(singular());
    }
    let tol = RANK * norm;
    let s = reduce(reduce(system, tol)?.dual(), tol)?.dual();
    // Outputs or inputs dropped as identically zero mean a transfer matrix of deficient
    // normal rank.
    let (nf, p) = (s.a.nrows(), s.d.nrows());
    if p != m || s.d.ncols() != m {
        return Err(singular());
    }
    if nf == 0 {
        return Ok(vec![]);
    }
    // [C D] W = [0 D_f]: W₁, the first n_f columns of W, spans the kernel of [C D].
    let cd = DMatrix::from_fn(m, nf + m, |i, j| {
        if j < nf {
            s.c[(i, j)]
        } else {
            s.d[(i, j - nf)]
        }
    });
    let (_, _, v) = svd(&cd)?;
    let w1 = v.columns(m, nf).into_owned();
    let ab = DMatrix::from_fn(nf, nf + m, |i, j| {
        if j < nf {
            s.a[(i, j)]
        } else {
            s.b[(i, j - nf)]
        }
    });
    let af = &ab * &w1;
    let ef = w1.rows(0, nf).into_owned();
    finite_generalized_eigenvalues(&af, &ef, norm)
}

/// The eigenvalues of `E⁻¹A` (`E` invertible), sorted as the zeros are.
fn eigenvalues_of_quotient(a: &DMatrix<f64>, e: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    let quotient = e.clone().lu().solve(a).ok_or_else(singular)?;
    let mut zeros = super::eig(&quotient)?.values;
    zeros.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
    Ok(zeros)
}

fn singular() -> Error {
    Error::NonFinite {
        quantity: "transmission zeros of a system with a singular pencil",
    }
}

/// The finite eigenvalues of the real pencil `A − λ E` by QZ (faer's `gevd_real`), sorted.
fn finite_generalized_eigenvalues(
    a: &DMatrix<f64>,
    e: &DMatrix<f64>,
    norm: f64,
) -> Result<Vec<Complex<f64>>> {
    let size = a.nrows();
    let mut fa = to_faer(a);
    let mut fe = to_faer(e);
    let par = faer::Par::Seq;
    let mut s_re = Diag::<f64>::zeros(size);
    let mut s_im = Diag::<f64>::zeros(size);
    let mut beta = Diag::<f64>::zeros(size);
    let mut buffer = MemBuffer::new(gevd::gevd_scratch::<f64>(
        size,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        par,
        Default::default(),
    ));
    gevd::gevd_real(
        fa.as_mut(),
        fe.as_mut(),
        s_re.as_mut(),
        s_im.as_mut(),
        beta.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|_| Error::NoConvergence {
        solver: "QZ (faer gevd_real)",
        iterations: 0, // faer does not report its count
    })?;
    // faer 0.24.4's QZ can return α = β = 0 for most of a regular pencil of a few dozen
    // (a 34 × 34 one: 30 of 34), without an error — LAPACK's sign of a singular pencil, which
    // this one is not. The pencil here has no infinite eigenvalue (the reduction removed
    // them), so `E` is invertible and the eigenvalues are those of `E⁻¹A`.
    if (0..size).any(|j| s_re[j] == 0.0 && s_im[j] == 0.0 && beta[j] == 0.0) {
        return eigenvalues_of_quotient(a, e);
    }
    // A complex pair (α_j, α_{j+1}) is taken as λ_j = α_j/β_j and its conjugate: faer 0.24.4
    // returns a β_{j+1} inconsistent with α_{j+1} for a pair deflated by its 2 × 2 QZ step
    // (`gevd::qz_real`: β_{j+1} takes the scale of β_j while α_{j+1} has that of LAPACK's
    // B2A), and the zeros of a real system come in conjugate pairs anyway.
    let mut zeros = vec![];
    let mut j = 0;
    while j < size {
        let alpha = Complex::new(s_re[j], s_im[j]);
        let beta = beta[j];
        if !(alpha.re.is_finite() && alpha.im.is_finite() && beta.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "generalized eigenvalue of the system pencil",
            });
        }
        let pair = alpha.im != 0.0 && j + 1 < size;
        if beta.abs() * norm > INFINITE * alpha.norm() {
            let lambda = alpha / beta;
            zeros.push(lambda);
            if pair {
                zeros.push(lambda.conj());
            }
        }
        j += if pair { 2 } else { 1 };
    }
    zeros.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
    Ok(zeros)
}
