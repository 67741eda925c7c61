//! The sub-/supercritical map: the Hopf normal forms of one parameter's Hopf points over
//! the rows of a second parameter (`wobble hopf --rows-of`).

use super::error::{invalid, OrbitError};
use super::hopf::check_scan;
use super::options::ContinuationParameter;
use super::skater_normal_form::*;
use crate::params::Params;
use serde::Serialize;

/// The Hopf points of one row of a [`CriticalityMap`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalityRow {
    /// The row parameter's value.
    pub row: f64,
    /// The normal forms at the Hopf points in `param` on this row (possibly none).
    pub points: Vec<HopfNormalForm>,
    /// Why the row could not be scanned (invalid parameters, failed root search).
    pub error: Option<String>,
}

/// Sub-/supercritical over a plane: for each value of `row_key` (any settable parameter,
/// e.g. τ over V, or D over P) the Hopf points in `param` over [from, to] with their ℓ₁.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalityMap {
    /// The parameter scanned for Hopf points (x).
    pub param: ContinuationParameter,
    /// The row parameter (y).
    pub row_key: String,
    /// The rows.
    pub rows: Vec<CriticalityRow>,
}

impl CriticalityMap {
    /// (x, y, normal form) of every Hopf point found.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64, &HopfNormalForm)> {
        self.rows
            .iter()
            .flat_map(|r| r.points.iter().map(move |h| (h.value, r.row, h)))
    }
}

/// The row settings of [`criticality_map`], checked before any work (and before a
/// caller opens its output folder): a settable model parameter other than `param` (an
/// initial condition does not enter a Hopf point, so its rows would all be the same),
/// 2..=2000 rows over two different finite values.
pub fn check_criticality_rows(
    base: &Params,
    param: ContinuationParameter,
    row_key: &str,
    row_from: f64,
    row_to: f64,
    rows: usize,
) -> Result<(), OrbitError> {
    if row_key == param.key() {
        return Err(invalid(
            "row",
            row_key,
            format!("a parameter other than the scanned one ({param})"),
        ));
    }
    if base.get(row_key).is_none() && Params::setter(row_key).is_none() {
        return Err(invalid(
            "row",
            crate::fmt::echo(row_key),
            "a settable parameter key (see `wobble params`)",
        ));
    }
    if crate::params::canonical_key(row_key).is_some_and(|k| k.starts_with("initial.")) {
        // a Hopf point is one of the straight run's linearisation: no initial condition
        // enters it, so every row would be the same
        return Err(invalid(
            "row",
            crate::fmt::echo(row_key),
            format!(
                "a model parameter ({}): an initial condition does not enter a Hopf point",
                crate::params::KEYS.join(", ")
            ),
        ));
    }
    if !(2..=2000).contains(&rows) {
        return Err(invalid("rows", rows, "2..=2000 rows"));
    }
    if !(row_from.is_finite() && row_to.is_finite() && row_from != row_to) {
        return Err(invalid(
            "row range",
            format!("{row_from}..{row_to}"),
            "two different finite values",
        ));
    }
    Ok(())
}

/// Scan `rows` values of `row_key` over [row_from, row_to]; on each, the Hopf points in
/// `param` over [from, to] (`scan` samples) and ℓ₁ there. A row that cannot be scanned
/// keeps its reason; invalid settings (ranges, counts, an unknown key) are errors.
#[allow(clippy::too_many_arguments)]
pub fn criticality_map(
    base: &Params,
    param: ContinuationParameter,
    from: f64,
    to: f64,
    row_key: &str,
    row_from: f64,
    row_to: f64,
    rows: usize,
    scan: usize,
) -> Result<CriticalityMap, OrbitError> {
    check_criticality_rows(base, param, row_key, row_from, row_to, rows)?;
    check_scan(from, to, scan)?;
    let mut out = Vec::with_capacity(rows);
    for i in 0..rows {
        let y = row_from + (row_to - row_from) * i as f64 / (rows - 1) as f64;
        let mut b = *base;
        let row = b.set(row_key, y).map_err(OrbitError::from).and_then(|_| {
            b.validate()?;
            match skater_normal_forms(&b, param, from, to, scan) {
                Err(OrbitError::NoHopf { .. }) => Ok(Vec::new()),
                r => r,
            }
        });
        out.push(match row {
            Ok(points) => CriticalityRow {
                row: y,
                points,
                error: None,
            },
            Err(e) => CriticalityRow {
                row: y,
                points: Vec::new(),
                error: Some(e.to_string()),
            },
        });
    }
    Ok(CriticalityMap {
        param,
        row_key: row_key.to_string(),
        rows: out,
    })
}
