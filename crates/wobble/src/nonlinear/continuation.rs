//! Bifurcation diagrams of the equilibria by numerical continuation: φ* against the speed V,
//! the spring stiffness s_t, or the energy ratio ζ_V (2.2.25).
//!
//! # Method
//! The trivial branch φ = 0 exists for every λ; it changes stability where
//! F′(0, λ) = α_g² − α_st² − α_V² θ_h = 0 ((2.1.47), (2.2.28)), the pitchforks. The other
//! equilibria are the zeros of the reduced balance G(φ, λ) = F(φ, λ)/sin φ
//! ([`Balance::reduced`]), which is even in φ and smooth through φ = 0. A pitchfork of F is a
//! *regular* point of G = 0 where the non-trivial branch crosses φ = 0 transversally in φ, so
//! pseudo-arclength continuation of G passes through it without special treatment and the
//! branch comes out with both of its symmetric halves.
//!
//! - Pseudo-arclength (Keller): in scaled coordinates (φ, μ), μ = (λ − λ_lo)/(λ_hi − λ_lo),
//!   predictor x + Δs t along the unit tangent t ⊥ ∇G, corrector Newton on
//!   {G(x) = 0, t·(x − x_pred) = 0}; the step halves on failure or a turn of the tangent by
//!   more than ≈ 14°, and grows by 1.3 after an easy step.
//! - Seeds: every root at [`EquilibriumContinuationOptions::seeds`] values of λ across the window
//!   (the robust root scan of [`super::equilibria`]), so isolated branches are found too;
//!   a seed already crossed by a computed branch is skipped.
//! - Folds: a sign change of t_μ between two points; located by Newton on the augmented
//!   system {G = 0, G_φ = 0} (equivalent to F = F_φ = 0 for φ ≠ 0). The same test fires
//!   where the branch crosses φ = 0 (G_φ(0, λ) = 0 by symmetry); those points are the
//!   pitchforks, located by Newton on {F_φ(0, λ) = 0} = {G(0, λ) = 0}.
//! - Ends: the branch stops, with a [`StopReason`] that says where and why, when it leaves
//!   the λ window (clipped onto it), leaves |φ| ≤ π/2 (clipped onto it), closes on itself,
//!   reaches the point limit, or the step falls below the minimum.
//!
//! Stability along every branch is from the Jacobian of the constant-speed model
//! ([`super::equilibria`]).
//!
//! ## Reference
//! H. B. Keller, *Numerical solution of bifurcation and nonlinear eigenvalue problems*, in
//! Applications of Bifurcation Theory (1977); E. L. Allgower & K. Georg, *Numerical
//! Continuation Methods* (1990), ch. 2; thesis (2.1.47), (2.2.28)–(2.2.30).

use super::balance::{p3, reduced_spring};
use super::equilibria::{all_roots, constant_speed_at, EquilibriumType, Stability};
use super::roots::brent;
use super::{check, finite, Balance, NonlinearError};
use crate::groups::Groups;
use crate::params::Params;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// The continuation parameter λ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContinuationParameter {
    /// Longitudinal speed V [m/s].
    V,
    /// Spring stiffness s_t [N m/rad].
    SpringStiffness,
    /// Energy ratio ζ_V = m V²/s_t (2.2.25), at the parameters' ζ_g = m g h/s_t.
    ZetaV,
}

impl ContinuationParameter {
    /// The key used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            ContinuationParameter::V => "V",
            ContinuationParameter::SpringStiffness => "s_t",
            ContinuationParameter::ZetaV => "zeta_V",
        }
    }
}

/// Settings of the continuation. Steps are in the scaled coordinates (φ \[rad\], μ ∈ [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EquilibriumContinuationOptions {
    /// Initial step Δs.
    pub ds: f64,
    /// Smallest step before giving up ([`StopReason::StepTooSmall`]).
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Most points per branch half ([`StopReason::MaxPoints`]).
    pub max_points: usize,
    /// Number of λ values across the window at which all roots are seeded.
    pub seeds: usize,
    /// Points on the trivial branch.
    pub trivial_points: usize,
}

impl Default for EquilibriumContinuationOptions {
    fn default() -> Self {
        EquilibriumContinuationOptions {
            ds: 0.01,
            ds_min: 1e-10,
            ds_max: 0.03,
            max_points: 20_000,
            seeds: 17,
            trivial_points: 101,
        }
    }
}

