//! Linear stability: every closed form against an independent computation.

use crate::common;

use common::*;
use num_complex::Complex64;
use rand::Rng;
use wobble::cases;
use wobble::linear::critical::{self, *};
use wobble::linear::jacobian::*;
use wobble::linear::{self, characteristic_polynomial, stability, Verdict};
use wobble::model::{Controlled, TorqueSource};
use wobble::{Groups, ModelKind, Params};
use wobble_spectrum::{count_unstable, Pseudospectral, PseudospectralOptions};

/// The closed-form Jacobians (2.1.41), (2.2.19), (3.3.10), (3.4.5)–(3.4.6) against central
/// differences of the nonlinear right-hand sides (error O(1e-10)).
#[test]
fn closed_form_jacobians_match_numerical_linearisation() {
    let mut r = rng(31);
    for _ in 0..300 {
        let mut p = random_params(&mut r);
        if jacobian_pd(&p).is_none() {
            continue;
        }
        let g = Groups::new(&p);
        if (1.0 + g.d_tilde.unwrap()).abs() < 0.05 {
            p.D = 0.0; // keep away from the singular PD point
        }
        let tol = |m: &Matrix| 1e-7 * (1.0 + m.max_abs());
        let sb = wobble::model::SelfBalancing::new(&p);
        let (a, _, _) = linearise(&sb, &p).unwrap();
        let j = jacobian_self_balancing(&p);
        assert!(a.max_diff(&j) < tol(&j), "(2.1.41): {a:?} vs {j:?}");
        let cs = wobble::model::ConstantSpeed::new(&p);
        let (a, _, _) = linearise(&cs, &p).unwrap();
        let j = jacobian_constant_speed(&p);
        assert!(a.max_diff(&j) < tol(&j), "(2.2.19)");
        let pd = Controlled::new(&p, TorqueSource::Pd).unwrap();
        let (a, _, _) = linearise(&pd, &p).unwrap();
        let j = jacobian_pd(&p).unwrap();
        assert!(a.max_diff(&j) < tol(&j), "(3.3.10): {a:?} vs {j:?}");
        let dpd = Controlled::new(&p, TorqueSource::DelayedPd).unwrap();
        let (a, b, c) = linearise(&dpd, &p).unwrap();
        let l = linearisation_delayed_pd(&p).unwrap();
        assert!(a.max_diff(&l.j) < tol(&l.j), "(3.4.5) J");
        assert!(
            b.max_diff(&l.t0) < tol(&l.t0),
            "(3.4.5) T0: {b:?} vs {:?}",
            l.t0
        );
        assert!(c.max_diff(&l.t1) < tol(&l.t1), "(3.4.6) T1");
    }
}

/// Faddeev–LeVerrier against the 2×2 and 3×3 characteristic polynomials of (2.1.43),
/// (2.2.20).
#[test]
fn characteristic_polynomials_of_the_thesis() {
    let p = cases::get("C.1").unwrap().params;
    let g = Groups::new(&p);
    let k = -g.alpha_g.powi(2) + g.alpha_st.powi(2) + g.alpha_V.powi(2) * g.theta_h;
    let c = characteristic_polynomial(&jacobian_self_balancing(&p));
    let expect = [0.0, k, g.alpha_V * g.theta_a, 1.0]; // (2.1.43)
    for (x, y) in c.iter().zip(expect) {
        assert!((x - y).abs() < 1e-12 * (1.0 + y.abs()));
    }
    let c = characteristic_polynomial(&jacobian_constant_speed(&p));
    let expect = [k, g.alpha_V * g.theta_a, 1.0]; // (2.2.20)
    for (x, y) in c.iter().zip(expect) {
        assert!((x - y).abs() < 1e-12 * (1.0 + y.abs()));
    }
}

/// τ_c = 2/α_g = 0.588715 s for Table 2.1 (3.4.29).
#[test]
fn critical_delay_of_table_2_1() {
    let t = tau_c(&Params::default());
    assert!((t - 0.588715).abs() < 5e-7, "τ_c = {t}");
}

