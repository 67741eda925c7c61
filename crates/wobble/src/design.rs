//! Where to stand and which board (issue 16, item 2): for a rider (h, m, τ) on a board
//! (l, κ, s_t, a), the gains (P, D) that give the largest delay margin at each speed,
//! that margin, the area of the stable P–D region at the rider's τ, and, over two board
//! or stance parameters, the highest speed at which the rider keeps a delay margin of at
//! least X % above their τ with the best gains.
//!
//! # Scaling
//! In the dimensionless gains p̃ = P (α_st² + α_V²θ_h)/(s_t α_g²) (3.4.14) and
//! q = D (α_st² + α_V²θ_h)/(s_t α_g) the quasi-polynomial (3.4.8) divided by α_g² is
//! (1 + (q/r) e^{−λ̃τ̃}) λ̃² + (q + p̃/r) e^{−λ̃τ̃} λ̃ + p̃ e^{−λ̃τ̃} − 1 with λ̃ = λ/α_g,
//! τ̃ = α_g τ: the board and the speed enter only through r (3.4.14) (d̃ = q/r, and
//! r = ±∞ when α_V θ_a = 0). So the best dimensionless margin τ̃*(r) is a function of r
//! alone, which is what makes the highest-speed chart cheap: the set of r at which the
//! rider keeps the margin is found once ([`margin_set`]), and each chart point only asks
//! at which speeds its r(V) lies in that set (a quadratic in V). This holds for the
//! undamped board only: with truck damping c_t > 0 the equation is retarded and depends on
//! c_t as well, so a chart with damped trucks scans the speeds directly ([`ChartMethod`]).
//!
//! # The gains that maximise the delay margin
//! The delay margin of a gain pair is [`crate::linear::delay_margin`]: the smallest τ at
//! which a root of (3.4.8) reaches the imaginary axis, starting from the undelayed PD
//! skater (0 when the PD skater is not stable or |d̃| ≥ 1). For p̃ > 1 and |d̃| < 1 a root
//! always crosses (the crossing polynomial of [`crate::linear::critical::delay_crossings`]
//! is negative at ω = 0 and positive at ω → ∞), so the margin is finite.
//!
//! Its supremum over all gains lies on the saddle-node line p̃ = 1 (P = P_c, (3.3.14)):
//! as τ grows to the largest τ admitting a stable domain (3.4.28) the domain shrinks to
//! the start (3.4.25) of the Hopf curve, on that line. Gains on the line leave a zero
//! root (no static margin), so the search keeps P ≥ (1 + `static_margin`) P_c.
//!
//! The margin over (p̃, q) is only piecewise smooth (the smallest of the crossing delays
//! of two frequencies, each wrapped modulo 2π/ω) and can have several local maxima. The
//! search is therefore global first and local second ([`maximise`]): the margin on a
//! `grid × grid` lattice over the box p̃ ∈ [1 + static_margin, 1 + static_margin + 4],
//! q ∈ [−6, 6] ∩ {|q| < |r|}, then a compass (pattern) search, which needs no gradient,
//! from each of the best `seeds` lattice local maxima, keeping the best end point.
//! `tests/all/design.rs` checks it against a brute-force lattice 10× finer and against the
//! closed form (3.4.28).
//!
//! # The stable region's area
//! The region is the set of gains stable at every delay in [0, τ] (delay margin > τ):
//! counted on a `area_grid × area_grid` lattice of cell centres over a box that grows
//! (doubling) until the region no longer touches an open side, then recounted on a
//! lattice over the region's bounding box; the area is in N m · N m s.
#![allow(non_snake_case)]

use crate::error::ParamError;
use crate::executor::{self, ExecError};
use crate::groups::Groups;
use crate::params::Params;
use crate::sweep::{SweepAxis, SweepError};
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use wobble_fmt::num;

