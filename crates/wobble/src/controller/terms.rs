//! A linear law given as terms (issue 27): m_c(t) = Σ_k g_k s_k(t − τ_k), each term a gain
//! g_k, a signal s_k ∈ {φ, σ = φ̇} and a delay τ_k ≥ 0, with the transfer function
//! C(λ) = Σ_k g_k λ^{j_k} e^{−λτ_k} (j = 0 for φ, 1 for σ).
//!
//! PD with one delay is {p φ(t − τ), d σ(t − τ)}; with separate delays
//! {p φ(t − τ_P), d σ(t − τ_D)}; a human may add more (a second, slower position loop, a
//! velocity term without delay, …). A σ term with τ_k > 0 makes the skater neutral at τ_k
//! (the torque's rate reads σ̇(t − τ_k), [`super::law`]), φ terms keep it retarded there.
//!
//! # Acceleration feedback is refused, and why
//! Insperger, Milton & Stépán (J. R. Soc. Interface 10 (2013) 20120763) add the
//! acceleration σ̇ to the inverted pendulum's delayed PD law; the equation becomes neutral,
//! and well posed, because the pendulum's torque enters its acceleration directly. The
//! skater's torque enters through its *rate* as well (ν = β̇ = (dβ/dm) ṁ_c, (3.1.17)), so a
//! term g σ̇(t − τ) puts a λ³ e^{−λτ} term, coefficient α_V θ_a g, into
//! D(λ) = λ² − α_g² + (s + aλ) C(λ): a delayed power above the undelayed λ², an *advanced*
//! equation. Its roots satisfy e^{−λτ} ≈ −1/(α_V θ_a g λ) for large |λ|, so
//! Re λ ≈ ln(|α_V θ_a g| |λ|)/τ → +∞: infinitely many unstable roots, and the solver would
//! need σ̈(t − τ), which no method of steps provides. The signal is named
//! ([`Signal::SigmaDot`]) so that asking for it is answered with this reason.

use super::law::{Controller, LawError, Sensed, MAX_LAGS};
use crate::error::ParamError;
use num_complex::Complex64;
use std::fmt;
use std::str::FromStr;

/// The signal a term feeds back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Signal {
    /// The tilt φ \[rad\]: C gains g e^{−λτ}.
    Phi,
    /// The tilt rate σ = φ̇ [rad/s]: C gains g λ e^{−λτ}.
    Sigma,
    /// The tilt acceleration σ̇ [rad/s²]: named, and refused (module docs).
    SigmaDot,
}

impl Signal {
    /// Every signal a term may name.
    pub const ALL: [Signal; 3] = [Signal::Phi, Signal::Sigma, Signal::SigmaDot];

    /// Its name in every face (`phi`, `sigma`, `sigma_dot`).
    pub fn name(self) -> &'static str {
        match self {
            Signal::Phi => "phi",
            Signal::Sigma => "sigma",
            Signal::SigmaDot => "sigma_dot",
        }
    }

    /// The power j of λ it gives C: 0 (φ), 1 (σ), 2 (σ̇).
    pub fn power(self) -> usize {
        match self {
            Signal::Phi => 0,
            Signal::Sigma => 1,
            Signal::SigmaDot => 2,
        }
    }

    /// The gain's unit in the thesis's dimensionless torque (g = G/s_t): "1" or "s"; the
    /// faces' gains G in N m per unit of the signal have unit [`Signal::torque_gain_unit`].
    pub fn torque_gain_unit(self) -> &'static str {
        match self {
            Signal::Phi => "N m",
            Signal::Sigma => "N m s",
            Signal::SigmaDot => "N m s²",
        }
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Signal {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, ParamError> {
        Signal::ALL
            .into_iter()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| ParamError::Choice {
                field: "controller signal".into(),
                value: s.to_string(),
                allowed: "\"phi\" (the tilt φ) or \"sigma\" (its rate σ = φ̇)".into(),
            })
    }
}

/// One term g · s(t − τ) of a [`TermsLaw`], in the thesis's dimensionless torque
/// (g = G/s_t for a gain G in N m per unit of the signal, as p = P/s_t (3.3.3)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// The gain g (1 for φ, s for σ).
    pub gain: f64,
    /// The signal.
    pub signal: Signal,
    /// The delay τ ≥ 0 \[s\].
    pub delay: f64,
}

