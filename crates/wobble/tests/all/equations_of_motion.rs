//! Every closed-form right-hand side of `wobble::model` against the first-principles
//! Appell–Gibbs derivation of `wobble::mechanics`, which uses only the kinematics
//! (2.1.8)–(2.1.10), the constraint matrices (2.1.21)/(2.2.2)/(3.1.1) and the virtual
//! power (2.1.29)/(3.1.7). Agreement to 1e-10 relative at ≥ 1000 random states and
//! parameter sets per model confirms the closed forms, with the errata of ERRATA.md.

use crate::common;

use common::*;
use rand::Rng;
use std::sync::Arc;
use wobble::mechanics::{self, Control};
use wobble::model::{Controlled, EquationsOfMotion, Lag, TorqueSource};
use wobble::{model, Params};

const N: usize = 1500;
const TOL: f64 = 1e-10;

fn worst(label: &str, errs: &[f64]) {
    let max = errs.iter().cloned().fold(0.0, f64::max);
    assert!(
        max < TOL,
        "{label}: worst relative difference {max:e} ≥ {TOL:e}"
    );
}

#[test]
fn self_balancing_matches_appell_gibbs() {
    let mut r = rng(1);
    let mut errs = Vec::new();
    for _ in 0..N {
        let p = random_params(&mut r);
        let x = [
            r.gen_range(-12.0..12.0),
            r.gen_range(-5.0..5.0),
            r.gen_range(-1.5..1.5),
            r.gen_range(-10.0..10.0),
            r.gen_range(-10.0..10.0),
            r.gen_range(-3.2..3.2),
        ];
        let m = model::SelfBalancing::new(&p);
        if m.b(x[2]) < 1e-3 {
            continue; // (2.1.37b) nearly singular: both sides lose digits alike
        }
        let mut dx = [0.0; 6];
        m.rhs(0.0, &x, None, &mut dx).unwrap();
        let fp = mechanics::self_balancing_rhs(&p, &x);
        // scale: the size of the terms that make up σ̇ and ρ̃̇
        let g = wobble::Groups::new(&p);
        let scale = 1.0
            + g.alpha_g.powi(2)
            + g.alpha_st.powi(2) * x[2].cosh()
            + x[0].powi(2) * g.theta_h * (1.0 + g.theta_h)
            + x[1].powi(2);
        for i in 0..6 {
            errs.push((dx[i] - fp[i]).abs() / scale.max(fp[i].abs()));
        }
    }
    assert!(errs.len() >= 6 * 1000, "too few non-singular samples");
    worst("self-balancing (2.1.38)", &errs);
}

#[test]
fn constant_speed_matches_appell_gibbs() {
    let mut r = rng(2);
    let mut errs = Vec::new();
    for _ in 0..N {
        let p = random_params(&mut r);
        let x = random_state5(&mut r);
        let m = model::ConstantSpeed::new(&p);
        let mut dx = [0.0; 5];
        m.rhs(0.0, &x, None, &mut dx).unwrap();
        let fp = mechanics::constant_speed_rhs(&p, &x);
        for i in 0..5 {
            errs.push(rel(dx[i], fp[i]));
        }
    }
    worst("constant-speed (2.2.9)", &errs);
}

fn check_controller(seed: u64, controller: TorqueSource, label: &str) {
    let mut r = rng(seed);
    let mut errs = Vec::new();
    let mut skipped = 0;
    for _ in 0..N {
        let p = random_params(&mut r);
        let x = random_state5(&mut r);
        let lag_x = random_state5(&mut r);
        let lag_dx = [r.gen_range(-20.0..20.0), lag_x[0], 0.0, 0.0, 0.0];
        let m = Controlled::new(&p, controller.clone()).unwrap();
        if matches!(controller, TorqueSource::Pd) && m.pd_b(x[1], x[0]).abs() < 1e-3 {
            skipped += 1;
            continue;
        }
        let lag = Lag {
            x: &lag_x,
            dx: &lag_dx,
        };
        let mut dx = [0.0; 5];
        m.rhs(0.3, &x, Some(lag), &mut dx).unwrap();
        let control = match &controller {
            TorqueSource::Rigid => Control::Rigid,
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
            other => panic!("no Appell–Gibbs counterpart written for {other:?}"),
        };
        let fp = mechanics::controlled_rhs(&p, control, &x);
        for i in 0..5 {
            errs.push(rel(dx[i], fp[i]));
        }
    }
    assert!(skipped < N / 10, "{label}: {skipped} near-singular samples");
    worst(label, &errs);
}

#[test]
fn rigid_matches_appell_gibbs() {
    check_controller(3, TorqueSource::Rigid, "rigid (3.1.18) with (3.2.2)");
}

#[test]
fn pd_matches_appell_gibbs() {
    check_controller(4, TorqueSource::Pd, "pd (3.3.5)-(3.3.7)");
}

#[test]
fn delayed_pd_matches_appell_gibbs() {
    check_controller(5, TorqueSource::DelayedPd, "delayed-pd (3.4.3)");
}

