//! The report page, section by section, from the typed results: every number on it is
//! formatted from the result it came from.

use std::fmt::Write as _;

use ahv::study::Physics;
use ahv::study::linear::LinearResult;
use ahv::study::sensitivity::poles::PoleSensitivity;

use super::html::{esc, figure, missing, num, opt, table};
use super::{Results, Stage};

const STYLE: &str = "svg{max-width:100%;height:auto}body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;margin-top:2em}\
.wide{overflow-x:auto}table{border-collapse:collapse;margin:1em 0;font-size:0.9em}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}\
th{background:#f3f3f3}td:last-child{text-align:left}caption{font-weight:bold;text-align:left;padding:4px 0}\
figure{margin:1.5em 0}figcaption{font-size:0.9em;color:#444}code{font-size:0.85em;background:#f6f6f6}\
.missing{color:#b00}.fail{color:#b00;font-weight:bold}";

const TOC: &str = "<nav id=\"contents\"><b>Contents</b><ol>\
<li><a href=\"#design-point-section\">Design point for control</a></li>\
<li><a href=\"#vehicle\">Vehicle</a></li>\
<li><a href=\"#aero\">Aerodynamics and heating</a></li>\
<li><a href=\"#structure\">Structure and propulsion</a></li>\
<li><a href=\"#database\">Coefficient database and fitted model</a></li>\
<li><a href=\"#trim\">Engine envelope and cruise trim</a></li>\
<li><a href=\"#dynamics\">Dynamic analysis</a></li>\
<li><a href=\"#sensitivity\">Geometric sensitivities and a design step</a></li>\
<li><a href=\"#open-loop\">Open loop: transfer functions, frequency and time responses</a></li>\
<li><a href=\"#control\">Flight control: LQR, margins, closed loop, schedule, robustness</a></li>\
<li><a href=\"#timing-section\">Timing</a></li></ol></nav>";

/// The paper's open-loop poles at Mach 8, 25 km (§5): by mode, the upper-half-plane member.
const PAPER_POLES: [(&str, f64, f64); 5] = [
    ("aeroelastic", -0.87, 19.59),
    ("short period", -1.8381, 0.0),
    ("short period", 1.8124, 0.0),
    ("altitude", -4.45e-4, 0.0),
    ("phugoid", -1.2e-5, 0.0376),
];

/// The paper's pole beside one of ours: the same mode, the same sign of the real part for
/// a real pole.
fn paper_pole(kind: &str, re: f64, im: f64) -> String {
    PAPER_POLES
        .iter()
        .find(|(k, pr, pi)| {
            *k == kind && (*pi != 0.0 || im == 0.0) && (im != 0.0 || pr.signum() == re.signum())
        })
        .map_or_else(
            || "–".into(),
            |&(_, pr, pi)| {
                if pi == 0.0 {
                    num(pr, 4)
                } else {
                    format!(
                        "{} {} {}i",
                        num(pr, 4),
                        if im < 0.0 { "−" } else { "+" },
                        num(pi, 4)
                    )
                }
            },
        )
}

/// A factored transfer function: `k (s − z₁)…/(s − p₁)…`, roots as `(s ± a)` or conjugate
/// pairs `(s² + 2ζωs + ω²)`.
fn factored(tf: &ahv::linear::TransferFunction) -> String {
    let factors = |roots: &[[f64; 2]]| -> String {
        let mut out = vec![];
        for r in roots {
            if r[1] < 0.0 {
                continue; // the conjugate of a pair printed once
            }
            if r[1] == 0.0 {
                if r[0] == 0.0 {
                    out.push("s".to_string());
                } else {
                    let sign = if r[0] < 0.0 { "+" } else { "−" };
                    out.push(format!("(s {sign} {})", num(r[0].abs(), 4)));
                }
            } else {
                let w2 = r[0] * r[0] + r[1] * r[1];
                let b = -2.0 * r[0];
                let sign = if b < 0.0 { "−" } else { "+" };
                out.push(format!("(s² {sign} {}s + {})", num(b.abs(), 4), num(w2, 4)));
            }
        }
        if out.is_empty() {
            "1".into()
        } else {
            out.join("")
        }
    };
    format!(
        "{} · {} / {}",
        num(tf.gain, 4),
        factors(&tf.zeros),
        factors(&tf.poles)
    )
}

/// `formula` cut after its first `n` terms (they come in the order the term selection
/// chose them, most important first), saying how many more the fit file holds.
fn leading_terms(formula: &str, n: usize) -> String {
    let mut count = 0;
    let mut cut = None;
    for (i, _) in formula.match_indices(['+', '−']) {
        // A separator is an operator between spaces, not the sign of an exponent.
        if formula[..i].ends_with(' ') && formula[i..].chars().nth(1) == Some(' ') {
            count += 1;
            if count == n && cut.is_none() {
                cut = Some(i);
            }
        }
    }
    match cut {
        Some(i) if count >= n => format!(
            "{}… ({} more terms: data/fit.json)",
            &formula[..i],
            count + 1 - n
        ),
        _ => formula.to_string(),
    }
}

/// What the full physics of `p` is, in words.
pub fn physics_words(p: &Physics) -> String {
    match &p.source {
        ahv::study::Source::Fitted { name, .. } => format!("fitted polynomial model {name}"),
        _ => {
            let o = &p.options;
            let mut s = if o.viscous {
                format!(
                    "full coupled model — viscous (wall at the {} K structure), engine flow path from the mesh",
                    o.structure_temperature
                )
            } else {
                "full coupled model — inviscid, engine flow path from the mesh".to_string()
            };
            if let Some(hz) = p.first_mode_hz {
                let _ = write!(s, ", first bending mode scaled to {hz} Hz");
            }
            if !p.engine_limits {
                s.push_str(", engine operating limits lifted");
            }
            s
        }
    }
}

