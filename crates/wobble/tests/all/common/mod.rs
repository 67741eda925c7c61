//! Shared helpers for the integration tests: random parameter sets and states.
#![allow(dead_code)]

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use wobble::{Params, SpringLaw};

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// A random valid parameter set, far wider than any thesis case.
pub fn random_params(r: &mut StdRng) -> Params {
    let l = r.gen_range(0.1..0.6);
    Params {
        h: r.gen_range(0.3..1.5),
        m: r.gen_range(20.0..150.0),
        g: r.gen_range(1.0..25.0),
        l,
        kappa_deg: r.gen_range(5.0..85.0),
        a: r.gen_range(-l..l),
        s_t: r.gen_range(1.0..800.0),
        V: r.gen_range(-10.0..10.0),
        P: r.gen_range(-1000.0..1000.0),
        D: r.gen_range(-300.0..300.0),
        tau: r.gen_range(0.0..1.0),
        spring: if r.gen_bool(0.5) {
            SpringLaw::Sinh
        } else {
            SpringLaw::Linear
        },
        ..Params::default()
    }
}

/// A random state (σ, φ, X, Y, ψ) of the constant-speed and controlled models.
pub fn random_state5(r: &mut StdRng) -> [f64; 5] {
    [
        r.gen_range(-5.0..5.0),
        r.gen_range(-1.5..1.5),
        r.gen_range(-10.0..10.0),
        r.gen_range(-10.0..10.0),
        r.gen_range(-std::f64::consts::PI..std::f64::consts::PI),
    ]
}

/// Relative difference with a floor of 1 on the scale.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

/// The growth rate of |φ| a run shows between t = 5 s and t_end − 1 − window: ln of the
/// ratio of the peaks of |φ| over one window at each end, over their distance, where the
/// window is one period 2π/ω of the rightmost root (|φ| peaks twice in it) or, for a real
/// root (ω ≈ 0), the value itself. Compared with Re λ₁ by the tests that check a
/// stability verdict against simulation (separate delays, user laws).
pub fn growth_rate(sim: &wobble::simulate::Simulation, omega: f64, t_end: f64) -> f64 {
    let window = if omega > 1e-9 {
        2.0 * std::f64::consts::PI / omega
    } else {
        0.0
    };
    let smp = sim.sample(12001).unwrap();
    let peak = |a: f64| {
        smp.t
            .iter()
            .zip(&smp.phi)
            .filter(|(t, _)| **t >= a - 1e-3 && **t <= a + window + 1e-3)
            .map(|(_, f)| f.abs())
            .fold(0.0, f64::max)
    };
    let (a1, a2) = (5.0, t_end - 1.0 - window);
    (peak(a2) / peak(a1)).ln() / (a2 - a1)
}

/// The observed order of errors `errs` at steps `hs`: the least-squares slope of ln e over
/// ln h.
pub fn loglog_slope(hs: &[f64], errs: &[f64]) -> f64 {
    let n = hs.len() as f64;
    let lx: Vec<f64> = hs.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = errs.iter().map(|v| v.ln()).collect();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    lx.iter()
        .zip(&ly)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / lx.iter().map(|a| (a - mx).powi(2)).sum::<f64>()
}

/// A small design search (21² lattice, 3 seeds, a 40² area count) for the tests that
/// compare two designs made the same way.
pub fn quick_search() -> wobble::design::SearchOptions {
    let mut o = wobble::design::SearchOptions::default();
    o.grid = 21;
    o.seeds = 3;
    o.area_grid = 40;
    o
}
