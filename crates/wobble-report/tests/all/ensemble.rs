//! What the ensemble builders write and draw: the survival table and curve, the JSON's
//! counts, the fall-map table (one row per point) and its heatmap layers. The expected
//! numbers are the ensemble's own results, read back from the outputs.

use wobble::cases;
use wobble::noise::{ensemble, fall_map, Disturbance, EnsembleOptions, FallMapOptions};
use wobble::sweep::SweepAxis;
use wobble::ModelKind;
use wobble_plot::Layer;
use wobble_report::ensemble as report;

fn small() -> EnsembleOptions {
    // case E.1 under white noise, 6 runs of 3 s
    let p = cases::get("E.1").unwrap().params;
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.5));
    spec.runs = 6;
    spec.t_end = 3.0;
    spec.survival_points = 7;
    spec
}

#[test]
fn ensemble_table_figure_and_json_carry_the_results() {
    let spec = small();
    let e = ensemble(&spec).unwrap();
    let csv = String::from_utf8(report::survival_csv(&e).unwrap()).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "t,S");
    assert_eq!(rows.len(), 1 + spec.survival_points);
    let last: Vec<f64> = rows[rows.len() - 1]
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last[0], 3.0);
    // S(T) = (N − falls)/N, no run failing here; the CSV's shortest round-trip numbers
    assert_eq!(e.failures, 0);
    assert_eq!(last[1], (6 - e.falls) as f64 / 6.0);
    let fig = report::survival_figure(&spec, &e);
    assert_eq!(fig.panels.len(), 1);
    let p = &fig.panels[0];
    // the long title is the figure's (it wraps), not the panel's (issue 20)
    assert!(p.title.is_none());
    let title = fig.title.as_deref().unwrap();
    assert!(title.starts_with("6 runs, q = 0.5"), "{title}");
    assert!(
        title.contains(&format!("= {:.3}", e.fall_probability.estimate)),
        "{title}"
    );
    let curve: Vec<_> = p
        .layers
        .iter()
        .filter_map(|l| match l {
            Layer::Line(x) => Some(x),
            _ => None,
        })
        .collect();
    assert_eq!(curve.len(), 1);
    assert_eq!(curve[0].label.as_deref(), Some("fraction not fallen"));
    assert_eq!((&curve[0].x, &curve[0].y), (&e.survival.t, &e.survival.s));
    let j = report::json(&spec, &e, Some("E.1"));
    assert_eq!(j["case"], "E.1");
    assert_eq!(j["runs"], 6);
    assert_eq!(j["falls"], e.falls);
    assert_eq!(j["noise"]["kind"], "white");
    assert!(
        j["linear_prediction"].is_object(),
        "the delayed skater has (3.4.8)"
    );
}

#[test]
fn fall_map_table_and_heatmap() {
    let mut ens = small();
    ens.runs = 2;
    ens.t_end = 1.0;
    let spec = FallMapOptions::new(
        ens,
        SweepAxis::parse("V:1:3:3").unwrap(),
        SweepAxis::parse("tau:0.1:0.3:2").unwrap(),
    );
    let map = fall_map(&spec, &|_, _| {}).unwrap();
    let csv = String::from_utf8(report::map_csv(&map).unwrap()).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(
        rows[0].starts_with("i,j,V,tau,fall_probability,"),
        "{}",
        rows[0]
    );
    assert_eq!(rows.len(), 1 + 3 * 2);
    assert!(rows[2].starts_with("1,0,2,0.1,"), "x fastest: {}", rows[2]);
    let fig = report::map_figure(&map).unwrap();
    let layers = &fig.panels[0].layers;
    assert!(layers.iter().any(|l| matches!(l, Layer::Heatmap(_))));
    let contours: Vec<_> = layers
        .iter()
        .filter_map(|l| match l {
            Layer::Contour(c) => c.label.clone(),
            _ => None,
        })
        .collect();
    assert_eq!(contours, ["P = 0.5", "linear stability boundary"]);
    let j = report::map_json(&map, None);
    assert_eq!(j["points"], 6);
    assert!(j["case"].is_null());
}
