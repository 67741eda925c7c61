//! `wobble.Controller`: a user control law for `stability`, `simulate`, `basin` and
//! `ensemble` (issue 27) — a terms law m_c = Σ G_k s_k(t − τ_k) (the library's
//! [`TermsLaw`], its signals [`Signal`]), or a Python callable F(t, phi, sigma) → M_c [N m]
//! of the lagged states it asked for.
//!
//! The callable is called with the GIL taken inside the solver's right-hand side (three
//! calls per evaluation: the torque and a central difference along the lagged motion for
//! its rate, [`wobble::controller::Controller::torque_and_rate`]'s default); the first
//! exception it raises, or a value that is not a finite number, is kept and raised once
//! the run has stopped, and every later call then returns at once without Python (as
//! after a cancel: a survey's remaining runs end at their first step).
//!
//! Its transfer function is its linearisation about straight running at t = 0
//! ([`TermsLaw::linearisation`], central differences of step 2⁻²⁰, computed once when the
//! law is made, 4 calls per lag): what stability reports and what basin maps and
//! ensembles take for the linear verdict. A law whose torque at straight running is not 0
//! has none; stability and basin then refuse it with the reason.

use crate::errors::ParamError;
use numpy::Complex64;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use wobble::controller::{
    Controller, LawError, Sensed, SharedController, Signal, Term, TermsLaw, MAX_LAGS, MAX_TERMS,
};

/// The first error raised by a Python law, kept until the run returns.
pub(crate) type Failure = Arc<Mutex<Option<PyErr>>>;

/// What a `wobble.Controller` holds.
#[derive(Clone)]
enum Law {
    /// Terms with gains G in N m per unit of the signal (as P, D).
    Terms(Vec<Term>),
    /// A callable and its lags [s], ascending.
    Callable { f: Arc<Py<PyAny>>, lags: Vec<f64> },
}

/// Controller(terms=None, law=None, lags=None)
///
/// A user control law in place of the parameters' PD law (P, D, tau): the delayed skater
/// ("delayed-pd"), undamped, in ``stability``, ``simulate``, ``basin`` and ``ensemble``.
///
/// ``terms``: a list of ``(gain, signal, delay)``: M_c = Σ gain · signal(t − delay), signal
/// "phi" (gain in N m/rad, as P) or "sigma" (φ̇, gain in N m s/rad, as D), delay ≥ 0 [s].
/// ``[(P, "phi", tau), (D, "sigma", tau)]`` is the built-in law.
///
/// ``law`` with ``lags``: a callable ``law(t, phi, sigma) -> M_c`` [N m], ``phi`` and
/// ``sigma`` tuples of φ(t − lag), σ(t − lag) [rad, rad/s] at each lag of ``lags`` (ascending,
/// each > 0 [s]); its transfer function is its linearisation about straight running.
#[pyclass(module = "wobble", name = "Controller", frozen)]
#[derive(Clone)]
pub struct PyController {
    law: Law,
}

