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
        crate::grid::Grid::check_distinct(&x, &y)?;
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
        // the variant of the base and of the grid's corners (an axis over M_max gives torque
        // limits, one over tau_P separate delays): a chart the declaration refuses, refused
        for (vx, vy) in [x.min, x.max]
            .into_iter()
            .flat_map(|vx| [y.min, y.max].map(|vy| (vx, vy)))
        {
            let mut corner = base;
            if corner.set(&x.key, vx).is_ok() && corner.set(&y.key, vy).is_ok() {
                crate::capability::require(crate::capability::Analysis::Chart, model, &corner)?;
            }
        }
        crate::capability::require(crate::capability::Analysis::Chart, model, &base)?;
        Ok(Self {
            model,
            base,
            x,
            y,
            max_bytes: DEFAULT_MAX_BYTES,
            abscissa: false,
        })
    }

    /// What the chart's verdicts mean beyond the linear analysis, one line each: with torque
    /// limits (M_max, φ₀ in the base or along an axis) the note of the stability report
    /// ([`crate::controller::ControlLaw::limits_note`]) — limits are nonlinear only, so
    /// the chart, the linear analysis of straight running, is the unlimited law's inside
    /// them (along an M_max or φ₀ axis it does not change) — and nothing otherwise. Every
    /// face shows it: the CLI prints it and writes it into the chart's JSON, Python's
    /// `Grid.notes`, the explorer's `notes`.
    ///
    /// ```
    /// use wobble::sweep::{SweepAxis, SweepOptions};
    /// use wobble::{ModelKind, Params};
    /// let axis = |s| SweepAxis::parse(s).unwrap();
    /// let p = Params { M_max: Some(30.0), ..Params::default() };
    /// let o = SweepOptions::new(ModelKind::DelayedPd, p, axis("P:0:100:3"), axis("D:0:50:3"))?;
    /// assert!(o.notes()[0].starts_with("limits are nonlinear only: the torque limit M_max = 30 N m"));
    /// let o = SweepOptions::new(ModelKind::DelayedPd, Params::default(), axis("P:0:100:3"), axis("M_max:1:10:3"))?;
    /// assert!(o.notes()[0].contains("M_max = 1–10 N m along the y axis"));
    /// assert_eq!(o.limits_label().unwrap(), "M_max along the y axis (hard clip): not in this linear chart");
    /// # Ok::<(), wobble::sweep::SweepError>(())
    /// ```
    pub fn notes(&self) -> Vec<String> {
        let (m_max, phi_0) = self.limits_text();
        crate::controller::limits_note_of(m_max, self.base.saturation, phi_0)
            .into_iter()
            .collect()
    }

    /// The short form of [`SweepOptions::notes`] for the chart's figure, one line that its
    /// panel holds: the limits (an axis that sweeps one is named, its range is on the
    /// axis) and that the linear chart does not see them; `None` without a limit.
    pub fn limits_label(&self) -> Option<String> {
        use crate::fmt::num;
        let on_axis = |key: &str| {
            [("x", &self.x), ("y", &self.y)]
                .into_iter()
                .find(|(_, a)| crate::params::canonical_key(&a.key).unwrap_or(&a.key) == key)
                .map(|(name, _)| name)
        };
        let mut parts = Vec::new();
        let clip = match self.base.saturation {
            crate::controller::Saturation::Hard => "hard clip",
            crate::controller::Saturation::Smooth => "smooth",
        };
        match (on_axis("M_max"), self.base.M_max) {
            (Some(axis), _) => parts.push(format!("M_max along the {axis} axis ({clip})")),
            (None, Some(m)) => parts.push(format!("M_max = {} N m ({clip})", num(m))),
            (None, None) => {}
        }
        match (on_axis("phi_0"), self.base.phi_0) {
            (Some(axis), _) => parts.push(format!("φ₀ along the {axis} axis")),
            (None, Some(z)) => parts.push(format!("φ₀ = {} rad", num(z))),
            (None, None) => {}
        }
        (!parts.is_empty()).then(|| format!("{}: not in this linear chart", parts.join(", ")))
    }

    /// The torque limit and the dead zone as text: the base's values, or the range along
    /// the axis that sweeps them.
    fn limits_text(&self) -> (Option<String>, Option<String>) {
        use crate::fmt::num;
        let along = |key: &str, unit: &str| {
            [("x", &self.x), ("y", &self.y)]
                .into_iter()
                .find(|(_, a)| crate::params::canonical_key(&a.key).unwrap_or(&a.key) == key)
                .map(|(name, a)| {
                    format!("{}–{} {unit} along the {name} axis", num(a.min), num(a.max))
                })
        };
        let m_max = along("M_max", "N m").or(self.base.M_max.map(|m| format!("{} N m", num(m))));
        let phi_0 = along("phi_0", "rad").or(self.base.phi_0.map(|z| format!("{} rad", num(z))));
        (m_max, phi_0)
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

    /// The grid of the sweep.
    pub fn grid(&self) -> crate::grid::Grid<'_> {
        crate::grid::Grid::new(&self.base, &self.x, &self.y)
    }

    /// The parameters at grid point (i, j), validated, with the model's own check
    /// ([`ModelKind::check_params`]).
    pub fn params_at(&self, i: usize, j: usize) -> Result<Params, SweepError> {
        Ok(self
            .grid()
            .params_checked(i, j, |p| self.model.check_params(p))?)
    }
}

