//! Linear stability of straight-line motion: Jacobians, characteristic equations,
//! Routh–Hurwitz, characteristic roots of the delayed skater, critical values, verdicts.
//!
//! - [`jacobian`]: (2.1.41), (2.2.19), (3.3.10), (3.4.5)–(3.4.6), and a numerical
//!   `linearise` for any model;
//! - [`critical`]: the closed forms (2.1.47), (3.3.14), (3.4.11), (3.4.19), (3.4.24)–(3.4.32);
//! - [`stability`]: a [`Stability`] report with a [`Verdict`] for any model and parameters.

pub mod critical;
pub mod distributed;
pub mod hopf_branch;
pub mod jacobian;
pub mod law;
pub mod pd_signs;
pub mod searches;
pub mod two_delays;

use crate::groups::Groups;
use crate::model::ModelKind;
use crate::params::Params;
use critical::Critical;
use jacobian::Matrix;
use num_complex::Complex64;
use serde::Serialize;
use wobble_spectrum::{
    count_unstable, rightmost_root, NeutralChain, Poly, Pseudospectral, PseudospectralOptions,
    QuasiPolynomial, RootCount, SpectrumError,
};

/// The verdict on straight-line motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Every characteristic root in the open left half-plane (and, for the neutral
    /// skater, a stable difference operator): small perturbations decay.
    AsymptoticallyStable,
    /// No root to the right, but one on the imaginary axis: a zero root (the totally
    /// self-balancing board's cyclic speed, §2.1.5) or a centre (a = 0, §2.2.5).
    MarginallyStable,
    /// A real root in the right half-plane: monotone departure (saddle-node side).
    StaticallyUnstable,
    /// A complex pair in the right half-plane (and no real one): growing oscillation.
    DynamicallyUnstable,
    /// The neutral difference operator 1 + d̃ e^{−λτ} is unstable (|d̃| ≥ 1): no decay
    /// is possible whatever the finite roots do.
    EssentiallyUnstable,
}

impl Verdict {
    /// The kebab-case name used in output.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::AsymptoticallyStable => "asymptotically-stable",
            Verdict::MarginallyStable => "marginally-stable",
            Verdict::StaticallyUnstable => "statically-unstable",
            Verdict::DynamicallyUnstable => "dynamically-unstable",
            Verdict::EssentiallyUnstable => "essentially-unstable",
        }
    }
    /// Whether perturbations stay bounded (asymptotically or marginally stable).
    pub fn is_stable(self) -> bool {
        matches!(
            self,
            Verdict::AsymptoticallyStable | Verdict::MarginallyStable
        )
    }
}

