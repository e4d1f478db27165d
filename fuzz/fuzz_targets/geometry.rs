//! Arbitrary numbers for the default vehicle's parameters: validation refuses the bad ones
//! with a typed error and the generator never panics on the rest.
#![no_main]

use ahv::description::Description;
use ahv::geometry::Geometry;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|values: [f64; 18]| {
    let mut d = Description::default_vehicle();
    let b = &mut d.body;
    let w = &mut d.wing;
    let targets = [
        &mut b.l,
        &mut b.w,
        &mut b.w_e,
        &mut b.h,
        &mut b.y_e,
        &mut b.d_1f,
        &mut b.x_1e,
        &mut b.x_1f,
        &mut b.x_2e,
        &mut b.x_n,
        &mut b.d_on,
        &mut w.l_wr,
        &mut w.l_wt,
        &mut w.l_ws,
        &mut w.t_s,
        &mut w.c_w,
        &mut w.z_fraction,
        &mut w.x_te,
    ];
    for (t, v) in targets.into_iter().zip(values) {
        *t = v;
    }
    if d.validate().is_ok() {
        let _ = Geometry::new(&d);
    }
});
