//! Several delays: `MultiQuasiPolynomial` against the one-delay types, exactly solvable
//! cases, the gamma kernel, the crossing curves of Gu–Niculescu–Chen, and bad input.

use crate::common;

use faer::Mat;
use num_complex::Complex64;
use proptest::prelude::*;
use wobble_spectrum::{
    count_unstable, rightmost_root, Along, MultiQuasiPolynomial, NeutralChain, NeutralDde, Poly,
    Pseudospectral, PseudospectralOptions, QuasiPolynomial, RootCount, SkaterPlant, SpectrumError,
    TwoDelayCrossing,
};

/// The thesis's plant (Chapter 3.4): g = α_g², s = α_st² + α_V²θ_h, a = α_V θ_a.
fn plant() -> SkaterPlant {
    let ast2 = 100.0 / (75.0 * 0.85 * 0.85);
    let tan63 = 63f64.to_radians().tan();
    let th_h = (0.85 / 0.3937) * tan63;
    let th_a = (0.05 / 0.3937) * tan63;
    let av = 2.0 / 0.85;
    SkaterPlant {
        g: 9.81 / 0.85,
        s: ast2 + av * av * th_h,
        a: av * th_a,
    }
}

fn poly(c: &[f64]) -> Poly {
    Poly::new(c.to_vec()).unwrap()
}

fn collocation(d: &MultiQuasiPolynomial, nodes: usize) -> wobble_spectrum::Spectrum {
    Pseudospectral::new(PseudospectralOptions::default().nodes(nodes))
        .unwrap()
        .spectrum_multi(d)
        .unwrap()
}

/// τ_P = τ_D: the two delayed terms merge into eq. (3.4.8); every number must agree with
/// `QuasiPolynomial::second_order` on the thesis point (whose rightmost pair
/// −0.4535639371546 ± 3.216020711219i is pinned in thesis_and_errors.rs).
#[test]
fn equal_delays_reproduce_the_one_delay_skater() {
    let (c, b, k, g, tau) = common::thesis_point();
    let one = QuasiPolynomial::second_order(c, b, k, g, tau).unwrap();
    let multi = plant().pd_two_delays(0.5, 0.2, tau, tau).unwrap();
    assert_eq!(multi.terms().len(), 2, "equal delays merge into one term");
    for z in [
        Complex64::new(0.3, 2.0),
        Complex64::new(-1.0, 7.5),
        Complex64::new(2.0, 0.0),
    ] {
        let (a, b) = (one.eval_with_derivative(z), multi.eval_with_derivative(z));
        assert!((a.0 - b.0).norm() <= 1e-12 * one.scale(z));
        assert!((a.1 - b.1).norm() <= 1e-12 * one.scale(z));
    }
    let r1 = rightmost_root(&one, None).unwrap();
    let rm = multi.rightmost_root(None).unwrap();
    let (x1, xm) = (r1.root.unwrap().value, rm.root.unwrap().value);
    assert!((x1 - xm).norm() <= 1e-12, "{x1} vs {xm}");
    assert!((xm - Complex64::new(-0.453_563_937_154_6, 3.216_020_711_219)).norm() < 1e-9);
    assert_eq!(rm.unstable, RootCount::Exact(0));
    assert_eq!(
        multi.count_unstable().unwrap(),
        count_unstable(&one).unwrap()
    );
    // an unstable point of the same family: counts agree too (2, from the one-delay count)
    let (s, a) = (plant().s, plant().a);
    let one_u = QuasiPolynomial::second_order(a * 0.05, s * 0.05 + a, s, g, tau).unwrap();
    let multi_u = plant().pd_two_delays(1.0, 0.05, tau, tau).unwrap();
    assert_eq!(count_unstable(&one_u).unwrap(), RootCount::Exact(2));
    assert_eq!(multi_u.count_unstable().unwrap(), RootCount::Exact(2));
    let (u1, um) = (
        rightmost_root(&one_u, None).unwrap().root.unwrap().value,
        multi_u.rightmost_root(None).unwrap().root.unwrap().value,
    );
    assert!((u1 - um).norm() <= 1e-12, "{u1} vs {um}");
    // collocation with interpolated lags = the one-delay collocation when the lag is a node
    let s1 = Pseudospectral::new(PseudospectralOptions::default())
        .unwrap()
        .spectrum_quasi(&one)
        .unwrap();
    let sm = collocation(&multi, 24);
    for (p, q) in s1.roots.iter().zip(&sm.roots).take(6) {
        assert!((p.value - q.value).norm() <= 1e-12 * (1.0 + p.value.norm()));
    }
    // the neutral chain: ratio c and asymptote ln c / τ, as NeutralChain::scalar
    let ch = NeutralChain::scalar(c, tau);
    assert!((multi.chain().ratio - ch.ratio).abs() <= 1e-15);
    assert!((multi.chain().asymptote - ch.asymptote).abs() <= 1e-12);
}

