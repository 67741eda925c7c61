//! The skater under random disturbance (`wobble::noise`), verified against the
//! deterministic simulation (q = 0), the linear response (3.4.8) and itself
//! (reproducibility).

use wobble::model::ModelKind;
use wobble::noise::{
    ensemble, fall_map, fall_map_cells, linear_variance, wilson, Disturbance, EnsembleOptions,
    FallMapOptions, NoisySkater,
};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::sweep::SweepAxis;
use wobble::Params;
use wobble_ode::sde::grid_step;
use wobble_ode::{integrate_sde, Control, Scheme, StochasticSystem};

/// φ and σ at t_end of a noise-free run of the difference-operator form.
fn noiseless_end(
    kind: ModelKind,
    p: &Params,
    h: f64,
    t_end: f64,
    history: HistoryKind,
) -> (f64, f64) {
    let sys = NoisySkater::new(kind, p, Disturbance::white(0.0)).expect("model");
    let x0 = sys.initial_state(p, 0.0);
    let hist = sys.history(p, history);
    let mut last = (f64::NAN, f64::NAN, f64::NAN);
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
            last = (t, x[1], x[0]);
            Control::Continue
        },
    )
    .expect("run");
    assert!(
        (last.0 - t_end).abs() < 1e-9,
        "grid ends at {} not {t_end}",
        last.0
    );
    (last.1, last.2)
}

#[test]
fn without_noise_the_difference_form_reproduces_the_neutral_solver_at_order_2() {
    // Table E.1 defaults: V = 2, P = 50, D = 20, τ = 0.294, σ(0) = 0.1 with the
    // straight-line history (σ = 0 on [−τ, 0)): the lag jumps at t = τ, the breakpoint
    // case. And the constant history with φ(0) = 0.1, σ(0) = 0, a continuous one.
    // (The constant history with σ(0) ≠ 0 is not a comparison: there φ′ = 0 ≠ σ on
    // [−τ, 0], and the neutral solver's ṁ_c = p σ(t−τ) + d σ′(t−τ) then differs from the
    // derivative of m_c(t) = p φ(t−τ) + d σ(t−τ) that the difference form integrates.)
    let t_end = 10.0 * Params::default().tau;
    let mut resting_tilted = Params::default();
    resting_tilted.initial.sigma = 0.0;
    resting_tilted.initial.phi = 0.1;
    for (history, p) in [
        (HistoryKind::StraightLine, Params::default()),
        (HistoryKind::Constant, resting_tilted),
    ] {
        let opts = SimOptions::default().t_end(t_end).rtol(1e-12).atol(1e-14);
        let sim = simulate(ModelKind::DelayedPd, &p, &opts, history).expect("sim");
        let x = sim.state(t_end).expect("state");
        let (phi_ref, sig_ref) = (x[1], x[0]);
        let ks = [15usize, 30, 60, 120];
        let errs: Vec<f64> = ks
            .iter()
            .map(|&k| {
                let (phi, sig) =
                    noiseless_end(ModelKind::DelayedPd, &p, p.tau / k as f64, t_end, history);
                (phi - phi_ref).abs().max((sig - sig_ref).abs() / 5.0)
            })
            .collect();
        let hs: Vec<f64> = ks.iter().map(|&k| p.tau / k as f64).collect();
        let n = hs.len() as f64;
        let lx: Vec<f64> = hs.iter().map(|v| v.ln()).collect();
        let ly: Vec<f64> = errs.iter().map(|v| v.ln()).collect();
        let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
        let slope = lx
            .iter()
            .zip(&ly)
            .map(|(a, b)| (a - mx) * (b - my))
            .sum::<f64>()
            / lx.iter().map(|a| (a - mx).powi(2)).sum::<f64>();
        eprintln!("{history:?}: order {slope:.3}, errors {errs:?}");
        if history == HistoryKind::StraightLine {
            // The push: both sides compute Hale's solution (the difference form integrates
            // z = 𝒟 on, the neutral solver applies the jump map), two independent
            // implementations of it. σ jumps at every kτ, which costs Heun its second order:
            // measured errors 1.8e-4, 6.3e-5, 2.4e-5, 1.0e-5 (order 1.40). (Against the
            // pointwise solution the error stays at 2.9e-3 for every h.)
            assert!(
                slope > 1.2 && errs[3] < 2e-5,
                "{history:?}: order {slope:.3}, errors {errs:?} (φ_ref {phi_ref})"
            );
            continue;
        }
        assert!(
            (slope - 2.0).abs() < 0.25,
            "{history:?}: order {slope:.3}, errors {errs:?} (φ_ref {phi_ref})"
        );
        // Heun's error at h = τ/120 ≈ 2.5 ms: C h² with the C of the coarser grids
        let c = errs[0] / hs[0].powi(2);
        assert!(errs[3] < 1.5 * c * hs[3].powi(2), "{errs:?}");
        assert!(
            errs[3] < 1e-5,
            "{history:?}: error {:e} at h = τ/120",
            errs[3]
        );
    }
}

