//! Valid means usable: every vehicle that passes validation meshes closed, outward and
//! finite, or is refused by the generator with a typed error that is not a defect.
//!
//! The input moves the default vehicle's 23 lengths and ratios by factors in [1/10, 10]
//! (two bytes each, log-uniform), may pin a wing or elevator thickness at its smallest
//! allowed ratio, put the trailing edge a hair from or exactly on a station break (or the
//! root leading edge on the cowl lip), and picks a coarse mesh (so a run stays under a
//! millisecond). Raw bit patterns would almost never validate; these do.
#![no_main]

use ahv::description::Description;
use ahv::geometry::Geometry;
use ahv::parameters::PARAMETERS;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = data.iter().copied().chain(std::iter::repeat(0x80));
    let mut factor = || {
        let u = u16::from_le_bytes([bytes.next().unwrap_or(0), bytes.next().unwrap_or(0x80)]);
        10f64.powf(2.0 * (f64::from(u) / 65_535.0) - 1.0)
    };
    let mut d = Description::default_vehicle();
    // The 21 geometry parameters and the 2 reference ones, in the vehicle file's order.
    for p in PARAMETERS
        .iter()
        .filter(|p| matches!(p.field, "geometry" | "reference"))
    {
        let moved = p.get(&d) * factor();
        p.set(&mut d, moved);
    }
    let flags = data.get(46).copied().unwrap_or(0);
    // Float-noise corners: the thinnest wing or elevator allowed, a trailing edge a hair
    // from the body's end or from the station of the engine's exit.
    if flags & 1 != 0 {
        d.wing.c_w = 1e-4;
    }
    if flags & 2 != 0 {
        d.elevator.thickness = 1e-4;
    }
    if flags & 4 != 0 {
        d.wing.x_te = 1.0 - 1e-11;
    }
    if flags & 8 != 0 {
        d.wing.x_te = d.body.x_2e + 1e-11;
    }
    // Coincidences by design: exact in the file, or to rounding once multiplied out.
    if flags & 16 != 0 {
        d.wing.x_te = d.body.x_2e;
    }
    if flags & 32 != 0 {
        d.wing.x_te = 1.0;
    }
    if flags & 64 != 0 {
        // The wing root's leading edge on the cowl lip.
        d.wing.l_wr = (d.wing.x_te - d.body.x_1e) * d.body.l;
    }
    if flags & 128 != 0 {
        d.body.x_n = d.body.x_2e;
    }
    let size = |k: usize, n: u8| usize::from(data.get(47 + k).copied().unwrap_or(0) % n);
    d.mesh.stations = 4 + size(0, 60);
    d.mesh.body_span_points = 2 + size(1, 12);
    d.mesh.wing_span_points = 2 + size(2, 12);
    d.mesh.elevator_points = 2 + size(3, 10);
    if d.validate().is_err() {
        return;
    }
    let g = match Geometry::new(&d) {
        Ok(g) => g,
        Err(e) => {
            let e = e.to_string();
            assert!(
                !e.contains("defect"),
                "a valid vehicle reached a guard: {e}"
            );
            return;
        }
    };
    let check = g.mesh.check();
    assert!(
        check.is_valid(),
        "a valid vehicle meshes open or inward: {check:?}"
    );
    let p = g.mesh.properties();
    assert!(p.volume.is_finite() && p.volume > 0.0 && p.planform_area.is_finite());
    assert!(g.mesh.panels.area.iter().all(|a| a.is_finite() && *a > 0.0));
    assert!(g.mesh.vertices.iter().flatten().all(|x| x.is_finite()));
});
