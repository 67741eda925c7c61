//! The skater's controller (issue 27: a distributed delay, torque limits) through the
//! binary: the same numbers as the library, the note of the limits, a TOML `[controller]`
//! table, and one-line refusals with exit 2.

use std::process::Command;

fn wobble(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .output()
        .unwrap()
}

/// `--set kernel=gamma --set kernel_order=3 --json` reports the retarded characteristic
/// function and the library's roots (wobble::linear::stability at the same parameters,
/// bit for bit: the same arithmetic); a limit adds its note and leaves the roots alone.
#[test]
fn stability_of_a_distributed_delay_and_of_limits() {
    let out = wobble(&[
        "stability",
        "--case",
        "E.1",
        "--set",
        "kernel=gamma",
        "--set",
        "kernel_order=3",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["characteristic"]["kind"], "distributed");
    assert_eq!(v["characteristic"]["order"], 3);
    assert_eq!(v["unstable_root_count"], 0);
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.apply_overrides(&["kernel=gamma", "kernel_order=3"])
        .unwrap();
    let s = wobble::linear::stability(wobble::ModelKind::DelayedPd, &p).unwrap();
    let re = v["rightmost_roots"][0]["re"].as_f64().unwrap();
    assert_eq!(re, s.rightmost_roots[0].re);
    assert!(v["notes"][0].as_str().unwrap().contains("gamma kernel"));
    assert!(v["neutral_chain"]["asymptote_absent"]
        .as_str()
        .unwrap()
        .contains("distributed delay"));
    let plain = wobble(&["stability", "--case", "E.1", "--json"]);
    let limited = wobble(&["stability", "--case", "E.1", "--set", "M_max=30", "--json"]);
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&plain.stdout).unwrap(),
        serde_json::from_slice(&limited.stdout).unwrap(),
    );
    assert_eq!(a["rightmost_roots"], b["rightmost_roots"]);
    assert!(a.get("notes").is_none());
    assert!(b["notes"][0].as_str().unwrap().contains("M_max = 30 N m"));
}

/// The `[controller]` table of `--params FILE` is the same as `--set`.
#[test]
fn a_controller_table_is_the_same_as_set() {
    let dir = std::env::temp_dir().join(format!("wobble-cli-controller-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.toml");
    std::fs::write(&file, "[controller]\nkernel = \"window\"\nwindow = 0.2\n").unwrap();
    let a = wobble(&[
        "stability",
        "--case",
        "E.1",
        "--params",
        file.to_str().unwrap(),
        "--json",
    ]);
    let b = wobble(&[
        "stability",
        "--case",
        "E.1",
        "--set",
        "kernel=window",
        "--set",
        "window=0.2",
        "--json",
    ]);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Refusals: one line on stderr, exit 2, naming the field or the analysis.
#[test]
fn bad_controller_input_exits_2_with_one_line() {
    for (args, want) in [
        (
            &[
                "stability",
                "--set",
                "kernel=gamma",
                "--set",
                "kernel_order=0",
            ][..],
            "kernel_order = 0: ",
        ),
        (&["stability", "--set", "M_max=-1"][..], "M_max = -1: "),
        (&["stability", "--set", "phi_0=2"][..], "phi_0 = 2: "),
        (
            &["stability", "--set", "kernel=lognormal"][..],
            "kernel: expected",
        ),
        (
            &[
                "orbits",
                "--case",
                "E.4",
                "--set",
                "kernel=window",
                "--set",
                "window=0.1",
                "--continue",
                "P",
                "--from",
                "60",
                "--to",
                "61",
            ][..],
            "orbits: model delayed-pd with a window kernel: derived for the fixed delay τ",
        ),
        (
            &[
                "hopf", "--case", "E.4", "--param", "P", "--from", "45", "--to", "65", "--set",
                "M_max=30",
            ][..],
            "hopf: model delayed-pd with torque limits: it linearises or expands the unlimited law",
        ),
    ] {
        let out = wobble(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        let line = err.trim_end();
        assert!(!line.contains('\n'), "{args:?}: {err}");
        assert!(
            line.starts_with(&format!("error: {want}")),
            "{args:?}: {err}"
        );
    }
}
