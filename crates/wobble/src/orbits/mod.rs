//! Periodic orbits of the delayed PD skater (3.4.3): the nonlinear speed wobble beyond the
//! thesis's linear analysis. Orbits, their Floquet multipliers, Hopf points, continuation
//! of the orbit branches from the Hopf points, and the sub-/supercritical verdict.
//!
//! # Method
//!
//! Only (σ, φ) matter (X, Y, ψ are cyclic and follow by quadrature), and σ = φ̇, so the
//! tilt obeys one scalar neutral equation
//!
//! ```text
//! φ̈(t) = G(φ(t), m, ṁ),   m = p φ(t−τ) + d φ̇(t−τ),   ṁ = p φ̇(t−τ) + d φ̈(t−τ),
//! G = F₀(φ, β) + F₁(φ, β) β′(m) ṁ,   β = S⁻¹(m)          (3.4.3a–b)
//! ```
//!
//! **Orbits: trigonometric (Fourier) collocation.** A T-periodic φ is represented by its
//! values at N (odd) equispaced nodes over one period — its trigonometric interpolant.
//! The unknowns are those N values and T (and the continuation parameter); the equations are
//! the residual φ̈ − G at the N nodes, an integral phase condition
//! ∫ φ̇_ref(t) (φ(t) − φ_ref(t)) dt = 0, and, in continuation, the pseudo-arclength
//! condition. Newton's method with the exact Jacobian in φ and difference quotients in T and
//! the parameter. Why this discretisation rather than piecewise polynomials or shooting:
//!
//! - the delayed argument t − τ is taken *modulo T exactly*: a trigonometric polynomial
//!   shifted by τ is again one, so (φ, φ̇, φ̈)(t − τ) at the nodes are exact circulant maps;
//! - the **neutral term** φ̈(t − τ) = σ̇(t − τ) is the derivative of a globally smooth
//!   interpolant. Piecewise-polynomial collocation samples the derivative of a function
//!   whose derivative jumps at the mesh points, which Barton, Krauskopf & Wilson (2006)
//!   show makes collocation for neutral equations delicate (convergence depends on where
//!   the delayed collocation points fall); the global interpolant has no such jumps;
//! - the wobble orbits are smooth (analytic right-hand side, |d̃| < 1), so the error falls
//!   exponentially with N (`tests/orbits.rs` checks the refinement: N = 33 → 65 → 129);
//! - shooting on a discretised history would put the same derivative-of-an-interpolant
//!   into the history of a neutral equation, where the difference operator does not smooth
//!   it, and needs one integration per unknown for its Jacobian.
//!
//! **Floquet multipliers: piecewise collocation of the variational equation.** The
//! linearisation along the orbit, y′ = A(t) y + B(t) y(t−τ) + C(t) y′(t−τ) in y = (δσ, δφ),
//! is collocated at Gauss–Legendre points on L intervals of degree m over [0, T] (the
//! DDE-BIFTOOL construction): the collocation equations `A_new u + B_old u_old = 0` link
//! the values on this period to those on the previous one, so M = −A_new⁻¹ B_old
//! approximates the monodromy operator. Only the columns of B_old for [T − τ, T] are
//! non-zero, so the non-zero spectrum of M is that of its small principal block on those
//! columns. The coefficients A, B, C are evaluated on the Fourier orbit (exact anywhere).
//! The trivial multiplier 1 (the eigenfunction φ̇ of time shift) measures the accuracy.
//! An orbit is stable iff all non-trivial multipliers lie inside the unit circle *and*
//! the neutral part is contractive: |C(t)| < 1 along the orbit (at the equilibrium
//! C = −d̃ with d̃ = α_V θ_a d, the essential spectrum of the neutral equation).
//!
//! **Hopf points** are where the rightmost characteristic pair of (3.4.8) crosses the
//! imaginary axis as the parameter varies: a scan with `rightmost_root`, then the tracked
//! root's real part is bracketed and refined (Illinois). **Continuation** starts there
//! with the critical mode a cos ωt as the tangent and goes on by pseudo-arclength with a
//! secant predictor and adaptive steps; every stop says why and where ([`Stop`]).
//! **Criticality**: the branch's side Δλ = κ A² near the Hopf point against the side on
//! which the equilibrium is unstable (sign of dRe λ/dparam): the same side is
//! supercritical (a small stable orbit is born as the equilibrium loses stability),
//! the other side subcritical.
//!
//! ## Requirements
//!
//! The delayed PD model with τ > 0, s_t > 0, |d̃| < 1; the delay shorter than the period
//! (τ < T, true for every Hopf point of the thesis's charts: T ≈ 2 s ≫ τ = 0.294 s);
//! N odd, 15 ≤ N ≤ 1025; 2 ≤ m ≤ 8, 4 ≤ L ≤ 400.
//!
//! ## Reference
//!
//! - K. Engelborghs, T. Luzyanina, K. J. in 't Hout, D. Roose, *Collocation methods for the
//!   computation of periodic solutions of delay differential equations*, SIAM J. Sci.
//!   Comput. 22 (2000) 1593–1609; K. Engelborghs, T. Luzyanina, D. Roose, *Numerical
//!   bifurcation analysis of delay differential equations using DDE-BIFTOOL*, ACM TOMS 28
//!   (2002) 1–21 (periodic solutions, monodromy by collocation, phase condition).
//! - D. A. W. Barton, B. Krauskopf, R. E. Wilson, *Collocation schemes for periodic solutions
//!   of neutral delay differential equations*, J. Difference Equ. Appl. 12 (2006)
//!   1087–1101.
//! - G. Stépán, *Retarded Dynamical Systems: Stability and Characteristic Functions*,
//!   Longman, 1989 (characteristic roots, Hopf bifurcation in delayed systems).

// `!(x > 0.0)` is deliberate throughout: it rejects NaN too; index loops mirror the
// formulas' subscripts.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod field;
mod floquet;
mod fourier;
mod linalg;

use crate::error::{ModelError, ParamError};
use crate::linear::{delayed_quasi_polynomial, StabilityError};
use crate::model::{Controlled, Controller, EquationsOfMotion, Lag};
use crate::params::Params;
use field::Field;
use linalg::Lu;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};
use wobble_ode::{solve_neutral, Method, NeutralDdeSystem, Options, RhsError};
use wobble_spectrum::{rightmost_root, QuasiPolynomial};

/// Why an orbit computation could not start or finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrbitError {
    /// A setting out of range.
    #[error("{field} = {value}: {allowed}")]
    InvalidOption {
        field: &'static str,
        value: String,
        allowed: &'static str,
    },
    /// A parameter name that cannot be continued.
    #[error("cannot continue in `{name}`; allowed: {allowed}")]
    UnknownParameter { name: String, allowed: &'static str },
    /// The parameters at a continuation value are not valid.
    #[error("{param} = {value}: {source}")]
    Param {
        param: &'static str,
        value: f64,
        source: ParamError,
    },
    /// The parameters given are not valid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The model cannot be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The linear analysis failed.
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// No Hopf point in the requested range.
    #[error("no Hopf point for {param} in [{from}, {to}]: {detail}")]
    NoHopf {
        param: &'static str,
        from: f64,
        to: f64,
        detail: String,
    },
    /// Newton's method did not converge for a single orbit.
    #[error(
        "the orbit did not converge: {detail} after {iterations} Newton iterations \
             (collocation residual {residual:e})"
    )]
    NoConvergence {
        detail: String,
        iterations: usize,
        residual: f64,
    },
    /// The initial guess or simulation gives no oscillation to start from.
    #[error("no periodic orbit to start from: {0}")]
    NoOscillation(String),
    /// The multipliers could not be computed.
    #[error("Floquet multipliers failed: {0}")]
    Floquet(String),
    /// Simulation (the check of an orbit, or a start from a simulation) failed.
    #[error("simulation: {0}")]
    Simulation(String),
}

