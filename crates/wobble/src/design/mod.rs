//! Where to stand and which board (issue 16, item 2): for a rider (h, m, τ) on a board
//! (l, κ, s_t, a), the gains (P, D) that give the largest delay margin at each speed,
//! that margin, the area of the stable P–D region at the rider's τ, and, over two board
//! or stance parameters, the highest speed at which the rider keeps a delay margin of at
//! least X % above their τ with the best gains.
//!
//! # Scaling
//! In the dimensionless gains p̃ = P (α_st² + α_V²θ_h)/(s_t α_g²) (3.4.14) and
//! q = D (α_st² + α_V²θ_h)/(s_t α_g) the quasi-polynomial (3.4.8) divided by α_g² is
//! (1 + (q/r) e^{−λ̃τ̃}) λ̃² + (q + p̃/r) e^{−λ̃τ̃} λ̃ + p̃ e^{−λ̃τ̃} − 1 with λ̃ = λ/α_g,
//! τ̃ = α_g τ: the board and the speed enter only through r (3.4.14) (d̃ = q/r, and
//! r = ±∞ when α_V θ_a = 0). So the best dimensionless margin τ̃*(r) is a function of r
//! alone, which is what makes the highest-speed chart cheap: the set of r at which the
//! rider keeps the margin is found once ([`margin_set`]), and each chart point only asks
//! at which speeds its r(V) lies in that set (a quadratic in V). This holds for the
//! undamped board only: with truck damping c_t > 0 the equation is retarded and depends on
//! c_t as well, so a chart with damped trucks scans the speeds directly ([`ChartMethod`]).
//!
//! # The gains that maximise the delay margin
//! The delay margin of a gain pair is [`crate::linear::delay_margin`]: the smallest τ at
//! which a root of (3.4.8) reaches the imaginary axis, starting from the undelayed PD
//! skater (0 when the PD skater is not stable or |d̃| ≥ 1). For p̃ > 1 and |d̃| < 1 a root
//! always crosses (the crossing polynomial of [`crate::linear::critical::delay_crossings`]
//! is negative at ω = 0 and positive at ω → ∞), so the margin is finite.
//!
//! Its supremum over all gains lies on the saddle-node line p̃ = 1 (P = P_c, (3.3.14)):
//! as τ grows to the largest τ admitting a stable domain (3.4.28) the domain shrinks to
//! the start (3.4.25) of the Hopf curve, on that line. Gains on the line leave a zero
//! root (no static margin), so the search keeps P ≥ (1 + `static_margin`) P_c.
//!
//! The margin over (p̃, q) is only piecewise smooth (the smallest of the crossing delays
//! of two frequencies, each wrapped modulo 2π/ω) and can have several local maxima. The
//! search is therefore global first and local second ([`maximise`]): the margin on a
//! `grid × grid` lattice over the box p̃ ∈ [1 + static_margin, 1 + static_margin + 4],
//! q ∈ [−6, 6] ∩ {|q| < |r|}, then a compass (pattern) search, which needs no gradient,
//! from each of the best `seeds` lattice local maxima, keeping the best end point.
//! `tests/all/design.rs` checks it against a brute-force lattice 10× finer and against the
//! closed form (3.4.28).
//!
//! # The stable region's area
//! The region is the set of gains stable at every delay in [0, τ] (delay margin > τ):
//! counted on a `area_grid × area_grid` lattice of cell centres over a box that grows
//! (doubling) until the region no longer touches an open side, then recounted on a
//! lattice over the region's bounding box; the area is in N m · N m s.
#![allow(non_snake_case)]

use crate::error::ParamError;
use crate::executor::{self, ExecError};
use crate::groups::Groups;
use crate::params::Params;
use crate::sweep::{SweepAxis, SweepError};
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use wobble_fmt::num;

/// Why a design could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A parameter point that does not validate.
    #[error("{at}: {source}")]
    Param {
        /// Where (e.g. `V = 3`).
        at: String,
        /// Why.
        #[source]
        source: ParamError,
    },
    /// A bad axis.
    #[error(transparent)]
    Axis(#[from] SweepError),
    /// A bad thread count.
    #[error(transparent)]
    Exec(#[from] ExecError),
    /// A bad option.
    #[error("{field} = {value}: {allowed}")]
    Option {
        /// The option.
        field: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

fn bad(
    field: &'static str,
    value: impl std::fmt::Display,
    allowed: impl Into<String>,
) -> DesignError {
    DesignError::Option {
        field,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

mod area;
mod chart;
mod over_speed;
mod search;

use area::*;
pub use chart::*;
pub use over_speed::*;
pub use search::*;
