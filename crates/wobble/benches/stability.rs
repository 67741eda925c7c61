//! The linear stability verdict at one parameter point (`wobble::linear::stability`), the
//! Rust side of the Python package's per-call overhead (crates/wobble-py/bench/bench.py).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::{linear, ModelKind};

fn bench(c: &mut Criterion) {
    let mut p = wobble::cases::get("E.1").expect("case E.1").params;
    p.V = 3.0;
    let mut g = c.benchmark_group("stability_one_point");
    for kind in [ModelKind::Pd, ModelKind::DelayedPd] {
        g.bench_function(kind.name(), |b| {
            b.iter(|| linear::stability(black_box(kind), black_box(&p)).expect("stability"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
