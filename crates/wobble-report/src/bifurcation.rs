//! The outputs of an equilibrium bifurcation diagram: `bifurcation.csv`, `special_points.csv`, the figure and the JSON summary.

use crate::output::{csv_num, json_num};
use crate::output::{for_display, prepare_dir, write_file};
use anyhow::{Context, Result};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use wobble::nonlinear::{
    BifurcationDiagram, BranchKind, ContinuationParameter, SpecialPoint, SpecialPointKind,
    Stability, StopReason,
};
use wobble::{Groups, Params};
use wobble_plot::{save, Color, Dash, Figure, Format, LegendPos, Line, Marker, Panel, Scatter};

/// The axis label in the thesis's symbols: `V [m/s]`, `s_t [N m]`, `ζ_V`.
fn axis_label(p: ContinuationParameter) -> String {
    match p.unit() {
        "1" => p.symbol().to_string(),
        unit => format!("{} [{unit}]", p.symbol()),
    }
}

fn stability_name(s: Stability) -> &'static str {
    match s {
        Stability::Asymptotic => "asymptotically-stable",
        Stability::Lyapunov => "lyapunov-stable",
        Stability::Unstable => "unstable",
        Stability::Undetermined => "undetermined",
    }
}

fn kind_name(k: SpecialPointKind) -> &'static str {
    match k {
        SpecialPointKind::Fold => "fold",
        SpecialPointKind::Pitchfork => "pitchfork",
    }
}

/// `trivial` or `non-trivial`.
pub fn branch_kind_name(k: BranchKind) -> &'static str {
    match k {
        BranchKind::Trivial => "trivial",
        BranchKind::NonTrivial => "non-trivial",
    }
}

/// A stop reason in words.
pub fn stop_words(s: &StopReason) -> String {
    match *s {
        StopReason::ParameterBound { lambda, phi } => {
            format!("window edge at λ = {lambda:.6}, φ = {phi:+.6}")
        }
        StopReason::LeftDomain { lambda, phi } => {
            format!("left |φ| ≤ π/2 at λ = {lambda:.6}, φ = {phi:+.6}")
        }
        StopReason::ClosedLoop => "closed on itself".into(),
        StopReason::MaxPoints {
            points,
            lambda,
            phi,
        } => format!("point limit {points} reached at λ = {lambda:.6}, φ = {phi:+.6}"),
        StopReason::StepTooSmall {
            lambda,
            phi,
            ds,
            ds_min,
        } => format!(
            "step too small (Δs = {ds:.3e} < {ds_min:.1e}) at λ = {lambda:.6}, φ = {phi:+.6}"
        ),
        StopReason::SingularStart { lambda, phi } => {
            format!("singular start (∇G = 0) at λ = {lambda:.6}, φ = {phi:+.6}")
        }
        StopReason::Unconverged {
            lambda,
            phi,
            residual,
        } => format!(
            "cut at λ = {lambda:.6}, φ = {phi:+.6}: the next point is no equilibrium (relative residual {})",
            wobble::fmt::num(residual)
        ),
        other => format!("{other:?}"),
    }
}

