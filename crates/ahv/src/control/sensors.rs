//! Body-mounted sensors at a station of the flexible body: what an air-data system, an
//! IMU's gyros and its accelerometer read on the bending vehicle.
//!
//! - Angles and rate: `α_m = α + r`, `θ_m = θ + r`, `Q_m = Q + ṙ`, with the local section
//!   rotation `r = −atan(Σ φ_i′(x_s) η_i)` (nose up positive); V and h are read as they are.
//! - Accelerometer: the specific force normal to the flight path, in g,
//!   `n_z = (V γ̇ + g₀ cos γ + l_s Q̇ + Σ φ_i(x_s) η̈_i) / g₀` — the rigid normal load factor
//!   (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., §2.6) plus the
//!   station's pitch acceleration on its arm `l_s` and the local bending acceleration.

use crate::model::{Station, index};

/// Standard gravity (m/s²): the unit of `n_z`.
pub const G0: f64 = 9.80665;

/// The measurements `(V, α_m, Q_m, θ_m, h)` at plant state `x` of a model with
/// `station.shapes.len()` modes.
pub fn measure(station: &Station, x: &[f64]) -> [f64; 5] {
    let n = station.shapes.len();
    let (s, sdot) =
        station
            .shapes
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(s, sd), (i, (_, slope))| {
                (
                    s + slope * x[index::RIGID + i],
                    sd + slope * x[index::RIGID + n + i],
                )
            });
    let r = -s.atan();
    let rdot = -sdot / (1.0 + s * s);
    [
        x[index::V],
        x[index::ALPHA] + r,
        x[index::Q] + rdot,
        x[index::THETA] + r,
        x[index::H],
    ]
}

/// The accelerometer's normal load factor `n_z` (g) at state `x` with rates `xd = ẋ`.
pub fn normal_acceleration_g(station: &Station, x: &[f64], xd: &[f64]) -> f64 {
    let n = station.shapes.len();
    let gamma = x[index::THETA] - x[index::ALPHA];
    let gamma_dot = x[index::Q] - xd[index::ALPHA];
    let bending: f64 = station
        .shapes
        .iter()
        .enumerate()
        .map(|(i, (phi, _))| phi * xd[index::RIGID + n + i])
        .sum();
    (x[index::V] * gamma_dot + G0 * gamma.cos() + station.arm * xd[index::Q] + bending) / G0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn station() -> Station {
        Station {
            arm: 2.0,
            shapes: vec![(0.5, 0.1)],
        }
    }

    /// Level unbending flight reads 1 g and the rigid angles.
    #[test]
    fn level_flight_reads_one_g() {
        let x = [2400.0, 0.03, 0.0, 0.03, 25_000.0, 0.0, 0.0];
        let xd = [0.0; 7];
        assert_eq!(measure(&station(), &x), [2400.0, 0.03, 0.0, 0.03, 25_000.0]);
        assert!((normal_acceleration_g(&station(), &x, &xd) - 1.0).abs() < 1e-15);
    }

    /// A bent section tilts the angle sensors by −atan(φ′η) and its rate by its derivative;
    /// a pull-up (γ̇ = Q − α̇) reads V γ̇ / g₀ more.
    #[test]
    fn bending_and_pull_up_are_seen() {
        let (eta, eta_dot) = (0.2, 1.5);
        let x = [2400.0, 0.03, 0.01, 0.03, 25_000.0, eta, eta_dot];
        let y = measure(&station(), &x);
        let r = -(0.1f64 * eta).atan();
        assert!((y[1] - (0.03 + r)).abs() < 1e-16);
        assert!((y[3] - (0.03 + r)).abs() < 1e-16);
        let rdot = -0.1 * eta_dot / (1.0 + (0.1f64 * eta).powi(2));
        assert!((y[2] - (0.01 + rdot)).abs() < 1e-16);
        let xd = [0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 4.0];
        let expected = (2400.0 * 0.01 + G0 + 2.0 * 0.3 + 0.5 * 4.0) / G0;
        assert!((normal_acceleration_g(&station(), &x, &xd) - expected).abs() < 1e-14);
    }
}
