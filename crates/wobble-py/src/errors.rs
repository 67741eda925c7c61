//! Python exceptions, the mapping of every library error onto them, and the panic guard.
//!
//! Invalid input (parameters, options, axes, model names) is [`ParamError`], a
//! `ValueError`, with the one-line message the CLI prints after `error: `. Failures of a
//! computation on valid input are [`SimulationError`] or [`AnalysisError`]; a Rust panic is
//! caught at the boundary and becomes [`InternalError`]. All but `ParamError` derive from
//! [`WobbleError`].

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use std::fmt::Display;
use std::panic::{catch_unwind, AssertUnwindSafe};
use wobble::basin::BasinError;
use wobble::linear::StabilityError;
use wobble::orbits::OrbitError;
use wobble::simulate::SimError;

create_exception!(
    wobble,
    WobbleError,
    PyException,
    "Base class of wobble's errors on valid input (a computation that failed)."
);
create_exception!(
    wobble,
    ParamError,
    PyValueError,
    "Invalid input: a parameter, option, axis or model name; the message names the field, \
     the value and what is allowed (the same line the `wobble` CLI prints)."
);
create_exception!(
    wobble,
    SimulationError,
    WobbleError,
    "A simulation could not run or finish (singular model, integrator failure, step limit)."
);
create_exception!(
    wobble,
    AnalysisError,
    WobbleError,
    "A stability, equilibrium, orbit or basin computation failed on valid input."
);
create_exception!(
    wobble,
    InternalError,
    WobbleError,
    "A bug in wobble (a Rust panic caught at the Python boundary); please report it."
);

/// Add the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("WobbleError", py.get_type::<WobbleError>())?;
    m.add("ParamError", py.get_type::<ParamError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}

/// Invalid input.
pub fn param(e: impl Display) -> PyErr {
    ParamError::new_err(e.to_string())
}

/// A simulation error: its options are input, the rest a failed run.
pub fn sim(e: SimError) -> PyErr {
    match e {
        SimError::InvalidOption { .. }
        | SimError::Param(wobble::error::ParamError::Unsupported(_)) => param(e),
        _ => SimulationError::new_err(e.to_string()),
    }
}

/// A stability error: a missing spring is input, the rest a failed analysis.
pub fn stability(e: StabilityError) -> PyErr {
    match e {
        StabilityError::NeedsSpring { .. }
        | StabilityError::Param(wobble::error::ParamError::Unsupported(_)) => param(e),
        _ => AnalysisError::new_err(e.to_string()),
    }
}

/// A basin error: everything but a simulation's set-up is input.
pub fn basin(e: BasinError) -> PyErr {
    match e {
        BasinError::Sim(s) => sim(s),
        _ => param(e),
    }
}

/// A noise error: settings, parameters, axes and the model are input; the integrator's
/// refusal is a failed simulation.
pub fn noise(e: wobble::noise::NoiseError) -> PyErr {
    match e {
        wobble::noise::NoiseError::Solver(_) => SimulationError::new_err(e.to_string()),
        _ => param(e),
    }
}

/// An orbit error: options and parameters are input, the rest a failed analysis.
pub fn orbit(e: OrbitError) -> PyErr {
    match e {
        OrbitError::InvalidOption { .. }
        | OrbitError::UnknownParameter { .. }
        | OrbitError::Param { .. }
        | OrbitError::Params(_) => param(e),
        _ => AnalysisError::new_err(e.to_string()),
    }
}

/// The message of a panic payload.
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// A panic as a Python exception.
pub fn internal(p: &(dyn std::any::Any + Send)) -> PyErr {
    InternalError::new_err(format!(
        "internal error (a bug in wobble, please report it): {}",
        panic_message(p)
    ))
}

/// Run `f`, turning a panic into [`InternalError`] instead of unwinding into Python.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(internal(&*p)))
}
