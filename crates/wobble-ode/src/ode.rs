//! Ordinary differential equations x′ = f(t, x).

use crate::rk::{drive, StageRhs};
use crate::{Error, Event, Options, RhsError, Solution};

/// A right-hand side `x′ = f(t, x)` that may fail at some states.
pub trait OdeSystem {
    /// Dimension of the state.
    fn dim(&self) -> usize;
    /// Write `f(t, x)` into `dxdt` (length `dim`).
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError>;

    /// The Jacobian `∂f/∂x` (row-major `dim × dim`, `jac[i·dim + j] = ∂f_i/∂x_j`) for implicit
    /// methods: return `Ok(true)` after writing it, or `Ok(false)` (the default) to have it
    /// approximated by forward differences (`dim` extra evaluations).
    fn jacobian(&self, _t: f64, _x: &[f64], _jac: &mut [f64]) -> Result<bool, RhsError> {
        Ok(false)
    }

    /// Stiffness hint for [`Method::Auto`](crate::Method::Auto): an estimate of the largest
    /// decay rate `|λ|` of `∂f/∂x` (1/time), or 0 (the default) for a non-stiff system.
    /// The rule is [`Method::resolve`](crate::Method::resolve).
    fn stiffness_rate(&self) -> f64 {
        0.0
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for &S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        (**self).rhs(t, x, dxdt)
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> Result<bool, RhsError> {
        (**self).jacobian(t, x, jac)
    }
    fn stiffness_rate(&self) -> f64 {
        (**self).stiffness_rate()
    }
}

struct OdeRhs<'a, S: ?Sized>(&'a S);

impl<S: OdeSystem + ?Sized> StageRhs for OdeRhs<'_, S> {
    #[inline]
    fn eval(
        &mut self,
        _hist: &Solution,
        _interval: usize,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<(), Error> {
        self.0.rhs(t, x, dx).map_err(|e| Error::Rhs {
            t,
            message: e.message,
        })
    }

    fn jacobian(
        &mut self,
        _hist: &Solution,
        _interval: usize,
        t: f64,
        x: &[f64],
        jac: &mut [f64],
    ) -> Result<bool, Error> {
        self.0.jacobian(t, x, jac).map_err(|e| Error::Rhs {
            t,
            message: e.message,
        })
    }
}

/// Integrate `x′ = f(t, x)`, `x(t0) = x0`, from `t0` to `t_end` (either direction) with the
/// method and tolerances of `opts`, locating `events` on the dense output.
///
/// Returns the accepted steps with their dense output, or the first error met.
pub fn solve_ode<S: OdeSystem + ?Sized>(
    system: &S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    opts: &Options,
    events: &[Event<'_>],
) -> Result<Solution, Error> {
    let mut rhs = OdeRhs(system);
    let rate = system.stiffness_rate();
    drive(
        &mut rhs,
        system.dim(),
        t0,
        x0,
        t_end,
        opts,
        events,
        crate::rk::Breaks::None,
        rate,
    )
}
