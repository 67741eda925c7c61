//! The equations of motion of every model of the thesis, behind one trait.
//!
//! | model | equations | state |
//! |---|---|---|
//! | [`SelfBalancing`] (`self-balancing`) | (2.1.38) with (2.1.37), errata applied | (ρ̃, σ, φ, X, Y, ψ) |
//! | [`ConstantSpeed`] (`constant-speed`) | (2.2.9), errata applied | (σ, φ, X, Y, ψ) |
//! | [`Controlled`] with [`TorqueSource::Rigid`] (`rigid`) | (3.1.18) with m_c = S(φ) (3.2.2) | (σ, φ, X, Y, ψ) |
//! | [`Controlled`] with [`TorqueSource::Pd`] (`pd`) | (3.3.5)–(3.3.7) | (σ, φ, X, Y, ψ) |
//! | [`Controlled`] with [`TorqueSource::DelayedPd`] (`delayed-pd`) | (3.4.3), neutral | (σ, φ, X, Y, ψ) |
//! | [`Controlled`] with [`TorqueSource::Prescribed`] | (3.1.18) with any M_c(t) | (σ, φ, X, Y, ψ) |
//!
//! Every closed form here is checked against a first-principles Appell–Gibbs derivation
//! in [`crate::mechanics`] (tests in `tests/all/equations_of_motion.rs`).

mod controlled;
mod self_balancing;

pub use controlled::{ConstantSpeed, Controlled, TorqueFn, TorqueSource};
pub use self_balancing::SelfBalancing;

use crate::error::{ModelError, ParamError};
use crate::groups::Groups;
use crate::params::{Params, SpringLaw};
use serde::{Deserialize, Serialize};

/// sin x and cos x of the models' angles (φ, β, ψ) in their right-hand sides, jump maps and
/// the noisy runs' drift and difference operator: the `libm` crate's `sincos` (FreeBSD
/// msun's kernels; within 1 ulp of the system's C library, tests/all/trig.rs) rather than
/// the system's, which cost a fifth of the delayed skater's step (docs/performance.md,
/// "Issue 28, fifth stop"). msun's functions give the same bits on every platform; the
/// models' other functions (the spring's sinh and cosh, exp) are still the system's. Public
/// so that a user's own right-hand side or law can use the same function.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// The models of the thesis, by their command-line names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum ModelKind {
    /// The totally self-balancing board, §2.1.
    SelfBalancing,
    /// The nearly self-balancing board (constant speed), §2.2.
    ConstantSpeed,
    /// The controlled board with a rigid skater–board connection, §3.2.
    Rigid,
    /// The PD-controlled board, §3.3.
    Pd,
    /// The PD-controlled board with reflex delay τ, §3.4.
    DelayedPd,
}

