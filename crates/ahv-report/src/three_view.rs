//! The vehicle's three-view drawing with its main dimensions (the paper's Fig. 2).
//!
//! Lines are the mesh's feature edges — edges whose two panels meet at more than 10° —
//! projected on the side (x–z), top (x–y) and front (y–z) planes, so any vehicle the
//! generator makes is drawn without a line of drawing code per component.

use std::collections::HashMap;

use ahv::description::Description;
use ahv::geometry::Geometry;
use svg::Document;
use svg::node::element::path::Data;
use svg::node::element::{Group, Path, Text};

/// Feature-edge angle: panels meeting at more than this draw a line.
const FEATURE_COS: f64 = 0.984_807_753; // cos 10°

/// Drawing scale (SVG units per metre) and margins.
const SCALE: f64 = 20.0;
const MARGIN: f64 = 60.0;

/// The three-view of `g` (generated from `d`) as an SVG document.
pub fn three_view(g: &Geometry, d: &Description) -> String {
    let edges = feature_edges(g);
    let props = g.mesh.properties();
    let (lo, hi) = (props.bbox_min, props.bbox_max);
    let len = hi[0] - lo[0];
    let span = hi[1] - lo[1];
    let height = hi[2] - lo[2];
    // Layout: side view top left, top view below it, front view to the right of the side.
    let side_origin = (MARGIN, MARGIN + hi[2] * SCALE);
    let top_origin = (
        MARGIN,
        side_origin.1 - lo[2] * SCALE + 2.0 * MARGIN + hi[1] * SCALE,
    );
    let front_origin = (MARGIN * 4.0 + len * SCALE - lo[1] * SCALE, side_origin.1);
    // Room right of the front view for its height dimension.
    let width = front_origin.0 - lo[1] * SCALE + 2.0 * MARGIN;
    let total_height = top_origin.1 - lo[1] * SCALE + MARGIN * 1.5;

    let side = view(&edges, |p| {
        (side_origin.0 + p[0] * SCALE, side_origin.1 - p[2] * SCALE)
    });
    let top = view(&edges, |p| {
        (top_origin.0 + p[0] * SCALE, top_origin.1 - p[1] * SCALE)
    });
    let front = view(&edges, |p| {
        (front_origin.0 - p[1] * SCALE, front_origin.1 - p[2] * SCALE)
    });

    let b = &d.body;
    let w = &d.wing;
    let mut doc = Document::new()
        .set("viewBox", (0, 0, width.round(), total_height.round()))
        .set("width", width.round())
        .set("height", total_height.round())
        .set("font-family", "sans-serif")
        .set("font-size", 12)
        .add(side)
        .add(top)
        .add(front);
    // Dimensions.
    let below_side = side_origin.1 - lo[2] * SCALE + 20.0;
    doc = doc
        .add(dimension(
            (side_origin.0, below_side),
            (side_origin.0 + b.l * SCALE, below_side),
            &format!("L = {:.3} m", b.l),
        ))
        .add(dimension(
            (
                side_origin.0 + len * SCALE + 25.0,
                side_origin.1 - g.profile.top_z * SCALE,
            ),
            (
                side_origin.0 + len * SCALE + 25.0,
                side_origin.1 - b.y_e * SCALE,
            ),
            &format!("H = {:.3} m", b.h),
        ))
        .add(label(
            (
                side_origin.0 + g.flow_path.cowl_lip_x * SCALE,
                side_origin.1 - b.y_e * SCALE + 14.0,
            ),
            &format!("X_1E = {}", b.x_1e),
        ))
        .add(label(
            (
                side_origin.0 + g.flow_path.exit_x * SCALE,
                side_origin.1 - b.y_e * SCALE + 14.0,
            ),
            &format!("X_2E = {}", b.x_2e),
        ))
        .add(label(
            (side_origin.0 + 2.0 * SCALE, side_origin.1 + 1.2 * SCALE),
            &format!("D_1F = {}°", b.d_1f),
        ))
        .add(dimension(
            (
                top_origin.0 + len * SCALE + 25.0,
                top_origin.1 - hi[1] * SCALE,
            ),
            (
                top_origin.0 + len * SCALE + 25.0,
                top_origin.1 - lo[1] * SCALE,
            ),
            &format!("span {:.3} m", span),
        ))
        .add(dimension(
            (top_origin.0 + 8.0, top_origin.1 - 0.5 * b.w * SCALE),
            (top_origin.0 + 8.0, top_origin.1 + 0.5 * b.w * SCALE),
            &format!("W = {:.3} m", b.w),
        ))
        .add(label(
            (
                top_origin.0 + g.profile.wing_root_le * SCALE,
                top_origin.1 - hi[1] * SCALE - 8.0,
            ),
            &format!(
                "L_WR = {} m, L_WT = {} m, L_WS = {} m, T_S = {}°",
                w.l_wr, w.l_wt, w.l_ws, w.t_s
            ),
        ))
        .add(dimension(
            (front_origin.0 - 0.5 * b.w_e * SCALE, below_side),
            (front_origin.0 + 0.5 * b.w_e * SCALE, below_side),
            &format!("W_E = {:.3} m", b.w_e),
        ))
        .add(dimension(
            (front_origin.0 - hi[1] * SCALE, below_side + 32.0),
            (front_origin.0 - lo[1] * SCALE, below_side + 32.0),
            &format!("span {span:.3} m"),
        ))
        .add(dimension(
            (
                front_origin.0 - 0.5 * b.w * SCALE,
                side_origin.1 - hi[2] * SCALE - 30.0,
            ),
            (
                front_origin.0 + 0.5 * b.w * SCALE,
                side_origin.1 - hi[2] * SCALE - 30.0,
            ),
            &format!("W = {:.3} m", b.w),
        ))
        .add(dimension(
            (
                front_origin.0 - lo[1] * SCALE + 15.0,
                side_origin.1 - hi[2] * SCALE,
            ),
            (
                front_origin.0 - lo[1] * SCALE + 15.0,
                side_origin.1 - lo[2] * SCALE,
            ),
            &format!("{height:.3} m"),
        ))
        .add(title((side_origin.0, 20.0), "side"))
        .add(title(
            (top_origin.0, top_origin.1 - hi[1] * SCALE - 28.0),
            "top",
        ))
        .add(title((front_origin.0 - span * 0.5 * SCALE, 20.0), "front"))
        .add(label(
            (front_origin.0 - 0.5 * span * SCALE, total_height - 20.0),
            &format!("height {height:.3} m overall; x aft, y starboard, z up"),
        ));
    doc.to_string()
}

