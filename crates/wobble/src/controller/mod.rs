//! The skater's control law, defined once: the PD law m_c = p φ + d σ seen through a reflex
//! delay (one fixed τ, separate τ_P and τ_D, a gamma kernel or a uniform window), with
//! optional torque limits. From one [`ControlLaw`] come both the nonlinear law the
//! simulation integrates ([`ControlLaw::input`], [`ControlLaw::limit`],
//! [`ControlLaw::extra_states`]) and the transfer function C(λ) = m̂_c/φ̂ of the linear
//! analysis ([`ControlLaw::transfer`]) in the plant/controller form of issue 27,
//!
//! D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ) · C(λ),
//!
//! which for one delay, C = (p + dλ) e^{−λτ}, is (3.4.8). Everything is in the thesis's
//! dimensionless torque m_c = M_c/s_t (3.1.14): gains p = P/s_t, d = D/s_t (3.3.3), the
//! torque limit m_max = M_max/s_t.
//!
//! # Distributed delays
//! A reflex delay spread by a kernel k(θ) ≥ 0 of unit mass over the lags θ feeds the law the
//! weighted past, m_c(t) = ∫ k(θ) u(t − θ) dθ with u = p φ + d σ, so
//! C(λ) = (p + dλ) K(λ), K the Laplace transform of k:
//!
//! - **gamma kernel** of mean τ and integer order n ≥ 1, k(θ) = (n/τ)ⁿ θⁿ⁻¹ e^{−nθ/τ}/(n−1)!:
//!   K = (1 + λτ/n)^{−n}. It is the output of n first-order lags of rate n/τ in series (the
//!   linear chain trick): ż₁ = (n/τ)(u − z₁), ż_i = (n/τ)(z_{i−1} − z_i), m_c = z_n, so the
//!   skater with this kernel is an ODE with n extra states, and the torque's derivative
//!   ṁ_c = (n/τ)(z_{n−1} − z_n) (z₀ = u), which the undamped board's equation (3.1.18a)
//!   needs through ν = β̇ (3.1.17), is a closed form of the state. n → ∞ tends to the
//!   fixed delay, (1 + λτ/n)^{−n} → e^{−λτ}.
//! - **uniform window** of width w on the lags [τ − w/2, τ + w/2] (centred on τ):
//!   K = e^{−λτ} sinh(λw/2)/(λw/2) = (e^{−λ(τ−w/2)} − e^{−λ(τ+w/2)})/(λw). The torque (before
//!   any limit) is an extra state μ with μ̇ = (u(t − τ + w/2) − u(t − τ − w/2))/w: a
//!   retarded DDE with the two delays τ ∓ w/2 (one, τ + w/2, when w = 2τ: the window then
//!   starts at the present). w → 0 tends to the fixed delay.
//!
//! # What a smooth kernel does to the essential spectrum
//! With one delay, (3.4.8) is neutral: its λ² e^{−λτ} term (coefficient d̃ = α_V θ_a d)
//! gives the difference operator 1 + d̃ e^{−λτ}, whose roots (real part ln|d̃|/τ) the
//! characteristic roots approach as |Im λ| → ∞ (the neutral chain), and |d̃| ≥ 1 is
//! essentially unstable whatever the gains. Both kernels above make |K(λ)| decay along
//! the imaginary axis, |K(iω)| = (1 + ω²τ²/n²)^{−n/2} ~ (n/(|ω|τ))ⁿ and
//! |K(iω)| ≤ 2/(|ω|w), so (s + aλ)(p + dλ)K(λ) = o(λ²): the highest derivative is no
//! longer delayed, the equation is *retarded* (the gamma skater an ODE). For Re λ ≥ 0,
//! |D(λ)/λ² − 1| ≤ (α_g² + (|s| + |a|r)(|p| + |d|r)κ(r))/r² with r = |λ| and
//! κ(r) = min(1, (n/(rτ))ⁿ) or min(1, 2/(rw)), a bound that decreases in r and tends to 0:
//! every root in the closed right half-plane lies in a disc of finite radius, only finitely
//! many roots lie right of any vertical line, their real parts go to −∞ along the chain's
//! old place, and the difference operator is the constant 1 — the neutral chain, and with
//! it the essential instability at |d̃| ≥ 1, disappears. (The same holds on damped
//! trucks, docs/damping.md, by another mechanism.) The gamma skater has exactly n + 2
//! roots (its characteristic function times (1 + λτ/n)ⁿ is a polynomial); the window keeps
//! exponentials, so its roots are infinitely many, but they lie on the logarithmic curve
//! Re λ ≈ −ln(w|λ|/|α_V θ_a d|)/(τ + w/2) going left, as for any retarded equation.
//!
//! # Torque limits (nonlinear only)
//! [`Limits`]: saturation |M_c| ≤ M_max, hard (clipping, m = max(−m_max, min(m_max, u)))
//! or smooth (m = m_max tanh(u/m_max)), and a sensory dead zone |φ| < φ₀ in which the tilt's
//! contribution is zero: the continuous dead zone φ ↦ sign(φ) max(|φ| − φ₀, 0), so that
//! the torque stays continuous (a torque that jumped would make σ jump through the neutral
//! equation). Both saturations have slope 1 at u = 0, so the linear analysis of straight
//! running is unchanged while |M_c| < M_max; the dead zone removes the position feedback
//! near φ = 0 (locally p = 0, where D(0) = −α_g² < 0: the skater drifts until he senses
//! the tilt), so the linear verdict describes the motion once |φ| ≥ φ₀ only —
//! [`ControlLaw::limits_note`] says so in the stability report.
//!
//! # Any law
//! The [`Controller`] trait (module `law`) is the one definition of a law of the lagged
//! states: its lags, its torque and rate, and C(λ) (with C as a quasi-polynomial where it
//! is one); [`ControlLaw`] implements it, [`TermsLaw`] (module `terms`) is the linear law
//! m_c = Σ g_k s_k(t − τ_k) of issue 27. [`crate::linear::law::stability_with`] and
//! [`crate::simulate::SimProblem::controller`] take any implementor;
//! [`crate::capability::takes_user_law`] says which analyses do.

