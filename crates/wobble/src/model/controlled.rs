//! The nearly self-balancing board (§2.2) and the controlled board (§3.1–3.4).

use super::{Coeffs, EquationsOfMotion, Lag, ModelKind, Outputs, SeveralDelays};
use crate::controller::{ControlLaw, Delay, Sensed, SharedController, MAX_LAGS};
use crate::error::ModelError;
use crate::error::ParamError;
use crate::params::Params;
use std::sync::Arc;

/// Planar kinematics shared by the constant-speed models: Ẋ, Ẏ, ψ̇ of (2.2.9c–e) and
/// (3.1.18c–e), from `sb` = sin β of the board tilt β (= φ in §2.2; the caller has it
/// from σ̇'s terms, so it is computed once per right-hand side). The erratum of
/// (2.2.9d)/(3.2.3d), `Ẏ/h = α_V(sin ψ − θ_a sin β cos ψ)`, is applied.
#[inline]
fn planar(c: &Coeffs, sb: f64, psi: f64, dx: &mut [f64]) {
    let (sp, cp) = super::sin_cos(psi);
    dx[2] = c.V * (cp + c.theta_a * sb * sp);
    dx[3] = c.V * (sp - c.theta_a * sb * cp);
    dx[4] = -c.alpha_V * c.theta_h * sb;
}

/// The nearly self-balancing board (2.2.9): constant longitudinal speed V, no control.
/// State (σ, φ, X, Y, ψ).
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantSpeed {
    pub(crate) c: Coeffs,
}

impl ConstantSpeed {
    /// The model at validated parameters.
    pub fn new(params: &Params) -> Self {
        ConstantSpeed {
            c: Coeffs::new(params),
        }
    }

    /// σ̇ of (2.2.9a).
    #[inline]
    pub fn sigma_dot(&self, phi: f64, sigma: f64) -> f64 {
        self.sigma_dot_at(phi, super::sin_cos(phi), sigma)
    }

    /// [`ConstantSpeed::sigma_dot`] from sin φ and cos φ, `(s, co)`, already at hand.
    #[inline]
    fn sigma_dot_at(&self, phi: f64, (s, co): (f64, f64), sigma: f64) -> f64 {
        let c = &self.c;
        c.alpha_g2 * s - c.alpha_st2 * c.spring.torque(phi)
            + 0.5 * c.alpha_V * c.alpha_V * c.theta_h * (c.theta_h * s * s - 1.0) * 2.0 * s * co
            - c.alpha_V * c.theta_a * co * co * sigma
    }
}

impl EquationsOfMotion for ConstantSpeed {
    fn kind(&self) -> ModelKind {
        ModelKind::ConstantSpeed
    }

    #[inline]
    fn rhs(
        &self,
        _t: f64,
        x: &[f64],
        _lag: Option<Lag<'_>>,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        let (sigma, phi, psi) = (x[0], x[1], x[4]);
        let sc = super::sin_cos(phi);
        dx[0] = self.sigma_dot_at(phi, sc, sigma);
        dx[1] = sigma;
        planar(&self.c, sc.0, psi, dx);
        Ok(())
    }

    fn outputs(&self, _t: f64, x: &[f64], _lag: Option<Lag<'_>>) -> Outputs {
        Outputs {
            beta: x[1],
            m_c: self.c.s_t * self.c.spring.torque(x[1]),
        }
    }

    fn initial_state(&self, p: &Params) -> Vec<f64> {
        let i = &p.initial;
        vec![i.sigma, i.phi, i.X, i.Y, i.psi]
    }
}

/// A prescribed control torque: t ↦ (M_c(t) \[N m\], Ṁ_c(t) [N m/s]).
pub type TorqueFn = Arc<dyn Fn(f64) -> (f64, f64) + Send + Sync>;

/// How the skater produces the control torque M_c between himself and the board.
#[derive(Clone)]
#[non_exhaustive]
pub enum TorqueSource {
    /// Rigid connection β = φ, m_c = S(φ) (3.2.1)–(3.2.2): reproduces (2.2.9).
    Rigid,
    /// PD control M_c = P φ + D φ̇ (3.3.1).
    Pd,
    /// Delayed PD control M_c = P φ(t − τ) + D φ̇(t − τ) (3.4.1).
    DelayedPd,
    /// Any M_c(t), given with its derivative.
    Prescribed(TorqueFn),
}

impl std::fmt::Debug for TorqueSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            TorqueSource::Rigid => "Rigid",
            TorqueSource::Pd => "Pd",
            TorqueSource::DelayedPd => "DelayedPd",
            TorqueSource::Prescribed(_) => "Prescribed(..)",
        })
    }
}

