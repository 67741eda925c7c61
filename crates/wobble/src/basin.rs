//! Safe-perturbation maps: the largest push the delayed skater survives.
//!
//! At each point of a grid over two parameters (by key, as in [`crate::sweep`]), the largest
//! initial angular velocity σ(0) (or tilt φ(0)) from which the nonlinear model (3.4.3) does
//! not fall, |φ| = π/2, within a horizon (default 20 s). Points whose straight-line motion
//! is not asymptotically stable (linear verdict of [`crate::sweep::evaluate`]) get 0
//! without simulation: an arbitrarily small push leaves them.
//!
//! ```
//! use wobble::basin::{safe_push, PushOptions};
//! use wobble::{cases, ModelKind};
//! let e1 = cases::get("E.1")?.params;
//! let r = safe_push(ModelKind::DelayedPd, &e1, &PushOptions::default())?;
//! assert!(r.safe > 0.1 && r.safe < 0.5, "E.1 survives σ(0) = 0.1, falls at 0.5");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Method
//! A push `s` is the initial condition σ(0) = s, φ(0) = 0 (or φ(0) = s, σ(0) = 0) with the
//! straight-line history of Appendix E (σ = φ = 0 on [−τ, 0]); the equations are odd in
//! (φ, σ), so −s behaves as s. One push is one simulation ([`crate::simulate::simulate`],
//! DOPRI5 at rtol 1e-5 by default, in chunks of 2 s with an early stop once the motion is
//! small enough for the linearised equation to govern it, see [`PushOptions::capture`]; the
//! fall event |φ| = π/2 is terminal, so a diverging
//! run stops there).
//!
//! Per point, with cap `S` = [`PushOptions::max_push`], `K` = [`PushOptions::coarse`] and
//! `B` = [`PushOptions::refine`]:
//! 1. **Scan upwards** through the coarse pushes `S k/K`, k = 1…K, until the first that
//!    falls. None falls: the safe push is at least `S` ([`PushStatus::AboveCap`]).
//! 2. **Bisect** `B` times between the last coarse push that survived (or 0) and the first
//!    that fell. The result is a bracket: `safe` survived, `fall` fell, `fall − safe =
//!    S/(K 2^B)` (2/(4·256) ≈ 0.002 rad/s by default). Typically `K_fall + B` ≈ 12
//!    simulations (in a map, with the warm start below, typically 2 plus step 3).
//! 3. **Check monotonicity above**: the remaining coarse pushes above the first fall are
//!    simulated too (big pushes fall fast, so this is cheap). If one of them survives, the
//!    point is flagged [`SafePush::survivor_above`]: a larger push can be survived where a
//!    smaller one fell. The reported safe push is always the one below the *first* fall in
//!    the upward scan: "every push up to `safe` was survived" holds on the scanned pushes.
//!
//! Bisection assumes that survival is monotone inside the one coarse interval it refines;
//! a fall window narrower than that interval and below the first coarse fall would be
//! missed (refine with a larger `K`).
//!
//! ## Warm start
//! Every bracket the search can end with is a cell of one fixed lattice: the pushes
//! `v(c)`, c = 0 … K·2^B, that the bisection reaches (v(0) = 0, v(K 2^B) = S, computed by
//! the same halvings as step 2, so `v(c)` is bit for bit the push the full search would
//! simulate). In a map ([`PushOptions::warm_start`], the default), a point whose left
//! neighbour in the same row was bracketed at `[v(c₁), v(c₁ + 1)]` (or was above the cap,
//! c₁ = K 2^B) guesses c = c₁, or 2c₁ − c₂ when the point before was bracketed at c₂
//! (linear extrapolation along the row), and first simulates `v(c)` and `v(c + 1)`; if the
//! first survives and the second falls, that is its bracket (2 simulations instead of
//! ≈ 8 + K). Otherwise it gallops away from `c`
//! (steps 1, 2, 4, … lattice cells) until survival changes, and bisects the lattice cells
//! in between. Step 3 (the coarse pushes above the fall) runs as before. Where survival is
//! monotone in the push, this finds the same bracket as the full search: the same
//! `safe`, `fall`, `fall_time`, status and `survivor_above`; only `simulations` (and
//! `failures`) differ. Where it is not (a fall window below the bracket that the full
//! search's coarse scan would hit, or one inside the galloped range), the two can
//! differ; `tests/basin_warm.rs` checks on a 40 × 40 map of E.1 that they agree at every
//! point but a documented few. A point with no bracketed neighbour (the first of a row,
//! after a linearly unstable point) runs the full search.
//!
//! Parallel over rows (feature `parallel`); each row is computed left to right from its
//! first point, a pure function of its parameters, written into its own slots, so the map
//! is the same, bit for bit, whatever the number of threads ([`BasinOptions::threads`])
//! or tiles ([`basin_cells`]).
//!
//! ## Requirements
//! A controlled model (`pd`, `delayed-pd`); every grid point valid ([`Params::validate`]).
//! Points with |d̃| ≥ 1 (unstable difference operator of the neutral equation) are
//! essentially unstable, get 0 and are flagged ([`BasinCell::neutral_unstable`]).
//!
//! ## Reference
//! B. Várszegi, MSc thesis, BME 2013, §3.4 and Appendix E (cases E.1–E.4).

use crate::linear::Verdict;
use crate::model::{EquationsOfMotion, Lag, ModelKind};
use crate::params::Params;
use crate::simulate::{simulate, Ending, HistoryKind, SimError, SimOptions};
use crate::sweep::{self, SweepAxis, SweepError};
use crate::Groups;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use wobble_ode::Method;

/// The default limit on the number of grid points of a map (about 9 minutes per million
/// points per core at the default settings is the cost to expect).
pub const DEFAULT_MAX_POINTS: usize = 4_000_000;

/// What is pushed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Perturbation {
    /// The initial angular velocity σ(0) = φ̇(0) [rad/s], with φ(0) = 0.
    #[default]
    Sigma,
    /// The initial tilt φ(0) \[rad\], with σ(0) = 0.
    Phi,
}

