use super::*;
use crate::description::Description;
use num_dual::{Dual64, first_derivative};

fn model() -> (AeroModel, Description) {
    let d = Description::default_vehicle();
    (AeroModel::new(&Geometry::new(&d).unwrap(), &d), d)
}

/// The vehicle's mesh with the exact methods (tangent wedge, Prandtl–Meyer) everywhere and
/// `m`'s reference.
fn exact_methods(g: &Geometry, m: &AeroModel) -> AeroModel {
    AeroModel::from_mesh(
        &g.mesh,
        |_| {
            (
                PressureMethod::TangentWedge,
                PressureMethod::PrandtlMeyer,
                DahlemBuckK::Newtonian,
            )
        },
        m.reference(),
    )
    .unwrap()
}

#[test]
fn zero_sideslip_gives_no_side_force_roll_or_yaw() {
    let (m, _) = model();
    for alpha in [-5.0f64, 0.0, 4.0, 10.0] {
        let c = m
            .coefficients(&FlowCondition::new(8.0, alpha.to_radians(), 0.1), None)
            .unwrap();
        assert!(c.total.cy.abs() < 1e-12, "CY {}", c.total.cy);
        assert!(c.total.cl_roll.abs() < 1e-12 && c.total.cn_yaw.abs() < 1e-12);
    }
}

#[test]
fn lift_rises_with_alpha_and_the_breakdown_sums_to_the_total() {
    let (m, _) = model();
    let cl = |a: f64| {
        m.coefficients(&FlowCondition::new(8.0, a.to_radians(), 0.0), None)
            .unwrap()
    };
    let (lo, hi) = (cl(0.0), cl(6.0));
    assert!(hi.cl > lo.cl && hi.cd > lo.cd);
    let sum: f64 = hi.components.iter().map(|(_, f)| f.cn).sum();
    assert!((sum - hi.cn).abs() < 1e-12);
}

