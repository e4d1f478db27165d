//! Database and fit speed: the Table 3 grid (4 608 points, 1 536 airframe evaluations on
//! the 9 996-panel default mesh, inviscid through the batch kernel), the five fits of it,
//! and one fitted-model derivative evaluation.
//!
//! `cargo bench -p ahv --bench database`

use std::hint::black_box;

use ahv::database::{Evaluator, Grid};
use ahv::description::Description;
use ahv::fit::{FitSettings, FitVehicle, fit_model};
use ahv::model::Model;
use ahv::vehicle::{Options, Vehicle};
use criterion::{Criterion, criterion_group, criterion_main};

fn database(c: &mut Criterion) {
    let d = Description::default_vehicle();
    let v = Vehicle::new(&d, Options::default().with_viscous(false)).expect("default vehicle");
    let e = Evaluator::new(&v, 25_000.0).expect("25 km");
    let grid = Grid::table3();
    let mut group = c.benchmark_group("database");
    group.sample_size(10);
    group.bench_function("Table 3, inviscid, all threads", |b| {
        b.iter(|| e.grid(black_box(&grid), &|| {}))
    });
    let rows = e.grid(&grid, &|| {}).expect("Table 3");
    let inputs: Vec<[f64; 6]> = rows.iter().map(|r| r.point.to_array()).collect();
    let outputs: Vec<[Option<f64>; 5]> = rows.iter().map(|r| r.outputs()).collect();
    let vehicle = FitVehicle::from_description(&d, v.omega()[0]);
    group.bench_function("fit C_L, C_D, C_M, C_T, C_N of Table 3", |b| {
        b.iter(|| {
            fit_model(
                black_box(&inputs),
                &outputs,
                vehicle.clone(),
                &FitSettings::default(),
            )
        })
    });
    group.finish();
    let (m, _) = fit_model(&inputs, &outputs, vehicle, &FitSettings::default()).expect("fit");
    let x = [2387.1, 0.06, 0.0, 0.06, 25_000.0, 0.1, 0.0];
    c.bench_function("fitted model: one derivative evaluation", |b| {
        b.iter(|| m.derivatives(black_box(&x), &[0.2, 0.4]))
    });
}

criterion_group!(benches, database);
criterion_main!(benches);
