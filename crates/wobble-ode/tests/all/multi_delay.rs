//! The multi-delay solver (`solve_multi_delay`) against exact method-of-steps solutions.
//!
//! Expected numbers come from three places:
//! * **hand derivations** by the method of steps, written out at each test (e.g. for
//!   x′ = −x(t−1) − x(t−0.7), x ≡ 1 before 0: x = 1 − 2t on [0, 0.7], then
//!   x = −0.4 − 2(t−0.7) + (t−0.7)² on [0.7, 1], so x(1) = −0.91);
//! * the **exact piecewise-polynomial solution** of a linear system
//!   x′ = B x + Σ_i A_i x(t−τ_i) + Σ_i C_i x′(t−τ_i) (B strictly lower triangular, constant
//!   history), built here by the method of steps on the *full* set of breakpoints
//!   Σ k_i τ_i (no pruning): on each piece every component is a polynomial, the lags are the
//!   earlier pieces shifted (Taylor shift), and the components are integrated in order.
//!   [`Exact`] is checked against the hand values and by its residual in the equation;
//! * **third-party problem statements** (re-derived, no code copied): the two-delay problem
//!   of DelayDiffEq.jl's problem library (`prob_dde_constant_2delays`:
//!   u′ = −u(t−1/3) − u(t−1/5), u ≡ 0 before 0, u(0) = 1) and dde23's first example
//!   (Shampine & Thompson, Appl. Numer. Math. 37 (2001), `ddex1`, from Wille' & Baker:
//!   y1′ = y1(t−1), y2′ = y1(t−1) + y2(t−0.2), y3′ = y2, history 1). Both are linear with
//!   constant history, so their reference is [`Exact`]. And the nonlinear infectious-disease
//!   model of HNW I §II.17 (delays 1 and 10), checked by its exact invariant y1 + y2 + y3.
//!   (DDETST's own constant-delay problems, A1 and E1/E2 in DelayDiffEq's listing, have one
//!   delay each.)
//!
//! The one-delay path (`solve_neutral`) and this one with m = 1 are compared bit for bit.

// Matrix-vector loops index several arrays; iterators would hide the formulas.
#![allow(clippy::needless_range_loop)]

use crate::common::slope;
use wobble_ode::{
    multi_delay_breakpoints, solve_multi_delay, solve_neutral, Error, Lags, Method,
    MultiDelaySystem, NeutralDdeSystem, Options, RhsError, SolutionConcept,
};

// ---------------------------------------------------------------- polynomials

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
/// ∫₀^s p, plus the constant `c0`.
fn pint(c: &[f64], c0: f64) -> Vec<f64> {
    let mut out = vec![c0];
    out.extend(c.iter().enumerate().map(|(i, &v)| v / (i + 1) as f64));
    out
}
fn padd_scaled(acc: &mut Vec<f64>, b: &[f64], k: f64) {
    if acc.len() < b.len() {
        acc.resize(b.len(), 0.0);
    }
    for (a, &v) in acc.iter_mut().zip(b) {
        *a += k * v;
    }
}
/// q(s) = p(s + d) (repeated synthetic division).
fn pshift(p: &[f64], d: f64) -> Vec<f64> {
    let mut q = p.to_vec();
    let n = q.len();
    for i in 0..n {
        for j in (i..n - 1).rev() {
            q[j] += d * q[j + 1];
        }
    }
    q
}

// ---------------------------------------------------------------- the linear system

/// x′ = B x + Σ_i A_i x(t−τ_i) + Σ_i C_i x′(t−τ_i); delay i is neutral iff C_i ≠ 0.
/// Hale's jump map of 𝒟 = x − Σ_i C_i x(t−τ_i): x(t⁺) = x(t⁻) + Σ_i C_i (right_i − left_i).
#[derive(Clone)]
struct Linear {
    dim: usize,
    delays: Vec<f64>,
    b: Vec<f64>,
    a: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    /// Declared neutral (may be wider than C ≠ 0, to test the rule).
    neutral: Vec<bool>,
    depth: Option<usize>,
}

impl Linear {
    fn scalar(delays: &[f64], a: &[f64], c: &[f64]) -> Self {
        Self {
            dim: 1,
            delays: delays.to_vec(),
            b: vec![0.0],
            a: a.iter().map(|&v| vec![v]).collect(),
            c: c.iter().map(|&v| vec![v]).collect(),
            neutral: c.iter().map(|&v| v != 0.0).collect(),
            depth: None,
        }
    }
}

impl MultiDelaySystem for Linear {
    fn dim(&self) -> usize {
        self.dim
    }
    fn delays(&self) -> &[f64] {
        &self.delays
    }
    fn is_neutral(&self, i: usize) -> bool {
        self.neutral[i]
    }
    fn rhs(&self, _t: f64, x: &[f64], lags: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
        let n = self.dim;
        for r in 0..n {
            let mut v = 0.0;
            for k in 0..n {
                v += self.b[r * n + k] * x[k];
            }
            for i in 0..self.delays.len() {
                let xl = lags.x(i);
                for k in 0..n {
                    v += self.a[i][r * n + k] * xl[k];
                }
                if self.c[i].iter().any(|&c| c != 0.0) {
                    let dl = lags.dx(i);
                    for k in 0..n {
                        v += self.c[i][r * n + k] * dl[k];
                    }
                }
            }
            d[r] = v;
        }
        Ok(())
    }
    fn states_jump(&self) -> bool {
        true
    }
    fn jump(
        &self,
        _t: f64,
        x: &[f64],
        left: &[f64],
        right: &[f64],
        out: &mut [f64],
    ) -> Result<(), RhsError> {
        let n = self.dim;
        out.copy_from_slice(x);
        for i in 0..self.delays.len() {
            for r in 0..n {
                for k in 0..n {
                    out[r] += self.c[i][r * n + k] * (right[i * n + k] - left[i * n + k]);
                }
            }
        }
        Ok(())
    }
    fn breakpoint_depth(&self) -> Option<usize> {
        self.depth
    }
}

// ---------------------------------------------------------------- exact solution

/// The exact solution of a [`Linear`] system with constant history `h` before 0 and
/// x(0) = x0, piece by piece on every breakpoint Σ k_i τ_i ≤ t_max.
struct Exact {
    starts: Vec<f64>,
    /// pieces[j][component] = polynomial in s = t − starts[j].
    pieces: Vec<Vec<Vec<f64>>>,
    /// The history: one polynomial in t per component.
    h: Vec<Vec<f64>>,
}