/// Why the linear analysis could not answer: parameters that do not validate, or a
/// failure of the analysis itself.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StabilityError {
    /// The PD skater's implicit equation is singular at the origin: 1 + α_V θ_a d = 0.
    #[error("the PD model is singular at straight-line motion: 1 + α_V θ_a d = 0 (d̃ = {d_tilde})")]
    SingularPd {
        /// d̃ = α_V θ_a d (3.4.14).
        d_tilde: f64,
    },
    /// The controlled models need a spring.
    #[error("s_t = {s_t}: the controlled models need s_t > 0")]
    NeedsSpring {
        /// The spring stiffness s_t [N m/rad].
        s_t: f64,
    },
    /// The root finder failed.
    #[error("characteristic roots: {0}")]
    Spectrum(#[from] SpectrumError),
    /// The parameters do not pass [`Params::validate`] (issue 12: a library caller that
    /// skipped validation got results computed from, e.g., κ = 90° or τ < 0).
    #[error(transparent)]
    Param(#[from] crate::error::ParamError),
}

/// The characteristic equation of the linearised model.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Characteristic {
    /// det(λI − J) = Σ cₖ λᵏ (coefficients ascending).
    Polynomial {
        /// Coefficients, ascending.
        coefficients: Vec<f64>,
    },
    /// (3.4.8): D(λ) = (1 + c e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − g.
    QuasiPolynomial {
        /// c = d̃ of (3.4.8).
        c: f64,
        /// The value of B.
        b: f64,
        /// k of (3.4.8).
        k: f64,
        /// g of (3.4.8).
        g: f64,
        /// τ \[s\].
        tau: f64,
    },
    /// The delayed skater on damped trucks (c_t > 0): ε det Δ(λ) of the 3×3 (σ, φ, β)
    /// characteristic matrix, the retarded D(λ) = P(λ) + Q(λ) e^{−λτ} with
    /// P = (1 + ελ)(λ² − α_g²), Q = ((α_V θ_a + α_st² ε)λ + α_st² + α_V² θ_h)(p + dλ),
    /// ε = c_t/s_t ([`damped_quasi_polynomial`]); at ε = 0 it is (3.4.8).
    Retarded {
        /// P, ascending.
        p: Vec<f64>,
        /// Q, ascending.
        q: Vec<f64>,
        /// τ \[s\].
        tau: f64,
    },
    /// The PD skater with separate reflex delays ([`two_delays`]):
    /// D(λ) = λ² − g + (s + aλ)(p e^{−λτ_P} + d λ e^{−λτ_D}), (3.4.8) at τ_P = τ_D.
    TwoDelays {
        /// g = α_g² [1/s²].
        g: f64,
        /// s = α_st² + α_V² θ_h [1/s²].
        s: f64,
        /// a = α_V θ_a [1/s].
        a: f64,
        /// p = P/s_t (3.3.3).
        p: f64,
        /// d = D/s_t (3.3.3) \[s\].
        d: f64,
        /// τ_P \[s\].
        #[serde(rename = "tau_P")]
        tau_p: f64,
        /// τ_D \[s\].
        #[serde(rename = "tau_D")]
        tau_d: f64,
    },
    /// The PD skater through a distributed delay ([`distributed`]):
    /// D(λ) = λ² − g + (s + aλ)(p + dλ) K(λ), K = (1 + λτ/n)^{−n} (`kernel` "gamma", order n)
    /// or e^{−λτ} sinh(λw/2)/(λw/2) ("window", width w); retarded.
    Distributed {
        /// g = α_g² [1/s²].
        g: f64,
        /// s = α_st² + α_V² θ_h [1/s²].
        s: f64,
        /// a = α_V θ_a [1/s].
        a: f64,
        /// p = P/s_t (3.3.3).
        p: f64,
        /// d = D/s_t (3.3.3) \[s\].
        d: f64,
        /// `gamma` or `window`.
        kernel: &'static str,
        /// The mean delay τ \[s\].
        tau: f64,
        /// The gamma kernel's order n.
        #[serde(skip_serializing_if = "Option::is_none")]
        order: Option<u32>,
        /// The window's width w \[s\].
        #[serde(skip_serializing_if = "Option::is_none")]
        width: Option<f64>,
    },
    /// The skater with a user control law ([`law`], [`crate::controller::Controller`]):
    /// D(λ) = λ² − g + (s + aλ) C(λ), C = Σ_k c_k(λ) e^{−λτ_k}.
    Law {
        /// g = α_g² [1/s²].
        g: f64,
        /// s = α_st² + α_V² θ_h [1/s²].
        s: f64,
        /// a = α_V θ_a [1/s].
        a: f64,
        /// The law, in words.
        law: String,
        /// C's terms: (c_k's coefficients ascending, τ_k \[s\]).
        terms: Vec<(Vec<f64>, f64)>,
        /// The longest delay of a neutral term \[s\] (0 when retarded).
        tau: f64,
        /// Whether D is neutral (a σ term with a delay).
        neutral: bool,
    },
}

impl Characteristic {
    /// The delay of the characteristic equation (0 for a polynomial); with separate
    /// delays τ_D, the delay of the neutral term (of the neutral chain).
    pub fn tau(&self) -> f64 {
        match self {
            Characteristic::Polynomial { .. } => 0.0,
            Characteristic::TwoDelays { tau_d, .. } => *tau_d,
            Characteristic::QuasiPolynomial { tau, .. }
            | Characteristic::Retarded { tau, .. }
            | Characteristic::Distributed { tau, .. }
            | Characteristic::Law { tau, .. } => *tau,
        }
    }

    /// Why a delayed skater's equation has no neutral chain, when it is retarded: damped
    /// trucks, or a distributed delay. `None` for the neutral ones and the polynomials.
    pub fn retarded_because(&self) -> Option<&'static str> {
        match self {
            Characteristic::Retarded { .. } => Some(
                "none: damped trucks (c_t > 0) make the delayed skater retarded, its roots' \
                 real parts go to −∞",
            ),
            Characteristic::Law { neutral: false, .. } => Some(
                "none: the law feeds back no σ through a delay, so D's λ² term is not \
                 delayed: the equation is retarded, its roots' real parts go to −∞",
            ),
            Characteristic::Distributed { .. } => Some(
                "none: a distributed delay makes the delayed skater retarded (the kernel \
                 decays along the imaginary axis), its roots' real parts go to −∞",
            ),
            _ => None,
        }
    }
}

/// One critical value with the parameter it bounds and the distance to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalValue {
    /// JSON key (`tau_c`, `P_c`, …).
    pub key: &'static str,
    /// What it is, with its equation number.
    pub meaning: &'static str,
    /// The value, or why it is absent.
    #[serde(serialize_with = "ser_critical")]
    pub value: Critical,
    /// The parameter this value is compared with, and parameter − value.
    pub distance: Option<(&'static str, f64)>,
}

