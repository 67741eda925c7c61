//! What every analysis supports, declared once: each model variant × analysis either works
//! or is refused with one line naming the analysis, the variant and why; and which face
//! (the CLI, Python, Dask, the explorer) offers each analysis under what name.
//!
//! A face asks [`require`] before it calls an analysis, so a refusal reads the same from
//! every face (exit 2 from the CLI, `ParamError` in Python, HTTP 400 from the explorer);
//! `docs/capabilities.md` is [`markdown`] (a test fails when it is out of date), and the
//! capability-matrix tests enumerate [`Analysis::ALL`] × [`Variant::ALL`] × the faces from
//! here.
//!
//! ```
//! use wobble::capability::{require, support, Analysis, Variant};
//! use wobble::{ModelKind, Params};
//!
//! let damped = Params { c_t: 1.0, ..Params::default() };
//! assert!(require(Analysis::Basin, ModelKind::DelayedPd, &damped).is_ok());
//! let e = require(Analysis::Orbits, ModelKind::DelayedPd, &damped).unwrap_err();
//! assert!(e.to_string().starts_with("orbits: model delayed-pd with c_t > 0: "));
//! assert!(support(Analysis::Portrait, Variant::undamped(ModelKind::Pd)).is_err());
//! ```

use crate::controller::Kernel;
use crate::model::ModelKind;
use crate::options::Face;
use crate::params::Params;
use std::fmt;

/// An analysis, as the faces name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Analysis {
    /// Linear stability: verdict, characteristic roots, critical values.
    Stability,
    /// A simulation of the nonlinear equations of motion.
    Simulate,
    /// A two-parameter stability chart.
    Chart,
    /// The equilibria of the self-balancing boards.
    Equilibria,
    /// Phase portraits and domains of the constant-speed board.
    Portrait,
    /// Bifurcation diagrams of the equilibria.
    Bifurcation,
    /// Periodic orbits of the delayed skater (Fourier collocation, continuation).
    Orbits,
    /// The Hopf normal form (first Lyapunov coefficient) of the delayed skater.
    Hopf,
    /// Safe-push maps.
    Basin,
    /// Forward/backward sweeps of the steady wobble amplitude.
    Amplitude,
    /// The best gains for the largest delay margin, the stable gain area, the highest speed.
    Design,
    /// An ensemble of runs under a random disturbance torque.
    Ensemble,
    /// The fall probability over two parameters.
    FallMap,
}

impl Analysis {
    /// Every analysis, in the order of the capability table.
    pub const ALL: [Analysis; 13] = [
        Analysis::Stability,
        Analysis::Simulate,
        Analysis::Chart,
        Analysis::Equilibria,
        Analysis::Portrait,
        Analysis::Bifurcation,
        Analysis::Orbits,
        Analysis::Hopf,
        Analysis::Basin,
        Analysis::Amplitude,
        Analysis::Design,
        Analysis::Ensemble,
        Analysis::FallMap,
    ];

    /// Its name: the first word of every refusal, the key of `/api/meta`'s options.
    pub fn name(self) -> &'static str {
        match self {
            Analysis::Stability => "stability",
            Analysis::Simulate => "simulate",
            Analysis::Chart => "chart",
            Analysis::Equilibria => "equilibria",
            Analysis::Portrait => "portrait",
            Analysis::Bifurcation => "bifurcation",
            Analysis::Orbits => "orbits",
            Analysis::Hopf => "hopf",
            Analysis::Basin => "basin",
            Analysis::Amplitude => "amplitude",
            Analysis::Design => "design",
            Analysis::Ensemble => "ensemble",
            Analysis::FallMap => "fall_map",
        }
    }

    /// The analysis of this name ([`Analysis::name`]).
    pub fn named(name: &str) -> Option<Analysis> {
        Analysis::ALL.into_iter().find(|a| a.name() == name)
    }

    /// How face `face` offers it (the command, function or endpoint), or why it does not.
    pub fn on(self, face: Face) -> Result<&'static str, &'static str> {
        use Analysis::*;
        const ONE_CALL: &str = "one call of one process: nothing to cut into tiles";
        const CLI_ONLY: &str = "a figure of the thesis's §2, drawn by the command line";
        const NOT_PAGE: &str = "the explorer's page draws stability, charts and simulations";
        match face {
            Face::Cli => Ok(match self {
                Stability => "wobble stability",
                Simulate => "wobble simulate",
                Chart => "wobble chart",
                Equilibria => "wobble equilibria",
                Portrait => "wobble portrait",
                Bifurcation => "wobble bifurcation",
                Orbits => "wobble orbits",
                Hopf => "wobble hopf",
                Basin => "wobble basin",
                Amplitude => "wobble amplitude",
                Design => "wobble design",
                Ensemble => "wobble ensemble",
                FallMap => "wobble ensemble --x … --y …",
            }),
            Face::Python => match self {
                Stability => Ok("wobble.stability"),
                Simulate => Ok("wobble.simulate"),
                Chart => Ok("wobble.sweep"),
                Equilibria => Ok("wobble.equilibria"),
                Portrait | Bifurcation => Err(CLI_ONLY),
                Orbits => Ok("wobble.orbits"),
                Hopf => Ok("wobble.hopf"),
                Basin => Ok("wobble.basin"),
                Amplitude => Ok("wobble.amplitude"),
                Design => Ok("wobble.design"),
                Ensemble => Ok("wobble.ensemble"),
                FallMap => Ok("wobble.fall_map"),
            },
            Face::Distributed => match self {
                Chart => Ok("wobble.distributed.sweep"),
                Basin => Ok("wobble.distributed.basin"),
                Amplitude => Ok("wobble.distributed.amplitude"),
                Ensemble => Ok("wobble.distributed.ensemble"),
                FallMap => Ok("wobble.distributed.fall_map"),
                Portrait | Bifurcation => Err(CLI_ONLY),
                _ => Err(ONE_CALL),
            },
            Face::Explorer => match self {
                Stability => Ok("/api/stability"),
                Simulate => Ok("/api/simulate"),
                Chart => Ok("/api/chart"),
                _ => Err(NOT_PAGE),
            },
        }
    }
}

