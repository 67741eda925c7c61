//! The explicit Runge–Kutta stepper (one step with error estimate, FSAL, dense coefficients)
//! and the adaptive driver shared by the ODE and the delay solvers.

// Component loops index several parallel arrays; iterators would hide the formulas.
#![allow(clippy::needless_range_loop)]

use crate::event::{locate_root, Direction, Event};
use crate::options::{validate, Options};
use crate::radau::Radau;
use crate::solution::{EventHit, Solution, Stats};
pub(crate) use crate::stepping::{
    check_finite_dx, flush, flush_each, hinit, negligible, Dim, Dyn, Fixed, StageRhs, Stepping,
};
use crate::tableau::{Tableau, DP5_D, DP8_D};
use crate::{Error, Method};

/// Preallocated workspace of one method for one dimension, the dimension `D` known at
/// compile time or at run time ([`Dim`]).
pub(crate) struct Stepper<D: Dim> {
    method: Method,
    tab: &'static Tableau,
    dim: D,
    /// The row stride of `k`: `dim` rounded up to a multiple of [`LANES`] (the padding
    /// stays 0), so that [`combine`] reads whole blocks of components.
    ks: usize,
    n_method: usize,
    fsal: usize,
    fsal_in_error: bool,
    /// Stage derivatives, `c.len()` rows of `dim` (stride `ks`), plus one scratch row.
    k: Vec<f64>,
    /// The error estimators' sums Σ_j e_j k_j, one row of `dim` per estimator.
    err_sums: Vec<f64>,
    /// DOP853's dense-output sums Σ_j d_ij k_j, one row of `dim` per row of [`DP8_D`].
    dense_sums: Vec<f64>,
    /// The nonzero coefficients of each row of the tableau's `a` (`None`: a row longer
    /// than [`MAX_STAGES`]), of each error estimator and of each row of [`DP8_D`], found
    /// once.
    a_terms: Vec<Option<Terms>>,
    err_terms: Vec<Terms>,
    dense_terms: Vec<Terms>,
    ytmp: Vec<f64>,
    ynew: Vec<f64>,
    /// Dense coefficients of the last accepted step, `dim × (dense_order+1)` (monomials in θ).
    dense: Vec<f64>,
    rtol: Vec<f64>,
    atol: Vec<f64>,
    /// Per component, the magnitude below which a state value or dense coefficient is
    /// stored as exactly 0 ([`negligible`]).
    negligible: Vec<f64>,
    nfev: usize,
    ctl: Control,
    facold: f64,
    last_rejected: bool,
}

impl<D: Dim> Stepper<D> {
    fn new(
        method: Method,
        tab: &'static Tableau,
        dim_of: D,
        rtol: Vec<f64>,
        atol: Vec<f64>,
        beta: f64,
    ) -> Self {
        let dim = dim_of.get();
        let n_method = tab.b.len();
        let fsal = n_method;
        let fsal_in_error = tab.errors.iter().any(|(_, e)| e[fsal] != 0.0);
        let ks = dim.div_ceil(LANES) * LANES;
        Self {
            method,
            tab,
            dim: dim_of,
            ks,
            n_method,
            fsal,
            fsal_in_error,
            k: vec![0.0; (tab.c.len() + 1) * ks],
            err_sums: vec![0.0; tab.errors.len() * dim],
            dense_sums: vec![0.0; DP8_D.len() * dim],
            a_terms: tab.a.iter().map(|row| Terms::of(row)).collect(),
            err_terms: tab
                .errors
                .iter()
                .map(|(_, e)| Terms::of(e).expect("an error estimator of at most MAX_STAGES"))
                .collect(),
            dense_terms: DP8_D
                .iter()
                .map(|row| Terms::of(row).expect("16 dense coefficients"))
                .collect(),
            ytmp: vec![0.0; dim],
            ynew: vec![0.0; dim],
            dense: vec![0.0; (tab.dense_order + 1) * dim],
            negligible: atol.iter().map(|&a| negligible(a)).collect(),
            rtol,
            atol,
            nfev: 0,
            ctl: control(method, beta),
            facold: 1e-4,
            last_rejected: false,
        }
    }

    /// Evaluate `f(t, x)` into stage row `row`.
    fn eval_row(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        row: usize,
        t: f64,
        use_ynew: bool,
    ) -> Result<(), Error> {
        let (d, ks) = (self.dim.get(), self.ks);
        let y = if use_ynew {
            &self.ynew[..d]
        } else {
            &self.ytmp[..d]
        };
        let out = &mut self.k[row * ks..row * ks + d];
        self.nfev += 1;
        rhs.eval(hist, interval, t, y, out)?;
        check_finite_dx(t, out)
    }

    /// `ytmp = x + h Σ_j a_ij k_j`.
    ///
    /// Each component sums in a register, the terms in the order of j (the same rounding
    /// as adding stage after stage into `ytmp`, without its store and reload per term),
    /// [`LANES`] components side by side ([`combine`]).
    fn stage_state(&mut self, x: &[f64], h: f64, i: usize) {
        match &self.a_terms[i] {
            // h·a_ij, the nonzero ones, as before
            Some(t) => {
                let d = self.dim.get();
                combine(&self.k, self.ks, Some(&x[..d]), h, t, &mut self.ytmp[..d])
            }
            None => self.stage_state_by_stage(x, h, i),
        }
    }

