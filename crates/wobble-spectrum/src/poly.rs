//! Real polynomials: evaluation, roots, Hurwitz determinants and the Routh–Hurwitz test.

use crate::dense;
use crate::error::{check_finite, Result, SpectrumError};
use faer::Mat;
use num_complex::Complex64;

/// A real polynomial `c[0] + c[1] x + … + c[n] xⁿ`, stored with ascending coefficients and
/// trailing (highest-order) zeros removed. The zero polynomial has no coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly {
    c: Vec<f64>,
}

impl Poly {
    /// Builds a polynomial from ascending coefficients `c[0] + c[1] x + …`.
    ///
    /// ## Requirements
    /// All coefficients finite ([`SpectrumError::NonFinite`] otherwise).
    pub fn new(ascending: impl Into<Vec<f64>>) -> Result<Self> {
        let mut c = ascending.into();
        check_finite("polynomial coefficient", &c)?;
        while c.last() == Some(&0.0) {
            c.pop();
        }
        Ok(Self { c })
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self { c: Vec::new() }
    }

    /// Builds the monic-times-`lead` polynomial `lead · Π (x − rᵢ)` from its roots. Complex
    /// roots must come in conjugate pairs; the (rounding-level) imaginary parts of the
    /// product are dropped.
    pub fn from_roots(lead: f64, roots: &[Complex64]) -> Result<Self> {
        check_finite("leading coefficient", &[lead])?;
        for r in roots {
            check_finite("root", &[r.re, r.im])?;
        }
        let mut c = vec![Complex64::new(lead, 0.0)];
        for &r in roots {
            c.push(Complex64::new(0.0, 0.0));
            for k in (1..c.len()).rev() {
                let prev = c[k - 1];
                c[k] = prev - r * c[k];
            }
            c[0] = -r * c[0];
        }
        // c now holds ascending coefficients.
        Self::new(c.iter().map(|z| z.re).collect::<Vec<_>>())
    }

    /// Ascending coefficients (empty for the zero polynomial).
    pub fn coeffs(&self) -> &[f64] {
        &self.c
    }

    /// Degree; the zero polynomial and nonzero constants both report 0.
    pub fn degree(&self) -> usize {
        self.c.len().saturating_sub(1)
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.c.is_empty()
    }

    /// Leading coefficient (0 for the zero polynomial).
    pub fn leading(&self) -> f64 {
        self.c.last().copied().unwrap_or(0.0)
    }

    /// Coefficient of `x^k` (0 beyond the degree).
    pub fn coeff(&self, k: usize) -> f64 {
        self.c.get(k).copied().unwrap_or(0.0)
    }

    /// Value at a real point, by Horner's rule.
    pub fn eval(&self, x: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
    }

    /// Value at a complex point, by Horner's rule.
    pub fn eval_complex(&self, z: Complex64) -> Complex64 {
        horner(&self.c, z)
    }

    /// Value and first derivative at a complex point.
    ///
    /// # Method
    /// Horner's rule run twice in one pass: `p ← p z + a`, `p′ ← p′ z + p`.
    ///
    /// ## Requirements
    /// None.
    ///
    /// ## Reference
    /// D. E. Knuth, *The Art of Computer Programming*, vol. 2, §4.6.4.
    pub fn eval_with_derivative(&self, z: Complex64) -> (Complex64, Complex64) {
        horner_d(&self.c, z)
    }