/// Feature edges as vertex pairs: edges on one panel only, or between panels at > 10°.
fn feature_edges(g: &Geometry) -> Vec<([f64; 3], [f64; 3])> {
    let m = &g.mesh;
    let p = &m.panels;
    let mut faces: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (i, t) in m.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            faces.entry((a.min(b), a.max(b))).or_default().push(i);
        }
    }
    let mut edges: Vec<_> = faces
        .into_iter()
        .filter(|(_, f)| match f[..] {
            [i, j] => p.nx[i] * p.nx[j] + p.ny[i] * p.ny[j] + p.nz[i] * p.nz[j] < FEATURE_COS,
            _ => true,
        })
        .map(|((a, b), _)| (a, b))
        .collect();
    edges.sort_unstable(); // deterministic output
    edges
        .into_iter()
        .map(|(a, b)| (m.vertices[a as usize], m.vertices[b as usize]))
        .collect()
}

fn view(edges: &[([f64; 3], [f64; 3])], project: impl Fn([f64; 3]) -> (f64, f64)) -> Group {
    let mut data = Data::new();
    for &(a, b) in edges {
        let (pa, pb) = (project(a), project(b));
        if (pa.0 - pb.0).abs() + (pa.1 - pb.1).abs() > 1e-3 {
            data = data.move_to(round(pa)).line_to(round(pb));
        }
    }
    Group::new().add(
        Path::new()
            .set("fill", "none")
            .set("stroke", "#1f3a5f")
            .set("stroke-width", 0.8)
            .set("d", data),
    )
}

fn round(p: (f64, f64)) -> (f64, f64) {
    ((p.0 * 100.0).round() / 100.0, (p.1 * 100.0).round() / 100.0)
}

