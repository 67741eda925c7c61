//! The declarative figure description: [`Figure`] → [`Panel`]s → layers.

use crate::color::{Color, Colormap};
use crate::grid::Grid;
pub use crate::text::{HAlign, VAlign};

/// How a curve is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dash {
    /// Continuous line.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash–dot (the thesis' "dotted-dashed").
    DashDot,
}

impl Dash {
    /// On/off lengths in units of the line width (empty = solid).
    pub(crate) fn pattern(&self) -> &'static [f64] {
        match self {
            Dash::Solid => &[],
            Dash::Dashed => &[6.0, 3.5],
            Dash::Dotted => &[1.0, 2.2],
            Dash::DashDot => &[6.0, 2.5, 1.2, 2.5],
        }
    }
}

/// Marker shapes for scatter points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Marker {
    /// Filled disc — a stable equilibrium / centre.
    #[default]
    FilledCircle,
    /// Open circle — an unstable equilibrium.
    OpenCircle,
    /// Diagonal cross (×) — a saddle.
    Cross,
    /// Upright cross (+).
    Plus,
    /// Filled square.
    Square,
    /// Open square.
    OpenSquare,
    /// Filled triangle pointing up.
    Triangle,
    /// Filled diamond.
    Diamond,
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// Linear.
    #[default]
    Linear,
    /// Base-10 logarithmic; non-positive values are skipped (lines break there).
    Log10,
}

/// One axis of a panel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Axis {
    /// Label with units, in the label markup (e.g. `"φ (rad)"`, `"s_t (N m/rad)"`).
    pub label: String,
    /// Fixed range; `None` = automatic from the data.
    pub range: Option<(f64, f64)>,
    /// Linear or log scale.
    pub scale: Scale,
    /// Fractional padding added to an automatic range (`None` = default:
    /// 0 on x when the panel has lines, 5 % otherwise).
    pub pad: Option<f64>,
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPos {
    /// The inside corner that covers the fewest data points.
    #[default]
    Best,
    /// Inside, top right.
    TopRight,
    /// Inside, top left.
    TopLeft,
    /// Inside, bottom right.
    BottomRight,
    /// Inside, bottom left.
    BottomLeft,
    /// Outside the axes, to the right of the plot (top-aligned); the plot
    /// shrinks to make room. Best for filled charts.
    Outside,
    /// No legend.
    None,
}

/// A polyline through data points; non-finite points break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// x values.
    pub x: Vec<f64>,
    /// y values (paired with `x`; extra values of the longer one are ignored).
    pub y: Vec<f64>,
    /// Colour; `None` = next palette colour.
    pub color: Option<Color>,
    /// Width in logical pixels.
    pub width: f64,
    /// Dash style.
    pub dash: Dash,
    /// Legend label (markup); `None` = not in the legend.
    pub label: Option<String>,
    /// Number of direction arrowheads spread along the curve.
    pub arrows: usize,
}

impl Line {
    /// A line through `(x[k], y[k])`.
    pub fn new(x: impl Into<Vec<f64>>, y: impl Into<Vec<f64>>) -> Self {
        Self {
            x: x.into(),
            y: y.into(),
            color: None,
            width: 3.0,
            dash: Dash::Solid,
            label: None,
            arrows: 0,
        }
    }
    /// A line through points.
    pub fn from_points(pts: &[(f64, f64)]) -> Self {
        Self::new(
            pts.iter().map(|p| p.0).collect::<Vec<_>>(),
            pts.iter().map(|p| p.1).collect::<Vec<_>>(),
        )
    }
    /// Set the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = Some(c);
        self
    }
    /// Set the width (logical pixels; default 3 on a 1600 px figure).
    pub fn width(mut self, w: f64) -> Self {
        self.width = w;
        self
    }
    /// Set the dash style.
    pub fn dash(mut self, d: Dash) -> Self {
        self.dash = d;
        self
    }
    /// Set the legend label.
    pub fn label(mut self, l: impl Into<String>) -> Self {
        self.label = Some(l.into());
        self
    }
    /// Draw `n` arrowheads along the curve showing its direction.
    pub fn arrows(mut self, n: usize) -> Self {
        self.arrows = n;
        self
    }
}

