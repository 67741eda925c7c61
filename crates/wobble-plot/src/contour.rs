//! Marching squares with segments joined into polylines.

use crate::grid::Grid;
use std::collections::HashMap;

/// Level curves of `grid` at `level`, as polylines in data coordinates.
///
/// An inconsistent grid (see [`Grid::is_consistent`]) gives no curves.
/// Cells with a non-finite corner are skipped (the curve breaks there).
/// Saddle cells are resolved with the cell-centre average. Segments are joined
/// exactly through shared cell edges, so a closed curve comes back as one
/// polyline whose last point equals its first.
pub fn contour_lines(grid: &Grid<f64>, level: f64) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (grid.nx, grid.ny);
    if nx < 2 || ny < 2 || !level.is_finite() || !grid.is_consistent() {
        return Vec::new();
    }
    let g = grid.geom();
    let v = |i: usize, j: usize| grid.values[j * nx + i];
    // Edge ids: horizontal edge (i,j)-(i+1,j) → 2k, vertical (i,j)-(i,j+1) → 2k+1.
    let hid = |i: usize, j: usize| 2 * (j * nx + i);
    let vid = |i: usize, j: usize| 2 * (j * nx + i) + 1;
    let mut points: HashMap<usize, (f64, f64)> = HashMap::new();
    let mut point_on = |id: usize, a: (f64, f64, f64), b: (f64, f64, f64)| -> usize {
        points.entry(id).or_insert_with(|| {
            let t = if b.2 == a.2 {
                0.5
            } else {
                (level - a.2) / (b.2 - a.2)
            };
            let t = t.clamp(0.0, 1.0);
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        });
        id
    };
    let mut segs: Vec<(usize, usize)> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let (v00, v10, v11, v01) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            if ![v00, v10, v11, v01].iter().all(|x| x.is_finite()) {
                continue;
            }
            let code = (v00 >= level) as u8
                | ((v10 >= level) as u8) << 1
                | ((v11 >= level) as u8) << 2
                | ((v01 >= level) as u8) << 3;
            if code == 0 || code == 15 {
                continue;
            }
            let (x0, x1, y0, y1) = (g.xi(i), g.xi(i + 1), g.yj(j), g.yj(j + 1));
            let c00 = (x0, y0, v00);
            let c10 = (x1, y0, v10);
            let c11 = (x1, y1, v11);
            let c01 = (x0, y1, v01);
            // Edges: bottom, right, top, left.
            let mut e = |k: u8| -> usize {
                match k {
                    0 => point_on(hid(i, j), c00, c10),
                    1 => point_on(vid(i + 1, j), c10, c11),
                    2 => point_on(hid(i, j + 1), c01, c11),
                    _ => point_on(vid(i, j), c00, c01),
                }
            };
            let centre_high = 0.25 * (v00 + v10 + v11 + v01) >= level;
            let pairs: &[(u8, u8)] = match code {
                1 | 14 => &[(3, 0)],
                2 | 13 => &[(0, 1)],
                3 | 12 => &[(3, 1)],
                4 | 11 => &[(1, 2)],
                6 | 9 => &[(0, 2)],
                7 | 8 => &[(3, 2)],
                5 => {
                    if centre_high {
                        &[(3, 2), (0, 1)]
                    } else {
                        &[(3, 0), (1, 2)]
                    }
                }
                10 => {
                    if centre_high {
                        &[(3, 0), (1, 2)]
                    } else {
                        &[(3, 2), (0, 1)]
                    }
                }
                _ => &[],
            };
            for &(a, b) in pairs {
                let (pa, pb) = (e(a), e(b));
                if pa != pb {
                    segs.push((pa, pb));
                }
            }
        }
    }
    join(&segs, &points)
}

fn join(segs: &[(usize, usize)], pts: &HashMap<usize, (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut adj: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &(a, b)) in segs.iter().enumerate() {
        adj.entry(a).or_default().push(k);
        adj.entry(b).or_default().push(k);
    }
    let mut used = vec![false; segs.len()];
    let mut out = Vec::new();
    let other = |k: usize, p: usize| if segs[k].0 == p { segs[k].1 } else { segs[k].0 };
    let walk = |start_seg: usize, from: usize, used: &mut Vec<bool>| -> Vec<usize> {
        let mut chain = vec![from];
        let mut k = start_seg;
        let mut p = from;
        loop {
            used[k] = true;
            p = other(k, p);
            chain.push(p);
            match adj[&p].iter().find(|&&q| !used[q]) {
                Some(&q) => k = q,
                None => break,
            }
        }
        chain
    };
    // Open chains first: start at points used by a single segment.
    let mut starts: Vec<usize> = adj
        .iter()
        .filter(|(_, v)| v.len() == 1)
        .map(|(p, _)| *p)
        .collect();
    starts.sort_unstable();
    for p in starts {
        let k = adj[&p][0];
        if !used[k] {
            let c = walk(k, p, &mut used);
            out.push(c.iter().map(|id| pts[id]).collect());
        }
    }
    for k in 0..segs.len() {
        if !used[k] {
            let c = walk(k, segs[k].0, &mut used);
            out.push(c.iter().map(|id| pts[id]).collect());
        }
    }
    out
}
