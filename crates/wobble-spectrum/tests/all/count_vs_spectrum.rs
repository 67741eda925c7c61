//! The argument-principle count and the count-certified rightmost root against the
//! independent pseudospectral (eigenvalue) spectrum, on thousands of random points.

use crate::common;

use num_complex::Complex64;
use proptest::prelude::*;
use wobble_spectrum::{
    count_right_of, count_unstable, count_unstable_sampled, crossing_frequencies, rightmost_root,
    Poly, Pseudospectral, PseudospectralOptions, QuasiPolynomial, RootCount, Spectrum,
};

/// Pseudospectral spectrum with enough nodes to resolve every root right of the axis:
/// all of them satisfy |λ| ≤ R (Fujiwara-type bound); N = 2Rτ + 24 (at most 40) nodes.
fn reference_spectrum(d: &QuasiPolynomial) -> Spectrum {
    let n = d.p().degree();
    let lead = d.p().leading().abs() - d.q().coeff(n).abs();
    let r = (0..n)
        .map(|j| ((d.p().coeff(j).abs() + d.q().coeff(j).abs()) / lead).powf(1.0 / (n - j) as f64))
        .fold(0.0, f64::max)
        * 2.0;
    let nodes = ((2.0 * r * d.tau()).ceil() as usize + 24).min(40);
    Pseudospectral::new(PseudospectralOptions::default().nodes(nodes))
        .unwrap()
        .spectrum_quasi(d)
        .unwrap()
}

/// Checks one point; returns Some(unstable count) if it was not too close to the margin.
fn check_point(d: &QuasiPolynomial) -> Result<Option<usize>, TestCaseError> {
    let s = reference_spectrum(d);
    let near_axis = s
        .roots
        .iter()
        .any(|r| r.value.re.abs() < 1e-6 * (1.0 + r.value.norm()));
    let count = count_unstable(d).unwrap();
    // The root-free sampled implementation agrees with the closed-form one.
    let sampled = count_unstable_sampled(d).unwrap();
    if !near_axis {
        prop_assert_eq!(sampled, count, "{:?}", d);
    }
    if near_axis {
        return Ok(None);
    }
    let n_ps = s.roots.iter().filter(|r| r.value.re > 0.0).count();
    prop_assert_eq!(
        count,
        RootCount::Exact(n_ps),
        "{:?}: spectrum {:?}",
        d,
        &s.roots[..n_ps.min(6)]
    );

    // Rightmost root: certified fast path vs the eigenvalue spectrum.
    let fast = rightmost_root(d, None).unwrap();
    let top = s.rightmost().unwrap().value;
    let floor = s.chain.asymptote + 1e-4 * (s.chain.asymptote.abs() + 1.0 / d.tau());
    match fast.root {
        Some(r) => {
            prop_assert!(
                (r.value.re - top.re).abs() <= 1e-8 * (1.0 + top.norm()),
                "{:?}: fast {} vs spectrum {}",
                d,
                r.value,
                top
            );
            prop_assert!(r.residual <= 1e-12);
        }
        None => prop_assert!(
            top.re <= floor + 1e-8,
            "{:?}: no root found but spectrum has {}",
            d,
            top
        ),
    }
    prop_assert_eq!(fast.unstable, count);
    // Counting right of a shifted line agrees too (line halfway to the rightmost root).
    let sigma = 0.5 * top.re;
    if sigma > floor {
        let near = s
            .roots
            .iter()
            .any(|r| (r.value.re - sigma).abs() < 1e-6 * (1.0 + r.value.norm()));
        if !near {
            let n_sigma = s.roots.iter().filter(|r| r.value.re > sigma).count();
            prop_assert_eq!(count_right_of(d, sigma).unwrap(), RootCount::Exact(n_sigma));
        }
    }
    Ok(Some(n_ps))
}

