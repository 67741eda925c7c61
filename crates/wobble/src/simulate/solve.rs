//! Running a [`SimProblem`]: the one integration of every run (events, the PD skater's
//! singular surface, the neutral solver or the ODE solver through the adapter), and the
//! continuation of a finished [`Simulation`].

use super::events::phi_index;
use super::events::{solver_events, Role, SINGULAR_LEVEL};
use super::history::{History, Start};
use super::options::SimError;
use super::problem::SimProblem;
use super::run::{energy_of, Ending, Simulation};
use super::system::{MultiSystem, System};
use crate::error::ModelError;
use crate::groups::Groups;
use crate::model::{AnyModel, Controlled, EquationsOfMotion, Lag, TorqueSource};
use std::f64::consts::FRAC_PI_2;
use wobble_fmt::num;
use wobble_ode::{solve_neutral, solve_ode, Method, Solution};

impl SimProblem {
    /// Run from t0 (0 unless [`SimProblem::start_time`] says otherwise) to `t_end`.
    pub fn solve(&self) -> Result<Simulation, SimError> {
        self.options.validate()?;
        self.params.validate()?;
        if !(self.t0.is_finite() && self.options.t_end > self.t0) {
            return Err(SimError::invalid(
                if self.t0.is_finite() {
                    "t_end"
                } else {
                    "start_time"
                },
                if self.t0.is_finite() {
                    self.options.t_end
                } else {
                    self.t0
                },
                "the end time must be finite and after the start time (a finite number of s)",
            ));
        }
        // the one place that decides which equations run (delayed-pd at τ = 0 is pd; a user
        // law replaces the PD law of the delayed skater)
        let model = match &self.law {
            Some(law) if self.kind == crate::model::ModelKind::DelayedPd => {
                self.kind.check_params(&self.params)?;
                AnyModel::Controlled(Controlled::with_law(&self.params, law.clone())?)
            }
            Some(_) => {
                return Err(SimError::invalid(
                    "model",
                    self.kind.name(),
                    "a user control law drives the delayed skater: model delayed-pd",
                ))
            }
            None => {
                // the variant's one-line refusal, the same from every face
                crate::capability::require(
                    crate::capability::Analysis::Simulate,
                    self.kind,
                    &self.params,
                )
                .map_err(crate::error::ParamError::from)?;
                self.kind.effective(&self.params).build(&self.params)?
            }
        };
        let mut x0 = match (&self.x0, &self.history) {
            (Some(x), _) => x.clone(),
            (None, History::Previous(prev)) => prev.x_final().to_vec(),
            (None, _) => model.initial_state(&self.params),
        };
        if x0.len() != model.dim() {
            return Err(SimError::invalid(
                "initial_state",
                x0.len() as f64,
                "the initial state must have one value per state component",
            ));
        }
        if let Some(v) = x0.iter().find(|v| !v.is_finite()) {
            return Err(SimError::invalid(
                "initial_state",
                num(*v),
                "every component of the initial state must be finite",
            ));
        }
        let phi0 = x0[phi_index(self.kind)];
        if self.options.stop_at_fall && phi0.abs() >= FRAC_PI_2 {
            return Err(SimError::invalid(
                "initial.phi",
                num(phi0),
                "the skater has already fallen: a run starts upright, |φ(0)| < π/2 (the fall \
                 |φ| = π/2 of every model), or it keeps going past a fall (no fall stop)",
            ));
        }
        self.check_cost(self.t0)?;
        if let History::Previous(prev) = &self.history {
            if prev.dim() != model.dim() {
                return Err(SimError::invalid(
                    "history",
                    prev.dim() as f64,
                    "a previous run used as history must have the model's state dimension",
                ));
            }
        }
        if let (AnyModel::Controlled(m), None, None, false) = (
            &model,
            &self.x0,
            self.params.initial.beta,
            matches!(self.history, History::Previous(_)),
        ) {
            if m.board_is_state() && model.delay() > 0.0 {
                // the damped board starts in balance with the history's torque,
                // S(β(t0)) = M_c(t0)/s_t, M_c(t0) from φ, σ at t0 − τ
                let n = model.dim();
                let copy = x0.clone();
                let at = Start {
                    t0: self.t0,
                    x0: &copy,
                    v: self.params.V,
                };
                let (mut lx, mut ldx) = (vec![0.0; n], vec![0.0; n]);
                self.history
                    .eval(&at, self.t0 - model.delay(), &mut lx, &mut ldx);
                let lag = Lag { x: &lx, dx: &ldx };
                x0[n - 1] = m.balanced_tilt(self.t0, &copy, Some(lag));
            }
        }
        if let (AnyModel::Controlled(m), None, false) = (
            &model,
            &self.x0,
            matches!(self.history, History::Previous(_)),
        ) {
            // a distributed delay's states start from the history's torque
            let copy = x0.clone();
            let at = Start {
                t0: self.t0,
                x0: &copy,
                v: self.params.V,
            };
            let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| self.history.eval(&at, t, x, dx);
            m.start_kernel(hist, self.t0, &mut x0);
        }
        let start = Start {
            t0: self.t0,
            x0: &x0,
            v: self.params.V,
        };
        let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| self.history.eval(&start, t, x, dx);
        let (solution, ending, warnings) = integrate(self, &model, self.t0, &x0, &hist)?;
        let energy0 = energy_of(self.kind, &self.params, &x0);
        Ok(Simulation::new(
            self.clone(),
            model,
            solution,
            ending,
            warnings,
            energy0,
        ))
    }
}

