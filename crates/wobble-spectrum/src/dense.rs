//! Small dense helpers: real eigenvalues through faer with a reusable workspace, balancing,
//! and complex LU for the small characteristic matrices.

use crate::error::{Result, SpectrumError};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Mat, Par};
use num_complex::Complex64;

/// Reusable storage for repeated real eigenvalue problems of one size.
pub(crate) struct EigenWorkspace {
    n: usize,
    a: Mat<f64>,
    re: Diag<f64>,
    im: Diag<f64>,
    buf: MemBuffer,
}

impl std::fmt::Debug for EigenWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EigenWorkspace")
            .field("n", &self.n)
            .finish()
    }
}

impl EigenWorkspace {
    pub(crate) fn new(n: usize) -> Self {
        let req = evd::evd_scratch::<f64>(
            n,
            ComputeEigenvectors::No,
            ComputeEigenvectors::No,
            Par::Seq,
            Default::default(),
        );
        Self {
            n,
            a: Mat::zeros(n, n),
            re: Diag::zeros(n),
            im: Diag::zeros(n),
            buf: MemBuffer::new(req),
        }
    }

    /// Eigenvalues of the row-major `n×n` matrix `m` (balanced first), appended to `out`.
    pub(crate) fn eigenvalues(&mut self, m: &mut [f64], out: &mut Vec<Complex64>) -> Result<()> {
        let n = self.n;
        debug_assert_eq!(m.len(), n * n);
        if n == 0 {
            return Ok(());
        }
        // an infinite entry made balance() loop forever (found by fuzzing, issue 12)
        crate::error::check_finite("matrix entry of an eigenvalue problem", m)?;
        balance(m, n);
        for i in 0..n {
            for j in 0..n {
                self.a[(i, j)] = m[i * n + j];
            }
        }
        evd::evd_real(
            self.a.as_ref(),
            self.re.as_mut(),
            self.im.as_mut(),
            None,
            None,
            Par::Seq,
            MemStack::new(&mut self.buf),
            Default::default(),
        )
        .map_err(|_| SpectrumError::EigenNoConvergence(n))?;
        let re = self.re.column_vector();
        let im = self.im.column_vector();
        for i in 0..n {
            out.push(Complex64::new(re[i], im[i]));
        }
        Ok(())
    }
}

/// Eigenvalues of a row-major real matrix (one-shot).
pub(crate) fn eigenvalues(m: &mut [f64], n: usize) -> Result<Vec<Complex64>> {
    let mut ws = EigenWorkspace::new(n);
    let mut out = Vec::with_capacity(n);
    ws.eigenvalues(m, &mut out)?;
    Ok(out)
}

/// Parlett–Reinsch diagonal balancing by powers of two (similarity, so eigenvalues are
/// unchanged and exact in floating point).
pub(crate) fn balance(m: &mut [f64], n: usize) {
    const RADIX: f64 = 2.0;
    let mut done = false;
    let mut sweeps = 0;
    while !done && sweeps < 50 {
        done = true;
        sweeps += 1;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += m[j * n + i].abs();
                    r += m[i * n + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                // (an infinite row or column sum would scale for ever)
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut cc = c;
            let g0 = r / RADIX;
            while cc < g0 {
                f *= RADIX;
                cc *= RADIX * RADIX;
            }
            let g1 = r * RADIX;
            while cc > g1 {
                f /= RADIX;
                cc /= RADIX * RADIX;
            }
            if (cc + r) / f < 0.95 * s {
                done = false;
                for j in 0..n {
                    m[i * n + j] /= f;
                }
                for j in 0..n {
                    m[j * n + i] *= f;
                }
            }
        }
    }
}