    /// [`Stepper::stage_state`] stage after stage (any number of stages).
    fn stage_state_by_stage(&mut self, x: &[f64], h: f64, i: usize) {
        let (d, ks) = (self.dim.get(), self.ks);
        self.ytmp[..d].copy_from_slice(&x[..d]);
        for (j, &a) in self.tab.a[i].iter().enumerate() {
            if a != 0.0 {
                let ha = h * a;
                let kj = &self.k[j * ks..j * ks + d];
                for (y, k) in self.ytmp[..d].iter_mut().zip(kj) {
                    *y += ha * k;
                }
            }
        }
    }
}

impl<D: Dim> Stepper<D> {
    /// [`Stepping::defect`] with `m` dense coefficients per component (inlined with `m`
    /// a constant: the Horner loops unrolled).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn defect_of(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
        m: usize,
    ) -> Result<Option<f64>, Error> {
        let d = self.dim.get();
        let x = &x[..d];
        let thetas: &[f64] = match self.method {
            Method::Dopri5 => &[0.15, 0.65],
            _ => &[0.7, 0.95],
        };
        let scratch = self.tab.c.len();
        let mut worst: f64 = 0.0;
        for &th in thetas {
            {
                let dense = &self.dense[..m * d];
                let ytmp = &mut self.ytmp[..d];
                for comp in 0..d {
                    let c = &dense[comp * m..(comp + 1) * m];
                    let mut v = c[m - 1];
                    for j in (0..m - 1).rev() {
                        v = v * th + c[j];
                    }
                    ytmp[comp] = v;
                }
            }
            self.eval_row(rhs, hist, interval, scratch, t + th * h, false)?;
            let dense = &self.dense[..m * d];
            let f = &self.k[scratch * self.ks..scratch * self.ks + d];
            let (atol, rtol, ynew) = (&self.atol[..d], &self.rtol[..d], &self.ynew[..d]);
            let mut sum = 0.0;
            for comp in 0..d {
                let c = &dense[comp * m..(comp + 1) * m];
                let mut du = SMALL_INTS[m - 1] * c[m - 1];
                for j in (1..m - 1).rev() {
                    du = du * th + SMALL_INTS[j] * c[j];
                }
                let defect = du / h - f[comp];
                let sc = atol[comp] + rtol[comp] * x[comp].abs().max(ynew[comp].abs());
                if sc > 0.0 {
                    sum += (defect / sc).powi(2);
                } else if defect != 0.0 {
                    sum = f64::INFINITY;
                }
            }
            worst = worst.max(h.abs() * (sum / d as f64).sqrt());
        }
        Ok(Some(if worst.is_nan() { f64::INFINITY } else { worst }))
    }
}

impl<D: Dim> Stepping for Stepper<D> {
    /// `f(t, x)` into the first stage (start of a step, or after a breakpoint).
    fn eval_k0(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
    ) -> Result<(), Error> {
        let d = self.dim.get();
        self.ytmp[..d].copy_from_slice(&x[..d]);
        self.eval_row(rhs, hist, interval, 0, t, false)
    }

    fn initial_step(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        t: f64,
        x: &[f64],
        dir: f64,
        h_cap: f64,
    ) -> Result<f64, Error> {
        let (d, ks) = (self.dim.get(), self.ks);
        let last = self.tab.c.len();
        let (k0, rest) = self.k.split_at_mut(ks);
        let k0 = &mut k0[..d];
        let f1 = &mut rest[(last - 1) * ks..(last - 1) * ks + d];
        hinit(
            rhs,
            hist,
            t,
            x,
            k0,
            dir,
            h_cap,
            self.ctl.iord,
            &self.rtol,
            &self.atol,
            &mut self.ytmp,
            f1,
            &mut self.nfev,
        )
    }