#[test]
fn prescribed_torque_matches_appell_gibbs() {
    let f: model::TorqueFn = Arc::new(|t: f64| (40.0 * (3.0 * t).sin(), 120.0 * (3.0 * t).cos()));
    check_controller(
        6,
        TorqueSource::Prescribed(f),
        "controlled (3.1.18), prescribed M_c(t)",
    );
}

/// §3.2: the rigid connection must reproduce (2.2.9) exactly (to rounding).
#[test]
fn rigid_control_reproduces_constant_speed() {
    let mut r = rng(7);
    for _ in 0..N {
        let p = random_params(&mut r);
        let x = random_state5(&mut r);
        let rigid = Controlled::new(&p, TorqueSource::Rigid).unwrap();
        let free = model::ConstantSpeed::new(&p);
        let (mut a, mut b) = ([0.0; 5], [0.0; 5]);
        rigid.rhs(0.0, &x, None, &mut a).unwrap();
        free.rhs(0.0, &x, None, &mut b).unwrap();
        for i in 0..5 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-13 * b[i].abs().max(1.0),
                "component {i}: rigid {} vs constant-speed {}",
                a[i],
                b[i]
            );
        }
    }
}

/// The massless board: the Appell equation of ν is 0 = Π_ν = M_c − s_t S(β) (3.1.10),
/// (3.1.11), and a_C does not depend on ν̇.
#[test]
fn massless_board_torque_balance() {
    let mut r = rng(8);
    for _ in 0..200 {
        let p = random_params(&mut r);
        let beta = r.gen_range(-1.0..1.0);
        let q = [
            0.3,
            -0.2,
            r.gen_range(-3.0..3.0),
            r.gen_range(-1.4..1.4),
            beta,
        ];
        let m_c = r.gen_range(-300.0..300.0);
        let (_, pi_nu, m_nu) = mechanics::controlled_sigma_dot(&p, &q, 0.4, -0.7, m_c);
        let expected = m_c - p.s_t * p.spring.torque(beta);
        assert!((pi_nu - expected).abs() < 1e-9 * (1.0 + expected.abs()));
        assert!(m_nu < 1e-12, "∂a_C/∂ν̇ = {m_nu}");
    }
}

/// (2.1.26): the closed-form generalised velocities solve the constraints (2.1.21) with
/// the pseudo-velocity definitions (2.1.23).
#[test]
fn generalised_velocities_solve_the_constraints() {
    let mut r = rng(9);
    for _ in 0..500 {
        let p = random_params(&mut r);
        let (psi, phi, rho): (f64, f64, f64) = (
            r.gen_range(-3.0..3.0),
            r.gen_range(-1.5..1.5),
            r.gen_range(-8.0..8.0),
        );
        let tk = p.tan_kappa();
        let qd = [
            (psi.cos() + p.a / p.l * phi.sin() * psi.sin() * tk) * rho,
            (psi.sin() - p.a / p.l * phi.sin() * psi.cos() * tk) * rho,
            -phi.sin() * tk / p.l * rho,
            0.37,
        ];
        let (a, a0) = mechanics::constraint_matrix(
            mechanics::Variant::SelfBalancing,
            &p,
            &[0.0, 0.0, psi, phi],
        );
        for row in 0..2 {
            let res: f64 = (0..4).map(|j| a[row * 4 + j] * qd[j]).sum::<f64>() + a0[row];
            assert!(
                res.abs() < 1e-12 * (1.0 + rho.abs()),
                "row {row}: residual {res}"
            );
        }
        assert!((qd[0] * psi.cos() + qd[1] * psi.sin() - rho).abs() < 1e-12 * (1.0 + rho.abs()));
    }
}

/// The truck constraints (2.1.18), (2.1.19) say that the wheel centres F and R move along
/// headings ψ − δ and ψ + δ with tan δ = sin φ tan κ (2.1.6), (2.1.17): check that the rows of
/// (2.1.21) annihilate exactly those velocity fields.
#[test]
fn truck_constraints_follow_from_the_steering_angle() {
    let mut r = rng(10);
    for _ in 0..500 {
        let p = random_params(&mut r);
        let (psi, phi): (f64, f64) = (r.gen_range(-3.0..3.0), r.gen_range(-1.5..1.5));
        let (psi_dot, speed): (f64, f64) = (r.gen_range(-2.0..2.0), r.gen_range(-5.0..5.0));
        let delta = (phi.sin() * p.tan_kappa()).atan();
        let (a, _) = mechanics::constraint_matrix(
            mechanics::Variant::SelfBalancing,
            &p,
            &[0.0, 0.0, psi, phi],
        );
        // front: v_F = v_S + ψ̇ e_z × (l − a) e_x must be parallel to (cos(ψ−δ), sin(ψ−δ));
        // pick v_F along that heading and recover v_S.
        let lf = p.l - p.a;
        let vf = [speed * (psi - delta).cos(), speed * (psi - delta).sin()];
        let vs = [
            vf[0] + psi_dot * lf * psi.sin(),
            vf[1] - psi_dot * lf * psi.cos(),
        ];
        let res = a[0] * vs[0] + a[1] * vs[1] + a[2] * psi_dot;
        assert!(
            res.abs() < 1e-10 * (1.0 + speed.abs()),
            "front residual {res}"
        );
        // rear: v_R = v_S − ψ̇ e_z × (l + a) e_x along (cos(ψ+δ), sin(ψ+δ))
        let lr = p.l + p.a;
        let vr = [speed * (psi + delta).cos(), speed * (psi + delta).sin()];
        let vs = [
            vr[0] - psi_dot * lr * psi.sin(),
            vr[1] + psi_dot * lr * psi.cos(),
        ];
        let res = a[4] * vs[0] + a[5] * vs[1] + a[6] * psi_dot;
        assert!(
            res.abs() < 1e-10 * (1.0 + speed.abs()),
            "rear residual {res}"
        );
    }
}

