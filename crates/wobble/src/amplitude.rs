//! The steady oscillation of φ against a parameter, by brute-force simulation, in forward and
//! backward sweeps: the cross-check of the periodic orbits, and where hysteresis shows.
//!
//! ```no_run
//! use wobble::amplitude::{amplitude_sweep, AmplitudeOptions};
//! use wobble::sweep::SweepAxis;
//! use wobble::{cases, ModelKind};
//! let spec = AmplitudeOptions::new(
//!     ModelKind::DelayedPd,
//!     cases::get("E.4")?.params,
//!     SweepAxis::new("V", 0.5, 8.0, 60)?,
//! )?;
//! let s = amplitude_sweep(&spec, &|_, _| {})?;
//! for (f, b) in s.forward.iter().zip(s.backward.iter().rev()) {
//!     println!("V = {}: forward {:?}, backward {:?}", f.value, f.steady, b.steady);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Method
//! At each value of the parameter the model is integrated in windows of
//! [`SteadyOptions::window`] seconds; the amplitude of a window is max |φ| over it (dense
//! output, 2000 samples a window). Integration stops
//! - with [`Steady::Oscillating`] once the time is at least [`SteadyOptions::min_time`] and
//!   two successive windows' amplitudes differ by less than [`SteadyOptions::rel_change`];
//! - with [`Steady::Decayed`] once (after `min_time`) the amplitude is below
//!   [`SteadyOptions::decay_level`] and not growing;
//! - with [`Steady::Fell`] at the fall |φ| = π/2 (terminal event: a diverging run stops);
//! - with [`Steady::Transient`] at [`SteadyOptions::max_time`] otherwise (still growing or
//!   decaying slowly — typical right next to a bifurcation).
//!
//! **Continuation.** The *forward* sweep visits the values in increasing order, the
//! *backward* sweep in decreasing order. Each run starts from the previous run's final state
//! with the previous run's last τ seconds (the longest lag's, with several) as its initial
//! history (the dense output of the last window, at the previous parameter value): the rider keeps moving as the parameter
//! changes. If the carried motion has decayed (amplitude below `decay_level`), a kick
//! [`SteadyOptions::kick`] is added to σ so that an equilibrium that has lost stability is
//! left; the kick is small against any limit cycle, so a coexisting large cycle is not
//! reached from it — which is what makes hysteresis visible. The first run of each sweep,
//! and the run after a fall, start from the base parameters' initial conditions with the
//! straight-line history of Appendix E.
//!
//! **Several lags.** The skater with separate reflex delays τ_P ≠ τ_D (neutral at τ_D only)
//! and the one with a uniform delay window (its edges τ ∓ w/2, retarded) run as `simulate`
//! runs them, by `wobble_ode::solve_multi_delay`, window after window, each window's history
//! the last window (so a window is at least the longest lag). Under Hale's solution a window
//! ends on a breakpoint of the neutral lag — whole multiples of τ for one delay, of τ_D for
//! separate ones — so that it ends with the right limit of the jump there and the next window
//! carries the chain of jumps on; the window's edges are retarded, nothing jumps and the
//! windows are as given. (The gamma kernel's skater is an ODE with n extra states: its windows
//! carry the state alone.) A sweep with τ_P = τ_D = τ is the one-delay sweep bit for bit.
//!
//! The linear stability changes along the axis ([`linear_crossings`]) are located by
//! sampling the verdict of [`crate::sweep::evaluate`] and bisecting each change.
//!
//! ## Requirements
//! A controlled model (`pd` or `delayed-pd`); every value of the axis valid parameters.
//!
//! ## Reference
//! B. Várszegi, MSc thesis, BME 2013, §3.4, Appendix E (case E.4's limit cycle).

use crate::basin::BasinError;
use crate::executor::Progress;
use crate::linear::Verdict;
use crate::model::{AnyModel, EquationsOfMotion, ModelKind};
use crate::params::Params;
use crate::simulate::window::{window, Start};
use crate::sweep::{self, SweepAxis};
use crate::Groups;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use wobble_ode::{Method, Options, Solution};

