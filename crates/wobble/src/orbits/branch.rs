//! Continuation of the orbit branches from the Hopf points (pseudo-arclength), their
//! events and the sub-/supercritical verdict.

use super::corrector::*;
use super::error::{invalid, OrbitError};
use super::hopf::*;
use super::options::*;
use super::orbit::*;
use crate::params::Params;
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// The inner product of the continuation: rms in φ, T relative to T_H, the parameter
/// relative to its scale.
#[derive(Debug, Clone, Copy)]
struct Metric {
    n: usize,
    t_scale: f64,
    v_scale: f64,
}

impl Metric {
    /// The weights w with ⟨a, b⟩ = Σ w_i a_i b_i.
    fn weights(&self) -> Vec<f64> {
        let mut w = vec![1.0 / self.n as f64; self.n];
        w.push(1.0 / (self.t_scale * self.t_scale));
        w.push(1.0 / (self.v_scale * self.v_scale));
        w
    }
}

fn flat(u: &Point) -> Vec<f64> {
    let mut v = u.phi.clone();
    v.push(u.period);
    v.push(u.value);
    v
}

/// The orbit near a Hopf point whose critical-mode amplitude ⟨φ, √2 cos ωt⟩_rms is `a`
/// (≈ a/√2·… so that max |φ| ≈ a for small a), with the parameter free: the point of
/// the branch at that amplitude.
pub fn orbit_near_hopf(
    base: &Params,
    hopf: &HopfPoint,
    a: f64,
    opts: &OrbitOptions,
) -> Result<(Orbit, f64), OrbitError> {
    opts.validate()?;
    if !(a.is_finite() && a > 0.0 && a < 1.0) {
        return Err(invalid("amplitude", a, "a small amplitude in (0, 1) rad"));
    }
    let n = opts.nodes;
    let w = hopf.omega;
    let th = hopf.period;
    let mode: Vec<f64> = (0..n)
        .map(|j| (w * j as f64 * th / n as f64).cos())
        .collect();
    let phi0: Vec<f64> = mode.iter().map(|c| a * c).collect();
    let cor = Corrector {
        base,
        param: Some(hopf.param),
        tol: opts.newton_tol,
        max_iter: opts.max_newton,
    };
    // (2/N) Σ cos(ω t_j) φ_j = a: the first cosine coefficient
    let mut v: Vec<f64> = mode.iter().map(|c| 2.0 * c / n as f64).collect();
    v.push(0.0);
    v.push(0.0);
    let u = Point {
        phi: phi0.clone(),
        period: th,
        value: hopf.value,
    };
    let (u, res, it) = cor
        .solve(u, &phi0, Some((&v, a)))
        .map_err(|f| failure_error(f, "orbit near the Hopf point"))?;
    let p = with_parameter(hopf.param, base, u.value)?;
    Ok((Orbit::new(p, u.period, u.phi, res, it), u.value))
}

/// One orbit of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// The parameter value.
    pub value: f64,
    /// The orbit.
    pub orbit: Orbit,
    /// Its multipliers (if computed).
    pub floquet: Option<Floquet>,
}

