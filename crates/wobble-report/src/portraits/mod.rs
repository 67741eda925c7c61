//! Figure builders of the nonlinear analysis (§2.2.5, Appendix B): the graphical solution
//! (Fig 2.6), the plane of energy ratios (Fig 2.7 with Table 2.2), and the phase portraits
//! of the constant-speed model for a = 0 (Fig 2.8) and a ≠ 0 (Figs B.1, B.2), plus a phase
//! portrait at any parameters.
//!
//! [`build`] is the one entry point for the named figures (also for `wobble reproduce`):
//! it writes SVG + PNG + CSV into a folder, every file atomically, and returns a
//! [`PortraitOutput`] with the files written and, for Figs 2.7 and 2.8, the Table 2.2
//! comparison (origin stability and number of equilibria at one point per domain, by
//! direct equilibrium counting, against the table).
//!
//! Parameters: the thesis does not print the parameters of Figs 2.6–2.8 and B.1–B.2, so
//! every figure uses the Table 2.1 board with θ_h = 4 exactly (l = h tan κ/4 = 0.4171 m
//! instead of 0.3937 m, the simplification under which (2.2.24) and Table 2.2 hold) and the
//! points [`REPRESENTATIVES`], one well inside each domain of our Fig 2.7; s_t and V follow
//! from ζ_g = m g h/s_t and ζ_V = m V²/s_t. Figs B.1/B.2 use a = ±[`A_APPENDIX_B`].

mod common;
mod domains;
pub use domains::fig2_7_map;
mod graphical;
mod phase;

pub use common::{params_at, Comparison, PortraitOutput, Representative, REPRESENTATIVES};
pub use domains::table_2_2;
pub use phase::{phase_panel, PhaseResolution};

use anyhow::{bail, Result};
use common::{Table, Val};
use std::path::Path;
use wobble::nonlinear::DomainMap;
use wobble::{Groups, Params, SpringLaw};
use wobble_plot::Figure;

/// Every figure by name, with what it shows.
pub const FIGURES: [(&str, &str); 5] = [
    ("fig2.6", "graphical solution of (2.2.24): f = sinh φ against g (2.2.26), crossings marked (domain V point)"),
    ("fig2.7", "the (ζ_g, ζ_V) plane: boundaries (2.2.28), (2.2.30), (2.2.31) and the domains I–V of Table 2.2"),
    ("fig2.8", "phase portraits for a = 0, one point per domain I–V: c₂ level curves, centres, saddles, separatrices"),
    ("figB.1", "phase portraits for a > 0 at the points of Fig 2.8: stable foci, trajectories, separatrices"),
    ("figB.2", "phase portraits for a < 0 at the points of Fig 2.8: unstable foci, trajectories, separatrices"),
];

/// Default resolution: nodes per axis of the domain map (Fig 2.7) and of the c₂ grid (the
/// library's declaration, [`wobble::nonlinear::PortraitOptions`]).
pub const DEFAULT_RESOLUTION: usize = wobble::nonlinear::DEFAULT_PORTRAIT_RESOLUTION;
/// Resolution of a quick build (the report's quick mode).
pub const QUICK_RESOLUTION: usize = 120;
/// |a| of Figs B.1 and B.2 (m).
pub const A_APPENDIX_B: f64 = 0.1;

/// Build the figure `name` (see [`FIGURES`]) into `dir`; `quick` lowers the resolution.
pub fn build(name: &str, quick: bool, dir: &Path) -> Result<PortraitOutput> {
    build_with(name, resolution(quick), dir)
}

/// Nodes per axis of a default (`quick`: quick) build.
pub fn resolution(quick: bool) -> usize {
    if quick {
        QUICK_RESOLUTION
    } else {
        DEFAULT_RESOLUTION
    }
}

/// The canonical name of a figure (case-insensitive), or an error listing the valid ones.
pub fn figure_name(name: &str) -> Result<&'static str> {
    FIGURES
        .iter()
        .find(|f| f.0.eq_ignore_ascii_case(name))
        .map(|f| f.0)
        .ok_or_else(|| {
            anyhow::anyhow!(
                "unknown figure `{name}`; the figures are: {}",
                FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
            )
        })
}

fn check_resolution(resolution: usize) -> Result<()> {
    if !(20..=2000).contains(&resolution) {
        bail!("--resolution {resolution}: must lie between 20 and 2000 nodes per axis");
    }
    Ok(())
}

