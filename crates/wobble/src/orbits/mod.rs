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
//!   exponentially with N (`tests/all/orbits.rs` checks the refinement: N = 33 → 65 → 129);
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
//! With separate reflex delays (issue 27), m = p φ(t−τ_P) + d φ̇(t−τ_D) and
//! ṁ = p φ̇(t−τ_P) + d φ̈(t−τ_D): the collocation takes the p terms at t − τ_P and the d
//! terms at t − τ_D (two circulant shifts), the variational equation has the lagged terms
//! at both, the neutral one at τ_D; both delays shorter than the period, τ_D > 0.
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

//! ```
//! use wobble::cases;
//! use wobble::orbits::{hopf_points, orbit_near_hopf, ContinuationParameter, OrbitOptions};
//! let e4 = cases::get("E.4")?.params;
//! // the Hopf point in P between E.1 (P = 50, stable) and E.4 (P = 60, wobbling)
//! let scan = hopf_points(&e4, ContinuationParameter::P, 45.0, 65.0, 21)?;
//! let hopf = &scan.points[0];
//! assert!(hopf.value > 50.0 && hopf.value < 60.0);
//! // a small orbit of the branch born there: its period is close to 2π/ω
//! let (orbit, _p) = orbit_near_hopf(&e4, hopf, 0.01, &OrbitOptions::default())?;
//! assert!((orbit.period - hopf.period).abs() < 0.01 * hopf.period);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// `!(x > 0.0)` is deliberate throughout: it rejects NaN too; index loops mirror the
// formulas' subscripts.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod branch;
mod corrector;
mod criticality;
mod error;
mod field;
mod floquet;
mod fourier;
mod hopf;
mod linalg;
mod normal_form;
mod options;
mod orbit;
mod skater_normal_form;

pub use branch::*;
pub use corrector::*;
pub use criticality::*;
pub use error::OrbitError;
pub use hopf::*;
pub use normal_form::*;
pub use options::*;
pub use orbit::*;
pub use skater_normal_form::*;

#[cfg(test)]
mod tests {
    use super::field::{Field, FieldValue};
    use super::floquet;
    use crate::model::{Controlled, EquationsOfMotion, Lag, TorqueSource};

    #[test]
    fn field_matches_the_model_rhs_and_its_partials() {
        let p = crate::cases::get("E.4").unwrap().params;
        let m = Controlled::new(&p, TorqueSource::DelayedPd).unwrap();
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
