//! The highest-speed chart over two board or stance parameters: the r-scaling fast path
//! (the set of 1/r keeping the margin, found once) and the direct speed scan for damped
//! trucks.
#![allow(non_snake_case)]

use super::*;

/// The keys a highest-speed chart may vary: the board and the stance. Truck damping c_t
/// breaks the r-scaling of the fast path, so a chart with a c_t axis or a damped base is
/// computed by the direct scan over speed ([`ChartMethod::SpeedScan`]).
pub const CHART_KEYS: [&str; 5] = ["kappa_deg", "s_t", "a", "l", "c_t"];

/// How a highest-speed chart was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChartMethod {
    /// The undamped board (c_t = 0 everywhere): the set of 1/r keeping the margin, found
    /// once ([`margin_set`]), and per board a quadratic in V ([`highest_speed`]); the
    /// speed is exact up to the bisection.
    RScaling,
    /// Damped trucks (c_t > 0 somewhere): the best margin ([`design_at`]'s gain search) at
    /// each of `speed_points` equally spaced speeds per board, upwards until the first
    /// speed that misses the margin; the speed is the last one that keeps it, so it lies
    /// within one speed step below the true one.
    SpeedScan,
}

/// What a highest-speed chart computes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ChartOptions {
    /// The rider and the board (the marked point is the board's own x and y).
    pub base: Params,
    /// Horizontal axis (a board or stance key).
    pub x: SweepAxis,
    /// Vertical axis.
    pub y: SweepAxis,
    /// The speeds considered: from `speed_min` to `speed_max` \[m/s\].
    pub speed_min: f64,
    /// Largest speed considered \[m/s\].
    pub speed_max: f64,
    /// The margin asked for: delay margin ≥ (1 + fraction) τ (0.10 = 10 %).
    pub fraction: f64,
    /// Points of the scan over 1/r that finds the set of r keeping the margin (odd ≥ 11;
    /// the undamped fast path).
    pub r_scan: usize,
    /// Speeds from `speed_min` to `speed_max` (ends included, 2 to 10000) of the direct
    /// scan used for damped trucks ([`ChartMethod::SpeedScan`]).
    pub speed_points: usize,
    /// Use the direct scan on an undamped board too (a check of the fast path; slower).
    pub force_scan: bool,
    /// The gain search.
    pub search: SearchOptions,
    /// Threads.
    pub threads: Option<usize>,
}

impl ChartOptions {
    /// Checked options.
    pub fn new(
        base: Params,
        x: SweepAxis,
        y: SweepAxis,
        speed_min: f64,
        speed_max: f64,
    ) -> Result<Self, DesignError> {
        let o = ChartOptions {
            base,
            x,
            y,
            speed_min,
            speed_max,
            fraction: 0.10,
            r_scan: 161,
            speed_points: 20,
            force_scan: false,
            search: SearchOptions::default(),
            threads: None,
        };
        o.validate()?;
        Ok(o)
    }

