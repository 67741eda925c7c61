//! `count_unstable_matrix` (argument principle on det Δ(iω) of a retarded matrix DDE)
//! against systems whose count is known: a block-diagonal system is the product of scalar
//! quasi-polynomials, so its count is the sum of their closed-form counts
//! (`count_unstable`); a neutral system is refused.

use faer::Mat;
use wobble_spectrum::{
    count_unstable, count_unstable_matrix, NeutralDde, Poly, QuasiPolynomial, RootCount,
    SpectrumError,
};

/// x″ + a x′ + b x = −q0 x(t−τ) − q1 x′(t−τ) as a 2×2 first-order block.
fn block(a: f64, b: f64, q0: f64, q1: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2], QuasiPolynomial) {
    let d = QuasiPolynomial::new(
        Poly::new([b, a, 1.0]).unwrap(),
        Poly::new([q0, q1]).unwrap(),
        TAU,
    )
    .unwrap();
    ([[0.0, 1.0], [-b, -a]], [[0.0, 0.0], [-q0, -q1]], d)
}

const TAU: f64 = 0.5;

#[test]
fn block_diagonal_count_is_the_sum_of_the_scalar_counts() {
    let cases = [
        (0.5, 2.0, 1.0, 0.3),  // stable-ish
        (-0.2, 1.0, 0.5, 0.1), // negative damping
        (1.0, -3.0, 0.4, 0.2), // a saddle
        (0.1, 4.0, 3.0, 2.5),  // strong delayed feedback
        (2.0, 1.0, -0.5, 0.0), // weak
    ];
    let mut seen = Vec::new();
    for (i, c1) in cases.iter().enumerate() {
        for c2 in cases.iter().skip(i) {
            let (a1, b1, d1) = block(c1.0, c1.1, c1.2, c1.3);
            let (a2, b2, d2) = block(c2.0, c2.1, c2.2, c2.3);
            let at = |m1: [[f64; 2]; 2], m2: [[f64; 2]; 2]| {
                Mat::from_fn(4, 4, |r, c| match (r < 2, c < 2) {
                    (true, true) => m1[r][c],
                    (false, false) => m2[r - 2][c - 2],
                    _ => 0.0,
                })
            };
            let dde = NeutralDde::new(at(a1, a2), at(b1, b2), Mat::zeros(4, 4), TAU).unwrap();
            let expect = match (count_unstable(&d1).unwrap(), count_unstable(&d2).unwrap()) {
                (RootCount::Exact(n1), RootCount::Exact(n2)) => n1 + n2,
                other => panic!("marginal test case {other:?}"),
            };
            assert_eq!(
                count_unstable_matrix(&dde).unwrap(),
                RootCount::Exact(expect)
            );
            seen.push(expect);
        }
    }
    // the cases cover stable and several unstable totals
    assert!(
        seen.contains(&0) && seen.iter().any(|&n| n >= 2),
        "{seen:?}"
    );
}

#[test]
fn neutral_systems_are_refused() {
    let one = Mat::from_fn(1, 1, |_, _| 0.5);
    let dde = NeutralDde::new(one.clone(), one.clone(), one, 1.0).unwrap();
    assert!(matches!(
        count_unstable_matrix(&dde),
        Err(SpectrumError::NeutralMatrixCount)
    ));
}
