//! `wobble params`: the issue's acceptance check and every class of bad input through the
//! binary (one line on stderr, non-zero exit).

mod common;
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
