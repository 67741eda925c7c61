//! Phase portraits of the constant-speed model (2.2.9a–b) in the φ–σ plane,
//! φ ∈ [−π/2, π/2]: Fig 2.8 (a = 0: level curves of c₂ (2.2.18), centres, saddles and their
//! separatrices) and Figs B.1, B.2 (a ≠ 0: foci, trajectories from a grid of starts, the
//! saddles' separatrices).

use super::common::{cell, equilibrium_markers, trajectory, unzip, CsvTable, Planar, Stops};
use anyhow::Result;
use std::f64::consts::FRAC_PI_2;
use wobble::energy::conserved_c2;
use wobble::nonlinear::{
    constant_speed_equilibria, separatrix_seeds, ConstantSpeedEquilibrium, EquilibriumType,
};
use wobble::{Groups, Params};
use wobble_plot::{contour_lines, Color, Grid, LegendPos, Line, Panel};

/// Light grey of the c₂ level curves.
const LEVEL: Color = Color::hex(0x8a8a8a);
/// Blue of the trajectories from the grid of starts.
const TRAJ: Color = Color::hex(0x3b7dbf);
/// Red of the separatrices.
const SEPARATRIX: Color = Color::hex(0xC0392B);

/// What a phase-portrait panel was drawn from.
#[derive(Debug, Clone)]
pub struct PhaseData {
    /// The equilibria, ascending in φ.
    pub equilibria: Vec<ConstantSpeedEquilibrium>,
    /// Half-height of the σ window [rad/s].
    pub sigma_max: f64,
    /// Every curve drawn: (kind, id, points (φ, σ)); kind is `separatrix`, `level` or
    /// `trajectory`.
    pub curves: Vec<(&'static str, String, Vec<(f64, f64)>)>,
}

impl PhaseData {
    /// Append the curves to a CSV with columns panel, kind, id, phi, sigma.
    pub fn curves_csv(&self, panel: &str, t: &mut CsvTable) {
        for (kind, id, pts) in &self.curves {
            for &(phi, sigma) in pts {
                t.push(vec![
                    panel.into(),
                    (*kind).into(),
                    id.clone(),
                    cell(phi),
                    cell(sigma),
                ]);
            }
        }
    }