struct Page<'a> {
    results: &'a Results,
    stages: &'a [Stage],
    files: &'a [(String, Vec<u8>)],
    html: String,
}

impl Page<'_> {
    fn command(&self, id: &str) -> String {
        self.stages
            .iter()
            .find(|s| s.id == id)
            .map_or_else(String::new, |s| s.command.clone())
    }

    fn svg(&self, path: &str) -> Option<&str> {
        self.files
            .iter()
            .find(|(p, _)| p == path)
            .and_then(|(_, b)| std::str::from_utf8(b).ok())
    }

    fn figure(&mut self, id: &str, stage: &str, caption: &str, path: &str, physics: &str) {
        let f = figure(id, caption, self.svg(path), physics, &self.command(stage));
        self.html.push_str(&f);
    }

    fn push(&mut self, s: &str) {
        self.html.push_str(s);
    }
}

/// The comment after `key = value` in each `[section]` of a vehicle file: what the
/// parameter means, its unit where it is not the file's default, its source.
fn comments(text: &str) -> Vec<((String, String), String)> {
    let mut section = String::new();
    let mut out = vec![];
    for line in text.lines() {
        let line = line.trim();
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = name.trim().to_string();
        } else if let (false, Some((key, _)), Some((_, comment))) = (
            line.starts_with('#'),
            line.split_once('='),
            line.split_once('#'),
        ) {
            out.push((
                (section.clone(), key.trim().to_string()),
                comment.trim().to_string(),
            ));
        }
    }
    out
}

/// Table 1: the vehicle file's parameters, section by section, with what each means (the
/// file's comments, else the embedded default's).
fn inputs_table(toml_text: &str) -> String {
    let Ok(t) = toml_text.parse::<toml::Table>() else {
        return "<p class=\"missing\">the vehicle file did not parse</p>".into();
    };
    let (own, default) = (
        comments(toml_text),
        comments(ahv::description::DEFAULT_TOML),
    );
    let meaning = |section: &str, key: &str| {
        let find = |c: &[((String, String), String)]| {
            c.iter()
                .find(|((s, k), _)| s == section && k == key)
                .map(|(_, m)| m.clone())
        };
        find(&own).or_else(|| find(&default)).unwrap_or_default()
    };
    let mut rows = vec![];
    for (section, v) in &t {
        if let Some(inner) = v.as_table() {
            for (k, x) in inner {
                rows.push(vec![
                    esc(section),
                    esc(k),
                    esc(&x.to_string()),
                    esc(&meaning(section, k)),
                ]);
            }
        } else {
            rows.push(vec![
                String::new(),
                esc(section),
                esc(&v.to_string()),
                String::new(),
            ]);
        }
    }
    table(
        "table1",
        "Table 1: vehicle parameters — metres, kilograms, seconds, kelvin and degrees unless the meaning says otherwise; X_* are fractions of the body length L",
        &["section", "parameter", "value", "meaning"],
        &rows,
    )
}

fn sensitivity_table(id: &str, caption: &str, l: Option<&LinearResult>) -> String {
    let Some(l) = l else {
        return missing(id, caption);
    };
    let s = l.sensitivity();
    let modes: Vec<_> = s.modes.iter().filter(|m| m.pole.im >= 0.0).collect();
    let mut header = vec!["state".to_string()];
    header.extend(modes.iter().map(|m| {
        if m.pole.im == 0.0 {
            format!("{} ({})", m.pole.kind, num(m.pole.re, 3))
        } else {
            format!(
                "{} ({} ± {}i)",
                m.pole.kind,
                num(m.pole.re, 3),
                num(m.pole.im, 3)
            )
        }
    }));
    let rows: Vec<Vec<String>> = s
        .states
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let mut r = vec![esc(name)];
            r.extend(modes.iter().map(|m| num(m.participation[i], 4)));
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    table(id, caption, &h, &rows)
}

/// The whole page.
pub fn page(
    results: &Results,
    stages: &[Stage],
    files: &[(String, Vec<u8>)],
    vehicle: Option<&str>,
    toml_text: &str,
) -> String {
    let name = vehicle.unwrap_or("the default vehicle");
    let mut p = Page {
        results,
        stages,
        files,
        html: format!(
            "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>ahv report: {0}</title>\
             <style>{STYLE}</style></head><body><h1>ahv report: {0}</h1>\
             <p>Control-oriented multi-field model of an air-breathing hypersonic vehicle — every figure and \
             table of the paper, computed by <code>ahv {1}</code> for this vehicle. Angles in degrees on the page, \
             SI elsewhere; the data behind every figure are in <code>data/</code>.</p>",
            esc(name),
            env!("CARGO_PKG_VERSION")
        ),
    };
    let failed: Vec<&Stage> = stages.iter().filter(|o| !o.ok).collect();
    if !failed.is_empty() {
        p.push("<p class=\"fail\">Stages that failed:</p><ul>");
        for o in failed {
            let li = format!(
                "<li>{}: {}</li>",
                esc(o.title),
                esc(o.error.as_deref().unwrap_or(""))
            );
            p.push(&li);
        }
        p.push("</ul>");
    }
    let full = physics_words(&Physics::default());
    p.push(TOC);
    design_point_section(&mut p);
    vehicle_section(&mut p, toml_text);
    aero_section(&mut p);
    structure_section(&mut p);
    database_section(&mut p);
    trim_section(&mut p, &full);
    dynamics_section(&mut p, &full);
    sensitivity_section(&mut p);
    open_loop_section(&mut p, &full);
    control_section(&mut p, &full);
    timing_section(&mut p);
    p.push("</body></html>\n");
    p.html
}

