use super::*;
use crate::atmosphere::us76;
use num_dual::{Dual64, first_derivative};

fn engine() -> (Engine, f64, f64) {
    let d = Description::default_vehicle();
    let g = Geometry::new(&d).unwrap();
    let a = us76(25_000.0).unwrap();
    (Engine::new(&g, &d), a.pressure, a.temperature)
}

fn run(e: &Engine, p0: f64, t0: f64, alpha_deg: f64, fer: f64) -> Result<EngineResult<f64>> {
    e.evaluate(8.0, p0, t0, alpha_deg.to_radians(), fer, 0.0)
}

#[test]
fn mass_and_total_enthalpy_are_conserved_across_the_stations() {
    let (e, p0, t0) = engine();
    let r = run(&e, p0, t0, 2.0, 0.5).unwrap();
    let [s0, s1, s3, s4, s9, _] = r.stations;
    let cp = cp_air();
    let tt = |s: &StationState<f64>| s.temperature + s.velocity * s.velocity / (2.0 * cp);
    // Mass: ρVA is the same from 1 to 3, and ṁ(1 + f) from 4 on.
    for s in [s1, s3] {
        assert!((s.density * s.velocity * s.area / r.mass_flow - 1.0).abs() < 1e-12);
    }
    for s in [s4, s9] {
        assert!(
            (s.density * s.velocity * s.area / (r.mass_flow + r.fuel_flow) - 1.0).abs() < 1e-12
        );
    }
    // Total enthalpy: unchanged through shock, diffuser and nozzle; raised by the heat.
    assert!((tt(&s1) / tt(&s0) - 1.0).abs() < 1e-12 && (tt(&s3) / tt(&s0) - 1.0).abs() < 1e-12);
    let heat = 0.5 * e.f_st * e.heat / cp;
    assert!((tt(&s4) - tt(&s0) - heat).abs() < 1e-9 * tt(&s4));
    assert!((tt(&s9) / tt(&s4) - 1.0).abs() < 1e-12);
}

#[test]
fn the_choking_fer_gives_exactly_mach_one_and_more_is_a_typed_error() {
    let (e, p0, t0) = engine();
    let r = run(&e, p0, t0, 2.0, 0.1).unwrap();
    let [s0, _, s3, ..] = r.stations;
    let tt0 = s0.temperature * Gas::AIR.total_temperature_ratio(8.0);
    let choke = e.choking_fer(s3.mach, tt0).unwrap();
    let mut e = e;
    e.max_fer = 10.0;
    let at = e
        .evaluate(8.0, p0, t0, 2f64.to_radians(), choke, 0.0)
        .unwrap();
    assert!(
        (at.stations[3].mach - 1.0).abs() < 1e-12,
        "{}",
        at.stations[3].mach
    );
    assert!(matches!(
        e.evaluate(8.0, p0, t0, 2f64.to_radians(), choke * 1.001, 0.0),
        Err(Error::ThermalChoking { .. })
    ));
}

#[test]
fn isentropic_limits_and_net_drag_without_fuel() {
    let (mut e, p0, t0) = engine();
    e.diffuser = 1.0;
    e.nozzle = 1.0;
    let r = run(&e, p0, t0, 2.0, 0.0).unwrap();
    let [_, s1, s3, s4, s9, _] = r.stations;
    assert!(
        (s3.mach - s1.mach).abs() < 1e-12
            && (s4.mach - s3.mach).abs() < 1e-12
            && (s9.mach - s4.mach).abs() < 1e-9
    );
    let (e, ..) = engine();
    let r = run(&e, p0, t0, 2.0, 0.0).unwrap();
    assert!(r.thrust < 0.0, "FER 0 must be net drag, got {}", r.thrust);
    assert_eq!(r.specific_impulse, 0.0);
}

#[test]
fn thrust_rises_with_fer_and_alpha_like_the_paper_fig_6() {
    let (e, p0, t0) = engine();
    let ct = |a: f64, f: f64| run(&e, p0, t0, a, f).unwrap().ct;
    assert!(ct(2.0, 0.6) > ct(2.0, 0.3) && ct(6.0, 0.6) > ct(2.0, 0.6));
    // Larger α: CT changes more with δT (the paper's observation).
    assert!(ct(8.0, 0.8) - ct(8.0, 0.2) > ct(0.0, 0.8) - ct(0.0, 0.2));
}

#[test]
fn capture_is_continuous_where_the_shock_crosses_the_lip() {
    // The default cowl lip lies 14° below the nose ray, so its forebody shock is always
    // swallowed; raise the lip so that the α sweep crosses shock-on-lip.
    let (mut e, p0, t0) = engine();
    e.lip.1 = -1.5;
    let mut last: Option<(EngineStatus, f64)> = None;
    let mut crossed = false;
    for k in 0..400 {
        let a = -2.0 + k as f64 * 0.03;
        let r = run(&e, p0, t0, a, 0.3).unwrap();
        if let Some((s, m)) = last {
            assert!((r.mass_flow / m - 1.0).abs() < 5e-3, "jump at α {a}");
            crossed |= s != r.status;
        }
        last = Some((r.status, r.mass_flow));
    }
    assert!(crossed, "the sweep should cross shock-on-lip");
}