/// Two delays, τ_P = 0.1, τ_D = 0.294 (the example): the rightmost root from
/// collocation + Newton (N = 48) and from continuation (Newton warm-started at the
/// τ_P = τ_D root, no collocation) agree, and the argument-principle count brackets it.
#[test]
fn two_delay_rightmost_root_by_independent_methods() {
    let d = plant().pd_two_delays(0.5, 0.2, 0.1, 0.294).unwrap();
    let spec = collocation(&d, 48);
    let top = spec.rightmost().unwrap();
    assert!(top.residual <= 1e-12);
    // continuation in τ_P from 0.294 to 0.1 by Newton alone
    let mut z = plant()
        .pd_two_delays(0.5, 0.2, 0.294, 0.294)
        .unwrap()
        .rightmost_root(None)
        .unwrap()
        .root
        .unwrap()
        .value;
    for i in 1..=20 {
        let tp = 0.294 + (0.1 - 0.294) * i as f64 / 20.0;
        let di = plant().pd_two_delays(0.5, 0.2, tp, 0.294).unwrap();
        let mut l = z;
        for _ in 0..30 {
            let (v, dv) = di.eval_with_derivative(l);
            l -= v / dv;
        }
        z = l;
    }
    assert!((z - top.value).norm() <= 1e-10, "{z} vs {}", top.value);
    let fast = d.rightmost_root(None).unwrap();
    let r = fast.root.unwrap().value;
    assert!((r - top.value).norm() <= 1e-10);
    // argument principle: a complex pair right of Re λ* − 10⁻⁶, nothing right of Re λ* + 10⁻⁶
    let count = |s: f64| d.count_right_of(s).unwrap();
    assert_eq!(count(r.re - 1e-6), RootCount::Exact(2));
    assert_eq!(count(r.re + 1e-6), RootCount::Exact(0));
    assert_eq!(
        fast.unstable,
        RootCount::Exact(spec.roots.iter().filter(|x| x.value.re > 0.0).count())
    );
    // warm start from a sweep neighbour gives the same root
    let warm = d
        .rightmost_root(Some(r + Complex64::new(0.01, -0.02)))
        .unwrap();
    assert!((warm.root.unwrap().value - r).norm() <= 1e-12);
}

/// On a crossing curve D(iω) = 0 (to 1e-10 relative), the rightmost root sits at iω, and
/// the count changes by exactly 2 across the curve (a simple pair crossing the axis).
#[test]
fn crossing_curve_points_are_axis_roots_and_the_count_jumps_by_two() {
    let pl = plant();
    let (p, dg) = (0.5, 0.2);
    let x = TwoDelayCrossing::new(
        poly(&[-pl.g, 0.0, 1.0]),
        poly(&[pl.s * p, pl.a * p]),
        poly(&[0.0, pl.s * dg, pl.a * dg]),
    )
    .unwrap();
    let set = x.crossing_set().unwrap();
    assert!(!set.is_empty());
    let (lo, hi) = set[0];
    assert!(
        hi.is_finite(),
        "|a_0| ~ ω² beats |a_1| + |a_2| at large ω since a d < 1"
    );
    // the triangle degenerates at the ends of Ω (θ ∈ {0, π}): the two branches meet there,
    // up to a 2π shift of the labels
    let tp = 2.0 * std::f64::consts::PI;
    let wrapped = |x: f64| (x + 0.5 * tp).rem_euclid(tp) - 0.5 * tp;
    for end in [lo * (1.0 + 1e-9), hi * (1.0 - 1e-9)] {
        let e = x.phases(end).unwrap();
        assert!(wrapped(e[0].0 - e[1].0).abs() < 1e-3, "{e:?}");
        assert!(wrapped(e[0].1 - e[1].1).abs() < 1e-3, "{e:?}");
    }
    assert!(x.phases(0.5 * lo).is_none() || lo == 0.0);
    let omegas: Vec<f64> = (1..200)
        .map(|i| lo + (hi - lo) * i as f64 / 200.0)
        .collect();
    let curves = x.curves(&omegas, 1.0, 1.0).unwrap();
    assert!(!curves.is_empty());
    let mut checked = 0;
    for c in &curves {
        for pt in c.points.iter().step_by(37) {
            let d = pl.pd_two_delays(p, dg, pt.tau1, pt.tau2).unwrap();
            let l = Complex64::new(0.0, pt.omega);
            assert!(d.eval(l).norm() <= 1e-10 * d.scale(l), "{pt:?}");
            assert!(x.eval(l, pt.tau1, pt.tau2).norm() <= 1e-10 * d.scale(l));
            assert!(matches!(
                d.count_unstable().unwrap(),
                RootCount::Marginal { .. }
            ));
            let eps = 1e-4;
            let n = |t2: f64| {
                pl.pd_two_delays(p, dg, pt.tau1, t2)
                    .unwrap()
                    .count_unstable()
            };
            let (a, b) = (n(pt.tau2 - eps), n(pt.tau2 + eps));
            if let (Ok(RootCount::Exact(a)), Ok(RootCount::Exact(b))) = (a, b) {
                assert_eq!(a.abs_diff(b), 2, "{pt:?}: {a} vs {b}");
                checked += 1;
            }
        }
    }
    assert!(checked >= 3, "only {checked} points checked");
}

