//! Types and helpers shared by the figure builders.
#![allow(non_snake_case)]

pub use crate::compare::{Comparison, Table};
use anyhow::{Context, Result};
use wobble::linear::critical::s_t_c_at;
pub use wobble::linear::hopf_branch::{hopf_branch, hopf_branch_dimensional, hopf_p_at_d};
use wobble::sweep::{self, gains_to_dimensional, SweepGrid, SweepOptions};
use wobble::ModelKind;
use wobble_plot::{Color, Dash, Figure, Grid, LegendPos, Line, Panel, RefLine, Region};

/// Progress of a chart: (stage, points done, points in the stage).
pub type ChartProgress<'a> = &'a (dyn Fn(&str, usize, usize) + Sync);

/// A sweep grid with the file stem it is written under.
#[derive(Debug, Clone)]
pub struct NamedGrid {
    /// File stem (`fig3.11_V1`): written as `STEM.csv` and `STEM.json`.
    pub name: String,
    /// What the grid is.
    pub caption: String,
    /// The grid.
    pub grid: SweepGrid,
}

/// Everything a figure builder produces.
#[derive(Debug, Clone)]
pub struct ChartOutput {
    /// File stem of the figure (`fig3.11`).
    pub name: String,
    /// One-line description.
    pub caption: String,
    /// The figure.
    pub figure: Figure,
    /// Sweeps behind the shaded domains.
    pub grids: Vec<NamedGrid>,
    /// Closed-form curves and maps.
    pub tables: Vec<Table>,
    /// Numbers to compare with the thesis.
    pub compared: Vec<Comparison>,
}

impl ChartOutput {
    /// The notes of its sweeps ([`wobble::sweep::SweepGrid::notes`]: what torque limits do
    /// to a chart), each once, in order.
    pub fn notes(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for n in self.grids.iter().flat_map(|g| g.grid.notes()) {
            if !out.contains(&n) {
                out.push(n);
            }
        }
        out
    }
}

/// Axis label of a parameter key, in the thesis's symbols and units: `symbol (unit)` from
/// the one metadata table [`wobble::params::PARAMETERS`] (`tau_P` reads `τ_P (s)`), the key
/// itself for a key the table does not hold.
pub fn axis_label(key: &str) -> String {
    wobble::params::param_info(key).map_or_else(|| key.to_string(), |i| i.label())
}

/// Grey for the stable domain.
pub const STABLE: Color = Color::STABLE_GREY;
/// Red of (3.3.13a).
pub const RED: Color = Color::hex(0xC0392B);
/// Blue of (3.3.13b).
pub const BLUE: Color = Color::BLUE;

/// Run one sweep, reporting progress under `stage`.
pub fn run(stage: &str, spec: &SweepOptions, progress: ChartProgress<'_>) -> Result<SweepGrid> {
    sweep::sweep(spec, &|d, t| progress(stage, d, t)).with_context(|| stage.to_string())
}

/// The stable cells of a sweep as a plot grid, with the node range mapped to `x`, `y`
/// (for dimensionless axes; the maps are linear).
pub fn stable_grid(g: &SweepGrid, x: (f64, f64), y: (f64, f64)) -> Grid<bool> {
    Grid {
        x,
        y,
        nx: g.nx(),
        ny: g.ny(),
        values: g.stable_mask(),
    }
}

/// The stable cells on the sweep's own axes.
pub fn stable_grid_own(g: &SweepGrid) -> Grid<bool> {
    stable_grid(
        g,
        (g.spec.x.min, g.spec.x.max),
        (g.spec.y.min, g.spec.y.max),
    )
}

/// The grey stable region with its legend label.
pub fn stable_region(grid: &Grid<bool>, label: &str) -> Region {
    Region::from_bool(grid, STABLE, Some(label))
}

