//! What to sweep: the model, the base parameters, the axes and the limits.

use super::*;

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
