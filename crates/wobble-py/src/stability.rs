//! `wobble.stability`: the linear verdict on straight-line motion, as `wobble stability`.

use crate::convert::to_py;
use crate::errors::{self, guard};
use crate::params::PyParams;
use numpy::{Complex64, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wobble::cases::Case;
use wobble::linear::{self, Stability};

/// The linear stability of straight-line motion (the result of `wobble.stability`).
#[pyclass(module = "wobble", name = "Stability", frozen)]
pub struct PyStability {
    s: Stability,
    case: Option<Case>,
    /// Why the case's stated verdict is not compared (another model, changed parameters).
    not_compared: Option<String>,
}

#[pymethods]
impl PyStability {
    /// The model analysed.
    #[getter]
    fn model(&self) -> &'static str {
        self.s.model.name()
    }
    /// The verdict, as the CLI prints it: "asymptotically-stable", "marginally-stable",
    /// "statically-unstable", "dynamically-unstable" or "essentially-unstable".
    #[getter]
    fn verdict(&self) -> &'static str {
        self.s.verdict.name()
    }
    /// The rightmost characteristic roots λ [1/s] (complex128), by decreasing real part.
    #[getter]
    fn rightmost_roots<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        PyArray1::from_slice(py, &self.s.rightmost_roots)
    }
    /// Number of roots with Re λ > 0 (with multiplicity); None when undefined (a root on
    /// the imaginary axis of the delayed skater, or infinitely many).
    #[getter]
    fn unstable_root_count(&self) -> Option<usize> {
        self.s.unstable_root_count
    }
    /// The Hurwitz determinants H₁ … Hₙ of the characteristic polynomial (None for the
    /// delayed skater's quasi-polynomial).
    #[getter]
    fn hurwitz_determinants<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.s.hurwitz.as_ref().map(|h| PyArray1::from_slice(py, h))
    }
    /// Every critical value by key (e.g. "V_c" [m/s], "tau_c" [s]); None where it does not
    /// exist (why: `to_dict()["critical_absent"]`).
    #[getter]
    fn critical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in &self.s.critical {
            d.set_item(c.key, c.value.as_ref().ok().copied())?;
        }
        Ok(d)
    }
    /// The delayed skater's delay margin along each reflex delay [s] by the delay that grows
    /// ("tau_P" with tau_D held, "tau_D" with tau_P held); None where absent (why, and the
    /// crossing that ends each margin: `to_dict()["delay_margins"]`). Empty for the models
    /// without delay.
    #[getter]
    fn delay_margins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for m in &self.s.delay_margins {
            d.set_item(m.delay, m.margin.as_ref().ok().copied())?;
        }
        Ok(d)
    }
    /// The document of `wobble stability --json` (equal numbers, equal keys).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(
            py,
            &wobble::report_json::stability_json_compared(
                &self.s,
                self.case.as_ref(),
                self.not_compared.as_deref(),
            ),
        )
    }
    fn __repr__(&self) -> String {
        format!(
            "Stability(model={:?}, verdict={:?}, unstable_root_count={})",
            self.s.model.name(),
            self.s.verdict.name(),
            self.s
                .unstable_root_count
                .map_or("None".to_string(), |n| n.to_string())
        )
    }
}

/// stability(params, model=None, controller=None) -> Stability
///
/// The linear stability of straight-line motion of `model` (default: `params.model`) at
/// `params`: the verdict, the rightmost characteristic roots [1/s], the number of unstable
/// roots, the Hurwitz determinants and every critical value — the numbers of
/// `wobble stability --json`. With `controller` (a `wobble.Controller`: terms, or a
/// callable through its linearisation about straight running) the delayed skater with that
/// law (`wobble::linear::law::stability_with`).
///
/// Raises ParamError for invalid input, AnalysisError when the root finder fails.
#[pyfunction]
#[pyo3(signature = (params, model=None, controller=None))]
pub fn stability(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    model: Option<&str>,
    controller: Option<PyRef<'_, crate::controller::PyController>>,
) -> PyResult<PyStability> {
    guard(|| {
        let kind = params.model_or(model)?;
        let p = params.p;
        if let Some(c) = controller {
            // the law's form asked of the capability table
            wobble::capability::require_variant(
                wobble::capability::Analysis::Stability,
                wobble::capability::Variant::of(kind, &p).with(if c.is_callable() {
                    wobble::capability::ControllerForm::Callable
                } else {
                    wobble::capability::ControllerForm::Terms
                }),
            )
            .map_err(errors::param)?;
            let law = c.law(p.s_t, &Default::default())?;
            if law.quasi_polynomial().is_none() {
                // a callable whose linearisation about straight running failed: why
                let why = wobble::controller::TermsLaw::linearisation(&*law)
                    .err()
                    .map_or_else(|| "no transfer function".to_string(), |e| e.to_string());
                return Err(errors::ParamError::new_err(format!(
                    "{why}; stability takes a callable through its linearisation about \
                     straight running"
                )));
            }
            // a terms law as every face reports it (the PD law's report when it is one)
            let s = match c.terms_nm() {
                Some(t) => py.detach(|| linear::law::stability_of_terms(&p, t)),
                None => py.detach(|| linear::law::stability_with(&p, &*law)),
            }
            .map_err(errors::stability)?;
            return Ok(PyStability {
                s,
                case: params.case.clone(),
                not_compared: Some("a user control law, not the case's".into()),
            });
        }
        let s = py
            .detach(|| linear::stability(kind, &p))
            .map_err(errors::stability)?;
        let not_compared = params
            .case
            .as_ref()
            .and_then(|c| c.mismatch(kind, &p, false));
        Ok(PyStability {
            s,
            case: params.case.clone(),
            not_compared,
        })
    })
}