/// Why a design could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A parameter point that does not validate.
    #[error("{at}: {source}")]
    Param {
        /// Where (e.g. `V = 3`).
        at: String,
        /// Why.
        #[source]
        source: ParamError,
    },
    /// A bad axis.
    #[error(transparent)]
    Axis(#[from] SweepError),
    /// A bad thread count.
    #[error(transparent)]
    Exec(#[from] ExecError),
    /// A bad option.
    #[error("{field} = {value}: {allowed}")]
    Option {
        /// The option.
        field: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

fn bad(
    field: &'static str,
    value: impl std::fmt::Display,
    allowed: impl Into<String>,
) -> DesignError {
    DesignError::Option {
        field,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// How the best gains and the region are searched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct SearchOptions {
    /// Points per side of the lattice of the global stage (≥ 5).
    pub grid: usize,
    /// Local maxima of the lattice refined by compass search (≥ 1).
    pub seeds: usize,
    /// P ≥ (1 + static_margin) P_c: the least relative excess of P over the saddle-node
    /// gain P_c (3.3.14), where the delay margin's supremum lies (0 < static_margin ≤ 1).
    pub static_margin: f64,
    /// Points per side of the lattice that counts the stable region (≥ 10).
    pub area_grid: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            grid: 41,
            seeds: 6,
            static_margin: 0.01,
            area_grid: 120,
        }
    }
}

impl SearchOptions {
    /// Refuse sizes and margins outside the documented ranges.
    pub fn validate(&self) -> Result<(), DesignError> {
        if !(5..=2000).contains(&self.grid) {
            return Err(bad("grid", self.grid, "a whole number from 5 to 2000"));
        }
        if !(1..=100).contains(&self.seeds) {
            return Err(bad("seeds", self.seeds, "a whole number from 1 to 100"));
        }
        if !(self.static_margin.is_finite()
            && self.static_margin > 0.0
            && self.static_margin <= 1.0)
        {
            return Err(bad(
                "static_margin",
                num(self.static_margin),
                "a number in (0, 1] (P ≥ (1 + static_margin) P_c)",
            ));
        }
        if !(10..=2000).contains(&self.area_grid) {
            return Err(bad(
                "area_grid",
                self.area_grid,
                "a whole number from 10 to 2000",
            ));
        }
        Ok(())
    }
}

/// The scales between dimensionless and dimensional gains at a parameter point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scales {
    /// r of (3.4.14); ±∞ when α_V θ_a = 0.
    r: f64,
    /// P per unit p̃: s_t α_g²/(α_st² + α_V²θ_h) [N m] (= P_c at p̃ = 1).
    p_unit: f64,
    /// D per unit q: s_t α_g/(α_st² + α_V²θ_h) [N m s].
    d_unit: f64,
    /// α_g [1/s].
    alpha_g: f64,
    /// The undamped board (c_t = 0): the equation is neutral and needs |d̃| < 1.
    neutral: bool,
}

fn scales(p: &Params) -> Scales {
    let g = Groups::new(p);
    let s = g.stiffness();
    let avta = g.alpha_V * g.theta_a;
    Scales {
        r: if avta == 0.0 {
            f64::INFINITY
        } else {
            s / (g.alpha_g * avta)
        },
        p_unit: p.s_t * g.alpha_g * g.alpha_g / s,
        d_unit: p.s_t * g.alpha_g / s,
        alpha_g: g.alpha_g,
        neutral: p.c_t == 0.0,
    }
}

/// The search box in (p̃, q): p̃ ∈ [lo.0, hi.0], q ∈ [lo.1, hi.1].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Box2 {
    lo: (f64, f64),
    hi: (f64, f64),
}

/// |d̃| = |q/r| < 1 with a little room: the neutral operator must be stable (undamped
/// board); on damped trucks (c_t > 0) the equation is retarded and q is not bounded so.
fn q_limit(sc: &Scales) -> f64 {
    if sc.neutral {
        sc.r.abs() * (1.0 - 1e-9)
    } else {
        f64::INFINITY
    }
}

fn gain_box(sc: &Scales, static_margin: f64) -> Box2 {
    let ql = q_limit(sc);
    Box2 {
        lo: (1.0 + static_margin, (-6.0f64).max(-ql)),
        hi: (1.0 + static_margin + 4.0, 6.0f64.min(ql)),
    }
}

/// The delay margin \[s\] at the dimensionless gains (p̃, q): [`crate::linear::delay_margin`]
/// of `base` with P = p̃ P-unit and D = q D-unit; 0 where it is absent (the PD skater not
/// stable, |d̃| ≥ 1).
fn margin_at(base: &Params, sc: &Scales, pt: f64, q: f64) -> f64 {
    let mut p = *base;
    p.P = pt * sc.p_unit;
    p.D = q * sc.d_unit;
    crate::linear::delay_margin(&p).unwrap_or(0.0)
}

/// The result of [`maximise`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Maximum {
    /// Where (x, y).
    pub at: (f64, f64),
    /// The value there.
    pub value: f64,
    /// Evaluations of the function.
    pub evaluations: usize,
}

