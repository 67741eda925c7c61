//! A run as a problem object (after DelayDiffEq.jl's `DDEProblem` and diffsol's builder):
//! model and parameters, options, history, initial state and events, then
//! [`SimProblem::solve`]; a finished run continues with [`Simulation::continue_to`].

use super::events::{solver_events, Role};
use super::history::{History, Start};
use super::options::{SimError, SimOptions};
use super::run::{energy_of, Ending, Simulation};
use super::system::System;
use super::SimEvent;
use crate::error::ModelError;
use crate::groups::Groups;
use crate::model::{AnyModel, Controlled, Controller, EquationsOfMotion, ModelKind};
use crate::params::Params;
use wobble_ode::{solve_neutral, solve_ode, Method, Solution};

/// A simulation to run: a model at parameters, with options, a history, an initial state
/// and events. Built with `with`-style setters, run by [`solve`](SimProblem::solve).
///
/// ```
/// use wobble::simulate::{History, SimProblem};
/// use wobble::{cases, ModelKind};
///
/// let p = cases::get("E.1").unwrap().params;
/// // the delayed skater from a history that is not a straight line, to t = 5
/// let sim = SimProblem::new(ModelKind::DelayedPd, &p)
///     .t_end(5.0)
///     .history(History::function(|t, x, dx| {
///         x.fill(0.0);
///         dx.fill(0.0);
///         (x[1], dx[1]) = (0.01 * t.sin(), 0.01 * t.cos()); // φ
///         (x[0], dx[0]) = (0.01 * t.cos(), -0.01 * t.sin()); // σ = φ′
///     }))
///     .solve()?;
/// assert_eq!(sim.t_final(), 5.0);
/// // … and on to t = 8, continuing from the dense output of the first part
/// let longer = sim.continue_to(8.0)?;
/// assert_eq!(longer.t_final(), 8.0);
/// # Ok::<(), wobble::simulate::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SimProblem {
    kind: ModelKind,
    params: Params,
    options: SimOptions,
    history: History,
    x0: Option<Vec<f64>>,
    events: Vec<SimEvent>,
}

impl SimProblem {
    /// `kind` at validated parameters `p`, with [`SimOptions::default`], the straight-line
    /// history (E.0.1) and the parameters' initial conditions.
    pub fn new(kind: ModelKind, p: &Params) -> Self {
        SimProblem {
            kind,
            params: *p,
            options: SimOptions::default(),
            history: History::StraightLine,
            x0: None,
            events: Vec::new(),
        }
    }

    /// All options at once.
    pub fn options(mut self, options: SimOptions) -> Self {
        self.options = options;
        self
    }

    /// End time \[s\].
    pub fn t_end(mut self, t_end: f64) -> Self {
        self.options.t_end = t_end;
        self
    }

    /// Relative and absolute tolerance.
    pub fn tolerances(mut self, rtol: f64, atol: f64) -> Self {
        self.options.rtol = rtol;
        self.options.atol = atol;
        self
    }

    /// The Runge–Kutta pair.
    pub fn method(mut self, method: Method) -> Self {
        self.options.method = method;
        self
    }

    /// Whether the fall |φ| = π/2 ends the run (default: yes).
    pub fn stop_at_fall(mut self, stop: bool) -> Self {
        self.options.stop_at_fall = stop;
        self
    }

    /// The history on [−τ, 0] (delayed models only; the others ignore it).
    pub fn history(mut self, history: impl Into<History>) -> Self {
        self.history = history.into();
        self
    }

    /// The state at t = 0, in the order of [`ModelKind::state_names`] (default: the
    /// parameters' initial conditions, or the final state of a [`History::Previous`]).
    pub fn initial_state(mut self, x0: impl Into<Vec<f64>>) -> Self {
        self.x0 = Some(x0.into());
        self
    }

    /// Add an event (see [`SimEvent`]); a terminal one ends the run with [`Ending::Event`].
    pub fn event(mut self, event: SimEvent) -> Self {
        self.events.push(event);
        self
    }

    /// The model.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The options.
    pub fn sim_options(&self) -> &SimOptions {
        &self.options
    }

    /// The history.
    pub fn initial_history(&self) -> &History {
        &self.history
    }

