//! Certified rightmost root of a scalar quasi-polynomial, without an eigen-solver.

use crate::chain::NeutralChain;
use crate::count::{count_detail, modulus_bound, RootCount};
use crate::error::{Result, SpectrumError};
use crate::poly::Poly;
use crate::pseudospectral::{newton, snap_real, Root};
use crate::quasi::QuasiPolynomial;
use num_complex::Complex64;

/// Output of [`rightmost_root`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rightmost {
    /// The root of largest real part (upper half-plane member of a pair), Newton-refined to
    /// `|D| ≤ 1e−12 · scale`; `None` if no root lies right of the neutral chain's
    /// resolution limit (then all roots hug the chain).
    pub root: Option<Root>,
    /// Spectral abscissa `sup Re λ`: the larger of the root's real part and the chain
    /// asymptote `ln|c|/τ`.
    pub abscissa: f64,
    /// Number of roots with `Re λ > 0` ([`crate::count_unstable`]).
    pub unstable: RootCount,
    /// The neutral chain of the difference operator.
    pub chain: NeutralChain,
}

const NEWTON_TOL: f64 = 1e-12;
const NEWTON_ITER: usize = 50;

fn newton_d(d: &QuasiPolynomial, l0: Complex64) -> Option<Root> {
    let f = |l: Complex64| {
        let (v, dv) = d.eval_with_derivative(l);
        let step = if dv == Complex64::new(0.0, 0.0) {
            None
        } else {
            Some(v / dv)
        };
        (v.norm() / d.scale(l), step)
    };
    newton(l0, NEWTON_TOL, NEWTON_ITER, &f).map(|r| {
        let mut r = snap_real(r, NEWTON_TOL, NEWTON_ITER, &f);
        if r.value.im < 0.0 {
            r.value = r.value.conj();
        }
        r
    })
}

