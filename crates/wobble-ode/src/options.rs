//! Integration options and their validation.

use crate::tableau::{Tableau, DOP853, DOPRI5};
use crate::Error;

/// The Runge–Kutta method used for stepping.
///
/// Serialised by its [`name`](Method::name) (`"dopri5"`, `"dop853"`, `"radau5"`, `"auto"`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Method {
    /// Dormand–Prince 5(4) with Shampine's 4th-order dense output (Hairer's `dopri5`).
    Dopri5,
    /// Dormand–Prince 8(5,3) with the 7th-order dense output (Hairer's `dop853`).
    #[default]
    Dop853,
    /// Radau IIA of order 5, implicit and L-stable, with its collocation polynomial (order 3)
    /// as dense output and Hairer–Wanner's RADAU5 step control: for stiff systems.
    Radau5,
    /// [`Method::Dop853`] or, when the system says it is stiff, [`Method::Radau5`]; the rule
    /// is [`Method::resolve`]. The [`Solution`](crate::Solution) reports the method used.
    Auto,
}

/// [`Method::Auto`] picks [`Method::Radau5`] when the system's stiffness rate times the
/// problem's time scale reaches this. See [`Method::resolve`].
pub const AUTO_STIFF_THRESHOLD: f64 = 300.0;

impl Method {
    /// Every method (explicit ones cheapest first, then the implicit one and `auto`).
    pub const ALL: [Method; 4] = [Method::Dopri5, Method::Dop853, Method::Radau5, Method::Auto];

    /// The lower-case name (`"dopri5"`, `"dop853"`, `"radau5"`, as in Hairer's codes, and
    /// `"auto"`).
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Radau5 => "radau5",
            Method::Auto => "auto",
        }
    }

    /// Whether the method is implicit (solves a nonlinear system per step).
    pub fn is_implicit(self) -> bool {
        self == Method::Radau5
    }

    /// The method [`Method::Auto`] stands for; any other method is returned unchanged.
    ///
    /// **Rule.** With `rate` the system's stiffness hint
    /// ([`OdeSystem::stiffness_rate`](crate::OdeSystem::stiffness_rate): an estimate of the
    /// largest decay rate `|λ|` of `∂f/∂x`, in 1/time) and `scale` the problem's time scale
    /// (the delay τ for delay equations, whose steps never exceed τ; `|t_end − t0|` for
    /// ODEs), `Auto` is [`Method::Radau5`] when `rate · scale ≥` [`AUTO_STIFF_THRESHOLD`]
    /// (300) and [`Method::Dop853`] otherwise (also for a hint of 0 or not finite).
    /// DOP853 is stable for `h|λ| ≲ 6`, so it needs at least `rate · scale / 6 ≈ 50` steps
    /// per time scale at the threshold, each of 12 evaluations: more than Radau5 spends on
    /// a smooth solution at the usual tolerances (`benches/stiff.rs`).
    pub fn resolve(self, rate: f64, scale: f64) -> Method {
        match self {
            Method::Auto if rate.is_finite() && rate * scale.abs() >= AUTO_STIFF_THRESHOLD => {
                Method::Radau5
            }
            Method::Auto => Method::Dop853,
            m => m,
        }
    }

    /// Polynomial degree of the dense output (order 4 / 7 for the explicit pairs, the cubic
    /// collocation polynomial for Radau5; `Auto` as DOP853, the larger).
    pub fn dense_degree(self) -> usize {
        match self {
            Method::Dopri5 => DOPRI5.dense_order,
            Method::Dop853 | Method::Auto => DOP853.dense_order,
            Method::Radau5 => 3,
        }
    }

    /// The method of a [`name`](Method::name).
    pub fn parse(name: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| Error::InvalidOption {
                field: "method",
                value: name.to_string(),
                allowed: "one of dopri5, dop853, radau5, auto",
            })
    }

    /// The coefficients of an explicit method (for inspection and for the order-condition
    /// tests); `None` for [`Method::Radau5`] and [`Method::Auto`].
    pub fn tableau(self) -> Option<&'static Tableau> {
        match self {
            Method::Dopri5 => Some(&DOPRI5),
            Method::Dop853 => Some(&DOP853),
            Method::Radau5 | Method::Auto => None,
        }
    }
}

