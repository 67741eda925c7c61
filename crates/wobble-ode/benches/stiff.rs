//! Implicit vs explicit on a stiff test (issue 16): Prothero–Robinson
//! `y′ = −λ(y − sin t) + cos t` on [0, 10] and the stiff retarded DDE
//! `y′ = −λ(y − y(t−1)) + cos t + λ(sin t − sin(t−1))` on [0, 10] (exact `y = sin t` for both),
//! λ = 1e4, against the same problems with λ = 1 (non-stiff), rtol 1e-6, atol 1e-8.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wobble_ode::{
    solve_neutral, solve_ode, Method, NeutralDdeSystem, OdeSystem, Options, RhsError,
};

struct Pr(f64);
impl OdeSystem for Pr {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -self.0 * (x[0] - t.sin()) + t.cos();
        Ok(())
    }
}

struct Sd(f64);
impl NeutralDdeSystem for Sd {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(&self, t: f64, x: &[f64], xt: &[f64], _: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        let l = self.0;
        d[0] = -l * (x[0] - xt[0]) + t.cos() + l * (t.sin() - (t - 1.0).sin());
        Ok(())
    }
}

fn sine(t: f64, x: &mut [f64], dx: &mut [f64]) {
    x[0] = t.sin();
    dx[0] = t.cos();
}

fn bench(c: &mut Criterion) {
    for (name, lambda, method) in [
        ("pr_lambda1e4_radau5", 1e4, Method::Radau5),
        ("pr_lambda1e4_dop853", 1e4, Method::Dop853),
        ("pr_lambda1_dop853", 1.0, Method::Dop853),
        ("pr_lambda1_radau5", 1.0, Method::Radau5),
    ] {
        let opts = Options {
            max_steps: 1_000_000,
            ..Options::new(method, 1e-6, 1e-8)
        };
        let sol = solve_ode(&Pr(lambda), 0.0, &[0.0], 10.0, &opts, &[]).unwrap();
        println!(
            "{name}: error {:.1e}, {:?}",
            (sol.x_final()[0] - 10f64.sin()).abs(),
            sol.stats()
        );
        c.bench_function(name, |b| {
            b.iter(|| solve_ode(&Pr(lambda), 0.0, black_box(&[0.0]), 10.0, &opts, &[]).unwrap())
        });
    }
    for (name, lambda, method) in [
        ("dde_lambda1e4_radau5", 1e4, Method::Radau5),
        ("dde_lambda1e4_dop853", 1e4, Method::Dop853),
        ("dde_lambda1_dop853", 1.0, Method::Dop853),
    ] {
        let opts = Options {
            max_steps: 1_000_000,
            ..Options::new(method, 1e-6, 1e-8)
        };
        let sol = solve_neutral(&Sd(lambda), &sine, 0.0, &[0.0], 10.0, &opts, &[]).unwrap();
        println!(
            "{name}: error {:.1e}, {:?}",
            (sol.x_final()[0] - 10f64.sin()).abs(),
            sol.stats()
        );
        c.bench_function(name, |b| {
            b.iter(|| {
                solve_neutral(&Sd(lambda), &sine, 0.0, black_box(&[0.0]), 10.0, &opts, &[]).unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
