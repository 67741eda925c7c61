//! Sweep speed: the 1000 × 1000 grids of issue 5 (delayed PD skater in the P–D plane
//! ≤ 10 s on 2 cores; PD skater without delay ≤ 1 s), and a 100 × 100 grid for quick runs.
//!
//! `cargo bench -p wobble --bench sweep -- --warm-up-time 1 --measurement-time 5 --sample-size 10`

use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;
use wobble::sweep::{sweep, SweepAxis, SweepOptions};
use wobble::{cases, ModelKind};

fn spec(model: ModelKind, n: usize) -> SweepOptions {
    let base = cases::get("table-3.2").unwrap().params;
    SweepOptions::new(
        model,
        base,
        SweepAxis::new("P", 0.0, 800.0, n).unwrap(),
        SweepAxis::new("D", -100.0, 300.0, n).unwrap(),
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [100usize, 1000] {
        let s = spec(ModelKind::DelayedPd, n);
        g.bench_function(format!("delayed_pd_P_D_{n}x{n}"), |b| {
            b.iter(|| sweep(&s, &|_, _| {}).unwrap())
        });
        let s = spec(ModelKind::Pd, n);
        g.bench_function(format!("pd_P_D_{n}x{n}"), |b| {
            b.iter(|| sweep(&s, &|_, _| {}).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
