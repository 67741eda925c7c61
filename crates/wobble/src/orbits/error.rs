//! Why an orbit computation could not start or finish.

use crate::error::{ModelError, ParamError};
use crate::linear::StabilityError;
use crate::simulate::SimError;

/// Why an orbit computation could not start or finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OrbitError {
    /// A setting out of range.
    #[error("{field} = {}: {allowed}", wobble_fmt::value(value))]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value, formatted.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A parameter name that cannot be continued.
    #[error("cannot continue in `{name}`; allowed: {allowed}")]
    UnknownParameter {
        /// The name as given.
        name: String,
        /// The parameters that can be continued.
        allowed: &'static str,
    },
    /// The parameters at a continuation value are not valid.
    #[error("{}", param_message(param, *value, source))]
    Param {
        /// The parameter.
        param: &'static str,
        /// Its value.
        value: f64,
        /// Why its value is invalid.
        source: ParamError,
    },
    /// The parameters given are not valid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The model cannot be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The linear analysis failed.
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// No Hopf point in the requested range.
    #[error("no Hopf point for {param} in [{}, {}]: {detail}", wobble_fmt::num(*from), wobble_fmt::num(*to))]
    NoHopf {
        /// The parameter.
        param: &'static str,
        /// Start of the range.
        from: f64,
        /// End of the range.
        to: f64,
        /// What went wrong.
        detail: String,
    },
    /// Newton's method did not converge for a single orbit.
    #[error(
        "the orbit did not converge: {detail} after {iterations} Newton iterations \
             (collocation residual {residual:e})"
    )]
    NoConvergence {
        /// What went wrong.
        detail: String,
        /// Newton iterations done.
        iterations: usize,
        /// The last collocation residual.
        residual: f64,
    },
    /// The initial guess or simulation gives no oscillation to start from.
    #[error("no periodic orbit to start from: {0}")]
    NoOscillation(String),
    /// The multipliers could not be computed.
    #[error("Floquet multipliers failed: {0}")]
    Floquet(String),
    /// Simulation (the check of an orbit, or a start from a simulation) failed.
    #[error("simulation: {0}")]
    Simulation(#[from] SimError),
}

pub(super) fn invalid(
    field: &'static str,
    value: impl std::fmt::Display,
    allowed: impl Into<String>,
) -> OrbitError {
    OrbitError::InvalidOption {
        field,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// `P = 1e300: why`, without saying `P = 1e300` twice when the reason already starts so.
fn param_message(param: &str, value: f64, source: &ParamError) -> String {
    let head = format!("{param} = {}", wobble_fmt::num(value));
    let why = source.to_string();
    if why.starts_with(&head) {
        why
    } else {
        format!("{head}: {why}")
    }
}
