//! A user control law (issue 27): the `Controller` trait and the terms law
//! m_c = Σ g_k s_k(t − τ_k), each against an independent derivation — the built-in PD law
//! with one delay and with separate delays (the same products: bit for bit where the
//! arithmetic is the same, else to the stated tolerance), D(λ) evaluated from the law's
//! C(λ) at every reported root and Newton on it, the roots listed right of the axis against
//! the argument-principle count, simulations decaying and growing at the rightmost root's
//! rate — and every bad input refused in one line naming the field.

use num_complex::Complex64;
use std::sync::Arc;
use wobble::capability::{require_user_law, Analysis};
use wobble::controller::{
    ControlLaw, Controller, Delay, LawError, Limits, Sensed, Signal, Term, TermsLaw,
};
use wobble::linear::law::stability_with;
use wobble::linear::{stability, Stability};
use wobble::simulate::{SimOptions, SimProblem, Simulation};
use wobble::{cases, Groups, ModelKind, Params};

const DPD: ModelKind = ModelKind::DelayedPd;

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

fn term(gain: f64, signal: Signal, delay: f64) -> Term {
    Term {
        gain,
        signal,
        delay,
    }
}

/// The terms {P φ(t − τ_P), D σ(t − τ_D)} of `p`'s gains.
fn pd_terms(p: &Params, tp: f64, td: f64) -> TermsLaw {
    TermsLaw::from_torque_gains(
        &[term(p.P, Signal::Phi, tp), term(p.D, Signal::Sigma, td)],
        p.s_t,
    )
    .unwrap()
}

fn run(p: &Params, law: Option<TermsLaw>, t_end: f64) -> Simulation {
    let mut pr = SimProblem::new(DPD, p).options(SimOptions::default().t_end(t_end));
    if let Some(l) = law {
        pr = pr.controller(Arc::new(l));
    }
    pr.solve().unwrap()
}

/// Every accepted step and state of two runs, compared exactly.
fn assert_same_run(a: &Simulation, b: &Simulation) {
    assert_eq!(a.solution.t(), b.solution.t());
    for i in 0..a.solution.t().len() {
        assert_eq!(a.solution.state(i), b.solution.state(i), "step {i}");
    }
    let (sa, sb) = (a.sample(801).unwrap(), b.sample(801).unwrap());
    assert_eq!(sa.m_c, sb.m_c);
}

/// D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ) C(λ) (issue 27; (3.4.8) for PD) with
/// C from the law's `transfer`, and D′; the groups from `Groups` (not from the assembled
/// quasi-polynomial the analysis uses).
fn d_of(p: &Params, law: &dyn Controller, l: Complex64) -> (Complex64, Complex64) {
    let g = Groups::new(p);
    let (gg, s, a) = (
        g.alpha_g * g.alpha_g,
        g.alpha_st * g.alpha_st + g.alpha_V * g.alpha_V * g.theta_h,
        g.alpha_V * g.theta_a,
    );
    let (c, dc) = law.transfer(l);
    let q = s + a * l;
    (l * l - gg + q * c, 2.0 * l + a * c + q * dc)
}

/// The terms {p φ(t − τ), d σ(t − τ)} simulate as the built-in delayed PD skater bit for
/// bit: p = P/s_t by the same division, m_c = p φ + d σ and ṁ_c = p σ + d σ̇ the same
/// products in the same order, one positive lag so the same one-delay neutral solver, the
/// same Hale jump. Every step time and state is compared exactly.
#[test]
fn terms_pd_with_one_delay_simulate_as_the_builtin_bit_for_bit() {
    for case in ["E.1", "E.2", "E.3"] {
        let mut p = cases::get(case).unwrap().params;
        p.initial.sigma = 1e-3;
        let a = run(&p, None, 6.0);
        let b = run(&p, Some(pd_terms(&p, p.tau, p.tau)), 6.0);
        assert_same_run(&a, &b);
    }
}