/// How long to integrate and when an oscillation counts as steady.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct SteadyOptions {
    /// Length of one measuring window \[s\] (default 10; at least τ, and at least the
    /// longest lag: max(τ_P, τ_D) with separate delays, τ + w/2 with a delay window).
    pub window: f64,
    /// Shortest integration per value before a verdict \[s\] (default 40).
    pub min_time: f64,
    /// Longest integration per value \[s\] (default 300).
    pub max_time: f64,
    /// Two windows agree when their amplitudes differ by less than this fraction (0.01).
    pub rel_change: f64,
    /// An amplitude below this is "decayed to 0" \[rad\] (default 1e-4).
    pub decay_level: f64,
    /// Added to σ [rad/s] at the start of a run whose carried motion has decayed (1e-3).
    pub kick: f64,
    /// Relative tolerance (1e-8).
    pub rtol: f64,
    /// Absolute tolerance (1e-10).
    pub atol: f64,
    /// Runge–Kutta pair (DOP853).
    #[serde(serialize_with = "ser_method")]
    pub method: Method,
    /// Which solution of the neutral delayed skater a kick starts
    /// ([`crate::simulate::SimOptions::solution`]; default Hale's).
    pub solution: wobble_ode::SolutionConcept,
}

fn ser_method<S: serde::Serializer>(m: &Method, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(m.name())
}

impl Default for SteadyOptions {
    fn default() -> Self {
        SteadyOptions {
            window: 10.0,
            min_time: 40.0,
            max_time: 300.0,
            rel_change: 0.01,
            decay_level: 1e-4,
            kick: 1e-3,
            rtol: 1e-8,
            atol: 1e-10,
            method: Method::Dop853,
            solution: wobble_ode::SolutionConcept::Hale,
        }
    }
}

impl SteadyOptions {
    /// Check the settings: each against its declaration
    /// ([`SteadyOptions::declarations`](crate::options::Declared::declarations)), then the
    /// rules between them and the delay τ (a window of at least τ; the longest run at least
    /// the window and the shortest).
    pub fn validate(&self, tau: f64) -> Result<(), BasinError> {
        crate::options::check_all(self).map_err(BasinError::from)?;
        let bad = |field: &'static str, v: f64, allowed: String| {
            Err(BasinError::InvalidOption {
                field,
                value: crate::fmt::num(v).to_string(),
                allowed,
            })
        };
        if self.window < tau {
            return bad(
                "window",
                self.window,
                format!("the window must be at least τ = {} s", crate::fmt::num(tau)),
            );
        }
        if self.max_time < self.window || self.max_time < self.min_time {
            return bad(
                "max_time",
                self.max_time,
                "must be at least the window and min_time".into(),
            );
        }
        Ok(())
    }
}

/// The options of an amplitude sweep, declared once ([`crate::options`]): `wobble
/// amplitude`'s arguments, `wobble.amplitude`'s and `wobble.distributed.amplitude`'s
/// keywords, `run.json`.
impl crate::options::Declared for SteadyOptions {
    const ANALYSIS: &'static str = "amplitude";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &STEADY_OPTIONS
    }
}

/// The most values an amplitude sweep takes (each a settled simulation, forward and back).
pub const MAX_SWEEP_POINTS: usize = 100_000;

/// How many values of the swept parameter an amplitude sweep takes (`--points`, Python's
/// `points=`), declared once ([`crate::options`]) as a second set of the amplitude
/// analysis: the parameter and its ends have no default, the number of values has.
#[derive(derive_setters::Setters, Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SweepPoints {
    /// Equally spaced values from the first to the last, 2 ≤ points ≤ [`MAX_SWEEP_POINTS`].
    pub points: usize,
}

impl Default for SweepPoints {
    fn default() -> Self {
        SweepPoints { points: 60 }
    }
}

impl crate::options::Declared for SweepPoints {
    const ANALYSIS: &'static str = "amplitude";
    const SET: &'static str = "amplitude.points";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &SWEEP_POINTS
    }
}

static SWEEP_POINTS: [crate::options::Decl<SweepPoints>; 1] = {
    use crate::options::count_option;
    [count_option!(
        "points",
        points as usize,
        2,
        MAX_SWEEP_POINTS as u64,
        "",
        "Number of values of the swept parameter, from the first to the last"
    )]
};