/// Why one end of a branch ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum StopReason {
    /// Reached the edge of the λ window (the last point is on it).
    ParameterBound {
        /// λ at the end.
        lambda: f64,
        /// φ at the end.
        phi: f64,
    },
    /// Left the investigated domain |φ| ≤ π/2 (the last point is on its edge, or as close
    /// as the corrector could get).
    LeftDomain {
        /// λ at the end.
        lambda: f64,
        /// φ at the end.
        phi: f64,
    },
    /// The branch closed on itself (an isola, or a loop through both symmetric halves).
    ClosedLoop,
    /// The point limit [`EquilibriumContinuationOptions::max_points`] was reached.
    MaxPoints {
        /// The limit.
        points: usize,
        /// λ at the end.
        lambda: f64,
        /// φ at the end.
        phi: f64,
    },
    /// The corrector failed even with the smallest step: the branch is singular there
    /// (a branch point of G or a cusp).
    StepTooSmall {
        /// λ at the last good point.
        lambda: f64,
        /// φ at the last good point.
        phi: f64,
        /// The step that failed.
        ds: f64,
        /// The minimum step.
        ds_min: f64,
    },
    /// ∇G vanishes at the starting point, so no tangent is defined.
    SingularStart {
        /// λ at the seed.
        lambda: f64,
        /// φ at the seed.
        phi: f64,
    },
    /// The next point does not satisfy G = 0 to [`RESIDUAL_TOL`] (relative): the branch is
    /// cut there rather than drawn through points that are not equilibria.
    Unconverged {
        /// λ at the last good point.
        lambda: f64,
        /// φ at the last good point.
        phi: f64,
        /// The relative residual |G|/scale of the next point.
        residual: f64,
    },
}

/// The largest relative residual |G(φ, λ)|/scale of a reported equilibrium or pitchfork
/// (the corrector reaches ~1e-14; a window of 1e300 gave a "pitchfork" of residual 0.63).
pub const RESIDUAL_TOL: f64 = 1e-8;

/// Trivial (φ = 0) or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchKind {
    /// The straight motion φ = 0.
    Trivial,
    /// A branch of tilted equilibria.
    NonTrivial,
}

/// One point of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BranchPoint {
    /// Parameter value λ.
    pub lambda: f64,
    /// Equilibrium tilt φ* \[rad\].
    pub phi: f64,
    /// Type from the Jacobian.
    #[serde(rename = "type")]
    pub kind: EquilibriumType,
    /// Stability.
    pub stability: Stability,
}

/// A branch of equilibria, ordered along its arclength.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EquilibriumBranch {
    /// Trivial or not.
    pub kind: BranchKind,
    /// The points.
    pub points: Vec<BranchPoint>,
    /// Why the first point is the first.
    pub start: StopReason,
    /// Why the last point is the last.
    pub end: StopReason,
}

/// Fold or pitchfork.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpecialPointKind {
    /// Saddle-node: two equilibria merge (F = F_φ = 0, φ ≠ 0): the tangency (2.2.29).
    Fold,
    /// Symmetric pitchfork of the straight motion (F_φ(0, λ) = 0): (2.1.47), (2.2.28).
    Pitchfork,
}

/// On which side of a pitchfork its non-trivial branch lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PitchforkDirection {
    /// The branch exists for λ > λ_c.
    Increasing,
    /// The branch exists for λ < λ_c.
    Decreasing,
    /// G_φφ(0, λ_c) = 0: the degenerate pitchfork (end of the tangency curve).
    Degenerate,
}

/// A located fold or pitchfork.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpecialPoint {
    /// Fold or pitchfork.
    pub kind: SpecialPointKind,
    /// λ at the point.
    pub lambda: f64,
    /// φ at the point (0 for a pitchfork).
    pub phi: f64,
    /// |G| + |G_φ| (fold) or |F_φ(0, λ)| (pitchfork) at the located point, in the units of G.
    pub residual: f64,
    /// Pitchforks: the side of the non-trivial branch.
    pub direction: Option<PitchforkDirection>,
    /// Pitchforks: whether it is subcritical (the non-trivial branch exists where the
    /// straight motion is stable; G_φφ(0, λ_c) > 0), which happens for θ_h = 4 when
    /// ζ_V > 1/54 at the crossing.
    pub subcritical: Option<bool>,
}

/// A bifurcation diagram: every branch in the window, with folds and pitchforks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BifurcationDiagram {
    /// The parameter.
    pub parameter: ContinuationParameter,
    /// The λ window.
    pub lambda_range: (f64, f64),
    /// The trivial branch first, then the non-trivial ones (each symmetric pair either as
    /// one branch through φ = 0 or as two mirror-image branches).
    pub branches: Vec<EquilibriumBranch>,
    /// Folds, ascending in λ then φ.
    pub folds: Vec<SpecialPoint>,
    /// Pitchforks, ascending in λ.
    pub pitchforks: Vec<SpecialPoint>,
}

