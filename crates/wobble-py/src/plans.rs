//! Plans: an analysis cut into tiles for `wobble.distributed` (issue 14), as one generic
//! [`Plan`] over the library's [`Tiled`] (issue 25: one generic plan, not five classes).
//! A plan is built from the local call's arguments and checks them as the local call does
//! (the constructors `SweepPlan`, `BasinPlan`, `EnsemblePlan`, `FallMapPlan`,
//! `AmplitudePlan` are functions returning a `Plan`); `tile(start, end)` computes units
//! `start..end` with the GIL released through [`Tiled::tile`] and returns their cells as
//! columns ([`crate::cols`]); `assemble(tiles)` puts the tiles, in order, through
//! [`Tiled::assemble`] into the local call's result object. The library's tiles compute
//! exactly those units of the whole run, so the assembled result is the local one bit for
//! bit, and a local call is the same plan run as one tile.
//!
//! What is analysis-specific here is only [`PyTiled`]: the cells' columns and back, the
//! result's Python object, and `spec()`, the canonical description of everything that
//! determines the result (the checkpoint's manifest). Pickling keeps the constructor's
//! arguments and skips the whole-grid check on the worker (the tile checks its own points).

use crate::amplitude::{amplitude_options, direction_columns, direction_of, PyAmplitude};
use crate::call;
use crate::convert::to_py;
use crate::errors::{self, guard, ParamError};
use crate::grids::{
    basin_cells_of, basin_columns, basin_options, sweep_cells, sweep_columns, sweep_options,
    PyBasin, PyGrid,
};
use crate::noise::{
    ensemble_options, fall_cells_of, fall_columns, fall_map_options, run_columns, runs_of,
    EnsembleArgs, PyEnsemble, PyFallMap,
};
use crate::params::PyParams;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde_json::{json, Value};
use wobble::amplitude::{AmplitudeOptions, DirectionRun};
use wobble::basin::BasinOptions;
use wobble::grid::Tiled;
use wobble::noise::{EnsembleOptions, FallMapOptions, RunSummary};
use wobble::options::Face;
use wobble::sweep::SweepOptions;

fn version() -> &'static str {
    wobble::sweep::VERSION
}

fn to_value<T: serde::Serialize>(v: &T) -> PyResult<Value> {
    serde_json::to_value(v).map_err(|e| errors::InternalError::new_err(e.to_string()))
}

/// The ensemble's settings that determine its numbers (not threads, not the work limit).
fn ensemble_value(e: &EnsembleOptions) -> PyResult<Value> {
    let mut v = to_value(e)?;
    if let Value::Object(o) = &mut v {
        o.remove("threads");
        o.remove("max_steps");
    }
    Ok(v)
}

/// The tiles, each a dict of columns, in order.
fn tile_dicts<'py>(tiles: &Bound<'py, PyAny>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let mut out = Vec::new();
    for t in tiles.try_iter()? {
        let t = t?;
        out.push(
            t.cast_into::<PyDict>().map_err(|_| {
                ParamError::new_err("assemble: each tile must be a dict of columns")
            })?,
        );
    }
    Ok(out)
}

/// The number of values in a tile's column `name`.
fn tile_len(d: &Bound<'_, PyDict>, name: &str) -> PyResult<usize> {
    d.get_item(name)?
        .ok_or_else(|| ParamError::new_err(format!("tile columns: `{name}` is missing")))?
        .len()
}

/// What the generic [`Plan`] needs of an analysis beyond [`Tiled`].
trait PyTiled: Tiled + Send + 'static {
    /// The plan's `analysis` (the `wobble.distributed` function's name).
    const NAME: &'static str;
    /// The column whose length is a tile's number of cells.
    const COUNT_COLUMN: &'static str;
    /// The library's error as the package's exception.
    fn error(e: Self::Error) -> PyErr;
    /// Cells as columns.
    fn columns<'py>(py: Python<'py>, cells: &[Self::Cell]) -> PyResult<Bound<'py, PyDict>>;
    /// Columns (of `n` cells) back to cells.
    fn cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Self::Cell>>;
    /// The result as the local call's Python object.
    fn output(py: Python<'_>, out: Self::Output) -> PyResult<Py<PyAny>>;
    /// Everything that determines the result, beyond `analysis` and `wobble`.
    fn spec_value(&self) -> PyResult<Value>;
}

