//! The safe push at one point: coarse scan and bisection, or the warm start from a neighbour's bracket.

use super::*;

/// How the safe push at a point was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum PushStatus {
    /// Straight-line motion not asymptotically stable: safe push 0, no simulation.
    LinearlyUnstable,
    /// Bracketed by bisection: `safe` survived, `fall` fell.
    Bracketed,
    /// Even the cap was survived: the safe push is at least `safe` = cap.
    AboveCap,
}

impl PushStatus {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            PushStatus::LinearlyUnstable => "linearly-unstable",
            PushStatus::Bracketed => "bracketed",
            PushStatus::AboveCap => "above-cap",
        }
    }
}

/// The largest safe push at one point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SafePush {
    /// How it was found.
    pub status: PushStatus,
    /// The largest push that was survived, with every scanned push below it (0 when
    /// linearly unstable; the cap when [`PushStatus::AboveCap`]).
    pub safe: f64,
    /// The smallest push that fell (the upper end of the bracket); NaN when none fell.
    pub fall: f64,
    /// The fall time of the push `fall` \[s\]; NaN when none fell.
    pub fall_time: f64,
    /// A push above the first fall that was survived (non-monotone survival), if any.
    pub survivor_above: Option<f64>,
    /// Simulations run.
    pub simulations: u32,
    /// Runs the integrator gave up on (counted as falls).
    pub failures: u32,
}

impl SafePush {
    pub(super) fn unstable() -> Self {
        SafePush {
            status: PushStatus::LinearlyUnstable,
            safe: 0.0,
            fall: f64::NAN,
            fall_time: f64::NAN,
            survivor_above: None,
            simulations: 0,
            failures: 0,
        }
    }
}

/// The largest safe push at parameters `p` (validated), by scan, bisection and a
/// monotonicity check (see the [module documentation](crate::basin)). Linearly unstable points
/// return [`PushStatus::LinearlyUnstable`] without simulation.
pub fn safe_push(kind: ModelKind, p: &Params, opts: &PushOptions) -> Result<SafePush, BasinError> {
    check_model(kind, p)?;
    opts.validate()?;
    let stable = match sweep::evaluate(kind, p, None) {
        Ok((cell, _)) => cell.verdict == Some(Verdict::AsymptoticallyStable),
        Err(_) => false,
    };
    if !stable {
        return Ok(SafePush::unstable());
    }
    safe_push_simulated(kind, p, opts)
}

/// [`safe_push`] without the linear pre-check (every point is simulated).
pub fn safe_push_simulated(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
) -> Result<SafePush, BasinError> {
    check_model(kind, p)?;
    safe_push_law(kind, p, opts, None)
}

/// [`safe_push_simulated`] of the skater with the user law `law` if given
/// ([`BasinOptions::law`]; the map checked it).
pub(super) fn safe_push_law(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    law: Law<'_>,
) -> Result<SafePush, BasinError> {
    opts.validate()?;
    let cap = opts.cap();
    let k_max = opts.coarse;
    let coarse = |k: usize| cap * k as f64 / k_max as f64;
    let mut sims = 0u32;
    let mut failures = 0u32;
    let scale = capture_of(kind, p, opts, law);
    let mut run = |s: f64| -> Result<PushOutcome, BasinError> {
        let o = push_scaled(kind, p, opts, s, scale, law)?.outcome;
        sims += 1;
        if matches!(o, PushOutcome::Failed { .. }) {
            failures += 1;
        }
        Ok(o)
    };
    // 1. upward scan
    let mut lo = 0.0;
    let mut first_fall: Option<(usize, f64)> = None;
    for k in 1..=k_max {
        let s = coarse(k);
        let o = run(s)?;
        if let PushOutcome::Fell { t } | PushOutcome::Failed { t } = o {
            first_fall = Some((k, t));
            break;
        }
        lo = s;
    }
    let Some((k_fall, t_fall)) = first_fall else {
        return Ok(SafePush {
            status: PushStatus::AboveCap,
            safe: cap,
            fall: f64::NAN,
            fall_time: f64::NAN,
            survivor_above: None,
            simulations: sims,
            failures,
        });
    };
    // 2. bisection in (lo, hi]
    let mut hi = coarse(k_fall);
    let mut hi_t = t_fall;
    for _ in 0..opts.refine {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match run(mid)? {
            PushOutcome::Survived { .. } => lo = mid,
            PushOutcome::Fell { t } | PushOutcome::Failed { t } => {
                hi = mid;
                hi_t = t;
            }
        }
    }
    // 3. monotonicity above the first fall
    let mut survivor_above = None;
    for k in k_fall + 1..=k_max {
        let s = coarse(k);
        if !run(s)?.is_fall() {
            survivor_above = Some(s);
            break;
        }
    }
    Ok(SafePush {
        status: PushStatus::Bracketed,
        safe: lo,
        fall: hi,
        fall_time: hi_t,
        survivor_above,
        simulations: sims,
        failures,
    })
}