impl BranchPoint {
    /// max |φ| \[rad\].
    pub fn amplitude(&self) -> f64 {
        self.orbit.amplitude
    }
    /// Period \[s\].
    pub fn period(&self) -> f64 {
        self.orbit.period
    }
    /// Stable (if the multipliers are known).
    pub fn stable(&self) -> Option<bool> {
        self.floquet.as_ref().map(|f| f.stable)
    }
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Stop {
    /// The branch left the requested range.
    LeftRange {
        /// The parameter value where the branch ended.
        value: f64,
    },
    /// The point limit was reached.
    MaxPoints {
        /// The parameter value where the branch ended.
        value: f64,
    },
    /// The period grew past the limit (a homoclinic/heteroclinic approach).
    PeriodBlowUp {
        /// The parameter value where the branch ended.
        value: f64,
        /// The period T \[s\].
        period: f64,
    },
    /// max |φ| reached π/2: the orbit passes through a fall.
    Fall {
        /// The parameter value where the branch ended.
        value: f64,
        /// max |φ| \[rad\].
        amplitude: f64,
    },
    /// Newton failed even at the smallest step.
    NewtonFailed {
        /// The parameter value where the branch ended.
        value: f64,
        /// The last step size tried.
        step: f64,
        /// What went wrong.
        detail: String,
    },
    /// The multipliers could not be computed.
    MultipliersFailed {
        /// The parameter value where the branch ended.
        value: f64,
        /// What went wrong.
        detail: String,
    },
    /// |d̃| ≥ 1 reached: the neutral difference operator is unstable beyond.
    NeutralUnstable {
        /// The parameter value where the branch ended.
        value: f64,
        /// d̃ = α_V θ_a d (3.4.14).
        d_tilde: f64,
    },
    /// The amplitude returned to zero (the branch ends on another Hopf point).
    BackToEquilibrium {
        /// The parameter value where the branch ended.
        value: f64,
    },
    /// The orbit is no longer resolved by the meshes (Fourier tail or trivial multiplier
    /// beyond their limits): more nodes/intervals are needed to go on.
    Unresolved {
        /// The parameter value where the branch ended.
        value: f64,
        /// What went wrong.
        detail: String,
    },
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::LeftRange { value } => write!(f, "left the requested range after {value:.6}"),
            Stop::MaxPoints { value } => write!(f, "point limit reached at {value:.6}"),
            Stop::PeriodBlowUp { value, period } => {
                write!(
                    f,
                    "period blows up (T = {period:.4} s) at {value:.6}: orbit lost"
                )
            }
            Stop::Fall { value, amplitude } => write!(
                f,
                "max |φ| = {amplitude:.4} rad reaches π/2 at {value:.6}: the orbit passes a fall"
            ),
            Stop::NewtonFailed {
                value,
                step,
                detail,
            } => write!(
                f,
                "orbit lost after {value:.6}: Newton failed at step {step:.1e} ({detail})"
            ),
            Stop::MultipliersFailed { value, detail } => {
                write!(f, "multipliers failed at {value:.6}: {detail}")
            }
            Stop::NeutralUnstable { value, d_tilde } => write!(
                f,
                "|d̃| = {:.4} ≥ 1 at {value:.6}: the neutral difference operator is unstable \
                 beyond",
                d_tilde.abs()
            ),
            Stop::BackToEquilibrium { value } => {
                write!(
                    f,
                    "amplitude back to zero at {value:.6} (another Hopf point)"
                )
            }
            Stop::Unresolved { value, detail } => {
                write!(f, "orbit no longer resolved at {value:.6}: {detail}")
            }
        }
    }
}

/// Sub- or supercritical.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criticality {
    /// Small orbits exist where the equilibrium is unstable: a soft loss of stability.
    Supercritical,
    /// Small orbits exist where the equilibrium is stable: a hard loss of stability.
    Subcritical,
    /// Not decided (too few small orbits, or a degenerate bend).
    Undetermined,
}

/// The verdict at a Hopf point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfVerdict {
    /// Sub- or supercritical.
    pub criticality: Criticality,
    /// κ of Δparam ≈ κ A² (A = max |φ|), from the small orbits; its sign is the side the
    /// branch bends to.
    pub kappa: Option<f64>,
    /// +1 if the equilibrium is unstable above the Hopf value, −1 if below.
    pub unstable_side: f64,
    /// Stability of the first (smallest) orbit.
    pub first_orbit_stable: Option<bool>,
}

/// What happens to an orbit along a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum EventKind {
    /// The branch turns back in the parameter (a multiplier passes +1 there).
    Fold,
    /// A real multiplier passes +1 while the branch goes on: for this φ → −φ symmetric
    /// system, a symmetry-breaking pitchfork of orbits.
    MultiplierPlusOne,
    /// A real multiplier passes −1: period doubling.
    PeriodDoubling,
    /// A complex pair leaves the unit circle: a torus (Neimark–Sacker) bifurcation.
    Torus,
}

