//! Closed-form critical values of the thesis, as functions of the parameters.
//!
//! A value that has no meaning at a parameter point is an [`Absent`] with the reason,
//! never NaN.
#![allow(non_snake_case)]

use crate::groups::Groups;
use crate::params::Params;
use serde::Serialize;
use wobble_fmt::num;

/// Why a critical value does not exist at a parameter point.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Absent(pub String);

impl std::fmt::Display for Absent {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// A critical value or the reason it is absent.
pub type Critical = Result<f64, Absent>;

fn absent(why: impl Into<String>) -> Critical {
    Err(Absent(why.into()))
}

/// Critical spring stiffness of the self-balancing boards at speed `v` (2.1.47a):
/// s_t,c = m g h − m V² (h/l) tan κ \[N m\]. Straight motion needs s_t > s_t,c (with a V > 0).
pub fn s_t_c_at(p: &Params, v: f64) -> f64 {
    p.m * p.g * p.h - p.m * v * v * p.h / p.l * p.tan_kappa()
}

/// s_t,c at the parameters' own speed V (2.1.47a).
pub fn s_t_c(p: &Params) -> f64 {
    s_t_c_at(p, p.V)
}

/// Critical speed of the self-balancing boards (2.1.47b):
/// V_c = √(g − s_t/(m h)) · √(l/tan κ) [m/s]; above it the spring and the lean-to-steer
/// coupling together hold the board up. Absent when s_t ≥ m g h: then every speed is
/// statically stable.
pub fn v_c(p: &Params) -> Critical {
    let x = p.g - p.s_t / (p.m * p.h);
    if x <= 0.0 {
        return absent(format!(
            "no critical speed: s_t = {} N m ≥ m g h = {} N m, so the spring alone keeps \
             the straight motion statically stable at every speed",
            num(p.s_t),
            num(p.m * p.g * p.h)
        ));
    }
    Ok(x.sqrt() * (p.l / p.tan_kappa()).sqrt())
}

/// Critical proportional gain of the PD skater (3.3.14) — the saddle-node line of the
/// delayed skater too, P_SN = s_t p_SN (3.4.11):
/// P_c = m g h / (1 + (h/l)(m V²/s_t) tan κ) \[N m\]. Absent when s_t = 0.
pub fn P_c(p: &Params) -> Critical {
    if p.s_t <= 0.0 {
        return absent("P_c needs s_t > 0 (the controlled models divide by s_t, eq. 3.1.14)");
    }
    Ok(p.m * p.g * p.h / (1.0 + p.h / p.l * p.m * p.V * p.V / p.s_t * p.tan_kappa()))
}

/// p_SN = α_g²/(α_st² + α_V² θ_h) (3.4.11), equal to p_c of (3.3.14); p̃_SN = 1.
pub fn p_sn(p: &Params) -> Critical {
    let g = Groups::new(p);
    if p.s_t <= 0.0 {
        return absent("p = P/s_t needs s_t > 0");
    }
    Ok(g.alpha_g * g.alpha_g / g.stiffness())
}

/// The speed V* (3.4.32), corrected, where r is smallest and the dimensionless stable
/// domain largest: α_V* = α_st/√θ_h, V* = h α_st/√θ_h = √(s_t l/(m h tan κ)) — the same
/// speed as (3.3.15). (The printed (3.4.32) has the wrong units; see ERRATA.md.)
pub fn v_star(p: &Params) -> f64 {
    (p.s_t * p.l / (p.m * p.h * p.tan_kappa())).sqrt()
}

/// r_min = 2 (α_st/α_g) √θ_h/|θ_a| (3.4.30): the smallest |r| over all speeds, reached
/// at V*. Absent when a = 0 (r is then infinite).
pub fn r_min(p: &Params) -> Critical {
    let g = Groups::new(p);
    if g.theta_a == 0.0 {
        return absent("r_min needs a ≠ 0 (θ_a = 0 makes r infinite)");
    }
    Ok(2.0 * g.alpha_st / g.alpha_g * g.theta_h.sqrt() / g.theta_a.abs())
}

/// s̃_t,c = ¼ m g a (a/l) tan κ (3.4.31): r_min > 1 needs s_t > s̃_t,c. At most
/// 142.125 N m for Table 2.1 (at a = l).
pub fn s_t_tilde_c(p: &Params) -> f64 {
    0.25 * p.m * p.g * p.a * p.a / p.l * p.tan_kappa()
}

/// Critical reflex delay τ_c = τ̃_c/α_g = 2/α_g (3.4.29): beyond it no gains P, D
/// stabilise the delayed skater. 0.588715 s for Table 2.1.
pub fn tau_c(p: &Params) -> f64 {
    TAU_TILDE_C / Groups::new(p).alpha_g
}

/// τ̃_c = 2 (3.4.29): the largest τ̃ at which (3.4.28) can hold, reached at r = 1.
pub const TAU_TILDE_C: f64 = 2.0;

/// The left side of the existence condition (3.4.28):
/// d²p̃_H/dω̃² at ω̃ = 0 ∝ 2 − 2/r² + 2τ̃/r − τ̃²; a stable domain in the p̃–d̃ plane
/// exists iff it is positive.
pub fn existence_margin(r: f64, tau_tilde: f64) -> f64 {
    2.0 - 2.0 / (r * r) + 2.0 * tau_tilde / r - tau_tilde * tau_tilde
}

/// The largest τ̃ for which (3.4.28) holds at a given r: τ̃ = 1/r + √(2 − 1/r²);
/// it is at most τ̃_c = 2 (at r = 1). Negative r (a skater behind the centre, or V < 0,
/// the left half of Fig. 3.8) needs r < −1. Root counting confirms this bound for
/// r ≥ 0.75 and r ≤ −1.2 (tests/all/linear_stability.rs); for 0 < r < 1 the lower root of
/// (3.4.28) is not a bound: stable domains exist at small τ̃ there too.
pub fn tau_tilde_max(r: f64) -> Critical {
    let q = 2.0 - 1.0 / (r * r);
    let t = if q >= 0.0 {
        1.0 / r + q.sqrt()
    } else {
        f64::NAN
    };
    if t.is_nan() || t <= 0.0 {
        return absent(format!(
            "no delay admits a stable domain at r = {} (needs r ≥ 1/√2 or r < −1, (3.4.28))",
            num(r)
        ));
    }
    Ok(t)
}

/// The Hopf (D-) curve (3.4.24) of the delayed skater at frequency ω̃ > 0:
/// p̃_H = r(1 + ω̃²)(r cos ω̃τ̃ + ω̃ sin ω̃τ̃)/(r² + ω̃²),
/// d̃_H = (1 + ω̃²)(−ω̃ cos ω̃τ̃ + r sin ω̃τ̃)/(ω̃(r² + ω̃²)).
pub fn hopf_curve(r: f64, tau_tilde: f64, omega: f64) -> (f64, f64) {
    let (s, c) = (omega * tau_tilde).sin_cos();
    let w2 = omega * omega;
    let den = r * r + w2;
    (
        r * (1.0 + w2) * (r * c + omega * s) / den,
        (1.0 + w2) * (-omega * c + r * s) / (omega * den),
    )
}

/// The start of the Hopf curve on the saddle-node line (3.4.25): (p̃_H,0, d̃_H,0) =
/// (1, (r τ̃ − 1)/r²).
pub fn hopf_start(r: f64, tau_tilde: f64) -> (f64, f64) {
    (1.0, (r * tau_tilde - 1.0) / (r * r))
}

/// The quadratic (3.4.17)–(3.4.18) for ω̃² and its positive solutions (3.4.19).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmegaSquared {
    /// o₂ = d̃² − 1.
    pub o2: f64,
    /// o₁ = p̃²/r² + r² d̃² − 2.
    pub o1: f64,
    /// o₀ = p̃² − 1.
    pub o0: f64,
    /// o₁² − 4 o₀ o₂.
    pub discriminant: f64,
    /// The positive roots ω̃² (0, 1 or 2 of them), larger first.
    pub positive: Vec<f64>,
    /// The domain number of Table 3.1 (1 = I, 2 = II, 3 = III), where the signs put it there.
    pub table_3_1_domain: Option<u8>,
}

