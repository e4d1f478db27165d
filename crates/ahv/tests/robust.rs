//! Robustness of the whole model: random valid vehicles, random states and controls inside
//! the documented envelope — every output finite, or a typed error that names a quantity.
//!
//! The short run (CI) draws 24 vehicles × 40 states; `AHV_LONG_PROPTEST=1` draws 200
//! vehicles × 6 000 states (a tenth of that for the viscous eighth: 1.07 × 10⁶ evaluations;
//! run it with `cargo test --release`).

use ahv::Error;
use ahv::description::Description;
use ahv::geometry::Geometry;
use ahv::model::Model;
use ahv::vehicle::{Options, Vehicle};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

fn long() -> bool {
    std::env::var("AHV_LONG_PROPTEST").is_ok_and(|v| v == "1")
}

/// The default vehicle with every geometric, mass and engine parameter scaled by its own
/// factor in [0.8, 1.25]; only valid descriptions are kept.
fn vehicles() -> impl Strategy<Value = Description> {
    prop::collection::vec(0.8..1.25_f64, 24).prop_filter_map("invalid vehicle", |k| {
        let mut d = Description::default_vehicle();
        let b = &mut d.body;
        for (v, f) in [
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
        ]
        .into_iter()
        .zip(&k)
        {
            *v *= f;
        }
        let w = &mut d.wing;
        for (v, f) in [
            &mut w.l_wr,
            &mut w.l_wt,
            &mut w.l_ws,
            &mut w.t_s,
            &mut w.c_w,
        ]
        .into_iter()
        .zip(&k[11..])
        {
            *v *= f;
        }
        d.mass.mass *= k[16];
        // k[17], k[18] ∈ [0.8, 1.25] → taper −0.4…0.5 and a point mass of 0–25 % of the mass.
        d.mass.taper = (k[17] - 1.0) * 2.0;
        d.mass.points = vec![ahv::description::PointMass {
            mass: d.mass.mass * (k[18] - 0.8) / 1.8,
            x: 0.6,
            z: 0.0,
        }];
        d.engine.internal_contraction *= k[19];
        d.engine.compression_efficiency = (d.engine.compression_efficiency * k[20]).min(1.0);
        d.structure.first_mode_frequency *= k[21];
        d.elevator.chord *= k[22];
        d.elevator.span *= k[23];
        d.reference.area = d.body.l * d.body.w;
        d.reference.chord = d.body.l;
        // Every check a vehicle file gets (`ahv vehicle check`): ranges, outline, names.
        (d.validate().is_ok() && ahv::study::geometry::check(&d).is_ok()).then_some(d)
    })
}

/// One random state and control inside the documented envelope: Mach 4–14, altitude
/// 15–45 km, α −10…15°, Q ±0.5 rad/s, δe ±20°, δT 0–1, η ±10, η̇ ±100.
fn state(rng: &mut rand_chacha::ChaCha8Rng, modes: usize) -> (Vec<f64>, [f64; 2]) {
    let h = rng.random_range(15_000.0..45_000.0);
    let a = ahv::atmosphere::us76(h).map_or(300.0, |s| s.speed_of_sound);
    let alpha: f64 = rng.random_range(-10.0_f64..15.0).to_radians();
    let mut x = vec![
        rng.random_range(4.0..14.0) * a,
        alpha,
        rng.random_range(-0.5..0.5),
        alpha + rng.random_range(-0.1..0.1),
        h,
    ];
    x.extend((0..modes).map(|_| rng.random_range(-10.0..10.0)));
    x.extend((0..modes).map(|_| rng.random_range(-100.0..100.0)));
    let u = [
        rng.random_range(-20.0_f64..20.0).to_radians(),
        rng.random_range(0.0..1.0),
    ];
    (x, u)
}

/// Finite, or an error that names what broke — never a defect.
fn acceptable(r: &ahv::Result<Vec<f64>>) -> Result<(), String> {
    match r {
        Ok(dx) if dx.iter().all(|v| v.is_finite()) => Ok(()),
        Ok(dx) => Err(format!("non-finite derivative {dx:?}")),
        Err(Error::NonFinite { quantity }) => Err(format!("NaN guard fired: {quantity}")),
        Err(e @ Error::NoConvergence { .. }) => Err(format!("solver defect: {e}")),
        Err(e) if e.to_string().trim().is_empty() => Err("an error without a message".into()),
        Err(_) => Ok(()),
    }
}

#[test]
fn random_vehicles_and_states_give_finite_derivatives_or_typed_errors() {
    let (cases, states) = if long() { (200, 6_000) } else { (24, 40) };
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let evaluated = std::sync::atomic::AtomicUsize::new(0);
    let errors = std::sync::atomic::AtomicUsize::new(0);
    runner
        .run(
            &(vehicles(), 0u64..u64::MAX, 1usize..4),
            |(d, seed, modes)| {
                let g = Geometry::new(&d).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let c = g.mesh.check();
                prop_assert!(c.is_valid(), "{c:?}");
                prop_assert!(g.mesh.properties().volume > 0.0);
                let v = Vehicle::new(
                    &d,
                    Options::default()
                        .with_modes(modes)
                        .with_viscous(seed % 8 == 0),
                )
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
                let n = if v.options().viscous {
                    states / 10
                } else {
                    states
                };
                let failures: Vec<String> = (0..n)
                    .into_par_iter()
                    .filter_map(|k| {
                        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ k as u64);
                        let (x, u) = state(&mut rng, modes);
                        let r = v.derivatives_f64(&x, &u);
                        evaluated.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if r.is_err() {
                            errors.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        }
                        acceptable(&r)
                            .err()
                            .map(|e| format!("x {x:?} u {u:?}: {e}"))
                    })
                    .collect();
                prop_assert!(failures.is_empty(), "{}", failures.join("\n"));
                Ok(())
            },
        )
        .unwrap();
    let (n, e) = (evaluated.into_inner(), errors.into_inner());
    eprintln!("robustness: {n} evaluations, {e} typed errors, no NaN, no defect");
    assert!(n >= (cases as usize) * states / 10);
}
