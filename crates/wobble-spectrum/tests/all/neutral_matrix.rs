//! The matrix path (det Δ, Jacobi-formula Newton) against the scalar path, and its
//! convergence in N on random neutral systems.

use faer::Mat;
use proptest::prelude::*;
use wobble_spectrum::{NeutralDde, Pseudospectral, PseudospectralOptions, QuasiPolynomial};

fn ps(nodes: usize) -> Pseudospectral {
    Pseudospectral::new(PseudospectralOptions::default().nodes(nodes)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// det Δ of the companion system equals D/p_n, so both routes give the same roots.
    #[test]
    fn companion_system_matches_quasi_polynomial(
        c in -0.7f64..0.7, b in -2.0f64..10.0, k in -2.0f64..20.0, g in 0.0f64..10.0,
        tau in 0.05f64..1.0,
    ) {
        let d = QuasiPolynomial::second_order(c, b, k, g, tau).unwrap();
        let dde = d.to_neutral_dde().unwrap();
        for l in [wobble_spectrum::Complex64::new(0.3, 1.7), wobble_spectrum::Complex64::new(-1.0, -0.4)] {
            prop_assert!((dde.characteristic_function(l) - d.eval(l)).norm() <= 1e-12 * d.scale(l));
        }
        let a = ps(24).spectrum(&dde).unwrap();
        let q = ps(24).spectrum_quasi(&d).unwrap();
        let (ra, rq) = (a.rightmost().unwrap().value, q.rightmost().unwrap().value);
        prop_assert!((ra - rq).norm() <= 1e-9 * (1.0 + rq.norm()), "{} vs {}", ra, rq);
    }

    /// Random 3×3 neutral systems with ρ(C) < 1: every refined root has a relative residual
    /// ≤ 1e−12, and N = 32 finds the rightmost root of N = 16 and nothing right of it is
    /// missed by N = 32 (its rightmost is at least as far right).
    #[test]
    fn random_neutral_systems_converge(
        a in prop::collection::vec(-1.5f64..1.5, 9),
        b in prop::collection::vec(-1.0f64..1.0, 9),
        c in prop::collection::vec(-0.25f64..0.25, 9),
        tau in 0.1f64..1.5,
    ) {
        let m = |v: &Vec<f64>| Mat::from_fn(3, 3, |i, j| v[3 * i + j]);
        let dde = NeutralDde::new(m(&a), m(&b), m(&c), tau).unwrap();
        let s16 = ps(16).spectrum(&dde).unwrap();
        let s32 = ps(32).spectrum(&dde).unwrap();
        prop_assert!(s32.chain.difference_operator_stable);
        for r in s16.roots.iter().chain(&s32.roots) {
            let res = dde.characteristic_function(r.value).norm() / dde.scale(r.value);
            prop_assert!(res <= 1e-12, "residual {:e}", res);
        }
        // N = 32 resolves every root N = 16 does, and more: it finds N = 16's rightmost
        // root too, and its own rightmost is not to the left of it. (Equality of the two
        // rightmost roots is not a property: with a neutral chain near the top, N = 32 may
        // resolve a high-frequency chain root slightly to the right that N = 16 cannot —
        // the regression seed: −0.96822 + 30.6i at N = 16, −0.96722 + 105.5i at N = 32.)
        let (r16, r32) = (s16.rightmost().unwrap().value, s32.rightmost().unwrap().value);
        let tol = 1e-8 * (1.0 + r16.norm());
        prop_assert!(
            s32.roots.iter().any(|r| (r.value - r16).norm() <= tol),
            "N = 16's rightmost {} is not among N = 32's roots", r16
        );
        prop_assert!(r32.re >= r16.re - tol, "{} vs {}", r16, r32);
    }
}
