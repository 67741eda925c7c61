//! The stable region's area in the (P, D) plane at the rider's τ: a lattice count over a
//! box that grows until the region no longer touches an open side.
#![allow(non_snake_case)]

use super::*;

/// Count the lattice cells (centres) with margin > τ over a box; returns (count, bounding
/// index box of the stable cells).
pub(super) fn count_cells(
    f: &dyn Fn(f64, f64) -> f64,
    tau: f64,
    b: Box2,
    n: usize,
) -> (usize, Option<(usize, usize, usize, usize)>) {
    let hx = (b.hi.0 - b.lo.0) / n as f64;
    let hy = (b.hi.1 - b.lo.1) / n as f64;
    let mut count = 0;
    let mut bb: Option<(usize, usize, usize, usize)> = None;
    for j in 0..n {
        let y = b.lo.1 + (j as f64 + 0.5) * hy;
        for i in 0..n {
            let x = b.lo.0 + (i as f64 + 0.5) * hx;
            if f(x, y) > tau {
                count += 1;
                bb = Some(match bb {
                    None => (i, i, j, j),
                    Some((a, c, d, e)) => (a.min(i), c.max(i), d.min(j), e.max(j)),
                });
            }
        }
    }
    (count, bb)
}

/// Area of {margin > τ} in (P, D) [N m · N m s], whether it stayed open, evaluations.
pub(super) fn region_area(
    f: &dyn Fn(f64, f64) -> f64,
    tau: f64,
    sc: Scales,
    best: Maximum,
    n: usize,
) -> (f64, bool, usize) {
    if best.value <= tau {
        // not even the best gains keep the margin: the region is empty (to the
        // resolution of the search)
        return (0.0, false, 0);
    }
    let ql = q_limit(&sc);
    let mut b = Box2 {
        lo: (1.0, (-6.0f64).max(-ql)),
        hi: (5.0, 6.0f64.min(ql)),
    };
    let mut evals = 0;
    let mut open = false;
    let mut bbox = None;
    for round in 0..=12 {
        let (_, bb) = count_cells(f, tau, b, n);
        evals += n * n;
        let Some((i0, i1, j0, j1)) = bb else {
            // the region is smaller than a cell: zoom onto the best gains
            let (x, y) = best.at;
            let (wx, wy) = ((b.hi.0 - b.lo.0) / 8.0, (b.hi.1 - b.lo.1) / 8.0);
            b = Box2 {
                lo: ((x - wx).max(1.0), (y - wy).max(-ql)),
                hi: (x + wx, (y + wy).min(ql)),
            };
            continue;
        };
        let grow_p = i1 == n - 1;
        let grow_qlo = j0 == 0 && b.lo.1 > -ql;
        let grow_qhi = j1 == n - 1 && b.hi.1 < ql;
        let hx = (b.hi.0 - b.lo.0) / n as f64;
        let hy = (b.hi.1 - b.lo.1) / n as f64;
        bbox = Some(Box2 {
            lo: (
                (b.lo.0 + (i0 as f64 - 1.0) * hx).max(1.0),
                (b.lo.1 + (j0 as f64 - 1.0) * hy).max(-ql),
            ),
            hi: (
                b.lo.0 + (i1 as f64 + 2.0) * hx,
                (b.lo.1 + (j1 as f64 + 2.0) * hy).min(ql),
            ),
        });
        if !(grow_p || grow_qlo || grow_qhi) {
            break;
        }
        if round == 12 {
            open = true;
            break;
        }
        let (wx, wy) = (b.hi.0 - b.lo.0, b.hi.1 - b.lo.1);
        if grow_p {
            b.hi.0 += wx;
        }
        if grow_qlo {
            b.lo.1 = (b.lo.1 - wy).max(-ql);
        }
        if grow_qhi {
            b.hi.1 = (b.hi.1 + wy).min(ql);
        }
    }
    let Some(bb) = bbox else {
        return (0.0, false, evals);
    };
    let (count, _) = count_cells(f, tau, bb, n);
    evals += n * n;
    let cell = (bb.hi.0 - bb.lo.0) / n as f64 * (bb.hi.1 - bb.lo.1) / n as f64;
    (count as f64 * cell * sc.p_unit * sc.d_unit, open, evals)
}