/// A polyline split where it leaves a box (with a margin), so that nothing is drawn far
/// off the chart and the line breaks cleanly at the border.
pub fn clip_polyline(
    pts: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
    margin: f64,
) -> (Vec<f64>, Vec<f64>) {
    let (mx, my) = (margin * (x.1 - x.0), margin * (y.1 - y.0));
    let inside =
        |p: &(f64, f64)| p.0 >= x.0 - mx && p.0 <= x.1 + mx && p.1 >= y.0 - my && p.1 <= y.1 + my;
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let mut last_in = false;
    for (k, p) in pts.iter().enumerate() {
        let now_in = inside(p);
        let prev_in = k > 0 && inside(&pts[k - 1]);
        let next_in = k + 1 < pts.len() && inside(&pts[k + 1]);
        if now_in || prev_in || next_in {
            if !last_in && !xs.is_empty() {
                xs.push(f64::NAN);
                ys.push(f64::NAN);
            }
            xs.push(p.0);
            ys.push(p.1);
            last_in = true;
        } else {
            last_in = false;
        }
    }
    (xs, ys)
}

/// Colours of Hopf branches k = 0, 1, 2, ….
pub fn branch_color(k: usize) -> Color {
    [
        Color::VERMILLION,
        Color::BLUE,
        Color::GREEN,
        Color::PURPLE,
        Color::ORANGE,
        Color::SKY_BLUE,
    ][k % 6]
}

/// For row `j` of a sweep, the extent [first, last] of stable x values, if any.
pub fn stable_extent_in_row(g: &SweepGrid, j: usize) -> Option<(f64, f64)> {
    let xs: Vec<f64> = (0..g.nx())
        .filter(|&i| g.cell(i, j).is_stable())
        .map(|i| g.spec.x.value(i))
        .collect();
    Some((*xs.first()?, *xs.last()?))
}

/// The row of a sweep with the most stable cells.
pub fn widest_stable_row(g: &SweepGrid) -> Option<usize> {
    (0..g.ny())
        .map(|j| (j, (0..g.nx()).filter(|&i| g.cell(i, j).is_stable()).count()))
        .filter(|(_, n)| *n > 0)
        .max_by_key(|(j, n)| (*n, usize::MAX - *j))
        .map(|(j, _)| j)
}

/// Generic chart of any sweep.
/// The name of a custom sweep's chart (the stem of its files): `sweep_MODEL_X_Y`.
pub fn sweep_name(spec: &SweepOptions) -> String {
    format!("sweep_{}_{}_{}", spec.model.name(), spec.x.key, spec.y.key)
}

