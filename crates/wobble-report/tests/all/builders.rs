//! What the figure builders draw and compare — series, labels, panel titles and the
//! comparisons' numbers and agree flags — not pixels. The expected numbers are the
//! thesis's printed values or closed forms named beside each assertion.

use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::ModelKind;
use wobble_plot::{Figure, Layer, Panel};
use wobble_report::charts;
use wobble_report::compare::{Comparison, Val};
use wobble_report::reproduce::report::{Report, Section};
use wobble_report::simulation::{panels_for, simulation_figure, SimPanel};

const QUIET: &(dyn Fn(&str, usize, usize) + Sync) = &|_, _, _| {};

/// Every legend label of a panel (lines, markers, regions' categories, contours,
/// reference lines).
fn labels(p: &Panel) -> Vec<String> {
    let mut out = Vec::new();
    for l in &p.layers {
        match l {
            Layer::Line(x) => out.extend(x.label.clone()),
            Layer::Scatter(x) => out.extend(x.label.clone()),
            Layer::Contour(x) => out.extend(x.label.clone()),
            Layer::RefLine(x) => out.extend(x.label.clone()),
            Layer::Region(r) => out.extend(r.categories.iter().filter_map(|c| c.label.clone())),
            Layer::Heatmap(h) => out.extend(h.colorbar.clone()),
            _ => {}
        }
    }
    out
}

fn lines(p: &Panel) -> usize {
    p.layers
        .iter()
        .filter(|l| matches!(l, Layer::Line(x) if !x.x.is_empty()))
        .count()
}

fn has(fig: &Figure, panel: usize, label: &str) -> bool {
    labels(&fig.panels[panel]).iter().any(|l| l == label)
}

fn find<'a>(cmp: &'a [Comparison], quantity_starts: &str) -> &'a Comparison {
    cmp.iter()
        .find(|c| c.quantity.starts_with(quantity_starts))
        .unwrap_or_else(|| panic!("no comparison `{quantity_starts}` in {cmp:#?}"))
}

fn num(v: &Val) -> f64 {
    v.num().expect("a number")
}

/// Fig 2.4: one panel in the V–s_t plane with the stable sweep, s_t,c(V) (2.1.47a) and
/// m g h; the closed forms it compares are exact.
#[test]
fn fig2_4_draws_the_critical_stiffness_over_the_sweep() {
    let c = charts::build("fig2.4", 40, QUIET).unwrap();
    assert_eq!(c.figure.panels.len(), 1);
    let p = &c.figure.panels[0];
    assert_eq!(p.x.label, "V (m/s)");
    assert_eq!(p.y.label, "s_t (N m)");
    for l in [
        "s_{t,c}(V) (2.1.47a)",
        "stable (roots of (2.1.43))",
        "m g h = s_{t,c}(0)",
    ] {
        assert!(has(&c.figure, 0, l), "{l} missing from {:?}", labels(p));
    }
    assert_eq!(c.grids.len(), 1);
    assert_eq!(c.grids[0].grid.cells.len(), 40 * 40);
    assert_eq!(c.tables[0].header, ["V", "s_t_c"]);
    // s_t,c(0) = m g h of Table 2.1: 75 · 9.81 · 0.85 = 625.3875 N m
    let mgh = find(&c.compared, "s_t,c(0) = m g h");
    assert!((num(&mgh.ours) - 625.3875).abs() < 1e-9, "{mgh:?}");
    assert!(mgh.agree && mgh.rel_diff.unwrap() < 1e-12);
    // the zero of s_t,c is √(g l/tan κ) ((2.1.47b) at s_t = 0)
    let z = find(&c.compared, "speed where s_t,c = 0");
    assert!(z.agree && z.rel_diff.unwrap() < 1e-12);
    // every comparison judged with the chart tolerance of its source
    for k in &c.compared {
        let tol = charts::tolerance(&k.source, 40);
        assert_eq!(k.agree, k.rel_diff.is_some_and(|r| r <= tol), "{k:?}");
    }
}

