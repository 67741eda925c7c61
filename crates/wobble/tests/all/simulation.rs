//! Simulation of every thesis case against its linear verdict, conservation laws, and the
//! growth rate of the rightmost characteristic root.

use wobble::cases;
use wobble::linear::{stability, Verdict};
use wobble::simulate::{simulate, Ending, HistoryKind, SimError, SimOptions};
use wobble::{ModelKind, Params};

fn run(p: &Params, kind: ModelKind, t_end: f64, rtol: f64) -> wobble::simulate::Simulation {
    let opts = SimOptions::default()
        .t_end(t_end)
        .rtol(rtol)
        .atol(rtol * 1e-2);
    simulate(kind, p, &opts, HistoryKind::StraightLine).unwrap()
}

/// Sign changes of φ after the first tenth of the run.
fn zero_crossings(phi: &[f64]) -> usize {
    let start = phi.len() / 10;
    phi[start..]
        .windows(2)
        .filter(|w| w[0] * w[1] < 0.0)
        .count()
}

/// (A.0.1): the total energy of the conservative self-balancing board is conserved to
/// < 1e-8 at tight tolerance (it is an exact integral of (2.1.38), see tests/all/energy.rs).
#[test]
fn energy_error_of_the_self_balancing_board() {
    for name in ["A.1", "A.3"] {
        let c = cases::get(name).unwrap();
        let s = run(&c.params, c.model, 60.0, 1e-11);
        let e = s.max_energy_error().unwrap();
        assert!(e < 1e-8, "{name}: max |E_err| = {e:e}");
    }
}

/// c₂ of (2.2.18) is conserved by the constant-speed board when a = 0.
#[test]
fn conserved_quantity_with_a_zero() {
    let mut p = cases::get("C.1").unwrap().params;
    p.a = 0.0;
    let s = run(&p, ModelKind::ConstantSpeed, 60.0, 1e-11);
    let e = s.max_c2_error().unwrap();
    assert!(e < 1e-8, "max c₂ drift {e:e}");
    // and with a ≠ 0 it is not (dc₂/dt = −α_V θ_a cos²φ σ² < 0)
    let s = run(
        &cases::get("C.1").unwrap().params,
        ModelKind::ConstantSpeed,
        60.0,
        1e-11,
    );
    assert!(s.max_c2_error().unwrap() > 1e-4);
}

/// Every thesis case's simulated outcome against the linear verdict: decay when stable,
/// monotone departure when statically unstable, growing oscillation when dynamically
/// unstable.
#[test]
fn every_case_behaves_as_its_linear_verdict() {
    for c in cases::all() {
        if c.name == "table-3.2" || c.name == "A.4" || c.name == "C.4" || c.name == "E.2" {
            continue; // no perturbation, chart parameters, or nonlinear: tested below
        }
        let v = stability(c.model, &c.params).unwrap().verdict;
        let s = run(&c.params, c.model, 60.0, 1e-10);
        let smp = s.sample(6001).unwrap();
        let n = smp.phi.len();
        let peak = smp.phi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let tail = smp.phi[n - n / 10..]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        match v {
            Verdict::AsymptoticallyStable | Verdict::MarginallyStable => {
                assert_eq!(s.ending, Ending::Completed, "{}", c.name);
                assert!(
                    tail < 0.05 * peak,
                    "{}: did not decay ({tail} vs {peak})",
                    c.name
                );
            }
            Verdict::StaticallyUnstable => {
                // departs to a fall, a singularity, or an outer equilibrium, without oscillating
                let singular = matches!(s.ending, Ending::Singular { .. });
                assert!(
                    peak > 0.3 || singular,
                    "{}: no departure, peak {peak}",
                    c.name
                );
                assert!(zero_crossings(&smp.phi) <= 1, "{}: oscillates", c.name);
            }
            Verdict::DynamicallyUnstable => {
                assert!(zero_crossings(&smp.phi) >= 4, "{}: no oscillation", c.name);
                // the envelope grows: the first swing is smaller than the largest
                let first = smp.phi[..n / 100]
                    .iter()
                    .fold(0.0f64, |m, x| m.max(x.abs()));
                assert!(
                    peak > 2.0 * first,
                    "{}: no growth ({first} → {peak})",
                    c.name
                );
            }
            Verdict::EssentiallyUnstable => unreachable!(),
        }
    }
}

