//! The gains that maximise the delay margin at one parameter point (see the module
//! documentation): the lattice and compass search, the search box and its settings.
#![allow(non_snake_case)]

use super::*;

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
pub(super) struct Scales {
    /// r of (3.4.14); ±∞ when α_V θ_a = 0.
    pub(super) r: f64,
    /// P per unit p̃: s_t α_g²/(α_st² + α_V²θ_h) [N m] (= P_c at p̃ = 1).
    pub(super) p_unit: f64,
    /// D per unit q: s_t α_g/(α_st² + α_V²θ_h) [N m s].
    pub(super) d_unit: f64,
    /// α_g [1/s].
    pub(super) alpha_g: f64,
    /// The undamped board (c_t = 0): the equation is neutral and needs |d̃| < 1.
    pub(super) neutral: bool,
}

pub(super) fn scales(p: &Params) -> Scales {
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
pub(super) struct Box2 {
    pub(super) lo: (f64, f64),
    pub(super) hi: (f64, f64),
}

/// |d̃| = |q/r| < 1 with a little room: the neutral operator must be stable (undamped
/// board); on damped trucks (c_t > 0) the equation is retarded and q is not bounded so.
pub(super) fn q_limit(sc: &Scales) -> f64 {
    if sc.neutral {
        sc.r.abs() * (1.0 - 1e-9)
    } else {
        f64::INFINITY
    }
}

pub(super) fn gain_box(sc: &Scales, static_margin: f64) -> Box2 {
    let ql = q_limit(sc);
    Box2 {
        lo: (1.0 + static_margin, (-6.0f64).max(-ql)),
        hi: (1.0 + static_margin + 4.0, 6.0f64.min(ql)),
    }
}

/// The delay margin \[s\] at the dimensionless gains (p̃, q): [`crate::linear::delay_margin`]
/// of `base` with P = p̃ P-unit and D = q D-unit; with a distributed delay the smallest mean
/// delay at which a root reaches the axis with the kernel's shape kept
/// ([`crate::linear::distributed::delay_margin`]); with separate reflex delays the margin
/// along the ray of the rider's τ_P/τ_D ([`crate::linear::two_delays::ray_margin`], a τ_D);
/// 0 where it is absent (the PD skater not stable, |d̃| ≥ 1).
pub(super) fn margin_at(base: &Params, sc: &Scales, pt: f64, q: f64) -> f64 {
    let mut p = *base;
    p.P = pt * sc.p_unit;
    p.D = q * sc.d_unit;
    if base.distributed_delay() {
        return crate::linear::distributed::delay_margin(&p).unwrap_or(0.0);
    }
    match base.separate_delays() {
        Some(_) => crate::linear::two_delays::ray_margin(&p).unwrap_or(0.0),
        None => crate::linear::delay_margin(&p).unwrap_or(0.0),
    }
}

/// The rider's delay a margin is compared with \[s\]: τ (with a distributed delay its
/// mean; a kernel takes no separate delays), or with separate reflex delays τ_D (the
/// margin is then a τ_D along the ray τ_P/τ_D fixed, [`margin_at`]).
pub(super) fn rider_delay(p: &Params) -> f64 {
    match p.separate_delays() {
        Some((_, td)) => td,
        None => p.tau,
    }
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
    /// The largest delay margin \[s\] (0: no gains stabilise even without delay); with
    /// separate reflex delays the largest τ_D at which a root first reaches the axis along
    /// the ray τ_P/τ_D of the rider ([`crate::linear::two_delays::ray_margin`]); with a
    /// distributed delay the largest mean delay, the kernel's shape kept
    /// ([`crate::linear::distributed::delay_margin`]).
    pub delay_margin: f64,
    /// delay_margin/τ (τ_D with separate delays; the mean τ with a kernel).
    pub margin_ratio: f64,
    /// Area of the gains stable at every delay up to the rider's τ (with separate delays:
    /// at every point of the ray from 0 to the rider's (τ_P, τ_D); with a kernel: at every
    /// mean delay up to the rider's, the kernel's shape kept) [N m · N m s].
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
    /// (r ≥ 0.75 or r ≤ −1.2, see [`crate::linear::critical::tau_tilde_max`]); NaN elsewhere,
    /// with separate reflex delays and with a distributed delay (a closed form of the one
    /// fixed delay).
    #[serde(serialize_with = "ser_finite")]
    pub tau_max: f64,
    /// Evaluations of the delay margin.
    pub evaluations: usize,
}

pub(super) fn ser_finite<S: serde::Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// The search settings and the point checked (a controlled board needs s_t > 0), and the
/// point's scales: what [`best_delay_margin`] and [`design_at`] start from.
pub(super) fn checked_scales(p: &Params, o: &SearchOptions) -> Result<Scales, DesignError> {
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
    let rider = rider_delay(p);
    let (area, open, area_evals) = region_area(&f, rider, sc, best, o.area_grid);
    let r_cf = if sc.r.is_finite() {
        sc.r
    } else {
        f64::INFINITY
    };
    // (3.4.28) is a closed form of the one fixed delay of (3.4.8)
    let one_delay = p.separate_delays().is_none() && !p.distributed_delay();
    let tau_max = if sc.neutral && one_delay && (r_cf >= 0.75 || r_cf <= -1.2) {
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
        margin_ratio: if rider > 0.0 {
            best.value / rider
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
