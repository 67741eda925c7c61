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

/// A model variant: the model and whether its trucks are damped (c_t > 0, which makes the
/// board's tilt β a state of the rigid, PD and delayed skaters; docs/damping.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variant {
    /// The model.
    pub model: ModelKind,
    /// Damped trucks, c_t > 0.
    pub damped: bool,
}

impl Variant {
    /// Every variant there is: the five models, and the three with a board balance (rigid,
    /// pd, delayed-pd) on damped trucks. (The self-balancing boards have no board torque
    /// balance for a damper to act on: c_t > 0 there is a parameter error.)
    pub const ALL: [Variant; 8] = [
        Variant::undamped(ModelKind::SelfBalancing),
        Variant::undamped(ModelKind::ConstantSpeed),
        Variant::undamped(ModelKind::Rigid),
        Variant::damped(ModelKind::Rigid),
        Variant::undamped(ModelKind::Pd),
        Variant::damped(ModelKind::Pd),
        Variant::undamped(ModelKind::DelayedPd),
        Variant::damped(ModelKind::DelayedPd),
    ];

    /// The model on undamped trucks (the thesis).
    pub const fn undamped(model: ModelKind) -> Variant {
        Variant {
            model,
            damped: false,
        }
    }

    /// The model on damped trucks.
    pub const fn damped(model: ModelKind) -> Variant {
        Variant {
            model,
            damped: true,
        }
    }

    /// The variant of `model` at parameters `p`.
    pub fn of(model: ModelKind, p: &Params) -> Variant {
        Variant {
            model,
            damped: p.c_t > 0.0,
        }
    }

    /// A short label for tables: `delayed-pd`, `delayed-pd, c_t > 0`.
    pub fn label(self) -> String {
        if self.damped {
            format!("{}, c_t > 0", self.model)
        } else {
            self.model.to_string()
        }
    }
}