fn vehicle_section(p: &mut Page<'_>, toml_text: &str) {
    p.push("<h2 id=\"vehicle\">Vehicle</h2>");
    p.push(&inputs_table(toml_text));
    p.figure(
        "three-view",
        "three_view",
        "Three-view of the generated vehicle",
        "data/three_view.svg",
        "geometry only",
    );
    if let Some(g) = &p.results.geometry {
        let rows = vec![vec![
            g.panels.to_string(),
            g.closed.to_string(),
            num(g.total_area_m2, 2),
            num(g.planform_area_m2, 2),
            num(g.volume_m3, 2),
        ]];
        let t = table(
            "mesh",
            "Surface mesh",
            &[
                "panels",
                "closed",
                "area (m²)",
                "planform (m²)",
                "volume (m³)",
            ],
            &rows,
        );
        p.push(&t);
    }
}

fn aero_section(p: &mut Page<'_>) {
    p.push("<h2 id=\"aero\">Aerodynamics and heating</h2>");
    p.figure(
        "fig3",
        "fig3",
        "Fig. 3: inviscid and total drag against α at Mach 8, 25 km (skin friction with the vehicle's wall model)",
        "data/fig3_drag.svg",
        "panel aerodynamics with skin friction, radiative-equilibrium wall ([thermal])",
    );
    if let Some(rows) = &p.results.drag {
        let rows: Vec<Vec<String>> = rows
            .iter()
            .map(|r| {
                vec![
                    num(r.alpha.to_degrees(), 1),
                    num(r.cl, 4),
                    num(r.cd, 5),
                    num(r.cm, 5),
                    num(r.lift_to_drag, 2),
                    num(r.viscous_share, 3),
                ]
            })
            .collect();
        let t = table(
            "fig3-data",
            "Coefficients at Mach 8, 25 km",
            &["α (deg)", "C_L", "C_D", "C_m", "L/D", "viscous share"],
            &rows,
        );
        p.push(&t);
    }
    let vtk = format!(
        "<p>Surface Cp, wall temperature and heat flux at Mach 8, α = 3.5°: <a href=\"data/mesh_cp_heat.vtk\">data/mesh_cp_heat.vtk</a> (ParaView). <code>{}</code></p>",
        esc(&p.command("vtk"))
    );
    p.push(&vtk);
    if let Some(v) = &p.results.vehicle_laws {
        p.figure(
            "fig9",
            "validation",
            "Fig. 9: the vehicle's C_L and C_D against α with its engineering laws and with exact shock-expansion theory on the same mesh (in place of the paper's CFD)",
            "data/fig9_laws.svg",
            "inviscid, δe = 0",
        );
        let rows: Vec<Vec<String>> = v
            .iter()
            .map(|r| {
                vec![
                    num(r.alpha.to_degrees(), 1),
                    num(r.cl, 5),
                    num(r.cl_exact, 5),
                    num(r.cd, 5),
                    num(r.cd_exact, 5),
                    num(r.cm, 5),
                    num(r.cm_exact, 5),
                ]
            })
            .collect();
        let t = table(
            "fig9-data",
            "Fig. 9 data: the vehicle with its laws and with the exact methods",
            &[
                "α (deg)",
                "C_L",
                "C_L exact",
                "C_D",
                "C_D exact",
                "C_m",
                "C_m exact",
            ],
            &rows,
        );
        p.push(&t);
    }
    if let Some(v) = &p.results.validation {
        let rows: Vec<Vec<String>> = v
            .iter()
            .map(|r| {
                vec![
                    esc(r.body),
                    esc(r.method),
                    num(r.mach, 0),
                    num(r.angle.to_degrees(), 0),
                    num(r.cp, 5),
                    num(r.exact_cp, 5),
                    num(r.error_percent, 2),
                ]
            })
            .collect();
        let t = table(
            "fig9-laws",
            "Fig. 9, the laws one by one: surface pressure against exact theory — wedges against the oblique shock, cones against Taylor–Maccoll",
            &[
                "body",
                "law",
                "Mach",
                "angle (deg)",
                "Cp",
                "exact Cp",
                "error %",
            ],
            &rows,
        );
        p.push(&t);
    }
}

fn structure_section(p: &mut Page<'_>) {
    p.push("<h2 id=\"structure\">Structure and propulsion</h2>");
    p.figure(
        "fig4",
        "fig4",
        "Fig. 4: free–free bending modes of the fuselage",
        "data/fig4_modes.svg",
        "geometry and structure only",
    );
    p.figure(
        "fig6",
        "fig6",
        "Fig. 6: thrust coefficient against α for several fuel equivalence ratios, Mach 8, 25 km",
        "data/fig6_ct.svg",
        "the scramjet alone, flow path from the mesh",
    );
    p.figure(
        "fig7",
        "fig7",
        "Fig. 7: C_T after a bending disturbance, rigid states frozen, at Mach 6 and 7, cold and hot structure",
        "data/fig7_response.svg",
        "rigid states frozen, so inviscid by construction (friction enters no remaining equation)",
    );
    if let Some(d) = &p.results.divergence {
        let mach = d.divergence_mach.map_or_else(
            || "none in the sweep: every flexible pole is stable".to_string(),
            |m| format!("Mach {m}"),
        );
        let s = format!(
            "<p id=\"divergence\">Structural divergence Mach at {} km: <b>{}</b>. <code>{}</code></p>",
            d.altitude_m / 1000.0,
            esc(&mach),
            esc(&p.command("divergence"))
        );
        p.push(&s);
    }
}