    /// Attempt one step of size `h` (signed) from `(t, x)` with `k0 = f(t, x)` already in
    /// place. Leaves the new state in `ynew` and returns the scaled error norm.
    fn step(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<f64, Error> {
        let d = self.dim.get();
        let x = &x[..d];
        for i in 1..self.n_method {
            self.stage_state(x, h, i);
            self.eval_row(rhs, hist, interval, i, t + self.tab.c[i] * h, false)?;
        }
        self.stage_state(x, h, self.fsal);
        let ynew = &mut self.ynew[..d];
        ynew.copy_from_slice(&self.ytmp[..d]);
        if let Some(component) = ynew.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteState {
                t: t + h,
                component,
            });
        }
        flush_each(ynew, &self.negligible[..d]);
        if self.fsal_in_error {
            self.eval_row(rhs, hist, interval, self.fsal, t + h, true)?;
        }
        // Error norm (Hairer's dopri5 / dop853 formulas). Each estimator's Σ_j e_j k_j of
        // every component first (the nonzero e_j in the order of j, as before), then the
        // norm component by component.
        let errs = self.tab.errors;
        for (slot, t) in self.err_terms.iter().enumerate() {
            let out = &mut self.err_sums[slot * d..(slot + 1) * d];
            combine(&self.k, self.ks, None, 1.0, t, out);
        }
        let (atol, rtol, ynew) = (&self.atol[..d], &self.rtol[..d], &self.ynew[..d]);
        let mut sums = [0.0_f64; 2];
        for (slot, sum) in sums.iter_mut().enumerate().take(errs.len()) {
            let e = &self.err_sums[slot * d..(slot + 1) * d];
            for comp in 0..d {
                let sc = atol[comp] + rtol[comp] * x[comp].abs().max(ynew[comp].abs());
                let s = e[comp];
                if sc > 0.0 {
                    *sum += (s / sc) * (s / sc);
                } else if s != 0.0 {
                    *sum = f64::INFINITY;
                }
            }
        }
        let n = d as f64;
        let err = if errs.len() == 1 {
            h.abs() * (sums[0] / n).sqrt()
        } else {
            let mut deno = sums[0] + 0.01 * sums[1];
            if deno <= 0.0 {
                deno = 1.0;
            }
            h.abs() * sums[0] * (1.0 / (n * deno)).sqrt()
        };
        Ok(if err.is_nan() { f64::INFINITY } else { err })
    }

    /// After acceptance: FSAL stage (if not yet done), dense-output stages and the
    /// polynomial coefficients of the continuous extension in `dense`.
    fn finish(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Error> {
        let d = self.dim.get();
        let x = &x[..d];
        if !self.fsal_in_error {
            self.eval_row(rhs, hist, interval, self.fsal, t + h, true)?;
        }
        for i in self.fsal + 1..self.tab.c.len() {
            self.stage_state(x, h, i);
            self.eval_row(rhs, hist, interval, i, t + self.tab.c[i] * h, false)?;
        }
        let m = self.tab.dense_order + 1;
        let ks = self.ks;
        if self.method != Method::Dopri5 {
            // Σ_j d_ij k_j of every component, row by row (the nonzero d_ij in the order of
            // j, as one component after the other did)
            for (row, t) in self.dense_terms.iter().enumerate() {
                let out = &mut self.dense_sums[row * d..(row + 1) * d];
                combine(&self.k, ks, None, 1.0, t, out);
            }
        }
        let k = &self.k;
        let kf = self.fsal * ks;
        let ynew = &self.ynew[..d];
        let dense = &mut self.dense[..m * d];
        // Component by component, in registers: Hairer's nested form
        // x(θ) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ)(r5 + …)))) expanded into monomials
        // p_0 + p_1 θ + … (θ ∈ [0, 1]) by [`monomials`], the dense degree a constant.
        for comp in 0..d {
            let mut r = [0.0_f64; 8];
            r[0] = x[comp];
            r[1] = ynew[comp] - x[comp];
            r[2] = h * k[comp] - r[1];
            r[3] = r[1] - h * k[kf + comp] - r[2];
            match self.method {
                Method::Dopri5 => {
                    let mut s = 0.0;
                    for (j, &dj) in DP5_D.iter().enumerate() {
                        s += dj * k[j * ks + comp];
                    }
                    r[4] = h * s;
                }
                _ => {
                    for row in 0..DP8_D.len() {
                        r[4 + row] = h * self.dense_sums[row * d + comp];
                    }
                }
            }
            let p = match m {
                8 => monomials::<8>(&r),
                5 => monomials::<5>(&r),
                _ => monomials_of(&r, m),
            };
            let out = &mut dense[comp * m..(comp + 1) * m];
            out.copy_from_slice(&p[..m]);
            flush(out, self.negligible[comp]);
        }
        Ok(())
    }

    /// Scaled defect `|h| · ‖u′(θ) − f(t + θh, u(θ))‖` of the continuous extension `u` of the
    /// last accepted step, maximised over the method's sample points θ. Used by the delay
    /// solver, where `u′` is the stored derivative history.
    fn defect(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Option<f64>, Error> {
        // the dense degree known at compile time for DOP853 and DOPRI5 (the same operations)
        match self.tab.dense_order + 1 {
            8 => self.defect_of(rhs, hist, interval, t, x, h, 8),
            5 => self.defect_of(rhs, hist, interval, t, x, h, 5),
            m => self.defect_of(rhs, hist, interval, t, x, h, m),
        }
    }

    /// Make the FSAL stage of the accepted step the first stage of the next one.
    fn advance(&mut self, _h: f64) {
        let d = self.dim.get();
        let (head, tail) = self.k.split_at_mut(self.fsal * self.ks);
        head[..d].copy_from_slice(&tail[..d]);
    }

    fn ynew(&self) -> &[f64] {
        &self.ynew[..self.dim.get()]
    }

    fn dense(&self) -> &[f64] {
        &self.dense[..(self.tab.dense_order + 1) * self.dim.get()]
    }

    fn h_after_accept(&mut self, h: f64, err: f64, opts: &Options) -> f64 {
        let ctl = &self.ctl;
        let fac11 = err.powf(ctl.expo1);
        let fac = fac11 / self.facold.powf(opts.beta);
        let fac = ctl.facc2.max(ctl.facc1.min(fac / opts.safety));
        let mut h_new = h / fac;
        self.facold = err.max(1e-4);
        if self.last_rejected {
            h_new = h_new.min(h);
        }
        self.last_rejected = false;
        h_new
    }

    fn h_after_reject(&mut self, h: f64, err: f64, opts: &Options) -> f64 {
        let fac11 = err.powf(self.ctl.expo1);
        self.last_rejected = true;
        h / self.ctl.facc1.min(fac11 / opts.safety)
    }

    fn record(&self, stats: &mut Stats) {
        stats.rhs_evals = self.nfev;
    }
}

/// The monomial coefficients p_0 + p_1 θ + … of Hairer's nested form
/// r1 + θ(r2 + (1−θ)(r3 + θ(r4 + …))) with `M` terms (`r[i]`: term i);
/// [`monomials_of`] with `m` known at compile time (the same operations, unrolled, the
/// coefficients in registers).
#[inline]
fn monomials<const M: usize>(r: &[f64; 8]) -> [f64; 8] {
    monomials_of(r, M)
}

/// See [`monomials`]: from the innermost term out, p is multiplied by θ (a shift) or by
/// 1 − θ (p_e − p_{e−1}) and the next term added to p_0, in place from the highest
/// coefficient down. Each coefficient sees the operations of the expansion into a zeroed
/// array as before — `0 + p`, `(0 − p_{e−1}) + p_e`, `0 − p` — so the values are the same
/// bit for bit, zeros' signs included.
// `p_e = (0 − p_{e−1}) + p_e` is written in the former expansion's order on purpose
#[allow(clippy::assign_op_pattern)]
#[inline(always)]
fn monomials_of(r: &[f64; 8], m: usize) -> [f64; 8] {
    let mut p = [0.0_f64; 8];
    p[0] = r[m - 1];
    for (deg, j) in (0..m - 1).rev().enumerate() {
        if j % 2 == 1 {
            // × (1 − θ)
            p[deg + 1] = 0.0 - p[deg];
            for e in (1..=deg).rev() {
                p[e] = (0.0 - p[e - 1]) + p[e];
            }
            p[0] = (0.0 + p[0]) + r[j];
        } else {
            // × θ
            for e in (0..=deg).rev() {
                p[e + 1] = 0.0 + p[e];
            }
            p[0] = 0.0 + r[j];
        }
    }
    p
}

/// The most stages a tableau row of [`Stepper::stage_state`] sums in registers (DOP853
/// with its dense-output stages has 16).
const MAX_STAGES: usize = 16;

/// How many components [`combine`] sums side by side.
const LANES: usize = 4;

/// The nonzero coefficients c_j of a tableau row and their `j`, in the order of j.
#[derive(Clone, Copy)]
struct Terms {
    c: [f64; MAX_STAGES],
    j: [usize; MAX_STAGES],
    n: usize,
}

impl Terms {
    /// `None` for a row of more than [`MAX_STAGES`] coefficients.
    fn of(coefs: &[f64]) -> Option<Terms> {
        if coefs.len() > MAX_STAGES {
            return None;
        }
        let mut t = Terms {
            c: [0.0; MAX_STAGES],
            j: [0; MAX_STAGES],
            n: 0,
        };
        for (j, &c) in coefs.iter().enumerate() {
            if c != 0.0 {
                t.c[t.n] = c;
                t.j[t.n] = j;
                t.n += 1;
            }
        }
        Some(t)
    }
}

/// `out[i] = x0[i] + Σ_t (scale · c_t) · k[j_t·ks + i]` for every component `i <
/// out.len()` (`x0` absent: 0), each component's terms added in the order of `t` as
/// `v += (scale · c_t) · k[…]`, so each value is rounded exactly as one component after
/// the other (h · a_ij once per term, as before; 1 · c = c exactly); the components run
/// side by side (independent chains the processor overlaps, and SIMD): up to 2·[`LANES`]
/// of them all in one pass over the terms (one row of k read per term), more [`LANES`]
/// at a time. `k`'s rows are `ks` long, `ks` a multiple of [`LANES`].
#[inline(always)]
fn combine(k: &[f64], ks: usize, x0: Option<&[f64]>, scale: f64, t: &Terms, out: &mut [f64]) {
    let d = out.len();
    debug_assert!(ks.is_multiple_of(LANES) && d <= ks);
    let (c, js) = (&t.c[..t.n], &t.j[..t.n]);
    if d <= 2 * LANES {
        // a short state (the skater's 5 or 6 components): every component in one pass
        // over the terms, one row of k a term
        let mut acc = [0.0_f64; 2 * LANES];
        if let Some(x0) = x0 {
            acc[..d].copy_from_slice(&x0[..d]);
        }
        for (&ct, &j) in c.iter().zip(js) {
            let ct = scale * ct;
            let kr = &k[j * ks..j * ks + d];
            for l in 0..d {
                acc[l] += ct * kr[l];
            }
        }
        out.copy_from_slice(&acc[..d]);
        return;
    }
    for c0 in (0..d).step_by(LANES) {
        let mut acc = [0.0_f64; LANES];
        if let Some(x0) = x0 {
            for (l, a) in acc.iter_mut().enumerate() {
                if c0 + l < d {
                    *a = x0[c0 + l];
                }
            }
        }
        for (&ct, &j) in c.iter().zip(js) {
            let ct = scale * ct;
            let kr: &[f64; LANES] = k[j * ks + c0..j * ks + c0 + LANES]
                .try_into()
                .expect("a block of LANES components");
            for l in 0..LANES {
                acc[l] += ct * kr[l];
            }
        }
        for (l, a) in acc.iter().enumerate() {
            if c0 + l < d {
                out[c0 + l] = *a;
            }
        }
    }
}

/// `j as f64` for the dense degrees (exact), looked up rather than converted inside the
/// derivative's Horner recurrence.
const SMALL_INTS: [f64; 9] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];