/// Fig 3.5: nine a–D panels (P = 50, 300, 800 N m by V = 0, 1, 4 m/s), each with the
/// zero line of (3.3.13a) and its P_c in the title; the sweep agrees with the sign rule
/// (3.3.13) on (almost) every cell.
#[test]
fn fig3_5_draws_nine_panels_that_agree_with_the_sign_rule() {
    let c = charts::build("fig3.5", 12, QUIET).unwrap();
    assert_eq!(c.figure.panels.len(), 9);
    assert_eq!(c.grids.len(), 9);
    for (k, p) in c.figure.panels.iter().enumerate() {
        let title = p.title.as_deref().unwrap();
        assert!(title.contains("(P_c ="), "{title}");
        assert!(
            labels(p).iter().any(|l| l == "(3.3.13a) = 0"),
            "panel {k}: {:?}",
            labels(p)
        );
    }
    // the three V = 0 panels have no (3.3.13b) hyperbola (D = −s_t h l/(V tan κ a))
    assert_eq!(lines(&c.figure.panels[0]), 1);
    assert_eq!(lines(&c.figure.panels[3]), 3);
    assert_eq!(c.compared.len(), 9);
    for k in &c.compared {
        assert!(k
            .quantity
            .starts_with("fraction of cells agreeing with (3.3.13)"));
        assert!(num(&k.ours) > 0.97, "{k:?}");
        assert_eq!(num(&k.thesis), 1.0);
    }
}

/// Fig 3.10: the overlay of every speed and five single-speed panels; τ_c = 2/α_g agrees
/// with the thesis's 0.588715 s (3.4.29) to its printed digits, V* with (3.3.15).
#[test]
fn fig3_10_overlays_five_speeds_and_matches_tau_c() {
    let c = charts::build("fig3.10", 12, QUIET).unwrap();
    assert_eq!(c.figure.panels.len(), 6);
    assert_eq!(c.figure.panels[0].title.as_deref(), Some("all speeds"));
    let overlay = labels(&c.figure.panels[0]);
    assert_eq!(
        overlay.iter().filter(|l| l.starts_with("Hopf, ")).count(),
        5
    );
    assert!(overlay.iter().any(|l| l == "SN line (3.4.11)"));
    assert!(overlay.iter().any(|l| l == "stable at V* (root counting)"));
    for p in &c.figure.panels[1..] {
        assert!(p.title.as_deref().unwrap().contains("τ̃ ="));
        assert_eq!(p.x.label, "p̃");
    }
    let tau = find(&c.compared, "τ_c = 2/α_g");
    assert_eq!(tau.source, "thesis (3.4.29)");
    assert!(tau.agree && (num(&tau.ours) - 0.588715).abs() < 1e-6);
    assert!(find(&c.compared, "V* [m/s]").agree);
    assert_eq!(c.grids.len(), 5);
}

/// Fig 3.9: s̃_t,c(a) (3.4.31) with its maximum 142.125 N m at a = l (thesis §3.4.2).
#[test]
fn fig3_9_marks_the_maximum_critical_stiffness() {
    let c = charts::build("fig3.9", 50, QUIET).unwrap();
    assert!(has(&c.figure, 0, "maximum at a = l"));
    assert!(has(
        &c.figure,
        0,
        "s̃_{t,c}(a) = m g a^2 tan κ/(4 l) (3.4.31)"
    ));
    let m = find(&c.compared, "max s̃_t,c at a = l");
    assert!(m.agree, "{m:?}");
    assert!((num(&m.ours) - 142.125).abs() < 1e-3);
}

/// Bad input: an unknown figure names the known ones; a resolution below 10 is refused.
#[test]
fn unknown_figures_and_tiny_resolutions_are_errors() {
    let e = charts::build("fig9.9", 50, QUIET).unwrap_err().to_string();
    assert!(
        e.contains("unknown figure `fig9.9`") && e.contains("fig3.11"),
        "{e}"
    );
    let e = charts::build("fig2.4", 5, QUIET).unwrap_err().to_string();
    assert!(e.contains("--resolution 5"), "{e}");
}