/// The largest s̃_t,c of (3.4.31) over |a| ≤ l is 142.125 N m, at a = l (Fig. 3.9).
#[test]
fn largest_spring_stiffness_for_r_min() {
    let mut p = Params::default();
    let mut best: f64 = 0.0;
    for i in 0..=1000 {
        p.a = -p.l + 2.0 * p.l * i as f64 / 1000.0;
        best = best.max(s_t_tilde_c(&p));
    }
    assert!((best - 142.125).abs() < 5e-3, "max s̃_t,c = {best}");
    p.a = p.l;
    assert!((s_t_tilde_c(&p) - best).abs() < 1e-12);
    // r_min > 1 ⇔ s_t > s̃_t,c (3.4.30)–(3.4.31)
    let mut r = rng(32);
    for _ in 0..500 {
        let q = random_params(&mut r);
        if q.a == 0.0 {
            continue;
        }
        let rm = r_min(&q).unwrap();
        assert_eq!(rm > 1.0, q.s_t > s_t_tilde_c(&q), "r_min = {rm}");
    }
}

/// r_min (3.4.30) and V* (3.4.32, corrected) by minimising r over the speed numerically.
#[test]
fn r_min_and_v_star_minimise_r() {
    let p0 = cases::get("table-3.2").unwrap().params;
    let mut best = (f64::INFINITY, 0.0);
    for i in 1..20000 {
        let v = i as f64 * 1e-3;
        let p = Params { V: v, ..p0 };
        let r = Groups::new(&p).r.unwrap();
        if r < best.0 {
            best = (r, v);
        }
    }
    assert!((best.0 - r_min(&p0).unwrap()).abs() < 1e-6, "{best:?}");
    assert!(
        (best.1 - v_star(&p0)).abs() < 2e-3,
        "V* = {} vs argmin {}",
        v_star(&p0),
        best.1
    );
}

/// V_c (2.1.47b) makes (2.1.46b) vanish; s_t,c(V) (2.1.47a) likewise.
#[test]
fn critical_speed_and_stiffness_make_the_criterion_vanish() {
    let mut r = rng(33);
    for _ in 0..500 {
        let p = random_params(&mut r);
        let crit =
            |s_t: f64, v: f64| s_t - p.m * p.g * p.h + p.m * v * v * p.h / p.l * p.tan_kappa();
        assert!(crit(s_t_c(&p), p.V).abs() < 1e-9 * p.m * p.g * p.h);
        match v_c(&p) {
            Ok(vc) => assert!(crit(p.s_t, vc).abs() < 1e-9 * p.m * p.g * p.h),
            Err(why) => {
                assert!(p.s_t >= p.m * p.g * p.h);
                assert!(why.0.contains("s_t"));
            }
        }
    }
}

/// P_c of (3.3.14) = P_SN: there D(0) = 0 (3.4.10) and p̃ = 1 (3.4.11).
#[test]
fn saddle_node_gain() {
    let mut r = rng(34);
    for _ in 0..500 {
        let mut p = random_params(&mut r);
        p.P = P_c(&p).unwrap();
        let g = Groups::new(&p);
        assert!((g.p_tilde.unwrap() - 1.0).abs() < 1e-12);
        let (_, _, k, gg) = linear::delayed_coefficients(&p).unwrap();
        assert!((k - gg).abs() < 1e-12 * gg, "D(0) = k − α_g²");
        assert!((p_sn(&p).unwrap() * p.s_t - p.P).abs() < 1e-9 * p.P.abs());
    }
    let p = Params {
        s_t: 0.0,
        ..Params::default()
    };
    assert!(P_c(&p).is_err());
}

/// A point of the Hopf curve (3.4.24), converted back to P and D, puts a root of the
/// characteristic function (3.4.8) exactly at iω, ω = α_g ω̃.
#[test]
fn hopf_curve_puts_a_root_on_the_imaginary_axis() {
    let mut r = rng(35);
    let mut n = 0;
    while n < 500 {
        let mut p = random_params(&mut r);
        p.tau = r.gen_range(0.01..1.0);
        let g = Groups::new(&p);
        let Some(rr) = g.r else { continue };
        let w = r.gen_range(0.05..8.0);
        let (pt, dt) = hopf_curve(rr, g.tau_tilde, w);
        let s = g.stiffness();
        p.P = pt * g.alpha_g.powi(2) / s * p.s_t;
        p.D = dt / (g.alpha_V * g.theta_a) * p.s_t;
        let d = linear::delayed_quasi_polynomial(&p).unwrap();
        let lam = Complex64::new(0.0, w * g.alpha_g);
        let res = d.eval(lam).norm() / d.scale(lam);
        assert!(res < 1e-11, "|D(iω)|/scale = {res:e}");
        n += 1;
    }
}

