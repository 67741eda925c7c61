//! A run as a problem object (after DelayDiffEq.jl's `DDEProblem` and diffsol's builder):
//! model and parameters, options, history, initial state and events, then
//! [`SimProblem::solve`]; a finished run continues with [`Simulation::continue_to`].

use super::events::SimEvent;
use super::history::History;
use super::options::SimOptions;
use crate::model::ModelKind;
use crate::params::Params;
use wobble_ode::Method;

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
    pub(super) kind: ModelKind,
    pub(super) params: Params,
    pub(super) options: SimOptions,
    pub(super) history: History,
    pub(super) x0: Option<Vec<f64>>,
    pub(super) events: Vec<SimEvent>,
    pub(super) t0: f64,
    /// A user control law in place of the parameters' PD law ([`SimProblem::controller`]).
    pub(super) law: Option<crate::controller::SharedController>,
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
            t0: 0.0,
            law: None,
        }
    }

    /// Simulate the delayed skater with the user law `law` in place of the parameters' PD
    /// law (3.4.1) ([`crate::controller::Controller`],
    /// [`crate::model::Controlled::with_law`]): the model must be
    /// [`ModelKind::DelayedPd`], the history is of that skater's state.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use wobble::controller::{Signal, Term, TermsLaw};
    /// use wobble::simulate::SimProblem;
    /// use wobble::{cases, ModelKind};
    /// let p = cases::get("E.1").unwrap().params;
    /// // Table E.1's P, D through separate delays, as terms
    /// let law = TermsLaw::from_torque_gains(&[
    ///     Term { gain: p.P, signal: Signal::Phi, delay: 0.1 },
    ///     Term { gain: p.D, signal: Signal::Sigma, delay: 0.2 },
    /// ], p.s_t)?;
    /// let sim = SimProblem::new(ModelKind::DelayedPd, &p).t_end(2.0).controller(Arc::new(law)).solve()?;
    /// assert_eq!(sim.t_final(), 2.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn controller(mut self, law: crate::controller::SharedController) -> Self {
        self.law = Some(law);
        self
    }

    /// The user control law, if any ([`SimProblem::controller`]).
    pub fn user_law(&self) -> Option<&crate::controller::SharedController> {
        self.law.as_ref()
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

    /// The start time t0 \[s\] (default 0): the run covers [t0, t_end] and its history
    /// [t0 − τ, t0]. A [`History::Previous`] is shifted so that its final time is t0; with
    /// t0 = its final time, the new run continues the previous one in absolute time.
    pub fn start_time(mut self, t0: f64) -> Self {
        self.t0 = t0;
        self
    }

    /// The history on [t0 − τ, t0] (delayed models only; the others ignore it).
    pub fn history(mut self, history: impl Into<History>) -> Self {
        self.history = history.into();
        self
    }

    /// The state at t0, in the order of [`ModelKind::state_names`] (default: the
    /// parameters' initial conditions, or the final state of a [`History::Previous`]).
    pub fn initial_state(mut self, x0: impl Into<Vec<f64>>) -> Self {
        self.x0 = Some(x0.into());
        self
    }

    /// Add an event (see [`SimEvent`]); a terminal one ends the run with [`super::Ending::Event`].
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

    /// The start time t0 \[s\].
    pub fn t_start(&self) -> f64 {
        self.t0
    }
}
