//! A finished run: its dense output, how it ended, the thesis's outputs (β, M_c, the
//! energy error (A.0.1)) and the outcome read off the trajectory.

use super::history::{eval_past, History, Past};
use super::options::SimError;
use super::problem::SimProblem;
use crate::energy;
use crate::model::{AnyModel, EquationsOfMotion, Lag, ModelKind, TorqueSource};
use crate::params::Params;
use wobble_ode::{EventHit, Solution, Stats};

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Ending {
    /// It reached t_end.
    Completed,
    /// The skater fell: |φ| = π/2 at time t.
    Fell {
        /// The time of the fall.
        t: f64,
    },
    /// The PD skater's implicit equation (3.3.5a) became singular: the trajectory reached
    /// the surface B(φ, σ) = 0 of (3.3.6), where σ̇ is not determined, at time t.
    Singular {
        /// The time the surface was reached.
        t: f64,
    },
    /// The run settled ([`super::SettleOptions`], `--until-settled`): |φ| and |σ| stayed
    /// within the threshold over the window ending at t, where the run stopped.
    Settled {
        /// The time the run stopped.
        t: f64,
    },
    /// A terminal user event ([`super::SimEvent`]) stopped the run.
    Event {
        /// Index of the event among those given to the problem, in order.
        index: usize,
        /// The time of the event.
        t: f64,
    },
}

impl Ending {
    /// Its name in files and the other faces: `completed`, `fell`, `singular`, `settled`,
    /// `event`.
    pub fn name(self) -> &'static str {
        match self {
            Ending::Completed => "completed",
            Ending::Fell { .. } => "fell",
            Ending::Singular { .. } => "singular",
            Ending::Settled { .. } => "settled",
            Ending::Event { .. } => "event",
        }
    }
}

/// A finished simulation: the dense solution and what the thesis plots, however it was
/// made ([`simulate`](super::simulate), a [`SimProblem`], [`Simulation::continue_to`]).
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The model simulated.
    pub kind: ModelKind,
    /// Its parameters.
    pub params: Params,
    /// The integrator's solution (dense output anywhere in [t_start, t_final]).
    pub solution: Solution,
    /// How the run ended.
    pub ending: Ending,
    /// Warnings (e.g. an unstable neutral difference operator).
    pub warnings: Vec<String>,
    pub(super) problem: SimProblem,
    /// The equations integrated (the effective model: delayed-pd at τ = 0 is pd).
    pub(super) model: AnyModel,
    /// E_t(0) (or c₂(0)) for the energy error.
    pub(super) energy0: Option<f64>,
}

/// Index of φ and σ in the state of a model.
pub(crate) fn phi_sigma_idx(kind: ModelKind) -> (usize, usize) {
    match kind {
        ModelKind::SelfBalancing => (2, 1),
        _ => (1, 0),
    }
}

/// The energy the thesis plots the error of: E_t (2.2.13)–(2.2.17) for the self-balancing
/// models (exactly conserved in §2.1, not in §2.2 unless a = 0, where c₂ (2.2.18) is the
/// conserved one); `None` for the controlled models.
pub(crate) fn energy_of(kind: ModelKind, p: &Params, x: &[f64]) -> Option<f64> {
    match kind {
        ModelKind::SelfBalancing => Some(energy::total_energy(p, x[0], x[1], x[2])),
        ModelKind::ConstantSpeed => Some(energy::total_energy(p, p.V / p.h, x[0], x[1])),
        _ => None,
    }
}

impl From<Simulation> for History {
    /// The run as the history of another ([`History::Previous`]).
    fn from(sim: Simulation) -> Self {
        let v = sim.params.V;
        History::Previous(std::sync::Arc::new(Past {
            history: sim.problem.initial_history().clone(),
            solution: sim.solution,
            v,
        }))
    }
}

/// Uniform samples of a simulation, the columns of `trajectory.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// t \[s\].
    pub t: Vec<f64>,
    /// φ \[rad\].
    pub phi: Vec<f64>,
    /// σ [rad/s].
    pub sigma: Vec<f64>,
    /// ψ \[rad\].
    pub psi: Vec<f64>,
    /// X \[m\].
    pub x: Vec<f64>,
    /// Y \[m\].
    pub y: Vec<f64>,
    /// β \[rad\].
    pub beta: Vec<f64>,
    /// M_c \[N m\].
    pub m_c: Vec<f64>,
    /// ρ [m/s] (self-balancing board only).
    pub rho: Option<Vec<f64>>,
    /// (E_t(t) − E_t(0))/E_t(0) (A.0.1), for the self-balancing models.
    pub energy_error: Option<Vec<f64>>,
}

