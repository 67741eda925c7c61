//! The static balance function F(φ) whose zeros are the equilibria (2.2.23), and its reduced
//! form G(φ) = F(φ)/sin φ that removes the trivial root φ = 0.

use super::{check, NonlinearError};
use crate::groups::Groups;
use crate::params::{Params, SpringLaw};

/// The static balance F(φ) = k_g sin φ + k_V q(φ) − k_s S(φ) of (2.2.23), with
/// q(φ) = ½ θ_h sin 2φ (θ_h sin²φ − 1).
///
/// - physical scaling ([`Balance::from_params`]): k_g = α_g², k_V = α_V², k_s = α_st²
///   [1/s²]; then F = σ̇ of (2.2.9a) at σ = 0;
/// - energy-ratio scaling ([`Balance::from_zeta`]): k_g = ζ_g, k_V = ζ_V, k_s = 1 (2.2.25);
///   for θ_h = 4, k_V q(φ) = 2ζ_V (sin 2φ − sin 4φ), and F = g − f of (2.2.26)–(2.2.27).
///
/// F is odd in φ; φ = 0 is always a root, and F′(0) = k_g − k_s − k_V θ_h, whose sign
/// decides the stability of the straight motion (2.2.21b), (2.2.28).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Balance {
    /// Coefficient of sin φ: α_g² or ζ_g.
    pub k_g: f64,
    /// Coefficient of q(φ): α_V² or ζ_V.
    pub k_v: f64,
    /// Coefficient of S(φ): α_st² or 1.
    pub k_s: f64,
    /// θ_h = (h/l) tan κ (2.1.35).
    pub theta_h: f64,
    /// The spring law S.
    pub spring: SpringLaw,
}

/// F and its first two derivatives at one φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceValue {
    /// F(φ).
    pub f: f64,
    /// F′(φ).
    pub df: f64,
    /// F″(φ).
    pub d2f: f64,
}

impl Balance {
    /// Physical scaling from validated parameters: F = σ̇(φ, σ = 0) of (2.2.9a), with
    /// α_V = V/h (for the self-balancing model, ρ̃ = α_V; (2.1.51)).
    pub fn from_params(params: &Params) -> Result<Self, NonlinearError> {
        params.validate()?;
        params.undamped_only("the equilibria and phase portraits of §2–3")?;
        let g = Groups::new(params);
        Ok(Balance {
            k_g: g.alpha_g * g.alpha_g,
            k_v: g.alpha_V * g.alpha_V,
            k_s: g.alpha_st * g.alpha_st,
            theta_h: g.theta_h,
            spring: params.spring,
        })
    }

    /// Energy-ratio scaling (2.2.24)–(2.2.25): F = ζ_g sin φ + ζ_V q(φ) − S(φ).
    ///
    /// ζ_g = m g h/s_t must be ≥ 0, ζ_V = m V²/s_t ≥ 0, θ_h > 0.
    pub fn from_zeta(
        zeta_g: f64,
        zeta_v: f64,
        theta_h: f64,
        spring: SpringLaw,
    ) -> Result<Self, NonlinearError> {
        check(
            "zeta_g",
            zeta_g,
            |v| v >= 0.0,
            "ζ_g = m g h/s_t must be ≥ 0",
        )?;
        check("zeta_V", zeta_v, |v| v >= 0.0, "ζ_V = m V²/s_t must be ≥ 0")?;
        check(
            "theta_h",
            theta_h,
            |v| v > 0.0 && v < 1e6,
            "θ_h = (h/l) tan κ must lie in (0, 1e6)",
        )?;
        Ok(Balance {
            k_g: zeta_g,
            k_v: zeta_v,
            k_s: 1.0,
            theta_h,
            spring,
        })
    }

    /// The size of the terms of F on [0, π/2], for relative tolerances.
    pub fn scale(&self) -> f64 {
        let s = self.k_g.abs()
            + self.k_s.abs() * self.spring.torque(std::f64::consts::FRAC_PI_2).abs()
            + self.k_v.abs() * self.theta_h * (self.theta_h + 1.0);
        if s > 0.0 {
            s
        } else {
            1.0
        }
    }

    /// F′(0) = k_g − k_s − k_V θ_h: negative ⇔ the straight motion is stable
    /// (2.2.21b)/(2.2.28); zero on the pitchfork (2.1.47).
    #[inline]
    pub fn slope_at_origin(&self) -> f64 {
        self.k_g - self.k_s - self.k_v * self.theta_h
    }

    /// F(φ) of (2.2.23) (physical scaling) or (2.2.24) (energy-ratio scaling).
    #[inline]
    pub fn f(&self, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        let (sp, _, _) = spring3(self.spring, phi);
        self.k_g * s + self.k_v * q0(self.theta_h, s, c) - self.k_s * sp
    }

    /// F′(φ).
    #[inline]
    pub fn df(&self, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        let (_, dsp, _) = spring3(self.spring, phi);
        self.k_g * c + self.k_v * q1(self.theta_h, s, c) - self.k_s * dsp
    }

    /// F, F′ and F″ at φ.
    #[inline]
    pub fn eval(&self, phi: f64) -> BalanceValue {
        let (s, c) = phi.sin_cos();
        let (sp, dsp, d2sp) = spring3(self.spring, phi);
        self.combine(s, c, sp, dsp, d2sp)
    }

    #[inline]
    pub(crate) fn combine(&self, s: f64, c: f64, sp: f64, dsp: f64, d2sp: f64) -> BalanceValue {
        let th = self.theta_h;
        BalanceValue {
            f: self.k_g * s + self.k_v * q0(th, s, c) - self.k_s * sp,
            df: self.k_g * c + self.k_v * q1(th, s, c) - self.k_s * dsp,
            d2f: -self.k_g * s + self.k_v * q2(th, s, c) - self.k_s * d2sp,
        }
    }

