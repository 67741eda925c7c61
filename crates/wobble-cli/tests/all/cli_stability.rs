//! `wobble stability` through the binary.

use std::process::Command;

fn wobble_json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn stability_json_keys_and_values() {
    let v = wobble_json(&["stability", "--case", "E.1", "--json"]);
    assert_eq!(v["verdict"], "asymptotically-stable");
    assert_eq!(v["unstable_root_count"], 0);
    let roots = v["rightmost_roots"].as_array().unwrap();
    assert!(roots.len() >= 2 && roots[0]["re"].as_f64().unwrap() < 0.0);
    // rightmost first
    assert!(roots[0]["re"].as_f64().unwrap() >= roots[1]["re"].as_f64().unwrap());
    let c = &v["critical"];
    // τ_c = 0.588715 s (3.4.29) for Table 2.1
    assert!((c["tau_c"].as_f64().unwrap() - 0.588715).abs() < 5e-7);
    for k in [
        "p_sn", "P_sn", "P_c", "s_t_c", "V_c", "V_star", "r", "r_min",
    ] {
        assert!(c[k].is_number(), "{k}");
    }
    assert_eq!(v["thesis"]["agree"], true);
}

#[test]
fn stability_explains_absent_values_and_disagreements() {
    let v = wobble_json(&["stability", "--case", "D.1", "--json"]);
    assert_eq!(v["verdict"], "statically-unstable");
    assert_eq!(v["thesis"]["agree"], false);
    assert!(v["thesis"]["note"].as_str().unwrap().contains("3.3.13"));
    let v = wobble_json(&[
        "stability",
        "--model",
        "constant-speed",
        "--set",
        "s_t=700",
        "--json",
    ]);
    assert!(v["critical"]["V_c"].is_null());
    assert!(v["critical_absent"]["V_c"]
        .as_str()
        .unwrap()
        .contains("every speed"));
    let v = wobble_json(&[
        "stability",
        "--model",
        "delayed-pd",
        "--set",
        "D=-460",
        "--json",
    ]);
    assert_eq!(v["verdict"], "essentially-unstable");
}
