use wobble_ode::{solve_neutral, Method, NeutralDdeSystem, Options, RhsError};
struct Neutral;
impl NeutralDdeSystem for Neutral {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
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
const X20: f64 = 1.130_639_317_121_540_4e-6;
#[test]
fn explore() {
    for method in [Method::Dop853, Method::Dopri5] {
        for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13] {
            for atol in [1e-20] {
                let sol = solve_neutral(
                    &Neutral,
                    &ones,
                    0.0,
                    &[1.0],
                    20.0,
                    &Options::new(method, rtol, atol),
                    &[],
                )
                .unwrap();
                let s = sol.stats();
                println!(
                    "{method:?} rtol {rtol:e} atol {atol:e}: rel {:.3e} acc {} rej {} f {}",
                    (sol.x_final()[0] - X20).abs() / X20,
                    s.accepted,
                    s.rejected,
                    s.rhs_evals
                );
            }
        }
    }
}
