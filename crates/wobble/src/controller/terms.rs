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

/// The step h of [`TermsLaw::linearisation`]'s central differences, 2⁻²⁰ ≈ 9.5·10⁻⁷ (in
/// rad and rad/s): a power of two, so that a linear law's gains come out exactly.
pub const LINEARISATION_STEP: f64 = 1.0 / 1_048_576.0;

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

    /// The linearisation of `law` about straight running (every sensed σ, φ zero) at t = 0:
    /// the terms law Σ_k (∂F/∂φ_k · φ(t − τ_k) + ∂F/∂σ_k · σ(t − τ_k)) over the law's lags,
    /// each partial by the central difference (F(+h) − F(−h))/2h with
    /// h = [`LINEARISATION_STEP`] = 2⁻²⁰ in that one input. For a law that is linear in
    /// the sensed states the partials are its gains as it computes them, bit for bit: h is
    /// a power of two, so scaling by it commutes with rounding (F(h) = fl(g)·h, also after
    /// a division M_c/s_t), F(−h) = −F(h), and a term whose input is 0 adds 0 — a Python
    /// law written as P φ(t − τ) + D σ(t − τ) linearises to p = P/s_t, d = D/s_t; for a
    /// smooth nonlinear law the error is h²/6 · F‴ ≈ 1.5·10⁻¹³ F‴. A partial that is 0 gives
    /// no term. What the basin maps and ensembles use for the linear verdict of a law that
    /// has no transfer function of its own (a Python callable). A law that changes with t
    /// has no transfer function: its linearisation at t = 0 is what this gives.
    ///
    /// ## Errors
    /// One line naming `controller`: the law's own error; a law without lags; a torque at
    /// straight running F(0, 0, …) ≠ 0 (straight running is then no equilibrium, so there is
    /// nothing to linearise about); every partial 0 (a law without feedback).
    pub fn linearisation(law: &dyn Controller) -> Result<TermsLaw, ParamError> {
        let refuse = |why: String| ParamError::Choice {
            field: "controller".into(),
            value: law.describe(),
            allowed: why,
        };
        let lags = law.lags();
        if lags.is_empty() || lags.len() > MAX_LAGS {
            return Err(refuse(format!(
                "a law of 1 to {MAX_LAGS} lagged states to linearise ({} lags)",
                lags.len()
            )));
        }
        let zero = Sensed {
            sigma: 0.0,
            phi: 0.0,
            sigma_dot: f64::NAN,
        };
        let mut at = [zero; MAX_LAGS];
        let n = lags.len();
        let f = |at: &[Sensed]| law.torque(0.0, at).map_err(|e| refuse(e.to_string()));
        let m0 = f(&at[..n])?;
        if m0 != 0.0 {
            return Err(refuse(format!(
                "a torque of 0 at straight running (every sensed σ, φ zero), so that straight \
                 running is an equilibrium to linearise about; F(0, 0, …) = {} (m_c = M_c/s_t)",
                crate::fmt::num(m0)
            )));
        }
        let h = LINEARISATION_STEP;
        let mut terms = Vec::new();
        for (k, &delay) in lags.iter().enumerate() {
            for signal in [Signal::Phi, Signal::Sigma] {
                let mut slope = |x: f64| -> Result<f64, ParamError> {
                    at[k] = match signal {
                        Signal::Phi => Sensed { phi: x, ..zero },
                        _ => Sensed { sigma: x, ..zero },
                    };
                    let v = f(&at[..n]);
                    at[k] = zero;
                    v
                };
                let (up, down) = (slope(h)?, slope(-h)?);
                let gain = (up - down) / (2.0 * h);
                if !gain.is_finite() {
                    return Err(refuse(format!(
                        "a law with finite partial derivatives at straight running; \
                         ∂F/∂{}(t − {} s) = {}",
                        signal.name(),
                        crate::fmt::num(delay),
                        crate::fmt::num(gain)
                    )));
                }
                if gain != 0.0 {
                    terms.push(Term {
                        gain,
                        signal,
                        delay,
                    });
                }
            }
        }
        if terms.is_empty() {
            return Err(refuse(
                "a law that feeds back φ or σ: every partial derivative at straight running \
                 is 0"
                    .into(),
            ));
        }
        TermsLaw::new(terms)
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

/// The command line's and the parameter file's form of a terms law, declared once
/// ([`TERMS`]): the faces take the key, the value's shape and the help from here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TermsDecl {
    /// The command line's repeated argument (`--term`).
    pub key: &'static str,
    /// The array of the parameter file's `[controller]` table (`terms`).
    pub toml_key: &'static str,
    /// The shape of one value (`GAIN,SIGNAL,DELAY`).
    pub value_name: &'static str,
    /// What it is, for `--help` and the docs.
    pub doc: &'static str,
}

