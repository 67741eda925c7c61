//! Shared reference problems with independently known answers.
#![allow(dead_code)]

use num_complex::Complex64;
use wobble_spectrum::QuasiPolynomial;

/// Lambert W, branch `k`, by Halley iteration from the asymptotic start
/// `w ≈ L1 − ln L1`, `L1 = ln z + 2πik` (Corless et al., Adv. Comput. Math. 5 (1996) 329).
pub fn lambert_w(k: i64, z: Complex64) -> Complex64 {
    let l1 = z.ln() + Complex64::new(0.0, 2.0 * std::f64::consts::PI * k as f64);
    let mut w = if k == 0 {
        if z.norm() < 0.3 {
            // Near the origin the principal branch is w ≈ z − z² + 1.5 z³ (series).
            z - z * z + 1.5 * z * z * z
        } else {
            // For the real z < −1/e used here W0 lies in the upper half strip 0 < Im w < π.
            Complex64::new(0.0, 1.0)
        }
    } else {
        l1 - l1.ln()
    };
    for _ in 0..100 {
        let ew = w.exp();
        let f = w * ew - z;
        let wp1 = w + 1.0;
        let dw = f / (ew * wp1 - (w + 2.0) * f / (2.0 * wp1));
        w -= dw;
        if dw.norm() <= 1e-16 * (1.0 + w.norm()) {
            break;
        }
    }
    w
}

/// The thesis's realistic operating point (Chapter 3.4, Table 3.2 values) in the form
/// `D(λ) = (1 + c e^{−λτ}) λ² + b e^{−λτ} λ + k e^{−λτ} − g`, eq. (3.4.8).
pub fn thesis_point() -> (f64, f64, f64, f64, f64) {
    let ag2 = 9.81 / 0.85;
    let ast2 = 100.0 / (75.0 * 0.85 * 0.85);
    let tan63 = 63f64.to_radians().tan();
    let th_h = (0.85 / 0.3937) * tan63;
    let th_a = (0.05 / 0.3937) * tan63;
    let av = 2.0 / 0.85;
    let p = 50.0 / 100.0;
    let d = 20.0 / 100.0;
    let tau = 0.294;
    let c = av * th_a * d;
    let b = (ast2 + av * av * th_h) * d + av * th_a * p;
    let k = (ast2 + av * av * th_h) * p;
    (c, b, k, ag2, tau)
}

pub fn thesis_qp() -> QuasiPolynomial {
    let (c, b, k, g, tau) = thesis_point();
    QuasiPolynomial::second_order(c, b, k, g, tau).unwrap()
}
