#![allow(missing_docs, clippy::unwrap_used)]
use ahv::description::Description;
use ahv::linear::{Output, central_differences, derivative_disagreement, linearize};
use ahv::trim::{TrimSettings, trim};
use ahv::vehicle::{Options, Vehicle};
fn main() {
    let d = Description::default_vehicle();
    for viscous in [false, true] {
        let v = Vehicle::new(&d, Options { viscous, ..Options::default() }).unwrap();
        let t = trim(&v, 8.0, 25_000.0, &v.omega, &TrimSettings::for_vehicle(&d)).unwrap();
        let u = [t.elevator, t.fer];
        let ss = linearize(&v, &t.state, &u, &Output::ALL).unwrap();
        for h in [1e-4, 1e-5, 1e-6, 1e-7] {
            let (fa, fb) = central_differences(&v, &t.state, &u, h).unwrap();
            println!("viscous {viscous} h {h:e}: A {:e} B {:e}", derivative_disagreement(&ss.a, &fa), derivative_disagreement(&ss.b, &fb));
        }
    }
}