    /// `Σ |c_k| |z|^k`, the natural scale for the rounding error of [`Poly::eval_complex`].
    pub fn abs_scale(&self, r: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &a| acc * r + a.abs())
    }

    /// The derivative polynomial.
    pub fn derivative(&self) -> Poly {
        Poly {
            c: self
                .c
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, &a)| k as f64 * a)
                .collect(),
        }
    }

    /// The shifted polynomial `x ↦ p(x + s)` (Taylor shift by repeated synthetic division).
    pub fn shifted(&self, s: f64) -> Poly {
        let mut c = self.c.clone();
        taylor_shift(&mut c, s);
        Poly { c }
    }

    /// `p(x) · q(x)`.
    pub fn mul(&self, other: &Poly) -> Poly {
        if self.is_zero() || other.is_zero() {
            return Poly::zero();
        }
        let mut c = vec![0.0; self.c.len() + other.c.len() - 1];
        for (i, &a) in self.c.iter().enumerate() {
            for (j, &b) in other.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Poly { c }
    }

    /// All complex roots, with multiplicity.
    ///
    /// # Method
    /// Exact zero roots are split off; degrees 1 and 2 use the closed forms (the quadratic
    /// in its cancellation-free form). Higher degrees run the Aberth–Ehrlich simultaneous
    /// iteration (Gauss–Seidel sweeps, start on a circle of the coefficients' geometric-mean
    /// radius) until every correction or residual is at rounding level; the result is then
    /// made conjugate-symmetric (roots with `|Im| ≤ 10⁻⁸(1 + |z|)` taken real). If the
    /// iteration does not converge within 80 sweeps or the roots do not pair up, the
    /// eigenvalues of the balanced companion matrix (faer's real Schur/QR algorithm) are used
    /// instead, each polished by up to three Newton steps kept only if they lower `|p|`.
    ///
    /// ## Requirements
    /// A nonzero polynomial ([`SpectrumError::ZeroPolynomial`] otherwise). Complex roots are
    /// returned in conjugate pairs; order is unspecified. Multiple roots are accurate to the
    /// usual `ε^{1/m}` of an `m`-fold root.
    ///
    /// ## Reference
    /// O. Aberth, *Iteration methods for finding all zeros of a polynomial simultaneously*,
    /// Math. Comp. 27 (1973) 339–344; D. A. Bini, *Numerical computation of polynomial zeros
    /// by means of Aberth's method*, Numer. Algorithms 13 (1996) 179–200; A. Edelman,
    /// H. Murakami, *Polynomial roots from companion matrix eigenvalues*, Math. Comp. 64
    /// (1995) 763–776.
    pub fn roots(&self) -> Result<Vec<Complex64>> {
        if self.is_zero() {
            return Err(SpectrumError::ZeroPolynomial(
                "roots of the zero polynomial",
            ));
        }
        let zeros = self.c.iter().take_while(|&&a| a == 0.0).count();
        let c = &self.c[zeros..];
        let mut out = vec![Complex64::new(0.0, 0.0); zeros];
        let n = c.len() - 1;
        match n {
            0 => {}
            1 => out.push(Complex64::new(-c[0] / c[1], 0.0)),
            2 => {
                let (r1, r2) = quadratic_roots(c[2], c[1], c[0]);
                out.push(r1);
                out.push(r2);
            }
            _ => {
                if let Some(r) = aberth(c) {
                    out.extend(r);
                    return Ok(out);
                }
                let lead = c[n];
                let mut m = vec![0.0; n * n];
                for i in 1..n {
                    m[i * n + (i - 1)] = 1.0;
                }
                for (i, &ci) in c.iter().enumerate().take(n) {
                    m[i * n + (n - 1)] = -ci / lead;
                }
                crate::error::check_finite(
                    "companion matrix (the coefficients span more than a double's range)",
                    &m,
                )?;
                let ev = dense::eigenvalues(&mut m, n)?;
                for mut r in ev {
                    let mut f = horner(c, r).norm();
                    for _ in 0..3 {
                        let (p, dp) = horner_d(c, r);
                        if dp == Complex64::new(0.0, 0.0) {
                            break;
                        }
                        let cand = r - p / dp;
                        let fc = horner(c, cand).norm();
                        if fc.is_finite() && fc < f {
                            r = cand;
                            f = fc;
                        } else {
                            break;
                        }
                    }
                    out.push(r);
                }
            }
        }
        Ok(out)
    }

    /// The `n×n` Hurwitz matrix of `p(s) = a₀sⁿ + a₁sⁿ⁻¹ + … + aₙ` (descending
    /// notation: `a₀` is the leading coefficient): entry `(i, j)` (1-based) is `a_{2j−i}`,
    /// zero outside `0..=n`.
    ///
    /// The zero polynomial and constants give a 0×0 matrix.
    pub fn hurwitz_matrix(&self) -> Mat<f64> {
        let n = self.degree();
        let a = |k: isize| -> f64 {
            if k < 0 || k as usize > n {
                0.0
            } else {
                self.coeff(n - k as usize)
            }
        };
        Mat::from_fn(n, n, |i, j| a(2 * (j as isize + 1) - (i as isize + 1)))
    }

    /// The Hurwitz determinants `Δ₁, …, Δₙ` (leading principal minors of
    /// [`Poly::hurwitz_matrix`]), for any degree.
    ///
    /// # Method
    /// Each `k×k` leading minor is factorised separately by LU with partial pivoting
    /// (`O(n⁴)` in total, negligible for the degrees met in practice, and immune to the
    /// zero pivots that break the one-pass Routh table).
    ///
    /// ## Requirements
    /// None; the zero polynomial and constants give an empty list. Coefficients are used as
    /// stored (no sign normalisation; [`Poly::routh_hurwitz`] normalises).
    ///
    /// ## Reference
    /// F. R. Gantmacher, *The Theory of Matrices*, vol. 2, ch. XV §6.
    pub fn hurwitz_determinants(&self) -> Vec<f64> {
        let h = self.hurwitz_matrix();
        let n = h.nrows();
        (1..=n)
            .map(|k| {
                let mut m: Vec<f64> = (0..k * k).map(|t| h[(t / k, t % k)]).collect();
                dense::det_real(&mut m, k)
            })
            .collect()
    }

    /// Routh–Hurwitz verdict: are all roots in the open left half-plane?
    ///
    /// # Method
    /// The polynomial is first normalised to a positive leading coefficient (negating all
    /// coefficients does not move the roots). Then all roots satisfy `Re λ < 0` iff every
    /// Hurwitz determinant `Δ₁ … Δₙ` is positive. No tolerance is applied: a determinant
    /// that is zero in floating point is not positive.
    ///
    /// ## Requirements
    /// A nonzero polynomial ([`SpectrumError::ZeroPolynomial`] otherwise). A nonzero constant
    /// has no roots and is reported stable.
    ///
    /// ## Reference
    /// A. Hurwitz, *Über die Bedingungen, unter welchen eine Gleichung nur Wurzeln mit
    /// negativen reellen Theilen besitzt*, Math. Ann. 46 (1895) 273–284; F. R. Gantmacher,
    /// *The Theory of Matrices*, vol. 2, ch. XV.
    pub fn routh_hurwitz(&self) -> Result<RouthHurwitz> {
        if self.is_zero() {
            return Err(SpectrumError::ZeroPolynomial(
                "Routh-Hurwitz of the zero polynomial",
            ));
        }
        let p = if self.leading() < 0.0 {
            Poly {
                c: self.c.iter().map(|a| -a).collect(),
            }
        } else {
            self.clone()
        };
        let determinants = p.hurwitz_determinants();
        let stable = determinants.iter().all(|&d| d > 0.0);
        Ok(RouthHurwitz {
            determinants,
            stable,
        })
    }
}

