//! Ensembles of disturbed runs: fall probability within T with a Wilson interval, the
//! survival curve, and stationary variances of φ and σ.
//!
//! Reproducibility: run `r` draws its normals from ChaCha8 seeded with the ensemble seed
//! on stream `r` (`ChaCha8Rng::seed_from_u64(seed)` then `set_stream(r)`), a counter-based
//! generator, so each run's path depends on `(seed, r)` only. Runs are placed by index and
//! every reduction runs over the index order, so the result is the same, bit for bit,
//! whatever the number of threads or the order in which the runs finish (the runs go
//! through [`crate::executor::map_indexed`]).

use super::{Disturbance, NoiseError, NoisySkater};
use crate::executor::map_indexed;
use crate::model::ModelKind;
use crate::params::Params;
use crate::simulate::HistoryKind;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;
use wobble_ode::sde::grid_step_lags;
use wobble_ode::{integrate_sde, Control, Scheme};

/// The default requested step \[s\] (the delayed skater uses τ/⌈τ/h⌉).
pub const DEFAULT_STEP: f64 = 0.01;

/// What to run.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct EnsembleOptions {
    /// The model.
    pub model: ModelKind,
    /// Validated parameters (initial conditions included).
    pub params: Params,
    /// The disturbance.
    pub disturbance: Disturbance,
    /// Number of runs N ≥ 1.
    pub runs: usize,
    /// Horizon T \[s\] > 0: "falls within T".
    pub t_end: f64,
    /// Requested step \[s\] > 0.
    pub h: f64,
    /// The integrator.
    #[serde(serialize_with = "scheme_name")]
    pub scheme: Scheme,
    /// Seed of the random streams.
    pub seed: u64,
    /// History on [−τ, 0] for the delayed skater.
    #[serde(skip)]
    pub history: HistoryKind,
    /// Points of the survival curve on [0, T] (≥ 2).
    pub survival_points: usize,
    /// Worker threads; `None`: rayon's global pool. The result does not depend on it.
    pub threads: Option<usize>,
    /// Refuse work of more than this many steps (runs × ⌈T/h⌉, times the cells of a map),
    /// so a mistyped setting is an error rather than a run of days.
    pub max_steps: u64,
    /// Refuse an ensemble (or map) whose results would need more memory than this
    /// \[bytes\] ([`EnsembleOptions::result_bytes`]; default
    /// [`crate::executor::DEFAULT_MAX_MEMORY`]).
    pub max_memory: u64,
    /// A user control law of one lag in place of the parameters' PD law (issue 27; the
    /// undamped delayed skater, [`NoisySkater::with_law`]); `None`: the parameters' law.
    #[serde(skip)]
    pub law: Option<crate::controller::LawRef>,
}

/// The options' defaults, as the faces offer them: the delayed skater at Table 2.1 with no
/// disturbance (q = 0). The model, the parameters and the intensity q are the caller's;
/// the rest is what [`EnsembleOptions::new`] sets.
impl Default for EnsembleOptions {
    fn default() -> Self {
        EnsembleOptions::new(
            ModelKind::DelayedPd,
            Params::default(),
            Disturbance {
                q: 0.0,
                tau_noise: 0.0,
            },
        )
    }
}

/// The options of an ensemble and of a fall-probability map (one set: `wobble ensemble`
/// is both), declared once ([`crate::options`]): the CLI's arguments, `wobble.ensemble`'s,
/// `wobble.fall_map`'s and the Dask plans' keywords. The intensity q (`noise`) is an
/// argument of its own (it has no default); the worker threads and the memory limit are
/// the faces' (the machine's, not the analysis's).
impl crate::options::Declared for EnsembleOptions {
    const ANALYSIS: &'static str = "ensemble";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &ENSEMBLE_OPTIONS
    }
}

