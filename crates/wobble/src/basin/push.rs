//! One push: a simulation from straight running with an initial σ(0) or φ(0), with the early stop once the linearisation governs.

use super::*;

/// The result of one push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum PushOutcome {
    /// No fall within the horizon.
    Survived {
        /// max |φ| over the run \[rad\].
        max_abs_phi: f64,
    },
    /// |φ| reached π/2 at time `t`.
    Fell {
        /// The time \[s\].
        t: f64,
    },
    /// The integrator gave up (e.g. step-size underflow) or the PD skater's implicit
    /// equation became singular; counted as a fall, and counted in [`SafePush::failures`].
    Failed {
        /// The time \[s\].
        t: f64,
    },
}

impl PushOutcome {
    /// Whether the push counts as unsafe.
    pub fn is_fall(&self) -> bool {
        !matches!(self, PushOutcome::Survived { .. })
    }
}

pub(super) fn check_model(kind: ModelKind, p: &Params) -> Result<(), BasinError> {
    crate::capability::require(crate::capability::Analysis::Basin, kind, p)?;
    Ok(())
}

/// Simulate one push of size `size` at parameters `p` (validated).
pub fn push(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    size: f64,
) -> Result<PushOutcome, BasinError> {
    Ok(push_run(kind, p, opts, size)?.outcome)
}

/// One push with what it cost: the outcome, the accepted steps and the simulated time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct PushRun {
    /// The outcome.
    pub outcome: PushOutcome,
    /// Accepted integrator steps, over all chunks (a rerun chunk counted twice).
    pub steps: usize,
    /// How far the run went \[s\]: the fall time, the horizon, or the early stop.
    pub t: f64,
}

/// [`push`] with its cost ([`PushRun`]); the early stop of [`PushOptions::capture`] as in
/// a map.
///
/// # Why the run may stop there
/// The delayed skater's future from t on is fixed by its state over the last τ, (φ, σ)
/// on [t − τ, t] (the control (3.4.1) reads φ, φ̇ at t − τ; X, Y, ψ do not act back). Once
/// max(|φ|, |σ|/α_g) stays below `level = capture · φ*` over a window of at least τ, the
/// run is in the region where the linearised equation (3.4.4)–(3.4.6) governs: the restoring
/// torque's nonlinearity is of relative size (level/φ*)² = capture² (10⁻² by default)
/// against the linear one, and the nearest other equilibria (the saddles at ±φ* that
/// bound the basin) are 1/capture times farther away. There the motion decays like
/// e^{Re λ₁ t}, λ₁ the rightmost root of the characteristic function (3.4.8)
/// ([`sweep::evaluate`], computed once per point), times a bounded transient factor that
/// the margin 1/capture leaves room for; so the run survives the horizon. The window is τ,
/// the segment that fixes the future, checked at every accepted step (under Hale's
/// solution, the default, steps end at every breakpoint kτ, so they are at most τ long)
/// and densely over its last τ. Where
/// |Re λ₁| · horizon < 1 (a linear motion would not even decay by e before the horizon:
/// close to the stability boundary, where the basin can shrink below any fixed level, as
/// at a subcritical Hopf edge) there is no early stop. Checked against
/// runs to the horizon at every point of a 40 × 40 map (`tests/all/basin_warm.rs`): no bracket
/// differs there, nor on 50 × 50 and two other maps across the stability boundaries
/// (docs/performance.md).
pub fn push_run(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    size: f64,
) -> Result<PushRun, BasinError> {
    check_model(kind, p)?;
    let capture = capture_of(kind, p, opts, None);
    push_scaled(kind, p, opts, size, capture, None)
}

/// A user law a map's runs use in place of the parameters' PD law ([`BasinOptions::law`]).
pub(super) type Law<'a> = Option<&'a crate::controller::SharedController>;

/// The early stop of the survived runs at one point ([`PushOptions::capture`]): the same
/// for every push there, so computed once per point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Capture {
    /// max(|φ|, |σ|/α_g) below which the linearisation governs: `capture · φ*`.
    level: f64,
    /// How long the motion must stay below `level` \[s\]: τ, or endless where
    /// |Re λ₁| · horizon < 1.
    window: f64,
}

/// The capture of a point ([`push_run`] says why it is enough), or `None` when runs go to
/// the horizon (`capture` = 0, a history other than the straight line, no delay, a user
/// law, separate delays τ_P ≠ τ_D or a uniform delay window — two lags, τ_P and τ_D or the
/// window's edges τ ∓ w/2: the chunks would have to line up with the breakpoints of every
/// lag, and the window that fixes the future is the longest lag's, not τ — such a run is
/// [`crate::simulate::simulate`]'s with the two delays, to the horizon). A point
/// whose straight-line motion is not asymptotically stable (Re λ₁ ≥ 0 or undecided:
/// nothing says that a small motion decays) gets an endless window: its runs go to the
/// horizon too.
pub(super) fn capture_of(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    law: Law<'_>,
) -> Option<Capture> {
    let chunked = kind.has_delay_at(p)
        && opts.history == HistoryKind::StraightLine
        && law.is_none()
        && p.separate_delays().is_none()
        && p.kernel != crate::controller::Kernel::Window;
    if !(chunked && opts.capture > 0.0) {
        return None;
    }
    let level = opts.capture * equilibrium_tilt(kind, p).unwrap_or(1.0).min(1.0);
    let rate = match sweep::evaluate(kind, p, None) {
        Ok((c, _)) if c.verdict == Some(Verdict::AsymptoticallyStable) && c.abscissa < 0.0 => {
            -c.abscissa
        }
        _ => {
            return Some(Capture {
                level,
                window: f64::INFINITY,
            })
        }
    };
    Some(Capture {
        level,
        // a linear motion that does not decay by e within the horizon: no early stop
        window: if rate * opts.horizon >= 1.0 {
            p.tau
        } else {
            f64::INFINITY
        },
    })
}

