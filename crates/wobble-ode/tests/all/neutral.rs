//! The neutral solver against exact solutions derived here.
//!
//! Test equation (from the brief): x′(t) = −2x(t) + 0.5x′(t−1) + x(t−1), x ≡ 1 on [−1, 0].
//!
//! Derivation. On [k, k+1] write x(k+s) = a_k(s) + b_k(s)e^{λs} (λ = −2) with polynomials
//! a_k, b_k. With the forcing F = p x′_{k−1} + q x_{k−1} = A(s) + B(s)e^{λs},
//! A = p a′ + q a, B = p(b′ + λb) + q b, the equation y′ − λy = F is solved by
//! a_k = −Σ_m A^{(m)}/λ^{m+1} (a polynomial), b_k = C + ∫₀^s B, with C fixed by continuity
//! x_k(0) = x_{k−1}(1) (or x(0) = x0 for k = 0). For p = 0.5, q = 1 the e^{λs} part of the
//! forcing vanishes (p λ + q = 0), every a_k, b_k is constant, and
//! x(k+1) = 2^{−(k+1)}(1 − e^{−2}) + e^{−2} x(k), which gives x(20) = 1.1306393171215404e−6.
//! The f64 recursion is checked by its residual in the equation (≤ 1e−15) and by this
//! independent scalar recursion.

use crate::common;
use common::{fmt_e, slope};
use wobble_ode::{solve_neutral, Direction, Event, Method, NeutralDdeSystem, Options, RhsError};

/// x′ = λx + p x′(t−1) + q x(t−1).
struct Neutral {
    lam: f64,
    p: f64,
    q: f64,
}
impl NeutralDdeSystem for Neutral {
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
        d[0] = self.lam * x[0] + self.p * dxl[0] + self.q * xl[0];
        Ok(())
    }
    fn states_jump(&self) -> bool {
        true
    }
    /// 𝒟 = x − p x(t−1) continuous: x(t⁺) = x(t⁻) + p (x(t⁺−1) − x(t⁻−1)).
    fn jump(
        &self,
        _t: f64,
        x: &[f64],
        lag_left: &[f64],
        lag_right: &[f64],
        x_right: &mut [f64],
    ) -> Result<(), RhsError> {
        x_right[0] = x[0] + self.p * (lag_right[0] - lag_left[0]);
        Ok(())
    }
}

fn peval(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &v| acc * s + v)
}
fn pder(c: &[f64]) -> Vec<f64> {
    c.iter()
        .enumerate()
        .skip(1)
        .map(|(i, &v)| i as f64 * v)
        .collect()
}
fn padd(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    (0..n)
        .map(|i| a.get(i).unwrap_or(&0.0) + b.get(i).unwrap_or(&0.0))
        .collect()
}
fn pscale(a: &[f64], s: f64) -> Vec<f64> {
    a.iter().map(|v| v * s).collect()
}