static ENSEMBLE_OPTIONS: [crate::options::Decl<EnsembleOptions>; 8] = {
    use crate::options::{count_option, memory_option, real_option, Decl, Kind, Value};
    [
        real_option!(
            "noise_tau",
            disturbance.tau_noise,
            Kind::closed(0.0, crate::params::MAX_MAGNITUDE),
            "s",
            "Correlation time of an Ornstein–Uhlenbeck disturbance (0: white noise)"
        ),
        count_option!(
            "runs",
            runs as usize,
            1,
            u64::MAX,
            "",
            "Number of runs N, each from the parameters' initial conditions (σ(0) = 0.1 rad/s by default; sigma = 0 starts upright at rest) and the straight-line history"
        ),
        real_option!(
            "t_end",
            t_end,
            Kind::above(0.0, f64::INFINITY),
            "s",
            "Horizon T: the probability of a fall (|φ| = π/2) within T"
        ),
        count_option!(
            "seed",
            seed as u64,
            0,
            u64::MAX,
            "",
            "Seed of the random streams (run r uses stream r of ChaCha8 seeded with it)"
        ),
        real_option!(
            "dt",
            h,
            Kind::above(0.0, f64::INFINITY),
            "s",
            "Requested step (at most t_end); the delayed skater uses τ/⌈τ/dt⌉ so that the lag is a grid point (τ_D, or the window's τ + w/2, with the other lag interpolated)"
        ),
        Decl {
            key: "scheme",
            kind: Kind::Choice(&["heun", "euler"]),
            unset: None,
            unit: "",
            doc: "Integrator: heun (strong order 1, weak order 2) or euler (Euler–Maruyama, 1 and 1)",
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| Value::Choice(o.scheme.name()),
            set: |o, v| {
                o.scheme = match v {
                    Value::Choice("euler") => Scheme::EulerMaruyama,
                    _ => Scheme::Heun,
                }
            },
        },
        count_option!(
            "max_steps",
            max_steps as u64,
            1,
            u64::MAX,
            "",
            "Refuse work of more than this many integration steps (runs × t_end/dt, times the points of a map)"
        ),
        memory_option!(max_memory as u64),
    ]
};

/// Default of [`EnsembleOptions::max_steps`]: 2·10¹⁰ steps, about 80 min of one core.
pub const DEFAULT_MAX_STEPS: u64 = 20_000_000_000;

fn scheme_name<S: serde::Serializer>(s: &Scheme, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(s.name())
}

impl EnsembleOptions {
    /// Defaults: 1000 runs, T = 60 s, h = 0.01 s, Heun, seed 1, straight-line history.
    pub fn new(model: ModelKind, params: Params, disturbance: Disturbance) -> Self {
        EnsembleOptions {
            model,
            params,
            disturbance,
            runs: 1000,
            t_end: 60.0,
            h: DEFAULT_STEP,
            scheme: Scheme::Heun,
            seed: 1,
            history: HistoryKind::StraightLine,
            survival_points: 121,
            threads: None,
            max_steps: DEFAULT_MAX_STEPS,
            max_memory: crate::executor::DEFAULT_MAX_MEMORY,
            law: None,
        }
    }

    /// The noisy skater the runs integrate: the model at the parameters, or the delayed
    /// skater with the user law ([`EnsembleOptions::law`]).
    pub fn system(&self) -> Result<NoisySkater, NoiseError> {
        match &self.law {
            None => NoisySkater::new(self.model, &self.params, self.disturbance),
            Some(l) => NoisySkater::with_law(&self.params, l.0.clone(), self.disturbance),
        }
    }

