//! Fig. 2.4: the totally self-balancing board in the s_t–V plane.

use super::common::*;
use anyhow::Result;
use wobble::linear::critical::{s_t_c_at, v_c};
use wobble::linear::searches::speed_of_zero_s_t_c;
use wobble::sweep::{column_transitions, row_transitions, SweepAxis, SweepOptions};
use wobble::{ModelKind, Params};
use wobble_plot::{
    Annotation, Color, Dash, Figure, HAlign, LegendPos, Line, Panel, RefLine, VAlign,
};

/// Fig. 2.4: sweep of the self-balancing model (Table 2.1, a = 0.05 m) over V and s_t,
/// with s_t,c(V) of (2.1.47a).
pub fn fig2_4(n: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let base = Params::default();
    let (v0, v1) = (0.0, 2.5);
    let (s0, s1) = (0.0, 800.0);
    let spec = SweepOptions::new(
        ModelKind::SelfBalancing,
        base,
        SweepAxis::new("V", v0, v1, n)?,
        SweepAxis::new("s_t", s0, s1, n)?,
    )?;
    let g = run("fig2.4", &spec, progress)?;
    let vs: Vec<f64> = (0..=500)
        .map(|k| v0 + (v1 - v0) * k as f64 / 500.0)
        .collect();
    let sc: Vec<f64> = vs.iter().map(|&v| s_t_c_at(&base, v)).collect();
    let (lx, ly) = clip_polyline(
        &vs.iter()
            .copied()
            .zip(sc.iter().copied())
            .collect::<Vec<_>>(),
        (v0, v1),
        (s0, s1),
        0.0,
    );
    let mgh = base.m * base.g * base.h;
    // V_c at s_t = 100 N m (2.1.47b), and the sweep's boundary along that row
    let mut p100 = base;
    p100.s_t = 100.0;
    let vc = v_c(&p100).unwrap_or(f64::NAN);
    let j100 = ((100.0 - s0) / spec.y.step()).round() as usize;
    let vc_sweep = row_transitions(&g, j100)
        .first()
        .copied()
        .unwrap_or(f64::NAN);
    let mut prow = base;
    prow.s_t = spec.y.value(j100);
    let vc_row = v_c(&prow).unwrap_or(f64::NAN);
    let st0_sweep = column_transitions(&g, 1)
        .first()
        .copied()
        .unwrap_or(f64::NAN);
    let v_zero = speed_of_zero_s_t_c(&base);
    let mut compared = vec![
        Comparison::reference(
            format!(
                "V_c at s_t = 100 N m (sweep row s_t = {:.1} N m) [m/s]",
                spec.y.value(j100)
            ),
            vc_sweep,
            vc_row,
            "closed form (2.1.47b) at the row's s_t",
        ),
        Comparison::reference(
            format!(
                "s_t,c at V = {:.4} m/s from the sweep [N m]",
                spec.x.value(1)
            ),
            st0_sweep,
            s_t_c_at(&base, spec.x.value(1)),
            "closed form (2.1.47a)",
        ),
        Comparison::reference(
            "s_t,c(0) = m g h [N m]",
            s_t_c_at(&base, 0.0),
            mgh,
            "Table 2.1",
        ),
        Comparison::reference(
            "V_c at s_t = 100 N m [m/s]",
            vc,
            ((base.g - 100.0 / (base.m * base.h)) * base.l / base.tan_kappa()).sqrt(),
            "(2.1.47b) evaluated directly",
        ),
    ];
    for v in [0.5, 1.0] {
        let i = (v / spec.x.step()).round() as usize;
        let s = column_transitions(&g, i)
            .first()
            .copied()
            .unwrap_or(f64::NAN);
        compared.push(Comparison::reference(
            format!(
                "s_t,c at V = {:.3} m/s from the sweep [N m]",
                spec.x.value(i)
            ),
            s,
            s_t_c_at(&base, spec.x.value(i)),
            "closed form (2.1.47a)",
        ));
    }
    let panel = Panel::new()
        .x_label("V (m/s)")
        .y_label("s_t (N m)")
        .x_range(v0, v1)
        .y_range(s0, s1)
        .legend(LegendPos::TopRight)
        .region(stable_region(
            &stable_grid_own(&g),
            "stable (roots of (2.1.43))",
        ))
        .line(
            Line::new(lx, ly)
                .color(Color::BLACK)
                .width(3.0)
                .label("s_{t,c}(V) (2.1.47a)"),
        )
        .ref_line(
            RefLine::horizontal(mgh)
                .color(Color::GREY)
                .dash(Dash::Dashed)
                .width(1.5)
                .label("m g h = s_{t,c}(0)"),
        )
        .ref_line(
            RefLine::horizontal(100.0)
                .color(Color::BLUE)
                .dash(Dash::Dotted)
                .width(1.5),
        )
        .annotate(
            Annotation::new(vc, 100.0, format!("V_c = {vc:.3} m/s at s_t = 100 N m"))
                .anchor(HAlign::Left, VAlign::Baseline)
                .offset(8.0, -6.0)
                .size(0.8)
                .color(Color::BLUE),
        )
        .annotate(
            Annotation::new(0.35, 250.0, "unstable")
                .size(1.0)
                .color(Color::BLACK),
        )
        .annotate(
            Annotation::new(1.9, 450.0, "stable")
                .size(1.0)
                .color(Color::BLACK),
        );
    let fig = Figure::single(panel)
        .size(1200, 800)
        .title("Fig. 2.4: totally self-balancing board (Table 2.1, a = 5 cm)");
    let table = Table::numbers(
        "fig2.4_s_t_c",
        &["V", "s_t_c"],
        vs.iter().zip(&sc).map(|(v, s)| vec![*v, *s]).collect(),
    );
    compared.push(Comparison::reference(
        "speed where s_t,c = 0 [m/s]",
        v_zero,
        (base.g * base.l / base.tan_kappa()).sqrt(),
        "closed form (2.1.47b) with s_t = 0",
    ));
    Ok(ChartOutput {
        name: "fig2.4".into(),
        caption: super::FIGURES[0].1.into(),
        figure: fig,
        grids: vec![NamedGrid {
            name: "fig2.4_grid".into(),
            caption: "self-balancing model over V and s_t".into(),
            grid: g,
        }],
        tables: vec![table],
        compared,
    })
}

//END
