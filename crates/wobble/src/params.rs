//! Parameters of the skater and the board, their sources and their validation.
//!
//! One [`Params`] holds every symbol of the thesis (Table 2.1 and the appendix tables):
//! `h, m, g, l, kappa_deg, a, s_t, c_t, V, P, D, tau` (and the separate reflex delays
//! `tau_P`, `tau_D`, by default equal to `tau`), the spring law, and the initial
//! conditions `rho, sigma, phi, X, Y, psi, beta`. Parameters are validated once, here, at the
//! edge; every later stage trusts them.
//!
//! Sources are applied in this order, each overriding the one before: the built-in
//! defaults, a case (`--case NAME`, see [`crate::cases`]), a TOML file (`--params FILE`,
//! [`Params::apply_toml`]), and `KEY=VALUE` overrides (`--set`, [`Params::apply_override`]).
#![allow(non_snake_case)]

use crate::error::ParamError;
use serde::{Deserialize, Serialize};

/// The constitutive law of the torsion spring that models the rubber bushings.
///
/// The thesis transcription uses `s_t sinh(tilt)` throughout (2.1.30), with `arcsinh` in
/// (3.1.16) and `cosh` in the energies; the linear law `s_t · tilt` is offered as an
/// alternative. Both have the same linearisation, so no linear result depends on the choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum SpringLaw {
    /// Torque `s_t sinh β` (as transcribed).
    #[default]
    Sinh,
    /// Torque `s_t β`.
    Linear,
}

impl SpringLaw {
    /// Spring torque per unit stiffness, S(β).
    #[inline]
    pub fn torque(self, beta: f64) -> f64 {
        match self {
            SpringLaw::Sinh => beta.sinh(),
            SpringLaw::Linear => beta,
        }
    }
    /// Inverse of [`SpringLaw::torque`]: the tilt β with S(β) = m_c (3.1.16).
    #[inline]
    pub fn tilt(self, m_c: f64) -> f64 {
        match self {
            SpringLaw::Sinh => m_c.asinh(),
            SpringLaw::Linear => m_c,
        }
    }
    /// dβ/dm_c, the derivative of [`SpringLaw::tilt`] (3.1.17).
    #[inline]
    pub fn tilt_derivative(self, m_c: f64) -> f64 {
        match self {
            SpringLaw::Sinh => 1.0 / (1.0 + m_c * m_c).sqrt(),
            SpringLaw::Linear => 1.0,
        }
    }
    /// Spring potential per unit stiffness, with ∂/∂β = S(β): `cosh β` as in (2.2.16), or
    /// `1 + β²/2` for the linear law (the same value and curvature at β = 0).
    #[inline]
    pub fn potential(self, beta: f64) -> f64 {
        match self {
            SpringLaw::Sinh => beta.cosh(),
            SpringLaw::Linear => 1.0 + 0.5 * beta * beta,
        }
    }
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SpringLaw::Sinh => "sinh",
            SpringLaw::Linear => "linear",
        }
    }
}

/// Initial conditions, as in the appendix tables (A.1–E.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Initial {
    /// ρ(0), longitudinal speed of S [m/s] (self-balancing model only). `None`: equal to `V`.
    pub rho: Option<f64>,
    /// σ(0) = φ̇(0), angular velocity of the skater [rad/s].
    pub sigma: f64,
    /// φ(0), tilt of the skater \[rad\].
    pub phi: f64,
    /// X(0), position of S \[m\].
    pub X: f64,
    /// Y(0), position of S \[m\].
    pub Y: f64,
    /// ψ(0), heading of the board \[rad\].
    pub psi: f64,
    /// β(0), tilt of the board \[rad\] (damped trucks, c_t > 0, only: there β is a state).
    /// `None`: the board in balance with the history's torque, S(β(0)) = M_c(0)/s_t.
    #[serde(default)]
    pub beta: Option<f64>,
}

impl Default for Initial {
    fn default() -> Self {
        Initial {
            rho: None,
            sigma: 0.1,
            phi: 0.0,
            X: 0.0,
            Y: 0.0,
            psi: 0.0,
            beta: None,
        }
    }
}

