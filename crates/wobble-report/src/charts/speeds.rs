//! Figs. 3.10 (dimensionless p̃–d̃) and 3.11 (dimensional P–D): the stability charts of
//! the delayed skater at several speeds (Tables 2.1, 3.2), built panel by panel: one
//! panel per speed (root-counting sweep, SN line, Hopf branch 0, its start) and an
//! overlay of every speed's D-shaped domain.

use super::common::*;
use super::delayed::{delayed_sweep, dimensionless_grid, table_3_2};
use anyhow::Result;
use wobble::linear::critical::{hopf_start, tau_c, v_star};
use wobble::linear::hopf_branch::{d_shape, DShape};
use wobble::sweep::gains_to_dimensional;
use wobble::{Groups, Params};
use wobble_plot::{
    Color, Dash, Figure, Grid, LegendPos, Line, Marker, Panel, RefLine, Region, Scatter,
};

/// One speed of the figure: its parameters, r, τ̃ and the D-shape of (3.4.24).
struct Speed {
    p: Params,
    r: f64,
    tt: f64,
    shape: DShape,
}

/// The speeds of the figure: Fig 3.11 at 0.5–3 m/s, Fig 3.10 around V* (3.4.32).
fn speeds(dimensional: bool, base: &Params, vstar: f64) -> Vec<Speed> {
    let vs = if dimensional {
        vec![0.5, 1.0, 1.5, 2.0, 3.0]
    } else {
        vec![0.25, vstar, 1.0, 2.0, 4.0]
    };
    vs.into_iter()
        .map(|v| {
            let mut p = *base;
            p.V = v;
            let g = Groups::new(&p);
            let (r, tt) = (g.r.unwrap_or(f64::NAN), g.tau_tilde);
            Speed {
                p,
                r,
                tt,
                shape: d_shape(r, tt),
            }
        })
        .collect()
}

/// `V* = 0.813 m/s` for V*, else `V = 2 m/s`.
fn speed_name(v: f64, vstar: f64) -> String {
    if (v - vstar).abs() < 1e-12 {
        format!("V* = {v:.3} m/s")
    } else {
        format!("V = {v} m/s")
    }
}

/// `(lo, hi)` widened by the fraction `f` of its width on both sides.
fn pad(lo: f64, hi: f64, f: f64) -> (f64, f64) {
    (lo - f * (hi - lo), hi + f * (hi - lo))
}

/// The dimensionless box holding every speed's D-shape, padded (the axes of Fig 3.10).
fn common_box(speeds: &[Speed]) -> ((f64, f64), (f64, f64)) {
    let mut c = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in speeds {
        let (p, d) = (s.shape.p_range, s.shape.d_range);
        c = (c.0.min(p.0), c.1.max(p.1), c.2.min(d.0), c.3.max(d.1));
    }
    (pad(c.0, c.1, 0.12), pad(c.2.min(0.0), c.3, 0.08))
}

/// What one speed contributes: its panel, its sweep, its comparisons, and for the
/// overlay the stable cells, the closed D-shape outline and the axes' box.
struct SpeedChart {
    panel: Panel,
    grid: NamedGrid,
    compared: Vec<Comparison>,
    stable: Grid<bool>,
    outline: Vec<(f64, f64)>,
    axes: (f64, f64, f64, f64),
}

