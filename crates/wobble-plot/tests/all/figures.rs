//! Builds each kind of figure from synthetic data and checks the files.

use std::f64::consts::PI;
use std::path::Path;
use wobble_plot::*;

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

/// Decode a PNG to RGB bytes.
fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(bytes);
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn dark_pixels(rgb: &[u8]) -> usize {
    rgb.chunks(3)
        .filter(|p| (p[0] as u32 + p[1] as u32 + p[2] as u32) < 300)
        .count()
}

/// When `WOBBLE_PLOT_OUT` names a folder, also save the figure there so a
/// person can look at what the tests draw.
fn keep(name: &str, fig: &Figure) {
    if let Some(dir) = std::env::var_os("WOBBLE_PLOT_OUT") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        save(fig, dir.join(name), Format::Both).unwrap();
    }
}

fn no_temp_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!name.contains(".tmp"), "temporary file left behind: {name}");
    }
}

fn sim_figure() -> Figure {
    let t = linspace(0.0, 10.0, 500);
    let s: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let c: Vec<f64> = t.iter().map(|t| t.cos()).collect();
    let e: Vec<f64> = t.iter().map(|t| 1e-9 * (1.0 + t)).collect();
    Figure::new(2, 2)
        .size(1600, 1200)
        .title("Synthetic simulation")
        .panel(
            Panel::new()
                .x_label("t (s)")
                .y_label("φ (rad)")
                .line(Line::new(t.clone(), s.clone()).label("sin t"))
                .line(
                    Line::new(t.clone(), c.clone())
                        .dash(Dash::Dashed)
                        .label("cos t"),
                ),
        )
        .panel(
            Panel::new()
                .x_label("t (s)")
                .y_label("ψ (rad)")
                .line(Line::new(t.clone(), c.clone()).dash(Dash::DashDot)),
        )
        .panel(
            Panel::new()
                .x_label("X (m)")
                .y_label("Y (m)")
                .equal_aspect(true)
                .line(Line::new(s, c).arrows(3)),
        )
        .panel(
            Panel::new()
                .x_label("t (s)")
                .y_label("|E_{err}| (J)")
                .y_log()
                .line(Line::new(t, e)),
        )
}

#[test]
fn line_figure_writes_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    keep("sim", &sim_figure());
    let paths = save(&sim_figure(), dir.path().join("sim"), Format::Both).unwrap();
    assert_eq!(paths.len(), 2);
    let svg = std::fs::read_to_string(dir.path().join("sim.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    for label in [
        "φ (rad)",
        "ψ (rad)",
        "t (s)",
        "Synthetic simulation",
        "sin t",
    ] {
        assert!(svg.contains(label), "SVG lacks {label:?}");
    }
    // Markup: the subscript is its own run, the rest stays readable.
    assert!(svg.contains(">err") || svg.contains("err\n"));
    assert!(svg.contains("DejaVu Sans"));
    let png = std::fs::read(dir.path().join("sim.png")).unwrap();
    assert_eq!(png_size(&png), (1600, 1200));
    no_temp_files(dir.path());
}

#[test]
fn explicit_extension_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("one.png");
    let fig = Figure::single(Panel::new().line(Line::new(vec![0.0, 1.0], vec![0.0, 1.0])));
    assert_eq!(save(&fig, &p, Format::Png).unwrap(), vec![p.clone()]);
    assert!(p.exists());
    let s = dir.path().join("two.svg");
    assert_eq!(save(&fig, &s, Format::Svg).unwrap(), vec![s.clone()]);
    let both = save(&fig, dir.path().join("three.svg"), Format::Both).unwrap();
    assert_eq!(
        both,
        vec![dir.path().join("three.svg"), dir.path().join("three.png")]
    );
    no_temp_files(dir.path());
}

