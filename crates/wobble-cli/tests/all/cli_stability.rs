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

/// Issue 27's command: separate reflex delays give the rightmost roots, the unstable count
/// and the delay margin along each delay; the margin along τ_D is where the binary's own
/// count changes (0 just before, 2 just after: `wobble stability` at τ_D = 0.294 + Δ ∓
/// 1e-5), and the text face prints the same margins.
#[test]
fn separate_delays_report_roots_count_and_the_margin_along_each_delay() {
    let base = ["stability", "--case", "E.1", "--set", "tau_P=0.1"];
    let mut args = base.to_vec();
    args.extend(["--set", "tau_D=0.294", "--json"]);
    let v = wobble_json(&args);
    assert_eq!(v["characteristic"]["kind"], "two-delays");
    assert_eq!(v["unstable_root_count"], 0);
    let roots = v["rightmost_roots"].as_array().unwrap();
    assert!(roots.len() >= 2 && roots[0]["re"].as_f64().unwrap() < 0.0);
    let m = &v["delay_margins"];
    assert_eq!(m["tau_P"]["held"], "tau_D");
    assert_eq!(m["tau_D"]["held_value"], 0.1);
    let dd = m["tau_D"]["margin"].as_f64().unwrap();
    let c = &m["tau_D"]["crossing"];
    assert!((c["tau"].as_f64().unwrap() - 0.294 - dd).abs() < 1e-12);
    assert_eq!(
        (c["count_before"].as_u64(), c["count_after"].as_u64()),
        (Some(0), Some(2))
    );
    for (shift, count) in [(-1e-5, 0), (1e-5, 2)] {
        let td = format!("tau_D={}", 0.294 + dd + shift);
        let mut a = base.to_vec();
        a.extend(["--set", &td, "--json"]);
        assert_eq!(wobble_json(&a)["unstable_root_count"], count, "{td}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(&args[..args.len() - 1])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("tau_D  +"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(line.contains(&format!("+ {dd:.6} s")), "{line}");
    assert!(line.contains("unstable roots 0 → 2"), "{line}");
}
