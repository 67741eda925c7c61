//! `wobble.sweep` (two-parameter stability charts) and `wobble.basin` (safe-push maps):
//! results as (len(y), len(x)) numpy arrays, row j at y[j], column i at x[i].

use crate::call;
use crate::cols::{self, Cols};
use crate::declared::options_from;
use crate::errors::{self, guard};
use crate::interrupt::{Control, Interrupted};
use crate::params::PyParams;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use wobble::basin::{
    map_warnings, row_cells, BasinCell, BasinError, BasinMap, BasinOptions, PushOptions,
    PushStatus, SafePush,
};
use wobble::linear::Verdict;
use wobble::options::Face;
use wobble::sweep::{sweep as lib_sweep, Cell, SweepAxis, SweepGrid, SweepOptions};

/// Verdict codes of `verdict` arrays: the index into this list.
pub const VERDICT_NAMES: [&str; 6] = [
    "asymptotically-stable",
    "marginally-stable",
    "statically-unstable",
    "dynamically-unstable",
    "essentially-unstable",
    "undecided",
];

/// The verdict of a code of [`verdict_code`].
pub fn verdict_from(code: i8) -> PyResult<Option<Verdict>> {
    Ok(match code {
        0 => Some(Verdict::AsymptoticallyStable),
        1 => Some(Verdict::MarginallyStable),
        2 => Some(Verdict::StaticallyUnstable),
        3 => Some(Verdict::DynamicallyUnstable),
        4 => Some(Verdict::EssentiallyUnstable),
        5 => None,
        c => return Err(crate::cols::bad_code("verdict", c)),
    })
}

pub fn verdict_code(v: Option<Verdict>) -> i8 {
    match v {
        Some(Verdict::AsymptoticallyStable) => 0,
        Some(Verdict::MarginallyStable) => 1,
        Some(Verdict::StaticallyUnstable) => 2,
        Some(Verdict::DynamicallyUnstable) => 3,
        Some(Verdict::EssentiallyUnstable) => 4,
        None => 5,
    }
}

/// Status codes of a basin's `status` array.
pub const STATUS_NAMES: [&str; 3] = ["linearly-unstable", "bracketed", "above-cap"];

fn status_from(code: i8) -> PyResult<PushStatus> {
    Ok(match code {
        0 => PushStatus::LinearlyUnstable,
        1 => PushStatus::Bracketed,
        2 => PushStatus::AboveCap,
        c => return Err(crate::cols::bad_code("status", c)),
    })
}

fn status_code(s: PushStatus) -> i8 {
    match s {
        PushStatus::LinearlyUnstable => 0,
        PushStatus::Bracketed => 1,
        PushStatus::AboveCap => 2,
        // a status this version of the package does not know
        _ => -1,
    }
}

fn axis_values<'py>(py: Python<'py>, a: &SweepAxis) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, a.values())
}

/// A stability chart: the verdict, spectral abscissa and unstable-root count on a grid.
#[pyclass(module = "wobble", name = "Grid", frozen)]
pub struct PyGrid {
    pub g: SweepGrid,
}

