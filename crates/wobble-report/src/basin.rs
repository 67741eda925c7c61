//! The outputs of a safe-perturbation map: `basin.csv`, the heatmap figure and the JSON metadata.

use crate::charts::axis_label;
use crate::columnar::write_table_figure_json;
use crate::columnar::{Column, Table, TableFormat};
use crate::output::csv_num;
use anyhow::Result;
use serde_json::json;
use std::path::{Path, PathBuf};
use wobble::basin::{BasinMap, PushStatus};
use wobble_plot::{
    Color, Colormap, Contour, Dash, Figure, Grid, Heatmap, LegendPos, Marker, Panel, Region,
    Scatter,
};

/// basin.csv: one row per grid point.
pub fn csv(map: &BasinMap) -> Result<Vec<u8>> {
    let s = &map.spec;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "i",
        "j",
        s.x.key.as_str(),
        s.y.key.as_str(),
        "safe_push",
        "fall_push",
        "fall_time",
        "status",
        "verdict",
        "abscissa",
        "d_tilde",
        "neutral_unstable",
        "survivor_above",
        "simulations",
        "failures",
    ])?;
    let num = csv_num;
    for j in 0..s.y.points {
        for i in 0..s.x.points {
            let c = map.cell(i, j);
            w.write_record([
                i.to_string(),
                j.to_string(),
                num(s.x.value(i)),
                num(s.y.value(j)),
                num(c.push.safe),
                num(c.push.fall),
                num(c.push.fall_time),
                c.push.status.name().to_string(),
                c.verdict.map_or("undecided", |v| v.name()).to_string(),
                num(c.abscissa),
                num(c.d_tilde),
                (c.neutral_unstable as u8).to_string(),
                c.push.survivor_above.map_or(String::new(), num),
                c.push.simulations.to_string(),
                c.push.failures.to_string(),
            ])?;
        }
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// The heatmap of the safe push with the linear stability boundary (spectral abscissa = 0)
/// and, where it enters the ranges, |d̃| = 1.
pub fn figure(map: &BasinMap, title: &str) -> Result<Figure> {
    let s = &map.spec;
    let (nx, ny) = (s.x.points, s.y.points);
    let (xr, yr) = ((s.x.min, s.x.max), (s.y.min, s.y.max));
    let cap = s.push.cap();
    let safe: Vec<f64> = map
        .cells
        .iter()
        .map(|c| match c.push.status {
            PushStatus::LinearlyUnstable => f64::NAN,
            _ => c.push.safe,
        })
        .collect();
    let unstable: Vec<bool> = map
        .cells
        .iter()
        .map(|c| c.push.status == PushStatus::LinearlyUnstable)
        .collect();
    let hi = safe
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    let hi = if hi > 0.0 { hi } else { cap };
    let capped = map
        .cells
        .iter()
        .any(|c| c.push.status == PushStatus::AboveCap);
    let unit = s.push.perturbation.unit();
    let sym = s.push.perturbation.symbol();
    let mut panel = Panel::new()
        .title(title)
        .x_label(axis_label(&s.x.key))
        .y_label(axis_label(&s.y.key))
        .x_range(xr.0, xr.1)
        .y_range(yr.0, yr.1)
        .legend(LegendPos::TopRight);
    if nx >= 2 && ny >= 2 {
        if unstable.iter().any(|b| *b) {
            // grey underneath everything: the unstable cells are NaN in the heatmap, so no
            // anti-aliased seam between a grey and a coloured cell can show white
            let all = Grid::new(xr, yr, nx, ny, vec![true; nx * ny])?;
            panel = panel.region(Region::from_bool(
                &all,
                Color::hex(0xD9D9D9),
                Some("straight motion unstable (push 0)"),
            ));
        }
        let g = Grid::new(xr, yr, nx, ny, safe)?;
        panel = panel.heatmap(
            Heatmap::new(g)
                .colormap(Colormap::Viridis)
                .limits(0.0, hi)
                .colorbar(if capped {
                    format!("safe push {sym} ({unit}), top: ≥ cap")
                } else {
                    format!("safe push {sym} ({unit})")
                }),
        );
        let ab: Vec<f64> = map.cells.iter().map(|c| c.abscissa).collect();
        let ag = Grid::new(xr, yr, nx, ny, ab)?;
        panel = panel.contour(
            Contour::new(ag, vec![0.0])
                .color(Color::BLACK)
                .width(2.0)
                .label("linear stability boundary"),
        );
        let dt: Vec<f64> = map.cells.iter().map(|c| c.d_tilde.abs()).collect();
        if dt.iter().any(|v| *v >= 1.0) {
            let dg = Grid::new(xr, yr, nx, ny, dt)?;
            panel = panel.contour(
                Contour::new(dg, vec![1.0])
                    .color(Color::VERMILLION)
                    .dash(Dash::Dashed)
                    .width(2.0)
                    .label("|d̃| = 1"),
            );
        }
    }
    let nonmono: Vec<(f64, f64)> = (0..map.cells.len())
        .filter(|&k| map.cells[k].push.survivor_above.is_some())
        .map(|k| (s.x.value(k % nx), s.y.value(k / nx)))
        .collect();
    if !nonmono.is_empty() {
        panel = panel.scatter(
            Scatter::new(nonmono)
                .marker(Marker::Cross)
                .size(5.0)
                .color(Color::VERMILLION)
                .label("non-monotone (a larger push survived)"),
        );
    }
    // Shown at ~97 % of its width, so 20 px ticks read like the other figures' (~14–20
    // px as shown); the default 28 px was very large on the page (issue 20).
    Ok(Figure::single(panel).size(1100, 780).font_size(20.0))
}

/// `P = 50 N m, D = 20 N m s, τ = 0.294 s, V = 2 m/s` without the keys in `skip`.
pub fn fixed_text(p: &wobble::Params, skip: &[&str]) -> String {
    let value = |v: f64| format!("{}", (v * 1e6).round() / 1e6);
    let mut fixed: Vec<(&str, String)> = vec![
        ("V", format!("V = {} m/s", value(p.V))),
        ("P", format!("P = {} N m", value(p.P))),
        ("D", format!("D = {} N m s", value(p.D))),
        ("tau", format!("τ = {} s", value(p.tau))),
    ];
    // damped trucks are a different board: say so (the thesis's c_t = 0 goes unsaid)
    if p.c_t != 0.0 {
        fixed.push(("c_t", format!("c_t = {} N m s", value(p.c_t))));
    }
    // so is a controller other than the thesis's (issue 27): separate delays, a spread
    // delay, a torque limit, a dead zone — each named with its value
    if let Some((tp, td)) = p.separate_delays() {
        fixed.push(("tau_P", format!("τ_P = {} s", value(tp))));
        fixed.push(("tau_D", format!("τ_D = {} s", value(td))));
    }
    match (p.kernel, p.kernel_order, p.window) {
        (wobble::controller::Kernel::Gamma, Some(n), _) => fixed.push((
            "kernel_order",
            format!("gamma kernel of order {}", value(n)),
        )),
        (wobble::controller::Kernel::Window, _, Some(w)) => {
            fixed.push(("window", format!("window of width {} s", value(w))))
        }
        _ => {}
    }
    if let Some(m) = p.M_max {
        let how = p.saturation.name();
        fixed.push(("M_max", format!("M_max = {} N m ({how})", value(m))));
    }
    if let Some(phi_0) = p.phi_0 {
        fixed.push(("phi_0", format!("φ₀ = {} rad", value(phi_0))));
    }
    fixed
        .into_iter()
        .filter(|(k, _)| !skip.contains(k))
        .map(|(_, text)| text)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The columns of basin.csv, typed, for basin.parquet (same names, same order, same
/// values: empty CSV fields are nulls).
pub fn columns(map: &BasinMap) -> Vec<Column> {
    let s = &map.spec;
    let idx = |i: usize| Some(i32::try_from(i).unwrap_or(i32::MAX));
    let mut ij = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for j in 0..s.y.points {
        for i in 0..s.x.points {
            ij.0.push(idx(i));
            ij.1.push(idx(j));
            ij.2.push(s.x.value(i));
            ij.3.push(s.y.value(j));
        }
    }
    let cells = || map.cells.iter();
    let f = |g: &dyn Fn(&wobble::basin::BasinCell) -> f64| cells().map(g).collect::<Vec<f64>>();
    vec![
        Column::i32("i", ij.0),
        Column::i32("j", ij.1),
        Column::f64(s.x.key.as_str(), ij.2),
        Column::f64(s.y.key.as_str(), ij.3),
        Column::f64("safe_push", f(&|c| c.push.safe)),
        Column::f64("fall_push", f(&|c| c.push.fall)),
        Column::f64("fall_time", f(&|c| c.push.fall_time)),
        Column::str(
            "status",
            cells().map(|c| c.push.status.name().to_string()).collect(),
        ),
        Column::str(
            "verdict",
            cells()
                .map(|c| c.verdict.map_or("undecided", |v| v.name()).to_string())
                .collect(),
        ),
        Column::f64("abscissa", f(&|c| c.abscissa)),
        Column::f64("d_tilde", f(&|c| c.d_tilde)),
        Column::i32(
            "neutral_unstable",
            cells()
                .map(|c| Some(i32::from(c.neutral_unstable)))
                .collect(),
        ),
        Column::f64(
            "survivor_above",
            f(&|c| c.push.survivor_above.unwrap_or(f64::NAN)),
        ),
        Column::i32(
            "simulations",
            cells().map(|c| idx(c.push.simulations as usize)).collect(),
        ),
        Column::i32(
            "failures",
            cells().map(|c| idx(c.push.failures as usize)).collect(),
        ),
    ]
}

/// Write the three outputs (basin.csv); returns the files.
pub fn write_outputs(
    map: &BasinMap,
    dir: &Path,
    title: &str,
    meta: serde_json::Value,
) -> Result<Vec<PathBuf>> {
    write_outputs_as(map, dir, title, meta, TableFormat::Csv)
}

/// Write the three outputs with the table as basin.csv or basin.parquet; returns the files.
pub fn write_outputs_as(
    map: &BasinMap,
    dir: &Path,
    title: &str,
    meta: serde_json::Value,
    format: TableFormat,
) -> Result<Vec<PathBuf>> {
    let table = match format {
        TableFormat::Csv => Table::Csv(csv(map)?),
        TableFormat::Parquet => Table::Parquet(columns(map)),
    };
    write_table_figure_json(dir, "basin", &table, &figure(map, title)?, meta)
}

/// The metadata of a map.
pub fn metadata(map: &BasinMap, case: Option<&str>, seconds: f64) -> serde_json::Value {
    let s = &map.spec;
    let counts: serde_json::Map<String, serde_json::Value> = map
        .status_counts()
        .iter()
        .map(|(st, n)| (st.name().to_string(), json!(n)))
        .collect();
    let finite = |v: f64| if v.is_finite() { Some(v) } else { None };
    let dt: Vec<f64> = map.cells.iter().map(|c| c.d_tilde).collect();
    let dmin = dt.iter().copied().fold(f64::INFINITY, f64::min);
    let dmax = dt.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let best = map
        .cells
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.push.safe.total_cmp(&b.1.push.safe))
        .map(|(k, c)| {
            json!({
                s.x.key.clone(): s.x.value(k % s.x.points),
                s.y.key.clone(): s.y.value(k / s.x.points),
                "safe_push": c.push.safe,
            })
        });
    json!({
        "command": "basin",
        "wobble_version": wobble::sweep::VERSION,
        "model": s.model.name(),
        "case": case,
        "base_params": s.base,
        "x": s.x,
        "y": s.y,
        "push": s.push,
        "cap": s.push.cap(),
        "bracket_width": s.push.cap() / s.push.coarse as f64 / 2f64.powi(s.push.refine as i32),
        "points": map.cells.len(),
        "status_counts": counts,
        "non_monotone_points": map.cells.iter().filter(|c| c.push.survivor_above.is_some()).count(),
        "neutral_unstable_points": map.cells.iter().filter(|c| c.neutral_unstable).count(),
        "d_tilde_range": [finite(dmin), finite(dmax)],
        "simulations": map.simulations(),
        "largest_safe_push": best,
        "elapsed_seconds": seconds,
        "threads": s.threads,
        "warnings": map.warnings,
        "columns": {
            "safe_push": "largest push survived with every scanned push below it (0: straight motion linearly unstable; the cap when status is above-cap)",
            "fall_push": "smallest push that fell (upper end of the bisection bracket)",
            "fall_time": "time of the fall of fall_push [s]",
            "survivor_above": "a coarse push above the first fall that was survived (non-monotone), if any",
            "neutral_unstable": "1 where |d̃| ≥ 1 (unstable difference operator)",
        },
    })
}

#[cfg(test)]
mod fixed_text_tests {
    /// The title of a damped board's map names c_t (it read as the thesis's board); an
    /// undamped one stays as it was.
    #[test]
    fn damped_trucks_are_named_in_the_title() {
        let mut p = wobble::cases::get("E.1").unwrap().params;
        assert_eq!(
            super::fixed_text(&p, &["V", "tau"]),
            format!("P = {} N m, D = {} N m s", p.P, p.D)
        );
        p.c_t = 1.5;
        assert!(super::fixed_text(&p, &["V", "tau"]).ends_with(", c_t = 1.5 N m s"));
        assert!(!super::fixed_text(&p, &["c_t"]).contains("c_t"));
        // a controller other than the thesis's is named with its values (issue 27)
        let mut q = wobble::Params::default();
        q.set("M_max", 3.0).unwrap();
        q.set("tau_D", 0.3).unwrap();
        let t = super::fixed_text(&q, &["V", "P"]);
        assert!(t.contains("M_max = 3 N m (hard)"), "{t}");
        assert!(t.contains("τ_P = 0.294 s, τ_D = 0.3 s"), "{t}");
        assert!(!super::fixed_text(&q, &["M_max"]).contains("M_max"));
    }
}