impl Perturbation {
    /// Parse `sigma` or `phi`.
    pub fn parse(s: &str) -> Result<Self, BasinError> {
        match s.trim() {
            "sigma" | "initial.sigma" => Ok(Perturbation::Sigma),
            "phi" | "initial.phi" => Ok(Perturbation::Phi),
            _ => Err(BasinError::InvalidOption {
                field: "perturb",
                value: s.to_string(),
                allowed: "sigma (initial angular velocity) or phi (initial tilt)".into(),
            }),
        }
    }
    /// The parameter key of the pushed initial value (`initial.sigma`, `initial.phi`).
    pub fn key(self) -> &'static str {
        match self {
            Perturbation::Sigma => "initial.sigma",
            Perturbation::Phi => "initial.phi",
        }
    }
    /// Its symbol, `σ(0)` or `φ(0)` (from [`crate::params::PARAMETERS`]).
    pub fn symbol(self) -> &'static str {
        crate::params::param_info(self.key()).map_or(self.key(), |i| i.symbol)
    }
    /// Its unit, `rad/s` or `rad` (from [`crate::params::PARAMETERS`]).
    pub fn unit(self) -> &'static str {
        crate::params::param_info(self.key()).map_or("1", |i| i.unit)
    }
    /// `sigma` or `phi`.
    pub fn name(self) -> &'static str {
        match self {
            Perturbation::Sigma => "sigma",
            Perturbation::Phi => "phi",
        }
    }
    /// The symbol with its unit, for labels: `σ(0) [rad/s]`.
    pub fn label(self) -> &'static str {
        match self {
            Perturbation::Sigma => "σ(0) [rad/s]",
            Perturbation::Phi => "φ(0) [rad]",
        }
    }
    /// The default cap of the search: 2 rad/s for σ(0), 1 rad for φ(0).
    pub fn default_cap(self) -> f64 {
        match self {
            Perturbation::Sigma => 2.0,
            Perturbation::Phi => 1.0,
        }
    }
    /// The parameters with this push as the only perturbation.
    pub fn apply(self, p: &Params, size: f64) -> Params {
        let mut q = *p;
        match self {
            Perturbation::Sigma => {
                q.initial.sigma = size;
                q.initial.phi = 0.0;
            }
            Perturbation::Phi => {
                q.initial.sigma = 0.0;
                q.initial.phi = size;
            }
        }
        q
    }
}

/// What went wrong in a basin map or an amplitude sweep.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BasinError {
    /// An option out of range.
    #[error("{field} = {}: {allowed}", wobble_fmt::value(value))]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// Its value, formatted.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A range or key problem of an axis.
    #[error(transparent)]
    Axis(#[from] SweepError),
    /// The grid has more points than allowed.
    #[error(
        "a {nx} × {ny} grid has {points} points, more than the limit of {limit}; at about \
         12 simulations a point that would be {} simulations; use fewer points or raise the limit",
        *points * 12
    )]
    TooLarge {
        /// Points along x.
        nx: usize,
        /// Points along y.
        ny: usize,
        /// Points in all.
        points: u128,
        /// The largest number of points allowed.
        limit: usize,
    },
    /// The model has no skater control to push against.
    #[error(
        "model `{model}`: safe pushes and amplitudes need a controlled model (pd or delayed-pd)"
    )]
    Model {
        /// The model named.
        model: String,
    },
    /// A simulation could not be set up (not a solver failure during the run).
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Settings of the search for the safe push at one point.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct PushOptions {
    /// σ(0) or φ(0).
    pub perturbation: Perturbation,
    /// A push is survived if there is no fall within this time \[s\] (default 20).
    pub horizon: f64,
    /// The largest push tried (the cap S); `None`: [`Perturbation::default_cap`].
    pub max_push: Option<f64>,
    /// Coarse pushes S k/K scanned upwards, K ≥ 1 (default 4).
    pub coarse: usize,
    /// Bisection steps inside the first falling coarse interval (default 8).
    pub refine: usize,
    /// Relative tolerance (default 1e-5: on a 60 × 60 map every verdict agreed with
    /// DOP853 at 1e-9).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-9).
    pub atol: f64,
    /// Runge–Kutta pair (default DOPRI5).
    #[serde(serialize_with = "method_name")]
    pub method: Method,
    /// History on [−τ, 0] (default straight line, Appendix E).
    #[serde(serialize_with = "history_name")]
    pub history: HistoryKind,
    /// Early stop of a survived run: the run counts as survived as soon as
    /// max(|φ|, |σ|/α_g) has stayed below `capture · φ*` for τ, where φ* is the smallest
    /// tilt of a nontrivial equilibrium ([`equilibrium_tilt`], 1 rad if there is none), at
    /// a point whose rightmost root λ₁ has |Re λ₁| · horizon ≥ 1, Re λ₁ < 0 (why that is
    /// enough: [`push_run`]). Default 0.1; 0 runs every survivor to the horizon, and so
    /// does a point whose straight-line motion is not asymptotically stable or barely
    /// decays. Only for the delayed skater with the straight-line history.
    pub capture: f64,
    /// Which solution of the neutral delayed skater a push starts ([`SimOptions::solution`];
    /// default Hale's, the regularised board's limit).
    pub solution: wobble_ode::SolutionConcept,
    /// In a map ([`basin_map`], [`basin_cells`], [`row_cells`]): start each point's search
    /// from the bracket of its left neighbour in the same row (see [Warm start](self#warm-start)).
    /// Default true; false runs the full scan and bisection at every point. A single
    /// [`safe_push`] always runs the full search.
    pub warm_start: bool,
}

/// Chunk length of a run with early capture \[s\].
pub const CHUNK: f64 = 2.0;

fn method_name<S: serde::Serializer>(m: &Method, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(method_str(*m))
}

/// `dopri5` or `dop853` (the method's [`Method::name`]).
pub fn method_str(m: Method) -> &'static str {
    m.name()
}

fn history_name<S: serde::Serializer>(h: &HistoryKind, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match h {
        HistoryKind::StraightLine => "straight-line",
        HistoryKind::Constant => "constant",
    })
}

impl Default for PushOptions {
    fn default() -> Self {
        PushOptions {
            perturbation: Perturbation::Sigma,
            horizon: 20.0,
            max_push: None,
            coarse: 4,
            refine: 8,
            rtol: 1e-5,
            atol: 1e-9,
            method: Method::Dopri5,
            history: HistoryKind::StraightLine,
            capture: 0.1,
            solution: wobble_ode::SolutionConcept::Hale,
            warm_start: true,
        }
    }
}

impl PushOptions {
    /// The cap S in use.
    pub fn cap(&self) -> f64 {
        self.max_push
            .unwrap_or_else(|| self.perturbation.default_cap())
    }

