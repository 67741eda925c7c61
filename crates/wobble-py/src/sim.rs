//! `wobble.simulate` and `wobble.Simulation`.
//!
//! A built-in history ("straight-line", "constant") runs `wobble::simulate::simulate`, the
//! CLI's code path. A Python callable or a previous simulation as the history of the
//! delayed skater runs [`run_with_history`] here: the library's `simulate` takes only a
//! built-in history today, so this drives `wobble_ode::solve_neutral` with the same model,
//! options and fall events (a test checks that a callable returning the straight-line
//! history reproduces the built-in run exactly). Once the library's simulation problem
//! object with user histories lands, [`run_with_history`] should call it instead.

use crate::errors::{self, guard, ParamError};
use crate::interrupt::{run_watched, Control, POLL};
use crate::params::PyParams;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::cell::Cell;
use std::f64::consts::FRAC_PI_2;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::Instant;
use wobble::model::{AnyModel, EquationsOfMotion, Lag, ModelKind};
use wobble::params::Params;
use wobble::simulate::{simulate as lib_simulate, Ending, HistoryKind, Outcome, SimOptions};
use wobble::Groups;
use wobble_ode::{
    solve_neutral, Direction, Event, Method, NeutralDdeSystem, Options, RhsError, Solution,
};

/// Where the history of a run with a user history comes from.
enum Source {
    /// A Python callable t ↦ (x, x′).
    Callable(Py<PyAny>),
    /// A previous simulation (continuation).
    Previous(Arc<Run>),
}

/// A run with a user history (see the module documentation).
struct CustomRun {
    kind: ModelKind,
    params: Params,
    solution: Solution,
    ending: Ending,
    warnings: Vec<String>,
    model: AnyModel,
    source: Source,
    t0: f64,
}

/// A finished simulation.
enum Run {
    /// Through the library (built-in history): the CLI's numbers.
    Lib(wobble::simulate::Simulation),
    /// With a user history.
    Custom(CustomRun),
}

impl Run {
    fn solution(&self) -> &Solution {
        match self {
            Run::Lib(s) => &s.solution,
            Run::Custom(c) => &c.solution,
        }
    }
    fn kind(&self) -> ModelKind {
        match self {
            Run::Lib(s) => s.kind,
            Run::Custom(c) => c.kind,
        }
    }
    fn ending(&self) -> Ending {
        match self {
            Run::Lib(s) => s.ending,
            Run::Custom(c) => c.ending,
        }
    }
    fn t0(&self) -> f64 {
        match self {
            Run::Lib(_) => 0.0,
            Run::Custom(c) => c.t0,
        }
    }
}

/// Evaluate a user history at t (the caller may or may not hold the GIL).
fn eval_source(src: &Source, dim: usize, t: f64, x: &mut [f64], dx: &mut [f64]) -> PyResult<()> {
    match src {
        Source::Callable(f) => Python::attach(|py| {
            let r = f.bind(py).call1((t,))?;
            let bad = |what: String| {
                ParamError::new_err(format!(
                    "history({t}) must return (x, dx): two sequences of {dim} finite numbers \
                     (the state and its derivative in state_names order); {what}"
                ))
            };
            let (a, b): (Vec<f64>, Vec<f64>) = r.extract().map_err(|_| {
                bad(format!(
                    "got {}",
                    r.repr().map(|s| s.to_string()).unwrap_or_default()
                ))
            })?;
            if a.len() != dim || b.len() != dim {
                return Err(bad(format!("got lengths {} and {}", a.len(), b.len())));
            }
            if a.iter().chain(&b).any(|v| !v.is_finite()) {
                return Err(bad("got a value that is not finite".into()));
            }
            x.copy_from_slice(&a);
            dx.copy_from_slice(&b);
            Ok(())
        }),
        Source::Previous(run) => {
            let s = run.solution();
            s.eval(t, x)
                .and_then(|()| s.eval_derivative(t, dx))
                .map_err(|e| errors::SimulationError::new_err(format!("history: {e}")))
        }
    }
}

/// The model as a neutral DDE system for `solve_neutral`.
struct Dde<'a>(&'a AnyModel);

