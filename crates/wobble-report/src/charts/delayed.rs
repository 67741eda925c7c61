//! Figs. 3.6–3.11: the PD skater with reflex delay.
#![allow(non_snake_case)]

use super::common::*;
use anyhow::Result;
use wobble::linear::critical::{
    existence_margin, hopf_start, omega_squared, s_t_tilde_c, tau_c, v_star, TAU_TILDE_C,
};
use wobble::linear::hopf_branch::d_shape;
use wobble::linear::searches::r_min_by_search;
use wobble::sweep::{
    crossing_count, gains_to_dimensional, gains_to_dimensionless, map_grid, stable_gains_exist,
    SweepAxis, SweepGrid, SweepOptions,
};
use wobble::{cases, Groups, ModelKind, Params};
use wobble_plot::{
    Annotation, Color, Contour, Dash, Figure, Grid, HAlign, LegendPos, Line, Marker, Panel,
    RefLine, Region, Scatter, VAlign,
};

pub(super) fn table_3_2() -> Result<Params> {
    Ok(cases::get("table-3.2")?.params)
}

fn lin(a: f64, b: f64, k: usize, n: usize) -> f64 {
    a + (b - a) * k as f64 / (n - 1).max(1) as f64
}

/// Fig. 3.6: the number of positive ω̃² of (3.4.17)–(3.4.19) in the p̃²–d̃² plane.
pub fn fig3_6(n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let (x0, x1, y0, y1) = (0.0, 2.0, 0.0, 2.0);
    let mut fig = Figure::new(1, 3)
        .size(2400, 850)
        .title("Fig. 3.6: number of positive solutions ω̃^2 of (3.4.17), domains I–III of Table 3.1 (white: none)");
    let mut compared = Vec::new();
    let mut tables = Vec::new();
    for (idx, r2) in [0.1f64, 0.25, 5.0].into_iter().enumerate() {
        let r = r2.sqrt();
        let stage = format!("fig3.6 r² = {r2}");
        let vals = map_grid(
            n,
            n,
            |i, j| {
                let (pt, dt) = (lin(x0, x1, i, n).sqrt(), lin(y0, y1, j, n).sqrt());
                let table = omega_squared(pt, dt, r).positive.len() as u32;
                let counted = crossing_count(pt, dt, r).map_or(u32::MAX, |c| c as u32);
                (table, counted)
            },
            &|d, t| progress(&stage, d, t),
        );
        let agree = vals.iter().filter(|(a, b)| a == b).count() as f64 / vals.len() as f64;
        compared.push(Comparison::reference(
            format!("r² = {r2}: fraction of cells where Table 3.1/(3.4.19) and |P(iω)| = |Q(iω)| (crossing_frequencies) give the same count"),
            agree,
            1.0,
            "independent count",
        ));
        let counts: Vec<u32> = vals.iter().map(|v| v.0).collect();
        let grid = Grid::new((x0, x1), (y0, y1), n, n, counts.clone())?;
        let region = Region::new(grid)
            .category(0, None, Some("0 solutions"))
            .category(1, Some(Color::hex(0xC6DBEF)), Some("1 solution"))
            .category(2, Some(Color::hex(0x6BAED6)), Some("2 solutions"));
        // discriminant o₁² − 4 o₀ o₂
        let disc = Grid::from_fn((x0, x1), (y0, y1), n, n, |x, y| {
            omega_squared(x.sqrt(), y.sqrt(), r).discriminant
        });
        let o1: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let x = lin(x0, x1, k, 201);
                (x, (2.0 - x / r2) / r2)
            })
            .collect();
        let (ox, oy) = clip_polyline(&o1, (x0, x1), (y0, y1), 0.0);
        let mut panel = Panel::new()
            .x_label("p̃^2")
            .y_label("d̃^2")
            .x_range(x0, x1)
            .y_range(y0, y1)
            .legend(if idx == 1 {
                LegendPos::TopRight
            } else {
                LegendPos::None
            })
            .title(format!("r^2 = {r2}"))
            .region(region)
            .ref_line(
                RefLine::vertical(1.0)
                    .color(Color::BLACK)
                    .dash(Dash::Solid)
                    .width(2.0)
                    .label("o_0 = 0 (p̃^2 = 1)"),
            )
            .ref_line(
                RefLine::horizontal(1.0)
                    .color(Color::BLACK)
                    .dash(Dash::Dashed)
                    .width(2.0)
                    .label("o_2 = 0 (d̃^2 = 1)"),
            )
            .line(
                Line::new(ox, oy)
                    .color(Color::VERMILLION)
                    .dash(Dash::DashDot)
                    .width(2.0)
                    .label("o_1 = 0"),
            )
            .contour(
                Contour::new(disc, vec![0.0])
                    .color(Color::PURPLE)
                    .width(2.5)
                    .label("o_1^2 − 4 o_0 o_2 = 0"),
            );
        // domain numerals of Table 3.1
        let mut label_at = |dom: u8, txt: &str| {
            let (mut sx, mut sy, mut c) = (0.0, 0.0, 0usize);
            for j in 0..n {
                for i in 0..n {
                    let (x, y) = (lin(x0, x1, i, n), lin(y0, y1, j, n));
                    let o = omega_squared(x.sqrt(), y.sqrt(), r);
                    if o.table_3_1_domain == Some(dom) && counts[j * n + i] > 0 {
                        sx += x;
                        sy += y;
                        c += 1;
                    }
                }
            }
            if c > 0 {
                panel = std::mem::take(&mut panel).annotate(
                    Annotation::new(sx / c as f64, sy / c as f64, txt)
                        .size(1.4)
                        .color(Color::BLACK),
                );
            }
        };
        label_at(1, "I");
        label_at(2, "II");
        label_at(3, "III");
        fig = fig.panel(panel);
        tables.push(Table::numbers(
            format!("fig3.6_r2_{r2}"),
            &[
                "p_tilde_sq",
                "d_tilde_sq",
                "solutions",
                "crossing_frequencies",
            ],
            (0..n * n)
                .step_by(1)
                .map(|k| {
                    let (i, j) = (k % n, k / n);
                    vec![
                        lin(x0, x1, i, n),
                        lin(y0, y1, j, n),
                        vals[k].0 as f64,
                        vals[k].1 as f64,
                    ]
                })
                .collect(),
        ));
    }
    Ok(ChartOutput {
        name: "fig3.6".into(),
        caption: super::FIGURES[4].1.into(),
        figure: fig,
        grids: Vec::new(),
        tables,
        compared,
    })
}

