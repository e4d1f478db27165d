//! The `.fmu` archive (FMI 2.0.4 §2.3): `modelDescription.xml`, the binary as
//! `binaries/linux64/ahv.so`, and in `resources/` the vehicle's canonical TOML and the export
//! settings. Before anything is written, an instance is built from exactly those resources and
//! trimmed at the start parameters, so an archive that is written is one that instantiates.

use std::io::Write as _;

use ahv::description::Description;

use crate::description::{Facts, StartTrim, model_description};
use crate::export::Export;
use crate::instance::Instance;
use crate::variables::{Quantity, table};

/// Why an FMU could not be packaged.
#[derive(Debug, Clone, PartialEq)]
pub enum PackageError {
    /// The vehicle or the settings do not make a working unit (the reason names them).
    Unit(String),
    /// The library given is not this build's FMU binary.
    Library(String),
    /// The archive could not be assembled.
    Archive(String),
}

impl std::fmt::Display for PackageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PackageError::Unit(m) | PackageError::Library(m) => write!(f, "{m}"),
            PackageError::Archive(m) => write!(f, "the FMU archive: {m}"),
        }
    }
}

impl std::error::Error for PackageError {}

/// The archive's bytes for vehicle `d` (named `vehicle` in the description), `export`, and
/// the compiled FMU library `binary` (the `ahv-fmu` cdylib for linux64).
///
/// # Errors
/// [`PackageError::Unit`] when the resources do not instantiate or trim at the start
/// parameters; [`PackageError::Library`] when `binary` is not an ELF library carrying this
/// build's [`BUILD_MARKER`](crate::BUILD_MARKER); [`PackageError::Archive`] for a failure of the ZIP
/// writer.
pub fn package(
    d: &Description,
    vehicle: &str,
    export: &Export,
    binary: &[u8],
) -> Result<Vec<u8>, PackageError> {
    let vehicle_toml = toml::to_string(d).map_err(|e| PackageError::Unit(e.to_string()))?;
    let export_toml = toml::to_string(export).map_err(|e| PackageError::Unit(e.to_string()))?;
    let mut instance =
        Instance::new(&export.guid, &vehicle_toml, &export_toml).map_err(PackageError::Unit)?;
    let facts = {
        instance
            .enter_initialization()
            .map_err(|f| PackageError::Unit(f.message))?;
        let vars = table(export.modes);
        let mut read = |q: Quantity| {
            let vr = vars
                .iter()
                .position(|v| v.quantity == q)
                .unwrap_or(usize::MAX);
            instance
                .get_real(u32::try_from(vr).unwrap_or(u32::MAX))
                .map_err(|f| PackageError::Unit(f.message))
        };
        let trim = StartTrim {
            elevator: read(Quantity::TrimElevator)?,
            fer: read(Quantity::TrimFer)?,
        };
        Facts {
            vehicle: vehicle.to_string(),
            trim,
            limits: instance.control_limits(),
            generation_tool: format!("ahv {}", env!("CARGO_PKG_VERSION")),
        }
    };
    if !binary.starts_with(b"\x7fELF") {
        return Err(PackageError::Library(
            "it is not a shared library (no ELF header)".to_string(),
        ));
    }
    let marker = crate::BUILD_MARKER.as_bytes();
    if !binary.windows(marker.len()).any(|w| w == marker) {
        return Err(PackageError::Library(format!(
            "it was not built from these sources (no marker {}): rebuild it \
             with this ahv (`cargo build -p ahv-cli -p ahv-fmu`, --release alike)",
            crate::BUILD_MARKER
        )));
    }
    let xml = model_description(export, &facts);
    let archive = |e: zip::result::ZipError| PackageError::Archive(e.to_string());
    let io = |e: std::io::Error| PackageError::Archive(e.to_string());
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, bytes) in [
        ("modelDescription.xml", xml.as_bytes()),
        ("resources/vehicle.toml", vehicle_toml.as_bytes()),
        ("resources/fmu.toml", export_toml.as_bytes()),
        ("binaries/linux64/ahv.so", binary),
    ] {
        zip.start_file(name, options).map_err(archive)?;
        zip.write_all(bytes).map_err(io)?;
    }
    Ok(zip.finish().map_err(archive)?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read as _;

    /// The archive holds the four files at their FMI paths, the resources read back as the
    /// vehicle and the export, and a unit that cannot trim is not packaged.
    #[test]
    fn archive_layout_and_refusal() {
        let d = Description::default_vehicle();
        let e = Export::new(&d, 1, false, 8.0, 25_000.0, 310.15, 0.01);
        let binary = format!("\x7fELF binary {}", crate::BUILD_MARKER).into_bytes();
        let bytes = package(&d, "default", &e, &binary).expect("packaged");
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("a ZIP");
        let mut read = |name: &str| {
            let mut s = Vec::new();
            zip.by_name(name)
                .expect(name)
                .read_to_end(&mut s)
                .expect("read");
            s
        };
        assert_eq!(read("binaries/linux64/ahv.so"), binary);
        let vehicle = String::from_utf8(read("resources/vehicle.toml")).expect("UTF-8");
        assert_eq!(Description::from_toml(&vehicle).expect("vehicle"), d);
        let export: Export =
            toml::from_str(&String::from_utf8(read("resources/fmu.toml")).expect("UTF-8"))
                .expect("export");
        assert_eq!(export, e);
        let xml = String::from_utf8(read("modelDescription.xml")).expect("UTF-8");
        assert!(xml.contains(&e.guid));
        let far = Export::new(&d, 1, false, 0.5, 25_000.0, 310.15, 0.01);
        let err = package(&d, "default", &far, &binary).expect_err("no trim");
        assert!(err.to_string().contains("Mach number = 0.5"), "{err}");
        let stale = package(&d, "default", &e, b"\x7fELF ahv-fmu-build:0").expect_err("stale");
        assert!(
            stale.to_string().contains("not built from these sources"),
            "{stale}"
        );
        let text = package(&d, "default", &e, b"solid x").expect_err("not ELF");
        assert!(text.to_string().contains("ELF"), "{text}");
    }
}