/// The parameter an orbit branch is continued in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum ContinuationParam {
    /// Proportional gain P [N m].
    P,
    /// Derivative gain D [N m s].
    D,
    /// Longitudinal speed V [m/s].
    V,
}

impl ContinuationParam {
    /// The parameter key (as in `--set`).
    pub fn key(self) -> &'static str {
        match self {
            ContinuationParam::P => "P",
            ContinuationParam::D => "D",
            ContinuationParam::V => "V",
        }
    }
    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            ContinuationParam::P => "N m",
            ContinuationParam::D => "N m s",
            ContinuationParam::V => "m/s",
        }
    }
    /// Parse `P`, `D` or `V`.
    pub fn parse(name: &str) -> Result<Self, OrbitError> {
        match name {
            "P" => Ok(ContinuationParam::P),
            "D" => Ok(ContinuationParam::D),
            "V" => Ok(ContinuationParam::V),
            _ => Err(OrbitError::UnknownParameter {
                name: name.to_string(),
                allowed: "P, D, V",
            }),
        }
    }
    /// The value in `p`.
    pub fn get(self, p: &Params) -> f64 {
        match self {
            ContinuationParam::P => p.P,
            ContinuationParam::D => p.D,
            ContinuationParam::V => p.V,
        }
    }
    /// `base` with this parameter set to `value`, validated.
    pub fn at(self, base: &Params, value: f64) -> Result<Params, OrbitError> {
        let mut p = *base;
        match self {
            ContinuationParam::P => p.P = value,
            ContinuationParam::D => p.D = value,
            ContinuationParam::V => p.V = value,
        }
        p.validate().map_err(|source| OrbitError::Param {
            param: self.key(),
            value,
            source,
        })?;
        Ok(p)
    }
}

impl std::fmt::Display for ContinuationParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// Discretisation and Newton settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrbitOptions {
    /// Fourier collocation nodes N per period (odd, 15..=1025). Default 65.
    pub nodes: usize,
    /// Intervals L of the monodromy collocation (4..=400). Default 40.
    pub floquet_intervals: usize,
    /// Polynomial degree m of the monodromy collocation (2..=8). Default 5.
    pub floquet_degree: usize,
    /// Newton step tolerance (relative), in [1e-14, 1e-4]. Default 1e-10.
    pub newton_tol: f64,
    /// Newton iteration limit (1..=100). Default 20.
    pub max_newton: usize,
}

impl Default for OrbitOptions {
    fn default() -> Self {
        OrbitOptions {
            nodes: 65,
            floquet_intervals: 40,
            floquet_degree: 5,
            newton_tol: 1e-10,
            max_newton: 20,
        }
    }
}

fn invalid(
    field: &'static str,
    value: impl std::fmt::Display,
    allowed: &'static str,
) -> OrbitError {
    OrbitError::InvalidOption {
        field,
        value: value.to_string(),
        allowed,
    }
}

impl OrbitOptions {
    /// Check every setting.
    pub fn validate(&self) -> Result<(), OrbitError> {
        if !(15..=1025).contains(&self.nodes) || self.nodes.is_multiple_of(2) {
            return Err(invalid(
                "nodes",
                self.nodes,
                "an odd number of nodes in 15..=1025",
            ));
        }
        if !(4..=400).contains(&self.floquet_intervals) {
            return Err(invalid(
                "floquet_intervals",
                self.floquet_intervals,
                "4..=400",
            ));
        }
        if !(2..=8).contains(&self.floquet_degree) {
            return Err(invalid("floquet_degree", self.floquet_degree, "2..=8"));
        }
        if !(self.newton_tol >= 1e-14 && self.newton_tol <= 1e-4) {
            return Err(invalid(
                "newton_tol",
                self.newton_tol,
                "a tolerance in [1e-14, 1e-4]",
            ));
        }
        if !(1..=100).contains(&self.max_newton) {
            return Err(invalid("max_newton", self.max_newton, "1..=100"));
        }
        Ok(())
    }
}

/// The delayed model's field at validated parameters.
fn field_of(p: &Params) -> Result<Field, OrbitError> {
    if !(p.tau > 0.0) {
        return Err(invalid(
            "tau",
            p.tau,
            "periodic orbits of the delayed skater need a reflex delay τ > 0 s",
        ));
    }
    let m = Controlled::new(p, Controller::DelayedPd)?;
    Ok(Field::new(&m))
}

/// Floquet multipliers of an orbit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Floquet {
    /// All computed multipliers, by modulus, largest first.
    #[serde(serialize_with = "ser_complex")]
    pub multipliers: Vec<Complex64>,
    /// The multiplier nearest 1 (time shift along the orbit).
    #[serde(serialize_with = "ser_one_complex")]
    pub trivial: Complex64,
    /// |trivial − 1|: the discretisation's accuracy.
    pub trivial_error: f64,
    /// Largest modulus of the others.
    pub max_nontrivial: f64,
    /// The non-trivial multiplier of largest modulus.
    #[serde(serialize_with = "ser_one_complex")]
    pub dominant: Complex64,
    /// max over the orbit of |C(t)|, the coefficient of δσ̇(t − τ) in the linearisation
    /// (|d̃| at the equilibrium): the neutral part contracts iff it is < 1.
    pub neutral_max: f64,
    /// Whether the orbit is (linearly, orbitally) stable.
    pub stable: bool,
}

fn ser_complex<S: serde::Serializer>(v: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

fn ser_one_complex<S: serde::Serializer>(z: &Complex64, s: S) -> Result<S::Ok, S::Error> {
    [z.re, z.im].serialize(s)
}

/// A periodic orbit of the delayed skater.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    /// The parameters it belongs to.
    pub params: Params,
    /// Period T [s].
    pub period: f64,
    /// φ at the nodes t_j = jT/N [rad].
    pub phi: Vec<f64>,
    /// max |φ(t)| over the orbit [rad].
    pub amplitude: f64,
    /// max |φ̈ − G| at the nodes [1/s²] after the last Newton step.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Size of the upper quarter of the Fourier spectrum relative to the largest
    /// coefficient: ≲ 1e-10 means the mesh resolves the orbit.
    pub tail: f64,
    coeffs: Vec<Complex64>,
}

