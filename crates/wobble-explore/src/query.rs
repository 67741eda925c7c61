//! Request parameters: `case=E.1&model=delayed-pd&V=3&P=50&…`, resolved exactly as the
//! command line resolves `--case`, `--model` and `--set KEY=VALUE`: the case first, then
//! every parameter override (through [`wobble::Params::apply_override`]), then one
//! validation pass ([`wobble::Params::validate`]). No file-system path is accepted.

use crate::error::ApiError;
use std::collections::BTreeMap;

/// Validated parameters with the model and the case they came from (the library's one
/// resolver's result, [`wobble::resolve::Resolved`], which it dereferences to) and the
/// endpoint's own options.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The parameters, model, case and explicit (canonical) keys.
    pub run: wobble::resolve::Resolved,
    /// The endpoint's own options (the `extra` keys the endpoint accepts), by key.
    pub options: BTreeMap<String, String>,
}

impl std::ops::Deref for Resolved {
    type Target = wobble::resolve::Resolved;
    fn deref(&self) -> &Self::Target {
        &self.run
    }
}

impl Resolved {
    /// A delay given explicitly to a model without one is an error, as on the command line
    /// (the library's rule).
    pub fn reject_delay_without_model(&self) -> Result<(), ApiError> {
        self.run
            .reject_delay_without_model()
            .map_err(|e| ApiError::BadRequest(e.to_string()))
    }

    /// The declared options of analysis `T` (`wobble::options`) the explorer offers, from
    /// the query: the library's defaults with each option the query gives parsed and
    /// checked by its declaration (the CLI's and Python's words); an option the explorer
    /// does not offer is refused with the reason.
    pub fn declared<T: wobble::options::Declared>(&self) -> Result<T, ApiError> {
        use wobble::options::{declaration, Face};
        let mut given = Vec::new();
        for (key, text) in &self.options {
            let Some(d) = declaration::<T>(key) else {
                continue;
            };
            if let Some(why) = d.omitted_on(Face::Explorer) {
                return Err(ApiError::BadRequest(format!(
                    "{}: {key} is not offered by the explorer: {why}",
                    T::ANALYSIS
                )));
            }
            let v = d
                .parse(text)
                .map_err(|e| ApiError::BadRequest(e.to_string()))?;
            given.push((d.key, v));
        }
        let mut opts = T::default();
        wobble::options::apply_given(&mut opts, &given)
            .map_err(|e| ApiError::BadRequest(e.to_string()))?;
        Ok(opts)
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
    use wobble::resolve::{Given, Sources};
    let get = |key: &str| {
        pairs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    };
    let mut options = BTreeMap::new();
    let mut overrides = Vec::new();
    for (k, v) in pairs {
        if k == "case" || k == "model" {
            continue;
        }
        if extra.contains(&k.as_str()) {
            options.insert(k.clone(), v.clone());
            continue;
        }
        overrides.push((k.as_str(), Given::Text(v.as_str())));
    }
    let run = wobble::resolve::resolve(&Sources {
        case: get("case"),
        toml: None,
        overrides,
        model: get("model"),
    })
    .map_err(|e| ApiError::BadRequest(e.to_string()))?;
    Ok(Resolved { run, options })
}