/// Build the figure `name` with `resolution` nodes per axis into `dir`.
pub fn build_with(name: &str, resolution: usize, dir: &Path) -> Result<PortraitOutput> {
    build_sharing(name, resolution, dir, None)
}

/// [`build_with`], with Fig 2.7's domain map at `resolution` given (`Some`) instead of
/// computed: Fig 2.7 and the last panel of Figs 2.8, B.1, B.2 draw the same map, so a caller
/// building several of them ([`crate::reproduce`]) computes it once. The figures are the
/// same either way.
pub fn build_sharing(
    name: &str,
    resolution: usize,
    dir: &Path,
    shared: Option<&DomainMap>,
) -> Result<PortraitOutput> {
    let name = figure_name(name)?;
    check_resolution(resolution)?;
    if let Some(m) = shared {
        if m.zeta_g.len() != resolution || m.zeta_v.len() != resolution {
            bail!(
                "the shared domain map has {} × {} nodes, the figures {resolution} × {resolution}",
                m.zeta_g.len(),
                m.zeta_v.len()
            );
        }
    }
    crate::output::prepare_dir(dir)?;
    if name == "fig2.6" {
        return fig2_6(resolution, dir);
    }
    let own;
    let map = match shared {
        Some(m) => m,
        None => {
            own = domains::fig2_7_map(resolution)?;
            &own
        }
    };
    match name {
        "fig2.7" => fig2_7(map, dir),
        "fig2.8" => phase_figure(name, 0.0, resolution, map, dir),
        "figB.1" => phase_figure(name, A_APPENDIX_B, resolution, map, dir),
        _ => phase_figure(name, -A_APPENDIX_B, resolution, map, dir),
    }
}