/// The rightmost characteristic root of `D(λ) = P(λ) + Q(λ)e^{−λτ}`.
///
/// # Method
/// Count-bracketed Newton. Let `N(σ)` be the number of roots with `Re λ > σ`, computed by
/// the closed-form argument principle of [`crate::count_unstable`] applied to the shifted
/// quasi-polynomial `μ ↦ D(σ + μ)` (again of the form `P_σ + Q_σ e^{−μτ}`; for the
/// second-order skateboard form a handful of square roots and `atan2`s, no eigen-solver).
/// The spectral abscissa is the `σ` where `N` drops to zero. It is bracketed
/// (`N(σ_lo) ≥ 1`, `N(σ_hi) = 0`, starting from `σ = 0` and a Fujiwara bound, or stepping
/// left towards the neutral chain). Newton on the exact `D` with the analytic `D′` then starts
/// from `σ_mid + iω` at the crossing frequencies `ω` of both bracket lines and at `ω = 0`.
/// A converged root `λ*` inside the bracket is accepted only if the count certifies it:
/// `N(Re λ* + δ) = 0`, `δ = 10⁻⁷(1 + |λ*|)`; a failed certificate moves `σ_lo` to
/// `Re λ* + δ`. If no candidate is certified the bracket is bisected to relative widths
/// `3·10⁻², 10⁻³, 10⁻⁶, …` and Newton retried. A warm start (e.g. the previous point of a
/// sweep) is tried first and costs one Newton run plus one certifying count.
///
/// So the returned root can never be "a root but not the rightmost" by more than `δ`: the
/// certificate is the independent count, not the Newton iteration.
///
/// At `τ = 0` or `Q ≡ 0` the function is a polynomial and its roots are used.
///
/// ## Requirements
/// `|q_n/p_n| < 1` ([`SpectrumError::UnstableDifferenceOperator`] otherwise). Roots within
/// `10⁻⁴(|ln|c||/τ + 1/τ)` right of the chain asymptote are not separated from the chain:
/// if no root lies right of that line, `root` is `None` and `abscissa` the asymptote.
/// The search does not step left of `Re λ = −300/τ` (where `|Q|² e^{−2 Re λ τ}` of the count nears overflow): a stable
/// equation whose roots all lie there gives [`SpectrumError::RootSearchFailed`].
///
/// ## Reference
/// G. Stépán, *Retarded Dynamical Systems*, Longman 1989, ch. 2 (root counting);
/// W. Michiels, S.-I. Niculescu, *Stability and Stabilization of Time-Delay Systems*,
/// SIAM 2007, ch. 1 (spectral abscissa of neutral equations and the chain).
pub fn rightmost_root(d: &QuasiPolynomial, warm_start: Option<Complex64>) -> Result<Rightmost> {
    let ratio = d.neutral_ratio().abs();
    if ratio >= 1.0 {
        return Err(SpectrumError::UnstableDifferenceOperator { ratio });
    }
    let tau = d.tau();
    let chain = d.chain();
    let (unstable, freqs0) = count_detail(d)?;
    let done = |root: Root| Rightmost {
        root: Some(root),
        abscissa: root.value.re.max(chain.asymptote),
        unstable,
        chain,
    };

    if tau == 0.0 || d.q().is_zero() {
        let poly = if tau == 0.0 {
            let n = d.p().degree();
            Poly::new(
                (0..=n)
                    .map(|k| d.p().coeff(k) + d.q().coeff(k))
                    .collect::<Vec<_>>(),
            )?
        } else {
            d.p().clone()
        };
        if poly.degree() == 0 {
            return Err(SpectrumError::ZeroPolynomial("P + Q has no roots"));
        }
        let best = poly
            .roots()?
            .into_iter()
            .filter_map(|r| newton_d(d, r))
            .max_by(|a, b| a.value.re.total_cmp(&b.value.re))
            .ok_or(SpectrumError::RootSearchFailed(
                "polynomial roots did not refine",
            ))?;
        return Ok(done(best));
    }

    let floor = if ratio > 0.0 {
        chain.asymptote + 1e-4 * (chain.asymptote.abs() + 1.0 / tau)
    } else {
        f64::NEG_INFINITY
    };
    let delta = |l: Complex64| 1e-7 * (1.0 + l.norm());
    let count = |sigma: f64| count_detail(&d.shifted(sigma)?);
    // Certificate: nothing right of Re λ* + δ.
    let certify = |r: Root| -> Result<Option<f64>> {
        let s = r.value.re + delta(r.value);
        if s <= floor {
            // Left of the chain's resolution limit: not certifiable here.
            return Ok(Some(floor));
        }
        match count(s)?.0 {
            RootCount::Exact(0) => Ok(None),
            _ => Ok(Some(s)),
        }
    };

    if let Some(w) = warm_start.filter(|w| w.re.is_finite() && w.im.is_finite()) {
        if let Some(r) = newton_d(d, w) {
            if certify(r)?.is_none() {
                return Ok(done(r));
            }
        }
    }

    let big = modulus_bound(d).max(1e-6);
    let positive = |c: &RootCount| !matches!(c, RootCount::Exact(0));

    let (mut lo, mut hi);
    let (mut lo_f, mut hi_f);
    if positive(&unstable) {
        lo = 0.0;
        lo_f = freqs0.clone();
        hi = big;
        loop {
            let (c, f) = count(hi)?;
            if !positive(&c) {
                hi_f = f;
                break;
            }
            lo = hi;
            lo_f = f;
            hi *= 2.0;
            if !hi.is_finite() {
                return Err(SpectrumError::RootSearchFailed(
                    "no upper bound on the roots",
                ));
            }
        }
    } else {
        hi = 0.0;
        hi_f = freqs0.clone();
        let mut h = 0.25 * big.max(1.0 / tau);
        if ratio == 0.0 && big > 8.0 / tau {
            // a retarded equation with a fast mode (e.g. a stiff truck damper): its roots
            // Re λ ≈ −ln(|λ| |p_n/q_m|)/τ fill the left half-plane densely far out, where
            // the counts are huge and ill-conditioned; bracket from near the axis instead
            h = 2.0 / tau;
        }
        let mut steps = 0;
        // left of Re λ = −300/τ the count's |Q(σ + μ)|² e^{−2στ} overflows; a retarded equation
        // with a fast mode (a large bound `big`) would step there first
        let overflow = -300.0 / tau;
        loop {
            let s = (-h).max(floor).max(overflow);
            let (c, f) = count(s)?;
            if positive(&c) {
                lo = s;
                lo_f = f;
                break;
            }
            hi = s;
            hi_f = f;
            if s == floor {
                return Ok(Rightmost {
                    root: None,
                    abscissa: chain.asymptote,
                    unstable,
                    chain,
                });
            }
            if s == overflow {
                return Err(SpectrumError::RootSearchFailed(
                    "no root right of Re λ = −300/τ, beyond which the count overflows",
                ));
            }
            h *= 2.0;
            steps += 1;
            if steps > 200 {
                return Err(SpectrumError::RootSearchFailed("no root found to the left"));
            }
        }
    }

    let scale = big.max(1e-3 / tau);
    // Newton is tried first on the initial bracket (cheap when it works: the certificate
    // catches a wrong root, and a failed certificate still moves `lo` right), then after
    // bisecting to ever smaller relative widths.
    for width_tol in [f64::INFINITY, 3e-2, 1e-3, 1e-6, 1e-9, 1e-12, 1e-14, 0.0] {
        let mut guard = 0;
        while hi - lo > width_tol * (scale + lo.abs() + hi.abs()) && guard < 200 {
            guard += 1;
            let mid = 0.5 * (lo + hi);
            let (c, f) = count(mid)?;
            if positive(&c) {
                lo = mid;
                lo_f = f;
            } else {
                hi = mid;
                hi_f = f;
            }
        }
        let mid = 0.5 * (lo + hi);
        let slack = (hi - lo) + 1e-9 * (1.0 + scale);
        // Candidates: the crossing frequencies of both bracket lines, then ω = 0. The first
        // converged root inside the bracket that passes the certificate is the answer.
        let cands: Vec<f64> = lo_f
            .as_slice()
            .iter()
            .chain(hi_f.as_slice())
            .copied()
            .chain(std::iter::once(0.0))
            .collect();
        for om in cands {
            let Some(r) = newton_d(d, Complex64::new(mid, om)) else {
                continue;
            };
            if r.value.re < lo - slack {
                continue;
            }
            match certify(r)? {
                None => return Ok(done(r)),
                Some(s) => {
                    if s > lo && s < hi {
                        lo = s;
                        lo_f = count(s)?.1;
                    }
                }
            }
        }
    }
    Err(SpectrumError::RootSearchFailed(
        "bracketed Newton did not produce a certified rightmost root",
    ))
}
