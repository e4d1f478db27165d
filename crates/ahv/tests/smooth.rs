//! The coupled model is C¹ over the envelope, so its exact (dual-number) Jacobian is the
//! Jacobian: it agrees with central differences at random states, including states where
//! panels sit exactly at grazing incidence (δ = 0, the windward/leeward switch of every
//! component) — where a law with a corner would show a one-sided derivative whatever the
//! step. And the design-point poles move smoothly with altitude.
//!
//! The short run (CI) draws 160 states; `AHV_LONG_PROPTEST=1` draws 10 000 (a quarter of
//! them viscous; run it with `cargo test --release -p ahv --test smooth`).

use ahv::description::Description;
use ahv::geometry::Geometry;
use ahv::linear::{central_differences, derivative_disagreement, linearize, modes};
use ahv::model::index;
use ahv::trim::{Trim, TrimSettings, trim, trim_from};
use ahv::vehicle::{Options, Vehicle};
use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use std::f64::consts::FRAC_PI_2;

fn long() -> bool {
    std::env::var("AHV_LONG_PROPTEST").is_ok_and(|v| v == "1")
}

/// Sorted distinct angles, to 1e-10 rad.
fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-10);
    v
}

/// The plane angles φ = atan2(n_z, n_x) of the aerodynamic panels (body and wings; the
/// elevators separately, undeflected). A panel is grazing (sin δ = 0) when
/// α − φ' = ±π/2, φ' = φ − δe for an elevator panel (Q = 0, η̇ = 0: no structural velocity).
struct PanelAngles {
    body: Vec<f64>,
    elevator: Vec<f64>,
}

impl PanelAngles {
    fn new(g: &Geometry) -> PanelAngles {
        let p = &g.mesh.panels;
        let elevators = g.elevator_panels();
        let body = (0..p.len())
            .filter(|&i| p.component[i].is_aerodynamic() && !elevators.contains(&i))
            .filter(|&i| p.nx[i].hypot(p.nz[i]) > 1e-9)
            .map(|i| p.nz[i].atan2(p.nx[i]))
            .collect();
        let elevator = g
            .elevator_reference()
            .0
            .iter()
            .map(|&[_, _, nx, nz]| nz.atan2(nx))
            .collect();
        PanelAngles {
            body: distinct(body),
            elevator: distinct(elevator),
        }
    }

    /// The angles of attack within `range` at which some body or wing panel grazes.
    fn grazing_alpha(&self, range: (f64, f64)) -> Vec<f64> {
        let candidates = self
            .body
            .iter()
            .flat_map(|&phi| [phi + FRAC_PI_2, phi - FRAC_PI_2])
            .filter(|a| (range.0..=range.1).contains(a));
        distinct(candidates.collect())
    }

    /// The elevator deflections within `limit` at which some elevator panel grazes at α.
    fn grazing_elevator(&self, alpha: f64, limit: f64) -> Vec<f64> {
        let candidates = self
            .elevator
            .iter()
            .flat_map(|&phi| [phi - alpha + FRAC_PI_2, phi - alpha - FRAC_PI_2])
            .filter(|d| d.abs() <= limit);
        distinct(candidates.collect())
    }
}

/// What a drawn state pins to grazing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Free,
    BodyGrazing,
    ElevatorGrazing,
}

/// One state inside the envelope: Mach 4–14, altitude 15–45 km, α −10…15°, Q ±0.5 rad/s,
/// δe ±20°, δT 0.05–1, η ±10, η̇ ±100 — or, for a grazing kind, α (or δe) at a panel's
/// grazing angle with Q = η̇ = 0 (and η = 0 for the elevator, whose deflection η shifts).
fn state(
    rng: &mut rand_chacha::ChaCha8Rng,
    angles: &PanelAngles,
    modes: usize,
    kind: Kind,
) -> (Vec<f64>, [f64; 2]) {
    let h = rng.random_range(15_000.0..45_000.0);
    let a = ahv::atmosphere::us76(h).map_or(300.0, |s| s.speed_of_sound);
    let range = (-10f64.to_radians(), 15f64.to_radians());
    let mut alpha = rng.random_range(range.0..range.1);
    let mut elevator = rng.random_range(-20f64..20.0).to_radians();
    if kind == Kind::BodyGrazing {
        let g = angles.grazing_alpha(range);
        alpha = g[rng.random_range(0..g.len())];
    }
    if kind == Kind::ElevatorGrazing {
        let g = angles.grazing_elevator(alpha, 20f64.to_radians());
        if !g.is_empty() {
            elevator = g[rng.random_range(0..g.len())];
        }
    }
    let still = kind != Kind::Free;
    let mut x = vec![
        rng.random_range(4.0..14.0) * a,
        alpha,
        if still {
            0.0
        } else {
            rng.random_range(-0.5..0.5)
        },
        alpha + rng.random_range(-0.1..0.1),
        h,
    ];
    let eta_range = if kind == Kind::ElevatorGrazing {
        0.0
    } else {
        10.0
    };
    x.extend((0..modes).map(|_| eta_range * rng.random_range(-1.0..1.0)));
    x.extend((0..modes).map(|_| {
        if still {
            0.0
        } else {
            rng.random_range(-100.0..100.0)
        }
    }));
    (x, [elevator, rng.random_range(0.05..1.0)])
}

