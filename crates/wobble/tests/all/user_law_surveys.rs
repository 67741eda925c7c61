//! A user control law in the surveys made of many runs (issue 27): basin maps and ensembles.
//! Each against an independent reference — the built-in PD law with one delay at the same
//! numbers (bit for bit where the arithmetic is the same, else to a stated tolerance, and
//! why), the derivative of a polynomial at 0 for the linearisation — and every refusal one
//! line naming the field.

use num_complex::Complex64;
use std::sync::Arc;
use wobble::basin::{basin_map, BasinCell, BasinOptions, PushOptions};
use wobble::controller::{
    Controller, LawError, Sensed, SharedController, Signal, Term, TermsLaw, LINEARISATION_STEP,
};
use wobble::noise::{ensemble, Disturbance, Ensemble, EnsembleOptions, FallMapOptions};
use wobble::sweep::SweepAxis;
use wobble::{cases, ModelKind, Params};

const DPD: ModelKind = ModelKind::DelayedPd;

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

/// A law known only by its torque, as a Python callable is: F = p φ(t − τ) + d σ(t − τ) +
/// c φ(t − τ)³ + bias, no quasi-polynomial, the rate by the trait's central difference.
#[derive(Debug)]
struct Opaque {
    p: f64,
    d: f64,
    c: f64,
    bias: f64,
    lags: Vec<f64>,
}

impl Controller for Opaque {
    fn describe(&self) -> String {
        "an opaque law".into()
    }
    fn transfer(&self, _l: Complex64) -> (Complex64, Complex64) {
        let nan = Complex64::new(f64::NAN, f64::NAN);
        (nan, nan)
    }
    fn lags(&self) -> Vec<f64> {
        self.lags.clone()
    }
    fn torque(&self, _t: f64, at: &[Sensed]) -> Result<f64, LawError> {
        // φ read at the first lag, σ at the last (one lag: both there)
        let (f, s) = (at[0].phi, at[at.len() - 1].sigma);
        Ok(self.p * f + self.d * s + self.c * f * f * f + self.bias)
    }
}

/// p = P/s_t, d = D/s_t of `q` as an opaque law of one lag τ.
fn opaque_pd(q: &Params) -> Opaque {
    Opaque {
        p: q.P / q.s_t,
        d: q.D / q.s_t,
        c: 0.0,
        bias: 0.0,
        lags: vec![q.tau],
    }
}

fn pd_terms(q: &Params) -> TermsLaw {
    TermsLaw::from_torque_gains(
        &[
            Term {
                gain: q.P,
                signal: Signal::Phi,
                delay: q.tau,
            },
            Term {
                gain: q.D,
                signal: Signal::Sigma,
                delay: q.tau,
            },
        ],
        q.s_t,
    )
    .unwrap()
}

/// The linearisation of a law linear in φ, σ gives its gains bit for bit (h = 2⁻²⁰ a power
/// of two: scaling by it commutes with rounding); of p φ + d σ + c φ³ it gives p, d up to the
/// central difference's c h² (the exact derivative of the polynomial at 0 is p and d); a
/// torque at straight running ≠ 0 is refused in one line naming `controller`.
#[test]
fn linearisation_of_a_law_known_by_its_torque() {
    let q = e1();
    let lin = TermsLaw::linearisation(&opaque_pd(&q)).unwrap();
    let want = pd_terms(&q);
    assert_eq!(lin.terms(), want.terms(), "exact gains");
    let cubic = Opaque {
        c: 50.0,
        ..opaque_pd(&q)
    };
    let lin = TermsLaw::linearisation(&cubic).unwrap();
    let h = LINEARISATION_STEP;
    assert_eq!(lin.terms().len(), 2);
    assert!((lin.terms()[0].gain - q.P / q.s_t).abs() <= 50.0 * h * h * 1.01);
    assert_eq!(lin.terms()[1].gain, q.D / q.s_t);
    // two lags: φ at 0.1, σ at 0.294 — the terms of separate delays
    let two = Opaque {
        lags: vec![0.1, 0.294],
        ..opaque_pd(&q)
    };
    let lin = TermsLaw::linearisation(&two).unwrap();
    assert_eq!(lin.lags(), vec![0.1, 0.294]);
    let biased = Opaque {
        bias: 0.01,
        ..opaque_pd(&q)
    };
    let e = TermsLaw::linearisation(&biased).unwrap_err().to_string();
    assert!(
        e.starts_with("controller = \"an opaque law\": a torque of 0 at straight running"),
        "{e}"
    );
    assert!(!e.contains('\n'));
}