/// E.2: linearly stable (P just above P_SN). The thesis's figure is the pointwise solution
/// of the neutral equation, which falls after the printed push σ(0) = 0.1 (at t ≈ 37.8 s);
/// the physical one (Hale's, the default; `tests/all/solution_concept.rs`) decays, and so does
/// a smaller push.
#[test]
fn case_e2_is_linearly_stable_and_falls_only_in_the_pointwise_solution() {
    let c = cases::get("E.2").unwrap();
    assert_eq!(
        stability(c.model, &c.params).unwrap().verdict,
        Verdict::AsymptoticallyStable
    );
    let pointwise = simulate(
        c.model,
        &c.params,
        &SimOptions::default()
            .t_end(60.0)
            .rtol(1e-10)
            .atol(1e-12)
            .solution(wobble_ode::SolutionConcept::Pointwise),
        HistoryKind::StraightLine,
    )
    .unwrap();
    // the thesis's Fig. E.2 (NDSolve): the fall at t = 37.82 s
    assert!(
        matches!(pointwise.ending, Ending::Fell { t } if (t - 37.82).abs() < 0.01),
        "{:?}",
        pointwise.ending
    );
    let s = run(&c.params, c.model, 200.0, 1e-10);
    assert_eq!(s.ending, Ending::Completed);
    let x = s.state(200.0).unwrap();
    // measured φ(200) = 4.0e-6 rad: the slow real root −0.052 1/s
    assert!(x[1].abs() < 1e-4, "φ(200) = {}", x[1]);
    let mut p = c.params;
    p.initial.sigma = 0.02;
    let s = run(&p, c.model, 120.0, 1e-10);
    let x = s.state(120.0).unwrap();
    assert!(x[1].abs() < 1e-3, "φ(120) = {}", x[1]);
}

/// A.4 and C.4 start on the equilibrium: only the heading differs, and the board rolls
/// straight along it.
#[test]
fn large_perturbation_cases_start_on_the_equilibrium() {
    for name in ["A.4", "C.4"] {
        let c = cases::get(name).unwrap();
        let s = run(&c.params, c.model, 10.0, 1e-10);
        let smp = s.sample(101).unwrap();
        assert!(smp.phi.iter().all(|&x| x == 0.0));
        let psi = std::f64::consts::FRAC_PI_3;
        assert!(smp.psi.iter().all(|&x| (x - psi).abs() < 1e-15));
        let k = smp.t.len() - 1;
        assert!(
            (smp.y[k] / smp.x[k] - psi.tan()).abs() < 1e-9,
            "straight along ψ(0)"
        );
    }
}

/// The decay or growth rate of a small perturbation equals Re λ of the rightmost root,
/// for the delayed skater (E.1 stable, E.4 unstable) and the PD skater (D.3).
#[test]
fn small_perturbations_grow_at_the_rightmost_root_rate() {
    for name in ["E.1", "E.4", "C.1", "C.2"] {
        let c = cases::get(name).unwrap();
        let lam = stability(c.model, &c.params).unwrap().rightmost_roots[0];
        let mut p = c.params;
        // small: the nonlinear terms are O(φ²) relative; growing cases start smaller
        p.initial.sigma = if lam.re > 0.0 { 1e-8 } else { 1e-4 };
        let opts = SimOptions::default().t_end(45.0).rtol(1e-12).atol(1e-24);
        let s = simulate(c.model, &p, &opts, HistoryKind::StraightLine).unwrap();
        // envelope max|φ| over one period-long window at two times
        let period = 2.0 * std::f64::consts::PI / lam.im;
        let env = |t0: f64| {
            (0..400)
                .map(|i| s.state(t0 + period * i as f64 / 400.0).unwrap()[1].abs())
                .fold(0.0f64, f64::max)
        };
        // late enough that slower-decaying or nearby modes (E.1 has a real root at −0.676)
        // have faded relative to the rightmost pair
        let (t1, t2) = if lam.re > 0.0 {
            (10.0, 25.0)
        } else {
            (20.0, 40.0)
        };
        let rate = (env(t2) / env(t1)).ln() / (t2 - t1);
        assert!(
            (rate - lam.re).abs() < 0.02 * lam.re.abs() + 2e-3,
            "{name}: rate {rate} vs Re λ {}",
            lam.re
        );
    }
}

/// The delayed skater at τ = 0 is the PD skater.
#[test]
fn delayed_at_zero_delay_is_pd() {
    let mut p = cases::get("E.1").unwrap().params;
    p.tau = 0.0;
    let a = run(&p, ModelKind::DelayedPd, 10.0, 1e-11);
    let b = run(&p, ModelKind::Pd, 10.0, 1e-11);
    let (xa, xb) = (a.state(10.0).unwrap(), b.state(10.0).unwrap());
    for i in 0..5 {
        assert!((xa[i] - xb[i]).abs() < 1e-12 * (1.0 + xb[i].abs()));
    }
}