/// D = λ + a + b e^{−λτ_1} + c e^{−λτ_2} with b, c < 0: for a root x + iy,
/// x + a ≤ −b e^{−xτ_1} − c e^{−xτ_2}, and g(x) = x + a + b e^{−xτ_1} + c e^{−xτ_2} increases,
/// so the real root x* (g(x*) = 0) is the rightmost, strictly when τ_2/τ_1 is irrational.
/// Choosing x* and solving for a makes it exact.
#[test]
fn positive_feedback_two_delays_rightmost_is_the_constructed_real_root() {
    let (b, c, t1, t2): (f64, f64, f64, f64) = (-0.8, -0.5, 1.0, 2f64.sqrt());
    for xs in [-0.3f64, 0.25] {
        let a = -xs - b * (-xs * t1).exp() - c * (-xs * t2).exp();
        let d =
            MultiQuasiPolynomial::new([(poly(&[a, 1.0]), 0.0), (poly(&[b]), t1), (poly(&[c]), t2)])
                .unwrap();
        let r = d.rightmost_root(None).unwrap();
        let root = r.root.unwrap().value;
        assert!((root - Complex64::new(xs, 0.0)).norm() <= 1e-12, "{root}");
        let expect = if xs < 0.0 { 0 } else { 1 };
        assert_eq!(r.unstable, RootCount::Exact(expect));
        assert_eq!(d.count_unstable().unwrap(), RootCount::Exact(expect));
        assert_eq!(d.count_right_of(xs - 1e-6).unwrap(), RootCount::Exact(1));
    }
}

