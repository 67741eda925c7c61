//! What is pushed and how a push is searched: [`Perturbation`], [`PushOptions`] and their declarations.

use super::*;
use crate::fmt::num;
use crate::options::{flag, real, Decl, Declared, Face, Kind, Omission, Value};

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
    /// Both perturbations.
    pub const ALL: [Perturbation; 2] = [Perturbation::Sigma, Perturbation::Phi];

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
    /// from the bracket of its left neighbour in the same row (see [Warm start](crate::basin#warm-start)).
    /// Default true; false runs the full scan and bisection at every point. A single
    /// [`safe_push`] always runs the full search.
    pub warm_start: bool,
}

/// Chunk length of a run with early capture \[s\].
pub const CHUNK: f64 = 2.0;

pub(super) fn method_name<S: serde::Serializer>(m: &Method, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(method_str(*m))
}

/// `dopri5` or `dop853` (the method's [`Method::name`]).
pub fn method_str(m: Method) -> &'static str {
    m.name()
}

pub(super) fn history_name<S: serde::Serializer>(h: &HistoryKind, s: S) -> Result<S::Ok, S::Error> {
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

    /// Check the settings: each option against its declaration
    /// ([`PushOptions::declarations`](crate::options::Declared::declarations)), then the
    /// rules between them.
    pub fn validate(&self) -> Result<(), BasinError> {
        crate::options::check_all(self).map_err(BasinError::from)?;
        let cap = self.cap();
        if self.perturbation == Perturbation::Phi && cap >= std::f64::consts::FRAC_PI_2 {
            return Err(BasinError::InvalidOption {
                field: "max_push",
                value: num(cap).to_string(),
                allowed: "a tilt push must be < π/2 rad (φ = π/2 is the fall itself)".into(),
            });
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

/// The options of a safe-push search, declared once ([`crate::options`]): `wobble basin`'s
/// arguments, `wobble.basin`'s and `wobble.distributed.basin`'s keywords, `run.json`.
impl Declared for PushOptions {
    const ANALYSIS: &'static str = "basin";

    fn declarations() -> &'static [Decl<Self>] {
        &PUSH_OPTIONS
    }
}

static PUSH_OPTIONS: [Decl<PushOptions>; 12] = {
    use crate::options::{choice_option, count_option, real_option, solution_option, ATOL_DOC};
    const LIBRARY_ONLY: &str =
        "a safe push is defined from straight running (Appendix E); set it in the library";
    [
        choice_option!(
            "perturb",
            perturbation,
            Perturbation,
            &["sigma", "phi"],
            "What is pushed: sigma (σ(0) [rad/s], with φ(0) = 0) or phi (φ(0) [rad], with σ(0) = 0)"
        ),
        real_option!(
            "horizon",
            horizon,
            Kind::above(0.0, 1e5),
            "s",
            "A push is survived if the skater does not fall (|φ| = π/2) within this time"
        ),
        Decl {
            key: "max_push",
            // a push is an initial condition, bounded as every parameter
            kind: Kind::above(0.0, crate::params::MAX_MAGNITUDE),
            unset: Some("2 rad/s for sigma, 1 rad for phi"),
            unit: "rad/s or rad",
            doc: "Largest push tried (the cap S)",
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| o.max_push.map_or(Value::Unset, Value::Real),
            set: |o, v| {
                o.max_push = match v {
                    Value::Unset => None,
                    v => Some(real(v)),
                }
            },
        },
        count_option!(
            "coarse",
            coarse as usize,
            1,
            1000,
            "",
            "Coarse pushes scanned upwards before bisecting (max_push · k/coarse)"
        ),
        count_option!(
            "refine",
            refine as usize,
            0,
            60,
            "",
            "Bisection steps in the first coarse interval that falls"
        ),
        real_option!(
            "rtol",
            rtol,
            Kind::open(0.0, 1.0),
            "",
            "Relative tolerance of the integrator (1e-5: on a 60 × 60 map every verdict agreed with DOP853 at 1e-9)"
        ),
        real_option!("atol", atol, Kind::below(0.0, 1.0), "", ATOL_DOC),
        choice_option!(
            "method",
            method,
            Method,
            &["dopri5", "dop853", "radau5", "auto"],
            "Integrator: dopri5 (fast at the map's tolerance), dop853, radau5 (implicit, for stiff damped trucks) or auto (radau5 when the model is stiff)"
        ),
        Decl {
            omitted: &[
                Omission { face: Face::Cli, why: LIBRARY_ONLY },
                Omission { face: Face::Python, why: LIBRARY_ONLY },
                Omission { face: Face::Distributed, why: LIBRARY_ONLY },
            ],
            ..choice_option!(
                "history",
                history,
                HistoryKind,
                &["straight-line", "constant"],
                "History on [−τ, 0] of the delayed skater's runs"
            )
        },
        real_option!(
            "capture",
            capture,
            Kind::below(0.0, 0.5),
            "",
            "Early stop of a survived run once max(|φ|, |σ|/α_g) has stayed below capture · φ* for τ (φ*: the smallest nontrivial equilibrium tilt), where |Re λ₁| · horizon ≥ 1; 0 runs every survivor to the horizon"
        ),
        solution_option!(solution),
        // the flag is the warm start's negation, so it is written out, not a flag_option!
        Decl {
            key: "exhaustive",
            kind: Kind::Flag,
            unset: None,
            unit: "",
            doc: "Run the full scan and bisection at every point of a map instead of starting from the left neighbour's bracket (the warm start, ≈ 3× fewer simulations, the same brackets wherever survival is monotone in the push)",
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| Value::Flag(!o.warm_start),
            set: |o, v| o.warm_start = !flag(v),
        },
    ]
};