/// The terms law's declaration: `--term GAIN,SIGNAL,DELAY` (repeated) and
/// `[controller] terms = [{ gain = …, signal = "phi", delay = … }, …]`, gains G in N m per
/// unit of the signal (as P, D), taken by the analyses of
/// [`crate::capability::takes_user_law`] on the command line: stability, simulate, basin
/// and ensemble ([`crate::capability::user_law_entries`]).
pub const TERMS: TermsDecl = TermsDecl {
    key: "term",
    toml_key: "terms",
    value_name: "GAIN,SIGNAL,DELAY",
    doc: "One term of a linear control law M_c = Σ GAIN · SIGNAL(t − DELAY) in place of the \
          parameters' PD law (repeatable, at most 32 terms and 8 distinct delays): SIGNAL phi \
          (GAIN in N m/rad, as P) or sigma (φ̇, GAIN in N m s/rad, as D), DELAY ≥ 0 s; \
          `--term 50,phi,0.294 --term 20,sigma,0.294` is Table E.1's PD law. The delayed, \
          undamped skater; P, D and tau are then not used. A parameter file gives the same \
          as `terms = [{ gain = 50, signal = \"phi\", delay = 0.294 }, …]` under [controller]; \
          --term replaces the file's terms",
};

/// The torque of terms whose gains G are in N m per unit of the signal (as the faces take
/// them, [`TERMS`]), in the thesis's symbols: `M_c = 50 φ(t − 0.1 s) + 20 σ(t − 0.294 s)`
/// (a negative gain subtracts; a delay 0 reads `φ(t)`). What a figure's title says a run's
/// law was.
///
/// ```
/// use wobble::controller::{torque_terms_text, Signal, Term};
/// let t = |gain, signal, delay| Term { gain, signal, delay };
/// assert_eq!(
///     torque_terms_text(&[t(50.0, Signal::Phi, 0.1), t(-2.5, Signal::Sigma, 0.0)]),
///     "M_c = 50 φ(t − 0.1 s) − 2.5 σ(t)"
/// );
/// ```
pub fn torque_terms_text(terms: &[Term]) -> String {
    use crate::fmt::num;
    let mut s = String::from("M_c =");
    for (k, t) in terms.iter().enumerate() {
        let sign = match (k, t.gain.is_sign_negative()) {
            (0, false) => " ",
            (0, true) => " −",
            (_, false) => " + ",
            (_, true) => " − ",
        };
        let at = if t.delay == 0.0 {
            "(t)".to_string()
        } else {
            format!("(t − {} s)", num(t.delay))
        };
        let symbol = match t.signal {
            Signal::Phi => "φ",
            Signal::Sigma => "σ",
            Signal::SigmaDot => "σ̇",
        };
        s.push_str(&format!("{sign}{} {symbol}{at}", num(t.gain.abs())));
    }
    s
}

impl Term {
    /// Term `k` of the command line's `GAIN,SIGNAL,DELAY` ([`TERMS`]), the gain in N m per
    /// unit of the signal, checked as [`TermsLaw::new`] checks it.
    ///
    /// ```
    /// use wobble::controller::{Signal, Term};
    /// let t = Term::parse("50, phi, 0.1", 0).unwrap();
    /// assert_eq!((t.gain, t.signal, t.delay), (50.0, Signal::Phi, 0.1));
    /// let e = Term::parse("50,psi,0.1", 1).unwrap_err().to_string();
    /// assert!(e.starts_with("controller term 1 signal = \"psi\""), "{e}");
    /// ```
    ///
    /// ## Errors
    /// One line naming `controller term k` (its gain, signal or delay): not three parts, a
    /// gain or delay that is not a number, an unknown signal, and what [`TermsLaw::new`]
    /// refuses of one term.
    pub fn parse(text: &str, k: usize) -> Result<Term, ParamError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        let [gain, signal, delay] = parts[..] else {
            return Err(ParamError::Choice {
                field: format!("controller term {k}"),
                value: text.to_string(),
                allowed: format!(
                    "{}: three parts, e.g. 50,phi,0.1 (SIGNAL phi or sigma, DELAY in s)",
                    TERMS.value_name
                ),
            });
        };
        let number = |what: &str, s: &str| {
            crate::params::parse_number(s).ok_or_else(|| ParamError::Choice {
                field: format!("controller term {k} {what}"),
                value: s.to_string(),
                allowed: "a number".into(),
            })
        };
        let term = Term {
            gain: number("gain", gain)?,
            signal: parse_signal(signal, k)?,
            delay: number("delay", delay)?,
        };
        check_one(&term, k)?;
        Ok(term)
    }
}