#[test]
fn coefficients_are_continuous_in_alpha_mach_and_elevator() {
    let (m, _) = model();
    let eval = |mach: f64, a: f64, e: f64| {
        m.coefficients(&FlowCondition::new(mach, a, e), None)
            .unwrap()
    };
    let base = eval(8.0, 0.03, 0.05);
    for (dm, da, de) in [(1e-7, 0.0, 0.0), (0.0, 1e-9, 0.0), (0.0, 0.0, 1e-9)] {
        let c = eval(8.0 + dm, 0.03 + da, 0.05 + de);
        for (a, b) in [(c.cl, base.cl), (c.cd, base.cd), (c.cm, base.cm)] {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
    }
}

#[test]
fn exact_derivatives_agree_with_central_differences() {
    let (m, _) = model();
    let h = 1e-6;
    let at = |a: f64, e: f64| {
        m.coefficients(&FlowCondition::new(8.0, a, e), None)
            .unwrap()
    };
    let (_, dcl_da) = first_derivative(
        |a: Dual64| {
            m.coefficients(
                &FlowCondition::new(Dual64::from(8.0), a, Dual64::from(0.05)),
                None,
            )
            .unwrap()
            .cl
        },
        0.04,
    );
    let fd = (at(0.04 + h, 0.05).cl - at(0.04 - h, 0.05).cl) / (2.0 * h);
    assert!((dcl_da / fd - 1.0).abs() < 1e-5, "{dcl_da} vs {fd}");
    let (_, dcm_de) = first_derivative(
        |e: Dual64| {
            m.coefficients(
                &FlowCondition::new(Dual64::from(8.0), Dual64::from(0.04), e),
                None,
            )
            .unwrap()
            .cm
        },
        0.05,
    );
    let fd = (at(0.04, 0.05 + h).cm - at(0.04, 0.05 - h).cm) / (2.0 * h);
    assert!((dcm_de / fd - 1.0).abs() < 1e-5, "{dcm_de} vs {fd}");
    // Trailing edge down pitches the nose down.
    assert!(dcm_de < 0.0);
}

#[test]
fn a_uniform_plunge_velocity_acts_like_a_change_of_alpha() {
    // w upward on every panel is air arriving from above: V_rel = V(cos α, 0, sin α) − (0, 0, w).
    let (m, _) = model();
    let g = Geometry::new(&Description::default_vehicle()).unwrap();
    let (v, w, alpha): (f64, f64, f64) = (2400.0, 24.0, 0.05);
    let velocity = vec![w; g.mesh.panels.len()];
    let mut c = FlowCondition::new(8.0, alpha, 0.0);
    c.speed = v;
    let plunging = m.coefficients(&c, Some(&velocity)).unwrap();
    let a_eff = (alpha.sin() - w / v).atan2(alpha.cos());
    let rotated = m
        .coefficients(&FlowCondition::new(8.0, a_eff, 0.0), None)
        .unwrap();
    // Body-axis coefficients equal those at α_eff (the freestream direction is the same).
    assert!((plunging.cn - rotated.cn).abs() < 1e-12 && (plunging.ca - rotated.ca).abs() < 1e-12);
}

#[test]
fn pressure_coefficients_cover_every_mesh_panel() {
    let (m, _) = model();
    let cp = m
        .pressure_coefficients(&FlowCondition::new(8.0, 0.05, 0.0))
        .unwrap();
    assert_eq!(cp.len(), m.mesh_panels);
    assert!(cp.iter().all(|c| c.is_finite()));
}

#[test]
fn the_batch_kernel_equals_the_generic_path() {
    let (m, d) = model();
    let g = Geometry::new(&d).unwrap();
    let velocity: Vec<f64> = (0..g.mesh.panels.len())
        .map(|i| ((i % 7) as f64 - 3.0) * 2.0)
        .collect();
    for (mach, a, e) in [
        (6.0, -0.08, -0.15),
        (8.0, 0.03, 0.05),
        (12.0, 0.17, 0.25),
        (25.0, 0.05, 0.0),
    ] {
        for w in [None, Some(velocity.as_slice())] {
            let mut c = FlowCondition::new(mach, a, e);
            c.speed = 2400.0;
            let slow = m.coefficients(&c, w).unwrap();
            let fast = m.evaluate(&c, w).unwrap();
            for (x, y) in [
                (fast.cl, slow.cl),
                (fast.cd, slow.cd),
                (fast.cm, slow.cm),
                (fast.total.cy, slow.total.cy),
            ] {
                assert!(
                    (x - y).abs() <= 1e-12 * slow.cl.abs().max(slow.cd.abs()),
                    "{x} vs {y} at M {mach}"
                );
            }
            assert_eq!(fast.components.len(), slow.components.len());
        }
    }
    // Every method through the kernel, on a user mesh of the vehicle.
    for wind in [
        PressureMethod::TangentWedge,
        PressureMethod::TangentConeEdwards,
        PressureMethod::Newtonian,
        PressureMethod::ModifiedNewtonian,
        PressureMethod::DahlemBuck,
        PressureMethod::TangentCone,
    ] {
        for lee in [
            PressureMethod::PrandtlMeyer,
            PressureMethod::ShockExpansion,
            PressureMethod::PrandtlMeyerFit,
            PressureMethod::Newtonian,
        ] {
            let r = Reference {
                area: 278.7,
                length: 30.48,
                moment: [16.0, 0.0, 0.0],
            };
            let um =
                AeroModel::from_mesh(&g.mesh, |_| (wind, lee, DahlemBuckK::Newtonian), r).unwrap();
            let c = FlowCondition::new(7.0, 0.1, 0.0);
            let (slow, fast) = (
                um.coefficients(&c, None).unwrap(),
                um.evaluate(&c, None).unwrap(),
            );
            assert!(
                (fast.cl - slow.cl).abs() < 1e-12 * slow.cl.abs(),
                "{wind:?}/{lee:?}"
            );
            assert!(
                (fast.cm - slow.cm).abs() < 1e-12 * slow.cd.abs(),
                "{wind:?}/{lee:?}"
            );
            assert_eq!(fast.detached_panels, slow.detached_panels);
        }
    }
}

mod viscous {
    use super::*;
    use crate::atmosphere::us76;
    use crate::thermal::{Freestream, ThermalModel};

    fn setup() -> (AeroModel, ThermalModel, Freestream<f64>) {
        let (m, d) = model();
        let a = us76(25_000.0).unwrap();
        let fs = Freestream {
            mach: 8.0,
            pressure: a.pressure,
            temperature: a.temperature,
        };
        (m, ThermalModel::from_description(&d).unwrap(), fs)
    }

    #[test]
    fn the_viscous_kernel_equals_the_generic_path() {
        use crate::thermal::{BoundaryLayer, Transition, ViscosityLaw, Wall};
        let (m, _, _) = setup();
        let d = Description::default_vehicle();
        let g = Geometry::new(&d).unwrap();
        let velocity: Vec<f64> = (0..g.mesh.panels.len())
            .map(|i| ((i % 7) as f64 - 3.0) * 2.0)
            .collect();
        let modes: Vec<Vec<f64>> = vec![
            (0..g.mesh.panels.len())
                .map(|i| (i as f64 * 0.01).sin())
                .collect(),
        ];
        let tw_mesh = exact_methods(&g, &m);
        let layers = [
            BoundaryLayer::default(),
            BoundaryLayer {
                viscosity: ViscosityLaw::Sutherland,
                transition: Transition::Reynolds(1e6),
                ..BoundaryLayer::default()
            },
            BoundaryLayer {
                transition: Transition::Laminar,
                ..BoundaryLayer::default()
            },
            BoundaryLayer {
                transition: Transition::Turbulent,
                ..BoundaryLayer::default()
            },
        ];
        let mut cases = 0;
        for (mach, h, a, e) in [
            (6.0, 22_000.0, -0.08, -0.15),
            (8.0, 25_000.0, 0.03, 0.05),
            (12.0, 30_000.0, 0.35, 0.25),
            (25.0, 40_000.0, 0.05, 0.0),
        ] {
            let air = us76(h).unwrap();
            let fs = Freestream {
                mach,
                pressure: air.pressure,
                temperature: air.temperature,
            };
            for (k, bl) in layers.iter().enumerate() {
                let walls = if k == 0 {
                    vec![Wall::Fixed(310.0), Wall::Radiative(0.8)]
                } else {
                    vec![Wall::Fixed(900.0)]
                };
                for wall in walls {
                    let thermal = ThermalModel::uniform(*bl, wall);
                    for (model, w) in [
                        (&m, None),
                        (&m, Some(velocity.as_slice())),
                        (&tw_mesh, None),
                    ] {
                        let mut c = FlowCondition::new(mach, a, e);
                        c.speed = mach * air.speed_of_sound;
                        let slow = model.coefficients_viscous(&c, &fs, &thermal, w).unwrap();
                        let slow_modal = model.modal_force_coefficients(&c, &modes, w).unwrap();
                        let (fast, modal) = model
                            .evaluate_viscous(&c, &fs, &thermal, w, &modes)
                            .unwrap();
                        let scale = slow.cl.abs().max(slow.cd.abs());
                        for (what, x, y) in [
                            ("C_L", fast.cl, slow.cl),
                            ("C_D", fast.cd, slow.cd),
                            ("C_m", fast.cm, slow.cm),
                            ("C_Y", fast.total.cy, slow.total.cy),
                            ("C_D,viscous", fast.cd_viscous, slow.cd_viscous),
                            ("C_N,1", modal[0], slow_modal[0]),
                        ] {
                            assert!(
                                (x - y).abs() <= 1e-12 * scale,
                                "{what}: {x} vs {y} at M {mach}, {bl:?}, {wall:?}"
                            );
                        }
                        assert!(fast.cd_viscous > 0.0);
                        assert_eq!(fast.detached_panels, slow.detached_panels);
                        cases += 1;
                    }
                }
            }
        }
        assert_eq!(cases, 4 * 5 * 3);
    }

    #[test]
    fn friction_adds_drag_and_its_share_falls_with_alpha() {
        let (m, t, fs) = setup();
        let share = |a: f64| {
            let c = m
                .coefficients_viscous(&FlowCondition::new(8.0, a.to_radians(), 0.0), &fs, &t, None)
                .unwrap();
            assert!((c.cd - c.cd_inviscid - c.cd_viscous).abs() < 1e-15);
            let inviscid = m
                .coefficients(&FlowCondition::new(8.0, a.to_radians(), 0.0), None)
                .unwrap();
            assert!((c.cd_inviscid - inviscid.cd).abs() < 1e-12);
            assert!(c.cd_viscous > 0.0);
            c.cd_viscous / c.cd
        };
        let (lo, hi) = (share(-2.0), share(8.0));
        assert!(lo > hi, "{lo} vs {hi}");
    }

    #[test]
    fn viscous_derivatives_agree_with_central_differences() {
        // Through the edge states, the transition blend and the radiative-equilibrium
        // solve (implicit-function derivatives).
        let (m, t, fs) = setup();
        let fs_d = Freestream {
            mach: Dual64::from(8.0),
            pressure: Dual64::from(fs.pressure),
            temperature: Dual64::from(fs.temperature),
        };
        let (_, exact) = first_derivative(
            |a: Dual64| {
                m.coefficients_viscous(
                    &FlowCondition::new(Dual64::from(8.0), a, Dual64::from(0.0)),
                    &fs_d,
                    &t,
                    None,
                )
                .unwrap()
                .cd
            },
            0.05,
        );
        let h = 1e-6;
        let cd = |a: f64| {
            m.coefficients_viscous(&FlowCondition::new(8.0, a, 0.0), &fs, &t, None)
                .unwrap()
                .cd
        };
        let fd = (cd(0.05 + h) - cd(0.05 - h)) / (2.0 * h);
        assert!((exact / fd - 1.0).abs() < 1e-5, "{exact} vs {fd}");
    }

    #[test]
    fn heating_reports_every_panel_and_a_mean_wall_temperature() {
        let (m, t, fs) = setup();
        let h = m
            .heating(&FlowCondition::new(8.0, 0.05, 0.0), &fs, &t)
            .unwrap();
        assert_eq!(h.heat_flux.len(), m.mesh_panels);
        assert!(
            h.wall_temperature
                .iter()
                .chain(&h.heat_flux)
                .all(|v| v.is_finite())
        );
        assert!(h.mean_wall_temperature > fs.temperature && h.mean_wall_temperature < 3000.0);
        // Edge states: windward panels compressed and slowed, all finite.
        let p_max = h.edge_pressure.iter().cloned().fold(0.0, f64::max);
        assert!(p_max > fs.pressure && h.edge_velocity.iter().all(|v| v.is_finite() && *v >= 0.0));
        // A hotter fixed wall takes less heat.
        let cold = m
            .heating(
                &FlowCondition::new(8.0, 0.05, 0.0),
                &fs,
                &t.clone().with_fixed_wall(300.0),
            )
            .unwrap();
        let hot = m
            .heating(
                &FlowCondition::new(8.0, 0.05, 0.0),
                &fs,
                &t.with_fixed_wall(1200.0),
            )
            .unwrap();
        let total = |h: &Heating| h.heat_flux.iter().sum::<f64>();
        assert!(total(&cold) > total(&hot));
    }
}
#[test]
fn a_stagnation_face_of_a_user_mesh_stays_finite_in_a_viscous_run() {
    // The exported vehicle read back as one user mesh: its inlet face meets the flow head-on,
    // where the edge velocity is zero.
    use crate::thermal::{BoundaryLayer, Freestream, ThermalModel, Wall};
    let g = Geometry::new(&Description::default_vehicle()).unwrap();
    let mut bytes = Vec::new();
    crate::geometry::export::write_stl(&g.mesh, &mut bytes).unwrap();
    let mesh = crate::geometry::stl::read_stl(&bytes).unwrap();
    let r = Reference {
        area: 278.7,
        length: 30.48,
        moment: [0.0; 3],
    };
    let n = PressureMethod::Newtonian;
    let m = AeroModel::from_mesh(&mesh, |_| (n, n, DahlemBuckK::Newtonian), r).unwrap();
    let a = crate::atmosphere::us76(25_000.0).unwrap();
    let fs = Freestream {
        mach: 8.0,
        pressure: a.pressure,
        temperature: a.temperature,
    };
    let t = ThermalModel::uniform(BoundaryLayer::default(), Wall::Radiative(0.8));
    let c = FlowCondition::new(8.0, 0.087, 0.0);
    let h = m.heating(&c, &fs, &t).unwrap();
    assert!(
        h.heat_flux
            .iter()
            .chain(&h.wall_temperature)
            .all(|v| v.is_finite())
    );
    let k = m.coefficients_viscous(&c, &fs, &t, None).unwrap();
    assert!(k.cd.is_finite() && k.cd_viscous > 0.0);
}

#[test]
fn generalised_forces_project_the_pressure_field_on_the_modes() {
    let (m, d) = model();
    let beam = crate::structure::Beam::new(&d, 3).unwrap();
    let g = Geometry::new(&d).unwrap();
    let x = g.mesh.panels.axial_station();
    let values: Vec<Vec<f64>> = beam
        .modes
        .iter()
        .map(|md| x.iter().map(|&xi| md.value(xi)).collect())
        .collect();
    let at = |a: f64| {
        m.modal_force_coefficients(&FlowCondition::new(8.0, a, 0.0), &values, None)
            .unwrap()
    };
    let (lo, hi) = (at(0.0), at(0.1));
    // The kernel's one-pass version agrees.
    let (_, fast) = m
        .evaluate_with_modes(&FlowCondition::new(8.0, 0.1, 0.0), None, &values)
        .unwrap();
    for (a, b) in fast.iter().zip(&hi) {
        assert!((a - b).abs() < 1e-12 * b.abs().max(1e-6), "{a} vs {b}");
    }
    assert_eq!(lo.len(), 3);
    // More lift loads the first mode more (its shape is of one sign at both ends).
    assert!((hi[0] - lo[0]).abs() > 1e-6);
    assert!(hi.iter().all(|v| v.is_finite()));
}

#[test]
fn the_tangent_pass_is_the_dual_number_derivative() {
    use crate::atmosphere::us76;
    use crate::thermal::{Freestream, ThermalModel};
    let (m, d) = model();
    let g = Geometry::new(&d).unwrap();
    let n = g.mesh.panels.len();
    let velocity: Vec<f64> = (0..n).map(|i| ((i % 7) as f64 - 3.0) * 2.0).collect();
    let field: Vec<f64> = (0..n).map(|i| (i as f64 * 0.003).cos() * 5.0).collect();
    let modes: Vec<Vec<f64>> = vec![(0..n).map(|i| (i as f64 * 0.01).sin()).collect()];
    let thermal = ThermalModel::from_description(&d)
        .unwrap()
        .with_fixed_wall(310.0);
    let tw_mesh = exact_methods(&g, &m);
    // Directions: α; δe; the velocity field; all three at once. Then the freestream: Mach;
    // pressure and temperature (altitude-like); speed with the field; all at once.
    let geometric = kernel::Seeds {
        alpha: [1.0, 0.0, 0.0, 0.5],
        elevator: [0.0, 1.0, 0.0, -0.3],
        velocity: [None, None, Some(&field), Some(&field)],
        ..kernel::Seeds::default()
    };
    let freestream = kernel::Seeds {
        alpha: [0.0, 0.0, 0.0, 0.2],
        velocity: [None, None, Some(&field), Some(&field)],
        mach: [1.0, 0.0, 0.0, 0.7],
        pressure: [0.0, 150.0, 0.0, -40.0],
        temperature: [0.0, -3.0, 0.0, 1.5],
        speed: [0.0, 0.0, 300.0, 120.0],
        ..kernel::Seeds::default()
    };
    for seeds in [geometric, freestream] {
        for (model, mach, h, a, e) in [
            (&m, 8.0, 25_000.0, 0.03, 0.05),
            (&m, 6.0, 22_000.0, -0.08, -0.15),
            (&m, 12.0, 30_000.0, 0.3, 0.2),
            (&tw_mesh, 8.0, 25_000.0, 0.12, 0.0),
        ] {
            let air = us76(h).unwrap();
            let fs = Freestream {
                mach,
                pressure: air.pressure,
                temperature: air.temperature,
            };
            let speed = mach * air.speed_of_sound;
            for viscous in [false, true] {
                let mut c = FlowCondition::new(mach, a, e);
                c.speed = speed;
                let (k, modal, tangents) = model
                    .evaluate_tangent(
                        &c,
                        viscous.then_some((&fs, &thermal)),
                        Some(&velocity),
                        &modes,
                        &seeds,
                    )
                    .unwrap()
                    .unwrap();
                for (j, t) in tangents.iter().enumerate() {
                    let cd = FlowCondition {
                        mach: Dual64::new(mach, seeds.mach[j]),
                        alpha: Dual64::new(a, seeds.alpha[j]),
                        sideslip: Dual64::from(0.0),
                        elevator: Dual64::new(e, seeds.elevator[j]),
                        speed: Dual64::new(speed, seeds.speed[j]),
                    };
                    let w: Vec<Dual64> = (0..n)
                        .map(|i| Dual64::new(velocity[i], seeds.velocity[j].map_or(0.0, |f| f[i])))
                        .collect();
                    let fsd = Freestream {
                        mach: Dual64::new(mach, seeds.mach[j]),
                        pressure: Dual64::new(fs.pressure, seeds.pressure[j]),
                        temperature: Dual64::new(fs.temperature, seeds.temperature[j]),
                    };
                    let exact = if viscous {
                        model.coefficients_viscous(&cd, &fsd, &thermal, Some(&w))
                    } else {
                        model.coefficients(&cd, Some(&w))
                    }
                    .unwrap();
                    let exact_modal = model
                        .modal_force_coefficients(&cd, &modes, Some(&w))
                        .unwrap();
                    let scale = exact.cl.eps.abs().max(exact.cd.eps.abs()).max(1e-3);
                    for (what, x, y) in [
                        ("dC_L", t.cl, exact.cl.eps),
                        ("dC_D", t.cd, exact.cd.eps),
                        ("dC_m", t.cm, exact.cm.eps),
                        ("dC_N,1", t.modal[0], exact_modal[0].eps),
                    ] {
                        assert!(
                            (x - y).abs() <= 1e-10 * scale,
                            "{what} along {j}: {x} vs {y} (M {mach}, viscous {viscous})"
                        );
                    }
                    assert!((k.cl - exact.cl.re).abs() <= 1e-12 * exact.cl.re.abs());
                    assert!((modal[0] - exact_modal[0].re).abs() <= 1e-12 * exact.cl.re.abs());
                }
            }
        }
    }
}

#[test]
fn the_tangent_pass_keeps_busemanns_slope_on_grazing_panels() {
    // At α = 0 the flat faces graze the flow (sin δ = 0 exactly); the generic path gives them
    // Busemann's slope C₁ = 2/√(M² − 1) whatever the windward law, and so must the kernel —
    // here with the tangent wedge, a law not joined near zero.
    let (m, d) = model();
    let g = Geometry::new(&d).unwrap();
    let tw = exact_methods(&g, &m);
    let seeds = kernel::Seeds {
        alpha: [1.0, 0.0, 0.0, 0.0],
        ..kernel::Seeds::default()
    };
    let c = FlowCondition::new(8.0, 0.0, 0.0);
    let (_, _, t) = tw
        .evaluate_tangent(&c, None, None, &[], &seeds)
        .unwrap()
        .unwrap();
    let cd = FlowCondition::new(
        Dual64::from(8.0),
        Dual64::from(0.0).derivative(),
        Dual64::from(0.0),
    );
    let exact = tw.coefficients(&cd, None).unwrap();
    assert!(
        (t[0].cl - exact.cl.eps).abs() <= 1e-10 * exact.cl.eps.abs(),
        "{} vs {}",
        t[0].cl,
        exact.cl.eps
    );
    assert!((t[0].cm - exact.cm.eps).abs() <= 1e-10 * exact.cl.eps.abs());
}

/// A blunt face under the tangent wedge is past detachment: the kernel counts it as the
/// generic path does (a cube's front face at α = 0, Mach 8).
#[test]
fn the_kernel_counts_detached_panels_as_the_generic_path() {
    let v = |x: f64, y: f64, z: f64| [x, y, z];
    let vertices = vec![
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(1.0, 1.0, 0.0),
        v(0.0, 1.0, 0.0),
        v(0.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(1.0, 1.0, 1.0),
        v(0.0, 1.0, 1.0),
    ];
    // Counter-clockwise seen from outside.
    let quads = [
        [0, 3, 2, 1],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 4, 7, 3],
        [1, 2, 6, 5],
    ];
    let triangles: Vec<[u32; 3]> = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    let mesh = crate::geometry::Mesh::from_triangles(
        vertices,
        &triangles,
        crate::geometry::Component::UserMesh,
    )
    .unwrap();
    let r = Reference {
        area: 1.0,
        length: 1.0,
        moment: [0.5, 0.5, 0.5],
    };
    let m = AeroModel::from_mesh(
        &mesh,
        |_| {
            (
                PressureMethod::TangentWedge,
                PressureMethod::PrandtlMeyer,
                DahlemBuckK::Newtonian,
            )
        },
        r,
    )
    .unwrap();
    let c = FlowCondition::new(8.0, 0.0, 0.0);
    let (slow, fast) = (
        m.coefficients(&c, None).unwrap(),
        m.evaluate(&c, None).unwrap(),
    );
    assert_eq!(slow.detached_panels, 2, "the front face's two triangles");
    assert_eq!(fast.detached_panels, slow.detached_panels);
}
