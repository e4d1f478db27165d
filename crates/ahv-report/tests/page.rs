//! The report page against the typed results it was built from: every number in its
//! tables is the result's value as the page formats it, every figure carries its stage's
//! command, and one quick plan runs on the default vehicle without a failed stage.

use ahv::description::{DEFAULT_TOML, Description};
use ahv_report::report::{Plan, Report, num, opt};

fn cells(dom: &tl::VDom<'_>, id: &str) -> Vec<Vec<String>> {
    let p = dom.parser();
    let table = dom
        .get_element_by_id(id)
        .unwrap_or_else(|| panic!("table {id} missing"))
        .get(p)
        .and_then(|n| n.as_tag())
        .unwrap_or_else(|| panic!("{id} is not a tag"));
    table
        .query_selector(p, "tr")
        .into_iter()
        .flatten()
        .filter_map(|tr| {
            let tr = tr.get(p)?.as_tag()?;
            let row: Vec<String> = tr
                .query_selector(p, "td")
                .into_iter()
                .flatten()
                .filter_map(|td| Some(td.get(p)?.inner_text(p).into_owned()))
                .collect();
            (!row.is_empty()).then_some(row)
        })
        .collect()
}

fn report() -> Report {
    let d = Description::default_vehicle();
    Plan::quick()
        .run(&d, None, DEFAULT_TOML, &())
        .expect("the quick plan runs")
}