/// Which solution of a neutral equation the solver computes when the initial data do not
/// match the equation at `t0` (`x(t0) ≠` the history's end value, or `x′(t0⁻) ≠ f` there).
///
/// Then `x′(t−τ)` has a jump at `t0 + τ` (an impulse, if `x` jumps at `t0`), and two
/// solutions are in use (Bellen & Zennaro 2003, §2.4; Hale & Verduyn Lunel 1993, ch. 9):
///
/// * [`Pointwise`](SolutionConcept::Pointwise): the equation holds pointwise on each side of
///   every breakpoint with the one-sided derivatives `x′(t−τ)`, the impulse is dropped and
///   `x` stays continuous (what dde23-type solvers, Mathematica's `NDSolve` and most
///   method-of-steps codes compute);
/// * [`Hale`](SolutionConcept::Hale): the equation is read as `d/dt 𝒟(x_t) = g(x_t)` with the
///   difference operator `𝒟` continuous in t, so `x` jumps at every breakpoint `t0 + kτ`
///   such that `𝒟(x(t⁺), x(t⁺−τ)) = 𝒟(x(t⁻), x(t⁻−τ))`. The system states this jump map
///   ([`NeutralDdeSystem::jump`](crate::NeutralDdeSystem::jump)); between breakpoints both
///   concepts solve the same equation.
///
/// With matching initial data (or a retarded equation) the two coincide. Serialised by its
/// [`name`](SolutionConcept::name) (`"pointwise"`, `"hale"`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum SolutionConcept {
    /// `x` continuous, the equation pointwise with one-sided lagged derivatives.
    #[default]
    Pointwise,
    /// Hale's solution: `𝒟(x_t)` continuous, `x` jumps at the breakpoints.
    Hale,
}

impl SolutionConcept {
    /// Both concepts.
    pub const ALL: [SolutionConcept; 2] = [SolutionConcept::Pointwise, SolutionConcept::Hale];

    /// The lower-case name (`"pointwise"`, `"hale"`).
    pub fn name(self) -> &'static str {
        match self {
            SolutionConcept::Pointwise => "pointwise",
            SolutionConcept::Hale => "hale",
        }
    }

    /// The concept of a [`name`](SolutionConcept::name).
    pub fn parse(name: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| Error::InvalidOption {
                field: "solution",
                value: name.to_string(),
                allowed: "one of hale (the difference operator continuous, x jumps at t0 + kτ), \
                          pointwise (x continuous, the impulse of x′(t−τ) dropped)",
            })
    }
}

