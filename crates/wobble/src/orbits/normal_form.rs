//! The Hopf normal form: the first Lyapunov coefficient ℓ₁ at a Hopf point, from the
//! centre-manifold reduction written with the characteristic matrix — not from orbits.
//!
//! # Method
//!
//! A delay equation (retarded or neutral) is written as
//!
//! ```text
//! M(d/dt) x(t) = F(y(t)),   y(t) = 𝒜 x_t,   F(0) = 0, F analytic,
//! ```
//!
//! with x ∈ ℝⁿ, M a polynomial in d/dt (λ for a first-order system, λ² for the skater's
//! tilt equation), and y ∈ ℝᵏ the arguments of the nonlinearity: linear functionals of the
//! history (x(t), x(t − τ), ẋ(t − τ), ẍ(t − τ), …) known through their action on
//! exponentials, 𝒜(e^{λ·}v) = A(λ) v e^{λt}. The characteristic matrix is
//! Δ(λ) = M(λ) − DF(0) A(λ); for the skater (3.4.3) it holds λ² e^{−λτ} (neutral).
//!
//! At a Hopf point Δ(iω) q = 0, p Δ(iω) = 0, |q| = 1, p Δ′(iω) q = 1. Put the centre
//! manifold x(t + s) = z(t + s) q + c.c. + ½ h₂₀ z² + h₁₁ z z̄ + … with
//! ż = iω z + c₁ z|z|² and z(t + s) = z e^{iωs}(1 + c₁ s |z|²) + O(|z|⁵) into the equation,
//! and use that the linear part maps e^{λs} v to Δ(λ) v and s e^{λs} v to Δ′(λ) v. Orders
//! z², z z̄, z² z̄ give
//!
//! ```text
//! h₂₀ = Δ(2iω)⁻¹ B(A(iω)q, A(iω)q),        h₁₁ = Δ(0)⁻¹ B(A(iω)q, A(−iω)q̄),
//! c₁  = ½ p [ C(a, a, ā) + B(ā, A(2iω) h₂₀) + 2 B(a, A(0) h₁₁) ],   a = A(iω) q,
//! ℓ₁  = Re c₁ / ω,
//! ```
//!
//! B and C the second and third derivatives of F at 0 (computed exactly with nested dual
//! numbers, [`crate::mechanics::Dual`]). This is the characteristic-matrix form of the
//! centre-manifold reduction used by DDE-BIFTOOL's normal-form routines for retarded
//! equations (Janssens 2010; Bosschaert, Janssens & Kuznetsov 2020); the derivation above
//! uses only that the equation is linear in the history's exponentials, so it holds for
//! the neutral skater too where the neutral difference operator is stable (|d̃| < 1), as
//! for the normal forms of neutral equations (Weedermann 2006).
//!
//! **Amplitude law.** With the parameter μ, λ(μ) the crossing root, ṙ = r(Re λ′ Δμ +
//! Re c₁ r²): orbits exist where −Re λ′ Δμ / Re c₁ > 0 and, since x ≈ 2 Re(z q),
//! max |x| ≈ 2|q| r = 2 √(−Re λ′ Δμ / Re c₁) (|q| = 1). ℓ₁ < 0: supercritical (soft loss
//! of stability, small stable orbits on the unstable side); ℓ₁ > 0: subcritical (hard).
//! For the skater G is odd (φ → −φ), so B = 0, the orbit has no even harmonics and the
//! law's relative error is O(Δμ).
//!
//! ## References
//!
//! - Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer 2004,
//!   §3.5 and §8.7 (ℓ₁ = Re c₁/ω, projection method).
//! - S. Janssens, *On a normalization technique for codimension two bifurcations of
//!   equilibria of delay differential equations*, MSc thesis, Utrecht 2010.
//! - M. M. Bosschaert, S. G. Janssens, Yu. A. Kuznetsov, *Switching to nonhyperbolic cycles
//!   from codimension two bifurcations of equilibria of delay differential equations*,
//!   SIAM J. Appl. Dyn. Syst. 19 (2020) 252–303.
//! - H. Weedermann, *Hopf bifurcation calculations for scalar neutral delay differential
//!   equations*, Nonlinearity 19 (2006) 2091–2102.

