//! Design with separate reflex delays (issue 27): the delay margin along the ray
//! τ_P/τ_D fixed ([`ray_margin`]) against the one-delay closed form at τ_P = τ_D and against
//! the two-delay root count (argument principle) on either side of it and before it; the
//! design's best gains and stable area against the one-delay design at τ_P = τ_D and
//! against a brute-force lattice count of the stable area; the chart's refusal.
#![allow(non_snake_case)]

use wobble::design::{design_at, ChartOptions};
use wobble::linear::delay_margin;
use wobble::linear::two_delays::{ray_margin, two_delay_quasi_polynomial};
use wobble::sweep::SweepAxis;
use wobble::{cases, Groups, Params};

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

/// `p` with the gains (P, D) and the delays (τ_P, τ_D) set explicitly, τ left at 0.2 s so
/// that even τ_P = τ_D takes the two-delay path.
fn two(p: &Params, P: f64, D: f64, tp: f64, td: f64) -> Params {
    let mut q = *p;
    q.P = P;
    q.D = D;
    q.tau = 0.2;
    q.tau_P = Some(tp);
    q.tau_D = Some(td);
    q.validate().unwrap();
    assert!(q.separate_delays().is_some());
    q
}

/// The two-delay count of roots with Re λ > 0 (argument principle on a half-disc of proven
/// radius, independent of the crossing curves) at (τ_P, τ_D).
fn count(p: &Params, tp: f64, td: f64) -> Option<usize> {
    let mut q = *p;
    q.tau_P = Some(tp);
    q.tau_D = Some(td);
    two_delay_quasi_polynomial(&q)
        .unwrap()
        .count_unstable()
        .unwrap()
        .unstable()
}

/// At τ_P = τ_D the ray is the one delay of (3.4.8): the margin from the crossing curves
/// equals the closed form's (the crossing polynomial of (3.4.8), another method) to 1e-9,
/// and is absent exactly where that is, over a lattice of gains around Table E.1's.
#[test]
fn ray_margin_at_equal_delays_is_the_one_delay_margin() {
    let base = e1();
    let mut compared = 0;
    for P in [35.0, 50.0, 70.0, 100.0] {
        for D in [5.0, 12.0, 20.0, 30.0] {
            let mut one = base;
            (one.P, one.D) = (P, D);
            let want = delay_margin(&one);
            let got = ray_margin(&two(&base, P, D, 0.294, 0.294));
            match (want, got) {
                (Ok(a), Ok(b)) => {
                    assert!((a - b).abs() <= 1e-9 * a, "P = {P}, D = {D}: {a} vs {b}");
                    compared += 1;
                }
                (Err(_), Err(_)) => {}
                (a, b) => panic!("P = {P}, D = {D}: {a:?} vs {b:?}"),
            }
        }
    }
    assert!(compared >= 8, "{compared}");
}

/// Along the ray τ_P/τ_D = 0.1/0.294 the margin is where the two-delay count first leaves
/// 0: 0 roots with Re λ > 0 at a quarter, half, three quarters of it and just before it,
/// two or more just after.
#[test]
fn ray_margin_is_where_the_two_delay_count_leaves_zero() {
    let base = e1();
    let rho = 0.1 / 0.294;
    let mut checked = 0;
    for (P, D) in [(50.0, 20.0), (70.0, 12.0), (40.0, 25.0), (90.0, 30.0)] {
        let p = two(&base, P, D, 0.1, 0.294);
        let Ok(s) = ray_margin(&p) else { continue };
        for f in [0.25, 0.5, 0.75, 1.0 - 1e-4] {
            assert_eq!(
                count(&p, rho * s * f, s * f),
                Some(0),
                "P = {P}, D = {D}, {f}·{s}"
            );
        }
        let after = count(&p, rho * s * (1.0 + 1e-4), s * (1.0 + 1e-4)).unwrap();
        assert!(after >= 2, "P = {P}, D = {D}: {after} roots after {s}");
        checked += 1;
    }
    assert!(checked >= 3, "{checked}");
}

