//! Simulation of every model: adaptive Runge–Kutta for the ODE models, the neutral DDE
//! solver for the delayed skater, with the fall event |φ| = π/2, the board tilt β, the
//! control torque M_c and the energy error (A.0.1) as outputs.

use crate::energy;
use crate::error::ModelError;
use crate::groups::Groups;
use crate::model::{AnyModel, EquationsOfMotion, Lag, ModelKind};
use crate::params::Params;
use std::f64::consts::FRAC_PI_2;
use wobble_ode::{
    solve_neutral, solve_ode, Direction, Event, Method, NeutralDdeSystem, OdeSystem, Options,
    RhsError, Solution, Stats,
};

/// Settings of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// End time [s], > 0.
    pub t_end: f64,
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, ≥ 0.
    pub atol: f64,
    /// Runge–Kutta pair (DOP853 by default; DOPRI5 for loose tolerances).
    pub method: Method,
    /// Stop when the skater falls, |φ| = π/2 (the thesis: "the simulation is unrealistic
    /// if |φ| > π/2").
    pub stop_at_fall: bool,
    /// Limit on stored steps, so a diverging run stops instead of filling memory.
    pub max_stored_steps: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            t_end: 20.0,
            rtol: 1e-8,
            atol: 1e-10,
            method: Method::Dop853,
            stop_at_fall: true,
            max_stored_steps: 2_000_000,
        }
    }
}

/// Why a simulation could not run or finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A setting out of range.
    #[error("{field} = {value}: {allowed}")]
    InvalidOption {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// The model cannot be built (e.g. s_t = 0 for a controlled model).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The integrator failed (singular right-hand side, step-size underflow, limits…).
    #[error("integration failed: {0}")]
    Solver(#[from] wobble_ode::Error),
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ending {
    /// It reached t_end.
    Completed,
    /// The skater fell: |φ| = π/2 at time t.
    Fell { t: f64 },
    /// The PD skater's implicit equation (3.3.5a) became singular: the trajectory reached
    /// the surface B(φ, σ) = 0 of (3.3.6), where σ̇ is not determined, at time t.
    Singular { t: f64 },
}

/// The initial history of the delayed skater on [−τ, 0].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HistoryKind {
    /// Straight-line motion before t = 0 (Appendix E, (E.0.1)): σ = φ = 0, X(t) = X(0) + V t,
    /// Y = Y(0), ψ = ψ(0), while the state at t = 0 is the initial condition.
    #[default]
    StraightLine,
    /// The initial state held constant (zero derivative) on [−τ, 0].
    Constant,
}

/// A model as a `wobble_ode` ODE system (its rhs without a lag).
pub(crate) struct OdeAdapter<'a>(pub(crate) &'a AnyModel);

impl OdeSystem for OdeAdapter<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    #[inline]
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        self.0
            .rhs(t, x, None, dxdt)
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

/// A model as a `wobble_ode` neutral DDE system (its rhs with the lag).
pub(crate) struct DdeAdapter<'a>(pub(crate) &'a AnyModel);

impl NeutralDdeSystem for DdeAdapter<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn delay(&self) -> f64 {
        self.0.delay()
    }
    #[inline]
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        x_tau: &[f64],
        dx_tau: &[f64],
        dxdt: &mut [f64],
    ) -> Result<(), RhsError> {
        self.0
            .rhs(
                t,
                x,
                Some(Lag {
                    x: x_tau,
                    dx: dx_tau,
                }),
                dxdt,
            )
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

/// A finished simulation: the dense solution and what the thesis plots.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The model simulated.
    pub kind: ModelKind,
    /// Its parameters.
    pub params: Params,
    /// The integrator's solution (dense output anywhere in [0, t_final]).
    pub solution: Solution,
    /// The history used on [−τ, 0] (delayed skater).
    pub history: HistoryKind,
    /// How the run ended.
    pub ending: Ending,
    /// Warnings (e.g. an unstable neutral difference operator).
    pub warnings: Vec<String>,
    model: AnyModel,
    /// E_t(0) (or c₂(0)) for the energy error.
    energy0: Option<f64>,
}

/// |B(φ, σ)| of (3.3.6) below which the PD skater's implicit equation counts as singular.
const SINGULAR_LEVEL: f64 = 1e-6;

/// Index of φ and σ in the state of a model.
fn phi_sigma_idx(kind: ModelKind) -> (usize, usize) {
    match kind {
        ModelKind::SelfBalancing => (2, 1),
        _ => (1, 0),
    }
}