const TOL: f64 = 1e-12;

impl Exact {
    fn new(sys: &Linear, h: &[f64], x0: &[f64], t_max: f64, hale: bool) -> Self {
        let h: Vec<Vec<f64>> = h.iter().map(|&v| vec![v]).collect();
        Self::with_history(sys, &h, x0, t_max, hale)
    }

    /// History polynomials `h[component]` in t.
    fn with_history(sys: &Linear, h: &[Vec<f64>], x0: &[f64], t_max: f64, hale: bool) -> Self {
        let n = sys.dim;
        // every combination, no pruning
        let mut sums = vec![0.0];
        for &tau in &sys.delays {
            let mut next = Vec::new();
            for &s in &sums {
                let mut k = 0.0;
                while s + k * tau <= t_max + TOL {
                    next.push(s + k * tau);
                    k += 1.0;
                }
            }
            sums = next;
        }
        sums.sort_by(f64::total_cmp);
        let mut starts: Vec<f64> = Vec::new();
        for s in sums {
            if starts.last().is_none_or(|&l| s - l > TOL) && s < t_max - TOL {
                starts.push(s);
            }
        }
        let mut ex = Exact {
            starts: starts.clone(),
            pieces: Vec::new(),
            h: h.to_vec(),
        };
        for (j, &b) in starts.iter().enumerate() {
            // lagged polynomials and their derivatives
            let mut forcing = vec![Vec::<f64>::new(); n];
            let mut x_start: Vec<f64> = if j == 0 {
                x0.to_vec()
            } else {
                let len = b - starts[j - 1];
                ex.pieces[j - 1].iter().map(|p| peval(p, len)).collect()
            };
            for (i, &tau) in sys.delays.iter().enumerate() {
                let a = b - tau;
                let lag: Vec<Vec<f64>> = if a < -TOL {
                    h.iter().map(|p| pshift(p, a)).collect()
                } else {
                    let l = ex.piece_of(a);
                    let d = a - ex.starts[l];
                    ex.pieces[l].iter().map(|p| pshift(p, d)).collect()
                };
                for r in 0..n {
                    for k in 0..n {
                        padd_scaled(&mut forcing[r], &lag[k], sys.a[i][r * n + k]);
                        padd_scaled(&mut forcing[r], &pder(&lag[k]), sys.c[i][r * n + k]);
                    }
                }
                if hale && j > 0 && a > -TOL {
                    // the lag's jump, if it sits on a breakpoint (or on 0)
                    let l = ex.piece_of(a);
                    if (ex.starts[l] - a).abs() <= TOL {
                        let left: Vec<f64> = if l == 0 {
                            h.iter().map(|p| p[0]).collect()
                        } else {
                            let len = ex.starts[l] - ex.starts[l - 1];
                            ex.pieces[l - 1].iter().map(|p| peval(p, len)).collect()
                        };
                        for r in 0..n {
                            for k in 0..n {
                                x_start[r] += sys.c[i][r * n + k] * (ex.pieces[l][k][0] - left[k]);
                            }
                        }
                    }
                }
            }
            // components in order (B strictly lower triangular)
            let mut comps: Vec<Vec<f64>> = Vec::with_capacity(n);
            for r in 0..n {
                let mut rhs = forcing[r].clone();
                for k in 0..r {
                    padd_scaled(&mut rhs, &comps[k], sys.b[r * n + k]);
                }
                comps.push(pint(&rhs, x_start[r]));
            }
            ex.pieces.push(comps);
        }
        ex
    }

    /// Largest piece index with start ≤ t + TOL.
    fn piece_of(&self, t: f64) -> usize {
        self.starts
            .partition_point(|&s| s <= t + TOL)
            .saturating_sub(1)
    }

    fn x(&self, t: f64, r: usize) -> f64 {
        if t < 0.0 {
            return peval(&self.h[r], t);
        }
        let j = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        peval(&self.pieces[j][r], t - self.starts[j])
    }

    fn dx(&self, t: f64, r: usize) -> f64 {
        if t < 0.0 {
            return peval(&pder(&self.h[r]), t);
        }
        let j = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        peval(&pder(&self.pieces[j][r]), t - self.starts[j])
    }

    /// Worst relative residual of the equation at interior points of every piece.
    fn residual(&self, sys: &Linear, t_max: f64) -> f64 {
        let n = sys.dim;
        let mut worst: f64 = 0.0;
        for (j, &b) in self.starts.iter().enumerate() {
            let e = self.starts.get(j + 1).copied().unwrap_or(t_max);
            for q in 1..6 {
                let t = b + (e - b) * q as f64 / 6.0;
                for r in 0..n {
                    let mut terms = vec![self.dx(t, r)];
                    for k in 0..n {
                        terms.push(-sys.b[r * n + k] * self.x(t, k));
                    }
                    for (i, &tau) in sys.delays.iter().enumerate() {
                        for k in 0..n {
                            terms.push(-sys.a[i][r * n + k] * self.x(t - tau, k));
                            terms.push(-sys.c[i][r * n + k] * self.dx(t - tau, k));
                        }
                    }
                    let res: f64 = terms.iter().sum();
                    let scale = terms.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
                    worst = worst.max(res.abs() / scale);
                }
            }
        }
        worst
    }
}

fn constant(v: f64) -> impl Fn(f64, &mut [f64], &mut [f64]) {
    move |_t, x: &mut [f64], d: &mut [f64]| {
        x.fill(v);
        d.fill(0.0);
    }
}

/// Worst error of the solver's step values against the exact solution (relative to
/// max(1, |x|)).
fn worst_error(sol: &wobble_ode::Solution, ex: &Exact, hale: bool) -> f64 {
    let mut worst: f64 = 0.0;
    for (i, &t) in sol.t().iter().enumerate() {
        let x = sol.state(i).unwrap();
        for (r, &v) in x.iter().enumerate() {
            // at a Hale jump the stored state is the right limit: the exact piece starting there
            let e = if hale {
                let j = ex.piece_of(t);
                peval(&ex.pieces[j][r], t - ex.starts[j])
            } else {
                ex.x(t, r)
            };
            worst = worst.max((v - e).abs() / e.abs().max(1.0));
        }
    }
    worst
}

// ---------------------------------------------------------------- exact problems