mod law;
mod terms;

pub use law::{user_law_params, Controller, LawError, LawRef, Sensed, SharedController, MAX_LAGS};
pub use terms::{
    terms_in_toml, torque_terms_text, Signal, Term, TermsDecl, TermsLaw, LINEARISATION_STEP,
    MAX_TERMS, MAX_TERM_DELAY, TERMS,
};

use crate::error::ParamError;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The largest gamma kernel order n (each order is one extra state of the simulation; the
/// expanded characteristic polynomial has degree n + 2).
pub const MAX_KERNEL_ORDER: u32 = 100;

/// How the reflex delay is spread: the `kernel` parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Kernel {
    /// The fixed delay τ of (3.4.1) (or separate τ_P, τ_D): the default.
    #[default]
    Fixed,
    /// A gamma kernel of mean τ and integer order `kernel_order`.
    Gamma,
    /// A uniform window of width `window` centred on τ.
    Window,
}

impl Kernel {
    /// Every kernel.
    pub const ALL: [Kernel; 3] = [Kernel::Fixed, Kernel::Gamma, Kernel::Window];

    /// Its name in files and on the command line (`fixed`, `gamma`, `window`).
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Fixed => "fixed",
            Kernel::Gamma => "gamma",
            Kernel::Window => "window",
        }
    }
}

/// How a torque limit M_max acts: the `saturation` parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Saturation {
    /// Clipping, M_c = max(−M_max, min(M_max, u)): the default.
    #[default]
    Hard,
    /// M_c = M_max tanh(u/M_max).
    Smooth,
}

impl Saturation {
    /// Both saturations.
    pub const ALL: [Saturation; 2] = [Saturation::Hard, Saturation::Smooth];

    /// Its name in files and on the command line (`hard`, `smooth`).
    pub fn name(self) -> &'static str {
        match self {
            Saturation::Hard => "hard",
            Saturation::Smooth => "smooth",
        }
    }
}

macro_rules! named_choice {
    ($t:ty, $field:literal) => {
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
        impl FromStr for $t {
            type Err = ParamError;
            fn from_str(s: &str) -> Result<Self, ParamError> {
                <$t>::ALL
                    .into_iter()
                    .find(|k| k.name() == s.trim())
                    .ok_or_else(|| ParamError::WrongType {
                        field: $field.into(),
                        expected: <$t>::ALL.map(|k| format!("\"{}\"", k.name())).join(" or "),
                        found: format!("\"{s}\""),
                        line: None,
                    })
            }
        }
    };
}
named_choice!(Kernel, "kernel");
named_choice!(Saturation, "saturation");

/// The delay through which the PD law sees the skater's motion.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Delay {
    /// One fixed delay τ ≥ 0 (3.4.1): m_c = p φ(t − τ) + d σ(t − τ).
    Fixed {
        /// τ \[s\].
        tau: f64,
    },
    /// Separate delays (issue 27): m_c = p φ(t − τ_P) + d σ(t − τ_D).
    Separate {
        /// τ_P \[s\].
        tau_p: f64,
        /// τ_D \[s\].
        tau_d: f64,
    },
    /// A gamma kernel of mean τ > 0 and order n ≥ 1 (module docs).
    Gamma {
        /// The mean delay τ \[s\].
        tau: f64,
        /// The order n.
        order: u32,
    },
    /// A uniform window of width 0 < w ≤ 2τ on the lags [τ − w/2, τ + w/2].
    Window {
        /// The centre τ \[s\] (the mean delay).
        tau: f64,
        /// The width w \[s\].
        width: f64,
    },
}

