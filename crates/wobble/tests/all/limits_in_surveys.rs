//! The skater's torque limits and the gamma kernel in the analyses made of simulations
//! (issue 27): the noisy runs (ensemble, fall map), the amplitude sweeps and the basin.
//! Each checked against an independent derivation — the neutral solver with the limited
//! law (the difference-operator form of the noisy runs is derived independently of it),
//! DOPRI5 on the gamma kernel's ODE, the unlimited runs bit for bit, the ensemble's own
//! Wilson interval — and every refusal one line.

use wobble::amplitude::{amplitude_sweep, AmplitudeOptions};
use wobble::basin::{safe_push, PushOptions};
use wobble::capability::{require, Analysis};
use wobble::controller::Saturation;
use wobble::model::ModelKind;
use wobble::noise::{
    ensemble, fall_map, Disturbance, EnsembleOptions, FallMapOptions, NoisySkater,
};
use wobble::simulate::{simulate, Ending, HistoryKind, SimOptions};
use wobble::sweep::SweepAxis;
use wobble::{cases, Params};
use wobble_ode::{integrate_sde, Control, Scheme};

const DPD: ModelKind = ModelKind::DelayedPd;

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

fn limited(p: &Params, m_max: f64, saturation: Saturation) -> Params {
    let mut q = *p;
    q.M_max = Some(m_max);
    q.saturation = saturation;
    q.validate().unwrap();
    q
}

fn gamma(p: &Params, n: u32) -> Params {
    let mut q = *p;
    q.apply_override("kernel=gamma").unwrap();
    q.set("kernel_order", n as f64).unwrap();
    q.validate().unwrap();
    q
}

/// The peak |M_c| \[N m\] of a deterministic run of `p` over `t_end` (dense samples).
fn peak_torque(p: &Params, t_end: f64, history: HistoryKind) -> f64 {
    let sim = simulate(DPD, p, &SimOptions::default().t_end(t_end), history).unwrap();
    sim.sample(4001)
        .unwrap()
        .m_c
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// φ, σ at `t_end` of a noise-free run of the difference-operator form at step `h`, and
/// the fall time if it fell.
fn noiseless(p: &Params, h: f64, t_end: f64, history: HistoryKind) -> (f64, f64, Option<f64>) {
    let sys = NoisySkater::new(DPD, p, Disturbance::white(0.0)).unwrap();
    let x0 = sys.initial_state(p, 0.0);
    let hist = sys.history(p, history);
    let mut last = (f64::NAN, f64::NAN, None);
    let mut prev = (0.0, x0[1]);
    let mut t_last = f64::NAN;
    integrate_sde(
        &sys,
        Scheme::Heun,
        &hist,
        0.0,
        &x0,
        t_end,
        h,
        |z: &mut [f64]| z.iter_mut().for_each(|v| *v = 0.0),
        |_n, t, x: &[f64]| {
            if t > t_end + 1e-9 {
                return Control::Stop;
            }
            if x[1].abs() >= std::f64::consts::FRAC_PI_2 {
                let (t0, p0) = prev;
                let f = (std::f64::consts::FRAC_PI_2 - p0.abs()) / (x[1].abs() - p0.abs());
                last.2 = Some(t0 + (t - t0) * f);
                return Control::Stop;
            }
            prev = (t, x[1]);
            last.0 = x[1];
            last.1 = x[0];
            t_last = t;
            Control::Continue
        },
    )
    .unwrap();
    if last.2.is_none() {
        assert!(
            (t_last - t_end).abs() < 1e-9,
            "grid ends at {t_last} not {t_end}"
        );
    }
    last
}

/// The noisy runs integrate z = σ + α_V θ_a cos φ sin β with β = S⁻¹(sat(p dz(φ(t−τ)) +
/// d σ(t−τ))), whose drift subtracts the σ(t−τ) part of ṁ_c with the saturation's slope
/// (`noise` module docs). Without noise that is the limited skater of the deterministic
/// simulation, integrated there as a neutral DDE by an independent route (ṁ_c from σ′(t−τ)
/// of the dense output): the two agree at Heun's order 2 (a continuous history, φ(0) = 0.1
/// at rest; measured 1.98 for both limits, errors 1.5e-3 → 2.4e-5 from h = τ/15 to τ/120;
/// the hard clip's kinks in ṁ_c are crossed by a few steps only, so its bound on the
/// order is looser, 1.5).
#[test]
fn without_noise_the_limited_difference_form_is_the_limited_simulation() {
    let mut rest = e1();
    rest.initial.sigma = 0.0;
    rest.initial.phi = 0.1;
    let t_end = 10.0 * rest.tau;
    let peak = peak_torque(&rest, t_end, HistoryKind::Constant);
    for (saturation, min_order, last) in [
        (Saturation::Smooth, 1.75, 5e-5),
        (Saturation::Hard, 1.5, 5e-5),
    ] {
        // 40 % of the unlimited run's peak torque: the limit acts, and the skater falls
        // (at 1.19 s smooth); compared up to 0.8 of the fall time, or the end
        let m_max = 0.4 * peak;
        let p = limited(&rest, m_max, saturation);
        let opts = SimOptions::default().t_end(t_end).rtol(1e-12).atol(1e-14);
        let sim = simulate(DPD, &p, &opts, HistoryKind::Constant).unwrap();
        let t_cmp = match sim.ending {
            // on the grids of every step below (multiples of τ/15)
            Ending::Fell { t } => (0.8 * t / (p.tau / 15.0)).floor() * p.tau / 15.0,
            _ => t_end,
        };
        let m = sim.sample(4001).unwrap();
        let top =
            m.t.iter()
                .zip(&m.m_c)
                .filter(|(t, _)| **t <= t_cmp)
                .fold(0.0f64, |a, (_, v)| a.max(v.abs()));
        // the limit is reached before t_cmp (smooth: tanh(u/M_max) ≥ 0.8)
        assert!(
            top > 0.8 * m_max,
            "{saturation}: peak {top} of M_max {m_max}"
        );
        let x = sim.state(t_cmp).unwrap();
        let t_end = t_cmp;
        let ks = [15usize, 30, 60, 120];
        let hs: Vec<f64> = ks.iter().map(|&k| p.tau / k as f64).collect();
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let (phi, sig, fell) = noiseless(&p, h, t_end, HistoryKind::Constant);
                assert!(fell.is_none());
                (phi - x[1]).abs().max((sig - x[0]).abs() / 5.0)
            })
            .collect();
        let k = crate::common::loglog_slope(&hs, &errs);
        eprintln!("{saturation}: order {k:.3}, errors {errs:?}");
        assert!(
            k > min_order && errs[3] < last,
            "{saturation}: order {k}, errors {errs:?}"
        );
    }
}

