//! The delayed skater's tilt equation (3.4.3a–b) written as one scalar neutral equation
//! φ̈ = G(φ, m, ṁ) with m = p φ(t − τ) + d φ̇(t − τ), ṁ = p φ̇(t − τ) + d φ̈(t − τ) —
//! with separate reflex delays m = p φ(t − τ_P) + d φ̇(t − τ_D), ṁ = p φ̇(t − τ_P) +
//! d φ̈(t − τ_D) (issue 27) — and its partial derivatives for Newton's method and the
//! variational equation.

use crate::model::{Controlled, EquationsOfMotion};
use crate::params::SpringLaw;

/// G and its partials ∂G/∂φ, ∂G/∂m, ∂G/∂ṁ at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FieldValue {
    pub g: f64,
    pub g_phi: f64,
    pub g_m: f64,
    pub g_mdot: f64,
}

/// The constants of (3.4.3a) taken from a built delayed model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Field {
    av: f64,
    av2: f64,
    theta_h: f64,
    theta_a: f64,
    ag2: f64,
    ast2: f64,
    spring: SpringLaw,
    /// p = P/s_t.
    pub p: f64,
    /// d = D/s_t \[s\].
    pub d: f64,
    /// τ \[s\].
    pub tau: f64,
    /// τ_P \[s\]: the lag of the p φ term (τ unless separate delays are set).
    pub tau_p: f64,
    /// τ_D \[s\]: the lag of the d φ̇ term (τ unless separate delays are set).
    pub tau_d: f64,
}

impl Field {
    pub(crate) fn new(m: &Controlled) -> Self {
        let c = &m.c;
        Field {
            av: c.alpha_V,
            av2: c.alpha_V * c.alpha_V,
            theta_h: c.theta_h,
            theta_a: c.theta_a,
            ag2: c.alpha_g2,
            ast2: c.alpha_st2,
            spring: c.spring,
            p: m.p,
            d: m.d,
            tau: m.tau,
            tau_p: m.separate_delays().map_or(m.tau, |(tp, _)| tp),
            tau_d: m.separate_delays().map_or(m.tau, |(_, td)| td),
        }
    }

    /// σ̇ = F₀(φ, β) + F₁(φ, β) β′(m) ṁ of (3.4.3a), β = S⁻¹(m), with partials.
    #[inline]
    pub(crate) fn eval(&self, phi: f64, m: f64, mdot: f64) -> FieldValue {
        let (b, b1, b2) = match self.spring {
            SpringLaw::Sinh => {
                let q = 1.0 + m * m;
                let r = 1.0 / q.sqrt();
                (m.asinh(), r, -m * r / q)
            }
            SpringLaw::Linear => (m, 1.0, 0.0),
        };
        let (sb, cb) = b.sin_cos();
        let (s, c) = phi.sin_cos();
        let (a, th, ta) = (self.av2, self.theta_h, self.theta_a);
        let f0 = -a * th * c * sb + a * th * th * s * c * sb * sb + self.ag2 * s - self.ast2 * m;
        let f0_phi = a * th * s * sb + a * th * th * (c * c - s * s) * sb * sb + self.ag2 * c;
        let f0_b = -a * th * c * cb + 2.0 * a * th * th * s * c * sb * cb;
        let f1 = -self.av * ta * c * cb;
        let f1_phi = self.av * ta * s * cb;
        let f1_b = self.av * ta * c * sb;
        FieldValue {
            g: f0 + f1 * b1 * mdot,
            g_phi: f0_phi + f1_phi * b1 * mdot,
            g_m: f0_b * b1 - self.ast2 + (f1_b * b1 * b1 + f1 * b2) * mdot,
            g_mdot: f1 * b1,
        }
    }
}

impl Field {
    /// G(φ, m, ṁ) of (3.4.3a) in any [`Scalar`](crate::mechanics::Scalar), for exact
    /// higher derivatives with nested dual numbers (the Hopf normal form). The same
    /// formula as [`Field::eval`]'s value (`tests` check they agree).
    pub(crate) fn g<T: crate::mechanics::Scalar>(&self, phi: T, m: T, mdot: T) -> T {
        let one = T::cst(1.0);
        let (b, b1) = match self.spring {
            SpringLaw::Sinh => (m.asinh(), one / (one + m * m).sqrt()),
            SpringLaw::Linear => (m, one),
        };
        let (f0, f1) = self.f0_f1(phi, b, m);
        f0 + f1 * b1 * mdot
    }

    /// F₀(φ, β, m) and F₁(φ, β) of σ̇ = F₀ + F₁ β̇ (3.1.18a) with the board tilt β
    /// independent of m (the damped board), in any scalar.
    pub(crate) fn f0_f1<T: crate::mechanics::Scalar>(&self, phi: T, b: T, m: T) -> (T, T) {
        let (sb, cb) = (b.sin(), b.cos());
        let (s, c) = (phi.sin(), phi.cos());
        let a = T::cst(self.av2);
        let th = T::cst(self.theta_h);
        let f0 = -(a * th * c * sb) + a * th * th * s * c * sb * sb + T::cst(self.ag2) * s
            - T::cst(self.ast2) * m;
        let f1 = -(T::cst(self.av * self.theta_a) * c * cb);
        (f0, f1)
    }

    /// S(β): sinh β or β.
    pub(crate) fn spring_torque<T: crate::mechanics::Scalar>(&self, b: T) -> T {
        match self.spring {
            SpringLaw::Sinh => b.sinh(),
            SpringLaw::Linear => b,
        }
    }
}
