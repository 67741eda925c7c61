//! The PD skater with separate reflex delays, m_c = p φ(t − τ_P) + d σ(t − τ_D) (issue 27):
//! parameters, linear stability, the sweep and simulations, each against an independent
//! derivation (the one-delay (3.4.8), a numerical linearisation of the nonlinear model's
//! right-hand side, the Gu–Niculescu–Chen crossing curves, the simulated growth rate).

use num_complex::Complex64;
use wobble::capability::{require, Analysis};
use wobble::linear::{stability, two_delays, Characteristic, Verdict};
use wobble::model::{EquationsOfMotion, Lag};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::sweep::evaluate;
use wobble::{cases, ModelKind, Params};
use wobble_spectrum::{Poly, QuasiPolynomial, RootCount, TwoDelayCrossing};

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

fn with_delays(tp: f64, td: f64) -> Params {
    let mut p = e1();
    p.set("tau_P", tp).unwrap();
    p.set("tau_D", td).unwrap();
    p
}

/// The linearisation of the nonlinear delayed skater about straight running, by central
/// differences of its right-hand side σ̇ = f(σ, φ, x(t − τ_P), x(t − τ_D), σ̇(t − τ_D))
/// (the model's own `rhs`, not the linear code): with φ = e^{λt}, σ = λφ,
/// D(λ) = λ² − f_σ λ − f_φ − (f_σP λ + f_φP) e^{−λτ_P} − (f_σD λ + f_σ̇D λ²) e^{−λτ_D}.
/// Returns (f_σ, f_φ, f_σP, f_φP, f_σD, f_φD, f_σ̇D).
fn linearised(p: &Params) -> [f64; 7] {
    let model = ModelKind::DelayedPd.build(p).unwrap();
    let n = model.dim();
    assert_eq!(model.separate_delays(), p.separate_delays());
    // slot: (0) x σ, (1) x φ, (2) lag P σ, (3) lag P φ, (4) lag D σ, (5) lag D φ, (6) lag D σ̇
    let f = |slot: usize, h: f64| {
        let mut x = vec![0.0; n];
        let (mut lx, mut ldx) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        match slot {
            0 => x[0] = h,
            1 => x[1] = h,
            2 => lx[0] = h,
            3 => lx[1] = h,
            4 => lx[n] = h,
            5 => lx[n + 1] = h,
            _ => ldx[n] = h,
        }
        let mut dx = vec![0.0; n];
        model
            .rhs(0.0, &x, Some(Lag { x: &lx, dx: &ldx }), &mut dx)
            .unwrap();
        dx[0]
    };
    let h = 1e-6;
    std::array::from_fn(|s| (f(s, h) - f(s, -h)) / (2.0 * h))
}

fn d_first_principles(j: &[f64; 7], tp: f64, td: f64, l: Complex64) -> Complex64 {
    let [fs, fp, fsp, fpp, fsd, fpd, fdd] = *j;
    l * l
        - fs * l
        - fp
        - (fsp * l + fpp) * (-l * tp).exp()
        - (fsd * l + fpd + fdd * l * l) * (-l * td).exp()
}

/// With τ_P = τ_D = τ (set explicitly, or unset) every number of the stability report and
/// of a sweep cell is the one-delay (3.4.8)'s, bit for bit: the one-delay path is taken.
#[test]
fn equal_delays_are_the_one_delay_skater_bit_for_bit() {
    for name in ["E.1", "E.2", "E.3", "E.4"] {
        let base = cases::get(name).unwrap().params;
        let mut same = base;
        same.set("tau_P", base.tau).unwrap();
        same.set("tau_D", base.tau).unwrap();
        assert_eq!(same.separate_delays(), None);
        let (a, b) = (
            stability(ModelKind::DelayedPd, &base).unwrap(),
            stability(ModelKind::DelayedPd, &same).unwrap(),
        );
        assert_eq!(a, b, "{name}");
        assert!(matches!(
            a.characteristic,
            Characteristic::QuasiPolynomial { .. }
        ));
        let (ca, ra) = evaluate(ModelKind::DelayedPd, &base, None).unwrap();
        let (cb, rb) = evaluate(ModelKind::DelayedPd, &same, None).unwrap();
        assert_eq!((ca.verdict, ca.unstable), (cb.verdict, cb.unstable));
        assert_eq!(ca.abscissa.to_bits(), cb.abscissa.to_bits(), "{name}");
        assert_eq!(ra, rb);
    }
}

