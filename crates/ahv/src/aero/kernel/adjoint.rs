//! The kernel's geometric derivatives in reverse form: one pass at a condition gives, for
//! every panel, the gradient of its contribution to F_x, F_z and M_y with respect to its own
//! geometry; the derivative along any number of parameters is then a dot product with their
//! panel tangents ([`BatchTangent`]), with no physics evaluated again.
//!
//! A panel of area A, unit normal n̂, centroid r and running length x (elevator panels
//! rotated by δe about the hinge h: n̂′ = R n̂, r′ = R(r − h) + h) in the flow direction v̂
//! carries (the same equations as [`super::integrate`])
//!
//! * pressure `f_p = −Cp(s) A n̂′` with `s = sin δ = −n̂′·v̂`;
//! * shear `f_τ = τ(s, x) A t̂`, `t = v̂ − n̂′(v̂·n̂′)`, `t̂ = t/|t|`, τ/q∞ the wall shear;
//! * moment `M_y = a_z f_x − a_x f_z` of `f = f_p + f_τ` about the reference m, `a = r′ − m`.
//!
//! Their partial derivatives, with `u = −v̂` (`ds = u·dn̂′`, zero where sin δ is clamped at
//! ±1) and `∂t/∂n̂′ = −(v̂·n̂′) I − n̂′v̂ᵀ`:
//!
//! * `∂f_p/∂A = −Cp n̂′`, `∂f_p/∂n̂′ = −A (Cp′ n̂′uᵀ + Cp I)`;
//! * `∂f_τ/∂A = τ t̂`, `∂f_τ/∂x = τ_x A t̂`,
//!   `∂f_τ/∂n̂′ = A t̂ τ_s uᵀ + τ A (I − t̂t̂ᵀ)(∂t/∂n̂′)/|t|`;
//! * `∂M_y/∂r′ = (−f_z, 0, f_x)`, `∂M_y/∂q = a_z ∂f_x/∂q − a_x ∂f_z/∂q` for the others;
//!
//! mapped back through R for elevator panels. Cp, Cp′ = dCp/ds, τ and its slopes τ_s, τ_x
//! come from the kernel's own laws in a two-direction tangent (s, x). The hinge and the
//! moment reference are global: `dM_y = −F_z,e dr′_x + F_x,e dr′_z` with `dr′ = (I − R) dh`
//! over the elevator panels' force F_e, and `dM_y = −dm_z F_x + dm_x F_z`.

use wide::f64x4;

use super::lane::{Lane, Tangent};
use super::{Batch, BatchTangent, MachTerms, N, Viscous, pressure_coefficient, splat};
use crate::aero::FlowCondition;
use crate::gas::Gas;

/// The inner physics' variables: sin δ (direction 0) and the running length (direction 1).
type Inner = Tangent<2, false>;

/// Rows of the gradient: the output (0 F_x, 1 F_z, 2 M_y) and the [`BatchTangent`] field
/// (0 area, 1–3 centroid, 4–6 normal, 7 running length) whose derivative it holds. The
/// forces do not depend on the centroid, nor M_y on its y; the running length enters with
/// skin friction only.
const ROWS: [(usize, usize); 17] = [
    (0, 0),
    (1, 0),
    (2, 0),
    (2, 1),
    (2, 3),
    (0, 4),
    (1, 4),
    (2, 4),
    (0, 5),
    (1, 5),
    (2, 5),
    (0, 6),
    (1, 6),
    (2, 6),
    (0, 7),
    (1, 7),
    (2, 7),
];

/// Rows that exist without skin friction (the first 14).
const INVISCID_ROWS: usize = 14;

/// Slots per block of the contraction: the gradient's rows of a block stay in cache while
/// every parameter's tangent streams past them once.
const BLOCK: usize = 512;

/// Per batch slot, the gradient of the panel's F_x, F_z, M_y (per unit dynamic pressure)
/// with respect to its undeflected geometry, and the forces the global points act through.
#[derive(Debug, Clone)]
pub(crate) struct Gradient {
    /// One vector per used row of [`ROWS`], in batch order.
    rows: Vec<Vec<f64>>,
    /// F_x, F_z of every panel.
    force: [f64; 2],
    /// F_x, F_z of the elevator panels.
    elevator_force: [f64; 2],
    /// The elevator rotation's (cos δe, sin δe).
    rotation: (f64, f64),
}

/// One direction of [`Gradient::along`]: the panels' change (`None`: none), the hinge
/// line's `(x, z)` and the moment reference's change.
pub(crate) type Direction<'a> = (Option<&'a BatchTangent>, (f64, f64), [f64; 3]);

