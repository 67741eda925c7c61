//! Layout: axis ranges and ticks, the text sizes of a figure, and the margins each
//! panel needs for its title, tick labels, axis labels, colour bar and legend.

use super::*;

/// Map from data values to pixels along one axis.
#[derive(Debug, Clone, Copy)]
pub(super) struct AxisMap {
    /// Range in transformed space (log10 for log axes).
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) log: bool,
    pub(super) p0: f64,
    pub(super) p1: f64,
}

impl AxisMap {
    pub(super) fn tr(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        if self.log {
            (v > 0.0).then(|| v.log10())
        } else {
            Some(v)
        }
    }
    pub(super) fn px(&self, v: f64) -> Option<f64> {
        let t = self.tr(v)?;
        let p = self.p0 + (t - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0);
        // Keep far-away points finite and within i32 after scaling.
        Some(p.clamp(-1e6, 1e6))
    }
    /// Pixel of a value given in transformed space.
    pub(super) fn px_t(&self, t: f64) -> f64 {
        self.p0 + (t - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0)
    }
}

pub(super) struct Tick {
    /// Transformed-space position.
    pub(super) t: f64,
    pub(super) label: Option<String>,
    pub(super) major: bool,
}

pub(super) fn make_ticks(lo: f64, hi: f64, log: bool, target: usize) -> Vec<Tick> {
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
pub(super) struct Style {
    pub(super) fs: f64,
    pub(super) label: f64,
    pub(super) title: f64,
    pub(super) legend: f64,
    pub(super) tick: f64,
    pub(super) gap: f64,
    pub(super) pad: f64,
}

impl Style {
    pub(super) fn new(fs: f64) -> Self {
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
pub(super) struct Extent {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) any: bool,
}

impl Extent {
    pub(super) fn add(&mut self, t: Option<f64>) {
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

pub(super) fn tr(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if log {
        (v > 0.0).then(|| v.log10())
    } else {
        Some(v)
    }
}

/// Resolve an axis range in transformed space.
pub(super) fn axis_range(axis: &Axis, ext: &Extent, default_pad: f64) -> (f64, f64) {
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

pub(super) struct Prep {
    pub(super) xr: (f64, f64),
    pub(super) yr: (f64, f64),
    pub(super) xlog: bool,
    pub(super) ylog: bool,
    pub(super) xticks: Vec<Tick>,
    pub(super) yticks: Vec<Tick>,
    pub(super) title: Option<String>,
    pub(super) colorbar: Option<ColorbarPrep>,
    /// Margins: left, right, top, bottom.
    pub(super) m: [f64; 4],
}

pub(super) struct ColorbarPrep {
    pub(super) label: String,
    pub(super) cmap: Colormap,
    pub(super) lim: (f64, f64),
    pub(super) ticks: Vec<Tick>,
}

pub(super) fn heatmap_limits(h: &Heatmap) -> (f64, f64) {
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
pub(super) fn legend_labels(p: &Panel) -> Vec<&str> {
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
pub(super) fn legend_size(labels: &[&str], lf: f64) -> (f64, f64) {
    let tw = labels.iter().map(|l| text_width(l, lf)).fold(0.0, f64::max);
    let (pad, sw, row) = (0.5 * lf, 2.4 * lf, 1.45 * lf);
    (
        pad + sw + 0.5 * lf + tw + pad,
        2.0 * pad + row * labels.len() as f64 - 0.3 * lf,
    )
}

pub(super) fn max_label_width(ticks: &[Tick], fs: f64) -> f64 {
    ticks
        .iter()
        .filter_map(|t| t.label.as_deref())
        .map(|l| text_width(l, fs))
        .fold(0.0, f64::max)
}

pub(super) fn prepare(p: &Panel, letter: Option<char>, cell: Rect, st: &Style) -> Prep {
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
