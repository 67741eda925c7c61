//! The PD skater with separate reflex delays (issue 27): m_c = p φ(t − τ_P) + d σ(t − τ_D).
//!
//! # The characteristic function
//! The linearised delayed skater (3.4.5)–(3.4.8) is the board and rider (the plant) fed
//! by the controller's transfer function C(λ) = m̂_c/φ̂:
//! D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ) C(λ). With one delay,
//! C = (p + dλ) e^{−λτ}, and the coefficients of (3.4.8) ([`super::delayed_coefficients`])
//! split by the gain they carry: c = α_V θ_a d and the s d part of b = s d + α_V θ_a p
//! come with d (the signal σ = φ̇, i.e. λ φ̂), k = s p and the α_V θ_a p part of b with p
//! (s = α_st² + α_V² θ_h, [`crate::Groups::stiffness`]). Delaying each gain's signal by
//! its own lag, C = p e^{−λτ_P} + d λ e^{−λτ_D}, gives
//!
//! D(λ) = λ² − α_g² + (k + α_V θ_a p λ) e^{−λτ_P} + (s d λ + c λ²) e^{−λτ_D},
//!
//! neutral at τ_D only (the λ² e^{−λτ_D} term, the difference operator 1 + c e^{−λτ_D},
//! so the neutral chain is that of (3.4.8) with τ_D), and equal to (3.4.8) at
//! τ_P = τ_D = τ. [`wobble_spectrum::SkaterPlant::pd_two_delays`] builds exactly these terms.

use super::{
    critical::Absent, delayed_report, essentially_unstable, finite_roots, Characteristic,
    CriticalValue, Stability, StabilityError,
};
use crate::error::ParamError;
use crate::groups::Groups;
use crate::params::Params;
use serde::Serialize;
use wobble_spectrum::{
    Along, CrossingPoint, MultiQuasiPolynomial, Pseudospectral, PseudospectralOptions, SkaterPlant,
    TwoDelayCrossing,
};

/// The plant of the linearised skater and the dimensionless gains (p, d) = (P, D)/s_t
/// (3.3.3): g = α_g², s = α_st² + α_V² θ_h, a = α_V θ_a, the same products as
/// [`super::delayed_coefficients`] (so that τ_P = τ_D reproduces (3.4.8)'s coefficients
/// to the last bit: k = s p, b = s d + a p, c = a d). `None` when s_t = 0.
pub fn skater_plant(p: &Params) -> Option<(SkaterPlant, f64, f64)> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    let plant = SkaterPlant {
        g: g.alpha_g * g.alpha_g,
        s: g.stiffness(),
        a: g.alpha_V * g.theta_a,
    };
    Some((plant, pp, d))
}

/// The refusal of damped trucks with separate delays: the two-delay function above is
/// derived for the undamped board (c_t = 0) only.
fn undamped(p: &Params) -> Result<(), StabilityError> {
    if p.c_t == 0.0 {
        return Ok(());
    }
    Err(StabilityError::Param(ParamError::OutOfRange {
        field: "c_t".into(),
        value: p.c_t,
        allowed: "separate reflex delays (tau_P, tau_D ≠ tau) are derived for the undamped \
                  board only: c_t must be 0 with them"
            .into(),
    }))
}

/// The characteristic function of the PD skater with separate delays at `p`
/// (module docs): τ_P = [`Params::tau_p`], τ_D = [`Params::tau_d`]. Undamped board only.
pub fn two_delay_quasi_polynomial(p: &Params) -> Result<MultiQuasiPolynomial, StabilityError> {
    undamped(p)?;
    let (plant, pp, d) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    Ok(plant.pd_two_delays(pp, d, p.tau_p(), p.tau_d())?)
}

