//! Certified rightmost root of a [`MultiQuasiPolynomial`]: collocation (or a warm start),
//! Newton on `D`, and the argument-principle count as the certificate.

use crate::count::RootCount;
use crate::error::{Result, SpectrumError};
use crate::multi::MultiQuasiPolynomial;
use crate::pseudospectral::{newton, snap_real, Pseudospectral, PseudospectralOptions, Root};
use crate::rightmost::Rightmost;
use num_complex::Complex64;

const NEWTON_TOL: f64 = 1e-12;
const NEWTON_ITER: usize = 50;

/// What certifying a candidate rightmost root found.
enum Certificate {
    /// `λ*` is the rightmost root; the unstable count when the certificate implies it.
    Rightmost(Option<RootCount>),
    /// Some root lies right of the line `Re λ = s`: the candidate is not the rightmost;
    /// `(s, ω)` with `ω` where `|D|` was smallest along that line (a Newton start).
    Missed(Option<(f64, f64)>),
    /// The candidate lies too close to the neutral chain's strip to be certified.
    InChain,
}

impl MultiQuasiPolynomial {
    fn newton_root(&self, l0: Complex64) -> Option<Root> {
        let f = |l: Complex64| {
            let (v, dv) = self.eval_with_derivative(l);
            let step = if dv == Complex64::new(0.0, 0.0) {
                None
            } else {
                Some(v / dv)
            };
            (v.norm() / self.scale(l), step)
        };
        newton(l0, NEWTON_TOL, NEWTON_ITER, &f).map(|r| {
            let mut r = snap_real(r, NEWTON_TOL, NEWTON_ITER, &f);
            if r.value.im < 0.0 {
                r.value = r.value.conj();
            }
            r
        })
    }

    /// Newton on `D(λ)/((λ − k)(λ − k̄))` from `l0`: a root other than the known `k`
    /// (to be polished on `D` itself).
    fn newton_deflated(&self, l0: Complex64, k: Complex64) -> Option<Complex64> {
        let mut l = l0;
        for _ in 0..40 {
            let (v, dv) = self.eval_with_derivative(l);
            if v.norm() <= 1e-15 * self.scale(l) {
                // at a root to rounding: D′/D would be infinite
                return Some(l);
            }
            let mut q = dv / v;
            q -= (l - k).inv();
            if k.im != 0.0 {
                q -= (l - k.conj()).inv();
            }
            let step = q.inv();
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            l -= step;
            if step.norm() <= 1e-10 * (1.0 + l.norm()) {
                break;
            }
        }
        Some(l)
    }

    /// `δ = 10⁻⁷(1 + |λ|)`, then `10⁻⁵(1 + |λ|)` if the count is marginal at the first line.
    fn certify(&self, r: &Root, floor: f64) -> Result<Certificate> {
        let z = r.value;
        let size = 1.0 + z.norm();
        let pair = if z.im == 0.0 { 1 } else { 2 };
        // The unstable count implied by "the roots right of a line left of 0 are exactly
        // λ* (and its conjugate)": 0 or `pair`; none if λ* is too close to the axis.
        let implied = |line: f64| -> Option<RootCount> {
            if z.re.abs() <= 1e-7 * size || line > 0.0 {
                None
            } else if z.re < 0.0 {
                Some(RootCount::Exact(0))
            } else {
                Some(RootCount::Exact(pair))
            }
        };
        // 1. A line well left of λ*: if exactly λ* (and λ̄*) lie right of it, λ* is the
        //    rightmost. The walk passes λ* at a distance η, so it is short.
        let eta = 0.1 * (1.0 + z.re.abs());
        let left = z.re - eta;
        if left > floor {
            if let (RootCount::Exact(k), _) = self.count_walk(left, None)? {
                if k == pair {
                    return Ok(Certificate::Rightmost(implied(left)));
                }
            }
        }
        // 2. A line just right of λ*: nothing may lie right of it.
        for rel in [1e-7, 1e-5] {
            let s = z.re + rel * size;
            if s <= floor {
                return Ok(Certificate::InChain);
            }
            match self.count_walk(s, Some(z))? {
                (RootCount::Exact(0), _) => {
                    let unstable = if s <= 0.0 {
                        Some(RootCount::Exact(0))
                    } else {
                        None
                    };
                    return Ok(Certificate::Rightmost(unstable));
                }
                (RootCount::Exact(_), om) => return Ok(Certificate::Missed(Some((s, om)))),
                (RootCount::Marginal { .. }, _) => continue,
            }
        }
        Ok(Certificate::Missed(None))
    }