#[test]
fn the_difference_operator_and_its_inverse_round_trip() {
    let p = Params::default();
    for coloured in [0.0, 0.3] {
        let sys = NoisySkater::new(
            ModelKind::DelayedPd,
            &p,
            Disturbance {
                q: 0.1,
                tau_noise: coloured,
            },
        )
        .expect("model");
        let n = sys.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.3 - 0.17 * i as f64).collect();
        let lag: Vec<f64> = (0..n).map(|i| -0.2 + 0.11 * i as f64).collect();
        let (mut y, mut back) = (vec![0.0; n], vec![0.0; n]);
        sys.difference(0.0, &x, &lag, &mut y);
        sys.recover(0.0, &y, &lag, &mut back);
        for i in 0..n {
            assert!(
                (back[i] - x[i]).abs() < 1e-15,
                "{i}: {} vs {}",
                back[i],
                x[i]
            );
        }
        // the linearised operator: z − σ = α_V θ_a cos φ sin β ≈ d̃ σ(t−τ) + α_V θ_a p φ(t−τ)
        let g = wobble::Groups::new(&p);
        let e = 1e-6;
        let small: Vec<f64> = vec![e, 2.0 * e, 0.0, 0.0, 0.0, 0.0][..n].to_vec();
        let xs = vec![0.0; n];
        sys.difference(0.0, &xs, &small, &mut y);
        let lin = g.d_tilde.unwrap() * e + g.alpha_V * g.theta_a * g.p.unwrap() * 2.0 * e;
        assert!((y[0] / lin - 1.0).abs() < 1e-9, "{} vs {lin}", y[0]);
    }
}

fn base_at_rest() -> Params {
    let mut p = Params::default();
    p.initial.sigma = 0.0;
    p
}

#[test]
fn small_noise_variance_of_the_delayed_skater_agrees_with_the_linear_response() {
    // Table E.1 (stable: τ = 0.294 < τ_c), at rest. q small: the effective stiffness
    // k − α_g² of (3.4.8) is a small difference (1.1 of 11.5 s⁻²), so the cubic terms of
    // F₀ matter early — measured (3000 runs): var φ +4 % / var σ −10 % against the linear
    // values at q = 0.05, +1.2 % / −1.2 % at q = 0.02 (the same at h = τ/30, τ/60, τ/120),
    // i.e. ∝ q², ≈ 0.3 % at q = 0.01.
    let p = base_at_rest();
    for tau_noise in [0.0, 0.25] {
        let d = Disturbance { q: 0.01, tau_noise };
        let lin = linear_variance(&p, d).expect("stable");
        let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, d);
        spec.runs = 200;
        spec.t_end = 60.0;
        spec.seed = 5;
        let e = ensemble(&spec).expect("ensemble");
        assert_eq!(e.falls, 0);
        let st = e.stationary;
        let (v, se) = (st.var_phi.unwrap(), st.se_var_phi.unwrap());
        let (vs, ses) = (st.var_sigma.unwrap(), st.se_var_sigma.unwrap());
        eprintln!("τ_n = {tau_noise}: var φ {v:.5e} ± {se:.2e} (linear {:.5e}), var σ {vs:.5e} ± {ses:.2e} (linear {:.5e})", lin.var_phi, lin.var_sigma);
        // bias: Heun O(h²) (not measurable above) and the nonlinearity (≈ 3e-3)
        assert!(
            (v - lin.var_phi).abs() < 3.0 * se + 5e-3 * lin.var_phi,
            "τ_n = {tau_noise}: var φ {v} ± {se} vs linear {}",
            lin.var_phi
        );
        assert!(
            (vs - lin.var_sigma).abs() < 3.0 * ses + 5e-3 * lin.var_sigma,
            "τ_n = {tau_noise}: var σ {vs} ± {ses} vs linear {}",
            lin.var_sigma
        );
        assert!(
            se / v < 0.05,
            "confidence interval too wide to test: {se} of {v}"
        );
    }
}

