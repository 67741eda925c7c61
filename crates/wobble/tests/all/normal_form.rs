//! The Hopf normal form (first Lyapunov coefficient ℓ₁) from the centre-manifold
//! reduction: against closed forms (Wright's delay equation, van der Pol) and against the
//! continued orbit branches of the delayed skater near the Hopf points of Fig 3.11.

use num_complex::Complex64 as C;
use std::f64::consts::PI;
use wobble::linear::critical::hopf_curve;
use wobble::mechanics::Scalar;
use wobble::orbits::*;
use wobble::Groups;

/// Wright's equation x′(t) = −α x(t−1) (1 + x(t)) (the delayed logistic equation after
/// the change of variables x = N/K − 1): n = 1, arguments y = (x(t), x(t−1)).
struct Wright {
    alpha: f64,
}

impl HopfSystem for Wright {
    fn dim(&self) -> usize {
        1
    }
    fn arity(&self) -> usize {
        2
    }
    fn lhs(&self, l: C) -> (Vec<C>, Vec<C>) {
        (vec![l], vec![C::new(1.0, 0.0)])
    }
    fn arguments(&self, l: C) -> (Vec<C>, Vec<C>) {
        let e = (-l).exp();
        (vec![C::new(1.0, 0.0), e], vec![C::new(0.0, 0.0), -e])
    }
    fn nonlinearity<T: Scalar>(&self, y: &[T], out: &mut [T]) {
        out[0] = -(T::cst(self.alpha) * y[1] * (T::cst(1.0) + y[0]));
    }
}

#[test]
fn wright_equation_matches_the_closed_form() {
    // Hopf at α = π/2, ω = π/2 (λ + α e^{−λ} = 0). The branch of slowly oscillating
    // orbits is α = π/2 + (3π − 2)/40 ε² + O(ε³) with x ≈ ε cos(πt/2) (Chow & Mallet-Paret,
    // 1977; Hassard, Kazarinoff & Wan, *Theory and Applications of Hopf Bifurcation*, 1981,
    // §4.4). With Re λ′(π/2) = 2π/(4 + π²) and the law ε² = −4 Re λ′ Δα / Re c₁ (|q| = 1):
    // Re c₁ = −π(3π − 2)/(5(4 + π²)), ℓ₁ = Re c₁/ω = −2(3π − 2)/(5(4 + π²)) ≈ −0.21413.
    let nf = normal_form(&Wright { alpha: PI / 2.0 }, PI / 2.0).unwrap();
    let expected = -2.0 * (3.0 * PI - 2.0) / (5.0 * (4.0 + PI * PI));
    assert!(
        (nf.lyapunov_coefficient - expected).abs() < 1e-12,
        "{} vs {expected}",
        nf.lyapunov_coefficient
    );
    assert!(nf.null_residual < 1e-14);
    // not a Hopf point: ω off the root gives a clear error, not a number
    let e = normal_form(&Wright { alpha: PI / 2.0 }, 1.5).unwrap_err();
    assert!(e.to_string().contains("not a characteristic root"), "{e}");
    assert!(normal_form(&Wright { alpha: PI / 2.0 }, f64::NAN).is_err());
}

/// The van der Pol oscillator at μ = 0 as a first-order system x′ = y, y′ = −x − x² y
/// (an ODE: A(λ) = I, no delay).
struct VanDerPol;

impl HopfSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn arity(&self) -> usize {
        2
    }
    fn lhs(&self, l: C) -> (Vec<C>, Vec<C>) {
        let (z, o) = (C::new(0.0, 0.0), C::new(1.0, 0.0));
        (vec![l, z, z, l], vec![o, z, z, o])
    }
    fn arguments(&self, _l: C) -> (Vec<C>, Vec<C>) {
        let (z, o) = (C::new(0.0, 0.0), C::new(1.0, 0.0));
        (vec![o, z, z, o], vec![z; 4])
    }
    fn nonlinearity<T: Scalar>(&self, y: &[T], out: &mut [T]) {
        out[0] = y[1];
        out[1] = -y[0] - y[0] * y[0] * y[1];
    }
}