/// Controller constants of Hairer's codes.
struct Control {
    expo1: f64,
    facc1: f64,
    facc2: f64,
    iord: i32,
}

fn control(method: Method, beta: f64) -> Control {
    match method {
        // dopri5.f: fac1 = 0.2, fac2 = 10, expo1 = 0.2 − 0.75 β.
        Method::Dopri5 => Control {
            expo1: 0.2 - 0.75 * beta,
            facc1: 5.0,
            facc2: 0.1,
            iord: 5,
        },
        // dop853.f: fac1 = 0.333, fac2 = 6, expo1 = 1/8 − 0.2 β.
        _ => Control {
            expo1: 0.125 - 0.2 * beta,
            facc1: 1.0 / 0.333,
            facc2: 1.0 / 6.0,
            iord: 8,
        },
    }
}

/// Where the steps of a delay equation must end (its breakpoints), as the driver sees them.
#[derive(Clone, Copy)]
pub(crate) enum Breaks<'a> {
    /// An ODE: no breakpoints.
    None,
    /// One delay τ: every `t0 + kτ`, computed as `t0 + k·τ` (the one-delay solver).
    Uniform(f64),
    /// Several delays: the breakpoints after `t0` and before `t_end`, increasing (the
    /// multi-delay solver, [`crate::multi`]).
    List {
        /// The breakpoints, `t0 < b_1 < b_2 < … < t_end`.
        times: &'a [f64],
        /// Every step is at most this long (the smallest delay): lags stay behind the step.
        h_cap: f64,
        /// Whether `t_end` is itself a breakpoint (the run then ends with the right limit).
        ends_on_breakpoint: bool,
    },
}