/// The simulation figure: the four panels of the appendices, the energy error for the
/// self-balancing boards and the control torque for the controlled ones.
#[test]
fn simulation_figure_has_the_thesis_panels() {
    assert_eq!(panels_for(ModelKind::SelfBalancing)[3], SimPanel::Energy);
    assert_eq!(panels_for(ModelKind::DelayedPd)[3], SimPanel::Torque);
    let case = wobble::cases::get("E.1").unwrap();
    let opts = SimOptions::default().t_end(2.0);
    let sim = simulate(case.model, &case.params, &opts, HistoryKind::StraightLine).unwrap();
    let s = sim.sample(200).unwrap();
    let fig = simulation_figure(&s, case.model, "E.1");
    assert_eq!(fig.title.as_deref(), Some("E.1"));
    let titles: Vec<_> = fig
        .panels
        .iter()
        .map(|p| p.title.clone().unwrap())
        .collect();
    assert_eq!(
        titles,
        [
            "tilt of the skater",
            "heading of the board",
            "path of the board's point S",
            "control torque"
        ]
    );
    assert!(fig.panels[2].equal_aspect);
    for p in &fig.panels {
        assert_eq!(lines(p), 1);
    }
}

/// The report: summary.json counts agreements, and index.html shows each section with
/// its comparisons, a disagreement marked and explained.
#[test]
fn report_counts_and_renders_agreements_and_disagreements() {
    let sec = Section {
        id: "Figure 9.1".into(),
        title: "a test".into(),
        text: vec!["One paragraph.".into()],
        figures: vec!["charts/fig9.1/fig9.1.png".into()],
        comparisons: vec![
            Comparison::number("a", "V_c [m/s]", 1.0, 1.0, 1e-9),
            Comparison::number("b", "P_c [N m]", 2.0, 1.0, 1e-9).because("a reason"),
            Comparison::number("c", "r", 1.0, 1.0, 1e-9).because("see docs/ERRATA.md"),
        ],
        ..Default::default()
    };
    let r = Report {
        groups: vec![("Group".into(), vec![sec])],
    };
    let j = r.summary_json("now", "full");
    assert_eq!(j["agree"], 2);
    assert_eq!(j["disagree"], 1);
    assert_eq!(j["items"][1]["rel_diff"], 1.0);
    assert_eq!(j["items"][1]["why"], "a reason");
    let h = r.html("now", "full");
    assert!(h.contains("<section id=\"figure-9-1\">"));
    // laid out for the device's width, tables scroll instead of widening the page
    assert!(h.contains("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"));
    assert!(h.contains("2 of 3 compared quantities agree"));
    assert!(h.contains("<td class=\"no\">disagree</td><td>a reason</td>"));
    // the verdict box on top: counts, the disagreement with its reason and a link to
    // its section; the section marked in the contents
    let top = &h[..h.find("<nav").unwrap()];
    assert!(top.contains("<strong>3</strong> quantities compared"));
    // a cited document is a link into the report's copy of it
    assert!(h.contains("see <a href=\"docs/ERRATA.md\">docs/ERRATA.md</a>"));
    assert!(top.contains("<strong class=\"no\">1 disagree</strong>"));
    assert!(top.contains(
        "<tr><td>P_c [N m]</td><td>2.00000</td><td>1.00000</td><td>a reason</td>\
         <td><a href=\"#figure-9-1\">Figure 9.1</a></td></tr>"
    ));
    assert!(top.contains("<a href=\"summary.json\">summary.json</a>"));
    // a figure: a caption in <figcaption>, alt text saying what it shows, lazily loaded,
    // the SVG linked
    assert!(h.contains(
        "<img src=\"charts/fig9.1/fig9.1.png\" alt=\"Figure 9.1 — a test\" loading=\"lazy\">"
    ));
    assert!(h.contains(
        "<figcaption>Figure 9.1 — a test <a href=\"charts/fig9.1/fig9.1.svg\">(SVG for print)</a></figcaption>"
    ));
    // every section ends with a way back to the contents and the verdict
    assert_eq!(h.matches("<a href=\"#contents\">↑ contents</a>").count(), 1);
    assert!(h.contains("id=\"contents\"") && h.contains("id=\"verdict\""));
    assert!(
        h.contains("<a href=\"#figure-9-1\">Figure 9.1</a> <span class=\"no\">(1 disagree)</span>")
    );
}