#[test]
fn van_der_pol_matches_the_classical_coefficient() {
    // x″ − (μ − x²) x′ + x = 0: the limit cycle's amplitude is 2√μ + O(μ^{3/2}) (averaging,
    // e.g. Guckenheimer & Holmes 1983 §2.1, a = −1/8 in their r′ = μr/2 + a r³ with
    // x = r cos θ) and Re λ′ = 1/2. With |q| = 1, q = (1, i)/√2, x = 2 Re(z q) = √2 |z| cos:
    // 4μ = 2 |z|² = −2 Re λ′ μ / Re c₁ ⇒ Re c₁ = −1/4, ℓ₁ = −1/4 (ω = 1).
    let nf = normal_form(&VanDerPol, 1.0).unwrap();
    assert!((nf.lyapunov_coefficient + 0.25).abs() < 1e-13, "{nf:?}");
    assert!(nf.c1_im.abs() < 1e-13);
}

/// A point on the Hopf curve (3.4.24) of Fig 3.11 (Table 3.2) at speed `v` and
/// dimensionless frequency ω̃ = `wt`.
fn fig_3_11_point(v: f64, wt: f64) -> wobble::Params {
    let mut b = wobble::cases::get("table-3.2").unwrap().params;
    b.V = v;
    let g = Groups::new(&b);
    let (pt, dt) = hopf_curve(g.r.unwrap(), g.tau_tilde, wt);
    b.P = pt * g.alpha_g * g.alpha_g / g.stiffness() * b.s_t;
    b.D = dt / (g.alpha_V * g.theta_a) * b.s_t;
    b
}

#[test]
fn skater_amplitude_law_matches_the_continued_orbits() {
    // near each Hopf point the orbit of the branch at parameter μ has max |φ| → the law
    // 2√(−Re λ′ Δμ / Re c₁), with relative error O(Δμ) (G is odd: no even harmonics)
    for (v, wt, param) in [
        (1.0, 0.5, ContinuationParameter::P),
        (2.0, 0.3, ContinuationParameter::D),
        (3.0, 0.8, ContinuationParameter::P),
    ] {
        let b = fig_3_11_point(v, wt);
        let x = param.value(&b);
        let nf = skater_normal_form_here(&b, param).unwrap();
        assert!((nf.value - x).abs() < 1e-12 * x.abs());
        // the survey's verdict (tests/all/orbits.rs, tests/all/orbits_survey.rs): supercritical
        assert_eq!(nf.criticality, Criticality::Supercritical, "V = {v}");
        assert!(nf.lyapunov_coefficient < 0.0);
        let hopf = HopfPoint {
            param,
            value: nf.value,
            omega: nf.omega,
            period: nf.period,
            crossing_speed: nf.crossing_speed,
            d_tilde: nf.d_tilde,
        };
        let mut errs = Vec::new();
        for a in [0.08, 0.04, 0.02] {
            let (orbit, value) = orbit_near_hopf(&b, &hopf, a, &OrbitOptions::default()).unwrap();
            let pred = nf
                .predicted_amplitude(value)
                .expect("orbit on the predicted side");
            errs.push(((pred - orbit.amplitude) / orbit.amplitude).abs());
        }
        println!("V = {v}, {param}: ℓ₁ = {:.6e}, relative errors of the law at A ≈ 0.08, 0.04, 0.02: {errs:?}", nf.lyapunov_coefficient);
        // O(Δμ) = O(A²): halving A divides the error by ≈ 4 (≥ 3 asked); small already
        assert!(errs[2] < 2e-3, "V = {v}: {errs:?}");
        assert!(
            errs[0] / errs[1] > 3.0 && errs[1] / errs[2] > 3.0,
            "V = {v}: {errs:?}"
        );
    }
}