/// Default points per axis of a figure of the thesis (`wobble chart NAME`).
pub const DEFAULT_RESOLUTION: usize = 300;

/// The most points per axis any figure draws.
pub const MAX_RESOLUTION: usize = 1000;

/// The options of a stability chart (`wobble chart`, `wobble.sweep`,
/// `wobble.distributed.sweep`), declared once ([`crate::options`]); the axes, the model and
/// the base parameters are the chart asked for ([`SweepOptions`]).
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ChartSettings {
    /// Compute the delayed skater's spectral abscissa too ([`SweepOptions::abscissa`]).
    /// Default off.
    pub abscissa: bool,
    /// Points per axis of a figure of the thesis (10..=[`MAX_RESOLUTION`]; a figure brings
    /// it into its own range). Default [`DEFAULT_RESOLUTION`].
    pub resolution: usize,
    /// Refuse a sweep whose results would need more memory than this \[bytes\]
    /// ([`SweepOptions::max_bytes`]). Default [`crate::executor::DEFAULT_MAX_MEMORY`].
    pub max_memory: u64,
}

impl Default for ChartSettings {
    fn default() -> Self {
        ChartSettings {
            abscissa: false,
            resolution: DEFAULT_RESOLUTION,
            max_memory: crate::executor::DEFAULT_MAX_MEMORY,
        }
    }
}

impl crate::options::Declared for ChartSettings {
    const ANALYSIS: &'static str = "chart";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &CHART_OPTIONS
    }
}

static CHART_OPTIONS: [crate::options::Decl<ChartSettings>; 3] = {
    use crate::options::{count_option, flag_option, memory_option, Decl, Face, Omission};
    const FIGURES_ON_CLI: &str =
        "the figures of the thesis are drawn by the CLI (wobble chart NAME); a sweep's points are its axes'";
    [
        flag_option!(
            "abscissa",
            abscissa,
            "Also compute the delayed skater's spectral abscissa (the grid's abscissa column) in a custom sweep; without it that column is NaN for the delayed model (τ > 0) except where it is essentially unstable, and the sweep costs a root count a point, several times less; the verdicts and root counts are the same"
        ),
        Decl {
            omitted: &[
                Omission {
                    face: Face::Python,
                    why: FIGURES_ON_CLI,
                },
                Omission {
                    face: Face::Distributed,
                    why: FIGURES_ON_CLI,
                },
                Omission {
                    face: Face::Explorer,
                    why: FIGURES_ON_CLI,
                },
            ],
            ..count_option!(
                "resolution",
                resolution as usize,
                10,
                MAX_RESOLUTION as u64,
                "",
                "Points per axis of a figure's sweeps (speed against detail)"
            )
        },
        memory_option!(max_memory as u64),
    ]
};
