//! `wobble.ensemble` (runs under a random disturbance torque: fall probability, survival,
//! stationary variances) and `wobble.fall_map` (the fall probability over two parameters),
//! as `wobble ensemble` without and with `--x/--y`.

use crate::args::axis;
use crate::call;
use crate::cols::{self, Cols};
use crate::convert::ser_to_py;
use crate::declared::options_from;
use crate::errors::{self, guard};
use crate::params::PyParams;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wobble::noise::{
    ensemble_runs, fall_map as lib_fall_map, Ensemble, EnsembleOptions, FallCell, FallMap,
    FallMapOptions, Proportion, RunSummary,
};
use wobble::options::Face;

/// The arguments of an ensemble besides the parameters and the model: the intensity q and
/// the declared options as given (`wobble::noise::EnsembleOptions`'s declarations), for
/// face `face`.
#[derive(Clone, Copy)]
pub struct EnsembleArgs<'a, 'py> {
    pub noise: f64,
    pub options: Option<&'a Bound<'py, PyDict>>,
    pub face: Face,
}

/// The ensemble's options from the arguments of `wobble.ensemble` (or of `wobble.fall_map`:
/// `analysis`, the one whose refusal of a variant is reported), validated.
pub fn ensemble_options(
    params: &PyParams,
    model: Option<&str>,
    a: EnsembleArgs<'_, '_>,
    analysis: wobble::capability::Analysis,
) -> PyResult<EnsembleOptions> {
    let kind = params.model_or(model)?;
    wobble::capability::require(analysis, kind, &params.p).map_err(errors::param)?;
    let mut spec = options_from::<EnsembleOptions>(a.options, a.face)?;
    spec.model = kind;
    spec.params = params.p;
    spec.disturbance.q = a.noise;
    spec.validate().map_err(errors::noise)?;
    Ok(spec)
}

fn proportion<'py>(py: Python<'py>, p: &Proportion) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("estimate", p.estimate)?;
    d.set_item("ci_low", p.ci_low)?;
    d.set_item("ci_high", p.ci_high)?;
    Ok(d)
}

/// An ensemble of disturbed runs: fall probability within T, survival curve, stationary
/// variances.
#[pyclass(module = "wobble", name = "Ensemble", frozen)]
pub struct PyEnsemble {
    pub e: Ensemble,
}

#[pymethods]
impl PyEnsemble {
    /// Runs N.
    #[getter]
    fn runs(&self) -> usize {
        self.e.runs
    }
    /// Runs that fell (|φ| = π/2) within T.
    #[getter]
    fn falls(&self) -> usize {
        self.e.falls
    }
    /// Runs stopped because the model could not be evaluated (excluded from the proportion).
    #[getter]
    fn failures(&self) -> usize {
        self.e.failures
    }
    /// The step taken [s].
    #[getter]
    fn h(&self) -> f64 {
        self.e.h
    }
    /// Steps taken over all runs.
    #[getter]
    fn steps(&self) -> u64 {
        self.e.steps
    }
    /// falls/(N − failures) with its Wilson 95 % interval: dict estimate, ci_low, ci_high.
    #[getter]
    fn fall_probability<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        proportion(py, &self.e.fall_probability)
    }
    /// Times of the survival curve on [0, T] [s].
    #[getter]
    fn survival_t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.e.survival.t.clone())
    }
    /// S(t): the fraction of runs not fallen by each time of `survival_t`.
    #[getter]
    fn survival<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.e.survival.s.clone())
    }
    /// The fall times, sorted [s].
    #[getter]
    fn fall_times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.e.fall_times.clone())
    }
    /// Stationary variances over t ∈ [T/2, T] of the survivors: dict var_phi [rad²],
    /// var_sigma [rad²/s²], se_var_phi, se_var_sigma (None where undefined), runs.
    #[getter]
    fn stationary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        ser_to_py(py, &self.e.stationary)
    }
    /// Every field as a dict (the library's `Ensemble`; NaN as None).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        ser_to_py(py, &self.e)
    }
    fn __repr__(&self) -> String {
        let p = self.e.fall_probability;
        format!(
            "Ensemble(runs={}, falls={}, fall_probability={:.4} [{:.4}, {:.4}])",
            self.e.runs, self.e.falls, p.estimate, p.ci_low, p.ci_high
        )
    }
}

