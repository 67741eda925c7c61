//! Typed errors. Nothing in this crate panics on user input: every failure is one of these.

use thiserror::Error;

/// Failure reported by a right-hand side (for instance a model that is singular at a state).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{message}")]
pub struct RhsError {
    /// What went wrong, in the model's words.
    pub message: String,
}

impl RhsError {
    /// An error with the given message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// Every way an integration can fail.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// An option or argument is outside its allowed range; `field` names it.
    #[error("invalid `{field}` = {}: {allowed}", wobble_fmt::value(value))]
    InvalidOption {
        /// Name of the option or argument.
        field: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The step size fell below the resolution of `t` (a singularity, or a stiff problem).
    #[error("step size underflow at t = {}: h = {}", wobble_fmt::num(*t), wobble_fmt::num(*h))]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The step size that could not be taken.
        h: f64,
    },
    /// The Newton iteration of an implicit method did not converge on a step of fixed size
    /// ([`Options::fixed_step`](crate::Options::fixed_step)); adaptive runs reject the step
    /// and retry with a smaller one instead. An iterate where `f` is not finite is
    /// [`Error::NonFiniteDerivative`] instead.
    #[error("Newton iteration failed at t = {} with the fixed step h = {}", wobble_fmt::num(*t), wobble_fmt::num(*h))]
    NewtonFailure {
        /// Time of the step start.
        t: f64,
        /// The step size.
        h: f64,
    },
    /// A stage or solution value became NaN or infinite. Inside an adaptive step this
    /// rejects the step (h shrinks); it is the error once h underflows, or at once with a
    /// fixed step or at a state already accepted (a jump map's right limit).
    #[error("non-finite state component {component} at t = {}", wobble_fmt::num(*t))]
    NonFiniteState {
        /// Time at which it was produced.
        t: f64,
        /// Component index.
        component: usize,
    },
    /// The right-hand side returned NaN or infinity. At a stage of an adaptive step (every
    /// method, Radau's Newton iterates too) this rejects the step and h shrinks; it is the
    /// error, with the stage's `t`, once h underflows (instead of
    /// [`Error::StepSizeUnderflow`]), or at once with a fixed step or at an accepted state
    /// (the start, a breakpoint).
    #[error("non-finite derivative component {component} at t = {}", wobble_fmt::num(*t))]
    NonFiniteDerivative {
        /// Time of the evaluation.
        t: f64,
        /// Component index.
        component: usize,
    },
    /// The initial history of a delay equation returned NaN or infinity.
    #[error("non-finite initial history (component {component}) at t = {}", wobble_fmt::num(*t))]
    NonFiniteHistory {
        /// Time at which the history was evaluated.
        t: f64,
        /// Component index (of `x` or of `x′`).
        component: usize,
    },
    /// An event function returned NaN or infinity.
    #[error("event function {index} is not finite at t = {}", wobble_fmt::num(*t))]
    NonFiniteEvent {
        /// Time of the evaluation.
        t: f64,
        /// Index of the event in the slice passed in.
        index: usize,
    },
    /// More than `max_steps` steps (accepted + rejected) were needed.
    #[error("maximum number of steps ({max_steps}) exceeded at t = {}", wobble_fmt::num(*t))]
    MaxStepsExceeded {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// The stored output reached `max_stored_steps`.
    #[error("stored output limit ({limit} steps) reached at t = {}", wobble_fmt::num(*t))]
    OutputLimit {
        /// Time reached.
        t: f64,
        /// The limit.
        limit: usize,
    },
    /// The right-hand side reported a failure.
    #[error("right-hand side failed at t = {}: {message}", wobble_fmt::num(*t))]
    Rhs {
        /// Time of the failing evaluation.
        t: f64,
        /// The system's message.
        message: String,
    },
    /// `Solution::eval` was asked for a time outside the integrated range.
    #[error("t = {} is outside the solution range [{}, {}]", wobble_fmt::num(*t), wobble_fmt::num(*t_min), wobble_fmt::num(*t_max))]
    OutOfRange {
        /// Requested time.
        t: f64,
        /// Lower end of the range.
        t_min: f64,
        /// Upper end of the range.
        t_max: f64,
    },
}
