//! Built-in presets: every parameter table of the thesis, with its model and the outcome
//! the thesis states for it. Each preset knows what the thesis printed, so tests and
//! `wobble reproduce` can compare our numbers with the thesis's.
#![allow(non_snake_case)]

use crate::error::ParamError;
use crate::model::ModelKind;
use crate::params::Params;
use serde::Serialize;
use std::f64::consts::PI;

/// The outcome the thesis states for a case (its figure caption).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Stated {
    /// "stable case": the perturbation decays (or, for the totally self-balancing board,
    /// stays bounded: its straight motion is only Lyapunov stable, §2.1.5).
    Stable,
    /// "statically unstable": monotone departure (a real root in the right half-plane).
    StaticallyUnstable,
    /// "dynamically unstable": growing oscillation (a complex pair in the right half-plane).
    DynamicallyUnstable,
    /// "unstable" without qualification (Tables D.4, D.5).
    Unstable,
    /// "large perturbation": a nonlinear run, no linear verdict implied (Tables A.4, C.4).
    LargePerturbation,
}

impl Stated {
    /// The wording used in reports.
    pub fn label(self) -> &'static str {
        match self {
            Stated::Stable => "stable",
            Stated::StaticallyUnstable => "statically unstable",
            Stated::DynamicallyUnstable => "dynamically unstable",
            Stated::Unstable => "unstable",
            Stated::LargePerturbation => "large perturbation",
        }
    }
}

/// A built-in preset.
#[derive(Debug, Clone, Serialize)]
pub struct Case {
    /// Name used with `--case` (the thesis's table number).
    pub name: &'static str,
    /// The model the thesis simulates with these parameters.
    pub model: ModelKind,
    /// Parameters and initial conditions.
    pub params: Params,
    /// What the thesis states; `None` for the chart parameters of Table 3.2.
    pub stated: Option<Stated>,
    /// The thesis's caption of the table.
    pub caption: &'static str,
    /// The figure that shows the simulation, if any.
    pub figure: Option<&'static str>,
    /// What we found where our analysis and the thesis's caption differ.
    pub note: Option<&'static str>,
}

impl Case {
    /// The parameters (and the spring law) of `p` that differ from the case's, as
    /// `key = value` in the order of [`crate::params::PARAMETERS`]; `with_initial`: the
    /// initial conditions too.
    ///
    /// ```
    /// let e1 = wobble::cases::get("E.1")?;
    /// let mut p = e1.params;
    /// p.set("tau", 0.5)?;
    /// assert_eq!(e1.changes(&p, true), ["tau = 0.5"]);
    /// # Ok::<(), wobble::Error>(())
    /// ```
    pub fn changes(&self, p: &Params, with_initial: bool) -> Vec<String> {
        let mut out: Vec<String> = crate::params::PARAMETERS
            .iter()
            .filter(|i| with_initial || !i.key.starts_with("initial."))
            .filter(|i| i.key != "initial.rho" || p.initial.rho != self.params.initial.rho)
            // an unset reflex delay follows tau: a change of tau is not one of τ_P, τ_D too
            .filter(|i| i.key != "tau_P" || p.tau_P != self.params.tau_P)
            .filter(|i| i.key != "tau_D" || p.tau_D != self.params.tau_D)
            .filter_map(|i| {
                let (now, was) = (p.get(i.key)?, self.params.get(i.key)?);
                (now != was).then(|| format!("{} = {}", i.key, crate::fmt::num(now)))
            })
            .collect();
        if p.spring != self.params.spring {
            out.push(format!("spring = {}", p.spring.name()));
        }
        out
    }

    /// Why the case's stated outcome is not the one to compare a result of `model` at `p`
    /// with, if it is not: another model than the case's, or changed parameters
    /// (`with_initial`: or initial conditions, which a simulation depends on and the
    /// linear analysis does not).
    pub fn mismatch(&self, model: ModelKind, p: &Params, with_initial: bool) -> Option<String> {
        if model != self.model {
            return Some(format!(
                "the thesis's outcome of case {} is for the {} model, not {model}",
                self.name, self.model
            ));
        }
        let ch = self.changes(p, with_initial);
        (!ch.is_empty()).then(|| {
            format!(
                "case {} modified ({}): the thesis's outcome is for its own parameters",
                self.name,
                ch.join(", ")
            )
        })
    }
}

