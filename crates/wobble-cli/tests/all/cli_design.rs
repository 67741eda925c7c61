//! `wobble design` through the binary: the JSON contract of issue 16 (per speed `V`, `P`,
//! `D`, `delay_margin` [s], `region_area`), the output folder, and bad input.

use crate::common;
use common::wobble;

#[test]
fn json_has_the_contract_fields_per_speed() {
    let (code, stdout, err) = wobble(&["design", "--speeds", "1:3:3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["command"], "design");
    let rows = v["speeds"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for (row, speed) in rows.iter().zip([1.0, 2.0, 3.0]) {
        assert_eq!(row["V"].as_f64().unwrap(), speed);
        for k in ["P", "D", "delay_margin", "region_area"] {
            assert!(row[k].as_f64().unwrap() > 0.0, "{k}: {row}");
        }
        // the margin exceeds the rider's 0.294 s and stays below the bound (3.4.28)
        let m = row["delay_margin"].as_f64().unwrap();
        assert!(m > 0.294 && m < row["tau_max"].as_f64().unwrap(), "{row}");
    }
}

#[test]
fn out_folder_holds_tables_figures_and_the_chart() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let (code, stdout, err) = wobble(&[
        "design",
        "--speeds",
        "0.5:4:4",
        "--x",
        "a:-0.1:0.1:5",
        "--y",
        "kappa_deg:50:70:3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("this board (a = 0.05, kappa_deg = 63)"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(out.join("design.csv")).unwrap();
    assert!(
        csv.starts_with("V,P,D,p_tilde,d_tilde,delay_margin,"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 5);
    let chart = std::fs::read_to_string(out.join("design_chart.csv")).unwrap();
    assert!(chart.starts_with("a,kappa_deg,highest_speed"));
    assert_eq!(chart.lines().count(), 16);
    for f in [
        "design.png",
        "design.svg",
        "design_chart.png",
        "design_chart.svg",
        "run.json",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 500, "{f}");
    }
}

#[test]
fn bad_input_is_refused() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["design", "--speeds", "3:1:10"],
            "speeds = 3:1:10: MIN:MAX:POINTS with MIN < MAX",
        ),
        (&["design", "--speeds", "1:3:1"], "2 ≤ POINTS ≤ 10000"),
        (&["design", "--speeds", "1:nan:10"], "speeds = 1:nan:10"),
        (
            &["design", "--speeds", "1:3"],
            "speeds = 1:3: MIN:MAX:POINTS",
        ),
        (
            &["design", "--x", "P:0:100:5", "--y", "a:0:0.1:5"],
            "board or stance parameter",
        ),
        (&["design", "--x", "a:0:0.1:5"], "needs both --x and --y"),
        (
            &["design", "--x", "zz:0:0.1:5", "--y", "a:0:0.1:5"],
            "unknown parameter",
        ),
        (&["design", "--margin", "nan"], "margin = nan"),
        (&["design", "--static-margin", "0"], "static_margin = 0"),
        (&["design", "--set", "tau=0"], "τ > 0"),
        (&["design", "--model", "pd"], "delayed-pd"),
    ];
    for (args, want) in cases {
        let (code, _, err) = wobble(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn a_c_t_axis_gives_a_speed_scan_chart() {
    // damped trucks: the chart scans the --speeds points (method "speed-scan", no set of
    // 1/r); an undamped chart keeps the r-scaling fast path
    let args = |x: &'static str| {
        [
            "design",
            "--set",
            "tau=0.4",
            "--speeds",
            "0.5:2:4",
            "--grid",
            "21",
            "--x",
            x,
            "--y",
            "a:0.1:0.2:2",
            "--json",
        ]
    };
    let (code, stdout, err) = wobble(&args("c_t:0:1:2"));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["chart"]["method"], "speed-scan", "{}", v["chart"]);
    assert_eq!(v["chart"]["speed_points"], 4);
    assert!(v["chart"]["inverse_r_intervals"].is_null());
    let (code, stdout, err) = wobble(&args("s_t:80:120:2"));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["chart"]["method"], "r-scaling", "{}", v["chart"]);
    assert!(v["chart"]["inverse_r_intervals"].is_array());
}

/// `wobble design` with a distributed delay (issue 27, item 4): the gamma kernel of order 4
/// and the window of w = 0.1 s on E.1 give the library's `design_at` numbers (the same
/// f64s, read back from the JSON to within its parser's ulp; the same search through
/// `linear::distributed::delay_margin`), (3.4.28) as null, a best margin above the fixed delay's (the kernels tested are less dangerous at the same mean,
/// docs/controllers-distributed.md), and the text names the mean delay and the kernel.
#[test]
fn a_kernel_design_is_the_librarys() {
    let base = wobble::cases::get("E.1").unwrap().params;
    let mut opts = wobble::design::SearchOptions::default();
    opts.grid = 11;
    opts.area_grid = 20;
    let fixed = wobble::design::design_at(&base, &opts).unwrap();
    for (sets, text) in [
        (
            ["kernel=gamma", "kernel_order=4"],
            "through a gamma kernel of order 4 (margins are mean delays, the order kept)",
        ),
        (
            ["kernel=window", "window=0.1"],
            "through a uniform window of width 0.1 s (margins are mean delays, w/τ = 0.3401 kept)",
        ),
    ] {
        let mut args = vec!["design", "--case", "E.1", "--speeds", "2:3:2"];
        args.extend(["--grid", "11", "--area-grid", "20"]);
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, out, err) = wobble(&args);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(text), "{out}");
        args.push("--json");
        let (code, out, err) = wobble(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let mut p = base;
        for s in sets {
            p.apply_override(s).unwrap();
        }
        // the same f64s: the binary prints them in the shortest round-trip form, which
        // serde_json's default (not correctly rounded) parser reads back to within an ulp
        let same = |a: &serde_json::Value, b: f64| {
            let a = a.as_f64().unwrap();
            assert!(
                (a - b).abs() <= 2.0 * f64::EPSILON * b.abs(),
                "{sets:?}: {a} vs {b}"
            );
        };
        for (i, row) in v["speeds"].as_array().unwrap().iter().enumerate() {
            p.V = [2.0, 3.0][i];
            let d = wobble::design::design_at(&p, &opts).unwrap();
            same(&row["delay_margin"], d.delay_margin);
            same(&row["P"], d.P);
            same(&row["D"], d.D);
            same(&row["region_area"], d.region_area);
            assert!(row["tau_max"].is_null(), "{row}");
        }
        let m = v["speeds"][0]["delay_margin"].as_f64().unwrap();
        assert!(
            m > fixed.delay_margin,
            "{sets:?}: {m} vs fixed {}",
            fixed.delay_margin
        );
    }
}