fn dimension(a: (f64, f64), b: (f64, f64), text: &str) -> Group {
    let line = Path::new()
        .set("fill", "none")
        .set("stroke", "#a33")
        .set("stroke-width", 0.8)
        .set("d", Data::new().move_to(round(a)).line_to(round(b)));
    let ticks = Path::new()
        .set("stroke", "#a33")
        .set("stroke-width", 0.8)
        .set("d", tick(a, b));
    // A horizontal dimension is labelled centred below its line, a vertical one to its
    // right, so the text never sits on the line or on a neighbouring label.
    let text = if (b.1 - a.1).abs() < (b.0 - a.0).abs() {
        label(((a.0 + b.0) / 2.0, a.1.max(b.1) + 15.0), text).set("text-anchor", "middle")
    } else {
        label((a.0.max(b.0) + 6.0, (a.1 + b.1) / 2.0 + 4.0), text)
    };
    Group::new().add(line).add(ticks).add(text)
}

fn tick(a: (f64, f64), b: (f64, f64)) -> Data {
    // Short bars across both ends of the dimension line.
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let n = (dx * dx + dy * dy).sqrt().max(1e-9);
    let (px, py) = (-dy / n * 5.0, dx / n * 5.0);
    Data::new()
        .move_to(round((a.0 - px, a.1 - py)))
        .line_to(round((a.0 + px, a.1 + py)))
        .move_to(round((b.0 - px, b.1 - py)))
        .line_to(round((b.0 + px, b.1 + py)))
}

fn label(at: (f64, f64), text: &str) -> Text {
    Text::new(text)
        .set("x", at.0.round())
        .set("y", at.1.round())
        .set("fill", "#222")
}

fn title(at: (f64, f64), text: &str) -> Text {
    label(at, text)
        .set("font-size", 15)
        .set("font-weight", "bold")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_three_view_has_all_views_and_dimensions() {
        let d = Description::default_vehicle();
        let g = Geometry::new(&d).unwrap();
        let s = three_view(&g, &d);
        for needle in [
            "<svg",
            "side",
            "top",
            "front",
            "L = 30.480 m",
            "H = 3.204 m",
            "W_E = 6.096 m",
            "W = 9.144 m",
            "span 15.240 m",
        ] {
            assert!(s.contains(needle), "missing {needle}");
        }
        assert_eq!(s, three_view(&g, &d), "deterministic");
    }

    /// The box of every `<text>`: x, y, anchor and size from its attributes, width
    /// 0.62 em per character (a sans-serif's mean advance), height one em above the
    /// baseline.
    fn text_boxes(svg: &str) -> Vec<(String, [f64; 4])> {
        let attr = |tag: &str, name: &str| -> Option<String> {
            let k = tag.find(&format!(" {name}=\""))? + name.len() + 3;
            Some(tag[k..k + tag[k..].find('"')?].to_string())
        };
        let mut out = vec![];
        for part in svg.split("<text").skip(1) {
            let (tag, rest) = part.split_once('>').unwrap();
            let text = rest.split("</text>").next().unwrap().trim().to_string();
            let num = |n: &str| attr(tag, n).and_then(|v| v.parse::<f64>().ok());
            let (x, y) = (num("x").unwrap(), num("y").unwrap());
            let size = num("font-size").unwrap_or(12.0);
            let w = 0.62 * size * text.chars().count() as f64;
            let x0 = match attr(tag, "text-anchor").as_deref() {
                Some("middle") => x - w / 2.0,
                Some("end") => x - w,
                _ => x,
            };
            out.push((text, [x0, y - size, x0 + w, y]));
        }
        out
    }

    #[test]
    fn no_two_labels_overlap_and_all_lie_on_the_page() {
        let d = Description::default_vehicle();
        let s = three_view(&Geometry::new(&d).unwrap(), &d);
        let view_box: Vec<f64> = s
            .split("viewBox=\"")
            .nth(1)
            .and_then(|v| v.split('"').next())
            .unwrap()
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        let boxes = text_boxes(&s);
        assert!(boxes.len() >= 12, "{boxes:?}");
        for (i, (a, p)) in boxes.iter().enumerate() {
            assert!(
                p[0] >= 0.0 && p[1] >= 0.0 && p[2] <= view_box[2] && p[3] <= view_box[3],
                "{a} leaves the page: {p:?} in {view_box:?}"
            );
            for (b, q) in &boxes[i + 1..] {
                let apart = p[2] <= q[0] || q[2] <= p[0] || p[3] <= q[1] || q[3] <= p[1];
                assert!(apart, "{a} {p:?} overlaps {b} {q:?}");
            }
        }
    }
}