/// The largest delay a term may have \[s\] (a longer reflex is no skater's; the
/// simulation's history and the collocation grid grow with it).
pub const MAX_TERM_DELAY: f64 = 100.0;

/// The largest number of terms.
pub const MAX_TERMS: usize = 32;

/// A linear law m_c = Σ_k g_k s_k(t − τ_k) (module docs), validated.
///
/// ```
/// use wobble::controller::{Controller, Signal, Term, TermsLaw};
/// let law = TermsLaw::new(vec![
///     Term { gain: 0.5, signal: Signal::Phi, delay: 0.1 },
///     Term { gain: 0.2, signal: Signal::Sigma, delay: 0.3 },
/// ]).unwrap();
/// assert_eq!(law.lags(), vec![0.1, 0.3]);
/// let l = num_complex::Complex64::new(0.0, 2.0);
/// let c = 0.5 * (-l * 0.1).exp() + 0.2 * l * (-l * 0.3).exp();
/// assert!((law.transfer(l).0 - c).norm() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TermsLaw {
    terms: Vec<Term>,
    /// The distinct delays, ascending.
    lags: Vec<f64>,
    /// Per term, the index of its delay in `lags`.
    at: Vec<usize>,
}

impl TermsLaw {
    /// The law of `terms` (gains in the dimensionless torque).
    ///
    /// ## Errors
    /// One line naming the term: an empty list; more than [`MAX_TERMS`] terms or more than
    /// [`crate::controller::MAX_LAGS`] distinct delays; a gain not finite; a delay negative,
    /// not finite or above [`MAX_TERM_DELAY`]; the acceleration signal (module docs).
    pub fn new(terms: Vec<Term>) -> Result<TermsLaw, ParamError> {
        if terms.is_empty() {
            return Err(ParamError::OutOfRange {
                field: "controller".into(),
                value: 0.0,
                allowed: "at least one term (gain, signal, delay): an empty law is no control \
                          (use model constant-speed for the uncontrolled board)"
                    .into(),
            });
        }
        if terms.len() > MAX_TERMS {
            return Err(ParamError::OutOfRange {
                field: "controller".into(),
                value: terms.len() as f64,
                allowed: format!("at most {MAX_TERMS} terms"),
            });
        }
        for (k, t) in terms.iter().enumerate() {
            if !t.gain.is_finite() {
                return Err(ParamError::OutOfRange {
                    field: format!("controller term {k} gain"),
                    value: t.gain,
                    allowed: "a finite number".into(),
                });
            }
            if !(t.delay.is_finite() && (0.0..=MAX_TERM_DELAY).contains(&t.delay)) {
                return Err(ParamError::OutOfRange {
                    field: format!("controller term {k} delay"),
                    value: t.delay,
                    allowed: format!("finite, from 0 to {MAX_TERM_DELAY} s"),
                });
            }
            if t.signal == Signal::SigmaDot {
                return Err(ParamError::Choice {
                    field: format!("controller term {k} signal"),
                    value: t.signal.name().into(),
                    allowed: "\"phi\" or \"sigma\": acceleration feedback makes the skater's \
                              equation advanced (its torque enters through its rate ṁ_c, so \
                              g σ̇(t − τ) puts α_V θ_a g λ³ e^{−λτ} into D(λ): infinitely \
                              many roots with Re λ → +∞)"
                        .into(),
                });
            }
        }
        let mut lags: Vec<f64> = terms.iter().map(|t| t.delay).collect();
        lags.sort_by(f64::total_cmp);
        lags.dedup();
        if lags.len() > MAX_LAGS {
            return Err(ParamError::OutOfRange {
                field: "controller delays".into(),
                value: lags.len() as f64,
                allowed: format!("at most {MAX_LAGS} distinct delays"),
            });
        }
        let at = terms
            .iter()
            .map(|t| lags.iter().position(|&l| l == t.delay).unwrap_or(0))
            .collect();
        Ok(TermsLaw { terms, lags, at })
    }