/// The lattice of pushes that the bisection can reach (see [Warm start](crate::basin#warm-start)):
/// `cells` = K·2^B lattice cells, `None` when the lattice is too fine to index (K·2^B >
/// 2^52) and the warm start is off.
pub(super) struct Lattice {
    cap: f64,
    coarse: u64,
    refine: u32,
}

impl Lattice {
    pub(super) fn new(opts: &PushOptions) -> Option<Self> {
        let (k, b) = (opts.coarse as u64, opts.refine as u32);
        (b <= 52 && k.checked_shl(b).is_some_and(|n| n <= 1 << 52)).then_some(Lattice {
            cap: opts.cap(),
            coarse: k,
            refine: b,
        })
    }
    /// K·2^B: the index of the cap.
    fn top(&self) -> u64 {
        self.coarse << self.refine
    }
    /// The coarse push S k/K, as the full search computes it.
    fn coarse_push(&self, k: u64) -> f64 {
        self.cap * k as f64 / self.coarse as f64
    }
    /// The push v(c), by the halvings of the bisection inside coarse interval c / 2^B;
    /// `None` if a halving does not split its interval (below rounding: the full search
    /// stops bisecting there too).
    fn push(&self, c: u64) -> Option<f64> {
        let (k, m) = (c >> self.refine, c & ((1u64 << self.refine) - 1));
        if k >= self.coarse {
            return (c == self.top()).then(|| self.coarse_push(self.coarse));
        }
        let mut lo = if k == 0 { 0.0 } else { self.coarse_push(k) };
        let mut hi = self.coarse_push(k + 1);
        for bit in (0..self.refine).rev() {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return None;
            }
            if (m >> bit) & 1 == 1 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }
    /// The lattice index of a neighbour's result, if it lies on the lattice.
    pub(super) fn index_of(&self, r: &SafePush) -> Option<u64> {
        match r.status {
            PushStatus::AboveCap => Some(self.top()),
            PushStatus::Bracketed => {
                let h = self.cap / self.top() as f64;
                let c = (r.safe / h).round();
                if !(c >= 0.0 && c < self.top() as f64) {
                    return None;
                }
                let c = c as u64;
                (self.push(c) == Some(r.safe) && self.push(c + 1) == Some(r.fall)).then_some(c)
            }
            PushStatus::LinearlyUnstable => None,
        }
    }
}

/// The safe push at `p` (straight-line motion asymptotically stable), its search started
/// from the lattice cell of `guess` (a neighbour's result) when it lies on the lattice:
/// see [Warm start](crate::basin#warm-start). Without a usable guess, [`safe_push_simulated`].
pub fn safe_push_from(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    guess: Option<&SafePush>,
) -> Result<SafePush, BasinError> {
    check_model(kind, p)?;
    opts.validate()?;
    let lat = Lattice::new(opts);
    let g = lat.as_ref().zip(guess).and_then(|(l, r)| l.index_of(r));
    safe_push_near(kind, p, opts, g, None)
}