/// The crossing direction (closed form by implicit differentiation) against the root
/// tracked numerically: Newton on D from iω at τ_k ± h (h = 1e-5, central difference,
/// error O(h²) ≈ 1e-9 relative); and the count across the curve changes by
/// 2·sign(Re dλ/dτ_k) (the argument principle, independent of both). On the skater's plane
/// with `pd_crossing` (τ_1 = τ_P even where τ_P > τ_D).
#[test]
fn crossing_direction_matches_the_tracked_root_and_the_count() {
    let pl = plant();
    let (p, dg) = (0.5, 0.2);
    let x = pl.pd_crossing(p, dg).unwrap();
    let (lo, hi) = x.crossing_set().unwrap()[0];
    let omegas: Vec<f64> = (1..300)
        .map(|i| lo + (hi - lo) * i as f64 / 300.0)
        .collect();
    let mut checked = 0;
    let mut signs = [0usize; 2];
    for c in x.curves(&omegas, 1.5, 1.5).unwrap() {
        for pt in c.points.iter().step_by(29) {
            let (dp, dd) = x.direction(pt);
            for (k, rate) in [(0usize, dp), (1, dd)] {
                let track = |h: f64| {
                    let (t1, t2) = if k == 0 {
                        (pt.tau1 + h, pt.tau2)
                    } else {
                        (pt.tau1, pt.tau2 + h)
                    };
                    let d = pl.pd_two_delays(p, dg, t1, t2).unwrap();
                    let mut l = Complex64::new(0.0, pt.omega);
                    for _ in 0..30 {
                        let (v, dv) = d.eval_with_derivative(l);
                        l -= v / dv;
                    }
                    (l, d)
                };
                let h = 1e-5;
                let ((up, _), (down, _)) = (track(h), track(-h));
                let fd = (up.re - down.re) / (2.0 * h);
                assert!(
                    (fd - rate).abs() <= 1e-6 * (1.0 + rate.abs()),
                    "{pt:?} along τ_{}: closed form {rate}, tracked {fd}",
                    k + 1
                );
                let n = |h: f64| track(h).1.count_unstable();
                if let (Ok(RootCount::Exact(a)), Ok(RootCount::Exact(b))) = (n(-1e-4), n(1e-4)) {
                    assert_eq!(
                        b as i64 - a as i64,
                        2 * rate.signum() as i64,
                        "{pt:?} τ_{}",
                        k + 1
                    );
                    signs[usize::from(rate > 0.0)] += 1;
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 6, "only {checked} checked");
    assert!(
        signs[0] > 0 && signs[1] > 0,
        "both directions occur: {signs:?}"
    );
    assert!(x
        .direction(&wobble_spectrum::CrossingPoint {
            omega: 1.0,
            tau1: 0.1,
            tau2: 0.2
        })
        .0
        .is_finite());
    assert!(pl.pd_crossing(0.0, dg).is_err() && pl.pd_crossing(p, f64::NAN).is_err());
}

/// The crossings on a line of the plane: a constructed axis root (τ_1, τ_2, ω) is found on
/// the line τ_2 = τ_2 held (and on τ_1 = τ_1 held) to 1e-12, every crossing found solves
/// D(iω) = 0 (1e-10 relative) at the held delay to the last bits, they ascend, and the
/// first crossing beyond a point is the first of the list. Independent: the construction.
#[test]
fn crossings_on_a_line_find_the_constructed_axis_root() {
    let (w, t1, t2, b): (f64, f64, f64, f64) = (1.3, 0.7, 1.9, 0.6);
    let c = (w - b * (w * t1).sin()) / (w * t2).sin();
    let a = -b * (w * t1).cos() - c * (w * t2).cos();
    let x = TwoDelayCrossing::new(poly(&[a, 1.0]), poly(&[b]), poly(&[c])).unwrap();
    for (along, held, moving) in [(Along::Tau1, t2, t1), (Along::Tau2, t1, t2)] {
        let all = x.crossings_on_line(along, held, 0.0, 60.0).unwrap();
        let pick = |p: &wobble_spectrum::CrossingPoint| match along {
            Along::Tau1 => (p.tau1, p.tau2),
            Along::Tau2 => (p.tau2, p.tau1),
        };
        assert!(
            all.iter()
                .any(|p| (pick(p).0 - moving).abs() < 1e-12 && (p.omega - w).abs() < 1e-12),
            "{along:?}: {all:?}"
        );
        for p in &all {
            let l = Complex64::new(0.0, p.omega);
            let scale = 1.0 + p.omega + b.abs() + c.abs() + a.abs();
            assert!(x.eval(l, p.tau1, p.tau2).norm() <= 1e-10 * scale, "{p:?}");
            assert!((pick(p).1 - held).abs() <= 1e-15 * (1.0 + held));
            assert!(pick(p).0 > 0.0 && pick(p).0 <= 60.0);
        }
        assert!(all.windows(2).all(|q| pick(&q[0]).0 <= pick(&q[1]).0));
        let first = x.first_crossing(along, held, 0.0).unwrap().unwrap();
        assert_eq!(first, all[0]);
        // beyond the constructed point: the next one of the list
        let k = all
            .iter()
            .position(|p| (pick(p).0 - moving).abs() < 1e-12)
            .unwrap();
        let after = x.first_crossing(along, held, moving + 1e-9).unwrap();
        assert_eq!(after, Some(all[k + 1]));
    }
    assert!(x.crossings_on_line(Along::Tau1, -1.0, 0.0, 1.0).is_err());
    assert!(x
        .crossings_on_line(Along::Tau1, 1.0, 0.0, f64::INFINITY)
        .is_err());
}

/// An axis root by construction: pick ω, τ_1, τ_2, b; the imaginary part of
/// D(iω) = iω + a + b e^{−iωτ_1} + c e^{−iωτ_2} fixes c, the real part a. The count must be
/// marginal at ω, and the closed-form crossing curves must pass through (τ_1, τ_2) at ω.
#[test]
fn constructed_axis_root_lies_on_the_closed_form_crossing_curve() {
    let (w, t1, t2, b): (f64, f64, f64, f64) = (1.3, 0.7, 1.9, 0.6);
    let c = (w - b * (w * t1).sin()) / (w * t2).sin();
    let a = -b * (w * t1).cos() - c * (w * t2).cos();
    let d = MultiQuasiPolynomial::new([(poly(&[a, 1.0]), 0.0), (poly(&[b]), t1), (poly(&[c]), t2)])
        .unwrap();
    let l = Complex64::new(0.0, w);
    assert!(d.eval(l).norm() <= 1e-14 * d.scale(l));
    match d.count_unstable().unwrap() {
        RootCount::Marginal { omega } => assert!((omega - w).abs() < 1e-6, "{omega}"),
        other => panic!("expected marginal, got {other:?}"),
    }
    let x = TwoDelayCrossing::new(poly(&[a, 1.0]), poly(&[b]), poly(&[c])).unwrap();
    let (x2, delays) = TwoDelayCrossing::from_quasi(&d).unwrap();
    assert_eq!(x2, x);
    assert_eq!(delays, (t1, t2));
    assert!(x
        .crossing_set()
        .unwrap()
        .iter()
        .any(|&(lo, hi)| lo < w && w < hi));
    let ph = x.phases(w).unwrap();
    let period = 2.0 * std::f64::consts::PI / w;
    let wrap = |t: f64| t.rem_euclid(period);
    let hit = ph.iter().any(|&(p1, p2)| {
        let d1 = (wrap(p1 / w) - wrap(t1)).abs();
        let d2 = (wrap(p2 / w) - wrap(t2)).abs();
        d1.min(period - d1) < 1e-12 && d2.min(period - d2) < 1e-12
    });
    assert!(hit, "{ph:?}");
    // and the curve family found by `curves` contains the point
    let curves = x.curves(&[w], 3.0, 3.0).unwrap();
    assert!(curves.iter().any(|c| c
        .points
        .iter()
        .any(|p| (p.tau1 - t1).abs() < 1e-12 && (p.tau2 - t2).abs() < 1e-12)));
}

/// Gamma kernel of order 1 is the low-pass filter τ w′ = φ − w feeding m = p w + d w′: the
/// skater plus one state is the ODE x′ = A x, x = (φ, σ, w), whose eigenvalues (computed by
/// the dense eigen-solver from A, not from any polynomial) must be the roots of
/// (λ² − g)(1 + λτ) + (s + aλ)(p + dλ).
#[test]
fn gamma_order_one_is_the_ode_with_one_extra_state() {
    let pl = plant();
    let (p, dg, tau) = (0.5, 0.2, 0.294);
    let d = pl.pd_gamma(p, dg, tau, 1).unwrap();
    assert_eq!(d.degree(), 3);
    assert!(!d.is_neutral());
    assert_eq!(d.chain().asymptote, f64::NEG_INFINITY);
    let (g, s, a) = (pl.g, pl.s, pl.a);
    let row = [
        g - s * dg / tau - a * (p - dg / tau) / tau,
        -a * dg / tau,
        -s * p + s * dg / tau + a * (p - dg / tau) / tau,
    ];
    let m = Mat::from_fn(3, 3, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, _) => row[j],
        (2, 0) => 1.0 / tau,
        (2, 2) => -1.0 / tau,
        _ => 0.0,
    });
    let z = Mat::<f64>::zeros(3, 3);
    let ode = NeutralDde::new(m, z.clone(), z, 0.0).unwrap();
    let ev = Pseudospectral::new(PseudospectralOptions::default())
        .unwrap()
        .spectrum(&ode)
        .unwrap()
        .eigenvalues;
    let roots = collocation(&d, 24).roots;
    assert_eq!(roots.len(), 3);
    for e in &ev {
        assert!(
            roots
                .iter()
                .any(|r| (r.value - e).norm() <= 1e-12 * (1.0 + e.norm())),
            "{e} not among {roots:?}"
        );
    }
    let top = d.rightmost_root(None).unwrap();
    let best = ev.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max);
    assert!((top.root.unwrap().value.re - best).abs() <= 1e-12);
    assert_eq!(
        top.unstable,
        RootCount::Exact(ev.iter().filter(|e| e.re > 0.0).count())
    );
}