/// Table 2.2 at the five representative points: domain, stability of the origin and the
/// number of equilibria, 15 comparisons with the thesis's table, all agreeing.
#[test]
fn table_2_2_compares_fifteen_entries_that_agree() {
    let (cmp, table) = wobble_report::portraits::table_2_2().unwrap();
    assert_eq!(cmp.len(), 15);
    assert!(cmp.iter().all(|c| c.agree), "{cmp:#?}");
    assert!(cmp.iter().all(|c| c.id.starts_with("Table 2.2 / ")));
    assert_eq!(table.rows.len(), 5);
    assert_eq!(table.header[0], "domain");
}

/// Fig 2.6 written into a folder: the figure (PNG and SVG) and its CSVs, named relative
/// to the folder; the PNG's size read from its header is the figure's.
#[test]
fn fig2_6_writes_its_figure_and_data() {
    let dir = tempfile::tempdir().unwrap();
    let po = wobble_report::portraits::build("fig2.6", true, dir.path()).unwrap();
    assert_eq!(po.name, "fig2.6");
    assert!(!po.files.is_empty() && !po.svg.is_empty() && !po.csv.is_empty());
    let png = dir.path().join(&po.files[0]);
    let (w, h) = wobble_report::reproduce::report::png_size(&png).unwrap();
    assert!(w >= 100 && h >= 100, "{w}×{h}");
    assert_eq!(
        wobble_report::reproduce::report::png_size(&dir.path().join(&po.csv[0])),
        None
    );
    for f in po.all_files() {
        assert!(f.is_relative(), "{}", f.display());
        assert!(dir.path().join(&f).is_file(), "{}", f.display());
    }
}

/// Numbers in prose are rounded to the digits that mean something; a difference against
/// a thesis value of 0 is shown as the absolute one.
#[test]
fn prose_numbers_are_rounded_and_zero_references_give_absolute_differences() {
    use wobble_report::reproduce::report::{fmt_param, fmt_sig};
    assert_eq!(fmt_sig(1.3248910227377915, 4), "1.325");
    assert_eq!(fmt_sig(37.820250601992974, 4), "37.82");
    assert_eq!(fmt_sig(0.022076527625090655, 4), "0.02208");
    assert_eq!(fmt_param(std::f64::consts::FRAC_PI_3), "1.0472");
    for (x, s) in [
        (100.0, "100"),
        (0.05, "0.05"),
        (0.3937, "0.3937"),
        (0.294, "0.294"),
    ] {
        assert_eq!(fmt_param(x), s);
    }
    let r = Report {
        groups: vec![(
            "G".into(),
            vec![Section {
                id: "S".into(),
                comparisons: vec![Comparison::number("z", "extra cells", 450.0, 0.0, 0.5)],
                ..Default::default()
            }],
        )],
    };
    let h = r.html("now", "full");
    assert!(h.contains("<td>4.5e2 (abs.)</td>"), "{h}");
    // verdicts in one spelling on the page
    let w = Report {
        groups: vec![(
            "G".into(),
            vec![Section {
                id: "S".into(),
                comparisons: vec![Comparison::words(
                    "v",
                    "verdict",
                    "statically-unstable",
                    "statically unstable",
                    true,
                )],
                ..Default::default()
            }],
        )],
    }
    .html("now", "full");
    assert!(
        w.contains("<td>statically unstable</td><td>statically unstable</td>"),
        "{w}"
    );
    // no reason in any row: no empty why column
    let main = &h[h.find("<main>").unwrap()..];
    assert!(!main.contains("<th>why</th>"), "{main}");
}

