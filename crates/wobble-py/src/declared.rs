//! Python's keyword options made from the library's declarations ([`wobble::options`]):
//! a dict of the keywords a call was given becomes the option struct, each value checked
//! by its declaration (the CLI's words), an option the face does not offer refused with
//! the reason. The Python layer builds the signatures (`inspect.signature`) and the
//! docstrings from [`declarations_json`], so no default is typed in Python either.

use crate::errors::ParamError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use wobble::options::{apply_given, declaration, unknown, Decl, Declared, Face, Kind, Value};

/// The option struct from the keywords given (`None`: all defaults), for face `face`.
pub fn options_from<T: Declared>(kw: Option<&Bound<'_, PyDict>>, face: Face) -> PyResult<T> {
    let mut opts = T::default();
    let Some(kw) = kw else { return Ok(opts) };
    let mut given: Vec<(&'static str, Value)> = Vec::new();
    for (k, v) in kw.iter() {
        let key: String = k.extract().map_err(|_| {
            ParamError::new_err(format!("{}: option names must be strings", T::ANALYSIS))
        })?;
        let Some(d) = declaration::<T>(&key) else {
            return Err(ParamError::new_err(unknown::<T>(&key).to_string()));
        };
        if let Some(why) = d.omitted_on(face) {
            let others: Vec<&str> = Face::ALL
                .into_iter()
                .filter(|f| d.offered_on(*f))
                .map(Face::name)
                .collect();
            let offered = if others.is_empty() {
                "the library's option struct only".to_string()
            } else {
                others.join(", ")
            };
            return Err(ParamError::new_err(format!(
                "{}: {key} is not offered by {}: {why} (offered by: {offered})",
                T::ANALYSIS,
                face.name()
            )));
        }
        given.push((d.key, value_of(d, &v)?));
    }
    apply_given(&mut opts, &given).map_err(|e| ParamError::new_err(e.to_string()))?;
    Ok(opts)
}

fn value_of<T: Declared>(d: &'static Decl<T>, v: &Bound<'_, PyAny>) -> PyResult<Value> {
    let wrong = |what: &str| {
        let shown = v
            .repr()
            .map(|r| wobble::fmt::echo(&r.to_string_lossy()))
            .unwrap_or_else(|_| "?".into());
        ParamError::new_err(format!(
            "{}: {} = {shown}: expected {what}; allowed: {}",
            T::ANALYSIS,
            d.key,
            d.allowed()
        ))
    };
    if v.is_none() {
        return if d.unset.is_some() {
            Ok(Value::Unset)
        } else {
            Err(wrong(d.kind.type_name()))
        };
    }
    let value = match d.kind {
        Kind::Real { .. } => {
            if v.is_instance_of::<PyBool>() || v.is_instance_of::<PyString>() {
                return Err(wrong("a number"));
            }
            Value::Real(v.extract::<f64>().map_err(|_| wrong("a number"))?)
        }
        Kind::Count { .. } => {
            if v.is_instance_of::<PyBool>() || v.is_instance_of::<PyFloat>() {
                return Err(wrong("a whole number"));
            }
            if !v.is_instance_of::<PyInt>() && v.call_method0("__index__").is_err() {
                return Err(wrong("a whole number"));
            }
            match v.extract::<u64>() {
                Ok(n) => Value::Count(n),
                Err(_) => return Err(wrong("a whole number ≥ 0 that fits 64 bits")),
            }
        }
        Kind::Choice(names) => {
            let s: String = v.extract().map_err(|_| wrong("a string"))?;
            match names.iter().find(|n| **n == s) {
                Some(n) => Value::Choice(n),
                None => return Err(wrong(&format!("one of {}", names.join(", ")))),
            }
        }
        Kind::Flag => {
            if !v.is_instance_of::<PyBool>() {
                return Err(wrong("True or False"));
            }
            Value::Flag(v.extract::<bool>()?)
        }
        Kind::Range { .. } => {
            // "MIN:MAX:POINTS" as on the command line, or a (min, max, points) triple
            if let Ok(text) = v.extract::<String>() {
                return d
                    .parse(&text)
                    .map_err(|e| ParamError::new_err(e.to_string()));
            }
            let triple: (f64, f64, u64) = v
                .extract()
                .map_err(|_| wrong("\"MIN:MAX:POINTS\" or a (min, max, points) tuple"))?;
            Value::Range {
                min: triple.0,
                max: triple.1,
                points: triple.2,
            }
        }
    };
    d.check(&value)
        .map_err(|e| ParamError::new_err(e.to_string()))?;
    Ok(value)
}

/// declarations_json() -> str: every analysis's declared options as JSON, by analysis:
/// key, type, default, unit, doc, allowed, choices, min/max, unset meaning, and the faces
/// that leave an option out (`omitted`: face → why).
#[pyfunction]
pub fn declarations_json() -> String {
    wobble::options::all_json().to_string()
}

/// capabilities_json() -> str: which analysis takes which model variant (true, or the
/// reason it is refused) and which face offers it (`wobble::capability::to_json`).
#[pyfunction]
pub fn capabilities_json() -> String {
    wobble::capability::to_json().to_string()
}
