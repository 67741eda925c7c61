//! A right-hand side that is NaN on part of the domain, for every method: a step whose
//! stages reach that part is rejected and h shrinks, so the run either recovers (the
//! solution itself stays where f is finite) or, when the solution must enter it, ends with
//! the error that names the time and the component — never a panic, a hang or a bare
//! step-size underflow. Expected values: the exact solutions named in each test.

use std::sync::atomic::{AtomicUsize, Ordering};
use wobble_ode::{
    solve_neutral, solve_ode, Error, Method, NeutralDdeSystem, OdeSystem, Options, RhsError,
};

const METHODS: [Method; 3] = [Method::Dopri5, Method::Dop853, Method::Radau5];

/// The harmonic oscillator x₀′ = x₁, x₁′ = −x₀, NaN outside |x| ≤ 1.1 (as a model
/// undefined past a limit); counts the NaN returns.
struct HarmonicInsideBall {
    nans: AtomicUsize,
}
impl OdeSystem for HarmonicInsideBall {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        if x[0] * x[0] + x[1] * x[1] > 1.21 {
            self.nans.fetch_add(1, Ordering::Relaxed);
            d.fill(f64::NAN);
        } else {
            d[0] = x[1];
            d[1] = -x[0];
        }
        Ok(())
    }
}

#[test]
fn a_trial_step_into_the_nan_region_is_rejected_and_the_run_recovers() {
    // x = (cos t, −sin t) stays on the unit circle, but a first step of h = 5 puts stage
    // states (or Newton iterates) outside |x| = 1.1, where f is NaN: those attempts are
    // rejected, smaller steps follow the solution to t = 5.
    for method in METHODS {
        let sys = HarmonicInsideBall {
            nans: AtomicUsize::new(0),
        };
        let mut o = Options::new(method, 1e-10, 1e-12);
        o.h_init = Some(5.0);
        let sol = solve_ode(&sys, 0.0, &[1.0, 0.0], 5.0, &o, &[])
            .unwrap_or_else(|e| panic!("{method:?} does not recover: {e}"));
        let nans = sys.nans.load(Ordering::Relaxed);
        assert!(nans > 0, "{method:?}: the NaN region was never met");
        assert!(sol.stats().rejected >= 1, "{method:?}");
        let x = sol.x_final();
        let exact = [5.0_f64.cos(), -(5.0_f64.sin())];
        let err = (x[0] - exact[0]).hypot(x[1] - exact[1]);
        assert!(err < 1e-6, "{method:?}: x(5) = {x:?} vs {exact:?}");
    }
}

/// x₀′ = 1, x₁′ = 0 for t ≤ 1 and NaN for t > 1: the solution must cross t = 1.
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

/// x′ = 1, NaN where x > 1 (x = t reaches it at t = 1).
struct NanAbove1;
impl OdeSystem for NanAbove1 {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = if x[0] > 1.0 { f64::NAN } else { 1.0 };
        Ok(())
    }
}

#[test]
fn a_nan_region_the_solution_enters_is_the_named_error_at_its_edge() {
    for method in METHODS {
        // h shrinks onto t = 1 (to the resolution of t, 4ε·t ≈ 1e-15) before the error.
        let o = Options::new(method, 1e-8, 1e-10);
        match solve_ode(&NanAfter1, 0.0, &[0.0, 0.0], 2.0, &o, &[]) {
            Err(Error::NonFiniteDerivative { t, component }) => {
                assert_eq!(component, 1, "{method:?}");
                assert!(t > 1.0 && t - 1.0 < 1e-9, "{method:?}: t = {t}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
        // A state-dependent region: x = t passes 1 at t = 1 (to the tolerance).
        match solve_ode(&NanAbove1, 0.0, &[0.0], 2.0, &o, &[]) {
            Err(Error::NonFiniteDerivative { t, component }) => {
                assert_eq!(component, 0, "{method:?}");
                assert!((t - 1.0).abs() < 1e-6, "{method:?}: t = {t}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
        // A fixed step cannot shrink: the first stage past t = 1 is the error.
        let h = 0.1;
        match solve_ode(
            &NanAfter1,
            0.0,
            &[0.0, 0.0],
            2.0,
            &Options::fixed(method, h),
            &[],
        ) {
            Err(Error::NonFiniteDerivative { t, component }) => {
                assert_eq!(component, 1, "{method:?}");
                assert!(t > 1.0 && t <= 1.0 + h + 1e-12, "{method:?}: t = {t}");
            }
            other => panic!("{method:?} fixed: {other:?}"),
        }
    }
}

/// x′(t) = −x(t − 1), NaN for t > 1.5.
struct RetardedNanAfter;
impl NeutralDdeSystem for RetardedNanAfter {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(
        &self,
        t: f64,
        _x: &[f64],
        xl: &[f64],
        _dxl: &[f64],
        d: &mut [f64],
    ) -> Result<(), RhsError> {
        d[0] = if t > 1.5 { f64::NAN } else { -xl[0] };
        Ok(())
    }
}

#[test]
fn the_delay_solver_names_a_nan_region_too() {
    let one = |_t: f64, x: &mut [f64], d: &mut [f64]| {
        x[0] = 1.0;
        d[0] = 0.0;
    };
    for method in METHODS {
        let o = Options::new(method, 1e-8, 1e-10);
        match solve_neutral(&RetardedNanAfter, &one, 0.0, &[1.0], 3.0, &o, &[]) {
            Err(Error::NonFiniteDerivative { t, component }) => {
                assert_eq!(component, 0, "{method:?}");
                assert!(t > 1.5 && t - 1.5 < 1e-9, "{method:?}: t = {t}");
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
}
