//! Decaying solutions never sink into subnormal numbers (issue 18).
//!
//! A value below `NEGLIGIBLE_BELOW_ATOL · atol` (1e-90 · atol) is stored as exactly 0; with
//! atol = 0 only subnormals (< 2.2e-308) are. The error control never sees such a value
//! (its scale is atol + rtol·|x|), so the solution moves by at most 1e-90·atol. Tested on
//! exact solutions: x′ = −x (x = e^{−t}) and x′ = −x(t − 1), x ≡ 1 on [−1, 0], whose
//! rightmost characteristic roots λ = −e^{−λ} ≈ −0.3181 ± 1.3372i make it decay below 1e-308
//! after t ≈ 2230.

use crate::common;

use common::{Decay, Retarded};
use wobble_ode::{solve_neutral, solve_ode, Method, Options, Solution, NEGLIGIBLE_BELOW_ATOL};

/// Every stored state is either exactly 0 or at least `tiny` in magnitude; with `dense`,
/// the dense output at three interior points of every step is 0 or a normal number.
fn assert_no_subnormal(sol: &Solution, tiny: f64, dense: bool) {
    let ts = sol.t();
    let mut x = vec![0.0; sol.dim()];
    for i in 0..ts.len() {
        for &v in sol.state(i).unwrap() {
            assert!(v == 0.0 || v.abs() >= tiny, "state {i}: {v:e}");
        }
        if dense && i + 1 < ts.len() {
            for th in [0.25, 0.5, 0.75] {
                let t = ts[i] + th * (ts[i + 1] - ts[i]);
                sol.eval(t, &mut x).unwrap();
                for &v in &x {
                    assert!(v == 0.0 || v.abs() >= f64::MIN_POSITIVE, "t = {t}: {v:e}");
                }
            }
        }
    }
}

#[test]
fn ode_decay_is_flushed_far_below_atol_and_stays_within_tolerance() {
    for method in [Method::Dopri5, Method::Dop853] {
        let atol = 1e-10;
        let sol = solve_ode(
            &Decay,
            0.0,
            &[1.0],
            1000.0,
            &Options::new(method, 1e-8, atol),
            &[],
        )
        .unwrap();
        // nothing stored in (0, 1e-90·atol): the flush, not underflow, ends the decay
        assert_no_subnormal(&sol, NEGLIGIBLE_BELOW_ATOL * atol, true);
        let mut x = [0.0];
        for t in [1.0, 10.0, 30.0, 100.0, 300.0, 999.0] {
            sol.eval(t, &mut x).unwrap();
            // absolute error within a few atol (tolerance proportionality), exact e^{-t}
            assert!(
                (x[0] - (-t).exp()).abs() <= 10.0 * atol,
                "{method:?} t = {t}: {:e}",
                x[0]
            );
        }
        // Below atol the step grows to the explicit method's stability limit, where the
        // computed x can stay at the atol level instead of decaying (an error within atol).
        assert!(sol.x_final()[0].abs() <= 10.0 * atol, "{method:?}");
    }
}

#[test]
fn pure_relative_control_flushes_only_subnormals() {
    // atol = 0: every digit of e^{-t} is asked for, so it is kept down to the normal range
    let sol = solve_ode(
        &Decay,
        0.0,
        &[1.0],
        800.0,
        &Options::new(Method::Dop853, 1e-9, 0.0),
        &[],
    )
    .unwrap();
    // stored states are never subnormal (the dense polynomial between two normal states
    // may still evaluate to one near the end of the normal range)
    assert_no_subnormal(&sol, f64::MIN_POSITIVE, false);
    let mut x = [0.0];
    for t in [100.0, 400.0, 700.0] {
        sol.eval(t, &mut x).unwrap();
        // relative error: global error of rtol per unit time grows ~linearly in t
        let rel = (x[0] / (-t).exp() - 1.0).abs();
        assert!(rel < 1e-5, "t = {t}: relative error {rel:e}");
    }
    assert_eq!(sol.x_final()[0], 0.0); // e^{-800} ≈ 3.7e-348 is below the normal range
}

