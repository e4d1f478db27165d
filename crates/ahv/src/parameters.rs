//! The vehicle file's continuous design parameters, by key: what a geometric sensitivity is
//! taken with respect to.
//!
//! Each [`Parameter`] names one number of the vehicle file in its own unit (metres, degrees,
//! fractions of the body length, kilograms), so a derivative `∂y/∂p` reads "per metre of
//! `body.L`" or "per degree of `body.D_1F`", as the file is written. A [`Seed`] turns the
//! description's numbers into scalars of the physics ([`crate::scalar::Scalar`]): the plain
//! values, or dual numbers whose derivative parts mark the parameters being differentiated.

use num_dual::DualSVec64;

use crate::description::Description;
use crate::scalar::Scalar;

/// One continuous number of the vehicle file.
#[derive(Debug, Clone, Copy)]
pub struct Parameter {
    /// Its key in the vehicle file, e.g. `body.L`.
    pub key: &'static str,
    /// Its unit as written in the file.
    pub unit: &'static str,
    /// What it shapes: `geometry` (the mesh and the flow path), `engine`, `mass` or
    /// `reference`.
    pub field: &'static str,
    get: fn(&Description) -> f64,
    set: fn(&mut Description, f64),
}

impl Parameter {
    /// Its value in `d`.
    pub fn get(&self, d: &Description) -> f64 {
        (self.get)(d)
    }

    /// Sets its value in `d` (not validated: [`Description::validate`] does that).
    pub fn set(&self, d: &mut Description, value: f64) {
        (self.set)(d, value)
    }

    /// The parameter of this key, if any.
    pub fn by_key(key: &str) -> Option<&'static Parameter> {
        PARAMETERS.iter().find(|p| p.key == key)
    }

    /// The parameter of this key.
    ///
    /// # Errors
    /// [`crate::Error::UnknownParameter`], listing the keys.
    pub fn lookup(key: &str) -> crate::Result<&'static Parameter> {
        Parameter::by_key(key).ok_or_else(|| crate::Error::UnknownParameter { key: key.into() })
    }
}

macro_rules! parameters {
    ($($key:literal, $unit:literal, $field:literal, $($path:ident).+;)*) => {
        /// Every continuous parameter a geometric sensitivity can be taken with respect to:
        /// Table 1 (body and wing), the elevator, the engine's internal contraction, the mass
        /// description and the reference quantities, in vehicle-file order.
        pub const PARAMETERS: &[Parameter] = &[$(Parameter {
            key: $key,
            unit: $unit,
            field: $field,
            get: |d| d.$($path).+,
            set: |d, v| d.$($path).+ = v,
        }),*];
    };
}

parameters! {
    "body.L", "m", "geometry", body.l;
    "body.W", "m", "geometry", body.w;
    "body.H", "m", "geometry", body.h;
    "body.W_E", "m", "geometry", body.w_e;
    "body.Y_E", "m", "geometry", body.y_e;
    "body.D_1F", "deg", "geometry", body.d_1f;
    "body.X_1F", "1", "geometry", body.x_1f;
    "body.X_N", "1", "geometry", body.x_n;
    "body.D_ON", "deg", "geometry", body.d_on;
    "body.X_1E", "1", "geometry", body.x_1e;
    "body.X_2E", "1", "geometry", body.x_2e;
    "wing.L_WR", "m", "geometry", wing.l_wr;
    "wing.L_WT", "m", "geometry", wing.l_wt;
    "wing.L_WS", "m", "geometry", wing.l_ws;
    "wing.T_S", "deg", "geometry", wing.t_s;
    "wing.C_W", "1", "geometry", wing.c_w;
    "wing.x_te", "1", "geometry", wing.x_te;
    "wing.z_fraction", "1", "geometry", wing.z_fraction;
    "elevator.chord", "m", "geometry", elevator.chord;
    "elevator.span", "m", "geometry", elevator.span;
    "elevator.thickness", "1", "geometry", elevator.thickness;
    "engine.internal_contraction", "1", "engine", engine.internal_contraction;
    "mass.mass", "kg", "mass", mass.mass;
    "mass.taper", "1", "mass", mass.taper;
    "mass.z", "m", "mass", mass.z;
    "reference.area", "m²", "reference", reference.area;
    "reference.chord", "m", "reference", reference.chord;
}