static STEADY_OPTIONS: [crate::options::Decl<SteadyOptions>; 10] = {
    use crate::options::{choice_option, real_option, solution_option, Kind, ATOL_DOC, RTOL_DOC};
    const MAX_TIME: f64 = 1e5;
    [
        real_option!(
            "window",
            window,
            Kind::above(0.0, MAX_TIME),
            "s",
            "Measuring window: the amplitude is max |φ| over one window (at least the longest lag: τ, max(τ_P, τ_D) or τ + w/2)"
        ),
        real_option!(
            "min_time",
            min_time,
            Kind::closed(0.0, MAX_TIME),
            "s",
            "Shortest integration per value"
        ),
        real_option!(
            "max_time",
            max_time,
            Kind::above(0.0, MAX_TIME),
            "s",
            "Longest integration per value (at least window and min_time)"
        ),
        real_option!(
            "rel_change",
            rel_change,
            Kind::above(0.0, f64::INFINITY),
            "",
            "Relative change between two windows below which the oscillation is steady"
        ),
        real_option!(
            "decay_level",
            decay_level,
            Kind::above(0.0, f64::INFINITY),
            "rad",
            "Amplitude below which the motion has decayed to straight running"
        ),
        real_option!(
            "kick",
            kick,
            Kind::closed(0.0, crate::params::MAX_MAGNITUDE),
            "rad/s",
            "Kick added to σ when the carried motion has decayed"
        ),
        real_option!("rtol", rtol, Kind::open(0.0, 1.0), "", RTOL_DOC),
        real_option!("atol", atol, Kind::below(0.0, 1.0), "", ATOL_DOC),
        choice_option!(
            "method",
            method,
            Method,
            &["dop853", "dopri5", "radau5", "auto"],
            "Integrator: dop853, dopri5, radau5 (implicit: damped trucks at small c_t are stiff) or auto (radau5 when the model is stiff, else dop853)"
        ),
        solution_option!(solution),
    ]
};

/// What the motion settled to at one value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "state", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Steady {
    /// Back to straight-line motion: amplitude below the decay level.
    Decayed,
    /// A steady oscillation (limit cycle) of amplitude max |φ| = `amplitude`.
    Oscillating {
        /// max |φ| \[rad\].
        amplitude: f64,
    },
    /// Neither by the end: the last window's amplitude and its ratio to the window before.
    Transient {
        /// max |φ| \[rad\].
        amplitude: f64,
        /// Its ratio to the amplitude of the window before.
        ratio: f64,
    },
    /// |φ| = π/2 at time `t` of this run.
    Fell {
        /// The time of this run \[s\].
        t: f64,
    },
    /// The integrator gave up at time `t` (message in the warnings).
    Failed {
        /// The time of this run \[s\].
        t: f64,
    },
}

impl Steady {
    /// `decayed`, `oscillating`, `transient`, `fell` or `failed`.
    pub fn name(&self) -> &'static str {
        match self {
            Steady::Decayed => "decayed",
            Steady::Oscillating { .. } => "oscillating",
            Steady::Transient { .. } => "transient",
            Steady::Fell { .. } => "fell",
            Steady::Failed { .. } => "failed",
        }
    }
    /// The amplitude: 0 when decayed, the last window's when oscillating or transient,
    /// NaN after a fall or failure.
    pub fn amplitude(&self) -> f64 {
        match *self {
            Steady::Decayed => 0.0,
            Steady::Oscillating { amplitude } | Steady::Transient { amplitude, .. } => amplitude,
            Steady::Fell { .. } | Steady::Failed { .. } => f64::NAN,
        }
    }
}

/// Sweep direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepDirection {
    /// Increasing parameter.
    Forward,
    /// Decreasing parameter.
    Backward,
}

impl SweepDirection {
    /// `forward` or `backward`.
    pub fn name(self) -> &'static str {
        match self {
            SweepDirection::Forward => "forward",
            SweepDirection::Backward => "backward",
        }
    }
}

/// One value of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AmplitudePoint {
    /// Index along the axis.
    pub index: usize,
    /// The parameter value.
    pub value: f64,
    /// What the motion settled to.
    pub steady: Steady,
    /// The previous window's amplitude (NaN if there was none).
    pub previous: f64,
    /// Period of the oscillation from the upward zero crossings of φ in the last window
    /// \[s\] (NaN when fewer than two).
    pub period: f64,
    /// Time integrated at this value \[s\].
    pub time: f64,
    /// Whether the run started from the previous run's state (false: fresh start).
    pub continued: bool,
    /// Whether the kick was added at the start.
    pub kicked: bool,
    /// The linear verdict of straight-line motion at this value.
    pub verdict: Option<Verdict>,
    /// d̃ = α_V θ_a D/s_t (3.4.14).
    pub d_tilde: f64,
}

