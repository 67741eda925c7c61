//! Amplitude sweeps and basin maps with the skater's controller forms of two lags (issue 27):
//! separate reflex delays τ_P ≠ τ_D (neutral at τ_D) and the uniform delay window (its edges
//! τ ∓ w/2, retarded). A sweep's runs are continued window after window through both lags
//! (`wobble::amplitude`, windows of whole multiples of τ_D under Hale's solution); a map's
//! pushes are simulations with both lags to the horizon.
//!
//! Checked against: the one-delay sweep (τ_P = τ_D = τ given explicitly: bit for bit); one
//! long direct simulation at 10⁴ times tighter tolerances with another integrator (the
//! continuation must not change the answer: the same amplitude and period over the same last
//! window); the linear verdict of the two-delay stability report (its argument-principle
//! count) at values far from the boundary; and, for a basin map with the window, direct
//! simulations just inside and just outside each bracket at 10⁴ times tighter tolerances.

use wobble::amplitude::{amplitude_sweep, AmplitudeOptions, AmplitudePoint, Steady};
use wobble::basin::{basin_map, BasinOptions, PushStatus};
use wobble::linear::{stability, Verdict};
use wobble::model::ModelKind;
use wobble::simulate::{simulate, Ending, HistoryKind, Method, SimOptions};
use wobble::sweep::SweepAxis;
use wobble::{cases, Params};

const DPD: ModelKind = ModelKind::DelayedPd;

fn case(name: &str) -> Params {
    cases::get(name).unwrap().params
}

fn with_delays(p: &Params, tau_p: f64, tau_d: f64) -> Params {
    let mut q = *p;
    q.tau_P = Some(tau_p);
    q.tau_D = Some(tau_d);
    q.validate().unwrap();
    q
}

fn with_window(p: &Params, w: f64) -> Params {
    let mut q = *p;
    q.apply_override("kernel=window").unwrap();
    q.set("window", w).unwrap();
    q.validate().unwrap();
    q
}

fn sweep(p: Params, axis: &str, max_time: f64) -> wobble::amplitude::AmplitudeSweep {
    let mut spec = AmplitudeOptions::new(DPD, p, SweepAxis::parse(axis).unwrap()).unwrap();
    spec.settle.max_time = max_time;
    amplitude_sweep(&spec, &|_, _| {}).unwrap()
}

/// Debug prints each f64 exactly (shortest round trip), NaN equal to NaN.
fn bits(s: &wobble::amplitude::AmplitudeSweep) -> String {
    format!("{:?} {:?} {:?}", s.forward, s.backward, s.crossings)
}

/// τ_P = τ_D = τ given explicitly is the one-delay skater (`Params::separate_delays`): the
/// sweep — states, amplitudes, periods, times, verdicts, the linear crossings — is the
/// one-delay sweep bit for bit, the limit cycle of E.4 included.
#[test]
fn equal_delays_given_explicitly_are_the_one_delay_sweep_bit_for_bit() {
    let e4 = case("E.4");
    let one = sweep(e4, "D:19:21:2", 60.0);
    let two = sweep(with_delays(&e4, e4.tau, e4.tau), "D:19:21:2", 60.0);
    assert_eq!(bits(&one), bits(&two));
    assert!(one
        .forward
        .iter()
        .any(|p| matches!(p.steady, Steady::Oscillating { .. })));
}

/// max |φ| and the period (mean spacing of the upward zero crossings, linearly
/// interpolated) of `sim` over the last window [t_end − len, t_end], on the sweep's grid of
/// 2001 samples, and max |φ| on a grid 100 times finer.
fn last_window(sim: &wobble::simulate::Simulation, len: f64) -> (f64, f64, f64) {
    let t_end = sim.t_final();
    let phi = |t: f64| sim.state(t).unwrap()[1];
    let n = 2000;
    let (mut amp, mut ups, mut prev) = (0.0f64, Vec::new(), None::<(f64, f64)>);
    for k in 0..=n {
        let t = t_end - len + len * k as f64 / n as f64;
        let f = phi(t);
        amp = amp.max(f.abs());
        if let Some((t0, f0)) = prev {
            if f0 < 0.0 && f >= 0.0 {
                ups.push(t0 + (t - t0) * (-f0) / (f - f0));
            }
        }
        prev = Some((t, f));
    }
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    let fine = (0..=100 * n)
        .map(|k| phi(t_end - len + len * k as f64 / (100 * n) as f64).abs())
        .fold(0.0, f64::max);
    (amp, period, fine)
}

