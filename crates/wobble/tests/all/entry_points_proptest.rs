//! Every command's library entry point — stability, simulate, sweep, equilibria, orbits,
//! basin, amplitude, ensemble — answers `Ok` or a typed `wobble::Error` for random finite
//! parameter sets within and just outside the valid ranges of `Params::validate`: no
//! panic, no hang (issue 12). Parameters that `validate` refuses are refused by every entry
//! point too (an `Err`, never a result computed from them). The cases are small (a few
//! grid points, seconds of simulated time) and few, so the file runs in seconds; a
//! watchdog turns a hang into a failure naming the input.

// the closures return the library's own error, as a caller's `?` does
#![allow(clippy::result_large_err)]

use proptest::prelude::*;
use std::sync::mpsc;
use std::time::Duration;
use wobble::amplitude::{amplitude_sweep, AmplitudeOptions, SteadyOptions};
use wobble::basin::{basin_map, BasinOptions, PushOptions};
use wobble::linear::stability;
use wobble::noise::{ensemble, Disturbance, EnsembleOptions};
use wobble::nonlinear::constant_speed_equilibria;
use wobble::orbits::{continue_orbits, ContinuationOptions, ContinuationParameter};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::sweep::{sweep, SweepAxis, SweepOptions};
use wobble::{ModelKind, Params};

/// Longest any one small case may take before it counts as a hang. Far above the
/// milliseconds to a second the cases take, so only a loop trips it.
const WATCHDOG: Duration = Duration::from_secs(120);

/// Run `f` on its own thread; a panic or an overrun of [`WATCHDOG`] fails, naming `what`.
fn bounded<T: Send + 'static>(what: String, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(v)) => v,
        Ok(Err(_)) => panic!("panicked on {what}"),
        Err(_) => panic!("no answer within {WATCHDOG:?} (a hang?) on {what}"),
    }
}

/// (key, lowest valid, highest valid, a value just outside or on the excluded edge):
/// the ranges of `Params::validate` (h, m, g, l > 0; 0 < κ < 90°; |a| ≤ l; s_t, τ ≥ 0)
/// and the thesis's spans of V, P, D and the initial conditions.
const RANGES: [(&str, f64, f64, f64); 13] = [
    ("h", 0.05, 2.0, 0.0),
    ("m", 5.0, 150.0, -1.0),
    ("g", 1.0, 20.0, 0.0),
    ("l", 0.1, 0.8, -0.1),
    ("kappa_deg", 5.0, 85.0, 90.0),
    ("a", -0.1, 0.1, 0.9), // outside |a| ≤ l for every l above
    ("s_t", 0.0, 300.0, -1.0),
    ("V", 0.0, 8.0, -0.5), // V has no range: "outside" is merely backwards
    ("P", -20.0, 200.0, -50.0),
    ("D", -10.0, 80.0, -20.0),
    ("tau", 0.0, 0.6, -0.01),
    ("initial.sigma", -0.5, 0.5, 3.0),
    ("initial.phi", -0.5, 0.5, 1.5),
];

/// A parameter set: each key the default (half the time), a random valid value, or
/// (rarely) its just-outside value.
fn params() -> impl Strategy<Value = Params> {
    proptest::collection::vec((0u8..10, 0.0f64..=1.0), RANGES.len()).prop_map(|picks| {
        let mut p = Params::default();
        for ((key, lo, hi, outside), (pick, u)) in RANGES.iter().zip(picks) {
            let v = match pick {
                0..=4 => continue,
                5..=8 => lo + (hi - lo) * u,
                _ => *outside,
            };
            p.set(key, v).expect("a settable key");
        }
        p
    })
}

fn model() -> impl Strategy<Value = ModelKind> {
    prop_oneof![
        Just(ModelKind::SelfBalancing),
        Just(ModelKind::ConstantSpeed),
        Just(ModelKind::Rigid),
        Just(ModelKind::Pd),
        Just(ModelKind::DelayedPd),
    ]
}

