//! A retarded delay equation with a known solution: x′(t) = −x(t − 1), x ≡ 1 on [−1, 0].
//!
//! Exact solution (method of steps, e.g. Bellen & Zennaro §1.1): for t ≥ 0,
//! x(t) = Σ_{k=0}^{⌊t⌋+1} (−1)^k (t − k + 1)^k / k!. It is cross-checked here against the
//! piecewise-polynomial recursion x_k′ = −x_{k−1}, x_k(0) = x_{k−1}(1). (The convergence order
//! of the retarded case is measured in `neutral.rs` on x′ = −2x + x(t − 1), whose solution is
//! not a polynomial.)

use crate::common;

use common::Retarded;
use wobble_ode::{solve_neutral, Method, Options};

fn ones(_t: f64, x: &mut [f64], d: &mut [f64]) {
    x[0] = 1.0;
    d[0] = 0.0;
}

fn exact(t: f64) -> f64 {
    let n = t.floor() as i32 + 1;
    let mut sum = 0.0;
    let mut fact = 1.0;
    for k in 0..=n {
        if k > 0 {
            fact *= k as f64;
        }
        let base = t - k as f64 + 1.0;
        if base > 0.0 {
            sum += (-1f64).powi(k) * base.powi(k) / fact;
        }
    }
    sum
}

/// Polynomial coefficients of x on [k, k+1] in s = t − k, k = 0..n.
fn recursion(n: usize) -> Vec<Vec<f64>> {
    let mut prev = vec![1.0];
    let mut out = Vec::new();
    for _ in 0..n {
        let start: f64 = prev.iter().sum(); // x_{k-1}(1)
        let mut next = vec![start];
        next.extend(prev.iter().enumerate().map(|(i, c)| -c / (i + 1) as f64));
        out.push(next.clone());
        prev = next;
    }
    out
}

#[test]
fn closed_form_agrees_with_recursion() {
    let polys = recursion(12);
    for i in 0..120 {
        let t = i as f64 * 0.1 + 0.05;
        let k = t.floor() as usize;
        let s = t - k as f64;
        let v = polys[k].iter().rev().fold(0.0, |a, &c| a * s + c);
        assert!((v - exact(t)).abs() < 1e-13, "t = {t}: {v} vs {}", exact(t));
    }
}

#[test]
fn adaptive_solution_matches_at_t10() {
    for (method, tol) in [(Method::Dop853, 1e-12), (Method::Dopri5, 1e-12)] {
        let sol = solve_neutral(
            &Retarded,
            &ones,
            0.0,
            &[1.0],
            10.0,
            &Options::new(method, tol, 1e-14),
            &[],
        )
        .unwrap();
        let err = (sol.x_final()[0] - exact(10.0)).abs();
        let mut worst: f64 = 0.0;
        let mut x = [0.0];
        for i in 0..1000 {
            let t = i as f64 * 0.01;
            sol.eval(t, &mut x).unwrap();
            worst = worst.max((x[0] - exact(t)).abs());
        }
        println!(
            "{method:?}: x(10) error {err:.2e}, dense max error {worst:.2e}, {} steps",
            sol.stats().accepted
        );
        assert!(err < 1e-10 && worst < 1e-10);
    }
}
