use super::*;
use crate::description::Description;

fn default_geometry() -> Geometry {
    Geometry::new(&Description::default_vehicle()).unwrap()
}

#[test]
fn the_default_vehicle_is_closed_and_outward() {
    let g = default_geometry();
    let c = g.mesh.check();
    assert!(c.is_valid(), "{c:?}");
    // Every panel's normal is a unit vector and every area positive.
    let p = &g.mesh.panels;
    for i in 0..p.len() {
        let n2 = p.nx[i].powi(2) + p.ny[i].powi(2) + p.nz[i].powi(2);
        assert!((n2 - 1.0).abs() < 1e-12 && p.area[i] > 0.0);
    }
}

#[test]
fn every_component_is_present_and_tagged_where_expected() {
    let g = default_geometry();
    let p = &g.mesh.panels;
    let f = g.flow_path;
    for c in Component::ALL.iter().filter(|c| **c != Component::UserMesh) {
        assert!(p.component.contains(c), "{c:?} missing");
    }
    for i in 0..p.len() {
        match p.component[i] {
            Component::EngineInlet => {
                assert!((p.cx[i] - f.cowl_lip_x).abs() < 1e-12 && p.nx[i] < -0.999)
            }
            Component::EngineExit => assert!((p.cx[i] - f.exit_x).abs() < 1e-12 && p.nx[i] > 0.999),
            Component::Base => assert!(p.nx[i] > 0.999),
            Component::UpperSurface => assert!(p.nz[i] > 0.9),
            Component::Side => assert!(p.ny[i].abs() > 0.999),
            Component::Nozzle => assert!(p.cx[i] > f.exit_x && p.cy[i].abs() < 0.5 * f.width),
            Component::Forebody if p.cx[i] < f.cowl_lip_x => assert!(p.nz[i] < -0.99),
            _ => {}
        }
    }
}

#[test]
fn volume_and_areas_match_the_profile() {
    let d = Description::default_vehicle();
    let g = Geometry::new(&d).unwrap();
    let props = g.mesh.properties();
    // Body side-profile area times width, by the trapezoidal rule on the exact outline,
    // plus the nacelle box; wings and elevators add their thin diamond volumes.
    let p = &g.profile;
    let n = 20_000;
    let mut side = 0.0;
    for i in 0..n {
        let x = p.length * (i as f64 + 0.5) / n as f64;
        side += (p.upper_z(x) - p.bottom_z(x)) * p.length / n as f64;
    }
    let nacelle: f64 = (0..n)
        .map(|i| {
            let x = p.x_lip + (p.x_exit - p.x_lip) * (i as f64 + 0.5) / n as f64;
            (p.bottom_z(x) - p.cowl_z) * (p.x_exit - p.x_lip) / n as f64
        })
        .sum::<f64>()
        * p.engine_width;
    let wings = 2.0
        * 0.5
        * d.wing.c_w
        * d.wing.l_ws
        * (d.wing.l_wr.powi(2) + d.wing.l_wr * d.wing.l_wt + d.wing.l_wt.powi(2))
        / 3.0;
    let elevators = 2.0 * 0.5 * d.elevator.thickness * d.elevator.chord.powi(2) * d.elevator.span;
    let expected = side * p.width + nacelle + wings + elevators;
    assert!(
        (props.volume / expected - 1.0).abs() < 2e-3,
        "{} vs {expected}",
        props.volume
    );
    // Planform: body L·W, two trapezoidal wings, two elevators.
    let planform = p.length * p.width
        + d.wing.l_ws * (d.wing.l_wr + d.wing.l_wt)
        + 2.0 * d.elevator.chord * d.elevator.span;
    // 1e-6: Table 1's trailing edge is 1e-5 m off straight and is snapped to straight.
    assert!(
        (props.planform_area / planform - 1.0).abs() < 1e-6,
        "{} vs {planform}",
        props.planform_area
    );
    assert!((props.bbox_max[0] - (p.length + d.elevator.chord)).abs() < 1e-12);
    assert!((props.bbox_max[1] - (0.5 * p.width + d.wing.l_ws)).abs() < 1e-12);
    assert!((props.bbox_min[2] - p.cowl_z).abs() < 1e-12);
}