    /// Check every setting (before any work): each declared option against its
    /// declaration, then the rest.
    pub fn validate(&self) -> Result<(), NoiseError> {
        crate::options::check_all(self)?;
        self.disturbance.validate()?;
        self.params.validate()?;
        crate::capability::require(
            crate::capability::Analysis::Ensemble,
            self.model,
            &self.params,
        )
        .map_err(crate::error::ParamError::from)?;
        if let Some(l) = &self.law {
            crate::capability::require_user_law(
                crate::capability::Analysis::Ensemble,
                self.model,
                &self.params,
            )
            .map_err(crate::error::ParamError::from)?;
            crate::controller::user_law_params(&self.params)?;
            super::one_lag(&*l.0)?;
        }
        if self.runs == 0 {
            return Err(NoiseError::bad("runs", 0, "need at least 1 run"));
        }
        if !(self.t_end.is_finite() && self.t_end > 0.0) {
            return Err(NoiseError::bad(
                "t_end",
                self.t_end,
                "the horizon must be a finite number > 0 s",
            ));
        }
        if !(self.h.is_finite() && self.h > 0.0 && self.h <= self.t_end) {
            return Err(NoiseError::bad(
                "dt",
                self.h,
                "the step must be a finite number > 0 s and at most the horizon",
            ));
        }
        if self.disturbance.is_coloured() {
            // the explicit schemes integrate τ_n η′ = −η + q ξ: with h ≥ 2τ_n the discrete
            // η grows without bound (every run fails, and the fall probability is 0/0)
            let (h, _) = self.grid();
            if h >= 2.0 * self.disturbance.tau_noise {
                return Err(NoiseError::bad(
                    "noise_tau",
                    self.disturbance.tau_noise,
                    &format!(
                        "the correlation time must exceed half the step (dt = {} s): the explicit schemes integrate τ_n η′ = −η + q ξ stably only for dt < 2τ_n; use a larger noise_tau, a smaller dt, or noise_tau = 0 (white noise)",
                        wobble_fmt::num(h)
                    ),
                ));
            }
        }
        if let Some(n) = self.gamma_rate() {
            // the chain of lags, ż_i = (n/τ)(z_{i−1} − z_i), is stepped explicitly too:
            // with h·n/τ ≥ 2 its discrete modes grow without bound
            let (h, _) = self.grid();
            if h * n >= 2.0 {
                return Err(NoiseError::bad(
                    "kernel_order",
                    self.params.kernel_order.unwrap_or(f64::NAN),
                    &format!(
                        "the explicit schemes integrate the gamma kernel's chain of lags (rate n/τ = {} 1/s) stably only for dt < 2τ/n = {} s (dt = {} s); use a smaller kernel_order or a smaller dt",
                        wobble_fmt::num(n),
                        wobble_fmt::num(2.0 / n),
                        wobble_fmt::num(h)
                    ),
                ));
            }
        }
        if self.survival_points < 2 {
            return Err(NoiseError::bad(
                "survival_points",
                self.survival_points,
                "need at least 2 points",
            ));
        }
        if let Err(e) = crate::executor::check_threads(self.threads) {
            return Err(NoiseError::bad(e.field, e.value, &e.allowed));
        }
        self.validate_work(1)?;
        self.validate_memory(1, 1)
    }

    /// Bytes held for the results of `at_once` ensembles run together (every run's
    /// summary, as the executor returns it and as collected) and of `kept` finished ones
    /// (fall times and survival curve): what [`EnsembleOptions::validate_memory`] checks.
    pub fn result_bytes(&self, at_once: usize, kept: usize) -> u128 {
        let per_run = (std::mem::size_of::<Result<RunSummary, NoiseError>>()
            + std::mem::size_of::<RunSummary>()) as u128;
        let runs = self.runs as u128;
        let per_kept = runs * 8 + self.survival_points as u128 * 16;
        at_once as u128 * runs * per_run + kept as u128 * per_kept
    }

    /// Check [`EnsembleOptions::result_bytes`] against [`EnsembleOptions::max_memory`]
    /// before any run (200 million runs asked for 22 GB).
    pub fn validate_memory(&self, at_once: usize, kept: usize) -> Result<(), NoiseError> {
        match crate::executor::memory_over(self.result_bytes(at_once, kept), self.max_memory) {
            Some(why) => Err(NoiseError::InvalidOption {
                field: "runs",
                value: self.runs.to_string(),
                allowed: format!(
                    "storing the results of {} runs{} {why}; use fewer runs",
                    self.runs,
                    if kept > 1 {
                        format!(" at each of {kept} points")
                    } else {
                        String::new()
                    }
                ),
            }),
            None => Ok(()),
        }
    }

    /// Check that `cells` ensembles stay within [`EnsembleOptions::max_steps`].
    pub fn validate_work(&self, cells: usize) -> Result<(), NoiseError> {
        let (_, n) = self.grid();
        let work = (self.runs as f64) * (n as f64) * (cells as f64);
        if work > self.max_steps as f64 {
            return Err(NoiseError::InvalidOption {
                field: "runs",
                value: self.runs.to_string(),
                allowed: format!(
                    "{work:.3e} steps (runs × t_end/dt{}) exceed the limit of {:.1e}; use fewer runs, a shorter t_end or a larger dt, or raise --max-steps",
                    if cells > 1 { " × points" } else { "" },
                    self.max_steps as f64
                ),
            });
        }
        Ok(())
    }

