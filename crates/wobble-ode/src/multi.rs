//! Neutral delay differential equations with several constant delays, by the method of steps.
//!
//! The one-delay solver ([`crate::solve_neutral`]) is a separate path on the same driver: its
//! breakpoints are computed as `t0 + k·τ` on the fly, its lags looked up in the previous
//! breakpoint interval. This solver computes the breakpoints of every delay and of their
//! sums once ([`multi_delay_breakpoints`]) and, per breakpoint interval and delay, the range
//! of stored steps its lag can fall into. For one delay declared neutral the two do the same
//! arithmetic (checked bit for bit in `tests/all/multi_delay.rs`).

use crate::rk::{drive, Breaks, StageRhs};
use crate::{Error, Event, History, Method, Options, RhsError, Solution, SolutionConcept};

/// Distinct delays must differ by more than this, relative to the larger one.
///
/// Two delays closer than that would put breakpoints `t0 + τ_1`, `t0 + τ_2` a few
/// rounding errors apart: steps of that size, and lag windows that cannot be told apart.
/// Exactly equal delays are allowed (they share their breakpoints).
pub const DELAY_SEPARATION_RTOL: f64 = 1e-9;

/// Breakpoints closer than `BREAKPOINT_MERGE_RTOL · max(τ_max, |t0|, |t_end|)` are one
/// breakpoint (the first of them is kept). Sums such as `3 · 0.1` and `0.3` are the same
/// point in exact arithmetic but differ in the last bits.
pub const BREAKPOINT_MERGE_RTOL: f64 = 1e-12;

/// The lagged values the right-hand side of a [`MultiDelaySystem`] sees: `x(t − τ_i)` and,
/// for neutral delays, `x′(t − τ_i)`, for each delay `i` in the order of
/// [`MultiDelaySystem::delays`].
#[derive(Debug, Clone, Copy)]
pub struct Lags<'a> {
    dim: usize,
    x: &'a [f64],
    dx: &'a [f64],
}

impl<'a> Lags<'a> {
    /// Lags of `count = x.len() / dim` delays, stored delay after delay (row-major
    /// `count × dim`) in `x` (values) and `dx` (derivatives).
    pub fn new(dim: usize, x: &'a [f64], dx: &'a [f64]) -> Self {
        Self { dim, x, dx }
    }

    /// Number of delays.
    pub fn count(&self) -> usize {
        self.x.len().checked_div(self.dim).unwrap_or(0)
    }

    /// `x(t − τ_i)` (length `dim`; components past
    /// [`lag_components`](MultiDelaySystem::lag_components) are NaN once the lag is past
    /// the initial history).
    #[inline]
    pub fn x(&self, i: usize) -> &'a [f64] {
        &self.x[i * self.dim..(i + 1) * self.dim]
    }

    /// `x′(t − τ_i)`: the one-sided derivative (right limit at a breakpoint) for a neutral
    /// delay ([`is_neutral`](MultiDelaySystem::is_neutral)); NaN for a retarded one.
    #[inline]
    pub fn dx(&self, i: usize) -> &'a [f64] {
        &self.dx[i * self.dim..(i + 1) * self.dim]
    }
}

