//! The house line chart: titled axes with round ticks, one coloured polyline per series
//! and a legend, as a self-contained SVG (no fonts or scripts needed).

use svg::Document;
use svg::node::element::path::Data;
use svg::node::element::{Group, Line, Path, Rectangle, Text};

/// Colours of successive series.
const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];
const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 400.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 55.0;
/// Width of the legend column, right of the plot: a legend never covers a curve.
const LEGEND: f64 = 200.0;

/// A point marker; a series with a marker is drawn as points, not a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// An × (poles).
    Cross,
    /// An open circle (zeros).
    Circle,
}

/// A named polyline (or, with a marker, a set of points).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Draw points with this marker instead of a line.
    pub marker: Option<Marker>,
    /// Palette index of its colour; the series' position when `None`.
    pub colour: Option<usize>,
    /// Legend entry.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// A line chart.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// y-axis label with its unit.
    pub y_label: String,
    /// The series, drawn in order.
    pub series: Vec<Series>,
}

/// Round tick positions covering [lo, hi]: steps of 1, 2 or 5 × 10ⁿ, about six of them.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(mag * 10.0);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn label(x: f64, y: f64, text: &str, anchor: &str) -> Text {
    Text::new(text)
        .set("x", (x * 10.0).round() / 10.0)
        .set("y", (y * 10.0).round() / 10.0)
        .set("text-anchor", anchor)
        .set("fill", "#222")
}

impl LineChart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> String {
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let pad = 0.05 * (y1 - y0).max(1e-12);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
        // Markers keep clear of the frame.
        let xpad = if self.series.iter().any(|s| s.marker.is_some()) {
            0.05 * (x1 - x0)
        } else {
            0.0
        };
        let (x0, x1) = (x0 - xpad, x1 + xpad);
        let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
        let width = WIDTH + LEGEND;
        let sx = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| TOP + (1.0 - (y - y0) / (y1 - y0)) * ph;
        let mut doc = Document::new()
            .set("viewBox", (0, 0, width, HEIGHT))
            .set("width", width)
            .set("height", HEIGHT)
            .set("font-family", "sans-serif")
            .set("font-size", 12)
            .add(
                Rectangle::new()
                    .set("x", LEFT)
                    .set("y", TOP)
                    .set("width", pw)
                    .set("height", ph)
                    .set("fill", "none")
                    .set("stroke", "#444"),
            )
            .add(
                label(WIDTH / 2.0, 22.0, &self.title, "middle")
                    .set("font-size", 15)
                    .set("font-weight", "bold"),
            )
            .add(label(
                LEFT + pw / 2.0,
                HEIGHT - 12.0,
                &self.x_label,
                "middle",
            ))
            .add(
                label(16.0, TOP + ph / 2.0, &self.y_label, "middle")
                    .set("transform", format!("rotate(-90 16 {})", TOP + ph / 2.0)),
            );
        let mut grid = Group::new().set("stroke", "#ddd").set("stroke-width", 0.6);
        for t in ticks(x0, x1) {
            grid = grid.add(
                Line::new()
                    .set("x1", sx(t))
                    .set("x2", sx(t))
                    .set("y1", TOP)
                    .set("y2", TOP + ph),
            );
            doc = doc.add(label(sx(t), TOP + ph + 16.0, &format_tick(t), "middle"));
        }
        for t in ticks(y0, y1) {
            grid = grid.add(
                Line::new()
                    .set("x1", LEFT)
                    .set("x2", LEFT + pw)
                    .set("y1", sy(t))
                    .set("y2", sy(t)),
            );
            doc = doc.add(label(LEFT - 6.0, sy(t) + 4.0, &format_tick(t), "end"));
        }
        doc = doc.add(grid);
        // A series with no point to draw gets no legend entry either.
        let drawn = self
            .series
            .iter()
            .filter(|s| s.points.iter().any(|p| p.0.is_finite() && p.1.is_finite()));
        for (k, s) in drawn.enumerate() {
            let colour = PALETTE[s.colour.unwrap_or(k) % PALETTE.len()];
            let mut data = Data::new();
            for (j, &(x, y)) in s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .enumerate()
            {
                let p = (
                    (sx(x) * 100.0).round() / 100.0,
                    (sy(y) * 100.0).round() / 100.0,
                );
                data = if j == 0 {
                    data.move_to(p)
                } else {
                    data.line_to(p)
                };
            }
            if let Some(marker) = s.marker {
                let mut g = Group::new()
                    .set("stroke", colour)
                    .set("stroke-width", 1.6)
                    .set("fill", "none");
                for &(x, y) in s
                    .points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                {
                    let (px, py) = (
                        (sx(x) * 100.0).round() / 100.0,
                        (sy(y) * 100.0).round() / 100.0,
                    );
                    g = g.add(marker_at(marker, px, py));
                }
                doc = doc.add(g);
            } else {
                doc = doc.add(
                    Path::new()
                        .set("fill", "none")
                        .set("stroke", colour)
                        .set("stroke-width", 2)
                        .set("d", data),
                );
            }
            let key_y = TOP + 6.0 + 16.0 * k as f64;
            doc = match s.marker {
                None => doc.add(
                    Line::new()
                        .set("x1", WIDTH + 4.0)
                        .set("x2", WIDTH + 24.0)
                        .set("y1", key_y)
                        .set("y2", key_y)
                        .set("stroke", colour)
                        .set("stroke-width", 2),
                ),
                Some(m) => doc.add(
                    marker_at(m, WIDTH + 14.0, key_y)
                        .set("stroke", colour)
                        .set("stroke-width", 1.6)
                        .set("fill", "none"),
                ),
            };
            doc = doc.add(label(
                WIDTH + 30.0,
                TOP + 10.0 + 16.0 * k as f64,
                &s.name,
                "start",
            ));
        }
        doc.to_string()
    }
}

/// A marker centred on (x, y), as a group so that it takes the caller's stroke.
fn marker_at(marker: Marker, x: f64, y: f64) -> Group {
    match marker {
        Marker::Cross => Group::new().add(
            Path::new().set(
                "d",
                Data::new()
                    .move_to((x - 4.0, y - 4.0))
                    .line_to((x + 4.0, y + 4.0))
                    .move_to((x - 4.0, y + 4.0))
                    .line_to((x + 4.0, y - 4.0)),
            ),
        ),
        Marker::Circle => Group::new().add(
            svg::node::element::Circle::new()
                .set("cx", x)
                .set("cy", y)
                .set("r", 4),
        ),
    }
}

fn format_tick(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(-0.013, 0.021);
        assert!(t.len() >= 4 && t.iter().all(|v| (v * 200.0).round() == v * 200.0));
    }

    #[test]
    fn a_chart_has_its_title_labels_and_one_path_per_series() {
        let c = LineChart {
            title: "T".into(),
            x_label: "α (deg)".into(),
            y_label: "C_D".into(),
            series: vec![
                Series {
                    marker: None,
                    colour: None,
                    name: "a".into(),
                    points: vec![(0.0, 1.0), (1.0, 2.0)],
                },
                Series {
                    marker: None,
                    colour: None,
                    name: "b".into(),
                    points: vec![(0.0, 2.0), (1.0, f64::NAN)],
                },
            ],
        };
        let s = c.to_svg();
        assert!(s.contains("α (deg)") && s.contains("C_D"));
        assert_eq!(s.matches("<path").count(), 2);
        assert!(!s.contains("NaN"));
    }
}
