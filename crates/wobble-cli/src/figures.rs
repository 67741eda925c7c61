//! Figure builders shared by `simulate` and `reproduce`: the thesis's simulation panels
//! (Appendices A, C, D, E) from the samples of a run.

use wobble::simulate::Samples;
use wobble::ModelKind;
use wobble_plot::{Color, Figure, Line, Panel, RefLine};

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
