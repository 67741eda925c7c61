//! The (ζ_g, ζ_V) plane of Fig 2.7: boundaries (2.2.28), (2.2.30), (2.2.31), the classifier of
//! Table 2.2, and domain maps by direct equilibrium counting for any θ_h.

use wobble::nonlinear::*;
use wobble::SpringLaw;

#[test]
fn tangency_curve_as_printed_agrees_with_an_independent_derivation() {
    // (2.2.30a,b) as printed vs the reduced-form solution of G = G′ = 0 (domains.rs) vs the
    // defining conditions f = g, f′ = g′ (2.2.29) evaluated directly on (2.2.24).
    let mut worst = 0.0f64;
    for k in 1..400 {
        let phi = std::f64::consts::FRAC_PI_3 * k as f64 / 400.0;
        let (zg, zv) = tangency_point(phi, 4.0, SpringLaw::Sinh).unwrap();
        let (tg, tv) = tangency_point_thesis(phi).unwrap();
        // the printed form loses ~ε/φ² to cancellation near φ = 0
        let tol = 1e-12 / (phi * phi);
        worst = worst
            .max((zg - tg).abs() / zg.abs().max(1.0))
            .max((zv - tv).abs() / zv.abs());
        assert!(
            (zg - tg).abs() <= tol * zg.abs().max(1.0),
            "φ {phi}: {zg} {tg}"
        );
        assert!((zv - tv).abs() <= tol * zv.abs(), "φ {phi}: {zv} {tv}");
        // f = g and f′ = g′ with g = ζ_g sin φ + 2ζ_V (sin 2φ − sin 4φ)
        let g = zg * phi.sin() + 2.0 * zv * ((2.0 * phi).sin() - (4.0 * phi).sin());
        let dg = zg * phi.cos() + 2.0 * zv * (2.0 * (2.0 * phi).cos() - 4.0 * (4.0 * phi).cos());
        assert!(
            (g - phi.sinh()).abs() < 1e-13 * (1.0 + zg.abs() + zv.abs()),
            "φ {phi}"
        );
        assert!(
            (dg - phi.cosh()).abs() < 1e-13 * (1.0 + zg.abs() + 8.0 * zv.abs()),
            "φ {phi}"
        );
    }
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn tangency_curve_shape() {
    // φ → 0: ζ_V → 1/(3θ_h(θ_h + ½)) = 1/54, ζ_g → 1 + 4/54, on the line (2.2.28) (Taylor
    // expansion of (2.2.24) to O(φ³), derived in balance.rs)
    let (zg, zv) = tangency_point(1e-9, 4.0, SpringLaw::Sinh).unwrap();
    assert!((zv - 1.0 / 54.0).abs() < 1e-12 && (zg - (1.0 + 4.0 / 54.0)).abs() < 1e-12);
    // ζ_V rises monotonically to +∞ at the pole φ = π/3 (6 + 12 cos 2φ = 0)
    let mut prev = 0.0;
    for k in 1..2000 {
        let phi = std::f64::consts::FRAC_PI_3 * k as f64 / 2000.0;
        let (_, zv) = tangency_point(phi, 4.0, SpringLaw::Sinh).unwrap();
        assert!(zv > prev, "not monotone at φ = {phi}");
        prev = zv;
    }
    assert!(prev > 20.0, "{prev}");
    // and stays on the stable side of (2.2.28): ζ_g − 4ζ_V < 1
    for k in 1..100 {
        let phi = 1.0 * k as f64 / 100.0;
        let (zg, zv) = tangency_point(phi, 4.0, SpringLaw::Sinh).unwrap();
        assert!(zg - 4.0 * zv < 1.0);
    }
    // ζ_g = sinh(π/2) of (2.2.31)
    assert_eq!(EDGE_ZETA_G, std::f64::consts::FRAC_PI_2.sinh());
    // the physical part (ζ ≥ 0) of the curve is one piece for θ_h = 4
    let pieces = tangency_curve(4.0, SpringLaw::Sinh, 1000);
    assert_eq!(pieces.len(), 1);
    assert!(pieces[0].last().unwrap()[0] < std::f64::consts::FRAC_PI_3);
}

#[test]
fn table_2_2_at_one_point_per_domain() {
    // points read off Fig 2.7's layout (origin stable above ζ_g − 4ζ_V = 1; edge ζ_g = sinh(π/2))
    for (zg, zv, d) in [
        (0.5, 0.01, Domain::I),
        (1.5, 0.05, Domain::II),
        (2.5, 0.1, Domain::III),
        (2.5, 0.5, Domain::IV),
        (0.5, 0.5, Domain::V),
    ] {
        assert_eq!(classify_domain(zg, zv).unwrap(), d);
        let s = zeta_structure(zg, zv, 4.0, SpringLaw::Sinh).unwrap();
        assert_eq!(s.domain, Some(d), "({zg}, {zv}): {s:?}");
        assert_eq!(s.equilibria, d.equilibria());
        assert_eq!(s.origin == OriginStability::Stable, d.origin_stable());
    }
    // Table 2.2 itself
    let table: Vec<_> = Domain::ALL
        .iter()
        .map(|d| (d.origin_stable(), d.equilibria()))
        .collect();
    assert_eq!(
        table,
        vec![(true, 1), (false, 3), (false, 1), (true, 3), (true, 5)]
    );
}

#[test]
fn classifier_agrees_with_equilibrium_counting_on_a_dense_grid() {
    let (ng, nv) = (600, 600);
    let map = domain_map((0.0, 3.0), (0.0, 0.6), ng, nv, 4.0, SpringLaw::Sinh).unwrap();
    let (mut checked, mut skipped, mut mismatched) = (0, 0, 0);
    for j in 0..nv {
        for i in 0..ng {
            let (zg, zv) = (map.zeta_g[i], map.zeta_v[j]);
            // distance to each boundary, in ζ units
            let mut d = (zg - 4.0 * zv - 1.0).abs() / 17f64.sqrt();
            d = d.min((zg - EDGE_ZETA_G).abs());
            if let Some(t) = tangency_zeta_g(zv) {
                d = d.min((zg - t).abs());
            }
            d = d.min(((zg - 1.0 - 4.0 / 54.0).powi(2) + (zv - 1.0 / 54.0).powi(2)).sqrt());
            if d < 1e-9 {
                skipped += 1;
                continue;
            }
            checked += 1;
            let c = classify_domain(zg, zv).unwrap();
            if map.at(i, j).domain != Some(c) {
                mismatched += 1;
                eprintln!("({zg}, {zv}): counted {:?}, classified {c:?}", map.at(i, j));
            }
        }
    }
    eprintln!("checked {checked}, skipped {skipped} boundary nodes");
    assert_eq!(mismatched, 0);
    assert!(skipped < 1000);
    let (hist, none) = map.histogram();
    assert!(hist.iter().all(|&h| h > 0), "{hist:?}");
    assert!(none <= skipped, "{none} {skipped}");
}

#[test]
fn the_thin_domain_v_sliver_between_the_line_and_the_tangency_bulge() {
    // For 1 + 4/54 < ζ_g < max ζ_g on (2.2.30) ≈ 1.0957, raising ζ_V from the line (2.2.28)
    // gives V, then I between the two tangency crossings, then V again (found by counting).
    let zg = 1.09;
    let seq: Vec<_> = [0.023, 0.024, 0.03, 0.04, 0.042, 0.1]
        .iter()
        .map(|&zv| classify_domain(zg, zv).unwrap())
        .collect();
    assert_eq!(
        seq,
        vec![
            Domain::V,
            Domain::V,
            Domain::I,
            Domain::I,
            Domain::V,
            Domain::V
        ]
    );
    for (&zv, d) in [0.023, 0.024, 0.03, 0.04, 0.042, 0.1].iter().zip(&seq) {
        assert_eq!(
            zeta_structure(zg, zv, 4.0, SpringLaw::Sinh).unwrap().domain,
            Some(*d)
        );
    }
}

#[test]
fn real_theta_h_domain_map() {
    // Table 2.1 gives θ_h = (h/l) tan κ = 4.23728, not 4: the same five structures appear, the
    // stability line moves to ζ_g − θ_h ζ_V = 1 and the edge stays at sinh(π/2).
    let th = 0.85 / 0.3937 * 63f64.to_radians().tan();
    assert!((th - 4.23728).abs() < 1e-5);
    let map = domain_map((0.0, 3.0), (0.0, 0.6), 300, 300, th, SpringLaw::Sinh).unwrap();
    let (hist, none) = map.histogram();
    assert!(hist.iter().all(|&h| h > 0), "{hist:?}");
    assert!(none < 300, "{none}");
    for (j, &zv) in map.zeta_v.iter().enumerate() {
        for (i, &zg) in map.zeta_g.iter().enumerate() {
            let c = map.at(i, j);
            let f0 = zg - 1.0 - th * zv;
            if f0.abs() > 1e-9 {
                assert_eq!(c.origin == OriginStability::Stable, f0 < 0.0);
            }
            if (zg - EDGE_ZETA_G).abs() > 1e-9 && f0.abs() > 1e-9 {
                // parity: an odd number of positive roots iff F(0+) and F(π/2) differ in sign
                let pos = (c.equilibria - 1) / 2;
                assert_eq!(
                    pos % 2 == 1,
                    (f0 > 0.0) != (zg > EDGE_ZETA_G),
                    "({zg},{zv})"
                );
            }
        }
    }
    // where the θ_h = 4 simplification of (2.2.24) gives the wrong structure
    let wrong = map
        .cells
        .iter()
        .enumerate()
        .filter(|(k, c)| {
            let (i, j) = (k % 300, k / 300);
            c.domain != Some(classify_domain(map.zeta_g[i], map.zeta_v[j]).unwrap())
        })
        .count();
    eprintln!("θ_h = {th}: histogram {hist:?}, unmatched {none}, differs from θ_h = 4 in {wrong} of 90000 cells");
    assert!(wrong > 0);
    // the tangency curve for θ_h = 4.23728 starts on its stability line at ζ_V = 1/(3θ_h(θ_h+½))
    let (zg, zv) = tangency_point(1e-9, th, SpringLaw::Sinh).unwrap();
    assert!((zv - 1.0 / (3.0 * th * (th + 0.5))).abs() < 1e-12);
    assert!((zg - 1.0 - th * zv).abs() < 1e-12);
}

#[test]
fn linear_spring_edge_is_at_half_pi() {
    // S(φ) = φ: the edge equilibrium appears at ζ_g = π/2 instead of sinh(π/2)
    let e = std::f64::consts::FRAC_PI_2;
    let below = zeta_structure(e - 1e-6, 0.0, 4.0, SpringLaw::Linear).unwrap();
    let above = zeta_structure(e + 1e-6, 0.0, 4.0, SpringLaw::Linear).unwrap();
    assert_eq!((below.equilibria, above.equilibria), (3, 1));
}

#[cfg(feature = "parallel")]
#[test]
fn domain_map_does_not_depend_on_the_thread_count() {
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| domain_map((0.0, 3.0), (0.0, 1.0), 120, 90, 4.0, SpringLaw::Sinh).unwrap())
    };
    assert_eq!(run(1), run(2));
    assert_eq!(run(1), run(3));
}

#[test]
fn bad_input() {
    assert!(matches!(
        classify_domain(-0.1, 0.0),
        Err(NonlinearError::OutOfRange { .. })
    ));
    assert!(matches!(
        classify_domain(1.0, f64::NAN),
        Err(NonlinearError::NotFinite { .. })
    ));
    let e = domain_map((1.0, 0.5), (0.0, 1.0), 10, 10, 4.0, SpringLaw::Sinh).unwrap_err();
    assert!(e.to_string().contains("zeta_g upper bound = 0.5"), "{e}");
    assert!(domain_map((0.0, 1.0), (0.0, 1.0), 1, 10, 4.0, SpringLaw::Sinh).is_err());
    assert!(domain_map((0.0, 1.0), (0.0, 1.0), 10, 10, -4.0, SpringLaw::Sinh).is_err());
    assert!(zeta_structure(1.0, -1.0, 4.0, SpringLaw::Sinh).is_err());
}
