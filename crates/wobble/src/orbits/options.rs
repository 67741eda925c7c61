//! The settings of orbits and continuation, and the parameter a branch is continued in
//! ([`ContinuationParameter`], shared with the equilibrium branches).

use super::error::{invalid, OrbitError};
use crate::params::Params;
use serde::Serialize;

pub use crate::params::ContinuationParameter;

/// Read the parameter an orbit branch is continued in: one of
/// [`ContinuationParameter::ORBITS`] (`P`, `D`, `V`), by key or symbol.
pub fn orbit_parameter(name: &str) -> Result<ContinuationParameter, OrbitError> {
    ContinuationParameter::parse(name)
        .filter(|p| ContinuationParameter::ORBITS.contains(p))
        .ok_or_else(|| OrbitError::UnknownParameter {
            name: name.to_string(),
            allowed: "P, D, V",
        })
}

/// Refuse a parameter orbits are not continued in (s_t, ζ_V belong to equilibrium branches).
pub(super) fn check_orbit_parameter(param: ContinuationParameter) -> Result<(), OrbitError> {
    if ContinuationParameter::ORBITS.contains(&param) {
        Ok(())
    } else {
        Err(OrbitError::UnknownParameter {
            name: param.key().to_string(),
            allowed: "P, D, V",
        })
    }
}

/// `base` with `param` set to `value`, validated ([`OrbitError::Param`] names the parameter).
/// The orbits are of the neutral skater, so damped trucks (c_t > 0) are refused.
pub fn with_parameter(
    param: ContinuationParameter,
    base: &Params,
    value: f64,
) -> Result<Params, OrbitError> {
    let p = validated_with(param, base, value)?;
    p.undamped_only("the periodic orbits (Fourier collocation of the neutral (3.4.3))")
        .map_err(|source| OrbitError::Param {
            param: param.key(),
            value,
            source,
        })?;
    Ok(p)
}

/// `base` with `param` set to `value` ([`ContinuationParameter::with`]), validated
/// ([`OrbitError::Param`] names the parameter); damped trucks allowed (the Hopf normal form
/// of [`DampedSkater`](super::DampedSkater)).
pub(super) fn validated_with(
    param: ContinuationParameter,
    base: &Params,
    value: f64,
) -> Result<Params, OrbitError> {
    let p = param.with(base, value);
    p.validate().map_err(|source| OrbitError::Param {
        param: param.key(),
        value,
        source,
    })?;
    Ok(p)
}

/// Discretisation and Newton settings.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct OrbitOptions {
    /// Fourier collocation nodes N per period (odd, 15..=1025). Default 65.
    pub nodes: usize,
    /// Intervals L of the monodromy collocation (4..=400). Default 40.
    pub floquet_intervals: usize,
    /// Polynomial degree m of the monodromy collocation (2..=8). Default 5.
    pub floquet_degree: usize,
    /// Newton step tolerance (relative), in [1e-14, 1e-4]. Default 1e-10.
    pub newton_tol: f64,
    /// Newton iteration limit (1..=100). Default 20.
    pub max_newton: usize,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            nodes: 65,
            floquet_intervals: 40,
            floquet_degree: 5,
            newton_tol: 1e-10,
            max_newton: 20,
        }
    }
}

impl OrbitOptions {
    /// Check every setting.
    pub fn validate(&self) -> Result<(), OrbitError> {
        if !(15..=1025).contains(&self.nodes) || self.nodes.is_multiple_of(2) {
            return Err(invalid(
                "nodes",
                self.nodes,
                "an odd number of nodes in 15..=1025",
            ));
        }
        if !(4..=400).contains(&self.floquet_intervals) {
            return Err(invalid(
                "floquet_intervals",
                self.floquet_intervals,
                "4..=400",
            ));
        }
        if !(2..=8).contains(&self.floquet_degree) {
            return Err(invalid("floquet_degree", self.floquet_degree, "2..=8"));
        }
        if !(self.newton_tol >= 1e-14 && self.newton_tol <= 1e-4) {
            return Err(invalid(
                "newton_tol",
                self.newton_tol,
                "a tolerance in [1e-14, 1e-4]",
            ));
        }
        if !(1..=100).contains(&self.max_newton) {
            return Err(invalid("max_newton", self.max_newton, "1..=100"));
        }
        Ok(())
    }
}