pub fn sweep_chart(spec: SweepOptions, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let g = run("sweep", &spec, progress)?;
    let (xk, yk) = (spec.x.key.as_str(), spec.y.key.as_str());
    let region = count_region(&g);
    let xr = (spec.x.min, spec.x.max);
    let yr = (spec.y.min, spec.y.max);
    let mut panel = Panel::new()
        .x_label(axis_label(xk))
        .y_label(axis_label(yk))
        .x_range(xr.0, xr.1)
        .y_range(yr.0, yr.1)
        .legend(LegendPos::Outside)
        .region(region);
    let mut compared = Vec::new();
    let mut tables = Vec::new();
    let p = spec.base;
    // overlays for the planes the thesis charts
    match (spec.model, xk, yk) {
        (ModelKind::SelfBalancing | ModelKind::ConstantSpeed | ModelKind::Rigid, "V", "s_t") => {
            let v: Vec<f64> = (0..=400)
                .map(|k| xr.0 + (xr.1 - xr.0) * k as f64 / 400.0)
                .collect();
            let s: Vec<f64> = v.iter().map(|&v| s_t_c_at(&p, v)).collect();
            let (xs, ys) = clip_polyline(&v.into_iter().zip(s).collect::<Vec<_>>(), xr, yr, 0.02);
            panel = panel.line(
                Line::new(xs, ys)
                    .color(Color::BLACK)
                    .width(2.5)
                    .label("s_{t,c}(V) (2.1.47a)"),
            );
        }
        (ModelKind::DelayedPd, "P", "D") | (ModelKind::DelayedPd, "D", "P") => {
            let swap = xk == "D";
            let (psn, d1) = gains_to_dimensional(&p, 1.0, 1.0);
            if psn.is_finite() && d1.is_finite() {
                let sn = if swap {
                    RefLine::horizontal(psn)
                } else {
                    RefLine::vertical(psn)
                };
                panel = panel.ref_line(
                    sn.color(Color::BLACK)
                        .dash(Dash::Solid)
                        .label("SN: P = P_{SN} (3.4.11)"),
                );
                let (lo, hi) = if swap { xr } else { yr };
                // |d̃| = 1 and the Hopf curves (3.4.24) belong to the undamped neutral
                // (3.4.8); on damped trucks (c_t > 0) only the SN line (D(0) = k − g) holds
                let undamped = p.c_t == 0.0;
                let inside: Vec<f64> = [d1, -d1]
                    .into_iter()
                    .filter(|d| undamped && *d > lo && *d < hi)
                    .collect();
                for (k, dd) in inside.into_iter().enumerate() {
                    let l = if swap {
                        RefLine::vertical(dd)
                    } else {
                        RefLine::horizontal(dd)
                    };
                    let l = l.color(Color::GREY).dash(Dash::Dotted);
                    panel = panel.ref_line(if k == 0 { l.label("|d̃| = 1") } else { l });
                }
                for k in (0..4).filter(|_| undamped) {
                    let pts: Vec<(f64, f64)> = hopf_branch_dimensional(&p, k, 4000)
                        .into_iter()
                        .map(|(a, b)| if swap { (b, a) } else { (a, b) })
                        .collect();
                    let (xs, ys) = clip_polyline(&pts, xr, yr, 0.02);
                    if xs.is_empty() {
                        continue;
                    }
                    panel = panel.line(
                        Line::new(xs, ys)
                            .color(branch_color(k))
                            .width(2.0)
                            .label(format!("Hopf (3.4.24), k = {k}")),
                    );
                }
                compared.push(Comparison::reference(
                    "P_SN (3.4.11) [N m]",
                    psn,
                    wobble::linear::critical::P_c(&p).unwrap_or(f64::NAN),
                    "closed form (3.3.14)",
                ));
            }
        }
        (ModelKind::DelayedPd, "tau_P", "tau_D") | (ModelKind::DelayedPd, "tau_D", "tau_P") => {
            let (lines, table) =
                delay_plane_overlay(&p, xk == "tau_D", xr, yr, &sweep_name(&spec))?;
            for l in lines {
                panel = panel.line(l);
            }
            tables.extend(table);
        }
        _ => {}
    }
    // torque limits: the figure says so in one line, as the text and JSON say it in full
    if let Some(label) = spec.limits_label() {
        panel = panel.title(label);
    }
    let symbol = |k: &str| {
        wobble::params::param_info(k).map_or_else(|| k.to_string(), |i| i.symbol.to_string())
    };
    let fig = Figure::single(panel).size(1300, 800).title(format!(
        "{} model: stability in the {}–{} plane",
        spec.model.name(),
        symbol(xk),
        symbol(yk)
    ));
    let name = sweep_name(&spec);
    Ok(ChartOutput {
        caption: format!(
            "sweep of the {} model over {xk} and {yk}",
            spec.model.name()
        ),
        figure: fig,
        grids: vec![NamedGrid {
            name: format!("{name}_grid"),
            caption: "the sweep".into(),
            grid: g,
        }],
        tables,
        compared,
        name,
    })
}