    /// The gamma kernel's rate n/τ \[1/s\] of each lag of its chain, if the law has one.
    fn gamma_rate(&self) -> Option<f64> {
        let law = self.params.control_law().ok()?;
        match law.delay {
            crate::controller::Delay::Gamma { tau, order } if self.model.is_delayed() => {
                Some(order as f64 / tau)
            }
            _ => None,
        }
    }

    /// The step actually taken and the number of steps of a run that does not fall: the
    /// grid lag (τ, τ_D, the window's τ + w/2) a grid point, the step at most every further
    /// lag (τ_P, τ − w/2; [`grid_step_lags`]); the gamma kernel's skater is an ODE, with
    /// no lag to put on the grid.
    pub fn grid(&self) -> (f64, usize) {
        let (tau, others) = match &self.law {
            // a user law's one lag ([`NoisySkater::with_law`])
            Some(l) => (l.0.lags().first().copied().unwrap_or(0.0), vec![]),
            None => super::grid_lags(self.model, &self.params),
        };
        let (h, _) = grid_step_lags(self.h, tau, &others).unwrap_or((self.h, 0));
        let n = ((self.t_end / h) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        (h, n)
    }
}

/// One run, reduced to what the ensemble needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunSummary {
    /// Fall time (|φ| = π/2, linear interpolation between grid points), if within T.
    pub fell_at: Option<f64>,
    /// Time at which the model could not be evaluated (e.g. the PD skater's singular
    /// surface (3.3.6)), if it happened before a fall.
    pub failed_at: Option<f64>,
    /// Grid points with t ≥ T/2 (survivors only).
    pub n_half: usize,
    /// Time averages over t ∈ [T/2, T]: ⟨φ⟩, ⟨φ²⟩, ⟨σ⟩, ⟨σ²⟩.
    pub means: [f64; 4],
    /// Steps taken.
    pub steps: usize,
}

/// Run `index` of the ensemble (deterministic in `(spec.seed, index)`).
pub fn run_one(
    sys: &NoisySkater,
    spec: &EnsembleOptions,
    index: u64,
) -> Result<RunSummary, NoiseError> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(index);
    let d = spec.disturbance;
    // the OU disturbance starts in its stationary law N(0, q²/(2τ_n))
    let eta0 = if d.is_coloured() {
        let z: f64 = StandardNormal.sample(&mut rng);
        d.q / (2.0 * d.tau_noise).sqrt() * z
    } else {
        0.0
    };
    let x0 = sys.start(&spec.params, spec.history, eta0);
    let history = sys.history(&spec.params, spec.history);
    let (iphi, isig) = (sys.phi_index(), sys.sigma_index());
    let t_half = 0.5 * spec.t_end;
    let mut fell_at = None;
    let mut prev = (0.0, x0[iphi]);
    let mut sums = [0.0; 4];
    let mut n_half = 0usize;
    let mut last_n = 0usize;
    let t_end = spec.t_end;
    let memo = super::MemoSkater::new(sys);
    let res = integrate_sde(
        &memo,
        spec.scheme,
        &history,
        0.0,
        &x0,
        t_end,
        spec.h,
        |z: &mut [f64]| {
            z.iter_mut()
                .for_each(|v| *v = StandardNormal.sample(&mut rng))
        },
        |n, t, x: &[f64]| {
            last_n = n;
            let phi = x[iphi];
            if phi.abs() >= FRAC_PI_2 {
                let (t0, p0) = prev;
                let (a0, a1) = (p0.abs(), phi.abs());
                let tf = if a1 > a0 {
                    t0 + (t - t0) * (FRAC_PI_2 - a0) / (a1 - a0)
                } else {
                    t
                };
                fell_at = Some(tf.min(t));
                return Control::Stop;
            }
            prev = (t, phi);
            if t > t_end {
                // the grid's last point may lie up to one step past T
                return Control::Stop;
            }
            if t >= t_half {
                let s = x[isig];
                sums[0] += phi;
                sums[1] += phi * phi;
                sums[2] += s;
                sums[3] += s * s;
                n_half += 1;
            }
            Control::Continue
        },
    );
    let (failed_at, steps) = match res {
        Ok(r) => (None, r.steps),
        Err(wobble_ode::Error::Rhs { t, .. })
        | Err(wobble_ode::Error::NonFiniteState { t, .. })
        | Err(wobble_ode::Error::NonFiniteDerivative { t, .. }) => (Some(t), last_n),
        Err(e) => return Err(e.into()),
    };
    // a fall after T (on the grid point past T) is not a fall within T
    let fell_at = fell_at.filter(|t| *t <= t_end);
    let survived = fell_at.is_none() && failed_at.is_none();
    let means = if survived && n_half > 0 {
        sums.map(|s| s / n_half as f64)
    } else {
        [f64::NAN; 4]
    };
    Ok(RunSummary {
        fell_at,
        failed_at: if fell_at.is_some() { None } else { failed_at },
        n_half: if survived { n_half } else { 0 },
        means,
        steps,
    })
}