/// A neutral delay equation with several constant delays,
/// `x′(t) = f(t, x(t), x(t−τ_1), …, x(t−τ_m), x′(t−τ_1), …, x′(t−τ_m))`.
///
/// The system declares which delays carry a derivative (neutral) term
/// ([`is_neutral`](MultiDelaySystem::is_neutral)); the lagged derivatives of the others are
/// NaN, so a right-hand side that reads one anyway fails with
/// [`Error::NonFiniteDerivative`] instead of losing order silently.
pub trait MultiDelaySystem {
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// The delays τ_1 … τ_m (at least one; each > 0 and finite; equal ones allowed, distinct
    /// ones more than [`DELAY_SEPARATION_RTOL`] apart).
    fn delays(&self) -> &[f64];
    /// Whether delay `i` enters through `x′(t − τ_i)` (a neutral term). Its breakpoints then
    /// do not smooth out: every multiple is kept ([`multi_delay_breakpoints`]).
    fn is_neutral(&self, i: usize) -> bool;
    /// How many leading components of each lag the right-hand side reads (at most
    /// [`dim`](MultiDelaySystem::dim), the default). After the initial history only those are
    /// interpolated; the others are NaN.
    fn lag_components(&self) -> usize {
        self.dim()
    }
    /// Write `f(t, x, lags)` into `dxdt`.
    fn rhs(&self, t: f64, x: &[f64], lags: &Lags<'_>, dxdt: &mut [f64]) -> Result<(), RhsError>;

    /// The Jacobian `∂f/∂x` with respect to the current state (row-major `dim × dim`) for
    /// implicit methods: `Ok(true)` after writing it, `Ok(false)` (the default) to have it
    /// approximated by forward differences.
    fn jacobian(
        &self,
        _t: f64,
        _x: &[f64],
        _lags: &Lags<'_>,
        _jac: &mut [f64],
    ) -> Result<bool, RhsError> {
        Ok(false)
    }

    /// Stiffness hint for [`Method::Auto`]: an estimate of the largest decay rate of `∂f/∂x`
    /// (1/time), 0 (the default) for a non-stiff system; the time scale of
    /// [`Method::resolve`] is the smallest delay.
    fn stiffness_rate(&self) -> f64 {
        0.0
    }

    /// Whether the system states Hale's jump map ([`jump`](MultiDelaySystem::jump)), which
    /// [`SolutionConcept::Hale`] needs. Default `false`.
    fn states_jump(&self) -> bool {
        false
    }

    /// Hale's jump map at a breakpoint `t` where at least one neutral lag `t − τ_i` is itself
    /// a breakpoint (or `t0`): given the left limit `x(t⁻)` and both limits of every lag,
    /// `lag_left[i·dim + c] = x_c(t⁻ − τ_i)` and `lag_right[i·dim + c] = x_c(t⁺ − τ_i)` (equal
    /// where the lag does not jump), write `x(t⁺)` into `x_right`. For
    /// `d/dt [x − Σ_i c_i x(t−τ_i)] = g(…)` (neutral delays i) it is
    /// `x(t⁺) = x(t⁻) + Σ_i c_i (lag_right_i − lag_left_i)`. The default keeps `x` continuous.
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

    /// How many passes through a *retarded* delay a kept breakpoint may have
    /// ([`multi_delay_breakpoints`]); `None` (the default) is the method's order, which is
    /// what the order needs. Smaller values are for convergence studies: they drop sum
    /// breakpoints and the observed order falls. Must be ≥ 1.
    fn breakpoint_depth(&self) -> Option<usize> {
        None
    }
}

/// The order of the method the breakpoint rule is made for (`Auto` as DOP853).
fn method_order(method: Method) -> usize {
    match method {
        Method::Dopri5 | Method::Radau5 => 5,
        Method::Dop853 | Method::Auto => 8,
    }
}

fn invalid(field: &'static str, value: String, allowed: &'static str) -> Error {
    Error::InvalidOption {
        field,
        value,
        allowed,
    }
}

/// Check the delays: at least one, each finite and > 0, distinct ones well apart.
fn check_delays(delays: &[f64]) -> Result<(), Error> {
    if delays.is_empty() {
        return Err(invalid(
            "delays",
            "[]".to_string(),
            "at least one delay τ_i > 0",
        ));
    }
    if let Some(&tau) = delays.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
        return Err(invalid(
            "delays",
            format!("{tau:?}"),
            "every delay τ_i must be > 0 and finite",
        ));
    }
    for (i, &a) in delays.iter().enumerate() {
        for &b in &delays[i + 1..] {
            if a != b && (a - b).abs() <= DELAY_SEPARATION_RTOL * a.max(b) {
                return Err(invalid(
                    "delays",
                    format!("{a:?} and {b:?}"),
                    "delays must be equal or differ by more than 1e-9 relative \
                     (closer ones collapse their breakpoints)",
                ));
            }
        }
    }
    Ok(())
}

