//! Layout and drawing of a [`Figure`] onto a [`Canvas`], by stage:
//!
//! | stage | module |
//! |---|---|
//! | ranges, ticks, text sizes, margins | [`layout`] |
//! | grid lines, regions, heatmaps (under everything) | [`fills`] |
//! | curves, markers, text and reference lines, in order | [`layers`] |
//! | frame, ticks and their labels, axis labels, title | [`axes`] |
//! | colour bar and legend | [`legend`] |
//! | dashes, clipping, arrowheads, markers | [`strokes`] |

mod axes;
mod fills;
mod layers;
mod layout;
mod legend;
mod strokes;

use crate::canvas::{Canvas, DrawResult, Rect};
use crate::color::{palette, Color, Colormap};
use crate::contour::contour_lines;
use crate::figure::*;
use crate::text::{self, draw_text, text_width, HAlign, VAlign, CAP, DESC};
use crate::ticks;
use axes::*;
use fills::*;
use layers::*;
use layout::*;
use legend::*;
use strokes::*;

/// Check sizes; returns a message on failure.
pub(crate) fn validate(fig: &Figure) -> Result<(), String> {
    if !(16..=8192).contains(&fig.width) || !(16..=8192).contains(&fig.height) {
        return Err(format!(
            "figure size {}×{} px is outside 16–8192 px per side",
            fig.width, fig.height
        ));
    }
    if fig.panels.len() > fig.rows * fig.cols {
        return Err(format!(
            "a {}×{} figure has room for {} panels, but {} were added",
            fig.rows,
            fig.cols,
            fig.rows * fig.cols,
            fig.panels.len()
        ));
    }
    if !(fig.font_size.is_finite() && fig.font_size >= 4.0 && fig.font_size <= 400.0) {
        return Err(format!(
            "font size {} px is outside 4–400 px",
            fig.font_size
        ));
    }
    Ok(())
}

/// Draw the whole figure.
pub(crate) fn draw_figure(fig: &Figure, cv: &mut Canvas<'_>) -> DrawResult {
    let (w, h) = (fig.width as f64, fig.height as f64);
    cv.clip = None;
    cv.fill_rect(Rect::new(0.0, 0.0, w, h), Color::WHITE)?;
    let st = Style::new(fig.font_size);
    cv.frame = Some((Rect::new(0.0, 0.0, w, h), "the figure"));
    let mut top0 = 0.0;
    if let Some(t) = fig.title.as_deref().filter(|t| !t.is_empty()) {
        let ts = 1.3 * st.fs;
        let lines = wrap(t, ts, w - 2.0 * st.pad);
        for (k, line) in lines.iter().enumerate() {
            draw_text(
                cv,
                line,
                0.5 * w,
                st.pad + (0.3 + 1.25 * k as f64) * ts,
                ts,
                Color::BLACK,
                HAlign::Center,
                VAlign::Top,
                false,
            )?;
        }
        top0 = st.pad + (1.5 + 1.25 * (lines.len() - 1) as f64) * ts;
    }
    let (rows, cols) = (fig.rows.max(1), fig.cols.max(1));
    let (cw, ch) = (w / cols as f64, (h - top0) / rows as f64);
    let letters = fig.panel_letters && fig.panels.len() > 1;
    let cells: Vec<Rect> = (0..fig.panels.len())
        .map(|k| {
            let (r, c) = (k / cols, k % cols);
            Rect::new(
                c as f64 * cw,
                top0 + r as f64 * ch,
                (c + 1) as f64 * cw,
                top0 + (r + 1) as f64 * ch,
            )
        })
        .collect();
    let mut preps: Vec<Prep> = fig
        .panels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let letter = letters.then(|| (b'a' + (k % 26) as u8) as char);
            prepare(p, letter, cells[k], &st)
        })
        .collect();
    // Align axes: same left/right margins down a column, top/bottom along a row.
    for k in 0..preps.len() {
        let (r, c) = (k / cols, k % cols);
        let mut m = preps[k].m;
        for (j, q) in preps.iter().enumerate() {
            if j % cols == c {
                m[0] = m[0].max(q.m[0]);
                m[1] = m[1].max(q.m[1]);
            }
            if j / cols == r {
                m[2] = m[2].max(q.m[2]);
                m[3] = m[3].max(q.m[3]);
            }
        }
        preps[k].m = m;
    }
    for (k, (p, prep)) in fig.panels.iter().zip(preps.iter_mut()).enumerate() {
        let cell = cells[k];
        let [l, r, t, b] = prep.m;
        let plot = Rect::new(cell.x0 + l, cell.y0 + t, cell.x1 - r, cell.y1 - b);
        if plot.w() < 8.0 || plot.h() < 8.0 {
            continue; // No room: the figure is too small for this many panels.
        }
        // Every label of a panel stays inside its cell (so neighbours cannot overlap).
        cv.frame = Some((cell, "its panel"));
        draw_panel(cv, p, prep, plot, cell, &st)?;
    }
    cv.clip = None;
    cv.frame = None;
    Ok(())
}