/// A P–D sweep of the delayed skater over a box given in dimensionless gains.
pub(super) fn delayed_sweep(
    p: &Params,
    pt: (f64, f64),
    dt: (f64, f64),
    n: usize,
    stage: &str,
    progress: ChartProgress<'_>,
) -> Result<SweepGrid> {
    let (P0, D0) = gains_to_dimensional(p, pt.0, dt.0);
    let (P1, D1) = gains_to_dimensional(p, pt.1, dt.1);
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        *p,
        SweepAxis::new("P", P0.min(P1), P0.max(P1), n)?,
        SweepAxis::new("D", D0.min(D1), D0.max(D1), n)?,
    )?
    // the figures show the verdict and the root count, not the abscissa: the root count
    // alone decides them (issue 18; the grid's metadata says the abscissa was not computed)
    .abscissa(false);
    run(stage, &spec, progress)
}

/// The sweep's grid in dimensionless axes.
pub(super) fn dimensionless_grid(p: &Params, g: &SweepGrid) -> Grid<bool> {
    let (a, b) = gains_to_dimensionless(p, g.spec.x.min, g.spec.y.min);
    let (c, d) = gains_to_dimensionless(p, g.spec.x.max, g.spec.y.max);
    stable_grid(g, (a, c), (b, d))
}

