//! Plans: an analysis cut into tiles for `wobble.distributed` (issue 14). A plan is built
//! from the local call's arguments and checks them as the local call does; `tile(start,
//! end)` computes one tile with the GIL released and returns its results as columns
//! ([`crate::cols`]); `assemble(tiles)` puts the tiles, in order, into the local call's
//! result object. Each tile is a library tile entry point (`sweep_rows`, `basin_cells`,
//! `ensemble_runs`, `fall_map_cells`, `amplitude_direction`) computing exactly those points
//! of the whole grid, so the assembled result is the local one bit for bit.
//!
//! Units: rows of the grid (sweep, basin, fall map; `unit_points` points each), runs
//! (ensemble) or directions (amplitude: 0 forward, 1 backward). `spec()` is the canonical
//! description of everything that determines the result (the checkpoint's manifest);
//! pickling keeps the constructor's arguments and skips the whole-grid check on the worker
//! (the tile checks its own points).

use crate::amplitude::{amplitude_options, direction_columns, direction_of, PyAmplitude};
use crate::call;
use crate::convert::to_py;
use crate::errors::{self, guard, ParamError};
use crate::grids::{
    basin_cells_of, basin_columns, basin_options, sweep_cells, sweep_columns, sweep_options,
    PyBasin, PyGrid,
};
use crate::noise::{
    ensemble_of, ensemble_options, fall_cells_of, fall_columns, fall_map_options, run_columns,
    runs_of, EnsembleArgs, PyEnsemble, PyFallMap,
};
use crate::params::PyParams;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde_json::{json, Value};
use wobble::amplitude::{amplitude_direction, AmplitudeOptions, AmplitudeSweep, SweepDirection};
use wobble::basin::{basin_cells, BasinMap, BasinOptions};
use wobble::noise::{ensemble_runs, fall_map_cells, EnsembleOptions, FallMap, FallMapOptions};
use wobble::options::Face;
use wobble::sweep::{sweep_rows, SweepGrid, SweepOptions};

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

fn check_range(start: usize, end: usize, units: usize, what: &str) -> PyResult<()> {
    if start >= end || end > units {
        return Err(ParamError::new_err(format!(
            "tile {start}..{end}: must be a non-empty range of {what} within 0..{units}"
        )));
    }
    Ok(())
}

fn check_threads(threads: Option<usize>) -> PyResult<()> {
    call::threads(threads).map(|_| ())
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

fn args_tuple<'py>(py: Python<'py>, items: Vec<Bound<'py, PyAny>>) -> PyResult<Py<PyTuple>> {
    Ok(PyTuple::new(py, items)?.unbind())
}

/// A stability sweep in tiles of rows.
#[pyclass(module = "wobble._wobble", name = "SweepPlan", frozen)]
pub struct SweepPlan {
    spec: SweepOptions,
    args: Py<PyTuple>,
}

#[pymethods]
impl SweepPlan {
    #[new]
    #[pyo3(signature = (params, x, y, model=None, options=None))]
    fn new(
        py: Python<'_>,
        params: Bound<'_, PyParams>,
        x: Bound<'_, PyAny>,
        y: Bound<'_, PyAny>,
        model: Option<&str>,
        options: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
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
            let o = match options {
                Some(o) => o.into_any(),
                None => py.None().into_bound(py),
            };
            Ok(SweepPlan {
                spec,
                args: args_tuple(py, vec![params.into_any(), x, y, m, o])?,
            })
        })
    }
    /// "sweep".
    #[getter]
    fn analysis(&self) -> &'static str {
        "sweep"
    }
    /// Rows of the grid.
    #[getter]
    fn units(&self) -> usize {
        self.spec.y.points
    }
    /// Points per row.
    #[getter]
    fn unit_points(&self) -> usize {
        self.spec.x.points
    }
    /// The rows `start..end` as columns verdict, abscissa (NaN where not computed),
    /// unstable (row-major).
    #[pyo3(signature = (start, end, threads=Some(1)))]
    fn tile<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::start)] start: usize,
        #[pyo3(from_py_with = crate::args::end)] end: usize,
        #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            check_range(start, end, self.units(), "rows")?;
            check_threads(threads)?;
            let cells = call::tile(py, errors::param, || {
                sweep_rows(&self.spec, start..end, threads)
            })?;
            sweep_columns(py, &cells)
        })
    }
    /// The `Grid` from all tiles in order.
    fn assemble(&self, tiles: &Bound<'_, PyAny>) -> PyResult<PyGrid> {
        guard(|| {
            let mut cells = Vec::with_capacity(self.spec.len());
            for d in tile_dicts(tiles)? {
                let n = tile_len(&d, "verdict")?;
                cells.extend(sweep_cells(&d, n)?);
            }
            if cells.len() != self.spec.len() {
                return Err(ParamError::new_err(format!(
                    "assemble: the tiles hold {} points, the grid has {}",
                    cells.len(),
                    self.spec.len()
                )));
            }
            Ok(PyGrid {
                g: SweepGrid {
                    spec: self.spec.clone(),
                    cells,
                },
            })
        })
    }
    /// Everything that determines the result, as plain data.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.spec;
        let v = json!({
            "analysis": "sweep",
            "wobble": version(),
            "model": s.model.name(),
            "params": to_value(&s.base)?,
            "x": to_value(&s.x)?,
            "y": to_value(&s.y)?,
            // a checkpoint of tiles with (or without) the abscissa is not this sweep's
            "abscissa": s.abscissa,
        });
        to_py(py, &v)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        Ok((
            py.get_type::<SweepPlan>().into_any(),
            self.args.bind(py).clone(),
        ))
    }
}