    /// Everything checked before any work.
    pub fn validate(&self) -> Result<(), DesignError> {
        self.search.validate()?;
        executor::check_threads(self.threads)?;
        for ax in [&self.x, &self.y] {
            let key = crate::params::canonical_key(&ax.key).unwrap_or(&ax.key);
            if !CHART_KEYS.contains(&key) {
                return Err(bad(
                    "chart axis",
                    crate::fmt::echo(&ax.key),
                    format!(
                        "a board or stance parameter: {} (κ in degrees)",
                        CHART_KEYS.join(", ")
                    ),
                ));
            }
        }
        if crate::params::canonical_key(&self.x.key) == crate::params::canonical_key(&self.y.key) {
            return Err(bad("chart axes", &self.x.key, "the two axes must differ"));
        }
        if !(self.speed_min.is_finite() && self.speed_max.is_finite())
            || self.speed_min < 0.0
            || self.speed_min >= self.speed_max
            || self.speed_max > 1e3
        {
            return Err(bad(
                "speeds",
                format!("{}..{}", num(self.speed_min), num(self.speed_max)),
                "0 ≤ MIN < MAX ≤ 1000 m/s",
            ));
        }
        if !(self.fraction.is_finite() && (0.0..=10.0).contains(&self.fraction)) {
            return Err(bad(
                "margin",
                num(self.fraction),
                "a fraction in [0, 10] (0.1 = 10 % above τ)",
            ));
        }
        if self.r_scan < 11 || self.r_scan > 100_001 || self.r_scan.is_multiple_of(2) {
            return Err(bad(
                "r_scan",
                self.r_scan,
                "an odd whole number from 11 to 100001",
            ));
        }
        let n = self.x.points as u128 * self.y.points as u128;
        if n > 4_000_000 {
            return Err(bad("chart", n, "at most 4000000 points"));
        }
        self.base.validate().map_err(|e| DesignError::Param {
            at: "the base parameters".into(),
            source: e,
        })?;
        if self.base.tau <= 0.0 {
            return Err(bad(
                "tau",
                num(self.base.tau),
                "a design needs the rider's reflex delay τ > 0",
            ));
        }
        if let Some((tp, _)) = self.base.separate_delays() {
            return Err(bad(
                "tau_P",
                num(tp),
                "the highest-speed chart is derived for one reflex delay (its target margin \
                 and its r-scaling are of τ); `wobble design` over speed takes separate \
                 delays: leave tau_P and tau_D out of the chart",
            ));
        }
        if !(2..=10_000).contains(&self.speed_points) {
            return Err(bad(
                "speed_points",
                self.speed_points,
                "a whole number of speeds from 2 to 10000",
            ));
        }
        Ok(())
    }

    /// The method this chart uses: the r-scaling fast path when the base is undamped,
    /// neither axis is c_t and `force_scan` is off; the direct scan over speed otherwise.
    pub fn method(&self) -> ChartMethod {
        let damped_axis = [&self.x, &self.y]
            .iter()
            .any(|ax| crate::params::canonical_key(&ax.key) == Some("c_t"));
        if self.force_scan || damped_axis || self.base.c_t != 0.0 {
            ChartMethod::SpeedScan
        } else {
            ChartMethod::RScaling
        }
    }

    /// The i-th speed of the direct scan.
    fn scan_speed(&self, k: usize) -> f64 {
        let n = self.speed_points;
        if k + 1 == n {
            self.speed_max
        } else {
            self.speed_min + (self.speed_max - self.speed_min) * k as f64 / (n - 1) as f64
        }
    }

    /// The highest speed of the direct scan for board `p`: the last scanned speed before
    /// the first one whose best delay margin ([`best_delay_margin`]) misses the target;
    /// None when the first speed misses it already.
    fn scan_highest_speed(&self, p: &Params) -> Result<Option<f64>, DesignError> {
        let target = (1.0 + self.fraction) * p.tau;
        let mut last = None;
        for k in 0..self.speed_points {
            let mut q = *p;
            q.V = self.scan_speed(k);
            if best_delay_margin(&q, &self.search)? < target {
                break;
            }
            last = Some(q.V);
        }
        Ok(last)
    }

    fn params_at(&self, i: usize, j: usize) -> Result<Params, DesignError> {
        let p = crate::grid::Grid::new(&self.base, &self.x, &self.y)
            .params_at(i, j)
            .map_err(|e| DesignError::Param {
                at: format!("{} = {}, {} = {}", e.x_key, num(e.x), e.y_key, num(e.y)),
                source: *e.reason,
            })?;
        if p.s_t <= 0.0 {
            let (x, y) = (self.x.value(i), self.y.value(j));
            let at = format!("{} = {}, {} = {}", self.x.key, num(x), self.y.key, num(y));
            return Err(bad("s_t", num(p.s_t), format!("s_t > 0 (at {at})")));
        }
        Ok(p)
    }
}

