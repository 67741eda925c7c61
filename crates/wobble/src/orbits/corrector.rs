//! Newton's method on the periodic collocation problem: single orbits, from a guess or
//! from a simulation.

use super::error::{invalid, OrbitError};
use super::field::Field;
use super::fourier;
use super::linalg::Lu;
use super::options::{with_parameter, ContinuationParameter, OrbitOptions};
use super::orbit::{field_of, Orbit};
use crate::params::Params;
use crate::simulate::SimError;

/// A Newton failure inside the corrector.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Failure {
    NoConvergence { iterations: usize, residual: f64 },
    Singular,
    Error(OrbitError),
}

/// The unknowns u = (φ_0 … φ_{N−1}, T, λ).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Point {
    pub(super) phi: Vec<f64>,
    pub(super) period: f64,
    pub(super) value: f64,
}

/// Newton's method on the periodic collocation problem.
pub(super) struct Corrector<'a> {
    pub(super) base: &'a Params,
    /// `None`: the parameter is fixed at the base value.
    pub(super) param: Option<ContinuationParameter>,
    pub(super) tol: f64,
    pub(super) max_iter: usize,
}

pub(super) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl Corrector<'_> {
    pub(super) fn field(&self, value: f64) -> Result<Field, OrbitError> {
        match self.param {
            None => field_of(self.base),
            Some(k) => field_of(&with_parameter(k, self.base, value)?),
        }
    }

    /// Solve from `u`. `phase_ref`: φ of the reference orbit; `extra`: a linear condition
    /// (v, target) on u, required when the parameter is free.
    pub(super) fn solve(
        &self,
        mut u: Point,
        phase_ref: &[f64],
        extra: Option<(&[f64], f64)>,
    ) -> Result<(Point, f64, usize), Failure> {
        let n = u.phi.len();
        let free = self.param.is_some();
        let dim = n + 1 + usize::from(free);
        let k_ref = fourier::Kernels::new(n, u.period, 0.0, 0.0);
        let g: Vec<f64> = fourier::apply(&k_ref.d1, phase_ref)
            .into_iter()
            .map(|v| v / n as f64)
            .collect();
        let mut last_res = f64::INFINITY;
        for it in 1..=self.max_iter {
            let f = self.field(u.value).map_err(Failure::Error)?;
            let r = fourier::residual(&f, &u.phi, u.period);
            last_res = max_abs(&r);
            if !last_res.is_finite() {
                return Err(Failure::NoConvergence {
                    iterations: it,
                    residual: last_res,
                });
            }
            let mut rhs = vec![0.0; dim];
            rhs[..n].copy_from_slice(&r);
            rhs[n] = (0..n).map(|j| g[j] * (u.phi[j] - phase_ref[j])).sum();
            let mut jac = vec![0.0; dim * dim];
            let jp = fourier::jacobian_phi(&f, &u.phi, u.period);
            for i in 0..n {
                jac[i * dim..i * dim + n].copy_from_slice(&jp[i * n..i * n + n]);
            }
            jac[n * dim..n * dim + n].copy_from_slice(&g);
            // ∂/∂T by a central difference
            let ht = 1e-6 * u.period;
            let rp = fourier::residual(&f, &u.phi, u.period + ht);
            let rm = fourier::residual(&f, &u.phi, u.period - ht);
            for i in 0..n {
                jac[i * dim + n] = (rp[i] - rm[i]) / (2.0 * ht);
            }
            if free {
                let hl = 1e-6 * u.value.abs().max(1.0);
                let fp = self.field(u.value + hl).map_err(Failure::Error)?;
                let fm = self.field(u.value - hl).map_err(Failure::Error)?;
                let rp = fourier::residual(&fp, &u.phi, u.period);
                let rm = fourier::residual(&fm, &u.phi, u.period);
                for i in 0..n {
                    jac[i * dim + n + 1] = (rp[i] - rm[i]) / (2.0 * hl);
                }
                let (v, target) = extra.expect("a free parameter needs an extra condition");
                jac[(n + 1) * dim..(n + 2) * dim].copy_from_slice(v);
                rhs[n + 1] = (0..n).map(|j| v[j] * u.phi[j]).sum::<f64>()
                    + v[n] * u.period
                    + v[n + 1] * u.value
                    - target;
            }
            let lu = Lu::new(jac, dim).ok_or(Failure::Singular)?;
            lu.solve(&mut rhs);
            for j in 0..n {
                u.phi[j] -= rhs[j];
            }
            u.period -= rhs[n];
            if free {
                u.value -= rhs[n + 1];
            }
            if !(u.period > 0.0) || !u.period.is_finite() {
                return Err(Failure::NoConvergence {
                    iterations: it,
                    residual: last_res,
                });
            }
            let dphi = max_abs(&rhs[..n]);
            let scale = 1e-3f64.max(max_abs(&u.phi));
            // at round-off level an ill-conditioned Newton matrix can keep
            // steps above the tolerance: accept a step that is still small there
            // round-off of the residual grows with N and with the size of φ̈
            let k_now = fourier::Kernels::new(n, u.period, 0.0, 0.0);
            let acc = max_abs(&fourier::apply(&k_now.d2, &u.phi));
            let res_floor = 1e-13 * n as f64 * acc.max(1.0);
            let floor = last_res <= res_floor
                && dphi <= 1e-8 * scale
                && rhs[n].abs() <= 1e-8 * u.period
                && (!free || rhs[n + 1].abs() <= 1e-8 * u.value.abs().max(1.0));
            let small = floor
                || dphi <= self.tol * scale
                    && rhs[n].abs() <= self.tol * u.period
                    && (!free || rhs[n + 1].abs() <= self.tol * u.value.abs().max(1.0));
            if small {
                let f = self.field(u.value).map_err(Failure::Error)?;
                let res = max_abs(&fourier::residual(&f, &u.phi, u.period));
                return Ok((u, res, it));
            }
        }
        Err(Failure::NoConvergence {
            iterations: self.max_iter,
            residual: last_res,
        })
    }
}

