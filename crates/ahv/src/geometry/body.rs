//! The body, engine nacelle and wings as one lofted shell (see `loft`), stations along x.

use super::loft::{Loft, Ring, Shell};
use super::mesh::Component;
use super::profile::Profile;
use crate::description::MeshResolution;
use crate::error::{Error, Result};
use crate::scalar::Scalar;

/// Which outline a loop segment traces; with the station pair it decides the component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Segment {
    BottomCentre,
    EngineSide,
    Belly,
    Side,
    Wing,
    Top,
}

/// One loop station: where, and whether the engine and the wing are present.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Station {
    x: f64,
    engine: bool,
    wing: bool,
}

/// Stations covering [0, L] about `target` apart, every profile break point included, and
/// doubled where the engine or the wing starts or stops: which stations there are and what
/// each holds is decided on the plain profile `p0`; their positions are taken from `p`, the
/// same profile in `T`.
///
/// # Errors
/// [`Error::NotDifferentiable`] if `p`'s break points do not match `p0`'s (two of them
/// coincide at this design, so the mesh changes its stations under a change of the
/// parameters).
fn stations<T: Scalar>(p0: &Profile, p: &Profile<T>, target: usize) -> Result<Vec<(Station, T)>> {
    let (bps0, bps) = (p0.break_points(), p.break_points());
    if bps0.len() != bps.len() {
        return Err(Error::NotDifferentiable {
            quantity: "mesh stations",
            reason: "two profile break points coincide at this design".into(),
        });
    }
    let mut xs = Vec::new();
    for (w0, w) in bps0.windows(2).zip(bps.windows(2)) {
        let n = (((w0[1] - w0[0]) / p0.length * target as f64).round() as usize).max(1);
        xs.extend((0..n).map(|i| {
            (
                w0[0] + (w0[1] - w0[0]) * i as f64 / n as f64,
                w[0] + (w[1] - w[0]) * i as f64 / n as f64,
            )
        }));
    }
    xs.push((p0.length, p.length));
    let mut out = Vec::with_capacity(xs.len() + 4);
    for (x, xt) in xs {
        let left = Station {
            x,
            engine: p0.x_lip < x && x <= p0.x_exit,
            wing: p0.wing_root_le < x && x <= p0.wing_te,
        };
        let right = Station {
            x,
            engine: p0.x_lip <= x && x < p0.x_exit,
            wing: p0.wing_root_le <= x && x < p0.wing_te,
        };
        if x > 0.0 {
            out.push((left, xt));
        }
        if right != left || x == 0.0 {
            out.push((right, xt));
        }
    }
    Ok(out)
}

/// The closed cross-section loop at one station `s`, at `x` (its position in `T`), and the
/// segment kind of each of its edges (edge k joins point k to k+1).
fn section<T: Scalar>(
    p: &Profile<T>,
    m: &MeshResolution,
    s: Station,
    x: T,
) -> (Vec<[T; 3]>, Vec<Segment>) {
    let zero = T::cst(0.0);
    let (half_w, half_e) = (p.width * 0.5, p.engine_width * 0.5);
    let z_bot = p.bottom_z(x);
    let z_top = p.upper_z(x);
    let z_centre = if s.engine { p.cowl_z } else { z_bot };
    let extent = if s.wing { p.wing_extent(x) } else { zero };
    // Where the wing root meets the side wall; kept on the wall where there is no wing.
    let z_w = clamp(p.wing_z, z_bot, z_top);
    let nb = m.body_span_points;
    let nw = m.wing_span_points;
    // One list of spanwise knots for the top and the bottom, so that they meet exactly at
    // the sharp nose: 0 … W_E/2 … W/2.
    let knots: Vec<T> = (0..nb)
        .map(|j| half_e * j as f64 / nb as f64)
        .chain((0..nb).map(|j| half_e + (half_w - half_e) * j as f64 / nb as f64))
        .chain([half_w])
        .collect();

    let mut pts: Vec<[T; 2]> = Vec::new();
    let mut kinds: Vec<Segment> = Vec::new();
    let mut push = |pt: [T; 2], kind: Segment| {
        pts.push(pt);
        kinds.push(kind);
    };
    // Right half (+y), from the bottom centre round to the top centre; the kind stored
    // with a point is that of the edge leaving it.
    for &y in &knots[..nb] {
        push([y, z_centre], Segment::BottomCentre);
    }
    push([half_e, z_centre], Segment::EngineSide);
    for &y in &knots[nb..2 * nb] {
        push([y, z_bot], Segment::Belly);
    }
    let thickness = |span: T| {
        if s.wing {
            p.wing_thickness_at(x, span)
        } else {
            zero
        }
    };
    push([half_w, z_bot], Segment::Side);
    for k in 0..=nw {
        let span = extent * k as f64 / nw as f64;
        push([half_w + span, z_w - thickness(span) * 0.5], Segment::Wing);
    }
    for k in (0..=nw).rev() {
        let span = extent * k as f64 / nw as f64;
        let kind = if k == 0 { Segment::Side } else { Segment::Wing };
        push([half_w + span, z_w + thickness(span) * 0.5], kind);
    }
    for &y in knots.iter().rev() {
        push([y, z_top], Segment::Top);
    }
    // Left half: the right half mirrored, walked back from the top centre to the bottom
    // centre (both on the plane of symmetry, so not repeated). The edge leaving mirrored
    // point i is the mirror of the edge that enters point i.
    let right = pts.len();
    for i in (1..right - 1).rev() {
        let [y, z] = pts[i];
        pts.push([-y, z]);
        kinds.push(kinds[i - 1]);
    }
    let loop3 = pts.iter().map(|&[y, z]| [x, y, z]).collect();
    (loop3, kinds)
}

