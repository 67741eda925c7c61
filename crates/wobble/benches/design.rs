//! `wobble design` over 50 speeds (issue 16: ≤ 10 s): the best gains, their delay margin
//! and the stable region's area at each speed of 0.5..10 m/s, Table 3.2's rider and board,
//! default search (41² lattice + compass search from 6 seeds, 120² region lattice); and
//! a 21 × 21 highest-speed chart over (a, s_t); and a damped 8 × 8 chart over (c_t, a)
//! by the speed scan (20 speeds of 0.5..4 m/s, τ = 0.4 s; the gap list asks ≤ ~10 s).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::design::{design_over_speed, highest_speed_chart, ChartOptions, DesignOptions};
use wobble::sweep::SweepAxis;

fn bench(c: &mut Criterion) {
    let p = wobble::cases::get("table-3.2").expect("table-3.2").params;
    let mut g = c.benchmark_group("design");
    g.sample_size(10);
    let o =
        DesignOptions::new(p, SweepAxis::new("V", 0.5, 10.0, 50).expect("axis")).expect("options");
    g.bench_function("over_50_speeds", |b| {
        b.iter(|| design_over_speed(black_box(&o)).expect("design"))
    });
    let ch = ChartOptions::new(
        p,
        SweepAxis::new("a", -0.2, 0.2, 21).expect("axis"),
        SweepAxis::new("s_t", 40.0, 400.0, 21).expect("axis"),
        0.5,
        10.0,
    )
    .expect("chart options");
    g.bench_function("chart_21x21", |b| {
        b.iter(|| highest_speed_chart(black_box(&ch)).expect("chart"))
    });
    let mut base = p;
    base.tau = 0.4;
    let mut damped = ChartOptions::new(
        base,
        SweepAxis::new("c_t", 0.0, 2.0, 8).expect("axis"),
        SweepAxis::new("a", 0.0, 0.2, 8).expect("axis"),
        0.5,
        4.0,
    )
    .expect("chart options");
    damped.speed_points = 20;
    g.bench_function("damped_chart_8x8_20_speeds", |b| {
        b.iter(|| highest_speed_chart(black_box(&damped)).expect("chart"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