/// Every parameter of the skater, the board and the control, in SI units.
///
/// Defaults: Table 2.1 (h = 0.85 m, m = 75 kg, g = 9.81 m/s², l = 0.3937 m, κ = 63°);
/// s_t, a and τ of Table 3.2 (100 N m, 0.05 m, 0.294 s); V, P and D of Table E.1
/// (2 m/s, 50 N m, 20 N m s); no truck damping (c_t = 0); the initial conditions σ(0) = 0.1 rad/s, the rest zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Half height of the skater: distance of the mass point C from S \[m\].
    pub h: f64,
    /// Mass of the skater \[kg\].
    pub m: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
    /// Half length of the board \[m\].
    pub l: f64,
    /// Kingpin angle κ of the trucks \[degrees\].
    pub kappa_deg: f64,
    /// Eccentricity of the skater: S lies `a` ahead of the board's centre \[m\].
    pub a: f64,
    /// Torsional stiffness of the suspension [N m/rad].
    pub s_t: f64,
    /// Torsional damping of the suspension [N m s/rad], a damper in parallel with the
    /// spring: the board's balance becomes M_c = s_t S(β) + c_t β̇. 0 (the default) is the
    /// thesis's undamped, massless board; c_t > 0 makes β a state of the controlled models.
    #[serde(default)]
    pub c_t: f64,
    /// Longitudinal speed [m/s].
    pub V: f64,
    /// Proportional gain of the skater [N m/rad] (3.3.1).
    pub P: f64,
    /// Derivative gain of the skater [N m s/rad] (3.3.1).
    pub D: f64,
    /// Reflex delay of the skater \[s\] (3.4.1).
    pub tau: f64,
    /// The position reflex delay τ_P \[s\] of the PD skater with separate delays,
    /// m_c = p φ(t − τ_P) + d σ(t − τ_D) (issue 27; (3.4.1) with the one τ split by the
    /// gain it feeds). `None` (the default): equal to `tau`, [`Params::tau_p`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tau_P: Option<f64>,
    /// The velocity reflex delay τ_D \[s\] (see `tau_P`). `None` (the default): equal to
    /// `tau`, [`Params::tau_d`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tau_D: Option<f64>,
    /// Spring law.
    pub spring: SpringLaw,
    /// Initial conditions.
    pub initial: Initial,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            h: 0.85,
            m: 75.0,
            g: 9.81,
            l: 0.3937,
            kappa_deg: 63.0,
            a: 0.05,
            s_t: 100.0,
            c_t: 0.0,
            V: 2.0,
            P: 50.0,
            D: 20.0,
            tau: 0.294,
            tau_P: None,
            tau_D: None,
            spring: SpringLaw::Sinh,
            initial: Initial::default(),
        }
    }
}

/// What a parameter is: its key (as in TOML and `--set`), the thesis's symbol, its unit
/// and a description. One table, [`PARAMETERS`], serves validation messages, sweep axes,
/// continuation parameters and the command line's `wobble params`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct ParamInfo {
    /// The key (`V`, `kappa_deg`, `initial.sigma`, …).
    pub key: &'static str,
    /// The thesis's symbol (`V`, `κ`, `σ(0)`, …).
    pub symbol: &'static str,
    /// The SI unit (`m/s`, `°`, `rad/s`, …; `1` for none).
    pub unit: &'static str,
    /// What it is, in a few words.
    pub description: &'static str,
}

impl ParamInfo {
    /// `symbol (unit)`, e.g. `V (m/s)`: an axis label.
    pub fn label(&self) -> String {
        format!("{} ({})", self.symbol, self.unit)
    }
}

const fn info(
    key: &'static str,
    symbol: &'static str,
    unit: &'static str,
    description: &'static str,
) -> ParamInfo {
    ParamInfo {
        key,
        symbol,
        unit,
        description,
    }
}

/// Every numeric parameter: the [`KEYS`] (Table 2.1, Table 3.2, (3.3.1), (3.4.1)), then the
/// initial conditions [`INITIAL_KEYS`] (as `initial.KEY`).
pub const PARAMETERS: [ParamInfo; 21] = [
    info("h", "h", "m", "half height of the skater"),
    info("m", "m", "kg", "mass of the skater"),
    info("g", "g", "m/s²", "gravitational acceleration"),
    info("l", "l", "m", "half length of the board"),
    info("kappa_deg", "κ", "°", "kingpin angle κ"),
    info("a", "a", "m", "eccentricity of the skater"),
    info("s_t", "s_t", "N m", "spring stiffness"),
    info("c_t", "c_t", "N m s", "truck damping"),
    info("V", "V", "m/s", "longitudinal speed"),
    info("P", "P", "N m", "proportional gain"),
    info("D", "D", "N m s", "derivative gain"),
    info("tau", "τ", "s", "reflex delay τ"),
    info(
        "tau_P",
        "τ_P",
        "s",
        "position reflex delay τ_P (default: τ)",
    ),
    info(
        "tau_D",
        "τ_D",
        "s",
        "velocity reflex delay τ_D (default: τ)",
    ),
    info("initial.rho", "ρ(0)", "m/s", "initial longitudinal speed"),
    info(
        "initial.sigma",
        "σ(0)",
        "rad/s",
        "initial angular velocity of the skater",
    ),
    info("initial.phi", "φ(0)", "rad", "initial tilt of the skater"),
    info("initial.X", "X(0)", "m", "initial position of S"),
    info("initial.Y", "Y(0)", "m", "initial position of S"),
    info("initial.psi", "ψ(0)", "rad", "initial heading of the board"),
    info(
        "initial.beta",
        "β(0)",
        "rad",
        "initial tilt of the board (c_t > 0; default: in balance)",
    ),
];

