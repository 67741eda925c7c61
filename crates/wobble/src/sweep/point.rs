//! One grid point: the verdict, the unstable-root count and the abscissa of a model at
//! one parameter point (the quasi-polynomial (3.4.8) or the Jacobian's polynomial).

use super::*;

/// The cell at one parameter point (validated), and the rightmost root to warm-start the
/// next point with (delayed skater only).
///
/// `warm` is a guess of the rightmost root (e.g. from a neighbouring grid point); it only
/// changes the cost, never the certified answer beyond the root finder's tolerance.
pub fn evaluate(
    model: ModelKind,
    p: &Params,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    if model.has_delay_at(p) && p.distributed_delay() {
        distributed(p).map(|c| (c, None))
    } else if model.has_delay_at(p) {
        delayed(p, warm)
    } else {
        Ok((polynomial(model.effective(p), p)?, None))
    }
}

/// The cell at one parameter point (validated) without the delayed skater's spectral
/// abscissa: for τ > 0 [`classify_quasi_count`] (abscissa NaN except when essentially
/// unstable), otherwise as [`evaluate`]. Same verdict and count as [`evaluate`].
pub fn evaluate_verdict(model: ModelKind, p: &Params) -> Result<Cell, StabilityError> {
    if model.has_delay_at(p) && p.distributed_delay() {
        return distributed(p);
    }
    if model.has_delay_at(p) && p.separate_delays().is_some() {
        // separate reflex delays: the two-delay count is the certificate of the rightmost
        // root there, no cheaper shortcut
        return two_delays(p, None).map(|(mut cell, _)| {
            if cell.verdict != Some(Verdict::EssentiallyUnstable) {
                cell.abscissa = f64::NAN;
            }
            cell
        });
    }
    if model.has_delay_at(p) && p.c_t > 0.0 {
        // damped trucks: the retarded (σ, φ, β) function has no shortcut here yet
        return delayed(p, None).map(|(cell, _)| cell);
    }
    if model.has_delay_at(p) {
        let (c, b, k, g) =
            linear::delayed_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
        classify_quasi_count(c, b, k, g, p.tau)
    } else {
        Ok(polynomial(model.effective(p), p)?)
    }
}

use crate::linear::{is_real, on_axis};

/// The skater through a distributed delay ([`linear::distributed`]): the report's verdict,
/// count and rightmost root.
fn distributed(p: &Params) -> Result<Cell, StabilityError> {
    let s = linear::local_stability(ModelKind::DelayedPd, p)?;
    Ok(Cell {
        verdict: Some(s.verdict),
        abscissa: s.rightmost_roots.first().map_or(f64::NAN, |z| z.re),
        unstable: s.unstable_root_count.map(|n| n as u32),
    })
}

/// The models without delay: roots of det(λI − J).
fn polynomial(model: ModelKind, p: &Params) -> Result<Cell, StabilityError> {
    let j = match linear::ode_jacobian(model, p) {
        Ok(j) => j,
        Err(StabilityError::SingularPd { .. }) => return Ok(Cell::UNDECIDED),
        Err(e) => return Err(e),
    };
    let coeffs = linear::characteristic_polynomial(&j);
    let roots = Poly::new(coeffs)?.roots()?;
    let abscissa = roots.iter().fold(f64::NEG_INFINITY, |a, z| a.max(z.re));
    let unstable = linear::unstable_roots(&roots).count() as u32;
    let verdict = linear::classify(&roots);
    Ok(Cell {
        verdict: Some(verdict),
        abscissa,
        unstable: Some(unstable),
    })
}

/// The delayed skater (τ > 0): count and certified rightmost root of (3.4.8).
fn delayed(
    p: &Params,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    if p.separate_delays().is_some() {
        return two_delays(p, warm);
    }
    if p.c_t > 0.0 {
        // damped trucks: the retarded (σ, φ, β) characteristic function
        let d = linear::damped_quasi_polynomial(p)?;
        let d0 = d.p().coeff(0) + d.q().coeff(0);
        return classify_retarded(&d, d0, warm);
    }
    let (c, b, k, g) =
        linear::delayed_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    classify_quasi(c, b, k, g, p.tau, warm)
}

