//! The map over a grid of two parameters: [`BasinOptions`], [`basin_map`], tiles of cells.

use super::*;

/// What to map.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct BasinOptions {
    /// The model (pd or delayed-pd).
    pub model: ModelKind,
    /// The parameters that are not varied.
    pub base: Params,
    /// Horizontal axis (index i, fastest).
    pub x: SweepAxis,
    /// Vertical axis (index j).
    pub y: SweepAxis,
    /// The search at each point.
    pub push: PushOptions,
    /// Largest number of points allowed ([`DEFAULT_MAX_POINTS`]).
    pub max_points: usize,
    /// Refuse a map whose estimated integration steps exceed this
    /// ([`SimProblem::min_steps`](crate::simulate::SimProblem::min_steps) of each point; default [`DEFAULT_MAX_STEPS`]), so that a mistyped
    /// horizon or grid is an error rather than a run of days.
    pub max_steps: u64,
    /// Worker threads; `None`: rayon's global pool (all cores, or `RAYON_NUM_THREADS`).
    /// The result does not depend on it.
    pub threads: Option<usize>,
    /// A user control law in place of the parameters' PD law (issue 27; the undamped
    /// delayed skater, [`crate::capability::require_user_law`]), `None`: the parameters'
    /// law. Every push is a run with it ([`crate::simulate::SimProblem::controller`]) to the
    /// horizon (no early capture: its chunks line up with the one delay τ only), and the
    /// linear verdict is its own ([`crate::linear::law::stability_with`]), of its
    /// linearisation ([`crate::controller::TermsLaw::linearisation`]) for a law without a
    /// transfer function of its own (a Python callable). The axes cannot be P, D, tau (the
    /// law replaces them) nor s_t (the law's torque m_c = M_c/s_t was made at the base's).
    pub law: Option<crate::controller::LawRef>,
}

impl BasinOptions {
    /// A map with the default search and limits; the axes must differ.
    pub fn new(
        model: ModelKind,
        base: Params,
        x: SweepAxis,
        y: SweepAxis,
    ) -> Result<Self, BasinError> {
        check_model(model, &base)?;
        crate::grid::Grid::check_distinct(&x, &y).map_err(SweepError::from)?;
        Ok(BasinOptions {
            model,
            base,
            x,
            y,
            push: PushOptions::default(),
            max_points: DEFAULT_MAX_POINTS,
            max_steps: DEFAULT_MAX_STEPS,
            threads: None,
            law: None,
        })
    }

    /// The map with the user law `law` ([`BasinOptions::law`]), checked.
    ///
    /// ## Errors
    /// What [`BasinOptions::check_law`] refuses.
    pub fn with_law(
        mut self,
        law: crate::controller::SharedController,
    ) -> Result<Self, BasinError> {
        self.law = Some(law.into());
        self.check_law()?;
        Ok(self)
    }

    /// Refuse a user law the map cannot take: a model other than the undamped delayed
    /// skater ([`crate::capability::require_user_law`]), the parameters' own law keys
    /// ([`crate::controller::user_law_params`]), an axis over P, D, tau or s_t, a law
    /// without a linear verdict ([`crate::controller::TermsLaw::linearisation`]). Nothing
    /// without a law.
    pub fn check_law(&self) -> Result<(), BasinError> {
        let Some(law) = &self.law else {
            return Ok(());
        };
        crate::capability::require_user_law(
            crate::capability::Analysis::Basin,
            self.model,
            &self.base,
        )?;
        crate::controller::user_law_params(&self.base).map_err(SimError::from)?;
        for (name, a) in [("x", &self.x), ("y", &self.y)] {
            if ["P", "D", "tau", "s_t"].contains(&a.key.as_str()) {
                return Err(BasinError::InvalidOption {
                    field: name,
                    value: a.key.clone(),
                    allowed: "a map with a user control law cannot vary P, D or tau (the law \
                              replaces them) nor s_t (its torque m_c = M_c/s_t is made at the \
                              base's s_t): map over the board, the rider or the speed"
                        .into(),
                });
            }
        }
        // a law without a linear verdict is bad input (the controller), not a failed run
        linear_law(&law.0).map_err(|e| match e {
            crate::error::ParamError::Choice { value, allowed, .. } => BasinError::InvalidOption {
                field: "controller",
                value,
                allowed,
            },
            e => SimError::from(e).into(),
        })?;
        Ok(())
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.points.saturating_mul(self.y.points)
    }