/// The global maximum of `f` over the box [lo.0, hi.0] × [lo.1, hi.1]: `f` on a
/// `grid × grid` lattice (ends included), then from each of the `seeds` best lattice
/// points that are local maxima (≥ their 8 neighbours) a compass search (steps in the 8
/// lattice directions, halved when no step improves, down to 10⁻⁹ of the box; every point
/// clamped into the box); the best end point. Deterministic; used for the gains and
/// tested on its own (`tests/all/design.rs`) on a function whose lower peak has the wider basin.
pub fn maximise(
    f: &(dyn Fn(f64, f64) -> f64 + Sync),
    lo: (f64, f64),
    hi: (f64, f64),
    grid: usize,
    seeds: usize,
) -> Maximum {
    let n = grid.max(2);
    let hx = (hi.0 - lo.0) / (n - 1) as f64;
    let hy = (hi.1 - lo.1) / (n - 1) as f64;
    let xs = |i: usize| {
        if i + 1 == n {
            hi.0
        } else {
            lo.0 + i as f64 * hx
        }
    };
    let ys = |j: usize| {
        if j + 1 == n {
            hi.1
        } else {
            lo.1 + j as f64 * hy
        }
    };
    let mut v = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            let z = f(xs(i), ys(j));
            v[j * n + i] = if z.is_nan() { f64::NEG_INFINITY } else { z };
        }
    }
    let mut evals = n * n;
    let mut peaks: Vec<(usize, usize)> = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let z = v[j * n + i];
            let mut top = true;
            for dj in -1i64..=1 {
                for di in -1i64..=1 {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    if (di, dj) != (0, 0)
                        && ii >= 0
                        && jj >= 0
                        && (ii as usize) < n
                        && (jj as usize) < n
                        && v[jj as usize * n + ii as usize] > z
                    {
                        top = false;
                    }
                }
            }
            if top {
                peaks.push((i, j));
            }
        }
    }
    // best first; ties by index, so the result does not depend on anything but f
    peaks.sort_by(|a, b| {
        v[b.1 * n + b.0]
            .total_cmp(&v[a.1 * n + a.0])
            .then((a.1, a.0).cmp(&(b.1, b.0)))
    });
    // a plateau gives many equal neighbours: keep seeds apart by at least 2 cells
    let mut chosen: Vec<(usize, usize)> = Vec::new();
    for pk in peaks {
        if chosen.len() >= seeds {
            break;
        }
        if chosen
            .iter()
            .all(|c| c.0.abs_diff(pk.0) > 2 || c.1.abs_diff(pk.1) > 2)
        {
            chosen.push(pk);
        }
    }
    let clamp = |x: f64, a: f64, b: f64| x.max(a).min(b);
    let mut best = Maximum {
        at: (xs(0), ys(0)),
        value: v[0],
        evaluations: 0,
    };
    for (i, j) in chosen {
        let (mut x, mut y, mut z) = (xs(i), ys(j), v[j * n + i]);
        let (mut sx, mut sy) = (0.5 * hx, 0.5 * hy);
        let stop_x = 1e-9 * (hi.0 - lo.0).abs().max(f64::MIN_POSITIVE);
        let stop_y = 1e-9 * (hi.1 - lo.1).abs().max(f64::MIN_POSITIVE);
        let mut budget = 4000;
        while (sx > stop_x || sy > stop_y) && budget > 0 {
            let mut moved = false;
            for (dx, dy) in [
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
            ] {
                let (cx, cy) = (
                    clamp(x + dx * sx, lo.0, hi.0),
                    clamp(y + dy * sy, lo.1, hi.1),
                );
                if (cx, cy) == (x, y) {
                    continue;
                }
                let c = f(cx, cy);
                evals += 1;
                budget -= 1;
                if c > z {
                    (x, y, z) = (cx, cy, c);
                    moved = true;
                    break;
                }
            }
            if !moved {
                sx *= 0.5;
                sy *= 0.5;
            }
        }
        if z > best.value || (best.evaluations == 0 && z >= best.value) {
            best = Maximum {
                at: (x, y),
                value: z,
                evaluations: 1,
            };
        }
    }
    best.evaluations = evals;
    best
}

/// The best gains at one parameter point (its own V, rider and board).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedDesign {
    /// Speed \[m/s\].
    pub V: f64,
    /// The proportional gain that maximises the delay margin [N m/rad].
    pub P: f64,
    /// The derivative gain that maximises the delay margin [N m s/rad].
    pub D: f64,
    /// p̃ of the best gains (3.4.14).
    pub p_tilde: f64,
    /// d̃ = q/r of the best gains (3.4.14).
    pub d_tilde: f64,
    /// The largest delay margin \[s\] (0: no gains stabilise even without delay).
    pub delay_margin: f64,
    /// delay_margin/τ.
    pub margin_ratio: f64,
    /// Area of the gains stable at every delay up to the rider's τ [N m · N m s].
    pub region_area: f64,
    /// The region still touched the search box after the box had grown 12 times: the
    /// area is a lower bound.
    pub region_open: bool,
    /// r of (3.4.14) (±∞ when α_V θ_a = 0: serialised as null).
    #[serde(serialize_with = "ser_finite")]
    pub r: f64,
    /// The saddle-node gain P_c (3.3.14) [N m].
    pub P_c: f64,
    /// The largest τ with a stable p̃–d̃ domain from (3.4.28) \[s\], where that bound holds
    /// (r ≥ 0.75 or r ≤ −1.2, see [`crate::linear::critical::tau_tilde_max`]); NaN elsewhere.
    #[serde(serialize_with = "ser_finite")]
    pub tau_max: f64,
    /// Evaluations of the delay margin.
    pub evaluations: usize,
}

fn ser_finite<S: serde::Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// The search settings and the point checked (a controlled board needs s_t > 0), and the
/// point's scales: what [`best_delay_margin`] and [`design_at`] start from.
fn checked_scales(p: &Params, o: &SearchOptions) -> Result<Scales, DesignError> {
    o.validate()?;
    p.validate().map_err(|e| DesignError::Param {
        at: format!("V = {}", num(p.V)),
        source: e,
    })?;
    if p.s_t <= 0.0 {
        return Err(bad(
            "s_t",
            num(p.s_t),
            "the controlled models need s_t > 0 (they divide by s_t, eq. 3.1.14)",
        ));
    }
    Ok(scales(p))
}

