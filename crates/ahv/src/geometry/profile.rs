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

/// Relative trailing-edge offset (of the root chord) below which the edge is straight.
pub(crate) const STRAIGHT_TE: f64 = 1e-4;

/// Profile break points and outline functions of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Body length L.
    pub length: f64,
    /// Body width W.
    pub width: f64,
    /// Engine width W_E.
    pub engine_width: f64,
    /// Cowl (engine bottom) height Y_E.
    pub cowl_z: f64,
    /// Cowl lip station X_1E·L.
    pub x_lip: f64,
    /// End of the first wedge X_1F·L.
    pub x_ramp_end: f64,
    /// Nozzle exit station X_2E·L.
    pub x_exit: f64,
    /// Start of the outside afterbody X_N·L.
    pub x_afterbody: f64,
    /// Upper-surface height behind X_1F (H + Y_E).
    pub top_z: f64,
    /// Forebody ramp angle τ1 = D_1F (rad).
    pub ramp_angle: f64,
    /// Outside-afterbody angle D_ON (rad).
    pub afterbody_angle: f64,
    /// Wing root leading-edge station.
    pub wing_root_le: f64,
    /// Wing trailing-edge station at the root.
    pub wing_te: f64,
    /// Height of the wing plane.
    pub wing_z: f64,
    /// Root chord, tip chord, span, tan(sweep), thickness ratio.
    pub wing_root_chord: f64,
    /// Tip chord.
    pub wing_tip_chord: f64,
    /// Span of one wing.
    pub wing_span: f64,
    /// tan of the leading-edge sweep.
    pub wing_tan_sweep: f64,
    /// Trailing-edge slope dx/ds (≤ 0: straight or swept forward outboard).
    pub wing_te_slope: f64,
    /// Thickness-to-chord ratio.
    pub wing_thickness: f64,
}

impl Profile {
    /// The profile of `d`, checking that the outline closes: positive nacelle depth at the
    /// lip and the exit, a base of positive height, and a wing root inside the body side.
    ///
    /// # Errors
    /// [`Error::InvalidVehicle`](crate::Error::InvalidVehicle) naming the parameter that
    /// makes the outline inconsistent.
    pub fn new(d: &Description) -> Result<Profile> {
        let b = &d.body;
        let w = &d.wing;
        let l = b.l;
        // A straight trailing edge is not required, but the tip must not end behind it…
        let tip_le = w.x_te * l - w.l_wr + w.l_ws * w.t_s.to_radians().tan();
        require(
            "wing.T_S",
            w.t_s,
            tip_le + w.l_wt <= w.x_te * l + STRAIGHT_TE * w.l_wr,
            "tip trailing edge not behind the root trailing edge (swept-back trailing edges are not modelled)",
        )?;
        let mut p = Profile {
            length: l,
            width: b.w,
            engine_width: b.w_e,
            cowl_z: b.y_e,
            x_lip: b.x_1e * l,
            x_ramp_end: b.x_1f * l,
            x_exit: b.x_2e * l,
            x_afterbody: b.x_n * l,
            top_z: b.h + b.y_e,
            ramp_angle: b.d_1f.to_radians(),
            afterbody_angle: b.d_on.to_radians(),
            wing_root_le: w.x_te * l - w.l_wr,
            wing_te: w.x_te * l,
            wing_z: 0.0,
            wing_root_chord: w.l_wr,
            wing_tip_chord: w.l_wt,
            wing_span: w.l_ws,
            wing_tan_sweep: w.t_s.to_radians().tan(),
            wing_te_slope: 0.0,
            wing_thickness: w.c_w,
        };
        // Table 1 rounds its numbers: a trailing edge within 1e-4 of the root chord of
        // straight is straight (the default's is 1e-5 m off).
        let k = p.wing_tan_sweep - (w.l_wr - w.l_wt) / w.l_ws;
        p.wing_te_slope = if (k * w.l_ws).abs() <= STRAIGHT_TE * w.l_wr {
            0.0
        } else {
            k
        };
        require(
            "body.Y_E",
            b.y_e,
            p.bottom_z(p.x_lip) > p.cowl_z,
            "below the forebody at the cowl lip (positive inlet height)",
        )?;
        require(
            "body.Y_E",
            b.y_e,
            p.bottom_z(p.x_exit) > p.cowl_z,
            "below the body at the nozzle exit (positive exit height)",
        )?;
        let base = p.top_z - p.bottom_z(l);
        require(
            "body.D_ON",
            b.d_on,
            base > 1e-6 * l,
            "small enough that the afterbody stays below the upper surface (positive base height)",
        )?;
        let bottom_at_te = p.bottom_z(p.wing_te);
        let top_at_te = p.upper_z(p.wing_te);
        p.wing_z = bottom_at_te + w.z_fraction * (top_at_te - bottom_at_te);
        // The root section must lie inside the side wall at every profile break point and
        // at its own thickest station (all outlines are piecewise linear in between).
        let mut checks = vec![p.wing_root_le, p.wing_root_le + 0.5 * w.l_wr, p.wing_te];
        checks.extend(
            p.break_points()
                .into_iter()
                .filter(|&x| x > p.wing_root_le && x < p.wing_te),
        );
        for x in checks {
            let half = 0.5 * p.wing_thickness_at(x, 0.0);
            require(
                "wing.z_fraction",
                w.z_fraction,
                p.wing_z + half < p.upper_z(x) && p.wing_z - half > p.bottom_z(x),
                "such that the wing root section lies inside the body side wall",
            )?;
        }
        Ok(p)
    }

