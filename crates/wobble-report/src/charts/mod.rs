//! Figure builders for every stability chart of the thesis (Figs. 2.4, 3.3–3.11) and for
//! any two-parameter sweep, with the data behind them and the numbers to compare with the
//! thesis.
//!
//! [`build`] is the one entry point (also for `wobble reproduce`); [`write()`] saves a
//! [`ChartOutput`] (SVG, PNG, CSV grids with JSON metadata, curve tables, comparisons),
//! every file atomically.
//!
//! In the delayed charts the stable (grey) domains come from root counting
//! ([`wobble::sweep`]); the saddle-node line and the Hopf (D-) curves are only overlaid.

mod common;
mod delayed;
mod output;
mod pd;
mod selfbal;
mod speeds;

pub use common::{axis_label, ChartOutput, ChartProgress, NamedGrid};
pub use output::{grid_columns, write, write_as, write_grid, write_grid_as};

use anyhow::{bail, Result};
use wobble::sweep::SweepOptions;

/// Every figure by name, with what it shows.
pub const FIGURES: [(&str, &str); 10] = [
    ("fig2.4", "stability chart of the totally self-balancing board: s_t–V plane with s_t,c(V) (2.1.47a)"),
    ("fig3.3", "PD skater, all of (3.3.13) negative: P_c(V) for several s_t (3.3.14) and the a–D plane with the signs of (3.3.13)"),
    ("fig3.4", "PD skater, all of (3.3.13) positive: P_c(V) for several s_t and the a–D plane"),
    ("fig3.5", "PD skater: a–D charts over a 3 × 3 grid of P and V"),
    ("fig3.6", "number of positive ω̃² solutions (Table 3.1) in the p̃²–d̃² plane, r² = 0.1, 0.25, 5"),
    ("fig3.7", "structure of the delayed chart: SN line, Hopf curves (3.4.24) by branch, their start (3.4.25), asymptotic ellipse (3.4.27)"),
    ("fig3.8", "where (3.4.28) holds in the (r, τ̃) plane against root counting; τ̃_c = 2; r against α_V"),
    ("fig3.9", "critical spring stiffness s̃_t,c(a) (3.4.31), max 142.125 N m at a = l"),
    ("fig3.10", "dimensionless p̃–d̃ stability charts of the delayed skater for several V (Tables 2.1, 3.2)"),
    ("fig3.11", "dimensional P–D stability charts of the delayed skater for several V (Tables 2.1, 3.2)"),
];

/// Default and most points per axis of a figure's sweeps: the library's declaration of
/// the chart's `resolution` ([`wobble::sweep::ChartSettings`]).
pub use wobble::sweep::{DEFAULT_RESOLUTION, MAX_RESOLUTION};

/// Points per axis each figure's main sweep draws, least and most: the figure's
/// resolution is `--resolution` brought into this range ([`resolution_used`]).
/// Fig. 3.8 draws (r, τ̃) at resolution/2 × resolution/3 points.
const RESOLUTION_RANGE: [(&str, usize, usize); 10] = [
    ("fig2.4", 10, MAX_RESOLUTION),
    ("fig3.3", 10, MAX_RESOLUTION),
    ("fig3.4", 10, MAX_RESOLUTION),
    ("fig3.5", 10, 400),
    ("fig3.6", 50, 600),
    ("fig3.7", 10, MAX_RESOLUTION),
    ("fig3.8", 80, 800),
    ("fig3.9", 50, 500),
    ("fig3.10", 10, MAX_RESOLUTION),
    ("fig3.11", 10, MAX_RESOLUTION),
];

/// The points per axis the figure `name` draws for `--resolution` `resolution`: refused
/// outside 10..=[`MAX_RESOLUTION`], else brought into the figure's own range (fig3.6
/// draws 50 to 600). A caller that asked for more or less says so and records the value
/// used (`wobble chart` in run.json's `resolution_used`).
///
/// ```
/// use wobble_report::charts::resolution_used;
/// assert_eq!(resolution_used("fig3.11", 300).unwrap(), 300);
/// assert_eq!(resolution_used("fig3.6", 800).unwrap(), 600);
/// assert!(resolution_used("fig3.11", 100_000).is_err());
/// ```
pub fn resolution_used(name: &str, resolution: usize) -> Result<usize> {
    if !(10..=MAX_RESOLUTION).contains(&resolution) {
        bail!("--resolution {resolution}: from 10 to {MAX_RESOLUTION} points per axis");
    }
    let Some((_, lo, hi)) = RESOLUTION_RANGE
        .iter()
        .find(|f| f.0.eq_ignore_ascii_case(name))
    else {
        bail!(
            "unknown figure `{}`; the figures are: {}",
            wobble::fmt::echo(name),
            FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
        );
    };
    Ok(resolution.clamp(*lo, *hi))
}

/// Build the figure `name` (see [`FIGURES`]) with `resolution` points per sweep axis
/// ([`resolution_used`]).
pub fn build(name: &str, resolution: usize, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    let n = resolution_used(name, resolution)?;
    let mut out = match name.to_ascii_lowercase().as_str() {
        "fig2.4" => selfbal::fig2_4(n, progress),
        "fig3.3" => pd::fig3_3_or_4(false, n, progress),
        "fig3.4" => pd::fig3_3_or_4(true, n, progress),
        "fig3.5" => pd::fig3_5(n, progress),
        "fig3.6" => delayed::fig3_6(n, progress),
        "fig3.7" => delayed::fig3_7(n, progress),
        "fig3.8" => delayed::fig3_8(n, progress),
        "fig3.9" => delayed::fig3_9(n, progress),
        "fig3.10" => speeds::fig3_10_or_11(false, n, progress),
        "fig3.11" => speeds::fig3_10_or_11(true, n, progress),
        _ => bail!(
            "unknown figure `{}`; the figures are: {}",
            wobble::fmt::echo(name),
            FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
        ),
    }?;
    for c in &mut out.compared {
        c.judge(tolerance(&c.source, n));
    }
    Ok(out)
}

/// How close a chart's number must be to its reference: the thesis's printed numbers to
/// their printed digits; sweep-estimated boundaries against closed forms to within a few
/// grid cells of a sweep with `resolution` points per axis.
pub fn tolerance(source: &str, resolution: usize) -> f64 {
    if source.starts_with("thesis") {
        1e-5
    } else {
        (18.0 / resolution as f64).max(0.02)
    }
}

/// The name of a custom sweep's chart (the stem of its files, and `wobble chart`'s default
/// output folder): `sweep_MODEL_X_Y`.
pub fn sweep_name(spec: &SweepOptions) -> String {
    common::sweep_name(spec)
}

/// A chart of any sweep: stable cells grey, other cells by their number of unstable roots,
/// with the closed-form boundaries overlaid where the axes are ones the thesis charts.
pub fn sweep_chart(spec: SweepOptions, progress: ChartProgress<'_>) -> Result<ChartOutput> {
    common::sweep_chart(spec, progress)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every figure has a resolution range, in FIGURES' order, that holds the
    /// default and `wobble reproduce --quick`'s 100 (so the report's figures run as asked).
    #[test]
    fn every_figure_has_a_resolution_range() {
        for ((name, _), (r, lo, hi)) in FIGURES.iter().zip(RESOLUTION_RANGE) {
            assert_eq!(*name, r);
            assert!(
                lo <= 100 && (DEFAULT_RESOLUTION..=MAX_RESOLUTION).contains(&hi),
                "{name}"
            );
        }
    }
}