impl ModelKind {
    /// All models, in the order of the thesis.
    pub const ALL: [ModelKind; 5] = [
        ModelKind::SelfBalancing,
        ModelKind::ConstantSpeed,
        ModelKind::Rigid,
        ModelKind::Pd,
        ModelKind::DelayedPd,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::SelfBalancing => "self-balancing",
            ModelKind::ConstantSpeed => "constant-speed",
            ModelKind::Rigid => "rigid",
            ModelKind::Pd => "pd",
            ModelKind::DelayedPd => "delayed-pd",
        }
    }

    /// Parse a command-line name.
    pub fn parse(name: &str) -> Result<Self, ParamError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| ParamError::UnknownModel {
                name: name.to_string(),
                valid: Self::ALL.map(|k| k.name()).join(", "),
            })
    }

    /// Whether the model's equations contain the parameter `key` (a key of
    /// [`crate::params::PARAMETERS`]): the boards without a skater's control (§2, §3.2)
    /// have no gains P, D and no delay τ, the PD skater (§3.3) no delay. The initial
    /// conditions belong to every model (they start its runs).
    ///
    /// ```
    /// use wobble::ModelKind;
    /// assert!(!ModelKind::SelfBalancing.uses("P") && ModelKind::SelfBalancing.uses("V"));
    /// assert!(!ModelKind::Pd.uses("tau") && ModelKind::DelayedPd.uses("tau"));
    /// ```
    pub fn uses(self, key: &str) -> bool {
        let key = crate::params::canonical_key(key).unwrap_or(key);
        match self {
            ModelKind::SelfBalancing | ModelKind::ConstantSpeed => !matches!(
                key,
                "P" | "D"
                    | "tau"
                    | "c_t"
                    | "initial.beta"
                    | "kernel_order"
                    | "window"
                    | "M_max"
                    | "phi_0"
            ),
            ModelKind::Rigid => !matches!(
                key,
                "P" | "D" | "tau" | "initial.beta" | "kernel_order" | "window" | "M_max" | "phi_0"
            ),
            ModelKind::Pd => !matches!(key, "tau" | "kernel_order" | "window" | "M_max" | "phi_0"),
            ModelKind::DelayedPd => true,
        }
    }

    /// Names of the state components, in order, of the undamped model (c_t = 0); see
    /// [`ModelKind::state_names_at`] for any parameters.
    pub fn state_names(self) -> &'static [&'static str] {
        match self {
            ModelKind::SelfBalancing => &["rho_tilde", "sigma", "phi", "X", "Y", "psi"],
            _ => &["sigma", "phi", "X", "Y", "psi"],
        }
    }

    /// Names of the state components at parameters `p`: with damped trucks (c_t > 0) the
    /// PD and delayed skaters carry the board tilt β as a last state,
    /// [`DAMPED_STATE_NAMES`].
    pub fn state_names_at(self, p: &Params) -> &'static [&'static str] {
        if self.board_is_state_at(p) {
            &DAMPED_STATE_NAMES
        } else {
            self.state_names()
        }
    }

    /// Whether β is a state at `p`: the PD or delayed skater on damped trucks (c_t > 0).
    pub fn board_is_state_at(self, p: &Params) -> bool {
        matches!(self, ModelKind::Pd | ModelKind::DelayedPd) && p.c_t > 0.0
    }

    /// Whether the model has a board whose balance a truck damper enters (every controlled
    /// model); the self-balancing boards of §2 tilt with the skater and have none.
    pub fn has_board_balance(self) -> bool {
        !matches!(self, ModelKind::SelfBalancing | ModelKind::ConstantSpeed)
    }

    /// Refuse parameters this model cannot take beyond [`Params::validate`]: c_t > 0 on a
    /// board without board balance (self-balancing, constant-speed), β(0) where the board
    /// tilt is no state (every model but pd and delayed-pd on damped trucks), never
    /// silently ignored.
    pub fn check_params(self, p: &Params) -> Result<(), ParamError> {
        if p.c_t != 0.0 && !self.has_board_balance() {
            return Err(ParamError::OutOfRange {
                field: "c_t".into(),
                value: p.c_t,
                allowed: format!(
                    "the {} board has no torque balance of a board for a truck damper to act \
                     on (its board tilts with the skater, §2): c_t must be 0; use the rigid, \
                     pd or delayed-pd model",
                    self.name()
                ),
            });
        }
        self.check_controller(p)?;
        if let Some(beta) = p.initial.beta {
            if !self.board_is_state_at(p) {
                return Err(ParamError::OutOfRange {
                    field: "initial.beta".into(),
                    value: beta,
                    allowed: format!(
                        "β(0) is a state only of the pd and delayed-pd skaters on damped \
                         trucks (c_t > 0); the {} model never reads it: leave initial.beta out",
                        self.name()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Refuse the controller's keys ([`crate::controller`]: a distributed delay, a torque
    /// limit, a dead zone) where nothing reads them: every model but the delayed skater
    /// with τ > 0 (the PD skater's implicit equation (3.3.5) is not derived with them), and
    /// the delayed skater on damped trucks (c_t > 0; derived for the undamped board).
    fn check_controller(self, p: &Params) -> Result<(), ParamError> {
        let given = [
            ("kernel_order", p.kernel_order),
            ("window", p.window),
            ("M_max", p.M_max),
            ("phi_0", p.phi_0),
        ];
        let Some((field, value)) = given.into_iter().find_map(|(k, v)| v.map(|v| (k, v))) else {
            return Ok(());
        };
        if self != ModelKind::DelayedPd {
            return Err(ParamError::OutOfRange {
                field: field.into(),
                value,
                allowed: format!(
                    "the distributed delay and the torque limits belong to the delayed PD \
                     skater (model delayed-pd with τ > 0); the {} model never reads {field}: \
                     leave it out{}",
                    self.name(),
                    if self == ModelKind::Pd {
                        " (delayed-pd at τ = 0 is the PD skater)"
                    } else {
                        ""
                    }
                ),
            });
        }
        if p.c_t > 0.0 {
            return Err(ParamError::OutOfRange {
                field: field.into(),
                value,
                allowed: "the distributed delay and the torque limits are derived for the \
                          undamped board only: c_t must be 0 with them"
                    .into(),
            });
        }
        Ok(())
    }

    /// Whether the model has a delay (a neutral DDE).
    pub fn is_delayed(self) -> bool {
        self == ModelKind::DelayedPd
    }

    /// The model whose equations hold at parameters `p`: the delayed skater at τ = 0 is
    /// the PD skater (§3.4 → §3.3: (3.4.3) becomes (3.3.5)); every other model is itself.
    /// The one place this rule is decided; simulation, stability and the nonlinear
    /// analyses ask it.
    pub fn effective(self, p: &Params) -> ModelKind {
        match self {
            // no delay at all (τ = 0, or separate delays both 0)
            ModelKind::DelayedPd if p.tau_p() == 0.0 && p.tau_d() == 0.0 => ModelKind::Pd,
            k => k,
        }
    }

    /// Whether the equations at `p` are a neutral DDE (the delayed skater with τ > 0).
    pub fn has_delay_at(self, p: &Params) -> bool {
        self.effective(p).is_delayed()
    }

    /// Build the model for validated parameters ([`ModelKind::check_params`] too).
    pub fn build(self, params: &Params) -> Result<AnyModel, ModelError> {
        self.check_params(params)?;
        Ok(match self {
            ModelKind::SelfBalancing => AnyModel::SelfBalancing(SelfBalancing::new(params)),
            ModelKind::ConstantSpeed => AnyModel::ConstantSpeed(ConstantSpeed::new(params)),
            ModelKind::Rigid => AnyModel::Controlled(Controlled::new(params, TorqueSource::Rigid)?),
            ModelKind::Pd => AnyModel::Controlled(Controlled::new(params, TorqueSource::Pd)?),
            ModelKind::DelayedPd => {
                AnyModel::Controlled(Controlled::new(params, TorqueSource::DelayedPd)?)
            }
        })
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The state of the PD and delayed skaters on damped trucks (c_t > 0): the undamped state
/// (σ, φ, X, Y, ψ) with the board tilt β appended, so that every index of the undamped
/// state keeps its meaning.
pub const DAMPED_STATE_NAMES: [&str; 6] = ["sigma", "phi", "X", "Y", "psi", "beta"];

/// Most state components of any model variant with a fixed delay (the damped skater's six;
/// the window skater's six). The gamma-kernel skater has 5 + n
/// ([`GAMMA_STATE_NAMES`]); the analyses that keep states in arrays of this size refuse it
/// ([`crate::capability::require`]).
pub const MAX_DIM: usize = 6;

/// The state of the skater with a gamma-kernel delay of order n: (σ, φ, X, Y, ψ) and the
/// chain z₁ … z_n of first-order lags ([`crate::controller`]); its first 5 + n names.
pub const GAMMA_STATE_NAMES: [&str; 5 + crate::controller::MAX_KERNEL_ORDER as usize] = [
    "sigma", "phi", "X", "Y", "psi", "z1", "z2", "z3", "z4", "z5", "z6", "z7", "z8", "z9", "z10",
    "z11", "z12", "z13", "z14", "z15", "z16", "z17", "z18", "z19", "z20", "z21", "z22", "z23",
    "z24", "z25", "z26", "z27", "z28", "z29", "z30", "z31", "z32", "z33", "z34", "z35", "z36",
    "z37", "z38", "z39", "z40", "z41", "z42", "z43", "z44", "z45", "z46", "z47", "z48", "z49",
    "z50", "z51", "z52", "z53", "z54", "z55", "z56", "z57", "z58", "z59", "z60", "z61", "z62",
    "z63", "z64", "z65", "z66", "z67", "z68", "z69", "z70", "z71", "z72", "z73", "z74", "z75",
    "z76", "z77", "z78", "z79", "z80", "z81", "z82", "z83", "z84", "z85", "z86", "z87", "z88",
    "z89", "z90", "z91", "z92", "z93", "z94", "z95", "z96", "z97", "z98", "z99", "z100",
];

/// The state of the skater with a uniform delay window: (σ, φ, X, Y, ψ) and the torque μ
/// before any limit ([`crate::controller`]).
pub const WINDOW_STATE_NAMES: [&str; 6] = ["sigma", "phi", "X", "Y", "psi", "mu"];

/// The constant delays of a model integrated by `wobble_ode::solve_multi_delay`: the
/// separate reflex delays (τ_P, τ_D), neutral at τ_D, or the window's edges
/// (τ − w/2, τ + w/2), retarded. The [`Lag`] handed to the model holds one block of
/// [`EquationsOfMotion::dim`] components per delay, in this order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeveralDelays {
    /// The delays; the first `count` are used.
    pub delays: [f64; crate::controller::MAX_LAGS],
    /// How many (1 to [`crate::controller::MAX_LAGS`]).
    pub count: usize,
    /// Which enter through x′(t − τ_i) (a neutral term).
    pub neutral: [bool; crate::controller::MAX_LAGS],
}

impl SeveralDelays {
    /// The delays `delays` (at most [`crate::controller::MAX_LAGS`]; more are dropped),
    /// neutral where `neutral` says so.
    pub fn new(delays: &[f64], neutral: &[bool]) -> SeveralDelays {
        let mut s = SeveralDelays {
            delays: [0.0; crate::controller::MAX_LAGS],
            count: delays.len().min(crate::controller::MAX_LAGS),
            neutral: [false; crate::controller::MAX_LAGS],
        };
        s.delays[..s.count].copy_from_slice(&delays[..s.count]);
        for (n, &v) in s.neutral.iter_mut().zip(neutral) {
            *n = v;
        }
        s
    }

    /// The delays used.
    pub fn used(&self) -> &[f64] {
        &self.delays[..self.count]
    }
}

/// A model variant's state layout: the names of its components in order, and where the
/// components the analyses ask for sit. Analyses ask the layout; no index is a literal
/// outside the model code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// The component names, in order ([`EquationsOfMotion::state_names`]).
    pub names: &'static [&'static str],
}

impl StateLayout {
    /// The layout of these names.
    pub const fn new(names: &'static [&'static str]) -> Self {
        StateLayout { names }
    }

    /// The number of components.
    pub fn dim(&self) -> usize {
        self.names.len()
    }

    /// The index of component `name` (`"sigma"`, `"phi"`, `"beta"`, …), if the model has it.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| *n == name)
    }

    /// The index of σ = φ̇ (every model has it).
    pub fn sigma(&self) -> usize {
        self.index("sigma").unwrap_or(0)
    }

    /// The index of the skater's tilt φ (every model has it).
    pub fn phi(&self) -> usize {
        self.index("phi").unwrap_or(1)
    }

    /// The index of the board tilt β, where it is a state (the damped skaters).
    pub fn beta(&self) -> Option<usize> {
        self.index("beta")
    }

    /// The components of the motion about straight running that a skater's balance is
    /// judged by: σ, φ and, where it is a state, β (not the position X, Y nor the heading
    /// ψ, which never return).
    pub fn balance(&self) -> Vec<usize> {
        let mut v = vec![self.sigma(), self.phi()];
        v.extend(self.beta());
        v
    }
}

/// The state and its time derivative at t − τ, for delayed models.
#[derive(Debug, Clone, Copy)]
pub struct Lag<'a> {
    /// x(t − τ).
    pub x: &'a [f64],
    /// x′(t − τ).
    pub dx: &'a [f64],
}

/// Quantities the thesis plots besides the state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Board tilt β \[rad\] (3.1.16); equal to φ in the self-balancing models.
    pub beta: f64,
    /// Control torque M_c \[N m\] (3.1.9); for the self-balancing models the spring torque
    /// s_t S(φ) that a rigid connection transmits (3.2.2).
    pub m_c: f64,
}

