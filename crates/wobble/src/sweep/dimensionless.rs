//! The dimensionless delayed skater (groups (3.4.14)): its characteristic function, the
//! closed-form stability test and the conversions between dimensional and dimensionless gains.

use super::*;

/// The dimensionless characteristic function of the delayed skater, (3.4.8) with
/// λ = α_g λ̃ and divided by α_g²:
/// D̃(λ̃) = (1 + d̃ e^{−λ̃τ̃})λ̃² + (r d̃ + p̃/r) e^{−λ̃τ̃} λ̃ + p̃ e^{−λ̃τ̃} − 1,
/// in the groups (3.4.14). Its Hopf curves are (3.4.24), its saddle-node line p̃ = 1.
pub fn dimensionless_coefficients(p_tilde: f64, d_tilde: f64, r: f64) -> (f64, f64, f64, f64) {
    (d_tilde, r * d_tilde + p_tilde / r, p_tilde, 1.0)
}

/// The dimensionless cell at (p̃, d̃) for given r ≠ 0 and τ̃ > 0 (abscissa in units of α_g).
pub fn evaluate_dimensionless(
    p_tilde: f64,
    d_tilde: f64,
    r: f64,
    tau_tilde: f64,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    let (c, b, k, g) = dimensionless_coefficients(p_tilde, d_tilde, r);
    classify_quasi(c, b, k, g, tau_tilde, warm)
}

/// Whether the dimensionless delayed skater D̃ of [`dimensionless_coefficients`] is
/// asymptotically stable at (p̃, d̃) for r ≠ 0, τ̃ > 0: no root with Re λ̃ ≥ 0, decided in
/// closed form.
///
/// # Method
/// D̃(λ) = P(λ) + Q(λ)e^{−λτ̃} with P = λ² − 1, Q = d̃λ² + bλ + p̃, b = r d̃ + p̃/r. A root
/// at 0 needs p̃ = 1, and p̃ < 1 leaves a real positive root (D̃(0) = p̃ − 1 < 0 < D̃(+∞)),
/// so stability needs p̃ > 1, and |d̃| < 1 (the difference operator). There the crossing
/// polynomial W(s) = |P(iω)|² − |Q(iω)|² = (1 − d̃²)s² + (2 + 2p̃d̃ − b²)s + 1 − p̃²
/// (s = ω²) has W(0) < 0 and a positive leading coefficient: exactly one crossing
/// frequency ω₁ = √s₁, with |Q| > |P| below it. The argument principle of
/// [`wobble_spectrum::count_unstable`] then reads π N = π + Arg u + ω₁τ̃ − θ_Q, where θ_Q
/// is the continuous argument of Q(iω) from 0 (Q(0) = p̃ > 0) to ω₁ and
/// u = Q(iω₁)e^{−iω₁τ̃}/P(iω₁) on the unit circle, Arg u ≡ θ_Q − π − ω₁τ̃: N = 0 exactly
/// when θ_Q − ω₁τ̃ ∈ (0, 2π), i.e. θ_Q > ω₁τ̃ (θ_Q < π). Im Q(iω) = bω keeps its sign, so
/// θ_Q = atan2(bω₁, p̃ − d̃ω₁²). A point on the boundary (a root on the axis) counts as
/// not stable, as [`wobble_spectrum::RootCount::Marginal`] does. Tested against
/// [`wobble_spectrum::count_unstable`] point by point (`closed_form_stability_*`).
pub fn dimensionless_stable(p_tilde: f64, d_tilde: f64, r: f64, tau_tilde: f64) -> bool {
    let (p, d) = (p_tilde, d_tilde);
    if !(p > 1.0 && d.abs() < 1.0 && r != 0.0 && r.is_finite() && tau_tilde > 0.0) {
        return false;
    }
    let b = r * d + p / r;
    if !p.is_finite() || b.is_nan() || b <= 0.0 {
        // θ_Q ≤ 0 when b ≤ 0
        return false;
    }
    let (a2, a1, a0) = (1.0 - d * d, 2.0 + 2.0 * p * d - b * b, 1.0 - p * p);
    let root = (a1 * a1 - 4.0 * a2 * a0).sqrt();
    // the positive root of a2 s² + a1 s + a0 (a2 > 0 > a0), without cancellation
    let s1 = if a1 > 0.0 {
        -2.0 * a0 / (a1 + root)
    } else {
        (root - a1) / (2.0 * a2)
    };
    let w = s1.sqrt();
    (b * w).atan2(p - d * s1) > w * tau_tilde
}