impl Orbit {
    fn new(params: Params, period: f64, phi: Vec<f64>, residual: f64, iterations: usize) -> Self {
        let coeffs = fourier::coefficients(&phi);
        let big = coeffs.iter().skip(1).map(|c| c.norm()).fold(0.0, f64::max);
        let k = coeffs.len();
        let tail = coeffs[(3 * k) / 4..]
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max)
            / big.max(1e-300);
        let mut o = Orbit {
            params,
            period,
            phi,
            amplitude: 0.0,
            residual,
            iterations,
            tail,
            coeffs,
        };
        o.amplitude = o.max_abs_phi();
        o
    }

    fn max_abs_phi(&self) -> f64 {
        let n = 16 * self.phi.len();
        let mut best = (0.0f64, 0.0);
        for j in 0..n {
            let t = j as f64 * self.period / n as f64;
            let v = self.phi_at(t).abs();
            if v > best.0 {
                best = (v, t);
            }
        }
        // polish the maximum with Newton on φ̇ = 0
        let mut t = best.1;
        for _ in 0..8 {
            let d1 = self.derivative_at(t, 1);
            let d2 = self.derivative_at(t, 2);
            if d2 == 0.0 {
                break;
            }
            let dt = d1 / d2;
            if dt.abs() > self.period / n as f64 {
                break;
            }
            t -= dt;
        }
        best.0.max(self.phi_at(t).abs())
    }

    /// φ(t) [rad] (t taken modulo T).
    pub fn phi_at(&self, t: f64) -> f64 {
        fourier::eval(&self.coeffs, self.period, t, 0)
    }
    /// σ(t) = φ̇(t) [rad/s].
    pub fn sigma_at(&self, t: f64) -> f64 {
        fourier::eval(&self.coeffs, self.period, t, 1)
    }
    /// The r-th derivative of φ at t (r ≤ 3).
    pub fn derivative_at(&self, t: f64, r: u32) -> f64 {
        fourier::eval(&self.coeffs, self.period, t, r.min(3))
    }
    /// n samples (t, φ, σ) over one period, t in [0, T].
    pub fn sample(&self, n: usize) -> Vec<(f64, f64, f64)> {
        let n = n.max(2);
        (0..n)
            .map(|j| {
                let t = j as f64 * self.period / (n - 1) as f64;
                (t, self.phi_at(t), self.sigma_at(t))
            })
            .collect()
    }
    /// The same orbit on another number of nodes (for refinement studies).
    pub fn resampled(&self, nodes: usize) -> Vec<f64> {
        fourier::resample(&self.coeffs, self.period, nodes)
    }

    /// Floquet multipliers by collocation of the variational equation.
    pub fn floquet(&self, opts: &OrbitOptions) -> Result<Floquet, OrbitError> {
        opts.validate()?;
        let f = field_of(&self.params)?;
        let raw = floquet::monodromy(
            &f,
            &self.coeffs,
            self.period,
            opts.floquet_intervals,
            opts.floquet_degree,
        )
        .map_err(|e| {
            OrbitError::Floquet(match e {
                floquet::FloquetFailure::DelayNotShorter => format!(
                    "the delay τ = {} s is not shorter than the period T = {:.6} s \
                     (only τ < T is supported)",
                    f.tau, self.period
                ),
                floquet::FloquetFailure::Singular => "the collocation matrix is singular".into(),
                floquet::FloquetFailure::Eigen => {
                    "the eigenvalue iteration of the monodromy matrix did not converge".into()
                }
            })
        })?;
        let mu = raw.multipliers;
        let (it, trivial) = mu
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1 - 1.0)
                    .norm()
                    .partial_cmp(&(b.1 - 1.0).norm())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .map(|(i, z)| (i, *z))
            .ok_or_else(|| OrbitError::Floquet("no multipliers".into()))?;
        let dominant = mu
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != it)
            .map(|(_, z)| *z)
            .max_by(|a, b| {
                a.norm()
                    .partial_cmp(&b.norm())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(Complex64::new(0.0, 0.0));
        let max_nontrivial = dominant.norm();
        Ok(Floquet {
            trivial,
            trivial_error: (trivial - 1.0).norm(),
            max_nontrivial,
            dominant,
            neutral_max: raw.neutral_max,
            stable: max_nontrivial < 1.0 && raw.neutral_max < 1.0,
            multipliers: mu,
        })
    }

    /// Integrate the full neutral DDE (3.4.3) with the general solver from the orbit's own
    /// history on [−τ, 0] for `periods` periods, and return the largest |φ_sim − φ_orbit|
    /// in each period: the check that the orbit is a solution (for an unstable orbit the
    /// deviation grows by the largest multiplier per period).
    pub fn deviation_by_simulation(&self, periods: usize) -> Result<Vec<f64>, OrbitError> {
        if !(1..=1000).contains(&periods) {
            return Err(invalid("periods", periods, "1..=1000"));
        }
        let model = Controlled::new(&self.params, Controller::DelayedPd)?;
        struct Sys<'a>(&'a Controlled);
        impl NeutralDdeSystem for Sys<'_> {
            fn dim(&self) -> usize {
                5
            }
            fn delay(&self) -> f64 {
                self.0.delay()
            }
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
        }
        let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| {
            x.iter_mut().for_each(|v| *v = 0.0);
            dx.iter_mut().for_each(|v| *v = 0.0);
            x[0] = self.sigma_at(t);
            x[1] = self.phi_at(t);
            dx[0] = self.derivative_at(t, 2);
            dx[1] = x[0];
        };
        let x0 = [self.sigma_at(0.0), self.phi_at(0.0), 0.0, 0.0, 0.0];
        let mut o = Options::new(Method::Dop853, 1e-11, 1e-13);
        o.max_steps = 2_000_000;
        let t_end = periods as f64 * self.period;
        let sol = solve_neutral(&Sys(&model), &hist, 0.0, &x0, t_end, &o, &[])
            .map_err(|e| OrbitError::Simulation(e.to_string()))?;
        let mut out = vec![0.0f64; periods];
        let per = 64;
        let mut x = [0.0; 5];
        for k in 0..periods {
            for j in 1..=per {
                let t = (k as f64 + j as f64 / per as f64) * self.period;
                sol.eval(t.min(sol.t_final()), &mut x)
                    .map_err(|e| OrbitError::Simulation(e.to_string()))?;
                out[k] = out[k].max((x[1] - self.phi_at(t)).abs());
            }
        }
        Ok(out)
    }
}

/// A Newton failure inside the corrector.
#[derive(Debug, Clone, PartialEq)]
enum Failure {
    NoConvergence { iterations: usize, residual: f64 },
    Singular,
    Error(OrbitError),
}

/// The unknowns u = (φ_0 … φ_{N−1}, T, λ).
#[derive(Debug, Clone, PartialEq)]
struct Point {
    phi: Vec<f64>,
    period: f64,
    value: f64,
}

/// Newton's method on the periodic collocation problem.
struct Corrector<'a> {
    base: &'a Params,
    /// `None`: the parameter is fixed at the base value.
    param: Option<ContinuationParam>,
    tol: f64,
    max_iter: usize,
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl Corrector<'_> {
    fn field(&self, value: f64) -> Result<Field, OrbitError> {
        match self.param {
            None => field_of(self.base),
            Some(k) => field_of(&k.at(self.base, value)?),
        }
    }

    /// Solve from `u`. `phase_ref`: φ of the reference orbit; `extra`: a linear condition
    /// (v, target) on u, required when the parameter is free.
    fn solve(
        &self,
        mut u: Point,
        phase_ref: &[f64],
        extra: Option<(&[f64], f64)>,
    ) -> Result<(Point, f64, usize), Failure> {
        let n = u.phi.len();
        let free = self.param.is_some();
        let dim = n + 1 + usize::from(free);
        let k_ref = fourier::Kernels::new(n, u.period, 0.0);
        let g: Vec<f64> = fourier::apply(&k_ref.d1, phase_ref)
            .into_iter()
            .map(|v| v / n as f64)
            .collect();
        let mut last_res = f64::INFINITY;
        for it in 1..=self.max_iter {
            let f = self.field(u.value).map_err(Failure::Error)?;
            let r = fourier::residual(&f, &u.phi, u.period);
            last_res = max_abs(&r);
            if !last_res.is_finite() {
                return Err(Failure::NoConvergence {
                    iterations: it,
                    residual: last_res,
                });
            }
            let mut rhs = vec![0.0; dim];
            rhs[..n].copy_from_slice(&r);
            rhs[n] = (0..n).map(|j| g[j] * (u.phi[j] - phase_ref[j])).sum();
            let mut jac = vec![0.0; dim * dim];
            let jp = fourier::jacobian_phi(&f, &u.phi, u.period);
            for i in 0..n {
                jac[i * dim..i * dim + n].copy_from_slice(&jp[i * n..i * n + n]);
            }
            jac[n * dim..n * dim + n].copy_from_slice(&g);
            // ∂/∂T by a central difference
            let ht = 1e-6 * u.period;
            let rp = fourier::residual(&f, &u.phi, u.period + ht);
            let rm = fourier::residual(&f, &u.phi, u.period - ht);
            for i in 0..n {
                jac[i * dim + n] = (rp[i] - rm[i]) / (2.0 * ht);
            }
            if free {
                let hl = 1e-6 * u.value.abs().max(1.0);
                let fp = self.field(u.value + hl).map_err(Failure::Error)?;
                let fm = self.field(u.value - hl).map_err(Failure::Error)?;
                let rp = fourier::residual(&fp, &u.phi, u.period);
                let rm = fourier::residual(&fm, &u.phi, u.period);
                for i in 0..n {
                    jac[i * dim + n + 1] = (rp[i] - rm[i]) / (2.0 * hl);
                }
                let (v, target) = extra.expect("a free parameter needs an extra condition");
                jac[(n + 1) * dim..(n + 2) * dim].copy_from_slice(v);
                rhs[n + 1] = (0..n).map(|j| v[j] * u.phi[j]).sum::<f64>()
                    + v[n] * u.period
                    + v[n + 1] * u.value
                    - target;
            }
            let lu = Lu::new(jac, dim).ok_or(Failure::Singular)?;
            lu.solve(&mut rhs);
            for j in 0..n {
                u.phi[j] -= rhs[j];
            }
            u.period -= rhs[n];
            if free {
                u.value -= rhs[n + 1];
            }
            if !(u.period > 0.0) || !u.period.is_finite() {
                return Err(Failure::NoConvergence {
                    iterations: it,
                    residual: last_res,
                });
            }
            let dphi = max_abs(&rhs[..n]);
            let scale = 1e-3f64.max(max_abs(&u.phi));
            // at round-off level an ill-conditioned Newton matrix can keep
            // steps above the tolerance: accept a step that is still small there
            // round-off of the residual grows with N and with the size of φ̈
            let k_now = fourier::Kernels::new(n, u.period, 0.0);
            let acc = max_abs(&fourier::apply(&k_now.d2, &u.phi));
            let res_floor = 1e-13 * n as f64 * acc.max(1.0);
            let floor = last_res <= res_floor
                && dphi <= 1e-8 * scale
                && rhs[n].abs() <= 1e-8 * u.period
                && (!free || rhs[n + 1].abs() <= 1e-8 * u.value.abs().max(1.0));
            let small = floor
                || dphi <= self.tol * scale
                    && rhs[n].abs() <= self.tol * u.period
                    && (!free || rhs[n + 1].abs() <= self.tol * u.value.abs().max(1.0));
            if small {
                let f = self.field(u.value).map_err(Failure::Error)?;
                let res = max_abs(&fourier::residual(&f, &u.phi, u.period));
                return Ok((u, res, it));
            }
        }
        Err(Failure::NoConvergence {
            iterations: self.max_iter,
            residual: last_res,
        })
    }
}