/// What to sweep.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AmplitudeOptions {
    /// The model (pd or delayed-pd).
    pub model: ModelKind,
    /// Parameters and the initial conditions of fresh starts.
    pub base: Params,
    /// The parameter and its values.
    pub axis: SweepAxis,
    /// Integration and steadiness settings.
    pub settle: SteadyOptions,
}

impl AmplitudeOptions {
    /// A sweep with the default settings.
    pub fn new(model: ModelKind, base: Params, axis: SweepAxis) -> Result<Self, BasinError> {
        crate::capability::require(crate::capability::Analysis::Amplitude, model, &base)?;
        Ok(AmplitudeOptions {
            model,
            base,
            axis,
            settle: SteadyOptions::default(),
        })
    }

    /// Validated parameters at index i.
    pub fn params_at(&self, i: usize) -> Result<Params, BasinError> {
        let mut p = self.base;
        let v = self.axis.value(i);
        let bad = |reason: String| BasinError::InvalidOption {
            field: "axis",
            value: format!("{} = {v}", self.axis.key),
            allowed: reason,
        };
        if self.axis.key.starts_with("initial.") || Params::default().get(&self.axis.key).is_none()
        {
            return Err(bad(format!(
                "the swept key must be a parameter, one of {}",
                crate::params::KEYS.join(", ")
            )));
        }
        p.set(&self.axis.key, v).map_err(|e| bad(e.to_string()))?;
        p.validate().map_err(|e| bad(e.to_string()))?;
        Ok(p)
    }

    /// Check options and every value before simulating.
    pub fn validate(&self) -> Result<(), BasinError> {
        if self.axis.points > MAX_SWEEP_POINTS {
            return Err(BasinError::TooLarge {
                nx: self.axis.points,
                ny: 1,
                points: self.axis.points as u128,
                limit: MAX_SWEEP_POINTS,
            });
        }
        for i in 0..self.axis.points {
            let p = self.params_at(i)?;
            self.settle.validate(p.tau)?;
            // separate delays or a delay window: each window's history is the window
            // before, so a window is at least the longest lag
            let lag = self
                .model
                .effective(&p)
                .build(&p)
                .map_or(p.tau, |m| m.delay());
            if lag > p.tau && self.settle.window < lag {
                return Err(BasinError::InvalidOption {
                    field: "window",
                    value: crate::fmt::num(self.settle.window).to_string(),
                    allowed: format!(
                        "the window must be at least the longest lag, {} s at {} = {} (each \
                         window's history is the window before)",
                        crate::fmt::num(lag),
                        self.axis.key,
                        crate::fmt::num(self.axis.value(i))
                    ),
                });
            }
            crate::simulate::check_run_length(
                self.model,
                &p,
                self.settle.max_time,
                MAX_STORED_STEPS,
                "max_time",
                self.settle.method,
            )
            .map_err(BasinError::from)?;
        }
        Ok(())
    }
}

/// The stored steps one run of a sweep may take.
const MAX_STORED_STEPS: usize = 500_000;

/// Kind of a change of linear stability along the axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum CrossingKind {
    /// A real root crosses (λ = 0): the saddle-node line p̃ = 1 (3.4.11).
    SaddleNode,
    /// A complex pair crosses at ±iω [rad/s] (ω NaN when not known, τ = 0).
    Hopf {
        /// ω [rad/s].
        omega: f64,
    },
    /// |d̃| crosses 1: the neutral chain of roots crosses.
    Neutral,
}

/// A change of linear stability between two values of the axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearCrossing {
    /// Where (bisected to 1e-10 of the range).
    pub value: f64,
    /// What crosses.
    #[serde(flatten)]
    pub kind: CrossingKind,
    /// Whether straight motion is stable just above `value`.
    pub stable_above: bool,
}