#[test]
fn stability_region_circle() {
    let g = Grid::from_fn((-2.0, 2.0), (-2.0, 2.0), 101, 101, |x, y| {
        x * x + y * y < 1.0
    });
    let fig = Figure::single(
        Panel::new()
            .x_label("p̃ (1)")
            .y_label("d̃ (1)")
            .grid(false)
            .region(
                Region::from_bool(&g, Color::STABLE_GREY, Some("stable"))
                    .boundary(Color::BLACK, 2.0),
            )
            .ref_line(RefLine::vertical(1.0).text("p̃ = 1")),
    );
    keep("region_circle", &fig);
    let png = render_png(&fig).unwrap();
    let (w, h, rgb) = decode(&png);
    assert_eq!((w, h), (800, 600));
    // Some pixels are the stable grey.
    let grey = rgb
        .chunks(3)
        .filter(|p| p[0] == 0xbe && p[1] == 0xbe && p[2] == 0xbe)
        .count();
    assert!(grey > 10_000, "grey pixels: {grey}");
    let svg = render_svg(&fig).unwrap();
    assert!(svg.contains("p\u{303} (1)"));
}

#[test]
fn graded_region_and_outside_legend() {
    let g = Grid::from_fn((0.0, 3.0), (0.0, 2.0), 61, 41, |x, y| (x + y) as u32);
    let fig = Figure::single(
        Panel::new()
            .legend(LegendPos::Outside)
            .region(Region::graded(
                g,
                Color::STABLE_GREY,
                Colormap::Viridis,
                "unstable",
            )),
    )
    .size(1000, 600);
    keep("graded", &fig);
    let svg = render_svg(&fig).unwrap();
    for n in 0..=5 {
        assert!(svg.contains(&format!("{n} unstable")));
    }
    render_png(&fig).unwrap();
}

#[test]
fn heatmap_with_colorbar_and_contour() {
    let g = Grid::from_fn((-1.0, 1.0), (-1.0, 1.0), 80, 60, |x, y| x * x - y * y);
    let fig = Figure::single(
        Panel::new()
            .x_label("P (1)")
            .y_label("D (1)")
            .heatmap(Heatmap::new(g.clone()).colorbar("max Re λ (1/s)"))
            .contour(Contour::new(g, vec![0.0]).color(Color::BLACK).label("zero")),
    );
    keep("heatmap", &fig);
    let svg = render_svg(&fig).unwrap();
    assert!(svg.contains("max Re λ (1/s)"));
    let (_, _, rgb) = decode(&render_png(&fig).unwrap());
    assert!(dark_pixels(&rgb) > 1000);
}

#[test]
fn contour_of_paraboloid_is_unit_circle() {
    let g = Grid::from_fn((-1.5, 1.5), (-1.5, 1.5), 121, 121, |x, y| x * x + y * y);
    let lines = contour_lines(&g, 1.0);
    assert_eq!(lines.len(), 1, "one closed curve");
    let c = &lines[0];
    assert!(c.len() > 100);
    assert_eq!(c.first(), c.last(), "closed");
    for (x, y) in c {
        let r = (x * x + y * y).sqrt();
        assert!((r - 1.0).abs() < 1e-2, "point ({x}, {y}) at radius {r}");
    }
    // Going once around.
    let angle: f64 = c
        .windows(2)
        .map(|w| {
            let a0 = w[0].1.atan2(w[0].0);
            let a1 = w[1].1.atan2(w[1].0);
            let mut d = a1 - a0;
            if d > PI {
                d -= 2.0 * PI;
            }
            if d < -PI {
                d += 2.0 * PI;
            }
            d
        })
        .sum();
    assert!((angle.abs() - 2.0 * PI).abs() < 1e-6);
}

#[test]
fn saddle_zero_level_is_the_diagonals() {
    // f = x² − y²: the zero level is |x| = |y|. Node spacing 0.02, so the
    // linear interpolation along an edge is off by at most O(h) near the origin.
    let g = Grid::from_fn((-1.0, 1.0), (-1.0, 1.0), 101, 101, |x, y| x * x - y * y);
    let lines = contour_lines(&g, 0.0);
    let n: usize = lines.iter().map(Vec::len).sum();
    assert!(n > 200);
    for l in &lines {
        for (x, y) in l {
            assert!((x.abs() - y.abs()).abs() < 0.02, "({x}, {y})");
        }
    }
    // Level curves off the saddle: x² − y² = 0.25 is two hyperbola branches.
    let branches = contour_lines(&g, 0.25);
    assert_eq!(branches.len(), 2);
}

