//! `wobble.simulate` and `wobble.Simulation`.
//!
//! A built-in history ("straight-line", "constant") runs `wobble::simulate::simulate`, the
//! CLI's code path. A Python callable or a previous simulation as the history of the
//! delayed skater runs the library's [`SimProblem`] with [`History::function`] (the callable
//! is called with the GIL taken inside the closure) or [`History::from`] the previous run,
//! started at its final time; a terminal event stops the run when the call is cancelled or
//! the callable failed, and the callable's exception is raised (a test checks that a
//! callable returning the straight-line history reproduces the built-in run exactly).

use crate::declared::options_from;
use crate::errors::{self, guard, ParamError};
use crate::interrupt::{run_watched, Control, POLL};
use crate::params::PyParams;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::Instant;
use wobble::options::{apply, declaration, Face, Value};
use wobble::simulate::{
    simulate as lib_simulate, Direction, Ending, History, HistoryKind, Outcome, SimEvent,
    SimOptions, SimProblem, Simulation, TrajectoryOptions,
};

/// Where the history of a run with a user history comes from.
enum Source {
    /// A Python callable t ↦ (x, x′).
    Callable(Py<PyAny>),
    /// A previous simulation (continuation).
    Previous(Box<Simulation>),
    /// A built-in history, for a run with a user law.
    Builtin(HistoryKind),
}

/// The first error raised by a Python history, kept until the run returns.
type Failure = Arc<Mutex<Option<PyErr>>>;

fn keep_first(slot: &Failure, e: PyErr) {
    slot.lock()
        .unwrap_or_else(|p| p.into_inner())
        .get_or_insert(e);
}

fn take_failure(slot: &Failure) -> Option<PyErr> {
    slot.lock().unwrap_or_else(|p| p.into_inner()).take()
}

/// Call the Python history `f` at t (taking the GIL) and check what it returns.
fn call_history(f: &Py<PyAny>, dim: usize, t: f64, x: &mut [f64], dx: &mut [f64]) -> PyResult<()> {
    Python::attach(|py| {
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
    })
}

/// The library's history for a Python callable: the first error it raises goes to
/// `failure` and cancels the call ([`stop_event`] then ends the run).
fn callable_history(f: Py<PyAny>, dim: usize, failure: Failure, ctl: Control) -> History {
    History::function(move |t, x, dx| {
        if ctl.cancelled() {
            x.fill(0.0);
            dx.fill(0.0);
            return;
        }
        if let Err(e) = call_history(&f, dim, t, x, dx) {
            keep_first(&failure, e);
            ctl.cancel.store(true, Ordering::Relaxed);
            x.fill(0.0);
            dx.fill(0.0);
        }
    })
}

/// The terminal event checked after every step: run Python's signal handlers every POLL
/// (the solving thread has released the GIL), and stop when cancelled.
fn stop_event(failure: Failure, ctl: Control) -> SimEvent {
    let last_poll = Mutex::new(Instant::now());
    SimEvent::new(move |_t, _x| {
        if !ctl.cancelled() {
            let mut last = last_poll.lock().unwrap_or_else(|p| p.into_inner());
            if last.elapsed() >= POLL {
                *last = Instant::now();
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    keep_first(&failure, e);
                    ctl.cancel.store(true, Ordering::Relaxed);
                }
            }
        }
        if ctl.cancelled() {
            -1.0
        } else {
            1.0
        }
    })
    .direction(Direction::Falling)
    .terminal()
}

/// A finished simulation, with the error slot of its Python history (if any).
struct Run {
    sim: Simulation,
    failure: Option<Failure>,
}

impl Run {
    /// The error a Python history raised since the last look, if any.
    fn history_error(&self) -> Option<PyErr> {
        self.failure.as_ref().and_then(take_failure)
    }
}

/// Uniform samples: the columns of the CLI's trajectory.csv.
struct Columns {
    names: Vec<&'static str>,
    cols: Vec<Vec<f64>>,
}