/// (3.4.25): the Hopf curve starts on the saddle-node line p̃ = 1 at d̃ = (rτ̃ − 1)/r².
#[test]
fn hopf_curve_start() {
    for (rr, tt) in [(0.5, 0.3), (2.0, 1.0), (12.7, 0.9988), (1.0, 1.9)] {
        let (p0, d0) = hopf_start(rr, tt);
        let (p1, d1) = hopf_curve(rr, tt, 1e-5);
        assert!((p0 - p1).abs() < 1e-8 && (d0 - d1).abs() < 1e-8, "r = {rr}");
    }
}

/// ω̃±² (3.4.19) against the dimensional crossing frequencies, and Table 3.1's counts.
#[test]
fn crossing_frequencies_and_table_3_1() {
    let mut r = rng(36);
    let mut seen = [0usize; 6];
    for _ in 0..20000 {
        let pt: f64 = r.gen_range(-3.0..3.0);
        let dt: f64 = r.gen_range(-2.0..2.0);
        let rr: f64 = r.gen_range(0.1..5.0);
        let o = omega_squared(pt, dt, rr);
        // the sign rows of Table 3.1
        let row = match (o.o2 > 0.0, o.o0 > 0.0, o.o1 > 0.0) {
            (true, true, true) => 0,
            (true, true, false) => 1,
            (true, false, _) => 2,
            (false, true, _) => 3,
            (false, false, true) => 4,
            (false, false, false) => 5,
        };
        seen[row] += 1;
        let expected: &[usize] = match row {
            0 | 5 => &[0],
            1 => panic!("row 2 of Table 3.1 is impossible (3.4.20)–(3.4.22): {pt} {dt} {rr}"),
            2 | 3 => &[1],
            _ => &[0, 1, 2],
        };
        assert!(expected.contains(&o.positive.len()), "row {row}: {o:?}");
        // each root solves (3.4.16)
        for &u in &o.positive {
            let lhs = (pt - dt * u).powi(2) + (rr * dt + pt / rr).powi(2) * u;
            assert!((lhs - (u + 1.0).powi(2)).abs() < 1e-9 * (u + 1.0).powi(2));
        }
    }
    assert!(seen[2] > 0 && seen[3] > 0 && seen[4] > 0);
}

/// The delay of each crossing from `delay_crossings` puts a root at iω.
#[test]
fn delay_crossings_are_roots() {
    let mut r = rng(37);
    let mut n = 0;
    for _ in 0..3000 {
        let mut p = random_params(&mut r);
        let Ok(cr) = delay_crossings(&p) else {
            continue;
        };
        for c in cr {
            p.tau = c.tau;
            let d = linear::delayed_quasi_polynomial(&p).unwrap();
            let lam = Complex64::new(0.0, c.omega);
            assert!(d.eval(lam).norm() / d.scale(lam) < 1e-10);
            n += 1;
        }
    }
    assert!(n > 100);
}

/// Whether a grid search over p̃ ∈ (1, 7), d̃ ∈ (−1, 1) finds a point with no unstable
/// root, by the argument-principle count (independent of (3.4.28)).
fn stable_point_exists(rr: f64, tt: f64) -> bool {
    for i in 0..120 {
        for j in 0..120 {
            let pt = 1.0 + 6.0 * (i as f64 / 120.0).powi(2) + 1e-4;
            let dt = -0.999 + 1.998 * j as f64 / 120.0;
            // (3.4.8) in dimensionless time λ/α_g: (1 + d̃e^{−λτ̃})λ² + (r d̃ + p̃/r)e^{−λτ̃}λ
            // + p̃ e^{−λτ̃} − 1
            let d =
                wobble_spectrum::QuasiPolynomial::second_order(dt, rr * dt + pt / rr, pt, 1.0, tt)
                    .unwrap();
            if count_unstable(&d).unwrap().unstable() == Some(0) {
                return true;
            }
        }
    }
    false
}

/// (3.4.28) against root counting for r ≥ 1 (the realistic range: r ≥ r_min > 1 when
/// s_t > s̃_t,c): at r = 1 a stable (p̃, d̃) exists for τ̃ = 1.9 but not for τ̃ = 2.1
/// (τ̃_c = 2, (3.4.29)), and elsewhere the grid search agrees with the sign of the margin.
#[test]
fn existence_condition_against_root_counting() {
    for (rr, tt) in [
        (1.0, 1.9),
        (1.0, 2.1),
        (3.0, 0.8),
        (3.0, 1.4),
        (1.2, 1.85),
        (1.2, 2.05),
        (2.0, 1.0),
        (2.0, 1.9),
    ] {
        let margin = existence_margin(rr, tt);
        let found = stable_point_exists(rr, tt);
        assert_eq!(found, margin > 0.0, "r = {rr}, τ̃ = {tt}: margin {margin}");
    }
    assert!(tau_tilde_max(1.0).unwrap() == 2.0);
    assert!(tau_tilde_max(0.5).is_err());
}