#[allow(clippy::too_many_arguments)]
fn sb(
    name: &'static str,
    model: ModelKind,
    s_t: f64,
    a: f64,
    speed: f64,
    sigma: f64,
    psi: f64,
    stated: Stated,
    caption: &'static str,
    figure: &'static str,
) -> Case {
    let mut p = Params {
        s_t,
        a,
        V: speed,
        ..Params::default()
    };
    if model == ModelKind::SelfBalancing {
        p.initial.rho = Some(speed);
    }
    p.initial.sigma = sigma;
    p.initial.psi = psi;
    Case {
        name,
        model,
        params: p,
        stated: Some(stated),
        caption,
        figure: Some(figure),
        note: None,
    }
}

#[allow(clippy::too_many_arguments)]
fn ctl(
    name: &'static str,
    model: ModelKind,
    P: f64,
    D: f64,
    tau: f64,
    s_t: f64,
    a: f64,
    V: f64,
    stated: Stated,
    caption: &'static str,
    figure: &'static str,
) -> Case {
    let mut p = Params {
        P,
        D,
        tau,
        s_t,
        a,
        V,
        ..Params::default()
    };
    p.initial.sigma = 0.1;
    Case {
        name,
        model,
        params: p,
        stated: Some(stated),
        caption,
        figure: Some(figure),
        note: None,
    }
}

/// Every built-in case, in the order of the thesis.
///
/// The E cases' initial history (Appendix E, (E.0.1)) is zero for every state except
/// X(t) = V t for t < 0, while σ(0) = 0.1 rad/s: the state at t = 0 differs from the
/// history's end.
pub fn all() -> Vec<Case> {
    use ModelKind::*;
    use Stated::*;
    vec![
        sb(
            "A.1",
            SelfBalancing,
            100.0,
            0.05,
            4.0,
            0.1,
            0.0,
            Stable,
            "totally self-balancing skateboard in the stable case",
            "A.1",
        ),
        sb(
            "A.2",
            SelfBalancing,
            100.0,
            -0.05,
            4.0,
            0.1,
            0.0,
            DynamicallyUnstable,
            "totally self-balancing skateboard in dynamically unstable case",
            "A.2",
        ),
        sb(
            "A.3",
            SelfBalancing,
            100.0,
            0.05,
            0.5,
            0.1,
            0.0,
            StaticallyUnstable,
            "totally self-balancing skateboard in the statically unstable case",
            "A.3",
        ),
        sb(
            "A.4",
            SelfBalancing,
            100.0,
            0.05,
            0.5,
            0.0,
            PI / 3.0,
            LargePerturbation,
            "the totally self-balancing skateboard with large perturbation",
            "A.4",
        ),
        sb(
            "C.1",
            ConstantSpeed,
            100.0,
            0.05,
            4.0,
            0.1,
            0.0,
            Stable,
            "nearly self-balancing skateboard in the stable case",
            "C.1",
        ),
        sb(
            "C.2",
            ConstantSpeed,
            100.0,
            -0.05,
            4.0,
            0.1,
            0.0,
            DynamicallyUnstable,
            "nearly self-balancing skateboard in the dynamically unstable case",
            "C.2",
        ),
        sb(
            "C.3",
            ConstantSpeed,
            100.0,
            0.05,
            0.5,
            0.1,
            0.0,
            StaticallyUnstable,
            "nearly self-balancing skateboard in the statically unstable case",
            "C.3",
        ),
        sb(
            "C.4",
            ConstantSpeed,
            100.0,
            0.05,
            0.5,
            0.0,
            PI / 3.0,
            LargePerturbation,
            "nearly self-balancing skateboard with big perturbation",
            "C.4",
        ),
        ctl(
            "D.1",
            Pd,
            200.0,
            50.0,
            0.0,
            50.0,
            -0.3,
            0.5,
            Stable,
            "PD controlled skateboard in the stable case with P less than P_c and negative a",
            "D.1",
        ),
        ctl(
            "D.2",
            Pd,
            200.0,
            -300.0,
            0.0,
            50.0,
            0.1,
            0.5,
            Stable,
            "PD controlled skateboard in the stable case with P less than P_c and positive a",
            "D.2",
        ),
        ctl(
            "D.3",
            Pd,
            200.0,
            200.0,
            0.0,
            50.0,
            0.05,
            3.0,
            Stable,
            "PD controlled skateboard in the stable case with P more than P_c",
            "D.3",
        ),
        ctl(
            "D.4",
            Pd,
            200.0,
            200.0,
            0.0,
            50.0,
            0.05,
            0.5,
            Unstable,
            "PD controlled skateboard in the unstable case with P less than P_c",
            "D.4",
        ),
        ctl(
            "D.5",
            Pd,
            200.0,
            200.0,
            0.0,
            50.0,
            -0.1,
            3.0,
            Unstable,
            "PD controlled skateboard in the unstable case with P more than P_c",
            "D.5",
        ),
        ctl(
            "E.1",
            DelayedPd,
            50.0,
            20.0,
            0.294,
            100.0,
            0.05,
            2.0,
            Stable,
            "delayed PD controlled skateboard for the stable case",
            "E.1",
        ),
        ctl(
            "E.2",
            DelayedPd,
            46.0,
            20.0,
            0.294,
            100.0,
            0.05,
            2.0,
            StaticallyUnstable,
            "delayed PD controlled skateboard for the statically unstable case",
            "E.2",
        ),
        ctl(
            "E.3",
            DelayedPd,
            600.0,
            220.0,
            0.294,
            100.0,
            0.05,
            0.105,
            StaticallyUnstable,
            "delayed PD controlled skateboard for the statically unstable case at low speed",
            "E.3",
        ),
        ctl(
            "E.4",
            DelayedPd,
            60.0,
            20.0,
            0.294,
            100.0,
            0.05,
            2.0,
            DynamicallyUnstable,
            "delayed PD controlled skateboard for the dynamically unstable case",
            "E.4",
        ),
        Case {
            name: "table-3.2",
            model: DelayedPd,
            params: Params {
                s_t: 100.0,
                a: 0.05,
                tau: 0.294,
                ..Params::default()
            },
            stated: None,
            caption:
                "parameters for the stability charts (Figs 3.10, 3.11); V, P, D as in Table E.1",
            figure: None,
            note: None,
        },
    ]
    .into_iter()
    .map(|mut c| {
        c.note = note(c.name);
        c
    })
    .collect()
}

