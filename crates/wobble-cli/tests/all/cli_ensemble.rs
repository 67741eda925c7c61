//! `wobble ensemble` through the binary: the JSON keys of the issue, reproducible bytes,
//! the map mode and bad input.

use crate::common;
use common::wobble;

fn json_of(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = wobble(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("json on stdout")
}

#[test]
fn ensemble_json_has_the_keys_of_the_issue_with_consistent_numbers() {
    let v = json_of(&[
        "ensemble", "--noise", "0.1", "--set", "sigma=0", "--runs", "48", "--t-end", "15",
        "--seed", "3", "--json",
    ]);
    let p = &v["fall_probability"];
    let (est, lo, hi) = (
        p["estimate"].as_f64().unwrap(),
        p["ci_low"].as_f64().unwrap(),
        p["ci_high"].as_f64().unwrap(),
    );
    let falls = v["falls"].as_u64().unwrap();
    // (serde_json's default float parser may be 1 ulp off)
    assert!((est - falls as f64 / 48.0).abs() < 1e-15);
    assert!(lo <= est && est <= hi && lo >= 0.0 && hi <= 1.0);
    let t = v["survival"]["t"].as_array().unwrap();
    let s = v["survival"]["S"].as_array().unwrap();
    assert_eq!(t.len(), s.len());
    assert_eq!(s[0].as_f64(), Some(1.0));
    // S(T) = 1 − fall probability
    assert!((s[s.len() - 1].as_f64().unwrap() - (1.0 - est)).abs() < 1e-12);
    let st = &v["stationary"];
    for k in ["var_phi", "var_sigma", "se_var_phi", "se_var_sigma"] {
        assert!(st[k].as_f64().unwrap() > 0.0, "{k}: {st}");
    }
    assert_eq!(v["dt"], 0.0098); // τ/30 for τ = 0.294 s
    assert!(v["linear_prediction"]["var_phi"].as_f64().unwrap() > 0.0);
}

#[test]
fn same_seed_same_bytes_with_one_or_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, threads: &str| {
        let out = dir.path().join(name);
        let (code, _, err) = wobble(&[
            "ensemble",
            "--noise",
            "0.12",
            "--noise-tau",
            "0.1",
            "--runs",
            "40",
            "--t-end",
            "10",
            "--seed",
            "9",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        (
            std::fs::read(out.join("ensemble.json")).unwrap(),
            std::fs::read(out.join("ensemble.csv")).unwrap(),
        )
    };
    let a = run("a", "1");
    let b = run("b", "2");
    assert_eq!(a.0, b.0, "ensemble.json differs between 1 and 2 threads");
    assert_eq!(a.1, b.1, "ensemble.csv differs between 1 and 2 threads");
    assert!(dir.path().join("a").join("ensemble.svg").exists());
}

#[test]
fn map_mode_writes_csv_json_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m");
    let (code, stdout, err) = wobble(&[
        "ensemble",
        "--noise",
        "0.1",
        "--set",
        "sigma=0",
        "--runs",
        "12",
        "--t-end",
        "8",
        "--x",
        "V:1.5:3:3",
        "--y",
        "tau:0.2:0.5:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("3 × 2 points × 12 runs"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("fallmap.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("i,j,V,tau,fall_probability,ci_low,ci_high,falls"));
    assert_eq!(lines.count(), 6);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fallmap.json")).unwrap()).unwrap();
    assert_eq!(v["points"], 6);
    assert_eq!(v["cells"].as_array().unwrap().len(), 6);
    assert!(out.join("fallmap.png").exists() && out.join("fallmap.svg").exists());
}

#[test]
fn bad_input_is_one_line_with_status_2() {
    for (args, needle) in [
        (vec!["ensemble", "--noise", "-1"], "noise = -1"),
        (
            vec!["ensemble", "--noise", "0.1", "--runs", "0"],
            "runs = 0",
        ),
        (
            vec!["ensemble", "--noise", "0.1", "--t-end", "0"],
            "t_end = 0",
        ),
        (
            vec!["ensemble", "--noise", "0.1", "--dt", "-0.1"],
            "dt = -0.1",
        ),
        (
            vec!["ensemble", "--noise", "0.1", "--noise-tau", "-2"],
            "noise_tau = -2",
        ),
        (
            vec!["ensemble", "--noise", "0.1", "--x", "V:1:3:3"],
            "--x and --y go together",
        ),
        (
            vec![
                "ensemble", "--noise", "0.1", "--x", "V:1:3:3", "--y", "V:1:2:2", "--json",
            ],
            "different parameters",
        ),
        (
            vec![
                "ensemble",
                "--noise",
                "0.1",
                "--x",
                "V:1:3:3",
                "--y",
                "tau:0.1:0.3:2",
            ],
            "needs --out",
        ),
    ] {
        let (code, _, err) = wobble(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

/// `wobble ensemble --set tau_P=… --set tau_D=…` and `--set kernel=window` (issue 27): the
/// binary's numbers are the library's ensemble at the same settings (the fall count, the
/// stationary var φ to the last digit JSON keeps), its step the grid of the neutral lag
/// (τ_D/⌈τ_D/dt⌉), and its linear prediction the library's `linear_variance` with the
/// two-delay (window) characteristic function. A map over V × τ_D runs too, each cell's
/// abscissa the two-delay report's.
#[test]
fn ensemble_with_separate_delays_or_the_window_is_the_librarys() {
    use wobble::noise::{ensemble, linear_variance, Disturbance, EnsembleOptions};
    for (sets, dt) in [
        (&["tau_P=0.1", "tau_D=0.25"][..], 0.25 / 25.0),
        (&["kernel=window", "window=0.2"][..], 0.394 / 40.0),
    ] {
        let mut args = vec![
            "ensemble", "--noise", "0.05", "--set", "sigma=0", "--runs", "40", "--t-end", "20",
            "--seed", "4", "--json",
        ];
        let mut p = wobble::Params::default();
        p.initial.sigma = 0.0;
        for kv in sets {
            args.extend(["--set", kv]);
            p.apply_override(kv).unwrap();
        }
        p.validate().unwrap();
        let v = json_of(&args);
        let d = Disturbance::white(0.05);
        let mut spec = EnsembleOptions::new(wobble::ModelKind::DelayedPd, p, d);
        (spec.runs, spec.t_end, spec.seed) = (40, 20.0, 4);
        let e = ensemble(&spec).expect("library ensemble");
        assert!(
            (v["dt"].as_f64().unwrap() - dt).abs() < 1e-15,
            "{sets:?}: {}",
            v["dt"]
        );
        // (serde_json's default float parser may be 1 ulp off)
        assert!((e.h / v["dt"].as_f64().unwrap() - 1.0).abs() < 1e-15);
        assert_eq!(v["falls"].as_u64(), Some(e.falls as u64), "{sets:?}");
        let var = v["stationary"]["var_phi"].as_f64().unwrap();
        let lib = e.stationary.var_phi.unwrap();
        assert!((var / lib - 1.0).abs() < 1e-15, "{sets:?}: {var} vs {lib}");
        let lin = linear_variance(&p, d).expect("stable").var_phi;
        let got = v["linear_prediction"]["var_phi"].as_f64().unwrap();
        assert!((got / lin - 1.0).abs() < 1e-15, "{sets:?}: {got} vs {lin}");
        // (the survivors' variance against the linear one: tests/all/noise_two_lags.rs,
        // with enough runs to test it)
        assert!(var > 0.0 && e.stationary.runs == 40 - e.falls, "{sets:?}");
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map");
    let (code, _, err) = wobble(&[
        "ensemble",
        "--noise",
        "0.05",
        "--runs",
        "4",
        "--t-end",
        "2",
        "--set",
        "tau_P=0.1",
        "--x",
        "V:1.5:2.5:2",
        "--y",
        "tau_D:0.2:0.3:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let map: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("fallmap.json")).unwrap()).unwrap();
    let cells = map["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4, "{map}");
    for c in cells {
        // each cell's spectral abscissa is the two-delay report's (finite, the chart's)
        assert!(c["abscissa"].as_f64().unwrap().is_finite(), "{c}");
        let pr = c["fall_probability"]["estimate"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&pr), "{c}");
    }
}
