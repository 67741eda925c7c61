//! `wobble portrait`: the figures of §2.2.5 and Appendix B through the binary. The tests read
//! the CSV data behind each figure (never the image bytes): Table 2.2 at the representative
//! points, equilibrium types per panel, separatrices on the saddle's level of c₂ (2.2.18),
//! files written whole (no temporary files left), and bad input as one-line errors.

use crate::common;
use common::wobble;

use std::path::Path;
use wobble::energy::conserved_c2;
use wobble::Params;

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

fn no_temporary_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!n.contains(".tmp"), "leftover {n}");
    }
}

fn run_figure(name: &str, dir: &Path, res: &str) -> String {
    let (code, out, err) = wobble(&[
        "portrait",
        name,
        "--out",
        dir.to_str().unwrap(),
        "--resolution",
        res,
    ]);
    assert_eq!(code, 0, "{err}");
    out
}

#[test]
fn fig2_7_domains_and_table_2_2() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out = run_figure("fig2.7", dir, "80");
    for f in [
        "fig2.7.svg",
        "fig2.7.png",
        "fig2.7_domains.csv",
        "fig2.7_boundaries.csv",
        "table2.2.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing: {out}");
        assert!(out.contains(f), "{out}");
    }
    no_temporary_files(dir);
    // Table 2.2, ours (direct counting at one point per domain) vs the thesis: all agree
    let (h, rows) = read_csv(&dir.join("table2.2.csv"));
    assert_eq!(rows.len(), 5);
    let expected = [
        ("I", "stab.", "1"),
        ("II", "unstab.", "3"),
        ("III", "unstab.", "1"),
        ("IV", "stab.", "3"),
        ("V", "stab.", "5"),
    ];
    for (r, (d, st, n)) in rows.iter().zip(expected) {
        assert_eq!(r[col(&h, "domain")], d);
        assert_eq!(r[col(&h, "origin_ours")], st);
        assert_eq!(r[col(&h, "origin_thesis")], st);
        assert_eq!(r[col(&h, "equilibria_ours")], n);
        assert_eq!(r[col(&h, "agree")], "true");
    }
    assert!(!out.contains("DISAGREES"), "{out}");
    // the map holds all five domains on the 80 × 80 grid, each cell consistent with Table 2.2
    let (h, rows) = read_csv(&dir.join("fig2.7_domains.csv"));
    assert_eq!(rows.len(), 80 * 80);
    let mut seen = std::collections::BTreeSet::new();
    for r in &rows {
        let d = &r[col(&h, "domain")];
        let n: usize = r[col(&h, "equilibria")].parse().unwrap();
        let o = &r[col(&h, "origin")];
        let want = match d.as_str() {
            "I" => Some(("stable", 1)),
            "II" => Some(("unstable", 3)),
            "III" => Some(("unstable", 1)),
            "IV" => Some(("stable", 3)),
            "V" => Some(("stable", 5)),
            _ => None,
        };
        if let Some((wo, wn)) = want {
            assert_eq!((o.as_str(), n), (wo, wn));
            seen.insert(d.clone());
        }
    }
    assert_eq!(seen.len(), 5, "{seen:?}");
    // the boundaries: the stability line ends on ζ_g − 4ζ_V = 1, the edge at sinh(π/2)
    let (h, rows) = read_csv(&dir.join("fig2.7_boundaries.csv"));
    for r in &rows {
        let (zg, zv): (f64, f64) = (
            r[col(&h, "zeta_g")].parse().unwrap(),
            r[col(&h, "zeta_V")].parse().unwrap(),
        );
        match r[col(&h, "curve")].as_str() {
            c if c.starts_with("stability") => assert!((zg - 4.0 * zv - 1.0).abs() < 1e-12),
            c if c.starts_with("edge") => {
                assert!((zg - std::f64::consts::FRAC_PI_2.sinh()).abs() < 1e-12)
            }
            // the tangency curve lies on the stable side of (2.2.28)
            _ => assert!(zg - 4.0 * zv < 1.0 + 1e-9, "({zg}, {zv})"),
        }
    }
}

