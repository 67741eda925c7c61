//! The sweep over the grid: rows in parallel, each in order of increasing x (the warm
//! start), written into its own slice so that the result does not depend on the threads.

use super::*;

/// The outcome at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The verdict; `None` when it cannot be decided here: the PD skater's implicit
    /// equation is singular (1 + α_V θ_a d = 0, on the curve (3.3.16)) or the root finder
    /// failed.
    pub verdict: Option<Verdict>,
    /// Spectral abscissa sup Re λ [1/s] (NaN when undecided).
    pub abscissa: f64,
    /// Number of characteristic roots with Re λ > 0 (with multiplicity). `None` when
    /// undefined: a root on the imaginary axis (delayed skater), infinitely many
    /// (essentially unstable), or undecided. For the polynomial models roots on the axis
    /// are not counted (the self-balancing board always has one at λ = 0).
    pub unstable: Option<u32>,
}

impl Cell {
    pub(super) const UNDECIDED: Cell = Cell {
        verdict: None,
        abscissa: f64::NAN,
        unstable: None,
    };

    /// Whether the verdict is (asymptotically or marginally) stable.
    pub fn is_stable(&self) -> bool {
        self.verdict.is_some_and(Verdict::is_stable)
    }

    /// The verdict's name, or `undecided`.
    pub fn verdict_name(&self) -> &'static str {
        self.verdict.map_or("undecided", Verdict::name)
    }
}

/// The result of a sweep: cells row-major (x fastest), `cells[j * nx + i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    /// What was swept.
    pub spec: SweepOptions,
    /// One cell per point.
    pub cells: Vec<Cell>,
}

impl SweepGrid {
    /// The sweep from all its cells (row-major, every point once: the tiles of
    /// [`sweep_rows`] in order); refuses a wrong count.
    pub fn from_cells(spec: SweepOptions, cells: Vec<Cell>) -> Result<Self, SweepError> {
        if cells.len() != spec.len() {
            return Err(SweepError::Cells {
                found: cells.len(),
                nx: spec.x.points,
                ny: spec.y.points,
            });
        }
        Ok(SweepGrid { spec, cells })
    }

    /// What the verdicts mean beyond the linear analysis ([`SweepOptions::notes`]: torque
    /// limits).
    pub fn notes(&self) -> Vec<String> {
        self.spec.notes()
    }

