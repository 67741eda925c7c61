//! Every failure is a typed error, never a panic. Expected values are the inputs themselves
//! (which field, which time, which component).

use crate::common;
use common::{Decay, Harmonic};
use wobble_ode::{
    solve_neutral, solve_ode, Error, Event, Method, NeutralDdeSystem, OdeSystem, Options, RhsError,
    Tolerance,
};

fn field_of(e: Error) -> &'static str {
    match e {
        Error::InvalidOption { field, .. } => field,
        other => panic!("expected InvalidOption, got {other:?}"),
    }
}

#[test]
fn each_invalid_option_is_named() {
    let ok = Options::default();
    let run = |o: &Options, t0: f64, x0: &[f64], t1: f64| {
        solve_ode(&Harmonic, t0, x0, t1, o, &[]).unwrap_err()
    };
    let x0 = [1.0, 0.0];
    let with = |f: fn(&mut Options)| {
        let mut o = ok.clone();
        f(&mut o);
        o
    };
    let cases: Vec<(Options, &str)> = vec![
        (with(|o| o.rtol = 0.0.into()), "rtol"),
        (with(|o| o.rtol = (-1e-6).into()), "rtol"),
        (with(|o| o.rtol = f64::NAN.into()), "rtol"),
        (with(|o| o.rtol = f64::INFINITY.into()), "rtol"),
        (with(|o| o.rtol = vec![1e-6].into()), "rtol"),
        (with(|o| o.atol = (-1e-6).into()), "atol"),
        (
            with(|o| o.atol = Tolerance::PerComponent(vec![1e-6, f64::NAN])),
            "atol",
        ),
        (with(|o| o.atol = vec![1e-6; 3].into()), "atol"),
        (with(|o| o.h_init = Some(0.0)), "h_init"),
        (with(|o| o.h_init = Some(f64::NAN)), "h_init"),
        (with(|o| o.h_max = 0.0), "h_max"),
        (with(|o| o.h_max = f64::NAN), "h_max"),
        (with(|o| o.fixed_step = Some(-0.1)), "fixed_step"),
        (with(|o| o.max_steps = 0), "max_steps"),
        (with(|o| o.max_stored_steps = 0), "max_stored_steps"),
        (with(|o| o.beta = 0.5), "beta"),
        (with(|o| o.safety = 1.0), "safety"),
    ];
    for (o, field) in cases {
        assert_eq!(field_of(run(&o, 0.0, &x0, 1.0)), field);
    }
    assert_eq!(field_of(run(&ok, 0.0, &x0, 0.0)), "t_end");
    assert_eq!(field_of(run(&ok, 0.0, &x0, f64::NAN)), "t_end");
    assert_eq!(field_of(run(&ok, f64::INFINITY, &x0, 1.0)), "t0");
    assert_eq!(field_of(run(&ok, 0.0, &[1.0], 1.0)), "x0.len()");
    assert_eq!(field_of(run(&ok, 0.0, &[1.0, f64::NAN], 1.0)), "x0");
    // The message says what is allowed.
    let msg = run(&with(|o| o.rtol = 0.0.into()), 0.0, &x0, 1.0).to_string();
    assert!(msg.contains("rtol") && msg.contains("> 0"), "{msg}");
}

/// x′ = x², x(0) = 1: x = 1/(1 − t) blows up at t = 1.
struct Blowup;
impl OdeSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = x[0] * x[0];
        Ok(())
    }
}