/// The largest column-wise disagreement (as [`derivative_disagreement`]) of the exact
/// `[A B]` with central differences, each column at its best of steps 1e-7 … 1e-3 (relative
/// to max(|x_j|, 1)): Q and η̇ move the panels' incidence by only Q·x/V and η̇·φ/V, so their
/// columns need larger steps than V or α to rise above round-off. A state exactly at a corner
/// is straddled by every step.
fn disagreement(v: &Vehicle, x: &[f64], u: &[f64; 2]) -> ahv::Result<f64> {
    let ss = linearize(v, x, u, &[])?;
    let n = x.len();
    let mut best = vec![f64::INFINITY; n + 2];
    for h in [1e-6, 1e-5, 1e-7, 1e-4, 1e-3] {
        let (a, b) = central_differences(v, x, u, h)?;
        for (j, e) in best.iter_mut().enumerate() {
            let column = |m: &DMatrix<f64>, k: usize| {
                DMatrix::from_column_slice(n, 1, m.column(k).as_slice())
            };
            let d = if j < n {
                derivative_disagreement(&column(&ss.a, j), &column(&a, j))
            } else {
                derivative_disagreement(&column(&ss.b, j - n), &column(&b, j - n))
            };
            *e = e.min(d);
        }
        if best.iter().all(|&e| e <= 1e-6) {
            break;
        }
    }
    Ok(best.into_iter().fold(0.0, f64::max))
}

#[test]
fn exact_jacobians_agree_with_central_differences_over_the_envelope() {
    let d = Description::default_vehicle();
    let angles = PanelAngles::new(&Geometry::new(&d).unwrap());
    assert!(angles.grazing_alpha((-0.2, 0.3)).len() >= 3);
    let states: u64 = if long() { 10_000 } else { 160 };
    let vehicles: Vec<Vehicle> = [(1, false), (2, false), (1, true)]
        .into_iter()
        .map(|(modes, viscous)| {
            // The engine's q and ṁ limits are validity checks, not physics: lift them so
            // that more states are evaluated.
            Vehicle::new(
                &d,
                Options::default().with_modes(modes).with_viscous(viscous),
            )
            .unwrap()
            .without_engine_limits()
        })
        .collect();
    let results: Vec<(Kind, bool, Result<f64, String>)> = (0..states)
        .into_par_iter()
        .map(|k| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(k);
            // One in four viscous; kinds in turn.
            let v = &vehicles[if k % 4 == 3 { 2 } else { (k % 2) as usize }];
            let kind = [Kind::Free, Kind::BodyGrazing, Kind::ElevatorGrazing][(k % 3) as usize];
            let (x, u) = state(&mut rng, &angles, v.options().modes, kind);
            let r = match disagreement(v, &x, &u) {
                Ok(e) if e > 1e-6 => Err(format!(
                    "x {x:?} u {u:?} ({kind:?}, viscous {}): disagreement {e:.2e}",
                    v.options().viscous
                )),
                Ok(e) => Ok(e),
                // A NaN guard or a solver failure is a defect, not a state to skip.
                Err(e @ (ahv::Error::NonFinite { .. } | ahv::Error::NoConvergence { .. })) => {
                    Err(format!("x {x:?} u {u:?}: {e}"))
                }
                Err(e) => Err(format!("skip: {e}")),
            };
            (kind, v.options().viscous, r)
        })
        .collect();
    let failures: Vec<&String> = results
        .iter()
        .filter_map(|(_, _, r)| r.as_ref().err().filter(|e| !e.starts_with("skip")))
        .collect();
    let checked: Vec<f64> = results
        .iter()
        .filter_map(|(_, _, r)| r.as_ref().ok().copied())
        .collect();
    let worst = checked.iter().copied().fold(0.0, f64::max);
    let viscous = results.iter().filter(|(_, v, r)| *v && r.is_ok()).count();
    let grazing = results
        .iter()
        .filter(|(k, _, r)| *k != Kind::Free && r.is_ok())
        .count();
    eprintln!(
        "smoothness: {} states, {} checked ({viscous} viscous, {grazing} at grazing), worst \
         disagreement {worst:.2e}, {} failures",
        results.len(),
        checked.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{}",
        failures
            .iter()
            .take(10)
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    // Most of the envelope is inside the engine's working range (unstart, choking, the
    // detached forebody shock are the typed errors skipped).
    assert!(
        checked.len() * 2 >= results.len(),
        "only {} checked",
        checked.len()
    );
    assert!(viscous > 0 && grazing > 0);
}

