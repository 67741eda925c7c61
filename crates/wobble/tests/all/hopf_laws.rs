//! The Hopf normal form of the PD skater's other linear laws (issue 27): separate reflex
//! delays τ_P ≠ τ_D and a distributed delay (gamma kernel, uniform window). Each against
//! the one-delay normal form in the limit where the law tends to it (τ_P → τ_D, n → ∞,
//! w → 0: a different root finder and a different A(λ), with the observed rate), and
//! against simulations of the nonlinear skater with that law (the several-delay neutral
//! solver; the gamma kernel's ODE): a supercritical point's steady wobble has the law's
//! amplitude, a subcritical point's unstable wobble separates decaying from growing pushes.

use wobble::capability::{require, Analysis};
use wobble::linear::stability;
use wobble::orbits::{skater_normal_form_here, skater_normal_forms, ContinuationParameter};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::{cases, ModelKind, Params};

/// E.4 (τ = 0.294 s) with τ_P = `tp` (τ_D = τ).
fn e4_with_tau_p(tp: f64) -> Params {
    let mut p = cases::get("E.4").unwrap().params;
    p.set("tau_P", tp).unwrap();
    p
}

/// As τ_P → τ_D the two-delay Hopf point and ℓ₁ tend to the one-delay ones (E.4's Hopf
/// point in P over 45–65 N m, (3.4.8) and its own root finder): the differences shrink in
/// proportion to τ_D − τ_P (the data are smooth in the delays), observed ratio ≈ 10 per
/// decade, and at τ_D − τ_P = 1e-6 s they are below 1e-5 relative.
#[test]
fn two_delay_normal_form_tends_to_the_one_delay_one() {
    let one = cases::get("E.4").unwrap().params;
    let tau = one.tau;
    let reference = skater_normal_forms(&one, ContinuationParameter::P, 45.0, 65.0, 41).unwrap();
    assert_eq!(reference.len(), 1);
    let r = &reference[0];
    let mut diffs = Vec::new();
    for eps in [1e-3, 1e-4, 1e-5, 1e-6] {
        let p = e4_with_tau_p(tau - eps);
        assert!(p.separate_delays().is_some());
        let nf = skater_normal_forms(&p, ContinuationParameter::P, 45.0, 65.0, 41).unwrap();
        assert_eq!(nf.len(), 1, "τ_D − τ_P = {eps}");
        let n = &nf[0];
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let d = [
            rel(n.value, r.value),
            rel(n.omega, r.omega),
            rel(n.lyapunov_coefficient, r.lyapunov_coefficient),
            rel(n.crossing_speed, r.crossing_speed),
        ];
        println!("τ_D − τ_P = {eps:e}: relative differences (P_H, ω, ℓ₁, Re λ′) {d:?}");
        diffs.push(d);
    }
    for k in 0..4 {
        // first order in the delay difference: ×0.1 per decade (0.05–0.2 asked) while the
        // difference is above the root finders' 1e-9 floor
        for w in diffs.windows(2).take(2) {
            let ratio = w[1][k] / w[0][k];
            assert!((0.05..0.2).contains(&ratio), "quantity {k}: {diffs:?}");
        }
        assert!(diffs[3][k] < 1e-5, "quantity {k}: {diffs:?}");
    }
}

/// Max |φ| of the last `periods` periods of a run to `t_end` (samples every ≈ 2 ms).
fn steady_amplitude(p: &Params, t_end: f64, period: f64, periods: f64) -> f64 {
    let opts = SimOptions::default().t_end(t_end).rtol(1e-9).atol(1e-12);
    let sim = simulate(ModelKind::DelayedPd, p, &opts, HistoryKind::StraightLine).unwrap();
    assert_eq!(sim.t_final(), t_end, "the run ended early");
    let smp = sim.sample((t_end / 2e-3) as usize + 1).unwrap();
    let from = t_end - periods * period;
    smp.t
        .iter()
        .zip(&smp.phi)
        .filter(|(t, _)| **t >= from)
        .map(|(_, f)| f.abs())
        .fold(0.0, f64::max)
}