#[test]
fn linear_variance_of_a_pd_like_limit_matches_the_closed_form() {
    // τ → 0 with d̃ = 0 (a = 0): D(λ) = (1 + c)λ² + bλ + (k − g), a damped oscillator
    // m x″ + b x′ + κ x = q ξ with var x = q²/(2 b κ) (m = 1 + c) — the closed form
    // checks the quadrature and its tail.
    let mut p = base_at_rest();
    p.a = 0.0;
    p.tau = 1e-4;
    let (c, b, k, g) = wobble::linear::delayed_coefficients(&p).unwrap();
    assert_eq!(c, 0.0);
    let q = 0.3;
    let lin = linear_variance(&p, Disturbance::white(q)).expect("stable");
    // e^{−λτ} ≈ 1 − λτ: the effective damping is b − kτ, the mass 1 − bτ
    let (mass, damp, stiff) = (1.0 - b * p.tau, b - k * p.tau, k - g);
    let exact = q * q / (2.0 * damp * stiff);
    assert!(
        (lin.var_phi / exact - 1.0).abs() < 1e-3,
        "{} vs {exact}",
        lin.var_phi
    );
    let exact_sigma = q * q / (2.0 * damp * mass);
    assert!(
        (lin.var_sigma / exact_sigma - 1.0).abs() < 1e-3,
        "{} vs {exact_sigma}",
        lin.var_sigma
    );
}

#[test]
fn without_noise_every_model_falls_or_survives_as_the_simulation_does() {
    let t_end = 12.0;
    let mut cases = vec![(ModelKind::DelayedPd, Params::default())];
    // beyond τ_c ≈ 0.589: the oscillation grows until the fall
    let late = Params {
        tau: 0.7,
        ..Params::default()
    };
    cases.push((ModelKind::DelayedPd, late));
    for kind in [
        ModelKind::SelfBalancing,
        ModelKind::ConstantSpeed,
        ModelKind::Rigid,
        ModelKind::Pd,
    ] {
        let p = Params {
            tau: 0.0,
            ..Params::default()
        };
        cases.push((kind, p));
    }
    let mut seen_fall = false;
    for (kind, p) in cases {
        let sim = simulate(
            kind,
            &p,
            &SimOptions::default().t_end(t_end),
            HistoryKind::StraightLine,
        )
        .expect("sim");
        let mut spec = EnsembleOptions::new(kind, p, Disturbance::white(0.0));
        spec.runs = 3;
        spec.t_end = t_end;
        spec.h = 0.002;
        let e = ensemble(&spec).expect("ensemble");
        match sim.ending {
            wobble::simulate::Ending::Fell { t } => {
                seen_fall = true;
                assert_eq!(e.falls, 3, "{kind}: the simulation falls at {t}");
                for f in &e.fall_times {
                    assert!((f - t).abs() < 0.01, "{kind}: fall at {f} vs {t}");
                }
            }
            wobble::simulate::Ending::Completed => assert_eq!(e.falls, 0, "{kind}"),
            wobble::simulate::Ending::Singular { .. } => assert_eq!(e.failures, 3, "{kind}"),
            wobble::simulate::Ending::Event { .. } => panic!("{kind}: no user event was set"),
            wobble::simulate::Ending::Settled { .. } => panic!("{kind}: no settling was asked for"),
            other => panic!("{kind}: unexpected ending {other:?}"),
        }
    }
    assert!(seen_fall, "the cases must include a fall");
}