/// D.5 runs into the singular surface B(φ, σ) = 0 of the PD skater (3.3.6): the run stops
/// there and says so, instead of failing with a step-size underflow.
#[test]
fn pd_singularity_stops_the_run() {
    let c = cases::get("D.5").unwrap();
    let s = run(&c.params, c.model, 10.0, 1e-10);
    assert!(
        matches!(s.ending, Ending::Singular { t } if t > 0.0 && t < 1.0),
        "{:?}",
        s.ending
    );
}

#[test]
fn bad_options_are_errors() {
    let p = Params::default();
    for (t_end, rtol, field) in [
        (0.0, 1e-8, "t_end"),
        (-1.0, 1e-8, "t_end"),
        (f64::NAN, 1e-8, "t_end"),
        (10.0, 0.0, "rtol"),
        (10.0, -1e-3, "rtol"),
    ] {
        let opts = SimOptions::default().t_end(t_end).rtol(rtol);
        let e = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap_err();
        assert!(
            matches!(e, SimError::InvalidOption { field: f, .. } if f == field),
            "{e}"
        );
    }
    // a controlled model without a spring
    let p = Params {
        s_t: 0.0,
        ..Params::default()
    };
    let e = simulate(
        ModelKind::Pd,
        &p,
        &SimOptions::default(),
        HistoryKind::StraightLine,
    )
    .unwrap_err();
    assert!(e.to_string().contains("s_t"), "{e}");
}