/// A finished forward/backward sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct AmplitudeSweep {
    /// What was swept.
    pub spec: AmplitudeOptions,
    /// In increasing order of the parameter.
    pub forward: Vec<AmplitudePoint>,
    /// In decreasing order of the parameter (the order it was run).
    pub backward: Vec<AmplitudePoint>,
    /// The linear stability changes inside the range.
    pub crossings: Vec<LinearCrossing>,
    /// Warnings (|d̃| ≥ 1, failures, values that did not settle).
    pub warnings: Vec<String>,
}

impl AmplitudeSweep {
    /// Values where forward and backward disagree: one settled to straight motion or fell
    /// where the other oscillates, or both oscillate with amplitudes differing by more than
    /// 10 %. `(value, forward, backward)`.
    pub fn hysteresis(&self) -> Vec<(f64, Steady, Steady)> {
        let mut out = Vec::new();
        for f in &self.forward {
            let Some(b) = self.backward.iter().find(|b| b.index == f.index) else {
                continue;
            };
            let (a, c) = (f.steady.amplitude(), b.steady.amplitude());
            let differ = match (f.steady, b.steady) {
                (Steady::Transient { .. }, _) | (_, Steady::Transient { .. }) => false,
                (Steady::Failed { .. }, _) | (_, Steady::Failed { .. }) => false,
                (x, y) if x.name() != y.name() => true,
                (Steady::Oscillating { .. }, Steady::Oscillating { .. }) => {
                    (a - c).abs() > 0.1 * a.max(c)
                }
                _ => false,
            };
            if differ {
                out.push((f.value, f.steady, b.steady));
            }
        }
        out
    }
}