/// Settings of a continuation.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ContinuationOptions {
    /// Discretisation.
    pub orbit: OrbitOptions,
    /// Samples of the Hopf scan over [from, to] (3..=10000). Default 41.
    pub scan: usize,
    /// First step (in the continuation norm: rms φ \[rad\], T/T_H, Δparam/|param_H|).
    /// Default 0.01.
    pub initial_step: f64,
    /// Largest step. Default 0.05.
    pub max_step: f64,
    /// Smallest step before giving up. Default 1e-5.
    pub min_step: f64,
    /// Limit on the number of orbits per branch (1..=100000). Default 200.
    pub max_points: usize,
    /// Stop when T exceeds this multiple of the Hopf period (> 1). Default 20.
    pub max_period_factor: f64,
    /// Compute Floquet multipliers at every point. Default true.
    pub multipliers: bool,
    /// Stop when the trivial multiplier is further than this from 1 (the monodromy mesh
    /// no longer resolves the orbit), in (0, 1). Default 1e-4.
    pub max_trivial_error: f64,
    /// Stop when the Fourier tail of an orbit (see [`Orbit::tail`](super::Orbit::tail)) exceeds this, in
    /// (0, 1). Default 1e-8.
    pub max_tail: f64,
    /// Refuse a continuation estimated above this many floating-point operations
    /// ([`ContinuationOptions::cost`]; default [`DEFAULT_MAX_FLOPS`]): the Floquet matrix
    /// grows as (L m)², its factorisation as (L m)³, so 400 intervals of degree 8 would
    /// take days for a branch.
    pub max_flops: f64,
    /// Refuse a continuation whose matrices would need more memory than this \[bytes\]
    /// ([`ContinuationOptions::cost`]; default [`crate::executor::DEFAULT_MAX_MEMORY`]).
    pub max_memory: u64,
}

impl From<crate::options::OptionError> for OrbitError {
    fn from(e: crate::options::OptionError) -> Self {
        OrbitError::InvalidOption {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

/// The options of an orbit continuation the faces offer, declared once
/// ([`crate::options`]): `wobble orbits`'s arguments, `wobble.orbits`'s keywords,
/// `run.json`. The Newton settings, the first and smallest steps, the period and tail
/// limits are the library's (set them on the struct); the memory limit is each face's
/// resource limit (`--max-memory`), as for every analysis that allocates.
impl crate::options::Declared for ContinuationOptions {
    const ANALYSIS: &'static str = "orbits";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &CONTINUATION_OPTIONS
    }
}

static CONTINUATION_OPTIONS: [crate::options::Decl<ContinuationOptions>; 8] = {
    use crate::options::{count_option, memory_option, real, real_option, Decl, Kind};
    [
        count_option!(
            "nodes",
            orbit.nodes as usize,
            15,
            1025,
            "",
            "Fourier collocation nodes per period (odd)"
        ),
        count_option!(
            "intervals",
            orbit.floquet_intervals as usize,
            4,
            400,
            "",
            "Intervals of the monodromy collocation (the Floquet multipliers; grows with the period)"
        ),
        count_option!(
            "degree",
            orbit.floquet_degree as usize,
            2,
            8,
            "",
            "Polynomial degree of the monodromy collocation"
        ),
        count_option!(
            "scan",
            scan as usize,
            3,
            10_000,
            "",
            "Samples of the Hopf-point scan over the range"
        ),
        count_option!(
            "max_points",
            max_points as usize,
            1,
            100_000,
            "",
            "Limit on orbits per branch"
        ),
        Decl {
            // the first and the smallest step follow a largest step below them
            set: |o, v| {
                o.max_step = real(v);
                o.initial_step = o.initial_step.min(o.max_step);
                o.min_step = o.min_step.min(o.max_step);
            },
            ..real_option!(
                "max_step",
                max_step,
                Kind::above(0.0, 1.0),
                "",
                "Largest continuation step (rms φ [rad] ⊕ T/T_H ⊕ Δparam/|param_H|); the first and smallest steps are lowered to it"
            )
        },
        real_option!(
            "max_flops",
            max_flops,
            Kind::above(0.0, f64::INFINITY),
            "",
            "Refuse a continuation estimated above this many floating-point operations (up to max_points orbits, each a Newton step and the Floquet matrix's factorisation)"
        ),
        memory_option!(max_memory as u64),
    ]
};

/// Default of [`ContinuationOptions::max_flops`]: 10¹³ floating-point operations, tens of
/// minutes of one core (the default settings' branch estimate is 9·10⁹).
pub const DEFAULT_MAX_FLOPS: f64 = 1e13;

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            orbit: OrbitOptions::default(),
            scan: 41,
            initial_step: 0.01,
            max_step: 0.05,
            min_step: 1e-5,
            max_points: 200,
            max_period_factor: 20.0,
            multipliers: true,
            max_trivial_error: 1e-4,
            max_tail: 1e-8,
            max_flops: DEFAULT_MAX_FLOPS,
            max_memory: crate::executor::DEFAULT_MAX_MEMORY,
        }
    }
}

