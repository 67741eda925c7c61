//! Speed target of the basin maps: 200 × 200 points, each a bisection of about 12
//! simulations to 20 s, in ≤ 2 minutes on 2 cores, i.e. ≤ 6 ms of one core per point.
//!
//! One point = `safe_push` at a linearly stable point where the search brackets the
//! threshold (12 simulations): case E.1, and τ = 0.1 s, V = 3 m/s, P = 60 N m (a point with
//! a large basin, most of its pushes survive to the horizon — the expensive kind), and a
//! row of a map with and without the warm start.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::basin::{basin_map, push, safe_push, BasinOptions, PushOptions};
use wobble::sweep::SweepAxis;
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
    // the early stop (PushOptions::capture) against the run to the horizon
    c.bench_function(
        "basin: one surviving push at E.1 (sigma 0.1, early stop)",
        |b| b.iter(|| push(ModelKind::DelayedPd, black_box(&e1), &o, 0.1).unwrap()),
    );
    let to_horizon = PushOptions::default().capture(0.0);
    c.bench_function(
        "basin: one surviving push at E.1 (sigma 0.1, to 20 s)",
        |b| b.iter(|| push(ModelKind::DelayedPd, black_box(&e1), &to_horizon, 0.1).unwrap()),
    );
    // two rows of 25 points near the timing map of docs/performance.md (τ = 0.1 s, P = 90 N m,
    // V from 2.3 to 3.3 m/s, D = 19 and 21 N m s, σ(0) up to 6 rad/s), one thread: warm start against the full
    // search at every point
    let mut p = e1;
    p.tau = 0.1;
    p.P = 90.0;
    for warm_start in [true, false] {
        let mut spec = BasinOptions::new(
            ModelKind::DelayedPd,
            p,
            SweepAxis::new("V", 2.3, 3.3, 25).unwrap(),
            SweepAxis::new("D", 19.0, 21.0, 2).unwrap(),
        )
        .unwrap();
        spec.push = PushOptions::default()
            .max_push(Some(6.0))
            .warm_start(warm_start);
        spec.threads = Some(1);
        let name = if warm_start {
            "warm start"
        } else {
            "full search"
        };
        c.bench_function(&format!("basin: 25 × 2 points, {name}"), |b| {
            b.iter(|| basin_map(black_box(&spec), &|_, _| {}).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