/// E.4 with τ_P = 0.1 s has a supercritical Hopf point in P (ℓ₁ < 0): past it the straight
/// run is unstable (the stability report's count: 2) and a stable wobble of amplitude
/// A ≈ √((P − P_H)/κ) grows out of a small push. The nonlinear two-delay skater is
/// simulated (rtol 1e-9) from φ(0) = 0.9 A for long enough that the approach to the
/// orbit, at the rate 2 Re λ = 2 Re λ′ (P − P_H), has shrunk by e^{−8}; its steady max |φ|
/// agrees with the law to O(A²) (G is odd: the law's relative error is O(Δμ)): below 2 %
/// at A = 0.04 rad and four times smaller (3–5×) at A = 0.02 rad.
#[test]
fn amplitude_law_matches_the_simulated_two_delay_wobble() {
    let base = e4_with_tau_p(0.1);
    require(Analysis::Hopf, ModelKind::DelayedPd, &base).unwrap();
    let nf = skater_normal_forms(&base, ContinuationParameter::P, 45.0, 65.0, 41).unwrap();
    assert_eq!(nf.len(), 1);
    let h = &nf[0];
    assert!(h.lyapunov_coefficient < 0.0, "{h:?}");
    assert!(h.crossing_speed > 0.0 && h.kappa > 0.0, "{h:?}");
    // the crossing itself: the rightmost pair of the two-delay stability report is on
    // the axis at P_H (|Re λ| ≤ 1e-8 1/s, Im λ = ω)
    let mut at = base;
    at.P = h.value;
    let s = stability(ModelKind::DelayedPd, &at).unwrap();
    let z = s.rightmost_roots[0];
    assert!(z.re.abs() < 1e-8, "{z:?}");
    assert!(
        (z.im.abs() - h.omega).abs() < 1e-8 * h.omega,
        "{z:?} vs ω = {}",
        h.omega
    );
    // and the normal form at that point (skater_normal_form_here) is the scan's
    let here = skater_normal_form_here(&at, ContinuationParameter::P).unwrap();
    assert!((here.lyapunov_coefficient / h.lyapunov_coefficient - 1.0).abs() < 1e-6);

    let mut errs = Vec::new();
    for a in [0.04, 0.02] {
        let mut p = base;
        p.P = h.value + h.kappa * a * a;
        let pred = h.predicted_amplitude(p.P).unwrap();
        assert!((pred - a).abs() < 1e-12);
        let rate = 2.0 * h.crossing_speed * (p.P - h.value);
        p.initial.phi = 0.9 * a;
        let t_end = (8.0 / rate).ceil();
        let sim = steady_amplitude(&p, t_end, h.period, 3.0);
        let err = (sim - pred).abs() / pred;
        println!("A = {a}: P = {:.6} N m, t_end = {t_end} s, simulated {sim:.6e}, predicted {pred:.6e}, relative error {err:.3e}", p.P);
        errs.push(err);
    }
    assert!(errs[0] < 0.02, "{errs:?}");
    assert!((3.0..5.0).contains(&(errs[0] / errs[1])), "{errs:?}");
}

/// docs/controllers.md's table of E.4's Hopf point in P for several τ_P holds what wobble
/// computes (to the digits printed).
#[test]
fn docs_controllers_hopf_table_is_what_wobble_computes() {
    let doc = include_str!("../../../../docs/controllers.md");
    let rows: Vec<Vec<f64>> = doc
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("| 0."))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| {
                    let c = c.trim().replace('−', "-");
                    c.split_whitespace().next().unwrap().parse::<f64>().unwrap()
                })
                .collect()
        })
        .filter(|r: &Vec<f64>| r.len() == 5)
        .collect();
    assert_eq!(rows.len(), 5, "the table's rows");
    for r in rows {
        let one = cases::get("E.4").unwrap().params;
        let p = if r[0] == one.tau {
            one
        } else {
            e4_with_tau_p(r[0])
        };
        let nf = skater_normal_forms(&p, ContinuationParameter::P, 20.0, 120.0, 101).unwrap();
        assert_eq!(nf.len(), 1, "τ_P = {}", r[0]);
        let h = &nf[0];
        let close = |a: f64, b: f64, digits: f64| (a - b).abs() <= 0.5 * digits + 1e-12;
        assert!(
            close(h.value, r[1], 1e-3),
            "τ_P = {}: P_H {}",
            r[0],
            h.value
        );
        assert!(close(h.omega, r[2], 1e-3), "τ_P = {}: ω {}", r[0], h.omega);
        assert!(
            close(h.lyapunov_coefficient, r[3], 1e-2),
            "τ_P = {}: ℓ₁ {}",
            r[0],
            h.lyapunov_coefficient
        );
        assert!(close(h.kappa, r[4], 1e-1), "τ_P = {}: κ {}", r[0], h.kappa);
    }
}

