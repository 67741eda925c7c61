//! One declaration per option of an analysis: its key, kind and allowed range, unit,
//! one-line doc, the faces that leave it out (and why), and how it is read from and
//! written to the library's option struct.
//!
//! The default is never written here: it is the option struct's [`Default`], read through
//! the declaration ([`Decl::default_value`]), so a default lives in exactly one place and
//! every face — the CLI's arguments and `--help`, Python's keyword defaults and docstrings,
//! the Dask plans, the explorer's `/api/meta`, `run.json` — takes it from there. Parsing
//! (text from the command line or a query string, [`Decl::parse`]) and the range check
//! ([`Decl::check`], also run by the analysis's own `validate`) are the declaration's too,
//! so every face refuses the same value with the same words.
//!
//! ```
//! use wobble::basin::PushOptions;
//! use wobble::options::{declaration, Declared, Value};
//!
//! let horizon = declaration::<PushOptions>("horizon").unwrap();
//! assert_eq!(horizon.default_value(), Value::Real(20.0));
//! assert_eq!(horizon.unit, "s");
//! let mut o = PushOptions::default();
//! wobble::options::apply(&mut o, "horizon", &horizon.parse("5").unwrap()).unwrap();
//! assert_eq!(o.horizon, 5.0);
//! assert!(horizon.parse("-1").is_err());
//! ```

use crate::fmt::{echo, num};
use std::fmt;

/// What values an option takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A finite real number in the interval from `min` to `max`, each end closed unless
    /// marked open.
    Real {
        /// The lower end.
        min: f64,
        /// Whether `min` itself is excluded.
        min_open: bool,
        /// The upper end.
        max: f64,
        /// Whether `max` itself is excluded.
        max_open: bool,
    },
    /// A whole number in `min..=max`.
    Count {
        /// The smallest allowed.
        min: u64,
        /// The largest allowed.
        max: u64,
    },
    /// One of these names (the choice's `Display`/`FromStr` spelling).
    Choice(&'static [&'static str]),
    /// On or off (a CLI flag that is off unless given).
    Flag,
    /// Equally spaced values `MIN:MAX:POINTS`: both ends finite in `lo..=hi`, `MIN < MAX`,
    /// `2 ≤ POINTS ≤ max_points` (an axis of the analysis, e.g. design's speeds).
    Range {
        /// The smallest allowed end.
        lo: f64,
        /// The largest allowed end.
        hi: f64,
        /// The most values.
        max_points: u64,
    },
}

impl Kind {
    /// A real number in `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Kind {
        Kind::Real {
            min,
            min_open: false,
            max,
            max_open: false,
        }
    }

    /// A real number with `min < x ≤ max`.
    pub const fn above(min: f64, max: f64) -> Kind {
        Kind::Real {
            min,
            min_open: true,
            max,
            max_open: false,
        }
    }

    /// A real number with `min ≤ x < max`.
    pub const fn below(min: f64, max: f64) -> Kind {
        Kind::Real {
            min,
            min_open: false,
            max,
            max_open: true,
        }
    }

    /// A real number with `min < x < max`.
    pub const fn open(min: f64, max: f64) -> Kind {
        Kind::Real {
            min,
            min_open: true,
            max,
            max_open: true,
        }
    }

    /// The type's name as the faces document it (`"float"`, `"int"`, `"str"`, `"bool"`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Kind::Real { .. } => "float",
            Kind::Count { .. } => "int",
            Kind::Choice(_) | Kind::Range { .. } => "str",
            Kind::Flag => "bool",
        }
    }
}

/// A value of an option, as the faces pass it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A real number.
    Real(f64),
    /// A whole number.
    Count(u64),
    /// One of a [`Kind::Choice`]'s names (the declaration's own spelling).
    Choice(&'static str),
    /// On or off.
    Flag(bool),
    /// `points` equally spaced values from `min` to `max` (a [`Kind::Range`]).
    Range {
        /// The first value.
        min: f64,
        /// The last value.
        max: f64,
        /// How many.
        points: u64,
    },
    /// Not given: the option's documented automatic value ([`Decl::unset`]).
    Unset,
}

