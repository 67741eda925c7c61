//! Energy (2.2.13)–(2.2.17) and the conserved quantity (2.2.18), against first principles.

use crate::common;

use common::*;
use rand::Rng;
use wobble::model::{ConstantSpeed, EquationsOfMotion, SelfBalancing};
use wobble::{energy, mechanics, Params};

/// E_k of (2.2.14), corrected, equals ½ m |v_C|² / (m h²) from the first-principles velocity.
#[test]
fn kinetic_energy_matches_first_principles() {
    let mut r = rng(21);
    for _ in 0..1000 {
        let p = random_params(&mut r);
        let x = [
            r.gen_range(-10.0..10.0),
            r.gen_range(-4.0..4.0),
            r.gen_range(-1.5..1.5),
            0.0,
            0.0,
            r.gen_range(-3.0..3.0),
        ];
        let ek_fp = mechanics::self_balancing_kinetic_energy(&p, &x) / (p.m * p.h * p.h);
        let mut zero = p;
        zero.g = 1e-300; // remove E_g
        zero.s_t = 0.0; // remove E_st
        let ek = energy::total_energy(&zero, x[0], x[1], x[2]);
        assert!(rel(ek, ek_fp) < 1e-12, "{ek} vs {ek_fp}");
    }
}

/// dE_t/dt = 0 along the self-balancing equations (2.1.38), for both spring laws:
/// central differences of E_t along the vector field, step 1e-5 (error O(1e-10)).
#[test]
fn total_energy_is_conserved_by_the_self_balancing_model() {
    let mut r = rng(22);
    for _ in 0..500 {
        let p = random_params(&mut r);
        let m = SelfBalancing::new(&p);
        let x = [
            r.gen_range(-10.0..10.0),
            r.gen_range(-4.0..4.0),
            r.gen_range(-1.4..1.4),
            0.0,
            0.0,
            0.0,
        ];
        if m.b(x[2]) < 1e-2 {
            continue;
        }
        let mut f = [0.0; 6];
        m.rhs(0.0, &x, None, &mut f).unwrap();
        let e =
            |s: f64| energy::total_energy(&p, x[0] + s * f[0], x[1] + s * f[1], x[2] + s * f[2]);
        let h = 1e-5;
        let de = (e(h) - e(-h)) / (2.0 * h);
        let scale = f.iter().take(3).map(|v| v.abs()).sum::<f64>() * (1.0 + e(0.0).abs());
        assert!(
            de.abs() < 1e-7 * scale.max(1.0),
            "dE/dt = {de}, scale {scale}"
        );
    }
}

/// dc₂/dt = −α_V θ_a cos²φ σ² along (2.2.9) (ERRATA.md), hence conserved when a = 0.
#[test]
fn c2_rate_along_constant_speed_model() {
    let mut r = rng(23);
    for i in 0..500 {
        let mut p = random_params(&mut r);
        if i % 2 == 0 {
            p.a = 0.0;
        }
        let m = ConstantSpeed::new(&p);
        let x = random_state5(&mut r);
        let mut f = [0.0; 5];
        m.rhs(0.0, &x, None, &mut f).unwrap();
        let c = |s: f64| energy::conserved_c2(&p, x[0] + s * f[0], x[1] + s * f[1]);
        let h = 1e-5;
        let dc = (c(h) - c(-h)) / (2.0 * h);
        let expected = energy::conserved_c2_rate(&p, x[0], x[1]);
        let scale = (f[0].abs() + f[1].abs()) * (1.0 + c(0.0).abs());
        assert!(
            (dc - expected).abs() < 1e-7 * scale.max(1.0),
            "{dc} vs {expected}"
        );
        if p.a == 0.0 {
            assert_eq!(expected, 0.0);
        }
    }
}

/// The constant-speed board's total energy (2.2.17) is not conserved when a ≠ 0 (§2.2.3).
#[test]
fn constant_speed_energy_is_not_conserved() {
    let p = Params::default();
    let m = ConstantSpeed::new(&p);
    let x = [0.5, 0.3, 0.0, 0.0, 0.0];
    let mut f = [0.0; 5];
    m.rhs(0.0, &x, None, &mut f).unwrap();
    let e = |s: f64| energy::total_energy(&p, p.V / p.h, x[0] + s * f[0], x[1] + s * f[1]);
    let de = (e(1e-5) - e(-1e-5)) / 2e-5;
    assert!(de.abs() > 1e-3, "dE/dt = {de}");
}
