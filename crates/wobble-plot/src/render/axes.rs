//! The frame, the ticks with their labels (x labels thinned where they would collide),
//! the axis labels and the panel title.

use super::*;

/// Draw the frame around `plot`, the ticks and labels of both axes and the title.
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_axes(
    cv: &mut Canvas<'_>,
    p: &Panel,
    prep: &Prep,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
    cell: Rect,
    st: &Style,
) -> DrawResult {
    let fs = st.fs;
    let frame = [
        (plot.x0, plot.y0),
        (plot.x1, plot.y0),
        (plot.x1, plot.y1),
        (plot.x0, plot.y1),
        (plot.x0, plot.y0),
        (plot.x1, plot.y0),
    ];
    cv.stroke(&frame, Color::BLACK, 2.0)?;
    let xlabels_y = plot.y1 + st.tick + st.gap;
    // Thin out x labels that would collide.
    let majors: Vec<&Tick> = prep
        .xticks
        .iter()
        .filter(|t| t.major && t.label.is_some())
        .collect();
    let mut stride = 1;
    if majors.len() > 1 {
        let sp = (xm.px_t(majors[1].t) - xm.px_t(majors[0].t)).abs();
        let wmax = max_label_width(&prep.xticks, fs);
        while stride < majors.len() && sp * stride as f64 <= wmax + 0.8 * fs {
            stride += 1;
        }
    }
    let mut mi = 0;
    for t in &prep.xticks {
        let x = xm.px_t(t.t);
        if x < plot.x0 - 0.5 || x > plot.x1 + 0.5 {
            continue;
        }
        let len = if t.major { st.tick } else { 0.6 * st.tick };
        cv.stroke(
            &[(x, plot.y1), (x, plot.y1 + len)],
            Color::BLACK,
            if t.major { 2.0 } else { 1.5 },
        )?;
        if let (true, Some(lab)) = (t.major, &t.label) {
            if mi % stride == 0 {
                let lay = text::layout(lab, fs);
                let dy = if lay.has_sup { 0.3 * fs } else { 0.0 };
                draw_text(
                    cv,
                    lab,
                    x,
                    xlabels_y + dy,
                    fs,
                    Color::BLACK,
                    HAlign::Center,
                    VAlign::Top,
                    false,
                )?;
            }
            mi += 1;
        }
    }
    for t in &prep.yticks {
        let y = ym.px_t(t.t);
        if y < plot.y0 - 0.5 || y > plot.y1 + 0.5 {
            continue;
        }
        let len = if t.major { st.tick } else { 0.6 * st.tick };
        cv.stroke(
            &[(plot.x0 - len, y), (plot.x0, y)],
            Color::BLACK,
            if t.major { 2.0 } else { 1.5 },
        )?;
        if let (true, Some(lab)) = (t.major, &t.label) {
            draw_text(
                cv,
                lab,
                plot.x0 - st.tick - st.gap,
                y,
                fs,
                Color::BLACK,
                HAlign::Right,
                VAlign::Center,
                false,
            )?;
        }
    }
    if !p.x.label.is_empty() {
        let y = cell.y1 - st.pad - DESC * st.label - 0.1 * st.label;
        draw_text(
            cv,
            &p.x.label,
            0.5 * (plot.x0 + plot.x1),
            y,
            st.label,
            Color::BLACK,
            HAlign::Center,
            VAlign::Baseline,
            false,
        )?;
    }
    if !p.y.label.is_empty() {
        let ylw = max_label_width(&prep.yticks, fs);
        // Right edge of the rotated label sits a gap left of the tick labels.
        let x_base = plot.x0 - st.tick - st.gap - ylw - st.gap - DESC * st.label;
        draw_text(
            cv,
            &p.y.label,
            x_base,
            0.5 * (plot.y0 + plot.y1),
            st.label,
            Color::BLACK,
            HAlign::Center,
            VAlign::Baseline,
            true,
        )?;
    }
    if let Some(t) = &prep.title {
        let y = plot.y0 - st.gap - DESC * st.title;
        // Flush with the frame; a title too long for that starts further left, over the
        // y axis (never left of the cell's padding: the frame check reports what still
        // does not fit).
        let tw = text_width(t, st.title);
        let x = if plot.x0 + tw <= cell.x1 - st.pad {
            plot.x0
        } else {
            (cell.x1 - st.pad - tw).max(cell.x0 + st.pad)
        };
        draw_text(
            cv,
            t,
            x,
            y,
            st.title,
            Color::BLACK,
            HAlign::Left,
            VAlign::Baseline,
            false,
        )?;
    }
    Ok(())
}