#[test]
fn skater_kappa_agrees_with_the_branch_verdict() {
    // κ of ΔP ≈ κ A² from ℓ₁ against the κ the orbit continuation fits to its small orbits
    let b = fig_3_11_point(2.0, 0.3);
    let opts = ContinuationOptions::default().max_points(6);
    let c = continue_orbits(&b, ContinuationParameter::P, 0.9 * b.P, 1.1 * b.P, &opts).unwrap();
    let br = c
        .branches
        .iter()
        .find(|br| (br.hopf.value - b.P).abs() < 1e-6 * b.P)
        .unwrap();
    let nf = skater_normal_form(&b, &br.hopf).unwrap();
    assert_eq!(nf.criticality, br.verdict.criticality);
    let k = br.verdict.kappa.unwrap();
    println!("κ from ℓ₁ {} vs κ of the branch {k}", nf.kappa);
    // the branch's κ is a fit over orbits up to a finite amplitude: agreement to 10 %
    assert!((nf.kappa - k).abs() < 0.1 * k.abs(), "{} vs {k}", nf.kappa);
}

#[test]
fn not_a_hopf_point_is_a_clear_error() {
    // case E.1 (P = 50 N m) is stable: its rightmost root is off the axis
    let e1 = wobble::cases::get("E.1").unwrap().params;
    let e = skater_normal_form_here(&e1, ContinuationParameter::P).unwrap_err();
    assert!(e.to_string().contains("not a Hopf point"), "{e}");
    // a range with no crossing
    let e = skater_normal_forms(&e1, ContinuationParameter::P, 40.0, 45.0, 11).unwrap_err();
    assert!(e.to_string().contains("no Hopf point"), "{e}");
}

#[test]
fn ode_limit_matches_the_planar_formula() {
    // τ → 0: the tilt equation φ̈ = G(φ, m, ṁ), m = pφ + dφ̇, ṁ = pφ̇ + dφ̈ (p = P/s_t,
    // d = D/s_t) becomes the ODE φ̈ = f(φ, φ̇) = (G₀ + g₁ p φ̇)/(1 − g₁ d), G₀ = G(φ, m, 0),
    // g₁ = G(φ, m, 1) − G₀ (G is affine in ṁ). At its Hopf point (f_φ̇ = 0, ω² = −f_φ) the
    // classical planar formula (Guckenheimer & Holmes 1983, (3.4.11), mapped to u = φ,
    // y = φ̇ with φ normalised to q = 1) gives ℓ₁ = (f_φφφ̇/ω + ω f_φ̇φ̇φ̇)/4 (f is odd: no
    // quadratic terms). All derivatives by central differences — independent of the
    // dual-number Taylor tensors — with error O(h²), h = 5e-3: ≈ 3e-5 relative (4e-4 at h = 2e-2).
    let mut b = wobble::cases::get("table-3.2").unwrap().params;
    b.V = 2.0;
    b.tau = 1e-3;
    let g = |b: &wobble::Params, y: [f64; 3]| {
        let mut out = [0.0];
        SkaterTilt::new(b).unwrap().nonlinearity(&y, &mut out);
        out[0]
    };
    let e = 1e-5;
    let partial = |b: &wobble::Params, i: usize| {
        let (mut yp, mut ym) = ([0.0; 3], [0.0; 3]);
        yp[i] = e;
        ym[i] = -e;
        (g(b, yp) - g(b, ym)) / (2.0 * e)
    };
    let (g_phi, g_m, g_md) = (partial(&b, 0), partial(&b, 1), partial(&b, 2));
    // the ODE's Hopf point in D: the damping g_m d + g_ṁ p vanishes
    let p = b.P / b.s_t;
    let d = -g_md * p / g_m;
    b.D = d * b.s_t;
    let w2 = -(g_phi + g_m * p) / (1.0 - g_md * d);
    assert!(w2 > 0.0, "no ODE Hopf point: ω² = {w2}");
    let w = w2.sqrt();
    let f = |u: f64, y: f64| {
        let m = p * u + d * y;
        let g0 = g(&b, [u, m, 0.0]);
        let g1 = g(&b, [u, m, 1.0]) - g0;
        (g0 + g1 * p * y) / (1.0 - g1 * d)
    };
    let h = 5e-3;
    let uu = |y: f64| (f(h, y) - 2.0 * f(0.0, y) + f(-h, y)) / (h * h);
    let f_uuy = (uu(h) - uu(-h)) / (2.0 * h);
    let f_yyy = (f(0.0, 2.0 * h) - 2.0 * f(0.0, h) + 2.0 * f(0.0, -h) - f(0.0, -2.0 * h))
        / (2.0 * h.powi(3));
    let ode = (f_uuy / w + w * f_yyy) / 4.0;
    let mut errs = Vec::new();
    for tau in [2e-3, 2e-4, 2e-5] {
        let mut bt = b;
        bt.tau = tau;
        let x = bt.D;
        let nf = skater_normal_forms(&bt, ContinuationParameter::D, 0.5 * x, 1.5 * x, 21)
            .unwrap()
            .into_iter()
            .min_by(|a, c| (a.value - x).abs().total_cmp(&(c.value - x).abs()))
            .unwrap();
        assert!(
            (nf.omega - w).abs() < 0.1 * w,
            "τ = {tau}: ω {} vs {w}",
            nf.omega
        );
        errs.push((nf.lyapunov_coefficient - ode).abs() / ode.abs());
    }
    println!(
        "ODE ℓ₁ = {ode}, ω = {w}, D_H = {}, relative errors at τ = 2e-3, 2e-4, 2e-5: {errs:?}",
        b.D
    );
    // the delay's effect is O(τ): the error falls ≈ 10× per decade down to the
    // finite-difference floor
    assert!(errs[2] < 1e-4, "{errs:?} (ℓ₁ of the ODE {ode})");
    assert!(errs[0] > 5.0 * errs[1], "{errs:?}");
}