/// Exact piecewise solution x(k+s) = a_k(s) + b_k(s) e^{λs}, history ≡ h0, x(0) = x0.
struct Exact {
    lam: f64,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
}
impl Exact {
    fn new(sys: &Neutral, h0: f64, x0: f64, n: usize) -> Self {
        Self::with_concept(sys, h0, x0, n, false)
    }
    /// With `hale`, x jumps at every k by p times its jump at k − 1 (x0 − h0 at 0), so that
    /// 𝒟 = x − p x(t−1) is continuous; otherwise x is continuous (the pointwise solution).
    fn with_concept(sys: &Neutral, h0: f64, x0: f64, n: usize, hale: bool) -> Self {
        let lam = sys.lam;
        let mut jump = x0 - h0;
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let (mut ap, mut bp) = (vec![h0], vec![0.0]);
        let mut start = x0;
        for _ in 0..n {
            let big_a = padd(&pscale(&pder(&ap), sys.p), &pscale(&ap, sys.q));
            let big_b = padd(
                &pscale(&padd(&pder(&bp), &pscale(&bp, lam)), sys.p),
                &pscale(&bp, sys.q),
            );
            let mut alpha = vec![0.0; big_a.len()];
            let mut dm = big_a.clone();
            let mut lp = lam;
            while !dm.is_empty() {
                alpha = padd(&alpha, &pscale(&dm, -1.0 / lp));
                dm = pder(&dm);
                lp *= lam;
            }
            let mut beta = vec![0.0];
            beta.extend(big_b.iter().enumerate().map(|(i, v)| v / (i + 1) as f64));
            beta[0] = start - peval(&alpha, 0.0);
            start = peval(&alpha, 1.0) + peval(&beta, 1.0) * lam.exp();
            if hale {
                jump *= sys.p;
                start += jump;
            }
            a.push(alpha.clone());
            b.push(beta.clone());
            ap = alpha;
            bp = beta;
        }
        Self { lam, a, b }
    }
    fn k_s(&self, t: f64) -> (usize, f64) {
        let k = (t.floor() as usize).min(self.a.len() - 1);
        (k, t - k as f64)
    }
    fn x(&self, t: f64) -> f64 {
        let (k, s) = self.k_s(t);
        peval(&self.a[k], s) + peval(&self.b[k], s) * (self.lam * s).exp()
    }
    fn dx(&self, t: f64) -> f64 {
        let (k, s) = self.k_s(t);
        let b = &self.b[k];
        peval(&pder(&self.a[k]), s)
            + (peval(&pder(b), s) + self.lam * peval(b, s)) * (self.lam * s).exp()
    }
}

const TEST_EQ: Neutral = Neutral {
    lam: -2.0,
    p: 0.5,
    q: 1.0,
};
/// A second equation whose solution has growing polynomial degrees (p λ + q ≠ 0).
const GENERAL_EQ: Neutral = Neutral {
    lam: -2.0,
    p: 0.5,
    q: 0.3,
};
const X20: f64 = 1.130_639_317_121_540_4e-6;

fn ones(_t: f64, x: &mut [f64], d: &mut [f64]) {
    x[0] = 1.0;
    d[0] = 0.0;
}

#[test]
fn exact_solution_is_accurate() {
    for (sys, n) in [(TEST_EQ, 20), (GENERAL_EQ, 20)] {
        let ex = Exact::new(&sys, 1.0, 1.0, n);
        let mut worst: f64 = 0.0;
        for k in 1..n {
            // continuity at k and residual at interior points
            let c = ex.x(k as f64 - 1e-300_f64.max(0.0));
            let left = peval(&ex.a[k - 1], 1.0) + peval(&ex.b[k - 1], 1.0) * sys.lam.exp();
            worst = worst.max((c - left).abs() / left.abs());
            for j in 1..8 {
                let t = k as f64 + j as f64 / 8.0;
                let terms = [
                    ex.dx(t),
                    sys.lam * ex.x(t),
                    sys.p * ex.dx(t - 1.0),
                    sys.q * ex.x(t - 1.0),
                ];
                let r = terms[0] - terms[1] - terms[2] - terms[3];
                let scale = terms.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                worst = worst.max(r.abs() / scale);
            }
        }
        println!(
            "exact recursion (q = {}): worst relative residual {worst:e}",
            sys.q
        );
        // f64 rounding only: 2e-16 for the test equation (constant a_k, b_k); for q = 0.3
        // the degree of b_k grows to 21 and the residual stays below 1e-12.
        assert!(worst < if sys.q == 1.0 { 1e-15 } else { 1e-12 });
    }
    // Independent scalar recursion for the test equation.
    let e2 = (-2.0f64).exp();
    let mut v = 1.0;
    for k in 0..20 {
        v = 0.5f64.powi(k + 1) * (1.0 - e2) + e2 * v;
    }
    let ex = Exact::new(&TEST_EQ, 1.0, 1.0, 21);
    assert!((ex.x(20.0) - v).abs() / v < 1e-14);
    assert!((v - X20).abs() / X20 < 1e-14, "{v:e}");
    // Degrees really are 0 for the test equation and grow for the general one.
    assert!(ex.b.iter().all(|b| b[1..].iter().all(|&c| c == 0.0)));
    let g = Exact::new(&GENERAL_EQ, 1.0, 1.0, 5);
    assert!(g.b[4].len() >= 5);
}

