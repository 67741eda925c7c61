//! Neutral test equation x′ = −2x + 0.5x′(t−1) + x(t−1), x ≡ 1 on [−1, 0], to t = 20.
//! Exact x(20) = 1.1306393171215404e−6 (derived in tests/all/neutral.rs). Target: < 1 ms at
//! relative error ≤ 1e−9.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wobble_ode::{
    solve_multi_delay, solve_neutral, Lags, Method, MultiDelaySystem, NeutralDdeSystem, Options,
    RhsError,
};

struct TestEq;
impl NeutralDdeSystem for TestEq {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(
        &self,
        _t: f64,
        x: &[f64],
        xl: &[f64],
        dxl: &[f64],
        d: &mut [f64],
    ) -> Result<(), RhsError> {
        d[0] = -2.0 * x[0] + 0.5 * dxl[0] + xl[0];
        Ok(())
    }
}

fn ones(_t: f64, x: &mut [f64], d: &mut [f64]) {
    x[0] = 1.0;
    d[0] = 0.0;
}

const X20: f64 = 1.130_639_317_121_540_4e-6;

fn bench(c: &mut Criterion) {
    let cases = [
        (
            "neutral_t20_dop853_rtol1e-9",
            Options::new(Method::Dop853, 1e-9, 1e-20),
        ),
        (
            "neutral_t20_dopri5_rtol1e-10",
            Options::new(Method::Dopri5, 1e-10, 1e-20),
        ),
        (
            "neutral_t20_dop853_fixed_h1/8",
            Options::fixed(Method::Dop853, 0.125),
        ),
    ];
    for (name, opts) in cases {
        let sol = solve_neutral(&TestEq, &ones, 0.0, &[1.0], 20.0, &opts, &[]).unwrap();
        let rel = (sol.x_final()[0] - X20).abs() / X20;
        let s = sol.stats();
        println!(
            "{name}: rel err {rel:.2e}, {} steps, {} rejected, {} rhs evals",
            s.accepted, s.rejected, s.rhs_evals
        );
        assert!(rel <= 1e-9);
        c.bench_function(name, |b| {
            b.iter(|| {
                solve_neutral(&TestEq, &ones, 0.0, black_box(&[1.0]), 20.0, &opts, &[]).unwrap()
            })
        });
    }
}

/// x′ = −2x + x(t−1), x ≡ 1 on [−1, 0]: the peer problem of benches/peers/retarded_jitcdde.py.
struct Retarded;
impl NeutralDdeSystem for Retarded {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(
        &self,
        _t: f64,
        x: &[f64],
        xl: &[f64],
        _dxl: &[f64],
        d: &mut [f64],
    ) -> Result<(), RhsError> {
        d[0] = -2.0 * x[0] + xl[0];
        Ok(())
    }
}

/// Exact x(10) of `Retarded` (checked in tests/all/neutral.rs).
const X10_RETARDED: f64 = 1.053_637_060_218_836_1e-2;

fn bench_retarded(c: &mut Criterion) {
    for (name, method, tol) in [
        ("retarded_t10_dop853_tol1e-6", Method::Dop853, 1e-6),
        ("retarded_t10_dop853_tol1e-8", Method::Dop853, 1e-8),
        ("retarded_t10_dop853_tol1e-10", Method::Dop853, 1e-10),
        ("retarded_t10_dopri5_tol1e-8", Method::Dopri5, 1e-8),
    ] {
        let opts = Options::new(method, tol, tol);
        let sol = solve_neutral(&Retarded, &ones, 0.0, &[1.0], 10.0, &opts, &[]).unwrap();
        let err = (sol.x_final()[0] - X10_RETARDED).abs();
        let s = sol.stats();
        println!(
            "{name}: x(10) error {err:.2e}, {} steps, {} rhs evals",
            s.accepted, s.rhs_evals
        );
        c.bench_function(name, |b| {
            b.iter(|| {
                solve_neutral(&Retarded, &ones, 0.0, black_box(&[1.0]), 10.0, &opts, &[]).unwrap()
            })
        });
    }
}

/// The test equation through the multi-delay path (m = 1, neutral): the same steps, bit for bit.
struct TestEqMulti;
impl MultiDelaySystem for TestEqMulti {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> &[f64] {
        &[1.0]
    }
    fn is_neutral(&self, _i: usize) -> bool {
        true
    }
    fn rhs(&self, _t: f64, x: &[f64], l: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -2.0 * x[0] + 0.5 * l.dx(0)[0] + l.x(0)[0];
        Ok(())
    }
}

/// Two delays, a neutral term at one: x′ = −2x + 0.5x′(t−1) + x(t−1) − 0.5x(t−0.7),
/// x ≡ 1 on [−1, 0], to t = 20.
struct TwoDelays;
impl MultiDelaySystem for TwoDelays {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> &[f64] {
        &[1.0, 0.7]
    }
    fn is_neutral(&self, i: usize) -> bool {
        i == 0
    }
    fn rhs(&self, _t: f64, x: &[f64], l: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -2.0 * x[0] + 0.5 * l.dx(0)[0] + l.x(0)[0] - 0.5 * l.x(1)[0];
        Ok(())
    }
}

/// Per-step cost of one delay (both paths) against two delays, DOP853 at rtol 1e-9.
fn bench_multi(c: &mut Criterion) {
    let opts = Options::new(Method::Dop853, 1e-9, 1e-20);
    let tight = Options::new(Method::Dop853, 1e-13, 1e-20);
    let reference = solve_multi_delay(&TwoDelays, &ones, 0.0, &[1.0], 20.0, &tight, &[])
        .unwrap()
        .x_final()[0];
    let one = solve_multi_delay(&TestEqMulti, &ones, 0.0, &[1.0], 20.0, &opts, &[]).unwrap();
    let two = solve_multi_delay(&TwoDelays, &ones, 0.0, &[1.0], 20.0, &opts, &[]).unwrap();
    assert!((one.x_final()[0] - X20).abs() / X20 <= 1e-9);
    for (name, sol, err) in [
        (
            "multi_1delay_t20_dop853_rtol1e-9",
            &one,
            (one.x_final()[0] - X20).abs() / X20,
        ),
        (
            "multi_2delays_t20_dop853_rtol1e-9",
            &two,
            (two.x_final()[0] - reference).abs() / reference.abs(),
        ),
    ] {
        let s = sol.stats();
        println!(
            "{name}: rel err {err:.2e} (2 delays: against rtol 1e-13), {} steps, {} rejected, \
             {} rhs evals",
            s.accepted, s.rejected, s.rhs_evals
        );
    }
    c.bench_function("multi_1delay_t20_dop853_rtol1e-9", |b| {
        b.iter(|| {
            solve_multi_delay(
                &TestEqMulti,
                &ones,
                0.0,
                black_box(&[1.0]),
                20.0,
                &opts,
                &[],
            )
            .unwrap()
        })
    });
    c.bench_function("multi_2delays_t20_dop853_rtol1e-9", |b| {
        b.iter(|| {
            solve_multi_delay(&TwoDelays, &ones, 0.0, black_box(&[1.0]), 20.0, &opts, &[]).unwrap()
        })
    });
}

criterion_group!(benches, bench, bench_retarded, bench_multi);
criterion_main!(benches);