fn bad(msg: String) -> PyErr {
    ParamError::new_err(msg)
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (terms=None, law=None, lags=None))]
    fn new(
        terms: Option<&Bound<'_, PyAny>>,
        law: Option<&Bound<'_, PyAny>>,
        lags: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        match (terms, law) {
            (Some(t), None) => {
                if lags.is_some() {
                    return Err(bad("lags: given with terms; lags go with a callable law \
                                    (a term carries its own delay)"
                        .into()));
                }
                let items: Vec<Bound<'_, PyAny>> = t
                    .try_iter()
                    .map_err(|_| bad("terms: expected a list of (gain, signal, delay)".into()))?
                    .collect::<PyResult<_>>()?;
                if items.len() > MAX_TERMS {
                    return Err(bad(format!(
                        "terms: {} terms, at most {MAX_TERMS}",
                        items.len()
                    )));
                }
                let mut out = Vec::with_capacity(items.len());
                for (k, item) in items.iter().enumerate() {
                    let (gain, signal, delay): (f64, String, f64) =
                        item.extract().map_err(|_| {
                            bad(format!(
                                "controller term {k} = {}: expected (gain, signal, delay), \
                                 e.g. (50.0, \"phi\", 0.1)",
                                item.repr().map(|s| s.to_string()).unwrap_or_default()
                            ))
                        })?;
                    let signal: Signal = signal.parse().map_err(|e: wobble::ParamError| {
                        bad(e.to_string().replacen(
                            "controller signal",
                            &format!("controller term {k} signal"),
                            1,
                        ))
                    })?;
                    out.push(Term {
                        gain,
                        signal,
                        delay,
                    });
                }
                // the library's checks, on the gains as given (G/s_t is checked again)
                TermsLaw::new(out.clone()).map_err(|e| bad(e.to_string()))?;
                Ok(PyController {
                    law: Law::Terms(out),
                })
            }
            (None, Some(f)) => {
                if !f.is_callable() {
                    return Err(bad(format!(
                        "law: expected a callable law(t, phi, sigma) -> M_c, found {}",
                        f.get_type().name()?
                    )));
                }
                let lags = lags.ok_or_else(|| {
                    bad("lags: a callable law needs its lags, e.g. lags=[0.1, 0.3] [s]".into())
                })?;
                if lags.is_empty() || lags.len() > MAX_LAGS {
                    return Err(bad(format!(
                        "lags: {} lags given, allowed 1 to {MAX_LAGS}",
                        lags.len()
                    )));
                }
                for (k, &l) in lags.iter().enumerate() {
                    if !(l.is_finite() && l > 0.0 && l <= wobble::controller::MAX_TERM_DELAY) {
                        return Err(bad(format!(
                            "lags[{k}] = {l}: each lag finite, > 0 and at most {} s",
                            wobble::controller::MAX_TERM_DELAY
                        )));
                    }
                    if k > 0 && l <= lags[k - 1] {
                        return Err(bad(format!("lags[{k}] = {l}: lags ascending and distinct")));
                    }
                }
                Ok(PyController {
                    law: Law::Callable {
                        f: Arc::new(f.clone().unbind()),
                        lags,
                    },
                })
            }
            (Some(_), Some(_)) => Err(bad(
                "controller: give terms or law (with lags), not both".into()
            )),
            (None, None) => Err(bad(
                "controller: give terms=[(gain, signal, delay), ...] or law=callable with \
                 lags=[...]"
                    .into(),
            )),
        }
    }

    /// The terms as given, [(gain, signal, delay)]; None for a callable law.
    #[getter]
    fn terms(&self) -> Option<Vec<(f64, &'static str, f64)>> {
        match &self.law {
            Law::Terms(t) => Some(
                t.iter()
                    .map(|t| (t.gain, t.signal.name(), t.delay))
                    .collect(),
            ),
            Law::Callable { .. } => None,
        }
    }

    /// The lags the law reads [s], ascending.
    #[getter]
    fn lags(&self) -> Vec<f64> {
        match &self.law {
            Law::Terms(t) => {
                let mut l: Vec<f64> = t.iter().map(|t| t.delay).collect();
                l.sort_by(f64::total_cmp);
                l.dedup();
                l
            }
            Law::Callable { lags, .. } => lags.clone(),
        }
    }

    fn __repr__(&self) -> String {
        match &self.law {
            Law::Terms(t) => format!(
                "Controller(terms=[{}])",
                t.iter()
                    .map(|t| format!("({}, {:?}, {})", t.gain, t.signal.name(), t.delay))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Law::Callable { lags, .. } => format!("Controller(law=<callable>, lags={lags:?})"),
        }
    }
}

impl PyController {
    /// The terms as given (gains in N m per unit of the signal); `None` for a callable.
    pub(crate) fn terms_nm(&self) -> Option<&[Term]> {
        match &self.law {
            Law::Terms(t) => Some(t),
            Law::Callable { .. } => None,
        }
    }

    /// Whether the law is a Python callable.
    pub(crate) fn is_callable(&self) -> bool {
        matches!(self.law, Law::Callable { .. })
    }

    /// The library law at a spring stiffness s_t (gains and torques divided by it), with
    /// the slot a callable's first error goes to.
    pub(crate) fn law(&self, s_t: f64, failure: &Failure) -> PyResult<SharedController> {
        self.law_stopped_by(s_t, failure, None)
    }

    /// [`PyController::law`] whose callable, once `cancel` is set, returns at once without
    /// calling Python (a cancelled survey's remaining runs then end at their first step).
    pub(crate) fn law_stopped_by(
        &self,
        s_t: f64,
        failure: &Failure,
        cancel: Option<Arc<AtomicBool>>,
    ) -> PyResult<SharedController> {
        match &self.law {
            Law::Terms(t) => Ok(Arc::new(
                TermsLaw::from_torque_gains(t, s_t).map_err(|e| bad(e.to_string()))?,
            )),
            Law::Callable { f, lags } => {
                if !(s_t.is_finite() && s_t > 0.0) {
                    return Err(bad(format!(
                        "s_t = {s_t}: the control law m_c = M_c/s_t needs s_t > 0"
                    )));
                }
                let mut law = PyLaw {
                    f: f.clone(),
                    lags: lags.clone(),
                    s_t,
                    failure: Arc::new(Mutex::new(None)),
                    cancel,
                    linear: None,
                };
                // its linearisation, with errors of its own (a law without one still
                // simulates; what needs one says why it has none)
                law.linear = TermsLaw::linearisation(&law).ok();
                law.failure = failure.clone();
                Ok(Arc::new(law))
            }
        }
    }
}