    /// The rightmost characteristic root, certified, and the number of roots with `Re λ > 0`.
    ///
    /// # Method
    /// 1. A warm start (e.g. the previous point of a sweep) is refined by Newton on `D`
    ///    with the analytic `D′`. If the certificate below fails (a sweep crossing a
    ///    switch of the rightmost branch), Newton restarts up to three times: from the
    ///    point of the certificate's line where `|D|/scale`, deflated by the rejected root,
    ///    was smallest, on `D/((λ − r)(λ − r̄))` (so it cannot return to `r`), then polished
    ///    on `D`. The root that overtook lies right of that line, usually near that point.
    /// 2. Otherwise, or if that root is not certified, the generator is collocated
    ///    ([`Pseudospectral::spectrum_multi`], `N = 24`, then 48 and 96) and its refined
    ///    roots sorted by real part.
    /// 3. A candidate `λ*` is accepted only if the independent count
    ///    ([`MultiQuasiPolynomial::count_right_of`]) certifies it: either exactly `λ*` (with
    ///    `λ̄*`: a count of 1 for a real, 2 for a complex root) lies right of the line
    ///    `Re λ = Re λ* − η`, `η = 0.1(1 + |Re λ*|)` (a short walk: it passes `λ*` at a
    ///    distance `η`), or, failing that, no root lies right of `Re λ* + δ`,
    ///    `δ = 10⁻⁷(1 + |λ*|)` (`10⁻⁵(1 + |λ*|)` if that line is marginal). So the answer is
    ///    never "a root, but not the rightmost" by more than `δ`.
    ///
    /// The unstable count follows from the certificate when its line is left of the axis
    /// (the roots right of it are known: `Exact(0)`, or `Exact(1 or 2)` when `Re λ* > 0`),
    /// otherwise it is one more count at `σ = 0`. A warm start that certifies costs one
    /// Newton run and one count: the fast path of a sweep.
    ///
    /// A polynomial (no positive delay) takes its roots from the companion eigenvalues
    /// through the same path.
    ///
    /// ## Requirements
    /// A strongly stable difference operator (`Σ|a_j/a_0| < 1` over the neutral terms;
    /// [`SpectrumError::UnstableDifferenceOperator`] otherwise). Roots left of
    /// `σ_hi + 10⁻⁴(|σ_hi| + 1/h_m)`, `σ_hi` the upper end of the chain's strip
    /// ([`crate::DifferenceOperator::strip`]), are not separated from the chain: if no
    /// root lies right of that line, `root` is `None` and `abscissa` the chain's
    /// ([`MultiQuasiPolynomial::chain`]). If no collocation finds a certifiable root,
    /// [`SpectrumError::RootSearchFailed`].
    pub fn rightmost_root(&self, warm_start: Option<Complex64>) -> Result<Rightmost> {
        let chain = self.chain();
        if !chain.difference_operator_stable {
            return Err(SpectrumError::UnstableDifferenceOperator { ratio: chain.ratio });
        }
        let sigma_hi = self.difference_operator().strip.1;
        let floor = if sigma_hi.is_finite() {
            sigma_hi + 1e-4 * (sigma_hi.abs() + 1.0 / self.max_delay())
        } else {
            f64::NEG_INFINITY
        };
        let done = |root: Root, implied: Option<RootCount>| -> Result<Rightmost> {
            let unstable = match implied {
                Some(c) => c,
                None => self.count_unstable()?,
            };
            Ok(Rightmost {
                root: Some(root),
                abscissa: root.value.re.max(chain.asymptote),
                unstable,
                chain,
            })
        };
        if let Some(w) = warm_start.filter(|w| w.re.is_finite() && w.im.is_finite()) {
            let mut start = w;
            // a sweep crossing a switch of the rightmost branch: the failed certificate's
            // line points at the root that overtook (Newton from where |D| was smallest
            // on it), a few times before falling back to collocation
            for _ in 0..4 {
                let Some(r) = self.newton_root(start) else {
                    break;
                };
                match self.certify(&r, floor)? {
                    Certificate::Rightmost(u) => return done(r, u),
                    Certificate::Missed(Some((s, om))) if r.value.re < s => {
                        match self.newton_deflated(Complex64::new(s, om), r.value) {
                            Some(z) => start = z,
                            None => break,
                        }
                    }
                    _ => break,
                }
            }
        }
        for nodes in [24usize, 48, 96] {
            let mut ps = Pseudospectral::new(PseudospectralOptions::default().nodes(nodes))?;
            let spec = ps.spectrum_multi(self)?;
            let Some(top) = spec.rightmost() else {
                continue;
            };
            match self.certify(&top, floor)? {
                Certificate::Rightmost(u) => return done(top, u),
                Certificate::InChain => {
                    // nothing certifiable right of the chain's resolution line, if the count
                    // agrees that nothing lies there
                    if self.count_right_of(floor)? == RootCount::Exact(0) {
                        return Ok(Rightmost {
                            root: None,
                            abscissa: chain.asymptote,
                            unstable: self.count_unstable()?,
                            chain,
                        });
                    }
                }
                Certificate::Missed(_) => {}
            }
        }
        Err(SpectrumError::RootSearchFailed(
            "collocation with up to 96 nodes gave no root certified by the count",
        ))
    }
}
