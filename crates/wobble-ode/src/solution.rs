//! The result of an integration: accepted steps, their dense output, events and statistics.

use crate::{Error, Method, SolutionConcept};

/// A jump of the state at a breakpoint (Hale's solution concept, [`SolutionConcept::Hale`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Jump {
    /// The breakpoint t0 + kτ.
    pub t: f64,
    /// The left limit x(t⁻) (the right limit is the stored state there, [`Solution::eval`]).
    pub left: Vec<f64>,
    /// The right limit x(t⁺).
    pub right: Vec<f64>,
}

/// Counters of an integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand side evaluations (including dense-output stages, initial-step selection
    /// and, for [`Method::Radau5`], the finite-difference Jacobians).
    pub rhs_evals: usize,
    /// Jacobians `∂f/∂x` formed (implicit methods; 0 for explicit ones).
    pub jacobians: usize,
    /// LU decompositions of the Newton iteration matrices (implicit methods; 0 otherwise).
    pub lu_decompositions: usize,
}

/// An event that was located during the integration.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// Index of the event in the slice passed to the solver.
    pub index: usize,
    /// Time of the root.
    pub t: f64,
    /// State at the root (from the dense output).
    pub x: Vec<f64>,
    /// Whether the event stopped the integration.
    pub terminal: bool,
}

/// Accepted steps with their continuous extension.
///
/// Step `i` covers `[t[i], t[i+1]]` and stores the coefficients of its dense-output
/// polynomial, so [`eval`](Solution::eval) is of the method's dense order everywhere in range.
/// After a terminal event the last time is the event time.
#[derive(Debug, Clone)]
pub struct Solution {
    method: Method,
    dim: usize,
    ncoef: usize,
    dir: f64,
    t: Vec<f64>,
    x: Vec<f64>,
    seg_h: Vec<f64>,
    coef: Vec<f64>,
    /// For delay equations: index of the first step of each breakpoint interval.
    pub(crate) interval_start: Vec<usize>,
    pub(crate) events: Vec<EventHit>,
    pub(crate) stats: Stats,
    /// When the run stopped early because it settled ([`crate::Settle`]).
    pub(crate) settled_at: Option<f64>,
    /// The solution concept of a delay equation (`None` for an ODE).
    pub(crate) concept: Option<SolutionConcept>,
    pub(crate) jumps: Vec<Jump>,
}

impl Solution {
    pub(crate) fn new(method: Method, dim: usize, dir: f64, t0: f64, x0: &[f64]) -> Self {
        Self {
            method,
            dim,
            ncoef: method.dense_degree() + 1,
            dir,
            t: vec![t0],
            x: x0.to_vec(),
            seg_h: Vec::new(),
            coef: Vec::new(),
            interval_start: vec![0],
            events: Vec::new(),
            stats: Stats::default(),
            settled_at: None,
            concept: None,
            jumps: Vec::new(),
        }
    }

    /// Record a jump at the last stored point: it becomes the right limit.
    pub(crate) fn record_jump(&mut self, t: f64, left: Vec<f64>, right: &[f64]) {
        let n = self.t.len();
        self.x[(n - 1) * self.dim..].copy_from_slice(right);
        self.jumps.push(Jump {
            t,
            left,
            right: right.to_vec(),
        });
    }

    /// The solution concept of a neutral delay equation ([`crate::Options::solution`]);
    /// `None` for an ODE.
    pub fn concept(&self) -> Option<SolutionConcept> {
        self.concept
    }

    /// The jumps of the state at breakpoints, in time order (Hale's concept; empty for the
    /// pointwise one). At a jump [`state`](Solution::state) and [`eval`](Solution::eval) give
    /// the right limit.
    pub fn jumps(&self) -> &[Jump] {
        &self.jumps
    }

    /// Room for `steps` more accepted steps, so that a run of about as many steps does
    /// not copy its growing vectors (a capacity only: nothing of the solution changes).
    pub(crate) fn reserve(&mut self, steps: usize) {
        self.seg_h.reserve(steps);
        self.t.reserve(steps);
        self.x.reserve(steps * self.dim);
        self.coef.reserve(steps * self.dim * self.ncoef);
    }