impl Simulation {
    /// Continue a run that reached its end time to the later time `t_end`: the state at
    /// t_final starts the next part and, for a delayed model, the run's own dense output on
    /// [t_final − τ, t_final] is its history (diffsol's resumable solve). The result covers
    /// [t_start, t_end] with one dense output. A run stopped by an event cannot continue.
    pub fn continue_to(&self, t_end: f64) -> Result<Simulation, SimError> {
        if self.ending != Ending::Completed {
            return Err(SimError::invalid(
                "continue_to",
                self.t_final(),
                "only a run that reached its end time can be continued (this one stopped at an event)",
            ));
        }
        let tf = self.t_final();
        if !(t_end.is_finite() && t_end > tf) {
            return Err(SimError::invalid(
                "t_end",
                t_end,
                "a run continues to a finite time after its final time",
            ));
        }
        let mut problem = self.problem.clone();
        problem = problem.t_end(t_end);
        problem.check_cost(tf)?;
        let x0 = self.solution.x_final().to_vec();
        let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| self.past(t, x, dx);
        let (next, ending, warnings) = integrate(&problem, &self.model, tf, &x0, &hist)?;
        let mut solution = self.solution.clone();
        solution.append(&next)?;
        let mut all = self.warnings.clone();
        all.extend(warnings.into_iter().filter(|w| !self.warnings.contains(w)));
        Ok(Simulation::new(
            problem,
            self.model.clone(),
            solution,
            ending,
            all,
            self.energy0,
        ))
    }
}

/// The largest |z| on the boundary of the stability region of DOPRI5 (≈ 3.3) and DOP853
/// (≈ 6.1) along the axes, rounded up: an explicit Runge–Kutta step h on a mode λ stays
/// stable only while h|λ| is below it, so the step control cannot take longer steps for
/// long (Hairer & Wanner, Solving ODEs II, §IV.2).
const RK_STABILITY_BOUND: f64 = 7.0;

