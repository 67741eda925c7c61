//! Layout and drawing of a [`Figure`] onto a [`Canvas`].

use crate::canvas::{Canvas, DrawResult, Rect};
use crate::color::{palette, Color, Colormap};
use crate::contour::contour_lines;
use crate::figure::*;
use crate::text::{self, draw_text, text_width, HAlign, VAlign, CAP, DESC};
use crate::ticks;

/// Map from data values to pixels along one axis.
#[derive(Debug, Clone, Copy)]
struct AxisMap {
    /// Range in transformed space (log10 for log axes).
    lo: f64,
    hi: f64,
    log: bool,
    p0: f64,
    p1: f64,
}

impl AxisMap {
    fn tr(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        if self.log {
            (v > 0.0).then(|| v.log10())
        } else {
            Some(v)
        }
    }
    fn px(&self, v: f64) -> Option<f64> {
        let t = self.tr(v)?;
        let p = self.p0 + (t - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0);
        // Keep far-away points finite and within i32 after scaling.
        Some(p.clamp(-1e6, 1e6))
    }
    /// Pixel of a value given in transformed space.
    fn px_t(&self, t: f64) -> f64 {
        self.p0 + (t - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0)
    }
}

struct Tick {
    /// Transformed-space position.
    t: f64,
    label: Option<String>,
    major: bool,
}

fn make_ticks(lo: f64, hi: f64, log: bool, target: usize) -> Vec<Tick> {
    if log {
        let (maj, min, dec) = ticks::log_ticks(lo, hi);
        let mut v: Vec<Tick> = maj
            .into_iter()
            .map(|x| Tick {
                t: x.log10(),
                label: Some(ticks::format_log(x, dec)),
                major: true,
            })
            .collect();
        v.extend(min.into_iter().map(|x| Tick {
            t: x.log10(),
            label: None,
            major: false,
        }));
        v
    } else {
        let (vals, step) = ticks::linear_ticks(lo, hi, target);
        let max_abs = lo.abs().max(hi.abs());
        vals.into_iter()
            .map(|x| Tick {
                t: x,
                label: Some(ticks::format_linear(x, step, max_abs)),
                major: true,
            })
            .collect()
    }
}

/// Font sizes and lengths derived from the tick font size.
#[derive(Debug, Clone, Copy)]
struct Style {
    fs: f64,
    label: f64,
    title: f64,
    legend: f64,
    tick: f64,
    gap: f64,
    pad: f64,
}

impl Style {
    fn new(fs: f64) -> Self {
        Self {
            fs,
            label: 1.1 * fs,
            title: 1.12 * fs,
            legend: 0.9 * fs,
            tick: 0.35 * fs,
            gap: 0.3 * fs,
            pad: 0.5 * fs,
        }
    }
}

/// Data extent accumulator in transformed space.
#[derive(Default)]
struct Extent {
    lo: f64,
    hi: f64,
    any: bool,
}

impl Extent {
    fn add(&mut self, t: Option<f64>) {
        if let Some(t) = t.filter(|t| t.is_finite()) {
            if !self.any {
                (self.lo, self.hi, self.any) = (t, t, true);
            } else {
                self.lo = self.lo.min(t);
                self.hi = self.hi.max(t);
            }
        }
    }
}

fn tr(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if log {
        (v > 0.0).then(|| v.log10())
    } else {
        Some(v)
    }
}

/// Resolve an axis range in transformed space.
fn axis_range(axis: &Axis, ext: &Extent, default_pad: f64) -> (f64, f64) {
    let log = axis.scale == Scale::Log10;
    if let Some((a, b)) = axis.range {
        if let (Some(a), Some(b)) = (tr(a, log), tr(b, log)) {
            let (a, b) = (a.min(b), a.max(b));
            return ticks::pad_degenerate(a, b);
        }
    }
    if !ext.any {
        return (0.0, 1.0);
    }
    let (lo, hi) = ticks::pad_degenerate(ext.lo, ext.hi);
    let pad = axis.pad.unwrap_or(default_pad).max(0.0);
    let p = if pad.is_finite() {
        pad * (hi - lo)
    } else {
        0.0
    };
    (lo - p, hi + p)
}