    /// Run from t = 0 to `t_end`.
    pub fn solve(&self) -> Result<Simulation, SimError> {
        self.options.validate()?;
        // the one place that decides which equations run (delayed-pd at τ = 0 is pd)
        let model = self.kind.effective(&self.params).build(&self.params)?;
        let x0 = match (&self.x0, &self.history) {
            (Some(x), _) => x.clone(),
            (None, History::Previous(prev)) => prev.solution.x_final().to_vec(),
            (None, _) => model.initial_state(&self.params),
        };
        if x0.len() != model.dim() {
            return Err(SimError::invalid(
                "initial_state",
                x0.len() as f64,
                "the initial state must have one value per state component",
            ));
        }
        if let Some(v) = x0.iter().find(|v| !v.is_finite()) {
            return Err(SimError::invalid(
                "initial_state",
                *v,
                "every component of the initial state must be finite",
            ));
        }
        if let History::Previous(prev) = &self.history {
            if prev.solution.dim() != model.dim() {
                return Err(SimError::invalid(
                    "history",
                    prev.solution.dim() as f64,
                    "a previous run used as history must have the model's state dimension",
                ));
            }
        }
        let start = Start {
            t0: 0.0,
            x0: &x0,
            v: self.params.V,
        };
        let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| self.history.eval(&start, t, x, dx);
        let (solution, ending, warnings) = integrate(self, &model, 0.0, &x0, &hist)?;
        let energy0 = energy_of(self.kind, &self.params, &x0);
        Ok(Simulation::new(
            self.clone(),
            model,
            solution,
            ending,
            warnings,
            energy0,
        ))
    }
}

/// The PD model behind the singular-surface event (3.3.6), for the PD skater (and the
/// delayed one at τ = 0).
fn pd_model(model: &AnyModel) -> Option<&Controlled> {
    match model {
        AnyModel::Controlled(m) if matches!(m.controller(), Controller::Pd) => Some(m),
        _ => None,
    }
}

/// x(t), x′(t) before the start of a run (a history, or the run's own past).
type PastFn<'a> = dyn Fn(f64, &mut [f64], &mut [f64]) + 'a;

/// Integrate `problem` with the effective `model` from (t0, x0) to the problem's t_end,
/// with `hist` on [t0 − τ, t0] for a delayed model.
pub(crate) fn integrate(
    problem: &SimProblem,
    model: &AnyModel,
    t0: f64,
    x0: &[f64],
    hist: &PastFn<'_>,
) -> Result<(Solution, Ending, Vec<String>), SimError> {
    let opts = &problem.options;
    let p = &problem.params;
    // The PD skater stops just before the singular surface B(φ, σ) = 0 of (3.3.6), where
    // σ̇ → ∞ and no integrator can continue.
    let pd = pd_model(model);
    let mut sign = 1.0;
    if let Some(m) = pd {
        let b0 = m.pd_b(x0[1], x0[0]);
        if b0.abs() < super::events::SINGULAR_LEVEL {
            return Err(SimError::Model(ModelError::SingularPd {
                phi: x0[1],
                sigma: x0[0],
                b: b0,
                d_tilde: Groups::new(p).d_tilde.unwrap_or(f64::NAN),
            }));
        }
        sign = b0.signum();
    }
    let (events, roles) = solver_events(
        problem.kind,
        opts.stop_at_fall,
        pd.map(|m| (m, sign)),
        &problem.events,
    );
    let solver = opts.solver();
    let mut warnings = Vec::new();
    let solution = if model.delay() > 0.0 {
        if let Some(dt) = Groups::new(p).d_tilde {
            if dt.abs() >= 1.0 {
                warnings.push(format!(
                    "|d̃| = |α_V θ_a d| = {:.4} ≥ 1: the neutral difference operator \
                     1 + d̃ e^(−λτ) is unstable, so no decay in this run can be trusted",
                    dt.abs()
                ));
            }
        }
        solve_neutral(&System(model), &hist, t0, x0, opts.t_end, &solver, &events)?
    } else {
        solve_ode(&System(model), t0, x0, opts.t_end, &solver, &events)?
    };
    let ending = match solution.terminal_event() {
        None => Ending::Completed,
        Some(e) => match roles[e.index] {
            Role::Fall => Ending::Fell { t: e.t },
            Role::Singular => Ending::Singular { t: e.t },
            Role::User(index) => Ending::Event { index, t: e.t },
        },
    };
    Ok((solution, ending, warnings))
}
