//! The embedded font, a tiny label markup, text layout and glyph rendering.
//!
//! # Markup
//! Labels are plain Unicode (Greek letters, `×`, `−`, `≤` … all come from the
//! embedded DejaVu Sans) plus:
//! * `_x` / `_{xyz}` — subscript (`s_t`, `M_c`, `E_{err}`, `α_V`). Without braces the
//!   subscript is the whole word of ASCII letters and digits after `_` (`M_max`, `P_SN`,
//!   `t_end`), or one other character (a Greek letter, `φ_σ`) with its combining accents;
//!   braces are needed for anything else (`s_{t,c}`, `α_{st}²`);
//! * `^x` / `^{xyz}` — superscript (`p̃^2`, `10^{−3}`; the same word rule);
//! * combining accents after a letter: U+0303 tilde (`p̃`, `d̃`, `τ̃`),
//!   U+0307 dot (`φ̇`), U+0308 diaeresis (`φ̈`), U+0302 hat, U+0304 bar.
//!   In PNGs the accent is placed over the letter's ink by this crate (the
//!   glyph rasteriser does no mark positioning); in SVGs the combining
//!   character is kept, so the viewer composes it and the text stays searchable;
//! * `\_`, `\^`, `\{`, `\}`, `\\` — literal characters.

use crate::canvas::{Canvas, DrawResult};
use crate::color::Color;
use ab_glyph::{point, Font, PxScale, ScaleFont};

use crate::font::font;

/// ab_glyph scale for an em size in pixels (CSS-like font size).
fn px_scale(em: f64) -> PxScale {
    let f = font();
    let upem = f.units_per_em().unwrap_or(2048.0) as f64;
    let h = f.height_unscaled() as f64;
    PxScale::from((em * h / upem) as f32)
}

/// Cap height as a fraction of the em (DejaVu Sans: 1493/2048).
pub(crate) const CAP: f64 = 0.729;
/// Descender depth as a fraction of the em.
pub(crate) const DESC: f64 = 0.236;

const SCRIPT: f64 = 0.72;
const SUB_DROP: f64 = 0.20;
const SUP_RISE: f64 = 0.42;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Level {
    Normal,
    Sub,
    Sup,
}

fn is_combining(c: char) -> bool {
    ('\u{0300}'..='\u{036F}').contains(&c)
}

/// Split markup into (level, text) segments.
fn parse(s: &str) -> Vec<(Level, String)> {
    let chars: Vec<char> = s.chars().collect();
    let mut out: Vec<(Level, String)> = Vec::new();
    let push = |lvl: Level, c: char, out: &mut Vec<(Level, String)>| match out.last_mut() {
        Some((l, t)) if *l == lvl => t.push(c),
        _ => out.push((lvl, c.to_string())),
    };
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '\\' && i + 1 < chars.len() && "_^{}\\".contains(chars[i + 1]) {
            push(Level::Normal, chars[i + 1], &mut out);
            i += 2;
            continue;
        }
        if (c == '_' || c == '^') && i + 1 < chars.len() {
            let lvl = if c == '_' { Level::Sub } else { Level::Sup };
            i += 1;
            if chars[i] == '{' {
                let mut j = i + 1;
                while j < chars.len() && chars[j] != '}' {
                    if chars[j] == '\\' && j + 1 < chars.len() {
                        j += 1;
                    }
                    push(lvl, chars[j], &mut out);
                    j += 1;
                }
                i = j + 1;
            } else if chars[i].is_ascii_alphanumeric() {
                // a whole word: `M_max`, `P_SN`, `t_end` (a space, a bracket, a comma, a
                // Greek letter or any other non-ASCII-alphanumeric character ends it)
                while i < chars.len()
                    && (chars[i].is_ascii_alphanumeric() || is_combining(chars[i]))
                {
                    push(lvl, chars[i], &mut out);
                    i += 1;
                }
            } else {
                push(lvl, chars[i], &mut out);
                i += 1;
                while i < chars.len() && is_combining(chars[i]) {
                    push(lvl, chars[i], &mut out);
                    i += 1;
                }
            }
            continue;
        }
        push(Level::Normal, c, &mut out);
        i += 1;
    }
    out
}