/// The linear stability of the PD skater with separate delays (validated `p`, τ_P or
/// τ_D ≠ τ): the same report as for one delay. The roots: the collocated generator
/// ([`Pseudospectral::spectrum_multi`], Newton-refined on D) with the certified rightmost
/// root ([`MultiQuasiPolynomial::rightmost_root`]) leading; the unstable count
/// independent of both ([`MultiQuasiPolynomial::count_unstable`], the argument principle);
/// the verdict from the count and the roots' type, as for (3.4.8). The closed forms of
/// §3.4 (and the delay margin) solve the one-delay (3.4.8) and are absent here, with the
/// reason; the static ones (D(0) = k − g) do not depend on the delays and stay.
pub(crate) fn stability(
    p: &Params,
    critical: Vec<CriticalValue>,
) -> Result<Stability, StabilityError> {
    let d = two_delay_quasi_polynomial(p)?;
    let (plant, pp, dd) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    let characteristic = Characteristic::TwoDelays {
        g: plant.g,
        s: plant.s,
        a: plant.a,
        p: pp,
        d: dd,
        tau_p: p.tau_p(),
        tau_d: p.tau_d(),
    };
    let critical = critical.into_iter().map(one_delay_only).collect();
    let chain = d.chain();
    let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
    let spectrum = ps.spectrum_multi(&d);
    let roots = finite_roots(&spectrum);
    if !chain.difference_operator_stable {
        return Ok(essentially_unstable(roots, characteristic, chain, critical));
    }
    spectrum?;
    let best = d.rightmost_root(None).ok().and_then(|b| b.root);
    let count = d.count_unstable()?;
    // D(0) = s p − g < 0 forces a real positive root
    let real_root_forced = plant.s * pp - plant.g < 0.0;
    Ok(delayed_report(
        roots,
        best.map(|r| r.value),
        count,
        real_root_forced,
        characteristic,
        chain,
        critical,
    ))
}

/// The critical values that hold with separate delays: the static ones (from D(0), which
/// no delay enters: s_t_c, V_c, P_c, p_sn, P_sn) and the group r; every other is a closed
/// form (or the D-subdivision) of the one-delay (3.4.8) and is absent, with the reason.
fn one_delay_only(mut c: CriticalValue) -> CriticalValue {
    const STATIC: [&str; 6] = ["s_t_c", "V_c", "P_c", "p_sn", "P_sn", "r"];
    if !STATIC.contains(&c.key) {
        c.value = Err(Absent(
            "a closed form of the one-delay equation (3.4.8); the reflex delays tau_P, tau_D are separate here".into(),
        ));
        c.distance = None;
    }
    c
}

/// The stability crossing curves of the delay plane (τ_P, τ_D) at `p`'s gains and plant, in
/// closed form (Gu–Niculescu–Chen, [`wobble_spectrum::TwoDelayCrossing`]): the polynomials
/// of the module's D(λ), a_0 = λ² − g with a_1 = k + α_V θ_a p λ at τ_P and
/// a_2 = s d λ + c λ² at τ_D ([`SkaterPlant::pd_crossing`]). The delays of `p` do not enter.
///
/// ## Errors
/// Damped trucks (c_t > 0) and s_t = 0 as [`two_delay_quasi_polynomial`]; P = 0 or D = 0
/// (one delay is left, there is no plane) naming the gain.
pub fn crossing(p: &Params) -> Result<TwoDelayCrossing, StabilityError> {
    undamped(p)?;
    let (plant, pp, d) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    for (field, value) in [("P", p.P), ("D", p.D)] {
        if value == 0.0 {
            return Err(StabilityError::Param(ParamError::OutOfRange {
                field: field.into(),
                value,
                allowed: "≠ 0 for the delay plane: with a gain 0 only one reflex delay enters"
                    .into(),
            }));
        }
    }
    Ok(plant.pd_crossing(pp, d)?)
}

/// One point of a crossing curve of the delay plane: at (τ_P, τ_D) the characteristic
/// function has the root λ = iω, moving as the delays grow at the rates given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanePoint {
    /// The crossing frequency ω \[rad/s\].
    pub omega: f64,
    /// τ_P \[s\].
    #[serde(rename = "tau_P")]
    pub tau_p: f64,
    /// τ_D \[s\].
    #[serde(rename = "tau_D")]
    pub tau_d: f64,
    /// Re dλ/dτ_P at the root iω \[1/s²\]: > 0, the pair moves right as τ_P grows (two more
    /// unstable roots across the curve towards larger τ_P).
    pub re_dlambda_dtau_p: f64,
    /// Re dλ/dτ_D \[1/s²\], likewise for τ_D.
    pub re_dlambda_dtau_d: f64,
}