/// The breakpoints of the sorted, merged set and whether `t_end` is one of them.
struct Schedule {
    /// `t0 < b_1 < … < t_end` (those within the merge tolerance of `t_end` are dropped).
    times: Vec<f64>,
    ends_on_breakpoint: bool,
    /// The merge tolerance (absolute).
    tol: f64,
}

/// Every `t0 + Σ k_i τ_i` in `(t0, t_end]` with at most `depth` passes through retarded
/// delays, sorted and merged; at most `limit` of them.
fn schedule(
    delays: &[f64],
    neutral: &[bool],
    depth: usize,
    t0: f64,
    t_end: f64,
    limit: usize,
) -> Result<Schedule, Error> {
    check_delays(delays)?;
    if depth == 0 {
        return Err(invalid(
            "breakpoint_depth",
            "0".to_string(),
            "at least 1 (the breakpoints t0 + τ_i are always needed)",
        ));
    }
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(invalid(
            "t_end",
            format!("{t_end:?}"),
            "delay equations integrate forward: t_end > t0, both finite",
        ));
    }
    // Equal delays once: neutral if any of them is.
    let mut unique: Vec<(f64, bool)> = Vec::with_capacity(delays.len());
    for (&tau, &n) in delays.iter().zip(neutral) {
        match unique.iter_mut().find(|(u, _)| *u == tau) {
            Some(entry) => entry.1 |= n,
            None => unique.push((tau, n)),
        }
    }
    let tau_max = delays.iter().cloned().fold(0.0, f64::max);
    let tau_min = delays.iter().cloned().fold(f64::INFINITY, f64::min);
    let tol = BREAKPOINT_MERGE_RTOL * tau_max.max(t0.abs()).max(t_end.abs());
    if tau_min <= 1e3 * tol {
        return Err(invalid(
            "delays",
            format!("{tau_min:?}"),
            "the smallest delay must exceed 1e-9 × max(τ_max, |t0|, |t_end|): \
             its breakpoints would collapse within rounding",
        ));
    }
    let span = t_end - t0;
    let mut sums: Vec<f64> = Vec::new();
    // Depth-first over the delays: s = Σ k_i τ_i, summed in delay order.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        unique: &[(f64, bool)],
        i: usize,
        s: f64,
        retarded: usize,
        depth: usize,
        span: f64,
        tol: f64,
        limit: usize,
        out: &mut Vec<f64>,
    ) -> bool {
        if i == unique.len() {
            if s > 0.0 {
                out.push(s);
            }
            return out.len() <= limit;
        }
        let (tau, neutral) = unique[i];
        let mut k = 0usize;
        loop {
            let r = if neutral { retarded } else { retarded + k };
            let sk = s + k as f64 * tau;
            if r > depth || sk > span + tol {
                return true;
            }
            if !walk(unique, i + 1, sk, r, depth, span, tol, limit, out) {
                return false;
            }
            k += 1;
        }
    }
    if !walk(&unique, 0, 0.0, 0, depth, span, tol, limit, &mut sums) {
        return Err(invalid(
            "t_end",
            format!("{t_end:?}"),
            "the breakpoints of the delays up to t_end exceed Options::max_steps \
             (shorten the run, or raise max_steps)",
        ));
    }
    sums.sort_by(f64::total_cmp);
    let mut times: Vec<f64> = Vec::with_capacity(sums.len());
    let mut ends_on_breakpoint = false;
    for s in sums {
        let b = t0 + s;
        if let Some(&last) = times.last() {
            if b - last <= tol {
                continue;
            }
        }
        if (b - t_end).abs() <= tol {
            ends_on_breakpoint = true;
        }
        if b >= t_end - tol {
            break;
        }
        times.push(b);
    }
    Ok(Schedule {
        times,
        ends_on_breakpoint,
        tol,
    })
}

