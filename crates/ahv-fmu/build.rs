//! The build id: a hash of every source the FMU's behaviour comes from (this crate, the
//! library, the lock file), compiled into the binary as a marker so that `ahv fmu` refuses to
//! package a `libahv_fmu.so` built from other sources than itself (a stale library would
//! serve another variable table or other physics than the description it writes).

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// FNV-1a, 64 bits, from `seed`: enough to tell two source trees apart.
fn fnv(seed: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(seed, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    let roots = [
        here.join("src"),
        here.join("../ahv/src"),
        here.join("../ahv/Cargo.toml"),
        here.join("../../Cargo.lock"),
    ];
    let mut all = Vec::new();
    for r in &roots {
        println!("cargo:rerun-if-changed={}", r.display());
        if r.is_dir() {
            files(r, &mut all);
        } else {
            all.push(r.clone());
        }
    }
    all.sort();
    let (mut a, mut b) = (0xcbf2_9ce4_8422_2325_u64, 0x8422_2325_cbf2_9ce4_u64);
    for p in &all {
        let rel = p
            .strip_prefix(&here)
            .unwrap_or(p)
            .to_string_lossy()
            .into_owned();
        let text = std::fs::read(p).unwrap_or_default();
        a = fnv(fnv(a, rel.as_bytes()), &text);
        b = fnv(fnv(b, &text), rel.as_bytes());
    }
    println!("cargo:rustc-env=AHV_FMU_BUILD_ID={a:016x}{b:016x}");
}