/// x′ = −x(t−1) − x(t−0.7), x ≡ 1 on [−1, 0].
fn retarded_pair() -> Linear {
    Linear::scalar(&[1.0, 0.7], &[-1.0, -1.0], &[0.0, 0.0])
}

/// x′ = −x(t−1) + 0.5 x′(t−0.7), x ≡ 1 on [−1, 0], x(0) = 2 (so x jumps at 0).
fn neutral_pair() -> Linear {
    Linear::scalar(&[1.0, 0.7], &[-1.0, 0.0], &[0.0, 0.5])
}

#[test]
fn exact_solutions_match_hand_derivations() {
    // Retarded pair, by hand: [0, 0.7]: x = 1 − 2t; [0.7, 1]: x′ = −1 − (1 − 2(t − 0.7)),
    // x = −0.4 − 2(t − 0.7) + (t − 0.7)², so x(0.7) = −0.4 and x(1) = −0.91.
    let sys = retarded_pair();
    let ex = Exact::new(&sys, &[1.0], &[1.0], 5.0, false);
    assert!((ex.x(0.7, 0) + 0.4).abs() < 1e-15);
    assert!((ex.x(1.0, 0) + 0.91).abs() < 1e-15);
    assert!((ex.x(0.85, 0) - (-0.4 - 0.3 + 0.0225)).abs() < 1e-15);
    let res = ex.residual(&sys, 5.0);
    println!("retarded pair: exact residual {res:e}");
    assert!(res < 1e-12);
    // Neutral pair, by hand (a = −1, c = 0.5, x0 = 2): [0, 0.7]: x′ = −1, x = 2 − t;
    // [0.7, 1]: x′ = −1 + 0.5·(−1) = −1.5; pointwise x(0.7) = 1.3, x(1) = 1.3 − 0.45 = 0.85.
    // Hale: x(0.7⁺) = x(0.7⁻) + 0.5 (x(0⁺) − x(0⁻)) = 1.3 + 0.5 = 1.8, x(1) = 1.35.
    let sys = neutral_pair();
    for (hale, x1) in [(false, 0.85), (true, 1.35)] {
        let ex = Exact::new(&sys, &[1.0], &[2.0], 4.0, hale);
        assert!((ex.x(1.0, 0) - x1).abs() < 1e-15, "hale {hale}");
        let res = ex.residual(&sys, 4.0);
        println!("neutral pair (hale {hale}): exact residual {res:e}");
        assert!(res < 1e-12);
    }
    // DelayDiffEq's two-delay problem, by hand: u = 1 on [0, 1/5] (both lags in the zero
    // history), u′ = −1 on [1/5, 1/3] so u(1/3) = 13/15, u′ = −2 + ... after 1/3.
    let sys = Linear::scalar(&[1.0 / 3.0, 0.2], &[-1.0, -1.0], &[0.0, 0.0]);
    let ex = Exact::new(&sys, &[0.0], &[1.0], 1.0, false);
    assert!((ex.x(0.1, 0) - 1.0).abs() < 1e-15);
    assert!((ex.x(1.0 / 3.0, 0) - 13.0 / 15.0).abs() < 1e-15);
    // [1/3, 2/5]: u′ = −u(t−1/3) − u(t−1/5) = −1 − (1 − (t − 2/5)... ) — by hand:
    // u(t − 1/5) = 1 − (t − 2/5) for t − 1/5 ∈ [1/5, 1/3]... only from t = 2/5; on
    // [1/3, 2/5] both lags are in [0, 1/5] where u = 1: u′ = −2, u(2/5) = 13/15 − 2/15 = 11/15.
    assert!((ex.x(0.4, 0) - 11.0 / 15.0).abs() < 1e-15);
    assert!(ex.residual(&sys, 1.0) < 1e-12);
}

#[test]
fn retarded_pair_matches_exact_solution() {
    let sys = retarded_pair();
    let ex = Exact::new(&sys, &[1.0], &[1.0], 5.0, false);
    for (method, rtol, bound) in [
        (Method::Dop853, 1e-10, 1e-9),
        (Method::Dopri5, 1e-10, 1e-9),
        (Method::Radau5, 1e-9, 1e-7),
    ] {
        let opts = Options::new(method, rtol, 1e-12);
        let sol = solve_multi_delay(&sys, &constant(1.0), 0.0, &[1.0], 5.0, &opts, &[]).unwrap();
        let err = worst_error(&sol, &ex, false);
        let mut mid = [0.0];
        sol.eval(1.0, &mut mid).unwrap();
        println!(
            "retarded pair {method:?}: worst error {err:.2e}, x(1) = {}, {} steps",
            mid[0],
            sol.stats().accepted
        );
        assert!(err < bound, "{method:?}: {err:e}");
        assert!((mid[0] + 0.91).abs() < 10.0 * bound);
    }
}

#[test]
fn neutral_pair_both_concepts_match_exact_solutions() {
    let sys = neutral_pair();
    for concept in SolutionConcept::ALL {
        let hale = concept == SolutionConcept::Hale;
        let ex = Exact::new(&sys, &[1.0], &[2.0], 4.0, hale);
        for method in [Method::Dop853, Method::Dopri5] {
            let mut opts = Options::new(method, 1e-10, 1e-12);
            opts.solution = concept;
            let sol =
                solve_multi_delay(&sys, &constant(1.0), 0.0, &[2.0], 4.0, &opts, &[]).unwrap();
            let err = worst_error(&sol, &ex, hale);
            println!("neutral pair {concept:?} {method:?}: worst error {err:.2e}");
            assert!(err < 1e-8, "{concept:?} {method:?}: {err:e}");
            assert_eq!(sol.concept(), Some(concept));
            // Hale: x jumps at the multiples of the neutral delay 0.7 only, by
            // 0.5 × (the jump 0.7 earlier): 0.5, 0.25, 0.125, …
            let jumps: Vec<(f64, f64)> = sol
                .jumps()
                .iter()
                .filter(|j| (j.right[0] - j.left[0]).abs() > 1e-9)
                .map(|j| (j.t, j.right[0] - j.left[0]))
                .collect();
            if hale {
                assert_eq!(jumps.len(), 5, "{jumps:?}");
                for (k, &(t, size)) in jumps.iter().enumerate() {
                    assert!((t - 0.7 * (k + 1) as f64).abs() < 1e-12, "{jumps:?}");
                    assert!((size - 0.5f64.powi(k as i32 + 1)).abs() < 1e-9, "{jumps:?}");
                }
            } else {
                assert!(jumps.is_empty());
            }
        }
    }
}

