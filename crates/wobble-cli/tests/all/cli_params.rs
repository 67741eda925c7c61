//! `wobble params`: the issue's acceptance check and every class of bad input through the
//! binary (one line on stderr, non-zero exit).

use crate::common;
use common::wobble;

#[test]
fn params_case_e1_json_prints_every_group() {
    let (code, out, err) = wobble(&["params", "--case", "E.1", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "theta_h",
        "theta_a",
        "alpha_g",
        "alpha_st",
        "alpha_V",
        "zeta_g",
        "zeta_V",
        "p",
        "d",
        "p_tilde",
        "d_tilde",
        "r",
        "tau_tilde",
        "h",
        "m",
        "g",
        "l",
        "kappa_deg",
        "a",
        "s_t",
        "V",
        "P",
        "D",
        "tau",
        "rho",
        "sigma",
        "phi",
        "X",
        "Y",
        "psi",
    ] {
        assert!(v[k].is_number(), "{k} missing or not a number: {}", v[k]);
    }
    // θ_h printed after (2.2.24): 4.23728; τ̃ = τ α_g = 0.294·√(9.81/0.85)
    assert!((v["theta_h"].as_f64().unwrap() - 4.23728).abs() < 5e-6);
    let tt = 0.294 * (9.81f64 / 0.85).sqrt();
    assert!((v["tau_tilde"].as_f64().unwrap() - tt).abs() < 1e-12);
    assert_eq!(v["model"], "delayed-pd");
}

fn assert_one_line_error(args: &[&str], needle: &str) {
    let (code, _, err) = wobble(args);
    assert_ne!(code, 0, "{args:?} should fail");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line expected: {err}"
    );
    assert!(err.contains(needle), "{args:?}: {err}");
}

#[test]
fn bad_input_classes_through_the_binary() {
    assert_one_line_error(&["params", "--set", "V=nan"], "finite");
    assert_one_line_error(&["params", "--set", "h=inf"], "finite");
    assert_one_line_error(&["params", "--set", "m=-75"], "m = -75");
    assert_one_line_error(&["params", "--set", "kappa_deg=90"], "kappa_deg = 90");
    assert_one_line_error(&["params", "--set", "l=0"], "l = 0");
    assert_one_line_error(&["params", "--set", "kapa_deg=60"], "kappa_deg");
    assert_one_line_error(&["params", "--set", "V=fast"], "expected a number");
    assert_one_line_error(&["params", "--case", "Z.9"], "A.1");
    assert_one_line_error(&["params", "--model", "pid"], "delayed-pd");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "h = 0.85\nm = = 75\n").unwrap();
    assert_one_line_error(&["params", "--params", bad.to_str().unwrap()], "line 2");
    std::fs::write(&bad, "h = 0.85\nV = \"fast\"\n").unwrap();
    assert_one_line_error(
        &["params", "--params", bad.to_str().unwrap()],
        "V: expected a number",
    );
    std::fs::write(&bad, "[initial]\nsgma = 1\n").unwrap();
    assert_one_line_error(
        &["params", "--params", bad.to_str().unwrap()],
        "initial.sigma",
    );
    assert_one_line_error(
        &["params", "--params", "/nonexistent/p.toml"],
        "cannot read",
    );
}

/// `wobble … | head`: a reader that hangs up ends the process quietly (SIGPIPE's default
/// action), not with a panic and a backtrace on stderr. The pipe is closed before the
/// child has written (it has to start and parse first), so its first write meets it.
#[cfg(unix)]
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    for args in [
        &["params", "--case", "E.1", "--json"][..],
        &["stability", "--case", "E.4"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_wobble"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        // killed by SIGPIPE, or (had it written before the hang-up) a normal exit
        assert!(
            out.status.signal() == Some(13) || out.status.success(),
            "{args:?}: {:?} {err}",
            out.status
        );
    }
}

/// The one line of an error: exit 2, `error: ` once, no newline inside.
fn error_line(args: &[&str]) -> String {
    let (code, out, err) = wobble(args);
    assert_eq!(
        code, 2,
        "{args:?}: exit {code}\nstdout: {out}\nstderr: {err}"
    );
    let line = err.trim_end();
    assert!(
        line.starts_with("error: ") && !line.contains('\n'),
        "{args:?}: not one line: {err}"
    );
    line.to_string()
}