/// (1 + λτ/n)^{−n} = e^{−λτ}(1 + λ²τ²/(2n) + O(n⁻²)), so the rightmost root of the gamma
/// skater tends to the fixed-delay root (−0.45356 + 3.21602i, thesis point) at rate 1/n:
/// the error halves when n doubles. Observed: errors 0.350, 0.181, 0.0925, 0.0467 for
/// n = 8, 16, 32, 64 (ratios 1.93, 1.96, 1.98). At n = 4 the rightmost root is another one
/// (the real root −0.7120, printed), so the sequence starts at 8.
#[test]
fn gamma_order_to_infinity_converges_to_the_fixed_delay_at_rate_one_over_n() {
    let (c, b, k, g, tau) = common::thesis_point();
    let fixed = rightmost_root(
        &QuasiPolynomial::second_order(c, b, k, g, tau).unwrap(),
        None,
    )
    .unwrap()
    .root
    .unwrap()
    .value;
    let mut errs = Vec::new();
    let mut warm = Some(fixed);
    for n in [8u32, 16, 32, 64] {
        let d = plant().pd_gamma(0.5, 0.2, tau, n).unwrap();
        let r = d.rightmost_root(warm).unwrap();
        let root = r.root.unwrap();
        assert!(root.residual <= 1e-12);
        // the same root from collocation (companion eigenvalues, no delay) + Newton
        let top = collocation(&d, 24).rightmost().unwrap().value;
        assert!(
            (top - root.value).norm() <= 1e-9 * (1.0 + top.norm()),
            "n = {n}"
        );
        warm = Some(root.value);
        errs.push((root.value - fixed).norm());
        // smooth kernel: retarded, no neutral chain
        assert!(!d.is_neutral());
    }
    let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!("gamma errors {errs:?}, ratios {ratios:?}");
    for r in &ratios {
        assert!((1.85..2.15).contains(r), "{ratios:?}");
    }
    assert!((ratios[2] - 2.0).abs() < 0.05, "{ratios:?}");
    let n4 = plant()
        .pd_gamma(0.5, 0.2, tau, 4)
        .unwrap()
        .rightmost_root(None)
        .unwrap();
    eprintln!(
        "gamma n = 4 rightmost {:?}, unstable {:?}",
        n4.root, n4.unstable
    );
}

