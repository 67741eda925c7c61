//! The native module `wobble._wobble` of the Python package `wobble` (PyO3, abi3 for
//! CPython ≥ 3.9): the analyses of the `wobble` crate with numpy arrays in and out.
//! The Python layer (`python/wobble/__init__.py`) adds progress bars, pandas/xarray
//! conversions and the documentation `help()` shows.
//!
//! `plans` cuts sweep, basin, amplitude, ensemble and fall map into tiles for
//! `wobble.distributed` (Dask).
//!
//! Long calls (simulate, sweep, basin, amplitude, ensemble, fall map, orbits, design chart) release the GIL and run on a worker thread
//! (rayon inside); the calling thread wakes every 50 ms to run Python's signal handlers,
//! so Ctrl-C raises `KeyboardInterrupt` at once (the `interrupt` module).

mod amplitude;
mod args;
mod call;
mod cols;
mod controller;
mod convert;
mod declared;
mod design;
mod errors;
mod grids;
mod interrupt;
mod noise;
mod nonlinear;
mod params;
mod plans;
mod sim;
mod stability;

use pyo3::prelude::*;

#[pymodule]
fn _wobble(m: &Bound<'_, PyModule>) -> PyResult<()> {
    interrupt::install_panic_hook();
    m.add("__version__", wobble::sweep::VERSION)?;
    m.add("VERDICT_NAMES", grids::VERDICT_NAMES.to_vec())?;
    m.add("STATUS_NAMES", grids::STATUS_NAMES.to_vec())?;
    m.add("CASES", wobble::cases::names())?;
    errors::register(m)?;
    m.add_class::<params::PyParams>()?;
    m.add_class::<stability::PyStability>()?;
    m.add_class::<sim::PySimulation>()?;
    m.add_class::<controller::PyController>()?;
    m.add_class::<grids::PyGrid>()?;
    m.add_class::<grids::PyBasin>()?;
    m.add_class::<nonlinear::PyOrbits>()?;
    m.add_class::<amplitude::PyAmplitude>()?;
    m.add_class::<noise::PyEnsemble>()?;
    m.add_class::<noise::PyFallMap>()?;
    m.add_class::<design::PyDesignChart>()?;
    m.add_class::<plans::Plan>()?;
    m.add_function(wrap_pyfunction!(plans::sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(plans::basin_plan, m)?)?;
    m.add_function(wrap_pyfunction!(plans::ensemble_plan, m)?)?;
    m.add_function(wrap_pyfunction!(plans::fall_map_plan, m)?)?;
    m.add_function(wrap_pyfunction!(plans::amplitude_plan, m)?)?;
    m.add("STEADY_NAMES", amplitude::STEADY_NAMES.to_vec())?;
    m.add("DEFAULT_MAX_POINTS", wobble::basin::DEFAULT_MAX_POINTS)?;
    m.add_function(wrap_pyfunction!(declared::declarations_json, m)?)?;
    m.add_function(wrap_pyfunction!(declared::capabilities_json, m)?)?;
    m.add_function(wrap_pyfunction!(stability::stability, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(grids::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(grids::basin, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::orbits, m)?)?;
    m.add_function(wrap_pyfunction!(amplitude::amplitude, m)?)?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_function(wrap_pyfunction!(design::design_chart, m)?)?;
    m.add_function(wrap_pyfunction!(design::hopf, m)?)?;
    m.add_function(wrap_pyfunction!(noise::ensemble, m)?)?;
    m.add_function(wrap_pyfunction!(noise::fall_map, m)?)?;
    Ok(())
}