/// How the description's numbers enter a computation as scalars: `value(key, v)` is the
/// parameter `key` of value `v` as a `T`, carrying derivative parts where `key` is seeded.
pub trait Seed<T: Scalar> {
    /// The parameter `key` (a [`Parameter::key`]) of value `v`.
    fn value(&self, key: &'static str, v: f64) -> T;
}

/// The plain values: no derivative.
#[derive(Debug, Clone, Copy, Default)]
pub struct Values;

impl Seed<f64> for Values {
    #[inline]
    fn value(&self, _: &'static str, v: f64) -> f64 {
        v
    }
}

/// Up to `D` parameters seeded, direction j along `keys[j]`.
#[derive(Debug, Clone, Copy)]
pub struct Directions<'a, const D: usize> {
    /// The keys, one per direction (fewer than `D` leaves the rest zero).
    pub keys: &'a [&'static str],
}

impl<const D: usize> Seed<DualSVec64<D>> for Directions<'_, D> {
    fn value(&self, key: &'static str, v: f64) -> DualSVec64<D> {
        match self.keys.iter().position(|&k| k == key) {
            Some(j) => DualSVec64::new(
                v,
                num_dual::Derivative::derivative_generic(nalgebra::Const::<D>, nalgebra::U1, j),
            ),
            None => DualSVec64::from(v),
        }
    }
}

/// One parameter seeded (or none): the derivative along `key`.
#[derive(Debug, Clone, Copy)]
pub struct Along {
    /// The parameter, or `None` for constants throughout.
    pub key: Option<&'static str>,
}

impl Seed<num_dual::Dual64> for Along {
    fn value(&self, key: &'static str, v: f64) -> num_dual::Dual64 {
        if self.key == Some(key) {
            num_dual::Dual64::new(v, 1.0)
        } else {
            num_dual::Dual64::from(v)
        }
    }
}

/// The derivative parts of a dual number of [`Directions`], zeros where it carries none.
pub fn parts<const D: usize>(x: &DualSVec64<D>) -> [f64; D] {
    x.eps
        .0
        .as_ref()
        .map_or([0.0; D], |m| std::array::from_fn(|j| m[j]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_reads_and_writes_its_own_field() {
        let d = Description::default_vehicle();
        for p in PARAMETERS {
            let mut e = d.clone();
            let v = p.get(&d);
            p.set(&mut e, v * 1.5 + 1.0);
            assert_eq!(p.get(&e), v * 1.5 + 1.0, "{}", p.key);
            // Only this field moved.
            for q in PARAMETERS.iter().filter(|q| q.key != p.key) {
                assert_eq!(q.get(&e), q.get(&d), "{} moved {}", p.key, q.key);
            }
        }
        assert!(Parameter::by_key("body.L").is_some() && Parameter::by_key("body.Q").is_none());
    }

    #[test]
    fn directions_seed_their_keys_only() {
        let s = Directions::<2> {
            keys: &["body.L", "wing.C_W"],
        };
        let l = s.value("body.L", 30.0);
        let c = s.value("wing.C_W", 0.03);
        let h = s.value("body.H", 3.0);
        assert_eq!(l.re, 30.0);
        assert_eq!(
            l.eps.unwrap_generic(nalgebra::Const::<2>, nalgebra::U1)[0],
            1.0
        );
        assert_eq!(
            c.eps.unwrap_generic(nalgebra::Const::<2>, nalgebra::U1)[1],
            1.0
        );
        assert_eq!(
            h.eps
                .unwrap_generic(nalgebra::Const::<2>, nalgebra::U1)
                .sum(),
            0.0
        );
    }
}
