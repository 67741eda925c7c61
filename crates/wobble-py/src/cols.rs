//! Columns: a tile's results as a dict of 1-D numpy arrays (one per field, exact: floats as
//! float64, options as a value plus a bool mask), what `wobble.distributed` moves between
//! processes and writes to its checkpoint files; and back.

use crate::errors::ParamError;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Builds a dict of columns.
pub struct Cols<'py> {
    pub d: Bound<'py, PyDict>,
}

impl<'py> Cols<'py> {
    pub fn new(py: Python<'py>) -> Self {
        Cols { d: PyDict::new(py) }
    }
    pub fn put<T: numpy::Element>(&self, name: &str, v: Vec<T>) -> PyResult<()> {
        self.d.set_item(name, PyArray1::from_vec(self.d.py(), v))
    }
    /// An option as `name` (NaN where None) and `name_set` (the mask).
    pub fn put_opt(
        &self,
        name: &str,
        v: impl Iterator<Item = Option<f64>> + Clone,
    ) -> PyResult<()> {
        self.put(name, v.clone().map(|x| x.unwrap_or(f64::NAN)).collect())?;
        self.put(&format!("{name}_set"), v.map(|x| x.is_some()).collect())
    }
}

/// Column `name` of `d`, of length `n`.
pub fn get<T: numpy::Element + Copy>(
    d: &Bound<'_, PyDict>,
    name: &str,
    n: usize,
) -> PyResult<Vec<T>> {
    let a = d
        .get_item(name)?
        .ok_or_else(|| ParamError::new_err(format!("tile columns: `{name}` is missing")))?;
    // arrays that crossed a process (pickle protocol 5 buffers) may be unaligned: take an
    // aligned, contiguous copy where needed, as numpy's own `require` does
    let a = d
        .py()
        .import("numpy")?
        .call_method1("require", (a, d.py().None(), "CA"))?;
    let a: PyReadonlyArray1<'_, T> = a.extract().map_err(|_| {
        ParamError::new_err(format!(
            "tile columns: `{name}` must be a 1-D array of {}",
            std::any::type_name::<T>()
        ))
    })?;
    let v = a.as_array().to_vec();
    if v.len() != n {
        return Err(ParamError::new_err(format!(
            "tile columns: `{name}` has {} values, expected {n}",
            v.len()
        )));
    }
    Ok(v)
}

/// An option column written by [`Cols::put_opt`].
pub fn get_opt(d: &Bound<'_, PyDict>, name: &str, n: usize) -> PyResult<Vec<Option<f64>>> {
    let v: Vec<f64> = get(d, name, n)?;
    let m: Vec<bool> = get(d, &format!("{name}_set"), n)?;
    Ok(v.into_iter().zip(m).map(|(x, s)| s.then_some(x)).collect())
}

/// A code outside its table.
pub fn bad_code(name: &str, code: i8) -> PyErr {
    ParamError::new_err(format!(
        "tile columns: `{name}` has the unknown code {code}"
    ))
}
