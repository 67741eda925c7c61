//! Floquet multipliers of a periodic orbit of the delayed skater (one delay τ, or separate
//! delays τ_P, τ_D): piecewise-polynomial
//! collocation of the variational (linearised) neutral equation over one period, which
//! gives a matrix approximation of the monodromy operator (Engelborghs, Luzyanina, in 't
//! Hout & Roose 2000, as in DDE-BIFTOOL's `psol` stability).
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use super::field::Field;
use super::fourier;
use super::linalg::{eigenvalues, solve_many};
use num_complex::Complex64;

/// Gauss–Legendre nodes of degree m on (0, 1).
pub(crate) fn gauss_nodes(m: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(m);
    for i in 1..=m {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (m as f64 + 0.5)).cos();
        for _ in 0..100 {
            // P_m(x) and P_m'(x) by the three-term recurrence
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=m {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let (pm, pm1) = if m == 1 { (x, 1.0) } else { (p1, p0) };
            let dp = m as f64 * (x * pm - pm1) / (x * x - 1.0);
            let dx = pm / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push(0.5 * (1.0 - x));
    }
    out.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    out
}

/// Lagrange basis on the equispaced points k/m (k = 0..m) at ξ: values and d/dξ.
pub(crate) fn lagrange(m: usize, xi: f64) -> (Vec<f64>, Vec<f64>) {
    let nodes: Vec<f64> = (0..=m).map(|k| k as f64 / m as f64).collect();
    let mut val = vec![0.0; m + 1];
    let mut der = vec![0.0; m + 1];
    for k in 0..=m {
        let mut den = 1.0;
        for l in 0..=m {
            if l != k {
                den *= nodes[k] - nodes[l];
            }
        }
        let mut prod = 1.0;
        for l in 0..=m {
            if l != k {
                prod *= xi - nodes[l];
            }
        }
        val[k] = prod / den;
        let mut d = 0.0;
        for q in 0..=m {
            if q == k {
                continue;
            }
            let mut pr = 1.0;
            for l in 0..=m {
                if l != k && l != q {
                    pr *= xi - nodes[l];
                }
            }
            d += pr;
        }
        der[k] = d / den;
    }
    (val, der)
}

/// What the monodromy discretisation gives.
#[derive(Debug, Clone)]
pub(crate) struct RawFloquet {
    pub multipliers: Vec<Complex64>,
    /// max over the orbit of |∂σ̇/∂σ̇(t − τ)|, the neutral coefficient along the orbit.
    pub neutral_max: f64,
}

/// Why the multipliers could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum FloquetFailure {
    DelayNotShorter,
    Singular,
    Eigen,
}

