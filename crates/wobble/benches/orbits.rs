//! Speed of the periodic-orbit tools: one orbit solve (E.4's limit cycle from a nearby
//! guess), its Floquet multipliers, and a continuation of about 50 orbits in P from the
//! Hopf point (E.4, P from 50 to 65 N m).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wobble::cases;
use wobble::orbits::{
    continue_orbits, orbit_from_simulation, solve_orbit, ContinuationOptions,
    ContinuationParameter, OrbitOptions,
};

fn bench(c: &mut Criterion) {
    let p = cases::get("E.4").unwrap().params;
    let opts = OrbitOptions::default();
    let o = orbit_from_simulation(&p, 60.0, &opts).unwrap();
    // a guess 2 % off in amplitude and period
    let guess: Vec<f64> = o.phi.iter().map(|v| 1.02 * v).collect();
    c.bench_function("orbit solve (E.4, N = 65)", |b| {
        b.iter(|| solve_orbit(black_box(&p), &guess, 1.02 * o.period, &opts).unwrap())
    });
    c.bench_function("Floquet multipliers (E.4, L = 40, m = 5)", |b| {
        b.iter(|| black_box(&o).floquet(&opts).unwrap())
    });
    let mut g = c.benchmark_group("continuation");
    g.sample_size(10);
    g.bench_function(
        "E.4 in P from 50 to 65 (max step 0.01: 54 orbits with multipliers)",
        |b| {
            b.iter(|| {
                let r = continue_orbits(
                    black_box(&p),
                    ContinuationParameter::P,
                    50.0,
                    65.0,
                    &ContinuationOptions::default().max_step(0.01),
                )
                .unwrap();
                let n = r.branches[0].points.len();
                assert!(n >= 45, "{n} orbits, stop {}", r.branches[0].stop);
                r
            })
        },
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