#[test]
fn every_number_on_the_page_is_its_typed_result() {
    let r = report();
    for s in &r.stages {
        assert!(s.ok, "stage {} failed: {:?}", s.id, s.error);
    }
    let dom = tl::parse(&r.page, tl::ParserOptions::default()).unwrap();
    let res = &r.results;

    let l = res.linear.as_ref().unwrap();
    let poles = cells(&dom, "poles");
    assert_eq!(poles.len(), l.poles.len());
    for (row, p) in poles.iter().zip(&l.poles) {
        let zeta = if p.im == 0.0 {
            "–".to_string()
        } else {
            num(p.damping, 4)
        };
        assert_eq!(
            row[..5],
            [
                num(p.re, 4),
                num(p.im, 4),
                num(p.frequency_rad_s, 4),
                zeta,
                p.kind.to_string()
            ]
        );
    }
    let o = res.open_loop.as_ref().unwrap();
    let dp = cells(&dom, "design-point");
    assert_eq!(
        dp[2],
        ["V (m/s)".to_string(), num(o.design_point.speed_m_s, 2)]
    );
    assert_eq!(
        dp[3][1],
        format!("{:.0}", o.design_point.dynamic_pressure_pa)
    );
    assert_eq!(dp[4][1], num(l.trim.alpha.to_degrees(), 4));
    assert_eq!(dp[8][1], num(o.design_point.lift_to_drag, 3));
    let margins = cells(&dom, "margins");
    assert_eq!(margins.len(), o.design_point.margins.len());
    for (row, m) in margins.iter().zip(&o.design_point.margins) {
        assert_eq!(
            row[1..4],
            [num(m.value, 4), num(m.limit, 4), num(m.margin, 4)]
        );
    }
    let tfs = cells(&dom, "transfer-functions");
    assert_eq!(tfs.len(), o.transfer_functions.len());
    for (row, tf) in tfs.iter().zip(&o.transfer_functions) {
        assert_eq!(row[1], num(tf.gain, 4));
    }
    let zeros = cells(&dom, "zeros");
    assert_eq!(zeros.len(), l.zeros.elevator_to_gamma.len());
    for (row, z) in zeros.iter().zip(&l.zeros.elevator_to_gamma) {
        assert_eq!(row[..2], [num(z.re, 4), num(z.im, 4)]);
    }
    for (id, lin) in [("table4", l), ("table5", res.table5.as_ref().unwrap())] {
        let s = lin.sensitivity();
        let modes: Vec<_> = s.modes.iter().filter(|m| m.pole.im >= 0.0).collect();
        let rows = cells(&dom, id);
        assert_eq!(rows.len(), s.states.len(), "{id}");
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row[0], s.states[i], "{id}");
            for (k, m) in modes.iter().enumerate() {
                assert_eq!(row[1 + k], num(m.participation[i], 4), "{id} row {i}");
            }
        }
    }

    let drag = res.drag.as_ref().unwrap();
    let rows = cells(&dom, "fig3-data");
    assert_eq!(rows.len(), drag.len());
    for (row, a) in rows.iter().zip(drag) {
        assert_eq!(
            row,
            &[
                num(a.alpha.to_degrees(), 1),
                num(a.cl, 4),
                num(a.cd, 5),
                num(a.cm, 5),
                num(a.lift_to_drag, 2),
                num(a.viscous_share, 3)
            ]
        );
    }
    let v = res.vehicle_laws.as_ref().unwrap();
    let rows = cells(&dom, "fig9-data");
    assert_eq!(rows.len(), v.len());
    for (row, c) in rows.iter().zip(v) {
        assert_eq!(
            row,
            &[
                num(c.alpha.to_degrees(), 1),
                num(c.cl, 5),
                num(c.cl_exact, 5),
                num(c.cd, 5),
                num(c.cd_exact, 5),
                num(c.cm, 5),
                num(c.cm_exact, 5)
            ]
        );
    }
    let v = res.validation.as_ref().unwrap();
    let rows = cells(&dom, "fig9-laws");
    assert_eq!(rows.len(), v.len());
    for (row, c) in rows.iter().zip(v) {
        assert_eq!(
            row[4..],
            [num(c.cp, 5), num(c.exact_cp, 5), num(c.error_percent, 2)]
        );
    }
    let f = res.fit.as_ref().unwrap();
    let rows = cells(&dom, "fit");
    assert_eq!(rows.len(), 5);
    for (row, q) in rows.iter().zip(&f.quality) {
        assert_eq!(
            row,
            &[
                q.coefficient.clone(),
                q.terms.to_string(),
                num(q.re_fit_percent, 3),
                num(q.re_cv_percent, 3),
                opt(q.re_holdout_percent, 3),
                num(q.paper_re_percent, 2)
            ]
        );
    }
    let g = res.geometry.as_ref().unwrap();
    assert_eq!(
        cells(&dom, "mesh"),
        [[
            g.panels.to_string(),
            g.closed.to_string(),
            num(g.total_area_m2, 2),
            num(g.planform_area_m2, 2),
            num(g.volume_m3, 2)
        ]]
    );
    let db = res.database.as_ref().unwrap();
    let rows = cells(&dom, "table3");
    let machs: Vec<String> = db.grid.mach.iter().map(|&m| num(m, 2)).collect();
    assert_eq!(rows[1][1], machs.join(", "));
    assert_eq!(cells(&dom, "timing").len(), r.stages.len());

    // Sensitivities: the ten largest effects per quantity in order, the design step's points
    // and moves as the results give them.
    let (s, step) = res.sensitivity.as_ref().unwrap();
    let rows = cells(&dom, "influence");
    assert_eq!(rows.len(), 10);
    let effects = ahv_report::report::page::influence(s);
    for q in 0..3 {
        let top = ahv_report::report::page::top_ten(&effects, q);
        for (row, (key, e)) in rows.iter().zip(&top) {
            assert_eq!(row[1 + 2 * q], *key);
            assert_eq!(row[2 + 2 * q], num(*e, 4));
        }
        // Largest first.
        assert!(top.windows(2).all(|w| w[0].1.abs() >= w[1].1.abs()));
    }
    let rows = cells(&dom, "design-step");
    assert_eq!(rows.len(), 3);
    for (row, d) in rows
        .iter()
        .zip([&step.before, &step.predicted, &step.after])
    {
        assert_eq!(row[0], num(d.lift_to_drag, 4));
        assert_eq!(row[3], num(d.ratio, 4));
    }
    assert!(step.after.lift_to_drag > step.before.lift_to_drag && step.after.ratio >= 2.5);
    assert_eq!(cells(&dom, "design-moves").len(), step.moves.len());

    // Flight control: the margins, closed-loop poles and steps are the results' values.
    let c = res.control.as_ref().unwrap();
    let rows = cells(&dom, "control-margins");
    assert_eq!(rows.len(), 2);
    for (row, m) in rows.iter().zip(&c.design.margins) {
        assert_eq!(row[0], m.input);
        assert_eq!(row[3], opt(m.margins.phase_margin_deg, 4));
        assert_eq!(row[5], num(m.margins.disk_margin, 4));
    }
    let poles = cells(&dom, "control-poles");
    let upper: Vec<_> = c
        .design
        .closed_loop_poles
        .iter()
        .filter(|q| q.im >= 0.0)
        .collect();
    assert_eq!(poles.len(), upper.len());
    for (row, q) in poles.iter().zip(upper) {
        assert_eq!(
            row[..4],
            [
                num(q.re, 4),
                num(q.im, 4),
                num(q.omega_rad_s, 4),
                num(q.damping, 4)
            ]
        );
    }
    let steps = cells(&dom, "control-steps");
    assert_eq!(steps.len(), 2, "a speed and an altitude step");
    assert_eq!(steps[0][1], opt(c.tracking[0].settling_time_s, 4));
    let climb = res.climb.as_ref().unwrap();
    assert_eq!(steps[1][2], num(climb.tracking[1].overshoot, 3));
    assert!(c.design.with_notch.stable);
    assert!(res.schedule.as_ref().unwrap().all_stable);
    assert_eq!(res.robustness.as_ref().unwrap().rows.len(), 8);

    // Every figure carries its stage's command line and an inline SVG.
    for (id, stage) in [
        ("three-view", "three_view"),
        ("fig3", "fig3"),
        ("fig4", "fig4"),
        ("fig6", "fig6"),
        ("fig7", "fig7"),
        ("fig10", "trim_map"),
        ("fig14", "trim_map"),
        ("fig15", "fig15"),
        ("fig16", "fig16"),
        ("bode-magnitude", "linearize"),
        ("step-elevator", "linearize"),
        ("loop-magnitude", "control"),
        ("control-speed", "control"),
        ("control-climb", "climb"),
        ("schedule-margins", "schedule"),
    ] {
        let p = dom.parser();
        let fig = dom
            .get_element_by_id(id)
            .unwrap_or_else(|| panic!("figure {id} missing"))
            .get(p)
            .unwrap()
            .inner_html(p);
        let command = &r.stages.iter().find(|s| s.id == stage).unwrap().command;
        assert!(fig.contains("<svg"), "{id}: no SVG");
        assert!(
            fig.contains(&format!("<code>{command}</code>")),
            "{id}: command {command} missing"
        );
    }
}
