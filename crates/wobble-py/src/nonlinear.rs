//! `wobble.equilibria` and `wobble.orbits`.

use crate::convert::{ser_to_py, to_py};
use crate::errors::{self, guard};
use crate::params::PyParams;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::json;
use wobble::nonlinear::{constant_speed_equilibria, self_balancing_equilibria};
use wobble::orbits::{continue_orbits, Continuation, ContinuationOptions, ContinuationParameter};
use wobble::report_json::equilibrium_stability_name;
use wobble::ModelKind;

/// equilibria(params, model=None) -> list[dict]
///
/// Every equilibrium σ = 0, φ = φ* in [−π/2, π/2] of the constant-speed board (2.2.9) or
/// the totally self-balancing board (2.1.38), ascending in φ, as in `wobble equilibria
/// --json`'s list: phi [rad], multiplicity, type ("saddle", "stable-focus", …), stability,
/// jacobian, eigenvalues (pairs [re, im], 1/s). The model: `model` if given
/// ("constant-speed" or "self-balancing"), else self-balancing for a self-balancing
/// `params.model`, else constant-speed — the CLI's rule.
#[pyfunction]
#[pyo3(signature = (params, model=None))]
pub fn equilibria<'py>(
    py: Python<'py>,
    params: PyRef<'py, PyParams>,
    model: Option<&str>,
) -> PyResult<Bound<'py, PyList>> {
    guard(|| {
        let kind = match model {
            Some(m) => {
                let k = ModelKind::parse(m).map_err(errors::param)?;
                wobble::capability::require(wobble::capability::Analysis::Equilibria, k, &params.p)
                    .map_err(errors::param)?;
                k
            }
            None if params.model == ModelKind::SelfBalancing => ModelKind::SelfBalancing,
            None => ModelKind::ConstantSpeed,
        };
        let p = params.p;
        let v = py
            .detach(move || match kind {
                ModelKind::SelfBalancing => self_balancing_equilibria(&p).map(|e| {
                    let names = e.iter().map(|q| equilibrium_stability_name(q.stability));
                    (serde_json::to_value(&e), names.collect::<Vec<_>>())
                }),
                _ => constant_speed_equilibria(&p).map(|e| {
                    let names = e.iter().map(|q| equilibrium_stability_name(q.stability));
                    (serde_json::to_value(&e), names.collect::<Vec<_>>())
                }),
            })
            .map_err(errors::param)?;
        let (v, names) = (
            v.0.map_err(|e| errors::InternalError::new_err(e.to_string()))?,
            v.1,
        );
        let list = PyList::empty(py);
        if let serde_json::Value::Array(items) = v {
            for (e, name) in items.iter().zip(names) {
                let d = to_py(py, e)?;
                d.set_item("stability", name)?;
                if let Some(phi) = e.get("phi").and_then(|x| x.as_f64()) {
                    d.set_item("phi_deg", phi.to_degrees())?;
                }
                d.set_item("model", kind.name())?;
                list.append(d)?;
            }
        }
        Ok(list)
    })
}

/// Periodic orbits of the delayed skater continued from the Hopf points in a range.
#[pyclass(module = "wobble", name = "Orbits", frozen)]
pub struct PyOrbits {
    c: Continuation,
    param: ContinuationParameter,
}

#[pymethods]
impl PyOrbits {
    /// The parameter continued: "P" [N m/rad], "D" [N m s/rad] or "V" [m/s].
    #[getter]
    fn parameter(&self) -> &'static str {
        self.param.key()
    }
    /// The Hopf points found in the range (dicts as `wobble orbits --json`'s
    /// "hopf_points": value, omega [rad/s], period [s], crossing_speed, d_tilde, …).
    #[getter]
    fn hopf_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        ser_to_py(py, &self.c.scan.points)
    }
    /// Ranges of the parameter where |d̃| ≥ 1 (skipped), as [lo, hi] pairs.
    #[getter]
    fn neutral_unstable_ranges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        ser_to_py(py, &self.c.scan.neutral_unstable)
    }
    /// One dict per branch: "hopf" (its Hopf point), "verdict" (criticality), "value"
    /// (parameter), "amplitude" (max |φ| [rad]), "period" [s] and "stable" (1, 0, or −1
    /// when the multipliers are unknown) as arrays along the branch, "events" (folds,
    /// multiplier crossings) and "stop" (why it ended).
    #[getter]
    fn branches<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for b in &self.c.branches {
            let d = PyDict::new(py);
            d.set_item("hopf", ser_to_py(py, &b.hopf)?)?;
            d.set_item("verdict", ser_to_py(py, &b.verdict)?)?;
            let col = |f: &dyn Fn(&wobble::orbits::BranchPoint) -> f64| {
                PyArray1::from_vec(py, b.points.iter().map(f).collect())
            };
            d.set_item("value", col(&|p| p.value))?;
            d.set_item("amplitude", col(&|p| p.amplitude()))?;
            d.set_item("period", col(&|p| p.period()))?;
            let st: Vec<i8> = b
                .points
                .iter()
                .map(|p| p.stable().map_or(-1, i8::from))
                .collect();
            d.set_item("stable", PyArray1::from_vec(py, st))?;
            let events: Vec<serde_json::Value> = b
                .events
                .iter()
                .map(|e| {
                    json!({"kind": e.kind, "description": e.kind.label(), "value": e.value,
                           "amplitude": e.amplitude, "becomes_stable": e.becomes_stable})
                })
                .collect();
            d.set_item("events", to_py(py, &serde_json::Value::Array(events))?)?;
            d.set_item("stop", ser_to_py(py, &b.stop)?)?;
            d.set_item("stop_message", b.stop.to_string())?;
            out.append(d)?;
        }
        Ok(out)
    }
    fn __repr__(&self) -> String {
        format!(
            "Orbits(parameter={:?}, hopf_points={}, branches={}, orbits={})",
            self.param.key(),
            self.c.scan.points.len(),
            self.c.branches.len(),
            self.c
                .branches
                .iter()
                .map(|b| b.points.len())
                .sum::<usize>()
        )
    }
}

/// orbits(params, vary, start, stop, options=None) -> Orbits. See `help(wobble.orbits)`;
/// `options` are the declared keywords (`wobble::orbits::ContinuationOptions`).
#[pyfunction]
#[pyo3(signature = (params, vary, start, stop, options=None))]
pub fn orbits(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    vary: &str,
    start: f64,
    stop: f64,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyOrbits> {
    guard(|| {
        wobble::capability::require(
            wobble::capability::Analysis::Orbits,
            params.model,
            &params.p,
        )
        .map_err(errors::param)?;
        let param = wobble::orbits::orbit_parameter(vary).map_err(errors::orbit)?;
        let opts: ContinuationOptions =
            crate::declared::options_from(options, wobble::options::Face::Python)?;
        let p = params.p;
        let c = crate::call::long(py, None, 1, errors::orbit, move |_| {
            continue_orbits(&p, param, start, stop, &opts)
        })?;
        Ok(PyOrbits { c, param })
    })
}