impl fmt::Display for Analysis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A form of the skater's controller beyond the thesis's PD law through one delay τ
/// (3.4.1) (issue 27, [`crate::controller`]): the third axis of a [`Variant`]. Each is given
/// by parameter keys ([`ControllerForm::given_by`]) or, for a user law, by a Python
/// `wobble.Controller`; which analysis takes which is the one table of this module
/// ([`takes`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ControllerForm {
    /// Separate reflex delays τ_P ≠ τ or τ_D ≠ τ ([`Params::separate_delays`]).
    SeparateDelays,
    /// A gamma kernel of mean τ and order n (a distributed delay; an ODE with n extra states).
    Gamma,
    /// A uniform window of width w about τ (a distributed delay with the two lags τ ∓ w/2).
    Window,
    /// A torque limit M_max (smooth or hard) or a sensory dead zone φ₀.
    Limits,
    /// A user law given as terms m_c = Σ g_k s_k(t − τ_k) ([`crate::controller::TermsLaw`]).
    Terms,
    /// A user law given as a Python callable of the lagged states (no C(λ)).
    Callable,
}

impl ControllerForm {
    /// Every form, in the order of the capability table's columns.
    pub const ALL: [ControllerForm; 6] = [
        ControllerForm::SeparateDelays,
        ControllerForm::Gamma,
        ControllerForm::Window,
        ControllerForm::Limits,
        ControllerForm::Terms,
        ControllerForm::Callable,
    ];

    const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Its name: `separate-delays`, `gamma`, `window`, `limits`, `terms`, `callable`.
    pub fn name(self) -> &'static str {
        match self {
            ControllerForm::SeparateDelays => "separate-delays",
            ControllerForm::Gamma => "gamma",
            ControllerForm::Window => "window",
            ControllerForm::Limits => "limits",
            ControllerForm::Terms => "terms",
            ControllerForm::Callable => "callable",
        }
    }

    /// How a variant's name says it: `separate delays τ_P, τ_D`, `a gamma kernel`, ….
    pub fn phrase(self) -> &'static str {
        match self {
            ControllerForm::SeparateDelays => "separate delays τ_P, τ_D",
            ControllerForm::Gamma => "a gamma kernel",
            ControllerForm::Window => "a window kernel",
            ControllerForm::Limits => "torque limits",
            ControllerForm::Terms => "a terms law",
            ControllerForm::Callable => "a callable law",
        }
    }

    /// Whether it is a user law (an object handed to the analysis, not parameters).
    pub fn is_user_law(self) -> bool {
        matches!(self, ControllerForm::Terms | ControllerForm::Callable)
    }

    /// Whether face `face` takes this form: the parameter forms on every face (its
    /// parameters); a terms law from Python (a `wobble.Controller(terms=…)`) and the
    /// command line (`--term`, a parameter file's `[controller] terms`:
    /// [`crate::controller::TERMS`]); a callable from Python only. A user law is an
    /// argument of the analyses that take one ([`offered`]).
    pub fn on(self, face: Face) -> Result<(), &'static str> {
        match (self, face) {
            (f, _) if !f.is_user_law() => Ok(()),
            (_, Face::Python) | (ControllerForm::Terms, Face::Cli) => Ok(()),
            (ControllerForm::Terms, Face::Distributed) => Err(TERMS_PLAN),
            (ControllerForm::Terms, _) => Err(TERMS_QUERY),
            _ => Err(CALLABLE_PYTHON),
        }
    }

    /// What selects it: the parameter keys, the command line's argument, or the Python
    /// object.
    pub fn given_by(self) -> String {
        use crate::controller::TERMS;
        match self {
            ControllerForm::SeparateDelays => "`tau_P` or `tau_D` ≠ `tau`".into(),
            ControllerForm::Gamma => "`kernel = \"gamma\"`, `kernel_order`".into(),
            ControllerForm::Window => "`kernel = \"window\"`, `window`".into(),
            ControllerForm::Limits => "`M_max` (and `saturation`) or `phi_0`".into(),
            ControllerForm::Terms => format!(
                "`--{} {}` (repeated) or a parameter file's `[controller] {}`; \
                 `wobble.Controller(terms=…)` (Rust: `TermsLaw`)",
                TERMS.key, TERMS.value_name, TERMS.toml_key
            ),
            ControllerForm::Callable => "`wobble.Controller(law=…, lags=…)`".into(),
        }
    }
}

/// The controller forms of a [`Variant`]: none (the thesis's law), or a set of them (a gamma
/// kernel with torque limits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Forms(u8);

impl Forms {
    /// The thesis's law: no form beyond it.
    pub const NONE: Forms = Forms(0);