/// The two-delay characteristic function at τ_P = τ_D = τ is (3.4.8)
/// (`QuasiPolynomial::second_order` of `delayed_coefficients`) at any λ, to rounding; and
/// the two-delay engine (forced by τ = 0.1 ≠ τ_P = τ_D = 0.294) finds the one-delay
/// engine's verdict, count and rightmost root at τ = 0.294 (to the Newton tolerance 1e-12
/// relative, so 1e-9 absolute here).
#[test]
fn two_delay_function_reduces_to_3_4_8_at_equal_delays() {
    for name in ["E.1", "E.2", "E.3", "E.4"] {
        let one = cases::get(name).unwrap().params;
        let (c, b, k, g) = wobble::linear::delayed_coefficients(&one).unwrap();
        let q = QuasiPolynomial::second_order(c, b, k, g, one.tau).unwrap();
        let mut two = one;
        two.set("tau_P", one.tau).unwrap();
        two.set("tau_D", one.tau).unwrap();
        two.tau = 0.1;
        assert!(two.separate_delays().is_some());
        let m = two_delays::two_delay_quasi_polynomial(&two).unwrap();
        for l in [
            Complex64::new(0.3, 2.0),
            Complex64::new(-1.0, 7.5),
            Complex64::new(2.0, 0.0),
            Complex64::new(-0.2, 40.0),
        ] {
            let (x, y) = (q.eval(l), m.eval(l));
            assert!(
                (x - y).norm() <= 1e-13 * m.scale(l),
                "{name} at {l}: {x} vs {y}"
            );
        }
        let (s1, s2) = (
            stability(ModelKind::DelayedPd, &one).unwrap(),
            stability(ModelKind::DelayedPd, &two).unwrap(),
        );
        assert!(matches!(
            s2.characteristic,
            Characteristic::TwoDelays { .. }
        ));
        assert_eq!(s1.verdict, s2.verdict, "{name}");
        assert_eq!(s1.unstable_root_count, s2.unstable_root_count, "{name}");
        let (r1, r2) = (s1.rightmost_roots[0], s2.rightmost_roots[0]);
        assert!((r1 - r2).norm() <= 1e-9, "{name}: {r1} vs {r2}");
    }
}

/// At distinct delays the reported roots solve D(λ) = 0 for the D read off the nonlinear
/// model's right-hand side by numerical linearisation (central differences, h = 1e-6:
/// truncation ~1e-12, rounding ~1e-10 in the coefficients, so 1e-7 relative to the scale
/// of D), and that D agrees with the library's two-delay function at arbitrary λ.
#[test]
fn distinct_delay_roots_solve_the_linearised_nonlinear_model() {
    for (tp, td) in [(0.1, 0.294), (0.5, 0.1), (0.2, 0.35), (0.294, 0.05)] {
        let p = with_delays(tp, td);
        let j = linearised(&p);
        let m = two_delays::two_delay_quasi_polynomial(&p).unwrap();
        // the φ(t − τ_D) coefficient is 0: the derivative gain reads σ only
        assert!(j[5].abs() <= 1e-8, "f_φD = {}", j[5]);
        for l in [Complex64::new(0.3, 2.0), Complex64::new(-1.0, 7.5)] {
            let (x, y) = (d_first_principles(&j, tp, td, l), m.eval(l));
            assert!((x - y).norm() <= 1e-7 * m.scale(l), "({tp}, {td}) at {l}");
        }
        let s = stability(ModelKind::DelayedPd, &p).unwrap();
        assert!(s.rightmost_roots.len() >= 3);
        for z in &s.rightmost_roots {
            let v = d_first_principles(&j, tp, td, *z);
            assert!(
                v.norm() <= 1e-7 * m.scale(*z),
                "({tp}, {td}): |D({z})| = {}",
                v.norm()
            );
        }
        // the count is independent of the roots; both agree on the unstable ones
        let unstable = s.rightmost_roots.iter().filter(|z| z.re > 0.0).count();
        assert_eq!(s.unstable_root_count, Some(unstable), "({tp}, {td})");
    }
}

