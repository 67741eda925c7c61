//! The cost of one integration step of each kind of model (issue 28 item 1): criterion
//! times a whole run and divides by its accepted steps (`Throughput::Elements`), so the
//! `thrpt` line reads in steps per second and `time / steps` is the cost of a step with
//! everything a run does per step (stages, lag look-ups, dense output, events, error
//! control) and its fixed cost spread over the steps.
//!
//! - ode: the self-balancing board A.1 (3 states, DOP853 at rtol 1e-8) and the PD skater at
//!   the parameters of E.1 (5 states, with the singular-surface event);
//! - neutral: the delayed PD skater E.1, from the smooth history φ = 0.05 sin 3t,
//!   σ = 0.15 cos 3t to t = 20 s at rtol 1e-3 (the problem of the JiTCDDE comparison,
//!   crates/wobble-ode/benches/peers/e1_jitcdde.py) and from the straight-line history at
//!   rtol 1e-8;
//! - damped-retarded: E.1 on damped trucks (c_t = 2 N m s: β a state, 6 states, retarded);
//! - stochastic: one run of the ensemble (E.1 at rest, white noise q = 0.02, Heun steps of
//!   τ/30 to 60 s).
//!
//! `cargo bench -p wobble --bench step -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use wobble::model::ModelKind;
use wobble::noise::{run_one, Disturbance, EnsembleOptions, NoisySkater};
use wobble::simulate::{History, Method, SimProblem};
use wobble::{cases, Params};

/// E.1 from φ(t) = 0.05 sin 3t, σ(t) = 0.15 cos 3t on [−τ, 0], to t = 20 s.
fn e1_smooth(rtol: f64, atol: f64) -> SimProblem {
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
        .tolerances(rtol, atol)
        .method(Method::Dop853)
}

fn bench_problem(c: &mut Criterion, group: &str, name: &str, problem: SimProblem) {
    let sim = problem.solve().unwrap();
    let s = sim.stats();
    println!(
        "{group}/{name}: {:?}, {} steps, {} rejected, {} rhs evals",
        sim.solution.method(),
        s.accepted,
        s.rejected,
        s.rhs_evals
    );
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(s.accepted as u64));
    g.bench_function(name, |b| b.iter(|| black_box(&problem).solve().unwrap()));
    g.finish();
}

fn bench(c: &mut Criterion) {
    let a1 = cases::get("A.1").unwrap();
    bench_problem(
        c,
        "step/ode",
        "A.1 to 60 s, rtol 1e-8",
        SimProblem::new(a1.model, &a1.params)
            .t_end(60.0)
            .tolerances(1e-8, 1e-10),
    );
    let e1 = cases::get("E.1").unwrap();
    bench_problem(
        c,
        "step/ode",
        "PD skater at E.1 to 20 s, rtol 1e-8",
        SimProblem::new(ModelKind::Pd, &e1.params).t_end(20.0),
    );
    bench_problem(
        c,
        "step/neutral",
        "E.1 smooth history to 20 s, DOP853 rtol 1e-3",
        e1_smooth(1e-3, 1e-3 * 1e-2),
    );
    bench_problem(
        c,
        "step/neutral",
        "E.1 to 20 s, rtol 1e-8",
        SimProblem::new(e1.model, &e1.params).t_end(20.0),
    );
    let mut damped = e1.params;
    damped.c_t = 2.0;
    bench_problem(
        c,
        "step/damped-retarded",
        "E.1 with c_t = 2 to 20 s, rtol 1e-8",
        SimProblem::new(e1.model, &damped).t_end(20.0),
    );

    let mut p = Params::default();
    p.initial.sigma = 0.0;
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.02));
    spec.t_end = 60.0;
    let sys = NoisySkater::new(spec.model, &spec.params, spec.disturbance).unwrap();
    let run = run_one(&sys, &spec, 0).unwrap();
    println!(
        "step/stochastic: {:?} steps of h = {} s, fell at {:?}",
        run.steps, spec.h, run.fell_at
    );
    let mut g = c.benchmark_group("step/stochastic");
    g.throughput(Throughput::Elements(run.steps as u64));
    g.bench_function("E.1 at rest, q = 0.02, Heun to 60 s", |b| {
        b.iter(|| run_one(black_box(&sys), &spec, 0).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
