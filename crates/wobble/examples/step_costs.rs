//! The cost of a step of each kind of model, in process: the six simulations of
//! `benches/step.rs`, each solved `N` times (default 300), the best wall time divided by
//! its accepted steps. Best-of-N rather than criterion's median, so that a machine loaded
//! by other work still shows the cost of an undisturbed run (issue 28).
//!
//! `cargo run --release -p wobble --example step_costs [N] [FILTER]`: only the runs whose
//! name contains FILTER (for instruction counts of one model under
//! `valgrind --tool=callgrind`: the difference of two N divided by the steps).
//! Prints the work counters and a checksum of the final states (a change meant to be
//! exact must leave it equal).

use std::time::Instant;
use wobble::model::ModelKind;
use wobble::noise::{run_one, Disturbance, EnsembleOptions, NoisySkater};
use wobble::simulate::{History, Method, SimProblem};
use wobble::{cases, Params};

fn best_of(n: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    best
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(300);
    let filter = std::env::args().nth(2).unwrap_or_default();
    let a1 = cases::get("A.1").unwrap();
    let e1 = cases::get("E.1").unwrap();
    let p = e1.params;
    let v = p.V;
    let smooth = SimProblem::new(ModelKind::DelayedPd, &p)
        .history(History::function(move |t, x, dx| {
            let (s, c) = (3.0 * t).sin_cos();
            x.copy_from_slice(&[0.15 * c, 0.05 * s, v * t, 0.0, 0.0]);
            dx.copy_from_slice(&[-0.45 * s, 0.15 * c, v, 0.0, 0.0]);
        }))
        .initial_state([0.15, 0.0, 0.0, 0.0, 0.0])
        .t_end(20.0)
        .tolerances(1e-3, 1e-5)
        .method(Method::Dop853);
    let mut damped = e1.params;
    damped.c_t = 2.0;
    let runs = [
        (
            "ode: A.1 to 60 s, rtol 1e-8",
            SimProblem::new(a1.model, &a1.params)
                .t_end(60.0)
                .tolerances(1e-8, 1e-10),
        ),
        (
            "ode: PD skater at E.1 to 20 s",
            SimProblem::new(ModelKind::Pd, &e1.params).t_end(20.0),
        ),
        ("neutral: E.1 smooth history, rtol 1e-3", smooth),
        (
            "neutral: E.1 to 20 s, rtol 1e-8",
            SimProblem::new(e1.model, &e1.params).t_end(20.0),
        ),
        (
            "damped-retarded: E.1 with c_t = 2",
            SimProblem::new(e1.model, &damped).t_end(20.0),
        ),
    ];
    for (name, problem) in runs {
        if !name.contains(filter.as_str()) {
            continue;
        }
        let sim = problem.solve().unwrap();
        let s = sim.stats();
        let x = sim.solution.x_final().to_vec();
        let best = best_of(n, || {
            std::hint::black_box(problem.solve().unwrap());
        });
        println!(
            "{name:42} {:5} steps {:6} rhs  {:7.3} µs/step  x(t_end) {x:?}",
            s.accepted,
            s.rhs_evals,
            1e6 * best / s.accepted as f64
        );
    }
    if !"stochastic: Heun".contains(filter.as_str()) {
        return;
    }
    let mut q = Params::default();
    q.initial.sigma = 0.0;
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, q, Disturbance::white(0.02));
    spec.t_end = 60.0;
    let sys = NoisySkater::new(spec.model, &spec.params, spec.disturbance).unwrap();
    let one = run_one(&sys, &spec, 0).unwrap();
    let steps = one.steps;
    let best = best_of(n.div_ceil(10), || {
        std::hint::black_box(run_one(&sys, &spec, 0).unwrap());
    });
    println!(
        "{:42} {steps:5} steps             {:7.3} µs/step  fell at {:?}, means {:?}",
        "stochastic: Heun h = τ/30 to 60 s",
        1e6 * best / steps as f64,
        one.fell_at,
        one.means
    );
}
