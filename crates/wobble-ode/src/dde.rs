//! Neutral delay differential equations with one constant delay, by the method of steps.

use crate::rk::{drive, Breaks, StageRhs};
use crate::{Error, Event, Options, RhsError, Solution, SolutionConcept};

/// A neutral delay equation `x′(t) = f(t, x(t), x(t−τ), x′(t−τ))` with constant `τ > 0`.
///
/// A retarded equation simply ignores `dx_tau`.
pub trait NeutralDdeSystem {
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// The delay τ (> 0, finite).
    fn delay(&self) -> f64;
    /// How many leading components of the lag the right-hand side reads: `x_tau[i]`,
    /// `dx_tau[i]` for `i <` this (at most [`dim`](NeutralDdeSystem::dim), the default).
    /// After the first breakpoint interval only those are interpolated from the dense
    /// output; the others are NaN (from the initial history they are its values).
    fn lag_components(&self) -> usize {
        self.dim()
    }
    /// Write `f(t, x, x_tau, dx_tau)` into `dxdt`.
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        x_tau: &[f64],
        dx_tau: &[f64],
        dxdt: &mut [f64],
    ) -> Result<(), RhsError>;

    /// The Jacobian `∂f/∂x` with respect to the *current* state (row-major `dim × dim`) for
    /// implicit methods: return `Ok(true)` after writing it, `Ok(false)` (the default) to
    /// have it approximated by forward differences. The delayed arguments are fixed by the
    /// method of steps, so they do not enter.
    fn jacobian(
        &self,
        _t: f64,
        _x: &[f64],
        _x_tau: &[f64],
        _dx_tau: &[f64],
        _jac: &mut [f64],
    ) -> Result<bool, RhsError> {
        Ok(false)
    }

    /// Stiffness hint for [`Method::Auto`](crate::Method::Auto): an estimate of the largest
    /// decay rate `|λ|` of `∂f/∂x` (1/time), 0 (the default) for a non-stiff system. The
    /// rule is [`Method::resolve`](crate::Method::resolve), with the delay as time scale.
    fn stiffness_rate(&self) -> f64 {
        0.0
    }

    /// Whether the system states Hale's jump map ([`jump`](NeutralDdeSystem::jump)), which
    /// [`SolutionConcept::Hale`] needs. Default `false`.
    fn states_jump(&self) -> bool {
        false
    }

    /// Hale's jump map at a breakpoint `t = t0 + kτ`: given the left limit `x(t⁻)` and both
    /// limits of the lag, `x(t⁻−τ)` (`lag_left`) and `x(t⁺−τ)` (`lag_right`), write the right
    /// limit `x(t⁺)` into `x_right`. For an equation in difference-operator form
    /// `d/dt 𝒟(x(t), x(t−τ)) = g(t, x(t), x(t−τ))` this solves
    /// `𝒟(x(t⁺), lag_right) = 𝒟(x(t⁻), lag_left)`; for `x′ = a x + b x(t−τ) + c x′(t−τ)`
    /// (`𝒟 = x − c x(t−τ)`) it is `x(t⁺) = x(t⁻) + c (lag_right − lag_left)`.
    /// Only called when [`states_jump`](NeutralDdeSystem::states_jump) is true; the default
    /// keeps `x` continuous.
    fn jump(
        &self,
        t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) -> Result<(), RhsError> {
        let _ = (t, lag_left, lag_right);
        x_right.copy_from_slice(x_left);
        Ok(())
    }
}

/// The initial history on `[t0 − τ, t0]`: `x(t)` and `x′(t)`.
///
/// Implemented for closures `Fn(t, &mut x, &mut dx)`. At `t0` it gives the left limits; the
/// state `x(t0)` passed to the solver may differ from the history's value there.
pub trait History {
    /// Write `x(t)` and `x′(t)` for `t ∈ [t0 − τ, t0]`.
    fn history(&self, t: f64, x: &mut [f64], dxdt: &mut [f64]);
}

impl<F: Fn(f64, &mut [f64], &mut [f64])> History for F {
    fn history(&self, t: f64, x: &mut [f64], dxdt: &mut [f64]) {
        self(t, x, dxdt)
    }
}

struct NeutralRhs<'a, S: ?Sized, H: ?Sized> {
    system: &'a S,
    history: &'a H,
    t0: f64,
    tau: f64,
    x_tau: Vec<f64>,
    dx_tau: Vec<f64>,
    concept: SolutionConcept,
    lag_left: Vec<f64>,
    /// The leading components of the lag the system reads ([`NeutralDdeSystem::lag_components`]).
    lag_n: usize,
    /// The step the last lag was found in ([`Solution::locate_near`]).
    hint: usize,
    /// Whether the components of `x_tau`, `dx_tau` from `lag_n` on are NaN already (the
    /// dense output's look-up writes only the first `lag_n`; the history and the jump map
    /// write them all).
    tail_nan: bool,
}

