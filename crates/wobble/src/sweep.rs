//! Two-parameter stability sweeps: any two parameters by key, any model, per grid point the
//! verdict, the number of unstable characteristic roots and (when asked for) the spectral abscissa.
//!
//! ```
//! use wobble::sweep::{sweep, SweepAxis, SweepOptions};
//! use wobble::{ModelKind, Params};
//! let spec = SweepOptions::new(
//!     ModelKind::DelayedPd,
//!     Params::default(),
//!     SweepAxis::parse("P:0:400:40")?,
//!     SweepAxis::parse("D:-20:80:30")?,
//! )?;
//! let grid = sweep(&spec, &|_done, _total| {})?;
//! assert_eq!(grid.cells.len(), 40 * 30);
//! assert!(grid.cells.iter().any(|c| c.is_stable()));
//! # Ok::<(), wobble::sweep::SweepError>(())
//! ```
//!
//! # Method
//! Rows (fixed y) are independent work items; inside a row the points are evaluated in
//! order of increasing x, so that the delayed skater's rightmost root at one point is the
//! Newton warm start at the next. Results are written into the row's own slice of the
//! result array, so the output is the same, bit for bit, whatever the number of threads
//! (feature `parallel`, rayon) and whatever order the rows finish in.
//!
//! Per point:
//! - delayed PD skater (τ > 0): the quasi-polynomial (3.4.8); the number of roots in the
//!   open right half-plane from the argument principle
//!   ([`wobble_spectrum::count_unstable`], returned by `rightmost_root` as `unstable`), the
//!   spectral abscissa from [`wobble_spectrum::rightmost_root`] (certified by the count),
//!   warm-started from the previous point of the row. |d̃| ≥ 1 (unstable difference
//!   operator) is essentially unstable with abscissa ln|d̃|/τ. At τ = 0 the PD skater.
//!   With [`SweepOptions::abscissa`] off (the default), the rightmost root is skipped:
//!   the count gives stable/unstable and D on the real half-line static/dynamic
//!   ([`classify_quasi_count`], same verdicts), several times cheaper a point.
//! - every other model: the characteristic polynomial of its Jacobian
//!   ([`crate::linear::jacobian`], Faddeev–LeVerrier) and its roots ([`wobble_spectrum::Poly`]).
//!
//! The verdicts follow the rules of [`crate::linear::stability`] (a test compares the
//! two at random points); this module skips the critical values and the pseudospectral
//! root list that `stability` also reports, which makes it 10²–10⁴ times faster per point.
//!
//! Memory: the result array (`size_of::<Cell>()` = 24 bytes a point) and O(nx) scratch
//! per thread. A grid above [`SweepOptions::max_bytes`] is refused before anything is
//! allocated.
//!
//! ## Requirements
//! Every grid point must be valid parameters ([`Params::validate`]) and, for the controlled
//! models, have s_t > 0; otherwise [`SweepError::InvalidPoint`] names the first bad point
//! in row-major order.
//!
//! ## Reference
//! G. Stépán, *Retarded Dynamical Systems*, Longman 1989 (D-subdivision and root counting);
//! B. Várszegi, MSc thesis, BME 2013, §2.1.5, §3.3.2, §3.4.2.

use crate::error::ParamError;
use crate::linear::{self, critical, StabilityError, Verdict};
use crate::model::ModelKind;
use crate::params::Params;
use num_complex::Complex64;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use wobble_spectrum::{
    rightmost_root, Poly, Pseudospectral, PseudospectralOptions, QuasiPolynomial, RootCount,
};

/// The version of the `wobble` crate, for output metadata.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Default memory limit for the result array: 2 GiB (≈ 89 million points).
pub const DEFAULT_MAX_BYTES: usize = 2 << 30;