/// The object-safe face of a [`PyTiled`], held by [`Plan`].
trait AnyPlan: Send + Sync {
    fn name(&self) -> &'static str;
    fn unit(&self) -> &'static str;
    fn units(&self) -> usize;
    fn unit_points(&self) -> usize;
    fn tile<'py>(
        &self,
        py: Python<'py>,
        start: usize,
        end: usize,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>>;
    fn assemble(&self, py: Python<'_>, tiles: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>>;
    fn spec(&self) -> PyResult<Value>;
}

impl<T: PyTiled> AnyPlan for T
where
    T::Error: Send,
    T::Cell: Send,
{
    fn name(&self) -> &'static str {
        T::NAME
    }
    fn unit(&self) -> &'static str {
        self.unit_name()
    }
    fn units(&self) -> usize {
        Tiled::units(self)
    }
    fn unit_points(&self) -> usize {
        self.unit_cells()
    }
    fn tile<'py>(
        &self,
        py: Python<'py>,
        start: usize,
        end: usize,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let units = Tiled::units(self);
        if start >= end || end > units {
            return Err(ParamError::new_err(format!(
                "tile {start}..{end}: must be a non-empty range of {} within 0..{units}",
                self.unit_name()
            )));
        }
        call::threads(threads)?;
        let cells = call::tile(py, T::error, || Tiled::tile(self, start..end, threads))?;
        T::columns(py, &cells)
    }
    fn assemble(&self, py: Python<'_>, tiles: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let mut cells = Vec::with_capacity(Tiled::units(self) * self.unit_cells());
        for d in tile_dicts(tiles)? {
            let n = tile_len(&d, T::COUNT_COLUMN)?;
            cells.extend(T::cells_of(&d, n)?);
        }
        let out = Tiled::assemble(self, cells).map_err(T::error)?;
        T::output(py, out)
    }
    fn spec(&self) -> PyResult<Value> {
        let mut v = json!({"analysis": T::NAME, "wobble": version()});
        if let (Value::Object(o), Value::Object(rest)) = (&mut v, self.spec_value()?) {
            o.extend(rest);
        }
        Ok(v)
    }
}

impl PyTiled for SweepOptions {
    const NAME: &'static str = "sweep";
    const COUNT_COLUMN: &'static str = "verdict";
    fn error(e: Self::Error) -> PyErr {
        errors::param(e)
    }
    fn columns<'py>(py: Python<'py>, cells: &[Self::Cell]) -> PyResult<Bound<'py, PyDict>> {
        sweep_columns(py, cells)
    }
    fn cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Self::Cell>> {
        sweep_cells(d, n)
    }
    fn output(py: Python<'_>, g: Self::Output) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, PyGrid { g })?.into_any())
    }
    fn spec_value(&self) -> PyResult<Value> {
        Ok(json!({
            "model": self.model.name(),
            "params": to_value(&self.base)?,
            "x": to_value(&self.x)?,
            "y": to_value(&self.y)?,
            // a checkpoint of tiles with (or without) the abscissa is not this sweep's
            "abscissa": self.abscissa,
        }))
    }
}

impl PyTiled for BasinOptions {
    const NAME: &'static str = "basin";
    const COUNT_COLUMN: &'static str = "status";
    fn error(e: Self::Error) -> PyErr {
        errors::basin(e)
    }
    fn columns<'py>(py: Python<'py>, cells: &[Self::Cell]) -> PyResult<Bound<'py, PyDict>> {
        basin_columns(py, cells)
    }
    fn cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Self::Cell>> {
        basin_cells_of(d, n)
    }
    fn output(py: Python<'_>, m: Self::Output) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, PyBasin { m })?.into_any())
    }
    fn spec_value(&self) -> PyResult<Value> {
        Ok(json!({
            "model": self.model.name(),
            "params": to_value(&self.base)?,
            "x": to_value(&self.x)?,
            "y": to_value(&self.y)?,
            "push": to_value(&self.push)?,
        }))
    }
}