struct Prep {
    xr: (f64, f64),
    yr: (f64, f64),
    xlog: bool,
    ylog: bool,
    xticks: Vec<Tick>,
    yticks: Vec<Tick>,
    title: Option<String>,
    colorbar: Option<ColorbarPrep>,
    /// Margins: left, right, top, bottom.
    m: [f64; 4],
}

struct ColorbarPrep {
    label: String,
    cmap: Colormap,
    lim: (f64, f64),
    ticks: Vec<Tick>,
}

fn heatmap_limits(h: &Heatmap) -> (f64, f64) {
    if let Some((a, b)) = h
        .limits
        .filter(|(a, b)| a.is_finite() && b.is_finite() && b > a)
    {
        return (a, b);
    }
    let mut e = Extent::default();
    for v in &h.grid.values {
        e.add(Some(*v));
    }
    if !e.any {
        return (0.0, 1.0);
    }
    h.colormap.limits(e.lo, e.hi)
}

/// Labels the legend of `p` will show (for sizing an outside legend).
fn legend_labels(p: &Panel) -> Vec<&str> {
    let mut v = Vec::new();
    for l in &p.layers {
        match l {
            Layer::Line(l) => v.extend(l.label.as_deref()),
            Layer::Scatter(s) => v.extend(s.label.as_deref()),
            Layer::Contour(c) => v.extend(c.label.as_deref()),
            Layer::RefLine(r) => v.extend(r.label.as_deref()),
            Layer::Region(r) => {
                for c in &r.categories {
                    if c.color.is_some() && r.grid.values.contains(&c.value) {
                        v.extend(c.label.as_deref());
                    }
                }
            }
            _ => {}
        }
    }
    v
}

/// Legend box size (width, height) for `labels` at legend font `lf`.
fn legend_size(labels: &[&str], lf: f64) -> (f64, f64) {
    let tw = labels.iter().map(|l| text_width(l, lf)).fold(0.0, f64::max);
    let (pad, sw, row) = (0.5 * lf, 2.4 * lf, 1.45 * lf);
    (
        pad + sw + 0.5 * lf + tw + pad,
        2.0 * pad + row * labels.len() as f64 - 0.3 * lf,
    )
}

fn max_label_width(ticks: &[Tick], fs: f64) -> f64 {
    ticks
        .iter()
        .filter_map(|t| t.label.as_deref())
        .map(|l| text_width(l, fs))
        .fold(0.0, f64::max)
}

