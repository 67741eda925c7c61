//! The initial history of a delayed run on [t0 − τ, t0]: what the neutral DDE (3.4.3) needs
//! besides the state x(t0) (after DelayDiffEq.jl's `HistoryFunction`).

use serde::{Deserialize, Serialize};
use std::sync::Arc;
use wobble_ode::Solution;

/// The closed choice of history of the thesis cases and the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum HistoryKind {
    /// Straight-line motion before t = 0 (Appendix E, (E.0.1)): σ = φ = 0, X(t) = X(0) + V t,
    /// Y = Y(0), ψ = ψ(0), while the state at t = 0 is the initial condition.
    #[default]
    StraightLine,
    /// The initial state held constant (zero derivative) on [−τ, 0].
    Constant,
}

impl HistoryKind {
    /// Both kinds.
    pub const ALL: [HistoryKind; 2] = [HistoryKind::StraightLine, HistoryKind::Constant];

    /// The command-line name (`straight-line`, `constant`).
    pub fn name(self) -> &'static str {
        match self {
            HistoryKind::StraightLine => "straight-line",
            HistoryKind::Constant => "constant",
        }
    }
}

/// A user history: writes x(t) and x′(t) for t ∈ [t0 − τ, t0] into its two slices (of the
/// model's state dimension, in the order of [`crate::ModelKind::state_names`]).
pub type HistoryFn = dyn Fn(f64, &mut [f64], &mut [f64]) + Send + Sync;

/// The initial history of a run on [t0 − τ, t0] (only delayed models read it).
///
/// At t0 the history gives left limits: the state x(t0) of the run (the parameters' initial
/// conditions unless [`super::SimProblem::initial_state`] says otherwise) may differ from it.
#[derive(Clone)]
#[non_exhaustive]
pub enum History {
    /// Straight-line motion (E.0.1) before t0: σ = φ = 0, X(t) = X(t0) + V (t − t0), Y, ψ
    /// constant.
    StraightLine,
    /// The initial state x(t0) held constant, zero derivative.
    Constant,
    /// A previous run (made by `History::from(simulation)`), shifted in time so that its
    /// final time is the new t0: x(t) = x_prev(t_final,prev + t − t0) and likewise x′ (its
    /// own history where the shifted time falls before its start). Unless an initial state
    /// is given, the new run starts from the previous run's final state.
    Previous(Arc<Past>),
    /// Any function giving x(t) and x′(t) on [t0 − τ, t0].
    Function(Arc<HistoryFn>),
}

impl History {
    /// A history from a function `f(t, x, dx)` writing x(t) and x′(t).
    pub fn function(f: impl Fn(f64, &mut [f64], &mut [f64]) + Send + Sync + 'static) -> Self {
        History::Function(Arc::new(f))
    }

    /// A short name: `straight-line`, `constant`, `previous` or `function`.
    pub fn name(&self) -> &'static str {
        match self {
            History::StraightLine => HistoryKind::StraightLine.name(),
            History::Constant => HistoryKind::Constant.name(),
            History::Previous(_) => "previous",
            History::Function(_) => "function",
        }
    }

    /// Write x(t), x′(t) for t ≤ t0 of a run that starts at t0 from x0 with speed `v`.
    pub(crate) fn eval(&self, at: &Start<'_>, t: f64, x: &mut [f64], dx: &mut [f64]) {
        match self {
            History::StraightLine => {
                // (E.0.1): only the position moves, X along the board at speed V
                let x0 = at.x0;
                x.copy_from_slice(x0);
                x[0] = 0.0;
                x[1] = 0.0;
                x[2] = x0[2] + at.v * (t - at.t0);
                dx.iter_mut().for_each(|d| *d = 0.0);
                dx[2] = at.v;
            }
            History::Constant => {
                x.copy_from_slice(at.x0);
                dx.iter_mut().for_each(|d| *d = 0.0);
            }
            History::Previous(prev) => prev.eval(prev.t_final() + (t - at.t0), x, dx),
            History::Function(f) => f(t, x, dx),
        }
    }
}

/// The past of a finished run, kept as the history of another: its dense output and the
/// history before it.
#[derive(Debug, Clone)]
pub struct Past {
    pub(crate) solution: Solution,
    pub(crate) history: History,
    pub(crate) v: f64,
}

impl Past {
    /// The run's final time.
    pub fn t_final(&self) -> f64 {
        self.solution.t_final()
    }

    /// The run's final state.
    pub fn x_final(&self) -> &[f64] {
        self.solution.x_final()
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.solution.dim()
    }

    /// x(t), x′(t) at any t ≤ t_final.
    pub(crate) fn eval(&self, t: f64, x: &mut [f64], dx: &mut [f64]) {
        eval_past(&self.solution, &self.history, self.v, t, x, dx)
    }
}

/// x(t) and x′(t) of a run's past at any t ≤ t_final: its dense output on
/// [t_start, t_final], its history before.
pub(crate) fn eval_past(
    solution: &Solution,
    history: &History,
    v: f64,
    t: f64,
    x: &mut [f64],
    dx: &mut [f64],
) {
    let t0 = solution.t()[0];
    if t >= t0 {
        let tt = t.min(solution.t_final());
        if solution.eval(tt, x).is_err() || solution.eval_derivative(tt, dx).is_err() {
            x.iter_mut().for_each(|v| *v = f64::NAN);
        }
    } else {
        let start = Start {
            t0,
            x0: solution.state(0).unwrap_or(&[]),
            v,
        };
        history.eval(&start, t, x, dx);
    }
}

/// Where a run starts: the time, the state and the speed V (for the straight line).
pub(crate) struct Start<'a> {
    pub(crate) t0: f64,
    pub(crate) x0: &'a [f64],
    pub(crate) v: f64,
}

impl From<HistoryKind> for History {
    fn from(k: HistoryKind) -> Self {
        match k {
            HistoryKind::StraightLine => History::StraightLine,
            HistoryKind::Constant => History::Constant,
        }
    }
}

impl std::fmt::Debug for History {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            History::Previous(s) => f
                .debug_tuple("Previous")
                .field(&format_args!(
                    "a run on [{}, {}]",
                    s.solution.t()[0],
                    s.t_final()
                ))
                .finish(),
            h => f.write_str(h.name()),
        }
    }
}