impl PyTiled for EnsembleOptions {
    const NAME: &'static str = "ensemble";
    const COUNT_COLUMN: &'static str = "steps";
    fn error(e: Self::Error) -> PyErr {
        errors::noise(e)
    }
    fn columns<'py>(py: Python<'py>, runs: &[RunSummary]) -> PyResult<Bound<'py, PyDict>> {
        run_columns(py, runs)
    }
    fn cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<RunSummary>> {
        runs_of(d, n)
    }
    fn output(py: Python<'_>, e: Self::Output) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, PyEnsemble { e })?.into_any())
    }
    fn spec_value(&self) -> PyResult<Value> {
        Ok(json!({"ensemble": ensemble_value(self)?}))
    }
}

impl PyTiled for FallMapOptions {
    const NAME: &'static str = "fall_map";
    const COUNT_COLUMN: &'static str = "steps";
    fn error(e: Self::Error) -> PyErr {
        errors::noise(e)
    }
    fn columns<'py>(py: Python<'py>, cells: &[Self::Cell]) -> PyResult<Bound<'py, PyDict>> {
        fall_columns(py, cells)
    }
    fn cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<Self::Cell>> {
        fall_cells_of(d, n)
    }
    fn output(py: Python<'_>, m: Self::Output) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, PyFallMap { m })?.into_any())
    }
    fn spec_value(&self) -> PyResult<Value> {
        Ok(json!({
            "ensemble": ensemble_value(&self.ensemble)?,
            "x": to_value(&self.x)?,
            "y": to_value(&self.y)?,
        }))
    }
}

impl PyTiled for AmplitudeOptions {
    const NAME: &'static str = "amplitude";
    const COUNT_COLUMN: &'static str = "direction";
    fn error(e: Self::Error) -> PyErr {
        errors::basin(e)
    }
    fn columns<'py>(py: Python<'py>, runs: &[DirectionRun]) -> PyResult<Bound<'py, PyDict>> {
        direction_columns(py, runs)
    }
    fn cells_of(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Vec<DirectionRun>> {
        direction_of(d, n)
    }
    fn output(py: Python<'_>, s: Self::Output) -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, PyAmplitude { s })?.into_any())
    }
    fn spec_value(&self) -> PyResult<Value> {
        Ok(json!({
            "model": self.model.name(),
            "params": to_value(&self.base)?,
            "axis": to_value(&self.axis)?,
            "settle": to_value(&self.settle)?,
        }))
    }
}

/// An analysis in tiles: the one plan class of `wobble.distributed`, made by the
/// constructors `SweepPlan`, `BasinPlan`, `EnsemblePlan`, `FallMapPlan` and
/// `AmplitudePlan` (each checks its arguments as the local call does).
#[pyclass(module = "wobble._wobble", name = "Plan", frozen)]
pub struct Plan {
    inner: Box<dyn AnyPlan>,
    /// The constructor's name in `wobble._wobble`, for pickling.
    ctor: &'static str,
    args: Py<PyTuple>,
}