#[test]
fn two_neutral_delays_hale_gets_the_limits_of_each_lag() {
    // x′ = −x(t−1) + 0.3x′(t−1) + 0.4x′(t−0.7), x ≡ 1 before 0, x(0) = 2. Both delays are
    // neutral, so every combination is a breakpoint, and at e.g. t = 1.7 both lags (1.0 − 1
    // = 0.7 and 1.7 − 0.7 = 1.0) sit on jump points of Hale's x at once: the jump is
    // 0.3 (jump at 0.7) + 0.4 (jump at 1.0). Expected values: `Exact` with both lags' jumps.
    // By hand: Hale's x jumps by 0.4·(2 − 1) = 0.4 at 0.7 and 0.3·(2 − 1) = 0.3 at 1.
    let sys = Linear::scalar(&[1.0, 0.7], &[-1.0, 0.0], &[0.3, 0.4]);
    for concept in SolutionConcept::ALL {
        let hale = concept == SolutionConcept::Hale;
        // Built past t_end = 3: a breakpoint where Hale's x jumps (its lag 3 − 1 = 2 is a jump
        // point), and a run that ends on a breakpoint ends with the right limit.
        let ex = Exact::new(&sys, &[1.0], &[2.0], 3.5, hale);
        assert!(ex.residual(&sys, 3.5) < 1e-12);
        let mut opts = Options::new(Method::Dop853, 1e-10, 1e-12);
        opts.solution = concept;
        let sol = solve_multi_delay(&sys, &constant(1.0), 0.0, &[2.0], 3.0, &opts, &[]).unwrap();
        let err = worst_error(&sol, &ex, hale);
        let size = |t: f64| {
            sol.jumps()
                .iter()
                .find(|j| (j.t - t).abs() < 1e-12)
                .map_or(0.0, |j| j.right[0] - j.left[0])
        };
        println!(
            "two neutral delays {concept:?}: worst error {err:.2e}, jumps at 0.7, 1, 1.7: {:.6} {:.6} {:.6}",
            size(0.7),
            size(1.0),
            size(1.7)
        );
        assert!(err < 1e-9, "{concept:?}: {err:e}");
        if hale {
            assert!((size(0.7) - 0.4).abs() < 1e-12);
            assert!((size(1.0) - 0.3).abs() < 1e-12);
            assert!((size(1.7) - (0.3 * 0.4 + 0.4 * 0.3)).abs() < 1e-9);
        } else {
            assert!(sol.jumps().is_empty());
        }
    }
}

#[test]
fn terminal_event_in_a_two_delay_equation() {
    // The retarded pair is x = 1 − 2t on [0, 0.7] (by hand): x = 0 at t = 0.5.
    let ev = wobble_ode::Event::new(|_t, x: &[f64]| x[0]).terminal();
    let opts = Options::new(Method::Dop853, 1e-10, 1e-12);
    let sol = solve_multi_delay(
        &retarded_pair(),
        &constant(1.0),
        0.0,
        &[1.0],
        5.0,
        &opts,
        &[ev],
    )
    .unwrap();
    let hit = sol.terminal_event().expect("the root at 0.5");
    assert!((hit.t - 0.5).abs() < 1e-12, "{}", hit.t);
    assert_eq!(sol.t_final(), hit.t);
}

// ---------------------------------------------------------------- third-party problems

#[test]
fn delaydiffeq_two_delay_problem() {
    // prob_dde_constant_2delays of DelayDiffEq.jl's library: u′ = −u(t−1/3) − u(t−1/5),
    // u ≡ 0 before 0, u(0) = 1, on [0, 1] (and here on to 3).
    let sys = Linear::scalar(&[1.0 / 3.0, 0.2], &[-1.0, -1.0], &[0.0, 0.0]);
    let ex = Exact::new(&sys, &[0.0], &[1.0], 3.0, false);
    assert!(ex.residual(&sys, 3.0) < 1e-11);
    for method in [Method::Dop853, Method::Dopri5] {
        let opts = Options::new(method, 1e-10, 1e-12);
        let sol = solve_multi_delay(&sys, &constant(0.0), 0.0, &[1.0], 3.0, &opts, &[]).unwrap();
        let err = worst_error(&sol, &ex, false);
        println!(
            "DelayDiffEq 2 delays {method:?}: worst error {err:.2e}, u(3) = {:.15} (exact {:.15})",
            sol.x_final()[0],
            ex.x(3.0, 0)
        );
        assert!(err < 1e-8, "{method:?}: {err:e}");
    }
}

#[test]
fn dde23_first_example() {
    // ddex1 (Wille' & Baker): y1′ = y1(t−1), y2′ = y1(t−1) + y2(t−0.2), y3′ = y2,
    // y ≡ 1 before 0, on [0, 5]. By hand on [0, 0.2]: y1 = 1 + t, y2 = 1 + 2t,
    // y3 = 1 + t + t², so y(0.2) = (1.2, 1.4, 1.24).
    let n = 3;
    let mut a1 = vec![0.0; 9];
    a1[0] = 1.0;
    a1[3] = 1.0;
    let mut a2 = vec![0.0; 9];
    a2[4] = 1.0;
    let mut b = vec![0.0; 9];
    b[2 * n + 1] = 1.0;
    let sys = Linear {
        dim: 3,
        delays: vec![1.0, 0.2],
        b,
        a: vec![a1, a2],
        c: vec![vec![0.0; 9], vec![0.0; 9]],
        neutral: vec![false, false],
        depth: None,
    };
    let ex = Exact::new(&sys, &[1.0; 3], &[1.0; 3], 5.0, false);
    for (r, v) in [1.2, 1.4, 1.24].iter().enumerate() {
        assert!((ex.x(0.2, r) - v).abs() < 1e-15);
    }
    assert!(ex.residual(&sys, 5.0) < 1e-11);
    for method in [Method::Dop853, Method::Dopri5] {
        let opts = Options::new(method, 1e-10, 1e-12);
        let sol = solve_multi_delay(&sys, &constant(1.0), 0.0, &[1.0; 3], 5.0, &opts, &[]).unwrap();
        let err = worst_error(&sol, &ex, false);
        println!(
            "ddex1 {method:?}: worst error {err:.2e}, y(5) = {:?} (exact {:?})",
            sol.x_final(),
            (0..3).map(|r| ex.x(5.0, r)).collect::<Vec<_>>()
        );
        assert!(err < 1e-8, "{method:?}: {err:e}");
    }
}

