//! `Solution::append`: a solution continued from its final time and state evaluates like
//! one solution on the whole range (checked against the exact solution of x′ = −x), and
//! parts that do not join are refused.

use wobble_ode::{solve_ode, Method, OdeSystem, Options, RhsError};

struct Decay;
impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        dxdt[0] = -x[0];
        Ok(())
    }
}

#[test]
fn appended_parts_evaluate_as_one_solution() {
    let o = Options::new(Method::Dop853, 1e-12, 1e-14);
    let mut a = solve_ode(&Decay, 0.0, &[1.0], 1.0, &o, &[]).unwrap();
    let b = solve_ode(&Decay, 1.0, a.x_final(), 2.5, &o, &[]).unwrap();
    let (na, nb) = (a.t().len(), b.t().len());
    let (sa, sb) = (a.stats(), b.stats());
    a.append(&b).unwrap();
    assert_eq!(a.t().len(), na + nb - 1);
    assert_eq!(a.t_final(), 2.5);
    assert_eq!(a.stats().accepted, sa.accepted + sb.accepted);
    let mut x = [0.0];
    for t in [0.3f64, 1.0, 1.7, 2.5] {
        a.eval(t, &mut x).unwrap();
        assert!((x[0] - (-t).exp()).abs() < 1e-11, "t = {t}: {}", x[0]);
    }
    // the part after the joint is the second solution's own dense output
    let mut y = [0.0];
    b.eval(1.9, &mut y).unwrap();
    a.eval(1.9, &mut x).unwrap();
    assert_eq!(x, y);
}

#[test]
fn parts_that_do_not_join_are_refused() {
    let o = Options::new(Method::Dop853, 1e-10, 1e-12);
    let mut a = solve_ode(&Decay, 0.0, &[1.0], 1.0, &o, &[]).unwrap();
    let gap = solve_ode(&Decay, 1.5, &[0.2], 2.0, &o, &[]).unwrap();
    assert!(a.append(&gap).is_err());
    let jump = solve_ode(&Decay, 1.0, &[0.2], 2.0, &o, &[]).unwrap();
    assert!(a.append(&jump).is_err());
    let other = solve_ode(
        &Decay,
        1.0,
        a.x_final(),
        2.0,
        &Options::new(Method::Dopri5, 1e-8, 1e-10),
        &[],
    )
    .unwrap();
    assert!(a.append(&other).is_err());
    assert_eq!(a.t_final(), 1.0, "a refused part changes nothing");
}
