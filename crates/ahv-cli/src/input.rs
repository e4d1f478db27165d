//! Reading the files a user names: regular files only (a device or a FIFO can be endless),
//! at most the library's cap for their kind ([`ahv::io::limits`]), read through a bounded
//! reader so that not even a file that grows while it is read can exceed it.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The files this run has read, canonical: an output may not overwrite one of them.
static READ: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Forgets the files read so far: a new run begins ([`crate::run`] may be called again in
/// one process).
pub fn begin_run() {
    if let Ok(mut r) = READ.lock() {
        r.clear();
    }
}

/// Whether `path` is a file this run has read (by its canonical path).
pub fn was_read(path: &Path) -> bool {
    let Ok(p) = std::fs::canonicalize(path) else {
        return false;
    };
    READ.lock().map(|r| r.contains(&p)).unwrap_or(false)
}

/// The bytes of `path`, a `what` (e.g. "vehicle file"), at most `limit` bytes.
///
/// # Errors
/// Bad input (exit 2) naming the file: missing, not a regular file, unreadable, too large.
pub fn read(path: &Path, what: &str, limit: u64) -> anyhow::Result<Vec<u8>> {
    let bad = |m: String| anyhow::anyhow!("cannot read {what} '{}': {m}", path.display());
    let meta = std::fs::metadata(path).map_err(|e| bad(e.to_string()))?;
    if !meta.is_file() {
        return Err(bad("not a regular file".to_string()));
    }
    if meta.len() > limit {
        return Err(bad(format!(
            "{} bytes is larger than the {limit} accepted",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| bad(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(bad(format!("larger than the {limit} bytes accepted")));
    }
    if let (Ok(p), Ok(mut r)) = (std::fs::canonicalize(path), READ.lock()) {
        r.push(p);
    }
    Ok(bytes)
}

/// As [`read`], as UTF-8 text.
///
/// # Errors
/// As [`read`]; a file that is not UTF-8.
pub fn read_text(path: &Path, what: &str, limit: u64) -> anyhow::Result<String> {
    String::from_utf8(read(path, what, limit)?).map_err(|e| {
        anyhow::anyhow!(
            "cannot read {what} '{}': not UTF-8 text (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}
