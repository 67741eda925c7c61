//! Basin maps with separate reflex delays τ_P ≠ τ_D (issue 27): each push is a simulation
//! of m_c = p φ(t − τ_P) + d σ(t − τ_D) (several constant delays, the simulation's own
//! path) to the horizon, and each cell's linear verdict the two-delay one.
//!
//! Checked: at τ_P = τ_D = τ the map is the one-delay map bit for bit (both delays set
//! explicitly); at τ_P ≠ τ_D every bracket against direct simulations by another route —
//! the same law written as terms (`SimProblem::controller`, the `Controller` trait's path)
//! at tolerances 10⁴ times tighter — just inside and just outside it, and every verdict
//! against the two-delay stability report (the argument-principle count); a point stable
//! with one delay but not with the two is linearly unstable in the map, and a small push
//! there grows as its rightmost root says.

use std::sync::Arc;
use wobble::basin::{basin_map, safe_push, BasinOptions, PushOptions, PushStatus};
use wobble::controller::{Signal, Term, TermsLaw};
use wobble::linear::Verdict;
use wobble::model::ModelKind;
use wobble::simulate::{Ending, HistoryKind, SimOptions, SimProblem};
use wobble::sweep::SweepAxis;
use wobble::{cases, Params};

const DPD: ModelKind = ModelKind::DelayedPd;

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

fn with_delays(p: &Params, tau_p: f64, tau_d: f64) -> Params {
    let mut q = *p;
    q.tau_P = Some(tau_p);
    q.tau_D = Some(tau_d);
    q.validate().unwrap();
    q
}

fn map(p: Params, horizon: f64) -> wobble::basin::BasinMap {
    let axis = |s: &str| SweepAxis::parse(s).unwrap();
    let mut spec = BasinOptions::new(DPD, p, axis("V:1.95:2.05:2"), axis("P:48:52:2")).unwrap();
    spec.push.horizon = horizon;
    basin_map(&spec, &|_, _| {}).unwrap()
}

/// τ_P = τ_D = τ, given explicitly, is the one-delay skater (`Params::separate_delays`):
/// the map's cells — brackets, fall times, statuses, simulation counts, verdicts,
/// abscissae — are the one-delay map's bit for bit (its early capture included).
#[test]
fn equal_delays_are_the_one_delay_map_bit_for_bit() {
    let one = map(e1(), 10.0);
    let two = map(with_delays(&e1(), 0.294, 0.294), 10.0);
    assert_eq!(format!("{:?}", one.cells), format!("{:?}", two.cells));
    assert!(one
        .cells
        .iter()
        .any(|c| c.push.status == PushStatus::Bracketed));
}

/// A push of `size` rad/s at `p` (separate delays) through the terms law
/// {P φ(t − τ_P), D σ(t − τ_D)} at rtol 1e-9, atol 1e-12: whether it fell within `horizon`.
fn falls_by_terms(p: &Params, size: f64, horizon: f64) -> bool {
    let (tp, td) = p.separate_delays().unwrap();
    let term = |gain, signal, delay| Term {
        gain,
        signal,
        delay,
    };
    let law = TermsLaw::from_torque_gains(
        &[term(p.P, Signal::Phi, tp), term(p.D, Signal::Sigma, td)],
        p.s_t,
    )
    .unwrap();
    let mut q = *p;
    // the law replaces the parameters' own (tau_P, tau_D are its delays now)
    q.tau_P = None;
    q.tau_D = None;
    q.initial.sigma = size;
    q.validate().unwrap();
    let mut opts = SimOptions::default().t_end(horizon);
    opts.rtol = 1e-9;
    opts.atol = 1e-12;
    let sim = SimProblem::new(DPD, &q)
        .options(opts)
        .history(HistoryKind::StraightLine)
        .controller(Arc::new(law))
        .solve()
        .unwrap();
    matches!(sim.ending, Ending::Fell { .. })
}