/// A finding beyond the thesis: for r < 1, (3.4.28) is not necessary. At r = 0.8,
/// τ̃ = 0.5 the margin is −0.125, yet root counting (and the pseudospectral roots) find
/// stable gains near p̃ = 1, d̃ ≈ −0.8; the upper bound τ̃ < 1/r + √(2 − 1/r²) still holds.
#[test]
fn existence_condition_is_not_necessary_below_r_1() {
    assert!(existence_margin(0.8, 0.5) < 0.0);
    assert!(stable_point_exists(0.8, 0.5));
    assert!(
        !stable_point_exists(0.8, 1.95),
        "above the upper bound 1.911"
    );
}

/// Negative r (the left half of Fig. 3.8): stable domains exist only for r < −1 and
/// τ̃ < 1/r + √(2 − 1/r²); root counting agrees.
#[test]
fn existence_for_negative_r() {
    assert!(tau_tilde_max(-0.8).is_err());
    let t = tau_tilde_max(-2.0).unwrap();
    assert!((t - (-0.5 + 1.75f64.sqrt())).abs() < 1e-15);
    assert!(stable_point_exists(-2.0, t - 0.05));
    assert!(!stable_point_exists(-2.0, t + 0.05));
    assert!(!stable_point_exists(-0.8, 0.2));
}

/// The verdict of every thesis case. The totally self-balancing board's "stable" case
/// is marginally stable: its zero root (the cyclic speed ρ̃, §2.1.5) never leaves.
///
/// Two disagree with the thesis's captions, and the thesis's own criteria side with us:
/// - D.1 (P = 200, D = 50, s_t = 50, a = −0.3, V = 0.5): the expressions (3.3.13a–c) have
///   signs (−, +, −), not all equal, so the thesis's own criterion says unstable; the
///   Jacobian (3.3.10) has det < 0 — a saddle.
/// - E.2 (P = 46): P_SN of (3.4.11) is 45.61 N m, so P = 46 lies 0.9 % on the stable side
///   of the saddle-node line; the real root is −0.052 1/s, a creep that looks static.
#[test]
fn verdicts_of_the_thesis_cases() {
    use Verdict::*;
    let expected = [
        ("A.1", MarginallyStable),
        ("A.2", DynamicallyUnstable),
        ("A.3", StaticallyUnstable),
        ("C.1", AsymptoticallyStable),
        ("C.2", DynamicallyUnstable),
        ("C.3", StaticallyUnstable),
        ("D.1", StaticallyUnstable), // thesis: stable; see below
        ("D.2", AsymptoticallyStable),
        ("D.3", AsymptoticallyStable),
        ("D.4", StaticallyUnstable),
        ("D.5", StaticallyUnstable),
        ("E.1", AsymptoticallyStable),
        ("E.2", AsymptoticallyStable), // thesis: statically unstable; see below
        ("E.3", StaticallyUnstable),
        ("E.4", DynamicallyUnstable),
    ];
    for (name, v) in expected {
        let c = cases::get(name).unwrap();
        let s = stability(c.model, &c.params).unwrap();
        assert_eq!(s.verdict, v, "{name}: roots {:?}", s.rightmost_roots);
    }
    // D.1 by the thesis's own sign rule (3.3.13)
    let p = cases::get("D.1").unwrap().params;
    let tk = p.tan_kappa();
    let e_a = p.a * p.P * p.m * p.h * p.V * tk + p.D * (p.m * p.h * p.V * p.V * tk + p.l * p.s_t);
    let e_b = p.a * p.D * p.V * tk + p.h * p.l * p.s_t;
    let e_c = p.l * p.s_t * (p.P - p.m * p.g * p.h) + p.h * p.m * p.P * p.V * p.V * tk;
    assert!(e_a < 0.0 && e_b > 0.0 && e_c < 0.0, "({e_a}, {e_b}, {e_c})");
    // E.2 against the saddle-node gain
    let p = cases::get("E.2").unwrap().params;
    let psn = P_c(&p).unwrap();
    assert!((psn - 45.61).abs() < 0.01 && p.P > psn, "P_SN = {psn}");
    let s = stability(ModelKind::DelayedPd, &p).unwrap();
    assert!((s.rightmost_roots[0].re + 0.0519).abs() < 1e-3 && s.rightmost_roots[0].im == 0.0);
}