/// The controlled board (3.1.18) with a skater torque given by a [`TorqueSource`].
/// State (σ, φ, X, Y, ψ).
///
/// All controllers share the form σ̇ = F₀(φ, β, m_c) + F₁(φ, β) ν of (3.1.18a), where
/// β = S⁻¹(m_c) is the board tilt (3.1.16), ν = β̇ (3.1.17),
/// F₀ = −α_V² θ_h cos φ sin β + ½ α_V² θ_h² sin 2φ sin² β + α_g² sin φ − α_st² m_c and
/// F₁ = −α_V θ_a cos φ cos β. For the PD skater ν contains σ̇ itself, and (3.3.5)–(3.3.7)
/// is this linear equation solved for σ̇; for the delayed skater ν contains σ̇(t − τ),
/// which makes (3.4.3) a neutral equation.
///
/// # Damped trucks (c_t > 0)
/// A torsional damper in parallel with the spring changes the massless board's balance
/// (3.1.11) to M_c = s_t S(β) + c_t β̇: β is no longer fixed by m_c but relaxes to it,
/// ν = β̇ = (m_c − S(β))/ε with the board's time constant ε = c_t/s_t, and σ̇ = F₀ + F₁ ν
/// is explicit (no σ̇ on the right, no σ̇(t − τ): the delayed skater becomes a *retarded*
/// DDE). The state gains β as its last component, (σ, φ, X, Y, ψ, β)
/// ([`crate::model::DAMPED_STATE_NAMES`]). The rigid connection keeps β = φ and 5 states; the
/// damper then only adds c_t φ̇ to the torque the skater transmits, m_c = S(φ) + ε σ.
#[derive(Debug, Clone)]
pub struct Controlled {
    pub(crate) c: Coeffs,
    /// p = P/s_t (3.3.3).
    pub(crate) p: f64,
    /// d = D/s_t (3.3.3).
    pub(crate) d: f64,
    pub(crate) tau: f64,
    /// The separate reflex delays (τ_P, τ_D) of m_c = p φ(t − τ_P) + d σ(t − τ_D) (issue
    /// 27), both > 0; `None`: the one delay τ of (3.4.1).
    pub(crate) delays: Option<(f64, f64)>,
    /// ε = c_t/s_t \[s\], the board's relaxation time; 0: the thesis's undamped board.
    pub(crate) eps: f64,
    pub(crate) controller: TorqueSource,
    /// The delayed skater's control law ([`crate::controller`]): its p, d and delay are
    /// those above; with a distributed delay or limits the torque comes from it.
    pub(crate) law: ControlLaw,
    /// Whether the law is the thesis's (one fixed delay or separate ones, no limits): then
    /// the torque is computed by (3.4.1)'s products as written, bit for bit.
    pub(crate) plain: bool,
    /// Whether the torque is (3.4.1) through the one delay τ on the undamped board, with
    /// neither limits nor a user law (the thesis's delayed skater, E.1 … E.4): the first
    /// case [`Controlled::m_c`] tries, before the others' conditions.
    pub(crate) one_delay_pd: bool,
    /// A user law ([`crate::controller::Controller`], [`Controlled::with_law`]) that replaces
    /// the built-in one: its lags (ascending, 0 the present) and which of them the solver
    /// delays (the positive ones, in `lag` blocks in this order).
    pub(crate) user: Option<Box<UserLaw>>,
}

/// A user law in the model: the law, its lags and whether each reads σ̇.
#[derive(Debug, Clone)]
pub(crate) struct UserLaw {
    law: SharedController,
    lags: Vec<f64>,
    neutral: Vec<bool>,
}

impl Controlled {
    /// The controlled board at validated parameters; needs s_t > 0 (m_c = M_c/s_t).
    pub fn new(params: &Params, controller: TorqueSource) -> Result<Self, ModelError> {
        if params.s_t <= 0.0 {
            return Err(ModelError::NeedsSpring { s_t: params.s_t });
        }
        let delays = match controller {
            TorqueSource::DelayedPd => params.separate_delays(),
            _ => None,
        };
        if let Some((tp, td)) = delays {
            if params.c_t > 0.0 {
                return Err(ModelError::Param(ParamError::OutOfRange {
                    field: "c_t".into(),
                    value: params.c_t,
                    allowed: "the delayed skater with separate reflex delays (tau_P, tau_D ≠ \
                              tau) is derived for the undamped board only: c_t must be 0"
                        .into(),
                }));
            }
            if let Some((field, v)) = [("tau_P", tp), ("tau_D", td)]
                .into_iter()
                .find(|&(_, v)| v == 0.0)
            {
                return Err(ModelError::Param(ParamError::OutOfRange {
                    field: field.into(),
                    value: v,
                    allowed: "the skater with separate reflex delays needs both tau_P and \
                              tau_D > 0 (both 0 is the PD skater; one 0 is not simulated yet)"
                        .into(),
                }));
            }
        }
        let law = params.control_law()?;
        let plain = !matches!(controller, TorqueSource::DelayedPd)
            || (!law.is_distributed() && !law.limits.any());
        if !plain && params.c_t > 0.0 {
            return Err(ModelError::Param(ParamError::OutOfRange {
                field: "c_t".into(),
                value: params.c_t,
                allowed: "the distributed delay and the torque limits are derived for the \
                          undamped board only: c_t must be 0 with them"
                    .into(),
            }));
        }
        let one_delay_pd = matches!(controller, TorqueSource::DelayedPd)
            && plain
            && delays.is_none()
            && params.c_t == 0.0;
        Ok(Controlled {
            c: Coeffs::new(params),
            p: params.P / params.s_t,
            d: params.D / params.s_t,
            tau: params.tau,
            delays,
            eps: params.c_t / params.s_t,
            controller,
            law,
            plain,
            one_delay_pd,
            user: None,
        })
    }

