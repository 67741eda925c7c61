//! The stochastic integrators (`wobble_ode::sde`) against exact solutions and exact moments.
//!
//! * Deterministic limit (q = 0): the neutral test equation of `tests/all/neutral.rs`,
//!   x′ = −2x + 0.5x′(t−1) + x(t−1), x ≡ 1 on [−1, 0], in difference form
//!   y = x − 0.5x(t−1), y′ = −2x + x(t−1); its exact grid values follow from the
//!   recursion x(k+1) = 2^{−(k+1)}(1 − e^{−2}) + e^{−2}x(k) derived there.
//! * Weak order: the second moment of x′ = −ax + bx(t−1) + qξ (zero history) at T = 2 is
//!   q²∫₀ᵀ G(u)² du with the fundamental solution G(u) = e^{−au} on [0, 1],
//!   e^{−au} + b(u−1)e^{−a(u−1)} on [1, 2] (method of steps; checked below by its residual).
//!   The scheme's own second moment is computed *exactly* from its impulse responses (the
//!   scheme is linear in the normals: x_N = Σ_n R_n Z_n, so E x_N² = Σ R_n²), so no
//!   Monte Carlo noise hides the order.
//! * Strong order: OU and the SDDE above against a fine-grid run (h/64) on the same Brownian
//!   path (coarse increments = sums of fine ones).
//! * A linear neutral equation whose stationary variance is q²/2π ∫|H(iω)|² dω, the integral
//!   by Gauss–Legendre quadrature, independent of the simulator: the ensemble variance lies
//!   within its confidence interval.

use crate::common;
use common::slope;
use num_complex_free::C;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use wobble_ode::sde::grid_step;
use wobble_ode::{integrate_sde, Control, RhsError, Scheme, StochasticSystem};

/// A tiny complex type so that the test needs no extra crate.
mod num_complex_free {
    #[derive(Clone, Copy)]
    pub struct C(pub f64, pub f64);
    impl C {
        pub fn mul(self, o: C) -> C {
            C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
        }
        pub fn add(self, o: C) -> C {
            C(self.0 + o.0, self.1 + o.1)
        }
        pub fn norm2(self) -> f64 {
            self.0 * self.0 + self.1 * self.1
        }
    }
}

/// d[x + c x(t−τ)] = (−a x + b x(t−τ)) dt + q dW.
struct LinearNeutral {
    a: f64,
    b: f64,
    c: f64,
    tau: f64,
    q: f64,
}

impl StochasticSystem for LinearNeutral {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        self.tau
    }
    fn difference(&self, _t: f64, x: &[f64], xt: &[f64], y: &mut [f64]) {
        y[0] = x[0] + self.c * if self.tau > 0.0 { xt[0] } else { 0.0 };
    }
    fn recover(&self, _t: f64, y: &[f64], xt: &[f64], x: &mut [f64]) {
        x[0] = y[0] - self.c * if self.tau > 0.0 { xt[0] } else { 0.0 };
    }
    fn drift(&self, _t: f64, x: &[f64], xt: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        let lag = if self.tau > 0.0 { xt[0] } else { 0.0 };
        dy[0] = -self.a * x[0] + self.b * lag;
        Ok(())
    }
    fn diffusion(&self, g: &mut [f64]) {
        g[0] = self.q;
    }
}

/// x(T) of one run fed with the given normals (one per step).
fn run_with(
    sys: &LinearNeutral,
    scheme: Scheme,
    x0: f64,
    hist: f64,
    t_end: f64,
    h: f64,
    z: &[f64],
) -> f64 {
    let mut i = 0;
    let mut last = f64::NAN;
    integrate_sde(
        sys,
        scheme,
        &|_t, x: &mut [f64]| x[0] = hist,
        0.0,
        &[x0],
        t_end,
        h,
        |out: &mut [f64]| {
            out[0] = z[i];
            i += 1;
        },
        |_n, _t, x: &[f64]| {
            last = x[0];
            Control::Continue
        },
    )
    .expect("linear run");
    last
}