    /// Refuse `steps`, the estimated integration steps of the map's first `points`, above
    /// [`BasinOptions::max_steps`]. The estimate counts, without early capture
    /// (`capture = 0`), one run to the horizon per point ([`SimProblem::min_steps`] of
    /// each; a point searches its push with several), the least a point whose pushes
    /// survive costs; with early capture a survived run may stop long before the horizon,
    /// so nothing is counted then.
    fn check_steps(&self, steps: f64, points: usize) -> Result<(), BasinError> {
        if self.push.capture > 0.0 || steps <= self.max_steps as f64 {
            return Ok(());
        }
        let of = if points < self.len() {
            format!(" in the first {points} of {} points", self.len())
        } else {
            String::new()
        };
        Err(BasinError::InvalidOption {
            field: "points",
            value: format!("{} × {}", self.x.points, self.y.points),
            allowed: format!(
                "with capture = 0 every survived push runs to the horizon of {} s: at least {} integration steps{of} (one run per point, each at least the steps its solver must take), more than the limit of {}; use fewer points, a shorter horizon or capture > 0, or raise --max-steps",
                crate::fmt::num(self.push.horizon),
                crate::fmt::num(steps.round()),
                crate::fmt::num(self.max_steps as f64)
            ),
        })
    }

    /// Never true for checked axes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Validated parameters at (i, j).
    pub fn params_at(&self, i: usize, j: usize) -> Result<Params, BasinError> {
        Ok(self
            .grid()
            .params_checked(i, j, |p| self.model.check_params(p))
            .map_err(SweepError::from)?)
    }

    /// The grid of the map.
    pub fn grid(&self) -> crate::grid::Grid<'_> {
        crate::grid::Grid::new(&self.base, &self.x, &self.y)
    }

    /// Check everything that can be checked before any simulation: the options, the size,
    /// the keys (an initial condition cannot be an axis: the push sets it) and every
    /// grid point's parameters.
    pub fn validate(&self) -> Result<(), BasinError> {
        self.push.validate()?;
        self.check_law()?;
        crate::executor::check_threads(self.threads).map_err(|e| BasinError::InvalidOption {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        })?;
        let points = self.x.points as u128 * self.y.points as u128;
        if points > self.max_points as u128 {
            return Err(BasinError::TooLarge {
                nx: self.x.points,
                ny: self.y.points,
                points,
                limit: self.max_points,
            });
        }
        for a in [&self.x, &self.y] {
            if a.key.starts_with("initial.") || Params::default().get(&a.key).is_none() {
                return Err(BasinError::InvalidOption {
                    field: "axis",
                    value: a.key.clone(),
                    allowed: format!(
                        "an axis must be a parameter, not an initial condition (the push sets \
                         those); one of {}",
                        crate::params::KEYS.join(", ")
                    ),
                });
            }
        }
        let so = self.push.sim_options();
        let mut steps = 0.0;
        for j in 0..self.y.points {
            for i in 0..self.x.points {
                let p = self.params_at(i, j)?;
                let mut problem = SimProblem::new(self.model, &p)
                    .t_end(so.t_end)
                    .method(so.method);
                if let Some(l) = &self.law {
                    crate::controller::user_law_params(&p).map_err(SimError::from)?;
                    problem = problem.controller(l.0.clone());
                }
                let (run, _) = problem.min_steps();
                if run.is_nan() || run > so.max_stored_steps as f64 {
                    // a run that cannot fit its stored steps would count as a fall: refused
                    crate::simulate::check_run_length(
                        self.model,
                        &p,
                        so.t_end,
                        so.max_stored_steps,
                        "horizon",
                        so.method,
                    )
                    .map_err(BasinError::from)?;
                }
                steps += run;
                // a sum of lower bounds: refused as soon as it is over the limit
                self.check_steps(steps, j * self.x.points + i + 1)?;
            }
        }
        Ok(())
    }
}

/// One point of a map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BasinCell {
    /// The safe push.
    pub push: SafePush,
    /// Linear verdict of straight-line motion (`None`: undecided).
    pub verdict: Option<Verdict>,
    /// Spectral abscissa [1/s] (NaN when undecided).
    pub abscissa: f64,
    /// The neutral coefficient d̃ = α_V θ_a D/s_t (3.4.14); NaN for a distributed delay
    /// (a gamma kernel or a window: a retarded equation, no difference operator).
    pub d_tilde: f64,
    /// |d̃| ≥ 1: the difference operator is unstable (essentially unstable point).
    pub neutral_unstable: bool,
}

/// A finished map: cells row-major, `cells[j * nx + i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinMap {
    /// What was mapped.
    pub spec: BasinOptions,
    /// One cell per point.
    pub cells: Vec<BasinCell>,
    /// Warnings (|d̃| ≥ 1 inside the ranges, non-monotone points, solver failures, caps).
    pub warnings: Vec<String>,
}

