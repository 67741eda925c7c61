//! Truck damping c_t (issue 16 item 1): the damped board's balance M_c = s_t S(β) + c_t β̇
//! — its parameter and validation, its equations against the first-principles
//! Appell–Gibbs derivation, its (σ, φ, β) linearisation and characteristic function, the
//! root count of the matrix DDE, the verdict against simulation, and the limit c_t → 0.

use crate::common;

use common::*;
use num_complex::Complex64;
use rand::Rng;
use std::sync::Arc;
use wobble::linear::{self, jacobian, Verdict};
use wobble::mechanics::{self, Control};
use wobble::model::{Controlled, EquationsOfMotion, Lag, TorqueSource};
use wobble::simulate::SimProblem;
use wobble::{model, ModelKind, Params};
use wobble_spectrum::{
    count_unstable, count_unstable_matrix, rightmost_root, NeutralDde, RootCount,
};

fn damped(c_t: f64) -> Params {
    Params {
        c_t,
        ..Params::default()
    }
}

/// c_t is a parameter like the others: TOML key, `--set`, the one metadata table;
/// negative or non-finite values and boards without a board balance are refused by name.
#[test]
fn c_t_is_a_validated_parameter() {
    let mut p = Params::default();
    assert_eq!(p.c_t, 0.0, "the default is the thesis's undamped board");
    p.apply_override("c_t=2").unwrap();
    assert_eq!(p.get("c_t"), Some(2.0));
    p.apply_toml("c_t = 0.5\n[initial]\nbeta = 0.01\n").unwrap();
    assert_eq!((p.c_t, p.initial.beta), (0.5, Some(0.01)));
    assert_eq!(wobble::params::param_info("c_t").unwrap().unit, "N m s");
    let back = {
        let mut q = Params::default();
        q.apply_toml(&p.to_toml()).unwrap();
        q
    };
    assert_eq!(back, p, "to_toml round-trips c_t and initial.beta");
    for bad in ["c_t=-1", "c_t=nan", "c_t=inf"] {
        let mut q = Params::default();
        q.apply_override(bad).unwrap();
        let e = q.validate().unwrap_err().to_string();
        assert!(e.starts_with("c_t = "), "{bad}: {e}");
    }
    let p = damped(2.0);
    for kind in [ModelKind::SelfBalancing, ModelKind::ConstantSpeed] {
        let e = linear::stability(kind, &p).unwrap_err().to_string();
        assert!(e.contains("c_t") && e.contains("no torque balance"), "{e}");
        assert!(kind.build(&p).is_err());
        assert!(SimProblem::new(kind, &p).t_end(1.0).solve().is_err());
    }
    for kind in [ModelKind::Rigid, ModelKind::Pd, ModelKind::DelayedPd] {
        assert!(linear::stability(kind, &p).is_ok(), "{kind}");
    }
}