/// max |φ| of a window on 2000 dense samples and the accepted steps, and the period from
/// upward zero crossings of φ.
fn measure(sol: &Solution) -> (f64, f64) {
    let n = 2000;
    let tf = sol.t_final();
    let mut x = vec![0.0; sol.dim()];
    let mut m: f64 = 0.0;
    for i in 0..sol.t().len() {
        if let Some(s) = sol.state(i) {
            m = m.max(s[1].abs());
        }
    }
    let mut ups: Vec<f64> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..=n {
        let t = tf * k as f64 / n as f64;
        if sol.eval(t, &mut x).is_err() {
            continue;
        }
        m = m.max(x[1].abs());
        if let Some((t0, p0)) = prev {
            if p0 < 0.0 && x[1] >= 0.0 {
                ups.push(t0 + (t - t0) * (-p0) / (x[1] - p0));
            }
        }
        prev = Some((t, x[1]));
    }
    let period = if ups.len() >= 2 {
        (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
    } else {
        f64::NAN
    };
    (m, period)
}

/// The state carried between runs: the last window.
struct Carried {
    last: Solution,
    decayed: bool,
}

/// The length of the windows of one value: how a run is continued window after window.
///
/// Under Hale's solution (the default) the neutral delayed skater's state jumps at the
/// breakpoints of its neutral lag, t0 + kτ (x − d̃ σ(t − τ) is continuous, x itself is not:
/// a kick, or a start off the history's end, starts a chain of jumps). A window ending on
/// such a breakpoint ends with the right limit there (`wobble_ode` applies the jump at a
/// t_end that is a breakpoint) and keeps the left limit in its dense output, so the next
/// window, started from the right limit with that dense output as its history, makes the
/// next jump of the chain at its own t = τ exactly as one long run would. So:
///
/// - **one delay τ** (3.4.3): windows of whole multiples of τ, the nearest to
///   [`SteadyOptions::window`];
/// - **separate delays τ_P ≠ τ_D**: the jumps run along the neutral lag only — σ̇ is read
///   at t − τ_D; φ, σ at t − τ_P enter without a derivative, so a jump crossing τ_P only
///   kinks the motion (Hale's jump map of `solve_multi_delay` acts where a *neutral* lag is a
///   breakpoint). Windows of whole multiples of τ_D, the nearest to the window but at least
///   the longer delay (the previous window is the whole history). What is not carried:
///   the kinks t0 + kτ_D + jτ_P (j ≥ 1) of a window's own breakpoints that lie past its end
///   are no breakpoints of the next window (whose breakpoints start at its own t0), so its
///   step-size control steps over them. They come from the chain started at the value's
///   first window (the start off the history, or the kick), whose k-th link is d̃^k times
///   the first, and a window of 10 s holds 34 links of τ_D = 0.294 s; the first window has
///   every breakpoint of the run from its start (checked against one long run at a 10⁴
///   times tighter tolerance: `tests/all/amplitude_controllers.rs`; at E.4, d̃ = 0.11, the
///   chain has died out long before the sweep measures, so windows off the τ_D lattice
///   agree as closely there — the lattice is what keeps the carry exact while a chain is
///   alive at a window's end: |d̃| near 1, or windows of a few τ_D);
/// - **a delay window** (its edges τ ∓ w/2, both retarded: a distributed delay has no
///   difference operator, so nothing jumps): windows of [`SteadyOptions::window`] as given.
///
/// Under the pointwise solution nothing jumps and the windows are as given (for one delay
/// as before).
fn window_length(model: &AnyModel, delayed: bool, p: &Params, so: &SteadyOptions) -> f64 {
    if !(delayed && so.solution == wobble_ode::SolutionConcept::Hale) {
        return so.window;
    }
    let Some(delays) = model.several_delays() else {
        // Hale's solution jumps at every kτ: windows of whole multiples of τ end on a
        // breakpoint, so each carries the chain of jumps on.
        return (so.window / p.tau).round().max(1.0) * p.tau;
    };
    let used = delays.used();
    let Some(neutral) = (0..used.len())
        .filter(|&i| delays.neutral[i])
        .map(|i| used[i])
        .reduce(f64::max)
    else {
        return so.window;
    };
    let longest = model.delay();
    let mut k = (so.window / neutral).round().max(1.0);
    if k * neutral < longest {
        k = (longest / neutral).ceil();
    }
    k * neutral
}

/// Settle at one value. Returns the point and the last window (None after a fall).
fn settle_at(
    spec: &AmplitudeOptions,
    index: usize,
    carried: Option<&Carried>,
    warnings: &mut Vec<String>,
) -> Result<(AmplitudePoint, Option<Carried>), BasinError> {
    let p = spec.params_at(index)?;
    let so = &spec.settle;
    let model = spec
        .model
        .effective(&p)
        .build(&p)
        .map_err(crate::simulate::SimError::from)?;
    // the gamma kernel's skater is an ODE (its chain of lags): no delay to carry
    let delayed = spec.model.has_delay_at(&p) && model.delay() > 0.0;
    let mut opts = Options::new(so.method, so.rtol, so.atol);
    opts.max_stored_steps = MAX_STORED_STEPS;
    opts.max_steps = 4 * MAX_STORED_STEPS;
    opts.solution = so.solution;
    let win = window_length(&model, delayed, &p, so);
    let (verdict, _) = match sweep::evaluate(spec.model, &p, None) {
        Ok((c, r)) => (c.verdict, r),
        Err(_) => (None, None),
    };
    // d̃ is the neutral coefficient of one fixed delay; a distributed one has none
    let d_tilde = match p.distributed_delay() {
        true => f64::NAN,
        false => Groups::new(&p).d_tilde.unwrap_or(f64::NAN),
    };
    let (mut x0, continued, kicked) = match carried {
        Some(c) => {
            let mut x = c.last.x_final().to_vec();
            let kick = c.decayed && so.kick > 0.0;
            if kick {
                x[0] += so.kick;
            }
            (x, true, kick)
        }
        None => (model.initial_state(&p), false, false),
    };
    let mut time = 0.0;
    let mut prev_amp = f64::NAN;
    let mut cur: Option<Solution> = None;
    let mut first = true;
    let point = |steady, previous, period, time| AmplitudePoint {
        index,
        value: spec.axis.value(index),
        steady,
        previous,
        period,
        time,
        continued,
        kicked,
        verdict,
        d_tilde,
    };
    loop {
        let start = match (&cur, first, carried) {
            (Some(s), _, _) => Start::Continue(s),
            (None, true, Some(c)) => Start::Continue(&c.last),
            _ => Start::Fresh,
        };
        let sol = match window(&model, delayed, &start, &x0, p.V, win, &opts) {
            Ok(s) => s,
            Err(e) => {
                warnings.push(format!(
                    "{} = {}: integration failed after {time:.3} s: {e}",
                    spec.axis.key,
                    spec.axis.value(index)
                ));
                let t = time;
                return Ok((point(Steady::Failed { t }, prev_amp, f64::NAN, time), None));
            }
        };
        first = false;
        if let Some(ev) = sol.terminal_event() {
            let t = time + ev.t;
            return Ok((point(Steady::Fell { t }, prev_amp, f64::NAN, t), None));
        }
        time += sol.t_final();
        let (amp, period) = measure(&sol);
        let steady = if time + 1e-9 >= so.min_time {
            if amp < so.decay_level && (prev_amp.is_nan() || amp <= prev_amp) {
                Some(Steady::Decayed)
            } else if amp >= so.decay_level && (amp - prev_amp).abs() <= so.rel_change * amp {
                Some(Steady::Oscillating { amplitude: amp })
            } else if time + win > so.max_time + 1e-9 {
                Some(Steady::Transient {
                    amplitude: amp,
                    ratio: amp / prev_amp,
                })
            } else {
                None
            }
        } else {
            None
        };
        if let Some(st) = steady {
            let decayed = matches!(st, Steady::Decayed)
                || (matches!(st, Steady::Transient { .. }) && amp < so.decay_level);
            let period = if matches!(st, Steady::Decayed) {
                f64::NAN
            } else {
                period
            };
            return Ok((
                point(st, prev_amp, period, time),
                Some(Carried { last: sol, decayed }),
            ));
        }
        prev_amp = amp;
        x0 = sol.x_final().to_vec();
        cur = Some(sol);
    }
}

/// One direction of a sweep: its points in the order run and its warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionRun {
    /// Which direction.
    pub direction: SweepDirection,
    /// The points in the order they were run (increasing index forward, decreasing backward).
    pub points: Vec<AmplitudePoint>,
    /// Integration failures along the way.
    pub warnings: Vec<String>,
}