use super::error::{invalid, OrbitError};
use super::field::Field;
use super::hopf::check_scan;
use super::options::{check_orbit_parameter, validated_with, ContinuationParameter};
use super::orbit::field_of;
use super::skater_normal_form::HopfNormalForm;
use super::Criticality;
use crate::controller::{ControlLaw, Delay};
use crate::mechanics::{Dual, Scalar};
use crate::params::Params;
use num_complex::Complex64 as C;
use serde::Serialize;

/// A delay equation M(d/dt) x = F(A x_t) in the form the normal form needs (see the
/// module documentation). Matrices are row-major.
pub trait HopfSystem {
    /// n: the number of unknowns x.
    fn dim(&self) -> usize;
    /// k: the number of arguments y of the nonlinearity.
    fn arity(&self) -> usize;
    /// M(λ) and M′(λ), n × n.
    fn lhs(&self, lambda: C) -> (Vec<C>, Vec<C>);
    /// A(λ) and A′(λ), k × n: the arguments of F for x = e^{λt} v are A(λ) v e^{λt}.
    fn arguments(&self, lambda: C) -> (Vec<C>, Vec<C>);
    /// F(y) ∈ ℝⁿ, with F(0) = 0, in any scalar (for exact derivatives).
    fn nonlinearity<T: Scalar>(&self, y: &[T], out: &mut [T]);
}

/// F's Taylor coefficients at 0: Jacobian (n × k), Hessian (n × k × k), third
/// derivative (n × k × k × k), exact (nested dual numbers).
#[derive(Debug, Clone)]
struct Taylor {
    n: usize,
    k: usize,
    jac: Vec<f64>,
    hess: Vec<f64>,
    third: Vec<f64>,
}

type D3 = Dual<Dual<Dual<f64>>>;

fn seed(v: f64, e1: f64, e2: f64, e3: f64) -> D3 {
    // outer ε₁, middle ε₂, inner ε₃
    Dual::new(
        Dual::new(Dual::new(v, e3), Dual::new(e2, 0.0)),
        Dual::new(Dual::new(e1, 0.0), Dual::new(0.0, 0.0)),
    )
}

impl Taylor {
    fn of<S: HopfSystem>(s: &S) -> Self {
        let (n, k) = (s.dim(), s.arity());
        let mut jac = vec![0.0; n * k];
        let mut hess = vec![0.0; n * k * k];
        let mut third = vec![0.0; n * k * k * k];
        let mut out = vec![D3::cst(0.0); n];
        for i in 0..k {
            for j in i..k {
                for l in j..k {
                    let y: Vec<D3> = (0..k)
                        .map(|m| {
                            let d = |a: usize| if a == m { 1.0 } else { 0.0 };
                            seed(0.0, d(i), d(j), d(l))
                        })
                        .collect();
                    s.nonlinearity(&y, &mut out);
                    for (r, o) in out.iter().enumerate() {
                        // ε₁ε₂ε₃: ∂³F/∂y_i∂y_j∂y_l; ε₁ε₂: ∂²/∂y_i∂y_j; ε₁: ∂/∂y_i
                        let t = o.e.e.e;
                        for (a, b, c) in perms(i, j, l) {
                            third[((r * k + a) * k + b) * k + c] = t;
                        }
                        if l == j {
                            let h = o.e.e.v;
                            hess[(r * k + i) * k + j] = h;
                            hess[(r * k + j) * k + i] = h;
                        }
                        if j == i && l == i {
                            jac[r * k + i] = o.e.v.v;
                        }
                    }
                }
            }
        }
        Taylor {
            n,
            k,
            jac,
            hess,
            third,
        }
    }

    fn b(&self, u: &[C], v: &[C]) -> Vec<C> {
        let k = self.k;
        (0..self.n)
            .map(|r| {
                let mut s = C::new(0.0, 0.0);
                for i in 0..k {
                    for j in 0..k {
                        s += self.hess[(r * k + i) * k + j] * u[i] * v[j];
                    }
                }
                s
            })
            .collect()
    }

    fn c(&self, u: &[C], v: &[C], w: &[C]) -> Vec<C> {
        let k = self.k;
        (0..self.n)
            .map(|r| {
                let mut s = C::new(0.0, 0.0);
                for i in 0..k {
                    for j in 0..k {
                        for l in 0..k {
                            s += self.third[((r * k + i) * k + j) * k + l] * u[i] * v[j] * w[l];
                        }
                    }
                }
                s
            })
            .collect()
    }
}