impl SimProblem {
    /// A lower estimate of the steps the run from t0 to t_end must store, before any
    /// work: for a delayed model every multiple of τ after t0 is a step boundary (method
    /// of steps), so at least (t_end − t0)/τ; for the others the explicit method's
    /// stability bounds the step by 7/|λ|max, |λ|max the largest modulus among the
    /// characteristic roots at straight-line motion (the linearisation), so at least
    /// (t_end − t0)|λ|max/7. Returns the estimate and what it comes from.
    pub fn min_steps(&self) -> (f64, String) {
        let span = self.options.t_end - self.t0;
        if let Some(law) = &self.law {
            let shortest = law
                .lags()
                .into_iter()
                .filter(|l| *l > 0.0)
                .fold(f64::INFINITY, f64::min);
            if shortest.is_finite() {
                return (
                    span / shortest,
                    format!(
                        "the delayed solver stops at every multiple of the law's lags (the \
                         shortest, {} s)",
                        num(shortest)
                    ),
                );
            }
            return (0.0, "a law without delay".into());
        }
        let model = self.kind.effective(&self.params);
        if model.board_is_state_at(&self.params) && self.params.s_t > 0.0 {
            // damped trucks: the board relaxes at the rate s_t S′(β)/c_t ≥ s_t/c_t, which
            // bounds an explicit step by 7 c_t/s_t (the stiffness of small c_t)
            let rate = self.params.s_t / self.params.c_t;
            let by_delay = if model.is_delayed() {
                span / self.params.tau
            } else {
                0.0
            };
            let scale = if model.is_delayed() {
                self.params.tau
            } else {
                span
            };
            if self.options.method.resolve(rate, scale).is_implicit() {
                // Radau5 (A-stable) is not bounded by the board's rate
                return (
                    by_delay,
                    format!(
                        "the implicit Radau5 (the damped board is stiff, s_t/c_t = {} 1/s) \
                         stops at every multiple of τ",
                        num(rate)
                    ),
                );
            }
            let by_rate = span * rate / RK_STABILITY_BOUND;
            return (
                by_rate.max(by_delay),
                format!(
                    "the damped board relaxes at s_t/c_t = {} 1/s, so an explicit \
                     Runge–Kutta step is at most {} s",
                    num(rate),
                    num(RK_STABILITY_BOUND / rate)
                ),
            );
        }
        if let (true, crate::controller::Delay::Gamma { tau, order }) = (
            model.is_delayed(),
            self.params
                .control_law()
                .map_or(crate::controller::Delay::Fixed { tau: 0.0 }, |l| l.delay),
        ) {
            // the gamma chain's lags relax at n/τ, which bounds an explicit step
            let rate = order as f64 / tau;
            return (
                span * rate / RK_STABILITY_BOUND,
                format!(
                    "the gamma kernel's {order} lags relax at n/τ = {} 1/s, so an explicit \
                     Runge–Kutta step is at most {} s",
                    num(rate),
                    num(RK_STABILITY_BOUND / rate)
                ),
            );
        }
        if let (true, Some(w)) = (model.is_delayed(), self.params.window) {
            let tau = self.params.tau - 0.5 * w;
            let tau = if tau > 0.0 {
                tau
            } else {
                self.params.tau + 0.5 * w
            };
            return (
                span / tau,
                format!(
                    "the delayed solver stops at every multiple of the window's edges (the \
                     nearer, {} s)",
                    num(tau)
                ),
            );
        }
        if let (true, Some((tp, td))) = (model.is_delayed(), self.params.separate_delays()) {
            let tau = tp.min(td);
            if tau > 0.0 {
                return (
                    span / tau,
                    format!(
                        "the delayed solver stops at every multiple of τ_P and τ_D (the \
                         shorter, {} s)",
                        num(tau)
                    ),
                );
            }
        }
        if model.is_delayed() && self.params.tau > 0.0 {
            let tau = self.params.tau;
            return (
                span / tau,
                format!(
                    "the delayed solver stops at every multiple of τ = {} s",
                    num(tau)
                ),
            );
        }
        let rho = crate::linear::ode_jacobian(model, &self.params)
            .ok()
            .map(|j| crate::linear::characteristic_polynomial(&j))
            .and_then(|c| wobble_spectrum::Poly::new(c).ok()?.roots().ok())
            .map_or(0.0, |roots| {
                roots.iter().map(|z| z.norm()).fold(0.0, f64::max)
            });
        (
            span * rho / RK_STABILITY_BOUND,
            format!(
                "an explicit Runge–Kutta step is at most {}/|λ|max = {} s, |λ|max = {} 1/s \
                 at straight-line motion",
                RK_STABILITY_BOUND,
                num(RK_STABILITY_BOUND / rho),
                num(rho)
            ),
        )
    }

