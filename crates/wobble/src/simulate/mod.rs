//! Simulation of every model: adaptive Runge–Kutta for the ODE models, the neutral DDE
//! solver for the delayed skater, with the fall event |φ| = π/2, the board tilt β, the
//! control torque M_c and the energy error (A.0.1) as outputs.
//!
//! | stage | file |
//! |---|---|
//! | options and errors | `options.rs`: [`SimOptions`], [`SimError`] |
//! | the problem | `problem.rs`: [`SimProblem`] (model, parameters, options, history, events) |
//! | the history on [−τ, 0] | `history.rs`: [`History`], [`HistoryKind`] |
//! | events | `events.rs`: fall, the PD skater's singular surface (3.3.6), [`SimEvent`] |
//! | the adapter to `wobble_ode` | `system.rs` (one for every run of the crate) |
//! | running it | `solve.rs`: [`SimProblem::solve`], [`Simulation::continue_to`] |
//! | the result | `run.rs`: [`Simulation`], [`Samples`], [`Ending`], [`Outcome`] |
//!
//! The thesis's cases run with [`simulate`]; anything else with a [`SimProblem`]:
//!
//! ```
//! use wobble::simulate::{simulate, HistoryKind, Outcome, SimOptions};
//! use wobble::cases;
//!
//! let case = cases::get("E.1").unwrap();
//! let sim = simulate(case.model, &case.params, &SimOptions::default(), HistoryKind::StraightLine)?;
//! assert_eq!(sim.t_final(), 20.0);
//! println!("{}", sim.outcome().label());
//! # Ok::<(), wobble::simulate::SimError>(())
//! ```

mod events;
mod history;
mod options;
mod problem;
mod run;
mod solve;
mod system;
pub(crate) mod window;

pub(crate) use events::fall_events;
pub use events::{EventFn, SimEvent};
pub use history::{History, HistoryFn, HistoryKind, Past};
pub use options::{SettleOptions, SimError, SimOptions, TrajectoryOptions, MAX_SAMPLES};
pub use problem::SimProblem;
pub use run::{Ending, Outcome, Samples, Simulation};
pub use solve::check_run_length;
pub(crate) use system::System;
pub use wobble_ode::{Direction, EventHit, Method, SolutionConcept};

use crate::model::ModelKind;
use crate::params::Params;

/// Simulate `kind` at validated parameters `p` from their initial conditions with the
/// history `history` (the thesis-case call; [`SimProblem`] offers more).
pub fn simulate(
    kind: ModelKind,
    p: &Params,
    opts: &SimOptions,
    history: HistoryKind,
) -> Result<Simulation, SimError> {
    SimProblem::new(kind, p)
        .options(opts.clone())
        .history(history)
        .solve()
}