/// The panel of speed `k`: sweep over the speed's own box (Fig 3.11) or the common box
/// (Fig 3.10), with the SN line, Hopf branch 0 and its start (3.4.25); the sweep's widest
/// stable row against the SN line (3.4.11) and the Hopf curve (3.4.24).
#[allow(clippy::too_many_arguments)]
fn speed_chart(
    name: &str,
    dimensional: bool,
    k: usize,
    s: &Speed,
    vstar: f64,
    common: ((f64, f64), (f64, f64)),
    n: usize,
    progress: ChartProgress<'_>,
) -> Result<SpeedChart> {
    let (p, r, tt) = (&s.p, s.r, s.tt);
    let vname = speed_name(p.V, vstar);
    let stage = format!("{name} {vname}");
    let (bx, by) = if dimensional {
        (
            pad(s.shape.p_range.0, s.shape.p_range.1, 0.15),
            pad(s.shape.d_range.0, s.shape.d_range.1, 0.15),
        )
    } else {
        common
    };
    let g = delayed_sweep(p, bx, by, n, &stage, progress)?;
    let to_axes = |pt: f64, dt: f64| {
        if dimensional {
            gains_to_dimensional(p, pt, dt)
        } else {
            (pt, dt)
        }
    };
    let (ax0, ay0) = to_axes(bx.0, by.0);
    let (ax1, ay1) = to_axes(bx.1, by.1);
    let stable = if dimensional {
        stable_grid_own(&g)
    } else {
        dimensionless_grid(p, &g)
    };
    let curve: Vec<(f64, f64)> = s.shape.curve.iter().map(|(a, b)| to_axes(*a, *b)).collect();
    let (psn, _) = to_axes(1.0, 0.0);
    let start = to_axes(1.0, hopf_start(r, tt).1);
    let close = curve.last().copied().unwrap_or(start);
    let (hx, hy) = clip_polyline(&curve, (ax0, ax1), (ay0, ay1), 0.0);
    let panel = Panel::new()
        .x_label(if dimensional { "P (N m)" } else { "p̃" })
        .y_label(if dimensional { "D (N m s)" } else { "d̃" })
        .x_range(ax0, ax1)
        .y_range(ay0, ay1)
        .legend(LegendPos::None)
        .title(format!("{vname} (r = {r:.2}, τ̃ = {tt:.3})"))
        .region(stable_region(&stable, "stable (root counting)"))
        .ref_line(
            RefLine::vertical(psn)
                .color(Color::BLACK)
                .dash(Dash::Solid)
                .width(2.0),
        )
        .line(Line::new(hx, hy).color(branch_color(k)).width(2.5))
        .scatter(
            Scatter::new(vec![start])
                .marker(Marker::FilledCircle)
                .size(7.0)
                .color(Color::BLACK),
        );
    // the D-shape closed: SN segment + Hopf branch
    let mut outline = vec![close, start];
    outline.extend(curve.iter().copied());
    let compared = row_comparisons(&g, p, dimensional, &vname);
    Ok(SpeedChart {
        panel,
        grid: NamedGrid {
            name: format!("{name}_V{:.3}", p.V),
            caption: format!("delayed PD model over P and D at {vname} (Tables 2.1, 3.2)"),
            grid: g,
        },
        compared,
        stable,
        outline,
        axes: (ax0, ax1, ay0, ay1),
    })
}

/// The sweep's widest stable row against the closed forms: its left edge on the SN line
/// (3.4.11), its right edge on the Hopf curve (3.4.24).
fn row_comparisons(
    g: &wobble::sweep::SweepGrid,
    p: &Params,
    dimensional: bool,
    vname: &str,
) -> Vec<Comparison> {
    let Some(j) = widest_stable_row(g) else {
        return Vec::new();
    };
    let d_row = g.spec.y.value(j);
    let (l, rgt) = stable_extent_in_row(g, j).unwrap_or((f64::NAN, f64::NAN));
    let psn_dim = gains_to_dimensional(p, 1.0, 0.0).0;
    let hopf_right = hopf_p_at_d(p, d_row);
    let unit = if dimensional { " [N m]" } else { "" };
    let conv = |x: f64| if dimensional { x } else { x / psn_dim };
    let sym = if dimensional { "P" } else { "p̃" };
    vec![
        Comparison::reference(
            format!("{vname}: left edge of the stable row D = {d_row:.3} N m s, {sym}{unit}"),
            conv(l),
            conv(psn_dim),
            "SN line (3.4.11)",
        ),
        Comparison::reference(
            format!("{vname}: right edge of the stable row D = {d_row:.3} N m s, {sym}{unit}"),
            conv(rgt),
            conv(hopf_right),
            "Hopf curve (3.4.24)",
        ),
    ]
}

