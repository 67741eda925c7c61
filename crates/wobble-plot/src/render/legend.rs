//! The colour bar and the legend, placed where they cover the fewest drawn points.

use super::*;

pub(super) fn draw_colorbar(
    cv: &mut Canvas<'_>,
    cb: &ColorbarPrep,
    plot: Rect,
    st: &Style,
) -> DrawResult {
    let fs = st.fs;
    let x0 = plot.x1 + 0.8 * fs;
    let x1 = x0 + 0.9 * fs;
    let n = 128;
    let h = plot.h();
    for k in 0..n {
        let t0 = k as f64 / n as f64;
        let t1 = (k + 1) as f64 / n as f64;
        let c = cb.cmap.at(0.5 * (t0 + t1));
        cv.fill_rect(
            Rect::new(x0, plot.y1 - t1 * h - 0.3, x1, plot.y1 - t0 * h + 0.3),
            c,
        )?;
    }
    cv.stroke(
        &[
            (x0, plot.y0),
            (x1, plot.y0),
            (x1, plot.y1),
            (x0, plot.y1),
            (x0, plot.y0),
            (x1, plot.y0),
        ],
        Color::BLACK,
        1.5,
    )?;
    let (lo, hi) = cb.lim;
    for t in &cb.ticks {
        let y = plot.y1 - (t.t - lo) / (hi - lo) * h;
        if y < plot.y0 - 0.5 || y > plot.y1 + 0.5 {
            continue;
        }
        cv.stroke(&[(x1, y), (x1 + st.tick, y)], Color::BLACK, 2.0)?;
        if let Some(l) = &t.label {
            draw_text(
                cv,
                l,
                x1 + st.tick + st.gap,
                y,
                fs,
                Color::BLACK,
                HAlign::Left,
                VAlign::Center,
                false,
            )?;
        }
    }
    if !cb.label.is_empty() {
        let lw = max_label_width(&cb.ticks, fs);
        let x = x1 + st.tick + st.gap + lw + st.gap + CAP * st.label;
        draw_text(
            cv,
            &cb.label,
            x,
            0.5 * (plot.y0 + plot.y1),
            st.label,
            Color::BLACK,
            HAlign::Center,
            VAlign::Baseline,
            true,
        )?;
    }
    Ok(())
}

pub(super) fn draw_legend(
    cv: &mut Canvas<'_>,
    items: &[(Sample, String)],
    pos: LegendPos,
    plot: Rect,
    cell: Rect,
    occupied: &[(f64, f64)],
    st: &Style,
) -> DrawResult {
    let lf = st.legend;
    let row = 1.45 * lf;
    let sw = 2.4 * lf;
    let pad = 0.5 * lf;
    let labels: Vec<&str> = items.iter().map(|(_, l)| l.as_str()).collect();
    let (bw, bh) = legend_size(&labels, lf);
    let inset = 0.5 * st.fs;
    let corner = |p: LegendPos| -> Rect {
        let (x0, y0) = match p {
            LegendPos::TopLeft => (plot.x0 + inset, plot.y0 + inset),
            LegendPos::BottomLeft => (plot.x0 + inset, plot.y1 - inset - bh),
            LegendPos::BottomRight => (plot.x1 - inset - bw, plot.y1 - inset - bh),
            LegendPos::Outside => (cell.x1 - st.pad - bw, plot.y0),
            _ => (plot.x1 - inset - bw, plot.y0 + inset),
        };
        Rect::new(x0, y0, x0 + bw, y0 + bh)
    };
    let pos = if pos == LegendPos::Best {
        let cands = [
            LegendPos::TopRight,
            LegendPos::TopLeft,
            LegendPos::BottomRight,
            LegendPos::BottomLeft,
        ];
        let mut best = (usize::MAX, LegendPos::TopRight);
        for c in cands {
            let r = corner(c);
            let n = occupied.iter().filter(|p| r.contains(p.0, p.1)).count();
            if n < best.0 {
                best = (n, c);
            }
        }
        best.1
    } else {
        pos
    };
    let b = corner(pos);
    cv.fill_rect(b, Color::WHITE.with_alpha(0.9))?;
    cv.stroke(
        &[
            (b.x0, b.y0),
            (b.x1, b.y0),
            (b.x1, b.y1),
            (b.x0, b.y1),
            (b.x0, b.y0),
            (b.x1, b.y0),
        ],
        Color::hex(0xA0A0A0),
        1.5,
    )?;
    for (k, (s, label)) in items.iter().enumerate() {
        let yc = b.y0 + pad + row * k as f64 + 0.5 * (row - 0.3 * lf);
        let (sx0, sx1) = (b.x0 + pad, b.x0 + pad + sw);
        match s {
            Sample::Line(c, w, d) => stroke_styled(cv, &[(sx0, yc), (sx1, yc)], *c, *w, *d)?,
            Sample::Marker(m, c, r) => {
                draw_marker(cv, *m, (0.5 * (sx0 + sx1), yc), r.min(0.45 * lf), *c)?
            }
            Sample::Patch(c) => {
                let r = Rect::new(sx0, yc - 0.4 * lf, sx1, yc + 0.4 * lf);
                cv.fill_rect(r, *c)?;
                cv.stroke(
                    &[
                        (r.x0, r.y0),
                        (r.x1, r.y0),
                        (r.x1, r.y1),
                        (r.x0, r.y1),
                        (r.x0, r.y0),
                        (r.x1, r.y0),
                    ],
                    Color::hex(0x606060),
                    1.0,
                )?;
            }
        }
        draw_text(
            cv,
            label,
            sx1 + 0.5 * lf,
            yc,
            lf,
            Color::BLACK,
            HAlign::Left,
            VAlign::Center,
            false,
        )?;
    }
    Ok(())
}