/// Markers at data points.
#[derive(Debug, Clone, PartialEq)]
pub struct Scatter {
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Marker shape.
    pub marker: Marker,
    /// Marker radius in logical pixels.
    pub size: f64,
    /// Colour; `None` = next palette colour.
    pub color: Option<Color>,
    /// Legend label.
    pub label: Option<String>,
    /// Optional text drawn next to each point (same order as `points`).
    pub point_labels: Vec<String>,
}

impl Scatter {
    /// Markers at `points`.
    pub fn new(points: impl Into<Vec<(f64, f64)>>) -> Self {
        Self {
            points: points.into(),
            marker: Marker::FilledCircle,
            size: 8.0,
            color: None,
            label: None,
            point_labels: Vec::new(),
        }
    }
    /// Markers at `(x[k], y[k])` (the shorter slice sets the count).
    pub fn xy(x: &[f64], y: &[f64]) -> Self {
        Self::new(x.iter().copied().zip(y.iter().copied()).collect::<Vec<_>>())
    }
    /// Set the marker shape.
    pub fn marker(mut self, m: Marker) -> Self {
        self.marker = m;
        self
    }
    /// Set the marker radius.
    pub fn size(mut self, s: f64) -> Self {
        self.size = s;
        self
    }
    /// Set the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = Some(c);
        self
    }
    /// Set the legend label.
    pub fn label(mut self, l: impl Into<String>) -> Self {
        self.label = Some(l.into());
        self
    }
    /// Text next to each point.
    pub fn point_labels<S: Into<String>>(mut self, l: impl IntoIterator<Item = S>) -> Self {
        self.point_labels = l.into_iter().map(Into::into).collect();
        self
    }
}

/// One category of a [`Region`].
#[derive(Debug, Clone, PartialEq)]
pub struct Category {
    /// The cell value this category is drawn for.
    pub value: u32,
    /// Fill colour; `None` = not filled (background shows).
    pub color: Option<Color>,
    /// Legend label.
    pub label: Option<String>,
}

/// Filled cells of a categorical grid (stability charts).
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// Category per node.
    pub grid: Grid<u32>,
    /// Colours and labels per category value; values not listed are not filled.
    pub categories: Vec<Category>,
    /// Outline drawn between cells of different categories.
    pub boundary: Option<(Color, f64)>,
}

impl Region {
    /// A categorical region; add categories with [`Region::category`].
    pub fn new(grid: Grid<u32>) -> Self {
        Self {
            grid,
            categories: Vec::new(),
            boundary: None,
        }
    }
    /// A boolean region: `true` cells filled with `color` (labelled `label`),
    /// `false` cells left white — the thesis' grey-stable / white-unstable chart.
    pub fn from_bool(grid: &Grid<bool>, color: Color, label: Option<&str>) -> Self {
        Self::new(grid.map(|b| *b as u32)).category(1, Some(color), label)
    }
    /// Graded colours for counts 0..=max (e.g. the number of unstable roots):
    /// 0 gets `zero` (e.g. grey for stable), 1..=max take evenly spaced colours
    /// of `ramp` between positions 0.15 and 0.85, each labelled `"{n} {what}"`.
    pub fn graded(grid: Grid<u32>, zero: Color, ramp: Colormap, what: &str) -> Self {
        let max = grid.values.iter().copied().max().unwrap_or(0);
        let mut r = Self::new(grid).category(0, Some(zero), Some(&format!("0 {what}")));
        for n in 1..=max {
            let t = if max <= 1 {
                0.35
            } else {
                0.15 + 0.7 * (n - 1) as f64 / (max - 1) as f64
            };
            r = r.category(n, Some(ramp.at(t)), Some(&format!("{n} {what}")));
        }
        r
    }
    /// Add or replace a category.
    pub fn category(mut self, value: u32, color: Option<Color>, label: Option<&str>) -> Self {
        self.categories.retain(|c| c.value != value);
        self.categories.push(Category {
            value,
            color,
            label: label.map(str::to_string),
        });
        self
    }
    /// Outline the boundaries between categories.
    pub fn boundary(mut self, color: Color, width: f64) -> Self {
        self.boundary = Some((color, width));
        self
    }
}

