//! Polynomials: evaluation, roots (reconstruction identity) and Routh–Hurwitz.

use num_complex::Complex64;
use proptest::prelude::*;
use wobble_spectrum::{Poly, SpectrumError};

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

#[test]
fn horner_value_and_derivative() {
    // p(x) = 2 − 3x + x³: p(2) = 4, p'(x) = −3 + 3x², p'(2) = 9 (by hand).
    let p = Poly::new([2.0, -3.0, 0.0, 1.0]).unwrap();
    assert_eq!(p.eval(2.0), 4.0);
    let (v, d) = p.eval_with_derivative(c(2.0, 0.0));
    assert_eq!((v, d), (c(4.0, 0.0), c(9.0, 0.0)));
    // At z = i: 2 − 3i − i = 2 − 4i; p'(i) = −3 − 3 = −6.
    let (v, d) = p.eval_with_derivative(c(0.0, 1.0));
    assert!((v - c(2.0, -4.0)).norm() < 1e-15 && (d - c(-6.0, 0.0)).norm() < 1e-15);
    assert_eq!(p.derivative().coeffs(), &[-3.0, 0.0, 3.0]);
}

#[test]
fn taylor_shift_matches_direct_evaluation() {
    let p = Poly::new([1.0, -2.0, 0.5, 3.0, -1.0]).unwrap();
    let s = p.shifted(0.7);
    for x in [-2.0, -0.3, 0.0, 1.1, 2.5] {
        assert!((s.eval(x) - p.eval(x + 0.7)).abs() < 1e-12 * (1.0 + p.eval(x + 0.7).abs()));
    }
}