    /// These forms and `f`.
    pub const fn with(self, f: ControllerForm) -> Forms {
        Forms(self.0 | f.bit())
    }

    /// Whether `f` is one of them.
    pub const fn contains(self, f: ControllerForm) -> bool {
        self.0 & f.bit() != 0
    }

    /// Whether there is none (the thesis's law).
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The forms, in the order of [`ControllerForm::ALL`].
    pub fn iter(self) -> impl Iterator<Item = ControllerForm> {
        ControllerForm::ALL
            .into_iter()
            .filter(move |f| self.contains(*f))
    }
}

/// A model variant: the model, whether its trucks are damped (c_t > 0, which makes the
/// board's tilt β a state of the rigid, PD and delayed skaters; docs/damping.md), and the
/// skater's controller forms beyond the thesis's law ([`ControllerForm`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variant {
    /// The model.
    pub model: ModelKind,
    /// Damped trucks, c_t > 0.
    pub damped: bool,
    /// The controller's forms beyond the thesis's law (none: the thesis's).
    pub controller: Forms,
}

impl Variant {
    /// Every variant the capability matrix runs: the five models with the thesis's law, the
    /// three with a board balance (rigid, pd, delayed-pd) also on damped trucks (the
    /// self-balancing boards have no board torque balance for a damper to act on: c_t > 0
    /// there is a parameter error), and the undamped delayed skater with each controller
    /// form ([`ControllerForm::ALL`]; the forms belong to it, [`support`] refuses them
    /// elsewhere, and combine as their cells do: a gamma kernel with limits needs both).
    pub const ALL: [Variant; 14] = [
        Variant::undamped(ModelKind::SelfBalancing),
        Variant::undamped(ModelKind::ConstantSpeed),
        Variant::undamped(ModelKind::Rigid),
        Variant::damped(ModelKind::Rigid),
        Variant::undamped(ModelKind::Pd),
        Variant::damped(ModelKind::Pd),
        Variant::undamped(ModelKind::DelayedPd),
        Variant::damped(ModelKind::DelayedPd),
        Variant::undamped(ModelKind::DelayedPd).with(ControllerForm::SeparateDelays),
        Variant::undamped(ModelKind::DelayedPd).with(ControllerForm::Gamma),
        Variant::undamped(ModelKind::DelayedPd).with(ControllerForm::Window),
        Variant::undamped(ModelKind::DelayedPd).with(ControllerForm::Limits),
        Variant::undamped(ModelKind::DelayedPd).with(ControllerForm::Terms),
        Variant::undamped(ModelKind::DelayedPd).with(ControllerForm::Callable),
    ];

    /// The model on undamped trucks (the thesis), with the thesis's law.
    pub const fn undamped(model: ModelKind) -> Variant {
        Variant {
            model,
            damped: false,
            controller: Forms::NONE,
        }
    }

    /// The model on damped trucks, with the thesis's law.
    pub const fn damped(model: ModelKind) -> Variant {
        Variant {
            model,
            damped: true,
            controller: Forms::NONE,
        }
    }

    /// This variant with the controller form `f` too.
    pub const fn with(self, f: ControllerForm) -> Variant {
        Variant {
            controller: self.controller.with(f),
            ..self
        }
    }

    /// The variant of `model` at parameters `p`: damped when c_t > 0; separate delays
    /// (read for the delayed skater, the one model with a delay), a kernel, torque limits
    /// as `p` gives them. (A user law is no parameter: [`Variant::with`] it.)
    pub fn of(model: ModelKind, p: &Params) -> Variant {
        let mut v = Variant {
            model,
            damped: p.c_t > 0.0,
            controller: Forms::NONE,
        };
        if model.is_delayed() && p.separate_delays().is_some() {
            v = v.with(ControllerForm::SeparateDelays);
        }
        match p.kernel {
            Kernel::Fixed => {}
            Kernel::Gamma => v = v.with(ControllerForm::Gamma),
            Kernel::Window => v = v.with(ControllerForm::Window),
        }
        if p.has_limits() {
            v = v.with(ControllerForm::Limits);
        }
        v
    }

    /// Its label in tables and JSON: the model and what it has beyond the thesis's
    /// undamped board and law, `delayed-pd`, `pd with c_t > 0`, `delayed-pd with a gamma
    /// kernel and torque limits` (its [`fmt::Display`] without `model `).
    pub fn label(self) -> String {
        let mut extras: Vec<&str> = Vec::new();
        if self.damped {
            extras.push("c_t > 0");
        }
        extras.extend(self.controller.iter().map(ControllerForm::phrase));
        if extras.is_empty() {
            self.model.to_string()
        } else {
            format!("{} with {}", self.model, extras.join(" and "))
        }
    }
}

impl fmt::Display for Variant {
    /// `model delayed-pd`, `model delayed-pd with c_t > 0`, `model delayed-pd with a gamma
    /// kernel`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "model {}", self.label())
    }
}

/// An analysis that does not take a model variant: one line, the same from every face.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{analysis}: {variant}: {why}")]
pub struct Unsupported {
    /// The analysis.
    pub analysis: Analysis,
    /// The variant asked for.
    pub variant: Variant,
    /// Why, and what to use instead.
    pub why: &'static str,
}