fn sample_run(run: &Run, n: usize) -> PyResult<Columns> {
    let smp = run.sim.sample(n).map_err(errors::sim);
    if let Some(e) = run.history_error() {
        return Err(e);
    }
    let smp = smp?;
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
        self.run.sim.kind.name()
    }
    /// Names of the state components, the columns of `y`: ["sigma", "phi", "X", "Y",
    /// "psi"] (σ [rad/s], φ [rad], X [m], Y [m], ψ [rad]); the self-balancing board has
    /// "rho_tilde" (ρ/h [1/s]) first.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.run.sim.state_names().to_vec()
    }
    /// The history used on [t0 − τ, t0]: "straight-line", "constant", "callable" or
    /// "simulation".
    #[getter]
    fn history(&self) -> &str {
        &self.history
    }
    /// The solution concept of a neutral run (the delayed skater with tau > 0): "hale" or
    /// "pointwise" (the `solution` argument); None for the models without delay.
    #[getter]
    fn solution(&self) -> Option<&'static str> {
        self.run.sim.solution_concept().map(|c| c.name())
    }
    /// Accepted step times [s], shape (n,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.run.sim.solution.t())
    }
    /// States at the step times, shape (n, dim), columns in `state_names` order.
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let s = &self.run.sim.solution;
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
        self.run.sim.t_start()
    }
    /// The time the run ended [s]: t_end, or the fall.
    #[getter]
    fn t_final(&self) -> f64 {
        self.run.sim.solution.t_final()
    }
    /// How the run ended: "completed", "fell" (|φ| = π/2), "singular" (the PD skater's
    /// implicit equation (3.3.6) became singular), "event" (a terminal event) or "settled"
    /// (`until_settled`: |φ|, |σ| stayed within the threshold over the window).
    #[getter]
    fn ending(&self) -> &'static str {
        self.run.sim.ending.name()
    }
    /// The time of the fall [s], or None.
    #[getter]
    fn fall_time(&self) -> Option<f64> {
        match self.run.sim.ending {
            Ending::Fell { t } => Some(t),
            _ => None,
        }
    }
    /// What the run did, in the thesis's words (e.g. "decays", "growing oscillation, falls
    /// at t = 3.21 s"), read off 4001 uniform samples of φ and σ.
    #[getter]
    fn outcome(&self) -> PyResult<String> {
        let o = self.run.sim.outcome();
        Ok(match self.run.history_error() {
            None => o.label(),
            Some(_) => Outcome::Undecided.label(),
        })
    }
    /// Warnings of the run (e.g. an unstable neutral difference operator).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.run.sim.warnings.clone()
    }
    /// Integrator statistics: accepted and rejected steps, right-hand-side evaluations.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let st = self.run.sim.solution.stats();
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
            let s = &self.run.sim.solution;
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
    /// sample(n=None): n uniform samples on [t_start, t_final] of what the thesis plots
    /// (`None`: the declared `samples` of `wobble.options("simulate.trajectory")`, 2001), as
    /// a dict of float64 arrays with the columns of the CLI's trajectory.csv: t [s], phi
    /// [rad], sigma [rad/s], psi [rad], X [m], Y [m], beta [rad] (board tilt), M_c [N m]
    /// (control torque), and rho [m/s], energy_error (A.0.1) for the self-balancing models.
    #[pyo3(signature = (n=None))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        n: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let n = samples_of(n)?;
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
            self.run.sim.solution.t().len(),
            self.ending()
        )
    }
}

