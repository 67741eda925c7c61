//! Equilibria of the constant-speed (2.2.9) and self-balancing (2.1.38) models: location,
//! robustness near tangencies (2.2.29)–(2.2.30), Jacobians and types.
//!
//! Expected numbers come from independent code paths: the models' right-hand sides
//! (`ConstantSpeed::sigma_dot`, `SelfBalancing::rhs`) differentiated numerically, brute-force
//! sign scans, and the tangency formula (2.2.30) of the thesis.

use crate::common;

use common::{random_params, rng};
use rand::Rng;
use wobble::model::{ConstantSpeed, EquationsOfMotion, SelfBalancing};
use wobble::nonlinear::*;
use wobble::{Groups, Params, SpringLaw};

/// Table 2.1 board with θ_h = 4 exactly (l = h tan κ / 4) at the energy ratios (ζ_g, ζ_V).
fn params_zeta(zeta_g: f64, zeta_v: f64, a: f64) -> Params {
    let mut p = Params::default();
    p.l = p.h * p.tan_kappa() / 4.0;
    p.s_t = p.m * p.g * p.h / zeta_g;
    p.V = (zeta_v * p.s_t / p.m).sqrt();
    p.a = a;
    p
}

/// Roots of σ̇(φ, 0) by a brute-force sign scan of the model's own right-hand side.
fn brute_force_roots(p: &Params, n: usize) -> Vec<f64> {
    let m = ConstantSpeed::new(p);
    let h = std::f64::consts::FRAC_PI_2 / n as f64;
    let mut out = Vec::new();
    let mut prev = m.sigma_dot(h * 0.5, 0.0);
    for i in 1..n {
        let x = h * (i as f64 + 0.5);
        let v = m.sigma_dot(x, 0.0);
        if prev * v < 0.0 {
            out.push(x - 0.5 * h);
        }
        prev = v;
    }
    out
}

#[test]
fn default_case_equilibria_are_zeros_of_the_model() {
    // Table 2.1 + Table 3.2 defaults (V = 2 m/s, s_t = 100 N m, a = 0.05 m)
    let p = Params::default();
    let eqs = constant_speed_equilibria(&p).unwrap();
    assert_eq!(eqs.len(), 3, "{eqs:?}");
    let m = ConstantSpeed::new(&p);
    for e in &eqs {
        assert!(m.sigma_dot(e.phi, 0.0).abs() < 1e-12, "σ̇(φ*) at {}", e.phi);
    }
    assert_eq!(eqs[1].phi, 0.0);
    assert_eq!(eqs[1].kind, EquilibriumType::StableFocus); // a V > 0, (2.2.21)
    assert_eq!(eqs[0].kind, EquilibriumType::Saddle);
    assert!((eqs[0].phi + eqs[2].phi).abs() < 1e-15, "odd symmetry");
    // value of the outer equilibria, from this implementation (σ̇ = 0 checked above)
    assert!((eqs[2].phi - 0.372172).abs() < 1e-6, "{}", eqs[2].phi);
    // JSON shape for the CLI: {phi, type, eigenvalues}
    let j = serde_json::to_value(&eqs[1]).unwrap();
    assert_eq!(j["type"], "stable-focus");
    assert_eq!(j["eigenvalues"].as_array().unwrap().len(), 2);
}

#[test]
fn no_root_missed_against_brute_force_on_random_parameters() {
    let mut r = rng(61);
    let mut compared = 0;
    for _ in 0..400 {
        let mut p = random_params(&mut r);
        if r.gen_bool(0.3) {
            p.V = 0.0;
        }
        let eqs = constant_speed_equilibria(&p).unwrap();
        let model = ConstantSpeed::new(&p);
        let scale = Balance::from_params(&p).unwrap().scale();
        for e in &eqs {
            assert!(e.phi.abs() <= std::f64::consts::FRAC_PI_2);
            assert!(
                model.sigma_dot(e.phi, 0.0).abs() < 1e-12 * scale,
                "not a root: {e:?}"
            );
            assert!(e
                .eigenvalues
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite()));
        }
        let pos: Vec<f64> = eqs.iter().filter(|e| e.phi > 0.0).map(|e| e.phi).collect();
        // every sign change of a 20 001-point scan is one of ours (within a cell)
        let bf = brute_force_roots(&p, 20_001);
        for x in &bf {
            let h = std::f64::consts::FRAC_PI_2 / 20_001.0;
            assert!(
                pos.iter().any(|y| (y - x).abs() <= 1.01 * h),
                "missed root near {x}: ours {pos:?}, params {p:?}"
            );
        }
        // and ours are all there too, unless a pair is closer than the scan resolves
        if pos.windows(2).all(|w| w[1] - w[0] > 1e-3) && pos.iter().all(|&x| x > 1e-3 && x < 1.57) {
            assert_eq!(pos.len(), bf.len(), "ours {pos:?} bf {bf:?}");
            compared += 1;
        }
    }
    assert!(compared > 300, "{compared}");
}

