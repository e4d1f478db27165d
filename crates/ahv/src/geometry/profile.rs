//! The side profile of the body and engine and the wing placement, from the Table 1
//! parameters (reading documented in `docs/vehicle.md`).
//!
//! Construction frame: x aft from the nose, z up, nose at the origin (the body axes of
//! `docs/conventions.md`). All outlines are piecewise linear, so a loft whose stations
//! include the break points reproduces them exactly.
//!
//! * Upper surface: a straight rise from the nose to `z_top = H + Y_E` at `X_1F·L`, flat
//!   after it (the engine bottom is `Y_E`, so the body is `H` deep from cowl to top).
//! * Lower surface: the first forebody wedge at `D_1F` down to `X_1F·L`, flat to `X_N·L`,
//!   then the outside afterbody rising at `D_ON` to the base at `L`.
//! * Engine: a nacelle of width `W_E` whose bottom (the cowl) lies at `Y_E` from `X_1E·L`
//!   (cowl lip, inlet face) to `X_2E·L` (nozzle exit face).
//! * Wing: diamond section, root on the body side at height `z_w`, trailing edge at
//!   `x_te·L`, leading edge swept by `T_S`.

use crate::description::{Description, require};
use crate::error::Result;
use crate::parameters::{Seed, Values};
use crate::scalar::Scalar;

/// Break points nearer than this fraction of L are one station.
pub(crate) const BREAK_POINT_MERGE: f64 = 1e-9;

/// Relative trailing-edge offset (of the root chord) below which the edge is straight.
pub(crate) const STRAIGHT_TE: f64 = 1e-4;

/// Degrees to radians, as `f64::to_radians` (the same product, so the plain profile is
/// bit-identical to one built in `f64` alone).
fn radians<T: Scalar>(degrees: T) -> T {
    degrees * (std::f64::consts::PI / 180.0)
}

/// Profile break points and outline functions of one vehicle, in `T`: plain lengths, or
/// dual numbers carrying their derivatives with respect to the seeded parameters
/// ([`Profile::seeded`]). Every decision (which side of a break point, whether the trailing
/// edge is straight) is taken on the values.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile<T = f64> {
    /// Body length L.
    pub length: T,
    /// Body width W.
    pub width: T,
    /// Engine width W_E.
    pub engine_width: T,
    /// Cowl (engine bottom) height Y_E.
    pub cowl_z: T,
    /// Cowl lip station X_1E·L.
    pub x_lip: T,
    /// End of the first wedge X_1F·L.
    pub x_ramp_end: T,
    /// Nozzle exit station X_2E·L.
    pub x_exit: T,
    /// Start of the outside afterbody X_N·L.
    pub x_afterbody: T,
    /// Upper-surface height behind X_1F (H + Y_E).
    pub top_z: T,
    /// Forebody ramp angle τ1 = D_1F (rad).
    pub ramp_angle: T,
    /// Outside-afterbody angle D_ON (rad).
    pub afterbody_angle: T,
    /// Wing root leading-edge station.
    pub wing_root_le: T,
    /// Wing trailing-edge station at the root.
    pub wing_te: T,
    /// Height of the wing plane.
    pub wing_z: T,
    /// Root chord, tip chord, span, tan(sweep), thickness ratio.
    pub wing_root_chord: T,
    /// Tip chord.
    pub wing_tip_chord: T,
    /// Span of one wing.
    pub wing_span: T,
    /// tan of the leading-edge sweep.
    pub wing_tan_sweep: T,
    /// Trailing-edge slope dx/ds (≤ 0: straight or swept forward outboard).
    pub wing_te_slope: T,
    /// Thickness-to-chord ratio.
    pub wing_thickness: T,
}

impl Profile {
    /// The profile of `d`, checking that the outline closes: positive nacelle depth at the
    /// lip and the exit, a base of positive height, and a wing root inside the body side.
    ///
    /// # Errors
    /// [`Error::InvalidVehicle`](crate::Error::InvalidVehicle) naming the parameter that
    /// makes the outline inconsistent.
    pub fn new(d: &Description) -> Result<Profile> {
        Profile::seeded(d, &Values)
    }
}