impl Gradient {
    /// d(F_x, F_z, M_y) along each of `directions`.
    pub(crate) fn along(&self, directions: &[Direction]) -> Vec<[f64; 3]> {
        let rows = &ROWS[..self.rows.len()];
        let mut acc = vec![[splat(0.0); 3]; directions.len()];
        let slots = self.rows.first().map_or(0, Vec::len);
        for start in (0..slots).step_by(BLOCK) {
            let end = (start + BLOCK).min(slots);
            for ((t, _, _), acc) in directions.iter().zip(&mut acc) {
                let Some(t) = t else { continue };
                for (&(o, m), g) in rows.iter().zip(&self.rows) {
                    let (g, f) = (&g[start..end], &t.fields[m][start..end]);
                    let mut sum = acc[o];
                    for (g, f) in g.chunks_exact(4).zip(f.chunks_exact(4)) {
                        sum += lanes(g) * lanes(f);
                    }
                    acc[o] = sum;
                }
            }
        }
        let (ce, se) = self.rotation;
        directions
            .iter()
            .zip(acc)
            .map(|((_, (hx, hz), m), acc)| {
                let mut out = acc.map(|a| a.reduce_add());
                // The elevator panels' arms move with the hinge: dr′ = (I − R) dh.
                let (drx, drz) = (hx - (hx * ce + hz * se), hz - (hz * ce - hx * se));
                out[2] += -self.elevator_force[1] * drx + self.elevator_force[0] * drz;
                // Every arm moves against the moment reference: da = −dm.
                out[2] += -m[2] * self.force[0] + m[0] * self.force[1];
                out
            })
            .collect()
    }
}

/// Four slots of a batch field as lanes (the batch is padded to whole lanes).
#[inline(always)]
fn lanes(v: &[f64]) -> f64x4 {
    f64x4::new([v[0], v[1], v[2], v[3]])
}