/// The PD skater with separate delays τ_P, τ_D
/// ([`linear::two_delays::two_delay_quasi_polynomial`]): the count and certified rightmost
/// root of [`wobble_spectrum::MultiQuasiPolynomial::rightmost_root`] (warm-started by
/// `warm`, the previous point of the row), with D(0) = k − g = s p − α_g² deciding static
/// instability as for (3.4.8). An unstable difference operator 1 + α_V θ_a d e^{−λτ_D}
/// (|α_V θ_a d| ≥ 1) is essentially unstable, its abscissa the chain's ln|d̃|/τ_D. If
/// the certificate fails, the count by the argument principle and the rightmost root of the
/// collocated generator ([`Pseudospectral::spectrum_multi`]).
fn two_delays(
    p: &Params,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    let d = linear::two_delays::two_delay_quasi_polynomial(p)?;
    let (plant, pp, _) =
        linear::two_delays::skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    let d0 = plant.s * pp - plant.g;
    let chain = d.chain();
    if !chain.difference_operator_stable {
        return Ok((
            Cell {
                verdict: Some(Verdict::EssentiallyUnstable),
                abscissa: chain.asymptote,
                unstable: None,
            },
            None,
        ));
    }
    let (unstable, abscissa, root) = match d.rightmost_root(warm) {
        Ok(r) => (r.unstable, r.abscissa, r.root.map(|x| x.value)),
        Err(_) => {
            let count = d.count_unstable()?;
            let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
            let root = ps.spectrum_multi(&d)?.rightmost().map(|r| {
                let z = r.value;
                if z.im < 0.0 {
                    z.conj()
                } else {
                    z
                }
            });
            let abscissa = root.map_or(chain.asymptote, |z| z.re.max(chain.asymptote));
            (count, abscissa, root)
        }
    };
    Ok((cell_of(unstable, abscissa, root, d0), root))
}

/// Verdict, abscissa and count of a retarded quasi-polynomial D (τ > 0; the damped
/// skater's), D(0) = `d0`, with the rightmost root for the next warm start.
fn classify_retarded(
    d: &QuasiPolynomial,
    d0: f64,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    let (unstable, abscissa, root) = match rightmost_root(d, warm) {
        Ok(r) => (r.unstable, r.abscissa, r.root.map(|x| x.value)),
        Err(_) => rightmost_fallback(d, 0.0, d.tau())?,
    };
    Ok((cell_of(unstable, abscissa, root, d0), root))
}

/// The cell of a count, an abscissa and the rightmost root, D(0) = `d0` (its sign decides
/// static instability).
fn cell_of(unstable: RootCount, abscissa: f64, root: Option<Complex64>, d0: f64) -> Cell {
    let verdict = match unstable {
        RootCount::Exact(0) => Verdict::AsymptoticallyStable,
        RootCount::Exact(_) => unstable_kind(d0, root),
        RootCount::Marginal { .. } => match root {
            Some(z) if z.re > 0.0 && !on_axis(z) => unstable_kind(d0, root),
            _ => Verdict::MarginallyStable,
        },
    };
    Cell {
        verdict: Some(verdict),
        abscissa,
        unstable: unstable.unstable().map(|n| n as u32),
    }
}

/// Verdict, abscissa and count of D(λ) = (1 + c e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − g,
/// τ > 0, with the rightmost root for the next warm start.
pub fn classify_quasi(
    c: f64,
    b: f64,
    k: f64,
    g: f64,
    tau: f64,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    if c.abs() >= 1.0 {
        // the chain of 1 + c e^{−λτ} lies on Re λ = ln|c|/τ ≥ 0
        return Ok((
            Cell {
                verdict: Some(Verdict::EssentiallyUnstable),
                abscissa: c.abs().ln() / tau,
                unstable: None,
            },
            None,
        ));
    }
    let d = QuasiPolynomial::second_order(c, b, k, g, tau)?;
    let (unstable, abscissa, root) = match rightmost_root(&d, warm) {
        Ok(r) => (r.unstable, r.abscissa, r.root.map(|x| x.value)),
        Err(_) => rightmost_fallback(&d, c, tau)?,
    };
    let verdict = match unstable {
        RootCount::Exact(0) => Verdict::AsymptoticallyStable,
        RootCount::Exact(_) => unstable_kind(k - g, root),
        RootCount::Marginal { .. } => match root {
            Some(z) if z.re > 0.0 && !on_axis(z) => unstable_kind(k - g, root),
            _ => Verdict::MarginallyStable,
        },
    };
    Ok((
        Cell {
            verdict: Some(verdict),
            abscissa,
            unstable: unstable.unstable().map(|n| n as u32),
        },
        root,
    ))
}

