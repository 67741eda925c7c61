//! Fig 2.6: the graphical solution of (2.2.24): f(φ) = sinh φ (2.2.27) against
//! g(φ) = ζ_g sin φ + ζ_V q(φ) (2.2.26), crossings marked.

use super::common::{cell, marker_of, Table};
use anyhow::Result;
use wobble::nonlinear::{graphical_solution, Balance, GraphicalSolution};
use wobble::SpringLaw;
use wobble_plot::{Color, LegendPos, Line, Panel, RefLine, Scatter};

/// The panel of f and g at (ζ_g, ζ_V, θ_h), with the crossings marked by the type they have
/// for a = 0 (filled: centre, cross: saddle) with the values of φ* in the legend.
pub fn graphical_panel(
    zeta_g: f64,
    zeta_v: f64,
    theta_h: f64,
    spring: SpringLaw,
    n: usize,
) -> Result<(Panel, GraphicalSolution)> {
    let gs = graphical_solution(zeta_g, zeta_v, theta_h, spring, n.max(200))?;
    let bal = Balance::from_zeta(zeta_g, zeta_v, theta_h, spring)?;
    let f_label = match spring {
        SpringLaw::Sinh => "f(φ) = sinh φ (2.2.27)",
        SpringLaw::Linear => "f(φ) = φ (linear spring)",
        _ => "f(φ) = S(φ)/s_t",
    };
    let g_label = if (theta_h - 4.0).abs() < 1e-12 {
        "g(φ) = ζ_g sin φ + 2ζ_V (sin 2φ − sin 4φ) (2.2.26)".to_string()
    } else {
        format!(
            "g(φ) = ζ_g sin φ + ½ζ_V θ_h sin 2φ (θ_h sin^2φ − 1), θ_h = {}",
            wobble::fmt::fixed(theta_h, 4)
        )
    };
    let mut panel = Panel::new()
        .x_label("φ (rad)")
        .y_label("f, g")
        .x_range(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2)
        .legend(LegendPos::TopLeft)
        .ref_line(RefLine::horizontal(0.0).color(Color::GREY).width(1.2))
        .ref_line(RefLine::vertical(0.0).color(Color::GREY).width(1.2))
        .line(
            Line::new(gs.phi.clone(), gs.f.clone())
                .color(Color::hex(0xC0392B))
                .width(3.0)
                .label(f_label),
        )
        .line(
            Line::new(gs.phi.clone(), gs.g.clone())
                .color(Color::BLUE)
                .width(3.0)
                .label(g_label),
        );
    // classify each crossing for a = 0: F′ = g′ − f′ < 0 centre, > 0 saddle
    let mut kinds: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for &c in &gs.crossings {
        let dfp = if c == 0.0 {
            bal.slope_at_origin()
        } else {
            bal.df(c)
        };
        let saddle = dfp > 0.0;
        let y = spring.torque(c);
        match kinds.iter_mut().find(|k| k.0 == saddle) {
            Some(k) => k.1.push((c, y)),
            None => kinds.push((saddle, vec![(c, y)])),
        }
    }
    for (saddle, pts) in kinds {
        let kind = if saddle {
            wobble::nonlinear::EquilibriumType::Saddle
        } else {
            wobble::nonlinear::EquilibriumType::Centre
        };
        panel = panel.scatter(
            Scatter::new(pts.clone())
                .marker(marker_of(kind))
                .color(Color::BLACK)
                .size(if saddle { 11.0 } else { 9.0 })
                .label(format!(
                    "{}: φ* = {}",
                    if saddle {
                        "crossing, saddle for a = 0"
                    } else {
                        "crossing, centre for a = 0"
                    },
                    symmetric_list(&pts)
                )),
        );
    }
    Ok((panel, gs))
}

/// f and g as a CSV (phi, f, g) and the crossings (phi).
pub fn csv(gs: &GraphicalSolution) -> (Table, Table) {
    let mut t = Table::new("", &["phi", "f", "g"]);
    for i in 0..gs.phi.len() {
        t.push(vec![cell(gs.phi[i]), cell(gs.f[i]), cell(gs.g[i])]);
    }
    let mut c = Table::new("", &["phi_star"]);
    for &x in &gs.crossings {
        c.push(vec![cell(x)]);
    }
    (t, c)
}

/// The crossings as `0, ±0.554, ±1.326` (the set is symmetric: F is odd).
fn symmetric_list(pts: &[(f64, f64)]) -> String {
    let mut out: Vec<String> = Vec::new();
    for &(x, _) in pts.iter().filter(|p| p.0 >= 0.0) {
        if x == 0.0 {
            out.push("0".into());
        } else if pts.iter().any(|q| (q.0 + x).abs() < 1e-12) {
            out.push(format!("±{x:.3}"));
        } else {
            out.push(format!("{x:.3}"));
        }
    }
    for &(x, _) in pts.iter().filter(|p| p.0 < 0.0) {
        if !pts.iter().any(|q| (q.0 + x).abs() < 1e-12) {
            out.push(format!("−{:.3}", -x));
        }
    }
    out.join(", ")
}