/// The gradient at condition `c` (no panel velocities, no modes), the moment about `moment`,
/// elevators about `hinge`; `None` with a radiative-equilibrium wall (its wall temperature
/// is solved per lane in values only).
pub(crate) fn gradient(
    b: &Batch,
    gas: Gas,
    c: &FlowCondition<f64>,
    moment: [f64; 3],
    hinge: (f64, f64),
    viscous: Option<&Viscous>,
) -> Option<Gradient> {
    let t = MachTerms::<Inner>::new(gas, c.mach, [0.0; N]);
    let terms = viscous.map(|v| v.terms::<Inner>([0.0; N], [0.0; N], [0.0; N]));
    let (sa, ca) = c.alpha.sin_cos();
    let (sb, cb) = c.sideslip.sin_cos();
    let v = [ca * cb, sb, sa * cb];
    let (se, ce) = c.elevator.sin_cos();
    let used = if terms.is_some() {
        ROWS.len()
    } else {
        INVISCID_ROWS
    };
    let slots = b.area.len();
    let mut rows = vec![vec![0.0; slots]; used];
    let mut force = [splat(0.0); 2];
    let mut elevator_force = [splat(0.0); 2];
    for grp in &b.groups {
        let friction = terms.as_ref().filter(|_| grp.component.is_wetted());
        let wall = match friction {
            Some(f) => Some(f.fixed_wall(grp.component)?),
            None => None,
        };
        for i in grp.range.clone().step_by(4) {
            let load = |f: &Vec<f64>| lanes(&f[i..i + 4]);
            let area = load(&b.area);
            let (mut rx, mut rz) = (load(&b.c[0]), load(&b.c[2]));
            let (mut nx, ny, mut nz) = (load(&b.n[0]), load(&b.n[1]), load(&b.n[2]));
            if grp.elevator {
                let (x, z) = (rx - hinge.0, rz - hinge.1);
                rx = x * ce + z * se + hinge.0;
                rz = z * ce - x * se + hinge.1;
                (nx, nz) = (nx * ce + nz * se, nz * ce - nx * se);
            }
            let n = [nx, ny, nz];
            let raw = -(nx * v[0] + ny * v[1] + nz * v[2]);
            let s = raw.max(splat(-1.0)).min(splat(1.0));
            // ds/dn̂′ = u, zero where the clamp holds sin δ (as the kernel's max/min).
            let inside = raw.simd_ge(splat(-1.0)) & raw.simd_le(splat(1.0));
            let u = v.map(|c| inside.select(splat(-c), splat(0.0)));
            let si = Inner::seeded(s, |j| splat(if j == 0 { 1.0 } else { 0.0 }));
            let (cp, d) = pressure_coefficient(grp, si, friction.is_some(), &t, gas);
            let (cpv, cps) = (cp.v(), cp.d(0));
            // ∂f/∂A and ∂f/∂n̂′ (rows a = x, y, z of f; columns of n̂′), pressure first.
            let mut f = n.map(|n| -cpv * area * n);
            let mut df_da = n.map(|n| -cpv * n);
            let mut df_dn: [[f64x4; 3]; 3] = std::array::from_fn(|a| {
                std::array::from_fn(|k| {
                    let diag = if a == k { cpv } else { splat(0.0) };
                    -area * (cps * n[a] * u[k] + diag)
                })
            });
            let mut df_dx = [splat(0.0); 3];
            if let (Some(fr), Some(tw)) = (friction, wall) {
                let x = Inner::seeded(load(&b.running_length), |j| {
                    splat(if j == 1 { 1.0 } else { 0.0 })
                });
                let edge = fr.edge(d, cp);
                let tau = fr.friction(&edge, x, tw) * fr.q_ratio(&edge);
                let (tv, ts, tx) = (tau.v(), tau.d(0), tau.d(1));
                let vn = v[0] * nx + v[1] * ny + v[2] * nz;
                let tt = [v[0] - nx * vn, v[1] - ny * vn, v[2] - nz * vn];
                let norm = (tt[0] * tt[0] + tt[1] * tt[1] + tt[2] * tt[2]).sqrt();
                let live = norm.simd_ge(splat(1e-12));
                let inv = live.select(splat(1.0) / norm, splat(0.0));
                let that = tt.map(|c| c * inv);
                for a in 0..3 {
                    f[a] += tv * area * that[a];
                    df_da[a] += tv * that[a];
                    df_dx[a] = tx * area * that[a];
                }
                // ∂t/∂n̂′ = −(v̂·n̂′) I − n̂′ v̂ᵀ; ∂t̂/∂n̂′ = (I − t̂t̂ᵀ)(∂t/∂n̂′)/|t|.
                let dt: [[f64x4; 3]; 3] = std::array::from_fn(|a| {
                    std::array::from_fn(|k| {
                        let diag = if a == k { vn } else { splat(0.0) };
                        -diag - n[a] * v[k]
                    })
                });
                for a in 0..3 {
                    for k in 0..3 {
                        let mut dthat = dt[a][k];
                        for q in 0..3 {
                            dthat -= that[a] * that[q] * dt[q][k];
                        }
                        df_dn[a][k] += area * (that[a] * ts * u[k] + tv * dthat * inv);
                    }
                }
            }
            let (ax, az) = (rx - moment[0], rz - moment[2]);
            let my = |g: [f64x4; 3]| az * g[0] - ax * g[2];
            // ∂/∂(undeflected q) = ∂/∂q′ R: x ← x ce − z se, z ← x se + z ce.
            let unrotate = |x: f64x4, z: f64x4| {
                if grp.elevator {
                    (x * ce - z * se, x * se + z * ce)
                } else {
                    (x, z)
                }
            };
            let (drx, drz) = unrotate(-f[2], f[0]);
            let columns: [[f64x4; 3]; 3] = std::array::from_fn(|k| {
                let col = [df_dn[0][k], df_dn[1][k], df_dn[2][k]];
                [col[0], col[2], my(col)]
            });
            let mut by_normal = columns;
            for o in 0..3 {
                let (x, z) = unrotate(columns[0][o], columns[2][o]);
                by_normal[0][o] = x;
                by_normal[2][o] = z;
            }
            let values: [f64x4; 17] = [
                df_da[0],
                df_da[2],
                my(df_da),
                drx,
                drz,
                by_normal[0][0],
                by_normal[0][1],
                by_normal[0][2],
                by_normal[1][0],
                by_normal[1][1],
                by_normal[1][2],
                by_normal[2][0],
                by_normal[2][1],
                by_normal[2][2],
                df_dx[0],
                df_dx[2],
                my(df_dx),
            ];
            for (row, value) in rows.iter_mut().zip(values) {
                row[i..i + 4].copy_from_slice(&value.to_array());
            }
            force[0] += f[0];
            force[1] += f[2];
            if grp.elevator {
                elevator_force[0] += f[0];
                elevator_force[1] += f[2];
            }
        }
    }
    Some(Gradient {
        rows,
        force: force.map(|f| f.reduce_add()),
        elevator_force: elevator_force.map(|f| f.reduce_add()),
        rotation: (ce, se),
    })
}
