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

mod continuation;
mod keys;
mod toml_file;

pub use continuation::ContinuationParameter;
use keys::POSITIVE_KEYS;
pub use keys::{
    canonical_key, check_distinct, nearest_key, param_info, ParamInfo, CONTROLLER_CHOICES,
    CONTROLLER_KEYS, INITIAL_KEYS, KEYS, MAX_MAGNITUDE, MIN_MAGNITUDE, PARAMETERS,
};
pub(crate) use toml_file::find_key_line as toml_key_line;

use crate::controller::{ControlLaw, Delay, Kernel, Limits, Saturation, MAX_KERNEL_ORDER};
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
    /// Inverse of [`SpringLaw::torque`]: the tilt β with S(β) = m_c (3.1.16). The sinh
    /// law's asinh is the `libm` crate's (msun's: log1p of |m| + m²/(1 + √(1 + m²)), no
    /// hypot; within 1 ulp of the exact value and 2 of std's, tests/all/trig.rs), as the
    /// models' sin and cos ([`crate::model::sin_cos`]): the delayed skater's right-hand side
    /// calls it at every stage, and std's hypot-based asinh took 7 % of the step's
    /// instructions (issue 28).
    #[inline]
    pub fn tilt(self, m_c: f64) -> f64 {
        match self {
            SpringLaw::Sinh => libm::asinh(m_c),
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
    /// How the reflex delay is spread ([`crate::controller`]): the fixed delay (the
    /// default), a gamma kernel of mean `tau` and order `kernel_order`, or a uniform
    /// window of width `window` centred on `tau`.
    #[serde(default, skip_serializing_if = "is_default")]
    pub kernel: Kernel,
    /// The gamma kernel's order n (an integer ≥ 1; `kernel = "gamma"` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kernel_order: Option<f64>,
    /// The uniform window's width w \[s\], 0 < w ≤ 2τ (`kernel = "window"` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<f64>,
    /// The skater's torque limit M_max \[N m\] > 0, |M_c| ≤ M_max (nonlinear only). `None`:
    /// no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub M_max: Option<f64>,
    /// How M_max acts: a hard clip (the default) or M_max tanh(u/M_max).
    #[serde(default, skip_serializing_if = "is_default")]
    pub saturation: Saturation,
    /// The sensory dead zone φ₀ \[rad\], 0 ≤ φ₀ < π/2: the tilt's contribution to the
    /// torque is zero while |φ| < φ₀ (nonlinear only). `None`: no dead zone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi_0: Option<f64>,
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
            kernel: Kernel::Fixed,
            kernel_order: None,
            window: None,
            M_max: None,
            saturation: Saturation::Hard,
            phi_0: None,
            spring: SpringLaw::Sinh,
            initial: Initial::default(),
        }
    }
}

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
    /// A distributed delay is refused too ([`Params::fixed_delay_only`]).
    pub fn one_delay_only(&self, what: &str) -> Result<(), ParamError> {
        self.fixed_delay_only(what)?;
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
            self.kernel_order,
            self.window,
            self.M_max,
            self.phi_0,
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
            Some("kernel_order") => return self.kernel_order,
            Some("window") => return self.window,
            Some("M_max") => return self.M_max,
            Some("phi_0") => return self.phi_0,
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
            "kernel_order" => |p, v| p.kernel_order = Some(v),
            "window" => |p, v| p.window = Some(v),
            "M_max" => |p, v| p.M_max = Some(v),
            "phi_0" => |p, v| p.phi_0 = Some(v),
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
        keys.extend(CONTROLLER_KEYS.iter().map(|s| s.to_string()));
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
        if key == "kernel" {
            self.kernel = value.parse()?;
            return Ok(());
        }
        if key == "saturation" {
            self.saturation = value.parse()?;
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
        self.validate_controller()?;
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

    /// The checks of the controller's keys ([`crate::controller`]): kernel_order an
    /// integer in 1..=[`MAX_KERNEL_ORDER`], 0 < window ≤ 2τ, M_max > 0, 0 ≤ φ₀ < π/2 (a
    /// dead zone as wide as the fall angle would leave the skater blind to every upright
    /// tilt); each kernel with its own key and no other, a mean delay τ > 0, one delay τ
    /// (no separate τ_P, τ_D); `saturation = "smooth"` only with an M_max.
    fn validate_controller(&self) -> Result<(), ParamError> {
        let bad = |field: &str, value: f64, allowed: String| {
            Err(ParamError::OutOfRange {
                field: field.into(),
                value,
                allowed,
            })
        };
        if let Some(n) = self.kernel_order {
            if !(n >= 1.0 && n <= MAX_KERNEL_ORDER as f64 && n.fract() == 0.0) {
                return bad(
                    "kernel_order",
                    n,
                    format!(
                        "the gamma kernel's order n must be an integer from 1 to {MAX_KERNEL_ORDER} \
                         (n first-order lags in series)"
                    ),
                );
            }
        }
        if let Some(w) = self.window {
            if !(w > 0.0 && w <= 2.0 * self.tau) {
                return bad(
                    "window",
                    w,
                    format!(
                        "the window's width w must satisfy 0 < w ≤ 2τ = {} s (the window \
                         [τ − w/2, τ + w/2] lies in the past)",
                        wobble_fmt::num(2.0 * self.tau)
                    ),
                );
            }
        }
        if let Some(m) = self.M_max.filter(|m| *m <= 0.0) {
            return bad(
                "M_max",
                m,
                "the torque limit M_max must be > 0 N m (leave it out for no limit)".into(),
            );
        }
        if let Some(z) = self.phi_0 {
            if !(0.0..std::f64::consts::FRAC_PI_2).contains(&z) {
                return bad(
                    "phi_0",
                    z,
                    "the dead zone φ₀ must satisfy 0 ≤ φ₀ < π/2 rad (the fall angle; leave it \
                     out for no dead zone)"
                        .into(),
                );
            }
        }
        // each kernel's own key, and no key of another kernel (the fields read directly:
        // `get` resolves a key by name, which cost more than the rest of the validation of
        // a sweep's point)
        let order = ("kernel_order", self.kernel_order);
        let window = ("window", self.window);
        let (own, others) = match self.kernel {
            Kernel::Fixed => (None, [Some(order), Some(window)]),
            Kernel::Gamma => (Some(order), [Some(window), None]),
            Kernel::Window => (Some(window), [Some(order), None]),
        };
        for &(field, value) in others.iter().flatten() {
            let Some(v) = value else { continue };
            let wants = if field == "window" { "window" } else { "gamma" };
            return bad(
                field,
                v,
                format!(
                    "{field} belongs to kernel = \"{wants}\", and the kernel is \"{}\": give \
                     kernel = \"{wants}\" too, or leave {field} out",
                    self.kernel
                ),
            );
        }
        if let Some((field, _)) = own.filter(|(_, value)| value.is_none()) {
            return Err(ParamError::Choice {
                field: "kernel".into(),
                value: self.kernel.to_string(),
                allowed: format!(
                    "this kernel needs {field} ({})",
                    if field == "window" {
                        "the window's width w, 0 < w ≤ 2τ"
                    } else {
                        "the gamma kernel's order n, an integer ≥ 1"
                    }
                ),
            });
        }
        if self.kernel != Kernel::Fixed {
            if self.tau <= 0.0 {
                return bad(
                    "tau",
                    self.tau,
                    format!(
                        "a distributed delay (kernel = \"{}\") needs a mean delay τ > 0",
                        self.kernel
                    ),
                );
            }
            if let Some((tp, td)) = self.separate_delays() {
                let (field, v) = if tp != self.tau {
                    ("tau_P", tp)
                } else {
                    ("tau_D", td)
                };
                return bad(
                    field,
                    v,
                    format!(
                        "a distributed delay (kernel = \"{}\") spreads the one delay τ: leave \
                         tau_P and tau_D unset",
                        self.kernel
                    ),
                );
            }
        }
        if self.saturation != Saturation::Hard && self.M_max.is_none() {
            return Err(ParamError::Choice {
                field: "saturation".into(),
                value: self.saturation.to_string(),
                allowed: "a saturation shapes a torque limit: give M_max too (hard is the \
                          default)"
                    .into(),
            });
        }
        Ok(())
    }

    /// The skater's control law at these (validated) parameters ([`crate::controller`]):
    /// p = P/s_t, d = D/s_t, the delay (fixed τ, separate τ_P and τ_D, a gamma kernel, a
    /// window) and the limits (m_max = M_max/s_t). Needs s_t > 0.
    pub fn control_law(&self) -> Result<ControlLaw, ParamError> {
        if self.s_t <= 0.0 {
            return Err(ParamError::OutOfRange {
                field: "s_t".into(),
                value: self.s_t,
                allowed: "the skater's control law m_c = M_c/s_t needs s_t > 0".into(),
            });
        }
        let delay = match (self.kernel, self.separate_delays()) {
            (Kernel::Gamma, _) => Delay::Gamma {
                tau: self.tau,
                order: self.kernel_order.unwrap_or(1.0) as u32,
            },
            (Kernel::Window, _) => Delay::Window {
                tau: self.tau,
                width: self.window.unwrap_or(0.0),
            },
            (_, Some((tau_p, tau_d))) => Delay::Separate { tau_p, tau_d },
            (_, None) => Delay::Fixed { tau: self.tau },
        };
        Ok(ControlLaw {
            p: self.P / self.s_t,
            d: self.D / self.s_t,
            delay,
            limits: Limits {
                m_max: self.M_max.map(|m| m / self.s_t),
                saturation: self.saturation,
                phi_0: self.phi_0,
            },
        })
    }

    /// Whether the reflex delay is spread (kernel gamma or window, [`crate::controller`]).
    pub fn distributed_delay(&self) -> bool {
        self.kernel != Kernel::Fixed
    }

    /// Whether a torque limit or a dead zone is set (M_max or phi_0).
    pub fn has_limits(&self) -> bool {
        self.M_max.is_some() || self.phi_0.is_some()
    }

    /// Refuse a distributed delay (kernel gamma or window) for an analysis derived for the
    /// fixed delay only (`what`), naming the kernel's key.
    pub fn fixed_delay_only(&self, what: &str) -> Result<(), ParamError> {
        let (field, value) = match self.kernel {
            Kernel::Fixed => return Ok(()),
            Kernel::Gamma => ("kernel_order", self.kernel_order.unwrap_or(f64::NAN)),
            Kernel::Window => ("window", self.window.unwrap_or(f64::NAN)),
        };
        Err(ParamError::OutOfRange {
            field: field.into(),
            value,
            allowed: format!(
                "{what} take the fixed reflex delay τ only, not a distributed one (kernel = \
                 \"{}\"): leave kernel, kernel_order and window out (stability and \
                 simulation take a distributed delay)",
                self.kernel
            ),
        })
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
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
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