#[test]
fn tangency_is_resolved_from_both_sides() {
    // On the tangency curve (2.2.30) at φ_t two roots merge; beyond it (ζ_g larger at the same
    // ζ_V) there are 5 equilibria (domain V), before it 1 (domain I), Table 2.2.
    for phi_t in [0.3, 0.6, 0.9] {
        let (zg, zv) = tangency_point_thesis(phi_t).unwrap();
        for delta in [1e-4, 1e-7, 1e-10, 1e-12] {
            let plus = zeta_structure(zg + delta, zv, 4.0, SpringLaw::Sinh).unwrap();
            let minus = zeta_structure(zg - delta, zv, 4.0, SpringLaw::Sinh).unwrap();
            assert_eq!(plus.equilibria, 5, "φ_t {phi_t} δ {delta}");
            assert_eq!(minus.equilibria, 1, "φ_t {phi_t} δ {delta}");
            // the merging pair brackets φ_t, separated by ~√δ
            let p = params_zeta(zg + delta, zv, 0.0);
            let eqs = constant_speed_equilibria(&p).unwrap();
            let near: Vec<_> = eqs
                .iter()
                .filter(|e| (e.phi - phi_t).abs() < 0.05)
                .collect();
            assert_eq!(near.len(), 2, "φ_t {phi_t} δ {delta}: {eqs:?}");
            assert!(near[0].phi < phi_t + 1e-6 && near[1].phi > phi_t - 1e-6);
            // one centre and one saddle (a = 0, Fig 2.8)
            let kinds: Vec<_> = near.iter().map(|e| e.kind).collect();
            assert!(
                kinds.contains(&EquilibriumType::Saddle)
                    && kinds.contains(&EquilibriumType::Centre),
                "{kinds:?}"
            );
        }
    }
}

#[test]
fn exact_tangency_is_one_degenerate_double_root() {
    let phi_t = 0.6;
    let (zg, zv) = tangency_point(phi_t, 4.0, SpringLaw::Sinh).unwrap();
    let s = zeta_structure(zg, zv, 4.0, SpringLaw::Sinh).unwrap();
    // either resolved as a double root (3 equilibria) or as a pair ~1e-8 apart (5)
    assert!(s.equilibria == 3 || s.equilibria == 5, "{s:?}");
    let bal = Balance::from_zeta(zg, zv, 4.0, SpringLaw::Sinh).unwrap();
    let v = bal.eval(phi_t);
    assert!(v.f.abs() < 1e-14 && v.df.abs() < 1e-13, "{v:?}");
}

#[test]
fn small_roots_near_a_subcritical_pitchfork() {
    // Just on the stable side of (2.2.28), ζ_g = 1 + 4ζ_V − ε, with ζ_V = 0.03 > 1/54 the
    // pitchfork is subcritical: two small roots φ ≈ √(−c₀/c₁), c₀ = ζ_g − 1 − 4ζ_V,
    // c₁ = −1/3 + 18ζ_V (Taylor coefficients of G = F/sin φ, derived in balance.rs).
    let zv = 0.03;
    for eps in [1e-4, 1e-8, 1e-12] {
        let zg = 1.0 + 4.0 * zv - eps;
        let s = zeta_structure(zg, zv, 4.0, SpringLaw::Sinh).unwrap();
        assert_eq!(s.equilibria, 5, "ε {eps}: {s:?}");
        let p = params_zeta(zg, zv, 0.0);
        let eqs = constant_speed_equilibria(&p).unwrap();
        let c1 = -1.0 / 3.0 + 18.0 * zv;
        let expected = (eps / c1).sqrt();
        let small = eqs.iter().find(|e| e.phi > 0.0).unwrap();
        assert!(
            (small.phi - expected).abs() < 0.05 * expected + 1e-7,
            "ε {eps}: {} vs {expected}",
            small.phi
        );
        assert_eq!(small.kind, EquilibriumType::Saddle);
    }
}