pub(super) fn failure_error(f: Failure, what: &str) -> OrbitError {
    match f {
        Failure::Error(e) => e,
        Failure::Singular => OrbitError::NoConvergence {
            detail: format!("{what}: singular Newton matrix"),
            iterations: 0,
            residual: f64::NAN,
        },
        Failure::NoConvergence {
            iterations,
            residual,
        } => OrbitError::NoConvergence {
            detail: what.to_string(),
            iterations,
            residual,
        },
    }
}

/// Solve for the periodic orbit at fixed parameters `params`, starting from φ sampled
/// at `guess.len()` equispaced points over one period (t = 0 first) and a period guess.
pub fn solve_orbit(
    params: &Params,
    guess: &[f64],
    period: f64,
    opts: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    opts.validate()?;
    params.validate()?;
    params.undamped_only("the periodic orbits (Fourier collocation of the neutral (3.4.3))")?;
    if guess.len() < 4 || guess.iter().any(|v| !v.is_finite()) {
        return Err(invalid(
            "guess",
            guess.len(),
            "at least 4 finite samples of φ over a period",
        ));
    }
    let longest = params
        .separate_delays()
        .map_or(params.tau, |(tp, td)| tp.max(td));
    if !(period.is_finite() && period > longest) {
        return Err(invalid(
            "period",
            period,
            "a finite period guess > τ (the longest delay)",
        ));
    }
    // the guess on the solver's nodes (trigonometric interpolation of the samples)
    let mut samples = guess.to_vec();
    if samples.len().is_multiple_of(2) {
        // an odd count keeps the interpolant real and unambiguous: drop nothing, resample
        let c = fourier::coefficients(&samples);
        samples = fourier::resample(&c[..c.len() - 1], period, samples.len() + 1);
    }
    let c = fourier::coefficients(&samples);
    let phi0 = fourier::resample(&c, period, opts.nodes);
    if max_abs(&phi0) < 1e-8 {
        return Err(OrbitError::NoOscillation(
            "the guess is the equilibrium φ = 0".into(),
        ));
    }
    let cor = Corrector {
        base: params,
        param: None,
        tol: opts.newton_tol,
        max_iter: opts.max_newton,
    };
    let u = Point {
        phi: phi0.clone(),
        period,
        value: f64::NAN,
    };
    let (u, res, it) = cor
        .solve(u, &phi0, None)
        .map_err(|f| failure_error(f, "fixed-parameter orbit"))?;
    let o = Orbit::new(*params, u.period, u.phi, res, it);
    if o.amplitude < 1e-6 {
        return Err(OrbitError::NoOscillation(format!(
            "Newton converged to the equilibrium (max |φ| = {:.2e})",
            o.amplitude
        )));
    }
    Ok(o)
}

/// Start from a simulation: integrate the delayed skater from its initial conditions for
/// `settle` seconds, read the period from the last upward zero crossings of φ and solve
/// from the last full period. Fails if the skater falls or the motion decays.
pub fn orbit_from_simulation(
    params: &Params,
    settle: f64,
    opts: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    use crate::simulate::{simulate, Ending, HistoryKind, SimOptions};
    if !(settle.is_finite() && (5.0..=1e4).contains(&settle)) {
        return Err(invalid("settle", settle, "a settling time in [5, 10000] s"));
    }
    let sim = simulate(
        crate::ModelKind::DelayedPd,
        params,
        &SimOptions {
            t_end: settle,
            ..SimOptions::default()
        },
        HistoryKind::StraightLine,
    )?;
    if let Ending::Fell { t } = sim.ending {
        return Err(OrbitError::NoOscillation(format!(
            "the skater falls at t = {t:.3} s"
        )));
    }
    let t1 = sim.solution.t_final();
    let t0 = (t1 - 0.5 * settle).max(0.0);
    let n = 4000;
    let mut x = [0.0; 5];
    let mut ts = Vec::with_capacity(n);
    let mut ph = Vec::with_capacity(n);
    for j in 0..=n {
        let t = t0 + (t1 - t0) * j as f64 / n as f64;
        sim.solution.eval(t, &mut x).map_err(SimError::from)?;
        ts.push(t);
        ph.push(x[1]);
    }
    let ups: Vec<f64> = (1..ts.len())
        .filter(|&j| ph[j - 1] < 0.0 && ph[j] >= 0.0)
        .map(|j| ts[j - 1] + (ts[j] - ts[j - 1]) * (-ph[j - 1]) / (ph[j] - ph[j - 1]))
        .collect();
    if ups.len() < 3 || max_abs(&ph) < 1e-6 {
        return Err(OrbitError::NoOscillation(format!(
            "fewer than three oscillations of φ in [{t0:.1}, {t1:.1}] s (max |φ| = {:.2e})",
            max_abs(&ph)
        )));
    }
    let k = ups.len();
    let period = ups[k - 1] - ups[k - 2];
    let start = ups[k - 2];
    let guess = (0..opts.nodes)
        .map(|j| {
            let t = start + j as f64 * period / opts.nodes as f64;
            sim.solution
                .eval(t, &mut x)
                .map(|_| x[1])
                .map_err(|e| OrbitError::from(SimError::from(e)))
        })
        .collect::<Result<Vec<f64>, _>>()?;
    solve_orbit(params, &guess, period, opts)
}