/// The visible text of a label with the markup removed (for tests and SVG checks).
pub fn plain_text(markup: &str) -> String {
    parse(markup).into_iter().map(|(_, t)| t).collect()
}

#[derive(Debug, Clone)]
struct PlacedGlyph {
    ch: char,
    x: f64,
    dy: f64,
    size: f64,
    accents: Vec<char>,
}

#[derive(Debug, Clone)]
struct Run {
    text: String,
    x: f64,
    dy: f64,
    size: f64,
}

/// A laid-out label: glyph positions relative to the start of the baseline.
#[derive(Debug, Clone)]
pub(crate) struct TextLayout {
    glyphs: Vec<PlacedGlyph>,
    runs: Vec<Run>,
    /// Advance width in pixels.
    pub width: f64,
    /// Whether any superscript rises above the cap height.
    pub has_sup: bool,
}

/// Lay out `markup` at em size `size` (pixels).
pub(crate) fn layout(markup: &str, size: f64) -> TextLayout {
    let f = font();
    let mut x = 0.0;
    let mut glyphs: Vec<PlacedGlyph> = Vec::new();
    let mut runs = Vec::new();
    let mut has_sup = false;
    for (lvl, text) in parse(markup) {
        let (sz, dy) = match lvl {
            Level::Normal => (size, 0.0),
            Level::Sub => (size * SCRIPT, size * SUB_DROP),
            Level::Sup => {
                has_sup = true;
                (size * SCRIPT, -size * SUP_RISE)
            }
        };
        let sf = f.as_scaled(px_scale(sz));
        let run_x = x;
        let mut prev = None;
        let mut first_in_run = true;
        for c in text.chars() {
            if is_combining(c) {
                if let Some(g) = glyphs.last_mut() {
                    if !first_in_run || lvl == Level::Normal {
                        g.accents.push(c);
                    }
                }
                continue;
            }
            let id = sf.glyph_id(c);
            if let Some(p) = prev {
                x += sf.kern(p, id) as f64;
            }
            glyphs.push(PlacedGlyph {
                ch: c,
                x,
                dy,
                size: sz,
                accents: Vec::new(),
            });
            x += sf.h_advance(id) as f64;
            prev = Some(id);
            first_in_run = false;
        }
        // A little air after a subscript/superscript.
        if lvl != Level::Normal {
            x += 0.05 * size;
        }
        runs.push(Run {
            text,
            x: run_x,
            dy,
            size: sz,
        });
    }
    TextLayout {
        glyphs,
        runs,
        width: x,
        has_sup,
    }
}

/// Measured width of a label in pixels.
pub(crate) fn text_width(markup: &str, size: f64) -> f64 {
    layout(markup, size).width
}

/// Advance width of plain text (no markup) at em size `size`.
fn plain_width(text: &str, size: f64) -> f64 {
    let f = font();
    let sf = f.as_scaled(px_scale(size));
    let mut x = 0.0;
    let mut prev = None;
    for c in text.chars().filter(|c| !is_combining(*c)) {
        let id = sf.glyph_id(c);
        if let Some(p) = prev {
            x += sf.kern(p, id) as f64;
        }
        x += sf.h_advance(id) as f64;
        prev = Some(id);
    }
    x
}

/// Split a run for SVG, where a viewer collapses leading, trailing and
/// repeated spaces: pieces between such spaces, each with its x offset.
fn svg_pieces(text: &str, size: f64) -> Vec<(f64, &str)> {
    let idx: Vec<(usize, char)> = text.char_indices().collect();
    let mut out = Vec::new();
    let mut k = 0;
    let mut start: Option<usize> = None;
    while k < idx.len() {
        let (b, c) = idx[k];
        if c == ' ' {
            let mut e = k;
            while e < idx.len() && idx[e].1 == ' ' {
                e += 1;
            }
            let inner_single = start.is_some() && e < idx.len() && e - k == 1;
            if !inner_single {
                if let Some(s0) = start.take() {
                    out.push((plain_width(&text[..s0], size), &text[s0..b]));
                }
            }
            k = e;
            continue;
        }
        if start.is_none() {
            start = Some(b);
        }
        k += 1;
    }
    if let Some(s0) = start {
        out.push((plain_width(&text[..s0], size), &text[s0..]));
    }
    out
}

