//! The outputs of `wobble design`: the best gains over speed (`design.csv`/`.parquet`,
//! `design.svg`/`.png`, `design.json`) and the highest-speed chart over two board or
//! stance parameters (`design_chart.*`).

use crate::charts::axis_label;
use crate::columnar::write_table_figure_json;
use crate::columnar::{f64_columns, Table, TableFormat};
use crate::output::{csv_bytes, json_num};
use anyhow::Result;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use wobble::design::{HighestSpeedChart, SpeedDesign};
use wobble_plot::{
    Color, Colormap, Dash, Figure, Grid, Heatmap, LegendPos, Line, Marker, Panel, RefLine, Region,
    Scatter,
};

/// The column names of the per-speed table, in order.
pub const SPEED_COLUMNS: [&str; 12] = [
    "V",
    "P",
    "D",
    "p_tilde",
    "d_tilde",
    "delay_margin",
    "margin_ratio",
    "region_area",
    "region_open",
    "r",
    "P_c",
    "tau_max",
];

fn speed_columns(rows: &[SpeedDesign]) -> Vec<Vec<f64>> {
    let col = |f: &dyn Fn(&SpeedDesign) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let finite = |x: f64| if x.is_finite() { x } else { f64::NAN };
    vec![
        col(&|d| d.V),
        col(&|d| d.P),
        col(&|d| d.D),
        col(&|d| d.p_tilde),
        col(&|d| d.d_tilde),
        col(&|d| d.delay_margin),
        col(&|d| finite(d.margin_ratio)),
        col(&|d| d.region_area),
        col(&|d| d.region_open as u8 as f64),
        col(&|d| finite(d.r)),
        col(&|d| d.P_c),
        col(&|d| finite(d.tau_max)),
    ]
}

/// The per-speed table in the chosen format (CSV: empty fields for ±∞/NaN).
pub fn speed_table(rows: &[SpeedDesign], format: TableFormat) -> Result<Table> {
    let cols = speed_columns(rows);
    let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
    Ok(match format {
        TableFormat::Csv => Table::Csv(csv_bytes(&SPEED_COLUMNS, &refs)?),
        TableFormat::Parquet => Table::Parquet(f64_columns(&SPEED_COLUMNS, &refs)),
    })
}

/// The per-speed rows as JSON (`V`, `P`, `D`, `delay_margin` \[s\], `region_area`, …; null
/// for a value that is not finite).
pub fn speed_rows_json(rows: &[SpeedDesign]) -> Value {
    Value::Array(
        rows.iter()
            .map(|d| {
                json!({
                    "V": json_num(d.V),
                    "P": json_num(d.P),
                    "D": json_num(d.D),
                    "p_tilde": json_num(d.p_tilde),
                    "d_tilde": json_num(d.d_tilde),
                    "delay_margin": json_num(d.delay_margin),
                    "margin_ratio": json_num(d.margin_ratio),
                    "region_area": json_num(d.region_area),
                    "region_open": d.region_open,
                    "r": json_num(d.r),
                    "P_c": json_num(d.P_c),
                    "tau_max": json_num(d.tau_max),
                })
            })
            .collect(),
    )
}