/// A safe-push map in tiles of rows.
#[pyclass(module = "wobble._wobble", name = "BasinPlan", frozen)]
pub struct BasinPlan {
    spec: BasinOptions,
    args: Py<PyTuple>,
}

#[pymethods]
impl BasinPlan {
    #[new]
    #[pyo3(signature = (params, x, y, model=None, options=None,
        max_points=wobble::basin::DEFAULT_MAX_POINTS, _checked=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        params: Bound<'_, PyParams>,
        x: Bound<'_, PyAny>,
        y: Bound<'_, PyAny>,
        model: Option<&str>,
        options: Option<Bound<'_, PyDict>>,
        #[pyo3(from_py_with = crate::args::max_points)] max_points: usize,
        _checked: bool,
    ) -> PyResult<Self> {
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
                match options {
                    Some(o) => o.into_any(),
                    None => py.None().into_bound(py),
                },
                max_points.into_pyobject(py)?.into_any(),
                true.into_pyobject(py)?.to_owned().into_any(),
            ];
            Ok(BasinPlan {
                spec,
                args: args_tuple(py, items)?,
            })
        })
    }
    /// "basin".
    #[getter]
    fn analysis(&self) -> &'static str {
        "basin"
    }
    /// Rows of the grid.
    #[getter]
    fn units(&self) -> usize {
        self.spec.y.points
    }
    /// Points per row.
    #[getter]
    fn unit_points(&self) -> usize {
        self.spec.x.points
    }
    /// The rows `start..end` as columns (every field of a basin cell, row-major).
    #[pyo3(signature = (start, end, threads=Some(1)))]
    fn tile<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::start)] start: usize,
        #[pyo3(from_py_with = crate::args::end)] end: usize,
        #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            check_range(start, end, self.units(), "rows")?;
            check_threads(threads)?;
            let nx = self.spec.x.points;
            let mut spec = self.spec.clone();
            spec.threads = threads;
            let cells = call::tile(py, errors::basin, || {
                basin_cells(&spec, start * nx..end * nx)
            })?;
            basin_columns(py, &cells)
        })
    }
    /// The `Basin` from all tiles in order.
    fn assemble(&self, tiles: &Bound<'_, PyAny>) -> PyResult<PyBasin> {
        guard(|| {
            let mut cells = Vec::with_capacity(self.spec.len());
            for d in tile_dicts(tiles)? {
                let n = tile_len(&d, "status")?;
                cells.extend(basin_cells_of(&d, n)?);
            }
            let m = BasinMap::from_cells(self.spec.clone(), cells).map_err(errors::basin)?;
            Ok(PyBasin { m })
        })
    }
    /// Everything that determines the result, as plain data.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.spec;
        let v = json!({
            "analysis": "basin",
            "wobble": version(),
            "model": s.model.name(),
            "params": to_value(&s.base)?,
            "x": to_value(&s.x)?,
            "y": to_value(&s.y)?,
            "push": to_value(&s.push)?,
        });
        to_py(py, &v)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        Ok((
            py.get_type::<BasinPlan>().into_any(),
            self.args.bind(py).clone(),
        ))
    }
}