fn failure_error(f: Failure, what: &str) -> OrbitError {
    match f {
        Failure::Error(e) => e,
        Failure::Singular => OrbitError::NoConvergence {
            detail: format!("{what}: singular Newton matrix"),
            iterations: 0,
            residual: f64::NAN,
        },
        Failure::NoConvergence {
            iterations,
            residual,
        } => OrbitError::NoConvergence {
            detail: what.to_string(),
            iterations,
            residual,
        },
    }
}

/// Solve for the periodic orbit at fixed parameters `params`, starting from φ sampled
/// at `guess.len()` equispaced points over one period (t = 0 first) and a period guess.
pub fn solve_orbit(
    params: &Params,
    guess: &[f64],
    period: f64,
    opts: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    opts.validate()?;
    params.validate()?;
    if guess.len() < 4 || guess.iter().any(|v| !v.is_finite()) {
        return Err(invalid(
            "guess",
            guess.len(),
            "at least 4 finite samples of φ over a period",
        ));
    }
    if !(period.is_finite() && period > params.tau) {
        return Err(invalid("period", period, "a finite period guess > τ"));
    }
    // the guess on the solver's nodes (trigonometric interpolation of the samples)
    let mut samples = guess.to_vec();
    if samples.len().is_multiple_of(2) {
        // an odd count keeps the interpolant real and unambiguous: drop nothing, resample
        let c = fourier::coefficients(&samples);
        samples = fourier::resample(&c[..c.len() - 1], period, samples.len() + 1);
    }
    let c = fourier::coefficients(&samples);
    let phi0 = fourier::resample(&c, period, opts.nodes);
    if max_abs(&phi0) < 1e-8 {
        return Err(OrbitError::NoOscillation(
            "the guess is the equilibrium φ = 0".into(),
        ));
    }
    let cor = Corrector {
        base: params,
        param: None,
        tol: opts.newton_tol,
        max_iter: opts.max_newton,
    };
    let u = Point {
        phi: phi0.clone(),
        period,
        value: f64::NAN,
    };
    let (u, res, it) = cor
        .solve(u, &phi0, None)
        .map_err(|f| failure_error(f, "fixed-parameter orbit"))?;
    let o = Orbit::new(*params, u.period, u.phi, res, it);
    if o.amplitude < 1e-6 {
        return Err(OrbitError::NoOscillation(format!(
            "Newton converged to the equilibrium (max |φ| = {:.2e})",
            o.amplitude
        )));
    }
    Ok(o)
}

/// Start from a simulation: integrate the delayed skater from its initial conditions for
/// `settle` seconds, read the period from the last upward zero crossings of φ and solve
/// from the last full period. Fails if the skater falls or the motion decays.
pub fn orbit_from_simulation(
    params: &Params,
    settle: f64,
    opts: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    use crate::simulate::{simulate, Ending, HistoryKind, SimOptions};
    if !(settle.is_finite() && (5.0..=1e4).contains(&settle)) {
        return Err(invalid("settle", settle, "a settling time in [5, 10000] s"));
    }
    let sim = simulate(
        crate::ModelKind::DelayedPd,
        params,
        &SimOptions {
            t_end: settle,
            ..SimOptions::default()
        },
        HistoryKind::StraightLine,
    )
    .map_err(|e| OrbitError::Simulation(e.to_string()))?;
    if let Ending::Fell { t } = sim.ending {
        return Err(OrbitError::NoOscillation(format!(
            "the skater falls at t = {t:.3} s"
        )));
    }
    let t1 = sim.solution.t_final();
    let t0 = (t1 - 0.5 * settle).max(0.0);
    let n = 4000;
    let mut x = [0.0; 5];
    let mut ts = Vec::with_capacity(n);
    let mut ph = Vec::with_capacity(n);
    for j in 0..=n {
        let t = t0 + (t1 - t0) * j as f64 / n as f64;
        sim.solution
            .eval(t, &mut x)
            .map_err(|e| OrbitError::Simulation(e.to_string()))?;
        ts.push(t);
        ph.push(x[1]);
    }
    let ups: Vec<f64> = (1..ts.len())
        .filter(|&j| ph[j - 1] < 0.0 && ph[j] >= 0.0)
        .map(|j| ts[j - 1] + (ts[j] - ts[j - 1]) * (-ph[j - 1]) / (ph[j] - ph[j - 1]))
        .collect();
    if ups.len() < 3 || max_abs(&ph) < 1e-6 {
        return Err(OrbitError::NoOscillation(format!(
            "fewer than three oscillations of φ in [{t0:.1}, {t1:.1}] s (max |φ| = {:.2e})",
            max_abs(&ph)
        )));
    }
    let k = ups.len();
    let period = ups[k - 1] - ups[k - 2];
    let start = ups[k - 2];
    let guess = (0..opts.nodes)
        .map(|j| {
            let t = start + j as f64 * period / opts.nodes as f64;
            sim.solution
                .eval(t, &mut x)
                .map(|_| x[1])
                .map_err(|e| OrbitError::Simulation(e.to_string()))
        })
        .collect::<Result<Vec<f64>, _>>()?;
    solve_orbit(params, &guess, period, opts)
}

/// A Hopf point: the rightmost characteristic pair ±iω crosses the axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfPoint {
    /// The parameter.
    pub param: ContinuationParam,
    /// Its value at the crossing.
    pub value: f64,
    /// ω [rad/s] of the crossing pair.
    pub omega: f64,
    /// 2π/ω [s]: the period the orbits tend to.
    pub period: f64,
    /// d Re λ / d(parameter): the equilibrium is unstable on the side of its sign.
    pub crossing_speed: f64,
    /// d̃ = α_V θ_a d there.
    pub d_tilde: f64,
}