/// Whether root counting finds stable gains (p̃, d̃) at this r ≠ 0 and τ̃ > 0, and one
/// such point.
///
/// # Method
/// A stable domain is bounded on the left by the saddle-node line p̃ = 1 and lies inside
/// the strip |d̃| < 1 (the difference operator), so candidates are sampled there:
/// `n × n` points of p̃ ∈ (1, 1 + 4 max(1, |r|)] (geometric spacing from the line) and
/// d̃ ∈ (−1, 1), plus points inside the wedge between the SN line and the Hopf curve at
/// the curve's start (3.4.25), where a domain that is about to vanish shrinks to. Each
/// candidate is decided exactly (no root in the closed right half-plane) by the closed form
/// of [`dimensionless_stable`], which gives the count of
/// [`wobble_spectrum::count_unstable`] at a fraction of its cost (a square root and an
/// `atan2`; tested to find the same first stable point on the whole (r, τ̃) grid of
/// Fig. 3.8). A domain smaller than the sampling is missed: the answer is a lower bound
/// of the set where stable gains exist; the grid refines with `n`.
pub fn stable_gains_exist(r: f64, tau_tilde: f64, n: usize) -> Option<(f64, f64)> {
    first_stable_sample(r, tau_tilde, n, &|pt, dt| {
        dimensionless_stable(pt, dt, r, tau_tilde)
    })
}

/// The first of the candidates of [`stable_gains_exist`] that `stable` accepts.
pub(super) fn first_stable_sample(
    r: f64,
    tau_tilde: f64,
    n: usize,
    stable: &dyn Fn(f64, f64) -> bool,
) -> Option<(f64, f64)> {
    if r == 0.0 || tau_tilde.is_nan() || tau_tilde <= 0.0 || !r.is_finite() {
        return None;
    }
    // Near the start of the Hopf curve the curve leaves (1, d̃_H,0) along a ray (p̃, d̃ are
    // even in ω̃, so the displacement is O(ω̃²) along (p̃'', d̃'')); a domain that is about
    // to vanish is the thin wedge between that ray and the SN line. Sample inside it.
    let (_, d0) = critical::hopf_start(r, tau_tilde);
    let w = 1e-3;
    let (pw, dw) = critical::hopf_curve(r, tau_tilde, w);
    let (ux, uy) = (pw - 1.0, dw - d0);
    let norm = (ux * ux + uy * uy).sqrt();
    if norm > 0.0 && ux > 0.0 {
        let (ux, uy) = (ux / norm, uy / norm);
        let sy = if uy >= 0.0 { 1.0 } else { -1.0 };
        for &t in &[1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3] {
            for &a in &[0.1, 0.3, 0.5, 0.7, 0.9] {
                let (vx, vy) = (a * ux, a * uy + (1.0 - a) * sy);
                if stable(1.0 + t * vx, d0 + t * vy) {
                    return Some((1.0 + t * vx, d0 + t * vy));
                }
            }
        }
    }
    for &eps in &[1e-3, 1e-2, 3e-2, 0.1, 0.3] {
        for m in -6i32..=6 {
            let dt = d0 + eps * m as f64 / 2.0;
            let pt = 1.0 + eps;
            if stable(pt, dt) {
                return Some((pt, dt));
            }
        }
    }
    let n = n.max(2);
    let p_span = 4.0 * r.abs().max(1.0);
    for a in 0..n {
        // geometric from 1e-3 to p_span beyond the line
        let t = a as f64 / (n - 1) as f64;
        let pt = 1.0 + 1e-3 * (p_span / 1e-3).powf(t);
        for bidx in 0..n {
            let dt = -1.0 + 2.0 * (bidx as f64 + 0.5) / n as f64;
            if stable(pt, dt) {
                return Some((pt, dt));
            }
        }
    }
    None
}

/// The dimensionless gains (3.4.14) of the dimensional gains (P, D) at the other
/// parameters of `p` (s_t > 0): p̃ = (P/s_t)(α_st² + α_V² θ_h)/α_g², d̃ = (D/s_t) α_V θ_a.
#[allow(non_snake_case)]
pub fn gains_to_dimensionless(p: &Params, P: f64, D: f64) -> (f64, f64) {
    let g = crate::Groups::new(p);
    (
        P / p.s_t * g.stiffness() / (g.alpha_g * g.alpha_g),
        D / p.s_t * g.alpha_V * g.theta_a,
    )
}

/// The inverse of [`gains_to_dimensionless`]: (P, D) of (p̃, d̃). D is infinite (or NaN)
/// when α_V θ_a = 0.
pub fn gains_to_dimensional(p: &Params, p_tilde: f64, d_tilde: f64) -> (f64, f64) {
    let g = crate::Groups::new(p);
    (
        p_tilde * p.s_t * g.alpha_g * g.alpha_g / g.stiffness(),
        d_tilde * p.s_t / (g.alpha_V * g.theta_a),
    )
}

/// The number of crossing frequencies ω̃ > 0 of the dimensionless characteristic function
/// at (p̃, d̃, r): the positive solutions of |P(iω̃)| = |Q(iω̃)| found by
/// [`wobble_spectrum::crossing_frequencies`], independently of the sign table 3.1 and
/// (3.4.19). `None` if the polynomial solve fails.
pub fn crossing_count(p_tilde: f64, d_tilde: f64, r: f64) -> Option<usize> {
    let (c, b, k, g) = dimensionless_coefficients(p_tilde, d_tilde, r);
    let d = QuasiPolynomial::second_order(c, b, k, g, 1.0).ok()?;
    wobble_spectrum::crossing_frequencies(&d)
        .ok()
        .map(|w| w.len())
}