const SELF_BALANCING_ONLY: &str = "the equilibria of (2.1.38)/(2.2.9) are of the self-balancing boards (a controlled skater's straight motion is its one equilibrium); use model constant-speed or self-balancing";
const PORTRAIT_PLANAR: &str =
    "phase portraits are of the planar constant-speed model (2.2.9); use model constant-speed";
const DELAYED_ONLY_ORBITS: &str =
    "periodic orbits are computed for the delayed PD skater only; use model delayed-pd";
const ORBITS_UNDAMPED: &str = "the Fourier collocation of the neutral (3.4.3) is derived for the undamped board only: c_t must be 0 (simulation, stability, charts, basin and hopf take c_t > 0)";
const DELAYED_ONLY_HOPF: &str =
    "the Hopf normal form is computed for the delayed PD skater only; use model delayed-pd";
const CONTROLLED_ONLY: &str =
    "a push or a steady wobble needs the skater's controller; use model pd or delayed-pd";
const DELAYED_ONLY_DESIGN: &str =
    "design maximises the delay margin, so it needs the delayed PD skater; use model delayed-pd";
const NOISE_UNDAMPED: &str = "the noisy runs (difference-operator form of the neutral (3.4.3)) are derived for the undamped board only: c_t must be 0";

const FORMS_DELAYED: &str = "separate delays, kernels, torque limits and user laws are forms of the delayed skater's controller: use model delayed-pd";
const FORMS_UNDAMPED: &str =
    "the controller's forms are derived for the undamped board only: c_t must be 0";
const FIXED_DELAY: &str =
    "derived for the fixed delay τ of (3.4.1): leave kernel, kernel_order and window out";
const UNLIMITED: &str =
    "it linearises or expands the unlimited law (3.4.1): leave M_max, saturation and phi_0 out";
const PD_LAW: &str =
    "derived for the parameters' PD law: give it by P, D and tau (tau_P, tau_D, kernel, M_max)";
const NO_CONTROLLER: &str = "the self-balancing boards have no controller";
const CALLABLE_PYTHON: &str = "a callable law is a Python function (wobble.Controller(law=…)); this face takes it from no other";
const TERMS_PLAN: &str = "a plan's tiles are rebuilt from its parameters on each worker, so it takes the parameters' law (give a terms law to the local call, or to the command line's --term)";
const TERMS_QUERY: &str = "the explorer takes the law from the parameters of its query (give a terms law to the command line's --term or to Python)";

/// A cell of the controller table: the form is taken, or refused with the reason.
type Cell = Result<(), &'static str>;
const OK: Cell = Ok(());
const FIX: Cell = Err(FIXED_DELAY);
const LIM: Cell = Err(UNLIMITED);
const LAW: Cell = Err(PD_LAW);
const NON: Cell = Err(NO_CONTROLLER);

/// Which analysis takes which controller form, declared once: one row per analysis, one
/// column per [`ControllerForm`] (in the order of [`ControllerForm::ALL`]). A change of
/// what an analysis takes is one cell here.
#[rustfmt::skip]
const CONTROLLERS: [(Analysis, [Cell; 6]); 13] = [
    //                         separate gamma window limits terms callable
    (Analysis::Stability,   [OK,  OK,  OK,  OK,  OK,  OK ]),
    (Analysis::Simulate,    [OK,  OK,  OK,  OK,  OK,  OK ]),
    (Analysis::Chart,       [OK,  OK,  OK,  OK,  LAW, LAW]),
    (Analysis::Equilibria,  [NON, NON, NON, NON, NON, NON]),
    (Analysis::Portrait,    [NON, NON, NON, NON, NON, NON]),
    (Analysis::Bifurcation, [NON, NON, NON, NON, NON, NON]),
    (Analysis::Orbits,      [OK,  FIX, FIX, LIM, LAW, LAW]),
    (Analysis::Hopf,        [OK,  OK,  OK,  LIM, LAW, LAW]),
    (Analysis::Basin,       [OK,  OK,  OK,  OK,  OK,  OK ]),
    (Analysis::Amplitude,   [OK,  OK,  OK,  OK,  LAW, LAW]),
    (Analysis::Design,      [OK,  OK,  OK,  LIM, LAW, LAW]),
    (Analysis::Ensemble,    [OK,  OK,  OK,  OK,  OK,  OK ]),
    (Analysis::FallMap,     [OK,  OK,  OK,  OK,  LAW, LAW]),
];

/// Whether `analysis` takes the controller form `form` ([`ControllerForm`]): `Err(why)`
/// when it does not. The one table of the controller axis; [`support`] asks it for each
/// form of a variant.
pub fn takes(analysis: Analysis, form: ControllerForm) -> Result<(), &'static str> {
    let col = ControllerForm::ALL
        .iter()
        .position(|f| *f == form)
        .expect("every form is a column");
    CONTROLLERS
        .iter()
        .find(|(a, _)| *a == analysis)
        .map_or(Ok(()), |(_, row)| row[col])
}

/// Whether `analysis` takes a user control law ([`crate::controller::Controller`] in place
/// of the parameters' PD law) in some form, a terms law or a callable ([`takes`]):
/// stability ([`crate::linear::law::stability_with`]; a callable by its linearisation),
/// simulate ([`crate::simulate::SimProblem::controller`]), basin
/// ([`crate::basin::BasinOptions::law`]) and ensemble ([`crate::noise::EnsembleOptions::law`],
/// a law of one lag). A face that takes a user law takes it as an argument of exactly these
/// analyses ([`offered`]).
pub fn takes_user_law(analysis: Analysis) -> bool {
    takes(analysis, ControllerForm::Terms).is_ok()
        || takes(analysis, ControllerForm::Callable).is_ok()
}

