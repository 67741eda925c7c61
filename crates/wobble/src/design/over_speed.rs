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

/// The delay margin asked for in percent above τ (`wobble design --margin`, Python
/// `margin=`), 0 to 1000 %, as the fraction [`ChartOptions::fraction`]; `field` names it
/// in the refusal, which prints the value as given ([`crate::fmt::exact`]: `1e300`, not
/// 301 digits).
///
/// ```
/// assert_eq!(wobble::design::margin_percent("--margin", 10.0).unwrap(), 0.1);
/// let e = wobble::design::margin_percent("--margin", 1e300).unwrap_err();
/// assert_eq!(e.to_string(), "--margin = 1e300: a percentage from 0 to 1000");
/// ```
pub fn margin_percent(field: &str, percent: f64) -> Result<f64, ParamError> {
    if percent.is_finite() && (0.0..=1000.0).contains(&percent) {
        return Ok(percent / 100.0);
    }
    Err(ParamError::OutOfRange {
        field: field.into(),
        value: percent,
        allowed: "a percentage from 0 to 1000".into(),
    })
}

/// The least excess of P over P_c in percent (`--static-margin`, Python
/// `static_margin=`), in (0, 100], as the fraction [`SearchOptions::static_margin`].
pub fn static_margin_percent(field: &str, percent: f64) -> Result<f64, ParamError> {
    if percent.is_finite() && percent > 0.0 && percent <= 100.0 {
        return Ok(percent / 100.0);
    }
    Err(ParamError::OutOfRange {
        field: field.into(),
        value: percent,
        allowed: "a percentage in (0, 100]".into(),
    })
}