/// A parameter file in a temporary folder.
fn toml_file(dir: &tempfile::TempDir, text: &str) -> String {
    let path = dir.path().join("p.toml");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// Issue 26: one parameter under two names in one source was resolved by the TOML
/// table's key order (`tau` and `"τ"`) or by the order of `--set`s; it is refused,
/// naming both spellings (and their lines in a file).
#[test]
fn one_parameter_twice_in_one_source_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let f = toml_file(&dir, "tau = 0.2\n\"τ\" = 0.3\n");
    let e = error_line(&["params", "--params", &f]);
    assert!(
        e.ends_with("`tau` (line 1) and `τ` (line 2) both set tau: give it once"),
        "{e}"
    );
    let f = toml_file(&dir, "[initial]\n\"σ\" = 0.3\nsigma = 0.2\n");
    let e = error_line(&["params", "--params", &f]);
    assert!(
        e.ends_with("`σ` (line 2) and `sigma` (line 3) both set initial.sigma: give it once"),
        "{e}"
    );
    let e = error_line(&["params", "--set", "sigma=0.1", "--set", "initial.sigma=0.2"]);
    assert_eq!(
        e,
        "error: `sigma` and `initial.sigma` both set initial.sigma: give it once"
    );
    let e = error_line(&["params", "--set", "V=1", "--set", "V=2"]);
    assert_eq!(e, "error: `V` and `V` both set V: give it once");
    // the file and --set are two sources: --set overrides the file, as documented
    let f = toml_file(&dir, "V = 2\n");
    let (code, out, err) = wobble(&["params", "--params", &f, "--set", "V=3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["V"], 3.0);
}

/// Issue 26: a quoted `"initial.sigma" = 0.3` at the top level is one key with a dot in
/// its name (TOML), not the initial condition; it was refused with "did you mean
/// `initial.sigma`?", the very name written. It now says what the quotes do.
#[test]
fn a_quoted_dotted_key_says_what_the_quotes_do() {
    let dir = tempfile::tempdir().unwrap();
    let f = toml_file(&dir, "V = 2\n\"initial.sigma\" = 0.3\n");
    let e = error_line(&["params", "--params", &f]);
    assert!(!e.contains("did you mean"), "{e}");
    assert!(
        e.ends_with(
            "`initial.sigma` (line 2): a quoted key is one name, dot included, not the table \
             [initial]; write initial.sigma = … (unquoted) or sigma = … under [initial]"
        ),
        "{e}"
    );
    // a plain initial condition at the top level names its table
    let f = toml_file(&dir, "sigma = 0.3\n");
    let e = error_line(&["params", "--params", &f]);
    assert!(
        e.contains("`sigma` (line 1): an initial condition belongs to the table [initial]"),
        "{e}"
    );
    // written right, both forms work
    for text in ["initial.sigma = 0.3\n", "[initial]\nsigma = 0.3\n"] {
        let f = toml_file(&dir, text);
        let (code, out, err) = wobble(&["params", "--params", &f, "--json"]);
        assert_eq!(code, 0, "{text}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["sigma"], 0.3, "{text}");
    }
}

/// Issue 26: β(0) with c_t = 0 was accepted and never read (the undamped board has no β
/// state, docs/damping.md). Refused, naming the field and what to do.
#[test]
fn beta_without_damped_trucks_is_refused() {
    let e = error_line(&["simulate", "--case", "E.1", "--set", "beta=0.1"]);
    assert!(
        e.starts_with("error: initial.beta = 0.1: β(0) is a state only on damped trucks (c_t > 0)"),
        "{e}"
    );
    // with c_t > 0 on the rigid board (no β state either) the model says so
    let e = error_line(&[
        "simulate", "--case", "E.1", "--model", "rigid", "--set", "c_t=0.5", "--set", "beta=0.1",
    ]);
    assert!(
        e.contains("initial.beta = 0.1: β(0) is a state only of the pd and delayed-pd"),
        "{e}"
    );
}

/// Issue 26: a value just outside a bound was printed rounded to seven digits, which
/// reads as allowed (`V = 1e9 … between 1e-12 and 1e9`); a refusal prints every digit.
#[test]
fn a_value_just_outside_a_bound_is_printed_with_its_digits() {
    let e = error_line(&["params", "--set", "V=1.0000001e9"]);
    assert!(e.starts_with("error: V = 1.0000001e9: "), "{e}");
    assert!(e.contains("between 1e-12 and 1e9"), "{e}");
    let e = error_line(&["params", "--set", "V=1e300"]);
    assert!(e.starts_with("error: V = 1e300: "), "{e}");
}

/// Issue 26: a newline inside a `--set` value split the message over two lines; every
/// control character of a quoted value is escaped.
#[test]
fn a_newline_in_a_value_stays_on_one_line() {
    let e = error_line(&["params", "--set", "V=3\nP=4"]);
    assert_eq!(e, "error: V: expected a number, found `3\\nP=4`");
    let e = error_line(&["params", "--set", "V\u{1b}[2J=3"]);
    assert!(e.contains("V\\u{1b}[2J"), "{e}");
}

/// Issue 26: `design --margin 1e300` printed 301 digits; the percentages are checked by
/// their declarations (wobble::design::DesignSettings) and echoed short.
#[test]
fn design_margins_are_echoed_short() {
    let e = error_line(&["design", "--case", "E.1", "--margin", "1e300"]);
    assert_eq!(
        e,
        "error: design: margin = 1e300: a finite number with 0 ≤ margin ≤ 1000 %"
    );
    let e = error_line(&["design", "--case", "E.1", "--static-margin", "-1e300"]);
    assert_eq!(
        e,
        "error: design: static_margin = -1e300: a finite number with 0 < static_margin ≤ 100 %"
    );
    let e = error_line(&["design", "--case", "E.1", "--speeds", "3:1:5"]);
    assert_eq!(
        e,
        "error: design: speeds = 3:1:5: MIN:MAX:POINTS with MIN < MAX, both from -1e9 to 1e9 m/s, and 2 ≤ POINTS ≤ 10000"
    );
}

/// Issue 26: `hopf --rows-of initial.sigma` drew a map of identical rows (no initial
/// condition enters a Hopf point); refused, naming the model parameters.
#[test]
fn hopf_rows_of_an_initial_condition_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map");
    for key in ["initial.sigma", "sigma", "σ", "initial.beta"] {
        let e = error_line(&[
            "hopf",
            "--case",
            "E.4",
            "--param",
            "P",
            "--from",
            "40",
            "--to",
            "70",
            "--rows-of",
            key,
            "--row-from",
            "0",
            "--row-to",
            "1",
            "--rows",
            "2",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(
            e.contains(&format!(
                "row = {key}: a model parameter (h, m, g, l, kappa_deg"
            )),
            "{e}"
        );
        assert!(!out.exists(), "nothing written for {key}");
    }
}

/// Issue 26: `basin --max-push 1e300` pushed σ(0) = 1e300 rad/s, beyond every
/// parameter's bound (wobble::params::MAX_MAGNITUDE = 1e9): refused with that bound.
#[test]
fn basin_max_push_is_bounded_by_the_parameters_bound() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let e = error_line(&[
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:1:2:2",
        "--y",
        "tau:0.1:0.2:2",
        "--max-push",
        "1e300",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        e.starts_with("error: basin: max_push = 1e300: a finite number with 0 < max_push ≤ 1e9"),
        "{e}"
    );
    assert!(!out.exists(), "refused before anything is written");
}

/// Issue 26: `chart fig3.11 --resolution 100000` ran at 1000 points per axis and run.json
/// said 100000. Above wobble_report::charts::MAX_RESOLUTION it is refused; inside it, a
/// figure's own cap (fig3.6 draws at most 600) is said on stderr and recorded.
#[test]
fn chart_resolution_is_refused_or_its_cap_said_and_recorded() {
    let e = error_line(&["chart", "fig3.11", "--resolution", "100000"]);
    assert_eq!(
        e,
        "error: chart: resolution = 100000: a whole number with 10 ≤ resolution ≤ 1000"
    );
    let e = error_line(&["chart", "fig3.11", "--resolution", "9"]);
    assert_eq!(
        e,
        "error: chart: resolution = 9: a whole number with 10 ≤ resolution ≤ 1000"
    );
    // fig3.6 draws 50 to 600 points per axis (charts::RESOLUTION_RANGE): 10 becomes 50,
    // the cheap side of the range, so the test stays quick
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f");
    let (code, _, err) = wobble(&[
        "chart",
        "fig3.6",
        "--resolution",
        "10",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: --resolution 10: fig3.6 draws 50 points per axis"),
        "{err}"
    );
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let s = run.to_string();
    assert!(s.contains("\"resolution_used\":50"), "{s}");
}
