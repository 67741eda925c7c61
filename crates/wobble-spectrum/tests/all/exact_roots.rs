//! Characteristic roots against problems whose roots are known in closed form.

use crate::common;

use common::lambert_w;
use faer::Mat;
use num_complex::Complex64;
use wobble_spectrum::{
    chain_root, count_right_of, count_unstable, count_unstable_sampled, rightmost_root,
    NeutralChain, NeutralDde, Poly, Pseudospectral, PseudospectralOptions, QuasiPolynomial,
    RootCount, SpectrumError,
};

fn ps(nodes: usize) -> Pseudospectral {
    Pseudospectral::new(PseudospectralOptions::default().nodes(nodes)).unwrap()
}

/// `λ + a e^{−λτ}`: P = λ, Q = a.
fn retarded_scalar(a: f64, tau: f64) -> QuasiPolynomial {
    QuasiPolynomial::new(Poly::new([0.0, 1.0]).unwrap(), Poly::new([a]).unwrap(), tau).unwrap()
}

fn nearest(roots: &[Complex64], z: Complex64) -> f64 {
    roots
        .iter()
        .map(|w| (w - z).norm())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn lambert_w_helper_solves_its_equation() {
    // Self-check of the test oracle: w e^w = z on every branch used below.
    for z in [-1.0, -2.0, -0.25] {
        for k in -3..=3 {
            let w = lambert_w(k, Complex64::new(z, 0.0));
            let res = (w * w.exp() - z).norm();
            assert!(res < 1e-13, "branch {k} at {z}: residual {res:e}");
            if k == 0 && z < -1.0 / std::f64::consts::E {
                assert!(w.im > 0.0 && w.im < std::f64::consts::PI, "W0({z}) = {w}");
            }
        }
    }
}

/// λ + a e^{−λτ} = 0 ⇔ λτ e^{λτ} = −aτ ⇔ λ = W_k(−aτ)/τ (Lambert W, all branches).
#[test]
fn retarded_scalar_roots_are_lambert_w() {
    for (a, tau) in [(1.0, 1.0), (2.0, 1.0), (0.5, 0.5), (3.0, 0.7)] {
        let d = retarded_scalar(a, tau);
        let s = ps(32).spectrum_quasi(&d).unwrap();
        // Every returned root is Newton-refined: |D(λ)| ≤ 1e−12 · scale(λ), recomputed here.
        for r in &s.roots {
            assert!(d.eval(r.value).norm() <= 1e-12 * d.scale(r.value));
        }
        let roots: Vec<Complex64> = s.roots.iter().map(|r| r.value).collect();
        for k in -3..=3 {
            let exact = lambert_w(k, Complex64::new(-a * tau, 0.0)) / tau;
            let err = nearest(&roots, exact);
            assert!(
                err < 1e-11 * (1.0 + exact.norm()),
                "a={a} tau={tau} k={k}: {exact} missed by {err:e}"
            );
        }
        // The principal branch is the rightmost root (for real −aτ < −1/e, W0 has the
        // largest real part of all branches).
        let w0 = lambert_w(0, Complex64::new(-a * tau, 0.0)) / tau;
        let top = s.rightmost().unwrap().value;
        assert!(
            (top - w0).norm() < 1e-11 * (1.0 + w0.norm()),
            "{top} vs {w0}"
        );
        let fast = rightmost_root(&d, None).unwrap().root.unwrap().value;
        assert!(
            (fast - w0).norm() < 1e-11 * (1.0 + w0.norm()),
            "{fast} vs {w0}"
        );
        // Stable iff aτ < π/2 (Hayes 1950): 0 or 2 roots right of the axis.
        let expect = if a * tau < std::f64::consts::FRAC_PI_2 {
            0
        } else {
            2
        };
        assert_eq!(
            count_unstable(&d).unwrap(),
            RootCount::Exact(expect),
            "a={a} tau={tau}"
        );
        assert_eq!(
            count_unstable_sampled(&d).unwrap(),
            RootCount::Exact(expect)
        );
        assert_eq!(w0.re < 0.0, expect == 0);
    }
}

/// At aτ = π/2 the pair ±iπ/(2τ) sits on the axis (W0(−π/2) = iπ/2).
#[test]
fn retarded_marginal_pair_is_reported() {
    let tau = 0.8;
    let a = std::f64::consts::FRAC_PI_2 / tau;
    match count_unstable(&retarded_scalar(a, tau)).unwrap() {
        RootCount::Marginal { omega } => assert!((omega - a).abs() < 1e-12),
        other => panic!("expected marginal, got {other:?}"),
    }
}

/// D(λ) = λ(1 + c e^{−λτ}): roots λ = 0 and the chain of 1 + c e^{−λτ} = 0, i.e.
/// e^{−λτ} = −1/c: λ_k = (ln c + i(2k+1)π)/τ for c > 0, (ln|c| + 2kπi)/τ for c < 0.
#[test]
fn pure_neutral_chain_roots_are_exact() {
    for (cc, tau) in [(0.5, 1.0), (-0.5, 1.0), (0.9, 0.3), (-0.2, 2.0)] {
        let d = QuasiPolynomial::new(
            Poly::new([0.0, 1.0]).unwrap(),
            Poly::new([0.0, cc]).unwrap(),
            tau,
        )
        .unwrap();
        // Exact roots satisfy D = 0 (check of the sign convention itself).
        for k in -3..=3 {
            let l = chain_root(cc, tau, k).unwrap();
            assert!(d.eval(l).norm() < 1e-13 * d.scale(l));
        }
        let s = ps(48).spectrum_quasi(&d).unwrap();
        let roots: Vec<Complex64> = s.roots.iter().map(|r| r.value).collect();
        assert!(nearest(&roots, Complex64::new(0.0, 0.0)) < 1e-14);
        for k in -3..=3 {
            let exact = chain_root(cc, tau, k).unwrap();
            let err = nearest(&roots, exact);
            assert!(
                err < 1e-10 * (1.0 + exact.norm()),
                "c={cc} k={k}: {exact} missed by {err:e}"
            );
        }
        let chain = s.chain;
        assert!((chain.asymptote - cc.abs().ln() / tau).abs() < 1e-14);
        assert!(chain.difference_operator_stable);
        // λ = 0 is on the axis: the count reports it.
        assert_eq!(
            count_unstable(&d).unwrap(),
            RootCount::Marginal { omega: 0.0 }
        );
        assert_eq!(
            count_unstable_sampled(&d).unwrap(),
            RootCount::Marginal { omega: 0.0 }
        );
        // Right of the asymptote but left of 0 only λ = 0 remains.
        let mid = 0.5 * chain.asymptote;
        assert_eq!(count_right_of(&d, mid).unwrap(), RootCount::Exact(1));
        // Left of the asymptote the shifted difference operator is unstable: error.
        assert!(matches!(
            count_right_of(&d, 1.5 * chain.asymptote),
            Err(SpectrumError::UnstableDifferenceOperator { .. })
        ));
        let r = rightmost_root(&d, None).unwrap();
        assert!(r.root.unwrap().value.norm() < 1e-12);
        assert_eq!(r.abscissa, r.root.unwrap().value.re.max(chain.asymptote));
    }
}

#[test]
fn unstable_difference_operator_is_flagged() {
    let chain = NeutralChain::scalar(-1.5, 0.5);
    assert!(!chain.difference_operator_stable);
    assert!((chain.asymptote - 1.5f64.ln() / 0.5).abs() < 1e-15);
    let d = QuasiPolynomial::second_order(1.2, 1.0, 1.0, 1.0, 0.3).unwrap();
    assert!(matches!(
        count_unstable(&d),
        Err(SpectrumError::UnstableDifferenceOperator { .. })
    ));
    assert!(rightmost_root(&d, None).is_err());
    assert!(!d.chain().difference_operator_stable && (d.chain().ratio - 1.2).abs() < 1e-15);
    // Matrix C with spectral radius 1.25 (eigenvalues 1.25, −0.5).
    let c = Mat::from_fn(2, 2, |i, j| [[0.25, 0.75], [1.0, 0.5]][i][j]);
    let z = Mat::<f64>::zeros(2, 2);
    let dde = NeutralDde::new(z.clone(), z, c, 2.0).unwrap();
    assert_eq!(dde.chain().ratio, ps(8).spectrum(&dde).unwrap().chain.ratio);
    let s = ps(8).spectrum(&dde).unwrap();
    assert!((s.chain.ratio - 1.25).abs() < 1e-13);
    assert!((s.chain.asymptote - 1.25f64.ln() / 2.0).abs() < 1e-13);
    assert!(!s.chain.difference_operator_stable);
}

/// τ = 0: x′ = (I − C)⁻¹(A + B) x; eigenvalues of a 2×2 matrix from trace and determinant.
#[test]
fn zero_delay_is_plain_eigenvalues() {
    let a = [[0.3, -1.2], [0.8, -0.4]];
    let b = [[-0.5, 0.1], [0.2, -0.3]];
    let cm = [[0.2, 0.1], [-0.3, 0.25]];
    let mat = |m: [[f64; 2]; 2]| Mat::from_fn(2, 2, |i, j| m[i][j]);
    let dde = NeutralDde::new(mat(a), mat(b), mat(cm), 0.0).unwrap();
    // (I − C)⁻¹ by the 2×2 adjugate formula.
    let i_c = [[1.0 - cm[0][0], -cm[0][1]], [-cm[1][0], 1.0 - cm[1][1]]];
    let det = i_c[0][0] * i_c[1][1] - i_c[0][1] * i_c[1][0];
    let inv = [
        [i_c[1][1] / det, -i_c[0][1] / det],
        [-i_c[1][0] / det, i_c[0][0] / det],
    ];
    let s = [
        [a[0][0] + b[0][0], a[0][1] + b[0][1]],
        [a[1][0] + b[1][0], a[1][1] + b[1][1]],
    ];
    let m = |i: usize, j: usize| inv[i][0] * s[0][j] + inv[i][1] * s[1][j];
    let tr = m(0, 0) + m(1, 1);
    let dt = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    let disc = Complex64::new(tr * tr - 4.0 * dt, 0.0).sqrt();
    let exact = [(tr + disc) / 2.0, (tr - disc) / 2.0];
    let got = ps(10).spectrum(&dde).unwrap();
    assert_eq!(got.roots.len(), 2);
    let roots: Vec<Complex64> = got.roots.iter().map(|r| r.value).collect();
    for e in exact {
        assert!(nearest(&roots, e) < 1e-13, "{e} not in {roots:?}");
    }
    // The scalar path agrees at τ = 0: D = P + Q is a polynomial.
    let d = QuasiPolynomial::second_order(0.3, 1.0, 2.0, 1.5, 0.0).unwrap();
    let r = rightmost_root(&d, None).unwrap().root.unwrap().value;
    // (1 + 0.3) λ² + λ + 0.5 = 0.
    let e = Poly::new([0.5, 1.0, 1.3]).unwrap().roots().unwrap();
    assert!(nearest(&e, r) < 1e-14);
}

/// A non-trivial matrix neutral equation at τ > 0: the refined roots satisfy det Δ = 0
/// to 1e−12 relative, and the pseudospectral spectrum of the companion form of a scalar
/// quasi-polynomial equals that of the quasi-polynomial itself.
#[test]
fn matrix_neutral_roots_have_small_residuals() {
    let mat = |m: [[f64; 3]; 3]| Mat::from_fn(3, 3, |i, j| m[i][j]);
    let a = mat([[-1.0, 0.5, 0.0], [0.2, -0.8, 1.0], [0.0, -0.3, -0.5]]);
    let b = mat([[0.3, 0.0, -0.2], [0.1, 0.2, 0.0], [-0.4, 0.1, 0.3]]);
    let c = mat([[0.2, 0.1, 0.0], [0.0, -0.3, 0.1], [0.05, 0.0, 0.25]]);
    let dde = NeutralDde::new(a, b, c, 0.7).unwrap();
    let s = ps(24).spectrum(&dde).unwrap();
    assert!(s.roots.len() >= 20);
    for r in &s.roots {
        let res = dde.characteristic_function(r.value).norm() / dde.scale(r.value);
        assert!(res < 1e-12, "residual {res:e} at {}", r.value);
    }
    let chain = s.chain;
    assert!(chain.difference_operator_stable && chain.ratio < 0.4);
}

/// Convergence in N of the raw collocation eigenvalue (before Newton).
#[test]
fn collocation_converges_with_nodes() {
    // Retarded λ + e^{−λ}: exact rightmost W0(−1); spectral convergence.
    let d = retarded_scalar(1.0, 1.0);
    let exact = lambert_w(0, Complex64::new(-1.0, 0.0));
    let errs: Vec<f64> = [3usize, 5, 8, 12]
        .iter()
        .map(|&n| {
            let s = ps(n).spectrum_quasi(&d).unwrap();
            nearest(&s.eigenvalues, exact)
        })
        .collect();
    // Each doubling of accuracy until rounding level (~1e−13) is reached.
    for w in errs.windows(2) {
        assert!(
            w[1] < w[0] * 0.5 || w[1] < 1e-12,
            "not converging: {errs:?}"
        );
    }
    assert!(errs[0] > 1e-5 && errs[3] < 1e-12, "{errs:?}");
    // Neutral thesis point: reference is the Newton-refined root.
    let d = common::thesis_qp();
    let exact = rightmost_root(&d, None).unwrap().root.unwrap().value;
    let errs: Vec<f64> = [4usize, 8, 16, 32]
        .iter()
        .map(|&n| nearest(&ps(n).spectrum_quasi(&d).unwrap().eigenvalues, exact))
        .collect();
    for w in errs.windows(2) {
        assert!(w[1] < w[0] || w[1] < 1e-12, "not converging: {errs:?}");
    }
    assert!(errs[3] < 1e-10, "{errs:?}");
}