#[test]
fn step_size_underflow_at_a_blowup() {
    for method in [Method::Dopri5, Method::Dop853] {
        match solve_ode(
            &Blowup,
            0.0,
            &[1.0],
            2.0,
            &Options::new(method, 1e-8, 1e-8),
            &[],
        ) {
            Err(Error::StepSizeUnderflow { t, h }) => {
                // The numerical blow-up time differs from 1 by the global error.
                assert!((t - 1.0).abs() < 1e-3, "{method:?}: t = {t}");
                assert!(h.abs() < 1e-12);
            }
            // Equally acceptable: the state overflows before the step underflows.
            Err(Error::NonFiniteState { t, .. }) | Err(Error::NonFiniteDerivative { t, .. }) => {
                assert!((t - 1.0).abs() < 1e-3)
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
}

/// Fails when x < 0.5 (a model singular there).
struct Singular;
impl OdeSystem for Singular {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        if x[0] < 0.5 {
            return Err(RhsError::new("singular below 0.5"));
        }
        d[0] = -x[0];
        Ok(())
    }
}

#[test]
fn failing_rhs_reports_time_and_message() {
    // x = e^{-t} reaches 0.5 at t = ln 2; a stage beyond it fails.
    match solve_ode(&Singular, 0.0, &[1.0], 5.0, &Options::default(), &[]) {
        Err(Error::Rhs { t, message }) => {
            assert_eq!(message, "singular below 0.5");
            assert!(t > 0.5 && t < 1.5, "{t}");
        }
        other => panic!("{other:?}"),
    }
}

/// Returns NaN at t > 1.
struct NanAfter1;
impl OdeSystem for NanAfter1 {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, _x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = 1.0;
        d[1] = if t > 1.0 { f64::NAN } else { 0.0 };
        Ok(())
    }
}

#[test]
fn non_finite_derivative_names_component() {
    match solve_ode(&NanAfter1, 0.0, &[0.0, 0.0], 2.0, &Options::default(), &[]) {
        Err(Error::NonFiniteDerivative { t, component }) => {
            assert_eq!(component, 1);
            assert!(t > 1.0 && t <= 2.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn max_steps_and_output_limit() {
    let mut o = Options::new(Method::Dopri5, 1e-12, 1e-12);
    o.max_steps = 10;
    match solve_ode(&Harmonic, 0.0, &[1.0, 0.0], 100.0, &o, &[]) {
        Err(Error::MaxStepsExceeded { t, max_steps }) => {
            assert_eq!(max_steps, 10);
            assert!(t > 0.0 && t < 100.0);
        }
        other => panic!("{other:?}"),
    }
    let mut o = Options::fixed(Method::Dop853, 0.01);
    o.max_stored_steps = 50;
    match solve_ode(&Decay, 0.0, &[1.0], 10.0, &o, &[]) {
        Err(Error::OutputLimit { t, limit }) => {
            assert_eq!(limit, 50);
            assert!((t - 0.5).abs() < 1e-12, "{t}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_event_function() {
    let ev = [Event::new(
        |t, _x: &[f64]| if t > 0.5 { f64::NAN } else { 1.0 },
    )];
    match solve_ode(&Decay, 0.0, &[1.0], 2.0, &Options::default(), &ev) {
        Err(Error::NonFiniteEvent { index: 0, t }) => assert!(t > 0.5),
        other => panic!("{other:?}"),
    }
}

#[test]
fn eval_out_of_range_and_bad_buffer() {
    let sol = solve_ode(&Decay, 0.0, &[1.0], 1.0, &Options::default(), &[]).unwrap();
    let mut x = [0.0];
    assert!(matches!(
        sol.eval(1.5, &mut x),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        sol.eval(f64::NAN, &mut x),
        Err(Error::OutOfRange { .. })
    ));
    assert!(matches!(
        sol.eval(0.5, &mut [0.0; 2]),
        Err(Error::InvalidOption { .. })
    ));
    assert!(matches!(sol.sample(1), Err(Error::InvalidOption { .. })));
}

struct Dde {
    tau: f64,
}
impl NeutralDdeSystem for Dde {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        self.tau
    }
    fn rhs(
        &self,
        _t: f64,
        x: &[f64],
        xl: &[f64],
        dxl: &[f64],
        d: &mut [f64],
    ) -> Result<(), RhsError> {
        d[0] = -2.0 * x[0] + 0.5 * dxl[0] + xl[0];
        Ok(())
    }
}

fn ones(_t: f64, x: &mut [f64], d: &mut [f64]) {
    x[0] = 1.0;
    d[0] = 0.0;
}

#[test]
fn delay_equation_errors() {
    let o = Options::default();
    for tau in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            field_of(solve_neutral(&Dde { tau }, &ones, 0.0, &[1.0], 1.0, &o, &[]).unwrap_err()),
            "delay"
        );
    }
    assert_eq!(
        field_of(solve_neutral(&Dde { tau: 1.0 }, &ones, 0.0, &[1.0], -1.0, &o, &[]).unwrap_err()),
        "t_end"
    );
    assert_eq!(
        field_of(
            solve_neutral(&Dde { tau: 1.0 }, &ones, 0.0, &[1.0, 2.0], 1.0, &o, &[]).unwrap_err()
        ),
        "x0.len()"
    );
    // History that is NaN on [−1, −0.5): the first stage with a lag there names the time.
    let bad = |t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = if t < -0.5 { f64::NAN } else { 1.0 };
        d[0] = 0.0;
    };
    match solve_neutral(&Dde { tau: 1.0 }, &bad, 0.0, &[1.0], 2.0, &o, &[]) {
        Err(Error::NonFiniteHistory { t, component }) => {
            assert_eq!(component, 0);
            assert!((-1.0..-0.5).contains(&t), "{t}");
        }
        other => panic!("{other:?}"),
    }
    // Non-finite history derivative too.
    let bad_d = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = 1.0;
        d[0] = f64::INFINITY;
    };
    assert!(matches!(
        solve_neutral(&Dde { tau: 1.0 }, &bad_d, 0.0, &[1.0], 2.0, &o, &[]),
        Err(Error::NonFiniteHistory { .. })
    ));
    // Size limit and max steps in a delay equation.
    let mut o2 = Options::fixed(Method::Dop853, 0.01);
    o2.max_stored_steps = 150;
    assert!(matches!(
        solve_neutral(&Dde { tau: 1.0 }, &ones, 0.0, &[1.0], 20.0, &o2, &[]),
        Err(Error::OutputLimit { limit: 150, .. })
    ));
    let o3 = Options::default().max_steps(5);
    assert!(matches!(
        solve_neutral(&Dde { tau: 1.0 }, &ones, 0.0, &[1.0], 20.0, &o3, &[]),
        Err(Error::MaxStepsExceeded { max_steps: 5, .. })
    ));
}
