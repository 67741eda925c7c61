//! Root counts of a [`MultiQuasiPolynomial`] by the argument principle on a half-disc that
//! provably holds every root right of the line — no eigenvalues, no polynomial roots.

use crate::count::{RootCount, MARGINAL_TOL};
use crate::error::{check_finite, invalid, Result, SpectrumError};
use crate::multi::MultiQuasiPolynomial;
use crate::poly::horner_d;
use num_complex::Complex64;
use std::f64::consts::PI;

/// `Σ|c_k| r^k` and its first two derivatives in `r`.
#[inline]
fn abs_horner2(c: &[f64], r: f64) -> (f64, f64, f64) {
    let (mut a, mut da, mut d2a) = (0.0, 0.0, 0.0);
    for &x in c.iter().rev() {
        d2a = d2a * r + 2.0 * da;
        da = da * r + a;
        a = a * r + x.abs();
    }
    (a, da, d2a)
}

/// Upper bound on the number of walk steps before the count gives up.
const MAX_STEPS: usize = 2_000_000;

impl MultiQuasiPolynomial {
    /// A radius `R` such that every root with `Re λ ≥ σ` has `|λ| < R` (so in particular
    /// `|Im λ| < R`).
    ///
    /// # Method
    /// For `Re λ ≥ σ`, `|e^{−λh_j}| ≤ w_j = e^{−σh_j}`, so with `a_0` the `λⁿ` coefficient of
    /// `P_0` and `p_jk` the coefficients of `P_j`,
    ///
    /// `|D(λ)| ≥ A|λ|ⁿ − Σ_{k<n} S_k|λ|^k`,  `A = |a_0| − Σ_{j≥1} w_j|p_jn|`,
    /// `S_k = Σ_j w_j|p_jk|`
    ///
    /// (triangle inequality, term by term). If `A > 0` the right side is positive for
    /// `|λ| > R`, `R` the unique positive root of Cauchy's polynomial `A rⁿ = Σ S_k r^k`
    /// (unique because `A − Σ S_k r^{k−n}` increases strictly in `r`). So `D(λ) ≠ 0` there:
    /// every root with `Re λ ≥ σ` lies in `|λ| < R`. `R` is found by Newton's method on that
    /// increasing concave function from Fujiwara's bound `2 max_k (S_k/A)^{1/(n−k)} ≥ R`,
    /// enlarged by `10⁻⁹` relative and checked; Fujiwara's bound itself if the check fails.
    ///
    /// ## Requirements
    /// `A > 0`, i.e. `Σ_{j≥1} e^{−σh_j}|p_jn/a_0| < 1`: automatic for a retarded equation,
    /// for a neutral one true for `σ` right of the strip of its [`crate::DifferenceOperator`]
    /// when it is strongly stable ([`SpectrumError::UnstableDifferenceOperator`] with that
    /// sum otherwise). `σ` finite ([`SpectrumError::NonFinite`]) and not so far left that
    /// `e^{−σh_j}` overflows ([`SpectrumError::InvalidInput`] naming `shift sigma`).
    ///
    /// ## Reference
    /// M. Marden, *Geometry of Polynomials*, AMS 1966, ch. VII (Cauchy's bound by the
    /// positive root, Fujiwara's bound).
    pub fn root_radius(&self, sigma: f64) -> Result<f64> {
        check_finite("shift sigma", &[sigma])?;
        let n = self.degree();
        let terms = self.terms();
        let a0 = terms[0].poly.leading().abs();
        let mut neutral = 0.0;
        let mut small = [0.0f64; 8];
        let mut heap = Vec::new();
        let s: &mut [f64] = if n <= 8 {
            &mut small[..n]
        } else {
            heap.resize(n, 0.0);
            &mut heap
        };
        for t in terms {
            let w = (-sigma * t.delay).exp();
            let c = t.poly.coeffs();
            for (k, sk) in s.iter_mut().enumerate() {
                *sk += w * c.get(k).map_or(0.0, |x| x.abs());
            }
            if t.delay > 0.0 {
                neutral += w * t.poly.coeff(n).abs();
            }
        }
        if !neutral.is_finite() || s.iter().any(|x| !x.is_finite()) {
            return Err(invalid(
                "shift sigma",
                sigma,
                format!(
                    "sigma with finite weights e^(-sigma h_j), i.e. sigma > -700/h_max = {}",
                    wobble_fmt::num(-700.0 / self.max_delay())
                ),
            ));
        }
        let a = a0 - neutral;
        if a.is_nan() || a <= 0.0 {
            return Err(SpectrumError::UnstableDifferenceOperator {
                ratio: neutral / a0,
            });
        }
        if s.iter().all(|&x| x == 0.0) {
            return Ok(0.0);
        }
        let h = |r: f64| -> (f64, f64) {
            let mut v = a;
            let mut dv = 0.0;
            for (k, &sk) in s.iter().enumerate() {
                let m = (n - k) as f64;
                let t = sk / r.powi(m as i32);
                v -= t;
                dv += m * t / r;
            }
            (v, dv)
        };
        let fujiwara = 2.0
            * s.iter()
                .enumerate()
                .map(|(k, &sk)| (sk / a).powf(1.0 / (n - k) as f64))
                .fold(0.0, f64::max);
        // From Fujiwara's bound the first Newton step lands at or left of R (the function
        // is increasing and concave); from there the iterates increase monotonically to R,
        // so stop as soon as they stop increasing.
        let mut r = fujiwara;
        for it in 0..60 {
            let (v, dv) = h(r);
            let next = r - v / dv;
            if !(next.is_finite() && next > 0.0) || (it > 0 && next <= r) {
                break;
            }
            r = next;
        }
        let r = r * (1.0 + 1e-9);
        Ok(if r.is_finite() && h(r).0 > 0.0 && r <= fujiwara {
            r
        } else {
            fujiwara
        })
    }