    /// Check the settings.
    pub fn validate(&self) -> Result<(), BasinError> {
        let bad = |field: &'static str, value: String, allowed: &str| {
            Err(BasinError::InvalidOption {
                field,
                value,
                allowed: allowed.to_string(),
            })
        };
        if !(self.horizon.is_finite() && self.horizon > 0.0 && self.horizon <= 1e5) {
            return bad(
                "horizon",
                self.horizon.to_string(),
                "the horizon must be > 0 s and at most 100000 s",
            );
        }
        let cap = self.cap();
        let most = crate::params::MAX_MAGNITUDE;
        if !(cap.is_finite() && cap > 0.0 && cap <= most) {
            return bad(
                "max_push",
                cap.to_string(),
                &format!(
                    "the largest push must be > 0 and at most {} (a push is an initial \
                     condition, bounded as every parameter)",
                    crate::fmt::num(most)
                ),
            );
        }
        if self.perturbation == Perturbation::Phi && cap >= std::f64::consts::FRAC_PI_2 {
            return bad(
                "max_push",
                cap.to_string(),
                "a tilt push must be < π/2 rad (φ = π/2 is the fall itself)",
            );
        }
        if self.coarse == 0 || self.coarse > 1000 {
            return bad(
                "coarse",
                self.coarse.to_string(),
                "the coarse scan needs 1 to 1000 pushes",
            );
        }
        if self.refine > 60 {
            return bad(
                "refine",
                self.refine.to_string(),
                "at most 60 bisection steps (beyond that the bracket is below rounding)",
            );
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0 && self.rtol < 1.0) {
            return bad("rtol", self.rtol.to_string(), "0 < rtol < 1");
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad("atol", self.atol.to_string(), "atol ≥ 0");
        }
        if !(self.capture.is_finite() && (0.0..0.5).contains(&self.capture)) {
            return bad(
                "capture",
                self.capture.to_string(),
                "0 ≤ capture < 0.5 (0: no early stop)",
            );
        }
        Ok(())
    }

    /// The simulation settings of one push.
    pub fn sim_options(&self) -> SimOptions {
        SimOptions {
            t_end: self.horizon,
            rtol: self.rtol,
            atol: self.atol,
            method: self.method,
            stop_at_fall: true,
            // 20 s needs a few hundred steps; a run that needs millions is not a skater
            max_stored_steps: 200_000,
            settle: None,
            solution: self.solution,
        }
    }
}

/// The result of one push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum PushOutcome {
    /// No fall within the horizon.
    Survived {
        /// max |φ| over the run \[rad\].
        max_abs_phi: f64,
    },
    /// |φ| reached π/2 at time `t`.
    Fell {
        /// The time \[s\].
        t: f64,
    },
    /// The integrator gave up (e.g. step-size underflow) or the PD skater's implicit
    /// equation became singular; counted as a fall, and counted in [`SafePush::failures`].
    Failed {
        /// The time \[s\].
        t: f64,
    },
}

impl PushOutcome {
    /// Whether the push counts as unsafe.
    pub fn is_fall(&self) -> bool {
        !matches!(self, PushOutcome::Survived { .. })
    }
}

fn check_model(kind: ModelKind) -> Result<(), BasinError> {
    match kind {
        ModelKind::Pd | ModelKind::DelayedPd => Ok(()),
        m => Err(BasinError::Model {
            model: m.name().to_string(),
        }),
    }
}

/// Simulate one push of size `size` at parameters `p` (validated).
pub fn push(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    size: f64,
) -> Result<PushOutcome, BasinError> {
    Ok(push_run(kind, p, opts, size)?.outcome)
}

/// One push with what it cost: the outcome, the accepted steps and the simulated time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct PushRun {
    /// The outcome.
    pub outcome: PushOutcome,
    /// Accepted integrator steps, over all chunks (a rerun chunk counted twice).
    pub steps: usize,
    /// How far the run went \[s\]: the fall time, the horizon, or the early stop.
    pub t: f64,
}

/// [`push`] with its cost ([`PushRun`]); the early stop of [`PushOptions::capture`] as in
/// a map.
///
/// # Why the run may stop there
/// The delayed skater's future from t on is fixed by its state over the last τ, (φ, σ)
/// on [t − τ, t] (the control (3.4.1) reads φ, φ̇ at t − τ; X, Y, ψ do not act back). Once
/// max(|φ|, |σ|/α_g) stays below `level = capture · φ*` over a window of at least τ, the
/// run is in the region where the linearised equation (3.4.4)–(3.4.6) governs: the restoring
/// torque's nonlinearity is of relative size (level/φ*)² = capture² (10⁻² by default)
/// against the linear one, and the nearest other equilibria (the saddles at ±φ* that
/// bound the basin) are 1/capture times farther away. There the motion decays like
/// e^{Re λ₁ t}, λ₁ the rightmost root of the characteristic function (3.4.8)
/// ([`sweep::evaluate`], computed once per point), times a bounded transient factor that
/// the margin 1/capture leaves room for; so the run survives the horizon. The window is τ,
/// the segment that fixes the future, checked at every accepted step (under Hale's
/// solution, the default, steps end at every breakpoint kτ, so they are at most τ long)
/// and densely over its last τ. Where
/// |Re λ₁| · horizon < 1 (a linear motion would not even decay by e before the horizon:
/// close to the stability boundary, where the basin can shrink below any fixed level, as
/// at a subcritical Hopf edge) there is no early stop. Checked against
/// runs to the horizon at every point of a 40 × 40 map (`tests/basin_warm.rs`): no bracket
/// differs there, nor on 50 × 50 and two other maps across the stability boundaries
/// (docs/performance.md).
pub fn push_run(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    size: f64,
) -> Result<PushRun, BasinError> {
    check_model(kind)?;
    let capture = capture_of(kind, p, opts);
    push_scaled(kind, p, opts, size, capture)
}

/// The early stop of the survived runs at one point ([`PushOptions::capture`]): the same
/// for every push there, so computed once per point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Capture {
    /// max(|φ|, |σ|/α_g) below which the linearisation governs: `capture · φ*`.
    level: f64,
    /// How long the motion must stay below `level` \[s\]: τ, or endless where
    /// |Re λ₁| · horizon < 1.
    window: f64,
}

/// The capture of a point ([`push_run`] says why it is enough), or `None` when runs go to
/// the horizon (`capture` = 0, a history other than the straight line, no delay). A point
/// whose straight-line motion is not asymptotically stable (Re λ₁ ≥ 0 or undecided:
/// nothing says that a small motion decays) gets an endless window: its runs go to the
/// horizon too.
fn capture_of(kind: ModelKind, p: &Params, opts: &PushOptions) -> Option<Capture> {
    let chunked = kind.has_delay_at(p) && opts.history == HistoryKind::StraightLine;
    if !(chunked && opts.capture > 0.0) {
        return None;
    }
    let level = opts.capture * equilibrium_tilt(kind, p).unwrap_or(1.0).min(1.0);
    let rate = match sweep::evaluate(kind, p, None) {
        Ok((c, _)) if c.verdict == Some(Verdict::AsymptoticallyStable) && c.abscissa < 0.0 => {
            -c.abscissa
        }
        _ => {
            return Some(Capture {
                level,
                window: f64::INFINITY,
            })
        }
    };
    Some(Capture {
        level,
        // a linear motion that does not decay by e within the horizon: no early stop
        window: if rate * opts.horizon >= 1.0 {
            p.tau
        } else {
            f64::INFINITY
        },
    })
}

