//! What every stepper shares: the right-hand side as a stepper sees it ([`StageRhs`]), the
//! one-step interface the adaptive driver runs ([`Stepping`], implemented by the explicit
//! Runge–Kutta stepper and by Radau IIA), the initial step guess and the flush of
//! negligible values. Both steppers import this; neither imports the other.

// Component loops index several parallel arrays; iterators would hide the formulas.
#![allow(clippy::needless_range_loop)]

use crate::solution::{Solution, Stats};
use crate::{Error, Options};

/// A right-hand side as the stepper sees it: it may look at the solution built so far
/// (delay equations do) and knows the breakpoint interval of the current step.
pub(crate) trait StageRhs {
    fn eval(
        &mut self,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<(), Error>;

    /// `∂f/∂x` (row-major `dim × dim`) at `(t, x)` if the system supplies it: `Ok(true)`
    /// when written, `Ok(false)` to have it approximated by differences.
    fn jacobian(
        &mut self,
        _hist: &Solution,
        _interval: usize,
        _t: f64,
        _x: &[f64],
        _jac: &mut [f64],
    ) -> Result<bool, Error> {
        Ok(false)
    }

    /// At the breakpoint that starts interval `interval`, replace the left limit `x(t⁻)` by
    /// the right limit of the solution concept; `Ok(true)` if a jump map was applied.
    fn jump(
        &mut self,
        _hist: &Solution,
        _interval: usize,
        _t: f64,
        _x: &mut [f64],
    ) -> Result<bool, Error> {
        Ok(false)
    }
}

/// One-step method as the adaptive driver sees it (explicit pairs in [`Stepper`], Radau IIA
/// in [`crate::radau::Radau`]).
pub(crate) trait Stepping {
    /// `f(t, x)` at the start of a step (or after a breakpoint).
    fn eval_k0(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
    ) -> Result<(), Error>;
    /// First step size, after `eval_k0`.
    fn initial_step(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        t: f64,
        x: &[f64],
        dir: f64,
        h_cap: f64,
    ) -> Result<f64, Error>;
    /// Attempt a step of (signed) size `h`; new state in `ynew`, returns the scaled error.
    fn step(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<f64, Error>;
    /// After acceptance: the dense coefficients (and whatever the next step needs).
    fn finish(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Error>;
    /// Scaled defect of the continuous extension, if the method controls it.
    fn defect(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Option<f64>, Error>;
    /// Move on to the next step (the accepted one had size `h`).
    fn advance(&mut self, h: f64);
    fn ynew(&self) -> &[f64];
    fn dense(&self) -> &[f64];
    /// Next step size (magnitude) after accepting a step of size `h` with error `err`.
    fn h_after_accept(&mut self, h: f64, err: f64, opts: &Options) -> f64;
    /// Retry step size (magnitude) after rejecting a step of size `h` with error `err`.
    fn h_after_reject(&mut self, h: f64, err: f64, opts: &Options) -> f64;
    /// Write the work counters.
    fn record(&self, stats: &mut Stats);
    /// The non-finite value that made the last attempted step fail without an error (Radau's
    /// wild Newton iterate, a rejected step), taken; `None` if there was none.
    fn take_non_finite(&mut self) -> Option<Error> {
        None
    }
}

/// The state dimension as a stepper sees it: known at compile time ([`Fixed`]) for the
/// dimensions of the skater models, so that every loop over the components of the
/// Runge–Kutta step has a known trip count (unrolled, no bounds checks, the components in
/// registers), or at run time ([`Dyn`]) for any other. The arithmetic is the same either
/// way, operation for operation: only the loop code differs.
pub(crate) trait Dim: Copy {
    /// The number of components.
    fn get(self) -> usize;
}

/// A dimension `N` known at compile time.
#[derive(Clone, Copy)]
pub(crate) struct Fixed<const N: usize>;

impl<const N: usize> Dim for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

/// A dimension known at run time.
#[derive(Clone, Copy)]
pub(crate) struct Dyn(pub(crate) usize);

impl Dim for Dyn {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

/// How far below `atol` a value is negligible: `NEGLIGIBLE_BELOW_ATOL · atol`.
///
/// A decaying solution (σ, φ of a stable skater) would otherwise sink through the
/// subnormal range (below 2.2e-308), where every floating-point operation is up to ~100×
/// slower (issue 18: E.1 to 2000 s cost 40× more than to 200 s for 7× the steps). The
/// error control never sees a value this small (its scale is `atol + rtol·|x|` ≥ `atol`),
/// so setting it to 0 moves the solution by at most 1e-90·atol, far inside the tolerance;
/// the cube of the threshold (1e-100 for atol = 1e-10) is still a normal number.
pub const NEGLIGIBLE_BELOW_ATOL: f64 = 1e-90;

/// The magnitude below which component values are stored as 0: `1e-90 · atol` for
/// `atol > 0`; with `atol = 0` (pure relative control, every digit asked for) only
/// subnormal numbers are flushed.
pub(crate) fn negligible(atol: f64) -> f64 {
    (atol * NEGLIGIBLE_BELOW_ATOL).max(f64::MIN_POSITIVE)
}

/// Set every `v` with `|v| < tiny` to +0 (subnormals included).
#[inline]
pub(crate) fn flush(values: &mut [f64], tiny: f64) {
    for v in values.iter_mut() {
        if v.abs() < tiny {
            *v = 0.0;
        }
    }
}

/// Set `values[i]` to +0 where `|values[i]| < tiny[i]` (per-component thresholds).
#[inline]
pub(crate) fn flush_each(values: &mut [f64], tiny: &[f64]) {
    for (v, &t) in values.iter_mut().zip(tiny) {
        if v.abs() < t {
            *v = 0.0;
        }
    }
}

/// `Err(NonFiniteDerivative)` naming the first NaN or infinite component of `dx = f(t, ·)`.
/// Inlined into every stage (the stepper's dimension known there): the finite case is
/// one pass without a branch per component, the error's search out of line.
#[inline(always)]
#[allow(clippy::eq_op)] // v − v is the finiteness test
pub(crate) fn check_finite_dx(t: f64, dx: &[f64]) -> Result<(), Error> {
    // x − x is 0 for a finite x and NaN for NaN and ±∞, so the sum is finite iff all are
    let sum = dx.iter().fold(0.0, |s, &v| s + (v - v));
    if sum == 0.0 {
        Ok(())
    } else {
        non_finite_dx(t, dx)
    }
}

#[cold]
#[inline(never)]
fn non_finite_dx(t: f64, dx: &[f64]) -> Result<(), Error> {
    let component = dx.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Err(Error::NonFiniteDerivative { t, component })
}

/// Hairer's initial step size (`hinit` of dopri5.f / dop853.f) for a method whose error
/// estimate is of order `iord`, from `f0 = f(t, x)`, capped by `h_cap`; the probe step
/// itself if `f` is not finite at the probe's Euler point. `tmp`, `f1` are scratch of
/// length `dim`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hinit(
    rhs: &mut dyn StageRhs,
    hist: &Solution,
    t: f64,
    x: &[f64],
    f0: &[f64],
    dir: f64,
    h_cap: f64,
    iord: i32,
    rtol: &[f64],
    atol: &[f64],
    tmp: &mut [f64],
    f1: &mut [f64],
    nfev: &mut usize,
) -> Result<f64, Error> {
    let d = x.len();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..d {
        let sk = atol[i] + rtol[i] * x[i].abs();
        if sk > 0.0 {
            dnf += (f0[i] / sk).powi(2);
            dny += (x[i] / sk).powi(2);
        }
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_cap);
    // Explicit Euler step and the derivative there.
    for i in 0..d {
        tmp[i] = x[i] + dir * h * f0[i];
    }
    *nfev += 1;
    rhs.eval(hist, 0, t + dir * h, tmp, f1)?;
    if f1.iter().any(|v| !v.is_finite()) {
        // f is not finite at the probe: start with the probe's step, which the driver
        // rejects and shrinks like any step that meets a non-finite value.
        return Ok(h);
    }
    let mut der2 = 0.0;
    for i in 0..d {
        let sk = atol[i] + rtol[i] * x[i].abs();
        if sk > 0.0 {
            der2 += ((f1[i] - f0[i]) / sk).powi(2);
        }
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / iord as f64)
    };
    Ok((100.0 * h).min(h1).min(h_cap))
}