impl NeutralDdeSystem for Dde<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn delay(&self) -> f64 {
        self.0.delay()
    }
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        x_tau: &[f64],
        dx_tau: &[f64],
        dxdt: &mut [f64],
    ) -> Result<(), RhsError> {
        self.0
            .rhs(
                t,
                x,
                Some(Lag {
                    x: x_tau,
                    dx: dx_tau,
                }),
                dxdt,
            )
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

fn check_options(opts: &SimOptions, t0: f64) -> PyResult<()> {
    if !(opts.t_end.is_finite() && opts.t_end > t0) {
        return Err(ParamError::new_err(format!(
            "t_end = {}: the end time must be a finite number > {t0} s (the start time)",
            opts.t_end
        )));
    }
    if !(opts.rtol.is_finite() && opts.rtol > 0.0) {
        return Err(ParamError::new_err(format!(
            "rtol = {}: the relative tolerance must be > 0",
            opts.rtol
        )));
    }
    if !(opts.atol.is_finite() && opts.atol >= 0.0) {
        return Err(ParamError::new_err(format!(
            "atol = {}: the absolute tolerance must be ≥ 0",
            opts.atol
        )));
    }
    Ok(())
}

/// The delayed skater from (t0, x0) with a user history on [t0 − τ, t0], with the
/// library's options and fall events plus a terminal event that stops the run when the
/// call is cancelled or the history failed.
fn run_with_history(
    kind: ModelKind,
    p: Params,
    opts: SimOptions,
    t0: f64,
    x0: Vec<f64>,
    source: Source,
    ctl: &Control,
) -> PyResult<CustomRun> {
    let model = kind.build(&p).map_err(|e| errors::sim(e.into()))?;
    let dim = model.dim();
    let mut ode_opts = Options::new(opts.method, opts.rtol, opts.atol);
    ode_opts.max_stored_steps = opts.max_stored_steps;
    ode_opts.max_steps = opts.max_stored_steps.saturating_mul(4);
    let failure: Mutex<Option<PyErr>> = Mutex::new(None);
    let fail = |e: PyErr| {
        let mut slot = failure.lock().unwrap_or_else(|p| p.into_inner());
        slot.get_or_insert(e);
        ctl.cancel.store(true, Ordering::Relaxed);
    };
    let iphi = 1; // φ in the controlled models' state (σ, φ, X, Y, ψ)
    let mut events = Vec::new();
    if opts.stop_at_fall {
        events.push(
            Event::new(move |_t, x: &[f64]| x[iphi] - FRAC_PI_2)
                .direction(Direction::Rising)
                .terminal(),
        );
        events.push(
            Event::new(move |_t, x: &[f64]| x[iphi] + FRAC_PI_2)
                .direction(Direction::Falling)
                .terminal(),
        );
    }
    let stop_index = events.len();
    // checked after every step: run Python's signal handlers every POLL (this thread has
    // released the GIL), and stop when cancelled
    let last_poll = Cell::new(Instant::now());
    events.push(
        Event::new(|_t, _x: &[f64]| {
            if !ctl.cancelled() && last_poll.get().elapsed() >= POLL {
                last_poll.set(Instant::now());
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    fail(e);
                }
            }
            if ctl.cancelled() {
                -1.0
            } else {
                1.0
            }
        })
        .direction(Direction::Falling)
        .terminal(),
    );
    let mut warnings = Vec::new();
    if let Some(dt) = Groups::new(&p).d_tilde {
        if dt.abs() >= 1.0 {
            warnings.push(format!(
                "|d̃| = |α_V θ_a d| = {:.4} ≥ 1: the neutral difference operator \
                 1 + d̃ e^(−λτ) is unstable, so no decay in this run can be trusted",
                dt.abs()
            ));
        }
    }
    let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| {
        if ctl.cancelled() {
            x.fill(0.0);
            dx.fill(0.0);
            return;
        }
        if let Err(e) = eval_source(&source, dim, t, x, dx) {
            fail(e);
            x.fill(0.0);
            dx.fill(0.0);
        }
    };
    let result = solve_neutral(&Dde(&model), &hist, t0, &x0, opts.t_end, &ode_opts, &events);
    drop(events);
    if let Some(e) = failure.lock().unwrap_or_else(|p| p.into_inner()).take() {
        return Err(e);
    }
    let solution =
        result.map_err(|e| errors::SimulationError::new_err(format!("integration failed: {e}")))?;
    let ending = match solution.terminal_event() {
        None => Ending::Completed,
        Some(e) if e.index == stop_index => {
            return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(()))
        }
        Some(e) => Ending::Fell { t: e.t },
    };
    Ok(CustomRun {
        kind,
        params: p,
        solution,
        ending,
        warnings,
        model,
        source,
        t0,
    })
}