/// G and derivatives in (φ, μ).
#[derive(Debug, Clone, Copy)]
struct HVal {
    h: f64,
    h_phi: f64,
    h_mu: f64,
    h_pp: f64,
    h_pm: f64,
}

struct Problem {
    base: Params,
    groups: Groups,
    param: ContinuationParameter,
    lo: f64,
    hi: f64,
    zeta_g: f64,
}

impl Problem {
    fn lambda(&self, mu: f64) -> f64 {
        self.lo + mu * (self.hi - self.lo)
    }

    /// The balance in the scaling used for G (physical for V, s_t; energy ratios for ζ_V).
    fn balance(&self, lambda: f64) -> Balance {
        let g = &self.groups;
        let (h, m) = (self.base.h, self.base.m);
        match self.param {
            ContinuationParameter::V => Balance {
                k_g: g.alpha_g * g.alpha_g,
                k_v: (lambda / h).powi(2),
                k_s: g.alpha_st * g.alpha_st,
                theta_h: g.theta_h,
                spring: self.base.spring,
            },
            ContinuationParameter::SpringStiffness => Balance {
                k_g: g.alpha_g * g.alpha_g,
                k_v: g.alpha_V * g.alpha_V,
                k_s: lambda / (m * h * h),
                theta_h: g.theta_h,
                spring: self.base.spring,
            },
            ContinuationParameter::ZetaV => Balance {
                k_g: self.zeta_g,
                k_v: lambda,
                k_s: 1.0,
                theta_h: g.theta_h,
                spring: self.base.spring,
            },
        }
    }

    /// Physical balance and damping α_V θ_a at λ, for the classification.
    fn physical(&self, lambda: f64) -> (Balance, f64) {
        let g = &self.groups;
        let (h, m) = (self.base.h, self.base.m);
        let (bal, alpha_v) = match self.param {
            ContinuationParameter::ZetaV => {
                let sign = if self.base.V < 0.0 { -1.0 } else { 1.0 };
                let v = sign * (lambda.max(0.0) * self.base.s_t / m).sqrt();
                let mut b = self.balance(lambda);
                b.k_g = g.alpha_g * g.alpha_g;
                b.k_s = g.alpha_st * g.alpha_st;
                b.k_v = (v / h).powi(2);
                (b, v / h)
            }
            ContinuationParameter::V => (self.balance(lambda), lambda / h),
            ContinuationParameter::SpringStiffness => (self.balance(lambda), g.alpha_V),
        };
        (bal, alpha_v * g.theta_a)
    }

    fn point(&self, phi: f64, lambda: f64) -> BranchPoint {
        let (bal, av_ta) = self.physical(lambda);
        let e = constant_speed_at(&bal, av_ta, phi, 1);
        BranchPoint {
            lambda,
            phi,
            kind: e.kind,
            stability: e.stability,
        }
    }

    fn hval(&self, phi: f64, mu: f64) -> HVal {
        let lambda = self.lambda(mu);
        let bal = self.balance(lambda);
        let (g, gp, gpp) = bal.reduced(phi);
        let w = self.hi - self.lo;
        let th = bal.theta_h;
        let (gl, gpl) = match self.param {
            ContinuationParameter::V | ContinuationParameter::ZetaV => {
                let dk = if self.param == ContinuationParameter::V {
                    2.0 * lambda / (self.base.h * self.base.h)
                } else {
                    1.0
                };
                let (p, dp, _) = p3(th, phi);
                (th * p * dk, th * dp * dk)
            }
            ContinuationParameter::SpringStiffness => {
                let dk = 1.0 / (self.base.m * self.base.h * self.base.h);
                let (r, dr, _) = reduced_spring(bal.spring, phi);
                (-r * dk, -dr * dk)
            }
        };
        HVal {
            h: g,
            h_phi: gp,
            h_mu: gl * w,
            h_pp: gpp,
            h_pm: gpl * w,
        }
    }

    fn tangent(&self, x: [f64; 2]) -> Option<[f64; 2]> {
        let v = self.hval(x[0], x[1]);
        let n = v.h_phi.hypot(v.h_mu);
        (n > 0.0 && n.is_finite()).then(|| [-v.h_mu / n, v.h_phi / n])
    }

    /// Newton on H(φ, μ_fixed) = 0 in φ.
    fn correct_phi(&self, mut phi: f64, mu: f64) -> Option<f64> {
        for _ in 0..30 {
            let v = self.hval(phi, mu);
            if v.h_phi == 0.0 || !v.h.is_finite() {
                return None;
            }
            let d = v.h / v.h_phi;
            phi -= d;
            if d.abs() < 1e-14 {
                return phi.is_finite().then_some(phi);
            }
        }
        None
    }