impl fmt::Display for Value {
    /// Numbers as every message prints them ([`crate::fmt::num`]), names as they are,
    /// `true`/`false`, and `auto` for an unset value.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{}", num(*x)),
            Value::Count(n) => write!(f, "{n}"),
            Value::Choice(s) => f.write_str(s),
            Value::Flag(b) => write!(f, "{b}"),
            Value::Range { min, max, points } => write!(f, "{}:{}:{points}", num(*min), num(*max)),
            Value::Unset => f.write_str("auto"),
        }
    }
}

impl Value {
    /// The value as JSON (`null` when unset), for `run.json` and `/api/meta`.
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Value::Real(x) => serde_json::json!(x),
            Value::Count(n) => serde_json::json!(n),
            Value::Choice(s) => serde_json::json!(s),
            Value::Flag(b) => serde_json::json!(b),
            Value::Range { .. } => serde_json::json!(self.to_string()),
            Value::Unset => serde_json::Value::Null,
        }
    }

    fn real(&self) -> f64 {
        match self {
            Value::Real(x) => *x,
            Value::Count(n) => *n as f64,
            _ => f64::NAN,
        }
    }
}

/// The faces an option can be offered on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Face {
    /// The `wobble` command.
    Cli,
    /// The Python package's local call.
    Python,
    /// `wobble.distributed` (Dask).
    Distributed,
    /// `wobble explore`'s JSON API.
    Explorer,
}

impl Face {
    /// Every face, in the order of the capability table.
    pub const ALL: [Face; 4] = [Face::Cli, Face::Python, Face::Distributed, Face::Explorer];

    /// The face's name.
    pub fn name(self) -> &'static str {
        match self {
            Face::Cli => "cli",
            Face::Python => "python",
            Face::Distributed => "distributed",
            Face::Explorer => "explorer",
        }
    }
}

/// A face that leaves an option out, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Omission {
    /// The face.
    pub face: Face,
    /// Why it does not offer the option.
    pub why: &'static str,
}

/// The declaration of one option of the option struct `T`.
pub struct Decl<T: 'static> {
    /// The key: the Python keyword, the JSON field; the CLI's `--key` with `_` as `-`.
    pub key: &'static str,
    /// The values it takes.
    pub kind: Kind,
    /// `Some(meaning)`: the option may be left unset, and then means this (e.g. "2 rad/s
    /// for sigma, 1 rad for phi").
    pub unset: Option<&'static str>,
    /// Its unit (`""` for none), as in [`crate::params::PARAMETERS`].
    pub unit: &'static str,
    /// One line: what it does.
    pub doc: &'static str,
    /// The faces that leave it out, with the reason.
    pub omitted: &'static [Omission],
    /// The key of a flag that must be on for this option to be given (e.g. a settling
    /// window needs `until_settled`); a face refuses the option without it.
    pub requires: Option<&'static str>,
    /// Former spellings a face still accepts (the CLI's `--no-fall-stop`).
    pub aliases: &'static [&'static str],
    /// Its value in an option struct.
    pub get: fn(&T) -> Value,
    /// Set it in an option struct (to a value [`Decl::check`] accepted).
    pub set: fn(&mut T, &Value),
}

impl<T: 'static> fmt::Debug for Decl<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Decl")
            .field("key", &self.key)
            .field("kind", &self.kind)
            .field("unit", &self.unit)
            .finish_non_exhaustive()
    }
}

/// An option struct whose options are declared.
pub trait Declared: Default + Clone + 'static {
    /// The analysis the options belong to (`"basin"`, `"simulate"`): the CLI command's
    /// and the Python function's name.
    const ANALYSIS: &'static str;

    /// The set's name among all declarations ([`all_json`], Python's
    /// `wobble._declared.DECLARATIONS`): the analysis's name, or `analysis.part` for a
    /// second set of the same analysis (a simulation's run options and, apart, the
    /// history and samples its faces choose: [`crate::simulate::TrajectoryOptions`]).
    const SET: &'static str = Self::ANALYSIS;

    /// Every option, in the order the faces list them.
    fn declarations() -> &'static [Decl<Self>];
}

