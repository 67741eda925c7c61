//! `wobble simulate` through the binary: outputs, summary and bad input.

use crate::common;
use common::wobble;

#[test]
fn simulate_writes_trajectory_and_panels() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("e1");
    let (code, stdout, err) = wobble(&[
        "simulate",
        "--case",
        "E.1",
        "--t-end",
        "10",
        "--samples",
        "501",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["ending"], "completed");
    assert_eq!(v["fell"], false);
    assert!(v["accepted_steps"].as_u64().unwrap() > 10);
    assert!(v["rhs_evaluations"].as_u64().unwrap() > v["accepted_steps"].as_u64().unwrap());
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "t,phi,sigma,psi,X,Y,beta,M_c");
    assert_eq!(lines.count(), 501);
    for f in [
        "simulation.png",
        "simulation.svg",
        "phi.png",
        "psi.png",
        "path.png",
        "torque.png",
    ] {
        let b = std::fs::read(out.join(f)).unwrap();
        assert!(b.len() > 1000, "{f}");
    }
    // no temporary files are left behind
    for e in std::fs::read_dir(&out).unwrap() {
        let n = e.unwrap().file_name().into_string().unwrap();
        assert!(!n.starts_with('.'), "left over: {n}");
    }
}

#[test]
fn simulate_reports_the_fall_and_energy_error() {
    let (code, stdout, _) = wobble(&["simulate", "--case", "C.3", "--t-end", "60", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["fell"], true);
    let t = v["fall_time"].as_f64().unwrap();
    assert!(t > 0.5 && t < 5.0, "{t}");
    let (_, stdout, _) = wobble(&[
        "simulate", "--case", "A.1", "--t-end", "30", "--rtol", "1e-11", "--atol", "1e-13",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["max_abs_energy_error"].as_f64().unwrap() < 1e-8);
}

#[test]
fn simulate_bad_input() {
    for (args, needle) in [
        (vec!["simulate", "--t-end", "0"], "t_end = 0"),
        (vec!["simulate", "--t-end", "-1"], "t_end = -1"),
        (vec!["simulate", "--rtol", "0"], "rtol = 0"),
        (vec!["simulate", "--rtol", "-1e-6"], "rtol"),
        (
            vec!["simulate", "--model", "pd", "--set", "tau=0.2"],
            "has no delay",
        ),
        (
            vec!["simulate", "--model", "pd", "--set", "τ=0.2"],
            "has no delay",
        ),
        (vec!["simulate", "--model", "pd", "--set", "s_t=0"], "s_t"),
    ] {
        let (code, _, err) = wobble(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let (code, _, err) = wobble(&["simulate", "--t-end", "1", "--out", file.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("is a file"), "{err}");
}

/// `--until-settled` (issue 18): E.1 asked for 20 000 s stops once |φ|, |σ| ≤ 1e-6 for 10 s
/// — ending "settled" at the same time as the library's run (tests/all/simulation.rs) — and a
/// bad threshold is one line naming the option's field.
#[test]
fn simulate_until_settled() {
    let (code, stdout, err) = wobble(&[
        "simulate",
        "--case",
        "E.1",
        "--t-end",
        "20000",
        "--until-settled",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["ending"], "settled", "{v}");
    let t = v["t_final"].as_f64().unwrap();
    assert!(t > 10.0 && t < 200.0, "{t}");
    let (code, stdout, _) = wobble(&[
        "simulate",
        "--case",
        "E.1",
        "--t-end",
        "500",
        "--until-settled",
    ]);
    assert_eq!(code, 0);
    assert!(stdout.contains("settled: stopped at t = "), "{stdout}");
    let (code, _, err) = wobble(&["simulate", "--until-settled", "--settle-window", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("settle_window = 0"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    // the settling options need --until-settled
    let (code, _, _) = wobble(&["simulate", "--settle-window", "3"]);
    assert_ne!(code, 0);
}