/// Verdict and count of D(λ) of [`classify_quasi`] without the spectral abscissa (NaN in
/// the cell unless essentially unstable): the same verdict at a fraction of the cost.
///
/// # Method
/// The number of roots with Re λ > 0 ([`wobble_spectrum::count_unstable`]) decides
/// stable against unstable. An unstable point is statically unstable, as in
/// `classify_quasi`, when D(0) = k − g < 0 or when the rightmost root is real; the latter
/// is read off D on the real half-line (below, `rightmost_is_real`) and the counts
/// [`wobble_spectrum::count_right_of`] instead of the rightmost root. Where that is not
/// conclusive (a root on the imaginary axis, a real root that is (nearly) double, a real
/// and a complex root with the same real part to within 2⁻²⁰ of the search interval) the
/// cell is computed by [`classify_quasi`], so the verdict never depends on the shortcut.
pub fn classify_quasi_count(
    c: f64,
    b: f64,
    k: f64,
    g: f64,
    tau: f64,
) -> Result<Cell, StabilityError> {
    let full = || {
        classify_quasi(c, b, k, g, tau, None).map(|(mut cell, _)| {
            if cell.verdict != Some(Verdict::EssentiallyUnstable) {
                cell.abscissa = f64::NAN;
            }
            cell
        })
    };
    if c.abs() >= 1.0 {
        return full();
    }
    let d = QuasiPolynomial::second_order(c, b, k, g, tau)?;
    let n = match wobble_spectrum::count_unstable(&d) {
        Ok(RootCount::Exact(n)) => n,
        _ => return full(),
    };
    let verdict = if n == 0 {
        Verdict::AsymptoticallyStable
    } else if k - g < 0.0 {
        Verdict::StaticallyUnstable
    } else {
        match rightmost_is_real(&d, c, b, k, g, tau) {
            Some(true) => Verdict::StaticallyUnstable,
            Some(false) => Verdict::DynamicallyUnstable,
            None => return full(),
        }
    };
    Ok(Cell {
        verdict: Some(verdict),
        abscissa: f64::NAN,
        unstable: Some(n as u32),
    })
}