    /// Newton on H(φ_fixed, μ) = 0 in μ.
    fn correct_mu(&self, phi: f64, mut mu: f64) -> Option<f64> {
        for _ in 0..30 {
            let v = self.hval(phi, mu);
            if v.h_mu == 0.0 || !v.h.is_finite() {
                return None;
            }
            let d = v.h / v.h_mu;
            mu -= d;
            if d.abs() < 1e-14 {
                return mu.is_finite().then_some(mu);
            }
        }
        None
    }

    /// Newton on the augmented system {H = 0, H_φ = 0}.
    fn locate_turn(&self, mut x: [f64; 2]) -> Option<([f64; 2], f64)> {
        for _ in 0..40 {
            let v = self.hval(x[0], x[1]);
            // [[H_φ, H_μ], [H_φφ, H_φμ]] δ = −[H, H_φ]
            let det = v.h_phi * v.h_pm - v.h_mu * v.h_pp;
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let dphi = (-v.h * v.h_pm + v.h_mu * v.h_phi) / det;
            let dmu = (-v.h_phi * v.h_phi + v.h_pp * v.h) / det;
            x[0] += dphi;
            x[1] += dmu;
            if dphi.abs().max(dmu.abs()) < 1e-14 {
                let v = self.hval(x[0], x[1]);
                return Some((x, v.h.abs() + v.h_phi.abs()));
            }
        }
        None
    }
}

struct Seed {
    phi: f64,
    mu: f64,
    covered: bool,
}

struct Half {
    points: Vec<[f64; 2]>,
    stop: StopReason,
    turns: Vec<[f64; 2]>,
}

fn trace(
    pb: &Problem,
    start: [f64; 2],
    t0: [f64; 2],
    set: &EquilibriumContinuationOptions,
    seeds: &mut [Seed],
) -> Half {
    let mut pts = Vec::new();
    let mut turns = Vec::new();
    let mut x = start;
    let mut t = t0;
    let mut ds = set.ds;
    let mut travelled = 0.0;
    let stop_at = |x: [f64; 2]| (pb.lambda(x[1]), x[0]);
    loop {
        if pts.len() >= set.max_points {
            let (lambda, phi) = stop_at(x);
            return Half {
                points: pts,
                stop: StopReason::MaxPoints {
                    points: set.max_points,
                    lambda,
                    phi,
                },
                turns,
            };
        }
        // predictor–corrector
        let xp = [x[0] + ds * t[0], x[1] + ds * t[1]];
        let mut y = xp;
        let mut ok = false;
        let mut iters = 0;
        for k in 0..12 {
            let v = pb.hval(y[0], y[1]);
            let r1 = v.h;
            let r2 = t[0] * (y[0] - xp[0]) + t[1] * (y[1] - xp[1]);
            let det = v.h_phi * t[1] - v.h_mu * t[0];
            if det == 0.0 || !det.is_finite() || !r1.is_finite() {
                break;
            }
            let d0 = (-r1 * t[1] + v.h_mu * r2) / det;
            let d1 = (-v.h_phi * r2 + t[0] * r1) / det;
            y[0] += d0;
            y[1] += d1;
            if d0.abs().max(d1.abs()) < 1e-13 {
                ok = true;
                iters = k;
                break;
            }
        }
        let tn = if ok { pb.tangent(y) } else { None };
        let accept = match tn {
            Some(tn) => {
                let step = (y[0] - x[0]).hypot(y[1] - x[1]);
                step < 2.0 * ds && (tn[0] * t[0] + tn[1] * t[1]).abs() > 0.97
            }
            None => false,
        };
        if !accept {
            ds *= 0.5;
            if ds < set.ds_min {
                let (lambda, phi) = stop_at(x);
                return Half {
                    points: pts,
                    stop: StopReason::StepTooSmall {
                        lambda,
                        phi,
                        ds,
                        ds_min: set.ds_min,
                    },
                    turns,
                };
            }
            continue;
        }
        let mut tn = tn.unwrap_or(t);
        if tn[0] * t[0] + tn[1] * t[1] < 0.0 {
            tn = [-tn[0], -tn[1]];
        }
        // leaving the λ window
        if y[1] < 0.0 || y[1] > 1.0 {
            let mb = if y[1] < 0.0 { 0.0 } else { 1.0 };
            let f = (mb - x[1]) / (y[1] - x[1]);
            let guess = x[0] + f * (y[0] - x[0]);
            let phi = pb.correct_phi(guess, mb).unwrap_or(guess);
            mark_seeds(pb, x, [phi, mb], seeds);
            if (phi - x[0]).abs() + (mb - x[1]).abs() > 1e-15 || pts.is_empty() {
                pts.push([phi, mb]);
            }
            return Half {
                points: pts,
                stop: StopReason::ParameterBound {
                    lambda: pb.lambda(mb),
                    phi,
                },
                turns,
            };
        }
        // leaving |φ| ≤ π/2
        if y[0].abs() > FRAC_PI_2 + 1e-12 {
            let pe = FRAC_PI_2.copysign(y[0]);
            let f = (pe - x[0]) / (y[0] - x[0]);
            let guess = x[1] + f * (y[1] - x[1]);
            let mu = pb
                .correct_mu(pe, guess)
                .filter(|m| (0.0..=1.0).contains(m) && (m - guess).abs() < 10.0 * ds)
                .unwrap_or(guess);
            mark_seeds(pb, x, [pe, mu], seeds);
            pts.push([pe, mu]);
            return Half {
                points: pts,
                stop: StopReason::LeftDomain {
                    lambda: pb.lambda(mu),
                    phi: pe,
                },
                turns,
            };
        }
        if t[1] * tn[1] < 0.0 || (tn[1] == 0.0 && t[1] != 0.0) {
            turns.push([0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1])]);
        }
        mark_seeds(pb, x, y, seeds);
        let step = (y[0] - x[0]).hypot(y[1] - x[1]);
        travelled += step;
        // closed loop: the segment x→y passes the start again
        if travelled > 4.0 * set.ds_max.max(set.ds) && pts.len() > 3 {
            // the chord x→y misses the curve by ~ curvature·step²/8, so compare with the step
            // and require the same direction as the starting tangent
            let d = seg_dist(start, x, y);
            let along = ((y[0] - x[0]) * t0[0] + (y[1] - x[1]) * t0[1]).abs() / step.max(1e-300);
            if d < 0.25 * step && along > 0.9 {
                return Half {
                    points: pts,
                    stop: StopReason::ClosedLoop,
                    turns,
                };
            }
        }
        pts.push(y);
        x = y;
        t = tn;
        if iters <= 3 {
            ds = (ds * 1.3).min(set.ds_max);
        }
    }
}

