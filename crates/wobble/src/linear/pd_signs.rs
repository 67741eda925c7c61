//! The sign rule (3.3.13) of the PD skater without delay: the straight motion is
//! asymptotically stable iff the three expressions (3.3.13a–c) have the same sign
//! (the Routh–Hurwitz conditions of the cubic (3.3.10) after dividing by its leading
//! coefficient, whose sign is that of (3.3.13a)).
#![allow(non_snake_case)]

use crate::params::Params;

/// (3.3.13a–c) at `p` with the eccentricity `a` and the derivative gain `D` replaced:
///
/// - (a) a P m h V tan κ + D (m h V² tan κ + l s_t),
/// - (b) a D V tan κ + h l s_t (zero on the corrected (3.3.16)),
/// - (c) l s_t (P − m g h) + h m P V² tan κ.
pub fn pd_signs(p: &Params, a: f64, D: f64) -> [f64; 3] {
    let (m, h, l, tk, s_t, V, P, g) = (p.m, p.h, p.l, p.tan_kappa(), p.s_t, p.V, p.P, p.g);
    [
        a * P * m * h * V * tk + D * (m * h * V * V * tk + l * s_t),
        a * D * V * tk + h * l * s_t,
        l * s_t * (P - m * g * h) + h * m * P * V * V * tk,
    ]
}

/// Stable by (3.3.13): all three of [`pd_signs`] positive, or all three negative.
pub fn pd_stable_by_signs(p: &Params, a: f64, D: f64) -> bool {
    let s = pd_signs(p, a, D);
    s.iter().all(|x| *x > 0.0) || s.iter().all(|x| *x < 0.0)
}