fn perms(i: usize, j: usize, l: usize) -> [(usize, usize, usize); 6] {
    [
        (i, j, l),
        (i, l, j),
        (j, i, l),
        (j, l, i),
        (l, i, j),
        (l, j, i),
    ]
}

/// y = A v (A is rows × cols, row-major).
fn mat_vec(a: &[C], rows: usize, v: &[C]) -> Vec<C> {
    let cols = v.len();
    (0..rows)
        .map(|r| (0..cols).map(|c| a[r * cols + c] * v[c]).sum())
        .collect()
}

/// Δ(λ) = M(λ) − J A(λ) and Δ′(λ) = M′(λ) − J A′(λ).
fn characteristic<S: HopfSystem>(s: &S, t: &Taylor, lambda: C) -> (Vec<C>, Vec<C>) {
    let (n, k) = (t.n, t.k);
    let (mut d, mut dd) = s.lhs(lambda);
    let (a, da) = s.arguments(lambda);
    for r in 0..n {
        for c in 0..n {
            let (mut x, mut y) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
            for m in 0..k {
                x += t.jac[r * k + m] * a[m * n + c];
                y += t.jac[r * k + m] * da[m * n + c];
            }
            d[r * n + c] -= x;
            dd[r * n + c] -= y;
        }
    }
    (d, dd)
}

/// LU with full pivoting of an n × n complex matrix: (LU, row perm, col perm).
fn lu_full(mut a: Vec<C>, n: usize) -> (Vec<C>, Vec<usize>, Vec<usize>) {
    let mut rp: Vec<usize> = (0..n).collect();
    let mut cp: Vec<usize> = (0..n).collect();
    for kk in 0..n {
        let (mut bi, mut bj, mut bm) = (kk, kk, -1.0);
        for i in kk..n {
            for j in kk..n {
                let m = a[i * n + j].norm();
                if m > bm {
                    (bi, bj, bm) = (i, j, m);
                }
            }
        }
        if bi != kk {
            for j in 0..n {
                a.swap(kk * n + j, bi * n + j);
            }
            rp.swap(kk, bi);
        }
        if bj != kk {
            for i in 0..n {
                a.swap(i * n + kk, i * n + bj);
            }
            cp.swap(kk, bj);
        }
        let piv = a[kk * n + kk];
        if piv.norm() == 0.0 {
            continue;
        }
        for i in kk + 1..n {
            let f = a[i * n + kk] / piv;
            a[i * n + kk] = f;
            for j in kk + 1..n {
                let u = a[kk * n + j];
                a[i * n + j] -= f * u;
            }
        }
    }
    (a, rp, cp)
}

/// The null vector of a (numerically) singular n × n matrix: full-pivoting LU, last
/// unknown 1, back substitution; normalised |v| = 1 with its largest entry real > 0.
fn null_vector(a: &[C], n: usize) -> Vec<C> {
    let (lu, _rp, cp) = lu_full(a.to_vec(), n);
    let mut y = vec![C::new(0.0, 0.0); n];
    y[n - 1] = C::new(1.0, 0.0);
    for i in (0..n - 1).rev() {
        let mut s = C::new(0.0, 0.0);
        for j in i + 1..n {
            s -= lu[i * n + j] * y[j];
        }
        y[i] = s / lu[i * n + i];
    }
    let mut v = vec![C::new(0.0, 0.0); n];
    for (j, &c) in cp.iter().enumerate() {
        v[c] = y[j];
    }
    let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    let big = v.iter().copied().fold(
        C::new(0.0, 0.0),
        |m, z| if z.norm() > m.norm() { z } else { m },
    );
    let phase = big.conj() / big.norm();
    v.iter().map(|z| z * phase / norm).collect()
}

