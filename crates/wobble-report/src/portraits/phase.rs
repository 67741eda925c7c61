//! Phase portraits of the constant-speed model (2.2.9a–b) in the φ–σ plane,
//! φ ∈ [−π/2, π/2]: Fig 2.8 (a = 0: level curves of c₂ (2.2.18), centres, saddles and their
//! separatrices) and Figs B.1, B.2 (a ≠ 0: foci, trajectories from a grid of starts, the
//! saddles' separatrices).

use super::common::{cell, equilibrium_markers, trajectory, unzip, Planar, Stops, Table};
use anyhow::Result;
use std::f64::consts::FRAC_PI_2;
use wobble::energy::conserved_c2;
use wobble::nonlinear::{
    constant_speed_equilibria, separatrix_seeds, ConstantSpeedEquilibrium, EquilibriumType,
    Stability,
};
use wobble::{Groups, Params};
use wobble_plot::{contour_lines, Color, Grid, LegendPos, Line, Panel};

/// Light grey of the c₂ level curves.
const LEVEL: Color = Color::hex(0x8a8a8a);
/// Blue of the trajectories from the grid of starts.
const TRAJ: Color = Color::hex(0x3b7dbf);
/// Red of the separatrices.
const SEPARATRIX: Color = Color::hex(0xC0392B);