/// The search of [`safe_push_from`] started at lattice index `guess` (full search without).
pub(super) fn safe_push_near(
    kind: ModelKind,
    p: &Params,
    opts: &PushOptions,
    guess: Option<u64>,
    law: Law<'_>,
) -> Result<SafePush, BasinError> {
    let (Some(lat), Some(g)) = (Lattice::new(opts), guess) else {
        return safe_push_law(kind, p, opts, law);
    };
    let g = g.min(lat.top());
    let scale = capture_of(kind, p, opts, law);
    let mut sims = 0u32;
    let mut failures = 0u32;
    // survival of lattice push c (v(0) = 0 survives without a run), with the fall time
    let mut survives = |c: u64| -> Result<Option<(bool, f64)>, BasinError> {
        if c == 0 {
            return Ok(Some((true, f64::NAN)));
        }
        let Some(s) = lat.push(c) else {
            return Ok(None);
        };
        let o = push_scaled(kind, p, opts, s, scale, law)?.outcome;
        sims += 1;
        Ok(Some(match o {
            PushOutcome::Survived { .. } => (true, f64::NAN),
            PushOutcome::Fell { t } => (false, t),
            PushOutcome::Failed { t } => {
                failures += 1;
                (false, t)
            }
        }))
    };
    let top = lat.top();
    // lo survives, hi falls (with its fall time); None: off the lattice, full search
    let bracket = (|| -> Result<Option<(u64, u64, f64)>, BasinError> {
        let Some((ok, t)) = survives(g)? else {
            return Ok(None);
        };
        let (mut lo, mut hi, mut hi_t);
        if ok {
            lo = g;
            let mut step = 1u64;
            loop {
                if lo == top {
                    return Ok(Some((top, top, f64::NAN)));
                }
                let c = (lo + step).min(top);
                let Some((ok, t)) = survives(c)? else {
                    return Ok(None);
                };
                if ok {
                    lo = c;
                    step *= 2;
                } else {
                    (hi, hi_t) = (c, t);
                    break;
                }
            }
        } else {
            (hi, hi_t) = (g, t);
            let mut step = 1u64;
            loop {
                let c = hi.saturating_sub(step);
                let Some((ok, t)) = survives(c)? else {
                    return Ok(None);
                };
                if ok {
                    lo = c;
                    break;
                }
                (hi, hi_t) = (c, t);
                step *= 2;
            }
        }
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            let Some((ok, t)) = survives(mid)? else {
                return Ok(None);
            };
            if ok {
                lo = mid;
            } else {
                (hi, hi_t) = (mid, t);
            }
        }
        Ok(Some((lo, hi, hi_t)))
    })()?;
    let Some((lo, hi, hi_t)) = bracket else {
        return safe_push_law(kind, p, opts, law);
    };
    if lo == top {
        return Ok(SafePush {
            status: PushStatus::AboveCap,
            safe: lat.cap,
            fall: f64::NAN,
            fall_time: f64::NAN,
            survivor_above: None,
            simulations: sims,
            failures,
        });
    }
    let (safe, fall) = match (lat.push(lo), lat.push(hi)) {
        (Some(a), Some(b)) => (a, b),
        _ => return safe_push_law(kind, p, opts, law),
    };
    // 3. the coarse pushes above the first coarse push at or above the fall
    let per = 1u64 << lat.refine;
    let k_fall = hi.div_ceil(per);
    let mut survivor_above = None;
    for k in k_fall + 1..=lat.coarse {
        let s = lat.coarse_push(k);
        let o = push_scaled(kind, p, opts, s, scale, law)?.outcome;
        sims += 1;
        if matches!(o, PushOutcome::Failed { .. }) {
            failures += 1;
        }
        if !o.is_fall() {
            survivor_above = Some(s);
            break;
        }
    }
    Ok(SafePush {
        status: PushStatus::Bracketed,
        safe,
        fall,
        fall_time: hi_t,
        survivor_above,
        simulations: sims,
        failures,
    })
}