/// A binomial proportion with its Wilson 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    /// k/n.
    pub estimate: f64,
    /// Lower end of the Wilson score interval.
    pub ci_low: f64,
    /// Upper end.
    pub ci_high: f64,
}

/// The Wilson score interval for `k` successes in `n` trials at 95 % (z = 1.959964):
/// (p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n) (E. B. Wilson, JASA 22 (1927) 209).
pub fn wilson(k: usize, n: usize) -> Proportion {
    if n == 0 {
        return Proportion {
            estimate: f64::NAN,
            ci_low: 0.0,
            ci_high: 1.0,
        };
    }
    let z = 1.959_963_984_540_054_f64;
    let nf = n as f64;
    let p = k as f64 / nf;
    let z2n = z * z / nf;
    let centre = (p + 0.5 * z2n) / (1.0 + z2n);
    let half = z * (p * (1.0 - p) / nf + z * z / (4.0 * nf * nf)).sqrt() / (1.0 + z2n);
    Proportion {
        estimate: p,
        ci_low: (centre - half).max(0.0),
        ci_high: (centre + half).min(1.0),
    }
}

/// The survival curve S(t) = fraction of runs not fallen by t.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Survival {
    /// Times on [0, T].
    pub t: Vec<f64>,
    /// S(t).
    #[serde(rename = "S")]
    pub s: Vec<f64>,
}

/// Stationary variances over t ∈ [T/2, T] of the surviving runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stationary {
    /// var φ = mean over runs of ⟨φ²⟩ − (mean of ⟨φ⟩)² \[rad²\].
    pub var_phi: Option<f64>,
    /// var σ, the same for σ [rad²/s²].
    pub var_sigma: Option<f64>,
    /// Standard error of var φ: the spread across runs of ⟨φ²⟩ − 2M⟨φ⟩ (delta method, M the
    /// mean of ⟨φ⟩) over √R.
    pub se_var_phi: Option<f64>,
    /// Standard error of var σ.
    pub se_var_sigma: Option<f64>,
    /// Runs R that entered (the survivors).
    pub runs: usize,
}

/// The ensemble's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ensemble {
    /// Runs N.
    pub runs: usize,
    /// Runs that fell within T.
    pub falls: usize,
    /// Runs that stopped because the model could not be evaluated (excluded from the
    /// proportion; see [`RunSummary::failed_at`]).
    pub failures: usize,
    /// Step taken \[s\].
    pub h: f64,
    /// Steps taken over all runs.
    pub steps: u64,
    /// Fall probability within T: falls/(N − failures) with its Wilson 95 % interval
    /// (estimate NaN when every run failed: see [`Ensemble::undefined`]).
    pub fall_probability: Proportion,
    /// Survival curve.
    pub survival: Survival,
    /// Stationary variances.
    pub stationary: Stationary,
    /// Fall times, sorted.
    pub fall_times: Vec<f64>,
}

impl Ensemble {
    /// Why the fall probability does not exist, when every run failed (the model could
    /// not be evaluated before a fall or the horizon): then there is no run to count.
    pub fn undefined(&self) -> Option<String> {
        (self.runs > 0 && self.failures == self.runs).then(|| {
            format!(
                "undefined: all {} runs failed (the model could not be evaluated before a fall or the horizon), so no run is left to count",
                self.runs
            )
        })
    }
}

