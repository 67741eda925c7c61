//! Regular grids of values sampled at nodes.

use crate::PlotError;

/// Values on a regular `nx × ny` grid of nodes spanning `x` and `y`
/// (both ends included): node `(i, j)` sits at
/// `x.0 + i·(x.1 − x.0)/(nx − 1)`, `y.0 + j·(y.1 − y.0)/(ny − 1)` and is stored
/// at `values[j * nx + i]` (x varies fastest).
///
/// Heatmaps and regions draw each node as a cell centred on it (cells at the
/// border are cut at the grid's range); contours interpolate between nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid<T> {
    /// Range of x (first and last node).
    pub x: (f64, f64),
    /// Range of y (first and last node).
    pub y: (f64, f64),
    /// Number of nodes along x.
    pub nx: usize,
    /// Number of nodes along y.
    pub ny: usize,
    /// Node values, row-major with x fastest.
    pub values: Vec<T>,
}

impl<T: Clone> Grid<T> {
    /// A grid from values; checks that `values.len() == nx * ny`, that both
    /// counts are at least 1 and that the ranges are finite.
    pub fn new(
        x: (f64, f64),
        y: (f64, f64),
        nx: usize,
        ny: usize,
        values: Vec<T>,
    ) -> Result<Self, PlotError> {
        if nx == 0 || ny == 0 {
            return Err(PlotError::Grid(format!(
                "grid needs at least 1×1 nodes, got {nx}×{ny}"
            )));
        }
        if values.len() != nx * ny {
            return Err(PlotError::Grid(format!(
                "grid of {nx}×{ny} nodes needs {} values, got {}",
                nx * ny,
                values.len()
            )));
        }
        if ![x.0, x.1, y.0, y.1].iter().all(|v| v.is_finite()) {
            return Err(PlotError::Grid(format!(
                "grid ranges must be finite, got x = {x:?}, y = {y:?}"
            )));
        }
        Ok(Self {
            x,
            y,
            nx,
            ny,
            values,
        })
    }

    /// A grid by evaluating `f(x, y)` at every node.
    pub fn from_fn(
        x: (f64, f64),
        y: (f64, f64),
        nx: usize,
        ny: usize,
        mut f: impl FnMut(f64, f64) -> T,
    ) -> Self {
        let (nx, ny) = (nx.max(1), ny.max(1));
        let mut values = Vec::with_capacity(nx * ny);
        let g = GridGeom { x, y, nx, ny };
        for j in 0..ny {
            for i in 0..nx {
                values.push(f(g.xi(i), g.yj(j)));
            }
        }
        Self {
            x,
            y,
            nx,
            ny,
            values,
        }
    }

    /// The value at node `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> &T {
        &self.values[j * self.nx + i]
    }

    /// x coordinate of node column `i`.
    pub fn xi(&self, i: usize) -> f64 {
        self.geom().xi(i)
    }

    /// y coordinate of node row `j`.
    pub fn yj(&self, j: usize) -> f64 {
        self.geom().yj(j)
    }

    /// A grid of the same shape with `f` applied to every value.
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> Grid<U> {
        Grid {
            x: self.x,
            y: self.y,
            nx: self.nx,
            ny: self.ny,
            values: self.values.iter().map(f).collect(),
        }
    }

    /// Whether the public fields agree (`values.len() == nx * ny`, both ≥ 1,
    /// finite ranges). Drawing skips inconsistent grids instead of panicking.
    pub fn is_consistent(&self) -> bool {
        self.nx >= 1
            && self.ny >= 1
            && self.nx.checked_mul(self.ny) == Some(self.values.len())
            && [self.x.0, self.x.1, self.y.0, self.y.1]
                .iter()
                .all(|v| v.is_finite())
    }

    pub(crate) fn geom(&self) -> GridGeom {
        GridGeom {
            x: self.x,
            y: self.y,
            nx: self.nx,
            ny: self.ny,
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct GridGeom {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub nx: usize,
    pub ny: usize,
}

impl GridGeom {
    pub fn xi(&self, i: usize) -> f64 {
        if self.nx < 2 {
            0.5 * (self.x.0 + self.x.1)
        } else {
            self.x.0 + (self.x.1 - self.x.0) * i as f64 / (self.nx - 1) as f64
        }
    }
    pub fn yj(&self, j: usize) -> f64 {
        if self.ny < 2 {
            0.5 * (self.y.0 + self.y.1)
        } else {
            self.y.0 + (self.y.1 - self.y.0) * j as f64 / (self.ny - 1) as f64
        }
    }
    /// The extent of cell `i` along x (centred on the node, cut at the range).
    pub fn cell_x(&self, i: usize) -> (f64, f64) {
        cell(self.x, self.nx, i)
    }
    pub fn cell_y(&self, j: usize) -> (f64, f64) {
        cell(self.y, self.ny, j)
    }
}

fn cell(r: (f64, f64), n: usize, i: usize) -> (f64, f64) {
    if n < 2 {
        return (r.0, r.1);
    }
    let d = (r.1 - r.0) / (n - 1) as f64;
    let c = r.0 + d * i as f64;
    let (lo, hi) = (r.0.min(r.1), r.0.max(r.1));
    let a = (c - 0.5 * d).clamp(lo, hi);
    let b = (c + 0.5 * d).clamp(lo, hi);
    (a, b)
}
