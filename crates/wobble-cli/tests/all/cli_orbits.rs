//! `wobble orbits` through the binary: branch CSV, figures, JSON summary and bad input.

use crate::common;
use common::wobble;

#[test]
fn orbits_of_e4_in_p_write_branch_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("orbits");
    let (code, stdout, err) = wobble(&[
        "orbits",
        "--case",
        "E.4",
        "--continue",
        "P",
        "--from",
        "50",
        "--to",
        "62",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["parameter"], "P");
    let h = &v["hopf_points"][0];
    let ph = h["value"].as_f64().unwrap();
    assert!(ph > 50.0 && ph < 60.0, "{h}");
    let b = &v["branches"][0];
    assert_eq!(b["criticality"], "supercritical");
    assert_eq!(b["stop"]["reason"], "left-range");
    assert!(b["points"].as_u64().unwrap() >= 10);
    assert!(b["max_trivial_multiplier_error"].as_f64().unwrap() < 1e-6);
    let csv = std::fs::read_to_string(out.join("branch.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "branch,P,amplitude,period,max_abs_multiplier,stable,trivial_multiplier_error,residual"
    );
    // the amplitude passes E.4's 0.165 rad between P = 59 and 61
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.iter().all(|r| r[5] == 1.0), "all orbits stable");
    let near60 = rows
        .iter()
        .min_by(|a, b| {
            (a[1] - 60.0)
                .abs()
                .partial_cmp(&(b[1] - 60.0).abs())
                .unwrap()
        })
        .unwrap();
    assert!((near60[2] - 0.165).abs() < 0.01, "{near60:?}");
    for f in [
        "hopf.csv",
        "profiles.csv",
        "bifurcation.svg",
        "bifurcation.png",
        "profile.svg",
        "profile.png",
    ] {
        let m = std::fs::metadata(out.join(f)).unwrap();
        assert!(m.len() > 100, "{f}");
    }
}

#[test]
fn orbits_text_output_names_hopf_point_and_stop() {
    let (code, stdout, err) = wobble(&[
        "orbits",
        "--case",
        "E.4",
        "--continue",
        "V",
        "--from",
        "1.5",
        "--to",
        "2.2",
        "--max-points",
        "20",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("Hopf point at V = 1.917"), "{stdout}");
    assert!(stdout.contains("supercritical"), "{stdout}");
    assert!(stdout.contains("stop: "), "{stdout}");
}

#[test]
fn bad_input_is_reported_not_panicked() {
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "orbits",
                "--case",
                "E.4",
                "--continue",
                "tau",
                "--from",
                "0.1",
                "--to",
                "0.3",
            ],
            "cannot continue in `tau`; allowed: P, D, V",
        ),
        (
            &[
                "orbits",
                "--case",
                "E.4",
                "--continue",
                "P",
                "--from",
                "50",
                "--to",
                "54",
            ],
            "no Hopf point for P in [50, 54]",
        ),
        (
            &[
                "orbits",
                "--case",
                "E.4",
                "--continue",
                "P",
                "--from",
                "50",
                "--to",
                "62",
                "--nodes",
                "64",
            ],
            "nodes = 64",
        ),
        (
            &[
                "orbits",
                "--case",
                "E.4",
                "--continue",
                "P",
                "--from",
                "55",
                "--to",
                "55",
            ],
            "from/to",
        ),
        (
            &[
                "orbits",
                "--case",
                "D.2",
                "--continue",
                "P",
                "--from",
                "50",
                "--to",
                "60",
            ],
            "delayed PD skater only",
        ),
    ];
    for (args, msg) in cases {
        let (code, _, err) = wobble(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