/// A value an option does not take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{analysis}: {key} = {value}: {allowed}")]
pub struct OptionError {
    /// The analysis.
    pub analysis: &'static str,
    /// The option's key (or the unknown key, echoed).
    pub key: String,
    /// The declared key (`"option"` for a key that is not declared): the static name an
    /// analysis's error type keeps.
    pub field: &'static str,
    /// The value as given (shortened).
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl<T: Declared> Decl<T> {
    /// The default: the option struct's [`Default`] read through the declaration.
    pub fn default_value(&self) -> Value {
        (self.get)(&T::default())
    }

    /// Whether face `face` offers the option (and its analysis).
    pub fn offered_on(&self, face: Face) -> bool {
        self.omitted_on(face).is_none()
    }

    /// Why face `face` leaves it out (`None`: it offers it).
    pub fn omitted_on(&self, face: Face) -> Option<&'static str> {
        // a face that does not offer the analysis at all (the capability table) offers
        // none of its options
        if let Some(Err(why)) = crate::capability::Analysis::named(T::ANALYSIS).map(|a| a.on(face))
        {
            return Some(why);
        }
        self.omitted.iter().find(|o| o.face == face).map(|o| o.why)
    }

    /// What is allowed, in words: `"0 < horizon ≤ 100000 s"`, `"one of dopri5, dop853"`.
    pub fn allowed(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let core = match self.kind {
            Kind::Real {
                min,
                min_open,
                max,
                max_open,
            } => {
                let lo_op = if min_open { "<" } else { "≤" };
                let hi_op = if max_open { "<" } else { "≤" };
                let key = self.key;
                let range = match (min == f64::NEG_INFINITY, max == f64::INFINITY) {
                    (true, true) => key.to_string(),
                    // one bound: "t_end > 0 s", read with the key first
                    (false, true) => {
                        format!("{key} {} {}", if min_open { ">" } else { "≥" }, num(min))
                    }
                    (true, false) => format!("{key} {hi_op} {}", num(max)),
                    (false, false) => format!("{} {lo_op} {key} {hi_op} {}", num(min), num(max)),
                };
                format!("a finite number with {range}{unit}")
            }
            Kind::Count { min, max } => {
                format!("a whole number with {min} ≤ {} ≤ {max}{unit}", self.key)
            }
            Kind::Choice(names) => format!("one of {}", names.join(", ")),
            Kind::Flag => "true or false".to_string(),
            Kind::Range { lo, hi, max_points } => {
                let ends = match (lo == f64::NEG_INFINITY, hi == f64::INFINITY) {
                    (true, true) => "finite".to_string(),
                    (false, true) => format!("≥ {}", num(lo)),
                    (true, false) => format!("≤ {}", num(hi)),
                    (false, false) => format!("from {} to {}", num(lo), num(hi)),
                };
                format!(
                    "MIN:MAX:POINTS with MIN < MAX, both {ends}{unit}, and 2 ≤ POINTS ≤ {max_points}"
                )
            }
        };
        match self.unset {
            Some(meaning) => format!("{core}, or unset ({meaning})"),
            None => core,
        }
    }

    fn error(&self, value: impl fmt::Display) -> OptionError {
        OptionError {
            analysis: T::ANALYSIS,
            key: self.key.to_string(),
            field: self.key,
            value: echo(&value.to_string()),
            allowed: self.allowed(),
        }
    }