/// The key a name stands for: the key itself, an initial condition without its
/// `initial.` prefix (`sigma`), or the thesis's symbol from [`PARAMETERS`] (`τ`, `κ`,
/// `σ(0)` or `σ`, `φ`, `ψ`, `ρ`). `None` for a name that is none of these.
///
/// ```
/// use wobble::params::canonical_key;
/// assert_eq!(canonical_key("τ"), Some("tau"));
/// assert_eq!(canonical_key("κ"), Some("kappa_deg"));
/// assert_eq!(canonical_key("σ(0)"), Some("initial.sigma"));
/// assert_eq!(canonical_key("phi"), Some("initial.phi"));
/// assert_eq!(canonical_key("foo"), None);
/// ```
pub fn canonical_key(name: &str) -> Option<&'static str> {
    PARAMETERS
        .iter()
        .find(|p| {
            p.key == name
                || p.key.strip_prefix("initial.") == Some(name)
                || p.symbol == name
                || p.symbol.strip_suffix("(0)") == Some(name)
        })
        .map(|p| p.key)
}

/// The metadata of a key accepted by [`Params::set`] (`sigma` and `initial.sigma` alike,
/// or the thesis's symbol, `σ(0)`).
///
/// ```
/// let v = wobble::params::param_info("V").unwrap();
/// assert_eq!((v.symbol, v.unit), ("V", "m/s"));
/// assert_eq!(wobble::params::param_info("sigma").unwrap().label(), "σ(0) (rad/s)");
/// ```
pub fn param_info(key: &str) -> Option<&'static ParamInfo> {
    let key = canonical_key(key)?;
    PARAMETERS.iter().find(|p| p.key == key)
}

/// The largest magnitude of any numeric parameter (SI units; κ in degrees): 1e9.
pub const MAX_MAGNITUDE: f64 = 1e9;
/// The smallest magnitude of a numeric parameter that is not 0: 1e-12.
pub const MIN_MAGNITUDE: f64 = 1e-12;

/// The keys that must be > 0.
const POSITIVE_KEYS: [&str; 4] = ["h", "m", "g", "l"];

/// The top-level numeric keys, in the order of the thesis's tables.
pub const KEYS: [&str; 14] = [
    "h",
    "m",
    "g",
    "l",
    "kappa_deg",
    "a",
    "s_t",
    "c_t",
    "V",
    "P",
    "D",
    "tau",
    "tau_P",
    "tau_D",
];
/// The keys of the `[initial]` table.
pub const INITIAL_KEYS: [&str; 7] = ["rho", "sigma", "phi", "X", "Y", "psi", "beta"];

impl Params {
    /// tan κ.
    #[inline]
    pub fn tan_kappa(&self) -> f64 {
        self.kappa_deg.to_radians().tan()
    }

    /// The position reflex delay τ_P \[s\]: `tau_P`, or `tau` when not given.
    #[inline]
    pub fn tau_p(&self) -> f64 {
        self.tau_P.unwrap_or(self.tau)
    }

    /// The velocity reflex delay τ_D \[s\]: `tau_D`, or `tau` when not given.
    #[inline]
    pub fn tau_d(&self) -> f64 {
        self.tau_D.unwrap_or(self.tau)
    }

    /// The two reflex delays (τ_P, τ_D) when either differs from `tau`: the PD skater with
    /// separate delays, m_c = p φ(t − τ_P) + d σ(t − τ_D). `None` when both equal `tau`
    /// (unset, or set to `tau`'s value): then every analysis takes the one-delay path of
    /// (3.4.1)–(3.4.8) unchanged, bit for bit.
    ///
    /// ```
    /// let mut p = wobble::Params::default();
    /// assert_eq!(p.separate_delays(), None);
    /// p.set("tau_P", p.tau)?;
    /// assert_eq!(p.separate_delays(), None); // equal to τ: the one-delay skater
    /// p.set("τ_P", 0.1)?;
    /// assert_eq!(p.separate_delays(), Some((0.1, 0.294)));
    /// # Ok::<(), wobble::Error>(())
    /// ```
    pub fn separate_delays(&self) -> Option<(f64, f64)> {
        let (tp, td) = (self.tau_p(), self.tau_d());
        (tp != self.tau || td != self.tau).then_some((tp, td))
    }

    /// Refuse separate reflex delays (τ_P or τ_D ≠ τ, [`Params::separate_delays`]) for an
    /// analysis derived for the one delay τ of (3.4.1) only (`what`, e.g. "the periodic
    /// orbits"), never silently analysing τ in their place.
    pub fn one_delay_only(&self, what: &str) -> Result<(), ParamError> {
        let Some((tp, td)) = self.separate_delays() else {
            return Ok(());
        };
        let (field, value) = if tp != self.tau {
            ("tau_P", tp)
        } else {
            ("tau_D", td)
        };
        Err(ParamError::OutOfRange {
            field: field.into(),
            value,
            allowed: format!(
                "{what} take one reflex delay τ only: leave tau_P and tau_D unset or equal to \
                 tau = {} here (stability, charts and simulation take separate delays)",
                wobble_fmt::num(self.tau)
            ),
        })
    }