/// Torque limits of the skater (nonlinear only; module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Limits {
    /// The dimensionless torque limit m_max = M_max/s_t, if any.
    pub m_max: Option<f64>,
    /// How the limit acts.
    pub saturation: Saturation,
    /// The dead zone φ₀ \[rad\] of the sensed tilt, if any.
    pub phi_0: Option<f64>,
}

impl Limits {
    /// Whether any limit is set.
    pub fn any(&self) -> bool {
        self.m_max.is_some() || self.phi_0.is_some()
    }
}

/// The skater's control law (module docs): PD gains, the delay and the limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlLaw {
    /// p = P/s_t (3.3.3).
    pub p: f64,
    /// d = D/s_t (3.3.3) \[s\].
    pub d: f64,
    /// The delay.
    pub delay: Delay,
    /// The limits.
    pub limits: Limits,
}

impl ControlLaw {
    /// The law of validated parameters `params` ([`crate::Params::control_law`]).
    pub fn of(params: &crate::Params) -> Result<ControlLaw, ParamError> {
        params.control_law()
    }

    /// Whether the delay is spread (a gamma kernel or a window).
    pub fn is_distributed(&self) -> bool {
        matches!(self.delay, Delay::Gamma { .. } | Delay::Window { .. })
    }

    /// How many states the law adds to the skater's (σ, φ, X, Y, ψ): n for the gamma
    /// kernel (the chain z₁ … z_n), 1 for the window (the torque μ), 0 otherwise.
    pub fn extra_states(&self) -> usize {
        match self.delay {
            Delay::Gamma { order, .. } => order as usize,
            Delay::Window { .. } => 1,
            _ => 0,
        }
    }

    /// The kernel's factor K(λ) of C = (p + dλ) K and its derivative K′(λ): e^{−λτ} for one
    /// delay, (1 + λτ/n)^{−n}, e^{−λτ} sinh(λw/2)/(λw/2) (with its series near λ = 0,
    /// where the closed form cancels). Separate delays have no common factor: `None`.
    pub fn kernel_factor(&self, lambda: Complex64) -> Option<(Complex64, Complex64)> {
        Some(match self.delay {
            Delay::Fixed { tau } => {
                let e = (-lambda * tau).exp();
                (e, -tau * e)
            }
            Delay::Gamma { tau, order } => {
                let n = order as f64;
                let base = Complex64::new(1.0, 0.0) + lambda * (tau / n);
                let k = base.powi(-(order as i32));
                (k, -tau * k / base)
            }
            Delay::Window { tau, width } => {
                let e = (-lambda * tau).exp();
                let z = lambda * (0.5 * width);
                // S(z) = sinh z / z and S′(z), by their series for small |z|
                let (s, ds) = if z.norm() < 1e-3 {
                    let z2 = z * z;
                    (1.0 + z2 / 6.0 + z2 * z2 / 120.0, z / 3.0 + z2 * z / 30.0)
                } else {
                    let (sh, ch) = (z.sinh(), z.cosh());
                    (sh / z, (ch * z - sh) / (z * z))
                };
                (e * s, e * (-tau * s + 0.5 * width * ds))
            }
            Delay::Separate { .. } => return None,
        })
    }

    /// The transfer function C(λ) = m̂_c/φ̂ of the law (limits aside: the linear law) and
    /// its derivative C′(λ): (p + dλ)K(λ), or p e^{−λτ_P} + d λ e^{−λτ_D} for separate delays.
    ///
    /// ```
    /// use num_complex::Complex64 as C;
    /// use wobble::controller::{ControlLaw, Delay, Limits};
    /// let law = ControlLaw { p: 0.5, d: 0.2, delay: Delay::Fixed { tau: 0.3 }, limits: Limits::default() };
    /// let l = C::new(0.1, 2.0);
    /// let (c, _) = law.transfer(l);
    /// assert!((c - (0.5 + 0.2 * l) * (-l * 0.3).exp()).norm() < 1e-15);
    /// ```
    pub fn transfer(&self, lambda: Complex64) -> (Complex64, Complex64) {
        if let Delay::Separate { tau_p, tau_d } = self.delay {
            let ep = (-lambda * tau_p).exp();
            let ed = (-lambda * tau_d).exp();
            let c = self.p * ep + self.d * lambda * ed;
            let dc = -self.p * tau_p * ep + self.d * ed * (1.0 - lambda * tau_d);
            return (c, dc);
        }
        let (k, dk) = self.kernel_factor(lambda).unwrap_or_default();
        let g = self.p + self.d * lambda;
        (g * k, self.d * k + g * dk)
    }