#[test]
fn reaches_x20_to_1e9() {
    for (method, rtol) in [(Method::Dop853, 1e-9), (Method::Dopri5, 1e-10)] {
        let opts = Options::new(method, rtol, 1e-20);
        let sol = solve_neutral(&TEST_EQ, &ones, 0.0, &[1.0], 20.0, &opts, &[]).unwrap();
        let rel = (sol.x_final()[0] - X20).abs() / X20;
        let s = sol.stats();
        println!(
            "{method:?}: x(20) rel err {rel:.2e}, {} acc {} rej {} f",
            s.accepted, s.rejected, s.rhs_evals
        );
        assert!(rel < 1e-9, "{method:?}: {rel:e}");
        // Every breakpoint 1..20 is a step end, exactly.
        for k in 1..=20 {
            assert!(sol.t().contains(&(k as f64)), "breakpoint {k} missing");
        }
    }
}

#[test]
fn derivative_jumps_at_breakpoints_are_kept() {
    // x′(0+) = −2 + 1 = −1, x′(0−) = 0, so x′ jumps by p·(−1) = −0.5 at t = 1, by p²·(−1) at 2.
    let opts = Options::new(Method::Dop853, 1e-12, 1e-14);
    let sol = solve_neutral(&TEST_EQ, &ones, 0.0, &[1.0], 3.0, &opts, &[]).unwrap();
    let ex = Exact::new(&TEST_EQ, 1.0, 1.0, 3);
    let mut r = [0.0];
    let mut l = [0.0];
    for (k, jump) in [(1.0, -0.5), (2.0, -0.25)] {
        sol.eval_derivative(k, &mut r).unwrap();
        sol.eval_derivative(k - 1e-9, &mut l).unwrap();
        assert!(
            (r[0] - l[0] - jump).abs() < 1e-7,
            "jump at {k}: {}",
            r[0] - l[0]
        );
        assert!((r[0] - ex.dx(k)).abs() < 1e-10);
    }
}

/// Max errors of x and x′ over interior sample points with constant steps 1/n on [0, T].
fn fixed_errors(sys: &Neutral, method: Method, n: usize, t_end: f64) -> (f64, f64) {
    let ex = Exact::new(sys, 1.0, 1.0, t_end as usize + 1);
    let opts = Options::fixed(method, 1.0 / n as f64);
    let sol = solve_neutral(sys, &ones, 0.0, &[1.0], t_end, &opts, &[]).unwrap();
    let (mut ex_max, mut edx_max) = (0.0f64, 0.0f64);
    let mut x = [0.0];
    let mut d = [0.0];
    for i in 0..(t_end as usize * 40) {
        let t = (i as f64 + 0.37) / 40.0;
        sol.eval(t, &mut x).unwrap();
        sol.eval_derivative(t, &mut d).unwrap();
        ex_max = ex_max.max((x[0] - ex.x(t)).abs());
        edx_max = edx_max.max((d[0] - ex.dx(t)).abs());
    }
    (ex_max, edx_max)
}

fn neutral_orders(sys: &Neutral, method: Method, ns: &[usize]) -> (f64, f64) {
    let hs: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let (ex, edx): (Vec<f64>, Vec<f64>) = ns
        .iter()
        .map(|&n| fixed_errors(sys, method, n, 5.0))
        .unzip();
    let (px, pdx) = (slope(&hs, &ex), slope(&hs, &edx));
    println!(
        "{method:?}: x errors {} (order {px:.2}); x′ errors {} (order {pdx:.2})",
        fmt_e(&ex),
        fmt_e(&edx)
    );
    (px, pdx)
}