/// The terms {P φ(t − τ_P), D σ(t − τ_D)} simulate as the parameters tau_P, tau_D, bit for
/// bit when τ_P < τ_D (the solver's delays then come in the same order, (τ_P, τ_D), neutral
/// at τ_D only); with τ_P > τ_D the law lists its lags ascending, so the solver's two
/// delays come in the other order: the same equation, integrated with its lags' blocks
/// swapped, agreeing to the integration tolerance (1e-6 in φ here, rtol 1e-9).
#[test]
fn terms_with_two_delays_simulate_as_tau_p_and_tau_d() {
    let base = e1();
    let mut p = base;
    p.initial.sigma = 1e-3;
    p.set("tau_P", 0.1).unwrap();
    p.set("tau_D", 0.294).unwrap();
    assert_same_run(
        &run(&p, None, 6.0),
        &run(&base_with_ic(&base), Some(pd_terms(&base, 0.1, 0.294)), 6.0),
    );
    let mut q = base;
    q.initial.sigma = 1e-3;
    q.set("tau_P", 0.3).unwrap();
    q.set("tau_D", 0.15).unwrap();
    let opts = SimOptions::default().t_end(6.0).rtol(1e-9).atol(1e-12);
    let a = SimProblem::new(DPD, &q)
        .options(opts.clone())
        .solve()
        .unwrap();
    let b = SimProblem::new(DPD, &base_with_ic(&base))
        .options(opts)
        .controller(Arc::new(pd_terms(&base, 0.3, 0.15)))
        .solve()
        .unwrap();
    let (sa, sb) = (a.sample(601).unwrap(), b.sample(601).unwrap());
    let worst = sa
        .phi
        .iter()
        .zip(&sb.phi)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "τ_P > τ_D: |Δφ| = {worst}");
}

fn base_with_ic(p: &Params) -> Params {
    let mut q = *p;
    q.initial.sigma = 1e-3;
    q
}

/// The stability of the terms law: with τ_P ≠ τ_D the same quasi-polynomial as the
/// parameters' separate delays (the same coefficients, s p, a p at τ_P and s d, a d at τ_D,
/// through the same routine), so the same report bit for bit; with one delay the same
/// verdict and count as (3.4.8) and the same roots to 1e-9 (relative to 1 + |λ|) — another
/// method there (the one-delay quasi-polynomial's own collocation and certified root).
#[test]
fn terms_stability_equals_the_builtin_pd_law() {
    let base = e1();
    for (tp, td) in [(0.1, 0.294), (0.3, 0.15), (0.2, 0.45)] {
        let mut p = base;
        p.set("tau_P", tp).unwrap();
        p.set("tau_D", td).unwrap();
        let builtin = stability(DPD, &p).unwrap();
        let terms = stability_with(&base, &pd_terms(&base, tp, td)).unwrap();
        assert_eq!(terms.verdict, builtin.verdict, "({tp}, {td})");
        assert_eq!(terms.unstable_root_count, builtin.unstable_root_count);
        assert_eq!(
            terms.rightmost_roots, builtin.rightmost_roots,
            "({tp}, {td})"
        );
    }
    for tau in [0.1, 0.294, 0.38, 0.45, 0.6] {
        let mut p = base;
        p.tau = tau;
        let builtin = stability(DPD, &p).unwrap();
        let terms = stability_with(&p, &pd_terms(&p, tau, tau)).unwrap();
        assert_eq!(terms.verdict, builtin.verdict, "τ = {tau}");
        assert_eq!(terms.unstable_root_count, builtin.unstable_root_count);
        close_roots(&terms, &builtin, 1e-9, tau);
    }
}

/// Every root of `a` within `tol`(1 + |λ|) of one of `b`, over the shorter list's first 4.
fn close_roots(a: &Stability, b: &Stability, tol: f64, tau: f64) {
    for z in a.rightmost_roots.iter().take(4) {
        let near = b
            .rightmost_roots
            .iter()
            .map(|w| (w - z).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            near <= tol * (1.0 + z.norm()),
            "τ = {tau}: root {z} off by {near}"
        );
    }
}