/// One drawn curve: (kind, id, points (φ, σ)); kind is `separatrix`, `level` or
/// `trajectory`.
pub type Curve = (&'static str, String, Vec<(f64, f64)>);

/// What a phase-portrait panel was drawn from.
#[derive(Debug, Clone)]
pub struct PhaseData {
    /// The equilibria, ascending in φ.
    pub equilibria: Vec<ConstantSpeedEquilibrium>,
    /// Half-height of the σ window [rad/s].
    pub sigma_max: f64,
    /// Every curve drawn: (kind, id, points (φ, σ)); kind is `separatrix`, `level` or
    /// `trajectory`.
    pub curves: Vec<Curve>,
}

impl PhaseData {
    /// Append the curves to a CSV with columns panel, kind, id, phi, sigma.
    pub fn curves_csv(&self, panel: &str, t: &mut Table) {
        for (kind, id, pts) in &self.curves {
            for &(phi, sigma) in pts {
                t.push(vec![
                    panel.into(),
                    (*kind).into(),
                    id.clone().into(),
                    cell(phi),
                    cell(sigma),
                ]);
            }
        }
    }

    /// Append the equilibria to a CSV with columns panel, phi, type, stability,
    /// eig1_re, eig1_im, eig2_re, eig2_im.
    pub fn equilibria_csv(&self, panel: &str, t: &mut Table) {
        for e in &self.equilibria {
            let mut row = vec![
                panel.into(),
                cell(e.phi),
                e.kind.name().into(),
                format!("{:?}", e.stability).to_lowercase().into(),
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
    /// Starts on each of the top and bottom edges of the window (a ≠ 0).
    pub starts: usize,
}

impl PhaseResolution {
    /// The resolution for `n` nodes per axis of the c₂ grid.
    pub fn from_n(n: usize) -> Self {
        Self {
            grid: n.clamp(40, 2000),
            starts: (n / 40).clamp(4, 10),
        }
    }
}

/// The φ–σ phase portrait of the constant-speed model at `p` (any θ_h, spring law, a).
///
/// - σ window: ±1.1 √(2 (max U − min U)) with U(φ) = c₂(0, φ) on [−π/2, π/2], so every
///   closed orbit inside the strip fits;
/// - a = 0: level curves of c₂ (2.2.18) at U_min + s²/2 for s evenly spaced up to the window
///   (arrowheads show the direction of the flow);
/// - a ≠ 0: trajectories through starts on the top and bottom edges of the window (forward
///   and backward for about one period), and one spiral into or out of each focus, with
///   arrowheads;
/// - separatrices: from each saddle displaced by 10⁻⁶ along both eigenvectors, forward
///   (unstable manifold) or backward (stable manifold) in time until the edge |φ| = π/2, the
///   edge of the window, or arrival at another equilibrium.
pub fn phase_panel(
    p: &Params,
    res: PhaseResolution,
    legend: Option<&[EquilibriumType]>,
) -> Result<(Panel, PhaseData)> {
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
        .legend(if legend.is_some() {
            LegendPos::BottomRight
        } else {
            LegendPos::None
        });
    let mut curves: Vec<Curve> = Vec::new();
    // the time scale of the small oscillations, for how long to integrate
    let w_origin = eqs
        .iter()
        .find(|e| e.phi == 0.0)
        .and_then(|e| e.eigenvalues.first().map(|z| z.norm()))
        .unwrap_or(1.0)
        .max(0.3);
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
        for k in 1..=nl {
            let s = sm * k as f64 / nl as f64;
            let level = umin + 0.5 * s * s;
            for (m, pts) in contour_lines(&grid, level).into_iter().enumerate() {
                let pts = orient(pts);
                let (x, y) = unzip(&pts);
                panel = panel.line(Line::new(x, y).color(LEVEL).width(1.6).arrows(2));
                curves.push(("level", format!("c2={level:.6e}#{m}"), pts));
            }
        }
    } else {
        // (1) the flow across the window: curves through starts on its top and bottom
        // edges, integrated forward and backward for about one period of the origin
        let period = std::f64::consts::TAU / w_origin;
        let t_cap = (1.2 * period).clamp(0.5, 20.0);
        for s0 in [0.97 * sm, -0.97 * sm] {
            for i in 0..res.starts {
                let phi0 = -FRAC_PI_2 + std::f64::consts::PI * (i as f64 + 0.5) / res.starts as f64;
                let fwd = trajectory(&sys, [s0, phi0], t_cap, &stops);
                let mut pts = trajectory(&sys, [s0, phi0], -t_cap, &stops);
                pts.reverse();
                pts.pop();
                pts.extend(fwd);
                if pts.len() < 2 {
                    continue;
                }
                let (x, y) = unzip(&pts);
                panel = panel.line(Line::new(x, y).color(TRAJ).width(1.6).arrows(2));
                curves.push(("trajectory", format!("through({phi0:.4},{s0:.4})"), pts));
            }
        }
        // (2) one spiral through each focus or node: from a start halfway to its nearest
        // neighbour (another equilibrium or the edge), forward and backward, so it shows
        // both where the spiral comes from and where it goes
        for e in eqs.iter().filter(|e| {
            matches!(
                e.kind,
                EquilibriumType::StableFocus
                    | EquilibriumType::UnstableFocus
                    | EquilibriumType::StableNode
                    | EquilibriumType::UnstableNode
            )
        }) {
            let w = e.eigenvalues.iter().map(|z| z.im.abs()).fold(0.0, f64::max);
            // long enough for the amplitude to change fourfold (at least a period); a
            // weakly damped focus gets one period each way instead of a solid ring
            let decay = e.eigenvalues.first().map_or(0.0, |z| z.re.abs());
            let t = if w > 0.0 {
                let period = std::f64::consts::TAU / w;
                let t4 = 4f64.ln() / decay.max(1e-12);
                if t4 > 8.0 * period {
                    // nearly closed loops: one turn each way shows the orbit without a blot
                    period
                } else {
                    t4.max(period).min(60.0)
                }
            } else {
                20.0
            };
            let gap = eqs
                .iter()
                .filter(|o| o.phi != e.phi)
                .map(|o| (o.phi - e.phi).abs())
                .chain([FRAC_PI_2 - e.phi.abs()])
                .fold(f64::INFINITY, f64::min);
            let toward = if e.phi > 0.0 { -1.0 } else { 1.0 };
            let start = [0.0, e.phi + toward * 0.5 * gap];
            let fwd = trajectory(&sys, start, t, &stops);
            let mut pts = trajectory(&sys, start, -t, &stops);
            pts.reverse();
            pts.pop();
            pts.extend(fwd);
            if pts.len() < 2 {
                continue;
            }
            let (x, y) = unzip(&pts);
            panel = panel.line(Line::new(x, y).color(TRAJ).width(1.6).arrows(4));
            curves.push(("trajectory", format!("spiral at φ*={:.6}", e.phi), pts));
        }
    }
    // separatrices
    let seeds = separatrix_seeds(&eqs, 1e-6)?;
    let t_sep = (40.0 * std::f64::consts::TAU / w0).clamp(5.0, 200.0);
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
        panel = panel.line(Line::new(x, y).color(SEPARATRIX).width(2.6).arrows(1));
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
    for sc in equilibrium_markers(&eqs, false) {
        panel = panel.scatter(sc);
    }
    if let Some(kinds) = legend {
        // a legend for the whole figure: empty series carry the entries
        let own: Vec<EquilibriumType> = eqs.iter().map(|e| e.kind).collect();
        let kinds = if kinds.is_empty() { &own[..] } else { kinds };
        let curve = if hamiltonian {
            Line::new(Vec::new(), Vec::new())
                .color(LEVEL)
                .width(1.6)
                .label("level curve of c_2 (2.2.18)")
        } else {
            Line::new(Vec::new(), Vec::new())
                .color(TRAJ)
                .width(1.6)
                .label("trajectory")
        };
        panel = panel.line(curve);
        if kinds.contains(&EquilibriumType::Saddle) {
            panel = panel.line(
                Line::new(Vec::new(), Vec::new())
                    .color(SEPARATRIX)
                    .width(2.6)
                    .label("separatrix"),
            );
        }
        let mut seen: Vec<EquilibriumType> = Vec::new();
        for &k in kinds {
            if seen.contains(&k) {
                continue;
            }
            seen.push(k);
            let mut sc = equilibrium_markers(
                &[ConstantSpeedEquilibrium {
                    phi: f64::NAN,
                    multiplicity: 1,
                    kind: k,
                    stability: Stability::Undetermined,
                    jacobian: [[0.0; 2]; 2],
                    eigenvalues: Vec::new(),
                }],
                true,
            );
            for s in sc.iter_mut() {
                s.points.clear();
            }
            for s in sc {
                panel = panel.scatter(s);
            }
        }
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
