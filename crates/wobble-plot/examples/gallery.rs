//! Writes one figure of each kind into the folder given on the command line:
//!
//! ```text
//! cargo run -p wobble-plot --example gallery -- /tmp/gallery
//! ```
//!
//! All data are synthetic (no model is involved).

use std::f64::consts::PI;
use std::path::PathBuf;
use wobble_plot::*;

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// 2×2 simulation figure: φ(t), ψ(t), path of S, energy error (log scale).
fn simulation() -> Figure {
    let t = linspace(0.0, 20.0, 2001);
    let phi: Vec<f64> = t
        .iter()
        .map(|t| 0.12 * (-0.15 * t).exp() * (2.1 * t).cos())
        .collect();
    let phi2: Vec<f64> = t
        .iter()
        .map(|t| 0.12 * (-0.05 * t).exp() * (2.1 * t).cos())
        .collect();
    let psi: Vec<f64> = t
        .iter()
        .map(|t| 0.3 * (0.4 * t).sin() * (-0.05 * t).exp())
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = t.iter().map(|t| (3.0 * t, 2.0 * (0.3 * t).sin())).unzip();
    let err: Vec<f64> = t
        .iter()
        .map(|t| 1e-10 * (1.0 + t * t) * (1.0 + 0.5 * (5.0 * t).sin()))
        .collect();
    Figure::new(2, 2)
        .title("Simulation, V = 3 m/s, s_t = 1200 N m/rad")
        .panel(
            Panel::new()
                .title("tilt of the board")
                .x_label("t (s)")
                .y_label("φ (rad)")
                .line(Line::new(t.clone(), phi).label("τ = 0.1 s"))
                .line(
                    Line::new(t.clone(), phi2)
                        .dash(Dash::Dashed)
                        .label("τ = 0.2 s"),
                ),
        )
        .panel(
            Panel::new()
                .title("heading")
                .x_label("t (s)")
                .y_label("ψ (rad)")
                .line(Line::new(t.clone(), psi).color(Color::BLACK)),
        )
        .panel(
            Panel::new()
                .title("path of S")
                .x_label("X (m)")
                .y_label("Y (m)")
                .equal_aspect(true)
                .line(Line::new(x, y).color(Color::BLUE).arrows(4))
                .scatter(
                    Scatter::new(vec![(0.0, 0.0)])
                        .marker(Marker::FilledCircle)
                        .color(Color::BLACK)
                        .point_labels(["S(0)"]),
                ),
        )
        .panel(
            Panel::new()
                .title("energy error")
                .x_label("t (s)")
                .y_label("|E_{err}| (J)")
                .y_log()
                .line(Line::new(t, err).color(Color::VERMILLION)),
        )
}

/// Stability chart s_t(V): stable grey, unstable white, with a boundary.
fn stability_chart() -> Figure {
    let grid = Grid::from_fn((0.0, 10.0), (0.0, 3000.0), 241, 241, |v, s| {
        s > 2400.0 / (1.0 + 0.3 * v * v) + 200.0
    });
    Figure::single(
        Panel::new()
            .x_label("V (m/s)")
            .y_label("s_t (N m/rad)")
            .grid(false)
            .region(
                Region::from_bool(&grid, Color::STABLE_GREY, Some("stable"))
                    .boundary(Color::BLACK, 2.5),
            )
            .ref_line(RefLine::horizontal(200.0).label("s_{t,c} (V → ∞)"))
            .annotate(Annotation::new(6.0, 2200.0, "stable"))
            .annotate(Annotation::new(1.2, 700.0, "unstable")),
    )
}

/// Number of unstable roots as graded colours, in the (p̃, d̃) plane.
fn graded_chart() -> Figure {
    let grid = Grid::from_fn((0.0, 4.0), (0.0, 3.0), 201, 151, |p, d| {
        let mut n = 0;
        if p < 1.0 {
            n += 1;
        }
        if d > 0.5 + 0.4 * (3.0 * p).sin().abs() + 0.3 * p {
            n += 2;
        }
        n
    });
    Figure::single(
        Panel::new()
            .x_label("p̃ (1)")
            .y_label("d̃ (1)")
            .grid(false)
            .legend(LegendPos::Outside)
            .region(Region::graded(
                grid,
                Color::STABLE_GREY,
                Colormap::Viridis,
                "unstable roots",
            ))
            .ref_line(
                RefLine::vertical(1.0)
                    .color(Color::BLACK)
                    .dash(Dash::DashDot)
                    .text("p̃ = 1"),
            ),
    )
    .size(1150, 600)
}

/// Spectral abscissa as a heatmap with its zero contour.
fn heatmap() -> Figure {
    let f = |p: f64, d: f64| {
        0.5 * (p - 1.5).powi(2) + 0.8 * (d - 1.0).powi(2) - 0.6 + 0.2 * (3.0 * p).sin()
    };
    let grid = Grid::from_fn((0.0, 3.0), (0.0, 2.0), 150, 100, f);
    Figure::single(
        Panel::new()
            .x_label("P (N m/rad)")
            .y_label("D (N m s/rad)")
            .grid(false)
            .heatmap(Heatmap::new(grid.clone()).colorbar("max Re λ (1/s)"))
            .contour(
                Contour::new(grid, vec![0.0])
                    .color(Color::BLACK)
                    .width(3.0)
                    .label("max Re λ = 0"),
            ),
    )
}

