//! The skater under random disturbance (issue 17): a torque disturbance on the σ equation,
//! white or coloured, integrated by the stochastic schemes of [`wobble_ode::sde`].
//!
//! # Model
//!
//! Every model's σ equation gets an additive disturbance,
//! `σ′ = f(…) + q ξ(t)` with ξ unit white noise (E[ξ(t)ξ(s)] = δ(t − s)) and intensity
//! `q` [rad s^-3/2], or `σ′ = f(…) + η(t)` with η an Ornstein–Uhlenbeck process of
//! correlation time τ_n, `τ_n η′ = −η + q ξ` (spectrum q²/(1 + ω²τ_n²): white of intensity q
//! as τ_n → 0; stationary variance q²/(2τ_n), from which η(0) is drawn).
//!
//! # The delayed skater in difference-operator form
//!
//! In (3.4.3) the skater's torque enters σ′ through ν = β̇ (3.1.17), and with the delayed
//! PD law (3.4.1) β = S⁻¹(m_c), m_c = p φ(t−τ) + d σ(t−τ), so ν contains σ′(t−τ): a neutral
//! equation. With F₁ = −α_V θ_a cos φ cos β of (3.1.18a),
//!
//! ```text
//! F₁ β̇ = −α_V θ_a cos φ (sin β)′ = −α_V θ_a [ (cos φ sin β)′ + σ sin φ sin β ],
//! ```
//!
//! so the neutral term is an exact derivative, and with the difference operator
//!
//! ```text
//! z = 𝒟(x(t), x(t−τ)) = σ + α_V θ_a cos φ sin β,   β = S⁻¹(p φ(t−τ) + d σ(t−τ)),
//! z′ = F₀(φ, β, m_c) − α_V θ_a σ sin φ sin β + q ξ,       φ′ = σ,
//! ```
//!
//! (X, Y, ψ unchanged) — no derivative of anything at t − τ is left, and the noise drives
//! z, never σ′(t−τ). Linearised, z = σ + d̃ σ(t−τ) + α_V θ_a p φ(t−τ), d̃ = α_V θ_a d (3.4.14):
//! the familiar operator 1 + d̃ e^{−λτ}. The drift is computed from the model's own
//! right-hand side ([`crate::model::EquationsOfMotion::rhs`]) with σ′(t−τ) set to 0, plus
//! the term `α_V θ_a cos φ cos β S⁻¹′(m_c) p σ(t−τ)` that cancels the rest of F₁β̇, so the
//! drift uses the very closed forms the deterministic simulation uses.
//!
//! # Separate delays (issue 27)
//!
//! With m_c = p φ(t−τ_P) + d σ(t−τ_D) the neutral term of σ′ is d σ′(t−τ_D) inside
//! ṁ_c = p σ(t−τ_P) + d σ′(t−τ_D): the neutral lag is τ_D. The identity above used nothing
//! of m_c but that β = S⁻¹(m_c) is a function of t through lagged states only, so
//!
//! ```text
//! z = σ + α_V θ_a cos φ sin β,   β = S⁻¹(p φ(t−τ_P) + d σ(t−τ_D)),
//! z′ = F₀(φ, β, m_c) − α_V θ_a σ sin φ sin β + q ξ
//! ```
//!
//! holds unchanged: every σ′ at a lag is inside (sin β)′ and is removed, and the drift gains
//! nothing — the p σ(t−τ_P) of ṁ_c enters only through (p φ(t−τ_P))′, also inside (sin β)′.
//! The drift is computed as for one delay: the model's right-hand side with σ′(t−τ_D) = 0
//! (F₀ + F₁ S⁻¹′(m_c) p σ(t−τ_P)), plus α_V θ_a cos φ cos β S⁻¹′(m_c) p σ(t−τ_P), which
//! cancels the rest of F₁β̇ — so σ(t−τ_P) cancels (to rounding) and only φ(t−τ_P) and
//! σ(t−τ_D) matter. The neutral lag τ_D is put on the grid (h = τ_D/⌈τ_D/dt⌉, shortened to
//! at most τ_P, [`wobble_ode::sde::grid_step_lags`]); x(t−τ_P) comes by linear
//! interpolation of the stored grid ([`wobble_ode::sde`], none when τ_P/h is an integer
//! to 1e-9). φ is C¹ along a path (φ′ = σ, itself Hölder-½ under the noise), so linear
//! interpolation errs by O(h²) without noise and O(h^{3/2}) with it: within Heun's
//! deterministic order 2 and strong order 1 (a higher order would gain nothing; `tests/all/
//! noise_two_lags.rs` measures both). The σ(t−τ_P) read through the same interpolation is
//! only Hölder-½, but it cancels. With τ_P = τ_D the interpolation is none and the
//! arithmetic that of one delay: the same numbers, bit for bit.
//!
//! # The window kernel
//!
//! The window's torque is the state μ = (1/w) ∫ u over [t − τ − w/2, t − τ + w/2] with
//! u = p dz(φ) + d σ, μ′ = (u(t−τ+w/2) − u(t−τ−w/2))/w, and m_c = sat(μ) ([`crate::controller`]):
//! a retarded equation with the two lags τ ∓ w/2, whose μ′ reads σ at both. Because
//! σ = φ′, the d-part of μ is an exact difference, (d/w) ∫ σ = (d/w)(φ(t−τ+w/2) − φ(t−τ−w/2)),
//! so with
//!
//! ```text
//! y_μ = μ − (d/w)(φ(t−τ+w/2) − φ(t−τ−w/2)),   y_μ′ = (p/w)(dz(φ(t−τ+w/2)) − dz(φ(t−τ−w/2))),
//! z   = σ + α_V θ_a cos φ sin β,   β = S⁻¹(sat(μ)),   z′ = F₀ − α_V θ_a σ sin φ sin β + q ξ
//! ```
//!
//! (the identity for z holds for any β = S⁻¹(m_c(t)) with m_c differentiable along the
//! path) the drift reads φ only at the lags — never σ, whose interpolation would cost the
//! order — and μ, σ are explicit in y_μ, z and the lagged φ. The far lag τ + w/2 is on the
//! grid, the near one τ − w/2 interpolated (at w = 2τ it is the present, φ(t) itself). The
//! drift is the model's right-hand side with σ = 0 at the lags (its μ′ is then y_μ′, less
//! (d/w) σ(t) at w = 2τ), with z′ made as above from the rate of sat(μ) it used. As for one
//! delay, the transform integrates the history's torque exactly when φ′ = σ on it (the
//! straight-line history).
//!
//! # Linear response
//!
//! Linearised about straight-line motion, (3.4.3) with the disturbance reads
//! D(d/dt) φ = q ξ with D(λ) = λ² − α_g² + (c λ² + b λ + k) e^{−λτ} the characteristic
//! function (3.4.8) ([`crate::linear::delayed_coefficients`]): the transfer function from
//! the σ′ forcing to φ is H(iω) = 1/D(iω), to σ it is iω/D(iω), and the stationary
//! variances are `var φ = q²/2π ∫ |H(iω)|² S(ω) dω` with S = 1 (white) or 1/(1 + ω²τ_n²)
//! (coloured) — [`linear_variance`], by Gauss–Legendre quadrature. With separate delays D
//! is the two-delay function of [`crate::linear::two_delays`], with the window the
//! retarded one of [`crate::linear::distributed`], D = λ² − α_g² + (s + aλ) C(λ).