/// Horizontal anchor of a label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HAlign {
    /// The point is the left end.
    #[default]
    Left,
    /// The point is the middle.
    Center,
    /// The point is the right end.
    Right,
}

/// Vertical anchor of a label (measured on capital letters / digits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VAlign {
    /// The point is at the top of the capitals.
    Top,
    /// The point is halfway up the capitals.
    #[default]
    Center,
    /// The point is on the baseline.
    Baseline,
}

fn accent_glyph(c: char) -> Option<char> {
    Some(match c {
        '\u{0303}' => '\u{02DC}',
        '\u{0302}' => '\u{02C6}',
        '\u{0304}' => '\u{00AF}',
        '\u{0305}' => '\u{00AF}',
        '\u{0307}' => '\u{02D9}',
        '\u{0308}' => '\u{00A8}',
        '\u{0301}' => '\u{00B4}',
        '\u{0300}' => '`',
        '\u{030C}' => '\u{02C7}',
        _ => return None,
    })
}

/// The ink box of a laid-out label, `(u_min, u_max, v_min, v_max)` in pixels relative
/// to the start of its baseline (v downwards), from the embedded font's glyph outlines;
/// accents add 0.35 em each above their letter. `None` for a label without ink.
pub(crate) fn ink_box(lay: &TextLayout) -> Option<(f64, f64, f64, f64)> {
    let f = font();
    let mut b: Option<(f64, f64, f64, f64)> = None;
    for g in &lay.glyphs {
        let glyph = f
            .glyph_id(g.ch)
            .with_scale_and_position(px_scale(g.size), point(g.x as f32, g.dy as f32));
        let Some(og) = f.outline_glyph(glyph) else {
            continue;
        };
        let r = og.px_bounds();
        let top = r.min.y as f64 - 0.35 * g.size * g.accents.len() as f64;
        let (u0, u1, v0, v1) = (r.min.x as f64, r.max.x as f64, top, r.max.y as f64);
        b = Some(match b {
            None => (u0, u1, v0, v1),
            Some((a, c, d, e)) => (a.min(u0), c.max(u1), d.min(v0), e.max(v1)),
        });
    }
    b
}

