//! `wobble design` over speed: the best gains, margin and region at each speed, and the
//! margins the faces give in percent.
#![allow(non_snake_case)]

use super::*;

/// What `wobble design` computes over speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct DesignOptions {
    /// The rider and the board; V, P and D are replaced.
    pub base: Params,
    /// The speeds (key `V`).
    pub speeds: SweepAxis,
    /// The search.
    pub search: SearchOptions,
    /// Threads (None: all cores), as [`executor::map_indexed`].
    pub threads: Option<usize>,
}

impl DesignOptions {
    /// Checked options: the axis must be V, the base valid with s_t > 0.
    pub fn new(base: Params, speeds: SweepAxis) -> Result<Self, DesignError> {
        if crate::params::canonical_key(&speeds.key) != Some("V") {
            return Err(bad(
                "speeds",
                crate::fmt::echo(&speeds.key),
                "the speed axis is V (V:MIN:MAX:POINTS)",
            ));
        }
        let o = DesignOptions {
            base,
            speeds,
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
        self.base.validate().map_err(|e| DesignError::Param {
            at: "the base parameters".into(),
            source: e,
        })?;
        if self.base.s_t <= 0.0 {
            return Err(bad(
                "s_t",
                num(self.base.s_t),
                "the controlled models need s_t > 0 (they divide by s_t, eq. 3.1.14)",
            ));
        }
        if self.base.tau <= 0.0 {
            return Err(bad(
                "tau",
                num(self.base.tau),
                "a design needs the rider's reflex delay τ > 0",
            ));
        }
        if self.speeds.points > 10_000 {
            return Err(bad("speeds", self.speeds.points, "at most 10000 speeds"));
        }
        Ok(())
    }
}

/// The best gains, margin and region at each speed, in parallel and in order
/// ([`executor::map_indexed`]: the same numbers for any number of threads).
pub fn design_over_speed(o: &DesignOptions) -> Result<Vec<SpeedDesign>, DesignError> {
    o.validate()?;
    let out = executor::map_indexed(o.speeds.points, o.threads, &|i| {
        let mut p = o.base;
        p.V = o.speeds.value(i);
        design_at(&p, &o.search)
    })?;
    out.into_iter().collect()
}

/// The options of a design (`wobble design`, `wobble.design`, `wobble.design_chart`),
/// declared once ([`crate::options`]): the speeds, the margins in percent and the search's
/// lattices. [`DesignSettings::search`] and [`DesignSettings::speed_axis`] turn them into
/// the analysis's own settings; the chart's axes are the chart asked for.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct DesignSettings {
    /// The speeds considered: `(min, max, points)` \[m/s\]. Default 0.5 to 10 m/s, 50 speeds.
    pub speeds: (f64, f64, usize),
    /// The delay margin the highest-speed chart asks for, in % above τ (0..=1000).
    /// Default 10.
    pub margin: f64,
    /// The gains keep P ≥ (1 + static_margin/100) P_c, in % (0 < · ≤ 100). Default 1.
    pub static_margin: f64,
    /// Lattice points per side of the gain search's global stage (5..=2000). Default 41.
    pub grid: usize,
    /// Lattice points per side of the stable region's count (10..=2000). Default 120.
    pub area_grid: usize,
}

impl Default for DesignSettings {
    fn default() -> Self {
        let search = SearchOptions::default();
        DesignSettings {
            speeds: (0.5, 10.0, 50),
            margin: 10.0,
            static_margin: 100.0 * search.static_margin,
            grid: search.grid,
            area_grid: search.area_grid,
        }
    }
}

impl DesignSettings {
    /// The speed axis (key `V`).
    pub fn speed_axis(&self) -> SweepAxis {
        let (min, max, points) = self.speeds;
        SweepAxis {
            key: "V".into(),
            min,
            max,
            points,
        }
    }

    /// The gain search's settings (the library's default `seeds`).
    pub fn search(&self) -> SearchOptions {
        SearchOptions {
            grid: self.grid,
            static_margin: self.static_margin / 100.0,
            area_grid: self.area_grid,
            ..SearchOptions::default()
        }
    }

    /// The margin asked for as a fraction of τ ([`ChartOptions::fraction`]).
    pub fn fraction(&self) -> f64 {
        self.margin / 100.0
    }

    /// Check every option against its declaration.
    pub fn validate(&self) -> Result<(), DesignError> {
        crate::options::check_all(self).map_err(|e| DesignError::Option {
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        })
    }
}

impl crate::options::Declared for DesignSettings {
    const ANALYSIS: &'static str = "design";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &DESIGN_OPTIONS
    }
}

static DESIGN_OPTIONS: [crate::options::Decl<DesignSettings>; 5] = {
    use crate::options::{count_option, range, real_option, Decl, Kind, Value};
    [
        Decl {
            key: "speeds",
            kind: Kind::Range {
                lo: -crate::params::MAX_MAGNITUDE,
                hi: crate::params::MAX_MAGNITUDE,
                max_points: 10_000,
            },
            unset: None,
            unit: "m/s",
            doc: "The speeds: at each the best gains, their delay margin and the stable region; the highest-speed chart considers MIN (at least 0) to MAX and, with damped trucks, scans the POINTS speeds",
            omitted: &[],
            requires: None,
            aliases: &[],
            get: |o| Value::Range {
                min: o.speeds.0,
                max: o.speeds.1,
                points: o.speeds.2 as u64,
            },
            set: |o, v| {
                let (min, max, points) = range(v);
                o.speeds = (min, max, points as usize);
            },
        },
        real_option!(
            "margin",
            margin,
            Kind::closed(0.0, 1000.0),
            "%",
            "The delay margin the highest-speed chart asks for, above τ (the chart of --x and --y)"
        ),
        real_option!(
            "static_margin",
            static_margin,
            Kind::above(0.0, 100.0),
            "%",
            "The gains keep P ≥ (1 + static_margin/100) P_c: the least excess of P over the saddle-node gain (3.3.14), where the margin's supremum lies"
        ),
        count_option!(
            "grid",
            grid as usize,
            5,
            2000,
            "",
            "Lattice points per side of the global stage of the gain search"
        ),
        count_option!(
            "area_grid",
            area_grid as usize,
            10,
            2000,
            "",
            "Lattice points per side that count the stable region"
        ),
    ]
};