/// E.4 with a gamma kernel of order `n` (mean τ = 0.294 s).
fn e4_gamma(n: u32) -> Params {
    let mut p = cases::get("E.4").unwrap().params;
    p.apply_overrides(&["kernel=gamma", &format!("kernel_order={n}")])
        .unwrap();
    p
}

/// The Hopf point in P over 20–120 N m (one there for every law below).
fn hopf_in_p(p: &Params) -> wobble::orbits::HopfNormalForm {
    let nf = skater_normal_forms(p, ContinuationParameter::P, 20.0, 120.0, 101).unwrap();
    assert_eq!(nf.len(), 1, "{nf:?}");
    nf.into_iter().next().unwrap()
}

/// A gamma kernel of order n tends to the fixed delay of the same mean as n → ∞ (its
/// variance τ²/n → 0): the Hopf point, ω and ℓ₁ tend to the one-delay ones at the rate
/// 1/n (observed ratio ≈ 2 per doubling of n, 1.7–2.3 asked); a uniform window of width
/// w → 0 likewise at the rate w² (its variance w²/12: ratio ≈ 4 per halving, 3.5–4.5).
#[test]
fn kernels_tend_to_the_fixed_delay_normal_form() {
    let r = hopf_in_p(&cases::get("E.4").unwrap().params);
    let diffs = |p: &Params| {
        let h = hopf_in_p(p);
        [
            (h.value - r.value).abs(),
            (h.omega - r.omega).abs(),
            (h.lyapunov_coefficient - r.lyapunov_coefficient).abs(),
        ]
    };
    let gamma: Vec<[f64; 3]> = [16, 32, 64].map(|n| diffs(&e4_gamma(n))).to_vec();
    let window: Vec<[f64; 3]> = [0.1, 0.05, 0.025]
        .map(|w| {
            let mut p = cases::get("E.4").unwrap().params;
            p.apply_overrides(&["kernel=window", &format!("window={w}")])
                .unwrap();
            diffs(&p)
        })
        .to_vec();
    println!("gamma n = 16, 32, 64: |Δ| of (P_H, ω, ℓ₁) {gamma:?}");
    println!("window w = 0.1, 0.05, 0.025 s: |Δ| of (P_H, ω, ℓ₁) {window:?}");
    for k in 0..3 {
        for w in gamma.windows(2) {
            assert!(
                (1.7..2.3).contains(&(w[0][k] / w[1][k])),
                "gamma, {k}: {gamma:?}"
            );
        }
        for w in window.windows(2) {
            assert!(
                (3.5..4.5).contains(&(w[0][k] / w[1][k])),
                "window, {k}: {window:?}"
            );
        }
    }
}

/// Max |φ| over [t0, t0 + span] of a simulation of `p` to `t_end` (samples every 5 ms).
fn peak(sim: &wobble::simulate::Simulation, t0: f64, span: f64) -> f64 {
    let n = (sim.t_final() / 5e-3) as usize + 1;
    let smp = sim.sample(n).unwrap();
    smp.t
        .iter()
        .zip(&smp.phi)
        .filter(|(t, _)| **t >= t0 && **t <= t0 + span)
        .map(|(_, f)| f.abs())
        .fold(0.0, f64::max)
}