    pub(crate) fn push_step(&mut self, h: f64, coef: &[f64], t_new: f64, x_new: &[f64]) {
        self.seg_h.push(h);
        self.coef.extend_from_slice(coef);
        self.t.push(t_new);
        self.x.extend_from_slice(x_new);
    }

    /// Replace the last point (used when a terminal event ends the last step early).
    pub(crate) fn truncate_last(&mut self, t: f64, x: &[f64]) {
        let n = self.t.len();
        self.t[n - 1] = t;
        self.x[(n - 1) * self.dim..].copy_from_slice(x);
    }

    /// Number of accepted steps stored.
    pub(crate) fn n_steps(&self) -> usize {
        self.seg_h.len()
    }

    /// The method that produced this solution.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Dimension of the state.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Times of the initial point and of every accepted step (the last may be an event time).
    pub fn t(&self) -> &[f64] {
        &self.t
    }

    /// State at `t()[i]`, or `None` if `i` is out of range.
    pub fn state(&self, i: usize) -> Option<&[f64]> {
        (i < self.t.len()).then(|| &self.x[i * self.dim..(i + 1) * self.dim])
    }

    /// Final time reached.
    pub fn t_final(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Final state.
    pub fn x_final(&self) -> &[f64] {
        &self.x[(self.t.len() - 1) * self.dim..]
    }

    /// Events located, in order of time (non-terminal ones, and the terminal one if any).
    pub fn events(&self) -> &[EventHit] {
        &self.events
    }

    /// The terminal event that stopped the integration, if any.
    pub fn terminal_event(&self) -> Option<&EventHit> {
        self.events.last().filter(|e| e.terminal)
    }

    /// Step and evaluation counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Continue this solution by `next`, a solution of the same method and dimension, in the
    /// same direction, that starts where this one ends (`next.t()[0] == self.t_final()` and
    /// the same state there): the steps, events and counters of `next` are added, so
    /// [`eval`](Solution::eval) covers both ranges. At the joint, `eval_derivative` gives
    /// the right limit (the first step of `next`), as at any breakpoint.
    pub fn append(&mut self, next: &Solution) -> Result<(), Error> {
        if next.method != self.method || next.dim != self.dim {
            return Err(Error::InvalidOption {
                field: "next",
                value: format!("{:?} of dimension {}", next.method, next.dim),
                allowed: "a solution of the same method and dimension",
            });
        }
        if let (Some(a), Some(b)) = (self.concept, next.concept) {
            if a != b {
                return Err(Error::InvalidOption {
                    field: "next",
                    value: format!("a {b} solution"),
                    allowed: "a solution of the same solution concept",
                });
            }
        }
        let (tf, t0) = (self.t_final(), next.t[0]);
        if t0 != tf || (next.dir != self.dir && !next.seg_h.is_empty() && !self.seg_h.is_empty()) {
            return Err(Error::InvalidOption {
                field: "next",
                value: format!("starting at t = {t0:?}"),
                allowed: "a solution that starts at this one's final time, in the same direction",
            });
        }
        if next.x[..self.dim] != *self.x_final() {
            return Err(Error::InvalidOption {
                field: "next",
                value: format!("starting at x = {:?}", &next.x[..self.dim]),
                allowed: "a solution that starts from this one's final state",
            });
        }
        if self.seg_h.is_empty() {
            self.dir = next.dir;
        }
        let offset = self.n_steps();
        self.interval_start
            .extend(next.interval_start.iter().map(|i| i + offset));
        self.interval_start.dedup();
        self.seg_h.extend_from_slice(&next.seg_h);
        self.coef.extend_from_slice(&next.coef);
        self.t.extend_from_slice(&next.t[1..]);
        self.x.extend_from_slice(&next.x[self.dim..]);
        self.events.extend(next.events.iter().cloned());
        self.jumps.extend(next.jumps.iter().cloned());
        if self.concept.is_none() {
            self.concept = next.concept;
        }
        self.settled_at = next.settled_at;
        self.stats.accepted += next.stats.accepted;
        self.stats.rejected += next.stats.rejected;
        self.stats.rhs_evals += next.stats.rhs_evals;
        self.stats.jacobians += next.stats.jacobians;
        self.stats.lu_decompositions += next.stats.lu_decompositions;
        Ok(())
    }

    fn check_range(&self, t: f64, out: &[f64]) -> Result<(), Error> {
        if out.len() != self.dim {
            return Err(Error::InvalidOption {
                field: "out.len()",
                value: format!("{}", out.len()),
                allowed: "must equal the solution dimension",
            });
        }
        let (a, b) = (self.t[0], self.t_final());
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        if !(t >= lo && t <= hi) || self.seg_h.is_empty() {
            return Err(Error::OutOfRange {
                t,
                t_min: lo,
                t_max: hi,
            });
        }
        Ok(())
    }

    /// Index of the step containing `t` among steps `lo..hi` (the one starting at `t` when
    /// `t` is a step boundary, so derivatives are right limits).
    pub(crate) fn locate(&self, t: f64, lo: usize, hi: usize) -> usize {
        let key = t * self.dir;
        // Largest i in [lo, hi) with dir*t[i] <= key.
        let (mut a, mut b) = (lo, hi);
        while b - a > 1 {
            let m = (a + b) / 2;
            if self.t[m] * self.dir <= key {
                a = m;
            } else {
                b = m;
            }
        }
        a
    }

    /// [`locate`](Solution::locate) from a guess: `guess` or the step after it when that
    /// holds `t` (the stages of a step, and the next steps, look up lags close to the last
    /// ones), the binary search otherwise; the same index either way.
    #[inline]
    pub(crate) fn locate_near(&self, t: f64, lo: usize, hi: usize, guess: usize) -> usize {
        let key = t * self.dir;
        let holds = |i: usize| {
            i >= lo
                && i < hi
                && self.t[i] * self.dir <= key
                && (i + 1 == hi || self.t[i + 1] * self.dir > key)
        };
        if holds(guess) {
            guess
        } else if holds(guess + 1) {
            guess + 1
        } else {
            self.locate(t, lo, hi)
        }
    }

    /// Dense output of step `i` at `t` (value and/or derivative).
    #[inline]
    pub(crate) fn eval_step(
        &self,
        i: usize,
        t: f64,
        x: Option<&mut [f64]>,
        dx: Option<&mut [f64]>,
    ) {
        self.eval_step_first(i, t, self.dim, x, dx)
    }

    /// [`eval_step`](Solution::eval_step) of the first `n ≤ dim` components only (`x`, `dx`
    /// of length ≥ `n`; the rest untouched).
    ///
    /// The Horner recurrences of the components are independent: they run side by side,
    /// coefficient by coefficient, for the dense degrees of DOP853 and DOPRI5 (each
    /// component sees exactly the operations of its own recurrence, so the values are the
    /// same as one component after the other, only the latency chains overlap).
    #[inline]
    pub(crate) fn eval_step_first(
        &self,
        i: usize,
        t: f64,
        n: usize,
        x: Option<&mut [f64]>,
        dx: Option<&mut [f64]>,
    ) {
        let (d, m) = (self.dim, self.ncoef);
        let h = self.seg_h[i];
        let th = (t - self.t[i]) / h;
        let c = &self.coef[i * m * d..i * m * d + n * m];
        match m {
            // a delay equation's lag of a few components (the skater's σ, φ)
            8 if n <= 2 => horner_few::<8>(c, th, h, x, dx),
            8 => horner_side_by_side::<8>(c, n, th, h, x, dx),
            5 => horner_side_by_side::<5>(c, n, th, h, x, dx),
            _ => horner_one_by_one(c, m, th, h, x, dx),
        }
    }

    /// Value and derivative of the first `N` components of step `i`'s dense output at `t`,
    /// for DOP853's 8 coefficients (`None` for another method, or `N` > dim): the delay
    /// solver's look-up of the few components a lag reads (the skater's σ, φ), with the
    /// trip counts known at compile time. The same operations as
    /// [`eval_step_first`](Solution::eval_step_first) (its [`horner_few`]), so the same values.
    #[inline]
    #[allow(clippy::needless_range_loop)]
    pub(crate) fn eval_lead<const N: usize>(
        &self,
        i: usize,
        t: f64,
    ) -> Option<([f64; N], [f64; N])> {
        const M: usize = 8;
        if self.ncoef != M || N > self.dim {
            return None;
        }
        let h = self.seg_h[i];
        let th = (t - self.t[i]) / h;
        let inv_h = 1.0 / h;
        let base = i * M * self.dim;
        let c = &self.coef[base..base + N * M];
        let weight: [f64; M] = std::array::from_fn(|j| (j + 1) as f64);
        let (mut x, mut dx) = ([0.0; N], [0.0; N]);
        for k in 0..N {
            let cs = &c[k * M..(k + 1) * M];
            let mut v = 0.0_f64;
            for j in (0..M).rev() {
                v = v * th + cs[j];
            }
            x[k] = v;
            let mut u = 0.0_f64;
            for j in (0..M - 1).rev() {
                u = u * th + weight[j] * cs[j + 1];
            }
            dx[k] = u * inv_h;
        }
        Some((x, dx))
    }

    /// The time the run stopped because it settled ([`crate::Options::settle`]), if it did.
    pub fn settled_at(&self) -> Option<f64> {
        self.settled_at
    }

    /// Evaluate the dense output at `t` into `out` (length `dim`).
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.check_range(t, out)?;
        let i = self.locate(t, 0, self.n_steps());
        self.eval_step(i, t, Some(out), None);
        Ok(())
    }