/// Distance of p from the segment a–b.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let s = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - s * dx).hypot(p[1] - a[1] - s * dy)
}

fn mark_seeds(pb: &Problem, a: [f64; 2], b: [f64; 2], seeds: &mut [Seed]) {
    let (lo, hi) = if a[1] <= b[1] {
        (a[1], b[1])
    } else {
        (b[1], a[1])
    };
    for s in seeds.iter_mut().filter(|s| !s.covered) {
        if seg_dist([s.phi, s.mu], a, b) < 1e-9 {
            s.covered = true;
            continue;
        }
        if s.mu < lo - 1e-15 || s.mu > hi + 1e-15 {
            continue;
        }
        let f = if hi > lo {
            (s.mu - a[1]) / (b[1] - a[1])
        } else {
            0.5
        };
        let guess = a[0] + f * (b[0] - a[0]);
        if (guess - s.phi).abs() > 0.1 {
            continue;
        }
        let phi = pb.correct_phi(guess, s.mu).unwrap_or(guess);
        if (phi - s.phi).abs() < 1e-7 {
            s.covered = true;
        }
    }
    // crossings in φ (near a turn in λ, e.g. the pitchfork seeds at φ = 0)
    let (plo, phi_hi) = if a[0] <= b[0] {
        (a[0], b[0])
    } else {
        (b[0], a[0])
    };
    for s in seeds.iter_mut().filter(|s| !s.covered) {
        if s.phi < plo || s.phi > phi_hi || phi_hi == plo {
            continue;
        }
        let f = (s.phi - a[0]) / (b[0] - a[0]);
        let guess = a[1] + f * (b[1] - a[1]);
        if (guess - s.mu).abs() > 0.1 {
            continue;
        }
        let mu = pb.correct_mu(s.phi, guess).unwrap_or(guess);
        if (mu - s.mu).abs() < 1e-7 {
            s.covered = true;
        }
    }
}