/// Simulate `kind` at validated parameters `p` from their initial conditions.
pub fn simulate(
    kind: ModelKind,
    p: &Params,
    opts: &SimOptions,
    history: HistoryKind,
) -> Result<Simulation, SimError> {
    if !(opts.t_end.is_finite() && opts.t_end > 0.0) {
        return Err(SimError::InvalidOption {
            field: "t_end",
            value: opts.t_end,
            allowed: "the end time must be a finite number > 0 s",
        });
    }
    if !(opts.rtol.is_finite() && opts.rtol > 0.0) {
        return Err(SimError::InvalidOption {
            field: "rtol",
            value: opts.rtol,
            allowed: "the relative tolerance must be > 0",
        });
    }
    if !(opts.atol.is_finite() && opts.atol >= 0.0) {
        return Err(SimError::InvalidOption {
            field: "atol",
            value: opts.atol,
            allowed: "the absolute tolerance must be ≥ 0",
        });
    }
    let model = kind.build(p)?;
    let x0 = model.initial_state(p);
    let mut ode_opts = Options::new(opts.method, opts.rtol, opts.atol);
    ode_opts.max_stored_steps = opts.max_stored_steps;
    ode_opts.max_steps = opts.max_stored_steps.saturating_mul(4);
    // The PD skater (also the delayed one at τ = 0) stops just before the singular
    // surface B(φ, σ) = 0 of (3.3.6), where σ̇ → ∞ and no integrator can continue.
    let pd = match kind {
        ModelKind::Pd | ModelKind::DelayedPd if p.tau == 0.0 || kind == ModelKind::Pd => Some(
            crate::model::Controlled::new(p, crate::model::Controller::Pd)?,
        ),
        _ => None,
    };
    let (iphi, _) = phi_sigma_idx(kind);
    let mut events = if opts.stop_at_fall {
        vec![
            Event::new(move |_t, x: &[f64]| x[iphi] - FRAC_PI_2)
                .direction(Direction::Rising)
                .terminal(),
            Event::new(move |_t, x: &[f64]| x[iphi] + FRAC_PI_2)
                .direction(Direction::Falling)
                .terminal(),
        ]
    } else {
        Vec::new()
    };
    let b0 = pd.as_ref().map(|m| m.pd_b(x0[1], x0[0]));
    let singular_index = events.len();
    if let (Some(m), Some(b0)) = (pd.as_ref(), b0) {
        if b0.abs() < SINGULAR_LEVEL {
            return Err(SimError::Model(ModelError::SingularPd {
                phi: x0[1],
                sigma: x0[0],
                b: b0,
                d_tilde: Groups::new(p).d_tilde.unwrap_or(f64::NAN),
            }));
        }
        let sign = b0.signum();
        events.push(
            Event::new(move |_t, x: &[f64]| sign * m.pd_b(x[1], x[0]) - SINGULAR_LEVEL)
                .direction(Direction::Falling)
                .terminal(),
        );
    }
    let mut warnings = Vec::new();
    let solution = if kind.is_delayed() && p.tau > 0.0 {
        let g = Groups::new(p);
        if let Some(dt) = g.d_tilde {
            if dt.abs() >= 1.0 {
                warnings.push(format!(
                    "|d̃| = |α_V θ_a d| = {:.4} ≥ 1: the neutral difference operator \
                     1 + d̃ e^(−λτ) is unstable, so no decay in this run can be trusted",
                    dt.abs()
                ));
            }
        }
        let x0c = x0.clone();
        let v = p.V;
        let hist = move |t: f64, x: &mut [f64], dx: &mut [f64]| match history {
            HistoryKind::StraightLine => {
                x.copy_from_slice(&[0.0, 0.0, x0c[2] + v * t, x0c[3], x0c[4]]);
                dx.copy_from_slice(&[0.0, 0.0, v, 0.0, 0.0]);
            }
            HistoryKind::Constant => {
                x.copy_from_slice(&x0c);
                dx.iter_mut().for_each(|d| *d = 0.0);
            }
        };
        solve_neutral(
            &DdeAdapter(&model),
            &hist,
            0.0,
            &x0,
            opts.t_end,
            &ode_opts,
            &events,
        )?
    } else {
        // the delayed skater at τ = 0 is the PD skater (§3.4 → §3.3)
        let m = if kind.is_delayed() {
            ModelKind::Pd.build(p)?
        } else {
            model.clone()
        };
        solve_ode(&OdeAdapter(&m), 0.0, &x0, opts.t_end, &ode_opts, &events)?
    };
    let ending = match solution.terminal_event() {
        None => Ending::Completed,
        Some(e) if pd.is_some() && e.index == singular_index => Ending::Singular { t: e.t },
        Some(e) => Ending::Fell { t: e.t },
    };
    let energy0 = energy_of(kind, p, &x0);
    Ok(Simulation {
        kind,
        params: *p,
        solution,
        history,
        ending,
        warnings,
        model,
        energy0,
    })
}

