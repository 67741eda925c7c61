//! Figs. 3.3–3.5: the PD skater without delay.
#![allow(non_snake_case)]

use super::common::*;
use anyhow::Result;
use wobble::linear::critical::{s_t_c_at, P_c};
use wobble::linear::pd_signs::{pd_signs, pd_stable_by_signs};
use wobble::sweep::{map_grid, row_transitions, SweepAxis, SweepGrid, SweepOptions};
use wobble::{cases, ModelKind, Params};
use wobble_plot::{
    Annotation, Color, Dash, Figure, Grid, HAlign, LegendPos, Line, Panel, RefLine, Region, VAlign,
};

const A_RANGE: (f64, f64) = (-0.39, 0.39);
const D_RANGE: (f64, f64) = (-100.0, 100.0);

fn sign_char(x: f64) -> &'static str {
    if x > 0.0 {
        "+"
    } else {
        "−"
    }
}

/// One a–D panel: the PD sweep shaded, zero lines of (3.3.13a) (red) and (3.3.13b) (blue,
/// the corrected (3.3.16)), sign marks. Returns the panel, the grid and the fraction of
/// cells that agree with (3.3.13).
fn a_d_panel(
    p: &Params,
    n: usize,
    stage: &str,
    marks: bool,
    progress: ChartProgress<'_>,
) -> Result<(Panel, SweepGrid, f64)> {
    let spec = SweepOptions::new(
        ModelKind::Pd,
        *p,
        SweepAxis::new("a", A_RANGE.0, A_RANGE.1, n)?,
        SweepAxis::new("D", D_RANGE.0, D_RANGE.1, n)?,
    )?;
    let g = run(stage, &spec, progress)?;
    let agree = g
        .cells
        .iter()
        .enumerate()
        .filter(|(k, c)| {
            let (i, j) = (k % g.nx(), k / g.nx());
            c.is_stable() == pd_stable_by_signs(p, spec.x.value(i), spec.y.value(j))
        })
        .count() as f64
        / g.cells.len() as f64;
    let tk = p.tan_kappa();
    let (m, h, l, s_t, V, P) = (p.m, p.h, p.l, p.s_t, p.V, p.P);
    // (3.3.13a) = 0: D = −a P m h V tanκ / (m h V² tanκ + l s_t)
    let slope = -P * m * h * V * tk / (m * h * V * V * tk + l * s_t);
    let mut panel = Panel::new()
        .x_label("a (m)")
        .y_label("D (N m s)")
        .x_range(A_RANGE.0, A_RANGE.1)
        .y_range(D_RANGE.0, D_RANGE.1)
        .legend(LegendPos::None)
        .region(stable_region(
            &stable_grid_own(&g),
            "stable (roots of (3.3.10))",
        ));
    let red_pts: Vec<(f64, f64)> = (0..=200)
        .map(|k| {
            let a = A_RANGE.0 + (A_RANGE.1 - A_RANGE.0) * k as f64 / 200.0;
            (a, slope * a)
        })
        .collect();
    let (rx, ry) = clip_polyline(&red_pts, A_RANGE, D_RANGE, 0.0);
    panel = panel.line(
        Line::new(rx, ry)
            .color(RED)
            .width(2.5)
            .label("(3.3.13a) = 0"),
    );
    if V != 0.0 {
        // (3.3.13b) = 0: D = −s_t h l/(V tanκ a), both branches
        let c = s_t * h * l / (V * tk);
        for sgn in [-1.0, 1.0] {
            let pts: Vec<(f64, f64)> = (0..=2000)
                .map(|k| {
                    let t = k as f64 / 2000.0;
                    let a = sgn * (1e-4 + t * (A_RANGE.1 - 1e-4));
                    (a, -c / a)
                })
                .collect();
            let (bx, by) = clip_polyline(&pts, A_RANGE, D_RANGE, 0.0);
            let line = Line::new(bx, by).color(BLUE).width(2.5);
            panel = panel.line(if sgn < 0.0 {
                line.label("(3.3.13b) = 0, D = −s_t h l/(V tan κ a)")
            } else {
                line
            });
        }
    }
    if marks {
        // sign triples (red a, blue b, black c) at a few points of every region
        for &(a, d) in &[
            (-0.28, 75.0),
            (0.28, 75.0),
            (-0.28, -75.0),
            (0.28, -75.0),
            (-0.08, 35.0),
            (0.08, -35.0),
            (0.08, 35.0),
            (-0.08, -35.0),
        ] {
            let s = pd_signs(p, a, d);
            for (k, (val, col)) in s.iter().zip([RED, BLUE, Color::BLACK]).enumerate() {
                panel = panel.annotate(
                    Annotation::new(a, d, sign_char(*val))
                        .offset(-30.0 + 30.0 * k as f64, 0.0)
                        .size(1.3)
                        .color(col),
                );
            }
        }
    }
    Ok((panel, g, agree))
}