impl Simulation {
    /// Names of the state components, in order (with the board tilt `beta` last on
    /// damped trucks, [`crate::model::DAMPED_STATE_NAMES`]).
    pub fn state_names(&self) -> &'static [&'static str] {
        self.model.state_names()
    }

    /// The state layout of the equations integrated ([`crate::model::StateLayout`]).
    pub fn layout(&self) -> crate::model::StateLayout {
        self.model.layout()
    }

    pub(crate) fn new(
        problem: SimProblem,
        model: AnyModel,
        solution: Solution,
        ending: Ending,
        warnings: Vec<String>,
        energy0: Option<f64>,
    ) -> Self {
        Simulation {
            kind: problem.kind(),
            params: *problem.params(),
            solution,
            ending,
            warnings,
            problem,
            model,
            energy0,
        }
    }

    /// The problem this run solved (with `t_end` of its last part, if continued).
    pub fn problem(&self) -> &SimProblem {
        &self.problem
    }

    /// The history on [t_start − τ, t_start].
    pub fn history(&self) -> &History {
        self.problem.initial_history()
    }

    /// The equations integrated: the effective model of [`ModelKind::effective`] (the
    /// delayed skater at τ = 0 is the PD skater).
    pub fn model(&self) -> &AnyModel {
        &self.model
    }

    /// The time the run started (the start time t0 of its [`SimProblem`], 0 by default).
    pub fn t_start(&self) -> f64 {
        self.solution.t()[0]
    }

    /// Events located during the run (user events of the problem only), with the index
    /// of the event among those given to the problem.
    pub fn events(&self) -> Vec<EventHit> {
        let builtin = self.builtin_events();
        self.solution
            .events()
            .iter()
            .filter(|e| e.index >= builtin)
            .map(|e| EventHit {
                index: e.index - builtin,
                ..e.clone()
            })
            .collect()
    }

    /// Number of events the run adds before the user's (fall, singular surface).
    fn builtin_events(&self) -> usize {
        let fall = if self.problem.sim_options().stop_at_fall {
            2
        } else {
            0
        };
        let pd = matches!(&self.model, AnyModel::Controlled(m) if matches!(m.torque_source(), TorqueSource::Pd));
        fall + usize::from(pd)
    }

    /// x(t) and x′(t) of the run's past at any t ≤ t_final: the dense output on
    /// [t_start, t_final], the run's own history before (used to continue it).
    pub(crate) fn past(&self, t: f64, x: &mut [f64], dx: &mut [f64]) {
        eval_past(&self.solution, self.history(), self.params.V, t, x, dx)
    }

    /// The state at time t (dense output), t ∈ [t_start, t_final].
    pub fn state(&self, t: f64) -> Result<Vec<f64>, SimError> {
        let mut x = vec![0.0; self.solution.dim()];
        self.solution.eval(t, &mut x)?;
        Ok(x)
    }

    /// The time of the fall |φ| = π/2, if it happened.
    pub fn fell_at(&self) -> Option<f64> {
        match self.ending {
            Ending::Fell { t } => Some(t),
            _ => None,
        }
    }

    /// The time the run ended (t_end, or the fall).
    pub fn t_final(&self) -> f64 {
        self.solution.t_final()
    }

    /// The solution concept of a neutral run (the delayed skater with τ > 0; `None` for
    /// the ODE models): [`SimOptions::solution`](super::SimOptions::solution).
    pub fn solution_concept(&self) -> Option<wobble_ode::SolutionConcept> {
        self.solution.concept()
    }

    /// Accepted/rejected steps and right-hand-side evaluations.
    pub fn stats(&self) -> Stats {
        self.solution.stats()
    }

    /// The state and its derivative at t − τ for the outputs of the delayed skater (with
    /// separate delays at t − τ_P, then at t − τ_D, [`EquationsOfMotion::separate_delays`]).
    fn lag_at(&self, t: f64) -> Result<(Vec<f64>, Vec<f64>), SimError> {
        if let Some(several) = self.model.several_delays() {
            let (mut x, mut dx) = (Vec::new(), Vec::new());
            for tau in several.used() {
                let (xi, dxi) = self.lag_point(t - tau)?;
                x.extend(xi);
                dx.extend(dxi);
            }
            return Ok((x, dx));
        }
        self.lag_point(t - self.model.delay())
    }

    /// The state and its derivative at `tl` (the run's, or its history's before it).
    fn lag_point(&self, tl: f64) -> Result<(Vec<f64>, Vec<f64>), SimError> {
        let n = self.solution.dim();
        let (mut x, mut dx) = (vec![0.0; n], vec![0.0; n]);
        if tl >= self.t_start() {
            self.solution.eval(tl, &mut x)?;
            self.solution.eval_derivative(tl, &mut dx)?;
        } else {
            self.past(tl, &mut x, &mut dx);
        }
        Ok((x, dx))
    }

    /// `n ≥ 2` uniform samples on [t_start, t_final] with the thesis's outputs.
    pub fn sample(&self, n: usize) -> Result<Samples, SimError> {
        let n = n.max(2);
        let (t0, tf) = (self.t_start(), self.t_final());
        let (iphi, isig) = phi_sigma_idx(self.kind);
        let off = if self.kind == ModelKind::SelfBalancing {
            1
        } else {
            0
        };
        let mut s = Samples {
            t: Vec::with_capacity(n),
            phi: Vec::with_capacity(n),
            sigma: Vec::with_capacity(n),
            psi: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            y: Vec::with_capacity(n),
            beta: Vec::with_capacity(n),
            m_c: Vec::with_capacity(n),
            rho: (self.kind == ModelKind::SelfBalancing).then(|| Vec::with_capacity(n)),
            energy_error: self.energy0.map(|_| Vec::with_capacity(n)),
        };
        let mut x = vec![0.0; self.solution.dim()];
        for i in 0..n {
            // (tf − t0)·i/(n − 1) can round one ulp past tf at i = n − 1 (a 300 000-sample run
            // of E.1 at V = 3 m/s falling at t ≈ 1.8845 s did): the last sample is tf itself
            let t = if i + 1 == n {
                tf
            } else {
                t0 + (tf - t0) * i as f64 / (n - 1) as f64
            };
            self.solution.eval(t, &mut x)?;
            let lag = if self.model.delay() > 0.0 {
                Some(self.lag_at(t)?)
            } else {
                None
            };
            let out = self
                .model
                .outputs(t, &x, lag.as_ref().map(|(a, b)| Lag { x: a, dx: b }));
            s.t.push(t);
            s.phi.push(x[iphi]);
            s.sigma.push(x[isig]);
            s.x.push(x[2 + off]);
            s.y.push(x[3 + off]);
            s.psi.push(x[4 + off]);
            s.beta.push(out.beta);
            s.m_c.push(out.m_c);
            if let Some(r) = s.rho.as_mut() {
                r.push(x[0] * self.params.h);
            }
            if let (Some(e), Some(e0)) = (s.energy_error.as_mut(), self.energy0) {
                let et = energy_of(self.kind, &self.params, &x).unwrap_or(f64::NAN);
                e.push((et - e0) / e0);
            }
        }
        Ok(s)
    }

    /// The largest |φ| over the accepted steps and a fine dense sampling.
    pub fn max_abs_phi(&self) -> f64 {
        let (iphi, _) = phi_sigma_idx(self.kind);
        let mut m: f64 = 0.0;
        for i in 0..self.solution.t().len() {
            if let Some(x) = self.solution.state(i) {
                m = m.max(x[iphi].abs());
            }
        }
        if let Ok(s) = self.sample(4001) {
            m = s.phi.iter().fold(m, |a, v| a.max(v.abs()));
        }
        m
    }

    /// The largest relative energy error (A.0.1) over the run, if the model has one.
    pub fn max_energy_error(&self) -> Option<f64> {
        let e0 = self.energy0?;
        let mut m: f64 = 0.0;
        for i in 0..self.solution.t().len() {
            let x = self.solution.state(i)?;
            let e = energy_of(self.kind, &self.params, x)?;
            m = m.max(((e - e0) / e0).abs());
        }
        Some(m)
    }

    /// The conserved quantity's relative drift (c₂ of (2.2.18)) over the accepted steps,
    /// for the constant-speed board.
    pub fn max_c2_error(&self) -> Option<f64> {
        if self.kind != ModelKind::ConstantSpeed {
            return None;
        }
        let x0 = self.solution.state(0)?;
        let c0 = energy::conserved_c2(&self.params, x0[0], x0[1]);
        let mut m: f64 = 0.0;
        for i in 0..self.solution.t().len() {
            let x = self.solution.state(i)?;
            m = m.max(((energy::conserved_c2(&self.params, x[0], x[1]) - c0) / c0).abs());
        }
        Some(m)
    }
}

