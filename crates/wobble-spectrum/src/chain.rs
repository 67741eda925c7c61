//! The neutral chain: roots of the difference operator `det(I − C e^{−λτ})`.

use crate::dense;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Essential spectrum of a neutral equation: the chain of roots of the difference
/// operator `det(I − C e^{−λτ})` (scalar: `1 + c e^{−λτ}`, with `c = −C`).
///
/// # Method
/// `1 + c e^{−λτ} = 0` gives `e^{−λτ} = −1/c`, so the roots are
/// `λ_k = (ln|c| + i(2k+1)π)/τ` for `c > 0` and `λ_k = (ln|c| + i 2kπ)/τ` for `c < 0`,
/// `k ∈ ℤ`: a vertical chain on `Re λ = ln|c|/τ`. For a matrix `C` each eigenvalue `μ` of
/// `C` contributes the chain `e^{λτ} = μ`, so the rightmost chain lies on
/// `Re λ = ln ρ(C)/τ`. The characteristic roots of the full equation approach these chains
/// as `|Im λ| → ∞`.
///
/// ## Requirements
/// `τ > 0` for a finite asymptote (at `τ = 0` there is no chain: the asymptote is `−∞` if
/// the ratio is below one, `+∞` otherwise).
///
/// ## Reference
/// J. K. Hale, S. M. Verduyn Lunel, *Introduction to Functional Differential Equations*,
/// Springer 1993, §9.2 (stability of the difference operator); W. Michiels,
/// S.-I. Niculescu, *Stability and Stabilization of Time-Delay Systems*, SIAM 2007, §1.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeutralChain {
    /// `|c|` (scalar) or the spectral radius `ρ(C)`; 0 for a retarded equation.
    pub ratio: f64,
    /// `ln(ratio)/τ`, the real part the chain accumulates at (`−∞` when retarded).
    pub asymptote: f64,
    /// `ratio < 1`: the difference operator is exponentially stable. When false, no
    /// exponential decay is possible, whatever the finitely many other roots do.
    pub difference_operator_stable: bool,
}

impl NeutralChain {
    /// The chain of the scalar difference operator `1 + c e^{−λτ}`.
    pub fn scalar(c: f64, tau: f64) -> Self {
        Self::from_ratio(c.abs(), tau)
    }

    /// The chain of `det(I − C e^{−λτ})` for a row-major `n×n` matrix `C`.
    pub(crate) fn matrix(c: &[f64], n: usize, tau: f64) -> Self {
        let ratio = if c.iter().all(|&v| v == 0.0) {
            0.0
        } else {
            let mut m = c.to_vec();
            match dense::eigenvalues(&mut m, n) {
                Ok(ev) => ev.iter().fold(0.0f64, |r, z| r.max(z.norm())),
                // Fall back to the (larger) max-row-sum norm, which bounds ρ(C).
                Err(_) => (0..n)
                    .map(|i| (0..n).map(|j| c[i * n + j].abs()).sum::<f64>())
                    .fold(0.0, f64::max),
            }
        };
        Self::from_ratio(ratio, tau)
    }

    fn from_ratio(ratio: f64, tau: f64) -> Self {
        let stable = ratio < 1.0;
        let asymptote = if ratio == 0.0 {
            f64::NEG_INFINITY
        } else if tau == 0.0 {
            if stable {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            }
        } else {
            ratio.ln() / tau
        };
        Self {
            ratio,
            asymptote,
            difference_operator_stable: stable,
        }
    }
}

/// The `k`-th root of the scalar difference operator `1 + c e^{−λτ}`:
/// `(ln|c| + i(2k+1)π)/τ` if `c > 0`, `(ln|c| + i 2kπ)/τ` if `c < 0`; `None` if `c = 0`
/// or `τ ≤ 0` (no chain).
pub fn chain_root(c: f64, tau: f64, k: i64) -> Option<Complex64> {
    if c == 0.0 || tau <= 0.0 || !c.is_finite() || !tau.is_finite() {
        return None;
    }
    let im = if c > 0.0 {
        (2 * k + 1) as f64 * PI
    } else {
        (2 * k) as f64 * PI
    };
    Some(Complex64::new(c.abs().ln(), im) / tau)
}