    /// Refuse up front a run from `t0` whose [`SimProblem::min_steps`] exceed the stored
    /// steps allowed, naming the estimate and the option that raises the limit.
    pub(crate) fn check_cost(&self, t0: f64) -> Result<(), SimError> {
        let mut at = self.clone();
        at.t0 = t0;
        let (steps, why) = at.min_steps();
        let limit = self.options.max_stored_steps as f64;
        if steps.is_finite() && steps <= limit {
            return Ok(());
        }
        let longest = (limit / steps) * (self.options.t_end - t0);
        Err(SimError::invalid(
            "t_end",
            num(self.options.t_end),
            format!(
                "a run to t_end needs at least {} steps ({why}), more than the limit of {} \
                 stored steps (max_stored_steps; `wobble simulate --max-steps N`): end at \
                 most {} s after the start, or raise the limit",
                num(steps.round()),
                num(limit),
                num(longest)
            ),
        ))
    }
}

/// The up-front check of a survey's runs (basin maps, amplitude sweeps): `kind` at `p`
/// run for `span` seconds with `method` may store at most `limit` steps
/// ([`SimProblem::min_steps`]); otherwise an [`SimError::InvalidOption`] naming `field`
/// (the survey's option that sets the run's length) and the estimate — and, where an
/// explicit method meets a stiff damped board, the implicit one that is not bound by it.
pub fn check_run_length(
    kind: crate::model::ModelKind,
    p: &crate::params::Params,
    span: f64,
    limit: usize,
    field: &'static str,
    method: Method,
) -> Result<(), SimError> {
    let (steps, why) = SimProblem::new(kind, p)
        .t_end(span)
        .method(method)
        .min_steps();
    if steps.is_finite() && steps <= limit as f64 {
        return Ok(());
    }
    let stiff = kind.effective(p).board_is_state_at(p) && !method.is_implicit();
    if stiff {
        let implicit = SimProblem::new(kind, p)
            .t_end(span)
            .method(Method::Radau5)
            .min_steps()
            .0;
        if implicit.is_finite() && implicit <= limit as f64 {
            return Err(SimError::invalid(
                "method",
                method.name(),
                format!(
                    "each run of {} s would need at least {} steps ({why}), more than the {} \
                     a run may store; method radau5 (implicit, not bound by the board's \
                     rate) needs about {}",
                    num(span),
                    num(steps.round()),
                    num(limit as f64),
                    num(implicit.round())
                ),
            ));
        }
    }
    Err(SimError::invalid(
        field,
        num(span),
        format!(
            "each run would need at least {} steps ({why}), more than the {} a run may \
             store: at most {} s, or a longer τ",
            num(steps.round()),
            num(limit as f64),
            num(span * limit as f64 / steps)
        ),
    ))
}

/// The PD model behind the singular-surface event (3.3.6), for the PD skater (and the
/// delayed one at τ = 0).
fn pd_model(model: &AnyModel) -> Option<&Controlled> {
    match model {
        // on damped trucks the PD skater's equation is explicit: no singular surface
        AnyModel::Controlled(m)
            if matches!(m.torque_source(), TorqueSource::Pd) && m.board_time_constant() == 0.0 =>
        {
            Some(m)
        }
        _ => None,
    }
}

/// x(t), x′(t) before the start of a run (a history, or the run's own past).
type PastFn<'a> = dyn Fn(f64, &mut [f64], &mut [f64]) + 'a;

