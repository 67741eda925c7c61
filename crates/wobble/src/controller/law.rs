//! The [`Controller`] trait: one definition of a control law gives both the nonlinear torque
//! m_c(t) = F(t, lagged states) that a simulation integrates and the transfer function
//! C(λ) = m̂_c/φ̂ of its linearisation about straight running, which every linear analysis
//! feeds into the plant (issue 27's factorisation of (3.4.8), App. E),
//!
//! D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ) · C(λ).
//!
//! # Why this factorisation holds for any law
//! Linearising (3.1.18a) about straight running (φ = σ = β = m_c = 0) gives
//! σ̇ = α_g² φ − α_V² θ_h β − α_st² m_c − α_V θ_a ν with β = S⁻¹(m_c) ≈ m_c (S′(0) = 1 for both
//! spring laws, (3.1.16)) and ν = β̇ ≈ ṁ_c (3.1.17): φ̈ = α_g² φ − (α_st² + α_V² θ_h) m_c −
//! α_V θ_a ṁ_c. In Laplace form with m̂_c = C(λ) φ̂ this is λ² − α_g² + (s + aλ) C(λ) = 0,
//! s = α_st² + α_V² θ_h, a = α_V θ_a: the plant does not care how m_c is made, only the
//! linear part of the law enters, through C. PD with one delay, C = (p + dλ) e^{−λτ},
//! expands to (3.4.8)'s k = s p, b = s d + a p, c = a d ([`super::ControlLaw`],
//! [`crate::linear::delayed_coefficients`]).
//!
//! # Units
//! Everything is the thesis's dimensionless torque m_c = M_c/s_t (3.1.14): a law returns
//! m_c, its C is m̂_c/φ̂ (gains p = P/s_t, d = D/s_t, (3.3.3)). A law written in N m
//! divides by s_t (the terms law's [`super::TermsLaw::from_torque_gains`] does).
//!
//! # What the nonlinear side needs
//! The undamped board's equation reads the torque's rate ṁ_c through ν = β̇ = (dβ/dm) ṁ_c
//! (3.1.17); for a delayed law ṁ_c contains σ̇(t − τ_k), which makes the skater *neutral*
//! (as (3.4.3) is). So a law gives the lags it reads, whether it reads σ̇ at each (a
//! neutral lag), the torque from the sensed states, and its rate
//! ([`Controller::torque_and_rate`]; by default a central difference along the lagged
//! motion, which needs only [`Controller::torque`]).

use num_complex::Complex64;
use std::fmt;
use std::sync::Arc;

/// The skater's motion as a law senses it at one lag τ_k: σ, φ at t − τ_k and σ̇ there
/// (φ̇ = σ). `sigma_dot` is NaN at a lag the law does not read it at
/// ([`Controller::reads_rate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed {
    /// σ(t − τ_k) = φ̇(t − τ_k) [rad/s].
    pub sigma: f64,
    /// φ(t − τ_k) \[rad\].
    pub phi: f64,
    /// σ̇(t − τ_k) [rad/s²] (NaN where not read).
    pub sigma_dot: f64,
}

/// Why a law could not give its torque: one line, with the time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("controller at t = {}: {message}", crate::fmt::num(*t))]
pub struct LawError {
    /// The time \[s\].
    pub t: f64,
    /// What went wrong (a user law's own words, or a non-finite torque).
    pub message: String,
}

/// A control law m_c(t) = F(t, σ(t − τ_k), φ(t − τ_k)) of the skater (module docs): its
/// lags, its nonlinear torque and its transfer function C(λ) = m̂_c/φ̂, in the thesis's
/// dimensionless torque m_c = M_c/s_t.
///
/// Implemented by the built-in [`super::ControlLaw`] (PD through one delay or separate
/// τ_P, τ_D; its distributed delays are filters with states of their own and are integrated
/// by the model itself, [`Controller::lags`] empty) and by [`super::TermsLaw`]
/// (m_c = Σ g_k s_k(t − τ_k)); `crates/wobble/examples/own_controller.rs` writes one.
pub trait Controller: Send + Sync + fmt::Debug {
    /// What the law is, in words, for reports.
    fn describe(&self) -> String;

    /// C(λ) = m̂_c/φ̂ and C′(λ) of the law linearised about φ = σ = 0.
    fn transfer(&self, lambda: Complex64) -> (Complex64, Complex64);

