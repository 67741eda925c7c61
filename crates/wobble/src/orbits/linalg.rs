//! Dense real LU with partial pivoting and real eigenvalues (faer), for the small systems
//! of the orbit solver.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Mat, Par};
use num_complex::Complex64;

/// An LU factorisation `P A = L U` of a row-major square matrix.
pub(crate) struct Lu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    /// Factorise; `None` when a pivot is zero or not finite (singular matrix).
    pub(crate) fn new(mut a: Vec<f64>, n: usize) -> Option<Lu> {
        debug_assert_eq!(a.len(), n * n);
        let mut piv: Vec<usize> = (0..n).collect();
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(scale.is_finite()) || scale == 0.0 {
            return None;
        }
        for k in 0..n {
            let (mut p, mut best) = (k, a[k * n + k].abs());
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    p = i;
                    best = v;
                }
            }
            if !(best > 1e-14 * scale) {
                return None;
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                piv.swap(k, p);
            }
            let d = a[k * n + k];
            for i in k + 1..n {
                let f = a[i * n + k] / d;
                if f != 0.0 {
                    a[i * n + k] = f;
                    let (top, bottom) = a.split_at_mut(i * n);
                    let rk = &top[k * n + k + 1..k * n + n];
                    let ri = &mut bottom[k + 1..n];
                    for (x, y) in ri.iter_mut().zip(rk) {
                        *x -= f * y;
                    }
                } else {
                    a[i * n + k] = 0.0;
                }
            }
        }
        Some(Lu { n, a, piv })
    }

    /// Solve `A x = b` in place.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let mut x: Vec<f64> = self.piv.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let mut s = x[i];
            for j in 0..i {
                s -= self.a[i * n + j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in i + 1..n {
                s -= self.a[i * n + j] * x[j];
            }
            x[i] = s / self.a[i * n + i];
        }
        b.copy_from_slice(&x);
    }
}

/// Solve `A X = B` for a row-major `n×n` A and a row-major `n×k` B by faer's LU with
/// partial pivoting; `None` if the result is not finite (a singular A).
pub(crate) fn solve_many(a: &[f64], n: usize, b: &[f64], k: usize) -> Option<Vec<f64>> {
    use faer::linalg::solvers::Solve;
    let am = Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
    let mut bm = Mat::<f64>::from_fn(n, k, |i, j| b[i * k + j]);
    let lu = am.partial_piv_lu();
    lu.solve_in_place(bm.as_mut());
    let mut out = vec![0.0; n * k];
    for i in 0..n {
        for j in 0..k {
            let v = bm[(i, j)];
            if !v.is_finite() {
                return None;
            }
            out[i * k + j] = v;
        }
    }
    Some(out)
}

/// Eigenvalues of a row-major real `n×n` matrix; `None` if the QR iteration fails.
pub(crate) fn eigenvalues(m: &[f64], n: usize) -> Option<Vec<Complex64>> {
    if n == 0 {
        return Some(Vec::new());
    }
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let req = evd::evd_scratch::<f64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        Par::Seq,
        Default::default(),
    );
    let mut buf = MemBuffer::new(req);
    let a = Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
    let mut re = Diag::<f64>::zeros(n);
    let mut im = Diag::<f64>::zeros(n);
    evd::evd_real(
        a.as_ref(),
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .ok()?;
    let (re, im) = (re.column_vector(), im.column_vector());
    Some((0..n).map(|i| Complex64::new(re[i], im[i])).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_and_eigenvalues_of_a_rotation() {
        let a = vec![2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0];
        let lu = Lu::new(a.clone(), 3).unwrap();
        let mut b = vec![1.0, 2.0, 3.0];
        lu.solve(&mut b);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i * 3 + j] * b[j]).sum();
            assert!((r - [1.0, 2.0, 3.0][i]).abs() < 1e-14);
        }
        let ev = eigenvalues(&[0.0, -1.0, 1.0, 0.0], 2).unwrap();
        assert!(ev
            .iter()
            .all(|z| (z.norm() - 1.0).abs() < 1e-14 && z.re.abs() < 1e-14));
        assert!(Lu::new(vec![1.0, 2.0, 2.0, 4.0], 2).is_none());
    }
}
