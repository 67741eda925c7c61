//! Simulation speed targets of the simulation issue:
//! case E.1 to t = 60 s at rtol 1e-8 (< 5 ms) and case A.1 to t = 60 s at rtol 1e-10 (< 2 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::cases;
use wobble::simulate::{simulate, HistoryKind, SimOptions};

fn bench(c: &mut Criterion) {
    let e1 = cases::get("E.1").unwrap();
    let opts = SimOptions {
        t_end: 60.0,
        rtol: 1e-8,
        atol: 1e-10,
        ..Default::default()
    };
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
    let a1 = cases::get("A.1").unwrap();
    let opts = SimOptions {
        t_end: 60.0,
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    };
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
