//! The noisy runs with separate reflex delays and with the window kernel (issue 27,
//! `wobble::noise`): the neutral lag τ_D (the window's far edge τ + w/2) on the grid, the
//! other lag by linear interpolation of the stored grid. Verified against
//!
//! * the one-delay runs, bit for bit, when τ_P = τ_D (the same arithmetic);
//! * the deterministic `simulate` (a different solver: the several-delays neutral DDE
//!   solver with defect control, rtol 1e-12) at q = 0, with the observed order as h is
//!   halved three times (Heun's deterministic order 2; the interpolation of φ, a C¹ path,
//!   is O(h²));
//! * a reference run on a 16 times finer grid driven by the same Brownian path (the
//!   coarse normals the sums of the fine ones), for the strong order 1 with noise — the
//!   method of the one-delay scheme's test in `crates/wobble-ode/tests/all/sde.rs`;
//! * the linear response q²/2π ∫ |1/D(iω)|² dω with D the two-delay characteristic
//!   function (`linear::two_delays`) and the window's (`linear::distributed`), an
//!   independent computation of the stationary variance of φ.

use wobble::controller::Kernel;
use wobble::model::ModelKind;
use wobble::noise::{
    ensemble, ensemble_runs, linear_variance, Disturbance, EnsembleOptions, NoisySkater, RunSummary,
};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::Params;
use wobble_ode::{integrate_sde, Control, Scheme, StochasticSystem};

const DPD: ModelKind = ModelKind::DelayedPd;

/// Table E.1 (V = 2 m/s, P = 50 N m, D = 20 N m s, τ = 0.294 s) with τ_P, τ_D.
fn separate(tau_p: f64, tau_d: f64) -> Params {
    let p = Params {
        tau_P: Some(tau_p),
        tau_D: Some(tau_d),
        ..Params::default()
    };
    p.validate().unwrap();
    p
}

/// Table E.1 with the uniform window of width `w` about τ = 0.294 s.
fn window(w: f64) -> Params {
    let p = Params {
        kernel: Kernel::Window,
        window: Some(w),
        ..Params::default()
    };
    p.validate().unwrap();
    p
}

/// At rest and tilted, φ(0) = 0.1 rad, σ(0) = 0: with the constant history a consistent
/// path (φ′ = σ = 0 on it), so the solution has no jump at t0.
fn tilted_at_rest(mut p: Params) -> Params {
    p.initial.sigma = 0.0;
    p.initial.phi = 0.1;
    p
}

/// (φ, σ) at `t_end` of one run on the grid of requested step `h`, fed the normals `z`
/// (one per step; none: no noise), and the step taken.
fn run_end(
    sys: &NoisySkater,
    p: &Params,
    history: HistoryKind,
    h: f64,
    t_end: f64,
    z: Option<&[f64]>,
) -> (f64, f64, f64) {
    let x0 = sys.start(p, history, 0.0);
    let hist = sys.history(p, history);
    let mut i = 0;
    let mut last = (f64::NAN, f64::NAN, f64::NAN);
    let run = integrate_sde(
        sys,
        Scheme::Heun,
        &hist,
        0.0,
        &x0,
        t_end,
        h,
        |out: &mut [f64]| {
            out[0] = z.map_or(0.0, |z| z[i]);
            i += 1;
        },
        |_n, t, x: &[f64]| {
            last = (t, x[1], x[0]);
            Control::Continue
        },
    )
    .expect("run");
    assert!(
        (last.0 - t_end).abs() < 1e-9,
        "the grid ends at {} not {t_end}",
        last.0
    );
    (last.1, last.2, run.h)
}

/// A run's summary as bits, to compare two ensembles exactly (NaN included).
fn bits(r: &RunSummary) -> (Option<u64>, Option<u64>, usize, [u64; 4], usize) {
    (
        r.fell_at.map(f64::to_bits),
        r.failed_at.map(f64::to_bits),
        r.n_half,
        r.means.map(f64::to_bits),
        r.steps,
    )
}