/// A scalar grid as coloured cells with a colour bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Values per node (non-finite cells are left blank).
    pub grid: Grid<f64>,
    /// Colour map.
    pub colormap: Colormap,
    /// Fixed colour limits; `None` = from the data.
    pub limits: Option<(f64, f64)>,
    /// Colour-bar label; the bar is drawn when this is `Some`.
    pub colorbar: Option<String>,
}

impl Heatmap {
    /// A heatmap with a diverging map centred at 0 and an unlabelled colour bar.
    pub fn new(grid: Grid<f64>) -> Self {
        Self {
            grid,
            colormap: Colormap::Diverging { center: 0.0 },
            limits: None,
            colorbar: Some(String::new()),
        }
    }
    /// Set the colour map.
    pub fn colormap(mut self, c: Colormap) -> Self {
        self.colormap = c;
        self
    }
    /// Fix the colour limits.
    pub fn limits(mut self, lo: f64, hi: f64) -> Self {
        self.limits = Some((lo, hi));
        self
    }
    /// Label the colour bar.
    pub fn colorbar(mut self, label: impl Into<String>) -> Self {
        self.colorbar = Some(label.into());
        self
    }
    /// Do not draw a colour bar.
    pub fn no_colorbar(mut self) -> Self {
        self.colorbar = None;
        self
    }
}

/// Level curves of a scalar grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// Values per node.
    pub grid: Grid<f64>,
    /// Levels to draw.
    pub levels: Vec<f64>,
    /// Colour; `None` = next palette colour.
    pub color: Option<Color>,
    /// Width.
    pub width: f64,
    /// Dash style.
    pub dash: Dash,
    /// Legend label.
    pub label: Option<String>,
}

impl Contour {
    /// Contours of `grid` at `levels`.
    pub fn new(grid: Grid<f64>, levels: impl Into<Vec<f64>>) -> Self {
        Self {
            grid,
            levels: levels.into(),
            color: None,
            width: 2.0,
            dash: Dash::Solid,
            label: None,
        }
    }
    /// Set the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = Some(c);
        self
    }
    /// Set the width.
    pub fn width(mut self, w: f64) -> Self {
        self.width = w;
        self
    }
    /// Set the dash style.
    pub fn dash(mut self, d: Dash) -> Self {
        self.dash = d;
        self
    }
    /// Set the legend label.
    pub fn label(mut self, l: impl Into<String>) -> Self {
        self.label = Some(l.into());
        self
    }
}

/// Text at a data point.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// Anchor point (data coordinates).
    pub at: (f64, f64),
    /// Text (markup).
    pub text: String,
    /// Horizontal anchor.
    pub h: HAlign,
    /// Vertical anchor.
    pub v: VAlign,
    /// Offset in logical pixels (right, down).
    pub offset: (f64, f64),
    /// Size relative to the tick-label font.
    pub size: f64,
    /// Colour.
    pub color: Color,
}

impl Annotation {
    /// Text centred on `(x, y)`.
    pub fn new(x: f64, y: f64, text: impl Into<String>) -> Self {
        Self {
            at: (x, y),
            text: text.into(),
            h: HAlign::Center,
            v: VAlign::Center,
            offset: (0.0, 0.0),
            size: 1.0,
            color: Color::BLACK,
        }
    }
    /// Set the anchor.
    pub fn anchor(mut self, h: HAlign, v: VAlign) -> Self {
        self.h = h;
        self.v = v;
        self
    }
    /// Shift by logical pixels.
    pub fn offset(mut self, dx: f64, dy: f64) -> Self {
        self.offset = (dx, dy);
        self
    }
    /// Scale the font.
    pub fn size(mut self, s: f64) -> Self {
        self.size = s;
        self
    }
    /// Set the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = c;
        self
    }
}

/// An arrow between two data points.
#[derive(Debug, Clone, PartialEq)]
pub struct Arrow {
    /// Tail.
    pub from: (f64, f64),
    /// Head.
    pub to: (f64, f64),
    /// Colour.
    pub color: Color,
    /// Shaft width.
    pub width: f64,
    /// Head length in logical pixels.
    pub head: f64,
}

impl Arrow {
    /// A black arrow from `from` to `to`.
    pub fn new(from: (f64, f64), to: (f64, f64)) -> Self {
        Self {
            from,
            to,
            color: Color::BLACK,
            width: 2.0,
            head: 16.0,
        }
    }
    /// Set the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = c;
        self
    }
    /// Set the shaft width.
    pub fn width(mut self, w: f64) -> Self {
        self.width = w;
        self
    }
    /// Set the head length.
    pub fn head(mut self, h: f64) -> Self {
        self.head = h;
        self
    }
}