#[test]
fn elevator_deflection_rotates_in_place_and_back() {
    let mut g = default_geometry();
    let before = g.mesh.clone();
    let ptr = g.mesh.panels.nx.as_ptr();
    g.set_elevator(10f64.to_radians());
    assert_eq!(ptr, g.mesh.panels.nx.as_ptr(), "re-allocated");
    let r = g.elevator_panels();
    // Trailing edge down: n′x = nx cos δe + nz sin δe, so the upper surface faces aft.
    let (s, c) = 10f64.to_radians().sin_cos();
    for i in r.clone() {
        let (n, m) = (&before.panels, &g.mesh.panels);
        assert!((m.nx[i] - (c * n.nx[i] + s * n.nz[i])).abs() < 1e-12);
        assert!((m.nz[i] - (c * n.nz[i] - s * n.nx[i])).abs() < 1e-12);
    }
    assert!(g.mesh.check().is_valid());
    // Body panels untouched.
    assert_eq!(g.mesh.panels.nz[..r.start], before.panels.nz[..r.start]);
    g.set_elevator(0.0);
    for i in r {
        assert!((g.mesh.panels.cz[i] - before.panels.cz[i]).abs() < 1e-12);
    }
}

#[test]
fn mesh_resolution_scales_the_panel_count() {
    let mut d = Description::default_vehicle();
    let coarse = Geometry::new(&d).unwrap().mesh.panels.len();
    d.mesh.stations *= 2;
    d.mesh.body_span_points *= 2;
    d.mesh.wing_span_points *= 2;
    let fine = Geometry::new(&d).unwrap().mesh.panels.len();
    assert!(fine > 3 * coarse && fine < 5 * coarse, "{coarse} → {fine}");
}

mod random_vehicles {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 40,
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Any valid parameter set gives a closed, outward mesh whose planform matches its
        /// parameters.
        #[test]
        fn random_valid_vehicles_give_closed_outward_meshes(
            l in 15.0..45.0_f64, w in 4.0..14.0_f64, we_frac in 0.3..1.0_f64,
            h in 2.0..5.0_f64, ye_frac in 0.5..0.85_f64, d1f in 1.0..8.0_f64,
            x1e in 0.2..0.4_f64, x1f_gap in 0.0..0.2_f64, len_e in 0.2..0.35_f64,
            xn_gap in 0.0..0.1_f64, don in 1.0..12.0_f64,
            wr in 0.15..0.35_f64, taper in 0.2..1.0_f64, sweep in 30.0..70.0_f64,
            span_frac in 0.1..0.5_f64, cw in 0.01..0.08_f64, zf in 0.3..0.7_f64,
            stations in 10..80_usize, nb in 2..10_usize, nw in 2..10_usize,
        ) {
            let mut d = Description::default_vehicle();
            let b = &mut d.body;
            b.l = l; b.w = w; b.w_e = we_frac * w; b.h = h; b.y_e = -ye_frac * h;
            b.d_1f = d1f; b.x_1e = x1e; b.x_1f = x1e + x1f_gap; b.x_2e = x1e + len_e;
            b.x_n = (b.x_2e + xn_gap).min(0.95); b.d_on = don;
            b.x_1f = b.x_1f.min(b.x_2e);
            let g = &mut d.wing;
            g.l_wr = wr * l; g.l_wt = taper * g.l_wr; g.t_s = sweep;
            // The span that keeps the trailing edge straight or swept forward.
            let max_span = (g.l_wr - g.l_wt) / sweep.to_radians().tan();
            g.l_ws = (span_frac * w).min(max_span).max(1e-3 * l);
            g.c_w = cw; g.z_fraction = zf;
            d.mesh.stations = stations; d.mesh.body_span_points = nb; d.mesh.wing_span_points = nw;
            let (wr_m, wt_m, ws_m) = (g.l_wr, g.l_wt, g.l_ws);
            // Valid ranges and a consistent outline: then the mesh must build.
            prop_assume!(d.validate().is_ok() && crate::geometry::profile::Profile::new(&d).is_ok());
            // The engine's contraction must leave a diverging nozzle for this outline.
            if let Err(crate::Error::InvalidVehicle { key: "engine.internal_contraction", .. }) =
                Geometry::new(&d)
            {
                return Ok(());
            }
            let geom = Geometry::new(&d).unwrap();
            let c = geom.mesh.check();
            prop_assert!(c.is_valid(), "{:?}", c);
            let props = geom.mesh.properties();
            let planform = l * w + ws_m * (wr_m + wt_m) + 2.0 * d.elevator.chord * d.elevator.span;
            // 1e-6: a trailing edge within 1e-4 of the root chord of straight is snapped.
            prop_assert!((props.planform_area / planform - 1.0).abs() < 1e-6);
        }
    }
}

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Valid means usable: a vehicle scaled anywhere in the range the file accepts, with
    /// wings and elevators down to the thinnest allowed, meshes closed and outward with
    /// every derived quantity finite.
    #[test]
    fn valid_vehicles_at_the_extremes_mesh_closed_and_finite(
        u in -1.5..1.45_f64, cw in 1e-4..0.2_f64, te in 1e-4..0.2_f64, thin in 0..3_u8,
    ) {
        let k = 10f64.powf(u);
        let mut d = Description::default_vehicle();
        let b = &mut d.body;
        b.l *= k; b.w *= k; b.h *= k; b.w_e *= k; b.y_e *= k;
        let g = &mut d.wing;
        g.l_wr *= k; g.l_wt *= k; g.l_ws *= k;
        g.c_w = if thin == 0 { 1e-4 } else { cw };
        d.elevator.chord *= k; d.elevator.span *= k;
        d.elevator.thickness = if thin == 1 { 1e-4 } else { te };
        d.reference.area *= k * k; d.reference.chord *= k;
        d.mass.mass = (d.mass.mass * k.powi(3)).clamp(1.0, 1e8);
        prop_assume!(d.validate().is_ok());
        let geom = match Geometry::new(&d) {
            Ok(g) => g,
            // A typed refusal (e.g. the engine's contraction for this outline) is fine.
            Err(e) => { prop_assert!(!e.to_string().contains("defect"), "{e}"); return Ok(()); }
        };
        let c = geom.mesh.check();
        prop_assert!(c.is_valid(), "scale {k}: {c:?}");
        let p = geom.mesh.properties();
        prop_assert!(p.volume.is_finite() && p.volume > 0.0 && p.planform_area.is_finite());
        prop_assert!(geom.mesh.panels.area.iter().all(|a| a.is_finite() && *a > 0.0));
    }
}