/// A small map of E.1 over V and the rider's height, to a 4 s horizon, runs to the horizon
/// (capture = 0, which a user law always does), with `law` or the parameters' law.
fn small_map(law: Option<SharedController>) -> (BasinOptions, Vec<BasinCell>) {
    let mut spec = BasinOptions::new(
        DPD,
        e1(),
        SweepAxis::new("V", 1.8, 2.6, 3).unwrap(),
        SweepAxis::new("h", 1.6, 1.8, 2).unwrap(),
    )
    .unwrap();
    spec.push = PushOptions::default()
        .horizon(4.0)
        .capture(0.0)
        .coarse(4)
        .refine(4);
    spec.threads = Some(1);
    if let Some(l) = law {
        spec = spec.with_law(l).unwrap();
    }
    let m = basin_map(&spec, &|_, _| {}).unwrap();
    (spec, m.cells)
}

/// The basin map with the terms {P φ(t − τ), D σ(t − τ)} is the built-in map: every push
/// simulates bit for bit (the same products, `tests/all/user_law.rs`), so brackets, fall
/// times, statuses and simulation counts are equal exactly, and d̃ = α_V θ_a D/s_t is the
/// same product; the linear verdict is the same and the spectral abscissa agrees to 1e-9
/// (another root method: the several-delays collocation against (3.4.8)'s). The opaque law
/// of the same torque, linearised, gives the same brackets (its pushes differ from the
/// built-in ones by its rate's central difference, ~1e-10 relative, far below the lattice
/// spacing of the pushes), its fall times to 1e-6.
#[test]
fn basin_with_a_user_law_is_the_builtin_map() {
    let q = e1();
    let (_, builtin) = small_map(None);
    let (_, terms) = small_map(Some(Arc::new(pd_terms(&q))));
    let (_, opaque) = small_map(Some(Arc::new(opaque_pd(&q))));
    assert!(
        builtin.iter().filter(|c| c.push.fall.is_finite()).count() >= 3,
        "points whose pushes fall within the cap: {builtin:?}"
    );
    for (k, ((a, b), c)) in builtin.iter().zip(&terms).zip(&opaque).enumerate() {
        // bit for bit (NaN where no push fell: compared by bits)
        let bits = |c: &BasinCell| {
            let s = c.push;
            (
                s.status,
                [s.safe, s.fall, s.fall_time].map(f64::to_bits),
                s.survivor_above.map(f64::to_bits),
                s.simulations,
                s.failures,
            )
        };
        assert_eq!(bits(a), bits(b), "terms, point {k}");
        assert_eq!(a.verdict, b.verdict, "point {k}");
        assert_eq!(a.d_tilde, b.d_tilde, "point {k}");
        assert_eq!(a.neutral_unstable, b.neutral_unstable);
        assert!(
            (a.abscissa - b.abscissa).abs() <= 1e-9 * (1.0 + a.abscissa.abs()),
            "point {k}: {} vs {}",
            a.abscissa,
            b.abscissa
        );
        assert_eq!((a.push.status, a.push.safe), (c.push.status, c.push.safe));
        assert_eq!(a.push.fall.to_bits(), c.push.fall.to_bits(), "point {k}");
        assert_eq!(a.verdict, c.verdict);
        assert!((a.abscissa - c.abscissa).abs() <= 1e-9 * (1.0 + a.abscissa.abs()));
        if a.push.fall_time.is_finite() {
            assert!((a.push.fall_time - c.push.fall_time).abs() <= 1e-6);
        }
    }
}

