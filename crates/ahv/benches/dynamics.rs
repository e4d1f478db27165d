//! Simulation speed of the coupled vehicle: 1 s of flight, one bending mode, RK4 at
//! 0.01 s (400 derivative evaluations), inviscid (the batch kernel) and viscous.
//!
//! `cargo bench -p ahv --bench dynamics`

use std::hint::black_box;

use ahv::description::Description;
use ahv::dynamics::{Method, simulate};
use ahv::vehicle::{Options, Vehicle};
use criterion::{Criterion, criterion_group, criterion_main};

fn dynamics(c: &mut Criterion) {
    let d = Description::default_vehicle();
    let x0 = [2387.1, 0.0785, 0.0, 0.0785, 25_000.0, 0.1, 0.0];
    let mut group = c.benchmark_group("simulate 1 s");
    group.sample_size(10);
    for viscous in [false, true] {
        let v =
            Vehicle::new(&d, Options::default().with_viscous(viscous)).expect("default vehicle");
        group.bench_function(format!("RK4 0.01 s, 1 mode, viscous {viscous}"), |b| {
            b.iter(|| {
                simulate(
                    &v,
                    black_box(&x0),
                    |_| [0.0, 0.25],
                    1.0,
                    0.01,
                    Method::Rk4 { step: 0.01 },
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