/// The infectious-disease model of HNW I (§II.17, Hairer's RETARD example): delays 1 and 10,
/// y1′ = −y1 y2(t−1) + y2(t−10), y2′ = y1 y2(t−1) − y2, y3′ = y2 − y2(t−10),
/// history (5, 0.1, 1). Only y2 is lagged (`lag_components` would not cover it: it is the
/// second component, so all are interpolated).
struct Infection;
impl MultiDelaySystem for Infection {
    fn dim(&self) -> usize {
        3
    }
    fn delays(&self) -> &[f64] {
        &[1.0, 10.0]
    }
    fn is_neutral(&self, _i: usize) -> bool {
        false
    }
    fn rhs(&self, _t: f64, y: &[f64], lags: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
        let (y2_1, y2_10) = (lags.x(0)[1], lags.x(1)[1]);
        d[0] = -y[0] * y2_1 + y2_10;
        d[1] = y[0] * y2_1 - y[1];
        d[2] = y[1] - y2_10;
        Ok(())
    }
}

/// The infection model on [k, k+1] (k ≤ 9) as an ODE: blocks j = 0..=k hold y(t − j); block
/// j's lag y2(t − 1 − j) is block j + 1's y2 (the history's 0.1 for j = k), and y2(t − 10)
/// is the history's 0.1 throughout t ≤ 10. The method of steps written out by hand, solved by
/// the ODE solver: a reference that shares no lag look-up with the delay solver.
struct InfectionChain(usize);
impl wobble_ode::OdeSystem for InfectionChain {
    fn dim(&self) -> usize {
        3 * (self.0 + 1)
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        for j in 0..=self.0 {
            let lag1 = if j < self.0 { y[3 * (j + 1) + 1] } else { 0.1 };
            let b = 3 * j;
            d[b] = -y[b] * lag1 + 0.1;
            d[b + 1] = y[b] * lag1 - y[b + 1];
            d[b + 2] = y[b + 1] - 0.1;
        }
        Ok(())
    }
}

#[test]
fn hnw_infection_model_matches_the_method_of_steps_by_hand() {
    // Reference y(1), …, y(10): InfectionChain phase by phase with DOP853 at rtol 1e-13.
    let mut at_integers = vec![vec![5.0, 0.1, 1.0]];
    let ode = Options::new(Method::Dop853, 1e-13, 1e-15);
    for k in 0..10 {
        let x0: Vec<f64> = (0..=k).flat_map(|j| at_integers[k - j].clone()).collect();
        let sol =
            wobble_ode::solve_ode(&InfectionChain(k), k as f64, &x0, (k + 1) as f64, &ode, &[])
                .unwrap();
        at_integers.push(sol.x_final()[..3].to_vec());
    }
    // Phase 0 in closed form (both lags in the history): y1 = 1 + 4e^{−t},
    // y2 = 0.1 + (4/9)(e^{−0.1t} − e^{−t}).
    let e1 = (-0.1f64).exp();
    assert!((at_integers[1][0] - (1.0 + 4.0 * e1)).abs() < 1e-13);
    assert!((at_integers[1][1] - (0.1 + 4.0 / 9.0 * (e1 - (-1.0f64).exp()))).abs() < 1e-13);
    let hist = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x.copy_from_slice(&[5.0, 0.1, 1.0]);
        d.fill(0.0);
    };
    let mut finals = Vec::new();
    for (method, rtol) in [(Method::Dop853, 1e-11), (Method::Dopri5, 1e-11)] {
        let opts = Options::new(method, rtol, 1e-13);
        let sol =
            solve_multi_delay(&Infection, &hist, 0.0, &[5.0, 0.1, 1.0], 40.0, &opts, &[]).unwrap();
        let mut worst: f64 = 0.0;
        let mut y = [0.0; 3];
        for (k, reference) in at_integers.iter().enumerate().skip(1) {
            sol.eval(k as f64, &mut y).unwrap();
            for r in 0..3 {
                worst = worst.max((y[r] - reference[r]).abs() / reference[r].abs().max(1.0));
            }
        }
        // Breakpoints: k + 10 m with k + m ≤ the order (both delays retarded), so for
        // DOP853 9 = 9 × 1 is dropped and 10, 11, …, 17, 20, … are kept. All are step ends.
        let order = if method == Method::Dop853 { 8 } else { 5 };
        let mut expected = Vec::new();
        for m in 0..=4 {
            for k in 0..=(order - m) {
                let b = (k + 10 * m) as f64;
                if b > 0.0 && b <= 40.0 && !expected.contains(&b) {
                    expected.push(b);
                }
            }
        }
        for b in &expected {
            assert!(sol.t().contains(b), "{method:?}: breakpoint {b}");
        }
        assert!(!expected.contains(&9.0));
        println!(
            "infection {method:?}: worst error on y(1..10) {worst:.1e}, y(40) = {:?}, {} steps",
            sol.x_final(),
            sol.stats().accepted
        );
        assert!(worst < 1e-9, "{method:?}: {worst:e}");
        finals.push(sol.x_final().to_vec());
    }
    // Beyond t = 10 no hand reference: the two methods agree (and y1 + y2 + y3 = 6.1, which
    // every Runge–Kutta method keeps for any lag values, so it checks only the bookkeeping).
    for r in 0..3 {
        assert!((finals[0][r] - finals[1][r]).abs() < 1e-8 * finals[0][r].abs().max(1.0));
    }
    assert!((finals[0].iter().sum::<f64>() - 6.1).abs() < 1e-12);
}

// ---------------------------------------------------------------- breakpoints