/// The damped controlled board's closed form (model::Controlled with c_t > 0) against the
/// Appell–Gibbs derivation with the damper's torque c_t β̇ in the virtual power
/// (mechanics::controlled_damped_rhs): 1e-10 relative at 1000 random states and
/// parameter sets per controller, as for the undamped models (equations_of_motion.rs).
#[test]
fn damped_equations_match_appell_gibbs() {
    let f: model::TorqueFn = Arc::new(|t: f64| (40.0 * (3.0 * t).sin(), 120.0 * (3.0 * t).cos()));
    for (seed, controller) in [
        (11, TorqueSource::Pd),
        (12, TorqueSource::DelayedPd),
        (13, TorqueSource::Prescribed(f)),
    ] {
        let mut r = rng(seed);
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let mut p = random_params(&mut r);
            p.c_t = 10f64.powf(r.gen_range(-2.0..1.5));
            let s5 = random_state5(&mut r);
            let x = [s5[0], s5[1], s5[2], s5[3], s5[4], r.gen_range(-1.2..1.2)];
            let lag_x = [
                r.gen_range(-5.0..5.0),
                r.gen_range(-1.5..1.5),
                0.0,
                0.0,
                0.0,
                0.0,
            ];
            let lag_dx = [r.gen_range(-20.0..20.0), lag_x[0], 0.0, 0.0, 0.0, 0.0];
            let m = Controlled::new(&p, controller.clone()).unwrap();
            assert_eq!(m.dim(), 6);
            let mut dx = [0.0; 6];
            let lag = Lag {
                x: &lag_x,
                dx: &lag_dx,
            };
            m.rhs(0.3, &x, Some(lag), &mut dx).unwrap();
            let control = match &controller {
                TorqueSource::Pd => Control::Pd,
                TorqueSource::DelayedPd => Control::DelayedPd {
                    sigma_lag: lag_x[0],
                    phi_lag: lag_x[1],
                    sigma_dot_lag: lag_dx[0],
                },
                TorqueSource::Prescribed(f) => {
                    let (m_c, m_c_dot) = f(0.3);
                    Control::Prescribed { m_c, m_c_dot }
                }
                other => panic!("no damped Appell–Gibbs counterpart for {other:?}"),
            };
            let fp = mechanics::controlled_damped_rhs(&p, control, &x);
            // scale: β̇ is of size |m_c − S(β)|/ε, σ̇ inherits it through α_V θ_a
            let scale = 1.0 + fp[5].abs();
            for i in 0..6 {
                worst = worst.max((dx[i] - fp[i]).abs() / scale.max(fp[i].abs()));
            }
        }
        assert!(
            worst < 1e-10,
            "{controller:?}: worst relative difference {worst:e}"
        );
    }
    // the rigid connection on damped trucks: β = φ, five states, M_c = s_t S(φ) + c_t φ̇
    let mut r = rng(14);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let mut p = random_params(&mut r);
        p.c_t = 10f64.powf(r.gen_range(-2.0..1.5));
        let x = random_state5(&mut r);
        let m = Controlled::new(&p, TorqueSource::Rigid).unwrap();
        assert_eq!(m.dim(), 5);
        let mut dx = [0.0; 5];
        m.rhs(0.0, &x, None, &mut dx).unwrap();
        let fp = mechanics::controlled_rhs(&p, Control::Rigid, &x);
        for i in 0..5 {
            worst = worst.max(rel(dx[i], fp[i]));
        }
    }
    assert!(
        worst < 1e-10,
        "rigid, damped: worst relative difference {worst:e}"
    );
}

/// The (σ, φ, β) linearisation: the numerical linearisation of the damped delayed model
/// equals J, T₀ (and T₁ = 0: retarded) of linearisation_delayed_pd_damped; ε det Δ(λ) of
/// that 3×3 matrix DDE equals the closed-form P + Q e^{−λτ} (damped_quasi_polynomial).
#[test]
fn damped_linearisation_and_characteristic_function() {
    let mut r = rng(21);
    for _ in 0..50 {
        let mut p = random_params(&mut r);
        p.c_t = 10f64.powf(r.gen_range(-1.5..1.0));
        p.tau = r.gen_range(0.05..0.8);
        let m = Controlled::new(&p, TorqueSource::DelayedPd).unwrap();
        let (a, b, c) = jacobian::linearise(&m, &p).unwrap();
        let l = jacobian::linearisation_delayed_pd_damped(&p).unwrap();
        let scale = 1.0 + l.j.max_abs().max(l.t0.max_abs());
        assert!(a.max_diff(&l.j) < 1e-6 * scale, "J");
        assert!(b.max_diff(&l.t0) < 1e-6 * scale, "T0");
        assert!(c.max_abs() == 0.0, "retarded: no x′(t − τ)");
        let dde = linear_dde(&l);
        let d = linear::damped_quasi_polynomial(&p).unwrap();
        let eps = p.c_t / p.s_t;
        for lam in [
            Complex64::new(0.3, 1.7),
            Complex64::new(-1.0, 4.0),
            Complex64::new(2.0, 0.0),
        ] {
            let lhs = dde.characteristic_function(lam) * eps;
            let rhs = d.eval(lam);
            assert!(
                (lhs - rhs).norm() <= 1e-9 * (1.0 + rhs.norm() + d.scale(lam)),
                "ε det Δ = {lhs} vs D = {rhs}"
            );
        }
    }
}