#[test]
fn contour_skips_nan_cells() {
    let g = Grid::from_fn((-1.0, 1.0), (-1.0, 1.0), 41, 41, |x, y| {
        if x > 0.5 {
            f64::NAN
        } else {
            x * x + y * y
        }
    });
    let lines = contour_lines(&g, 0.25);
    assert!(!lines.is_empty());
    for l in &lines {
        for (x, _) in l {
            assert!(*x <= 0.5 + 1e-12);
        }
    }
}

#[test]
fn phase_portrait_scatter_arrows_annotations() {
    let g = Grid::from_fn((-3.0, 3.0), (-2.0, 2.0), 121, 81, |p, w| {
        0.5 * w * w - p.cos()
    });
    let orbit: Vec<(f64, f64)> = linspace(0.0, 2.0 * PI, 200)
        .iter()
        .map(|s| (0.8 * s.cos(), -0.8 * s.sin()))
        .collect();
    let fig = Figure::single(
        Panel::new()
            .x_label("φ (rad)")
            .y_label("φ̇ (rad/s)")
            .contour(Contour::new(g, linspace(-0.8, 1.5, 8)).color(Color::GREY))
            .line(Line::from_points(&orbit).arrows(4).label("orbit"))
            .scatter(
                Scatter::new(vec![(0.0, 0.0)])
                    .marker(Marker::FilledCircle)
                    .label("centre"),
            )
            .scatter(
                Scatter::new(vec![(PI, 0.0), (-PI, 0.0)])
                    .marker(Marker::Cross)
                    .label("saddle"),
            )
            .scatter(
                Scatter::new(vec![(1.0, 1.0)])
                    .marker(Marker::OpenCircle)
                    .label("unstable"),
            )
            .scatter(
                Scatter::new(vec![
                    (-1.0, 1.0),
                    (-1.5, 1.0),
                    (-2.0, 1.0),
                    (-2.5, 1.0),
                    (1.5, -1.0),
                ])
                .marker(Marker::Square)
                .point_labels(["A", "B", "C", "D", "E"]),
            )
            .arrow(Arrow::new((-2.0, -1.5), (-1.0, -1.5)))
            .annotate(
                Annotation::new(2.0, 1.5, "E = const").anchor(HAlign::Left, VAlign::Baseline),
            ),
    );
    keep("phase", &fig);
    let svg = render_svg(&fig).unwrap();
    for t in ["centre", "saddle", "unstable", "E = const", "orbit"] {
        assert!(svg.contains(t), "{t}");
    }
    render_png(&fig).unwrap();
}