#[pymethods]
impl PyGrid {
    /// The model swept.
    #[getter]
    fn model(&self) -> &'static str {
        self.g.spec.model.name()
    }
    /// What the verdicts mean beyond the linear analysis, one line each: with torque limits
    /// (M_max, phi_0) the stability report's note — limits are nonlinear only, so inside
    /// them the chart is the unlimited law's (`wobble::sweep::SweepOptions::notes`); empty
    /// otherwise.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.g.notes()
    }
    /// The parameter on the horizontal axis.
    #[getter]
    fn x_key(&self) -> &str {
        &self.g.spec.x.key
    }
    /// The parameter on the vertical axis.
    #[getter]
    fn y_key(&self) -> &str {
        &self.g.spec.y.key
    }
    /// Horizontal axis values (SI units of `x_key`), shape (len(x),).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        axis_values(py, &self.g.spec.x)
    }
    /// Vertical axis values, shape (len(y),).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        axis_values(py, &self.g.spec.y)
    }
    /// Names of the verdict codes: `verdict_names[code]`.
    #[getter]
    fn verdict_names(&self) -> Vec<&'static str> {
        VERDICT_NAMES.to_vec()
    }
    /// Verdict codes (int8), shape (len(y), len(x)); see `verdict_names`.
    #[getter]
    fn verdict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i8>>> {
        let d = self
            .g
            .cells
            .iter()
            .map(|c| verdict_code(c.verdict))
            .collect();
        crate::convert::array2(py, self.g.ny(), self.g.nx(), d)
    }
    /// Spectral abscissa sup Re λ [1/s] (float64, NaN where undecided), shape (len(y), len(x)).
    /// Of the delayed skater only if asked for (`sweep(..., abscissa=True)`, see
    /// `abscissa_computed`): otherwise NaN except at essentially unstable points (ln|d̃|/τ).
    #[getter]
    fn abscissa<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.g.cells.iter().map(|c| c.abscissa).collect();
        crate::convert::array2(py, self.g.ny(), self.g.nx(), d)
    }
    /// Roots with Re λ > 0 (int32; −1 where undefined: a root on the imaginary axis,
    /// infinitely many, or undecided), shape (len(y), len(x)).
    #[getter]
    fn unstable<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        let d = self
            .g
            .cells
            .iter()
            .map(|c| c.unstable.map_or(-1, |n| n as i32))
            .collect();
        crate::convert::array2(py, self.g.ny(), self.g.nx(), d)
    }
    /// Whether the abscissa was computed at every decided point: always for the polynomial
    /// models, for the delayed skater when asked for (`sweep(..., abscissa=True)`).
    #[getter]
    fn abscissa_computed(&self) -> bool {
        self.g.spec.computes_abscissa()
    }
    /// The columns computed, as the CLI's grid JSON "computed": the two keys, "verdict",
    /// "abscissa" (only if `abscissa_computed`) and "unstable".
    #[getter]
    fn computed(&self) -> Vec<String> {
        let s = &self.g.spec;
        let mut c = vec![s.x.key.clone(), s.y.key.clone(), "verdict".to_string()];
        if s.computes_abscissa() {
            c.push("abscissa".to_string());
        }
        c.push("unstable".to_string());
        c
    }
    /// Whether each point is (asymptotically or marginally) stable, shape (len(y), len(x)).
    #[getter]
    fn stable<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        crate::convert::array2(py, self.g.ny(), self.g.nx(), self.g.stable_mask())
    }
    fn __repr__(&self) -> String {
        format!(
            "Grid(model={:?}, x={:?} × {}, y={:?} × {})",
            self.model(),
            self.g.spec.x.key,
            self.g.nx(),
            self.g.spec.y.key,
            self.g.ny()
        )
    }
}

/// sweep(params, x, y, model=None, progress=None, options=None) -> Grid. See
/// `help(wobble.sweep)`; `options` are the declared keywords
/// (`wobble::sweep::ChartSettings`).
#[pyfunction]
#[pyo3(signature = (params, x, y, model=None, progress=None, options=None))]
pub fn sweep(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    model: Option<&str>,
    progress: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyGrid> {
    guard(|| {
        let spec = sweep_options(&params, model, x, y, options, Face::Python)?;
        let total = spec.len();
        let g = call::long(py, progress, total, errors::param, move |ctl| {
            lib_sweep(&spec, &|done, _n| ctl.tick(done))
        })?;
        Ok(PyGrid { g })
    })
}

/// The sweep's options from `wobble.sweep`'s (and `SweepPlan`'s) arguments: the chart's
/// declared options from the keywords given (`face`: who was asked).
pub fn sweep_options(
    params: &PyParams,
    model: Option<&str>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    options: Option<&Bound<'_, PyDict>>,
    face: Face,
) -> PyResult<SweepOptions> {
    let settings: wobble::sweep::ChartSettings = options_from(options, face)?;
    let (kind, x, y) = call::grid_axes(params, model, x, y)?;
    Ok(SweepOptions::new(kind, params.p, x, y)
        .map_err(errors::param)?
        .abscissa(settings.abscissa)
        .max_bytes(usize::try_from(settings.max_memory).unwrap_or(usize::MAX)))
}

/// A safe-perturbation map: the largest push survived for the horizon at each point.
#[pyclass(module = "wobble", name = "Basin", frozen)]
pub struct PyBasin {
    pub m: BasinMap,
}

impl PyBasin {
    fn grid<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        f: impl Fn(&wobble::basin::BasinCell) -> T,
    ) -> PyResult<Bound<'py, PyArray2<T>>> {
        let d = self.m.cells.iter().map(f).collect();
        crate::convert::array2(py, self.m.spec.y.points, self.m.spec.x.points, d)
    }
}

