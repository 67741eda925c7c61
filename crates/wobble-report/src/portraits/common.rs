//! Types and helpers shared by the portrait builders: the output record, the comparison
//! with the thesis, the representative parameter points, equilibrium markers, trajectories
//! of the planar constant-speed model and CSV tables with text columns.

pub use crate::compare::{Comparison, Table, Val};
use crate::output::write_file;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
pub use wobble::nonlinear::{trajectory, Planar, Stops};
use wobble::nonlinear::{ConstantSpeedEquilibrium, Domain, EquilibriumType};
use wobble::Params;
use wobble_plot::{save, Color, Figure, Format, Marker, Scatter};

/// Everything a portrait builder wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct PortraitOutput {
    /// File stem of the figure (`fig2.8`).
    pub name: String,
    /// Caption: what is shown and at which parameters.
    pub caption: String,
    /// The PNG files, relative to the output folder.
    pub files: Vec<PathBuf>,
    /// The SVG files, relative to the output folder.
    pub svg: Vec<PathBuf>,
    /// The CSV files (the data behind the figure), relative to the output folder.
    pub csv: Vec<PathBuf>,
    /// Comparisons with the thesis (Table 2.2 for Figs 2.7 and 2.8).
    pub compared: Vec<Comparison>,
}

impl PortraitOutput {
    pub(crate) fn new(name: &str, caption: String) -> Self {
        Self {
            name: name.into(),
            caption,
            files: Vec::new(),
            svg: Vec::new(),
            csv: Vec::new(),
            compared: Vec::new(),
        }
    }

    /// Save `fig` as `DIR/STEM.svg` and `DIR/STEM.png` (atomically).
    pub(crate) fn save_figure(&mut self, dir: &Path, stem: &str, fig: &Figure) -> Result<()> {
        let written = save(
            &crate::output::for_display(fig),
            dir.join(stem),
            Format::Both,
        )
        .with_context(|| format!("cannot draw {stem}"))?;
        for p in written {
            let rel = p.strip_prefix(dir).map(Path::to_path_buf).unwrap_or(p);
            if rel.extension().is_some_and(|e| e == "png") {
                self.files.push(rel);
            } else {
                self.svg.push(rel);
            }
        }
        Ok(())
    }

    /// Write a CSV table as `DIR/NAME` (atomically).
    pub(crate) fn save_csv(&mut self, dir: &Path, name: &str, table: &Table) -> Result<()> {
        write_file(&dir.join(name), &table.csv()?)?;
        self.csv.push(PathBuf::from(name));
        Ok(())
    }

    /// Every file written, relative to the output folder.
    pub fn all_files(&self) -> Vec<PathBuf> {
        self.svg
            .iter()
            .chain(&self.files)
            .chain(&self.csv)
            .cloned()
            .collect()
    }
}

/// A number as a table cell.
pub fn cell(x: f64) -> Val {
    Val::Num(x)
}

/// A representative point of one domain of Fig 2.7 / Table 2.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Representative {
    /// The domain it stands for.
    pub domain: Domain,
    /// ζ_g = m g h/s_t.
    pub zeta_g: f64,
    /// ζ_V = m V²/s_t.
    pub zeta_v: f64,
}

/// One point per domain, well inside it (read off our Fig 2.7; the thesis does not print
/// the parameters of Fig 2.8). Chosen so that every equilibrium lies clearly inside
/// |φ| < π/2 and apart from its neighbours.
pub const REPRESENTATIVES: [Representative; 5] = [
    Representative {
        domain: Domain::I,
        zeta_g: 0.5,
        zeta_v: 0.02,
    },
    Representative {
        domain: Domain::II,
        zeta_g: 1.6,
        zeta_v: 0.05,
    },
    Representative {
        domain: Domain::III,
        zeta_g: 2.6,
        zeta_v: 0.1,
    },
    Representative {
        domain: Domain::IV,
        zeta_g: 2.6,
        zeta_v: 0.6,
    },
    Representative {
        domain: Domain::V,
        zeta_g: 1.0,
        zeta_v: 0.3,
    },
];

/// Table 2.1 board with θ_h = 4 exactly (l = h tan κ / 4, the simplification of (2.2.24))
/// at the energy ratios (ζ_g, ζ_V) (s_t = m g h/ζ_g, V = √(ζ_V s_t/m)) and eccentricity `a`.
pub fn params_at(zeta_g: f64, zeta_v: f64, a: f64) -> Params {
    let mut p = Params::default();
    p.l = p.h * p.tan_kappa() / 4.0;
    p.s_t = p.m * p.g * p.h / zeta_g;
    p.V = (zeta_v * p.s_t / p.m).sqrt();
    p.a = a;
    p
}

/// Marker of an equilibrium type: filled = stable (centre, stable focus/node), open =
/// unstable focus/node, cross = saddle, diamond = degenerate.
pub fn marker_of(kind: EquilibriumType) -> Marker {
    match kind {
        EquilibriumType::Centre | EquilibriumType::StableFocus | EquilibriumType::StableNode => {
            Marker::FilledCircle
        }
        EquilibriumType::UnstableFocus | EquilibriumType::UnstableNode => Marker::OpenCircle,
        EquilibriumType::Saddle => Marker::Cross,
        EquilibriumType::Degenerate | EquilibriumType::Singular => Marker::Diamond,
    }
}

/// Legend word of an equilibrium type.
pub fn type_words(kind: EquilibriumType) -> &'static str {
    match kind {
        EquilibriumType::Centre => "centre",
        EquilibriumType::Saddle => "saddle",
        EquilibriumType::StableFocus => "stable focus",
        EquilibriumType::UnstableFocus => "unstable focus",
        EquilibriumType::StableNode => "stable node",
        EquilibriumType::UnstableNode => "unstable node",
        EquilibriumType::Degenerate => "degenerate",
        EquilibriumType::Singular => "singular",
    }
}

/// Scatter layers of the equilibria in the φ–σ plane, one per type (labelled when
/// `legend`).
pub fn equilibrium_markers(eqs: &[ConstantSpeedEquilibrium], legend: bool) -> Vec<Scatter> {
    let mut kinds: Vec<EquilibriumType> = Vec::new();
    for e in eqs {
        if !kinds.contains(&e.kind) {
            kinds.push(e.kind);
        }
    }
    kinds
        .into_iter()
        .map(|k| {
            let pts: Vec<(f64, f64)> = eqs
                .iter()
                .filter(|e| e.kind == k)
                .map(|e| (e.phi, 0.0))
                .collect();
            let color = Color::BLACK;
            let size = if k == EquilibriumType::Saddle {
                12.0
            } else {
                9.0
            };
            let s = Scatter::new(pts)
                .marker(marker_of(k))
                .color(color)
                .size(size);
            if legend {
                s.label(type_words(k))
            } else {
                s
            }
        })
        .collect()
}

/// Split a polyline into x and y vectors.
pub fn unzip(pts: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    (
        pts.iter().map(|p| p.0).collect(),
        pts.iter().map(|p| p.1).collect(),
    )
}
