//! A thin drawing layer over plotters' backends, in logical (figure) pixels.
//!
//! Everything the renderer draws goes through [`Canvas`], which scales logical
//! coordinates to device pixels (the PNG is supersampled), clips to the current
//! plot rectangle and hides the differences between the raster and SVG backends.

use crate::color::Color;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::Color as _;
use plotters::style::FontTransform;

pub(crate) type DrawResult = Result<(), String>;

/// Axis-aligned rectangle in logical pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Self { x0, y0, x1, y1 }
    }
    pub fn w(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn h(&self) -> f64 {
        self.y1 - self.y0
    }
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 - 0.5 && x <= self.x1 + 0.5 && y >= self.y0 - 0.5 && y <= self.y1 + 0.5
    }
}

fn rgba(c: Color) -> RGBAColor {
    RGBAColor(c.r, c.g, c.b, c.a)
}

/// Backend-specific primitive operations in device pixels.
pub(crate) trait Surface {
    fn is_raster(&self) -> bool;
    fn polygon(&mut self, pts: &[(i32, i32)], c: Color) -> DrawResult;
    fn path(&mut self, pts: &[(i32, i32)], c: Color, width: u32) -> DrawResult;
    fn circle(
        &mut self,
        center: (i32, i32),
        r: i32,
        c: Color,
        fill: bool,
        width: u32,
    ) -> DrawResult;
    fn rect(&mut self, a: (i32, i32), b: (i32, i32), c: Color) -> DrawResult;
    fn pixel(&mut self, p: (i32, i32), c: Color) -> DrawResult;
    /// One run of text; `top_left` is where the em box's top-left lands
    /// (rotated about it when `rot270`).
    fn text(
        &mut self,
        s: &str,
        top_left: (i32, i32),
        size: f64,
        c: Color,
        rot270: bool,
    ) -> DrawResult;
}

/// A plotters drawing area as a [`Surface`].
pub(crate) struct Area<'a, DB: DrawingBackend> {
    pub area: &'a DrawingArea<DB, Shift>,
    pub raster: bool,
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

impl<DB: DrawingBackend> Surface for Area<'_, DB> {
    fn is_raster(&self) -> bool {
        self.raster
    }
    fn polygon(&mut self, pts: &[(i32, i32)], c: Color) -> DrawResult {
        if pts.len() < 3 {
            return Ok(());
        }
        self.area
            .draw(&Polygon::new(pts.to_vec(), rgba(c).filled()))
            .map_err(err)
    }
    fn path(&mut self, pts: &[(i32, i32)], c: Color, width: u32) -> DrawResult {
        if pts.len() < 2 {
            return Ok(());
        }
        self.area
            .draw(&PathElement::new(
                pts.to_vec(),
                rgba(c).stroke_width(width.max(1)),
            ))
            .map_err(err)
    }
    fn circle(
        &mut self,
        center: (i32, i32),
        r: i32,
        c: Color,
        fill: bool,
        width: u32,
    ) -> DrawResult {
        let style = if fill {
            rgba(c).filled()
        } else {
            rgba(c).stroke_width(width.max(1))
        };
        self.area
            .draw(&Circle::new(center, r.max(1), style))
            .map_err(err)
    }
    fn rect(&mut self, a: (i32, i32), b: (i32, i32), c: Color) -> DrawResult {
        self.area
            .draw(&Rectangle::new([a, b], rgba(c).filled()))
            .map_err(err)
    }
    fn pixel(&mut self, p: (i32, i32), c: Color) -> DrawResult {
        self.area.draw_pixel(p, &rgba(c)).map_err(err)
    }
    fn text(
        &mut self,
        s: &str,
        top_left: (i32, i32),
        size: f64,
        c: Color,
        rot270: bool,
    ) -> DrawResult {
        // plotters' SVG backend writes font-size = size / 1.24 and dy = 0.76em
        // for a top anchor.
        let col = rgba(c);
        let mut style = TextStyle::from((FontFamily::Name(crate::font::FONT_FAMILY), size * 1.24))
            .color(&col)
            .pos(Pos::new(HPos::Left, VPos::Top));
        if rot270 {
            style = style.transform(FontTransform::Rotate270);
        }
        self.area.draw_text(s, &style, top_left).map_err(err)
    }
}