/// The first value of a sweep (a fresh start, continued window after window) against one
/// run of the same length by `simulate` with DOPRI5 at rtol 1e-12, atol 1e-14 (the sweep:
/// DOP853 at 1e-8, 1e-10): its steady amplitude lies between the direct run's max |φ| on the
/// sweep's samples of the last window and the direct run's finer maximum (the sweep's own
/// maximum also takes its accepted steps), each to `tol`; its period (from the same samples)
/// is the direct run's to 1e-8 s. (Observed, τ_P = 0.2 s, τ_D = 0.294 s: 2.8e-8 rad below
/// the finer maximum, 3.9e-6 above the samples' — a step nearer the peak — and the period to
/// 1.3e-12 s; the window: 7e-10 rad above the samples' maximum, the period to 1.5e-9 s.)
fn agrees_with_one_long_run(p: &Params, pt: &AmplitudePoint, window: f64, tol: f64) {
    assert!(!pt.continued, "the first value starts fresh");
    let Steady::Oscillating { amplitude } = pt.steady else {
        panic!("{:?}", pt.steady)
    };
    let opts = SimOptions::default()
        .t_end(pt.time)
        .method(Method::Dopri5)
        .rtol(1e-12)
        .atol(1e-14);
    let sim = simulate(DPD, p, &opts, HistoryKind::StraightLine).unwrap();
    assert_eq!(sim.ending, Ending::Completed);
    let (grid, period, fine) = last_window(&sim, window);
    eprintln!(
        "sweep: amplitude {amplitude}, period {} over {} s; one run: {grid} (its samples), \
         {fine} (finer), period {period}",
        pt.period, pt.time
    );
    assert!(
        amplitude >= grid - tol && amplitude <= fine + tol,
        "{amplitude} not in [{grid}, {fine}] ± {tol}"
    );
    assert!(
        (pt.period - period).abs() <= 1e-8,
        "{} vs {period}",
        pt.period
    );
}

/// Separate delays τ_P = 0.2 s, τ_D = 0.294 s at E.4 (dynamically unstable there too, a
/// limit cycle): the sweep's windows are whole multiples of τ_D, 34 τ_D = 9.996 s for the
/// default 10 s; its first value is one long run.
#[test]
fn a_separate_delay_sweep_is_one_long_run() {
    let (tp, td) = (0.2, 0.294);
    let p = with_delays(&case("E.4"), tp, td);
    let s = sweep(p, "D:19:21:2", 300.0);
    let first = &s.forward[0];
    let mut q = p;
    q.set("D", first.value).unwrap();
    agrees_with_one_long_run(&q, first, (10.0 / td).round() * td, 1e-8);
}

/// The window w = 0.1 s about τ at E.4: its edges are retarded, the windows are the 10 s
/// given; its first value is one long run.
#[test]
fn a_window_kernel_sweep_is_one_long_run() {
    let p = with_window(&case("E.4"), 0.1);
    let s = sweep(p, "D:19:21:2", 300.0);
    let first = &s.forward[0];
    let mut q = p;
    q.set("D", first.value).unwrap();
    agrees_with_one_long_run(&q, first, 10.0, 1e-8);
}