fn push_scaled(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    size: f64,
    capture: Option<Capture>,
) -> Result<PushRun, BasinError> {
    let q = opts.perturbation.apply(p, size);
    if let Some(c) = capture {
        return push_chunked(&q, opts, c);
    }
    match simulate(kind, &q, &opts.sim_options(), opts.history) {
        Ok(sim) => {
            let outcome = match sim.ending {
                // (a push run has no `settle`; a settled run survived)
                Ending::Completed | Ending::Settled { .. } => PushOutcome::Survived {
                    max_abs_phi: max_abs_phi_steps(&sim),
                },
                Ending::Fell { t } => PushOutcome::Fell { t },
                Ending::Singular { t } | Ending::Event { t, .. } => PushOutcome::Failed { t },
            };
            Ok(PushRun {
                outcome,
                steps: sim.solution.stats().accepted,
                t: sim.solution.t_final(),
            })
        }
        Err(SimError::Solver(_)) => Ok(PushRun {
            outcome: PushOutcome::Failed { t: f64::NAN },
            steps: 0,
            t: f64::NAN,
        }),
        Err(e) => Err(e.into()),
    }
}

/// The delayed skater in chunks of [`CHUNK`] seconds, each continuing from the last, with
/// the early stop of [`Capture`]: the integrator stops at the first accepted step after
/// which (σ, φ) stayed within the level for the window ([`wobble_ode::Settle`], counted
/// across chunks); the last τ before it is then checked on the dense output as well (a
/// chunk that fails that check is run again without the stop).
fn push_chunked(q: &Params, opts: &PushOptions, cap: Capture) -> Result<PushRun, BasinError> {
    use crate::simulate::window::{window, Start};
    let model = ModelKind::DelayedPd
        .build(q)
        .map_err(crate::simulate::SimError::from)?;
    let alpha_g = Groups::new(q).alpha_g;
    let mut o = wobble_ode::Options::new(opts.method, opts.rtol, opts.atol);
    o.max_stored_steps = 200_000;
    o.max_steps = 800_000;
    o.solution = opts.solution;
    // one threshold for σ and φ: within it, max(|φ|, |σ|/α_g) ≤ level
    let threshold = cap.level * alpha_g.min(1.0);
    let quiet = |x: &[f64]| x[0].abs() <= threshold && x[1].abs() <= threshold;
    // Hale's solution jumps at every kτ: chunks of whole multiples of τ end on a breakpoint,
    // so each continues the chain of jumps (wobble_ode carries the right limit over).
    let chunk = match opts.solution {
        wobble_ode::SolutionConcept::Hale => (CHUNK / q.tau).ceil() * q.tau,
        _ => CHUNK,
    };
    let mut x0 = model.initial_state(q);
    let mut prev: Option<wobble_ode::Solution> = None;
    let mut t = 0.0;
    let mut max_phi: f64 = 0.0;
    let mut steps = 0usize;
    let mut xs = vec![0.0; 5];
    // how long the motion has been quiet at the end of the previous chunk
    let mut quiet_for = 0.0;
    while t < opts.horizon {
        let len = chunk.min(opts.horizon - t).max(q.tau.min(opts.horizon - t));
        let start = match &prev {
            Some(s) => Start::Continue(s),
            None => Start::Fresh,
        };
        let need = cap.window - quiet_for;
        o.settle = (need.is_finite() && need < len).then(|| wobble_ode::Settle {
            components: vec![0, 1],
            threshold,
            window: need.max(f64::MIN_POSITIVE),
        });
        // one chunk from `start`: the solution, or the run's end (a fall or a failure)
        let run_chunk =
            |o: &wobble_ode::Options, steps: &mut usize| -> Result<wobble_ode::Solution, PushRun> {
                let sol = window(&model, true, &start, &x0, q.V, len, o)
                    .map_err(|_| failed(t, *steps))?;
                *steps += sol.stats().accepted;
                match sol.terminal_event() {
                    Some(ev) => Err(PushRun {
                        outcome: PushOutcome::Fell { t: t + ev.t },
                        steps: *steps,
                        t: t + ev.t,
                    }),
                    None => Ok(sol),
                }
            };
        let mut sol = match run_chunk(&o, &mut steps) {
            Ok(s) => s,
            Err(end) => return Ok(end),
        };
        let mut settled = sol.settled_at();
        if let Some(ts) = settled {
            // the last τ (the state that fixes the future) densely
            let from = (ts - q.tau).max(0.0);
            let n = 16;
            let dense_quiet = (0..=n).all(|k| {
                sol.eval(from + (ts - from) * k as f64 / n as f64, &mut xs)
                    .is_ok_and(|()| quiet(&xs))
            });
            if !dense_quiet {
                settled = None;
                o.settle = None;
                sol = match run_chunk(&o, &mut steps) {
                    Ok(s) => s,
                    Err(end) => return Ok(end),
                };
            }
        }
        let ts = sol.t();
        for i in 0..ts.len() {
            if let Some(x) = sol.state(i) {
                max_phi = max_phi.max(x[1].abs());
            }
        }
        let n = 32;
        for k in 0..=n {
            if sol
                .eval(sol.t_final() * k as f64 / n as f64, &mut xs)
                .is_ok()
            {
                max_phi = max_phi.max(xs[1].abs());
            }
        }
        t += sol.t_final();
        if settled.is_some() {
            break;
        }
        // the quiet tail of this chunk, carried into the next one's window
        let mut since = sol.t_final();
        for i in (0..ts.len()).rev() {
            match sol.state(i) {
                Some(x) if quiet(x) => since = ts[i],
                _ => break,
            }
        }
        quiet_for = if since == 0.0 && quiet(&x0) {
            quiet_for + sol.t_final()
        } else {
            sol.t_final() - since
        };
        x0 = sol.x_final().to_vec();
        prev = Some(sol);
    }
    Ok(PushRun {
        outcome: PushOutcome::Survived {
            max_abs_phi: max_phi,
        },
        steps,
        t: t.min(opts.horizon),
    })
}

fn failed(t: f64, steps: usize) -> PushRun {
    PushRun {
        outcome: PushOutcome::Failed { t },
        steps,
        t,
    }
}

