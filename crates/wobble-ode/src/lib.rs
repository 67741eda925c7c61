//! # wobble-ode
//!
//! Adaptive explicit Runge–Kutta integrators and an implicit Radau IIA method for stiff
//! problems, all with dense output and event location, and solvers for neutral delay
//! differential equations with one or several constant delays built on them.
//! Domain-agnostic: no I/O, no printing, no panics on user input (every failure is an
//! [`Error`]).
//!
//! | what | entry point |
//! |---|---|
//! | `x′ = f(t, x)` | [`solve_ode`] with an [`OdeSystem`] |
//! | `x′ = f(t, x(t), x(t−τ), x′(t−τ))` | [`solve_neutral`] with a [`NeutralDdeSystem`] and a [`History`] |
//! | `x′ = f(t, x(t), x(t−τ_1…τ_m), x′(t−τ_i) of the neutral delays)` | [`solve_multi_delay`] with a [`MultiDelaySystem`] ([`Lags`]) and a [`History`] |
//! | `d𝒟(x, x_τ) = f(t, x, x_τ) dt + G dW` (stochastic, fixed step) | [`integrate_sde`] with a [`StochasticSystem`] ([`sde`]) |
//! | method, tolerances, limits | [`Options`], [`Method`], [`Tolerance`] |
//! | events `g(t, x) = 0` | [`Event`], [`Direction`] → [`EventHit`] |
//! | result | [`Solution`]: step times, states, [`Solution::eval`] anywhere, [`Solution::sample`], [`Stats`] |
//!
//! ```
//! use wobble_ode::{solve_ode, Direction, Event, Method, OdeSystem, Options, RhsError};
//!
//! /// A ball in free fall: y″ = −g.
//! struct Ball;
//! impl OdeSystem for Ball {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
//!         dxdt[0] = x[1];
//!         dxdt[1] = -9.81;
//!         Ok(())
//!     }
//! }
//!
//! let ground = Event::new(|_t, x: &[f64]| x[0]).direction(Direction::Falling).terminal();
//! let sol = solve_ode(&Ball, 0.0, &[10.0, 0.0], 100.0, &Options::new(Method::Dop853, 1e-10, 1e-12), &[ground])?;
//! assert!((sol.t_final() - (20.0f64 / 9.81).sqrt()).abs() < 1e-10);
//! let mut x = [0.0; 2];
//! sol.eval(1.0, &mut x)?; // dense output of the method's own order
//! assert!((x[0] - (10.0 - 9.81 / 2.0)).abs() < 1e-10);
//! # Ok::<(), wobble_ode::Error>(())
//! ```
//!
//! ## Error control (DOPRI5, DOP853)
//!
//! Component `i` of the local error estimate is scaled by
//! `sc_i = atol_i + rtol_i · max(|x_i(t)|, |x_i(t+h)|)`; a step is accepted when the RMS of the
//! scaled estimate is ≤ 1 (DOP853 combines its 5th- and 3rd-order estimators as Hairer's
//! code does). The next step is `h · min(facc1, max(facc2, err^α / errold^β / safety))⁻¹`:
//! Hairer's PI controller with β = [`Options::beta`] (default 0.04). The first step is chosen
//! by Hairer's `hinit` (HNW I, §II.4) unless [`Options::h_init`] is given. A step size below
//! the resolution of `t` is [`Error::StepSizeUnderflow`]; [`Options::max_steps`] and
//! [`Options::max_stored_steps`] bound the work and the memory.
//! [`Options::fixed_step`] switches error control off (for convergence studies).
//!
//! A NaN or infinite stage value (`f`, or a stage state) rejects the step in every method
//! (Radau5's Newton iterates included), as an error estimate of ∞ would: a smaller step may
//! keep clear of where `f` is not defined. If `h` shrinks to the resolution of `t` that way,
//! the error is [`Error::NonFiniteDerivative`] (or [`Error::NonFiniteState`]) with the
//! stage's `t` and the component, not [`Error::StepSizeUnderflow`]; with a fixed step, or at
//! an accepted state (the start, a breakpoint), it is that error at once.
//!
//! # DOPRI5
//!
//! ## Method
//! The 7-stage Dormand–Prince pair of orders 5(4), first same as last (FSAL: 6 evaluations
//! per step), with Shampine's continuous extension of order 4: on a step,
//! `u(θ) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))` with `r1 = x_n`, `r2 = x_{n+1} − x_n`,
//! `r3 = h k1 − r2`, `r4 = r2 − h k7 − r3`, `r5 = h Σ d_j k_j`; it interpolates `x` and `x′` at
//! both ends. Coefficients of Hairer's `dopri5.f`.
//!
//! ## Requirements
//! A non-stiff problem with `f` smooth (C⁵) on each integration interval; discontinuities in
//! `f` should be stops of separate integrations (or, for delay equations, breakpoints).
//!
//! ## Reference
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4 (step-size control, `hinit`), §II.5 (the pair),
//! §II.6 (dense output); J. R. Dormand, P. J. Prince, J. Comput. Appl. Math. 6
//! (1980) 19–26; L. F. Shampine, Math. Comp. 46 (1986) 135–150.
//!
//! # DOP853
//!
//! ## Method
//! The 12-stage explicit Runge–Kutta method of order 8 by Dormand and Prince with Hairer's
//! error estimator built from embedded formulas of orders 5 and 3, FSAL (12 evaluations per
//! step), and a continuous extension of order 7 that costs 3 more evaluations per accepted
//! step (always computed, since [`Solution::eval`] must work everywhere). Coefficients of
//! Hairer's `dop853.f`; `tests/all/tableau.rs` checks all 200 order conditions up to order 8 and
//! both estimators.
//!
//! ## Requirements
//! A non-stiff problem with `f` smooth (C⁸) on each integration interval; pays off for
//! tolerances ≲ 1e-7.
//!
//! ## Reference
//! HNW I, §II.5 ("DOP853") and §II.6 (dense output of order 7); Hairer's `dop853.f`.
//!
//! # Radau5 (stiff problems)
//!
//! ## Method
//! The 3-stage Radau IIA collocation method of order 5 (stage order 3, L-stable, stiffly
//! accurate: `x_{n+1}` is the last stage). The stage increments `Z` solve
//! `Z = h (A⊗I) F(x_n + Z)` by simplified Newton iterations with the matrix
//! `I − h A⊗J`, factored by a small LU of this crate (the full `3n × 3n` system rather than
//! radau5.f's transformed real + complex pair: for n ≲ 10 its cost is a few right-hand sides,
//! and no linear-algebra dependency is needed). `J = ∂f/∂x` comes from
//! [`OdeSystem::jacobian`] / [`NeutralDdeSystem::jacobian`] if the system supplies it, else
//! from forward differences (`dim` evaluations). As in Hairer–Wanner's RADAU5: starting
//! values from the previous step's collocation polynomial; at most 7 iterations, stopped
//! when `θ/(1−θ)·‖ΔZ‖ ≤ κ` (θ the observed contraction); a divergent or too slow iteration
//! rejects the step and retries with a smaller `h` (with a fixed step:
//! [`Error::NewtonFailure`], or [`Error::NonFiniteDerivative`] for an iterate where `f` is
//! not finite); the Jacobian is kept while the iteration contracts fast
//! (θ ≤ 0.001) and the LU while `h` is unchanged (`h_new/h ∈ [1, 1.2]` keeps `h`); the error
//! estimate `((u1/h) I − J)⁻¹ (f(x_n) + Σ d_i z_i / h)` (order 3, filtered for stiff
//! components, refined once after a rejection); Gustafsson's predictive step-size
//! controller with a safety factor reduced by the Newton iterations used.
//! As in radau5.f the tolerances are used as `rtol' = 0.1 rtol^{2/3}`,
//! `atol' = rtol'·atol/rtol`, so the global error is about `rtol'` (2e-6 for rtol 1e-7);
//! [`Options::beta`] is not used. [`Stats`] counts the Jacobians and LU decompositions.
//!
//! **Dense output** is the collocation polynomial (cubic; local error `O(h⁴)`, measured
//! order 4 in `tests/all/stiff.rs`). In delay equations it is also the history, and for a stiff
//! component the embedded estimate does not see its error (the estimate is filtered by
//! `1/(hλ)`), so each accepted step is also checked by the *filtered defect*
//! `((u1/h) I − J)⁻¹ (u′(θ)/h − f(t+θh, u(θ)))` at θ = 0.4, 0.85 (2 evaluations a step): it
//! is `γ₀h` × defect for non-stiff components and the error of `u` itself for stiff ones.
//! (The raw defect used for the explicit pairs would be `|λ|` × the error and bring back
//! the explicit step limit.) In ODE runs the dense output is not controlled: between the
//! step ends of a stiff component expect errors up to ~1e3 × rtol' (bound
//! [`Options::h_max`] if that matters).
//!
//! ## Automatic choice
//! [`Method::Auto`] is Radau5 when the system's [`OdeSystem::stiffness_rate`] (or
//! [`NeutralDdeSystem::stiffness_rate`]) `λ` times the time scale `T` (the delay τ; for ODEs
//! `|t_end − t0|`) is ≥ [`AUTO_STIFF_THRESHOLD`] = 300, else DOP853 ([`Method::resolve`]).
//!
//! ## Requirements
//! `f` smooth (C⁵) on each integration interval; systems small enough for a dense LU.
//! Meant for stiff ODEs and stiff *retarded* delay equations: in a neutral one the
//! `x′(t−τ)` history is the derivative of the cubic (order 3), with no defect control of its
//! own.
//!
//! ## Measured (`tests/all/stiff.rs`, `benches/stiff.rs`)
//! Orders 5 (step ends) and 4 (dense output) on the oscillator, 5 on a retarded DDE;
//! Prothero–Robinson with λ up to 1e6 in under 80 steps; Van der Pol (ε = 1e-6) and
//! Robertson against Hairer's test-set references; on Prothero–Robinson at λ = 1e4 (rtol
//! 1e-6) Radau5 takes 10 steps and 55 evaluations (12.7 µs) where DOP853 takes 15 640 steps
//! (31 ms), and the non-stiff λ = 1 run with DOP853 35 µs; on the stiff retarded DDE
//! 77 µs against 152 ms (DOP853) and 66 µs (DOP853, λ = 1).
//!
//! ## Reference
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer
//! 1996, §IV.5 (Radau IIA), §IV.8 (implementation of implicit RK methods: simplified
//! Newton, error estimate, step control), §IV.10 (test problems); Hairer's `radau5.f`;
//! A. Prothero, A. Robinson, Math. Comp. 28 (1974) 145–162; K. Gustafsson, ACM TOMS 20
//! (1994) 496–517; Bellen–Zennaro (see below) for implicit methods in the method of steps.
//!
//! # Events
//!
//! ## Method
//! After each accepted step every `g(t, x)` is evaluated at the step end; a sign change in
//! the requested [`Direction`] is located on the step's dense output with Brent's method to
//! about 1e-13 in `t`. Events are reported in time order; the first terminal one ends the
//! integration at the event time with the dense-output state there.
//!
//! ## Requirements
//! `g` continuous along the solution. Two roots within one step cancel and are missed;
//! bound [`Options::h_max`] if that matters. A root exactly at `t0` is not reported.
//!
//! ## Reference
//! L. F. Shampine, I. Gladwell, S. Thompson, *Solving ODEs with MATLAB*, CUP 2003
//! (event location on the continuous extension); R. P. Brent, *Algorithms for Minimization
//! without Derivatives*, 1973, ch. 4.
//!
//! # Neutral DDE solver
//!
//! ## Method
//! `x′(t) = f(t, x(t), x(t−τ), x′(t−τ))` for `t ≥ t0`, with `x, x′` given on `[t0−τ, t0]` by
//! a [`History`] and `x(t0) = x0` (which may differ from the history's end value), is solved
//! by the method of steps on DOPRI5, DOP853 or Radau5 (see “Radau5” for its history and
//! defect control):
//!
//! * **Breakpoints.** Steps end exactly on every `t0 + kτ` (they are stops of the step-size
//!   logic, assigned, not accumulated), so **every step satisfies h ≤ τ**: all lagged
//!   arguments lie in already computed steps and no iteration is needed. Longer steps are not
//!   offered. In a neutral equation the jump of `x′` at `t0` propagates to every `t0 + kτ`, so
//!   at each breakpoint `f` is evaluated again for the right limit (the left limit is the FSAL
//!   stage of the step that ends there), and a step in `[t0+kτ, t0+(k+1)τ]` looks up its lags
//!   only among the steps of `[t0+(k−1)τ, t0+kτ]`: no interpolant is ever evaluated across a
//!   breakpoint.
//! * **History.** Every accepted step is stored with `(t, x)` and the coefficients of its
//!   continuous extension `u(θ) = Σ_j p_j θ^j`. Lags in `[t0−τ, t0]` call the user's history.
//! * **Derivative history.** `x′(t−τ)` is `u′(θ) = h⁻¹ Σ_j j p_j θ^{j−1}`, the exact derivative
//!   of the continuous extension. Since `u` is a fixed linear combination of `x_n`, `x_{n+1}`
//!   and the stage derivatives `h k_i`, this is a continuous extension of the derivative
//!   *built from the stored stage derivatives* — no finite differences of `x` are taken — and
//!   it interpolates the stored derivatives `x′(t_n⁺) = k_1` and `x′(t_{n+1}⁻) = f(t_{n+1},
//!   x_{n+1}, …)` exactly. Its local error is `O(h^q)` (q = 7 for DOP853, 4 for DOPRI5), one
//!   power less than `u` itself; a Hermite interpolant of the nodal derivatives alone would be
//!   of order 3 and one of higher order would need extra evaluations per step. Measured
//!   (`tests/all/neutral.rs`, constant steps): DOP853 gives x′ errors of order 7.3–7.5 and x errors
//!   of order 8.2–8.5, DOPRI5 4.2–4.3 and 5.3.
//! * **Defect control.** Because `u′` *is* the stored `x′`, its accuracy matters as much as
//!   that of `x` (the neutral term feeds it back undamped but for the factor ∂f/∂x′_τ), while
//!   the embedded estimate only measures `x`. Each accepted step is therefore also checked by
//!   the scaled defect `|h| · ‖u′(θ) − f(t+θh, u(θ), …)‖` at two θ (0.7, 0.95 for DOP853;
//!   0.15, 0.65 for DOPRI5, where the derivative error of each extension peaks on linear
//!   test problems), and rejected
//!   if it exceeds 1; the controller uses the larger of the two measures. This costs 2
//!   evaluations per step and makes the error tolerance-proportional (without it DOP853 at
//!   rtol 1e-11 missed the test equation's x(20) by 3e-8 relative; with it the relative
//!   error stays below 5·rtol for rtol = 1e-8 … 1e-12, see `tests/all/neutral.rs`).
//! * **Events and errors** work as for ODEs; non-finite history values are
//!   [`Error::NonFiniteHistory`] with the lag time.
//!
//! ## Requirements
//! One constant delay τ > 0 (several: [`solve_multi_delay`], below); a neutral term that is
//! a contraction (`‖∂f/∂x′_τ‖ < 1`, else the
//! problem itself is ill-posed); `t_end > t0`; history values finite on `[t0−τ, t0]`.
//! [`Options::fixed_step`] steps are shortened to hit breakpoints; with `τ/h` an integer the
//! steps align with their lags.
//!
//! ## Several constant delays
//! [`solve_multi_delay`] solves `x′(t) = f(t, x(t), x(t−τ_1), …, x(t−τ_m), x′(t−τ_i)…)` where
//! the system declares which delays carry a neutral term ([`MultiDelaySystem::is_neutral`];
//! the lagged derivatives of the others are NaN, so reading one is an error, not a silent
//! loss of order). The method is the one above, with:
//!
//! * **Breakpoints** ([`multi_delay_breakpoints`]): every `t0 + Σ k_i τ_i` with at most
//!   `p` passes through *retarded* delays (`Σ_{i retarded} k_i ≤ p`, `p` the method's order:
//!   8 for DOP853, 5 for DOPRI5 and Radau5). A jump is smoothed by one order per retarded lag
//!   it passes, so combinations beyond `p` are smooth enough to step over; through a neutral
//!   lag it is not smoothed, so every multiple of a neutral delay is kept (with one neutral
//!   delay: every `t0 + kτ`, as [`solve_neutral`]). Equal delays count once; breakpoints
//!   within [`BREAKPOINT_MERGE_RTOL`]` · max(τ_max, |t0|, |t_end|)` are one (`3·0.1` and `0.3`);
//!   their number is bounded by [`Options::max_steps`].
//! * **Step length.** Every step is at most the smallest delay (and ends on every kept
//!   breakpoint), so every lag lies in already computed steps: no iteration, as with one
//!   delay. Longer steps are not offered.
//! * **Lags.** For each breakpoint interval and delay the solver knows in advance which
//!   breakpoint intervals the lag window `[b_j − τ_i, b_{j+1} − τ_i]` meets and searches only
//!   their steps (one binary search and one side-by-side Horner evaluation of the
//!   [`lag_components`](MultiDelaySystem::lag_components) per delay and stage; no allocation
//!   per step), so no interpolant is evaluated across a kept breakpoint and the right limit
//!   is used at a breakpoint.
//! * **Hale's solution** ([`SolutionConcept::Hale`]): at a breakpoint where some neutral lag
//!   `t − τ_i` is itself a breakpoint (or `t0`), [`MultiDelaySystem::jump`] gets the left
//!   and right limits of every lag and returns `x(t⁺)`.
//! * **One delay.** [`solve_neutral`] is a separate path on the same driver (its breakpoints
//!   `t0 + k·τ` computed on the fly); a [`MultiDelaySystem`] with one delay declared neutral
//!   gives the same numbers bit for bit (`tests/all/multi_delay.rs`).
//! * **Bad input** is [`Error::InvalidOption`] naming `delays` (none, ≤ 0, non-finite,
//!   distinct delays within [`DELAY_SEPARATION_RTOL`], a smallest delay below
//!   `1e-9 · max(τ_max, |t0|, |t_end|)`), `breakpoint_depth`, `solution` or `t_end`.
//!
//! Measured (`tests/all/multi_delay.rs`): against exact piecewise-polynomial solutions of
//! two-delay problems (retarded; neutral at one or both delays, in both concepts),
//! DelayDiffEq.jl's two-delay problem, dde23's `ddex1` and HNW's infection model (delays 1
//! and 10), errors 1e-15…2e-12 at rtol 1e-10. Fixed-step orders on a retarded pair: 7.9
//! (DOP853) and 4.9 (DOPRI5), falling to 2.6 and 3.3 when the sum breakpoints are dropped
//! ([`MultiDelaySystem::breakpoint_depth`] = 1); on a neutral pair with steps not aligned
//! to the lags, 7.2–7.4 and 4.7–4.9 (the order of the derivative history, one less than the
//! method's). `benches/neutral.rs` (DOP853, rtol 1e-9, shared machine under load): the
//! one-delay test equation 4.8 µs per attempted step through [`solve_neutral`], 3.7 µs
//! through this solver (m = 1), and a two-delay variant (neutral at 1, retarded at 0.7)
//! 5.3 µs per step (0.31 µs per evaluation against 0.21–0.28).
//!
//! ## Reference
//! A. Bellen, M. Zennaro, *Numerical Methods for Delay Differential Equations*, OUP 2003
//! (method of steps, propagation of breakpoints, continuous extensions, neutral equations); L. F. Shampine, S. Thompson, *Solving DDEs in MATLAB*, Appl. Numer. Math. 37
//! (2001) 441–458 (dde23: breakpoints, residual control); W. H. Enright, H. Hayashi, *A delay
//! differential equation solver based on a continuous Runge–Kutta method with defect
//! control*, Numer. Algorithms 16 (1997) 349–364; HNW I, §II.17.

#![warn(missing_docs)]

mod dde;
mod error;
mod event;
mod multi;
mod ode;
mod options;
mod radau;
mod rk;
pub mod sde;
mod solution;
mod stepping;
mod tableau;

pub use dde::{solve_neutral, History, NeutralDdeSystem};
pub use error::{Error, RhsError};
pub use event::{brent, Direction, Event};
pub use multi::{
    multi_delay_breakpoints, solve_multi_delay, Lags, MultiDelaySystem, BREAKPOINT_MERGE_RTOL,
    DELAY_SEPARATION_RTOL,
};
pub use ode::{solve_ode, OdeSystem};
pub use options::{Method, Options, Settle, SolutionConcept, Tolerance, AUTO_STIFF_THRESHOLD};
pub use sde::{integrate_sde, Control, Scheme, SdeRun, StochasticSystem};
pub use solution::{EventHit, Jump, Solution, Stats};
pub use stepping::NEGLIGIBLE_BELOW_ATOL;
pub use tableau::Tableau;
