//! Stroke primitives: dashed and clipped polylines, arrowheads, markers.

use super::*;

pub(super) fn dash_polyline(
    pts: &[(f64, f64)],
    pattern: &[f64],
    width: f64,
) -> Vec<Vec<(f64, f64)>> {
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

pub(super) fn stroke_styled(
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
pub(super) fn map_polyline(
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

pub(super) fn arrow_head(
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

pub(super) fn draw_marker(
    cv: &mut Canvas<'_>,
    m: Marker,
    p: (f64, f64),
    r: f64,
    c: Color,
) -> DrawResult {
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

pub(super) fn draw_line_arrows(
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
