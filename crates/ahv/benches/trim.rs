//! Trim speed: one full-physics trim of the default vehicle (inviscid, one mode) at Mach 8,
//! 25 km, and a 10 × 13 trim map (Mach 6–12 by 0.5, 22–31 km by 1 km) in parallel.
//!
//! `cargo bench -p ahv --bench trim`

use std::hint::black_box;

use ahv::description::Description;
use ahv::trim::trim;
use ahv::vehicle::{Options, Vehicle};
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

fn trims(c: &mut Criterion) {
    let d = Description::default_vehicle();
    let v = Vehicle::new(
        &d,
        Options {
            viscous: false,
            ..Options::default()
        },
    )
    .expect("default vehicle");
    let mut group = c.benchmark_group("trim");
    group.sample_size(10);
    group.bench_function("one trim, Mach 8, 25 km, inviscid", |b| {
        b.iter(|| trim(&v, black_box(8.0), 25_000.0))
    });
    let cells: Vec<(f64, f64)> = (0..13)
        .flat_map(|i| (0..10).map(move |k| (6.0 + 0.5 * i as f64, 22_000.0 + 1000.0 * k as f64)))
        .collect();
    group.bench_function("10 x 13 trim map, all threads", |b| {
        b.iter(|| {
            cells
                .par_iter()
                .map(|&(m, h)| trim(&v, m, h).is_ok())
                .filter(|ok| *ok)
                .count()
        })
    });
    group.finish();
}

criterion_group!(benches, trims);
criterion_main!(benches);
