//! Mesh checks: closed and consistently oriented (every directed edge matched by its
//! reverse exactly once), no degenerate panels, outward normals (positive enclosed volume
//! by the divergence theorem, V = ⅓ Σ A (c·n)).

use std::collections::HashMap;

use super::mesh::Mesh;

/// The result of [`Mesh::check`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeshCheck {
    /// Edges used by only one triangle (holes).
    pub open_edges: usize,
    /// Edges used by more than two triangles, or twice in the same direction (inconsistent
    /// orientation).
    pub bad_edges: usize,
    /// Triangles with repeated vertices, or whose vertices are collinear to rounding: area
    /// at most 1e-10 of the longest edge squared, where the normal is no longer defined by
    /// the coordinates. A long sliver (a wing tip 1 mm long and 0.1 µm thick) is not
    /// degenerate: its normal and area are exact to many digits.
    pub degenerate: usize,
    /// Enclosed volume (m³); positive when the normals point outward.
    pub volume: f64,
}

impl MeshCheck {
    /// Closed, manifold, consistently oriented, with no degenerate panel.
    pub fn is_closed(&self) -> bool {
        self.open_edges == 0 && self.bad_edges == 0 && self.degenerate == 0
    }

    /// Closed and outward (positive volume).
    pub fn is_valid(&self) -> bool {
        self.is_closed() && self.volume > 0.0
    }
}

impl Mesh {
    /// Checks that the mesh is a closed, outward-oriented surface.
    pub fn check(&self) -> MeshCheck {
        let mut directed: HashMap<(u32, u32), u32> =
            HashMap::with_capacity(3 * self.triangles.len());
        for t in &self.triangles {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        let (mut open, mut bad) = (0, 0);
        for (&(a, b), &n) in &directed {
            let back = directed.get(&(b, a)).copied().unwrap_or(0);
            if n > 1 || back > 1 {
                bad += 1;
            } else if back == 0 {
                open += 1;
            }
        }
        let props = self.properties();
        let degenerate = self
            .triangles
            .iter()
            .zip(&self.panels.area)
            .filter(|&(t, &a)| {
                let v = t.map(|i| self.vertices[i as usize]);
                let longest2 = (0..3)
                    .map(|k| {
                        (0..3)
                            .map(|j| (v[k][j] - v[(k + 1) % 3][j]).powi(2))
                            .sum::<f64>()
                    })
                    .fold(0.0, f64::max);
                t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || a.is_nan() || a <= 1e-10 * longest2
            })
            .count();
        MeshCheck {
            open_edges: open,
            bad_edges: bad,
            degenerate,
            volume: props.volume,
        }
    }
}