/// Figs. 3.3 (`positive = false`: P < P_c, all of (3.3.13) negative) and 3.4 (P > P_c).
pub fn fig3_3_or_4(positive: bool, n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let name = if positive { "fig3.4" } else { "fig3.3" };
    let mut base = cases::get("table-3.2")?.params;
    base.V = 2.0;
    base.P = if positive { 200.0 } else { 20.0 };
    let pc = P_c(&base).unwrap_or(f64::NAN);
    // (a): P_c(V) for several s_t
    let (v0, v1) = (0.0, 4.0);
    let (p0, p1) = (0.0, 700.0);
    let vs: Vec<f64> = (0..=400)
        .map(|k| v0 + (v1 - v0) * k as f64 / 400.0)
        .collect();
    let mut pa = Panel::new()
        .x_label("V (m/s)")
        .y_label("P (N m)")
        .x_range(v0, v1)
        .y_range(p0, p1)
        .legend(LegendPos::TopRight);
    // shade the sign of (3.3.13c) for s_t = 100 N m
    let na = n.clamp(50, 400);
    let cgrid = map_grid(
        na,
        na,
        |i, j| {
            let mut q = base;
            q.V = v0 + (v1 - v0) * i as f64 / (na - 1) as f64;
            q.P = p0 + (p1 - p0) * j as f64 / (na - 1) as f64;
            let c = pd_signs(&q, q.a, q.D)[2];
            if positive {
                c > 0.0
            } else {
                c < 0.0
            }
        },
        &|d, t| progress(&format!("{name} (a)"), d, t),
    );
    let cg = Grid::new((v0, v1), (p0, p1), na, na, cgrid)?;
    pa = pa.region(Region::from_bool(
        &cg,
        STABLE,
        Some(if positive {
            "(3.3.13c) > 0 at s_t = 100 N m"
        } else {
            "(3.3.13c) < 0 at s_t = 100 N m"
        }),
    ));
    let mut rows = Vec::new();
    for (k, s_t) in [25.0, 50.0, 100.0, 200.0, 400.0].into_iter().enumerate() {
        let mut q = base;
        q.s_t = s_t;
        let pcs: Vec<f64> = vs
            .iter()
            .map(|&v| {
                q.V = v;
                P_c(&q).unwrap_or(f64::NAN)
            })
            .collect();
        for (v, pcv) in vs.iter().zip(&pcs) {
            rows.push(vec![s_t, *v, *pcv]);
        }
        let width = if s_t == 100.0 { 3.5 } else { 2.0 };
        let color = if s_t == 100.0 {
            Color::BLACK
        } else {
            Color::hex(0x9ECAE1).lerp(Color::hex(0x08306B), k as f64 / 4.0)
        };
        pa = pa.line(
            Line::new(vs.clone(), pcs)
                .color(color)
                .width(width)
                .label(format!("P_c, s_t = {s_t} N m")),
        );
    }
    let mgh = base.m * base.g * base.h;
    pa = pa
        .ref_line(
            RefLine::horizontal(mgh)
                .color(Color::BLACK)
                .dash(Dash::DashDot)
                .width(2.0)
                .label("P_c, s_t → ∞ (= m g h)"),
        )
        .line(
            Line::new(
                vs.clone(),
                vs.iter()
                    .map(|&v| {
                        Some(s_t_c_at(&base, v))
                            .filter(|s| *s >= 0.0)
                            .unwrap_or(f64::NAN)
                    })
                    .collect::<Vec<_>>(),
            )
            .color(Color::ORANGE)
            .width(2.5)
            .label("P = s_{t,c}(V) (2.1.47a)"),
        )
        .title(format!(
            "P_c(V) (3.3.14); grey: {}",
            if positive { "P > P_c" } else { "P < P_c" }
        ));
    // (b): the a–D plane
    let (pb, g, agree) = a_d_panel(&base, n, &format!("{name} (b)"), true, progress)?;
    let pb = pb.title(format!(
        "P = {} N m, V = {} m/s (P_c = {pc:.1} N m)",
        base.P, base.V
    ));
    // sweep-estimated boundary vs closed form along a row (D = 60 and D = −60)
    let mut compared = vec![
        Comparison::reference(
            "P_c at V = 2 m/s, s_t = 100 N m [N m]",
            pc,
            mgh / (1.0 + base.h / base.l * base.m * 4.0 / 100.0 * base.tan_kappa()),
            "closed form (3.3.14)",
        ),
        Comparison::reference(
            "fraction of a–D cells agreeing with (3.3.13)",
            agree,
            1.0,
            "sign rule (3.3.13)",
        ),
    ];
    for d in [-60.0, 60.0] {
        let j = ((d - D_RANGE.0) / g.spec.y.step()).round() as usize;
        let dd = g.spec.y.value(j);
        let tr = row_transitions(&g, j);
        // closed-form crossings of (3.3.13a) and (3.3.13b) on this row
        let tk = base.tan_kappa();
        let slope = -base.P * base.m * base.h * base.V * tk
            / (base.m * base.h * base.V * base.V * tk + base.l * base.s_t);
        let a_red = dd / slope;
        let a_blue = -base.s_t * base.h * base.l / (base.V * tk * dd);
        for t in tr {
            let (ref_a, what) = if (t - a_red).abs() < (t - a_blue).abs() {
                (a_red, "(3.3.13a) = 0")
            } else {
                (a_blue, "(3.3.13b) = 0 (3.3.16)")
            };
            compared.push(Comparison::reference(
                format!("a where stability changes on the row D = {dd:.2} N m s [m]"),
                t,
                ref_a,
                format!("closed form {what}"),
            ));
        }
    }
    let table = Table::numbers(format!("{name}_P_c"), &["s_t", "V", "P_c"], rows);
    let fig = Figure::new(1, 2)
        .panel(pa)
        .panel(
            pb.annotate(
                Annotation::new(
                    A_RANGE.0,
                    D_RANGE.1,
                    "signs of (3.3.13a, b, c): red, blue, black",
                )
                .anchor(HAlign::Left, VAlign::Top)
                .offset(6.0, 6.0)
                .size(0.7),
            ),
        )
        .size(2000, 850)
        .title(if positive {
            "Fig. 3.4: PD skater, all of (3.3.13) positive"
        } else {
            "Fig. 3.3: PD skater, all of (3.3.13) negative"
        });
    Ok(ChartOutput {
        name: name.into(),
        caption: super::FIGURES[if positive { 2 } else { 1 }].1.into(),
        figure: fig,
        grids: vec![NamedGrid {
            name: format!("{name}_a_D"),
            caption: format!("PD model over a and D at P = {} N m, V = 2 m/s", base.P),
            grid: g,
        }],
        tables: vec![table],
        compared,
    })
}