/// The breakpoints a run of the multi-delay solver steps onto, in `(t0, t_end]`.
///
/// **Rule.** The history's discontinuities at `t0` (x′ jumps there, and x too if `x0` is
/// not the history's end value) propagate along the lags to every `t0 + Σ_i k_i τ_i`
/// (`k_i ≥ 0`, not all 0). Through a retarded lag `x(t − τ_i)` a jump is smoothed by one
/// order per pass, so a combination with more than `depth` passes through retarded delays
/// (`Σ_{i retarded} k_i > depth`; `depth` is the method's order by default) is smooth enough
/// for the method and dropped. Through a neutral lag `x′(t − τ_i)` it does not smooth: every
/// multiple of a neutral delay is kept. So the kept set is every combination with
/// `Σ_{i retarded} k_i ≤ depth`. Equal delays count once (neutral if any of them is);
/// breakpoints closer than [`BREAKPOINT_MERGE_RTOL`]` · max(τ_max, |t0|, |t_end|)` are merged
/// (the first is kept; one within that of `t_end` is `t_end`).
///
/// # Errors
/// [`Error::InvalidOption`] for no delays, a delay ≤ 0 or non-finite, distinct delays
/// within [`DELAY_SEPARATION_RTOL`], a smallest delay below `1e-9 · max(τ_max, |t0|, |t_end|)`,
/// `depth = 0`, `t_end ≤ t0`, `neutral.len() != delays.len()`, or more than `limit`
/// breakpoints.
pub fn multi_delay_breakpoints(
    delays: &[f64],
    neutral: &[bool],
    depth: usize,
    t0: f64,
    t_end: f64,
    limit: usize,
) -> Result<Vec<f64>, Error> {
    if neutral.len() != delays.len() {
        return Err(invalid(
            "neutral.len()",
            format!("{}", neutral.len()),
            "one flag per delay",
        ));
    }
    let s = schedule(delays, neutral, depth, t0, t_end, limit)?;
    let mut times = s.times;
    if s.ends_on_breakpoint {
        times.push(t_end);
    }
    Ok(times)
}

/// Marks a lag window that lies in the initial history.
const HISTORY: usize = usize::MAX;

struct MultiRhs<'a, S: ?Sized, H: ?Sized> {
    system: &'a S,
    history: &'a H,
    t0: f64,
    dim: usize,
    delays: Vec<f64>,
    neutral: Vec<bool>,
    /// `t0` and the breakpoints: `starts[j]` starts breakpoint interval `j`.
    starts: Vec<f64>,
    tol: f64,
    /// Per interval `j` and delay `i` (`j·m + i`): the first and last breakpoint interval the
    /// lag window `[b_j − τ_i, b_{j+1} − τ_i]` meets ([`HISTORY`] for the initial history).
    windows: Vec<[usize; 2]>,
    x_lag: Vec<f64>,
    dx_lag: Vec<f64>,
    lag_left: Vec<f64>,
    scratch: Vec<f64>,
    /// Per delay, the step its lag was last found in: the stages of a step, and the next
    /// steps, look up lags close to the previous ones.
    hint: Vec<usize>,
    concept: SolutionConcept,
    lag_n: usize,
}

/// Largest `l` with `starts[l] ≤ v` (0 if none).
fn last_at_or_below(starts: &[f64], v: f64) -> usize {
    starts.partition_point(|&b| b <= v).saturating_sub(1)
}