fn ser_critical<S: serde::Serializer>(v: &Critical, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Ok(x) => s.serialize_f64(*x),
        Err(a) => s.serialize_str(&format!("absent: {a}")),
    }
}

/// The linear stability of straight-line motion at one parameter point.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// The model analysed.
    pub model: ModelKind,
    /// The verdict.
    pub verdict: Verdict,
    /// Characteristic roots, rightmost first (conjugates listed; at most 8).
    pub rightmost_roots: Vec<Complex64>,
    /// Number of roots with Re λ > 0 counted independently of the roots above (argument
    /// principle for the delayed skater); `None` when a root lies on the imaginary axis.
    pub unstable_root_count: Option<usize>,
    /// Hurwitz determinants H₁ … H_n of the characteristic polynomial (ODE models).
    pub hurwitz: Option<Vec<f64>>,
    /// The characteristic equation.
    pub characteristic: Characteristic,
    /// The neutral chain (delayed skater): asymptote ln|d̃|/τ.
    pub chain: Option<NeutralChain>,
    /// Every closed-form critical value of the thesis at these parameters.
    pub critical: Vec<CriticalValue>,
    /// What the reader must know besides the numbers: the controller analysed (a
    /// distributed delay) and what its limits do to the linear analysis
    /// ([`crate::controller::ControlLaw::limits_note`]). Empty for the thesis's skater.
    pub notes: Vec<String>,
    /// The delayed skater's delay margin along each reflex delay (τ_P with τ_D held, then
    /// τ_D with τ_P held; [`two_delays::delay_margins`]); empty for the models without
    /// delay, for a distributed delay (its kernel has no separate τ_P, τ_D) and in
    /// [`local_stability`]'s report.
    pub delay_margins: Vec<two_delays::DelayMargin>,
}

/// Roots whose real part is within this (relative) distance of the axis are on it.
pub(crate) const AXIS_TOL: f64 = 1e-10;

/// Whether a root lies on the imaginary axis (within [`AXIS_TOL`] relative).
pub(crate) fn on_axis(z: Complex64) -> bool {
    z.re.abs() <= AXIS_TOL * (1.0 + z.norm())
}

/// Whether a root is real (within [`AXIS_TOL`] relative).
pub(crate) fn is_real(z: Complex64) -> bool {
    z.im.abs() <= AXIS_TOL * (1.0 + z.norm())
}

/// The roots with Re λ > 0 off the imaginary axis.
pub(crate) fn unstable_roots(roots: &[Complex64]) -> impl Iterator<Item = &Complex64> {
    roots.iter().filter(|z| z.re > 0.0 && !on_axis(**z))
}

/// A delay margin's precondition: the PD skater (3.3.4) must be asymptotically stable
/// without delay, or no delay margin exists — the reason as the margin's absence (shared by
/// the separate-delay ray and the kernels' mean-delay margins).
pub(crate) fn pd_stable_without_delay(p: &Params) -> Result<(), critical::Absent> {
    match ode_roots(crate::ModelKind::Pd, p).map(|(_, roots, _)| classify(&roots)) {
        Ok(Verdict::AsymptoticallyStable) => Ok(()),
        Ok(v) => Err(critical::Absent(format!(
            "the PD skater is already {} without delay",
            v.name()
        ))),
        Err(e) => Err(critical::Absent(e.to_string())),
    }
}

/// The verdict of a set of characteristic roots (the crate's one root classifier): a real
/// root right of the axis makes the motion statically unstable, a complex pair there
/// dynamically unstable (§1.2); roots on the axis (within 1e-10 relative) and none right
/// of it, marginally stable; all left, asymptotically stable.
///
/// ```
/// use num_complex::Complex64 as C;
/// use wobble::linear::{classify, Verdict};
/// assert_eq!(classify(&[C::new(-1.0, 2.0), C::new(-1.0, -2.0)]), Verdict::AsymptoticallyStable);
/// assert_eq!(classify(&[C::new(0.5, 2.0), C::new(0.5, -2.0)]), Verdict::DynamicallyUnstable);
/// assert_eq!(classify(&[C::new(0.3, 0.0), C::new(-2.0, 0.0)]), Verdict::StaticallyUnstable);
/// ```
pub fn classify(roots: &[Complex64]) -> Verdict {
    let unstable: Vec<_> = unstable_roots(roots).collect();
    if unstable.iter().any(|z| is_real(**z)) {
        Verdict::StaticallyUnstable
    } else if !unstable.is_empty() {
        Verdict::DynamicallyUnstable
    } else if roots.iter().any(|z| on_axis(*z)) {
        Verdict::MarginallyStable
    } else {
        Verdict::AsymptoticallyStable
    }
}

