//! Windows of a long run in relative time: each starts at t = 0 from the last state of the
//! previous one, whose dense output (shifted by its length) is the history. The amplitude
//! sweeps and the chunked basin pushes integrate through this (fall events terminal), so a
//! long settle never stores more than one window.

use super::history::{History, Start as HistoryStart};
use super::System;
use crate::model::AnyModel;
use wobble_ode::{solve_neutral, solve_ode, Options, Solution};

/// Where a window starts from.
pub(crate) enum Start<'a> {
    /// The parameters' initial conditions, the straight-line history (E.0.1).
    Fresh,
    /// The end of a previous window (state and last τ seconds).
    Continue(&'a Solution),
}

/// Integrate one window of `len` seconds from `x0` (fall events terminal), as a neutral DDE
/// if `delayed`.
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
            solve_neutral(&System(model), &hist, 0.0, x0, len, opts, &events)
        }
        Start::Continue(prev) => {
            let tf = prev.t_final();
            let hist = move |t: f64, x: &mut [f64], dx: &mut [f64]| {
                let s = (tf + t).max(0.0);
                if prev.eval(s, x).is_err() || prev.eval_derivative(s, dx).is_err() {
                    x.iter_mut().for_each(|v| *v = f64::NAN);
                }
            };
            solve_neutral(&System(model), &hist, 0.0, x0, len, opts, &events)
        }
    }
}