impl<T: Scalar> Profile<T> {
    /// [`Profile::new`] with the parameters read through `seed`, so that every length
    /// carries its derivatives with respect to the seeded ones.
    ///
    /// # Errors
    /// As [`Profile::new`].
    pub fn seeded(d: &Description, seed: &impl Seed<T>) -> Result<Profile<T>> {
        let b = &d.body;
        let w = &d.wing;
        let v = |key: &'static str, x: f64| seed.value(key, x);
        let l = v("body.L", b.l);
        let (x_te, l_wr, l_wt, l_ws) = (
            v("wing.x_te", w.x_te),
            v("wing.L_WR", w.l_wr),
            v("wing.L_WT", w.l_wt),
            v("wing.L_WS", w.l_ws),
        );
        let tan_sweep = radians(v("wing.T_S", w.t_s)).tan();
        // A straight trailing edge is not required, but the tip must not end behind it…
        let tip_le = x_te * l - l_wr + l_ws * tan_sweep;
        require(
            "wing.T_S",
            w.t_s,
            (tip_le + l_wt).re() <= (x_te * l + l_wr * STRAIGHT_TE).re(),
            "tip trailing edge not behind the root trailing edge (swept-back trailing edges are not modelled)",
        )?;
        let y_e = v("body.Y_E", b.y_e);
        let zero = T::cst(0.0);
        let mut p = Profile {
            length: l,
            width: v("body.W", b.w),
            engine_width: v("body.W_E", b.w_e),
            cowl_z: y_e,
            x_lip: v("body.X_1E", b.x_1e) * l,
            x_ramp_end: v("body.X_1F", b.x_1f) * l,
            x_exit: v("body.X_2E", b.x_2e) * l,
            x_afterbody: v("body.X_N", b.x_n) * l,
            top_z: v("body.H", b.h) + y_e,
            ramp_angle: radians(v("body.D_1F", b.d_1f)),
            afterbody_angle: radians(v("body.D_ON", b.d_on)),
            wing_root_le: x_te * l - l_wr,
            wing_te: x_te * l,
            wing_z: zero,
            wing_root_chord: l_wr,
            wing_tip_chord: l_wt,
            wing_span: l_ws,
            wing_tan_sweep: tan_sweep,
            wing_te_slope: zero,
            wing_thickness: v("wing.C_W", w.c_w),
        };
        // Where the wing starts or ends decides which stations carry it (doubled loops
        // there): a root leading or trailing edge that merges with another break point
        // (within 1e-9 L, `break_points`) must stand exactly on it, or the merged station
        // carries a wing a hair short of its end — a paper-thin fin out to the next
        // station. Only the value moves; the derivative stays the edge's own, so a
        // coincidence that parts under a change of the parameters is still seen as one.
        let snap_tol = BREAK_POINT_MERGE * l.re();
        let stations = [zero, p.x_lip, p.x_ramp_end, p.x_exit, p.x_afterbody, l];
        for edge in [&mut p.wing_root_le, &mut p.wing_te] {
            if let Some(s) = stations
                .iter()
                .find(|s| (s.re() - edge.re()).abs() <= snap_tol)
            {
                *edge += s.re() - edge.re();
            }
        }
        // Table 1 rounds its numbers: a trailing edge within 1e-4 of the root chord of
        // straight is straight (the default's is 1e-5 m off). Straight stays straight under
        // a small change of the parameters: its derivative is zero too.
        let k = p.wing_tan_sweep - (l_wr - l_wt) / l_ws;
        p.wing_te_slope = if (k * l_ws).re().abs() <= STRAIGHT_TE * w.l_wr {
            zero
        } else {
            k
        };
        require(
            "body.Y_E",
            b.y_e,
            p.bottom_z(p.x_lip).re() > p.cowl_z.re(),
            "below the forebody at the cowl lip (positive inlet height)",
        )?;
        require(
            "body.Y_E",
            b.y_e,
            p.bottom_z(p.x_exit).re() > p.cowl_z.re(),
            "below the body at the nozzle exit (positive exit height)",
        )?;
        let base = p.top_z - p.bottom_z(l);
        require(
            "body.D_ON",
            b.d_on,
            base.re() > 1e-6 * b.l,
            "small enough that the afterbody stays below the upper surface (positive base height)",
        )?;
        let bottom_at_te = p.bottom_z(p.wing_te);
        let top_at_te = p.upper_z(p.wing_te);
        p.wing_z = bottom_at_te + (top_at_te - bottom_at_te) * v("wing.z_fraction", w.z_fraction);
        // The root section must lie inside the side wall at every profile break point and
        // at its own thickest station (all outlines are piecewise linear in between).
        let mut checks = vec![p.wing_root_le, p.wing_root_le + l_wr * 0.5, p.wing_te];
        checks.extend(
            p.break_points()
                .into_iter()
                .filter(|&x| x.re() > p.wing_root_le.re() && x.re() < p.wing_te.re()),
        );
        for x in checks {
            let half = p.wing_thickness_at(x, zero) * 0.5;
            require(
                "wing.z_fraction",
                w.z_fraction,
                (p.wing_z + half).re() < p.upper_z(x).re()
                    && (p.wing_z - half).re() > p.bottom_z(x).re(),
                "such that the wing root section lies inside the body side wall",
            )?;
        }
        Ok(p)
    }

