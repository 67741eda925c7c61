//! Whole-number arguments (`max_steps`, `points`, `threads`, …) read with their name.
//!
//! PyO3 converts a `usize` argument itself, and its refusal of `-1` or `2**64` is an
//! `OverflowError` naming nothing ("can't convert negative int to unsigned"). Every
//! whole-number argument of a function or method therefore goes through one of the
//! extractors below (`#[pyo3(from_py_with = args::max_steps)]`), which refuse anything
//! but a whole number of the type's range with [`ParamError`]: the argument's name, the
//! value as given (shortened) and what is allowed. The ranges the analyses allow (at
//! most 10⁷ samples, …) are the library's own checks, after this.

use crate::errors::ParamError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt, PyString, PyTuple};
use wobble::sweep::SweepAxis;

/// The value's `repr`, shortened, for a message.
fn shown(ob: &Bound<'_, PyAny>) -> String {
    ob.repr()
        .map(|r| wobble::fmt::echo(&r.to_string_lossy()))
        .unwrap_or_else(|_| "?".into())
}

/// `ob` as a whole number of type `T` (0 to `T::MAX` for the unsigned types used here),
/// refused with `name` otherwise: a bool, a float (also `2.0`: a count is no
/// measurement), a string, or a number outside the range.
pub fn whole<T>(ob: &Bound<'_, PyAny>, name: &str) -> PyResult<T>
where
    T: TryFrom<u128> + Bounded,
{
    let refuse = || {
        ParamError::new_err(format!(
            "{name} = {}: must be a whole number from 0 to {}",
            shown(ob),
            T::MAX_TEXT
        ))
    };
    // numpy's integers are no `int` but have `__index__`, as `range()` takes them
    let is_int = ob.is_instance_of::<PyInt>() || ob.hasattr("__index__").unwrap_or(false);
    if ob.is_instance_of::<PyBool>() || !is_int {
        return Err(refuse());
    }
    let v: u128 = ob.extract().map_err(|_| refuse())?;
    T::try_from(v).map_err(|_| refuse())
}

/// `ob` as [`whole`], `None` as `None`.
pub fn whole_or_none<T>(ob: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<T>>
where
    T: TryFrom<u128> + Bounded,
{
    if ob.is_none() {
        return Ok(None);
    }
    whole(ob, name).map(Some)
}

/// The largest value of a whole-number type, as a message prints it.
pub trait Bounded {
    /// `MAX`, in digits.
    const MAX_TEXT: &'static str;
}

impl Bounded for usize {
    const MAX_TEXT: &'static str = if usize::BITS == 64 {
        "18446744073709551615"
    } else {
        "4294967295"
    };
}

impl Bounded for u64 {
    const MAX_TEXT: &'static str = "18446744073709551615";
}

/// One extractor per argument name: `fn max_steps(ob) -> PyResult<usize>`.
macro_rules! named {
    ($($f:ident: $t:ty),* $(,)?) => {$(
        #[doc = concat!("The argument `", stringify!($f), "` ([`whole`]).")]
        pub fn $f(ob: &Bound<'_, PyAny>) -> PyResult<$t> {
            whole(ob, stringify!($f))
        }
    )*};
}

/// One extractor per optional argument name (None allowed).
macro_rules! named_or_none {
    ($($f:ident: $t:ty),* $(,)?) => {$(
        #[doc = concat!("The argument `", stringify!($f), "` ([`whole_or_none`]).")]
        pub fn $f(ob: &Bound<'_, PyAny>) -> PyResult<Option<$t>> {
            whole_or_none(ob, stringify!($f))
        }
    )*};
}

named!(
    points: usize,
    max_points: usize,
    start: usize,
    end: usize,
);

named_or_none!(threads: usize);

/// An axis from `("P", 0, 100, 400)` or the CLI's `"P:0:100:400"`.
pub fn axis(name: &str, a: &Bound<'_, PyAny>) -> PyResult<SweepAxis> {
    if a.is_instance_of::<PyString>() {
        let s: String = a.extract()?;
        return SweepAxis::parse(&s).map_err(|e| ParamError::new_err(format!("{name}: {e}")));
    }
    let bad = || {
        ParamError::new_err(format!(
            "{name}: expected (KEY, MIN, MAX, POINTS), e.g. (\"P\", 0, 100, 400), or \"P:0:100:400\""
        ))
    };
    let t = a.cast::<PyTuple>().map_err(|_| bad())?;
    if t.len() != 4 {
        return Err(bad());
    }
    let key: String = t.get_item(0)?.extract().map_err(|_| bad())?;
    let min: f64 = t.get_item(1)?.extract().map_err(|_| bad())?;
    let max: f64 = t.get_item(2)?.extract().map_err(|_| bad())?;
    let points: usize = whole(&t.get_item(3)?, &format!("{name}: POINTS"))?;
    SweepAxis::new(&key, min, max, points).map_err(|e| ParamError::new_err(format!("{name}: {e}")))
}