/// `f64::clamp` on the values.
fn clamp<T: Scalar>(v: T, lo: T, hi: T) -> T {
    if v.re() < lo.re() {
        lo
    } else if v.re() > hi.re() {
        hi
    } else {
        v
    }
}

/// The body shell (body, nacelle, wings, base).
pub(crate) fn build(p: &Profile, m: &MeshResolution) -> Shell<f64> {
    let st = stations(p, p, m.stations).expect("a profile matches itself");
    loft(p, p, &st, |s, x| {
        let (points, kinds) = section(p, m, s, x);
        (Ring::plain(points), kinds)
    })
}

/// The body shell in `T`: the topology of the plain profile `p0`, the positions of `p`
/// (the same profile in `T`).
///
/// # Errors
/// As [`stations`].
pub(crate) fn build_seeded<T: Scalar>(
    p0: &Profile,
    p: &Profile<T>,
    m: &MeshResolution,
) -> Result<Shell<T>> {
    let st = stations(p0, p, m.stations)?;
    Ok(loft(p0, p, &st, |s, x| {
        let (keys, kinds) = section(p0, m, s, s.x);
        let (values, _) = section(p, m, s, x);
        (Ring { keys, values }, kinds)
    }))
}

fn loft<T: Scalar>(
    p0: &Profile,
    p: &Profile<T>,
    st: &[(Station, T)],
    ring: impl Fn(Station, T) -> (Ring<T>, Vec<Segment>),
) -> Shell<T> {
    let mut loft = Loft::new();
    let half_w = p.width * 0.5;
    let zero = T::cst(0.0);
    let mut prev = ring(st[0].0, st[0].1);
    for pair in st.windows(2) {
        let (a, b) = (pair[0].0, pair[1].0);
        let next = ring(b, pair[1].1);
        let kinds = &next.1;
        let same_x = a.x == b.x;
        loft.strip(&prev.0, &next.0, |k, c| {
            let x = c[0];
            // Which component is decided on the plain profile; the running length is in T.
            let xv = x.re();
            match kinds[k] {
                Segment::Top => (Component::UpperSurface, x),
                Segment::Side => (Component::Side, x),
                Segment::Wing => {
                    let span = c[1].abs() - half_w;
                    let span = if span.re() > 0.0 { span } else { zero };
                    let (_, le) = p.wing_chord_and_le(span);
                    (Component::Wing, x - le)
                }
                Segment::Belly if xv < p0.x_exit => (Component::Forebody, x),
                Segment::Belly => (Component::Afterbody, x),
                Segment::EngineSide => (Component::Nacelle, x - p.x_lip),
                Segment::BottomCentre if same_x && a.x == p0.x_lip => {
                    (Component::EngineInlet, zero)
                }
                Segment::BottomCentre if same_x => (Component::EngineExit, zero),
                Segment::BottomCentre if a.engine && b.engine => (Component::Nacelle, x - p.x_lip),
                Segment::BottomCentre if xv < p0.x_lip => (Component::Forebody, x),
                Segment::BottomCentre => (Component::Nozzle, x - p.x_exit),
            }
        });
        prev = next;
    }
    loft.cap(&prev.0, [1.0, 0.0, 0.0], Component::Base);
    loft.finish()
}