mod ensemble;
mod map;

pub use ensemble::{
    ensemble, ensemble_runs, run_one, summarize, wilson, Ensemble, EnsembleOptions, Proportion,
    RunSummary, Stationary, Survival, DEFAULT_MAX_STEPS, DEFAULT_STEP,
};
pub use map::{fall_map, fall_map_cells, FallCell, FallMap, FallMapOptions};

use crate::controller::{ControlLaw, Delay, Sensed, SharedController};
use crate::error::ModelError;
use crate::groups::Groups;
use crate::model::{AnyModel, EquationsOfMotion, Lag, ModelKind};
use crate::params::{Params, SpringLaw};
use crate::simulate::HistoryKind;
use num_complex::Complex64;
use serde::Serialize;
use wobble_ode::{RhsError, StochasticSystem};

/// The disturbance torque on the σ equation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Disturbance {
    /// Intensity q [rad s^-3/2], ≥ 0.
    pub q: f64,
    /// Correlation time τ_n \[s\] of the Ornstein–Uhlenbeck disturbance; 0: white noise.
    pub tau_noise: f64,
}

impl Disturbance {
    /// White noise of intensity `q`.
    pub fn white(q: f64) -> Self {
        Disturbance { q, tau_noise: 0.0 }
    }
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), NoiseError> {
        if !(self.q.is_finite() && self.q >= 0.0) {
            return Err(NoiseError::bad(
                "noise",
                self.q,
                "the intensity q must be a finite number ≥ 0 rad s^-3/2",
            ));
        }
        if !(self.tau_noise.is_finite() && self.tau_noise >= 0.0) {
            return Err(NoiseError::bad(
                "noise_tau",
                self.tau_noise,
                "the correlation time must be a finite number ≥ 0 s (0: white noise)",
            ));
        }
        Ok(())
    }
    /// Whether the noise is coloured (an OU state is added).
    pub fn is_coloured(&self) -> bool {
        self.tau_noise > 0.0
    }
}

