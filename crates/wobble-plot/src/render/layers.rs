//! The layers over the fills — curves, contours, markers, annotations, arrows and
//! reference lines — drawn in the panel's order, collecting the legend entries and the
//! pixels they cover (where the legend should not go).

use super::*;

/// A legend key: what a legend row shows before its label.
pub(super) enum Sample {
    Line(Color, f64, Dash),
    Marker(Marker, Color, f64),
    Patch(Color),
}

/// What the layers leave for the legend: its entries and the covered pixels.
#[derive(Default)]
pub(super) struct Marks {
    pub(super) legend: Vec<(Sample, String)>,
    pub(super) occupied: Vec<(f64, f64)>,
}

/// The colour of each layer: its own, or the next palette colour for lines, markers and
/// contours without one; `None` for layers that have no single colour.
pub(super) fn resolve_colors(p: &Panel) -> Vec<Option<Color>> {
    let mut k = 0;
    p.layers
        .iter()
        .map(|l| {
            let (explicit, auto) = match l {
                Layer::Line(l) => (l.color, true),
                Layer::Scatter(s) => (s.color, true),
                Layer::Contour(c) => (c.color, true),
                _ => (None, false),
            };
            if !auto {
                return None;
            }
            Some(explicit.unwrap_or_else(|| {
                let c = palette(k);
                k += 1;
                c
            }))
        })
        .collect()
}

/// Draw one layer (fills are drawn before, by [`draw_fills`]; here a region adds its
/// legend entries and boundary).
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_layer(
    cv: &mut Canvas<'_>,
    l: &Layer,
    col: Option<Color>,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
    fs: f64,
    marks: &mut Marks,
) -> DrawResult {
    match l {
        Layer::Region(r) => {
            for c in &r.categories {
                if let (Some(col), Some(lab)) = (c.color, &c.label) {
                    if r.grid.values.contains(&c.value) {
                        marks.legend.push((Sample::Patch(col), lab.clone()));
                    }
                }
            }
            if let Some((bc, bw)) = r.boundary {
                draw_region_boundary(cv, r, xm, ym, bc, bw)?;
            }
            Ok(())
        }
        Layer::Heatmap(_) => Ok(()),
        Layer::Line(line) => draw_line(cv, line, col.unwrap_or(Color::BLACK), xm, ym, plot, marks),
        Layer::Contour(ct) => draw_contour(cv, ct, col.unwrap_or(Color::BLACK), xm, ym, marks),
        Layer::Scatter(s) => {
            draw_scatter(cv, s, col.unwrap_or(Color::BLACK), xm, ym, plot, fs, marks)
        }
        Layer::Annotation(a) => draw_annotation(cv, a, xm, ym, plot, fs, marks),
        Layer::Arrow(a) => draw_arrow(cv, a, xm, ym, plot),
        Layer::RefLine(r) => draw_ref_line(cv, r, xm, ym, plot, fs, marks),
    }
}

fn draw_line(
    cv: &mut Canvas<'_>,
    line: &Line,
    c: Color,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
    marks: &mut Marks,
) -> DrawResult {
    let pieces = map_polyline(xm, ym, line.x.iter().copied().zip(line.y.iter().copied()));
    for piece in &pieces {
        stroke_styled(cv, piece, c, line.width, line.dash)?;
        let step = (piece.len() / 200).max(1);
        marks.occupied.extend(piece.iter().step_by(step).copied());
    }
    if line.arrows > 0 {
        draw_line_arrows(cv, &pieces, line.arrows, c, line.width, plot)?;
    }
    if let Some(lab) = &line.label {
        marks
            .legend
            .push((Sample::Line(c, line.width, line.dash), lab.clone()));
    }
    Ok(())
}

