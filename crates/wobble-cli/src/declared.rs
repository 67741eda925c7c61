//! The command line's arguments made from the library's option declarations
//! ([`wobble::options`]): `--key` (the key with `_` as `-`) for each option a command
//! offers, its help line, its default (the library's, printed by `--help`), its parser and
//! range check. A flag that is on by default is given as `--no-key`. Nothing here types a
//! default, a range or a doc.
//!
//! `#[command(flatten)] pub opts: Opts<PushOptions>` in a command's `Args` adds them all;
//! `run.json` records them by key.

use clap::builder::PossibleValuesParser;
use clap::{Arg, ArgAction, ArgMatches, Args, Command, FromArgMatches};
use wobble::options::{Decl, Declared, Face, Kind, Value};

/// The options of one analysis as the CLI was given them: the texts, parsed and checked by
/// [`Opts::resolve`] (so that a value out of range is the command's one-line error, exit
/// 2, in the declaration's words) onto the library's defaults.
#[derive(Debug, Clone)]
pub struct Opts<T: Declared> {
    given: Vec<(&'static Decl<T>, String)>,
}

impl<T: Declared> Opts<T> {
    /// The option struct: the library's defaults with what the command line gave set.
    pub fn resolve(&self) -> Result<T, wobble::options::OptionError> {
        let mut value = T::default();
        let mut given = Vec::with_capacity(self.given.len());
        for (d, text) in &self.given {
            given.push((d.key, d.parse(text)?));
        }
        wobble::options::apply_given(&mut value, &given)?;
        Ok(value)
    }

    /// Whether the command line gave option `key` (rather than leaving its default).
    pub fn is_given(&self, key: &str) -> bool {
        self.given.iter().any(|(d, _)| d.key == key)
    }
}

/// The long flag of option `key`: `max_push` → `max-push`; `no-…` for a flag that is on by
/// default.
pub fn long_name<T: Declared>(d: &Decl<T>) -> String {
    let base = d.key.replace('_', "-");
    if negated(d) {
        format!("no-{base}")
    } else {
        base
    }
}

fn negated<T: Declared>(d: &Decl<T>) -> bool {
    d.kind == Kind::Flag && d.default_value() == Value::Flag(true)
}

fn arg<T: Declared>(d: &'static Decl<T>) -> Arg {
    let long: &'static str = Box::leak(long_name(d).into_boxed_str());
    let mut help = d.help();
    if let Some(flag) = d.requires {
        help.push_str(&format!(" (with --{})", flag.replace('_', "-")));
    }
    let mut a = Arg::new(d.key).long(long).help(help);
    for alias in d.aliases {
        let alias: &'static str = Box::leak(alias.replace('_', "-").into_boxed_str());
        a = a.alias(alias);
    }
    if let Some(flag) = d.requires {
        a = a.requires(flag);
    }
    match d.kind {
        Kind::Flag => a.action(ArgAction::SetTrue),
        Kind::Choice(names) => {
            let a = a
                .action(ArgAction::Set)
                .value_name(value_name(d))
                .value_parser(PossibleValuesParser::new(names.iter().copied()));
            with_default(a, d)
        }
        _ => {
            let a = a
                .action(ArgAction::Set)
                .allow_hyphen_values(true)
                .value_name(value_name(d));
            with_default(a, d)
        }
    }
}

fn value_name<T: Declared>(d: &Decl<T>) -> &'static str {
    match d.kind {
        Kind::Count { .. } => "N",
        Kind::Range { .. } => "MIN:MAX:POINTS",
        _ => Box::leak(d.key.to_uppercase().into_boxed_str()),
    }
}

fn with_default<T: Declared>(a: Arg, d: &Decl<T>) -> Arg {
    match d.default_value() {
        Value::Unset => a,
        v => {
            let s: &'static str = Box::leak(v.to_string().into_boxed_str());
            a.default_value(s)
        }
    }
}

impl<T: Declared> Args for Opts<T> {
    fn augment_args(cmd: Command) -> Command {
        T::declarations()
            .iter()
            .filter(|d| d.offered_on(Face::Cli))
            .fold(cmd, |cmd, d| cmd.arg(arg(d)))
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl<T: Declared> FromArgMatches for Opts<T> {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut given = Vec::new();
        for d in T::declarations().iter().filter(|d| d.offered_on(Face::Cli)) {
            // the defaults are the option struct's own: only what the user gave is kept
            if m.value_source(d.key) != Some(clap::parser::ValueSource::CommandLine) {
                continue;
            }
            let text = match d.kind {
                Kind::Flag => (!negated(d)).to_string(),
                _ => match m.get_one::<String>(d.key) {
                    Some(s) => s.clone(),
                    None => continue,
                },
            };
            given.push((d, text));
        }
        Ok(Opts { given })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl<T: Declared> serde::Serialize for Opts<T> {
    /// By key, every option the CLI offers with the value in use (`run.json`).
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let decls: Vec<_> = T::declarations()
            .iter()
            .filter(|d| d.offered_on(Face::Cli))
            .collect();
        let value = self.resolve().map_err(serde::ser::Error::custom)?;
        let mut m = s.serialize_map(Some(decls.len()))?;
        for d in decls {
            m.serialize_entry(d.key, &(d.get)(&value).to_json())?;
        }
        m.end()
    }
}
