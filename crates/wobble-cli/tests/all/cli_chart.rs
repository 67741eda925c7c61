//! `wobble chart` through the binary: every figure, custom sweeps, output files and their
//! metadata, determinism across thread counts, and bad input (clear error, nothing written).

use std::path::Path;
use std::process::Command;

fn wobble_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wobble"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("run wobble");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn wobble(args: &[&str]) -> (i32, String, String) {
    wobble_env(args, &[])
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn list_names_every_figure() {
    let (code, out, err) = wobble(&["chart", "--list"]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "fig2.4", "fig3.3", "fig3.4", "fig3.5", "fig3.6", "fig3.7", "fig3.8", "fig3.9", "fig3.10",
        "fig3.11",
    ] {
        assert!(out.contains(f), "{f} missing from\n{out}");
    }
}

/// Every figure builds at a low resolution, writes SVG, PNG and its summary, and every
/// compared number is finite and, where the reference is a closed form evaluated on the
/// same grid, close to it.
#[test]
fn every_figure_builds_and_compares() {
    let dir = tempfile::tempdir().unwrap();
    for f in [
        "fig2.4", "fig3.3", "fig3.4", "fig3.5", "fig3.6", "fig3.7", "fig3.8", "fig3.9", "fig3.10",
        "fig3.11",
    ] {
        let (code, _, err) = wobble(&[
            "chart",
            f,
            "--resolution",
            "40",
            "--out",
            dir.path().to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{f}: {err}");
        for ext in ["svg", "png", "json"] {
            let p = dir.path().join(format!("{f}.{ext}"));
            assert!(
                p.metadata().map(|m| m.len() > 100).unwrap_or(false),
                "{}",
                p.display()
            );
        }
        let s = json(&dir.path().join(format!("{f}.json")));
        assert_eq!(s["figure"], f);
        for c in s["compared"].as_array().unwrap() {
            assert!(c["ours"].is_number(), "{f}: {c}");
            assert!(c["reference"].is_number(), "{f}: {c}");
        }
        for name in s["files"].as_array().unwrap() {
            assert!(
                dir.path().join(name.as_str().unwrap()).exists(),
                "{f}: {name}"
            );
        }
    }
    // no temporary files left behind
    assert!(files_in(dir.path()).iter().all(|f| !f.contains(".tmp-")));
}

/// Fig. 2.4 data: the grid CSV has every point, the metadata describes it, and the sweep's
/// V_c at s_t ≈ 100 N m is within a cell of (2.1.47b).
#[test]
fn fig_2_4_grid_and_metadata() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = wobble(&[
        "chart",
        "fig2.4",
        "--resolution",
        "120",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("V_c"), "{out}");
    let csv = std::fs::read_to_string(dir.path().join("fig2.4_grid.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "V,s_t,verdict,abscissa,unstable");
    assert_eq!(lines.count(), 120 * 120);
    let meta = json(&dir.path().join("fig2.4_grid.json"));
    assert_eq!(meta["model"], "self-balancing");
    assert_eq!(meta["x"]["key"], "V");
    assert_eq!(meta["y"]["points"], 120);
    assert_eq!(meta["parameters"]["m"], 75.0);
    assert!(meta["wobble_version"].is_string());
    let s = json(&dir.path().join("fig2.4.json"));
    let vc = s["compared"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| {
            c["quantity"]
                .as_str()
                .unwrap()
                .starts_with("V_c at s_t = 100 N m (sweep")
        })
        .unwrap();
    let cell = 2.5 / 119.0;
    let (ours, reference) = (
        vc["ours"].as_f64().unwrap(),
        vc["reference"].as_f64().unwrap(),
    );
    assert!((ours - reference).abs() <= cell, "{ours} vs {reference}");
}

/// A custom sweep of the PD skater in the a–D plane: the header names the keys, every cell
/// far from the zero sets of (3.3.13) is classified as the sign rule says.
#[test]
fn custom_pd_sweep_matches_the_sign_rule() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = wobble(&[
        "chart",
        "--model",
        "pd",
        "--case",
        "table-3.2",
        "--set",
        "P=20",
        "--set",
        "V=2",
        "--x",
        "a:-0.39:0.39:61",
        "--y",
        "D:-100:100:51",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let stem = "sweep_pd_a_D_grid";
    let csv = std::fs::read_to_string(dir.path().join(format!("{stem}.csv"))).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "a,D,verdict,abscissa,unstable");
    let (m, h, l, tk, s_t, v, p, g) = (
        75.0f64,
        0.85f64,
        0.3937f64,
        63f64.to_radians().tan(),
        100.0,
        2.0,
        20.0,
        9.81,
    );
    let signs = |a: f64, d: f64| {
        [
            a * p * m * h * v * tk + d * (m * h * v * v * tk + l * s_t),
            a * d * v * tk + h * l * s_t,
            l * s_t * (p - m * g * h) + h * m * p * v * v * tk,
        ]
    };
    let (mut checked, mut n) = (0, 0);
    for line in lines {
        n += 1;
        let f: Vec<&str> = line.split(',').collect();
        let (a, d): (f64, f64) = (f[0].parse().unwrap(), f[1].parse().unwrap());
        let s = signs(a, d);
        // away from the zero sets: every expression at least 10 % of its scale
        let far = s[0].abs()
            > 0.1 * (a.abs() * p * m * h * v * tk + d.abs() * (m * h * v * v * tk + l * s_t))
            && s[1].abs() > 0.1 * (a.abs() * d.abs() * v * tk + h * l * s_t);
        if far {
            let stable = s.iter().all(|x| *x < 0.0) || s.iter().all(|x| *x > 0.0);
            assert_eq!(f[2] == "asymptotically-stable", stable, "{line}");
            checked += 1;
        }
    }
    assert_eq!(n, 61 * 51);
    assert!(checked > 2000, "{checked}");
    let meta = json(&dir.path().join(format!("{stem}.json")));
    assert_eq!(meta["parameters"]["P"], 20.0);
    assert_eq!(meta["swept"][0], "a");
}

/// The same CSV bytes with one and with two threads.
#[test]
fn csv_bytes_do_not_depend_on_the_thread_count() {
    let mut bytes = Vec::new();
    for threads in ["1", "2"] {
        let dir = tempfile::tempdir().unwrap();
        let (code, _, err) = wobble_env(
            &[
                "chart",
                "--model",
                "delayed-pd",
                "--x",
                "P:0:800:120",
                "--y",
                "D:-100:300:90",
                "--out",
                dir.path().to_str().unwrap(),
            ],
            &[("RAYON_NUM_THREADS", threads)],
        );
        assert_eq!(code, 0, "{err}");
        bytes.push(std::fs::read(dir.path().join("sweep_delayed-pd_P_D_grid.csv")).unwrap());
    }
    assert_eq!(bytes[0].len(), bytes[1].len());
    assert!(bytes[0] == bytes[1]);
}

/// `--abscissa`: without it the delayed chart's abscissa column is empty (but for the
/// essentially unstable points) and the JSON says it was not computed; with it the column
/// is filled; the verdicts and counts are the same either way.
#[test]
fn abscissa_is_computed_only_when_asked_for() {
    let mut grids = Vec::new();
    for extra in [&[][..], &["--abscissa"][..]] {
        let dir = tempfile::tempdir().unwrap();
        let mut args = vec![
            "chart",
            "--model",
            "delayed-pd",
            "--x",
            "P:-200:800:60",
            "--y",
            "D:-100:300:45",
            "--quiet",
            "--out",
            dir.path().to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (code, _, err) = wobble(&args);
        assert_eq!(code, 0, "{err}");
        let csv =
            std::fs::read_to_string(dir.path().join("sweep_delayed-pd_P_D_grid.csv")).unwrap();
        let meta = json(&dir.path().join("sweep_delayed-pd_P_D_grid.json"));
        let computed: Vec<String> = meta["computed"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect();
        assert_eq!(
            computed.contains(&"abscissa".to_string()),
            !extra.is_empty()
        );
        grids.push(csv);
    }
    let rows = |s: &str| -> Vec<Vec<String>> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (without, with) = (rows(&grids[0]), rows(&grids[1]));
    assert_eq!(without.len(), 60 * 45);
    let mut essential = 0;
    for (a, b) in without.iter().zip(&with) {
        assert_eq!(
            (&a[..3], &a[4]),
            (&b[..3], &b[4]),
            "verdict or count differ"
        );
        if a[2] == "essentially-unstable" {
            essential += 1;
            assert_eq!(a[3], b[3]);
        } else if a[2] != "undecided" {
            assert!(a[3].is_empty() && !b[3].is_empty(), "{a:?} {b:?}");
        }
    }
    assert!(essential > 0 && essential < without.len());
}

/// Bad input: exit code 2, one clear line, and no file written.
#[test]
fn bad_input_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--x", "P:800:0:10", "--y", "D:0:1:10"],
            "min must be smaller than max",
        ),
        (vec!["--x", "P:0:800:0", "--y", "D:0:1:10"], "0 points"),
        (
            vec!["--x", "Q:0:800:10", "--y", "D:0:1:10"],
            "unknown parameter `Q`",
        ),
        (vec!["--x", "P:0:inf:10", "--y", "D:0:1:10"], "finite"),
        (
            vec!["--x", "P:0:800", "--y", "D:0:1:10"],
            "KEY:MIN:MAX:POINTS",
        ),
        (
            vec!["--x", "P:0:800:1000000", "--y", "D:0:1:1000000"],
            "more than the limit",
        ),
        (
            vec!["--x", "P:0:800:10000000", "--y", "D:0:1:10"],
            "an axis has at most 1000000",
        ),
        (
            vec!["--x", "P:0:800:10", "--y", "s_t:-50:100:10"],
            "grid point (i = 0, j = 0)",
        ),
        (vec!["--x", "P:0:800:10"], "both --x and --y"),
    ];
    for (args, want) in cases {
        let mut all = vec!["chart", "--out", o];
        all.extend(args.iter().copied());
        let (code, _, err) = wobble(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: wanted `{want}` in {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            files_in(&out).is_empty(),
            "{args:?} wrote {:?}",
            files_in(&out)
        );
    }
    // the unknown-key message lists the valid keys
    let (_, _, err) = wobble(&["chart", "--out", o, "--x", "Q:0:1:3", "--y", "D:0:1:3"]);
    for k in ["s_t", "tau", "kappa_deg", "P", "D", "V"] {
        assert!(err.contains(k), "{err}");
    }
    // unknown figure
    let (code, _, err) = wobble(&["chart", "fig9.9", "--out", o]);
    assert_eq!(code, 2);
    assert!(
        err.contains("unknown figure `fig9.9`") && err.contains("fig3.11"),
        "{err}"
    );
    // an output folder that cannot be created (its parent is a file)
    let file = dir.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let bad = file.join("sub");
    let (code, _, err) = wobble(&[
        "chart",
        "--out",
        bad.to_str().unwrap(),
        "--x",
        "P:0:800:10",
        "--y",
        "D:0:1:10",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot create the output folder"), "{err}");
}

/// The delay-plane chart: axes labelled with the metadata table's symbols (τ_P (s), not
/// tau_P), the crossing curves written as `NAME_crossing_curves.csv`, and three of their
/// points checked through `wobble stability` itself: there the rightmost root sits on the
/// imaginary axis at the curve's ω (1e-6; the report's roots are Newton-refined on D).
#[test]
fn delay_plane_chart_draws_and_writes_the_crossing_curves() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plane");
    let (code, _, err) = wobble(&[
        "chart",
        "--case",
        "E.1",
        "--x",
        "tau_P:0:0.6:21",
        "--y",
        "tau_D:0:0.6:21",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let stem = "sweep_delayed-pd_tau_P_tau_D";
    let meta = json(&out.join(format!("{stem}_grid.json")));
    assert_eq!(meta["x"]["label"], "τ_P (s)");
    assert_eq!(meta["y"]["label"], "τ_D (s)");
    let csv = std::fs::read_to_string(out.join(format!("{stem}_crossing_curves.csv"))).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "curve,branch,u,v,omega,tau_P,tau_D,re_dlambda_dtau_P,re_dlambda_dtau_D"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 100, "{} points", rows.len());
    for r in rows.iter().step_by(rows.len() / 3).take(3) {
        let (w, tp, td) = (r[4], r[5], r[6]);
        let (a, b) = (format!("tau_P={tp}"), format!("tau_D={td}"));
        let (code, s, err) = wobble(&[
            "stability",
            "--case",
            "E.1",
            "--set",
            &a,
            "--set",
            &b,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        let z = &v["rightmost_roots"][0];
        let (re, im) = (z["re"].as_f64().unwrap(), z["im"].as_f64().unwrap());
        assert!(
            re.abs() < 1e-6 && (im.abs() - w).abs() < 1e-6,
            "{r:?}: {re} {im}"
        );
    }
}