#[pymethods]
impl PyBasin {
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
    /// What is pushed: "sigma" (σ(0) [rad/s]) or "phi" (φ(0) [rad]).
    #[getter]
    fn perturb(&self) -> &'static str {
        self.m.spec.push.perturbation.name()
    }
    /// Horizontal axis values, shape (len(x),).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        axis_values(py, &self.m.spec.x)
    }
    /// Vertical axis values, shape (len(y),).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        axis_values(py, &self.m.spec.y)
    }
    /// The largest push survived (units of `perturb`), shape (len(y), len(x)); 0 where
    /// straight-line motion is linearly unstable (basin.csv `safe_push`).
    #[getter]
    fn safe_push<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.push.safe)
    }
    /// The smallest push that fell (NaN if none), basin.csv `fall_push`.
    #[getter]
    fn fall_push<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.push.fall)
    }
    /// The fall time of `fall_push` [s] (NaN if none), basin.csv `fall_time`.
    #[getter]
    fn fall_time<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.push.fall_time)
    }
    /// Status codes (int8), see `status_names` (basin.csv `status`).
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i8>>> {
        self.grid(py, |c| status_code(c.push.status))
    }
    /// Names of the status codes.
    #[getter]
    fn status_names(&self) -> Vec<&'static str> {
        STATUS_NAMES.to_vec()
    }
    /// Linear verdict codes (int8), see `verdict_names`.
    #[getter]
    fn verdict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i8>>> {
        self.grid(py, |c| verdict_code(c.verdict))
    }
    /// Names of the verdict codes.
    #[getter]
    fn verdict_names(&self) -> Vec<&'static str> {
        VERDICT_NAMES.to_vec()
    }
    /// Spectral abscissa [1/s].
    #[getter]
    fn abscissa<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.abscissa)
    }
    /// The neutral coefficient d̃ = α_V θ_a d (3.4.14).
    #[getter]
    fn d_tilde<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.d_tilde)
    }
    /// Whether |d̃| ≥ 1 (the neutral difference operator is unstable).
    #[getter]
    fn neutral_unstable<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        self.grid(py, |c| c.neutral_unstable)
    }
    /// A push above the first fall that was survived (NaN if none).
    #[getter]
    fn survivor_above<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.grid(py, |c| c.push.survivor_above.unwrap_or(f64::NAN))
    }
    /// Simulations run at each point (uint32).
    #[getter]
    fn simulations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        self.grid(py, |c| c.push.simulations)
    }
    /// Runs the integrator gave up on (counted as falls), per point (uint32).
    #[getter]
    fn failures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u32>>> {
        self.grid(py, |c| c.push.failures)
    }
    /// Warnings about the map.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.m.warnings.clone()
    }
    fn __repr__(&self) -> String {
        format!(
            "Basin(x={:?} × {}, y={:?} × {}, perturb={:?})",
            self.m.spec.x.key,
            self.m.spec.x.points,
            self.m.spec.y.key,
            self.m.spec.y.points,
            self.perturb()
        )
    }
}

/// basin(params, x, y, model, options, threads, max_points, progress) -> Basin. See
/// `help(wobble.basin)`; `options` are the keywords of the search
/// (`wobble::basin::PushOptions`'s declarations).
#[pyfunction]
#[pyo3(signature = (params, x, y, model=None, options=None, threads=None,
    max_points=wobble::basin::DEFAULT_MAX_POINTS, progress=None, controller=None))]
