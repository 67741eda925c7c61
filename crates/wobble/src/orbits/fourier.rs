//! Trigonometric collocation of T-periodic solutions of φ̈ = G(φ, m, ṁ) (see [`super`]).
//!
//! φ is represented by its values at N (odd) equispaced nodes t_j = jT/N, i.e. by the
//! trigonometric interpolant of degree K = (N − 1)/2. Every operator the equation needs —
//! d²/dt², and the r-th derivative *delayed by τ* (r = 0, 1, 2) — is exact on that
//! interpolant and, on the nodes, a circulant matrix: (Aφ)_i = Σ_j w[(i − j) mod N] φ_j.

use super::field::Field;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Circulant kernels of the operators at period T and the delays τ_P, τ_D (both τ for
/// the thesis's one delay).
#[derive(Debug, Clone)]
pub(crate) struct Kernels {
    /// φ̇ at the nodes.
    pub d1: Vec<f64>,
    /// φ̈ at the nodes.
    pub d2: Vec<f64>,
    /// φ(t − τ_P), φ̇(t − τ_P) at the nodes (the p terms of m and ṁ).
    pub sp: [Vec<f64>; 2],
    /// φ̇(t − τ_D), φ̈(t − τ_D) at the nodes (the d terms of m and ṁ).
    pub sd: [Vec<f64>; 2],
}

/// Kernel of the operator with Fourier multiplier (ikω)^r e^{−ikωδ} on N nodes.
fn kernel(n: usize, period: f64, delay: f64, r: u32) -> Vec<f64> {
    let k_max = (n - 1) / 2;
    let w = 2.0 * PI / period;
    (0..n)
        .map(|l| {
            let mut acc = if r == 0 { 1.0 } else { 0.0 };
            for k in 1..=k_max {
                let kw = k as f64 * w;
                let a = kw * (l as f64 * period / n as f64 - delay);
                // 2 Re((i kω)^r e^{iα})
                acc += 2.0
                    * match r {
                        0 => a.cos(),
                        1 => -kw * a.sin(),
                        _ => -kw * kw * a.cos(),
                    };
            }
            acc / n as f64
        })
        .collect()
}

impl Kernels {
    /// The kernels on `n` nodes at period `period`, lags `tau_p` and `tau_d` (equal: the one
    /// delay, whose φ̇(t − τ) kernel serves both terms).
    pub(crate) fn new(n: usize, period: f64, tau_p: f64, tau_d: f64) -> Self {
        let p1 = kernel(n, period, tau_p, 1);
        let d1 = if tau_d == tau_p {
            p1.clone()
        } else {
            kernel(n, period, tau_d, 1)
        };
        Kernels {
            d1: kernel(n, period, 0.0, 1),
            d2: kernel(n, period, 0.0, 2),
            sp: [kernel(n, period, tau_p, 0), p1],
            sd: [d1, kernel(n, period, tau_d, 2)],
        }
    }

    /// The kernels of the field's lags.
    pub(crate) fn of(f: &Field, n: usize, period: f64) -> Self {
        Kernels::new(n, period, f.tau_p, f.tau_d)
    }
}

/// out = W x for the circulant W with kernel w.
pub(crate) fn apply(w: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let mut s = 0.0;
            for (j, xj) in x.iter().enumerate() {
                s += w[(i + n - j) % n] * xj;
            }
            s
        })
        .collect()
}

/// The delayed arguments m, ṁ at the nodes.
pub(crate) fn lags(f: &Field, k: &Kernels, phi: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let p0 = apply(&k.sp[0], phi);
    let p1 = apply(&k.sp[1], phi);
    let d1 = if f.tau_d == f.tau_p {
        p1.clone()
    } else {
        apply(&k.sd[0], phi)
    };
    let d2 = apply(&k.sd[1], phi);
    let m = p0.iter().zip(&d1).map(|(a, b)| f.p * a + f.d * b).collect();
    let md = p1.iter().zip(&d2).map(|(a, b)| f.p * a + f.d * b).collect();
    (m, md)
}

/// The collocation residual φ̈ − G at the nodes.
pub(crate) fn residual(f: &Field, phi: &[f64], period: f64) -> Vec<f64> {
    let k = Kernels::of(f, phi.len(), period);
    let acc = apply(&k.d2, phi);
    let (m, md) = lags(f, &k, phi);
    (0..phi.len())
        .map(|i| acc[i] - f.eval(phi[i], m[i], md[i]).g)
        .collect()
}

/// ∂(residual)/∂φ, row-major N×N.
pub(crate) fn jacobian_phi(f: &Field, phi: &[f64], period: f64) -> Vec<f64> {
    let n = phi.len();
    let k = Kernels::of(f, n, period);
    let (m, md) = lags(f, &k, phi);
    let mut jac = vec![0.0; n * n];
    for i in 0..n {
        let v = f.eval(phi[i], m[i], md[i]);
        for j in 0..n {
            let l = (i + n - j) % n;
            let lag = v.g_m * (f.p * k.sp[0][l] + f.d * k.sd[0][l])
                + v.g_mdot * (f.p * k.sp[1][l] + f.d * k.sd[1][l]);
            jac[i * n + j] = k.d2[l] - lag;
        }
        jac[i * n + i] -= v.g_phi;
    }
    jac
}

/// Fourier coefficients c_0 … c_K of the interpolant (c_{−k} = conj c_k).
pub(crate) fn coefficients(phi: &[f64]) -> Vec<Complex64> {
    let n = phi.len();
    let k_max = (n - 1) / 2;
    (0..=k_max)
        .map(|k| {
            let mut c = Complex64::new(0.0, 0.0);
            for (j, v) in phi.iter().enumerate() {
                let a = -2.0 * PI * (k * j) as f64 / n as f64;
                c += Complex64::from_polar(*v, a);
            }
            c / n as f64
        })
        .collect()
}

/// The r-th derivative of the interpolant with coefficients `c` and period T at t.
pub(crate) fn eval(c: &[Complex64], period: f64, t: f64, r: u32) -> f64 {
    let w = 2.0 * PI / period;
    let mut acc = if r == 0 { c[0].re } else { 0.0 };
    for (k, ck) in c.iter().enumerate().skip(1) {
        let kw = k as f64 * w;
        let e = Complex64::from_polar(1.0, kw * t);
        let f = match r {
            0 => Complex64::new(1.0, 0.0),
            1 => Complex64::new(0.0, kw),
            2 => Complex64::new(-kw * kw, 0.0),
            _ => Complex64::new(0.0, -kw * kw * kw),
        };
        acc += 2.0 * (f * ck * e).re;
    }
    acc
}

/// Values of the interpolant with coefficients `c` (of an N-node orbit) at `n_new` nodes.
pub(crate) fn resample(c: &[Complex64], period: f64, n_new: usize) -> Vec<f64> {
    let k_keep = ((n_new - 1) / 2).min(c.len() - 1);
    (0..n_new)
        .map(|j| eval(&c[..=k_keep], period, j as f64 * period / n_new as f64, 0))
        .collect()
}
