//! Radau IIA (order 5): convergence orders, stiff test problems with known solutions, a stiff
//! retarded delay equation, work counts, the automatic choice, and errors.

use crate::common;

use common::{slope, Harmonic};
use wobble_ode::{
    solve_neutral, solve_ode, Direction, Error, Event, Method, NeutralDdeSystem, OdeSystem,
    Options, RhsError, Settle,
};

/// Prothero–Robinson `y′ = −λ(y − g(t)) + g′(t)`, `g = sin t`, `y(0) = 0`: `y = sin t`
/// (HNW II, §IV.15, eq. (15.1)).
struct ProtheroRobinson {
    lambda: f64,
    hint: bool,
}
impl OdeSystem for ProtheroRobinson {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -self.lambda * (x[0] - t.sin()) + t.cos();
        Ok(())
    }
    fn stiffness_rate(&self) -> f64 {
        if self.hint {
            self.lambda
        } else {
            0.0
        }
    }
}

/// Van der Pol in HNW II's scaling (§IV.10, eq. (10.3); Hairer's test set `vdpol`):
/// `y1′ = y2`, `y2′ = ((1 − y1²) y2 − y1)/ε`, ε = 1e-6 (μ = 1e3), `y(0) = (2, 0)`.
struct VanDerPol;
impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = y[1];
        d[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
        Ok(())
    }
}

/// Robertson's chemical kinetics (HNW II, §IV.1, eq. (1.4)).
struct Robertson {
    analytic_jacobian: bool,
}
impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        d[2] = 3e7 * y[1] * y[1];
        d[1] = -d[0] - d[2];
        Ok(())
    }
    fn jacobian(&self, _t: f64, y: &[f64], j: &mut [f64]) -> Result<bool, RhsError> {
        if !self.analytic_jacobian {
            return Ok(false);
        }
        j.copy_from_slice(&[
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            0.0,
            6e7 * y[1],
            0.0,
        ]);
        Ok(true)
    }
}

/// A stiff retarded equation with a closed form for all t:
/// `y′(t) = −λ (y(t) − y(t − 1)) + cos t + λ (sin t − sin(t − 1))`, history `sin t`:
/// `y = sin t` (Prothero–Robinson with a delayed target).
struct StiffDelay {
    lambda: f64,
}
impl NeutralDdeSystem for StiffDelay {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(&self, t: f64, x: &[f64], xt: &[f64], _: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        let l = self.lambda;
        d[0] = -l * (x[0] - xt[0]) + t.cos() + l * (t.sin() - (t - 1.0).sin());
        Ok(())
    }
    fn stiffness_rate(&self) -> f64 {
        self.lambda
    }
}

/// `y′(t) = −λ y(t) + λ y(t − 1)`, history `y = 1` on `[−1, 0]`, `y(0) = 0`: on `[0, 1]`
/// `y = 1 − e^{−λt}`, on `[1, 2]` (method of steps, variation of constants)
/// `y = 1 − e^{−λt} − λ (t − 1) e^{−λ(t−1)}` — a fast boundary layer at each breakpoint.
struct LayerDelay {
    lambda: f64,
}
impl NeutralDdeSystem for LayerDelay {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(&self, _: f64, x: &[f64], xt: &[f64], _: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -self.lambda * (x[0] - xt[0]);
        Ok(())
    }
}

/// `y′(t) = −y(t − 1) + cos t + sin(t − 1)`, history `sin t`: `y = sin t` (not a polynomial,
/// which the collocation method would reproduce exactly).
struct LinearDelay;
impl NeutralDdeSystem for LinearDelay {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(&self, t: f64, _: &[f64], xt: &[f64], _: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -xt[0] + t.cos() + (t - 1.0).sin();
        Ok(())
    }
}

fn one(_t: f64, x: &mut [f64], dx: &mut [f64]) {
    x[0] = 1.0;
    dx[0] = 0.0;
}

fn sine(t: f64, x: &mut [f64], dx: &mut [f64]) {
    x[0] = t.sin();
    dx[0] = t.cos();
}