/// The runs of an ensemble tile as columns (every field of `RunSummary`).
pub fn run_columns<'py>(py: Python<'py>, runs: &[RunSummary]) -> PyResult<Bound<'py, PyDict>> {
    let c = Cols::new(py);
    c.put_opt("fell_at", runs.iter().map(|r| r.fell_at))?;
    c.put_opt("failed_at", runs.iter().map(|r| r.failed_at))?;
    c.put("n_half", runs.iter().map(|r| r.n_half as u64).collect())?;
    for (k, name) in ["mean_phi", "mean_phi2", "mean_sigma", "mean_sigma2"]
        .iter()
        .enumerate()
    {
        c.put(name, runs.iter().map(|r| r.means[k]).collect())?;
    }
    c.put("steps", runs.iter().map(|r| r.steps as u64).collect())?;
    Ok(c.d)
}

/// The inverse of [`run_columns`] for `n` runs.
pub fn runs_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<RunSummary>> {
    let fell = cols::get_opt(d, "fell_at", n)?;
    let failed = cols::get_opt(d, "failed_at", n)?;
    let n_half: Vec<u64> = cols::get(d, "n_half", n)?;
    let m: Vec<Vec<f64>> = ["mean_phi", "mean_phi2", "mean_sigma", "mean_sigma2"]
        .iter()
        .map(|name| cols::get(d, name, n))
        .collect::<PyResult<_>>()?;
    let steps: Vec<u64> = cols::get(d, "steps", n)?;
    Ok((0..n)
        .map(|k| RunSummary {
            fell_at: fell[k],
            failed_at: failed[k],
            n_half: n_half[k] as usize,
            means: [m[0][k], m[1][k], m[2][k], m[3][k]],
            steps: steps[k] as usize,
        })
        .collect())
}

/// ensemble(params, noise, model=None, threads=None, options=None, progress=None) ->
/// Ensemble. See `help(wobble.ensemble)`; `options` are the declared keywords.
#[pyfunction]
#[pyo3(signature = (params, noise, model=None, threads=None, options=None, progress=None,
    controller=None))]
#[allow(clippy::too_many_arguments)]
pub fn ensemble(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    noise: f64,
    model: Option<&str>,
    #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<&Bound<'_, PyAny>>,
    controller: Option<PyRef<'_, crate::controller::PyController>>,
) -> PyResult<PyEnsemble> {
    guard(|| {
        let mut spec = ensemble_options(
            &params,
            model,
            EnsembleArgs {
                noise,
                options,
                face: Face::Python,
            },
            wobble::capability::Analysis::Ensemble,
        )?;
        spec.threads = call::threads(threads)?;
        let ctl = crate::interrupt::Control::default();
        let failure: crate::controller::Failure = Default::default();
        let callable = controller.as_ref().is_some_and(|c| c.is_callable());
        if let Some(c) = &controller {
            let (law, threads) =
                crate::controller::survey_law(c, params.p.s_t, spec.threads, &failure, &ctl)?;
            spec.threads = threads;
            spec.law = Some(law.into());
            spec.validate().map_err(errors::noise)?;
        }
        let n = spec.runs;
        let s = spec.clone();
        // in chunks of runs, for progress and Ctrl-C between chunks; each run depends on
        // (seed, index) only, so the chunks change nothing
        let chunk = n.div_ceil(50).max(16);
        let all = call::long_by(py, progress, n, ctl, errors::noise, move |ctl| {
            let run = || -> Result<Vec<RunSummary>, wobble::noise::NoiseError> {
                let mut all = Vec::with_capacity(n);
                let mut a = 0;
                while a < n {
                    let b = (a + chunk).min(n);
                    all.extend(ensemble_runs(&s, a..b)?);
                    ctl.tick(b);
                    a = b;
                }
                Ok(all)
            };
            match callable {
                // the callable's calls from this one thread, which keeps its thread state
                true => crate::controller::keeping_thread_state(run),
                false => run(),
            }
        });
        // the callable's own exception first (the runs failed after it)
        if let Some(e) = failure.lock().unwrap_or_else(|p| p.into_inner()).take() {
            return Err(e);
        }
        let all = all?;
        Ok(PyEnsemble {
            e: wobble::grid::Tiled::assemble(&spec, all).map_err(errors::noise)?,
        })
    })
}

