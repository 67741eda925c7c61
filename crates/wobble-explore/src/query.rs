//! Request parameters: `case=E.1&model=delayed-pd&V=3&P=50&…`, resolved exactly as the
//! command line resolves `--case`, `--model` and `--set KEY=VALUE`: the case first, then
//! every parameter override (through [`wobble::Params::apply_override`]), then one
//! validation pass ([`wobble::Params::validate`]). No file-system path is accepted.

use crate::error::ApiError;
use std::collections::BTreeMap;
use wobble::cases::{self, Case};
use wobble::{ModelKind, Params};

/// Validated parameters with the model and the case they came from.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The parameters.
    pub params: Params,
    /// The model (the case's model, else `delayed-pd`, unless `model=` says otherwise).
    pub model: ModelKind,
    /// The built-in case, if `case=` was given.
    pub case: Option<Case>,
    /// The parameter keys given explicitly.
    pub explicit: Vec<String>,
    /// The endpoint's own options (the `extra` keys the endpoint accepts), by key.
    pub options: BTreeMap<String, String>,
}

impl Resolved {
    /// A delay given explicitly to a model without one is an error, as on the command line.
    pub fn reject_delay_without_model(&self) -> Result<(), ApiError> {
        if !self.model.is_delayed()
            && self.params.tau != 0.0
            && self.explicit.iter().any(|k| k == "tau")
        {
            return Err(ApiError::BadRequest(format!(
                "tau = {}: the model `{}` has no delay; use model=delayed-pd, or leave tau out",
                self.params.tau, self.model
            )));
        }
        Ok(())
    }

    /// An endpoint option parsed as a number, or `default` when absent.
    pub fn number(&self, key: &str, default: f64) -> Result<f64, ApiError> {
        match self.options.get(key) {
            None => Ok(default),
            Some(v) => match wobble::params::parse_number(v) {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(ApiError::BadRequest(format!(
                    "{key} = `{}`: expected a finite number",
                    wobble::fmt::echo(v)
                ))),
            },
        }
    }

    /// An endpoint option parsed as a switch (`true`/`false`, `1`/`0`), or `default` when
    /// absent.
    pub fn switch(&self, key: &str, default: bool) -> Result<bool, ApiError> {
        match self.options.get(key).map(String::as_str) {
            None => Ok(default),
            Some("true" | "1") => Ok(true),
            Some("false" | "0") => Ok(false),
            Some(v) => Err(ApiError::BadRequest(format!(
                "{key} = `{}`: expected true or false",
                wobble::fmt::echo(v)
            ))),
        }
    }

    /// An endpoint option parsed as a whole number ≥ 0, or `default` when absent.
    pub fn count(&self, key: &str, default: usize) -> Result<usize, ApiError> {
        match self.options.get(key) {
            None => Ok(default),
            Some(v) => v.trim().parse::<usize>().map_err(|_| {
                ApiError::BadRequest(format!(
                    "{key} = `{}`: expected a whole number ≥ 0",
                    wobble::fmt::echo(v)
                ))
            }),
        }
    }
}

/// The parameter a query key names: its canonical key for a parameter and its aliases
/// (`tau` and `τ`, `sigma`, `σ` and `initial.sigma`), else the key itself.
fn meaning(key: &str) -> &str {
    wobble::params::canonical_key(key).unwrap_or(key)
}

/// Split a raw query string into decoded `(key, value)` pairs; a key given twice is an
/// error (the command line's later-wins rule would hide a typo in a URL), also under two
/// spellings of one parameter (`tau=0.3&%CF%84=0.4`: τ is an alias of tau), and the
/// message names both.
pub fn pairs(raw: Option<&str>) -> Result<Vec<(String, String)>, ApiError> {
    let raw = raw.unwrap_or("");
    let mut out: Vec<(String, String)> = Vec::new();
    for (k, v) in form_urlencoded::parse(raw.as_bytes()) {
        let (k, v) = (k.trim().to_string(), v.trim().to_string());
        if k.is_empty() {
            return Err(ApiError::BadRequest(format!(
                "a query parameter without a name (`={}`)",
                wobble::fmt::echo(&v)
            )));
        }
        if let Some((first, _)) = out.iter().find(|(a, _)| meaning(a) == meaning(&k)) {
            let (echo, e) = (wobble::fmt::echo(first), wobble::fmt::echo(&k));
            return Err(ApiError::BadRequest(if *first == k {
                format!("query parameter `{e}` given twice")
            } else {
                format!(
                    "query parameters `{echo}` and `{e}` name the same parameter `{}`: give it once",
                    meaning(first)
                )
            }));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// Resolve parameters from query pairs. `extra` are the endpoint's own option keys
/// (e.g. `x`, `y` for a chart); every other key except `case` and `model` must be a
/// parameter.
pub fn resolve(pairs: &[(String, String)], extra: &[&str]) -> Result<Resolved, ApiError> {
    let get = |key: &str| {
        pairs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    };
    let bad = |e: &dyn std::fmt::Display| ApiError::BadRequest(e.to_string());
    let case = match get("case") {
        Some(name) => Some(cases::get(name).map_err(|e| bad(&e))?),
        None => None,
    };
    let mut params = case.as_ref().map(|c| c.params).unwrap_or_default();
    let mut explicit = Vec::new();
    let mut options = BTreeMap::new();
    for (k, v) in pairs {
        if k == "case" || k == "model" {
            continue;
        }
        if extra.contains(&k.as_str()) {
            options.insert(k.clone(), v.clone());
            continue;
        }
        if k.contains('=') {
            return Err(ApiError::BadRequest(format!(
                "unknown parameter `{}`",
                wobble::fmt::echo(k)
            )));
        }
        params
            .apply_override(&format!("{k}={v}"))
            .map_err(|e| bad(&e))?;
        explicit.push(k.clone());
    }
    params.validate().map_err(|e| bad(&e))?;
    let model = match get("model") {
        Some(m) => ModelKind::parse(m).map_err(|e| bad(&e))?,
        None => case.as_ref().map_or(ModelKind::DelayedPd, |c| c.model),
    };
    Ok(Resolved {
        params,
        model,
        case,
        explicit,
        options,
    })
}