/// LU factorisation with partial pivoting of a small complex matrix, in place (row-major).
/// Returns the permutation sign and the pivots' product (the determinant).
pub(crate) fn lu_complex(a: &mut [Complex64], piv: &mut [usize], n: usize) -> Complex64 {
    let mut det = Complex64::new(1.0, 0.0);
    for (k, p) in piv.iter_mut().enumerate().take(n) {
        *p = k;
    }
    for k in 0..n {
        let mut best = k;
        let mut bestv = a[k * n + k].norm_sqr();
        for i in (k + 1)..n {
            let v = a[i * n + k].norm_sqr();
            if v > bestv {
                best = i;
                bestv = v;
            }
        }
        if best != k {
            for j in 0..n {
                a.swap(k * n + j, best * n + j);
            }
            piv.swap(k, best);
            det = -det;
        }
        let pivot = a[k * n + k];
        det *= pivot;
        if pivot == Complex64::new(0.0, 0.0) {
            continue;
        }
        let inv = pivot.inv();
        for i in (k + 1)..n {
            let l = a[i * n + k] * inv;
            a[i * n + k] = l;
            if l != Complex64::new(0.0, 0.0) {
                for j in (k + 1)..n {
                    let u = a[k * n + j];
                    a[i * n + j] -= l * u;
                }
            }
        }
    }
    det
}

/// Solves `LU x = P b` for the factorisation of [`lu_complex`]; `b` is overwritten.
pub(crate) fn lu_solve_complex(lu: &[Complex64], piv: &[usize], n: usize, b: &mut [Complex64]) {
    let mut x: Vec<Complex64> = (0..n).map(|i| b[piv[i]]).collect();
    for i in 0..n {
        let mut s = x[i];
        for j in 0..i {
            s -= lu[i * n + j] * x[j];
        }
        x[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for j in (i + 1)..n {
            s -= lu[i * n + j] * x[j];
        }
        x[i] = s / lu[i * n + i];
    }
    b[..n].copy_from_slice(&x);
}

/// Determinant of a small real matrix (row-major), by LU with partial pivoting.
pub(crate) fn det_real(a: &mut [f64], n: usize) -> f64 {
    let mut det = 1.0;
    for k in 0..n {
        let mut best = k;
        for i in (k + 1)..n {
            if a[i * n + k].abs() > a[best * n + k].abs() {
                best = i;
            }
        }
        if best != k {
            for j in 0..n {
                a.swap(k * n + j, best * n + j);
            }
            det = -det;
        }
        let pivot = a[k * n + k];
        det *= pivot;
        if pivot == 0.0 {
            return 0.0;
        }
        for i in (k + 1)..n {
            let l = a[i * n + k] / pivot;
            for j in (k + 1)..n {
                a[i * n + j] -= l * a[k * n + j];
            }
        }
    }
    det
}

/// Solves the real system `a x = b` in place (row-major `a`, destroyed). Returns the
/// smallest pivot magnitude relative to the largest entry (0 means singular).
pub(crate) fn solve_real(a: &mut [f64], n: usize, b: &mut [f64], nrhs: usize) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut minpiv = f64::INFINITY;
    for k in 0..n {
        let mut best = k;
        for i in (k + 1)..n {
            if a[i * n + k].abs() > a[best * n + k].abs() {
                best = i;
            }
        }
        if best != k {
            for j in 0..n {
                a.swap(k * n + j, best * n + j);
            }
            for j in 0..nrhs {
                b.swap(k * nrhs + j, best * nrhs + j);
            }
        }
        let pivot = a[k * n + k];
        minpiv = minpiv.min(pivot.abs());
        if pivot == 0.0 {
            return 0.0;
        }
        for i in (k + 1)..n {
            let l = a[i * n + k] / pivot;
            for j in (k + 1)..n {
                a[i * n + j] -= l * a[k * n + j];
            }
            for j in 0..nrhs {
                b[i * nrhs + j] -= l * b[k * nrhs + j];
            }
        }
    }
    for i in (0..n).rev() {
        for j in 0..nrhs {
            let mut s = b[i * nrhs + j];
            for k in (i + 1)..n {
                s -= a[i * n + k] * b[k * nrhs + j];
            }
            b[i * nrhs + j] = s / a[i * n + i];
        }
    }
    if scale == 0.0 {
        0.0
    } else {
        minpiv / scale
    }
}