    /// Number of roots with `Re λ > 0`, counted with multiplicity
    /// ([`MultiQuasiPolynomial::count_right_of`] at `σ = 0`).
    pub fn count_unstable(&self) -> Result<RootCount> {
        self.count_right_of(0.0)
    }

    /// Number of roots with `Re λ > σ`, counted with multiplicity, or
    /// [`RootCount::Marginal`] when a root lies within tolerance of the line `Re λ = σ`.
    ///
    /// # Method
    /// The argument principle on the boundary of the half-disc `{Re λ ≥ σ, |λ − σ| ≤ Ω}`,
    /// `Ω = 1.01 R + max(−σ, 0)` with `R` of [`MultiQuasiPolynomial::root_radius`]. The
    /// half-disc holds every root with `Re λ > σ` (they have `|λ| < R`, hence
    /// `|λ − σ| < R + max(−σ, 0)`), and every point of its arc has `|λ| ≥ Ω − max(−σ,0) > R`,
    /// where `D = a_0λⁿ(1 + E)` with `|E| < 1` (the bound of `root_radius`). So on the arc the
    /// argument of `D` is that of `a_0λⁿ` plus a principal value: no sampling is needed
    /// there, and by conjugate symmetry `2πN` equals the arc's change plus twice the change
    /// along the segment `σ + iω`, `ω` from `Ω` down to 0. Writing `φ` for the continuous
    /// argument of `D(σ+iω)/a_0` anchored at `φ(Ω) = n·atan2(Ω, σ) + Arg(D/(a_0λⁿ))`, this gives
    /// `N = φ(0)/π`.
    ///
    /// `φ` is followed from `Ω` to 0 in certified steps: with `M₂` a bound on `|D″|` on the
    /// step (term by term, `Σ_j e^{−σh_j}(A_j″ + 2h_jA_j′ + h_j²A_j)` where `A_j(r) = Σ|p_jk|r^k`
    /// at `r = |σ + iω|`, the largest modulus on the rest of the segment), Taylor's theorem
    /// gives `|D(λ − it′) − D(λ)| ≤ t′|D′(λ)| + t′²M₂/2` for `t′ ≤ t`, and the same bounds the
    /// length of the image path. The step `t` making this `0.9|D(λ)|` keeps `D` inside the
    /// disc of radius `0.9|D(λ)|` about `D(λ)`, so the argument changes by less than `π/2`
    /// and the principal value of `arg(D_new/D_old)` is the true change. A step twice as
    /// long is tried first and accepted if the path-length bound `L` is below
    /// `|D_old| + |D_new|`: the path then lies in an ellipse with those foci that excludes 0,
    /// and the principal value is again the change (accepted only when
    /// `(|D_old| + |D_new| − L)/2`, a lower bound of `|D|` on the path, exceeds the marginal
    /// tolerance, so roots near the line are still approached by safe steps).
    ///
    /// A point with `|D| ≤` [`MARGINAL_TOL`]` · scale`, or a certified step below `10⁻¹³ Ω`
    /// (a root so close to the line that the steps stall), reports [`RootCount::Marginal`]
    /// at that frequency: a root within about `MARGINAL_TOL · scale/|D′|` of the line is not
    /// counted either way. The arc cannot hold a root (proved above), so the line is the
    /// only part of the contour where this can happen.
    ///
    /// ## Requirements
    /// The bound of [`MultiQuasiPolynomial::root_radius`] must exist at `σ`
    /// ([`SpectrumError::UnstableDifferenceOperator`] otherwise); more than 2·10⁶ steps or a
    /// winding that is not an integer to 10⁻⁶ gives [`SpectrumError::CountFailed`].
    ///
    /// ## Reference
    /// P. Henrici, *Applied and Computational Complex Analysis*, vol. 1, Wiley 1974, §4.6
    /// (certified argument tracking); G. Stépán, *Retarded Dynamical Systems*, Longman 1989,
    /// ch. 2 (counting roots of quasi-polynomials along the imaginary axis).
    pub fn count_right_of(&self, sigma: f64) -> Result<RootCount> {
        Ok(self.count_walk(sigma, None)?.0)
    }