/// What went wrong in a sweep.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A range specification that is not `KEY:MIN:MAX:POINTS`.
    #[error(
        "range `{}`: expected KEY:MIN:MAX:POINTS, e.g. P:0:800:1000 ({})",
        crate::fmt::echo(spec),
        crate::fmt::echo(why)
    )]
    BadRange {
        /// The range as given.
        spec: String,
        /// Why it is refused.
        why: String,
    },
    /// A key that is not a numeric parameter.
    #[error(
        "unknown parameter `{}`; the parameters that can be swept are: {valid}",
        crate::fmt::echo(key)
    )]
    UnknownKey {
        /// The key.
        key: String,
        /// The valid names.
        valid: String,
    },
    /// min ≥ max, or a bound that is not finite.
    #[error("range of {key}: min = {}, max = {}: {why}", crate::fmt::exact(*min), crate::fmt::exact(*max))]
    BadBounds {
        /// The key.
        key: String,
        /// The lower bound.
        min: f64,
        /// The upper bound.
        max: f64,
        /// Why it is refused.
        why: String,
    },
    /// Fewer than two points along an axis (one point cannot span MIN to MAX).
    #[error(
        "range of {key}: {points} points; an axis from MIN to MAX needs at least 2 \
         (for one value, use --set {key}=VALUE)"
    )]
    NoPoints {
        /// The key.
        key: String,
        /// Points in all.
        points: usize,
    },
    /// More points along an axis than [`MAX_AXIS_POINTS`] (before the grid's size is even
    /// computed: 2⁶³ points overflow it).
    #[error("range of {key}: {points} points; an axis has at most {most}")]
    TooManyPoints {
        /// The key.
        key: String,
        /// Points asked for.
        points: usize,
        /// [`MAX_AXIS_POINTS`].
        most: usize,
    },
    /// An axis over a parameter that cannot change the chart: one the model does not
    /// contain, or an initial condition (the linear stability does not depend on it).
    #[error(
        "{key}: {why}; a chart over it would be flat — sweep a parameter the {model} model uses"
    )]
    UnusedKey {
        /// The key.
        key: String,
        /// The model.
        model: &'static str,
        /// Why it does not matter.
        why: String,
    },
    /// Both axes name the same parameter.
    #[error("both axes sweep `{key}`; choose two different parameters")]
    SameKey {
        /// The key.
        key: String,
    },
    /// The result array would not fit the memory limit.
    #[error(
        "a {nx} × {ny} grid ({points} points) needs {} for its results, more than the limit of {}; \
         use fewer points, or raise the limit (--max-memory)",
        human_bytes(*bytes), human_bytes(*limit as u128)
    )]
    TooLarge {
        /// Points along x.
        nx: usize,
        /// Points along y.
        ny: usize,
        /// Points in all.
        points: u128,
        /// Bytes the results would need.
        bytes: u128,
        /// The memory limit \[bytes\].
        limit: usize,
    },
    /// The thread pool of a tile ([`sweep_rows`]) could not be set up.
    #[error(transparent)]
    Threads(#[from] crate::executor::ExecError),
    /// A tile ([`sweep_rows`]) outside the grid.
    #[error("rows {start}..{end}: a tile must be a non-empty range within rows 0..{rows}")]
    Tile {
        /// First row of the tile.
        start: usize,
        /// One past its last row.
        end: usize,
        /// Rows of the grid.
        rows: usize,
    },
    /// The parameters at a grid point are invalid.
    #[error("grid point (i = {i}, j = {j}) at {x_key} = {x}, {y_key} = {y}: {reason}")]
    InvalidPoint {
        /// Index along x.
        i: usize,
        /// Index along y.
        j: usize,
        /// The x parameter.
        x_key: String,
        /// Its value.
        x: f64,
        /// The y parameter.
        y_key: String,
        /// Its value.
        y: f64,
        /// Why the point is invalid.
        reason: String,
    },
}

/// `1536` → `1.5 KiB`.
pub fn human_bytes(b: u128) -> String {
    let b = b as f64;
    let units = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut v = b;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < units.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{b} B")
    } else {
        format!("{v:.1} {}", units[u])
    }
}

/// One axis of a sweep: `points` equally spaced values of parameter `key` from `min` to
/// `max` (both included; a single point sits at `min`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepAxis {
    /// The parameter key, as accepted by [`Params::set`].
    pub key: String,
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values.
    pub points: usize,
}

impl SweepAxis {
    /// The axis label in the thesis's symbol and unit (from
    /// [`crate::params::PARAMETERS`]), e.g. `τ (s)`.
    pub fn label(&self) -> String {
        crate::params::param_info(&self.key).map_or_else(|| self.key.clone(), |p| p.label())
    }

    /// A checked axis: known key, finite bounds, min < max with a finite max − min, at
    /// least one point.
    pub fn new(key: &str, min: f64, max: f64, points: usize) -> Result<Self, SweepError> {
        let valid = Params::settable_keys();
        if !valid.iter().any(|k| k == key) && Params::default().get(key).is_none() {
            return Err(SweepError::UnknownKey {
                key: key.to_string(),
                valid: valid.join(", "),
            });
        }
        let bad = |why: &str| SweepError::BadBounds {
            key: key.to_string(),
            min,
            max,
            why: why.to_string(),
        };
        if !min.is_finite() || !max.is_finite() {
            return Err(bad("both bounds must be finite numbers"));
        }
        if min >= max {
            return Err(bad("min must be smaller than max"));
        }
        let big = crate::params::MAX_MAGNITUDE;
        if min.abs() > big || max.abs() > big {
            return Err(bad(&format!(
                "both bounds must lie within ±{} (the parameters' largest magnitude)",
                crate::fmt::num(big)
            )));
        }
        if points < 2 {
            return Err(SweepError::NoPoints {
                key: key.to_string(),
                points,
            });
        }
        if points > MAX_AXIS_POINTS {
            return Err(SweepError::TooManyPoints {
                key: key.to_string(),
                points,
                most: MAX_AXIS_POINTS,
            });
        }
        Ok(Self {
            key: key.to_string(),
            min,
            max,
            points,
        })
    }

    /// Parse `KEY:MIN:MAX:POINTS` (`P:0:800:1000`, `D:-100:300:800`).
    pub fn parse(spec: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::BadRange {
            spec: spec.to_string(),
            why: why.to_string(),
        };
        let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
        if parts.len() != 4 {
            return Err(bad(&format!("found {} field(s), need 4", parts.len())));
        }
        let num = |s: &str, what: &str| -> Result<f64, SweepError> {
            s.parse::<f64>()
                .map_err(|_| bad(&format!("{what} `{s}` is not a number")))
        };
        let min = num(parts[1], "MIN")?;
        let max = num(parts[2], "MAX")?;
        let points = parts[3]
            .parse::<usize>()
            .map_err(|_| bad(&format!("POINTS `{}` is not a whole number ≥ 0", parts[3])))?;
        Self::new(parts[0], min, max, points)
    }

