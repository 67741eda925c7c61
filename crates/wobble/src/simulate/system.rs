//! The one adapter from [`EquationsOfMotion`] to the solvers of `wobble_ode`: an ODE system
//! (the right-hand side without a lag) and a neutral DDE system (with the lag x(t − τ),
//! x′(t − τ)). Every simulation of the crate integrates through it: [`super::SimProblem`],
//! the amplitude windows, the chunked basin pushes and the orbit check by simulation.

use crate::model::{EquationsOfMotion, Lag};
use wobble_ode::{NeutralDdeSystem, OdeSystem, RhsError};

/// A model as a `wobble_ode` system. As an [`OdeSystem`] the lag is `None`; as a
/// [`NeutralDdeSystem`] the solver's x(t − τ), x′(t − τ) are passed as the [`Lag`].
pub(crate) struct System<'a, M: EquationsOfMotion + ?Sized>(pub(crate) &'a M);

impl<M: EquationsOfMotion + ?Sized> OdeSystem for System<'_, M> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn stiffness_rate(&self) -> f64 {
        self.0.stiffness_rate()
    }
    #[inline]
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        self.0
            .rhs(t, x, None, dxdt)
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

impl<M: EquationsOfMotion + ?Sized> NeutralDdeSystem for System<'_, M> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn stiffness_rate(&self) -> f64 {
        self.0.stiffness_rate()
    }
    fn delay(&self) -> f64 {
        self.0.delay()
    }
    fn lag_components(&self) -> usize {
        self.0.lag_components()
    }
    #[inline]
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        x_tau: &[f64],
        dx_tau: &[f64],
        dxdt: &mut [f64],
    ) -> Result<(), RhsError> {
        self.0
            .rhs(
                t,
                x,
                Some(Lag {
                    x: x_tau,
                    dx: dx_tau,
                }),
                dxdt,
            )
            .map_err(|e| RhsError::new(e.to_string()))
    }
    fn states_jump(&self) -> bool {
        self.0.states_jump()
    }
    fn jump(
        &self,
        _t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) -> Result<(), RhsError> {
        self.0.jump(x_left, lag_left, lag_right, x_right);
        Ok(())
    }
}