/// The largest delay margin \[s\] over the gains at `p` (its V, τ): [`design_at`]'s
/// search without the region's area.
pub fn best_delay_margin(p: &Params, o: &SearchOptions) -> Result<f64, DesignError> {
    let sc = checked_scales(p, o)?;
    let bx = gain_box(&sc, o.static_margin);
    let best = maximise(
        &|pt, q| margin_at(p, &sc, pt, q),
        bx.lo,
        bx.hi,
        o.grid,
        o.seeds,
    );
    Ok(best.value)
}

/// The best gains, their delay margin and the stable region's area at `p` (its V, τ).
pub fn design_at(p: &Params, o: &SearchOptions) -> Result<SpeedDesign, DesignError> {
    let sc = checked_scales(p, o)?;
    let f = |pt: f64, q: f64| margin_at(p, &sc, pt, q);
    let bx = gain_box(&sc, o.static_margin);
    let best = maximise(&f, bx.lo, bx.hi, o.grid, o.seeds);
    let (area, open, area_evals) = region_area(&f, p.tau, sc, best, o.area_grid);
    let r_cf = if sc.r.is_finite() {
        sc.r
    } else {
        f64::INFINITY
    };
    let tau_max = if sc.neutral && (r_cf >= 0.75 || r_cf <= -1.2) {
        crate::linear::critical::tau_tilde_max(r_cf)
            .map(|t| t / sc.alpha_g)
            .unwrap_or(f64::NAN)
    } else {
        f64::NAN
    };
    let (pt, q) = best.at;
    Ok(SpeedDesign {
        V: p.V,
        P: pt * sc.p_unit,
        D: q * sc.d_unit,
        p_tilde: pt,
        d_tilde: if sc.r.is_finite() { q / sc.r } else { 0.0 },
        delay_margin: best.value,
        margin_ratio: if p.tau > 0.0 {
            best.value / p.tau
        } else {
            f64::INFINITY
        },
        region_area: area,
        region_open: open,
        r: sc.r,
        P_c: sc.p_unit,
        tau_max,
        evaluations: best.evaluations + area_evals,
    })
}

/// Count the lattice cells (centres) with margin > τ over a box; returns (count, bounding
/// index box of the stable cells).
fn count_cells(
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
fn region_area(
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

/// What `wobble design` computes over speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct DesignOptions {
    /// The rider and the board; V, P and D are replaced.
    pub base: Params,
    /// The speeds (key `V`).
    pub speeds: SweepAxis,
    /// The search.
    pub search: SearchOptions,
    /// Threads (None: all cores), as [`executor::map_indexed`].
    pub threads: Option<usize>,
}

impl DesignOptions {
    /// Checked options: the axis must be V, the base valid with s_t > 0.
    pub fn new(base: Params, speeds: SweepAxis) -> Result<Self, DesignError> {
        if crate::params::canonical_key(&speeds.key) != Some("V") {
            return Err(bad(
                "speeds",
                crate::fmt::echo(&speeds.key),
                "the speed axis is V (V:MIN:MAX:POINTS)",
            ));
        }
        let o = DesignOptions {
            base,
            speeds,
            search: SearchOptions::default(),
            threads: None,
        };
        o.validate()?;
        Ok(o)
    }

    /// Everything checked before any work.
    pub fn validate(&self) -> Result<(), DesignError> {
        self.search.validate()?;
        executor::check_threads(self.threads)?;
        self.base.validate().map_err(|e| DesignError::Param {
            at: "the base parameters".into(),
            source: e,
        })?;
        if self.base.s_t <= 0.0 {
            return Err(bad(
                "s_t",
                num(self.base.s_t),
                "the controlled models need s_t > 0 (they divide by s_t, eq. 3.1.14)",
            ));
        }
        if self.base.tau <= 0.0 {
            return Err(bad(
                "tau",
                num(self.base.tau),
                "a design needs the rider's reflex delay τ > 0",
            ));
        }
        if self.speeds.points > 10_000 {
            return Err(bad("speeds", self.speeds.points, "at most 10000 speeds"));
        }
        Ok(())
    }
}

/// The best gains, margin and region at each speed, in parallel and in order
/// ([`executor::map_indexed`]: the same numbers for any number of threads).
pub fn design_over_speed(o: &DesignOptions) -> Result<Vec<SpeedDesign>, DesignError> {
    o.validate()?;
    let out = executor::map_indexed(o.speeds.points, o.threads, &|i| {
        let mut p = o.base;
        p.V = o.speeds.value(i);
        design_at(&p, &o.search)
    })?;
    out.into_iter().collect()
}

/// The delay margin asked for in percent above τ (`wobble design --margin`, Python
/// `margin=`), 0 to 1000 %, as the fraction [`ChartOptions::fraction`]; `field` names it
/// in the refusal, which prints the value as given ([`crate::fmt::exact`]: `1e300`, not
/// 301 digits).
///
/// ```
/// assert_eq!(wobble::design::margin_percent("--margin", 10.0).unwrap(), 0.1);
/// let e = wobble::design::margin_percent("--margin", 1e300).unwrap_err();
/// assert_eq!(e.to_string(), "--margin = 1e300: a percentage from 0 to 1000");
/// ```
pub fn margin_percent(field: &str, percent: f64) -> Result<f64, ParamError> {
    if percent.is_finite() && (0.0..=1000.0).contains(&percent) {
        return Ok(percent / 100.0);
    }
    Err(ParamError::OutOfRange {
        field: field.into(),
        value: percent,
        allowed: "a percentage from 0 to 1000".into(),
    })
}

/// The least excess of P over P_c in percent (`--static-margin`, Python
/// `static_margin=`), in (0, 100], as the fraction [`SearchOptions::static_margin`].
pub fn static_margin_percent(field: &str, percent: f64) -> Result<f64, ParamError> {
    if percent.is_finite() && percent > 0.0 && percent <= 100.0 {
        return Ok(percent / 100.0);
    }
    Err(ParamError::OutOfRange {
        field: field.into(),
        value: percent,
        allowed: "a percentage in (0, 100]".into(),
    })
}

/// The keys a highest-speed chart may vary: the board and the stance. Truck damping c_t
/// breaks the r-scaling of the fast path, so a chart with a c_t axis or a damped base is
/// computed by the direct scan over speed ([`ChartMethod::SpeedScan`]).
pub const CHART_KEYS: [&str; 5] = ["kappa_deg", "s_t", "a", "l", "c_t"];

/// How a highest-speed chart was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChartMethod {
    /// The undamped board (c_t = 0 everywhere): the set of 1/r keeping the margin, found
    /// once ([`margin_set`]), and per board a quadratic in V ([`highest_speed`]); the
    /// speed is exact up to the bisection.
    RScaling,
    /// Damped trucks (c_t > 0 somewhere): the best margin ([`design_at`]'s gain search) at
    /// each of `speed_points` equally spaced speeds per board, upwards until the first
    /// speed that misses the margin; the speed is the last one that keeps it, so it lies
    /// within one speed step below the true one.
    SpeedScan,
}