#[test]
fn deterministic_limit_reproduces_the_exact_neutral_solution_with_order_2_and_1() {
    // x′ = −2x + 0.5x′(t−1) + x(t−1): y = x − 0.5 x(t−1), y′ = −2x + x(t−1)
    let sys = LinearNeutral {
        a: 2.0,
        b: 1.0,
        c: -0.5,
        tau: 1.0,
        q: 0.0,
    };
    // exact x(5) from the recursion of tests/all/neutral.rs
    let e2 = (-2.0f64).exp();
    let mut xk = 1.0;
    for k in 0..5 {
        xk = 0.5f64.powi(k + 1) * (1.0 - e2) + e2 * xk;
    }
    for (scheme, order) in [(Scheme::Heun, 2.0), (Scheme::EulerMaruyama, 1.0)] {
        let hs: [f64; 4] = [1.0 / 20.0, 1.0 / 40.0, 1.0 / 80.0, 1.0 / 160.0];
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let z = vec![0.0; (5.0 / h) as usize + 2];
                (run_with(&sys, scheme, 1.0, 1.0, 5.0, h, &z) - xk).abs()
            })
            .collect();
        let p = slope(&hs, &errs);
        eprintln!("deterministic {scheme:?}: order {p:.3}, errors {errs:?}");
        assert!(
            (p - order).abs() < 0.15,
            "{scheme:?}: deterministic order {p:.3}, errors {errs:?}"
        );
        if scheme == Scheme::Heun {
            // h = 1/160: C h² with C ≈ 0.07 measured on the coarser grids (errors ∝ h² above)
            assert!(errs[3] < 1e-6, "Heun error {:e}", errs[3]);
        }
    }
}

#[test]
fn a_history_that_jumps_at_t0_keeps_the_state_continuous_at_the_breakpoint() {
    // x′ = −x + 0.5x′(t−1), history x ≡ 0 (so x′ = 0 on [−1, 0)), x(0) = 1.
    // Method of steps (x continuous): x = e^{−t} on [0, 1]; on [1, 2]
    // x′ = −x − 0.5 e^{−(t−1)}, x(1) = e^{−1}: x = e^{−t} − 0.5 (t−1) e^{−(t−1)}.
    let sys = LinearNeutral {
        a: 1.0,
        b: 0.0,
        c: -0.5,
        tau: 1.0,
        q: 0.0,
    };
    let exact = |t: f64| (-t).exp() - 0.5 * (t - 1.0) * (-(t - 1.0)).exp();
    let hs: [f64; 4] = [1.0 / 25.0, 1.0 / 50.0, 1.0 / 100.0, 1.0 / 200.0];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let z = vec![0.0; (2.0 / h) as usize + 2];
            (run_with(&sys, Scheme::Heun, 1.0, 0.0, 2.0, h, &z) - exact(2.0)).abs()
        })
        .collect();
    let p = slope(&hs, &errs);
    eprintln!("breakpoint: order {p:.3}, errors {errs:?}");
    assert!((p - 2.0).abs() < 0.15, "order {p:.3}, errors {errs:?}");
    assert!(errs[3] < 2e-5, "{errs:?}");
}

