//! The one parameter resolver of every face: where the parameters of a run come from, in
//! the order they apply, validated once, with the model they are for.
//!
//! The order is the command line's: the defaults (Table 2.1), a built-in case
//! ([`crate::cases`]), a TOML document ([`Params::apply_toml`]), the overrides
//! (`--set KEY=VALUE`, Python keywords, query-string pairs; each key once under any of
//! its names, [`crate::params::check_distinct`]), then one [`Params::validate`]. The model
//! is the one asked for, else the case's, else the delayed PD skater. The keys given
//! explicitly are recorded by their canonical name (`τ` → `tau`, `sigma` →
//! `initial.sigma`), so a rule that asks whether τ was given sees it under any alias.
//!
//! ```
//! use wobble::resolve::{resolve, Given, Sources};
//! let r = resolve(&Sources {
//!     case: Some("E.1"),
//!     overrides: vec![("τ", Given::Number(0.3))],
//!     ..Sources::default()
//! })?;
//! assert_eq!(r.params.tau, 0.3);
//! assert_eq!(r.explicit, ["tau"]);
//! assert_eq!(r.model, wobble::ModelKind::DelayedPd);
//! # Ok::<(), wobble::resolve::ResolveError>(())
//! ```

use crate::cases::{self, Case};
use crate::error::ParamError;
use crate::model::ModelKind;
use crate::params::{canonical_key, check_distinct, Params};

/// A value an override gives: text (`"3.5"`, `"pi/3"`, `"sinh"`) as on the command line,
/// or a number a face already holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Given<'a> {
    /// Text, parsed as `--set KEY=TEXT` is.
    Text(&'a str),
    /// A number, set as it is.
    Number(f64),
}

/// The sources of one run's parameters (all optional; the defaults are Table 2.1's).
#[derive(Debug, Clone, Default)]
pub struct Sources<'a> {
    /// A built-in case by name (`E.1`, case-insensitive).
    pub case: Option<&'a str>,
    /// A TOML document (the text of `--params FILE`).
    pub toml: Option<&'a str>,
    /// Overrides `(key, value)` in the order given; each key at most once.
    pub overrides: Vec<(&'a str, Given<'a>)>,
    /// The model by name (`delayed-pd`, …).
    pub model: Option<&'a str>,
}

/// Which source a refusal comes from (a face adds its own words: the file's path, the
/// flag).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The case name.
    Case,
    /// The TOML document.
    Toml,
    /// An override.
    Override,
    /// The validation of the parameters as a whole.
    Validation,
    /// The model name.
    Model,
}

/// Why the parameters could not be resolved: the source and the parameter error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct ResolveError {
    /// The source refused.
    pub source_kind: Source,
    /// What is wrong, naming the field and what is allowed.
    pub error: ParamError,
}

/// Validated parameters, their model, the case they came from and the keys given.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The parameters, validated.
    pub params: Params,
    /// The model.
    pub model: ModelKind,
    /// The built-in case, if one was named.
    pub case: Option<Case>,
    /// The parameter keys given explicitly (TOML and overrides), canonical, in order.
    pub explicit: Vec<String>,
}

impl Resolved {
    /// The parameters that differ from the case's ([`Case::changes`]).
    pub fn changes(&self, with_initial: bool) -> Vec<String> {
        self.case
            .as_ref()
            .map_or_else(Vec::new, |c| c.changes(&self.params, with_initial))
    }

    /// Why the case's stated outcome does not apply here, if it does not
    /// ([`Case::mismatch`]).
    pub fn case_mismatch(&self, with_initial: bool) -> Option<String> {
        self.case
            .as_ref()?
            .mismatch(self.model, &self.params, with_initial)
    }

    /// A title for figures and text: the case and its caption (which states the thesis's
    /// outcome) only when the run is the case's own; a modified case names its changes
    /// and the model instead.
    pub fn title(&self) -> String {
        match &self.case {
            Some(c) if self.case_mismatch(true).is_none() => {
                format!("Case {}: {}", c.name, c.caption)
            }
            Some(c) => {
                let ch = self.changes(true);
                if ch.is_empty() {
                    format!("Case {} parameters, {} model", c.name, self.model)
                } else {
                    format!(
                        "Case {} modified ({}), {} model",
                        c.name,
                        ch.join(", "),
                        self.model
                    )
                }
            }
            None => format!("{} model", self.model),
        }
    }