impl<S: NeutralDdeSystem + ?Sized, H: History + ?Sized> NeutralRhs<'_, S, H> {
    /// `x(t − τ)`, `x′(t − τ)` into `x_tau`, `dx_tau`.
    #[inline]
    fn lags(&mut self, hist: &Solution, interval: usize, t: f64) -> Result<(), Error> {
        let tl = t - self.tau;
        if interval == 0 {
            let tl = tl.min(self.t0);
            self.tail_nan = false;
            self.history.history(tl, &mut self.x_tau, &mut self.dx_tau);
            let bad = self
                .x_tau
                .iter()
                .chain(self.dx_tau.iter())
                .position(|v| !v.is_finite());
            if let Some(p) = bad {
                return Err(Error::NonFiniteHistory {
                    t: tl,
                    component: p % self.x_tau.len(),
                });
            }
        } else {
            // The lag of a step in breakpoint interval k lies in interval k − 1: only its
            // steps are searched, so no interpolant is used across a breakpoint.
            let lo = hist.interval_start[interval - 1];
            let hi = hist.interval_start[interval];
            let i = hist.locate_near(tl, lo, hi, self.hint);
            self.hint = i;
            let n = self.lag_n;
            // two components (the skater's σ, φ) with DOP853: the look-up unrolled
            let lead = if n == 2 {
                hist.eval_lead::<2>(i, tl)
            } else {
                None
            };
            match lead {
                Some((x, dx)) => {
                    self.x_tau[..2].copy_from_slice(&x);
                    self.dx_tau[..2].copy_from_slice(&dx);
                }
                None => {
                    hist.eval_step_first(i, tl, n, Some(&mut self.x_tau), Some(&mut self.dx_tau))
                }
            }
            if n < self.x_tau.len() && !self.tail_nan {
                self.x_tau[n..].fill(f64::NAN);
                self.dx_tau[n..].fill(f64::NAN);
                self.tail_nan = true;
            }
        }
        Ok(())
    }
}

impl<S: NeutralDdeSystem + ?Sized, H: History + ?Sized> StageRhs for NeutralRhs<'_, S, H> {
    #[inline]
    fn eval(
        &mut self,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<(), Error> {
        self.lags(hist, interval, t)?;
        self.system
            .rhs(t, x, &self.x_tau, &self.dx_tau, dx)
            .map_err(|e| Error::Rhs {
                t,
                message: e.message,
            })
    }

    fn jacobian(
        &mut self,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        jac: &mut [f64],
    ) -> Result<bool, Error> {
        self.lags(hist, interval, t)?;
        self.system
            .jacobian(t, x, &self.x_tau, &self.dx_tau, jac)
            .map_err(|e| Error::Rhs {
                t,
                message: e.message,
            })
    }

    fn jump(
        &mut self,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &mut [f64],
    ) -> Result<bool, Error> {
        if self.concept != SolutionConcept::Hale || interval == 0 {
            return Ok(false);
        }
        // The lag t − τ is the breakpoint t0 + (k−1)τ: its left limit is the end of interval
        // k − 2 (the history's end value for k = 1), its right limit the start of interval
        // k − 1 (x0 for k = 1).
        let tl = t - self.tau;
        let first = hist.interval_start[interval - 1];
        self.tail_nan = false;
        if interval == 1 {
            self.history
                .history(self.t0, &mut self.lag_left, &mut self.dx_tau);
            if let Some(p) = self.lag_left.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFiniteHistory {
                    t: self.t0,
                    component: p,
                });
            }
        } else {
            hist.eval_step(first - 1, tl, Some(&mut self.lag_left), None);
        }
        hist.eval_step(first, tl, Some(&mut self.x_tau), None);
        let left = x.to_vec();
        self.system
            .jump(t, &left, &self.lag_left, &self.x_tau, x)
            .map_err(|e| Error::Rhs {
                t,
                message: e.message,
            })?;
        Ok(true)
    }
}

/// Integrate the neutral delay equation from `t0` to `t_end > t0` with initial state
/// `x(t0) = x0` and initial history `history` on `[t0 − τ, t0]`.
///
/// See the crate documentation (“Neutral DDE solver”) for the method. Steps end on every
/// breakpoint `t0 + kτ` and never exceed τ. [`Options::solution`] selects the solution
/// ([`SolutionConcept`]); the result names it ([`Solution::concept`]) and, for Hale's,
/// lists the jumps ([`Solution::jumps`]).
pub fn solve_neutral<S: NeutralDdeSystem + ?Sized, H: History + ?Sized>(
    system: &S,
    history: &H,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &Options,
    events: &[Event<'_>],
) -> Result<Solution, Error> {
    let tau = system.delay();
    if !(tau.is_finite() && tau > 0.0) {
        return Err(Error::InvalidOption {
            field: "delay",
            value: format!("{tau:?}"),
            allowed: "the delay τ must be > 0 and finite",
        });
    }
    if t_end.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) {
        return Err(Error::InvalidOption {
            field: "t_end",
            value: format!("{t_end:?}"),
            allowed: "delay equations integrate forward: t_end > t0, both finite",
        });
    }
    if opts.solution == SolutionConcept::Hale && !system.states_jump() {
        return Err(Error::InvalidOption {
            field: "solution",
            value: "hale".to_string(),
            allowed: "Hale's solution needs a system that states its jump map \
                      (NeutralDdeSystem::states_jump); use the pointwise concept",
        });
    }
    let dim = system.dim();
    let mut rhs = NeutralRhs {
        system,
        history,
        t0,
        tau,
        x_tau: vec![0.0; dim],
        dx_tau: vec![0.0; dim],
        concept: opts.solution,
        lag_left: vec![0.0; dim],
        lag_n: system.lag_components().min(dim),
        hint: 0,
        tail_nan: false,
    };
    let rate = system.stiffness_rate();
    drive(
        &mut rhs,
        dim,
        t0,
        x0,
        t_end,
        opts,
        events,
        Breaks::Uniform(tau),
        rate,
    )
}