/// The smallest tilt φ* ∈ (0, π/2) of a nontrivial equilibrium (σ = 0, φ = φ* constant,
/// so m_c = p φ*), the scale at which the nonlinearity bends the restoring torque back: the
/// saddles that bound the basin near the saddle-node P_SN (3.4.11). `None` if the
/// restoring torque keeps its sign up to π/2 (sampled at 250 tilts, π/500 apart, then
/// bisected to a relative 2⁻⁴⁴: a map computes it once per point, where 2000 samples cost
/// as much as a short run).
pub fn equilibrium_tilt(kind: ModelKind, p: &Params) -> Option<f64> {
    let model = match kind {
        ModelKind::DelayedPd | ModelKind::Pd => kind.effective(p).build(p).ok()?,
        _ => return None,
    };
    let delayed = kind.has_delay_at(p);
    let accel = |phi: f64| -> f64 {
        let x = [0.0, phi, 0.0, 0.0, 0.0];
        let z = [0.0; 5];
        let mut dx = [0.0; 5];
        let lag = delayed.then_some(Lag { x: &x, dx: &z });
        match model.rhs(0.0, &x, lag, &mut dx) {
            Ok(()) => dx[0],
            Err(_) => f64::NAN,
        }
    };
    let n = 250;
    let top = std::f64::consts::FRAC_PI_2 * (1.0 - 1e-9);
    let mut a = 1e-6;
    let mut fa = accel(a);
    for k in 1..=n {
        let b = top * k as f64 / n as f64;
        if b <= a {
            continue;
        }
        let fb = accel(b);
        if fa.is_finite() && fb.is_finite() && (fa < 0.0) != (fb < 0.0) {
            let (mut lo, mut hi, flo) = (a, b, fa);
            for _ in 0..44 {
                let m = 0.5 * (lo + hi);
                if (accel(m) < 0.0) == (flo < 0.0) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        a = b;
        fa = fb;
    }
    None
}

/// max |φ| over the accepted steps (cheap; the dense maximum is within the step error).
fn max_abs_phi_steps(sim: &crate::simulate::Simulation) -> f64 {
    let mut m: f64 = 0.0;
    for i in 0..sim.solution.t().len() {
        if let Some(x) = sim.solution.state(i) {
            m = m.max(x[1].abs());
        }
    }
    m
}

/// How the safe push at a point was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum PushStatus {
    /// Straight-line motion not asymptotically stable: safe push 0, no simulation.
    LinearlyUnstable,
    /// Bracketed by bisection: `safe` survived, `fall` fell.
    Bracketed,
    /// Even the cap was survived: the safe push is at least `safe` = cap.
    AboveCap,
}

impl PushStatus {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            PushStatus::LinearlyUnstable => "linearly-unstable",
            PushStatus::Bracketed => "bracketed",
            PushStatus::AboveCap => "above-cap",
        }
    }
}

/// The largest safe push at one point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SafePush {
    /// How it was found.
    pub status: PushStatus,
    /// The largest push that was survived, with every scanned push below it (0 when
    /// linearly unstable; the cap when [`PushStatus::AboveCap`]).
    pub safe: f64,
    /// The smallest push that fell (the upper end of the bracket); NaN when none fell.
    pub fall: f64,
    /// The fall time of the push `fall` \[s\]; NaN when none fell.
    pub fall_time: f64,
    /// A push above the first fall that was survived (non-monotone survival), if any.
    pub survivor_above: Option<f64>,
    /// Simulations run.
    pub simulations: u32,
    /// Runs the integrator gave up on (counted as falls).
    pub failures: u32,
}

impl SafePush {
    fn unstable() -> Self {
        SafePush {
            status: PushStatus::LinearlyUnstable,
            safe: 0.0,
            fall: f64::NAN,
            fall_time: f64::NAN,
            survivor_above: None,
            simulations: 0,
            failures: 0,
        }
    }
}

/// The largest safe push at parameters `p` (validated), by scan, bisection and a
/// monotonicity check (see the [module documentation](self)). Linearly unstable points
/// return [`PushStatus::LinearlyUnstable`] without simulation.
pub fn safe_push(kind: ModelKind, p: &Params, opts: &PushOptions) -> Result<SafePush, BasinError> {
    check_model(kind)?;
    opts.validate()?;
    let stable = match sweep::evaluate(kind, p, None) {
        Ok((cell, _)) => cell.verdict == Some(Verdict::AsymptoticallyStable),
        Err(_) => false,
    };
    if !stable {
        return Ok(SafePush::unstable());
    }
    safe_push_simulated(kind, p, opts)
}

/// [`safe_push`] without the linear pre-check (every point is simulated).
pub fn safe_push_simulated(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
) -> Result<SafePush, BasinError> {
    check_model(kind)?;
    opts.validate()?;
    let cap = opts.cap();
    let k_max = opts.coarse;
    let coarse = |k: usize| cap * k as f64 / k_max as f64;
    let mut sims = 0u32;
    let mut failures = 0u32;
    let scale = capture_of(kind, p, opts);
    let mut run = |s: f64| -> Result<PushOutcome, BasinError> {
        let o = push_scaled(kind, p, opts, s, scale)?.outcome;
        sims += 1;
        if matches!(o, PushOutcome::Failed { .. }) {
            failures += 1;
        }
        Ok(o)
    };
    // 1. upward scan
    let mut lo = 0.0;
    let mut first_fall: Option<(usize, f64)> = None;
    for k in 1..=k_max {
        let s = coarse(k);
        let o = run(s)?;
        if let PushOutcome::Fell { t } | PushOutcome::Failed { t } = o {
            first_fall = Some((k, t));
            break;
        }
        lo = s;
    }
    let Some((k_fall, t_fall)) = first_fall else {
        return Ok(SafePush {
            status: PushStatus::AboveCap,
            safe: cap,
            fall: f64::NAN,
            fall_time: f64::NAN,
            survivor_above: None,
            simulations: sims,
            failures,
        });
    };
    // 2. bisection in (lo, hi]
    let mut hi = coarse(k_fall);
    let mut hi_t = t_fall;
    for _ in 0..opts.refine {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match run(mid)? {
            PushOutcome::Survived { .. } => lo = mid,
            PushOutcome::Fell { t } | PushOutcome::Failed { t } => {
                hi = mid;
                hi_t = t;
            }
        }
    }
    // 3. monotonicity above the first fall
    let mut survivor_above = None;
    for k in k_fall + 1..=k_max {
        let s = coarse(k);
        if !run(s)?.is_fall() {
            survivor_above = Some(s);
            break;
        }
    }
    Ok(SafePush {
        status: PushStatus::Bracketed,
        safe: lo,
        fall: hi,
        fall_time: hi_t,
        survivor_above,
        simulations: sims,
        failures,
    })
}

/// The lattice of pushes that the bisection can reach (see [Warm start](self#warm-start)):
/// `cells` = K·2^B lattice cells, `None` when the lattice is too fine to index (K·2^B >
/// 2^52) and the warm start is off.
struct Lattice {
    cap: f64,
    coarse: u64,
    refine: u32,
}

