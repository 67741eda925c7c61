//! Fig 2.7 (the (ζ_g, ζ_V) plane with the boundaries (2.2.28), (2.2.30), (2.2.31) and the
//! domains I–V) and the Table 2.2 comparison at the representative points.

use super::common::{cell, params_at, Comparison, Table, REPRESENTATIVES};
use anyhow::Result;
use wobble::nonlinear::{
    classify_domain, constant_speed_equilibria, domain_map, stability_line_zeta_v, tangency_curve,
    Domain, DomainMap, EquilibriumType, Stability, EDGE_ZETA_G,
};
use wobble::SpringLaw;
use wobble_plot::{
    Annotation, Color, Dash, Grid, LegendPos, Line, Marker, Panel, RefLine, Region, Scatter,
};

/// The window of Fig 2.7.
pub const ZETA_G: (f64, f64) = (0.0, 3.0);
/// The window of Fig 2.7.
pub const ZETA_V: (f64, f64) = (0.0, 0.8);

/// Fill colour of a domain (light, so the boundaries and labels stay readable).
pub fn domain_color(d: Domain) -> Color {
    match d {
        Domain::I => Color::hex(0xd9ead3),
        Domain::II => Color::hex(0xf4cccc),
        Domain::III => Color::hex(0xfce5cd),
        Domain::IV => Color::hex(0xcfe2f3),
        Domain::V => Color::hex(0xd9d2e9),
    }
}

fn domain_label(d: Domain) -> String {
    format!(
        "{}: {}, {} EP",
        d.name(),
        if d.origin_stable() {
            "stable origin"
        } else {
            "unstable origin"
        },
        d.equilibria()
    )
}

/// Where the numeral of each domain is written (inside it, clear of the boundaries).
fn label_position(d: Domain) -> (f64, f64) {
    match d {
        Domain::I => (0.35, 0.06),
        Domain::II => (1.75, 0.1),
        Domain::III => (2.7, 0.2),
        Domain::IV => (2.7, 0.68),
        Domain::V => (1.5, 0.6),
    }
}

/// The tangency curve (2.2.30) inside the window, as (ζ_g, ζ_V).
pub fn tangency_in_window() -> Vec<(f64, f64)> {
    tangency_curve(4.0, SpringLaw::Sinh, 4000)
        .into_iter()
        .flatten()
        .map(|p| (p[1], p[2]))
        .filter(|&(zg, zv)| zv <= ZETA_V.1 * 1.02 && zg <= ZETA_G.1 * 1.02)
        .collect()
}

/// The domain map of Fig 2.7: `n × n` nodes of its window, θ_h = 4, the sinh spring.
pub fn fig2_7_map(n: usize) -> Result<DomainMap> {
    Ok(domain_map(ZETA_G, ZETA_V, n, n, 4.0, SpringLaw::Sinh)?)
}

/// The Fig 2.7 panel from its domain map ([`fig2_7_map`]), with the representative points
/// of Figs 2.8, B.1, B.2 marked when `points`.
pub fn fig2_7_panel(map: &DomainMap, points: bool, compact: bool) -> Result<Panel> {
    let (n, ny) = (map.zeta_g.len(), map.zeta_v.len());
    let values: Vec<u32> = map
        .cells
        .iter()
        .map(|c| c.domain.map_or(0, |d| d as u32 + 1))
        .collect();
    let grid = Grid::new(ZETA_G, ZETA_V, n, ny, values)?;
    let mut region = Region::new(grid);
    for d in Domain::ALL {
        let label = domain_label(d);
        region = region.category(
            d as u32 + 1,
            Some(domain_color(d)),
            (!compact).then_some(label.as_str()),
        );
    }
    let line_w = if compact { 2.0 } else { 2.8 };
    let mut panel = Panel::new()
        .x_label("ζ_g = m g h/s_t")
        .y_label("ζ_V = m V^2/s_t")
        .x_range(ZETA_G.0, ZETA_G.1)
        .y_range(ZETA_V.0, ZETA_V.1)
        .grid(false)
        .legend(if compact {
            LegendPos::None
        } else {
            LegendPos::Outside
        })
        .region(region);
    // (2.2.28) ζ_g − 4ζ_V = 1
    let zs = [1.0, ZETA_G.1];
    let mut stab = Line::new(
        zs.to_vec(),
        zs.iter()
            .map(|&z| stability_line_zeta_v(z, 4.0))
            .collect::<Vec<_>>(),
    )
    .color(Color::BLACK)
    .width(line_w);
    let mut edge = RefLine::vertical(EDGE_ZETA_G)
        .color(Color::BLUE)
        .width(line_w)
        .dash(Dash::Dashed);
    let (tx, ty): (Vec<f64>, Vec<f64>) = tangency_in_window().into_iter().unzip();
    let mut tang = Line::new(tx, ty)
        .color(Color::VERMILLION)
        .width(line_w)
        .dash(Dash::DashDot);
    if !compact {
        stab = stab.label("(2.2.28) ζ_g − 4ζ_V = 1");
        edge = edge.label("(2.2.31) ζ_g = sinh(π/2)");
        tang = tang.label("(2.2.30) tangency f = g, f′ = g′");
    }
    panel = panel.line(stab).ref_line(edge).line(tang);
    for d in Domain::ALL.into_iter().filter(|_| !(compact && points)) {
        let (x, y) = label_position(d);
        panel = panel.annotate(
            Annotation::new(x, y, d.name())
                .size(if compact { 1.1 } else { 1.4 })
                .color(Color::hex(0x303030)),
        );
    }
    if points {
        let pts: Vec<(f64, f64)> = REPRESENTATIVES
            .iter()
            .map(|r| (r.zeta_g, r.zeta_v))
            .collect();
        let mut sc = Scatter::new(pts)
            .marker(Marker::Square)
            .color(Color::BLACK)
            .size(if compact { 6.0 } else { 8.0 })
            .point_labels(REPRESENTATIVES.iter().map(|r| r.domain.name()));
        if !compact {
            sc = sc.label("points of Figs 2.8, B.1, B.2");
        }
        panel = panel.scatter(sc);
    }
    Ok(panel)
}