/// Three panels over speed: (a) the best delay margin with the rider's τ, the asked
/// margin and the bound (3.4.28); (b) the best gains P, D and P_c; (c) the region's area
/// (log axes in (b) and (c): both fall by decades with speed as the lean-to-steer
/// stiffness α_V²θ_h grows).
pub fn speed_figure(rows: &[SpeedDesign], tau: f64, fraction: f64, title: &str) -> Figure {
    let v: Vec<f64> = rows.iter().map(|d| d.V).collect();
    let (v0, v1) = (
        v.first().copied().unwrap_or(0.0),
        v.last().copied().unwrap_or(1.0),
    );
    let margin: Vec<f64> = rows.iter().map(|d| d.delay_margin).collect();
    let bound: Vec<(f64, f64)> = rows
        .iter()
        .filter(|d| d.tau_max.is_finite())
        .map(|d| (d.V, d.tau_max))
        .collect();
    let mut a = Panel::new()
        .title("best delay margin")
        .x_label("V (m/s)")
        .y_label("delay margin (s)")
        .x_range(v0, v1)
        .y_pad(0.08)
        .legend(LegendPos::BottomRight)
        .line(
            Line::new(v.clone(), margin)
                .color(Color::BLUE)
                .width(2.5)
                .label("best gains"),
        );
    if !bound.is_empty() {
        a = a.line(
            Line::from_points(&bound)
                .color(Color::BLACK)
                .dash(Dash::Dashed)
                .width(1.5)
                .label("bound (3.4.28)"),
        );
    }
    a = a
        .ref_line(
            RefLine::horizontal(tau)
                .color(Color::VERMILLION)
                .width(1.5)
                .label(format!("rider's τ = {tau:.3} s")),
        )
        .ref_line(
            RefLine::horizontal((1.0 + fraction) * tau)
                .color(Color::ORANGE)
                .dash(Dash::DashDot)
                .width(1.5)
                .label(format!("(1 + {:.0} %) τ", 100.0 * fraction)),
        );
    let b = Panel::new()
        .title("gains of the best margin")
        .x_label("V (m/s)")
        .y_label("P (N m), D (N m s)")
        .x_range(v0, v1)
        .y_log()
        .legend(LegendPos::TopRight)
        .line(
            Line::new(v.clone(), rows.iter().map(|d| d.P).collect::<Vec<_>>())
                .color(Color::BLUE)
                .width(2.5)
                .label("P"),
        )
        .line(
            Line::new(v.clone(), rows.iter().map(|d| d.P_c).collect::<Vec<_>>())
                .color(Color::BLACK)
                .dash(Dash::Dashed)
                .width(1.5)
                .label("P_c (3.3.14)"),
        )
        .line(
            Line::new(v.clone(), rows.iter().map(|d| d.D).collect::<Vec<_>>())
                .color(Color::GREEN)
                .width(2.5)
                .label("D"),
        );
    let c = Panel::new()
        .title(format!("stable gains at every delay ≤ {tau:.3} s"))
        .x_label("V (m/s)")
        .y_label("area of the P–D region (N² m² s)")
        .x_range(v0, v1)
        .y_log()
        .line(
            // an empty region (area 0) breaks the line on the log axis
            Line::new(
                v,
                rows.iter()
                    .map(|d| {
                        if d.region_area > 0.0 {
                            d.region_area
                        } else {
                            f64::NAN
                        }
                    })
                    .collect::<Vec<_>>(),
            )
            .color(Color::PURPLE)
            .width(2.5),
        );
    Figure::new(1, 3)
        .title(title)
        .size(2700, 800)
        .panel(a)
        .panel(b)
        .panel(c)
}

/// The per-speed metadata.
pub fn speed_metadata(rows: &[SpeedDesign], extra: Value) -> Value {
    let mut m = extra;
    m["command"] = json!("design");
    m["wobble_version"] = json!(wobble::sweep::VERSION);
    m["speeds"] = speed_rows_json(rows);
    m
}

/// Write `design.{csv|parquet,svg,png,json}`; returns the files.
pub fn write_speed_outputs(
    rows: &[SpeedDesign],
    dir: &Path,
    format: TableFormat,
    fig: &Figure,
    meta: Value,
) -> Result<Vec<PathBuf>> {
    write_table_figure_json(dir, "design", &speed_table(rows, format)?, fig, meta)
}

/// The chart's table: one row per point (x, y, highest speed; empty where none).
pub fn chart_table(c: &HighestSpeedChart, format: TableFormat) -> Result<Table> {
    let (nx, ny) = (c.options.x.points, c.options.y.points);
    let xs: Vec<f64> = (0..nx * ny).map(|k| c.options.x.value(k % nx)).collect();
    let ys: Vec<f64> = (0..nx * ny).map(|k| c.options.y.value(k / nx)).collect();
    let header = [
        c.options.x.key.as_str(),
        c.options.y.key.as_str(),
        "highest_speed",
    ];
    let refs: [&[f64]; 3] = [&xs, &ys, &c.speed];
    Ok(match format {
        TableFormat::Csv => Table::Csv(csv_bytes(&header, &refs)?),
        TableFormat::Parquet => Table::Parquet(f64_columns(&header, &refs)),
    })
}