/// The design with τ_P = τ_D = 0.294 s on the two-delay path gives the one-delay design's
/// numbers: the best margin to 1e-6 (the same function to 1e-9, the same deterministic
/// search), the gains to 1e-3 and the stable area to 2 % (cells on the region's edge may
/// flip with the margin's last digits).
#[test]
fn design_at_equal_delays_is_the_one_delay_design() {
    let base = e1();
    let a = design_at(&base, &crate::common::quick_search()).unwrap();
    let b = design_at(
        &two(&base, base.P, base.D, 0.294, 0.294),
        &crate::common::quick_search(),
    )
    .unwrap();
    assert!(a.delay_margin > 0.294, "{a:?}");
    assert!(
        (a.delay_margin - b.delay_margin).abs() <= 1e-6 * a.delay_margin,
        "{a:?} {b:?}"
    );
    assert!((a.P - b.P).abs() <= 1e-3 * a.P && (a.D - b.D).abs() <= 1e-3 * a.D.abs());
    assert!(
        (a.region_area - b.region_area).abs() <= 0.02 * a.region_area,
        "{a:?} {b:?}"
    );
    assert!(a.tau_max.is_finite() && b.tau_max.is_nan());
}

/// With τ_P = 0.1 s, τ_D = 0.294 s the stable gain area (gains whose ray margin exceeds
/// the rider's τ_D) against a brute-force count: on a 30 × 30 lattice of cell centres over
/// a box holding the region, the cells where the two-delay count is 0 at 24 points of the
/// ray from 0 to the rider's delays — to 8 % (two lattices of different resolution, and the
/// design's box fitted to the region); and the best gains' margin beats every cell's.
#[test]
fn design_with_separate_delays_against_a_brute_force_area() {
    let base = e1();
    let p = two(&base, base.P, base.D, 0.1, 0.294);
    let d = design_at(&p, &crate::common::quick_search()).unwrap();
    assert!(d.delay_margin > 0.294 && d.region_area > 0.0, "{d:?}");
    let g = Groups::new(&p);
    let s = g.stiffness();
    let (p_unit, d_unit) = (p.s_t * g.alpha_g * g.alpha_g / s, p.s_t * g.alpha_g / s);
    let r = s / (g.alpha_g * g.alpha_V * g.theta_a);
    let (p_lo, p_hi) = (p_unit, 4.0 * p_unit);
    let (q_lo, q_hi) = (-(r.abs() * 0.999).min(6.0), (r.abs() * 0.999).min(6.0));
    let n = 30;
    let (hp, hq) = ((p_hi - p_lo) / n as f64, (q_hi - q_lo) * d_unit / n as f64);
    let rho = 0.1 / 0.294;
    let mut stable = 0usize;
    let mut edge = false;
    for j in 0..n {
        for i in 0..n {
            let P = p_lo + (i as f64 + 0.5) * hp;
            let D = q_lo * d_unit + (j as f64 + 0.5) * hq;
            let q = two(&base, P, D, 0.1, 0.294);
            let mut pd = q;
            pd.tau_P = None;
            pd.tau_D = None;
            pd.tau = 0.0;
            let ok = wobble::linear::stability(wobble::ModelKind::Pd, &pd)
                .is_ok_and(|s| s.verdict == wobble::linear::Verdict::AsymptoticallyStable)
                && (1..=24).all(|k| {
                    let t = 0.294 * k as f64 / 24.0;
                    count(&q, rho * t, t) == Some(0)
                });
            if ok {
                stable += 1;
                edge |= i == n - 1 || j == 0 || j == n - 1;
                // no cell of the region has a larger margin than the design's best
                assert!(ray_margin(&q).unwrap_or(0.0) <= d.delay_margin * (1.0 + 1e-9));
            }
        }
    }
    assert!(!edge, "the brute-force box must hold the region");
    let brute = stable as f64 * hp * hq;
    assert!(
        (brute - d.region_area).abs() <= 0.08 * d.region_area,
        "brute {brute} vs design {}",
        d.region_area
    );
}

/// The highest-speed chart is derived for one delay: separate delays are refused in one
/// line naming tau_P.
#[test]
fn the_chart_refuses_separate_delays_in_one_line() {
    let base = e1();
    let p = two(&base, base.P, base.D, 0.1, 0.294);
    let e = ChartOptions::new(
        p,
        SweepAxis::new("a", 0.03, 0.08, 3).unwrap(),
        SweepAxis::new("s_t", 50.0, 200.0, 3).unwrap(),
        0.5,
        8.0,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("tau_P = 0.1: the highest-speed chart is derived for one reflex delay"),
        "{e}"
    );
    assert!(!e.contains('\n'));
}