/// A diverging run stops at the fall event, with a bounded amount of output.
#[test]
fn diverging_runs_stop_at_the_fall() {
    let c = cases::get("C.3").unwrap();
    let s = run(&c.params, c.model, 1e6, 1e-8);
    assert!(matches!(s.ending, Ending::Fell { .. }));
    assert!(s.solution.t().len() < 10_000);
    let x = s.solution.x_final();
    assert!((x[1].abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
}

/// The two self-balancing models share their equilibria (§2.3) but not the stability of
/// the tilted ones: at the default parameters φ* = ±0.372 rad is a saddle of the
/// constant-speed board (2.2.9) but a Lyapunov-stable focus of the totally self-balancing
/// board (2.1.38), whose free speed ρ̃ lets it settle on a neighbouring equilibrium of the
/// family. Simulation from φ* + 1e-3 confirms both types.
#[test]
fn tilted_equilibria_differ_in_stability_between_the_two_models() {
    let p0 = Params::default();
    let sb = wobble::nonlinear::self_balancing_equilibria(&p0).unwrap();
    let cs = wobble::nonlinear::constant_speed_equilibria(&p0).unwrap();
    let phi_star = cs.iter().map(|e| e.phi).fold(0.0f64, f64::max);
    assert!((phi_star - 0.372172).abs() < 1e-6, "φ* = {phi_star}");
    assert!(
        sb.iter().any(|e| (e.phi - phi_star).abs() < 1e-9),
        "same tilts in §2.1"
    );
    let mut p = p0;
    p.initial.phi = phi_star + 1e-3;
    p.initial.sigma = 0.0;
    p.initial.rho = Some(p.V);
    let a = run(&p, ModelKind::SelfBalancing, 60.0, 1e-11);
    assert_eq!(a.ending, Ending::Completed);
    let x = a.state(60.0).unwrap();
    assert!(
        (x[2] - phi_star).abs() < 0.01,
        "§2.1 stays near φ*: {}",
        x[2]
    );
    let b = run(&p, ModelKind::ConstantSpeed, 60.0, 1e-11);
    assert!(
        matches!(b.ending, Ending::Fell { .. }),
        "§2.2 leaves the saddle: {:?}",
        b.ending
    );
}

/// Issue 18: on a long run of a stable case σ and φ decay; once below 1e-90·atol they are
/// stored as exactly 0 (wobble_ode::NEGLIGIBLE_BELOW_ATOL) instead of sinking into slow
/// subnormal numbers, so the work per simulated second stays flat (steps and evaluations
/// counted, not time: the criterion bench "E.1 long runs" shows the time).
#[test]
fn long_stable_runs_settle_to_exact_zeros_with_flat_work() {
    let e1 = cases::get("E.1").unwrap();
    let short = run(&e1.params, e1.model, 200.0, 1e-8);
    let long = run(&e1.params, e1.model, 2000.0, 1e-8);
    assert_eq!(long.outcome(), wobble::simulate::Outcome::Decays);
    let x = long.state(2000.0).unwrap();
    // σ and φ are the first two components of the controlled board's state; E.1's decay
    // (≈ 20 decades per 100 s) reaches the flush level 1e-90·atol = 1e-100 near t = 600 s
    // and stays at that level (the flushes are perturbations of that size, which the
    // neutral term carries on), never below it into subnormal numbers
    for t in [800.0, 1200.0, 2000.0] {
        let x = long.state(t).unwrap();
        assert!(x[0].abs() < 1e-98 && x[1].abs() < 1e-98, "t = {t}: {x:?}");
    }
    assert!(x[0] == 0.0 || x[0].abs() > f64::MIN_POSITIVE);
    for s in [&short, &long] {
        for v in s.state(s.t_final()).unwrap() {
            assert!(v == 0.0 || v.abs() >= f64::MIN_POSITIVE, "{v:e}");
        }
    }
    let (a, b) = (short.stats(), long.stats());
    let ratio = (b.accepted as f64 / 2000.0) / (a.accepted as f64 / 200.0);
    assert!(
        (0.7..1.3).contains(&ratio),
        "steps: {} to 200 s, {} to 2000 s",
        a.accepted,
        b.accepted
    );
}

/// `SimOptions::settle` (`--until-settled`): E.1 asked to run to 20 000 s stops once |φ|
/// and |σ| have stayed below 1e-6 for 10 s, with the same trajectory as the full run up to
/// there (the same steps: settling only adds the stop test).
#[test]
fn until_settled_stops_a_decaying_run_and_keeps_its_trajectory() {
    let e1 = cases::get("E.1").unwrap();
    let settle = wobble::simulate::SettleOptions::default()
        .threshold(1e-6)
        .window(10.0);
    let opts = SimOptions::default().t_end(20_000.0).settle(Some(settle));
    let sim = simulate(e1.model, &e1.params, &opts, HistoryKind::StraightLine).unwrap();
    let Ending::Settled { t } = sim.ending else {
        panic!("{:?}", sim.ending)
    };
    assert_eq!(t, sim.t_final());
    assert_eq!(sim.outcome(), wobble::simulate::Outcome::Decays);
    // the last 10 s are within the threshold at every step; the 10 s before are not all
    let s = &sim.solution;
    let quiet = |i: usize| {
        let x = s.state(i).unwrap();
        x[0].abs() <= 1e-6 && x[1].abs() <= 1e-6
    };
    let ts = s.t();
    let first_quiet = (0..ts.len())
        .rev()
        .take_while(|&i| quiet(i))
        .last()
        .unwrap();
    assert!(
        t - ts[first_quiet] >= 10.0 && t - ts[first_quiet] < 10.0 + 0.3,
        "{t}"
    );
    assert!(!quiet(first_quiet - 1));
    assert!(t < 200.0, "E.1 decays within a few tens of seconds: {t}");
    let full = simulate(
        e1.model,
        &e1.params,
        &SimOptions::default().t_end(40.0),
        HistoryKind::StraightLine,
    )
    .unwrap();
    for tt in [1.0, 5.0, 20.0] {
        assert_eq!(sim.state(tt).unwrap(), full.state(tt).unwrap(), "t = {tt}");
    }
    // a bad setting names its field
    let bad = SimOptions::default().settle(Some(
        wobble::simulate::SettleOptions::default()
            .threshold(-1.0)
            .window(10.0),
    ));
    let e = simulate(e1.model, &e1.params, &bad, HistoryKind::StraightLine).unwrap_err();
    assert!(e.to_string().contains("settle_threshold"), "{e}");
}

/// Sampling ends exactly at t_final: (t_f − t_0)·i/(n − 1) rounds one ulp past t_f for some
/// (t_f, n) — E.1 at V = 3 m/s falls at t ≈ 1.8845 s (Hale's solution) and 300 000 samples
/// asked the dense output for a time after the run (found by tests/all/cli_faults.rs). The
/// fall time's last bits move with the arithmetic, so the test looks for an n at which the
/// rounding bites this t_f (300 000 did for the fall time of the system's sin and cos).
#[test]
fn samples_end_exactly_at_the_final_time() {
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.V = 3.0;
    let sim = wobble::simulate::SimProblem::new(ModelKind::DelayedPd, &p)
        .t_end(20.0)
        .solve()
        .unwrap();
    let tf = sim.t_final();
    assert!(tf < 2.0, "E.1 at V = 3 falls, at {tf}");
    // the rounding that bit: tf·(n − 1)/(n − 1) ≠ tf for this tf
    let n = (300_000..400_000usize)
        .find(|&n| {
            let m = (n - 1) as f64;
            tf * m / m != tf
        })
        .expect("an n in 300 000 … 400 000 at which tf·(n − 1)/(n − 1) ≠ tf");
    let s = sim.sample(n).unwrap();
    assert_eq!(*s.t.last().unwrap(), tf, "{n} samples");
}