fn linear_dde(l: &jacobian::DelayedLinearisation) -> NeutralDde {
    let n = l.j.n;
    let mat = |m: &jacobian::Matrix| faer::Mat::from_fn(n, n, |i, j| m.at(i, j));
    NeutralDde::new(mat(&l.j), mat(&l.t0), mat(&l.t1), l.tau).unwrap()
}

/// The independent count of the matrix DDE (argument principle on det Δ(iω), no scalar
/// reduction) agrees with the scalar closed-form count and with the sign of the certified
/// rightmost root, over a grid of gains and damping where both verdicts occur.
#[test]
fn matrix_count_agrees_with_scalar_count_and_rightmost_root() {
    let (mut stable, mut unstable) = (0, 0);
    for &c_t in &[0.05, 0.5, 2.0, 10.0] {
        for &pp in &[20.0, 50.0, 60.0, 120.0, 300.0] {
            for &dd in &[5.0, 20.0, 40.0] {
                let mut p = damped(c_t);
                p.P = pp;
                p.D = dd;
                let l = jacobian::linearisation_delayed_pd_damped(&p).unwrap();
                let m = count_unstable_matrix(&linear_dde(&l)).unwrap();
                let d = linear::damped_quasi_polynomial(&p).unwrap();
                let s = count_unstable(&d).unwrap();
                assert_eq!(m, s, "c_t {c_t}, P {pp}, D {dd}");
                let root = match rightmost_root(&d, None) {
                    Ok(r) => r.root.unwrap().value,
                    Err(e) => panic!("c_t {c_t}, P {pp}, D {dd}: {e} count {s:?}"),
                };
                match s {
                    RootCount::Exact(0) => {
                        assert!(root.re < 0.0);
                        stable += 1;
                    }
                    RootCount::Exact(_) => {
                        assert!(root.re > 0.0);
                        unstable += 1;
                    }
                    RootCount::Marginal { .. } => panic!("no grid point is on the boundary"),
                }
            }
        }
    }
    assert!(
        stable >= 3 && unstable >= 5,
        "{stable} stable, {unstable} unstable"
    );
}

/// `stability` of the damped delayed skater: verdict, rightmost roots, count; and the
/// verdict against simulation — the growth rate of |φ| over a 24 s run matches the
/// rightmost root's real part (the linear prediction) at the stable E.1 gains and at the
/// first of a few higher gains where the damped skater wobbles mildly (0 < Re λ < 0.4).
#[test]
fn damped_verdict_agrees_with_simulation() {
    let mild = [55.0, 60.0, 65.0, 70.0, 80.0, 100.0]
        .into_iter()
        .find(|&pp| {
            let mut p = damped(2.0);
            p.P = pp;
            let re = linear::stability(ModelKind::DelayedPd, &p)
                .unwrap()
                .rightmost_roots[0]
                .re;
            re > 0.05 && re < 0.4
        })
        .expect("a mildly unstable gain");
    let mut signs = Vec::new();
    for (pp, dd) in [(50.0, 20.0), (mild, 20.0)] {
        let mut p = damped(2.0);
        p.P = pp;
        p.D = dd;
        p.initial.sigma = 0.001; // small: the linear regime
        let s = linear::stability(ModelKind::DelayedPd, &p).unwrap();
        let re = s.rightmost_roots[0].re;
        assert_eq!(s.verdict.is_stable(), re < 0.0);
        assert_eq!(s.unstable_root_count == Some(0), re < 0.0);
        let sim = SimProblem::new(ModelKind::DelayedPd, &p)
            .t_end(24.0)
            .stop_at_fall(false)
            .solve()
            .unwrap();
        assert_eq!(sim.state_names().last(), Some(&"beta"));
        let peak = |t0: f64, t1: f64| -> f64 {
            (0..=400)
                .map(|k| sim.state(t0 + (t1 - t0) * k as f64 / 400.0).unwrap()[1].abs())
                .fold(0.0, f64::max)
        };
        let rate = (peak(16.0, 24.0) / peak(8.0, 16.0)).ln() / 8.0;
        assert!(
            (rate - re).abs() < 0.02 + 0.1 * re.abs(),
            "P {pp}, D {dd}: simulated growth {rate} vs Re λ {re}"
        );
        signs.push(re < 0.0);
    }
    assert_eq!(signs, [true, false], "one stable and one unstable point");
}