fn prepare(p: &Panel, letter: Option<char>, cell: Rect, st: &Style) -> Prep {
    let xlog = p.x.scale == Scale::Log10;
    let ylog = p.y.scale == Scale::Log10;
    let (mut ex, mut ey) = (Extent::default(), Extent::default());
    let (mut has_line, mut has_grid, mut has_pts) = (false, false, false);
    let mut colorbar = None;
    for l in &p.layers {
        match l {
            Layer::Line(l) => {
                has_line = true;
                for (x, y) in l.x.iter().zip(&l.y) {
                    if let (Some(a), Some(b)) = (tr(*x, xlog), tr(*y, ylog)) {
                        ex.add(Some(a));
                        ey.add(Some(b));
                    }
                }
            }
            Layer::Scatter(s) => {
                has_pts = true;
                for (x, y) in &s.points {
                    if let (Some(a), Some(b)) = (tr(*x, xlog), tr(*y, ylog)) {
                        ex.add(Some(a));
                        ey.add(Some(b));
                    }
                }
            }
            Layer::Region(r) => {
                has_grid = true;
                ex.add(tr(r.grid.x.0, xlog));
                ex.add(tr(r.grid.x.1, xlog));
                ey.add(tr(r.grid.y.0, ylog));
                ey.add(tr(r.grid.y.1, ylog));
            }
            Layer::Heatmap(h) => {
                has_grid = true;
                ex.add(tr(h.grid.x.0, xlog));
                ex.add(tr(h.grid.x.1, xlog));
                ey.add(tr(h.grid.y.0, ylog));
                ey.add(tr(h.grid.y.1, ylog));
                if colorbar.is_none() {
                    if let Some(label) = &h.colorbar {
                        let lim = heatmap_limits(h);
                        colorbar = Some(ColorbarPrep {
                            label: label.clone(),
                            cmap: h.colormap,
                            lim,
                            ticks: Vec::new(),
                        });
                    }
                }
            }
            Layer::Contour(c) => {
                has_grid = true;
                ex.add(tr(c.grid.x.0, xlog));
                ex.add(tr(c.grid.x.1, xlog));
                ey.add(tr(c.grid.y.0, ylog));
                ey.add(tr(c.grid.y.1, ylog));
            }
            Layer::Arrow(a) => {
                has_pts = true;
                for q in [a.from, a.to] {
                    if let (Some(x), Some(y)) = (tr(q.0, xlog), tr(q.1, ylog)) {
                        ex.add(Some(x));
                        ey.add(Some(y));
                    }
                }
            }
            Layer::RefLine(r) => match r.kind {
                RefKind::Vertical(v) => ex.add(tr(v, xlog)),
                RefKind::Horizontal(v) => ey.add(tr(v, ylog)),
            },
            Layer::Annotation(_) => {}
        }
    }
    let xpad = if has_line || has_grid { 0.0 } else { 0.05 };
    let ypad = if has_line || has_pts { 0.05 } else { 0.0 };
    let xr = axis_range(&p.x, &ex, xpad);
    let yr = axis_range(&p.y, &ey, ypad);

    let mut title = p.title.clone();
    if let Some(c) = letter {
        title = Some(match title {
            Some(t) => format!("({c})  {t}"),
            None => format!("({c})"),
        });
    }

    // Tick density from an estimate of the plot size.
    let est_w = (cell.w() - 7.0 * st.fs).max(4.0 * st.fs);
    let est_h = (cell.h() - 5.0 * st.fs).max(3.0 * st.fs);
    let xt = ((est_w / (4.5 * st.fs)) as usize).clamp(2, 10);
    let yt = ((est_h / (2.8 * st.fs)) as usize).clamp(2, 10);
    let xticks = make_ticks(xr.0, xr.1, xlog, xt);
    let yticks = make_ticks(yr.0, yr.1, ylog, yt);
    if let Some(cb) = colorbar.as_mut() {
        cb.ticks = make_ticks(cb.lim.0, cb.lim.1, false, yt);
    }

    // Margins.
    let ylw = max_label_width(&yticks, st.fs);
    let mut left = st.pad + st.tick + st.gap + ylw;
    if !p.y.label.is_empty() {
        let lay = text::layout(&p.y.label, st.label);
        left += (CAP + DESC) * st.label + st.gap + if lay.has_sup { 0.3 * st.label } else { 0.0 };
    }
    let mut bottom = st.pad + st.tick + st.gap + CAP * st.fs;
    if xticks
        .iter()
        .any(|t| t.label.as_deref().is_some_and(|l| l.contains('^')))
    {
        bottom += 0.35 * st.fs;
    }
    if !p.x.label.is_empty() {
        bottom += 1.0 * st.gap + (CAP + DESC) * st.label + 0.2 * st.label;
    }
    let last_x = xticks
        .iter()
        .filter(|t| t.major)
        .filter_map(|t| t.label.as_deref())
        .next_back()
        .map(|l| 0.5 * text_width(l, st.fs))
        .unwrap_or(0.0);
    let mut right = st.pad.max(last_x + 0.2 * st.fs);
    if let Some(cb) = &colorbar {
        right = st.pad
            + 0.8 * st.fs
            + 0.9 * st.fs
            + st.tick
            + st.gap
            + max_label_width(&cb.ticks, st.fs)
            + if cb.label.is_empty() {
                0.0
            } else {
                st.gap + (CAP + DESC) * st.label + 0.3 * st.label
            };
    }
    if p.legend == LegendPos::Outside {
        let labels = legend_labels(p);
        if !labels.is_empty() {
            right += 0.6 * st.fs + legend_size(&labels, st.legend).0;
        }
    }
    let top = match &title {
        Some(t) => {
            let sup = text::layout(t, st.title).has_sup;
            st.pad + (CAP + DESC) * st.title + st.gap + if sup { 0.3 * st.title } else { 0.0 }
        }
        None => st.pad + 0.6 * st.fs,
    };
    Prep {
        xr,
        yr,
        xlog,
        ylog,
        xticks,
        yticks,
        title,
        colorbar,
        m: [left, right, top, bottom],
    }
}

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
    let mut top0 = 0.0;
    if let Some(t) = fig.title.as_deref().filter(|t| !t.is_empty()) {
        let ts = 1.3 * st.fs;
        draw_text(
            cv,
            t,
            0.5 * w,
            st.pad + 0.3 * ts,
            ts,
            Color::BLACK,
            HAlign::Center,
            VAlign::Top,
            false,
        )?;
        top0 = st.pad + 1.5 * ts;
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
        draw_panel(cv, p, prep, plot, cell, &st)?;
    }
    cv.clip = None;
    Ok(())
}

