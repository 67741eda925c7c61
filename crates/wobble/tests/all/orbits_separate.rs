//! Periodic orbits of the PD skater with separate reflex delays τ_P ≠ τ_D (issue 27): the
//! Fourier collocation with the p terms lagged by τ_P and the d terms by τ_D, and the
//! Floquet multipliers by collocation of the two-lag variational equation — against the
//! several-delay neutral solver (the orbit is a solution; a plain simulation settles on
//! it), the Hopf normal form (the radial multiplier e^{−2 Re λ T} near the Hopf point) and
//! the one-delay orbit as the delays merge.

use wobble::orbits::{
    orbit_from_simulation, orbit_near_hopf, skater_normal_forms, ContinuationParameter,
    OrbitOptions,
};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::{cases, ModelKind, Params};

/// E.4 (τ = τ_D = 0.294 s) with τ_P = `tp` and P = `p`.
fn e4(tp: f64, p: f64) -> Params {
    let mut q = cases::get("E.4").unwrap().params;
    q.set("tau_P", tp).unwrap();
    q.P = p;
    q
}

/// At P = 60 N m (τ_P = 0.1 s) the straight run is unstable (the Hopf point is 50.88 N m,
/// tests/all/hopf_laws.rs) and a plain simulation from a small push settles on a wobble:
/// the collocated orbit is that wobble (amplitude and period against the simulation's last
/// 10 s at rtol 1e-10, to 1e-6 relative), integrating the neutral equation from the
/// orbit's own history stays on it (< 1e-8 per period, as for one delay in
/// tests/all/orbits.rs), and its multipliers say stable with the trivial one at 1.
#[test]
fn two_delay_orbit_is_the_simulated_wobble() {
    let p = e4(0.1, 60.0);
    let o = orbit_from_simulation(&p, 60.0, &OrbitOptions::default()).unwrap();
    let t_end = 150.0;
    let opts = SimOptions::default().t_end(t_end).rtol(1e-10).atol(1e-13);
    let sim = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
    assert_eq!(sim.t_final(), t_end);
    let n = 20_000;
    let mut x = [0.0; 5];
    let (mut amp, mut ups) = (0.0f64, Vec::new());
    let mut prev: Option<(f64, f64)> = None;
    for j in 0..=n {
        let t = t_end - 10.0 + 10.0 * j as f64 / n as f64;
        sim.solution.eval(t, &mut x).unwrap();
        amp = amp.max(x[1].abs());
        if let Some((t0, f0)) = prev {
            if f0 < 0.0 && x[1] >= 0.0 {
                ups.push(t0 + (t - t0) * (-f0) / (x[1] - f0));
            }
        }
        prev = Some((t, x[1]));
    }
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    println!(
        "orbit: A = {:.8}, T = {:.8}; simulation: A = {amp:.8}, T = {period:.8}",
        o.amplitude, o.period
    );
    // 0.5 ms samples of a 1.26 s wobble miss its peak by < 2e-6 relative
    assert!(
        (o.amplitude - amp).abs() < 3e-6 * amp,
        "{} vs {amp}",
        o.amplitude
    );
    assert!(
        (o.period - period).abs() < 1e-6 * period,
        "{} vs {period}",
        o.period
    );
    let dev = o.deviation_by_simulation(6).unwrap();
    println!("max |Δφ| per period: {dev:?}");
    assert!(dev.iter().all(|d| *d < 1e-8), "{dev:?}");
    let f = o.floquet(&OrbitOptions::default()).unwrap();
    assert!(f.trivial_error < 1e-6, "{:?}", f.trivial);
    assert!(
        f.stable && f.max_nontrivial < 1.0,
        "{:?}",
        &f.multipliers[..4]
    );
}

/// Near a supercritical Hopf point the orbit's radial Floquet multiplier is
/// e^{−2 Re λ(μ) T} (ṙ = r(Re λ + Re c₁ r²) linearised about r² = −Re λ/Re c₁) with
/// Re λ = Re λ′ Δμ from the Hopf normal form: the two-delay monodromy's largest
/// non-trivial multiplier agrees with it to O(Δμ): 1 − μ to 0.3 % at ΔP = 0.27 N m
/// (A ≈ 0.02 rad), 0.08 % at A ≈ 0.01 rad (observed; ≤ 1 % and a fall by ≥ 2.5× asked).
#[test]
fn two_delay_radial_multiplier_is_the_normal_forms() {
    let base = e4(0.1, 50.0);
    let h = skater_normal_forms(&base, ContinuationParameter::P, 45.0, 65.0, 41)
        .unwrap()
        .remove(0);
    let hopf = wobble::orbits::HopfPoint {
        param: ContinuationParameter::P,
        value: h.value,
        omega: h.omega,
        period: h.period,
        crossing_speed: h.crossing_speed,
        d_tilde: h.d_tilde,
    };
    let mut errs = Vec::new();
    for a in [0.02, 0.01] {
        let (o, value) = orbit_near_hopf(&base, &hopf, a, &OrbitOptions::default()).unwrap();
        let f = o.floquet(&OrbitOptions::default()).unwrap();
        let predicted = (-2.0 * h.crossing_speed * (value - h.value) * o.period).exp();
        let err = (f.max_nontrivial - predicted).abs() / (1.0 - predicted);
        println!(
            "A = {a}: P = {value:.6}, |μ| = {:.8}, e^(−2 Re λ T) = {predicted:.8}, error relative to 1 − μ: {err:.3e}",
            f.max_nontrivial
        );
        errs.push(err);
    }
    assert!(errs[0] < 0.01, "{errs:?}");
    assert!(errs[1] < 0.4 * errs[0], "{errs:?}");
}

/// As τ_P → τ_D the orbit at P = 60 N m tends to the one-delay orbit (the one-delay
/// collocation and monodromy, a different code path): amplitude, period and the largest
/// non-trivial multiplier differ in proportion to τ_D − τ_P (≈ ×0.1 per decade).
#[test]
fn two_delay_orbit_tends_to_the_one_delay_orbit() {
    let tau = cases::get("E.4").unwrap().params.tau;
    let mut one = cases::get("E.4").unwrap().params;
    one.P = 60.0;
    let r = orbit_from_simulation(&one, 60.0, &OrbitOptions::default()).unwrap();
    let rf = r.floquet(&OrbitOptions::default()).unwrap();
    let mut diffs = Vec::new();
    for eps in [1e-3, 1e-4, 1e-5] {
        let p = e4(tau - eps, 60.0);
        let o = orbit_from_simulation(&p, 60.0, &OrbitOptions::default()).unwrap();
        let f = o.floquet(&OrbitOptions::default()).unwrap();
        let d = [
            (o.amplitude - r.amplitude).abs(),
            (o.period - r.period).abs(),
            (f.max_nontrivial - rf.max_nontrivial).abs(),
        ];
        println!("τ_D − τ_P = {eps:e}: |Δ| of (A, T, |μ|) {d:?}");
        diffs.push(d);
    }
    for k in 0..3 {
        for w in diffs.windows(2) {
            assert!((0.05..0.2).contains(&(w[1][k] / w[0][k])), "{k}: {diffs:?}");
        }
    }
}
