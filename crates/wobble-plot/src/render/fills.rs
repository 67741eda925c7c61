//! Fills under the curves: categorical regions (with their boundaries) and heatmaps.

use super::*;

/// Light grid lines at the major ticks.
pub(super) fn draw_grid(
    cv: &mut Canvas<'_>,
    prep: &Prep,
    xm: &AxisMap,
    ym: &AxisMap,
    plot: Rect,
) -> DrawResult {
    for t in prep.xticks.iter().filter(|t| t.major) {
        let x = xm.px_t(t.t);
        cv.stroke(&[(x, plot.y0), (x, plot.y1)], Color::GRID_GREY, 1.5)?;
    }
    for t in prep.yticks.iter().filter(|t| t.major) {
        let y = ym.px_t(t.t);
        cv.stroke(&[(plot.x0, y), (plot.x1, y)], Color::GRID_GREY, 1.5)?;
    }
    Ok(())
}

/// Every region and heatmap of the panel, in order, under the curves.
pub(super) fn draw_fills(cv: &mut Canvas<'_>, p: &Panel, xm: &AxisMap, ym: &AxisMap) -> DrawResult {
    for l in &p.layers {
        match l {
            Layer::Region(r) => draw_region(cv, r, xm, ym)?,
            Layer::Heatmap(h) => draw_heatmap(cv, h, xm, ym)?,
            _ => {}
        }
    }
    Ok(())
}

pub(super) fn cell_px(xm: &AxisMap, ym: &AxisMap, xs: (f64, f64), ys: (f64, f64)) -> Option<Rect> {
    let (a, b) = (xm.px(xs.0)?, xm.px(xs.1)?);
    let (c, d) = (ym.px(ys.0)?, ym.px(ys.1)?);
    Some(Rect::new(a.min(b), c.min(d), a.max(b), c.max(d)))
}

pub(super) fn draw_region(
    cv: &mut Canvas<'_>,
    r: &Region,
    xm: &AxisMap,
    ym: &AxisMap,
) -> DrawResult {
    if !r.grid.is_consistent() {
        return Ok(());
    }
    let g = r.grid.geom();
    let color_of = |v: u32| {
        r.categories
            .iter()
            .find(|c| c.value == v)
            .and_then(|c| c.color)
    };
    for j in 0..g.ny {
        let ys = g.cell_y(j);
        let mut i = 0;
        while i < g.nx {
            let v = r.grid.values[j * g.nx + i];
            let mut k = i + 1;
            while k < g.nx && r.grid.values[j * g.nx + k] == v {
                k += 1;
            }
            if let Some(c) = color_of(v) {
                let xs = (g.cell_x(i).0, g.cell_x(k - 1).1);
                if let Some(rect) = cell_px(xm, ym, xs, ys) {
                    // Overlap by a hair so anti-aliased seams do not show.
                    let rect = Rect::new(rect.x0, rect.y0 - 0.25, rect.x1, rect.y1 + 0.25);
                    cv.fill_rect(rect, c)?;
                }
            }
            i = k;
        }
    }
    Ok(())
}

pub(super) fn draw_region_boundary(
    cv: &mut Canvas<'_>,
    r: &Region,
    xm: &AxisMap,
    ym: &AxisMap,
    c: Color,
    w: f64,
) -> DrawResult {
    if !r.grid.is_consistent() {
        return Ok(());
    }
    let g = r.grid.geom();
    let v = |i: usize, j: usize| r.grid.values[j * g.nx + i];
    // Vertical edges, merged along y.
    for i in 0..g.nx.saturating_sub(1) {
        let x = g.cell_x(i).1;
        let mut j = 0;
        while j < g.ny {
            if v(i, j) != v(i + 1, j) {
                let j0 = j;
                while j < g.ny && v(i, j) != v(i + 1, j) {
                    j += 1;
                }
                let (Some(px), Some(a), Some(b)) =
                    (xm.px(x), ym.px(g.cell_y(j0).0), ym.px(g.cell_y(j - 1).1))
                else {
                    continue;
                };
                cv.stroke(&[(px, a), (px, b)], c, w)?;
            } else {
                j += 1;
            }
        }
    }
    for j in 0..g.ny.saturating_sub(1) {
        let y = g.cell_y(j).1;
        let mut i = 0;
        while i < g.nx {
            if v(i, j) != v(i, j + 1) {
                let i0 = i;
                while i < g.nx && v(i, j) != v(i, j + 1) {
                    i += 1;
                }
                let (Some(py), Some(a), Some(b)) =
                    (ym.px(y), xm.px(g.cell_x(i0).0), xm.px(g.cell_x(i - 1).1))
                else {
                    continue;
                };
                cv.stroke(&[(a, py), (b, py)], c, w)?;
            } else {
                i += 1;
            }
        }
    }
    Ok(())
}

pub(super) fn draw_heatmap(
    cv: &mut Canvas<'_>,
    h: &Heatmap,
    xm: &AxisMap,
    ym: &AxisMap,
) -> DrawResult {
    if !h.grid.is_consistent() {
        return Ok(());
    }
    let g = h.grid.geom();
    let (lo, hi) = heatmap_limits(h);
    let q = |v: f64| -> Option<u16> {
        v.is_finite()
            .then(|| (((v - lo) / (hi - lo)).clamp(0.0, 1.0) * 255.0).round() as u16)
    };
    for j in 0..g.ny {
        let ys = g.cell_y(j);
        let mut i = 0;
        while i < g.nx {
            let v = q(h.grid.values[j * g.nx + i]);
            let mut k = i + 1;
            while k < g.nx && q(h.grid.values[j * g.nx + k]) == v {
                k += 1;
            }
            if let Some(v) = v {
                let xs = (g.cell_x(i).0, g.cell_x(k - 1).1);
                if let Some(rect) = cell_px(xm, ym, xs, ys) {
                    let rect = Rect::new(rect.x0, rect.y0 - 0.25, rect.x1, rect.y1 + 0.25);
                    cv.fill_rect(rect, h.colormap.at(v as f64 / 255.0))?;
                }
            }
            i = k;
        }
    }
    Ok(())
}