/// Across a stability crossing curve of the delay plane (Gu–Niculescu–Chen, computed by
/// `TwoDelayCrossing` from the *numerically linearised* model's polynomials
/// a_0 = λ² − f_σλ − f_φ, a_1 = −(f_σP λ + f_φP), a_2 = −(f_σD λ + f_σ̇D λ²)), a pair of
/// roots crosses the axis: the two-delay count at (τ_P, τ_D ± 0.002) differs by exactly 2,
/// and the sweep's cell agrees with the stability report on both sides.
#[test]
fn the_count_changes_by_two_across_a_crossing_curve() {
    let j = linearised(&with_delays(0.1, 0.294));
    let [fs, fp, fsp, fpp, fsd, fpd, fdd] = j;
    let x = TwoDelayCrossing::new(
        Poly::new([-fp, -fs, 1.0]).unwrap(),
        Poly::new([-fpp, -fsp]).unwrap(),
        Poly::new([-fpd, -fsd, -fdd]).unwrap(),
    )
    .unwrap();
    let set = x.crossing_set().unwrap();
    let mut checked = 0;
    for (lo, hi) in set {
        let hi = hi.min(60.0);
        if hi <= lo {
            continue;
        }
        let omegas: Vec<f64> = (1..40).map(|i| lo + (hi - lo) * i as f64 / 40.0).collect();
        for curve in x.curves(&omegas, 0.6, 0.6).unwrap() {
            for pt in curve.points.iter().step_by(7) {
                if pt.tau1 < 0.02 || pt.tau2 < 0.02 || pt.tau2 > 0.58 {
                    continue;
                }
                let count = |td: f64| {
                    let s = stability(ModelKind::DelayedPd, &with_delays(pt.tau1, td)).unwrap();
                    let (cell, _) =
                        evaluate(ModelKind::DelayedPd, &with_delays(pt.tau1, td), None).unwrap();
                    assert_eq!(cell.verdict, Some(s.verdict));
                    assert_eq!(cell.unstable.map(|n| n as usize), s.unstable_root_count);
                    s.unstable_root_count.expect("off the axis")
                };
                let (below, above) = (count(pt.tau2 - 0.002), count(pt.tau2 + 0.002));
                assert_eq!(
                    below.abs_diff(above),
                    2,
                    "at τ_P = {}, τ_D = {} (ω = {}): {below} → {above}",
                    pt.tau1,
                    pt.tau2,
                    pt.omega
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 3, "only {checked} crossing points in the box");
}

/// A stable and an unstable distinct-delay point, simulated (several-delay neutral solver,
/// Hale's solution) from a small push σ(0) = 1e-4 rad/s: |φ| (its envelope, for a complex
/// rightmost root) decays or grows at the rate Re λ₁ of the rightmost root of the linear
/// report, measured between t = 5 s and the end (the next roots, 0.76 and 1.7 1/s further
/// left, are then below 3% and 0.1% of the rightmost mode: ≲ 0.03/4.5 s in the rate);
/// nonlinear terms are O(φ²) ≲ 1e-3 relative and the 1 ms samples miss a peak by
/// < 1e-4, so 10% of |Re λ₁| (+ 0.005 1/s) is allowed (observed: 6e-5 1/s stable,
/// 0.03 1/s unstable).
#[test]
fn simulations_decay_and_grow_as_the_linear_verdict_says() {
    for (tp, td, stable) in [(0.1, 0.2, true), (0.1, 0.36, false)] {
        let mut p = with_delays(tp, td);
        p.initial.sigma = 1e-4;
        let s = stability(ModelKind::DelayedPd, &p).unwrap();
        assert_eq!(
            s.verdict.is_stable(),
            stable,
            "({tp}, {td}): {:?}",
            s.verdict
        );
        let (rate, omega) = (s.rightmost_roots[0].re, s.rightmost_roots[0].im.abs());
        let t_end = 12.0;
        let opts = SimOptions::default().t_end(t_end).rtol(1e-9).atol(1e-12);
        let sim = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
        assert_eq!(sim.t_final(), t_end, "({tp}, {td}) ended early");
        // |φ|'s growth between 5 s and the end (common::growth_rate)
        let measured = crate::common::growth_rate(&sim, omega, t_end);
        assert!(
            (measured - rate).abs() <= 0.1 * rate.abs() + 0.005,
            "({tp}, {td}): measured {measured} 1/s, Re λ₁ = {rate} 1/s"
        );
        assert_eq!(measured < 0.0, stable);
    }
}

/// Equal delays given explicitly simulate on the one-delay path: the same samples, bit for
/// bit, as without them.
#[test]
fn equal_delays_simulate_bit_for_bit_as_one_delay() {
    let base = e1();
    let mut same = base;
    same.set("tau_P", base.tau).unwrap();
    same.set("tau_D", base.tau).unwrap();
    let opts = SimOptions::default().t_end(5.0);
    let a = simulate(
        ModelKind::DelayedPd,
        &base,
        &opts,
        HistoryKind::StraightLine,
    )
    .unwrap();
    let b = simulate(
        ModelKind::DelayedPd,
        &same,
        &opts,
        HistoryKind::StraightLine,
    )
    .unwrap();
    let (sa, sb) = (a.sample(501).unwrap(), b.sample(501).unwrap());
    assert_eq!(sa.phi, sb.phi);
    assert_eq!(sa.m_c, sb.m_c);
}

/// The parameters: keys and symbols, unset = τ, validation naming the field, TOML, the
/// TOML round trip, a case's changes, and the model rule.
#[test]
fn parameters_tau_p_and_tau_d() {
    let mut p = e1();
    assert_eq!((p.tau_p(), p.tau_d()), (0.294, 0.294));
    assert_eq!(p.get("tau_P"), Some(0.294));
    p.tau = 0.2; // unset delays follow τ
    assert_eq!((p.get("τ_P"), p.get("τ_D")), (Some(0.2), Some(0.2)));
    assert_eq!(p.separate_delays(), None);
    p.apply_override("τ_P=0.1").unwrap();
    assert_eq!(p.separate_delays(), Some((0.1, 0.2)));
    let info = wobble::params::param_info("tau_D").unwrap();
    assert_eq!((info.symbol, info.unit), ("τ_D", "s"));
    for (arg, msg) in [
        (
            "tau_P=-0.1",
            "tau_P = -0.1: the position reflex delay must be ≥ 0",
        ),
        ("tau_D=nan", "tau_D = NaN: must be a finite number"),
        ("tau_D=inf", "tau_D = inf: must be a finite number"),
    ] {
        let mut q = e1();
        q.apply_override(arg).unwrap();
        let e = q.validate().unwrap_err().to_string();
        assert_eq!(e, msg);
        assert!(!e.contains('\n'));
    }
    let mut t = Params::default();
    t.apply_toml("tau = 0.3\ntau_D = 0.25\n").unwrap();
    assert_eq!((t.tau_p(), t.tau_d()), (0.3, 0.25));
    let mut back = Params::default();
    back.apply_toml(&t.to_toml()).unwrap();
    assert_eq!(back, t);
    // unset delays are not written, so they still follow tau after a round trip
    assert!(!Params::default().to_toml().contains("tau_P"));
    let case = cases::get("E.1").unwrap();
    let mut c = case.params;
    c.set("tau", 0.5).unwrap();
    assert_eq!(case.changes(&c, true), ["tau = 0.5"]);
    c.set("tau_P", 0.1).unwrap();
    assert_eq!(case.changes(&c, true), ["tau = 0.5", "tau_P = 0.1"]);
}

/// Every analysis of the delayed skater takes separate delays — stability, chart, simulate,
/// design (its margin along the ray τ_P/τ_D, `tests/all/design_separate.rs`), basin
/// (`tests/all/basin_separate.rs`), amplitude (`tests/all/amplitude_controllers.rs`), the
/// noisy runs of ensemble and fall map (`tests/all/noise_two_lags.rs`), hopf
/// (`tests/all/hopf_laws.rs`) and orbits (`tests/all/orbits_separate.rs`); the one-delay
/// (3.4.8) itself refuses them, and damped trucks refuse them in one line.
#[test]
fn every_analysis_of_the_delayed_skater_takes_separate_delays() {
    let p = with_delays(0.1, 0.294);
    let mut taken = 0;
    for a in Analysis::ALL {
        let of_delayed = wobble::capability::support(
            a,
            wobble::capability::Variant::undamped(ModelKind::DelayedPd),
        )
        .is_ok();
        assert_eq!(
            require(a, ModelKind::DelayedPd, &p).is_ok(),
            of_delayed,
            "{a}"
        );
        taken += usize::from(of_delayed);
    }
    assert_eq!(taken, 10, "the delayed skater's analyses");
    let e = wobble::linear::delayed_quasi_polynomial(&p)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("tau_P = 0.1: "), "{e}");
    // damped trucks with separate delays: refused in the capability's one line, naming
    // c_t > 0 and the delays
    let mut damped = p;
    damped.c_t = 1.0;
    let e = stability(ModelKind::DelayedPd, &damped)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "stability: model delayed-pd with c_t > 0 and separate delays τ_P, τ_D: the \
         controller's forms are derived for the undamped board only: c_t must be 0"
    );
    // the unstable count of the (3.4.8)-free path stays an exact count
    let s = stability(ModelKind::DelayedPd, &p).unwrap();
    assert_eq!(s.verdict, Verdict::AsymptoticallyStable);
    let m = two_delays::two_delay_quasi_polynomial(&p).unwrap();
    assert_eq!(m.count_unstable().unwrap(), RootCount::Exact(0));
}

/// The delay-plane chart's crossing curves (`two_delays::plane_curves`, closed form) lie on
/// the boundary of the map's verdicts: every point has a root at iω (|D(iω)| ≤ 1e-9 of the
/// scale of D, evaluated by the two-delay characteristic function of the stability report,
/// not by the crossing code); stepping off a point by ±1e-4 s along the gradient
/// (Re dλ/dτ_P, Re dλ/dτ_D) changes the independent count (argument principle) by exactly
/// +2 (a simple pair crossing); and on a 25 × 25 sweep of E.1 over [0, 0.6]², between
/// every two neighbouring cells of a row (column) the change of the sweep's unstable count
/// is 2·Σ sign(Re dλ/dτ) over the crossings of the curves between them — no count changes
/// where no curve passes, and each curve changes it as its direction says.
#[test]
fn delay_plane_curves_bound_the_map_as_their_direction_says() {
    use wobble::sweep::{sweep, SweepAxis, SweepOptions};
    use wobble_spectrum::Along;
    let p = e1();
    let curves = two_delays::plane_curves(&p, 0.6, 0.6).unwrap();
    assert!(!curves.is_empty());
    let mut on_curve = 0;
    for c in &curves {
        for pt in c.points.iter().step_by(41) {
            let q = with_delays(pt.tau_p, pt.tau_d);
            let m = two_delays::two_delay_quasi_polynomial(&q).unwrap();
            let l = Complex64::new(0.0, pt.omega);
            assert!(m.eval(l).norm() <= 1e-9 * m.scale(l), "{pt:?}");
            if pt.tau_p < 0.01 || pt.tau_d < 0.01 {
                continue;
            }
            let (gx, gy) = (pt.re_dlambda_dtau_p, pt.re_dlambda_dtau_d);
            let n = gx.hypot(gy);
            let count = |s: f64| {
                let q = with_delays(pt.tau_p + s * gx / n, pt.tau_d + s * gy / n);
                two_delays::two_delay_quasi_polynomial(&q)
                    .unwrap()
                    .count_unstable()
                    .unwrap()
                    .unstable()
            };
            let (a, b) = (count(-1e-4), count(1e-4));
            assert_eq!(
                b.zip(a).map(|(b, a)| b as i64 - a as i64),
                Some(2),
                "{pt:?}"
            );
            on_curve += 1;
        }
    }
    assert!(
        on_curve >= 10,
        "only {on_curve} curve points stepped across"
    );

    let n = 25;
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        p,
        SweepAxis::new("tau_P", 0.0, 0.6, n).unwrap(),
        SweepAxis::new("tau_D", 0.0, 0.6, n).unwrap(),
    )
    .unwrap();
    let g = sweep(&spec, &|_, _| {}).unwrap();
    let x = two_delays::crossing(&p).unwrap();
    let (mut changes, mut pairs) = (0, 0);
    for (along, count) in [(Along::Tau1, n - 1), (Along::Tau2, n - 1)] {
        for line in 0..n {
            for k in 0..count {
                let ((i0, j0), (i1, j1)) = match along {
                    Along::Tau1 => ((k, line), (k + 1, line)),
                    Along::Tau2 => ((line, k), (line, k + 1)),
                };
                let (held, a, b) = match along {
                    Along::Tau1 => (spec.y.value(line), spec.x.value(k), spec.x.value(k + 1)),
                    Along::Tau2 => (spec.x.value(line), spec.y.value(k), spec.y.value(k + 1)),
                };
                let (Some(c0), Some(c1)) = (g.cell(i0, j0).unstable, g.cell(i1, j1).unstable)
                else {
                    continue;
                };
                let pts = x.crossings_on_line(along, held, a, b).unwrap();
                let predicted: i64 = pts
                    .iter()
                    .map(|pt| {
                        let (dp, dd) = x.direction(pt);
                        let r = if along == Along::Tau1 { dp } else { dd };
                        2 * r.signum() as i64
                    })
                    .sum();
                assert_eq!(
                    c1 as i64 - c0 as i64,
                    predicted,
                    "{along:?} held {held}: ({a}, {b}] crossings {pts:?}"
                );
                pairs += 1;
                changes += usize::from(predicted != 0);
            }
        }
    }
    assert_eq!(pairs, 2 * n * (n - 1), "every cell decided");
    // the boundary runs from (0, 0.33) over to (0.43, 0): it crosses about 14 rows and 18
    // columns of the grid (36 pairs on this grid)
    assert!(changes >= 30, "only {changes} boundary pairs");
}