/// Jacobian of (σ̇, φ̇) by central differences of the model's right-hand side.
fn numerical_jacobian(p: &Params, phi: f64) -> [[f64; 2]; 2] {
    let m = ConstantSpeed::new(p);
    let h = 1e-6;
    let f = |s: f64, x: f64| {
        let mut dx = [0.0; 5];
        m.rhs(0.0, &[s, x, 0.0, 0.0, 0.0], None, &mut dx).unwrap();
        [dx[0], dx[1]]
    };
    let (a, b) = (f(h, phi), f(-h, phi));
    let (c, d) = (f(0.0, phi + h), f(0.0, phi - h));
    [
        [(a[0] - b[0]) / (2.0 * h), (c[0] - d[0]) / (2.0 * h)],
        [(a[1] - b[1]) / (2.0 * h), (c[1] - d[1]) / (2.0 * h)],
    ]
}

#[test]
fn jacobian_and_eigenvalues_match_the_model() {
    let mut r = rng(62);
    for _ in 0..200 {
        let p = random_params(&mut r);
        for e in constant_speed_equilibria(&p).unwrap() {
            if e.kind == EquilibriumType::Degenerate {
                continue;
            }
            let jn = numerical_jacobian(&p, e.phi);
            for i in 0..2 {
                for k in 0..2 {
                    let s = 1.0 + jn[i][k].abs();
                    assert!(
                        (e.jacobian[i][k] - jn[i][k]).abs() < 1e-6 * s,
                        "{e:?} {jn:?}"
                    );
                }
            }
            // each eigenvalue solves det(λI − J) = 0
            let j = e.jacobian;
            for l in &e.eigenvalues {
                let res = l * l - l * (j[0][0] + j[1][1]) + (j[0][0] * j[1][1] - j[0][1] * j[1][0]);
                assert!(res.norm() < 1e-9 * (1.0 + l.norm_sqr()), "{res} {e:?}");
            }
        }
    }
}

#[test]
fn types_follow_the_sign_of_a() {
    // Appendix B: centres become stable foci for a > 0 and unstable foci for a < 0; the
    // saddles stay saddles. Domain V point of Table 2.2 (ζ_g = 0.5, ζ_V = 0.5).
    for (a, centre) in [
        (0.0, EquilibriumType::Centre),
        (0.05, EquilibriumType::StableFocus),
        (-0.05, EquilibriumType::UnstableFocus),
    ] {
        let p = params_zeta(0.5, 0.5, a);
        let eqs = constant_speed_equilibria(&p).unwrap();
        let kinds: Vec<_> = eqs.iter().map(|e| e.kind).collect();
        assert_eq!(
            kinds,
            vec![
                centre,
                EquilibriumType::Saddle,
                centre,
                EquilibriumType::Saddle,
                centre
            ],
            "a = {a}: {eqs:?}"
        );
        if a == 0.0 {
            for e in eqs.iter().filter(|e| e.kind == EquilibriumType::Centre) {
                assert_eq!(e.stability, Stability::Lyapunov);
                assert!(e.eigenvalues.iter().all(|z| z.re == 0.0));
            }
        }
    }
}