/// Our findings where the thesis's caption and the analysis differ.
fn note(name: &str) -> Option<&'static str> {
    Some(match name {
        "A.4" | "C.4" => {
            "with φ(0) = σ(0) = 0 the state starts on the straight-line equilibrium, heading ψ(0) = π/3: nothing moves but the heading; the perturbation the caption speaks of is not in the printed table"
        }
        "D.1" => {
            "the thesis's own criterion disagrees with its caption: (3.3.13a–c) have signs (−, +, −), not all equal, and the Jacobian (3.3.10) has det < 0 — a saddle, statically unstable"
        }
        "E.2" => {
            "linearly the case is (barely) stable: P = 46 N m lies 0.9 % above P_SN = 45.61 N m \
             (3.4.11) and the rightmost root is real, −0.052 1/s. The thesis's figure E.2 is the \
             pointwise solution of the neutral equation (NDSolve keeps σ continuous), which falls \
             at t ≈ 37.8 s; the physical solution (Hale's: σ + α_V θ_a cos φ sin β continuous, \
             the limit of a damped board, docs/ERRATA.md) reacts less to the push and decays \
             (φ(200 s) = 4e-6 rad). `--solution pointwise` reproduces the figure"
        }
        _ => return None,
    })
}

/// The names of all cases.
pub fn names() -> Vec<&'static str> {
    all().iter().map(|c| c.name).collect()
}

/// Look a case up by name (case-insensitive: `e.1` works).
pub fn get(name: &str) -> Result<Case, ParamError> {
    all()
        .into_iter()
        .find(|c| c.name.eq_ignore_ascii_case(name))
        .ok_or_else(|| ParamError::UnknownCase {
            name: name.to_string(),
            valid: names().join(", "),
        })
}