#[test]
fn order_five_at_step_ends_and_collocation_dense_output_on_the_oscillator() {
    // Radau IIA with s = 3 has classical order 2s − 1 = 5 (HNW II, Theorem IV.5.3) and its
    // collocation polynomial is of stage order s = 3, so inside a step the error is O(h⁴).
    let (mut hs, mut e_end, mut e_mid) = (vec![], vec![], vec![]);
    for k in 0..4 {
        let h = 0.2 / 2f64.powi(k);
        let sol = solve_ode(
            &Harmonic,
            0.0,
            &[1.0, 0.0],
            4.0,
            &Options::fixed(Method::Radau5, h),
            &[],
        )
        .unwrap();
        let x = sol.x_final();
        e_end.push(((x[0] - 4f64.cos()).powi(2) + (x[1] + 4f64.sin()).powi(2)).sqrt());
        let mut worst: f64 = 0.0;
        let mut y = [0.0; 2];
        for i in 0..sol.t().len() - 1 {
            let tm = sol.t()[i] + 0.37 * (sol.t()[i + 1] - sol.t()[i]);
            sol.eval(tm, &mut y).unwrap();
            worst = worst.max((y[0] - tm.cos()).abs());
        }
        e_mid.push(worst);
        hs.push(h);
    }
    let (p_end, p_mid) = (slope(&hs, &e_end), slope(&hs, &e_mid));
    println!("oscillator: order {p_end:.2} at step ends, {p_mid:.2} dense");
    assert!(
        (4.7..5.5).contains(&p_end),
        "order at step ends {p_end} ({e_end:?})"
    );
    assert!(
        (3.7..4.6).contains(&p_mid),
        "dense-output order {p_mid} ({e_mid:?})"
    );
}

#[test]
fn order_five_on_a_retarded_dde_with_a_known_solution() {
    // With τ/h an integer the lags of the stages fall on earlier stages, where the
    // collocation polynomial is exact at the nodes, so the order stays 5.
    let (mut hs, mut errs) = (vec![], vec![]);
    for n in [4, 8, 16, 32] {
        let h = 1.0 / n as f64;
        let sol = solve_neutral(
            &LinearDelay,
            &sine,
            0.0,
            &[0.0],
            3.0,
            &Options::fixed(Method::Radau5, h),
            &[],
        )
        .unwrap();
        errs.push((sol.x_final()[0] - 3f64.sin()).abs());
        hs.push(h);
    }
    let p = slope(&hs, &errs);
    println!("retarded DDE: order {p:.2}");
    assert!((4.6..6.0).contains(&p), "order {p} ({errs:?})");
}