fn second_order() -> impl Strategy<Value = QuasiPolynomial> {
    (
        -0.8f64..0.8,
        -2.0f64..15.0,
        -2.0f64..30.0,
        0.0f64..15.0,
        0.02f64..1.0,
    )
        .prop_map(|(c, b, k, g, tau)| QuasiPolynomial::second_order(c, b, k, g, tau).unwrap())
}

fn general() -> impl Strategy<Value = QuasiPolynomial> {
    (1usize..=4).prop_flat_map(|n| {
        (
            prop::collection::vec(-3.0f64..3.0, n),
            prop::collection::vec(-3.0f64..3.0, n),
            -0.8f64..0.8,
            0.05f64..1.5,
        )
            .prop_map(move |(mut p, mut q, c, tau)| {
                p.push(1.0);
                q.push(c);
                QuasiPolynomial::new(Poly::new(p).unwrap(), Poly::new(q).unwrap(), tau).unwrap()
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn second_order_count_matches_spectrum(d in second_order()) {
        check_point(&d)?;
    }


    /// A warm start anywhere near a root (here: a perturbed rightmost root) yields the same
    /// certified answer, and a warm start at a wrong root is rejected by the certificate.
    #[test]
    fn warm_start_is_certified(d in second_order(), dx in -0.3f64..0.3, dy in -0.3f64..0.3) {
        let cold = rightmost_root(&d, None).unwrap();
        if let Some(r) = cold.root {
            let warm = rightmost_root(&d, Some(r.value + Complex64::new(dx, dy))).unwrap();
            let w = warm.root.unwrap().value;
            prop_assert!((w.re - r.value.re).abs() <= 1e-9 * (1.0 + r.value.norm()));
            // Far-left start (another root or nothing): still the rightmost.
            let bad = rightmost_root(&d, Some(Complex64::new(r.value.re - 5.0, 40.0))).unwrap();
            prop_assert!((bad.root.unwrap().value.re - r.value.re).abs() <= 1e-9 * (1.0 + r.value.norm()));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn general_degree_count_matches_spectrum(d in general()) {
        check_point(&d)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    /// The two eigen-free counts (closed-form dominance split vs certified sampling) agree
    /// on many more points than the spectrum can afford, including c near ±1.
    #[test]
    fn closed_form_and_sampled_counts_agree(
        c in -0.97f64..0.97, b in -5.0f64..20.0, k in -5.0f64..40.0, g in -5.0f64..20.0,
        tau in 0.01f64..3.0,
    ) {
        let d = QuasiPolynomial::second_order(c, b, k, g, tau).unwrap();
        let a = count_unstable(&d).unwrap();
        let s = count_unstable_sampled(&d).unwrap();
        if let (RootCount::Exact(_), RootCount::Exact(_)) = (a, s) {
            prop_assert_eq!(a, s, "{:?}", d);
        }
    }
}

/// A deterministic sweep over the thesis's (p, d) plane around the realistic point: the
/// count matches the spectrum everywhere, and both verdicts occur often (it is a stability
/// chart, so stable and unstable regions are both large).
#[test]
fn sweep_over_control_gains_has_both_verdicts() {
    let ag2 = 9.81 / 0.85;
    let ast2 = 100.0 / (75.0 * 0.85 * 0.85);
    let tan63 = 63f64.to_radians().tan();
    let th_h = (0.85 / 0.3937) * tan63;
    let th_a = (0.05 / 0.3937) * tan63;
    let av = 2.0 / 0.85;
    let tau = 0.294;
    let (mut stable, mut unstable, mut skipped) = (0, 0, 0);
    // Window around the stable pocket (p̃ = 1 saddle-node line at p ≈ 0.456 and two Hopf
    // curves), found with the count itself and confirmed point by point by the spectrum.
    for i in 0..30 {
        for j in 0..30 {
            let p = 0.44 + 0.14 * i as f64 / 29.0;
            let dgain = 0.08 + 0.22 * j as f64 / 29.0;
            let c = av * th_a * dgain;
            if c.abs() >= 0.95 {
                continue;
            }
            let b = (ast2 + av * av * th_h) * dgain + av * th_a * p;
            let k = (ast2 + av * av * th_h) * p;
            let d = QuasiPolynomial::second_order(c, b, k, ag2, tau).unwrap();
            match check_point(&d).unwrap() {
                Some(0) => stable += 1,
                Some(_) => unstable += 1,
                None => skipped += 1,
            }
        }
    }
    assert!(
        stable > 200 && unstable > 200,
        "stable {stable}, unstable {unstable}, skipped {skipped}"
    );
    assert!(skipped < 10);
}

/// The crossing frequencies agree with the thesis's closed form (3.4.17)–(3.4.19), in the
/// dimensionless variables of (3.4.14): ω̃² = (−o₁ ± √(o₁² − 4o₀o₂)) / (2o₂).
#[test]
fn crossing_frequencies_match_thesis_formula() {
    let (c, b, k, g, tau) = common::thesis_point();
    let d = QuasiPolynomial::second_order(c, b, k, g, tau).unwrap();
    let ag = g.sqrt();
    let th_a_av = 2.0 / 0.85 * (0.05 / 0.3937) * 63f64.to_radians().tan();
    let s = k / 0.5; // α_st² + α_V² θ_h (k = s·p, p = 0.5)
    let p_t = k / g;
    let d_t = c;
    let r = (s / ag) / th_a_av;
    let o2 = d_t * d_t - 1.0;
    let o1 = p_t * p_t / (r * r) + r * r * d_t * d_t - 2.0;
    let o0 = p_t * p_t - 1.0;
    let disc = (o1 * o1 - 4.0 * o0 * o2).sqrt();
    let mut expect: Vec<f64> = [(-o1 + disc) / (2.0 * o2), (-o1 - disc) / (2.0 * o2)]
        .into_iter()
        .filter(|&w2| w2 > 0.0)
        .map(|w2| w2.sqrt() * ag)
        .collect();
    expect.sort_by(f64::total_cmp);
    let got = crossing_frequencies(&d).unwrap();
    assert_eq!(got.len(), expect.len());
    for (a, e) in got.iter().zip(&expect) {
        assert!((a - e).abs() < 1e-12 * e, "{a} vs {e}");
    }
    // b = r·d̃ + p̃/r in dimensionless form times α_g (check of the mapping itself).
    assert!((b / ag - (r * d_t + p_t / r)).abs() < 1e-12);
}

/// Wide parameter ranges (|c| up to 0.99, τ up to 10): the certified rightmost root is never
/// left of any root the eigenvalue spectrum finds, and "no finite root" only happens when
/// the spectrum's rightmost root hugs the chain asymptote.
#[test]
fn wide_range_rightmost_never_misses() {
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut ps = Pseudospectral::new(PseudospectralOptions::default().nodes(64)).unwrap();
    for _ in 0..150 {
        let c = -0.99 + 1.98 * rnd();
        let b = -5.0 + 30.0 * rnd();
        let k = -10.0 + 60.0 * rnd();
        let g = -5.0 + 25.0 * rnd();
        let tau = 0.001 + 10.0 * rnd() * rnd();
        let d = QuasiPolynomial::second_order(c, b, k, g, tau).unwrap();
        let s = ps.spectrum_quasi(&d).unwrap();
        let top = s.rightmost().unwrap().value;
        let fast = rightmost_root(&d, None).unwrap();
        let tol = 1e-8 * (1.0 + top.norm());
        match fast.root {
            Some(r) => assert!(
                r.value.re >= top.re - tol,
                "{d:?}: {} left of {top}",
                r.value
            ),
            None => {
                let floor = s.chain.asymptote + 1e-4 * (s.chain.asymptote.abs() + 1.0 / tau);
                assert!(top.re <= floor + tol, "{d:?}: none, but spectrum has {top}");
            }
        }
        assert!(fast.abscissa >= top.re - tol);
    }
}