fn dash_polyline(pts: &[(f64, f64)], pattern: &[f64], width: f64) -> Vec<Vec<(f64, f64)>> {
    if pattern.is_empty() || pts.len() < 2 {
        return vec![pts.to_vec()];
    }
    let unit = width.max(1.5);
    let pat: Vec<f64> = pattern.iter().map(|v| v * unit).collect();
    let mut out = Vec::new();
    let mut idx = 0;
    let mut left = pat[0];
    let mut on = true;
    let mut cur: Vec<(f64, f64)> = vec![pts[0]];
    for w in pts.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = (b.0 - a.0).hypot(b.1 - a.1);
        while seg > left {
            let t = left / seg;
            let m = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if on {
                cur.push(m);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![m];
            }
            seg -= left;
            a = m;
            on = !on;
            idx = (idx + 1) % pat.len();
            left = pat[idx];
        }
        left -= seg;
        if on {
            cur.push(b);
        }
    }
    if on && cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn stroke_styled(
    cv: &mut Canvas<'_>,
    pts: &[(f64, f64)],
    c: Color,
    width: f64,
    dash: Dash,
) -> DrawResult {
    for piece in dash_polyline(pts, dash.pattern(), width) {
        cv.stroke(&piece, c, width)?;
    }
    Ok(())
}