#[allow(clippy::too_many_arguments)]
pub fn basin(
    py: Python<'_>,
    params: PyRef<'_, PyParams>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    model: Option<&str>,
    options: Option<&Bound<'_, PyDict>>,
    #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    #[pyo3(from_py_with = crate::args::max_points)] max_points: usize,
    progress: Option<&Bound<'_, PyAny>>,
    controller: Option<PyRef<'_, crate::controller::PyController>>,
) -> PyResult<PyBasin> {
    guard(|| {
        let mut spec = basin_options(&params, x, y, model, options, Face::Python, max_points)?;
        spec.threads = call::threads(threads)?;
        let ctl = Control::default();
        let failure: crate::controller::Failure = Default::default();
        let callable = controller.as_ref().is_some_and(|c| c.is_callable());
        if let Some(c) = &controller {
            let (law, threads) =
                crate::controller::survey_law(c, params.p.s_t, spec.threads, &failure, &ctl)?;
            spec.threads = threads;
            spec = spec.with_law(law).map_err(errors::basin)?;
        }
        spec.validate().map_err(errors::basin)?;
        let total = spec.len();
        let m = call::long_by(py, progress, total, ctl, errors::basin, move |ctl| {
            match callable {
                // the callable's calls from this one thread, which keeps its thread state
                true => crate::controller::keeping_thread_state(|| basin_cancellable(spec, &ctl)),
                false => basin_cancellable(spec, &ctl),
            }
        });
        // the callable's own exception first (the map's runs failed after it)
        if let Some(e) = failure.lock().unwrap_or_else(|p| p.into_inner()).take() {
            return Err(e);
        }
        Ok(PyBasin { m: m? })
    })
}

/// The map's options from `wobble.basin`'s (or a plan's) arguments, not yet validated: the
/// search's options from the declared keywords given (`face`: who was asked).
pub fn basin_options(
    params: &PyParams,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    model: Option<&str>,
    options: Option<&Bound<'_, PyDict>>,
    face: Face,
    max_points: usize,
) -> PyResult<BasinOptions> {
    let (kind, x, y) = call::grid_axes(params, model, x, y)?;
    let mut spec = BasinOptions::new(kind, params.p, x, y).map_err(errors::basin)?;
    spec.push = options_from::<PushOptions>(options, face)?;
    spec.max_points = max_points;
    Ok(spec)
}

/// A sweep tile's cells as columns (`verdict`, `abscissa`, `unstable`).
pub fn sweep_columns<'py>(py: Python<'py>, cells: &[Cell]) -> PyResult<Bound<'py, PyDict>> {
    let c = Cols::new(py);
    c.put(
        "verdict",
        cells.iter().map(|c| verdict_code(c.verdict)).collect(),
    )?;
    c.put("abscissa", cells.iter().map(|c| c.abscissa).collect())?;
    c.put(
        "unstable",
        cells
            .iter()
            .map(|c| c.unstable.map_or(-1i64, i64::from))
            .collect(),
    )?;
    Ok(c.d)
}

/// The inverse of [`sweep_columns`] for `n` cells.
pub fn sweep_cells(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Cell>> {
    let v: Vec<i8> = cols::get(d, "verdict", n)?;
    let a: Vec<f64> = cols::get(d, "abscissa", n)?;
    let u: Vec<i64> = cols::get(d, "unstable", n)?;
    (0..n)
        .map(|k| {
            Ok(Cell {
                verdict: verdict_from(v[k])?,
                abscissa: a[k],
                unstable: (u[k] >= 0).then_some(u[k] as u32),
            })
        })
        .collect()
}

/// A basin tile's cells as columns (every field of `BasinCell`).
pub fn basin_columns<'py>(py: Python<'py>, cells: &[BasinCell]) -> PyResult<Bound<'py, PyDict>> {
    let c = Cols::new(py);
    c.put(
        "status",
        cells.iter().map(|c| status_code(c.push.status)).collect(),
    )?;
    c.put("safe_push", cells.iter().map(|c| c.push.safe).collect())?;
    c.put("fall_push", cells.iter().map(|c| c.push.fall).collect())?;
    c.put(
        "fall_time",
        cells.iter().map(|c| c.push.fall_time).collect(),
    )?;
    c.put_opt(
        "survivor_above",
        cells.iter().map(|c| c.push.survivor_above),
    )?;
    c.put(
        "simulations",
        cells.iter().map(|c| c.push.simulations).collect(),
    )?;
    c.put("failures", cells.iter().map(|c| c.push.failures).collect())?;
    c.put(
        "verdict",
        cells.iter().map(|c| verdict_code(c.verdict)).collect(),
    )?;
    c.put("abscissa", cells.iter().map(|c| c.abscissa).collect())?;
    c.put("d_tilde", cells.iter().map(|c| c.d_tilde).collect())?;
    c.put(
        "neutral_unstable",
        cells.iter().map(|c| c.neutral_unstable).collect(),
    )?;
    Ok(c.d)
}