/// ω̃±² of (3.4.19) with the sign analysis of Table 3.1.
pub fn omega_squared(p_tilde: f64, d_tilde: f64, r: f64) -> OmegaSquared {
    let o2 = d_tilde * d_tilde - 1.0;
    let o1 = p_tilde * p_tilde / (r * r) + r * r * d_tilde * d_tilde - 2.0;
    let o0 = p_tilde * p_tilde - 1.0;
    let disc = o1 * o1 - 4.0 * o0 * o2;
    let mut positive = Vec::new();
    if o2 == 0.0 {
        if o1 != 0.0 && -o0 / o1 > 0.0 {
            positive.push(-o0 / o1);
        }
    } else if disc >= 0.0 {
        let sq = disc.sqrt();
        // the cancellation-free form of the quadratic formula
        let sgn = if o1 >= 0.0 { 1.0 } else { -1.0 };
        let q = -0.5 * (o1 + sgn * sq);
        let mut roots = [q / o2, if q != 0.0 { o0 / q } else { 0.0 }];
        roots.sort_by(|a, b| b.partial_cmp(a).unwrap());
        positive.extend(roots.into_iter().filter(|&u| u > 0.0));
        if disc == 0.0 {
            positive.truncate(1);
        }
    }
    let domain = match (o2 > 0.0, o0 > 0.0) {
        (true, false) => Some(1),
        (false, true) => Some(2),
        (false, false) if o1 > 0.0 => Some(3),
        _ => None,
    };
    OmegaSquared {
        o2,
        o1,
        o0,
        discriminant: disc,
        positive,
        table_3_1_domain: domain,
    }
}

