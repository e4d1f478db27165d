//! The threads the analyses run on: rayon's global pool, or one of a size the user set
//! (`ahv.set_num_threads`) so that worker processes of multiprocessing or Dask do not each
//! start a thread per core. Results are bit-identical for any count (the library's rule).

use std::sync::{Arc, Mutex};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

static POOL: Mutex<Option<Arc<rayon::ThreadPool>>> = Mutex::new(None);

/// Runs `f` on the pool the user chose, or on rayon's global pool.
pub fn install<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let pool = POOL.lock().ok().and_then(|p| p.clone());
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Bounds the threads every later analysis uses to `n` (1–1024); `0` returns to one per
/// core.
#[pyfunction]
pub fn set_num_threads(n: i64) -> PyResult<()> {
    let n = crate::errors::count("number of threads", n, 0, 1024)?;
    let pool = if n == 0 {
        None
    } else {
        let p = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| PyValueError::new_err(format!("thread pool of {n}: {e}")))?;
        Some(Arc::new(p))
    };
    if let Ok(mut slot) = POOL.lock() {
        *slot = pool;
    }
    Ok(())
}

/// The number of threads analyses run on.
#[pyfunction]
pub fn get_num_threads() -> usize {
    POOL.lock()
        .ok()
        .and_then(|p| p.as_ref().map(|p| p.current_num_threads()))
        .unwrap_or_else(rayon::current_num_threads)
}