/// Run one direction (a continuation: each value starts from the previous one's state, so
/// a direction is sequential and is the unit of work a distributed front end hands out).
/// `tick` is called after each value. Checks the spec first ([`AmplitudeOptions::validate`]).
pub fn amplitude_direction(
    spec: &AmplitudeOptions,
    direction: SweepDirection,
    tick: &(dyn Fn() + Sync),
) -> Result<DirectionRun, BasinError> {
    spec.validate()?;
    run_direction(spec, direction, tick)
}

fn run_direction(
    spec: &AmplitudeOptions,
    direction: SweepDirection,
    tick: &(dyn Fn() + Sync),
) -> Result<DirectionRun, BasinError> {
    let n = spec.axis.points;
    let order: Vec<usize> = match direction {
        SweepDirection::Forward => (0..n).collect(),
        SweepDirection::Backward => (0..n).rev().collect(),
    };
    let mut points = Vec::with_capacity(n);
    let mut warnings = Vec::new();
    let mut carried: Option<Carried> = None;
    for i in order {
        let (pt, c) = settle_at(spec, i, carried.as_ref(), &mut warnings)?;
        points.push(pt);
        carried = c;
        tick();
    }
    Ok(DirectionRun {
        direction,
        points,
        warnings,
    })
}

/// Run the forward and the backward sweep (in parallel with each other when the feature
/// is on). Progress counts values done out of 2 × points.
pub fn amplitude_sweep(
    spec: &AmplitudeOptions,
    progress: Progress<'_>,
) -> Result<AmplitudeSweep, BasinError> {
    spec.validate()?;
    let total = 2 * spec.axis.points;
    let done = AtomicUsize::new(0);
    let tick = || {
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    };
    let fwd = || run_direction(spec, SweepDirection::Forward, &tick);
    let bwd = || run_direction(spec, SweepDirection::Backward, &tick);
    let (f, b) = crate::executor::join(fwd, bwd);
    AmplitudeSweep::from_directions(spec.clone(), f?, b?)
}