/// The difference operator with two neutral delays h, 2h is a quadratic in z = e^{−λh}:
/// sup Re λ = max −ln|z_i|/h over its roots (closed form here); the strip bounds contain it
/// and solve their defining equations.
#[test]
fn difference_operator_of_two_neutral_delays() {
    let (h, c1, c2) = (0.3, 0.5, 0.3);
    let d = MultiQuasiPolynomial::new([
        (poly(&[1.0, 0.0, 1.0]), 0.0),
        (poly(&[0.0, 0.0, c1]), h),
        (poly(&[0.2, 0.0, c2]), 2.0 * h),
    ])
    .unwrap();
    let op = d.difference_operator();
    assert_eq!(op.terms, vec![(h, c1), (2.0 * h, c2)]);
    assert!((op.ratio_sum - 0.8).abs() < 1e-15 && op.strongly_stable);
    // 1 + c1 z + c2 z² = 0: z = (−c1 ± i√(4c2 − c1²))/(2c2), |z|² = 1/c2
    assert!(4.0 * c2 > c1 * c1);
    let exact = -(1.0 / c2).sqrt().ln() / h;
    let got = op.abscissa.unwrap();
    assert!((got - exact).abs() < 1e-12, "{got} vs {exact}");
    let (lo, hi) = op.strip;
    assert!(lo <= exact && exact <= hi);
    assert!((c1 * (-hi * h).exp() + c2 * (-hi * 2.0 * h).exp() - 1.0).abs() < 1e-12);
    assert!(((lo * 2.0 * h).exp() + c1 * (lo * h).exp() - c2).abs() < 1e-12);
    assert!(hi < 0.0, "Σ|c| < 1 puts the strip left of the axis");
    assert_eq!(d.chain().asymptote, got);
    // rationally independent delays 1 and √2: every root of Δ found by Newton from a grid
    // of starts lies in the strip
    let d2 = MultiQuasiPolynomial::new([
        (poly(&[1.0, 1.0]), 0.0),
        (poly(&[0.0, -0.4]), 1.0),
        (poly(&[0.0, 0.35]), 2f64.sqrt()),
    ])
    .unwrap();
    let op2 = d2.difference_operator();
    assert!(op2.abscissa.is_none());
    let f = |l: Complex64| {
        let (e1, e2) = ((-l).exp(), (-l * 2f64.sqrt()).exp());
        (
            1.0 - 0.4 * e1 + 0.35 * e2,
            0.4 * e1 - 0.35 * 2f64.sqrt() * e2,
        )
    };
    let mut found = 0;
    for i in 0..40 {
        let mut l = Complex64::new(-0.5, 1.0 + 2.5 * i as f64);
        for _ in 0..60 {
            let (v, dv) = f(l);
            l -= v / dv;
        }
        if f(l).0.norm() < 1e-12 {
            found += 1;
            assert!(
                op2.strip.0 - 1e-9 <= l.re && l.re <= op2.strip.1 + 1e-9,
                "{l} outside {:?}",
                op2.strip
            );
        }
    }
    assert!(found > 10);
}