/// Uniform samples: the columns of the CLI's trajectory.csv.
struct Columns {
    names: Vec<&'static str>,
    cols: Vec<Vec<f64>>,
}

fn sample_run(run: &Run, n: usize) -> PyResult<Columns> {
    match run {
        Run::Lib(s) => {
            let smp = s.sample(n).map_err(errors::sim)?;
            let mut names = vec!["t", "phi", "sigma", "psi", "X", "Y", "beta", "M_c"];
            let mut cols = vec![
                smp.t, smp.phi, smp.sigma, smp.psi, smp.x, smp.y, smp.beta, smp.m_c,
            ];
            if let Some(r) = smp.rho {
                names.push("rho");
                cols.push(r);
            }
            if let Some(e) = smp.energy_error {
                names.push("energy_error");
                cols.push(e);
            }
            Ok(Columns { names, cols })
        }
        Run::Custom(c) => {
            let n = n.max(2);
            let dim = c.solution.dim();
            let tau = c.params.tau;
            let (t0, tf) = (c.t0, c.solution.t_final());
            let mut cols: Vec<Vec<f64>> = (0..8).map(|_| Vec::with_capacity(n)).collect();
            let (mut x, mut xl, mut dxl) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
            for i in 0..n {
                let t = t0 + (tf - t0) * i as f64 / (n - 1) as f64;
                c.solution
                    .eval(t, &mut x)
                    .map_err(|e| errors::SimulationError::new_err(e.to_string()))?;
                let tl = t - tau;
                if tl >= t0 {
                    c.solution
                        .eval(tl, &mut xl)
                        .and_then(|()| c.solution.eval_derivative(tl, &mut dxl))
                        .map_err(|e| errors::SimulationError::new_err(e.to_string()))?;
                } else {
                    eval_source(&c.source, dim, tl, &mut xl, &mut dxl)?;
                }
                let out = c.model.outputs(t, &x, Some(Lag { x: &xl, dx: &dxl }));
                for (col, v) in cols
                    .iter_mut()
                    .zip([t, x[1], x[0], x[4], x[2], x[3], out.beta, out.m_c])
                {
                    col.push(v);
                }
            }
            Ok(Columns {
                names: vec!["t", "phi", "sigma", "psi", "X", "Y", "beta", "M_c"],
                cols,
            })
        }
    }
}

/// A finished simulation: step times, states, dense output and what the thesis plots.
#[pyclass(module = "wobble", name = "Simulation", frozen)]
pub struct PySimulation {
    run: Arc<Run>,
    history: String,
}

