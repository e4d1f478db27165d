//! All-moving elevators: closed diamond-section slabs hinged at their leading edge.
//!
//! Each elevator is lofted along y (stations root to tip, a diamond loop in x–z at each)
//! and capped at both ends. A deflection δe rotates it about its hinge line, the leading
//! edge, parallel to y: positive δe puts the trailing edge down (x, z relative to the
//! hinge: `x′ = x cos δe + z sin δe`, `z′ = −x sin δe + z cos δe`).

use super::loft::{Loft, Ring, Shell};
use super::mesh::Component;
use crate::scalar::Scalar;

/// Planform and section of one elevator, in `T` (plain lengths, or dual numbers carrying
/// their derivatives with respect to the vehicle's parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElevatorShape<T = f64> {
    /// Hinge (leading-edge) station x (m).
    pub hinge_x: T,
    /// Hinge height z (m).
    pub hinge_z: T,
    /// Chord (m).
    pub chord: T,
    /// Spanwise extent, inner and outer y (m), inner < outer.
    pub y_range: (T, T),
    /// Thickness-to-chord ratio.
    pub thickness: T,
}

/// One elevator's station ring at span fraction `j/n`, `n` points chordwise.
fn ring<T: Scalar>(e: &ElevatorShape<T>, n: usize, j: usize) -> Vec<[T; 3]> {
    let (y0, y1) = e.y_range;
    let y = y0 + (y1 - y0) * j as f64 / n as f64;
    let t = |xi: f64| e.thickness * e.chord * 2.0 * xi.min(1.0 - xi);
    let mut r = Vec::with_capacity(2 * n);
    for i in 0..=n {
        let xi = i as f64 / n as f64;
        r.push([e.hinge_x + e.chord * xi, y, e.hinge_z + t(xi) * 0.5]);
    }
    for i in (1..n).rev() {
        let xi = i as f64 / n as f64;
        r.push([e.hinge_x + e.chord * xi, y, e.hinge_z - t(xi) * 0.5]);
    }
    r
}

/// Builds one elevator shell with `n` points chordwise and spanwise: the topology of the
/// plain shape `e0`, the positions of `e` (the same shape in `T`).
pub(crate) fn build<T: Scalar>(e0: &ElevatorShape, e: &ElevatorShape<T>, n: usize) -> Shell<T> {
    let mut loft = Loft::new();
    let rings: Vec<Ring<T>> = (0..=n)
        .map(|j| Ring {
            keys: ring(e0, n, j),
            values: ring(e, n, j),
        })
        .collect();
    for w in rings.windows(2) {
        loft.strip(&w[0], &w[1], |_, c| (Component::Elevator, c[0] - e.hinge_x));
    }
    loft.cap(&rings[0], [0.0, -1.0, 0.0], Component::Elevator);
    loft.cap(&rings[n], [0.0, 1.0, 0.0], Component::Elevator);
    loft.finish()
}

/// Rotates the point or direction `(x, z)`, given relative to the hinge, by δe about the
/// hinge line (trailing edge down for δe > 0). Generic so the aerodynamics can
/// differentiate with respect to δe.
#[inline]
pub fn rotate_about_hinge<T: Scalar>(x: f64, z: f64, delta: T) -> (T, T) {
    let (s, c) = delta.sin_cos();
    (c * x + s * z, c * z - s * x)
}