/// Phase portrait: level curves of a conserved quantity, equilibria, arrows.
fn phase_portrait() -> Figure {
    // H(φ, ω) = ω²/2 − cos φ + φ²/8 (two centres, a saddle at 0).
    let h = |p: f64, w: f64| 0.5 * w * w + p.cos() - 1.0 + p * p / 8.0;
    let grid = Grid::from_fn((-4.0, 4.0), (-2.0, 2.0), 241, 161, h);
    let levels: Vec<f64> = linspace(-0.4, 1.2, 9);
    // One trajectory with direction arrows (clockwise orbit).
    let orbit: Vec<(f64, f64)> = linspace(0.0, 2.0 * PI, 400)
        .iter()
        .map(|s| (3.4 * s.cos(), -1.3 * s.sin()))
        .collect();
    Figure::single(
        Panel::new()
            .title("phase portrait")
            .x_label("φ (rad)")
            .y_label("φ̇ (rad/s)")
            .contour(
                Contour::new(grid.clone(), levels)
                    .color(Color::GREY)
                    .width(2.0)
                    .label("H = const"),
            )
            .contour(
                Contour::new(grid, vec![0.0])
                    .color(Color::VERMILLION)
                    .width(3.0)
                    .dash(Dash::Dashed)
                    .label("separatrix"),
            )
            .line(
                Line::from_points(&orbit)
                    .color(Color::BLUE)
                    .arrows(6)
                    .label("trajectory"),
            )
            .scatter(
                Scatter::new(vec![(-2.47, 0.0), (2.47, 0.0)])
                    .marker(Marker::FilledCircle)
                    .color(Color::BLACK)
                    .label("centre"),
            )
            .scatter(
                Scatter::new(vec![(0.0, 0.0)])
                    .marker(Marker::Cross)
                    .color(Color::BLACK)
                    .size(10.0)
                    .label("saddle"),
            )
            .scatter(
                Scatter::new(vec![(0.0, 1.6)])
                    .marker(Marker::OpenCircle)
                    .color(Color::BLACK)
                    .label("unstable"),
            )
            .arrow(Arrow::new((-3.5, 1.7), (-2.5, 1.7)))
            .legend(LegendPos::None),
    )
}

/// D-subdivision-like curves distinguished by dash style.
fn dash_styles() -> Figure {
    let p = linspace(0.0, 4.0, 400);
    let mk = |r: f64| -> Vec<f64> { p.iter().map(|p| (p - r).abs().sqrt() * (1.0 + r)).collect() };
    Figure::single(
        Panel::new()
            .x_label("p̃^2 (1)")
            .y_label("d̃^2 (1)")
            .line(
                Line::new(p.clone(), mk(0.25))
                    .color(Color::BLACK)
                    .label("r^2 = 0.25"),
            )
            .line(
                Line::new(p.clone(), mk(0.1))
                    .color(Color::BLACK)
                    .dash(Dash::Dashed)
                    .label("r^2 = 0.1"),
            )
            .line(
                Line::new(p.clone(), mk(5.0))
                    .color(Color::BLACK)
                    .dash(Dash::DashDot)
                    .label("r^2 = 5"),
            )
            .line(
                Line::new(p.clone(), mk(2.0))
                    .color(Color::VERMILLION)
                    .dash(Dash::Dotted)
                    .label("r^2 = 2"),
            )
            .ref_line(RefLine::vertical(2.0).text("τ̃_c = 2")),
    )
}

/// Every glyph the thesis needs, large.
fn glyphs() -> Figure {
    let rows = [
        "φ ψ σ τ ω κ ζ θ α β λ μ Δ Ω",
        "s_t  M_c  α_V  E_{err}  s_{t,c}  x^2  10^{−3}",
        "p̃  d̃  τ̃  ω̃  τ̃_c  p̃^2  φ̇  ψ̇  φ̈",
        "× − ± ≤ ≥ ≈ ∞ ° · √ ∂ ∑ ∫",
    ];
    let mut panel = Panel::new()
        .x_range(0.0, 1.0)
        .y_range(0.0, 1.0)
        .grid(false)
        .x_label("x (1)")
        .y_label("y (1)");
    for (k, r) in rows.iter().enumerate() {
        panel = panel.annotate(
            Annotation::new(0.05, 0.85 - 0.22 * k as f64, *r)
                .anchor(HAlign::Left, VAlign::Center)
                .size(1.5),
        );
    }
    Figure::single(panel)
}

fn main() {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "gallery".to_string()),
    );
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("cannot create {}: {e}", dir.display());
        std::process::exit(1);
    }
    let figs = [
        ("simulation", simulation()),
        ("stability_chart", stability_chart()),
        ("graded_chart", graded_chart()),
        ("heatmap", heatmap()),
        ("phase_portrait", phase_portrait()),
        ("dash_styles", dash_styles()),
        ("glyphs", glyphs()),
    ];
    for (name, fig) in figs {
        match save(&fig, dir.join(name), Format::Both) {
            Ok(paths) => {
                for p in paths {
                    println!("{}", p.display());
                }
            }
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        }
    }
}
