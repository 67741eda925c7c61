//! The linear stability of the skater with a user control law
//! ([`crate::controller::Controller`]): the plant of (3.4.8) fed by the law's C(λ),
//!
//! D(λ) = λ² − α_g² + (s + aλ) C(λ), s = α_st² + α_V² θ_h, a = α_V θ_a
//!
//! ([`crate::controller`]'s derivation of why any law enters only through C). For a law
//! whose C is a quasi-polynomial Σ_k c_k(λ) e^{−λτ_k} ([`Controller::quasi_polynomial`],
//! e.g. [`crate::controller::TermsLaw`]) D is one too,
//! D = (λ² − g) + Σ_k (s + aλ) c_k(λ) e^{−λτ_k}, terms at equal delays summed: neutral at
//! each τ_k > 0 where c_k has a λ term (the σ feedback), retarded elsewhere, advanced — and
//! refused by [`MultiQuasiPolynomial::new`] — if a delayed c_k had a λ² term.
//!
//! # Roots and count
//! As with separate delays ([`super::two_delays`]): the collocated generator over the
//! longest delay with the lags interpolated, Newton-refined on D
//! ([`Pseudospectral::spectrum_multi`]), the certified rightmost root
//! ([`MultiQuasiPolynomial::rightmost_root`]) leading, and the unstable count independent of
//! both by the argument principle on a half-disc of proven radius
//! ([`MultiQuasiPolynomial::count_unstable`]); the verdict from the count and the roots'
//! type. An unstable difference operator (the neutral chain right of the axis) is
//! essentially unstable whatever the finite roots do. The closed forms of §3.4 solve the
//! PD law's (3.4.8) and are not reported.

use super::{delayed_report, essentially_unstable, finite_roots, Characteristic};
use super::{two_delays::skater_plant, Stability, StabilityError};
use crate::controller::{Controller, Signal, Term, TermsLaw};
use crate::error::ParamError;
use crate::model::ModelKind;
use crate::params::Params;
use wobble_spectrum::{MultiQuasiPolynomial, Poly, Pseudospectral, PseudospectralOptions};

/// D(λ) of the skater at `p` (its plant; P, D and τ of `p` are not used) with the law
/// `law` (module docs) as a quasi-polynomial.
///
/// ## Errors
/// A model other than the undamped delayed skater's parameters
/// ([`crate::controller::user_law_params`]); s_t ≤ 0; a law without a quasi-polynomial C
/// (naming it); an advanced D (a delayed λ² term in C).
pub fn law_quasi_polynomial(
    p: &Params,
    law: &dyn Controller,
) -> Result<MultiQuasiPolynomial, StabilityError> {
    crate::controller::user_law_params(p)?;
    let (plant, _, _) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    let Some(terms) = law.quasi_polynomial() else {
        return Err(StabilityError::Param(ParamError::Choice {
            field: "controller".into(),
            value: law.describe(),
            allowed: "a law whose transfer function is a quasi-polynomial Σ c_k(λ) e^{−λτ_k} \
                      (a terms law, PD with one or two delays); a distributed delay is \
                      analysed from the parameters' kernel"
                .into(),
        }));
    };
    let mut all = vec![(Poly::new([-plant.g, 0.0, 1.0])?, 0.0)];
    for (c, tau) in terms {
        // (s + aλ) c(λ), coefficients ascending
        let mut q = vec![0.0; c.len() + 1];
        for (j, &cj) in c.iter().enumerate() {
            q[j] += plant.s * cj;
            q[j + 1] += plant.a * cj;
        }
        all.push((Poly::new(q)?, tau));
    }
    Ok(MultiQuasiPolynomial::new(all)?)
}