#[test]
fn equal_separate_delays_are_the_one_delay_runs_bit_for_bit() {
    // τ_P = τ_D = 0.294 s given with τ = 0.25 s takes the separate-delay path (two lag
    // blocks, τ_P a grid lag read from the same slot as τ_D, the model's two-delay torque,
    // the drift's cancelling term at τ_P) and must be the one-delay runs of τ = 0.294 s
    // exactly: the arithmetic is the same. With the torque limit too, and coloured noise.
    let mut one = Params::default();
    one.initial.sigma = 0.3;
    let mut two = one;
    two.tau = 0.25;
    two.tau_P = Some(one.tau);
    two.tau_D = Some(one.tau);
    assert_eq!(two.separate_delays(), Some((one.tau, one.tau)));
    for (m_max, d) in [
        (None, Disturbance::white(0.1)),
        (Some(30.0), Disturbance::white(0.1)),
        (
            None,
            Disturbance {
                q: 0.1,
                tau_noise: 0.25,
            },
        ),
    ] {
        let (mut a, mut b) = (one, two);
        a.M_max = m_max;
        b.M_max = m_max;
        let spec = |p: Params| {
            let mut s = EnsembleOptions::new(DPD, p, d);
            (s.runs, s.t_end, s.seed, s.threads) = (24, 20.0, 3, Some(1));
            s
        };
        let ra = ensemble_runs(&spec(a), 0..24).expect("one delay");
        let rb = ensemble_runs(&spec(b), 0..24).expect("separate delays");
        assert!(ra.iter().any(|r| r.fell_at.is_some()), "some runs fall");
        assert!(ra.iter().any(|r| r.n_half > 0), "some runs survive");
        let (ba, bb): (Vec<_>, Vec<_>) =
            (ra.iter().map(bits).collect(), rb.iter().map(bits).collect());
        assert_eq!(ba, bb, "M_max {m_max:?}, {d:?}");
    }
    // and τ_P = τ_D = τ given explicitly are no separate delays at all
    let mut same = one;
    same.tau_P = Some(one.tau);
    same.tau_D = Some(one.tau);
    assert_eq!(same.separate_delays(), None);
}

/// The q = 0 runs of `p` at h = lag/k against `simulate` at rtol 1e-12 on [0, 10 lags]:
/// the errors max(|Δφ|, |Δσ|/5) over the grid points t = (j + 2/3)·lag, j = 0 … 9 (the
/// maximum over several times, so that no crossing of zero of the error at one time feigns
/// an order; away from the grid lag's breakpoints j·lag, where Hale's σ jumps), and their
/// slope.
fn convergence(p: &Params, history: HistoryKind, lag: f64) -> (Vec<f64>, f64) {
    let t_end = 10.0 * lag;
    let opts = SimOptions::default().t_end(t_end).rtol(1e-12).atol(1e-14);
    let sim = simulate(DPD, p, &opts, history).expect("simulate");
    let sys = NoisySkater::new(DPD, p, Disturbance::white(0.0)).expect("model");
    assert_eq!(sys.delay(), lag, "the grid lag");
    let ks = [15usize, 30, 60, 120];
    let hs: Vec<f64> = ks.iter().map(|&k| lag / k as f64).collect();
    let errs: Vec<f64> = ks
        .iter()
        .zip(&hs)
        .map(|(&k, &h)| {
            let x0 = sys.start(p, history, 0.0);
            let hist = sys.history(p, history);
            let mut err: f64 = 0.0;
            let run = integrate_sde(
                &sys,
                Scheme::Heun,
                &hist,
                0.0,
                &x0,
                t_end,
                h,
                |z: &mut [f64]| z[0] = 0.0,
                |n, t, x: &[f64]| {
                    if n % k == 2 * k / 3 {
                        let r = sim.state(t).expect("state");
                        err = err.max((x[1] - r[1]).abs().max((x[0] - r[0]).abs() / 5.0));
                    }
                    Control::Continue
                },
            )
            .expect("run");
            assert!((run.h - h).abs() < 1e-15, "step {} for {h}", run.h);
            err
        })
        .collect();
    (errs.clone(), crate::common::loglog_slope(&hs, &errs))
}