/// Integrate `problem` with the effective `model` from (t0, x0) to the problem's t_end,
/// with `hist` on [t0 − τ, t0] for a delayed model.
pub(crate) fn integrate(
    problem: &SimProblem,
    model: &AnyModel,
    t0: f64,
    x0: &[f64],
    hist: &PastFn<'_>,
) -> Result<(Solution, Ending, Vec<String>), SimError> {
    let opts = &problem.options;
    let p = &problem.params;
    // The PD skater stops just before the singular surface B(φ, σ) = 0 of (3.3.6), where
    // σ̇ → ∞ and no integrator can continue.
    let pd = pd_model(model);
    let mut sign = 1.0;
    if let Some(m) = pd {
        let b0 = m.pd_b(x0[1], x0[0]);
        if b0.abs() < SINGULAR_LEVEL {
            return Err(SimError::Model(ModelError::SingularPd {
                phi: x0[1],
                sigma: x0[0],
                b: b0,
                d_tilde: Groups::new(p).d_tilde.unwrap_or(f64::NAN),
            }));
        }
        sign = b0.signum();
    }
    let (events, roles) = solver_events(
        problem.kind,
        opts.stop_at_fall,
        pd.map(|m| (m, sign)),
        &problem.events,
    );
    let mut solver = opts.solver();
    let rate = model.stiffness_rate();
    let scale = if model.delay() > 0.0 {
        model.delay()
    } else {
        opts.t_end - t0
    };
    if rate > 0.0 && !solver.method.resolve(rate, scale).is_implicit() {
        // an explicit method on the damped board: its fast mode is at rest until the
        // torque moves (β in balance), so the step control would let h grow past the
        // stability bound and the first torque jump (t = τ) would blow the stages up;
        // bound h by half the stability bound 7/rate instead
        solver.h_max = solver.h_max.min(0.5 * RK_STABILITY_BOUND / rate);
    }
    if let Some(st) = &opts.settle {
        let (iphi, isig) = super::run::phi_sigma_idx(problem.kind);
        solver.settle = Some(wobble_ode::Settle {
            components: vec![iphi, isig],
            threshold: st.threshold,
            window: st.window,
        });
    }
    let mut warnings = Vec::new();
    let solution = if model.delay() > 0.0 {
        if let Some(law) = &problem.law {
            // the difference operator 1 + Σ_k α_V θ_a g_k e^{−λτ_k} of the law's σ terms
            // (the λ² coefficients of (s + aλ)C at each delay)
            let g = Groups::new(p);
            let a = g.alpha_V * g.theta_a;
            let sum: f64 = law
                .quasi_polynomial()
                .unwrap_or_default()
                .iter()
                .filter(|(c, tau)| *tau > 0.0 && c.len() > 1)
                .map(|(c, _)| (a * c[1]).abs())
                .sum();
            if sum >= 1.0 {
                warnings.push(format!(
                    "Σ|α_V θ_a g_k| over the law's delayed σ terms = {sum:.4} ≥ 1: the neutral \
                     difference operator may be unstable, so no decay in this run can be trusted"
                ));
            }
        }
        // a distributed delay makes the equation retarded: no difference operator
        if let Some(dt) = Groups::new(p)
            .d_tilde
            .filter(|_| !p.distributed_delay() && problem.law.is_none())
        {
            if dt.abs() >= 1.0 {
                warnings.push(format!(
                    "|d̃| = |α_V θ_a d| = {:.4} ≥ 1: the neutral difference operator \
                     1 + d̃ e^(−λτ) is unstable, so no decay in this run can be trusted",
                    dt.abs()
                ));
            }
        }
        match model.several_delays() {
            // separate reflex delays: several constant delays, neutral at τ_D; a delay
            // window's edges, retarded
            Some(delays) => wobble_ode::solve_multi_delay(
                &MultiSystem { model, delays },
                &hist,
                t0,
                x0,
                opts.t_end,
                &solver,
                &events,
            )?,
            None => solve_neutral(&System(model), &hist, t0, x0, opts.t_end, &solver, &events)?,
        }
    } else {
        solve_ode(&System(model), t0, x0, opts.t_end, &solver, &events)?
    };
    let ending = match solution.terminal_event() {
        None if solution.settled_at().is_some() => Ending::Settled {
            t: solution.t_final(),
        },
        None => Ending::Completed,
        Some(e) => match roles[e.index] {
            Role::Fall => Ending::Fell { t: e.t },
            Role::Singular => Ending::Singular { t: e.t },
            Role::User(index) => Ending::Event { index, t: e.t },
        },
    };
    Ok((solution, ending, warnings))
}