    /// The initial longitudinal speed ρ(0): `initial.rho`, or `V` when not given.
    pub fn rho0(&self) -> f64 {
        self.initial.rho.unwrap_or(self.V)
    }

    /// The value of every numeric parameter in the order of [`PARAMETERS`] (`initial.rho`
    /// as [`Params::rho0`]; `initial.beta` `None` when not given), what [`Params::get`]
    /// returns for each key. Its length is that of the table, so a new parameter that is
    /// not added here does not compile.
    fn values(&self) -> [Option<f64>; PARAMETERS.len()] {
        [
            Some(self.h),
            Some(self.m),
            Some(self.g),
            Some(self.l),
            Some(self.kappa_deg),
            Some(self.a),
            Some(self.s_t),
            Some(self.c_t),
            Some(self.V),
            Some(self.P),
            Some(self.D),
            Some(self.tau),
            Some(self.tau_p()),
            Some(self.tau_d()),
            Some(self.rho0()),
            Some(self.initial.sigma),
            Some(self.initial.phi),
            Some(self.initial.X),
            Some(self.initial.Y),
            Some(self.initial.psi),
            self.initial.beta,
        ]
    }

    /// A mutable reference to the numeric field of a key (`V`, `initial.sigma`, `τ`, …).
    fn field_mut(&mut self, key: &str) -> Option<&mut f64> {
        Some(match canonical_key(key)? {
            "h" => &mut self.h,
            "m" => &mut self.m,
            "g" => &mut self.g,
            "l" => &mut self.l,
            "kappa_deg" => &mut self.kappa_deg,
            "a" => &mut self.a,
            "s_t" => &mut self.s_t,
            "c_t" => &mut self.c_t,
            "V" => &mut self.V,
            "P" => &mut self.P,
            "D" => &mut self.D,
            "tau" => &mut self.tau,
            "initial.sigma" => &mut self.initial.sigma,
            "initial.phi" => &mut self.initial.phi,
            "initial.X" => &mut self.initial.X,
            "initial.Y" => &mut self.initial.Y,
            "initial.psi" => &mut self.initial.psi,
            _ => return None,
        })
    }

    /// The value of a numeric key, as accepted by [`Params::set`]; `None` for an unknown
    /// key and for `initial.beta` when not given (the board starts in balance).
    pub fn get(&self, key: &str) -> Option<f64> {
        match canonical_key(key) {
            Some("initial.rho") => return Some(self.rho0()),
            Some("tau_P") => return Some(self.tau_p()),
            Some("tau_D") => return Some(self.tau_d()),
            Some("initial.beta") => return self.initial.beta,
            _ => {}
        }
        let mut copy = *self;
        copy.field_mut(key).map(|v| *v)
    }

