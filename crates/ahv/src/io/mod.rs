//! File formats: what the library writes and reads back — state-space exporters for MATLAB
//! and python-control.
//!
//! Writers return the file's content; where it goes (and that it is written all-or-nothing)
//! is the caller's choice.

pub mod state_space;