/// det(λI − A) by Faddeev–LeVerrier, coefficients ascending, monic.
pub fn characteristic_polynomial(a: &Matrix) -> Vec<f64> {
    let n = a.n;
    let mut c = vec![0.0; n + 1];
    c[n] = 1.0;
    let mut m = Matrix::zeros(n); // M_0 = 0
    for k in 1..=n {
        // M_k = A M_{k−1} + c_{n−k+1} I
        let mut next = Matrix::zeros(n);
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for l in 0..n {
                    s += a.at(i, l) * m.at(l, j);
                }
                next.a[i * n + j] = s + if i == j { c[n - k + 1] } else { 0.0 };
            }
        }
        // c_{n−k} = −tr(A M_k)/k
        let mut tr = 0.0;
        for i in 0..n {
            for l in 0..n {
                tr += a.at(i, l) * next.at(l, i);
            }
        }
        c[n - k] = -tr / k as f64;
        m = next;
    }
    // + 0.0 turns a −0.0 from the trace into 0.0
    c.into_iter().map(|x| x + 0.0).collect()
}

pub(crate) fn sort_roots(roots: &mut [Complex64]) {
    roots.sort_by(|x, y| {
        y.re.partial_cmp(&x.re)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(y.im.partial_cmp(&x.im).unwrap_or(std::cmp::Ordering::Equal))
    });
}

/// The coefficients (c, b, k, g) of the delayed skater's characteristic function (3.4.8).
pub fn delayed_coefficients(p: &Params) -> Option<(f64, f64, f64, f64)> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    let s = g.stiffness();
    let avta = g.alpha_V * g.theta_a;
    Some((avta * d, s * d + avta * pp, s * pp, g.alpha_g * g.alpha_g))
}

/// P and Q (ascending) of the damped delayed skater's characteristic function
/// D(λ) = P(λ) + Q(λ) e^{−λτ} = ε det Δ(λ), Δ the characteristic matrix of
/// [`jacobian::linearisation_delayed_pd_damped`]: eliminating β = m_c/(1 + ελ) from the
/// linearised (σ, φ, β) equations gives P = (1 + ελ)(λ² − α_g²),
/// Q = ((α_V θ_a + α_st² ε)λ + α_st² + α_V² θ_h)(p + dλ), ε = c_t/s_t. Retarded
/// (deg Q = 2 < deg P = 3); at ε = 0 it is (3.4.8). `None` when s_t = 0.
pub fn damped_coefficients(p: &Params) -> Option<(Vec<f64>, Vec<f64>)> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    let eps = p.c_t / p.s_t;
    let ga = g.alpha_g * g.alpha_g;
    let s = g.stiffness();
    let u = g.alpha_V * g.theta_a + g.alpha_st * g.alpha_st * eps;
    let poly_p = vec![-ga, -ga * eps, 1.0, eps];
    let poly_q = vec![s * pp, s * d + u * pp, u * d];
    Some((poly_p, poly_q))
}

/// The damped delayed skater's characteristic quasi-polynomial ([`damped_coefficients`]).
pub fn damped_quasi_polynomial(p: &Params) -> Result<QuasiPolynomial, StabilityError> {
    p.one_delay_only("the damped board's characteristic function")?;
    let (pp, q) = damped_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    Ok(QuasiPolynomial::new(Poly::new(pp)?, Poly::new(q)?, p.tau)?)
}

/// The delayed skater's characteristic quasi-polynomial at `p`: (3.4.8) without damping,
/// [`damped_quasi_polynomial`] with (c_t > 0).
pub fn characteristic_quasi_polynomial(p: &Params) -> Result<QuasiPolynomial, StabilityError> {
    if p.c_t > 0.0 {
        damped_quasi_polynomial(p)
    } else {
        delayed_quasi_polynomial(p)
    }
}

/// The characteristic quasi-polynomial (3.4.8) of the delayed skater (one delay τ; with
/// separate reflex delays, [`Params::separate_delays`], refused naming the field: that is
/// [`two_delays::two_delay_quasi_polynomial`]).
pub fn delayed_quasi_polynomial(p: &Params) -> Result<QuasiPolynomial, StabilityError> {
    p.one_delay_only("the one-delay characteristic function (3.4.8) and the analyses built on it")?;
    let (c, b, k, g) = delayed_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    Ok(QuasiPolynomial::second_order(c, b, k, g, p.tau)?)
}

