//! DOP853 (and DOPRI5) on the Arenstorf orbit over one period (HNW I, §II.0): the orbit
//! closes, so the error is |x(T) − x(0)|.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wobble_ode::{solve_ode, Method, OdeSystem, Options, RhsError};

struct Arenstorf;
#[allow(clippy::excessive_precision)]
const T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
#[allow(clippy::excessive_precision)]
const X0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
impl OdeSystem for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        let mu = 0.012_277_471;
        let mup = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        d[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
        Ok(())
    }
}

fn bench(c: &mut Criterion) {
    for (name, method, tol) in [
        ("arenstorf_dop853_tol1e-12", Method::Dop853, 1e-12),
        ("arenstorf_dop853_tol1e-9", Method::Dop853, 1e-9),
        ("arenstorf_dopri5_tol1e-9", Method::Dopri5, 1e-9),
    ] {
        let opts = Options::new(method, tol, tol);
        let sol = solve_ode(&Arenstorf, 0.0, &X0, T, &opts, &[]).unwrap();
        let x = sol.x_final();
        let err = ((x[0] - X0[0]).powi(2) + x[1].powi(2)).sqrt();
        let s = sol.stats();
        println!(
            "{name}: position error {err:.2e}, {} steps, {} rejected, {} rhs evals",
            s.accepted, s.rejected, s.rhs_evals
        );
        c.bench_function(name, |b| {
            b.iter(|| solve_ode(&Arenstorf, 0.0, black_box(&X0), T, &opts, &[]).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