impl<S: MultiDelaySystem + ?Sized, H: History + ?Sized> MultiRhs<'_, S, H> {
    fn build_windows(&mut self, t_end: f64) {
        let m = self.delays.len();
        let n = self.starts.len();
        let tol = self.tol;
        self.windows = Vec::with_capacity(n * m);
        for j in 0..n {
            let b = self.starts[j];
            let e = if j + 1 < n { self.starts[j + 1] } else { t_end };
            for &tau in &self.delays {
                let (a, z) = (b - tau, e - tau);
                if z <= self.t0 + tol {
                    self.windows.push([HISTORY, HISTORY]);
                } else {
                    let l = last_at_or_below(&self.starts, a + tol);
                    let l2 = self
                        .starts
                        .partition_point(|&s| s < z - tol)
                        .saturating_sub(1)
                        .max(l);
                    self.windows.push([l, l2]);
                }
            }
        }
    }

    fn history_at(&mut self, i: usize, tl: f64) -> Result<(), Error> {
        let d = self.dim;
        let (x, dx) = (
            &mut self.x_lag[i * d..(i + 1) * d],
            &mut self.dx_lag[i * d..(i + 1) * d],
        );
        self.history.history(tl, x, dx);
        if let Some(p) = x.iter().chain(dx.iter()).position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteHistory {
                t: tl,
                component: p % d,
            });
        }
        if !self.neutral[i] {
            dx.fill(f64::NAN);
        }
        Ok(())
    }

    /// Every `x(t − τ_i)` (and `x′(t − τ_i)` of the neutral delays) into `x_lag`, `dx_lag`.
    #[inline]
    fn lags(&mut self, hist: &Solution, interval: usize, t: f64) -> Result<(), Error> {
        let (d, m, n) = (self.dim, self.delays.len(), self.lag_n);
        for i in 0..m {
            let tl = t - self.delays[i];
            let [l, l2] = self.windows[interval * m + i];
            if l == HISTORY {
                self.history_at(i, tl.min(self.t0))?;
                continue;
            }
            // Only the steps of the breakpoint intervals the window meets are searched, so
            // no interpolant is used across a breakpoint that is kept.
            let lo = hist.interval_start[l];
            let hi = match hist.interval_start.get(l2 + 1) {
                Some(&h) => h,
                None => hist.n_steps(),
            };
            // The step `locate` would find (the last in lo..hi starting at or before tl):
            // the hint's or its successor's if either is it, else by bisection.
            let ts = hist.t();
            // (The run is forward, t_end > t0: `locate`'s t·dir is t.)
            let is_it =
                |k: usize| k >= lo && k < hi && ts[k] <= tl && (k + 1 == hi || ts[k + 1] > tl);
            let h = self.hint[i];
            let step = if is_it(h) {
                h
            } else if is_it(h + 1) {
                h + 1
            } else {
                hist.locate(tl, lo, hi)
            };
            self.hint[i] = step;
            let x = &mut self.x_lag[i * d..(i + 1) * d];
            if self.neutral[i] {
                let dx = &mut self.dx_lag[i * d..(i + 1) * d];
                hist.eval_step_first(step, tl, n, Some(x), Some(dx));
                if n < d {
                    dx[n..].fill(f64::NAN);
                }
            } else {
                hist.eval_step_first(step, tl, n, Some(x), None);
            }
            if n < d {
                x[n..].fill(f64::NAN);
            }
        }
        Ok(())
    }

    fn rhs_error(t: f64, e: RhsError) -> Error {
        Error::Rhs {
            t,
            message: e.message,
        }
    }
}

impl<S: MultiDelaySystem + ?Sized, H: History + ?Sized> StageRhs for MultiRhs<'_, S, H> {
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
        let lags = Lags::new(self.dim, &self.x_lag, &self.dx_lag);
        self.system
            .rhs(t, x, &lags, dx)
            .map_err(|e| Self::rhs_error(t, e))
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
        let lags = Lags::new(self.dim, &self.x_lag, &self.dx_lag);
        self.system
            .jacobian(t, x, &lags, jac)
            .map_err(|e| Self::rhs_error(t, e))
    }

    /// Hale's jump at the breakpoint `t`: both limits of every lag; the map is applied only
    /// where a neutral lag sits on a breakpoint (or on `t0`).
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
        let d = self.dim;
        let mut any = false;
        for i in 0..self.delays.len() {
            let tl = t - self.delays[i];
            let (left, right) = (
                &mut self.lag_left[i * d..(i + 1) * d],
                &mut self.x_lag[i * d..(i + 1) * d],
            );
            if tl < self.t0 - self.tol {
                self.history.history(tl, left, &mut self.scratch);
                right.copy_from_slice(left);
            } else {
                let l = last_at_or_below(&self.starts, tl + self.tol);
                if (self.starts[l] - tl).abs() <= self.tol {
                    // The lag is the breakpoint b_l: left limit from the end of interval
                    // l − 1 (the history's end value for l = 0), right from the start of l.
                    let first = hist.interval_start[l];
                    if l == 0 {
                        self.history.history(self.t0, left, &mut self.scratch);
                    } else {
                        hist.eval_step(first - 1, tl, Some(left), None);
                    }
                    hist.eval_step(first, tl, Some(right), None);
                    any |= self.neutral[i];
                } else {
                    let step = hist.locate(tl, 0, hist.n_steps());
                    hist.eval_step(step, tl, Some(left), None);
                    right.copy_from_slice(left);
                }
            }
            if let Some(p) = left.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFiniteHistory {
                    t: tl,
                    component: p,
                });
            }
        }
        if !any {
            return Ok(false);
        }
        let left = x.to_vec();
        self.system
            .jump(t, &left, &self.lag_left, &self.x_lag, x)
            .map_err(|e| Self::rhs_error(t, e))?;
        Ok(true)
    }
}

