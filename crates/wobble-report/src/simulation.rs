//! The outputs of a simulation, shared by `wobble simulate` and the report: the thesis's
//! simulation panels (Appendices A, C, D, E) from the samples of a run, `trajectory.csv`
//! and the JSON summary.

use crate::columnar::{f64_columns, Table, TableFormat};
use crate::output::{csv_bytes, for_display, prepare_dir};
use anyhow::{Context, Result};
use serde_json::Value;
use std::path::{Path, PathBuf};
use wobble::simulate::{Samples, Simulation};
use wobble::ModelKind;
use wobble_plot::{save, Color, Figure, Format, Line, Panel, RefLine};

/// One panel of the simulation figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimPanel {
    /// φ(t).
    Phi,
    /// ψ(t).
    Psi,
    /// The path of S in the X–Y plane.
    Path,
    /// M_c(t).
    Torque,
    /// The relative energy error (A.0.1).
    Energy,
}

impl SimPanel {
    /// File stem.
    pub fn stem(self) -> &'static str {
        match self {
            SimPanel::Phi => "phi",
            SimPanel::Psi => "psi",
            SimPanel::Path => "path",
            SimPanel::Torque => "torque",
            SimPanel::Energy => "energy_error",
        }
    }
}

/// The panels the thesis shows for a model: (a) φ, (b) ψ, (c) the path, (d) the control
/// torque — or the energy error for the self-balancing boards, which have no control.
pub fn panels_for(kind: ModelKind) -> [SimPanel; 4] {
    match kind {
        ModelKind::SelfBalancing | ModelKind::ConstantSpeed => [
            SimPanel::Phi,
            SimPanel::Psi,
            SimPanel::Path,
            SimPanel::Energy,
        ],
        _ => [
            SimPanel::Phi,
            SimPanel::Psi,
            SimPanel::Path,
            SimPanel::Torque,
        ],
    }
}

/// Build one panel.
pub fn panel(s: &Samples, which: SimPanel) -> Panel {
    let blue = Color::BLUE;
    match which {
        SimPanel::Phi => Panel::new()
            .title("tilt of the skater")
            .x_label("t [s]")
            .y_label("φ [rad]")
            .line(Line::new(s.t.clone(), s.phi.clone()).color(blue).width(2.0))
            .ref_line(RefLine::horizontal(0.0)),
        SimPanel::Psi => Panel::new()
            .title("heading of the board")
            .x_label("t [s]")
            .y_label("ψ [rad]")
            .line(Line::new(s.t.clone(), s.psi.clone()).color(blue).width(2.0)),
        SimPanel::Path => Panel::new()
            .title("path of the board's point S")
            .x_label("X [m]")
            .y_label("Y [m]")
            .equal_aspect(true)
            .line(
                Line::new(s.x.clone(), s.y.clone())
                    .color(blue)
                    .width(2.0)
                    .arrows(3),
            ),
        SimPanel::Torque => Panel::new()
            .title("control torque")
            .x_label("t [s]")
            .y_label("M_c [N m]")
            .line(Line::new(s.t.clone(), s.m_c.clone()).color(blue).width(2.0))
            .ref_line(RefLine::horizontal(0.0)),
        SimPanel::Energy => {
            let e = s.energy_error.clone().unwrap_or_default();
            Panel::new()
                .title("energy error (A.0.1)")
                .x_label("t [s]")
                .y_label("E_{err} [1]")
                .line(Line::new(s.t.clone(), e).color(blue).width(2.0))
                .ref_line(RefLine::horizontal(0.0))
        }
    }
}

/// The 2×2 simulation figure of the thesis's appendices.
pub fn simulation_figure(s: &Samples, kind: ModelKind, title: &str) -> Figure {
    let mut fig = Figure::new(2, 2).title(title);
    for p in panels_for(kind) {
        fig = fig.panel(panel(s, p));
    }
    fig
}

/// The JSON summary of a run (built in the library, `wobble::report_json`, and shared
/// with `GET /api/simulate` of `wobble explore`).
pub fn summary(sim: &Simulation) -> Value {
    wobble::report_json::simulation_summary(sim)
}

/// Write trajectory.csv, the 2×2 figure and each panel into `dir`.
pub fn write_outputs(
    sim: &Simulation,
    samples: usize,
    dir: &Path,
    title: &str,
) -> Result<Vec<PathBuf>> {
    write_outputs_as(sim, samples, dir, title, TableFormat::Csv)
}

/// Write the trajectory (trajectory.csv or trajectory.parquet, same columns), the 2×2
/// figure and each panel into `dir`.
pub fn write_outputs_as(
    sim: &Simulation,
    samples: usize,
    dir: &Path,
    title: &str,
    format: TableFormat,
) -> Result<Vec<PathBuf>> {
    let dir = prepare_dir(dir)?;
    let s = sim.sample(samples)?;
    let mut header = vec!["t", "phi", "sigma", "psi", "X", "Y", "beta", "M_c"];
    let mut cols: Vec<&[f64]> = vec![&s.t, &s.phi, &s.sigma, &s.psi, &s.x, &s.y, &s.beta, &s.m_c];
    if let Some(r) = &s.rho {
        header.push("rho");
        cols.push(r);
    }
    if let Some(e) = &s.energy_error {
        header.push("energy_error");
        cols.push(e);
    }
    let mut written = Vec::new();
    let table = match format {
        TableFormat::Csv => Table::Csv(csv_bytes(&header, &cols)?),
        TableFormat::Parquet => Table::Parquet(f64_columns(&header, &cols)),
    };
    written.push(table.write(&dir, "trajectory")?);
    let fig = simulation_figure(&s, sim.kind, title);
    written
        .extend(save(&for_display(&fig), dir.join("simulation"), Format::Both).context("figure")?);
    for p in panels_for(sim.kind) {
        let f = Figure::single(panel(&s, p));
        written.extend(save(&for_display(&f), dir.join(p.stem()), Format::Both).context("figure")?);
    }
    Ok(written)
}
