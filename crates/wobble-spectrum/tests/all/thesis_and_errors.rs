//! The thesis's skateboard form (3.4.8): saddle-node and Hopf boundaries; input errors.

use crate::common;

use faer::Mat;
use num_complex::Complex64;
use wobble_spectrum::{
    count_unstable, crossing_frequencies, rightmost_root, NeutralDde, Poly, Pseudospectral,
    PseudospectralOptions, QuasiPolynomial, RootCount, SpectrumError,
};

const AG2: f64 = 9.81 / 0.85;

fn gains() -> (f64, f64) {
    let ast2 = 100.0 / (75.0 * 0.85 * 0.85);
    let tan63 = 63f64.to_radians().tan();
    let th_h = (0.85 / 0.3937) * tan63;
    let th_a = (0.05 / 0.3937) * tan63;
    let av = 2.0 / 0.85;
    (ast2 + av * av * th_h, av * th_a)
}

fn skateboard(p: f64, d: f64) -> QuasiPolynomial {
    let (s, a) = gains();
    QuasiPolynomial::second_order(a * d, s * d + a * p, s * p, AG2, 0.294).unwrap()
}

/// Realistic point: stable, rightmost pair −0.4536 ± 3.2160i (cross-checked against the
/// pseudospectral spectrum with N = 48 and against the numpy peer in benches/peers).
#[test]
fn thesis_point_is_stable_with_certified_root() {
    let d = common::thesis_qp();
    let r = rightmost_root(&d, None).unwrap();
    let root = r.root.unwrap();
    assert_eq!(r.unstable, RootCount::Exact(0));
    assert!(root.residual <= 1e-12);
    let s = Pseudospectral::new(PseudospectralOptions::default().nodes(48))
        .unwrap()
        .spectrum_quasi(&d)
        .unwrap();
    let top = s.rightmost().unwrap().value;
    assert!((top - root.value).norm() < 1e-12, "{top} vs {}", root.value);
    assert!((root.value - Complex64::new(-0.453_563_937_154_6, 3.216_020_711_219)).norm() < 1e-9);
    // Chain: c = α_V θ_a d ≈ 0.1173, asymptote ln c / τ ≈ −7.289.
    assert!((r.chain.asymptote - r.chain.ratio.ln() / 0.294).abs() < 1e-14);
    assert!(r.chain.difference_operator_stable);
}

/// Saddle-node line (3.4.10)–(3.4.11): D(0) = (α_st² + α_V²θ_h)p − α_g² = 0 at p = p_SN.
#[test]
fn saddle_node_line_is_marginal_at_zero() {
    let (s, _) = gains();
    let p_sn = AG2 / s;
    assert_eq!(
        count_unstable(&skateboard(p_sn, 0.2)).unwrap(),
        RootCount::Marginal { omega: 0.0 }
    );
    // Just below p_SN one real root is unstable; just above the point is stable.
    assert_eq!(
        count_unstable(&skateboard(p_sn * 0.99, 0.2)).unwrap(),
        RootCount::Exact(1)
    );
    assert_eq!(
        count_unstable(&skateboard(p_sn * 1.01, 0.2)).unwrap(),
        RootCount::Exact(0)
    );
}

/// Hopf boundary in d at p = 0.5: bisect the count between a stable and an unstable d;
/// at the boundary the rightmost root is ±iω with ω one of the crossing frequencies of
/// (3.4.19), and the count there is marginal.
#[test]
fn hopf_boundary_root_sits_on_a_crossing_frequency() {
    let (mut lo, mut hi) = (0.2, 0.6); // stable at 0.2, unstable at 0.6
    assert_eq!(
        count_unstable(&skateboard(0.5, lo)).unwrap(),
        RootCount::Exact(0)
    );
    assert_eq!(
        count_unstable(&skateboard(0.5, hi)).unwrap(),
        RootCount::Exact(2)
    );
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        match count_unstable(&skateboard(0.5, mid)).unwrap() {
            RootCount::Exact(0) => lo = mid,
            _ => hi = mid,
        }
    }
    let d = skateboard(0.5, hi);
    let r = rightmost_root(&d, None).unwrap().root.unwrap().value;
    assert!(r.re.abs() < 1e-9, "{r}");
    let w = crossing_frequencies(&d).unwrap();
    assert!(
        w.iter().any(|&w| (w - r.im).abs() < 1e-6 * w),
        "{r} vs {w:?}"
    );
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let p = Poly::new([1.0, 1.0]).unwrap();
    assert_eq!(
        QuasiPolynomial::new(p.clone(), Poly::zero(), -1.0).unwrap_err(),
        SpectrumError::InvalidDelay(-1.0)
    );
    assert!(matches!(
        QuasiPolynomial::new(p.clone(), Poly::zero(), f64::NAN),
        Err(SpectrumError::InvalidDelay(_))
    ));
    assert!(matches!(
        QuasiPolynomial::new(p.clone(), Poly::new([0.0, 0.0, 1.0]).unwrap(), 1.0),
        Err(SpectrumError::Advanced { deg_p: 1, deg_q: 2 })
    ));
    assert!(matches!(
        QuasiPolynomial::new(Poly::new([3.0]).unwrap(), Poly::zero(), 1.0),
        Err(SpectrumError::ZeroPolynomial(_))
    ));
    assert!(matches!(
        QuasiPolynomial::second_order(f64::INFINITY, 1.0, 1.0, 1.0, 1.0),
        Err(SpectrumError::NonFinite { .. })
    ));
    assert!(matches!(
        NeutralDde::new(Mat::zeros(2, 2), Mat::zeros(3, 3), Mat::zeros(2, 2), 1.0),
        Err(SpectrumError::Shape {
            what: "B",
            rows: 3,
            cols: 3,
            n: 2
        })
    ));
    assert!(matches!(
        Pseudospectral::new(PseudospectralOptions::default().nodes(1)),
        Err(SpectrumError::TooFewNodes(1))
    ));
    // τ = 0 with I − C singular: no explicit ODE.
    let dde = NeutralDde::new(
        Mat::zeros(1, 1),
        Mat::zeros(1, 1),
        Mat::from_fn(1, 1, |_, _| 1.0),
        0.0,
    )
    .unwrap();
    assert!(matches!(
        Pseudospectral::new(PseudospectralOptions::default())
            .unwrap()
            .spectrum(&dde),
        Err(SpectrumError::SingularDifferenceMatrix { .. })
    ));
}