/// Run the ensemble.
pub fn ensemble(spec: &EnsembleOptions) -> Result<Ensemble, NoiseError> {
    let runs = ensemble_runs(spec, 0..spec.runs)?;
    Ok(summarize(spec, &runs))
}

/// The runs `runs` of the ensemble — a tile — in index order: bit for bit the same as
/// those runs of [`ensemble`] (run `r` depends on `(seed, r)` only), so a distributed
/// front end can hand out ranges of runs, put the summaries together in index order and
/// reduce them with [`summarize`]. Checks the settings first. Runs go through
/// [`map_indexed`] on [`EnsembleOptions::threads`] threads (`Some(1)`: the calling thread).
pub fn ensemble_runs(
    spec: &EnsembleOptions,
    runs: std::ops::Range<usize>,
) -> Result<Vec<RunSummary>, NoiseError> {
    spec.validate()?;
    if runs.start >= runs.end || runs.end > spec.runs {
        return Err(NoiseError::bad(
            "runs",
            format!("{}..{}", runs.start, runs.end),
            &format!("a non-empty range within 0..{}", spec.runs),
        ));
    }
    let sys = spec.system()?;
    let first = runs.start;
    let results = map_indexed(runs.len(), spec.threads, &|r| {
        run_one(&sys, spec, (first + r) as u64)
    })?;
    results.into_iter().collect()
}

/// Reduce the runs (in index order) to the ensemble's statistics.
pub fn summarize(spec: &EnsembleOptions, runs: &[RunSummary]) -> Ensemble {
    let (h, _) = spec.grid();
    let mut fall_times: Vec<f64> = runs.iter().filter_map(|r| r.fell_at).collect();
    fall_times.sort_by(f64::total_cmp);
    let failures = runs.iter().filter(|r| r.failed_at.is_some()).count();
    let n = runs.len() - failures;
    let falls = fall_times.len();
    let m = spec.survival_points;
    let t: Vec<f64> = (0..m)
        .map(|i| spec.t_end * i as f64 / (m - 1) as f64)
        .collect();
    let s: Vec<f64> = t
        .iter()
        .map(|&ti| {
            let fallen = fall_times.partition_point(|&f| f <= ti);
            if n == 0 {
                f64::NAN
            } else {
                (n - fallen) as f64 / n as f64
            }
        })
        .collect();
    let surv: Vec<&RunSummary> = runs.iter().filter(|r| r.n_half > 0).collect();
    let stationary = variances(&surv);
    Ensemble {
        runs: runs.len(),
        falls,
        failures,
        h,
        steps: runs.iter().map(|r| r.steps as u64).sum(),
        fall_probability: wilson(falls, n),
        survival: Survival { t, s },
        stationary,
        fall_times,
    }
}

fn variances(surv: &[&RunSummary]) -> Stationary {
    let r = surv.len();
    let one = |i_mean: usize, i_sq: usize| -> (Option<f64>, Option<f64>) {
        if r == 0 {
            return (None, None);
        }
        let rf = r as f64;
        let mean = surv.iter().map(|s| s.means[i_mean]).sum::<f64>() / rf;
        let sq = surv.iter().map(|s| s.means[i_sq]).sum::<f64>() / rf;
        let var = sq - mean * mean;
        if r < 2 {
            return (Some(var), None);
        }
        // delta method: var = E⟨x²⟩ − (E⟨x⟩)², influence ⟨x²⟩ − 2 M ⟨x⟩
        let inf: Vec<f64> = surv
            .iter()
            .map(|s| s.means[i_sq] - 2.0 * mean * s.means[i_mean])
            .collect();
        let mi = inf.iter().sum::<f64>() / rf;
        let sd = (inf.iter().map(|v| (v - mi).powi(2)).sum::<f64>() / (rf - 1.0)).sqrt();
        (Some(var), Some(sd / rf.sqrt()))
    };
    let (var_phi, se_var_phi) = one(0, 1);
    let (var_sigma, se_var_sigma) = one(2, 3);
    Stationary {
        var_phi,
        var_sigma,
        se_var_phi,
        se_var_sigma,
        runs: r,
    }
}