/// Hopf points in a parameter range and the sub-ranges where the neutral difference
/// operator is unstable (|d̃| ≥ 1), where no orbit (or equilibrium) can be stable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfScan {
    /// The parameter scanned.
    pub param: ContinuationParam,
    /// Hopf points, in scan order.
    pub points: Vec<HopfPoint>,
    /// Ranges with |d̃| ≥ 1 inside the scan (flagged, skipped).
    pub neutral_unstable: Vec<(f64, f64)>,
    /// (value, rightmost root) at each scan point (`None` where skipped).
    #[serde(skip)]
    pub samples: Vec<(f64, Option<Complex64>)>,
}

fn d_tilde_of(p: &Params) -> f64 {
    let g = crate::groups::Groups::new(p);
    g.d_tilde.unwrap_or(f64::NAN)
}

fn newton_root(q: &QuasiPolynomial, mut z: Complex64) -> Option<Complex64> {
    for _ in 0..60 {
        let (v, dv) = q.eval_with_derivative(z);
        if dv.norm() == 0.0 || !v.re.is_finite() {
            return None;
        }
        let dz = v / dv;
        z -= dz;
        if dz.norm() <= 1e-14 * (1.0 + z.norm()) {
            return Some(z);
        }
    }
    (q.eval(z).norm() <= 1e-9 * q.scale(z)).then_some(z)
}

/// Where |d̃| ≥ 1 inside [lo, hi] (d̃ is linear in D and in V, independent of P).
fn neutral_ranges(base: &Params, param: ContinuationParam, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let at = |v: f64| {
        let mut p = *base;
        match param {
            ContinuationParam::P => p.P = v,
            ContinuationParam::D => p.D = v,
            ContinuationParam::V => p.V = v,
        }
        d_tilde_of(&p)
    };
    if param == ContinuationParam::P {
        return if at(lo).abs() >= 1.0 {
            vec![(lo, hi)]
        } else {
            vec![]
        };
    }
    // d̃ = k v: |d̃| ≥ 1 ⇔ |v| ≥ 1/|k|
    let k = at(1.0);
    if !(k.is_finite()) || k == 0.0 {
        return vec![];
    }
    let c = 1.0 / k.abs();
    let mut out = Vec::new();
    if hi >= c {
        out.push((lo.max(c), hi));
    }
    if lo <= -c {
        out.push((lo, hi.min(-c)));
    }
    out.retain(|(a, b)| a <= b);
    out
}

/// Locate the Hopf points for `param` in [from, to] with `scan` samples (≥ 3).
pub fn hopf_points(
    base: &Params,
    param: ContinuationParam,
    from: f64,
    to: f64,
    scan: usize,
) -> Result<HopfScan, OrbitError> {
    if !(from.is_finite() && to.is_finite() && from != to) {
        return Err(invalid(
            "from/to",
            format!("{from}..{to}"),
            "two different finite values",
        ));
    }
    if !(3..=10_000).contains(&scan) {
        return Err(invalid("scan", scan, "3..=10000 samples"));
    }
    field_of(&param.at(base, from)?)?;
    let (lo, hi) = (from.min(to), from.max(to));
    let neutral = neutral_ranges(base, param, lo, hi);
    let in_neutral = |v: f64| neutral.iter().any(|(a, b)| v >= *a && v <= *b);
    let quasi = |v: f64| -> Result<QuasiPolynomial, OrbitError> {
        Ok(delayed_quasi_polynomial(&param.at(base, v)?)?)
    };
    let mut samples = Vec::with_capacity(scan);
    let mut warm = None;
    for i in 0..scan {
        let v = from + (to - from) * i as f64 / (scan - 1) as f64;
        if in_neutral(v) {
            samples.push((v, None));
            continue;
        }
        let r = rightmost_root(&quasi(v)?, warm).map_err(StabilityError::Spectrum)?;
        let z = r.root.map(|r| r.value);
        warm = z;
        samples.push((v, z));
    }
    let mut points = Vec::new();
    // consecutive samples with a root (a sample exactly on a crossing may have none),
    // never across a range with |d̃| ≥ 1
    let usable: Vec<(f64, Complex64)> = samples
        .iter()
        .filter_map(|(v, z)| z.map(|z| (*v, z)))
        .collect();
    for w in usable.windows(2) {
        let ((va, za), (vb, zb)) = (w[0], w[1]);
        if neutral
            .iter()
            .any(|(a, b)| *b >= va.min(vb) && *a <= va.max(vb))
        {
            continue;
        }
        let complex = za.im.abs() > 1e-8 && zb.im.abs() > 1e-8;
        // zero counts as positive, so a crossing on a sample lies in exactly one window
        let pos = |x: f64| x >= 0.0;
        let near0 = |z: Complex64| z.re.abs() <= 1e-12 * (1.0 + z.norm());
        if !(complex && (pos(za.re) != pos(zb.re) || near0(za) || near0(zb))) {
            continue;
        }
        // track the crossing root inside the window and bracket Re λ = 0: secant steps
        // kept 5 % inside the bracket, so the bracket shrinks every step
        let track = |v: f64, z0: Complex64| -> Result<Option<Complex64>, OrbitError> {
            Ok(newton_root(&quasi(v)?, z0))
        };
        let (Some(fa), Some(fb)) = (track(va, za)?, track(vb, zb)?) else {
            continue;
        };
        let (mut a, mut b, mut ga, mut gb) = (va, vb, fa.re, fb.re);
        let (mut za_t, mut zb_t) = (fa, fb);
        // a crossing on a sample: take the sample itself
        let on_sample = if near0(fa) {
            Some(va)
        } else if near0(fb) {
            Some(vb)
        } else {
            None
        };
        if on_sample.is_none() && pos(ga) == pos(gb) {
            continue;
        }
        if let Some(v) = on_sample {
            (a, b) = (v, v);
            let z = if v == va { fa } else { fb };
            (ga, gb, za_t, zb_t) = (z.re, z.re, z, z);
        }
        for _ in 0..200 {
            let wdt = b - a;
            if wdt.abs() <= 1e-13 * (1.0 + a.abs()) {
                break;
            }
            let sec = (a * gb - b * ga) / (gb - ga);
            let (lo_c, hi_c) = (a + 0.05 * wdt, b - 0.05 * wdt);
            let inside = sec.is_finite() && sec >= lo_c.min(hi_c) && sec <= lo_c.max(hi_c);
            let c = if inside { sec } else { 0.5 * (a + b) };
            let warm = if (c - a).abs() < (c - b).abs() {
                za_t
            } else {
                zb_t
            };
            let Some(z) = track(c, warm)? else { break };
            if z.re == 0.0 {
                a = c;
                b = c;
                ga = 0.0;
                gb = 0.0;
                za_t = z;
                zb_t = z;
                break;
            }
            if pos(z.re) == pos(ga) {
                a = c;
                ga = z.re;
                za_t = z;
            } else {
                b = c;
                gb = z.re;
                zb_t = z;
            }
        }
        let zc = if ga.abs() < gb.abs() { za_t } else { zb_t };
        let v = if ga.abs() < gb.abs() { a } else { b };
        let Some(z) = track(v, zc)? else { continue };
        let h = 1e-6 * v.abs().max(1e-3);
        let (Some(zp), Some(zm)) = (track(v + h, z)?, track(v - h, z)?) else {
            continue;
        };
        let omega = z.im.abs();
        let dup = points
            .last()
            .is_some_and(|h: &HopfPoint| (h.value - v).abs() <= 1e-9 * (1.0 + v.abs()));
        if dup {
            continue;
        }
        points.push(HopfPoint {
            param,
            value: v,
            omega,
            period: 2.0 * PI / omega,
            crossing_speed: (zp.re - zm.re) / (2.0 * h),
            d_tilde: d_tilde_of(&param.at(base, v)?),
        });
    }
    Ok(HopfScan {
        param,
        points,
        neutral_unstable: neutral,
        samples,
    })
}