pub(super) fn push_scaled(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    size: f64,
    capture: Option<Capture>,
    law: Law<'_>,
) -> Result<PushRun, BasinError> {
    let q = opts.perturbation.apply(p, size);
    if let Some(c) = capture {
        return push_chunked(&q, opts, c);
    }
    let run = match law {
        // the run simulate() makes, with the law as its controller
        Some(l) => SimProblem::new(kind, &q)
            .options(opts.sim_options())
            .history(opts.history)
            .controller(l.clone())
            .solve(),
        None => simulate(kind, &q, &opts.sim_options(), opts.history),
    };
    match run {
        Ok(sim) => {
            let outcome = match sim.ending {
                // (a push run has no `settle`; a settled run survived)
                Ending::Completed | Ending::Settled { .. } => PushOutcome::Survived {
                    max_abs_phi: max_abs_phi_steps(&sim),
                },
                Ending::Fell { t } => PushOutcome::Fell { t },
                Ending::Singular { t } | Ending::Event { t, .. } => PushOutcome::Failed { t },
            };
            Ok(PushRun {
                outcome,
                steps: sim.solution.stats().accepted,
                t: sim.solution.t_final(),
            })
        }
        Err(SimError::Solver(_)) => Ok(PushRun {
            outcome: PushOutcome::Failed { t: f64::NAN },
            steps: 0,
            t: f64::NAN,
        }),
        Err(e) => Err(e.into()),
    }
}

/// The delayed skater in chunks of [`CHUNK`] seconds, each continuing from the last, with
/// the early stop of [`Capture`]: the integrator stops at the first accepted step after
/// which (σ, φ) stayed within the level for the window ([`wobble_ode::Settle`], counted
/// across chunks); the last τ before it is then checked on the dense output as well (a
/// chunk that fails that check is run again without the stop).
pub(super) fn push_chunked(
    q: &Params,
    opts: &PushOptions,
    cap: Capture,
) -> Result<PushRun, BasinError> {
    use crate::simulate::window::{window, Start};
    let model = ModelKind::DelayedPd
        .build(q)
        .map_err(crate::simulate::SimError::from)?;
    // the gamma kernel's skater is an ODE (its chain of lags): no delay to carry
    let delayed = model.delay() > 0.0;
    let alpha_g = Groups::new(q).alpha_g;
    let mut o = wobble_ode::Options::new(opts.method, opts.rtol, opts.atol);
    o.max_stored_steps = 200_000;
    o.max_steps = 800_000;
    o.solution = opts.solution;
    // one threshold for σ and φ: within it, max(|φ|, |σ|/α_g) ≤ level
    let threshold = cap.level * alpha_g.min(1.0);
    // σ, φ (and the damped board's β) within the level: the motion about straight running
    let layout = model.layout();
    let balance = layout.balance();
    let quiet = |x: &[f64]| balance.iter().all(|&i| x[i].abs() <= threshold);
    // Hale's solution jumps at every kτ: chunks of whole multiples of τ end on a breakpoint,
    // so each continues the chain of jumps (wobble_ode carries the right limit over).
    let chunk = match opts.solution {
        wobble_ode::SolutionConcept::Hale => (CHUNK / q.tau).ceil() * q.tau,
        _ => CHUNK,
    };
    let mut x0 = model.initial_state(q);
    let mut prev: Option<wobble_ode::Solution> = None;
    let mut t = 0.0;
    let mut max_phi: f64 = 0.0;
    let mut steps = 0usize;
    let mut xs = vec![0.0; layout.dim()];
    // how long the motion has been quiet at the end of the previous chunk
    let mut quiet_for = 0.0;
    while t < opts.horizon {
        let len = chunk.min(opts.horizon - t).max(q.tau.min(opts.horizon - t));
        let start = match &prev {
            Some(s) => Start::Continue(s),
            None => Start::Fresh,
        };
        let need = cap.window - quiet_for;
        o.settle = (need.is_finite() && need < len).then(|| wobble_ode::Settle {
            components: balance.clone(),
            threshold,
            window: need.max(f64::MIN_POSITIVE),
        });
        // one chunk from `start`: the solution, or the run's end (a fall or a failure)
        let run_chunk =
            |o: &wobble_ode::Options, steps: &mut usize| -> Result<wobble_ode::Solution, PushRun> {
                let sol = window(&model, delayed, &start, &x0, q.V, len, o)
                    .map_err(|_| failed(t, *steps))?;
                *steps += sol.stats().accepted;
                match sol.terminal_event() {
                    Some(ev) => Err(PushRun {
                        outcome: PushOutcome::Fell { t: t + ev.t },
                        steps: *steps,
                        t: t + ev.t,
                    }),
                    None => Ok(sol),
                }
            };
        let mut sol = match run_chunk(&o, &mut steps) {
            Ok(s) => s,
            Err(end) => return Ok(end),
        };
        let mut settled = sol.settled_at();
        if let Some(ts) = settled {
            // the last τ (the state that fixes the future) densely
            let from = (ts - q.tau).max(0.0);
            let n = 16;
            let dense_quiet = (0..=n).all(|k| {
                sol.eval(from + (ts - from) * k as f64 / n as f64, &mut xs)
                    .is_ok_and(|()| quiet(&xs))
            });
            if !dense_quiet {
                settled = None;
                o.settle = None;
                sol = match run_chunk(&o, &mut steps) {
                    Ok(s) => s,
                    Err(end) => return Ok(end),
                };
            }
        }
        let ts = sol.t();
        for i in 0..ts.len() {
            if let Some(x) = sol.state(i) {
                max_phi = max_phi.max(x[layout.phi()].abs());
            }
        }
        let n = 32;
        for k in 0..=n {
            if sol
                .eval(sol.t_final() * k as f64 / n as f64, &mut xs)
                .is_ok()
            {
                max_phi = max_phi.max(xs[layout.phi()].abs());
            }
        }
        t += sol.t_final();
        if settled.is_some() {
            break;
        }
        // the quiet tail of this chunk, carried into the next one's window
        let mut since = sol.t_final();
        for i in (0..ts.len()).rev() {
            match sol.state(i) {
                Some(x) if quiet(x) => since = ts[i],
                _ => break,
            }
        }
        quiet_for = if since == 0.0 && quiet(&x0) {
            quiet_for + sol.t_final()
        } else {
            sol.t_final() - since
        };
        x0 = sol.x_final().to_vec();
        prev = Some(sol);
    }
    Ok(PushRun {
        outcome: PushOutcome::Survived {
            max_abs_phi: max_phi,
        },
        steps,
        t: t.min(opts.horizon),
    })
}