#[test]
fn prothero_robinson_up_to_lambda_1e6_costs_the_same_as_the_mild_problem() {
    // Exact y = sin t. An L-stable method's work does not grow with λ (HNW II, §IV.15),
    // while an explicit one needs h ≲ 6/λ.
    let opts = Options::new(Method::Radau5, 1e-6, 1e-8);
    let mut steps = vec![];
    for lambda in [1e1, 1e4, 1e6] {
        let sys = ProtheroRobinson {
            lambda,
            hint: false,
        };
        let sol = solve_ode(&sys, 0.0, &[0.0], 10.0, &opts, &[]).unwrap();
        let err = (sol.x_final()[0] - 10f64.sin()).abs();
        // rtol 1e-6: the global error stays a few times the tolerance.
        assert!(err < 1e-5, "λ = {lambda}: error {err:e}");
        let worst = (0..sol.t().len())
            .map(|i| (sol.state(i).unwrap()[0] - sol.t()[i].sin()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "λ = {lambda}: worst step-end error {worst:e}");
        let s = sol.stats();
        // Measured: 33–59 steps; the Jacobian is reused and the LU redone only when h changes.
        assert!(s.accepted < 80, "λ = {lambda}: {s:?}");
        assert!(
            s.jacobians <= s.accepted + s.rejected
                && s.lu_decompositions <= s.accepted + s.rejected + 1,
            "{s:?}"
        );
        println!("Prothero–Robinson λ = {lambda:e}: {s:?}");
        steps.push(s.accepted);
    }
    // DOP853 on λ = 1e4 needs at least λ·T/6 ≈ 1.7e4 steps; cap it to show it cannot.
    let dop = solve_ode(
        &ProtheroRobinson {
            lambda: 1e4,
            hint: false,
        },
        0.0,
        &[0.0],
        10.0,
        &Options::new(Method::Dop853, 1e-6, 1e-8).max_steps(5000),
        &[],
    );
    assert!(
        matches!(dop, Err(Error::MaxStepsExceeded { .. })),
        "{dop:?}"
    );
    assert!(steps[2] <= 2 * steps[0] + 10, "{steps:?}");
}

#[test]
fn van_der_pol_mu_1e3_matches_the_test_set_reference() {
    // Reference y(2) of Hairer's test set (vdpol, ε = 1e-6):
    // y1 = 1.706167732170483, y2 = −0.8928097010247975.
    let (r1, r2) = (1.706_167_732_170_483, -0.892_809_701_024_797_5);
    let mut last_steps = 0;
    // Measured relative errors 2.7e-7 and 4.3e-10 (477 and 1532 steps); bounds 10× those.
    for (tol, bound) in [(1e-6, 3e-6), (1e-9, 5e-9)] {
        let sol = solve_ode(
            &VanDerPol,
            0.0,
            &[2.0, 0.0],
            2.0,
            &Options::new(Method::Radau5, tol, tol),
            &[],
        )
        .unwrap();
        let y = sol.x_final();
        let e = ((y[0] - r1) / r1).abs().max(((y[1] - r2) / r2).abs());
        assert!(e < bound, "tol {tol:e}: relative error {e:e}, y = {y:?}");
        let s = sol.stats();
        println!("Van der Pol tol {tol:e}: relative error {e:.1e}, {s:?}");
        // Hairer's radau5 needs a few hundred steps here (HNW II, Fig. IV.10.x); so do we.
        assert!(s.accepted < 3000, "tol {tol:e}: {s:?}");
        assert!(s.accepted > last_steps);
        last_steps = s.accepted;
    }
}

#[test]
fn robertson_to_t40_with_and_without_an_analytic_jacobian() {
    // Reference at t = 40 (HNW II, §IV.10; Hairer's test set `rober`):
    // y = (0.7158270687193, 9.185534764e-6, 0.2841637457).
    let r = [0.715_827_068_719_3, 9.185_534_764e-6, 0.284_163_745_7];
    let opts = Options::new(Method::Radau5, 1e-8, 1e-10).atol(vec![1e-10, 1e-14, 1e-10].into());
    let mut counts = vec![];
    for analytic_jacobian in [false, true] {
        let sol = solve_ode(
            &Robertson { analytic_jacobian },
            0.0,
            &[1.0, 0.0, 0.0],
            40.0,
            &opts,
            &[],
        )
        .unwrap();
        let y = sol.x_final();
        for i in 0..3 {
            assert!(
                ((y[i] - r[i]) / r[i]).abs() < 1e-6,
                "component {i}: {} vs {}",
                y[i],
                r[i]
            );
        }
        // Mass is conserved by the equations, and Radau IIA keeps linear invariants.
        assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        counts.push(sol.stats());
    }
    let (fd, an) = (counts[0], counts[1]);
    println!("Robertson: FD {fd:?}, analytic {an:?}");
    assert_eq!(
        fd.jacobians, an.jacobians,
        "same iteration, same Jacobian count"
    );
    // Finite differences cost dim = 3 evaluations per Jacobian.
    assert!(
        fd.rhs_evals >= an.rhs_evals + 3 * fd.jacobians - 30,
        "{fd:?} vs {an:?}"
    );
    assert!(an.accepted < 200, "{an:?}");
}

#[test]
fn stiff_retarded_dde_is_solved_with_steps_set_by_accuracy() {
    // Exact y = sin t for every λ; the delay solver's steps never exceed τ = 1. Here the
    // stiff component's own dense output is the delayed argument, so the filtered defect
    // control carries the accuracy: measured max error 3e-6 (λ = 1e4) and 2e-6 (λ = 1e6),
    // i.e. Radau5's internal tolerance 0.1·rtol^{2/3} = 2.2e-6 (without the defect control
    // 5e-4, since the embedded estimate of a stiff component is filtered by 1/(hλ)).
    let opts = Options::new(Method::Auto, 1e-7, 1e-9);
    for lambda in [1e4, 1e6] {
        let sol =
            solve_neutral(&StiffDelay { lambda }, &sine, 0.0, &[0.0], 10.0, &opts, &[]).unwrap();
        assert_eq!(
            sol.method(),
            Method::Radau5,
            "λτ ≥ 300 picks the implicit method"
        );
        let mut y = [0.0];
        for t in [0.5, 1.0, 4.2, 10.0] {
            sol.eval(t, &mut y).unwrap();
            assert!(
                (y[0] - t.sin()).abs() < 1e-5,
                "λ = {lambda}, t = {t}: {}",
                y[0]
            );
        }
        let s = sol.stats();
        println!("stiff DDE λ = {lambda:e}: {s:?}");
        assert!(s.accepted < 150, "λ = {lambda}: {s:?}");
    }
    // DOP853 on λ = 1e4 needs ≥ λ·10/6 steps: stability, not accuracy.
    let dop = solve_neutral(
        &StiffDelay { lambda: 1e4 },
        &sine,
        0.0,
        &[0.0],
        10.0,
        &Options::new(Method::Dop853, 1e-7, 1e-9),
        &[],
    )
    .unwrap();
    assert!(dop.stats().accepted > 10_000, "{:?}", dop.stats());
}

#[test]
fn boundary_layers_of_a_stiff_retarded_dde_on_the_first_two_intervals() {
    let lambda = 1e5;
    let exact = |t: f64| {
        if t <= 1.0 {
            1.0 - (-lambda * t).exp()
        } else {
            1.0 - (-lambda * t).exp() - lambda * (t - 1.0) * (-lambda * (t - 1.0)).exp()
        }
    };
    let sol = solve_neutral(
        &LayerDelay { lambda },
        &one,
        0.0,
        &[0.0],
        2.0,
        &Options::new(Method::Radau5, 1e-8, 1e-10),
        &[],
    )
    .unwrap();
    let mut y = [0.0];
    for t in [1e-6, 1e-5, 3e-5, 0.5, 1.0, 1.0 + 2e-5, 1.5, 2.0] {
        sol.eval(t, &mut y).unwrap();
        assert!(
            (y[0] - exact(t)).abs() < 1e-6,
            "t = {t}: {} vs {}",
            y[0],
            exact(t)
        );
    }
    assert!(sol.stats().accepted < 200, "{:?}", sol.stats());
}

#[test]
fn auto_follows_the_stiffness_hint() {
    let opts = Options::new(Method::Auto, 1e-6, 1e-8);
    let stiff = solve_ode(
        &ProtheroRobinson {
            lambda: 1e4,
            hint: true,
        },
        0.0,
        &[0.0],
        1.0,
        &opts,
        &[],
    )
    .unwrap();
    assert_eq!(stiff.method(), Method::Radau5);
    // λ·T = 100 < 300: not worth an implicit method.
    let mild = solve_ode(
        &ProtheroRobinson {
            lambda: 1e2,
            hint: true,
        },
        0.0,
        &[0.0],
        1.0,
        &opts,
        &[],
    )
    .unwrap();
    assert_eq!(mild.method(), Method::Dop853);
    let none = solve_ode(&Harmonic, 0.0, &[1.0, 0.0], 1.0, &opts, &[]).unwrap();
    assert_eq!(none.method(), Method::Dop853);
    assert_eq!(Method::Auto.resolve(f64::NAN, 1.0), Method::Dop853);
    assert_eq!(Method::Radau5.resolve(0.0, 1.0), Method::Radau5);
}

#[test]
fn names_and_serde() {
    for m in Method::ALL {
        assert_eq!(Method::parse(m.name()).unwrap(), m);
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(json, format!("\"{}\"", m.name()));
        assert_eq!(serde_json::from_str::<Method>(&json).unwrap(), m);
    }
    assert!(matches!(
        Method::parse("radau"),
        Err(Error::InvalidOption {
            field: "method",
            ..
        })
    ));
}

#[test]
fn events_and_settle_work_with_radau5() {
    // y = sin t crosses 0 downwards at π; located on the cubic collocation polynomial.
    let sys = ProtheroRobinson {
        lambda: 1e5,
        hint: false,
    };
    let ev = Event::new(|_t, x: &[f64]| x[0])
        .direction(Direction::Falling)
        .terminal();
    let sol = solve_ode(
        &sys,
        0.0,
        &[0.0],
        10.0,
        &Options::new(Method::Radau5, 1e-9, 1e-11),
        &[ev],
    )
    .unwrap();
    let hit = sol.terminal_event().expect("the zero at π");
    assert!((hit.t - std::f64::consts::PI).abs() < 1e-7, "{}", hit.t);
    // Settling of a decaying stiff system y′ = −λ y (+ a slow mode).
    struct Decay2;
    impl OdeSystem for Decay2 {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
            d[0] = -1e6 * x[0];
            d[1] = -x[1];
            Ok(())
        }
    }
    let opts = Options::new(Method::Radau5, 1e-8, 1e-10).settle(Some(Settle {
        components: vec![0, 1],
        threshold: 1e-3,
        window: 1.0,
    }));
    let sol = solve_ode(&Decay2, 0.0, &[1.0, 1.0], 100.0, &opts, &[]).unwrap();
    // |x1| = e^{−t} ≤ 1e-3 from t = ln 1000 = 6.91; settled one window later, at the first
    // step end after 7.91.
    let ts = sol.settled_at().expect("settles");
    assert!(ts > 7.9 && ts < 9.5, "{ts}");
    // The fast component decays below 1e-90·atol and is stored as exactly 0 (no subnormals).
    assert_eq!(sol.x_final()[0], 0.0);
}