impl Lattice {
    fn new(opts: &PushOptions) -> Option<Self> {
        let (k, b) = (opts.coarse as u64, opts.refine as u32);
        (b <= 52 && k.checked_shl(b).is_some_and(|n| n <= 1 << 52)).then_some(Lattice {
            cap: opts.cap(),
            coarse: k,
            refine: b,
        })
    }
    /// K·2^B: the index of the cap.
    fn top(&self) -> u64 {
        self.coarse << self.refine
    }
    /// The coarse push S k/K, as the full search computes it.
    fn coarse_push(&self, k: u64) -> f64 {
        self.cap * k as f64 / self.coarse as f64
    }
    /// The push v(c), by the halvings of the bisection inside coarse interval c / 2^B;
    /// `None` if a halving does not split its interval (below rounding: the full search
    /// stops bisecting there too).
    fn push(&self, c: u64) -> Option<f64> {
        let (k, m) = (c >> self.refine, c & ((1u64 << self.refine) - 1));
        if k >= self.coarse {
            return (c == self.top()).then(|| self.coarse_push(self.coarse));
        }
        let mut lo = if k == 0 { 0.0 } else { self.coarse_push(k) };
        let mut hi = self.coarse_push(k + 1);
        for bit in (0..self.refine).rev() {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return None;
            }
            if (m >> bit) & 1 == 1 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }
    /// The lattice index of a neighbour's result, if it lies on the lattice.
    fn index_of(&self, r: &SafePush) -> Option<u64> {
        match r.status {
            PushStatus::AboveCap => Some(self.top()),
            PushStatus::Bracketed => {
                let h = self.cap / self.top() as f64;
                let c = (r.safe / h).round();
                if !(c >= 0.0 && c < self.top() as f64) {
                    return None;
                }
                let c = c as u64;
                (self.push(c) == Some(r.safe) && self.push(c + 1) == Some(r.fall)).then_some(c)
            }
            PushStatus::LinearlyUnstable => None,
        }
    }
}

/// The safe push at `p` (straight-line motion asymptotically stable), its search started
/// from the lattice cell of `guess` (a neighbour's result) when it lies on the lattice:
/// see [Warm start](self#warm-start). Without a usable guess, [`safe_push_simulated`].
pub fn safe_push_from(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    guess: Option<&SafePush>,
) -> Result<SafePush, BasinError> {
    check_model(kind)?;
    opts.validate()?;
    let lat = Lattice::new(opts);
    let g = lat.as_ref().zip(guess).and_then(|(l, r)| l.index_of(r));
    safe_push_near(kind, p, opts, g)
}

/// The search of [`safe_push_from`] started at lattice index `guess` (full search without).
fn safe_push_near(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    guess: Option<u64>,
) -> Result<SafePush, BasinError> {
    let (Some(lat), Some(g)) = (Lattice::new(opts), guess) else {
        return safe_push_simulated(kind, p, opts);
    };
    let g = g.min(lat.top());
    let scale = capture_of(kind, p, opts);
    let mut sims = 0u32;
    let mut failures = 0u32;
    // survival of lattice push c (v(0) = 0 survives without a run), with the fall time
    let mut survives = |c: u64| -> Result<Option<(bool, f64)>, BasinError> {
        if c == 0 {
            return Ok(Some((true, f64::NAN)));
        }
        let Some(s) = lat.push(c) else {
            return Ok(None);
        };
        let o = push_scaled(kind, p, opts, s, scale)?.outcome;
        sims += 1;
        Ok(Some(match o {
            PushOutcome::Survived { .. } => (true, f64::NAN),
            PushOutcome::Fell { t } => (false, t),
            PushOutcome::Failed { t } => {
                failures += 1;
                (false, t)
            }
        }))
    };
    let top = lat.top();
    // lo survives, hi falls (with its fall time); None: off the lattice, full search
    let bracket = (|| -> Result<Option<(u64, u64, f64)>, BasinError> {
        let Some((ok, t)) = survives(g)? else {
            return Ok(None);
        };
        let (mut lo, mut hi, mut hi_t);
        if ok {
            lo = g;
            let mut step = 1u64;
            loop {
                if lo == top {
                    return Ok(Some((top, top, f64::NAN)));
                }
                let c = (lo + step).min(top);
                let Some((ok, t)) = survives(c)? else {
                    return Ok(None);
                };
                if ok {
                    lo = c;
                    step *= 2;
                } else {
                    (hi, hi_t) = (c, t);
                    break;
                }
            }
        } else {
            (hi, hi_t) = (g, t);
            let mut step = 1u64;
            loop {
                let c = hi.saturating_sub(step);
                let Some((ok, t)) = survives(c)? else {
                    return Ok(None);
                };
                if ok {
                    lo = c;
                    break;
                }
                (hi, hi_t) = (c, t);
                step *= 2;
            }
        }
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            let Some((ok, t)) = survives(mid)? else {
                return Ok(None);
            };
            if ok {
                lo = mid;
            } else {
                (hi, hi_t) = (mid, t);
            }
        }
        Ok(Some((lo, hi, hi_t)))
    })()?;
    let Some((lo, hi, hi_t)) = bracket else {
        return safe_push_simulated(kind, p, opts);
    };
    if lo == top {
        return Ok(SafePush {
            status: PushStatus::AboveCap,
            safe: lat.cap,
            fall: f64::NAN,
            fall_time: f64::NAN,
            survivor_above: None,
            simulations: sims,
            failures,
        });
    }
    let (safe, fall) = match (lat.push(lo), lat.push(hi)) {
        (Some(a), Some(b)) => (a, b),
        _ => return safe_push_simulated(kind, p, opts),
    };
    // 3. the coarse pushes above the first coarse push at or above the fall
    let per = 1u64 << lat.refine;
    let k_fall = hi.div_ceil(per);
    let mut survivor_above = None;
    for k in k_fall + 1..=lat.coarse {
        let s = lat.coarse_push(k);
        let o = push_scaled(kind, p, opts, s, scale)?.outcome;
        sims += 1;
        if matches!(o, PushOutcome::Failed { .. }) {
            failures += 1;
        }
        if !o.is_fall() {
            survivor_above = Some(s);
            break;
        }
    }
    Ok(SafePush {
        status: PushStatus::Bracketed,
        safe,
        fall,
        fall_time: hi_t,
        survivor_above,
        simulations: sims,
        failures,
    })
}

/// What to map.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct BasinOptions {
    /// The model (pd or delayed-pd).
    pub model: ModelKind,
    /// The parameters that are not varied.
    pub base: Params,
    /// Horizontal axis (index i, fastest).
    pub x: SweepAxis,
    /// Vertical axis (index j).
    pub y: SweepAxis,
    /// The search at each point.
    pub push: PushOptions,
    /// Largest number of points allowed ([`DEFAULT_MAX_POINTS`]).
    pub max_points: usize,
    /// Worker threads; `None`: rayon's global pool (all cores, or `RAYON_NUM_THREADS`).
    /// The result does not depend on it.
    pub threads: Option<usize>,
}

impl BasinOptions {
    /// A map with the default search and limits; the axes must differ.
    pub fn new(
        model: ModelKind,
        base: Params,
        x: SweepAxis,
        y: SweepAxis,
    ) -> Result<Self, BasinError> {
        check_model(model)?;
        if x.key.trim_start_matches("initial.") == y.key.trim_start_matches("initial.") {
            return Err(SweepError::SameKey { key: x.key }.into());
        }
        Ok(BasinOptions {
            model,
            base,
            x,
            y,
            push: PushOptions::default(),
            max_points: DEFAULT_MAX_POINTS,
            threads: None,
        })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.points.saturating_mul(self.y.points)
    }