    /// The delayed skater (3.1.18) with a user law `law` in place of the PD law (3.4.1)
    /// ([`crate::controller::Controller`]): the torque m_c(t) = F(t, σ(t − τ_k), φ(t − τ_k))
    /// and its rate from the law, the board as for (3.4.3) (β = S⁻¹(m_c), ν = (dβ/dm) ṁ_c),
    /// Hale's jump map keeping 𝒟 = σ + α_V θ_a cos φ sin β continuous. The parameters' own
    /// law (P, D, tau) is not used.
    ///
    /// ## Errors
    /// One line naming the field: s_t ≤ 0; what [`crate::controller::user_law_params`]
    /// refuses (damped trucks, the built-in law's keys); a law without lags (its torque not
    /// a function of lagged states), more than [`MAX_LAGS`], a lag negative, not finite,
    /// unsorted or repeated, two lags closer than the solver separates; a lag 0 at which
    /// the law reads σ̇ (the torque's rate would read σ̇(t) itself: an implicit equation).
    pub fn with_law(params: &Params, law: SharedController) -> Result<Self, ModelError> {
        crate::controller::user_law_params(params)?;
        let mut m = Controlled::new(params, TorqueSource::DelayedPd)?;
        let lags = law.lags();
        let bad = |field: &str, value: f64, allowed: &str| {
            ModelError::Param(ParamError::OutOfRange {
                field: field.into(),
                value,
                allowed: allowed.into(),
            })
        };
        if lags.is_empty() {
            return Err(bad(
                "controller lags",
                0.0,
                "at least one lag: this law's torque is not a function of lagged states                  (a built-in distributed delay is simulated from the parameters' kernel)",
            ));
        }
        if lags.len() > MAX_LAGS {
            return Err(bad(
                "controller lags",
                lags.len() as f64,
                &format!("at most {MAX_LAGS}"),
            ));
        }
        for (k, &l) in lags.iter().enumerate() {
            if !(l.is_finite() && l >= 0.0) {
                return Err(bad(&format!("controller lag {k}"), l, "finite and >= 0"));
            }
            if k > 0 && l <= lags[k - 1] {
                return Err(bad(
                    &format!("controller lag {k}"),
                    l,
                    "lags ascending and distinct",
                ));
            }
            if k > 0
                && lags[k - 1] > 0.0
                && l - lags[k - 1] <= wobble_ode::DELAY_SEPARATION_RTOL * l
            {
                return Err(bad(
                    &format!("controller lag {k}"),
                    l,
                    "more than 1e-9 (relative) from the lag before it: the solver cannot                      tell two so close delays apart (make them equal)",
                ));
            }
        }
        let neutral: Vec<bool> = (0..lags.len()).map(|i| law.reads_rate(i)).collect();
        if lags[0] == 0.0 && neutral[0] {
            return Err(bad(
                "controller lag 0",
                0.0,
                "a law that reads σ without delay makes its torque's rate read σ̇(t) itself                  (an implicit equation, as the PD skater's (3.3.5)): give σ terms a delay > 0                  (φ terms may have delay 0)",
            ));
        }
        m.user = Some(Box::new(UserLaw { law, lags, neutral }));
        m.one_delay_pd = false;
        Ok(m)
    }

    /// The user law, if the model has one ([`Controlled::with_law`]).
    pub fn user_law(&self) -> Option<&SharedController> {
        self.user.as_ref().map(|u| &u.law)
    }

    /// The user law's torque m_c and rate ṁ_c from the state and the lag blocks (one per
    /// positive lag, in order; lag 0 reads `x`).
    fn user_torque(
        &self,
        u: &UserLaw,
        t: f64,
        x: &[f64],
        lag: Option<Lag<'_>>,
    ) -> Result<(f64, f64), ModelError> {
        let sensed = self.user_sensed(u, x, lag.map(|l| (l.x, Some(l.dx))))?;
        let (m, dm) = u
            .law
            .torque_and_rate(t, &sensed[..u.lags.len()])
            .map_err(ModelError::Law)
            .and_then(|r| {
                if r.0.is_finite() && r.1.is_finite() {
                    Ok(r)
                } else {
                    Err(ModelError::NotFinite {
                        what: format!(
                            "the controller's torque m_c = {} (rate {})",
                            crate::fmt::num(r.0),
                            crate::fmt::num(r.1)
                        ),
                        t,
                    })
                }
            })?;
        Ok((m, dm))
    }