/// Result of [`Poly::routh_hurwitz`].
#[derive(Debug, Clone, PartialEq)]
pub struct RouthHurwitz {
    /// `Δ₁ … Δₙ` of the sign-normalised polynomial (leading coefficient > 0).
    pub determinants: Vec<f64>,
    /// True iff all `Δᵢ > 0`, i.e. all roots in the open left half-plane.
    pub stable: bool,
}

/// Aberth–Ehrlich iteration for ascending `c` with `c[0] ≠ 0`, `c[n] ≠ 0`, `n ≥ 3`.
/// `None` if it does not converge or the roots do not form conjugate pairs.
fn aberth(c: &[f64]) -> Option<Vec<Complex64>> {
    let n = c.len() - 1;
    let r = (c[0].abs() / c[n].abs()).powf(1.0 / n as f64);
    if !(r.is_finite() && r > 0.0) {
        return None;
    }
    let mut z: Vec<Complex64> = (0..n)
        .map(|k| Complex64::from_polar(r, 2.0 * std::f64::consts::PI * k as f64 / n as f64 + 0.4))
        .collect();
    let mut done = vec![false; n];
    let eps = f64::EPSILON;
    for _ in 0..80 {
        let mut all = true;
        for k in 0..n {
            if done[k] {
                continue;
            }
            let (p, dp) = horner_d(c, z[k]);
            let rk = z[k].norm();
            let bound = 4.0 * eps * c.iter().rev().fold(0.0, |acc, &a| acc * rk + a.abs());
            if p.norm() <= bound {
                done[k] = true;
                continue;
            }
            let w = p / dp;
            let mut sum = Complex64::new(0.0, 0.0);
            for (j, &zj) in z.iter().enumerate() {
                if j != k {
                    sum += (z[k] - zj).inv();
                }
            }
            let corr = w / (Complex64::new(1.0, 0.0) - w * sum);
            if !(corr.re.is_finite() && corr.im.is_finite()) {
                return None;
            }
            z[k] -= corr;
            if corr.norm() <= 2.0 * eps * z[k].norm() {
                done[k] = true;
            } else {
                all = false;
            }
        }
        if all {
            // Conjugate symmetry: real roots, and upper-half roots with their mirror images.
            let mut out = Vec::with_capacity(n);
            let mut lower = 0;
            for &w in &z {
                if w.im.abs() <= 1e-8 * (1.0 + w.norm()) {
                    out.push(Complex64::new(w.re, 0.0));
                } else if w.im > 0.0 {
                    out.push(w);
                    out.push(w.conj());
                } else {
                    lower += 1;
                }
            }
            // Pairs are complete iff as many roots sit below the axis as above it.
            return (out.len() == n && lower <= n / 2).then_some(out);
        }
    }
    None
}

