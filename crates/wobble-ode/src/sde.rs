//! Fixed-step integrators for stochastic (neutral) delay differential equations with
//! additive noise, written in difference-operator (Hale) form.
//!
//! # Problem
//!
//! ```text
//! d[𝒟(t, x(t), x(t−τ))] = f(t, x(t), x(t−τ)) dt + G dW(t),      t ≥ t0,
//! x(t) = history(t) on [t0 − τ, t0),   x(t0) = x0,
//! ```
//!
//! with `W` an `m`-dimensional standard Wiener process (`E[dW dWᵀ] = I dt`) and a constant
//! `dim × m` matrix `G` (additive noise). The integrated quantity is `y = 𝒟(t, x, x_τ)`
//! ([`StochasticSystem::difference`]); `x` is recovered from `y` and the lag by the inverse
//! map ([`StochasticSystem::recover`]). A neutral equation `x′ = f + c(x) x′(t−τ) + G ξ`
//! whose neutral term is an exact derivative is brought into this form so that the noise
//! is never differentiated (only `y` is driven by `dW`). An ODE is the case τ = 0 with
//! `𝒟 = identity` (the default of both maps).
//!
//! # Schemes ([`Scheme`])
//!
//! With `ΔW_n = √h Z_n`, `Z_n` standard normal, and `f_n = f(t_n, x_n, x(t_n − τ))`:
//!
//! * **Euler–Maruyama**: `y_{n+1} = y_n + h f_n + G ΔW_n`. Strong order 1 and weak order 1
//!   for additive noise (Milstein's correction vanishes when `G` is constant, so EM *is*
//!   the Milstein scheme here). Kloeden & Platen (1992) §10.2, §10.3, §14.1.
//! * **Stochastic Heun** (predictor–corrector, trapezoidal drift):
//!   `ỹ = y_n + h f_n + G ΔW_n`, `y_{n+1} = y_n + h/2 (f_n + f(t_{n+1}, x̃, x(t_{n+1} − τ))) + G ΔW_n`.
//!   For additive noise: strong order 1 and weak order 2, and order 2 deterministically
//!   (q = 0). Kloeden & Platen §11.1 (additive-noise order-1.0 strong scheme), §15.1 (weak
//!   order 2.0 for additive noise); for delay equations Buckwar, J. Comput. Appl. Math. 125
//!   (2000) 297–307 (the orders carry over with the lag on the grid).
//!
//! Measured in `tests/all/sde.rs` on a linear SDDE with its exact variance and on an OU process
//! with a fine-grid reference on the same Brownian path.
//!
//! # Delay and history
//!
//! The step is `h = τ/k` with `k = ⌈τ/h_requested⌉`, so every lag `t_n − τ = t_{n−k}` is a
//! grid point and no interpolation is needed; the last `k + 1` states are kept in a ring
//! buffer. A step `[t_n, t_{n+1}]` takes its lags from `[t_n − τ, t_{n+1} − τ]`: for
//! `n < k` this lies in `[t0 − τ, t0]` and comes from the history (including its end
//! value at `t0`, the left limit), for `n ≥ k` from the stored grid (with `x(t0) = x0`,
//! the right limit) — as in the deterministic neutral solver, no lag is ever taken across
//! the breakpoint `t0`. At the breakpoint `t0 + τ` the lag jumps from `history(t0)` to
//! `x0` when the two differ. For the pointwise solution
//! ([`StochasticSystem::solution_concept`]), like the pointwise method-of-steps solution of
//! [`crate::solve_neutral`], the state is then kept continuous and `y` is recomputed from it
//! with the new lag (later breakpoints need nothing: the lag is continuous there); for
//! Hale's, `y` is integrated on and `x` jumps at every `t0 + kτ`, as Hale's solution of
//! [`crate::solve_neutral`] does. With `history(t0) = x0` this changes nothing.
//!
//! # Further lags, by interpolation
//!
//! A system may read its state at further constant lags τ_1 … τ_m
//! ([`StochasticSystem::other_lags`]); the lag slices then hold `1 + m` blocks of `dim`,
//! `x(t−τ)` first, then `x(t−τ_e)` in the order given. Only `τ` is put on the grid; the step
//! is shortened, if need be, so that every τ_e ≥ h ([`grid_step_lags`]), so a lag of a step
//! never reaches into the step itself. With r = τ_e/h:
//!
//! * r an integer to 1e-9 (relative): `x(t_m − τ_e)` is the grid value `x_{m−r}` (no
//!   interpolation), taken exactly as the grid lag is — from the history for the whole
//!   step while `t_n − τ_e < t0`, re-based at `t0 + τ_e` for the pointwise solution;
//! * otherwise, with c = ⌈r⌉ and θ = c − r: `x(t_m − τ_e) = (1 − θ) x_{m−c} + θ x_{m−c+1}`,
//!   linear interpolation of the stored grid (from the history where `t_m − τ_e < t0`, so
//!   no interpolation spans the breakpoint t0). Its error is h²/8 · max|x″| on a smooth
//!   path and, on a component that is C¹ along a path with a Hölder-½ derivative (a
//!   position whose rate is driven by the noise), O(h^{3/2}) in mean square: within the
//!   schemes' strong order 1 and deterministic order 2 (Heun). A component driven by the
//!   noise itself is only Hölder-½, and linear interpolation of it is O(h^{1/2})
//!   pointwise: a system keeps the scheme's order by reading such components at the grid
//!   lag τ only (the skater of `wobble::noise` reads only φ at an interpolated lag).
//!   A breakpoint t0 + τ_e then lies inside a step: the pointwise re-base is not made
//!   there, and a lag that jumps at t0 costs that step first order.
//!
//! # Cost
//! `k` (or `⌈(t_end − t0)/h⌉`) steps of 1 (EM) or 2 (Heun) drift evaluations and `m`
//! normal variates each (a further lag adds one interpolation of `dim` numbers per stage);
//! memory `(k + 1) · dim` numbers per run (`(⌈max lag/h⌉ + 1) · dim` with further lags),
//! independent of `t_end`.