impl std::fmt::Display for SolutionConcept {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A tolerance: one value for all components, or one per component.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Tolerance {
    /// Same tolerance for every component.
    Scalar(f64),
    /// One tolerance per component (length must equal the system dimension).
    PerComponent(Vec<f64>),
}

impl From<f64> for Tolerance {
    fn from(v: f64) -> Self {
        Tolerance::Scalar(v)
    }
}

impl From<Vec<f64>> for Tolerance {
    fn from(v: Vec<f64>) -> Self {
        Tolerance::PerComponent(v)
    }
}

impl Tolerance {
    pub(crate) fn expand(&self, dim: usize) -> Vec<f64> {
        match self {
            Tolerance::Scalar(v) => vec![*v; dim],
            Tolerance::PerComponent(v) => v.clone(),
        }
    }
}

/// Options of [`solve_ode`](crate::solve_ode) and [`solve_neutral`](crate::solve_neutral).
///
/// The error of a step is measured as in Hairer's codes: component `i` is scaled by
/// `atol_i + rtol_i · max(|x_i(t)|, |x_i(t+h)|)`, and a step is accepted when the RMS norm of
/// the scaled estimate is ≤ 1.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Options {
    /// Runge–Kutta method. Default [`Method::Dop853`]; [`Method::Auto`] chooses by the
    /// system's stiffness hint.
    pub method: Method,
    /// Relative tolerance, > 0 and finite. Default 1e-8.
    pub rtol: Tolerance,
    /// Absolute tolerance, ≥ 0 and finite. Default 1e-10.
    pub atol: Tolerance,
    /// First step size (magnitude); `None` selects it with Hairer's algorithm.
    pub h_init: Option<f64>,
    /// Largest step size (magnitude), > 0. Default unbounded. For delay equations the step
    /// never exceeds τ whatever this says (steps end on the breakpoints t0 + kτ).
    pub h_max: f64,
    /// Constant step size without error control (the last step before a stop is shortened).
    /// Meant for convergence studies; `None` (default) means adaptive steps.
    pub fixed_step: Option<f64>,
    /// Limit on attempted steps (accepted + rejected), ≥ 1. Default 100 000.
    pub max_steps: usize,
    /// Limit on stored accepted steps, ≥ 1, so that a diverging run stops with
    /// [`Error::OutputLimit`] instead of exhausting memory. Default 1 000 000.
    pub max_stored_steps: usize,
    /// PI-controller stabilisation β (Hairer's `beta`), in [0, 0.2]. Default 0.04. Not used
    /// by [`Method::Radau5`] (RADAU5's predictive controller has no such parameter).
    pub beta: f64,
    /// Safety factor of the step-size controller, in (0, 1). Default 0.9.
    pub safety: f64,
    /// Stop early once the solution has settled ([`Settle`]); `None` (default) runs to
    /// `t_end`. The time is in [`Solution::settled_at`](crate::Solution::settled_at).
    pub settle: Option<Settle>,
    /// Which solution of a neutral equation ([`solve_neutral`](crate::solve_neutral)) with
    /// initial data that do not match at t0. Default [`SolutionConcept::Pointwise`];
    /// [`SolutionConcept::Hale`] needs a system that states its jump map. ODEs ignore it.
    pub solution: SolutionConcept,
}

/// A run has *settled* at t when `|x_i| ≤ threshold` for every `i` in `components` at every
/// accepted step (and at the start) in `[t − window, t]`; the solver then stops at t.
#[derive(Debug, Clone, PartialEq)]
pub struct Settle {
    /// Components watched (indices into the state), at least one, each < dim.
    pub components: Vec<usize>,
    /// Largest |x_i| counted as settled, > 0 and finite.
    pub threshold: f64,
    /// How long the components must stay within `threshold`, > 0 and finite.
    pub window: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: Tolerance::Scalar(1e-8),
            atol: Tolerance::Scalar(1e-10),
            h_init: None,
            h_max: f64::INFINITY,
            fixed_step: None,
            max_steps: 100_000,
            max_stored_steps: 1_000_000,
            beta: 0.04,
            safety: 0.9,
            settle: None,
            solution: SolutionConcept::Pointwise,
        }
    }
}

impl Options {
    /// Default options with the given method and scalar tolerances.
    pub fn new(method: Method, rtol: f64, atol: f64) -> Self {
        Self {
            method,
            rtol: rtol.into(),
            atol: atol.into(),
            ..Self::default()
        }
    }

    /// Default options with the given method and a constant step (no error control).
    pub fn fixed(method: Method, h: f64) -> Self {
        Self {
            method,
            fixed_step: Some(h),
            ..Self::default()
        }
    }
}

fn invalid(field: &'static str, value: impl std::fmt::Debug, allowed: &'static str) -> Error {
    Error::InvalidOption {
        field,
        value: format!("{value:?}"),
        allowed,
    }
}