#[test]
fn non_finite_empty_and_degenerate_data_do_not_panic() {
    let bad = vec![
        0.0,
        f64::NAN,
        2.0,
        f64::INFINITY,
        4.0,
        f64::NEG_INFINITY,
        6.0,
    ];
    let fig = Figure::new(2, 3)
        .panel(Panel::new().line(Line::new(linspace(0.0, 6.0, 7), bad.clone())))
        .panel(Panel::new().line(Line::new(Vec::<f64>::new(), Vec::<f64>::new())))
        .panel(Panel::new().line(Line::new(vec![1.0, 1.0, 1.0], vec![2.0, 2.0, 2.0])))
        .panel(Panel::new().y_log().line(Line::new(
            linspace(0.0, 6.0, 7),
            vec![-1.0, 0.0, 1e-3, 1e-2, f64::NAN, 1.0, 10.0],
        )))
        .panel(
            Panel::new()
                .x_range(f64::NAN, 3.0)
                .y_range(5.0, 5.0)
                .scatter(Scatter::new(vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)]))
                .heatmap(Heatmap::new(Grid::from_fn(
                    (0.0, 1.0),
                    (0.0, 1.0),
                    3,
                    3,
                    |_, _| f64::NAN,
                )))
                .contour(Contour::new(
                    Grid::from_fn((0.0, 1.0), (0.0, 1.0), 1, 1, |_, _| 1.0),
                    vec![f64::NAN, 0.5],
                ))
                .arrow(Arrow::new((0.0, 0.0), (0.0, 0.0)))
                .annotate(Annotation::new(f64::NAN, 0.0, "nowhere")),
        )
        .panel(
            Panel::new()
                .ref_line(RefLine::vertical(f64::INFINITY))
                .line(Line::new(vec![1e300, -1e300], vec![1e-300, 2e-300])),
        );
    keep("nonfinite", &fig);
    render_svg(&fig).unwrap();
    let png = render_png(&fig).unwrap();
    assert_eq!(png_size(&png), (2400, 1200));
    // Extreme magnitudes, and grids whose public fields disagree.
    let broken = Grid {
        x: (0.0, 1.0),
        y: (0.0, 1.0),
        nx: 5,
        ny: 5,
        values: vec![1.0; 3],
    };
    let broken_u = Grid {
        x: (0.0, 1.0),
        y: (0.0, 1.0),
        nx: 5,
        ny: 5,
        values: vec![1u32; 3],
    };
    let extreme = Figure::single(
        Panel::new()
            .line(Line::new(
                vec![-f64::MAX, f64::MAX],
                vec![f64::MIN_POSITIVE, f64::MAX],
            ))
            .heatmap(Heatmap::new(broken.clone()))
            .contour(Contour::new(broken.clone(), vec![0.5]))
            .region(
                Region::new(broken_u)
                    .category(1, Some(Color::GREY), Some("x"))
                    .boundary(Color::BLACK, 1.0),
            ),
    );
    render_svg(&extreme).unwrap();
    let loglog = Figure::single(
        Panel::new()
            .x_log()
            .y_log()
            .x_label("ω (rad/s)")
            .y_label("|G|")
            .line(Line::new(
                vec![0.0, 0.01, 0.1, 1.0, 10.0, 100.0],
                vec![1.0, 1.0, 0.99, 0.5, 0.01, 1e-4],
            )),
    );
    keep("loglog", &loglog);
    assert!(render_svg(&loglog).unwrap().contains("ω (rad/s)"));
    render_png(&extreme).unwrap();
    assert!(contour_lines(&broken, 0.5).is_empty());
    // A figure with no panels is a blank page, not an error.
    render_png(&Figure::new(1, 1)).unwrap();
}

#[test]
fn unwritable_path_is_an_error_naming_it() {
    let fig = Figure::single(Panel::new().line(Line::new(vec![0.0, 1.0], vec![1.0, 0.0])));
    let p = Path::new("/nonexistent-wobble-dir/sub/fig");
    match save(&fig, p, Format::Both) {
        Err(PlotError::Io { path, .. }) => assert!(path.starts_with("/nonexistent-wobble-dir/sub")),
        other => panic!("expected an I/O error, got {other:?}"),
    }
    // A directory standing where the file should go.
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("taken.png")).unwrap();
    let err = save(&fig, dir.path().join("taken.png"), Format::Png).unwrap_err();
    assert!(err.to_string().contains("taken.png"), "{err}");
    no_temp_files(dir.path());
}

#[test]
fn invalid_figures_and_grids_are_errors() {
    let p = Panel::new();
    let too_many = Figure::new(1, 1).panel(p.clone()).panel(p.clone());
    assert!(matches!(render_png(&too_many), Err(PlotError::Figure(_))));
    let tiny = Figure::single(p.clone()).size(0, 10);
    assert!(matches!(render_svg(&tiny), Err(PlotError::Figure(_))));
    let font = Figure::single(p).font_size(f64::NAN);
    assert!(matches!(render_svg(&font), Err(PlotError::Figure(_))));
    assert!(matches!(
        Grid::new((0.0, 1.0), (0.0, 1.0), 2, 2, vec![1.0; 3]),
        Err(PlotError::Grid(_))
    ));
    assert!(matches!(
        Grid::new((0.0, f64::NAN), (0.0, 1.0), 1, 1, vec![1.0]),
        Err(PlotError::Grid(_))
    ));
    assert!(Grid::new((0.0, 1.0), (0.0, 1.0), 2, 2, vec![1.0; 4]).is_ok());
}