/// The inverse of [`basin_columns`] for `n` cells.
pub fn basin_cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<BasinCell>> {
    let status: Vec<i8> = cols::get(d, "status", n)?;
    let safe: Vec<f64> = cols::get(d, "safe_push", n)?;
    let fall: Vec<f64> = cols::get(d, "fall_push", n)?;
    let fall_time: Vec<f64> = cols::get(d, "fall_time", n)?;
    let above = cols::get_opt(d, "survivor_above", n)?;
    let sims: Vec<u32> = cols::get(d, "simulations", n)?;
    let failures: Vec<u32> = cols::get(d, "failures", n)?;
    let verdict: Vec<i8> = cols::get(d, "verdict", n)?;
    let abscissa: Vec<f64> = cols::get(d, "abscissa", n)?;
    let d_tilde: Vec<f64> = cols::get(d, "d_tilde", n)?;
    let neutral: Vec<bool> = cols::get(d, "neutral_unstable", n)?;
    (0..n)
        .map(|k| {
            Ok(BasinCell {
                push: SafePush {
                    status: status_from(status[k])?,
                    safe: safe[k],
                    fall: fall[k],
                    fall_time: fall_time[k],
                    survivor_above: above[k],
                    simulations: sims[k],
                    failures: failures[k],
                },
                verdict: verdict_from(verdict[k])?,
                abscissa: abscissa[k],
                d_tilde: d_tilde[k],
                neutral_unstable: neutral[k],
            })
        })
        .collect()
}

/// `wobble::basin::basin_map` with a check of the cancel flag before every row: the
/// library schedules each row as its own rayon job and reports progress only after each
/// point, so a cancelled map would otherwise still compute every remaining row. The rows
/// and the warnings are the library's ([`row_cells`], [`map_warnings`]), in the same
/// order, so the map is the CLI's. Re-point to the library once its basin can be stopped.
fn basin_cancellable(spec: BasinOptions, ctl: &Control) -> Result<BasinMap, BasinError> {
    use rayon::prelude::*;
    let nx = spec.x.points;
    let tick = || {
        ctl.done.fetch_add(1, Ordering::Relaxed);
    };
    let work = |j: usize| -> Result<Vec<BasinCell>, BasinError> {
        if ctl.cancelled() {
            std::panic::panic_any(Interrupted);
        }
        row_cells(&spec, j, 0..nx, &tick)
    };
    let go = || -> Vec<Result<Vec<BasinCell>, BasinError>> {
        (0..spec.y.points)
            .into_par_iter()
            .with_max_len(1)
            .map(work)
            .collect()
    };
    let results = match spec.threads {
        // on this thread (a Python law keeps its thread state here)
        Some(1) => (0..spec.y.points).map(work).collect(),
        None => go(),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| BasinError::InvalidOption {
                field: "threads",
                value: t.to_string(),
                allowed: format!("cannot start the thread pool: {e}"),
            })?
            .install(go),
    };
    let mut cells = Vec::with_capacity(spec.len());
    for r in results {
        cells.extend(r?);
    }
    let warnings = map_warnings(&spec, &cells);
    Ok(BasinMap {
        spec,
        cells,
        warnings,
    })
}