use crate::error::{Error, RhsError};
use crate::SolutionConcept;

/// A stochastic (neutral) delay equation with additive noise in difference-operator form
/// (see the [module documentation](self)).
pub trait StochasticSystem {
    /// Dimension of `x` (and of `y`).
    fn dim(&self) -> usize;
    /// Number of independent Wiener processes `m` (columns of `G`).
    fn noise_dim(&self) -> usize {
        1
    }
    /// Which solution when the history's end value differs from `x0`
    /// ([`SolutionConcept`]): with [`Hale`](SolutionConcept::Hale) `y = 𝒟(x, x_τ)` is simply
    /// integrated on, so `x` jumps wherever the lag does (at `t0 + kτ`); with
    /// [`Pointwise`](SolutionConcept::Pointwise) (default) `y` is re-based at `t0 + τ` so
    /// that `x` stays continuous, as in [`crate::solve_neutral`]'s pointwise solution.
    fn solution_concept(&self) -> SolutionConcept {
        SolutionConcept::Pointwise
    }
    /// The constant delay τ ≥ 0 (0: an ordinary SDE; the lag slices are then `x` itself).
    fn delay(&self) -> f64 {
        0.0
    }
    /// Further constant lags τ_e > 0 at which the system reads its state, after the grid
    /// delay τ (which must then be > 0): their values come by interpolation of the stored
    /// grid (see the [module documentation](self)) as blocks `1 …` of the lag slices.
    /// None by default (the lag slices are then one block, `x(t−τ)`).
    fn other_lags(&self) -> &[f64] {
        &[]
    }
    /// The difference operator `y = 𝒟(t, x, x_τ)`; identity by default.
    fn difference(&self, _t: f64, x: &[f64], _x_tau: &[f64], y: &mut [f64]) {
        y.copy_from_slice(x);
    }
    /// Its inverse: `x` from `y` and the lag; identity by default.
    fn recover(&self, _t: f64, y: &[f64], _x_tau: &[f64], x: &mut [f64]) {
        x.copy_from_slice(y);
    }
    /// The drift `f(t, x, x_τ)`, written into `dy`.
    fn drift(&self, t: f64, x: &[f64], x_tau: &[f64], dy: &mut [f64]) -> Result<(), RhsError>;
    /// The constant noise matrix `G`, `dim × noise_dim`, row-major into `g`.
    fn diffusion(&self, g: &mut [f64]);
}

