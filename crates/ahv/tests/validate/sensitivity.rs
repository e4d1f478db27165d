//! Mesh sensitivities against PySAGAS: hypervehicle's parametric wedge, its vertex
//! sensitivities, and PySAGAS's oblique-shock / Prandtl–Meyer (OPM) solution and
//! sensitivities at Mach 6, α = 3° (`tests/data/pysagas_wedge/generate.py`).

use ahv::aero::{AeroModel, DahlemBuckK, Reference};
use ahv::description::PressureMethod;
use ahv::geometry::stl::read_stl;
use ahv::study::sensitivity::mesh::{MeshSensitivityRequest, VertexSensitivities};

const STL: &[u8] = include_bytes!("../data/pysagas_wedge/wedge.stl");
const CSV: &str = include_str!("../data/pysagas_wedge/wedge_sensitivity.csv");
const REFERENCE: &str = include_str!("../data/pysagas_wedge/reference.json");

/// The methods coincide — ahv's tangent wedge is the exact oblique shock of the panel's
/// inclination to the freestream, its Prandtl–Meyer the exact expansion from the
/// freestream, as PySAGAS's OPM — and every face of the thin wedge is within both (no
/// detachment, no expansion past PySAGAS's −20° cut-off).
///
/// - C_L, C_D, C_m agree with PySAGAS's to 10⁻⁷ (measured ≤ 1.2·10⁻⁸: its shock solve).
/// - Every derivative agrees with central differences of PySAGAS's own coefficients on
///   wedges rebuilt at p ± 10⁻³ p to 10⁻⁴ (the float32 STL's coordinates limit those
///   differences to about 10⁻⁵).
/// - PySAGAS's own sensitivities agree for the span (a pure scaling: measured ≤ 3.5·10⁻⁸),
///   and not for thickness and chord, where they are off its own central differences by
///   16–133 %: what changes the panels' inclination. They are recorded in the reference, not
///   matched.
#[test]
fn validate_mesh_sensitivities_against_pysagas_on_its_parametric_wedge() {
    let mesh = read_stl(STL).unwrap();
    let model = AeroModel::from_mesh(
        &mesh,
        |_| {
            (
                PressureMethod::TangentWedge,
                PressureMethod::PrandtlMeyer,
                DahlemBuckK::Newtonian,
            )
        },
        Reference {
            area: 1.0,
            length: 1.0,
            moment: [0.0; 3],
        },
    )
    .unwrap();
    let s = VertexSensitivities::from_csv(CSV, &mesh).unwrap();
    assert_eq!(s.parameters, ["thickness", "chord", "wingspan"]);
    let r: serde_json::Value = serde_json::from_str(REFERENCE).unwrap();
    let ours = MeshSensitivityRequest {
        mach: r["mach"].as_f64().unwrap(),
        alpha: r["alpha_deg"].as_f64().unwrap().to_radians(),
    }
    .run(&model, &mesh, &s)
    .unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let mut checks = vec![
        ("CL".to_string(), ours.cl, f(&r["CL"]), 1e-7),
        ("CD".to_string(), ours.cd, f(&r["CD"]), 1e-7),
        ("Cm".to_string(), ours.cm, f(&r["Cm"]), 1e-7),
    ];
    let central = &r["central_differences"]["parameters"];
    for p in &ours.parameters {
        for (c, value) in [("dCL", p.cl), ("dCD", p.cd), ("dCm", p.cm)] {
            let what = format!("{c}/d{}", p.name);
            checks.push((
                format!("{what} (central differences)"),
                value,
                f(&central[&p.name][c]),
                1e-4,
            ));
            if p.name == "wingspan" {
                checks.push((
                    format!("{what} (PySAGAS)"),
                    value,
                    f(&r["parameters"][&p.name][c]),
                    1e-6,
                ));
            }
        }
    }
    let failures: Vec<String> = checks
        .iter()
        .filter(|(_, o, t, tol)| (o / t - 1.0).abs() > *tol)
        .map(|(what, o, t, tol)| {
            format!(
                "{what}: ahv {o:e}, reference {t:e}, relative {:.1e} > {tol:.0e}",
                (o / t - 1.0).abs()
            )
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // PySAGAS's thickness and chord sensitivities are not its own coefficients' slopes.
    for name in ["thickness", "chord"] {
        let (theirs, slope) = (f(&r["parameters"][name]["dCL"]), f(&central[name]["dCL"]));
        assert!(
            (theirs / slope - 1.0).abs() > 0.1,
            "{name}: {theirs} {slope}"
        );
    }
}