/// A crossing curve of the delay plane: one (branch, 2π shifts) family of
/// [`wobble_spectrum::TwoDelayCrossing::curves`], points in the order of ω.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaneCurve {
    /// ±1: the sign in front of θ_1 in τ_P ([`wobble_spectrum::TwoDelayCrossing`]).
    pub branch: i8,
    /// The 2π shifts (u, v) of τ_P and τ_D.
    pub shift: (i64, i64),
    /// The points.
    pub points: Vec<PlanePoint>,
}

/// The most curve families (branch and 2π shifts) [`plane_curves`] draws through a box.
pub const MAX_PLANE_CURVES: usize = 2000;

/// Frequencies per interval of the crossing set with which [`plane_curves`] starts, before
/// refining where consecutive points lie far apart in the box.
pub const PLANE_SAMPLES: usize = 2000;

/// The stability crossing curves of the delay plane through the box
/// [0, τ_P,max] × [0, τ_D,max] ([`crossing`]), each point with its crossing direction
/// ([`wobble_spectrum::TwoDelayCrossing::direction`]).
///
/// # Method
/// Each interval of the crossing set Ω is sampled at [`PLANE_SAMPLES`] Chebyshev points
/// (dense at Ω's ends, where the curves of the two branches meet); where two consecutive
/// points of a curve lie more than 1/500 of the box apart, the midpoint frequency is
/// inserted (at most 12 halvings), so the polyline follows the closed form closely. With an
/// unstable difference operator (|α_V θ_a d| ≥ 1) every point of the plane with τ_D > 0 is
/// essentially unstable and no curve bounds anything: none is returned.
///
/// ## Errors
/// Those of [`crossing`]; box sides not finite or < 0 naming them.
pub fn plane_curves(
    p: &Params,
    tau_p_max: f64,
    tau_d_max: f64,
) -> Result<Vec<PlaneCurve>, StabilityError> {
    let x = crossing(p)?;
    let (plant, _, d) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    if (plant.a * d).abs() >= 1.0 {
        return Ok(Vec::new());
    }
    let mut omegas = Vec::new();
    for (lo, hi) in x.crossing_set()? {
        if !hi.is_finite() || hi <= lo {
            continue;
        }
        let n = PLANE_SAMPLES;
        omegas.extend((1..n).map(|k| {
            let c = 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos());
            lo + (hi - lo) * c
        }));
    }
    omegas.dedup();
    // the (branch, u, v) families through the box: ≈ 2 (τ_P,max ω/2π + 1)(τ_D,max ω/2π + 1)
    // at the highest ω; a box over very many periods is refused, not drawn for minutes
    let w_hi = omegas.last().copied().unwrap_or(0.0);
    let per = |t: f64| t * w_hi / (2.0 * std::f64::consts::PI) + 1.0;
    let families = 2.0 * per(tau_p_max) * per(tau_d_max);
    if families.is_nan() || families > MAX_PLANE_CURVES as f64 {
        return Err(StabilityError::Spectrum(
            wobble_spectrum::SpectrumError::InvalidInput {
                field: "crossing curves in the box".into(),
                value: families,
                allowed: format!(
                    "at most {MAX_PLANE_CURVES} (the crossing frequencies reach {} rad/s: a \
                 smaller delay range)",
                    crate::fmt::num(w_hi)
                ),
            },
        ));
    }
    let curves = x.curves(&omegas, tau_p_max, tau_d_max)?;
    let (sx, sy) = (tau_p_max.max(1e-12), tau_d_max.max(1e-12));
    let far = |a: &CrossingPoint, b: &CrossingPoint| {
        ((a.tau1 - b.tau1) / sx).hypot((a.tau2 - b.tau2) / sy) > 1.0 / 500.0
    };
    let plane = |pt: CrossingPoint| {
        let (dp, dd) = x.direction(&pt);
        PlanePoint {
            omega: pt.omega,
            tau_p: pt.tau1,
            tau_d: pt.tau2,
            re_dlambda_dtau_p: dp,
            re_dlambda_dtau_d: dd,
        }
    };
    Ok(curves
        .into_iter()
        .map(|c| {
            let mut pts: Vec<CrossingPoint> = Vec::with_capacity(c.points.len());
            for (k, &pt) in c.points.iter().enumerate() {
                if k > 0 {
                    refine(&x, &c, pts[pts.len() - 1], pt, 12, &far, &mut pts);
                }
                pts.push(pt);
            }
            PlaneCurve {
                branch: c.branch,
                shift: c.shift,
                points: pts.into_iter().map(plane).collect(),
            }
        })
        .collect())
}

