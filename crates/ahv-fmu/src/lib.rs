//! The ahv vehicle as an FMI 2.0 co-simulation unit (docs/fmu.md).
//!
//! - [`variables`]: the variable table, one source for the binary and the description.
//! - [`export`]: the settings an export fixes (modes, viscous, start values, GUID).
//! - [`instance`]: the FMI state machine over the library's `Simulator`, in safe Rust.
//! - `api` (in the cdylib): the 34 `fmi2*` functions of a co-simulation unit; the only
//!   `unsafe` code of the project.
//! - [`description`] and [`mod@package`]: `modelDescription.xml` and the `.fmu` archive, for
//!   `ahv fmu`.

mod api;
pub mod description;
pub mod export;
pub mod instance;
pub mod package;
pub mod variables;

pub use export::Export;

/// A hash of the sources this build comes from (the crate, the library, the lock file).
pub const BUILD_ID: &str = env!("AHV_FMU_BUILD_ID");

/// The marker the binary carries (the `AHV_FMU_BUILD` symbol): `ahv-fmu-build:` and the
/// [`BUILD_ID`]. The packager requires it in the library it ships.
pub const BUILD_MARKER: &str = concat!("ahv-fmu-build:", env!("AHV_FMU_BUILD_ID"));
pub use package::{PackageError, package};