/// Break `markup` at spaces into lines no wider than `width` at em size `size` (a word
/// longer than `width` gets a line of its own; the frame check then reports it).
pub(crate) fn wrap(markup: &str, size: f64, width: f64) -> Vec<String> {
    if text_width(markup, size) <= width {
        return vec![markup.to_string()];
    }
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in markup.split(' ').filter(|w| !w.is_empty()) {
        let cand = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if cur.is_empty() || text_width(&cand, size) <= width {
            cur = cand;
        } else {
            lines.push(std::mem::replace(&mut cur, word.to_string()));
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// Draw one panel into `plot` (its axes) inside `cell` (its share of the figure): the
/// stages of the module table, in order.
fn draw_panel(
    cv: &mut Canvas<'_>,
    p: &Panel,
    prep: &mut Prep,
    plot: Rect,
    cell: Rect,
    st: &Style,
) -> DrawResult {
    let mut plot = plot;
    if p.equal_aspect && !prep.xlog && !prep.ylog {
        let before = max_label_width(&prep.yticks, st.fs);
        equalize_aspect(prep, plot, st.fs);
        // New y ticks may have wider labels than the margin was made for: make room
        // (the y label would otherwise leave the panel) and equalize again.
        let extra = max_label_width(&prep.yticks, st.fs) - before;
        if extra > 0.0 && plot.w() - extra >= 8.0 {
            plot.x0 += extra;
            equalize_aspect(prep, plot, st.fs);
        }
    }
    let (xm, ym) = axis_maps(prep, plot);
    let colors = resolve_colors(p);
    cv.clip = Some(plot);
    if p.grid {
        draw_grid(cv, prep, &xm, &ym, plot)?;
    }
    draw_fills(cv, p, &xm, &ym)?;
    let mut marks = Marks::default();
    for (l, col) in p.layers.iter().zip(&colors) {
        draw_layer(cv, l, *col, &xm, &ym, plot, st.fs, &mut marks)?;
    }
    cv.clip = None;
    draw_axes(cv, p, prep, &xm, &ym, plot, cell, st)?;
    if let Some(cb) = &prep.colorbar {
        draw_colorbar(cv, cb, plot, st)?;
    }
    if p.legend != LegendPos::None && !marks.legend.is_empty() {
        draw_legend(cv, &marks.legend, p.legend, plot, cell, &marks.occupied, st)?;
    }
    Ok(())
}

/// Equal aspect: widen the range whose units per pixel are smaller, and tick it anew.
fn equalize_aspect(prep: &mut Prep, plot: Rect, fs: f64) {
    let ux = (prep.xr.1 - prep.xr.0) / plot.w();
    let uy = (prep.yr.1 - prep.yr.0) / plot.h();
    if ux > uy {
        let c = 0.5 * (prep.yr.0 + prep.yr.1);
        let half = 0.5 * ux * plot.h();
        prep.yr = (c - half, c + half);
    } else {
        let c = 0.5 * (prep.xr.0 + prep.xr.1);
        let half = 0.5 * uy * plot.w();
        prep.xr = (c - half, c + half);
    }
    let xt = ((plot.w() / (4.5 * fs)) as usize).clamp(2, 10);
    let yt = ((plot.h() / (2.8 * fs)) as usize).clamp(2, 10);
    prep.xticks = make_ticks(prep.xr.0, prep.xr.1, false, xt);
    prep.yticks = make_ticks(prep.yr.0, prep.yr.1, false, yt);
}

/// The data-to-pixel maps of the two axes (y grows upwards).
fn axis_maps(prep: &Prep, plot: Rect) -> (AxisMap, AxisMap) {
    (
        AxisMap {
            lo: prep.xr.0,
            hi: prep.xr.1,
            log: prep.xlog,
            p0: plot.x0,
            p1: plot.x1,
        },
        AxisMap {
            lo: prep.yr.0,
            hi: prep.yr.1,
            log: prep.ylog,
            p0: plot.y1,
            p1: plot.y0,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wrapped lines each fit (by the embedded font's advance widths), keep every word in
    /// order, and a title that fits stays one line.
    #[test]
    fn wrap_fits_lines_and_keeps_words() {
        let t = "Case E.3: delayed PD control of the skateboard beyond the critical delay";
        assert_eq!(wrap(t, 36.0, 1e4), vec![t.to_string()]);
        let lines = wrap(t, 36.0, 600.0);
        assert!(lines.len() >= 2, "{lines:?}");
        for l in &lines {
            assert!(text_width(l, 36.0) <= 600.0, "{l}");
        }
        assert_eq!(lines.join(" "), t);
    }
}