/// Why an ensemble or a map could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NoiseError {
    /// A setting out of range.
    #[error("{field} = {}: {allowed}", wobble_fmt::value(value))]
    InvalidOption {
        /// The setting.
        field: &'static str,
        /// Its value, formatted.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The parameters at a map point are invalid.
    #[error(transparent)]
    Param(#[from] crate::error::ParamError),
    /// The model cannot be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The integrator refused the problem.
    #[error("integration failed: {0}")]
    Solver(#[from] wobble_ode::Error),
    /// A map axis is not usable.
    #[error(transparent)]
    Axis(#[from] crate::sweep::SweepError),
    /// The parameters at a map point are invalid: which point, and why.
    #[error(transparent)]
    Point(#[from] crate::grid::PointError),
}

impl From<crate::executor::ExecError> for NoiseError {
    /// The executor's refusal (the thread pool) is a bad `threads` setting.
    fn from(e: crate::executor::ExecError) -> Self {
        NoiseError::InvalidOption {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

impl From<crate::options::OptionError> for NoiseError {
    fn from(e: crate::options::OptionError) -> Self {
        NoiseError::InvalidOption {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        }
    }
}

impl NoiseError {
    pub(crate) fn bad(field: &'static str, value: impl ToString, allowed: &str) -> Self {
        NoiseError::InvalidOption {
            field,
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

/// How the integrator's lag blocks (block 0 the grid lag, then
/// [`StochasticSystem::other_lags`]) make the model's lag.
#[derive(Debug, Clone, Copy)]
enum Layout {
    /// One lag τ (3.4.1), or a user law of one lag: the model's lag is block 0.
    One,
    /// Separate delays: block 0 is x(t − τ_D) (the neutral lag, on the grid), block 1
    /// x(t − τ_P); the model's lag is [x(t − τ_P), x(t − τ_D)].
    Separate,
    /// The window (module docs): block 0 is x(t − τ − w/2) (on the grid), block 1
    /// x(t − τ + w/2) when `near` (τ > w/2; else the near edge is the present); the model's
    /// lag [near, far] or [far]. `d_w` = d/w; `law` gives the rate of the limited torque.
    Window {
        near: bool,
        d_w: f64,
        law: ControlLaw,
    },
}

/// The grid lag, the further lags and the layout of the delayed skater at `p` with the
/// parameters' law (module docs); `None` when the runs have no lag (every other model, the
/// delayed skater without delay, the gamma kernel's ODE).
fn lags_of(kind: ModelKind, p: &Params) -> Option<(Layout, f64, Vec<f64>)> {
    if !kind.is_delayed() || !kind.effective(p).is_delayed() {
        return None;
    }
    let law = p.control_law().ok()?;
    match law.delay {
        Delay::Fixed { tau } => (tau > 0.0).then(|| (Layout::One, tau, vec![])),
        Delay::Separate { tau_p, tau_d } => Some((Layout::Separate, tau_d, vec![tau_p])),
        Delay::Window { tau, width } => {
            // the model's window_lags: the near edge a lag when τ − w/2 > 0
            let near = tau - 0.5 * width;
            Some((
                Layout::Window {
                    near: near > 0.0,
                    d_w: law.d / width,
                    law,
                },
                tau + 0.5 * width,
                if near > 0.0 { vec![near] } else { vec![] },
            ))
        }
        Delay::Gamma { .. } => None,
    }
}

/// The grid lag and the further lags of the runs at `p` ([`lags_of`]): (0, none) without.
pub(crate) fn grid_lags(kind: ModelKind, p: &Params) -> (f64, Vec<f64>) {
    lags_of(kind, p).map_or((0.0, vec![]), |(_, t, o)| (t, o))
}

/// The neutral part of the delayed skater: what the difference operator needs.
#[derive(Debug, Clone)]
struct NeutralPart {
    /// How the lag blocks make the model's lag.
    layout: Layout,
    /// α_V θ_a.
    av_ta: f64,
    /// p = P/s_t (3.3.3).
    p: f64,
    /// s_t, to turn M_c back into m_c.
    s_t: f64,
    spring: SpringLaw,
    /// The skater's law when it has limits (M_max, φ₀): the rate of the limited torque
    /// then has the saturation's and the dead zone's slopes; `None`: the law of (3.4.1).
    limited: Option<ControlLaw>,
    /// A user law of one lag ([`NoisySkater::with_law`]): the drift's cancelling term then
    /// takes the law's own rate ṁ_c with σ̇(t − τ) = 0.
    law: Option<SharedController>,
}

/// A model of the thesis with the disturbance, as a [`StochasticSystem`]: state
/// (model state…, η) with η present only for coloured noise. For the delayed skater
/// (τ > 0) the integrated quantity is z of the module documentation instead of σ; the
/// delayed skater at τ = 0 is the PD skater, as in [`crate::simulate`].
#[derive(Debug, Clone)]
pub struct NoisySkater {
    model: AnyModel,
    kind: ModelKind,
    n_model: usize,
    isig: usize,
    iphi: usize,
    neutral: Option<NeutralPart>,
    disturbance: Disturbance,
    /// The grid lag (τ, τ_D, or the window's τ + w/2); 0: no lag.
    tau: f64,
    /// The further lags, read by interpolation (τ_P, the window's τ − w/2).
    others: Vec<f64>,
}

const ZERO_LAG_DX: [f64; 2 * crate::model::MAX_DIM] = [0.0; 2 * crate::model::MAX_DIM];

impl NoisySkater {
    /// The model `kind` at validated parameters with the disturbance.
    pub fn new(kind: ModelKind, p: &Params, disturbance: Disturbance) -> Result<Self, NoiseError> {
        disturbance.validate()?;
        crate::capability::require(crate::capability::Analysis::Ensemble, kind, p)
            .map_err(crate::error::ParamError::from)?;
        // the delayed skater without any delay is the PD skater (ModelKind::effective)
        let model = if kind.is_delayed() && !kind.effective(p).is_delayed() {
            ModelKind::Pd.build(p)?
        } else {
            kind.build(p)?
        };
        // the gamma kernel's skater is an ODE (its chain of lags, no delay): no lag, no
        // difference operator
        let lags = lags_of(kind, p).filter(|_| model.delay() > 0.0);
        let delayed = lags.is_some();
        let (iphi, isig) = match kind {
            ModelKind::SelfBalancing => (2, 1),
            _ => (1, 0),
        };
        let limited = match p.has_limits() {
            true => Some(p.control_law()?),
            false => None,
        };
        let (layout, tau, others) = lags.unwrap_or((Layout::One, 0.0, vec![]));
        let neutral = delayed.then(|| {
            let g = Groups::new(p);
            NeutralPart {
                layout,
                av_ta: g.alpha_V * g.theta_a,
                p: p.P / p.s_t,
                s_t: p.s_t,
                spring: p.spring,
                limited,
                law: None,
            }
        });
        Ok(NoisySkater {
            n_model: model.dim(),
            model,
            kind,
            isig,
            iphi,
            neutral,
            disturbance,
            tau,
            others,
        })
    }

    /// The delayed skater at validated parameters `p` with the user law `law` in place of
    /// the parameters' PD law ([`crate::model::Controlled::with_law`]), with the
    /// disturbance. The difference operator of the module docs holds for any law of one lag
    /// τ > 0: z = σ + α_V θ_a cos φ sin β with β = S⁻¹(m_c) a function of the lagged state
    /// only, and z′ = F₀ − α_V θ_a σ sin φ sin β exactly; the drift cancels the rest of the
    /// model's F₁ β̇ (its ṁ_c with σ̇(t − τ) = 0) with the law's own rate.
    ///
    /// ## Errors
    /// One line: what [`crate::capability::require_user_law`] and
    /// [`crate::model::Controlled::with_law`] refuse; a law of other than one lag > 0 (the
    /// runs step a grid on which the lag is a grid point, and the difference operator is
    /// that of one delay).
    pub fn with_law(
        p: &Params,
        law: SharedController,
        disturbance: Disturbance,
    ) -> Result<Self, NoiseError> {
        disturbance.validate()?;
        let kind = ModelKind::DelayedPd;
        crate::capability::require_user_law(crate::capability::Analysis::Ensemble, kind, p)
            .map_err(crate::error::ParamError::from)?;
        let tau = one_lag(&*law)?;
        let model = AnyModel::Controlled(crate::model::Controlled::with_law(p, law.clone())?);
        let g = Groups::new(p);
        Ok(NoisySkater {
            n_model: model.dim(),
            model,
            kind,
            isig: 0,
            iphi: 1,
            neutral: Some(NeutralPart {
                layout: Layout::One,
                av_ta: g.alpha_V * g.theta_a,
                p: f64::NAN,
                s_t: p.s_t,
                spring: p.spring,
                limited: None,
                law: Some(law),
            }),
            disturbance,
            tau,
            others: vec![],
        })
    }

    /// The model.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }
    /// Index of φ in the state.
    pub fn phi_index(&self) -> usize {
        self.iphi
    }
    /// Index of σ in the state.
    pub fn sigma_index(&self) -> usize {
        self.isig
    }
    /// Index of the OU disturbance η, for coloured noise.
    pub fn eta_index(&self) -> Option<usize> {
        self.disturbance.is_coloured().then_some(self.n_model)
    }

    /// The initial state: the parameters' initial conditions, and η(0) = `eta0`.
    pub fn initial_state(&self, p: &Params, eta0: f64) -> Vec<f64> {
        let mut x = self.model.initial_state(p);
        if self.disturbance.is_coloured() {
            x.push(eta0);
        }
        x
    }

    /// The state a run starts from: [`NoisySkater::initial_state`] with a distributed
    /// delay's states set from the history `kind` as [`crate::simulate::simulate`] sets
    /// them ([`crate::model::Controlled::start_kernel`]: the gamma chain at rest with the
    /// history's torque, the window's μ(0) its mean over the window; both 0 for the
    /// straight-line history, whose torque is 0).
    pub fn start(&self, p: &Params, kind: HistoryKind, eta0: f64) -> Vec<f64> {
        let mut x = self.initial_state(p, eta0);
        if let AnyModel::Controlled(c) = &self.model {
            let hist = self.history(p, kind);
            let (n, dim) = (self.n_model, self.dim());
            c.start_kernel(
                |t, xs: &mut [f64], dx: &mut [f64]| {
                    let mut full = vec![0.0; dim];
                    hist(t, &mut full);
                    xs.copy_from_slice(&full[..n]);
                    dx.fill(0.0);
                },
                0.0,
                &mut x[..n],
            );
        }
        x
    }

    /// The history on [−τ, 0] (delayed skater), as [`crate::simulate::simulate`] uses it.
    pub fn history(&self, p: &Params, kind: HistoryKind) -> impl Fn(f64, &mut [f64]) + Sync {
        let x0 = self.initial_state(p, 0.0);
        let v = p.V;
        move |t: f64, x: &mut [f64]| match kind {
            HistoryKind::StraightLine => {
                x.iter_mut().for_each(|c| *c = 0.0);
                if x.len() >= 5 {
                    x[2] = x0[2] + v * t;
                    x[3] = x0[3];
                    x[4] = x0[4];
                }
            }
            HistoryKind::Constant => x.copy_from_slice(&x0),
        }
    }

    /// The model's lag from the integrator's blocks ([`Layout`]), into `buf` where the
    /// blocks must be reordered; σ at the lags set to 0 when `zero_sigma` (the window's
    /// drift, module docs).
    #[inline]
    fn model_lag<'b>(
        &self,
        layout: Layout,
        x_tau: &'b [f64],
        buf: &'b mut [f64; 2 * crate::model::MAX_DIM],
        zero_sigma: bool,
    ) -> &'b [f64] {
        let (n, w) = (self.n_model, self.dim());
        match layout {
            Layout::One => &x_tau[..n],
            Layout::Separate | Layout::Window { near: true, .. } => {
                buf[..n].copy_from_slice(&x_tau[w..w + n]);
                buf[n..2 * n].copy_from_slice(&x_tau[..n]);
                if zero_sigma {
                    buf[0] = 0.0;
                    buf[n] = 0.0;
                }
                &buf[..2 * n]
            }
            Layout::Window { near: false, .. } => {
                buf[..n].copy_from_slice(&x_tau[..n]);
                if zero_sigma {
                    buf[0] = 0.0;
                }
                &buf[..n]
            }
        }
    }

    /// sin β and (for the drift) cos β · S⁻¹′(m_c) · k with β the board tilt and k the
    /// coefficient of σ(t−τ) (σ(t−τ_P) with separate delays) in the torque's rate: p for the
    /// law (3.4.1), sat′(u) · p · dz′(φ(t−τ_P)) with limits (the saturation's slope at the
    /// unlimited u = p dz(φ(t−τ_P)) + d σ(t−τ_D) and the dead zone's; [`ControlLaw::limit`]
    /// is linear in the rate, so k is the limited rate of a unit p dz′); 1 for the window
    /// and a user law, whose rate the drift takes. β is a function of the lags only, but
    /// for the window of the state μ = x\[5\] (module docs), which `x` must hold.
    #[inline]
    fn tilt_at_lag(&self, np: &NeutralPart, t: f64, x: &[f64], x_tau: &[f64]) -> (f64, f64) {
        let n = self.n_model;
        // (the one-delay runs read block 0 in place: no buffer to fill)
        let mut buf;
        let l = match np.layout {
            Layout::One => &x_tau[..n],
            layout => {
                buf = [0.0; 2 * crate::model::MAX_DIM];
                self.model_lag(layout, x_tau, &mut buf, false)
            }
        };
        let lag = Lag {
            x: l,
            dx: &ZERO_LAG_DX[..l.len()],
        };
        // a user law's torque may depend on t; the built-in one does not
        let t = if np.law.is_some() { t } else { 0.0 };
        let out = self.model.outputs(t, &x[..n], Some(lag));
        let (sb, cb) = crate::model::sin_cos(out.beta);
        let k = match (&np.layout, &np.limited) {
            (Layout::Window { .. }, _) => 1.0,
            // a user law's rate is taken in the drift, at its time
            (_, None) if np.law.is_some() => 1.0,
            (_, None) => np.p,
            (layout, Some(law)) => {
                // φ at τ_P (block 1 with separate delays), σ at τ_D (block 0)
                let phi = match layout {
                    Layout::Separate => x_tau[self.dim() + 1],
                    _ => x_tau[1],
                };
                let u = law.input(phi, x_tau[0]);
                law.limit(u, law.p * law.dead_zone(phi).1).1
            }
        };
        (sb, cb * np.spring.tilt_derivative(out.m_c / np.s_t) * k)
    }

    /// The window's φ(t − τ + w/2) − φ(t − τ − w/2) (the near edge φ(t) itself when `near`
    /// is false), from the lag blocks and the current φ.
    #[inline]
    fn window_phi_span(&self, near: bool, phi: f64, x_tau: &[f64]) -> f64 {
        let phi_near = if near { x_tau[self.dim() + 1] } else { phi };
        phi_near - x_tau[1]
    }
}

impl NoisySkater {
    fn difference_with(
        &self,
        x: &[f64],
        x_tau: &[f64],
        lag: impl Fn(&[f64]) -> (f64, f64),
        y: &mut [f64],
    ) {
        y.copy_from_slice(x);
        if let Some(np) = &self.neutral {
            if let Layout::Window { near, d_w, .. } = np.layout {
                y[5] = x[5] - d_w * self.window_phi_span(near, x[1], x_tau);
            }
            let (sb, _) = lag(x);
            y[0] = x[0] + np.av_ta * crate::model::sin_cos(x[1]).1 * sb;
        }
    }

    fn recover_with(
        &self,
        y: &[f64],
        x_tau: &[f64],
        lag: impl Fn(&[f64]) -> (f64, f64),
        x: &mut [f64],
    ) {
        x.copy_from_slice(y);
        if let Some(np) = &self.neutral {
            if let Layout::Window { near, d_w, .. } = np.layout {
                // μ first: β depends on it
                x[5] = y[5] + d_w * self.window_phi_span(near, y[1], x_tau);
            }
            // β depends on the lag (and the window's μ) only, so σ is explicit in z and φ
            let (sb, _) = lag(x);
            x[0] = y[0] - np.av_ta * crate::model::sin_cos(y[1]).1 * sb;
        }
    }

    #[inline]
    fn drift_with(
        &self,
        t: f64,
        x: &[f64],
        x_tau: &[f64],
        lag: impl Fn(&[f64]) -> (f64, f64),
        dy: &mut [f64],
    ) -> Result<(), RhsError> {
        let n = self.n_model;
        match &self.neutral {
            Some(np) => {
                let mut buf;
                let lx = match np.layout {
                    Layout::One => &x_tau[..n],
                    layout => {
                        buf = [0.0; 2 * crate::model::MAX_DIM];
                        let window = matches!(layout, Layout::Window { .. });
                        self.model_lag(layout, x_tau, &mut buf, window)
                    }
                };
                let l = Lag {
                    x: lx,
                    dx: &ZERO_LAG_DX[..lx.len()],
                };
                self.model
                    .rhs(t, &x[..n], Some(l), &mut dy[..n])
                    .map_err(|e| RhsError::new(e.to_string()))?;
                // rhs gave F₀ + F₁ S⁻¹′(m_c) ṁ_c; z′ = F₀ − α_V θ_a σ sin φ sin β
                let (sb, cb_dt_p) = lag(x);
                let (sp, cp) = crate::model::sin_cos(x[1]);
                // the rate the rhs used: p σ(t−τ) (σ(t−τ_P)), a user law's ṁ_c with
                // σ̇(t − τ) = 0, or the window's rate of sat(μ) from its μ′
                let rate = match (&np.layout, &np.law) {
                    (Layout::Window { law, .. }, _) => law.limit(x[5], dy[5]).1,
                    (Layout::Separate, _) => x_tau[self.dim()],
                    (Layout::One, None) => x_tau[0],
                    (Layout::One, Some(law)) => {
                        let at = [Sensed {
                            sigma: x_tau[0],
                            phi: x_tau[1],
                            sigma_dot: 0.0,
                        }];
                        law.torque_and_rate(t, &at)
                            .map_err(|e| RhsError::new(e.to_string()))?
                            .1
                    }
                };
                dy[0] += np.av_ta * (cp * cb_dt_p * rate - x[0] * sp * sb);
                if let Layout::Window {
                    near: false, d_w, ..
                } = np.layout
                {
                    // the near edge is the present: its d σ(t)/w is not in y_μ′
                    dy[5] -= d_w * x[0];
                }
            }
            None => self
                .model
                .rhs(t, &x[..n], None, &mut dy[..n])
                .map_err(|e| RhsError::new(e.to_string()))?,
        }
        if self.disturbance.is_coloured() {
            let eta = x[n];
            dy[self.isig] += eta;
            dy[n] = -eta / self.disturbance.tau_noise;
        }
        Ok(())
    }

    fn lag_terms(&self, t: f64, x: &[f64], x_tau: &[f64]) -> (f64, f64) {
        match &self.neutral {
            Some(np) => self.tilt_at_lag(np, t, x, x_tau),
            None => (0.0, 0.0),
        }
    }
}

impl StochasticSystem for NoisySkater {
    fn dim(&self) -> usize {
        self.n_model + self.disturbance.is_coloured() as usize
    }

    /// Hale's: z = 𝒟 continuous, σ jumps after a push, the limit of the damped board, as
    /// the deterministic runs by default ([`crate::simulate::SimOptions::solution`]).
    fn solution_concept(&self) -> wobble_ode::SolutionConcept {
        wobble_ode::SolutionConcept::Hale
    }

    fn delay(&self) -> f64 {
        self.tau
    }

    fn other_lags(&self) -> &[f64] {
        &self.others
    }

    fn difference(&self, t: f64, x: &[f64], x_tau: &[f64], y: &mut [f64]) {
        self.difference_with(x, x_tau, |x| self.lag_terms(t, x, x_tau), y);
    }

    fn recover(&self, t: f64, y: &[f64], x_tau: &[f64], x: &mut [f64]) {
        self.recover_with(y, x_tau, |x| self.lag_terms(t, x, x_tau), x);
    }

    #[inline]
    fn drift(&self, t: f64, x: &[f64], x_tau: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.drift_with(t, x, x_tau, |x| self.lag_terms(t, x, x_tau), dy)
    }

    fn diffusion(&self, g: &mut [f64]) {
        g.iter_mut().for_each(|v| *v = 0.0);
        if self.disturbance.is_coloured() {
            g[self.n_model] = self.disturbance.q / self.disturbance.tau_noise;
        } else {
            g[self.isig] = self.disturbance.q;
        }
    }
}

/// The one lag τ > 0 of a user law the noisy runs take ([`NoisySkater::with_law`]).
pub(crate) fn one_lag(law: &dyn crate::controller::Controller) -> Result<f64, NoiseError> {
    match law.lags()[..] {
        [tau] if tau > 0.0 => Ok(tau),
        ref lags => Err(NoiseError::InvalidOption {
            field: "controller",
            value: format!("{lags:?} s"),
            allowed: "the noisy runs take a user law of one lag τ > 0 (they step a grid on \
                      which the lag is a grid point, and z = σ + α_V θ_a cos φ sin β is the \
                      difference operator of one delay); give a law of one lag"
                .into(),
        }),
    }
}

/// A [`NoisySkater`] for one run, remembering the lag terms (sin β, cos β S⁻¹′ p) of the
/// last lag it saw: a Heun step uses the lags x(t_n − τ) and x(t_{n+1} − τ) four times and
/// the next step starts from the second, so one of five evaluations is computed (the
/// values are the same bit for bit; only the work changes). The key is what the terms
/// depend on: σ, φ at τ (one lag), σ at τ_D and φ at τ_P (separate delays), the window's
/// μ.
pub(crate) struct MemoSkater<'a> {
    sys: &'a NoisySkater,
    memo: std::cell::Cell<([u64; 4], (f64, f64))>,
}

impl<'a> MemoSkater<'a> {
    pub(crate) fn new(sys: &'a NoisySkater) -> Self {
        MemoSkater {
            sys,
            memo: std::cell::Cell::new(([u64::MAX; 4], (f64::NAN, f64::NAN))),
        }
    }

    #[inline]
    fn lag_terms(&self, t: f64, x: &[f64], x_tau: &[f64]) -> (f64, f64) {
        let Some(np) = &self.sys.neutral else {
            return (0.0, 0.0);
        };
        let key = match np.layout {
            Layout::One => {
                // a user law's torque may depend on t as well
                let at = if np.law.is_some() { t.to_bits() } else { 0 };
                [x_tau[0].to_bits(), x_tau[1].to_bits(), 0, at]
            }
            Layout::Separate => [
                x_tau[0].to_bits(),
                x_tau[self.sys.dim() + 1].to_bits(),
                1,
                0,
            ],
            Layout::Window { .. } => [x[5].to_bits(), 0, 2, 0],
        };
        let (k, v) = self.memo.get();
        if k == key {
            return v;
        }
        let v = self.sys.lag_terms(t, x, x_tau);
        self.memo.set((key, v));
        v
    }
}

impl StochasticSystem for MemoSkater<'_> {
    fn solution_concept(&self) -> wobble_ode::SolutionConcept {
        self.sys.solution_concept()
    }
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn delay(&self) -> f64 {
        self.sys.delay()
    }
    fn other_lags(&self) -> &[f64] {
        self.sys.other_lags()
    }
    fn difference(&self, t: f64, x: &[f64], x_tau: &[f64], y: &mut [f64]) {
        self.sys
            .difference_with(x, x_tau, |x| self.lag_terms(t, x, x_tau), y);
    }
    fn recover(&self, t: f64, y: &[f64], x_tau: &[f64], x: &mut [f64]) {
        self.sys
            .recover_with(y, x_tau, |x| self.lag_terms(t, x, x_tau), x);
    }
    #[inline]
    fn drift(&self, t: f64, x: &[f64], x_tau: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.sys
            .drift_with(t, x, x_tau, |x| self.lag_terms(t, x, x_tau), dy)
    }
    fn diffusion(&self, g: &mut [f64]) {
        self.sys.diffusion(g)
    }
}

/// Stationary variances of the linearised delayed skater under the disturbance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearVariance {
    /// var φ = q²/2π ∫ |1/D(iω)|² S(ω) dω \[rad²\].
    pub var_phi: f64,
    /// var σ = q²/2π ∫ ω² |1/D(iω)|² S(ω) dω [rad²/s²].
    pub var_sigma: f64,
}

/// Gauss–Legendre, 8 nodes on [−1, 1].
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// The stationary variances of φ and σ of the linearised delayed skater driven by
/// `disturbance` on σ′ (module documentation), with D the characteristic function of the
/// parameters' law: (3.4.8) for one delay, the two-delay function
/// ([`crate::linear::two_delays::two_delay_quasi_polynomial`]) for separate delays, the
/// window's D = λ² − α_g² + (s + aλ) C(λ) ([`crate::linear::distributed::characteristic`]).
/// `None` when straight-line motion is not asymptotically stable (no stationary state), the
/// model has no spring (s_t = 0), or the delay is a gamma kernel (not derived here).
///
/// Quadrature: composite 8-point Gauss–Legendre on [0, Ω] in panels of width
/// 0.01 ω clamped to [0.05 α_g, π/(8τ)] (τ the longest lag; resolving the resonances and
/// e^{−iωτ}); the tail beyond Ω = 400 (α_g + 1/τ) is added from the asymptote
/// |D(iω)|² → ω⁴ |1 + d̃ e^{−iωτ}|² (τ_D with separate delays), whose reciprocal's mean over
/// a period is 1/(ω⁴ (1 − d̃²)), i.e. ∫_Ω^∞ |H|² ≈ 1/(3(1 − d̃²)Ω³) and
/// ∫_Ω^∞ ω²|H|² ≈ 1/((1 − d̃²)Ω) (white noise); the window's D is retarded, |D| → ω²
/// (d̃ = 0 in these).
pub fn linear_variance(p: &Params, disturbance: Disturbance) -> Option<LinearVariance> {
    let law = p.control_law().ok()?;
    type Eval = Box<dyn Fn(Complex64) -> Complex64>;
    let (eval, tau, neutral): (Eval, f64, bool) = match law.delay {
        Delay::Fixed { .. } => {
            let qp = crate::linear::delayed_quasi_polynomial(p).ok()?;
            (Box::new(move |l| qp.eval(l)), p.tau, true)
        }
        Delay::Separate { tau_p, tau_d } => {
            let qp = crate::linear::two_delays::two_delay_quasi_polynomial(p).ok()?;
            (Box::new(move |l| qp.eval(l)), tau_p.max(tau_d), true)
        }
        Delay::Window { tau, width } => {
            let (plant, _, _) = crate::linear::two_delays::skater_plant(p)?;
            (
                Box::new(move |l| crate::linear::distributed::characteristic(&plant, &law, l).0),
                tau + 0.5 * width,
                false,
            )
        }
        Delay::Gamma { .. } => return None,
    };
    let st = crate::linear::local_stability(ModelKind::DelayedPd, p).ok()?;
    if !st.verdict.is_stable() {
        return None;
    }
    let g = Groups::new(p);
    let dt = if neutral { g.d_tilde? } else { 0.0 };
    let tau = tau.max(1e-9);
    let omega = 400.0 * (g.alpha_g + 1.0 / tau);
    let w_min = 0.05 * g.alpha_g;
    let w_max = (std::f64::consts::PI / (8.0 * tau)).max(w_min);
    let tn = disturbance.tau_noise;
    let (mut s_phi, mut s_sig) = (0.0, 0.0);
    let mut a = 0.0;
    while a < omega {
        let w = (0.01 * a).clamp(w_min, w_max).min(omega - a);
        let (mut p1, mut p2) = (0.0, 0.0);
        for (x, wt) in GL8 {
            let om = a + 0.5 * w * (1.0 + x);
            let d = eval(Complex64::new(0.0, om));
            let h2 = 1.0 / d.norm_sqr() / (1.0 + om * om * tn * tn);
            p1 += wt * h2;
            p2 += wt * om * om * h2;
        }
        s_phi += 0.5 * w * p1;
        s_sig += 0.5 * w * p2;
        a += w;
    }
    let c = 1.0 - dt * dt;
    if tn == 0.0 {
        s_phi += 1.0 / (3.0 * c * omega.powi(3));
        s_sig += 1.0 / (c * omega);
    } else {
        // the extra 1/(ω²τ_n²) makes both tails one order smaller
        s_phi += 1.0 / (5.0 * c * tn * tn * omega.powi(5));
        s_sig += 1.0 / (3.0 * c * tn * tn * omega.powi(3));
    }
    let q2 = disturbance.q * disturbance.q / std::f64::consts::PI;
    Some(LinearVariance {
        var_phi: q2 * s_phi,
        var_sigma: q2 * s_sig,
    })
}