impl AmplitudeSweep {
    /// The sweep from its two directions (each from [`amplitude_direction`], wherever it
    /// ran): the linear crossings along the axis and the warnings, as [`amplitude_sweep`]
    /// gives them.
    pub fn from_directions(
        spec: AmplitudeOptions,
        forward: DirectionRun,
        backward: DirectionRun,
    ) -> Result<Self, BasinError> {
        let n = spec.axis.points;
        let ok = |r: &DirectionRun, d: SweepDirection| r.direction == d && r.points.len() == n;
        if !ok(&forward, SweepDirection::Forward) || !ok(&backward, SweepDirection::Backward) {
            return Err(BasinError::InvalidOption {
                field: "directions",
                value: format!(
                    "{} with {} points, {} with {} points",
                    forward.direction.name(),
                    forward.points.len(),
                    backward.direction.name(),
                    backward.points.len()
                ),
                allowed: format!("the forward and the backward run, {n} points each"),
            });
        }
        let (forward, mut warnings) = (forward.points, forward.warnings);
        let (backward, wb) = (backward.points, backward.warnings);
        warnings.extend(wb);
        let crossings = linear_crossings(
            spec.model,
            &spec.base,
            &spec.axis.key,
            spec.axis.min,
            spec.axis.max,
            (20 * spec.axis.points).max(400),
        )?;
        let neutral = forward.iter().filter(|p| p.d_tilde.abs() >= 1.0).count();
        if neutral > 0 {
            warnings.insert(
                0,
                format!(
                    "{neutral} of {} values have |d̃| ≥ 1: the neutral difference operator is \
                     unstable there (essentially unstable; marked in the output)",
                    forward.len()
                ),
            );
        }
        let transient = forward
            .iter()
            .chain(backward.iter())
            .filter(|p| matches!(p.steady, Steady::Transient { .. }))
            .count();
        if transient > 0 {
            warnings.push(format!(
                "{transient} runs did not settle within {} s (state `transient`: still growing \
                 or decaying, usually next to a bifurcation)",
                spec.settle.max_time
            ));
        }
        Ok(AmplitudeSweep {
            spec,
            forward,
            backward,
            crossings,
            warnings,
        })
    }
}

/// Where the linear stability of straight motion changes as `key` runs from `min` to
/// `max` (other parameters from `base`): `samples` equally spaced verdicts, each change
/// bisected to 1e-10 of the range and classified by the verdict on its unstable side.
pub fn linear_crossings(
    model: ModelKind,
    base: &Params,
    key: &str,
    min: f64,
    max: f64,
    samples: usize,
) -> Result<Vec<LinearCrossing>, BasinError> {
    let axis = SweepAxis::new(key, min, max, samples.max(2))?;
    let at = |v: f64| -> Result<(bool, Option<Verdict>, Option<f64>), BasinError> {
        let mut p = *base;
        p.set(key, v).map_err(|e| BasinError::InvalidOption {
            field: "axis",
            value: key.to_string(),
            allowed: e.to_string(),
        })?;
        p.validate().map_err(|e| BasinError::InvalidOption {
            field: "axis",
            value: format!("{key} = {v}"),
            allowed: e.to_string(),
        })?;
        Ok(match sweep::evaluate(model, &p, None) {
            Ok((c, root)) => (
                c.verdict == Some(Verdict::AsymptoticallyStable),
                c.verdict,
                root.map(|z| z.im.abs()),
            ),
            Err(_) => (false, None, None),
        })
    };
    let mut out = Vec::new();
    let mut prev = at(axis.value(0))?;
    for k in 1..axis.points {
        let (a, b) = (axis.value(k - 1), axis.value(k));
        let cur = at(b)?;
        if cur.0 != prev.0 {
            let (mut lo, mut hi) = (a, b);
            let s_lo = prev.0;
            while hi - lo > 1e-10 * (max - min) {
                let mid = 0.5 * (lo + hi);
                if at(mid)?.0 == s_lo {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            // classify just beyond the crossing on its unstable side (1e-6 of the range,
            // far enough that the crossing roots are off the axis)
            let eps = 1e-6 * (max - min);
            let unstable_side = if s_lo { hi + eps } else { lo - eps };
            let (_, verdict, im) = at(unstable_side.clamp(min, max))?;
            let kind = match (verdict, im) {
                (Some(Verdict::EssentiallyUnstable), _) => CrossingKind::Neutral,
                (Some(Verdict::StaticallyUnstable), _) => CrossingKind::SaddleNode,
                (_, Some(w)) if w <= 1e-6 => CrossingKind::SaddleNode,
                (_, w) => CrossingKind::Hopf {
                    omega: w.unwrap_or(f64::NAN),
                },
            };
            out.push(LinearCrossing {
                value: 0.5 * (lo + hi),
                kind,
                stable_above: !s_lo,
            });
        }
        prev = cur;
    }
    Ok(out)
}