#[pymethods]
impl PySimulation {
    /// The model simulated.
    #[getter]
    fn model(&self) -> &'static str {
        self.run.kind().name()
    }
    /// Names of the state components, the columns of `y`: ["sigma", "phi", "X", "Y",
    /// "psi"] (σ [rad/s], φ [rad], X [m], Y [m], ψ [rad]); the self-balancing board has
    /// "rho_tilde" (ρ/h [1/s]) first.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.run.kind().state_names().to_vec()
    }
    /// The history used on [t0 − τ, t0]: "straight-line", "constant", "callable" or
    /// "simulation".
    #[getter]
    fn history(&self) -> &str {
        &self.history
    }
    /// Accepted step times [s], shape (n,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.run.solution().t())
    }
    /// States at the step times, shape (n, dim), columns in `state_names` order.
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = self.run.solution();
        let n = s.t().len();
        let dim = s.dim();
        let mut data = Vec::with_capacity(n * dim);
        for i in 0..n {
            data.extend_from_slice(s.state(i).unwrap_or(&[]));
        }
        crate::convert::array2(py, n, dim, data)
    }
    /// Start time t0 [s] (0, or the end of the simulation continued).
    #[getter]
    fn t_start(&self) -> f64 {
        self.run.t0()
    }
    /// The time the run ended [s]: t_end, or the fall.
    #[getter]
    fn t_final(&self) -> f64 {
        self.run.solution().t_final()
    }
    /// How the run ended: "completed", "fell" (|φ| = π/2) or "singular" (the PD skater's
    /// implicit equation (3.3.6) became singular).
    #[getter]
    fn ending(&self) -> &'static str {
        match self.run.ending() {
            Ending::Completed => "completed",
            Ending::Fell { .. } => "fell",
            Ending::Singular { .. } => "singular",
            Ending::Event { .. } => "event",
        }
    }
    /// The time of the fall [s], or None.
    #[getter]
    fn fall_time(&self) -> Option<f64> {
        match self.run.ending() {
            Ending::Fell { t } => Some(t),
            _ => None,
        }
    }
    /// What the run did, in the thesis's words (e.g. "decays", "growing oscillation, falls
    /// at t = 3.21 s"), read off 4001 uniform samples of φ and σ.
    #[getter]
    fn outcome(&self) -> PyResult<String> {
        Ok(match &*self.run {
            Run::Lib(s) => s.outcome().label(),
            Run::Custom(_) => match sample_run(&self.run, 4001) {
                Ok(c) => Outcome::classify(&c.cols[1], &c.cols[2], self.run.ending()).label(),
                Err(_) => Outcome::Undecided.label(),
            },
        })
    }
    /// Warnings of the run (e.g. an unstable neutral difference operator).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        match &*self.run {
            Run::Lib(s) => s.warnings.clone(),
            Run::Custom(c) => c.warnings.clone(),
        }
    }
    /// Integrator statistics: accepted and rejected steps, right-hand-side evaluations.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let st = self.run.solution().stats();
        let d = PyDict::new(py);
        d.set_item("accepted_steps", st.accepted)?;
        d.set_item("rejected_steps", st.rejected)?;
        d.set_item("rhs_evaluations", st.rhs_evals)?;
        Ok(d)
    }
    /// at(t, derivative=False): the state (or its time derivative) by dense output of the
    /// integrator's own order, t [s] in [t_start, t_final]; shape (dim,) for a number,
    /// (len(t), dim) for an array.
    #[pyo3(signature = (t, derivative=false))]
    fn at<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        derivative: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let s = self.run.solution();
            let dim = s.dim();
            let eval = |t: f64, out: &mut [f64]| -> PyResult<()> {
                let r = if derivative {
                    s.eval_derivative(t, out)
                } else {
                    s.eval(t, out)
                };
                r.map_err(|e| ParamError::new_err(format!("t = {t}: {e}")))
            };
            let many: Option<Vec<f64>> = if t.hasattr("__len__")? {
                t.extract().ok()
            } else {
                None
            };
            let Some(ts) = many else {
                let tv: f64 = t.extract().map_err(|_| {
                    ParamError::new_err("t: expected a number or a 1-D sequence of numbers [s]")
                })?;
                let mut out = vec![0.0; dim];
                eval(tv, &mut out)?;
                return Ok(PyArray1::from_vec(py, out).into_any());
            };
            let mut data = vec![0.0; ts.len() * dim];
            for (k, &tk) in ts.iter().enumerate() {
                eval(tk, &mut data[k * dim..(k + 1) * dim])?;
            }
            Ok(crate::convert::array2(py, ts.len(), dim, data)?.into_any())
        })
    }
    /// sample(n=2001): n uniform samples on [t_start, t_final] of what the thesis plots, as
    /// a dict of float64 arrays with the columns of the CLI's trajectory.csv: t [s], phi
    /// [rad], sigma [rad/s], psi [rad], X [m], Y [m], beta [rad] (board tilt), M_c [N m]
    /// (control torque), and rho [m/s], energy_error (A.0.1) for the self-balancing models.
    #[pyo3(signature = (n=2001))]
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            if !(2..=10_000_000).contains(&n) {
                return Err(ParamError::new_err(format!(
                    "n = {n}: must be between 2 and 10000000"
                )));
            }
            let c = sample_run(&self.run, n)?;
            let d = PyDict::new(py);
            for (name, col) in c.names.into_iter().zip(c.cols) {
                d.set_item(name, PyArray1::from_vec(py, col))?;
            }
            Ok(d)
        })
    }
    fn __repr__(&self) -> String {
        format!(
            "Simulation(model={:?}, t=[{}, {}], steps={}, ending={:?})",
            self.model(),
            self.t_start(),
            self.t_final(),
            self.run.solution().t().len(),
            self.ending()
        )
    }
}

fn parse_method(m: &str) -> PyResult<Method> {
    match m {
        "dop853" => Ok(Method::Dop853),
        "dopri5" => Ok(Method::Dopri5),
        _ => Err(ParamError::new_err(format!(
            "method = {m:?}: allowed are \"dop853\" and \"dopri5\""
        ))),
    }
}