/// Fig. 3.5: a–D charts of the PD skater for P = 50, 300, 800 N m (columns) and
/// V = 0, 1, 4 m/s (rows).
pub fn fig3_5(n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let base = cases::get("table-3.2")?.params;
    let mut fig = Figure::new(3, 3).size(2400, 1900).title(
        "Fig. 3.5: PD skater in the a–D plane (s_t = 100 N m); grey: stable (root counting)",
    );
    let mut grids = Vec::new();
    let mut compared = Vec::new();
    for V in [0.0, 1.0, 4.0] {
        for P in [50.0, 300.0, 800.0] {
            let mut p = base;
            p.V = V;
            p.P = P;
            let stage = format!("fig3.5 V = {V}, P = {P}");
            let (panel, g, agree) = a_d_panel(&p, n, &stage, false, progress)?;
            let pc = P_c(&p).unwrap_or(f64::NAN);
            // The first column carries the legend of the red and blue lines (the same in
            // every panel of its row).
            let panel = if P == 50.0 {
                panel.legend(LegendPos::Best)
            } else {
                panel
            };
            fig = fig.panel(panel.title(format!("V = {V} m/s, P = {P} (P_c = {pc:.0}) N m")));
            compared.push(Comparison::reference(
                format!("fraction of cells agreeing with (3.3.13), V = {V}, P = {P}"),
                agree,
                1.0,
                "sign rule (3.3.13)",
            ));
            grids.push(NamedGrid {
                name: format!("fig3.5_V{V}_P{P}"),
                caption: format!("PD model over a and D at V = {V} m/s, P = {P} N m"),
                grid: g,
            });
        }
    }
    Ok(ChartOutput {
        name: "fig3.5".into(),
        caption: super::FIGURES[3].1.into(),
        figure: fig,
        grids,
        tables: Vec::new(),
        compared,
    })
}