/// Options checked once, expanded to per-component vectors.
pub(crate) struct Checked {
    pub rtol: Vec<f64>,
    pub atol: Vec<f64>,
}

pub(crate) fn validate(
    opts: &Options,
    dim: usize,
    t0: f64,
    x0: &[f64],
    t_end: f64,
) -> Result<Checked, Error> {
    if dim == 0 {
        return Err(invalid("dim", dim, "the system dimension must be ≥ 1"));
    }
    if x0.len() != dim {
        return Err(invalid(
            "x0.len()",
            x0.len(),
            "must equal the system dimension dim()",
        ));
    }
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(invalid("x0", x0[i], "every component must be finite"));
    }
    if !t0.is_finite() {
        return Err(invalid("t0", t0, "must be finite"));
    }
    if !t_end.is_finite() || t_end == t0 {
        return Err(invalid("t_end", t_end, "must be finite and differ from t0"));
    }
    let check_tol = |tol: &Tolerance, field: &'static str, ok: fn(f64) -> bool, allowed| {
        if let Tolerance::PerComponent(v) = tol {
            if v.len() != dim {
                return Err(invalid(
                    field,
                    format!("vector of length {}", v.len()),
                    "per-component tolerance must have one entry per component",
                ));
            }
        }
        let v = tol.expand(dim);
        match v.iter().find(|&&x| !ok(x)) {
            Some(bad) => Err(invalid(field, *bad, allowed)),
            None => Ok(v),
        }
    };
    let rtol = check_tol(
        &opts.rtol,
        "rtol",
        |x| x.is_finite() && x > 0.0,
        "must be > 0 and finite",
    )?;
    let atol = check_tol(
        &opts.atol,
        "atol",
        |x| x.is_finite() && x >= 0.0,
        "must be ≥ 0 and finite",
    )?;
    if let Some(h) = opts.h_init {
        if !(h.is_finite() && h > 0.0) {
            return Err(invalid("h_init", h, "must be > 0 and finite (a magnitude)"));
        }
    }
    if opts.h_max.is_nan() || opts.h_max <= 0.0 {
        return Err(invalid(
            "h_max",
            opts.h_max,
            "must be > 0 (may be infinite)",
        ));
    }
    if let Some(h) = opts.fixed_step {
        if !(h.is_finite() && h > 0.0) {
            return Err(invalid(
                "fixed_step",
                h,
                "must be > 0 and finite (a magnitude)",
            ));
        }
    }
    if opts.max_steps == 0 {
        return Err(invalid("max_steps", opts.max_steps, "must be ≥ 1"));
    }
    if opts.max_stored_steps == 0 {
        return Err(invalid(
            "max_stored_steps",
            opts.max_stored_steps,
            "must be ≥ 1",
        ));
    }
    if !(0.0..=0.2).contains(&opts.beta) {
        return Err(invalid("beta", opts.beta, "must lie in [0, 0.2]"));
    }
    if !(opts.safety > 0.0 && opts.safety < 1.0) {
        return Err(invalid("safety", opts.safety, "must lie in (0, 1)"));
    }
    if let Some(st) = &opts.settle {
        if st.components.is_empty() {
            return Err(invalid(
                "settle.components",
                0.0,
                "watch at least one component",
            ));
        }
        if let Some(&c) = st.components.iter().find(|&&c| c >= dim) {
            return Err(invalid(
                "settle.components",
                c as f64,
                "each watched component must be an index below the system's dimension",
            ));
        }
        if !(st.threshold.is_finite() && st.threshold > 0.0) {
            return Err(invalid(
                "settle.threshold",
                st.threshold,
                "must be > 0 and finite",
            ));
        }
        if !(st.window.is_finite() && st.window > 0.0) {
            return Err(invalid(
                "settle.window",
                st.window,
                "must be > 0 and finite (s)",
            ));
        }
    }
    Ok(Checked { rtol, atol })
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