/// The signal of term `k`, its error naming the term.
fn parse_signal(s: &str, k: usize) -> Result<Signal, ParamError> {
    s.parse().map_err(|e: ParamError| match e {
        ParamError::Choice { value, allowed, .. } => ParamError::Choice {
            field: format!("controller term {k} signal"),
            value,
            allowed,
        },
        e => e,
    })
}

/// What [`TermsLaw::new`] refuses of term `k` alone (its gain, its delay, its signal).
fn check_one(term: &Term, k: usize) -> Result<(), ParamError> {
    match TermsLaw::new(vec![*term]) {
        Ok(_) => Ok(()),
        Err(e) => Err(rename_term(e, k)),
    }
}

/// An error of a one-term law about "term 0", renamed to term `k`.
fn rename_term(e: ParamError, k: usize) -> ParamError {
    let name = |f: String| f.replacen("controller term 0", &format!("controller term {k}"), 1);
    match e {
        ParamError::OutOfRange {
            field,
            value,
            allowed,
        } => ParamError::OutOfRange {
            field: name(field),
            value,
            allowed,
        },
        ParamError::Choice {
            field,
            value,
            allowed,
        } => ParamError::Choice {
            field: name(field),
            value,
            allowed,
        },
        e => e,
    }
}

/// The terms of a parameter file's `[controller]` table (`terms`, [`TERMS`]), `None` when it
/// has none: an array of tables `{ gain = G, signal = "phi" | "sigma", delay = τ }`, gains
/// in N m per unit of the signal. The rest of the file is [`crate::Params::apply_toml`]'s
/// (which leaves `terms` to this).
///
/// ## Errors
/// One line naming the entry and its line: not an array of tables, a key other than gain,
/// signal, delay or one of them missing, a value of the wrong type, more than
/// [`MAX_TERMS`] terms, and what [`Term::parse`] refuses of each.
pub fn terms_in_toml(text: &str) -> Result<Option<Vec<Term>>, ParamError> {
    let Ok(table) = text.parse::<toml::Table>() else {
        // the syntax error is the parameters' reader's to report, with its line
        return Ok(None);
    };
    let Some(list) = table
        .get("controller")
        .and_then(|c| c.as_table())
        .and_then(|c| c.get(TERMS.toml_key))
    else {
        return Ok(None);
    };
    let line = crate::params::toml_key_line(text, TERMS.toml_key, Some("controller"));
    let wrong = |field: String, expected: &str, found: &str| ParamError::WrongType {
        field,
        expected: expected.into(),
        found: found.into(),
        line,
    };
    let items = list.as_array().ok_or_else(|| {
        wrong(
            "controller.terms".into(),
            "an array of tables [{ gain = …, signal = \"phi\", delay = … }, …]",
            list.type_str(),
        )
    })?;
    if items.len() > MAX_TERMS {
        return Err(ParamError::OutOfRange {
            field: "controller.terms".into(),
            value: items.len() as f64,
            allowed: format!("at most {MAX_TERMS} terms"),
        });
    }
    let mut out = Vec::with_capacity(items.len());
    for (k, item) in items.iter().enumerate() {
        let t = item.as_table().ok_or_else(|| {
            wrong(
                format!("controller.terms[{k}]"),
                "a table { gain = …, signal = \"phi\" or \"sigma\", delay = … }",
                item.type_str(),
            )
        })?;
        if let Some(extra) = t
            .keys()
            .find(|k| !["gain", "signal", "delay"].contains(&k.as_str()))
        {
            return Err(ParamError::UnknownKey {
                key: format!("controller.terms[{k}].{extra}"),
                suggestion: None,
                line,
            });
        }
        let number = |key: &str| -> Result<f64, ParamError> {
            let v = t.get(key).ok_or_else(|| {
                wrong(
                    format!("controller.terms[{k}].{key}"),
                    "a number",
                    "nothing",
                )
            })?;
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .ok_or_else(|| {
                    wrong(
                        format!("controller.terms[{k}].{key}"),
                        "a number",
                        v.type_str(),
                    )
                })
        };
        let signal = t.get("signal").ok_or_else(|| {
            wrong(
                format!("controller.terms[{k}].signal"),
                "\"phi\" or \"sigma\"",
                "nothing",
            )
        })?;
        let signal = signal.as_str().ok_or_else(|| {
            wrong(
                format!("controller.terms[{k}].signal"),
                "\"phi\" or \"sigma\"",
                signal.type_str(),
            )
        })?;
        let term = Term {
            gain: number("gain")?,
            signal: parse_signal(signal, k)?,
            delay: number("delay")?,
        };
        check_one(&term, k)?;
        out.push(term);
    }
    Ok(Some(out))
}