/// Fig. 3.7: the structure of the delayed chart for r = 2, τ̃ = 1.
pub fn fig3_7(n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    // Table 3.2 at V = V* with a chosen so that r = r_min = 2, and τ so that τ̃ = 1
    let mut p = table_3_2()?;
    p.V = v_star(&p);
    let r0 = Groups::new(&p).r.unwrap_or(f64::NAN);
    p.a *= r0 / 2.0;
    p.tau = 1.0 / Groups::new(&p).alpha_g;
    let g0 = Groups::new(&p);
    let (r, tt) = (g0.r.unwrap_or(f64::NAN), g0.tau_tilde);
    let (x0, x1, y0, y1) = (-8.0, 12.0, -1.6, 1.6);
    let g = delayed_sweep(&p, (x0, x1), (y0, y1), n, "fig3.7", progress)?;
    let mut panel = Panel::new()
        .x_label("p̃")
        .y_label("d̃")
        .x_range(x0, x1)
        .y_range(y0, y1)
        .legend(LegendPos::Outside)
        .region(stable_region(
            &dimensionless_grid(&p, &g),
            "stable (root counting)",
        ))
        .ref_line(
            RefLine::vertical(1.0)
                .color(Color::BLACK)
                .dash(Dash::Solid)
                .width(2.5)
                .label("SN: p̃ = 1 (3.4.11)"),
        )
        .ref_line(
            RefLine::horizontal(1.0)
                .color(Color::GREY)
                .dash(Dash::Dotted)
                .width(1.5)
                .label("|d̃| = 1 (difference operator)"),
        )
        .ref_line(
            RefLine::horizontal(-1.0)
                .color(Color::GREY)
                .dash(Dash::Dotted)
                .width(1.5),
        );
    let mut rows = Vec::new();
    for k in 0..6 {
        let pts = hopf_branch(r, tt, k, 3000);
        for (a, b) in &pts {
            rows.push(vec![k as f64, *a, *b]);
        }
        let (xs, ys) = clip_polyline(&pts, (x0, x1), (y0, y1), 0.01);
        if xs.is_empty() {
            continue;
        }
        panel = panel.line(
            Line::new(xs, ys)
                .color(branch_color(k))
                .width(2.2)
                .label(format!("Hopf (3.4.24), ω̃τ̃ ∈ {}", branch_interval(k))),
        );
    }
    // the asymptote (3.4.26) p̃ = r ω̃ sin ω̃τ̃, d̃ = −cos ω̃τ̃ (on the ellipse (3.4.27))
    let asym: Vec<(f64, f64)> = (0..=6000)
        .map(|s| {
            let w = std::f64::consts::PI / tt * (1.0 + 5.0 * s as f64 / 6000.0);
            (r * w * (w * tt).sin(), -(w * tt).cos())
        })
        .collect();
    let (ax, ay) = clip_polyline(&asym, (x0, x1), (y0, y1), 0.01);
    panel = panel.line(
        Line::new(ax, ay)
            .color(Color::BLACK)
            .dash(Dash::Dashed)
            .width(1.2)
            .label("asymptote: p̃^2/(r^2ω̃^2) + d̃^2 = 1 (3.4.27)"),
    );
    let (_, d_h0) = hopf_start(r, tt);
    panel = panel.scatter(
        Scatter::new(vec![(1.0, d_h0)])
            .marker(Marker::FilledCircle)
            .size(9.0)
            .color(Color::BLACK)
            .label("start (1, (rτ̃ − 1)/r^2) (3.4.25)"),
    );
    // sweep vs closed form: the stable cells next to the SN line
    let mut compared = vec![
        Comparison::reference("r", r, 2.0, "chosen"),
        Comparison::reference("τ̃", tt, 1.0, "chosen"),
    ];
    let i_first = (0..g.nx()).find(|&i| (0..g.ny()).any(|j| g.cell(i, j).is_stable()));
    if let Some(i) = i_first {
        let (pt, _) = gains_to_dimensionless(&p, g.spec.x.value(i), 0.0);
        compared.push(Comparison::reference(
            "leftmost stable p̃ in the sweep",
            pt,
            1.0,
            "SN line (3.4.11)",
        ));
        let ds: Vec<f64> = (0..g.ny())
            .filter(|&j| g.cell(i, j).is_stable())
            .map(|j| gains_to_dimensionless(&p, 0.0, g.spec.y.value(j)).1)
            .collect();
        // the Hopf curve (3.4.24) crosses the column p̃ = pt at the lower and upper edge
        // of the D-shaped domain: compare the sweep's edges there
        let shape = d_shape(r, tt).curve;
        let mut edges: Vec<f64> = shape
            .windows(2)
            .filter(|w| (w[0].0 - pt) * (w[1].0 - pt) <= 0.0 && w[0].0 != w[1].0)
            .map(|w| w[0].1 + (pt - w[0].0) / (w[1].0 - w[0].0) * (w[1].1 - w[0].1))
            .collect();
        edges.sort_by(|a, b| a.total_cmp(b));
        if let (Some(lo), Some(hi)) = (edges.first(), edges.last()) {
            compared.push(Comparison::reference(
                format!("lowest stable d̃ at p̃ = {pt:.4} (sweep)"),
                ds[0],
                *lo,
                "Hopf curve (3.4.24) at the same p̃",
            ));
            compared.push(Comparison::reference(
                format!("highest stable d̃ at p̃ = {pt:.4} (sweep)"),
                ds[ds.len() - 1],
                *hi,
                "Hopf curve (3.4.24) at the same p̃",
            ));
        }
    }
    let fig = Figure::single(panel.title(format!("r = {r:.3}, τ̃ = {tt:.3}")))
        .size(1700, 900)
        .title("Fig. 3.7: structure of the stability chart of the delayed PD skater");
    Ok(ChartOutput {
        name: "fig3.7".into(),
        caption: super::FIGURES[5].1.into(),
        figure: fig,
        grids: vec![NamedGrid {
            name: "fig3.7_grid".into(),
            caption: format!("delayed PD model over P and D, r = {r:.4}, τ̃ = {tt:.4}"),
            grid: g,
        }],
        tables: vec![Table::numbers(
            "fig3.7_hopf",
            &["branch", "p_tilde", "d_tilde"],
            rows,
        )],
        compared,
    })
}