/// A phase figure built with Fig 2.7's domain map handed in (as `wobble reproduce` does) is
/// the same, file for file, as one that computes its own; a map of another size is refused.
#[test]
fn shared_domain_map_gives_the_same_figure() {
    use wobble_report::portraits::{build_sharing, build_with, fig2_7_map};
    let n = 40;
    let (own, shared) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let map = fig2_7_map(n).unwrap();
    let a = build_with("figB.1", n, own.path()).unwrap();
    let b = build_sharing("figB.1", n, shared.path(), Some(&map)).unwrap();
    assert_eq!(a.all_files(), b.all_files());
    for f in a.all_files() {
        let (x, y) = (
            std::fs::read(own.path().join(&f)).unwrap(),
            std::fs::read(shared.path().join(&f)).unwrap(),
        );
        assert!(x == y, "{} differs", f.display());
    }
    let err = build_sharing("fig2.7", n + 1, shared.path(), Some(&map)).unwrap_err();
    assert!(err.to_string().contains("40 × 40"), "{err}");
}

/// The delay-plane chart: axes in the metadata table's symbols (`τ_P (s)`, `τ_D (s)`,
/// PARAMETERS in wobble/src/params/keys.rs), the crossing curves and their direction ticks
/// drawn, and the curves' table equal, point for point, to the library's closed form
/// (`two_delays::plane_curves` over the chart's box); with τ_D on the x axis the same
/// table. Gains of 0 leave no plane: no curve, no table.
#[test]
fn delay_plane_chart_draws_the_crossing_curves_and_writes_them() {
    use wobble::sweep::{SweepAxis, SweepOptions};
    assert_eq!(charts::axis_label("tau_P"), "τ_P (s)");
    assert_eq!(charts::axis_label("tau_D"), "τ_D (s)");
    assert_eq!(charts::axis_label("tau"), "τ (s)");
    // M_max is in the table too (issue 27's torque limit, unit N m)
    assert_eq!(charts::axis_label("M_max"), "M_max (N m)");
    let e1 = wobble::cases::get("E.1").unwrap().params;
    let chart = |p: wobble::Params, x: &str, y: &str| {
        let spec = SweepOptions::new(
            ModelKind::DelayedPd,
            p,
            SweepAxis::new(x, 0.0, 0.6, 12).unwrap(),
            SweepAxis::new(y, 0.0, 0.5, 10).unwrap(),
        )
        .unwrap();
        charts::sweep_chart(spec, QUIET).unwrap()
    };
    let out = chart(e1, "tau_P", "tau_D");
    let panel = &out.figure.panels[0];
    assert_eq!(panel.x.label, "τ_P (s)");
    assert_eq!(panel.y.label, "τ_D (s)");
    assert!(has(&out.figure, 0, "crossing curve (Gu–Niculescu–Chen)"));
    assert!(has(
        &out.figure,
        0,
        "tick: side where that root pair is unstable"
    ));
    let t = out
        .tables
        .iter()
        .find(|t| t.name == "sweep_delayed-pd_tau_P_tau_D_crossing_curves")
        .expect("the curves' table");
    let curves = wobble::linear::two_delays::plane_curves(&e1, 0.6, 0.5).unwrap();
    let points: Vec<_> = curves.iter().flat_map(|c| c.points.iter()).collect();
    assert_eq!(t.rows.len(), points.len());
    for (row, pt) in t.rows.iter().zip(&points) {
        assert_eq!(num(&row[4]), pt.omega);
        assert_eq!((num(&row[5]), num(&row[6])), (pt.tau_p, pt.tau_d));
        assert_eq!(num(&row[8]), pt.re_dlambda_dtau_d);
    }
    // swapped axes: τ_D horizontal, the box read the other way round
    let swapped = chart(e1, "tau_D", "tau_P");
    let t2 = &swapped.tables[0];
    let curves = wobble::linear::two_delays::plane_curves(&e1, 0.5, 0.6).unwrap();
    assert_eq!(
        t2.rows.len(),
        curves.iter().map(|c| c.points.len()).sum::<usize>()
    );
    let mut no_d = e1;
    no_d.D = 0.0;
    let none = chart(no_d, "tau_P", "tau_D");
    assert!(none.tables.is_empty());
    assert!(!has(&none.figure, 0, "crossing curve (Gu–Niculescu–Chen)"));
}