impl EventKind {
    /// A short description.
    pub fn label(self) -> &'static str {
        match self {
            EventKind::Fold => "fold of orbits",
            EventKind::MultiplierPlusOne => {
                "multiplier through +1 (symmetry-breaking pitchfork of orbits)"
            }
            EventKind::PeriodDoubling => "multiplier through −1 (period doubling)",
            EventKind::Torus => "complex multipliers leave the unit circle (torus bifurcation)",
        }
    }
}

/// A change along the branch located between two computed orbits (linear interpolation).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchEvent {
    /// What happens.
    pub kind: EventKind,
    /// Parameter value (interpolated).
    pub value: f64,
    /// max |φ| there (interpolated).
    pub amplitude: f64,
    /// Whether the orbits become stable (true) or unstable (false) beyond it.
    pub becomes_stable: bool,
}

fn events(points: &[BranchPoint]) -> Vec<BranchEvent> {
    let mut out = Vec::new();
    for k in 1..points.len() {
        let (a, b) = (&points[k - 1], &points[k]);
        // folds: the parameter turns
        if k + 1 < points.len() {
            let c = &points[k + 1];
            if (b.value - a.value) * (c.value - b.value) < 0.0 {
                out.push(BranchEvent {
                    kind: EventKind::Fold,
                    value: b.value,
                    amplitude: b.amplitude(),
                    becomes_stable: c.stable().unwrap_or(false),
                });
            }
        }
        let (Some(fa), Some(fb)) = (&a.floquet, &b.floquet) else {
            continue;
        };
        let (ma, mb) = (fa.max_nontrivial, fb.max_nontrivial);
        if (ma < 1.0) == (mb < 1.0) {
            continue;
        }
        let s = (1.0 - ma) / (mb - ma);
        let value = a.value + s * (b.value - a.value);
        let amplitude = a.amplitude() + s * (b.amplitude() - a.amplitude());
        let z = if mb > ma { fb.dominant } else { fa.dominant };
        let kind = if z.im.abs() > 1e-6 * z.norm().max(1e-300) {
            EventKind::Torus
        } else if z.re < 0.0 {
            EventKind::PeriodDoubling
        } else {
            EventKind::MultiplierPlusOne
        };
        // a +1 crossing at a turning point is the fold itself
        let at_fold = kind == EventKind::MultiplierPlusOne
            && out.iter().any(|e: &BranchEvent| {
                e.kind == EventKind::Fold
                    && (e.value - value).abs() <= (b.value - a.value).abs() * 2.0 + 1e-12
            });
        if !at_fold {
            out.push(BranchEvent {
                kind,
                value,
                amplitude,
                becomes_stable: mb < 1.0,
            });
        }
    }
    out
}

/// A branch of periodic orbits from one Hopf point.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitBranch {
    /// Where it starts.
    pub hopf: HopfPoint,
    /// The orbits, in continuation order.
    pub points: Vec<BranchPoint>,
    /// Why it ended.
    pub stop: Stop,
    /// Sub-/supercritical.
    pub verdict: HopfVerdict,
    /// Folds and multiplier crossings along the branch.
    pub events: Vec<BranchEvent>,
}

