//! Figures 2.6, 2.7, 2.8, B.1, B.2 and Table 2.2: equilibria, domains and phase portraits
//! of the nearly self-balancing board.

use super::report::{Comparison, Section};
use super::Ctx;
use crate::output::relative;
use crate::portraits::{self, FIGURES};
use anyhow::Result;

pub fn all_portraits(ctx: &Ctx) -> Result<Vec<Section>> {
    // Fig 2.7's domain map, drawn again in the last panel of Figs 2.8, B.1, B.2: computed
    // once (in parallel), then each portrait built and written on its own (in parallel;
    // sections in figure order)
    let resolution = portraits::resolution(ctx.quick);
    let domains = portraits::fig2_7_map(resolution)?;
    let built = wobble::executor::map(FIGURES.len(), &|k| -> Result<_> {
        let dir = ctx.sub(&format!("portraits/{}", FIGURES[k].0))?;
        portraits::build_sharing(FIGURES[k].0, resolution, &dir, Some(&domains))
    });
    let mut out = Vec::new();
    let mut table22: Vec<Comparison> = Vec::new();
    for ((name, caption), po) in FIGURES.iter().zip(built) {
        let po = po?;
        let name = *name;
        let rel = |p: &std::path::Path| format!("portraits/{name}/{}", p.display());
        if name == "fig2.8" {
            for (k, c) in po.compared.iter().enumerate() {
                let mut t = c.clone();
                t.id = format!("table_2_2_{}_{k}", c.id.rsplit(' ').next().unwrap_or(""));
                t.quantity = format!("{} — {}", c.id, c.quantity);
                table22.push(t);
            }
        }
        out.push(Section {
            id: format!("Figure {}", name.trim_start_matches("fig")),
            title: caption.to_string(),
            text: vec![po.caption.clone()],
            figures: po.files.iter().map(|p| rel(p)).collect(),
            data: po.csv.iter().map(|p| rel(p)).collect(),
            table: None,
            comparisons: Vec::new(),
        });
    }
    out.insert(
        0,
        Section {
            id: "Table 2.2".into(),
            title: "structure of the phase space (θ_h = 4, a = 0)".into(),
            text: vec!["At one representative point of each domain of Fig. 2.7 (the points of Fig. 2.8), the stability of the origin and the number of equilibria are found by solving for the equilibria directly, and the domain by the classifier of the boundaries (2.2.28), (2.2.30), (2.2.31).".into()],
            // the comparisons are the table: each row once
            comparisons: table22,
            ..Default::default()
        },
    );
    Ok(out)
}

/// The equilibrium bifurcation diagram of §2.1.6 / §2.2.5 in V (Table 2.1, s_t = 100 N m,
/// a = 0.05 m): the pitchfork at V_c of (2.1.47b), with the thesis's formula beside it.
pub fn bifurcation(ctx: &Ctx) -> Result<Vec<Section>> {
    use crate::bifurcation::write_outputs;
    use wobble::nonlinear::{
        bifurcation_diagram, ContinuationParameter, EquilibriumContinuationOptions,
    };
    let p = wobble::Params::default();
    let d = bifurcation_diagram(
        &p,
        ContinuationParameter::V,
        (0.0, 6.0),
        &EquilibriumContinuationOptions::default(),
    )?;
    let dir = ctx.sub("portraits/bifurcation_V")?;
    let files = write_outputs(
        &d,
        &dir,
        "equilibrium tilt φ* against V (Table 2.1, s_t = 100 N m, a = 0.05 m)",
    )?;
    let vc = wobble::linear::critical::v_c(&p).map_err(|a| anyhow::anyhow!("{a}"))?;
    let mut cmps = Vec::new();
    if let Some(pf) = d.pitchforks.iter().find(|s| s.lambda > 0.0) {
        cmps.push(Comparison::number(
            "pitchfork_V",
            "pitchfork of the straight motion in V [m/s] — reference: V_c of (2.1.47b)",
            pf.lambda,
            vc,
            1e-6,
        ));
    }
    Ok(vec![Section {
        id: "Bifurcation diagram (§2.1.6)".into(),
        title: "equilibria of the nearly self-balancing board against the speed".into(),
        text: vec!["Pseudo-arclength continuation of the equilibria (2.2.23) with fold and branch-point detection; stable branches solid, unstable dashed. The straight motion gains stability at V_c in a pitchfork (the thesis's text calls it saddle-node; docs/ERRATA.md).".into()],
        figures: relative(&files, ctx.dir, "png"),
        data: relative(&files, ctx.dir, "csv"),
        comparisons: cmps,
        ..Default::default()
    }])
}
