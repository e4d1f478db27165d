//! Arbitrary bytes as a vehicle file: parsing and validation never panic, and a file that
//! validates generates a mesh without panicking (mesh sizes capped to keep runs fast).
#![no_main]

use ahv::description::Description;
use ahv::geometry::Geometry;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(d) = Description::from_toml(text) {
        let m = &d.mesh;
        if m.stations * (m.body_span_points + m.wing_span_points) <= 20_000 {
            let _ = Geometry::new(&d);
        }
    }
});
