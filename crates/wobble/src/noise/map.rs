//! The fall-probability map: the fall probability within T over two parameters — the
//! stochastic counterpart of the safe-push map of [`crate::basin`].
//!
//! Cell `k = j · nx + i` holds the ensemble at `(x_i, y_j)`. Every cell uses the same
//! random streams (seed, run index): common random numbers, so neighbouring cells differ by
//! the parameters, not by the luck of their draws, and any cell can be computed alone.
//! [`fall_map_cells`] computes any range of cells — a tile — with results equal, bit for
//! bit, to the same cells of [`fall_map`]: a distributed layer can hand out tiles and place
//! the results by index.

use super::ensemble::{run_one, summarize, EnsembleOptions, Proportion, RunSummary};
use super::{NoiseError, NoisySkater};
use crate::params::Params;
use crate::sweep::SweepAxis;
use serde::Serialize;
use std::ops::Range;

/// What to map.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct FallMapOptions {
    /// The ensemble at every cell (its parameters are the base, overridden by the axes).
    pub ensemble: EnsembleOptions,
    /// Horizontal axis.
    pub x: SweepAxis,
    /// Vertical axis.
    pub y: SweepAxis,
}

impl FallMapOptions {
    /// The map of `ensemble` over the axes `x` and `y`.
    pub fn new(ensemble: EnsembleOptions, x: SweepAxis, y: SweepAxis) -> Self {
        FallMapOptions { ensemble, x, y }
    }
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.x.points * self.y.points
    }
    /// Whether the map has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The validated parameters of cell `k`.
    pub fn params_at(&self, k: usize) -> Result<Params, NoiseError> {
        let grid = self.grid();
        let (i, j) = grid.index(k);
        let model = self.ensemble.model;
        Ok(grid.params_checked(i, j, |p| {
            crate::capability::require(crate::capability::Analysis::FallMap, model, p)
                .map_err(crate::error::ParamError::from)
        })?)
    }

    /// The grid of the map (over the ensemble's parameters).
    pub fn grid(&self) -> crate::grid::Grid<'_> {
        crate::grid::Grid::new(&self.ensemble.params, &self.x, &self.y)
    }
    /// Check the settings and the parameters of every cell (before any work).
    pub fn validate(&self) -> Result<(), NoiseError> {
        crate::capability::require(
            crate::capability::Analysis::FallMap,
            self.ensemble.model,
            &self.ensemble.params,
        )
        .map_err(crate::error::ParamError::from)?;
        if self.ensemble.law.is_some() {
            // the map's cells are ensembles of the parameters' law
            crate::capability::require_user_law(
                crate::capability::Analysis::FallMap,
                self.ensemble.model,
                &self.ensemble.params,
            )
            .map_err(crate::error::ParamError::from)?;
        }
        self.ensemble.validate()?;
        self.ensemble.validate_work(self.len())?;
        // a row of cells runs at once (see fall_map); every cell keeps its fall times
        self.ensemble.validate_memory(self.x.points, self.len())?;
        crate::grid::Grid::check_distinct(&self.x, &self.y)
            .map_err(crate::sweep::SweepError::from)?;
        for k in 0..self.len() {
            self.params_at(k)?;
        }
        Ok(())
    }
}

/// One cell of the map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FallCell {
    /// Column index.
    pub i: usize,
    /// Row index.
    pub j: usize,
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// Fall probability within T with its Wilson 95 % interval.
    pub fall_probability: Proportion,
    /// Falls.
    pub falls: usize,
    /// Runs whose model could not be evaluated (excluded).
    pub failures: usize,
    /// Median fall time of the runs that fell \[s\].
    pub median_fall_time: Option<f64>,
    /// Stationary var φ of the survivors.
    pub var_phi: Option<f64>,
    /// Spectral abscissa of the linearisation [1/s] ([`crate::sweep::evaluate`]; NaN when
    /// undecided): where it is > 0 straight running is linearly unstable.
    pub abscissa: f64,
    /// Steps taken.
    pub steps: u64,
}