/// What a highest-speed chart computes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ChartOptions {
    /// The rider and the board (the marked point is the board's own x and y).
    pub base: Params,
    /// Horizontal axis (a board or stance key).
    pub x: SweepAxis,
    /// Vertical axis.
    pub y: SweepAxis,
    /// The speeds considered: from `speed_min` to `speed_max` \[m/s\].
    pub speed_min: f64,
    /// Largest speed considered \[m/s\].
    pub speed_max: f64,
    /// The margin asked for: delay margin ≥ (1 + fraction) τ (0.10 = 10 %).
    pub fraction: f64,
    /// Points of the scan over 1/r that finds the set of r keeping the margin (odd ≥ 11;
    /// the undamped fast path).
    pub r_scan: usize,
    /// Speeds from `speed_min` to `speed_max` (ends included, 2 to 10000) of the direct
    /// scan used for damped trucks ([`ChartMethod::SpeedScan`]).
    pub speed_points: usize,
    /// Use the direct scan on an undamped board too (a check of the fast path; slower).
    pub force_scan: bool,
    /// The gain search.
    pub search: SearchOptions,
    /// Threads.
    pub threads: Option<usize>,
}

impl ChartOptions {
    /// Checked options.
    pub fn new(
        base: Params,
        x: SweepAxis,
        y: SweepAxis,
        speed_min: f64,
        speed_max: f64,
    ) -> Result<Self, DesignError> {
        let o = ChartOptions {
            base,
            x,
            y,
            speed_min,
            speed_max,
            fraction: 0.10,
            r_scan: 161,
            speed_points: 20,
            force_scan: false,
            search: SearchOptions::default(),
            threads: None,
        };
        o.validate()?;
        Ok(o)
    }

