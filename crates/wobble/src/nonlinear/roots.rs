//! Robust enumeration of the zeros of the balance function on (0, π/2].
//!
//! # Method
//! 1. A fixed grid of [`GRID`] cells on [0, π/2]; sin, cos, sinh, cosh at the nodes are
//!    tabulated once (they do not depend on the parameters), so F, F′, F″ at all nodes cost
//!    a few multiply-adds each.
//! 2. The first cell (0, φ₁] is treated in the reduced variable x = φ² with G = F/sin φ
//!    (even, smooth, G(0) = F′(0)), split at the extremum of its Taylor polynomial
//!    c₀ + c₁x + c₂x²; so small roots near a pitchfork, including the pair born at its
//!    degenerate point, are bracketed like any other.
//! 3. Every other cell is split at the zeros of F′ (extrema of F) and of F″ where F′ could
//!    have two zeros; F is then monotone on each piece and has a root there iff it changes
//!    sign. At an extremum φₑ with |F(φₑ)| ≤ 64 ε · scale the two roots have merged
//!    (tangency (2.2.29)); it is reported once, with multiplicity 2.
//! 4. Roots are refined by Brent's method to full precision.
//!
//! ## Reference
//! R. P. Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 4.

use super::balance::{sinh_cosh, Balance, BalanceValue};
use crate::params::SpringLaw;
use std::f64::consts::FRAC_PI_2;
use std::sync::OnceLock;

/// Number of grid cells on [0, π/2].
pub(crate) const GRID: usize = 512;

#[derive(Clone, Copy)]
struct Node {
    phi: f64,
    s: f64,
    c: f64,
    sh: f64,
    ch: f64,
}

fn table() -> &'static [Node] {
    static TABLE: OnceLock<Vec<Node>> = OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=GRID)
            .map(|i| {
                let phi = if i == GRID {
                    FRAC_PI_2
                } else {
                    FRAC_PI_2 * i as f64 / GRID as f64
                };
                let (s, c) = phi.sin_cos();
                let (sh, ch) = sinh_cosh(phi);
                Node { phi, s, c, sh, ch }
            })
            .collect()
    })
}

impl Balance {
    #[inline]
    fn at_node(&self, n: &Node) -> BalanceValue {
        let (sp, dsp, d2sp) = match self.spring {
            SpringLaw::Sinh => (n.sh, n.ch, n.sh),
            SpringLaw::Linear => (n.phi, 1.0, 0.0),
        };
        self.combine(n.s, n.c, sp, dsp, d2sp)
    }
}

/// A root of F on (0, π/2].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Root {
    pub phi: f64,
    /// 1, or 2 for a tangency (double root).
    pub multiplicity: u8,
}

/// Brent's root finder on a bracket [a, b] with f(a)·f(b) ≤ 0, to machine precision
/// (`wobble_ode::brent`, the same routine the integrators locate events with).
pub(crate) fn brent(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    wobble_ode::brent(f, (a, fa), (b, fb), 2e-300)
}

