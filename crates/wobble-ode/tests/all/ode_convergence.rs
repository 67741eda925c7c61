//! Convergence orders of DOPRI5 and DOP853, of their dense outputs, and tolerance
//! proportionality. Expected orders: 5 and 8 for the methods, 4 and 7 for the dense outputs
//! (HNW I, §II.5–II.6); exact solutions are closed forms named at each problem.

use crate::common;
use common::*;
use wobble_ode::{solve_ode, Method, OdeSystem, Options};

/// Global error at t_end with constant steps t_end/n.
fn fixed_error(
    sys: &dyn OdeSystem,
    method: Method,
    x0: &[f64],
    t_end: f64,
    n: usize,
    exact: f64,
) -> f64 {
    let opts = Options::fixed(method, t_end / n as f64);
    let sol = solve_ode(sys, 0.0, x0, t_end, &opts, &[]).unwrap();
    assert_eq!(sol.stats().accepted, n);
    (sol.x_final()[0] - exact).abs()
}

fn order(
    sys: &dyn OdeSystem,
    method: Method,
    x0: &[f64],
    t_end: f64,
    ns: &[usize],
    exact: f64,
) -> f64 {
    let hs: Vec<f64> = ns.iter().map(|&n| t_end / n as f64).collect();
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| fixed_error(sys, method, x0, t_end, n, exact))
        .collect();
    let p = slope(&hs, &errs);
    println!("{method:?} errors {} -> order {p:.3}", fmt_e(&errs));
    p
}

#[test]
fn dopri5_global_order_5() {
    // exact: e^{-t}, cos t, 1/(1 + e^{-t})
    let p = order(
        &Decay,
        Method::Dopri5,
        &[1.0],
        2.0,
        &[20, 40, 80, 160],
        (-2.0f64).exp(),
    );
    assert!((p - 5.0).abs() < 0.3, "{p}");
    let p = order(
        &Harmonic,
        Method::Dopri5,
        &[1.0, 0.0],
        20.0,
        &[160, 320, 640, 1280],
        20.0f64.cos(),
    );
    assert!((p - 5.0).abs() < 0.3, "{p}");
    let p = order(
        &Logistic,
        Method::Dopri5,
        &[0.5],
        10.0,
        &[20, 40, 80, 160],
        1.0 / (1.0 + (-10.0f64).exp()),
    );
    assert!((p - 5.0).abs() < 0.3, "{p}");
}

#[test]
fn dop853_global_order_8() {
    let p = order(
        &Decay,
        Method::Dop853,
        &[1.0],
        10.0,
        &[5, 7, 10, 14],
        (-10.0f64).exp(),
    );
    assert!((p - 8.0).abs() < 0.3, "{p}");
    let p = order(
        &Harmonic,
        Method::Dop853,
        &[1.0, 0.0],
        20.0,
        &[40, 80, 160],
        20.0f64.cos(),
    );
    assert!((p - 8.0).abs() < 0.3, "{p}");
    let p = order(
        &Logistic,
        Method::Dop853,
        &[0.5],
        10.0,
        &[5, 10, 20],
        1.0 / (1.0 + (-10.0f64).exp()),
    );
    assert!((p - 8.0).abs() < 0.5, "{p}");
}

/// Local error of the dense output at mid-step after one step from exact data: O(h^{q+1})
/// for a continuous extension of order q; O(h^{p+1}) at the step end.
fn dense_local_slope(
    sys: &dyn OdeSystem,
    x0: &[f64],
    exact: fn(f64) -> f64,
    method: Method,
    hs: &[f64],
) -> (f64, f64) {
    let mut e_mid = Vec::new();
    let mut e_end = Vec::new();
    for &h in hs {
        let opts = Options::fixed(method, h);
        let sol = solve_ode(sys, 0.0, x0, h, &opts, &[]).unwrap();
        let mut x = vec![0.0; x0.len()];
        sol.eval(0.5 * h, &mut x).unwrap();
        e_mid.push((x[0] - exact(0.5 * h)).abs());
        e_end.push((sol.x_final()[0] - exact(h)).abs());
    }
    let (pm, pe) = (slope(hs, &e_mid), slope(hs, &e_end));
    println!(
        "{method:?}: mid-step local errors {} slope {pm:.3}; step-end slope {pe:.3}",
        fmt_e(&e_mid)
    );
    (pm, pe)
}