/// Logical-pixel drawing with clipping, on top of a [`Surface`].
pub(crate) struct Canvas<'s> {
    pub surf: &'s mut dyn Surface,
    /// Device pixels per logical pixel.
    pub scale: f64,
    /// Current clip rectangle (logical).
    pub clip: Option<Rect>,
    /// The box every label drawn now must lie inside (the figure, or the panel's cell
    /// while a panel is drawn), with its name for the error message.
    pub frame: Option<(Rect, &'static str)>,
    /// Labels whose ink left their frame, one message each (written by the text layout's `draw_text`).
    pub overflows: Vec<String>,
}

fn clip_segment(r: &Rect, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
    // Liang–Barsky.
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                if t > t1 {
                    return None;
                }
                t0 = t0.max(t);
            } else {
                if t < t0 {
                    return None;
                }
                t1 = t1.min(t);
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Split a polyline into the pieces inside `r`.
pub(crate) fn clip_polyline(r: &Rect, pts: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        match clip_segment(r, w[0], w[1]) {
            Some((a, b)) => {
                let joined = cur
                    .last()
                    .is_some_and(|l| (l.0 - a.0).abs() < 1e-9 && (l.1 - a.1).abs() < 1e-9);
                if !joined {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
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

/// Sutherland–Hodgman polygon clipping against `r`.
pub(crate) fn clip_polygon(r: &Rect, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut poly = pts.to_vec();
    type Inside = fn(&Rect, (f64, f64)) -> bool;
    type Cut = fn(&Rect, (f64, f64), (f64, f64)) -> (f64, f64);
    let edges: [(Inside, Cut); 4] = [
        (
            |r, p| p.0 >= r.x0,
            |r, a, b| {
                let t = (r.x0 - a.0) / (b.0 - a.0);
                (r.x0, a.1 + t * (b.1 - a.1))
            },
        ),
        (
            |r, p| p.0 <= r.x1,
            |r, a, b| {
                let t = (r.x1 - a.0) / (b.0 - a.0);
                (r.x1, a.1 + t * (b.1 - a.1))
            },
        ),
        (
            |r, p| p.1 >= r.y0,
            |r, a, b| {
                let t = (r.y0 - a.1) / (b.1 - a.1);
                (a.0 + t * (b.0 - a.0), r.y0)
            },
        ),
        (
            |r, p| p.1 <= r.y1,
            |r, a, b| {
                let t = (r.y1 - a.1) / (b.1 - a.1);
                (a.0 + t * (b.0 - a.0), r.y1)
            },
        ),
    ];
    for (inside, cut) in edges {
        if poly.is_empty() {
            break;
        }
        let input = std::mem::take(&mut poly);
        let n = input.len();
        for i in 0..n {
            let cur = input[i];
            let prev = input[(i + n - 1) % n];
            let (ci, pi) = (inside(r, cur), inside(r, prev));
            if ci {
                if !pi {
                    poly.push(cut(r, prev, cur));
                }
                poly.push(cur);
            } else if pi {
                poly.push(cut(r, prev, cur));
            }
        }
    }
    poly
}

impl Canvas<'_> {
    fn dev(&self, p: (f64, f64)) -> (i32, i32) {
        (
            (p.0 * self.scale).round() as i32,
            (p.1 * self.scale).round() as i32,
        )
    }

    /// Whether the backend is a bitmap.
    pub fn is_raster(&self) -> bool {
        self.surf.is_raster()
    }

    /// Filled axis-aligned rectangle (clipped).
    pub fn fill_rect(&mut self, r: Rect, c: Color) -> DrawResult {
        let r = match self.clip {
            Some(cl) => Rect::new(
                r.x0.max(cl.x0),
                r.y0.max(cl.y0),
                r.x1.min(cl.x1),
                r.y1.min(cl.y1),
            ),
            None => r,
        };
        if r.x1 <= r.x0 || r.y1 <= r.y0 {
            return Ok(());
        }
        let a = self.dev((r.x0, r.y0));
        let b = self.dev((r.x1, r.y1));
        if b.0 <= a.0 || b.1 <= a.1 {
            return Ok(());
        }
        // Both backends fill [a, b) — adjacent cells share their edge exactly.
        self.surf.rect(a, b, c)
    }

    /// Filled polygon (clipped).
    pub fn fill_polygon(&mut self, pts: &[(f64, f64)], c: Color) -> DrawResult {
        let pts = match self.clip {
            Some(cl) => clip_polygon(&cl, pts),
            None => pts.to_vec(),
        };
        if pts.len() < 3 {
            return Ok(());
        }
        let d: Vec<_> = pts.iter().map(|p| self.dev(*p)).collect();
        self.surf.polygon(&d, c)
    }

    /// Solid polyline of `width` logical pixels (clipped).
    pub fn stroke(&mut self, pts: &[(f64, f64)], c: Color, width: f64) -> DrawResult {
        if pts.len() < 2 {
            return Ok(());
        }
        let pieces = match self.clip {
            Some(cl) => clip_polyline(&cl, pts),
            None => vec![pts.to_vec()],
        };
        for piece in pieces {
            self.stroke_unclipped(&piece, c, width)?;
        }
        Ok(())
    }

    fn stroke_unclipped(&mut self, pts: &[(f64, f64)], c: Color, width: f64) -> DrawResult {
        let s = self.scale;
        // Drop points closer than ~0.4 device pixel to the previous kept one.
        let mut d: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
        for (i, p) in pts.iter().enumerate() {
            let q = (p.0 * s, p.1 * s);
            let keep = match d.last() {
                None => true,
                Some(l) => i + 1 == pts.len() || (q.0 - l.0).hypot(q.1 - l.1) > 0.4,
            };
            if keep {
                d.push(q);
            }
        }
        if d.len() < 2 {
            return Ok(());
        }
        let wd = width * s;
        if !self.surf.is_raster() || wd < 1.5 {
            let di: Vec<(i32, i32)> = d
                .iter()
                .map(|p| (p.0.round() as i32, p.1.round() as i32))
                .collect();
            return self.surf.path(&di, c, wd.round().max(1.0) as u32);
        }
        // Raster: one quad per segment plus round joins at sharp turns, so
        // self-crossing curves do not get even-odd holes.
        let h = 0.5 * wd;
        for (k, w) in d.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy);
            if len <= 0.0 {
                continue;
            }
            let (nx, ny) = (-dy / len * h, dx / len * h);
            let quad = [
                (a.0 + nx, a.1 + ny),
                (b.0 + nx, b.1 + ny),
                (b.0 - nx, b.1 - ny),
                (a.0 - nx, a.1 - ny),
            ];
            let qi: Vec<(i32, i32)> = quad
                .iter()
                .map(|p| (p.0.round() as i32, p.1.round() as i32))
                .collect();
            self.surf.polygon(&qi, c)?;
            if k + 2 < d.len() {
                let n = d[k + 2];
                let (ex, ey) = (n.0 - b.0, n.1 - b.1);
                let el = ex.hypot(ey);
                if el > 0.0 {
                    let cos = (dx * ex + dy * ey) / (len * el);
                    if cos < 0.97 {
                        self.surf.circle(
                            (b.0.round() as i32, b.1.round() as i32),
                            h.round() as i32,
                            c,
                            true,
                            1,
                        )?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Circle at a logical point (not clipped; callers skip off-plot markers).
    pub fn circle(
        &mut self,
        p: (f64, f64),
        r: f64,
        c: Color,
        fill: bool,
        width: f64,
    ) -> DrawResult {
        let d = self.dev(p);
        self.surf.circle(
            d,
            (r * self.scale).round() as i32,
            c,
            fill,
            (width * self.scale).round().max(1.0) as u32,
        )
    }

    /// Raw device pixel (used by the glyph rasteriser).
    pub fn pixel_dev(&mut self, p: (i32, i32), c: Color) -> DrawResult {
        self.surf.pixel(p, c)
    }

    /// Raw SVG text run at a logical top-left point, logical size.
    pub fn text_run(
        &mut self,
        s: &str,
        top_left: (f64, f64),
        size: f64,
        c: Color,
        rot270: bool,
    ) -> DrawResult {
        let d = self.dev(top_left);
        self.surf.text(s, d, size * self.scale, c, rot270)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_line_splits() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        let pts = [
            (-5.0, 5.0),
            (5.0, 5.0),
            (15.0, 5.0),
            (15.0, 6.0),
            (5.0, 6.0),
        ];
        let p = clip_polyline(&r, &pts);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0], vec![(0.0, 5.0), (5.0, 5.0), (10.0, 5.0)]);
    }

    #[test]
    fn clip_poly() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        let p = clip_polygon(&r, &[(-5.0, -5.0), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)]);
        assert_eq!(p.len(), 4);
        assert!(p.iter().all(|q| q.0 >= 0.0 && q.1 >= 0.0));
    }
}