#[test]
fn decaying_delay_equation_work_per_unit_time_is_flat_and_never_subnormal() {
    let ones = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = 1.0;
        d[0] = 0.0;
    };
    let opts = Options::new(Method::Dop853, 1e-8, 1e-10);
    let run = |t_end: f64| solve_neutral(&Retarded, &ones, 0.0, &[1.0], t_end, &opts, &[]);
    let long = run(4000.0).unwrap();
    assert_no_subnormal(&long, NEGLIGIBLE_BELOW_ATOL * 1e-10, true);
    // |x| ≈ e^{-0.318 t} is below the threshold 1e-100 from t ≈ 730 on
    assert_eq!(long.x_final()[0], 0.0);
    // Work per unit time (steps and f-evaluations, not wall time): once the solution has
    // decayed below atol the steps are bounded by the breakpoints t = k (τ = 1) and the
    // method's stability, so from t_end = 400 to 4000 the work grows with t_end, no faster.
    let short = run(400.0).unwrap();
    let (s, l) = (short.stats(), long.stats());
    let per_t = |n: usize, t: f64| n as f64 / t;
    for (a, b, what) in [
        (s.accepted, l.accepted, "steps"),
        (s.rhs_evals, l.rhs_evals, "evaluations"),
    ] {
        let ratio = per_t(b, 4000.0) / per_t(a, 400.0);
        assert!(
            (0.8..1.25).contains(&ratio),
            "{what}: {a} to 400, {b} to 4000"
        );
    }
    // the early part is the unflushed solution: equal to the short run's
    let (mut a, mut b) = ([0.0], [0.0]);
    for t in [5.0, 50.0, 390.0] {
        short.eval(t, &mut a).unwrap();
        long.eval(t, &mut b).unwrap();
        assert_eq!(a, b, "t = {t}");
    }
}

/// `Options::settle`: x′ = −x settles below 1e-6 at t* = ln 1e6 ≈ 13.816; with a 2 s window
/// the run stops at the first accepted step at or after the first quiet step + 2 s.
#[test]
fn a_settled_run_stops_after_its_window() {
    let opts = Options::new(Method::Dop853, 1e-10, 1e-12).settle(Some(wobble_ode::Settle {
        components: vec![0],
        threshold: 1e-6,
        window: 2.0,
    }));
    let sol = solve_ode(&Decay, 0.0, &[1.0], 100.0, &opts, &[]).unwrap();
    let ts = sol.settled_at().expect("settles");
    assert_eq!(ts, sol.t_final());
    let t_star = 1e6f64.ln();
    // the first quiet step ends within one step after t*, the stop within one step after +2 s
    let h_max = sol.t().windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    assert!(
        ts >= t_star + 2.0 && ts <= t_star + 2.0 + 2.0 * h_max,
        "settled at {ts}, t* + window = {}",
        t_star + 2.0
    );
    // the same run without `settle` goes on and agrees on the common part
    let full = solve_ode(
        &Decay,
        0.0,
        &[1.0],
        100.0,
        &Options::new(Method::Dop853, 1e-10, 1e-12),
        &[],
    )
    .unwrap();
    assert_eq!(full.settled_at(), None);
    assert_eq!(full.t_final(), 100.0);
    let (mut a, mut b) = ([0.0], [0.0]);
    sol.eval(10.0, &mut a).unwrap();
    full.eval(10.0, &mut b).unwrap();
    assert_eq!(a, b);
    // bad settings are refused naming the field
    for (c, thr, w, field) in [
        (vec![], 1e-6, 1.0, "settle.components"),
        (vec![3], 1e-6, 1.0, "settle.components"),
        (vec![0], 0.0, 1.0, "settle.threshold"),
        (vec![0], 1e-6, f64::NAN, "settle.window"),
    ] {
        let o = Options::default().settle(Some(wobble_ode::Settle {
            components: c,
            threshold: thr,
            window: w,
        }));
        let e = solve_ode(&Decay, 0.0, &[1.0], 1.0, &o, &[]).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
}