    /// Check a value: its kind, and its range or name.
    pub fn check(&self, v: &Value) -> Result<(), OptionError> {
        let ok = match (&self.kind, v) {
            (_, Value::Unset) => self.unset.is_some(),
            (
                Kind::Real {
                    min,
                    min_open,
                    max,
                    max_open,
                },
                Value::Real(_) | Value::Count(_),
            ) => {
                let x = v.real();
                x.is_finite()
                    && (if *min_open { x > *min } else { x >= *min })
                    && (if *max_open { x < *max } else { x <= *max })
            }
            (Kind::Count { min, max }, Value::Count(n)) => (*min..=*max).contains(n),
            (Kind::Choice(names), Value::Choice(s)) => names.contains(s),
            (Kind::Flag, Value::Flag(_)) => true,
            (Kind::Range { lo, hi, max_points }, Value::Range { min, max, points }) => {
                let end = |x: f64| x.is_finite() && x >= *lo && x <= *hi;
                end(*min) && end(*max) && min < max && (2..=*max_points).contains(points)
            }
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(self.error(v))
        }
    }

    /// Parse a value from text (a command-line argument, a query string), checked:
    /// `auto` (or an empty text) is the unset value where the option may be unset.
    pub fn parse(&self, text: &str) -> Result<Value, OptionError> {
        let t = text.trim();
        if self.unset.is_some() && (t.is_empty() || t == "auto") {
            return Ok(Value::Unset);
        }
        let v = match self.kind {
            Kind::Real { .. } => match t.parse::<f64>() {
                Ok(x) => Value::Real(x),
                Err(_) => return Err(self.error(text)),
            },
            Kind::Count { .. } => match t.parse::<u64>() {
                Ok(n) => Value::Count(n),
                Err(_) => return Err(self.error(text)),
            },
            Kind::Choice(names) => match names.iter().find(|n| **n == t) {
                Some(n) => Value::Choice(n),
                None => return Err(self.error(text)),
            },
            Kind::Flag => match t {
                "true" | "1" | "yes" | "on" => Value::Flag(true),
                "false" | "0" | "no" | "off" => Value::Flag(false),
                _ => return Err(self.error(text)),
            },
            Kind::Range { .. } => {
                let parts: Vec<&str> = t.split(':').map(str::trim).collect();
                let parsed = match parts[..] {
                    [a, b, n] => match (a.parse::<f64>(), b.parse::<f64>(), n.parse::<u64>()) {
                        (Ok(min), Ok(max), Ok(points)) => Some(Value::Range { min, max, points }),
                        _ => None,
                    },
                    _ => None,
                };
                parsed.ok_or_else(|| self.error(text))?
            }
        };
        // refused in the words given (`1:nan:10`, not the parsed `1:NaN:10`)
        self.check(&v).map_err(|_| self.error(t))?;
        Ok(v)
    }

    /// The one line a face prints as the option's help: the doc, the unit and, for an
    /// option that may be unset, what unset means.
    pub fn help(&self) -> String {
        let mut s = self.doc.to_string();
        if !self.unit.is_empty() {
            s.push_str(&format!(" [{}]", self.unit));
        }
        if let Some(meaning) = self.unset {
            s.push_str(&format!(" (default: {meaning})"));
        }
        s
    }

    /// The declaration as JSON (`/api/meta`, Python's `wobble.options`): key, type,
    /// default, unit, doc, allowed and, for a choice, the names.
    pub fn to_json(&self) -> serde_json::Value {
        let mut o = serde_json::json!({
            "key": self.key,
            "type": self.kind.type_name(),
            "default": self.default_value().to_json(),
            "unit": self.unit,
            "doc": self.doc,
            "allowed": self.allowed(),
        });
        if let Kind::Choice(names) = self.kind {
            o["choices"] = serde_json::json!(names);
        }
        if let Kind::Real { min, max, .. } = self.kind {
            o["min"] = serde_json::json!(min.is_finite().then_some(min));
            o["max"] = serde_json::json!(max.is_finite().then_some(max));
        }
        if let Kind::Count { min, max } = self.kind {
            o["min"] = serde_json::json!(min);
            o["max"] = serde_json::json!(max);
        }
        if let Kind::Range { lo, hi, max_points } = self.kind {
            o["min"] = serde_json::json!(lo.is_finite().then_some(lo));
            o["max"] = serde_json::json!(hi.is_finite().then_some(hi));
            o["max_points"] = serde_json::json!(max_points);
        }
        if let Some(meaning) = self.unset {
            o["unset"] = serde_json::json!(meaning);
        }
        if let Some(flag) = self.requires {
            o["requires"] = serde_json::json!(flag);
        }
        let omitted: serde_json::Map<String, serde_json::Value> = Face::ALL
            .into_iter()
            .filter_map(|f| {
                self.omitted_on(f)
                    .map(|why| (f.name().to_string(), why.into()))
            })
            .collect();
        o["omitted"] = serde_json::Value::Object(omitted);
        o
    }
}