/// The linear stability of straight-line motion of `model` at `p` (validated): the
/// report the faces print (`wobble stability`, Python's `wobble.stability`, the
/// explorer's `/api/stability`), [`local_stability`] with the delayed skater's delay
/// margin along each reflex delay ([`two_delays::delay_margins`], not for a distributed
/// delay).
///
/// The margins are a search along τ_P and τ_D away from `p` (≈ 3.5 ms, as much as the
/// rest of the report): an analysis that needs only the verdict or the roots at many
/// points calls [`local_stability`].
///
/// ```
/// use wobble::linear::{stability, Verdict};
/// use wobble::{cases, ModelKind};
/// // case E.1: the delayed skater at P = 50 N m is stable, at P = 60 N m (E.4) it wobbles
/// let e1 = stability(ModelKind::DelayedPd, &cases::get("E.1")?.params)?;
/// assert_eq!(e1.verdict, Verdict::AsymptoticallyStable);
/// assert!(e1.rightmost_roots[0].re < 0.0);
/// let e4 = stability(ModelKind::DelayedPd, &cases::get("E.4")?.params)?;
/// assert_eq!(e4.verdict, Verdict::DynamicallyUnstable);
/// # Ok::<(), wobble::Error>(())
/// ```
pub fn stability(model: ModelKind, p: &Params) -> Result<Stability, StabilityError> {
    let mut s = local_stability(model, p)?;
    if model == ModelKind::DelayedPd && !p.distributed_delay() {
        s.delay_margins = two_delays::delay_margins(p);
    }
    Ok(s)
}

/// [`stability`] at the point `p` alone: verdict, roots, count, characteristic equation,
/// neutral chain, critical values and notes, with `delay_margins` left empty (they
/// search along the delays away from `p`). What the analyses that look at many points
/// call (the distributed-delay sweep, the noise's linear variance, the damped skater's
/// Hopf scan); every other field is the one [`stability`] reports.
pub fn local_stability(model: ModelKind, p: &Params) -> Result<Stability, StabilityError> {
    p.validate()?;
    // the variant's one-line refusal, the same from every face (crate::capability)
    crate::capability::require(crate::capability::Analysis::Stability, model, p)
        .map_err(crate::error::ParamError::from)?;
    model.check_params(p)?;
    let critical = critical_values(model, p);
    if model == ModelKind::DelayedPd {
        let mut s = if p.distributed_delay() {
            distributed::stability(p, critical)?
        } else if p.separate_delays().is_some() {
            two_delays::stability(p, critical)?
        } else {
            delayed_stability(p, critical)?
        };
        if let Some(note) = p.control_law()?.limits_note(p.s_t) {
            s.notes.push(note);
        }
        return Ok(s);
    }
    let (coeffs, roots, hurwitz) = ode_roots(model, p)?;
    let verdict = classify(&roots);
    let unstable =
        (!roots.iter().any(|z| on_axis(*z))).then(|| roots.iter().filter(|z| z.re > 0.0).count());
    Ok(Stability {
        model,
        verdict,
        rightmost_roots: roots,
        unstable_root_count: unstable,
        hurwitz: Some(hurwitz),
        characteristic: Characteristic::Polynomial {
            coefficients: coeffs,
        },
        chain: None,
        critical,
        notes: Vec::new(),
        delay_margins: Vec::new(),
    })
}

/// The Jacobian at straight-line motion of a model without delay (the delayed skater's
/// is the PD one: at τ = 0 (3.4.3) is (3.3.5)).
pub(crate) fn ode_jacobian(model: ModelKind, p: &Params) -> Result<Matrix, StabilityError> {
    Ok(match model {
        ModelKind::SelfBalancing => jacobian::jacobian_self_balancing(p),
        ModelKind::ConstantSpeed | ModelKind::Rigid => jacobian::jacobian_constant_speed(p),
        ModelKind::Pd | ModelKind::DelayedPd => {
            if p.s_t <= 0.0 {
                return Err(StabilityError::NeedsSpring { s_t: p.s_t });
            }
            if p.c_t > 0.0 {
                // damped trucks: (σ, φ, β), explicit, never singular
                return jacobian::jacobian_pd_damped(p)
                    .ok_or(StabilityError::NeedsSpring { s_t: p.s_t });
            }
            jacobian::jacobian_pd(p).ok_or(StabilityError::SingularPd {
                d_tilde: Groups::new(p).d_tilde.unwrap_or(f64::NAN),
            })?
        }
    })
}

/// Characteristic polynomial (ascending), its roots (rightmost first) and Hurwitz
/// determinants.
type PolynomialAnalysis = (Vec<f64>, Vec<Complex64>, Vec<f64>);

/// The [`PolynomialAnalysis`] of the models without delay (the delayed skater at τ = 0 is
/// the PD one).
fn ode_roots(model: ModelKind, p: &Params) -> Result<PolynomialAnalysis, StabilityError> {
    let j = ode_jacobian(model, p)?;
    let coeffs = characteristic_polynomial(&j);
    let poly = Poly::new(coeffs.clone())?;
    let mut roots = poly.roots()?;
    sort_roots(&mut roots);
    let hurwitz = poly.hurwitz_determinants();
    Ok((coeffs, roots, hurwitz))
}