/// τ_P = 0.2 s, τ_D = 0.25 s (stable: the critical τ_D at τ_P = 0.2 s is 0.3018 s,
/// docs/controllers.md): each cell's verdict is the two-delay report's, and each bracket
/// [safe, fall] of width w holds against direct simulations by the terms law at tolerances
/// 10⁴ times tighter: safe − w/8 survives the horizon, fall + w/8 falls.
#[test]
fn two_delay_brackets_hold_against_direct_simulations() {
    let horizon = 10.0;
    let p = with_delays(&e1(), 0.2, 0.25);
    let m = map(p, horizon);
    let mut bracketed = 0;
    for j in 0..2 {
        for i in 0..2 {
            let q = m.spec.params_at(i, j).unwrap();
            let c = m.cell(i, j);
            let s = wobble::linear::stability(DPD, &q).unwrap();
            assert_eq!(c.verdict, Some(s.verdict), "({i}, {j})");
            if c.push.status != PushStatus::Bracketed {
                continue;
            }
            bracketed += 1;
            let w = c.push.fall - c.push.safe;
            assert!(w > 0.0 && w < 0.01, "{:?}", c.push);
            assert!(
                !falls_by_terms(&q, c.push.safe - w / 8.0, horizon),
                "({i}, {j}): {} survives",
                c.push.safe
            );
            assert!(
                falls_by_terms(&q, c.push.fall + w / 8.0, horizon),
                "({i}, {j}): {} falls",
                c.push.fall
            );
        }
    }
    assert!(bracketed >= 2, "{:?}", m.cells);
    // the two delays matter: the one-delay map (τ = 0.294 s) has other brackets
    let one = map(e1(), horizon);
    assert_ne!(
        format!(
            "{:?}",
            one.cells.iter().map(|c| c.push.safe).collect::<Vec<_>>()
        ),
        format!(
            "{:?}",
            m.cells.iter().map(|c| c.push.safe).collect::<Vec<_>>()
        )
    );
}

/// E.1 is stable with one delay τ = 0.294 s but not with τ_P = 0.1 s, τ_D = 0.33 s (past
/// the critical τ_D = 0.2966 s at τ_P = 0.1 s, docs/controllers.md): its safe push is 0,
/// linearly unstable, without a simulation; and a small push there grows as
/// e^{Re λ₁ t}: by more than e over 3/Re λ₁ (the rightmost root of the report).
#[test]
fn a_point_unstable_only_with_two_delays_has_no_safe_push() {
    assert_eq!(
        wobble::linear::stability(DPD, &e1()).unwrap().verdict,
        Verdict::AsymptoticallyStable
    );
    let p = with_delays(&e1(), 0.1, 0.33);
    let s = wobble::linear::stability(DPD, &p).unwrap();
    assert!(
        s.unstable_root_count.unwrap() >= 2,
        "{:?}",
        s.unstable_root_count
    );
    let r = safe_push(DPD, &p, &PushOptions::default()).unwrap();
    assert_eq!(r.status, PushStatus::LinearlyUnstable);
    assert_eq!((r.safe, r.simulations), (0.0, 0));
    let rate = s.rightmost_roots[0].re;
    assert!(rate > 0.0);
    let t_end = 3.0 / rate;
    let mut q = p;
    q.initial.sigma = 1e-4;
    let sim = wobble::simulate::simulate(
        DPD,
        &q,
        &SimOptions::default().t_end(t_end),
        HistoryKind::StraightLine,
    )
    .unwrap();
    let smp = sim.sample(4001).unwrap();
    let peak = |a: f64, b: f64| {
        smp.t
            .iter()
            .zip(&smp.phi)
            .filter(|(t, _)| (a..=b).contains(*t))
            .fold(0.0f64, |m, (_, f)| m.max(f.abs()))
    };
    let (early, late) = (peak(0.0, 0.2 * t_end), peak(0.8 * t_end, t_end));
    assert!(
        late > std::f64::consts::E * early,
        "grows: {early} → {late} (Re λ₁ = {rate} 1/s)"
    );
}