    /// Evaluate the derivative of the dense output at `t` into `out`. At a step boundary this
    /// is the right limit (for delay equations x′ may jump at breakpoints t0 + kτ), except at
    /// the final time, where it is the left limit.
    pub fn eval_derivative(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.check_range(t, out)?;
        let i = self.locate(t, 0, self.n_steps());
        self.eval_step(i, t, None, Some(out));
        Ok(())
    }

    /// Sample the dense output on `n ≥ 2` uniformly spaced times from the first to the final
    /// time (both included). Returns the times and the states.
    pub fn sample(&self, n: usize) -> Result<(Vec<f64>, Vec<Vec<f64>>), Error> {
        if n < 2 {
            return Err(Error::InvalidOption {
                field: "n",
                value: format!("{n}"),
                allowed: "at least 2 sample points",
            });
        }
        let (a, b) = (self.t[0], self.t_final());
        let mut ts = Vec::with_capacity(n);
        let mut xs = Vec::with_capacity(n);
        for k in 0..n {
            let t = if k == n - 1 {
                b
            } else {
                a + (b - a) * (k as f64 / (n - 1) as f64)
            };
            let mut x = vec![0.0; self.dim];
            self.eval(t, &mut x)?;
            ts.push(t);
            xs.push(x);
        }
        Ok((ts, xs))
    }
}