/// The imaginary-axis crossings of the delayed skater's roots as the delay grows, in
/// dimensional form (valid for any r, also α_V θ_a = 0): the frequencies ω > 0 with
/// |D(iω)| solvable, and the smallest delay τ > 0 at which each crossing happens
/// (the D-subdivision in τ, from (3.4.13) with ω τ in the right quadrant).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelayCrossing {
    /// ω [rad/s].
    pub omega: f64,
    /// The smallest τ ≥ 0 \[s\] with a root at iω; further crossings at τ + 2πk/ω.
    pub tau: f64,
}

/// Crossing frequencies and delays of D(λ) = (1 + d̃e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − α_g²
/// (3.4.8), with b = (α_st² + α_V²θ_h) d + α_V θ_a p and k = (α_st² + α_V²θ_h) p.
/// Absent when s_t = 0.
pub fn delay_crossings(p: &Params) -> Result<Vec<DelayCrossing>, Absent> {
    let g = Groups::new(p);
    let (Some(pp), Some(d)) = (g.p, g.d) else {
        return Err(Absent("the delayed skater needs s_t > 0".into()));
    };
    let s = g.stiffness();
    let dt = g.alpha_V * g.theta_a * d;
    let b = s * d + g.alpha_V * g.theta_a * pp;
    let k = s * pp;
    let ag2 = g.alpha_g * g.alpha_g;
    // (d̃² − 1) u² + (b² − 2 k d̃ − 2 α_g²) u + (k² − α_g⁴) = 0, u = ω²
    let (a2, a1, a0) = (
        dt * dt - 1.0,
        b * b - 2.0 * k * dt - 2.0 * ag2,
        k * k - ag2 * ag2,
    );
    let mut us = Vec::new();
    if a2.abs() < 1e-300 {
        if a1 != 0.0 {
            us.push(-a0 / a1);
        }
    } else {
        let disc = a1 * a1 - 4.0 * a2 * a0;
        if disc >= 0.0 {
            let sq = disc.sqrt();
            us.push((-a1 + sq) / (2.0 * a2));
            if sq > 0.0 {
                us.push((-a1 - sq) / (2.0 * a2));
            }
        }
    }
    let mut out: Vec<DelayCrossing> = us
        .into_iter()
        .filter(|&u| u > 0.0)
        .map(|u| {
            let w = u.sqrt();
            // e^{−iωτ}(A + iB) = ω² + α_g² with A = k − d̃ω², B = bω:
            // cos ωτ ∝ A, sin ωτ ∝ B
            let (aa, bb) = (k - dt * u, b * w);
            let mut th = bb.atan2(aa);
            if th < 0.0 {
                th += 2.0 * std::f64::consts::PI;
            }
            DelayCrossing {
                omega: w,
                tau: th / w,
            }
        })
        .collect();
    out.sort_by(|x, y| x.tau.partial_cmp(&y.tau).unwrap());
    Ok(out)
}
