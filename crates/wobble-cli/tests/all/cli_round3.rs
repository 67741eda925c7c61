//! Causes found by the adversarial round 3 (scripts/adversarial/round3.py, issue 26), one
//! test each: every refusal is one line that echoes the user's value shortened, and an
//! option that cannot apply is refused instead of ignored.

use crate::common::wobble;

/// The one line of a refusal (exit 2, nothing on stdout).
fn refusal(args: &[&str]) -> String {
    let (code, out, err) = wobble(args);
    assert_eq!(code, 2, "{args:?}: {out}{err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    err.trim_end().to_string()
}

#[test]
fn a_long_value_clap_refuses_is_echoed_short() {
    // clap quotes the refused value whole; the CLI echoes it as every message does:
    // wobble::fmt::echo keeps 60 characters and says how many there were
    let long = "x".repeat(300);
    for cmd in [&["simulate", "--method"][..], &["basin", "--method"]] {
        let e = refusal(&[cmd, &[&long[..]]].concat());
        assert!(e.contains("invalid value"), "{e}");
        assert!(e.contains("(300 characters)"), "{e}");
        assert!(e.contains("--method"), "{e}");
        // 60 echoed characters, the possible values and the pointer to --help
        assert!(
            e.chars().count() < 250,
            "{} characters: {e}",
            e.chars().count()
        );
    }
    // a short one is quoted as given
    let e = refusal(&["simulate", "--method", "dopri7"]);
    assert!(e.contains("'dopri7'"), "{e}");
}

#[test]
fn hopf_row_range_without_a_map_is_refused() {
    // --row-from/--row-to only make sense for the map (--rows-of); before, NaN or inf
    // there ran the point computation and said nothing
    for v in ["nan", "inf", "0.2"] {
        let e = refusal(&[
            "hopf",
            "--case",
            "E.4",
            "--param",
            "P",
            "--from",
            "40",
            "--to",
            "70",
            "--row-from",
            v,
        ]);
        assert!(e.contains("--rows-of"), "{e}");
    }
    let e = refusal(&["hopf", "--case", "E.4", "--param", "P", "--row-to", "1"]);
    assert!(e.contains("--rows-of"), "{e}");
}

#[test]
fn an_output_path_too_long_is_named_short() {
    // a 300-character folder name (over NAME_MAX = 255): the OS's reason, and the path
    // shortened in the middle by wobble::fmt::echo_path (30 + 60 characters around "…")
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("x".repeat(300));
    let total = long.to_string_lossy().chars().count();
    let e = refusal(&[
        "simulate",
        "--case",
        "E.1",
        "--t-end",
        "1",
        "--out",
        long.to_str().unwrap(),
    ]);
    assert!(e.contains("File name too long"), "{e}");
    assert!(e.contains(&format!("({total} characters)")), "{e}");
    assert!(
        e.chars().count() < 400,
        "{} characters: {e}",
        e.chars().count()
    );
}