/// Whether the rightmost root of D(λ) = (1 + c e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − g
/// (3.4.8) is real, for |c| < 1, D(0) = k − g ≥ 0 and at least one root with Re λ > 0;
/// `None` when this cannot be decided here.
///
/// # Method
/// On the real half-line f(x) = D(x) = x² − g + e^{−xτ}(c x² + b x + k). Since
/// e^{−xτ} ≤ 1, f(x) ≥ (1 − |c|)x² − |b|x − |k| − max(g, 0) > 0 beyond the positive
/// root X of that quadratic: every real root ≥ 0 lies in [0, X]. [0, X] is searched from
/// the right by bisection, a piece [a, b] being free of roots when the lower bound
/// (f(a) + f(b))/2 − L(b − a)/2 > 0 with L ≥ |f'| on it,
/// L = 2b + e^{−aτ}(τ(|c|b² + |b|b + |k|) + 2|c|b + |b|).
/// - No real root ≥ 0: the unstable roots are complex, the rightmost too: `Some(false)`.
/// - The rightmost sign change in [a, b] (f(a) < 0 < f(b), no root right of b): if exactly
///   one root has Re λ > a it is that real root (`Some(true)`); if a root has Re λ > b it
///   is complex (`Some(false)`); otherwise [a, b] is halved, at most 20 times.
fn rightmost_is_real(
    d: &QuasiPolynomial,
    c: f64,
    b: f64,
    k: f64,
    g: f64,
    tau: f64,
) -> Option<bool> {
    let f = |x: f64| x * x - g + (-x * tau).exp() * ((c * x + b) * x + k);
    let lip = |lo: f64, hi: f64| {
        2.0 * hi
            + (-lo * tau).exp()
                * (tau * ((c.abs() * hi + b.abs()) * hi + k.abs()) + 2.0 * c.abs() * hi + b.abs())
    };
    let a2 = 1.0 - c.abs();
    let c0 = k.abs() + g.max(0.0);
    let x_max = (b.abs() + (b * b + 4.0 * a2 * c0).sqrt()) / (2.0 * a2) * (1.0 + 1e-9) + 1e-12;
    if !x_max.is_finite() {
        return None;
    }
    let min_width = x_max * (2f64).powi(-48);
    // Right-first depth-first search for the rightmost piece with a sign change.
    let mut stack: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
    stack.push((0.0, x_max, f(0.0), f(x_max)));
    let mut change = None;
    while let Some((lo, hi, flo, fhi)) = stack.pop() {
        if !(flo.is_finite() && fhi.is_finite()) {
            return None;
        }
        if fhi <= 0.0 {
            // f > 0 right of hi was established, so hi itself is (next to) a root
            return None;
        }
        if flo < 0.0 {
            change = Some((lo, hi, flo, fhi));
            break;
        }
        if 0.5 * (flo + fhi) - 0.5 * lip(lo, hi) * (hi - lo) > 0.0 {
            continue;
        }
        if hi - lo < min_width {
            return None; // a (nearly) double root, or f = 0 at lo
        }
        let m = 0.5 * (lo + hi);
        let fm = f(m);
        stack.push((lo, m, flo, fm));
        stack.push((m, hi, fm, fhi));
    }
    let Some((mut lo, mut hi, _, mut fhi)) = change else {
        return Some(false);
    };
    for _ in 0..=20 {
        match wobble_spectrum::count_right_of(d, lo) {
            Ok(RootCount::Exact(1)) => return Some(true),
            Ok(RootCount::Exact(_)) => {}
            _ => return None,
        }
        match wobble_spectrum::count_right_of(d, hi) {
            Ok(RootCount::Exact(0)) => {}
            Ok(RootCount::Exact(_)) => return Some(false),
            _ => return None,
        }
        // the rightmost sign change in [lo, hi]: the right half if it has one or is not
        // free of roots, else the left half
        let m = 0.5 * (lo + hi);
        let fm = f(m);
        if fm < 0.0 {
            lo = m;
        } else if fm > 0.0 && 0.5 * (fm + fhi) - 0.5 * lip(m, hi) * (hi - m) > 0.0 {
            hi = m;
            fhi = fm;
        } else {
            return None;
        }
    }
    None
}

/// When the count-bracketed Newton of `rightmost_root` does not certify a root (it happens
/// at a few points next to the saddle-node line, where a real root sits near λ = 0): the
/// count from the argument principle and the rightmost root from the pseudospectral
/// method, which is slower (≈ 1 ms) but has no such failure.
fn rightmost_fallback(
    d: &QuasiPolynomial,
    c: f64,
    tau: f64,
) -> Result<(RootCount, f64, Option<Complex64>), StabilityError> {
    let count = wobble_spectrum::count_unstable(d)?;
    let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
    let spectrum = ps.spectrum_quasi(d)?;
    let root = spectrum.rightmost().map(|r| {
        let z = r.value;
        if z.im < 0.0 {
            z.conj()
        } else {
            z
        }
    });
    let chain = if c == 0.0 {
        f64::NEG_INFINITY
    } else {
        c.abs().ln() / tau
    };
    let abscissa = root.map_or(chain, |z| z.re.max(chain));
    Ok((count, abscissa, root))
}

/// Static if a real root is unstable: D(0) = k − g < 0 (D(x) → +∞ as x → +∞, so a positive
/// real root exists) or the rightmost root is real; dynamic otherwise.
fn unstable_kind(d0: f64, root: Option<Complex64>) -> Verdict {
    if d0 < 0.0 || root.is_some_and(is_real) {
        Verdict::StaticallyUnstable
    } else {
        Verdict::DynamicallyUnstable
    }
}
