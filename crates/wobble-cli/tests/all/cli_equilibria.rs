//! `wobble equilibria`: equilibria with types and eigenvalues and the Table 2.2 domain through
//! the binary, at points of known structure, and bad input as one-line errors.
//!
//! The parameter points are the Table 2.1 board with θ_h = 4 exactly (l = h tan κ/4) at energy
//! ratios (ζ_g, ζ_V) well inside each domain of Fig 2.7 (s_t = m g h/ζ_g, V = √(ζ_V s_t/m)).

use crate::common;
use common::wobble;

use serde_json::Value;

/// `--set` arguments for the θ_h = 4 board at (ζ_g, ζ_V) with eccentricity `a`.
fn zeta_args(zeta_g: f64, zeta_v: f64, a: f64) -> Vec<String> {
    let (h, m, g) = (0.85f64, 75.0f64, 9.81f64);
    let l = h * 63f64.to_radians().tan() / 4.0;
    let s_t = m * g * h / zeta_g;
    let v = (zeta_v * s_t / m).sqrt();
    vec![
        format!("l={l:.17e}"),
        format!("s_t={s_t:.17e}"),
        format!("V={v:.17e}"),
        format!("a={a}"),
    ]
}

fn json_at(zeta_g: f64, zeta_v: f64, a: f64, extra: &[&str]) -> Value {
    let sets = zeta_args(zeta_g, zeta_v, a);
    let mut args = vec!["equilibria", "--json"];
    for s in &sets {
        args.push("--set");
        args.push(s);
    }
    args.extend_from_slice(extra);
    let (code, out, err) = wobble(&args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

fn types(v: &Value) -> Vec<String> {
    v["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["type"].as_str().unwrap().to_string())
        .collect()
}

fn phis(v: &Value) -> Vec<f64> {
    v["equilibria"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["phi"].as_f64().unwrap())
        .collect()
}

#[test]
fn origin_only_in_domain_i_is_a_centre() {
    let v = json_at(0.5, 0.02, 0.0, &[]);
    assert_eq!(v["model"], "constant-speed");
    assert_eq!(types(&v), ["centre"]);
    assert_eq!(phis(&v), [0.0]);
    assert_eq!(v["domain"], "I");
    assert_eq!(v["table_2_2"]["exact_for_these_parameters"], true);
    assert_eq!(v["structure"]["equilibria"], 1);
    // eigenvalues ±iω with ω² = −F′(0) = α_st²(1 − ζ_g + 4ζ_V) (2.2.20), α_st² = s_t/(m h²)
    let e = &v["equilibria"][0]["eigenvalues"];
    assert_eq!(e.as_array().unwrap().len(), 2);
    let s_t: f64 = 75.0 * 9.81 * 0.85 / 0.5;
    let w: f64 = (s_t / (75.0 * 0.85 * 0.85) * (1.0 - 0.5 + 4.0 * 0.02)).sqrt();
    assert_eq!(e[0]["re"].as_f64().unwrap(), 0.0);
    assert!((e[0]["im"].as_f64().unwrap() - w).abs() < 1e-9 * w, "{e}");
    assert!((e[1]["im"].as_f64().unwrap() + w).abs() < 1e-9 * w, "{e}");
}

#[test]
fn three_equilibria_in_domain_ii_and_five_in_domain_v() {
    // II: saddle at the origin between two centres
    let v = json_at(1.6, 0.05, 0.0, &[]);
    assert_eq!(types(&v), ["centre", "saddle", "centre"]);
    assert_eq!(v["domain"], "II");
    let p = phis(&v);
    assert!(
        (p[0] + p[2]).abs() < 1e-14 && p[2] > 0.5 && p[2] < 1.5,
        "{p:?}"
    );
    // a saddle has real eigenvalues of opposite sign
    let e = &v["equilibria"][1]["eigenvalues"];
    assert!(e[0]["re"].as_f64().unwrap() > 0.0 && e[1]["re"].as_f64().unwrap() < 0.0);
    assert_eq!(e[0]["im"].as_f64().unwrap(), 0.0);
    // V: centre, saddle, centre, saddle, centre
    let v = json_at(1.0, 0.3, 0.0, &[]);
    assert_eq!(
        types(&v),
        ["centre", "saddle", "centre", "saddle", "centre"]
    );
    assert_eq!(v["domain"], "V");
    assert_eq!(v["count"], 5);
    // with a > 0 the centres become stable foci, with a < 0 unstable foci (Appendix B);
    // the equilibria themselves do not move
    let plus = json_at(1.0, 0.3, 0.1, &[]);
    let minus = json_at(1.0, 0.3, -0.1, &[]);
    assert_eq!(
        types(&plus),
        [
            "stable-focus",
            "saddle",
            "stable-focus",
            "saddle",
            "stable-focus"
        ]
    );
    assert_eq!(
        types(&minus),
        [
            "unstable-focus",
            "saddle",
            "unstable-focus",
            "saddle",
            "unstable-focus"
        ]
    );
    for (a, b) in phis(&plus).iter().zip(phis(&v)) {
        assert!((a - b).abs() < 1e-13);
    }
}

#[test]
fn table_2_2_at_a_point_in_each_domain() {
    // Table 2.2: I stab 1; II unstab 3; III unstab 1; IV stab 3; V stab 5
    for (zg, zv, d, stable, n) in [
        (0.5, 0.02, "I", true, 1),
        (1.6, 0.05, "II", false, 3),
        (2.6, 0.1, "III", false, 1),
        (2.6, 0.6, "IV", true, 3),
        (1.0, 0.3, "V", true, 5),
    ] {
        let v = json_at(zg, zv, 0.0, &[]);
        assert_eq!(v["domain"], d, "({zg}, {zv})");
        assert_eq!(v["count"], n, "({zg}, {zv})");
        assert_eq!(v["table_2_2"]["origin_stable"], stable);
        assert_eq!(v["table_2_2"]["equilibria"], n);
        assert_eq!(v["structure"]["same_as_domain"], d);
        let origin = v["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["phi"].as_f64() == Some(0.0))
            .unwrap();
        assert_eq!(
            origin["type"],
            if stable { "centre" } else { "saddle" },
            "({zg}, {zv})"
        );
        assert!((v["zeta_g"].as_f64().unwrap() - zg).abs() < 1e-12);
        assert!((v["zeta_V"].as_f64().unwrap() - zv).abs() < 1e-12);
    }
}

#[test]
fn real_theta_h_says_table_2_2_is_for_theta_h_4() {
    // Table 2.1/3.2 defaults: θ_h = 4.23728, ζ_g = 6.25, ζ_V = 3, a = 0.05 m
    let (code, out, err) = wobble(&["equilibria", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(types(&v), ["saddle", "stable-focus", "saddle"]);
    assert!((phis(&v)[2] - 0.372172).abs() < 1e-6);
    assert_eq!(v["domain"], "IV");
    assert_eq!(v["table_2_2"]["exact_for_these_parameters"], false);
    assert!(v["table_2_2"]["note"].as_str().unwrap().contains("θ_h = 4"));
    assert!((v["structure"]["theta_h"].as_f64().unwrap() - 4.23728).abs() < 1e-5);
    assert_eq!(v["structure"]["origin"], "stable");
    assert_eq!(v["structure"]["equilibria"], 3);
    // the text form says the same in words
    let (code, out, _) = wobble(&["equilibria"]);
    assert_eq!(code, 0);
    assert!(out.contains("for the θ_h = 4 simplification"), "{out}");
    assert!(out.contains("at the actual θ_h = 4.237"), "{out}");
    assert!(
        out.contains("saddle") && out.contains("stable-focus"),
        "{out}"
    );
}

#[test]
fn self_balancing_model_has_the_same_equilibria() {
    let (code, out, err) = wobble(&["equilibria", "--model", "self-balancing", "--json"]);
    assert_eq!(code, 0, "{err}");
    let sb: Value = serde_json::from_str(&out).unwrap();
    let (_, out, _) = wobble(&["equilibria", "--json"]);
    let cs: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(sb["model"], "self-balancing");
    // (2.1.51) = (2.2.23): the same tilts; three eigenvalues, the first the structural zero
    for (a, b) in phis(&sb).iter().zip(phis(&cs)) {
        assert!((a - b).abs() < 1e-13);
    }
    for e in sb["equilibria"].as_array().unwrap() {
        let ev = e["eigenvalues"].as_array().unwrap();
        assert_eq!(ev.len(), 3);
        assert_eq!(ev[0]["re"].as_f64().unwrap(), 0.0);
    }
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
    one_line_error(
        &["equilibria", "--model", "pd"],
        "equilibria: model pd: the equilibria of (2.1.38)/(2.2.9) are of the self-balancing boards",
    );
    one_line_error(&["equilibria", "--model", "bicycle"], "bicycle");
    one_line_error(&["equilibria", "--set", "V=fast"], "V");
    one_line_error(&["equilibria", "--set", "h=-1"], "h");
    one_line_error(&["equilibria", "--case", "Z.9"], "Z.9");
}

#[test]
fn no_spring_has_no_energy_ratios() {
    let (code, out, err) = wobble(&["equilibria", "--set", "s_t=0", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["domain"].is_null());
    assert!(v["domain_absent"].as_str().unwrap().contains("s_t"));
    assert!(v["count"].as_u64().unwrap() >= 1);
}