/// A law of three terms with three delays, one of them a second, slower position loop:
/// each reported root is a zero of D evaluated from the law's C(λ) and the thesis's groups
/// (|D| ≤ 1e-10 of its terms' size), Newton's method on that D from it moves it by less
/// than 1e-10 (1 + |λ|); the number of listed roots right of the axis equals the
/// argument-principle count when the list reaches left of the axis.
#[test]
fn three_term_roots_are_zeros_of_d_from_the_transfer_function() {
    let p = e1();
    for slow in [0.0, 10.0, 40.0, -20.0] {
        let law = TermsLaw::from_torque_gains(
            &[
                term(p.P, Signal::Phi, 0.12),
                term(p.D, Signal::Sigma, 0.25),
                term(slow, Signal::Phi, 0.6),
            ],
            p.s_t,
        )
        .unwrap();
        let s = stability_with(&p, &law).unwrap();
        assert!(s.rightmost_roots.len() >= 4, "slow = {slow}");
        for z in &s.rightmost_roots {
            let (d, _) = d_of(&p, &law, *z);
            let (c, _) = law.transfer(*z);
            let scale = z.norm_sqr() + 50.0 * (1.0 + z.norm()) * c.norm().max(1e-3);
            assert!(
                d.norm() <= 1e-10 * scale,
                "slow = {slow}: |D({z})| = {}",
                d.norm()
            );
            let mut w = *z;
            for _ in 0..20 {
                let (d, dd) = d_of(&p, &law, w);
                w -= d / dd;
            }
            assert!(
                (w - z).norm() <= 1e-10 * (1.0 + z.norm()),
                "slow = {slow}: {z} → {w}"
            );
        }
        let listed = s.rightmost_roots.iter().filter(|z| z.re > 0.0).count();
        assert!(s.rightmost_roots.last().unwrap().re < 0.0);
        assert_eq!(Some(listed), s.unstable_root_count, "slow = {slow}");
    }
}

/// A stable and an unstable terms law simulated from a small push: |φ| decays or grows at
/// the rightmost root's rate (measured between t = 5 s and the end over one period of the
/// rightmost pair; the next roots decay ≥ 0.5 1/s faster, so 10% of |Re λ₁| + 0.005 1/s),
/// the sign as the linear verdict says.
#[test]
fn terms_simulations_decay_and_grow_as_the_linear_verdict_says() {
    let p = base_with_ic(&e1());
    let slow_loop = |gain: f64| {
        TermsLaw::from_torque_gains(
            &[
                term(p.P, Signal::Phi, 0.12),
                term(p.D, Signal::Sigma, 0.25),
                term(gain, Signal::Phi, 0.6),
            ],
            p.s_t,
        )
        .unwrap()
    };
    let mut seen = [false, false];
    for gain in [0.0, 40.0, -20.0, 100.0] {
        let law = slow_loop(gain);
        let s = stability_with(&p, &law).unwrap();
        let stable = s.verdict.is_stable();
        seen[stable as usize] = true;
        let (rate, omega) = (s.rightmost_roots[0].re, s.rightmost_roots[0].im.abs());
        let t_end = 12.0;
        let opts = SimOptions::default().t_end(t_end).rtol(1e-9).atol(1e-12);
        let sim = SimProblem::new(DPD, &p)
            .options(opts)
            .controller(Arc::new(law))
            .solve()
            .unwrap();
        if sim.t_final() < t_end {
            assert!(!stable, "gain {gain}: a stable law fell");
            continue;
        }
        // |φ|'s growth between 5 s and the end (common::growth_rate)
        let measured = crate::common::growth_rate(&sim, omega, t_end);
        assert!(
            (measured - rate).abs() <= 0.1 * rate.abs() + 0.005,
            "gain {gain}: measured {measured} 1/s, Re λ₁ = {rate} 1/s"
        );
        assert_eq!(measured < 0.0, stable, "gain {gain}");
    }
    assert_eq!(seen, [true, true], "both verdicts met");
}

/// The built-in law as a `Controller`: its C is the PD law's, its quasi-polynomial the
/// terms law's, its torque and rate those of the terms law at the same sensed states
/// (separate delays: the lag of τ_P and of τ_D picked by order).
#[test]
fn the_builtin_law_is_a_controller() {
    let law = ControlLaw {
        p: 0.5,
        d: 0.2,
        delay: Delay::Separate {
            tau_p: 0.3,
            tau_d: 0.1,
        },
        limits: Limits::default(),
    };
    let terms = TermsLaw::new(vec![
        term(0.5, Signal::Phi, 0.3),
        term(0.2, Signal::Sigma, 0.1),
    ])
    .unwrap();
    assert_eq!(Controller::lags(&law), terms.lags());
    for i in 0..2 {
        assert_eq!(law.reads_rate(i), terms.reads_rate(i), "lag {i}");
    }
    let at = two_sensed();
    assert_eq!(
        Controller::torque_and_rate(&law, 1.0, &at).unwrap(),
        terms.torque_and_rate(1.0, &at).unwrap()
    );
    let l = Complex64::new(0.3, 4.0);
    let (a, b) = (Controller::transfer(&law, l), terms.transfer(l));
    assert!((a.0 - b.0).norm() < 1e-15 && (a.1 - b.1).norm() < 1e-14);
}