#[test]
fn failures_are_errors_not_hangs() {
    // y′ = y², y(0) = 1 blows up at t = 1.
    struct Blowup;
    impl OdeSystem for Blowup {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
            d[0] = x[0] * x[0];
            Ok(())
        }
    }
    let r = solve_ode(
        &Blowup,
        0.0,
        &[1.0],
        2.0,
        &Options::new(Method::Radau5, 1e-8, 1e-8),
        &[],
    );
    match r {
        Err(Error::StepSizeUnderflow { t, .. }) | Err(Error::NonFiniteState { t, .. }) => {
            assert!((t - 1.0).abs() < 1e-3, "stopped at {t}")
        }
        other => panic!("expected underflow near t = 1, got {other:?}"),
    }
    // A fixed step far too long for Newton on y′ = y² near the blow-up: a NewtonFailure.
    let r = solve_ode(
        &Blowup,
        0.0,
        &[1.0],
        0.99,
        &Options::fixed(Method::Radau5, 0.9),
        &[],
    );
    assert!(matches!(r, Err(Error::NewtonFailure { .. })), "{r:?}");
    // Step limit.
    let r = solve_ode(
        &VanDerPol,
        0.0,
        &[2.0, 0.0],
        2.0,
        &Options::new(Method::Radau5, 1e-8, 1e-8).max_steps(20),
        &[],
    );
    assert!(
        matches!(r, Err(Error::MaxStepsExceeded { max_steps: 20, .. })),
        "{r:?}"
    );
}