    /// Never true for checked axes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Validated parameters at (i, j).
    pub fn params_at(&self, i: usize, j: usize) -> Result<Params, BasinError> {
        let s = sweep::SweepOptions {
            model: self.model,
            base: self.base,
            x: self.x.clone(),
            y: self.y.clone(),
            max_bytes: usize::MAX,
            abscissa: true,
        };
        Ok(s.params_at(i, j)?)
    }

    /// Check everything that can be checked before any simulation: the options, the size,
    /// the keys (an initial condition cannot be an axis: the push sets it) and every
    /// grid point's parameters.
    pub fn validate(&self) -> Result<(), BasinError> {
        self.push.validate()?;
        crate::executor::check_threads(self.threads).map_err(|e| BasinError::InvalidOption {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        })?;
        let points = self.x.points as u128 * self.y.points as u128;
        if points > self.max_points as u128 {
            return Err(BasinError::TooLarge {
                nx: self.x.points,
                ny: self.y.points,
                points,
                limit: self.max_points,
            });
        }
        for a in [&self.x, &self.y] {
            if a.key.starts_with("initial.") || Params::default().get(&a.key).is_none() {
                return Err(BasinError::InvalidOption {
                    field: "axis",
                    value: a.key.clone(),
                    allowed: format!(
                        "an axis must be a parameter, not an initial condition (the push sets \
                         those); one of {}",
                        crate::params::KEYS.join(", ")
                    ),
                });
            }
        }
        let so = self.push.sim_options();
        for j in 0..self.y.points {
            for i in 0..self.x.points {
                let p = self.params_at(i, j)?;
                // a run that cannot fit its stored steps would count as a fall: refused
                crate::simulate::check_run_length(
                    self.model,
                    &p,
                    so.t_end,
                    so.max_stored_steps,
                    "horizon",
                )
                .map_err(BasinError::from)?;
            }
        }
        Ok(())
    }
}

/// One point of a map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BasinCell {
    /// The safe push.
    pub push: SafePush,
    /// Linear verdict of straight-line motion (`None`: undecided).
    pub verdict: Option<Verdict>,
    /// Spectral abscissa [1/s] (NaN when undecided).
    pub abscissa: f64,
    /// The neutral coefficient d̃ = α_V θ_a D/s_t (3.4.14).
    pub d_tilde: f64,
    /// |d̃| ≥ 1: the difference operator is unstable (essentially unstable point).
    pub neutral_unstable: bool,
}

/// A finished map: cells row-major, `cells[j * nx + i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinMap {
    /// What was mapped.
    pub spec: BasinOptions,
    /// One cell per point.
    pub cells: Vec<BasinCell>,
    /// Warnings (|d̃| ≥ 1 inside the ranges, non-monotone points, solver failures, caps).
    pub warnings: Vec<String>,
}

impl BasinMap {
    /// The cell at (i, j).
    pub fn cell(&self, i: usize, j: usize) -> &BasinCell {
        &self.cells[j * self.spec.x.points + i]
    }
    /// Simulations run in total.
    pub fn simulations(&self) -> u64 {
        self.cells.iter().map(|c| c.push.simulations as u64).sum()
    }
    /// Points of each status, in the order linearly-unstable, bracketed, above-cap.
    pub fn status_counts(&self) -> [(PushStatus, usize); 3] {
        let n = |s| self.cells.iter().filter(|c| c.push.status == s).count();
        [
            (
                PushStatus::LinearlyUnstable,
                n(PushStatus::LinearlyUnstable),
            ),
            (PushStatus::Bracketed, n(PushStatus::Bracketed)),
            (PushStatus::AboveCap, n(PushStatus::AboveCap)),
        ]
    }
}

pub use crate::executor::Progress;

/// One point (i, j) of the map on its own: the linear verdict and, where straight-line
/// motion is asymptotically stable, the safe push by the full search. With
/// [`PushOptions::warm_start`] off, [`basin_map`] is this over the grid; with it on (the
/// default) only the first point of each row is, and the map's cells are [`row_cells`].
pub fn cell_at(spec: &BasinOptions, i: usize, j: usize) -> Result<BasinCell, BasinError> {
    cell_after(spec, i, j, None)
}

/// Point (i, j), its search warm-started from the lattice index `guess` if given.
fn cell_after(
    spec: &BasinOptions,
    i: usize,
    j: usize,
    guess: Option<u64>,
) -> Result<BasinCell, BasinError> {
    let p = spec.params_at(i, j)?;
    let (verdict, abscissa) = match sweep::evaluate(spec.model, &p, None) {
        Ok((c, _)) => (c.verdict, c.abscissa),
        Err(_) => (None, f64::NAN),
    };
    let d_tilde = Groups::new(&p).d_tilde.unwrap_or(f64::NAN);
    let push = if verdict == Some(Verdict::AsymptoticallyStable) {
        match guess {
            Some(_) if spec.push.warm_start => safe_push_near(spec.model, &p, &spec.push, guess)?,
            _ => safe_push_simulated(spec.model, &p, &spec.push)?,
        }
    } else {
        SafePush::unstable()
    };
    Ok(BasinCell {
        push,
        verdict,
        abscissa,
        d_tilde,
        neutral_unstable: d_tilde.abs() >= 1.0,
    })
}

/// The points `cols` of row `j`, as in [`basin_map`]: with [`PushOptions::warm_start`] the
/// row is computed from its first point (i = 0) left to right, each search started from its
/// left neighbour's bracket, and the points before `cols.start` are computed and dropped;
/// without it each point is [`cell_at`]. `each` is called after every point computed.
/// Front ends that schedule the rows themselves (to stop between rows) call this.
pub fn row_cells(
    spec: &BasinOptions,
    j: usize,
    cols: std::ops::Range<usize>,
    each: &dyn Fn(),
) -> Result<Vec<BasinCell>, BasinError> {
    if cols.start >= cols.end || cols.end > spec.x.points || j >= spec.y.points {
        return Err(BasinError::InvalidOption {
            field: "cells",
            value: format!("row {j}, points {}..{}", cols.start, cols.end),
            allowed: format!(
                "a row below {} and a non-empty range within 0..{}",
                spec.y.points, spec.x.points
            ),
        });
    }
    let from = if spec.push.warm_start { 0 } else { cols.start };
    let lat = Lattice::new(&spec.push);
    let index = |c: &BasinCell| lat.as_ref().and_then(|l| l.index_of(&c.push));
    let mut out = Vec::with_capacity(cols.len());
    // the lattice indices of the two points to the left
    let (mut left, mut left2): (Option<u64>, Option<u64>) = (None, None);
    for i in from..cols.end {
        // linear extrapolation from the two left neighbours, else the nearest one
        let guess = match (left, left2) {
            (Some(a), Some(b)) => Some((2 * a).saturating_sub(b)),
            (a, _) => a,
        };
        let c = cell_after(spec, i, j, guess)?;
        each();
        if i >= cols.start {
            out.push(c);
        }
        left2 = left;
        left = index(&c);
    }
    Ok(out)
}