/// Map data points to pixel polylines, breaking at unmappable points.
fn map_polyline(
    xm: &AxisMap,
    ym: &AxisMap,
    pts: impl Iterator<Item = (f64, f64)>,
) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (x, y) in pts {
        match (xm.px(x), ym.px(y)) {
            (Some(a), Some(b)) => cur.push((a, b)),
            _ => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn arrow_head(
    cv: &mut Canvas<'_>,
    tip: (f64, f64),
    dir: (f64, f64),
    len: f64,
    c: Color,
) -> DrawResult {
    let n = dir.0.hypot(dir.1);
    if n <= 0.0 || !n.is_finite() {
        return Ok(());
    }
    let (ux, uy) = (dir.0 / n, dir.1 / n);
    let hw = 0.42 * len;
    let base = (tip.0 - ux * len, tip.1 - uy * len);
    let notch = (tip.0 - ux * 0.75 * len, tip.1 - uy * 0.75 * len);
    let pts = [
        tip,
        (base.0 - uy * hw, base.1 + ux * hw),
        notch,
        (base.0 + uy * hw, base.1 - ux * hw),
    ];
    cv.fill_polygon(&pts, c)
}

fn draw_marker(cv: &mut Canvas<'_>, m: Marker, p: (f64, f64), r: f64, c: Color) -> DrawResult {
    let lw = (r / 3.5).max(1.5);
    match m {
        Marker::FilledCircle => cv.circle(p, r, c, true, 1.0),
        Marker::OpenCircle => {
            cv.circle(p, r, Color::WHITE, true, 1.0)?;
            if cv.is_raster() {
                // Thick ring: stroke as a polygon so it stays round and even.
                let n = 48;
                let ring: Vec<(f64, f64)> = (0..=n)
                    .map(|k| {
                        let a = k as f64 / n as f64 * std::f64::consts::TAU;
                        (
                            p.0 + (r - 0.5 * lw) * a.cos(),
                            p.1 + (r - 0.5 * lw) * a.sin(),
                        )
                    })
                    .collect();
                let saved = cv.clip.take();
                let res = cv.stroke(&ring, c, lw);
                cv.clip = saved;
                res
            } else {
                cv.circle(p, r - 0.5 * lw, c, false, lw)
            }
        }
        Marker::Cross | Marker::Plus => {
            let d = if m == Marker::Cross {
                r * 0.8
            } else {
                r * 1.05
            };
            let saved = cv.clip.take();
            let res = if m == Marker::Cross {
                cv.stroke(&[(p.0 - d, p.1 - d), (p.0 + d, p.1 + d)], c, lw)
                    .and_then(|_| cv.stroke(&[(p.0 - d, p.1 + d), (p.0 + d, p.1 - d)], c, lw))
            } else {
                cv.stroke(&[(p.0 - d, p.1), (p.0 + d, p.1)], c, lw)
                    .and_then(|_| cv.stroke(&[(p.0, p.1 - d), (p.0, p.1 + d)], c, lw))
            };
            cv.clip = saved;
            res
        }
        Marker::Square | Marker::OpenSquare => {
            let d = r * 0.85;
            let sq = [
                (p.0 - d, p.1 - d),
                (p.0 + d, p.1 - d),
                (p.0 + d, p.1 + d),
                (p.0 - d, p.1 + d),
            ];
            let saved = cv.clip.take();
            let res = if m == Marker::Square {
                cv.fill_polygon(&sq, c)
            } else {
                let e = d - 0.5 * lw;
                cv.fill_polygon(&sq, Color::WHITE).and_then(|_| {
                    cv.stroke(
                        &[
                            (p.0 - e, p.1 - e),
                            (p.0 + e, p.1 - e),
                            (p.0 + e, p.1 + e),
                            (p.0 - e, p.1 + e),
                            (p.0 - e, p.1 - e),
                            (p.0 + e, p.1 - e),
                        ],
                        c,
                        lw,
                    )
                })
            };
            cv.clip = saved;
            res
        }
        Marker::Triangle => {
            let saved = cv.clip.take();
            let res = cv.fill_polygon(
                &[
                    (p.0, p.1 - 1.1 * r),
                    (p.0 + 0.95 * r, p.1 + 0.6 * r),
                    (p.0 - 0.95 * r, p.1 + 0.6 * r),
                ],
                c,
            );
            cv.clip = saved;
            res
        }
        Marker::Diamond => {
            let saved = cv.clip.take();
            let res = cv.fill_polygon(
                &[
                    (p.0, p.1 - r),
                    (p.0 + r, p.1),
                    (p.0, p.1 + r),
                    (p.0 - r, p.1),
                ],
                c,
            );
            cv.clip = saved;
            res
        }
    }
}

enum Sample {
    Line(Color, f64, Dash),
    Marker(Marker, Color, f64),
    Patch(Color),
}

fn resolve_colors(p: &Panel) -> Vec<Option<Color>> {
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

fn draw_panel(
    cv: &mut Canvas<'_>,
    p: &Panel,
    prep: &mut Prep,
    plot: Rect,
    cell: Rect,
    st: &Style,
) -> DrawResult {
    let fs = st.fs;
    // Equal aspect: widen the range whose units per pixel are smaller.
    if p.equal_aspect && !prep.xlog && !prep.ylog {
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
    let xm = AxisMap {
        lo: prep.xr.0,
        hi: prep.xr.1,
        log: prep.xlog,
        p0: plot.x0,
        p1: plot.x1,
    };
    let ym = AxisMap {
        lo: prep.yr.0,
        hi: prep.yr.1,
        log: prep.ylog,
        p0: plot.y1,
        p1: plot.y0,
    };
    let colors = resolve_colors(p);

    cv.clip = Some(plot);
    // 1. Grid lines (under everything so fills hide them).
    if p.grid {
        for t in prep.xticks.iter().filter(|t| t.major) {
            let x = xm.px_t(t.t);
            cv.stroke(&[(x, plot.y0), (x, plot.y1)], Color::GRID_GREY, 1.5)?;
        }
        for t in prep.yticks.iter().filter(|t| t.major) {
            let y = ym.px_t(t.t);
            cv.stroke(&[(plot.x0, y), (plot.x1, y)], Color::GRID_GREY, 1.5)?;
        }
    }
    // 2. Fills.
    for l in &p.layers {
        match l {
            Layer::Region(r) => draw_region(cv, r, &xm, &ym)?,
            Layer::Heatmap(h) => draw_heatmap(cv, h, &xm, &ym)?,
            _ => {}
        }
    }
    // 3. Curves, markers, text — in order.
    let mut legend: Vec<(Sample, String)> = Vec::new();
    let mut occupied: Vec<(f64, f64)> = Vec::new();
    for (l, col) in p.layers.iter().zip(&colors) {
        match l {
            Layer::Region(r) => {
                for c in &r.categories {
                    if let (Some(col), Some(lab)) = (c.color, &c.label) {
                        if r.grid.values.contains(&c.value) {
                            legend.push((Sample::Patch(col), lab.clone()));
                        }
                    }
                }
                if let Some((bc, bw)) = r.boundary {
                    draw_region_boundary(cv, r, &xm, &ym, bc, bw)?;
                }
            }
            Layer::Heatmap(_) => {}
            Layer::Line(line) => {
                let c = col.unwrap_or(Color::BLACK);
                let pieces =
                    map_polyline(&xm, &ym, line.x.iter().copied().zip(line.y.iter().copied()));
                for piece in &pieces {
                    stroke_styled(cv, piece, c, line.width, line.dash)?;
                    let step = (piece.len() / 200).max(1);
                    occupied.extend(piece.iter().step_by(step).copied());
                }
                if line.arrows > 0 {
                    draw_line_arrows(cv, &pieces, line.arrows, c, line.width, plot)?;
                }
                if let Some(lab) = &line.label {
                    legend.push((Sample::Line(c, line.width, line.dash), lab.clone()));
                }
            }
            Layer::Contour(ct) => {
                let c = col.unwrap_or(Color::BLACK);
                for lev in &ct.levels {
                    for poly in contour_lines(&ct.grid, *lev) {
                        for piece in map_polyline(&xm, &ym, poly.into_iter()) {
                            stroke_styled(cv, &piece, c, ct.width, ct.dash)?;
                        }
                    }
                }
                if let Some(lab) = &ct.label {
                    legend.push((Sample::Line(c, ct.width, ct.dash), lab.clone()));
                }
            }
            Layer::Scatter(s) => {
                let c = col.unwrap_or(Color::BLACK);
                for (k, (x, y)) in s.points.iter().enumerate() {
                    let (Some(px), Some(py)) = (xm.px(*x), ym.px(*y)) else {
                        continue;
                    };
                    if !plot.contains(px, py) {
                        continue;
                    }
                    draw_marker(cv, s.marker, (px, py), s.size, c)?;
                    occupied.push((px, py));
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
                    legend.push((Sample::Marker(s.marker, c, s.size), lab.clone()));
                }
            }
            Layer::Annotation(a) => {
                let (Some(px), Some(py)) = (xm.px(a.at.0), ym.px(a.at.1)) else {
                    continue;
                };
                if !plot.contains(px, py) {
                    continue;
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
                    occupied.push((x0 + tw * k as f64 / 8.0, ay));
                }
                draw_text(
                    cv,
                    &a.text,
                    px + a.offset.0,
                    py + a.offset.1,
                    size * fs,
                    a.color,
                    a.h,
                    a.v,
                    false,
                )?;
            }
            Layer::Arrow(a) => {
                let (Some(x0), Some(y0), Some(x1), Some(y1)) = (
                    xm.px(a.from.0),
                    ym.px(a.from.1),
                    xm.px(a.to.0),
                    ym.px(a.to.1),
                ) else {
                    continue;
                };
                let (dx, dy) = (x1 - x0, y1 - y0);
                let len = dx.hypot(dy);
                if len <= 0.0 {
                    continue;
                }
                let head = a.head.min(0.8 * len).max(1.0);
                let k = (len - 0.8 * head) / len;
                cv.stroke(&[(x0, y0), (x0 + k * dx, y0 + k * dy)], a.color, a.width)?;
                if plot.contains(x1, y1) {
                    arrow_head(cv, (x1, y1), (dx, dy), head, a.color)?;
                }
            }
            Layer::RefLine(r) => {
                match r.kind {
                    RefKind::Vertical(v) => {
                        if let Some(x) = xm.px(v) {
                            stroke_styled(
                                cv,
                                &[(x, plot.y0), (x, plot.y1)],
                                r.color,
                                r.width,
                                r.dash,
                            )?;
                            for k in 0..=16 {
                                occupied.push((x, plot.y0 + plot.h() * k as f64 / 16.0));
                            }
                            if let Some(t) = &r.text {
                                let tw = text_width(t, 0.9 * fs);
                                for k in 0..=6 {
                                    let px = x + 0.3 * fs + tw * k as f64 / 6.0;
                                    occupied.push((px, plot.y0 + 0.5 * fs));
                                    occupied.push((px, plot.y0 + 1.2 * fs));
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
                            stroke_styled(
                                cv,
                                &[(plot.x0, y), (plot.x1, y)],
                                r.color,
                                r.width,
                                r.dash,
                            )?;
                            for k in 0..=16 {
                                occupied.push((plot.x0 + plot.w() * k as f64 / 16.0, y));
                            }
                            if let Some(t) = &r.text {
                                let tw = text_width(t, 0.9 * fs);
                                for k in 0..=6 {
                                    let px = plot.x1 - 0.5 * fs - tw * k as f64 / 6.0;
                                    occupied.push((px, y - 0.35 * fs));
                                    occupied.push((px, y - 1.0 * fs));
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
                    legend.push((Sample::Line(r.color, r.width, r.dash), lab.clone()));
                }
            }
        }
    }
    cv.clip = None;

    // 4. Frame, ticks, labels.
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
        draw_text(
            cv,
            t,
            plot.x0,
            y,
            st.title,
            Color::BLACK,
            HAlign::Left,
            VAlign::Baseline,
            false,
        )?;
    }
    if let Some(cb) = &prep.colorbar {
        draw_colorbar(cv, cb, plot, st)?;
    }
    if p.legend != LegendPos::None && !legend.is_empty() {
        draw_legend(cv, &legend, p.legend, plot, cell, &occupied, st)?;
    }
    Ok(())
}

fn draw_line_arrows(
    cv: &mut Canvas<'_>,
    pieces: &[Vec<(f64, f64)>],
    n: usize,
    c: Color,
    width: f64,
    plot: Rect,
) -> DrawResult {
    let total: f64 = pieces
        .iter()
        .flat_map(|p| p.windows(2))
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum();
    if total <= 0.0 {
        return Ok(());
    }
    let head = (5.0 * width).max(14.0);
    for k in 0..n {
        let target = (k as f64 + 0.5) / n as f64 * total;
        let mut acc = 0.0;
        'find: for piece in pieces {
            for w in piece.windows(2) {
                let l = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
                if acc + l >= target && l > 0.0 {
                    let t = (target - acc) / l;
                    let p = (
                        w[0].0 + t * (w[1].0 - w[0].0),
                        w[0].1 + t * (w[1].1 - w[0].1),
                    );
                    let d = (w[1].0 - w[0].0, w[1].1 - w[0].1);
                    let tip = (p.0 + 0.5 * head * d.0 / l, p.1 + 0.5 * head * d.1 / l);
                    if plot.contains(tip.0, tip.1) {
                        arrow_head(cv, tip, d, head, c)?;
                    }
                    break 'find;
                }
                acc += l;
            }
        }
    }
    Ok(())
}

fn cell_px(xm: &AxisMap, ym: &AxisMap, xs: (f64, f64), ys: (f64, f64)) -> Option<Rect> {
    let (a, b) = (xm.px(xs.0)?, xm.px(xs.1)?);
    let (c, d) = (ym.px(ys.0)?, ym.px(ys.1)?);
    Some(Rect::new(a.min(b), c.min(d), a.max(b), c.max(d)))
}

fn draw_region(cv: &mut Canvas<'_>, r: &Region, xm: &AxisMap, ym: &AxisMap) -> DrawResult {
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

fn draw_region_boundary(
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

fn draw_heatmap(cv: &mut Canvas<'_>, h: &Heatmap, xm: &AxisMap, ym: &AxisMap) -> DrawResult {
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

fn draw_colorbar(cv: &mut Canvas<'_>, cb: &ColorbarPrep, plot: Rect, st: &Style) -> DrawResult {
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

fn draw_legend(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_alternate() {
        let d = dash_polyline(&[(0.0, 0.0), (100.0, 0.0)], &[6.0, 4.0], 1.0);
        assert_eq!(d.len(), 7); // period 15 px over 100 px
        for s in &d {
            let len = s.last().unwrap().0 - s[0].0;
            assert!(len <= 9.0 + 1e-9);
        }
    }
}