    /// [`Resolved::title`] for a run with a user control law `law` in place of the
    /// parameters' (e.g. [`crate::controller::torque_terms_text`]): never the case's caption,
    /// whose outcome is of the case's own law — the case's parameters (and their changes),
    /// the model and the law.
    ///
    /// ```
    /// use wobble::resolve::{resolve, Sources};
    /// let r = resolve(&Sources { case: Some("E.1"), ..Sources::default() })?;
    /// assert_eq!(
    ///     r.title_with_law("M_c = 50 φ(t − 0.1 s)"),
    ///     "Case E.1 parameters, delayed-pd model, M_c = 50 φ(t − 0.1 s)"
    /// );
    /// # Ok::<(), wobble::resolve::ResolveError>(())
    /// ```
    pub fn title_with_law(&self, law: &str) -> String {
        match &self.case {
            Some(c) => {
                let ch = self.changes(true);
                if ch.is_empty() {
                    format!("Case {} parameters, {} model, {law}", c.name, self.model)
                } else {
                    format!(
                        "Case {} modified ({}), {} model, {law}",
                        c.name,
                        ch.join(", "),
                        self.model
                    )
                }
            }
            None => format!("{} model, {law}", self.model),
        }
    }

    /// Whether `key` (any of its names) was given explicitly.
    pub fn given(&self, key: &str) -> bool {
        let key = canonical_key(key).unwrap_or(key);
        self.explicit.iter().any(|k| k == key)
    }

    /// The one effective-model rule: a delay given explicitly to a model without one is
    /// refused, not silently dropped.
    pub fn reject_delay_without_model(&self) -> Result<(), ParamError> {
        reject_delay_without_model(self.model, &self.params, &self.explicit)
    }
}

