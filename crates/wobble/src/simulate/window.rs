//! Windows of a long run in relative time: each starts at t = 0 from the last state of the
//! previous one, whose dense output (shifted by its length) is the history. The amplitude
//! sweeps and the chunked basin pushes integrate through this (fall events terminal), so a
//! long settle never stores more than one window.

use super::history::{History, Start as HistoryStart};
use super::system::MultiSystem;
use super::System;
use crate::model::{AnyModel, EquationsOfMotion};
use wobble_ode::{solve_multi_delay, solve_neutral, solve_ode, Event, Options, Solution};

/// Where a window starts from.
pub(crate) enum Start<'a> {
    /// The parameters' initial conditions, the straight-line history (E.0.1).
    Fresh,
    /// The end of a previous window (its state, and its dense output as history).
    Continue(&'a Solution),
}

/// Integrate one window of `len` seconds from `x0` (fall events terminal): an ODE unless
/// `delayed`; a delayed model by the solver [`super::SimProblem::solve`] takes for it — one
/// delay by `solve_neutral`, several constant delays (separate reflex delays τ_P ≠ τ_D, a
/// delay window's edges τ ∓ w/2: [`EquationsOfMotion::several_delays`]) by
/// `solve_multi_delay`. The previous window, continued, must be at least the model's longest
/// lag ([`EquationsOfMotion::delay`]) long: it is the whole history.
pub(crate) fn window(
    model: &AnyModel,
    delayed: bool,
    start: &Start<'_>,
    x0: &[f64],
    v: f64,
    len: f64,
    opts: &Options,
) -> Result<Solution, wobble_ode::Error> {
    let events = super::fall_events();
    if !delayed {
        return solve_ode(&System(model), 0.0, x0, len, opts, &events);
    }
    match start {
        Start::Fresh => {
            let at = HistoryStart { t0: 0.0, x0, v };
            let hist =
                |t: f64, x: &mut [f64], dx: &mut [f64]| History::StraightLine.eval(&at, t, x, dx);
            delayed_run(model, &hist, x0, len, opts, &events)
        }
        Start::Continue(prev) => {
            let tf = prev.t_final();
            let hist = move |t: f64, x: &mut [f64], dx: &mut [f64]| {
                let s = (tf + t).max(0.0);
                if prev.eval(s, x).is_err() || prev.eval_derivative(s, dx).is_err() {
                    x.iter_mut().for_each(|v| *v = f64::NAN);
                }
            };
            delayed_run(model, &hist, x0, len, opts, &events)
        }
    }
}

/// x(t), x′(t) before a window's start.
type HistFn<'a> = dyn Fn(f64, &mut [f64], &mut [f64]) + 'a;

/// One delayed window from t = 0 to `len` with history `hist`.
fn delayed_run(
    model: &AnyModel,
    hist: &HistFn<'_>,
    x0: &[f64],
    len: f64,
    opts: &Options,
    events: &[Event<'_>],
) -> Result<Solution, wobble_ode::Error> {
    match model.several_delays() {
        Some(delays) => solve_multi_delay(
            &MultiSystem { model, delays },
            &hist,
            0.0,
            x0,
            len,
            opts,
            events,
        ),
        None => solve_neutral(&System(model), &hist, 0.0, x0, len, opts, events),
    }
}
