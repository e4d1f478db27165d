//! File formats: what the library writes and reads back — coefficient databases (CSV,
//! Arrow IPC, JSON sidecar, TOML grids), fit files, state-space exporters for MATLAB and
//! python-control.
//!
//! Writers return the file's content and readers take it; where it goes (and that it is
//! written all-or-nothing) is the caller's choice.

pub mod database;
pub mod fit;
pub mod limits;
pub mod state_space;