/// The stochastic integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Scheme {
    /// Euler–Maruyama: strong order 1, weak order 1 (additive noise).
    EulerMaruyama,
    /// Stochastic Heun: strong order 1, weak order 2 (additive noise); 2 drift evaluations.
    #[default]
    Heun,
}

impl Scheme {
    /// The name used on the command line and in outputs (`euler`, `heun`).
    pub fn name(self) -> &'static str {
        match self {
            Scheme::EulerMaruyama => "euler",
            Scheme::Heun => "heun",
        }
    }
    /// Strong order of convergence for additive noise.
    pub fn strong_order(self) -> f64 {
        1.0
    }
    /// Weak order of convergence for additive noise.
    pub fn weak_order(self) -> f64 {
        match self {
            Scheme::EulerMaruyama => 1.0,
            Scheme::Heun => 2.0,
        }
    }
}

/// The step actually taken for a requested step `h` and delay `tau`: `τ/⌈τ/h⌉` when τ > 0
/// (the lag on the grid), else `h`. `None` for a non-positive or non-finite `h`.
pub fn grid_step(h: f64, tau: f64) -> Option<(f64, usize)> {
    if !(h.is_finite() && h > 0.0 && tau.is_finite() && tau >= 0.0) {
        return None;
    }
    if tau == 0.0 {
        return Some((h, 0));
    }
    // a tiny slack so that τ/h = 30 exactly in decimal is not rounded up to 31
    let k = ((tau / h) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    Some((tau / k as f64, k))
}

/// The step for a requested `h`, the grid delay `tau` and the further lags `others`
/// ([`StochasticSystem::other_lags`]): [`grid_step`] of `min(h, min others)`, so that τ is a
/// grid point and every further lag is at least one step (with no further lags,
/// [`grid_step`] itself). `None` for an invalid `h`, a further lag that is not finite and
/// > 0, or further lags without a grid delay τ > 0.
pub fn grid_step_lags(h: f64, tau: f64, others: &[f64]) -> Option<(f64, usize)> {
    if others.is_empty() {
        return grid_step(h, tau);
    }
    if !(tau.is_finite() && tau > 0.0) || others.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
        return None;
    }
    grid_step(others.iter().copied().fold(h, f64::min), tau)
}

/// Where a further lag τ_e sits on the grid of step h (module documentation).
#[derive(Debug, Clone, Copy)]
enum Offset {
    /// τ_e = r h, r an integer to 1e-9: the grid value r steps back.
    Exact(usize),
    /// Between the grid values c and c − 1 steps back, weight θ = c − τ_e/h on the later.
    Between { c: usize, theta: f64 },
}

impl Offset {
    fn of(lag: f64, h: f64) -> Offset {
        let r = lag / h;
        let rr = r.round();
        if (r - rr).abs() <= 1e-9 * rr.max(1.0) {
            Offset::Exact(rr as usize)
        } else {
            let c = r.ceil();
            Offset::Between {
                c: c as usize,
                theta: c - r,
            }
        }
    }
    /// The grid values the offset reaches back.
    fn reach(self) -> usize {
        match self {
            Offset::Exact(k) | Offset::Between { c: k, .. } => k,
        }
    }
}

/// The largest τ/h accepted (the ring buffer holds τ/h + 1 states).
pub const MAX_LAG_SLOTS: usize = 100_000_000;

/// What the observer wants after seeing a grid point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Control {
    /// Go on.
    Continue,
    /// End the run here (e.g. an event was reached).
    Stop,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdeRun {
    /// The step taken (`τ/k` for delay equations).
    pub h: f64,
    /// Steps taken.
    pub steps: usize,
    /// The last grid time.
    pub t_final: f64,
    /// Whether the observer stopped the run before `t_end`.
    pub stopped: bool,
}