/// A law that gives only its torque: the default rate (central difference along the lagged
/// motion) equals the terms law's exact ṁ_c = Σ g ṡ to 1e-8 (a linear F: the difference is
/// exact but for rounding, ≈ ε|m|/h ≈ 1e-10).
#[test]
fn the_default_rate_is_the_derivative_along_the_motion() {
    #[derive(Debug)]
    struct TorqueOnly(TermsLaw);
    impl Controller for TorqueOnly {
        fn describe(&self) -> String {
            "torque only".into()
        }
        fn transfer(&self, l: Complex64) -> (Complex64, Complex64) {
            self.0.transfer(l)
        }
        fn lags(&self) -> Vec<f64> {
            self.0.lags()
        }
        fn torque(&self, t: f64, at: &[Sensed]) -> Result<f64, LawError> {
            self.0.torque(t, at)
        }
    }
    let terms = TermsLaw::new(vec![
        term(0.5, Signal::Phi, 0.1),
        term(0.2, Signal::Sigma, 0.3),
        term(-0.1, Signal::Sigma, 0.1),
    ])
    .unwrap();
    let at = two_sensed();
    let exact = terms.torque_and_rate(2.0, &at).unwrap();
    let diff = TorqueOnly(terms).torque_and_rate(2.0, &at).unwrap();
    assert_eq!(exact.0, diff.0);
    assert!((exact.1 - diff.1).abs() < 1e-8, "{exact:?} vs {diff:?}");
}

/// A nonlinear user law in the model: PD with one delay plus a cubic stiffening
/// k φ(t − τ)³ (k = 0 is the PD law: bit for bit against the built-in run); with k > 0 the
/// linear verdict (C unchanged, the cubic has no linear part) and the simulation's outcome
/// from a small push agree, and the cubic's effect on the run is O(k φ³) ≤ 1e-6 in φ.
#[test]
fn a_nonlinear_law_runs_through_the_trait() {
    #[derive(Debug)]
    struct Stiffening {
        p: f64,
        d: f64,
        k: f64,
        tau: f64,
    }
    impl Controller for Stiffening {
        fn describe(&self) -> String {
            "PD with a cubic stiffening".into()
        }
        fn transfer(&self, l: Complex64) -> (Complex64, Complex64) {
            let e = (-l * self.tau).exp();
            let g = self.p + self.d * l;
            (g * e, self.d * e - self.tau * g * e)
        }
        fn lags(&self) -> Vec<f64> {
            vec![self.tau]
        }
        fn torque(&self, _t: f64, at: &[Sensed]) -> Result<f64, LawError> {
            let s = at[0];
            Ok(self.p * s.phi + self.d * s.sigma + self.k * s.phi.powi(3))
        }
        fn torque_and_rate(&self, t: f64, at: &[Sensed]) -> Result<(f64, f64), LawError> {
            let s = at[0];
            let m = self.torque(t, at)?;
            let dm =
                self.p * s.sigma + self.d * s.sigma_dot + 3.0 * self.k * s.phi * s.phi * s.sigma;
            Ok((m, dm))
        }
    }
    let p = base_with_ic(&e1());
    let law = |k: f64| Stiffening {
        p: p.P / p.s_t,
        d: p.D / p.s_t,
        k,
        tau: p.tau,
    };
    let builtin = run(&p, None, 6.0);
    let zero = SimProblem::new(DPD, &p)
        .options(SimOptions::default().t_end(6.0))
        .controller(Arc::new(law(0.0)))
        .solve()
        .unwrap();
    assert_same_run(&builtin, &zero);
    let cubic = SimProblem::new(DPD, &p)
        .options(SimOptions::default().t_end(6.0))
        .controller(Arc::new(law(5.0)))
        .solve()
        .unwrap();
    let (a, b) = (builtin.sample(601).unwrap(), cubic.sample(601).unwrap());
    let worst = a
        .phi
        .iter()
        .zip(&b.phi)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst > 0.0 && worst < 1e-6, "cubic moves φ by {worst}");
    let s = stability_with(&p, &pd_terms(&p, p.tau, p.tau)).unwrap();
    assert_eq!(s.verdict.is_stable(), cubic.outcome().label() == "decays");
}

