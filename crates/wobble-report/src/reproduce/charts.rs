//! Figures 2.4 and 3.3–3.11: the stability charts, with the sweep against the closed forms
//! and the thesis's printed numbers.

use super::report::Section;
use super::{Ctx, DATA_FORMAT};
use crate::charts::{self, FIGURES};
use crate::output::relative;
use anyhow::Result;

/// Points per sweep axis: full resolution, or reduced for `--quick`.
fn resolution(quick: bool) -> usize {
    if quick {
        100
    } else {
        charts::DEFAULT_RESOLUTION
    }
}

/// The stability-chart sections: every figure of [`FIGURES`], built and written.
pub fn all_charts(ctx: &Ctx) -> Result<Vec<Section>> {
    let res = resolution(ctx.quick);
    let quiet = |_: &str, _: usize, _: usize| {};
    // each figure built and written on its own (in parallel; sections in figure order)
    let built = wobble::executor::map(FIGURES.len(), &|k| -> Result<_> {
        let name = FIGURES[k].0;
        let chart = charts::build(name, res, &quiet)?;
        let dir = ctx.sub(&format!("charts/{name}"))?;
        let files = charts::write_as(&chart, &dir, DATA_FORMAT)?;
        Ok((chart, files))
    });
    let mut out = Vec::new();
    for ((name, caption), b) in FIGURES.iter().zip(built) {
        let (chart, files) = b?;
        let mut cmps = Vec::new();
        for (k, c) in chart.compared.iter().enumerate() {
            if c.source == "chosen" {
                continue;
            }
            let mut cmp = c.clone();
            cmp.id = format!("{name}_{k}");
            cmp.quantity = format!("{} — reference: {}", c.quantity, c.source);
            if !c.ours.num().is_some_and(f64::is_finite) {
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
        let mut data = relative(&files, ctx.dir, DATA_FORMAT.ext());
        data.extend(relative(&files, ctx.dir, "csv"));
        data.dedup();
        let id = format!("Figure {}", name.trim_start_matches("fig"));
        out.push(Section {
            id,
            title: caption.to_string(),
            text: vec![format!(
                "Stable domains come from sweeps at {res} points per axis (root counting for the delayed skater, Routh–Hurwitz for the others); closed-form boundaries are overlaid."
            )],
            figures: vec![format!("charts/{name}/{name}.png")],
            data,
            table: None,
            comparisons: cmps,
        });
    }
    Ok(out)
}