/// A hard limit far above any torque of the runs (10⁶ N m; the clip is then the identity
/// and the rate's slope exactly 1, so p · 1 = p) gives the unlimited ensemble and fall map
/// bit for bit.
#[test]
fn saturation_above_the_peak_torque_leaves_the_noisy_runs_bit_for_bit() {
    let p = e1();
    let mut spec = EnsembleOptions::new(DPD, p, Disturbance::white(0.1));
    spec.runs = 32;
    spec.t_end = 20.0;
    let free = ensemble(&spec).unwrap();
    let mut s2 = spec.clone();
    s2.params = limited(&p, 1e6, Saturation::Hard);
    let lim = ensemble(&s2).unwrap();
    assert!(
        free.falls > 0 && free.falls < free.runs,
        "{} falls",
        free.falls
    );
    assert_eq!(free.fall_times, lim.fall_times);
    assert_eq!(free.steps, lim.steps);
    assert_eq!(
        free.stationary.var_phi.map(f64::to_bits),
        lim.stationary.var_phi.map(f64::to_bits)
    );
    let axis = || SweepAxis::new("V", 1.5, 2.5, 2).unwrap();
    let q = || SweepAxis::new("P", 40.0, 60.0, 2).unwrap();
    spec.runs = 8;
    s2.runs = 8;
    let a = fall_map(&FallMapOptions::new(spec, axis(), q()), &|_, _| {}).unwrap();
    let b = fall_map(&FallMapOptions::new(s2, axis(), q()), &|_, _| {}).unwrap();
    for (x, y) in a.cells.iter().zip(&b.cells) {
        assert_eq!(x.falls, y.falls);
        assert_eq!(x.fall_probability, y.fall_probability);
    }
}