/// Refuse a user terms law for `analysis` of `model` at `p` ([`require_variant`] of
/// [`Variant::of`] with [`ControllerForm::Terms`]): what a face asks before it hands a law
/// to an analysis. (The parameters' own law keys a user law replaces are refused by
/// [`crate::controller::user_law_params`].)
///
/// ```
/// use wobble::capability::{require_user_law, Analysis};
/// use wobble::{ModelKind, Params};
/// let p = Params::default();
/// assert!(require_user_law(Analysis::Stability, ModelKind::DelayedPd, &p).is_ok());
/// assert!(require_user_law(Analysis::Basin, ModelKind::DelayedPd, &p).is_ok());
/// let e = require_user_law(Analysis::Orbits, ModelKind::DelayedPd, &p).unwrap_err();
/// assert!(e.to_string().starts_with("orbits: model delayed-pd with a terms law: derived for"));
/// ```
pub fn require_user_law(
    analysis: Analysis,
    model: ModelKind,
    p: &Params,
) -> Result<(), Unsupported> {
    require_variant(analysis, Variant::of(model, p).with(ControllerForm::Terms))
}

/// Whether `analysis` takes the PD skater through a distributed reflex delay (a gamma
/// kernel or a uniform window, [`crate::controller`]): stability and charts (the retarded
/// characteristic function, [`crate::linear::distributed`]), design (the mean-delay margin
/// with the kernel's shape kept, [`crate::linear::distributed::delay_margin`]),
/// simulations (the chain of lags, or two constant delays), the Hopf normal form (the
/// kernel's transfer function in [`crate::orbits::SkaterTilt`]), and the analyses made of
/// simulations — basin, amplitude, ensemble and fall map — whose gamma skater is an ODE
/// with n extra states (the window: [`takes_window_kernel`]). The table's gamma column
/// ([`takes`]); the others (orbits) are derived for the fixed delay and refuse.
pub fn takes_distributed_delay(analysis: Analysis) -> bool {
    takes(analysis, ControllerForm::Gamma).is_ok()
}

/// Whether `analysis` takes the uniform window kernel, a delay equation with the two lags
/// τ ∓ w/2 (`wobble_ode::solve_multi_delay`): stability, charts, design, simulate, hopf,
/// the basin maps and amplitude sweeps made of its simulations (each push a run to the
/// horizon; the sweeps' windows continued through both lags, [`crate::amplitude`]) and the
/// noisy runs of ensemble and fall map (the far lag on their grid, the near one
/// interpolated, [`crate::noise`]). The table's window column.
pub fn takes_window_kernel(analysis: Analysis) -> bool {
    takes(analysis, ControllerForm::Window).is_ok()
}

/// Whether `analysis` takes the skater's torque limits (M_max, the dead zone φ₀;
/// [`crate::controller::Limits`]): every analysis made of simulations — simulate, basin,
/// amplitude, and the noisy runs of ensemble and fall map, whose difference operator
/// z = σ + α_V θ_a cos φ sin β holds for the limited torque too ([`crate::noise`]) — and
/// the linear analyses that say what the limits do to them: stability (its report's note)
/// and the chart (the same note, [`crate::sweep::SweepOptions::notes`]; inside the limits
/// the linearisation is unchanged). The others (design, hopf, orbits) linearise or expand
/// the unlimited law into results that would not say so, and refuse. The table's limits
/// column.
pub fn takes_limits(analysis: Analysis) -> bool {
    takes(analysis, ControllerForm::Limits).is_ok()
}

/// Whether `analysis` takes the PD skater with separate reflex delays τ_P ≠ τ or τ_D ≠ τ
/// ([`Params::separate_delays`]): stability and charts (the two-delay characteristic
/// function, [`crate::linear::two_delays`]), simulations (several constant delays,
/// `wobble_ode::solve_multi_delay`), design (the margin along the ray τ_P/τ_D), basin
/// maps (each push a simulation with the two delays, to the horizon), amplitude sweeps
/// (windows of whole multiples of τ_D, the neutral lag, continued as one run,
/// [`crate::amplitude`]), the noisy runs of ensemble and fall map (the neutral lag τ_D on
/// their grid, τ_P interpolated, [`crate::noise`]), the Hopf normal form (the two-delay
/// characteristic function's crossing, the tilt equation's arguments at the two lags,
/// [`crate::orbits::SkaterTilt`]) and the periodic orbits (the collocation's two shifts,
/// [`crate::orbits`]). The table's separate-delays column; every analysis made for the
/// delayed skater takes it.
pub fn takes_separate_delays(analysis: Analysis) -> bool {
    takes(analysis, ControllerForm::SeparateDelays).is_ok()
}

/// Whether `analysis` takes `variant`: its model and trucks, then — the controller's forms
/// being the undamped delayed skater's — each of its controller forms ([`takes`]).
/// `Err(why)` when it does not. It answers every variant, also those [`Variant::ALL`] leaves
/// out (a form on another model or on damped trucks).
pub fn support(analysis: Analysis, variant: Variant) -> Result<(), &'static str> {
    support_model(analysis, variant)?;
    if variant.controller.is_empty() {
        return Ok(());
    }
    if variant.model != ModelKind::DelayedPd {
        return Err(FORMS_DELAYED);
    }
    if variant.damped {
        return Err(FORMS_UNDAMPED);
    }
    variant
        .controller
        .iter()
        .try_for_each(|f| takes(analysis, f))
}