impl BasinMap {
    /// The cell at (i, j).
    pub fn cell(&self, i: usize, j: usize) -> &BasinCell {
        &self.cells[j * self.spec.x.points + i]
    }
    /// Simulations run in total.
    pub fn simulations(&self) -> u64 {
        self.cells.iter().map(|c| c.push.simulations as u64).sum()
    }
    /// Points of each status, in the order linearly-unstable, bracketed, above-cap.
    pub fn status_counts(&self) -> [(PushStatus, usize); 3] {
        let n = |s| self.cells.iter().filter(|c| c.push.status == s).count();
        [
            (
                PushStatus::LinearlyUnstable,
                n(PushStatus::LinearlyUnstable),
            ),
            (PushStatus::Bracketed, n(PushStatus::Bracketed)),
            (PushStatus::AboveCap, n(PushStatus::AboveCap)),
        ]
    }
}

pub use crate::executor::Progress;

/// One point (i, j) of the map on its own: the linear verdict and, where straight-line
/// motion is asymptotically stable, the safe push by the full search. With
/// [`PushOptions::warm_start`] off, [`basin_map`] is this over the grid; with it on (the
/// default) only the first point of each row is, and the map's cells are [`row_cells`].
pub fn cell_at(spec: &BasinOptions, i: usize, j: usize) -> Result<BasinCell, BasinError> {
    cell_after(spec, i, j, None)
}

/// Point (i, j), its search warm-started from the lattice index `guess` if given.
pub(super) fn cell_after(
    spec: &BasinOptions,
    i: usize,
    j: usize,
    guess: Option<u64>,
) -> Result<BasinCell, BasinError> {
    let p = spec.params_at(i, j)?;
    let law = spec.law.as_ref().map(|l| &l.0);
    let (verdict, abscissa, d_tilde, neutral_unstable) = match law {
        None => {
            let (verdict, abscissa) = match sweep::evaluate(spec.model, &p, None) {
                Ok((c, _)) => (c.verdict, c.abscissa),
                Err(_) => (None, f64::NAN),
            };
            // d̃ is the neutral coefficient of one fixed delay; a distributed one (gamma
            // kernel, window) makes the equation retarded: no difference operator (as the
            // amplitude sweep's points say)
            let d_tilde = match p.distributed_delay() {
                true => f64::NAN,
                false => Groups::new(&p).d_tilde.unwrap_or(f64::NAN),
            };
            (verdict, abscissa, d_tilde, d_tilde.abs() >= 1.0)
        }
        Some(l) => law_cell(&p, l),
    };
    let push = if verdict == Some(Verdict::AsymptoticallyStable) {
        match guess {
            Some(_) if spec.push.warm_start => {
                safe_push_near(spec.model, &p, &spec.push, guess, law)?
            }
            _ => safe_push_law(spec.model, &p, &spec.push, law)?,
        }
    } else {
        SafePush::unstable()
    };
    Ok(BasinCell {
        push,
        verdict,
        abscissa,
        d_tilde,
        neutral_unstable,
    })
}

/// The points `cols` of row `j`, as in [`basin_map`]: with [`PushOptions::warm_start`] the
/// row is computed from its first point (i = 0) left to right, each search started from its
/// left neighbour's bracket, and the points before `cols.start` are computed and dropped;
/// without it each point is [`cell_at`]. `each` is called after every point computed.
/// Front ends that schedule the rows themselves (to stop between rows) call this.
pub fn row_cells(
    spec: &BasinOptions,
    j: usize,
    cols: std::ops::Range<usize>,
    each: &dyn Fn(),
) -> Result<Vec<BasinCell>, BasinError> {
    if cols.start >= cols.end || cols.end > spec.x.points || j >= spec.y.points {
        return Err(BasinError::InvalidOption {
            field: "cells",
            value: format!("row {j}, points {}..{}", cols.start, cols.end),
            allowed: format!(
                "a row below {} and a non-empty range within 0..{}",
                spec.y.points, spec.x.points
            ),
        });
    }
    let from = if spec.push.warm_start { 0 } else { cols.start };
    let lat = Lattice::new(&spec.push);
    let index = |c: &BasinCell| lat.as_ref().and_then(|l| l.index_of(&c.push));
    let mut out = Vec::with_capacity(cols.len());
    // the lattice indices of the two points to the left
    let (mut left, mut left2): (Option<u64>, Option<u64>) = (None, None);
    for i in from..cols.end {
        // linear extrapolation from the two left neighbours, else the nearest one
        let guess = match (left, left2) {
            (Some(a), Some(b)) => Some((2 * a).saturating_sub(b)),
            (a, _) => a,
        };
        let c = cell_after(spec, i, j, guess)?;
        each();
        if i >= cols.start {
            out.push(c);
        }
        left2 = left;
        left = index(&c);
    }
    Ok(out)
}