/// The energy the thesis plots the error of: E_t (2.2.13)–(2.2.17) for the self-balancing
/// models (exactly conserved in §2.1, not in §2.2 unless a = 0, where c₂ (2.2.18) is the
/// conserved one); `None` for the controlled models.
fn energy_of(kind: ModelKind, p: &Params, x: &[f64]) -> Option<f64> {
    match kind {
        ModelKind::SelfBalancing => Some(energy::total_energy(p, x[0], x[1], x[2])),
        ModelKind::ConstantSpeed => Some(energy::total_energy(p, p.V / p.h, x[0], x[1])),
        _ => None,
    }
}

/// Uniform samples of a simulation, the columns of `trajectory.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// t [s].
    pub t: Vec<f64>,
    /// φ [rad].
    pub phi: Vec<f64>,
    /// σ [rad/s].
    pub sigma: Vec<f64>,
    /// ψ [rad].
    pub psi: Vec<f64>,
    /// X [m].
    pub x: Vec<f64>,
    /// Y [m].
    pub y: Vec<f64>,
    /// β [rad].
    pub beta: Vec<f64>,
    /// M_c [N m].
    pub m_c: Vec<f64>,
    /// ρ [m/s] (self-balancing board only).
    pub rho: Option<Vec<f64>>,
    /// (E_t(t) − E_t(0))/E_t(0) (A.0.1), for the self-balancing models.
    pub energy_error: Option<Vec<f64>>,
}

impl Simulation {
    /// The state at time t (dense output), t ∈ [0, t_final].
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

    /// Accepted/rejected steps and right-hand-side evaluations.
    pub fn stats(&self) -> Stats {
        self.solution.stats()
    }

    /// The state and its derivative at t − τ for the outputs of the delayed skater.
    fn lag_at(&self, t: f64) -> Result<(Vec<f64>, Vec<f64>), SimError> {
        let n = self.solution.dim();
        let tl = t - self.params.tau;
        let (mut x, mut dx) = (vec![0.0; n], vec![0.0; n]);
        if tl >= 0.0 {
            self.solution.eval(tl, &mut x)?;
            self.solution.eval_derivative(tl, &mut dx)?;
        } else if self.history == HistoryKind::Constant {
            self.solution.eval(0.0, &mut x)?;
        }
        // straight-line history: σ = φ = 0 (only they enter M_c)
        Ok((x, dx))
    }

    /// `n ≥ 2` uniform samples on [0, t_final] with the thesis's outputs.
    pub fn sample(&self, n: usize) -> Result<Samples, SimError> {
        let n = n.max(2);
        let tf = self.t_final();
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
            let t = tf * i as f64 / (n - 1) as f64;
            self.solution.eval(t, &mut x)?;
            let lag = if self.kind.is_delayed() && self.params.tau > 0.0 {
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
pub enum Outcome {
    /// φ stayed exactly 0: the run started on the equilibrium.
    Rest,
    /// The perturbation decayed (the last tenth is below 5 % of the peak).
    Decays,
    /// φ left monotonically and the skater fell at t.
    FallsMonotonically { t: f64 },
    /// φ oscillated with growing amplitude until the fall at t.
    FallsOscillating { t: f64 },
    /// φ left monotonically and settled at another equilibrium φ*.
    DepartsToEquilibrium { phi: f64 },
    /// φ oscillates without decaying: a limit cycle of amplitude max|φ| (last tenth).
    LimitCycle { amplitude: f64 },
    /// The PD skater's implicit equation became singular at t.
    Singular { t: f64 },
    /// None of the above within the run (e.g. a slow creep).
    Undecided,
}

impl Outcome {
    /// A short description.
    pub fn describe(self) -> String {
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
            Ending::Completed => {}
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