/// Components that [`horner_side_by_side`] evaluates together.
const LANES: usize = 8;

/// The dense polynomials of `n` components (`M` monomial coefficients each, component by
/// component in `c`) at θ: values into `x`, derivatives (divided by `h`) into `dx`,
/// [`LANES`] components at a time, coefficient by coefficient.
#[inline]
#[allow(clippy::needless_range_loop)]
fn horner_side_by_side<const M: usize>(
    c: &[f64],
    n: usize,
    th: f64,
    h: f64,
    x: Option<&mut [f64]>,
    dx: Option<&mut [f64]>,
) {
    // (j + 1) as f64, exact, out of the recurrences
    let weight: [f64; M] = std::array::from_fn(|j| (j + 1) as f64);
    match (x, dx) {
        (Some(x), Some(dx)) => {
            // both recurrences of each component side by side too
            let inv_h = 1.0 / h;
            for ((xs, ds), cs) in x[..n]
                .chunks_mut(LANES)
                .zip(dx[..n].chunks_mut(LANES))
                .zip(c.chunks(LANES * M))
            {
                let l = xs.len();
                let mut v = [0.0_f64; LANES];
                let mut u = [0.0_f64; LANES];
                for k in 0..l {
                    v[k] = v[k] * th + cs[k * M + M - 1];
                }
                for j in (0..M - 1).rev() {
                    for k in 0..l {
                        v[k] = v[k] * th + cs[k * M + j];
                        u[k] = u[k] * th + weight[j] * cs[k * M + j + 1];
                    }
                }
                xs.copy_from_slice(&v[..l]);
                for (dk, uk) in ds.iter_mut().zip(u) {
                    *dk = uk * inv_h;
                }
            }
        }
        (Some(x), None) => {
            for (xs, cs) in x[..n].chunks_mut(LANES).zip(c.chunks(LANES * M)) {
                let l = xs.len();
                let mut v = [0.0_f64; LANES];
                for j in (0..M).rev() {
                    for k in 0..l {
                        v[k] = v[k] * th + cs[k * M + j];
                    }
                }
                xs.copy_from_slice(&v[..l]);
            }
        }
        (None, Some(dx)) => {
            let inv_h = 1.0 / h;
            for (ds, cs) in dx[..n].chunks_mut(LANES).zip(c.chunks(LANES * M)) {
                let l = ds.len();
                let mut u = [0.0_f64; LANES];
                for j in (0..M - 1).rev() {
                    for k in 0..l {
                        u[k] = u[k] * th + weight[j] * cs[k * M + j + 1];
                    }
                }
                for (dk, uk) in ds.iter_mut().zip(u) {
                    *dk = uk * inv_h;
                }
            }
        }
        (None, None) => {}
    }
}