/// The declaration of `key` among `T`'s options.
pub fn declaration<T: Declared>(key: &str) -> Option<&'static Decl<T>> {
    T::declarations().iter().find(|d| d.key == key)
}

/// Set option `key` of `opts` to `value`, checked; an unknown key names the options
/// there are.
pub fn apply<T: Declared>(opts: &mut T, key: &str, value: &Value) -> Result<(), OptionError> {
    let d = declaration::<T>(key).ok_or_else(|| unknown::<T>(key))?;
    d.check(value)?;
    (d.set)(opts, value);
    Ok(())
}

/// The error of a key that is not one of `T`'s options.
pub fn unknown<T: Declared>(key: &str) -> OptionError {
    OptionError {
        analysis: T::ANALYSIS,
        key: echo(key),
        field: "option",
        value: "…".into(),
        allowed: format!(
            "not an option of {}; the options are {}",
            T::ANALYSIS,
            T::declarations()
                .iter()
                .map(|d| d.key)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Set the options a face was given, in the order of the declarations whatever the order
/// given: each key once, each value checked, and an option that needs a flag
/// ([`Decl::requires`]) only with that flag on.
pub fn apply_given<T: Declared>(opts: &mut T, given: &[(&str, Value)]) -> Result<(), OptionError> {
    for (i, (k, _)) in given.iter().enumerate() {
        if declaration::<T>(k).is_none() {
            return Err(unknown::<T>(k));
        }
        if given[..i].iter().any(|(j, _)| j == k) {
            return Err(OptionError {
                analysis: T::ANALYSIS,
                key: echo(k),
                field: "option",
                value: "…".into(),
                allowed: "given twice; give each option once".into(),
            });
        }
    }
    for d in T::declarations() {
        let Some(flag_key) = d.requires else { continue };
        if let Some((_, v)) = given.iter().find(|(k, _)| *k == d.key) {
            // the flag as given, else as it stands before anything is set (setting this
            // option must not switch its flag on by itself)
            let on = match given.iter().find(|(k, _)| *k == flag_key) {
                Some((_, f)) => *f == Value::Flag(true),
                None => {
                    declaration::<T>(flag_key).is_some_and(|f| (f.get)(opts) == Value::Flag(true))
                }
            };
            if !on {
                return Err(OptionError {
                    analysis: T::ANALYSIS,
                    key: d.key.to_string(),
                    field: d.key,
                    value: echo(&v.to_string()),
                    allowed: format!("only with {flag_key} on"),
                });
            }
        }
    }
    for d in T::declarations() {
        if let Some((_, v)) = given.iter().find(|(k, _)| *k == d.key) {
            d.check(v)?;
            (d.set)(opts, v);
        }
    }
    Ok(())
}

/// Check every declared option of `opts` against its declaration (the analyses'
/// `validate` starts with this; their own checks are the rules between options).
pub fn check_all<T: Declared>(opts: &T) -> Result<(), OptionError> {
    for d in T::declarations() {
        d.check(&(d.get)(opts))?;
    }
    Ok(())
}

/// The options of `opts` as a JSON object, by key (what `run.json` records).
pub fn to_json<T: Declared>(opts: &T) -> serde_json::Value {
    serde_json::Value::Object(
        T::declarations()
            .iter()
            .map(|d| (d.key.to_string(), (d.get)(opts).to_json()))
            .collect(),
    )
}

/// Every declared option of `T` as JSON, in order (see [`Decl::to_json`]).
pub fn declarations_json<T: Declared>() -> serde_json::Value {
    serde_json::Value::Array(T::declarations().iter().map(|d| d.to_json()).collect())
}

/// The declarations of every declared set, by set name ([`Declared::SET`]), as JSON.
pub fn all_json() -> serde_json::Value {
    fn add<T: Declared>(m: &mut serde_json::Map<String, serde_json::Value>) {
        let previous = m.insert(T::SET.into(), declarations_json::<T>());
        debug_assert!(previous.is_none(), "two declared sets named {}", T::SET);
    }
    let mut m = serde_json::Map::new();
    add::<crate::basin::PushOptions>(&mut m);
    add::<crate::simulate::SimOptions>(&mut m);
    add::<crate::simulate::TrajectoryOptions>(&mut m);
    add::<crate::noise::EnsembleOptions>(&mut m);
    add::<crate::amplitude::SteadyOptions>(&mut m);
    add::<crate::amplitude::SweepPoints>(&mut m);
    add::<crate::orbits::ContinuationOptions>(&mut m);
    add::<crate::orbits::HopfOptions>(&mut m);
    add::<crate::sweep::ChartSettings>(&mut m);
    add::<crate::nonlinear::PortraitOptions>(&mut m);
    add::<crate::design::DesignSettings>(&mut m);
    serde_json::Value::Object(m)
}

/// Read a value of a choice back as the enumeration it names (the [`Kind::Choice`]
/// names are the enumeration's `name()`s, so this cannot fail for a checked value).
pub fn choice<E: Copy>(v: &Value, all: &[E], name: fn(E) -> &'static str) -> Option<E> {
    match v {
        Value::Choice(s) => all.iter().copied().find(|e| name(*e) == *s),
        _ => None,
    }
}

/// The value as a real number (for a `Real` option).
pub fn real(v: &Value) -> f64 {
    v.real()
}

/// The value as a count (for a `Count` option; 0 otherwise).
pub fn count(v: &Value) -> u64 {
    match v {
        Value::Count(n) => *n,
        _ => 0,
    }
}

/// The value as `(min, max, points)` (for a `Range` option; NaN and 0 otherwise).
pub fn range(v: &Value) -> (f64, f64, u64) {
    match v {
        Value::Range { min, max, points } => (*min, *max, *points),
        _ => (f64::NAN, f64::NAN, 0),
    }
}

/// The value as a flag (for a `Flag` option; false otherwise).
pub fn flag(v: &Value) -> bool {
    matches!(v, Value::Flag(true))
}

/// The doc of every `solution` option (basin, simulate, amplitude, …): one sentence, one
/// place.
pub const SOLUTION_DOC: &str = "Which solution of the neutral delayed skater a push starts: hale (the difference operator σ + α_V θ_a cos φ sin β continuous, σ jumps at every kτ: the limit of a small truck damper c_t → 0) or pointwise (σ continuous, as the thesis's App. E figures)";

/// The names of a `solution` option.
pub const SOLUTION_NAMES: &[&str] = &["hale", "pointwise"];

/// The doc of an `atol` option.
pub const ATOL_DOC: &str = "Absolute tolerance of the integrator (angles in rad)";

/// The doc of an `rtol` option without more to say.
pub const RTOL_DOC: &str = "Relative tolerance of the integrator";

/// A declaration of a real option held in the field path `$($f).+` of the option struct:
/// `real_option!("horizon", horizon, Kind::above(0.0, 1e5), "s", "doc")`. The other
/// fields of [`Decl`] are the plain ones (nothing omitted, required or aliased); change
/// them with struct update syntax, `Decl { omitted: X, ..real_option!(…) }`.
macro_rules! real_option {
    ($key:literal, $($f:ident).+, $kind:expr, $unit:literal, $doc:expr) => {
        $crate::options::Decl {
            key: $key,
            kind: $kind,
            unset: None,
            unit: $unit,
            doc: $doc,
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| $crate::options::Value::Real(o.$($f).+),
            set: |o, v| o.$($f).+ = $crate::options::real(v),
        }
    };
}

/// A declaration of a whole-number option held in a `usize` (or `u64`, `u32`) field.
macro_rules! count_option {
    ($key:literal, $($f:ident).+ as $t:ty, $min:expr, $max:expr, $unit:literal, $doc:expr) => {
        $crate::options::Decl {
            key: $key,
            kind: $crate::options::Kind::Count { min: $min, max: $max },
            unset: None,
            unit: $unit,
            doc: $doc,
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| $crate::options::Value::Count(o.$($f).+ as u64),
            set: |o, v| o.$($f).+ = $crate::options::count(v) as $t,
        }
    };
}

/// A declaration of a choice held in a field of enumeration `$e` (with `$e::ALL` and
/// `$e::name`), offering the names `$names` (a subset of the enumeration's, in the order
/// the faces list them).
macro_rules! choice_option {
    ($key:literal, $($f:ident).+, $e:ty, $names:expr, $doc:expr) => {
        $crate::options::Decl {
            key: $key,
            kind: $crate::options::Kind::Choice($names),
            unset: None,
            unit: "",
            doc: $doc,
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| $crate::options::Value::Choice(o.$($f).+.name()),
            set: |o, v| {
                o.$($f).+ = $crate::options::choice(v, &<$e>::ALL, <$e>::name).unwrap_or(o.$($f).+)
            },
        }
    };
}

/// A declaration of a flag held in a `bool` field.
macro_rules! flag_option {
    ($key:literal, $($f:ident).+, $doc:expr) => {
        $crate::options::Decl {
            key: $key,
            kind: $crate::options::Kind::Flag,
            unset: None,
            unit: "",
            doc: $doc,
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| $crate::options::Value::Flag(o.$($f).+),
            set: |o, v| o.$($f).+ = $crate::options::flag(v),
        }
    };
}

/// The `solution` option (Hale's or the pointwise solution) held in field `$f`.
macro_rules! solution_option {
    ($($f:ident).+) => {
        choice_option!(
            "solution",
            $($f).+,
            wobble_ode::SolutionConcept,
            $crate::options::SOLUTION_NAMES,
            $crate::options::SOLUTION_DOC
        )
    };
}

/// Why the CLI leaves the declared `max_memory` out: its own `--max-memory` reads a size.
pub const MEMORY_ON_CLI: &str = "the CLI's --max-memory takes a size (4G, 512M) and defaults to half the available memory, at most 2 GiB";

/// The faces that leave `max_memory` out (every face but Python's local call; the CLI has
/// its own `--max-memory`, a distributed run's tile is bounded by its worker, the
/// explorer by its own limits).
pub const MEMORY_OMITTED: &[Omission] = &[
    Omission {
        face: Face::Cli,
        why: MEMORY_ON_CLI,
    },
    Omission {
        face: Face::Distributed,
        why: "a tile's memory is its worker's (Dask's memory limit)",
    },
    Omission {
        face: Face::Explorer,
        why: "the explorer bounds its requests by its own limits (points, queue)",
    },
];

/// The memory limit of an analysis that estimates its memory before it allocates
/// ([`crate::executor::memory_over`]), held in a `u64` field `$f` of bytes: one
/// declaration for every analysis that has one (chart, ensemble and fall map, orbits),
/// default [`crate::executor::DEFAULT_MAX_MEMORY`].
macro_rules! memory_option {
    ($($f:ident).+ as $t:ty) => {
        $crate::options::Decl {
            omitted: $crate::options::MEMORY_OMITTED,
            ..count_option!(
                "max_memory",
                $($f).+ as $t,
                1,
                u64::MAX,
                "B",
                "Refuse work whose results and matrices would need more memory than this, estimated before anything is allocated"
            )
        }
    };
}

pub(crate) use {
    choice_option, count_option, flag_option, memory_option, real_option, solution_option,
};