/// The points strictly between `a` and `b` of curve `c`, by halving ω while they lie far
/// apart (`depth` halvings at most), pushed in the order of ω.
fn refine(
    x: &TwoDelayCrossing,
    c: &wobble_spectrum::CrossingCurve,
    a: CrossingPoint,
    b: CrossingPoint,
    depth: u32,
    far: &dyn Fn(&CrossingPoint, &CrossingPoint) -> bool,
    out: &mut Vec<CrossingPoint>,
) {
    if depth == 0 || !far(&a, &b) {
        return;
    }
    let Some(m) = x.point(c.branch, c.shift, 0.5 * (a.omega + b.omega)) else {
        return;
    };
    refine(x, c, a, m, depth - 1, far, out);
    out.push(m);
    refine(x, c, m, b, depth - 1, far, out);
}

/// Where along the crossing curves a figure draws their direction ticks: a tick every
/// `spacing` of the box along each curve (its arclength measured in the box's proportions,
/// sides τ_P ∈ `tau_p` and τ_D ∈ `tau_d`), of length `len` of the box, from a point of the
/// curve inside the box towards the side where its crossing pair has Re λ > 0 — the direction
/// of the gradient (Re dλ/dτ_P, Re dλ/dτ_D) of its real part, drawn in the box's proportions:
/// crossing the curve that way adds two unstable roots. Each tick is (start, end) in
/// (τ_P, τ_D) \[s\]. The numbers behind the CLI's and the explorer's delay-plane ticks
/// (`wobble_report::charts::delay_plane_overlay`, `wobble explore`'s `crossing_tick`).
pub fn direction_ticks(
    curves: &[PlaneCurve],
    tau_p: (f64, f64),
    tau_d: (f64, f64),
    spacing: f64,
    len: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let (sx, sy) = (
        (tau_p.1 - tau_p.0).abs().max(1e-300),
        (tau_d.1 - tau_d.0).abs().max(1e-300),
    );
    let inside = |x: f64, y: f64| x >= tau_p.0 && x <= tau_p.1 && y >= tau_d.0 && y <= tau_d.1;
    let mut ticks = Vec::new();
    for c in curves {
        let mut since = f64::INFINITY;
        let mut prev: Option<(f64, f64)> = None;
        for pt in &c.points {
            let (x, y) = (pt.tau_p, pt.tau_d);
            if let Some((px, py)) = prev {
                since += ((x - px) / sx).hypot((y - py) / sy);
            }
            prev = Some((x, y));
            let (ux, uy) = (pt.re_dlambda_dtau_p * sx, pt.re_dlambda_dtau_d * sy);
            let n = ux.hypot(uy);
            if since >= spacing && n.is_finite() && n > 0.0 && inside(x, y) {
                ticks.push(((x, y), (x + len * sx * ux / n, y + len * sy * uy / n)));
                since = 0.0;
            }
        }
    }
    ticks
}

/// The delay margin along one reflex delay: the smallest increase of that delay, the other
/// held, at which a characteristic root reaches the imaginary axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelayMargin {
    /// The delay that grows (`tau_P` or `tau_D`).
    pub delay: &'static str,
    /// The delay held (`tau_D` or `tau_P`).
    pub held: &'static str,
    /// The held delay's value \[s\].
    pub held_value: f64,
    /// The smallest increase Δ \[s\], or why there is none.
    #[serde(serialize_with = "ser_margin")]
    pub margin: Result<f64, Absent>,
    /// The crossing at the growing delay's present value + Δ.
    pub crossing: Option<MarginCrossing>,
}

