//! Speed targets of issue 15: a 200 × 200 delayed P–D chart answered in ≤ 150 ms, a 20 s
//! simulation in ≤ 30 ms. Measured through the router (query parsing, computation, JSON),
//! as the page asks for them.
//!
//! `cargo bench -p wobble-explore --bench explore -- --warm-up-time 1 --measurement-time 3`

use axum::body::Body;
use axum::http::Request;
use criterion::{criterion_group, criterion_main, Criterion};
use http_body_util::BodyExt;
use tower::ServiceExt;
use wobble_explore::{router, AppState, Limits};

fn bench(c: &mut Criterion) {
    let rt = tokio::runtime::Runtime::new().unwrap();
    let app = router(AppState::new(Limits::default()));
    let call = |uri: &'static str| {
        let app = app.clone();
        rt.block_on(async move {
            let r = app
                .oneshot(Request::get(uri).body(Body::empty()).unwrap())
                .await
                .unwrap();
            assert!(r.status().is_success(), "{uri}");
            r.into_body().collect().await.unwrap().to_bytes().len()
        })
    };
    let mut g = c.benchmark_group("explore");
    g.sample_size(20);
    g.bench_function("chart delayed-pd P–D 200x200 (table 3.2)", |b| {
        b.iter(|| call("/api/chart?case=table-3.2&x=P:0:90:200&y=D:-10:35:200"))
    });
    g.bench_function("chart delayed-pd P–D 200x200 (E.1, V = 3)", |b| {
        b.iter(|| call("/api/chart?case=E.1&V=3&x=P:0:45:200&y=D:-5:17:200"))
    });
    g.bench_function("simulate E.1 20 s, 1001 samples", |b| {
        b.iter(|| call("/api/simulate?case=E.1&t_end=20&samples=1001"))
    });
    g.bench_function("simulate E.4 20 s, 1001 samples", |b| {
        b.iter(|| call("/api/simulate?case=E.4&t_end=20&samples=1001"))
    });
    // the parts of the chart: the sweep alone, the JSON alone
    let spec = wobble::sweep::SweepOptions::new(
        wobble::ModelKind::DelayedPd,
        wobble::cases::get("table-3.2").unwrap().params,
        wobble::sweep::SweepAxis::parse("P:0:90:200").unwrap(),
        wobble::sweep::SweepAxis::parse("D:-10:35:200").unwrap(),
    )
    .unwrap();
    g.bench_function("sweep only 200x200 (table 3.2)", |b| {
        b.iter(|| wobble::sweep::sweep(&spec, &|_, _| {}).unwrap())
    });
    let chart = wobble_explore::chart::chart(&spec).unwrap();
    g.bench_function("chart JSON only 200x200", |b| {
        b.iter(|| wobble_explore::chart::chart_json(&chart).len())
    });
    g.bench_function("stability E.1", |b| {
        b.iter(|| call("/api/stability?case=E.1"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