#[test]
fn neutral_convergence_order_dop853() {
    // Dense output of order 7; its derivative (the x′ history) has local error O(h^7).
    for sys in [TEST_EQ, GENERAL_EQ] {
        let (px, pdx) = neutral_orders(&sys, Method::Dop853, &[2, 3, 4, 6]);
        assert!(px > 6.7, "x order {px}");
        assert!(pdx > 6.7, "x′ order {pdx}");
    }
}

#[test]
fn neutral_convergence_order_dopri5() {
    // Dense output of order 4; its derivative has local error O(h^4).
    for sys in [TEST_EQ, GENERAL_EQ] {
        let (px, pdx) = neutral_orders(&sys, Method::Dopri5, &[4, 8, 16, 32]);
        assert!(px > 3.8, "x order {px}");
        assert!(pdx > 3.8, "x′ order {pdx}");
    }
}

#[test]
fn state_at_t0_may_differ_from_history() {
    // Zero history, x(0) = 0.1: the same derivation with h0 = 0, x0 = 0.1.
    let zeros = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = 0.0;
        d[0] = 0.0;
    };
    for sys in [TEST_EQ, GENERAL_EQ] {
        let ex = Exact::new(&sys, 0.0, 0.1, 11);
        let opts = Options::new(Method::Dop853, 1e-12, 1e-16);
        let sol = solve_neutral(&sys, &zeros, 0.0, &[0.1], 10.0, &opts, &[]).unwrap();
        let mut x = [0.0];
        for t in [0.5, 1.0, 1.5, 4.25, 10.0] {
            sol.eval(t, &mut x).unwrap();
            // Relative to the initial size: for q = 1 the solution is 0.1 e^{−2t}, which decays
            // faster than the neutral modes 2^{−t}, so pointwise relative error must grow.
            let err = (x[0] - ex.x(t)).abs() / 0.1;
            println!(
                "q = {}, t = {t}: x = {:e}, err/0.1 {err:.2e}",
                sys.q,
                ex.x(t)
            );
            assert!(err < 1e-11, "t = {t}: err {err:e}");
        }
    }
}

#[test]
fn terminal_event_in_a_delay_equation() {
    // On [1, 2]: x = 1/4 + C e^{−2s}, C = x(1) − 1/4 = 1/4 + e^{−2}/2; x = 1/2 at s = −ln(1/(4C))/2.
    let c = 0.25 + 0.5 * (-2.0f64).exp();
    let t_exact = 1.0 - 0.5 * (0.25 / c).ln();
    let opts = Options::new(Method::Dop853, 1e-10, 1e-14);
    let events = [Event::new(|_t, x: &[f64]| x[0] - 0.5)
        .direction(Direction::Falling)
        .terminal()];
    let sol = solve_neutral(&TEST_EQ, &ones, 0.0, &[1.0], 20.0, &opts, &events).unwrap();
    let e = sol.terminal_event().unwrap();
    assert!((e.t - t_exact).abs() < 1e-10, "{}", e.t - t_exact);
    assert_eq!(sol.t_final(), e.t);
}

/// Two decoupled copies of the test equation (exercises dim > 1 and per-component history).
struct Pair;
impl NeutralDdeSystem for Pair {
    fn dim(&self) -> usize {
        2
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
        for i in 0..2 {
            d[i] = -2.0 * x[i] + 0.5 * dxl[i] + xl[i];
        }
        Ok(())
    }
}

#[test]
fn two_components_zero_history_with_a_jump_in_one() {
    // Component 0: history 0, x(0) = 0.1; component 1: history 1, x(0) = 1.
    let hist = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x.copy_from_slice(&[0.0, 1.0]);
        d.fill(0.0);
    };
    let e0 = Exact::new(&TEST_EQ, 0.0, 0.1, 8);
    let e1 = Exact::new(&TEST_EQ, 1.0, 1.0, 8);
    for method in [Method::Dop853, Method::Dopri5] {
        let sol = solve_neutral(
            &Pair,
            &hist,
            0.0,
            &[0.1, 1.0],
            7.5,
            &Options::new(method, 1e-11, 1e-14),
            &[],
        )
        .unwrap();
        let mut x = [0.0; 2];
        for t in [0.3, 1.0, 2.7, 7.5] {
            sol.eval(t, &mut x).unwrap();
            assert!((x[0] - e0.x(t)).abs() < 1e-12, "{method:?} t = {t}");
            assert!(
                (x[1] - e1.x(t)).abs() / e1.x(t) < 1e-9,
                "{method:?} t = {t}"
            );
        }
    }
}

