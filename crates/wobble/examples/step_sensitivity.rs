//! How the step counts of the JiTCDDE comparison's E.1 problem (examples/e1_peer.rs) move
//! with the last bit of the initial state: σ(0) = 0.15 plus 0 … 5 ulps, DOP853 at rtol 1e-4,
//! 1e-7, 1e-8 and 1e-10 (atol = rtol/100), the accepted steps of each run. A change of
//! arithmetic that moves any stage value by an ulp moves these counts as much
//! (tests/all/step_counts.rs pins them for an exact arithmetic; docs/performance.md, issue
//! 28, fifth stop).
//!
//! `cargo run --release -p wobble --example step_sensitivity`

use wobble::simulate::{History, Method, SimProblem};
use wobble::{cases, ModelKind};

fn main() {
    let p = cases::get("E.1").unwrap().params;
    let v = p.V;
    for k in [4, 7, 8, 10] {
        let rtol = 10f64.powi(-k);
        let steps: Vec<usize> = (0..6u64)
            .map(|ulp| {
                let sigma0 = f64::from_bits(0.15f64.to_bits() + ulp);
                SimProblem::new(ModelKind::DelayedPd, &p)
                    .history(History::function(move |t, x, dx| {
                        let (s, c) = (3.0 * t).sin_cos();
                        x.copy_from_slice(&[0.15 * c, 0.05 * s, v * t, 0.0, 0.0]);
                        dx.copy_from_slice(&[-0.45 * s, 0.15 * c, v, 0.0, 0.0]);
                    }))
                    .initial_state([sigma0, 0.0, 0.0, 0.0, 0.0])
                    .t_end(20.0)
                    .tolerances(rtol, rtol * 1e-2)
                    .method(Method::Dop853)
                    .solve()
                    .unwrap()
                    .stats()
                    .accepted
            })
            .collect();
        println!("rtol 1e-{k}: accepted steps with σ(0) = 0.15 + 0 … 5 ulp: {steps:?}");
    }
}
