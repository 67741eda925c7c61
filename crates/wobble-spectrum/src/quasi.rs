//! Scalar quasi-polynomials `D(λ) = P(λ) + Q(λ) e^{−λτ}` with real polynomials, deg Q ≤ deg P.

use crate::chain::NeutralChain;
use crate::error::{check_delay, check_finite, Result, SpectrumError};
use crate::neutral::NeutralDde;
use crate::poly::{horner, horner_d, Poly};
use faer::Mat;
use num_complex::Complex64;

/// The characteristic quasi-polynomial `D(λ) = P(λ) + Q(λ) e^{−λτ}` of a scalar linear
/// retarded (deg Q < deg P) or neutral (deg Q = deg P) delay equation with one delay.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiPolynomial {
    p: Poly,
    q: Poly,
    tau: f64,
}

impl QuasiPolynomial {
    /// Builds `P(λ) + Q(λ) e^{−λτ}`.
    ///
    /// ## Requirements
    /// `P` nonzero of degree ≥ 1, `deg Q ≤ deg P`, `τ` finite and ≥ 0.
    pub fn new(p: Poly, q: Poly, tau: f64) -> Result<Self> {
        check_delay(tau)?;
        if p.is_zero() || p.degree() == 0 {
            return Err(SpectrumError::ZeroPolynomial("P must have degree >= 1"));
        }
        if !q.is_zero() && q.degree() > p.degree() {
            return Err(SpectrumError::Advanced {
                deg_p: p.degree(),
                deg_q: q.degree(),
            });
        }
        Ok(Self { p, q, tau })
    }

    /// The skateboard form of thesis eq. (3.4.8):
    /// `D(λ) = (1 + c e^{−λτ}) λ² + b e^{−λτ} λ + k e^{−λτ} − g`,
    /// i.e. `P(λ) = λ² − g`, `Q(λ) = c λ² + b λ + k`.
    ///
    /// With the thesis's symbols `c = α_V θ_a d`, `b = (α_st² + α_V² θ_h) d + α_V θ_a p`,
    /// `k = (α_st² + α_V² θ_h) p`, `g = α_g²`.
    pub fn second_order(c: f64, b: f64, k: f64, g: f64, tau: f64) -> Result<Self> {
        check_finite("second-order coefficient", &[c, b, k, g])?;
        Self::new(Poly::new([-g, 0.0, 1.0])?, Poly::new([k, b, c])?, tau)
    }

    /// `P`.
    pub fn p(&self) -> &Poly {
        &self.p
    }

    /// `Q`.
    pub fn q(&self) -> &Poly {
        &self.q
    }

    /// The delay `τ`.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Neutral ratio `q_n / p_n` (coefficients of `λⁿ`, `n = deg P`); 0 for retarded forms.
    /// The difference operator is `1 + (q_n/p_n) e^{−λτ}`.
    pub fn neutral_ratio(&self) -> f64 {
        self.q.coeff(self.p.degree()) / self.p.leading()
    }

    /// The neutral chain of the difference operator `1 + (q_n/p_n) e^{−λτ}`.
    pub fn chain(&self) -> NeutralChain {
        NeutralChain::scalar(self.neutral_ratio(), self.tau)
    }

    /// `D(λ)`.
    pub fn eval(&self, lambda: Complex64) -> Complex64 {
        horner(self.p.coeffs(), lambda)
            + horner(self.q.coeffs(), lambda) * (-lambda * self.tau).exp()
    }

    /// `D(λ)` and `D′(λ) = P′(λ) + (Q′(λ) − τ Q(λ)) e^{−λτ}`.
    pub fn eval_with_derivative(&self, lambda: Complex64) -> (Complex64, Complex64) {
        let (p, dp) = horner_d(self.p.coeffs(), lambda);
        let (q, dq) = horner_d(self.q.coeffs(), lambda);
        let e = (-lambda * self.tau).exp();
        (p + q * e, dp + (dq - q * self.tau) * e)
    }

    /// `Σ|p_j||λ|^j + e^{−τ Re λ} Σ|q_j||λ|^j`: the size of the terms of `D(λ)`, against which
    /// residuals are measured (`|D(λ)| ≤ tol · scale(λ)`). Never below the smallest
    /// positive normal number, so `|D|/scale` is always defined.
    pub fn scale(&self, lambda: Complex64) -> f64 {
        let r = lambda.norm();
        (self.p.abs_scale(r) + (-lambda.re * self.tau).exp() * self.q.abs_scale(r))
            .max(f64::MIN_POSITIVE)
    }

    /// The quasi-polynomial of the shifted variable, `μ ↦ D(σ + μ)`, again of the form
    /// `P_σ(μ) + Q_σ(μ) e^{−μτ}` with `P_σ(μ) = P(σ+μ)`, `Q_σ(μ) = e^{−στ} Q(σ+μ)`.
    /// Its roots with `Re μ > 0` are the roots of `D` with `Re λ > σ`.
    pub fn shifted(&self, sigma: f64) -> Result<Self> {
        check_finite("shift", &[sigma])?;
        let e = (-sigma * self.tau).exp();
        let q = self.q.shifted(sigma);
        let q = Poly::new(q.coeffs().iter().map(|a| a * e).collect::<Vec<_>>())?;
        Ok(Self {
            p: self.p.shifted(sigma),
            q,
            tau: self.tau,
        })
    }

    /// The equivalent first-order neutral system `x′ = A x + B x(t−τ) + C x′(t−τ)` in
    /// companion form, `x = (y, y′, …, y⁽ⁿ⁻¹⁾)`, whose characteristic function is
    /// `det Δ(λ) = D(λ) / p_n`.
    pub fn to_neutral_dde(&self) -> Result<NeutralDde> {
        let n = self.p.degree();
        let lead = self.p.leading();
        let a = Mat::from_fn(n, n, |i, j| {
            if i + 1 < n {
                if j == i + 1 {
                    1.0
                } else {
                    0.0
                }
            } else {
                -self.p.coeff(j) / lead
            }
        });
        let b = Mat::from_fn(n, n, |i, j| {
            if i + 1 == n {
                -self.q.coeff(j) / lead
            } else {
                0.0
            }
        });
        let c = Mat::from_fn(n, n, |i, j| {
            if i + 1 == n && j + 1 == n {
                -self.q.coeff(n) / lead
            } else {
                0.0
            }
        });
        NeutralDde::new(a, b, c, self.tau)
    }
}