/// What a map with a user law refuses, each in one line naming the field: an axis the law
/// replaces, a model other than delayed-pd, a law with no linear verdict.
#[test]
fn basin_with_a_user_law_refuses_in_one_line() {
    let q = e1();
    let law: SharedController = Arc::new(pd_terms(&q));
    let spec = |x: &str, model| {
        BasinOptions::new(
            model,
            q,
            SweepAxis::new(x, 1.0, 2.0, 2).unwrap(),
            SweepAxis::new("h", 1.6, 1.8, 2).unwrap(),
        )
        .unwrap()
    };
    let e = spec("P", DPD)
        .with_law(law.clone())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("x = P: a map with a user control law cannot vary P"),
        "{e}"
    );
    let e = spec("V", ModelKind::Pd)
        .with_law(law.clone())
        .unwrap_err()
        .to_string();
    // the capability table's one line for a controller form on another model
    assert!(
        e.starts_with("basin: model pd with a terms law: ") && e.ends_with("use model delayed-pd"),
        "{e}"
    );
    let biased = Opaque {
        bias: 0.01,
        ..opaque_pd(&q)
    };
    let e = spec("V", DPD)
        .with_law(Arc::new(biased))
        .unwrap_err()
        .to_string();
    assert!(e.contains("a torque of 0 at straight running"), "{e}");
    assert!(!e.contains('\n'));
}

fn noisy(law: Option<SharedController>) -> Ensemble {
    let mut spec = EnsembleOptions::new(DPD, e1(), Disturbance::white(0.2));
    spec.runs = 40;
    spec.t_end = 6.0;
    spec.threads = Some(1);
    spec.law = law.map(Into::into);
    ensemble(&spec).unwrap()
}

/// The ensemble with the terms {P φ(t − τ), D σ(t − τ)}, and with the opaque law of the same
/// torque, is the built-in ensemble: the same falls exactly, fall times and stationary
/// variances to 1e-9 relative. Not bit for bit: the drift's cancelling term is formed as
/// cos φ · (cos β S⁻¹′) · ṁ_c with the law's rate ṁ_c = p σ(t − τ) instead of
/// cos φ · (cos β S⁻¹′ p) · σ(t − τ) (another rounding), and the opaque law's rate is a
/// central difference (~1e-10 relative); a fall is decided far from either.
#[test]
fn ensemble_with_a_user_law_is_the_builtin_ensemble() {
    let q = e1();
    let builtin = noisy(None);
    assert!(
        builtin.falls > 0 && builtin.falls < builtin.runs,
        "{}",
        builtin.falls
    );
    for law in [
        Arc::new(pd_terms(&q)) as SharedController,
        Arc::new(opaque_pd(&q)),
    ] {
        let e = noisy(Some(law));
        assert_eq!(e.falls, builtin.falls);
        assert_eq!(e.failures, builtin.failures);
        for (a, b) in e.fall_times.iter().zip(&builtin.fall_times) {
            assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
        }
        let (a, b) = (
            e.stationary.var_phi.unwrap(),
            builtin.stationary.var_phi.unwrap(),
        );
        assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
        assert_eq!(e.h, builtin.h);
    }
}

/// An ensemble refuses a law of other than one lag, and a fall map any user law, in one line.
#[test]
fn ensemble_with_a_user_law_refuses_in_one_line() {
    let q = e1();
    let mut spec = EnsembleOptions::new(DPD, q, Disturbance::white(0.1));
    spec.law = Some(
        (Arc::new(Opaque {
            lags: vec![0.1, 0.294],
            ..opaque_pd(&q)
        }) as SharedController)
            .into(),
    );
    let e = ensemble(&spec).unwrap_err().to_string();
    assert!(
        e.starts_with("controller = [0.1, 0.294] s: the noisy runs take a user law of one lag"),
        "{e}"
    );
    spec.law = Some((Arc::new(pd_terms(&q)) as SharedController).into());
    let map = FallMapOptions::new(
        spec,
        SweepAxis::new("V", 1.8, 2.2, 2).unwrap(),
        SweepAxis::new("h", 1.6, 1.8, 2).unwrap(),
    );
    let e = map.validate().unwrap_err().to_string();
    assert!(
        e.starts_with(
            "fall_map: model delayed-pd with a terms law: derived for the parameters' PD law"
        ),
        "{e}"
    );
    assert!(!e.contains('\n'));
}