/// The delayed skater at τ = 0 is the PD skater: the same roots.
#[test]
fn delayed_at_zero_delay_equals_pd() {
    let mut r = rng(38);
    let mut n = 0;
    while n < 200 {
        let mut p = random_params(&mut r);
        p.tau = 0.0;
        let g = Groups::new(&p);
        if g.d_tilde.unwrap().abs() > 0.9 {
            continue;
        }
        let a = stability(ModelKind::Pd, &p).unwrap();
        let b = stability(ModelKind::DelayedPd, &p).unwrap();
        assert_eq!(a.verdict, b.verdict);
        for z in &a.rightmost_roots {
            assert!(
                b.rightmost_roots
                    .iter()
                    .any(|w| (w - z).norm() < 1e-8 * (1.0 + z.norm())),
                "{z} missing from {:?}",
                b.rightmost_roots
            );
        }
        n += 1;
    }
}

/// The rightmost root of case E.1 converges as the collocation grows.
#[test]
fn rightmost_root_converges_with_the_discretisation() {
    let p = cases::get("E.1").unwrap().params;
    let d = linear::delayed_quasi_polynomial(&p).unwrap();
    let mut last = None;
    for n in [8, 12, 16, 24, 32] {
        let mut ps = Pseudospectral::new(PseudospectralOptions::default().nodes(n)).unwrap();
        let s = ps.spectrum_quasi(&d).unwrap();
        let raw = s.eigenvalues[0];
        let refined = s.rightmost().unwrap().value;
        last = Some(refined);
        // the raw eigenvalue approaches the refined root
        if n >= 16 {
            assert!(
                (raw - refined).norm() < 1e-6 * refined.norm(),
                "N = {n}: {raw} vs {refined}"
            );
        }
    }
    let s = stability(ModelKind::DelayedPd, &p).unwrap();
    assert!((s.rightmost_roots[0] - last.unwrap()).norm() < 1e-10 * (1.0 + last.unwrap().norm()));
}

/// The independent root count agrees with the spectrum at random delayed parameter points.
#[test]
fn root_count_agrees_with_spectrum() {
    let mut r = rng(39);
    let mut n = 0;
    while n < 400 {
        let mut p = random_params(&mut r);
        p.tau = r.gen_range(0.01..1.0);
        let g = Groups::new(&p);
        if g.d_tilde.unwrap().abs() > 0.95 {
            continue;
        }
        // the report at the point (its count), without the delay margins it does not test
        let s = linear::local_stability(ModelKind::DelayedPd, &p).unwrap();
        let Some(count) = s.unstable_root_count else {
            continue;
        };
        if count > 8 {
            continue; // beyond what a fixed collocation resolves; the count itself is fine
        }
        let d = linear::delayed_quasi_polynomial(&p).unwrap();
        let mut ps = Pseudospectral::new(PseudospectralOptions::default().nodes(48)).unwrap();
        let spec = ps.spectrum_quasi(&d).unwrap();
        let right = spec.roots.iter().filter(|z| z.value.re > 1e-9).count();
        assert_eq!(
            count,
            right,
            "count {count} vs spectrum {:?}",
            &spec.roots[..spec.roots.len().min(6)]
        );
        n += 1;
    }
}

/// Absent values carry a reason.
#[test]
fn absent_values_are_explained() {
    let p = Params {
        s_t: 700.0,
        ..Params::default()
    }; // > m g h = 625 N m
    let e = critical::v_c(&p).unwrap_err();
    assert!(e.0.contains("every speed"), "{e}");
    let p = Params {
        a: 0.0,
        ..Params::default()
    };
    assert!(r_min(&p).is_err());
    let p = Params {
        tau: 0.0,
        P: 20.0,
        ..Params::default()
    }; // P < P_c: unstable PD
    assert!(linear::delay_margin(&p)
        .unwrap_err()
        .0
        .contains("without delay"));
}

