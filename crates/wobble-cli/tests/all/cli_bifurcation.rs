//! `wobble bifurcation`: the equilibrium bifurcation diagram through the binary — files
//! written, the pitchfork in V at the critical speed (2.1.47b), the folds in ζ_V on the
//! θ_h = 4 board, and bad input as one-line errors.

use crate::common;
use common::wobble;

use serde_json::Value;
use std::path::{Path, PathBuf};

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wobble-cli-bif-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The rows of a CSV file, header first.
fn rows(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn pitchfork_in_v_is_the_critical_speed() {
    let dir = tmp_dir("v");
    let out = dir.to_str().unwrap();
    let (code, stdout, stderr) = wobble(&[
        "bifurcation",
        "--vary",
        "V",
        "--from",
        "0",
        "--to",
        "6",
        "--out",
        out,
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    for f in [
        "bifurcation.csv",
        "special_points.csv",
        "bifurcation.svg",
        "bifurcation.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    // (2.1.47b) from the defaults h = 0.85, m = 75, g = 9.81, l = 0.3937, κ = 63°, s_t = 100
    let (h, m, g, l, s_t) = (0.85f64, 75.0f64, 9.81f64, 0.3937f64, 100.0f64);
    let vc = (g - s_t / (m * h)).sqrt() * (l / 63f64.to_radians().tan()).sqrt();

    let j: Value = serde_json::from_str(&stdout).expect("json");
    assert_eq!(j["parameter"], "V");
    let pf = j["pitchforks"].as_array().unwrap();
    assert_eq!(pf.len(), 1, "{pf:?}");
    let lam = pf[0]["lambda"].as_f64().unwrap();
    assert!((lam - vc).abs() < 1e-6 * vc, "{lam} vs {vc}");
    assert_eq!(pf[0]["subcritical"], true);
    let br = j["branches"].as_array().unwrap();
    assert_eq!(br[0]["kind"], "trivial");
    assert!(br.iter().all(|b| b["start_text"].is_string()));

    // the CSVs: the same pitchfork, and branch points of both stabilities
    let sp = rows(&dir.join("special_points.csv"));
    assert_eq!(sp[0], ["kind", "lambda", "phi", "subcritical"]);
    let pfr: Vec<_> = sp.iter().filter(|r| r[0] == "pitchfork").collect();
    assert_eq!(pfr.len(), 1);
    let lam_csv: f64 = pfr[0][1].parse().unwrap();
    assert!((lam_csv - vc).abs() < 1e-6 * vc, "{lam_csv} vs {vc}");
    assert_eq!(pfr[0][3], "true");
    let bc = rows(&dir.join("bifurcation.csv"));
    assert_eq!(bc[0][..4], ["branch", "lambda", "phi", "stability"]);
    assert!(bc.len() > 10);
    assert!(bc.iter().any(|r| r[3] == "unstable"));
    assert!(bc.iter().any(|r| r[3] == "asymptotically-stable"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn folds_in_zeta_v_on_the_theta_4_board() {
    // θ_h = 4 (l = h tan κ/4), ζ_g = m g h/s_t = 1.09, a = 0: pitchfork at ζ_V = (ζ_g − 1)/4
    // = 0.0225 and two fold pairs
    let (h, m, g) = (0.85f64, 75.0f64, 9.81f64);
    let l = h * 63f64.to_radians().tan() / 4.0;
    let s_t = m * g * h / 1.09;
    let dir = tmp_dir("zeta");
    let (sl, ss) = (format!("l={l:.17e}"), format!("s_t={s_t:.17e}"));
    let (code, stdout, stderr) = wobble(&[
        "bifurcation",
        "--vary",
        "zeta_V",
        "--from",
        "0",
        "--to",
        "0.1",
        "--set",
        &sl,
        "--set",
        &ss,
        "--set",
        "a=0",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("pitchforks (1)"), "{stdout}");
    assert!(stdout.contains("folds (4)"), "{stdout}");
    assert!(
        stdout.contains("start:") && stdout.contains("end:"),
        "{stdout}"
    );
    let sp = rows(&dir.join("special_points.csv"));
    let pf: f64 = sp.iter().find(|r| r[0] == "pitchfork").unwrap()[1]
        .parse()
        .unwrap();
    assert!((pf - 0.0225).abs() < 1e-10, "{pf}");
    let mut folds: Vec<f64> = sp
        .iter()
        .filter(|r| r[0] == "fold")
        .map(|r| r[1].parse().unwrap())
        .collect();
    folds.sort_by(f64::total_cmp);
    assert_eq!(folds.len(), 4);
    assert!((folds[0] - 0.024358).abs() < 1e-5, "{folds:?}");
    assert!((folds[3] - 0.040981).abs() < 1e-5, "{folds:?}");
    assert!(dir.join("bifurcation.png").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

fn assert_one_line_error(args: &[&str], needle: &str) {
    let (code, stdout, stderr) = wobble(args);
    assert_ne!(code, 0, "{args:?} succeeded: {stdout}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: {stderr}");
    assert!(lines[0].starts_with("error:"), "{stderr}");
    assert!(lines[0].contains(needle), "{args:?}: {stderr}");
}

#[test]
fn bad_input_is_a_one_line_error() {
    let dir = tmp_dir("bad");
    let out = dir.to_str().unwrap();
    assert_one_line_error(
        &[
            "bifurcation",
            "--vary",
            "speed",
            "--from",
            "0",
            "--to",
            "6",
            "--out",
            out,
        ],
        "--vary speed",
    );
    assert_one_line_error(
        &[
            "bifurcation",
            "--vary",
            "V",
            "--from",
            "2",
            "--to",
            "2",
            "--out",
            out,
        ],
        "--from < --to",
    );
    assert_one_line_error(
        &[
            "bifurcation",
            "--vary",
            "s_t",
            "--from",
            "-5",
            "--to",
            "100",
            "--out",
            out,
        ],
        "s_t lower bound",
    );
    assert!(!dir.join("bifurcation.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
