//! The one adapter from [`EquationsOfMotion`] to the solvers of `wobble_ode`: an ODE system
//! (the right-hand side without a lag) and a neutral DDE system (with the lag x(t − τ),
//! x′(t − τ)). Every simulation of the crate integrates through it: [`super::SimProblem`],
//! the amplitude windows, the chunked basin pushes and the orbit check by simulation.

use crate::controller::MAX_LAGS;
use crate::model::{EquationsOfMotion, Lag, SeveralDelays, MAX_DIM};
use wobble_ode::{Lags, MultiDelaySystem, NeutralDdeSystem, OdeSystem, RhsError};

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
        t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) -> Result<(), RhsError> {
        self.0.jump_at(t, x_left, lag_left, lag_right, x_right);
        Ok(())
    }
}

/// A model with several constant delays ([`EquationsOfMotion::several_delays`]) as a
/// `wobble_ode` several-delay system: the separate reflex delays (τ_P, τ_D), neutral at τ_D
/// only (m_c reads σ̇(t − τ_D) through ṁ_c, but φ(t − τ_P) and σ(t − τ_P), no derivative,
/// at τ_P), or a delay window's edges, retarded. The solver's lags are handed to the model
/// as one [`Lag`] of one block per delay, x(t − τ_P) then x(t − τ_D), the layout of its
/// Hale jump map ([`EquationsOfMotion::jump`]).
pub(crate) struct MultiSystem<'a, M: EquationsOfMotion + ?Sized> {
    pub(crate) model: &'a M,
    pub(crate) delays: SeveralDelays,
}

impl<M: EquationsOfMotion + ?Sized> MultiDelaySystem for MultiSystem<'_, M> {
    fn dim(&self) -> usize {
        self.model.dim()
    }
    fn delays(&self) -> &[f64] {
        self.delays.used()
    }
    fn is_neutral(&self, i: usize) -> bool {
        self.delays.neutral[i]
    }
    fn lag_components(&self) -> usize {
        self.model.lag_components()
    }
    fn stiffness_rate(&self) -> f64 {
        self.model.stiffness_rate()
    }
    #[inline]
    fn rhs(&self, t: f64, x: &[f64], lags: &Lags<'_>, dxdt: &mut [f64]) -> Result<(), RhsError> {
        let n = self.model.dim();
        let m = self.delays.count;
        let (mut lx, mut ldx) = ([0.0; MAX_LAGS * MAX_DIM], [0.0; MAX_LAGS * MAX_DIM]);
        for i in 0..m {
            lx[i * n..(i + 1) * n].copy_from_slice(lags.x(i));
            ldx[i * n..(i + 1) * n].copy_from_slice(lags.dx(i));
        }
        let lag = Lag {
            x: &lx[..m * n],
            dx: &ldx[..m * n],
        };
        self.model
            .rhs(t, x, Some(lag), dxdt)
            .map_err(|e| RhsError::new(e.to_string()))
    }
    fn states_jump(&self) -> bool {
        self.model.states_jump()
    }
    fn jump(
        &self,
        t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) -> Result<(), RhsError> {
        self.model.jump_at(t, x_left, lag_left, lag_right, x_right);
        Ok(())
    }
}
