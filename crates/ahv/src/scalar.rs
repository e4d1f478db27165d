//! The number type the physics is written over.
//!
//! Every model function is generic over [`Scalar`], so the same code yields plain `f64`
//! values and, with a dual number from `num-dual`, exact derivatives for trim and
//! linearization. Branch decisions (windward or leeward, which shock root, which layer of
//! the atmosphere) are taken on the real part (`re()` of `num_dual::DualNum`), so they never depend on the
//! derivative parts.

use num_dual::DualNum;

/// A real number, or a dual number over `f64` that carries derivatives along.
///
/// Implemented for every `num_dual::DualNum<Primitive = f64>` that is `Copy`: `f64`,
/// `Dual64`, `DualSVec64<N>`, `Dual2_64`, …
pub trait Scalar: DualNum<Primitive = f64> + Copy {
    /// The constant `x` as this scalar, with zero derivative parts.
    #[inline]
    fn cst(x: f64) -> Self {
        Self::from(x)
    }
}

impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// The C¹ smoothstep `3s² − 2s³` on [0, 1], 0 below and 1 above: how every switch between
/// two formulas is blended so that coefficients stay differentiable.
#[inline]
pub fn smoothstep<T: Scalar>(s: T) -> T {
    if s.re() <= 0.0 {
        T::cst(0.0)
    } else if s.re() >= 1.0 {
        T::cst(1.0)
    } else {
        s * s * (T::cst(3.0) - s * 2.0)
    }
}

/// The C² smootherstep `6s⁵ − 15s⁴ + 10s³` on [0, 1], 0 below and 1 above (zero slope and
/// curvature at both ends): for joins that should leave no curvature jump either.
#[inline]
pub fn smootherstep<T: Scalar>(s: T) -> T {
    if s.re() <= 0.0 {
        T::cst(0.0)
    } else if s.re() >= 1.0 {
        T::cst(1.0)
    } else {
        s * s * s * (s * (s * 6.0 - 15.0) + 10.0)
    }
}

/// A C¹ minimum of `a` and `b`: exactly `min(a, b)` where they differ by more than `eps`,
/// joined by a parabola in between (value within `eps/4` below the true minimum, slope
/// continuous). `eps` is a scalar too, so that a band that depends on the inputs (e.g. a
/// fraction of the vacuum pressure) carries its derivative. Used for the limiters of the pressure laws, which a hard `min` would leave
/// with a corner.
#[inline]
pub fn smooth_min<T: Scalar>(a: T, b: T, eps: T) -> T {
    let h = a - b;
    if h.re() <= -eps.re() {
        a
    } else if h.re() >= eps.re() {
        b
    } else {
        let u = h + eps;
        b + h - u * u / (eps * 4.0)
    }
}

/// A C¹ maximum of `a` and `b`, the mirror of [`smooth_min`] (within `eps/4` above).
#[inline]
pub fn smooth_max<T: Scalar>(a: T, b: T, eps: T) -> T {
    -smooth_min(-a, -b, eps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    fn square<T: Scalar>(x: T) -> T {
        x * x + T::cst(1.0)
    }

    #[test]
    fn the_same_code_gives_values_and_derivatives() {
        assert_eq!(square(3.0), 10.0);
        let d = square(Dual64::from(3.0).derivative());
        assert_eq!(d.re, 10.0);
        assert_eq!(d.eps, 6.0);
    }

    #[test]
    fn smooth_limits_are_c1_and_exact_outside_their_band() {
        let eps: f64 = 0.1;
        assert_eq!(smooth_min(1.0, 2.0, eps), 1.0);
        assert_eq!(smooth_min(2.0, 1.0, eps), 1.0);
        assert_eq!(smooth_max(1.0, 2.0, eps), 2.0);
        assert!((smooth_min(1.0, 1.0, eps) - (1.0 - eps / 4.0)).abs() < 1e-15);
        // Value and slope continuous at both ends of the band.
        for edge in [-eps, eps] {
            let at = |x: f64| {
                smooth_min(
                    Dual64::from(1.0 + x).derivative(),
                    Dual64::from(1.0),
                    Dual64::from(eps),
                )
            };
            let (lo, hi) = (at(edge - 1e-9), at(edge + 1e-9));
            assert!((lo.re - hi.re).abs() < 1e-8 && (lo.eps - hi.eps).abs() < 1e-7);
        }
    }
}