/// What a run did, in the thesis's terms, read off the trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Outcome {
    /// φ stayed exactly 0: the run started on the equilibrium.
    Rest,
    /// The perturbation decayed (the last tenth is below 5 % of the peak).
    Decays,
    /// φ left monotonically and the skater fell at t.
    FallsMonotonically {
        /// The time \[s\].
        t: f64,
    },
    /// φ oscillated with growing amplitude until the fall at t.
    FallsOscillating {
        /// The time \[s\].
        t: f64,
    },
    /// φ left monotonically and settled at another equilibrium φ*.
    DepartsToEquilibrium {
        /// φ* \[rad\].
        phi: f64,
    },
    /// φ oscillates without decaying: a limit cycle of amplitude max|φ| (last tenth).
    LimitCycle {
        /// max |φ| over the last tenth \[rad\].
        amplitude: f64,
    },
    /// The PD skater's implicit equation became singular at t.
    Singular {
        /// The time \[s\].
        t: f64,
    },
    /// None of the above within the run (e.g. a slow creep).
    Undecided,
}

impl Outcome {
    /// A short description.
    pub fn label(self) -> String {
        match self {
            Outcome::Rest => "stays on the equilibrium".into(),
            Outcome::Decays => "decays".into(),
            Outcome::FallsMonotonically { t } => format!("falls monotonically at t = {t:.2} s"),
            Outcome::FallsOscillating { t } => {
                format!("growing oscillation, falls at t = {t:.2} s")
            }
            Outcome::DepartsToEquilibrium { phi } => {
                format!("departs monotonically to the equilibrium φ* = {phi:.3} rad")
            }
            Outcome::LimitCycle { amplitude } => {
                format!("growing oscillation onto a limit cycle, amplitude {amplitude:.3} rad")
            }
            Outcome::Singular { t } => format!(
                "departs and reaches the PD model's singular surface (3.3.6) at t = {t:.3} s"
            ),
            Outcome::Undecided => "undecided within the run".into(),
        }
    }