/// Every root of F in (0, π/2], ascending, each once (a tangency with multiplicity 2).
pub(crate) fn positive_roots(bal: &Balance, out: &mut Vec<Root>) {
    out.clear();
    let nodes = table();
    let tol = 64.0 * f64::EPSILON * bal.scale();
    // --- first cell, in x = φ² ---
    // G(x) = F/sin φ is even and smooth; its extremum in x (from the Taylor coefficients,
    // G ≈ c₀ + c₁x + c₂x²) splits the cell into monotone pieces, and the signs of the exact
    // G at the piece ends decide the roots, as in the other cells.
    let x1 = nodes[1].phi * nodes[1].phi;
    let [c0, c1, c2] = bal.reduced_taylor();
    let gx = |x: f64| {
        if x <= 0.0 {
            bal.slope_at_origin()
        } else {
            bal.reduced(x.sqrt()).0
        }
    };
    let g1 = bal.at_node(&nodes[1]).f / nodes[1].s;
    let mut xs = [(0.0, c0), (0.0, 0.0), (x1, g1)];
    let mut nx = 1;
    if c2 != 0.0 {
        let xe = -c1 / (2.0 * c2);
        if xe > 0.0 && xe < x1 {
            xs[1] = (xe, gx(xe));
            nx = 2;
        }
    }
    xs[nx] = xs[2];
    let gtol = 64.0 * f64::EPSILON * bal.scale();
    for k in 0..nx {
        let (xa, ga) = xs[k];
        let (xb, gb) = xs[k + 1];
        let interior = k + 1 < nx;
        if interior && gb.abs() <= gtol && ga.abs() > gtol {
            out.push(Root {
                phi: xb.sqrt(),
                multiplicity: 2,
            });
            continue;
        }
        if k > 0 && ga.abs() <= gtol {
            continue;
        }
        if ga * gb < 0.0 {
            let x = brent(gx, xa, xb, ga, gb);
            out.push(Root {
                phi: x.sqrt(),
                multiplicity: 1,
            });
        }
    }
    // --- the other cells ---
    let f = |p: f64| bal.f(p);
    let df = |p: f64| bal.df(p);
    let d2f = |p: f64| bal.eval(p).d2f;
    let mut left = bal.at_node(&nodes[1]);
    if left.f == 0.0 {
        out.push(Root {
            phi: nodes[1].phi,
            multiplicity: 1,
        });
    }
    for i in 1..GRID {
        let (a, b) = (nodes[i].phi, nodes[i + 1].phi);
        let right = bal.at_node(&nodes[i + 1]);
        cell(a, b, left, right, tol, &f, &df, &d2f, out);
        if right.f == 0.0 {
            out.push(Root {
                phi: b,
                multiplicity: if right.df.abs() <= tol { 2 } else { 1 },
            });
        }
        left = right;
    }
    // a root right at π/2 within rounding (the boundary (2.2.31))
    let last = bal.at_node(&nodes[GRID]);
    if last.f != 0.0
        && last.f.abs() <= tol
        && !matches!(out.last(), Some(r) if r.phi >= FRAC_PI_2 - 1e-12)
    {
        out.push(Root {
            phi: FRAC_PI_2,
            multiplicity: 1,
        });
    }
}

/// Roots strictly inside (a, b) (exact zeros at b are handled by the caller).
#[allow(clippy::too_many_arguments)]
fn cell(
    a: f64,
    b: f64,
    va: BalanceValue,
    vb: BalanceValue,
    tol: f64,
    f: &impl Fn(f64) -> f64,
    df: &impl Fn(f64) -> f64,
    d2f: &impl Fn(f64) -> f64,
    out: &mut Vec<Root>,
) {
    // extrema of F inside (a, b): zeros of F′
    let mut ext = [0.0f64; 2];
    let mut n_ext = 0;
    if va.df * vb.df < 0.0 {
        ext[0] = brent(df, a, b, va.df, vb.df);
        n_ext = 1;
    } else if va.d2f * vb.d2f < 0.0 {
        // F′ has an extremum inside; if F′ changes sign there, F has two extrema
        let m = brent(d2f, a, b, va.d2f, vb.d2f);
        let dm = df(m);
        if dm * va.df < 0.0 || (dm == 0.0 && va.df != 0.0) {
            ext[0] = brent(df, a, m, va.df, dm);
            ext[1] = brent(df, m, b, dm, vb.df);
            n_ext = 2;
        }
    }
    let mut pts = [(a, va.f), (0.0, 0.0), (0.0, 0.0), (b, vb.f)];
    let mut n = 1;
    for &e in ext.iter().take(n_ext) {
        if e > a && e < b {
            pts[n] = (e, f(e));
            n += 1;
        }
    }
    pts[n] = (b, vb.f);
    n += 1;
    for k in 0..n - 1 {
        let (x0, f0) = pts[k];
        let (x1, f1) = pts[k + 1];
        let interior_ext = k + 1 < n - 1;
        if interior_ext && f1.abs() <= tol && f1 != 0.0 {
            // a tangency: F and F′ vanish together within rounding
            if !matches!(out.last(), Some(r) if (r.phi - x1).abs() <= 1e-9) {
                out.push(Root {
                    phi: x1,
                    multiplicity: 2,
                });
            }
            continue;
        }
        if f0.abs() <= tol && k > 0 && f0 != 0.0 {
            // left point was a reported tangency
            continue;
        }
        if f0 * f1 < 0.0 {
            out.push(Root {
                phi: brent(f, x0, x1, f0, f1),
                multiplicity: 1,
            });
        } else if f1 == 0.0 && interior_ext {
            out.push(Root {
                phi: x1,
                multiplicity: 2,
            });
        }
    }
}