fn branch_interval(k: usize) -> String {
    let m = |j: usize| match j {
        0 => "0".to_string(),
        1 => "π".to_string(),
        j => format!("{j}π"),
    };
    format!("[{}, {})", m(k), m(k + 1))
}

/// Fig. 3.8: (a) where (3.4.28) holds in the (r, τ̃) plane against where root counting
/// finds stable gains; (b) r against α_V for α_st = 0.2, α_g = 3, θ_a = ±0.5, θ_h = 3.
pub fn fig3_8(n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let nr = (n / 2).clamp(40, 400) & !1; // even: r = 0 is not a node
    let nt = (n / 3).clamp(30, 300);
    let (r0, r1, t0, t1) = (-4.0, 4.0, 0.02, 2.6);
    let vals = map_grid(
        nr,
        nt,
        |i, j| {
            let (r, tt) = (lin(r0, r1, i, nr), lin(t0, t1, j, nt));
            let formula = existence_margin(r, tt) > 0.0;
            let counted = stable_gains_exist(r, tt, 24).is_some();
            (formula as u32) | ((counted as u32) << 1)
        },
        &|d, t| progress("fig3.8 (r, τ̃) plane", d, t),
    );
    let grid = Grid::new((r0, r1), (t0, t1), nr, nt, vals.clone())?;
    let region = Region::new(grid)
        .category(
            3,
            Some(STABLE),
            Some("(3.4.28) holds, root counting finds stable gains"),
        )
        .category(
            1,
            Some(Color::hex(0xF4A582)),
            Some("(3.4.28) holds, no stable gains found"),
        )
        .category(
            2,
            Some(Color::hex(0x92C5DE)),
            Some("root counting finds stable gains, (3.4.28) fails"),
        );
    // the zero set of (3.4.28): τ̃ = 1/r ± √(2 − 1/r²)
    let mut up = Vec::new();
    let mut lo = Vec::new();
    for k in 0..=4000 {
        let r = lin(r0, r1, k, 4001);
        let q = 2.0 - 1.0 / (r * r);
        if q >= 0.0 && r != 0.0 {
            up.push((r, 1.0 / r + q.sqrt()));
            lo.push((r, 1.0 / r - q.sqrt()));
        } else {
            up.push((f64::NAN, f64::NAN));
            lo.push((f64::NAN, f64::NAN));
        }
    }
    let (ux, uy) = clip_polyline(&up, (r0, r1), (t0, t1), 0.0);
    let (lx, ly) = clip_polyline(&lo, (r0, r1), (t0, t1), 0.0);
    let pa = Panel::new()
        .x_label("r")
        .y_label("τ̃")
        .x_range(r0, r1)
        .y_range(t0, t1)
        .legend(LegendPos::Outside)
        .title("existence of a stable p̃–d̃ domain")
        .region(region)
        .line(
            Line::new(ux, uy)
                .color(Color::BLACK)
                .width(2.2)
                .label("(3.4.28) = 0"),
        )
        .line(Line::new(lx, ly).color(Color::BLACK).width(2.2))
        .ref_line(
            RefLine::horizontal(TAU_TILDE_C)
                .color(Color::VERMILLION)
                .dash(Dash::Dashed)
                .width(2.0)
                .label("τ̃_c = 2 (3.4.29)"),
        )
        .ref_line(
            RefLine::vertical(1.0)
                .color(Color::GREY)
                .dash(Dash::Dotted)
                .width(1.5)
                .label("r = ±1"),
        )
        .ref_line(
            RefLine::vertical(-1.0)
                .color(Color::GREY)
                .dash(Dash::Dotted)
                .width(1.5),
        );
    // (b) r(α_V)
    let (ast, ag, th) = (0.2f64, 3.0f64, 3.0f64);
    let r_of = |av: f64, ta: f64| (ast * ast + av * av * th) / (ag * av * ta);
    let (v0, v1) = (0.0, 2.0);
    let mut pb = Panel::new()
        .x_label("r")
        .y_label("α_V (1/s)")
        .x_range(r0, r1)
        .y_range(v0, v1)
        .legend(LegendPos::Outside)
        .title("r against α_V: α_{st} = 0.2 1/s, α_g = 3 1/s, θ_h = 3")
        .ref_line(
            RefLine::vertical(1.0)
                .color(Color::GREY)
                .dash(Dash::Dotted)
                .width(1.5),
        )
        .ref_line(
            RefLine::vertical(-1.0)
                .color(Color::GREY)
                .dash(Dash::Dotted)
                .width(1.5),
        );
    let mut rmin_num = f64::INFINITY;
    for (ta, col) in [(0.5, Color::BLUE), (-0.5, Color::VERMILLION)] {
        let pts: Vec<(f64, f64)> = (1..=4000)
            .map(|k| {
                let av = v1 * k as f64 / 4000.0;
                (r_of(av, ta), av)
            })
            .collect();
        if ta > 0.0 {
            rmin_num = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        }
        let (xs, ys) = clip_polyline(&pts, (r0, r1), (v0, v1), 0.0);
        pb = pb.line(
            Line::new(xs, ys)
                .color(col)
                .width(2.5)
                .label(format!("θ_a = {ta}")),
        );
    }
    let r_min = 2.0 * ast / ag * th.sqrt() / 0.5;
    let av_star = ast / th.sqrt();
    pb = pb
        .scatter(
            Scatter::new(vec![(r_min, av_star), (-r_min, av_star)])
                .marker(Marker::FilledCircle)
                .size(8.0)
                .color(Color::BLACK)
                .label("±r_{min} (3.4.30) at α_V* (3.4.32)"),
        )
        .annotate(
            Annotation::new(r_min, av_star, format!("r_{{min}} = {r_min:.3}"))
                .anchor(HAlign::Left, VAlign::Baseline)
                .offset(10.0, -4.0)
                .size(0.8),
        );
    // comparisons
    let max_tt_counted = (0..nt)
        .rev()
        .find(|&j| (0..nr).any(|i| vals[j * nr + i] & 2 != 0))
        .map_or(f64::NAN, |j| lin(t0, t1, j, nt));
    let (mut agree, mut total, mut extra) = (0usize, 0usize, 0usize);
    for j in 0..nt {
        for i in 0..nr {
            let (r, tt) = (lin(r0, r1, i, nr), lin(t0, t1, j, nt));
            let v = vals[j * nr + i];
            if r.abs() >= 1.0 && existence_margin(r, tt).abs() > 0.1 {
                total += 1;
                agree += ((v & 1 != 0) == (v & 2 != 0)) as usize;
            }
            if r > 0.0 && r < 1.0 && v == 2 {
                extra += 1;
            }
        }
    }
    let t2 = table_3_2()?;
    let compared = vec![
        Comparison::reference("τ_c = 2/α_g, Table 2.1 [s]", tau_c(&t2), 0.588715, "thesis (3.4.29)"),
        Comparison::reference("largest τ̃ on the grid where root counting finds stable gains", max_tt_counted, TAU_TILDE_C, "τ̃_c (3.4.29)"),
        Comparison::reference("fraction of cells with |r| ≥ 1 (away from (3.4.28) = 0) where (3.4.28) and root counting agree", agree as f64 / total.max(1) as f64, 1.0, "(3.4.28)"),
        Comparison::reference("cells with 0 < r < 1 where root counting finds stable gains though (3.4.28) fails", extra as f64, 0.0, "thesis: none (docs/ERRATA.md: there are)"),
        Comparison::reference("r_min of panel (b), numerical minimum over α_V", rmin_num, r_min, "closed form (3.4.30)"),
    ];
    let fig = Figure::new(2, 1)
        .panel(pa)
        .panel(pb)
        .size(1700, 1500)
        .title("Fig. 3.8: critical time delay");
    Ok(ChartOutput {
        name: "fig3.8".into(),
        caption: super::FIGURES[6].1.into(),
        figure: fig,
        grids: Vec::new(),
        tables: vec![Table::numbers(
            "fig3.8_r_tau",
            &[
                "r",
                "tau_tilde",
                "condition_3_4_28",
                "root_counting_stable_gains",
            ],
            (0..nr * nt)
                .map(|k| {
                    let (i, j) = (k % nr, k / nr);
                    vec![
                        lin(r0, r1, i, nr),
                        lin(t0, t1, j, nt),
                        (vals[k] & 1) as f64,
                        ((vals[k] >> 1) & 1) as f64,
                    ]
                })
                .collect(),
        )],
        compared,
    })
}