/// Orientation of a reference line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RefKind {
    /// `x = value`.
    Vertical(f64),
    /// `y = value`.
    Horizontal(f64),
}

/// A full-width or full-height reference line (e.g. `τ̃_c = 2`).
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Position.
    pub kind: RefKind,
    /// Colour.
    pub color: Color,
    /// Width.
    pub width: f64,
    /// Dash style.
    pub dash: Dash,
    /// Legend label.
    pub label: Option<String>,
    /// Text written along the line near its end (top / right).
    pub text: Option<String>,
}

impl RefLine {
    fn new(kind: RefKind) -> Self {
        Self {
            kind,
            color: Color::hex(0x404040),
            width: 2.0,
            dash: Dash::Dashed,
            label: None,
            text: None,
        }
    }
    /// The vertical line `x = x0`.
    pub fn vertical(x0: f64) -> Self {
        Self::new(RefKind::Vertical(x0))
    }
    /// The horizontal line `y = y0`.
    pub fn horizontal(y0: f64) -> Self {
        Self::new(RefKind::Horizontal(y0))
    }
    /// Set the colour.
    pub fn color(mut self, c: Color) -> Self {
        self.color = c;
        self
    }
    /// Set the width.
    pub fn width(mut self, w: f64) -> Self {
        self.width = w;
        self
    }
    /// Set the dash style.
    pub fn dash(mut self, d: Dash) -> Self {
        self.dash = d;
        self
    }
    /// Set the legend label.
    pub fn label(mut self, l: impl Into<String>) -> Self {
        self.label = Some(l.into());
        self
    }
    /// Write `t` next to the line.
    pub fn text(mut self, t: impl Into<String>) -> Self {
        self.text = Some(t.into());
        self
    }
}

/// Anything a panel can draw. Layers are drawn in the order they were added,
/// except that filled layers (regions, heatmaps) always go under the grid and
/// curves.
#[derive(Debug, Clone, PartialEq)]
pub enum Layer {
    /// A curve.
    Line(Line),
    /// Markers.
    Scatter(Scatter),
    /// Categorical fill.
    Region(Region),
    /// Scalar fill with colour bar.
    Heatmap(Heatmap),
    /// Level curves.
    Contour(Contour),
    /// Text.
    Annotation(Annotation),
    /// Arrow.
    Arrow(Arrow),
    /// Reference line.
    RefLine(RefLine),
}

macro_rules! into_layer {
    ($($t:ident),*) => {$(
        impl From<$t> for Layer {
            fn from(v: $t) -> Layer {
                Layer::$t(v)
            }
        }
    )*};
}
into_layer!(Line, Scatter, Region, Heatmap, Contour, Annotation, Arrow, RefLine);

/// One set of axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Title written above the axes (after the panel letter, if any).
    pub title: Option<String>,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Legend placement.
    pub legend: LegendPos,
    /// Light grid lines at the major ticks.
    pub grid: bool,
    /// Equal data units on both axes (for paths in the X–Y plane).
    pub equal_aspect: bool,
    /// Layers in drawing order.
    pub layers: Vec<Layer>,
}