#[pymethods]
impl Plan {
    /// The analysis: "sweep", "basin", "ensemble", "fall_map" or "amplitude".
    #[getter]
    fn analysis(&self) -> &'static str {
        self.inner.name()
    }
    /// Units of work: rows of the grid (sweep, basin, fall map), runs (ensemble), or
    /// directions (amplitude: 0 forward, 1 backward).
    #[getter]
    fn units(&self) -> usize {
        self.inner.units()
    }
    /// What a unit is: "rows", "runs" or "directions".
    #[getter]
    fn unit(&self) -> &'static str {
        self.inner.unit()
    }
    /// Cells per unit (points per row; 1 for a run or a direction).
    #[getter]
    fn unit_points(&self) -> usize {
        self.inner.unit_points()
    }
    /// Units `start..end` as columns (every field of a cell, in order).
    #[pyo3(signature = (start, end, threads=Some(1)))]
    fn tile<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::start)] start: usize,
        #[pyo3(from_py_with = crate::args::end)] end: usize,
        #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| self.inner.tile(py, start, end, threads))
    }
    /// The local call's result from all tiles in order.
    fn assemble(&self, py: Python<'_>, tiles: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        guard(|| self.inner.assemble(py, tiles))
    }
    /// Everything that determines the result, as plain data.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner.spec()?)
    }
    fn __repr__(&self) -> String {
        format!(
            "Plan({}, {} units of {})",
            self.inner.name(),
            self.inner.units(),
            self.inner.unit_points()
        )
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let ctor = py.import("wobble._wobble")?.getattr(self.ctor)?;
        Ok((ctor, self.args.bind(py).clone()))
    }
}

fn plan(
    py: Python<'_>,
    inner: impl AnyPlan + 'static,
    ctor: &'static str,
    items: Vec<Bound<'_, PyAny>>,
) -> PyResult<Plan> {
    Ok(Plan {
        inner: Box::new(inner),
        ctor,
        args: PyTuple::new(py, items)?.unbind(),
    })
}

fn or_none<'py>(py: Python<'py>, o: Option<Bound<'py, PyDict>>) -> Bound<'py, PyAny> {
    match o {
        Some(o) => o.into_any(),
        None => py.None().into_bound(py),
    }
}

/// SweepPlan(params, x, y, model=None, options=None) -> Plan: a stability sweep in tiles
/// of rows.
#[pyfunction(name = "SweepPlan")]
#[pyo3(signature = (params, x, y, model=None, options=None))]
pub fn sweep_plan(
    py: Python<'_>,
    params: Bound<'_, PyParams>,
    x: Bound<'_, PyAny>,
    y: Bound<'_, PyAny>,
    model: Option<&str>,
    options: Option<Bound<'_, PyDict>>,
) -> PyResult<Plan> {
    guard(|| {
        let spec = sweep_options(
            &params.borrow(),
            model,
            &x,
            &y,
            options.as_ref(),
            Face::Distributed,
        )?;
        spec.check_size().map_err(errors::param)?;
        let m = model.into_pyobject(py)?.into_any();
        let o = or_none(py, options);
        plan(py, spec, "SweepPlan", vec![params.into_any(), x, y, m, o])
    })
}

/// BasinPlan(params, x, y, model=None, options=None, max_points=…) -> Plan: a safe-push
/// map in tiles of rows.
#[pyfunction(name = "BasinPlan")]
#[pyo3(signature = (params, x, y, model=None, options=None,
    max_points=wobble::basin::DEFAULT_MAX_POINTS, _checked=false))]
#[allow(clippy::too_many_arguments)]
pub fn basin_plan(
    py: Python<'_>,
    params: Bound<'_, PyParams>,
    x: Bound<'_, PyAny>,
    y: Bound<'_, PyAny>,
    model: Option<&str>,
    options: Option<Bound<'_, PyDict>>,
    #[pyo3(from_py_with = crate::args::max_points)] max_points: usize,
    _checked: bool,
) -> PyResult<Plan> {
    guard(|| {
        let spec = basin_options(
            &params.borrow(),
            &x,
            &y,
            model,
            options.as_ref(),
            Face::Distributed,
            max_points,
        )?;
        if _checked {
            spec.push.validate().map_err(errors::basin)?;
        } else {
            spec.validate().map_err(errors::basin)?;
        }
        let items: Vec<Bound<'_, PyAny>> = vec![
            params.into_any(),
            x,
            y,
            model.into_pyobject(py)?.into_any(),
            or_none(py, options),
            max_points.into_pyobject(py)?.into_any(),
            true.into_pyobject(py)?.to_owned().into_any(),
        ];
        plan(py, spec, "BasinPlan", items)
    })
}