#[test]
fn breakpoint_rule() {
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    };
    // Both retarded, depth 2: k1 + k2 ≤ 2 → 0.7, 1, 1.4, 1.7, 2 (and 2 is t_end itself).
    let b = multi_delay_breakpoints(&[1.0, 0.7], &[false, false], 2, 0.0, 2.0, 100).unwrap();
    assert!(close(&b, &[0.7, 1.0, 1.4, 1.7, 2.0]), "{b:?}");
    // Depth 1: only the single delays.
    let b = multi_delay_breakpoints(&[1.0, 0.7], &[false, false], 1, 0.0, 5.0, 100).unwrap();
    assert!(close(&b, &[0.7, 1.0]), "{b:?}");
    // τ = 1 neutral, 0.7 retarded, depth 1: every multiple of 1, and each + 0.7.
    let b = multi_delay_breakpoints(&[1.0, 0.7], &[true, false], 1, 0.0, 3.5, 100).unwrap();
    assert!(close(&b, &[0.7, 1.0, 1.7, 2.0, 2.7, 3.0]), "{b:?}");
    // Both neutral: every combination (here to 2.5: 0.7 1 1.4 1.7 2 2.1 2.4).
    let b = multi_delay_breakpoints(&[1.0, 0.7], &[true, true], 1, 0.0, 2.5, 100).unwrap();
    assert!(close(&b, &[0.7, 1.0, 1.4, 1.7, 2.0, 2.1, 2.4]), "{b:?}");
    // 3 × 0.1 and 0.3 differ in the last bit (0.30000000000000004 vs 0.3): one breakpoint.
    assert_ne!(3.0 * 0.1, 0.3);
    let b = multi_delay_breakpoints(&[0.1, 0.3], &[true, true], 1, 0.0, 0.65, 100).unwrap();
    assert_eq!(b.len(), 6, "{b:?}");
    // Equal delays count once; t0 ≠ 0 shifts everything.
    let b = multi_delay_breakpoints(&[0.5, 0.5], &[false, true], 8, 10.0, 11.2, 100).unwrap();
    assert!(close(&b, &[10.5, 11.0]), "{b:?}");
    // The default depth is the method order: DOPRI5 keeps k1 + k2 ≤ 5, DOP853 ≤ 8.
    let count = |depth| {
        multi_delay_breakpoints(&[1.0, 1.5], &[false, false], depth, 0.0, 100.0, 1000)
            .unwrap()
            .len()
    };
    // k1 + k2 ≤ d gives (d+1)(d+2)/2 − 1 combinations, minus coincidences 3·1 = 2·1.5 …
    assert!(count(5) < count(8));
    // The limit is an error, not a truncation.
    let e = multi_delay_breakpoints(&[0.01, 0.013], &[true, true], 1, 0.0, 100.0, 1000);
    assert!(matches!(
        e,
        Err(Error::InvalidOption { field: "t_end", .. })
    ));
}

#[test]
fn steps_end_on_every_breakpoint_and_never_exceed_the_smallest_delay() {
    // Depth = the method's order: 5 for DOPRI5 (4.2 = 6 × 0.7 is dropped), 8 for DOP853.
    let sys = retarded_pair();
    let mut adaptive = Options::new(Method::Dop853, 1e-6, 1e-9);
    adaptive.h_init = Some(3.0);
    for (opts, depth) in [(Options::fixed(Method::Dopri5, 5.0), 5), (adaptive, 8)] {
        let bps =
            multi_delay_breakpoints(&[1.0, 0.7], &[false, false], depth, 0.0, 5.0, 1000).unwrap();
        assert_eq!(bps.contains(&(6.0 * 0.7)), depth == 8);
        let sol = solve_multi_delay(&sys, &constant(1.0), 0.0, &[1.0], 5.0, &opts, &[]).unwrap();
        let ts = sol.t();
        assert!(ts.windows(2).all(|w| w[1] - w[0] <= 0.7), "{ts:?}");
        for b in &bps {
            assert!(ts.contains(b), "breakpoint {b} missing from {ts:?}");
        }
    }
}

// ---------------------------------------------------------------- convergence

/// The history of the convergence study: φ(t) = Σ_{k ≤ 30} (4t)^k / k! (e^{4t} to 1e-14 on
/// [−1, 0]), so that the solution's pieces are polynomials of degree ≥ 31 with large
/// derivatives — no method here integrates them exactly, and the errors stay above rounding
/// at the step sizes used — and x′ still jumps at 0 (φ′(0) = 4,
/// x′(0⁺) = −2φ(−1) − 2φ(−0.7) ≈ −0.16).
fn exp_poly() -> Vec<f64> {
    let mut c = vec![1.0];
    for k in 1..=30 {
        let prev = c[k - 1];
        c.push(prev * 4.0 / k as f64);
    }
    c
}

/// Worst step-end error with fixed steps `h` on [0, t_end].
fn fixed_error(sys: &Linear, ex: &Exact, method: Method, h: f64, t_end: f64) -> f64 {
    let opts = Options::fixed(method, h);
    let c = exp_poly();
    let hist = |t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = peval(&c, t);
        d[0] = peval(&pder(&c), t);
    };
    let sol = solve_multi_delay(sys, &hist, 0.0, &[1.0], t_end, &opts, &[]).unwrap();
    worst_error(&sol, ex, false)
}

/// x′ = −2x(t−1) − 2x(t−0.7): the retarded pair with larger derivatives (errors well above
/// rounding at the step sizes used).
fn stiff_pair(depth: Option<usize>) -> Linear {
    let mut s = Linear::scalar(&[1.0, 0.7], &[-2.0, -2.0], &[0.0, 0.0]);
    s.depth = depth;
    s
}

#[test]
fn convergence_orders_need_the_sum_breakpoints() {
    let t_end = 3.0;
    let ex = Exact::with_history(&stiff_pair(None), &[exp_poly()], &[1.0], t_end, false);
    let res = ex.residual(&stiff_pair(None), t_end);
    assert!(res < 1e-12, "{res:e}");
    // Steps h = 2^−k do not align with 1.4, 1.7, 2.1, … (multiples of 0.1 would, and hide
    // the difference). DOP853 reaches rounding (1e-15) at h = 1/32, so its fit stops at 1/16.
    let dop853: &[f64] = &[0.25, 0.125, 0.0625];
    let dopri5: &[f64] = &[0.125, 0.0625, 0.03125, 0.015625];
    for (method, hs, expect) in [(Method::Dop853, dop853, 8.0), (Method::Dopri5, dopri5, 5.0)] {
        let full: Vec<f64> = hs
            .iter()
            .map(|&h| fixed_error(&stiff_pair(None), &ex, method, h, t_end))
            .collect();
        let single: Vec<f64> = hs
            .iter()
            .map(|&h| fixed_error(&stiff_pair(Some(1)), &ex, method, h, t_end))
            .collect();
        let (p_full, p_single) = (slope(hs, &full), slope(hs, &single));
        println!(
            "{method:?}: errors with every breakpoint {full:?} (order {p_full:.2}); \
             without the sums {single:?} (order {p_single:.2})"
        );
        assert!(
            (p_full - expect).abs() < 0.6,
            "{method:?}: order {p_full} with every breakpoint"
        );
        // Without the sums 1.4, 1.7, … (x‴ jumps there) a step straddles a jump: order ≈ 3.
        assert!(p_single < expect - 1.5, "{method:?}: order {p_single}");
        let last = hs.len() - 1;
        assert!(single[last] > 1e3 * full[last]);
    }
}