fn database_section(p: &mut Page<'_>) {
    p.push("<h2 id=\"database\">Coefficient database and fitted model</h2>");
    if let Some(db) = &p.results.database {
        let g = &db.grid;
        let axis = |v: &[f64], deg: bool| {
            v.iter()
                .map(|&x| num(if deg { x.to_degrees() } else { x }, 2))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let rows = vec![
            vec!["α (deg)".into(), axis(&g.alpha, true)],
            vec!["Ma".into(), axis(&g.mach, false)],
            vec!["δe (deg)".into(), axis(&g.elevator, true)],
            vec!["δT".into(), axis(&g.fer, false)],
            vec!["η".into(), axis(&g.eta, false)],
            vec!["η̇ (1/s)".into(), axis(&g.eta_dot, false)],
        ];
        let t = table(
            "table3",
            &format!(
                "Table 3's coefficients over a grid around the Mach 8 trim, so that the fitted model flies where the vehicle cruises ({} rows at {} m, full physics; data/db.csv, data/db.arrow; Table 3's own grid: ahv database --grid table3)",
                db.rows.len(),
                db.altitude
            ),
            &["variable", "values"],
            &rows,
        );
        p.push(&t);
    }
    if let Some(f) = &p.results.fit {
        let rows: Vec<Vec<String>> = f
            .quality
            .iter()
            .map(|c| {
                vec![
                    esc(&c.coefficient),
                    c.terms.to_string(),
                    num(c.re_fit_percent, 3),
                    num(c.re_cv_percent, 3),
                    opt(c.re_holdout_percent, 3),
                    num(c.paper_re_percent, 2),
                ]
            })
            .collect();
        let t = table(
            "fit",
            "Fitted polynomials: relative error RE (eq. 39) on the grid, by cross-validation and on held-out points, against the paper's",
            &[
                "coefficient",
                "terms",
                "RE grid %",
                "RE cv %",
                "RE held-out %",
                "paper %",
            ],
            &rows,
        );
        p.push(&t);
        let mut s = String::from("<div id=\"formulas\"><p>Normalised inputs:</p><ul>");
        for v in &f.variables {
            let _ = write!(
                s,
                "<li><code>{} = ({} − {})/{}</code> [{}]</li>",
                esc(&v.symbol),
                esc(&v.name),
                num(v.offset, 6),
                num(v.scale, 6),
                esc(&v.unit)
            );
        }
        s.push_str("</ul>");
        for q in &f.quality {
            let _ = write!(
                s,
                "<p><code>{}</code></p>",
                esc(&leading_terms(&q.formula, 8))
            );
        }
        s.push_str("</div>");
        p.push(&s);
    }
}

fn trim_section(p: &mut Page<'_>, physics: &str) {
    p.push("<h2 id=\"trim\">Engine envelope and cruise trim</h2>");
    for (id, file, caption) in [
        (
            "fig10",
            "data/trim_map/fig10_envelope.svg",
            "Fig. 10: scramjet-powered envelope",
        ),
        (
            "fig11",
            "data/trim_map/fig11_alpha.svg",
            "Fig. 11: trim angle of attack",
        ),
        (
            "fig12",
            "data/trim_map/fig12_elevator.svg",
            "Fig. 12: trim elevator deflection",
        ),
        (
            "fig13",
            "data/trim_map/fig13_fer.svg",
            "Fig. 13: trim fuel equivalence ratio",
        ),
        (
            "fig14",
            "data/trim_map/fig14_lift_to_drag.svg",
            "Fig. 14: lift-to-drag ratio at trim",
        ),
    ] {
        p.figure(id, "trim_map", caption, file, physics);
    }
}

fn dynamics_section(p: &mut Page<'_>, physics: &str) {
    p.push("<h2 id=\"dynamics\">Dynamic analysis</h2>");
    if let Some(l) = &p.results.linear {
        let rows: Vec<Vec<String>> = l
            .poles
            .iter()
            .map(|p| {
                vec![
                    num(p.re, 4),
                    num(p.im, 4),
                    num(p.frequency_rad_s, 4),
                    // A real pole has no damping ratio (±1 by convention): a dash.
                    if p.im == 0.0 {
                        "–".into()
                    } else {
                        num(p.damping, 4)
                    },
                    esc(p.kind),
                    paper_pole(p.kind, p.re, p.im),
                ]
            })
            .collect();
        let t = table(
            "poles",
            "Open-loop poles at the Mach 8, 25 km trim, beside the paper's (§5)",
            &["Re (1/s)", "Im (rad/s)", "ω (rad/s)", "ζ", "mode", "paper"],
            &rows,
        );
        p.push(&t);
        let zeros: Vec<Vec<String>> = l
            .zeros
            .elevator_to_gamma
            .iter()
            .map(|z| vec![num(z.re, 4), num(z.im, 4), z.right_half_plane.to_string()])
            .collect();
        let t = table(
            "zeros",
            "Transmission zeros from δe to γ (the paper: a right-half-plane zero, value not given)",
            &["Re (1/s)", "Im (rad/s)", "right half plane"],
            &zeros,
        );
        p.push(&t);
        p.push(
            "<p id=\"pole-differences\">Why the default vehicle's poles differ from the paper's. \
             <b>Aeroelastic damping</b>: ζ = 0.02 is the vehicle file's structural damping \
             (Bolender–Doman's value); the paper's −0.87 at 19.6 rad/s is ζ ≈ 0.044, not \
             stated (set <code>structure.damping = 0.042</code> for its pole). \
             <b>Short period</b>: 13–19 % smaller; its square scales with \
             M<sub>α</sub>/I<sub>yy</sub>, and I<sub>yy</sub> comes from the same uniform mass \
             distribution as the beam (mL²/12) while the paper's mass, c.g. and inertia are not \
             published. <b>Altitude mode</b>: a slow divergence here (time to double about 17 \
             min) where the paper's is stable: the engine's thrust and its external nozzle's \
             lift scale with the freestream pressure differently from the airframe's lift. \
             <b>Phugoid</b>: nearly undamped in both.</p>",
        );
    }
    let lifted = p
        .results
        .fig15
        .as_ref()
        .map_or_else(|| physics.to_string(), |pz| physics_words(&pz.physics));
    p.figure(
        "fig15",
        "fig15",
        "Fig. 15: rigid-body poles (×) and δe → γ zeros (○) at Mach 8 against altitude",
        "data/fig15/pole_zero.svg",
        &lifted,
    );
    p.figure(
        "fig16",
        "fig16",
        "Fig. 16: rigid-body poles (×) and δe → γ zeros (○) at 25 km against Mach",
        "data/fig16/pole_zero.svg",
        physics,
    );
    let t4 = sensitivity_table(
        "table4",
        "Table 4: mode sensitivity (participation factors) at Mach 8, 25 km (paper, states V, α, Q, γ, η, η̇: short period α 0.50, Q 0.50, η ≤ 0.0008; phugoid V 0.50, γ 0.50; aeroelastic η 0.50, η̇ 0.50)",
        p.results.linear.as_ref(),
    );
    p.push(&t4);
    let t5 = sensitivity_table(
        "table5",
        "Table 5: mode sensitivity with the first bending mode at 2 Hz (paper: α, Q, η, η̇ about 0.25 each in both the short period and the aeroelastic mode — not reproduced here, where they stay apart)",
        p.results.table5.as_ref(),
    );
    p.push(&t5);
}

/// The change of each parameter's quantities for a change of 1 % of `max(|p|, 0.01)`:
/// L/D, the unstable short-period pole and the RHP zero, `None` where not given.
pub fn influence(s: &PoleSensitivity) -> Vec<(&'static str, [Option<f64>; 3])> {
    let (sp, z) = (s.unstable_short_period(), s.right_half_plane_zero());
    s.parameters
        .iter()
        .zip(&s.trim.parameters)
        .map(|(r, t)| {
            let one = 0.01 * r.value.abs().max(1e-2);
            let pole = sp.and_then(|i| r.poles.as_ref().map(|d| d[i].dre));
            let zero = z.and_then(|i| r.zeros.as_ref().map(|d| d[i].dre));
            (
                r.key,
                [t.lift_to_drag, pole, zero].map(|v| v.map(|v| v * one)),
            )
        })
        .collect()
}

/// The ten parameters of largest |effect| on quantity `q` of [`influence`], largest first.
pub fn top_ten(rows: &[(&'static str, [Option<f64>; 3])], q: usize) -> Vec<(&'static str, f64)> {
    let mut v: Vec<(&'static str, f64)> = rows
        .iter()
        .filter_map(|(k, e)| e[q].map(|e| (*k, e)))
        .collect();
    v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then(a.0.cmp(b.0)));
    v.truncate(10);
    v
}

fn sensitivity_section(p: &mut Page<'_>) {
    p.push("<h2 id=\"sensitivity\">Geometric sensitivities and a design step</h2>");
    let Some((s, step)) = &p.results.sensitivity else {
        p.push(&missing("influence", "the geometric sensitivities"));
        return;
    };
    let t = &s.trim;
    let intro = format!(
        "<p>Exact derivatives with respect to every parameter of the vehicle file at the Mach {} / {} m trim \
         (docs/sensitivity.md): the trim by the implicit-function theorem, the poles from their eigenvectors, \
         the δe → γ zeros from the Rosenbrock null vectors. Command: <code>{}</code></p>",
        num(t.mach, 1),
        num(t.altitude_m, 0),
        esc(&p.command("sensitivity"))
    );
    p.push(&intro);
    let rows = influence(s);
    let tops: Vec<Vec<(&str, f64)>> = (0..3).map(|q| top_ten(&rows, q)).collect();
    let n = tops.iter().map(Vec::len).max().unwrap_or(0);
    let cell = |q: usize, i: usize| -> [String; 2] {
        tops[q].get(i).map_or_else(
            || ["–".into(), "–".into()],
            |(k, e)| [format!("<code>{}</code>", esc(k)), num(*e, 4)],
        )
    };
    let table_rows: Vec<Vec<String>> = (0..n)
        .map(|i| {
            let mut row = vec![(i + 1).to_string()];
            for q in 0..3 {
                row.extend(cell(q, i));
            }
            row
        })
        .collect();
    let (sp, z) = (s.unstable_short_period(), s.right_half_plane_zero());
    let caption = format!(
        "The ten most influential parameters: the change for +1 % of each (of 0.01 where it is 0) — \
         trimmed L/D {}, the unstable short-period pole {} 1/s, the δe → γ RHP zero {} 1/s",
        num(t.lift_to_drag, 4),
        opt(sp.map(|i| s.poles[i].re), 4),
        opt(z.map(|i| s.zeros[i].re), 4)
    );
    let tt = table(
        "influence",
        &caption,
        &[
            "rank",
            "parameter",
            "Δ(L/D)",
            "parameter",
            "Δ pole (1/s)",
            "parameter",
            "Δ zero (1/s)",
        ],
        &table_rows,
    );
    p.push(&tt);
    let points: Vec<Vec<String>> = [
        ("before", &step.before),
        ("first-order prediction", &step.predicted),
        ("after: moved, trimmed and analysed again", &step.after),
    ]
    .iter()
    .map(|(name, d)| {
        vec![
            num(d.lift_to_drag, 4),
            num(d.unstable_pole_per_s, 4),
            num(d.rhp_zero_per_s, 4),
            num(d.ratio, 4),
            esc(name),
        ]
    })
    .collect();
    let caption = format!(
        "One gradient step of the free shape parameters (the largest change {} %) raising trimmed L/D, \
         the RHP zero held at ≥ {} × the unstable pole{}",
        num(100.0 * step.step, 1),
        num(step.min_ratio, 1),
        if step.projected {
            " (the gradient projected to hold it)"
        } else {
            " (not binding: the step raises the ratio too)"
        }
    );
    let ts = table(
        "design-step",
        &caption,
        &[
            "L/D",
            "pole (1/s)",
            "RHP zero (1/s)",
            "zero / pole",
            "design",
        ],
        &points,
    );
    p.push(&ts);
    let moves: Vec<Vec<String>> = step
        .moves
        .iter()
        .map(|m| {
            vec![
                num(m.from, 5),
                num(m.to, 5),
                num(100.0 * (m.to - m.from) / m.from.abs().max(1e-2), 3),
                format!("<code>{}</code> ({})", esc(m.key), esc(m.unit)),
            ]
        })
        .collect();
    let tm = table(
        "design-moves",
        "The step's moves",
        &["from", "to", "change (%)", "parameter"],
        &moves,
    );
    p.push(&tm);
}

fn timing_section(p: &mut Page<'_>) {
    let rows: Vec<Vec<String>> = p
        .stages
        .iter()
        .map(|o| {
            vec![
                esc(o.title),
                format!("{:.2}", o.seconds),
                match (o.ok, o.over_budget) {
                    (true, false) => "ok".into(),
                    (true, true) => format!(
                        "<span class=\"fail\">ok, over its {:.0} s budget</span>",
                        super::STAGE_BUDGET_S
                    ),
                    (false, _) => "<span class=\"fail\">failed</span>".into(),
                },
            ]
        })
        .collect();
    let total: f64 = p.stages.iter().map(|o| o.seconds).sum();
    p.push("<h2 id=\"timing-section\">Timing</h2>");
    let t = table(
        "timing",
        &format!("Stages and their wall-clock seconds (total {total:.2} s)"),
        &["stage", "seconds", "status"],
        &rows,
    );
    p.push(&t);
}

fn design_point_section(p: &mut Page<'_>) {
    p.push("<h2 id=\"design-point-section\">Design point for control</h2>");
    let (Some(o), Some(l)) = (&p.results.open_loop, &p.results.linear) else {
        p.push(&missing("design-point", "the design point"));
        return;
    };
    let t = &l.trim;
    let d = &o.design_point;
    let rows = vec![
        vec!["Mach".into(), num(t.mach, 2)],
        vec!["altitude (m)".into(), format!("{:.0}", t.altitude)],
        vec!["V (m/s)".into(), num(d.speed_m_s, 2)],
        vec!["q (Pa)".into(), format!("{:.0}", d.dynamic_pressure_pa)],
        vec!["α (deg)".into(), num(t.alpha.to_degrees(), 4)],
        vec!["δe (deg)".into(), num(t.elevator.to_degrees(), 4)],
        vec!["δT".into(), num(t.fer, 4)],
        vec![
            "η".into(),
            t.eta
                .iter()
                .map(|&e| num(e, 4))
                .collect::<Vec<_>>()
                .join(", "),
        ],
        vec!["L/D".into(), num(d.lift_to_drag, 3)],
    ];
    let table_html = table(
        "design-point",
        "Trimmed level cruise at the design point (full physics)",
        &["quantity", "value"],
        &rows,
    );
    p.push(&table_html);
    let rows: Vec<Vec<String>> = d
        .margins
        .iter()
        .map(|m| {
            vec![
                esc(m.quantity),
                num(m.value, 4),
                num(m.limit, 4),
                num(m.margin, 4),
                esc(m.kind),
            ]
        })
        .collect();
    let t = table(
        "margins",
        "Margins to every limit at the design point",
        &["quantity", "at trim", "limit", "margin", "limit of"],
        &rows,
    );
    p.push(&t);
}

fn open_loop_section(p: &mut Page<'_>, physics: &str) {
    p.push("<h2 id=\"open-loop\">Open loop: transfer functions, frequency and time responses</h2>");
    let Some(o) = &p.results.open_loop else {
        p.push(&missing("transfer-functions", "the open-loop study"));
        return;
    };
    let rows: Vec<Vec<String>> = o
        .transfer_functions
        .iter()
        .map(|tf| {
            vec![
                format!("{} → {}", esc(tf.input), esc(tf.output)),
                num(tf.gain, 4),
                esc(&factored(tf)),
            ]
        })
        .collect();
    let t = table(
        "transfer-functions",
        "Factored transfer functions of the linear model at the design point (SI: rad, m/s; k the high-frequency gain)",
        &["channel", "k", "G(s)"],
        &rows,
    );
    p.push(&t);
    let lim = &o.limits;
    let mut s = String::from(
        "<div id=\"open-loop-summary\"><p><b>Limits of feedback</b> (Skogestad & Postlethwaite 2005, §5.9):</p><ul>",
    );
    for u in &lim.unstable {
        s += &format!(
            "<li>unstable {} pole {}: time to double {} s</li>",
            esc(u.kind),
            num(u.re, 4),
            num(u.time_to_double_s, 3)
        );
    }
    for b in &lim.pairs {
        s += &format!(
            "<li>δe → γ: RHP zero {} with the {} pole {}: peak sensitivity ‖S‖∞ ≥ |z + p|/|z − p| = {}</li>",
            num(b.zero, 4),
            esc(b.kind),
            num(b.pole, 4),
            num(b.bound, 3)
        );
    }
    if let Some(r) = lim.zero_over_pole {
        s += &format!(
            "<li>fastest RHP zero over fastest unstable pole: {} (a loop needs bandwidth above the pole and below the zero)</li>",
            num(r, 3)
        );
    }
    if let Some(r) = lim.bending_separation {
        s += &format!(
            "<li>first bending frequency over the short period's: {} — the bending mode shows as the resonance in the Bode diagrams</li>",
            num(r, 3)
        );
    }
    s.push_str("</ul></div>");
    p.push(&s);
    for (id, file, caption) in [
        (
            "bode-magnitude",
            "data/open_loop/bode_magnitude.svg",
            "Bode magnitude of δe → Q and δe → γ",
        ),
        (
            "bode-phase",
            "data/open_loop/bode_phase.svg",
            "Bode phase of δe → Q and δe → γ",
        ),
        (
            "step-elevator",
            "data/open_loop/step_elevator.svg",
            "Open-loop response to an elevator step",
        ),
        (
            "doublet-elevator",
            "data/open_loop/doublet_elevator.svg",
            "Open-loop response to an elevator doublet",
        ),
        (
            "step-fer",
            "data/open_loop/step_fer.svg",
            "Open-loop response to a fuel step",
        ),
    ] {
        p.figure(id, "linearize", caption, file, physics);
    }
}

fn db(x: Option<f64>) -> String {
    x.map_or("∞".into(), |v| format!("{v:+.2} dB"))
}

fn control_section(p: &mut Page<'_>, physics: &str) {
    p.push(
        "<h2 id=\"control\">Flight control: LQR, margins, closed loop, schedule, robustness</h2>",
    );
    let Some(c) = &p.results.control else {
        p.push(&missing("control-margins", "the control design"));
        return;
    };
    let d = &c.design;
    p.push(&format!(
        "<p>LQR with integral action on V and h at the design point (Bryson's weights, bending \
         modes residualised in the design model), implemented on the flexible vehicle through its \
         actuators, an IMU at the vehicle file's station and a structural notch at {} rad/s \
         (docs/control.md). With the notch the loop is <b>{}</b> (least bending damping {}); \
         without it, the same gains give <b>{}</b> (bending damping {}).</p>",
        opt(d.notch.map(|n| n.frequency_rad_s), 4),
        if d.with_notch.stable {
            "stable"
        } else {
            "unstable"
        },
        opt(d.with_notch.bending_damping, 4),
        if d.without_notch.stable {
            "a stable loop"
        } else {
            "an unstable loop"
        },
        opt(d.without_notch.bending_damping, 4),
    ));
    let rows: Vec<Vec<String>> = d
        .margins
        .iter()
        .map(|m| {
            let g = &m.margins;
            let (lo, hi) = g.disk_gain_margin_db;
            vec![
                esc(m.input),
                g.gain_margin_lower_db
                    .map_or("none".into(), |v| format!("{v:+.2} dB")),
                db(g.gain_margin_upper_db),
                opt(g.phase_margin_deg, 4),
                opt(g.phase_margin_rad_s, 4),
                num(g.disk_margin, 4),
                format!(
                    "{} … {}",
                    lo.map_or("−∞".into(), |v| format!("{v:+.2}")),
                    hi.map_or("∞".into(), |v| format!("{v:+.2}"))
                ),
                num(g.disk_phase_margin_deg, 4),
            ]
        })
        .collect();
    let t = table(
        "control-margins",
        "Loop-at-a-time margins at the plant inputs (the other loop closed); guideline 6 dB and 45° (MIL-F-9490D)",
        &[
            "input",
            "lower GM",
            "upper GM",
            "PM (deg)",
            "at (rad/s)",
            "disk α",
            "disk gain (dB)",
            "disk phase (±deg)",
        ],
        &rows,
    );
    p.push(&t);
    let rows: Vec<Vec<String>> = d
        .closed_loop_poles
        .iter()
        .filter(|q| q.im >= 0.0)
        .map(|q| {
            vec![
                num(q.re, 4),
                num(q.im, 4),
                num(q.omega_rad_s, 4),
                num(q.damping, 4),
                esc(q.part),
            ]
        })
        .collect();
    let t = table(
        "control-poles",
        "Closed-loop poles (upper half plane): flexible plant, actuators, notch filters, integrators",
        &["Re (1/s)", "Im (rad/s)", "ω (rad/s)", "ζ", "part"],
        &rows,
    );
    p.push(&t);
    for (id, file, caption) in [
        (
            "loop-magnitude",
            "data/control/loop_magnitude.svg",
            "Loop transfer magnitude at δe and δT",
        ),
        (
            "loop-phase",
            "data/control/loop_phase.svg",
            "Loop transfer phase at δe and δT",
        ),
    ] {
        p.figure(id, "control", caption, file, physics);
    }
    let flights: Vec<&ahv::study::control::FlyResult> = [&p.results.control, &p.results.climb]
        .into_iter()
        .flatten()
        .collect();
    let rows: Vec<Vec<String>> = flights
        .iter()
        .flat_map(|f| {
            f.tracking.iter().filter(|t| t.step != 0.0).map(move |t| {
                vec![
                    format!("{} {:+}", esc(t.quantity), t.step),
                    opt(t.settling_time_s, 4),
                    num(t.overshoot, 3),
                    num(t.final_error, 3),
                    num(f.elevator_peak_deg, 3),
                    num(f.elevator_rate_peak_deg_s, 3),
                    format!("{} – {}", num(f.fer_range.0, 4), num(f.fer_range.1, 4)),
                    format!("{} ({})", num(f.bending_peak, 3), num(f.bending_final, 3)),
                ]
            })
        })
        .collect();
    let t = table(
        "control-steps",
        "Steps flown on the nonlinear flexible vehicle (inviscid, actuator limits on): settling to 2 % of the step",
        &[
            "command",
            "settling (s)",
            "overshoot (%)",
            "final error",
            "|δe| peak (deg)",
            "|δė| peak (deg/s)",
            "δT range",
            "|Δη₁| peak (last 10 %)",
        ],
        &rows,
    );
    p.push(&t);
    let flight_physics = physics_words(&c.design.physics);
    for (id, stage, file, caption) in [
        (
            "control-speed",
            "control",
            "data/control/speed.svg",
            "Speed step flown on the nonlinear flexible vehicle",
        ),
        (
            "control-climb",
            "climb",
            "data/control/climb.svg",
            "Altitude step flown on the nonlinear flexible vehicle",
        ),
    ] {
        p.figure(id, stage, caption, file, &flight_physics);
    }
    match &p.results.schedule {
        Some(s) => {
            let stable = s.nodes.iter().filter(|n| n.stable == Some(true)).count();
            let checked = s.frozen.iter().filter(|f| f.stable.is_some()).count();
            let held = s.frozen.iter().filter(|f| f.stable == Some(true)).count();
            let worst = s.most_unstable.map_or(String::new(), |(m, h, q)| {
                format!(
                    " The most unstable node is Mach {m} at {} km (short-period pole {}).",
                    h / 1000.0,
                    num(q, 4)
                )
            });
            p.push(&format!(
                "<p id=\"control-schedule\">Gain schedule: {stable} of {} nodes designed and stable; the interpolated \
                 schedule frozen at {checked} cell centres is stable at {held}.{worst}</p>",
                s.nodes.len()
            ));
            p.figure(
                "schedule-margins",
                "schedule",
                "Elevator-loop phase margin over the schedule",
                "data/control/schedule_margins.svg",
                physics,
            );
        }
        None => p.push(&missing("control-schedule", "the gain schedule")),
    }
    match &p.results.robustness {
        Some(m) => p.push(&format!(
            "<p id=\"control-robustness\">Monte Carlo of the nominal loop over {} vehicles (mass, I_yy, E, ζ, C_L, C_D, C_m \
             and engine forces uniform ±10 %, c.g. ±1 % L; seed {}): {} % trim within the limits and {} % are also \
             stable; least bending damping {}. <code>{}</code></p>",
            m.samples,
            m.seed,
            num(100.0 * m.trimmed_fraction, 4),
            num(100.0 * m.stable_fraction, 4),
            opt(m.worst_bending_damping, 3),
            esc(&p.command("robustness")),
        )),
        None => p.push(&missing("control-robustness", "the Monte Carlo")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_formulas_show_their_leading_terms() {
        let f = "C_L = 1.0e-2 + 2.0e-3·α − 3.0e-4·Ma + 4.0·δe − 5.0·η";
        assert_eq!(
            leading_terms(f, 3),
            "C_L = 1.0e-2 + 2.0e-3·α − 3.0e-4·Ma … (2 more terms: data/fit.json)"
        );
        assert_eq!(leading_terms(f, 9), f);
    }

    #[test]
    fn table_1_says_what_each_parameter_means() {
        let c = comments("[body]\nL = 30.48   # body length (Table 1)\n# a note\nW = 9.1\n");
        assert_eq!(
            c,
            [(("body".into(), "L".into()), "body length (Table 1)".into())]
        );
        let t = inputs_table(ahv::description::DEFAULT_TOML);
        assert!(t.contains("<td>L_WR</td><td>8.9369</td><td>root chord (Table 1)</td>"));
    }

    /// A stage past its budget is marked on the timing table, one within it is not.
    #[test]
    fn a_stage_over_its_budget_is_marked() {
        let stage = |id, seconds: f64| Stage {
            id,
            title: id,
            command: String::new(),
            seconds,
            over_budget: seconds > super::super::STAGE_BUDGET_S,
            ok: true,
            error: None,
        };
        let stages = [stage("quick", 1.0), stage("slow", 200.0)];
        let results = Results::default();
        let mut p = Page {
            results: &results,
            stages: &stages,
            files: &[],
            html: String::new(),
        };
        timing_section(&mut p);
        assert_eq!(
            p.html.matches("over its 120 s budget").count(),
            1,
            "{}",
            p.html
        );
    }
}