    /// C(λ) as a quasi-polynomial Σ_k c_k(λ) e^{−λτ_k}, each c_k's coefficients ascending
    /// with its delay τ_k ≥ 0, when it is one (the linear analyses then use
    /// `wobble_spectrum::MultiQuasiPolynomial`: collocation roots and the argument-principle
    /// count); `None` for a law with a rational or other factor.
    fn quasi_polynomial(&self) -> Option<Vec<(Vec<f64>, f64)>> {
        None
    }

    /// The lags τ_1 … τ_m ≥ 0 the torque reads, distinct and ascending (a lag 0 reads the
    /// present state). Empty when the torque is not a function of lagged states (the
    /// built-in distributed delays).
    fn lags(&self) -> Vec<f64>;

    /// Whether the torque's rate reads σ̇ at lag `i` (then the lag is neutral and its
    /// breakpoints do not smooth out). Default: every lag.
    fn reads_rate(&self, i: usize) -> bool {
        let _ = i;
        true
    }

    /// The torque m_c at time t from the sensed states at each lag (`at[k]` at
    /// t − [`Controller::lags`]`[k]`).
    fn torque(&self, t: f64, at: &[Sensed]) -> Result<f64, LawError>;

    /// m_c and its rate ṁ_c = ∂F/∂t + Σ_k (∂F/∂σ_k σ̇_k + ∂F/∂φ_k σ_k). The default is the
    /// central difference along the lagged motion, (F(t + h, s + h ṡ) − F(t − h, s − h ṡ))/2h
    /// with h = 1e-6 (1 + |t|) (truncation error O(h²) times F‴, about 1e-12 for a smooth
    /// law), three calls of [`Controller::torque`]; a law that knows its rate overrides it.
    fn torque_and_rate(&self, t: f64, at: &[Sensed]) -> Result<(f64, f64), LawError> {
        let m = self.torque(t, at)?;
        let h = 1e-6 * (1.0 + t.abs());
        let mut buf = [Sensed {
            sigma: 0.0,
            phi: 0.0,
            sigma_dot: f64::NAN,
        }; MAX_LAGS];
        let n = at.len().min(MAX_LAGS);
        let mut shifted = |sign: f64| -> Result<f64, LawError> {
            for (b, s) in buf.iter_mut().zip(&at[..n]) {
                let ds = if s.sigma_dot.is_finite() {
                    s.sigma_dot
                } else {
                    0.0
                };
                *b = Sensed {
                    sigma: s.sigma + sign * h * ds,
                    phi: s.phi + sign * h * s.sigma,
                    sigma_dot: s.sigma_dot,
                };
            }
            self.torque(t + sign * h, &buf[..n])
        };
        let (up, down) = (shifted(1.0)?, shifted(-1.0)?);
        Ok((m, (up - down) / (2.0 * h)))
    }
}

/// A law shared by the model, its simulation and the faces.
pub type SharedController = Arc<dyn Controller>;

/// A user law held by an analysis's options ([`crate::basin::BasinOptions::law`],
/// [`crate::noise::EnsembleOptions::law`]): two options are equal when they hold the same
/// law (the same allocation), as a law is code, not data.
#[derive(Clone)]
pub struct LawRef(pub SharedController);

impl PartialEq for LawRef {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::addr_eq(Arc::as_ptr(&self.0), Arc::as_ptr(&other.0))
    }
}

impl fmt::Debug for LawRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "LawRef({})", self.0.describe())
    }
}

impl From<SharedController> for LawRef {
    fn from(law: SharedController) -> Self {
        LawRef(law)
    }
}

/// The most lags a law may read (each is a delay of the simulation's solver).
pub const MAX_LAGS: usize = 8;

impl Controller for super::ControlLaw {
    fn describe(&self) -> String {
        super::ControlLaw::describe(self)
    }

    fn transfer(&self, lambda: Complex64) -> (Complex64, Complex64) {
        super::ControlLaw::transfer(self, lambda)
    }

    /// (p + dλ) e^{−λτ}, or p e^{−λτ_P} + d λ e^{−λτ_D}; `None` for a distributed delay (a
    /// rational or sinh factor, [`crate::linear::distributed`]).
    fn quasi_polynomial(&self) -> Option<Vec<(Vec<f64>, f64)>> {
        match self.delay {
            super::Delay::Fixed { tau } => Some(vec![(vec![self.p, self.d], tau)]),
            super::Delay::Separate { tau_p, tau_d } => {
                Some(vec![(vec![self.p], tau_p), (vec![0.0, self.d], tau_d)])
            }
            _ => None,
        }
    }