/// The boundaries of Fig 2.7 as a CSV: curve, zeta_g, zeta_V.
pub fn boundaries_csv() -> Table {
    let mut t = Table::new("", &["curve", "phi", "zeta_g", "zeta_V"]);
    for z in [1.0, ZETA_G.1] {
        t.push(vec![
            "stability (2.2.28)".into(),
            String::new().into(),
            cell(z),
            cell(stability_line_zeta_v(z, 4.0)),
        ]);
    }
    for z in [ZETA_V.0, ZETA_V.1] {
        t.push(vec![
            "edge (2.2.31)".into(),
            cell(std::f64::consts::FRAC_PI_2),
            cell(EDGE_ZETA_G),
            cell(z),
        ]);
    }
    for p in tangency_curve(4.0, SpringLaw::Sinh, 1000)
        .into_iter()
        .flatten()
    {
        t.push(vec![
            "tangency (2.2.30)".into(),
            cell(p[0]),
            cell(p[1]),
            cell(p[2]),
        ]);
    }
    t
}

/// The domain map as a CSV: zeta_g, zeta_V, origin, equilibria, domain.
pub fn map_csv(map: &DomainMap) -> Table {
    let mut t = Table::new("", &["zeta_g", "zeta_V", "origin", "equilibria", "domain"]);
    for (j, &zv) in map.zeta_v.iter().enumerate() {
        for (i, &zg) in map.zeta_g.iter().enumerate() {
            let c = map.at(i, j);
            t.push(vec![
                cell(zg),
                cell(zv),
                format!("{:?}", c.origin).to_lowercase().into(),
                c.equilibria.to_string().into(),
                c.domain
                    .map_or(String::new(), |d| d.name().to_string())
                    .into(),
            ]);
        }
    }
    t
}

/// Table 2.2, ours against the thesis: at each representative point (θ_h = 4, a = 0) the
/// stability of the origin and the number of equilibria, by direct equilibrium counting
/// of the constant-speed model ([`constant_speed_equilibria`]), against the table.
pub fn table_2_2() -> Result<(Vec<Comparison>, Table)> {
    let mut out = Vec::new();
    let mut t = Table::new(
        "",
        &[
            "domain",
            "zeta_g",
            "zeta_V",
            "origin_ours",
            "origin_thesis",
            "equilibria_ours",
            "equilibria_thesis",
            "types_ours",
            "agree",
        ],
    );
    for r in REPRESENTATIVES {
        let p = params_at(r.zeta_g, r.zeta_v, 0.0);
        let eqs = constant_speed_equilibria(&p)?;
        let origin = eqs.iter().find(|e| e.phi == 0.0);
        let ours_stable = origin.is_some_and(|e| {
            matches!(e.stability, Stability::Asymptotic | Stability::Lyapunov)
                && e.kind != EquilibriumType::Degenerate
        });
        let word = |s: bool| if s { "stab." } else { "unstab." };
        let id = format!("Table 2.2 / {}", r.domain.name());
        let at = format!("(ζ_g, ζ_V) = ({}, {})", r.zeta_g, r.zeta_v);
        let classified = classify_domain(r.zeta_g, r.zeta_v)?;
        out.push(Comparison::words(
            &id,
            &format!("domain of the Fig 2.7 classifier at {at}"),
            classified.name(),
            r.domain.name(),
            classified == r.domain,
        ));
        let a1 = ours_stable == r.domain.origin_stable();
        let a2 = eqs.len() == r.domain.equilibria();
        out.push(Comparison::words(
            &id,
            &format!("stability of the origin at {at}"),
            word(ours_stable),
            word(r.domain.origin_stable()),
            a1,
        ));
        out.push(Comparison::words(
            &id,
            &format!("number of equilibria in [−π/2, π/2] at {at}"),
            &eqs.len().to_string(),
            &r.domain.equilibria().to_string(),
            a2,
        ));
        t.push(vec![
            r.domain.name().into(),
            cell(r.zeta_g),
            cell(r.zeta_v),
            word(ours_stable).into(),
            word(r.domain.origin_stable()).into(),
            eqs.len().to_string().into(),
            r.domain.equilibria().to_string().into(),
            eqs.iter()
                .map(|e| e.kind.name())
                .collect::<Vec<_>>()
                .join(" ")
                .into(),
            (a1 && a2).to_string().into(),
        ]);
    }
    Ok((out, t))
}