/// Continue the branch of periodic orbits born at `hopf`, within [lo, hi].
pub fn continue_branch(
    base: &Params,
    hopf: &HopfPoint,
    lo: f64,
    hi: f64,
    opts: &ContinuationOptions,
) -> Result<OrbitBranch, OrbitError> {
    opts.validate()?;
    let n = opts.orbit.nodes;
    let param = hopf.param;
    let metric = Metric {
        n,
        t_scale: hopf.period,
        v_scale: hopf.value.abs().max(1e-2),
    };
    let wts = metric.weights();
    let cor = Corrector {
        base,
        param: Some(param),
        tol: opts.orbit.newton_tol,
        max_iter: opts.orbit.max_newton,
    };
    let u0 = Point {
        phi: vec![0.0; n],
        period: hopf.period,
        value: hopf.value,
    };
    // tangent at the Hopf point: the critical mode √2 cos ωt (unit rms)
    let mut tangent: Vec<f64> = (0..n)
        .map(|j| 2f64.sqrt() * (hopf.omega * j as f64 * hopf.period / n as f64).cos())
        .collect();
    tangent.push(0.0);
    tangent.push(0.0);
    let mut prev = flat(&u0);
    let mut ds = opts.initial_step;
    let mut points: Vec<BranchPoint> = Vec::new();
    let stop;
    let last_value = |pts: &Vec<BranchPoint>| pts.last().map_or(hopf.value, |p| p.value);
    loop {
        if points.len() >= opts.max_points {
            stop = Stop::MaxPoints {
                value: last_value(&points),
            };
            break;
        }
        let pred: Vec<f64> = prev.iter().zip(&tangent).map(|(a, t)| a + ds * t).collect();
        let v: Vec<f64> = tangent.iter().zip(&wts).map(|(t, w)| t * w).collect();
        let target: f64 = v.iter().zip(&pred).map(|(a, b)| a * b).sum();
        let guess = Point {
            phi: pred[..n].to_vec(),
            period: pred[n],
            value: pred[n + 1],
        };
        // the parameter may leave its valid range in the predictor: that is a stop too
        match cor.solve(guess.clone(), &guess.phi, Some((&v, target))) {
            Ok((u, res, it)) => {
                if u.value < lo || u.value > hi {
                    stop = Stop::LeftRange {
                        value: last_value(&points),
                    };
                    break;
                }
                let p = with_parameter(param, base, u.value)?;
                let dt = d_tilde_of(&p);
                if dt.abs() >= 1.0 {
                    stop = Stop::NeutralUnstable {
                        value: u.value,
                        d_tilde: dt,
                    };
                    break;
                }
                let orbit = Orbit::new(p, u.period, u.phi.clone(), res, it);
                if orbit.amplitude >= FRAC_PI_2 {
                    stop = Stop::Fall {
                        value: u.value,
                        amplitude: orbit.amplitude,
                    };
                    break;
                }
                if u.period > opts.max_period_factor * hopf.period {
                    stop = Stop::PeriodBlowUp {
                        value: u.value,
                        period: u.period,
                    };
                    break;
                }
                if points.len() > 2 && orbit.amplitude < 0.3 * opts.initial_step {
                    stop = Stop::BackToEquilibrium { value: u.value };
                    break;
                }
                if orbit.tail > opts.max_tail {
                    stop = Stop::Unresolved {
                        value: u.value,
                        detail: format!(
                            "Fourier tail {:.1e} > {:.0e} with {} nodes (T = {:.4} s)",
                            orbit.tail, opts.max_tail, n, u.period
                        ),
                    };
                    break;
                }
                // the monodromy mesh grows with the period, so that h stays about T_H/L
                let mut fo = opts.orbit.clone();
                fo.floquet_intervals = ((fo.floquet_intervals as f64 * u.period / hopf.period)
                    .ceil() as usize)
                    .clamp(fo.floquet_intervals, 400);
                let floquet = if opts.multipliers {
                    match orbit.floquet(&fo) {
                        Ok(f) if f.trivial_error > opts.max_trivial_error => {
                            stop = Stop::Unresolved {
                                value: u.value,
                                detail: format!(
                                    "trivial multiplier off 1 by {:.1e} > {:.0e} \
                                     (T = {:.4} s, {} intervals)",
                                    f.trivial_error,
                                    opts.max_trivial_error,
                                    u.period,
                                    fo.floquet_intervals
                                ),
                            };
                            break;
                        }
                        Ok(f) => Some(f),
                        Err(e) => {
                            stop = Stop::MultipliersFailed {
                                value: u.value,
                                detail: e.to_string(),
                            };
                            break;
                        }
                    }
                } else {
                    None
                };
                let now = flat(&u);
                let sec: Vec<f64> = now.iter().zip(&prev).map(|(a, b)| a - b).collect();
                let norm = sec
                    .iter()
                    .zip(&wts)
                    .map(|(s, w)| w * s * s)
                    .sum::<f64>()
                    .sqrt();
                if norm > 0.0 {
                    tangent = sec.iter().map(|s| s / norm).collect();
                }
                prev = now;
                points.push(BranchPoint {
                    value: u.value,
                    orbit,
                    floquet,
                });
                if it <= 3 {
                    ds = (ds * 1.5).min(opts.max_step);
                } else if it >= 7 {
                    ds = (ds * 0.7).max(opts.min_step);
                }
            }
            Err(Failure::Error(OrbitError::Param { value, source, .. })) => {
                // the predictor left the parameter's valid range
                let _ = source;
                if ds > opts.min_step {
                    ds *= 0.5;
                    continue;
                }
                stop = Stop::LeftRange { value };
                break;
            }
            Err(Failure::Error(e)) => return Err(e),
            Err(f) => {
                if ds > opts.min_step * 1.000001 {
                    ds = (ds * 0.5).max(opts.min_step);
                    continue;
                }
                stop = Stop::NewtonFailed {
                    value: last_value(&points),
                    step: ds,
                    detail: match f {
                        Failure::Singular => "singular Newton matrix".into(),
                        Failure::NoConvergence {
                            iterations,
                            residual,
                        } => format!("{iterations} iterations, residual {residual:.2e}"),
                        Failure::Error(e) => e.to_string(),
                    },
                };
                break;
            }
        }
    }
    let verdict = verdict(hopf, &points);
    Ok(OrbitBranch {
        events: events(&points),
        hopf: hopf.clone(),
        points,
        stop,
        verdict,
    })
}

