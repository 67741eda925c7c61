//! Reading and writing the parameters as TOML ([`Params::apply_toml`], [`Params::to_toml`]),
//! with errors that name the key and its line.

use super::keys::{canonical_key, nearest_in, nearest_key, note_once};
use super::{
    parse_number, parse_spring, Params, CONTROLLER_CHOICES, CONTROLLER_KEYS, INITIAL_KEYS, KEYS,
};
use crate::error::ParamError;

impl Params {
    /// Apply a TOML document: top-level keys from [`KEYS`] and `spring`, initial
    /// conditions in an `[initial]` table, the controller ([`CONTROLLER_KEYS`] and the
    /// choices `kernel`, `saturation`) in a `[controller]` table. Errors name the key and its line. Returns the
    /// keys that were set (initial conditions as `initial.KEY`).
    pub fn apply_toml(&mut self, text: &str) -> Result<Vec<String>, ParamError> {
        let mut set = Vec::new();
        // (key, name as written, line) of every parameter set so far: two names of one
        // key (`tau` and `"τ"`) are refused, not resolved by the table's key order
        let mut seen = Vec::new();
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
            ParamError::Syntax {
                line,
                column,
                message: e.message().split_whitespace().collect::<Vec<_>>().join(" "),
            }
        })?;
        for (key, value) in &table {
            let line = find_key_line(text, key, None);
            match key.as_str() {
                "spring" => {
                    let s = value.as_str().ok_or_else(|| ParamError::WrongType {
                        field: "spring".into(),
                        expected: "\"sinh\" or \"linear\"".into(),
                        found: value.type_str().into(),
                        line,
                    })?;
                    self.spring = parse_spring(s, line)?;
                    set.push("spring".into());
                }
                "controller" => {
                    let inner = value.as_table().ok_or_else(|| ParamError::WrongType {
                        field: "controller".into(),
                        expected: "a table ([controller])".into(),
                        found: value.type_str().into(),
                        line,
                    })?;
                    for (written, v) in inner {
                        if written == crate::controller::TERMS.toml_key {
                            // a terms law: read by controller::terms_in_toml, taken or
                            // refused by the resolver (it is no parameter)
                            continue;
                        }
                        let line = find_key_line(text, written, Some("controller"));
                        let choice = CONTROLLER_CHOICES.iter().find(|c| **c == written.as_str());
                        if let Some(&choice) = choice {
                            note_once(&mut seen, choice, written, line)?;
                            let name = v.as_str().ok_or_else(|| ParamError::WrongType {
                                field: choice.into(),
                                expected: "a name in quotes".into(),
                                found: v.type_str().into(),
                                line,
                            })?;
                            self.apply_override(&format!("{choice}={name}"))
                                .map_err(|e| with_line(e, line))?;
                            set.push(choice.to_string());
                            continue;
                        }
                        let key = canonical_key(written)
                            .filter(|k| CONTROLLER_KEYS.contains(k))
                            .ok_or_else(|| {
                                let mut names: Vec<&str> = CONTROLLER_KEYS.to_vec();
                                names.extend(CONTROLLER_CHOICES);
                                ParamError::UnknownKey {
                                    key: format!("controller.{written}"),
                                    suggestion: nearest_in(written, &names)
                                        .map(|s| format!("controller.{s}")),
                                    line,
                                }
                            })?;
                        note_once(&mut seen, key, written, line)?;
                        let x = toml_number(key, v, line)?;
                        self.set(key, x)?;
                        set.push(key.to_string());
                    }
                }
                k if CONTROLLER_CHOICES.contains(&k)
                    || canonical_key(k).is_some_and(|c| CONTROLLER_KEYS.contains(&c)) =>
                {
                    return Err(ParamError::Misplaced {
                        key: k.to_string(),
                        line,
                        allowed: format!(
                            "the controller's keys belong to the table [controller]: write \
                             {k} = … under [controller]"
                        ),
                    });
                }
                "initial" => {
                    let inner = value.as_table().ok_or_else(|| ParamError::WrongType {
                        field: "initial".into(),
                        expected: "a table ([initial])".into(),
                        found: value.type_str().into(),
                        line,
                    })?;
                    for (written, v) in inner {
                        let line = find_key_line(text, written, Some("initial"));
                        // a dot inside a key of [initial] was quoted ("initial.sigma"): no name
                        let canonical = canonical_key(written)
                            .filter(|_| !written.contains('.'))
                            .and_then(|c| c.strip_prefix("initial."));
                        let k = canonical.unwrap_or(written.as_str());
                        if !INITIAL_KEYS.contains(&k) {
                            return Err(ParamError::UnknownKey {
                                key: format!("initial.{k}"),
                                suggestion: nearest_in(k, &INITIAL_KEYS)
                                    .map(|s| format!("initial.{s}")),
                                line,
                            });
                        }
                        let key = format!("initial.{k}");
                        note_once(&mut seen, &key, written, line)?;
                        let x = toml_number(&key, v, line)?;
                        self.set(&key, x)?;
                        set.push(key);
                    }
                }
                k if canonical_key(k).is_some_and(|c| KEYS.contains(&c)) => {
                    let written = k;
                    let k = canonical_key(k).unwrap_or(k);
                    note_once(&mut seen, k, written, line)?;
                    let x = toml_number(k, value, line)?;
                    self.set(k, x)?;
                    set.push(k.to_string());
                }
                k if canonical_key(k).is_some_and(|c| c.starts_with("initial.")) => {
                    let c = canonical_key(k).unwrap_or(k);
                    let name = c.trim_start_matches("initial.");
                    // a top-level key with a dot in it was quoted: TOML reads
                    // `"initial.sigma"` as one name, not as the table `initial`
                    let why = if k.contains('.') {
                        "a quoted key is one name, dot included, not the table [initial]"
                    } else {
                        "an initial condition belongs to the table [initial]"
                    };
                    return Err(ParamError::Misplaced {
                        key: k.to_string(),
                        line,
                        allowed: format!(
                            "{why}; write {c} = … (unquoted) or {name} = … under [initial]"
                        ),
                    });
                }
                k => {
                    return Err(ParamError::UnknownKey {
                        key: k.to_string(),
                        suggestion: nearest_key(k),
                        line,
                    })
                }
            }
        }
        Ok(set)
    }

    /// The parameters as a flat TOML document that [`Params::apply_toml`] reads back.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        for key in KEYS {
            // an unset reflex delay follows tau: not written, so that it still does
            if (key == "tau_P" && self.tau_P.is_none()) || (key == "tau_D" && self.tau_D.is_none())
            {
                continue;
            }
            s.push_str(&format!("{key} = {:?}\n", self.get(key).unwrap()));
        }
        s.push_str(&format!("spring = \"{}\"\n", self.spring.name()));
        let mut controller = String::new();
        if self.kernel != Default::default() {
            controller.push_str(&format!("kernel = \"{}\"\n", self.kernel));
        }
        for key in CONTROLLER_KEYS {
            if let Some(v) = self.get(key) {
                controller.push_str(&format!("{key} = {v:?}\n"));
            }
        }
        if self.saturation != Default::default() {
            controller.push_str(&format!("saturation = \"{}\"\n", self.saturation));
        }
        if !controller.is_empty() {
            s.push_str(&format!("\n[controller]\n{controller}"));
        }
        s.push_str("\n[initial]\n");
        for key in INITIAL_KEYS {
            if (key == "rho" && self.initial.rho.is_none())
                || (key == "beta" && self.initial.beta.is_none())
            {
                continue;
            }
            s.push_str(&format!("{key} = {:?}\n", self.get(key).unwrap()));
        }
        s
    }
}