/// Right-hand sides of the equations of motion.
pub trait EquationsOfMotion {
    /// Which model this is.
    fn kind(&self) -> ModelKind;
    /// Dimension of the state.
    fn dim(&self) -> usize {
        self.state_names().len()
    }
    /// Names of the state components, in order.
    fn state_names(&self) -> &'static [&'static str] {
        self.kind().state_names()
    }
    /// The state layout ([`StateLayout`]).
    fn layout(&self) -> StateLayout {
        StateLayout::new(self.state_names())
    }
    /// The state at rest with the skater tilted by `phi` (σ = 0, at the origin, heading 0):
    /// on damped trucks the board in balance with the skater's torque, S(β) = m_c, which a
    /// board at rest (β̇ = 0, so no damper torque c_t β̇) must be. Written into `x`, of
    /// length [`EquationsOfMotion::dim`]. Models whose controller needs a lagged state
    /// take it constant, equal to this state.
    fn rest_state(&self, phi: f64, x: &mut [f64]) {
        let l = self.layout();
        x.fill(0.0);
        x[l.phi()] = phi;
    }
    /// Delay τ \[s\]; 0 for models without delay (with separate delays the longer one,
    /// the length of the history).
    fn delay(&self) -> f64 {
        0.0
    }
    /// The two lags (τ_P, τ_D) of the PD skater with separate reflex delays
    /// ([`Params::separate_delays`]); `None` (the default) for one delay or none. With two,
    /// the [`Lag`] given to [`EquationsOfMotion::rhs`] and [`EquationsOfMotion::outputs`]
    /// holds two blocks of [`EquationsOfMotion::dim`] components, x(t − τ_P) then
    /// x(t − τ_D) (and x′ likewise), the layout of [`EquationsOfMotion::jump`]'s lags.
    fn separate_delays(&self) -> Option<(f64, f64)> {
        None
    }
    /// The several constant delays the model is integrated with ([`SeveralDelays`]): by
    /// default the separate reflex delays, neutral at τ_D; `None` for one delay or none.
    fn several_delays(&self) -> Option<SeveralDelays> {
        self.separate_delays()
            .map(|(tp, td)| SeveralDelays::new(&[tp, td], &[false, true]))
    }
    /// How many leading components of the lag ([`Lag`]) [`EquationsOfMotion::rhs`] reads
    /// (the delay solver interpolates only those): all of them unless a model says fewer.
    fn lag_components(&self) -> usize {
        self.dim()
    }
    /// dx/dt at time t. Delayed models need `lag`; the others ignore it.
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        lag: Option<Lag<'_>>,
        dx: &mut [f64],
    ) -> Result<(), ModelError>;
    /// Board tilt and control torque at time t.
    fn outputs(&self, t: f64, x: &[f64], lag: Option<Lag<'_>>) -> Outputs;
    /// The initial state from the parameters' initial conditions.
    fn initial_state(&self, params: &Params) -> Vec<f64>;
    /// Stiffness estimate \[1/s\]: the largest decay rate of the linearisation that an
    /// explicit method must resolve, 0 for a non-stiff model (every undamped one). The
    /// damped board's s_t S′(0)/c_t ([`Controlled::board_rate`]); `Method::Auto` picks the
    /// implicit Radau5 when it is large against the time scale.
    fn stiffness_rate(&self) -> f64 {
        0.0
    }
    /// Whether the model states Hale's jump map ([`EquationsOfMotion::jump`]): the neutral
    /// delayed skater does.
    fn states_jump(&self) -> bool {
        false
    }
    /// Hale's jump map at a breakpoint kτ of a neutral model: from the left limit
    /// `x_left` and the lag's left and right limits, the right limit `x_right` that keeps
    /// the difference operator 𝒟 continuous (see [`Controlled`]). The default keeps x
    /// continuous.
    fn jump(&self, x_left: &[f64], lag_left: &[f64], lag_right: &[f64], x_right: &mut [f64]) {
        let _ = (lag_left, lag_right);
        x_right.copy_from_slice(x_left);
    }
    /// [`EquationsOfMotion::jump`] at the breakpoint t, for a model whose torque depends on
    /// t itself (a user law, [`crate::controller::Controller`]); the default ignores t.
    fn jump_at(
        &self,
        t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) {
        let _ = t;
        self.jump(x_left, lag_left, lag_right, x_right);
    }
}