/// The bifurcation diagram of the constant-speed model's equilibria against `parameter` over
/// `range` = (λ_lo, λ_hi), the other parameters from `params`.
///
/// # Method
/// See the module documentation: trivial branch with its pitchforks, then pseudo-arclength
/// continuation of G = F/sin φ from every root at [`EquilibriumContinuationOptions::seeds`] values of λ,
/// folds by the sign change of the tangent's λ-component, refined by Newton on the augmented
/// system. The equilibria (hence the diagram) are the same for the self-balancing model
/// (2.1.51); only the stability labels are those of (2.2.9).
///
/// ## Requirements
/// λ_lo < λ_hi, finite; s_t ≥ 0 for [`ContinuationParameter::SpringStiffness`];
/// ζ_V ≥ 0 and s_t > 0 in `params` for [`ContinuationParameter::ZetaV`].
///
/// ## Reference
/// Thesis (2.1.47), (2.2.28), Fig 2.7; Keller (1977).
pub fn bifurcation_diagram(
    params: &Params,
    parameter: ContinuationParameter,
    range: (f64, f64),
    settings: &EquilibriumContinuationOptions,
) -> Result<BifurcationDiagram, NonlinearError> {
    params.validate()?;
    params.undamped_only("the equilibrium continuations (bifurcation diagrams)")?;
    let (lo, hi) = range;
    let name = parameter.name();
    finite(&format!("{name} lower bound"), lo)?;
    check(
        &format!("{name} upper bound"),
        hi,
        |v| v > lo,
        &format!("must exceed the lower bound {}", crate::fmt::num(lo)),
    )?;
    let big = crate::params::MAX_MAGNITUDE;
    for (end, v) in [("lower", lo), ("upper", hi)] {
        check(
            &format!("{name} {end} bound"),
            v,
            |v| v.abs() <= big,
            &format!(
                "the window must lie within ±{} (the parameters' largest magnitude)",
                crate::fmt::num(big)
            ),
        )?;
    }
    match parameter {
        ContinuationParameter::SpringStiffness => {
            check(
                "s_t lower bound",
                lo,
                |v| v >= 0.0,
                "the spring stiffness must be ≥ 0",
            )?;
        }
        ContinuationParameter::ZetaV => {
            check(
                "zeta_V lower bound",
                lo,
                |v| v >= 0.0,
                "ζ_V = m V²/s_t must be ≥ 0",
            )?;
            check(
                "s_t",
                params.s_t,
                |v| v > 0.0,
                "continuation in ζ_V needs s_t > 0 (ζ = energy/s_t, eq. 2.2.25)",
            )?;
        }
        ContinuationParameter::V => {}
    }
    let set = settings;
    check(
        "ds_min",
        set.ds_min,
        |v| v > 0.0,
        "the minimum step must be > 0",
    )?;
    check(
        "ds_max",
        set.ds_max,
        |v| v >= set.ds_min && v <= 1.0,
        "the maximum step must lie in [ds_min, 1]",
    )?;
    check(
        "ds",
        set.ds,
        |v| v >= set.ds_min && v <= set.ds_max,
        "the initial step must lie in [ds_min, ds_max]",
    )?;
    for (f, v, lim) in [
        ("max_points", set.max_points, 10_000_000usize),
        ("seeds", set.seeds, 100_000),
        ("trivial_points", set.trivial_points, 10_000_000),
    ] {
        if !(2..=lim).contains(&v) {
            return Err(NonlinearError::OutOfRange {
                field: f.into(),
                value: v as f64,
                allowed: format!("must lie in 2..={lim}"),
            });
        }
    }
    let groups = Groups::new(params);
    let pb = Problem {
        base: *params,
        groups,
        param: parameter,
        lo,
        hi,
        zeta_g: if params.s_t > 0.0 {
            params.m * params.g * params.h / params.s_t
        } else {
            0.0
        },
    };

    // --- pitchforks: G(0, μ) = F_φ(0, λ) = 0 ---
    // G(0, λ) is affine in s_t and ζ_V and monotone in |V|, so with a node at V = 0 every
    // scan interval holds at most one root and the sign test cannot miss one
    let n_scan = 512;
    let g0 = |mu: f64| pb.hval(0.0, mu).h;
    let mut nodes: Vec<f64> = (0..=n_scan).map(|i| i as f64 / n_scan as f64).collect();
    if parameter == ContinuationParameter::V && lo < 0.0 && hi > 0.0 {
        nodes.push(-lo / (hi - lo));
        nodes.sort_by(f64::total_cmp);
    }
    let mut pitchforks = Vec::new();
    let mut prev = (0.0, g0(0.0));
    let mut pf_mu = Vec::new();
    if prev.1 == 0.0 {
        pf_mu.push(0.0);
    }
    for &mu in &nodes[1..] {
        let v = g0(mu);
        if v == 0.0 {
            pf_mu.push(mu);
        } else if prev.1 * v < 0.0 {
            let m0 = brent(g0, prev.0, mu, prev.1, v);
            // polish by Newton on F_φ(0, λ) = 0 (the augmented system at φ = 0)
            let m1 = pb.correct_mu(0.0, m0).filter(|m| (m - m0).abs() < 1e-6);
            pf_mu.push(m1.unwrap_or(m0));
        }
        prev = (mu, v);
    }
    for &mu in &pf_mu {
        let v = pb.hval(0.0, mu);
        let lambda = pb.lambda(mu);
        let scale = pb.balance(lambda).scale();
        let (direction, sub) = if v.h_pp.abs() <= 1e-10 * scale {
            (PitchforkDirection::Degenerate, None)
        } else {
            // λ − λ_c ≈ −G_φφ φ² / (2 G_λ) on the branch
            let side = -v.h_pp / v.h_mu;
            (
                if side > 0.0 {
                    PitchforkDirection::Increasing
                } else {
                    PitchforkDirection::Decreasing
                },
                Some(v.h_pp > 0.0),
            )
        };
        pitchforks.push(SpecialPoint {
            kind: SpecialPointKind::Pitchfork,
            lambda,
            phi: 0.0,
            residual: v.h.abs(),
            direction: Some(direction),
            subcritical: sub,
        });
    }

    // --- trivial branch ---
    let mut lams: Vec<f64> = (0..set.trivial_points)
        .map(|i| pb.lambda(i as f64 / (set.trivial_points - 1) as f64))
        .collect();
    lams.extend(pitchforks.iter().map(|p| p.lambda));
    lams.sort_by(f64::total_cmp);
    lams.dedup();
    let trivial = EquilibriumBranch {
        kind: BranchKind::Trivial,
        points: lams.iter().map(|&l| pb.point(0.0, l)).collect(),
        start: StopReason::ParameterBound {
            lambda: lo,
            phi: 0.0,
        },
        end: StopReason::ParameterBound {
            lambda: hi,
            phi: 0.0,
        },
    };

    // --- seeds: every positive root at sampled λ, and the pitchforks ---
    let mut seeds = Vec::new();
    let mut buf = Vec::new();
    for k in 0..set.seeds {
        let mu = k as f64 / (set.seeds - 1) as f64;
        let bal = pb.balance(pb.lambda(mu));
        for (phi, _) in all_roots(&bal, &mut buf) {
            if phi > 0.0 {
                seeds.push(Seed {
                    phi,
                    mu,
                    covered: false,
                });
            }
        }
    }
    for &mu in &pf_mu {
        seeds.push(Seed {
            phi: 0.0,
            mu,
            covered: false,
        });
    }

    let mut branches = vec![trivial];
    let mut turn_pts: Vec<[f64; 2]> = Vec::new();
    let mut idx = 0;
    while idx < seeds.len() {
        if seeds[idx].covered {
            idx += 1;
            continue;
        }
        let start = [seeds[idx].phi, seeds[idx].mu];
        seeds[idx].covered = true;
        idx += 1;
        let Some(t0) = pb.tangent(start) else {
            let (lambda, phi) = (pb.lambda(start[1]), start[0]);
            let p = pb.point(phi, lambda);
            let stop = StopReason::SingularStart { lambda, phi };
            branches.push(EquilibriumBranch {
                kind: BranchKind::NonTrivial,
                points: vec![p],
                start: stop,
                end: stop,
            });
            continue;
        };
        let fwd = trace(&pb, start, t0, set, &mut seeds);
        let (bwd_pts, bwd_stop, bwd_turns) = if fwd.stop == StopReason::ClosedLoop {
            (Vec::new(), StopReason::ClosedLoop, Vec::new())
        } else {
            let b = trace(&pb, start, [-t0[0], -t0[1]], set, &mut seeds);
            (b.points, b.stop, b.turns)
        };
        turn_pts.extend(fwd.turns.iter().chain(bwd_turns.iter()));
        let mut xs: Vec<[f64; 2]> = bwd_pts.into_iter().rev().collect();
        xs.push(start);
        xs.extend(fwd.points);
        let crosses_zero = xs.iter().any(|p| p[0] < 0.0) && xs.iter().any(|p| p[0] > 0.0);
        let to_points = |sign: f64| -> Vec<BranchPoint> {
            xs.iter()
                .map(|p| pb.point(sign * p[0], pb.lambda(p[1])))
                .collect()
        };
        let mirror_stop = |s: StopReason| match s {
            StopReason::ParameterBound { lambda, phi } => {
                StopReason::ParameterBound { lambda, phi: -phi }
            }
            StopReason::LeftDomain { lambda, phi } => StopReason::LeftDomain { lambda, phi: -phi },
            StopReason::MaxPoints {
                points,
                lambda,
                phi,
            } => StopReason::MaxPoints {
                points,
                lambda,
                phi: -phi,
            },
            StopReason::StepTooSmall {
                lambda,
                phi,
                ds,
                ds_min,
            } => StopReason::StepTooSmall {
                lambda,
                phi: -phi,
                ds,
                ds_min,
            },
            StopReason::SingularStart { lambda, phi } => {
                StopReason::SingularStart { lambda, phi: -phi }
            }
            StopReason::ClosedLoop => StopReason::ClosedLoop,
            StopReason::Unconverged {
                lambda,
                phi,
                residual,
            } => StopReason::Unconverged {
                lambda,
                phi: -phi,
                residual,
            },
        };
        branches.push(EquilibriumBranch {
            kind: BranchKind::NonTrivial,
            points: to_points(1.0),
            start: bwd_stop,
            end: fwd.stop,
        });
        if !crosses_zero {
            branches.push(EquilibriumBranch {
                kind: BranchKind::NonTrivial,
                points: to_points(-1.0),
                start: mirror_stop(bwd_stop),
                end: mirror_stop(fwd.stop),
            });
        }
    }

    // --- folds: Newton on {G = 0, G_φ = 0} from each tangent turn ---
    let mut folds: Vec<SpecialPoint> = Vec::new();
    for tp in turn_pts {
        let Some((x, res)) = pb.locate_turn(tp) else {
            continue;
        };
        if !(0.0..=1.0).contains(&x[1]) || x[0].abs() > FRAC_PI_2 {
            continue;
        }
        if x[0].abs() < 1e-7 {
            continue; // a pitchfork, reported above
        }
        for sign in [1.0, -1.0] {
            let phi = sign * x[0];
            let lambda = pb.lambda(x[1]);
            if folds.iter().any(|f| {
                (f.phi - phi).abs() < 1e-8 && (f.lambda - lambda).abs() <= 1e-8 * (hi - lo)
            }) {
                continue;
            }
            folds.push(SpecialPoint {
                kind: SpecialPointKind::Fold,
                lambda,
                phi,
                residual: res,
                direction: None,
                subcritical: None,
            });
        }
    }
    folds.sort_by(|a, b| a.lambda.total_cmp(&b.lambda).then(a.phi.total_cmp(&b.phi)));
    // only points that are equilibria are reported: a pitchfork or fold off G = 0, or a
    // stretch of branch through such points, is dropped (cut with the reason)
    let rel = |phi: f64, lambda: f64| {
        let bal = pb.balance(lambda);
        bal.reduced(phi).0.abs() / bal.scale()
    };
    pitchforks.retain(|p| rel(0.0, p.lambda) <= RESIDUAL_TOL);
    folds.retain(|f| rel(f.phi, f.lambda) <= RESIDUAL_TOL);
    let branches = branches
        .into_iter()
        .flat_map(|b| match b.kind {
            // φ = 0 solves G = 0 exactly; `reduced` is G/φ, zero only at the pitchforks
            BranchKind::Trivial => vec![b],
            BranchKind::NonTrivial => split_unconverged(b, &rel),
        })
        .collect();
    Ok(BifurcationDiagram {
        parameter,
        lambda_range: range,
        branches,
        folds,
        pitchforks,
    })
}