/// Apply the sources in order and validate once (see the [module documentation](self)).
/// A TOML document with a terms law (`terms` under `[controller]`,
/// [`crate::controller::TERMS`]) is refused here, naming where it is taken:
/// [`resolve_with_terms`] is the resolver of the faces that take it.
pub fn resolve(s: &Sources<'_>) -> Result<Resolved, ResolveError> {
    let (r, terms) = resolve_with_terms(s)?;
    if let Some(t) = terms {
        return Err(ResolveError {
            source_kind: Source::Toml,
            error: ParamError::Choice {
                field: "controller.terms".into(),
                value: format!("{} terms", t.len()),
                allowed: format!(
                    "a terms law in a parameter file is taken by {} (as their --{}); this \
                     command takes the parameters' PD law (in Python give \
                     wobble.Controller(terms=[(gain, signal, delay), ...]))",
                    crate::capability::user_law_entries(
                        crate::capability::ControllerForm::Terms,
                        crate::options::Face::Cli
                    )
                    .iter()
                    .map(|e| format!("`{e}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                    crate::controller::TERMS.key
                ),
            },
        });
    }
    Ok(r)
}

/// [`resolve`], and the terms law of the TOML document if it has one
/// ([`crate::controller::terms_in_toml`]; gains in N m per unit of the signal), for the
/// faces that take a user law ([`crate::capability::takes_user_law`]).
pub fn resolve_with_terms(
    s: &Sources<'_>,
) -> Result<(Resolved, Option<Vec<crate::controller::Term>>), ResolveError> {
    let at = |source_kind: Source| move |error: ParamError| ResolveError { source_kind, error };
    let case = s
        .case
        .map(cases::get)
        .transpose()
        .map_err(at(Source::Case))?;
    let mut params = case.as_ref().map(|c| c.params).unwrap_or_default();
    let mut explicit = Vec::new();
    let mut terms = None;
    if let Some(text) = s.toml {
        explicit.extend(params.apply_toml(text).map_err(at(Source::Toml))?);
        terms = crate::controller::terms_in_toml(text).map_err(at(Source::Toml))?;
    }
    explicit.extend(apply_overrides(&mut params, &s.overrides)?);
    params.validate().map_err(at(Source::Validation))?;
    let model = match s.model {
        Some(m) => ModelKind::parse(m).map_err(at(Source::Model))?,
        None => case.as_ref().map_or(ModelKind::DelayedPd, |c| c.model),
    };
    Ok((
        Resolved {
            params,
            model,
            case,
            explicit,
        },
        terms,
    ))
}

/// Apply overrides to `params` in order (each key once under any of its names), without
/// validating: the overrides step of [`resolve`], also for a changed copy of parameters
/// already resolved (Python's `Params.replace`). Returns the canonical keys set.
pub fn apply_overrides(
    params: &mut Params,
    overrides: &[(&str, Given<'_>)],
) -> Result<Vec<String>, ResolveError> {
    let at = |error: ParamError| ResolveError {
        source_kind: Source::Override,
        error,
    };
    let keys: Vec<&str> = overrides.iter().map(|(k, _)| k.trim()).collect();
    check_distinct(&keys).map_err(at)?;
    let mut set = Vec::with_capacity(overrides.len());
    for (key, value) in overrides {
        let key = key.trim();
        if key.contains('=') {
            // `V=3` as a key would read as the override `V=3=…`
            return Err(at(ParamError::UnknownKey {
                key: key.to_string(),
                suggestion: None,
                line: None,
            }));
        }
        match value {
            Given::Text(t) => params.apply_override(&format!("{key}={t}")),
            Given::Number(_) if key == "spring" => Err(ParamError::WrongType {
                field: "spring".into(),
                expected: "\"sinh\" or \"linear\"".into(),
                found: "a number".into(),
                line: None,
            }),
            Given::Number(_) if crate::params::CONTROLLER_CHOICES.contains(&key) => {
                Err(ParamError::WrongType {
                    field: key.into(),
                    expected: "a name (kernel: fixed, gamma or window; saturation: hard or \
                               smooth)"
                        .into(),
                    found: "a number".into(),
                    line: None,
                })
            }
            Given::Number(x) => params.set(key, *x),
        }
        .map_err(at)?;
        set.push(canonical_key(key).unwrap_or(key).to_string());
    }
    Ok(set)
}

/// The one effective-model rule for parameters resolved earlier and a model chosen now
/// (a face's `model=` argument): a delay given explicitly (`explicit`: the canonical keys
/// given) to a model without one is refused, not silently dropped.
pub fn reject_delay_without_model(
    model: ModelKind,
    params: &Params,
    explicit: &[String],
) -> Result<(), ParamError> {
    if !model.is_delayed() && params.tau != 0.0 && explicit.iter().any(|k| k == "tau") {
        return Err(ParamError::DelayWithoutModel {
            tau: params.tau,
            model: model.name(),
        });
    }
    if !model.is_delayed() {
        for (key, v) in [("tau_P", params.tau_P), ("tau_D", params.tau_D)] {
            if let Some(v) = v.filter(|_| explicit.iter().any(|k| k == key)) {
                return Err(ParamError::OutOfRange {
                    field: key.into(),
                    value: v,
                    allowed: format!(
                        "the model `{}` has no reflex delay; use the model delayed-pd, or \
                         leave {key} out",
                        model.name()
                    ),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An alias is recorded by its canonical key, so the effective-model rule sees `τ` as
    /// `tau` (the explorer and Python recorded the raw key before: `τ` slipped past it).
    #[test]
    fn an_alias_is_recorded_canonically_and_the_delay_rule_sees_it() {
        let r = resolve(&Sources {
            overrides: vec![("τ", Given::Text("0.2")), ("σ", Given::Number(0.1))],
            model: Some("pd"),
            ..Sources::default()
        })
        .unwrap();
        assert_eq!(r.explicit, ["tau", "initial.sigma"]);
        assert!(r.given("τ") && r.given("tau") && r.given("sigma"));
        let e = r.reject_delay_without_model().unwrap_err();
        assert_eq!(
            e.to_string(),
            "tau = 0.2: the model `pd` has no delay; use the model delayed-pd, or leave tau out"
        );
        // the delayed model takes it
        let r = resolve(&Sources {
            overrides: vec![("τ", Given::Text("0.2"))],
            ..Sources::default()
        })
        .unwrap();
        assert!(r.reject_delay_without_model().is_ok());
    }

    /// The order of the sources: case, TOML, overrides (the last wins), then one
    /// validation; each refusal names its source.
    #[test]
    fn sources_apply_in_order_and_refusals_name_their_source() {
        let r = resolve(&Sources {
            case: Some("e.4"),
            toml: Some("V = 2.5\nP = 70\n"),
            overrides: vec![("P", Given::Number(60.0))],
            model: None,
        })
        .unwrap();
        let case = crate::cases::get("E.4").unwrap();
        assert_eq!((r.params.V, r.params.P), (2.5, 60.0));
        assert_eq!(r.params.D, case.params.D);
        assert_eq!(r.model, case.model);
        // the TOML keys in the table's (sorted) order, then the overrides
        assert_eq!(r.explicit, ["P", "V", "P"]);
        let kind = |s: Sources<'_>| resolve(&s).unwrap_err().source_kind;
        assert_eq!(
            kind(Sources {
                case: Some("Z.9"),
                ..Sources::default()
            }),
            Source::Case
        );
        assert_eq!(
            kind(Sources {
                toml: Some("V = "),
                ..Sources::default()
            }),
            Source::Toml
        );
        assert_eq!(
            kind(Sources {
                overrides: vec![("tau", Given::Number(0.1)), ("τ", Given::Number(0.2))],
                ..Sources::default()
            }),
            Source::Override
        );
        assert_eq!(
            kind(Sources {
                overrides: vec![("h", Given::Number(-1.0))],
                ..Sources::default()
            }),
            Source::Validation
        );
        assert_eq!(
            kind(Sources {
                model: Some("bicycle"),
                ..Sources::default()
            }),
            Source::Model
        );
        assert_eq!(
            kind(Sources {
                overrides: vec![("spring", Given::Number(1.0))],
                ..Sources::default()
            }),
            Source::Override
        );
    }
}