/// A hard limit below the torques the disturbed skater needs makes it fall more often:
/// the limited ensemble's Wilson 95 % interval lies above the unlimited one's, the two
/// disjoint. Table E.1 under q = 0.1 rad s^-3/2 (a quarter of the runs fall within 20 s,
/// the noise test's measurement) with M_max at a third of the noise-free push's peak.
#[test]
fn a_hard_limit_below_the_peak_torque_raises_the_fall_probability() {
    let p = e1();
    let peak = peak_torque(&p, 20.0, HistoryKind::StraightLine);
    let mut spec = EnsembleOptions::new(DPD, p, Disturbance::white(0.1));
    spec.runs = 96;
    spec.t_end = 20.0;
    let free = ensemble(&spec).unwrap();
    spec.params = limited(&p, peak / 3.0, Saturation::Hard);
    let lim = ensemble(&spec).unwrap();
    let (a, b) = (free.fall_probability, lim.fall_probability);
    eprintln!(
        "peak {peak} N m; unlimited {a:?}, M_max = {} N m: {b:?}",
        peak / 3.0
    );
    assert!(b.ci_low > a.ci_high, "limited {b:?} vs unlimited {a:?}");
}

/// The fall map takes M_max as an axis: along it the fall probability does not decrease as
/// the limit tightens beyond the spread of the intervals (each cell's Wilson interval
/// overlaps or lies above the next looser one's), and the tightest cell lies above the
/// loosest, disjoint.
#[test]
fn the_fall_map_over_the_torque_limit_falls_with_the_limit() {
    let p = e1();
    let mut spec = EnsembleOptions::new(DPD, p, Disturbance::white(0.1));
    spec.runs = 48;
    spec.t_end = 20.0;
    let map = fall_map(
        &FallMapOptions::new(
            spec,
            // (below V ≈ 1.9 m/s every run falls: P < P_c(V), docs/noise.md)
            SweepAxis::new("V", 2.0, 2.5, 2).unwrap(),
            SweepAxis::new("M_max", 1.0, 9.0, 3).unwrap(),
        ),
        &|_, _| {},
    )
    .unwrap();
    let col: Vec<_> = map.cells.iter().filter(|c| c.i == 0).collect();
    for w in col.windows(2) {
        assert!(
            w[0].fall_probability.ci_high >= w[1].fall_probability.ci_low,
            "M_max {} → {}: {:?} vs {:?}",
            w[0].y,
            w[1].y,
            w[0].fall_probability,
            w[1].fall_probability
        );
    }
    let (tight, loose) = (col[0].fall_probability, col[col.len() - 1].fall_probability);
    eprintln!(
        "{:?}",
        col.iter()
            .map(|c| (c.y, c.fall_probability.estimate))
            .collect::<Vec<_>>()
    );
    assert!(tight.ci_low > loose.ci_high, "{tight:?} vs {loose:?}");
}

/// The gamma kernel's skater is an ODE with n extra states (`controller` module docs); its
/// noisy runs step it without a lag. Without noise Heun's run is DOPRI5's at order 2.
#[test]
fn without_noise_the_gamma_kernel_runs_are_the_ode_at_order_2() {
    let p = gamma(&e1(), 3);
    let t_end = 3.0;
    let opts = SimOptions::default().t_end(t_end).rtol(1e-12).atol(1e-14);
    let sim = simulate(DPD, &p, &opts, HistoryKind::StraightLine).unwrap();
    let x = sim.state(t_end).unwrap();
    let hs = [0.02, 0.01, 0.005, 0.0025];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let (phi, sig, _) = noiseless(&p, h, t_end, HistoryKind::StraightLine);
            (phi - x[1]).abs().max((sig - x[0]).abs() / 5.0)
        })
        .collect();
    let k = crate::common::loglog_slope(&hs, &errs);
    eprintln!("gamma: order {k:.3}, errors {errs:?}");
    assert!((k - 2.0).abs() < 0.25, "order {k}, errors {errs:?}");
}