    /// Everything checked before any work.
    pub fn validate(&self) -> Result<(), DesignError> {
        self.search.validate()?;
        executor::check_threads(self.threads)?;
        for ax in [&self.x, &self.y] {
            let key = crate::params::canonical_key(&ax.key).unwrap_or(&ax.key);
            if !CHART_KEYS.contains(&key) {
                return Err(bad(
                    "chart axis",
                    crate::fmt::echo(&ax.key),
                    format!(
                        "a board or stance parameter: {} (κ in degrees)",
                        CHART_KEYS.join(", ")
                    ),
                ));
            }
        }
        if crate::params::canonical_key(&self.x.key) == crate::params::canonical_key(&self.y.key) {
            return Err(bad("chart axes", &self.x.key, "the two axes must differ"));
        }
        if !(self.speed_min.is_finite() && self.speed_max.is_finite())
            || self.speed_min < 0.0
            || self.speed_min >= self.speed_max
            || self.speed_max > 1e3
        {
            return Err(bad(
                "speeds",
                format!("{}..{}", num(self.speed_min), num(self.speed_max)),
                "0 ≤ MIN < MAX ≤ 1000 m/s",
            ));
        }
        if !(self.fraction.is_finite() && (0.0..=10.0).contains(&self.fraction)) {
            return Err(bad(
                "margin",
                num(self.fraction),
                "a fraction in [0, 10] (0.1 = 10 % above τ)",
            ));
        }
        if self.r_scan < 11 || self.r_scan > 100_001 || self.r_scan.is_multiple_of(2) {
            return Err(bad(
                "r_scan",
                self.r_scan,
                "an odd whole number from 11 to 100001",
            ));
        }
        let n = self.x.points as u128 * self.y.points as u128;
        if n > 4_000_000 {
            return Err(bad("chart", n, "at most 4000000 points"));
        }
        self.base.validate().map_err(|e| DesignError::Param {
            at: "the base parameters".into(),
            source: e,
        })?;
        if self.base.tau <= 0.0 {
            return Err(bad(
                "tau",
                num(self.base.tau),
                "a design needs the rider's reflex delay τ > 0",
            ));
        }
        if !(2..=10_000).contains(&self.speed_points) {
            return Err(bad(
                "speed_points",
                self.speed_points,
                "a whole number of speeds from 2 to 10000",
            ));
        }
        Ok(())
    }

    /// The method this chart uses: the r-scaling fast path when the base is undamped,
    /// neither axis is c_t and `force_scan` is off; the direct scan over speed otherwise.
    pub fn method(&self) -> ChartMethod {
        let damped_axis = [&self.x, &self.y]
            .iter()
            .any(|ax| crate::params::canonical_key(&ax.key) == Some("c_t"));
        if self.force_scan || damped_axis || self.base.c_t != 0.0 {
            ChartMethod::SpeedScan
        } else {
            ChartMethod::RScaling
        }
    }

    /// The i-th speed of the direct scan.
    fn scan_speed(&self, k: usize) -> f64 {
        let n = self.speed_points;
        if k + 1 == n {
            self.speed_max
        } else {
            self.speed_min + (self.speed_max - self.speed_min) * k as f64 / (n - 1) as f64
        }
    }

    /// The highest speed of the direct scan for board `p`: the last scanned speed before
    /// the first one whose best delay margin ([`best_delay_margin`]) misses the target;
    /// None when the first speed misses it already.
    fn scan_highest_speed(&self, p: &Params) -> Result<Option<f64>, DesignError> {
        let target = (1.0 + self.fraction) * p.tau;
        let mut last = None;
        for k in 0..self.speed_points {
            let mut q = *p;
            q.V = self.scan_speed(k);
            if best_delay_margin(&q, &self.search)? < target {
                break;
            }
            last = Some(q.V);
        }
        Ok(last)
    }

    fn params_at(&self, i: usize, j: usize) -> Result<Params, DesignError> {
        let mut p = self.base;
        let (x, y) = (self.x.value(i), self.y.value(j));
        let at = || format!("{} = {}, {} = {}", self.x.key, num(x), self.y.key, num(y));
        let err = |e| DesignError::Param {
            at: at(),
            source: e,
        };
        p.set(&self.x.key, x).map_err(err)?;
        p.set(&self.y.key, y).map_err(err)?;
        p.validate().map_err(err)?;
        if p.s_t <= 0.0 {
            return Err(bad("s_t", num(p.s_t), format!("s_t > 0 (at {})", at())));
        }
        Ok(p)
    }
}

/// s = 1/r = α_g α_V θ_a/(α_st² + α_V² θ_h) of `p` at speed `v` (0 when a = 0 or v = 0).
pub fn inverse_r(p: &Params, v: f64) -> f64 {
    let g = Groups::new(p);
    let av = v / p.h;
    g.alpha_g * av * g.theta_a / (g.alpha_st * g.alpha_st + av * av * g.theta_h)
}

/// The set of s = 1/r ∈ [−s_max, s_max] at which the best dimensionless delay margin
/// τ̃*(r) is at least `target_tilde`: a union of closed intervals, found by scanning
/// `n` equally spaced s (s = 0 included) and bisecting each change (40 halvings).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginSet {
    /// The intervals [s₀, s₁], increasing.
    pub intervals: Vec<(f64, f64)>,
    /// The scanned s.
    pub s: Vec<f64>,
    /// τ̃*(1/s) at the scanned s.
    pub tau_tilde: Vec<f64>,
    /// The target τ̃.
    pub target_tilde: f64,
}

impl MarginSet {
    /// Whether s lies in the set (closed, with 10⁻⁹ relative slack for the boundaries).
    pub fn contains(&self, s: f64) -> bool {
        let eps = 1e-9 * self.s.last().map_or(1.0, |x| x.abs().max(1e-300));
        self.intervals
            .iter()
            .any(|&(a, b)| s >= a - eps && s <= b + eps)
    }
}