fn delayed_stability(
    p: &Params,
    critical: Vec<CriticalValue>,
) -> Result<Stability, StabilityError> {
    let (d, chain, characteristic) = if p.c_t > 0.0 {
        let d = damped_quasi_polynomial(p)?;
        let characteristic = Characteristic::Retarded {
            p: d.p().coeffs().to_vec(),
            q: d.q().coeffs().to_vec(),
            tau: p.tau,
        };
        (d, NeutralChain::scalar(0.0, p.tau), characteristic)
    } else {
        let (c, b, k, g) =
            delayed_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
        let d = QuasiPolynomial::second_order(c, b, k, g, p.tau)?;
        let characteristic = Characteristic::QuasiPolynomial {
            c,
            b,
            k,
            g,
            tau: p.tau,
        };
        (d, NeutralChain::scalar(c, p.tau), characteristic)
    };
    // finite roots by the pseudospectral method; the rightmost one certified separately
    let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
    let spectrum = ps.spectrum_quasi(&d);
    let roots = finite_roots(&spectrum);
    if !chain.difference_operator_stable {
        return Ok(essentially_unstable(roots, characteristic, chain, critical));
    }
    spectrum?;
    // The certified rightmost root; next to the saddle-node line its bracketed Newton can
    // fail to certify, and then the pseudospectral roots (already refined on the exact D)
    // stand alone, while the count below stays independent of both.
    let best = rightmost_root(&d, None).ok().and_then(|b| b.root);
    let count = count_unstable(&d)?;
    Ok(delayed_report(
        roots,
        best.map(|r| r.value),
        count,
        false,
        characteristic,
        chain,
        critical,
    ))
}

/// The finite characteristic roots of a spectrum computation (none when it failed; the
/// caller decides whether that failure matters).
pub(crate) fn finite_roots<E>(spectrum: &Result<wobble_spectrum::Spectrum, E>) -> Vec<Complex64> {
    match spectrum {
        Ok(s) => s
            .roots
            .iter()
            .map(|r| r.value)
            .filter(|z| z.re.is_finite() && z.im.is_finite())
            .collect(),
        Err(_) => Vec::new(),
    }
}

/// The delayed skater's report when its difference operator is unstable: essentially
/// unstable, the finite roots found listed, no count.
pub(crate) fn essentially_unstable(
    mut roots: Vec<Complex64>,
    characteristic: Characteristic,
    chain: NeutralChain,
    critical: Vec<CriticalValue>,
) -> Stability {
    sort_roots(&mut roots);
    roots.truncate(8);
    Stability {
        model: ModelKind::DelayedPd,
        verdict: Verdict::EssentiallyUnstable,
        rightmost_roots: roots,
        unstable_root_count: None,
        hurwitz: None,
        characteristic,
        chain: Some(chain),
        critical,
        notes: Vec::new(),
        delay_margins: Vec::new(),
    }
}

/// The delayed skater's report (one delay, (3.4.8), or two, [`two_delays`]) from the
/// pseudospectral roots, the certified rightmost root `best` (listed first with its
/// conjugate) and the independent count, which decides: an exact 0 is asymptotically
/// stable, a marginal count marginally stable unless a listed root lies right of the
/// axis; an unstable count the list missed is dynamically unstable when the certified
/// root is complex, unless `real_root_forced` (D(0) < 0, so a real positive root exists).
pub(crate) fn delayed_report(
    mut roots: Vec<Complex64>,
    best: Option<Complex64>,
    count: RootCount,
    real_root_forced: bool,
    characteristic: Characteristic,
    chain: NeutralChain,
    critical: Vec<CriticalValue>,
) -> Stability {
    if let Some(r) = best {
        // make sure the certified rightmost root (and its conjugate) lead the list
        for z in [r, r.conj()] {
            if !roots
                .iter()
                .any(|w| (w - z).norm() <= 1e-8 * (1.0 + z.norm()))
            {
                roots.push(z);
            }
        }
    }
    sort_roots(&mut roots);
    roots.truncate(8);
    let verdict = match count {
        RootCount::Marginal { .. } => {
            if roots.iter().any(|z| z.re > 0.0 && !on_axis(*z)) {
                classify(&roots)
            } else {
                Verdict::MarginallyStable
            }
        }
        RootCount::Exact(0) => Verdict::AsymptoticallyStable,
        RootCount::Exact(_) => {
            let v = classify(&roots);
            if v.is_stable() {
                // the count says unstable but the list missed it: trust the count and
                // the certified root's type
                match best {
                    Some(r) if !real_root_forced && r.im.abs() > AXIS_TOL * (1.0 + r.norm()) => {
                        Verdict::DynamicallyUnstable
                    }
                    _ => Verdict::StaticallyUnstable,
                }
            } else {
                v
            }
        }
    };
    Stability {
        model: ModelKind::DelayedPd,
        verdict,
        rightmost_roots: roots,
        unstable_root_count: count.unstable(),
        hurwitz: None,
        characteristic,
        chain: Some(chain),
        critical,
        notes: Vec::new(),
        delay_margins: Vec::new(),
    }
}