/// Whether `analysis` takes `variant`'s model and trucks (whatever its controller).
fn support_model(analysis: Analysis, variant: Variant) -> Result<(), &'static str> {
    use Analysis::*;
    use ModelKind::*;
    let m = variant.model;
    match analysis {
        Stability | Simulate | Chart => Ok(()),
        Equilibria | Bifurcation => match m {
            SelfBalancing | ConstantSpeed => Ok(()),
            _ => Err(SELF_BALANCING_ONLY),
        },
        Portrait => match m {
            ConstantSpeed => Ok(()),
            _ => Err(PORTRAIT_PLANAR),
        },
        Orbits => match (m, variant.damped) {
            (DelayedPd, false) => Ok(()),
            (DelayedPd, true) => Err(ORBITS_UNDAMPED),
            _ => Err(DELAYED_ONLY_ORBITS),
        },
        Hopf => match m {
            DelayedPd => Ok(()),
            _ => Err(DELAYED_ONLY_HOPF),
        },
        Basin | Amplitude => match m {
            Pd | DelayedPd => Ok(()),
            _ => Err(CONTROLLED_ONLY),
        },
        Design => match m {
            DelayedPd => Ok(()),
            _ => Err(DELAYED_ONLY_DESIGN),
        },
        Ensemble | FallMap => match variant.damped {
            false => Ok(()),
            true => Err(NOISE_UNDAMPED),
        },
    }
}

/// Refuse `model` at `p` for `analysis` if it does not take the variant
/// [`Variant::of`] reads from `p` — its model and trucks, its separate delays, kernel or
/// torque limits ([`support`]): what every face asks before it runs an analysis.
///
/// ```
/// use wobble::capability::{require, Analysis};
/// use wobble::{ModelKind, Params};
/// let p = Params { tau_P: Some(0.1), ..Params::default() };
/// assert!(require(Analysis::Stability, ModelKind::DelayedPd, &p).is_ok());
/// assert!(require(Analysis::Ensemble, ModelKind::DelayedPd, &p).is_ok());
/// let mut g = Params::default();
/// g.apply_overrides(&["kernel=gamma", "kernel_order=2"]).unwrap();
/// let e = require(Analysis::Orbits, ModelKind::DelayedPd, &g).unwrap_err();
/// assert_eq!(
///     e.to_string(),
///     "orbits: model delayed-pd with a gamma kernel: derived for the fixed delay τ of \
///      (3.4.1): leave kernel, kernel_order and window out"
/// );
/// ```
pub fn require(analysis: Analysis, model: ModelKind, p: &Params) -> Result<(), Unsupported> {
    require_variant(analysis, Variant::of(model, p))
}

/// Refuse `variant` for `analysis` ([`support`]) in one line naming both and why: what a
/// face asks with a variant it builds itself (a user law: [`Variant::with`]).
pub fn require_variant(analysis: Analysis, variant: Variant) -> Result<(), Unsupported> {
    support(analysis, variant).map_err(|why| Unsupported {
        analysis,
        variant,
        why,
    })
}

/// Whether face `face` can hand `analysis` the variant `variant` at all — so that the
/// analysis works or refuses it in the library's words ([`support`]): the face offers the
/// analysis ([`Analysis::on`]) and each controller form ([`ControllerForm::on`]); a user
/// law, an argument of a call (Python's `controller=`, the command line's `--term`), only
/// to the analyses that take one ([`takes_user_law`]).
/// Model, trucks and the parameter forms reach every analysis a face offers.
pub fn offered(analysis: Analysis, variant: Variant, face: Face) -> Result<(), &'static str> {
    analysis.on(face)?;
    for f in variant.controller.iter() {
        f.on(face)?;
        if f.is_user_law() && !takes_user_law(analysis) {
            return Err(ARGUMENT_WHERE_TAKEN);
        }
    }
    Ok(())
}

/// The entries of face `face` that take the user law `form` ([`offered`] for
/// [`Variant`]s of the undamped delayed skater with it): on the command line `wobble
/// stability`, `wobble simulate`, `wobble basin` and `wobble ensemble` take a terms law
/// (`--term`, a parameter file's `[controller] terms`); what a refusal of a file's terms
/// elsewhere names ([`crate::resolve::resolve`]).
///
/// ```
/// use wobble::capability::{user_law_entries, ControllerForm};
/// use wobble::options::Face;
/// assert_eq!(
///     user_law_entries(ControllerForm::Terms, Face::Cli),
///     ["wobble stability", "wobble simulate", "wobble basin", "wobble ensemble"]
/// );
/// assert!(user_law_entries(ControllerForm::Callable, Face::Cli).is_empty());
/// ```
pub fn user_law_entries(form: ControllerForm, face: Face) -> Vec<&'static str> {
    let v = Variant::undamped(ModelKind::DelayedPd).with(form);
    Analysis::ALL
        .into_iter()
        .filter(|a| offered(*a, v, face).is_ok() && support(*a, v).is_ok())
        .filter_map(|a| a.on(face).ok())
        .collect()
}