impl Panel {
    /// An empty panel with a light grid.
    pub fn new() -> Self {
        Self {
            grid: true,
            ..Self::default()
        }
    }
    /// Set the title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Set the x-axis label (markup, with units).
    pub fn x_label(mut self, l: impl Into<String>) -> Self {
        self.x.label = l.into();
        self
    }
    /// Set the y-axis label (markup, with units).
    pub fn y_label(mut self, l: impl Into<String>) -> Self {
        self.y.label = l.into();
        self
    }
    /// Fix the x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x.range = Some((lo, hi));
        self
    }
    /// Fix the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y.range = Some((lo, hi));
        self
    }
    /// Fractional padding of an automatic x range (e.g. 0.05 = 5 % each side).
    pub fn x_pad(mut self, f: f64) -> Self {
        self.x.pad = Some(f);
        self
    }
    /// Fractional padding of an automatic y range.
    pub fn y_pad(mut self, f: f64) -> Self {
        self.y.pad = Some(f);
        self
    }
    /// Logarithmic y axis.
    pub fn y_log(mut self) -> Self {
        self.y.scale = Scale::Log10;
        self
    }
    /// Logarithmic x axis.
    pub fn x_log(mut self) -> Self {
        self.x.scale = Scale::Log10;
        self
    }
    /// Legend position.
    pub fn legend(mut self, p: LegendPos) -> Self {
        self.legend = p;
        self
    }
    /// Grid lines on or off.
    pub fn grid(mut self, on: bool) -> Self {
        self.grid = on;
        self
    }
    /// Equal units on both axes.
    pub fn equal_aspect(mut self, on: bool) -> Self {
        self.equal_aspect = on;
        self
    }
    /// Add any layer.
    pub fn layer(mut self, l: impl Into<Layer>) -> Self {
        self.layers.push(l.into());
        self
    }
    /// Add a line.
    pub fn line(self, l: Line) -> Self {
        self.layer(l)
    }
    /// Add markers.
    pub fn scatter(self, s: Scatter) -> Self {
        self.layer(s)
    }
    /// Add a categorical region.
    pub fn region(self, r: Region) -> Self {
        self.layer(r)
    }
    /// Add a heatmap.
    pub fn heatmap(self, h: Heatmap) -> Self {
        self.layer(h)
    }
    /// Add contours.
    pub fn contour(self, c: Contour) -> Self {
        self.layer(c)
    }
    /// Add text.
    pub fn annotate(self, a: Annotation) -> Self {
        self.layer(a)
    }
    /// Add an arrow.
    pub fn arrow(self, a: Arrow) -> Self {
        self.layer(a)
    }
    /// Add a reference line.
    pub fn ref_line(self, r: RefLine) -> Self {
        self.layer(r)
    }
}

/// A figure: panels on a `rows × cols` grid (filled row by row).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Rows of panels.
    pub rows: usize,
    /// Columns of panels.
    pub cols: usize,
    /// Overall title (markup), drawn centred on top.
    pub title: Option<String>,
    /// Width in pixels (PNG) / user units (SVG).
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Tick-label font size in pixels; other text scales from it.
    pub font_size: f64,
    /// Prefix panel titles with (a), (b), … when there is more than one panel.
    pub panel_letters: bool,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Widest PNG to write: a wider figure is rasterised scaled down to this width (same
    /// layout, everything smaller in proportion); `None` renders at `width`. SVGs keep
    /// the full size.
    pub png_max_width: Option<u32>,
}

impl Figure {
    /// A `rows × cols` figure, 800×600 px per panel, 28 px tick labels.
    pub fn new(rows: usize, cols: usize) -> Self {
        let (r, c) = (rows.max(1), cols.max(1));
        Self {
            rows: r,
            cols: c,
            title: None,
            width: (800 * c).min(16000) as u32,
            height: (600 * r).min(16000) as u32,
            font_size: 28.0,
            panel_letters: true,
            panels: Vec::new(),
            png_max_width: None,
        }
    }
    /// A one-panel figure.
    pub fn single(p: Panel) -> Self {
        Self::new(1, 1).panel(p)
    }
    /// Set the overall title.
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    /// Set the size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
    /// Set the tick-label font size in pixels.
    pub fn font_size(mut self, px: f64) -> Self {
        self.font_size = px;
        self
    }
    /// Turn (a), (b), … panel letters on or off.
    pub fn panel_letters(mut self, on: bool) -> Self {
        self.panel_letters = on;
        self
    }
    /// Rasterise PNGs at most `px` wide (scaled down in proportion; see
    /// [`Figure::png_max_width`]).
    pub fn png_max_width(mut self, px: u32) -> Self {
        self.png_max_width = Some(px);
        self
    }
    /// The PNG's pixel size: `width × height`, scaled down to [`Figure::png_max_width`].
    pub fn png_size(&self) -> (u32, u32) {
        match self.png_max_width {
            Some(m) if m >= 16 && m < self.width => {
                let h = (self.height as f64 * m as f64 / self.width as f64).round() as u32;
                (m, h.max(1))
            }
            _ => (self.width, self.height),
        }
    }
    /// Append a panel (row-major).
    pub fn panel(mut self, p: Panel) -> Self {
        self.panels.push(p);
        self
    }
}