/// simulate(params, model=None, history=None, options=None, controller=None) -> Simulation
///
/// `options` are the run's keywords, declared once in the library
/// (`wobble::simulate::SimOptions`). `controller`: a `wobble.Controller` in place of the
/// parameters' PD law (`SimProblem::controller`); a callable law's first exception is
/// raised. See the Python wrapper's documentation (`help(wobble.simulate)`).
#[pyfunction]
#[pyo3(signature = (params, model=None, history=None, options=None, controller=None))]
pub fn simulate(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    model: Option<&str>,
    history: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
    controller: Option<PyRef<'_, crate::controller::PyController>>,
) -> PyResult<PySimulation> {
    guard(|| {
        let kind = params.model_or(model)?;
        let p = params.p;
        let failure: Failure = Arc::new(Mutex::new(None));
        let law = match &controller {
            Some(c) => {
                wobble::capability::require_variant(
                    wobble::capability::Analysis::Simulate,
                    wobble::capability::Variant::of(kind, &p).with(if c.is_callable() {
                        wobble::capability::ControllerForm::Callable
                    } else {
                        wobble::capability::ControllerForm::Terms
                    }),
                )
                .map_err(errors::param)?;
                wobble::controller::user_law_params(&p).map_err(errors::param)?;
                Some(c.law(p.s_t, &failure)?)
            }
            None => None,
        };
        if law.is_none() {
            wobble::resolve::reject_delay_without_model(kind, &p, &params.explicit)
                .map_err(errors::param)?;
        }
        let opts: SimOptions = options_from(options, Face::Python)?;
        // the history of a run with a user law covers its longest lag
        let longest = law
            .as_ref()
            .map_or(p.tau, |l| l.lags().last().copied().unwrap_or(0.0));
        enum H {
            Builtin(HistoryKind, &'static str),
            User(Source, &'static str),
        }
        let builtin = |k: HistoryKind| H::Builtin(k, k.name());
        let h = match history {
            None => builtin(TrajectoryOptions::default().history),
            Some(h) if h.is_none() => builtin(TrajectoryOptions::default().history),
            Some(h) if h.is_instance_of::<PyString>() => {
                let text = h.extract::<String>()?;
                let d = declaration::<TrajectoryOptions>("history").expect("declared");
                match d.parse(&text) {
                    Ok(v) => {
                        let mut t = TrajectoryOptions::default();
                        apply(&mut t, "history", &v)
                            .map_err(|e| ParamError::new_err(e.to_string()))?;
                        builtin(t.history)
                    }
                    Err(e) => {
                        return Err(ParamError::new_err(format!(
                            "{e}, a previous Simulation or a callable t -> (x, dx)"
                        )))
                    }
                }
            }
            Some(h) => {
                if let Ok(prev) = h.cast::<PySimulation>() {
                    H::User(
                        Source::Previous(Box::new(prev.get().run.sim.clone())),
                        "simulation",
                    )
                } else if h.is_callable() {
                    H::User(Source::Callable(h.clone().unbind()), "callable")
                } else {
                    return Err(ParamError::new_err(format!(
                        "history: expected {}, a Simulation or a callable, found {}",
                        declaration::<TrajectoryOptions>("history")
                            .expect("declared")
                            .allowed(),
                        h.get_type().name()?
                    )));
                }
            }
        };
        let h = match (h, &law) {
            // with a user law every run goes through SimProblem (the law is its option)
            (H::Builtin(hk, name), Some(_)) => H::User(Source::Builtin(hk), name),
            (h, _) => h,
        };
        match h {
            H::Builtin(hk, name) => {
                let sim = run_watched(py, None, 1, move |_ctl| lib_simulate(kind, &p, &opts, hk))?
                    .map_err(errors::sim)?;
                Ok(PySimulation {
                    run: Arc::new(Run { sim, failure: None }),
                    history: name.to_string(),
                })
            }
            H::User(source, name) => {
                if law.is_none() && !(kind.is_delayed() && p.tau > 0.0) {
                    return Err(ParamError::new_err(format!(
                        "history = {name}: a user history applies to the delayed skater with \
                         tau > 0 (model \"delayed-pd\"); this is model `{kind}` with tau = {}",
                        p.tau
                    )));
                }
                let ctl = Control::default();
                let mut problem = SimProblem::new(kind, &p).options(opts);
                if let Some(l) = law {
                    problem = problem.controller(l);
                }
                let problem = match source {
                    Source::Builtin(hk) => problem.history(History::from(hk)),
                    Source::Callable(f) => problem.history(callable_history(
                        f,
                        kind.state_names_at(&p).len(),
                        failure.clone(),
                        ctl.clone(),
                    )),
                    Source::Previous(prev) => {
                        if prev.kind != kind {
                            return Err(ParamError::new_err(format!(
                                "history: the previous simulation is of model `{}`, not `{kind}`",
                                prev.kind
                            )));
                        }
                        let covered = prev.t_final() - prev.t_start();
                        if covered < longest {
                            return Err(ParamError::new_err(format!(
                                "history: the previous simulation covers {covered} s, less \
                                 than the delay {longest} s"
                            )));
                        }
                        // in absolute time: the new run starts where the previous one ended
                        let t0 = prev.t_final();
                        problem.start_time(t0).history(History::from(*prev))
                    }
                };
                let problem = problem.event(stop_event(failure.clone(), ctl));
                // on this thread with the GIL released: the history callable re-takes it
                // cheaply (this thread keeps its Python thread state), and the stop event
                // polls signals
                let result = py.detach(move || problem.solve());
                if let Some(e) = take_failure(&failure) {
                    return Err(e);
                }
                let sim = result.map_err(errors::sim)?;
                if let Ending::Event { .. } = sim.ending {
                    return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(()));
                }
                Ok(PySimulation {
                    run: Arc::new(Run {
                        sim,
                        failure: Some(failure),
                    }),
                    history: name.to_string(),
                })
            }
        }
    })
}

/// The number of samples `n` of `Simulation.sample(n)` (`None`: the declared default),
/// a whole number ([`crate::args::whole`]) in the range the declaration of `samples`
/// ([`TrajectoryOptions`]) allows.
fn samples_of(n: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    let d = declaration::<TrajectoryOptions>("samples").expect("declared");
    let n: Option<u64> = match n {
        Some(n) => crate::args::whole_or_none(n, "n")?,
        None => None,
    };
    let Some(n) = n else {
        return Ok(TrajectoryOptions::default().samples);
    };
    d.check(&Value::Count(n)).map_err(|_| {
        // the declaration names its key, `samples`; this argument is `n`
        let allowed = d.allowed().replace(d.key, "n");
        ParamError::new_err(format!("sample: n = {n}: {allowed}"))
    })?;
    Ok(n as usize)
}
