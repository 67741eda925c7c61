//! Criterion benchmarks: polynomial roots, Hurwitz, rightmost root and root count of the
//! thesis's neutral second-order quasi-polynomial (3.4.8) at its realistic point; the same
//! skater with separate position and velocity delays (τ_P, τ_D) through
//! `MultiQuasiPolynomial`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use wobble_spectrum::{
    count_unstable, count_unstable_sampled, rightmost_root, Along, Complex64, Poly, Pseudospectral,
    PseudospectralOptions, QuasiPolynomial, SkaterPlant, TwoDelayCrossing,
};

/// Thesis Chapter 3.4 point: α_g² = 9.81/0.85, α_st² = 100/(75·0.85²),
/// θ_h = (0.85/0.3937) tan 63°, θ_a = (0.05/0.3937) tan 63°, α_V = 2/0.85, p = 0.5,
/// d = 0.2, τ = 0.294.
fn thesis(p: f64, d: f64) -> QuasiPolynomial {
    let ag2 = 9.81 / 0.85;
    let ast2 = 100.0 / (75.0 * 0.85 * 0.85);
    let tan63 = 63f64.to_radians().tan();
    let th_h = (0.85 / 0.3937) * tan63;
    let th_a = (0.05 / 0.3937) * tan63;
    let av = 2.0 / 0.85;
    let c = av * th_a * d;
    let b = (ast2 + av * av * th_h) * d + av * th_a * p;
    let k = (ast2 + av * av * th_h) * p;
    QuasiPolynomial::second_order(c, b, k, ag2, 0.294).unwrap()
}

fn poly_roots(c: &mut Criterion) {
    let mut g = c.benchmark_group("poly_roots");
    for deg in 2..=8usize {
        // Deterministic, well-scaled coefficients.
        let coeffs: Vec<f64> = (0..=deg)
            .map(|k| 1.0 + 0.37 * ((k * 7 % 5) as f64) - 0.2 * k as f64)
            .collect();
        let p = Poly::new(coeffs).unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(deg), &p, |b, p| {
            b.iter(|| black_box(p).roots().unwrap())
        });
    }
    g.finish();
}

fn hurwitz(c: &mut Criterion) {
    let mut g = c.benchmark_group("routh_hurwitz");
    for deg in [2usize, 4, 8] {
        let roots: Vec<Complex64> = (0..deg)
            .map(|k| Complex64::new(-1.0 - 0.1 * k as f64, 0.0))
            .collect();
        let p = Poly::from_roots(1.0, &roots).unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(deg), &p, |b, p| {
            b.iter(|| black_box(p).routh_hurwitz().unwrap())
        });
    }
    g.finish();
}

fn rightmost(c: &mut Criterion) {
    let d = thesis(0.5, 0.2);
    let root = rightmost_root(&d, None).unwrap().root.unwrap().value;
    // A sweep neighbour: the previous grid point (Δd = 0.005) supplies the warm start.
    let prev = rightmost_root(&thesis(0.5, 0.195), None)
        .unwrap()
        .root
        .unwrap()
        .value;
    let mut g = c.benchmark_group("rightmost_root_thesis");
    g.bench_function("cold", |b| {
        b.iter(|| rightmost_root(black_box(&d), None).unwrap())
    });
    g.bench_function("warm_from_sweep_neighbour", |b| {
        b.iter(|| rightmost_root(black_box(&d), Some(prev)).unwrap())
    });
    g.bench_function("warm_exact", |b| {
        b.iter(|| rightmost_root(black_box(&d), Some(root)).unwrap())
    });
    for n in [8usize, 16, 24] {
        let mut ps = Pseudospectral::new(PseudospectralOptions::default().nodes(n)).unwrap();
        g.bench_function(BenchmarkId::new("pseudospectral_all_roots", n), |b| {
            b.iter(|| ps.spectrum_quasi(black_box(&d)).unwrap())
        });
    }
    g.finish();

    // A 10×10 sweep of the (p, d) plane around the point, one call per grid point: cold, and
    // warm-started from the previous point's root (how a stability chart is computed).
    let grid: Vec<QuasiPolynomial> = (0..10)
        .flat_map(|i| (0..10).map(move |j| thesis(0.45 + 0.02 * i as f64, 0.1 + 0.02 * j as f64)))
        .collect();
    let mut g = c.benchmark_group("rightmost_root_sweep_100_points");
    g.bench_function("cold", |b| {
        b.iter(|| {
            for d in &grid {
                black_box(rightmost_root(d, None).unwrap());
            }
        })
    });
    g.bench_function("warm_chained", |b| {
        b.iter(|| {
            let mut prev = None;
            for d in &grid {
                let r = rightmost_root(d, prev).unwrap();
                prev = r.root.map(|r| r.value);
                black_box(r);
            }
        })
    });
    g.finish();
}

fn count(c: &mut Criterion) {
    let stable = thesis(0.5, 0.2);
    let unstable = thesis(1.0, 0.05);
    let mut g = c.benchmark_group("count_unstable_thesis");
    g.bench_function("stable_point", |b| {
        b.iter(|| count_unstable(black_box(&stable)).unwrap())
    });
    g.bench_function("unstable_point", |b| {
        b.iter(|| count_unstable(black_box(&unstable)).unwrap())
    });
    g.bench_function("sampled_stable_point", |b| {
        b.iter(|| count_unstable_sampled(black_box(&stable)).unwrap())
    });
    g.bench_function("sampled_unstable_point", |b| {
        b.iter(|| count_unstable_sampled(black_box(&unstable)).unwrap())
    });
    g.finish();
}

