//! Shared helpers for the integration tests.
#![allow(clippy::excessive_precision)]
#![allow(dead_code)]

use wobble_ode::{NeutralDdeSystem, OdeSystem, RhsError};

/// Least-squares slope of log(err) against log(h).
pub fn slope(h: &[f64], err: &[f64]) -> f64 {
    let n = h.len() as f64;
    let lx: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// y′ = −y, y(0) = 1: y = e^{−t}.
pub struct Decay;
impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -x[0];
        Ok(())
    }
}

/// Harmonic oscillator x″ = −x, x(0) = 1, x′(0) = 0: x = cos t.
pub struct Harmonic;
impl OdeSystem for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = x[1];
        d[1] = -x[0];
        Ok(())
    }
}

/// y′ = 1 + y², y(0) = 0: y = tan t (nonlinear, closed form).
pub struct Tan;
impl OdeSystem for Tan {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = 1.0 + x[0] * x[0];
        Ok(())
    }
}

/// Arenstorf orbit (HNW I, §II.0, eq. (0.1)); periodic with period T = 17.0652165601579625588917206249.
pub struct Arenstorf;
pub const ARENSTORF_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;
pub const ARENSTORF_X0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
impl OdeSystem for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        let mu = 0.012_277_471;
        let mup = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1] * y[1]).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        d[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
        Ok(())
    }
}

/// `[1.23e-4, …]` for printing.
pub fn fmt_e(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", s.join(", "))
}

/// Logistic y′ = y(1 − y), y(0) = 1/2: y = 1/(1 + e^{−t}) (nonlinear, closed form).
pub struct Logistic;
impl OdeSystem for Logistic {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = x[0] * (1.0 - x[0]);
        Ok(())
    }
}

/// The retarded delay equation x′(t) = −x(t − 1) (τ = 1; with x ≡ 1 on [−1, 0] its solution
/// is a piecewise polynomial, tests/all/retarded.rs).
pub struct Retarded;
impl NeutralDdeSystem for Retarded {
    fn dim(&self) -> usize {
        1
    }
    fn delay(&self) -> f64 {
        1.0
    }
    fn rhs(
        &self,
        _t: f64,
        _x: &[f64],
        xl: &[f64],
        _dxl: &[f64],
        d: &mut [f64],
    ) -> Result<(), RhsError> {
        d[0] = -xl[0];
        Ok(())
    }
}