/// The amplitude sweeps take the limits (a clip above the peak: bit for bit) and the gamma
/// kernel (the ODE: no delay carried from window to window).
#[test]
fn the_amplitude_sweep_takes_limits_and_the_gamma_kernel() {
    let base = cases::get("E.4").unwrap().params;
    let axis = || SweepAxis::new("V", 2.0, 3.0, 2).unwrap();
    let run = |p: Params| {
        let mut spec = AmplitudeOptions::new(DPD, p, axis()).unwrap();
        spec.settle.max_time = 60.0;
        amplitude_sweep(&spec, &|_, _| {}).unwrap()
    };
    let free = run(base);
    let lim = run(limited(&base, 1e6, Saturation::Hard));
    // (Debug prints each f64 exactly, shortest round trip, and NaN equal to NaN)
    let bits = |s: &wobble::amplitude::AmplitudeSweep| format!("{:?} {:?}", s.forward, s.backward);
    assert_eq!(bits(&free), bits(&lim));
    let g = run(gamma(&base, 4));
    assert_eq!(g.forward.len(), 2);
    assert!(g.forward.iter().all(|pt| pt.d_tilde.is_nan()));
}

/// The basin's pushes take the gamma kernel as an ODE: as the order grows the safe push
/// tends to the fixed delay's (the kernel tends to the fixed delay,
/// (1 + λτ/n)^{−n} → e^{−λτ}), and a hard torque limit below the push's torques shrinks it
/// (the limit alone: `controller::a_small_torque_limit_makes_a_survivable_push_fall`).
#[test]
fn the_basin_takes_the_gamma_kernel_and_its_limits() {
    let opts = PushOptions::default();
    let fixed = safe_push(DPD, &e1(), &opts).unwrap();
    let g: Vec<f64> = [2u32, 8, 40]
        .iter()
        .map(|&n| safe_push(DPD, &gamma(&e1(), n), &opts).unwrap().safe)
        .collect();
    eprintln!("safe push: fixed {}, gamma n = 2, 8, 40: {g:?}", fixed.safe);
    let err: Vec<f64> = g.iter().map(|s| (s - fixed.safe).abs()).collect();
    assert!(
        err[2] <= err[0] && err[2] < 0.05 * fixed.safe,
        "{g:?} vs {}",
        fixed.safe
    );
    let lim = safe_push(
        DPD,
        &limited(&gamma(&e1(), 8), 2.0, Saturation::Hard),
        &opts,
    )
    .unwrap();
    eprintln!("gamma n = 8 with M_max = 2 N m: {}", lim.safe);
    assert!(lim.safe < 0.5 * g[1], "{} vs {}", lim.safe, g[1]);
}

/// The surveys take every parameter form of the controller — the window kernel's two lags
/// and separate delays (basin maps and amplitude sweeps: `tests/all/basin_separate.rs`,
/// `tests/all/amplitude_controllers.rs`; the noisy runs: `tests/all/noise_two_lags.rs`),
/// torque limits and the gamma kernel — and what they cannot take, a gamma chain too fast
/// for the explicit step, is refused in one line naming the field.
#[test]
fn the_surveys_take_every_form_and_refuse_a_chain_too_fast() {
    let mut w = e1();
    w.apply_override("kernel=window").unwrap();
    w.set("window", 0.1).unwrap();
    w.validate().unwrap();
    let mut sep = e1();
    sep.tau_P = Some(0.1);
    for a in [
        Analysis::Basin,
        Analysis::Amplitude,
        Analysis::Ensemble,
        Analysis::FallMap,
    ] {
        assert!(require(a, DPD, &w).is_ok(), "{a}: window");
        assert!(require(a, DPD, &sep).is_ok(), "{a}: separate delays");
        assert!(require(a, DPD, &limited(&e1(), 20.0, Saturation::Smooth)).is_ok());
        assert!(require(a, DPD, &gamma(&e1(), 3)).is_ok());
    }
    // n/τ = 80/0.294 = 272 1/s at dt = 0.01 s: h n/τ = 2.7 ≥ 2
    let spec = EnsembleOptions::new(DPD, gamma(&e1(), 80), Disturbance::white(0.1));
    let m = ensemble(&spec).unwrap_err().to_string();
    assert!(
        m.starts_with("kernel_order = 80: the explicit schemes integrate the gamma kernel's chain"),
        "{m}"
    );
    assert!(!m.contains('\n'));
}

/// max |φ| of samples on [a, b].
fn max_phi_on(s: &wobble::simulate::Samples, a: f64, b: f64) -> f64 {
    s.t.iter()
        .zip(&s.phi)
        .filter(|(t, _)| (a..=b).contains(*t))
        .fold(0.0f64, |m, (_, f)| m.max(f.abs()))
}