fn fig2_6(resolution: usize, dir: &Path) -> Result<PortraitOutput> {
    let r = REPRESENTATIVES[4];
    let (panel, gs) =
        graphical::graphical_panel(r.zeta_g, r.zeta_v, 4.0, SpringLaw::Sinh, 4 * resolution)?;
    let panel = panel.title(format!(
        "Graphical solution for equilibria: ζ_g = {}, ζ_V = {}, θ_h = 4 (domain {})",
        r.zeta_g,
        r.zeta_v,
        r.domain.name()
    ));
    let fig = Figure::single(panel).size(1500, 1000).font_size(24.0);
    let mut out = PortraitOutput::new(
        "fig2.6",
        format!(
            "Fig 2.6: f(φ) = sinh φ (red) and g(φ) = ζ_g sin φ + 2ζ_V(sin 2φ − sin 4φ) (blue) at ζ_g = {}, ζ_V = {}, θ_h = 4 (a point of domain V); their {} crossings are the equilibria φ* = {} (filled: centre, cross: saddle, for a = 0)",
            r.zeta_g,
            r.zeta_v,
            gs.crossings.len(),
            gs.crossings
                .iter()
                .map(|c| format!("{c:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    );
    out.save_figure(dir, "fig2.6", &fig)?;
    let (curves, crossings) = graphical::csv(&gs);
    out.save_csv(dir, "fig2.6.csv", &curves)?;
    out.save_csv(dir, "fig2.6_crossings.csv", &crossings)?;
    Ok(out)
}

fn fig2_7(map: &DomainMap, dir: &Path) -> Result<PortraitOutput> {
    let resolution = map.zeta_g.len();
    let panel = domains::fig2_7_panel(map, true, false)?;
    let panel = panel.title("Phase-space structures in the plane of energy ratios (θ_h = 4)");
    let fig = Figure::single(panel).size(2000, 1150).font_size(24.0);
    let (hist, none) = map.histogram();
    let mut out = PortraitOutput::new(
        "fig2.7",
        format!(
            "Fig 2.7: domains I–V of the (ζ_g, ζ_V) plane for θ_h = 4 and the sinh spring, from direct equilibrium counting on a {resolution} × {resolution} grid (cells per domain I–V: {:?}; {none} on a boundary), with the stability line (2.2.28), the tangency curve (2.2.30) and the edge ζ_g = sinh(π/2) (2.2.31); squares: the points of Figs 2.8, B.1, B.2",
            hist
        ),
    );
    out.save_figure(dir, "fig2.7", &fig)?;
    out.save_csv(dir, "fig2.7_domains.csv", &domains::map_csv(map))?;
    out.save_csv(dir, "fig2.7_boundaries.csv", &domains::boundaries_csv())?;
    let (cmp, table) = domains::table_2_2()?;
    out.save_csv(dir, "table2.2.csv", &table)?;
    out.compared = cmp;
    Ok(out)
}

fn phase_figure(
    name: &str,
    a: f64,
    resolution: usize,
    domain_map: &DomainMap,
    dir: &Path,
) -> Result<PortraitOutput> {
    let res = PhaseResolution::from_n(resolution);
    let mut fig = Figure::new(2, 3).size(2700, 1700).font_size(21.0);
    let mut eq_csv = Table::new(
        "",
        &[
            "domain",
            "phi",
            "type",
            "stability",
            "eig1_re",
            "eig1_im",
            "eig2_re",
            "eig2_im",
        ],
    );
    let mut curve_csv = Table::new("", &["domain", "kind", "id", "phi", "sigma"]);
    let mut params_csv = Table::new(
        "",
        &[
            "domain",
            "zeta_g",
            "zeta_V",
            "theta_h",
            "a",
            "h",
            "m",
            "g",
            "l",
            "kappa_deg",
            "s_t",
            "V",
            "sigma_window",
        ],
    );
    // every type in the figure, for the legend in panel (a)
    let mut kinds = Vec::new();
    for r in REPRESENTATIVES {
        for e in wobble::nonlinear::constant_speed_equilibria(&params_at(r.zeta_g, r.zeta_v, a))? {
            if !kinds.contains(&e.kind) {
                kinds.push(e.kind);
            }
        }
    }
    for (k, r) in REPRESENTATIVES.iter().enumerate() {
        let p = params_at(r.zeta_g, r.zeta_v, a);
        let (panel, data) = phase_panel(&p, res, (k == 0).then_some(&kinds[..]))?;
        let d = r.domain;
        let origin = data
            .equilibria
            .iter()
            .find(|e| e.phi == 0.0)
            .map_or("?", |e| common::type_words(e.kind));
        let panel = panel.title(format!(
            "{}: ζ_g = {}, ζ_V = {} (origin: {origin}, {} EP)",
            d.name(),
            r.zeta_g,
            r.zeta_v,
            data.equilibria.len()
        ));
        fig = fig.panel(panel);
        data.equilibria_csv(d.name(), &mut eq_csv);
        data.curves_csv(d.name(), &mut curve_csv);
        params_csv.push(
            [
                r.zeta_g,
                r.zeta_v,
                Groups::new(&p).theta_h,
                p.a,
                p.h,
                p.m,
                p.g,
                p.l,
                p.kappa_deg,
                p.s_t,
                p.V,
                data.sigma_max,
            ]
            .iter()
            .fold(vec![Val::from(d.name())], |mut v, x| {
                v.push(common::cell(*x));
                v
            }),
        );
    }
    let map_panel = domains::fig2_7_panel(domain_map, true, true)?;
    fig = fig.panel(map_panel.title("the five points in the plane of Fig 2.7"));
    let what = match name {
        "fig2.8" => "a = 0 (Hamiltonian): level curves of c₂ (2.2.18) in grey, centres (filled) and saddles (crosses), separatrices (red) started along the saddles' eigenvectors",
        "figB.1" => "a = +0.1 m (the skater ahead of the centre): stable foci (filled), saddles (crosses), trajectories from a grid of starts (blue, forward in time) and the saddles' separatrices (red)",
        _ => "a = −0.1 m (the skater behind the centre): unstable foci (open), saddles (crosses), trajectories from a grid of starts (blue, forward in time) and the saddles' separatrices (red)",
    };
    let stem = name;
    let title_fig = match name {
        "fig2.8" => "Fig 2.8",
        "figB.1" => "Fig B.1",
        _ => "Fig B.2",
    };
    let mut out = PortraitOutput::new(
        stem,
        format!(
            "{title_fig}: phase portraits of the constant-speed model (2.2.9) in the φ–σ plane, φ ∈ [−π/2, π/2], one point per domain of Table 2.2 — I (0.5, 0.02), II (1.6, 0.05), III (2.6, 0.1), IV (2.6, 0.6), V (1.0, 0.3) as (ζ_g, ζ_V) — on the Table 2.1 board with θ_h = 4 (l = 0.4171 m), s_t = m g h/ζ_g, V = √(ζ_V s_t/m); {what}; panel (f): the points in the plane of Fig 2.7"
        ),
    );
    out.save_figure(dir, stem, &fig)?;
    out.save_csv(dir, &format!("{stem}_parameters.csv"), &params_csv)?;
    out.save_csv(dir, &format!("{stem}_equilibria.csv"), &eq_csv)?;
    out.save_csv(dir, &format!("{stem}_curves.csv"), &curve_csv)?;
    if name == "fig2.8" {
        let (cmp, table) = domains::table_2_2()?;
        out.save_csv(dir, "table2.2.csv", &table)?;
        out.compared = cmp;
    }
    Ok(out)
}

/// A phase portrait of the constant-speed model at any parameters (`wobble portrait
/// --case … --set …`), written as `DIR/portrait.{svg,png}` with its CSVs: (a) the φ–σ plane
/// (c₂ level curves when a = 0, trajectories from a grid of starts otherwise, separatrices),
/// (b) the graphical solution at the parameters' θ_h (when s_t > 0).
pub fn custom(params: &Params, resolution: usize, dir: &Path) -> Result<PortraitOutput> {
    check_resolution(resolution)?;
    crate::output::prepare_dir(dir)?;
    let g = Groups::new(params);
    let (panel, data) = phase_panel(params, PhaseResolution::from_n(resolution), Some(&[]))?;
    let zetas = match (g.zeta_g, g.zeta_V) {
        (Some(zg), Some(zv)) if zg.is_finite() && zv.is_finite() => Some((zg, zv)),
        _ => None,
    };
    // short notation outside 1e-4..1e7 (V = 1e9 gave ζ_V with 18 digits, and a title
    // wider than its panel)
    let f4 = |x: f64| wobble::fmt::fixed(x, 4);
    let title = match zetas {
        Some((zg, zv)) => format!(
            "phase portrait: ζ_g = {}, ζ_V = {}, θ_h = {}, a = {} m",
            f4(zg),
            f4(zv),
            f4(g.theta_h),
            wobble::fmt::num(params.a)
        ),
        None => format!(
            "phase portrait: θ_h = {}, a = {} m",
            f4(g.theta_h),
            wobble::fmt::num(params.a)
        ),
    };
    let mut fig_panels = vec![panel.title(title)];
    let mut gs_out = None;
    if let Some((zg, zv)) = zetas {
        let (gp, gs) =
            graphical::graphical_panel(zg, zv, g.theta_h, params.spring, 4 * resolution)?;
        fig_panels.push(gp.title("graphical solution of (2.2.23) in energy ratios"));
        gs_out = Some(gs);
    }
    let n = fig_panels.len();
    let mut fig = Figure::new(1, n)
        .size(if n == 2 { 2600 } else { 1400 }, 1050)
        .font_size(22.0);
    for p in fig_panels {
        fig = fig.panel(p);
    }
    let mut out = PortraitOutput::new(
        "portrait",
        format!(
            "phase portrait of the constant-speed model (2.2.9) at h = {} m, m = {} kg, l = {} m, κ = {}°, a = {} m, s_t = {} N m, V = {} m/s (θ_h = {:.5}); {} equilibria: {}",
            params.h,
            params.m,
            params.l,
            params.kappa_deg,
            params.a,
            params.s_t,
            params.V,
            g.theta_h,
            data.equilibria.len(),
            data.equilibria
                .iter()
                .map(|e| format!("{} at φ = {:.4}", e.kind.name(), e.phi))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    );
    out.save_figure(dir, "portrait", &fig)?;
    let mut eq_csv = Table::new(
        "",
        &[
            "panel",
            "phi",
            "type",
            "stability",
            "eig1_re",
            "eig1_im",
            "eig2_re",
            "eig2_im",
        ],
    );
    data.equilibria_csv("a", &mut eq_csv);
    let mut curve_csv = Table::new("", &["panel", "kind", "id", "phi", "sigma"]);
    data.curves_csv("a", &mut curve_csv);
    out.save_csv(dir, "portrait_equilibria.csv", &eq_csv)?;
    out.save_csv(dir, "portrait_curves.csv", &curve_csv)?;
    if let Some(gs) = gs_out {
        let (c, x) = graphical::csv(&gs);
        out.save_csv(dir, "portrait_graphical.csv", &c)?;
        out.save_csv(dir, "portrait_crossings.csv", &x)?;
    }
    Ok(out)
}