#[test]
fn same_seed_same_bytes_whatever_the_thread_count() {
    // q = 0.1 at Table E.1: about a quarter of the runs fall within 20 s
    let p = base_at_rest();
    let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.1));
    spec.runs = 64;
    spec.t_end = 20.0;
    spec.seed = 42;
    let bytes = |threads: Option<usize>| {
        let mut s = spec.clone();
        s.threads = threads;
        serde_json::to_vec(&ensemble(&s).expect("ensemble")).expect("json")
    };
    let one = bytes(Some(1));
    assert_eq!(one, bytes(Some(2)), "1 vs 2 threads");
    assert_eq!(one, bytes(Some(1)), "same seed twice");
    let e: serde_json::Value = serde_json::from_slice(&one).unwrap();
    let falls = e["falls"].as_u64().unwrap();
    assert!(
        falls > 0 && falls < 64,
        "the case should be undecided: {falls} falls"
    );
    spec.seed = 43;
    assert_ne!(one, serde_json::to_vec(&ensemble(&spec).unwrap()).unwrap());
}

#[test]
fn a_tile_of_the_map_equals_the_same_cells_of_the_whole_map() {
    let mut p = base_at_rest();
    p.tau = 0.4;
    let mut e = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.5));
    e.runs = 16;
    e.t_end = 10.0;
    let spec = FallMapOptions::new(
        e,
        SweepAxis::new("V", 1.5, 3.0, 3).unwrap(),
        SweepAxis::new("tau", 0.3, 0.5, 2).unwrap(),
    );
    let map = fall_map(&spec, &|_, _| {}).expect("map");
    assert_eq!(map.cells.len(), 6);
    let tile = fall_map_cells(&spec, 2..5).expect("tile");
    assert_eq!(tile, map.cells[2..5].to_vec());
    assert_eq!((tile[0].i, tile[0].j), (2, 0));
    assert_eq!((tile[1].i, tile[1].j), (0, 1));
    assert!(fall_map_cells(&spec, 4..9).is_err());
}

#[test]
fn wilson_interval_known_values() {
    // Wilson (1927) / Newcombe, Stat. Med. 17 (1998) 857, Table I: 5/10 → 0.2366–0.7634,
    // 0/10 → 0–0.2775, 81/263 → 0.2553–0.3662
    let w = wilson(5, 10);
    assert!(
        (w.ci_low - 0.2366).abs() < 1e-4 && (w.ci_high - 0.7634).abs() < 1e-4,
        "{w:?}"
    );
    let w = wilson(0, 10);
    assert!(
        w.ci_low == 0.0 && (w.ci_high - 0.2775).abs() < 1e-4,
        "{w:?}"
    );
    let w = wilson(81, 263);
    assert!(
        (w.ci_low - 0.2553).abs() < 1e-4 && (w.ci_high - 0.3662).abs() < 1e-4,
        "{w:?}"
    );
}

#[test]
fn bad_settings_are_one_line_errors() {
    let p = Params::default();
    let mk = |f: &dyn Fn(&mut EnsembleOptions)| {
        let mut s = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance::white(0.1));
        f(&mut s);
        ensemble(&s).expect_err("must fail").to_string()
    };
    assert!(mk(&|s| s.runs = 0).contains("runs = 0"));
    assert!(mk(&|s| s.disturbance.q = -1.0).contains("noise = -1"));
    assert!(mk(&|s| s.disturbance.tau_noise = f64::NAN).contains("noise_tau"));
    assert!(mk(&|s| s.t_end = 0.0).contains("t_end"));
    assert!(mk(&|s| s.h = 0.0).contains("dt"));
    assert!(mk(&|s| s.threads = Some(0)).contains("threads"));
    let (h, k) = grid_step(0.01, p.tau).unwrap();
    assert_eq!(k, 30);
    assert!((h - 0.0098).abs() < 1e-12);
}