/// Fig. 3.9: s̃_t,c(a) of (3.4.31), against r_min > 1 found by minimising r over V.
pub fn fig3_9(n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let base = table_3_2()?;
    let l = base.l;
    let (a0, a1, s0, s1) = (0.0, l, 0.0, 200.0);
    let vals = map_grid(
        n,
        n,
        |i, j| {
            let mut p = base;
            p.a = lin(a0, a1, i, n);
            p.s_t = lin(s0, s1, j, n);
            p.s_t > 0.0 && r_min_by_search(&p) > 1.0
        },
        &|d, t| progress("fig3.9", d, t),
    );
    let grid = Grid::new((a0, a1), (s0, s1), n, n, vals.clone())?;
    let curve: Vec<(f64, f64)> = (0..=400)
        .map(|k| {
            let mut p = base;
            p.a = lin(a0, a1, k, 401);
            (p.a, s_t_tilde_c(&p))
        })
        .collect();
    let mut pl = base;
    pl.a = l;
    let max = s_t_tilde_c(&pl);
    // the sweep's boundary in the last column (a = l)
    let j = (0..n).find(|&j| vals[j * n + n - 1]).unwrap_or(n);
    let s_boundary = if j > 0 && j < n {
        0.5 * (lin(s0, s1, j - 1, n) + lin(s0, s1, j, n))
    } else {
        f64::NAN
    };
    let (cx, cy): (Vec<f64>, Vec<f64>) = curve.iter().copied().unzip();
    let panel = Panel::new()
        .x_label("a (m)")
        .y_label("s_t (N m)")
        .x_range(a0, 0.41)
        .y_range(s0, s1)
        .legend(LegendPos::TopLeft)
        .ref_line(
            RefLine::vertical(l)
                .color(Color::GREY)
                .dash(Dash::Dashed)
                .width(1.5)
                .label("a = l = 0.3937 m"),
        )
        .region(stable_region(
            &grid,
            "r_{min} > 1 (r minimised over V numerically)",
        ))
        .line(
            Line::new(cx, cy)
                .color(Color::BLACK)
                .width(3.0)
                .label("s̃_{t,c}(a) = m g a^2 tan κ/(4 l) (3.4.31)"),
        )
        .scatter(
            Scatter::new(vec![(l, max)])
                .marker(Marker::FilledCircle)
                .size(9.0)
                .color(Color::VERMILLION)
                .label("maximum at a = l"),
        )
        .annotate(
            Annotation::new(l, max, format!("{max:.3} N m"))
                .anchor(HAlign::Right, VAlign::Baseline)
                .offset(-10.0, -8.0)
                .size(0.9),
        )
        .scatter(
            Scatter::new(vec![(base.a, base.s_t)])
                .marker(Marker::Diamond)
                .size(10.0)
                .color(Color::BLUE)
                .label("Table 3.2 (a = 0.05 m, s_t = 100 N m)"),
        );
    let fig = Figure::single(panel)
        .size(1100, 800)
        .title("Fig. 3.9: critical spring stiffness (Table 2.1)");
    Ok(ChartOutput {
        name: "fig3.9".into(),
        caption: super::FIGURES[7].1.into(),
        figure: fig,
        grids: Vec::new(),
        tables: vec![Table::numbers(
            "fig3.9_s_t_tilde_c",
            &["a", "s_t_tilde_c"],
            curve.iter().map(|(a, s)| vec![*a, *s]).collect(),
        )],
        compared: vec![
            Comparison::reference("max s̃_t,c at a = l [N m]", max, 142.125, "thesis §3.4.2"),
            Comparison::reference(
                "s_t where r_min = 1 at a = l, from the grid [N m]",
                s_boundary,
                max,
                "closed form (3.4.31)",
            ),
            Comparison::reference(
                "s̃_t,c at a = 0.05 m (Table 3.2) [N m]",
                s_t_tilde_c(&base),
                base.m * base.g * base.a * base.a * base.tan_kappa() / (4.0 * base.l),
                "closed form (3.4.31)",
            ),
        ],
    })
}
