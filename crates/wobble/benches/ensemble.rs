//! Speed target of issue 17: an ensemble of 10 000 runs of the delayed skater to 60 s in
//! ≤ 20 s on this machine (2 cores).
//!
//! Cost law: runs × (T/h) Heun steps (2 drift evaluations, 1 normal each); a run that falls
//! stops early. Measured here: 1000 runs at Table E.1 at rest, q = 0.02 (no run falls, so
//! every run is the full 60 s: 6123 steps of h = τ/30), on 1 thread and on 2; the full
//! 10 000-run figure is 10× this (the runs are independent), also timed by
//! `wobble ensemble --noise 0.02 --runs 10000 --t-end 60 --set sigma=0`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::model::ModelKind;
use wobble::noise::{ensemble, Disturbance, EnsembleOptions};
use wobble::Params;

fn bench(c: &mut Criterion) {
    let mut p = Params::default();
    p.initial.sigma = 0.0;
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.02));
    spec.runs = 1000;
    spec.t_end = 60.0;
    let mut g = c.benchmark_group("ensemble");
    g.sample_size(10);
    for threads in [1usize, 2] {
        spec.threads = Some(threads);
        g.bench_function(
            format!("1000 runs of the delayed skater to 60 s, {threads} thread(s)"),
            |b| b.iter(|| ensemble(black_box(&spec)).unwrap()),
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