/// Bad input: one line naming the field, the value and what is allowed.
#[test]
fn bad_laws_are_refused_in_one_line() {
    let one_line = |e: &dyn std::fmt::Display, starts: &str| {
        let m = e.to_string();
        assert!(!m.contains('\n'), "{m}");
        assert!(
            m.starts_with(starts),
            "{m:?} does not start with {starts:?}"
        );
    };
    let e = TermsLaw::new(vec![]).unwrap_err();
    one_line(&e, "controller = 0: at least one term");
    let e = TermsLaw::new(vec![term(f64::NAN, Signal::Phi, 0.1)]).unwrap_err();
    one_line(&e, "controller term 0 gain = NaN");
    let e = TermsLaw::new(vec![
        term(1.0, Signal::Phi, 0.1),
        term(1.0, Signal::Sigma, -0.2),
    ])
    .unwrap_err();
    one_line(&e, "controller term 1 delay = -0.2: finite");
    let e = TermsLaw::new(vec![term(1.0, Signal::Phi, f64::INFINITY)]).unwrap_err();
    one_line(&e, "controller term 0 delay = inf");
    let e = TermsLaw::new(vec![term(1.0, Signal::SigmaDot, 0.1)]).unwrap_err();
    one_line(
        &e,
        "controller term 0 signal = \"sigma_dot\": \"phi\" or \"sigma\": acceleration",
    );
    let e = "psi".parse::<Signal>().unwrap_err();
    one_line(&e, "controller signal = \"psi\": \"phi\"");
    let p = e1();
    // σ without delay: the torque's rate would read σ̇(t) (implicit)
    let law = TermsLaw::new(vec![
        term(0.5, Signal::Phi, 0.2),
        term(0.1, Signal::Sigma, 0.0),
    ])
    .unwrap();
    let e = SimProblem::new(DPD, &p)
        .controller(Arc::new(law.clone()))
        .solve()
        .unwrap_err();
    one_line(&e, "controller lag 0 = 0: a law that reads σ without delay");
    // … which the linear analysis takes (C = 0.5 e^{−0.2λ} + 0.1 λ, retarded)
    assert!(stability_with(&p, &law).is_ok());
    let mut damped = p;
    damped.c_t = 1.0;
    one_line(
        &stability_with(&damped, &pd_terms(&p, 0.1, 0.2)).unwrap_err(),
        "c_t = 1: a user control law is derived for the undamped board",
    );
    let mut two = p;
    two.set("tau_P", 0.1).unwrap();
    one_line(
        &SimProblem::new(DPD, &two)
            .controller(Arc::new(pd_terms(&p, 0.1, 0.2)))
            .solve()
            .unwrap_err(),
        "tau_P = 0.1: a user control law replaces the built-in PD law",
    );
    one_line(
        &SimProblem::new(ModelKind::Pd, &p)
            .controller(Arc::new(pd_terms(&p, 0.1, 0.2)))
            .solve()
            .unwrap_err(),
        "model",
    );
    one_line(
        &require_user_law(Analysis::Chart, DPD, &p).unwrap_err(),
        "chart: model delayed-pd with a terms law: derived for the parameters' PD law",
    );
    one_line(
        &require_user_law(Analysis::Simulate, ModelKind::Pd, &p).unwrap_err(),
        "simulate: model pd with a terms law: separate delays, kernels, torque limits and user laws are forms of the delayed skater's controller",
    );
    // a law whose torque is not finite: the run stops with the time and the value
    #[derive(Debug)]
    struct Blows;
    impl Controller for Blows {
        fn describe(&self) -> String {
            "blows".into()
        }
        fn transfer(&self, _: Complex64) -> (Complex64, Complex64) {
            Default::default()
        }
        fn lags(&self) -> Vec<f64> {
            vec![0.1]
        }
        fn torque(&self, t: f64, _: &[Sensed]) -> Result<f64, LawError> {
            Ok(if t > 0.5 { f64::NAN } else { 0.0 })
        }
    }
    let e = SimProblem::new(DPD, &p)
        .t_end(2.0)
        .controller(Arc::new(Blows))
        .solve()
        .unwrap_err();
    assert!(
        e.to_string().contains("the controller's torque m_c = "),
        "{e}"
    );
    assert!(e.to_string().contains("is not finite at t = 0.5"), "{e}");
    assert!(!e.to_string().contains('\n'), "{e}");
}

/// The sensed states at the two lags where the user-law tests compare torques (arbitrary
/// small values, one of each sign per signal).
fn two_sensed() -> [Sensed; 2] {
    [
        Sensed {
            sigma: 0.01,
            phi: -0.02,
            sigma_dot: 0.3,
        },
        Sensed {
            sigma: -0.04,
            phi: 0.05,
            sigma_dot: -0.7,
        },
    ]
}