/// Integrate `sys` from `t0` (state `x0`, `history` on `[t0 − max lag, t0]`) on a fixed
/// grid of step ≈ `h` (see [`grid_step_lags`]) for `⌈(t_end − t0)/h⌉` steps, so the last grid time is
/// the first one ≥ `t_end`. `normals` fills its slice with independent standard normal
/// variates (one per Wiener process per step); `observe(n, t_n, x_n)` sees every grid
/// point, from `n = 0`, and may stop the run.
///
/// Errors: invalid `h`, `t_end ≤ t0`, a delay < 0, further lags not > 0 or without a
/// delay > 0, a non-finite history value, a drift failure or a non-finite state.
#[allow(clippy::too_many_arguments)]
pub fn integrate_sde<S, H, N, O>(
    sys: &S,
    scheme: Scheme,
    history: &H,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    h: f64,
    normals: N,
    observe: O,
) -> Result<SdeRun, Error>
where
    S: StochasticSystem + ?Sized,
    H: Fn(f64, &mut [f64]) + ?Sized,
    N: FnMut(&mut [f64]),
    O: FnMut(usize, f64, &[f64]) -> Control,
{
    let dim = sys.dim();
    let tau = sys.delay();
    if x0.len() != dim {
        return Err(Error::InvalidOption {
            field: "x0",
            value: format!("{} components", x0.len()),
            allowed: "the initial state must have the system's dimension",
        });
    }
    if !(tau.is_finite() && tau >= 0.0) {
        return Err(Error::InvalidOption {
            field: "delay",
            value: tau.to_string(),
            allowed: "the delay must be a finite number ≥ 0",
        });
    }
    let others = sys.other_lags();
    let lags_ok =
        others.iter().all(|l| l.is_finite() && *l > 0.0) && (others.is_empty() || tau > 0.0);
    if !lags_ok {
        return Err(Error::InvalidOption {
            field: "other_lags",
            value: format!("{others:?} with the delay {tau}"),
            allowed: "further lags must be finite and > 0, after a grid delay > 0",
        });
    }
    let (h, k) = grid_step_lags(h, tau, others).ok_or_else(|| Error::InvalidOption {
        field: "h",
        value: h.to_string(),
        allowed: "the step must be a finite number > 0",
    })?;
    let offsets: Vec<Offset> = others.iter().map(|&l| Offset::of(l, h)).collect();
    let reach = offsets.iter().map(|o| o.reach()).fold(k, usize::max);
    if reach > MAX_LAG_SLOTS {
        return Err(Error::InvalidOption {
            field: "h",
            value: h.to_string(),
            allowed: "the step is too small for the delay: τ/h (and every further lag over h) must be ≤ 10⁸ (the lag buffer)",
        });
    }
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(Error::InvalidOption {
            field: "t_end",
            value: t_end.to_string(),
            allowed: "the end time must be finite and after t0",
        });
    }
    let n_steps = (((t_end - t0) / h) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    if let Some(c) = x0.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFiniteState {
            t: t0,
            component: c,
        });
    }

    // two loops from one text: without further lags their branches are compiled out, so
    // the one-lag runs step exactly as they did before further lags existed
    let grid = (h, k, tau, reach, n_steps);
    if offsets.is_empty() {
        steps::<false, S, H, N, O>(
            sys, scheme, history, t0, x0, grid, &offsets, normals, observe,
        )
    } else {
        steps::<true, S, H, N, O>(
            sys, scheme, history, t0, x0, grid, &offsets, normals, observe,
        )
    }
}

