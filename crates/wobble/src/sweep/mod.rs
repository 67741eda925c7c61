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

impl From<crate::grid::PointError> for SweepError {
    fn from(e: crate::grid::PointError) -> Self {
        SweepError::InvalidPoint {
            i: e.i,
            j: e.j,
            x_key: e.x_key,
            x: e.x,
            y_key: e.y_key,
            y: e.y,
            reason: e.reason.to_string(),
        }
    }
}

/// What went wrong in a sweep.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// An axis or a pair of axes refused ([`crate::grid::AxisError`]).
    #[error(transparent)]
    Axis(#[from] crate::grid::AxisError),
    /// A chart does not take the model variant of its base or of a corner of its grid
    /// ([`crate::capability::require`]: torque limits, a user law).
    #[error(transparent)]
    Unsupported(#[from] crate::capability::Unsupported),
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
    /// The result array would not fit the memory limit.
    #[error(
        "a {nx} × {ny} grid ({points} points) needs {} for its results, more than the limit of {}; \
         use fewer points, or raise the limit (the CLI's --max-memory, Python's max_memory=)",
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
    /// Cells put together into a sweep ([`SweepGrid::from_cells`]) that are not every
    /// point once.
    #[error("{found} cells: a {nx} × {ny} sweep has {} (every tile once, in order)", nx * ny)]
    Cells {
        /// Cells given.
        found: usize,
        /// Points along x.
        nx: usize,
        /// Points along y.
        ny: usize,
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

mod dimensionless;
mod grid;
mod options;
mod point;
#[cfg(test)]
mod tests;

pub use crate::grid::{SweepAxis, MAX_AXIS_POINTS};
pub use dimensionless::*;
pub use grid::*;
pub use options::*;
pub use point::*;