/// An ensemble in tiles of runs.
#[pyclass(module = "wobble._wobble", name = "EnsemblePlan", frozen)]
pub struct EnsemblePlan {
    spec: EnsembleOptions,
    args: Py<PyTuple>,
}

#[pymethods]
impl EnsemblePlan {
    #[new]
    #[pyo3(signature = (params, noise, model=None, options=None))]
    fn new(
        py: Python<'_>,
        params: Bound<'_, PyParams>,
        noise: f64,
        model: Option<&str>,
        options: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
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
                match options {
                    Some(o) => o.into_any(),
                    None => py.None().into_bound(py),
                },
            ];
            Ok(EnsemblePlan {
                spec,
                args: args_tuple(py, items)?,
            })
        })
    }
    /// "ensemble".
    #[getter]
    fn analysis(&self) -> &'static str {
        "ensemble"
    }
    /// Runs.
    #[getter]
    fn units(&self) -> usize {
        self.spec.runs
    }
    /// 1 (a unit is one run).
    #[getter]
    fn unit_points(&self) -> usize {
        1
    }
    /// The runs `start..end` as columns (every field of a run summary).
    #[pyo3(signature = (start, end, threads=Some(1)))]
    fn tile<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::start)] start: usize,
        #[pyo3(from_py_with = crate::args::end)] end: usize,
        #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            check_range(start, end, self.units(), "runs")?;
            check_threads(threads)?;
            let mut spec = self.spec.clone();
            spec.threads = threads;
            let runs = call::tile(py, errors::noise, || ensemble_runs(&spec, start..end))?;
            run_columns(py, &runs)
        })
    }
    /// The `Ensemble` from all tiles in order.
    fn assemble(&self, tiles: &Bound<'_, PyAny>) -> PyResult<PyEnsemble> {
        guard(|| {
            let mut runs = Vec::with_capacity(self.spec.runs);
            for d in tile_dicts(tiles)? {
                let n = tile_len(&d, "steps")?;
                runs.extend(runs_of(&d, n)?);
            }
            ensemble_of(&self.spec, &runs)
        })
    }
    /// Everything that determines the result, as plain data.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = json!({
            "analysis": "ensemble",
            "wobble": version(),
            "ensemble": ensemble_value(&self.spec)?,
        });
        to_py(py, &v)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        Ok((
            py.get_type::<EnsemblePlan>().into_any(),
            self.args.bind(py).clone(),
        ))
    }
}

/// A fall-probability map in tiles of rows.
#[pyclass(module = "wobble._wobble", name = "FallMapPlan", frozen)]
pub struct FallMapPlan {
    spec: FallMapOptions,
    args: Py<PyTuple>,
}

#[pymethods]
impl FallMapPlan {
    #[new]
    #[pyo3(signature = (params, noise, x, y, model=None, options=None, _checked=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        params: Bound<'_, PyParams>,
        noise: f64,
        x: Bound<'_, PyAny>,
        y: Bound<'_, PyAny>,
        model: Option<&str>,
        options: Option<Bound<'_, PyDict>>,
        _checked: bool,
    ) -> PyResult<Self> {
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
                match options {
                    Some(o) => o.into_any(),
                    None => py.None().into_bound(py),
                },
                true.into_pyobject(py)?.to_owned().into_any(),
            ];
            Ok(FallMapPlan {
                spec,
                args: args_tuple(py, items)?,
            })
        })
    }
    /// "fall_map".
    #[getter]
    fn analysis(&self) -> &'static str {
        "fall_map"
    }
    /// Rows of the map.
    #[getter]
    fn units(&self) -> usize {
        self.spec.y.points
    }
    /// Points per row.
    #[getter]
    fn unit_points(&self) -> usize {
        self.spec.x.points
    }
    /// The rows `start..end` as columns (every field of a fall-map cell, row-major).
    #[pyo3(signature = (start, end, threads=Some(1)))]
    fn tile<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::start)] start: usize,
        #[pyo3(from_py_with = crate::args::end)] end: usize,
        #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            check_range(start, end, self.units(), "rows")?;
            check_threads(threads)?;
            let nx = self.spec.x.points;
            let mut spec = self.spec.clone();
            spec.ensemble.threads = threads;
            let cells = call::tile(py, errors::noise, || {
                fall_map_cells(&spec, start * nx..end * nx)
            })?;
            fall_columns(py, &cells)
        })
    }
    /// The `FallMap` from all tiles in order.
    fn assemble(&self, tiles: &Bound<'_, PyAny>) -> PyResult<PyFallMap> {
        guard(|| {
            let mut cells = Vec::with_capacity(self.spec.len());
            for d in tile_dicts(tiles)? {
                let n = tile_len(&d, "steps")?;
                cells.extend(fall_cells_of(&d, n)?);
            }
            if cells.len() != self.spec.len() {
                return Err(ParamError::new_err(format!(
                    "assemble: the tiles hold {} points, the map has {}",
                    cells.len(),
                    self.spec.len()
                )));
            }
            Ok(PyFallMap {
                m: FallMap {
                    spec: self.spec.clone(),
                    cells,
                },
            })
        })
    }
    /// Everything that determines the result, as plain data.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = json!({
            "analysis": "fall_map",
            "wobble": version(),
            "ensemble": ensemble_value(&self.spec.ensemble)?,
            "x": to_value(&self.spec.x)?,
            "y": to_value(&self.spec.y)?,
        });
        to_py(py, &v)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        Ok((
            py.get_type::<FallMapPlan>().into_any(),
            self.args.bind(py).clone(),
        ))
    }
}