/// v_C as the exact derivative of r_C (2.1.10) equals the rigid-body formula (2.1.9) and
/// the printed expansion (2.1.11).
#[test]
fn velocity_of_c_three_ways() {
    let mut r = rng(11);
    for _ in 0..500 {
        let p = random_params(&mut r);
        let q = [0.0, 0.0, r.gen_range(-3.0..3.0), r.gen_range(-1.5..1.5)];
        let qd = [
            r.gen_range(-5.0..5.0),
            r.gen_range(-5.0..5.0),
            r.gen_range(-2.0..2.0),
            r.gen_range(-3.0..3.0),
        ];
        let a = mechanics::velocity_c_dual(&p, &q, &qd);
        let b = mechanics::velocity_c_rigid_body(&p, &q, &qd);
        let (psi, phi, h) = (q[2], q[3], p.h);
        let c = [
            qd[0] + h * qd[3] * phi.cos() * psi.sin() + h * qd[2] * phi.sin() * psi.cos(),
            qd[1] - h * qd[3] * phi.cos() * psi.cos() + h * qd[2] * phi.sin() * psi.sin(),
            -h * qd[3] * phi.sin(),
        ];
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 1e-12 * (1.0 + b[i].abs()));
            assert!((a[i] - c[i]).abs() < 1e-12 * (1.0 + c[i].abs()));
        }
    }
}

/// The printed forms that ERRATA.md lists as wrong really disagree with the derivation,
/// so the corrected forms in `wobble::model` are not a coincidence of the test set-up.
#[test]
fn printed_errata_disagree_with_the_derivation() {
    let p = Params {
        a: 0.1,
        V: 3.0,
        ..Params::default()
    };
    let g = wobble::Groups::new(&p);
    let (th, ta) = (g.theta_h, g.theta_a);
    let x = [3.0 / p.h, 0.4, 0.6, 0.0, 0.0, 0.2];
    let fp = mechanics::self_balancing_rhs(&p, &x);
    let (rho, sigma, phi) = (x[0], x[1], x[2]);
    let s = phi.sin();
    let sin2 = (2.0 * phi).sin();
    let b = ta * ta * s.powi(4) + (th * s * s - 1.0).powi(2);
    // (2.1.37a) as printed, with 3θ_h(1 − θ_h sin φ)
    let a_rho_printed = 0.5 * ta * sin2 * (g.alpha_st.powi(2) * phi.sinh() - g.alpha_g.powi(2) * s)
        - 0.25 * ta * th * (th * s * s - 1.0) * rho * rho * sin2 * sin2
        + 0.5 * (3.0 * th * (1.0 - th * s) - ta * ta * s * s) * rho * sigma * sin2
        + ta * sigma * sigma * s * s;
    assert!(
        rel(a_rho_printed / b, fp[0]) > 1e-3,
        "printed (2.1.37a) should be wrong"
    );
    // (2.2.9d) as printed, Ẏ = α_V(…) without the factor h
    let pc = mechanics::constant_speed_rhs(&p, &[0.4, 0.6, 0.0, 0.0, 0.2]);
    let y_printed = g.alpha_V * (0.2f64.sin() - ta * 0.6f64.sin() * 0.2f64.cos());
    assert!(
        rel(y_printed, pc[3]) > 1e-3,
        "printed (2.2.9d) should be wrong"
    );
    assert!(rel(p.h * y_printed, pc[3]) < 1e-12, "corrected (2.2.9d)");
}

/// The PD model reports its singular implicit equation (B = 0 in (3.3.6)) as an error.
#[test]
fn pd_singularity_is_an_error_not_nan() {
    // B(0, 0) = 1 + d̃ = 0 with d̃ = α_V θ_a d = −1
    let mut p = Params::default();
    let g = wobble::Groups::new(&p);
    p.D = -p.s_t / (g.alpha_V * g.theta_a);
    let m = Controlled::new(&p, TorqueSource::Pd).unwrap();
    let mut dx = [0.0; 5];
    let err = m
        .rhs(0.0, &[0.0, 0.0, 0.0, 0.0, 0.0], None, &mut dx)
        .unwrap_err();
    assert!(
        matches!(err, wobble::ModelError::SingularPd { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("singular"));
}
