//! Arbitrary bytes as an STL file (ASCII or binary): the reader returns a mesh or a typed
//! error, and never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = ahv::geometry::stl::read_stl(data) {
        let _ = mesh.check();
    }
});