/// The chart takes torque limits (issue 27): it is the linear analysis, which a limit leaves
/// unchanged inside it (hard and smooth saturation have slope 1 at M_c = 0 and a dead zone
/// acts only below φ₀, so linearising (3.4.1) about straight running gives the unlimited
/// law), so every cell is the unlimited chart's bit for bit, and `notes` says what the
/// verdicts mean — the stability report's note. Checked against simulations of the
/// limited skater (an independent method): at a stable cell a push whose peak torque stays
/// below M_max decays, at a dynamically unstable one it grows.
#[test]
fn the_chart_with_limits_is_the_linear_analysis_with_its_note() {
    use wobble::sweep::{sweep, SweepOptions};
    let axis = |s: &str| SweepAxis::parse(s).unwrap();
    let chart = |p: Params| {
        let o = SweepOptions::new(DPD, p, axis("P:40:70:7"), axis("D:10:30:5")).unwrap();
        sweep(&o, &|_, _| {}).unwrap()
    };
    let plain = chart(e1());
    assert!(plain.notes().is_empty());
    for p in [
        limited(&e1(), 1.0, Saturation::Hard),
        limited(&e1(), 1.0, Saturation::Smooth),
        {
            let mut q = e1();
            q.phi_0 = Some(0.01);
            q.validate().unwrap();
            q
        },
    ] {
        let g = chart(p);
        // bit for bit (the abscissa is NaN where not computed: compared by its bits)
        let bits = |g: &wobble::sweep::SweepGrid| -> Vec<_> {
            g.cells
                .iter()
                .map(|c| (c.verdict, c.unstable, c.abscissa.to_bits()))
                .collect()
        };
        assert_eq!(bits(&g), bits(&plain), "the verdicts, counts and abscissae");
        let want = wobble::linear::stability(DPD, &p).unwrap().notes;
        assert_eq!(g.notes(), want, "the stability report's note");
        assert_eq!(g.notes().len(), 1);
    }
    // a push of σ(0) = 0.01 rad/s: E.1's unlimited torque peaks at ≈ 0.52 N m (5.2 N m for
    // 0.1 rad/s, docs/controllers.md), inside M_max = 1 N m
    let pushed = |p: &Params| {
        let mut q = *p;
        q.set("initial.sigma", 0.01).unwrap();
        q.validate().unwrap();
        q
    };
    let stable = limited(&e1(), 1.0, Saturation::Smooth);
    assert!(peak_torque(&pushed(&e1()), 20.0, HistoryKind::StraightLine) < 1.0);
    assert_eq!(
        chart(stable).cell(2, 2).verdict_name(), // P = 50, D = 20: E.1 itself
        "asymptotically-stable"
    );
    let s = simulate(
        DPD,
        &pushed(&stable),
        &SimOptions::default().t_end(20.0),
        HistoryKind::StraightLine,
    )
    .unwrap()
    .sample(4001)
    .unwrap();
    let (early, late) = (max_phi_on(&s, 0.0, 2.0), max_phi_on(&s, 18.0, 20.0));
    assert!(late < 0.5 * early, "decays: {early} → {late}");
    // E.4 (P = 60, D = 20) is dynamically unstable by the chart; with M_max = 30 N m its
    // small push grows
    let mut e4 = cases::get("E.4").unwrap().params;
    e4.M_max = Some(30.0);
    e4.validate().unwrap();
    let o = SweepOptions::new(DPD, e4, axis("P:60:70:2"), axis("D:20:30:2")).unwrap();
    assert_eq!(
        sweep(&o, &|_, _| {}).unwrap().cell(0, 0).verdict_name(),
        "dynamically-unstable"
    );
    let s = simulate(
        DPD,
        &pushed(&e4),
        &SimOptions::default().t_end(20.0),
        HistoryKind::StraightLine,
    )
    .unwrap()
    .sample(4001)
    .unwrap();
    let (early, late) = (
        max_phi_on(&s, 0.0, 2.0),
        max_phi_on(&s, 2.0, s.t[s.t.len() - 1]),
    );
    assert!(late > 2.0 * early, "grows: {early} → {late}");
}