/// The panel estimate bounds the count from above, not far above, and a mesh whose factors
/// each pass but whose product is 10⁹ panels is refused before it is built.
#[test]
fn panel_estimate_bounds_the_mesh() {
    let mut d = Description::default_vehicle();
    for (s, nb, nw, ne) in [
        (60, 8, 8, 6),
        (4, 2, 2, 2),
        (200, 3, 20, 12),
        (30, 40, 2, 30),
    ] {
        d.mesh.stations = s;
        d.mesh.body_span_points = nb;
        d.mesh.wing_span_points = nw;
        d.mesh.elevator_points = ne;
        let n = Geometry::new(&d).expect("valid").mesh.panels.len() as f64;
        let e = d.mesh.estimated_panels();
        assert!(
            n <= e && e <= 4.0 * n,
            "{s} {nb} {nw} {ne}: {n} panels, estimate {e}"
        );
    }
    d.mesh.stations = 20_000;
    d.mesh.body_span_points = 2_000;
    d.mesh.wing_span_points = 2_000;
    let err = Geometry::new(&d).expect_err("too many panels").to_string();
    assert!(
        err.contains("estimated panels") && err.contains("4000000"),
        "{err}"
    );
}

/// A wing edge a hair from another break point: merged (within 1e-9 L) it is moved onto
/// it, so that the merged station does not carry a wing a hair short of its end (a
/// paper-thin fin out to the next station, whose faces the check calls degenerate); apart
/// (up to 1e-5 L) it leaves a sliver of stations, exact and closed. Found by the
/// `geometry_closed` fuzz target: a trailing edge 10⁻¹¹ L behind the nozzle exit left four
/// degenerate faces in a mesh whose file `vehicle check` called valid; a 0.9 m tip chord
/// whose ridge stood 0.7 mm from another station, two slivers the old check (area against
/// the bounding box) called degenerate.
#[test]
fn wing_edges_a_hair_from_a_break_point_mesh_closed() {
    let mut d = Description::default_vehicle();
    for stations in [20, 60] {
        d.mesh.stations = stations;
        d.wing.x_te = d.body.x_2e;
        let exact = Geometry::new(&d)
            .expect("valid")
            .mesh
            .properties()
            .total_area;
        for offset in [1e-13, 1e-11, 1e-10, 1e-8, 1e-7, 5e-6, -1e-9, -1e-12] {
            d.wing.x_te = d.body.x_2e + offset;
            let g = Geometry::new(&d).expect("valid");
            let c = g.mesh.check();
            assert!(
                c.is_valid(),
                "{stations} stations, x_te X_2E + {offset}: {c:?}"
            );
            crate::study::geometry::check(&d).expect("valid");
            // No phantom fin: the wetted area moves by the offset's order only.
            let area = g.mesh.properties().total_area;
            assert!(
                (area - exact).abs() < 1e-3 * exact.max(1.0) * (offset.abs() * 1e4).max(1e-3),
                "{offset}: {area} against {exact}"
            );
        }
    }
    // The wing root leading edge on the cowl lip, typed in decimals: 1.8e-15 m apart.
    d.wing.x_te = 1.0;
    d.wing.l_wr = 21.1074;
    let g = Geometry::new(&d).expect("valid");
    assert!(g.mesh.check().is_valid(), "{:?}", g.mesh.check());
}
