//! The options of a run and why a run could not be made.

use crate::error::ModelError;
use wobble_ode::{Method, SolutionConcept};

/// Options of a simulation: end time, tolerances, method, the fall stop, the memory limit.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SimOptions {
    /// End time \[s\], > 0.
    pub t_end: f64,
    /// Relative tolerance, in \[`MIN_RTOL` = 100 ε ≈ 2.2e-14, 1).
    pub rtol: f64,
    /// Absolute tolerance, in [0, 1).
    pub atol: f64,
    /// Runge–Kutta method: `Method::Auto` by default — DOP853, or the implicit Radau5 when
    /// the model says it is stiff (damped trucks at small c_t, rate s_t/c_t); DOPRI5 for
    /// loose tolerances.
    pub method: Method,
    /// Stop when the skater falls, |φ| = π/2 (the thesis: "the simulation is unrealistic
    /// if |φ| > π/2").
    pub stop_at_fall: bool,
    /// Limit on stored steps, so a diverging run stops instead of filling memory; a run
    /// that needs more (estimated up front, [`crate::simulate::SimProblem::min_steps`]) is
    /// refused before it starts.
    pub max_stored_steps: usize,
    /// Stop early once the run has settled (`--until-settled`): `None` (default) runs to
    /// t_end. A settled run ends with [`Ending::Settled`](super::Ending::Settled).
    pub settle: Option<SettleOptions>,
    /// Which solution of the neutral delayed skater (3.4.3) a push starts
    /// ([`SolutionConcept`]; `--solution`): Hale's (default), with the difference operator
    /// σ + α_V θ_a cos φ sin β continuous and σ jumping at every kτ, the limit of the
    /// regularised board (a truck damper c_t → 0); or the pointwise one of the thesis's
    /// App. E figures (σ continuous). The other models ignore it.
    pub solution: SolutionConcept,
}

/// When a run counts as settled: |φ| ≤ `threshold` \[rad\] and |σ| ≤ `threshold` \[rad/s\]
/// at every accepted step over the last `window` seconds (straight running restored, the
/// deviations of §2–3 decayed).
#[derive(derive_setters::Setters, Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct SettleOptions {
    /// Largest |φ| \[rad\] and |σ| \[rad/s\] counted as settled, > 0. Default 1e-6.
    pub threshold: f64,
    /// How long both must stay within the threshold \[s\], > 0. Default 10 s.
    pub window: f64,
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            threshold: 1e-6,
            window: 10.0,
        }
    }
}

/// The smallest relative tolerance: a hundred times the machine epsilon (tighter ones
/// end in step-size underflow).
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            t_end: 20.0,
            rtol: 1e-8,
            atol: 1e-10,
            method: Method::Auto,
            stop_at_fall: true,
            max_stored_steps: 2_000_000,
            settle: None,
            solution: SolutionConcept::Hale,
        }
    }
}

impl SimOptions {
    /// Check every field against its declaration
    /// ([`SimOptions::declarations`](crate::options::Declared::declarations)); the first
    /// one out of range is the error.
    pub fn validate(&self) -> Result<(), SimError> {
        crate::options::check_all(self).map_err(SimError::from)
    }

    /// The solver options: method and tolerances, at most `max_stored_steps` stored steps
    /// and four times as many in all.
    pub(crate) fn solver(&self) -> wobble_ode::Options {
        let mut o = wobble_ode::Options::new(self.method, self.rtol, self.atol);
        o.max_stored_steps = self.max_stored_steps;
        o.max_steps = self.max_stored_steps.saturating_mul(4);
        o.solution = self.solution;
        o
    }
}

/// Why a simulation could not run or finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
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