/// The crossing that ends a [`DelayMargin`], verified by the root count on either side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MarginCrossing {
    /// The growing delay at the crossing \[s\].
    pub tau: f64,
    /// The crossing frequency ω \[rad/s\] (the root iω).
    pub omega: f64,
    /// Re dλ/dτ of the root iω along the growing delay \[1/s²\]: > 0 destabilising (two
    /// more roots with Re λ > 0 beyond), < 0 stabilising.
    pub re_dlambda: f64,
    /// The step ε \[s\] at which the counts are taken, either side of the crossing.
    pub step: f64,
    /// Roots with Re λ > 0 at τ − ε (argument principle; `None`: a root on the axis).
    pub count_before: Option<usize>,
    /// Roots with Re λ > 0 at τ + ε.
    pub count_after: Option<usize>,
}

fn ser_margin<S: serde::Serializer>(v: &Result<f64, Absent>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Ok(x) => s.serialize_f64(*x),
        Err(a) => s.serialize_str(&format!("absent: {a}")),
    }
}

/// The delay margins of the PD skater along τ_P (τ_D held) and along τ_D (τ_P held) at
/// `p` (validated), from the crossing curves ([`crossing`],
/// [`wobble_spectrum::TwoDelayCrossing::first_crossing`]: the first point of a curve on the
/// line beyond the present delay), each verified by the independent count
/// ([`MultiQuasiPolynomial::count_unstable`], the argument principle) just before and after
/// the crossing, at ε = min(10⁻⁴ s, half the margin, half the gap to the next crossing).
/// With one delay (τ_P = τ_D = τ) the same: one of the two signals delayed further.
///
/// Each margin is absent, with the reason, on damped trucks (the two-delay function is
/// derived for c_t = 0), when the gain of that delay is 0 (it does not enter), with an
/// unstable difference operator (|α_V θ_a d| ≥ 1: essentially unstable for every delay),
/// or when no curve meets the line (no root ever crosses along it).
pub fn delay_margins(p: &Params) -> Vec<DelayMargin> {
    [Along::Tau1, Along::Tau2]
        .into_iter()
        .map(|along| delay_margin_along(p, along))
        .collect()
}

fn delay_margin_along(p: &Params, along: Along) -> DelayMargin {
    let (delay, held, now, held_value) = match along {
        Along::Tau1 => ("tau_P", "tau_D", p.tau_p(), p.tau_d()),
        Along::Tau2 => ("tau_D", "tau_P", p.tau_d(), p.tau_p()),
    };
    let mut out = DelayMargin {
        delay,
        held,
        held_value,
        margin: Err(Absent(String::new())),
        crossing: None,
    };
    match margin_crossing(p, along, now, held_value) {
        Ok(c) => {
            out.margin = Ok(c.tau - now);
            out.crossing = Some(c);
        }
        Err(why) => out.margin = Err(why),
    }
    out
}