    /// Set a numeric key (`h`, …, `tau`, `initial.sigma` or plain `sigma`, …, or the
    /// thesis's symbol, [`canonical_key`]) without validating; call [`Params::validate`] after all sources are applied.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), ParamError> {
        match Self::setter(key) {
            Some(set) => {
                set(self, value);
                Ok(())
            }
            None => Err(ParamError::UnknownKey {
                key: key.to_string(),
                suggestion: nearest_key(key),
                line: None,
            }),
        }
    }

    /// The function that sets the numeric key `key` as [`Params::set`] does, resolved once:
    /// for loops that set the same key many times (a sweep sets two keys a grid point, and
    /// resolving a key by name costs more than analysing the point). `None` for an unknown key.
    pub fn setter(key: &str) -> Option<fn(&mut Params, f64)> {
        Some(match canonical_key(key)? {
            "h" => |p, v| p.h = v,
            "m" => |p, v| p.m = v,
            "g" => |p, v| p.g = v,
            "l" => |p, v| p.l = v,
            "kappa_deg" => |p, v| p.kappa_deg = v,
            "a" => |p, v| p.a = v,
            "s_t" => |p, v| p.s_t = v,
            "c_t" => |p, v| p.c_t = v,
            "V" => |p, v| p.V = v,
            "P" => |p, v| p.P = v,
            "D" => |p, v| p.D = v,
            "tau" => |p, v| p.tau = v,
            "tau_P" => |p, v| p.tau_P = Some(v),
            "tau_D" => |p, v| p.tau_D = Some(v),
            "initial.rho" => |p, v| p.initial.rho = Some(v),
            "initial.sigma" => |p, v| p.initial.sigma = v,
            "initial.phi" => |p, v| p.initial.phi = v,
            "initial.X" => |p, v| p.initial.X = v,
            "initial.Y" => |p, v| p.initial.Y = v,
            "initial.psi" => |p, v| p.initial.psi = v,
            "initial.beta" => |p, v| p.initial.beta = Some(v),
            _ => return None,
        })
    }

    /// Every key that [`Params::set`] accepts, for error messages and sweeps.
    pub fn settable_keys() -> Vec<String> {
        let mut keys: Vec<String> = KEYS.iter().map(|s| s.to_string()).collect();
        keys.extend(INITIAL_KEYS.iter().map(|k| format!("initial.{k}")));
        keys
    }

    /// Apply one `KEY=VALUE` override (`--set`). Values are numbers, except `spring`,
    /// which is `sinh` or `linear`. Angles φ, ψ may be written with `pi`, e.g. `psi=pi/3`.
    pub fn apply_override(&mut self, arg: &str) -> Result<(), ParamError> {
        let Some((key, value)) = arg.split_once('=') else {
            return Err(ParamError::BadOverride {
                arg: arg.to_string(),
            });
        };
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() || value.is_empty() {
            return Err(ParamError::BadOverride {
                arg: arg.to_string(),
            });
        }
        if key == "spring" {
            self.spring = parse_spring(value, None)?;
            return Ok(());
        }
        if canonical_key(key).is_none() {
            return Err(ParamError::UnknownKey {
                key: key.to_string(),
                suggestion: nearest_key(key),
                line: None,
            });
        }
        let v = parse_number(value).ok_or_else(|| ParamError::WrongType {
            field: key.to_string(),
            expected: "a number".into(),
            found: format!("`{value}`"),
            line: None,
        })?;
        self.set(key, v)
    }

    /// Apply the `KEY=VALUE` overrides of one source (every `--set` of a command line, the
    /// keywords of one Python call) in order, refusing a parameter given twice, under one
    /// name or two (`--set sigma=0.1 --set initial.sigma=0.2`): which one counts would be
    /// a guess. Returns the keys set ([`canonical_key`]; `spring`).
    pub fn apply_overrides<S: AsRef<str>>(
        &mut self,
        args: &[S],
    ) -> Result<Vec<String>, ParamError> {
        let keys: Vec<&str> = args
            .iter()
            .map(|a| a.as_ref().split_once('=').map_or("", |(k, _)| k.trim()))
            .collect();
        check_distinct(&keys)?;
        let mut set = Vec::new();
        for (arg, key) in args.iter().zip(keys) {
            self.apply_override(arg.as_ref())?;
            // accepted: a known key or spring
            set.push(canonical_key(key).unwrap_or(key).to_string());
        }
        Ok(set)
    }

    /// Apply a TOML document: top-level keys from [`KEYS`] and `spring`, initial
    /// conditions in an `[initial]` table. Errors name the key and its line. Returns the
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

    /// Check every field: finite numbers; h, m, g, l > 0; 0 < κ < 90°; |a| ≤ l (S stands
    /// on the board, between the trucks); s_t ≥ 0; c_t ≥ 0; τ ≥ 0; β(0) only with c_t > 0
    /// (else nothing would read it); every number 0 or of a
    /// magnitude in [[`MIN_MAGNITUDE`], [`MAX_MAGNITUDE`]] (SI units, κ in degrees), so
    /// that no product of the analysis overflows or underflows (e.g. h = 1e308 made the
    /// characteristic coefficients infinite); and the skater upright, |φ(0)| < π/2, unless
    /// a run does not stop at falls (checked there, [`crate::simulate::SimOptions`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        // by field, not by name: a sweep validates every grid point
        let values = self.values();
        for (info, &v) in PARAMETERS.iter().zip(&values) {
            let Some(v) = v else {
                continue; // initial.beta not given
            };
            if !v.is_finite() {
                return Err(ParamError::NotFinite {
                    field: info.key.into(),
                    value: v,
                });
            }
        }
        for (info, &v) in PARAMETERS.iter().zip(&values) {
            let Some(v) = v else {
                continue; // initial.beta not given
            };
            if info.key == "kappa_deg" {
                continue;
            }
            if v != 0.0 && !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&v.abs()) {
                return Err(ParamError::OutOfRange {
                    field: info.key.into(),
                    value: v,
                    allowed: format!(
                        "the {} must {} between {} and {} {} (beyond that the analysis \
                         overflows)",
                        info.description,
                        if POSITIVE_KEYS.contains(&info.key) {
                            "lie"
                        } else {
                            "be 0 or of a magnitude"
                        },
                        wobble_fmt::num(MIN_MAGNITUDE),
                        wobble_fmt::num(MAX_MAGNITUDE),
                        info.unit
                    ),
                });
            }
        }
        let positive = |field: &str, v: f64| {
            if v > 0.0 {
                Ok(())
            } else {
                let what = param_info(field).map_or(field, |p| p.description);
                Err(ParamError::OutOfRange {
                    field: field.into(),
                    value: v,
                    allowed: format!("the {what} must be > 0"),
                })
            }
        };
        positive("h", self.h)?;
        positive("m", self.m)?;
        positive("g", self.g)?;
        positive("l", self.l)?;
        if !(self.kappa_deg >= MIN_MAGNITUDE && self.kappa_deg < 90.0) {
            return Err(ParamError::OutOfRange {
                field: "kappa_deg".into(),
                value: self.kappa_deg,
                allowed: format!(
                    "the kingpin angle must lie in 0 < κ < 90 degrees (and κ ≥ {})",
                    wobble_fmt::num(MIN_MAGNITUDE)
                ),
            });
        }
        if self.a.abs() > self.l {
            return Err(ParamError::OutOfRange {
                field: "a".into(),
                value: self.a,
                allowed: format!(
                    "the skater must stand between the trucks, |a| ≤ l = {}",
                    wobble_fmt::num(self.l)
                ),
            });
        }
        if self.s_t < 0.0 {
            return Err(ParamError::OutOfRange {
                field: "s_t".into(),
                value: self.s_t,
                allowed: "the spring stiffness must be ≥ 0".into(),
            });
        }
        if self.c_t < 0.0 {
            return Err(ParamError::OutOfRange {
                field: "c_t".into(),
                value: self.c_t,
                allowed: "the truck damping must be ≥ 0 (0: the thesis's undamped board)".into(),
            });
        }
        if self.tau < 0.0 {
            return Err(ParamError::OutOfRange {
                field: "tau".into(),
                value: self.tau,
                allowed: "the reflex delay must be ≥ 0".into(),
            });
        }
        for (field, v) in [("tau_P", self.tau_p()), ("tau_D", self.tau_d())] {
            if v < 0.0 {
                return Err(ParamError::OutOfRange {
                    field: field.into(),
                    value: v,
                    allowed: format!(
                        "the {} reflex delay must be ≥ 0",
                        if field == "tau_P" {
                            "position"
                        } else {
                            "velocity"
                        }
                    ),
                });
            }
        }
        if let Some(beta) = self.initial.beta.filter(|_| self.c_t == 0.0) {
            return Err(ParamError::OutOfRange {
                field: "initial.beta".into(),
                value: beta,
                allowed: "β(0) is a state only on damped trucks (c_t > 0); with c_t = 0 the \
                          board's tilt follows from the torque balance: leave initial.beta \
                          out, or give c_t > 0"
                    .into(),
            });
        }
        Ok(())
    }

    /// Refuse damped trucks (c_t > 0) for an analysis derived for the undamped board only
    /// (`what`, e.g. "the periodic orbits"), never silently ignoring c_t.
    pub fn undamped_only(&self, what: &str) -> Result<(), ParamError> {
        if self.c_t == 0.0 {
            return Ok(());
        }
        Err(ParamError::OutOfRange {
            field: "c_t".into(),
            value: self.c_t,
            allowed: format!(
                "{what} are derived for the undamped board only: c_t must be 0 here \
                 (simulation, stability, charts and the delay margin take c_t > 0)"
            ),
        })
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
        s.push_str(&format!(
            "spring = \"{}\"\n\n[initial]\n",
            self.spring.name()
        ));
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

/// Refuse a parameter named twice among `names` (the keys of one source: `--set`s,
/// keywords), under one name or two ([`canonical_key`]: `sigma` and `initial.sigma`,
/// `tau` and `τ`). Names that are no key are left to the caller's own error.
///
/// ```
/// use wobble::params::check_distinct;
/// assert!(check_distinct(&["V", "P", "sigma"]).is_ok());
/// let e = check_distinct(&["sigma", "V", "initial.sigma"]).unwrap_err();
/// assert_eq!(
///     e.to_string(),
///     "`sigma` and `initial.sigma` both set initial.sigma: give it once"
/// );
/// ```
pub fn check_distinct<S: AsRef<str>>(names: &[S]) -> Result<(), ParamError> {
    let mut seen = Vec::new();
    for name in names {
        let name = name.as_ref();
        let key = if name == "spring" {
            Some("spring")
        } else {
            canonical_key(name)
        };
        if let Some(key) = key {
            note_once(&mut seen, key, name, None)?;
        }
    }
    Ok(())
}

/// Record that `key` was set under the name `written` (at `line`), refusing a key set
/// before under any name.
fn note_once<'a>(
    seen: &mut Vec<(String, &'a str, Option<usize>)>,
    key: &str,
    written: &'a str,
    line: Option<usize>,
) -> Result<(), ParamError> {
    if let Some((_, first, first_line)) = seen.iter().find(|(k, _, _)| k == key) {
        // the file's order, not the table's (sorted) order
        let (a, b) = if line < *first_line {
            ((written, line), (*first, *first_line))
        } else {
            ((*first, *first_line), (written, line))
        };
        return Err(ParamError::Repeated {
            key: key.to_string(),
            first: a.0.to_string(),
            second: b.0.to_string(),
            lines: Box::new([a.1, b.1]),
        });
    }
    seen.push((key.to_string(), written, line));
    Ok(())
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

fn parse_spring(s: &str, line: Option<usize>) -> Result<SpringLaw, ParamError> {
    match s {
        "sinh" => Ok(SpringLaw::Sinh),
        "linear" => Ok(SpringLaw::Linear),
        other => Err(ParamError::WrongType {
            field: "spring".into(),
            expected: "\"sinh\" or \"linear\"".into(),
            found: format!("\"{other}\""),
            line,
        }),
    }
}

/// Parse a number, also accepting `pi`, `pi/3`, `2*pi`, `-pi/2` for angles.
pub fn parse_number(s: &str) -> Option<f64> {
    let s = s.trim();
    if let Ok(v) = s.parse::<f64>() {
        return Some(v);
    }
    let (neg, body) = match s.strip_prefix('-') {
        Some(b) => (true, b.trim()),
        None => (false, s),
    };
    let (num, den) = match body.split_once('/') {
        Some((n, d)) => (n.trim(), Some(d.trim().parse::<f64>().ok()?)),
        None => (body, None),
    };
    let coeff = if num == "pi" {
        1.0
    } else if let Some(c) = num.strip_suffix("*pi") {
        c.trim().parse::<f64>().ok()?
    } else {
        return None;
    };
    let v = coeff * std::f64::consts::PI / den.unwrap_or(1.0);
    Some(if neg { -v } else { v })
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The 1-based line where `key = …` is written (inside `[section]` if given).
fn find_key_line(text: &str, key: &str, section: Option<&str>) -> Option<usize> {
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

/// Edit distance with adjacent transpositions (optimal string alignment), for "did you
/// mean" suggestions: `sigam` is one edit from `sigma`.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// The candidate closest to `key`, if it is close: at most max(1, (len − 1)/2) edits
/// from a candidate of len characters, ignoring case, and fewer edits than the longer
/// name has characters (so `Vv` finds `V` and `tua` finds `tau`, but neither `x` finds
/// `h` nor `foo` finds `rho`: replacing every letter is no resemblance).
fn nearest_in(key: &str, candidates: &[&str]) -> Option<String> {
    if key.chars().count() > 64 {
        return None;
    }
    let lower = key.to_lowercase();
    candidates
        .iter()
        .map(|c| {
            let d = edit_distance(key, c).min(edit_distance(&lower, &c.to_lowercase()));
            (d, *c)
        })
        .filter(|(d, c)| {
            let n = c.chars().count();
            *d <= 1.max(n.saturating_sub(1) / 2) && *d < n.max(key.chars().count())
        })
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.to_string())
}

/// The valid key nearest to a misspelt one, if any is close; never `key` itself (a
/// message "unknown key `initial.sigma`; did you mean `initial.sigma`?" helps nobody).
pub fn nearest_key(key: &str) -> Option<String> {
    nearest_key_any(key).filter(|k| k != key)
}

fn nearest_key_any(key: &str) -> Option<String> {
    let mut all: Vec<String> = KEYS.iter().map(|s| s.to_string()).collect();
    all.push("spring".into());
    all.extend(INITIAL_KEYS.iter().map(|k| format!("initial.{k}")));
    let refs: Vec<&str> = all.iter().map(|s| s.as_str()).collect();
    // plain initial-condition names (`sigma`) are accepted by --set too
    if let Some(k) = nearest_in(key, &INITIAL_KEYS) {
        if nearest_in(key, &KEYS).is_none() {
            return Some(format!("initial.{k}"));
        }
    }
    nearest_in(key, &refs)
}

/// A parameter a branch is continued in: a branch of equilibria
/// ([`crate::nonlinear::bifurcation_diagram`] accepts [`ContinuationParameter::EQUILIBRIA`]:
/// V, s_t and the energy ratio ζ_V of (2.2.25)) or of periodic orbits
/// ([`crate::orbits::continue_orbits`] accepts [`ContinuationParameter::ORBITS`]: P, D, V).
/// One type for both analyses; each refuses the others by name. It is written (JSON, CSV,
/// text) as its key.
///
/// ```
/// use wobble::params::{ContinuationParameter, Params};
/// let p = ContinuationParameter::parse("ζ_V").unwrap();
/// assert_eq!((p.key(), p.symbol(), p.unit()), ("zeta_V", "ζ_V", "1"));
/// let base = Params::default();
/// // ζ_V = m V²/s_t, set through V
/// let q = p.with(&base, 0.5);
/// assert!((p.value(&q) - 0.5).abs() < 1e-15);
/// assert!(!ContinuationParameter::ORBITS.contains(&p));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ContinuationParameter {
    /// Proportional gain P \[N m\] (3.3.1).
    P,
    /// Derivative gain D \[N m s\] (3.3.1).
    D,
    /// Longitudinal speed V [m/s].
    V,
    /// Spring stiffness s_t [N m/rad].
    SpringStiffness,
    /// Energy ratio ζ_V = m V²/s_t (2.2.25), at the parameters' ζ_g = m g h/s_t; set through V
    /// (keeping its sign).
    ZetaV,
}

impl ContinuationParameter {
    /// Every continuation parameter.
    pub const ALL: [ContinuationParameter; 5] = [
        ContinuationParameter::P,
        ContinuationParameter::D,
        ContinuationParameter::V,
        ContinuationParameter::SpringStiffness,
        ContinuationParameter::ZetaV,
    ];
    /// The parameters of equilibrium branches (bifurcation diagrams, Fig 2.7).
    pub const EQUILIBRIA: [ContinuationParameter; 3] = [
        ContinuationParameter::V,
        ContinuationParameter::SpringStiffness,
        ContinuationParameter::ZetaV,
    ];
    /// The parameters of periodic-orbit branches of the delayed skater.
    pub const ORBITS: [ContinuationParameter; 3] = [
        ContinuationParameter::P,
        ContinuationParameter::D,
        ContinuationParameter::V,
    ];

    /// The key, as in `--set` and in files: `P`, `D`, `V`, `s_t`, `zeta_V`.
    pub fn key(self) -> &'static str {
        match self {
            ContinuationParameter::P => "P",
            ContinuationParameter::D => "D",
            ContinuationParameter::V => "V",
            ContinuationParameter::SpringStiffness => "s_t",
            ContinuationParameter::ZetaV => "zeta_V",
        }
    }

    /// The thesis's symbol (from [`PARAMETERS`]; ζ_V from (2.2.25)).
    pub fn symbol(self) -> &'static str {
        match self {
            ContinuationParameter::ZetaV => "ζ_V",
            p => param_info(p.key()).map_or(p.key(), |i| i.symbol),
        }
    }

    /// The SI unit (from [`PARAMETERS`]; `1` for the ratio ζ_V).
    pub fn unit(self) -> &'static str {
        match self {
            ContinuationParameter::ZetaV => "1",
            p => param_info(p.key()).map_or("1", |i| i.unit),
        }
    }

    /// Read a key or symbol (`V` or `v`; `s_t` or `st`; `zeta_V`, `zeta_v` or `ζ_V`; `P`; `D`).
    pub fn parse(name: &str) -> Option<ContinuationParameter> {
        match name {
            "v" => return Some(ContinuationParameter::V),
            "st" => return Some(ContinuationParameter::SpringStiffness),
            "zeta_v" | "ζ_V" | "ζ_v" => return Some(ContinuationParameter::ZetaV),
            _ => {}
        }
        Self::ALL
            .into_iter()
            .find(|p| p.key() == name || p.symbol() == name)
    }

    /// The keys of `among`, comma separated, for messages (`P, D, V`).
    pub fn list(among: &[ContinuationParameter]) -> String {
        among.iter().map(|p| p.key()).collect::<Vec<_>>().join(", ")
    }

    /// Its value in `p` (ζ_V = m V²/s_t).
    pub fn value(self, p: &Params) -> f64 {
        match self {
            ContinuationParameter::P => p.P,
            ContinuationParameter::D => p.D,
            ContinuationParameter::V => p.V,
            ContinuationParameter::SpringStiffness => p.s_t,
            ContinuationParameter::ZetaV => p.m * p.V * p.V / p.s_t,
        }
    }

    /// `base` with this parameter set to `value`, not validated (ζ_V through
    /// V = ±√(ζ_V s_t/m), the sign of `base`'s V; a negative ζ_V gives NaN, which
    /// [`Params::validate`] refuses).
    pub fn with(self, base: &Params, value: f64) -> Params {
        let mut p = *base;
        match self {
            ContinuationParameter::P => p.P = value,
            ContinuationParameter::D => p.D = value,
            ContinuationParameter::V => p.V = value,
            ContinuationParameter::SpringStiffness => p.s_t = value,
            ContinuationParameter::ZetaV => {
                let sign = if base.V < 0.0 { -1.0 } else { 1.0 };
                p.V = sign * (value * base.s_t / base.m).sqrt();
            }
        }
        p
    }
}

impl std::fmt::Display for ContinuationParameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl serde::Serialize for ContinuationParameter {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.key())
    }
}

#[cfg(test)]
mod values_tests {
    use super::*;

    /// `values` (used by `validate`) lists the fields in the order of PARAMETERS: each
    /// equals `get` of its key, at parameters where all values differ.
    #[test]
    fn values_follow_the_parameter_table() {
        let mut p = Params::default();
        for (n, info) in PARAMETERS.iter().enumerate() {
            p.set(info.key, 0.25 + n as f64).unwrap();
        }
        for (info, v) in PARAMETERS.iter().zip(p.values()) {
            assert_eq!(p.get(info.key), v, "{}", info.key);
        }
        let mut set = Params::default();
        for (n, info) in PARAMETERS.iter().enumerate() {
            Params::setter(info.key).unwrap()(&mut set, 0.25 + n as f64);
        }
        assert_eq!(set, p, "setter and set agree");
    }
}
