//! Simulation as a problem object: a user history (the `custom_history` example) against an
//! independent integration through `wobble_ode` directly, the convenience call against the
//! same history given as a function, a continued run against one run, a previous run as
//! history, user events, the τ = 0 rule and bad input.

// the example, compiled once into this test binary by `examples.rs`
use crate::examples::custom_history_example as custom_history;

use wobble::cases;
use wobble::executor::map_indexed;
use wobble::model::{Controlled, EquationsOfMotion, Lag, TorqueSource};
use wobble::simulate::{
    simulate, Direction, Ending, History, HistoryKind, SimError, SimEvent, SimOptions, SimProblem,
};
use wobble::{ModelKind, Params};
use wobble_ode::{solve_neutral, Method, NeutralDdeSystem, Options, RhsError};

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

/// The delayed skater written against `wobble_ode` by hand (no `wobble::simulate` code).
struct Raw(Controlled);

impl NeutralDdeSystem for Raw {
    fn dim(&self) -> usize {
        5
    }
    fn delay(&self) -> f64 {
        self.0.delay()
    }
    fn rhs(
        &self,
        t: f64,
        x: &[f64],
        x_tau: &[f64],
        dx_tau: &[f64],
        dxdt: &mut [f64],
    ) -> Result<(), RhsError> {
        let lag = Lag {
            x: x_tau,
            dx: dx_tau,
        };
        self.0
            .rhs(t, x, Some(lag), dxdt)
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

/// The example's final state (rtol 1e-10, DOP853, through SimProblem) against the same
/// problem solved with wobble_ode directly at rtol 1e-12: agreement to 1e-8 relative
/// (the neutral solver's error stays below 5·rtol, `wobble-ode/tests/all/neutral.rs`).
#[test]
fn custom_history_matches_an_independent_integration() {
    let sim = custom_history::run().unwrap();
    assert_eq!(sim.ending, Ending::Completed);
    assert_eq!(sim.t_final(), 20.0);
    let p = e1();
    let raw = Raw(Controlled::new(&p, TorqueSource::DelayedPd).unwrap());
    let v = p.V;
    let hist = |t: f64, x: &mut [f64], dx: &mut [f64]| {
        let (s, c) = (3.0 * t).sin_cos();
        x.copy_from_slice(&[0.15 * c, 0.05 * s, v * t, 0.0, 0.0]);
        dx.copy_from_slice(&[-0.45 * s, 0.15 * c, v, 0.0, 0.0]);
    };
    let x0 = [0.15, 0.0, 0.0, 0.0, 0.0];
    let reference = solve_neutral(
        &raw,
        &hist,
        0.0,
        &x0,
        20.0,
        &Options::new(Method::Dop853, 1e-12, 1e-14),
        &[],
    )
    .unwrap();
    let (a, b) = (sim.solution.x_final(), reference.x_final());
    assert!(close(a, b, 1e-8), "{a:?} vs {b:?}");
    // E.1 is stable: the wobble of the history dies out (|φ| < 1e-3 at t = 20)
    assert!(a[1].abs() < 1e-3, "φ(20) = {}", a[1]);
}

/// The thesis-case call and a SimProblem with the straight-line history (E.0.1) written as
/// a function give the same numbers, bit for bit.
#[test]
fn straight_line_history_as_a_function_is_the_same_run() {
    let p = e1();
    let opts = SimOptions::default();
    let a = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
    let x0 = ModelKind::DelayedPd.build(&p).unwrap().initial_state(&p);
    let v = p.V;
    let b = SimProblem::new(ModelKind::DelayedPd, &p)
        .history(History::function(move |t, x, dx| {
            x.copy_from_slice(&[0.0, 0.0, x0[2] + v * t, x0[3], x0[4]]);
            dx.copy_from_slice(&[0.0, 0.0, v, 0.0, 0.0]);
        }))
        .solve()
        .unwrap();
    assert_eq!(a.solution.t(), b.solution.t());
    assert_eq!(a.solution.x_final(), b.solution.x_final());
    assert_eq!(a.sample(200).unwrap(), b.sample(200).unwrap());
}

/// A run to 10 s continued to 20 s agrees with one run to 20 s (to the tolerance: the step
/// sequences differ after 10 s), covers [0, 20] with one dense output and equals its first
/// part on [0, 10] exactly.
#[test]
fn a_continued_run_matches_one_run() {
    let p = e1();
    let opts = SimOptions::default().rtol(1e-10).atol(1e-12);
    let one = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
    let first = SimProblem::new(ModelKind::DelayedPd, &p)
        .options(opts.clone())
        .t_end(10.0)
        .solve()
        .unwrap();
    let both = first.continue_to(20.0).unwrap();
    assert_eq!(both.t_start(), 0.0);
    assert_eq!(both.t_final(), 20.0);
    assert_eq!(both.state(7.3).unwrap(), first.state(7.3).unwrap());
    for t in [12.0, 15.5, 20.0] {
        let (a, b) = (both.state(t).unwrap(), one.state(t).unwrap());
        assert!(close(&a, &b, 1e-8), "t = {t}: {a:?} vs {b:?}");
    }
    assert_eq!(both.outcome(), one.outcome());
    assert!(both.stats().accepted > first.stats().accepted);
    // continuing again, and bad requests
    assert_eq!(both.continue_to(25.0).unwrap().t_final(), 25.0);
    assert!(matches!(
        both.continue_to(15.0),
        Err(SimError::InvalidOption { field: "t_end", .. })
    ));
}

/// A previous run as history, shifted to start at 0 from its final state, is the
/// continuation shifted by the previous run's length (the equations are autonomous).
#[test]
fn a_previous_run_as_history_is_the_shifted_continuation() {
    let p = e1();
    let opts = SimOptions::default().t_end(10.0).rtol(1e-10).atol(1e-12);
    let first = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
    let cont = first.continue_to(15.0).unwrap();
    let next = SimProblem::new(ModelKind::DelayedPd, &p)
        .options(opts)
        .t_end(5.0)
        .history(History::from(first.clone()))
        .solve()
        .unwrap();
    assert_eq!(next.solution.t()[0], 0.0);
    assert_eq!(next.solution.state(0).unwrap(), first.solution.x_final());
    for t in [1.0, 2.5, 5.0] {
        let (a, b) = (next.state(t).unwrap(), cont.state(10.0 + t).unwrap());
        assert!(close(&a, &b, 1e-8), "t = {t}: {a:?} vs {b:?}");
    }
}

/// With the start time at the previous run's final time, a previous run as history is its
/// continuation in absolute time: it starts at 10 s from the final state and agrees with
/// `continue_to` to the tolerance (the step sequences differ); a start time at or after
/// t_end is refused.
#[test]
fn a_previous_run_from_its_final_time_is_the_continuation() {
    let p = e1();
    let opts = SimOptions::default().t_end(10.0).rtol(1e-10).atol(1e-12);
    let first = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
    let cont = first.continue_to(15.0).unwrap();
    let next = SimProblem::new(ModelKind::DelayedPd, &p)
        .options(opts.clone())
        .t_end(15.0)
        .start_time(first.t_final())
        .history(History::from(first.clone()))
        .solve()
        .unwrap();
    assert_eq!(next.t_start(), 10.0);
    assert_eq!(next.t_final(), 15.0);
    assert_eq!(next.solution.state(0).unwrap(), first.solution.x_final());
    for t in [10.5, 12.5, 15.0] {
        let (a, b) = (next.state(t).unwrap(), cont.state(t).unwrap());
        assert!(close(&a, &b, 1e-8), "t = {t}: {a:?} vs {b:?}");
    }
    // the lag of the first τ after t0 reads the previous run: M_c is continuous at 10 s
    let (a, b) = (next.sample(2).unwrap(), cont.sample(4).unwrap());
    assert_eq!((a.t[0], b.t[2]), (10.0, 10.0));
    assert!((a.m_c[0] - b.m_c[2]).abs() <= 1e-8 * (1.0 + b.m_c[2].abs()));
    let bad = SimProblem::new(ModelKind::DelayedPd, &p)
        .options(opts)
        .start_time(10.0)
        .solve();
    assert!(
        matches!(bad, Err(SimError::InvalidOption { field: "t_end", .. })),
        "{bad:?}"
    );
}

/// A terminal user event stops the run where g = 0, with its index; a non-terminal one is
/// only recorded.
#[test]
fn user_events() {
    let p = e1();
    // E.1 starts with σ(0) = 0.1: φ rises through 0.01 rad early
    let sim = SimProblem::new(ModelKind::DelayedPd, &p)
        .event(SimEvent::new(|_t, x| x[1] + 10.0)) // never
        .event(
            SimEvent::new(|_t, x| x[1] - 0.01)
                .direction(Direction::Rising)
                .terminal(),
        )
        .solve()
        .unwrap();
    let Ending::Event { index, t } = sim.ending else {
        panic!("ended {:?}", sim.ending)
    };
    assert_eq!(index, 1);
    assert!(t > 0.0 && t < 1.0, "t = {t}");
    assert!((sim.solution.x_final()[1] - 0.01).abs() < 1e-9);
    let hits = sim.events();
    assert_eq!(hits.len(), 1);
    assert_eq!((hits[0].index, hits[0].t), (1, t));
    assert!(
        sim.continue_to(30.0).is_err(),
        "a run stopped by an event does not continue"
    );
}

/// The delayed skater at τ = 0 runs the PD skater's equations (3.3.5): same states and
/// outputs as the PD model, M_c included.
#[test]
fn delayed_skater_at_zero_delay_is_the_pd_skater() {
    let mut p = e1();
    p.tau = 0.0;
    let opts = SimOptions::default();
    let d = simulate(ModelKind::DelayedPd, &p, &opts, HistoryKind::StraightLine).unwrap();
    let pd = simulate(ModelKind::Pd, &p, &opts, HistoryKind::StraightLine).unwrap();
    assert_eq!(d.kind, ModelKind::DelayedPd);
    assert_eq!(d.model().kind(), ModelKind::Pd);
    assert_eq!(ModelKind::DelayedPd.effective(&p), ModelKind::Pd);
    let (a, b) = (d.sample(100).unwrap(), pd.sample(100).unwrap());
    assert_eq!(a, b);
    assert!(a.m_c.iter().all(|m| m.is_finite()));
}

/// Bad input is a typed error naming the field.
#[test]
fn bad_problems_are_refused() {
    let p = e1();
    let e = SimProblem::new(ModelKind::DelayedPd, &p)
        .initial_state([0.1, 0.0])
        .solve()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SimError::InvalidOption {
                field: "initial_state",
                ..
            }
        ),
        "{e}"
    );
    let e = SimProblem::new(ModelKind::DelayedPd, &p)
        .initial_state([f64::NAN, 0.0, 0.0, 0.0, 0.0])
        .solve()
        .unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    let other = simulate(
        ModelKind::SelfBalancing,
        &p,
        &SimOptions::default().t_end(1.0),
        HistoryKind::StraightLine,
    )
    .unwrap();
    let e = SimProblem::new(ModelKind::DelayedPd, &p)
        .history(History::from(other))
        .initial_state([0.0; 5])
        .solve()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SimError::InvalidOption {
                field: "history",
                ..
            }
        ),
        "{e}"
    );
    let e: wobble::Error = SimProblem::new(ModelKind::Pd, &p)
        .tolerances(0.0, 1e-9)
        .solve()
        .unwrap_err()
        .into();
    assert_eq!(
        e.to_string(),
        "rtol = 0: a finite number with 2.220446e-14 ≤ rtol < 1"
    );
}