    /// [`MultiQuasiPolynomial::count_right_of`], and the frequency `ω` of the sample where
    /// `|D(σ+iω)|/scale`, deflated by a known root pair `known` (divided by
    /// `|λ − r||λ − r̄|/(1 + |λ|)²`), was smallest: a starting point for Newton towards
    /// another root near the line when the count is not zero.
    pub(crate) fn count_walk(
        &self,
        sigma: f64,
        known: Option<Complex64>,
    ) -> Result<(RootCount, f64)> {
        let r = self.root_radius(sigma)?;
        let mut omega_max = 1.01 * r + (-sigma).max(0.0);
        if omega_max <= 0.0 {
            omega_max = 1.0;
        }
        let n = self.degree();
        let terms = self.terms();
        let a0 = terms[0].poly.leading();
        let mut weights = [0.0f64; 8];
        let mut wheap = Vec::new();
        let w: &mut [f64] = if terms.len() <= 8 {
            &mut weights[..terms.len()]
        } else {
            wheap.resize(terms.len(), 0.0);
            &mut wheap
        };
        for (wj, t) in w.iter_mut().zip(terms) {
            *wj = (-sigma * t.delay).exp();
        }
        let w: &[f64] = w;
        // scale and M₂ at λ = σ + iω
        let bounds = |om: f64| -> (f64, f64) {
            let rr = (sigma * sigma + om * om).sqrt();
            let (mut sc, mut m2) = (0.0, 0.0);
            for (wj, t) in w.iter().zip(terms) {
                let (a, da, d2a) = abs_horner2(t.poly.coeffs(), rr);
                let h = t.delay;
                sc += wj * a;
                m2 += wj * (d2a + 2.0 * h * da + h * h * a);
            }
            (sc.max(f64::MIN_POSITIVE), m2)
        };
        // D and D′ at σ + iω: |e^{−λh_j}| = w_j is fixed on the line, only the phase moves
        let at = |om: f64| -> (Complex64, Complex64) {
            let l = Complex64::new(sigma, om);
            let (mut v, mut dv) = horner_d(terms[0].poly.coeffs(), l);
            for (wj, t) in w.iter().zip(terms).skip(1) {
                let (p, dp) = horner_d(t.poly.coeffs(), l);
                let (sn, cs) = (om * t.delay).sin_cos();
                let e = Complex64::new(wj * cs, -wj * sn);
                v += p * e;
                dv += (dp - p * t.delay) * e;
            }
            (v, dv)
        };

        let l = Complex64::new(sigma, omega_max);
        let (mut v, mut dv) = at(omega_max);
        let mut phi = n as f64 * omega_max.atan2(sigma) + (v / (l.powu(n as u32) * a0)).arg();
        let mut om = omega_max;
        let mut steps = 0usize;
        let (mut best, mut best_om) = (f64::INFINITY, omega_max);
        // the optimistic step is tried only while |D| is not falling (approaching a root it
        // is mostly refused, and each refusal costs an evaluation)
        let mut rising = true;
        loop {
            let (sc, m2) = bounds(om);
            let vn = v.norm();
            if vn <= MARGINAL_TOL * sc {
                return Ok((RootCount::Marginal { omega: om }, om));
            }
            let mut rel = vn / sc;
            if let Some(k) = known {
                let l = Complex64::new(sigma, om);
                rel *= (1.0 + l.norm()).powi(2) / ((l - k).norm() * (l - k.conj()).norm());
            }
            if rel < best {
                best = rel;
                best_om = om;
            }
            if om == 0.0 {
                break;
            }
            let dn = dv.norm();
            // the step t with t|D′| + t²M₂/2 = ρ|D|
            let step_for =
                |rho: f64| 2.0 * rho * vn / (dn + (dn * dn + 2.0 * rho * m2 * vn).sqrt());
            let safe = step_for(0.9);
            // (a NaN step, from a non-finite D, stops here too)
            if safe.is_nan() || safe < 1e-13 * omega_max {
                return Ok((RootCount::Marginal { omega: om }, om));
            }
            // An optimistic step first: the image of the step is a path of length at most
            // t|D′| + t²M₂/2; if that is below |D_old| + |D_new| the path lies in an ellipse
            // with foci D_old, D_new that excludes 0, so the principal arg(D_new/D_old) is
            // its change. Otherwise the safe step (|ΔD| ≤ 0.9|D_old|) needs no check.
            let bold = step_for(1.8);
            let mut accepted = None;
            if rising && bold > safe {
                let next = if bold >= om { 0.0 } else { om - bold };
                let t = om - next;
                let (v2, dv2) = at(next);
                // |D| ≥ (|D_old| + |D_new| − length)/2 on the path: demand more than the
                // marginal tolerance, so that a root near the line is still approached by
                // safe steps and reported marginal
                if vn + v2.norm() - (t * dn + 0.5 * t * t * m2) > 2.0 * MARGINAL_TOL * sc {
                    accepted = Some((next, v2, dv2));
                }
            }
            let (next, v2, dv2) = match accepted {
                Some(a) => a,
                None => {
                    let next = if safe >= om { 0.0 } else { om - safe };
                    let (v2, dv2) = at(next);
                    (next, v2, dv2)
                }
            };
            phi += (v2 / v).arg();
            rising = v2.norm() >= vn;
            v = v2;
            dv = dv2;
            om = next;
            steps += 1;
            if steps > MAX_STEPS {
                return Err(SpectrumError::CountFailed { winding: phi / PI });
            }
        }
        let winding = phi / PI;
        let nr = winding.round();
        if (winding - nr).abs() > 1e-6 || nr < -0.5 {
            return Err(SpectrumError::CountFailed { winding });
        }
        Ok((RootCount::Exact(nr as usize), best_om))
    }
}