/// The delay plane's stability crossing curves (τ_P(ω), τ_D(ω)) in closed form
/// ([`wobble::linear::two_delays::plane_curves`], Gu–Niculescu–Chen) as lines over the
/// map, with ticks on the side where the crossing pair has Re λ > 0 (the direction of the
/// gradient (Re dλ/dτ_P, Re dλ/dτ_D): crossing the curve that way adds two unstable
/// roots), and as the table `NAME_crossing_curves` (one row per
/// point: curve, branch, 2π shifts, ω, τ_P, τ_D, Re dλ/dτ_P, Re dλ/dτ_D). `swap`: τ_D on
/// the x axis. None (no lines, no table) where the plane has no curves at these gains (a
/// gain 0, damped trucks: the map alone says it).
pub fn delay_plane_overlay(
    p: &wobble::Params,
    swap: bool,
    xr: (f64, f64),
    yr: (f64, f64),
    name: &str,
) -> Result<(Vec<Line>, Option<Table>)> {
    let (tp_r, td_r) = if swap { (yr, xr) } else { (xr, yr) };
    let Ok(curves) = wobble::linear::two_delays::plane_curves(p, tp_r.1.max(0.0), td_r.1.max(0.0))
    else {
        return Ok((Vec::new(), None));
    };
    let mut table = Table::new(
        format!("{name}_crossing_curves"),
        &[
            "curve",
            "branch",
            "u",
            "v",
            "omega",
            "tau_P",
            "tau_D",
            "re_dlambda_dtau_P",
            "re_dlambda_dtau_D",
        ],
    );
    // the curves as one line (NaN between curves), and short ticks towards the side where
    // the crossing pair has Re λ > 0, every 6 % of the box along each curve (the library's
    // `direction_ticks`, in (τ_P, τ_D): swapped with the axes)
    let orient = |(a, b): (f64, f64)| if swap { (b, a) } else { (a, b) };
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let gap = (f64::NAN, f64::NAN);
    for (k, c) in curves.iter().enumerate() {
        for pt in &c.points {
            table.push(vec![
                (k as f64).into(),
                f64::from(c.branch).into(),
                (c.shift.0 as f64).into(),
                (c.shift.1 as f64).into(),
                pt.omega.into(),
                pt.tau_p.into(),
                pt.tau_d.into(),
                pt.re_dlambda_dtau_p.into(),
                pt.re_dlambda_dtau_d.into(),
            ]);
            pts.push(orient((pt.tau_p, pt.tau_d)));
        }
        pts.push(gap);
    }
    let ticks: Vec<(f64, f64)> =
        wobble::linear::two_delays::direction_ticks(&curves, tp_r, td_r, 0.06, 0.018)
            .into_iter()
            .flat_map(|(a, b)| [orient(a), orient(b), gap])
            .collect();
    let mut lines = Vec::new();
    let (xs, ys) = clip_polyline(&pts, xr, yr, 0.02);
    if xs.iter().any(|x| x.is_finite()) {
        lines.push(
            Line::new(xs, ys)
                .color(Color::BLACK)
                .width(2.5)
                .label("crossing curve (Gu–Niculescu–Chen)"),
        );
        let (tx, ty): (Vec<f64>, Vec<f64>) = ticks.into_iter().unzip();
        lines.push(
            Line::new(tx, ty)
                .color(Color::BLACK)
                .width(1.5)
                .label("tick: side where that root pair is unstable"),
        );
    }
    Ok((lines, (!table.rows.is_empty()).then_some(table)))
}

/// Stable cells grey, unstable ones by their number of unstable roots (light to dark),
/// essentially unstable or undecided cells hatched-light; only categories that occur.
pub fn count_region(g: &SweepGrid) -> Region {
    let mut grid = g.map_counts();
    // 1, 2 and ≥ 3 unstable roots (near |d̃| = 1 the count grows without bound)
    for v in grid.values.iter_mut() {
        if *v != u32::MAX && *v > 3 {
            *v = 3;
        }
    }
    let used: std::collections::BTreeSet<u32> = grid.values.iter().copied().collect();
    let mut r = Region::new(grid);
    let styles = [
        (0, STABLE, "stable (root count)"),
        (1, Color::hex(0xFDE0C5), "1 unstable root"),
        (2, Color::hex(0xF6B88A), "2 unstable roots"),
        (3, Color::hex(0xE08A4B), "≥ 3 unstable roots"),
        (
            u32::MAX,
            Color::hex(0xD6E4F0),
            "|d̃| ≥ 1 (essentially unstable) or undecided",
        ),
    ];
    for (v, c, label) in styles {
        if used.contains(&v) {
            r = r.category(v, Some(c), Some(label));
        }
    }
    r
}

/// Counts of unstable roots as a plot grid (u32::MAX: undefined).
pub trait CountGrid {
    fn map_counts(&self) -> Grid<u32>;
}

impl CountGrid for SweepGrid {
    fn map_counts(&self) -> Grid<u32> {
        Grid {
            x: (self.spec.x.min, self.spec.x.max),
            y: (self.spec.y.min, self.spec.y.max),
            nx: self.nx(),
            ny: self.ny(),
            values: self
                .cells
                .iter()
                .map(|c| {
                    if c.is_stable() {
                        0
                    } else {
                        match c.unstable {
                            Some(0) | None => u32::MAX,
                            Some(n) => n,
                        }
                    }
                })
                .collect(),
        }
    }
}