#[test]
fn tilde_is_drawn_over_the_letter() {
    let fig = |t: &str| {
        Figure::single(
            Panel::new()
                .grid(false)
                .x_range(0.0, 1.0)
                .y_range(0.0, 1.0)
                .annotate(Annotation::new(0.5, 0.5, t).size(4.0)),
        )
        .size(400, 300)
    };
    let (_, _, plain) = decode(&render_png(&fig("p")).unwrap());
    let (_, _, tilde) = decode(&render_png(&fig("p\u{303}")).unwrap());
    let extra = dark_pixels(&tilde) as i64 - dark_pixels(&plain) as i64;
    assert!(extra > 30, "tilde added only {extra} dark pixels");
    // Greek letters render with ink (a missing glyph would still draw a box,
    // which the unit test on glyph ids rules out).
    let (_, _, empty) = decode(&render_png(&fig("")).unwrap());
    let (_, _, greek) = decode(&render_png(&fig("φψστωκζθαβ")).unwrap());
    let ink = |v: &[u8]| dark_pixels(v) as i64 - dark_pixels(&empty) as i64;
    assert!(ink(&plain) > 100, "p has ink {}", ink(&plain));
    assert!(
        ink(&greek) > 3 * ink(&plain),
        "greek ink {} vs p {}",
        ink(&greek),
        ink(&plain)
    );
}

#[test]
fn markup_plain_text() {
    assert_eq!(plain_text("s_t"), "st");
    assert_eq!(plain_text("E_{err} (J)"), "Eerr (J)");
    assert_eq!(plain_text("τ\u{303}_c = 2"), "τ\u{303}c = 2");
    assert_eq!(plain_text("a\\_b"), "a_b");
}

/// Issue 20: a panel title wider than its panel is caught at render time (PNG and SVG),
/// naming the label; the same title with room to spare renders. The title's width comes
/// from the embedded font (DejaVu Sans, ~0.6 em per character at 31 px ≈ 19 px per
/// character, so 60 characters ≈ 1100 px > an 800 px panel).
#[test]
fn overlong_panel_title_is_an_overflow_error() {
    let long = "x".repeat(60);
    let fig = Figure::new(1, 2)
        .panel(
            Panel::new()
                .title(&long)
                .line(Line::new(vec![0.0, 1.0], vec![0.0, 1.0])),
        )
        .panel(Panel::new().title("short"));
    for r in [render_png(&fig).map(|_| ()), render_svg(&fig).map(|_| ())] {
        match r {
            Err(PlotError::TextOverflow { labels, .. }) => {
                assert_eq!(labels.len(), 1, "{labels:?}");
                assert!(
                    labels[0].contains(&long) && labels[0].contains("its panel"),
                    "{}",
                    labels[0]
                );
            }
            other => panic!("expected a TextOverflow, got {other:?}"),
        }
    }
    let ok = Figure::new(1, 1)
        .size(2400, 600)
        .panel(Panel::new().title(&long));
    render_png(&ok).unwrap();
    render_svg(&ok).unwrap();
}

/// An overlong figure title is wrapped at spaces onto more lines (so its first and last
/// letters stay inside, the D.1/E.3 case of issue 20); a single word too long for the
/// figure is an overflow error naming the figure.
#[test]
fn overlong_figure_title_wraps_or_is_an_overflow_error() {
    let words =
        "Case D.1: PD controlled skateboard in the stable case with P less than P_c and negative a";
    let fig = Figure::new(1, 1)
        .size(1000, 700)
        .title(words)
        .panel(sim_figure().panels[0].clone());
    render_png(&fig).unwrap();
    let rgb = decode(&render_png(&fig).unwrap()).2;
    // Nothing dark in the outermost columns: the title did not run off the sides.
    let w = 1000usize;
    let edge_dark = rgb
        .chunks(3)
        .enumerate()
        .filter(|(i, p)| {
            (i % w < 2 || i % w >= w - 2) && (p[0] as u32 + p[1] as u32 + p[2] as u32) < 300
        })
        .count();
    assert_eq!(edge_dark, 0);
    let word = "y".repeat(80);
    let bad = Figure::new(1, 1).size(1000, 700).title(&word);
    match render_svg(&bad) {
        Err(PlotError::TextOverflow { figure, labels }) => {
            assert_eq!(figure, word);
            assert!(labels[0].contains("the figure"), "{}", labels[0]);
        }
        other => panic!("expected a TextOverflow, got {other:?}"),
    }
}

