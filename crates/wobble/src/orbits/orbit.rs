//! A periodic orbit (its Fourier collocation values) and its Floquet multipliers.

use super::error::{invalid, OrbitError};
use super::field::Field;
use super::options::OrbitOptions;
use super::{floquet, fourier};
use crate::model::{Controlled, TorqueSource};
use crate::params::Params;
use crate::simulate::SimError;
use num_complex::Complex64;
use serde::Serialize;
use wobble_ode::Method;

/// The delayed model's field at validated parameters.
pub(super) fn field_of(p: &Params) -> Result<Field, OrbitError> {
    if !(p.tau > 0.0) {
        return Err(invalid(
            "tau",
            p.tau,
            "periodic orbits of the delayed skater need a reflex delay τ > 0 s",
        ));
    }
    if let Some((_, td)) = p.separate_delays() {
        if !(td > 0.0) {
            return Err(invalid(
                "tau_D",
                td,
                "periodic orbits of the delayed skater need a derivative delay τ_D > 0 s",
            ));
        }
    }
    let m = Controlled::new(p, TorqueSource::DelayedPd)?;
    Ok(Field::new(&m))
}

/// Floquet multipliers of an orbit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Floquet {
    /// All computed multipliers, by modulus, largest first.
    #[serde(serialize_with = "ser_complex")]
    pub multipliers: Vec<Complex64>,
    /// The multiplier nearest 1 (time shift along the orbit).
    #[serde(serialize_with = "ser_one_complex")]
    pub trivial: Complex64,
    /// |trivial − 1|: the discretisation's accuracy.
    pub trivial_error: f64,
    /// Largest modulus of the others.
    pub max_nontrivial: f64,
    /// The non-trivial multiplier of largest modulus.
    #[serde(serialize_with = "ser_one_complex")]
    pub dominant: Complex64,
    /// max over the orbit of |C(t)|, the coefficient of δσ̇(t − τ) in the linearisation
    /// (|d̃| at the equilibrium): the neutral part contracts iff it is < 1.
    pub neutral_max: f64,
    /// Whether the orbit is (linearly, orbitally) stable.
    pub stable: bool,
}

fn ser_complex<S: serde::Serializer>(v: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

fn ser_one_complex<S: serde::Serializer>(z: &Complex64, s: S) -> Result<S::Ok, S::Error> {
    [z.re, z.im].serialize(s)
}

/// A periodic orbit of the delayed skater.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    /// The parameters it belongs to.
    pub params: Params,
    /// Period T \[s\].
    pub period: f64,
    /// φ at the nodes t_j = jT/N \[rad\].
    pub phi: Vec<f64>,
    /// max |φ(t)| over the orbit \[rad\].
    pub amplitude: f64,
    /// max |φ̈ − G| at the nodes [1/s²] after the last Newton step.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Size of the upper quarter of the Fourier spectrum relative to the largest
    /// coefficient: ≲ 1e-10 means the mesh resolves the orbit.
    pub tail: f64,
    pub(super) coeffs: Vec<Complex64>,
}