/// Compute a safe-perturbation map. See the [module documentation](crate::basin).
pub fn basin_map(spec: &BasinOptions, progress: Progress<'_>) -> Result<BasinMap, BasinError> {
    check_model(spec.model, &spec.base)?;
    spec.validate()?;
    let n = spec.len();
    let nx = spec.x.points;
    let done = AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
    if spec.threads == Some(0) {
        return Err(BasinError::InvalidOption {
            field: "threads",
            value: "0".into(),
            allowed: "at least 1 thread".into(),
        });
    }
    let cells = if spec.push.warm_start {
        // one task per row: each row is a chain of warm starts from its first point
        let rows = crate::executor::map_indexed(spec.y.points, spec.threads, &|j| {
            row_cells(spec, j, 0..nx, &tick)
        })
        .map_err(exec_error)?;
        let mut cells = Vec::with_capacity(n);
        for r in rows {
            cells.extend(r?);
        }
        cells
    } else {
        let work = |idx: usize| -> Result<BasinCell, BasinError> {
            let c = cell_at(spec, idx % nx, idx / nx);
            tick();
            c
        };
        let results = crate::executor::map_indexed(n, spec.threads, &work).map_err(exec_error)?;
        results.into_iter().collect::<Result<Vec<_>, _>>()?
    };
    let warnings = map_warnings(spec, &cells);
    Ok(BasinMap {
        spec: spec.clone(),
        cells,
        warnings,
    })
}

/// The cells `cells` (flat indices `j · nx + i`) of the map — a tile — in order: bit for
/// bit the same as those cells of [`basin_map`] (each row piece is [`row_cells`], which
/// computes a row from its first point as the map does, so a tile that starts inside a row
/// recomputes that row's points before it), so a distributed front end can hand out ranges
/// (whole rows cost nothing extra) and place the results by index, then finish the map
/// with [`BasinMap::from_cells`]. Checks the options and the
/// tile's points first; the error is then the first in index order, as in [`basin_map`]
/// (which checks every point of the grid first: [`BasinOptions::validate`]). Row pieces
/// run on [`BasinOptions::threads`] threads (`Some(1)`: the calling thread).
pub fn basin_cells(
    spec: &BasinOptions,
    cells: std::ops::Range<usize>,
) -> Result<Vec<BasinCell>, BasinError> {
    check_model(spec.model, &spec.base)?;
    spec.push.validate()?;
    spec.check_law()?;
    if cells.start >= cells.end || cells.end > spec.len() {
        return Err(BasinError::InvalidOption {
            field: "cells",
            value: format!("{}..{}", cells.start, cells.end),
            allowed: format!("a non-empty range within 0..{}", spec.len()),
        });
    }
    let nx = spec.x.points;
    for k in cells.clone() {
        spec.params_at(k % nx, k / nx)?;
    }
    // the tile's pieces of rows, each computed as in the whole map
    let pieces = spec.grid().row_pieces(cells.clone());
    let rows = if spec.push.warm_start {
        crate::executor::map_indexed(pieces.len(), spec.threads, &|w| {
            let (j, cols) = pieces[w].clone();
            row_cells(spec, j, cols, &|| {})
        })
        .map_err(exec_error)?
    } else {
        let first = cells.start;
        let results = crate::executor::map_indexed(cells.len(), spec.threads, &|w| {
            let k = first + w;
            cell_at(spec, k % nx, k / nx)
        })
        .map_err(exec_error)?;
        return results.into_iter().collect();
    };
    let mut out = Vec::with_capacity(cells.len());
    for r in rows {
        out.extend(r?);
    }
    Ok(out)
}

/// The law whose linear verdict a map with `law` takes: `law` itself when its transfer
/// function is a quasi-polynomial, else its linearisation about straight running
/// ([`crate::controller::TermsLaw::linearisation`]: a Python callable).
pub(super) fn linear_law(
    law: &crate::controller::SharedController,
) -> Result<crate::controller::SharedController, crate::error::ParamError> {
    if law.quasi_polynomial().is_some() {
        return Ok(law.clone());
    }
    Ok(std::sync::Arc::new(
        crate::controller::TermsLaw::linearisation(&**law)?,
    ))
}