#[test]
fn dopri5_dense_output_order_4() {
    // y′ = −y from y(0) = 1, exact e^{−t}.
    let (pm, pe) = dense_local_slope(
        &Decay,
        &[1.0],
        |t| (-t).exp(),
        Method::Dopri5,
        &[0.25, 0.125, 0.0625, 0.03125],
    );
    assert!(
        (pm - 5.0).abs() < 0.2,
        "dense local slope {pm} (order 4 means h^5)"
    );
    assert!(
        (pe - 6.0).abs() < 0.2,
        "step local slope {pe} (order 5 means h^6)"
    );
}

#[test]
fn dop853_dense_output_order_7() {
    // Harmonic oscillator (exact cos t) and decay (exact e^{−t}).
    let (pm, pe) = dense_local_slope(
        &Harmonic,
        &[1.0, 0.0],
        |t| t.cos(),
        Method::Dop853,
        &[1.0, 0.5, 0.25],
    );
    assert!(
        (pm - 8.0).abs() < 0.2,
        "dense local slope {pm} (order 7 means h^8)"
    );
    assert!(
        pe > 8.8,
        "step local slope {pe} (order 8 means at least h^9)"
    );
    let (pm, _) = dense_local_slope(
        &Decay,
        &[1.0],
        |t| (-t).exp(),
        Method::Dop853,
        &[1.0, 0.5, 0.25],
    );
    assert!(
        (pm - 8.0).abs() < 0.2,
        "dense local slope {pm} (order 7 means h^8)"
    );
}

#[test]
fn dense_output_matches_exact_everywhere() {
    // Adaptive DOP853 on the harmonic oscillator, exact cos t; dense output between steps.
    let opts = Options::new(Method::Dop853, 1e-12, 1e-14);
    let sol = solve_ode(&Harmonic, 0.0, &[1.0, 0.0], 10.0, &opts, &[]).unwrap();
    let (ts, xs) = sol.sample(1001).unwrap();
    let worst = ts
        .iter()
        .zip(&xs)
        .map(|(t, x)| (x[0] - t.cos()).abs().max((x[1] + t.sin()).abs()))
        .fold(0.0, f64::max);
    println!("DOP853 dense max error {worst:e}");
    assert!(worst < 1e-10);
    let mut d = [0.0; 2];
    sol.eval_derivative(3.3, &mut d).unwrap();
    assert!((d[0] + 3.3f64.sin()).abs() < 1e-9);
}

#[test]
fn tolerance_sweep_arenstorf() {
    // Arenstorf orbit returns to its start after one period (HNW I, §II.0).
    for method in [Method::Dopri5, Method::Dop853] {
        let mut prev = f64::INFINITY;
        for tol in [1e-6, 1e-8, 1e-10, 1e-12] {
            let opts = Options::new(method, tol, tol);
            let sol = solve_ode(&Arenstorf, 0.0, &ARENSTORF_X0, ARENSTORF_T, &opts, &[]).unwrap();
            let err = (sol.x_final()[0] - ARENSTORF_X0[0])
                .abs()
                .max(sol.x_final()[1].abs());
            let s = sol.stats();
            println!(
                "{method:?} tol {tol:e}: err {err:.2e}, {} acc, {} rej, {} f",
                s.accepted, s.rejected, s.rhs_evals
            );
            assert!(err < 1e4 * tol, "{method:?} tol {tol}: err {err}");
            assert!(err < prev);
            prev = err;
        }
    }
}

#[test]
fn backward_integration() {
    // y′ = −y from t = 2 back to 0 with y(2) = e^{-2}: y(0) = 1.
    let opts = Options::new(Method::Dop853, 1e-12, 1e-14);
    let sol = solve_ode(&Decay, 2.0, &[(-2.0f64).exp()], 0.0, &opts, &[]).unwrap();
    assert_eq!(sol.t_final(), 0.0);
    assert!((sol.x_final()[0] - 1.0).abs() < 1e-11);
    let mut x = [0.0];
    sol.eval(1.0, &mut x).unwrap();
    assert!((x[0] - (-1.0f64).exp()).abs() < 1e-11);
}

#[test]
fn per_component_tolerances_and_stats() {
    let mut opts = Options::new(Method::Dopri5, 1e-9, 1e-12);
    opts.atol = vec![1e-12, 1e-10].into();
    opts.rtol = vec![1e-9, 1e-8].into();
    let sol = solve_ode(&Harmonic, 0.0, &[1.0, 0.0], 5.0, &opts, &[]).unwrap();
    let s = sol.stats();
    // DOPRI5 FSAL: 6 evaluations per attempted step plus the first and the 1 of hinit.
    assert_eq!(s.rhs_evals, 6 * (s.accepted + s.rejected) + 2);
    assert!((sol.x_final()[0] - 5.0f64.cos()).abs() < 1e-7);
    assert_eq!(sol.t().len(), s.accepted + 1);
}
