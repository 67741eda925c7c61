//! The options of a run and why a run could not be made.

use crate::error::ModelError;
use wobble_ode::Method;

/// Options of a simulation: end time, tolerances, method, the fall stop, the memory limit.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// End time \[s\], > 0.
    pub t_end: f64,
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, ≥ 0.
    pub atol: f64,
    /// Runge–Kutta pair (DOP853 by default; DOPRI5 for loose tolerances).
    pub method: Method,
    /// Stop when the skater falls, |φ| = π/2 (the thesis: "the simulation is unrealistic
    /// if |φ| > π/2").
    pub stop_at_fall: bool,
    /// Limit on stored steps, so a diverging run stops instead of filling memory.
    pub max_stored_steps: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            t_end: 20.0,
            rtol: 1e-8,
            atol: 1e-10,
            method: Method::Dop853,
            stop_at_fall: true,
            max_stored_steps: 2_000_000,
        }
    }
}

impl SimOptions {
    /// Check every field; the first one out of range is the error.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return Err(SimError::invalid(
                "t_end",
                self.t_end,
                "the end time must be a finite number > 0 s",
            ));
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return Err(SimError::invalid(
                "rtol",
                self.rtol,
                "the relative tolerance must be > 0",
            ));
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return Err(SimError::invalid(
                "atol",
                self.atol,
                "the absolute tolerance must be ≥ 0",
            ));
        }
        Ok(())
    }

    /// The solver options: method and tolerances, at most `max_stored_steps` stored steps
    /// and four times as many in all.
    pub(crate) fn solver(&self) -> wobble_ode::Options {
        let mut o = wobble_ode::Options::new(self.method, self.rtol, self.atol);
        o.max_stored_steps = self.max_stored_steps;
        o.max_steps = self.max_stored_steps.saturating_mul(4);
        o
    }
}

/// Why a simulation could not run or finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A setting out of range.
    #[error("{field} = {value}: {allowed}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value, formatted.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The model cannot be built (e.g. s_t = 0 for a controlled model).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The integrator failed (singular right-hand side, step-size underflow, limits…).
    #[error("integration failed: {0}")]
    Solver(#[from] wobble_ode::Error),
    /// The parameters do not pass [`crate::Params::validate`].
    #[error(transparent)]
    Param(#[from] crate::error::ParamError),
}

impl SimError {
    pub(crate) fn invalid(
        field: &'static str,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        SimError::InvalidOption {
            field,
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