#[test]
fn backward_integration_and_append() {
    // cos, −sin integrated from t = 4 back to 0 must return to (1, 0).
    let x4 = [4f64.cos(), -4f64.sin()];
    let opts = Options::new(Method::Radau5, 1e-9, 1e-11);
    let back = solve_ode(&Harmonic, 4.0, &x4, 0.0, &opts, &[]).unwrap();
    let x = back.x_final();
    // Radau5's internal tolerance 0.1·rtol^{2/3} = 1e-7, over a few periods.
    assert!((x[0] - 1.0).abs() < 1e-6 && x[1].abs() < 1e-6, "{x:?}");
    // Two Radau5 pieces join into one solution with dense output across the joint.
    let a = solve_ode(&Harmonic, 0.0, &[1.0, 0.0], 2.0, &opts, &[]).unwrap();
    let b = solve_ode(&Harmonic, 2.0, a.x_final(), 4.0, &opts, &[]).unwrap();
    let mut joined = a.clone();
    joined.append(&b).unwrap();
    let mut y = [0.0; 2];
    joined.eval(3.0, &mut y).unwrap();
    assert!((y[0] - 3f64.cos()).abs() < 1e-5, "{y:?}");
    let s = joined.stats();
    assert_eq!(s.jacobians, a.stats().jacobians + b.stats().jacobians);
    assert_eq!(
        s.lu_decompositions,
        a.stats().lu_decompositions + b.stats().lu_decompositions
    );
}