    /// The states a user law senses: lag 0 from `x`, each positive lag from its block of
    /// `lag` (values, and derivatives where given and the lag is neutral; NaN otherwise).
    fn user_sensed(
        &self,
        u: &UserLaw,
        x: &[f64],
        lag: Option<(&[f64], Option<&[f64]>)>,
    ) -> Result<[Sensed; MAX_LAGS], ModelError> {
        let n = self.dim();
        let mut out = [Sensed {
            sigma: 0.0,
            phi: 0.0,
            sigma_dot: f64::NAN,
        }; MAX_LAGS];
        let mut block = 0;
        for (k, &l) in u.lags.iter().enumerate() {
            if l == 0.0 {
                out[k] = Sensed {
                    sigma: x[0],
                    phi: x[1],
                    sigma_dot: f64::NAN,
                };
                continue;
            }
            let (lx, ldx) = lag.ok_or(ModelError::MissingLag)?;
            let at = block * n;
            if lx.len() < at + 2 {
                return Err(ModelError::MissingLag);
            }
            out[k] = Sensed {
                sigma: lx[at],
                phi: lx[at + 1],
                sigma_dot: match ldx {
                    Some(d) if u.neutral[k] && d.len() > at => d[at],
                    _ => f64::NAN,
                },
            };
            block += 1;
        }
        Ok(out)
    }