/// The trimmed design point moved to the nearest grazing angle of a body panel (the upper
/// forebody plane, atan(0.8689/14.3256) = 3.471°, where an earlier trim sat within 2e-4°):
/// one-sided differences in α agree with each other and with the exact derivative, so the
/// pitch stiffness M_α does not depend on the side.
#[test]
fn pitch_stiffness_at_the_upper_forebody_grazing_angle_is_two_sided() {
    let d = Description::default_vehicle();
    let angles = PanelAngles::new(&Geometry::new(&d).unwrap());
    let v = Vehicle::new(&d, Options::default()).unwrap();
    let t = trim(&v, 8.0, 25_000.0).unwrap();
    let graze = angles
        .grazing_alpha((-0.2, 0.3))
        .into_iter()
        .min_by(|a, b| (a - t.alpha).abs().total_cmp(&(b - t.alpha).abs()))
        .unwrap();
    assert!(
        (graze.to_degrees() - 3.471).abs() < 1e-3,
        "{}",
        graze.to_degrees()
    );
    let mut x = t.state.clone();
    x[index::ALPHA] = graze;
    let u = [t.elevator, t.fer];
    let q_dot = |alpha: f64| {
        let mut y = x.clone();
        y[index::ALPHA] = alpha;
        ahv::model::Model::derivatives(&v, &y, &u).unwrap()[index::Q]
    };
    let h = 1e-6;
    let right = (q_dot(graze + h) - q_dot(graze)) / h;
    let left = (q_dot(graze) - q_dot(graze - h)) / h;
    let exact = linearize(&v, &x, &u, &[]).unwrap().a[(index::Q, index::ALPHA)];
    assert!(
        (right / left - 1.0).abs() < 1e-4 && (exact / right - 1.0).abs() < 1e-4,
        "M_α: left {left}, right {right}, exact {exact}"
    );
}

/// Poles of the design point (Mach 8, trimmed, full physics) from 22 to 28 km in
/// 0.1 km steps, by continuation: each pole's second difference along the sweep stays below
/// 2 % of its largest magnitude on the sweep, where a corner in the model (a panel crossing
/// grazing, a limiter) shows as a jump in slope, Δ²p ≈ Δh·Δp′. `AHV_PRINT_SWEEP=1` prints
/// the tracked poles at every altitude.
#[test]
fn design_point_poles_move_smoothly_with_altitude() {
    let d = Description::default_vehicle();
    // Mach 8 below 23.5 km is above the engine's 150 kPa limit (as in the report's sweep).
    let v = Vehicle::new(&d, Options::default())
        .unwrap()
        .without_engine_limits();
    let s = TrimSettings::for_vehicle(&d);
    let mut previous: Option<Trim> = None;
    // Each row: the poles with imaginary part ≥ 0, in the order of the first row.
    let mut rows: Vec<Vec<(f64, f64)>> = Vec::new();
    for i in 0..=60 {
        let h = 22_000.0 + 100.0 * i as f64;
        let t = trim_from(&v, 8.0, h, &s, previous.as_ref())
            .or_else(|_| trim(&v, 8.0, h))
            .unwrap();
        let ss = linearize(&v, &t.state, &[t.elevator, t.fer], &[]).unwrap();
        let mut poles: Vec<(f64, f64)> = modes(&ss.a)
            .unwrap()
            .iter()
            .map(|m| (m.eigenvalue.re, m.eigenvalue.im))
            .filter(|p| p.1 >= 0.0)
            .collect();
        // Track each pole from the previous altitude by its nearest successor (the phugoid
        // and altitude poles cross in real part along the sweep).
        if let Some(last) = rows.last() {
            let mut left = poles;
            poles = last
                .iter()
                .map(|p: &(f64, f64)| {
                    let k = (0..left.len())
                        .min_by(|&a, &b| {
                            let d = |q: (f64, f64)| (q.0 - p.0).hypot(q.1 - p.1);
                            d(left[a]).total_cmp(&d(left[b]))
                        })
                        .unwrap();
                    left.swap_remove(k)
                })
                .collect();
        }
        rows.push(poles);
        previous = Some(t);
    }
    let n = rows[0].len();
    assert!(rows.iter().all(|r| r.len() == n));
    let mut worst = (0.0, 0, 0);
    for k in 0..n {
        let p = |j: usize| rows[j][k];
        // Relative to the pole's largest magnitude along the sweep (the altitude pole
        // passes close to the origin).
        let size = (0..rows.len())
            .map(|j| p(j).0.hypot(p(j).1))
            .fold(0.0, f64::max);
        for i in 1..rows.len() - 1 {
            let d2 = ((p(i + 1).0 - 2.0 * p(i).0 + p(i - 1).0).powi(2)
                + (p(i + 1).1 - 2.0 * p(i).1 + p(i - 1).1).powi(2))
            .sqrt();
            let r = d2 / size;
            if r > worst.0 {
                worst = (r, k, i);
            }
        }
    }
    if std::env::var("AHV_PRINT_SWEEP").is_ok() {
        for (i, r) in rows.iter().enumerate() {
            eprintln!("sweep {} {:?}", 22_000 + 100 * i, r);
        }
    }
    eprintln!(
        "pole sweep: largest second difference {:.2e} of |p| (pole {}, at {} m)",
        worst.0,
        worst.1,
        22_000 + 100 * worst.2
    );
    assert!(worst.0 < 0.02, "{worst:?}");
}