/// The linear stability of straight running of the delayed skater at `p` with the user law
/// `law` (module docs): verdict, rightmost roots, unstable count, the neutral chain. No
/// critical values (they are closed forms of the PD law) and no delay margins.
///
/// ```
/// use wobble::controller::{Signal, Term, TermsLaw};
/// use wobble::linear::law::stability_with;
/// let p = wobble::cases::get("E.1").unwrap().params;
/// let pd = TermsLaw::from_torque_gains(&[
///     Term { gain: p.P, signal: Signal::Phi, delay: p.tau },
///     Term { gain: p.D, signal: Signal::Sigma, delay: p.tau },
/// ], p.s_t).unwrap();
/// let s = stability_with(&p, &pd).unwrap();
/// let builtin = wobble::linear::stability(wobble::ModelKind::DelayedPd, &p).unwrap();
/// assert_eq!(s.verdict, builtin.verdict);
/// assert_eq!(s.unstable_root_count, builtin.unstable_root_count);
/// ```
///
/// ## Errors
/// Invalid parameters; those of [`law_quasi_polynomial`]; a failure of the root finder or
/// the count.
pub fn stability_with(p: &Params, law: &dyn Controller) -> Result<Stability, StabilityError> {
    p.validate()?;
    let d = law_quasi_polynomial(p, law)?;
    let (plant, _, _) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    let neutral_tau = d
        .terms()
        .iter()
        .filter(|t| t.delay > 0.0 && t.poly.degree() == d.degree())
        .map(|t| t.delay)
        .fold(0.0, f64::max);
    let characteristic = Characteristic::Law {
        g: plant.g,
        s: plant.s,
        a: plant.a,
        law: law.describe(),
        terms: law.quasi_polynomial().unwrap_or_default(),
        tau: neutral_tau,
        neutral: d.is_neutral(),
    };
    let chain = d.chain();
    let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
    let spectrum = ps.spectrum_multi(&d);
    let roots = finite_roots(&spectrum);
    let note = format!(
        "controller: {}; D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ)·C(λ); the \
         parameters' P, D and tau are not used, and the closed forms of §3.4 (critical \
         values, delay margins) are those of the PD law, not reported",
        law.describe()
    );
    if !chain.difference_operator_stable {
        let mut s = essentially_unstable(roots, characteristic, chain, Vec::new());
        s.notes.push(note);
        return Ok(s);
    }
    spectrum?;
    let best = d.rightmost_root(None).ok().and_then(|b| b.root);
    let count = d.count_unstable()?;
    // D(0) = −g + s C(0) < 0 forces a real positive root (D(λ) → +∞ as λ → +∞)
    let c0 = law.transfer(num_complex::Complex64::new(0.0, 0.0)).0.re;
    let real_root_forced = plant.s * c0 - plant.g < 0.0;
    let mut s = delayed_report(
        roots,
        best.map(|r| r.value),
        count,
        real_root_forced,
        characteristic,
        chain,
        Vec::new(),
    );
    s.model = ModelKind::DelayedPd;
    s.notes.push(note);
    Ok(s)
}

/// The parameters `p` with the PD law that the terms `terms` (gains in N m per unit of
/// the signal) are, if they are one: one φ term and one σ term, both delays > 0 — P and D
/// their gains, and tau their delay when it is one, else tau_P and tau_D (tau kept).
/// `None` for any other law.
pub fn pd_law_of(p: &Params, terms: &[Term]) -> Option<Params> {
    let [a, b] = terms else {
        return None;
    };
    let (phi, sigma) = match (a.signal, b.signal) {
        (Signal::Phi, Signal::Sigma) => (a, b),
        (Signal::Sigma, Signal::Phi) => (b, a),
        _ => return None,
    };
    if !(phi.delay > 0.0 && sigma.delay > 0.0) {
        return None;
    }
    let mut q = *p;
    q.P = phi.gain;
    q.D = sigma.gain;
    if phi.delay == sigma.delay {
        q.tau = phi.delay;
        (q.tau_P, q.tau_D) = (None, None);
    } else {
        (q.tau_P, q.tau_D) = (Some(phi.delay), Some(sigma.delay));
    }
    q.validate().ok().map(|()| q)
}

/// The linear stability of the delayed skater at `p` with the terms law `terms` (gains in
/// N m per unit of the signal, [`TermsLaw::from_torque_gains`]) — what every face reports
/// for a terms law. A law that is the PD law ([`pd_law_of`]: one φ and one σ term, at one
/// delay or two) is the parameters' PD law with those gains and delays, and gets its
/// report bit for bit (closed forms and delay margins included), with a note saying so;
/// any other law is [`stability_with`].
///
/// ```
/// use wobble::controller::{Signal, Term};
/// use wobble::linear::law::stability_of_terms;
/// let p = wobble::cases::get("E.1").unwrap().params;
/// let t = |gain, signal, delay| Term { gain, signal, delay };
/// let s = stability_of_terms(&p, &[t(p.P, Signal::Phi, p.tau), t(p.D, Signal::Sigma, p.tau)]).unwrap();
/// let builtin = wobble::linear::stability(wobble::ModelKind::DelayedPd, &p).unwrap();
/// assert_eq!(s.rightmost_roots, builtin.rightmost_roots);
/// ```
///
/// ## Errors
/// Those of [`crate::controller::user_law_params`], [`TermsLaw::from_torque_gains`] and
/// [`stability_with`] (or [`super::stability`] for the PD law).
pub fn stability_of_terms(p: &Params, terms: &[Term]) -> Result<Stability, StabilityError> {
    crate::controller::user_law_params(p)?;
    let law = TermsLaw::from_torque_gains(terms, p.s_t)?;
    let Some(q) = pd_law_of(p, terms) else {
        return stability_with(p, &law);
    };
    let mut s = super::stability(ModelKind::DelayedPd, &q)?;
    s.notes.push(format!(
        "controller: {}, the PD law (3.4.1) with P = {} N m/rad, D = {} N m s/rad and {}: \
         reported as the parameters' PD law",
        law.describe(),
        crate::fmt::num(q.P),
        crate::fmt::num(q.D),
        match (q.tau_P, q.tau_D) {
            (Some(a), Some(b)) => format!(
                "τ_P = {} s, τ_D = {} s",
                crate::fmt::num(a),
                crate::fmt::num(b)
            ),
            _ => format!("τ = {} s", crate::fmt::num(q.tau)),
        }
    ));
    Ok(s)
}
