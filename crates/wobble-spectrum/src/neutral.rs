//! Linear neutral delay equations `x′(t) = A x(t) + B x(t−τ) + C x′(t−τ)`.

use crate::chain::NeutralChain;
use crate::dense;
use crate::error::{check_delay, check_finite, Result, SpectrumError};
use faer::Mat;
use num_complex::Complex64;

/// `x′(t) = A x(t) + B x(t−τ) + C x′(t−τ)` with real `n×n` matrices and one delay `τ ≥ 0`.
#[derive(Debug, Clone)]
pub struct NeutralDde {
    n: usize,
    tau: f64,
    // Row-major copies.
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
}

fn row_major(what: &'static str, m: &Mat<f64>, n: usize) -> Result<Vec<f64>> {
    if m.nrows() != n || m.ncols() != n {
        return Err(SpectrumError::Shape {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            n,
        });
    }
    let v: Vec<f64> = (0..n * n).map(|t| m[(t / n, t % n)]).collect();
    check_finite(what, &v)?;
    Ok(v)
}

impl NeutralDde {
    /// Builds the equation.
    ///
    /// ## Requirements
    /// `A`, `B`, `C` square of one size `n ≥ 1`, finite; `τ` finite and ≥ 0.
    pub fn new(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, tau: f64) -> Result<Self> {
        check_delay(tau)?;
        let n = a.nrows();
        if n == 0 {
            return Err(SpectrumError::Shape {
                what: "A",
                rows: 0,
                cols: a.ncols(),
                n: 1,
            });
        }
        Ok(Self {
            n,
            tau,
            a: row_major("A", &a, n)?,
            b: row_major("B", &b, n)?,
            c: row_major("C", &c, n)?,
        })
    }

    /// Dimension `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Delay `τ`.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// The neutral chain of `det(I − C e^{−λτ})`: asymptote `ln ρ(C)/τ` and the
    /// stability flag `ρ(C) < 1` of the difference operator.
    pub fn chain(&self) -> NeutralChain {
        NeutralChain::matrix(&self.c, self.n, self.tau)
    }

    /// `A` (row-major).
    pub(crate) fn a(&self) -> &[f64] {
        &self.a
    }
    /// `B` (row-major).
    pub(crate) fn b(&self) -> &[f64] {
        &self.b
    }
    /// `C` (row-major).
    pub(crate) fn c(&self) -> &[f64] {
        &self.c
    }

    /// The characteristic matrix `Δ(λ) = λ(I − C e^{−λτ}) − A − B e^{−λτ}`.
    pub fn characteristic_matrix(&self, lambda: Complex64) -> Mat<Complex64> {
        let d = self.delta(lambda);
        let n = self.n;
        Mat::from_fn(n, n, |i, j| d[i * n + j])
    }

    fn delta(&self, lambda: Complex64) -> Vec<Complex64> {
        let n = self.n;
        let e = (-lambda * self.tau).exp();
        (0..n * n)
            .map(|t| {
                let id = if t / n == t % n { 1.0 } else { 0.0 };
                lambda * (id - self.c[t] * e) - self.a[t] - self.b[t] * e
            })
            .collect()
    }

    fn delta_prime(&self, lambda: Complex64) -> Vec<Complex64> {
        let n = self.n;
        let e = (-lambda * self.tau).exp();
        (0..n * n)
            .map(|t| {
                let id = if t / n == t % n { 1.0 } else { 0.0 };
                id - self.c[t] * e + (lambda * self.c[t] + self.b[t]) * (self.tau * e)
            })
            .collect()
    }

    /// The characteristic function `det Δ(λ)`.
    ///
    /// # Method
    /// Complex LU with partial pivoting of `Δ(λ)`; the determinant is the signed product of
    /// the pivots.
    ///
    /// ## Requirements
    /// None (any complex `λ`; `e^{−λτ}` may overflow for `Re λ ≪ −700/τ`).
    ///
    /// ## Reference
    /// J. K. Hale, S. M. Verduyn Lunel, *Introduction to Functional Differential
    /// Equations*, Springer 1993, §1.7 and §9.1 (characteristic equation of neutral systems).
    pub fn characteristic_function(&self, lambda: Complex64) -> Complex64 {
        let mut d = self.delta(lambda);
        let mut piv = vec![0; self.n];
        dense::lu_complex(&mut d, &mut piv, self.n)
    }

    /// `det Δ(λ)` and the Newton correction `det Δ / (det Δ)′`.
    ///
    /// # Method
    /// Jacobi's formula `(det Δ)′ = det Δ · tr(Δ⁻¹ Δ′)` with the analytic
    /// `Δ′(λ) = I − C e^{−λτ} + τ e^{−λτ}(λ C + B)`; `Δ⁻¹Δ′` from the LU factors, so the
    /// correction `1/tr(Δ⁻¹Δ′)` never forms the (possibly under/overflowing) determinant
    /// ratio.
    ///
    /// ## Requirements
    /// The correction is `None` where `Δ` is exactly singular (λ is a root) or the trace
    /// vanishes (a critical point of `det Δ`).
    ///
    /// ## Reference
    /// J. R. Magnus, H. Neudecker, *Matrix Differential Calculus*, Wiley 1999, ch. 8
    /// (Jacobi's formula).
    pub fn newton_step(&self, lambda: Complex64) -> (Complex64, Option<Complex64>) {
        let n = self.n;
        let mut lu = self.delta(lambda);
        let mut piv = vec![0; n];
        let det = dense::lu_complex(&mut lu, &mut piv, n);
        if (0..n).any(|k| lu[k * n + k] == Complex64::new(0.0, 0.0)) {
            return (det, None);
        }
        let dp = self.delta_prime(lambda);
        let mut tr = Complex64::new(0.0, 0.0);
        let mut col = vec![Complex64::new(0.0, 0.0); n];
        for j in 0..n {
            for i in 0..n {
                col[i] = dp[i * n + j];
            }
            dense::lu_solve_complex(&lu, &piv, n, &mut col);
            tr += col[j];
        }
        if tr == Complex64::new(0.0, 0.0) {
            return (det, None);
        }
        (det, Some(tr.inv()))
    }

    /// A scale for `det Δ(λ)`: the product over rows of the row sums of
    /// `|λ| (|I| + |C| e^{−τ Re λ}) + |A| + |B| e^{−τ Re λ}` (Hadamard-type bound).
    pub fn scale(&self, lambda: Complex64) -> f64 {
        let n = self.n;
        let r = lambda.norm();
        let e = (-lambda.re * self.tau).exp();
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let t = i * n + j;
                        let id = if i == j { 1.0 } else { 0.0 };
                        r * (id + self.c[t].abs() * e) + self.a[t].abs() + self.b[t].abs() * e
                    })
                    .sum::<f64>()
            })
            .product::<f64>()
            .max(f64::MIN_POSITIVE)
    }

    /// The `τ = 0` limit `(I − C)⁻¹ (A + B)` (row-major), if `I − C` is invertible.
    pub(crate) fn instantaneous_matrix(&self) -> Result<Vec<f64>> {
        let n = self.n;
        let mut m: Vec<f64> = (0..n * n)
            .map(|t| if t / n == t % n { 1.0 } else { 0.0 } - self.c[t])
            .collect();
        let mut rhs: Vec<f64> = (0..n * n).map(|t| self.a[t] + self.b[t]).collect();
        let piv = dense::solve_real(&mut m, n, &mut rhs, n);
        if piv <= 1e-14 {
            return Err(SpectrumError::SingularDifferenceMatrix { pivot: piv });
        }
        Ok(rhs)
    }
}
