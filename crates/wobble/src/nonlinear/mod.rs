//! Nonlinear analysis of the self-balancing boards, §2.1.6 and §2.2.5–2.2.6.
//!
//! Everything here rests on one scalar function, the *static balance* of the skater at rest
//! (σ = 0) in the constant-speed model (2.2.9a):
//!
//! F(φ) = α_g² sin φ − α_st² S(φ) + ½ α_V² θ_h sin 2φ (θ_h sin²φ − 1),
//!
//! whose zeros are the equilibria (2.2.23) = (2.1.51), S = sinh or the linear spring law
//! ([`crate::SpringLaw`]). Dividing by α_st² gives the energy-ratio form (2.2.24) with
//! ζ_g, ζ_V of (2.2.25). [`Balance`] holds F and its derivatives in either scaling.
//!
//! | module | what | thesis |
//! |---|---|---|
//! | [`equilibria`] | every equilibrium in φ ∈ [−π/2, π/2], Jacobian, eigenvalues, type | (2.2.22)–(2.2.23), (2.2.19); (2.1.48)–(2.1.51), (2.1.41) |
//! | [`domains`] | the (ζ_g, ζ_V) plane: boundaries, classifier I–V, domain maps | (2.2.24)–(2.2.31), Fig 2.7, Table 2.2 |
//! | [`continuation`] | bifurcation diagrams φ* against V, s_t, ζ_V; folds, pitchforks | (2.1.47), (2.2.28), (2.2.29) |
//! | [`bendixson()`] | the Bendixson function | (2.2.32)–(2.2.33) |
//! | [`portrait`] | data for phase portraits: separatrix seeds, c₂ levels, f and g | Figs 2.6, 2.8, B.1, B.2; (2.2.18), (2.2.26)–(2.2.27) |
//!
//! Nothing here panics on user input: invalid parameters give a [`NonlinearError`] naming
//! the field, the value and the allowed range; outputs are never NaN.

pub mod balance;
pub mod bendixson;
pub mod continuation;
pub mod domains;
pub mod equilibria;
pub mod portrait;
mod roots;
pub mod trajectory;

pub use balance::Balance;
pub use bendixson::{bendixson, bendixson_numerical};
pub use continuation::{
    bifurcation_diagram, BifurcationDiagram, BranchKind, BranchPoint, ContinuationParameter,
    EquilibriumBranch, EquilibriumContinuationOptions, PitchforkDirection, SpecialPoint,
    SpecialPointKind, StopReason,
};
pub use domains::{
    classify_domain, domain_map, stability_line_zeta_v, tangency_curve, tangency_point,
    tangency_point_thesis, tangency_zeta_g, zeta_structure, Domain, DomainMap, OriginStability,
    Structure, EDGE_ZETA_G, TANGENCY_START_ZETA_V,
};
pub use equilibria::{
    constant_speed_equilibria, self_balancing_equilibria, ConstantSpeedEquilibrium,
    EquilibriumType, SelfBalancingEquilibrium, Stability,
};
pub use portrait::{
    c2_grid, graphical_solution, separatrix_seeds, C2Grid, GraphicalSolution, PortraitOptions,
    SeparatrixSeed, DEFAULT_PORTRAIT_RESOLUTION,
};
pub use trajectory::{trajectory, Planar, Stops};

use crate::error::ParamError;
use thiserror::Error;

/// An invalid input to the nonlinear analysis. Every message names the field, the value and
/// what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum NonlinearError {
    /// The parameter set itself is invalid ([`crate::Params::validate`]).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A number that must be finite is NaN or infinite.
    #[error("{field} = {}: must be a finite number", wobble_fmt::num(*value))]
    NotFinite {
        /// The argument.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A number outside its allowed range.
    #[error("{field} = {}: {allowed}", wobble_fmt::num(*value))]
    OutOfRange {
        /// The argument.
        field: String,
        /// Its value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A parameter equilibrium branches are not continued in (P, D belong to orbit branches).
    #[error("cannot continue equilibria in `{name}`; allowed: {allowed}")]
    UnknownParameter {
        /// The parameter's key.
        name: String,
        /// The parameters that can be continued.
        allowed: String,
    },
}

/// Check that `value` is finite.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, NonlinearError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NonlinearError::NotFinite {
            field: field.into(),
            value,
        })
    }
}

/// Check that `value` is finite and satisfies `ok`, else an [`NonlinearError::OutOfRange`].
pub(crate) fn check(
    field: &str,
    value: f64,
    ok: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<f64, NonlinearError> {
    finite(field, value)?;
    if ok(value) {
        Ok(value)
    } else {
        Err(NonlinearError::OutOfRange {
            field: field.into(),
            value,
            allowed: allowed.into(),
        })
    }
}