/// The fall probability over two parameters: one ensemble per grid point, with common
/// random numbers.
#[pyclass(module = "wobble", name = "FallMap", frozen)]
pub struct PyFallMap {
    pub m: FallMap,
}

impl PyFallMap {
    fn grid<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        f: impl Fn(&FallCell) -> T,
    ) -> PyResult<Bound<'py, PyArray2<T>>> {
        let d = self.m.cells.iter().map(f).collect();
        crate::convert::array2(py, self.m.spec.y.points, self.m.spec.x.points, d)
    }
}

#[pymethods]
impl PyFallMap {
    /// The parameter on the horizontal axis.
    #[getter]
    fn x_key(&self) -> &str {
        &self.m.spec.x.key
    }
    /// The parameter on the vertical axis.
    #[getter]
    fn y_key(&self) -> &str {
        &self.m.spec.y.key
    }
    /// Horizontal axis values, shape (len(x),).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.m.spec.x.values())
    }
    /// Vertical axis values, shape (len(y),).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.m.spec.y.values())
    }
    /// Fall probability within T, shape (len(y), len(x)).
    #[getter]
    fn fall_probability<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.fall_probability.estimate)
    }
    /// Lower end of its Wilson 95 % interval.
    #[getter]
    fn ci_low<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.fall_probability.ci_low)
    }
    /// Upper end of its Wilson 95 % interval.
    #[getter]
    fn ci_high<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.fall_probability.ci_high)
    }
    /// Falls per point (uint64).
    #[getter]
    fn falls<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u64>>> {
        self.grid(py, |c| c.falls as u64)
    }
    /// Runs whose model could not be evaluated, per point (uint64).
    #[getter]
    fn failures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u64>>> {
        self.grid(py, |c| c.failures as u64)
    }
    /// Median fall time [s] of the runs that fell (NaN where none fell).
    #[getter]
    fn median_fall_time<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.median_fall_time.unwrap_or(f64::NAN))
    }
    /// Stationary var φ of the survivors [rad²] (NaN where none survived).
    #[getter]
    fn var_phi<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.var_phi.unwrap_or(f64::NAN))
    }
    /// Spectral abscissa of the linearisation [1/s] (> 0: linearly unstable).
    #[getter]
    fn abscissa<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.abscissa)
    }
    /// Steps taken per point (uint64).
    #[getter]
    fn steps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u64>>> {
        self.grid(py, |c| c.steps)
    }
    /// The cells as a list of dicts (the library's `FallCell`; NaN as None).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        ser_to_py(py, &self.m.cells)
    }
    fn __repr__(&self) -> String {
        format!(
            "FallMap(x={:?} × {}, y={:?} × {}, runs={})",
            self.m.spec.x.key,
            self.m.spec.x.points,
            self.m.spec.y.key,
            self.m.spec.y.points,
            self.m.spec.ensemble.runs
        )
    }
}