/// A Python callable as a library law: M_c = f(t, phi, sigma) [N m], m_c = M_c/s_t.
struct PyLaw {
    f: Arc<Py<PyAny>>,
    lags: Vec<f64>,
    s_t: f64,
    failure: Failure,
    /// Set when the call was cancelled: no more Python calls.
    cancel: Option<Arc<AtomicBool>>,
    /// Its linearisation about straight running (module docs), if it has one.
    linear: Option<TermsLaw>,
}

impl std::fmt::Debug for PyLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PyLaw(lags={:?})", self.lags)
    }
}

impl PyLaw {
    fn keep(&self, e: PyErr) {
        self.failure
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get_or_insert(e);
    }
}

impl Controller for PyLaw {
    fn describe(&self) -> String {
        format!("a Python law of the lags {:?} s", self.lags)
    }

    /// Its linearisation's (module docs); NaN without one.
    fn transfer(&self, lambda: Complex64) -> (Complex64, Complex64) {
        match &self.linear {
            Some(l) => l.transfer(lambda),
            None => {
                let nan = Complex64::new(f64::NAN, f64::NAN);
                (nan, nan)
            }
        }
    }

    /// Its linearisation's (module docs); `None` without one.
    fn quasi_polynomial(&self) -> Option<Vec<(Vec<f64>, f64)>> {
        self.linear.as_ref().and_then(|l| l.quasi_polynomial())
    }

    fn lags(&self) -> Vec<f64> {
        self.lags.clone()
    }

    fn torque(&self, t: f64, at: &[Sensed]) -> Result<f64, LawError> {
        let stopped = self
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed));
        let failed = match self.failure.lock() {
            Ok(f) => f.is_some(),
            Err(_) => true,
        };
        if stopped || failed {
            return Err(LawError {
                t,
                message: "the Python law was stopped (cancelled, or it raised before)".into(),
            });
        }
        let r = Python::attach(|py| -> PyResult<f64> {
            let phi = PyTuple::new(py, at.iter().map(|s| s.phi))?;
            let sigma = PyTuple::new(py, at.iter().map(|s| s.sigma))?;
            let v = self.f.bind(py).call1((t, phi, sigma))?;
            let m: f64 = v.extract().map_err(|_| {
                bad(format!(
                    "controller law({t}, phi, sigma) must return M_c, a finite number [N m]; \
                     got {}",
                    v.repr().map(|s| s.to_string()).unwrap_or_default()
                ))
            })?;
            if !m.is_finite() {
                return Err(bad(format!(
                    "controller law({t}, phi, sigma) = {m}: M_c must be a finite number [N m]"
                )));
            }
            Ok(m / self.s_t)
        });
        r.map_err(|e| {
            let message = Python::attach(|py| e.value(py).to_string());
            self.keep(e);
            LawError { t, message }
        })
    }
}

/// A user law for a survey of many runs (basin, ensemble): the library law, stopped by
/// `ctl`'s cancel flag, and the threads the survey runs on. A callable runs on one thread,
/// the calling worker, which keeps its Python thread state ([`keeping_thread_state`]):
/// every call holds the GIL, so more threads would only queue for it (docs/python.md,
/// "A Python law in a survey", measures it); `threads` > 1 is refused in one line. A terms
/// law is Rust and runs on any number.
pub(crate) fn survey_law(
    c: &PyController,
    s_t: f64,
    threads: Option<usize>,
    failure: &Failure,
    ctl: &crate::interrupt::Control,
) -> PyResult<(SharedController, Option<usize>)> {
    if c.is_callable() {
        if let Some(t) = threads.filter(|&t| t > 1) {
            return Err(bad(format!(
                "threads = {t}: a Python callable law runs on one thread (every call holds \
                 the GIL, so more threads would queue for it); leave threads out or give 1, \
                 or write the law as terms (Rust, any number of threads)"
            )));
        }
        let law = c.law_stopped_by(s_t, failure, Some(ctl.cancel.clone()))?;
        return Ok((law, Some(1)));
    }
    Ok((c.law(s_t, failure)?, threads))
}

/// Run `f` on this thread holding a Python thread state with the GIL released: a Python
/// law called from here re-takes the GIL without making and deleting a thread state on
/// every call.
pub(crate) fn keeping_thread_state<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    Python::attach(|py| py.detach(f))
}