#[test]
fn without_noise_separate_delays_and_the_window_converge_to_simulate_at_order_2() {
    use HistoryKind::{Constant, StraightLine};
    // τ_P off the grid of τ_D (0.2/0.294 · k is no integer for k = 15 … 120), shorter and
    // longer than τ_D (the ring then reaches past the grid lag); the window's near edge
    // 0.194 s off the grid of its far edge 0.394 s, and w = 2τ (the near edge the present).
    // An interpolated lag's breakpoint t0 + τ_e (where the lagged φ has a kink) falls inside
    // a step, at a place that changes with h: the error stays C h² but C changes with that
    // place (measured for the window 0.2 at rest: e/h² = 0.31, 0.23, 0.32, 0.12), so the
    // order is checked as the slope within 2 ± 0.5 and e/h² within a factor 4 over the four
    // grids (a first-order error would grow by 8 there), and e ≤ h² · 1 rad/s².
    let cases: [(&str, Params, HistoryKind, f64); 5] = [
        (
            "τ_P 0.2 < τ_D",
            tilted_at_rest(separate(0.2, 0.294)),
            Constant,
            0.294,
        ),
        (
            "τ_P 0.4 > τ_D",
            tilted_at_rest(separate(0.4, 0.294)),
            Constant,
            0.294,
        ),
        ("window 0.2", tilted_at_rest(window(0.2)), Constant, 0.394),
        ("window 0.2, push", window(0.2), StraightLine, 0.394),
        ("window 2τ, push", window(0.588), StraightLine, 0.588),
    ];
    let mut failed = Vec::new();
    for (name, p, history, lag) in cases {
        let (errs, order) = convergence(&p, history, lag);
        let c: Vec<f64> = errs
            .iter()
            .zip([15.0, 30.0, 60.0, 120.0])
            .map(|(e, k)| e / (lag / k).powi(2))
            .collect();
        let spread =
            c.iter().copied().fold(0.0, f64::max) / c.iter().copied().fold(f64::INFINITY, f64::min);
        eprintln!("{name}: order {order:.3}, e/h² {c:.3?}, errors {errs:?}");
        // measured e/h² of every case within 0.12 … 0.61 s⁻² (rad)
        if (order - 2.0).abs() > 0.5 || spread > 4.0 || c.iter().any(|c| *c > 1.0) {
            failed.push(format!(
                "{name}: order {order:.3}, e/h² {c:.3?}, errors {errs:?}"
            ));
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
    // The push σ(0) = 0.1 with the straight-line history and separate delays: σ(t − τ_D)
    // jumps at t = τ_D (on the grid), and Hale's solution's σ jumps at every k τ_D, which
    // costs Heun its second order for one delay too (tests/all/noise.rs): the one-delay
    // push by the same measure is the yardstick (measured: one delay order 1.04, 5.0e-4 …
    // 5.8e-5; τ_P = 0.2 s order 1.19, 5.0e-4 … 4.2e-5): the interpolated lag adds no error
    // of its own beyond it.
    let (e1, o1) = convergence(&Params::default(), StraightLine, 0.294);
    let (errs, order) = convergence(&separate(0.2, 0.294), StraightLine, 0.294);
    eprintln!("one delay, push: order {o1:.3}, errors {e1:?}");
    eprintln!("τ_P 0.2, push: order {order:.3}, errors {errs:?}");
    assert!(o1 > 0.9 && order > 0.9, "push: orders {o1:.3}, {order:.3}");
    for (a, b) in errs.iter().zip(&e1) {
        assert!(a < &(1.5 * b), "push: {errs:?} against one delay {e1:?}");
    }
}

#[test]
fn with_noise_the_strong_order_is_one_against_a_finer_grid_on_the_same_path() {
    // E|x_h(T) − x_ref(T)| over 100 paths, the reference on a 16 times finer grid than the
    // finest, fed the same Brownian path: Heun's strong order 1 for additive noise holds
    // with the other lag interpolated (φ only is read off the grid: O(h^{3/2}) in mean
    // square). σ carries the noise (order 1); φ = ∫σ converges at least as fast.
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let q = 0.3;
    for (name, p, lag) in [
        ("separate 0.2/0.294", separate(0.2, 0.294), 0.294),
        ("window 0.2", window(0.2), 0.394),
    ] {
        let mut p = p;
        p.initial.sigma = 0.0;
        let sys = NoisySkater::new(DPD, &p, Disturbance::white(q)).expect("model");
        let t_end = 4.0 * lag;
        let ks = [8usize, 16, 32, 64];
        let k_ref = 16 * ks[3];
        let n_ref = 4 * k_ref;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let paths = 100;
        let (mut e_sig, mut e_phi) = (vec![0.0; ks.len()], vec![0.0; ks.len()]);
        for _ in 0..paths {
            let fine: Vec<f64> = (0..n_ref)
                .map(|_| StandardNormal.sample(&mut rng))
                .collect();
            let (phi_r, sig_r, _) = run_end(
                &sys,
                &p,
                HistoryKind::StraightLine,
                lag / k_ref as f64,
                t_end,
                Some(&fine),
            );
            for (i, &k) in ks.iter().enumerate() {
                let r = k_ref / k;
                let coarse: Vec<f64> = fine
                    .chunks(r)
                    .map(|c| c.iter().sum::<f64>() / (r as f64).sqrt())
                    .collect();
                let (phi, sig, _) = run_end(
                    &sys,
                    &p,
                    HistoryKind::StraightLine,
                    lag / k as f64,
                    t_end,
                    Some(&coarse),
                );
                e_sig[i] += (sig - sig_r).abs() / paths as f64;
                e_phi[i] += (phi - phi_r).abs() / paths as f64;
            }
        }
        let hs: Vec<f64> = ks.iter().map(|&k| lag / k as f64).collect();
        let (o_sig, o_phi) = (
            crate::common::loglog_slope(&hs, &e_sig),
            crate::common::loglog_slope(&hs, &e_phi),
        );
        eprintln!("{name}: strong order σ {o_sig:.3} {e_sig:?}, φ {o_phi:.3} {e_phi:?}");
        assert!(
            (o_sig - 1.0).abs() < 0.25,
            "{name}: strong order of σ {o_sig:.3}, errors {e_sig:?}"
        );
        assert!(
            o_phi > 0.8,
            "{name}: order of φ {o_phi:.3}, errors {e_phi:?}"
        );
    }
}

#[test]
fn stationary_variance_agrees_with_the_two_delay_and_the_window_linear_response() {
    // q = 0.01 at rest: the nonlinearity's bias is ∝ q², ≈ 0.3 % here (tests/all/noise.rs
    // measured it for one delay), Heun's O(h²) bias below that. 200 runs of 60 s, the
    // variance from [30, 60] s.
    for (name, p) in [
        ("separate 0.2/0.294", separate(0.2, 0.294)),
        ("separate 0.35/0.25", separate(0.35, 0.25)),
        ("window 0.2", window(0.2)),
    ] {
        let mut p = p;
        p.initial.sigma = 0.0;
        let d = Disturbance::white(0.01);
        let lin = linear_variance(&p, d).expect("stable straight running");
        let mut spec = EnsembleOptions::new(DPD, p, d);
        (spec.runs, spec.t_end, spec.seed) = (200, 60.0, 5);
        let e = ensemble(&spec).expect("ensemble");
        assert_eq!(e.falls, 0, "{name}");
        let st = e.stationary;
        let (v, se) = (st.var_phi.unwrap(), st.se_var_phi.unwrap());
        eprintln!(
            "{name}: var φ {v:.5e} ± {se:.2e}, linear {:.5e}",
            lin.var_phi
        );
        assert!(
            se / v < 0.05,
            "{name}: interval too wide to test: {se} of {v}"
        );
        assert!(
            (v - lin.var_phi).abs() < 3.0 * se + 5e-3 * lin.var_phi,
            "{name}: var φ {v} ± {se} vs linear {}",
            lin.var_phi
        );
    }
}

#[test]
fn the_linear_response_of_the_new_laws_meets_the_one_delay_one_in_their_limits() {
    // Two computations of D: the two-delay quasi-polynomial at τ_P = τ_D = 0.2 s (τ = 0.294
    // s elsewhere) against (3.4.8) at τ = 0.2 s — the same function, to rounding; the
    // window of width w → 0 against the fixed delay, K = e^{−λτ} sinh(λw/2)/(λw/2) =
    // e^{−λτ}(1 + λ²w²/24 + …), so the variances differ by O(w²): a third or less at
    // each halving of w.
    let d = Disturbance::white(0.05);
    let fixed = Params {
        tau: 0.2,
        ..Params::default()
    };
    let a = linear_variance(&fixed, d).expect("stable");
    let b = linear_variance(&separate(0.2, 0.2), d).expect("stable");
    assert!((b.var_phi / a.var_phi - 1.0).abs() < 1e-9, "{b:?} vs {a:?}");
    assert!(
        (b.var_sigma / a.var_sigma - 1.0).abs() < 1e-9,
        "{b:?} vs {a:?}"
    );
    let fixed = Params::default();
    let a = linear_variance(&fixed, d).expect("stable");
    let mut prev = f64::INFINITY;
    for w in [0.04, 0.02, 0.01] {
        let b = linear_variance(&window(w), d).expect("stable");
        let dev = (b.var_phi / a.var_phi - 1.0).abs();
        eprintln!(
            "window {w}: var φ {} vs {} (rel {dev:.2e})",
            b.var_phi, a.var_phi
        );
        assert!(dev < prev / 3.0, "w = {w}: {dev:e} after {prev:e} (O(w²))");
        prev = dev;
    }
    assert!(prev < 1e-3, "{prev:e}");
    // the gamma kernel's linear response is not derived here
    let g = Params {
        kernel: Kernel::Gamma,
        kernel_order: Some(3.0),
        ..Params::default()
    };
    assert!(linear_variance(&g, d).is_none());
}
