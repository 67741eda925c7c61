//! The brute-force amplitude sweeps: E.4's limit cycle (max |φ| ≈ 0.165 rad, known from the
//! simulation issue), E.1's decay, the square-root growth beyond a supercritical Hopf point
//! with period 2π/ω, the linear crossings (P_SN = 45.61 N m, (3.4.11)), and bad input.

use wobble::amplitude::{
    amplitude_sweep, linear_crossings, AmplitudeOptions, CrossingKind, Steady,
};
use wobble::cases;
use wobble::sweep::SweepAxis;
use wobble::ModelKind;

const DPD: ModelKind = ModelKind::DelayedPd;

fn spec(case: &str, key: &str, lo: f64, hi: f64, n: usize) -> AmplitudeOptions {
    AmplitudeOptions::new(
        DPD,
        cases::get(case).unwrap().params,
        SweepAxis::new(key, lo, hi, n).unwrap(),
    )
    .unwrap()
}

/// E.4 (P = 60, V = 2): a stable limit cycle with max |φ| ≈ 0.165 rad, forward and backward.
#[test]
fn e4_limit_cycle_amplitude() {
    let s = amplitude_sweep(&spec("E.4", "D", 19.0, 21.0, 3), &|_, _| {}).unwrap();
    for pts in [&s.forward, &s.backward] {
        let mid = pts.iter().find(|p| p.index == 1).unwrap();
        assert_eq!(mid.value, 20.0);
        match mid.steady {
            Steady::Oscillating { amplitude } => {
                assert!((amplitude - 0.165).abs() < 0.002, "{amplitude}")
            }
            o => panic!("{o:?}"),
        }
        assert!(mid.continued, "the middle run continues from its neighbour");
        assert!(mid.period > 2.0 && mid.period < 2.6, "{}", mid.period);
    }
    // forward runs visit 19, 20, 21; backward 21, 20, 19
    assert_eq!(s.forward[0].value, 19.0);
    assert_eq!(s.backward[0].value, 21.0);
    assert!(s.hysteresis().is_empty());
}

/// E.1 (P = 50, V = 2, linearly stable): the oscillation decays to 0 in both directions.
#[test]
fn e1_decays_to_zero() {
    let s = amplitude_sweep(&spec("E.1", "P", 49.0, 51.0, 3), &|_, _| {}).unwrap();
    for p in s.forward.iter().chain(s.backward.iter()) {
        assert_eq!(p.steady, Steady::Decayed, "{p:?}");
        assert_eq!(p.steady.amplitude(), 0.0);
    }
    assert!(s.crossings.is_empty());
}

/// Along P at V = 2: the saddle-node at P_SN = 45.61 N m (3.4.11) and a Hopf point; beyond
/// the Hopf point the amplitude grows as the square root of the distance (supercritical,
/// a soft onset) and the period tends to 2π/ω.
#[test]
fn hopf_along_p_is_supercritical() {
    let base = cases::get("E.4").unwrap().params;
    let c = linear_crossings(DPD, &base, "P", 40.0, 70.0, 300).unwrap();
    assert_eq!(c.len(), 2, "{c:?}");
    assert_eq!(c[0].kind, CrossingKind::SaddleNode);
    assert!((c[0].value - 45.61).abs() < 0.01, "{c:?}");
    assert!(c[0].stable_above);
    let CrossingKind::Hopf { omega } = c[1].kind else {
        panic!("{c:?}")
    };
    assert!(!c[1].stable_above);
    let ph = c[1].value;
    // amplitudes at P_H + 0.5 and P_H + 2 (ratio of distances 4 → amplitude ratio 2)
    let s = amplitude_sweep(&spec("E.4", "P", ph + 0.5, ph + 2.0, 2), &|_, _| {}).unwrap();
    let a: Vec<f64> = s.forward.iter().map(|p| p.steady.amplitude()).collect();
    assert!(a.iter().all(|v| *v > 0.0), "{:?}", s.forward);
    let ratio = a[1] / a[0];
    assert!(
        (ratio - 2.0).abs() < 0.12,
        "amplitude ratio {ratio} (√4 = 2)"
    );
    let t0 = 2.0 * std::f64::consts::PI / omega;
    assert!(
        (s.forward[0].period - t0).abs() < 0.02 * t0,
        "{} vs {t0}",
        s.forward[0].period
    );
}

/// |d̃| ≥ 1 inside the range is flagged; bad settings and keys are refused before any run.
#[test]
fn bad_input_and_flags() {
    // D from 20 to 120 at V = 6: d̃ = α_V θ_a D/s_t crosses 1
    let mut sp = spec("E.1", "D", 20.0, 120.0, 3);
    sp.base.V = 6.0;
    let s = amplitude_sweep(&sp, &|_, _| {}).unwrap();
    assert!(s.warnings[0].contains("|d̃| ≥ 1"), "{:?}", s.warnings);
    assert!(s.forward.iter().any(|p| p.d_tilde.abs() >= 1.0));
    // a window shorter than τ, an initial condition as the axis, a model without control
    let mut sp = spec("E.1", "V", 1.0, 2.0, 3);
    sp.settle.window = 0.1;
    assert!(amplitude_sweep(&sp, &|_, _| {})
        .unwrap_err()
        .to_string()
        .contains("at least τ"));
    let sp = spec("E.1", "initial.sigma", 0.0, 1.0, 3);
    assert!(sp.validate().is_err());
    assert!(AmplitudeOptions::new(
        ModelKind::ConstantSpeed,
        cases::get("E.1").unwrap().params,
        SweepAxis::new("V", 1.0, 2.0, 3).unwrap()
    )
    .is_err());
    let mut sp = spec("E.1", "V", 1.0, 2.0, 3);
    sp.settle.max_time = 5.0;
    assert!(sp.validate().is_err());
}