/// s = 1/r = α_g α_V θ_a/(α_st² + α_V² θ_h) of `p` at speed `v` (0 when a = 0 or v = 0).
pub fn inverse_r(p: &Params, v: f64) -> f64 {
    let g = Groups::new(p);
    let av = v / p.h;
    g.alpha_g * av * g.theta_a / (g.alpha_st * g.alpha_st + av * av * g.theta_h)
}

/// The set of s = 1/r ∈ [−s_max, s_max] at which the best dimensionless delay margin
/// τ̃*(r) is at least `target_tilde`: a union of closed intervals, found by scanning
/// `n` equally spaced s (s = 0 included) and bisecting each change (40 halvings).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginSet {
    /// The intervals [s₀, s₁], increasing.
    pub intervals: Vec<(f64, f64)>,
    /// The scanned s.
    pub s: Vec<f64>,
    /// τ̃*(1/s) at the scanned s.
    pub tau_tilde: Vec<f64>,
    /// The target τ̃.
    pub target_tilde: f64,
}

impl MarginSet {
    /// Whether s lies in the set (closed, with 10⁻⁹ relative slack for the boundaries).
    pub fn contains(&self, s: f64) -> bool {
        let eps = 1e-9 * self.s.last().map_or(1.0, |x| x.abs().max(1e-300));
        self.intervals
            .iter()
            .any(|&(a, b)| s >= a - eps && s <= b + eps)
    }
}

/// Parameters with the board's r set to 1/s through the eccentricity a (every design
/// number depends on the board only through r, see the module doc), at the speed V*
/// (3.4.32) where the needed |a| is smallest; where even that would put the skater
/// beyond a truck (|a| > 0.9 l) the spring is softened, a ∝ √s_t at V*.
pub(super) fn params_with_inverse_r(base: &Params, s: f64) -> Params {
    let at = |p: &Params| {
        let mut p = *p;
        p.V = crate::linear::critical::v_star(&p);
        let g = Groups::new(&p);
        let av = p.V / p.h;
        // s = α_g α_V θ_a / stiffness  ⇒  θ_a = s · stiffness/(α_g α_V), a = θ_a l/tan κ
        let theta_a = s * g.stiffness() / (g.alpha_g * av);
        p.a = theta_a * p.l / p.tan_kappa();
        p
    };
    let mut p = at(base);
    if p.a.abs() > 0.9 * p.l {
        let mut q = *base;
        q.s_t *= (0.9 * p.l / p.a.abs()).powi(2);
        p = at(&q);
    }
    p
}

/// The best dimensionless margin τ̃* at s = 1/r (see [`MarginSet`]).
pub fn best_margin_tilde(base: &Params, s: f64, o: &SearchOptions) -> Result<f64, DesignError> {
    let p = params_with_inverse_r(base, s);
    p.validate().map_err(|e| DesignError::Param {
        at: format!("1/r = {}", num(s)),
        source: e,
    })?;
    let sc = scales(&p);
    let bx = gain_box(&sc, o.static_margin);
    let best = maximise(
        &|pt, q| margin_at(&p, &sc, pt, q),
        bx.lo,
        bx.hi,
        o.grid,
        o.seeds,
    );
    Ok(best.value * sc.alpha_g)
}

/// [`MarginSet`] for the rider of `base` (τ, h, g) and the margin `(1 + fraction) τ`.
pub fn margin_set(
    base: &Params,
    s_max: f64,
    fraction: f64,
    n: usize,
    o: &SearchOptions,
    threads: Option<usize>,
) -> Result<MarginSet, DesignError> {
    margin_set_with(base, s_max, fraction, n, o, threads, &|_, _| {})
}

