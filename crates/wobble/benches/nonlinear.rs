//! Speed of the nonlinear analysis (issue 6): equilibria at one parameter point (≤ 50 µs) and
//! a 500 × 500 domain map of the (ζ_g, ζ_V) plane (≤ 5 s on 2 cores).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wobble::nonlinear::*;
use wobble::{Params, SpringLaw};

fn equilibria(c: &mut Criterion) {
    let p = Params::default();
    c.bench_function("equilibria/constant_speed", |b| {
        b.iter(|| constant_speed_equilibria(black_box(&p)).unwrap())
    });
    c.bench_function("equilibria/self_balancing", |b| {
        b.iter(|| self_balancing_equilibria(black_box(&p)).unwrap())
    });
    c.bench_function("domains/classify", |b| {
        b.iter(|| classify_domain(black_box(0.9), black_box(0.2)).unwrap())
    });
    c.bench_function("domains/zeta_structure", |b| {
        b.iter(|| zeta_structure(black_box(0.9), black_box(0.2), 4.0, SpringLaw::Sinh).unwrap())
    });
}

fn maps(c: &mut Criterion) {
    let mut g = c.benchmark_group("domains");
    g.sample_size(10);
    g.bench_function("map_500x500", |b| {
        b.iter(|| {
            domain_map(
                (0.0, 3.0),
                (0.0, 1.0),
                500,
                500,
                black_box(4.23728),
                SpringLaw::Sinh,
            )
            .unwrap()
        })
    });
    g.finish();
}

fn continuation(c: &mut Criterion) {
    let p = Params::default();
    let s = EquilibriumContinuationOptions::default();
    c.bench_function("continuation/V_0_10", |b| {
        b.iter(|| {
            bifurcation_diagram(black_box(&p), ContinuationParameter::V, (0.0, 10.0), &s).unwrap()
        })
    });
}

criterion_group!(benches, equilibria, maps, continuation);
criterion_main!(benches);