/// Issue 26: when every run fails (the model cannot be evaluated before a fall or T),
/// falls/(N − failures) is 0/0: the ensemble says "undefined" instead of a NaN
/// probability; one run left to count makes it defined again.
#[test]
fn a_fall_probability_of_no_counted_run_is_undefined() {
    let mut spec = EnsembleOptions::new(
        ModelKind::DelayedPd,
        Params::default(),
        Disturbance::white(0.1),
    );
    spec.runs = 3;
    spec.t_end = 1.0;
    let failed = wobble::noise::RunSummary {
        fell_at: None,
        failed_at: Some(0.5),
        n_half: 0,
        means: [f64::NAN; 4],
        steps: 50,
    };
    let e = wobble::noise::summarize(&spec, &[failed; 3]);
    assert!(e.fall_probability.estimate.is_nan());
    let why = e.undefined().expect("undefined");
    assert!(why.starts_with("undefined: all 3 runs failed"), "{why}");
    let survived = wobble::noise::RunSummary {
        failed_at: None,
        n_half: 10,
        means: [0.0; 4],
        ..failed
    };
    let e = wobble::noise::summarize(&spec, &[failed, failed, survived]);
    assert_eq!((e.undefined(), e.fall_probability.estimate), (None, 0.0));
}

/// Issue 26: the results are estimated before any run and refused above `max_memory`;
/// an Ornstein–Uhlenbeck disturbance faster than the step (dt ≥ 2τ_n, where the explicit
/// schemes' η grows without bound) is refused.
#[test]
fn memory_and_unresolvable_disturbances_are_refused_before_the_runs() {
    let mut spec = EnsembleOptions::new(ModelKind::Pd, Params::default(), Disturbance::white(0.1));
    spec.runs = 1000;
    spec.t_end = 1.0;
    // each run's summary is held twice (as returned and as collected), plus its fall time
    let per_run = spec.result_bytes(1, 0) / 1000;
    assert!(per_run >= 2 * std::mem::size_of::<wobble::noise::RunSummary>() as u128);
    spec.max_memory = (spec.result_bytes(1, 1) - 1) as u64;
    let e = spec.validate().unwrap_err().to_string();
    assert!(
        e.starts_with("runs = 1000: storing the results of 1000 runs needs about"),
        "{e}"
    );
    spec.max_memory = spec.result_bytes(1, 1) as u64;
    spec.validate().unwrap();
    // PD skater: the step taken is dt itself, 0.01 s; τ_n = 0.005 s is dt/2
    spec.disturbance = Disturbance {
        q: 0.1,
        tau_noise: 0.005,
    };
    let e = spec.validate().unwrap_err().to_string();
    assert!(
        e.starts_with("noise_tau = 0.005: ") && e.contains("dt < 2τ_n"),
        "{e}"
    );
    spec.disturbance.tau_noise = 0.0051;
    spec.validate().unwrap();
}

/// The number written right after `prefix` in `doc` (e.g. `4.42e-3`, `1.286`), and the
/// half-width of its last printed digit: the doc's own rounding.
fn doc_number(doc: &str, prefix: &str) -> (f64, f64) {
    let at = doc
        .find(prefix)
        .unwrap_or_else(|| panic!("docs/noise.md no longer says `{prefix}`"))
        + prefix.len();
    let text: String = doc[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | '-'))
        .collect();
    let text = text.trim_end_matches(['.', '-', 'e']);
    let value: f64 = text
        .parse()
        .unwrap_or_else(|_| panic!("`{prefix}` is followed by `{text}`, no number"));
    let (mantissa, exp) = text.split_once('e').unwrap_or((text, "0"));
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let exp: i32 = exp.parse().unwrap();
    (value, 0.5 * 10f64.powi(exp - decimals))
}

