//! The native module `wobble._wobble` of the Python package `wobble` (PyO3, abi3 for
//! CPython ≥ 3.9): the analyses of the `wobble` crate with numpy arrays in and out.
//! The Python layer (`python/wobble/__init__.py`) adds progress bars, pandas/xarray
//! conversions and the documentation `help()` shows.
//!
//! Long calls (simulate, sweep, basin, orbits) release the GIL and run on a worker thread
//! (rayon inside); the calling thread wakes every 50 ms to run Python's signal handlers,
//! so Ctrl-C raises `KeyboardInterrupt` at once ([`interrupt`]).

mod convert;
mod errors;
mod grids;
mod interrupt;
mod nonlinear;
mod params;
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
    m.add_class::<grids::PyGrid>()?;
    m.add_class::<grids::PyBasin>()?;
    m.add_class::<nonlinear::PyOrbits>()?;
    m.add_function(wrap_pyfunction!(stability::stability, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(grids::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(grids::basin, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(nonlinear::orbits, m)?)?;
    Ok(())
}
