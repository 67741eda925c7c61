//! The totally self-balancing skateboard, §2.1: equations (2.1.36)–(2.1.38).

use super::{Coeffs, EquationsOfMotion, Lag, ModelKind, Outputs};
use crate::error::ModelError;
use crate::params::Params;

/// The totally self-balancing board (2.1.38): a mass point on two massless rods, a torsion
/// spring, two nonholonomic truck constraints, and no control. State (ρ̃, σ, φ, X, Y, ψ)
/// with ρ̃ = ρ/h [1/s], X, Y \[m\].
///
/// The functions of (2.1.37) are used with the errata: (2.1.37a) has
/// `3θ_h(1 − θ_h sin²φ)` (the print has `sin φ`) and (2.1.37d) is
/// `A_σ = −½ θ_a sin(2φ) A_ρ` (the print has `sin² φ`); both confirmed by the
/// first-principles Appell–Gibbs derivation of [`crate::mechanics`].
#[derive(Debug, Clone, PartialEq)]
pub struct SelfBalancing {
    pub(crate) c: Coeffs,
}

impl SelfBalancing {
    /// The model at validated parameters (V is not used: the speed is the state ρ̃).
    pub fn new(params: &Params) -> Self {
        SelfBalancing {
            c: Coeffs::new(params),
        }
    }

    /// B(φ) of (2.1.37b).
    #[inline]
    pub fn b(&self, phi: f64) -> f64 {
        let s2 = super::sin_cos(phi).0.powi(2);
        let ta = self.c.theta_a;
        ta * ta * s2 * s2 + (self.c.theta_h * s2 - 1.0).powi(2)
    }

    /// A_ρ(φ, σ, ρ̃) of (2.1.37a), corrected.
    #[inline]
    pub fn a_rho(&self, phi: f64, sigma: f64, rho: f64) -> f64 {
        let Coeffs {
            alpha_g2,
            alpha_st2,
            theta_h: th,
            theta_a: ta,
            spring,
            ..
        } = self.c;
        let (s, co) = super::sin_cos(phi);
        let s2 = s * s;
        let sin2 = 2.0 * s * co;
        0.5 * ta * sin2 * (alpha_st2 * spring.torque(phi) - alpha_g2 * s)
            - 0.25 * ta * th * (th * s2 - 1.0) * rho * rho * sin2 * sin2
            + 0.5 * (3.0 * th * (1.0 - th * s2) - ta * ta * s2) * rho * sigma * sin2
            + ta * sigma * sigma * s2
    }

    /// C(φ, σ, ρ̃) of (2.1.37c).
    #[inline]
    pub fn c_fn(&self, phi: f64, sigma: f64, rho: f64) -> f64 {
        let Coeffs {
            alpha_g2,
            alpha_st2,
            theta_h: th,
            theta_a: ta,
            spring,
            ..
        } = self.c;
        let (s, co) = super::sin_cos(phi);
        0.5 * th * (2.0 * s * co) * (th * s * s - 1.0) * rho * rho - ta * co * co * rho * sigma
            + alpha_g2 * s
            - alpha_st2 * spring.torque(phi)
    }
}

impl EquationsOfMotion for SelfBalancing {
    fn kind(&self) -> ModelKind {
        ModelKind::SelfBalancing
    }

    /// (2.1.38a)–(2.1.38f).
    #[inline]
    fn rhs(
        &self,
        _t: f64,
        x: &[f64],
        _lag: Option<Lag<'_>>,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        let (rho, sigma, phi, psi) = (x[0], x[1], x[2], x[5]);
        let b = self.b(phi);
        if b.abs() < 1e-14 {
            return Err(ModelError::SingularSelfBalancing { phi, b });
        }
        let a_rho = self.a_rho(phi, sigma, rho);
        let (s, co) = super::sin_cos(phi);
        let a_sigma = -0.5 * self.c.theta_a * (2.0 * s * co) * a_rho;
        let (sp, cp) = super::sin_cos(psi);
        let ta = self.c.theta_a;
        dx[0] = a_rho / b;
        dx[1] = self.c_fn(phi, sigma, rho) + a_sigma / b;
        dx[2] = sigma;
        dx[3] = self.c.h * (cp + ta * s * sp) * rho;
        dx[4] = self.c.h * (sp - ta * s * cp) * rho;
        dx[5] = -self.c.theta_h * s * rho;
        Ok(())
    }

    fn outputs(&self, _t: f64, x: &[f64], _lag: Option<Lag<'_>>) -> Outputs {
        let phi = x[2];
        Outputs {
            beta: phi,
            m_c: self.c.s_t * self.c.spring.torque(phi),
        }
    }

    fn initial_state(&self, p: &Params) -> Vec<f64> {
        let i = &p.initial;
        vec![p.rho0() / p.h, i.sigma, i.phi, i.X, i.Y, i.psi]
    }
}
