//! The largest input each reader accepts, checked before parsing, so that a wrong file (a
//! device, a log, a disk image) is refused at once instead of filling memory: each cap is
//! generous against the largest legitimate file of its kind.
//!
//! | input | cap | legitimate size |
//! | --- | --- | --- |
//! | vehicle TOML ([`VEHICLE_FILE`]) | 1 MiB | the default is 4 kB; 100 point masses add 10 kB |
//! | grid, weights, uncertainty TOML ([`SETTINGS_FILE`]) | 1 MiB | under 2 kB |
//! | fit JSON ([`MODEL_FILE`]) | 64 MiB | 5 coefficients × ≤ 1 000 terms: under 1 MB |
//! | database CSV ([`DATABASE_FILE`]) | 1 GiB | 10⁶ rows × ~200 B |
//! | STL mesh ([`MESH_FILE`]) | 512 MiB | a binary STL of 10⁷ triangles |
//!
//! The faces read files through a bounded reader with the same caps (they also refuse what
//! is not a regular file: `/dev/zero` is endless).

use crate::error::{Error, Result};

/// Vehicle description (TOML).
pub const VEHICLE_FILE: u64 = 1 << 20;
/// Grid, weights and uncertainty files (TOML).
pub const SETTINGS_FILE: u64 = 1 << 20;
/// Fitted model (`ahv fit` JSON).
pub const MODEL_FILE: u64 = 64 << 20;
/// Coefficient database (CSV) and its JSON sidecar.
pub const DATABASE_FILE: u64 = 1 << 30;
/// Surface mesh (STL, ASCII or binary).
pub const MESH_FILE: u64 = 512 << 20;

/// `Ok` if `len` bytes of `what` are within `limit`, else the typed error naming both.
///
/// # Errors
/// [`Error::File`] for a file larger than `limit`.
pub fn check(what: &str, path: &str, len: usize, limit: u64) -> Result<()> {
    if len as u64 > limit {
        return Err(Error::File {
            path: path.to_string(),
            message: format!("{what} of {len} bytes is larger than the {limit} accepted"),
        });
    }
    Ok(())
}
