//! Panel aerodynamics: one condition on the default mesh (~10 k panels) and on a ~100 k-panel
//! mesh, a 1000-condition sweep (parallel), a dual-number evaluation, skin friction on the
//! generic path and in the kernel, the exact methods (tangent wedge + Prandtl–Meyer), and
//! the geometric sensitivities of the coefficients.
//!
//! `cargo bench -p ahv --bench aero`

use std::hint::black_box;

use ahv::aero::{AeroModel, FlowCondition};
use ahv::description::Description;
use ahv::geometry::Geometry;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use num_dual::Dual64;

fn model(scale: usize) -> AeroModel {
    let mut d = Description::default_vehicle();
    d.mesh.stations *= scale;
    d.mesh.body_span_points *= scale;
    d.mesh.wing_span_points *= scale;
    d.mesh.elevator_points *= scale;
    let g = Geometry::new(&d).expect("the default vehicle is valid");
    AeroModel::new(&g, &d)
}

fn aero(c: &mut Criterion) {
    let cond = FlowCondition::new(8.0, 3f64.to_radians(), 2f64.to_radians());
    let mut group = c.benchmark_group("aero");
    for scale in [1, 3] {
        let m = model(scale);
        group.throughput(Throughput::Elements(m.panels() as u64));
        group.bench_function(
            format!("kernel, one condition, {} panels", m.panels()),
            |b| b.iter(|| m.evaluate(black_box(&cond), None)),
        );
        group.bench_function(
            format!("generic f64, one condition, {} panels", m.panels()),
            |b| b.iter(|| m.coefficients(black_box(&cond), None)),
        );
    }
    let m = model(1);
    let dual = FlowCondition::new(
        Dual64::from(8.0),
        Dual64::from(3f64.to_radians()).derivative(),
        Dual64::from(2f64.to_radians()),
    );
    group.throughput(Throughput::Elements(m.panels() as u64));
    group.bench_function(
        format!("one condition, dual in α, {} panels", m.panels()),
        |b| b.iter(|| m.coefficients(black_box(&dual), None)),
    );
    let d = Description::default_vehicle();
    let air = ahv::atmosphere::us76(25_000.0).expect("25 km is in range");
    let fs = ahv::thermal::Freestream {
        mach: 8.0,
        pressure: air.pressure,
        temperature: air.temperature,
    };
    for (name, thermal) in [
        (
            "fixed wall",
            ahv::thermal::ThermalModel::from_description(&d)
                .expect("the default thermal model")
                .with_fixed_wall(1000.0),
        ),
        (
            "radiative wall",
            ahv::thermal::ThermalModel::from_description(&d).expect("the default thermal model"),
        ),
    ] {
        group.bench_function(
            format!("viscous ({name}), one condition, {} panels", m.panels()),
            |b| b.iter(|| m.coefficients_viscous(black_box(&cond), &fs, &thermal, None)),
        );
        group.bench_function(
            format!(
                "kernel, viscous ({name}), one condition, {} panels",
                m.panels()
            ),
            |b| b.iter(|| m.evaluate_viscous(black_box(&cond), &fs, &thermal, None, &[])),
        );
    }
    // The exact methods (tangent wedge, Prandtl–Meyer) on the same mesh.
    let g = Geometry::new(&d).expect("the default vehicle is valid");
    let exact = AeroModel::from_mesh(
        &g.mesh,
        |_| {
            (
                ahv::description::PressureMethod::TangentWedge,
                ahv::description::PressureMethod::PrandtlMeyer,
                ahv::aero::DahlemBuckK::Newtonian,
            )
        },
        m.reference(),
    )
    .expect("a valid reference");
    group.throughput(Throughput::Elements(exact.panels() as u64));
    group.bench_function(
        format!(
            "kernel, tangent wedge + Prandtl-Meyer, one condition, {} panels",
            exact.panels()
        ),
        |b| b.iter(|| exact.evaluate(black_box(&cond), None)),
    );
    let sweep: Vec<_> = (0..1000)
        .map(|i| {
            FlowCondition::new(
                6.0 + 6.0 * (i % 10) as f64 / 9.0,
                (-5.0 + 15.0 * (i / 10) as f64 / 99.0).to_radians(),
                0.0,
            )
        })
        .collect();
    group.throughput(Throughput::Elements((m.panels() * sweep.len()) as u64));
    group.sample_size(10);
    group.bench_function(
        format!("1000-condition sweep, {} panels", m.panels()),
        |b| b.iter(|| m.sweep(black_box(&sweep))),
    );
    // The Python package's `Vehicle.aero` over 10⁴ scattered conditions is this call (its
    // benchmark, crates/ahv-py/bench/aero_overhead.py, times the same conditions).
    let body = ahv::study::aero::AeroBody::vehicle(&d).expect("the default vehicle is valid");
    let request = ahv::study::aero::AeroSweepRequest {
        machs: vec![],
        altitude: 25_000.0,
        alphas: vec![],
        elevators: vec![],
        viscous: false,
        wall: None,
    };
    let sound = air.speed_of_sound;
    let scattered: Vec<_> = (0..10_000)
        .map(|i| {
            let mach = 6.0 + 6.0 * (i % 100) as f64 / 99.0;
            let alpha = (-5.0 + 15.0 * (i / 100) as f64 / 99.0).to_radians();
            let mut c = FlowCondition::new(mach, alpha, 0.0);
            c.speed = mach * sound;
            c
        })
        .collect();
    group.throughput(Throughput::Elements(scattered.len() as u64));
    group.bench_function(
        "study: 10^4 scattered conditions, inviscid (Python's aero)",
        |b| b.iter(|| request.run_at(&body, black_box(&scattered))),
    );
    group.finish();
}