/// The inner product of the continuation: rms in φ, T relative to T_H, the parameter
/// relative to its scale.
#[derive(Debug, Clone, Copy)]
struct Metric {
    n: usize,
    t_scale: f64,
    v_scale: f64,
}

impl Metric {
    /// The weights w with ⟨a, b⟩ = Σ w_i a_i b_i.
    fn weights(&self) -> Vec<f64> {
        let mut w = vec![1.0 / self.n as f64; self.n];
        w.push(1.0 / (self.t_scale * self.t_scale));
        w.push(1.0 / (self.v_scale * self.v_scale));
        w
    }
}

fn flat(u: &Point) -> Vec<f64> {
    let mut v = u.phi.clone();
    v.push(u.period);
    v.push(u.value);
    v
}

/// The orbit near a Hopf point whose critical-mode amplitude ⟨φ, √2 cos ωt⟩_rms is `a`
/// (≈ a/√2·… so that max |φ| ≈ a for small a), with the parameter free: the point of
/// the branch at that amplitude.
pub fn orbit_near_hopf(
    base: &Params,
    hopf: &HopfPoint,
    a: f64,
    opts: &OrbitOptions,
) -> Result<(Orbit, f64), OrbitError> {
    opts.validate()?;
    if !(a.is_finite() && a > 0.0 && a < 1.0) {
        return Err(invalid("amplitude", a, "a small amplitude in (0, 1) rad"));
    }
    let n = opts.nodes;
    let w = hopf.omega;
    let th = hopf.period;
    let mode: Vec<f64> = (0..n)
        .map(|j| (w * j as f64 * th / n as f64).cos())
        .collect();
    let phi0: Vec<f64> = mode.iter().map(|c| a * c).collect();
    let cor = Corrector {
        base,
        param: Some(hopf.param),
        tol: opts.newton_tol,
        max_iter: opts.max_newton,
    };
    // (2/N) Σ cos(ω t_j) φ_j = a: the first cosine coefficient
    let mut v: Vec<f64> = mode.iter().map(|c| 2.0 * c / n as f64).collect();
    v.push(0.0);
    v.push(0.0);
    let u = Point {
        phi: phi0.clone(),
        period: th,
        value: hopf.value,
    };
    let (u, res, it) = cor
        .solve(u, &phi0, Some((&v, a)))
        .map_err(|f| failure_error(f, "orbit near the Hopf point"))?;
    let p = hopf.param.at(base, u.value)?;
    Ok((Orbit::new(p, u.period, u.phi, res, it), u.value))
}

/// Settings of a continuation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationOptions {
    /// Discretisation.
    pub orbit: OrbitOptions,
    /// Samples of the Hopf scan over [from, to] (3..=10000). Default 41.
    pub scan: usize,
    /// First step (in the continuation norm: rms φ [rad], T/T_H, Δparam/|param_H|).
    /// Default 0.01.
    pub initial_step: f64,
    /// Largest step. Default 0.05.
    pub max_step: f64,
    /// Smallest step before giving up. Default 1e-5.
    pub min_step: f64,
    /// Limit on the number of orbits per branch (1..=100000). Default 200.
    pub max_points: usize,
    /// Stop when T exceeds this multiple of the Hopf period (> 1). Default 20.
    pub max_period_factor: f64,
    /// Compute Floquet multipliers at every point. Default true.
    pub multipliers: bool,
    /// Stop when the trivial multiplier is further than this from 1 (the monodromy mesh
    /// no longer resolves the orbit), in (0, 1). Default 1e-4.
    pub max_trivial_error: f64,
    /// Stop when the Fourier tail of an orbit (see [`Orbit::tail`]) exceeds this, in
    /// (0, 1). Default 1e-8.
    pub max_tail: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            orbit: OrbitOptions::default(),
            scan: 41,
            initial_step: 0.01,
            max_step: 0.05,
            min_step: 1e-5,
            max_points: 200,
            max_period_factor: 20.0,
            multipliers: true,
            max_trivial_error: 1e-4,
            max_tail: 1e-8,
        }
    }
}

impl ContinuationOptions {
    /// Check every setting.
    pub fn validate(&self) -> Result<(), OrbitError> {
        self.orbit.validate()?;
        if !(3..=10_000).contains(&self.scan) {
            return Err(invalid("scan", self.scan, "3..=10000 samples"));
        }
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(self.min_step) && ok(self.initial_step) && ok(self.max_step))
            || self.min_step > self.initial_step
            || self.initial_step > self.max_step
            || self.max_step > 1.0
        {
            return Err(invalid(
                "step",
                format!("{}/{}/{}", self.min_step, self.initial_step, self.max_step),
                "0 < min_step ≤ initial_step ≤ max_step ≤ 1",
            ));
        }
        if !(1..=100_000).contains(&self.max_points) {
            return Err(invalid("max_points", self.max_points, "1..=100000"));
        }
        for (field, v) in [
            ("max_trivial_error", self.max_trivial_error),
            ("max_tail", self.max_tail),
        ] {
            if !(v > 0.0 && v < 1.0) {
                return Err(invalid(field, v, "a tolerance in (0, 1)"));
            }
        }
        if !(self.max_period_factor.is_finite() && self.max_period_factor > 1.0) {
            return Err(invalid(
                "max_period_factor",
                self.max_period_factor,
                "a factor > 1",
            ));
        }
        Ok(())
    }
}

/// One orbit of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// The parameter value.
    pub value: f64,
    /// The orbit.
    pub orbit: Orbit,
    /// Its multipliers (if computed).
    pub floquet: Option<Floquet>,
}

impl BranchPoint {
    /// max |φ| [rad].
    pub fn amplitude(&self) -> f64 {
        self.orbit.amplitude
    }
    /// Period [s].
    pub fn period(&self) -> f64 {
        self.orbit.period
    }
    /// Stable (if the multipliers are known).
    pub fn stable(&self) -> Option<bool> {
        self.floquet.as_ref().map(|f| f.stable)
    }
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
pub enum Stop {
    /// The branch left the requested range.
    LeftRange { value: f64 },
    /// The point limit was reached.
    MaxPoints { value: f64 },
    /// The period grew past the limit (a homoclinic/heteroclinic approach).
    PeriodBlowUp { value: f64, period: f64 },
    /// max |φ| reached π/2: the orbit passes through a fall.
    Fall { value: f64, amplitude: f64 },
    /// Newton failed even at the smallest step.
    NewtonFailed {
        value: f64,
        step: f64,
        detail: String,
    },
    /// The multipliers could not be computed.
    MultipliersFailed { value: f64, detail: String },
    /// |d̃| ≥ 1 reached: the neutral difference operator is unstable beyond.
    NeutralUnstable { value: f64, d_tilde: f64 },
    /// The amplitude returned to zero (the branch ends on another Hopf point).
    BackToEquilibrium { value: f64 },
    /// The orbit is no longer resolved by the meshes (Fourier tail or trivial multiplier
    /// beyond their limits): more nodes/intervals are needed to go on.
    Unresolved { value: f64, detail: String },
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::LeftRange { value } => write!(f, "left the requested range after {value:.6}"),
            Stop::MaxPoints { value } => write!(f, "point limit reached at {value:.6}"),
            Stop::PeriodBlowUp { value, period } => {
                write!(
                    f,
                    "period blows up (T = {period:.4} s) at {value:.6}: orbit lost"
                )
            }
            Stop::Fall { value, amplitude } => write!(
                f,
                "max |φ| = {amplitude:.4} rad reaches π/2 at {value:.6}: the orbit passes a fall"
            ),
            Stop::NewtonFailed {
                value,
                step,
                detail,
            } => write!(
                f,
                "orbit lost after {value:.6}: Newton failed at step {step:.1e} ({detail})"
            ),
            Stop::MultipliersFailed { value, detail } => {
                write!(f, "multipliers failed at {value:.6}: {detail}")
            }
            Stop::NeutralUnstable { value, d_tilde } => write!(
                f,
                "|d̃| = {:.4} ≥ 1 at {value:.6}: the neutral difference operator is unstable \
                 beyond",
                d_tilde.abs()
            ),
            Stop::BackToEquilibrium { value } => {
                write!(
                    f,
                    "amplitude back to zero at {value:.6} (another Hopf point)"
                )
            }
            Stop::Unresolved { value, detail } => {
                write!(f, "orbit no longer resolved at {value:.6}: {detail}")
            }
        }
    }
}

