//! Trim speed: one trim of the default vehicle (one mode, inviscid and viscous) at Mach 8,
//! 25 km, a 10 × 13 trim map (Mach 6–12 by 0.5, 22–31 km by 1 km) in parallel, and the
//! trim's exact Jacobian (four columns) from the tangent pass against dual numbers.
//!
//! `cargo bench -p ahv --bench trim`

use std::hint::black_box;

use ahv::description::Description;
use ahv::model::Model;
use ahv::trim::trim;
use ahv::vehicle::{Options, Vehicle};
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

fn trims(c: &mut Criterion) {
    let d = Description::default_vehicle();
    let v = Vehicle::new(&d, Options::default().with_viscous(false)).expect("default vehicle");
    let viscous = Vehicle::new(&d, Options::default()).expect("default vehicle");
    let mut group = c.benchmark_group("trim");
    group.sample_size(10);
    group.bench_function("one trim, Mach 8, 25 km, inviscid", |b| {
        b.iter(|| trim(&v, black_box(8.0), 25_000.0))
    });
    group.bench_function("one trim, Mach 8, 25 km, viscous", |b| {
        b.iter(|| trim(&viscous, black_box(8.0), 25_000.0))
    });
    let t = trim(&viscous, 8.0, 25_000.0).expect("the design point trims");
    let u = [t.elevator, t.fer];
    let directions: Vec<(Vec<f64>, [f64; 2])> = (0..4)
        .map(|k| {
            let mut dx = vec![0.0; t.state.len()];
            let mut du = [0.0; 2];
            match k {
                0 => (dx[1], dx[3]) = (1.0, 1.0),
                1 | 2 => du[k - 1] = 1.0,
                _ => dx[5] = 1.0,
            }
            (dx, du)
        })
        .collect();
    group.bench_function("trim Jacobian (4 columns), viscous, tangent pass", |b| {
        b.iter(|| viscous.derivatives_along(black_box(&t.state), &u, &directions))
    });
    group.bench_function("trim Jacobian (4 columns), viscous, dual numbers", |b| {
        b.iter(|| ahv::model::dual_directions(&viscous, black_box(&t.state), &u, &directions))
    });
    group.bench_function("ẋ, viscous, kernel", |b| {
        b.iter(|| viscous.derivatives_f64(black_box(&t.state), &u))
    });
    let cells: Vec<(f64, f64)> = (0..13)
        .flat_map(|i| (0..10).map(move |k| (6.0 + 0.5 * i as f64, 22_000.0 + 1000.0 * k as f64)))
        .collect();
    for (name, model) in [("inviscid", &v), ("viscous", &viscous)] {
        group.bench_function(format!("10 x 13 trim map, {name}, all threads"), |b| {
            b.iter(|| {
                cells
                    .par_iter()
                    .map(|&(m, h)| trim(model, m, h).is_ok())
                    .filter(|ok| *ok)
                    .count()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, trims);
criterion_main!(benches);