/// Issue goal: every geometric sensitivity at one condition (27 parameters) in ≤ 20× one
/// inviscid evaluation of the same vehicle (`kernel, one condition` above). Measured cold
/// (the geometry's and mass model's dual passes included) and per condition given the
/// vehicle's tangents (the kernel's gradient pass and a dot product per parameter).
fn sensitivity(c: &mut Criterion) {
    use ahv::study::sensitivity::{GeometricSensitivityRequest, VehicleTangents};
    let d = Description::default_vehicle();
    let mut group = c.benchmark_group("sensitivity");
    group.sample_size(20);
    for viscous in [false, true] {
        let request = GeometricSensitivityRequest {
            mach: 8.0,
            altitude: 25_000.0,
            alpha: 3f64.to_radians(),
            elevator: 2f64.to_radians(),
            viscous,
            wall_temperature: 310.15,
            fer: None,
            keys: vec![],
        };
        group.bench_function(
            format!(
                "geometric, all parameters, {}",
                if viscous { "viscous" } else { "inviscid" }
            ),
            |b| b.iter(|| request.run(black_box(&d))),
        );
        // The per-condition part: the vehicle's derivatives built once beforehand.
        let tangents = VehicleTangents::new(&d, &[]).expect("valid");
        group.bench_function(
            format!(
                "geometric, all parameters, one condition given the tangents, {}",
                if viscous { "viscous" } else { "inviscid" }
            ),
            |b| b.iter(|| request.run_with(black_box(&tangents))),
        );
    }
    group.bench_function("vehicle tangents, all parameters (per vehicle)", |b| {
        b.iter(|| VehicleTangents::new(black_box(&d), &[]))
    });
    for viscous in [false, true] {
        let request = ahv::study::sensitivity::trim::TrimSensitivityRequest {
            mach: 8.0,
            altitude: 25_000.0,
            modes: 1,
            viscous,
            structure_temperature: 310.15,
            engine_limits: true,
            keys: vec![],
        };
        group.bench_function(
            format!(
                "trim and its sensitivities, all parameters, {}",
                if viscous { "viscous" } else { "inviscid" }
            ),
            |b| b.iter(|| request.run(black_box(&d))),
        );
        let poles = ahv::study::sensitivity::poles::PoleSensitivityRequest { trim: request };
        group.bench_function(
            format!(
                "trim, poles and zeros and their sensitivities, all parameters, {}",
                if viscous { "viscous" } else { "inviscid" }
            ),
            |b| b.iter(|| poles.run(black_box(&d))),
        );
    }
    group.bench_function("geometry tangents alone, all parameters", |b| {
        let keys: Vec<&str> = ahv::parameters::PARAMETERS.iter().map(|p| p.key).collect();
        b.iter(|| Geometry::tangents(black_box(&d), &keys))
    });
    group.bench_function(
        "geometry and panel model alone (the request's set-up)",
        |b| {
            b.iter(|| {
                let g = Geometry::new(black_box(&d)).expect("valid");
                AeroModel::new(&g, &d)
            })
        },
    );
    group.finish();
}

criterion_group!(benches, aero, sensitivity);
criterion_main!(benches);