/// Coefficients shared by all models, precomputed from the parameters.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coeffs {
    pub h: f64,
    pub V: f64,
    pub s_t: f64,
    pub alpha_g2: f64,
    pub alpha_st2: f64,
    pub alpha_V: f64,
    pub theta_h: f64,
    pub theta_a: f64,
    pub spring: SpringLaw,
}

impl Coeffs {
    pub fn new(p: &Params) -> Self {
        let g = Groups::new(p);
        Coeffs {
            h: p.h,
            V: p.V,
            s_t: p.s_t,
            alpha_g2: g.alpha_g * g.alpha_g,
            alpha_st2: g.alpha_st * g.alpha_st,
            alpha_V: g.alpha_V,
            theta_h: g.theta_h,
            theta_a: g.theta_a,
            spring: p.spring,
        }
    }
}

/// Any of the thesis's models, for code that picks the model at run time.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum AnyModel {
    /// §2.1.
    SelfBalancing(SelfBalancing),
    /// §2.2.
    ConstantSpeed(ConstantSpeed),
    /// §3.1–3.4.
    Controlled(Controlled),
}

impl AnyModel {
    fn inner(&self) -> &dyn EquationsOfMotion {
        match self {
            AnyModel::SelfBalancing(m) => m,
            AnyModel::ConstantSpeed(m) => m,
            AnyModel::Controlled(m) => m,
        }
    }
}