/// The parameters of each panel from `STEM_parameters.csv`.
fn panel_params(dir: &Path, stem: &str) -> Vec<(String, Params)> {
    let (h, rows) = read_csv(&dir.join(format!("{stem}_parameters.csv")));
    rows.iter()
        .map(|r| {
            let g = |k: &str| r[col(&h, k)].parse::<f64>().unwrap();
            let p = Params {
                h: g("h"),
                m: g("m"),
                g: g("g"),
                l: g("l"),
                kappa_deg: g("kappa_deg"),
                a: g("a"),
                s_t: g("s_t"),
                V: g("V"),
                ..Params::default()
            };
            (r[0].clone(), p)
        })
        .collect()
}

fn panel_types(dir: &Path, stem: &str) -> Vec<(String, Vec<String>)> {
    let (h, rows) = read_csv(&dir.join(format!("{stem}_equilibria.csv")));
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for r in rows {
        let d = r[col(&h, "domain")].clone();
        let t = r[col(&h, "type")].clone();
        match out.iter_mut().find(|x| x.0 == d) {
            Some(x) => x.1.push(t),
            None => out.push((d, vec![t])),
        }
    }
    out
}

#[test]
fn fig2_8_centres_saddles_and_separatrices_on_the_saddle_level() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out = run_figure("fig2.8", dir, "80");
    assert!(dir.join("fig2.8.png").is_file() && dir.join("fig2.8.svg").is_file());
    assert!(
        out.contains("θ_h = 4"),
        "the caption names the parameters: {out}"
    );
    no_temporary_files(dir);
    let types = panel_types(dir, "fig2.8");
    let c = || "centre".to_string();
    let s = || "saddle".to_string();
    assert_eq!(
        types,
        vec![
            ("I".into(), vec![c()]),
            ("II".into(), vec![c(), s(), c()]),
            ("III".into(), vec![s()]),
            ("IV".into(), vec![s(), c(), s()]),
            ("V".into(), vec![c(), s(), c(), s(), c()]),
        ]
    );
    // θ_h = 4 exactly, a = 0
    for (_, p) in panel_params(dir, "fig2.8") {
        let th = p.h / p.l * p.kappa_deg.to_radians().tan();
        assert!((th - 4.0).abs() < 1e-12 && p.a == 0.0);
    }
    // every separatrix point is on its saddle's level of the conserved c₂ (a = 0), and stays
    // in the strip |φ| ≤ π/2; domain I has none
    let params = panel_params(dir, "fig2.8");
    let (h, rows) = read_csv(&dir.join("fig2.8_curves.csv"));
    let mut per_domain = std::collections::BTreeMap::<String, usize>::new();
    for r in rows.iter().filter(|r| r[col(&h, "kind")] == "separatrix") {
        let d = &r[col(&h, "domain")];
        let p = &params.iter().find(|x| &x.0 == d).unwrap().1;
        let id = &r[col(&h, "id")];
        let phi_s: f64 = id
            .split_whitespace()
            .nth(1)
            .and_then(|w| w.strip_prefix("φ*="))
            .unwrap()
            .parse()
            .unwrap();
        let (phi, sigma): (f64, f64) = (
            r[col(&h, "phi")].parse().unwrap(),
            r[col(&h, "sigma")].parse().unwrap(),
        );
        assert!(phi.abs() <= std::f64::consts::FRAC_PI_2 + 1e-9);
        let level = conserved_c2(p, 0.0, phi_s);
        let c2 = conserved_c2(p, sigma, phi);
        assert!(
            (c2 - level).abs() < 1e-6 * level.abs(),
            "{d}: c₂ = {c2} off the saddle level {level} at ({phi}, {sigma})"
        );
        *per_domain.entry(d.clone()).or_default() += 1;
    }
    assert!(!per_domain.contains_key("I"));
    for d in ["II", "III", "IV", "V"] {
        assert!(
            per_domain.get(d).copied().unwrap_or(0) > 50,
            "{per_domain:?}"
        );
    }
    // and level curves in every panel
    for d in ["I", "II", "III", "IV", "V"] {
        assert!(rows
            .iter()
            .any(|r| r[col(&h, "domain")] == d && r[col(&h, "kind")] == "level"));
    }
    // Table 2.2 is compared here too
    assert!(
        out.contains("Table 2.2 / V") && !out.contains("DISAGREES"),
        "{out}"
    );
}