const ARGUMENT_WHERE_TAKEN: &str =
    "a user law is an argument of the analyses that take one (stability, simulate, basin, ensemble)";

/// The capability table as JSON (`/api/meta`, Python's `wobble.capabilities()`): per
/// analysis, per variant label ([`Variant::label`], every one of [`Variant::ALL`]) `true` or
/// the reason, and per face the entry (with the variants it cannot give the analysis and
/// why, [`offered`]) or the reason the face leaves the analysis out.
pub fn to_json() -> serde_json::Value {
    let mut out = serde_json::Map::new();
    for a in Analysis::ALL {
        let variants: serde_json::Map<String, serde_json::Value> = Variant::ALL
            .iter()
            .map(|v| {
                let cell = match support(a, *v) {
                    Ok(()) => serde_json::Value::Bool(true),
                    Err(why) => serde_json::Value::String(why.into()),
                };
                (v.label(), cell)
            })
            .collect();
        let faces: serde_json::Map<String, serde_json::Value> = Face::ALL
            .iter()
            .map(|f| {
                let cell = match a.on(*f) {
                    Ok(entry) => {
                        let omitted: serde_json::Map<String, serde_json::Value> = Variant::ALL
                            .iter()
                            .filter_map(|v| {
                                offered(a, *v, *f)
                                    .err()
                                    .map(|why| (v.label(), serde_json::Value::from(why)))
                            })
                            .collect();
                        serde_json::json!({ "entry": entry, "omitted_variants": omitted })
                    }
                    Err(why) => serde_json::json!({ "omitted": why }),
                };
                (f.name().to_string(), cell)
            })
            .collect();
        out.insert(
            a.name().into(),
            serde_json::json!({ "variants": variants, "faces": faces }),
        );
    }
    serde_json::Value::Object(out)
}