#[test]
fn retarded_convergence_orders() {
    // p = 0: x′ = −2x + x(t − 1). Only x(t − τ) (dense order q ≥ p − 1) enters, so the global
    // order is the method's: 8 and 5.
    let sys = Neutral {
        lam: -2.0,
        p: 0.0,
        q: 1.0,
    };
    // Reference value used by benches/neutral.rs and benches/peers/retarded_jitcdde.py.
    let ex = Exact::new(&sys, 1.0, 1.0, 11);
    assert!((ex.x(10.0) - 1.053_637_060_218_836_1e-2).abs() < 1e-16);
    let (px, _) = neutral_orders(&sys, Method::Dop853, &[2, 3, 4, 6]);
    assert!((px - 8.0).abs() < 0.5, "{px}");
    let (px, _) = neutral_orders(&sys, Method::Dopri5, &[4, 8, 16, 32]);
    assert!((px - 5.0).abs() < 0.4, "{px}");
}

#[test]
fn neutral_error_is_tolerance_proportional() {
    // Defect control keeps the x′ history at the tolerance, so x(20) follows rtol.
    for (method, factor) in [(Method::Dop853, 5.0), (Method::Dopri5, 10.0)] {
        for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12] {
            let sol = solve_neutral(
                &TEST_EQ,
                &ones,
                0.0,
                &[1.0],
                20.0,
                &Options::new(method, rtol, 1e-20),
                &[],
            )
            .unwrap();
            let rel = (sol.x_final()[0] - X20).abs() / X20;
            println!(
                "{method:?} rtol {rtol:e}: rel err {rel:.2e}, {} rhs evals",
                sol.stats().rhs_evals
            );
            assert!(rel < factor * rtol, "{method:?} rtol {rtol}: {rel}");
        }
    }
}

#[test]
fn steps_never_exceed_the_delay() {
    // Asking for steps of 5τ (fixed) or an initial step of 3τ: every step is still ≤ τ and ends
    // on the breakpoints.
    let tau = 0.5;
    let sys = Half;
    let mut adaptive = Options::new(Method::Dop853, 1e-6, 1e-9);
    adaptive.h_init = Some(3.0 * tau);
    for opts in [Options::fixed(Method::Dopri5, 5.0 * tau), adaptive] {
        let sol = solve_neutral(&sys, &ones, 0.0, &[1.0], 4.0, &opts, &[]).unwrap();
        let ts = sol.t();
        assert!(ts.windows(2).all(|w| w[1] - w[0] <= tau), "{ts:?}");
        for k in 1..=8 {
            assert!(
                ts.contains(&(k as f64 * tau)),
                "breakpoint {} missing",
                k as f64 * tau
            );
        }
        assert_eq!(sol.state(ts.len() - 1).unwrap(), sol.x_final());
        assert!(sol.state(ts.len()).is_none());
    }
}