    /// The value at index `i` (`min + i (max − min)/(points − 1)`, exact at both ends).
    #[inline]
    pub fn value(&self, i: usize) -> f64 {
        if self.points <= 1 {
            return self.min;
        }
        if i + 1 == self.points {
            return self.max;
        }
        let t = i as f64 / (self.points - 1) as f64;
        self.min + t * (self.max - self.min)
    }

    /// All values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.points).map(|i| self.value(i)).collect()
    }

    /// Spacing between neighbouring values (0 for a single point).
    pub fn step(&self) -> f64 {
        if self.points <= 1 {
            0.0
        } else {
            (self.max - self.min) / (self.points - 1) as f64
        }
    }
}

/// The most points along one axis: 10⁶ (a 10⁶ × 2 grid is far below any memory limit;
/// [`SweepOptions::check_size`] bounds the product). With it the grid's point count fits
/// a `usize` however the axes are given.
pub const MAX_AXIS_POINTS: usize = 1_000_000;

/// What to sweep.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SweepOptions {
    /// The model analysed at every point.
    pub model: ModelKind,
    /// The parameters that are not swept.
    pub base: Params,
    /// Horizontal axis (fastest-varying index `i`).
    pub x: SweepAxis,
    /// Vertical axis (index `j`).
    pub y: SweepAxis,
    /// Largest result array allowed, in bytes ([`DEFAULT_MAX_BYTES`]).
    pub max_bytes: usize,
    /// Whether the delayed skater's spectral abscissa is computed (`false` by default, as
    /// in every face: `wobble chart --abscissa`, Python's `sweep(..., abscissa=True)`).
    /// Off, the delayed skater's cells hold the verdict and the root count only: the
    /// abscissa is NaN except at essentially unstable points (|d̃| ≥ 1, where it is
    /// ln|d̃|/τ and free), and the sweep costs a root count a point (≈ 0.3 µs) instead of
    /// a certified rightmost root (which doubles the sweep; [`classify_quasi_count`]); the verdicts
    /// and counts are the same. The polynomial models get their abscissa either way (it
    /// is free there); [`SweepOptions::computes_abscissa`] says which case holds.
    pub abscissa: bool,
}

impl SweepOptions {
    /// A sweep with the default memory limit; the axes must name different parameters.
    pub fn new(
        model: ModelKind,
        base: Params,
        x: SweepAxis,
        y: SweepAxis,
    ) -> Result<Self, SweepError> {
        if canonical(&x.key) == canonical(&y.key) {
            return Err(SweepError::SameKey { key: x.key });
        }
        for a in [&x, &y] {
            let key = crate::params::canonical_key(&a.key).unwrap_or(&a.key);
            let why = if key.starts_with("initial.") {
                Some("an initial condition does not enter the linear stability".to_string())
            } else if !model.uses(key) {
                Some(format!("the {model} model has no {key}"))
            } else {
                None
            };
            if let Some(why) = why {
                return Err(SweepError::UnusedKey {
                    key: a.key.clone(),
                    model: model.name(),
                    why,
                });
            }
        }
        Ok(Self {
            model,
            base,
            x,
            y,
            max_bytes: DEFAULT_MAX_BYTES,
            abscissa: false,
        })
    }

    /// Whether the abscissa column is filled at every decided point: always for the
    /// polynomial models, for the delayed skater when [`SweepOptions::abscissa`] is on.
    pub fn computes_abscissa(&self) -> bool {
        self.abscissa || self.model != ModelKind::DelayedPd
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.points * self.y.points
    }

    /// Whether the grid is empty (never, for checked axes).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bytes the result array needs (u128: never overflows).
    pub fn result_bytes(&self) -> u128 {
        self.x.points as u128 * self.y.points as u128 * std::mem::size_of::<Cell>() as u128
    }

    /// Refuse a result array above [`SweepOptions::max_bytes`] (before anything is
    /// allocated): what [`sweep`] checks first.
    pub fn check_size(&self) -> Result<(), SweepError> {
        let bytes = self.result_bytes();
        if bytes > self.max_bytes as u128 {
            return Err(SweepError::TooLarge {
                nx: self.x.points,
                ny: self.y.points,
                points: self.x.points as u128 * self.y.points as u128,
                bytes,
                limit: self.max_bytes,
            });
        }
        Ok(())
    }

    /// The parameters at grid point (i, j), validated.
    pub fn params_at(&self, i: usize, j: usize) -> Result<Params, SweepError> {
        let mut p = self.base;
        let (x, y) = (self.x.value(i), self.y.value(j));
        let invalid = |reason: String| SweepError::InvalidPoint {
            i,
            j,
            x_key: self.x.key.clone(),
            x,
            y_key: self.y.key.clone(),
            y,
            reason,
        };
        p.set(&self.y.key, y).map_err(|e| invalid(e.to_string()))?;
        p.set(&self.x.key, x).map_err(|e| invalid(e.to_string()))?;
        p.validate()
            .and_then(|()| self.model.check_params(&p))
            .map_err(|e: ParamError| invalid(e.to_string()))?;
        Ok(p)
    }
}

