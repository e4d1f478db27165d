//! Validation against published reference data, one test binary to save link time.
//!
//! Each `validate_*` test names the source of its numbers and its tolerance; the data files
//! and their provenance are in `tests/data/README.md`.

// Test helpers may panic: a panic is a test failure.
#![allow(clippy::unwrap_used)]

mod common;
mod validate {
    mod aero;
    mod atmosphere;
    mod gas;
    mod sensitivity;
    mod thermal;
}