impl Breaks<'_> {
    fn is_delay(&self) -> bool {
        !matches!(self, Breaks::None)
    }
}

/// The adaptive (or fixed-step) integration loop. With `breaks` other than
/// [`Breaks::None`] the steps end on every breakpoint and `f` is re-evaluated there (right
/// limit of `x′`).
/// `stiffness` is the system's [stiffness hint](crate::OdeSystem::stiffness_rate), used to
/// resolve [`Method::Auto`].
///
/// The right-hand side comes as a trait object: the driver, both steppers and their step
/// loops are then compiled once in this crate, not once per system type of every caller
/// (each of wobble-ode's test problems, each of wobble's systems), which was most of the
/// test build's compile time. The arithmetic is the same; a stage pays one indirect call.
#[allow(clippy::too_many_arguments)]
pub(crate) fn drive(
    rhs: &mut dyn StageRhs,
    dim: usize,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &Options,
    events: &[Event<'_>],
    breaks: Breaks<'_>,
    stiffness: f64,
) -> Result<Solution, Error> {
    let checked = validate(opts, dim, t0, x0, t_end)?;
    let scale = match breaks {
        Breaks::None => (t_end - t0).abs(),
        Breaks::Uniform(tau) => tau,
        Breaks::List { h_cap, .. } => h_cap,
    };
    let method = opts.method.resolve(stiffness, scale);
    let dir = if t_end > t0 { 1.0 } else { -1.0 };
    let mut sol = Solution::new(method, dim, dir, t0, x0);
    let ncoef = method.dense_degree() + 1;
    sol.reserve(expected_steps(breaks, t0, t_end, opts, dim, ncoef));
    if breaks.is_delay() {
        sol.concept = Some(opts.solution);
    }
    let result = match method.tableau() {
        Some(tab) => {
            // the skater models' 5 and 6 states with the dimension known at compile time,
            // any other at run time
            let tols = (checked.rtol, checked.atol);
            let args = Run {
                t0,
                t_end,
                dir,
                opts,
                events,
                breaks,
            };
            match dim {
                5 => explicit(Fixed::<5>, method, tab, tols, rhs, &mut sol, x0, &args),
                6 => explicit(Fixed::<6>, method, tab, tols, rhs, &mut sol, x0, &args),
                _ => explicit(Dyn(dim), method, tab, tols, rhs, &mut sol, x0, &args),
            }
        }
        None => {
            let mut st = Radau::new(dim, &checked.rtol, &checked.atol, opts);
            let r = run(
                rhs, &mut st, &mut sol, t0, x0, t_end, dir, opts, events, breaks,
            );
            st.record(&mut sol.stats);
            r
        }
    };
    result.map(|()| sol)
}

/// The most bytes of steps a run reserves up front ([`expected_steps`]); a longer run
/// grows its vectors as it goes.
const RESERVED_BYTES_MAX: usize = 1 << 20;

/// How many steps to reserve the solution's room for: a delay equation's steps end on
/// every breakpoint, so it takes at least one step per breakpoint interval; an ODE at
/// least a few dozen. At most [`RESERVED_BYTES_MAX`] of storage (a step of dimension
/// `dim` holds `dim · (ncoef + 1) + 2` numbers) and the stored-step limit.
fn expected_steps(
    breaks: Breaks<'_>,
    t0: f64,
    t_end: f64,
    opts: &Options,
    dim: usize,
    ncoef: usize,
) -> usize {
    let by_breaks = match breaks {
        Breaks::None => 0.0,
        Breaks::Uniform(tau) => ((t_end - t0).abs() / tau).ceil() + 1.0,
        Breaks::List { times, .. } => times.len() as f64 + 1.0,
    };
    let step_bytes = 8 * (dim * (ncoef + 1) + 2);
    // `as` saturates (a NaN gives 0)
    (by_breaks.max(64.0) as usize)
        .min(RESERVED_BYTES_MAX / step_bytes)
        .min(opts.max_stored_steps)
}

/// What [`run`] is given besides the stepper, the right-hand side and the state.
struct Run<'a, 'e> {
    t0: f64,
    t_end: f64,
    dir: f64,
    opts: &'a Options,
    events: &'a [Event<'e>],
    breaks: Breaks<'a>,
}