    /// \[τ\], or the distinct ones of τ_P, τ_D ascending; empty for a distributed delay, whose
    /// torque is the state of a filter ([`super::ControlLaw::extra_states`]).
    fn lags(&self) -> Vec<f64> {
        match self.delay {
            super::Delay::Fixed { tau } => vec![tau],
            super::Delay::Separate { tau_p, tau_d } if tau_p == tau_d => vec![tau_p],
            super::Delay::Separate { tau_p, tau_d } => vec![tau_p.min(tau_d), tau_p.max(tau_d)],
            _ => Vec::new(),
        }
    }

    /// The lag of the σ feedback (τ or τ_D).
    fn reads_rate(&self, i: usize) -> bool {
        match self.delay {
            super::Delay::Separate { tau_p, tau_d } if tau_p != tau_d => {
                (i == 1) == (tau_d > tau_p)
            }
            _ => true,
        }
    }

    /// sat(p dz(φ(t − τ_P)) + d σ(t − τ_D)) ([`super::ControlLaw::input`],
    /// [`super::ControlLaw::limit`]).
    fn torque(&self, t: f64, at: &[Sensed]) -> Result<f64, LawError> {
        self.torque_and_rate(t, at).map(|(m, _)| m)
    }

    /// The torque above and its rate sat′ · (p dz′(φ_P) σ_P + d σ̇_D), the products the
    /// model integrates.
    fn torque_and_rate(&self, t: f64, at: &[Sensed]) -> Result<(f64, f64), LawError> {
        let (ip, id) = match (self.delay, at.len()) {
            (super::Delay::Separate { tau_p, tau_d }, 2) if tau_p < tau_d => (0, 1),
            (super::Delay::Separate { .. }, 2) => (1, 0),
            (super::Delay::Fixed { .. } | super::Delay::Separate { .. }, 1) => (0, 0),
            _ => {
                return Err(LawError {
                    t,
                    message: format!(
                        "{}: its torque is not a function of {} lagged states",
                        self.describe(),
                        at.len()
                    ),
                })
            }
        };
        let (sp, sd) = (at[ip], at[id]);
        let (_, slope) = self.dead_zone(sp.phi);
        let u = self.input(sp.phi, sd.sigma);
        let du = self.p * slope * sp.sigma + self.d * sd.sigma_dot;
        Ok(self.limit(u, du))
    }
}

/// Refuse parameters that a user law cannot go with, naming the key: damped trucks (the
/// factorisation and the model with a user law are derived for the undamped board), and
/// the built-in law's own keys beyond P, D, tau (tau_P, tau_D, kernel, kernel_order,
/// window, M_max, saturation, phi_0), which a user law replaces — P, D and tau are simply
/// not used.
pub fn user_law_params(p: &crate::Params) -> Result<(), crate::error::ParamError> {
    use crate::error::ParamError;
    if p.c_t != 0.0 {
        return Err(ParamError::OutOfRange {
            field: "c_t".into(),
            value: p.c_t,
            allowed: "a user control law is derived for the undamped board only: c_t must be 0"
                .into(),
        });
    }
    let replaced = |field: &str, value: f64| -> Result<(), ParamError> {
        Err(ParamError::OutOfRange {
            field: field.into(),
            value,
            allowed: format!(
                "a user control law replaces the built-in PD law and its {field}: leave \
                 {field} out (build the delays, limits or kernel into the law)"
            ),
        })
    };
    for (field, v) in [
        ("tau_P", p.tau_P),
        ("tau_D", p.tau_D),
        ("kernel_order", p.kernel_order),
        ("window", p.window),
        ("M_max", p.M_max),
        ("phi_0", p.phi_0),
    ] {
        if let Some(v) = v {
            return replaced(field, v);
        }
    }
    if p.kernel != super::Kernel::Fixed {
        return Err(ParamError::Choice {
            field: "kernel".into(),
            value: p.kernel.to_string(),
            allowed: "a user control law replaces the built-in PD law and its kernel: leave \
                      kernel out"
                .into(),
        });
    }
    Ok(())
}