fn margin_crossing(
    p: &Params,
    along: Along,
    now: f64,
    held: f64,
) -> Result<MarginCrossing, Absent> {
    let (own, other) = match along {
        Along::Tau1 => (("P", p.P), ("D", p.D)),
        Along::Tau2 => (("D", p.D), ("P", p.P)),
    };
    if own.1 == 0.0 {
        return Err(Absent(format!(
            "{} = 0: the delay of that gain does not enter",
            own.0
        )));
    }
    if other.1 == 0.0 {
        return Err(Absent(format!(
            "{} = 0: one delayed term is left, no delay plane (the one-delay delay_margin applies)",
            other.0
        )));
    }
    let x = crossing(p).map_err(|e| Absent(e.to_string()))?;
    let (plant, _, d) = skater_plant(p).ok_or_else(|| Absent("needs s_t > 0".into()))?;
    if (plant.a * d).abs() >= 1.0 {
        return Err(Absent(format!(
            "|d̃| = |α_V θ_a d| = {} ≥ 1: the difference operator is unstable, essentially \
             unstable for every τ_D > 0",
            crate::fmt::num((plant.a * d).abs())
        )));
    }
    let first = x
        .first_crossing(along, held, now)
        .map_err(|e| Absent(e.to_string()))?
        .ok_or_else(|| {
            Absent(
                "no crossing curve meets this line: no root crosses the imaginary axis as this \
                 delay grows"
                    .into(),
            )
        })?;
    let tau = match along {
        Along::Tau1 => first.tau1,
        Along::Tau2 => first.tau2,
    };
    let (dp, dd) = x.direction(&first);
    let re_dlambda = match along {
        Along::Tau1 => dp,
        Along::Tau2 => dd,
    };
    // ε: inside the margin, and short of the next crossing on the line
    let mut step = (1e-4f64).min(0.5 * (tau - now));
    if let Ok(next) = x.crossings_on_line(along, held, tau, tau + 2e-4) {
        if let Some(n) = next
            .iter()
            .map(|c| match along {
                Along::Tau1 => c.tau1,
                Along::Tau2 => c.tau2,
            })
            .find(|t| *t > tau)
        {
            step = step.min(0.5 * (n - tau));
        }
    }
    let count_at = |t: f64| -> Option<usize> {
        let mut q = *p;
        let key = match along {
            Along::Tau1 => "tau_P",
            Along::Tau2 => "tau_D",
        };
        q.set(key, t).ok()?;
        // both delays explicit, so that a step onto τ_P = τ_D stays on the two-delay path
        q.set(if key == "tau_P" { "tau_D" } else { "tau_P" }, held)
            .ok()?;
        two_delay_quasi_polynomial(&q)
            .ok()?
            .count_unstable()
            .ok()?
            .unstable()
    };
    Ok(MarginCrossing {
        tau,
        omega: first.omega,
        re_dlambda,
        step,
        count_before: count_at(tau - step),
        count_after: count_at(tau + step),
    })
}

/// The largest τ_D (s) [`ray_margin`] looks along its ray (a reflex delay of 100 s is no
/// rider's: [`crate::controller::MAX_TERM_DELAY`]).
pub const RAY_MARGIN_MAX: f64 = crate::controller::MAX_TERM_DELAY;

