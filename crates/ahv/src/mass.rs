//! Mass properties from the one mass description of a vehicle: a distributed mass along
//! the body, `m(x) = (M_d/L)·[1 + t·(2x/L − 1)]` (t the taper; t = 0 is the paper's uniform
//! beam), plus point masses `m_p` at `(x_p, z_p)`. The rigid body and the beam both read it,
//! so they cannot disagree:
//!
//! * mass `m = M_d + Σ m_p`;
//! * c.g. `x_cg = (∫ m(x) x dx + Σ m_p x_p)/m`, the distributed part's centroid being
//!   `L(1/2 + t/6)`; `z_cg` likewise;
//! * pitch inertia about the c.g. `I_yy = ∫ m(x)(x − x_cg)² dx + M_d (z_d − z_cg)² +
//!   Σ m_p [(x_p − x_cg)² + (z_p − z_cg)²]`, with `∫ m(x)(x − x̄)² dx = M_d L² (1/12 − t²/36)`
//!   about the distributed part's own centroid x̄ (parallel axes otherwise). The body is a line:
//!   its depth (a few metres against L ≈ 30 m) adds under 1 % and is left out.
//!
//! The beam's modes with this m(x) are in [`crate::structure`].

use crate::description::Description;
use crate::parameters::{Seed, Values};
use crate::scalar::Scalar;

/// Mass, c.g. and pitch inertia of a vehicle.
/// In `T`: plain numbers, or dual numbers carrying derivatives with respect to the vehicle's
/// parameters ([`Distribution::seeded`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MassProperties<T = f64> {
    /// Total mass (kg).
    #[serde(rename = "mass_kg")]
    pub mass: T,
    /// c.g. station (m from the nose).
    #[serde(rename = "x_cg_m")]
    pub x_cg: T,
    /// c.g. height (m, up).
    #[serde(rename = "z_cg_m")]
    pub z_cg: T,
    /// Pitch moment of inertia about the c.g. (kg m²).
    #[serde(rename = "pitch_inertia_kg_m2")]
    pub pitch_inertia: T,
}

/// The mass distribution along the body, in `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution<T = f64> {
    /// Body length L (m).
    pub length: T,
    /// Distributed mass M_d (kg).
    pub distributed: T,
    /// Taper t.
    pub taper: T,
    /// Height of the distributed mass (m).
    pub z: T,
    /// Point masses `(m_p, x_p, z_p)` (kg, m from the nose, m).
    pub points: Vec<(T, T, T)>,
}

impl Distribution {
    /// The distribution of the vehicle described by `d` (validated).
    pub fn of(d: &Description) -> Distribution {
        Distribution::seeded(d, &Values)
    }
}

impl<T: Scalar> Distribution<T> {
    /// [`Distribution::of`] with the parameters read through `seed` (`body.L`, `mass.*`;
    /// the point masses are constants).
    pub fn seeded(d: &Description, seed: &impl Seed<T>) -> Distribution<T> {
        let l = seed.value("body.L", d.body.l);
        Distribution {
            length: l,
            distributed: seed.value("mass.mass", d.mass.mass),
            taper: seed.value("mass.taper", d.mass.taper),
            z: seed.value("mass.z", d.mass.z),
            points: d
                .mass
                .points
                .iter()
                .map(|p| (T::cst(p.mass), l * p.x, T::cst(p.z)))
                .collect(),
        }
    }

    /// Mass, c.g. and pitch inertia.
    pub fn properties(&self) -> MassProperties<T> {
        let (l, md, t) = (self.length, self.distributed, self.taper);
        let zero = T::cst(0.0);
        let x_bar = l * (t / 6.0 + 0.5);
        let mass = md + self.points.iter().fold(zero, |s, p| s + p.0);
        let x_cg = (md * x_bar + self.points.iter().fold(zero, |s, p| s + p.0 * p.1)) / mass;
        let z_cg = (md * self.z + self.points.iter().fold(zero, |s, p| s + p.0 * p.2)) / mass;
        let own = md * l * l * (-(t * t) / 36.0 + 1.0 / 12.0);
        let pitch_inertia = own
            + md * ((x_bar - x_cg).powi(2) + (self.z - z_cg).powi(2))
            + self.points.iter().fold(zero, |s, &(m, x, z)| {
                s + m * ((x - x_cg).powi(2) + (z - z_cg).powi(2))
            });
        MassProperties {
            mass,
            x_cg,
            z_cg,
            pitch_inertia,
        }
    }
}

impl Distribution {
    /// Mass per length m(x) (kg/m) at `x` (m from the nose).
    pub fn line_density(&self, x: f64) -> f64 {
        let l = self.length;
        self.distributed / l * (1.0 + self.taper * (2.0 * x / l - 1.0))
    }

    /// Mean mass per length M_d/L of the distributed part (kg/m).
    pub fn mean_line_density(&self) -> f64 {
        self.distributed / self.length
    }

    /// Whether the beam is the paper's uniform one (no taper, no point mass), whose modes
    /// are the analytic free–free ones.
    pub fn is_uniform(&self) -> bool {
        self.taper == 0.0 && self.points.is_empty()
    }
}

impl MassProperties {
    /// The mass properties of the vehicle described by `d`.
    pub fn of(d: &Description) -> MassProperties {
        Distribution::of(d).properties()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss–Legendre-free check: the closed forms against a fine midpoint sum.
    #[test]
    fn closed_forms_match_the_integrals() {
        let d = Distribution {
            length: 30.0,
            distributed: 1.0e5,
            taper: 0.4,
            z: 0.3,
            points: vec![(2.0e4, 21.0, -0.5), (5.0e3, 3.0, 1.0)],
        };
        let n = 200_000;
        let h = d.length / n as f64;
        let (mut m, mut mx, mut mz) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let x = (k as f64 + 0.5) * h;
            let dm = d.line_density(x) * h;
            (m, mx, mz) = (m + dm, mx + dm * x, mz + dm * d.z);
        }
        for &(pm, px, pz) in &d.points {
            (m, mx, mz) = (m + pm, mx + pm * px, mz + pm * pz);
        }
        let (xc, zc) = (mx / m, mz / m);
        let mut iyy: f64 = d
            .points
            .iter()
            .map(|&(pm, px, pz)| pm * ((px - xc).powi(2) + (pz - zc).powi(2)))
            .sum();
        for k in 0..n {
            let x = (k as f64 + 0.5) * h;
            iyy += d.line_density(x) * h * ((x - xc).powi(2) + (d.z - zc).powi(2));
        }
        let p = d.properties();
        assert!((p.mass / m - 1.0).abs() < 1e-12);
        assert!((p.x_cg - xc).abs() < 1e-9 && (p.z_cg - zc).abs() < 1e-12);
        assert!(
            (p.pitch_inertia / iyy - 1.0).abs() < 1e-8,
            "{} vs {iyy}",
            p.pitch_inertia
        );
    }

    /// The default vehicle: uniform, c.g. at L/2, I_yy = m L²/12 (9.83e6 kg m²).
    #[test]
    fn the_default_vehicle_is_a_uniform_beam() {
        let d = Description::default_vehicle();
        let p = MassProperties::of(&d);
        assert!(Distribution::of(&d).is_uniform());
        assert_eq!(p.x_cg, 0.5 * d.body.l);
        assert!((p.pitch_inertia / (d.mass.mass * d.body.l * d.body.l / 12.0) - 1.0).abs() < 1e-14);
    }
}