    /// The law of terms whose gains G are in N m per unit of the signal (as P, D): each
    /// divided by s_t (g = G/s_t, (3.3.3); the same division as p = P/s_t, so the terms
    /// {P φ(t − τ), D σ(t − τ)} give the built-in law's p and d to the last bit).
    ///
    /// ## Errors
    /// s_t not finite and > 0, and those of [`TermsLaw::new`].
    pub fn from_torque_gains(terms: &[Term], s_t: f64) -> Result<TermsLaw, ParamError> {
        if !(s_t.is_finite() && s_t > 0.0) {
            return Err(ParamError::OutOfRange {
                field: "s_t".into(),
                value: s_t,
                allowed: "the control law m_c = M_c/s_t needs s_t > 0".into(),
            });
        }
        TermsLaw::new(
            terms
                .iter()
                .map(|t| Term {
                    gain: t.gain / s_t,
                    ..*t
                })
                .collect(),
        )
    }

    /// The terms, in the order given.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }
}

impl Controller for TermsLaw {
    fn describe(&self) -> String {
        use crate::fmt::num;
        let parts: Vec<String> = self
            .terms
            .iter()
            .map(|t| {
                format!(
                    "{} {}(t − {} s)",
                    num(t.gain),
                    match t.signal {
                        Signal::Phi => "φ",
                        Signal::Sigma => "σ",
                        Signal::SigmaDot => "σ̇",
                    },
                    num(t.delay)
                )
            })
            .collect();
        format!("the linear law m_c = {}", parts.join(" + "))
    }

    fn transfer(&self, lambda: Complex64) -> (Complex64, Complex64) {
        let (mut c, mut dc) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        for t in &self.terms {
            let e = (-lambda * t.delay).exp();
            let j = t.signal.power() as i32;
            let lj = lambda.powi(j);
            // d/dλ [g λ^j e^{−λτ}] = g (j λ^{j−1} − τ λ^j) e^{−λτ}
            let dlj = if j == 0 {
                Complex64::new(0.0, 0.0)
            } else {
                j as f64 * lambda.powi(j - 1)
            };
            c += t.gain * lj * e;
            dc += t.gain * (dlj - t.delay * lj) * e;
        }
        (c, dc)
    }

    fn quasi_polynomial(&self) -> Option<Vec<(Vec<f64>, f64)>> {
        Some(
            self.terms
                .iter()
                .map(|t| {
                    let mut c = vec![0.0; t.signal.power() + 1];
                    c[t.signal.power()] = t.gain;
                    (c, t.delay)
                })
                .collect(),
        )
    }

    fn lags(&self) -> Vec<f64> {
        self.lags.clone()
    }

    fn reads_rate(&self, i: usize) -> bool {
        self.terms
            .iter()
            .zip(&self.at)
            .any(|(t, &k)| k == i && t.signal == Signal::Sigma)
    }

    /// Σ g_k s_k in the order of the terms (the first term's product, then each further one
    /// added: {p φ, d σ} is p φ + d σ as (3.4.1) writes it).
    #[inline]
    fn torque(&self, _t: f64, at: &[Sensed]) -> Result<f64, LawError> {
        let value = |t: &Term, s: &Sensed| match t.signal {
            Signal::Phi => s.phi,
            _ => s.sigma,
        };
        let mut it = self.terms.iter().zip(&self.at);
        let Some((t0, &k0)) = it.next() else {
            return Ok(0.0);
        };
        let mut m = t0.gain * value(t0, &at[k0]);
        for (t, &k) in it {
            m += t.gain * value(t, &at[k]);
        }
        Ok(m)
    }

    /// m_c and ṁ_c = Σ g_k ṡ_k (φ̇ = σ, σ̇ from the lag), exact.
    #[inline]
    fn torque_and_rate(&self, t: f64, at: &[Sensed]) -> Result<(f64, f64), LawError> {
        let m = self.torque(t, at)?;
        let rate = |t: &Term, s: &Sensed| match t.signal {
            Signal::Phi => s.sigma,
            _ => s.sigma_dot,
        };
        let mut it = self.terms.iter().zip(&self.at);
        let Some((t0, &k0)) = it.next() else {
            return Ok((m, 0.0));
        };
        let mut dm = t0.gain * rate(t0, &at[k0]);
        for (t, &k) in it {
            dm += t.gain * rate(t, &at[k]);
        }
        Ok((m, dm))
    }
}