/// Issue 26: docs/noise.md called 1.9 m/s "V_c" (the critical speed V_c (2.1.47b) is
/// 1.286 m/s; 1.9 m/s is where the saddle-node gain P_c (3.3.14) equals the rider's
/// P = 50 N m). Each number the doc derives from the closed forms or the linear response
/// is read from the doc and computed here, to the doc's printed digits.
#[test]
fn the_numbers_of_docs_noise_md_are_the_codes() {
    use wobble::linear::critical::{delay_crossings, tau_c, v_c, P_c};
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/noise.md"))
        .expect("docs/noise.md");
    let near = |prefix: &str, ours: f64| {
        let (theirs, half) = doc_number(&doc, prefix);
        assert!(
            (ours - theirs).abs() <= half * (1.0 + 1e-9),
            "docs/noise.md: `{prefix}{theirs}`, the code gives {ours}"
        );
    };
    let e1 = base_at_rest(); // Table E.1 (the defaults), σ(0) = 0 as `--set sigma=0`
    assert_eq!((e1.V, e1.P, e1.D, e1.tau), (2.0, 50.0, 20.0, 0.294));
    // closed forms
    near("τ < τ_c ≈ ", tau_c(&e1));
    near("V_c = ", v_c(&e1).unwrap());
    // P_c(V) = 50 N m: V² = (m g h/P − 1) s_t l/(m h tan κ), (3.3.14) solved for V
    let v50 =
        ((e1.m * e1.g * e1.h / e1.P - 1.0) * e1.s_t * e1.l / (e1.m * e1.h * e1.tan_kappa())).sqrt();
    let mut at = e1;
    at.V = v50;
    assert!((P_c(&at).unwrap() - 50.0).abs() < 1e-9);
    near("Below V ≈ ", v50);
    // V = 3 m/s: the smallest delay at which a root crosses the imaginary axis
    let mut v3 = e1;
    v3.V = 3.0;
    v3.tau = 0.0;
    assert!(wobble::linear::stability(ModelKind::DelayedPd, &v3)
        .unwrap()
        .verdict
        .is_stable());
    let first = delay_crossings(&v3)
        .unwrap()
        .iter()
        .map(|c| c.tau)
        .fold(f64::INFINITY, f64::min);
    near("linearly unstable from τ ≈ ", first);
    // the linear response (3.4.8): var φ ∝ q²
    let var = |q: f64, tau_noise: f64| {
        linear_variance(&e1, Disturbance { q, tau_noise })
            .expect("stable")
            .var_phi
    };
    near("var φ 4.44e-5 ± 0.08e-5 vs ", var(0.01, 0.0));
    near("3.61e-5 ± 0.07e-5 vs ", var(0.01, 0.25));
    near("var φ 1.778e-4 ± 0.005e-4 vs ", var(0.02, 0.0));
    near("above the linear prediction ", var(0.1, 0.0));
    // the two-delay and the window's linear response (issue 27, tests/all/noise_two_lags.rs)
    let with = |sets: &[&str]| {
        let mut p = e1;
        p.apply_overrides(sets).unwrap();
        p.validate().unwrap();
        linear_variance(&p, Disturbance::white(0.01))
            .expect("stable")
            .var_phi
    };
    near(
        "τ_D = 0.294 s: var φ 4.48e-5 ± 0.12e-5 vs ",
        with(&["tau_P=0.2"]),
    );
    near(
        "τ_D = 0.25 s: 5.55e-5 ± 0.11e-5 vs ",
        with(&["tau_P=0.35", "tau_D=0.25"]),
    );
    near(
        "window 0.2 s: 4.15e-5 ± 0.07e-5 vs ",
        with(&["kernel=window", "window=0.2"]),
    );
}