/// Every closed-form critical value at these parameters, with the distance of the
/// corresponding parameter to it.
pub fn critical_values(model: ModelKind, p: &Params) -> Vec<CriticalValue> {
    use critical::*;
    let g = Groups::new(p);
    // a closed form that overflows or divides 0 by 0 at extreme parameters is absent with
    // the reason, never NaN or ±∞ (in text and JSON alike)
    // the closed forms of §3.4 solve the undamped neutral (3.4.8); the static ones
    // (D(0) = k − g) and those of §2 hold on damped trucks too
    let undamped_only = [
        "V_star",
        "tau_c",
        "s_t_tilde_c",
        "r",
        "r_min",
        "existence_margin",
        "tau_max",
    ];
    let cv = |key: &'static str, meaning, value: Critical, param: Option<(&'static str, f64)>| {
        let value = if p.c_t > 0.0 && undamped_only.contains(&key) {
            Err(Absent(
                "a closed form of the undamped board's neutral equation (3.4.8), not of \
                 damped trucks (c_t > 0)"
                    .into(),
            ))
        } else {
            value
        };
        let value = match value {
            Ok(v) if !v.is_finite() => Err(Absent(format!(
                "not a finite number at these parameters (the closed form gives {})",
                crate::fmt::num(v)
            ))),
            v => v,
        };
        CriticalValue {
            key,
            meaning,
            distance: match (&value, param) {
                (Ok(v), Some((name, x))) if (x - v).is_finite() => Some((name, x - v)),
                _ => None,
            },
            value,
        }
    };
    let mut out = vec![
        cv(
            "s_t_c",
            "critical spring stiffness s_t,c at V (2.1.47a) [N m]",
            Ok(s_t_c(p)),
            Some(("s_t", p.s_t)),
        ),
        cv(
            "V_c",
            "critical speed V_c (2.1.47b) [m/s]",
            v_c(p),
            Some(("V", p.V.abs())),
        ),
        cv(
            "P_c",
            "critical proportional gain P_c (3.3.14) [N m]",
            P_c(p),
            Some(("P", p.P)),
        ),
        cv(
            "p_sn",
            "saddle-node gain p_SN (3.4.11)",
            p_sn(p),
            g.p.map(|x| ("p", x)),
        ),
        cv(
            "P_sn",
            "saddle-node gain P_SN = s_t p_SN (3.4.11) [N m]",
            P_c(p),
            Some(("P", p.P)),
        ),
        cv(
            "V_star",
            "speed V* of the smallest r (3.4.32, corrected) [m/s]",
            Ok(v_star(p)),
            Some(("V", p.V)),
        ),
        cv(
            "tau_c",
            "critical reflex delay τ_c = 2/α_g (3.4.29) [s]",
            Ok(tau_c(p)),
            Some(("tau", p.tau)),
        ),
        cv(
            "s_t_tilde_c",
            "spring stiffness s̃_t,c for r_min > 1 (3.4.31) [N m]",
            Ok(s_t_tilde_c(p)),
            Some(("s_t", p.s_t)),
        ),
        cv(
            "r",
            "r of (3.4.14)",
            g.r.ok_or_else(|| Absent("r needs α_V θ_a ≠ 0 (V ≠ 0 and a ≠ 0)".into())),
            None,
        ),
        cv(
            "r_min",
            "smallest r over all speeds (3.4.30)",
            r_min(p),
            g.r.map(|r| ("r", r.abs())),
        ),
    ];
    if let Some(r) = g.r {
        out.push(cv(
            "existence_margin",
            "2 − 2/r² + 2τ̃/r − τ̃² of (3.4.28): a stable domain exists iff > 0",
            Ok(existence_margin(r, g.tau_tilde)),
            None,
        ));
        out.push(cv(
            "tau_max",
            "largest τ with a stable p̃–d̃ domain at this r, from (3.4.28) [s]",
            tau_tilde_max(r).map(|t| t / g.alpha_g),
            Some(("tau", p.tau)),
        ));
    }
    if matches!(model, ModelKind::DelayedPd | ModelKind::Pd) {
        out.push(cv(
            "delay_margin",
            "smallest delay at which a root crosses the imaginary axis (D-subdivision in τ) [s]",
            delay_margin(p),
            Some(("tau", p.tau)),
        ));
    }
    out
}