    /// Upper-surface height at station x.
    pub fn upper_z(&self, x: T) -> T {
        if x.re() < self.x_ramp_end.re() {
            self.top_z * x / self.x_ramp_end
        } else {
            self.top_z
        }
    }

    /// Lower body-surface height at station x (outboard of the engine everywhere, and under
    /// the engine strip ahead of the lip and behind the exit).
    pub fn bottom_z(&self, x: T) -> T {
        let ramp_bottom = -self.x_ramp_end * self.ramp_angle.tan();
        if x.re() < self.x_ramp_end.re() {
            -x * self.ramp_angle.tan()
        } else if x.re() < self.x_afterbody.re() {
            ramp_bottom
        } else {
            ramp_bottom + (x - self.x_afterbody) * self.afterbody_angle.tan()
        }
    }

    /// Inlet height at the cowl lip, forebody to cowl.
    pub fn inlet_height(&self) -> T {
        self.bottom_z(self.x_lip) - self.cowl_z
    }

    /// Height of the nozzle exit face, cowl to body.
    pub fn exit_height(&self) -> T {
        self.bottom_z(self.x_exit) - self.cowl_z
    }

    /// Every station where an outline has a kink, appears or ends, sorted, with 0 and L.
    /// The tip section's ridge is at half its own chord — not half of `L_WT`, which a
    /// trailing edge made straight differs from — so that the station on the ridge stays on
    /// it when the parameters change (the diamond's thickness has a kink there).
    pub fn break_points(&self) -> Vec<T> {
        let mut xs = self.break_point_candidates().to_vec();
        let l = self.length.re();
        xs.retain(|x| (0.0..=l).contains(&x.re()));
        xs.sort_by(|a, b| a.re().total_cmp(&b.re()));
        xs.dedup_by(|a, b| (a.re() - b.re()).abs() <= BREAK_POINT_MERGE * l);
        xs
    }

    /// The stations [`Profile::break_points`] is made of, before those outside [0, L] are
    /// dropped and those that coincide merged (in a fixed order).
    pub(crate) fn break_point_candidates(&self) -> [T; 12] {
        let (tip_chord, tip_le) = self.wing_chord_and_le(self.wing_span);
        [
            T::cst(0.0),
            self.x_lip,
            self.x_ramp_end,
            self.x_exit,
            self.x_afterbody,
            self.wing_root_le,
            self.wing_root_le + self.wing_root_chord * 0.5,
            tip_le,
            tip_le + tip_chord * 0.5,
            self.wing_te + self.wing_span * self.wing_te_slope,
            self.wing_te,
            self.length,
        ]
    }

    /// Local chord and leading-edge station at span s (from the body side).
    pub fn wing_chord_and_le(&self, s: T) -> (T, T) {
        let le = self.wing_root_le + s * self.wing_tan_sweep;
        (self.wing_te + s * self.wing_te_slope - le, le)
    }

    /// Full thickness of the diamond section at station x and span s (0 off the wing and,
    /// exactly, on its leading and trailing edges).
    pub fn wing_thickness_at(&self, x: T, s: T) -> T {
        let (c, le) = self.wing_chord_and_le(s);
        let xi = (x - le) / c;
        if !(1e-12..=1.0 - 1e-12).contains(&xi.re()) {
            return T::cst(0.0);
        }
        let near = if xi.re() <= 0.5 { xi } else { -xi + 1.0 };
        self.wing_thickness * 2.0 * c * near
    }

    /// Span covered by the wing at station x: bounded by the leading and trailing edges.
    pub fn wing_extent(&self, x: T) -> T {
        if x.re() < self.wing_root_le.re() || x.re() > self.wing_te.re() {
            return T::cst(0.0);
        }
        let by_le = if self.wing_tan_sweep.re() > 0.0 {
            (x - self.wing_root_le) / self.wing_tan_sweep
        } else {
            self.wing_span
        };
        // Trailing edge x_te + s·k with k ≤ 0 (validated): outboard it moves forward.
        let k = self.wing_te_slope;
        let by_te = if k.re() < 0.0 {
            (x - self.wing_te) / k
        } else {
            self.wing_span
        };
        let e = if by_le.re() <= by_te.re() {
            by_le
        } else {
            by_te
        };
        if e.re() < 0.0 {
            T::cst(0.0)
        } else if e.re() > self.wing_span.re() {
            self.wing_span
        } else {
            e
        }
    }
}
