//! Speed target of the basin maps: 200 × 200 points, each a bisection of about 12
//! simulations to 20 s, in ≤ 2 minutes on 2 cores, i.e. ≤ 6 ms of one core per point.
//!
//! One point = `safe_push` at a linearly stable point where the search brackets the
//! threshold (12 simulations): case E.1, and τ = 0.1 s, V = 3 m/s, P = 60 N m (a point with
//! a large basin, most of its pushes survive to the horizon — the expensive kind).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::basin::{push, safe_push, PushOptions};
use wobble::{cases, ModelKind};

fn bench(c: &mut Criterion) {
    let o = PushOptions::default();
    let e1 = cases::get("E.1").unwrap().params;
    c.bench_function("basin: safe_push at E.1 (12 simulations to 20 s)", |b| {
        b.iter(|| safe_push(ModelKind::DelayedPd, black_box(&e1), &o).unwrap())
    });
    let mut big = e1;
    big.tau = 0.1;
    big.V = 3.0;
    big.P = 60.0;
    c.bench_function(
        "basin: safe_push at tau 0.1, V 3, P 60 (12 simulations to 20 s)",
        |b| b.iter(|| safe_push(ModelKind::DelayedPd, black_box(&big), &o).unwrap()),
    );
    c.bench_function("basin: one surviving push at E.1 (sigma 0.1, 20 s)", |b| {
        b.iter(|| push(ModelKind::DelayedPd, black_box(&e1), &o, 0.1).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