impl From<crate::options::OptionError> for SimError {
    fn from(e: crate::options::OptionError) -> Self {
        SimError::InvalidOption {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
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

/// The options of a simulation, declared once ([`crate::options`]): `wobble simulate`'s
/// arguments, `wobble.simulate`'s keywords, the explorer's `/api/simulate` query.
impl crate::options::Declared for SimOptions {
    const ANALYSIS: &'static str = "simulate";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &SIM_OPTIONS
    }
}

static SIM_OPTIONS: [crate::options::Decl<SimOptions>; 10] = {
    use crate::options::{
        choice_option, count_option, flag_option, real, real_option, solution_option, Decl, Face,
        Kind, Omission, Value, ATOL_DOC, RTOL_DOC,
    };
    const EXPLORER_FIXED: &[Omission] = &[Omission {
        face: Face::Explorer,
        why: "the explorer's runs use the library's settings (its page asks for t_end only)",
    }];
    [
        real_option!("t_end", t_end, Kind::above(0.0, f64::INFINITY), "s", "End time"),
        Decl {
            omitted: EXPLORER_FIXED,
            ..real_option!("rtol", rtol, Kind::below(MIN_RTOL, 1.0), "", RTOL_DOC)
        },
        Decl {
            omitted: EXPLORER_FIXED,
            ..real_option!("atol", atol, Kind::below(0.0, 1.0), "", ATOL_DOC)
        },
        Decl {
            omitted: EXPLORER_FIXED,
            ..choice_option!(
                "method",
                method,
                Method,
                &["auto", "dop853", "dopri5", "radau5"],
                "Integrator: auto (dop853, or the implicit radau5 when the model is stiff: damped trucks at small c_t, rate s_t/c_t), dop853 (8th order), dopri5, radau5"
            )
        },
        Decl {
            omitted: EXPLORER_FIXED,
            ..solution_option!(solution)
        },
        Decl {
            omitted: EXPLORER_FIXED,
            aliases: &["no_fall_stop"],
            ..flag_option!(
                "stop_at_fall",
                stop_at_fall,
                "Stop when the skater falls (|φ| = π/2); the thesis calls runs past it unrealistic"
            )
        },
        Decl {
            omitted: EXPLORER_FIXED,
            // the memory bounds it (each face checks what it may allocate)
            ..count_option!(
                "max_steps",
                max_stored_steps as usize,
                1,
                u64::MAX,
                "",
                "Most integration steps stored (a run that needs more is refused up front; about 450 bytes a step)"
            )
        },
        Decl {
            key: "until_settled",
            kind: Kind::Flag,
            unset: None,
            unit: "",
            doc: "Stop early once |φ| and |σ| have stayed within settle_threshold over the last settle_window (reported as ending \"settled\")",
            omitted: EXPLORER_FIXED,
            requires: None,
            aliases: &[],
            get: |o| Value::Flag(o.settle.is_some()),
            set: |o, v| {
                o.settle = if crate::options::flag(v) {
                    Some(o.settle.unwrap_or_default())
                } else {
                    None
                }
            },
        },
        Decl {
            key: "settle_threshold",
            kind: Kind::above(0.0, f64::INFINITY),
            unset: None,
            unit: "rad, rad/s",
            doc: "Settling threshold for |φ| and |σ|",
            omitted: EXPLORER_FIXED,
            requires: Some("until_settled"),
            aliases: &[],
            get: |o| Value::Real(o.settle.unwrap_or_default().threshold),
            set: |o, v| {
                let s = o.settle.get_or_insert_with(SettleOptions::default);
                s.threshold = real(v);
            },
        },
        Decl {
            key: "settle_window",
            kind: Kind::above(0.0, f64::INFINITY),
            unset: None,
            unit: "s",
            doc: "How long φ and σ must stay within the threshold",
            omitted: EXPLORER_FIXED,
            requires: Some("until_settled"),
            aliases: &[],
            get: |o| Value::Real(o.settle.unwrap_or_default().window),
            set: |o, v| {
                let s = o.settle.get_or_insert_with(SettleOptions::default);
                s.window = real(v);
            },
        },
    ]
};

/// The most uniform samples of a trajectory a face writes or draws (each sample is a row
/// of eight or ten numbers).
pub const MAX_SAMPLES: usize = 10_000_000;

/// What a simulation's faces choose besides the run's own options ([`SimOptions`]): the
/// history of the delayed skater on [−τ, 0] and how many uniform samples of the trajectory
/// they write (`trajectory.csv`) or draw. Declared once ([`crate::options`]), as
/// [`SimOptions`] is: `wobble simulate --history/--samples`, Python's `history=` and
/// `Simulation.sample(n)`, the explorer's `/api/simulate?history=…&samples=…`.
#[derive(derive_setters::Setters, Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TrajectoryOptions {
    /// The history on [−τ, 0]: the straight line of Appendix E (E.0.1) by default.
    pub history: super::HistoryKind,
    /// Uniform samples of [t_start, t_final], 2 ≤ samples ≤ [`MAX_SAMPLES`].
    pub samples: usize,
}

impl Default for TrajectoryOptions {
    fn default() -> Self {
        TrajectoryOptions {
            history: super::HistoryKind::StraightLine,
            samples: 2001,
        }
    }
}

impl crate::options::Declared for TrajectoryOptions {
    const ANALYSIS: &'static str = "simulate";
    const SET: &'static str = "simulate.trajectory";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &TRAJECTORY_OPTIONS
    }
}

static TRAJECTORY_OPTIONS: [crate::options::Decl<TrajectoryOptions>; 2] = {
    use crate::options::{choice_option, count_option, Decl, Face, Omission};
    [
        choice_option!(
            "history",
            history,
            super::HistoryKind,
            &["straight-line", "constant"],
            "History of the delayed skater on [−τ, 0]: straight-line (Appendix E, (E.0.1)) or constant (the initial state held); only for a model with a delay"
        ),
        Decl {
            omitted: &[Omission {
                face: Face::Python,
                why: "a Python simulation keeps every step and samples it on demand: Simulation.sample(n) and to_pandas(n), whose n defaults to this option's default and is checked by its range",
            }],
            ..count_option!(
                "samples",
                samples as usize,
                2,
                MAX_SAMPLES as u64,
                "",
                "Uniform samples of the trajectory written (trajectory.csv) and drawn"
            )
        },
    ]
};