    /// The user law's positive lags, the solver's delays.
    fn user_delays(u: &UserLaw) -> impl Iterator<Item = (f64, bool)> + '_ {
        u.lags
            .iter()
            .zip(&u.neutral)
            .filter(|(l, _)| **l > 0.0)
            .map(|(l, n)| (*l, *n))
    }

    /// The skater's control law ([`crate::controller`]).
    pub fn law(&self) -> &ControlLaw {
        &self.law
    }

    /// The delayed skater's law with a distributed delay: its extra states (the gamma
    /// chain, the window's torque μ); 0 otherwise.
    fn extra(&self) -> usize {
        match self.controller {
            TorqueSource::DelayedPd => self.law.extra_states(),
            _ => 0,
        }
    }

    /// The window's edges (τ − w/2, τ + w/2) as lags; the near one is `None` at w = 2τ,
    /// where the window starts at the present.
    fn window_lags(&self) -> Option<(Option<f64>, f64)> {
        match (&self.controller, self.law.delay) {
            (TorqueSource::DelayedPd, Delay::Window { tau, width }) => {
                let near = tau - 0.5 * width;
                Some(((near > 0.0).then_some(near), tau + 0.5 * width))
            }
            _ => None,
        }
    }

    /// The limited torque m_c and its rate ṁ_c of a distributed delay from the state (and
    /// for the window its lags), with the derivatives of the extra states written into
    /// `dx_extra` when given ([`crate::controller`]): the gamma chain
    /// ż₁ = (n/τ)(u − z₁), ż_i = (n/τ)(z_{i−1} − z_i), m = z_n; the window
    /// μ̇ = (u(t − τ + w/2) − u(t − τ − w/2))/w, m = μ; u = p dz(φ) + d σ.
    fn kernel_torque(
        &self,
        x: &[f64],
        lag: Option<Lag<'_>>,
        dx_extra: Option<&mut [f64]>,
    ) -> Result<(f64, f64), ModelError> {
        let law = &self.law;
        let (m, dm) = match law.delay {
            Delay::Gamma { tau, order } => {
                let k = order as f64 / tau;
                let z = &x[5..5 + order as usize];
                let u = law.input(x[1], x[0]);
                let rate = |i: usize| {
                    let prev = if i == 0 { u } else { z[i - 1] };
                    k * (prev - z[i])
                };
                if let Some(dz) = dx_extra {
                    for (i, d) in dz.iter_mut().enumerate() {
                        *d = rate(i);
                    }
                }
                (z[order as usize - 1], rate(order as usize - 1))
            }
            Delay::Window { width, .. } => {
                let lag = lag.ok_or(ModelError::MissingLag)?;
                let n = self.dim();
                let (near, far) = match self.window_lags() {
                    Some((Some(_), _)) if lag.x.len() >= 2 * n => (&lag.x[..n], &lag.x[n..2 * n]),
                    Some((None, _)) if lag.x.len() >= n => (x, &lag.x[..n]),
                    _ => return Err(ModelError::MissingLag),
                };
                let du = (law.input(near[1], near[0]) - law.input(far[1], far[0])) / width;
                if let Some(dz) = dx_extra {
                    dz[0] = du;
                }
                (x[5], du)
            }
            _ => return Err(ModelError::MissingLag),
        };
        Ok(law.limit(m, dm))
    }

    /// Set the distributed delay's states of `x0` (a run's state at t0) from the history
    /// `hist` (x(t), x′(t) for t ≤ t0) of a run that starts at t0: the gamma chain at rest
    /// with the history's input u(t0⁻) (exact for the straight-line and the constant
    /// history, which hold u constant; the chain's memory reaches past any finite history,
    /// so for another one its input is taken constant before t0), the window's torque
    /// μ(t0) = (1/w) ∫ u over the window [t0 − τ − w/2, t0 − τ + w/2] (8-point
    /// Gauss–Legendre, exact for the histories above). Other laws: nothing to set.
    pub fn start_kernel(
        &self,
        hist: impl Fn(f64, &mut [f64], &mut [f64]),
        t0: f64,
        x0: &mut [f64],
    ) {
        let n = self.dim();
        let (mut x, mut dx) = (vec![0.0; n], vec![0.0; n]);
        match (self.extra(), self.law.delay) {
            (0, _) => {}
            (_, Delay::Window { tau, width }) => {
                // Gauss–Legendre nodes and weights on [−1, 1]
                const NODES: [(f64, f64); 4] = [
                    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
                    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
                    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
                    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
                ];
                let centre = t0 - tau;
                let mut sum = 0.0;
                for (xi, wi) in NODES {
                    for s in [-xi, xi] {
                        hist(centre + 0.5 * width * s, &mut x, &mut dx);
                        sum += wi * self.law.input(x[1], x[0]);
                    }
                }
                x0[5] = 0.5 * sum;
            }
            (k, _) => {
                hist(t0, &mut x, &mut dx);
                let u = self.law.input(x[1], x[0]);
                x0[5..5 + k].fill(u);
            }
        }
    }

    /// The torque (3.4.1) through the law's limits from φ, σ at one lag and its rate from
    /// σ, σ′ there: m = sat(p dz(φ) + d σ), ṁ = sat′ · (p dz′(φ) σ + d σ′).
    #[inline]
    fn limited(&self, phi: f64, sigma_p: f64, sigma_d: f64, dsigma_d: f64) -> (f64, f64) {
        let law = &self.law;
        let (_, slope) = law.dead_zone(phi);
        let u = law.input(phi, sigma_d);
        let du = self.p * slope * sigma_p + self.d * dsigma_d;
        law.limit(u, du)
    }

    /// Whether the trucks are damped (c_t > 0) and β is a state (every controller but the
    /// rigid connection, where β = φ).
    pub fn board_is_state(&self) -> bool {
        self.eps > 0.0 && !matches!(self.controller, TorqueSource::Rigid)
    }

    /// The board's relaxation time ε = c_t/s_t \[s\] (0 without damping).
    pub fn board_time_constant(&self) -> f64 {
        self.eps
    }

    /// A stiffness estimate of the damped board: the rate |∂β̇/∂β| = S′(β)/ε \[1/s\] at
    /// tilt β (s_t S′(β)/c_t); `None` without damping. Small c_t makes it large (10⁴ 1/s
    /// at c_t = 0.01 N m s, s_t = 100 N m): an explicit method's step is bounded by
    /// about 3/rate.
    pub fn board_rate(&self, beta: f64) -> Option<f64> {
        self.board_is_state().then(|| {
            let s_prime = match self.c.spring {
                crate::params::SpringLaw::Sinh => beta.cosh(),
                crate::params::SpringLaw::Linear => 1.0,
            };
            s_prime / self.eps
        })
    }

    /// The tilt β with S(β) = m_c(t): the damped board in balance with the skater's
    /// torque at time t (its default initial tilt, S(β(0)) = M_c(0)/s_t).
    pub fn balanced_tilt(&self, t: f64, x: &[f64], lag: Option<Lag<'_>>) -> f64 {
        match self.m_c(t, x, lag) {
            Ok((m, _)) => self.c.spring.tilt(m),
            Err(_) => f64::NAN,
        }
    }

    /// The controller.
    pub fn torque_source(&self) -> &TorqueSource {
        &self.controller
    }

    /// F₀ and F₁ of σ̇ = F₀ + F₁ ν (3.1.18a) at skater tilt φ and control m_c, with the
    /// undamped board's tilt β = S⁻¹(m_c) (3.1.16).
    #[inline]
    fn f0_f1(&self, phi: f64, m_c: f64) -> (f64, f64, f64) {
        let beta = self.c.spring.tilt(m_c);
        self.f0_f1_at(phi, beta, m_c)
    }

    /// F₀ and F₁ of (3.1.18a) at skater tilt φ, board tilt β and control m_c (independent
    /// of each other on the damped board), and sin β (for [`planar`]).
    #[inline]
    fn f0_f1_at(&self, phi: f64, beta: f64, m_c: f64) -> (f64, f64, f64) {
        let c = &self.c;
        let (sb, cb) = super::sin_cos(beta);
        let (s, co) = super::sin_cos(phi);
        let av2 = c.alpha_V * c.alpha_V;
        let f0 = -av2 * c.theta_h * co * sb
            + 0.5 * av2 * c.theta_h * c.theta_h * 2.0 * s * co * sb * sb
            + c.alpha_g2 * s
            - c.alpha_st2 * m_c;
        let f1 = -c.alpha_V * c.theta_a * co * cb;
        (f0, f1, sb)
    }

    /// The dimensionless control torque m_c = M_c/s_t (3.1.14) and its rate (3.1.17)'s
    /// ṁ_c, for the explicit controllers; `None` for the PD controller, whose ṁ_c needs σ̇.
    /// With damped trucks the rigid connection transmits m_c = S(φ) + ε σ.
    #[inline]
    fn m_c(
        &self,
        t: f64,
        x: &[f64],
        lag: Option<Lag<'_>>,
    ) -> Result<(f64, Option<f64>), ModelError> {
        if self.one_delay_pd {
            return self.one_delay_torque(lag);
        }
        let (sigma, phi) = (x[0], x[1]);
        if let Some(u) = &self.user {
            let (m, dm) = self.user_torque(u, t, x, lag)?;
            return Ok((m, Some(dm)));
        }
        Ok(match &self.controller {
            TorqueSource::Rigid if self.eps > 0.0 => {
                // ṁ_c is not needed: β = φ and ν = σ exactly
                (self.c.spring.torque(phi) + self.eps * sigma, None)
            }
            TorqueSource::Rigid => {
                let m = self.c.spring.torque(phi);
                // ν = σ exactly; ṁ_c = S′(φ) σ
                let dm = match self.c.spring {
                    crate::params::SpringLaw::Sinh => phi.cosh() * sigma,
                    crate::params::SpringLaw::Linear => sigma,
                };
                (m, Some(dm))
            }
            TorqueSource::Pd => (self.p * phi + self.d * sigma, None),
            TorqueSource::DelayedPd if self.eps > 0.0 => {
                // retarded: ṁ_c (with σ̇(t − τ)) is not needed
                let lag = lag.ok_or(ModelError::MissingLag)?;
                (self.p * lag.x[1] + self.d * lag.x[0], None)
            }
            TorqueSource::DelayedPd if self.extra() > 0 => {
                let (m, dm) = self.kernel_torque(x, lag, None)?;
                (m, Some(dm))
            }
            TorqueSource::DelayedPd if !self.plain && self.delays.is_some() => {
                let lag = lag.ok_or(ModelError::MissingLag)?;
                let n = self.dim();
                if lag.x.len() < 2 * n || lag.dx.len() < 2 * n {
                    return Err(ModelError::MissingLag);
                }
                let (lp, ld, dld) = (&lag.x[..n], &lag.x[n..], &lag.dx[n..]);
                let (m, dm) = self.limited(lp[1], lp[0], ld[0], dld[0]);
                (m, Some(dm))
            }
            TorqueSource::DelayedPd if !self.plain => {
                let lag = lag.ok_or(ModelError::MissingLag)?;
                let (m, dm) = self.limited(lag.x[1], lag.x[0], lag.x[0], lag.dx[0]);
                (m, Some(dm))
            }
            TorqueSource::DelayedPd if self.delays.is_some() => {
                // separate delays: the lag holds x(t − τ_P), then x(t − τ_D); ṁ_c =
                // p σ(t − τ_P) + d σ̇(t − τ_D), the τ_D lag's derivative the neutral term
                let lag = lag.ok_or(ModelError::MissingLag)?;
                let n = self.dim();
                if lag.x.len() < 2 * n || lag.dx.len() < 2 * n {
                    return Err(ModelError::MissingLag);
                }
                let (lp, ld, dld) = (&lag.x[..n], &lag.x[n..], &lag.dx[n..]);
                (
                    self.p * lp[1] + self.d * ld[0],
                    Some(self.p * lp[0] + self.d * dld[0]),
                )
            }
            TorqueSource::DelayedPd => return self.one_delay_torque(lag),
            TorqueSource::Prescribed(f) => {
                let (mc, dmc) = f(t);
                if !mc.is_finite() || !dmc.is_finite() {
                    return Err(ModelError::NotFinite {
                        what: "the prescribed control torque".into(),
                        t,
                    });
                }
                (mc / self.c.s_t, Some(dmc / self.c.s_t))
            }
        })
    }

    /// m_c = p φ(t − τ) + d σ(t − τ) (3.4.1) and its rate p σ(t − τ) + d σ̇(t − τ), the
    /// neutral term.
    #[inline]
    fn one_delay_torque(&self, lag: Option<Lag<'_>>) -> Result<(f64, Option<f64>), ModelError> {
        let lag = lag.ok_or(ModelError::MissingLag)?;
        let (sig_t, phi_t, dsig_t) = (lag.x[0], lag.x[1], lag.dx[0]);
        Ok((
            self.p * phi_t + self.d * sig_t,
            Some(self.p * sig_t + self.d * dsig_t),
        ))
    }

    /// B(φ, σ) of (3.3.6), the coefficient of σ̇ in the PD skater's implicit equation.
    pub fn pd_b(&self, phi: f64, sigma: f64) -> f64 {
        let m = self.p * phi + self.d * sigma;
        let (_, f1, _) = self.f0_f1(phi, m);
        1.0 - f1 * self.c.spring.tilt_derivative(m) * self.d
    }
}

