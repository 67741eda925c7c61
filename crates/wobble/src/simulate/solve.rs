//! Running a [`SimProblem`]: the one integration of every run (events, the PD skater's
//! singular surface, the neutral solver or the ODE solver through the adapter), and the
//! continuation of a finished [`Simulation`].

use super::events::{solver_events, Role, SINGULAR_LEVEL};
use super::history::{History, Start};
use super::options::SimError;
use super::problem::SimProblem;
use super::run::{energy_of, Ending, Simulation};
use super::system::System;
use crate::error::ModelError;
use crate::groups::Groups;
use crate::model::{AnyModel, Controlled, Controller, EquationsOfMotion};
use wobble_ode::{solve_neutral, solve_ode, Solution};

impl SimProblem {
    /// Run from t0 (0 unless [`SimProblem::start_time`] says otherwise) to `t_end`.
    pub fn solve(&self) -> Result<Simulation, SimError> {
        self.options.validate()?;
        self.params.validate()?;
        if !(self.t0.is_finite() && self.options.t_end > self.t0) {
            return Err(SimError::invalid(
                if self.t0.is_finite() {
                    "t_end"
                } else {
                    "start_time"
                },
                if self.t0.is_finite() {
                    self.options.t_end
                } else {
                    self.t0
                },
                "the end time must be finite and after the start time (a finite number of s)",
            ));
        }
        // the one place that decides which equations run (delayed-pd at τ = 0 is pd)
        let model = self.kind.effective(&self.params).build(&self.params)?;
        let x0 = match (&self.x0, &self.history) {
            (Some(x), _) => x.clone(),
            (None, History::Previous(prev)) => prev.x_final().to_vec(),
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
            if prev.dim() != model.dim() {
                return Err(SimError::invalid(
                    "history",
                    prev.dim() as f64,
                    "a previous run used as history must have the model's state dimension",
                ));
            }
        }
        let start = Start {
            t0: self.t0,
            x0: &x0,
            v: self.params.V,
        };
        let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| self.history.eval(&start, t, x, dx);
        let (solution, ending, warnings) = integrate(self, &model, self.t0, &x0, &hist)?;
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

impl Simulation {
    /// Continue a run that reached its end time to the later time `t_end`: the state at
    /// t_final starts the next part and, for a delayed model, the run's own dense output on
    /// [t_final − τ, t_final] is its history (diffsol's resumable solve). The result covers
    /// [t_start, t_end] with one dense output. A run stopped by an event cannot continue.
    pub fn continue_to(&self, t_end: f64) -> Result<Simulation, SimError> {
        if self.ending != Ending::Completed {
            return Err(SimError::invalid(
                "continue_to",
                self.t_final(),
                "only a run that reached its end time can be continued (this one stopped at an event)",
            ));
        }
        let tf = self.t_final();
        if !(t_end.is_finite() && t_end > tf) {
            return Err(SimError::invalid(
                "t_end",
                t_end,
                "a run continues to a finite time after its final time",
            ));
        }
        let mut problem = self.problem.clone();
        problem = problem.t_end(t_end);
        let x0 = self.solution.x_final().to_vec();
        let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| self.past(t, x, dx);
        let (next, ending, warnings) = integrate(&problem, &self.model, tf, &x0, &hist)?;
        let mut solution = self.solution.clone();
        solution.append(&next)?;
        let mut all = self.warnings.clone();
        all.extend(warnings.into_iter().filter(|w| !self.warnings.contains(w)));
        Ok(Simulation::new(
            problem,
            self.model.clone(),
            solution,
            ending,
            all,
            self.energy0,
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
        if b0.abs() < SINGULAR_LEVEL {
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