/// [`run`] with the explicit [`Stepper`] of dimension `dim` and tolerances `tols`
/// (rtol, atol per component).
#[allow(clippy::too_many_arguments)]
fn explicit<D: Dim>(
    dim: D,
    method: Method,
    tab: &'static Tableau,
    tols: (Vec<f64>, Vec<f64>),
    rhs: &mut dyn StageRhs,
    sol: &mut Solution,
    x0: &[f64],
    r: &Run<'_, '_>,
) -> Result<(), Error> {
    let mut st = Stepper::new(method, tab, dim, tols.0, tols.1, r.opts.beta);
    let result = run(
        rhs, &mut st, sol, r.t0, x0, r.t_end, r.dir, r.opts, r.events, r.breaks,
    );
    st.record(&mut sol.stats);
    result
}

/// One attempted step of (signed) size `h` from `(t, x)`: stages and error estimate, then,
/// if it may be accepted (`err ≤ 1` or a `fixed` step), the dense output and, for delay
/// equations (`delay`, adaptive), the defect of the continuous extension: its derivative is
/// the stored x′ history, so that is controlled too (residual control). Returns the
/// scaled error.
#[allow(clippy::too_many_arguments)]
fn attempt<S: Stepping>(
    rhs: &mut dyn StageRhs,
    st: &mut S,
    sol: &Solution,
    interval: usize,
    t: f64,
    x: &[f64],
    h: f64,
    fixed: bool,
    delay: bool,
) -> Result<f64, Error> {
    let mut err = st.step(rhs, sol, interval, t, x, h)?;
    if fixed || err <= 1.0 {
        st.finish(rhs, sol, interval, t, x, h)?;
        if delay && !fixed {
            if let Some(defect) = st.defect(rhs, sol, interval, t, x, h)? {
                err = err.max(defect);
            }
        }
    }
    Ok(err)
}