impl ContinuationOptions {
    /// Check every setting.
    pub fn validate(&self) -> Result<(), OrbitError> {
        self.orbit.validate()?;
        crate::options::check_all(self)?;
        if !(3..=10_000).contains(&self.scan) {
            return Err(invalid("scan", self.scan, "3..=10000 samples"));
        }
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(self.min_step) && ok(self.initial_step) && ok(self.max_step))
            || self.min_step > self.initial_step
            || self.initial_step > self.max_step
            || self.max_step > 1.0
        {
            return Err(invalid(
                "step",
                format!("{}/{}/{}", self.min_step, self.initial_step, self.max_step),
                "0 < min_step ≤ initial_step ≤ max_step ≤ 1",
            ));
        }
        if !(1..=100_000).contains(&self.max_points) {
            return Err(invalid("max_points", self.max_points, "1..=100000"));
        }
        for (field, v) in [
            ("max_trivial_error", self.max_trivial_error),
            ("max_tail", self.max_tail),
        ] {
            if !(v > 0.0 && v < 1.0) {
                return Err(invalid(field, v, "a tolerance in (0, 1)"));
            }
        }
        if !(self.max_period_factor.is_finite() && self.max_period_factor > 1.0) {
            return Err(invalid(
                "max_period_factor",
                self.max_period_factor,
                "a factor > 1",
            ));
        }
        self.check_cost()
    }

    /// An estimate of a branch's cost before any work: (floating-point operations, bytes).
    /// Each orbit takes at least one Newton step on the Fourier collocation system of
    /// N + 2 unknowns (an LU, ⅔(N + 2)³) and, with multipliers, the Floquet collocation
    /// on L intervals of degree m: an n × n system, n = 2(L m + 1), factorised (⅔ n³) and
    /// held four times (the matrices A and B, the factors, the solution); the mesh only
    /// grows with the period. A branch has up to `max_points` orbits.
    pub fn cost(&self) -> (f64, u128) {
        let o = &self.orbit;
        let nf = (o.nodes + 2) as f64;
        let n = 2 * (o.floquet_intervals * o.floquet_degree + 1);
        let (floquet_flops, floquet_bytes) = if self.multipliers {
            (2.0 / 3.0 * (n as f64).powi(3), 4 * (n as u128).pow(2) * 8)
        } else {
            (0.0, 0)
        };
        let newton_bytes = 2 * ((o.nodes + 2) as u128).pow(2) * 8;
        let per_orbit = 2.0 / 3.0 * nf.powi(3) + floquet_flops;
        (
            per_orbit * self.max_points as f64,
            floquet_bytes + newton_bytes,
        )
    }

    /// Refuse a branch whose [`ContinuationOptions::cost`] exceeds the limits.
    fn check_cost(&self) -> Result<(), OrbitError> {
        let (flops, bytes) = self.cost();
        let o = &self.orbit;
        let what = format!(
            "{} nodes, a Floquet collocation of {} intervals × degree {} (a {n} × {n} matrix)",
            o.nodes,
            o.floquet_intervals,
            o.floquet_degree,
            n = 2 * (o.floquet_intervals * o.floquet_degree + 1)
        );
        if let Some(why) = crate::executor::memory_over(bytes, self.max_memory) {
            return Err(invalid(
                "floquet_intervals",
                o.floquet_intervals,
                format!("{what} {why}; use fewer intervals or a lower degree"),
            ));
        }
        if flops.is_nan() || self.max_flops.is_nan() || flops > self.max_flops {
            return Err(invalid(
                "floquet_intervals",
                o.floquet_intervals,
                format!(
                    "{what}: a branch of up to {} orbits needs about {} floating-point operations, more than the limit of {}; use fewer intervals, a lower degree or fewer --max-points, or raise --max-flops",
                    self.max_points,
                    crate::fmt::num(flops),
                    crate::fmt::num(self.max_flops)
                ),
            ));
        }
        Ok(())
    }
}

/// The options of the Hopf normal form's scan and of its sub-/supercritical map
/// (`wobble hopf`, `wobble.hopf`), declared once ([`crate::options`]); the range, the
/// parameter and the map's row parameter are the question asked, not options.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct HopfOptions {
    /// Samples of the Hopf-point scan over the range (3..=10000). Default 41.
    pub scan: usize,
    /// Rows of the criticality map (2..=2000). Default 40.
    pub rows: usize,
}

impl Default for HopfOptions {
    fn default() -> Self {
        HopfOptions { scan: 41, rows: 40 }
    }
}

impl HopfOptions {
    /// Check every option against its declaration.
    pub fn validate(&self) -> Result<(), OrbitError> {
        Ok(crate::options::check_all(self)?)
    }
}

impl crate::options::Declared for HopfOptions {
    const ANALYSIS: &'static str = "hopf";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &HOPF_OPTIONS
    }
}

static HOPF_OPTIONS: [crate::options::Decl<HopfOptions>; 2] = {
    use crate::options::{count_option, Decl, Face, Omission};
    const MAP_ON_CLI: &str =
        "the criticality map is drawn by the CLI (wobble hopf --rows-of KEY --out DIR); Python returns the Hopf points";
    [
        count_option!(
            "scan",
            scan as usize,
            3,
            10_000,
            "",
            "Samples of the Hopf-point scan over the range"
        ),
        Decl {
            omitted: &[Omission {
                face: Face::Python,
                why: MAP_ON_CLI,
            }],
            ..count_option!(
                "rows",
                rows as usize,
                2,
                2000,
                "",
                "Rows of the criticality map (with rows_of)"
            )
        },
    ]
};