    /// Upper-surface height at station x.
    pub fn upper_z(&self, x: f64) -> f64 {
        if x < self.x_ramp_end {
            self.top_z * x / self.x_ramp_end
        } else {
            self.top_z
        }
    }

    /// Lower body-surface height at station x (outboard of the engine everywhere, and under
    /// the engine strip ahead of the lip and behind the exit).
    pub fn bottom_z(&self, x: f64) -> f64 {
        let ramp_bottom = -self.x_ramp_end * self.ramp_angle.tan();
        if x < self.x_ramp_end {
            -x * self.ramp_angle.tan()
        } else if x < self.x_afterbody {
            ramp_bottom
        } else {
            ramp_bottom + (x - self.x_afterbody) * self.afterbody_angle.tan()
        }
    }

    /// Inlet height at the cowl lip, forebody to cowl.
    pub fn inlet_height(&self) -> f64 {
        self.bottom_z(self.x_lip) - self.cowl_z
    }

    /// Height of the nozzle exit face, cowl to body.
    pub fn exit_height(&self) -> f64 {
        self.bottom_z(self.x_exit) - self.cowl_z
    }

    /// Every station where an outline has a kink, appears or ends, sorted, with 0 and L.
    pub fn break_points(&self) -> Vec<f64> {
        let tip_le = self.wing_root_le + self.wing_span * self.wing_tan_sweep;
        let mut xs = vec![
            0.0,
            self.x_lip,
            self.x_ramp_end,
            self.x_exit,
            self.x_afterbody,
            self.wing_root_le,
            self.wing_root_le + 0.5 * self.wing_root_chord,
            tip_le,
            tip_le + 0.5 * self.wing_tip_chord,
            self.wing_te + self.wing_span * self.wing_te_slope,
            self.wing_te,
            self.length,
        ];
        xs.retain(|&x| (0.0..=self.length).contains(&x));
        xs.sort_by(f64::total_cmp);
        xs.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * self.length);
        xs
    }

    /// Local chord and leading-edge station at span s (from the body side).
    pub fn wing_chord_and_le(&self, s: f64) -> (f64, f64) {
        let le = self.wing_root_le + s * self.wing_tan_sweep;
        (self.wing_te + s * self.wing_te_slope - le, le)
    }

    /// Full thickness of the diamond section at station x and span s (0 off the wing and,
    /// exactly, on its leading and trailing edges).
    pub fn wing_thickness_at(&self, x: f64, s: f64) -> f64 {
        let (c, le) = self.wing_chord_and_le(s);
        let xi = (x - le) / c;
        if !(1e-12..=1.0 - 1e-12).contains(&xi) {
            return 0.0;
        }
        2.0 * self.wing_thickness * c * xi.min(1.0 - xi)
    }

    /// Span covered by the wing at station x: bounded by the leading and trailing edges.
    pub fn wing_extent(&self, x: f64) -> f64 {
        if x < self.wing_root_le || x > self.wing_te {
            return 0.0;
        }
        let by_le = if self.wing_tan_sweep > 0.0 {
            (x - self.wing_root_le) / self.wing_tan_sweep
        } else {
            self.wing_span
        };
        // Trailing edge x_te + s·k with k ≤ 0 (validated): outboard it moves forward.
        let k = self.wing_te_slope;
        let by_te = if k < 0.0 {
            (x - self.wing_te) / k
        } else {
            self.wing_span
        };
        by_le.min(by_te).clamp(0.0, self.wing_span)
    }
}