/// The delay margin of the PD skater: the smallest τ at which a characteristic root of
/// (3.4.8) reaches the imaginary axis, starting from the undelayed PD skater. Absent when
/// the PD skater is unstable without delay, when no root ever crosses (stable for every
/// delay), or when |d̃| ≥ 1.
pub fn delay_margin(p: &Params) -> Critical {
    if p.c_t > 0.0 {
        return damped_delay_margin(p);
    }
    let g = Groups::new(p);
    let Some(dt) = g.d_tilde else {
        return Err(critical::Absent("the delayed skater needs s_t > 0".into()));
    };
    if dt.abs() >= 1.0 {
        return Err(critical::Absent(format!(
            "|d̃| = {} ≥ 1: the neutral difference operator is unstable for every τ > 0",
            crate::fmt::num(dt.abs())
        )));
    }
    match ode_roots(ModelKind::Pd, p).map(|(_, roots, _)| classify(&roots)) {
        Ok(Verdict::AsymptoticallyStable) => {}
        Ok(v) => {
            return Err(critical::Absent(format!(
                "the PD skater is already {} without delay",
                v.name()
            )))
        }
        Err(e) => return Err(critical::Absent(e.to_string())),
    }
    let crossings = critical::delay_crossings(p)?;
    crossings.first().map(|c| c.tau).ok_or_else(|| {
        critical::Absent("no root crosses the imaginary axis: stable for every delay".into())
    })
}

/// The delay margin on damped trucks (c_t > 0): the smallest τ at which a root of the
/// retarded [`damped_quasi_polynomial`] reaches the imaginary axis, starting from the
/// damped PD skater at τ = 0. D-subdivision in τ: at a crossing frequency ω > 0,
/// |P(iω)| = |Q(iω)|, and e^{−iωτ} = −P(iω)/Q(iω) gives τ = (−arg(−P/Q) mod 2π)/ω; λ = 0
/// does not move with τ.
fn damped_delay_margin(p: &Params) -> Critical {
    match ode_roots(ModelKind::Pd, p).map(|(_, roots, _)| classify(&roots)) {
        Ok(Verdict::AsymptoticallyStable) => {}
        Ok(v) => {
            return Err(critical::Absent(format!(
                "the PD skater is already {} without delay",
                v.name()
            )))
        }
        Err(e) => return Err(critical::Absent(e.to_string())),
    }
    let d = damped_quasi_polynomial(p).map_err(|e| critical::Absent(e.to_string()))?;
    let freqs =
        wobble_spectrum::crossing_frequencies(&d).map_err(|e| critical::Absent(e.to_string()))?;
    freqs
        .iter()
        .filter(|&&w| w > 0.0)
        .map(|&w| {
            let iw = Complex64::new(0.0, w);
            let z = -d.p().eval_complex(iw) / d.q().eval_complex(iw);
            (-z.arg()).rem_euclid(2.0 * std::f64::consts::PI) / w
        })
        .filter(|t| t.is_finite())
        .min_by(|a, b| a.total_cmp(b))
        .ok_or_else(|| {
            critical::Absent("no root crosses the imaginary axis: stable for every delay".into())
        })
}

/// Why the neutral chain has no asymptote ln|d̃|/τ at delay `tau`, if it has none: τ = 0
/// leaves no delay (the PD skater), and d̃ = 0 (a = 0, V = 0 or D = 0) makes the equation
/// retarded, its roots with no vertical asymptote (their real parts go to −∞).
pub fn chain_asymptote_absent(ch: &NeutralChain, tau: f64) -> Option<String> {
    (!ch.asymptote.is_finite()).then(|| {
        if tau == 0.0 {
            "none: τ = 0, so the delayed skater is the PD skater (3.3.5), without a neutral \
             chain"
                .to_string()
        } else if ch.ratio == 0.0 {
            "none: d̃ = 0 (a = 0, V = 0 or D = 0), so (3.4.8) is retarded and its roots' real \
             parts go to −∞"
                .to_string()
        } else {
            format!("not a finite number at |d̃| = {}", crate::fmt::num(ch.ratio))
        }
    })
}

/// Whether a verdict agrees with what the thesis states for a case; `None` when the
/// thesis states no linear outcome (a large-perturbation run).
pub fn agrees(stated: crate::cases::Stated, v: Verdict) -> Option<bool> {
    use crate::cases::Stated::*;
    Some(match stated {
        Stable => v.is_stable(),
        StaticallyUnstable => v == Verdict::StaticallyUnstable,
        DynamicallyUnstable => v == Verdict::DynamicallyUnstable,
        Unstable => !v.is_stable(),
        LargePerturbation => return None,
    })
}