/// A fall-map tile's cells as columns (every field of `FallCell`).
pub fn fall_columns<'py>(py: Python<'py>, cells: &[FallCell]) -> PyResult<Bound<'py, PyDict>> {
    let c = Cols::new(py);
    c.put("i", cells.iter().map(|c| c.i as u64).collect())?;
    c.put("j", cells.iter().map(|c| c.j as u64).collect())?;
    c.put("x", cells.iter().map(|c| c.x).collect())?;
    c.put("y", cells.iter().map(|c| c.y).collect())?;
    c.put(
        "estimate",
        cells.iter().map(|c| c.fall_probability.estimate).collect(),
    )?;
    c.put(
        "ci_low",
        cells.iter().map(|c| c.fall_probability.ci_low).collect(),
    )?;
    c.put(
        "ci_high",
        cells.iter().map(|c| c.fall_probability.ci_high).collect(),
    )?;
    c.put("falls", cells.iter().map(|c| c.falls as u64).collect())?;
    c.put(
        "failures",
        cells.iter().map(|c| c.failures as u64).collect(),
    )?;
    c.put_opt("median_fall_time", cells.iter().map(|c| c.median_fall_time))?;
    c.put_opt("var_phi", cells.iter().map(|c| c.var_phi))?;
    c.put("abscissa", cells.iter().map(|c| c.abscissa).collect())?;
    c.put("steps", cells.iter().map(|c| c.steps).collect())?;
    Ok(c.d)
}

/// The inverse of [`fall_columns`] for `n` cells.
pub fn fall_cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<FallCell>> {
    let i: Vec<u64> = cols::get(d, "i", n)?;
    let j: Vec<u64> = cols::get(d, "j", n)?;
    let x: Vec<f64> = cols::get(d, "x", n)?;
    let y: Vec<f64> = cols::get(d, "y", n)?;
    let est: Vec<f64> = cols::get(d, "estimate", n)?;
    let lo: Vec<f64> = cols::get(d, "ci_low", n)?;
    let hi: Vec<f64> = cols::get(d, "ci_high", n)?;
    let falls: Vec<u64> = cols::get(d, "falls", n)?;
    let failures: Vec<u64> = cols::get(d, "failures", n)?;
    let median = cols::get_opt(d, "median_fall_time", n)?;
    let var_phi = cols::get_opt(d, "var_phi", n)?;
    let abscissa: Vec<f64> = cols::get(d, "abscissa", n)?;
    let steps: Vec<u64> = cols::get(d, "steps", n)?;
    Ok((0..n)
        .map(|k| FallCell {
            i: i[k] as usize,
            j: j[k] as usize,
            x: x[k],
            y: y[k],
            fall_probability: Proportion {
                estimate: est[k],
                ci_low: lo[k],
                ci_high: hi[k],
            },
            falls: falls[k] as usize,
            failures: failures[k] as usize,
            median_fall_time: median[k],
            var_phi: var_phi[k],
            abscissa: abscissa[k],
            steps: steps[k],
        })
        .collect())
}

/// The map's options from `wobble.fall_map`'s arguments, validated.
pub fn fall_map_options(
    params: &PyParams,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    model: Option<&str>,
    a: EnsembleArgs<'_, '_>,
) -> PyResult<FallMapOptions> {
    let spec = FallMapOptions::new(
        ensemble_options(params, model, a, wobble::capability::Analysis::FallMap)?,
        axis("x", x)?,
        axis("y", y)?,
    );
    spec.validate().map_err(errors::noise)?;
    Ok(spec)
}

/// fall_map(params, noise, x, y, model=None, threads=None, options=None, progress=None)
/// -> FallMap. See `help(wobble.fall_map)`; `options` are the declared keywords (the
/// ensemble's).
#[pyfunction]
#[pyo3(signature = (params, noise, x, y, model=None, threads=None, options=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn fall_map(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    noise: f64,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    model: Option<&str>,
    #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyFallMap> {
    guard(|| {
        let mut spec = fall_map_options(
            &params,
            x,
            y,
            model,
            EnsembleArgs {
                noise,
                options,
                face: Face::Python,
            },
        )?;
        spec.ensemble.threads = call::threads(threads)?;
        let total = spec.len();
        let nx = spec.x.points;
        let m = call::long(py, progress, total, errors::noise, move |ctl| {
            lib_fall_map(&spec, &|rows, _| ctl.tick(rows * nx))
        })?;
        Ok(PyFallMap { m })
    })
}
