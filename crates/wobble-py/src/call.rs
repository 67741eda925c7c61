//! The prologue the package's analyses share: the model and the two axes of a grid from
//! the Python arguments, the thread count, and the long call itself (the GIL released, a
//! watched worker thread, progress, Ctrl-C) or a tile (the GIL released, no watcher), each
//! with its error mapped to the package's exceptions. The local calls (`grids`, `noise`,
//! `design`) and the tiles of `plans` go through here, so they check and word the same
//! input the same way.

use crate::args::axis;
use crate::errors::ParamError;
use crate::interrupt::{run_watched, Control};
use crate::params::PyParams;
use pyo3::prelude::*;
use wobble::sweep::SweepAxis;
use wobble::ModelKind;

/// The model (`model`, else the parameters' own) and the axes `x`, `y` of a grid, each
/// a `(KEY, MIN, MAX, POINTS)` tuple or the CLI's `"KEY:MIN:MAX:POINTS"`.
pub fn grid_axes(
    params: &PyParams,
    model: Option<&str>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
) -> PyResult<(ModelKind, SweepAxis, SweepAxis)> {
    let kind = params.model_or(model)?;
    Ok((kind, axis("x", x)?, axis("y", y)?))
}

/// `threads` as given, refusing 0 (None: all cores).
pub fn threads(threads: Option<usize>) -> PyResult<Option<usize>> {
    if threads == Some(0) {
        return Err(ParamError::new_err("threads = 0: need at least 1 thread"));
    }
    Ok(threads)
}

/// A long call: `work` on a worker thread with the GIL released, `progress(done, total)`
/// and Python's signal handlers every 50 ms ([`run_watched`]: Ctrl-C raises
/// `KeyboardInterrupt` at once and stops the worker at its next [`Control::tick`]); the
/// library's error through `err`.
pub fn long<T: Send + 'static, E: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
    err: impl FnOnce(E) -> PyErr,
    work: impl FnOnce(Control) -> Result<T, E> + Send + 'static,
) -> PyResult<T> {
    run_watched(py, progress, total, work)?.map_err(err)
}

/// [`long`] with the control `ctl` made beforehand ([`crate::interrupt::run_watched_by`]).
pub fn long_by<T: Send + 'static, E: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
    ctl: Control,
    err: impl FnOnce(E) -> PyErr,
    work: impl FnOnce(Control) -> Result<T, E> + Send + 'static,
) -> PyResult<T> {
    crate::interrupt::run_watched_by(py, progress, total, ctl, work)?.map_err(err)
}

/// A tile: `work` with the GIL released on this thread (a Dask task: no watcher, the
/// worker process handles signals), the library's error through `err`.
pub fn tile<T: Send, E: Send>(
    py: Python<'_>,
    err: impl FnOnce(E) -> PyErr,
    work: impl FnOnce() -> Result<T, E> + Send,
) -> PyResult<T> {
    py.detach(work).map_err(err)
}