/// A choice's error (`kernel = "gamm"`) with the line it was written on.
fn with_line(e: ParamError, at: Option<usize>) -> ParamError {
    match e {
        ParamError::WrongType {
            field,
            expected,
            found,
            line: None,
        } => ParamError::WrongType {
            field,
            expected,
            found,
            line: at,
        },
        e => e,
    }
}

fn toml_number(field: &str, v: &toml::Value, line: Option<usize>) -> Result<f64, ParamError> {
    match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        toml::Value::String(s) => parse_number(s).ok_or_else(|| ParamError::WrongType {
            field: field.into(),
            expected: "a number".into(),
            found: format!("string \"{s}\""),
            line,
        }),
        other => Err(ParamError::WrongType {
            field: field.into(),
            expected: "a number".into(),
            found: other.type_str().into(),
            line,
        }),
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The 1-based line where `key = …` is written (inside `[section]` if given).
pub(crate) fn find_key_line(text: &str, key: &str, section: Option<&str>) -> Option<usize> {
    let mut current: Option<String> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            current = Some(
                line.trim_matches(|c| c == '[' || c == ']')
                    .trim()
                    .to_string(),
            );
            continue;
        }
        let in_section = match section {
            None => current.is_none(),
            Some(s) => current.as_deref() == Some(s),
        };
        if let Some((k, _)) = line.split_once('=') {
            let k = k.trim().trim_matches('"');
            if k == key && in_section {
                return Some(i + 1);
            }
            if section.is_some() && k == format!("{}.{}", section.unwrap(), key) {
                return Some(i + 1);
            }
        }
        if section.is_none() && line == format!("[{key}]") {
            return Some(i + 1);
        }
    }
    None
}