/// The fundamental solution of x′ = −a x + b x(t−1) on [0, 2].
fn fundamental(a: f64, b: f64, u: f64) -> f64 {
    if u <= 1.0 {
        (-a * u).exp()
    } else {
        (-a * u).exp() + b * (u - 1.0) * (-a * (u - 1.0)).exp()
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points.
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// ∫ₐᵇ f by composite 8-point Gauss–Legendre on `panels` panels.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let w = (b - a) / panels as f64;
    let mut s = 0.0;
    for p in 0..panels {
        let m = a + (p as f64 + 0.5) * w;
        for (x, wt) in GL8 {
            s += wt * f(m + 0.5 * w * x);
        }
    }
    0.5 * w * s
}

#[test]
fn weak_order_from_the_exact_second_moment_of_each_scheme() {
    let (a, b, q) = (1.0, 0.5, 1.0);
    let sys = LinearNeutral {
        a,
        b,
        c: 0.0,
        tau: 1.0,
        q,
    };
    // the fundamental solution's residual G′ + aG − bG(u−1) on (1, 2), by central differences
    for u in [1.2, 1.5, 1.9] {
        let e = 1e-5;
        let d = (fundamental(a, b, u + e) - fundamental(a, b, u - e)) / (2.0 * e);
        let r = d + a * fundamental(a, b, u) - b * fundamental(a, b, u - 1.0);
        assert!(r.abs() < 1e-8, "residual {r:e} at {u}");
    }
    let exact = q
        * q
        * (gauss(|u| fundamental(a, b, u).powi(2), 0.0, 1.0, 20)
            + gauss(|u| fundamental(a, b, u).powi(2), 1.0, 2.0, 20));
    for (scheme, order) in [(Scheme::EulerMaruyama, 1.0), (Scheme::Heun, 2.0)] {
        let hs: [f64; 4] = [1.0 / 8.0, 1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0];
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let n = (2.0 / h).round() as usize;
                let mut var = 0.0;
                let mut z = vec![0.0; n + 1];
                for j in 0..n {
                    z.iter_mut().for_each(|v| *v = 0.0);
                    z[j] = 1.0;
                    let r = run_with(&sys, scheme, 0.0, 0.0, 2.0, h, &z);
                    var += r * r;
                }
                (var - exact).abs()
            })
            .collect();
        let p = slope(&hs, &errs);
        eprintln!("weak {scheme:?}: order {p:.3}, errors {errs:?}, exact {exact}");
        assert!(
            (p - order).abs() < 0.2,
            "{scheme:?}: weak order {p:.3} (errors {errs:?}, exact E x(2)² = {exact})"
        );
    }
}

/// Mean |x_h(T) − x_ref(T)| over `paths` Brownian paths, the reference on h_min/64.
fn strong_errors(
    sys: &LinearNeutral,
    scheme: Scheme,
    hs: &[f64],
    t_end: f64,
    paths: usize,
) -> Vec<f64> {
    let h_ref = hs[hs.len() - 1] / 64.0;
    let n_ref = (t_end / h_ref).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut errs = vec![0.0; hs.len()];
    for _ in 0..paths {
        let fine: Vec<f64> = (0..n_ref)
            .map(|_| StandardNormal.sample(&mut rng))
            .collect();
        let x_ref = run_with(sys, Scheme::Heun, 1.0, 1.0, t_end, h_ref, &fine);
        for (e, &h) in errs.iter_mut().zip(hs) {
            let r = (h / h_ref).round() as usize;
            let coarse: Vec<f64> = fine
                .chunks(r)
                .map(|c| c.iter().sum::<f64>() / (r as f64).sqrt())
                .collect();
            *e += (run_with(sys, scheme, 1.0, 1.0, t_end, h, &coarse) - x_ref).abs() / paths as f64;
        }
    }
    errs
}

#[test]
fn strong_order_one_on_ou_and_on_a_delay_equation() {
    let hs: [f64; 4] = [1.0 / 8.0, 1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0];
    for (name, sys) in [
        (
            "OU",
            LinearNeutral {
                a: 1.5,
                b: 0.0,
                c: 0.0,
                tau: 0.0,
                q: 1.0,
            },
        ),
        (
            "SDDE",
            LinearNeutral {
                a: 1.0,
                b: 0.5,
                c: 0.0,
                tau: 1.0,
                q: 1.0,
            },
        ),
    ] {
        for scheme in [Scheme::EulerMaruyama, Scheme::Heun] {
            let errs = strong_errors(&sys, scheme, &hs, 2.0, 200);
            let p = slope(&hs, &errs);
            eprintln!("strong {name} {scheme:?}: order {p:.3}, errors {errs:?}");
            assert!(
                (p - scheme.strong_order()).abs() < 0.2,
                "{name} {scheme:?}: strong order {p:.3}, errors {errs:?}"
            );
        }
    }
}