/// The stepping of [`integrate_sde`] after its checks, on the grid (h, k, τ, reach, steps);
/// `WIDE`: the system reads further lags at `offsets`.
#[allow(clippy::too_many_arguments)]
fn steps<const WIDE: bool, S, H, N, O>(
    sys: &S,
    scheme: Scheme,
    history: &H,
    t0: f64,
    x0: &[f64],
    (h, k, tau, reach, n_steps): (f64, usize, f64, usize, usize),
    offsets: &[Offset],
    mut normals: N,
    mut observe: O,
) -> Result<SdeRun, Error>
where
    S: StochasticSystem + ?Sized,
    H: Fn(f64, &mut [f64]) + ?Sized,
    N: FnMut(&mut [f64]),
    O: FnMut(usize, f64, &[f64]) -> Control,
{
    let dim = sys.dim();
    let m = sys.noise_dim();
    let others = sys.other_lags();
    let mut g = vec![0.0; dim * m];
    sys.diffusion(&mut g);
    let delayed = k > 0;
    // ring buffer of the last reach + 1 states (reach = k without further lags):
    // slot(i) = i mod (reach + 1)
    let slots = reach + 1;
    let wide = WIDE;
    // the lag blocks of the stages (a: t_n, b: t_{n+1}) and of the step's end (f)
    let width = dim * (1 + offsets.len());
    let (mut lag_a, mut lag_b, mut lag_f) = if wide {
        (vec![0.0; width], vec![0.0; width], vec![0.0; width])
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    let mut ring = vec![0.0; slots * dim];
    ring[..dim].copy_from_slice(x0);
    let mut hist_a = vec![0.0; dim];
    let mut hist_b = vec![0.0; dim];
    let mut y = vec![0.0; dim];
    let mut x = x0.to_vec();
    let mut xt = vec![0.0; dim];
    let mut yt = vec![0.0; dim];
    let mut f0 = vec![0.0; dim];
    let mut f1 = vec![0.0; dim];
    let mut z = vec![0.0; m];
    let mut dw = vec![0.0; dim];
    let sqrt_h = h.sqrt();

    let eval_history = |t: f64, out: &mut [f64]| -> Result<(), Error> {
        history(t, out);
        match out.iter().position(|v| !v.is_finite()) {
            Some(c) => Err(Error::NonFiniteHistory { t, component: c }),
            None => Ok(()),
        }
    };
    let drift = |t: f64, x: &[f64], lag: &[f64], dy: &mut [f64]| -> Result<(), Error> {
        sys.drift(t, x, lag, dy).map_err(|e| Error::Rhs {
            t,
            message: e.message,
        })?;
        match dy.iter().position(|v| !v.is_finite()) {
            Some(c) => Err(Error::NonFiniteDerivative { t, component: c }),
            None => Ok(()),
        }
    };

    // the further lag e at grid time t_m: the history while t_m − τ_e < t0 (for the whole
    // step n while t_n − τ_e < t0 when τ_e is a grid lag, `step` = Some(n)), else the grid
    let other = |ring: &[f64],
                 e: usize,
                 m: usize,
                 step: Option<usize>,
                 out: &mut [f64]|
     -> Result<(), Error> {
        let from_history = match (offsets[e], step) {
            (Offset::Exact(ke), Some(n)) => n < ke,
            (o, _) => m < o.reach(),
        };
        if from_history {
            return eval_history(t0 + m as f64 * h - others[e], out);
        }
        match offsets[e] {
            Offset::Exact(ke) => {
                let a = ((m - ke) % slots) * dim;
                out.copy_from_slice(&ring[a..a + dim]);
            }
            Offset::Between { c, theta } => {
                let a = ((m - c) % slots) * dim;
                let b = ((m + 1 - c) % slots) * dim;
                for i in 0..dim {
                    out[i] = (1.0 - theta) * ring[a + i] + theta * ring[b + i];
                }
            }
        }
        Ok(())
    };

    if delayed {
        eval_history(t0 - tau, &mut hist_a)?;
        if wide {
            lag_a[..dim].copy_from_slice(&hist_a);
            for e in 0..offsets.len() {
                other(&ring, e, 0, None, &mut lag_a[(e + 1) * dim..(e + 2) * dim])?;
            }
            sys.difference(t0, x0, &lag_a, &mut y);
        } else {
            sys.difference(t0, x0, &hist_a, &mut y);
        }
    } else {
        sys.difference(t0, x0, x0, &mut y);
    }
    if observe(0, t0, x0) == Control::Stop {
        return Ok(SdeRun {
            h,
            steps: 0,
            t_final: t0,
            stopped: true,
        });
    }
    for n in 0..n_steps {
        let t = t0 + n as f64 * h;
        let t1 = t0 + (n + 1) as f64 * h;
        // lags of the step: x(t_n − τ) and x(t_{n+1} − τ)
        let (lag0, lag1): (&[f64], &[f64]) = if !delayed {
            (&[], &[])
        } else if n < k {
            eval_history(t - tau, &mut hist_a)?;
            eval_history(t1 - tau, &mut hist_b)?;
            (&hist_a, &hist_b)
        } else {
            let a = ((n - k) % slots) * dim;
            let b = ((n + 1 - k) % slots) * dim;
            (&ring[a..a + dim], &ring[b..b + dim])
        };
        let (lag0, lag1): (&[f64], &[f64]) = if wide {
            lag_a[..dim].copy_from_slice(lag0);
            lag_b[..dim].copy_from_slice(lag1);
            for e in 0..offsets.len() {
                let block = (e + 1) * dim..(e + 2) * dim;
                other(&ring, e, n, Some(n), &mut lag_a[block.clone()])?;
                other(&ring, e, n + 1, Some(n), &mut lag_b[block])?;
            }
            (&lag_a, &lag_b)
        } else {
            (lag0, lag1)
        };
        let lag0 = if delayed { lag0 } else { &x[..] };
        drift(t, &x, lag0, &mut f0)?;
        normals(&mut z);
        for i in 0..dim {
            let mut s = 0.0;
            for j in 0..m {
                s += g[i * m + j] * z[j];
            }
            dw[i] = s * sqrt_h;
        }
        match scheme {
            Scheme::EulerMaruyama => {
                for i in 0..dim {
                    y[i] += h * f0[i] + dw[i];
                }
            }
            Scheme::Heun => {
                for i in 0..dim {
                    yt[i] = y[i] + h * f0[i] + dw[i];
                }
                if delayed {
                    sys.recover(t1, &yt, lag1, &mut xt);
                    drift(t1, &xt, lag1, &mut f1)?;
                } else {
                    sys.recover(t1, &yt, &yt, &mut xt);
                    drift(t1, &xt, &xt, &mut f1)?;
                }
                for i in 0..dim {
                    y[i] += 0.5 * h * (f0[i] + f1[i]) + dw[i];
                }
            }
        }
        if let Some(c) = y.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteState {
                t: t1,
                component: c,
            });
        }
        // the state at t_{n+1}, recovered with the lag the next step starts from
        if wide {
            // the grid lag as below; a further lag on the grid is re-based at its own
            // breakpoint t0 + τ_e as the grid lag is at t0 + τ
            if n + 1 < k {
                lag_f[..dim].copy_from_slice(&hist_b);
            } else {
                let a = ((n + 1 - k) % slots) * dim;
                lag_f[..dim].copy_from_slice(&ring[a..a + dim]);
            }
            for e in 0..offsets.len() {
                other(
                    &ring,
                    e,
                    n + 1,
                    None,
                    &mut lag_f[(e + 1) * dim..(e + 2) * dim],
                )?;
            }
            let breakpoint = n + 1 == k
                || offsets
                    .iter()
                    .any(|o| matches!(o, Offset::Exact(ke) if *ke == n + 1));
            if breakpoint && sys.solution_concept() == SolutionConcept::Pointwise {
                // keep x continuous: recover with the lags the step ended on, re-base y
                sys.recover(t1, &y, &lag_b, &mut x);
                sys.difference(t1, &x, &lag_f, &mut yt);
                y.copy_from_slice(&yt);
            } else {
                sys.recover(t1, &y, &lag_f, &mut x);
            }
        } else if !delayed {
            sys.recover(t1, &y, &y, &mut x);
        } else if n + 1 < k {
            sys.recover(t1, &y, &hist_b, &mut x);
        } else if n + 1 == k && sys.solution_concept() == SolutionConcept::Pointwise {
            // breakpoint t0 + τ: keep x continuous, re-base y on the new lag x(t0) = x0
            sys.recover(t1, &y, &hist_b, &mut x);
            let x0s = &ring[..dim];
            sys.difference(t1, &x, x0s, &mut yt);
            y.copy_from_slice(&yt);
        } else {
            let a = ((n + 1 - k) % slots) * dim;
            sys.recover(t1, &y, &ring[a..a + dim], &mut x);
        }
        if delayed {
            let s = ((n + 1) % slots) * dim;
            ring[s..s + dim].copy_from_slice(&x);
        }
        if observe(n + 1, t1, &x) == Control::Stop {
            return Ok(SdeRun {
                h,
                steps: n + 1,
                t_final: t1,
                stopped: true,
            });
        }
    }
    Ok(SdeRun {
        h,
        steps: n_steps,
        t_final: t0 + n_steps as f64 * h,
        stopped: false,
    })
}