#[test]
fn damped_skater_tends_to_the_neutral_one_as_c_t_goes_to_zero() {
    // the retarded damped model (σ, φ, β) with ε = c_t/s_t → 0: β relaxes to S⁻¹(m) and the
    // neutral skater is recovered, so the Hopf point and ℓ₁ converge to the undamped ones
    // (the roots' error is O(ε), docs/damping.md)
    let b = fig_3_11_point(2.0, 0.3);
    let nf0 = skater_normal_form_here(&b, ContinuationParameter::P).unwrap();
    let mut errs = Vec::new();
    for c_t in [1e-1, 1e-2, 1e-3] {
        let mut bd = b;
        bd.c_t = c_t;
        let (v, w, nf) =
            damped_normal_form(&bd, ContinuationParameter::P, nf0.value, nf0.omega).unwrap();
        assert!(nf.null_residual < 1e-8);
        errs.push((
            (v - nf0.value).abs() / nf0.value,
            (w - nf0.omega).abs() / nf0.omega,
            // normalised as the tilt equation's: q_φ = 1
            (nf.lyapunov_coefficient_in(1) - nf0.lyapunov_coefficient).abs()
                / nf0.lyapunov_coefficient.abs(),
        ));
    }
    println!("damped → undamped (rel. errors of P_H, ω, ℓ₁) at c_t = 0.1, 0.01, 0.001: {errs:?}");
    assert!(errs[2].2 < 1e-2, "{errs:?}");
    assert!(
        errs[0].2 > 5.0 * errs[1].2 && errs[1].2 > 5.0 * errs[2].2,
        "{errs:?}"
    );
    // the undamped-only computations refuse c_t > 0 rather than ignore it
    let mut bd = b;
    bd.c_t = 0.5;
    let e = skater_normal_form_here(&bd, ContinuationParameter::P).unwrap_err();
    assert!(e.to_string().contains("c_t"), "{e}");
}