/// q²/2π ∫|H(iω)|² dω for H = 1/(iω(1 + c e^{−iωτ}) + a − b e^{−iωτ}), by quadrature to Ω
/// plus the tail ∫_Ω^∞ |H|² ≈ 1/((1 − c²) Ω) (|H|² → 1/(ω²|1 + c e^{−iωτ}|²), whose mean
/// over a period is 1/((1 − c²)ω²)).
fn stationary_variance(a: f64, b: f64, c: f64, tau: f64, q: f64) -> f64 {
    let h2 = |w: f64| {
        let e = C((w * tau).cos(), -(w * tau).sin());
        let d = C(0.0, w)
            .mul(C(1.0, 0.0).add(e.mul(C(c, 0.0))))
            .add(C(a, 0.0))
            .add(e.mul(C(-b, 0.0)));
        1.0 / d.norm2()
    };
    let omega = 4000.0;
    let body = gauss(h2, 0.0, omega, 16_000);
    q * q / std::f64::consts::PI * (body + 1.0 / ((1.0 - c * c) * omega))
}

#[test]
fn the_transfer_function_quadrature_gives_the_ou_variance() {
    // H = 1/(iω + a): var = q²/(2a) exactly
    let v = stationary_variance(2.0, 0.0, 0.0, 1.0, 1.5);
    assert!((v / (1.5 * 1.5 / 4.0) - 1.0).abs() < 1e-6, "{v}");
}

#[test]
fn ensemble_variance_of_a_neutral_equation_within_its_confidence_interval() {
    let (a, b, c, tau, q) = (2.0, 0.5, 0.3, 0.5, 1.0);
    let exact = stationary_variance(a, b, c, tau, q);
    let sys = LinearNeutral { a, b, c, tau, q };
    let (h, _) = grid_step(0.01, tau).expect("step");
    let (runs, t_end) = (400, 30.0);
    let mut per_run = Vec::with_capacity(runs);
    for r in 0..runs {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        rng.set_stream(r as u64);
        let (mut s, mut n) = (0.0, 0usize);
        integrate_sde(
            &sys,
            Scheme::Heun,
            &|_t, x: &mut [f64]| x[0] = 0.0,
            0.0,
            &[0.0],
            t_end,
            h,
            |z: &mut [f64]| z[0] = StandardNormal.sample(&mut rng),
            |_n, t, x: &[f64]| {
                if t >= t_end / 2.0 {
                    s += x[0] * x[0];
                    n += 1;
                }
                Control::Continue
            },
        )
        .expect("run");
        per_run.push(s / n as f64);
    }
    let mean = per_run.iter().sum::<f64>() / runs as f64;
    let sd = (per_run.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (runs - 1) as f64).sqrt();
    let se = sd / (runs as f64).sqrt();
    eprintln!("neutral stationary variance: ensemble {mean} ± {se}, transfer function {exact}");
    // Heun's variance bias is O(h²) ≈ (a h)²/4 relative ≈ 1e-4: negligible beside 3 SE
    assert!(
        (mean - exact).abs() < 3.0 * se,
        "ensemble variance {mean} ± {se} vs transfer function {exact}"
    );
    assert!(
        se / exact < 0.05,
        "confidence interval too wide to test: se {se}"
    );
}

#[test]
fn bad_steps_and_end_times_are_errors_not_panics() {
    let sys = LinearNeutral {
        a: 1.0,
        b: 0.0,
        c: 0.0,
        tau: 1.0,
        q: 1.0,
    };
    let run = |h: f64, t_end: f64| {
        integrate_sde(
            &sys,
            Scheme::Heun,
            &|_t, x: &mut [f64]| x[0] = 0.0,
            0.0,
            &[0.0],
            t_end,
            h,
            |z: &mut [f64]| z[0] = 0.0,
            |_, _, _| Control::Continue,
        )
    };
    for (h, t) in [
        (0.0, 1.0),
        (-1.0, 1.0),
        (f64::NAN, 1.0),
        (0.1, 0.0),
        (0.1, f64::INFINITY),
    ] {
        let e = run(h, t).expect_err("must fail");
        assert!(e.to_string().contains("invalid"), "{e}");
    }
    // the grid: τ/h integral
    assert_eq!(grid_step(0.1, 0.3).map(|g| g.1), Some(3));
    let (h, k) = grid_step(0.007, 0.294).expect("grid");
    assert_eq!(k, 42);
    assert!((h * k as f64 - 0.294).abs() < 1e-15);
}