/// Along τ_D at E.1's gains with τ_P = 0.1 s (the critical τ_D is 0.2966 s there,
/// docs/controllers.md): at values at least 0.016 s from it (|Re λ₁| ≥ 0.19 1/s, so a motion
/// decays or grows by e within 5.3 s, well inside the 40 s the sweep runs at least) the
/// sweep's verdict is the two-delay stability report's — decayed where it is asymptotically
/// stable, a steady oscillation where a pair of roots is right of the axis — in both
/// directions, and the one linear crossing of the sweep is the critical τ_D.
#[test]
fn decay_and_oscillation_follow_the_two_delay_verdict() {
    let p = with_delays(&case("E.1"), 0.1, 0.294);
    let s = sweep(p, "tau_D:0.2:0.32:4", 300.0);
    for pts in [&s.forward, &s.backward] {
        for pt in pts.iter() {
            let mut q = p;
            q.set("tau_D", pt.value).unwrap();
            let r = stability(DPD, &q).unwrap();
            eprintln!(
                "tau_D = {}: {:?}, rightmost {}, sweep {:?} after {} s",
                pt.value, r.verdict, r.rightmost_roots[0], pt.steady, pt.time
            );
            assert!(
                r.rightmost_roots[0].re.abs() > 0.19,
                "{}",
                r.rightmost_roots[0]
            );
            match r.verdict {
                Verdict::AsymptoticallyStable => {
                    assert_eq!(pt.steady, Steady::Decayed, "tau_D = {}", pt.value)
                }
                _ => assert!(
                    matches!(pt.steady, Steady::Oscillating { amplitude } if amplitude > 0.01),
                    "tau_D = {}: {:?}",
                    pt.value,
                    pt.steady
                ),
            }
            assert_eq!(pt.verdict, Some(r.verdict));
        }
    }
    assert_eq!(s.crossings.len(), 1, "{:?}", s.crossings);
    assert!(
        (s.crossings[0].value - 0.2966).abs() < 5e-4,
        "{:?}",
        s.crossings
    );
}

/// A basin map with the window w = 0.1 s: each cell's verdict is the stability report's, and
/// each bracket [safe, fall] of width w_b holds against direct simulations by DOP853 at
/// rtol 1e-9, atol 1e-12 (the map: DOPRI5 at 1e-5, 1e-9; 10⁴ and 10³ times tighter): safe − w_b/8 survives the horizon,
/// fall + w_b/8 falls. The window matters: the fixed delay's map has other brackets.
#[test]
fn window_kernel_brackets_hold_against_direct_simulations() {
    let horizon = 10.0;
    let p = with_window(&case("E.1"), 0.1);
    let axis = |s: &str| SweepAxis::parse(s).unwrap();
    let map = |p: Params| {
        let mut spec = BasinOptions::new(DPD, p, axis("V:1.95:2.05:2"), axis("P:48:52:2")).unwrap();
        spec.push.horizon = horizon;
        basin_map(&spec, &|_, _| {}).unwrap()
    };
    let m = map(p);
    let falls = |q: &Params, size: f64| {
        let mut q = *q;
        q.initial.sigma = size;
        let opts = SimOptions::default()
            .t_end(horizon)
            .method(Method::Dop853)
            .rtol(1e-9)
            .atol(1e-12);
        let sim = simulate(DPD, &q, &opts, HistoryKind::StraightLine).unwrap();
        matches!(sim.ending, Ending::Fell { .. })
    };
    let mut bracketed = 0;
    for j in 0..2 {
        for i in 0..2 {
            let q = m.spec.params_at(i, j).unwrap();
            let c = m.cell(i, j);
            assert_eq!(c.verdict, Some(stability(DPD, &q).unwrap().verdict));
            // a retarded equation: no difference operator, no d̃
            assert!(c.d_tilde.is_nan() && !c.neutral_unstable);
            if c.push.status != PushStatus::Bracketed {
                continue;
            }
            bracketed += 1;
            let w = c.push.fall - c.push.safe;
            eprintln!("({i}, {j}): {:?}", c.push);
            assert!(w > 0.0 && w < 0.01, "{:?}", c.push);
            assert!(
                !falls(&q, c.push.safe - w / 8.0),
                "({i}, {j}): {:?}",
                c.push
            );
            assert!(falls(&q, c.push.fall + w / 8.0), "({i}, {j}): {:?}", c.push);
        }
    }
    assert!(bracketed >= 2, "{:?}", m.cells);
    let fixed = map(case("E.1"));
    let safe =
        |m: &wobble::basin::BasinMap| m.cells.iter().map(|c| c.push.safe).collect::<Vec<_>>();
    assert_ne!(safe(&fixed), safe(&m));
}