/// simulate(params, model=None, t_end=20.0, rtol=1e-8, atol=1e-10, method="dop853",
/// history="straight-line", stop_at_fall=True) -> Simulation
///
/// See the Python wrapper's documentation (`help(wobble.simulate)`).
#[pyfunction]
#[pyo3(signature = (params, model=None, t_end=20.0, rtol=1e-8, atol=1e-10, method="dop853", history=None, stop_at_fall=true, max_steps=2_000_000))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    model: Option<&str>,
    t_end: f64,
    rtol: f64,
    atol: f64,
    method: &str,
    history: Option<&Bound<'_, PyAny>>,
    stop_at_fall: bool,
    max_steps: usize,
) -> PyResult<PySimulation> {
    guard(|| {
        let kind = params.model_or(model)?;
        let p = params.p;
        if !kind.is_delayed() && p.tau != 0.0 && params.explicit.iter().any(|k| k == "tau") {
            return Err(ParamError::new_err(format!(
                "tau = {}: the model `{}` has no delay; use model=\"delayed-pd\", or leave tau out",
                p.tau, kind
            )));
        }
        if max_steps == 0 {
            return Err(ParamError::new_err("max_steps = 0: need at least 1"));
        }
        let opts = SimOptions {
            t_end,
            rtol,
            atol,
            method: parse_method(method)?,
            stop_at_fall,
            max_stored_steps: max_steps,
        };
        enum H {
            Builtin(HistoryKind, &'static str),
            User(Source, &'static str),
        }
        let h = match history {
            None => H::Builtin(HistoryKind::StraightLine, "straight-line"),
            Some(h) if h.is_none() => H::Builtin(HistoryKind::StraightLine, "straight-line"),
            Some(h) if h.is_instance_of::<PyString>() => match h.extract::<String>()?.as_str() {
                "straight-line" => H::Builtin(HistoryKind::StraightLine, "straight-line"),
                "constant" => H::Builtin(HistoryKind::Constant, "constant"),
                other => {
                    return Err(ParamError::new_err(format!(
                        "history = {other:?}: allowed are \"straight-line\", \"constant\", a \
                         previous Simulation or a callable t -> (x, dx)"
                    )))
                }
            },
            Some(h) => {
                if let Ok(prev) = h.cast::<PySimulation>() {
                    H::User(Source::Previous(prev.get().run.clone()), "simulation")
                } else if h.is_callable() {
                    H::User(Source::Callable(h.clone().unbind()), "callable")
                } else {
                    return Err(ParamError::new_err(format!(
                        "history: expected \"straight-line\", \"constant\", a Simulation or a \
                         callable, found {}",
                        h.get_type().name()?
                    )));
                }
            }
        };
        match h {
            H::Builtin(hk, name) => {
                let run = run_watched(py, None, 1, move |_ctl| lib_simulate(kind, &p, &opts, hk))?
                    .map_err(errors::sim)?;
                Ok(PySimulation {
                    run: Arc::new(Run::Lib(run)),
                    history: name.to_string(),
                })
            }
            H::User(source, name) => {
                if !(kind.is_delayed() && p.tau > 0.0) {
                    return Err(ParamError::new_err(format!(
                        "history = {name}: a user history applies to the delayed skater with \
                         tau > 0 (model \"delayed-pd\"); this is model `{kind}` with tau = {}",
                        p.tau
                    )));
                }
                let (t0, x0) = match &source {
                    Source::Callable(_) => (
                        0.0,
                        kind.build(&p)
                            .map_err(|e| errors::sim(e.into()))?
                            .initial_state(&p),
                    ),
                    Source::Previous(prev) => {
                        let s = prev.solution();
                        if prev.kind() != kind {
                            return Err(ParamError::new_err(format!(
                                "history: the previous simulation is of model `{}`, not `{kind}`",
                                prev.kind()
                            )));
                        }
                        let covered = s.t_final() - prev.t0();
                        if covered < p.tau {
                            return Err(ParamError::new_err(format!(
                                "history: the previous simulation covers {covered} s, less \
                                 than the delay tau = {} s",
                                p.tau
                            )));
                        }
                        (s.t_final(), s.x_final().to_vec())
                    }
                };
                check_options(&opts, t0)?;
                // on this thread with the GIL released: the history callable re-takes it
                // cheaply (this thread keeps its Python thread state), and the stop event
                // polls signals
                let ctl = Control::default();
                let run =
                    py.detach(move || run_with_history(kind, p, opts, t0, x0, source, &ctl))?;
                Ok(PySimulation {
                    run: Arc::new(Run::Custom(run)),
                    history: name.to_string(),
                })
            }
        }
    })
}