#[allow(clippy::too_many_arguments)]
fn run<S: Stepping>(
    rhs: &mut dyn StageRhs,
    st: &mut S,
    sol: &mut Solution,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    dir: f64,
    opts: &Options,
    events: &[Event<'_>],
    breaks: Breaks<'_>,
) -> Result<(), Error> {
    let dim = x0.len();
    let mut interval = 0usize;
    let stop_of = |k: usize| match breaks {
        Breaks::Uniform(tau) => {
            let bp = t0 + (k + 1) as f64 * tau;
            if bp < t_end {
                bp
            } else {
                t_end
            }
        }
        Breaks::List { times, .. } => match times.get(k) {
            Some(&bp) if bp < t_end => bp,
            _ => t_end,
        },
        Breaks::None => t_end,
    };
    let mut next_stop = stop_of(0);
    let mut t = t0;
    let mut x = x0.to_vec();
    st.eval_k0(rhs, sol, interval, t, &x)?;
    // Several delays: no step longer than the smallest delay (method of steps; one delay
    // needs no cap, its breakpoints are τ apart).
    let h_max = match breaks {
        Breaks::List { h_cap, .. } => opts.h_max.min(h_cap),
        _ => opts.h_max,
    };
    let mut h = match (opts.fixed_step, opts.h_init) {
        (Some(hf), _) => hf,
        (None, Some(hi)) => hi,
        (None, None) => {
            let cap = h_max.min((next_stop - t).abs());
            st.initial_step(rhs, sol, t, &x, dir, cap)?
        }
    }
    .min(h_max);
    let mut g_prev = Vec::with_capacity(events.len());
    for (index, ev) in events.iter().enumerate() {
        let g = (ev.g)(t, &x);
        if !g.is_finite() {
            return Err(Error::NonFiniteEvent { t, index });
        }
        g_prev.push(g);
    }
    let mut xbuf = vec![0.0; dim];
    let mut hits: Vec<(f64, usize)> = Vec::new();
    let mut attempts = 0usize;
    // Why the last attempt was rejected, if for a non-finite value.
    let mut non_finite: Option<Error> = None;
    // Settling (Options::settle): since when the watched components are within threshold.
    let quiet = |x: &[f64]| {
        opts.settle
            .as_ref()
            .map(|s| s.components.iter().all(|&i| x[i].abs() <= s.threshold))
    };
    let mut quiet_since = match quiet(&x) {
        Some(true) => Some(t),
        _ => None,
    };
    loop {
        if attempts >= opts.max_steps {
            return Err(Error::MaxStepsExceeded {
                t,
                max_steps: opts.max_steps,
            });
        }
        let remaining = (next_stop - t).abs();
        let reaches = 1.01 * h >= remaining;
        if reaches {
            h = remaining;
        }
        if h <= 4.0 * f64::EPSILON * t.abs() || h < f64::MIN_POSITIVE || t + dir * h == t {
            // Shrunk to nothing: because of a non-finite stage value, if that is what
            // rejected the last attempt (it names t and the component).
            return Err(non_finite.unwrap_or(Error::StepSizeUnderflow { t, h: dir * h }));
        }
        attempts += 1;
        let hs = dir * h;
        let fixed = opts.fixed_step.is_some();
        let err = match attempt(rhs, st, sol, interval, t, &x, hs, fixed, breaks.is_delay()) {
            Ok(err) => {
                non_finite = st.take_non_finite();
                err
            }
            // A non-finite stage value (f or a stage state NaN or infinite) rejects the
            // step: a smaller one may stay clear of where f is not finite. It is the error
            // once h can shrink no further (or with a fixed step).
            Err(e @ (Error::NonFiniteDerivative { .. } | Error::NonFiniteState { .. }))
                if !fixed =>
            {
                non_finite = Some(e);
                f64::INFINITY
            }
            Err(e) => return Err(e),
        };
        if fixed || err <= 1.0 {
            if sol.n_steps() >= opts.max_stored_steps {
                return Err(Error::OutputLimit {
                    t,
                    limit: opts.max_stored_steps,
                });
            }
            non_finite = None;
            sol.stats.accepted += 1;
            let t_new = if reaches { next_stop } else { t + hs };
            sol.push_step(hs, st.dense(), t_new, st.ynew());
            // Events on the dense output of this step.
            hits.clear();
            let seg = sol.n_steps() - 1;
            for (index, ev) in events.iter().enumerate() {
                let g_new = (ev.g)(t_new, st.ynew());
                if !g_new.is_finite() {
                    return Err(Error::NonFiniteEvent { t: t_new, index });
                }
                let gp = g_prev[index];
                let rising = gp < 0.0 && g_new >= 0.0;
                let falling = gp > 0.0 && g_new <= 0.0;
                let crossed = match ev.direction {
                    Direction::Rising => rising,
                    Direction::Falling => falling,
                    Direction::Both => rising || falling,
                };
                if crossed {
                    let mut bad = None;
                    let root = locate_root(
                        |s| {
                            sol.eval_step(seg, s, Some(&mut xbuf), None);
                            let g = (ev.g)(s, &xbuf);
                            if !g.is_finite() && bad.is_none() {
                                bad = Some(s);
                            }
                            g
                        },
                        t,
                        gp,
                        t_new,
                        g_new,
                    );
                    if let Some(tb) = bad {
                        return Err(Error::NonFiniteEvent { t: tb, index });
                    }
                    hits.push((root, index));
                }
                g_prev[index] = g_new;
            }
            let mut terminal_at = None;
            if !hits.is_empty() {
                hits.sort_by(|a, b| (dir * a.0).total_cmp(&(dir * b.0)));
                for &(te, index) in hits.iter() {
                    let terminal = events[index].terminal;
                    if let Some(tt) = terminal_at {
                        if dir * te > dir * tt {
                            break;
                        }
                    }
                    sol.eval_step(seg, te, Some(&mut xbuf), None);
                    sol.events.push(EventHit {
                        index,
                        t: te,
                        x: xbuf.clone(),
                        terminal,
                    });
                    if terminal && terminal_at.is_none() {
                        terminal_at = Some(te);
                    }
                }
            }
            if let Some(te) = terminal_at {
                sol.eval_step(seg, te, Some(&mut xbuf), None);
                sol.truncate_last(te, &xbuf);
                return Ok(());
            }
            t = t_new;
            x.copy_from_slice(st.ynew());
            st.advance(hs);
            if let (Some(settle), Some(q)) = (&opts.settle, quiet(&x)) {
                if !q {
                    quiet_since = None;
                } else if dir * (t - *quiet_since.get_or_insert(t)) >= settle.window {
                    sol.settled_at = Some(t);
                    return Ok(());
                }
            }
            if reaches {
                if next_stop == t_end {
                    // A run that ends on a breakpoint t0 + kτ (a window of a longer run, to be
                    // continued) ends with the right limit there, so that its continuation
                    // carries Hale's jumps on; its dense output keeps the left limit.
                    let on_breakpoint = match breaks {
                        Breaks::Uniform(tau) => {
                            let k = ((t_end - t0) / tau).round();
                            k >= 1.0 && (t0 + k * tau - t_end).abs() <= 1e-12 * tau.max(t_end.abs())
                        }
                        Breaks::List {
                            ends_on_breakpoint, ..
                        } => ends_on_breakpoint,
                        Breaks::None => false,
                    };
                    if on_breakpoint {
                        let left = x.clone();
                        if rhs.jump(sol, interval + 1, t, &mut x)? && x != left {
                            if let Some(component) = x.iter().position(|v| !v.is_finite()) {
                                return Err(Error::NonFiniteState { t, component });
                            }
                            sol.record_jump(t, left, &x);
                        }
                    }
                    return Ok(());
                }
                // Breakpoint: x′ may jump, so f is evaluated again with right limits.
                interval += 1;
                sol.interval_start.push(sol.n_steps());
                next_stop = stop_of(interval);
                let left = x.clone();
                if rhs.jump(sol, interval, t, &mut x)? && x != left {
                    // Hale's concept: x jumps here; the stored point is the right limit
                    // (where the next step starts), the left limit is kept in the jump.
                    if let Some(component) = x.iter().position(|v| !v.is_finite()) {
                        return Err(Error::NonFiniteState { t, component });
                    }
                    sol.record_jump(t, left, &x);
                    for (index, ev) in events.iter().enumerate() {
                        let g = (ev.g)(t, &x);
                        if !g.is_finite() {
                            return Err(Error::NonFiniteEvent { t, index });
                        }
                        g_prev[index] = g;
                    }
                }
                st.eval_k0(rhs, sol, interval, t, &x)?;
            }
            if let Some(hf) = opts.fixed_step {
                h = hf;
            } else {
                h = st.h_after_accept(h, err, opts).min(h_max);
            }
        } else {
            sol.stats.rejected += 1;
            h = st.h_after_reject(h, err, opts);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{monomials, monomials_of};

    /// Hairer's nested form r1 + θ(r2 + (1−θ)(r3 + θ(r4 + …))) of `m` terms, evaluated
    /// as written (from the innermost term out).
    fn nested(r: &[f64; 8], m: usize, th: f64) -> f64 {
        let mut v = r[m - 1];
        for j in (0..m - 1).rev() {
            let f = if j % 2 == 1 { 1.0 - th } else { th };
            v = r[j] + f * v;
        }
        v
    }

    /// The expansion as it was before it ran in place (into a zeroed array per factor):
    /// the reference of the bit-for-bit claim.
    fn expanded_into_zeros(r: &[f64; 8], m: usize) -> [f64; 8] {
        let mut p = [0.0_f64; 8];
        p[0] = r[m - 1];
        for (deg, j) in (0..m - 1).rev().enumerate() {
            let mut q = [0.0_f64; 8];
            for e in 0..=deg {
                if j % 2 == 1 {
                    q[e] += p[e];
                    q[e + 1] -= p[e];
                } else {
                    q[e + 1] += p[e];
                }
            }
            q[0] += r[j];
            p = q;
        }
        p
    }

    fn terms(seed: u64) -> [f64; 8] {
        // a small LCG: values of both signs over several magnitudes, some ±0
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        std::array::from_fn(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            match s % 7 {
                0 => 0.0,
                1 => -0.0,
                _ => (u - 0.5) * 10f64.powi((s % 5) as i32 - 2),
            }
        })
    }

    #[test]
    fn monomials_are_the_nested_form_and_the_former_expansion_bit_for_bit() {
        for seed in 0..500 {
            let r = terms(seed);
            for (m, p) in [(8, monomials::<8>(&r)), (5, monomials::<5>(&r))] {
                let old = expanded_into_zeros(&r, m);
                for e in 0..m {
                    assert_eq!(p[e].to_bits(), old[e].to_bits(), "seed {seed} m {m} e {e}");
                }
                assert_eq!(monomials_of(&r, m)[..m], p[..m]);
                // the polynomial is the nested form: at θ ∈ [0, 1] the two differ by
                // rounding only, on monomial coefficients at most 2^(m−1) Σ|r| in size
                let scale: f64 = r.iter().take(m).map(|v| v.abs()).sum();
                for th in [0.0, 0.15, 0.5, 0.7, 0.95, 1.0] {
                    let horner = p[..m].iter().rev().fold(0.0, |v, &c| v * th + c);
                    let want = nested(&r, m, th);
                    assert!(
                        (horner - want).abs() <= 1e-13 * scale.max(1e-300),
                        "seed {seed} m {m} θ {th}: {horner} vs {want}"
                    );
                }
            }
        }
    }
}