/// The stretches of `b` whose points all have a relative residual within [`RESIDUAL_TOL`];
/// a cut end is [`StopReason::Unconverged`], and a stretch of one point is dropped unless
/// the branch was that one point.
fn split_unconverged(
    b: EquilibriumBranch,
    rel: &dyn Fn(f64, f64) -> f64,
) -> Vec<EquilibriumBranch> {
    let res: Vec<f64> = b.points.iter().map(|p| rel(p.phi, p.lambda)).collect();
    if res.iter().all(|&r| r <= RESIDUAL_TOL) {
        return vec![b];
    }
    let n = b.points.len();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if res[i] > RESIDUAL_TOL {
            i += 1;
            continue;
        }
        let j0 = i;
        while i < n && res[i] <= RESIDUAL_TOL {
            i += 1;
        }
        if i - j0 < 2 {
            continue;
        }
        let cut = |k: usize, next: usize| StopReason::Unconverged {
            lambda: b.points[k].lambda,
            phi: b.points[k].phi,
            residual: res[next],
        };
        out.push(EquilibriumBranch {
            kind: b.kind,
            points: b.points[j0..i].to_vec(),
            start: if j0 == 0 { b.start } else { cut(j0, j0 - 1) },
            end: if i == n { b.end } else { cut(i - 1, i) },
        });
    }
    out
}