/// A point's linear verdict, spectral abscissa, neutral coefficient and whether the
/// difference operator is unstable, with the user law `law`
/// ([`crate::linear::law::stability_with`] of [`linear_law`]): d̃ = α_V θ_a Σ_k g_k over
/// the law's delayed σ terms (d̃ = α_V θ_a d (3.4.14) for the PD law), flagged when the
/// report finds the difference operator 1 + Σ_k α_V θ_a g_k e^{−λτ_k} unstable.
fn law_cell(
    p: &Params,
    law: &crate::controller::SharedController,
) -> (Option<Verdict>, f64, f64, bool) {
    let Ok(lin) = linear_law(law) else {
        return (None, f64::NAN, f64::NAN, false);
    };
    let g = Groups::new(p);
    let av_ta = g.alpha_V * g.theta_a;
    let d_sum: f64 = lin
        .quasi_polynomial()
        .unwrap_or_default()
        .iter()
        .filter(|(c, tau)| *tau > 0.0 && c.len() > 1)
        .map(|(c, _)| c[1])
        .sum();
    let d_tilde = d_sum * av_ta;
    match crate::linear::law::stability_with(p, &*lin) {
        Ok(s) => (
            Some(s.verdict),
            s.rightmost_roots.first().map_or(f64::NAN, |z| z.re),
            d_tilde,
            s.chain.is_some_and(|c| !c.difference_operator_stable),
        ),
        Err(_) => (None, f64::NAN, d_tilde, false),
    }
}

pub(crate) fn exec_error(e: crate::executor::ExecError) -> BasinError {
    BasinError::InvalidOption {
        field: e.field,
        value: e.value,
        allowed: e.allowed,
    }
}

impl BasinMap {
    /// The map of `spec` from all its cells in index order (e.g. the tiles of
    /// [`basin_cells`] put together), with the warnings of [`basin_map`].
    pub fn from_cells(spec: BasinOptions, cells: Vec<BasinCell>) -> Result<Self, BasinError> {
        if cells.len() != spec.len() {
            return Err(BasinError::InvalidOption {
                field: "cells",
                value: cells.len().to_string(),
                allowed: format!(
                    "a {} × {} map has {} cells",
                    spec.x.points,
                    spec.y.points,
                    spec.len()
                ),
            });
        }
        let warnings = map_warnings(&spec, &cells);
        Ok(BasinMap {
            spec,
            cells,
            warnings,
        })
    }
}

/// The warnings of a finished map (|d̃| ≥ 1 points, non-monotone survival, integrator
/// stops, points above the cap), as [`basin_map`] reports them.
pub fn map_warnings(spec: &BasinOptions, cells: &[BasinCell]) -> Vec<String> {
    let mut w = Vec::new();
    let neutral = cells.iter().filter(|c| c.neutral_unstable).count();
    if neutral > 0 {
        w.push(format!(
            "{neutral} of {} points have |d̃| ≥ 1 (the neutral difference operator is \
             unstable; marked neutral_unstable, safe push 0)",
            cells.len()
        ));
    }
    let nonmono: Vec<usize> = (0..cells.len())
        .filter(|&k| cells[k].push.survivor_above.is_some())
        .collect();
    if let Some(&k) = nonmono.first() {
        let (i, j) = (k % spec.x.points, k / spec.x.points);
        w.push(format!(
            "{} points are not monotone: a push above the first fall was survived (first at \
             {} = {}, {} = {}: fell at {:.4}, survived {:.4}); their safe push is the one \
             below the first fall",
            nonmono.len(),
            spec.x.key,
            spec.x.value(i),
            spec.y.key,
            spec.y.value(j),
            cells[k].push.fall,
            cells[k].push.survivor_above.unwrap_or(f64::NAN)
        ));
    }
    let failures: u32 = cells.iter().map(|c| c.push.failures).sum();
    if failures > 0 {
        w.push(format!(
            "{failures} simulations were stopped by the integrator (counted as falls)"
        ));
    }
    let capped = cells
        .iter()
        .filter(|c| c.push.status == PushStatus::AboveCap)
        .count();
    if capped > 0 {
        w.push(format!(
            "{capped} points survived the largest push tried ({} = {}): their safe push is at \
             least that (status above-cap)",
            spec.push.perturbation.name(),
            spec.push.cap()
        ));
    }
    let undecided = cells.iter().filter(|c| c.verdict.is_none()).count();
    if undecided > 0 {
        w.push(format!(
            "{undecided} points have no linear verdict (root finder failed or singular); \
             they were given safe push 0"
        ));
    }
    w
}
