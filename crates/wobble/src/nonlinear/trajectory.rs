//! Trajectories of the planar constant-speed model (2.2.9a–b) in the (σ, φ) plane, as
//! drawn in the phase portraits (Figs 2.8, B.1, B.2): integrated with DOP853 and stopped
//! at the edge of the window or on arrival near an equilibrium.

use crate::model::ConstantSpeed;
use crate::params::Params;
use std::f64::consts::FRAC_PI_2;
use wobble_ode::{solve_ode, Direction, Event, Method, OdeSystem, Options, RhsError};

/// The planar constant-speed model (2.2.9a–b) as an ODE in the state (σ, φ):
/// σ̇ = σ̇(φ, σ) of (2.2.9a), φ̇ = σ.
pub struct Planar {
    model: ConstantSpeed,
}

impl Planar {
    /// The model at `p`.
    pub fn new(p: &Params) -> Self {
        Self {
            model: ConstantSpeed::new(p),
        }
    }
}

impl OdeSystem for Planar {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = self.model.sigma_dot(x[1], x[0]);
        dx[1] = x[0];
        Ok(())
    }
}

/// Where a trajectory stops: the edge |φ| = π/2 (the skater falls), |σ| = `sigma_max`,
/// or arriving within `radius` (in the scaled plane (σ/`sigma_scale`, φ)) of one of the
/// equilibria φ = `targets` (σ = 0).
#[derive(Debug, Clone, Copy)]
pub struct Stops<'a> {
    /// The window's half-height in σ \[rad/s\].
    pub sigma_max: f64,
    /// The scale of σ against φ in distances [rad/s per rad].
    pub sigma_scale: f64,
    /// Tilts φ of the equilibria to stop at \[rad\].
    pub targets: &'a [f64],
    /// Arrival radius in the scaled plane.
    pub radius: f64,
}

/// Integrate from `x0 = (σ, φ)` for the signed time `t_end` (negative: backward; rtol
/// 10⁻¹⁰, atol 10⁻¹²) and return the curve as (φ, σ) points from the dense output
/// (8 per step, thinned to about 0.2 % of the window apart; the last point kept). Empty
/// if the integration fails.
pub fn trajectory(sys: &Planar, x0: [f64; 2], t_end: f64, stops: &Stops<'_>) -> Vec<(f64, f64)> {
    let opts = Options::new(Method::Dop853, 1e-10, 1e-12).max_steps(200_000);
    let sm = stops.sigma_max;
    let mut events = vec![
        Event::new(|_, x: &[f64]| FRAC_PI_2 - x[1]).terminal(),
        Event::new(|_, x: &[f64]| x[1] + FRAC_PI_2).terminal(),
        Event::new(move |_, x: &[f64]| sm - x[0]).terminal(),
        Event::new(move |_, x: &[f64]| x[0] + sm).terminal(),
    ];
    let (ss, r) = (stops.sigma_scale, stops.radius);
    for &phi_e in stops.targets {
        events.push(
            Event::new(move |_, x: &[f64]| {
                let (ds, dp) = (x[0] / ss, x[1] - phi_e);
                ds * ds + dp * dp - r * r
            })
            .direction(Direction::Falling)
            .terminal(),
        );
    }
    let Ok(sol) = solve_ode(sys, 0.0, &x0, t_end, &opts, &events) else {
        return Vec::new();
    };
    let ts = sol.t();
    let mut out = Vec::with_capacity(ts.len() * 8);
    let mut x = [0.0; 2];
    out.push((x0[1], x0[0]));
    // keep points about 0.2 % of the window apart (the curve stays smooth, the CSV small)
    let min_step = 2e-3 * FRAC_PI_2;
    let far = |a: (f64, f64), b: (f64, f64)| {
        let (dp, ds) = (a.0 - b.0, (a.1 - b.1) / ss);
        dp * dp + ds * ds >= min_step * min_step
    };
    let n_steps = ts.len().saturating_sub(1);
    for (i, w) in ts.windows(2).enumerate() {
        for k in 1..=8 {
            let t = w[0] + (w[1] - w[0]) * k as f64 / 8.0;
            if sol.eval(t, &mut x).is_ok() {
                let q = (x[1], x[0]);
                let last = i + 1 == n_steps && k == 8;
                if last || out.last().is_none_or(|&l| far(l, q)) {
                    out.push(q);
                }
            }
        }
    }
    out
}