/// Found by fuzzing (issue 12, `fuzz/corpus/spectrum/regression_companion_overflow`):
/// coefficients spanning more than a double's range (a tiny leading coefficient beside a
/// huge one) overflowed the companion matrix, whose infinite entries made the balancing
/// loop for ever. Now an error naming the companion matrix, at once.
#[test]
fn roots_of_coefficients_beyond_a_doubles_range_are_an_error_not_a_hang() {
    let p = Poly::new([7.3e-304, 1.3e-284, -2.96e262, 1.07e-311, 8.9e-307]).unwrap();
    match p.roots() {
        Err(SpectrumError::NonFinite { what, value }) => {
            assert!(what.contains("companion matrix"), "{what}");
            assert!(value.is_infinite());
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn known_roots() {
    // (x − 1)(x + 2)(x² + 1)(x − 3) expanded by from_roots, then solved again.
    let exact = [
        c(1.0, 0.0),
        c(-2.0, 0.0),
        c(0.0, 1.0),
        c(0.0, -1.0),
        c(3.0, 0.0),
    ];
    let p = Poly::from_roots(2.0, &exact).unwrap();
    assert_eq!(p.degree(), 5);
    let r = p.roots().unwrap();
    assert_eq!(r.len(), 5);
    for z in exact {
        let best = r
            .iter()
            .map(|w| (w - z).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(best < 1e-13, "root {z} missed by {best:e}");
    }
    // Quadratic closed form, no cancellation: x² − 1e8 x + 1 has roots ≈ 1e8 and 1e−8.
    let r = Poly::new([1.0, -1e8, 1.0]).unwrap().roots().unwrap();
    let small = r.iter().map(|z| z.re).fold(f64::INFINITY, f64::min);
    assert!((small - 1e-8).abs() < 1e-22);
    // Exact zero roots are split off.
    let r = Poly::new([0.0, 0.0, 1.0, 1.0]).unwrap().roots().unwrap();
    assert_eq!(r.iter().filter(|z| z.norm() == 0.0).count(), 2);
}

#[test]
fn zero_polynomial_is_an_error() {
    assert!(matches!(
        Poly::zero().roots(),
        Err(SpectrumError::ZeroPolynomial(_))
    ));
    assert!(Poly::new([0.0, 0.0]).unwrap().routh_hurwitz().is_err());
    assert!(matches!(
        Poly::new([1.0, f64::NAN]),
        Err(SpectrumError::NonFinite { .. })
    ));
}

#[test]
fn hurwitz_matrix_layout_and_cubic_criterion() {
    // a0 s³ + a1 s² + a2 s + a3: H = [[a1, a3, 0], [a0, a2, 0], [0, a1, a3]],
    // Δ1 = a1, Δ2 = a1 a2 − a0 a3, Δ3 = a3 Δ2 (Gantmacher, ch. XV).
    let (a0, a1, a2, a3) = (1.0, 2.0, 3.0, 4.0);
    let p = Poly::new([a3, a2, a1, a0]).unwrap();
    let h = p.hurwitz_matrix();
    let expect = [[a1, a3, 0.0], [a0, a2, 0.0], [0.0, a1, a3]];
    for (i, row) in expect.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            assert_eq!(h[(i, j)], v);
        }
    }
    let d = p.hurwitz_determinants();
    assert!((d[0] - 2.0).abs() < 1e-14 && (d[1] - 2.0).abs() < 1e-14 && (d[2] - 8.0).abs() < 1e-13);
    assert!(p.routh_hurwitz().unwrap().stable);
    // a1 a2 < a0 a3 → unstable.
    assert!(
        !Poly::new([7.0, 3.0, 2.0, 1.0])
            .unwrap()
            .routh_hurwitz()
            .unwrap()
            .stable
    );
    // Negative leading coefficient: same roots, same verdict.
    assert!(
        Poly::new([-4.0, -3.0, -2.0, -1.0])
            .unwrap()
            .routh_hurwitz()
            .unwrap()
            .stable
    );
    // A missing coefficient (s³ + s + 1) is never stable.
    assert!(
        !Poly::new([1.0, 1.0, 0.0, 1.0])
            .unwrap()
            .routh_hurwitz()
            .unwrap()
            .stable
    );
}

fn coeffs_strategy() -> impl Strategy<Value = Vec<f64>> {
    (1usize..=8).prop_flat_map(|n| {
        (
            prop::collection::vec(-1.0f64..1.0, n),
            prop_oneof![0.2f64..1.0, -1.0f64..-0.2],
        )
            .prop_map(|(mut v, lead)| {
                v.push(lead);
                v
            })
    })
}

/// Polynomials built from random roots: stable and unstable ones equally likely.
fn rooted_strategy() -> impl Strategy<Value = (f64, Vec<Complex64>)> {
    (
        prop::collection::vec((-3.0f64..3.0, 0.0f64..3.0, any::<bool>()), 1..=5),
        0.2f64..3.0,
    )
        .prop_map(|(spec, lead)| {
            let mut roots = Vec::new();
            for (re, im, pair) in spec {
                if pair {
                    roots.push(Complex64::new(re, im));
                    roots.push(Complex64::new(re, -im));
                } else {
                    roots.push(Complex64::new(re, 0.0));
                }
            }
            (lead, roots)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// Routh–Hurwitz agrees with the sign of the largest real part of the eigenvalue roots,
    /// away from the margin (|max Re| > 1e−3).
    #[test]
    fn hurwitz_agrees_with_roots(c in coeffs_strategy()) {
        let p = Poly::new(c).unwrap();
        let r = p.roots().unwrap();
        let max_re = r.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        prop_assume!(max_re.abs() > 1e-3);
        prop_assert_eq!(p.routh_hurwitz().unwrap().stable, max_re < 0.0);
    }

    /// Same, on polynomials with prescribed roots (half of them stable).
    #[test]
    fn hurwitz_agrees_with_prescribed_roots((lead, roots) in rooted_strategy()) {
        let max_re = roots.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        prop_assume!(max_re.abs() > 1e-2);
        let p = Poly::from_roots(lead, &roots).unwrap();
        prop_assert_eq!(p.routh_hurwitz().unwrap().stable, max_re < 0.0);
    }

    /// Reconstruction identity: lead · Π(x − rᵢ) gives back the coefficients.
    #[test]
    fn roots_reconstruct_polynomial(c in coeffs_strategy()) {
        let p = Poly::new(c).unwrap();
        let r = p.roots().unwrap();
        prop_assert_eq!(r.len(), p.degree());
        let q = Poly::from_roots(p.leading(), &r).unwrap();
        let scale = p.coeffs().iter().fold(0.0f64, |m, a| m.max(a.abs()));
        for k in 0..=p.degree() {
            prop_assert!((p.coeff(k) - q.coeff(k)).abs() <= 1e-9 * scale,
                "coefficient {} differs: {} vs {}", k, p.coeff(k), q.coeff(k));
        }
    }
}
