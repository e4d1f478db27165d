//! Checks of the wrapper against hand-derived results, residual bounds and the routines of
//! `crate::linear` it may replace. Run with `--nocapture` to see the measured worst cases.

use nalgebra::DMatrix;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

mod eig;
mod lstsq;
mod zeros;

/// Entries uniform in [−1, 1).
fn random_matrix(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
}
