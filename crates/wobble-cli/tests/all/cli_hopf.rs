//! `wobble hopf` through the binary: ℓ₁ at the Hopf points as text and JSON, the
//! criticality map's files, and bad input.

use crate::common;
use common::wobble;

#[test]
fn hopf_of_e4_in_p_gives_the_lyapunov_coefficient() {
    let (code, stdout, err) = wobble(&[
        "hopf", "--case", "E.4", "--param", "P", "--from", "45", "--to", "65", "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let h = &v["hopf_points"][0];
    // the Hopf point between E.1 (P = 50, stable) and E.4 (P = 60, wobbling), as
    // `wobble orbits` finds it; supercritical as its branch (tests/all/cli_orbits.rs)
    let ph = h["value"].as_f64().unwrap();
    assert!(ph > 50.0 && ph < 60.0, "{h}");
    assert_eq!(h["criticality"], "supercritical");
    let l1 = h["lyapunov_coefficient"].as_f64().unwrap();
    assert!(l1 < 0.0, "{h}");
    // the same point given exactly: the same ℓ₁ (the crossing found in the range)
    let (code, text, err) = wobble(&[
        "hopf",
        "--case",
        "E.4",
        "--set",
        &format!("P={ph}"),
        "--param",
        "P",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("supercritical") && text.contains("soft loss"),
        "{text}"
    );
    assert!(text.contains(&format!("{l1:+.6e}")), "{text} vs {l1}");
}

#[test]
fn hopf_map_writes_csv_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map");
    let (code, stdout, err) = wobble(&[
        "hopf",
        "--case",
        "table-3.2",
        "--param",
        "P",
        "--from",
        "40",
        "--to",
        "60",
        "--rows-of",
        "D",
        "--row-from",
        "14",
        "--row-to",
        "24",
        "--rows",
        "4",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    // every row of D in [14, 24] crosses the D-shaped boundary of Fig 3.11 at V = 2 twice
    // or once in P ∈ [40, 60]: at least one Hopf point per row, all supercritical
    assert!(v["supercritical_points"].as_u64().unwrap() >= 4, "{v}");
    assert_eq!(v["subcritical_points"], 0);
    for f in ["criticality.csv", "criticality.svg", "criticality.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("criticality.csv")).unwrap();
    assert!(csv.starts_with("D,P,omega,crossing_speed,lyapunov_coefficient,supercritical"));
}

#[test]
fn hopf_bad_input_is_a_clear_error() {
    // a point that is not a Hopf point
    let (code, _, err) = wobble(&["hopf", "--case", "E.1", "--param", "P"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("not a Hopf point") && err.contains("--from/--to"),
        "{err}"
    );
    // a range without a crossing
    let (code, _, err) = wobble(&[
        "hopf", "--case", "E.1", "--param", "P", "--from", "40", "--to", "45",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("no Hopf point for P in [40, 45]"), "{err}");
    // an unknown parameter, a model without delay, a map without --out
    let (code, _, err) = wobble(&["hopf", "--case", "E.4", "--param", "tau"]);
    assert_eq!(code, 2);
    assert!(err.contains("P, D, V"), "{err}");
    let (code, _, err) = wobble(&["hopf", "--case", "E.4", "--model", "pd", "--param", "P"]);
    assert_eq!(code, 2);
    assert!(err.contains("delayed-pd"), "{err}");
    let (code, _, err) = wobble(&[
        "hopf",
        "--case",
        "E.4",
        "--param",
        "P",
        "--from",
        "40",
        "--to",
        "60",
        "--rows-of",
        "D",
        "--row-from",
        "1",
        "--row-to",
        "2",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--out"), "{err}");
}

#[test]
fn hopf_on_damped_trucks_is_near_the_undamped_point() {
    // c_t = 0.05 N m s (ε = 5e-4 s): the retarded damped skater's Hopf point and ℓ₁ lie
    // O(c_t) from the neutral skater's (P_H = 55.6705, ℓ₁ = −17.156 at E.4,
    // hopf_of_e4_in_p_gives_the_lyapunov_coefficient); measured 55.585 and −17.21
    let (code, stdout, err) = wobble(&[
        "hopf", "--case", "E.4", "--set", "c_t=0.05", "--param", "P", "--from", "45", "--to", "65",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let h = &v["hopf_points"][0];
    let ph = h["value"].as_f64().unwrap();
    assert!((ph - 55.6705).abs() < 0.2, "{h}");
    let l1 = h["lyapunov_coefficient"].as_f64().unwrap();
    assert!((l1 + 17.156).abs() < 0.2, "{h}");
    assert_eq!(h["criticality"], "supercritical");
    // a damped point given exactly is refused with the way out
    let (code, _, err) = wobble(&["hopf", "--case", "E.4", "--set", "c_t=0.05", "--param", "P"]);
    assert_eq!(code, 2);
    assert!(err.contains("c_t") && err.contains("--from/--to"), "{err}");
}