/// The thesis plant of `thesis`, for the controllers of `MultiQuasiPolynomial`.
fn plant() -> SkaterPlant {
    let ast2 = 100.0 / (75.0 * 0.85 * 0.85);
    let tan63 = 63f64.to_radians().tan();
    let th_h = (0.85 / 0.3937) * tan63;
    let th_a = (0.05 / 0.3937) * tan63;
    let av = 2.0 / 0.85;
    SkaterPlant {
        g: 9.81 / 0.85,
        s: ast2 + av * av * th_h,
        a: av * th_a,
    }
}

/// PD skater with two delays at (p, d) = (0.5, 0.2), τ_P = 0.1, τ_D = 0.294 (issue 27):
/// rightmost root + unstable count per point, cold (collocation N = 24 + Newton + count
/// certificate) and warm (Newton + count certificate); the count alone; a 10 × 10 sweep of
/// the delay plane τ_P ∈ [0.05, 0.32], τ_D ∈ [0.2, 0.335], serpentine, warm-chained.
fn two_delays(c: &mut Criterion) {
    let pl = plant();
    let d = pl.pd_two_delays(0.5, 0.2, 0.1, 0.294).unwrap();
    let prev = pl
        .pd_two_delays(0.5, 0.2, 0.105, 0.294)
        .unwrap()
        .rightmost_root(None)
        .unwrap()
        .root
        .unwrap()
        .value;
    let mut g = c.benchmark_group("two_delay_pd_skater");
    g.bench_function("rightmost_and_count_cold", |b| {
        b.iter(|| black_box(&d).rightmost_root(None).unwrap())
    });
    g.bench_function("rightmost_and_count_warm_from_sweep_neighbour", |b| {
        b.iter(|| black_box(&d).rightmost_root(Some(prev)).unwrap())
    });
    g.bench_function("count_unstable", |b| {
        b.iter(|| black_box(&d).count_unstable().unwrap())
    });
    // the delay margin's closed form: the first crossing on the line τ_P = 0.1 beyond
    // τ_D = 0.294 (and along τ_P with τ_D held)
    let x = pl.pd_crossing(0.5, 0.2).unwrap();
    g.bench_function("first_crossing_along_tau_D", |b| {
        b.iter(|| {
            black_box(&x)
                .first_crossing(Along::Tau2, 0.1, 0.294)
                .unwrap()
        })
    });
    g.bench_function("first_crossing_along_tau_P", |b| {
        b.iter(|| {
            black_box(&x)
                .first_crossing(Along::Tau1, 0.294, 0.1)
                .unwrap()
        })
    });
    let mut ps = Pseudospectral::new(PseudospectralOptions::default().nodes(24)).unwrap();
    g.bench_function("collocation_all_roots_24", |b| {
        b.iter(|| ps.spectrum_multi(black_box(&d)).unwrap())
    });
    g.finish();

    let grid: Vec<_> = (0..10)
        .flat_map(|i| {
            (0..10).map(move |j| {
                let j = if i % 2 == 0 { j } else { 9 - j };
                (0.05 + 0.03 * i as f64, 0.2 + 0.015 * j as f64)
            })
        })
        .map(|(tp, td)| pl.pd_two_delays(0.5, 0.2, tp, td).unwrap())
        .collect();
    let mut g = c.benchmark_group("two_delay_sweep_100_points");
    g.bench_function("warm_chained", |b| {
        b.iter(|| {
            let mut prev = None;
            for d in &grid {
                let r = d.rightmost_root(prev).unwrap();
                prev = r.root.map(|r| r.value);
                black_box(r);
            }
        })
    });
    g.bench_function("cold", |b| {
        b.iter(|| {
            for d in &grid {
                black_box(d.rightmost_root(None).unwrap());
            }
        })
    });
    g.finish();
}

/// The delay-plane chart's curves: crossing set and 2000 frequencies per interval of it,
/// both branches, every 2π shift inside [0, 1] × [0, 1] (s).
fn crossing_curves(c: &mut Criterion) {
    let pl = plant();
    let d = pl.pd_two_delays(0.5, 0.2, 0.1, 0.294).unwrap();
    let (x, _) = TwoDelayCrossing::from_quasi(&d).unwrap();
    c.bench_function("crossing_curves_skater_2000_omegas", |b| {
        b.iter(|| {
            let mut n = 0;
            for (lo, hi) in x.crossing_set().unwrap() {
                let hi = hi.min(1e3);
                let w: Vec<f64> = (1..=2000)
                    .map(|i| lo + (hi - lo) * i as f64 / 2001.0)
                    .collect();
                n += x.curves(&w, 1.0, 1.0).unwrap().len();
            }
            black_box(n)
        })
    });
}

criterion_group!(
    benches,
    poly_roots,
    hurwitz,
    rightmost,
    count,
    two_delays,
    crossing_curves
);
criterion_main!(benches);