    /// Points along x.
    pub fn nx(&self) -> usize {
        self.spec.x.points
    }
    /// Points along y.
    pub fn ny(&self) -> usize {
        self.spec.y.points
    }
    /// The cell at (i, j).
    pub fn cell(&self, i: usize, j: usize) -> &Cell {
        &self.cells[j * self.nx() + i]
    }
    /// Stable or not, row-major.
    pub fn stable_mask(&self) -> Vec<bool> {
        self.cells.iter().map(Cell::is_stable).collect()
    }
    /// How many cells have each verdict (name → count, in a fixed order; `undecided` last).
    pub fn verdict_counts(&self) -> Vec<(&'static str, usize)> {
        let names = [
            Verdict::AsymptoticallyStable,
            Verdict::MarginallyStable,
            Verdict::StaticallyUnstable,
            Verdict::DynamicallyUnstable,
            Verdict::EssentiallyUnstable,
        ];
        let mut out: Vec<(&'static str, usize)> = names
            .iter()
            .map(|v| {
                (
                    v.name(),
                    self.cells.iter().filter(|c| c.verdict == Some(*v)).count(),
                )
            })
            .collect();
        out.push((
            "undecided",
            self.cells.iter().filter(|c| c.verdict.is_none()).count(),
        ));
        out
    }
}

pub use crate::executor::Progress;

/// Run a sweep. See the [module documentation](crate::sweep) for the method.
pub fn sweep(spec: &SweepOptions, progress: Progress<'_>) -> Result<SweepGrid, SweepError> {
    let (nx, ny) = (spec.x.points, spec.y.points);
    spec.check_size()?;
    let bytes = spec.result_bytes();
    let n = nx * ny;
    let mut cells: Vec<Cell> = Vec::new();
    cells
        .try_reserve_exact(n)
        .map_err(|_| SweepError::TooLarge {
            nx,
            ny,
            points: n as u128,
            bytes,
            limit: spec.max_bytes,
        })?;
    cells.resize(n, Cell::UNDECIDED);

    // The first failing row (and its error), so the reported point is the first bad one in
    // row-major order whatever the scheduling; rows after it are skipped.
    let first_bad = AtomicUsize::new(usize::MAX);
    let error: Mutex<Option<(usize, SweepError)>> = Mutex::new(None);
    let done = AtomicUsize::new(0);
    let do_row = |j: usize, row: &mut [Cell]| {
        if j > first_bad.load(Ordering::Relaxed) {
            return;
        }
        if let Err(e) = sweep_row(spec, j, row) {
            let mut slot = error.lock().unwrap_or_else(|p| p.into_inner());
            let earlier = match slot.as_ref() {
                Some((k, _)) => j < *k,
                None => true,
            };
            if earlier {
                *slot = Some((j, e));
                first_bad.fetch_min(j, Ordering::Relaxed);
            }
            return;
        }
        let d = done.fetch_add(nx, Ordering::Relaxed) + nx;
        progress(d, n);
    };

    crate::executor::for_each_chunk(&mut cells, nx, do_row);

    if let Some((_, e)) = error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    Ok(SweepGrid {
        spec: spec.clone(),
        cells,
    })
}

/// The rows `rows` of the sweep — a tile — row-major: bit for bit the same cells as those
/// rows of [`sweep`] (each row is computed by the same code, from the full axes' values, and
/// the warm start never crosses a row), so a distributed front end can hand out row ranges
/// and place the results by index. The error is the first invalid point in row-major
/// order within the tile, as [`sweep`] reports it for the grid. Rows run on `threads`
/// threads ([`crate::executor::map_indexed`]; `Some(1)`: the calling thread).
pub fn sweep_rows(
    spec: &SweepOptions,
    rows: std::ops::Range<usize>,
    threads: Option<usize>,
) -> Result<Vec<Cell>, SweepError> {
    let (nx, ny) = (spec.x.points, spec.y.points);
    if rows.start >= rows.end || rows.end > ny {
        return Err(SweepError::Tile {
            start: rows.start,
            end: rows.end,
            rows: ny,
        });
    }
    let first = rows.start;
    let done = crate::executor::map_indexed(rows.len(), threads, &|k| {
        let mut row = vec![Cell::UNDECIDED; nx];
        sweep_row(spec, first + k, &mut row).map(|()| row)
    })?;
    let mut cells = Vec::with_capacity(rows.len() * nx);
    for row in done {
        cells.extend(row?);
    }
    Ok(cells)
}

fn sweep_row(spec: &SweepOptions, j: usize, row: &mut [Cell]) -> Result<(), SweepError> {
    let mut warm: Option<Complex64> = None;
    // the keys resolved once a row (by name, per point, they cost more than the analysis)
    let (Some(set_x), Some(set_y)) = (Params::setter(&spec.x.key), Params::setter(&spec.y.key))
    else {
        return spec.params_at(0, j).map(|_| ());
    };
    let mut row_base = spec.base;
    set_y(&mut row_base, spec.y.value(j));
    for (i, out) in row.iter_mut().enumerate() {
        let mut p = row_base;
        set_x(&mut p, spec.x.value(i));
        if p.validate()
            .and_then(|()| spec.model.check_params(&p))
            .is_err()
        {
            // the error as params_at words it
            spec.params_at(i, j)?;
        }
        // separate reflex delays have no cheaper verdict than the certified rightmost
        // root, so they take the warm start along the row either way (a cold start is
        // a collocation, ~1 ms); the abscissa is kept only when asked for
        let separate = spec.model.has_delay_at(&p) && p.separate_delays().is_some();
        let cell = if spec.abscissa {
            evaluate(spec.model, &p, warm)
        } else if separate {
            evaluate(spec.model, &p, warm).map(|(mut c, root)| {
                if c.verdict != Some(Verdict::EssentiallyUnstable) {
                    c.abscissa = f64::NAN;
                }
                (c, root)
            })
        } else {
            evaluate_verdict(spec.model, &p).map(|c| (c, None))
        };
        match cell {
            Ok((cell, root)) => {
                *out = cell;
                warm = root;
            }
            Err(StabilityError::NeedsSpring { s_t }) => {
                return Err(SweepError::InvalidPoint {
                    i,
                    j,
                    x_key: spec.x.key.clone(),
                    x: spec.x.value(i),
                    y_key: spec.y.key.clone(),
                    y: spec.y.value(j),
                    reason: format!("s_t = {s_t}: the controlled models need s_t > 0"),
                });
            }
            Err(_) => {
                *out = Cell::UNDECIDED;
                warm = None;
            }
        }
    }
    Ok(())
}

/// Evaluate `f(i, j)` on an `nx × ny` grid, row-major (x fastest), in parallel by rows
/// (feature `parallel`) and deterministic: `f` is called once per point, results are
/// placed by index. For closed-form charts that are not parameter sweeps.
pub fn map_grid<T, F>(nx: usize, ny: usize, f: F, progress: Progress<'_>) -> Vec<T>
where
    T: Send + Clone + Default,
    F: Fn(usize, usize) -> T + Sync,
{
    let n = nx * ny;
    let mut out = vec![T::default(); n];
    if n == 0 {
        return out;
    }
    let done = AtomicUsize::new(0);
    let do_row = |j: usize, row: &mut [T]| {
        for (i, v) in row.iter_mut().enumerate() {
            *v = f(i, j);
        }
        progress(done.fetch_add(nx, Ordering::Relaxed) + nx, n);
    };
    crate::executor::for_each_chunk(&mut out, nx, do_row);
    out
}

/// Where the verdict changes along each row: for row `j`, the x-midpoints between
/// neighbouring cells whose stability differs. The sweep's estimate of the boundary.
pub fn row_transitions(grid: &SweepGrid, j: usize) -> Vec<f64> {
    let nx = grid.nx();
    let mut out = Vec::new();
    for i in 1..nx {
        if grid.cell(i - 1, j).is_stable() != grid.cell(i, j).is_stable() {
            out.push(0.5 * (grid.spec.x.value(i - 1) + grid.spec.x.value(i)));
        }
    }
    out
}

/// Where the verdict changes along each column `i` (y-midpoints).
pub fn column_transitions(grid: &SweepGrid, i: usize) -> Vec<f64> {
    let ny = grid.ny();
    let mut out = Vec::new();
    for j in 1..ny {
        if grid.cell(i, j - 1).is_stable() != grid.cell(i, j).is_stable() {
            out.push(0.5 * (grid.spec.y.value(j - 1) + grid.spec.y.value(j)));
        }
    }
    out
}