/// Solve a x = b (n × n complex, full pivoting); `None` if singular relative to `scale`.
fn solve_c(a: &[C], n: usize, b: &[C]) -> Option<Vec<C>> {
    let scale = a.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let (lu, rp, cp) = lu_full(a.to_vec(), n);
    if (0..n).any(|i| !(lu[i * n + i].norm() > 1e-12 * scale)) {
        return None;
    }
    let mut y: Vec<C> = rp.iter().map(|&r| b[r]).collect();
    for i in 0..n {
        for j in 0..i {
            let f = lu[i * n + j];
            let yj = y[j];
            y[i] -= f * yj;
        }
    }
    for i in (0..n).rev() {
        let mut s = y[i];
        for j in i + 1..n {
            s -= lu[i * n + j] * y[j];
        }
        y[i] = s / lu[i * n + i];
    }
    let mut x = vec![C::new(0.0, 0.0); n];
    for (j, &c) in cp.iter().enumerate() {
        x[c] = y[j];
    }
    Some(x)
}

/// The normal-form coefficients at a Hopf point ±iω of a [`HopfSystem`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NormalForm {
    /// ω [rad/s].
    pub omega: f64,
    /// c₁ of ż = iωz + c₁ z|z|² (|q| = 1, p Δ′(iω) q = 1), real part.
    pub c1_re: f64,
    /// c₁, imaginary part (the amplitude-dependence of the frequency).
    pub c1_im: f64,
    /// ℓ₁ = Re c₁ / ω: < 0 supercritical, > 0 subcritical.
    pub lyapunov_coefficient: f64,
    /// |Δ(iω) q| relative to the size of Δ's terms, |M(iω)| + |J||A(iω)|: how singular
    /// Δ(iω) is (≈ 0 at a Hopf point).
    pub null_residual: f64,
    /// q (|q| = 1) as (re, im) pairs.
    #[serde(skip)]
    pub q: Vec<C>,
    /// p (p Δ′(iω) q = 1).
    #[serde(skip)]
    pub p: Vec<C>,
}

impl NormalForm {
    /// ℓ₁ with q normalised to q_i = 1 instead of |q| = 1 (c₁ scales with |q|²): the
    /// value comparable between formulations with different unknowns (e.g. the skater's
    /// tilt equation, q = 1 in φ, against the damped system's (σ, φ, β), i = 1).
    pub fn lyapunov_coefficient_in(&self, i: usize) -> f64 {
        self.q
            .get(i)
            .map_or(f64::NAN, |qi| self.lyapunov_coefficient / qi.norm_sqr())
    }
}

