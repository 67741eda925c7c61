//! The outputs of `wobble hopf`: the Hopf points with their first Lyapunov coefficient
//! (`hopf.csv`) and, over a plane, the map of sub-/supercritical Hopf points
//! (`criticality.csv`, `criticality.svg`/`.png`).

use crate::output::{csv_bytes, for_display, prepare_dir, write_file};
use anyhow::{Context, Result};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use wobble::orbits::{CriticalityMap, HopfNormalForm};
use wobble_plot::{save, Color, Figure, Format, LegendPos, Marker, Panel, Scatter};

/// One Hopf point's normal form as JSON (`lyapunov_coefficient`, `criticality`, …).
pub fn normal_form_json(h: &HopfNormalForm) -> Value {
    json!({
        "parameter": h.param.key(),
        "value": h.value,
        "omega": h.omega,
        "period": h.period,
        "crossing_speed": h.crossing_speed,
        "d_tilde": h.d_tilde,
        "c1": {"re": h.c1.0, "im": h.c1.1},
        "lyapunov_coefficient": h.lyapunov_coefficient,
        "criticality": crate::orbits::criticality_name(h.criticality),
        "kappa": h.kappa,
        "amplitude_law": format!(
            "max|φ| ≈ √(({} − {})/{:.6e}) rad",
            h.param.key(),
            h.value,
            h.kappa
        ),
        "null_residual": h.null_residual,
    })
}

/// Write `hopf.csv` (one row per Hopf point) into `dir`.
pub fn write_points(points: &[HopfNormalForm], dir: &Path) -> Result<Vec<PathBuf>> {
    let dir = prepare_dir(dir)?;
    let col = |f: &dyn Fn(&HopfNormalForm) -> f64| points.iter().map(f).collect::<Vec<f64>>();
    let key = points.first().map_or("value", |h| h.param.key());
    let p = dir.join("hopf.csv");
    write_file(
        &p,
        &csv_bytes(
            &[
                key,
                "omega",
                "crossing_speed",
                "lyapunov_coefficient",
                "c1_im",
                "kappa",
                "supercritical",
            ],
            &[
                &col(&|h| h.value),
                &col(&|h| h.omega),
                &col(&|h| h.crossing_speed),
                &col(&|h| h.lyapunov_coefficient),
                &col(&|h| h.c1.1),
                &col(&|h| h.kappa),
                &col(&|h| super_flag(h)),
            ],
        )?,
    )?;
    Ok(vec![p])
}

fn super_flag(h: &HopfNormalForm) -> f64 {
    match h.criticality {
        wobble::orbits::Criticality::Supercritical => 1.0,
        wobble::orbits::Criticality::Subcritical => 0.0,
        _ => f64::NAN,
    }
}

/// The map figure: Hopf points over (param, row), blue supercritical (soft loss of
/// stability), red subcritical (hard), the given point marked.
pub fn map_figure(m: &CriticalityMap, given: (f64, f64), title: &str) -> Figure {
    let (mut sup, mut sub) = (Vec::new(), Vec::new());
    for (x, y, h) in m.points() {
        match h.criticality {
            wobble::orbits::Criticality::Supercritical => sup.push((x, y)),
            wobble::orbits::Criticality::Subcritical => sub.push((x, y)),
            _ => {}
        }
    }
    let unit = |k: &str| wobble::params::param_info(k).map_or("", |p| p.unit);
    let sym =
        |k: &str| wobble::params::param_info(k).map_or(k.to_string(), |p| p.symbol.to_string());
    let xk = m.param.key();
    let yk = m.row_key.as_str();
    let mut panel = Panel::new()
        .title("Hopf points (stability boundary) by the sign of the first Lyapunov coefficient ℓ₁")
        .x_label(format!("{} [{}]", sym(xk), unit(xk)))
        .y_label(format!("{} [{}]", sym(yk), unit(yk)))
        .legend(LegendPos::Outside);
    panel = panel.scatter(
        Scatter::new(sup.clone())
            .color(Color::BLUE)
            .size(3.5)
            .label(format!(
                "supercritical, ℓ₁ < 0 (soft) — {} points",
                sup.len()
            )),
    );
    panel = panel.scatter(
        Scatter::new(sub.clone())
            .color(Color::VERMILLION)
            .size(3.5)
            .label(format!("subcritical, ℓ₁ > 0 (hard) — {} points", sub.len())),
    );
    panel = panel.scatter(
        Scatter::new(vec![given])
            .color(Color::BLACK)
            .marker(Marker::Cross)
            .size(9.0)
            .label(format!("given {xk} = {}, {yk} = {}", given.0, given.1)),
    );
    Figure::single(panel).title(title).size(1500, 900)
}

/// Write `criticality.csv` (row, value, ω, ℓ₁, supercritical) and the map figure (SVG and
/// PNG) into `dir`.
pub fn write_map(
    m: &CriticalityMap,
    given: (f64, f64),
    dir: &Path,
    title: &str,
) -> Result<Vec<PathBuf>> {
    let dir = prepare_dir(dir)?;
    let pts: Vec<_> = m.points().collect();
    let col =
        |f: &dyn Fn(&(f64, f64, &HopfNormalForm)) -> f64| pts.iter().map(f).collect::<Vec<f64>>();
    let p = dir.join("criticality.csv");
    write_file(
        &p,
        &csv_bytes(
            &[
                m.row_key.as_str(),
                m.param.key(),
                "omega",
                "crossing_speed",
                "lyapunov_coefficient",
                "supercritical",
            ],
            &[
                &col(&|t| t.1),
                &col(&|t| t.0),
                &col(&|t| t.2.omega),
                &col(&|t| t.2.crossing_speed),
                &col(&|t| t.2.lyapunov_coefficient),
                &col(&|t| super_flag(t.2)),
            ],
        )?,
    )?;
    let mut written = vec![p];
    let fig = map_figure(m, given, title);
    written
        .extend(save(&for_display(&fig), dir.join("criticality"), Format::Both).context("figure")?);
    Ok(written)
}