    /// Whether the outcome matches a stated one of the thesis.
    pub fn matches(self, stated: crate::cases::Stated) -> Option<bool> {
        use crate::cases::Stated::*;
        Some(match stated {
            Stable => matches!(self, Outcome::Decays),
            StaticallyUnstable => matches!(
                self,
                Outcome::FallsMonotonically { .. }
                    | Outcome::DepartsToEquilibrium { .. }
                    | Outcome::Singular { .. }
            ),
            DynamicallyUnstable => matches!(
                self,
                Outcome::FallsOscillating { .. } | Outcome::LimitCycle { .. }
            ),
            Unstable => !matches!(self, Outcome::Decays | Outcome::Rest),
            LargePerturbation => return None,
        })
    }
}

impl Simulation {
    /// Classify the run (from 4001 uniform samples).
    pub fn outcome(&self) -> Outcome {
        let Ok(s) = self.sample(4001) else {
            return Outcome::Undecided;
        };
        Outcome::classify(&s.phi, &s.sigma, self.ending)
    }
}

impl Outcome {
    /// Classify a run from uniform samples of φ and σ on [t₀, t_final] and how it ended
    /// (the rule of [`Simulation::outcome`], which uses 4001 samples).
    pub fn classify(phi: &[f64], sigma: &[f64], ending: Ending) -> Outcome {
        let n = phi.len();
        if n < 10 || sigma.len() != n {
            return Outcome::Undecided;
        }
        let peak = phi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if peak == 0.0 {
            return Outcome::Rest;
        }
        let start = n / 10;
        let crossings = phi[start..]
            .windows(2)
            .filter(|w| w[0] * w[1] < 0.0)
            .count();
        match ending {
            Ending::Fell { t } => {
                return if crossings >= 3 {
                    Outcome::FallsOscillating { t }
                } else {
                    Outcome::FallsMonotonically { t }
                }
            }
            Ending::Singular { t } => return Outcome::Singular { t },
            // stopped because φ and σ stayed within the settling threshold
            Ending::Settled { .. } => return Outcome::Decays,
            Ending::Event { .. } | Ending::Completed => {}
        }
        let tail = &phi[n - n / 10..];
        let tail_max = tail.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let tail_sigma = sigma[n - n / 10..]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let end = phi[n - 1].abs();
        let shrinking = tail.windows(2).all(|w| w[1].abs() <= w[0].abs());
        if tail_max < 0.05 * peak || (shrinking && end < 0.5 * peak && crossings <= 1) {
            // decayed, or still creeping back to φ = 0 along a slow real root
            Outcome::Decays
        } else if crossings <= 1 && tail_sigma < 1e-3 * (1.0 + peak) {
            Outcome::DepartsToEquilibrium { phi: phi[n - 1] }
        } else if crossings >= 6 {
            Outcome::LimitCycle {
                amplitude: tail_max,
            }
        } else {
            Outcome::Undecided
        }
    }
}