    /// Append the equilibria to a CSV with columns panel, phi, type, stability,
    /// eig1_re, eig1_im, eig2_re, eig2_im.
    pub fn equilibria_csv(&self, panel: &str, t: &mut CsvTable) {
        for e in &self.equilibria {
            let mut row = vec![
                panel.into(),
                cell(e.phi),
                e.kind.name().into(),
                format!("{:?}", e.stability).to_lowercase(),
            ];
            for z in &e.eigenvalues {
                row.push(cell(z.re));
                row.push(cell(z.im));
            }
            t.push(row);
        }
    }
}

/// Orient a level curve so that it is travelled as the flow goes (φ̇ = σ: rightwards in
/// the upper half-plane), so its arrowheads show the direction of motion.
fn orient(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if pts.len() < 3 {
        return pts;
    }
    let k = (0..pts.len())
        .max_by(|&a, &b| pts[a].1.abs().total_cmp(&pts[b].1.abs()))
        .unwrap_or(0);
    let (a, b) = (k.saturating_sub(1), (k + 1).min(pts.len() - 1));
    if pts[k].1 * (pts[b].0 - pts[a].0) < 0.0 {
        pts.reverse();
    }
    pts
}

/// Resolution of a phase panel.
#[derive(Debug, Clone, Copy)]
pub struct PhaseResolution {
    /// Nodes per axis of the c₂ grid (a = 0).
    pub grid: usize,
    /// Starts per row of the trajectory grid (a ≠ 0); 2/3 as many rows.
    pub starts: usize,
}

impl PhaseResolution {
    pub fn from_n(n: usize) -> Self {
        Self {
            grid: n.clamp(40, 2000),
            starts: (n / 25).clamp(4, 12),
        }
    }
}

/// The φ–σ phase portrait of the constant-speed model at `p` (any θ_h, spring law, a).
///
/// - σ window: ±1.1 √(2 (max U − min U)) with U(φ) = c₂(0, φ) on [−π/2, π/2], so every
///   closed orbit inside the strip fits;
/// - a = 0: level curves of c₂ (2.2.18) at U_min + s²/2 for s evenly spaced up to the window
///   (arrowheads show the direction of the flow);
/// - a ≠ 0: trajectories forward in time from a grid of starts, with arrowheads;
/// - separatrices: from each saddle displaced by 10⁻⁶ along both eigenvectors, forward
///   (unstable manifold) or backward (stable manifold) in time until the edge |φ| = π/2, the
///   edge of the window, or arrival at another equilibrium.
pub fn phase_panel(p: &Params, res: PhaseResolution, legend: bool) -> Result<(Panel, PhaseData)> {
    let eqs = constant_speed_equilibria(p)?;
    let g = Groups::new(p);
    let hamiltonian = g.alpha_V * g.theta_a == 0.0;
    let n_u = 2001;
    let us: Vec<f64> = (0..n_u)
        .map(|i| {
            conserved_c2(
                p,
                0.0,
                -FRAC_PI_2 + std::f64::consts::PI * i as f64 / (n_u - 1) as f64,
            )
        })
        .collect();
    let umin = us.iter().copied().fold(f64::INFINITY, f64::min);
    let umax = us.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut sm = 1.1 * (2.0 * (umax - umin)).sqrt();
    if !(sm.is_finite() && sm > 1e-9) {
        sm = 1.0;
    }
    // a nice round window edge
    let sm = nice_ceil(sm);
    let sys = Planar::new(p);
    let targets: Vec<f64> = eqs.iter().map(|e| e.phi).collect();
    let stops = Stops {
        sigma_max: 1.02 * sm,
        sigma_scale: sm,
        targets: &targets,
        radius: 0.015,
    };
    let mut panel = Panel::new()
        .x_label("φ (rad)")
        .y_label("σ (rad/s)")
        .x_range(-FRAC_PI_2, FRAC_PI_2)
        .y_range(-sm, sm)
        .grid(false)
        .legend(if legend {
            LegendPos::BottomRight
        } else {
            LegendPos::None
        });
    let mut curves: Vec<(&'static str, String, Vec<(f64, f64)>)> = Vec::new();
    // the time scale of the small oscillations, for how long to integrate
    let w0 = eqs
        .iter()
        .flat_map(|e| e.eigenvalues.iter().map(|z| z.norm()))
        .fold(0.0f64, f64::max)
        .max(0.5);
    if hamiltonian {
        let n = res.grid;
        let grid = Grid::from_fn((-FRAC_PI_2, FRAC_PI_2), (-sm, sm), n, n, |phi, s| {
            conserved_c2(p, s, phi)
        });
        let nl = 9;
        let mut first = true;
        for k in 1..=nl {
            let s = sm * k as f64 / nl as f64;
            let level = umin + 0.5 * s * s;
            for (m, pts) in contour_lines(&grid, level).into_iter().enumerate() {
                let pts = orient(pts);
                let (x, y) = unzip(&pts);
                let mut l = Line::new(x, y).color(LEVEL).width(1.6).arrows(2);
                if first && legend {
                    l = l.label("level curve of c_2 (2.2.18)");
                    first = false;
                }
                panel = panel.line(l);
                curves.push(("level", format!("c2={level:.6e}#{m}"), pts));
            }
        }
    } else {
        let (nx, ny) = (res.starts, (2 * res.starts / 3).max(3));
        let t_end = 6.0 * std::f64::consts::TAU / w0.max(1e-3);
        let t_end = t_end.clamp(2.0, 60.0);
        let mut first = true;
        for j in 0..ny {
            for i in 0..nx {
                let phi0 = -FRAC_PI_2 + std::f64::consts::PI * (i as f64 + 0.5) / nx as f64;
                let s0 = sm * (-1.0 + 2.0 * (j as f64 + 0.5) / ny as f64) * 0.9;
                let pts = trajectory(&sys, [s0, phi0], t_end, &stops);
                if pts.len() < 2 {
                    continue;
                }
                let (x, y) = unzip(&pts);
                let mut l = Line::new(x, y).color(TRAJ).width(1.6).arrows(2);
                if first && legend {
                    l = l.label("trajectory (forward in time)");
                    first = false;
                }
                panel = panel.line(l);
                curves.push(("trajectory", format!("start({phi0:.4},{s0:.4})"), pts));
            }
        }
    }
    // separatrices
    let seeds = separatrix_seeds(&eqs, 1e-6)?;
    let t_sep = (40.0 * std::f64::consts::TAU / w0).clamp(5.0, 200.0);
    let mut first = true;
    for (k, s) in seeds.iter().enumerate() {
        let dir = if s.eigenvalue > 0.0 { t_sep } else { -t_sep };
        let mut pts = trajectory(&sys, s.start, dir, &stops);
        if pts.len() < 2 {
            continue;
        }
        // start the drawn curve at the saddle itself
        pts.insert(0, (s.saddle_phi, 0.0));
        if dir < 0.0 {
            // a stable manifold is travelled towards the saddle
            pts.reverse();
        }
        let (x, y) = unzip(&pts);
        let mut l = Line::new(x, y).color(SEPARATRIX).width(2.6).arrows(1);
        if first && legend {
            l = l.label("separatrix");
            first = false;
        }
        panel = panel.line(l);
        let which = if s.eigenvalue > 0.0 {
            "unstable"
        } else {
            "stable"
        };
        curves.push((
            "separatrix",
            format!("saddle φ*={:.6} {which} #{k}", s.saddle_phi),
            pts,
        ));
    }
    for sc in equilibrium_markers(&eqs, legend) {
        panel = panel.scatter(sc);
    }
    Ok((
        panel,
        PhaseData {
            equilibria: eqs
                .into_iter()
                .filter(|e| e.kind != EquilibriumType::Singular)
                .collect(),
            sigma_max: sm,
            curves,
        },
    ))
}

/// The smallest of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k that is ≥ x.
fn nice_ceil(x: f64) -> f64 {
    let e = 10f64.powf(x.log10().floor());
    for m in [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * e >= x * (1.0 - 1e-12) {
            return m * e;
        }
    }
    10.0 * e
}