/// Next to the saddle-node line the certified rightmost-root search can fail to certify;
/// the verdict must still come (from the count and the pseudospectral roots). The point is
/// one the sweep engine met (table-3.2 parameters, V = 2 m/s).
#[test]
fn stability_near_the_saddle_node_line() {
    let mut p = cases::get("table-3.2").unwrap().params;
    p.V = 2.0;
    p.P = 45.762634264378114;
    p.D = 13.465442006272559;
    let s = stability(ModelKind::DelayedPd, &p).unwrap();
    assert_eq!(s.unstable_root_count, Some(0));
    assert_eq!(s.verdict, Verdict::AsymptoticallyStable);
    let z = s.rightmost_roots[0];
    let d = linear::delayed_quasi_polynomial(&p).unwrap();
    assert!(z.re < 0.0 && d.eval(z).norm() / d.scale(z) < 1e-10, "{z}");
}

/// Issue 12: at the ends of the valid range (each parameter at 1e9 or 1e-12, and a = 0,
/// V = 0, D = 0, where d̃ = 0) no result is NaN or ±∞: a critical value that cannot be
/// computed is absent with the reason, distances are finite, roots finite, and the
/// neutral chain without an asymptote (d̃ = 0) says why.
#[test]
fn no_result_is_nan_or_infinite_at_the_ends_of_the_valid_range() {
    let mut sets: Vec<(&str, f64)> = Vec::new();
    for key in ["h", "m", "g", "l", "s_t", "V", "P", "D", "tau"] {
        sets.push((key, 1e9));
        sets.push((key, 1e-12));
    }
    sets.extend([
        ("a", 0.0),
        ("V", 0.0),
        ("D", 0.0),
        ("kappa_deg", 1e-12),
        ("s_t", 0.0),
    ]);
    for (key, v) in sets {
        let mut p = Params::default();
        p.set(key, v).unwrap();
        if key == "l" && v < 0.05 {
            p.a = 0.0; // |a| ≤ l
        }
        p.validate().unwrap();
        for model in [
            ModelKind::DelayedPd,
            ModelKind::Pd,
            ModelKind::ConstantSpeed,
        ] {
            let Ok(s) = linear::stability(model, &p) else {
                continue; // a typed error (e.g. s_t = 0 for a controlled model) is fine
            };
            for c in &s.critical {
                if let Ok(x) = c.value {
                    assert!(x.is_finite(), "{key} = {v}, {model}: {} = {x}", c.key);
                }
                if let Some((_, d)) = c.distance {
                    assert!(d.is_finite(), "{key} = {v}: distance of {}", c.key);
                }
            }
            assert!(s
                .rightmost_roots
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite()));
            // the delay margins along τ_P and τ_D: finite and positive, or absent
            for m in &s.delay_margins {
                if let Ok(x) = m.margin {
                    assert!(
                        x.is_finite() && x > 0.0,
                        "{key} = {v}: {} margin {x}",
                        m.delay
                    );
                }
            }
            if let Some(ch) = &s.chain {
                assert!(
                    ch.asymptote.is_finite() || linear::chain_asymptote_absent(ch, p.tau).is_some(),
                    "{key} = {v}"
                );
            }
        }
    }
}

/// `local_stability` is `stability` without the delay margins: at one point of every model
/// variant the margins' search serves (the delayed skater with one delay, separate delays,
/// damped trucks) and those it does not (a gamma kernel, the models without delay), every
/// other field is equal bit for bit, and `stability` adds the two margins exactly where
/// it always did (both reflex delays of a fixed-delay skater). The expected values are
/// `stability`'s own: the two functions must not drift apart.
#[test]
fn local_stability_is_the_report_without_its_delay_margins() {
    let e1 = cases::get("E.1").unwrap().params;
    let mut two = e1;
    two.set("tau_P", 0.2).unwrap();
    let mut damped = e1;
    damped.c_t = 2.0;
    let mut gamma = e1;
    gamma.apply_override("kernel=gamma").unwrap();
    gamma.set("kernel_order", 3.0).unwrap();
    let points = [
        (ModelKind::DelayedPd, e1, 2),
        (ModelKind::DelayedPd, two, 2),
        (ModelKind::DelayedPd, damped, 2),
        (ModelKind::DelayedPd, gamma, 0),
        (ModelKind::Pd, e1, 0),
        (
            ModelKind::ConstantSpeed,
            cases::get("A.1").unwrap().params,
            0,
        ),
    ];
    for (model, p, margins) in points {
        let full = stability(model, &p).unwrap();
        let local = linear::local_stability(model, &p).unwrap();
        assert!(local.delay_margins.is_empty(), "{model}");
        assert_eq!(full.delay_margins.len(), margins, "{model}");
        let mut stripped = full.clone();
        stripped.delay_margins.clear();
        assert_eq!(stripped, local, "{model} at {p:?}");
    }
}