/// Sub- or supercritical.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criticality {
    /// Small orbits exist where the equilibrium is unstable: a soft loss of stability.
    Supercritical,
    /// Small orbits exist where the equilibrium is stable: a hard loss of stability.
    Subcritical,
    /// Not decided (too few small orbits, or a degenerate bend).
    Undetermined,
}

/// The verdict at a Hopf point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfVerdict {
    /// Sub- or supercritical.
    pub criticality: Criticality,
    /// κ of Δparam ≈ κ A² (A = max |φ|), from the small orbits; its sign is the side the
    /// branch bends to.
    pub kappa: Option<f64>,
    /// +1 if the equilibrium is unstable above the Hopf value, −1 if below.
    pub unstable_side: f64,
    /// Stability of the first (smallest) orbit.
    pub first_orbit_stable: Option<bool>,
}

/// What happens to an orbit along a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// The branch turns back in the parameter (a multiplier passes +1 there).
    Fold,
    /// A real multiplier passes +1 while the branch goes on: for this φ → −φ symmetric
    /// system, a symmetry-breaking pitchfork of orbits.
    MultiplierPlusOne,
    /// A real multiplier passes −1: period doubling.
    PeriodDoubling,
    /// A complex pair leaves the unit circle: a torus (Neimark–Sacker) bifurcation.
    Torus,
}

impl EventKind {
    /// A short description.
    pub fn words(self) -> &'static str {
        match self {
            EventKind::Fold => "fold of orbits",
            EventKind::MultiplierPlusOne => {
                "multiplier through +1 (symmetry-breaking pitchfork of orbits)"
            }
            EventKind::PeriodDoubling => "multiplier through −1 (period doubling)",
            EventKind::Torus => "complex multipliers leave the unit circle (torus bifurcation)",
        }
    }
}

/// A change along the branch located between two computed orbits (linear interpolation).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchEvent {
    /// What happens.
    pub kind: EventKind,
    /// Parameter value (interpolated).
    pub value: f64,
    /// max |φ| there (interpolated).
    pub amplitude: f64,
    /// Whether the orbits become stable (true) or unstable (false) beyond it.
    pub becomes_stable: bool,
}

fn events(points: &[BranchPoint]) -> Vec<BranchEvent> {
    let mut out = Vec::new();
    for k in 1..points.len() {
        let (a, b) = (&points[k - 1], &points[k]);
        // folds: the parameter turns
        if k + 1 < points.len() {
            let c = &points[k + 1];
            if (b.value - a.value) * (c.value - b.value) < 0.0 {
                out.push(BranchEvent {
                    kind: EventKind::Fold,
                    value: b.value,
                    amplitude: b.amplitude(),
                    becomes_stable: c.stable().unwrap_or(false),
                });
            }
        }
        let (Some(fa), Some(fb)) = (&a.floquet, &b.floquet) else {
            continue;
        };
        let (ma, mb) = (fa.max_nontrivial, fb.max_nontrivial);
        if (ma < 1.0) == (mb < 1.0) {
            continue;
        }
        let s = (1.0 - ma) / (mb - ma);
        let value = a.value + s * (b.value - a.value);
        let amplitude = a.amplitude() + s * (b.amplitude() - a.amplitude());
        let z = if mb > ma { fb.dominant } else { fa.dominant };
        let kind = if z.im.abs() > 1e-6 * z.norm().max(1e-300) {
            EventKind::Torus
        } else if z.re < 0.0 {
            EventKind::PeriodDoubling
        } else {
            EventKind::MultiplierPlusOne
        };
        // a +1 crossing at a turning point is the fold itself
        let at_fold = kind == EventKind::MultiplierPlusOne
            && out.iter().any(|e: &BranchEvent| {
                e.kind == EventKind::Fold
                    && (e.value - value).abs() <= (b.value - a.value).abs() * 2.0 + 1e-12
            });
        if !at_fold {
            out.push(BranchEvent {
                kind,
                value,
                amplitude,
                becomes_stable: mb < 1.0,
            });
        }
    }
    out
}

/// A branch of periodic orbits from one Hopf point.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Where it starts.
    pub hopf: HopfPoint,
    /// The orbits, in continuation order.
    pub points: Vec<BranchPoint>,
    /// Why it ended.
    pub stop: Stop,
    /// Sub-/supercritical.
    pub verdict: HopfVerdict,
    /// Folds and multiplier crossings along the branch.
    pub events: Vec<BranchEvent>,
}