fn verdict(hopf: &HopfPoint, points: &[BranchPoint]) -> HopfVerdict {
    let unstable_side = hopf.crossing_speed.signum();
    let small: Vec<&BranchPoint> = points.iter().filter(|p| p.amplitude() <= 0.05).collect();
    let use_pts: Vec<&BranchPoint> = if small.is_empty() {
        points.iter().take(1).collect()
    } else {
        small
    };
    let (num, den) = use_pts.iter().fold((0.0, 0.0), |(a, b), p| {
        let a2 = p.amplitude() * p.amplitude();
        (a + (p.value - hopf.value) * a2, b + a2 * a2)
    });
    let kappa = (den > 0.0).then(|| num / den);
    let criticality = match kappa {
        Some(k) if k.abs() > 1e-9 * hopf.value.abs().max(1.0) && hopf.crossing_speed != 0.0 => {
            if k.signum() == unstable_side {
                Criticality::Supercritical
            } else {
                Criticality::Subcritical
            }
        }
        _ => Criticality::Undetermined,
    };
    HopfVerdict {
        criticality,
        kappa,
        unstable_side,
        first_orbit_stable: points.first().and_then(|p| p.stable()),
    }
}

/// All Hopf points in [from, to] and the branch from each.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// The scan.
    pub scan: HopfScan,
    /// One branch per Hopf point.
    pub branches: Vec<OrbitBranch>,
}

/// Scan [from, to] for Hopf points and continue the orbit branch from each, staying in
/// the range.
pub fn continue_orbits(
    base: &Params,
    param: ContinuationParameter,
    from: f64,
    to: f64,
    opts: &ContinuationOptions,
) -> Result<Continuation, OrbitError> {
    opts.validate()?;
    let scan = hopf_points(base, param, from, to, opts.scan)?;
    if scan.points.is_empty() {
        let ends: Vec<String> = [scan.samples.first(), scan.samples.last()]
            .into_iter()
            .flatten()
            .map(|(v, z)| match z {
                Some(z) => format!("Re λ = {:+.4} at {v}", z.re),
                None => format!("skipped (|d̃| ≥ 1) at {v}"),
            })
            .collect();
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from,
            to,
            detail: format!(
                "the rightmost pair does not cross the imaginary axis ({})",
                ends.join(", ")
            ),
        });
    }
    let (lo, hi) = (from.min(to), from.max(to));
    // one branch per Hopf point, independent of each other: through the executor (in
    // parallel, results in scan order, the first error in scan order wins)
    let branches = crate::executor::map(scan.points.len(), &|k| {
        continue_branch(base, &scan.points[k], lo, hi, opts)
    })
    .into_iter()
    .collect::<Result<Vec<_>, _>>()?;
    Ok(Continuation { scan, branches })
}