/// `docs/capabilities.md`: a table of the model variants with the thesis's law (rows the
/// analyses, columns the variants — ✓ or a numbered reason — and the faces), a table of the
/// controller forms of the undamped delayed skater (columns the forms), and the reasons.
pub fn markdown() -> String {
    let mut reasons: Vec<&'static str> = Vec::new();
    let mut note = |why: &'static str| -> usize {
        match reasons.iter().position(|r| *r == why) {
            Some(i) => i + 1,
            None => {
                reasons.push(why);
                reasons.len()
            }
        }
    };
    let (plain, forms): (Vec<Variant>, Vec<Variant>) = Variant::ALL
        .into_iter()
        .partition(|v| v.controller.is_empty());
    let mut s = String::from(
        "# What each analysis supports\n\n\
         Generated from the library's one declaration (`wobble::capability`; regenerate with \
         `wobble capabilities --markdown > docs/capabilities.md`, a test fails when this file is \
         out of date). ✓: it works; a number: it is refused with that reason, in one line that \
         names the analysis and the variant, the same from every face — exit 2, `ParamError`, \
         HTTP 400. The capability-matrix tests run every cell on every face that can give it.\n\n\
         ## Model variants\n\n\
         Rows: the analyses. Columns: every model variant with the thesis's PD law through one \
         delay τ (3.4.1), then every face (the command, function or endpoint; —: not offered, \
         reason below).\n\n",
    );
    s.push_str("| analysis |");
    for v in &plain {
        s.push_str(&format!(" {} |", v.label()));
    }
    for f in Face::ALL {
        s.push_str(&format!(" {} |", f.name()));
    }
    s.push('\n');
    s.push_str("|---|");
    for _ in 0..plain.len() + Face::ALL.len() {
        s.push_str("---|");
    }
    s.push('\n');
    let mut face_notes: Vec<(Analysis, Face, &'static str)> = Vec::new();
    for a in Analysis::ALL {
        s.push_str(&format!("| {} |", a.name()));
        for v in &plain {
            match support(a, *v) {
                Ok(()) => s.push_str(" ✓ |"),
                Err(why) => s.push_str(&format!(" ({}) |", note(why))),
            }
        }
        for f in Face::ALL {
            match a.on(f) {
                Ok(entry) => s.push_str(&format!(" `{entry}` |")),
                Err(why) => {
                    face_notes.push((a, f, why));
                    s.push_str(" — |");
                }
            }
        }
        s.push('\n');
    }
    let base = Variant::undamped(ModelKind::DelayedPd);
    let elsewhere = support(
        Analysis::Stability,
        Variant::undamped(ModelKind::Pd).with(ControllerForm::Gamma),
    )
    .err()
    .map_or(0, &mut note);
    let damped = support(
        Analysis::Stability,
        Variant::damped(ModelKind::DelayedPd).with(ControllerForm::Gamma),
    )
    .err()
    .map_or(0, &mut note);
    s.push_str(&format!(
        "\n## The skater's controller\n\n\
         Columns: the forms of the controller beyond the thesis's law, each on the undamped \
         {} skater (on another model every form is refused ({elsewhere}), on damped trucks \
         ({damped})). Forms combine as their cells do: a gamma kernel with torque limits is \
         taken where both are.\n\n| analysis |",
        base.model
    ));
    for v in &forms {
        let f: Vec<&str> = v.controller.iter().map(ControllerForm::phrase).collect();
        s.push_str(&format!(" {} |", f.join(", ")));
    }
    s.push_str("\n|---|");
    for _ in &forms {
        s.push_str("---|");
    }
    s.push('\n');
    for a in Analysis::ALL {
        s.push_str(&format!("| {} |", a.name()));
        for v in &forms {
            match support(a, *v) {
                Ok(()) => s.push_str(" ✓ |"),
                Err(why) => s.push_str(&format!(" ({}) |", note(why))),
            }
        }
        s.push('\n');
    }
    s.push_str("\nThe forms, how they are given, and the faces that take them:\n\n");
    for f in ControllerForm::ALL {
        let faces: Vec<String> = Face::ALL
            .iter()
            .map(|x| match f.on(*x) {
                Ok(()) => x.name().to_string(),
                Err(_) => format!("~~{}~~", x.name()),
            })
            .collect();
        s.push_str(&format!(
            "- `{}`, {}: {} ({})\n",
            f.name(),
            f.phrase(),
            f.given_by(),
            faces.join(", ")
        ));
    }
    s.push_str("\nA struck-out face does not take the form:\n\n");
    let mut why_not: Vec<&'static str> = Vec::new();
    for f in ControllerForm::ALL {
        for x in Face::ALL {
            if let Err(why) = f.on(x) {
                if !why_not.contains(&why) {
                    why_not.push(why);
                    let which: Vec<String> = ControllerForm::ALL
                        .iter()
                        .flat_map(|g| Face::ALL.iter().map(move |y| (*g, *y)))
                        .filter(|(g, y)| g.on(*y) == Err(why))
                        .map(|(g, y)| format!("{} on {}", g.name(), y.name()))
                        .collect();
                    s.push_str(&format!("- {why}: {}.\n", which.join(", ")));
                }
            }
        }
    }
    s.push_str(&format!(
        "\nA user law is an argument of the analyses that take one only ({}); elsewhere no \
         face can give it.\n",
        Analysis::ALL
            .iter()
            .filter(|a| takes_user_law(**a))
            .map(|a| a.name())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    s.push_str("\nWhy a variant is refused:\n\n");
    for (i, r) in reasons.iter().enumerate() {
        s.push_str(&format!("{}. {r}\n", i + 1));
    }
    s.push_str("\nWhy a face leaves an analysis out:\n\n");
    let mut seen: Vec<&'static str> = Vec::new();
    for (_, _, why) in &face_notes {
        if !seen.contains(why) {
            seen.push(why);
            let which: Vec<String> = face_notes
                .iter()
                .filter(|(_, _, w)| w == why)
                .map(|(a, f, _)| format!("{a} on {}", f.name()))
                .collect();
            s.push_str(&format!("- {why}: {}.\n", which.join(", ")));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The controller table has one row per analysis, in the order of [`Analysis::ALL`], so
    /// no analysis falls through [`takes`] unanswered.
    #[test]
    fn the_controller_table_has_every_analysis_once_in_order() {
        let rows: Vec<Analysis> = CONTROLLERS.iter().map(|(a, _)| *a).collect();
        assert_eq!(rows, Analysis::ALL);
    }

    /// `support` answers every cell of the whole product — every model, trucks and set of
    /// at most two controller forms — not only [`Variant::ALL`]'s: a form on another model
    /// than the undamped delayed skater is refused with the one reason, after the model's
    /// own refusal; two forms are taken where both are; and every reason is one line.
    #[test]
    fn support_answers_every_cell_of_the_whole_product() {
        let mut sets = vec![Forms::NONE];
        for (i, f) in ControllerForm::ALL.into_iter().enumerate() {
            sets.push(Forms::NONE.with(f));
            for g in &ControllerForm::ALL[i + 1..] {
                sets.push(Forms::NONE.with(f).with(*g));
            }
        }
        let mut cells = 0;
        for a in Analysis::ALL {
            for model in ModelKind::ALL {
                for damped in [false, true] {
                    for forms in &sets {
                        let v = Variant {
                            model,
                            damped,
                            controller: *forms,
                        };
                        let got = support(a, v);
                        let plain = support_model(a, v);
                        if let Err(why) = got {
                            assert!(!why.contains('\n'));
                        }
                        if plain.is_err() {
                            assert_eq!(got, plain, "{a} × {}", v.label());
                        } else if forms.is_empty() {
                            assert_eq!(got, Ok(()));
                        } else if model != ModelKind::DelayedPd {
                            assert_eq!(got, Err(FORMS_DELAYED), "{a} × {}", v.label());
                        } else if damped {
                            assert_eq!(got, Err(FORMS_UNDAMPED), "{a} × {}", v.label());
                        } else {
                            let each: Result<(), &str> = forms.iter().try_for_each(|f| takes(a, f));
                            assert_eq!(got, each, "{a} × {}", v.label());
                        }
                        cells += 1;
                    }
                }
            }
        }
        assert_eq!(cells, 13 * 5 * 2 * (1 + 6 + 15));
    }

    /// A variant's label names each part: `pd with c_t > 0`, `delayed-pd with a gamma kernel
    /// and torque limits`; its Display is `model ` and the label.
    #[test]
    fn a_variant_is_named_by_its_parts() {
        let v = Variant::undamped(ModelKind::DelayedPd)
            .with(ControllerForm::Limits)
            .with(ControllerForm::Gamma);
        assert_eq!(
            v.label(),
            "delayed-pd with a gamma kernel and torque limits"
        );
        assert_eq!(Variant::damped(ModelKind::Pd).label(), "pd with c_t > 0");
        assert_eq!(v.to_string(), format!("model {}", v.label()));
    }
}