/// Parameters with the board's r set to 1/s through the eccentricity a (every design
/// number depends on the board only through r, see the module doc), at the speed V*
/// (3.4.32) where the needed |a| is smallest; where even that would put the skater
/// beyond a truck (|a| > 0.9 l) the spring is softened, a ∝ √s_t at V*.
fn params_with_inverse_r(base: &Params, s: f64) -> Params {
    let at = |p: &Params| {
        let mut p = *p;
        p.V = crate::linear::critical::v_star(&p);
        let g = Groups::new(&p);
        let av = p.V / p.h;
        // s = α_g α_V θ_a / stiffness  ⇒  θ_a = s · stiffness/(α_g α_V), a = θ_a l/tan κ
        let theta_a = s * g.stiffness() / (g.alpha_g * av);
        p.a = theta_a * p.l / p.tan_kappa();
        p
    };
    let mut p = at(base);
    if p.a.abs() > 0.9 * p.l {
        let mut q = *base;
        q.s_t *= (0.9 * p.l / p.a.abs()).powi(2);
        p = at(&q);
    }
    p
}

/// The best dimensionless margin τ̃* at s = 1/r (see [`MarginSet`]).
pub fn best_margin_tilde(base: &Params, s: f64, o: &SearchOptions) -> Result<f64, DesignError> {
    let p = params_with_inverse_r(base, s);
    p.validate().map_err(|e| DesignError::Param {
        at: format!("1/r = {}", num(s)),
        source: e,
    })?;
    let sc = scales(&p);
    let bx = gain_box(&sc, o.static_margin);
    let best = maximise(
        &|pt, q| margin_at(&p, &sc, pt, q),
        bx.lo,
        bx.hi,
        o.grid,
        o.seeds,
    );
    Ok(best.value * sc.alpha_g)
}

/// [`MarginSet`] for the rider of `base` (τ, h, g) and the margin `(1 + fraction) τ`.
pub fn margin_set(
    base: &Params,
    s_max: f64,
    fraction: f64,
    n: usize,
    o: &SearchOptions,
    threads: Option<usize>,
) -> Result<MarginSet, DesignError> {
    margin_set_with(base, s_max, fraction, n, o, threads, &|_, _| {})
}