/// Build and solve the collocation monodromy matrix of the orbit with Fourier
/// coefficients `c` and period T on L intervals of degree m.
pub(crate) fn monodromy(
    f: &Field,
    c: &[Complex64],
    period: f64,
    intervals: usize,
    degree: usize,
) -> Result<RawFloquet, FloquetFailure> {
    let (tau_p, tau_d) = (f.tau_p, f.tau_d);
    if !(tau_p.max(tau_d) < period) {
        return Err(FloquetFailure::DelayNotShorter);
    }
    let (l_int, m) = (intervals, degree);
    let np = l_int * m + 1;
    let n = 2 * np;
    let h = period / l_int as f64;
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n * n];
    // continuity with the previous period: y(0) = y_old(T)
    for comp in 0..2 {
        a[comp * n + comp] = 1.0;
        b[comp * n + 2 * (np - 1) + comp] = -1.0;
    }
    let nodes = gauss_nodes(m);
    let basis: Vec<(Vec<f64>, Vec<f64>)> = nodes.iter().map(|&x| lagrange(m, x)).collect();
    let mut neutral_max: f64 = 0.0;
    for i in 0..l_int {
        for (j, &cj) in nodes.iter().enumerate() {
            let t = (i as f64 + cj) * h;
            let phi = fourier::eval(c, period, t, 0);
            let row_s = 2 + 2 * (i * m + j);
            let row_p = row_s + 1;
            let (lv, ld) = &basis[j];
            // the delayed terms: in this period or, before t = 0, in the previous one.
            // Each is (lag s, the coefficients of δφ, δσ and δσ̇ at s): with one delay τ
            // δm = p δφ + d δσ, δṁ = p δσ + d δσ̇ at t − τ; with separate delays the p
            // terms are at t − τ_P and the d terms at t − τ_D.
            // (at most two: a fixed array, no allocation per collocation point)
            let mut lagged: [Option<(f64, f64, f64, f64)>; 2] = [None; 2];
            let v = if tau_p == tau_d {
                let s = t - tau_p;
                let (x0, x1, x2) = (
                    fourier::eval(c, period, s, 0),
                    fourier::eval(c, period, s, 1),
                    fourier::eval(c, period, s, 2),
                );
                let v = f.eval(phi, f.p * x0 + f.d * x1, f.p * x1 + f.d * x2);
                lagged[0] = Some((s, v.g_m * f.p, v.g_m * f.d + v.g_mdot * f.p, v.g_mdot * f.d));
                v
            } else {
                let (sp, sd) = (t - tau_p, t - tau_d);
                let (p0, p1) = (
                    fourier::eval(c, period, sp, 0),
                    fourier::eval(c, period, sp, 1),
                );
                let (d1, d2) = (
                    fourier::eval(c, period, sd, 1),
                    fourier::eval(c, period, sd, 2),
                );
                let v = f.eval(phi, f.p * p0 + f.d * d1, f.p * p1 + f.d * d2);
                lagged[0] = Some((sp, v.g_m * f.p, v.g_mdot * f.p, 0.0));
                lagged[1] = Some((sd, 0.0, v.g_m * f.d, v.g_mdot * f.d));
                v
            };
            neutral_max = neutral_max.max((v.g_mdot * f.d).abs());
            for k in 0..=m {
                let q = i * m + k;
                a[row_s * n + 2 * q] += ld[k] / h;
                a[row_s * n + 2 * q + 1] -= v.g_phi * lv[k];
                a[row_p * n + 2 * q + 1] += ld[k] / h;
                a[row_p * n + 2 * q] -= lv[k];
            }
            for (s, a_phi, a_sig, a_sdot) in lagged.into_iter().flatten() {
                let (target, sl) = if s >= 0.0 {
                    (&mut a, s)
                } else {
                    (&mut b, s + period)
                };
                let i2 = ((sl / h).floor() as usize).min(l_int - 1);
                let xi = sl / h - i2 as f64;
                let (lv2, ld2) = lagrange(m, xi);
                for k in 0..=m {
                    let q = i2 * m + k;
                    target[row_s * n + 2 * q + 1] -= a_phi * lv2[k];
                    target[row_s * n + 2 * q] -= a_sig * lv2[k] + a_sdot * ld2[k] / h;
                }
            }
        }
    }
    // only the columns of B that are not zero carry the monodromy's nonzero spectrum
    let cols: Vec<usize> = (0..n)
        .filter(|&j| (0..n).any(|i| b[i * n + j] != 0.0))
        .collect();
    let nj = cols.len();
    let mut rhs = vec![0.0; n * nj];
    for i in 0..n {
        for (jj, &j) in cols.iter().enumerate() {
            rhs[i * nj + jj] = -b[i * n + j];
        }
    }
    let x = solve_many(&a, n, &rhs, nj).ok_or(FloquetFailure::Singular)?;
    let mut mjj = vec![0.0; nj * nj];
    for (ii, &i) in cols.iter().enumerate() {
        mjj[ii * nj..(ii + 1) * nj].copy_from_slice(&x[i * nj..(i + 1) * nj]);
    }
    let mut mu = eigenvalues(&mjj, nj).ok_or(FloquetFailure::Eigen)?;
    mu.sort_by(|x, y| {
        y.norm()
            .partial_cmp(&x.norm())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(RawFloquet {
        multipliers: mu,
        neutral_max,
    })
}