/// `png_max_width` rasterises a wider figure scaled down (issue 20: displayed PNGs ≤ 1600
/// px): 2400 × 1200 → 1600 × 800 exactly (the aspect ratio), with ink in both halves
/// (the whole figure, not a crop); the SVG keeps the full size.
#[test]
fn png_max_width_scales_the_bitmap_down() {
    let fig = Figure::new(1, 3)
        .size(2400, 1200)
        .panel(sim_figure().panels[0].clone())
        .panel(sim_figure().panels[1].clone())
        .panel(sim_figure().panels[2].clone())
        .png_max_width(1600);
    assert_eq!(fig.png_size(), (1600, 800));
    let (w, h, rgb) = decode(&render_png(&fig).unwrap());
    assert_eq!((w, h), (1600, 800));
    let right: Vec<u8> = rgb
        .chunks(3)
        .enumerate()
        .filter(|(i, _)| i % 1600 >= 1200)
        .flat_map(|(_, p)| p.to_vec())
        .collect();
    assert!(dark_pixels(&right) > 500, "right quarter has no ink");
    assert!(render_svg(&fig).unwrap().contains("width=\"2400\""));
    // Narrower than the limit: unchanged.
    assert_eq!(sim_figure().png_max_width(1600).png_size(), (1600, 1200));
}

/// `encode_png` (the Up filter and its own deflate level) decodes, by the png crate's
/// decoder, to exactly the pixels it was given at every level, as the png crate's own
/// encoder's file does, keeps the 300 dpi of the figures (pHYs), and a rendered figure
/// is the same image at level 1 as at level 6.
#[test]
fn encode_png_decodes_to_its_pixels_at_every_level() {
    // a picture with flat areas, gradients and noise (every filter residue occurs)
    let (w, h) = (173u32, 61u32);
    let mut rgb = Vec::with_capacity((w * h * 3) as usize);
    let mut seed = 12345u32;
    for y in 0..h {
        for x in 0..w {
            seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
            let noise = (seed >> 24) as u8;
            rgb.extend_from_slice(&[
                if x < 60 { 255 } else { (x * 7 + y) as u8 },
                if y < 20 { 30 } else { noise },
                (x ^ y) as u8,
            ]);
        }
    }
    let mut sizes = Vec::new();
    for level in [0, 1, 6, 9] {
        let bytes = encode_png(&rgb, w, h, level).unwrap();
        let dec = png::Decoder::new(&bytes[..]);
        let r = dec.read_info().unwrap();
        let dims = r.info().pixel_dims.expect("pHYs chunk");
        assert_eq!((dims.xppu, dims.yppu), (11811, 11811));
        assert_eq!(decode(&bytes), (w, h, rgb.clone()), "level {level}");
        sizes.push(bytes.len());
    }
    // level 0 stores, so it is the largest; 6 (the figures' level) is smaller than 1
    // (why it is kept). Level 9 is not always at most 6's size: zlib's lazy matching
    // at 9 gave 14 093 bytes here against 13 938 at 6, so that is not asserted
    assert!(sizes[1..].iter().all(|&n| n < sizes[0]), "{sizes:?}");
    assert!(sizes[2] < sizes[1], "{sizes:?}");
    // the png crate's own encoder (Up filter, default level): the same pixels
    let mut reference = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut reference, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_filter(png::FilterType::Up);
        enc.write_header().unwrap().write_image_data(&rgb).unwrap();
    }
    assert_eq!(decode(&reference).2, rgb);
    // a rendered figure: the file at the figures' level decodes to the same image as at 6
    let png1 = render_png(&sim_figure()).unwrap();
    let (fw, fh, pixels) = decode(&png1);
    assert_eq!(png_size(&png1), (fw, fh));
    let png6 = encode_png(&pixels, fw, fh, 6).unwrap();
    assert_eq!(decode(&png6).2, pixels);
    assert!(dark_pixels(&pixels) > 100, "the figure has ink");
}