pub(crate) fn horner(c: &[f64], z: Complex64) -> Complex64 {
    let mut acc = Complex64::new(0.0, 0.0);
    for &a in c.iter().rev() {
        acc = acc * z + a;
    }
    acc
}

pub(crate) fn horner_d(c: &[f64], z: Complex64) -> (Complex64, Complex64) {
    let mut p = Complex64::new(0.0, 0.0);
    let mut dp = Complex64::new(0.0, 0.0);
    for &a in c.iter().rev() {
        dp = dp * z + p;
        p = p * z + a;
    }
    (p, dp)
}

pub(crate) fn taylor_shift(c: &mut [f64], s: f64) {
    let n = c.len();
    if s == 0.0 {
        return;
    }
    for k in 0..n {
        for j in (k..n - 1).rev() {
            c[j] += s * c[j + 1];
        }
    }
}

/// Roots of `a x² + b x + c` with `a ≠ 0`, without cancellation.
pub(crate) fn quadratic_roots(a: f64, b: f64, c: f64) -> (Complex64, Complex64) {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let q = -0.5 * (b + b.signum_nonzero() * disc.sqrt());
        if q == 0.0 {
            return (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        }
        (Complex64::new(q / a, 0.0), Complex64::new(c / q, 0.0))
    } else {
        let re = -b / (2.0 * a);
        let im = (-disc).sqrt() / (2.0 * a.abs());
        (Complex64::new(re, im), Complex64::new(re, -im))
    }
}

trait SignumNonzero {
    fn signum_nonzero(self) -> f64;
}

impl SignumNonzero for f64 {
    fn signum_nonzero(self) -> f64 {
        if self < 0.0 {
            -1.0
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Aberth path (not the companion fallback) handles typical polynomials: random
    /// coefficients in [−1, 1], degrees 3–8, from a fixed xorshift stream.
    #[test]
    fn aberth_converges_on_typical_polynomials() {
        let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut ok = 0;
        let total = 600;
        for t in 0..total {
            let n = 3 + t % 6;
            let mut c: Vec<f64> = (0..=n).map(|_| rnd()).collect();
            c[n] = if c[n] >= 0.0 { c[n] + 0.2 } else { c[n] - 0.2 };
            c[0] = if c[0] >= 0.0 {
                c[0] + 0.01
            } else {
                c[0] - 0.01
            };
            if let Some(r) = aberth(&c) {
                ok += 1;
                for z in r {
                    let (p, _) = horner_d(&c, z);
                    let scale = c.iter().rev().fold(0.0, |acc, &a| acc * z.norm() + a.abs());
                    assert!(p.norm() <= 1e-9 * scale, "residual {:e}", p.norm() / scale);
                }
            }
        }
        assert!(ok >= total * 95 / 100, "Aberth converged on {ok}/{total}");
    }
}