/// With a gamma kernel of order 1 (an exponential kernel: the skater is an ODE with one
/// extra state) E.4's Hopf point in P is subcritical (ℓ₁ > 0): below P_H the straight run
/// is linearly stable, but an unstable wobble of amplitude A ≈ √((P_H − P)/|κ|) surrounds
/// it — a hard loss of stability. At P = P_H − |κ| A² for A = 0.1 rad, simulations of the
/// nonlinear skater (rtol 1e-9, to 1500 s) from two pushes whose amplitudes after the fast
/// transient (one period from t = 20 s) are within 20 % below and above A: the smaller
/// decays (to less than half), the larger grows (here to a fall), so the unstable wobble
/// lies between them, where the law puts it (observed: 0.087 decays, 0.113 falls; the
/// threshold lies between 0.093 and 0.106). Order 4 is supercritical (ℓ₁ < 0).
#[test]
fn an_exponential_kernel_makes_the_loss_of_stability_hard() {
    let p1 = e4_gamma(1);
    let h = hopf_in_p(&p1);
    println!("n = 1: {h:?}");
    assert!(h.lyapunov_coefficient > 0.0 && h.kappa < 0.0, "{h:?}");
    assert!(hopf_in_p(&e4_gamma(4)).lyapunov_coefficient < 0.0);
    let a = 0.1;
    let mut p = p1;
    p.P = h.value + h.kappa * a * a;
    let s = stability(ModelKind::DelayedPd, &p).unwrap();
    assert!(s.verdict.is_stable(), "{:?}", s.verdict);
    let t_end = 1500.0;
    let run = |phi0: f64| {
        let mut q = p;
        q.initial.phi = phi0;
        let opts = SimOptions::default().t_end(t_end).rtol(1e-9).atol(1e-12);
        let sim = simulate(ModelKind::DelayedPd, &q, &opts, HistoryKind::StraightLine).unwrap();
        let start = peak(&sim, 20.0, h.period);
        let end = peak(&sim, sim.t_final() - h.period, h.period);
        println!(
            "φ(0) = {phi0}: max|φ| {start:.5} after the transient, {end:.5} at t = {} s",
            sim.t_final()
        );
        (start, end, sim.t_final())
    };
    // the transient amplifies a push φ(0) by ≈ 1.7–1.9 (the other states start at 0)
    let (lo0, lo1, lo_t) = run(0.45 * a);
    let (hi0, hi1, hi_t) = run(0.65 * a);
    assert!(
        lo1 < 0.5 * lo0 && lo_t == t_end,
        "the small push decays: {lo0} → {lo1}"
    );
    assert!(
        hi1 > 2.0 * hi0,
        "the large push grows: {hi0} → {hi1} (at t = {hi_t} s)"
    );
    assert!(
        0.8 * a < lo0 && lo0 < a && a < hi0 && hi0 < 1.2 * a,
        "the law's A = {a} between {lo0} and {hi0}, both within 20 %"
    );
}

/// docs/controllers-distributed.md's table of E.4's Hopf point in P for each kernel holds
/// what wobble computes (to the digits printed).
#[test]
fn docs_kernel_hopf_table_is_what_wobble_computes() {
    let doc = include_str!("../../../../docs/controllers-distributed.md");
    // the table of the section "The Hopf normal form with a distributed delay" (the
    // design section's table has rows of the same names)
    let start = doc
        .find("## The Hopf normal form with a distributed delay")
        .expect("the section");
    let section = &doc[start..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |e| e + 3)];
    let mut rows = 0;
    for line in section.lines().filter(|l| {
        ["| gamma n = ", "| fixed |", "| window w = "]
            .iter()
            .any(|k| l.starts_with(k))
    }) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let mut p = cases::get("E.4").unwrap().params;
        if let Some(n) = cells[0].strip_prefix("gamma n = ") {
            p = e4_gamma(n.parse().unwrap());
        } else if let Some(w) = cells[0].strip_prefix("window w = ") {
            p.apply_overrides(&["kernel=window", &format!("window={w}")])
                .unwrap();
        }
        let num = |k: usize| cells[k].replace('−', "-").parse::<f64>().unwrap();
        let h = hopf_in_p(&p);
        let close = |a: f64, b: f64, digits: f64| (a - b).abs() <= 0.5 * digits + 1e-12;
        assert!(close(h.value, num(1), 1e-3), "{line}: P_H {}", h.value);
        assert!(close(h.omega, num(2), 1e-3), "{line}: ω {}", h.omega);
        assert!(
            close(h.lyapunov_coefficient, num(3), 1e-3),
            "{line}: ℓ₁ {}",
            h.lyapunov_coefficient
        );
        assert!(close(h.kappa, num(4), 1e-2), "{line}: κ {}", h.kappa);
        let hard = h.lyapunov_coefficient > 0.0;
        assert_eq!(cells[5].starts_with("hard"), hard, "{line}");
        rows += 1;
    }
    assert_eq!(rows, 8, "the table's rows");
}

/// The library's normal form refuses what the capability table's hopf row refuses — torque
/// limits (G would not be the unlimited law's) — in the table's one line, also when called
/// directly rather than through a face.
#[test]
fn the_normal_form_refuses_limits_in_the_tables_words() {
    let mut p = cases::get("E.4").unwrap().params;
    p.M_max = Some(30.0);
    let e = skater_normal_forms(&p, ContinuationParameter::P, 45.0, 65.0, 41)
        .unwrap_err()
        .to_string();
    let want = require(Analysis::Hopf, ModelKind::DelayedPd, &p)
        .unwrap_err()
        .to_string();
    assert!(e.contains(&want), "{e}");
    assert!(
        want.starts_with("hopf: model delayed-pd with torque limits: "),
        "{want}"
    );
}