pub(super) fn failed(t: f64, steps: usize) -> PushRun {
    PushRun {
        outcome: PushOutcome::Failed { t },
        steps,
        t,
    }
}

/// The smallest tilt φ* ∈ (0, π/2) of a nontrivial equilibrium (σ = 0, φ = φ* constant,
/// so m_c = p φ*), the scale at which the nonlinearity bends the restoring torque back: the
/// saddles that bound the basin near the saddle-node P_SN (3.4.11). `None` if the
/// restoring torque keeps its sign up to π/2 (sampled at 250 tilts, π/500 apart, then
/// bisected to a relative 2⁻⁴⁴: a map computes it once per point, where 2000 samples cost
/// as much as a short run).
pub fn equilibrium_tilt(kind: ModelKind, p: &Params) -> Option<f64> {
    let model = match kind {
        ModelKind::DelayedPd | ModelKind::Pd => kind.effective(p).build(p).ok()?,
        _ => return None,
    };
    let delayed = kind.has_delay_at(p);
    let layout = model.layout();
    let dim = layout.dim();
    // the skater's angular acceleration σ̇ at rest tilted by φ (a constant lagged state);
    // on damped trucks the board at rest is in the undamped balance, so φ* is the undamped
    // board's (EquationsOfMotion::rest_state)
    // (vectors: the gamma kernel's chain makes dim up to 5 + n)
    let (mut x, z, mut dx) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let mut accel = |phi: f64| -> f64 {
        model.rest_state(phi, &mut x);
        let lag = delayed.then_some(Lag { x: &x, dx: &z });
        match model.rhs(0.0, &x, lag, &mut dx) {
            Ok(()) => dx[layout.sigma()],
            Err(_) => f64::NAN,
        }
    };
    let n = 250;
    let top = std::f64::consts::FRAC_PI_2 * (1.0 - 1e-9);
    let mut a = 1e-6;
    let mut fa = accel(a);
    for k in 1..=n {
        let b = top * k as f64 / n as f64;
        if b <= a {
            continue;
        }
        let fb = accel(b);
        if fa.is_finite() && fb.is_finite() && (fa < 0.0) != (fb < 0.0) {
            let (mut lo, mut hi, flo) = (a, b, fa);
            for _ in 0..44 {
                let m = 0.5 * (lo + hi);
                if (accel(m) < 0.0) == (flo < 0.0) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        a = b;
        fa = fb;
    }
    None
}

/// max |φ| over the accepted steps (cheap; the dense maximum is within the step error).
pub(super) fn max_abs_phi_steps(sim: &crate::simulate::Simulation) -> f64 {
    let mut m: f64 = 0.0;
    let phi = sim.layout().phi();
    for i in 0..sim.solution.t().len() {
        if let Some(x) = sim.solution.state(i) {
            m = m.max(x[phi].abs());
        }
    }
    m
}