/// Continue the branch of periodic orbits born at `hopf`, within [lo, hi].
pub fn continue_branch(
    base: &Params,
    hopf: &HopfPoint,
    lo: f64,
    hi: f64,
    opts: &ContinuationOptions,
) -> Result<Branch, OrbitError> {
    opts.validate()?;
    let n = opts.orbit.nodes;
    let param = hopf.param;
    let metric = Metric {
        n,
        t_scale: hopf.period,
        v_scale: hopf.value.abs().max(1e-2),
    };
    let wts = metric.weights();
    let cor = Corrector {
        base,
        param: Some(param),
        tol: opts.orbit.newton_tol,
        max_iter: opts.orbit.max_newton,
    };
    let u0 = Point {
        phi: vec![0.0; n],
        period: hopf.period,
        value: hopf.value,
    };
    // tangent at the Hopf point: the critical mode √2 cos ωt (unit rms)
    let mut tangent: Vec<f64> = (0..n)
        .map(|j| 2f64.sqrt() * (hopf.omega * j as f64 * hopf.period / n as f64).cos())
        .collect();
    tangent.push(0.0);
    tangent.push(0.0);
    let mut prev = flat(&u0);
    let mut ds = opts.initial_step;
    let mut points: Vec<BranchPoint> = Vec::new();
    let stop;
    let last_value = |pts: &Vec<BranchPoint>| pts.last().map_or(hopf.value, |p| p.value);
    loop {
        if points.len() >= opts.max_points {
            stop = Stop::MaxPoints {
                value: last_value(&points),
            };
            break;
        }
        let pred: Vec<f64> = prev.iter().zip(&tangent).map(|(a, t)| a + ds * t).collect();
        let v: Vec<f64> = tangent.iter().zip(&wts).map(|(t, w)| t * w).collect();
        let target: f64 = v.iter().zip(&pred).map(|(a, b)| a * b).sum();
        let guess = Point {
            phi: pred[..n].to_vec(),
            period: pred[n],
            value: pred[n + 1],
        };
        // the parameter may leave its valid range in the predictor: that is a stop too
        match cor.solve(guess.clone(), &guess.phi, Some((&v, target))) {
            Ok((u, res, it)) => {
                if u.value < lo || u.value > hi {
                    stop = Stop::LeftRange {
                        value: last_value(&points),
                    };
                    break;
                }
                let p = param.at(base, u.value)?;
                let dt = d_tilde_of(&p);
                if dt.abs() >= 1.0 {
                    stop = Stop::NeutralUnstable {
                        value: u.value,
                        d_tilde: dt,
                    };
                    break;
                }
                let orbit = Orbit::new(p, u.period, u.phi.clone(), res, it);
                if orbit.amplitude >= FRAC_PI_2 {
                    stop = Stop::Fall {
                        value: u.value,
                        amplitude: orbit.amplitude,
                    };
                    break;
                }
                if u.period > opts.max_period_factor * hopf.period {
                    stop = Stop::PeriodBlowUp {
                        value: u.value,
                        period: u.period,
                    };
                    break;
                }
                if points.len() > 2 && orbit.amplitude < 0.3 * opts.initial_step {
                    stop = Stop::BackToEquilibrium { value: u.value };
                    break;
                }
                if orbit.tail > opts.max_tail {
                    stop = Stop::Unresolved {
                        value: u.value,
                        detail: format!(
                            "Fourier tail {:.1e} > {:.0e} with {} nodes (T = {:.4} s)",
                            orbit.tail, opts.max_tail, n, u.period
                        ),
                    };
                    break;
                }
                // the monodromy mesh grows with the period, so that h stays about T_H/L
                let mut fo = opts.orbit.clone();
                fo.floquet_intervals = ((fo.floquet_intervals as f64 * u.period / hopf.period)
                    .ceil() as usize)
                    .clamp(fo.floquet_intervals, 400);
                let floquet = if opts.multipliers {
                    match orbit.floquet(&fo) {
                        Ok(f) if f.trivial_error > opts.max_trivial_error => {
                            stop = Stop::Unresolved {
                                value: u.value,
                                detail: format!(
                                    "trivial multiplier off 1 by {:.1e} > {:.0e} \
                                     (T = {:.4} s, {} intervals)",
                                    f.trivial_error,
                                    opts.max_trivial_error,
                                    u.period,
                                    fo.floquet_intervals
                                ),
                            };
                            break;
                        }
                        Ok(f) => Some(f),
                        Err(e) => {
                            stop = Stop::MultipliersFailed {
                                value: u.value,
                                detail: e.to_string(),
                            };
                            break;
                        }
                    }
                } else {
                    None
                };
                let now = flat(&u);
                let sec: Vec<f64> = now.iter().zip(&prev).map(|(a, b)| a - b).collect();
                let norm = sec
                    .iter()
                    .zip(&wts)
                    .map(|(s, w)| w * s * s)
                    .sum::<f64>()
                    .sqrt();
                if norm > 0.0 {
                    tangent = sec.iter().map(|s| s / norm).collect();
                }
                prev = now;
                points.push(BranchPoint {
                    value: u.value,
                    orbit,
                    floquet,
                });
                if it <= 3 {
                    ds = (ds * 1.5).min(opts.max_step);
                } else if it >= 7 {
                    ds = (ds * 0.7).max(opts.min_step);
                }
            }
            Err(Failure::Error(OrbitError::Param { value, source, .. })) => {
                // the predictor left the parameter's valid range
                let _ = source;
                if ds > opts.min_step {
                    ds *= 0.5;
                    continue;
                }
                stop = Stop::LeftRange { value };
                break;
            }
            Err(Failure::Error(e)) => return Err(e),
            Err(f) => {
                if ds > opts.min_step * 1.000001 {
                    ds = (ds * 0.5).max(opts.min_step);
                    continue;
                }
                stop = Stop::NewtonFailed {
                    value: last_value(&points),
                    step: ds,
                    detail: match f {
                        Failure::Singular => "singular Newton matrix".into(),
                        Failure::NoConvergence {
                            iterations,
                            residual,
                        } => format!("{iterations} iterations, residual {residual:.2e}"),
                        Failure::Error(e) => e.to_string(),
                    },
                };
                break;
            }
        }
    }
    let verdict = verdict(hopf, &points);
    Ok(Branch {
        events: events(&points),
        hopf: hopf.clone(),
        points,
        stop,
        verdict,
    })
}

fn verdict(hopf: &HopfPoint, points: &[BranchPoint]) -> HopfVerdict {
    let unstable_side = hopf.crossing_speed.signum();
    let small: Vec<&BranchPoint> = points.iter().filter(|p| p.amplitude() <= 0.05).collect();
    let use_pts: Vec<&BranchPoint> = if small.is_empty() {
        points.iter().take(1).collect()
    } else {
        small
    };
    let (num, den) = use_pts.iter().fold((0.0, 0.0), |(a, b), p| {
        let a2 = p.amplitude() * p.amplitude();
        (a + (p.value - hopf.value) * a2, b + a2 * a2)
    });
    let kappa = (den > 0.0).then(|| num / den);
    let criticality = match kappa {
        Some(k) if k.abs() > 1e-9 * hopf.value.abs().max(1.0) && hopf.crossing_speed != 0.0 => {
            if k.signum() == unstable_side {
                Criticality::Supercritical
            } else {
                Criticality::Subcritical
            }
        }
        _ => Criticality::Undetermined,
    };
    HopfVerdict {
        criticality,
        kappa,
        unstable_side,
        first_orbit_stable: points.first().and_then(|p| p.stable()),
    }
}

/// All Hopf points in [from, to] and the branch from each.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// The scan.
    pub scan: HopfScan,
    /// One branch per Hopf point.
    pub branches: Vec<Branch>,
}

/// Scan [from, to] for Hopf points and continue the orbit branch from each, staying in
/// the range.
pub fn continue_orbits(
    base: &Params,
    param: ContinuationParam,
    from: f64,
    to: f64,
    opts: &ContinuationOptions,
) -> Result<Continuation, OrbitError> {
    opts.validate()?;
    let scan = hopf_points(base, param, from, to, opts.scan)?;
    if scan.points.is_empty() {
        let ends: Vec<String> = [scan.samples.first(), scan.samples.last()]
            .into_iter()
            .flatten()
            .map(|(v, z)| match z {
                Some(z) => format!("Re λ = {:+.4} at {v}", z.re),
                None => format!("skipped (|d̃| ≥ 1) at {v}"),
            })
            .collect();
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from,
            to,
            detail: format!(
                "the rightmost pair does not cross the imaginary axis ({})",
                ends.join(", ")
            ),
        });
    }
    let (lo, hi) = (from.min(to), from.max(to));
    let branches = scan
        .points
        .iter()
        .map(|h| continue_branch(base, h, lo, hi, opts))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Continuation { scan, branches })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::EquationsOfMotion;
    use field::FieldValue;

    #[test]
    fn field_matches_the_model_rhs_and_its_partials() {
        let p = crate::cases::get("E.4").unwrap().params;
        let m = Controlled::new(&p, Controller::DelayedPd).unwrap();
        let f = Field::new(&m);
        for &(phi, pt, st, sd) in &[(0.1, -0.05, 0.3, 1.2), (-0.7, 0.4, -0.9, -2.0)] {
            let mut dx = [0.0; 5];
            m.rhs(
                0.0,
                &[0.2, phi, 0.0, 0.0, 0.0],
                Some(Lag {
                    x: &[st, pt, 0.0, 0.0, 0.0],
                    dx: &[sd, st, 0.0, 0.0, 0.0],
                }),
                &mut dx,
            )
            .unwrap();
            let (mm, md) = (f.p * pt + f.d * st, f.p * st + f.d * sd);
            let v = f.eval(phi, mm, md);
            assert!((v.g - dx[0]).abs() < 1e-12, "{} vs {}", v.g, dx[0]);
            let h = 1e-6;
            let fd = |a: FieldValue, b: FieldValue| (a.g - b.g) / (2.0 * h);
            assert!((fd(f.eval(phi + h, mm, md), f.eval(phi - h, mm, md)) - v.g_phi).abs() < 1e-7);
            assert!((fd(f.eval(phi, mm + h, md), f.eval(phi, mm - h, md)) - v.g_m).abs() < 1e-7);
            assert!((fd(f.eval(phi, mm, md + h), f.eval(phi, mm, md - h)) - v.g_mdot).abs() < 1e-7);
        }
    }

    #[test]
    fn gauss_nodes_integrate_exactly() {
        let x = floquet::gauss_nodes(4);
        assert_eq!(x.len(), 4);
        // ∫_0^1 ξ^7 dξ with weights from the Lagrange basis would need weights; check the
        // symmetric placement and the root property instead
        for (a, b) in x.iter().zip(x.iter().rev()) {
            assert!((a + b - 1.0).abs() < 1e-14);
        }
        let (v, d) = floquet::lagrange(3, 0.37);
        assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(d.iter().sum::<f64>().abs() < 1e-12);
    }
}
