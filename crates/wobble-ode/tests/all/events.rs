//! Event location on the dense output. Expected times are closed forms named in each test.

use crate::common;
use common::Harmonic;
use wobble_ode::{solve_ode, Direction, Event, Method, OdeSystem, Options, RhsError};

/// Free fall y″ = −g: y = y0 − g t²/2.
struct Ball {
    g: f64,
}
impl OdeSystem for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = x[1];
        d[1] = -self.g;
        Ok(())
    }
}

#[test]
fn ball_hits_the_ground_at_the_exact_time() {
    // y0 = 10, g = 9.81: half height at sqrt(10/g), ground at sqrt(20/g).
    let g = 9.81;
    for method in [Method::Dopri5, Method::Dop853] {
        let opts = Options::new(method, 1e-8, 1e-10);
        let events = [
            Event::new(|_t, x: &[f64]| x[0] - 5.0).direction(Direction::Falling),
            Event::new(|_t, x: &[f64]| x[0])
                .direction(Direction::Falling)
                .terminal(),
        ];
        let sol = solve_ode(&Ball { g }, 0.0, &[10.0, 0.0], 100.0, &opts, &events).unwrap();
        let hits = sol.events();
        assert_eq!(hits.len(), 2);
        let (t_half, t_ground) = ((10.0 / g).sqrt(), (20.0 / g).sqrt());
        assert_eq!((hits[0].index, hits[0].terminal), (0, false));
        assert!((hits[0].t - t_half).abs() < 1e-10, "{}", hits[0].t - t_half);
        let term = sol.terminal_event().unwrap();
        assert_eq!(term.index, 1);
        assert!(
            (term.t - t_ground).abs() < 1e-10,
            "{method:?}: {}",
            term.t - t_ground
        );
        // The integration stops at the event with the state there.
        assert_eq!(sol.t_final(), term.t);
        assert!(sol.x_final()[0].abs() < 1e-10);
        assert!((sol.x_final()[1] + g * t_ground).abs() < 1e-9);
        println!("{method:?}: ground error {:e}", term.t - t_ground);
    }
}

#[test]
fn directions_are_respected() {
    // x = cos t on [0, 10]: falling zeros π/2, 5π/2; rising zero 3π/2.
    let pi = std::f64::consts::PI;
    let opts = Options::new(Method::Dop853, 1e-10, 1e-12);
    let events = [
        Event::new(|_t, x: &[f64]| x[0]).direction(Direction::Rising),
        Event::new(|_t, x: &[f64]| x[0]).direction(Direction::Falling),
        Event::new(|_t, x: &[f64]| x[0]),
    ];
    let sol = solve_ode(&Harmonic, 0.0, &[1.0, 0.0], 10.0, &opts, &events).unwrap();
    let times = |i: usize| -> Vec<f64> {
        sol.events()
            .iter()
            .filter(|e| e.index == i)
            .map(|e| e.t)
            .collect()
    };
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-10)
    };
    assert!(close(&times(0), &[1.5 * pi]), "{:?}", times(0));
    assert!(close(&times(1), &[0.5 * pi, 2.5 * pi]), "{:?}", times(1));
    assert!(
        close(&times(2), &[0.5 * pi, 1.5 * pi, 2.5 * pi]),
        "{:?}",
        times(2)
    );
    assert_eq!(sol.t_final(), 10.0);
    assert!(sol.terminal_event().is_none());
}

#[test]
fn time_dependent_event_backwards() {
    // x = cos t integrated from 2 back to 0; g = t − 1 falls through zero at t = 1.
    let opts = Options::new(Method::Dopri5, 1e-10, 1e-12);
    let events = [Event::new(|t, _x: &[f64]| t - 1.0).terminal()];
    let sol = solve_ode(
        &Harmonic,
        2.0,
        &[2f64.cos(), -2f64.sin()],
        0.0,
        &opts,
        &events,
    )
    .unwrap();
    let e = sol.terminal_event().unwrap();
    assert!((e.t - 1.0).abs() < 1e-12);
    assert!((e.x[0] - 1f64.cos()).abs() < 1e-9);
}