/// Draw a label. `(x, y)` is the anchor point in logical pixels; with
/// `rot270` the text reads bottom-to-top and the anchors refer to the
/// rotated text box. When the canvas has a frame, a label whose ink leaves it is
/// recorded in the canvas' overflows (and still drawn).
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_text(
    cv: &mut Canvas<'_>,
    markup: &str,
    x: f64,
    y: f64,
    size: f64,
    color: Color,
    h: HAlign,
    v: VAlign,
    rot270: bool,
) -> DrawResult {
    if markup.is_empty() || !x.is_finite() || !y.is_finite() {
        return Ok(());
    }
    let lay = layout(markup, size);
    // Local frame: u along the text, v downwards; baseline at v = 0.
    let u0 = match h {
        HAlign::Left => 0.0,
        HAlign::Center => -0.5 * lay.width,
        HAlign::Right => -lay.width,
    };
    let v0 = match v {
        VAlign::Top => CAP * size,
        VAlign::Center => 0.5 * CAP * size,
        VAlign::Baseline => 0.0,
    };
    // Local (u, v) relative to the baseline start → logical point.
    let map = |u: f64, vv: f64| -> (f64, f64) {
        let (lu, lv) = (u0 + u, v0 + vv);
        if rot270 {
            (x + lv, y - lu)
        } else {
            (x + lu, y + lv)
        }
    };
    if let Some((frame, name)) = cv.frame {
        if let Some((a, b, c, d)) = ink_box(&lay) {
            let (p, q) = (map(a, c), map(b, d));
            let (x0, x1) = (p.0.min(q.0), p.0.max(q.0));
            let (y0, y1) = (p.1.min(q.1), p.1.max(q.1));
            // Half a pixel of slack for anti-aliasing.
            let tol = 0.5;
            if x0 < frame.x0 - tol
                || x1 > frame.x1 + tol
                || y0 < frame.y0 - tol
                || y1 > frame.y1 + tol
            {
                cv.overflows.push(format!(
                    "\"{}\" spans x {x0:.0}–{x1:.0}, y {y0:.0}–{y1:.0} px, outside {name} x {:.0}–{:.0}, y {:.0}–{:.0} px",
                    plain_text(markup),
                    frame.x0,
                    frame.x1,
                    frame.y0,
                    frame.y1
                ));
            }
        }
    }
    if !cv.is_raster() {
        for r in &lay.runs {
            for (off, piece) in svg_pieces(&r.text, r.size) {
                // SVG: top of the em box is 0.76 em above the baseline (plotters' dy).
                let p = map(r.x + off, r.dy - 0.76 * r.size);
                cv.text_run(piece, p, r.size, color, rot270)?;
            }
        }
        return Ok(());
    }
    let s = cv.scale;
    let f = font();
    // Device-space origin of the local frame (integer, so 90° rotation maps
    // pixel grids exactly).
    let (ox, oy) = ((x * s).round() as i32, (y * s).round() as i32);
    let lu0 = u0 * s;
    let lv0 = v0 * s;
    let plot = |cv: &mut Canvas<'_>, lx: i32, ly: i32, cov: f32| -> DrawResult {
        if cov <= 0.0 {
            return Ok(());
        }
        let p = if rot270 {
            (ox + ly, oy - lx)
        } else {
            (ox + lx, oy + ly)
        };
        let a = (cov.min(1.0) as f64) * color.a;
        cv.pixel_dev(p, color.with_alpha(a))
    };
    for g in &lay.glyphs {
        let scale = px_scale(g.size * s);
        let pos = point((lu0 + g.x * s) as f32, (lv0 + g.dy * s) as f32);
        let glyph = f.glyph_id(g.ch).with_scale_and_position(scale, pos);
        let Some(og) = f.outline_glyph(glyph) else {
            continue;
        };
        let b = og.px_bounds();
        let mut buf = Vec::new();
        og.draw(|gx, gy, c| buf.push((gx as i32, gy as i32, c)));
        for (gx, gy, c) in buf {
            plot(cv, b.min.x as i32 + gx, b.min.y as i32 + gy, c)?;
        }
        // Accents stacked over the ink of the base glyph.
        let mut top = b.min.y as f64;
        let cx = 0.5 * (b.min.x + b.max.x) as f64;
        for a in &g.accents {
            let Some(ac) = accent_glyph(*a) else { continue };
            let probe = f
                .glyph_id(ac)
                .with_scale_and_position(scale, point(0.0, 0.0));
            let Some(po) = f.outline_glyph(probe) else {
                continue;
            };
            let pb = po.px_bounds();
            let gap = 0.07 * g.size * s;
            let dx = cx - 0.5 * (pb.min.x + pb.max.x) as f64;
            let dy = top - gap - pb.max.y as f64;
            let glyph = f
                .glyph_id(ac)
                .with_scale_and_position(scale, point(dx as f32, dy as f32));
            let Some(ao) = f.outline_glyph(glyph) else {
                continue;
            };
            let ab = ao.px_bounds();
            let mut buf = Vec::new();
            ao.draw(|gx, gy, c| buf.push((gx as i32, gy as i32, c)));
            for (gx, gy, c) in buf {
                plot(cv, ab.min.x as i32 + gx, ab.min.y as i32 + gy, c)?;
            }
            top = ab.min.y as f64;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_parses() {
        assert_eq!(
            parse("s_t"),
            vec![(Level::Normal, "s".into()), (Level::Sub, "t".into())]
        );
        assert_eq!(
            parse("E_{err} (J)"),
            vec![
                (Level::Normal, "E".into()),
                (Level::Sub, "err".into()),
                (Level::Normal, " (J)".into())
            ]
        );
        assert_eq!(plain_text("a\\_b^2"), "a_b2");
        assert_eq!(plain_text("τ\u{303}_c"), "τ\u{303}c");
    }

    /// A subscript without braces is the whole ASCII word after `_` (issue 27: `M_max`
    /// was drawn as M_m ax, the subscript taking one character): the laid-out runs of
    /// `M_max (N m)` are M at the base size on the baseline, `max` at the script size
    /// SCRIPT = 0.72 em dropped by SUB_DROP = 0.20 em, and ` (N m)` back on the baseline;
    /// every glyph of `max` carries the script size and drop, and the word ends at a
    /// space, a comma, a Greek letter or a superscript digit.
    #[test]
    fn a_subscript_without_braces_takes_the_whole_word() {
        let size = 20.0;
        let lay = layout("M_max (N m)", size);
        let runs: Vec<(&str, f64, f64)> = lay
            .runs
            .iter()
            .map(|r| (r.text.as_str(), r.size, r.dy))
            .collect();
        assert_eq!(
            runs,
            vec![
                ("M", size, 0.0),
                ("max", size * SCRIPT, size * SUB_DROP),
                (" (N m)", size, 0.0)
            ]
        );
        let sub: Vec<&PlacedGlyph> = lay.glyphs[1..4].iter().collect();
        assert_eq!(sub.iter().map(|g| g.ch).collect::<String>(), "max");
        for g in &sub {
            assert!((g.size - 14.4).abs() < 1e-12 && (g.dy - 4.0).abs() < 1e-12);
        }
        // the glyphs advance left to right, the subscript's after the M's advance
        assert!(sub.windows(2).all(|w| w[1].x > w[0].x) && sub[0].x > 0.0);
        assert_eq!(lay.glyphs[4].ch, ' ');
        assert_eq!(lay.glyphs[4].dy, 0.0);
        let levels = |m: &str| -> Vec<(Level, String)> { parse(m) };
        use Level::*;
        assert_eq!(
            levels("P_SN (3.4.11)"),
            vec![
                (Normal, "P".into()),
                (Sub, "SN".into()),
                (Normal, " (3.4.11)".into())
            ]
        );
        assert_eq!(
            levels("t_end/2"),
            vec![
                (Normal, "t".into()),
                (Sub, "end".into()),
                (Normal, "/2".into())
            ]
        );
        // a Greek letter, a comma or a superscript digit ends the word
        assert_eq!(
            levels("α_Vθ_a"),
            vec![
                (Normal, "α".into()),
                (Sub, "V".into()),
                (Normal, "θ".into()),
                (Sub, "a".into())
            ]
        );
        assert_eq!(
            levels("x_12,y"),
            vec![
                (Normal, "x".into()),
                (Sub, "12".into()),
                (Normal, ",y".into())
            ]
        );
        assert_eq!(
            levels("α_st²"),
            vec![
                (Normal, "α".into()),
                (Sub, "st".into()),
                (Normal, "²".into())
            ]
        );
        // one non-ASCII character with its accent, as before; braces as before
        assert_eq!(
            levels("φ_σ̇x"),
            vec![
                (Normal, "φ".into()),
                (Sub, "σ\u{307}".into()),
                (Normal, "x".into())
            ]
        );
        assert_eq!(
            levels("s_{t,c}(V)"),
            vec![
                (Normal, "s".into()),
                (Sub, "t,c".into()),
                (Normal, "(V)".into())
            ]
        );
        // the same rule for a superscript
        assert_eq!(
            levels("10^{−3} e^ab c"),
            vec![
                (Normal, "10".into()),
                (Sup, "−3".into()),
                (Normal, " e".into()),
                (Sup, "ab".into()),
                (Normal, " c".into())
            ]
        );
        // the label's width: the subscript drawn at the script size, narrower than the
        // same word at the base size
        assert!(lay.width < text_width("Mmax (N m)", size));
    }

    #[test]
    fn font_has_thesis_glyphs() {
        let f = font();
        for c in "φψστωκζθαβΔΩλμ×−≤≥±°·˜˙¨₀₁₂ᵗ⁻¹²³".chars()
        {
            assert_ne!(f.glyph_id(c).0, 0, "missing glyph for {c:?}");
        }
    }

    #[test]
    fn svg_pieces_avoid_collapsible_spaces() {
        let p: Vec<&str> = svg_pieces("  a b  c ", 10.0)
            .into_iter()
            .map(|(_, t)| t)
            .collect();
        assert_eq!(p, vec!["a b", "c"]);
        let offs = svg_pieces(" x", 10.0);
        assert!(offs[0].0 > 0.0);
        assert!(svg_pieces("   ", 10.0).is_empty());
    }

    #[test]
    fn widths_grow() {
        assert!(text_width("φ(t) (rad)", 20.0) > text_width("φ", 20.0));
        assert!(text_width("", 20.0) == 0.0);
    }
}