/// The map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FallMap {
    /// What was mapped.
    pub spec: FallMapOptions,
    /// Cells, row-major (`k = j · nx + i`).
    pub cells: Vec<FallCell>,
}

impl FallMap {
    /// The map from all its cells (row-major, every cell once: the tiles of
    /// [`fall_map_cells`] in order); refuses a wrong count.
    pub fn from_cells(spec: FallMapOptions, cells: Vec<FallCell>) -> Result<Self, NoiseError> {
        if cells.len() != spec.len() {
            return Err(NoiseError::bad(
                "cells",
                cells.len().to_string(),
                &format!(
                    "a {} × {} map has {} cells (every tile once, in order)",
                    spec.x.points,
                    spec.y.points,
                    spec.len()
                ),
            ));
        }
        Ok(FallMap { spec, cells })
    }
}

/// The cells `range` of the map (a tile), deterministic and independent of the tiling and
/// of the number of threads. All runs of the tile go through one parallel loop.
pub fn fall_map_cells(
    spec: &FallMapOptions,
    range: Range<usize>,
) -> Result<Vec<FallCell>, NoiseError> {
    spec.ensemble.validate()?;
    if range.end > spec.len() || range.start > range.end {
        return Err(NoiseError::bad(
            "cells",
            format!("{}..{}", range.start, range.end),
            &format!("a range within 0..{}", spec.len()),
        ));
    }
    let cells: Vec<usize> = range.collect();
    let systems: Vec<(Params, NoisySkater)> = cells
        .iter()
        .map(|&k| {
            let p = spec.params_at(k)?;
            let s = NoisySkater::new(spec.ensemble.model, &p, spec.ensemble.disturbance)?;
            Ok((p, s))
        })
        .collect::<Result<_, NoiseError>>()?;
    let n = spec.ensemble.runs;
    let results = crate::executor::map_indexed(cells.len() * n, spec.ensemble.threads, &|w| {
        let (c, r) = (w / n, w % n);
        let (p, sys) = &systems[c];
        let es = EnsembleOptions {
            params: *p,
            ..spec.ensemble.clone()
        };
        run_one(sys, &es, r as u64)
    })?;
    let runs: Vec<RunSummary> = results.into_iter().collect::<Result<_, _>>()?;
    Ok(cells
        .iter()
        .zip(runs.chunks(n))
        .map(|(&k, chunk)| {
            let e = summarize(&spec.ensemble, chunk);
            let (i, j) = (k % spec.x.points, k / spec.x.points);
            let abscissa = spec
                .params_at(k)
                .ok()
                .and_then(|p| crate::sweep::evaluate(spec.ensemble.model, &p, None).ok())
                .map_or(f64::NAN, |(c, _)| c.abscissa);
            let median = if e.fall_times.is_empty() {
                None
            } else {
                let m = e.fall_times.len();
                Some(if m % 2 == 1 {
                    e.fall_times[m / 2]
                } else {
                    0.5 * (e.fall_times[m / 2 - 1] + e.fall_times[m / 2])
                })
            };
            FallCell {
                i,
                j,
                x: spec.x.value(i),
                y: spec.y.value(j),
                fall_probability: e.fall_probability,
                falls: e.falls,
                failures: e.failures,
                median_fall_time: median,
                var_phi: e.stationary.var_phi,
                abscissa,
                steps: e.steps,
            }
        })
        .collect())
}

/// The whole map, with a progress callback called after each row (rows done, rows).
pub fn fall_map(
    spec: &FallMapOptions,
    progress: &dyn Fn(usize, usize),
) -> Result<FallMap, NoiseError> {
    spec.validate()?;
    let nx = spec.x.points;
    let mut cells = Vec::with_capacity(spec.len());
    for j in 0..spec.y.points {
        cells.extend(fall_map_cells(spec, j * nx..(j + 1) * nx)?);
        progress(j + 1, spec.y.points);
    }
    Ok(FallMap {
        spec: spec.clone(),
        cells,
    })
}