/// [`horner_side_by_side`] for a few components (`c.len() / M`), one after the other, value
/// and derivative recurrences in registers: the same operations in the same order for each
/// component (v and u start at 0, as there), so the same values.
#[inline]
fn horner_few<const M: usize>(
    c: &[f64],
    th: f64,
    h: f64,
    x: Option<&mut [f64]>,
    dx: Option<&mut [f64]>,
) {
    let weight: [f64; M] = std::array::from_fn(|j| (j + 1) as f64);
    let inv_h = 1.0 / h;
    let (mut x, mut dx) = (x, dx);
    for (k, cs) in c.chunks_exact(M).enumerate() {
        let cs: &[f64; M] = cs.try_into().expect("M coefficients");
        if let Some(x) = x.as_deref_mut() {
            let mut v = 0.0_f64;
            for j in (0..M).rev() {
                v = v * th + cs[j];
            }
            x[k] = v;
        }
        if let Some(dx) = dx.as_deref_mut() {
            let mut u = 0.0_f64;
            for j in (0..M - 1).rev() {
                u = u * th + weight[j] * cs[j + 1];
            }
            dx[k] = u * inv_h;
        }
    }
}

/// [`horner_side_by_side`] for any number `m` of coefficients, one component after the other.
fn horner_one_by_one(
    c: &[f64],
    m: usize,
    th: f64,
    h: f64,
    x: Option<&mut [f64]>,
    dx: Option<&mut [f64]>,
) {
    if let Some(x) = x {
        for (xc, cc) in x.iter_mut().zip(c.chunks_exact(m)) {
            *xc = cc.iter().rev().fold(0.0, |v, &p| v * th + p);
        }
    }
    if let Some(dx) = dx {
        let inv_h = 1.0 / h;
        for (dc, cc) in dx.iter_mut().zip(c.chunks_exact(m)) {
            let v = cc[1..]
                .iter()
                .enumerate()
                .rev()
                .fold(0.0, |v, (j, &p)| v * th + (j + 1) as f64 * p);
            *dc = v * inv_h;
        }
    }
}