/// The first Lyapunov coefficient of `sys` at the purely imaginary pair ±iω.
///
/// Errors if Δ(iω) is not singular (relative residual above `1e-6`: ±iω is not a root),
/// if p Δ′(iω) q = 0 (a multiple root) or if Δ(2iω) or Δ(0) is singular (a resonance:
/// 2iω or 0 is a root too).
pub fn normal_form<S: HopfSystem>(sys: &S, omega: f64) -> Result<NormalForm, OrbitError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(invalid(
            "omega",
            omega,
            "a finite Hopf frequency ω > 0 rad/s",
        ));
    }
    let t = Taylor::of(sys);
    let n = t.n;
    let iw = C::new(0.0, omega);
    let (d1, dd1) = characteristic(sys, &t, iw);
    let q = null_vector(&d1, n);
    let dq = mat_vec(&d1, n, &q);
    // the size of Δ(iω)'s terms, |M(iω)| + |J| |A(iω)| (Δ itself is ≈ 0 there)
    let scale = {
        let (m, _) = sys.lhs(iw);
        let (a, _) = sys.arguments(iw);
        let mut s = m.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for r in 0..n {
            for c in 0..n {
                let x: f64 = (0..t.k)
                    .map(|j| t.jac[r * t.k + j].abs() * a[j * n + c].norm())
                    .sum();
                s = s.max(x);
            }
        }
        s.max(1e-300)
    };
    let null_residual = dq.iter().map(|z| z.norm()).fold(0.0, f64::max) / scale;
    if !(null_residual <= 1e-6) {
        return Err(invalid(
            "omega",
            omega,
            format!(
                "±iω is not a characteristic root: |Δ(iω)q| relative to Δ's terms = {null_residual:.2e} \
                 (a Hopf point needs ≤ 1e-6)"
            ),
        ));
    }
    // left null vector: null vector of Δ(iω)ᵀ
    let d1t: Vec<C> = (0..n * n).map(|i| d1[(i % n) * n + i / n]).collect();
    let pl = null_vector(&d1t, n);
    let dq1 = mat_vec(&dd1, n, &q);
    let norm: C = pl.iter().zip(&dq1).map(|(a, b)| a * b).sum();
    if !(norm.norm() > 1e-12 * scale) {
        return Err(invalid(
            "omega",
            omega,
            "p Δ′(iω) q = 0: iω is a multiple root (not a generic Hopf point)",
        ));
    }
    let p: Vec<C> = pl.iter().map(|z| z / norm).collect();
    let k = t.k;
    let (a1, _) = sys.arguments(iw);
    let a = mat_vec(&a1, k, &q);
    let ab: Vec<C> = a.iter().map(|z| z.conj()).collect();
    let resonance = |what: &str| {
        invalid(
            "omega",
            omega,
            format!("Δ({what}) is singular: a resonance, no generic Hopf normal form"),
        )
    };
    let (d2, _) = characteristic(sys, &t, 2.0 * iw);
    let h20 = solve_c(&d2, n, &t.b(&a, &a)).ok_or_else(|| resonance("2iω"))?;
    let (d0, _) = characteristic(sys, &t, C::new(0.0, 0.0));
    let h11 = solve_c(&d0, n, &t.b(&a, &ab)).ok_or_else(|| resonance("0"))?;
    let y20 = mat_vec(&sys.arguments(2.0 * iw).0, k, &h20);
    let y11 = mat_vec(&sys.arguments(C::new(0.0, 0.0)).0, k, &h11);
    let cc = t.c(&a, &a, &ab);
    let b1 = t.b(&ab, &y20);
    let b2 = t.b(&a, &y11);
    let c1: C = (0..n)
        .map(|r| 0.5 * p[r] * (cc[r] + b1[r] + 2.0 * b2[r]))
        .sum();
    Ok(NormalForm {
        omega,
        c1_re: c1.re,
        c1_im: c1.im,
        lyapunov_coefficient: c1.re / omega,
        null_residual,
        q,
        p,
    })
}

/// The delayed skater's tilt equation (3.4.3a–b) as a [`HopfSystem`]: n = 1 (φ),
/// M(λ) = λ², arguments y = (φ, m, ṁ) with m = p φ(t−τ) + d φ̇(t−τ),
/// ṁ = p φ̇(t−τ) + d φ̈(t−τ): A(λ) = (1, (p + dλ) e^{−λτ}, λ (p + dλ) e^{−λτ}).
///
/// The skater's other linear laws (issue 27) — separate reflex delays, m = p φ(t−τ_P) +
/// d φ̇(t−τ_D), or a distributed delay, m = ∫ K(s) (p φ + d φ̇)(t − s) ds with the gamma
/// or window kernel — feed the same G(φ, m, ṁ) (the tilt equation sees the torque and its
/// rate only; m is a linear functional of φ's history): only the arguments change, to
/// A(λ) = (1, C(λ), λ C(λ)) with the law's transfer function C = m̂/φ̂ and its derivative
/// ([`ControlLaw::transfer`]: p e^{−λτ_P} + dλ e^{−λτ_D}, or (p + dλ) K(λ)). Δ(λ) =
/// λ² − G_φ − (G_m + G_ṁ λ) C(λ) is then the law's characteristic function (up to the sign
/// of its terms), and the reduction of the module documentation holds as it stands: it
/// uses only that the linear part maps exponentials to Δ (for separate delays the neutral
/// term is d̃ e^{−λτ_D}, stable for |d̃| < 1 as with one delay; a kernel makes it retarded).
#[derive(Debug, Clone, Copy)]
pub struct SkaterTilt {
    field: Field,
    /// The law when it is not (3.4.1)'s one fixed delay: its transfer function gives the
    /// arguments. `None`: the one τ, (p + dλ) e^{−λτ} as written above.
    law: Option<ControlLaw>,
}

