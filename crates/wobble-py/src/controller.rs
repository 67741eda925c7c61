//! `wobble.Controller`: a user control law for `stability` and `simulate` (issue 27) — a
//! terms law m_c = Σ G_k s_k(t − τ_k) (the library's [`TermsLaw`], its signals
//! [`Signal`]), or a Python callable F(t, phi, sigma) → M_c [N m] of the lagged states
//! it asked for (simulate only: a callable has no transfer function).
//!
//! The callable is called with the GIL taken inside the solver's right-hand side (three
//! calls per evaluation: the torque and a central difference along the lagged motion for
//! its rate, [`wobble::controller::Controller::torque_and_rate`]'s default); the first
//! exception it raises, or a value that is not a finite number, is kept and raised once
//! the run has stopped.

use crate::errors::ParamError;
use numpy::Complex64;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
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
/// ("delayed-pd"), undamped, in ``stability`` and ``simulate``.
///
/// ``terms``: a list of ``(gain, signal, delay)``: M_c = Σ gain · signal(t − delay), signal
/// "phi" (gain in N m/rad, as P) or "sigma" (φ̇, gain in N m s/rad, as D), delay ≥ 0 [s].
/// ``[(P, "phi", tau), (D, "sigma", tau)]`` is the built-in law.
///
/// ``law`` with ``lags``: a callable ``law(t, phi, sigma) -> M_c`` [N m], ``phi`` and
/// ``sigma`` tuples of φ(t − lag), σ(t − lag) [rad, rad/s] at each lag of ``lags`` (ascending,
/// each > 0 [s]); simulate only.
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
    /// Whether the law is a Python callable.
    pub(crate) fn is_callable(&self) -> bool {
        matches!(self.law, Law::Callable { .. })
    }

    /// The library law at a spring stiffness s_t (gains and torques divided by it), with
    /// the slot a callable's first error goes to.
    pub(crate) fn law(&self, s_t: f64, failure: &Failure) -> PyResult<SharedController> {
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
                Ok(Arc::new(PyLaw {
                    f: f.clone(),
                    lags: lags.clone(),
                    s_t,
                    failure: failure.clone(),
                }))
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

    /// A callable has no transfer function: NaN (the faces refuse it for stability).
    fn transfer(&self, _lambda: Complex64) -> (Complex64, Complex64) {
        let nan = Complex64::new(f64::NAN, f64::NAN);
        (nan, nan)
    }

    fn lags(&self) -> Vec<f64> {
        self.lags.clone()
    }

    fn torque(&self, t: f64, at: &[Sensed]) -> Result<f64, LawError> {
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
