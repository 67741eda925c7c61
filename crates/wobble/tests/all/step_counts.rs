//! The step counts of the reference simulations (the six of `benches/step.rs` and the
//! JiTCDDE comparison's E.1 problem at eight tolerances), pinned: a change of the solver's
//! arithmetic that is meant to be exact (issue 28: the step's cost, not its numbers) must
//! leave every accepted and rejected step and every right-hand-side evaluation where it
//! was. The counts move with the last bit of any stage value: the step-size sequence of
//! these runs is that sensitive (with the system's sin and cos, one ulp added to σ(0) of the
//! E.1 problem below moved its 91 steps at rtol 1e-4 to 102, 107, 102, 101, 116 for one to
//! five ulps, its 209 at 1e-8 to 186 … 199; `examples/e1_peer sensitivity` prints these
//! counts), so a pin holds an arithmetic exactly, not to a tolerance. Pinned at f4a9a07
//! (before issue 28's step work), re-pinned once when the models' sin, cos and asinh became
//! the `libm` crate's (within an ulp of the system's, tests/all/trig.rs; docs/performance.md, "Issue
//! 28, fifth stop"): the counts are those that build's `examples/e1_peer` and
//! `examples/step_costs` print; the reference state at t = 20 s (rtol 1e-13) moved by at
//! most 4e-13 absolute (X by 2e-15 relative; σ and φ, a few 1e-6, by 7e-18).

use wobble::model::ModelKind;
use wobble::noise::{run_one, Disturbance, EnsembleOptions, NoisySkater};
use wobble::simulate::{History, Method, SimProblem};
use wobble::{cases, Params};

/// E.1 from φ(t) = 0.05 sin 3t, σ(t) = 0.15 cos 3t on [−τ, 0], to t = 20 s (the problem of
/// crates/wobble-ode/benches/peers/e1_jitcdde.py and examples/e1_peer.rs).
fn e1_smooth(rtol: f64) -> SimProblem {
    let p = cases::get("E.1").unwrap().params;
    let v = p.V;
    SimProblem::new(ModelKind::DelayedPd, &p)
        .history(History::function(move |t, x, dx| {
            let (s, c) = (3.0 * t).sin_cos();
            x.copy_from_slice(&[0.15 * c, 0.05 * s, v * t, 0.0, 0.0]);
            dx.copy_from_slice(&[-0.45 * s, 0.15 * c, v, 0.0, 0.0]);
        }))
        .initial_state([0.15, 0.0, 0.0, 0.0, 0.0])
        .t_end(20.0)
        .tolerances(rtol, rtol * 1e-2)
        .method(Method::Dop853)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-9)
}

/// E.1 from the smooth history, DOP853 at rtol 1e-3 … 1e-10: (accepted, rejected, rhs
/// evaluations) and the error |ΔX(20)| against the rtol 1e-13 run, as examples/e1_peer
/// printed them (see the module's comment).
#[test]
fn e1_smooth_history_keeps_its_steps_at_every_tolerance() {
    let expected: [(usize, usize, usize, f64); 8] = [
        (72, 0, 1294, 8.990201649794471e-08),
        (102, 0, 1804, 1.3697406586743455e-07),
        (119, 0, 2093, 5.267187930257933e-08),
        (133, 0, 2331, 1.9743758628010255e-08),
        (163, 0, 2841, 2.363464091104106e-09),
        (196, 0, 3402, 1.0630429869706859e-10),
        (247, 0, 4269, 1.404600880050566e-10),
        (312, 0, 5374, 2.589217729109805e-11),
    ];
    let reference = e1_smooth(1e-13).solve().unwrap();
    let xr = reference.solution.x_final().to_vec();
    let x20 = [
        2.919925344082566e-06,
        5.00117608521703e-06,
        39.234834878686875,
        -7.704960895188779,
        -0.20037285425462484,
    ];
    for (got, want) in xr.iter().zip(x20) {
        assert!(close(*got, want), "reference state {xr:?}");
    }
    for (k, (steps, rejected, evals, dx)) in (3..=10).zip(expected) {
        let sim = e1_smooth(10f64.powi(-k)).solve().unwrap();
        let s = sim.stats();
        assert_eq!(
            (s.accepted, s.rejected, s.rhs_evals),
            (steps, rejected, evals),
            "rtol 1e-{k}"
        );
        // |ΔX| is a difference of nearly equal X ≈ 39: 1e-12 of X, not of ΔX
        let got = (sim.solution.x_final()[2] - xr[2]).abs();
        assert!(
            (got - dx).abs() <= 1e-12 * xr[2],
            "rtol 1e-{k}: {got:e} vs {dx:e}"
        );
    }
}

/// The other five simulations of benches/step.rs: accepted steps as docs/performance.md
/// lists them (the two ODE runs, E.1 from the straight-line history, E.1 on damped trucks,
/// one stochastic ensemble run of fixed Heun steps).
#[test]
fn the_step_bench_simulations_keep_their_steps() {
    let a1 = cases::get("A.1").unwrap();
    let e1 = cases::get("E.1").unwrap();
    let mut damped = e1.params;
    damped.c_t = 2.0;
    let runs = [
        (
            "A.1 to 60 s, rtol 1e-8",
            SimProblem::new(a1.model, &a1.params)
                .t_end(60.0)
                .tolerances(1e-8, 1e-10),
            292,
        ),
        (
            "PD skater at E.1 to 20 s",
            SimProblem::new(ModelKind::Pd, &e1.params).t_end(20.0),
            37,
        ),
        (
            "E.1 to 20 s",
            SimProblem::new(e1.model, &e1.params).t_end(20.0),
            202,
        ),
        (
            "E.1 with c_t = 2 to 20 s",
            SimProblem::new(e1.model, &damped).t_end(20.0),
            1042,
        ),
    ];
    for (name, problem, steps) in runs {
        let sim = problem.solve().unwrap();
        assert_eq!(sim.stats().accepted, steps, "{name}: {:?}", sim.stats());
    }
    let mut p = Params::default();
    p.initial.sigma = 0.0;
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.02));
    spec.t_end = 60.0;
    let sys = NoisySkater::new(spec.model, &spec.params, spec.disturbance).unwrap();
    let run = run_one(&sys, &spec, 0).unwrap();
    assert_eq!(run.steps, 6123, "stochastic run");
}
