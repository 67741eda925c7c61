//! Typed errors of the crate.

use thiserror::Error;

/// Everything that can go wrong in `wobble-spectrum`.
///
/// Every variant names the offending value and, where there is one, the allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SpectrumError {
    /// A polynomial was given no coefficients at all, or only zeros where a degree was needed.
    #[error("polynomial is zero: {0}")]
    ZeroPolynomial(&'static str),
    /// A coefficient, matrix entry or parameter is NaN or infinite.
    #[error("non-finite value in {what}: {value}")]
    NonFinite {
        /// Which input held the value.
        what: &'static str,
        /// The value itself.
        value: f64,
    },
    /// The delay is negative or not finite.
    #[error("delay tau = {} is invalid; it must be finite and >= 0", wobble_fmt::num(*.0))]
    InvalidDelay(f64),
    /// Matrices of a delay equation do not have matching square shapes.
    #[error("matrix {what} is {rows}x{cols}, expected {n}x{n}")]
    Shape {
        /// Which matrix.
        what: &'static str,
        /// Its row count.
        rows: usize,
        /// Its column count.
        cols: usize,
        /// The expected dimension.
        n: usize,
    },
    /// deg Q > deg P in a quasi-polynomial P(λ) + Q(λ)e^{-λτ}: an advanced equation.
    #[error("deg Q = {deg_q} exceeds deg P = {deg_p}; only retarded or neutral quasi-polynomials are supported")]
    Advanced {
        /// Degree of P.
        deg_p: usize,
        /// Degree of Q.
        deg_q: usize,
    },
    /// The difference operator is not exponentially stable: |c| >= 1 (scalar) or ρ(C) >= 1.
    /// Infinitely many roots then lie at or right of Re λ = ln|c|/τ >= 0, so root counts
    /// and rightmost roots are not defined.
    #[error("neutral difference operator not stable: |leading ratio| = {} must be < 1", wobble_fmt::num(*ratio))]
    UnstableDifferenceOperator {
        /// |q_n / p_n| or ρ(C).
        ratio: f64,
    },
    /// I − C is singular, so the τ = 0 limit is not an ODE.
    #[error("I - C is singular (pivot {pivot:e}); the tau = 0 system is not an explicit ODE")]
    SingularDifferenceMatrix {
        /// Smallest pivot found.
        pivot: f64,
    },
    /// Too few collocation nodes.
    #[error("number of Chebyshev nodes N = {0} is too small; need N >= 2")]
    TooFewNodes(usize),
    /// The dense eigenvalue solver did not converge.
    #[error("eigenvalue solver did not converge on a {0}x{0} matrix")]
    EigenNoConvergence(usize),
    /// The argument-principle bookkeeping did not land on an integer: the input is too
    /// close to a root on the imaginary axis for the requested tolerance.
    #[error("root count failed: winding {winding} is not close to an integer")]
    CountFailed {
        /// The computed (non-integer) winding, in units of π.
        winding: f64,
    },
    /// The matrix root count ([`crate::count_unstable_matrix`]) was given a neutral
    /// equation (C ≠ 0); it counts retarded ones.
    #[error("the matrix root count needs a retarded equation (C = 0); this one is neutral")]
    NeutralMatrixCount,
    /// An input of the several-delay forms ([`crate::MultiQuasiPolynomial`],
    /// [`crate::SkaterPlant`], [`crate::TwoDelayCrossing`]) is outside its allowed range:
    /// names the field, the value and what is allowed.
    #[error("{field} = {} is invalid; allowed: {allowed}", wobble_fmt::num(*.value))]
    InvalidInput {
        /// The offending input, e.g. `"delay h_2"` or `"kernel order n"`.
        field: String,
        /// Its value (a degree or an order is reported as a number too).
        value: f64,
        /// What is allowed, e.g. `"finite and >= 0"`.
        allowed: String,
    },
    /// No characteristic root could be located and certified.
    #[error("rightmost root search failed: {0}")]
    RootSearchFailed(&'static str),
}

/// Short alias used throughout the crate.
pub type Result<T> = std::result::Result<T, SpectrumError>;

pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(SpectrumError::NonFinite { what, value }),
        None => Ok(()),
    }
}

pub(crate) fn check_delay(tau: f64) -> Result<()> {
    if tau.is_finite() && tau >= 0.0 {
        Ok(())
    } else {
        Err(SpectrumError::InvalidDelay(tau))
    }
}

/// `InvalidInput` with the given field, value and allowed range.
pub(crate) fn invalid(
    field: impl Into<String>,
    value: f64,
    allowed: impl Into<String>,
) -> SpectrumError {
    SpectrumError::InvalidInput {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}