impl SkaterTilt {
    /// From validated parameters of the delayed PD skater (τ > 0, s_t > 0), with the
    /// parameters' law: one delay, separate delays τ_P, τ_D, or a kernel (no limits: G
    /// would not be the unlimited one).
    pub fn new(p: &Params) -> Result<Self, OrbitError> {
        p.validate()?;
        p.undamped_only("the Hopf normal form of the neutral skater (use DampedSkater)")?;
        // what the normal form takes is the capability table's hopf row (no limits: G
        // would not be the unlimited one), refused in its one line
        crate::capability::require(
            crate::capability::Analysis::Hopf,
            crate::ModelKind::DelayedPd,
            p,
        )
        .map_err(crate::error::ParamError::from)?;
        let law = p.control_law()?;
        let law = match law.delay {
            Delay::Fixed { .. } => None,
            _ => Some(law),
        };
        Ok(SkaterTilt {
            field: field_of(p)?,
            law,
        })
    }
}

impl HopfSystem for SkaterTilt {
    fn dim(&self) -> usize {
        1
    }
    fn arity(&self) -> usize {
        3
    }
    fn lhs(&self, l: C) -> (Vec<C>, Vec<C>) {
        (vec![l * l], vec![2.0 * l])
    }
    fn arguments(&self, l: C) -> (Vec<C>, Vec<C>) {
        let (m, dm) = match &self.law {
            None => {
                let (p, d, tau) = (self.field.p, self.field.d, self.field.tau);
                let e = (-l * tau).exp();
                let m = (p + d * l) * e;
                (m, d * e - tau * m)
            }
            Some(law) => law.transfer(l),
        };
        let md = l * m;
        let dmd = m + l * dm;
        (
            vec![C::new(1.0, 0.0), m, md],
            vec![C::new(0.0, 0.0), dm, dmd],
        )
    }
    fn nonlinearity<T: Scalar>(&self, y: &[T], out: &mut [T]) {
        out[0] = self.field.g(y[0], y[1], y[2]);
    }
}

/// The delayed skater on damped trucks (c_t > 0, issue 16 item 1) as a [`HopfSystem`]:
/// the retarded system in x = (σ, φ, β), M(λ) = λI, arguments y = (σ, φ, β, σ(t−τ),
/// φ(t−τ)), F = (F₀(φ, β, m) + F₁(φ, β) ν, σ, ν) with m = p φ(t−τ) + d σ(t−τ) and
/// ν = β̇ = (m − S(β))/ε, ε = c_t/s_t (see [`crate::model::Controlled`]).
#[derive(Debug, Clone, Copy)]
pub struct DampedSkater {
    field: Field,
    eps: f64,
}

impl DampedSkater {
    /// From validated parameters with c_t > 0 (τ > 0, s_t > 0).
    pub fn new(p: &Params) -> Result<Self, OrbitError> {
        p.validate()?;
        if !(p.c_t > 0.0) {
            return Err(invalid("c_t", p.c_t, "c_t > 0 N m s for the damped skater"));
        }
        let mut undamped = *p;
        undamped.c_t = 0.0;
        Ok(DampedSkater {
            field: field_of(&undamped)?,
            eps: p.c_t / p.s_t,
        })
    }
}

impl HopfSystem for DampedSkater {
    fn dim(&self) -> usize {
        3
    }
    fn arity(&self) -> usize {
        5
    }
    fn lhs(&self, l: C) -> (Vec<C>, Vec<C>) {
        let (z, o) = (C::new(0.0, 0.0), C::new(1.0, 0.0));
        (
            vec![l, z, z, z, l, z, z, z, l],
            vec![o, z, z, z, o, z, z, z, o],
        )
    }
    fn arguments(&self, l: C) -> (Vec<C>, Vec<C>) {
        let (z, o) = (C::new(0.0, 0.0), C::new(1.0, 0.0));
        let e = (-l * self.field.tau).exp();
        let de = -self.field.tau * e;
        (
            vec![o, z, z, z, o, z, z, z, o, e, z, z, z, e, z],
            vec![z, z, z, z, z, z, z, z, z, de, z, z, z, de, z],
        )
    }
    fn nonlinearity<T: Scalar>(&self, y: &[T], out: &mut [T]) {
        let f = &self.field;
        let m = T::cst(f.p) * y[4] + T::cst(f.d) * y[3];
        let nu = (m - f.spring_torque(y[2])) / T::cst(self.eps);
        let (f0, f1) = f.f0_f1(y[1], y[2], m);
        out[0] = f0 + f1 * nu;
        out[1] = y[0];
        out[2] = nu;
    }
}