fn canonical(key: &str) -> &str {
    key.strip_prefix("initial.").unwrap_or(key)
}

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
    const UNDECIDED: Cell = Cell {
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

/// Run a sweep. See the [module documentation](self) for the method.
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
        let cell = if spec.abscissa {
            evaluate(spec.model, &p, warm)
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

/// The cell at one parameter point (validated), and the rightmost root to warm-start the
/// next point with (delayed skater only).
///
/// `warm` is a guess of the rightmost root (e.g. from a neighbouring grid point); it only
/// changes the cost, never the certified answer beyond the root finder's tolerance.
pub fn evaluate(
    model: ModelKind,
    p: &Params,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    if model.has_delay_at(p) {
        delayed(p, warm)
    } else {
        Ok((polynomial(model.effective(p), p)?, None))
    }
}

/// The cell at one parameter point (validated) without the delayed skater's spectral
/// abscissa: for τ > 0 [`classify_quasi_count`] (abscissa NaN except when essentially
/// unstable), otherwise as [`evaluate`]. Same verdict and count as [`evaluate`].
pub fn evaluate_verdict(model: ModelKind, p: &Params) -> Result<Cell, StabilityError> {
    if model.has_delay_at(p) && p.c_t > 0.0 {
        // damped trucks: the retarded (σ, φ, β) function has no shortcut here yet
        return delayed(p, None).map(|(cell, _)| cell);
    }
    if model.has_delay_at(p) {
        let (c, b, k, g) =
            linear::delayed_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
        classify_quasi_count(c, b, k, g, p.tau)
    } else {
        Ok(polynomial(model.effective(p), p)?)
    }
}

use crate::linear::{is_real, on_axis};

/// The models without delay: roots of det(λI − J).
fn polynomial(model: ModelKind, p: &Params) -> Result<Cell, StabilityError> {
    let j = match linear::ode_jacobian(model, p) {
        Ok(j) => j,
        Err(StabilityError::SingularPd { .. }) => return Ok(Cell::UNDECIDED),
        Err(e) => return Err(e),
    };
    let coeffs = linear::characteristic_polynomial(&j);
    let roots = Poly::new(coeffs)?.roots()?;
    let abscissa = roots.iter().fold(f64::NEG_INFINITY, |a, z| a.max(z.re));
    let unstable = linear::unstable_roots(&roots).count() as u32;
    let verdict = linear::classify(&roots);
    Ok(Cell {
        verdict: Some(verdict),
        abscissa,
        unstable: Some(unstable),
    })
}

/// The delayed skater (τ > 0): count and certified rightmost root of (3.4.8).
fn delayed(
    p: &Params,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    if p.c_t > 0.0 {
        // damped trucks: the retarded (σ, φ, β) characteristic function
        let d = linear::damped_quasi_polynomial(p)?;
        let d0 = d.p().coeff(0) + d.q().coeff(0);
        return classify_retarded(&d, d0, warm);
    }
    let (c, b, k, g) =
        linear::delayed_coefficients(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    classify_quasi(c, b, k, g, p.tau, warm)
}

/// Verdict, abscissa and count of a retarded quasi-polynomial D (τ > 0; the damped
/// skater's), D(0) = `d0`, with the rightmost root for the next warm start.
fn classify_retarded(
    d: &QuasiPolynomial,
    d0: f64,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    let (unstable, abscissa, root) = match rightmost_root(d, warm) {
        Ok(r) => (r.unstable, r.abscissa, r.root.map(|x| x.value)),
        Err(_) => rightmost_fallback(d, 0.0, d.tau())?,
    };
    Ok((cell_of(unstable, abscissa, root, d0), root))
}

/// The cell of a count, an abscissa and the rightmost root, D(0) = `d0` (its sign decides
/// static instability).
fn cell_of(unstable: RootCount, abscissa: f64, root: Option<Complex64>, d0: f64) -> Cell {
    let verdict = match unstable {
        RootCount::Exact(0) => Verdict::AsymptoticallyStable,
        RootCount::Exact(_) => unstable_kind(d0, root),
        RootCount::Marginal { .. } => match root {
            Some(z) if z.re > 0.0 && !on_axis(z) => unstable_kind(d0, root),
            _ => Verdict::MarginallyStable,
        },
    };
    Cell {
        verdict: Some(verdict),
        abscissa,
        unstable: unstable.unstable().map(|n| n as u32),
    }
}

/// Verdict, abscissa and count of D(λ) = (1 + c e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − g,
/// τ > 0, with the rightmost root for the next warm start.
pub fn classify_quasi(
    c: f64,
    b: f64,
    k: f64,
    g: f64,
    tau: f64,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    if c.abs() >= 1.0 {
        // the chain of 1 + c e^{−λτ} lies on Re λ = ln|c|/τ ≥ 0
        return Ok((
            Cell {
                verdict: Some(Verdict::EssentiallyUnstable),
                abscissa: c.abs().ln() / tau,
                unstable: None,
            },
            None,
        ));
    }
    let d = QuasiPolynomial::second_order(c, b, k, g, tau)?;
    let (unstable, abscissa, root) = match rightmost_root(&d, warm) {
        Ok(r) => (r.unstable, r.abscissa, r.root.map(|x| x.value)),
        Err(_) => rightmost_fallback(&d, c, tau)?,
    };
    let verdict = match unstable {
        RootCount::Exact(0) => Verdict::AsymptoticallyStable,
        RootCount::Exact(_) => unstable_kind(k - g, root),
        RootCount::Marginal { .. } => match root {
            Some(z) if z.re > 0.0 && !on_axis(z) => unstable_kind(k - g, root),
            _ => Verdict::MarginallyStable,
        },
    };
    Ok((
        Cell {
            verdict: Some(verdict),
            abscissa,
            unstable: unstable.unstable().map(|n| n as u32),
        },
        root,
    ))
}

/// Verdict and count of D(λ) of [`classify_quasi`] without the spectral abscissa (NaN in
/// the cell unless essentially unstable): the same verdict at a fraction of the cost.
///
/// # Method
/// The number of roots with Re λ > 0 ([`wobble_spectrum::count_unstable`]) decides
/// stable against unstable. An unstable point is statically unstable, as in
/// `classify_quasi`, when D(0) = k − g < 0 or when the rightmost root is real; the latter
/// is read off D on the real half-line (below, `rightmost_is_real`) and the counts
/// [`wobble_spectrum::count_right_of`] instead of the rightmost root. Where that is not
/// conclusive (a root on the imaginary axis, a real root that is (nearly) double, a real
/// and a complex root with the same real part to within 2⁻²⁰ of the search interval) the
/// cell is computed by [`classify_quasi`], so the verdict never depends on the shortcut.
pub fn classify_quasi_count(
    c: f64,
    b: f64,
    k: f64,
    g: f64,
    tau: f64,
) -> Result<Cell, StabilityError> {
    let full = || {
        classify_quasi(c, b, k, g, tau, None).map(|(mut cell, _)| {
            if cell.verdict != Some(Verdict::EssentiallyUnstable) {
                cell.abscissa = f64::NAN;
            }
            cell
        })
    };
    if c.abs() >= 1.0 {
        return full();
    }
    let d = QuasiPolynomial::second_order(c, b, k, g, tau)?;
    let n = match wobble_spectrum::count_unstable(&d) {
        Ok(RootCount::Exact(n)) => n,
        _ => return full(),
    };
    let verdict = if n == 0 {
        Verdict::AsymptoticallyStable
    } else if k - g < 0.0 {
        Verdict::StaticallyUnstable
    } else {
        match rightmost_is_real(&d, c, b, k, g, tau) {
            Some(true) => Verdict::StaticallyUnstable,
            Some(false) => Verdict::DynamicallyUnstable,
            None => return full(),
        }
    };
    Ok(Cell {
        verdict: Some(verdict),
        abscissa: f64::NAN,
        unstable: Some(n as u32),
    })
}

/// Whether the rightmost root of D(λ) = (1 + c e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − g
/// (3.4.8) is real, for |c| < 1, D(0) = k − g ≥ 0 and at least one root with Re λ > 0;
/// `None` when this cannot be decided here.
///
/// # Method
/// On the real half-line f(x) = D(x) = x² − g + e^{−xτ}(c x² + b x + k). Since
/// e^{−xτ} ≤ 1, f(x) ≥ (1 − |c|)x² − |b|x − |k| − max(g, 0) > 0 beyond the positive
/// root X of that quadratic: every real root ≥ 0 lies in [0, X]. [0, X] is searched from
/// the right by bisection, a piece [a, b] being free of roots when the lower bound
/// (f(a) + f(b))/2 − L(b − a)/2 > 0 with L ≥ |f'| on it,
/// L = 2b + e^{−aτ}(τ(|c|b² + |b|b + |k|) + 2|c|b + |b|).
/// - No real root ≥ 0: the unstable roots are complex, the rightmost too: `Some(false)`.
/// - The rightmost sign change in [a, b] (f(a) < 0 < f(b), no root right of b): if exactly
///   one root has Re λ > a it is that real root (`Some(true)`); if a root has Re λ > b it
///   is complex (`Some(false)`); otherwise [a, b] is halved, at most 20 times.
fn rightmost_is_real(
    d: &QuasiPolynomial,
    c: f64,
    b: f64,
    k: f64,
    g: f64,
    tau: f64,
) -> Option<bool> {
    let f = |x: f64| x * x - g + (-x * tau).exp() * ((c * x + b) * x + k);
    let lip = |lo: f64, hi: f64| {
        2.0 * hi
            + (-lo * tau).exp()
                * (tau * ((c.abs() * hi + b.abs()) * hi + k.abs()) + 2.0 * c.abs() * hi + b.abs())
    };
    let a2 = 1.0 - c.abs();
    let c0 = k.abs() + g.max(0.0);
    let x_max = (b.abs() + (b * b + 4.0 * a2 * c0).sqrt()) / (2.0 * a2) * (1.0 + 1e-9) + 1e-12;
    if !x_max.is_finite() {
        return None;
    }
    let min_width = x_max * (2f64).powi(-48);
    // Right-first depth-first search for the rightmost piece with a sign change.
    let mut stack: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
    stack.push((0.0, x_max, f(0.0), f(x_max)));
    let mut change = None;
    while let Some((lo, hi, flo, fhi)) = stack.pop() {
        if !(flo.is_finite() && fhi.is_finite()) {
            return None;
        }
        if fhi <= 0.0 {
            // f > 0 right of hi was established, so hi itself is (next to) a root
            return None;
        }
        if flo < 0.0 {
            change = Some((lo, hi, flo, fhi));
            break;
        }
        if 0.5 * (flo + fhi) - 0.5 * lip(lo, hi) * (hi - lo) > 0.0 {
            continue;
        }
        if hi - lo < min_width {
            return None; // a (nearly) double root, or f = 0 at lo
        }
        let m = 0.5 * (lo + hi);
        let fm = f(m);
        stack.push((lo, m, flo, fm));
        stack.push((m, hi, fm, fhi));
    }
    let Some((mut lo, mut hi, _, mut fhi)) = change else {
        return Some(false);
    };
    for _ in 0..=20 {
        match wobble_spectrum::count_right_of(d, lo) {
            Ok(RootCount::Exact(1)) => return Some(true),
            Ok(RootCount::Exact(_)) => {}
            _ => return None,
        }
        match wobble_spectrum::count_right_of(d, hi) {
            Ok(RootCount::Exact(0)) => {}
            Ok(RootCount::Exact(_)) => return Some(false),
            _ => return None,
        }
        // the rightmost sign change in [lo, hi]: the right half if it has one or is not
        // free of roots, else the left half
        let m = 0.5 * (lo + hi);
        let fm = f(m);
        if fm < 0.0 {
            lo = m;
        } else if fm > 0.0 && 0.5 * (fm + fhi) - 0.5 * lip(m, hi) * (hi - m) > 0.0 {
            hi = m;
            fhi = fm;
        } else {
            return None;
        }
    }
    None
}

/// When the count-bracketed Newton of `rightmost_root` does not certify a root (it happens
/// at a few points next to the saddle-node line, where a real root sits near λ = 0): the
/// count from the argument principle and the rightmost root from the pseudospectral
/// method, which is slower (≈ 1 ms) but has no such failure.
fn rightmost_fallback(
    d: &QuasiPolynomial,
    c: f64,
    tau: f64,
) -> Result<(RootCount, f64, Option<Complex64>), StabilityError> {
    let count = wobble_spectrum::count_unstable(d)?;
    let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
    let spectrum = ps.spectrum_quasi(d)?;
    let root = spectrum.rightmost().map(|r| {
        let z = r.value;
        if z.im < 0.0 {
            z.conj()
        } else {
            z
        }
    });
    let chain = if c == 0.0 {
        f64::NEG_INFINITY
    } else {
        c.abs().ln() / tau
    };
    let abscissa = root.map_or(chain, |z| z.re.max(chain));
    Ok((count, abscissa, root))
}

/// Static if a real root is unstable: D(0) = k − g < 0 (D(x) → +∞ as x → +∞, so a positive
/// real root exists) or the rightmost root is real; dynamic otherwise.
fn unstable_kind(d0: f64, root: Option<Complex64>) -> Verdict {
    if d0 < 0.0 || root.is_some_and(is_real) {
        Verdict::StaticallyUnstable
    } else {
        Verdict::DynamicallyUnstable
    }
}

/// The dimensionless characteristic function of the delayed skater, (3.4.8) with
/// λ = α_g λ̃ and divided by α_g²:
/// D̃(λ̃) = (1 + d̃ e^{−λ̃τ̃})λ̃² + (r d̃ + p̃/r) e^{−λ̃τ̃} λ̃ + p̃ e^{−λ̃τ̃} − 1,
/// in the groups (3.4.14). Its Hopf curves are (3.4.24), its saddle-node line p̃ = 1.
pub fn dimensionless_coefficients(p_tilde: f64, d_tilde: f64, r: f64) -> (f64, f64, f64, f64) {
    (d_tilde, r * d_tilde + p_tilde / r, p_tilde, 1.0)
}

/// The dimensionless cell at (p̃, d̃) for given r ≠ 0 and τ̃ > 0 (abscissa in units of α_g).
pub fn evaluate_dimensionless(
    p_tilde: f64,
    d_tilde: f64,
    r: f64,
    tau_tilde: f64,
    warm: Option<Complex64>,
) -> Result<(Cell, Option<Complex64>), StabilityError> {
    let (c, b, k, g) = dimensionless_coefficients(p_tilde, d_tilde, r);
    classify_quasi(c, b, k, g, tau_tilde, warm)
}

/// Whether the dimensionless delayed skater D̃ of [`dimensionless_coefficients`] is
/// asymptotically stable at (p̃, d̃) for r ≠ 0, τ̃ > 0: no root with Re λ̃ ≥ 0, decided in
/// closed form.
///
/// # Method
/// D̃(λ) = P(λ) + Q(λ)e^{−λτ̃} with P = λ² − 1, Q = d̃λ² + bλ + p̃, b = r d̃ + p̃/r. A root
/// at 0 needs p̃ = 1, and p̃ < 1 leaves a real positive root (D̃(0) = p̃ − 1 < 0 < D̃(+∞)),
/// so stability needs p̃ > 1, and |d̃| < 1 (the difference operator). There the crossing
/// polynomial W(s) = |P(iω)|² − |Q(iω)|² = (1 − d̃²)s² + (2 + 2p̃d̃ − b²)s + 1 − p̃²
/// (s = ω²) has W(0) < 0 and a positive leading coefficient: exactly one crossing
/// frequency ω₁ = √s₁, with |Q| > |P| below it. The argument principle of
/// [`wobble_spectrum::count_unstable`] then reads π N = π + Arg u + ω₁τ̃ − θ_Q, where θ_Q
/// is the continuous argument of Q(iω) from 0 (Q(0) = p̃ > 0) to ω₁ and
/// u = Q(iω₁)e^{−iω₁τ̃}/P(iω₁) on the unit circle, Arg u ≡ θ_Q − π − ω₁τ̃: N = 0 exactly
/// when θ_Q − ω₁τ̃ ∈ (0, 2π), i.e. θ_Q > ω₁τ̃ (θ_Q < π). Im Q(iω) = bω keeps its sign, so
/// θ_Q = atan2(bω₁, p̃ − d̃ω₁²). A point on the boundary (a root on the axis) counts as
/// not stable, as [`wobble_spectrum::RootCount::Marginal`] does. Tested against
/// [`wobble_spectrum::count_unstable`] point by point (`closed_form_stability_*`).
pub fn dimensionless_stable(p_tilde: f64, d_tilde: f64, r: f64, tau_tilde: f64) -> bool {
    let (p, d) = (p_tilde, d_tilde);
    if !(p > 1.0 && d.abs() < 1.0 && r != 0.0 && r.is_finite() && tau_tilde > 0.0) {
        return false;
    }
    let b = r * d + p / r;
    if !p.is_finite() || b.is_nan() || b <= 0.0 {
        // θ_Q ≤ 0 when b ≤ 0
        return false;
    }
    let (a2, a1, a0) = (1.0 - d * d, 2.0 + 2.0 * p * d - b * b, 1.0 - p * p);
    let root = (a1 * a1 - 4.0 * a2 * a0).sqrt();
    // the positive root of a2 s² + a1 s + a0 (a2 > 0 > a0), without cancellation
    let s1 = if a1 > 0.0 {
        -2.0 * a0 / (a1 + root)
    } else {
        (root - a1) / (2.0 * a2)
    };
    let w = s1.sqrt();
    (b * w).atan2(p - d * s1) > w * tau_tilde
}

/// Whether root counting finds stable gains (p̃, d̃) at this r ≠ 0 and τ̃ > 0, and one
/// such point.
///
/// # Method
/// A stable domain is bounded on the left by the saddle-node line p̃ = 1 and lies inside
/// the strip |d̃| < 1 (the difference operator), so candidates are sampled there:
/// `n × n` points of p̃ ∈ (1, 1 + 4 max(1, |r|)] (geometric spacing from the line) and
/// d̃ ∈ (−1, 1), plus points inside the wedge between the SN line and the Hopf curve at
/// the curve's start (3.4.25), where a domain that is about to vanish shrinks to. Each
/// candidate is decided exactly (no root in the closed right half-plane) by the closed form
/// of [`dimensionless_stable`], which gives the count of
/// [`wobble_spectrum::count_unstable`] at a fraction of its cost (a square root and an
/// `atan2`; tested to find the same first stable point on the whole (r, τ̃) grid of
/// Fig. 3.8). A domain smaller than the sampling is missed: the answer is a lower bound
/// of the set where stable gains exist; the grid refines with `n`.
pub fn stable_gains_exist(r: f64, tau_tilde: f64, n: usize) -> Option<(f64, f64)> {
    first_stable_sample(r, tau_tilde, n, &|pt, dt| {
        dimensionless_stable(pt, dt, r, tau_tilde)
    })
}

/// The first of the candidates of [`stable_gains_exist`] that `stable` accepts.
fn first_stable_sample(
    r: f64,
    tau_tilde: f64,
    n: usize,
    stable: &dyn Fn(f64, f64) -> bool,
) -> Option<(f64, f64)> {
    if r == 0.0 || tau_tilde.is_nan() || tau_tilde <= 0.0 || !r.is_finite() {
        return None;
    }
    // Near the start of the Hopf curve the curve leaves (1, d̃_H,0) along a ray (p̃, d̃ are
    // even in ω̃, so the displacement is O(ω̃²) along (p̃'', d̃'')); a domain that is about
    // to vanish is the thin wedge between that ray and the SN line. Sample inside it.
    let (_, d0) = critical::hopf_start(r, tau_tilde);
    let w = 1e-3;
    let (pw, dw) = critical::hopf_curve(r, tau_tilde, w);
    let (ux, uy) = (pw - 1.0, dw - d0);
    let norm = (ux * ux + uy * uy).sqrt();
    if norm > 0.0 && ux > 0.0 {
        let (ux, uy) = (ux / norm, uy / norm);
        let sy = if uy >= 0.0 { 1.0 } else { -1.0 };
        for &t in &[1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3] {
            for &a in &[0.1, 0.3, 0.5, 0.7, 0.9] {
                let (vx, vy) = (a * ux, a * uy + (1.0 - a) * sy);
                if stable(1.0 + t * vx, d0 + t * vy) {
                    return Some((1.0 + t * vx, d0 + t * vy));
                }
            }
        }
    }
    for &eps in &[1e-3, 1e-2, 3e-2, 0.1, 0.3] {
        for m in -6i32..=6 {
            let dt = d0 + eps * m as f64 / 2.0;
            let pt = 1.0 + eps;
            if stable(pt, dt) {
                return Some((pt, dt));
            }
        }
    }
    let n = n.max(2);
    let p_span = 4.0 * r.abs().max(1.0);
    for a in 0..n {
        // geometric from 1e-3 to p_span beyond the line
        let t = a as f64 / (n - 1) as f64;
        let pt = 1.0 + 1e-3 * (p_span / 1e-3).powf(t);
        for bidx in 0..n {
            let dt = -1.0 + 2.0 * (bidx as f64 + 0.5) / n as f64;
            if stable(pt, dt) {
                return Some((pt, dt));
            }
        }
    }
    None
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

/// The dimensionless gains (3.4.14) of the dimensional gains (P, D) at the other
/// parameters of `p` (s_t > 0): p̃ = (P/s_t)(α_st² + α_V² θ_h)/α_g², d̃ = (D/s_t) α_V θ_a.
#[allow(non_snake_case)]
pub fn gains_to_dimensionless(p: &Params, P: f64, D: f64) -> (f64, f64) {
    let g = crate::Groups::new(p);
    (
        P / p.s_t * g.stiffness() / (g.alpha_g * g.alpha_g),
        D / p.s_t * g.alpha_V * g.theta_a,
    )
}

/// The inverse of [`gains_to_dimensionless`]: (P, D) of (p̃, d̃). D is infinite (or NaN)
/// when α_V θ_a = 0.
pub fn gains_to_dimensional(p: &Params, p_tilde: f64, d_tilde: f64) -> (f64, f64) {
    let g = crate::Groups::new(p);
    (
        p_tilde * p.s_t * g.alpha_g * g.alpha_g / g.stiffness(),
        d_tilde * p.s_t / (g.alpha_V * g.theta_a),
    )
}

/// The number of crossing frequencies ω̃ > 0 of the dimensionless characteristic function
/// at (p̃, d̃, r): the positive solutions of |P(iω̃)| = |Q(iω̃)| found by
/// [`wobble_spectrum::crossing_frequencies`], independently of the sign table 3.1 and
/// (3.4.19). `None` if the polynomial solve fails.
pub fn crossing_count(p_tilde: f64, d_tilde: f64, r: f64) -> Option<usize> {
    let (c, b, k, g) = dimensionless_coefficients(p_tilde, d_tilde, r);
    let d = QuasiPolynomial::second_order(c, b, k, g, 1.0).ok()?;
    wobble_spectrum::crossing_frequencies(&d)
        .ok()
        .map(|w| w.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wobble_spectrum::count_unstable;

    /// Stability by the argument principle of `count_unstable` (the method
    /// [`dimensionless_stable`] replaces): exactly zero roots in the closed right half-plane.
    fn counted_stable(pt: f64, dt: f64, r: f64, tt: f64) -> bool {
        if dt.abs() >= 1.0 {
            return false;
        }
        let (c, b, k, g) = dimensionless_coefficients(pt, dt, r);
        match QuasiPolynomial::second_order(c, b, k, g, tt) {
            Ok(d) => matches!(count_unstable(&d), Ok(RootCount::Exact(0))),
            Err(_) => false,
        }
    }

    /// The closed form against the root count at 40 000 points spread over the strip
    /// (p̃ up to 20, either side of the SN line) and the (r, τ̃) range of Fig. 3.8 and beyond.
    #[test]
    fn closed_form_stability_matches_the_root_count() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut stable, mut unstable) = (0, 0);
        for _ in 0..40_000 {
            let r = -5.0 + 10.0 * uniform();
            let tt = 0.01 + 3.0 * uniform();
            let pt = 0.5 + 19.5 * uniform().powi(2);
            let dt = -1.0 + 2.0 * uniform();
            let counted = counted_stable(pt, dt, r, tt);
            assert_eq!(
                dimensionless_stable(pt, dt, r, tt),
                counted,
                "p̃ = {pt}, d̃ = {dt}, r = {r}, τ̃ = {tt}"
            );
            if counted {
                stable += 1;
            } else {
                unstable += 1;
            }
        }
        // both answers are well represented
        assert!(
            stable > 1000 && unstable > 1000,
            "{stable} stable, {unstable} not"
        );
    }

    /// On the (r, τ̃) grid of Fig. 3.8 in `wobble reproduce` (150 × 100 cells, 24 × 24
    /// candidates), the closed form finds the same first stable candidate as root counting,
    /// cell by cell (so the figure and its numbers are unchanged).
    #[test]
    fn closed_form_stability_finds_the_same_stable_gains_on_fig3_8() {
        let (nr, nt) = (150usize, 100usize);
        let lin = |a: f64, b: f64, k: usize, n: usize| a + (b - a) * k as f64 / (n - 1) as f64;
        let mut found = 0;
        for j in 0..nt {
            for i in 0..nr {
                let (r, tt) = (lin(-4.0, 4.0, i, nr), lin(0.02, 2.6, j, nt));
                let counted =
                    first_stable_sample(r, tt, 24, &|pt, dt| counted_stable(pt, dt, r, tt));
                assert_eq!(stable_gains_exist(r, tt, 24), counted, "r = {r}, τ̃ = {tt}");
                found += counted.is_some() as usize;
            }
        }
        assert!(found > 1000 && found < 14_000, "{found}");
    }
}