#[test]
fn damped_scan_finds_the_hopf_point_of_the_exact_newton() {
    // the scan over P on damped trucks (c_t = 0.01 N m s) locates the crossing that
    // Newton's method finds from the undamped Hopf point, with the same ℓ₁ (q_φ = 1)
    let mut b = fig_3_11_point(2.0, 0.3);
    let p_h = b.P;
    b.c_t = 0.01;
    let nfs = skater_normal_forms(&b, ContinuationParameter::P, 0.9 * p_h, 1.1 * p_h, 21).unwrap();
    let (v, w, nf) =
        damped_normal_form(&b, ContinuationParameter::P, p_h, 1.0).unwrap_or_else(|_| {
            let g = Groups::new(&b);
            damped_normal_form(&b, ContinuationParameter::P, p_h, 0.3 * g.alpha_g).unwrap()
        });
    let h = nfs
        .iter()
        .min_by(|a, c| (a.value - v).abs().total_cmp(&(c.value - v).abs()))
        .unwrap();
    assert!((h.value - v).abs() < 1e-9 * v, "{} vs {v}", h.value);
    assert!((h.omega - w).abs() < 1e-9 * w);
    assert!((h.lyapunov_coefficient - nf.lyapunov_coefficient_in(1)).abs() < 1e-9);
    assert_eq!(h.criticality, Criticality::Supercritical);
    // the crossing speed agrees in sign and size with the undamped one (O(c_t) apart)
    let u = skater_normal_form_here(&fig_3_11_point(2.0, 0.3), ContinuationParameter::P).unwrap();
    assert!((h.crossing_speed - u.crossing_speed).abs() < 0.05 * u.crossing_speed.abs());
}

#[test]
fn damped_and_neutral_normal_forms_take_the_same_parameters() {
    // one rule for both paths of `skater_normal_forms`: orbits and Hopf normal forms are
    // continued in P, D or V (ContinuationParameter::ORBITS), with or without truck damping
    let b = fig_3_11_point(2.0, 0.3);
    let mut bd = b;
    bd.c_t = 0.01;
    for base in [b, bd] {
        let s = base.s_t;
        let e = skater_normal_forms(
            &base,
            ContinuationParameter::SpringStiffness,
            0.9 * s,
            1.1 * s,
            5,
        )
        .unwrap_err();
        assert!(matches!(e, OrbitError::UnknownParameter { .. }), "{e}");
        assert!(e.to_string().contains("P, D, V"), "{e}");
    }
    let e = damped_normal_form(&bd, ContinuationParameter::ZetaV, 0.5, 1.0).unwrap_err();
    assert!(matches!(e, OrbitError::UnknownParameter { .. }), "{e}");
    // a value out of range is named as the undamped path names it
    let e = damped_normal_form(&bd, ContinuationParameter::V, 2e9, 1.0).unwrap_err();
    assert!(matches!(e, OrbitError::Param { param: "V", .. }), "{e:?}");
}

/// Issue 26: `hopf --rows-of initial.sigma` drew a map of identical rows: a Hopf point
/// is one of the straight run's linearisation, which no initial condition enters.
#[test]
fn criticality_rows_of_an_initial_condition_are_refused() {
    let p = wobble::cases::get("E.4").unwrap().params;
    for key in ["initial.sigma", "sigma", "σ", "phi", "initial.beta"] {
        let e = check_criticality_rows(
            &p,
            wobble::params::ContinuationParameter::P,
            key,
            0.0,
            1.0,
            2,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with(&format!(
                "row = {key}: a model parameter (h, m, g, l, kappa_deg"
            )),
            "{e}"
        );
        assert!(
            e.contains("an initial condition does not enter a Hopf point"),
            "{e}"
        );
    }
    check_criticality_rows(
        &p,
        wobble::params::ContinuationParameter::P,
        "tau",
        0.1,
        0.3,
        2,
    )
    .unwrap();
}