/// det Δ(λ) of a [`HopfSystem`] (Gaussian elimination), for locating its Hopf points.
pub fn characteristic_determinant<S: HopfSystem>(sys: &S, lambda: C) -> C {
    let t = Taylor::of(sys);
    let n = t.n;
    let (d, _) = characteristic(sys, &t, lambda);
    let (lu, rp, cp) = lu_full(d, n);
    let sign = |p: &[usize]| {
        let mut v = p.to_vec();
        let mut s = 1.0;
        for i in 0..v.len() {
            while v[i] != i {
                let j = v[i];
                v.swap(i, j);
                s = -s;
            }
        }
        s
    };
    (0..n).map(|i| lu[i * n + i]).product::<C>() * sign(&rp) * sign(&cp)
}

/// The damped skater's Hopf point in `param` near (`value`, `omega`) — Newton's method on
/// det Δ(iω) = 0 in (value, ω) — and its first Lyapunov coefficient ℓ₁.
/// Returns (value, ω, normal form).
pub fn damped_normal_form(
    base: &Params,
    param: ContinuationParameter,
    value: f64,
    omega: f64,
) -> Result<(f64, f64, NormalForm), OrbitError> {
    check_orbit_parameter(param)?;
    let at = |v: f64| validated_with(param, base, v);
    let det = |v: f64, w: f64| -> Result<C, OrbitError> {
        let s = DampedSkater::new(&at(v)?)?;
        Ok(characteristic_determinant(&s, C::new(0.0, w)))
    };
    let (mut v, mut w) = (value, omega);
    for _ in 0..50 {
        let f = det(v, w)?;
        let (hv, hw) = (1e-7 * v.abs().max(1e-3), 1e-7 * w.abs().max(1e-3));
        let fv = (det(v + hv, w)? - det(v - hv, w)?) / (2.0 * hv);
        let fw = (det(v, w + hw)? - det(v, w - hw)?) / (2.0 * hw);
        // [fv.re fw.re; fv.im fw.im] (dv, dw) = −(f.re, f.im)
        let j = fv.re * fw.im - fw.re * fv.im;
        if !(j.abs() > 0.0) {
            break;
        }
        let dv = -(f.re * fw.im - fw.re * f.im) / j;
        let dw = -(fv.re * f.im - f.re * fv.im) / j;
        v += dv;
        w += dw;
        if dv.abs() <= 1e-12 * v.abs().max(1e-3) && dw.abs() <= 1e-12 * w.abs() {
            let nf = normal_form(&DampedSkater::new(&at(v)?)?, w)?;
            return Ok((v, w, nf));
        }
    }
    Err(OrbitError::NoHopf {
        param: param.key(),
        from: value,
        to: value,
        detail: "Newton's method on det Δ(iω) = 0 did not converge from the given guess".into(),
    })
}