impl EquationsOfMotion for AnyModel {
    fn kind(&self) -> ModelKind {
        self.inner().kind()
    }
    fn delay(&self) -> f64 {
        self.inner().delay()
    }
    fn separate_delays(&self) -> Option<(f64, f64)> {
        self.inner().separate_delays()
    }
    fn several_delays(&self) -> Option<SeveralDelays> {
        self.inner().several_delays()
    }
    fn lag_components(&self) -> usize {
        self.inner().lag_components()
    }
    fn dim(&self) -> usize {
        self.inner().dim()
    }
    fn state_names(&self) -> &'static [&'static str] {
        self.inner().state_names()
    }
    fn rest_state(&self, phi: f64, x: &mut [f64]) {
        self.inner().rest_state(phi, x)
    }
    #[inline]
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        lag: Option<Lag<'_>>,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        match self {
            AnyModel::SelfBalancing(m) => m.rhs(t, x, lag, dx),
            AnyModel::ConstantSpeed(m) => m.rhs(t, x, lag, dx),
            AnyModel::Controlled(m) => m.rhs(t, x, lag, dx),
        }
    }
    fn outputs(&self, t: f64, x: &[f64], lag: Option<Lag<'_>>) -> Outputs {
        self.inner().outputs(t, x, lag)
    }
    fn initial_state(&self, params: &Params) -> Vec<f64> {
        self.inner().initial_state(params)
    }
    fn stiffness_rate(&self) -> f64 {
        self.inner().stiffness_rate()
    }
    fn states_jump(&self) -> bool {
        self.inner().states_jump()
    }
    fn jump(&self, x_left: &[f64], lag_left: &[f64], lag_right: &[f64], x_right: &mut [f64]) {
        self.inner().jump(x_left, lag_left, lag_right, x_right)
    }
    fn jump_at(
        &self,
        t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) {
        self.inner()
            .jump_at(t, x_left, lag_left, lag_right, x_right)
    }
}