/// Integrate the neutral equation with several constant delays from `t0` to `t_end > t0`
/// with `x(t0) = x0` and initial history `history` on `[t0 − τ_max, t0]`.
///
/// Steps end on every breakpoint of [`multi_delay_breakpoints`] (depth: the method's order,
/// or [`MultiDelaySystem::breakpoint_depth`]) and never exceed the smallest delay, so every
/// lag lies in already computed steps (method of steps, no iteration). At each breakpoint `f`
/// is evaluated again with right limits; a lag is looked up only among the steps of the
/// breakpoint intervals its window meets, so no interpolant is evaluated across a kept
/// breakpoint. [`Options::solution`] selects the solution concept; for Hale's, the jump map
/// ([`MultiDelaySystem::jump`]) is applied at every breakpoint where a neutral lag is itself
/// a breakpoint. With one delay declared neutral the result is bit for bit that of
/// [`crate::solve_neutral`].
///
/// # Errors
/// Those of [`multi_delay_breakpoints`] (with `limit` = [`Options::max_steps`]), Hale's
/// concept without a jump map, and every error of the driver (as [`crate::solve_neutral`]).
pub fn solve_multi_delay<S: MultiDelaySystem + ?Sized, H: History + ?Sized>(
    system: &S,
    history: &H,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &Options,
    events: &[Event<'_>],
) -> Result<Solution, Error> {
    let delays = system.delays().to_vec();
    check_delays(&delays)?;
    let neutral: Vec<bool> = (0..delays.len()).map(|i| system.is_neutral(i)).collect();
    let tau_min = delays.iter().cloned().fold(f64::INFINITY, f64::min);
    let rate = system.stiffness_rate();
    let method = opts.method.resolve(rate, tau_min);
    let depth = system
        .breakpoint_depth()
        .unwrap_or_else(|| method_order(method));
    if opts.solution == SolutionConcept::Hale && !system.states_jump() {
        return Err(invalid(
            "solution",
            "hale".to_string(),
            "Hale's solution needs a system that states its jump map \
             (MultiDelaySystem::states_jump); use the pointwise concept",
        ));
    }
    let sched = schedule(&delays, &neutral, depth, t0, t_end, opts.max_steps)?;
    let dim = system.dim();
    let m = delays.len();
    let mut starts = Vec::with_capacity(sched.times.len() + 1);
    starts.push(t0);
    starts.extend_from_slice(&sched.times);
    let mut rhs = MultiRhs {
        system,
        history,
        t0,
        dim,
        delays,
        neutral,
        starts,
        tol: sched.tol,
        windows: Vec::new(),
        x_lag: vec![0.0; m * dim],
        dx_lag: vec![0.0; m * dim],
        lag_left: vec![0.0; m * dim],
        scratch: vec![0.0; dim],
        hint: vec![0; m],
        concept: opts.solution,
        lag_n: system.lag_components().min(dim),
    };
    rhs.build_windows(t_end);
    for i in 0..m {
        if !rhs.neutral[i] {
            rhs.dx_lag[i * dim..(i + 1) * dim].fill(f64::NAN);
        }
    }
    let breaks = Breaks::List {
        times: &sched.times,
        h_cap: tau_min,
        ends_on_breakpoint: sched.ends_on_breakpoint,
    };
    drive(&mut rhs, dim, t0, x0, t_end, opts, events, breaks, rate)
}
