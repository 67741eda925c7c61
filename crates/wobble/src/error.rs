//! Typed errors of the library. Every message names the field, the value and what is
//! allowed, so a command-line front end can print it on one line.

use thiserror::Error;
use wobble_fmt::{echo, exact, num};

/// An invalid parameter, parameter file or parameter override.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// An analysis that does not take this model variant
    /// ([`crate::capability::require`]).
    #[error(transparent)]
    Unsupported(#[from] crate::capability::Unsupported),
    /// A delay given explicitly to a model without one
    /// ([`crate::resolve::Resolved::reject_delay_without_model`]).
    #[error("tau = {}: the model `{model}` has no delay; use the model delayed-pd, or leave tau out", num(*tau))]
    DelayWithoutModel {
        /// The delay given.
        tau: f64,
        /// The model's name.
        model: &'static str,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{field} = {}: must be a finite number", num(*value))]
    NotFinite {
        /// The field or argument.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A number outside its allowed range (printed with every digit, [`exact`]: a value
    /// just outside a bound must not read as the bound).
    #[error("{field} = {}: {allowed}", exact(*value))]
    OutOfRange {
        /// The field or argument.
        field: String,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// A choice (a name, not a number) that the other parameters do not fit, e.g.
    /// `kernel = "gamma"` without its `kernel_order`.
    #[error("{field} = \"{}\": {allowed}", echo(value))]
    Choice {
        /// The field.
        field: String,
        /// The name given.
        value: String,
        /// What it needs or allows.
        allowed: String,
    },
    /// A key that is not a parameter.
    #[error("unknown key `{}`{}{}", echo(key), at_line(*line), suggestion_text(suggestion))]
    UnknownKey {
        /// The key.
        key: String,
        /// The nearest valid key, if one is close.
        suggestion: Option<String>,
        /// Line in the file, if known.
        line: Option<usize>,
    },
    /// A value of the wrong type (e.g. a string where a number is needed).
    #[error("{}: expected {expected}, found {}{}", echo(field), echo(found), at_line(*line))]
    WrongType {
        /// The field or argument.
        field: String,
        /// The type expected.
        expected: String,
        /// The type found.
        found: String,
        /// Line in the file, if known.
        line: Option<usize>,
    },
    /// One parameter given twice in one source, under two names (`tau` and `τ`, `sigma`
    /// and `initial.sigma`) or the same one twice (two `--set V=…`): which one counts
    /// would be a guess.
    #[error(
        "`{}`{} and `{}`{} both set {key}: give it once",
        echo(first),
        at_line(lines[0]),
        echo(second),
        at_line(lines[1])
    )]
    Repeated {
        /// The parameter's key ([`crate::params::canonical_key`]).
        key: String,
        /// The first name it was given under.
        first: String,
        /// The second.
        second: String,
        /// Lines of the first and the second in the file, if known (boxed: every error
        /// that holds a ParamError stays small).
        lines: Box<[Option<usize>; 2]>,
    },
    /// A parameter file's key that names a parameter in the wrong place (an initial
    /// condition at the top level, or a quoted key with a dot in it).
    #[error("`{}`{}: {allowed}", echo(key), at_line(*line))]
    Misplaced {
        /// The key as written.
        key: String,
        /// Line in the file, if known.
        line: Option<usize>,
        /// Where it belongs.
        allowed: String,
    },
    /// A TOML syntax error.
    #[error("TOML syntax error at line {line}, column {column}: {}", echo(message))]
    Syntax {
        /// Line in the file, if known.
        line: usize,
        /// Column in the line.
        column: usize,
        /// What the parser says.
        message: String,
    },
    /// A `--set` argument that is not `KEY=VALUE`.
    #[error("--set {}: expected KEY=VALUE, e.g. --set V=3.5", echo(arg))]
    BadOverride {
        /// The argument as given.
        arg: String,
    },
    /// A case name that is not a built-in preset.
    #[error("unknown case `{}`; the built-in cases are: {valid}", echo(name))]
    UnknownCase {
        /// The name as given.
        name: String,
        /// The valid names.
        valid: String,
    },
    /// A model name that is not known.
    #[error("unknown model `{}`; the models are: {valid}", echo(name))]
    UnknownModel {
        /// The name as given.
        name: String,
        /// The valid names.
        valid: String,
    },
}

fn at_line(line: Option<usize>) -> String {
    match line {
        Some(l) => format!(" (line {l})"),
        None => String::new(),
    }
}

fn suggestion_text(s: &Option<String>) -> String {
    match s {
        Some(k) => format!("; did you mean `{k}`?"),
        None => String::new(),
    }
}

/// A right-hand side that cannot be evaluated at the given state.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The implicit equation of the PD skater (3.3.5a) is singular: B(φ, σ) of (3.3.6) is zero,
    /// so σ̇ is not determined.
    #[error(
        "the PD model is singular at φ = {}, σ = {}: B(φ, σ) of (3.3.6) = {} \
         (1 + d̃·cos φ/(1 + m_c²) must not vanish; d̃ = {})",
        num(*phi), num(*sigma), num(*b), num(*d_tilde)
    )]
    SingularPd {
        /// φ \[rad\].
        phi: f64,
        /// σ [rad/s].
        sigma: f64,
        /// B of the mass matrix there.
        b: f64,
        /// d̃ = α_V θ_a d (3.4.14).
        d_tilde: f64,
    },
    /// The self-balancing model's mass matrix B(φ) of (2.1.37b) vanishes.
    #[error("the self-balancing model is singular at φ = {}: B(φ) of (2.1.37b) = {}", num(*phi), num(*b))]
    SingularSelfBalancing {
        /// φ \[rad\].
        phi: f64,
        /// B of the mass matrix there.
        b: f64,
    },
    /// A delayed model was evaluated without the state at t − τ.
    #[error("the delayed model needs the state and its derivative at t − τ")]
    MissingLag,
    /// A model that needs a positive spring stiffness got another.
    #[error("s_t = {}: the controlled models need s_t > 0 (m_c = M_c/s_t, eq. 3.1.14)", num(*s_t))]
    NeedsSpring {
        /// The spring stiffness s_t [N m/rad].
        s_t: f64,
    },
    /// Parameters the model cannot take (c_t > 0 without board balance,
    /// [`crate::ModelKind::check_params`]).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A user control law failed ([`crate::controller::Controller`]).
    #[error(transparent)]
    Law(#[from] crate::controller::LawError),
    /// A state or control value that is not finite.
    #[error("{what} is not finite at t = {}", num(*t))]
    NotFinite {
        /// The quantity.
        what: String,
        /// The time \[s\].
        t: f64,
    },
}