impl Orbit {
    pub(super) fn new(
        params: Params,
        period: f64,
        phi: Vec<f64>,
        residual: f64,
        iterations: usize,
    ) -> Self {
        let coeffs = fourier::coefficients(&phi);
        let big = coeffs.iter().skip(1).map(|c| c.norm()).fold(0.0, f64::max);
        let k = coeffs.len();
        let tail = coeffs[(3 * k) / 4..]
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max)
            / big.max(1e-300);
        let mut o = Orbit {
            params,
            period,
            phi,
            amplitude: 0.0,
            residual,
            iterations,
            tail,
            coeffs,
        };
        o.amplitude = o.max_abs_phi();
        o
    }

    fn max_abs_phi(&self) -> f64 {
        let n = 16 * self.phi.len();
        let mut best = (0.0f64, 0.0);
        for j in 0..n {
            let t = j as f64 * self.period / n as f64;
            let v = self.phi_at(t).abs();
            if v > best.0 {
                best = (v, t);
            }
        }
        // polish the maximum with Newton on φ̇ = 0
        let mut t = best.1;
        for _ in 0..8 {
            let d1 = self.derivative_at(t, 1);
            let d2 = self.derivative_at(t, 2);
            if d2 == 0.0 {
                break;
            }
            let dt = d1 / d2;
            if dt.abs() > self.period / n as f64 {
                break;
            }
            t -= dt;
        }
        best.0.max(self.phi_at(t).abs())
    }

    /// φ(t) \[rad\] (t taken modulo T).
    pub fn phi_at(&self, t: f64) -> f64 {
        fourier::eval(&self.coeffs, self.period, t, 0)
    }
    /// σ(t) = φ̇(t) [rad/s].
    pub fn sigma_at(&self, t: f64) -> f64 {
        fourier::eval(&self.coeffs, self.period, t, 1)
    }
    /// The r-th derivative of φ at t (r ≤ 3).
    pub fn derivative_at(&self, t: f64, r: u32) -> f64 {
        fourier::eval(&self.coeffs, self.period, t, r.min(3))
    }
    /// n samples (t, φ, σ) over one period, t in [0, T].
    pub fn sample(&self, n: usize) -> Vec<(f64, f64, f64)> {
        let n = n.max(2);
        (0..n)
            .map(|j| {
                let t = j as f64 * self.period / (n - 1) as f64;
                (t, self.phi_at(t), self.sigma_at(t))
            })
            .collect()
    }
    /// The same orbit on another number of nodes (for refinement studies).
    pub fn resampled(&self, nodes: usize) -> Vec<f64> {
        fourier::resample(&self.coeffs, self.period, nodes)
    }

    /// Floquet multipliers by collocation of the variational equation.
    pub fn floquet(&self, opts: &OrbitOptions) -> Result<Floquet, OrbitError> {
        opts.validate()?;
        let f = field_of(&self.params)?;
        let raw = floquet::monodromy(
            &f,
            &self.coeffs,
            self.period,
            opts.floquet_intervals,
            opts.floquet_degree,
        )
        .map_err(|e| {
            OrbitError::Floquet(match e {
                floquet::FloquetFailure::DelayNotShorter => format!(
                    "the delay τ = {} s is not shorter than the period T = {:.6} s \
                     (only τ < T is supported)",
                    f.tau_p.max(f.tau_d),
                    self.period
                ),
                floquet::FloquetFailure::Singular => "the collocation matrix is singular".into(),
                floquet::FloquetFailure::Eigen => {
                    "the eigenvalue iteration of the monodromy matrix did not converge".into()
                }
            })
        })?;
        let mu = raw.multipliers;
        let (it, trivial) = mu
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1 - 1.0)
                    .norm()
                    .partial_cmp(&(b.1 - 1.0).norm())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .map(|(i, z)| (i, *z))
            .ok_or_else(|| OrbitError::Floquet("no multipliers".into()))?;
        let dominant = mu
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != it)
            .map(|(_, z)| *z)
            .max_by(|a, b| {
                a.norm()
                    .partial_cmp(&b.norm())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(Complex64::new(0.0, 0.0));
        let max_nontrivial = dominant.norm();
        Ok(Floquet {
            trivial,
            trivial_error: (trivial - 1.0).norm(),
            max_nontrivial,
            dominant,
            neutral_max: raw.neutral_max,
            stable: max_nontrivial < 1.0 && raw.neutral_max < 1.0,
            multipliers: mu,
        })
    }

    /// Integrate the full neutral DDE (3.4.3) with the general solver from the orbit's own
    /// history on [−τ, 0] for `periods` periods, and return the largest |φ_sim − φ_orbit|
    /// in each period: the check that the orbit is a solution (for an unstable orbit the
    /// deviation grows by the largest multiplier per period).
    pub fn deviation_by_simulation(&self, periods: usize) -> Result<Vec<f64>, OrbitError> {
        if !(1..=1000).contains(&periods) {
            return Err(invalid("periods", periods, "1..=1000"));
        }
        use crate::simulate::{History, SimProblem};
        let orbit = self.clone();
        // the orbit's own history on [−τ, 0]: φ, σ = φ′ and σ′ from its Fourier series
        let hist = History::function(move |t, x, dx| {
            x.iter_mut().for_each(|v| *v = 0.0);
            dx.iter_mut().for_each(|v| *v = 0.0);
            x[0] = orbit.sigma_at(t);
            x[1] = orbit.phi_at(t);
            dx[0] = orbit.derivative_at(t, 2);
            dx[1] = x[0];
        });
        let x0 = [self.sigma_at(0.0), self.phi_at(0.0), 0.0, 0.0, 0.0];
        let t_end = periods as f64 * self.period;
        let sim = SimProblem::new(crate::ModelKind::DelayedPd, &self.params)
            .method(Method::Dop853)
            .tolerances(1e-11, 1e-13)
            .t_end(t_end)
            .stop_at_fall(false)
            .initial_state(x0)
            .history(hist)
            .solve()?;
        let sol = &sim.solution;
        let mut out = vec![0.0f64; periods];
        let per = 64;
        let mut x = [0.0; 5];
        for k in 0..periods {
            for j in 1..=per {
                let t = (k as f64 + j as f64 / per as f64) * self.period;
                sol.eval(t.min(sol.t_final()), &mut x)
                    .map_err(SimError::from)?;
                out[k] = out[k].max((x[1] - self.phi_at(t)).abs());
            }
        }
        Ok(out)
    }
}