/// The executor places results by index: the same output for 1 and 3 threads.
#[test]
fn the_executor_is_deterministic() {
    let f = |i: usize| (0..=i).map(|k| (k as f64).sqrt()).sum::<f64>();
    let a = map_indexed(200, Some(1), &f).unwrap();
    let b = map_indexed(200, Some(3), &f).unwrap();
    assert_eq!(a, b);
    assert_eq!(a[3], 1.0 + 2f64.sqrt() + 3f64.sqrt());
    assert!(map_indexed(3, Some(0), &f).is_err());
}

/// Issue 12: a run that needs more steps than it may store is refused before any work,
/// with the estimate: for the delayed skater at least (t_end − t0)/τ steps (every
/// multiple of τ is a step boundary), for an ODE model at least t_end·|λ|max/7 (the
/// explicit methods' stability bound on h|λ|). `--t-end 1e12` ran 268 s before failing.
#[test]
fn runs_needing_more_steps_than_allowed_are_refused_up_front() {
    let p = Params::default();
    let long = SimProblem::new(ModelKind::DelayedPd, &p).t_end(1e12);
    let (steps, why) = long.min_steps();
    assert_eq!(steps, 1e12 / 0.294, "{why}");
    let e = long.solve().unwrap_err();
    assert!(
        matches!(e, SimError::InvalidOption { field: "t_end", .. }),
        "{e}"
    );
    assert!(e.to_string().contains("3.401361e12 steps"), "{e}");
    let mut q = p;
    q.tau = 1e-9;
    let (steps, _) = SimProblem::new(ModelKind::DelayedPd, &q).min_steps();
    assert!((steps - 2e10).abs() < 1.0, "20 s / 1e-9 s: {steps}");
    // the PD skater: |λ|max is the largest modulus of its characteristic roots (3.3.10)
    let pd = SimProblem::new(ModelKind::Pd, &p).t_end(1e12);
    let lam = wobble::linear::stability(ModelKind::Pd, &p)
        .unwrap()
        .rightmost_roots
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let (steps, _) = pd.min_steps();
    assert!(
        (steps - 1e12 * lam / 7.0).abs() <= 1e-9 * steps,
        "{steps} vs {lam}"
    );
    assert!(pd.solve().is_err());
    // the default run is far inside the limit, and runs
    let (steps, _) = SimProblem::new(ModelKind::DelayedPd, &p).min_steps();
    assert!((steps - 20.0 / 0.294).abs() < 1e-9);
    // a start at or past the fall is refused unless the run does not stop at falls
    let mut fallen = p;
    fallen.initial.phi = std::f64::consts::FRAC_PI_2;
    let e = SimProblem::new(ModelKind::Pd, &fallen).solve().unwrap_err();
    assert!(
        matches!(
            e,
            SimError::InvalidOption {
                field: "initial.phi",
                ..
            }
        ),
        "{e}"
    );
    SimProblem::new(ModelKind::Pd, &fallen)
        .stop_at_fall(false)
        .t_end(0.1)
        .solve()
        .unwrap();
    let e = SimProblem::new(ModelKind::Pd, &p)
        .tolerances(10.0, 1e-10)
        .solve()
        .unwrap_err();
    assert!(
        matches!(e, SimError::InvalidOption { field: "rtol", .. }),
        "{e}"
    );
}
