//! Counting the unstable characteristic roots of a retarded *matrix* DDE
//! `x′ = A x + B x(t−τ)` from `det Δ(λ)` alone: the argument principle along the imaginary
//! axis, with no eigenvalue solver and no reduction to a scalar quasi-polynomial.

use crate::count::{RootCount, MARGINAL_TOL};
use crate::error::{Result, SpectrumError};
use crate::neutral::NeutralDde;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Number of roots of `det Δ(λ) = det(λI − A − B e^{−λτ})` with `Re λ > 0`, for a retarded
/// [`NeutralDde`] (`C = 0`).
///
/// # Method
/// Argument principle on the boundary of the right half-disc of radius `R → ∞`. For
/// `Re λ ≥ 0`, `|e^{−λτ}| ≤ 1`, so `M(λ) = A + B e^{−λτ}` has spectral radius at most
/// `m = ‖A‖_F + ‖B‖_F`: every root with `Re λ ≥ 0` has `|λ| ≤ m`, and for
/// `|λ| ≥ Ω = 1.05 m / sin(π/(2n))`, `det Δ(λ)/λⁿ = Π(1 − μᵢ/λ)` has argument below `π/2` in
/// modulus. The arc therefore contributes `nπ` up to that bounded part, and with the
/// conjugate symmetry of real `A`, `B` the count is `N = φ(0)/π`, where `φ` is the
/// continuous argument of `det Δ(iω)` on `[0, Ω]` anchored at
/// `φ(Ω) = nπ/2 + Arg(det Δ(iΩ)/(iΩ)ⁿ)` (principal value) — the matrix form of Stépán's
/// formula. From `Ω` down to 0, `φ` is unwrapped in steps `h = 0.2/|(ln det Δ(iω))′|`
/// (Jacobi's formula, [`NeutralDde::newton_step`]), a step being halved until the argument
/// and the log-modulus change by less than `π/4` and `1`.
///
/// ## Requirements
/// `C = 0` ([`SpectrumError::NeutralMatrixCount`] otherwise). A point with
/// `|det Δ(iω)| ≤` [`MARGINAL_TOL`]`·scale`, or where the step falls below `10⁻¹³ Ω`, gives
/// [`RootCount::Marginal`]; more than 10⁶ steps, [`SpectrumError::CountFailed`].
///
/// ## Reference
/// G. Stépán, *Retarded Dynamical Systems*, Longman 1989, ch. 2 (root counting of
/// characteristic functions); J. K. Hale, S. M. Verduyn Lunel, *Introduction to Functional
/// Differential Equations*, Springer 1993, §1.7 (det Δ and the bound on its roots).
pub fn count_unstable_matrix(dde: &NeutralDde) -> Result<RootCount> {
    if dde.c().iter().any(|&c| c != 0.0) {
        return Err(SpectrumError::NeutralMatrixCount);
    }
    let n = dde.dim();
    let frob = |m: &[f64]| m.iter().map(|x| x * x).sum::<f64>().sqrt();
    let m = frob(dde.a()) + frob(dde.b());
    let omega_max = 1.05 * m / (PI / (2.0 * n as f64)).sin() + 1.0;
    let det = |w: f64| dde.characteristic_function(Complex64::new(0.0, w));
    let marginal =
        |w: f64, d: Complex64| d.norm() <= MARGINAL_TOL * dde.scale(Complex64::new(0.0, w));
    let iwn = Complex64::new(0.0, omega_max).powu(n as u32);
    let mut dv = det(omega_max);
    let mut phi = n as f64 * PI / 2.0 + (dv / iwn).arg();
    let mut w = omega_max;
    let mut steps = 0usize;
    while w > 0.0 {
        if marginal(w, dv) {
            return Ok(RootCount::Marginal { omega: w });
        }
        // |(ln det Δ(iω))′| = |tr(Δ⁻¹Δ′)| = 1/|Newton correction|
        let rate = match dde.newton_step(Complex64::new(0.0, w)).1 {
            Some(corr) => 1.0 / corr.norm(),
            None => return Ok(RootCount::Marginal { omega: w }),
        };
        let mut h = (0.2 / rate).min(w);
        loop {
            if h < 1e-13 * omega_max {
                return Ok(RootCount::Marginal { omega: w });
            }
            let next = (w - h).max(0.0);
            let dn = det(next);
            let ratio = dn / dv;
            if ratio.arg().abs() < PI / 4.0 && ratio.norm().ln().abs() < 1.0 {
                phi += ratio.arg();
                dv = dn;
                w = next;
                break;
            }
            h *= 0.5;
        }
        steps += 1;
        if steps > 1_000_000 {
            return Err(SpectrumError::CountFailed { winding: phi / PI });
        }
    }
    if marginal(0.0, dv) {
        return Ok(RootCount::Marginal { omega: 0.0 });
    }
    let winding = phi / PI;
    let nr = winding.round();
    if (winding - nr).abs() > 1e-6 || nr < -0.5 {
        return Err(SpectrumError::CountFailed { winding });
    }
    Ok(RootCount::Exact(nr as usize))
}
