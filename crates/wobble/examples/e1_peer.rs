//! The wobble side of the JiTCDDE comparison (crates/wobble-ode/benches/peers/e1_jitcdde.py):
//! case E.1 from the smooth history φ(t) = 0.05 sin 3t, σ(t) = 0.15 cos 3t (X = V t,
//! Y = ψ = 0) on [−τ, 0] to t = 20 s, DOP853 at rtol 1e-3 … 1e-10 (atol = rtol/100),
//! against a reference at rtol 1e-13. Prints one JSON object: the model's coefficients
//! (for the peer's equations), the reference state at 20 s and, per tolerance, the steps,
//! |ΔX| at 20 s and the best of `N` (default 200) in-process wall times of the solve.
//!
//! `cargo run --release -p wobble --example e1_peer [N]`
//!
//! `… --example e1_peer sensitivity` prints instead how the step counts move with the last
//! bit of the initial state: σ(0) = 0.15 plus 0 … 5 ulps at rtol 1e-4, 1e-7, 1e-8, 1e-10.
//! A change of arithmetic that moves any stage value by an ulp moves these counts as much
//! (tests/all/step_counts.rs pins them for an exact arithmetic; docs/performance.md, issue
//! 28, fifth stop).

use std::time::Instant;
use wobble::simulate::{History, Method, SimProblem};
use wobble::{cases, Groups, ModelKind};

fn problem(rtol: f64, atol: f64) -> SimProblem {
    let p = cases::get("E.1").unwrap().params;
    let v = p.V;
    SimProblem::new(ModelKind::DelayedPd, &p)
        .history(History::function(move |t, x, dx| {
            let (s, c) = (3.0 * t).sin_cos();
            x.copy_from_slice(&[0.15 * c, 0.05 * s, v * t, 0.0, 0.0]);
            dx.copy_from_slice(&[-0.45 * s, 0.15 * c, v, 0.0, 0.0]);
        }))
        .initial_state([0.15, 0.0, 0.0, 0.0, 0.0])
        .t_end(20.0)
        .tolerances(rtol, atol)
        .method(Method::Dop853)
}

/// The accepted steps of the problem with σ(0) = 0.15 + 0 … 5 ulps, at four tolerances.
fn sensitivity() {
    for k in [4, 7, 8, 10] {
        let rtol = 10f64.powi(-k);
        let steps: Vec<usize> = (0..6u64)
            .map(|ulp| {
                let sigma0 = f64::from_bits(0.15f64.to_bits() + ulp);
                let run = problem(rtol, rtol * 1e-2)
                    .initial_state([sigma0, 0.0, 0.0, 0.0, 0.0])
                    .solve()
                    .unwrap();
                run.stats().accepted
            })
            .collect();
        println!("rtol 1e-{k}: accepted steps with σ(0) = 0.15 + 0 … 5 ulp: {steps:?}");
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("sensitivity") {
        return sensitivity();
    }
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let p = cases::get("E.1").unwrap().params;
    let g = Groups::new(&p);
    let reference = problem(1e-13, 1e-15).solve().unwrap();
    let xr = reference.solution.x_final().to_vec();
    let check = problem(1e-12, 1e-14).solve().unwrap();
    let ref_spread = (check.solution.x_final()[2] - xr[2]).abs();
    let mut runs = Vec::new();
    for k in 3..=10 {
        let rtol = 10f64.powi(-k);
        let pr = problem(rtol, rtol * 1e-2);
        let sim = pr.solve().unwrap();
        let mut best = f64::INFINITY;
        for _ in 0..n {
            let t = Instant::now();
            let s = std::hint::black_box(&pr).solve().unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            std::hint::black_box(s);
        }
        let st = sim.stats();
        runs.push(serde_json::json!({
            "rtol": rtol,
            "atol": rtol * 1e-2,
            "steps": st.accepted,
            "rejected": st.rejected,
            "rhs_evals": st.rhs_evals,
            "dX": (sim.solution.x_final()[2] - xr[2]).abs(),
            "best_s": best,
            "us_per_step": 1e6 * best / st.accepted as f64,
        }));
    }
    let out = serde_json::json!({
        "model": {
            "alpha_g": g.alpha_g, "alpha_st": g.alpha_st, "alpha_V": g.alpha_V,
            "theta_h": g.theta_h, "theta_a": g.theta_a, "V": p.V, "tau": p.tau,
            "p": p.P / p.s_t, "d": p.D / p.s_t,
        },
        "reference_x20": xr,
        "reference_spread_dX": ref_spread,
        "best_of": n,
        "wobble": runs,
    });
    println!("{}", serde_json::to_string_pretty(&out).unwrap());
}