/// `Err` when the parameters are invalid; anything but a panic or a hang otherwise.
fn refuses_invalid<T, E: std::fmt::Display>(p: &Params, r: &Result<T, E>, what: &str) {
    if let Err(e) = p.validate() {
        assert!(
            r.is_err(),
            "{what} accepted invalid parameters ({e}): {p:?}"
        );
    }
    if let Err(e) = r {
        assert!(!e.to_string().is_empty(), "{what}: empty message");
    }
}

fn cases(n: u32) -> ProptestConfig {
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn stability_answers_every_model(p in params(), kind in model()) {
        let r = bounded(format!("stability {kind:?} {p:?}"), move || stability(kind, &p).map(|_| ()));
        refuses_invalid(&p, &r, "stability");
    }

    #[test]
    fn equilibria_answer(p in params()) {
        let r = bounded(format!("equilibria {p:?}"), move || constant_speed_equilibria(&p).map(|_| ()));
        refuses_invalid(&p, &r, "equilibria");
    }

    #[test]
    fn sweep_answers(p in params(), kind in model()) {
        let r = bounded(format!("sweep {kind:?} {p:?}"), move || {
            let spec = SweepOptions::new(
                kind,
                p,
                SweepAxis::new("P", 0.0, 120.0, 3)?,
                SweepAxis::new("D", 0.0, 40.0, 3)?,
            )?;
            sweep(&spec, &|_, _| {}).map(|_| ())
        });
        refuses_invalid(&p, &r, "sweep");
    }
}

proptest! {
    #![proptest_config(cases(32))]

    #[test]
    fn simulate_answers(p in params(), kind in model()) {
        let r = bounded(format!("simulate {kind:?} {p:?}"), move || {
            let opts = SimOptions::default().t_end(2.0).rtol(1e-6).atol(1e-8);
            simulate(kind, &p, &opts, HistoryKind::StraightLine).map(|_| ())
        });
        refuses_invalid(&p, &r, "simulate");
    }

    #[test]
    fn basin_answers(p in params()) {
        let r = bounded(format!("basin {p:?}"), move || -> Result<(), wobble::Error> {
            let mut spec = BasinOptions::new(
                ModelKind::DelayedPd,
                p,
                SweepAxis::new("V", 1.0, 3.0, 2)?,
                SweepAxis::new("P", 40.0, 80.0, 2)?,
            )?;
            spec.push = PushOptions::default().horizon(2.0).coarse(2).refine(1).rtol(1e-5);
            spec.threads = Some(1);
            basin_map(&spec, &|_, _| {})?;
            Ok(())
        });
        refuses_invalid(&p, &r, "basin");
    }

    #[test]
    fn amplitude_answers(p in params()) {
        let r = bounded(format!("amplitude {p:?}"), move || -> Result<(), wobble::Error> {
            let mut spec = AmplitudeOptions::new(ModelKind::DelayedPd, p, SweepAxis::new("V", 1.5, 2.5, 2)?)?;
            spec.settle = SteadyOptions::default().window(1.0).min_time(2.0).max_time(4.0).rtol(1e-6).atol(1e-8);
            amplitude_sweep(&spec, &|_, _| {})?;
            Ok(())
        });
        refuses_invalid(&p, &r, "amplitude");
    }

    #[test]
    fn ensemble_answers(p in params()) {
        let r = bounded(format!("ensemble {p:?}"), move || -> Result<(), wobble::Error> {
            let mut spec = EnsembleOptions::new(ModelKind::DelayedPd, p, Disturbance { q: 0.1, tau_noise: 0.0 });
            spec.runs = 4;
            spec.t_end = 1.0;
            spec.threads = Some(1);
            ensemble(&spec)?;
            Ok(())
        });
        refuses_invalid(&p, &r, "ensemble");
    }
}

proptest! {
    #![proptest_config(cases(12))]

    #[test]
    fn orbits_answer(p in params()) {
        let r = bounded(format!("orbits {p:?}"), move || {
            let opts = ContinuationOptions::default().max_points(4).scan(40);
            continue_orbits(&p, ContinuationParameter::P, 30.0, 90.0, &opts).map(|_| ())
        });
        refuses_invalid(&p, &r, "orbits");
    }
}