impl fmt::Display for Variant {
    /// `model delayed-pd`, `model delayed-pd with c_t > 0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "model {}", self.model)?;
        if self.damped {
            f.write_str(" with c_t > 0")?;
        }
        Ok(())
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

const ONE_DELAY_ONLY: &str = "separate reflex delays (tau_P, tau_D ≠ tau) are taken by stability, chart, simulate and design (its margin along the ray τ_P/τ_D fixed) only; the others are derived for the one delay τ of (3.4.1) (hopf, orbits), integrate in windows continued from the last one whose breakpoints line up with the multiples of one delay only (basin, amplitude), or step a grid on which one lag is a grid point (ensemble, fall map): leave tau_P and tau_D unset or equal to tau";

const FIXED_DELAY_ONLY: &str = "a distributed reflex delay (kernel gamma or window) is taken by stability, chart and simulate, and the gamma kernel also by basin, amplitude, ensemble and fall map; this analysis is derived for the fixed delay τ of (3.4.1): leave kernel, kernel_order and window out";

const ONE_LAG_WINDOW: &str = "the uniform window (kernel window) is a delay equation with the two lags τ ∓ w/2, taken by stability, chart and simulate only: basin and amplitude continue runs through one lag, the noisy runs step a grid with one lag (the gamma kernel, an ODE with n extra states, is taken): use kernel gamma or fixed";

const UNLIMITED_ONLY: &str = "torque limits (M_max, phi_0) are taken by simulate, basin, amplitude, ensemble and fall map, and by stability, which says that the linear analysis is unchanged inside them; this analysis integrates or linearises the unlimited law (3.4.1): leave M_max, saturation and phi_0 out";

const BUILTIN_LAW_ONLY: &str = "a user control law (a `wobble::controller::Controller`: a terms law, a Python callable) is taken by stability, simulate, basin and ensemble only; this analysis is derived for the parameters' PD law (3.4.1): give the law by P, D, tau (tau_P, tau_D, kernel, M_max) instead";

const USER_LAW_DELAYED: &str =
    "a user control law drives the delayed skater (the plant of (3.4.8)): use model delayed-pd";

const USER_LAW_UNDAMPED: &str =
    "a user control law is derived for the undamped board only: c_t must be 0";

/// Whether `analysis` takes a user control law ([`crate::controller::Controller`] in place
/// of the parameters' PD law): stability ([`crate::linear::law::stability_with`]),
/// simulate ([`crate::simulate::SimProblem::controller`]), basin
/// ([`crate::basin::BasinOptions::law`]) and ensemble ([`crate::noise::EnsembleOptions::law`],
/// a law of one lag). The others are derived for the parameters' law and refuse.
pub fn takes_user_law(analysis: Analysis) -> bool {
    use Analysis::*;
    matches!(analysis, Stability | Simulate | Basin | Ensemble)
}

/// Refuse a user control law for `analysis` of `model` at `p` when the analysis does not
/// take one ([`takes_user_law`]), the model is not the delayed skater, or the trucks are
/// damped: what a face asks before it hands a law to an analysis. (The parameters' own law
/// keys a user law replaces are refused by [`crate::controller::user_law_params`].)
///
/// ```
/// use wobble::capability::{require_user_law, Analysis};
/// use wobble::{ModelKind, Params};
/// let p = Params::default();
/// assert!(require_user_law(Analysis::Stability, ModelKind::DelayedPd, &p).is_ok());
/// let e = require_user_law(Analysis::Basin, ModelKind::DelayedPd, &p).unwrap_err();
/// assert!(e.to_string().starts_with("basin: model delayed-pd: a user control law"));
/// ```
pub fn require_user_law(
    analysis: Analysis,
    model: ModelKind,
    p: &Params,
) -> Result<(), Unsupported> {
    let variant = Variant::of(model, p);
    let why = if !takes_user_law(analysis) {
        BUILTIN_LAW_ONLY
    } else if model != ModelKind::DelayedPd {
        USER_LAW_DELAYED
    } else if variant.damped {
        USER_LAW_UNDAMPED
    } else {
        return Ok(());
    };
    Err(Unsupported {
        analysis,
        variant,
        why,
    })
}

/// Whether `analysis` takes the PD skater through a distributed reflex delay (a gamma
/// kernel or a uniform window, [`crate::controller`]): stability and charts (the retarded
/// characteristic function, [`crate::linear::distributed`]), simulations (the chain of
/// lags, or two constant delays), and the analyses made of simulations — basin,
/// amplitude, ensemble and fall map — for the gamma kernel, whose skater is an ODE with n
/// extra states (the window's two lags they refuse, [`takes_window_kernel`]). The others
/// are derived for the fixed delay and refuse.
pub fn takes_distributed_delay(analysis: Analysis) -> bool {
    use Analysis::*;
    matches!(
        analysis,
        Stability | Chart | Simulate | Basin | Amplitude | Ensemble | FallMap
    )
}

/// Whether `analysis` takes the uniform window kernel, a delay equation with the two lags
/// τ ∓ w/2 (`wobble_ode::solve_multi_delay`): stability, charts and simulate. Basin and
/// amplitude continue their runs window after window through one lag, and the noisy runs
/// step a grid with one lag, so they take the gamma kernel only.
pub fn takes_window_kernel(analysis: Analysis) -> bool {
    matches!(
        analysis,
        Analysis::Stability | Analysis::Chart | Analysis::Simulate
    )
}

/// Whether `analysis` takes the skater's torque limits (M_max, the dead zone φ₀;
/// [`crate::controller::Limits`]): every analysis made of simulations — simulate, basin,
/// amplitude, and the noisy runs of ensemble and fall map, whose difference operator
/// z = σ + α_V θ_a cos φ sin β holds for the limited torque too ([`crate::noise`]) — and
/// stability, whose report says what the limits do to it. The others (chart, design,
/// hopf, orbits) linearise or expand the unlimited law without saying so, and refuse.
pub fn takes_limits(analysis: Analysis) -> bool {
    use Analysis::*;
    matches!(
        analysis,
        Stability | Simulate | Basin | Amplitude | Ensemble | FallMap
    )
}

/// Whether `analysis` takes the PD skater with separate reflex delays τ_P ≠ τ or τ_D ≠ τ
/// ([`Params::separate_delays`]): stability and charts (the two-delay characteristic
/// function, [`crate::linear::two_delays`]), simulations (several constant delays,
/// `wobble_ode::solve_multi_delay`) and design over speed (the margin along the ray
/// τ_P/τ_D fixed, [`crate::linear::two_delays::ray_margin`]; its highest-speed chart
/// refuses them). The others are derived for one delay τ and refuse.
pub fn takes_separate_delays(analysis: Analysis) -> bool {
    use Analysis::*;
    matches!(analysis, Stability | Chart | Simulate | Design)
}

/// Whether `analysis` takes `variant`: `Err(why)` when it does not.
pub fn support(analysis: Analysis, variant: Variant) -> Result<(), &'static str> {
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

/// Refuse `model` at `p` for `analysis` if it does not take the variant, or takes one
/// reflex delay only and `p` has separate ones ([`takes_separate_delays`]): what every face
/// asks before it runs an analysis.
///
/// ```
/// use wobble::capability::{require, Analysis};
/// use wobble::{ModelKind, Params};
/// let p = Params { tau_P: Some(0.1), ..Params::default() };
/// assert!(require(Analysis::Stability, ModelKind::DelayedPd, &p).is_ok());
/// let e = require(Analysis::Basin, ModelKind::DelayedPd, &p).unwrap_err();
/// assert!(e.to_string().starts_with("basin: model delayed-pd: separate reflex delays"));
/// ```
pub fn require(analysis: Analysis, model: ModelKind, p: &Params) -> Result<(), Unsupported> {
    let variant = Variant::of(model, p);
    support(analysis, variant).map_err(|why| Unsupported {
        analysis,
        variant,
        why,
    })?;
    if model.is_delayed() && p.separate_delays().is_some() && !takes_separate_delays(analysis) {
        return Err(Unsupported {
            analysis,
            variant,
            why: ONE_DELAY_ONLY,
        });
    }
    if p.distributed_delay() && !takes_distributed_delay(analysis) {
        return Err(Unsupported {
            analysis,
            variant,
            why: FIXED_DELAY_ONLY,
        });
    }
    if p.kernel == crate::controller::Kernel::Window && !takes_window_kernel(analysis) {
        return Err(Unsupported {
            analysis,
            variant,
            why: ONE_LAG_WINDOW,
        });
    }
    if p.has_limits() && !takes_limits(analysis) {
        return Err(Unsupported {
            analysis,
            variant,
            why: UNLIMITED_ONLY,
        });
    }
    Ok(())
}

/// The capability table as JSON (`/api/meta`, Python's `wobble.capabilities()`): per
/// analysis, per variant label `true` or the reason, and per face the entry or the reason.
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
                    Ok(entry) => serde_json::json!({ "entry": entry }),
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

/// `docs/capabilities.md`: rows the analyses, columns the variants (✓, or a numbered
/// reason) and the faces (the entry, or —).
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
    let mut s = String::from(
        "# What each analysis supports\n\n\
         Generated from the library's one declaration (`wobble::capability`; regenerate with \
         `wobble capabilities --markdown > docs/capabilities.md`, a test fails when this file is \
         out of date). Rows: the analyses. Columns: every model variant (✓: it works; a number: \
         it is refused with that reason, in one line that names the analysis and the variant, \
         the same from every face — exit 2, `ParamError`, HTTP 400), then every face (the \
         command, function or endpoint; —: not offered, reason below).\n\n",
    );
    s.push_str("| analysis |");
    for v in Variant::ALL {
        s.push_str(&format!(" {} |", v.label()));
    }
    for f in Face::ALL {
        s.push_str(&format!(" {} |", f.name()));
    }
    s.push('\n');
    s.push_str("|---|");
    for _ in 0..Variant::ALL.len() + Face::ALL.len() {
        s.push_str("---|");
    }
    s.push('\n');
    let mut face_notes: Vec<(Analysis, Face, &'static str)> = Vec::new();
    for a in Analysis::ALL {
        s.push_str(&format!("| {} |", a.name()));
        for v in Variant::ALL {
            match support(a, v) {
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
    s.push_str("\nWhy a variant is refused:\n\n");
    for (i, r) in reasons.iter().enumerate() {
        s.push_str(&format!("{}. {r}\n", i + 1));
    }
    let separate: Vec<&str> = Analysis::ALL
        .iter()
        .filter(|a| takes_separate_delays(**a))
        .map(|a| a.name())
        .collect();
    s.push_str(&format!(
        "\nSeparate reflex delays (the delayed-pd skater with `tau_P` or `tau_D` ≠ `tau`, \
         undamped): taken by {}; every other analysis refuses them: {ONE_DELAY_ONLY}.\n",
        separate.join(", ")
    ));
    let names = |f: fn(Analysis) -> bool| -> String {
        Analysis::ALL
            .iter()
            .filter(|a| f(**a))
            .map(|a| a.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    s.push_str(&format!(
        "\nA distributed reflex delay (the delayed-pd skater with `kernel` gamma or window, \
         undamped): taken by {}; every other analysis refuses it: {FIXED_DELAY_ONLY}.\n",
        names(takes_distributed_delay)
    ));
    s.push_str(&format!(
        "\nThe uniform window (`kernel` window) is taken by {} only; the others that take the \
         gamma kernel refuse it: {ONE_LAG_WINDOW}.\n",
        names(takes_window_kernel)
    ));
    s.push_str(&format!(
        "\nTorque limits (the delayed-pd skater with `M_max` or `phi_0`, undamped): taken by \
         {}; every other analysis refuses them: {UNLIMITED_ONLY}.\n",
        names(takes_limits)
    ));
    s.push_str(&format!(
        "\nA user control law (`wobble::controller::Controller`: a terms law \
         m_c = Σ g_k s_k(t − τ_k), a Python callable; the undamped delayed-pd skater only): \
         taken by {}; every other analysis refuses it: {BUILTIN_LAW_ONLY}.\n",
        names(takes_user_law)
    ));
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
