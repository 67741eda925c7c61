//! Sweep speed: the 1000 × 1000 grids of issue 5 (delayed PD skater in the P–D plane
//! ≤ 10 s on 2 cores; PD skater without delay ≤ 1 s), and a 100 × 100 grid for quick runs;
//! the E.1 chart of issue 18 (P ∈ [0, 100], D ∈ [0, 40]) with and without the abscissa
//! (the sweep target: ≤ 0.45 s for 1000 × 1000 on 2 threads without it).
//!
//! The delay-plane chart of issue 27 (300 × 300 over τ_P, τ_D with its crossing curves, ≤ 2 s):
//! `cargo bench -p wobble --bench sweep -- delay_plane`.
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
    // issue 5's targets were set for the full chart (with the abscissa): keep measuring it
    .abscissa(true)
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
    for n in [200usize, 1000] {
        let e1 = SweepOptions::new(
            ModelKind::DelayedPd,
            cases::get("E.1").unwrap().params,
            SweepAxis::new("P", 0.0, 100.0, n).unwrap(),
            SweepAxis::new("D", 0.0, 40.0, n).unwrap(),
        )
        .unwrap();
        for abscissa in [true, false] {
            let s = e1.clone().abscissa(abscissa);
            let what = if abscissa { "with" } else { "without" };
            g.bench_function(format!("e1_P_D_{n}x{n}_{what}_abscissa"), |b| {
                b.iter(|| sweep(&s, &|_, _| {}).unwrap())
            });
        }
    }
    g.finish();
}

/// Issue 27's delay-plane chart: the 300 × 300 sweep of E.1 over τ_P, τ_D ∈ [0, 0.6] s
/// (the verdict and count at every point, warm-started along each row) and the crossing
/// curves of the chart in closed form (`two_delays::plane_curves`), together and apart;
/// and one stability report with separate delays (roots, count, both delay margins).
/// Target: ≤ 2 s for the chart.
fn delay_plane(c: &mut Criterion) {
    use wobble::linear::{stability, two_delays};
    let e1 = cases::get("E.1").unwrap().params;
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        e1,
        SweepAxis::new("tau_P", 0.0, 0.6, 300).unwrap(),
        SweepAxis::new("tau_D", 0.0, 0.6, 300).unwrap(),
    )
    .unwrap();
    let mut g = c.benchmark_group("delay_plane");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    g.bench_function("e1_tau_P_tau_D_300x300_chart", |b| {
        b.iter(|| {
            let grid = sweep(&spec, &|_, _| {}).unwrap();
            let curves = two_delays::plane_curves(&e1, 0.6, 0.6).unwrap();
            (grid, curves)
        })
    });
    g.bench_function("e1_crossing_curves_only", |b| {
        b.iter(|| two_delays::plane_curves(&e1, 0.6, 0.6).unwrap())
    });
    let mut p = e1;
    p.set("tau_P", 0.1).unwrap();
    g.bench_function("e1_stability_report_with_delay_margins", |b| {
        b.iter(|| stability(ModelKind::DelayedPd, &p).unwrap())
    });
    g.bench_function("e1_delay_margins_only", |b| {
        b.iter(|| two_delays::delay_margins(&p))
    });
    // the report at the point alone, what the analyses that look at many points call
    g.bench_function("e1_local_stability_without_margins", |b| {
        b.iter(|| wobble::linear::local_stability(ModelKind::DelayedPd, &p).unwrap())
    });
    g.finish();
}

/// `Params::validate`, which a sweep calls at every grid point (issue 28: the controller's
/// keys looked up by name made it cost as much as a root count).
fn validate(c: &mut Criterion) {
    let mut g = c.benchmark_group("params");
    let e1 = wobble::cases::get("E.1").unwrap().params;
    g.bench_function("validate_e1", |b| {
        b.iter(|| std::hint::black_box(&e1).validate().unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench, delay_plane, validate);
criterion_main!(benches);