/// Jacobian of (ρ̃̇, σ̇, φ̇) of (2.1.38a–c) by central differences of `SelfBalancing::rhs`.
fn numerical_jacobian3(p: &Params, rho: f64, phi: f64) -> [[f64; 3]; 3] {
    let m = SelfBalancing::new(p);
    let h = 1e-6;
    let f = |x: [f64; 3]| {
        let mut dx = [0.0; 6];
        m.rhs(0.0, &[x[0], x[1], x[2], 0.0, 0.0, 0.0], None, &mut dx)
            .unwrap();
        [dx[0], dx[1], dx[2]]
    };
    let x0 = [rho, 0.0, phi];
    let mut j = [[0.0; 3]; 3];
    for k in 0..3 {
        let (mut a, mut b) = (x0, x0);
        a[k] += h;
        b[k] -= h;
        let (fa, fb) = (f(a), f(b));
        for i in 0..3 {
            j[i][k] = (fa[i] - fb[i]) / (2.0 * h);
        }
    }
    j
}

#[test]
fn self_balancing_equilibria_and_their_zero_eigenvalue() {
    let mut r = rng(63);
    for _ in 0..200 {
        let p = random_params(&mut r);
        let sb = self_balancing_equilibria(&p).unwrap();
        let cs = constant_speed_equilibria(&p).unwrap();
        // same tilts (2.1.51) = (2.2.23), §2.3
        assert_eq!(sb.len(), cs.len());
        let m = SelfBalancing::new(&p);
        for (e, c) in sb.iter().zip(&cs) {
            assert_eq!(e.phi, c.phi);
            if e.kind == EquilibriumType::Singular || e.kind == EquilibriumType::Degenerate {
                continue;
            }
            // the model's own right-hand side vanishes there
            let mut dx = [0.0; 6];
            m.rhs(
                0.0,
                &[e.rho_tilde, 0.0, e.phi, 0.0, 0.0, 0.0],
                None,
                &mut dx,
            )
            .unwrap();
            let scale = Balance::from_params(&p).unwrap().scale();
            assert!(dx[0].abs() + dx[1].abs() < 1e-11 * scale, "{dx:?}");
            let jn = numerical_jacobian3(&p, e.rho_tilde, e.phi);
            for i in 0..3 {
                for k in 0..3 {
                    let s = 1.0 + jn[i][k].abs();
                    assert!(
                        (e.jacobian[i][k] - jn[i][k]).abs() < 1e-5 * s,
                        "{i}{k}: {e:?} {jn:?}"
                    );
                }
            }
            assert_eq!(e.eigenvalues[0].norm(), 0.0);
            assert_ne!(e.stability, Stability::Asymptotic);
            // J · neutral_direction = 0
            for i in 0..3 {
                let v: f64 = (0..3)
                    .map(|k| e.jacobian[i][k] * e.neutral_direction[k])
                    .sum();
                assert!(
                    v.abs() < 1e-9 * (1.0 + e.jacobian[i].iter().map(|x| x.abs()).sum::<f64>())
                );
            }
        }
        // at φ = 0 the transverse pair solves (2.1.43)/λ: λ² + α_V θ_a λ + (−α_g² + α_st² + α_V² θ_h)
        let g = Groups::new(&p);
        let o = sb.iter().find(|e| e.phi == 0.0).unwrap();
        if o.kind != EquilibriumType::Degenerate {
            let c1 = g.alpha_V * g.theta_a;
            let c0 = -g.alpha_g.powi(2) + g.alpha_st.powi(2) + g.alpha_V.powi(2) * g.theta_h;
            for l in &o.eigenvalues[1..] {
                let res = l * l + l * c1 + c0;
                assert!(res.norm() < 1e-9 * (1.0 + c0.abs()), "{res}");
            }
        }
    }
}

#[test]
fn invalid_parameters_are_typed_errors() {
    let p = Params {
        h: -1.0,
        ..Params::default()
    };
    let e = constant_speed_equilibria(&p).unwrap_err();
    assert!(matches!(e, NonlinearError::Param(_)));
    assert!(e.to_string().contains("h = -1"), "{e}");
    let p = Params {
        V: f64::NAN,
        ..Params::default()
    };
    assert!(self_balancing_equilibria(&p).is_err());
    let e = Balance::from_zeta(-1.0, 0.1, 4.0, SpringLaw::Sinh).unwrap_err();
    assert!(e.to_string().contains("zeta_g = -1"), "{e}");
    assert!(Balance::from_zeta(1.0, 0.1, f64::INFINITY, SpringLaw::Sinh).is_err());
}