#[test]
fn neutral_pair_converges_at_the_method_order_in_both_concepts() {
    // x′ = −2x(t−1) + 0.5x′(t−0.7), history φ = exp_poly (e^{4t}), x(0) = 2 ≠ φ(0): x′ jumps
    // at every multiple of 0.7 (never smoothed: all kept) and, in Hale's concept, x too.
    let sys = Linear::scalar(&[1.0, 0.7], &[-2.0, 0.0], &[0.0, 0.5]);
    let c = exp_poly();
    let hist = |t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = peval(&c, t);
        d[0] = peval(&pder(&c), t);
    };
    let t_end = 3.0;
    // Steps of 2^−k do not align with the lags t − 0.7, so x′(t − 0.7) is the derivative of
    // the dense output, of order q = 7 (DOP853) and 4 (DOPRI5) — one less than the dense
    // output itself (crate docs, “Derivative history”): that is the order expected here.
    // DOP853 is pre-asymptotic at h = 1/4 (4h = 1) and at rounding below 1/16; DOPRI5's
    // errors below h = 1/32 move with how the stage lags fall inside the history's steps.
    let dop853: &[f64] = &[0.125, 0.0625];
    let dopri5: &[f64] = &[0.125, 0.0625, 0.03125];
    for concept in SolutionConcept::ALL {
        let hale = concept == SolutionConcept::Hale;
        let ex = Exact::with_history(&sys, &[exp_poly()], &[2.0], t_end, hale);
        assert!(ex.residual(&sys, t_end) < 1e-12);
        for (method, hs, q) in [(Method::Dop853, dop853, 7.0), (Method::Dopri5, dopri5, 4.0)] {
            let errs: Vec<f64> = hs
                .iter()
                .map(|&h| {
                    let mut opts = Options::fixed(method, h);
                    opts.solution = concept;
                    let sol =
                        solve_multi_delay(&sys, &hist, 0.0, &[2.0], t_end, &opts, &[]).unwrap();
                    worst_error(&sol, &ex, hale)
                })
                .collect();
            let p = slope(hs, &errs);
            println!("neutral pair {concept:?} {method:?}: errors {errs:?}, order {p:.2}");
            assert!(
                p > q - 0.5 && p < q + 1.5,
                "{concept:?} {method:?}: order {p}"
            );
        }
    }
}

// ---------------------------------------------------------------- one delay, bit for bit

/// x′ = λx + p x′(t−τ) + q x(t−τ) through the one-delay trait.
struct One {
    lam: f64,
    p: f64,
    q: f64,
    tau: f64,
    delays: [f64; 1],
    /// τ twice (for [`SplitEqual`]).
    pair: [f64; 2],
}
impl One {
    fn new(lam: f64, p: f64, q: f64, tau: f64) -> Self {
        Self {
            lam,
            p,
            q,
            tau,
            delays: [tau],
            pair: [tau, tau],
        }
    }
}
impl NeutralDdeSystem for One {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        self.tau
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
    fn jump(
        &self,
        _t: f64,
        x: &[f64],
        l: &[f64],
        r: &[f64],
        out: &mut [f64],
    ) -> Result<(), RhsError> {
        out[0] = x[0] + self.p * (r[0] - l[0]);
        Ok(())
    }
}
/// The same system through the multi-delay trait, m = 1, declared neutral.
struct AsMulti<'a>(&'a One);
impl MultiDelaySystem for AsMulti<'_> {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> &[f64] {
        &self.0.delays
    }
    fn is_neutral(&self, _i: usize) -> bool {
        true
    }
    fn rhs(&self, t: f64, x: &[f64], lags: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
        NeutralDdeSystem::rhs(self.0, t, x, lags.x(0), lags.dx(0), d)
    }
    fn states_jump(&self) -> bool {
        true
    }
    fn jump(
        &self,
        t: f64,
        x: &[f64],
        l: &[f64],
        r: &[f64],
        out: &mut [f64],
    ) -> Result<(), RhsError> {
        NeutralDdeSystem::jump(self.0, t, x, l, r, out)
    }
}

#[test]
fn one_delay_is_bit_identical_to_solve_neutral() {
    // The reference problems of tests/all/neutral.rs (test equation, the general one, τ = 0.5),
    // with x0 = history (1) and x0 ≠ history (2), both concepts, every method.
    let systems = [
        One::new(-2.0, 0.5, 1.0, 1.0),
        One::new(-2.0, 0.5, 0.3, 1.0),
        One::new(-2.0, 0.5, 1.0, 0.5),
    ];
    let mut compared = 0;
    for sys in &systems {
        for x0 in [1.0, 2.0] {
            for concept in SolutionConcept::ALL {
                for mut opts in [
                    Options::new(Method::Dop853, 1e-9, 1e-20),
                    Options::new(Method::Dopri5, 1e-10, 1e-20),
                    Options::new(Method::Radau5, 1e-8, 1e-12),
                    Options::fixed(Method::Dop853, 0.125),
                    Options::fixed(Method::Dopri5, 0.3),
                ] {
                    opts.solution = concept;
                    for t_end in [7.0, 6.3] {
                        let one = solve_neutral(sys, &constant(1.0), 0.0, &[x0], t_end, &opts, &[])
                            .unwrap();
                        let multi = solve_multi_delay(
                            &AsMulti(sys),
                            &constant(1.0),
                            0.0,
                            &[x0],
                            t_end,
                            &opts,
                            &[],
                        )
                        .unwrap();
                        assert_eq!(one.t(), multi.t());
                        for i in 0..one.t().len() {
                            let (a, b) = (one.state(i).unwrap(), multi.state(i).unwrap());
                            assert_eq!(a[0].to_bits(), b[0].to_bits(), "step {i}");
                        }
                        assert_eq!(one.stats(), multi.stats());
                        assert_eq!(one.jumps(), multi.jumps());
                        let (mut u, mut v) = ([0.0], [0.0]);
                        one.eval_derivative(t_end * 0.77, &mut u).unwrap();
                        multi.eval_derivative(t_end * 0.77, &mut v).unwrap();
                        assert_eq!(u[0].to_bits(), v[0].to_bits());
                        compared += 1;
                    }
                }
            }
        }
    }
    assert_eq!(compared, 3 * 2 * 2 * 5 * 2);
}