fn draw_contour(
    cv: &mut Canvas<'_>,
    ct: &Contour,
    c: Color,
    xm: &AxisMap,
    ym: &AxisMap,
    marks: &mut Marks,
) -> DrawResult {
    for lev in &ct.levels {
        for poly in contour_lines(&ct.grid, *lev) {
            for piece in map_polyline(xm, ym, poly.into_iter()) {
                stroke_styled(cv, &piece, c, ct.width, ct.dash)?;
            }
        }
    }
    if let Some(lab) = &ct.label {
        marks
            .legend
            .push((Sample::Line(c, ct.width, ct.dash), lab.clone()));
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn draw_scatter(
    cv: &mut Canvas<'_>,
    s: &Scatter,
    c: Color,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
    fs: f64,
    marks: &mut Marks,
) -> DrawResult {
    for (k, (x, y)) in s.points.iter().enumerate() {
        let (Some(px), Some(py)) = (xm.px(*x), ym.px(*y)) else {
            continue;
        };
        if !plot.contains(px, py) {
            continue;
        }
        draw_marker(cv, s.marker, (px, py), s.size, c)?;
        marks.occupied.push((px, py));
        if let Some(t) = s.point_labels.get(k).filter(|t| !t.is_empty()) {
            draw_text(
                cv,
                t,
                px + s.size + 0.25 * fs,
                py - 0.3 * s.size,
                0.9 * fs,
                Color::BLACK,
                HAlign::Left,
                VAlign::Baseline,
                false,
            )?;
        }
    }
    if let Some(lab) = &s.label {
        marks
            .legend
            .push((Sample::Marker(s.marker, c, s.size), lab.clone()));
    }
    Ok(())
}

fn draw_annotation(
    cv: &mut Canvas<'_>,
    a: &Annotation,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
    fs: f64,
    marks: &mut Marks,
) -> DrawResult {
    let (Some(px), Some(py)) = (xm.px(a.at.0), ym.px(a.at.1)) else {
        return Ok(());
    };
    if !plot.contains(px, py) {
        return Ok(());
    }
    let size = if a.size.is_finite() && a.size > 0.0 {
        a.size
    } else {
        1.0
    };
    let (ax, ay) = (px + a.offset.0, py + a.offset.1);
    let tw = text_width(&a.text, size * fs);
    let x0 = match a.h {
        HAlign::Left => ax,
        HAlign::Center => ax - 0.5 * tw,
        HAlign::Right => ax - tw,
    };
    for k in 0..=8 {
        marks.occupied.push((x0 + tw * k as f64 / 8.0, ay));
    }
    // Annotations are placed by the caller at data points and may run out of the plot
    // on purpose: they are not checked against the panel (titles, axis, tick and
    // legend labels are).
    let frame = cv.frame.take();
    let r = draw_text(
        cv,
        &a.text,
        px + a.offset.0,
        py + a.offset.1,
        size * fs,
        a.color,
        a.h,
        a.v,
        false,
    );
    cv.frame = frame;
    r
}

fn draw_arrow(
    cv: &mut Canvas<'_>,
    a: &Arrow,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
) -> DrawResult {
    let (Some(x0), Some(y0), Some(x1), Some(y1)) = (
        xm.px(a.from.0),
        ym.px(a.from.1),
        xm.px(a.to.0),
        ym.px(a.to.1),
    ) else {
        return Ok(());
    };
    let (dx, dy) = (x1 - x0, y1 - y0);
    let len = dx.hypot(dy);
    if len <= 0.0 {
        return Ok(());
    }
    let head = a.head.min(0.8 * len).max(1.0);
    let k = (len - 0.8 * head) / len;
    cv.stroke(&[(x0, y0), (x0 + k * dx, y0 + k * dy)], a.color, a.width)?;
    if plot.contains(x1, y1) {
        arrow_head(cv, (x1, y1), (dx, dy), head, a.color)?;
    }
    Ok(())
}

fn draw_ref_line(
    cv: &mut Canvas<'_>,
    r: &RefLine,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
    fs: f64,
    marks: &mut Marks,
) -> DrawResult {
    match r.kind {
        RefKind::Vertical(v) => {
            if let Some(x) = xm.px(v) {
                stroke_styled(cv, &[(x, plot.y0), (x, plot.y1)], r.color, r.width, r.dash)?;
                for k in 0..=16 {
                    marks
                        .occupied
                        .push((x, plot.y0 + plot.h() * k as f64 / 16.0));
                }
                if let Some(t) = &r.text {
                    let tw = text_width(t, 0.9 * fs);
                    for k in 0..=6 {
                        let px = x + 0.3 * fs + tw * k as f64 / 6.0;
                        marks.occupied.push((px, plot.y0 + 0.5 * fs));
                        marks.occupied.push((px, plot.y0 + 1.2 * fs));
                    }
                    draw_text(
                        cv,
                        t,
                        x + 0.3 * fs,
                        plot.y0 + 0.5 * fs,
                        0.9 * fs,
                        r.color,
                        HAlign::Left,
                        VAlign::Top,
                        false,
                    )?;
                }
            }
        }
        RefKind::Horizontal(v) => {
            if let Some(y) = ym.px(v) {
                stroke_styled(cv, &[(plot.x0, y), (plot.x1, y)], r.color, r.width, r.dash)?;
                for k in 0..=16 {
                    marks
                        .occupied
                        .push((plot.x0 + plot.w() * k as f64 / 16.0, y));
                }
                if let Some(t) = &r.text {
                    let tw = text_width(t, 0.9 * fs);
                    for k in 0..=6 {
                        let px = plot.x1 - 0.5 * fs - tw * k as f64 / 6.0;
                        marks.occupied.push((px, y - 0.35 * fs));
                        marks.occupied.push((px, y - 1.0 * fs));
                    }
                    draw_text(
                        cv,
                        t,
                        plot.x1 - 0.5 * fs,
                        y - 0.35 * fs,
                        0.9 * fs,
                        r.color,
                        HAlign::Right,
                        VAlign::Baseline,
                        false,
                    )?;
                }
            }
        }
    }
    if let Some(lab) = &r.label {
        marks
            .legend
            .push((Sample::Line(r.color, r.width, r.dash), lab.clone()));
    }
    Ok(())
}