/// EnsemblePlan(params, noise, model=None, options=None) -> Plan: an ensemble in tiles of
/// runs.
#[pyfunction(name = "EnsemblePlan")]
#[pyo3(signature = (params, noise, model=None, options=None))]
pub fn ensemble_plan(
    py: Python<'_>,
    params: Bound<'_, PyParams>,
    noise: f64,
    model: Option<&str>,
    options: Option<Bound<'_, PyDict>>,
) -> PyResult<Plan> {
    guard(|| {
        let a = EnsembleArgs {
            noise,
            options: options.as_ref(),
            face: Face::Distributed,
        };
        let spec = ensemble_options(
            &params.borrow(),
            model,
            a,
            wobble::capability::Analysis::Ensemble,
        )?;
        let items = vec![
            params.into_any(),
            noise.into_pyobject(py)?.into_any(),
            model.into_pyobject(py)?.into_any(),
            or_none(py, options),
        ];
        plan(py, spec, "EnsemblePlan", items)
    })
}

/// FallMapPlan(params, noise, x, y, model=None, options=None) -> Plan: a fall-probability
/// map in tiles of rows.
#[pyfunction(name = "FallMapPlan")]
#[pyo3(signature = (params, noise, x, y, model=None, options=None, _checked=false))]
#[allow(clippy::too_many_arguments)]
pub fn fall_map_plan(
    py: Python<'_>,
    params: Bound<'_, PyParams>,
    noise: f64,
    x: Bound<'_, PyAny>,
    y: Bound<'_, PyAny>,
    model: Option<&str>,
    options: Option<Bound<'_, PyDict>>,
    _checked: bool,
) -> PyResult<Plan> {
    guard(|| {
        let a = EnsembleArgs {
            noise,
            options: options.as_ref(),
            face: Face::Distributed,
        };
        let spec = if _checked {
            FallMapOptions::new(
                ensemble_options(
                    &params.borrow(),
                    model,
                    a,
                    wobble::capability::Analysis::FallMap,
                )?,
                crate::args::axis("x", &x)?,
                crate::args::axis("y", &y)?,
            )
        } else {
            fall_map_options(&params.borrow(), &x, &y, model, a)?
        };
        let items = vec![
            params.into_any(),
            noise.into_pyobject(py)?.into_any(),
            x,
            y,
            model.into_pyobject(py)?.into_any(),
            or_none(py, options),
            true.into_pyobject(py)?.to_owned().into_any(),
        ];
        plan(py, spec, "FallMapPlan", items)
    })
}

/// AmplitudePlan(params, vary, start, stop, points=wobble::amplitude::SweepPoints::default().points, model=None, options=None) -> Plan:
/// an amplitude sweep in its two directions (each a continuation, so sequential).
#[pyfunction(name = "AmplitudePlan")]
#[pyo3(signature = (params, vary, start, stop, points=wobble::amplitude::SweepPoints::default().points, model=None, options=None))]
#[allow(clippy::too_many_arguments)]
pub fn amplitude_plan(
    py: Python<'_>,
    params: Bound<'_, PyParams>,
    vary: &str,
    start: f64,
    stop: f64,
    #[pyo3(from_py_with = crate::args::points)] points: usize,
    model: Option<&str>,
    options: Option<Bound<'_, PyDict>>,
) -> PyResult<Plan> {
    guard(|| {
        let spec = amplitude_options(
            &params.borrow(),
            vary,
            start,
            stop,
            points,
            model,
            options.as_ref(),
            Face::Distributed,
        )?;
        let items: Vec<Bound<'_, PyAny>> = vec![
            params.into_any(),
            vary.into_pyobject(py)?.into_any(),
            start.into_pyobject(py)?.into_any(),
            stop.into_pyobject(py)?.into_any(),
            points.into_pyobject(py)?.into_any(),
            model.into_pyobject(py)?.into_any(),
            or_none(py, options),
        ];
        plan(py, spec, "AmplitudePlan", items)
    })
}