/// The test equation with τ = 0.5.
struct Half;
impl NeutralDdeSystem for Half {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        0.5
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

/// Initial data that do not match: history x ≡ 1 on [−1, 0), x(0) = 2. Both solutions by the
/// method of steps ([`Exact::with_concept`]): on [0, 1] they agree (x = 1/4 + ... as above
/// with x(0) = 2); from t = 1 on the pointwise one is continuous and Hale's jumps by
/// p^k (x0 − h0) = 0.5^k at t = k.
#[test]
fn both_solution_concepts_match_their_closed_forms() {
    use wobble_ode::SolutionConcept;
    for sys in [TEST_EQ, GENERAL_EQ] {
        let mut results = Vec::new();
        for concept in SolutionConcept::ALL {
            let hale = concept == SolutionConcept::Hale;
            let ex = Exact::with_concept(&sys, 1.0, 2.0, 7, hale);
            let opts = Options::new(Method::Dop853, 1e-11, 1e-14).solution(concept);
            let sol = solve_neutral(&sys, &ones, 0.0, &[2.0], 6.0, &opts, &[]).unwrap();
            assert_eq!(sol.concept(), Some(concept));
            let mut x = [0.0];
            // (at t_end = 6 the dense output gives the left limit)
            for t in [0.5, 1.0, 1.5, 2.0, 3.25, 5.75] {
                sol.eval(t, &mut x).unwrap();
                let err = (x[0] - ex.x(t)).abs();
                assert!(err < 1e-9, "{concept} q = {}, t = {t}: err {err:e}", sys.q);
            }
            if hale {
                // jumps at 1 … 6 of size 0.5^k, left limits exact; the run ends on the
                // breakpoint 6, so its final state is the right limit there (to be continued)
                // while its dense output ends with the left limit
                assert_eq!(sol.jumps().len(), 6);
                assert!((sol.x_final()[0] - ex.x(6.0)).abs() < 1e-9);
                for (k, j) in sol.jumps().iter().enumerate() {
                    let kk = (k + 1) as f64;
                    assert_eq!(j.t, kk);
                    let size = j.right[0] - j.left[0];
                    assert!((size - 0.5f64.powi(k as i32 + 1)).abs() < 1e-9, "{size}");
                    assert!((j.left[0] - ex.x(kk - 1e-12)).abs() < 1e-9);
                }
            } else {
                assert!(sol.jumps().is_empty());
            }
            sol.eval(1.5, &mut x).unwrap();
            results.push(x[0]);
        }
        // The two are different solutions: at t = 1.5 they differ by the jump 0.5 e^{−1}
        // carried by x′ = −2x (plus what the lag adds), far beyond the tolerance.
        assert!((results[0] - results[1]).abs() > 0.1, "{results:?}");
    }
}

#[test]
fn hale_solution_converges_at_the_method_order() {
    use wobble_ode::SolutionConcept;
    // Constant steps 1/n with τ/h integer; errors against the closed form of Hale's solution.
    let ex = Exact::with_concept(&GENERAL_EQ, 1.0, 2.0, 6, true);
    let mut errs = Vec::new();
    let ns = [4usize, 8, 16, 32];
    for &n in &ns {
        let opts = Options::fixed(Method::Dopri5, 1.0 / n as f64).solution(SolutionConcept::Hale);
        let sol = solve_neutral(&GENERAL_EQ, &ones, 0.0, &[2.0], 5.0, &opts, &[]).unwrap();
        let mut worst: f64 = 0.0;
        let mut x = [0.0];
        for i in 0..200 {
            let t = (i as f64 + 0.37) / 40.0;
            sol.eval(t, &mut x).unwrap();
            worst = worst.max((x[0] - ex.x(t)).abs());
        }
        errs.push(worst);
    }
    let hs: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let order = slope(&hs, &errs);
    println!("Hale, DOPRI5: x errors {} (order {order:.2})", fmt_e(&errs));
    // DOPRI5's dense output is of order 4 (its derivative feeds the neutral term): ≥ 3.8
    // as for the pointwise solution above.
    assert!(order > 3.8, "order {order}");
}

#[test]
fn hale_needs_a_jump_map() {
    use wobble_ode::SolutionConcept;
    let hist = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x.fill(1.0);
        d.fill(0.0);
    };
    let opts = Options::default().solution(SolutionConcept::Hale);
    let err = solve_neutral(&Pair, &hist, 0.0, &[1.0, 1.0], 2.0, &opts, &[]).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("solution") && msg.contains("jump map"),
        "{msg}"
    );
    assert_eq!(
        SolutionConcept::parse("hale").unwrap(),
        SolutionConcept::Hale
    );
    assert!(SolutionConcept::parse("strong").is_err());
}