/// [`margin_set`] calling `progress(done, n)` after each scanned value of 1/r and after
/// each bisection step (with done = n then), so a caller can show progress or stop.
pub(super) fn margin_set_with(
    base: &Params,
    s_max: f64,
    fraction: f64,
    n: usize,
    o: &SearchOptions,
    threads: Option<usize>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<MarginSet, DesignError> {
    let b = *base;
    let target = (1.0 + fraction) * b.tau * Groups::new(&b).alpha_g;
    let n = n.max(3) | 1;
    let s: Vec<f64> = (0..n)
        .map(|k| {
            if 2 * k + 1 == n {
                0.0
            } else {
                s_max * (2.0 * k as f64 / (n - 1) as f64 - 1.0)
            }
        })
        .collect();
    let done = AtomicUsize::new(0);
    let tt: Vec<f64> = executor::map_indexed(n, threads, &|k| {
        let t = best_margin_tilde(&b, s[k], o);
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
        t
    })?
    .into_iter()
    .collect::<Result<_, _>>()?;
    let ok = |t: f64| t >= target;
    let edge = |mut lo: f64, mut hi: f64, lo_ok: bool| -> Result<f64, DesignError> {
        for _ in 0..40 {
            progress(n, n);
            let mid = 0.5 * (lo + hi);
            if ok(best_margin_tilde(&b, mid, o)?) == lo_ok {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(if lo_ok { lo } else { hi })
    };
    let mut intervals = Vec::new();
    let mut start = ok(tt[0]).then_some(s[0]);
    for k in 1..n {
        match (ok(tt[k - 1]), ok(tt[k])) {
            (false, true) => start = Some(edge(s[k - 1], s[k], false)?),
            (true, false) => {
                let e = edge(s[k - 1], s[k], true)?;
                intervals.push((start.take().unwrap_or(s[k - 1]), e));
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        intervals.push((a, s[n - 1]));
    }
    Ok(MarginSet {
        intervals,
        s,
        tau_tilde: tt,
        target_tilde: target,
    })
}

/// The highest speed up to which `p` keeps the margin at every speed from `v_min`: the
/// first speed in [v_min, v_max] where s(V) = 1/r(V) leaves `set` (v_max if it never
/// does; None if it is outside at v_min already). s(V) crosses an interval end only where
/// θ_h s_b α_V² − α_g θ_a α_V + s_b α_st² = 0, so membership is constant between those
/// speeds and the midpoint of each piece decides it.
pub fn highest_speed(p: &Params, set: &MarginSet, v_min: f64, v_max: f64) -> Option<f64> {
    let g = Groups::new(p);
    let mut cand = vec![v_min, v_max];
    for &(a, b) in &set.intervals {
        for sb in [a, b] {
            let (qa, qb, qc) = (
                g.theta_h * sb,
                -g.alpha_g * g.theta_a,
                sb * g.alpha_st * g.alpha_st,
            );
            let mut roots = Vec::new();
            if qa.abs() < 1e-300 {
                if qb != 0.0 {
                    roots.push(-qc / qb);
                }
            } else {
                let disc = qb * qb - 4.0 * qa * qc;
                if disc >= 0.0 {
                    let sq = disc.sqrt();
                    roots.push((-qb + sq) / (2.0 * qa));
                    roots.push((-qb - sq) / (2.0 * qa));
                }
            }
            cand.extend(roots.into_iter().map(|av| av * p.h));
        }
    }
    cand.retain(|v| v.is_finite() && *v >= v_min && *v <= v_max);
    cand.sort_by(f64::total_cmp);
    cand.dedup();
    for w in cand.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        if !set.contains(inverse_r(p, mid)) {
            return (w[0] > v_min || set.contains(inverse_r(p, v_min))).then_some(w[0]);
        }
    }
    Some(v_max)
}

/// A highest-speed chart: per (x, y) the highest speed up to which the rider keeps the
/// margin ([`highest_speed`] on the undamped fast path, the direct scan over speed for
/// damped trucks, see [`ChartMethod`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HighestSpeedChart {
    /// The options.
    pub options: ChartOptions,
    /// Row-major (index j · nx + i): the highest speed \[m/s\], NaN where no speed in the
    /// range keeps the margin.
    pub speed: Vec<f64>,
    /// How it was computed.
    pub method: ChartMethod,
    /// The set of 1/r keeping the margin (the r-scaling fast path only).
    pub set: Option<MarginSet>,
    /// The board's own point (x, y) and its highest speed (NaN: none).
    pub current: (f64, f64, f64),
    /// The delay margin asked for \[s\].
    pub target_margin: f64,
}

/// The chart of [`ChartOptions`].
pub fn highest_speed_chart(o: &ChartOptions) -> Result<HighestSpeedChart, DesignError> {
    highest_speed_chart_with(o, &|_, _| {})
}

/// [`highest_speed_chart`] calling `progress(done, total)` as the work goes: boards
/// scanned of all boards (the speed scan) or values of 1/r of [`ChartOptions::r_scan`]
/// (the r-scaling path, also after each bisection step). The callback may unwind to stop
/// the chart (the Python package's Ctrl-C does); the chart is the same whatever it does
/// otherwise.
pub fn highest_speed_chart_with(
    o: &ChartOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<HighestSpeedChart, DesignError> {
    o.validate()?;
    let (nx, ny) = (o.x.points, o.y.points);
    let pts: Vec<Params> = (0..nx * ny)
        .map(|k| o.params_at(k % nx, k / nx))
        .collect::<Result<_, _>>()?;
    let cx = o.base.get(&o.x.key).unwrap_or(f64::NAN);
    let cy = o.base.get(&o.y.key).unwrap_or(f64::NAN);
    if o.method() == ChartMethod::SpeedScan {
        // each board scans upwards and stops at its first miss; the boards in parallel,
        // the current board last (map_indexed keeps the order)
        let all: Vec<Params> = pts.iter().copied().chain([o.base]).collect();
        let done = AtomicUsize::new(0);
        let out = executor::map_indexed(all.len(), o.threads, &|k| {
            let v = o.scan_highest_speed(&all[k]);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, all.len());
            v
        })?
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
        let mut speed: Vec<f64> = out.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
        let cur = speed.pop().unwrap_or(f64::NAN);
        return Ok(HighestSpeedChart {
            options: o.clone(),
            method: ChartMethod::SpeedScan,
            speed,
            set: None,
            current: (cx, cy, cur),
            target_margin: (1.0 + o.fraction) * o.base.tau,
        });
    }
    // the largest |1/r| over the chart and the speed range: at an end of the range or at
    // V* (3.4.32), where r is smallest
    let mut s_max: f64 = 0.0;
    for p in pts.iter().chain(std::iter::once(&o.base)) {
        let vs = crate::linear::critical::v_star(p);
        for v in [o.speed_min, o.speed_max, vs] {
            if v >= o.speed_min && v <= o.speed_max {
                s_max = s_max.max(inverse_r(p, v).abs());
            }
        }
    }
    let s_max = if s_max > 0.0 { 1.001 * s_max } else { 1.0 };
    let mut base = o.base;
    base.V = o.speed_max;
    let set = margin_set_with(
        &base, s_max, o.fraction, o.r_scan, &o.search, o.threads, progress,
    )?;
    let speed: Vec<f64> = pts
        .iter()
        .map(|p| highest_speed(p, &set, o.speed_min, o.speed_max).unwrap_or(f64::NAN))
        .collect();
    let cur = highest_speed(&o.base, &set, o.speed_min, o.speed_max).unwrap_or(f64::NAN);
    Ok(HighestSpeedChart {
        options: o.clone(),
        method: ChartMethod::RScaling,
        speed,
        set: Some(set),
        current: (cx, cy, cur),
        target_margin: (1.0 + o.fraction) * o.base.tau,
    })
}