/// An amplitude sweep in its two directions (each a continuation, so sequential).
#[pyclass(module = "wobble._wobble", name = "AmplitudePlan", frozen)]
pub struct AmplitudePlan {
    spec: AmplitudeOptions,
    args: Py<PyTuple>,
}

#[pymethods]
impl AmplitudePlan {
    #[new]
    #[pyo3(signature = (params, vary, start, stop, points=60, model=None, options=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        params: Bound<'_, PyParams>,
        vary: &str,
        start: f64,
        stop: f64,
        #[pyo3(from_py_with = crate::args::points)] points: usize,
        model: Option<&str>,
        options: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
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
                match options {
                    Some(o) => o.into_any(),
                    None => py.None().into_bound(py),
                },
            ];
            Ok(AmplitudePlan {
                spec,
                args: args_tuple(py, items)?,
            })
        })
    }
    /// "amplitude".
    #[getter]
    fn analysis(&self) -> &'static str {
        "amplitude"
    }
    /// 2: the forward (0) and the backward (1) direction.
    #[getter]
    fn units(&self) -> usize {
        2
    }
    /// Values per direction.
    #[getter]
    fn unit_points(&self) -> usize {
        self.spec.axis.points
    }
    /// Direction `start` (with `end = start + 1`) as columns. `threads` is accepted for a
    /// uniform call; a direction is sequential.
    #[pyo3(signature = (start, end, threads=Some(1)))]
    fn tile<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::args::start)] start: usize,
        #[pyo3(from_py_with = crate::args::end)] end: usize,
        #[pyo3(from_py_with = crate::args::threads)] threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            check_threads(threads)?;
            if end != start + 1 || start > 1 {
                return Err(ParamError::new_err(format!(
                    "tile {start}..{end}: an amplitude tile is one direction, 0..1 (forward) or 1..2 (backward)"
                )));
            }
            let dir = if start == 0 {
                SweepDirection::Forward
            } else {
                SweepDirection::Backward
            };
            let r = call::tile(py, errors::basin, || {
                amplitude_direction(&self.spec, dir, &|| {})
            })?;
            direction_columns(py, &r)
        })
    }
    /// The `Amplitude` from the forward and the backward tile.
    fn assemble(&self, tiles: &Bound<'_, PyAny>) -> PyResult<PyAmplitude> {
        guard(|| {
            let t = tile_dicts(tiles)?;
            if t.len() != 2 {
                return Err(ParamError::new_err(format!(
                    "assemble: an amplitude sweep has 2 tiles (forward, backward), found {}",
                    t.len()
                )));
            }
            let f = direction_of(&t[0])?;
            let b = direction_of(&t[1])?;
            let s =
                AmplitudeSweep::from_directions(self.spec.clone(), f, b).map_err(errors::basin)?;
            Ok(PyAmplitude { s })
        })
    }
    /// Everything that determines the result, as plain data.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.spec;
        let v = json!({
            "analysis": "amplitude",
            "wobble": version(),
            "model": s.model.name(),
            "params": to_value(&s.base)?,
            "axis": to_value(&s.axis)?,
            "settle": to_value(&s.settle)?,
        });
        to_py(py, &v)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        Ok((
            py.get_type::<AmplitudePlan>().into_any(),
            self.args.bind(py).clone(),
        ))
    }
}