    /// G(φ) = F(φ)/sin φ = k_g − k_s R(φ) + k_V θ_h p(φ), with R = S/sin and
    /// p = cos φ (θ_h sin²φ − 1); even in φ, and G(0) = F′(0). Its zeros in 0 < |φ| ≤ π/2
    /// are the non-trivial equilibria. Returns (G, G′, G″).
    #[inline]
    pub fn reduced(&self, phi: f64) -> (f64, f64, f64) {
        let (r, dr, d2r) = reduced_spring(self.spring, phi);
        let (p, dp, d2p) = p3(self.theta_h, phi);
        let th = self.theta_h;
        (
            self.k_g - self.k_s * r + self.k_v * th * p,
            -self.k_s * dr + self.k_v * th * dp,
            -self.k_s * d2r + self.k_v * th * d2p,
        )
    }

    /// Taylor coefficients of G in x = φ²: G ≈ c₀ + c₁ x + c₂ x² (error O(φ⁶)).
    pub(crate) fn reduced_taylor(&self) -> [f64; 3] {
        let th = self.theta_h;
        let (r1, r2) = match self.spring {
            SpringLaw::Sinh => (1.0 / 3.0, 1.0 / 18.0),
            SpringLaw::Linear => (1.0 / 6.0, 7.0 / 360.0),
        };
        [
            self.k_g - self.k_s - self.k_v * th,
            -self.k_s * r1 + self.k_v * th * (th + 0.5),
            -self.k_s * r2 - self.k_v * th * (5.0 * th / 6.0 + 1.0 / 24.0),
        ]
    }
}

/// q(φ) = θ_h sin φ cos φ (θ_h sin²φ − 1) = ½ θ_h sin 2φ (θ_h sin²φ − 1), the speed term of
/// (2.2.23) per unit α_V².
#[inline]
pub fn q_term(theta_h: f64, phi: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    q0(theta_h, s, c)
}

/// q, q′, q″ of the speed term at sin φ = `s`, cos φ = `c` (the values
/// [`Balance::combine`] uses).
#[inline]
pub(crate) fn speed_terms(th: f64, s: f64, c: f64) -> [f64; 3] {
    [q0(th, s, c), q1(th, s, c), q2(th, s, c)]
}

#[inline]
fn q0(th: f64, s: f64, c: f64) -> f64 {
    th * s * c * (th * s * s - 1.0)
}

#[inline]
fn q1(th: f64, s: f64, c: f64) -> f64 {
    // u = s c, w = θ s² − 1; q = θ u w
    let u = s * c;
    let w = th * s * s - 1.0;
    th * ((c * c - s * s) * w + u * 2.0 * th * u)
}

#[inline]
fn q2(th: f64, s: f64, c: f64) -> f64 {
    let u = s * c;
    let w = th * s * s - 1.0;
    let du = c * c - s * s;
    let dw = 2.0 * th * u;
    th * (-4.0 * u * w + 2.0 * du * dw + u * 2.0 * th * du)
}

/// S, S′, S″ of the spring law.
#[inline]
pub(crate) fn spring3(law: SpringLaw, phi: f64) -> (f64, f64, f64) {
    match law {
        SpringLaw::Sinh => {
            let (sh, ch) = sinh_cosh(phi);
            (sh, ch, sh)
        }
        SpringLaw::Linear => (phi, 1.0, 0.0),
    }
}

#[inline]
pub(crate) fn sinh_cosh(x: f64) -> (f64, f64) {
    if x.abs() < 0.5 {
        (x.sinh(), x.cosh())
    } else {
        let e = x.exp();
        let ie = 1.0 / e;
        (0.5 * (e - ie), 0.5 * (e + ie))
    }
}

/// R = S/sin φ and its first two derivatives (even function, smooth on |φ| < π).
#[inline]
pub(crate) fn reduced_spring(law: SpringLaw, phi: f64) -> (f64, f64, f64) {
    let x = phi * phi;
    if phi.abs() < 1e-3 {
        return match law {
            SpringLaw::Sinh => (
                1.0 + x / 3.0 + x * x / 18.0,
                phi * (2.0 / 3.0 + 2.0 * x / 9.0),
                2.0 / 3.0 + 2.0 * x / 3.0,
            ),
            SpringLaw::Linear => (
                1.0 + x / 6.0 + 7.0 * x * x / 360.0,
                phi * (1.0 / 3.0 + 7.0 * x / 90.0),
                1.0 / 3.0 + 7.0 * x / 30.0,
            ),
        };
    }
    let (s, c) = phi.sin_cos();
    let (sp, dsp, _) = spring3(law, phi);
    let r = sp / s;
    let dr = (dsp * s - sp * c) / (s * s);
    let cot = c / s;
    let d2r = match law {
        // (N/D)'' with N'' = N, D'' = −D: 2R − 2 cot φ R'
        SpringLaw::Sinh => 2.0 * r - 2.0 * cot * dr,
        // N'' = 0: R − 2 cot φ R'
        SpringLaw::Linear => r - 2.0 * cot * dr,
    };
    (r, dr, d2r)
}

/// p = cos φ (θ_h sin²φ − 1) and its first two derivatives.
#[inline]
pub(crate) fn p3(th: f64, phi: f64) -> (f64, f64, f64) {
    let (s, c) = phi.sin_cos();
    let s2 = s * s;
    (
        c * (th * s2 - 1.0),
        s * (1.0 + 2.0 * th - 3.0 * th * s2),
        c * (1.0 + 2.0 * th - 9.0 * th * s2),
    )
}