/// x′ = −x + b₁ x(t − τ₁) + b₂ x(t − τ₂), τ₁ the grid delay, τ₂ a further lag read by
/// interpolation ([`StochasticSystem::other_lags`]).
struct TwoLags {
    b1: f64,
    tau1: f64,
    b2: f64,
    tau2: [f64; 1],
}

impl StochasticSystem for TwoLags {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        self.tau1
    }
    fn other_lags(&self) -> &[f64] {
        &self.tau2
    }
    fn drift(&self, _t: f64, x: &[f64], xt: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        // the lag slices hold x(t − τ₁), then x(t − τ₂)
        dy[0] = -x[0] + self.b1 * xt[0] + self.b2 * xt[1];
        Ok(())
    }
    fn diffusion(&self, g: &mut [f64]) {
        g[0] = 0.0;
    }
}

#[test]
fn a_further_lag_off_the_grid_keeps_heuns_order_2() {
    // x ≡ 1 on the history, x(0) = 1, lags 1 and 0.37 (0.37/h = 7.4 … 59.2 steps, or the
    // grid lag 0.37 and 1/h = 2.7 … 21.6 off it). Method of steps: on [0, 0.37] both lags
    // read the history, x′ = −x + b₁ + b₂, x = c + (1 − c)e^{−t} with c = b₁ + b₂; on
    // [0.37, 0.74] x(t − 0.37) = c + (1 − c)e^{−(t − 0.37)} and x(t − 1) = 1, so
    // x′ + x = b_far + b_near (c + (1 − c) e^{0.37} e^{−t}), whose solution through x(0.37) is
    // x = A + (C + B t) e^{−t}, A = b_far + b_near c, B = b_near (1 − c) e^{0.37}.
    let (b_far, b_near) = (0.5, 0.3);
    let c = b_far + b_near;
    let s = 0.37f64;
    let a = b_far + b_near * c;
    let b = b_near * (1.0 - c) * s.exp();
    let x_s = c + (1.0 - c) * (-s).exp();
    let cc = (x_s - a) * s.exp() - b * s;
    let exact = |t: f64| a + (cc + b * t) * (-t).exp();
    for (name, sys, t_end, unit) in [
        (
            "grid lag 1, other 0.37",
            TwoLags {
                b1: b_far,
                tau1: 1.0,
                b2: b_near,
                tau2: [s],
            },
            0.7,
            1.0,
        ),
        (
            "grid lag 0.37, other 1",
            TwoLags {
                b1: b_near,
                tau1: s,
                b2: b_far,
                tau2: [1.0],
            },
            2.0 * s,
            s,
        ),
    ] {
        let hs: Vec<f64> = [20.0, 40.0, 80.0, 160.0].iter().map(|k| unit / k).collect();
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let mut last = (f64::NAN, f64::NAN);
                let run = integrate_sde(
                    &sys,
                    Scheme::Heun,
                    &|_t, x: &mut [f64]| x[0] = 1.0,
                    0.0,
                    &[1.0],
                    t_end,
                    h,
                    |z: &mut [f64]| z[0] = 0.0,
                    |_n, t, x: &[f64]| {
                        last = (t, x[0]);
                        Control::Continue
                    },
                )
                .expect("run");
                assert!((run.h - h).abs() < 1e-15 && (last.0 - t_end).abs() < 1e-12);
                (last.1 - exact(t_end)).abs()
            })
            .collect();
        let p = slope(&hs, &errs);
        eprintln!("{name}: order {p:.3}, errors {errs:?}");
        assert!(
            (p - 2.0).abs() < 0.15,
            "{name}: order {p:.3}, errors {errs:?}"
        );
        assert!(errs[3] < 1e-6, "{name}: {errs:?}");
    }
    // a further lag is at least one step: a lag 0.004 < h = 0.01 shortens the step
    assert_eq!(
        wobble_ode::sde::grid_step_lags(0.01, 1.0, &[0.004]).map(|g| g.1),
        Some(250)
    );
    assert_eq!(wobble_ode::sde::grid_step_lags(0.01, 0.0, &[0.5]), None);
}
