//! Simulation speed targets of the simulation issue:
//! case E.1 to t = 60 s at rtol 1e-8 (< 5 ms) and case A.1 to t = 60 s at rtol 1e-10 (< 2 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::cases;
use wobble::simulate::{simulate, History, HistoryKind, SimOptions, SimProblem};

fn bench(c: &mut Criterion) {
    let e1 = cases::get("E.1").unwrap();
    let opts = SimOptions::default().t_end(60.0).rtol(1e-8).atol(1e-10);
    c.bench_function("simulate E.1 to 60 s, rtol 1e-8 (neutral DDE)", |b| {
        b.iter(|| {
            simulate(
                e1.model,
                black_box(&e1.params),
                &opts,
                HistoryKind::StraightLine,
            )
            .unwrap()
        })
    });
    // the problem object: a history function (the custom_history example's) and a
    // continued run; compare with the thesis-case call above
    let v = e1.params.V;
    let custom = SimProblem::new(e1.model, &e1.params)
        .options(opts.clone())
        .history(History::function(move |t, x, dx| {
            let (s, c) = (3.0 * t).sin_cos();
            x.copy_from_slice(&[0.15 * c, 0.05 * s, v * t, 0.0, 0.0]);
            dx.copy_from_slice(&[-0.45 * s, 0.15 * c, v, 0.0, 0.0]);
        }))
        .initial_state([0.15, 0.0, 0.0, 0.0, 0.0]);
    c.bench_function(
        "SimProblem E.1 from a history function to 60 s, rtol 1e-8",
        |b| b.iter(|| black_box(&custom).solve().unwrap()),
    );
    let half = SimProblem::new(e1.model, &e1.params)
        .options(opts.clone())
        .t_end(30.0)
        .solve()
        .unwrap();
    c.bench_function("E.1 continued from 30 s to 60 s, rtol 1e-8", |b| {
        b.iter(|| black_box(&half).continue_to(60.0).unwrap())
    });
    // Issue 18: cost per step flat on long runs (σ, φ decay; once they are below
    // 1e-90·atol they are stored as 0 rather than sinking into slow subnormal numbers)
    let mut long = c.benchmark_group("E.1 long runs, rtol 1e-8");
    long.sample_size(10);
    for t_end in [20.0, 200.0, 2000.0, 20000.0] {
        let o = opts.clone().t_end(t_end);
        long.bench_function(format!("to {t_end} s"), |b| {
            b.iter(|| {
                simulate(
                    e1.model,
                    black_box(&e1.params),
                    &o,
                    HistoryKind::StraightLine,
                )
                .unwrap()
            })
        });
    }
    long.finish();
    let a1 = cases::get("A.1").unwrap();
    let opts = SimOptions::default().t_end(60.0).rtol(1e-10).atol(1e-12);
    c.bench_function(
        "simulate A.1 to 60 s, rtol 1e-10 (self-balancing ODE)",
        |b| {
            b.iter(|| {
                simulate(
                    a1.model,
                    black_box(&a1.params),
                    &opts,
                    HistoryKind::StraightLine,
                )
                .unwrap()
            })
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