/// The overlay panel: every speed's D-shape outline, the stable cells (every speed in
/// Fig 3.11, V* only in Fig 3.10) and the legend keys of the single-speed panels.
fn overlay_panel(
    dimensional: bool,
    charts: &[SpeedChart],
    speeds: &[Speed],
    vstar: f64,
    common: ((f64, f64), (f64, f64)),
) -> Panel {
    let mut overlay = Panel::new().legend(if dimensional {
        LegendPos::TopLeft
    } else {
        LegendPos::BottomRight
    });
    let mut top = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (k, (c, s)) in charts.iter().zip(speeds).enumerate() {
        top = (top.0.max(c.axes.1), top.1.max(c.axes.3));
        let shade = dimensional || (s.p.V - vstar).abs() < 1e-12;
        if shade {
            let label = if dimensional {
                "stable (root counting)"
            } else {
                "stable at V* (root counting)"
            };
            overlay = overlay.region(Region::from_bool(
                &c.stable,
                STABLE,
                if k == 0 || !dimensional {
                    Some(label)
                } else {
                    None
                },
            ));
        }
        let (ox, oy): (Vec<f64>, Vec<f64>) = c.outline.iter().copied().unzip();
        overlay = overlay.line(
            Line::new(ox, oy)
                .color(branch_color(k))
                .width(2.5)
                .label(format!("Hopf, {}", speed_name(s.p.V, vstar))),
        );
    }
    let overlay = overlay
        .line(
            Line::new(Vec::<f64>::new(), Vec::<f64>::new())
                .color(Color::BLACK)
                .width(2.0)
                .label("SN line (3.4.11)"),
        )
        .scatter(
            Scatter::new(Vec::<(f64, f64)>::new())
                .marker(Marker::FilledCircle)
                .size(7.0)
                .color(Color::BLACK)
                .label("Hopf start (3.4.25)"),
        );
    if dimensional {
        overlay
            .x_label("P (N m)")
            .y_label("D (N m s)")
            .x_range(0.0, top.0)
            .y_range(0.0, top.1)
            .title("all speeds")
    } else {
        let ((cx0, cx1), (cy0, cy1)) = common;
        overlay
            .x_label("p̃")
            .y_label("d̃")
            .x_range(cx0, cx1)
            .y_range(cy0 - 1.1 * (cy1 - cy0), cy1)
            .ref_line(
                RefLine::vertical(1.0)
                    .color(Color::BLACK)
                    .dash(Dash::Solid)
                    .width(2.0),
            )
            .title("all speeds")
    }
}

/// Figs. 3.10 (`dimensional = false`: dimensionless p̃–d̃) and 3.11 (dimensional P–D)
/// for several V.
pub fn fig3_10_or_11(
    dimensional: bool,
    n: usize,
    progress: ChartProgress<'_>,
) -> Result<ChartOutput> {
    let name = if dimensional { "fig3.11" } else { "fig3.10" };
    let base = table_3_2()?;
    let vstar = v_star(&base);
    let speeds = speeds(dimensional, &base, vstar);
    let common = common_box(&speeds);
    let mut charts = Vec::new();
    for (k, s) in speeds.iter().enumerate() {
        charts.push(speed_chart(
            name,
            dimensional,
            k,
            s,
            vstar,
            common,
            n,
            progress,
        )?);
    }
    let overlay = overlay_panel(dimensional, &charts, &speeds, vstar, common);
    let mut fig = Figure::new(2, 3).size(2400, 1500).title(if dimensional {
        "Fig. 3.11: stability charts of the delayed PD skater (Tables 2.1, 3.2: s_t = 100 N m, a = 0.05 m, τ = 0.294 s)"
    } else {
        "Fig. 3.10: dimensionless stability charts of the delayed PD skater (Tables 2.1, 3.2)"
    });
    fig = fig.panel(overlay);
    let mut grids = Vec::new();
    let mut compared = Vec::new();
    for c in charts {
        fig = fig.panel(c.panel);
        compared.extend(c.compared);
        grids.push(c.grid);
    }
    compared.push(Comparison::reference(
        "τ_c = 2/α_g [s]",
        tau_c(&base),
        0.588715,
        "thesis (3.4.29)",
    ));
    compared.push(Comparison::reference(
        "V* [m/s]",
        vstar,
        (base.s_t * base.l / (base.m * base.h * base.tan_kappa())).sqrt(),
        "(3.4.32) corrected = (3.3.15)",
    ));
    Ok(ChartOutput {
        name: name.into(),
        caption: super::FIGURES[if dimensional { 9 } else { 8 }].1.into(),
        figure: fig,
        grids,
        tables: Vec::new(),
        compared,
    })
}