/// The delay margin along each delay (from the crossing curves) at E.1 with τ_P = 0.1,
/// τ_D = 0.294: the count just before the crossing is the report's own count, just after
/// it differs by 2·sign(Re dλ/dτ); and the margin equals the first change of the
/// stability report's count found by stepping the delay by 5 ms and bisecting the step to
/// 1e-8 s (independent of the curves), to 1e-6 s. The JSON of the report carries both
/// margins; at τ_P = τ_D = τ (one delay) they are there too, and an unset gain leaves its
/// margin absent with the reason.
#[test]
fn delay_margins_along_each_delay_match_the_count_bisected() {
    for (tp, td) in [(0.1, 0.294), (0.294, 0.294), (0.3, 0.05)] {
        let p = with_delays(tp, td);
        let s = stability(ModelKind::DelayedPd, &p).unwrap();
        assert_eq!(s.delay_margins.len(), 2);
        for m in &s.delay_margins {
            let c = m.crossing.expect("a crossing");
            let margin = *m.margin.as_ref().unwrap();
            assert!(margin > 0.0);
            assert_eq!(
                c.count_before, s.unstable_root_count,
                "({tp}, {td}) {}",
                m.delay
            );
            let (a, b) = (
                c.count_before.unwrap() as i64,
                c.count_after.unwrap() as i64,
            );
            assert_eq!(b - a, 2 * c.re_dlambda.signum() as i64);
            let count_at = |t: f64| {
                let q = if m.delay == "tau_P" {
                    with_delays(t, td)
                } else {
                    with_delays(tp, t)
                };
                stability(ModelKind::DelayedPd, &q)
                    .unwrap()
                    .unstable_root_count
            };
            let start = if m.delay == "tau_P" { tp } else { td };
            let n0 = count_at(start);
            let mut hi = start;
            while count_at(hi) == n0 {
                hi += 0.005;
                assert!(hi < 3.0, "no change along {}", m.delay);
            }
            let mut lo = hi - 0.005;
            while hi - lo > 1e-8 {
                let mid = 0.5 * (lo + hi);
                if count_at(mid) == n0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            assert!(
                (lo - start - margin).abs() <= 1e-6,
                "({tp}, {td}) along {}: bisected {} vs crossing curves {margin}",
                m.delay,
                lo - start
            );
        }
        let js = wobble::report_json::stability_json(&s, None);
        let want = s.delay_margins[1].margin.clone().unwrap();
        assert_eq!(js["delay_margins"]["tau_D"]["margin"].as_f64(), Some(want));
        assert_eq!(js["delay_margins"]["tau_D"]["held"], "tau_P");
    }
    let mut p = with_delays(0.1, 0.294);
    p.D = 0.0;
    let s = stability(ModelKind::DelayedPd, &p).unwrap();
    let e = s.delay_margins[1].margin.clone().unwrap_err().to_string();
    assert!(e.starts_with("D = 0: "), "{e}");
}

/// The number right after `prefix` in `doc`, and half its last printed digit (the doc's
/// own rounding).
fn doc_number(doc: &str, prefix: &str) -> (f64, f64) {
    let at = doc
        .find(prefix)
        .unwrap_or_else(|| panic!("docs/controllers.md no longer says `{prefix}`"))
        + prefix.len();
    let text: String = doc[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let text = text.trim_end_matches('.');
    let value: f64 = text
        .parse()
        .unwrap_or_else(|_| panic!("`{prefix}` is followed by `{text}`, no number"));
    let decimals = text.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    (value, 0.5 * 10f64.powi(-decimals))
}

/// docs/controllers.md's key numbers, re-derived: the critical τ_D at τ_P = 0, 0.13 and
/// 0.294 s (the delay margin along τ_D from τ_D = 0, the doc's table), the one-delay
/// margin of E.1 (D-subdivision of (3.4.8)), and the best delay margin of `wobble design` at
/// 2 m/s for s_t = 50 and 400 N m — each equal to the doc's printed value within its last
/// digit.
#[test]
fn docs_controllers_numbers_are_what_wobble_computes() {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/controllers.md"
    ))
    .unwrap();
    let close = |what: &str, ours: f64, (doc, half): (f64, f64)| {
        assert!(
            (ours - doc).abs() <= half + 1e-12,
            "{what}: wobble {ours}, docs/controllers.md {doc}"
        );
    };
    for tp in ["0", "0.13", "0.294"] {
        let s = stability(ModelKind::DelayedPd, &with_delays(tp.parse().unwrap(), 0.0)).unwrap();
        let m = s.delay_margins[1].margin.clone().unwrap();
        close(
            &format!("critical τ_D at τ_P = {tp}"),
            m,
            doc_number(&doc, &format!("| {tp} | ")),
        );
    }
    let s = stability(ModelKind::DelayedPd, &e1()).unwrap();
    let one = s.critical.iter().find(|c| c.key == "delay_margin").unwrap();
    close(
        "one-delay margin",
        one.value.clone().unwrap(),
        doc_number(&doc, "E.1 loses stability at τ = "),
    );
    for (st, prefix) in [
        (50.0, "| 50 | 12.24 | 0.4396 | "),
        (400.0, "| 400 | 15.48 | 0.4349 | "),
    ] {
        let p = Params {
            V: 2.0,
            s_t: st,
            ..Params::default()
        };
        let d = wobble::design::design_at(&p, &wobble::design::SearchOptions::default()).unwrap();
        close(
            &format!("best margin at s_t = {st}"),
            d.delay_margin,
            doc_number(&doc, prefix),
        );
        let r = d.r;
        let (rdoc, half) = doc_number(&doc, &format!("| {st} | "));
        assert!(
            (r - rdoc).abs() <= half + 1e-12,
            "r at s_t = {st}: {r} vs {rdoc}"
        );
    }
}