#[test]
fn appendix_b_foci_are_stable_for_positive_a_and_unstable_for_negative_a() {
    let tmp = tempfile::tempdir().unwrap();
    for (stem, focus, sign) in [
        ("figB.1", "stable-focus", 1.0),
        ("figB.2", "unstable-focus", -1.0),
    ] {
        // each run replaces its output folder as a whole: one folder per figure
        let dir = &tmp.path().join(stem);
        run_figure(stem, dir, "60");
        no_temporary_files(tmp.path());
        let types = panel_types(dir, stem);
        assert_eq!(types.len(), 5);
        for (d, ts) in &types {
            assert!(
                ts.iter().all(|t| t == "saddle" || t == focus),
                "{stem} {d}: {ts:?}"
            );
        }
        assert_eq!(types[4].1.iter().filter(|t| *t == focus).count(), 3);
        for (_, p) in panel_params(dir, stem) {
            assert_eq!(p.a.signum(), sign);
        }
        // trajectories are drawn in every panel
        let (h, rows) = read_csv(&dir.join(format!("{stem}_curves.csv")));
        for d in ["I", "II", "III", "IV", "V"] {
            assert!(rows
                .iter()
                .any(|r| r[col(&h, "domain")] == d && r[col(&h, "kind")] == "trajectory"));
        }
    }
}

#[test]
fn fig2_6_crossings_are_the_equilibria() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    run_figure("fig2.6", dir, "60");
    let (_, rows) = read_csv(&dir.join("fig2.6_crossings.csv"));
    let x: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(x.len(), 5, "{x:?}");
    assert!((x[0] + x[4]).abs() < 1e-14 && (x[1] + x[3]).abs() < 1e-14 && x[2] == 0.0);
    // f = sinh φ equals g = ζ_g sin φ + 2ζ_V (sin 2φ − sin 4φ) there (ζ_g = 1, ζ_V = 0.3)
    for &p in &x {
        let g = p.sin() + 0.6 * ((2.0 * p).sin() - (4.0 * p).sin());
        assert!((p.sinh() - g).abs() < 1e-13, "{p}");
    }
    let (h, rows) = read_csv(&dir.join("fig2.6.csv"));
    assert_eq!(h, ["phi", "f", "g"]);
    assert!(rows.len() >= 200);
}

#[test]
fn portrait_at_any_parameters() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("new/folder");
    let (code, out, err) = wobble(&[
        "portrait",
        "--set",
        "a=0",
        "--out",
        dir.to_str().unwrap(),
        "--resolution",
        "60",
    ]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "portrait.svg",
        "portrait.png",
        "portrait_equilibria.csv",
        "portrait_curves.csv",
        "portrait_graphical.csv",
        "portrait_crossings.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f}: {out}");
    }
    no_temporary_files(&dir);
    // the Table 2.1/3.2 board with a = 0: saddle, centre, saddle
    let (h, rows) = read_csv(&dir.join("portrait_equilibria.csv"));
    let t: Vec<&str> = rows.iter().map(|r| r[col(&h, "type")].as_str()).collect();
    assert_eq!(t, ["saddle", "centre", "saddle"]);
}

fn one_line_error(args: &[&str], needle: &str) {
    let (code, out, err) = wobble(args);
    assert_eq!(code, 2, "{args:?}: {out}{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

#[test]
fn bad_input_is_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().to_str().unwrap();
    one_line_error(
        &["portrait", "fig9.9", "--out", d],
        "fig2.6, fig2.7, fig2.8, figB.1, figB.2",
    );
    let file = tmp.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    one_line_error(
        &["portrait", "fig2.6", "--out", file.to_str().unwrap()],
        "is a file",
    );
    one_line_error(
        &["portrait", "fig2.8", "--set", "V=3", "--out", d],
        "own representative parameters",
    );
    one_line_error(&["portrait", "--model", "pd", "--out", d], "constant-speed");
    let fresh = tmp.path().join("out");
    one_line_error(
        &[
            "portrait",
            "fig2.7",
            "--resolution",
            "5",
            "--out",
            fresh.to_str().unwrap(),
        ],
        "resolution = 5: a whole number with 20 ≤ resolution ≤ 2000",
    );
    one_line_error(&["portrait", "--set", "s_t=-3", "--out", d], "s_t");
    // nothing was written by the failed runs
    let left: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn list_names_every_figure() {
    let (code, out, _) = wobble(&["portrait", "--list"]);
    assert_eq!(code, 0);
    for f in ["fig2.6", "fig2.7", "fig2.8", "figB.1", "figB.2"] {
        assert!(out.contains(f));
    }
}
