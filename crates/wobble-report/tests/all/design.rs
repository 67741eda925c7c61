//! The `wobble design` builders: the per-speed table's columns and values, the figure's
//! panels, and the chart's heatmap with the current board marked.

use wobble::design::{design_over_speed, highest_speed_chart, ChartOptions, DesignOptions};
use wobble::sweep::SweepAxis;
use wobble_plot::Layer;
use wobble_report::columnar::{Table, TableFormat};
use wobble_report::design::*;

fn thesis() -> wobble::Params {
    wobble::cases::get("table-3.2").unwrap().params
}

#[test]
fn speed_table_and_figure_carry_the_rows() {
    let o = DesignOptions::new(thesis(), SweepAxis::new("V", 1.0, 2.0, 2).unwrap()).unwrap();
    let rows = design_over_speed(&o).unwrap();
    let Table::Csv(bytes) = speed_table(&rows, TableFormat::Csv).unwrap() else {
        panic!("csv asked")
    };
    let text = String::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), SPEED_COLUMNS.join(","));
    // the row's delay margin is the library's, in Rust's shortest round-trip form
    let second: Vec<&str> = lines.nth(1).unwrap().split(',').collect();
    assert_eq!(second[0], "2");
    assert_eq!(second[5].parse::<f64>().unwrap(), rows[1].delay_margin);
    let fig = speed_figure(&rows, 0.294, 0.1, "t");
    assert_eq!(fig.panels.len(), 3);
    let refs = fig.panels[0]
        .layers
        .iter()
        .filter(|l| matches!(l, Layer::RefLine(_)))
        .count();
    assert_eq!(refs, 2, "the rider's τ and the asked margin");
    let j = speed_rows_json(&rows);
    assert_eq!(j[1]["V"], 2.0);
    assert_eq!(j[1]["delay_margin"].as_f64().unwrap(), rows[1].delay_margin);
}

#[test]
fn chart_figure_marks_the_current_board() {
    let o = ChartOptions::new(
        thesis(),
        SweepAxis::new("a", -0.1, 0.1, 3).unwrap(),
        SweepAxis::new("s_t", 80.0, 120.0, 2).unwrap(),
        0.5,
        5.0,
    )
    .unwrap();
    let c = highest_speed_chart(&o).unwrap();
    let fig = chart_figure(&c, "t").unwrap();
    let layers = &fig.panels[0].layers;
    assert!(layers.iter().any(|l| matches!(l, Layer::Heatmap(_))));
    let marked = layers.iter().any(|l| match l {
        Layer::Scatter(s) => s.points == vec![(0.05, 100.0)],
        _ => false,
    });
    assert!(marked);
}