impl EquationsOfMotion for Controlled {
    fn kind(&self) -> ModelKind {
        match self.controller {
            TorqueSource::Rigid | TorqueSource::Prescribed(_) => ModelKind::Rigid,
            TorqueSource::Pd => ModelKind::Pd,
            TorqueSource::DelayedPd => ModelKind::DelayedPd,
        }
    }

    fn delay(&self) -> f64 {
        if let Some(u) = &self.user {
            return u.lags.last().copied().unwrap_or(0.0);
        }
        if let Some((_, far)) = self.window_lags() {
            return far;
        }
        if self.extra() > 0 {
            return 0.0; // the gamma chain: an ODE
        }
        match (&self.controller, self.delays) {
            (TorqueSource::DelayedPd, Some((tp, td))) => tp.max(td),
            (TorqueSource::DelayedPd, None) => self.tau,
            _ => 0.0,
        }
    }

    fn separate_delays(&self) -> Option<(f64, f64)> {
        self.delays
    }

    fn several_delays(&self) -> Option<SeveralDelays> {
        if let Some(u) = &self.user {
            // one positive lag: the one-delay neutral solver, as (3.4.3)
            let (d, n): (Vec<f64>, Vec<bool>) = Self::user_delays(u).unzip();
            return (d.len() > 1).then(|| SeveralDelays::new(&d, &n));
        }
        if let Some((near, far)) = self.window_lags() {
            return Some(match near {
                Some(near) => SeveralDelays::new(&[near, far], &[false, false]),
                None => SeveralDelays::new(&[far], &[false]),
            });
        }
        self.delays
            .map(|(tp, td)| SeveralDelays::new(&[tp, td], &[false, true]))
    }