    /// The sensed tilt through the dead zone, sign(φ) max(|φ| − φ₀, 0), and its slope
    /// (0 inside, 1 outside); φ itself without a dead zone.
    #[inline]
    pub fn dead_zone(&self, phi: f64) -> (f64, f64) {
        match self.limits.phi_0 {
            None => (phi, 1.0),
            Some(z) if phi.abs() <= z => (0.0, 0.0),
            Some(z) => (phi - z.copysign(phi), 1.0),
        }
    }

    /// The PD input u = p dz(φ) + d σ (dz the dead zone; p φ + d σ without one, the
    /// product of (3.4.1) as written). Its rate, where a model needs it, is
    /// p dz′(φ) φ̇ + d σ̇ with the slope of [`ControlLaw::dead_zone`].
    #[inline]
    pub fn input(&self, phi: f64, sigma: f64) -> f64 {
        match self.limits.phi_0 {
            None => self.p * phi + self.d * sigma,
            Some(_) => self.p * self.dead_zone(phi).0 + self.d * sigma,
        }
    }

    /// The limited torque m and its rate ṁ from the unlimited u and u̇ (module docs): u, u̇
    /// themselves without a limit.
    #[inline]
    pub fn limit(&self, u: f64, du: f64) -> (f64, f64) {
        let Some(mm) = self.limits.m_max else {
            return (u, du);
        };
        match self.limits.saturation {
            Saturation::Hard if u.abs() < mm => (u, du),
            Saturation::Hard => (mm.copysign(u), 0.0),
            Saturation::Smooth => {
                let t = (u / mm).tanh();
                (mm * t, (1.0 - t * t) * du)
            }
        }
    }

    /// What the law is, in words, for reports: "PD through a gamma kernel of mean τ =
    /// 0.294 s and order 3", …
    pub fn describe(&self) -> String {
        use wobble_fmt::num;
        match self.delay {
            Delay::Fixed { tau } => format!("PD with one delay τ = {} s", num(tau)),
            Delay::Separate { tau_p, tau_d } => format!(
                "PD with separate delays τ_P = {} s, τ_D = {} s",
                num(tau_p),
                num(tau_d)
            ),
            Delay::Gamma { tau, order } => format!(
                "PD through a gamma kernel of mean τ = {} s and order {order}",
                num(tau)
            ),
            Delay::Window { tau, width } => format!(
                "PD through a uniform window of width {} s on [{}, {}] s (mean τ = {} s)",
                num(width),
                num(tau - 0.5 * width),
                num(tau + 0.5 * width),
                num(tau)
            ),
        }
    }

    /// What the limits do to the linear analysis, when a limit is set (module docs): the
    /// note the stability report carries. `s_t` turns m_max back into N m.
    pub fn limits_note(&self, s_t: f64) -> Option<String> {
        use wobble_fmt::num;
        limits_note_of(
            self.limits.m_max.map(|m| format!("{} N m", num(m * s_t))),
            self.limits.saturation,
            self.limits.phi_0.map(|z| format!("{} rad", num(z))),
        )
    }
}

/// The note of [`ControlLaw::limits_note`] with the limits' values as text (`"30 N m"`,
/// or a range, `"1–10 N m along the x axis"`, for a chart over M_max): `None` without a
/// limit.
pub fn limits_note_of(
    m_max: Option<String>,
    saturation: Saturation,
    phi_0: Option<String>,
) -> Option<String> {
    if m_max.is_none() && phi_0.is_none() {
        return None;
    }
    let mut parts = Vec::new();
    if let Some(m) = m_max {
        parts.push(format!(
            "the torque limit M_max = {m} ({}) has slope 1 at M_c = 0, so the \
             linear analysis of straight running is unchanged while |M_c| < M_max",
            match saturation {
                Saturation::Hard => "hard clip",
                Saturation::Smooth => "smooth, M_max tanh(u/M_max)",
            }
        ));
    }
    if let Some(z) = phi_0 {
        parts.push(format!(
            "the dead zone φ₀ = {z} removes the position feedback for |φ| < φ₀ \
             (there locally p = 0 and D(0) = −α_g² < 0: the skater drifts until he \
             senses the tilt), so the verdict describes the motion with |φ| ≥ φ₀"
        ));
    }
    Some(format!(
        "limits are nonlinear only: {}; simulations apply them",
        parts.join("; ")
    ))
}
