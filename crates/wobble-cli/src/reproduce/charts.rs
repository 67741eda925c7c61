//! Figures 2.4 and 3.3–3.11: the stability charts, with the sweep against the closed forms
//! and the thesis's printed numbers.

use super::report::{Comparison, Section};
use super::Ctx;
use crate::charts::{self, FIGURES};
use anyhow::Result;

/// Points per sweep axis: full resolution, or reduced for `--quick`.
fn resolution(quick: bool) -> usize {
    if quick {
        100
    } else {
        charts::DEFAULT_RESOLUTION
    }
}

/// Thesis-printed numbers must agree to their printed digits; sweep-estimated boundaries
/// against closed forms to within a few grid cells.
fn tolerance(source: &str, res: usize) -> f64 {
    if source.starts_with("thesis") {
        1e-5
    } else {
        (18.0 / res as f64).max(0.02)
    }
}

pub fn all_charts(ctx: &Ctx) -> Result<Vec<Section>> {
    let res = resolution(ctx.quick);
    let quiet = |_: &str, _: usize, _: usize| {};
    let mut out = Vec::new();
    for (name, caption) in FIGURES {
        let chart = charts::build(name, res, &quiet)?;
        let dir = ctx.sub(&format!("charts/{name}"))?;
        let files = charts::write(&chart, &dir)?;
        let mut cmps = Vec::new();
        for (k, c) in chart.compared.iter().enumerate() {
            if c.source == "chosen" {
                continue;
            }
            let id = format!("{name}_{k}");
            let q = format!("{} — reference: {}", c.quantity, c.source);
            let mut cmp =
                Comparison::number(&id, &q, c.ours, c.reference, tolerance(&c.source, res));
            if !c.ours.is_finite() {
                cmp.agree = false;
                cmp = cmp.because("the sweep found no boundary here");
            } else if c.source.contains("docs/ERRATA.md") {
                cmp = cmp.because(
                    "(3.4.28) is not necessary for 0 < r < 1: root counting finds stable gains \
                     where it fails (docs/ERRATA.md); it holds for |r| ≥ 1, every realistic board",
                );
            }
            cmps.push(cmp);
        }
        let rel = |p: &std::path::Path| {
            p.strip_prefix(ctx.dir)
                .map(|r| r.display().to_string())
                .unwrap_or_default()
        };
        let data: Vec<String> = files
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "csv"))
            .map(|p| rel(p))
            .collect();
        let id = format!("Figure {}", name.trim_start_matches("fig"));
        out.push(Section {
            id,
            title: caption.to_string(),
            text: vec![format!(
                "{} Stable domains come from sweeps at {res} points per axis (root counting for the delayed skater, Routh–Hurwitz for the others); closed-form boundaries are overlaid.",
                chart.caption
            )],
            figures: vec![format!("charts/{name}/{name}.png")],
            data,
            table: None,
            comparisons: cmps,
        });
    }
    Ok(out)
}