/// The test equation with its two terms on two *equal* delays: x′(t−τ) through delay 0
/// (neutral), x(t−τ) through delay 1 (retarded) — PD with τ_P = τ_D.
struct SplitEqual<'a>(&'a One);
impl MultiDelaySystem for SplitEqual<'_> {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> &[f64] {
        &self.0.pair
    }
    fn is_neutral(&self, i: usize) -> bool {
        i == 0
    }
    fn rhs(&self, _t: f64, x: &[f64], lags: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = self.0.lam * x[0] + self.0.p * lags.dx(0)[0] + self.0.q * lags.x(1)[0];
        Ok(())
    }
    fn states_jump(&self) -> bool {
        true
    }
    fn jump(
        &self,
        _t: f64,
        x: &[f64],
        l: &[f64],
        r: &[f64],
        out: &mut [f64],
    ) -> Result<(), RhsError> {
        // 𝒟 = x − p x(t−τ): the neutral delay's limits (row 0)
        out[0] = x[0] + self.0.p * (r[0] - l[0]);
        Ok(())
    }
}

#[test]
fn equal_delays_split_between_terms_are_bit_identical_to_one_delay() {
    // Equal delays share their breakpoints (those of the neutral one: every t0 + kτ) and
    // their lag windows, so splitting the terms over two equal delays changes no bit.
    let sys = One::new(-2.0, 0.5, 0.3, 1.0);
    for concept in SolutionConcept::ALL {
        for mut opts in [
            Options::new(Method::Dop853, 1e-9, 1e-20),
            Options::new(Method::Dopri5, 1e-10, 1e-20),
        ] {
            opts.solution = concept;
            let one = solve_neutral(&sys, &constant(1.0), 0.0, &[2.0], 9.5, &opts, &[]).unwrap();
            let split = solve_multi_delay(
                &SplitEqual(&sys),
                &constant(1.0),
                0.0,
                &[2.0],
                9.5,
                &opts,
                &[],
            )
            .unwrap();
            assert_eq!(one.t(), split.t());
            assert_eq!(one.x_final()[0].to_bits(), split.x_final()[0].to_bits());
            assert_eq!(one.stats(), split.stats());
            assert_eq!(one.jumps(), split.jumps());
        }
    }
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_delays_are_named_errors() {
    let run = |delays: &[f64]| {
        let mut s = Linear::scalar(delays, &vec![-1.0; delays.len()], &vec![0.0; delays.len()]);
        s.delays = delays.to_vec();
        solve_multi_delay(
            &s,
            &constant(1.0),
            0.0,
            &[1.0],
            2.0,
            &Options::default(),
            &[],
        )
        .unwrap_err()
    };
    for (delays, what) in [
        (vec![], "[]"),
        (vec![1.0, 0.0], "0.0"),
        (vec![-0.5, 1.0], "-0.5"),
        (vec![1.0, f64::NAN], "NaN"),
        (vec![f64::INFINITY], "inf"),
        (vec![1.0, 1.0 + 1e-12], "and"),
        (vec![1.0, 1e-12], "1e-12"),
    ] {
        match run(&delays) {
            Error::InvalidOption {
                field,
                value,
                allowed,
            } => {
                assert_eq!(field, "delays", "{delays:?}");
                assert!(value.contains(what), "{delays:?}: {value}");
                assert!(!allowed.is_empty());
                println!("{delays:?}: {value} — {allowed}");
            }
            other => panic!("{delays:?}: {other:?}"),
        }
    }
    // Exactly equal delays are fine (they share their breakpoints).
    let s = Linear::scalar(&[1.0, 1.0], &[-1.0, -1.0], &[0.0, 0.0]);
    let sol = solve_multi_delay(
        &s,
        &constant(1.0),
        0.0,
        &[1.0],
        2.0,
        &Options::default(),
        &[],
    );
    assert!(sol.is_ok());
    // t_end ≤ t0, depth 0, Hale without a jump map.
    let s = retarded_pair();
    let e = solve_multi_delay(
        &s,
        &constant(1.0),
        0.0,
        &[1.0],
        0.0,
        &Options::default(),
        &[],
    );
    assert!(matches!(
        e,
        Err(Error::InvalidOption { field: "t_end", .. })
    ));
    let mut d0 = retarded_pair();
    d0.depth = Some(0);
    let e = solve_multi_delay(
        &d0,
        &constant(1.0),
        0.0,
        &[1.0],
        2.0,
        &Options::default(),
        &[],
    );
    assert!(matches!(
        e,
        Err(Error::InvalidOption {
            field: "breakpoint_depth",
            ..
        })
    ));
    struct NoJump(Linear);
    impl MultiDelaySystem for NoJump {
        fn dim(&self) -> usize {
            1
        }
        fn delays(&self) -> &[f64] {
            &self.0.delays
        }
        fn is_neutral(&self, i: usize) -> bool {
            self.0.neutral[i]
        }
        fn rhs(&self, t: f64, x: &[f64], l: &Lags<'_>, d: &mut [f64]) -> Result<(), RhsError> {
            self.0.rhs(t, x, l, d)
        }
    }
    let mut hale = Options::default();
    hale.solution = SolutionConcept::Hale;
    let e = solve_multi_delay(
        &NoJump(neutral_pair()),
        &constant(1.0),
        0.0,
        &[2.0],
        2.0,
        &hale,
        &[],
    );
    assert!(matches!(
        e,
        Err(Error::InvalidOption {
            field: "solution",
            ..
        })
    ));
    assert!(
        multi_delay_breakpoints(&[1.0], &[true, false], 1, 0.0, 1.0, 10).is_err(),
        "one flag per delay"
    );
}

#[test]
fn reading_the_derivative_of_a_retarded_delay_is_an_error() {
    // Declared retarded but read as neutral: NaN, so NonFiniteDerivative at t0, not a silent
    // loss of order.
    let mut s = neutral_pair();
    s.neutral = vec![false, false];
    let e = solve_multi_delay(
        &s,
        &constant(1.0),
        0.0,
        &[2.0],
        2.0,
        &Options::default(),
        &[],
    );
    assert!(
        matches!(e, Err(Error::NonFiniteDerivative { t, component: 0 }) if t == 0.0),
        "{e:?}"
    );
}