/// The delay margin of the PD skater with separate delays *along the ray* of `p`'s ratio
/// ρ = τ_P/τ_D: the smallest τ_D (with τ_P = ρ τ_D) at which a characteristic root reaches
/// the imaginary axis as both delays grow together from 0, starting from the undelayed PD
/// skater — what `wobble design` maximises with separate delays (docs/controllers.md,
/// "Design with separate delays"). At ρ = 1 it is the one-delay margin
/// [`super::delay_margin`] of (3.4.8). Absent, with the reason, as that one (the PD skater
/// not stable without delay, |d̃| ≥ 1, no root crossing up to [`RAY_MARGIN_MAX`]), on damped
/// trucks and when P or D is 0 (no delay plane).
///
/// # Method
/// On the ray a root iω (ω > 0) lies on a crossing curve of the delay plane in closed form
/// ([`crossing`], Gu–Niculescu–Chen): τ_P = (ψ_1(ω) + 2πu)/ω, τ_D = (ψ_2(ω) + 2πv)/ω for a
/// branch and integers u, v, so τ_P = ρ τ_D reads G_v(ω) = (ρ(ψ_2 + 2πv) − ψ_1)/2π = u. For
/// each v from the least with τ_D > 0 upward, each interval of the crossing set is sampled
/// at [`wobble_spectrum::LINE_SAMPLES`] Chebyshev points (the phases continuous in ω on
/// it), every integer that G_v passes between two samples is bisected to the last bit of
/// ω, and τ_D = (ψ_2 + 2πv)/ω there; v stops growing once (min ψ_2 + 2πv)/ω_max exceeds the
/// smallest τ_D found (no larger v can give a smaller one). λ = 0 does not move with the
/// delays (D(0) = k − g ≠ 0 when the PD skater is stable). A ray that only touches a curve
/// between two samples can be missed; such a tangency does not change the count.
/// `tests/all/design_separate.rs` checks it against [`super::delay_margin`] at ρ = 1 and
/// against the two-delay root count either side of the crossing.
pub fn ray_margin(p: &Params) -> super::Critical {
    if p.c_t > 0.0 {
        return Err(Absent(
            "separate reflex delays are derived for the undamped board only (c_t = 0)".into(),
        ));
    }
    let g = Groups::new(p);
    let Some(dt) = g.d_tilde else {
        return Err(Absent("the delayed skater needs s_t > 0".into()));
    };
    if dt.abs() >= 1.0 {
        return Err(Absent(format!(
            "|d̃| = {} ≥ 1: the neutral difference operator is unstable for every τ_D > 0",
            crate::fmt::num(dt.abs())
        )));
    }
    super::pd_stable_without_delay(p)?;
    let (tp, td) = (p.tau_p(), p.tau_d());
    if !(tp > 0.0 && td > 0.0) {
        return Err(Absent("the ray needs τ_P > 0 and τ_D > 0".into()));
    }
    let rho = tp / td;
    let x = crossing(p).map_err(|e| Absent(e.to_string()))?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut best = f64::INFINITY;
    for (lo, hi) in x.crossing_set().map_err(|e| Absent(e.to_string()))? {
        if !hi.is_finite() || hi <= lo {
            continue;
        }
        let n = wobble_spectrum::LINE_SAMPLES;
        let ws: Vec<f64> = (1..n)
            .map(|k| {
                let c = 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos());
                lo + (hi - lo) * c
            })
            .collect();
        let phs: Vec<Option<[(f64, f64); 2]>> = ws.iter().map(|&w| x.phases(w)).collect();
        for b in 0..2 {
            let psi2 = |k: usize| phs[k].map(|ph| ph[b].1);
            let min_psi2 = (0..ws.len()).filter_map(psi2).fold(f64::INFINITY, f64::min);
            if !min_psi2.is_finite() {
                continue;
            }
            // the least v with τ_D > 0 somewhere on the interval
            let mut v = (-min_psi2 / two_pi).floor() as i64;
            loop {
                let floor_td = (min_psi2 + two_pi * v as f64) / hi;
                if floor_td > best.min(RAY_MARGIN_MAX) {
                    break;
                }
                let gv = |ph: [(f64, f64); 2]| {
                    let (p1, p2) = ph[b];
                    (rho * (p2 + two_pi * v as f64) - p1) / two_pi
                };
                for k in 1..ws.len() {
                    let (Some(pa), Some(pb)) = (phs[k - 1], phs[k]) else {
                        continue;
                    };
                    let (ga, gb) = (gv(pa), gv(pb));
                    let (g_lo, g_hi) = (ga.min(gb), ga.max(gb));
                    let mut u = g_lo.ceil();
                    while u <= g_hi {
                        // bisect G_v(ω) = u on [ω_{k−1}, ω_k]
                        let (mut a, mut c) = (ws[k - 1], ws[k]);
                        let up = gb > ga;
                        for _ in 0..60 {
                            let m = 0.5 * (a + c);
                            if m <= a || m >= c {
                                break;
                            }
                            let Some(pm) = x.phases(m) else { break };
                            if (gv(pm) < u) == up {
                                a = m;
                            } else {
                                c = m;
                            }
                        }
                        let w = 0.5 * (a + c);
                        if let Some(pm) = x.phases(w) {
                            let t2 = (pm[b].1 + two_pi * v as f64) / w;
                            if t2 > 0.0 && t2 < best {
                                best = t2;
                            }
                        }
                        u += 1.0;
                    }
                }
                v += 1;
            }
        }
    }
    if best.is_finite() && best <= RAY_MARGIN_MAX {
        Ok(best)
    } else {
        Err(Absent(format!(
            "no root crosses the imaginary axis along the ray τ_P/τ_D = {} up to τ_D = {} s",
            crate::fmt::num(rho),
            crate::fmt::num(RAY_MARGIN_MAX)
        )))
    }
}