/// c_t → 0: the damped skater's rightmost root tends to the neutral (undamped) one,
/// linearly in ε = c_t/s_t (a regular perturbation of the finite roots); the measured order
/// from c_t = 0.04 → 0.01 N m s lies in [0.9, 1.1].
#[test]
fn roots_converge_to_the_neutral_model_as_c_t_vanishes() {
    let p0 = Params::default();
    let neutral = linear::stability(ModelKind::DelayedPd, &p0)
        .unwrap()
        .rightmost_roots[0];
    let err = |c_t: f64| {
        let d = linear::damped_quasi_polynomial(&damped(c_t)).unwrap();
        let z = rightmost_root(&d, Some(neutral))
            .unwrap()
            .root
            .unwrap()
            .value;
        let z = if z.im * neutral.im < 0.0 { z.conj() } else { z };
        (z - neutral).norm()
    };
    let (e1, e2, e3) = (err(0.04), err(0.02), err(0.01));
    let order = (e2 / e3).ln() / 2f64.ln();
    assert!(e3 < 1e-2 && e3 < e2 && e2 < e1, "{e1} {e2} {e3}");
    assert!((0.9..=1.1).contains(&order), "order {order}");
}

/// c_t = 0 is the thesis: the same verdict and roots as without the key at all, and the
/// damped model's state is five-dimensional there.
#[test]
fn zero_damping_is_the_undamped_model() {
    let p = damped(0.0);
    let a = linear::stability(ModelKind::DelayedPd, &p).unwrap();
    let b = linear::stability(ModelKind::DelayedPd, &Params::default()).unwrap();
    assert_eq!(a, b);
    assert_eq!(ModelKind::DelayedPd.state_names_at(&p).len(), 5);
    assert_eq!(a.verdict, Verdict::AsymptoticallyStable);
}

/// Small c_t is stiff (β relaxes at s_t/c_t = 10⁴ 1/s at c_t = 0.01 N m s): the default
/// `Method::Auto` picks the implicit Radau5 from the model's stiffness estimate and the run
/// stays cheap (accepted steps within 5× of the undamped run's); an explicit method at
/// the same c_t is estimated up front by the run-length guard, ≥ span·(s_t/c_t)/7 steps.
#[test]
fn small_damping_is_stiff_and_auto_picks_the_implicit_method() {
    use wobble::model::EquationsOfMotion as _;
    let p = damped(0.01);
    let model = ModelKind::DelayedPd.build(&p).unwrap();
    assert_eq!(model.stiffness_rate(), 1e4);
    let und = SimProblem::new(ModelKind::DelayedPd, &Params::default())
        .t_end(5.0)
        .solve()
        .unwrap();
    let sim = SimProblem::new(ModelKind::DelayedPd, &p)
        .t_end(5.0)
        .solve()
        .unwrap();
    assert_eq!(sim.solution.method(), wobble_ode::Method::Radau5);
    let (a, b) = (sim.stats().accepted, und.stats().accepted);
    assert!(a <= 5 * b, "damped {a} vs undamped {b} steps");
    let (steps, why) = SimProblem::new(ModelKind::DelayedPd, &p)
        .t_end(5.0)
        .method(wobble_ode::Method::Dop853)
        .min_steps();
    assert!(steps >= 5.0 * 1e4 / 7.0 * 0.999, "{steps}: {why}");
}