/// The highest speed as a heatmap (grey: the margin fails already at the lowest speed),
/// the current board marked.
pub fn chart_figure(c: &HighestSpeedChart, title: &str) -> Result<Figure> {
    let o = &c.options;
    let grid = Grid::new(
        (o.x.min, o.x.max),
        (o.y.min, o.y.max),
        o.x.points,
        o.y.points,
        c.speed.clone(),
    )?;
    let (cx, cy, cv) = c.current;
    let mark = if cv.is_finite() {
        format!("this board: {cv:.2} m/s")
    } else {
        "this board: none".to_string()
    };
    let mut p = Panel::new()
        .title(format!(
            "highest speed keeping a delay margin ≥ {:.3} s at every speed from {} m/s",
            c.target_margin, o.speed_min
        ))
        .x_label(axis_label(&o.x.key))
        .y_label(axis_label(&o.y.key))
        .x_range(o.x.min, o.x.max)
        .y_range(o.y.min, o.y.max)
        .grid(false)
        .legend(LegendPos::TopRight);
    if c.speed.iter().any(|v| !v.is_finite()) {
        // grey underneath everything (as the basin maps do): the boards where no speed keeps
        // the margin are NaN in the heatmap, and say so in the legend instead of staying white
        let all = Grid::new(
            (o.x.min, o.x.max),
            (o.y.min, o.y.max),
            o.x.points,
            o.y.points,
            vec![true; o.x.points * o.y.points],
        )?;
        p = p.region(Region::from_bool(
            &all,
            Color::hex(0xD9D9D9),
            Some("no speed keeps the margin"),
        ));
    }
    p = p.heatmap(
        Heatmap::new(grid)
            .colormap(Colormap::Viridis)
            .limits(o.speed_min, o.speed_max)
            .colorbar("highest speed (m/s)"),
    );
    if cx.is_finite() && cy.is_finite() {
        p = p.scatter(
            Scatter::new(vec![(cx, cy)])
                .marker(Marker::Diamond)
                .size(14.0)
                .color(Color::VERMILLION)
                .label(mark),
        );
    }
    Ok(Figure::single(p).title(title).size(1500, 900))
}

/// The chart's metadata.
pub fn chart_metadata(c: &HighestSpeedChart, extra: Value) -> Value {
    let mut m = extra;
    m["command"] = json!("design");
    m["wobble_version"] = json!(wobble::sweep::VERSION);
    m["chart"] = json!({
        "x": c.options.x,
        "y": c.options.y,
        "speed_min": c.options.speed_min,
        "speed_max": c.options.speed_max,
        "fraction": c.options.fraction,
        "target_margin": c.target_margin,
        "current": {"x": c.current.0, "y": c.current.1, "highest_speed": json_num(c.current.2)},
        "method": c.method,
        "speed_points": match c.method {
            wobble::design::ChartMethod::SpeedScan => json!(c.options.speed_points),
            _ => Value::Null,
        },
        "inverse_r_intervals": c.set.as_ref().map(|s| &s.intervals),
        "target_tau_tilde": c.set.as_ref().map(|s| s.target_tilde),
    });
    m
}

/// Write `design_chart.{csv|parquet,svg,png,json}`; returns the files.
pub fn write_chart_outputs(
    c: &HighestSpeedChart,
    dir: &Path,
    format: TableFormat,
    title: &str,
    meta: Value,
) -> Result<Vec<PathBuf>> {
    write_table_figure_json(
        dir,
        "design_chart",
        &chart_table(c, format)?,
        &chart_figure(c, title)?,
        meta,
    )
}
