//! Speed targets of truck damping (issue 16 item 1): the rightmost root + unstable-root
//! count of the damped (σ, φ, β) delayed skater ≤ 50 µs per point, and a 300 × 300 damped
//! P–D chart ≤ 10 s (2 cores).
//!
//! `cargo bench -p wobble --bench damped -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use wobble::sweep::{evaluate, sweep, SweepAxis, SweepOptions};
use wobble::{cases, linear, ModelKind};

fn bench(c: &mut Criterion) {
    let mut p = cases::get("table-3.2").unwrap().params;
    p.c_t = 2.0;
    let mut g = c.benchmark_group("damped");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    // the chart's per-point work: certified rightmost root + count, cold start
    g.bench_function("rightmost_and_count_cold", |b| {
        b.iter(|| evaluate(ModelKind::DelayedPd, black_box(&p), None).unwrap())
    });
    g.bench_function("stability_report", |b| {
        b.iter(|| linear::stability(ModelKind::DelayedPd, black_box(&p)).unwrap())
    });
    let s = SweepOptions::new(
        ModelKind::DelayedPd,
        p,
        SweepAxis::new("P", 0.0, 800.0, 300).unwrap(),
        SweepAxis::new("D", -100.0, 300.0, 300).unwrap(),
    )
    .unwrap();
    g.sample_size(10);
    g.bench_function("chart_P_D_300x300_c_t_2", |b| {
        b.iter(|| sweep(&s, &|_, _| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