fn retarded_two_delay() -> impl Strategy<Value = MultiQuasiPolynomial> {
    (
        prop::array::uniform2(-2.0f64..2.0),
        prop::array::uniform4(-2.0f64..2.0),
        0.05f64..1.5,
        0.05f64..1.5,
    )
        .prop_map(|(p0, q, h1, h2)| {
            MultiQuasiPolynomial::new([
                (poly(&[p0[0], p0[1], 1.0]), 0.0),
                (poly(&[q[0], q[1]]), h1),
                (poly(&[q[2], q[3]]), h2),
            ])
            .unwrap()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    /// The half-disc argument-principle count equals the number of collocation roots with
    /// Re λ > 0 (N = 2R·h_max + 24 nodes, at most 64, enough to resolve |Im λ| < R), and the
    /// certified rightmost root is collocation's top root. Points with a root within 10⁻⁶
    /// of the axis are skipped.
    #[test]
    fn count_equals_collocation_on_random_retarded_two_delay_problems(d in retarded_two_delay()) {
        let r = d.root_radius(0.0).unwrap();
        let nodes = ((2.0 * r * d.max_delay()).ceil() as usize + 24).min(64);
        let spec = collocation(&d, nodes);
        let near = spec.roots.iter().any(|x| x.value.re.abs() < 1e-6 * (1.0 + x.value.norm()));
        prop_assume!(!near);
        let n_ps = spec.roots.iter().filter(|x| x.value.re > 0.0).count();
        prop_assert_eq!(d.count_unstable().unwrap(), RootCount::Exact(n_ps), "{:?}", d);
        let fast = d.rightmost_root(None).unwrap();
        let top = spec.rightmost().unwrap().value;
        let got = fast.root.unwrap().value;
        prop_assert!((got.re - top.re).abs() <= 1e-8 * (1.0 + top.norm()), "{} vs {}", got, top);
        prop_assert_eq!(fast.unstable, RootCount::Exact(n_ps));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// The same on the neutral two-delay PD skater (neutral at τ_D, a d ≤ 0.35 so the
    /// difference operator is strongly stable): gains and delays drawn around the thesis
    /// point, collocation with 48 nodes (roots right of the axis have |λ| < R ≈ 10 here, so
    /// |Im λ| · τ_max stays well below N).
    #[test]
    fn count_equals_collocation_on_the_neutral_two_delay_skater(
        p in 0.2f64..1.5, dg in 0.0f64..0.6, tp in 0.0f64..0.4, td in 0.02f64..0.4,
    ) {
        let d = plant().pd_two_delays(p, dg, tp, td).unwrap();
        let spec = collocation(&d, 48);
        let near = spec.roots.iter().any(|x| x.value.re.abs() < 1e-6 * (1.0 + x.value.norm()));
        prop_assume!(!near);
        let n_ps = spec.roots.iter().filter(|x| x.value.re > 0.0).count();
        prop_assert_eq!(d.count_unstable().unwrap(), RootCount::Exact(n_ps), "{:?}", d);
        let fast = d.rightmost_root(None).unwrap();
        prop_assert_eq!(fast.unstable, RootCount::Exact(n_ps));
        if let (Some(r), Some(top)) = (fast.root, spec.rightmost()) {
            prop_assert!((r.value.re - top.value.re).abs() <= 1e-8 * (1.0 + top.value.norm()));
        }
    }
}

#[test]
fn bad_input_names_the_field_and_what_is_allowed() {
    let msg = |e: SpectrumError| e.to_string();
    let e = plant().pd_two_delays(0.5, 0.2, -0.1, 0.294).unwrap_err();
    assert!(msg(e.clone()).contains("tau_P") && msg(e).contains(">= 0"));
    let e = plant().pd_two_delays(0.5, 0.2, 0.1, f64::NAN).unwrap_err();
    assert!(msg(e).contains("tau_D"));
    assert!(matches!(
        plant().pd_two_delays(f64::INFINITY, 0.2, 0.1, 0.2),
        Err(SpectrumError::NonFinite { .. })
    ));
    let e = plant().pd_gamma(0.5, 0.2, 0.294, 0).unwrap_err();
    assert!(msg(e).contains("kernel order"));
    let e = plant().pd_gamma(0.5, 0.2, 0.294, 400).unwrap_err();
    assert!(msg(e).contains("kernel order"));
    let e = plant().pd_gamma(0.5, 0.2, -1.0, 2).unwrap_err();
    assert!(msg(e).contains("kernel mean"));
    let e =
        MultiQuasiPolynomial::new([(poly(&[1.0, 1.0]), 0.0), (poly(&[1.0]), -0.5)]).unwrap_err();
    assert!(msg(e).contains("delay h of term 1"));
    let e = MultiQuasiPolynomial::new([(poly(&[2.0]), 0.0), (poly(&[1.0]), 0.5)]).unwrap_err();
    assert!(msg(e).contains("P_0"));
    let e = MultiQuasiPolynomial::new([(poly(&[1.0]), 0.5)]).unwrap_err();
    assert!(msg(e).contains("P_0"));
    let e = MultiQuasiPolynomial::new([(poly(&[1.0, 1.0]), 0.0), (poly(&[0.0, 0.0, 1.0]), 0.5)])
        .unwrap_err();
    assert!(msg(e.clone()).contains("advanced") && msg(e).contains("deg P_0 = 1"));
    assert!(matches!(
        MultiQuasiPolynomial::new(Vec::<(Poly, f64)>::new()),
        Err(SpectrumError::ZeroPolynomial(_))
    ));
    assert!(matches!(
        Poly::new([1.0, f64::NAN]),
        Err(SpectrumError::NonFinite { .. })
    ));
    // a d ≥ 1: the difference operator 1 + a d e^{−λτ_D} is unstable — no count, no root
    let pl = plant();
    let d = pl.pd_two_delays(0.5, 1.0 / pl.a, 0.1, 0.3).unwrap();
    assert!(!d.chain().difference_operator_stable);
    assert!(matches!(
        d.count_unstable(),
        Err(SpectrumError::UnstableDifferenceOperator { .. })
    ));
    assert!(matches!(
        d.rightmost_root(None),
        Err(SpectrumError::UnstableDifferenceOperator { .. })
    ));
    // two neutral delays with Σ|c_j| ≥ 1 are refused even if each |c_j| < 1
    let d = MultiQuasiPolynomial::new([
        (poly(&[1.0, 0.0, 1.0]), 0.0),
        (poly(&[0.0, 0.0, 0.6]), 0.2),
        (poly(&[0.0, 0.0, -0.6]), 0.5),
    ])
    .unwrap();
    assert!(!d.chain().difference_operator_stable);
    assert!(d.count_unstable().is_err());
    assert!(matches!(
        d.count_right_of(f64::NAN),
        Err(SpectrumError::NonFinite { .. })
    ));
    let far = MultiQuasiPolynomial::new([(poly(&[1.0, 1.0]), 0.0), (poly(&[0.5]), 1.0)]).unwrap();
    let m = msg(far.count_right_of(-1e4).unwrap_err());
    assert!(m.contains("shift sigma"), "{m}");
    // crossing curves
    let e = TwoDelayCrossing::new(poly(&[1.0, 1.0]), Poly::zero(), poly(&[1.0])).unwrap_err();
    assert!(msg(e).contains("a_1"));
    let x = TwoDelayCrossing::new(poly(&[1.0, 1.0]), poly(&[0.5]), poly(&[0.7])).unwrap();
    let m = msg(x.curves(&[1.0, 0.5], 1.0, 1.0).unwrap_err());
    assert!(m.contains("omega[1]") && m.contains("ascending"), "{m}");
    assert!(x.curves(&[0.0], 1.0, 1.0).is_err());
    let e = x.curves(&[1.0], -1.0, 1.0).unwrap_err();
    assert!(msg(e).contains("tau1_max"));
    let one = MultiQuasiPolynomial::new([(poly(&[1.0, 1.0]), 0.0), (poly(&[0.5]), 1.0)]).unwrap();
    assert!(TwoDelayCrossing::from_quasi(&one).is_err());
}

/// A warm-chained sweep of the delay plane (serpentine 10 × 10, τ_P ∈ [0.05, 0.32],
/// τ_D ∈ [0.2, 0.335], the benchmark's grid) gives, at every point, the root and count of a
/// cold start (collocation): the switches between the real and the oscillatory rightmost
/// branch (about one per row here) must be caught by the certificate, not by luck.
#[test]
fn warm_chained_sweep_equals_cold_starts_across_branch_switches() {
    let pl = plant();
    let mut prev = None;
    let mut kinds = (0, 0);
    for i in 0..10 {
        for j in 0..10 {
            let j = if i % 2 == 0 { j } else { 9 - j };
            let (tp, td) = (0.05 + 0.03 * i as f64, 0.2 + 0.015 * j as f64);
            let d = pl.pd_two_delays(0.5, 0.2, tp, td).unwrap();
            let warm = d.rightmost_root(prev).unwrap();
            let cold = d.rightmost_root(None).unwrap();
            let (w, c) = (warm.root.unwrap().value, cold.root.unwrap().value);
            assert!(
                (w - c).norm() <= 1e-9 * (1.0 + c.norm()),
                "({tp}, {td}): {w} vs {c}"
            );
            assert_eq!(warm.unstable, cold.unstable);
            if c.im == 0.0 {
                kinds.0 += 1;
            } else {
                kinds.1 += 1;
            }
            prev = Some(w);
        }
    }
    assert!(
        kinds.0 > 20 && kinds.1 > 20,
        "both branches are rightmost somewhere: {kinds:?}"
    );
}
