//! `wobble basin` and `wobble amplitude` through the binary: outputs and bad input.

use crate::common;
use common::wobble;

#[test]
fn basin_writes_csv_json_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let (code, stdout, err) = wobble(&[
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:1.6:2.3:5",
        "--y",
        "P:44:60:4",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("5 × 4 points"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("basin.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("i,j,V,P,safe_push,fall_push,fall_time,status,verdict"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 20);
    assert!(rows.iter().any(|r| r.contains(",bracketed,")));
    assert!(rows.iter().any(|r| r.contains(",linearly-unstable,")));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("basin.json")).unwrap()).unwrap();
    assert_eq!(v["command"], "basin");
    assert_eq!(v["points"], 20);
    assert_eq!(v["push"]["horizon"], 20.0);
    assert_eq!(v["cap"], 2.0);
    let counts = &v["status_counts"];
    let total: u64 = ["linearly-unstable", "bracketed", "above-cap"]
        .iter()
        .map(|k| counts[*k].as_u64().unwrap())
        .sum();
    assert_eq!(total, 20);
    for f in ["basin.png", "basin.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn amplitude_finds_the_e4_limit_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a");
    let (code, stdout, err) = wobble(&[
        "amplitude",
        "--case",
        "E.4",
        "--vary",
        "P",
        "--from",
        "40",
        "--to",
        "60",
        "--points",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("linear: saddle-node at P = 45.6"),
        "{stdout}"
    );
    assert!(stdout.contains("linear: Hopf"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("amplitude.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 10);
    // forward and backward at P = 60: the limit cycle, max |φ| ≈ 0.165 rad
    let at60: Vec<&Vec<&str>> = rows
        .iter()
        .filter(|r| r[2].parse::<f64>().unwrap() == 60.0)
        .collect();
    assert_eq!(at60.len(), 2);
    for r in at60 {
        assert_eq!(r[3], "oscillating");
        let a: f64 = r[4].parse().unwrap();
        assert!((a - 0.165).abs() < 0.002, "{a}");
    }
    // P = 40 < P_SN: statically unstable, the skater falls
    assert!(rows
        .iter()
        .filter(|r| r[2].parse::<f64>().unwrap() == 40.0)
        .all(|r| r[3] == "fell"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("amplitude.json")).unwrap())
            .unwrap();
    assert_eq!(v["linear_crossings"][0]["kind"], "saddle-node");
    assert!(std::fs::metadata(out.join("amplitude.png")).unwrap().len() > 1000);
}

#[test]
fn bad_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let o = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "basin",
                "--x",
                "V:8:0.5:10",
                "--y",
                "P:40:120:10",
                "--out",
                o,
            ],
            "min must be smaller than max",
        ),
        (
            &[
                "basin",
                "--x",
                "V:0.5:8:0",
                "--y",
                "P:40:120:10",
                "--out",
                o,
            ],
            "needs at least 2",
        ),
        (
            &[
                "basin",
                "--x",
                "Q:0.5:8:10",
                "--y",
                "P:40:120:10",
                "--out",
                o,
            ],
            "unknown parameter `Q`",
        ),
        (
            &["basin", "--x", "V:0.5:8", "--y", "P:40:120:10", "--out", o],
            "expected KEY:MIN:MAX:POINTS",
        ),
        (
            &[
                "basin",
                "--x",
                "V:0.5:8:200",
                "--y",
                "P:40:120:200",
                "--max-points",
                "1000",
                "--out",
                o,
            ],
            "more than the limit",
        ),
        (
            &[
                "basin",
                "--x",
                "V:1:2:3",
                "--y",
                "P:40:60:3",
                "--perturb",
                "phi",
                "--max-push",
                "2",
                "--out",
                o,
            ],
            "π/2",
        ),
        (
            &[
                "basin",
                "--x",
                "V:1:2:3",
                "--y",
                "P:40:60:3",
                "--horizon",
                "-1",
                "--out",
                o,
            ],
            "horizon",
        ),
        (
            &[
                "basin",
                "--x",
                "V:1:2:3",
                "--y",
                "P:40:60:3",
                "--threads",
                "0",
                "--out",
                o,
            ],
            "thread",
        ),
        (
            &[
                "amplitude",
                "--vary",
                "V",
                "--from",
                "2",
                "--to",
                "1",
                "--out",
                o,
            ],
            "min must be smaller than max",
        ),
        (
            &[
                "amplitude",
                "--vary",
                "speed",
                "--from",
                "1",
                "--to",
                "2",
                "--out",
                o,
            ],
            "unknown parameter `speed`",
        ),
        (
            &[
                "amplitude",
                "--vary",
                "V",
                "--from",
                "1",
                "--to",
                "2",
                "--window",
                "0.1",
                "--out",
                o,
            ],
            "at least τ",
        ),
        (
            &[
                "amplitude",
                "--model",
                "constant-speed",
                "--vary",
                "V",
                "--from",
                "1",
                "--to",
                "2",
                "--out",
                o,
            ],
            "needs the skater's controller",
        ),
    ];
    for (args, want) in cases {
        let (code, _, err) = wobble(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: expected `{want}` in: {err}");
    }
    // nothing was written for refused input
    assert!(!out.exists());
}

#[test]
fn neutral_instability_is_warned_and_marked() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("n");
    let (code, _, err) = wobble(&[
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:4:8:3",
        "--y",
        "D:20:120:3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning:") && err.contains("|d̃| ≥ 1"), "{err}");
    let csv = std::fs::read_to_string(out.join("basin.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "neutral_unstable")
        .unwrap();
    assert!(csv
        .lines()
        .skip(1)
        .any(|l| l.split(',').nth(col) == Some("1")));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("basin.json")).unwrap()).unwrap();
    assert!(v["neutral_unstable_points"].as_u64().unwrap() > 0);
}
