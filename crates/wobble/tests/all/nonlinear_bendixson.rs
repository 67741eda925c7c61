//! The Bendixson function (2.2.33) and the phase-portrait data (Figs 2.6, 2.8, B.1, B.2).

use crate::common;

use common::{random_params, rng};
use rand::Rng;
use wobble::energy::conserved_c2;
use wobble::nonlinear::*;
use wobble::{Params, SpringLaw};

#[test]
fn bendixson_matches_the_numerical_divergence_of_the_model() {
    let mut r = rng(65);
    for _ in 0..500 {
        let p = random_params(&mut r);
        let phi = r.gen_range(-1.6..1.6);
        let sigma = r.gen_range(-5.0..5.0);
        let b = bendixson(&p, phi, sigma).unwrap();
        let bn = bendixson_numerical(&p, phi, sigma, 1e-2).unwrap();
        // σ̇ is affine in σ, so the central difference is exact up to rounding
        assert!((b - bn).abs() < 1e-8 * (1.0 + b.abs()), "{b} vs {bn}");
    }
}

#[test]
fn bendixson_does_not_change_sign() {
    // ERRATA (2.2.33): B = −α_V θ_a cos²φ ≤ 0 for a V > 0 (the text says "positive or zero"),
    // ≥ 0 for a V < 0, ≡ 0 for a V = 0; zero only on φ = ±π/2.
    for (a, v, sign) in [
        (0.05, 2.0, -1.0),
        (-0.05, 2.0, 1.0),
        (0.05, -2.0, 1.0),
        (0.0, 2.0, 0.0),
    ] {
        let p = Params {
            a,
            V: v,
            ..Params::default()
        };
        for i in 0..=400 {
            let phi = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 400.0;
            for j in 0..=20 {
                let sigma = -10.0 + j as f64;
                let b = bendixson(&p, phi, sigma).unwrap();
                if sign == 0.0 {
                    assert_eq!(b, 0.0);
                } else {
                    assert!(b * sign >= 0.0, "a {a}, V {v}, φ {phi}: {b}");
                    if phi.abs() < 1.5 {
                        assert!(b * sign > 0.0);
                    }
                }
            }
        }
    }
}

#[test]
fn saddle_eigenvectors_and_separatrix_seeds() {
    // Domain V point (ζ_g, ζ_V) = (0.5, 0.5), θ_h = 4, a = 0: two saddles (Fig 2.8)
    let mut p = Params {
        a: 0.0,
        ..Params::default()
    };
    p.l = p.h * p.tan_kappa() / 4.0;
    p.s_t = p.m * p.g * p.h / 0.5;
    p.V = (0.5 * p.s_t / p.m).sqrt();
    let eqs = constant_speed_equilibria(&p).unwrap();
    let seeds = separatrix_seeds(&eqs, 1e-4).unwrap();
    assert_eq!(seeds.len(), 8); // 2 saddles × 2 eigenvectors × 2 signs
    for e in eqs.iter().filter(|e| e.kind == EquilibriumType::Saddle) {
        for (l, v) in e.real_eigenvectors() {
            // J v = λ v
            for i in 0..2 {
                let jv = e.jacobian[i][0] * v[0] + e.jacobian[i][1] * v[1];
                assert!((jv - l * v[i]).abs() < 1e-12 * (1.0 + l.abs()));
            }
        }
        // on a = 0 the separatrices lie on the level c₂(saddle)
        let c_s = conserved_c2(&p, 0.0, e.phi);
        for s in seeds.iter().filter(|s| s.saddle_phi == e.phi) {
            let c = conserved_c2(&p, s.start[0], s.start[1]);
            assert!((c - c_s).abs() < 1e-6 * c_s.abs(), "{c} {c_s}");
        }
    }
    let grid = c2_grid(&p, (-1.5, 1.5), (-3.0, 3.0), 61, 41).unwrap();
    assert_eq!(grid.values.len(), 61 * 41);
    assert_eq!(grid.saddle_levels.len(), 2);
    assert!(grid.values.iter().all(|v| v.is_finite()));
    assert!(c2_grid(&p, (1.0, -1.0), (-3.0, 3.0), 61, 41).is_err());
    assert!(separatrix_seeds(&eqs, 0.0).is_err());
}

#[test]
fn graphical_solution_of_fig_2_6() {
    // f = sinh and g of (2.2.26) cross exactly at the equilibria
    let gs = graphical_solution(0.5, 0.5, 4.0, SpringLaw::Sinh, 801).unwrap();
    assert_eq!(gs.crossings.len(), 5);
    for &x in &gs.crossings {
        let g = 0.5 * x.sin() + 2.0 * 0.5 * ((2.0 * x).sin() - (4.0 * x).sin());
        assert!((g - x.sinh()).abs() < 1e-14);
    }
    for ((p, f), g) in gs.phi.iter().zip(&gs.f).zip(&gs.g) {
        assert_eq!(*f, p.sinh());
        let expect = 0.5 * p.sin() + (2.0 * p).sin() - (4.0 * p).sin();
        assert!((g - expect).abs() < 1e-14);
    }
    assert!(graphical_solution(0.5, 0.5, 4.0, SpringLaw::Sinh, 1).is_err());
}

#[test]
fn bad_input() {
    let p = Params::default();
    assert!(matches!(
        bendixson(&p, f64::NAN, 0.0),
        Err(NonlinearError::NotFinite { .. })
    ));
    assert!(bendixson_numerical(&p, 0.0, 0.0, -1.0).is_err());
    let bad = Params {
        l: 0.0,
        ..Params::default()
    };
    assert!(matches!(
        bendixson(&bad, 0.0, 0.0),
        Err(NonlinearError::Param(_))
    ));
}