    fn stiffness_rate(&self) -> f64 {
        self.board_rate(0.0).unwrap_or(0.0)
    }

    /// The delayed skater's torque reads σ, φ (and σ′) at t − τ: the first two components.
    fn lag_components(&self) -> usize {
        match self.controller {
            TorqueSource::DelayedPd => 2,
            _ => self.dim(),
        }
    }

    fn dim(&self) -> usize {
        if self.board_is_state() {
            6
        } else {
            5 + self.extra()
        }
    }

    fn state_names(&self) -> &'static [&'static str] {
        if self.window_lags().is_some() {
            &super::WINDOW_STATE_NAMES
        } else if self.extra() > 0 {
            &super::GAMMA_STATE_NAMES[..5 + self.extra()]
        } else if self.board_is_state() {
            &super::DAMPED_STATE_NAMES
        } else {
            self.kind().state_names()
        }
    }

    #[inline]
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        lag: Option<Lag<'_>>,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        let (sigma, phi, psi) = (x[0], x[1], x[4]);
        let (m, dm) = self.m_c(t, x, lag)?;
        if self.eps > 0.0 {
            // the damped board: M_c = s_t S(β) + c_t β̇, so ν = (m_c − S(β))/ε
            let (beta, nu) = if self.board_is_state() {
                let beta = x[5];
                (beta, (m - self.c.spring.torque(beta)) / self.eps)
            } else {
                (phi, sigma) // rigid: β = φ
            };
            let (f0, f1, sb) = self.f0_f1_at(phi, beta, m);
            dx[0] = f0 + f1 * nu;
            dx[1] = sigma;
            planar(&self.c, sb, psi, dx);
            if self.board_is_state() {
                dx[5] = nu;
            }
            return Ok(());
        }
        if self.extra() > 0 {
            self.kernel_torque(x, lag, Some(&mut dx[5..]))?;
        }
        let (f0, f1, sb) = self.f0_f1(phi, m);
        let dtilt = self.c.spring.tilt_derivative(m);
        dx[0] = match dm {
            // ν = dβ/dm · ṁ_c
            Some(dm) => f0 + f1 * dtilt * dm,
            // PD (3.3.5a): σ̇ = A_σ/B with ν = dβ/dm (p σ + d σ̇)
            None => {
                let b = 1.0 - f1 * dtilt * self.d;
                if b.abs() < 1e-12 {
                    return Err(ModelError::SingularPd {
                        phi,
                        sigma,
                        b,
                        d_tilde: self.c.alpha_V * self.c.theta_a * self.d,
                    });
                }
                (f0 + f1 * dtilt * self.p * sigma) / b
            }
        };
        dx[1] = sigma;
        planar(&self.c, sb, psi, dx);
        Ok(())
    }

    fn outputs(&self, t: f64, x: &[f64], lag: Option<Lag<'_>>) -> Outputs {
        let m = self.m_c(t, x, lag).map(|(m, _)| m).unwrap_or(f64::NAN);
        let beta = if self.board_is_state() {
            x[5]
        } else if self.eps > 0.0 {
            x[1] // rigid: β = φ
        } else {
            self.c.spring.tilt(m)
        };
        Outputs {
            beta,
            m_c: self.c.s_t * m,
        }
    }

    /// The parameters' initial conditions; on the damped board β(0) is `initial.beta`, or
    /// when not given the board in balance with the torque at t = 0 from the state alone
    /// (PD, prescribed). For the delayed skater the torque at 0 comes from the history
    /// (φ, σ at −τ), which the simulation supplies ([`crate::simulate::SimProblem`]).
    fn initial_state(&self, p: &Params) -> Vec<f64> {
        let i = &p.initial;
        let mut x = vec![i.sigma, i.phi, i.X, i.Y, i.psi];
        // the distributed delay's states start at rest with the straight-line history's
        // torque, 0 (SimProblem::solve sets them from any other history)
        x.resize(5 + self.extra(), 0.0);
        if self.board_is_state() {
            let beta = match (i.beta, &self.controller) {
                (Some(b), _) => b,
                (None, TorqueSource::DelayedPd) => 0.0, // straight-line history: M_c(0) = 0
                (None, _) => self.balanced_tilt(0.0, &x, None),
            };
            x.push(beta);
        }
        x
    }

    fn states_jump(&self) -> bool {
        matches!(self.controller, TorqueSource::DelayedPd)
    }

    /// At rest the damper is idle (β̇ = 0), so the board's balance M_c = s_t S(β) + c_t β̇
    /// is the undamped one, β = S⁻¹(m_c) (3.1.16), with m_c the skater's torque at the
    /// constant state (p φ for PD and delayed PD, S(φ) for the rigid connection, where
    /// β = φ anyway).
    fn rest_state(&self, phi: f64, x: &mut [f64]) {
        x.fill(0.0);
        x[1] = phi;
        if self.extra() > 0 {
            // the filter at rest with its input: every z_i (or μ) equal to u = p dz(φ)
            let u = self.law.input(phi, 0.0);
            x[5..].fill(u);
        }
        if self.board_is_state() {
            let lag = Lag {
                x: &*x,
                dx: &[0.0; super::MAX_DIM][..x.len()],
            };
            let m = self
                .m_c(0.0, x, Some(lag))
                .map(|(m, _)| m)
                .unwrap_or(f64::NAN);
            x[5] = self.c.spring.tilt(m);
        }
    }

    /// A user law's jump ([`Controlled::with_law`]): 𝒟 = σ + α_V θ_a cos φ sin β continuous
    /// with β = S⁻¹(m_c) of the law's torque at the lag's left and right limits; the others
    /// as [`EquationsOfMotion::jump`].
    fn jump_at(
        &self,
        t: f64,
        x_left: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) {
        let Some(u) = &self.user else {
            return self.jump(x_left, lag_left, lag_right, x_right);
        };
        x_right.copy_from_slice(x_left);
        let tilt = |l: &[f64]| -> f64 {
            let m = self
                .user_sensed(u, x_left, Some((l, None)))
                .ok()
                .and_then(|s| u.law.torque(t, &s[..u.lags.len()]).ok())
                .unwrap_or(f64::NAN);
            super::sin_cos(self.c.spring.tilt(m)).0
        };
        let (sb_l, sb_r) = (tilt(lag_left), tilt(lag_right));
        if sb_l.is_finite() && sb_r.is_finite() {
            x_right[0] +=
                self.c.alpha_V * self.c.theta_a * super::sin_cos(x_left[1]).1 * (sb_l - sb_r);
        }
    }

    /// 𝒟 = σ + α_V θ_a cos φ sin β continuous across a breakpoint (φ, X, Y, ψ are):
    /// σ(t⁺) = σ(t⁻) + α_V θ_a cos φ (sin β(t⁻) − sin β(t⁺)), β = S⁻¹(p φ(t−τ) + d σ(t−τ)).
    fn jump(&self, x_left: &[f64], lag_left: &[f64], lag_right: &[f64], x_right: &mut [f64]) {
        x_right.copy_from_slice(x_left);
        if self.extra() > 0 {
            // a distributed delay: retarded, the one solution is continuous
            return;
        }
        if !self.plain && self.eps == 0.0 {
            // limits: β = S⁻¹(m_c) of the limited torque, m_c = sat(p dz(φ) + d σ)
            let n = self.dim();
            let off = if self.delays.is_some() { n } else { 0 };
            let tilt = |l: &[f64]| {
                let u = self.law.input(l[1], l[off]);
                super::sin_cos(self.c.spring.tilt(self.law.limit(u, 0.0).0)).0
            };
            let (sb_l, sb_r) = (tilt(lag_left), tilt(lag_right));
            x_right[0] +=
                self.c.alpha_V * self.c.theta_a * super::sin_cos(x_left[1]).1 * (sb_l - sb_r);
            return;
        }
        // with damped trucks (c_t > 0) β is a state and the equation retarded: its one
        // solution is continuous, Hale's jump map the identity
        if let (true, Some(_)) = (self.states_jump() && self.eps == 0.0, self.delays) {
            // separate delays: β = S⁻¹(p φ(t − τ_P) + d σ(t − τ_D)), lags in blocks of dim;
            // φ(t − τ_P) is continuous, σ(t − τ_D) jumps at the neutral lag's breakpoints
            let n = self.dim();
            let tilt =
                |l: &[f64]| super::sin_cos(self.c.spring.tilt(self.p * l[1] + self.d * l[n])).0;
            let (sb_l, sb_r) = (tilt(lag_left), tilt(lag_right));
            x_right[0] +=
                self.c.alpha_V * self.c.theta_a * super::sin_cos(x_left[1]).1 * (sb_l - sb_r);
            return;
        }
        if self.states_jump() && self.eps == 0.0 {
            let tilt =
                |l: &[f64]| super::sin_cos(self.c.spring.tilt(self.p * l[1] + self.d * l[0])).0;
            let (sb_l, sb_r) = (tilt(lag_left), tilt(lag_right));
            x_right[0] +=
                self.c.alpha_V * self.c.theta_a * super::sin_cos(x_left[1]).1 * (sb_l - sb_r);
        }
    }
}
