//! Dimensionless groups of the thesis: (2.1.35), (2.2.25), (3.3.3) and (3.4.14).
#![allow(non_snake_case)]
//!
//! A group that has no meaning at a parameter point (e.g. `p = P/s_t` when `s_t = 0`, or
//! `r` when `α_V θ_a = 0`) is `None`, never NaN.

use crate::params::Params;
use serde::Serialize;

/// Every dimensionless group, computed once from validated [`Params`].
///
/// Frequencies (α) are in 1/s; they are "dimensionless" in the thesis's sense of being
/// scaled by the skater's half height `h` and mass `m`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Groups {
    /// θ_h = (h/l) tan κ (2.1.35).
    pub theta_h: f64,
    /// θ_a = (a/l) tan κ (2.1.35).
    pub theta_a: f64,
    /// α_g = √(g/h) [1/s] (2.1.35).
    pub alpha_g: f64,
    /// α_st = √(s_t/(m h²)) [1/s] (2.1.35).
    pub alpha_st: f64,
    /// α_V = V/h [1/s] (2.1.39).
    pub alpha_V: f64,
    /// ζ_g = m g h/s_t (2.2.25); `None` when s_t = 0.
    pub zeta_g: Option<f64>,
    /// ζ_V = m V²/s_t (2.2.25); `None` when s_t = 0.
    pub zeta_V: Option<f64>,
    /// p = P/s_t (3.3.3); `None` when s_t = 0.
    pub p: Option<f64>,
    /// d = D/s_t \[s\] (3.3.3); `None` when s_t = 0.
    pub d: Option<f64>,
    /// p̃ = p (α_st² + α_V² θ_h)/α_g² (3.4.14).
    pub p_tilde: Option<f64>,
    /// d̃ = d α_V θ_a (3.4.14): the neutral coefficient; |d̃| < 1 is needed for stability.
    pub d_tilde: Option<f64>,
    /// r = (α_st² + α_V² θ_h)/(α_g α_V θ_a) (3.4.14); `None` when α_V θ_a = 0.
    pub r: Option<f64>,
    /// τ̃ = τ α_g (3.4.14).
    pub tau_tilde: f64,
}

#[allow(non_snake_case)]
impl Groups {
    /// Compute the groups of a (validated) parameter set.
    pub fn new(p: &Params) -> Self {
        let tk = p.tan_kappa();
        let theta_h = p.h / p.l * tk;
        let theta_a = p.a / p.l * tk;
        let alpha_g = (p.g / p.h).sqrt();
        let alpha_st = (p.s_t / (p.m * p.h * p.h)).sqrt();
        let alpha_V = p.V / p.h;
        let spring = p.s_t > 0.0;
        let per_st = |x: f64| spring.then(|| x / p.s_t);
        let stiff = alpha_st * alpha_st + alpha_V * alpha_V * theta_h;
        let pp = per_st(p.P);
        let dd = per_st(p.D);
        let av_ta = alpha_V * theta_a;
        Groups {
            theta_h,
            theta_a,
            alpha_g,
            alpha_st,
            alpha_V,
            zeta_g: per_st(p.m * p.g * p.h),
            zeta_V: per_st(p.m * p.V * p.V),
            p: pp,
            d: dd,
            p_tilde: pp.map(|p| p * stiff / (alpha_g * alpha_g)),
            d_tilde: dd.map(|d| d * av_ta),
            r: (av_ta != 0.0).then(|| stiff / (alpha_g * av_ta)),
            tau_tilde: p.tau * alpha_g,
        }
    }

    /// α_st² + α_V² θ_h: the effective stiffness of the linearised board (3.3.10) [1/s²].
    pub fn stiffness(&self) -> f64 {
        self.alpha_st * self.alpha_st + self.alpha_V * self.alpha_V * self.theta_h
    }

    /// The groups as `(key, value)` pairs, in the order of the `wobble params` output.
    pub fn entries(&self) -> Vec<(&'static str, Option<f64>)> {
        vec![
            ("theta_h", Some(self.theta_h)),
            ("theta_a", Some(self.theta_a)),
            ("alpha_g", Some(self.alpha_g)),
            ("alpha_st", Some(self.alpha_st)),
            ("alpha_V", Some(self.alpha_V)),
            ("zeta_g", self.zeta_g),
            ("zeta_V", self.zeta_V),
            ("p", self.p),
            ("d", self.d),
            ("p_tilde", self.p_tilde),
            ("d_tilde", self.d_tilde),
            ("r", self.r),
            ("tau_tilde", Some(self.tau_tilde)),
        ]
    }
}