#[test]
fn limits_and_bad_inputs_are_typed_errors() {
    let (e, p0, t0) = engine();
    assert!(e.evaluate(8.0, p0, t0, 0.03, 1.5, 0.0).is_err()); // FER above max
    assert!(e.evaluate(0.9, p0, t0, 0.03, 0.5, 0.0).is_err());
    assert!(e.evaluate(8.0, p0 * 3.0, t0, 0.03, 0.5, 0.0).is_err()); // q above the limit
    assert!(matches!(
        e.evaluate(4.0, p0, t0, 0.9, 0.5, 0.0),
        Err(Error::DetachedShock { .. })
    ));
}

#[test]
fn thrust_derivatives_are_exact() {
    let (e, p0, t0) = engine();
    let (_, exact) = first_derivative(
        |f: Dual64| {
            e.evaluate(
                Dual64::from(8.0),
                Dual64::from(p0),
                Dual64::from(t0),
                Dual64::from(0.035),
                f,
                Dual64::from(0.0),
            )
            .unwrap()
            .ct
        },
        0.5,
    );
    let h = 1e-6;
    let ct = |f: f64| e.evaluate(8.0, p0, t0, 0.035, f, 0.0).unwrap().ct;
    let fd = (ct(0.5 + h) - ct(0.5 - h)) / (2.0 * h);
    assert!((exact / fd - 1.0).abs() < 1e-6, "{exact} vs {fd}");
}

/// The hand-worked example of docs/propulsion.md (an independent calculation, step by step
/// from the USSA 1976 layer formulas and NACA 1135 relations): default vehicle, Mach 8,
/// 25 km, α = 2°, δT = 0.5. Values to the digits printed there (1e-6 relative).
#[test]
fn validate_hand_worked_example() {
    let (e, p0, t0) = engine();
    let r = run(&e, p0, t0, 2.0, 0.5).unwrap();
    let [s0, s1, s3, s4, s9, _] = r.stations;
    let close =
        |a: f64, b: f64, what: &str| assert!((a / b - 1.0).abs() < 1e-6, "{what}: {a} vs {b}");
    close(s0.temperature, 221.5521, "T0");
    close(s0.pressure, 2549.2230, "p0");
    close(s1.mach, 6.864630, "M1");
    close(s1.pressure, 6314.7628, "p1");
    close(s1.temperature, 293.2880, "T1");
    close(r.mass_flow, 1551.7828, "mass flow");
    close(s3.mach, 6.864630, "M3");
    close(s4.mach, 1.993758, "M4");
    close(s4.pressure, 64418.6691, "p4");
    close(s4.temperature, 2574.6261, "T4");
    close(s9.mach, 3.993856, "M9");
    close(s9.pressure, 3314.6347, "p9");
    close(s9.area, 56.554631, "A9");
    let stream = s9.mass_flow * s9.velocity - r.mass_flow * s0.velocity
        + (s9.pressure - s0.pressure) * s9.area;
    close(stream, 525_175.02, "stream thrust");
    assert_eq!(r.status, EngineStatus::ShockIngestion);
}

#[test]
fn the_nose_expansion_joins_the_vanishing_shock_continuously() {
    // Below α = −τ1 the ramp turns away from the flow: a Prandtl–Meyer fan replaces the
    // shock. Mass flow, stations and thrust pass δ = 0 continuously, with matching slopes
    // (weak waves of either kind give Δp/p = γM²δ/√(M²−1) to first order).
    let (e, p0, t0) = engine();
    let a0 = -e.ramp.to_degrees();
    let (lo, hi) = (
        run(&e, p0, t0, a0 - 1e-4, 0.3).unwrap(),
        run(&e, p0, t0, a0 + 1e-4, 0.3).unwrap(),
    );
    assert!((lo.mass_flow / hi.mass_flow - 1.0).abs() < 1e-4);
    assert!((lo.stations[1].pressure / hi.stations[1].pressure - 1.0).abs() < 1e-4);
    assert!((lo.ct / hi.ct - 1.0).abs() < 1e-4);
    let slope = |a: f64| {
        let h = 1e-3;
        (run(&e, p0, t0, a + h, 0.3).unwrap().stations[1].pressure
            - run(&e, p0, t0, a - h, 0.3).unwrap().stations[1].pressure)
            / (2.0 * h)
    };
    let (below, above) = (slope(a0 - 0.01), slope(a0 + 0.01));
    assert!((below / above - 1.0).abs() < 0.02, "{below} vs {above}");
    // Deeper expansion: lower pressure, less thrust.
    let deep = run(&e, p0, t0, a0 - 3.0, 0.3).unwrap();
    assert!(deep.stations[1].pressure < p0 && deep.ct < lo.ct);
}