/// The damped skater's Hopf points in `param` over [from, to] (`scan` samples of the
/// rightmost root of the (σ, φ, β) linearisation, [`crate::linear::local_stability`]; each
/// crossing refined by [`damped_normal_form`]) with ℓ₁ normalised to q_φ = 1, so that it
/// compares with the neutral skater's; Re λ′ from the refined Hopf point's neighbours.
pub fn damped_normal_forms(
    base: &Params,
    param: ContinuationParameter,
    from: f64,
    to: f64,
    scan: usize,
) -> Result<Vec<HopfNormalForm>, OrbitError> {
    check_scan(from, to, scan)?;
    check_orbit_parameter(param)?;
    let at = |v: f64| validated_with(param, base, v);
    let root = |v: f64| -> Result<Option<C>, OrbitError> {
        let s = crate::linear::local_stability(crate::ModelKind::DelayedPd, &at(v)?)?;
        Ok(s.rightmost_roots.first().copied())
    };
    let mut prev: Option<(f64, C)> = None;
    let mut out: Vec<HopfNormalForm> = Vec::new();
    for i in 0..scan {
        let v = from + (to - from) * i as f64 / (scan - 1) as f64;
        let Some(z) = root(v)? else {
            prev = None;
            continue;
        };
        if let Some((va, za)) = prev {
            let complex = za.im.abs() > 1e-8 && z.im.abs() > 1e-8;
            if complex && (za.re >= 0.0) != (z.re >= 0.0) {
                // secant guess for the crossing, then Newton in (value, ω)
                let s = za.re / (za.re - z.re);
                let (v0, w0) = (
                    va + s * (v - va),
                    za.im.abs() + s * (z.im.abs() - za.im.abs()),
                );
                // a failed refinement is reported over the interval asked, naming the
                // crossing the scan found
                let (vh, w, nf) = damped_normal_form(base, param, v0, w0).map_err(|e| match e {
                    OrbitError::NoHopf { detail, .. } => OrbitError::NoHopf {
                        param: param.key(),
                        from,
                        to,
                        detail: format!(
                            "the scan found a crossing near {} = {}, but {detail}",
                            param.key(),
                            wobble_fmt::num(v0)
                        ),
                    },
                    e => e,
                })?;
                let h = 1e-6 * vh.abs().max(1e-3);
                let re =
                    |x: f64| -> Result<f64, OrbitError> { Ok(root(x)?.map_or(f64::NAN, |z| z.re)) };
                let speed = (re(vh + h)? - re(vh - h)?) / (2.0 * h);
                let qphi = nf.q[1].norm_sqr();
                let (c1r, c1i) = (nf.c1_re / qphi, nf.c1_im / qphi);
                let l1 = nf.lyapunov_coefficient_in(1);
                out.push(HopfNormalForm {
                    param,
                    value: vh,
                    omega: w,
                    period: 2.0 * std::f64::consts::PI / w,
                    crossing_speed: speed,
                    d_tilde: 0.0,
                    c1: (c1r, c1i),
                    lyapunov_coefficient: l1,
                    criticality: if !l1.is_finite() || l1 == 0.0 {
                        Criticality::Undetermined
                    } else if l1 < 0.0 {
                        Criticality::Supercritical
                    } else {
                        Criticality::Subcritical
                    },
                    kappa: -c1r / (4.0 * speed),
                    null_residual: nf.null_residual,
                });
            }
        }
        prev = Some((v, z));
    }
    if out.is_empty() {
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from,
            to,
            detail: "the rightmost characteristic pair of the damped skater does not cross \
                     the imaginary axis there"
                .into(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn taylor_tensors_match_finite_differences() {
        let p = crate::cases::get("E.4").unwrap().params;
        let s = SkaterTilt::new(&p).unwrap();
        let t = Taylor::of(&s);
        let g = |y: [f64; 3]| s.field.g(y[0], y[1], y[2]);
        // G(0) = 0, and the first derivatives equal Field::eval's hand-written partials
        let v = s.field.eval(0.0, 0.0, 0.0);
        assert_eq!(g([0.0; 3]), 0.0);
        assert!((t.jac[0] - v.g_phi).abs() < 1e-12);
        assert!((t.jac[1] - v.g_m).abs() < 1e-12);
        assert!((t.jac[2] - v.g_mdot).abs() < 1e-12);
        // third derivatives against a central 3rd difference (error O(h²) ≈ 1e-5 rel.)
        let h = 1e-2;
        for (i, j, l) in [(0, 0, 0), (0, 1, 2), (1, 1, 2), (2, 2, 1)] {
            let mut acc = 0.0;
            for (si, sj, sl) in [
                (1.0, 1.0, 1.0),
                (1.0, 1.0, -1.0),
                (1.0, -1.0, 1.0),
                (-1.0, 1.0, 1.0),
                (1.0, -1.0, -1.0),
                (-1.0, 1.0, -1.0),
                (-1.0, -1.0, 1.0),
                (-1.0, -1.0, -1.0),
            ] {
                let mut y = [0.0; 3];
                y[i] += si * h;
                y[j] += sj * h;
                y[l] += sl * h;
                acc += si * sj * sl * g(y);
            }
            let fd = acc / (8.0 * h * h * h);
            let ex = t.third[(i * 3 + j) * 3 + l];
            assert!(
                (fd - ex).abs() < 1e-3 * (1.0 + ex.abs()),
                "{i}{j}{l}: {fd} vs {ex}"
            );
        }
        // G is odd: the Hessian vanishes at 0
        assert!(t.hess.iter().all(|h| h.abs() < 1e-14));
    }
}
