//! Lofting closed cross-section loops into a welded, closed triangle surface.
//!
//! Every loop of a loft has the same number of points, and point k of one loop is joined to
//! point k of the next. Where a feature is absent (no engine ahead of the lip, no wing ahead
//! of its root) its points collapse onto one another; after welding, the quads between
//! collapsed points have repeated vertices or zero area and are dropped, which keeps every
//! remaining edge shared by exactly two triangles. A feature that starts or stops at one
//! station (the inlet face, the nozzle exit face, a straight trailing edge) is made by two
//! loops at the same station, one without and one with it.
//!
//! A loft is built in `T`: the points' values may be dual numbers carrying their derivatives
//! with respect to the vehicle's parameters. Welding and the dropping of degenerate
//! triangles act on each point's plain-`f64` key (the same point built in `f64`), so the
//! topology is exactly that of the plain mesh whatever `T` is.

use super::mesh::{Component, Welder, cross, dot, sub};
use crate::scalar::Scalar;

/// A closed loop of points: each point's `f64` key (welding, degeneracy) and its value.
#[derive(Debug, Clone)]
pub(crate) struct Ring<T> {
    pub(crate) keys: Vec<[f64; 3]>,
    pub(crate) values: Vec<[T; 3]>,
}

impl Ring<f64> {
    /// A plain loop: its values are its keys.
    pub(crate) fn plain(points: Vec<[f64; 3]>) -> Ring<f64> {
        Ring {
            values: points.clone(),
            keys: points,
        }
    }
}

/// A lofted closed shell: vertices (values in `T`), triangles with their component and
/// running length.
#[derive(Debug, Clone)]
pub(crate) struct Shell<T> {
    pub(crate) vertices: Vec<[T; 3]>,
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) component: Vec<Component>,
    pub(crate) running: Vec<T>,
}

impl<T: Copy> Shell<T> {
    /// Appends `other` (a separate shell), renumbering its vertices.
    pub(crate) fn append(&mut self, other: Shell<T>) {
        let offset = self.vertices.len() as u32;
        self.vertices.extend(other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
        self.component.extend(other.component);
        self.running.extend(other.running);
    }
}

/// Builds one closed shell from loops; `tag(segment, centroid)` names the component and
/// running length of each triangle.
pub(crate) struct Loft<T> {
    welder: Welder,
    values: Vec<[T; 3]>,
    triangles: Vec<([u32; 3], Component, T)>,
}

impl<T: Scalar> Loft<T> {
    pub(crate) fn new() -> Loft<T> {
        Loft {
            welder: Welder::default(),
            values: Vec::new(),
            triangles: Vec::new(),
        }
    }

    fn id(&mut self, key: [f64; 3], value: [T; 3]) -> u32 {
        let id = self.welder.id(key);
        if id as usize == self.values.len() {
            // As the welder's keys: −0 stored as +0.
            self.values.push(value.map(|c| c + 0.0));
        }
        id
    }

    /// Joins loop `a` to loop `b` (same length, closed), quad k between points k and k+1.
    pub(crate) fn strip(
        &mut self,
        a: &Ring<T>,
        b: &Ring<T>,
        mut tag: impl FnMut(usize, [T; 3]) -> (Component, T),
    ) {
        debug_assert_eq!(a.keys.len(), b.keys.len());
        let n = a.keys.len();
        for k in 0..n {
            let k1 = (k + 1) % n;
            let ids =
                [(a, k), (a, k1), (b, k1), (b, k)].map(|(r, i)| self.id(r.keys[i], r.values[i]));
            // The diagonal is mirrored with the quad (a loop's −y half runs backwards), so a
            // symmetric loft gives a mirror-symmetric mesh.
            let y = a.keys[k][1] + a.keys[k1][1] + b.keys[k][1] + b.keys[k1][1];
            let halves = if y >= 0.0 {
                [[ids[0], ids[1], ids[2]], [ids[0], ids[2], ids[3]]]
            } else {
                [[ids[0], ids[1], ids[3]], [ids[1], ids[2], ids[3]]]
            };
            for t in halves {
                if self.is_proper(t) {
                    let (component, running) = tag(k, self.centroid(t));
                    self.triangles.push((t, component, running));
                }
            }
        }
    }

    /// Closes a loop by a fan from its centroid, oriented so that its normal points along
    /// `outward`.
    pub(crate) fn cap(&mut self, ring: &Ring<T>, outward: [f64; 3], component: Component) {
        let n = ring.keys.len() as f64;
        let key = ring.keys.iter().fold([0.0; 3], |s, p| {
            [s[0] + p[0] / n, s[1] + p[1] / n, s[2] + p[2] / n]
        });
        let zero = T::cst(0.0);
        let value = ring.values.iter().fold([zero; 3], |s, p| {
            [s[0] + p[0] / n, s[1] + p[1] / n, s[2] + p[2] / n]
        });
        let c = self.id(key, value);
        for k in 0..ring.keys.len() {
            let k1 = (k + 1) % ring.keys.len();
            let a = self.id(ring.keys[k], ring.values[k]);
            let b = self.id(ring.keys[k1], ring.values[k1]);
            let v = &self.welder.vertices;
            let normal = cross(
                sub(v[a as usize], v[c as usize]),
                sub(v[b as usize], v[c as usize]),
            );
            let t = if dot(normal, outward) >= 0.0 {
                [c, a, b]
            } else {
                [c, b, a]
            };
            if self.is_proper(t) {
                self.triangles.push((t, component, zero));
            }
        }
    }

    /// Whether a triangle has three distinct vertices and non-zero area (on the keys).
    fn is_proper(&self, t: [u32; 3]) -> bool {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return false;
        }
        let [a, b, c] = t.map(|i| self.welder.vertices[i as usize]);
        let n = cross(sub(b, a), sub(c, a));
        dot(n, n) > 0.0
    }

    /// A triangle's centroid, in `T`.
    fn centroid(&self, t: [u32; 3]) -> [T; 3] {
        let [a, b, c] = t.map(|i| self.values[i as usize]);
        [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0)
    }

    /// The shell, keeping only the vertices some triangle uses (points that collapsed into
    /// dropped quads are left out), numbered in order of first use.
    pub(crate) fn finish(self) -> Shell<T> {
        let mut renumber = vec![u32::MAX; self.values.len()];
        let mut shell = Shell {
            vertices: Vec::new(),
            triangles: Vec::new(),
            component: Vec::new(),
            running: Vec::new(),
        };
        for (t, component, running) in self.triangles {
            let t = t.map(|i| {
                let slot = &mut renumber[i as usize];
                if *slot == u32::MAX {
                    *slot = shell.vertices.len() as u32;
                    shell.vertices.push(self.values[i as usize]);
                }
                *slot
            });
            shell.triangles.push(t);
            shell.component.push(component);
            shell.running.push(running);
        }
        shell
    }
}