/// Compute a safe-perturbation map. See the [module documentation](self).
pub fn basin_map(spec: &BasinOptions, progress: Progress<'_>) -> Result<BasinMap, BasinError> {
    check_model(spec.model)?;
    spec.validate()?;
    let n = spec.len();
    let nx = spec.x.points;
    let done = AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
    if spec.threads == Some(0) {
        return Err(BasinError::InvalidOption {
            field: "threads",
            value: "0".into(),
            allowed: "at least 1 thread".into(),
        });
    }
    let cells = if spec.push.warm_start {
        // one task per row: each row is a chain of warm starts from its first point
        let rows = crate::executor::map_indexed(spec.y.points, spec.threads, &|j| {
            row_cells(spec, j, 0..nx, &tick)
        })
        .map_err(exec_error)?;
        let mut cells = Vec::with_capacity(n);
        for r in rows {
            cells.extend(r?);
        }
        cells
    } else {
        let work = |idx: usize| -> Result<BasinCell, BasinError> {
            let c = cell_at(spec, idx % nx, idx / nx);
            tick();
            c
        };
        let results = crate::executor::map_indexed(n, spec.threads, &work).map_err(exec_error)?;
        results.into_iter().collect::<Result<Vec<_>, _>>()?
    };
    let warnings = map_warnings(spec, &cells);
    Ok(BasinMap {
        spec: spec.clone(),
        cells,
        warnings,
    })
}

/// The cells `cells` (flat indices `j · nx + i`) of the map — a tile — in order: bit for
/// bit the same as those cells of [`basin_map`] (each row piece is [`row_cells`], which
/// computes a row from its first point as the map does, so a tile that starts inside a row
/// recomputes that row's points before it), so a distributed front end can hand out ranges
/// (whole rows cost nothing extra) and place the results by index, then finish the map
/// with [`BasinMap::from_cells`]. Checks the options and the
/// tile's points first; the error is then the first in index order, as in [`basin_map`]
/// (which checks every point of the grid first: [`BasinOptions::validate`]). Row pieces
/// run on [`BasinOptions::threads`] threads (`Some(1)`: the calling thread).
pub fn basin_cells(
    spec: &BasinOptions,
    cells: std::ops::Range<usize>,
) -> Result<Vec<BasinCell>, BasinError> {
    check_model(spec.model)?;
    spec.push.validate()?;
    if cells.start >= cells.end || cells.end > spec.len() {
        return Err(BasinError::InvalidOption {
            field: "cells",
            value: format!("{}..{}", cells.start, cells.end),
            allowed: format!("a non-empty range within 0..{}", spec.len()),
        });
    }
    let nx = spec.x.points;
    for k in cells.clone() {
        spec.params_at(k % nx, k / nx)?;
    }
    // the tile's pieces of rows, each computed as in the whole map
    let pieces: Vec<(usize, std::ops::Range<usize>)> = (cells.start / nx..cells.end.div_ceil(nx))
        .map(|j| {
            (
                j,
                cells.start.max(j * nx) - j * nx..cells.end.min((j + 1) * nx) - j * nx,
            )
        })
        .collect();
    let rows = if spec.push.warm_start {
        crate::executor::map_indexed(pieces.len(), spec.threads, &|w| {
            let (j, cols) = pieces[w].clone();
            row_cells(spec, j, cols, &|| {})
        })
        .map_err(exec_error)?
    } else {
        let first = cells.start;
        let results = crate::executor::map_indexed(cells.len(), spec.threads, &|w| {
            let k = first + w;
            cell_at(spec, k % nx, k / nx)
        })
        .map_err(exec_error)?;
        return results.into_iter().collect();
    };
    let mut out = Vec::with_capacity(cells.len());
    for r in rows {
        out.extend(r?);
    }
    Ok(out)
}

fn exec_error(e: crate::executor::ExecError) -> BasinError {
    BasinError::InvalidOption {
        field: e.field,
        value: e.value,
        allowed: e.allowed,
    }
}

impl BasinMap {
    /// The map of `spec` from all its cells in index order (e.g. the tiles of
    /// [`basin_cells`] put together), with the warnings of [`basin_map`].
    pub fn from_cells(spec: BasinOptions, cells: Vec<BasinCell>) -> Result<Self, BasinError> {
        if cells.len() != spec.len() {
            return Err(BasinError::InvalidOption {
                field: "cells",
                value: cells.len().to_string(),
                allowed: format!(
                    "a {} × {} map has {} cells",
                    spec.x.points,
                    spec.y.points,
                    spec.len()
                ),
            });
        }
        let warnings = map_warnings(&spec, &cells);
        Ok(BasinMap {
            spec,
            cells,
            warnings,
        })
    }
}

/// The warnings of a finished map (|d̃| ≥ 1 points, non-monotone survival, integrator
/// stops, points above the cap), as [`basin_map`] reports them.
pub fn map_warnings(spec: &BasinOptions, cells: &[BasinCell]) -> Vec<String> {
    let mut w = Vec::new();
    let neutral = cells.iter().filter(|c| c.neutral_unstable).count();
    if neutral > 0 {
        w.push(format!(
            "{neutral} of {} points have |d̃| ≥ 1 (the neutral difference operator is \
             unstable; marked neutral_unstable, safe push 0)",
            cells.len()
        ));
    }
    let nonmono: Vec<usize> = (0..cells.len())
        .filter(|&k| cells[k].push.survivor_above.is_some())
        .collect();
    if let Some(&k) = nonmono.first() {
        let (i, j) = (k % spec.x.points, k / spec.x.points);
        w.push(format!(
            "{} points are not monotone: a push above the first fall was survived (first at \
             {} = {}, {} = {}: fell at {:.4}, survived {:.4}); their safe push is the one \
             below the first fall",
            nonmono.len(),
            spec.x.key,
            spec.x.value(i),
            spec.y.key,
            spec.y.value(j),
            cells[k].push.fall,
            cells[k].push.survivor_above.unwrap_or(f64::NAN)
        ));
    }
    let failures: u32 = cells.iter().map(|c| c.push.failures).sum();
    if failures > 0 {
        w.push(format!(
            "{failures} simulations were stopped by the integrator (counted as falls)"
        ));
    }
    let capped = cells
        .iter()
        .filter(|c| c.push.status == PushStatus::AboveCap)
        .count();
    if capped > 0 {
        w.push(format!(
            "{capped} points survived the largest push tried ({} = {}): their safe push is at \
             least that (status above-cap)",
            spec.push.perturbation.name(),
            spec.push.cap()
        ));
    }
    let undecided = cells.iter().filter(|c| c.verdict.is_none()).count();
    if undecided > 0 {
        w.push(format!(
            "{undecided} points have no linear verdict (root finder failed or singular); \
             they were given safe push 0"
        ));
    }
    w
}