/// [`margin_set`] calling `progress(done, n)` after each scanned value of 1/r and after
/// each bisection step (with done = n then), so a caller can show progress or stop.
fn margin_set_with(
    base: &Params,
    s_max: f64,
    fraction: f64,
    n: usize,
    o: &SearchOptions,
    threads: Option<usize>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<MarginSet, DesignError> {
    let b = *base;
    let target = (1.0 + fraction) * b.tau * Groups::new(&b).alpha_g;
    let n = n.max(3) | 1;
    let s: Vec<f64> = (0..n)
        .map(|k| {
            if 2 * k + 1 == n {
                0.0
            } else {
                s_max * (2.0 * k as f64 / (n - 1) as f64 - 1.0)
            }
        })
        .collect();
    let done = AtomicUsize::new(0);
    let tt: Vec<f64> = executor::map_indexed(n, threads, &|k| {
        let t = best_margin_tilde(&b, s[k], o);
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
        t
    })?
    .into_iter()
    .collect::<Result<_, _>>()?;
    let ok = |t: f64| t >= target;
    let edge = |mut lo: f64, mut hi: f64, lo_ok: bool| -> Result<f64, DesignError> {
        for _ in 0..40 {
            progress(n, n);
            let mid = 0.5 * (lo + hi);
            if ok(best_margin_tilde(&b, mid, o)?) == lo_ok {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(if lo_ok { lo } else { hi })
    };
    let mut intervals = Vec::new();
    let mut start = ok(tt[0]).then_some(s[0]);
    for k in 1..n {
        match (ok(tt[k - 1]), ok(tt[k])) {
            (false, true) => start = Some(edge(s[k - 1], s[k], false)?),
            (true, false) => {
                let e = edge(s[k - 1], s[k], true)?;
                intervals.push((start.take().unwrap_or(s[k - 1]), e));
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        intervals.push((a, s[n - 1]));
    }
    Ok(MarginSet {
        intervals,
        s,
        tau_tilde: tt,
        target_tilde: target,
    })
}

/// The highest speed up to which `p` keeps the margin at every speed from `v_min`: the
/// first speed in [v_min, v_max] where s(V) = 1/r(V) leaves `set` (v_max if it never
/// does; None if it is outside at v_min already). s(V) crosses an interval end only where
/// θ_h s_b α_V² − α_g θ_a α_V + s_b α_st² = 0, so membership is constant between those
/// speeds and the midpoint of each piece decides it.
pub fn highest_speed(p: &Params, set: &MarginSet, v_min: f64, v_max: f64) -> Option<f64> {
    let g = Groups::new(p);
    let mut cand = vec![v_min, v_max];
    for &(a, b) in &set.intervals {
        for sb in [a, b] {
            let (qa, qb, qc) = (
                g.theta_h * sb,
                -g.alpha_g * g.theta_a,
                sb * g.alpha_st * g.alpha_st,
            );
            let mut roots = Vec::new();
            if qa.abs() < 1e-300 {
                if qb != 0.0 {
                    roots.push(-qc / qb);
                }
            } else {
                let disc = qb * qb - 4.0 * qa * qc;
                if disc >= 0.0 {
                    let sq = disc.sqrt();
                    roots.push((-qb + sq) / (2.0 * qa));
                    roots.push((-qb - sq) / (2.0 * qa));
                }
            }
            cand.extend(roots.into_iter().map(|av| av * p.h));
        }
    }
    cand.retain(|v| v.is_finite() && *v >= v_min && *v <= v_max);
    cand.sort_by(f64::total_cmp);
    cand.dedup();
    for w in cand.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        if !set.contains(inverse_r(p, mid)) {
            return (w[0] > v_min || set.contains(inverse_r(p, v_min))).then_some(w[0]);
        }
    }
    Some(v_max)
}

/// A highest-speed chart: per (x, y) the highest speed up to which the rider keeps the
/// margin ([`highest_speed`] on the undamped fast path, the direct scan over speed for
/// damped trucks, see [`ChartMethod`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HighestSpeedChart {
    /// The options.
    pub options: ChartOptions,
    /// Row-major (index j · nx + i): the highest speed \[m/s\], NaN where no speed in the
    /// range keeps the margin.
    pub speed: Vec<f64>,
    /// How it was computed.
    pub method: ChartMethod,
    /// The set of 1/r keeping the margin (the r-scaling fast path only).
    pub set: Option<MarginSet>,
    /// The board's own point (x, y) and its highest speed (NaN: none).
    pub current: (f64, f64, f64),
    /// The delay margin asked for \[s\].
    pub target_margin: f64,
}

/// The chart of [`ChartOptions`].
pub fn highest_speed_chart(o: &ChartOptions) -> Result<HighestSpeedChart, DesignError> {
    highest_speed_chart_with(o, &|_, _| {})
}

/// [`highest_speed_chart`] calling `progress(done, total)` as the work goes: boards
/// scanned of all boards (the speed scan) or values of 1/r of [`ChartOptions::r_scan`]
/// (the r-scaling path, also after each bisection step). The callback may unwind to stop
/// the chart (the Python package's Ctrl-C does); the chart is the same whatever it does
/// otherwise.
pub fn highest_speed_chart_with(
    o: &ChartOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<HighestSpeedChart, DesignError> {
    o.validate()?;
    let (nx, ny) = (o.x.points, o.y.points);
    let pts: Vec<Params> = (0..nx * ny)
        .map(|k| o.params_at(k % nx, k / nx))
        .collect::<Result<_, _>>()?;
    let cx = o.base.get(&o.x.key).unwrap_or(f64::NAN);
    let cy = o.base.get(&o.y.key).unwrap_or(f64::NAN);
    if o.method() == ChartMethod::SpeedScan {
        // each board scans upwards and stops at its first miss; the boards in parallel,
        // the current board last (map_indexed keeps the order)
        let all: Vec<Params> = pts.iter().copied().chain([o.base]).collect();
        let done = AtomicUsize::new(0);
        let out = executor::map_indexed(all.len(), o.threads, &|k| {
            let v = o.scan_highest_speed(&all[k]);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, all.len());
            v
        })?
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
        let mut speed: Vec<f64> = out.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
        let cur = speed.pop().unwrap_or(f64::NAN);
        return Ok(HighestSpeedChart {
            options: o.clone(),
            method: ChartMethod::SpeedScan,
            speed,
            set: None,
            current: (cx, cy, cur),
            target_margin: (1.0 + o.fraction) * o.base.tau,
        });
    }
    // the largest |1/r| over the chart and the speed range: at an end of the range or at
    // V* (3.4.32), where r is smallest
    let mut s_max: f64 = 0.0;
    for p in pts.iter().chain(std::iter::once(&o.base)) {
        let vs = crate::linear::critical::v_star(p);
        for v in [o.speed_min, o.speed_max, vs] {
            if v >= o.speed_min && v <= o.speed_max {
                s_max = s_max.max(inverse_r(p, v).abs());
            }
        }
    }
    let s_max = if s_max > 0.0 { 1.001 * s_max } else { 1.0 };
    let mut base = o.base;
    base.V = o.speed_max;
    let set = margin_set_with(
        &base, s_max, o.fraction, o.r_scan, &o.search, o.threads, progress,
    )?;
    let speed: Vec<f64> = pts
        .iter()
        .map(|p| highest_speed(p, &set, o.speed_min, o.speed_max).unwrap_or(f64::NAN))
        .collect();
    let cur = highest_speed(&o.base, &set, o.speed_min, o.speed_max).unwrap_or(f64::NAN);
    Ok(HighestSpeedChart {
        options: o.clone(),
        method: ChartMethod::RScaling,
        speed,
        set: Some(set),
        current: (cx, cy, cur),
        target_margin: (1.0 + o.fraction) * o.base.tau,
    })
}