/// `bifurcation.csv`: branch index (0 = trivial), λ, φ*, stability, type.
pub fn branches_csv(d: &BifurcationDiagram) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["branch", "lambda", "phi", "stability", "type"])?;
    for (i, b) in d.branches.iter().enumerate() {
        for p in &b.points {
            w.write_record([
                i.to_string(),
                csv_num(p.lambda),
                csv_num(p.phi),
                stability_name(p.stability).to_string(),
                p.kind.name().to_string(),
            ])?;
        }
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// The folds then the pitchforks.
fn special_points(d: &BifurcationDiagram) -> impl Iterator<Item = &SpecialPoint> {
    d.folds.iter().chain(d.pitchforks.iter())
}

/// `special_points.csv`: kind, λ, φ, subcritical (empty for folds).
pub fn special_csv(d: &BifurcationDiagram) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["kind", "lambda", "phi", "subcritical"])?;
    for s in special_points(d) {
        w.write_record([
            kind_name(s.kind).to_string(),
            csv_num(s.lambda),
            csv_num(s.phi),
            s.subcritical.map_or(String::new(), |b| b.to_string()),
        ])?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// Distinct λ values of some special points (mirror-image folds share λ).
fn distinct_lambdas<'a>(pts: impl Iterator<Item = &'a SpecialPoint>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for p in pts {
        if !out
            .iter()
            .any(|&l| (l - p.lambda).abs() <= 1e-9 * l.abs().max(1.0))
        {
            out.push(p.lambda);
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

/// The figure: φ* against λ.
pub fn figure(d: &BifurcationDiagram, title: &str) -> Figure {
    let par = d.parameter;
    let sym = par.symbol();
    let mut panel = Panel::new()
        .title(title)
        .x_label(axis_label(par))
        .y_label("φ^* [rad]")
        .x_range(d.lambda_range.0, d.lambda_range.1)
        .legend(LegendPos::Outside)
        .grid(true);
    // every branch in black so the legend's line samples match; stable runs first so the
    // legend reads "stable, unstable"
    let (mut stable, mut unstable) = (Vec::new(), Vec::new());
    for b in &d.branches {
        // runs of equal stability; neighbouring runs share their boundary point
        let pts = &b.points;
        let mut start = 0;
        while start < pts.len() {
            let is_stable = pts[start].stability.is_stable();
            let mut end = start + 1;
            while end < pts.len() && pts[end].stability.is_stable() == is_stable {
                end += 1;
            }
            let run = &pts[start..=end.min(pts.len() - 1)];
            let line = Line::new(
                run.iter().map(|p| p.lambda).collect::<Vec<_>>(),
                run.iter().map(|p| p.phi).collect::<Vec<_>>(),
            )
            .color(Color::BLACK)
            .width(3.0);
            if is_stable {
                stable.push(line);
            } else {
                unstable.push(line.dash(Dash::Dashed));
            }
            start = end;
        }
    }
    for (lines, label) in [(stable, "stable"), (unstable, "unstable")] {
        for (i, l) in lines.into_iter().enumerate() {
            panel = panel.line(if i == 0 { l.label(label) } else { l });
        }
    }
    if !d.folds.is_empty() {
        let ls: Vec<String> = distinct_lambdas(d.folds.iter())
            .iter()
            .map(|l| format!("{l:.6}"))
            .collect();
        panel = panel.scatter(
            Scatter::new(
                d.folds
                    .iter()
                    .map(|f| (f.lambda, f.phi))
                    .collect::<Vec<_>>(),
            )
            .marker(Marker::Diamond)
            .size(9.0)
            .color(Color::VERMILLION)
            .label(format!("fold: {sym} = {}", ls.join(", "))),
        );
    }
    for p in &d.pitchforks {
        let sub = match p.subcritical {
            Some(true) => " (subcritical)",
            Some(false) => " (supercritical)",
            None => "",
        };
        panel = panel.scatter(
            Scatter::new(vec![(p.lambda, p.phi)])
                .marker(Marker::Square)
                .size(9.0)
                .color(Color::GREEN)
                .label(format!("pitchfork: {sym} = {:.6}{sub}", p.lambda)),
        );
    }
    Figure::single(panel).size(1500, 700)
}

/// The JSON summary.
pub fn to_json(d: &BifurcationDiagram, case: Option<&str>, files: &[PathBuf]) -> Result<Value> {
    let branches: Vec<Value> = d
        .branches
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let lmin = b
                .points
                .iter()
                .map(|p| p.lambda)
                .fold(f64::INFINITY, f64::min);
            let lmax = b
                .points
                .iter()
                .map(|p| p.lambda)
                .fold(f64::NEG_INFINITY, f64::max);
            let pmin = b.points.iter().map(|p| p.phi).fold(f64::INFINITY, f64::min);
            let pmax = b
                .points
                .iter()
                .map(|p| p.phi)
                .fold(f64::NEG_INFINITY, f64::max);
            let stable = b.points.iter().filter(|p| p.stability.is_stable()).count();
            json!({
                "index": i,
                "kind": branch_kind_name(b.kind),
                "points": b.points.len(),
                "stable_points": stable,
                "lambda_min": json_num(lmin),
                "lambda_max": json_num(lmax),
                "phi_min": json_num(pmin),
                "phi_max": json_num(pmax),
                "start": b.start,
                "end": b.end,
                "start_text": stop_words(&b.start),
                "end_text": stop_words(&b.end),
            })
        })
        .collect();
    Ok(json!({
        "command": "bifurcation",
        "case": case,
        "parameter": d.parameter.key(),
        "range": [json_num(d.lambda_range.0), json_num(d.lambda_range.1)],
        "pitchforks": serde_json::to_value(&d.pitchforks)?,
        "folds": serde_json::to_value(&d.folds)?,
        "branches": branches,
        "files": files
            .iter()
            .map(|p| p.file_name().map(|n| n.to_string_lossy().to_string()))
            .collect::<Vec<_>>(),
    }))
}

/// Write the CSVs and the figure; returns the files.
pub fn write_outputs(d: &BifurcationDiagram, dir: &Path, title: &str) -> Result<Vec<PathBuf>> {
    let dir = prepare_dir(dir)?;
    let mut files = Vec::new();
    let c = dir.join("bifurcation.csv");
    write_file(&c, &branches_csv(d)?)?;
    files.push(c);
    let s = dir.join("special_points.csv");
    write_file(&s, &special_csv(d)?)?;
    files.push(s);
    files.extend(
        save(
            &for_display(&figure(d, title)),
            dir.join("bifurcation"),
            Format::Both,
        )
        .context("figure")?,
    );
    Ok(files)
}

/// The figure title: the continuation parameter, the case and the fixed parameters.
pub fn title(par: ContinuationParameter, p: &Params, case: Option<&str>) -> String {
    let g = Groups::new(p);
    let fixed = match par {
        ContinuationParameter::V => format!("s_t = {} N m", p.s_t),
        ContinuationParameter::SpringStiffness => format!("V = {} m/s", p.V),
        ContinuationParameter::ZetaV => match g.zeta_g {
            Some(zg) => format!("ζ_g = {zg:.4}"),
            None => format!("s_t = {} N m", p.s_t),
        },
        _ => format!("s_t = {} N m, V = {} m/s", p.s_t, p.V),
    };
    let case = case.map_or(String::new(), |c| format!("case {c}, "));
    format!(
        "Equilibria of (2.2.9) against {}: {case}{fixed}, θ_h = {:.4}, a = {} m",
        par.symbol(),
        g.theta_h,
        p.a
    )
}
